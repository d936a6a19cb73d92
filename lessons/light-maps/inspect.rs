//! Light maps at one pixel. On the receiver: the map's texel under the point, its
//! baked value (the bake's own `bake_texel`, for the lights *as baked*), how many
//! of the light's samples it sees, and the texture lookup's filter between texels.
//! On an occluder (not baked in this lesson): lit directly, each light counted
//! where the surface faces it, with no shadow at all.

use super::bake::{bake_texel, texel_centre};
use super::{bake_input, Filter, Settings};
use crate::course::inspect::{Explanation, Mark, Probe, Step};
use crate::truth::scene::Role;
use crate::truth::visibility::Occlusion;

/// A map texel: its (i, j), its centre on the receiver, its baked visibility (0..255).
type Texel = ((u32, u32), glam::Vec3, u8);

pub fn inspect(probe: &Probe<'_>) -> Explanation {
    let s: Settings = probe.state.settings();
    let mut e = Explanation::default();
    let point = probe.surface.point;
    if probe.mesh().role != Role::Receiver {
        return occluder(probe, &s);
    }
    let receiver = probe.scene.receiver;
    let input = bake_input(probe.state, receiver);
    let n = input.size;
    let (tu, tv) = receiver.plane.tangents();
    let p = point - receiver.plane.point;
    let (u, v) = (p.dot(tu) / receiver.size + 0.5, p.dot(tv) / receiver.size + 0.5);
    let occlusion = Occlusion::new(probe.scene);
    // One texel's baked visibility (the G channel, 0..255), clamped to the edge.
    let texel = |i: i32, j: i32| {
        let (i, j) = (i.clamp(0, n as i32 - 1) as u32, j.clamp(0, n as i32 - 1) as u32);
        let centre = texel_centre(&receiver, n, i, j);
        ((i, j), centre, bake_texel(&occlusion, &receiver.plane, centre, &input.lights)[1])
    };
    let taps: Vec<(Texel, f32)> = match s.filter {
        Filter::Nearest => {
            vec![(texel((u * n as f32).floor() as i32, (v * n as f32).floor() as i32), 1.0)]
        }
        Filter::Bilinear => {
            let (x, y) = (u * n as f32 - 0.5, v * n as f32 - 0.5);
            let (i, j) = (x.floor() as i32, y.floor() as i32);
            let (fx, fy) = (x - x.floor(), y - y.floor());
            vec![
                (texel(i, j), (1.0 - fx) * (1.0 - fy)),
                (texel(i + 1, j), fx * (1.0 - fy)),
                (texel(i, j + 1), (1.0 - fx) * fy),
                (texel(i + 1, j + 1), fx * fy),
            ]
        }
    };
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

/// An occluder: not baked here, lit directly, each light on counted where the
/// surface faces it (the shader's `faces`), so it casts no shadow on itself or on
/// the others.
fn occluder(probe: &Probe<'_>, s: &Settings) -> Explanation {
    let face = probe.surface.normal;
    let point = probe.surface.point;
    let lights = [(s.light1_on, probe.state.common.light), (s.light2_on, s.light2)];
    let on = lights.iter().filter(|(o, _)| *o).count().max(1) as f32;
    let faces = lights.iter().filter(|(o, l)| *o && face.dot(*l - point) > 0.0).count() as f32;
    let mut e = Explanation { visibility: faces / on, ..Default::default() };
    e.steps.push(Step::new(
        "occluder",
        format!("{}", faces as u32),
        format!("The {} is not light-mapped in this lesson: lit directly, it faces {} of the {} lights on, with no shadows", probe.mesh().name, faces, on),
        format!("{} в этом уроке без карты освещения: освещён напрямую, обращён к {} из {} включённых источников, без теней", probe.mesh().name, faces, on),
    ));
    if (e.visibility >= 0.5) != probe.truth.lit {
        e.cause = Some((
            "Only the receiver is baked: a shadow that falls on an occluder is not in any map.".into(),
            "Рассчитан только приёмник: тень, падающая на объект, не попадает ни в одну карту.".into(),
        ));
    }
    e
}
