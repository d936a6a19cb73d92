//! The egui controls: the ones every lesson has, then the lesson's own, all built
//! from the registry row. Every change is typed ([`Change`]) and goes through
//! [`State::change`], the same checks the CLI and the page URL get through
//! [`State::apply`]; a refused value changes nothing and its message stays on screen.

use crate::course::lesson::{Change, State};
use crate::i18n::{tr, Lang, Tr};
use crate::state::params::{Kind, Spec, Value, LIGHT_RANGE, MAX_TILT_DEGREES};
use glam::Vec3;

/// The last thing the controls have to say.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum Message {
    #[default]
    None,
    Note(String),
    Error(String),
}

pub const LIGHT: Tr = tr("Light position", "Положение источника света");
pub const NORMAL: Tr = tr("Receiver plane normal", "Нормаль плоскости-приёмника");
pub const TILT: Tr = tr("tilt from +Y, °", "наклон от +Y, °");
pub const AZIMUTH: Tr = tr("azimuth, °", "азимут, °");
pub const RESET: Tr = tr("Reset", "Сбросить");
pub const LIMITED: Tr = tr("limited by this device to", "ограничено устройством до");
pub const DEMO_ONLY: Tr = tr(
    "Shapes the lesson's own occluders; the model stands in their place.",
    "Задаёт собственные объекты урока; на их месте сейчас модель.",
);

/// Whether `key` does nothing in this state: it shapes the demo's occluders, and a
/// model stands in their place.
fn idle(state: &State, key: &str) -> bool {
    state.model.is_some() && state.desc().demo_only.contains(&key)
}

/// Draw all controls; returns true when the state changed.
pub fn controls_ui(ui: &mut egui::Ui, state: &mut State, lang: Lang, message: &mut Message) -> bool {
    let before = state.clone();
    let mut changes: Vec<Change> = Vec::new();
    // A sun's lesson (the cascades) aims its light with its own sliders and stands
    // on its own ground: the point light's and the plane's sliders would do nothing.
    if state.desc().sun.is_none() {
        light_ui(ui, state, lang, &mut changes);
        ui.add_space(6.0);
        normal_ui(ui, state, lang, &mut changes);
        ui.add_space(6.0);
    }
    res_ui(ui, state, lang, &mut changes);
    ui.add_space(6.0);
    let resolution = state.desc().resolution;
    for (spec, value) in state.desc().specs().iter().zip(&state.values) {
        if Some(spec.key) == resolution {
            continue;
        }
        let shown = ui
            .add_enabled_ui(!idle(state, spec.key), |ui| spec_ui(ui, spec, *value, lang, state.max_texture));
        shown.response.on_disabled_hover_text(DEMO_ONLY.get(lang));
        if let Some(v) = shown.inner {
            changes.push(Change::Setting(spec.key, v));
        }
    }
    // Every change through the same checks as the CLI and the URL.
    for change in changes {
        *message = match state.change(change) {
            Ok(note) => note.map_or(Message::None, Message::Note),
            Err(e) => Message::Error(e.to_string()),
        };
    }
    for action in state.desc().actions {
        if ui.button(action.label.get(lang)).clicked() {
            (action.apply)(state);
        }
    }
    ui.add_space(6.0);
    if ui.button(RESET.get(lang)).clicked() {
        state.reset();
        *message = Message::None;
    }
    message_ui(ui, message);
    *state != before
}

/// Where the page's host finds the first slider (the light's x) in egui's temporary
/// data: its `egui::Rect`, written each frame the controls are shown.
pub const FIRST_SLIDER: &str = "shadowlab-first-slider";

/// Three sliders for a point in the light's range; `Some` when one moved, and
/// where the first (x) slider is.
fn point_ui(ui: &mut egui::Ui, mut p: Vec3) -> (Option<Vec3>, egui::Rect) {
    let mut moved = false;
    let mut first = egui::Rect::NOTHING;
    for (axis, name) in ["x", "y", "z"].iter().enumerate() {
        let slider = egui::Slider::new(&mut p[axis], -LIGHT_RANGE..=LIGHT_RANGE).text(*name).max_decimals(2);
        let response = ui.add(slider);
        if axis == 0 {
            first = response.rect;
        }
        moved |= response.changed();
    }
    (moved.then_some(p), first)
}

fn light_ui(ui: &mut egui::Ui, state: &State, lang: Lang, changes: &mut Vec<Change>) {
    ui.strong(LIGHT.get(lang));
    let (light, first) = point_ui(ui, state.common.light);
    if let Some(light) = light {
        changes.push(Change::Light(light));
    }
    ui.ctx().data_mut(|d| d.insert_temp(egui::Id::unique(FIRST_SLIDER), first));
}

/// The plane normal as tilt and azimuth (a unit vector by construction).
fn normal_ui(ui: &mut egui::Ui, state: &State, lang: Lang, changes: &mut Vec<Change>) {
    ui.strong(NORMAL.get(lang));
    let n = state.common.plane_normal;
    let mut tilt = n.y.clamp(-1.0, 1.0).acos().to_degrees();
    let mut azimuth = n.z.atan2(n.x).to_degrees().rem_euclid(360.0);
    let tilt_slider =
        egui::Slider::new(&mut tilt, 0.0..=MAX_TILT_DEGREES).text(TILT.get(lang)).max_decimals(1);
    let tilted = ui.add(tilt_slider).changed();
    let azimuth_slider = egui::Slider::new(&mut azimuth, 0.0..=360.0).text(AZIMUTH.get(lang)).max_decimals(1);
    let turned = ui.add_enabled(tilt > 0.01, azimuth_slider).changed();
    if tilted || turned {
        let (t, a) = (tilt.to_radians(), azimuth.to_radians());
        changes.push(Change::Normal(Vec3::new(t.sin() * a.cos(), t.cos(), t.sin() * a.sin())));
    }
    ui.label(format!("N = ({:.3}, {:.3}, {:.3})", n.x, n.y, n.z));
}

/// The setting that sizes the lesson's work, under its own heading after the
/// light and the plane (what it sizes is its label).
fn res_ui(ui: &mut egui::Ui, state: &State, lang: Lang, changes: &mut Vec<Change>) {
    let Some((spec, res)) = state.resolution() else { return };
    let heading = ui.strong(spec.label.get(lang));
    let mut res = res as i32;
    let shown = ui.add_enabled_ui(!idle(state, spec.key), |ui| {
        size_ui(ui, spec, &mut res, (Err(heading.id), lang), state.max_texture)
    });
    if idle(state, spec.key) {
        ui.weak(DEMO_ONLY.get(lang));
    }
    if let Some(v) = shown.inner {
        changes.push(Change::Setting(spec.key, v));
    }
}

/// A [`Kind::Size`] slider: logarithmic, up to the device's cap, saying so where
/// the cap is below the setting's range. Its label is its text (`Ok`), or a
/// heading above it (`Err(the heading's id)`), which names it for screen readers.
fn size_ui(
    ui: &mut egui::Ui,
    spec: &Spec,
    v: &mut i32,
    (label, lang): (Result<&str, egui::Id>, Lang),
    max_texture: u32,
) -> Option<Value> {
    let (Kind::Size { min, max, .. }, Some(cap)) = (spec.kind, spec.size_cap(max_texture)) else {
        return None;
    };
    let slider = egui::Slider::new(v, min..=cap).logarithmic(true);
    let response = match label {
        Ok(text) => ui.add(slider.text(text)),
        Err(heading) => ui.add(slider).labelled_by(heading),
    };
    let changed = response.changed().then_some(Value::Int(*v));
    if cap < max {
        ui.weak(format!("{} {cap}", LIMITED.get(lang)));
    }
    changed
}

/// One lesson setting's control; `Some(new value)` when the user changed it.
fn spec_ui(ui: &mut egui::Ui, spec: &Spec, value: Value, lang: Lang, max_texture: u32) -> Option<Value> {
    let label = spec.label.get(lang);
    match (spec.kind, value) {
        (Kind::Float { min, max }, Value::Float(mut v)) => {
            let slider = egui::Slider::new(&mut v, min..=max).text(label).max_decimals(3);
            ui.add(slider).changed().then_some(Value::Float(v))
        }
        (Kind::Int { min, max }, Value::Int(mut v)) => {
            ui.add(egui::Slider::new(&mut v, min..=max).text(label)).changed().then_some(Value::Int(v))
        }
        (Kind::Size { .. }, Value::Int(mut v)) => size_ui(ui, spec, &mut v, (Ok(label), lang), max_texture),
        (Kind::Bool, Value::Bool(mut v)) => ui.checkbox(&mut v, label).changed().then_some(Value::Bool(v)),
        (Kind::Point, Value::Point(p)) => {
            ui.label(label);
            point_ui(ui, p).0.map(Value::Point)
        }
        (Kind::Choice(options), Value::Choice(mut c)) => {
            let mut changed = false;
            let selected = options.get(c).map_or("", |o| o.1.get(lang));
            // The label above its box: beside a long choice ("z-fail («реверс Кармака»),
            // с крышками") a narrow panel leaves the label one letter per line.
            let heading = ui.label(label);
            let combo = egui::ComboBox::from_id_salt(spec.key).selected_text(selected).truncate();
            let shown = combo.width(ui.available_width()).show_ui(ui, |ui| {
                for (k, (_, text)) in options.iter().enumerate() {
                    changed |= ui.selectable_value(&mut c, k, text.get(lang)).changed();
                }
            });
            // The label above names the box for screen readers.
            shown.response.labelled_by(heading.id);
            changed.then_some(Value::Choice(c))
        }
        _ => None,
    }
}

fn message_ui(ui: &mut egui::Ui, message: &Message) {
    match message {
        Message::None => {}
        Message::Note(text) => {
            ui.colored_label(egui::Color32::from_rgb(230, 190, 80), text.as_str());
        }
        Message::Error(text) => {
            ui.colored_label(egui::Color32::from_rgb(240, 110, 100), text.as_str());
        }
    }
}

/// The panel as a user meets it (egui_kittest): widgets found by the label they
/// show, clicked, and the state read back.
#[cfg(test)]
mod tests {
    use super::*;
    use crate::course::lessons::find;
    use egui_kittest::kittest::Queryable;
    use egui_kittest::Harness;

    fn panel(lesson: &str, max_texture: u32, lang: Lang) -> Harness<'static, (State, Message)> {
        let state = State::new(find(lesson).expect("a lesson"), max_texture);
        let mut harness = Harness::builder()
            .with_size(egui::vec2(360.0, 2000.0))
            .with_context_setup(|ctx| ctx.set_fonts(crate::ui::fonts::embedded()))
            .build_ui_state(
                move |ui, (state, message): &mut (State, Message)| {
                    controls_ui(ui, state, lang, message);
                },
                (state, Message::None),
            );
        harness.run();
        harness
    }

    #[test]
    fn a_checkbox_click_sets_the_setting_and_reset_undoes_it() {
        let mut harness = panel("shadow-maps", 8192, Lang::En);
        assert!(harness.state().0.settings::<crate::course::lessons::shadow_maps::Settings>().inset);
        harness.get_by_label("Show the depth map").click();
        harness.run();
        let s: crate::course::lessons::shadow_maps::Settings = harness.state().0.settings();
        assert!(!s.inset, "the click turned the inset off");
        assert_eq!(harness.state().1, Message::None);
        harness.get_by_label("Reset").click();
        harness.run();
        assert!(harness.state().0.settings::<crate::course::lessons::shadow_maps::Settings>().inset);
    }

    #[test]
    fn the_resolution_says_what_it_sizes_and_where_the_device_stops_it() {
        let harness = panel("shadow-maps", 2048, Lang::En);
        // The heading, and the slider it names for a screen reader.
        assert_eq!(harness.query_all_by_label("Shadow map size").count(), 2);
        assert!(harness.query_by_label_contains("limited by this device to 2048").is_some());
        let harness = panel("vertex-shadows", 2048, Lang::Ru);
        assert_eq!(harness.query_all_by_label("Ячеек приёмника по стороне").count(), 2);
        assert!(harness.query_by_label_contains("ограничено").is_none(), "a cell count has no device cap");
        assert!(harness.query_by_label("Сбросить").is_some());
    }
}
