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

/// A point light's six 90° views into a cube map, in WebGPU's face order (+x, −x,
/// +y, −y, +z, −z): face k's `clip_from_world` puts a point where sampling the cube
/// along (point − light) reads it back. Each face's right and up are those of the
/// cube-map face table (WebGPU samples cubes as Vulkan does, by OpenGL's table: +x
/// looks along +x with −z to its right and +y up, and so on), so the picture's rows
/// run as the texture's do (NDC y up is row 0). Three of the bases are mirror
/// images: a light pass into a cube must not cull by winding (the shared light
/// passes do not).
pub fn cube_faces(light: Vec3, near: f32, far: f32) -> [Mat4; 6] {
    // (forward, right, up) per face, from the table's (major axis, sc, tc): right is
    // sc's axis, up is minus tc's (t grows down the texture, NDC y up).
    const FACES: [(Vec3, Vec3, Vec3); 6] = [
        (Vec3::X, Vec3::NEG_Z, Vec3::Y),
        (Vec3::NEG_X, Vec3::Z, Vec3::Y),
        (Vec3::Y, Vec3::X, Vec3::NEG_Z),
        (Vec3::NEG_Y, Vec3::X, Vec3::Z),
        (Vec3::Z, Vec3::X, Vec3::Y),
        (Vec3::NEG_Z, Vec3::NEG_X, Vec3::Y),
    ];
    let projection = Mat4::perspective_rh(std::f32::consts::FRAC_PI_2, 1.0, near, far);
    FACES.map(|(forward, right, up)| {
        let view = Mat4::from_cols(
            Vec4::new(right.x, up.x, -forward.x, 0.0),
            Vec4::new(right.y, up.y, -forward.y, 0.0),
            Vec4::new(right.z, up.z, -forward.z, 0.0),
            Vec4::new(-right.dot(light), -up.dot(light), forward.dot(light), 1.0),
        );
        projection * view
    })
}

/// The cube face a direction samples, by its largest component (ties to x, then y).
pub fn cube_face_of(dir: Vec3) -> usize {
    let a = dir.abs();
    if a.x >= a.y && a.x >= a.z {
        usize::from(dir.x < 0.0)
    } else if a.y >= a.z {
        2 + usize::from(dir.y < 0.0)
    } else {
        4 + usize::from(dir.z < 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The face and (s, t) the cube-map face table gives a direction (the Vulkan
    /// specification's "Cube Map Face Selection", OpenGL's table): written out
    /// here apart from `cube_faces`, as the sampler computes it.
    fn table(r: Vec3) -> (usize, f32, f32) {
        let face = cube_face_of(r);
        let (ma, sc, tc) = match face {
            0 => (r.x, -r.z, -r.y),
            1 => (r.x, r.z, -r.y),
            2 => (r.y, r.x, r.z),
            3 => (r.y, r.x, -r.z),
            4 => (r.z, r.x, -r.y),
            _ => (r.z, -r.x, -r.y),
        };
        (face, 0.5 * (sc / ma.abs() + 1.0), 0.5 * (tc / ma.abs() + 1.0))
    }

    #[test]
    fn each_face_puts_a_point_where_the_cube_is_sampled_for_it() {
        let light = Vec3::new(0.4, 1.5, -0.3);
        let faces = cube_faces(light, 0.05, 40.0);
        let mut seed = 7u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
        };
        let mut seen = [0; 6];
        for _ in 0..600 {
            let dir = Vec3::new(next(), next(), next());
            if dir.length() < 0.1 {
                continue;
            }
            let point = light + dir.normalize() * 3.0;
            let (face, s, t) = table(dir);
            seen[face] += 1;
            let clip = faces[face] * point.extend(1.0);
            let ndc = clip.truncate() / clip.w;
            // Texture coordinates of the rendered point: x right, row 0 at NDC y = +1.
            let (u, v) = (0.5 * (ndc.x + 1.0), 0.5 * (1.0 - ndc.y));
            assert!(
                (u - s).abs() < 1e-4 && (v - t).abs() < 1e-4,
                "{dir}: face {face} ({u}, {v}) ≠ ({s}, {t})"
            );
            assert!((0.0..=1.0).contains(&ndc.z), "{dir}: depth {}", ndc.z);
            // On every other face the point is outside the picture or behind the eye.
            for (k, other) in faces.iter().enumerate().filter(|(k, _)| *k != face) {
                let c = *other * point.extend(1.0);
                let inside = c.w > 0.0 && c.x.abs() < c.w * 0.999 && c.y.abs() < c.w * 0.999;
                assert!(!inside, "{dir}: drawn on face {k} too");
            }
        }
        assert!(seen.iter().all(|&n| n > 50), "every face tried: {seen:?}");
    }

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
