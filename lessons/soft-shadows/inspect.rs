//! Soft shadows at one pixel: the shader's `visibility` redone on the CPU, for each
//! method. A map texel stores what the light pass rasterises at its centre: the
//! first surface along the light's ray through it, as its depth along the light's
//! axis scaled 0..1 between the near and far planes, and that squared (1 and 1,
//! the clear value, where the ray meets nothing). The blurs are the GPU's two box
//! passes, across then down, over those texels; `tests/inspect.rs` holds the final
//! value to the GPU mask.

use super::{Method, Settings};
use crate::course::inspect::{camera_ray, f4, Explanation, Mark, Probe, Rays, Step};
use crate::truth::light_frustum::LightFrustum;
use glam::{Vec2, Vec3, Vec4};
use std::cell::RefCell;

struct Map<'a> {
    frustum: LightFrustum,
    size: u32,
    rays: &'a Rays,
    /// Texels after the blur across (the copy) already computed, for the second
    /// pass (a few hundred at most: a list, not a map, keeps the wasm small).
    across: RefCell<Vec<((i32, i32), Vec2)>>,
}

impl Map<'_> {
    fn clamp(&self, (i, j): (i32, i32)) -> (i32, i32) {
        let n = self.size as i32;
        (i.clamp(0, n - 1), j.clamp(0, n - 1))
    }

    fn scaled(&self, distance: f32) -> f32 {
        (distance - self.frustum.near) / (self.frustum.far - self.frustum.near)
    }

    /// The light pass's texel: (d, d²) of the first surface through its centre.
    fn raw(&self, texel: (i32, i32)) -> Vec2 {
        let (i, j) = self.clamp(texel);
        {
            let n = self.size as f32;
            let x = (i as f32 + 0.5) / n * 2.0 - 1.0;
            let y = 1.0 - (j as f32 + 0.5) / n * 2.0;
            let inverse = self.frustum.light_clip_from_world.inverse();
            let unproject = |z: f32| {
                let p = inverse * Vec4::new(x, y, z, 1.0);
                p.truncate() / p.w
            };
            let near = unproject(0.0);
            let dir = unproject(1.0) - near;
            match self.rays.first(near, dir, 0.0, 1.0) {
                Some((_, _, t)) => {
                    let w = (self.frustum.light_clip_from_world * (near + dir * t).extend(1.0)).w;
                    let d = self.scaled(w);
                    Vec2::new(d, d * d)
                }
                None => Vec2::ONE,
            }
        }
    }

    /// One box pass of radius `r` along `step` over `read`, as `fs_blur` computes it.
    fn box_pass(
        &self,
        at: (i32, i32),
        step: (i32, i32),
        r: i32,
        esm_c: Option<f32>,
        read: impl Fn((i32, i32)) -> Vec2,
    ) -> Vec2 {
        let taps: Vec<Vec2> =
            (-r..=r).map(|k| read(self.clamp((at.0 + step.0 * k, at.1 + step.1 * k)))).collect();
        let n = (2 * r + 1) as f32;
        match esm_c {
            Some(c) => {
                let top = taps.iter().fold(-1e9f32, |m, t| m.max(t.x));
                let sum: f32 = taps.iter().map(|t| (c * (t.x - top)).exp()).sum();
                Vec2::new(top + (sum / n).ln() / c, 0.0)
            }
            None => taps.iter().copied().sum::<Vec2>() / n,
        }
    }

    /// The texel the camera pass reads: raw, or blurred across then down.
    fn read(&self, texel: (i32, i32), blur: i32, esm_c: Option<f32>) -> Vec2 {
        let texel = self.clamp(texel);
        if blur == 0 {
            return self.raw(texel);
        }
        let across = |t: (i32, i32)| {
            if let Some((_, v)) = self.across.borrow().iter().find(|(k, _)| *k == t) {
                return *v;
            }
            let v = self.box_pass(t, (1, 0), blur, esm_c, |u| self.raw(u));
            self.across.borrow_mut().push((t, v));
            v
        };
        self.box_pass(texel, (0, 1), blur, esm_c, across)
    }

    fn lit_at(&self, t: Vec2, d: f32) -> bool {
        d <= self.raw((t.x.floor() as i32, t.y.floor() as i32)).x
    }

    /// `in_map`: texels across and down, and the scaled depth.
    fn in_map(&self, p: Vec3) -> Vec3 {
        let c = self.frustum.light_clip_from_world * p.extend(1.0);
        let ndc = c.truncate().truncate() / c.w;
        let n = self.size as f32;
        Vec3::new((ndc.x * 0.5 + 0.5) * n, (0.5 - ndc.y * 0.5) * n, self.scaled(c.w))
    }
}

fn vogel(k: u32, n: u32, spin: f32) -> Vec2 {
    let r = ((k as f32 + 0.5) / n as f32).sqrt();
    let a = k as f32 * 2.399963 + spin;
    Vec2::new(a.cos(), a.sin()) * r
}

/// The shader's turn per pixel (interleaved gradient noise), at the pixel's centre.
fn spin(pixel: Vec2) -> f32 {
    let fract = |v: f32| v - v.floor();
    std::f32::consts::TAU * fract(52.982_92 * fract(pixel.dot(Vec2::new(0.067_110_56, 0.005_837_15))))
}

/// `depth_gradient`: the receiver's scaled depth per map texel, from the map
/// position of the neighbouring pixels' points on this triangle's plane.
fn depth_gradient(probe: &Probe<'_>, map: &Map<'_>) -> Vec2 {
    let (i, j) = probe.pixel;
    let (p, n) = (probe.surface.point, probe.surface.normal);
    let on_plane = |pixel: (u32, u32)| {
        let (o, d) = camera_ray(probe.clip_from_world, pixel, probe.size);
        let t = n.dot(p - o) / n.dot(d);
        map.in_map(o + d * t)
    };
    let centre = map.in_map(p);
    // The quad's neighbour: the rasteriser differences pixel pairs (2k, 2k + 1).
    let (ix, jy) = (i ^ 1, j ^ 1);
    let sx = if ix > i { 1.0 } else { -1.0 };
    let sy = if jy > j { 1.0 } else { -1.0 };
    let dx = (on_plane((ix, j)) - centre) * sx;
    let dy = (on_plane((i, jy)) - centre) * sy;
    let det = dx.x * dy.y - dx.y * dy.x;
    if det.abs() < 1e-12 {
        return Vec2::ZERO;
    }
    let g = Vec2::new(dy.y * dx.z - dx.y * dy.z, dx.x * dy.z - dy.x * dx.z) / det;
    g.clamp(Vec2::splat(-0.02), Vec2::splat(0.02))
}

pub fn inspect(probe: &Probe<'_>) -> Explanation {
    let s: Settings = probe.state.settings();
    let light = probe.state.common.light;
    let (point, face) = (probe.surface.point, probe.surface.normal);
    let map = Map {
        frustum: LightFrustum::of_scene(probe.scene, light),
        size: s.map_size,
        rays: probe.rays,
        across: Default::default(),
    };
    let mut e = Explanation::default();
    let colour = if probe.truth.lit { [255, 220, 60] } else { [255, 80, 60] };
    e.marks.push(Mark { from: point, to: light, colour });
    let to_light = (light - point).normalize();
    let cos_theta = face.dot(to_light);
    if cos_theta <= 0.0 {
        e.steps.push(Step::new(
            "faces_light",
            0,
            "The surface faces away from the light's centre: unlit, no map needed",
            "Поверхность отвёрнута от центра источника: не освещена, карта не нужна",
        ));
        return e;
    }
    let grad = depth_gradient(probe, &map);
    let slope = (face.cross(map.frustum.axis).length() / cos_theta).min(10.0);
    let tan_half = (map.frustum.fov_y * 0.5).tan();
    let z = (map.frustum.light_clip_from_world * point.extend(1.0)).w;
    let footprint = 2.0 * z * tan_half / s.map_size as f32;
    let biased = point + to_light * (s.bias + s.slope * footprint * slope);
    let clip = map.frustum.light_clip_from_world * biased.extend(1.0);
    let ndc = clip.truncate().truncate() / clip.w;
    if clip.w <= 0.0 || ndc.x.abs() > 1.0 || ndc.y.abs() > 1.0 {
        e.visibility = 1.0;
        e.steps.push(Step::outside_frustum());
        return e;
    }
    let n = s.map_size as f32;
    let t = Vec2::new(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5) * n;
    let d = map.scaled(clip.w);
    e.steps.push(Step::number(
        "fragment_depth",
        d,
        format!("The point's depth from the light (biased, scaled 0..1): {}", f4(d)),
        format!("Глубина точки от источника (со смещением, 0..1): {}", f4(d)),
    ));
    let method = if s.method == Method::Pcss && s.light_size <= 0.0 { Method::Hard } else { s.method };
    e.visibility = match method {
        Method::Hard => {
            let stored = map.raw((t.x.floor() as i32, t.y.floor() as i32)).x;
            e.steps.push(Step::number(
                "stored_depth",
                stored,
                format!("The texel stores {}: {}", f4(stored), if d <= stored { "lit" } else { "shadow" }),
                format!(
                    "Тексель хранит {}: {}",
                    f4(stored),
                    if d <= stored { "точка освещена" } else { "точка в тени" }
                ),
            ));
            (d <= stored) as u8 as f32
        }
        Method::Pcf => {
            let r = s.pcf_radius as i32;
            let mut lit = 0;
            for y in -r..=r {
                for x in -r..=r {
                    let o = Vec2::new(x as f32, y as f32);
                    lit += map.lit_at(t + o, d + grad.dot(o)) as u32;
                }
            }
            let taps = ((2 * r + 1) * (2 * r + 1)) as u32;
            e.steps.push(Step::new(
                "taps_lit",
                format!("{lit}/{taps}"),
                format!("{lit} of the {taps} texels around the point are not in front of it (each against the receiver's plane there)"),
                format!("{lit} из {taps} текселей вокруг точки не ближе к источнику, чем она (каждый сравнивается с плоскостью приёмника под ним)"),
            ));
            lit as f32 / taps as f32
        }
        Method::Pcss => {
            let near = map.frustum.near;
            let per_texel = n / (2.0 * tan_half);
            let search = (0.5 * s.light_size * (clip.w - near) / (clip.w * near) * per_texel).min(128.0);
            let turn = spin(Vec2::new(probe.pixel.0 as f32 + 0.5, probe.pixel.1 as f32 + 0.5));
            let count = s.search_samples.max(1);
            let (mut blockers, mut sum) = (0u32, 0.0f32);
            for k in 0..count {
                let o = vogel(k, count, turn) * search;
                let stored = map.raw(((t.x + o.x).floor() as i32, (t.y + o.y).floor() as i32)).x;
                if stored < d + grad.dot(o) {
                    blockers += 1;
                    sum += stored;
                }
            }
            e.steps.push(Step::new(
                "blockers",
                format!("{blockers}/{count}"),
                format!("Blocker search: {blockers} of {count} samples within {search:.1} texels are in front of the point"),
                format!("Поиск блокеров: {blockers} из {count} выборок в радиусе {search:.1} текселя ближе к источнику, чем точка"),
            ));
            if blockers == 0 {
                1.0
            } else {
                let blocker = near + sum / blockers as f32 * (map.frustum.far - near);
                let penumbra = (clip.w - blocker) * s.light_size / blocker;
                let radius = (0.5 * penumbra / footprint).max(0.5);
                e.steps.push(Step::number(
                    "penumbra",
                    penumbra,
                    format!("Blocker at {blocker:.3}, receiver at {:.3} from the light: penumbra {} wide, a filter of radius {radius:.1} texels", clip.w, f4(penumbra)),
                    format!("Блокер на {blocker:.3}, приёмник на {:.3} от источника: полутень шириной {}, фильтр радиусом {radius:.1} текселя", clip.w, f4(penumbra)),
                ));
                let taps = s.filter_samples.max(1);
                let lit = (0..taps)
                    .filter(|&k| {
                        let o = vogel(k, taps, turn) * radius;
                        map.lit_at(t + o, d + grad.dot(o))
                    })
                    .count();
                lit as f32 / taps as f32
            }
        }
        Method::Vsm | Method::Esm => {
            let blur = super::blur_radius(&s) as i32;
            let esm = (method == Method::Esm).then_some(s.esm_c.max(1.0));
            let q = t - Vec2::splat(0.5);
            let (i, j) = (q.x.floor() as i32, q.y.floor() as i32);
            let f = q - q.floor();
            let at = |di, dj| map.read((i + di, j + dj), blur, esm);
            let m = at(0, 0).lerp(at(1, 0), f.x).lerp(at(0, 1).lerp(at(1, 1), f.x), f.y);
            // ESM's blur keeps the log-average of exp(c·d); VSM's the mean and variance.
            let variance = (m.y - m.x * m.x).max(s.min_variance);
            let (en, ru) = match esm {
                Some(_) => ("log-average".to_string(), "лог-средняя".to_string()),
                None => {
                    (format!("variance {variance:.6}, mean"), format!("дисперсия {variance:.6}, средняя"))
                }
            };
            e.steps.push(Step::number(
                "mean_depth",
                m.x,
                format!("Blurred map: {en} depth {}", f4(m.x)),
                format!("Размытая карта: {ru} глубина {}", f4(m.x)),
            ));
            if let Some(c) = esm {
                (c * (m.x - d)).exp().clamp(0.0, 1.0)
            } else {
                if d <= m.x {
                    1.0
                } else {
                    let gap = d - m.x;
                    let p = variance / (variance + gap * gap);
                    let bleed = s.bleed.min(0.95);
                    ((p - bleed) / (1.0 - bleed)).clamp(0.0, 1.0)
                }
            }
        }
    };
    traced(probe, &s, map.frustum.axis, &mut e);
    e
}

/// What the ray tracer says at the point, beside the method's reading: the share of
/// the light the point sees, and the penumbra its true blockers cast by similar
/// triangles, w = (d_r − d_b)·w_light/d_b, with d_b the mean depth along the
/// light's axis of what blocks each blocked light sample: the width PCSS's blocker
/// search estimates from the map.
fn traced(probe: &Probe<'_>, s: &Settings, axis: Vec3, e: &mut Explanation) {
    let light = probe.state.truth_light(probe.scene);
    let (point, normal) = (probe.surface.point, probe.surface.normal);
    let seen = probe.truth.visibility;
    e.steps.push(Step::number(
        "true_visibility",
        seen,
        format!(
            "The ray tracer: the point sees {} of the light (samples: {})",
            f4(seen),
            light.samples.len()
        ),
        format!("Трассировщик: точка видит {} источника (выборок: {})", f4(seen), light.samples.len()),
    ));
    let origin = point + normal * crate::truth::visibility::EPSILON;
    let depth = |p: Vec3| (p - light.light.position).dot(axis);
    let (mut blocked, mut sum) = (0u32, 0.0f32);
    for &sample in &light.samples {
        if let Some((_, _, t)) = probe.rays.first(origin, sample - origin, 0.0, 1.0) {
            blocked += 1;
            sum += depth(origin + (sample - origin) * t);
        }
    }
    if blocked == 0 || s.light_size <= 0.0 {
        return;
    }
    let (d_b, d_r) = (sum / blocked as f32, depth(point));
    let width = (d_r - d_b) * s.light_size / d_b.max(1e-4);
    e.steps.push(Step::number(
        "true_penumbra",
        width,
        format!("Its true blockers lie {d_b:.3} from the light on average, the point {d_r:.3}: a penumbra {} wide by similar triangles", f4(width)),
        format!("Её истинные блокеры в среднем на {d_b:.3} от источника, точка на {d_r:.3}: полутень шириной {} по подобным треугольникам", f4(width)),
    ));
}
