//! [`State`], the plain data every control sets: a lesson's common controls and its
//! own settings' values, changed by typed [`Change`]s from the controls, drags and
//! keys, or by key=value text at the edges (URLs, the CLI, the embed API), both
//! through the same checks.

use super::lesson::LessonDesc;
use crate::state::params::{format_vec3, parse_vec3, Common, InputError, Spec, Value};
use crate::state::settings::Settings;
use crate::truth::model::{samples, Model, Placed, HEIGHT_RANGE, SCALE_RANGE, YAW_RANGE};
use glam::{Mat4, Vec3};
use std::sync::Arc;

/// One change to a state as the controls, the drags and the keys make it: typed,
/// with no text in between ([`State::change`]). Text is parsed at the edges (URLs,
/// the CLI, the embed API: [`State::apply`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Change {
    Light(Vec3),
    /// The receiver plane's normal (the lesson's other lights are checked against it).
    Normal(Vec3),
    /// One of the lesson's own settings, by its key.
    Setting(&'static str, Value),
    /// The loaded model's placement: which slider, its new value.
    Place(Place, f32),
}

/// A model's placement sliders, each with its URL key and range.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Place {
    Scale,
    Height,
    Yaw,
}

impl Place {
    pub const ALL: [Place; 3] = [Place::Scale, Place::Height, Place::Yaw];

    /// The slider whose URL key is `key`.
    pub fn of_key(key: &str) -> Option<Place> {
        Place::ALL.into_iter().find(|p| p.key() == key)
    }

    pub fn key(self) -> &'static str {
        match self {
            Place::Scale => "model-scale",
            Place::Height => "model-height",
            Place::Yaw => "model-yaw",
        }
    }

    pub fn range(self) -> (f32, f32) {
        match self {
            Place::Scale => SCALE_RANGE,
            Place::Height => HEIGHT_RANGE,
            Place::Yaw => YAW_RANGE,
        }
    }

    pub fn label(self) -> crate::i18n::Tr {
        use crate::i18n::Tr;
        match self {
            Place::Scale => Tr::new("Model scale", "Масштаб модели"),
            Place::Height => Tr::new("Model height", "Высота модели"),
            Place::Yaw => Tr::new("Model turn, °", "Поворот модели, °"),
        }
    }

    pub fn of(self, placed: &Placed) -> f32 {
        match self {
            Place::Scale => placed.scale,
            Place::Height => placed.height,
            Place::Yaw => placed.yaw,
        }
    }

    fn slot(self, placed: &mut Placed) -> &mut f32 {
        match self {
            Place::Scale => &mut placed.scale,
            Place::Height => &mut placed.height,
            Place::Yaw => &mut placed.yaw,
        }
    }
}

/// A state's lesson: compared by id, printed as its id.
#[derive(Clone, Copy)]
pub struct LessonRef(pub &'static LessonDesc);

impl PartialEq for LessonRef {
    fn eq(&self, other: &Self) -> bool {
        self.0.id == other.0.id
    }
}

impl std::fmt::Debug for LessonRef {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.0.id)
    }
}

/// A lesson's complete state: common controls plus its own values (the table its
/// settings struct reads, see [`State::settings`]). Plain data.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    lesson: LessonRef,
    pub common: Common,
    pub values: Vec<Value>,
    /// A loaded model in place of the demo's occluders (`model=`, a dropped file,
    /// `--model`), where it stands.
    pub model: Option<Placed>,
    /// The device's largest 2D texture side, which caps texture sizes
    /// ([`Spec::size_cap`]).
    pub max_texture: u32,
}

/// The keys every lesson accepts, besides its own (`res` where it has a
/// resolution: [`LessonDesc::resolution`]).
pub const COMMON_KEYS: [&str; 3] = ["light", "normal", "camera"];

/// The keys of a loaded model, in every lesson that takes one
/// ([`LessonDesc::models`]).
pub const MODEL_KEYS: [&str; 4] = ["model", "model-scale", "model-height", "model-yaw"];

impl State {
    pub fn new(desc: &'static LessonDesc, max_texture_dimension_2d: u32) -> Self {
        let cap = |spec: &Spec| match (spec.default, spec.size_cap(max_texture_dimension_2d)) {
            (Value::Int(v), Some(cap)) => Value::Int(v.min(cap)),
            (v, _) => v,
        };
        Self {
            lesson: LessonRef(desc),
            common: Common::new(),
            values: desc.specs().iter().map(cap).collect(),
            model: None,
            max_texture: max_texture_dimension_2d,
        }
    }

    pub fn desc(&self) -> &'static LessonDesc {
        self.lesson.0
    }

    pub fn id(&self) -> &'static str {
        self.lesson.0.id
    }

    /// The lesson's settings as its typed struct.
    pub fn settings<S: Settings>(&self) -> S {
        debug_assert!(
            S::SPECS.iter().map(|s| s.key).eq(self.desc().specs().iter().map(|s| s.key)),
            "{} read as another lesson's settings",
            self.id()
        );
        S::from_values(&self.values)
    }

    /// Write the lesson's typed settings back (values valid by construction).
    pub fn set_settings<S: Settings>(&mut self, settings: &S) {
        self.values = settings.to_values();
    }

    fn index(&self, key: &str) -> Option<usize> {
        self.desc().specs().iter().position(|s| s.key == key)
    }

    /// The value of one of the lesson's own keys (the overview reads its techniques'
    /// shared settings this way, from the registry's keys).
    pub fn value(&self, key: &str) -> Option<Value> {
        self.index(key).and_then(|i| self.values.get(i).copied())
    }

    /// Set one of the lesson's own values as data (already valid: taken from a state
    /// of the same kind); an unknown key changes nothing, and so does a value of
    /// another kind than the setting's (a bool for a size): it would read back as the
    /// default, so it is refused, with a warning, where a change would be refused
    /// with its error.
    pub fn set_value(&mut self, key: &str, value: Value) {
        let Some(i) = self.index(key) else { return };
        if self.desc().specs()[i].check(value).is_none() {
            log::warn!("{}: {key} is refused a value of another kind", self.id());
            return;
        }
        if let Some(slot) = self.values.get_mut(i) {
            *slot = value;
        }
    }

    /// Back to the defaults (the camera too); a loaded model stays, in its
    /// fitted place.
    pub fn reset(&mut self) {
        let before = self.clone();
        let model = self.model.as_ref().map(|p| Placed::new(p.model.0.clone()));
        *self = State::new(self.desc(), self.max_texture);
        self.model = model;
        (self.desc().normalize)(&before, self);
    }

    /// Set one control from text. On error nothing changes; on success a note may
    /// say how the value was adjusted (clamped to range or to the device).
    pub fn apply(&mut self, key: &str, value: &str) -> Result<Option<String>, InputError> {
        let before = self.clone();
        let note = self.apply_one(key, value)?;
        (self.desc().normalize)(&before, self);
        Ok(note)
    }

    /// One typed change (a control, a drag, a key), checked as [`State::apply`]
    /// checks the same change written as text; refused, it changes nothing.
    pub fn change(&mut self, change: Change) -> Result<Option<String>, InputError> {
        let before = self.clone();
        let note = match change {
            Change::Light(light) => self.set_light(light)?,
            Change::Normal(normal) => self.set_normal(normal)?,
            Change::Place(place, value) => self.set_place(place, value)?,
            Change::Setting(key, value) => {
                let i = self.setting_index(key)?;
                let spec = self.desc().specs()[i];
                let (value, note) = spec.check(value).ok_or_else(|| InputError::BadValue {
                    key: key.into(),
                    value: value.to_string(),
                    expected: spec.describe(),
                })?;
                self.set_setting(i, value, note)?
            }
        };
        (self.desc().normalize)(&before, self);
        Ok(note)
    }

    /// The index of the lesson's own setting `key`, or the error naming every key.
    fn setting_index(&self, key: &str) -> Result<usize, InputError> {
        self.index(key)
            .ok_or_else(|| InputError::UnknownKey { key: key.into(), known: self.keys().join(", ") })
    }

    /// Setting `i` to `value`, already in its range (`note` says if it was clamped);
    /// a point is a light, checked against the plane; a texture size is capped by
    /// the device.
    fn set_setting(
        &mut self,
        i: usize,
        value: Value,
        note: Option<String>,
    ) -> Result<Option<String>, InputError> {
        let (value, note) = match value {
            Value::Point(p) => {
                let (p, clamped) = self.common.check_light(p)?;
                (Value::Point(p), clamped)
            }
            Value::Int(v) => {
                let spec = self.desc().specs()[i];
                match spec.size_cap(self.max_texture) {
                    Some(cap) if v > cap => (
                        Value::Int(cap),
                        Some(format!("{} = {v} is more than this device allows; using {cap}", spec.key)),
                    ),
                    _ => (value, note),
                }
            }
            _ => (value, note),
        };
        self.values[i] = value;
        Ok(note)
    }

    /// Every key this state takes (the common ones, then the lesson's).
    fn keys(&self) -> Vec<&'static str> {
        let res = self.desc().resolution.map(|_| "res");
        let model = self.desc().models.then_some(MODEL_KEYS).into_iter().flatten();
        COMMON_KEYS
            .iter()
            .copied()
            .chain(res)
            .chain(model)
            .chain(self.desc().specs().iter().map(|s| s.key))
            .collect()
    }

    /// The value of the setting that sizes the lesson's work, with its spec.
    pub fn resolution(&self) -> Option<(&'static Spec, u32)> {
        let spec = self.desc().resolution_spec()?;
        match self.value(spec.key) {
            Some(Value::Int(v)) => Some((spec, u32::try_from(v).unwrap_or(0))),
            _ => None,
        }
    }

    /// The largest value the resolution may take here (its range, the device's cap).
    pub fn resolution_cap(&self) -> Option<u32> {
        let spec = self.desc().resolution_spec()?;
        spec.size_cap(self.max_texture).and_then(|c| u32::try_from(c).ok())
    }

    fn apply_one(&mut self, key: &str, value: &str) -> Result<Option<String>, InputError> {
        match key {
            "light" => self.set_light(parse_vec3(key, value)?),
            "normal" => self.set_normal(parse_vec3(key, value)?),
            "camera" => {
                let eye = parse_vec3(key, value)?;
                self.common.camera =
                    crate::truth::camera::OrbitCamera::from_eye(eye, self.common.camera.target)
                        .ok_or(InputError::CameraOnTarget)?;
                Ok(None)
            }
            "model" => self.apply_model(value),
            _ if let Some(place) = Place::of_key(key).filter(|_| self.desc().models) => {
                let number = value.trim().parse::<f32>().ok().filter(|v| v.is_finite()).ok_or_else(|| {
                    InputError::BadValue { key: key.into(), value: value.into(), expected: "a number".into() }
                })?;
                self.set_place(place, number)
            }
            // The URL key of every lesson's resolution, whatever it sizes.
            "res" if self.desc().resolution.is_some() => {
                let key = self.desc().resolution.unwrap_or_default();
                self.apply_one(key, value)
            }
            _ => {
                let i = self.setting_index(key)?;
                let (value, note) = self.desc().specs()[i].parse(value)?;
                self.set_setting(i, value, note)
            }
        }
    }

    /// `model=<bundled sample>` or `model=none`.
    fn apply_model(&mut self, name: &str) -> Result<Option<String>, InputError> {
        match name.trim() {
            "" | "none" => {
                self.model = None;
                Ok(None)
            }
            name => self.set_model(Some(samples::get(name).map_err(InputError::Model)?)),
        }
    }

    /// A loaded model in place of the occluders, fitted where it stands (`None`:
    /// the lesson's own occluders again). Refused, with why, by a lesson whose
    /// scene is its own (the cascades' field).
    pub fn set_model(&mut self, model: Option<Arc<Model>>) -> Result<Option<String>, InputError> {
        match model {
            None => self.model = None,
            Some(_) if !self.desc().models => {
                return Err(InputError::Model(format!(
                    "the {} lesson draws its own scene; a model goes into the other lessons",
                    self.id()
                )))
            }
            Some(model) => self.model = Some(Placed::new(model)),
        }
        Ok(None)
    }

    /// One placement slider, clamped to its range (the note says so).
    fn set_place(&mut self, place: Place, value: f32) -> Result<Option<String>, InputError> {
        let Some(placed) = &mut self.model else {
            return Err(InputError::Model(format!(
                "{}: no model is loaded (model=bunny loads one)",
                place.key()
            )));
        };
        if !value.is_finite() {
            return Err(InputError::BadValue {
                key: place.key().into(),
                value: value.to_string(),
                expected: "a number".into(),
            });
        }
        let (lo, hi) = place.range();
        let clamped = value.clamp(lo, hi);
        *place.slot(placed) = clamped;
        Ok((clamped != value)
            .then(|| format!("{} = {value} is out of range {lo}..{hi}; using {clamped}", place.key())))
    }

    fn set_light(&mut self, light: Vec3) -> Result<Option<String>, InputError> {
        let (light, note) = self.common.check_light(light)?;
        self.common.light = light;
        Ok(note)
    }

    fn set_normal(&mut self, normal: Vec3) -> Result<Option<String>, InputError> {
        let (normal, note) = self.common.check_normal(normal)?;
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

    /// Set several controls at once, all or nothing. A light and a plane normal
    /// given together are checked together (the new light against the new plane).
    pub fn apply_all<'a>(
        &mut self,
        pairs: impl IntoIterator<Item = (&'a str, &'a str)>,
    ) -> Result<Vec<String>, InputError> {
        let pairs: Vec<(&str, &str)> = pairs.into_iter().collect();
        let mut next = self.clone();
        if let Some((k, v)) = pairs.iter().find(|(k, _)| *k == "light") {
            next.common.light = parse_vec3(k, v)?;
        }
        let normals_first =
            pairs.iter().filter(|(k, _)| *k == "normal").chain(pairs.iter().filter(|(k, _)| *k != "normal"));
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
            ("camera", format_vec3(self.common.camera.eye())),
        ];
        for (spec, value) in self.desc().specs().iter().zip(&self.values) {
            pairs.push((spec.key, spec.format(*value)));
        }
        // A bundled model and its place; a student's own file is not a link's to carry.
        if let Some((placed, name)) = self.model.as_ref().and_then(|p| Some((p, p.model.sample?))) {
            pairs.push(("model", name.to_string()));
            for place in Place::ALL {
                pairs.push((place.key(), format!("{}", place.of(placed))));
            }
        }
        pairs
    }

    /// The camera's clip_from_world for an image of this aspect: the lesson's own
    /// view where it has one (`LessonDesc::view`), else the orbit camera.
    pub fn clip_from_world(&self, width: u32, height: u32) -> Mat4 {
        let aspect = width as f32 / height.max(1) as f32;
        match self.desc().view {
            Some(view) => view(self, aspect),
            None => self.common.camera.clip_from_world(aspect),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::course::lesson::Part;
    use crate::course::lessons::LESSONS;
    use crate::state::params::Kind;
    use crate::state::query::pairs as query_pairs;

    /// The controls, drags and keys make typed changes; the URL and the CLI write the
    /// same changes as text. Both must end in the same state with the same note, or
    /// both be refused: in range, out of range, below the plane, a zero normal.
    #[test]
    fn a_typed_change_is_checked_as_its_text_is() {
        let mut compared = 0;
        for desc in LESSONS {
            let base = State::new(desc, 2048);
            let mut cases: Vec<(Change, &str, String)> = vec![
                (Change::Light(Vec3::new(1.0, 4.0, 2.0)), "light", "1,4,2".into()),
                (Change::Light(Vec3::new(0.5, -3.0, 0.5)), "light", "0.5,-3,0.5".into()),
                (Change::Light(Vec3::new(90.0, 4.0, 0.0)), "light", "90,4,0".into()),
                (Change::Normal(Vec3::new(0.3, 1.0, 0.2)), "normal", "0.3,1,0.2".into()),
                (Change::Normal(Vec3::ZERO), "normal", "0,0,0".into()),
            ];
            for spec in desc.specs() {
                let mut values = vec![spec.default];
                match spec.kind {
                    Kind::Float { min, max } => {
                        values.extend([Value::Float(min - 1.0), Value::Float(max + 1.0)])
                    }
                    Kind::Int { min, max } => values.extend([Value::Int(min - 3), Value::Int(max + 3)]),
                    // Past the device's cap of 2048 too (shadow maps go to 8192).
                    Kind::Size { min, max, .. } => values.extend([
                        Value::Int(min),
                        Value::Int(0),
                        Value::Int(max + 1000),
                        Value::Int(4096),
                    ]),
                    Kind::Bool => values.extend([Value::Bool(true), Value::Bool(false)]),
                    Kind::Choice(options) => values.extend((0..options.len()).map(Value::Choice)),
                    Kind::Point => values.push(Value::Point(Vec3::new(0.5, -2.0, 0.5))),
                }
                for value in values {
                    cases.push((Change::Setting(spec.key, value), spec.key, spec.format(value)));
                    // The resolution's URL key `res` reads the same.
                    if desc.resolution == Some(spec.key) {
                        cases.push((Change::Setting(spec.key, value), "res", spec.format(value)));
                    }
                }
            }
            for (change, key, text) in cases {
                let (mut typed, mut written) = (base.clone(), base.clone());
                let a = typed.change(change).map_err(|e| e.to_string());
                let b = written.apply(key, &text).map_err(|e| e.to_string());
                assert_eq!(
                    a.is_ok(),
                    b.is_ok(),
                    "{}: {change:?} gave {a:?}, `{key}={text}` gave {b:?}",
                    desc.id
                );
                if let (Ok(a), Ok(b)) = (&a, &b) {
                    assert_eq!(a, b, "{}: {change:?}: the notes", desc.id);
                }
                assert!(typed == written, "{}: {change:?} and `{key}={text}` left different states", desc.id);
                compared += 1;
            }
        }
        assert!(compared > 60, "{compared} changes compared");
    }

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
        for (k, v) in [
            ("light", "1,0,1"),
            ("normal", "0,0,0"),
            ("res", "lots"),
            ("nope", "1"),
            ("camera", "garbage"),
            ("light", "1,2"),
        ] {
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
        let textured = |d: &&&LessonDesc| {
            d.resolution_spec().is_some_and(|s| matches!(s.kind, Kind::Size { texture: true, .. }))
        };
        let desc = LESSONS.iter().find(textured).expect("a texture-sized lesson");
        let mut state = State::new(desc, 1024);
        let note = state.apply("res", "4096").unwrap();
        assert_eq!(state.resolution().unwrap().1, 1024);
        assert!(note.unwrap().contains("device"));
        state.reset();
        assert!(state.resolution().unwrap().1 <= 1024);
        // A small device caps the default too.
        assert!(State::new(desc, 64).resolution().unwrap().1 <= 64);
    }

    #[test]
    fn every_lesson_but_a_new_one_names_a_size_setting_as_its_resolution() {
        for desc in LESSONS {
            let spec = desc.resolution_spec().unwrap_or_else(|| panic!("{}: no resolution", desc.id));
            assert!(matches!(spec.kind, Kind::Size { .. }), "{}: `{}` is not a size", desc.id, spec.key);
            assert_ne!(spec.key, "res", "{}: the key says what it sizes", desc.id);
        }
    }

    #[test]
    fn every_card_state_is_a_valid_state_of_its_lesson() {
        for desc in LESSONS {
            for query in desc.card.states() {
                let mut state = State::new(desc, 16384);
                let notes = state.apply_all(query_pairs(query));
                assert!(notes.as_ref().is_ok_and(|n| n.is_empty()), "{}: `{query}`: {notes:?}", desc.id);
            }
            // The pros and cons are the lecture's claims about its techniques.
            let (pros, cons) = (!desc.card.pros.is_empty(), !desc.card.cons.is_empty());
            assert_eq!(pros, cons, "{}: pros and cons come together", desc.id);
            assert!(!pros || desc.part == Part::Lecture, "{}: claims are the lecture's", desc.id);
        }
    }

    /// The registry is the one list of lessons: each id is its folder's name under
    /// `lessons/` (which holds its texts), no id twice, the lecture's lessons first
    /// and in the lecture's order, and what the JSON gives the scripts is the same.
    #[test]
    fn a_value_of_another_kind_is_refused_not_read_as_the_default() {
        let mut state = State::new(crate::course::lessons::find("shadow-maps").unwrap(), 8192);
        state.set_value("map-size", Value::Int(256));
        assert_eq!(state.value("map-size"), Some(Value::Int(256)));
        state.set_value("map-size", Value::Bool(true));
        assert_eq!(state.value("map-size"), Some(Value::Int(256)), "unchanged");
        let e = state.change(Change::Setting("map-size", Value::Float(0.5))).unwrap_err();
        assert!(e.to_string().contains("map-size"), "{e}");
        assert_eq!(state.value("map-size"), Some(Value::Int(256)));
    }

    #[test]
    fn the_registry_is_the_course() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("lessons");
        for (i, desc) in LESSONS.iter().enumerate() {
            assert!(
                root.join(desc.id).join("mod.rs").is_file(),
                "{}: no lessons/{}/mod.rs",
                desc.id,
                desc.id
            );
            assert!(!desc.text_en.is_empty() && !desc.text_ru.is_empty(), "{}: a text", desc.id);
            assert!(LESSONS[..i].iter().all(|d| d.id != desc.id), "{} twice", desc.id);
            assert!(
                desc.part == Part::Beyond || LESSONS[..i].iter().all(|d| d.part == Part::Lecture),
                "{}",
                desc.id
            );
        }
        assert!(
            LESSONS.iter().any(|d| d.part == Part::Lecture) && LESSONS.iter().any(|d| d.part == Part::Beyond)
        );
        let json: serde_json::Value = serde_json::from_str(&crate::course::lessons::json()).expect("JSON");
        let rows = json.as_array().expect("an array");
        assert_eq!(rows.len(), LESSONS.len());
        for (row, desc) in rows.iter().zip(LESSONS) {
            assert_eq!(row["id"], desc.id);
            assert_eq!(row["part"], desc.part.key());
            assert_eq!(row["technique"], desc.overview.is_some());
            assert_eq!(row["resolution"]["key"].as_str(), desc.resolution, "{}", desc.id);
        }
    }
}
