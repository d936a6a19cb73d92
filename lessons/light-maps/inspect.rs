//! Light maps at one pixel. On the receiver: the map's texel under the point, its
//! baked value (the bake's own `bake_texel`, for the lights *as baked*), how many
//! of the light's samples it sees, and the texture lookup's filter between texels.
//! On an occluder: its chart in the atlas, the atlas texels the lookup reads
//! (the chart's own, padding, or not the chart's: a seam), their baked cast
//! visibility, and the triangle's facing of each baked light.

use super::atlas::Atlas;
use super::bake::{atlas_for, bake_surface_texel, bake_texel, texel_centre};
use super::{bake_input, Filter, Settings};
use crate::course::inspect::{Explanation, Mark, Probe, Step};
use crate::truth::scene::Role;
use crate::truth::visibility::Occlusion;
use std::cell::RefCell;
use std::sync::Arc;

/// A map texel: its (i, j), its centre on the receiver, its baked visibility (0..255).
type Texel = ((u32, u32), glam::Vec3, u8);

pub fn inspect(probe: &Probe<'_>) -> Explanation {
    let s: Settings = probe.state.settings();
    let mut e = Explanation::default();
    let point = probe.surface.point;
    if probe.mesh().role != Role::Receiver {
        return occluder(probe, &s);
    }
    let receiver = &probe.scene.receiver;
    let input = bake_input(probe.state, receiver.clone());
    let n = input.size;
    let (tu, tv) = receiver.plane.tangents();
    let p = point - receiver.plane.point;
    let (u, v) = (p.dot(tu) / receiver.size + 0.5, p.dot(tv) / receiver.size + 0.5);
    let occlusion = Occlusion::new(probe.scene);
    // One texel's baked visibility (the G channel, 0..255), clamped to the edge.
    let texel = |i: i32, j: i32| {
        let (i, j) = (i.clamp(0, n as i32 - 1) as u32, j.clamp(0, n as i32 - 1) as u32);
        let centre = texel_centre(receiver, n, i, j);
        ((i, j), centre, bake_texel(&occlusion, &receiver.plane, centre, &input.lights)[1])
    };
    let taps: Vec<(Texel, f32)> = lookup(s.filter, glam::Vec2::new(u, v) * n as f32, texel);
    let samples: usize = input.lights.iter().map(Vec::len).sum();
    for (((i, j), centre, g), w) in &taps {
        // How many of the light's samples the texel's centre sees, k of m.
        let seen: usize = input
            .lights
            .iter()
            .flatten()
            .filter(|l| occlusion.visible(*centre, receiver.plane.normal, **l))
            .count();
        e.steps.push(Step {
            // The share of the light's samples the texel sees.
            number: Some(seen as f32 / samples.max(1) as f32),
            ..Step::new(
            "texel",
            format!("{i},{j}:{g}:{seen}/{samples}:{w:.4}"),
            format!("  texel ({i}, {j}) of {n}×{n}: sees {seen} of {samples} light samples, baked visibility {:.3}, weight {w:.3}", *g as f32 / 255.0),
            format!("  тексель ({i}, {j}) из {n}×{n}: видит {seen} из {samples} выборок света, запечённая видимость {:.3}, вес {w:.3}", *g as f32 / 255.0),
        )
        });
        for l in input.lights.iter().flatten().take(4) {
            let sees = occlusion.visible(*centre, receiver.plane.normal, *l);
            e.marks.push(Mark {
                from: *centre,
                to: *l,
                colour: if sees { [255, 220, 60] } else { [255, 80, 60] },
            });
        }
        let half = receiver.size / n as f32 * 0.5;
        let corners =
            [tu * half + tv * half, tu * half - tv * half, -tu * half - tv * half, -tu * half + tv * half];
        for k in 0..4 {
            e.marks.push(Mark {
                from: *centre + corners[k],
                to: *centre + corners[(k + 1) % 4],
                colour: [120, 230, 120],
            });
        }
    }
    e.visibility = taps.iter().map(|((_, _, g), w)| *g as f32 / 255.0 * w).sum::<f32>().clamp(0.0, 1.0);
    e.steps.push(Step::new(
        "filtered",
        format!("{:.4}", e.visibility),
        match s.filter {
            Filter::Nearest => format!("Nearest lookup: {:.3}", e.visibility),
            Filter::Bilinear => format!("Bilinear lookup between the four texels: {:.3}", e.visibility),
        },
        match s.filter {
            Filter::Nearest => format!("Ближайший тексель: {:.3}", e.visibility),
            Filter::Bilinear => format!("Билинейно между четырьмя текселями: {:.3}", e.visibility),
        },
    ));
    let stale = s.baked_light != probe.state.common.light || (s.light2_on && s.baked_light2 != s.light2);
    e.steps.push(Step::new(
        "stale",
        stale as u8,
        if stale {
            "The bake is stale: it was baked for another light position (re-bake to update)"
        } else {
            "The bake is for the current light"
        },
        if stale {
            "Расчёт устарел: он сделан для другого положения источника (пересчитайте)"
        } else {
            "Расчёт сделан для текущего источника"
        },
    ));
    if (e.visibility >= 0.5) != probe.truth.lit {
        e.cause = Some(if stale {
            (
                "The map was baked for the light where it was, not where it is: a light map holds the light of its bake.".into(),
                "Карта рассчитана для прежнего положения источника, а не для текущего: карта освещения хранит свет своего расчёта.".into(),
            )
        } else {
            (
                "The texel is wider than the shadow's edge here: its centre sees the light otherwise than this point (texel density; filtering blends the neighbours).".into(),
                "Тексель шире края тени: его центр видит источник иначе, чем эта точка (плотность текселей; фильтрация смешивает соседей).".into(),
            )
        });
    }
    e
}

/// The texels a texture lookup at `at` (in texel units: texel (i, j)'s centre is
/// i + ½, j + ½) reads with `filter`, each with its weight; `texel` gives texel
/// (i, j), clamping to the edge as the sampler does. Shared by the receiver's map
/// and the atlas.
fn lookup<T>(filter: Filter, at: glam::Vec2, texel: impl Fn(i32, i32) -> T) -> Vec<(T, f32)> {
    match filter {
        Filter::Nearest => vec![(texel(at.x.floor() as i32, at.y.floor() as i32), 1.0)],
        Filter::Bilinear => {
            let (x, y) = (at.x - 0.5, at.y - 0.5);
            let (i, j) = (x.floor() as i32, y.floor() as i32);
            let (fx, fy) = (x - x.floor(), y - y.floor());
            vec![
                (texel(i, j), (1.0 - fx) * (1.0 - fy)),
                (texel(i + 1, j), fx * (1.0 - fy)),
                (texel(i, j + 1), (1.0 - fx) * fy),
                (texel(i + 1, j + 1), fx * fy),
            ]
        }
    }
}

thread_local! {
    /// The atlas of the last explanation, kept while its layout's inputs hold (a
    /// moved pin, a moved light reuse it).
    static ATLAS: RefCell<Option<(super::bake::AtlasKey, Arc<Atlas>)>> = const { RefCell::new(None) };
}

/// The atlas the lesson bakes for this state, from the cache when it holds.
fn atlas(probe: &Probe<'_>, input: &super::bake::BakeInput) -> Arc<Atlas> {
    let key = input.atlas_key();
    ATLAS.with_borrow_mut(|cache| {
        if let Some((_, a)) = cache.as_ref().filter(|(k, _)| *k == key) {
            return a.clone();
        }
        let a = Arc::new(atlas_for(probe.scene, input));
        *cache = Some((key, a.clone()));
        a
    })
}

/// An atlas texel the lookup reads: its (i, j), what it is, its baked value.
type AtlasTexel = ((u32, u32), Kind, [u8; 4]);

/// What a texel of the atlas holds for the lookup.
#[derive(Clone, Copy, PartialEq)]
enum Kind {
    /// Baked at a point of a chart's triangle.
    Chart(u32),
    /// Padding: a copy of a chart's texel (dilation).
    Padding(u32),
    /// Nothing: black.
    Empty,
}

/// An occluder, light-mapped through the atlas: the texels of its chart the
/// lookup reads (their kind: the chart's own, padding, empty), their baked cast
/// visibility (the bake's own `bake_surface_texel`), and each baked light counted
/// where the triangle faces it.
fn occluder(probe: &Probe<'_>, s: &Settings) -> Explanation {
    let mut e = Explanation::default();
    let input = bake_input(probe.state, probe.scene.receiver.clone());
    let atlas = atlas(probe, &input);
    let surface = probe.surface;
    let Some(at) = atlas.texel_position(surface.mesh, surface.triangle, surface.barycentric) else {
        return e;
    };
    let own = atlas.corners[surface.mesh][surface.triangle].0;
    let occlusion = Occlusion::new(probe.scene);
    let (w, h) = (atlas.width as i32, atlas.height as i32);
    let texel = |i: i32, j: i32| {
        let (i, j) = (i.clamp(0, w - 1) as u32, j.clamp(0, h - 1) as u32);
        let t = j * atlas.width + i;
        let (kind, value) = match atlas.source_texel(t) {
            Some(src) => {
                let source = atlas.sources[src as usize].expect("a source texel is covered");
                let value = bake_surface_texel(&occlusion, &source, &input.lights);
                (if src == t { Kind::Chart(source.chart) } else { Kind::Padding(source.chart) }, value)
            }
            None => (Kind::Empty, [0, 0, 0, 255]),
        };
        ((i, j), kind, value)
    };
    let taps: Vec<(AtlasTexel, f32)> = lookup(s.filter, at, texel);
    e.steps.push(Step::new(
        "chart",
        own,
        format!(
            "The {} is light-mapped through the atlas: chart {own} of {}, at texel ({:.1}, {:.1}) of {}×{} (padding {})",
            probe.mesh().name,
            atlas.charts.len(),
            at.x,
            at.y,
            atlas.width,
            atlas.height,
            atlas.padding
        ),
        format!(
            "{} освещён через атлас: остров {own} из {}, тексель ({:.1}, {:.1}) из {}×{} (поля {})",
            probe.mesh().name,
            atlas.charts.len(),
            at.x,
            at.y,
            atlas.width,
            atlas.height,
            atlas.padding
        ),
    ));
    let mut foreign = 0.0;
    let (mut g, mut b) = (0.0f32, 0.0f32);
    for (((i, j), kind, value), weight) in &taps {
        let (what_en, what_ru) = match kind {
            Kind::Chart(c) if *c == own => ("its chart's".to_string(), "своего острова".to_string()),
            Kind::Chart(c) => (format!("chart {c}'s"), format!("острова {c}")),
            Kind::Padding(c) if *c == own => {
                ("padding, a copy of its chart's".to_string(), "поле, копия своего острова".to_string())
            }
            Kind::Padding(c) => (format!("padding of chart {c}"), format!("поле острова {c}")),
            Kind::Empty => ("empty (black)".to_string(), "пустой (чёрный)".to_string()),
        };
        let mine = matches!(kind, Kind::Chart(c) | Kind::Padding(c) if *c == own);
        if !mine {
            foreign += weight;
        }
        g += value[1] as f32 / 255.0 * weight;
        b += value[2] as f32 / 255.0 * weight;
        e.steps.push(Step {
            number: Some(if mine { 0.0 } else { *weight }),
            ..Step::new(
                "atlas-texel",
                format!("{i},{j}:{}:{}:{weight:.4}", if mine { "own" } else { "other" }, value[1]),
                format!(
                    "  atlas texel ({i}, {j}), {what_en}: cast visibility {:.3}, weight {weight:.3}",
                    value[1] as f32 / 255.0
                ),
                format!(
                    "  тексель атласа ({i}, {j}), {what_ru}: видимость {:.3}, вес {weight:.3}",
                    value[1] as f32 / 255.0
                ),
            )
        });
    }
    let point = surface.point;
    let face = surface.normal;
    let lights = [(s.light1_on, s.baked_light), (s.light2_on, s.baked_light2)];
    let on = lights.iter().filter(|(o, _)| *o).count().max(1) as f32;
    let faces = |k: usize| (lights[k].0 && face.dot(lights[k].1 - point) > 0.0) as u8 as f32;
    e.visibility = ((faces(0) * g + faces(1) * b) / on).clamp(0.0, 1.0);
    e.steps.push(Step {
        number: Some(foreign),
        ..Step::new(
            "foreign",
            format!("{foreign:.4}"),
            format!("Weight of texels not of this chart: {foreign:.3}; the triangle faces {} of the {} baked lights on; filtered: {:.3}", faces(0) + faces(1), on, e.visibility),
            format!("Вес текселей не этого острова: {foreign:.3}; треугольник обращён к {} из {} включённых источников расчёта; после фильтрации: {:.3}", faces(0) + faces(1), on, e.visibility),
        )
    });
    let stale = s.baked_light != probe.state.common.light || (s.light2_on && s.baked_light2 != s.light2);
    e.steps.push(Step::new(
        "stale",
        stale as u8,
        if stale {
            "The bake is stale: it was baked for another light position"
        } else {
            "The bake is for the current light"
        },
        if stale {
            "Расчёт устарел: он сделан для другого положения источника"
        } else {
            "Расчёт сделан для текущего источника"
        },
    ));
    if (e.visibility >= 0.5) != probe.truth.lit {
        e.cause = Some(if stale {
            (
                "The atlas was baked for the light where it was, not where it is.".into(),
                "Атлас рассчитан для прежнего положения источника, а не для текущего.".into(),
            )
        } else if foreign > 0.0 {
            (
                "A seam: the filter reads texels that are not this chart's (empty or another chart's) at the chart's edge; padding fills them with the chart's own light.".into(),
                "Шов: фильтр читает на краю острова тексели не этого острова (пустые или чужие); поля заполняют их светом самого острова.".into(),
            )
        } else {
            (
                "The texel is wider than the shadow's edge here: its point sees the light otherwise than this one (texel density).".into(),
                "Тексель шире края тени: его точка видит источник иначе, чем эта (плотность текселей).".into(),
            )
        });
    }
    e
}
