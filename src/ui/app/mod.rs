//! The desktop app (and, through eframe, the web canvas): lesson list, viewport,
//! controls and the lesson's text. The lesson renders into an offscreen texture that
//! egui shows (or, where it can, straight into egui's pass on the screen).
//!
//! In parts: this file holds the [`App`] and its frame (`eframe::App::ui`); the view
//! and its input are in `viewport`, the panels in `panels`, the keys in `shortcuts`,
//! what the page hears in `host`; when a frame is drawn is `crate::ui::schedule`'s.

mod host;
mod inspector;
mod panels;
mod shortcuts;
mod viewport;

pub use host::{DesktopHost, Host, Layout};
pub use panels::{backend_name, page_style};
pub use shortcuts::Shortcut;

use crate::course::lesson::State;
use crate::course::lessons::LESSONS;
use crate::course::stage::Stage;
use crate::gpu::{Gpu, ImagePipeline, Target};
use crate::i18n::{tr, Lang, Tr};
use crate::ui::controls::{controls_ui, Message};
use crate::ui::schedule::{Schedule, FRAME_BUDGET};
use host::Reported;
use panels::{panel_frame, show_panel};
use viewport::Viewport;

/// The most device pixels per CSS pixel the lesson's view is rendered at; the
/// image is filtered up to the screen beyond it. 2 because a shaded scene at 2×
/// and at 2.6× (a Pixel 7) look the same at arm's length, while 2.6× costs 1.7×
/// the pixels of every pass: a phone's GPU is the slowest the course runs on. egui's
/// text and controls are drawn at the screen's full ratio either way.
pub const RENDER_MAX_PPP: f32 = 2.0;

/// Below this canvas width (CSS px) the page's controls fold into a drawer under
/// the view (phones held upright); wider canvases (tablets, desktops) keep them
/// beside it.
pub const NARROW_WIDTH: f32 = 600.0;

/// The share of the canvas's height an open drawer takes.
const DRAWER_SHARE: f32 = 0.5;

/// How near (CSS px) a press must land to the light's dot to drag the light.
const LIGHT_GRAB_RADIUS: f32 = 28.0;

const LESSON: Tr = tr("Lesson", "Урок");
const CONTROLS: Tr = tr("Controls", "Управление");
const DRAG_HINT: Tr = tr(
    "Drag to orbit, scroll or pinch to zoom; drag the yellow dot to move the light.",
    "Тяните — вращение, колесо или щипок — масштаб; жёлтую точку — перенос источника света.",
);
const OPEN_DRAWER: Tr = tr("Controls", "Управление");
const HIDE_DRAWER: Tr = tr("Hide", "Скрыть");
const HIDE_PANEL: Tr = tr("« Hide", "« Скрыть");
const RENDERED_AT: Tr = tr("View rendered at", "Вид отрисован в");
const SHADER: Tr = tr("Shader", "Шейдер");
const EXERCISES: Tr = tr("Exercises", "Задания");
const AGREEMENT: Tr =
    tr("Agreement with the ray-traced truth, this view", "Совпадение с трассировкой лучей, этот вид");
const FALSE_SHADOW: Tr = tr("false shadow", "ложная тень");
const MISSED_SHADOW: Tr = tr("missed shadow", "пропущенная тень");
const SOFT_TRUTH: Tr =
    tr("Against the ray-traced area light", "Сравнение с трассированным протяжённым источником");
const FLOOR: Tr = tr("the floor", "пол");
const MEAN_ERROR: Tr = tr("mean visibility error", "средняя ошибка видимости");
const IN_PENUMBRA: Tr = tr("in the true penumbra", "в истинной полутени");
const SIGNED: Tr = tr("signed, + too light:", "со знаком, + светлее:");
const UMBRA_LIT: Tr = tr("umbra drawn lit", "полная тень показана освещённой");
const UMBRA_BRIGHT: Tr = tr("brighter than 0.2", "светлее 0,2");
const LIT_DARK: Tr = tr("lit drawn dark", "освещённое показано тёмным");
const SHOW_WRONG: Tr = tr(
    "Show the wrong pixels (against the ray tracer: red false shadow, blue missed)",
    "Показать неверные пиксели (против трассировки: красный — лишняя тень, синий — пропущенная)",
);
const MEASURING: Tr = tr("Measuring against the ray-traced truth…", "Сравнение с трассировкой лучей…");
const CAPPED: Tr = tr("px per CSS px; the screen has", "пикс. на CSS-пиксель; у экрана");
const TOO_SMALL: Tr =
    tr("The viewport is too small to draw into.", "Область просмотра слишком мала для рисования.");

/// Where the app runs, which decides its layout.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// The desktop window: lesson list, controls, viewport, text.
    Desktop,
    /// A lesson page: the text is the page's HTML; the canvas holds controls and viewport.
    Page,
    /// Embedded in slides: the viewport fills the canvas, controls fold away.
    Embed,
}

/// The two tabs of the controls panel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tab {
    Controls,
    Shader,
    Exercises,
}

pub struct App {
    gpu: Gpu,
    renderer: std::sync::Arc<egui::mutex::RwLock<egui_wgpu::Renderer>>,
    stage: Stage,
    lang: Lang,
    viewport: Option<Viewport>,
    /// When the view draws a frame: what it shows (the state at the view's size),
    /// slow work under way, a target left stale by a frame on the screen.
    schedule: Schedule<(State, u32, u32)>,
    /// Whether eframe's pass has the depth buffer the screen's draws need
    /// ([`App::draw_on_screen`]).
    screen: bool,
    /// This frame's view is drawn on the screen: the screen is cleared to the view's
    /// background, and the panels are filled with theirs ([`App::fill_panels`]).
    screen_frame: bool,
    /// The panels' fill for such frames, of the colour it was last built for.
    panel_fill: Option<std::sync::Arc<crate::gpu::screen::Fill>>,
    message: Message,
    mode: Mode,
    host: Box<dyn Host>,
    frames: u64,
    /// Whether the lesson's own figures were being measured last frame ([`crate::course::lesson::Lesson::work`]).
    lesson_working: bool,
    show_controls: bool,
    /// Whether `show_controls` was chosen (by the URL or the user); if not, the
    /// first frame folds the controls away on a narrow canvas.
    controls_chosen: bool,
    /// A drag that began on the light's dot moves the light, not the camera.
    dragging_light: bool,
    /// What the host was last told, so it hears only changes.
    reported: Reported,
    /// The Exercises tab: checks under way and verdicts.
    exercises: crate::ui::exercises_ui::ExercisesPanel,
    tab: Tab,
    /// The Shader tab's editor (`None`: the lesson has no shader of its own).
    editor: Option<crate::ui::shader_editor::ShaderEditor>,
    editor_rect: Option<egui::Rect>,
    /// The agreement figure the Shader tab shows.
    probe: crate::course::probe::Probe,
    /// The soft-shadows heatmap's texture, made of the probe's figure number `.0`.
    heat_texture: Option<(u64, egui::TextureHandle)>,
    /// "Show the wrong pixels": the probe's comparison of the view painted over it.
    pub(super) show_wrong: bool,
    wrong_texture: Option<(u64, egui::TextureHandle)>,
    /// The lesson's panel while it takes the view's place (the overview's plot),
    /// with the id of the lesson that made it.
    panel: Option<(&'static str, Box<dyn crate::course::panel::ViewPanel>)>,
    /// When the pointer last moved over the app (or a button or wheel was used)
    /// while a panel was shown: its work waits while the student interacts.
    panel_input: Option<web_time::Instant>,
    /// The panel's work's slice of each frame.
    panel_pacer: crate::ui::schedule::Pacer,
    /// What the host was last told of the panel: its items' places, its work's
    /// progress, the state it shows.
    reported_panel: (Vec<String>, String, Option<State>),
    /// The pixel inspector: pick mode and the pinned pixel.
    inspector: inspector::Inspector,
    /// Where the toggle button and the light's dot were drawn this frame.
    toggle: Option<egui::Rect>,
    light_dot: Option<egui::Pos2>,
    bench: Bench,
    /// The controls' Model section: a load under way, the open dialog.
    models: crate::ui::model_ui::ModelPanel,
    /// A bundled model's placement from a link (`model-scale=…`), kept while the
    /// page's loader fetches the model's file.
    pending_placement: Vec<(String, String)>,
    /// The screen's format (the benchmark copies its picture into one).
    screen_format: wgpu::TextureFormat,
    ctx: egui::Context,
}

/// The page's `?bench=N` (see `bench.rs`): asked for, then started once the view
/// has its size, then its median reported.
enum Bench {
    Idle,
    Wanted(usize, crate::ui::bench::Motion, crate::ui::bench::Finish),
    Running(crate::ui::bench::FrameBench),
}

impl App {
    #[cfg(not(target_arch = "wasm32"))]
    pub fn new(cc: &eframe::CreationContext<'_>, lesson: Option<&str>, lang: Lang) -> Result<Self, String> {
        cc.egui_ctx.set_fonts(crate::ui::fonts::embedded());
        Self::with(cc, lesson, lang, Mode::Desktop, Box::new(DesktopHost::in_config_folder()))
    }

    pub fn with(
        cc: &eframe::CreationContext<'_>,
        lesson: Option<&str>,
        lang: Lang,
        mode: Mode,
        host: Box<dyn Host>,
    ) -> Result<Self, String> {
        let rs = cc.wgpu_render_state.as_ref().ok_or("eframe started without wgpu; shadowlab needs it")?;
        // Dark everywhere: the viewport's background and the site are dark.
        cc.egui_ctx.set_theme(egui::Theme::Dark);
        let gpu = Gpu::new(&rs.adapter, rs.device.clone(), rs.queue.clone());
        let viewport_pipeline = ImagePipeline::new(&gpu, rs.target_format, None, true);
        rs.renderer.write().callback_resources.insert(viewport_pipeline);
        // A GPU validation error is a bug; in front of a user it is logged (on the web:
        // the console, where the browser tests look) instead of ending the app.
        gpu.device.on_uncaptured_error(std::sync::Arc::new(|e| log::error!("GPU error: {e}")));
        let desc = lesson.and_then(crate::course::lessons::find).unwrap_or(LESSONS[0]);
        let mut stage = Stage::new(&gpu, desc);
        stage.budget = Some(FRAME_BUDGET);
        let max_buffer_size = gpu.device.limits().max_buffer_size;
        let mut app = Self {
            renderer: rs.renderer.clone(),
            gpu,
            stage,
            lang,
            viewport: None,
            schedule: Schedule::default(),
            screen: false,
            screen_frame: false,
            panel_fill: None,
            message: Message::None,
            mode,
            host,
            frames: 0,
            lesson_working: false,
            show_controls: true,
            controls_chosen: false,
            dragging_light: false,
            reported: Default::default(),
            tab: Tab::Controls,
            editor: None,
            editor_rect: None,
            probe: Default::default(),
            heat_texture: None,
            show_wrong: false,
            wrong_texture: None,
            panel: None,
            reported_panel: Default::default(),
            panel_input: None,
            panel_pacer: Default::default(),
            inspector: Default::default(),
            exercises: Default::default(),
            toggle: None,
            light_dot: None,
            bench: Bench::Idle,
            models: crate::ui::model_ui::ModelPanel::for_device(max_buffer_size),
            pending_placement: Vec::new(),
            screen_format: rs.target_format,
            ctx: cc.egui_ctx.clone(),
        };
        app.open_editor();
        Ok(app)
    }

    /// The editor of the current lesson's shader, with the edit kept from last time.
    fn open_editor(&mut self) {
        let desc = self.stage.desc();
        self.editor = crate::ui::shader_editor::ShaderEditor::new(desc);
        if let (Some(editor), Some(text)) = (&mut self.editor, self.host.stored_shader(desc.id)) {
            editor.load(text);
        }
        if (self.tab == Tab::Shader && self.editor.is_none())
            || (self.tab == Tab::Exercises && desc.exercises.is_empty())
        {
            self.tab = Tab::Controls;
        }
        self.probe = Default::default();
        self.exercises = crate::ui::exercises_ui::ExercisesPanel::new(desc.exercises);
        let stored = self.host.stored_progress(desc.id);
        if let Some(note) = self.exercises.load(stored.as_deref(), desc.exercises.len()) {
            log::warn!("{}: {note}", desc.id);
        }
    }

    /// Keep the student's progress once it changed, with what the host kept meanwhile
    /// (the page's script adds the text's predictions), unless it was forgotten.
    fn keep_progress(&mut self) {
        let Some((record, forgot)) = self.exercises.take_record() else { return };
        let id = self.stage.desc().id;
        let count = self.stage.desc().exercises.len();
        let kept = || {
            let text = self.host.stored_progress(id)?;
            crate::state::progress::Progress::parse(&text, count, usize::MAX).ok()
        };
        let record = if forgot { record } else { record.union(kept().unwrap_or_default()) };
        self.host.store_progress(id, &record.text());
    }

    /// Use the device's compute shaders (where it has them, even a CPU's), or not:
    /// the page's `?compute=yes|no`; the lesson is built again with the choice.
    pub fn use_compute(&mut self, yes: bool) {
        self.gpu.compute = yes && self.gpu.can_compute;
        let lesson = (self.stage.desc().create)(&self.gpu);
        self.stage.set_lesson(lesson);
    }

    /// Open a tab of the controls panel (the page's `?tab=shader`).
    pub fn set_tab(&mut self, tab: Tab) {
        let available = match tab {
            Tab::Controls => true,
            Tab::Shader => self.editor.is_some(),
            Tab::Exercises => !self.stage.desc().exercises.is_empty(),
        };
        if available {
            self.tab = tab;
        }
    }

    /// Take a finished compile of the edited shader, and keep the edit.
    fn poll_editor(&mut self) {
        let Some(editor) = &mut self.editor else { return };
        if let Some(lesson) = editor.poll(&self.gpu, &self.ctx) {
            self.stage.set_lesson(lesson);
            self.schedule.invalidate();
        }
        if let Some(text) = editor.take_to_store() {
            self.host.store_shader(self.stage.desc().id, text.as_deref());
        }
    }

    /// eframe's pass has the screen's depth buffer (`gpu::screen`): the lesson may draw
    /// its frames straight into it where its passes are not timed on the GPU.
    /// Call before the first frame: the view's copy is rebuilt for that pass too.
    pub fn draw_on_screen(&mut self) {
        use crate::gpu::screen::screen_depth;
        let copy = screen_depth(false, wgpu::CompareFunction::Always);
        let pipeline = ImagePipeline::new(&self.gpu, self.screen_format, Some(copy), true);
        self.renderer.write().callback_resources.insert(pipeline);
        self.viewport = None;
        self.screen = true;
    }

    pub fn gpu(&self) -> &Gpu {
        &self.gpu
    }

    /// Apply settings (from a URL); refused ones are returned with their reason.
    /// A bundled model that is a file (`model=bunny`) is fetched by the host where
    /// it has a loader of its own (the page), with its placement kept until it comes.
    pub fn apply_settings(&mut self, pairs: &[(String, String)]) -> Vec<String> {
        let mut problems = Vec::new();
        let is_file =
            |v: &str| crate::truth::model::samples::SAMPLES.iter().any(|s| s.name == v && s.hash.is_some());
        let mut pairs = pairs.to_vec();
        if let Some((_, name)) = pairs.iter().find(|(k, v)| k == "model" && is_file(v)).cloned() {
            if !self.stage.desc().models {
                problems.push(format!(
                    "model={name} ignored: the {} lesson draws its own scene",
                    self.stage.desc().id
                ));
                pairs.retain(|(k, _)| !crate::course::state::MODEL_KEYS.contains(&k.as_str()));
            } else if self.host.load_model_file(&name) {
                #[cfg(target_arch = "wasm32")]
                self.models.begin(&name);
                let (placement, rest) = pairs
                    .into_iter()
                    .partition(|(k, _)| crate::course::state::MODEL_KEYS.contains(&k.as_str()));
                self.pending_placement = placement;
                self.pending_placement.retain(|(k, _)| k != "model");
                pairs = rest;
            }
        }
        for (k, v) in &pairs {
            match self.stage.state.apply(k, v) {
                Ok(Some(note)) => problems.push(note),
                Ok(None) => {}
                Err(e) => problems.push(format!("{k}={v} ignored: {e}")),
            }
        }
        problems
    }

    /// A state from the lesson itself (a preset link of its text, an exercise's
    /// solution) applied over the current one; a refusal is shown.
    fn apply_preset(&mut self, query: &str) {
        let pairs: Vec<(String, String)> = crate::course::lesson::query_pairs(query)
            .into_iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        for problem in self.apply_pairs(&pairs) {
            self.message = Message::Error(problem);
        }
    }

    /// State pairs applied as [`App::apply_settings`] does, and an `inspect=X,Y`
    /// among them pinning that pixel; what was refused, each with its reason.
    pub fn apply_pairs(&mut self, pairs: &[(String, String)]) -> Vec<String> {
        let pin_key = crate::course::inspect::PIN_KEY;
        let (pins, state): (Vec<_>, Vec<_>) = pairs.iter().cloned().partition(|(k, _)| k == pin_key);
        let mut problems = self.apply_settings(&state);
        for (_, value) in pins {
            match crate::course::inspect::Pick::parse(&value) {
                Ok(pick) if self.inspect_at(pick.x, pick.y) => {}
                Ok(_) => {
                    problems.push(format!("inspect={value} ignored: this lesson has no pixel inspector"))
                }
                Err(problem) => problems.push(problem),
            }
        }
        problems
    }

    /// Check exercise `n` (from 1) in the current state, as its Check button does;
    /// false where it has no such exercise or it is a question.
    pub fn check_exercise(&mut self, n: usize) -> bool {
        let started = n >= 1 && self.exercises.check(self.stage.desc().exercises, n - 1);
        self.request_frame();
        started
    }

    /// Answer question `n` (from 1) with option `k` (from 1) and reveal it.
    pub fn answer_exercise(&mut self, n: usize, k: usize) -> bool {
        let done = n >= 1 && k >= 1 && self.exercises.answer(self.stage.desc().exercises, n - 1, k - 1);
        self.request_frame();
        done
    }

    /// Back to the lesson's defaults (R, the embed API's `shadowlab:reset`).
    pub fn reset(&mut self) {
        self.apply_shortcut(Shortcut::Reset);
    }

    /// Draw a frame soon: the state changed from outside egui (the page's keys,
    /// the embed API). Not `request_repaint()`: egui answers that with two repaints
    /// ("to let things settle"); a delayed request gets one.
    pub fn request_frame(&self) {
        self.ctx.request_repaint_after(web_time::Duration::from_millis(1));
    }

    pub fn state(&self) -> &State {
        &self.stage.state
    }

    pub fn set_show_controls(&mut self, show: bool) {
        self.show_controls = show;
        self.controls_chosen = true;
    }

    /// The state in words (the canvas's description for screen readers): the
    /// lesson, the light, the receiver, the resolution and the lesson's figures.
    pub fn description(&self) -> String {
        let state = &self.stage.state;
        let common = &state.common;
        let lang = self.lang;
        let v = crate::state::params::format_vec3;
        let mut text = format!(
            "{}. {}: {}. {}: {}.",
            self.stage.desc().title.get(lang),
            crate::ui::controls::LIGHT.get(lang),
            v(common.light),
            crate::ui::controls::NORMAL.get(lang),
            v(common.plane_normal),
        );
        if let Some((spec, res)) = state.resolution() {
            text.push_str(&format!(" {}: {res}.", spec.label.get(lang)));
        }
        for line in self.stage.status(lang) {
            text.push(' ');
            text.push_str(line.trim_end_matches('.'));
            text.push('.');
        }
        text
    }

    /// Time `frames` frames of the lesson back to back, each waited for by `finish`,
    /// once the view has its size, and report their median to the host.
    pub fn start_bench(
        &mut self,
        frames: usize,
        motion: crate::ui::bench::Motion,
        finish: crate::ui::bench::Finish,
    ) {
        self.bench = Bench::Wanted(frames, motion, finish);
    }

    /// Pin the pixel at (x, y), fractions of the view (the embed API's
    /// `shadowlab:inspect`); `false` outside the view or in a lesson without an
    /// inspector. Its explanation goes to the host with the next frame.
    pub fn inspect_at(&mut self, x: f32, y: f32) -> bool {
        let Some(pick) = crate::course::inspect::Pick::new(x, y) else { return false };
        if self.stage.desc().inspect.is_none() {
            return false;
        }
        self.inspector.pin = Some(pick);
        self.request_frame();
        true
    }

    /// The page's loader began parsing `name` (a dropped or picked file, a linked
    /// sample): the Model section shows it loading.
    #[cfg(target_arch = "wasm32")]
    pub fn model_loading(&mut self, name: &str) {
        self.models.begin(name);
        self.request_frame();
    }

    /// A load of `name` ended: its triangles into the lesson (with a linked
    /// sample's placement), or the sentence that refuses it, shown in the controls.
    pub fn model_loaded(
        &mut self,
        name: &str,
        loaded: Result<crate::truth::model::Model, crate::truth::model::ModelError>,
    ) {
        self.models.finish(name, loaded, &mut self.stage.state, &mut self.message);
        let placement = std::mem::take(&mut self.pending_placement);
        if self.stage.state.model.is_some() {
            for problem in self.apply_settings(&placement) {
                self.message = Message::Error(problem);
            }
        }
        self.schedule.invalidate();
        self.request_frame();
    }

    /// Another lesson in the same window (the desktop's lesson list, the embed API).
    /// The light, the plane and the camera stay where they were, and the model in a
    /// lesson that takes one.
    pub fn switch_lesson(&mut self, id: &str) {
        if let Some(desc) = crate::course::lessons::find(id).filter(|d| d.id != self.stage.desc().id) {
            let common = self.stage.state.common;
            let model = self.stage.state.model.take();
            self.stage = Stage::new(&self.gpu, desc);
            self.stage.budget = Some(FRAME_BUDGET);
            // Keep where the learner put the light, plane and camera across lessons,
            // and their model, in every lesson that takes one.
            self.stage.state.common = common;
            if desc.models {
                self.stage.state.model = model;
            }
            if desc.inspect.is_none() {
                self.inspector.leave();
            }
            self.schedule.invalidate();
            self.message = Message::None;
            self.open_editor();
        }
    }
}

const BACKEND: Tr = tr("Backend", "Бэкенд");
const SHORTCUTS: Tr = tr(
    "Keys: arrows / PgUp / PgDn move the light, [ ] resolution, H controls, R reset.",
    "Клавиши: стрелки / PgUp / PgDn — свет, [ ] — разрешение, H — панель, R — сброс.",
);
const SHOW_CONTROLS: Tr = tr("Show controls (H)", "Показать панель (H)");

impl eframe::App for App {
    /// The page reaches the app through this (its key listener, `web.rs`).
    #[cfg(target_arch = "wasm32")]
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(&mut *self)
    }

    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        if self.screen_frame {
            let c = crate::gpu::screen::SCREEN_CLEAR;
            [c.r as f32, c.g as f32, c.b as f32, 1.0]
        } else {
            visuals.panel_fill.to_normalized_gamma_f32()
        }
    }

    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let canvas = ui.max_rect();
        let drawer = canvas.width() < NARROW_WIDTH;
        self.toggle = None;
        self.light_dot = None;
        self.editor_rect = None;
        self.screen_frame = false;
        let mut panels = Vec::new();
        self.poll_editor();
        self.poll_timings();
        #[cfg(not(target_arch = "wasm32"))]
        {
            // A dropped file starts loading, and a finished load lands, whichever
            // tab the controls show.
            self.models.take_dropped(ui.ctx());
            self.models.poll(ui.ctx(), &mut self.stage.state, &mut self.message);
        }
        // The Shader tab has its own, wider panel (code lines are long).
        let (panel_id, panel_share) =
            if self.tab == Tab::Shader { ("shader", 0.6) } else { ("controls", 0.42) };
        match self.mode {
            Mode::Desktop => {
                let panel = panel_frame(ui.style());
                show_panel(egui::Panel::top("top").frame(panel), ui, &mut panels, |ui| self.top_bar_ui(ui));
                let controls = egui::Panel::left(panel_id)
                    .frame(panel)
                    .default_size(if self.tab == Tab::Shader { 560.0 } else { 310.0 })
                    .resizable(true);
                show_panel(controls, ui, &mut panels, |ui| self.controls_panel_ui(ui, false));
                // The lesson's text (on a page it is the page's HTML instead).
                #[cfg(not(target_arch = "wasm32"))]
                {
                    let text = egui::Panel::right("text")
                        .frame(panel)
                        .default_size(440.0)
                        .max_size(560.0)
                        .resizable(true);
                    let (preset, predicted) = show_panel(text, ui, &mut panels, |ui| {
                        egui::ScrollArea::vertical()
                            .show(ui, |ui| {
                                crate::ui::markdown::markdown_ui(
                                    ui,
                                    self.stage.desc().text(self.lang),
                                    self.lang,
                                )
                            })
                            .inner
                    });
                    if let Some(n) = predicted {
                        self.exercises.predicted(n);
                    }
                    // A preset link in the text: the lesson in that state.
                    if let Some(query) = preset {
                        self.apply_preset(&query);
                    }
                }
            }
            Mode::Page | Mode::Embed => {
                self.shortcuts(ui.ctx());
                if !self.controls_chosen {
                    // A phone held upright: the scene first, the controls folded away.
                    self.set_show_controls(!drawer);
                }
                if self.show_controls && drawer {
                    let bottom = egui::Panel::bottom("drawer")
                        .frame(panel_frame(ui.style()))
                        .exact_size((canvas.height() * DRAWER_SHARE).round());
                    show_panel(bottom, ui, &mut panels, |ui| self.controls_panel_ui(ui, true));
                } else if self.show_controls {
                    let width = match (self.tab, self.mode) {
                        (Tab::Shader, _) => (canvas.width() * 0.5).max(290.0),
                        (_, Mode::Embed) => 250.0,
                        _ => 290.0,
                    };
                    // The scene keeps most of a tablet's canvas.
                    let widest = (canvas.width() * panel_share).max(width);
                    let controls = egui::Panel::left(panel_id)
                        .frame(panel_frame(ui.style()))
                        .default_size(width)
                        .max_size(widest)
                        .resizable(true);
                    show_panel(controls, ui, &mut panels, |ui| self.controls_panel_ui(ui, false));
                }
            }
        }
        let mut view = egui::Rect::NOTHING;
        egui::CentralPanel::default().frame(egui::Frame::NONE).show(ui, |ui| {
            view = ui.max_rect();
            if self.mode != Mode::Desktop && !self.show_controls {
                // A button to bring the controls back, over the view: top left beside
                // a wide view, bottom left (under the thumb) on a phone.
                let (label, at) = if drawer {
                    (OPEN_DRAWER.get(self.lang).to_string(), view.left_bottom() + egui::vec2(8.0, -8.0))
                } else {
                    (SHOW_CONTROLS.get(self.lang).to_string(), view.min + egui::vec2(8.0, 8.0))
                };
                let anchor = if drawer { egui::Align2::LEFT_BOTTOM } else { egui::Align2::LEFT_TOP };
                egui::Area::new(egui::Id::unique("show-controls"))
                    .pivot(anchor)
                    .fixed_pos(at)
                    .order(egui::Order::Foreground)
                    .show(ui.ctx(), |ui| {
                        let button = ui.button(label);
                        self.toggle = Some(button.rect);
                        if button.clicked() {
                            self.set_show_controls(true);
                        }
                    });
            }
            self.viewport_ui(ui)
        });
        self.fill_panels(panels, ui.visuals().panel_fill);
        if self.mode != Mode::Desktop {
            self.report(canvas, view, drawer);
        }
        // Keep pumping wgpu callbacks (the benchmark's completion signals).
        if let Err(e) = self.gpu.device.poll(wgpu::PollType::Poll) {
            log::warn!("polling the GPU: {e}");
        }
    }
}

/// Ask eframe's device for timestamp queries where the adapter has them, so the
/// panel can show GPU time per pass (WebGPU, Vulkan; WebGL2 has none).
pub fn request_pass_timing(config: &mut egui_wgpu::WgpuConfiguration) {
    if let egui_wgpu::WgpuSetup::CreateNew(setup) = &mut config.wgpu_setup {
        let base = setup.device_descriptor.clone();
        setup.device_descriptor = std::sync::Arc::new(move |adapter| {
            let mut descriptor = base(adapter);
            descriptor.required_features |= adapter.features() & crate::gpu::TIMESTAMP_FEATURE;
            descriptor
        });
    }
}

/// Open the desktop window.
#[cfg(not(target_arch = "wasm32"))]
pub fn run_native(lesson: Option<&str>, lang: Lang, model: Option<std::path::PathBuf>) -> anyhow::Result<()> {
    let mut options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default().with_inner_size([1440.0, 860.0]).with_title("shadowlab"),
        renderer: eframe::Renderer::Wgpu,
        ..Default::default()
    };
    request_pass_timing(&mut options.wgpu_options);
    let lesson = lesson.map(str::to_owned);
    eframe::run_native(
        "shadowlab",
        options,
        Box::new(move |cc| {
            let mut app = App::new(cc, lesson.as_deref(), lang)?;
            if let Some(path) = &model {
                app.models.load_path(path);
            }
            // A lost device (a driver reset) cannot be recreated under eframe's
            // renderer: say so and end, rather than draw nothing or crash.
            app.gpu().device.set_device_lost_callback(|reason, message| {
                // `Destroyed` is our own doing (the device dropped at exit).
                if reason == wgpu::DeviceLostReason::Destroyed {
                    return;
                }
                eprintln!(
                    "error: the GPU device was lost ({reason:?}: {message}); shadowlab has to close. Start it again."
                );
                std::process::exit(1);
            });
            Ok(Box::new(app))
        }),
    )
    .map_err(|e| anyhow::anyhow!("cannot open the window: {e}"))
}
