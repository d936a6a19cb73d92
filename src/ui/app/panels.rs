//! The panels around the view: the desktop's top bar, the controls with their tabs
//! (controls, Shader, Exercises), and the style and frames they are drawn with.

use super::*;

/// Where a panel's background goes: a shape reserved under its contents, the painter
/// of the panel's layer that fills it in, and the panel's rectangle.
pub(super) type PanelSlot = (egui::Painter, egui::layers::ShapeIdx, egui::Rect);

/// Show `panel` with its background reserved in `panels` (see [`App::fill_panels`]).
pub(super) fn show_panel<R>(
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

/// A side panel's frame without its fill: the panels' colour is the colour the frame
/// is cleared to ([`App::clear_color`]), so their backgrounds cost nothing to draw, or
/// on a frame drawn on the screen one triangle each ([`App::fill_panels`]). (egui
/// draws every pixel of a fill through its sampling, gamma-converting shader; on a
/// CPU rasteriser a filled 250-px panel costs about as much as a lesson's pass.)
pub(super) fn panel_frame(style: &egui::Style) -> egui::Frame {
    egui::Frame::side_top_panel(style).fill(egui::Color32::TRANSPARENT)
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

impl App {
    pub(super) fn top_bar_ui(&mut self, ui: &mut egui::Ui) {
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

    pub(super) fn controls_panel_ui(&mut self, ui: &mut egui::Ui, drawer: bool) {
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
            if self.stage.desc().models {
                ui.separator();
                let asked = self.models.ui(ui, &mut self.stage.state, self.lang, &mut self.message);
                if asked.open {
                    self.host.open_model_picker();
                }
            }
            if self.stage.desc().overview.is_some() && self.stage.desc().models {
                ui.checkbox(&mut self.show_wrong, SHOW_WRONG.get(self.lang));
            }
            ui.separator();
            // After the controls, so that Tab reaches the light's slider first.
            if self.stage.desc().inspect.is_some() {
                self.inspector.panel_ui(ui, self.lang);
                ui.separator();
            }
            if let Some(progress) = self.stage.progress() {
                ui.add(egui::ProgressBar::new(progress).show_percentage());
            }
            for line in self.stage.status(self.lang) {
                ui.label(line);
            }
            if self.stage.desc().area_light.is_some() {
                ui.separator();
                self.soft_truth_ui(ui);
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

    /// The view against the area light's truth, live: the probe's soft figures over
    /// the floor. An earlier view's stay, greyed, while this one is measured.
    fn soft_truth_ui(&self, ui: &mut egui::Ui) {
        let version = self.shader_version();
        let current = self.probe.current(&self.stage.state, version).is_some();
        let Some((a, s)) = self.probe.figure(version).and_then(|a| Some((a, &a.soft.as_ref()?.0))) else {
            ui.weak(self.measuring());
            return;
        };
        let l = self.lang;
        let pct = |x: f64| 100.0 * x;
        let lines = [
            format!("{} ({}×{}, {})", SOFT_TRUTH.get(l), a.width, a.height, FLOOR.get(l)),
            format!("{}: {:.3}", MEAN_ERROR.get(l), s.mean_error),
            format!(
                "{}: {:.3} ({} {:+.3})",
                IN_PENUMBRA.get(l),
                s.penumbra_error,
                SIGNED.get(l),
                s.penumbra_bias
            ),
            format!(
                "{}: {:.1}% · {}: {:.1}%",
                UMBRA_LIT.get(l),
                pct(s.umbra_lit),
                UMBRA_BRIGHT.get(l),
                pct(s.umbra_bright)
            ),
            format!("{}: {:.1}%", LIT_DARK.get(l), pct(s.lit_dark)),
        ];
        for line in lines {
            if current {
                ui.label(line);
            } else {
                ui.weak(line);
            }
        }
        if !current {
            ui.weak(self.measuring());
        }
    }

    /// "Measuring…", with how far the measurement under way is.
    fn measuring(&self) -> String {
        match self.probe.progress() {
            Some(p) => format!("{} {:.0}%", MEASURING.get(self.lang), 100.0 * p),
            None => MEASURING.get(self.lang).to_string(),
        }
    }

    /// The Shader tab: the truth's verdict on the current view, then the editor.
    pub(super) fn shader_tab_ui(&mut self, ui: &mut egui::Ui) {
        let version = self.shader_version();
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
                ui.weak(self.measuring());
            }
        }
        if let Some(editor) = &mut self.editor {
            self.editor_rect = Some(editor.ui(ui, self.lang));
        }
    }
}
