//! The desktop app (and, through eframe, the web canvas): lesson list, viewport,
//! controls and the lesson's text. The lesson renders into an offscreen texture
//! that egui shows as an image, the same render path as the CLI and the tests.

use crate::gpu::{Gpu, Target};
use crate::i18n::{tr, Lang, Tr};
use crate::lesson::{State, LESSONS};
use crate::markdown::markdown_ui;
use crate::stage::Stage;
use crate::ui::{controls_ui, Message};

const LESSON: Tr = tr("Lesson", "Урок");
const CONTROLS: Tr = tr("Controls", "Управление");
const DRAG_HINT: Tr = tr("Drag to orbit, scroll to zoom.", "Тяните мышью — вращение, колесо — масштаб.");
const TOO_SMALL: Tr = tr("The viewport is too small to draw into.", "Область просмотра слишком мала для рисования.");

struct Viewport {
    target: Target,
    texture: egui::TextureId,
}

pub struct App {
    gpu: Gpu,
    renderer: std::sync::Arc<egui::mutex::RwLock<egui_wgpu::Renderer>>,
    stage: Stage,
    lang: Lang,
    viewport: Option<Viewport>,
    /// What the texture currently shows; a frame is rendered only when this changes.
    shown: Option<(State, u32, u32)>,
    message: Message,
}

impl App {
    pub fn new(cc: &eframe::CreationContext<'_>, lesson: Option<&str>, lang: Lang) -> Result<Self, String> {
        let rs = cc.wgpu_render_state.as_ref().ok_or("eframe started without wgpu; shadowlab needs it")?;
        let gpu = Gpu::new(&rs.adapter, rs.device.clone(), rs.queue.clone());
        let desc = lesson.and_then(crate::lesson::find).unwrap_or(LESSONS[0]);
        let stage = Stage::new(&gpu, desc);
        Ok(Self { renderer: rs.renderer.clone(), gpu, stage, lang, viewport: None, shown: None, message: Message::None })
    }

    fn switch_lesson(&mut self, id: &str) {
        if let Some(desc) = crate::lesson::find(id).filter(|d| d.id != self.stage.desc().id) {
            let common = self.stage.state.common;
            self.stage = Stage::new(&self.gpu, desc);
            // Keep where the learner put the light, plane and camera across lessons.
            let res = self.stage.state.common.res;
            self.stage.state.common = crate::params::Common { res, ..common };
            self.shown = None;
            self.message = Message::None;
        }
    }

    fn top_bar_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            ui.heading("shadowlab");
            ui.separator();
            ui.label(LESSON.get(self.lang));
            let mut selected = self.stage.desc().id;
            egui::ComboBox::from_id_salt("lesson").selected_text(self.stage.desc().title.get(self.lang)).show_ui(ui, |ui| {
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

    fn viewport_ui(&mut self, ui: &mut egui::Ui) {
        let size = ui.available_size();
        let ppp = ui.ctx().pixels_per_point();
        let max = self.gpu.max_texture_size() as f32;
        let (w, h) = ((size.x * ppp).round().clamp(0.0, max) as u32, (size.y * ppp).round().clamp(0.0, max) as u32);
        if w == 0 || h == 0 {
            ui.label(TOO_SMALL.get(self.lang));
            return;
        }
        if self.viewport.as_ref().is_none_or(|v| (v.target.width, v.target.height) != (w, h)) {
            let Ok(target) = Target::new(&self.gpu, w, h) else {
                ui.label(TOO_SMALL.get(self.lang));
                return;
            };
            let mut renderer = self.renderer.write();
            let texture = match &self.viewport {
                Some(old) => {
                    renderer.update_egui_texture_from_wgpu_texture(&self.gpu.device, &target.color_view, wgpu::FilterMode::Linear, old.texture);
                    old.texture
                }
                None => renderer.register_native_texture(&self.gpu.device, &target.color_view, wgpu::FilterMode::Linear),
            };
            self.viewport = Some(Viewport { target, texture });
            self.shown = None;
        }
        let viewport = self.viewport.as_ref().expect("created above");
        let key = (self.stage.state.clone(), w, h);
        if self.shown.as_ref() != Some(&key) {
            self.stage.render(&self.gpu, &viewport.target);
            self.shown = Some(key);
        }
        let image = egui::Image::new(egui::load::SizedTexture::new(viewport.texture, size)).sense(egui::Sense::click_and_drag());
        let response = ui.add(image).on_hover_text(DRAG_HINT.get(self.lang));
        let camera = &mut self.stage.state.common.camera;
        if response.dragged() {
            let d = response.drag_delta();
            camera.orbit(d.x * 0.01, d.y * 0.01);
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta().y);
            if scroll != 0.0 {
                camera.zoom((-scroll * 0.002).exp());
            }
        }
    }
}

impl eframe::App for App {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        egui::Panel::top("top").show(ui, |ui| self.top_bar_ui(ui));
        egui::Panel::left("controls").default_size(310.0).resizable(true).show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                ui.heading(CONTROLS.get(self.lang));
                controls_ui(ui, &mut self.stage.state, self.lang, &mut self.message);
                ui.separator();
                for line in self.stage.status(self.lang) {
                    ui.label(line);
                }
            });
        });
        egui::Panel::right("text").default_size(440.0).resizable(true).show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| markdown_ui(ui, self.stage.desc().text(self.lang)));
        });
        egui::CentralPanel::default().show(ui, |ui| self.viewport_ui(ui));
    }
}

/// Open the desktop window.
#[cfg(not(target_arch = "wasm32"))]
pub fn run_native(lesson: Option<&str>, lang: Lang) -> anyhow::Result<()> {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default().with_inner_size([1440.0, 860.0]).with_title("shadowlab"),
        renderer: eframe::Renderer::Wgpu,
        ..Default::default()
    };
    let lesson = lesson.map(str::to_owned);
    eframe::run_native("shadowlab", options, Box::new(move |cc| Ok(Box::new(App::new(cc, lesson.as_deref(), lang)?))))
        .map_err(|e| anyhow::anyhow!("cannot open the window: {e}"))
}
