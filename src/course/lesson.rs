//! The lesson abstraction: the [`Lesson`] trait (render a state into a target),
//! its registry row [`LessonDesc`], and [`State`], the plain data every control
//! sets. A lesson is one folder, `lessons/<id>/` (its code, shaders and texts),
//! and one row of [`crate::course::lessons::LESSONS`].

use crate::gpu::shaders::Shader;
use crate::gpu::{Gpu, Out, Recorded, SceneGpu};
use crate::i18n::{Lang, Tr};
use crate::state::params::{format_vec3, parse_vec3, Common, InputError, Spec, Value};
use crate::state::settings::Settings;
use crate::truth::scene::{ReceiverDesc, Scene};
use glam::{Mat4, Vec3};

/// A lesson's GPU side: it owns its pipelines and textures and records a frame.
pub trait Lesson {
    /// Record `frame`: the work into the lesson's own textures submitted now, its
    /// camera pass returned as draws for `out` ([`Recorded::Passes`], see
    /// [`crate::gpu::pass`]), which the stage places into a target or the screen;
    /// or, for a lesson of several passes over its own picture (its row's
    /// `on_screen` off, so `out` is a target), drawn into the target and submitted
    /// ([`Recorded::Drawn`]).
    fn render(&mut self, gpu: &Gpu, frame: &Frame<'_>, out: Out<'_>) -> Recorded;

    /// Short read-only facts for the controls panel (what the current state means).
    fn status(&self, _lang: Lang) -> Vec<String> {
        Vec::new()
    }

    /// Named CPU-side timings of the last frame's work (ms), for the benchmark.
    fn timings(&self) -> Vec<(&'static str, f64)> {
        Vec::new()
    }

    /// Whether GPU timings of inner targets (the overview's tiles) are on their way,
    /// so the app keeps repainting until they arrive.
    fn gpu_times_pending(&self) -> bool {
        false
    }

    /// GPU time (ms) of work done in inner targets, by name: the overview's tiles.
    fn inner_gpu_times(&self) -> Vec<(Tr, f64)> {
        Vec::new()
    }

    /// Whether the image is one view through the state's camera (not the
    /// overview's tiles): the app then draws the light's dot over it.
    fn one_view(&self) -> bool {
        true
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
    /// Draw everything again, reusing nothing a lesson kept of its earlier frames'
    /// pictures (the benchmark: every frame costs what a changed one does).
    pub redraw: bool,
}

/// A button of a lesson: a change to its state (e.g. "re-bake now").
pub struct Action {
    pub label: Tr,
    pub apply: fn(&mut State),
}

/// A lesson's text (`en.md`, `ru.md` beside its module), embedded for the desktop
/// app, the CLI and the site builder; empty in the wasm, whose pages carry the text
/// as HTML (a hundred kilobytes less to download).
#[macro_export]
macro_rules! lesson_text {
    ($file:literal) => {
        if cfg!(target_arch = "wasm32") {
            ""
        } else {
            include_str!($file)
        }
    };
}

/// One row of the registry. A lesson writes what it has and takes the rest from
/// [`LessonDesc::new`]: `LessonDesc { shaders: &[SHADER], ..LessonDesc::new(id,
/// title, || Settings::SPECS, |gpu| Box::new(MyLesson::new(gpu))) }`.
pub struct LessonDesc {
    pub id: &'static str,
    pub title: Tr,
    /// The key of the setting that sizes the lesson's work (a [`crate::state::params::Kind::Size`]: map
    /// texels, receiver cells, sphere segments, light samples), which the URL key
    /// `res` and the keys `[` and `]` set; `None`: nothing to size.
    pub resolution: Option<&'static str>,
    /// The lesson's own settings: `<its settings struct as Settings>::SPECS`
    /// (the overview's are assembled from the registry, hence a function).
    pub specs: fn() -> &'static [Spec],
    /// The receiver this state asks for (lessons that tessellate or resize it say so).
    pub receiver: fn(&State) -> ReceiverDesc,
    pub create: fn(&Gpu) -> Box<dyn Lesson>,
    /// Keeps derived values in step after a change, given the state before it;
    /// see light maps' `rebake` and `moved-light`.
    pub normalize: fn(&State, &mut State),
    pub actions: &'static [Action],
    /// Values of the resolution the benchmark measures (empty: the default and the
    /// largest).
    pub bench_res: &'static [u32],
    /// The lesson's WGSL files, each compiled after the shared prelude.
    pub shaders: &'static [Shader],
    /// Whether [`Lesson::render`] records its camera pass as draws (one pass and its
    /// overlays), which the stage can place on the screen: the page then asks eframe
    /// for the depth buffer those draws need.
    pub on_screen: bool,
    pub text_en: &'static str,
    pub text_ru: &'static str,
    /// How the technique appears as a tile of the overview; `None`: it does not.
    pub overview: Option<OverviewEntry>,
    /// How the lesson appears on the course's landing page.
    pub card: Card,
    /// What a student does in the lesson, each decided by the truth.
    pub exercises: &'static [Exercise],
}

/// A lesson on the landing page: its thumbnail, what it teaches, and its row of the
/// lecture's table, each plus and minus a link to a state that shows it.
pub struct Card {
    /// The state the thumbnail shows (URL query form): the lesson's most telling one.
    pub thumbnail: &'static str,
    /// What a student can do after the lesson.
    pub outcome: Tr,
    pub pros: &'static [Claim],
    pub cons: &'static [Claim],
}

/// One cell of the lecture's table: the claim, and a state (URL query) that shows it.
pub struct Claim {
    pub text: Tr,
    pub state: &'static str,
}

/// Thumbnails are this size (`shadowlab thumbnails`, the landing page).
pub const THUMBNAIL_SIZE: (u32, u32) = (256, 144);

pub use crate::state::query::pairs as query_pairs;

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
}

/// An exercise on a lesson's state (`crate::state::exercise`).
pub type Exercise = crate::state::exercise::Exercise<State>;
/// How an exercise on a lesson's state is decided.
pub type Check = crate::state::exercise::Check<State>;

impl Card {
    /// Every state the card links to: the thumbnail's, then each claim's.
    pub fn states(&self) -> impl Iterator<Item = &'static str> + '_ {
        std::iter::once(self.thumbnail).chain(self.pros.iter().chain(self.cons).map(|c| c.state))
    }
}

/// A technique's place in the overview: which of its controls the overview shows
/// under its own keys, and how its state looks as a tile.
pub struct OverviewEntry {
    /// Settings of this lesson the overview shows too, its resolution first: (the
    /// overview's spec, this lesson's key).
    pub shared: &'static [(Spec, &'static str)],
    /// The state as a tile: teaching overlays and second lights off.
    pub tile: fn(&mut State),
}

impl LessonDesc {
    /// A row with what every lesson must say (its id, title, settings and GPU side)
    /// and the defaults for the rest: the standard receiver, nothing to keep in
    /// step, no buttons, no shaders of its own, its camera pass recorded as draws
    /// (`on_screen`), no text, no tile in the overview, an empty card, no exercises.
    pub const fn new(
        id: &'static str,
        title: Tr,
        specs: fn() -> &'static [Spec],
        create: fn(&Gpu) -> Box<dyn Lesson>,
    ) -> Self {
        Self {
            id,
            title,
            resolution: None,
            specs,
            receiver: default_receiver,
            create,
            normalize: no_normalize,
            actions: &[],
            bench_res: &[],
            shaders: &[],
            on_screen: true,
            text_en: "",
            text_ru: "",
            overview: None,
            card: Card { thumbnail: "", outcome: Tr::new("", ""), pros: &[], cons: &[] },
            exercises: &[],
        }
    }

    /// The lesson's text as a reader sees it: its `{{fig:KEY}}` markers replaced by
    /// the measured figures (`crate::course::text_figures`).
    pub fn text(&self, lang: Lang) -> &'static str {
        #[cfg(not(target_arch = "wasm32"))]
        return crate::course::text_figures::expanded(self.raw_text(lang), lang);
        #[cfg(target_arch = "wasm32")]
        self.raw_text(lang)
    }

    /// The text as written, markers and all.
    pub fn raw_text(&self, lang: Lang) -> &'static str {
        match lang {
            Lang::En => self.text_en,
            Lang::Ru => self.text_ru,
        }
    }

    pub fn specs(&self) -> &'static [Spec] {
        (self.specs)()
    }

    /// `shadowlab lessons`: the id, then every key `--set` (and the URL) accepts.
    pub fn describe(&self) -> String {
        let mut line = format!(
            "{} light={} normal=0,1,0 camera=X,Y,Z",
            self.id,
            format_vec3(crate::state::params::DEFAULT_LIGHT)
        );
        for spec in self.specs() {
            line.push(' ');
            line.push_str(&spec.describe());
        }
        if let Some(key) = self.resolution {
            line.push_str(&format!(" (res sets {key})"));
        }
        line
    }

    /// The spec of the setting [`LessonDesc::resolution`] names.
    pub fn resolution_spec(&self) -> Option<&'static Spec> {
        let key = self.resolution?;
        self.specs().iter().find(|s| s.key == key)
    }

    /// This technique's state inside the overview's `overview` state: the same
    /// light, plane and camera, its shared settings from the overview's values,
    /// then its tile adjustments. `None` if it has no overview entry.
    pub fn tile_state(&'static self, overview: &State, max_texture_size: u32) -> Option<State> {
        let entry = self.overview.as_ref()?;
        let mut s = State::new(self, max_texture_size);
        s.common.light = overview.common.light;
        s.common.plane_normal = overview.common.plane_normal;
        s.common.camera = overview.common.camera;
        for (spec, key) in entry.shared {
            if let Some(v) = overview.value(spec.key) {
                s.set_value(key, v);
            }
        }
        (entry.tile)(&mut s);
        Some(s)
    }
}

/// No derived values to keep in step.
pub fn no_normalize(_: &State, _: &mut State) {}

/// The standard receiver: the plane of the controls, 10 units across, two triangles.
pub fn default_receiver(state: &State) -> ReceiverDesc {
    ReceiverDesc { plane: state.common.plane(), ..ReceiverDesc::default() }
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
    /// The device's largest 2D texture side, which caps texture sizes
    /// ([`Spec::size_cap`]).
    pub max_texture: u32,
}

/// The keys every lesson accepts, besides its own (`res` where it has a
/// resolution: [`LessonDesc::resolution`]).
pub const COMMON_KEYS: [&str; 3] = ["light", "normal", "camera"];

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
    /// of the same kind); an unknown key changes nothing.
    pub fn set_value(&mut self, key: &str, value: Value) {
        if let Some(slot) = self.index(key).and_then(|i| self.values.get_mut(i)) {
            *slot = value;
        }
    }

    /// Back to the defaults (the camera too).
    pub fn reset(&mut self) {
        let before = self.clone();
        *self = State::new(self.desc(), self.max_texture);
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
            Change::Setting(key, value) => {
                let i = self.setting_index(key)?;
                let spec = self.desc().specs()[i];
                let (value, note) = spec.check(value).ok_or_else(|| InputError::BadValue {
                    key: key.into(),
                    value: format!("{value:?}"),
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
        COMMON_KEYS.iter().copied().chain(res).chain(self.desc().specs().iter().map(|s| s.key)).collect()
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
        pairs
    }

    /// The camera's clip_from_world for an image of this aspect.
    pub fn clip_from_world(&self, width: u32, height: u32) -> Mat4 {
        self.common.camera.clip_from_world(width as f32 / height.max(1) as f32)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::course::lessons::LESSONS;
    use crate::state::params::Kind;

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
            let techniques = desc.overview.is_some();
            assert_eq!(!desc.card.pros.is_empty() && !desc.card.cons.is_empty(), techniques, "{}", desc.id);
        }
    }

    #[test]
    fn lesson_ids_are_the_course_ids() {
        let course = [
            "vertex-shadows",
            "projected-shadows",
            "shadow-volumes",
            "shadow-maps",
            "light-maps",
            "overview",
        ];
        for desc in LESSONS {
            assert!(course.contains(&desc.id), "{} is not a course id", desc.id);
            assert!(!desc.text_en.is_empty() && !desc.text_ru.is_empty());
        }
    }
}
