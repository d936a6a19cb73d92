//! # Overview: the lecture's comparison table, measured
//!
//! What the learner should see: the same scene and light rendered by every
//! technique at once, beside a ray-traced reference, with each technique's time
//! and its share of wrong pixels; the heatmap paints the wrong pixels (red: false
//! shadow, blue: missed shadow). Move the light: every tile follows except the
//! light map, until it is re-baked.
//!
//! The error figures come from the same `Truth` and `MaskStats::compare` as every
//! lesson's own tests (`measure`), on the same states: one code path, not two.

#[cfg(not(target_arch = "wasm32"))]
mod command;
mod inspect;
mod plot_ui;
mod render;
pub mod sweep;
pub mod tradeoff;

pub use render::*;

use crate::course::lesson::{Action, Card, Frame, Lesson, LessonDesc, Part, State};
use crate::course::lessons::techniques;
use crate::course::stage::Stage;
use crate::i18n::{tr, Lang};
use crate::state::params::Spec;
use crate::state::settings::Settings as _;
use crate::truth::reference::{heatmap, MaskStats, Tracer, Truth, TruthMesh, Verdict};
use crate::truth::scene::Scene;
use glam::Vec3;
use std::sync::LazyLock;

crate::choice! {
    /// What the trade-off plot puts on x.
    pub enum PlotX {
        Time = ("time", tr("time per frame", "время кадра")),
        Memory = ("memory", tr("memory", "память")),
    }
}

crate::settings! {
    /// The overview's own controls, after those its techniques bring.
    pub struct Settings {
        heatmap: bool = false, "heatmap", tr("Error heatmap", "Карта ошибок"), Bool;
        plot: bool = false, "plot", tr("Trade-off plot: cost against error", "График: цена против ошибки"), Bool;
        plot_x: PlotX = PlotX::Time, "plot-x", tr("Plot's x axis", "Ось x графика"), Choice;
    }
}

impl Settings {
    /// The state's trade-off plot, if it is shown: what it puts on x.
    pub fn plot_of(state: &State) -> Option<tradeoff::Axis> {
        if state.id() != DESC.id {
            return None;
        }
        let own = own_settings(state);
        own.plot.then_some(match own.plot_x {
            PlotX::Time => tradeoff::Axis::Time,
            PlotX::Memory => tradeoff::Axis::Memory,
        })
    }
}

const CARD: Card = Card {
    thumbnail: "",
    outcome: tr(
        "Weigh the techniques against each other: the same scene, each one's error against the ray tracer and its GPU time.",
        "Сравнить методы между собой: одна сцена, ошибка каждого метода относительно трассировки лучей и его время на GPU.",
    ),
    pros: &[],
    cons: &[],
};

pub static DESC: LessonDesc = LessonDesc {
    part: Part::Lecture,
    // The shadow-maps tile's map size: the overview's `res`.
    resolution: Some("sm-map-size"),
    normalize: follow_techniques,
    actions: &[Action {
        label: tr("Re-bake what is baked", "Пересчитать запечённое"),
        apply: run_tile_actions,
    }],
    // Tiles, each a target of its own, composed into the view: a target only.
    on_screen: false,
    // A pick shows what each tile's technique decided for the same spot.
    inspect: Some(crate::course::inspect::Inspector::Views(inspect::inspect)),
    text_en: crate::lesson_text!("en.md"),
    text_ru: crate::lesson_text!("ru.md"),
    figures: crate::lesson_figures!["tradeoff.svg"],
    card: CARD,
    // The trade-off plot takes the view's place while `plot` is on.
    panel: Some(crate::course::panel::PanelDesc {
        shown: |state| Settings::plot_of(state).is_some(),
        create: plot_ui::panel,
    }),
    #[cfg(not(target_arch = "wasm32"))]
    command: Some(command::COMMAND),
    ..LessonDesc::new(
        "overview",
        tr("Overview: the techniques compared", "Обзор: сравнение методов"),
        specs,
        |gpu| Box::new(Overview::new(gpu)),
    )
};

/// The overview's controls: every technique's shared settings, in
/// registry order, then its own [`Settings`].
fn specs() -> &'static [Spec] {
    static SPECS: LazyLock<Vec<Spec>> = LazyLock::new(|| {
        techniques()
            .filter_map(|d| d.overview.as_ref())
            .flat_map(|e| e.shared.iter().map(|(spec, _)| *spec))
            .chain(Settings::SPECS.iter().copied())
            .collect()
    });
    &SPECS
}

/// The overview's own settings: the last values of its state.
fn own_settings(state: &State) -> Settings {
    let start = state.values.len().saturating_sub(Settings::SPECS.len());
    Settings::from_values(&state.values[start..])
}

/// Write a tile's shared settings back into the overview's state.
fn copy_shared_back(desc: &LessonDesc, tile: &State, overview: &mut State) {
    for (spec, key) in desc.overview.as_ref().map_or(&[][..], |e| e.shared) {
        if let Some(value) = tile.value(key) {
            overview.set_value(spec.key, value);
        }
    }
}

/// Each technique keeps its derived values in step inside the overview as it does
/// on its own page (light maps: the baked light follows the light when re-baking
/// automatically).
fn follow_techniques(before: &State, state: &mut State) {
    for desc in techniques() {
        if let (Some(tile_before), Some(mut tile)) =
            (desc.tile_state(before, u32::MAX), desc.tile_state(state, u32::MAX))
        {
            (desc.normalize)(&tile_before, &mut tile);
            copy_shared_back(desc, &tile, state);
        }
    }
}

/// The techniques' own buttons (light maps: "Re-bake now"), on their tiles.
fn run_tile_actions(state: &mut State) {
    for desc in techniques() {
        if let Some(mut tile) = desc.tile_state(state, u32::MAX) {
            for action in desc.actions {
                (action.apply)(&mut tile);
            }
            copy_shared_back(desc, &tile, state);
        }
    }
}
