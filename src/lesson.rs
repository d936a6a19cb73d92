//! The lesson abstraction and the registry. A lesson is one module
//! (`src/lessons/<id>.rs`), one shader (`shaders/<id>.wgsl`), its text
//! (`lessons/<lang>/<id>.md`) and one row of [`LESSONS`]; the app's lesson list,
//! the CLI, the benchmark and the tests all iterate that table.

use crate::gpu::{Gpu, SceneGpu, Target};
use crate::i18n::{Lang, Tr};
use crate::params::{format_vec3, parse_vec3, Common, InputError, Kind, ResKnob, Spec, Value};
use crate::scene::{ReceiverDesc, Scene};
use glam::Mat4;


/// A lesson's GPU side: it owns its pipelines and textures and renders a frame.
pub trait Lesson {
    /// Render `frame` into `target`'s colour and mask attachments, and submit.
    fn render(&mut self, gpu: &Gpu, frame: &Frame<'_>, target: &Target);

    /// Short read-only facts for the controls panel (what the current state means).
    fn status(&self, _lang: Lang) -> Vec<String> {
        Vec::new()
    }

    /// Named CPU-side timings of the last frame's work (ms), for the benchmark.
    fn timings(&self) -> Vec<(&'static str, f64)> {
        Vec::new()
    }

    /// Text to paint over the image at (x, y) fractions of its size (tile captions).
    fn labels(&self, _lang: Lang) -> Vec<([f32; 2], String)> {
        Vec::new()
    }

    /// Work in progress (0..1) that needs more frames, e.g. a progressive bake.
    fn progress(&self) -> Option<f32> {
        None
    }
}

/// Everything a lesson needs to draw one frame.
pub struct Frame<'a> {
    pub state: &'a State,
    pub scene: &'a Scene,
    pub scene_gpu: &'a SceneGpu,
    pub clip_from_world: Mat4,
    /// CPU time the lesson may spend on slow work (a bake) this frame; `None`:
    /// finish it now (the CLI and the tests).
    pub budget: Option<web_time::Duration>,
}

/// A button of a lesson: a change to its state (e.g. "re-bake now").
pub struct Action {
    pub label: Tr,
    pub apply: fn(&mut State),
}

/// One row of the registry.
pub struct LessonDesc {
    pub id: &'static str,
    pub title: Tr,
    pub res: ResKnob,
    pub specs: &'static [Spec],
    /// The receiver this state asks for (lessons that tessellate or resize it say so).
    pub receiver: fn(&State) -> ReceiverDesc,
    pub create: fn(&Gpu) -> Box<dyn Lesson>,
    /// Keeps derived values in step after a change to the key it is given ("" after a
    /// reset); see light maps' `rebake` and `moved-light`.
    pub normalize: fn(&mut State, &str),
    pub actions: &'static [Action],
    /// Resolutions the benchmark measures (empty: the default and the largest).
    pub bench_res: &'static [u32],
    pub text_en: &'static str,
    pub text_ru: &'static str,
}

impl LessonDesc {
    pub fn text(&self, lang: Lang) -> &'static str {
        match lang {
            Lang::En => self.text_en,
            Lang::Ru => self.text_ru,
        }
    }

    /// `shadowlab lessons`: the id, then every key `--set` (and the URL) accepts.
    pub fn describe(&self) -> String {
        let mut line = format!(
            "{} res={} ({}..{}) light={} normal=0,1,0 camera=X,Y,Z",
            self.id,
            self.res.default,
            self.res.min,
            self.res.max,
            format_vec3(crate::params::DEFAULT_LIGHT)
        );
        for spec in self.specs {
            line.push(' ');
            line.push_str(&spec.describe());
        }
        line
    }
}

/// No derived values to keep in step.
pub fn no_normalize(_: &mut State, _: &str) {}

/// The standard receiver: the plane of the controls, 10 units across, two triangles.
pub fn default_receiver(state: &State) -> ReceiverDesc {
    ReceiverDesc { plane: state.common.plane(), ..ReceiverDesc::default() }
}

/// The course, in teaching order.
pub static LESSONS: &[&LessonDesc] = &[&crate::lessons::vertex_shadows::DESC, &crate::lessons::projected_shadows::DESC, &crate::lessons::shadow_volumes::DESC, &crate::lessons::shadow_maps::DESC, &crate::lessons::light_maps::DESC, &crate::lessons::overview::DESC];

pub fn find(id: &str) -> Option<&'static LessonDesc> {
    LESSONS.iter().copied().find(|l| l.id == id)
}

pub fn ids() -> String {
    LESSONS.iter().map(|l| l.id).collect::<Vec<_>>().join(", ")
}

/// A lesson's complete state: common controls plus its own values. Plain data.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    pub lesson: &'static str,
    pub common: Common,
    pub values: Vec<Value>,
    /// The resolution knob's maximum on this device.
    pub res_cap: u32,
}

/// The keys every lesson accepts, besides its own.
pub const COMMON_KEYS: [&str; 4] = ["light", "normal", "res", "camera"];

impl State {
    pub fn new(desc: &'static LessonDesc, max_texture_dimension_2d: u32) -> Self {
        Self {
            lesson: desc.id,
            common: Common::new(desc.res.default.min(desc.res.cap(max_texture_dimension_2d))),
            values: desc.specs.iter().map(|s| s.default).collect(),
            res_cap: desc.res.cap(max_texture_dimension_2d),
        }
    }

    pub fn desc(&self) -> &'static LessonDesc {
        find(self.lesson).expect("a State is only made from a registry row")
    }

    /// Back to the defaults (the camera too).
    pub fn reset(&mut self) {
        *self = State { res_cap: self.res_cap, ..State::new(self.desc(), u32::MAX) };
        self.common.res = self.common.res.min(self.res_cap);
        (self.desc().normalize)(self, "");
    }

    /// Set one control from text. On error nothing changes; on success a note may
    /// say how the value was adjusted (clamped to range or to the device).
    pub fn apply(&mut self, key: &str, value: &str) -> Result<Option<String>, InputError> {
        let note = self.apply_one(key, value)?;
        (self.desc().normalize)(self, key);
        Ok(note)
    }

    fn apply_one(&mut self, key: &str, value: &str) -> Result<Option<String>, InputError> {
        match key {
            "light" => {
                let (light, note) = self.common.check_light(parse_vec3(key, value)?)?;
                self.common.light = light;
                Ok(note)
            }
            "normal" => {
                let (normal, note) = self.common.check_normal(parse_vec3(key, value)?)?;
                // The lesson's other lights must stay above the new plane too.
                let tilted = Common { plane_normal: normal, ..self.common };
                for value in &self.values {
                    if let Value::Point(p) = value {
                        tilted.check_light(*p)?;
                    }
                }
                self.common.plane_normal = normal;
                Ok(note)
            }
            "camera" => {
                let eye = parse_vec3(key, value)?;
                self.common.camera = crate::camera::OrbitCamera::from_eye(eye, self.common.camera.target).ok_or(InputError::CameraOnTarget)?;
                Ok(None)
            }
            "res" => {
                let knob = self.desc().res;
                let spec = Spec { key: "res", label: knob.label, kind: Kind::Int { min: knob.min as i32, max: knob.max as i32 }, default: Value::Int(knob.default as i32) };
                let (Value::Int(v), mut note) = spec.parse(value)? else { unreachable!("an Int spec parses to Int") };
                let mut res = v as u32;
                if res > self.res_cap {
                    note = Some(format!("res = {value} is more than this device allows; using {}", self.res_cap));
                    res = self.res_cap;
                }
                self.common.res = res;
                Ok(note)
            }
            _ => {
                let specs = self.desc().specs;
                let Some(i) = specs.iter().position(|s| s.key == key) else {
                    let known: Vec<&str> = COMMON_KEYS.iter().copied().chain(specs.iter().map(|s| s.key)).collect();
                    return Err(InputError::UnknownKey { key: key.into(), known: known.join(", ") });
                };
                let (mut v, mut note) = specs[i].parse(value)?;
                if let Value::Point(p) = v {
                    let (p, clamped) = self.common.check_light(p)?;
                    (v, note) = (Value::Point(p), clamped);
                }
                self.values[i] = v;
                Ok(note)
            }
        }
    }

    /// Set several controls at once, all or nothing. A light and a plane normal
    /// given together are checked together (the new light against the new plane).
    pub fn apply_all<'a>(&mut self, pairs: impl IntoIterator<Item = (&'a str, &'a str)>) -> Result<Vec<String>, InputError> {
        let pairs: Vec<(&str, &str)> = pairs.into_iter().collect();
        let mut next = self.clone();
        if let Some((k, v)) = pairs.iter().find(|(k, _)| *k == "light") {
            next.common.light = parse_vec3(k, v)?;
        }
        let normals_first = pairs.iter().filter(|(k, _)| *k == "normal").chain(pairs.iter().filter(|(k, _)| *k != "normal"));
        let mut notes = Vec::new();
        for (k, v) in normals_first {
            notes.extend(next.apply(k, v)?);
        }
        *self = next;
        Ok(notes)
    }

    /// Every control as key=value text, the inverse of [`State::apply`].
    pub fn to_pairs(&self) -> Vec<(&'static str, String)> {
        let mut pairs = vec![
            ("light", format_vec3(self.common.light)),
            ("normal", format_vec3(self.common.plane_normal)),
            ("res", self.common.res.to_string()),
            ("camera", format_vec3(self.common.camera.eye())),
        ];
        for (spec, value) in self.desc().specs.iter().zip(&self.values) {
            pairs.push((spec.key, spec.format(*value)));
        }
        pairs
    }

    fn value(&self, key: &str) -> Value {
        let i = self.desc().specs.iter().position(|s| s.key == key);
        self.values[i.unwrap_or_else(|| panic!("lesson {} has no setting {key}", self.lesson))]
    }

    pub fn float(&self, key: &str) -> f32 {
        match self.value(key) {
            Value::Float(v) => v,
            other => panic!("{key} is {other:?}, not a float"),
        }
    }

    pub fn int(&self, key: &str) -> i32 {
        match self.value(key) {
            Value::Int(v) => v,
            other => panic!("{key} is {other:?}, not an int"),
        }
    }

    pub fn flag(&self, key: &str) -> bool {
        match self.value(key) {
            Value::Bool(v) => v,
            other => panic!("{key} is {other:?}, not a bool"),
        }
    }

    pub fn point(&self, key: &str) -> glam::Vec3 {
        match self.value(key) {
            Value::Point(p) => p,
            other => panic!("{key} is {other:?}, not a point"),
        }
    }

    pub fn choice(&self, key: &str) -> &'static str {
        let i = self.desc().specs.iter().position(|s| s.key == key).expect("known key");
        match (self.desc().specs[i].kind, self.values[i]) {
            (Kind::Choice(options), Value::Choice(c)) => options[c].0,
            _ => panic!("{key} is not a choice"),
        }
    }

    /// The camera's clip_from_world for an image of this aspect.
    pub fn clip_from_world(&self, width: u32, height: u32) -> Mat4 {
        self.common.camera.clip_from_world(width as f32 / height.max(1) as f32)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_registry_row_round_trips_its_pairs() {
        for desc in LESSONS {
            let mut state = State::new(desc, 8192);
            let pairs = state.to_pairs();
            let before = state.clone();
            for (k, v) in &pairs {
                state.apply(k, v).unwrap_or_else(|e| panic!("{}: {k}={v}: {e}", desc.id));
            }
            assert_eq!(state.common.light, before.common.light);
            assert_eq!(state.values, before.values);
            assert!((state.common.camera.eye() - before.common.camera.eye()).length() < 1e-3);
        }
    }

    #[test]
    fn bad_input_changes_nothing() {
        let desc = LESSONS[0];
        let mut state = State::new(desc, 8192);
        let before = state.clone();
        for (k, v) in [("light", "1,0,1"), ("normal", "0,0,0"), ("res", "lots"), ("nope", "1"), ("camera", "garbage"), ("light", "1,2")] {
            assert!(state.apply(k, v).is_err(), "{k}={v}");
            assert_eq!(state, before, "{k}={v} changed the state");
        }
    }

    #[test]
    fn light_and_normal_are_checked_together() {
        let mut state = State::new(LESSONS[0], 8192);
        // This light is too low for the default plane but well above the tilted one.
        let pairs = [("light", "-8,0.1,0"), ("normal", "-1,1,0")];
        assert!(state.clone().apply("light", "-8,0.1,0").is_err());
        state.apply_all(pairs).unwrap();
        assert!((state.common.light.x + 8.0).abs() < 1e-6);
        let before = state.clone();
        assert!(state.apply_all([("res", "64"), ("light", "0,-1,0")]).is_err());
        assert_eq!(state, before, "a failed batch changes nothing");
    }

    #[test]
    fn resolution_is_capped_by_the_device() {
        let desc = LESSONS.iter().find(|d| d.res.texture_sized).expect("a texture-sized lesson");
        let mut state = State::new(desc, 1024);
        let note = state.apply("res", "4096").unwrap();
        assert_eq!(state.common.res, 1024);
        assert!(note.unwrap().contains("device"));
        state.reset();
        assert!(state.common.res <= 1024);
    }

    #[test]
    fn lesson_ids_are_the_course_ids() {
        let course = ["vertex-shadows", "projected-shadows", "shadow-volumes", "shadow-maps", "light-maps", "overview"];
        for desc in LESSONS {
            assert!(course.contains(&desc.id), "{} is not a course id", desc.id);
            assert!(!desc.text_en.is_empty() && !desc.text_ru.is_empty());
        }
    }
}
