//! The light's view for a shadow map: a perspective frustum from the point light
//! that just holds the scene's casters and receivers. Pure math, shared by every
//! lesson that renders one map from a point light (shadow maps, soft shadows; the
//! overview's tile) and by their inspectors and tests.

use glam::{Mat4, Vec3, Vec4};

/// Widest field of view the map may cover. A point light close to the scene would
/// need more than 180°, which one map cannot hold (cube maps would); past this the
/// frustum is clipped and the lesson says so.
pub const MAX_FOV_DEGREES: f32 = 150.0;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightFrustum {
    pub light_clip_from_world: Mat4,
    /// Unit direction the frustum looks along.
    pub axis: Vec3,
    pub near: f32,
    pub far: f32,
    pub fov_y: f32,
    /// The scene's bounding sphere does not fit in [`MAX_FOV_DEGREES`].
    pub clipped: bool,
}

impl LightFrustum {
    /// Aim the light at the centre of the points' bounds and open the frustum just
    /// wide enough to hold every point; near and far hug the points along the axis,
    /// for depth precision. (A bounding sphere would be simpler but far looser: the
    /// light usually sits inside the receiver's sphere.)
    pub fn fit(light: Vec3, points: &[Vec3]) -> Self {
        let (lo, hi) = points
            .iter()
            .fold((Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
        let centre = if points.is_empty() { light - Vec3::Y } else { (lo + hi) * 0.5 };
        let dir = (centre - light).try_normalize().unwrap_or(-Vec3::Y);
        let up = if dir.y.abs() > 0.99 { Vec3::Z } else { Vec3::Y };
        let view = Mat4::look_to_rh(light, dir, up);
        // Widest angle from the axis, per view axis (the map is square, so the larger).
        let max_half = MAX_FOV_DEGREES.to_radians() * 0.5;
        let (mut tan_half, mut near, mut far, mut clipped) = (0.0f32, f32::MAX, 0.0f32, false);
        for p in points {
            let v = view.transform_point3(*p);
            let depth = -v.z;
            if depth <= 1e-4 {
                clipped = true; // beside or behind the light: no single frustum sees it
                continue;
            }
            tan_half = tan_half.max(v.x.abs().max(v.y.abs()) / depth);
            near = near.min(depth);
            far = far.max(depth);
        }
        let half = tan_half.atan();
        clipped |= half > max_half;
        let fov_y = (2.0 * half.min(max_half) * 1.02).max(1e-3); // a sliver of margin at the rim
        if far <= 0.0 {
            (near, far) = (0.1, 1.0);
        }
        // Near must stay positive and not collapse (precision); a small fraction of far.
        let near = (near * 0.98).max(far * 0.01);
        let far = far * 1.02;
        let light_clip_from_world = Mat4::perspective_rh(fov_y, 1.0, near, far) * view;
        Self { light_clip_from_world, axis: dir, near, far, fov_y, clipped }
    }

    /// The frustum that holds every vertex of `scene`'s meshes, seen from `light`.
    pub fn of_scene(scene: &crate::scene::Scene, light: Vec3) -> Self {
        let points: Vec<Vec3> = scene.meshes.iter().flat_map(|m| m.positions.iter().copied()).collect();
        Self::fit(light, &points)
    }

    /// The eight corners in world space: near quad, then far quad, each
    /// counter-clockwise from (−1, −1).
    pub fn corners(&self) -> [Vec3; 8] {
        let world_from_clip = self.light_clip_from_world.inverse();
        let mut out = [Vec3::ZERO; 8];
        for (k, (x, y, z)) in [
            (-1., -1., 0.),
            (1., -1., 0.),
            (1., 1., 0.),
            (-1., 1., 0.),
            (-1., -1., 1.),
            (1., -1., 1.),
            (1., 1., 1.),
            (-1., 1., 1.),
        ]
        .into_iter()
        .enumerate()
        {
            let p = world_from_clip * Vec4::new(x, y, z, 1.0);
            out[k] = p.truncate() / p.w;
        }
        out
    }

    /// The 12 edges as index pairs into [`LightFrustum::corners`].
    pub const EDGES: [(usize, usize); 12] =
        [(0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4), (0, 4), (1, 5), (2, 6), (3, 7)];
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ndc(m: Mat4, p: Vec3) -> Vec3 {
        let c = m * p.extend(1.0);
        c.truncate() / c.w
    }

    fn scene_points() -> Vec<Vec3> {
        let scene = crate::scene::Scene::demo(Default::default());
        scene.meshes.iter().flat_map(|m| m.positions.iter().copied()).collect()
    }

    #[test]
    fn every_point_fits_inside_the_frustum() {
        let points = scene_points();
        for light in [
            Vec3::new(2.5, 7.0, 3.0),
            Vec3::new(0.0, 12.0, 0.0),
            Vec3::new(-9.0, 3.0, 4.0),
            Vec3::new(0.1, 3.5, 0.2),
        ] {
            let f = LightFrustum::fit(light, &points);
            assert!(!f.clipped, "{light}");
            for p in &points {
                let p = ndc(f.light_clip_from_world, *p);
                assert!(p.x.abs() <= 1.0 && p.y.abs() <= 1.0, "{light} {p}");
                assert!((0.0..=1.0).contains(&p.z), "{light} depth {p}");
            }
        }
    }

    #[test]
    fn a_light_inside_the_scene_is_clipped_not_broken() {
        let f = LightFrustum::fit(Vec3::new(0.0, 0.3, 0.0), &scene_points());
        assert!(f.clipped);
        assert!(f.near > 0.0 && f.far > f.near);
        assert!(f.light_clip_from_world.is_finite());
        assert!(f.corners().iter().all(|c| c.is_finite()));
    }
}
