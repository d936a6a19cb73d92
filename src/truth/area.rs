//! The truth for an area light: the share of the light's surface that a point
//! sees. A disc or a square of side (diameter) `size`, centred on the light's
//! position and facing along `facing`; size 0 is the point light of the other
//! lessons. The share is counted over stratified samples (a `k × k` grid of cell
//! centres, mapped onto the disc by Shirley and Chiu's concentric map), each
//! asked the course's one shadow-ray question (`visibility::light_reaches`), so
//! the figures are deterministic and the point light is the one-sample case.
//! Pure glam.

use crate::i18n::tr;
use crate::truth::raycast::Bvh;
use crate::truth::reference::{first_hit, MeshBvh, TruthMesh};
use crate::truth::scene::Role;
use glam::{Mat4, Vec2, Vec3};

crate::choice! {
    /// The emitting surface's outline.
    pub enum LightShape {
        Disc = ("disc", tr("disc", "диск")),
        Square = ("square", tr("square", "квадрат")),
    }
}

/// How the reference counts the light's surface: `REFERENCE_SAMPLES` cells
/// (16 × 16). `tests/soft_shadows.rs` measures that 256 and 1 024 samples differ
/// by far less, over the penumbra, than the errors the lesson reports.
pub const REFERENCE_SAMPLES: u32 = 256;

/// An emitting disc or square. Its samples face `facing`: a point behind the
/// light's plane sees none of it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AreaLight {
    pub shape: LightShape,
    pub position: Vec3,
    /// Unit direction the light faces (emits into).
    pub facing: Vec3,
    /// The disc's diameter or the square's side, in world units; 0 is a point light.
    pub size: f32,
}

/// The direction a light at `light` faces to look at `points`: toward the centre of
/// their bounding box, the axis the shadow map's frustum is fitted along
/// (`LightFrustum::fit` takes the same centre).
pub fn facing_points(light: Vec3, points: &[Vec3]) -> Vec3 {
    let (lo, hi) = points
        .iter()
        .fold((Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
    let centre = if points.is_empty() { light - Vec3::Y } else { (lo + hi) * 0.5 };
    (centre - light).try_normalize().unwrap_or(-Vec3::Y)
}

/// Two unit vectors spanning the light's plane, u × v = facing, u level where it can be.
pub fn light_tangents(facing: Vec3) -> (Vec3, Vec3) {
    let up = if facing.y.abs() > 0.99 { Vec3::Z } else { Vec3::Y };
    let u = facing.cross(up).normalize();
    (u, facing.cross(u))
}

/// Shirley and Chiu's concentric map of the square [-1, 1]² onto the unit disc: it
/// keeps strata compact and their areas equal.
pub fn concentric_disc(p: Vec2) -> Vec2 {
    if p == Vec2::ZERO {
        return Vec2::ZERO;
    }
    let q = std::f32::consts::FRAC_PI_4;
    let (r, theta) =
        if p.x.abs() > p.y.abs() { (p.x, q * p.y / p.x) } else { (p.y, 2.0 * q - q * p.x / p.y) };
    Vec2::new(theta.cos(), theta.sin()) * r
}

impl AreaLight {
    /// The light's surface as `n` points (rounded to a square number, at least 1):
    /// the centres of a `k × k` grid of equal cells.
    pub fn samples(&self, n: u32) -> Vec<Vec3> {
        let k = (n.max(1) as f32).sqrt().round().max(1.0) as u32;
        if self.size <= 0.0 || k == 1 {
            return vec![self.position];
        }
        let (u, v) = light_tangents(self.facing);
        let half = self.size * 0.5;
        let mut out = Vec::with_capacity((k * k) as usize);
        for j in 0..k {
            for i in 0..k {
                let p = Vec2::new((i as f32 + 0.5) / k as f32, (j as f32 + 0.5) / k as f32) * 2.0 - Vec2::ONE;
                let p = match self.shape {
                    LightShape::Square => p,
                    LightShape::Disc => concentric_disc(p),
                };
                out.push(self.position + (u * p.x + v * p.y) * half);
            }
        }
        out
    }

    /// The share of `samples` (this light's) that `point`, on a surface with
    /// geometric normal `normal` seen from `viewer`, sees: 0 in the umbra, 1 fully lit.
    pub fn visibility(&self, bvh: &Bvh, point: Vec3, normal: Vec3, viewer: Vec3, samples: &[Vec3]) -> f32 {
        let n = if normal.dot(viewer - point) < 0.0 { -normal } else { normal };
        let seen = samples
            .iter()
            .filter(|s| {
                (self.size <= 0.0 || self.facing.dot(point - **s) > 0.0)
                    && crate::truth::visibility::light_reaches(bvh, point, n, **s)
            })
            .count();
        seen as f32 / samples.len().max(1) as f32
    }
}

/// What the reference found for one pixel under the area light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SoftPixel {
    pub role: Option<Role>,
    /// The share of the light this pixel's point sees (0 for the background).
    pub visibility: f32,
}

pub struct SoftTruth {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<SoftPixel>,
}

/// The reference image traced a few rows at a time, with the GPU's pixel centres
/// (the same camera rays as `reference::Tracer`).
pub struct SoftTracer {
    meshes: MeshBvh,
    world_from_clip: Mat4,
    light: AreaLight,
    samples: Vec<Vec3>,
    width: u32,
    height: u32,
    pixels: Vec<SoftPixel>,
}

impl SoftTracer {
    pub fn new(
        meshes: &[TruthMesh],
        clip_from_world: Mat4,
        light: AreaLight,
        samples: u32,
        width: u32,
        height: u32,
    ) -> Self {
        Self {
            meshes: MeshBvh::new(meshes),
            world_from_clip: clip_from_world.inverse(),
            samples: light.samples(samples),
            light,
            width,
            height,
            pixels: Vec::with_capacity((width * height) as usize),
        }
    }

    pub fn done(&self) -> bool {
        self.pixels.len() >= (self.width * self.height) as usize
    }

    pub fn progress(&self) -> f32 {
        self.pixels.len() as f32 / (self.width * self.height).max(1) as f32
    }

    /// Trace up to `count` more rows.
    pub fn rows(&mut self, count: u32) {
        let first = self.pixels.len() as u32 / self.width.max(1);
        for j in first..(first + count).min(self.height) {
            for i in 0..self.width {
                let bvh = &self.meshes.bvh;
                let pixel = match first_hit(bvh, self.world_from_clip, i, j, self.width, self.height) {
                    None => SoftPixel { role: None, visibility: 0.0 },
                    Some(hit) => SoftPixel {
                        role: Some(self.meshes.mesh_of(hit.triangle).1),
                        visibility: self.light.visibility(
                            bvh,
                            hit.point,
                            hit.normal,
                            hit.viewer,
                            &self.samples,
                        ),
                    },
                };
                self.pixels.push(pixel);
            }
        }
    }

    pub fn finish(self) -> SoftTruth {
        SoftTruth { width: self.width, height: self.height, pixels: self.pixels }
    }
}

impl SoftTruth {
    pub fn compute(
        meshes: &[TruthMesh],
        clip_from_world: Mat4,
        light: AreaLight,
        samples: u32,
        width: u32,
        height: u32,
    ) -> SoftTruth {
        let mut tracer = SoftTracer::new(meshes, clip_from_world, light, samples, width, height);
        tracer.rows(height);
        tracer.finish()
    }
}

/// A soft mask (R = the visibility the technique drew, 0..255; A > 0 where covered)
/// against the area light's truth, over the pixels whose true surface has role `only`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SoftStats {
    /// Pixels compared (covered in both).
    pub covered: usize,
    /// Mean |drawn − true| visibility over them.
    pub mean_error: f64,
    /// Pixels in the true penumbra (0 < truth < 1), and the mean error there.
    pub penumbra: usize,
    pub penumbra_error: f64,
    /// The mean signed error there (drawn − true): below 0 too dark, above too light.
    pub penumbra_bias: f64,
    /// True umbra (truth 0) pixels, and the share of them drawn lit (≥ 0.5) or
    /// brighter than 0.2 (light bleeding).
    pub umbra: usize,
    pub umbra_lit: f64,
    pub umbra_bright: f64,
    /// Fully lit (truth 1) pixels, and the share of them drawn dark (< 0.5).
    pub lit: usize,
    pub lit_dark: f64,
}

/// A truth sample counts as umbra or fully lit within this much (one sample in
/// 1 024 is 0.001).
const SURE: f32 = 1e-4;

impl SoftStats {
    pub fn compare(mask_rgba: &[u8], truth: &SoftTruth, only: Option<Role>) -> SoftStats {
        assert_eq!(mask_rgba.len(), truth.pixels.len() * 4, "mask and truth differ in size");
        let mut s = SoftStats::default();
        let mut pen_bias = 0.0;
        let (mut err, mut pen_err, mut umbra_lit, mut umbra_bright, mut lit_dark) = (0.0, 0.0, 0, 0, 0);
        for (px, t) in mask_rgba.chunks_exact(4).zip(&truth.pixels) {
            if px[3] == 0 || t.role.is_none() || (only.is_some() && t.role != only) {
                continue;
            }
            let drawn = px[0] as f32 / 255.0;
            let e = (drawn - t.visibility).abs() as f64;
            s.covered += 1;
            err += e;
            if t.visibility <= SURE {
                s.umbra += 1;
                umbra_lit += (drawn >= 0.5) as usize;
                umbra_bright += (drawn > 0.2) as usize;
            } else if t.visibility >= 1.0 - SURE {
                s.lit += 1;
                lit_dark += (drawn < 0.5) as usize;
            } else {
                s.penumbra += 1;
                pen_err += e;
                pen_bias += (drawn - t.visibility) as f64;
            }
        }
        let share = |a: usize, b: usize| if b == 0 { 0.0 } else { a as f64 / b as f64 };
        s.mean_error = if s.covered == 0 { 0.0 } else { err / s.covered as f64 };
        s.penumbra_error = if s.penumbra == 0 { 0.0 } else { pen_err / s.penumbra as f64 };
        s.penumbra_bias = if s.penumbra == 0 { 0.0 } else { pen_bias / s.penumbra as f64 };
        s.umbra_lit = share(umbra_lit, s.umbra);
        s.umbra_bright = share(umbra_bright, s.umbra);
        s.lit_dark = share(lit_dark, s.lit);
        s
    }
}

/// The signed error as an image: drawn too dark in red, too light in blue, by how
/// much; agreement in the truth's grey; the background black.
pub fn soft_heatmap(mask_rgba: &[u8], truth: &SoftTruth) -> Vec<u8> {
    mask_rgba
        .chunks_exact(4)
        .zip(&truth.pixels)
        .flat_map(|(px, t)| {
            if px[3] == 0 || t.role.is_none() {
                return [0, 0, 0, 255];
            }
            let d = px[0] as f32 / 255.0 - t.visibility;
            let grey = (40.0 + t.visibility * 100.0) as u8;
            let k = (d.abs() * 2.0).min(1.0);
            let mix = |a: u8, b: u8| (a as f32 + (b as f32 - a as f32) * k) as u8;
            if d < -0.02 {
                [mix(grey, 255), mix(grey, 40), mix(grey, 40), 255]
            } else if d > 0.02 {
                [mix(grey, 40), mix(grey, 120), mix(grey, 255), 255]
            } else {
                [grey, grey, grey, 255]
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn light(shape: LightShape, size: f32) -> AreaLight {
        AreaLight { shape, position: Vec3::new(0.0, 5.0, 0.0), facing: -Vec3::Y, size }
    }

    #[test]
    fn samples_cover_the_surface_evenly() {
        assert_eq!(light(LightShape::Disc, 0.0).samples(64), [Vec3::new(0.0, 5.0, 0.0)]);
        assert_eq!(light(LightShape::Disc, 1.0).samples(1).len(), 1);
        for shape in [LightShape::Disc, LightShape::Square] {
            let l = light(shape, 2.0);
            let s = l.samples(64);
            assert_eq!(s.len(), 64);
            let centre = s.iter().copied().sum::<Vec3>() / 64.0;
            assert!((centre - l.position).length() < 1e-4, "{shape:?} centred: {centre}");
            for p in &s {
                assert!((p.y - 5.0).abs() < 1e-6, "in the light's plane");
                let r = *p - l.position;
                match shape {
                    LightShape::Disc => assert!(r.length() <= 1.0 + 1e-5),
                    LightShape::Square => assert!(r.x.abs() <= 1.0 && r.z.abs() <= 1.0),
                }
            }
        }
        // The concentric map keeps the strata's areas equal: a quarter of the samples
        // lie within half the disc's radius (a quarter of its area).
        let s = light(LightShape::Disc, 2.0).samples(1024);
        let inner = s.iter().filter(|p| (**p - Vec3::new(0.0, 5.0, 0.0)).length() < 0.5).count();
        assert!((inner as f32 / 1024.0 - 0.25).abs() < 0.02, "{inner}");
    }

    /// A half-plane occluder's edge under a square light: the visible share of the
    /// light falls linearly across the penumbra, as the geometry says, and a point
    /// behind the light sees nothing of it.
    #[test]
    fn a_straight_edge_gives_a_linear_penumbra() {
        // An occluder at y = 2.5 covering x < 0, the light a 2-unit square at y = 5.
        let big = 100.0;
        let bvh = Bvh::new(vec![
            [Vec3::new(-big, 2.5, -big), Vec3::new(0.0, 2.5, -big), Vec3::new(0.0, 2.5, big)],
            [Vec3::new(-big, 2.5, -big), Vec3::new(0.0, 2.5, big), Vec3::new(-big, 2.5, big)],
        ]);
        let l = light(LightShape::Square, 2.0);
        let samples = l.samples(1024);
        let viewer = Vec3::new(0.0, 10.0, 1.0);
        // Halfway up, the ray from (x, 0) to the light's sample at s crosses the
        // occluder's plane at (x + s) / 2: blocked where s < -x. So the penumbra on
        // y = 0 spans x in [-1, 1], and the share seen is (x + 1) / 2 there.
        for x in [-1.5f32, -0.75, -0.25, 0.0, 0.35, 0.95, 1.5] {
            let v = l.visibility(&bvh, Vec3::new(x, 0.0, 0.0), Vec3::Y, viewer, &samples);
            let want = ((x + 1.0) / 2.0).clamp(0.0, 1.0);
            assert!((v - want).abs() < 0.04, "x = {x}: {v} vs {want}");
        }
        let behind = AreaLight { facing: Vec3::Y, ..l };
        assert_eq!(behind.visibility(&bvh, Vec3::new(5.0, 0.0, 0.0), Vec3::Y, viewer, &samples), 0.0);
    }

    #[test]
    fn stats_split_umbra_penumbra_and_lit() {
        let px = |role, visibility| SoftPixel { role: Some(role), visibility };
        let truth = SoftTruth {
            width: 4,
            height: 1,
            pixels: vec![
                px(Role::Receiver, 0.0),
                px(Role::Receiver, 0.5),
                px(Role::Receiver, 1.0),
                SoftPixel { role: None, visibility: 0.0 },
            ],
        };
        let mask = [255, 0, 0, 255, 128, 0, 0, 255, 0, 0, 0, 255, 255, 0, 0, 255];
        let s = SoftStats::compare(&mask, &truth, Some(Role::Receiver));
        assert_eq!((s.covered, s.umbra, s.penumbra, s.lit), (3, 1, 1, 1));
        assert_eq!((s.umbra_lit, s.umbra_bright, s.lit_dark), (1.0, 1.0, 1.0));
        assert!((s.penumbra_error - (128.0 / 255.0 - 0.5)).abs() < 1e-6);
        assert!((s.mean_error - (1.0 + 1.0 + (128.0 / 255.0 - 0.5)) / 3.0).abs() < 1e-6);
    }
}
