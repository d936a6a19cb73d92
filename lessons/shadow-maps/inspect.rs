//! Shadow maps at one pixel: the shader's `visibility` redone on the CPU. The
//! stored depth of a map texel is what the light's depth pass rasterises at the
//! texel's centre: the first surface along the light's ray through it, its depth
//! z/w in the light's clip space (1, the clear value, where the ray meets nothing).

use super::{Filter, LightFrustum, Settings};
use crate::course::inspect::{f4, Explanation, Mark, Probe, Rays, Step};
use glam::{Vec3, Vec4};

/// One texel of the map as the camera pass reads it.
#[derive(Clone, Copy, Debug)]
struct Tap {
    texel: (i32, i32),
    stored: f32,
    /// The mesh the light sees first through the texel's centre.
    seen: Option<usize>,
    passes: bool,
}

/// The map's view of the scene: the light's frustum and its rays.
struct Map<'a> {
    frustum: LightFrustum,
    size: u32,
    rays: &'a Rays,
}

impl Map<'_> {
    /// The texel's stored depth (the first surface through its centre) and which
    /// mesh that surface is.
    fn stored(&self, (i, j): (i32, i32)) -> (f32, Option<usize>) {
        let n = self.size as i32;
        let (i, j) = (i.clamp(0, n - 1), j.clamp(0, n - 1)); // clamp-to-edge addressing
        let x = (i as f32 + 0.5) / n as f32 * 2.0 - 1.0;
        let y = 1.0 - (j as f32 + 0.5) / n as f32 * 2.0;
        let (origin, dir) = self.ray(x, y);
        match self.rays.first(origin, dir, 0.0, 1.0) {
            Some((mesh, _, t)) => (self.depth(origin + dir * t), Some(mesh)),
            None => (1.0, None),
        }
    }

    /// The light's ray through light-clip (x, y), near plane to far plane.
    fn ray(&self, x: f32, y: f32) -> (Vec3, Vec3) {
        let inverse = self.frustum.light_clip_from_world.inverse();
        let unproject = |z: f32| {
            let p = inverse * Vec4::new(x, y, z, 1.0);
            p.truncate() / p.w
        };
        let near = unproject(0.0);
        (near, unproject(1.0) - near)
    }

    fn depth(&self, p: Vec3) -> f32 {
        let c = self.frustum.light_clip_from_world * p.extend(1.0);
        c.z / c.w
    }

    fn tap(&self, texel: (i32, i32), reference: f32) -> Tap {
        let (stored, seen) = self.stored(texel);
        // The sampler's comparison: LessEqual, the reference against the texel.
        Tap { texel, stored, seen, passes: reference <= stored }
    }
}

pub fn inspect(probe: &Probe<'_>) -> Explanation {
    let s: Settings = probe.state.settings();
    let light = probe.state.common.light;
    let (point, face) = (probe.surface.point, probe.surface.normal);
    let map = Map { frustum: LightFrustum::of_scene(probe.scene, light), size: s.map_size, rays: probe.rays };
    let mut e = Explanation::default();
    let to_light = (light - point).normalize();
    let cos_theta = face.dot(to_light);
    e.marks.push(shadow_ray(probe, point, light));
    if cos_theta <= 0.0 {
        e.steps.push(Step::new(
            "faces_light",
            0,
            "The surface faces away from the light (N·L ≤ 0): in shadow, no map needed",
            "Поверхность отвёрнута от источника (N·L ≤ 0): в тени, карта не нужна",
        ));
        return e; // visibility 0
    }
    // The shader's bias: a constant plus the slope term, in world units toward the light.
    let slope = (face.cross(map.frustum.axis).length() / cos_theta).min(10.0);
    let w = (map.frustum.light_clip_from_world * point.extend(1.0)).w;
    let footprint = 2.0 * w * (map.frustum.fov_y * 0.5).tan() / s.map_size as f32;
    let slope_term = s.slope * footprint * slope;
    let biased = point + to_light * (s.bias + slope_term);
    let clip = map.frustum.light_clip_from_world * biased.extend(1.0);
    e.steps.push(Step::new(
        "light_clip",
        format!("{:.4},{:.4},{:.4},{:.4}", clip.x, clip.y, clip.z, clip.w),
        format!(
            "Light-space clip position (biased point): ({:.3}, {:.3}, {:.4}, {:.3})",
            clip.x, clip.y, clip.z, clip.w
        ),
        format!(
            "Позиция в пространстве света (со смещением): ({:.3}, {:.3}, {:.4}, {:.3})",
            clip.x, clip.y, clip.z, clip.w
        ),
    ));
    e.steps.push(Step::new(
        "bias",
        format!("{},{}", f4(s.bias), f4(slope_term)),
        format!(
            "Bias toward the light: constant {} + slope {} × texel {} × {:.2} = {} world units",
            f4(s.bias),
            s.slope,
            f4(footprint),
            slope,
            f4(s.bias + slope_term)
        ),
        format!(
            "Смещение к источнику: постоянное {} + наклон {} × тексель {} × {:.2} = {} ед.",
            f4(s.bias),
            s.slope,
            f4(footprint),
            slope,
            f4(s.bias + slope_term)
        ),
    ));
    if clip.w <= 0.0 {
        e.visibility = 1.0;
        e.steps.push(Step::new(
            "outside",
            1,
            "Behind the light: the map knows nothing, counted lit",
            "За источником: карта ничего не знает, считается освещённой",
        ));
        return e;
    }
    let ndc = clip.truncate() / clip.w;
    if ndc.x.abs() > 1.0 || ndc.y.abs() > 1.0 || ndc.z < 0.0 || ndc.z > 1.0 {
        e.visibility = 1.0;
        e.steps.push(Step::outside_frustum());
        return e;
    }
    let reference = ndc.z;
    let (u, v) = (ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5);
    let n = s.map_size as f32;
    e.steps.push(Step::number(
        "fragment_depth",
        reference,
        format!("The fragment's depth from the light: {}", f4(reference)),
        format!("Глубина фрагмента от источника: {}", f4(reference)),
    ));
    let taps: Vec<(Tap, f32)> = match s.filter {
        Filter::Pcf => {
            let r = (s.pcf.max(1) / 2) as i32;
            let weight = 1.0 / ((2 * r + 1) * (2 * r + 1)) as f32;
            (-r..=r)
                .flat_map(|y| (-r..=r).map(move |x| (x, y)))
                .map(|(x, y)| {
                    // Each tap samples uv + (x, y) texels, nearest.
                    let (tu, tv) = (u + x as f32 / n, v + y as f32 / n);
                    (map.tap(((tu * n).floor() as i32, (tv * n).floor() as i32), reference), weight)
                })
                .collect()
        }
        Filter::Hardware => {
            // The linear comparison sampler: the four texels around the sample
            // point, each compared, blended bilinearly.
            let (x, y) = (u * n - 0.5, v * n - 0.5);
            let (i, j) = (x.floor() as i32, y.floor() as i32);
            // The weights to 1/256 of a texel: samplers keep a few bits of sub-texel
            // position (8 here, which matched lavapipe's masks best of 4 to 8).
            let fraction = |f: f32| ((f - f.floor()) * 256.0).floor() / 256.0;
            let (fx, fy) = (fraction(x), fraction(y));
            vec![
                (map.tap((i, j), reference), (1.0 - fx) * (1.0 - fy)),
                (map.tap((i + 1, j), reference), fx * (1.0 - fy)),
                (map.tap((i, j + 1), reference), (1.0 - fx) * fy),
                (map.tap((i + 1, j + 1), reference), fx * fy),
            ]
        }
        Filter::None => vec![(map.tap(((u * n).floor() as i32, (v * n).floor() as i32), reference), 1.0)],
    };
    e.visibility = taps.iter().map(|(t, w)| if t.passes { *w } else { 0.0 }).sum::<f32>().clamp(0.0, 1.0);
    let name = |m: Option<usize>| m.map_or("nothing", |m| probe.scene.meshes[m].name);
    if let [(tap, _)] = taps.as_slice() {
        let (i, j) = tap.texel;
        e.steps.push(Step::new(
            "texel",
            format!("{i},{j}"),
            format!(
                "Map texel ({i}, {j}) of {0}×{0}: it stores depth {1}, the {2}",
                s.map_size,
                f4(tap.stored),
                name(tap.seen)
            ),
            format!(
                "Тексель карты ({i}, {j}) из {0}×{0}: глубина {1}, {2}",
                s.map_size,
                f4(tap.stored),
                name(tap.seen)
            ),
        ));
        e.steps.push(Step::number(
            "stored_depth",
            tap.stored,
            comparison(reference, tap, Lang2::En),
            comparison(reference, tap, Lang2::Ru),
        ));
    } else {
        for (tap, w) in &taps {
            let (i, j) = tap.texel;
            e.steps.push(Step::new(
                "tap",
                format!("{i},{j}:{}:{}", f4(tap.stored), tap.passes as u8),
                format!(
                    "  texel ({i}, {j}) stores {} ({}), {} × {:.3}",
                    f4(tap.stored),
                    name(tap.seen),
                    if tap.passes { "lit" } else { "shadow" },
                    w
                ),
                format!(
                    "  тексель ({i}, {j}): {} ({}), {} × {:.3}",
                    f4(tap.stored),
                    name(tap.seen),
                    if tap.passes { "свет" } else { "тень" },
                    w
                ),
            ));
        }
        let lit = taps.iter().filter(|(t, _)| t.passes).count();
        e.steps.push(Step::new(
            "taps_lit",
            format!("{lit}/{}", taps.len()),
            format!(
                "{lit} of {} taps pass (stored depth ≥ the fragment's); weighted: {:.3}",
                taps.len(),
                e.visibility
            ),
            format!(
                "{lit} из {} выборок проходят (глубина в карте ≥ глубины фрагмента); с весами: {:.3}",
                taps.len(),
                e.visibility
            ),
        ));
    }
    e.marks.extend(footprint_marks(&map, &taps));
    e.cause = cause(probe, &taps, reference, e.visibility);
    e
}

#[derive(Clone, Copy)]
enum Lang2 {
    En,
    Ru,
}

fn comparison(reference: f32, tap: &Tap, lang: Lang2) -> String {
    let d = tap.stored - reference;
    match (tap.passes, lang) {
        (true, Lang2::En) => {
            format!("Fragment {} ≤ stored {} (by {:.5}): lit", f4(reference), f4(tap.stored), d)
        }
        (true, Lang2::Ru) => {
            format!("Фрагмент {} ≤ карта {} (на {:.5}): свет", f4(reference), f4(tap.stored), d)
        }
        (false, Lang2::En) => {
            format!("Fragment {} > stored {} (by {:.5}): shadow", f4(reference), f4(tap.stored), -d)
        }
        (false, Lang2::Ru) => {
            format!("Фрагмент {} > карта {} (на {:.5}): тень", f4(reference), f4(tap.stored), -d)
        }
    }
}

/// Why the map's answer differs from the truth, in the lesson's terms.
fn cause(
    probe: &Probe<'_>,
    taps: &[(Tap, f32)],
    reference: f32,
    visibility: f32,
) -> Option<(String, String)> {
    let own = probe.surface.mesh;
    let truth = probe.truth.lit;
    if (visibility >= 0.5) == truth {
        return None;
    }
    if truth {
        // A false shadow: some tap's stored depth is in front of the fragment.
        let failing = taps.iter().map(|(t, _)| t).find(|t| !t.passes)?;
        return Some(if failing.seen == Some(own) {
            (
                format!("Acne: the texel stores this same surface at {}, in front of the fragment's {} by {:.5}, more than the bias moved it.", f4(failing.stored), f4(reference), reference - failing.stored),
                format!("Акне: тексель хранит эту же поверхность на глубине {}, ближе фрагмента ({}) на {:.5}, больше, чем сдвинуло смещение.", f4(failing.stored), f4(reference), reference - failing.stored),
            )
        } else {
            (
                "The texel's footprint reaches past an occluder's edge: at this map size one texel covers this point and the occluder (staircase).".into(),
                "Тексель шире края заслоняющего объекта: при таком размере карты он накрывает и эту точку, и объект (ступеньки).".into(),
            )
        });
    }
    // A missed shadow.
    let blocker = probe.truth.blocker;
    Some(match blocker {
        Some((name, distance)) if distance < 0.5 => (
            format!("Peter-panning: the {name} blocks the light {distance:.3} from the point, and the bias moved the compared point toward the light past it (or the map's texel missed it)."),
            format!("Питер-пэнинг: {name} перекрывает свет в {distance:.3} от точки, а смещение сдвинуло сравниваемую точку к источнику за него (или тексель карты его не застал)."),
        ),
        _ => (
            "The map's texel misses the occluder's edge that really shadows this point: the map's resolution (staircase).".into(),
            "Тексель карты не застал край объекта, который на самом деле затеняет точку: разрешение карты (ступеньки).".into(),
        ),
    })
}

/// The shadow ray from the point to the light, yellow, and red from where it is
/// blocked (the truth's blocker).
fn shadow_ray(probe: &Probe<'_>, point: Vec3, light: Vec3) -> Mark {
    let colour = if probe.truth.lit { [255, 220, 60] } else { [255, 80, 60] };
    Mark { from: point, to: light, colour }
}

/// Each tap's texel footprint: where the light's rays through its corners meet the
/// scene, as four edges.
fn footprint_marks(map: &Map<'_>, taps: &[(Tap, f32)]) -> Vec<Mark> {
    let n = map.size as f32;
    let mut marks = Vec::new();
    for (tap, _) in taps.iter().take(25) {
        let (i, j) = (tap.texel.0 as f32, tap.texel.1 as f32);
        let corners: Vec<Option<Vec3>> = [(i, j), (i + 1.0, j), (i + 1.0, j + 1.0), (i, j + 1.0)]
            .iter()
            .map(|&(a, b)| {
                let (origin, dir) = map.ray(a / n * 2.0 - 1.0, 1.0 - b / n * 2.0);
                map.rays.first(origin, dir, 0.0, 1.0).map(|(_, _, t)| origin + dir * t)
            })
            .collect();
        let colour = if tap.passes { [120, 230, 120] } else { [240, 90, 90] };
        for k in 0..4 {
            if let (Some(a), Some(b)) = (corners[k], corners[(k + 1) % 4]) {
                marks.push(Mark { from: a, to: b, colour });
            }
        }
    }
    marks
}
