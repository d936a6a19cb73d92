//! The lesson abstraction: the [`Lesson`] trait (render a state into a target),
//! its registry row [`LessonDesc`], and [`State`], the plain data every control
//! sets. A lesson is one folder, `lessons/<id>/` (its code, shaders and texts),
//! and one row of [`crate::course::lessons::LESSONS`].

use crate::gpu::shaders::Shader;
use crate::gpu::{Gpu, Out, Recorded, SceneGpu};
use crate::i18n::{Lang, Tr};
use crate::state::params::{format_vec3, Spec};
use crate::truth::scene::{ReceiverDesc, Scene};
use glam::Mat4;

pub use super::state::{Change, LessonRef, State, COMMON_KEYS};
/// An exercise on a lesson's state (`crate::state::exercise`).
pub type Exercise = crate::state::exercise::Exercise<State, crate::course::inspect::Inspection>;
/// How an exercise on a lesson's state is decided.
pub type Check = crate::state::exercise::Check<State, crate::course::inspect::Inspection>;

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

    /// The bytes the technique keeps for its shadows in a `view`-sized frame (its
    /// map's texels, its light map and atlas, its per-vertex visibility, the
    /// stencil it counts in), the trade-off plot's memory axis; 0: nothing of its own.
    fn memory_bytes(&self, _view: (u32, u32)) -> u64 {
        0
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

    /// Work that draws nothing, done between frames while the controls are shown
    /// (the cascades lesson's figures against the ray tracer; the shadow-volumes
    /// lesson's counts read back from the GPU): for the
    /// current `state` and `scene`, for about `budget` of CPU time. True while more
    /// remains: the app asks again the next frame, without drawing the view again.
    fn work(
        &mut self,
        _state: &State,
        _scene: &crate::truth::scene::Scene,
        _budget: web_time::Duration,
    ) -> bool {
        false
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
    /// The surface under the pixel the inspector has pinned, if any: a lesson may
    /// mark what the inspector talks about (the light map's texel).
    pub pinned: Option<crate::course::inspect::Surface>,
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

/// A lesson's figures for the desktop app's text panel: SVG files beside its
/// `mod.rs`, by name, embedded in the native build only (the site serves the files
/// themselves; the wasm has no text panel).
#[macro_export]
macro_rules! lesson_figures {
    ($($file:literal),* $(,)?) => {
        if cfg!(target_arch = "wasm32") {
            &[]
        } else {
            &[$(($file, include_bytes!($file) as &[u8])),*]
        }
    };
}

/// Where a lesson stands in the course: one of the lecture's (its five techniques and
/// their comparison, in the lecture's order), or one past it. The landing page, the
/// decks, the tests and the benchmark read it from the registry
/// (`shadowlab lessons --json`), never from a list of ids of their own.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    Lecture,
    Beyond,
}

impl Part {
    /// The word the registry's JSON uses.
    pub const fn key(self) -> &'static str {
        match self {
            Part::Lecture => "lecture",
            Part::Beyond => "beyond",
        }
    }
}

/// One row of the registry. A lesson writes what it has and takes the rest from
/// [`LessonDesc::new`]: `LessonDesc { shaders: &[SHADER], ..LessonDesc::new(id,
/// title, || Settings::SPECS, |gpu| Box::new(MyLesson::new(gpu))) }`.
pub struct LessonDesc {
    pub id: &'static str,
    pub title: Tr,
    /// The lecture's lesson or one past it ([`LessonDesc::new`]: past it).
    pub part: Part,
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
    /// States `shadowlab bench` times at each of those sizes besides the default
    /// (the soft-shadows lesson's five methods), each line with its GPU time per pass.
    pub bench_states: &'static [&'static str],
    /// The lesson's WGSL files, each compiled after the shared prelude.
    pub shaders: &'static [Shader],
    /// Whether [`Lesson::render`] records its camera pass as draws (one pass and its
    /// overlays), which the stage can place on the screen: the page then asks eframe
    /// for the depth buffer those draws need.
    pub on_screen: bool,
    pub text_en: &'static str,
    pub text_ru: &'static str,
    /// The SVG figures its texts show (`![…](../figures/NAME.svg)`), by file name
    /// ([`lesson_figures!`](crate::lesson_figures)): the desktop app draws them.
    pub figures: &'static [(&'static str, &'static [u8])],
    /// How the technique appears as a tile of the overview; `None`: it does not.
    pub overview: Option<OverviewEntry>,
    /// How the lesson appears on the course's landing page.
    pub card: Card,
    /// What a student does in the lesson, each decided by the truth.
    pub exercises: &'static [Exercise],
    /// The technique's arithmetic at one pixel, on the CPU (`lessons/<id>/inspect.rs`,
    /// see [`crate::course::inspect`]); `None`: the lesson has no pixel inspector.
    pub inspect: Option<crate::course::inspect::Inspector>,
    /// The lesson's light as an area (the soft-shadows lesson): its truth is then the
    /// share of that light each pixel sees, and a pixel counts as lit at half or more.
    pub area_light: Option<fn(&State, &Scene) -> crate::truth::area::AreaLight>,
    /// Settings that change only what is painted over the view (the soft-shadows
    /// lesson's error heatmap), not the shadows: the probe's figure of a state holds
    /// whatever they are, so turning one on measures nothing again.
    pub view_only: &'static [&'static str],
    /// Whether the signed error against the area light's truth is painted over the
    /// view in this state (the soft-shadows lesson's heatmap): the shell measures
    /// the view and paints it; `None`: never.
    pub heatmap: Option<fn(&State) -> bool>,
    /// A panel that takes the view's place in some states (the overview's trade-off
    /// plot), drawn by the shell: [`crate::course::panel`].
    pub panel: Option<crate::course::panel::PanelDesc>,
    /// A subcommand of the CLI the lesson brings (the overview's `tradeoff`):
    /// [`crate::course::command`].
    #[cfg(not(target_arch = "wasm32"))]
    pub command: Option<crate::course::command::LessonCommand>,
    /// The scene the lesson's receiver asks for: the lecture's demo, or the cascades
    /// lesson's large scene. Called only when the receiver changes.
    pub scene: fn(ReceiverDesc) -> Scene,
    /// The lesson's light as a sun (the cascades lesson): the unit vector toward it,
    /// which its truth traces as parallel rays; `None`: the point or area light.
    pub sun: Option<fn(&State) -> glam::Vec3>,
    /// The lesson's own camera for an image of the given aspect (the cascades
    /// lesson's walk along its path); `None`: the state's orbit camera.
    pub view: Option<fn(&State, f32) -> Mat4>,
    /// What the lesson moves by itself each frame, given the seconds since the last
    /// (the cascades' walk while it plays); `true`: the state changed, draw again.
    pub animate: Option<fn(&mut State, f32) -> bool>,
    /// Whether a loaded model may take the occluders' place (`model=`, a dropped
    /// file); `false`: the lesson's scene is its own (the cascades' field).
    pub models: bool,
    /// Settings that shape the demo's own occluders (the sphere's segments, the
    /// stacked plate, a camera preset aimed at the sphere): with a model in their
    /// place they do nothing, and the controls show them disabled, saying why.
    pub demo_only: &'static [&'static str],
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
    /// The technique's variants the trade-off plot draws as curves of their own
    /// (a shadow map's filters, the volumes' counting), each the settings that make
    /// it over the tile's state; empty: one curve, the tile's state.
    pub variants: &'static [Variant],
}

/// A variant of a technique on the overview's trade-off plot: its name in the CSV
/// and the legend, and the settings (`key`, typed value) that make it.
pub struct Variant {
    pub name: &'static str,
    pub set: &'static [(&'static str, crate::state::params::Value)],
}

impl LessonDesc {
    /// A row with what every lesson must say (its id, title, settings and GPU side)
    /// and the defaults for the rest: the standard receiver, nothing to keep in
    /// step, no buttons, no shaders of its own, its camera pass recorded as draws
    /// (`on_screen`), no text, no tile in the overview, an empty card, no exercises,
    /// no pixel inspector.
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
            part: Part::Beyond,
            actions: &[],
            bench_res: &[],
            bench_states: &[],
            shaders: &[],
            on_screen: true,
            text_en: "",
            text_ru: "",
            figures: &[],
            overview: None,
            card: Card { thumbnail: "", outcome: Tr::new("", ""), pros: &[], cons: &[] },
            exercises: &[],
            inspect: None,
            area_light: None,
            view_only: &[],
            heatmap: None,
            panel: None,
            #[cfg(not(target_arch = "wasm32"))]
            command: None,
            scene: Scene::demo,
            sun: None,
            view: None,
            animate: None,
            models: true,
            demo_only: &[],
        }
    }

    /// Whether the lesson paints its error heatmap over the view in `state`.
    pub fn heatmap_on(&self, state: &State) -> bool {
        self.heatmap.is_some_and(|on| on(state))
    }

    /// Whether the lesson's panel takes the view's place in `state`.
    pub fn panel_shown(&self, state: &State) -> bool {
        self.panel.as_ref().is_some_and(|panel| (panel.shown)(state))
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

    /// The scene `state` asks for (its receiver, then the lesson's scene of it).
    pub fn scene_of(&self, state: &State) -> Scene {
        (self.scene)(self.receiver_of(state))
    }

    /// The receiver `state` asks for, with its model where it has one: what its
    /// scene is built from, and the key of everything kept per scene.
    pub fn receiver_of(&self, state: &State) -> ReceiverDesc {
        ReceiverDesc { model: state.model.clone(), ..(self.receiver)(state) }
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
        if self.models {
            line.push_str(" model=none model-scale=1 model-height=0 model-yaw=0");
        }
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
        s.model = overview.model.clone();
        for (spec, key) in entry.shared {
            if let Some(v) = overview.value(spec.key) {
                s.set_value(key, v);
            }
        }
        (entry.tile)(&mut s);
        Some(s)
    }
}

impl State {
    /// The ray tracer of this state's view at `width × height`: the point light, or
    /// the lesson's area light (`LessonDesc::area_light`).
    pub fn tracer(&self, scene: &Scene, width: u32, height: u32) -> crate::truth::reference::Tracer {
        use crate::truth::reference::{Tracer, TruthMesh};
        let clip = self.clip_from_world(width, height);
        Tracer::new(&TruthMesh::from_scene(scene), clip, self.truth_light(scene), width, height)
    }

    /// The light the truth traces for this state: the lesson's sun, its area light
    /// counted over [`REFERENCE_SAMPLES`](crate::truth::area::REFERENCE_SAMPLES), or
    /// the point light.
    pub fn truth_light(&self, scene: &Scene) -> crate::truth::area::SampledLight {
        use crate::truth::area::{SampledLight, REFERENCE_SAMPLES};
        if let Some(sun) = self.desc().sun {
            return SampledLight::sun(sun(self));
        }
        match self.desc().area_light {
            Some(area) => SampledLight::new(area(self, scene), REFERENCE_SAMPLES),
            None => SampledLight::point(self.common.light),
        }
    }
}

/// No derived values to keep in step.
pub fn no_normalize(_: &State, _: &mut State) {}

/// The standard receiver: the plane of the controls, 10 units across, two triangles.
pub fn default_receiver(state: &State) -> ReceiverDesc {
    ReceiverDesc { plane: state.common.plane(), ..ReceiverDesc::default() }
}
