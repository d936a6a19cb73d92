//! The desktop app (and, through eframe, the web canvas): lesson list, viewport,
//! controls and the lesson's text. The lesson renders into an offscreen texture
//! that egui shows as an image, the same render path as the CLI and the tests.

use crate::gpu::{Gpu, ImagePipeline, Target};
use crate::i18n::{tr, Lang, Tr};
use crate::lesson::State;
use crate::lessons::LESSONS;
use crate::stage::Stage;
use crate::ui::{controls_ui, Message};

/// How soon the panel shows newly arrived GPU times. Not at once: on a CPU
/// rasteriser a repaint costs as much as a lesson's frame, and a key press or drag
/// within this time shows them anyway.
const TIMINGS_REFRESH: web_time::Duration = web_time::Duration::from_millis(250);

/// CPU time a frame may give slow lesson work (bakes), so dragging stays smooth.
pub const FRAME_BUDGET: web_time::Duration = web_time::Duration::from_millis(12);

/// The most CPU time a frame gives slow work that goes on for a state that has not
/// changed since the last frame (see [`App::slow_work_budget`]).
const SETTLING_BUDGET: web_time::Duration = web_time::Duration::from_millis(48);

/// For this long after the state last changed, the learner counts as still changing
/// things (keys repeating, a drag going on): see [`settling_delay`].
const INTERACTING: web_time::Duration = web_time::Duration::from_millis(300);

/// While the learner is changing things, unfinished slow work waits this long before
/// its next frame. A frame of unfinished work is a whole frame for the GPU to draw
/// and show again (on SwiftShader 50 to 60 ms for light maps); drawn back to back,
/// they queue ahead of the next key press's frame, which then waits for them (light
/// maps: two such frames a press, 150 ms of GPU work a press, 190 ms from a key press
/// to its frame; 130 ms with the pause).
const SETTLING_PAUSE: web_time::Duration = web_time::Duration::from_millis(60);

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

/// What the surroundings want to hear about (the web page's DOM; nothing on desktop).
pub trait Host {
    /// A frame was rendered; `frame` counts them from 1.
    fn rendered(&mut self, _frame: u64, _state: &State) {}
    /// A link (web) or command line (desktop) that reproduces `state`, drawn with
    /// the edited `shader` if there is one.
    fn share(&self, state: &State, shader: Option<&str>) -> String {
        let mut cmd = format!("shadowlab render --lesson {} --out {}.png", state.id(), state.id());
        for (k, v) in state.to_pairs() {
            cmd.push_str(&format!(" --set {k}={v}"));
        }
        if shader.is_some() {
            // The edit itself is in the Shader tab: save it to a file to pass it on.
            cmd.push_str(" --shader edited.wgsl");
        }
        cmd
    }
    /// Where the share text went, for the button's label.
    fn share_label(&self) -> Tr {
        tr("Copy command line", "Копировать командную строку")
    }
    /// A requested benchmark finished.
    fn bench_done(&mut self, _median_ms: f64) {}
    /// New frame timings (after a frame, and when its GPU times arrive).
    fn timings(&mut self, _times: &crate::stage::FrameTimes) {}
    /// Where things are on the canvas, when that changes (the page's tests and
    /// automation find the controls by it).
    fn layout(&mut self, _layout: &Layout) {}
    /// The state in words, for screen readers, when it changes.
    fn describe(&mut self, _text: &str) {}
    /// The edit of `lesson`'s shader kept from an earlier visit (the page: local
    /// storage; the URL's `#shader=`).
    fn stored_shader(&self, _lesson: &str) -> Option<String> {
        None
    }
    /// Keep `text` as the edit of `lesson`'s shader (`None`: forget it).
    fn store_shader(&mut self, _lesson: &str, _text: Option<&str>) {}
    /// The Shader tab's state, when it changes: `status` is "built-in", "compiling",
    /// "edited" or "error"; `problems` one "LINE:COL: message" each; `agreement` the
    /// truth probe's figure (0..1) where measured.
    fn shader_report(&mut self, _status: &str, _problems: &[String], _agreement: Option<f64>) {}
    /// The Exercises tab's verdicts, when they change (`1=met;2=not-met;3=-;4=right`).
    fn exercise_report(&mut self, _report: &str) {}
}

/// The two tabs of the controls panel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tab {
    Controls,
    Shader,
    Exercises,
}

/// Where the app put things, in CSS px (egui points) from the canvas's top left.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// The lesson's view.
    pub view: egui::Rect,
    /// The whole canvas.
    pub canvas: egui::Rect,
    pub controls_open: bool,
    /// The drawer under the view (narrow canvases) rather than a panel beside it.
    pub drawer: bool,
    /// The button that opens or hides the controls.
    pub toggle: Option<egui::Rect>,
    /// The first slider of the controls (the light's x), while they are open.
    pub first_slider: Option<egui::Rect>,
    /// The view's render target, in pixels.
    pub render_size: [u32; 2],
    /// The light's dot, where it is in view.
    pub light: Option<egui::Pos2>,
    pub tab: Tab,
    /// The shader editor's text area and its Reset button, while shown.
    pub editor: Option<egui::Rect>,
    pub reset: Option<egui::Rect>,
    /// The last frame was drawn straight into the screen's pass, not into the view's
    /// target (see `gpu/screen.rs`).
    pub on_screen: bool,
}

impl Default for Layout {
    fn default() -> Self {
        Self {
            view: egui::Rect::NOTHING,
            canvas: egui::Rect::NOTHING,
            controls_open: false,
            drawer: false,
            toggle: None,
            first_slider: None,
            render_size: [0, 0],
            light: None,
            tab: Tab::Controls,
            editor: None,
            reset: None,
            on_screen: false,
        }
    }
}

pub struct DesktopHost;
impl Host for DesktopHost {}

struct Viewport {
    target: Target,
    /// The target's colour, bound for [`ViewportPaint`].
    image: wgpu::BindGroup,
}

/// Draws the lesson's image inside egui's pass, texel for texel, with
/// `shaders/image.wgsl` (in egui's callback resources). Not an `egui::Image`: egui's
/// shader samples, converts gamma twice, dithers and blends every pixel, which on a
/// CPU rasteriser (SwiftShader, lavapipe) cost more than most lessons' own passes.
struct ViewportPaint {
    image: wgpu::BindGroup,
    /// Filter bilinearly: the image has fewer pixels than the rectangle.
    smooth: bool,
}

impl egui_wgpu::CallbackTrait for ViewportPaint {
    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        if let Some(pipeline) = resources.get::<ImagePipeline>() {
            if self.smooth {
                pipeline.draw_smooth(pass, &self.image);
            } else {
                pipeline.draw(pass, &self.image);
            }
        }
    }
}

/// Draws inside egui's pass, on the surface itself, which this frame is cleared to
/// the view's background ([`App::clear_color`]): the lesson's draws
/// ([`Stage::render_on_screen`]), or a panel's fill ([`App::fill_panels`]).
struct ScreenPaint {
    draws: crate::gpu::screen::ScreenDraws,
}

impl egui_wgpu::CallbackTrait for ScreenPaint {
    fn paint(
        &self,
        info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        _resources: &egui_wgpu::CallbackResources,
    ) {
        let px = info.viewport_in_pixels();
        (self.draws)(pass, [px.left_px as f32, px.top_px as f32, px.width_px as f32, px.height_px as f32]);
    }
}

/// Where a panel's background goes: a shape reserved under its contents, the painter
/// of the panel's layer that fills it in, and the panel's rectangle.
type PanelSlot = (egui::Painter, egui::layers::ShapeIdx, egui::Rect);

/// Show `panel` with its background reserved in `panels` (see [`App::fill_panels`]).
fn show_panel<R>(
    panel: egui::Panel,
    ui: &mut egui::Ui,
    panels: &mut Vec<PanelSlot>,
    add_contents: impl FnOnce(&mut egui::Ui) -> R,
) -> R {
    let shown = panel.show(ui, |ui| {
        let slot = (ui.painter().clone(), ui.painter().add(egui::Shape::Noop));
        (slot, add_contents(ui))
    });
    let ((painter, idx), inner) = shown.inner;
    panels.push((painter, idx, shown.response.rect));
    inner
}

/// The Shader tab's report: status, problems, agreement.
type ShaderReport = (String, Vec<String>, Option<f64>);
/// What the host was last told: the layout, the description, the Shader tab's
/// report, the exercises' verdicts.
type Reported = (Layout, String, ShaderReport, String);

pub struct App {
    gpu: Gpu,
    renderer: std::sync::Arc<egui::mutex::RwLock<egui_wgpu::Renderer>>,
    stage: Stage,
    lang: Lang,
    viewport: Option<Viewport>,
    /// What the view currently shows; a frame is rendered only when this changes.
    shown: Option<(State, u32, u32)>,
    /// The frame of `shown` was drawn on the screen, not into the view's target, which
    /// the next repaint of the same state fills first (see [`App::viewport_ui`]).
    target_stale: bool,
    /// Whether eframe's pass has the depth buffer the screen's draws need
    /// ([`App::draw_on_screen`]).
    screen: bool,
    /// This frame's view is drawn on the screen: the screen is cleared to the view's
    /// background, and the panels are filled with theirs ([`App::fill_panels`]).
    screen_frame: bool,
    /// The panels' fill for such frames, of the colour it was last built for.
    panel_fill: Option<std::sync::Arc<crate::gpu::screen::Fill>>,
    /// The state whose slow work (a bake, the overview's truth) the last rendered
    /// frame left unfinished, and when that frame began (see `slow_work_budget`).
    settling: Option<(State, web_time::Instant)>,
    /// When the rendered state last changed (see [`INTERACTING`]).
    changed_at: Option<web_time::Instant>,
    message: Message,
    mode: Mode,
    host: Box<dyn Host>,
    frames: u64,
    show_controls: bool,
    /// Whether `show_controls` was chosen (by the URL or the user); if not, the
    /// first frame folds the controls away on a narrow canvas.
    controls_chosen: bool,
    /// A drag that began on the light's dot moves the light, not the camera.
    dragging_light: bool,
    /// What the host was last told, so it hears only changes.
    reported: Reported,
    /// The Exercises tab: checks under way and verdicts.
    exercises: crate::exercises_ui::ExercisesPanel,
    tab: Tab,
    /// The Shader tab's editor (`None`: the lesson has no shader of its own).
    editor: Option<crate::shader_editor::ShaderEditor>,
    editor_rect: Option<egui::Rect>,
    /// The agreement figure the Shader tab shows.
    probe: crate::probe::Probe,
    /// Where the toggle button and the light's dot were drawn this frame.
    toggle: Option<egui::Rect>,
    light_dot: Option<egui::Pos2>,
    bench: Bench,
    /// The screen's format (the benchmark copies its picture into one).
    screen_format: wgpu::TextureFormat,
    ctx: egui::Context,
}

/// The page's `?bench=N` (see `bench.rs`): asked for, then started once the view
/// has its size, then its median reported.
enum Bench {
    Idle,
    Wanted(usize, crate::bench::Motion, crate::bench::Finish),
    Running(crate::bench::FrameBench),
}

impl App {
    #[cfg(not(target_arch = "wasm32"))]
    pub fn new(cc: &eframe::CreationContext<'_>, lesson: Option<&str>, lang: Lang) -> Result<Self, String> {
        cc.egui_ctx.set_fonts(crate::fonts::embedded());
        Self::with(cc, lesson, lang, Mode::Desktop, Box::new(DesktopHost))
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
        let desc = lesson.and_then(crate::lessons::find).unwrap_or(LESSONS[0]);
        let mut stage = Stage::new(&gpu, desc);
        stage.budget = Some(FRAME_BUDGET);
        let mut app = Self {
            renderer: rs.renderer.clone(),
            gpu,
            stage,
            lang,
            viewport: None,
            shown: None,
            target_stale: false,
            screen: false,
            screen_frame: false,
            panel_fill: None,
            settling: None,
            changed_at: None,
            message: Message::None,
            mode,
            host,
            frames: 0,
            show_controls: true,
            controls_chosen: false,
            dragging_light: false,
            reported: Default::default(),
            tab: Tab::Controls,
            editor: None,
            editor_rect: None,
            probe: Default::default(),
            exercises: Default::default(),
            toggle: None,
            light_dot: None,
            bench: Bench::Idle,
            screen_format: rs.target_format,
            ctx: cc.egui_ctx.clone(),
        };
        app.open_editor();
        Ok(app)
    }

    /// The editor of the current lesson's shader, with the edit kept from last time.
    fn open_editor(&mut self) {
        let desc = self.stage.desc();
        self.editor = crate::shader_editor::ShaderEditor::new(desc);
        if let (Some(editor), Some(text)) = (&mut self.editor, self.host.stored_shader(desc.id)) {
            editor.load(text);
        }
        if (self.tab == Tab::Shader && self.editor.is_none())
            || (self.tab == Tab::Exercises && desc.exercises.is_empty())
        {
            self.tab = Tab::Controls;
        }
        self.probe = Default::default();
        self.exercises = crate::exercises_ui::ExercisesPanel::new(desc.exercises);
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
            self.shown = None;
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

    /// On a frame whose view is drawn on the screen, the screen is cleared to the
    /// view's background ([`App::clear_color`]), so the panels' backgrounds, reserved
    /// under their contents, are filled with their colour.
    fn fill_panels(&mut self, panels: Vec<PanelSlot>, colour: egui::Color32) {
        if !self.screen_frame {
            return;
        }
        let [r, g, b, _] = colour.to_normalized_gamma_f32().map(f64::from);
        let colour = wgpu::Color { r, g, b, a: 1.0 };
        let fill = match &self.panel_fill {
            Some(fill) if fill.colour() == colour => fill.clone(),
            _ => {
                let fill = crate::gpu::screen::Fill::new(&self.gpu, self.screen_format, colour);
                self.panel_fill.insert(std::sync::Arc::new(fill)).clone()
            }
        };
        for (mut painter, slot, rect) in panels {
            let fill = fill.clone();
            let draws = crate::gpu::screen::draws(move |pass, _view| fill.draw(pass));
            painter.set_clip_rect(rect);
            painter.set(slot, egui_wgpu::Callback::new_paint_callback(rect, ScreenPaint { draws }));
        }
    }

    /// Whether this frame (`smooth`: the view's picture has fewer pixels than the
    /// screen and is filtered up to it) can be drawn on the screen, at the screen's
    /// own pixels: the lesson can, eframe's pass has the depth, passes
    /// are not timed (the screen's pass is egui's, with no timestamps of ours), and
    /// nothing else draws with the lesson before egui's pass is submitted (an
    /// exercise's check, the Shader tab's probe: they would overwrite the uniforms
    /// the screen's draws read).
    fn on_screen(&self, viewport: &Viewport, smooth: bool) -> bool {
        self.screen
            && self.stage.desc().on_screen
            && !smooth
            && viewport.target.timer.is_none()
            && !self.exercises.busy()
            && !(self.tab == Tab::Shader && self.show_controls && self.editor.is_some())
    }

    pub fn gpu(&self) -> &Gpu {
        &self.gpu
    }

    /// Apply settings (from a URL); refused ones are returned with their reason.
    pub fn apply_settings(&mut self, pairs: &[(String, String)]) -> Vec<String> {
        let mut problems = Vec::new();
        for (k, v) in pairs {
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
        let pairs: Vec<(String, String)> = crate::lesson::query_pairs(query)
            .into_iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        for problem in self.apply_settings(&pairs) {
            self.message = Message::Error(problem);
        }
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
        let v = crate::params::format_vec3;
        let mut text = format!(
            "{}. {}: {}. {}: {}. {}: {}.",
            self.stage.desc().title.get(lang),
            crate::ui::LIGHT.get(lang),
            v(common.light),
            crate::ui::NORMAL.get(lang),
            v(common.plane_normal),
            state.desc().res.label.get(lang),
            common.res,
        );
        for line in self.stage.status(lang) {
            text.push(' ');
            text.push_str(line.trim_end_matches('.'));
            text.push('.');
        }
        text
    }

    /// Time `frames` frames of the lesson back to back, each waited for by `finish`,
    /// once the view has its size, and report their median to the host.
    pub fn start_bench(&mut self, frames: usize, motion: crate::bench::Motion, finish: crate::bench::Finish) {
        self.bench = Bench::Wanted(frames, motion, finish);
    }

    /// Start a wanted benchmark at the view's size; report a finished one.
    /// `smooth`: the view is filtered up to the screen (it is then not drawn on it).
    fn bench_ui(&mut self, (w, h): (u32, u32), smooth: bool) {
        match std::mem::replace(&mut self.bench, Bench::Idle) {
            Bench::Idle => {}
            Bench::Wanted(frames, motion, finish) => {
                let ctx = self.ctx.clone();
                match crate::bench::FrameBench::start(
                    &self.gpu,
                    self.stage.state.clone(),
                    (w, h),
                    (self.screen_format, self.screen && !smooth),
                    (frames, motion),
                    finish,
                    move || ctx.request_repaint(),
                ) {
                    Ok(bench) => self.bench = Bench::Running(bench),
                    Err(e) => log::warn!("bench: cannot start at {w}x{h}: {e}"),
                }
            }
            Bench::Running(bench) => match bench.result() {
                Some(median) => self.host.bench_done(median),
                None => self.bench = Bench::Running(bench),
            },
        }
    }

    /// Another lesson in the same window (the desktop's lesson list, the embed API).
    /// The light, the plane and the camera stay where they were.
    pub fn switch_lesson(&mut self, id: &str) {
        if let Some(desc) = crate::lessons::find(id).filter(|d| d.id != self.stage.desc().id) {
            let common = self.stage.state.common;
            self.stage = Stage::new(&self.gpu, desc);
            self.stage.budget = Some(FRAME_BUDGET);
            // Keep where the learner put the light, plane and camera across lessons.
            let res = self.stage.state.common.res;
            self.stage.state.common = crate::params::Common { res, ..common };
            self.shown = None;
            self.message = Message::None;
            self.open_editor();
        }
    }

    fn top_bar_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            ui.heading("shadowlab");
            ui.separator();
            ui.label(LESSON.get(self.lang));
            let mut selected = self.stage.desc().id;
            egui::ComboBox::from_id_salt("lesson")
                .selected_text(self.stage.desc().title.get(self.lang))
                .show_ui(ui, |ui| {
                    for desc in LESSONS {
                        ui.selectable_value(&mut selected, desc.id, desc.title.get(self.lang));
                    }
                });
            self.switch_lesson(selected);
            ui.separator();
            for lang in Lang::ALL {
                ui.selectable_value(&mut self.lang, lang, lang.code().to_uppercase());
            }
        });
    }

    /// The CPU time this frame's slow work may take. [`FRAME_BUDGET`] when the state
    /// has just changed (a drag, a key press: the new picture comes first). While the
    /// same state's work goes on from frame to frame, as long as the rest of the last
    /// frame took (showing it: the UI, the GPU, the wait for the browser), within
    /// [`FRAME_BUDGET`]..[`SETTLING_BUDGET`]: where a frame costs tens of milliseconds
    /// to show (a CPU rasteriser), 12 ms of work a frame spent most of the time on
    /// showing the unfinished work again and again (the overview drew six frames,
    /// 250 ms on SwiftShader, to score one light move). Notes when the state changed.
    fn slow_work_budget(&mut self, now: web_time::Instant) -> web_time::Duration {
        match &self.settling {
            Some((state, start)) if *state == self.stage.state => {
                let frame = now.saturating_duration_since(*start);
                frame.saturating_sub(self.stage.render_time()).clamp(FRAME_BUDGET, SETTLING_BUDGET)
            }
            _ => {
                self.changed_at = Some(now);
                FRAME_BUDGET
            }
        }
    }

    /// The view's GPU times that have arrived (a frame or two after their frame), taken
    /// before the panel is drawn: the repaint their arrival asks for (`on_ready` in
    /// `viewport_ui`) then shows them, with no second repaint.
    fn poll_timings(&mut self) {
        let Some(viewport) = &self.viewport else { return };
        if viewport.target.timer.as_ref().is_some_and(|timer| timer.poll()) {
            self.host.timings(&self.stage.frame_times(&viewport.target));
        }
    }

    fn viewport_ui(&mut self, ui: &mut egui::Ui) {
        let size = ui.available_size();
        let ppp = ui.ctx().pixels_per_point().min(RENDER_MAX_PPP);
        let max = self.gpu.max_texture_size() as f32;
        let (w, h) =
            ((size.x * ppp).round().clamp(0.0, max) as u32, (size.y * ppp).round().clamp(0.0, max) as u32);
        if w == 0 || h == 0 {
            ui.label(TOO_SMALL.get(self.lang));
            return;
        }
        if self.viewport.as_ref().is_none_or(|v| (v.target.width, v.target.height) != (w, h)) {
            // The view shows the image alone; the mask is for what measures it.
            let Ok(target) = Target::colour_only(&self.gpu, w, h) else {
                ui.label(TOO_SMALL.get(self.lang));
                return;
            };
            if let Some(timer) = &target.timer {
                // New GPU times: one repaint to show them, a little later, so that it
                // merges with the next frame when the user is still moving things.
                let ctx = ui.ctx().clone();
                timer.on_ready(move || ctx.request_repaint_after(TIMINGS_REFRESH));
            }
            let renderer = self.renderer.read();
            let Some(pipeline) = renderer.callback_resources.get::<ImagePipeline>() else { return };
            let image = pipeline.bind_group(&self.gpu, &target.color_view);
            drop(renderer);
            self.viewport = Some(Viewport { target, image });
            self.shown = None;
        }
        let key = (self.stage.state.clone(), w, h);
        let start = web_time::Instant::now();
        let budget = (self.shown.as_ref() != Some(&key)).then(|| self.slow_work_budget(start));
        // Filtered where the view has fewer pixels than the screen (RENDER_MAX_PPP).
        let smooth = (w as f32) < (size.x * ui.ctx().pixels_per_point()).round() - 0.5;
        let Some(viewport) = &self.viewport else { return };
        let mut on_screen = None;
        if let Some(budget) = budget {
            self.stage.budget = Some(budget);
            if self.on_screen(viewport, smooth) {
                on_screen = self.stage.render_on_screen(&self.gpu, self.screen_format, (w, h));
            }
            if on_screen.is_none() {
                self.stage.render(&self.gpu, &viewport.target);
            }
            self.target_stale = on_screen.is_some();
            // The stage's other renders (the Shader tab's probe) keep the frame's budget.
            self.stage.budget = Some(FRAME_BUDGET);
            // Slow work (a bake) goes on over the next frames; while the learner is
            // still changing things, after a pause.
            (self.shown, self.settling) = if self.stage.progress().is_some() {
                let since_change =
                    self.changed_at.map_or(INTERACTING, |at| start.saturating_duration_since(at));
                match settling_delay(since_change) {
                    web_time::Duration::ZERO => ui.ctx().request_repaint(),
                    delay => ui.ctx().request_repaint_after(delay),
                }
                (None, Some((key.0, start)))
            } else {
                (Some(key), None)
            };
            self.frames += 1;
            self.host.rendered(self.frames, &self.stage.state);
            self.host.timings(&self.stage.frame_times(&viewport.target));
        } else if self.target_stale {
            // A repaint of a frame drawn on the screen (the pointer moved over the
            // controls, say): the frame goes into the view's target once, which this
            // and later repaints copy; drawing it on the screen again would cost its
            // whole camera pass each time.
            self.stage.render(&self.gpu, &viewport.target);
            self.target_stale = false;
        }
        // GPU times arrive a frame or two after their frame (see `on_ready` above);
        // `poll_timings` takes them at the start of the frame that wakes.
        if let Some(timer) = &viewport.target.timer {
            // The overview's tiles have timers of their own, which nothing else wakes;
            // natively, wgpu calls back only inside a poll, which a frame does.
            if self.stage.gpu_times_pending() || (cfg!(not(target_arch = "wasm32")) && timer.pending()) {
                ui.ctx().request_repaint_after(TIMINGS_REFRESH);
            }
        }
        // An exercise being checked: the truth measured at the check's size.
        if self.exercises.busy() {
            let version = self.editor.as_ref().map_or(0, |e| e.version);
            let exercises = self.stage.desc().exercises;
            if self.exercises.update(&self.gpu, &mut self.stage, version, exercises) {
                ui.ctx().request_repaint();
            }
            ui.ctx().request_repaint_after(web_time::Duration::from_millis(16));
        }
        // The Shader tab's figure: the view measured small against the truth.
        if let (Tab::Shader, true, Some(editor)) = (self.tab, self.show_controls, &self.editor) {
            if self.probe.update(&self.gpu, &mut self.stage, editor.version, w as f32 / h as f32) {
                ui.ctx().request_repaint();
            }
            if self.probe.busy() {
                ui.ctx().request_repaint_after(web_time::Duration::from_millis(16));
            }
        }
        let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
        let painter = ui.painter();
        self.screen_frame = on_screen.is_some();
        match on_screen {
            Some(draws) => painter.add(egui_wgpu::Callback::new_paint_callback(rect, ScreenPaint { draws })),
            None => painter.add(egui_wgpu::Callback::new_paint_callback(
                rect,
                ViewportPaint { image: viewport.image.clone(), smooth },
            )),
        };
        let response = response.on_hover_text(DRAG_HINT.get(self.lang));
        // Captions the lesson asks for (the overview's tile names), over the image.
        for ([x, y], text) in self.stage.labels(self.lang) {
            let at = rect.min + egui::vec2(x * rect.width() + 6.0, y * rect.height() + 4.0);
            let font = egui::FontId::proportional(14.0);
            ui.painter().text(
                at + egui::vec2(1.0, 1.0),
                egui::Align2::LEFT_TOP,
                &text,
                font.clone(),
                egui::Color32::BLACK,
            );
            ui.painter().text(at, egui::Align2::LEFT_TOP, &text, font, egui::Color32::WHITE);
        }
        self.view_input_ui(ui, rect, &response);
        if self.shown.is_some() {
            self.bench_ui((w, h), smooth);
        }
    }

    /// The light's dot over the view, and what the pointer does there: a drag
    /// that starts on the dot moves the light at its height; any other drag (one
    /// finger) orbits; the wheel or a pinch zooms.
    fn view_input_ui(&mut self, ui: &egui::Ui, rect: egui::Rect, response: &egui::Response) {
        let aspect = rect.width() / rect.height().max(1.0);
        let state = &self.stage.state;
        let camera = state.common.camera;
        let dot = (self.stage.one_view())
            .then(|| camera.project(state.common.light, aspect))
            .flatten()
            .map(|at| rect.min + egui::vec2(at.x * rect.width(), at.y * rect.height()))
            .filter(|p| rect.contains(*p));
        self.light_dot = dot;
        if let Some(p) = dot {
            let painter = ui.painter_at(rect);
            painter.circle(
                p,
                8.0,
                egui::Color32::from_rgb(255, 214, 90),
                egui::Stroke::new(2.0, egui::Color32::BLACK),
            );
        }
        if response.drag_started() {
            let origin = ui.input(|i| i.pointer.press_origin());
            self.dragging_light =
                matches!((dot, origin), (Some(d), Some(o)) if d.distance(o) <= LIGHT_GRAB_RADIUS);
        }
        let pinch = ui.input(|i| i.multi_touch());
        if response.dragged() && pinch.is_none() {
            if self.dragging_light {
                let pointer = response.interact_pointer_pos().unwrap_or(rect.center());
                let at = (pointer - rect.min) / rect.size();
                let light = self.stage.state.common.light;
                let range = crate::params::LIGHT_RANGE;
                if let Some(p) = camera.point_at_height(glam::Vec2::new(at.x, at.y), aspect, light.y, range) {
                    if let Err(e) = self.stage.state.apply("light", &crate::params::format_vec3(p)) {
                        self.message = Message::Error(e.to_string());
                    }
                }
            } else {
                let d = response.drag_delta();
                self.stage.state.common.camera.orbit(d.x * 0.01, d.y * 0.01);
            }
        }
        if response.drag_stopped() {
            self.dragging_light = false;
        }
        let camera = &mut self.stage.state.common.camera;
        if response.contains_pointer() || pinch.is_some() {
            // A pinch (or ctrl + wheel) spreads the fingers to come closer.
            let zoom = ui.input(|i| i.zoom_delta());
            if zoom != 1.0 {
                camera.zoom(1.0 / zoom);
            }
            let scroll = ui.input(|i| i.smooth_scroll_delta().y);
            if scroll != 0.0 && pinch.is_none() {
                camera.zoom((-scroll * 0.002).exp());
            }
        }
    }
}

impl App {
    fn controls_panel_ui(&mut self, ui: &mut egui::Ui, drawer: bool) {
        // Sliders as wide as the panel allows beside their value and label (about
        // 190 px for "Slope-scale bias" and its number).
        let room = ui.available_width() - 190.0;
        ui.spacing_mut().slider_width = room.clamp(80.0, ui.spacing().slider_width.max(80.0));
        if self.mode != Mode::Desktop {
            ui.horizontal(|ui| {
                let hide = if drawer { HIDE_DRAWER } else { HIDE_PANEL };
                let button = ui.button(hide.get(self.lang));
                self.toggle = Some(button.rect);
                if button.clicked() {
                    self.set_show_controls(false);
                }
                ui.add(
                    egui::Label::new(egui::RichText::new(self.stage.desc().title.get(self.lang)).heading())
                        .wrap(),
                );
            });
        } else {
            ui.heading(CONTROLS.get(self.lang));
        }
        let has_exercises = !self.stage.desc().exercises.is_empty();
        if self.editor.is_some() || has_exercises {
            ui.horizontal(|ui| {
                ui.selectable_value(&mut self.tab, Tab::Controls, CONTROLS.get(self.lang));
                if self.editor.is_some() {
                    ui.selectable_value(&mut self.tab, Tab::Shader, SHADER.get(self.lang));
                }
                if has_exercises {
                    ui.selectable_value(&mut self.tab, Tab::Exercises, EXERCISES.get(self.lang));
                }
            });
            ui.separator();
        }
        if self.tab == Tab::Shader {
            self.shader_tab_ui(ui);
            return;
        }
        if self.tab == Tab::Exercises {
            let desc = self.stage.desc();
            if let Some(query) = self.exercises.ui(ui, &self.stage.state, desc.exercises, self.lang) {
                self.apply_preset(query);
            }
            return;
        }
        egui::ScrollArea::vertical().show(ui, |ui| {
            controls_ui(ui, &mut self.stage.state, self.lang, &mut self.message);
            ui.separator();
            if let Some(progress) = self.stage.progress() {
                ui.add(egui::ProgressBar::new(progress).show_percentage());
            }
            for line in self.stage.status(self.lang) {
                ui.label(line);
            }
            if let Some(viewport) = &self.viewport {
                ui.separator();
                for line in self.stage.frame_times(&viewport.target).lines(self.lang) {
                    ui.label(line);
                }
                let (w, h) = (viewport.target.width, viewport.target.height);
                let screen = ui.ctx().pixels_per_point();
                ui.weak(if screen > RENDER_MAX_PPP + 0.01 {
                    format!(
                        "{} {w}×{h} ({RENDER_MAX_PPP:.1} {} {screen:.2})",
                        RENDERED_AT.get(self.lang),
                        CAPPED.get(self.lang)
                    )
                } else {
                    format!("{} {w}×{h}", RENDERED_AT.get(self.lang))
                });
            }
            ui.separator();
            if ui.button(self.host.share_label().get(self.lang)).clicked() {
                let shader = self.editor.as_ref().filter(|e| e.is_edited()).map(|e| e.text.as_str());
                let text = self.host.share(&self.stage.state, shader);
                ui.ctx().copy_text(text);
            }
            if self.mode != Mode::Desktop {
                ui.weak(format!("{}: {}", BACKEND.get(self.lang), backend_name(&self.gpu)));
                ui.weak(SHORTCUTS.get(self.lang));
            }
        });
    }

    /// The Shader tab: the truth's verdict on the current view, then the editor.
    fn shader_tab_ui(&mut self, ui: &mut egui::Ui) {
        let version = self.editor.as_ref().map_or(0, |e| e.version);
        match self.probe.figure(version) {
            Some(a) => {
                let share = |n: usize| 100.0 * n as f64 / a.stats.covered.max(1) as f64;
                ui.label(format!(
                    "{} ({}×{}): {:.1}% · {} {:.1}% · {} {:.1}%",
                    AGREEMENT.get(self.lang),
                    a.width,
                    a.height,
                    100.0 * a.stats.agreement(),
                    FALSE_SHADOW.get(self.lang),
                    share(a.stats.false_shadow),
                    MISSED_SHADOW.get(self.lang),
                    share(a.stats.missed_shadow),
                ));
            }
            None => {
                ui.weak(MEASURING.get(self.lang));
            }
        }
        if let Some(editor) = &mut self.editor {
            self.editor_rect = Some(editor.ui(ui, self.lang));
        }
    }

    /// Keyboard shortcuts through egui's input (the desktop app; on a page the
    /// keys usually arrive first through [`App::shortcut`], see `web.rs`).
    fn shortcuts(&mut self, ctx: &egui::Context) {
        if ctx.egui_wants_keyboard_input() || ctx.memory(|m| m.focused().is_some()) {
            return;
        }
        let pressed: Vec<Shortcut> = ctx.input(|i| {
            Shortcut::KEYS.iter().filter(|(key, _)| i.key_pressed(*key)).map(|&(_, s)| s).collect()
        });
        for shortcut in pressed {
            self.apply_shortcut(shortcut);
        }
    }

    /// A shortcut from outside egui (the page's key listener). Returns whether it was
    /// taken: not while egui edits text, where the key belongs to the text.
    pub fn shortcut(&mut self, shortcut: Shortcut) -> bool {
        // A focused control (reached with Tab) takes the arrows and Enter itself.
        if self.ctx.egui_wants_keyboard_input() || self.ctx.memory(|m| m.focused().is_some()) {
            return false;
        }
        self.apply_shortcut(shortcut);
        self.request_frame();
        true
    }

    fn apply_shortcut(&mut self, shortcut: Shortcut) {
        let state = &mut self.stage.state;
        let result = match shortcut {
            Shortcut::MoveLight(d) => state.apply(
                "light",
                &crate::params::format_vec3(state.common.light + d * crate::params::LIGHT_STEP),
            ),
            Shortcut::Resolution(factor) => {
                let res = ((state.common.res as f32 * factor).round() as u32).max(state.desc().res.min);
                state.apply("res", &res.min(state.res_cap).to_string())
            }
            Shortcut::ToggleControls => {
                self.set_show_controls(!self.show_controls);
                Ok(None)
            }
            Shortcut::Reset => {
                state.reset();
                Ok(None)
            }
        };
        if let Err(e) = result {
            self.message = Message::Error(e.to_string());
        }
    }
}

/// The keys for slides: arrows and PgUp/PgDn move the light, [ and ] halve and
/// double the resolution, H hides the controls, R resets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shortcut {
    /// Move the light by this many steps along each axis.
    MoveLight(glam::Vec3),
    /// Multiply the resolution by this factor.
    Resolution(f32),
    ToggleControls,
    Reset,
}

impl Shortcut {
    const KEYS: [(egui::Key, Shortcut); 10] = {
        use egui::Key;
        use glam::Vec3;
        [
            (Key::ArrowLeft, Shortcut::MoveLight(Vec3::NEG_X)),
            (Key::ArrowRight, Shortcut::MoveLight(Vec3::X)),
            (Key::ArrowUp, Shortcut::MoveLight(Vec3::NEG_Z)),
            (Key::ArrowDown, Shortcut::MoveLight(Vec3::Z)),
            (Key::PageUp, Shortcut::MoveLight(Vec3::Y)),
            (Key::PageDown, Shortcut::MoveLight(Vec3::NEG_Y)),
            (Key::CloseBracket, Shortcut::Resolution(2.0)),
            (Key::OpenBracket, Shortcut::Resolution(0.5)),
            (Key::H, Shortcut::ToggleControls),
            (Key::R, Shortcut::Reset),
        ]
    };

    /// The shortcut of a DOM `KeyboardEvent.key` ("ArrowLeft", "]", "h"...), if any.
    pub fn from_dom_key(key: &str) -> Option<Self> {
        let key = egui::Key::from_name(key).or_else(|| egui::Key::from_name(&key.to_uppercase()))?;
        Self::KEYS.iter().find(|(k, _)| *k == key).map(|&(_, s)| s)
    }
}

const BACKEND: Tr = tr("Backend", "Бэкенд");
const SHORTCUTS: Tr = tr(
    "Keys: arrows / PgUp / PgDn move the light, [ ] resolution, H controls, R reset.",
    "Клавиши: стрелки / PgUp / PgDn — свет, [ ] — разрешение, H — панель, R — сброс.",
);
const SHOW_CONTROLS: Tr = tr("Show controls (H)", "Показать панель (H)");

impl App {
    /// Tell the host where things are and what the state is, when either changed.
    fn report(&mut self, canvas: egui::Rect, view: egui::Rect, drawer: bool) {
        let shader_shown = self.show_controls && self.tab == Tab::Shader;
        let first_slider = if self.show_controls {
            self.ctx.data(|d| d.get_temp::<egui::Rect>(egui::Id::unique(crate::ui::FIRST_SLIDER)))
        } else {
            None
        };
        let layout = Layout {
            view,
            canvas,
            controls_open: self.show_controls,
            drawer,
            toggle: self.toggle,
            first_slider,
            render_size: self.viewport.as_ref().map_or([0, 0], |v| [v.target.width, v.target.height]),
            light: self.light_dot,
            tab: self.tab,
            editor: self.editor_rect.filter(|_| shader_shown),
            reset: self
                .ctx
                .data(|d| d.get_temp::<egui::Rect>(egui::Id::unique(crate::shader_editor::RESET_BUTTON)))
                .filter(|_| shader_shown),
            on_screen: self.target_stale,
        };
        if layout != self.reported.0 {
            self.host.layout(&layout);
            self.reported.0 = layout;
        }
        let text = self.description();
        if text != self.reported.1 {
            self.host.describe(&text);
            self.reported.1 = text;
        }
        let verdicts = self.exercises.report(&self.stage.state, self.stage.desc().exercises);
        if verdicts != self.reported.3 {
            self.host.exercise_report(&verdicts);
            self.reported.3 = verdicts;
        }
        if let Some(editor) = &self.editor {
            let problems: Vec<String> = editor.problems.iter().map(ToString::to_string).collect();
            let report = (
                editor.status.code().to_string(),
                problems,
                self.probe.figure(editor.version).map(|a| a.stats.agreement()),
            );
            if report != self.reported.2 {
                self.host.shader_report(&report.0, &report.1, report.2);
                self.reported.2 = report;
            }
        }
    }
}

/// The style of the web pages' controls: text no smaller than 14 CSS px (egui's
/// body text is 12.5, small print 9); on a touch screen, rows and buttons a thumb
/// can hit (44 CSS px, the size WCAG and Apple's guidelines ask for) and wider
/// sliders; with `prefers-reduced-motion`, no animation.
pub fn page_style(style: &mut egui::Style, touch: bool, reduced_motion: bool) {
    for (text_style, font) in style.text_styles.iter_mut() {
        let least = if *text_style == egui::TextStyle::Heading { 20.0 } else { 14.0 };
        font.size = font.size.max(least);
    }
    if touch {
        let spacing = &mut style.spacing;
        spacing.interact_size.y = spacing.interact_size.y.max(44.0);
        spacing.slider_width = spacing.slider_width.max(170.0);
        spacing.slider_rail_height = spacing.slider_rail_height.max(10.0);
        spacing.item_spacing.y = spacing.item_spacing.y.max(6.0);
        spacing.icon_width = spacing.icon_width.max(24.0);
        spacing.icon_width_inner = spacing.icon_width_inner.max(14.0);
        spacing.button_padding = spacing.button_padding.max(egui::vec2(12.0, 8.0));
    }
    if reduced_motion {
        style.animation_time = 0.0;
        style.scroll_animation = egui::style::ScrollAnimation::none();
    }
}

/// "WebGPU", "WebGL2", "Vulkan"...
pub fn backend_name(gpu: &Gpu) -> &'static str {
    match gpu.adapter_info.backend {
        wgpu::Backend::BrowserWebGpu => "WebGPU",
        wgpu::Backend::Gl if cfg!(target_arch = "wasm32") => "WebGL2",
        wgpu::Backend::Gl => "OpenGL ES",
        wgpu::Backend::Vulkan => "Vulkan",
        wgpu::Backend::Metal => "Metal",
        wgpu::Backend::Dx12 => "Direct3D 12",
        _ => "other",
    }
}

/// How long unfinished slow work waits before its next frame, `since_change` after
/// the state last changed: [`SETTLING_PAUSE`] while the learner is still changing
/// things ([`INTERACTING`]), so that the next change's frame finds the GPU free;
/// none once they have stopped, so that the work finishes as soon as it can.
fn settling_delay(since_change: web_time::Duration) -> web_time::Duration {
    if since_change < INTERACTING {
        SETTLING_PAUSE
    } else {
        web_time::Duration::ZERO
    }
}

/// A side panel's frame without its fill: the panels' colour is the colour the frame
/// is cleared to ([`App::clear_color`]), so their backgrounds cost nothing to draw, or
/// on a frame drawn on the screen one triangle each ([`App::fill_panels`]). (egui
/// draws every pixel of a fill through its sampling, gamma-converting shader; on a
/// CPU rasteriser a filled 250-px panel costs about as much as a lesson's pass.)
fn panel_frame(style: &egui::Style) -> egui::Frame {
    egui::Frame::side_top_panel(style).fill(egui::Color32::TRANSPARENT)
}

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
                    let preset = show_panel(text, ui, &mut panels, |ui| {
                        egui::ScrollArea::vertical()
                            .show(ui, |ui| {
                                crate::markdown::markdown_ui(ui, self.stage.desc().text(self.lang))
                            })
                            .inner
                    });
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
pub fn run_native(lesson: Option<&str>, lang: Lang) -> anyhow::Result<()> {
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
            let app = App::new(cc, lesson.as_deref(), lang)?;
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

#[cfg(test)]
mod tests {
    use super::*;
    use web_time::Duration;

    const MS: Duration = Duration::from_millis(1);

    #[test]
    fn unfinished_work_pauses_while_the_learner_is_changing_things() {
        // Just after a change and while keys still repeat: a pause before the next
        // frame of unfinished work, so that the next key's frame finds the GPU free.
        assert_eq!(settling_delay(Duration::ZERO), SETTLING_PAUSE);
        assert_eq!(settling_delay(INTERACTING - MS), SETTLING_PAUSE);
        // Once the learner has stopped: at once.
        assert_eq!(settling_delay(INTERACTING), Duration::ZERO);
        assert_eq!(settling_delay(Duration::MAX), Duration::ZERO);
        // The pause is shorter than the window, or it would outlast it.
        assert!(SETTLING_PAUSE < INTERACTING);
    }
}
