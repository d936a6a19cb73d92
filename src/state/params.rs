//! The state of a lesson as plain data: the controls every lesson has (light,
//! receiver normal, camera) and the lesson's own switches. One
//! key=value interface sets any of them, so the CLI (`--set`), the page URL and the
//! egui controls all go through the same validation.

use crate::i18n::Tr;
use crate::truth::camera::OrbitCamera;
use crate::truth::scene::Plane;
use glam::Vec3;

/// Bad input: the message is the whole story for the user, and nothing changes.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InputError {
    #[error("unknown setting `{key}`; this lesson knows: {known}")]
    UnknownKey { key: String, known: String },
    #[error("`{key}`: cannot read `{value}` as {expected}")]
    BadValue { key: String, value: String, expected: String },
    #[error("the plane normal must not be zero")]
    ZeroNormal,
    #[error("the light must be above the receiver plane (it is {distance:.2} units from it, at least {MIN_LIGHT_HEIGHT} is needed)")]
    LightBelowPlane { distance: f32 },
    #[error("the camera cannot sit on the point it looks at")]
    CameraOnTarget,
    /// A model that cannot be loaded or placed here: the sentence says why.
    #[error("{0}")]
    Model(String),
}

/// Closest the light may come to the receiver plane. On the plane, every receiver
/// point is grazed (N·L = 0) and projections degenerate; below, it lights the back.
pub const MIN_LIGHT_HEIGHT: f32 = 0.2;
/// How far the light may go along each axis.
pub const LIGHT_RANGE: f32 = 15.0;
/// The receiver may tilt this far from +Y; past it the occluders sink into it.
pub const MAX_TILT_DEGREES: f32 = 75.0;

/// One lesson-specific switch or slider.
#[derive(Clone, Copy, Debug)]
pub struct Spec {
    pub key: &'static str,
    pub label: Tr,
    pub kind: Kind,
    pub default: Value,
}

#[derive(Clone, Copy, Debug)]
pub enum Kind {
    Float {
        min: f32,
        max: f32,
    },
    Int {
        min: i32,
        max: i32,
    },
    /// What sizes the lesson's work (a map's texels, cells, segments, samples): a
    /// whole number on a logarithmic slider, halved and doubled by `[` and `]`;
    /// `texture`: a texture's side, capped by the device's largest 2D texture too.
    Size {
        min: i32,
        max: i32,
        texture: bool,
    },
    Bool,
    /// Options as (key, label).
    Choice(&'static [(&'static str, Tr)]),
    /// A light position: in the light range, above the receiver plane.
    Point,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Float(f32),
    Int(i32),
    Bool(bool),
    Choice(usize),
    Point(Vec3),
}

/// As a refused change's message names it. Not `Debug`: the site's wasm is built
/// with `-Zfmt-debug=shallow`, which prints a derived `Debug` without its fields.
impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value::Float(v) => write!(f, "{v}"),
            Value::Int(v) => write!(f, "{v}"),
            Value::Bool(v) => write!(f, "{}", u8::from(*v)),
            Value::Choice(i) => write!(f, "choice #{i}"),
            Value::Point(p) => write!(f, "{},{},{}", p.x, p.y, p.z),
        }
    }
}

impl Spec {
    /// A whole-number setting (for tables written by hand, such as the overview's knobs).
    pub const fn int(key: &'static str, label: Tr, min: i32, max: i32, default: i32) -> Self {
        Self { key, label, kind: Kind::Int { min, max }, default: Value::Int(default) }
    }

    /// A [`Kind::Size`] setting (for the overview's copies of its techniques').
    pub const fn size(key: &'static str, label: Tr, [min, max, default]: [i32; 3], texture: bool) -> Self {
        Self { key, label, kind: Kind::Size { min, max, texture }, default: Value::Int(default) }
    }

    /// The largest value of a [`Kind::Size`] setting on a device whose largest 2D
    /// texture is `max_texture` texels a side; `None` for another kind.
    pub fn size_cap(&self, max_texture: u32) -> Option<i32> {
        match self.kind {
            Kind::Size { min, max, texture } => Some(if texture {
                max.min(i32::try_from(max_texture).unwrap_or(i32::MAX)).max(min)
            } else {
                max
            }),
            _ => None,
        }
    }

    pub const fn flag(key: &'static str, label: Tr, default: bool) -> Self {
        Self { key, label, kind: Kind::Bool, default: Value::Bool(default) }
    }

    pub const fn point(key: &'static str, label: Tr, default: Vec3) -> Self {
        Self { key, label, kind: Kind::Point, default: Value::Point(default) }
    }

    /// A value of this setting's kind clamped to its range, with a note when it was
    /// out of it (what the controls make, checked as a parsed one is); `None` for a
    /// value of another kind.
    pub fn check(&self, value: Value) -> Option<(Value, Option<String>)> {
        let out = |v: &dyn std::fmt::Display, c: &dyn std::fmt::Display| {
            format!("{} = {v} is out of range; using {c}", self.key)
        };
        Some(match (self.kind, value) {
            (Kind::Float { min, max }, Value::Float(v)) if v.is_finite() => {
                let c = v.clamp(min, max);
                (Value::Float(c), (c != v).then(|| out(&v, &c)))
            }
            (Kind::Int { min, max } | Kind::Size { min, max, .. }, Value::Int(v)) => {
                let c = v.clamp(min, max);
                (Value::Int(c), (c != v).then(|| out(&v, &c)))
            }
            (Kind::Bool, Value::Bool(_)) | (Kind::Point, Value::Point(_)) => (value, None),
            (Kind::Choice(options), Value::Choice(i)) if i < options.len() => (value, None),
            _ => return None,
        })
    }

    /// Parse and clamp; a value out of range is clamped and reported in the note.
    pub fn parse(&self, text: &str) -> Result<(Value, Option<String>), InputError> {
        let bad =
            |expected: String| InputError::BadValue { key: self.key.into(), value: text.into(), expected };
        let text = text.trim();
        match self.kind {
            Kind::Float { min, max } => {
                let v: f32 = text
                    .parse()
                    .ok()
                    .filter(|v: &f32| v.is_finite())
                    .ok_or_else(|| bad(format!("a number in {min}..{max}")))?;
                Ok(self.check(Value::Float(v)).expect("a finite float of a float setting"))
            }
            Kind::Int { min, max } | Kind::Size { min, max, .. } => {
                let (v, note) = parse_int_in(self.key, text, min, max)?;
                Ok((Value::Int(v), note))
            }
            Kind::Bool => match text {
                "1" | "true" | "on" | "yes" => Ok((Value::Bool(true), None)),
                "0" | "false" | "off" | "no" => Ok((Value::Bool(false), None)),
                _ => Err(bad("on/off (1, 0, true, false)".into())),
            },
            Kind::Choice(options) => {
                options.iter().position(|(k, _)| *k == text).map(|i| (Value::Choice(i), None)).ok_or_else(
                    || bad(format!("one of {}", options.iter().map(|o| o.0).collect::<Vec<_>>().join(", "))),
                )
            }
            // The plane check needs the state: `State::apply` does it.
            Kind::Point => Ok((Value::Point(parse_vec3(self.key, text)?), None)),
        }
    }

    pub fn format(&self, value: Value) -> String {
        match (self.kind, value) {
            (_, Value::Float(v)) => format_f32(v),
            (_, Value::Int(v)) => v.to_string(),
            (_, Value::Bool(v)) => (if v { "1" } else { "0" }).into(),
            (Kind::Choice(options), Value::Choice(i)) => {
                options.get(i).map_or_else(|| i.to_string(), |o| o.0.into())
            }
            (_, Value::Choice(i)) => i.to_string(),
            (_, Value::Point(p)) => format_vec3(p),
        }
    }

    /// `key=default (range)` for `shadowlab lessons`.
    pub fn describe(&self) -> String {
        let range = match self.kind {
            Kind::Float { min, max } => format!("{min}..{max}"),
            Kind::Int { min, max } | Kind::Size { min, max, .. } => format!("{min}..{max}"),
            Kind::Bool => "0|1".into(),
            Kind::Choice(options) => options.iter().map(|o| o.0).collect::<Vec<_>>().join("|"),
            Kind::Point => "x,y,z above the plane".into(),
        };
        format!("{}={} ({range})", self.key, self.format(self.default))
    }
}

/// A whole number, clamped to `min..=max` (the note says so when it is).
fn parse_int_in(key: &str, text: &str, min: i32, max: i32) -> Result<(i32, Option<String>), InputError> {
    let text = text.trim();
    let v: i64 = parse_int(text).ok_or_else(|| InputError::BadValue {
        key: key.into(),
        value: text.into(),
        expected: format!("a whole number in {min}..{max}"),
    })?;
    let c = v.clamp(min as i64, max as i64) as i32;
    Ok((c, (c as i64 != v).then(|| format!("{key} = {v} is out of range; using {c}"))))
}

fn parse_int(text: &str) -> Option<i64> {
    text.parse::<i64>().ok().or_else(|| {
        // Accept "3.0" from a slider or a hand-written URL, not "3.5".
        let f: f64 = text.parse().ok()?;
        (f.fract() == 0.0 && f.abs() < 1e12).then_some(f as i64)
    })
}

/// Shortest text that reads back as the same f32.
pub fn format_f32(v: f32) -> String {
    let s = format!("{v}");
    if s.contains('e') {
        format!("{v:.6}")
    } else {
        s
    }
}

pub fn format_vec3(v: Vec3) -> String {
    format!("{},{},{}", format_f32(v.x), format_f32(v.y), format_f32(v.z))
}

/// Parse "x,y,z" into finite floats.
pub fn parse_vec3(key: &str, text: &str) -> Result<Vec3, InputError> {
    let parts: Vec<f32> =
        text.split(',').map(|p| p.trim().parse::<f32>()).collect::<Result<_, _>>().unwrap_or_default();
    match parts.as_slice() {
        [x, y, z] if x.is_finite() && y.is_finite() && z.is_finite() => Ok(Vec3::new(*x, *y, *z)),
        _ => Err(InputError::BadValue {
            key: key.into(),
            value: text.into(),
            expected: "three numbers x,y,z".into(),
        }),
    }
}

/// The controls every lesson has.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Common {
    pub light: Vec3,
    /// Unit normal of the receiver plane, tilted at most [`MAX_TILT_DEGREES`].
    pub plane_normal: Vec3,
    pub camera: OrbitCamera,
}

pub const DEFAULT_LIGHT: Vec3 = Vec3::new(2.5, 7.0, 3.0);

/// How far one arrow key press moves the light (world units); `?bench-moving` steps it
/// as far.
pub const LIGHT_STEP: f32 = 0.25;
/// The receiver passes through the origin (the lecture's C).
pub const PLANE_POINT: Vec3 = Vec3::ZERO;

impl Default for Common {
    fn default() -> Self {
        Self::new()
    }
}

impl Common {
    pub fn new() -> Self {
        Self { light: DEFAULT_LIGHT, plane_normal: Vec3::Y, camera: OrbitCamera::default() }
    }

    pub fn plane(&self) -> Plane {
        Plane { point: PLANE_POINT, normal: self.plane_normal }
    }

    /// Check a light position against the current plane; clamp it to the range box.
    pub fn check_light(&self, light: Vec3) -> Result<(Vec3, Option<String>), InputError> {
        let clamped = light.clamp(Vec3::splat(-LIGHT_RANGE), Vec3::splat(LIGHT_RANGE));
        let distance = self.plane().signed_distance(clamped);
        if distance < MIN_LIGHT_HEIGHT {
            return Err(InputError::LightBelowPlane { distance });
        }
        let note = (clamped != light).then(|| {
            format!(
                "light {} is out of range ±{LIGHT_RANGE}; using {}",
                format_vec3(light),
                format_vec3(clamped)
            )
        });
        Ok((clamped, note))
    }

    /// Normalise a plane normal, limit its tilt, and check the light stays above.
    pub fn check_normal(&self, normal: Vec3) -> Result<(Vec3, Option<String>), InputError> {
        if !normal.is_finite() || normal.length() < 1e-6 {
            return Err(InputError::ZeroNormal);
        }
        let n = normal.normalize();
        let max_tilt = MAX_TILT_DEGREES.to_radians();
        let tilt = n.y.clamp(-1.0, 1.0).acos();
        let (n, note) = if tilt > max_tilt {
            let horizontal = Vec3::new(n.x, 0.0, n.z).try_normalize().unwrap_or(Vec3::X);
            let c = horizontal * max_tilt.sin() + Vec3::Y * max_tilt.cos();
            (
                c,
                Some(format!(
                    "the plane may tilt at most {MAX_TILT_DEGREES}° from +Y; using {}",
                    format_vec3(c)
                )),
            )
        } else {
            (n, None)
        };
        let distance = Plane { point: PLANE_POINT, normal: n }.signed_distance(self.light);
        if distance < MIN_LIGHT_HEIGHT {
            return Err(InputError::LightBelowPlane { distance });
        }
        Ok((n, note))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::i18n::tr;

    const FILTER: Spec = Spec {
        key: "filter",
        label: tr("Filter", "Фильтр"),
        kind: Kind::Choice(&[("none", tr("none", "нет")), ("pcf", tr("PCF", "PCF"))]),
        default: Value::Choice(0),
    };
    const BIAS: Spec = Spec {
        key: "bias",
        label: tr("Bias", "Смещение"),
        kind: Kind::Float { min: 0.0, max: 1.0 },
        default: Value::Float(0.1),
    };
    const N: Spec =
        Spec { key: "n", label: tr("N", "N"), kind: Kind::Int { min: 1, max: 7 }, default: Value::Int(3) };

    #[test]
    fn values_parse_clamp_and_reject() {
        assert_eq!(FILTER.parse("pcf").unwrap().0, Value::Choice(1));
        assert!(FILTER.parse("bogus").is_err());
        let (v, note) = BIAS.parse("5").unwrap();
        assert_eq!(v, Value::Float(1.0));
        assert!(note.unwrap().contains("out of range"));
        assert!(BIAS.parse("NaN").is_err());
        assert!(BIAS.parse("inf").is_err());
        assert_eq!(N.parse("3.0").unwrap().0, Value::Int(3));
        assert!(N.parse("3.5").is_err());
        assert_eq!(N.parse("99").unwrap().0, Value::Int(7));
        assert_eq!(FILTER.describe(), "filter=none (none|pcf)");
    }

    #[test]
    fn vectors_parse() {
        assert_eq!(parse_vec3("light", " 1, 2.5 ,-3").unwrap(), Vec3::new(1.0, 2.5, -3.0));
        for bad in ["1,2", "1,2,3,4", "a,b,c", "1,,3", "", "nan,1,1"] {
            assert!(parse_vec3("light", bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn normal_is_normalised_and_never_zero() {
        let c = Common::new();
        assert_eq!(c.check_normal(Vec3::ZERO), Err(InputError::ZeroNormal));
        assert_eq!(c.check_normal(Vec3::new(0.0, f32::NAN, 0.0)), Err(InputError::ZeroNormal));
        let (n, note) = c.check_normal(Vec3::new(0.0, 5.0, 0.0)).unwrap();
        assert_eq!((n, note), (Vec3::Y, None));
        let (n, note) = c.check_normal(Vec3::new(1.0, 0.0, 0.0)).unwrap();
        assert!((n.length() - 1.0).abs() < 1e-5);
        assert!((n.y.acos().to_degrees() - MAX_TILT_DEGREES).abs() < 1e-3);
        assert!(note.is_some());
    }

    #[test]
    fn light_must_stay_above_the_plane() {
        let c = Common::new();
        assert!(matches!(c.check_light(Vec3::new(1.0, 0.0, 1.0)), Err(InputError::LightBelowPlane { .. })));
        assert!(matches!(c.check_light(Vec3::new(1.0, -3.0, 1.0)), Err(InputError::LightBelowPlane { .. })));
        let (l, note) = c.check_light(Vec3::new(0.0, 100.0, 0.0)).unwrap();
        assert_eq!(l, Vec3::new(0.0, LIGHT_RANGE, 0.0));
        assert!(note.is_some());
        // Tilting the plane under a low light is refused too.
        let low = Common { light: Vec3::new(10.0, 0.5, 0.0), ..c };
        assert!(low.check_normal(Vec3::new(-0.9, 0.3, 0.0)).is_err());
        assert!(low.check_normal(Vec3::new(0.9, 0.3, 0.0)).is_ok());
    }

    #[test]
    fn a_texture_size_is_capped_by_the_device_and_a_count_is_not() {
        let map = Spec::size("map-size", tr("Map", "Карта"), [16, 8192, 1024], true);
        assert_eq!(map.size_cap(4096), Some(4096));
        assert_eq!(map.size_cap(16384), Some(8192));
        let cells = Spec::size("cells", tr("Cells", "Ячейки"), [1, 256, 16], false);
        assert_eq!(cells.size_cap(64), Some(256));
        assert_eq!(Spec::flag("on", tr("On", "Вкл"), true).size_cap(64), None);
        assert_eq!(map.parse("20000").unwrap().0, Value::Int(8192), "clamped to the range first");
    }
}
