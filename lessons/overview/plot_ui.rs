//! The overview's trade-off plot (`plot=1`), the panel that takes the view's place
//! ([`PlotPanel`], declared in the overview's row): the sweep's points ([`Sweep`])
//! drawn with egui_plot on log axes, a curve per technique and variant, the Pareto
//! front dashed, the overview's current state of each technique ringed; hovering a
//! point shows its state and figures, clicking it sets the overview (or, for a
//! variant the overview has no control for, opens the lesson) in that state.

use super::sweep::{Stopped, Sweep};
use super::tradeoff::{colour, curve_index, curves, pareto_front, Axis, Point, PointSpec, ERROR_FLOOR_PCT};
use crate::course::lesson::State;
use crate::course::panel::{Ask, PanelOut, ViewPanel};
use crate::course::state::Change;
use crate::gpu::Gpu;
use crate::i18n::{tr, Lang, Tr};
use egui_plot::{GridInput, GridMark, Line, LineStyle, MarkerShape, Plot, PlotPoints, Points};

/// The plot as the overview's panel: its sweep, kept while the plot is shown.
#[derive(Default)]
pub struct PlotPanel {
    sweep: Sweep,
}

/// A new panel, for the overview's row.
pub fn panel() -> Box<dyn ViewPanel> {
    Box::new(PlotPanel::default())
}

impl ViewPanel for PlotPanel {
    fn work(&mut self, gpu: &Gpu, state: &State, budget: web_time::Duration) {
        self.sweep.update(gpu, state, Some(budget));
    }

    fn busy(&self) -> bool {
        self.sweep.busy()
    }

    fn ui(&mut self, ui: &mut egui::Ui, gpu: &Gpu, state: &State, lang: Lang, indent: f32) -> PanelOut {
        let axis = super::Settings::plot_of(state).unwrap_or(Axis::Time);
        let shown = show(ui, &self.sweep, state, axis, lang, indent);
        if shown.cancel {
            self.sweep.cancel();
        }
        if shown.again {
            self.sweep.restart(gpu, state);
        }
        let progress = match self.sweep.stopped() {
            Some(Stopped::Done) => "done".to_string(),
            Some(Stopped::Cancelled) => "cancelled".to_string(),
            None => {
                let (done, total) = self.sweep.progress();
                format!("{done}/{total}")
            }
        };
        PanelOut { ask: shown.click, positions: shown.positions, progress }
    }
}

/// What the plot drew: a click's wish, and where each point is on the screen (the
/// page's tests find them by it: `technique variant knob=value@x,y`).
#[derive(Default)]
pub struct Shown {
    pub click: Option<Ask>,
    pub cancel: bool,
    pub again: bool,
    pub positions: Vec<String>,
}

const CANCEL: Tr = tr("Cancel", "Отменить");
const AGAIN: Tr = tr("Measure again", "Измерить заново");

/// The plot of `sweep` (measured from the overview's `state`), filling `ui`; its
/// status line starts `indent` points in (past a button over the view's corner).
pub fn show(ui: &mut egui::Ui, sweep: &Sweep, state: &State, axis: Axis, lang: Lang, indent: f32) -> Shown {
    let mut shown = Shown::default();
    let en = lang == Lang::En;
    let (done, total) = sweep.progress();
    ui.horizontal_wrapped(|ui| {
        ui.add_space(indent);
        match (sweep.stopped(), &sweep.problem) {
            (_, Some(problem)) => {
                ui.colored_label(ui.visuals().error_fg_color, problem);
            }
            (None, None) => {
                ui.add(
                    egui::ProgressBar::new(done as f32 / total.max(1) as f32)
                        .desired_width(160.0)
                        .text(format!("{done} / {total}")),
                );
                if ui.button(CANCEL.get(lang)).clicked() {
                    shown.cancel = true;
                }
            }
            (Some(stopped), None) => {
                let text = match (stopped, en) {
                    (Stopped::Done, true) => {
                        format!(
                            "{done} of {total} states measured in {:.1} s",
                            sweep.took_ms.unwrap_or(0.0) / 1e3
                        )
                    }
                    (Stopped::Done, false) => {
                        format!(
                            "измерено состояний: {done} из {total}, за {:.1} с",
                            sweep.took_ms.unwrap_or(0.0) / 1e3
                        )
                    }
                    (Stopped::Cancelled, true) => format!("cancelled: {done} of {total} states measured"),
                    (Stopped::Cancelled, false) => format!("отменено: измерено {done} из {total} состояний"),
                };
                ui.label(text);
                if ui.button(AGAIN.get(lang)).clicked() {
                    shown.again = true;
                }
            }
        }
        let (w, h) = sweep.size();
        ui.weak(if en {
            format!("each state drawn at {w}×{h}, against the ray tracer")
        } else {
            format!("каждое состояние нарисовано в {w}×{h} и сверено с трассировкой лучей")
        });
    });
    let points: Vec<(usize, &Point)> = sweep.points().collect();
    let stale: Vec<&Point> = sweep.stale().collect();
    let x_of = |p: &Point| axis.of(p).max(1e-6).log10();
    let y_of = |p: &Point| p.error_pct.max(ERROR_FLOOR_PCT).log10();
    let x_label = match (axis, sweep.timed_on_gpu(), en) {
        (Axis::Time, true, true) => "GPU time of the technique's passes (ms)",
        (Axis::Time, true, false) => "время GPU проходов метода (мс)",
        (Axis::Time, false, true) => "CPU time to record the frame (ms; this backend reports no GPU time)",
        (Axis::Time, false, false) => "время CPU на запись кадра (мс; этот бэкенд не сообщает время GPU)",
        (Axis::Memory, _, true) => "memory for the shadows (bytes)",
        (Axis::Memory, _, false) => "память под тени (байты)",
    };
    let current: Vec<usize> = points
        .iter()
        .filter(|(i, _)| sweep.spec(*i).is_some_and(|spec| is_current(spec, state)))
        .map(|(i, _)| *i)
        .collect();
    let response = Plot::new("tradeoff")
        .legend(egui_plot::Legend::default().position(egui_plot::Corner::RightTop))
        .x_axis_label(x_label)
        .y_axis_label(if en {
            "wrong pixels (%; under 0.01% drawn at 0.01%)"
        } else {
            "неверных пикселей (%; меньше 0,01% — на 0,01%)"
        })
        .x_axis_formatter(move |mark, _| decade(mark.value, axis == Axis::Memory))
        .y_axis_formatter(|mark, _| format!("{}%", decade(mark.value, false)))
        .x_grid_spacer(decades)
        .y_grid_spacer(decades)
        .allow_double_click_reset(true)
        // The view's own dark clear shows through: a filled rect over the whole
        // plot costs egui's shader on every pixel of it (SwiftShader: tens of ms).
        .show_background(false)
        .label_formatter(|_| None::<String>)
        .show(ui, |plot| {
            // The last sweep's points, until replaced: grey.
            if !stale.is_empty() {
                let xy: Vec<[f64; 2]> = stale.iter().map(|p| [x_of(p), y_of(p)]).collect();
                plot.points(
                    Points::new(if en { "earlier view" } else { "прежний вид" }, xy)
                        .color(egui::Color32::from_gray(150))
                        .radius(2.5),
                );
            }
            for (index, curve) in curves().iter().enumerate() {
                let mut members: Vec<&(usize, &Point)> =
                    points.iter().filter(|(_, p)| curve_index(p) == index).collect();
                if members.is_empty() {
                    continue;
                }
                members.sort_by_key(|(_, p)| p.value);
                let [r, g, b] = colour(index);
                let c = egui::Color32::from_rgb(r, g, b);
                let name = members[0].1.curve_name();
                let xy: Vec<[f64; 2]> = members.iter().map(|(_, p)| [x_of(p), y_of(p)]).collect();
                plot.line(Line::new(name.clone(), PlotPoints::from(xy.clone())).color(c).width(1.5));
                plot.points(Points::new(name, xy).color(c).radius(3.5).filled(true));
                let _ = curve;
            }
            let xy: Vec<(f64, f64)> = points.iter().map(|(_, p)| (x_of(p), y_of(p))).collect();
            let front: Vec<[f64; 2]> = pareto_front(&xy).iter().map(|&k| [xy[k].0, xy[k].1]).collect();
            if front.len() > 1 {
                plot.line(
                    Line::new(if en { "Pareto front" } else { "фронт Парето" }, PlotPoints::from(front))
                        .color(ui_text_colour())
                        .style(LineStyle::dashed_loose())
                        .width(1.2),
                );
            }
            let rings: Vec<[f64; 2]> =
                points.iter().filter(|(i, _)| current.contains(i)).map(|(_, p)| [x_of(p), y_of(p)]).collect();
            if !rings.is_empty() {
                plot.points(
                    Points::new(if en { "current state" } else { "текущее состояние" }, rings)
                        .shape(MarkerShape::Circle)
                        .filled(false)
                        .radius(7.0)
                        .color(ui_text_colour()),
                );
            }
        });
    // Where each point is, by this frame's transform (after the plot settled its
    // bounds), and the one nearest the pointer within a few pixels.
    let placed: Vec<(usize, &Point, egui::Pos2)> = points
        .iter()
        .map(|&(i, p)| {
            (i, p, response.transform.position_from_point(&egui_plot::PlotPoint::new(x_of(p), y_of(p))))
        })
        .collect();
    let hovered = response.response.hover_pos().and_then(|pointer| {
        placed
            .iter()
            .map(|&(i, p, at)| (i, p, at.distance(pointer)))
            .filter(|(_, _, d)| *d <= 10.0)
            .min_by(|a, b| a.2.total_cmp(&b.2))
            .map(|(i, p, _)| (i, p))
    });
    let origin = ui.ctx().content_rect().min;
    shown.positions = placed
        .iter()
        .map(|(_, p, at)| {
            format!("{} {}={}@{:.0},{:.0}", p.curve_name(), p.knob, p.value, at.x - origin.x, at.y - origin.y)
        })
        .collect();
    if let Some((i, p)) = hovered {
        let Some(spec) = sweep.spec(i) else { return shown };
        let action = click_for(spec, state);
        let response = response.response.on_hover_ui_at_pointer(|ui| {
            ui.strong(format!("{} {}={}", p.curve_name(), p.knob, p.value));
            ui.label(match p.gpu_ms {
                Some(ms) => format!("GPU: {ms:.3} ms"),
                None => format!("CPU: {:.3} ms", p.cpu_ms),
            });
            ui.label(format!("{}: {}", if en { "memory" } else { "память" }, bytes(p.memory_bytes)));
            ui.label(if en {
                format!(
                    "wrong: {:.3}% (false shadow {:.3}%, missed {:.3}%)",
                    p.error_pct, p.false_pct, p.missed_pct
                )
            } else {
                format!(
                    "неверно: {:.3}% (ложная тень {:.3}%, пропущенная {:.3}%)",
                    p.error_pct, p.false_pct, p.missed_pct
                )
            });
            ui.weak(match (&action, en) {
                (Ask::Change(..), true) => "click: set the overview to this state",
                (Ask::Change(..), false) => "щелчок: поставить обзор в это состояние",
                (Ask::Open(_), true) => "click: open the lesson in this state",
                (Ask::Open(_), false) => "щелчок: открыть урок в этом состоянии",
            });
        });
        if response.clicked() {
            shown.click = Some(action);
        }
    }
    shown
}

/// Whether the point is the overview's own state of its technique (its ring).
fn is_current(spec: &PointSpec, overview: &State) -> bool {
    spec.desc.tile_state(overview, spec.state.max_texture).is_some_and(|tile| tile == spec.state)
}

/// A click on the point: set the overview's copy of the knob where the overview in
/// that state is the point's state; else open the lesson.
fn click_for(spec: &PointSpec, overview: &State) -> Ask {
    let key = spec
        .desc
        .overview
        .as_ref()
        .and_then(|e| e.shared.iter().find(|(_, k)| *k == spec.knob))
        .map(|(s, _)| s.key);
    if let Some(key) = key {
        let value = crate::state::params::Value::Int(spec.value as i32);
        let mut moved = overview.clone();
        moved.set_value(key, value);
        if spec.desc.tile_state(&moved, spec.state.max_texture).is_some_and(|tile| tile == spec.state) {
            return Ask::Change(Change::Setting(key, value));
        }
    }
    Ask::Open(spec.state.clone())
}

fn ui_text_colour() -> egui::Color32 {
    egui::Color32::from_gray(60)
}

/// Grid lines at every decade of a log axis (a value v stands for 10^v).
fn decades(input: GridInput) -> Vec<GridMark> {
    let (lo, hi) = input.bounds;
    let (lo, hi) = (lo.floor() as i32, hi.ceil() as i32);
    (lo..=hi.min(lo + 40)).map(|d| GridMark { value: f64::from(d), step_size: 1.0 }).collect()
}

/// The label of 10^v: "0.01", "1", "100", or in bytes "64 kB".
fn decade(v: f64, bytes_axis: bool) -> String {
    if (v - v.round()).abs() > 1e-6 {
        return String::new();
    }
    let d = v.round() as i32;
    let trim = |x: f64| {
        let s = format!("{x:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    };
    if bytes_axis {
        let (unit, power) = match d {
            d if d >= 9 => ("GB", 9),
            d if d >= 6 => ("MB", 6),
            d if d >= 3 => ("kB", 3),
            _ => ("B", 0),
        };
        return format!("{} {unit}", trim(10f64.powi(d - power)));
    }
    trim(10f64.powi(d))
}

/// Bytes in decimal units (kB = 1000 B), as the axis's decades are.
fn bytes(n: u64) -> String {
    let v = n as f64;
    match n {
        n if n >= 1_000_000_000 => format!("{:.1} GB", v / 1e9),
        n if n >= 1_000_000 => format!("{:.1} MB", v / 1e6),
        n if n >= 1_000 => format!("{:.1} kB", v / 1e3),
        n => format!("{n} B"),
    }
}

/// The overview's map size set to `n`, as a click asks for it.
#[cfg(test)]
fn sm_map_size(n: i32) -> Ask {
    Ask::Change(Change::Setting("sm-map-size", crate::state::params::Value::Int(n)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decades_label_powers_of_ten_only() {
        assert_eq!(decade(0.0, false), "1");
        assert_eq!(decade(-2.0, false), "0.01");
        assert_eq!(decade(2.0, false), "100");
        assert_eq!(decade(0.5, false), "");
        assert_eq!(decade(6.0, true), "1 MB");
        assert_eq!(decade(5.0, true), "100 kB");
        assert_eq!(bytes(16_384), "16.4 kB");
    }

    #[test]
    fn a_click_sets_the_overview_where_it_can_show_the_state() {
        let overview = State::new(crate::course::lessons::find("overview").unwrap(), 8192);
        let plan = super::super::tradeoff::plan(&overview, 8192);
        let find = |variant: &str, value: u32| {
            plan.iter()
                .find(|p| p.desc.id == "shadow-maps" && p.curve().variant == variant && p.value == value)
        };
        // The tile's own filter (2×2): the overview's `sm-map-size`, which is its `res`.
        assert_eq!(click_for(find("2x2", 64).unwrap(), &overview), sm_map_size(64));
        // PCF: the overview has no filter control, so the lesson opens.
        assert!(
            matches!(click_for(find("pcf", 64).unwrap(), &overview), Ask::Open(s) if s.id() == "shadow-maps")
        );
        // The overview's default map size is ringed on the 2×2 curve only.
        let ringed: Vec<_> = plan
            .iter()
            .filter(|p| is_current(p, &overview))
            .map(|p| (p.desc.id, p.curve().variant, p.value))
            .collect();
        assert!(ringed.contains(&("shadow-maps", "2x2", 1024)), "{ringed:?}");
        assert!(!ringed.iter().any(|r| r.1 == "pcf" || r.1 == "none"));
    }
}

/// The plot in egui run headless over a real sweep (lavapipe, small): every point
/// is placed, and hovering then clicking the 2×2 shadow map's 64² point asks the
/// overview for `sm-map-size=64`, as a student's click does.
#[cfg(test)]
mod widget_tests {
    use super::*;
    use egui_kittest::Harness;

    #[test]
    fn a_click_on_a_point_asks_for_its_state() {
        let Ok(gpu) = pollster::block_on(crate::gpu::Gpu::headless()) else {
            panic!("no GPU adapter: the tests need lavapipe (mesa-vulkan-drivers)");
        };
        let overview = State::new(crate::course::lessons::find("overview").unwrap(), gpu.max_texture_size());
        let mut sweep = Sweep::new((96, 54));
        while sweep.stopped().is_none() {
            sweep.update(&gpu, &overview, None);
            gpu.device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
        }
        let total = sweep.progress().1;
        let mut harness = Harness::builder()
            .with_size(egui::vec2(900.0, 600.0))
            .with_context_setup(|ctx| ctx.set_fonts(crate::ui::fonts::embedded()))
            .build_ui_state(
                move |ui, got: &mut (Option<Ask>, Vec<String>)| {
                    let shown = show(ui, &sweep, &overview, Axis::Time, Lang::En, 0.0);
                    if shown.click.is_some() {
                        got.0 = shown.click;
                    }
                    got.1 = shown.positions;
                },
                (None, Vec::new()),
            );
        harness.run();
        let positions = harness.state().1.clone();
        assert_eq!(positions.len(), total);
        let at = positions.iter().find(|p| p.starts_with("shadow-maps 2x2 map-size=64@")).expect("the point");
        let (x, y) = at.split_once('@').unwrap().1.split_once(',').unwrap();
        let pos = egui::pos2(x.parse().unwrap(), y.parse().unwrap());
        harness.hover_at(pos);
        harness.run();
        harness.event(egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed: true,
            modifiers: Default::default(),
        });
        harness.run();
        harness.event(egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed: false,
            modifiers: Default::default(),
        });
        harness.run();
        assert_eq!(harness.state().0, Some(sm_map_size(64)));
    }
}
