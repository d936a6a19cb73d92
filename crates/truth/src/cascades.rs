//! Fitting a sun's shadow map to what the camera sees, the math of the cascades
//! lesson: where the view is split (Zhang et al. 2006's practical split scheme),
//! the corners of each slice of the view frustum, and the sun's orthographic
//! projection over a slice, either tight (the slice's box in light space) or
//! stabilised (Valient 2008: a bounding sphere, so turning the camera does not
//! rescale the map, and a centre snapped to whole texels, so moving it does not
//! resample the map). Pure glam: the GPU lesson draws with these matrices, and the
//! tests measure them without a GPU.

use glam::{Mat4, Vec2, Vec3, Vec3Swizzles};

/// The most cascades the lesson draws (a texture array of this many layers).
pub const MAX_CASCADES: u32 = 4;

/// The camera whose view the maps are fitted to: a symmetric perspective frustum.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewFrustum {
    pub eye: Vec3,
    /// Unit direction the camera looks along.
    pub forward: Vec3,
    /// Vertical field of view, radians.
    pub fov_y: f32,
    /// Width over height.
    pub aspect: f32,
    pub near: f32,
    pub far: f32,
}

impl ViewFrustum {
    /// Unit right and up of the camera (up as close to +Y as the view allows).
    pub fn basis(&self) -> (Vec3, Vec3) {
        let f = self.forward.try_normalize().unwrap_or(-Vec3::Z);
        let right = f.cross(Vec3::Y).try_normalize().unwrap_or(Vec3::X);
        (right, right.cross(f))
    }

    pub fn clip_from_world(&self) -> Mat4 {
        let (_, up) = self.basis();
        Mat4::perspective_rh(self.fov_y, self.aspect, self.near, self.far)
            * Mat4::look_to_rh(self.eye, self.forward.normalize(), up)
    }

    /// The eight corners of the slice between view depths `d0` and `d1` (distances
    /// along `forward`, not along each ray): four at `d0`, then four at `d1`.
    pub fn slice_corners(&self, d0: f32, d1: f32) -> [Vec3; 8] {
        let (right, up) = self.basis();
        let f = self.forward.normalize();
        let ty = (self.fov_y * 0.5).tan();
        let tx = ty * self.aspect;
        let mut out = [Vec3::ZERO; 8];
        for (k, d) in [d0, d1].into_iter().enumerate() {
            for (c, (sx, sy)) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)].into_iter().enumerate()
            {
                out[k * 4 + c] = self.eye + f * d + right * (sx * tx * d) + up * (sy * ty * d);
            }
        }
        out
    }
}

/// The view depths where `count` cascades meet, from `near` to `far` (count + 1
/// values, the first `near`, the last `far`): Zhang et al.'s practical split,
/// C_i = λ · n · (f / n)^(i/N) + (1 − λ) · (n + (f − n) · i / N), between the
/// uniform split (λ = 0) and the logarithmic one (λ = 1), which keeps a texel's
/// size in proportion to its distance. The inputs are clamped: `count` to
/// 1..=[`MAX_CASCADES`], `lambda` to 0..1, `near` above zero and `far` beyond it, so
/// the result always rises strictly from `near` to `far`.
pub fn split_distances(near: f32, far: f32, count: u32, lambda: f32) -> Vec<f32> {
    let n = if near.is_finite() { near.max(1e-3) } else { 1e-3 };
    let f = if far.is_finite() { far.max(n * 1.001) } else { n * 1.001 };
    let count = count.clamp(1, MAX_CASCADES);
    let lambda = if lambda.is_finite() { lambda.clamp(0.0, 1.0) } else { 0.5 };
    (0..=count)
        .map(|i| {
            if i == 0 {
                return n;
            }
            if i == count {
                return f;
            }
            let s = i as f32 / count as f32;
            lambda * n * (f / n).powf(s) + (1.0 - lambda) * (n + (f - n) * s)
        })
        .collect()
}

/// The sun's view: looking along `-toward` from the origin, up as close to +Y as
/// the sun allows (+Z for a sun straight overhead).
pub fn light_from_world(toward: Vec3) -> Mat4 {
    let dir = -toward.try_normalize().unwrap_or(Vec3::Y);
    let up = if dir.y.abs() > 0.999 { Vec3::Z } else { Vec3::Y };
    Mat4::look_to_rh(Vec3::ZERO, dir, up)
}

/// One shadow map's projection: light clip space from world, and the world size
/// of its texels (x and y of the map; equal for a stabilised fit).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightFit {
    pub clip_from_world: Mat4,
    /// The same projection after the sun's view ([`light_from_world`], one for every
    /// map of a sun): an orthographic projection only scales and offsets light
    /// space, `clip = scale * light + offset`, each axis on its own.
    pub scale: Vec3,
    pub offset: Vec3,
    pub texel: Vec2,
    pub resolution: u32,
}

impl LightFit {
    /// Where `p` falls on the map, in texels from its top-left corner.
    pub fn texel_of(&self, p: Vec3) -> Vec2 {
        let c = self.clip_from_world.project_point3(p).xy();
        Vec2::new((c.x + 1.0) * 0.5, (1.0 - c.y) * 0.5) * self.resolution as f32
    }

    /// Whether `p` lies inside the map's square (its depth range holds every caster).
    pub fn covers(&self, p: Vec3) -> bool {
        let c = self.clip_from_world.project_point3(p);
        c.x.abs() <= 1.0 && c.y.abs() <= 1.0
    }
}

/// How the sun's projection is fitted to a set of points.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fit {
    /// The points' box in light space: as few texels wasted as can be, but it
    /// changes size as the camera turns and slides by fractions of a texel as it moves.
    Tight,
    /// A sphere around the points, its radius rounded up and its centre snapped to
    /// whole texels: the same size whichever way the camera turns, and a world point
    /// stays on the same spot of its texel as the camera moves.
    Stable,
}

/// How finely a stabilised fit's radius is rounded (world units): a radius that
/// changes by float round-off from frame to frame would rescale the map.
const RADIUS_STEP: f32 = 1.0 / 64.0;

/// The sun's (`toward`) orthographic projection over `points` (a slice's corners,
/// or the scene's box for one map over everything), `resolution` texels square,
/// with a depth range that holds every point of `casters` (the scene's box: an
/// occluder outside the slice, toward the sun, still casts into it).
pub fn fit(points: &[Vec3], toward: Vec3, resolution: u32, fit: Fit, casters: &[Vec3]) -> LightFit {
    let view = light_from_world(toward);
    let res = resolution.max(1) as f32;
    let in_light = |ps: &[Vec3]| ps.iter().map(|p| view.transform_point3(*p)).collect::<Vec<_>>();
    let pts = in_light(points);
    let (lo, hi) = bounds(&pts);
    let (x0, x1, y0, y1) = match fit {
        Fit::Tight => (lo.x, hi.x, lo.y, hi.y),
        Fit::Stable => {
            // The centroid of a frustum slice's corners lies on the view axis at a
            // depth fixed by the slice, and its distance to every corner is fixed by
            // the slice's depths, field of view and aspect alone: rotation-invariant.
            let centre = pts.iter().copied().sum::<Vec3>() / pts.len().max(1) as f32;
            let r = pts.iter().map(|p| p.distance(centre)).fold(0.0f32, f32::max);
            let r = (r / RADIUS_STEP).ceil().max(1.0) * RADIUS_STEP;
            let texel = 2.0 * r / res;
            let cx = (centre.x / texel).floor() * texel;
            let cy = (centre.y / texel).floor() * texel;
            (cx - r, cx + r, cy - r, cy + r)
        }
    };
    // Depth along the light: every caster and every fitted point, with a margin.
    let all: Vec<Vec3> = pts.iter().copied().chain(in_light(casters)).collect();
    let (zlo, zhi) = bounds(&all);
    let margin = 1.0 + 0.01 * (zhi.z - zlo.z);
    let ortho =
        Mat4::orthographic_rh(x0, x1.max(x0 + 1e-4), y0, y1.max(y0 + 1e-4), -zhi.z - margin, -zlo.z + margin);
    LightFit {
        clip_from_world: ortho * view,
        scale: Vec3::new(ortho.x_axis.x, ortho.y_axis.y, ortho.z_axis.z),
        offset: ortho.w_axis.truncate(),
        texel: Vec2::new((x1 - x0) / res, (y1 - y0) / res),
        resolution: resolution.max(1),
    }
}

fn bounds(points: &[Vec3]) -> (Vec3, Vec3) {
    points.iter().fold((Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)), |(lo, hi), p| (lo.min(*p), hi.max(*p)))
}

/// What the lesson's sliders choose for the cascades.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CascadeSettings {
    /// How far from the camera shadows are drawn (clamped to the view's far plane).
    pub distance: f32,
    pub count: u32,
    /// The split scheme, uniform (0) to logarithmic (1).
    pub lambda: f32,
    /// Each cascade's map, texels square.
    pub resolution: u32,
    pub fit: Fit,
}

/// The cascades over a view: the split depths and one fit per slice.
#[derive(Clone, Debug, PartialEq)]
pub struct Cascades {
    pub splits: Vec<f32>,
    pub fits: Vec<LightFit>,
}

impl Cascades {
    /// The cascades of `settings` over `view`, for the sun `toward`, each holding
    /// every point of `casters` in its depth range.
    pub fn new(view: &ViewFrustum, toward: Vec3, settings: &CascadeSettings, casters: &[Vec3]) -> Self {
        let splits =
            split_distances(view.near, settings.distance.min(view.far), settings.count, settings.lambda);
        let fits = splits
            .windows(2)
            .map(|w| fit(&view.slice_corners(w[0], w[1]), toward, settings.resolution, settings.fit, casters))
            .collect();
        Self { splits, fits }
    }

    /// The cascade that draws a point at view depth `depth`: the first whose far
    /// split lies beyond it, or `None` outside the near plane and shadow distance.
    pub fn index_at(&self, depth: f32) -> Option<usize> {
        self.splits.windows(2).position(|w| depth <= w[1]).filter(|_| depth >= self.splits[0])
    }
}

/// Perspective aliasing at one pixel: how many map texels the step to the next
/// pixel crosses, right (`p_right`) or down (`p_down`) from `p`, the points the
/// three pixels' rays hit. Above 1 the map is finer than the screen there (texels
/// wasted); below 1 one texel spreads over several pixels (blocky shadow edges).
pub fn texels_per_pixel(fit: &LightFit, p: Vec3, p_right: Vec3, p_down: Vec3) -> f32 {
    let t = fit.texel_of(p);
    fit.texel_of(p_right).distance(t).max(fit.texel_of(p_down).distance(t))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn view(eye: Vec3, forward: Vec3) -> ViewFrustum {
        ViewFrustum {
            eye,
            forward: forward.normalize(),
            fov_y: 60f32.to_radians(),
            aspect: 16.0 / 9.0,
            near: 0.3,
            far: 400.0,
        }
    }

    /// The bar: for every λ and count, the splits rise strictly and cover
    /// the shadow distance, whatever the inputs.
    #[test]
    fn splits_rise_strictly_and_cover_the_distance() {
        for count in 1..=MAX_CASCADES {
            for step in 0..=20 {
                let lambda = step as f32 / 20.0;
                for (near, far) in [(0.3, 150.0), (0.1, 1000.0), (1.0, 1.5)] {
                    let s = split_distances(near, far, count, lambda);
                    assert_eq!(s.len() as u32, count + 1);
                    assert_eq!((s[0], s[count as usize]), (near, far), "λ {lambda} count {count}");
                    assert!(s.windows(2).all(|w| w[1] > w[0]), "λ {lambda} count {count}: {s:?}");
                }
            }
        }
        // λ = 0 is uniform, λ = 1 logarithmic (each split the same ratio further).
        let uniform = split_distances(1.0, 101.0, 4, 0.0);
        assert!(
            uniform.iter().zip([1.0, 26.0, 51.0, 76.0, 101.0]).all(|(a, b)| (a - b).abs() < 1e-3),
            "{uniform:?}"
        );
        let log = split_distances(1.0, 10_000.0, 4, 1.0);
        assert!(
            log.iter().zip([1.0, 10.0, 100.0, 1000.0, 10_000.0]).all(|(a, b)| (a / b - 1.0).abs() < 1e-4),
            "{log:?}"
        );
        // Out-of-range input is clamped, never a NaN or a fall.
        for (near, far, count, lambda) in [
            (0.0, 100.0, 0, -1.0),
            (-5.0, f32::NAN, 9, 2.0),
            (f32::INFINITY, 1.0, 4, f32::NAN),
            (5.0, 1.0, 3, 0.5),
        ] {
            let s = split_distances(near, far, count, lambda);
            assert!(
                s.iter().all(|d| d.is_finite() && *d > 0.0) && s.windows(2).all(|w| w[1] > w[0]),
                "{s:?}"
            );
            assert!((2..=MAX_CASCADES as usize + 1).contains(&s.len()));
        }
    }

    #[test]
    fn a_slice_lies_inside_the_view_at_its_depths() {
        let v = view(Vec3::new(3.0, 1.7, -2.0), Vec3::new(1.0, -0.2, 0.4));
        let clip = v.clip_from_world();
        for (i, c) in v.slice_corners(2.0, 40.0).iter().enumerate() {
            let depth = (*c - v.eye).dot(v.forward);
            assert!((depth - if i < 4 { 2.0 } else { 40.0 }).abs() < 1e-3, "corner {i} at depth {depth}");
            let ndc = clip.project_point3(*c);
            assert!(
                (ndc.x.abs() - 1.0).abs() < 1e-3 && (ndc.y.abs() - 1.0).abs() < 1e-3,
                "corner {i} on the edge: {ndc}"
            );
        }
    }

    /// Every fitted point and every caster is on the map, inside its depth range.
    #[test]
    fn a_fit_holds_its_points_and_casters() {
        let toward = Vec3::new(0.4, 0.8, 0.3).normalize();
        let v = view(Vec3::new(10.0, 1.7, 5.0), Vec3::new(-1.0, -0.1, 0.3));
        let casters = [Vec3::new(-160.0, 0.0, -160.0), Vec3::new(160.0, 12.0, 160.0)];
        let casters: Vec<Vec3> = (0..8)
            .map(|k| Vec3::new(casters[k & 1].x, casters[(k >> 1) & 1].y, casters[(k >> 2) & 1].z))
            .collect();
        for how in [Fit::Tight, Fit::Stable] {
            let corners = v.slice_corners(0.3, 60.0);
            let f = fit(&corners, toward, 1024, how, &casters);
            for p in &corners {
                assert!(f.covers(*p), "{how:?}: {p}");
            }
            for p in corners.iter().chain(&casters) {
                let z = f.clip_from_world.project_point3(*p).z;
                assert!((0.0..=1.0).contains(&z), "{how:?}: {p} at depth {z}");
                // The shader's form of the same projection: the sun's view, then
                // the fit's scale and offset (to float round-off at 160 m).
                let split = f.scale * light_from_world(toward).transform_point3(*p) + f.offset;
                let whole = f.clip_from_world.project_point3(*p);
                assert!(split.distance(whole) < 1e-5, "{how:?}: {p}: {split} against {whole}");
            }
        }
    }

    /// Stabilised: turning the camera leaves the map's texel size as it was, and
    /// moving it leaves a world point on the same spot of its texel. Tight: both
    /// change, which is what makes its edges crawl.
    #[test]
    fn a_stable_fit_neither_rescales_nor_slides_by_fractions_of_a_texel() {
        let toward = Vec3::new(-0.5, 0.7, 0.2).normalize();
        let probe = Vec3::new(4.3, 0.0, -7.9);
        let frac = |f: &LightFit| {
            let t = f.texel_of(probe);
            t - t.floor()
        };
        let fit_at = |eye: Vec3, forward: Vec3, how| {
            fit(&view(eye, forward).slice_corners(0.3, 30.0), toward, 2048, how, &[])
        };
        let base = fit_at(Vec3::new(0.0, 1.7, 0.0), Vec3::new(0.0, -0.1, -1.0), Fit::Stable);
        let (mut moved_tight, mut turned_tight) = (0.0f32, 0.0f32);
        let tight = fit_at(Vec3::new(0.0, 1.7, 0.0), Vec3::new(0.0, -0.1, -1.0), Fit::Tight);
        for k in 1..20 {
            let step = k as f32 * 0.037;
            let turned =
                fit_at(Vec3::new(0.0, 1.7, 0.0), Vec3::new(step.sin(), -0.1, -step.cos()), Fit::Stable);
            assert!(
                (turned.texel - base.texel).abs().max_element() < 1e-6,
                "turned {step}: {} vs {}",
                turned.texel,
                base.texel
            );
            let moved = fit_at(Vec3::new(step, 1.7, -step * 0.5), Vec3::new(0.0, -0.1, -1.0), Fit::Stable);
            let d = frac(&moved) - frac(&base);
            // Whole texels: the fractional position is the same (up to f32 round-off
            // of a coordinate near 2048).
            assert!(
                d.x.abs().min(1.0 - d.x.abs()) < 2e-3 && d.y.abs().min(1.0 - d.y.abs()) < 2e-3,
                "moved {step}: {d}"
            );
            let t_turned =
                fit_at(Vec3::new(0.0, 1.7, 0.0), Vec3::new(step.sin(), -0.1, -step.cos()), Fit::Tight);
            turned_tight =
                turned_tight.max((t_turned.texel - tight.texel).abs().max_element() / tight.texel.x);
            let t_moved = fit_at(Vec3::new(step, 1.7, -step * 0.5), Vec3::new(0.0, -0.1, -1.0), Fit::Tight);
            let d = frac(&t_moved) - frac(&tight);
            moved_tight = moved_tight.max(d.x.abs().min(1.0 - d.x.abs()));
        }
        assert!(turned_tight > 0.01, "a tight fit rescales as the camera turns: {turned_tight}");
        assert!(moved_tight > 0.1, "a tight fit slides by fractions of a texel: {moved_tight}");
    }

    /// The spread of texels per pixel (the ratio of its 90th to its 10th
    /// percentile) over the ground pixels within the shadow distance of a walker's
    /// view, for one `4096²` map over a 320 m ground and for four `2048²` cascades
    /// (the same total texels) of `settings`.
    fn spreads(settings: &CascadeSettings) -> (f32, f32, usize) {
        let toward = Vec3::new(0.3, 0.8, -0.5).normalize();
        let v = view(Vec3::new(0.0, 1.7, 0.0), Vec3::new(0.0, -0.15, -1.0));
        let half = 160.0;
        let ground: Vec<Vec3> = (0..8)
            .map(|k| {
                let pick = |bit: usize, a: f32, b: f32| if k & bit == 0 { a } else { b };
                Vec3::new(pick(1, -half, half), pick(2, 0.0, 10.0), pick(4, -half, half))
            })
            .collect();
        let one = fit(&ground, toward, 4096, Fit::Tight, &ground);
        let four = Cascades::new(&v, toward, settings, &ground);
        let world_from_clip = v.clip_from_world().inverse();
        let (w, h) = (320u32, 180u32);
        let hit = |i: f32, j: f32| {
            let x = (i + 0.5) / w as f32 * 2.0 - 1.0;
            let y = 1.0 - (j + 0.5) / h as f32 * 2.0;
            let a = world_from_clip.project_point3(Vec3::new(x, y, 0.0));
            let b = world_from_clip.project_point3(Vec3::new(x, y, 1.0));
            (b.y < a.y).then(|| a + (b - a) * (a.y / (a.y - b.y)))
        };
        let (mut single, mut cascaded) = (Vec::new(), Vec::new());
        for j in 0..h {
            for i in 0..w {
                let (i, j) = (i as f32, j as f32);
                let (Some(p), Some(r), Some(d)) = (hit(i, j), hit(i + 1.0, j), hit(i, j + 1.0)) else {
                    continue;
                };
                let Some(c) = four.index_at((p - v.eye).dot(v.forward)) else { continue };
                single.push(texels_per_pixel(&one, p, r, d));
                cascaded.push(texels_per_pixel(&four.fits[c], p, r, d));
            }
        }
        let spread = |v: &mut Vec<f32>| {
            v.sort_by(f32::total_cmp);
            v[v.len() * 9 / 10] / v[v.len() / 10]
        };
        (spread(&mut single), spread(&mut cascaded), single.len())
    }

    /// Perspective aliasing over a flat ground, seen walking: one map over the
    /// 320 m ground gives the near field a small part of a texel a pixel and the far
    /// field several texels; four stabilised cascades (λ 0.9, 150 m) of the same
    /// total texels even that out. The bar is a spread at least 4× smaller;
    /// measured 61.4 against 9.2 (6.7×). A uniform split (λ 0) spends its first
    /// cascade on the near 37.5 m and keeps the whole spread: measured 61.8, no
    /// better than one map, which is the lesson's "a bad λ wastes the first cascade".
    #[test]
    fn cascades_even_out_the_texels_per_pixel() {
        let at = |lambda| {
            spreads(&CascadeSettings {
                distance: 150.0,
                count: 4,
                lambda,
                resolution: 2048,
                fit: Fit::Stable,
            })
        };
        let (one, four, pixels) = at(0.9);
        assert!(pixels > 30_000, "{pixels} ground pixels");
        assert!(one >= 4.0 * four, "spread of texels per pixel: one map {one:.1}, four cascades {four:.1}");
        let (_, uniform, _) = at(0.0);
        assert!(uniform > 3.0 * four, "a uniform split {uniform:.1} against λ 0.9's {four:.1}");
    }
}
