//! The registry: one row per lesson, in teaching order. A lesson is the folder
//! `lessons/<id>/` (its module, shaders and texts), loaded here by path so that
//! everything about it sits in one place; its row drives the app's lesson list,
//! the CLI, the benchmark, the site's pages, the overview's tiles and the tests.

#[path = "../../lessons/vertex-shadows/mod.rs"]
pub mod vertex_shadows;

#[path = "../../lessons/projected-shadows/mod.rs"]
pub mod projected_shadows;

#[path = "../../lessons/shadow-volumes/mod.rs"]
pub mod shadow_volumes;

#[path = "../../lessons/shadow-maps/mod.rs"]
pub mod shadow_maps;

#[path = "../../lessons/light-maps/mod.rs"]
pub mod light_maps;

#[path = "../../lessons/soft-shadows/mod.rs"]
pub mod soft_shadows;

#[path = "../../lessons/cascades/mod.rs"]
pub mod cascades;

#[path = "../../lessons/overview/mod.rs"]
pub mod overview;

use crate::course::lesson::LessonDesc;

/// The course, in teaching order.
pub static LESSONS: &[&LessonDesc] = &[
    &vertex_shadows::DESC,
    &projected_shadows::DESC,
    &shadow_volumes::DESC,
    &shadow_maps::DESC,
    &light_maps::DESC,
    &overview::DESC,
    &soft_shadows::DESC,
    &cascades::DESC,
];

pub fn find(id: &str) -> Option<&'static LessonDesc> {
    LESSONS.iter().copied().find(|l| l.id == id)
}

pub fn ids() -> String {
    LESSONS.iter().map(|l| l.id).collect::<Vec<_>>().join(", ")
}

/// Every shader the program compiles: the shared ones and each lesson's.
pub fn shaders() -> Vec<crate::gpu::shaders::Shader> {
    crate::gpu::shaders::SHARED
        .into_iter()
        .chain(LESSONS.iter().flat_map(|d| d.shaders.iter().copied()))
        .collect()
}

/// The lessons the overview shows as tiles, in registry order.
pub fn techniques() -> impl Iterator<Item = &'static LessonDesc> {
    LESSONS.iter().copied().filter(|d| d.overview.is_some())
}

/// The lesson whose state holds every technique's tile (the overview): the state
/// `shadowlab compare` measures each technique in.
pub fn comparison() -> &'static LessonDesc {
    &overview::DESC
}

/// The registry as JSON, for what is not Rust and must not keep a list of its own
/// (`web/bench.mjs`, the browser tests): printed by `shadowlab lessons --json` and
/// written by the site's build as `dist/lessons.json`. One object per lesson, in
/// teaching order: `id`, `part` (`lecture` or `beyond`), `title` (`en`, `ru`),
/// `technique` (a tile of the overview), `models` (takes a loaded model),
/// `resolution` (the key `res` sets with its `min`, `max` and `default`, or null),
/// and `variants` (a technique's curves on the trade-off plot, by name; empty: one
/// curve; null: not a technique).
#[cfg(not(target_arch = "wasm32"))]
pub fn json() -> String {
    use crate::i18n::Lang;
    use crate::state::params::{Kind, Value};
    let rows: Vec<serde_json::Value> = LESSONS
        .iter()
        .map(|d| {
            let resolution = d.resolution_spec().and_then(|spec| match (&spec.kind, &spec.default) {
                (Kind::Size { min, max, .. }, Value::Int(default)) => {
                    Some(serde_json::json!({ "key": spec.key, "min": min, "max": max, "default": default }))
                }
                _ => None,
            });
            serde_json::json!({
                "id": d.id,
                "part": d.part.key(),
                "title": { "en": d.title.get(Lang::En), "ru": d.title.get(Lang::Ru) },
                "technique": d.overview.is_some(),
                "models": d.models,
                "resolution": resolution,
                // The trade-off plot's curves of a technique: its variants' names.
                "variants": d.overview.as_ref().map(|e| e.variants.iter().map(|v| v.name).collect::<Vec<_>>()),
            })
        })
        .collect();
    serde_json::to_string_pretty(&rows).expect("the registry is plain data")
}
