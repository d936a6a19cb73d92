//! The truth for an area light: the share of the light's surface that a point
//! sees. A disc or a square of side (diameter) `size`, centred on the light's
//! position and facing along `facing`; size 0 is the point light of the other
//! lessons. The share is counted over stratified samples (a `k × k` grid of cell
//! centres, mapped onto the disc by Shirley and Chiu's concentric map), each
//! asked the course's one shadow-ray question (`visibility::light_reaches`), so
//! the figures are deterministic and the point light is the one-sample case.
//! The sun (a directional light) is the tracer's third kind: one direction for
//! every point. Pure glam.

use crate::raycast::Bvh;
use glam::{Vec2, Vec3};

/// The emitting surface's outline (the soft-shadows lesson's `light-shape`, which
/// gives the options their keys and labels).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightShape {
    Disc,
    Square,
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
        let n = crate::visibility::facing_viewer(normal, point, viewer);
        let seen = samples
            .iter()
            .filter(|s| {
                (self.size <= 0.0 || self.facing.dot(point - **s) > 0.0)
                    && crate::visibility::light_reaches(bvh, point, n, **s)
            })
            .count();
        seen as f32 / samples.len().max(1) as f32
    }
}

/// A pixel counts as lit when it sees at least this share of the light: the rule
/// of the masks (visibility ≥ 0.5 is drawn lit) and of the lit/shadow truth (the
/// tracer's and the inspector's).
pub const LIT_AT: f32 = 0.5;

/// The light the reference traces: an area light and the samples its surface is
/// counted over (one, its centre, for a point light), or the sun. The tracer, the
/// pixel inspector and the probe ask it the same question.
#[derive(Clone, Debug, PartialEq)]
pub struct SampledLight {
    pub light: AreaLight,
    pub samples: Vec<Vec3>,
    /// The sun's unit direction (from the ground toward it), for a directional
    /// light: then every point asks that one direction, to infinity
    /// ([`crate::sun::sun_reaches`]), and `light` is only where it stands,
    /// [`SUN_DISTANCE`] away along it, for what reads a light's position.
    pub sun: Option<Vec3>,
}

/// How far from the origin a sun's stand-in position lies: far beyond any scene of
/// the course (the large one is 320 m across).
pub const SUN_DISTANCE: f32 = 1.0e5;

impl SampledLight {
    /// `light` counted over `n` samples (see [`AreaLight::samples`]).
    pub fn new(light: AreaLight, n: u32) -> Self {
        Self { samples: light.samples(n), light, sun: None }
    }

    /// The sun, shining along `-toward` (`toward` points from the ground to it).
    pub fn sun(toward: Vec3) -> Self {
        let toward = toward.try_normalize().unwrap_or(Vec3::Y);
        let position = toward * SUN_DISTANCE;
        Self {
            light: AreaLight { shape: LightShape::Disc, position, facing: -toward, size: 0.0 },
            samples: vec![position],
            sun: Some(toward),
        }
    }

    /// The point light of the lecture's lessons: one sample, no facing.
    pub fn point(position: Vec3) -> Self {
        Self::new(AreaLight { shape: LightShape::Disc, position, facing: -Vec3::Y, size: 0.0 }, 1)
    }

    /// The share of the light that `point` (on a surface with geometric normal
    /// `normal`, seen from `viewer`) sees: 0 or 1 for a point light.
    pub fn visibility(&self, bvh: &Bvh, point: Vec3, normal: Vec3, viewer: Vec3) -> f32 {
        match self.sun {
            Some(toward) => {
                let n = crate::visibility::facing_viewer(normal, point, viewer);
                f32::from(u8::from(crate::sun::sun_reaches(bvh, point, n, toward)))
            }
            None => self.light.visibility(bvh, point, normal, viewer, &self.samples),
        }
    }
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
}
