//! The lesson's view: its render target, drawing a frame into it or straight on the
//! screen (`gpu/screen.rs`) as [`crate::ui::schedule`] decides, the pointer's drags and
//! the light's dot, the benchmark's frames.

use super::panels::PanelSlot;
use super::*;
use crate::ui::schedule::{Next, TIMINGS_REFRESH};

/// CPU time a frame gives a lesson's own figures ([`crate::course::lesson::Lesson::work`]):
/// what the truth probe gives its ray caster.
const LESSON_WORK_BUDGET: web_time::Duration = web_time::Duration::from_millis(6);

pub(super) struct Viewport {
    pub(super) target: Target,
    /// The target's colour, bound for [`ViewportPaint`].
    image: wgpu::BindGroup,
}

/// Draws the lesson's image inside egui's pass, texel for texel, with
/// `shaders/image.wgsl` (in egui's callback resources). Not an `egui::Image`: egui's
/// shader samples, converts gamma twice, dithers and blends every pixel, which on a
/// CPU rasteriser (SwiftShader, lavapipe) cost more than most lessons' own passes.
pub(super) struct ViewportPaint {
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
pub(super) struct ScreenPaint {
    draws: crate::gpu::Draws,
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

impl App {
    /// On a frame whose view is drawn on the screen, the screen is cleared to the
    /// view's background ([`App::clear_color`]), so the panels' backgrounds, reserved
    /// under their contents, are filled with their colour.
    pub(super) fn fill_panels(&mut self, panels: Vec<PanelSlot>, colour: egui::Color32) {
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
            let draws = crate::gpu::draws(move |pass, _view| fill.draw(pass));
            painter.set_clip_rect(rect);
            painter.set(slot, egui_wgpu::Callback::new_paint_callback(rect, ScreenPaint { draws }));
        }
    }

    /// Whether this frame (`smooth`: the view's picture has fewer pixels than the
    /// screen and is filtered up to it) can be drawn on the screen, at the screen's
    /// own pixels: the lesson can, eframe's pass has the depth, passes
    /// are not timed (the screen's pass is egui's, with no timestamps of ours), and
    /// nothing else draws with the lesson before egui's pass is submitted (an
    /// exercise's check, the probe starting a measurement: they would overwrite
    /// the uniforms the screen's draws read).
    pub(super) fn on_screen(&self, viewport: &Viewport, smooth: bool) -> bool {
        let aspect = viewport.target.width as f32 / viewport.target.height as f32;
        self.screen
            && self.stage.desc().on_screen
            && !smooth
            && viewport.target.timer.is_none()
            && !self.exercises.busy()
            && !(self.probing() && self.probe.will_render(&self.stage.state, self.shader_version(), aspect))
    }

    /// Whether the probe measures the view against the truth: for the Shader tab's
    /// figure, and in a lesson with an area light for its soft figures and heatmap
    /// (shown with the controls, or over the view).
    pub(super) fn probing(&self) -> bool {
        let soft = self.stage.desc().area_light.is_some()
            && (self.show_controls || self.stage.desc().heatmap_on(&self.stage.state));
        soft || self.show_wrong || (self.tab == Tab::Shader && self.show_controls && self.editor.is_some())
    }

    /// The version of the shader the view is drawn with (0: the lesson's own).
    pub(super) fn shader_version(&self) -> u64 {
        self.editor.as_ref().map_or(0, |e| e.version)
    }

    /// Start a wanted benchmark at the view's size; report a finished one.
    /// `smooth`: the view is filtered up to the screen (it is then not drawn on it).
    pub(super) fn bench_ui(&mut self, (w, h): (u32, u32), smooth: bool) {
        match std::mem::replace(&mut self.bench, Bench::Idle) {
            Bench::Idle => {}
            Bench::Wanted(frames, motion, finish) => {
                let ctx = self.ctx.clone();
                match crate::ui::bench::FrameBench::start(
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

    /// The view's GPU times that have arrived (a frame or two after their frame), taken
    /// before the panel is drawn: the repaint their arrival asks for (`on_ready` in
    /// `viewport_ui`) then shows them, with no second repaint.
    pub(super) fn poll_timings(&mut self) {
        let Some(viewport) = &self.viewport else { return };
        if viewport.target.timer.as_ref().is_some_and(|timer| timer.poll()) {
            self.host.timings(&self.stage.frame_times(&viewport.target));
        }
    }

    pub(super) fn viewport_ui(&mut self, ui: &mut egui::Ui) {
        // A lesson's panel takes the view's place (the overview's trade-off plot: its
        // tiles are not drawn).
        if self.stage.desc().panel_shown(&self.stage.state) {
            self.panel_ui(ui);
            return;
        }
        self.panel = None;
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
            self.schedule.invalidate();
        }
        // A lesson that moves by itself (the cascades' walk while it plays): a
        // frame's time of motion, at most a tenth of a second after a pause.
        if let Some(animate) = self.stage.desc().animate {
            let dt = ui.input(|i| i.stable_dt).clamp(0.0, 0.1);
            if animate(&mut self.stage.state, dt) {
                ui.ctx().request_repaint();
            }
        }
        let key = (self.stage.state.clone(), w, h);
        let start = web_time::Instant::now();
        let budget = self.schedule.frame(&key, start, self.stage.render_time());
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
            // The stage's other renders (the Shader tab's probe) keep the frame's budget.
            self.stage.budget = Some(FRAME_BUDGET);
            // Slow work (a bake) goes on over the next frames; while the learner is
            // still changing things, after a pause.
            let unfinished = self.stage.progress().is_some();
            match self.schedule.drawn(key, start, unfinished, on_screen.is_some()) {
                Next::Idle => {}
                Next::DrawAfter(web_time::Duration::ZERO) => ui.ctx().request_repaint(),
                Next::DrawAfter(delay) => ui.ctx().request_repaint_after(delay),
            }
            self.frames += 1;
            self.host.rendered(self.frames, &self.stage.state);
            self.host.timings(&self.stage.frame_times(&viewport.target));
        } else if self.schedule.fill_stale_target() {
            // A repaint of a frame drawn on the screen (the pointer moved over the
            // controls, say): the frame goes into the view's target once, which this
            // and later repaints copy; drawing it on the screen again would cost its
            // whole camera pass each time.
            self.stage.render(&self.gpu, &viewport.target);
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
        // The Shader tab's figure, the soft figures: the view measured small
        // against the truth.
        if self.probing() {
            let version = self.shader_version();
            if self.probe.update(&self.gpu, &mut self.stage, version, w as f32 / h as f32) {
                ui.ctx().request_repaint();
            }
            if self.probe.busy() {
                ui.ctx().request_repaint_after(web_time::Duration::from_millis(16));
            }
        }
        // The lesson's own figures (the cascades' against the ray tracer), a few rows
        // a frame while the panel that shows them is open; not while a benchmark
        // times the frames.
        let working = self.show_controls
            && matches!(self.bench, Bench::Idle)
            && self.stage.work(&self.gpu, LESSON_WORK_BUDGET);
        if working {
            ui.ctx().request_repaint_after(web_time::Duration::from_millis(16));
        } else if self.lesson_working {
            // Measured: the page's figures say so now, not after the next frame drawn.
            self.host.timings(&self.stage.frame_times(&viewport.target));
            ui.ctx().request_repaint();
        }
        self.lesson_working = working;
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
        self.heatmap_ui(ui, rect);
        self.wrong_ui(ui, rect);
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
        // The pinned pixel explained (recomputed only when something changed), over the view.
        if self.inspector.pin.is_some() {
            if let Some(inspection) = self.inspector.update(&mut self.stage, &self.gpu, (w, h)) {
                self.host.inspected(&inspection.pairs());
            }
            self.inspector.paint(&ui.painter_at(rect), rect, &self.stage.state, (w, h));
            if self.inspector.waiting() {
                ui.ctx().request_repaint_after(inspector::REST);
            }
        }
        // The lesson marks what the pinned pixel's explanation is about (next frame).
        let pinned = self.inspector.pin.and(self.inspector.inspection()).and_then(|i| i.surface).map(|s| s.0);
        if pinned != self.stage.pinned {
            self.stage.pinned = pinned;
            ui.ctx().request_repaint();
        }
        // A pixel exercise being checked reads the pin's explanation once it is current.
        self.exercises.set_pin(self.inspector.pin);
        if self.exercises.pixel_pending() {
            let exercises = self.stage.desc().exercises;
            if self.exercises.update_pixel(&self.stage.state, self.inspector.current(), exercises) {
                ui.ctx().request_repaint();
            } else {
                ui.ctx().request_repaint_after(inspector::REST);
            }
        }
        if self.schedule.is_shown() {
            self.bench_ui((w, h), smooth);
        }
    }

    /// The lesson's panel in the view's place: a slice of this frame for its work
    /// while the student is not interacting, then the panel; what a click in it asks
    /// for is applied as a control's change is.
    fn panel_ui(&mut self, ui: &mut egui::Ui) {
        use crate::course::panel::Ask;
        let desc = self.stage.desc();
        let Some(panel_desc) = &desc.panel else { return };
        if self.panel.as_ref().is_none_or(|(id, _)| *id != desc.id) {
            self.panel = Some((desc.id, (panel_desc.create)()));
        }
        let Some((_, panel)) = &mut self.panel else { return };
        // While the student moves the pointer, drags or scrolls, the work waits
        // (`INTERACTING` after the last of it), so those frames cost the panel alone.
        let now = web_time::Instant::now();
        if ui.input(|i| {
            i.pointer.is_moving() || i.pointer.any_down() || i.smooth_scroll_delta() != egui::Vec2::ZERO
        }) {
            self.panel_input = Some(now);
        }
        let resting =
            self.panel_input.is_none_or(|t| now.duration_since(t) >= crate::ui::schedule::INTERACTING);
        // Its slice of a frame: what the lesson gives its truth after a change, then
        // the time the last frame took to show (`schedule::Pacer`). On SwiftShader an
        // egui frame of the overview's plot takes about 60 ms to show; a fixed 12 ms
        // slice left its sweep a sixth of the time (3 min for the 65 states on WebGPU).
        if resting {
            panel.work(&self.gpu, &self.stage.state, self.panel_pacer.budget(now));
            self.panel_pacer.worked(now, now.elapsed());
            if panel.busy() {
                ui.ctx().request_repaint();
            } else {
                self.panel_pacer.pause();
            }
        } else {
            self.panel_pacer.pause();
            if panel.busy() {
                ui.ctx().request_repaint_after(crate::ui::schedule::INTERACTING);
            }
        }
        // The "Show controls" button sits over the view's top left while they are hidden.
        let indent = if self.show_controls { 0.0 } else { 150.0 };
        let shown = panel.ui(ui, &self.gpu, &self.stage.state, self.lang, indent);
        if (&self.reported_panel.0, &self.reported_panel.1) != (&shown.positions, &shown.progress) {
            self.host.plot(&shown.positions, &shown.progress);
            self.reported_panel.0 = shown.positions;
            self.reported_panel.1 = shown.progress;
        }
        match shown.ask {
            Some(Ask::Change(change)) => {
                self.message = match self.stage.state.change(change) {
                    Ok(note) => note.map_or(Message::None, Message::Note),
                    Err(e) => Message::Error(e.to_string()),
                };
                ui.ctx().request_repaint();
            }
            Some(Ask::Open(state)) => {
                if self.host.open_lesson(&state) {
                    return;
                }
                self.switch_lesson(state.id());
                self.stage.state = state;
                self.schedule.invalidate();
                ui.ctx().request_repaint();
            }
            None => {}
        }
        // The panel is this lesson's picture: the page hears of each state it shows
        // (`data-frame`, `data-state`) as it does of a drawn frame's.
        if self.reported_panel.2.as_ref() != Some(&self.stage.state) {
            self.frames += 1;
            self.host.rendered(self.frames, &self.stage.state);
            self.reported_panel.2 = Some(self.stage.state.clone());
        }
    }

    /// The light's dot over the view, and what the pointer does there: a drag
    /// that starts on the dot moves the light at its height; any other drag (one
    /// finger) orbits; the wheel or a pinch zooms.
    pub(super) fn view_input_ui(&mut self, ui: &egui::Ui, rect: egui::Rect, response: &egui::Response) {
        let aspect = rect.width() / rect.height().max(1.0);
        let state = &self.stage.state;
        let camera = state.common.camera;
        // A sun has no place in the scene to drag: the lesson's sliders aim it.
        let dot = (self.stage.one_view() && self.stage.desc().sun.is_none())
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
        // Pick mode: a click or a long press pins the pixel under it.
        if self.inspector.picking
            && self.stage.desc().inspect.is_some()
            && (response.clicked() || response.long_touched())
        {
            if let Some(p) = response.interact_pointer_pos() {
                let at = (p - rect.min) / rect.size();
                self.inspector.pin = crate::course::inspect::Pick::new(at.x, at.y);
            }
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
                let range = crate::state::params::LIGHT_RANGE;
                if let Some(p) = camera.point_at_height(glam::Vec2::new(at.x, at.y), aspect, light.y, range) {
                    if let Err(e) = self.stage.state.change(crate::course::lesson::Change::Light(p)) {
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

    /// The wrong pixels over the view, where asked for: the probe's comparison of
    /// this view with the ray tracer (a note while it is measured).
    fn wrong_ui(&mut self, ui: &egui::Ui, rect: egui::Rect) {
        if !self.show_wrong {
            return;
        }
        let Some(a) = self.probe.current(&self.stage.state, self.shader_version()) else {
            let at = rect.left_bottom() + egui::vec2(8.0, -8.0);
            let (font, white) = (egui::FontId::proportional(14.0), egui::Color32::WHITE);
            ui.painter().text(at, egui::Align2::LEFT_BOTTOM, MEASURING.get(self.lang), font, white);
            return;
        };
        if self.wrong_texture.as_ref().is_none_or(|(n, _)| *n != self.probe.count) {
            let picture =
                egui::ColorImage::from_rgba_unmultiplied([a.width as usize, a.height as usize], &a.wrong);
            let texture = ui.ctx().load_texture("wrong-pixels", picture, egui::TextureOptions::NEAREST);
            self.wrong_texture = Some((self.probe.count, texture));
        }
        let Some((_, texture)) = &self.wrong_texture else { return };
        let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
        ui.painter().image(texture.id(), rect, uv, egui::Color32::WHITE);
    }

    /// The signed error against the area light's truth over the view, where the
    /// lesson's heatmap is on: the probe's soft figure of this view, drawn with its
    /// pixels (red: too dark, blue: too light, grey: within 0.02); a note while the
    /// view is measured.
    fn heatmap_ui(&mut self, ui: &egui::Ui, rect: egui::Rect) {
        if !self.stage.desc().heatmap_on(&self.stage.state) {
            return;
        }
        // Only the current view's: an earlier one's would not line up with it.
        let Some(a) = self.probe.current(&self.stage.state, self.shader_version()) else {
            let at = rect.left_bottom() + egui::vec2(8.0, -8.0);
            ui.painter().text(
                at,
                egui::Align2::LEFT_BOTTOM,
                MEASURING.get(self.lang),
                egui::FontId::proportional(14.0),
                egui::Color32::WHITE,
            );
            return;
        };
        let Some((_, image)) = &a.soft else { return };
        if self.heat_texture.as_ref().is_none_or(|(n, _)| *n != self.probe.count) {
            let picture =
                egui::ColorImage::from_rgba_unmultiplied([a.width as usize, a.height as usize], image);
            let texture = ui.ctx().load_texture("soft-heatmap", picture, egui::TextureOptions::NEAREST);
            self.heat_texture = Some((self.probe.count, texture));
        }
        let Some((_, texture)) = &self.heat_texture else { return };
        let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
        ui.painter().image(texture.id(), rect, uv, egui::Color32::WHITE);
    }
}
