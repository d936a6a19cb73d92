//! The pixel inspector in the app: a pick mode (the controls' toggle, the `I` key,
//! a long press on a touch screen), a pixel pinned in view fractions (so a resize
//! keeps it on the same spot), its explanation ([`crate::course::inspect`])
//! recomputed only when the state, the view's size or the pin changes, drawn over
//! the view (a ring at the pin and the segments it talks about) and listed in the
//! controls panel. Nothing of it runs while no pixel is pinned, and nothing while
//! the learner is still changing the state: a slider's frames cost what they do
//! unpinned, and the pin is explained once the state rests (a large state's
//! explanation takes a while: shadow volumes at 512 segments cast against 240 000
//! volume faces).

use super::*;
use crate::course::inspect::{explain, to_view, Inspection, Pick, Rays, Verdict};

pub(super) const INSPECT: Tr =
    tr("Inspect a pixel (I): click the view", "Исследовать пиксель (I): щёлкните по виду");
const UNPIN: Tr = tr("Unpin", "Открепить");
const HINT: Tr = tr(
    "Click (or long-press) a pixel of the view to ask why it is lit or dark.",
    "Щёлкните (или нажмите и удерживайте) пиксель вида, чтобы узнать, почему он светлый или тёмный.",
);

#[derive(Default)]
pub(super) struct Inspector {
    /// Pick mode: a click in the view pins the pixel under it.
    pub(super) picking: bool,
    pub(super) pin: Option<Pick>,
    /// The last explanation and what it was for.
    shown: Option<((State, u32, u32, Pick), Inspection)>,
    /// The scene's rays, kept while the scene stays (a moved light keeps them).
    rays: Option<(crate::truth::scene::ReceiverDesc, Rays)>,
    /// A changed state waiting to rest, and since when it has not changed.
    pending: Option<((State, u32, u32, Pick), web_time::Instant)>,
}

/// How long a changed state must rest before a pinned pixel is explained again.
pub(super) const REST: web_time::Duration = crate::ui::schedule::SETTLING_PAUSE;

impl Inspector {
    pub(super) fn toggle(&mut self) {
        self.picking = !self.picking;
    }

    /// Leave the mode and forget the pin (Esc).
    pub(super) fn leave(&mut self) {
        self.picking = false;
        self.pin = None;
        self.shown = None;
    }

    /// Whether a changed state waits to rest before the pin is explained again (the
    /// view asks for a frame after [`REST`]).
    pub(super) fn waiting(&self) -> bool {
        self.pin.is_some() && self.pending.is_some()
    }

    /// The explanation for the pin in this state at the view's size, computed when
    /// any of them changed: `Some` then, `None` when it stands. A new pin or size is
    /// explained at once; a changed state once it has rested for [`REST`].
    pub(super) fn update(&mut self, stage: &mut Stage, gpu: &Gpu, (w, h): (u32, u32)) -> Option<&Inspection> {
        let pin = self.pin?;
        let key = (stage.state.clone(), w, h, pin);
        if self.shown.as_ref().is_some_and(|(k, _)| *k == key) {
            self.pending = None;
            return None;
        }
        let same_pin = self.shown.as_ref().is_some_and(|((_, sw, sh, p), _)| (*sw, *sh, *p) == (w, h, pin));
        if same_pin {
            let now = web_time::Instant::now();
            match &self.pending {
                Some((k, since)) if *k == key && now.duration_since(*since) >= REST => {}
                Some((k, _)) if *k == key => return None,
                _ => {
                    self.pending = Some((key, now));
                    return None;
                }
            }
        }
        self.pending = None;
        let state = stage.state.clone();
        let scene = stage.scene(gpu);
        if self.rays.as_ref().is_none_or(|(r, _)| *r != scene.receiver) {
            self.rays = Some((scene.receiver.clone(), Rays::new(scene)));
        }
        let rays = &self.rays.as_ref()?.1;
        let inspection = explain(&state, scene, rays, pin, (w, h));
        self.shown = Some((key, inspection));
        self.shown.as_ref().map(|(_, i)| i)
    }

    pub(super) fn inspection(&self) -> Option<&Inspection> {
        self.pin.and(self.shown.as_ref().map(|(_, i)| i))
    }

    /// The pin's explanation and the state it explains (`None` with no pin).
    pub(super) fn current(&self) -> Option<(&State, &Inspection)> {
        let pin = self.pin?;
        self.shown.as_ref().filter(|((_, _, _, p), _)| *p == pin).map(|((state, ..), i)| (state, i))
    }

    /// The toggle and, with a pixel pinned, its explanation (the controls tab).
    pub(super) fn panel_ui(&mut self, ui: &mut egui::Ui, lang: Lang) {
        ui.checkbox(&mut self.picking, INSPECT.get(lang));
        if self.picking && self.pin.is_none() {
            ui.weak(HINT.get(lang));
        }
        let Some(inspection) = self.inspection() else { return };
        let colour = verdict_colour(inspection.verdict);
        let lines = inspection.lines(lang);
        let mut unpin = false;
        egui::Frame::group(ui.style()).stroke(egui::Stroke::new(1.5, colour)).show(ui, |ui| {
            for line in &lines {
                ui.label(egui::RichText::new(line).small());
            }
            unpin = ui.small_button(UNPIN.get(lang)).clicked();
        });
        if unpin {
            self.pin = None;
            self.shown = None;
        }
    }

    /// The ring at the pin and the explanation's segments, over the view `rect` of
    /// `w`×`h` pixels: the segments in the part of the view the pixel's picture
    /// fills (the state's camera at that part's size), and in a view of views (the
    /// overview) a ring at the same spot of each, in its verdict's colour.
    pub(super) fn paint(&self, painter: &egui::Painter, rect: egui::Rect, state: &State, (w, h): (u32, u32)) {
        let Some(pin) = self.pin else { return };
        let scale = egui::vec2(rect.width() / w as f32, rect.height() / h as f32);
        let at = |p: glam::Vec2| rect.min + egui::vec2(p.x * scale.x, p.y * scale.y);
        let ring = |centre: egui::Pos2, colour: egui::Color32| {
            painter.circle_stroke(centre, 7.0, egui::Stroke::new(3.0, egui::Color32::BLACK));
            painter.circle_stroke(centre, 7.0, egui::Stroke::new(1.5, colour));
        };
        let inspection = self.inspection();
        if let Some(i) = inspection {
            let area = i.area;
            let offset = glam::Vec2::new(area.x as f32, area.y as f32);
            let clip = state.clip_from_world(area.width, area.height);
            for mark in i.explanation.iter().flat_map(|e| e.marks.iter()).take(200) {
                let project = |p| to_view(clip, p, area.size()).map(|v| v + offset);
                let (Some(a), Some(b)) = (project(mark.from), project(mark.to)) else { continue };
                let [r, g, b_] = mark.colour;
                painter
                    .line_segment([at(a), at(b)], egui::Stroke::new(1.5, egui::Color32::from_rgb(r, g, b_)));
            }
            // The pin's spot within its area, at the same place of every other view.
            let within = glam::Vec2::new(
                i.pixel.0.saturating_sub(area.x) as f32 + 0.5,
                i.pixel.1.saturating_sub(area.y) as f32 + 0.5,
            );
            for view in i.views.iter().filter(|v| v.area != area) {
                ring(
                    at(glam::Vec2::new(view.area.x as f32, view.area.y as f32) + within),
                    verdict_colour(view.verdict),
                );
            }
        }
        let centre = rect.min + egui::vec2(pin.x * rect.width(), pin.y * rect.height());
        ring(centre, inspection.map_or(egui::Color32::WHITE, |i| verdict_colour(i.verdict)));
    }
}

/// The heatmap's colours: agree white, false shadow red, missed shadow blue.
fn verdict_colour(verdict: Verdict) -> egui::Color32 {
    match verdict {
        Verdict::Agree => egui::Color32::from_rgb(235, 235, 235),
        Verdict::FalseShadow => egui::Color32::from_rgb(255, 70, 70),
        Verdict::MissedShadow => egui::Color32::from_rgb(70, 140, 255),
        Verdict::NoSurface => egui::Color32::GRAY,
    }
}
