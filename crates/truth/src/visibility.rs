//! Which lights a surface point sees: the query behind vertex shadows and light
//! maps. A ray from the point (nudged off its surface) to the light is tested
//! against the scene's triangles through a BVH, on the CPU, so these lessons also
//! run on WebGL2. Pure Rust + glam.

use crate::raycast::Bvh;
use crate::scene::{receiver_mesh, ReceiverDesc, Role, Scene};
use glam::Vec3;

/// How far the ray starts off the surface, along the normal: against self-hits
/// (the ray starting exactly on its own triangle). The scene is about 10 units
/// across, so 1e-3 is far above f32 round-off (~1e-6) and far below a pixel's
/// footprint (~1e-2 at the default view). The reference ray tracer uses the same.
pub const EPSILON: f32 = 1e-3;

/// The segment to the light stops this short of it (a fraction of its length), so
/// a light that sits on a surface is not blocked by that surface.
const LIGHT_END: f32 = 1.0 - 1e-5;

/// Whether `light` reaches `point` on a surface with outward `normal`: the surface
/// faces the light and nothing in `bvh` is in between. The one shadow-ray test of
/// the course: vertex shadows, light maps and the reference all ask it.
pub fn light_reaches(bvh: &Bvh, point: Vec3, normal: Vec3, light: Vec3) -> bool {
    if normal.dot(light - point) <= 0.0 {
        return false; // the surface faces away from the light: attached shadow
    }
    let origin = point + normal * EPSILON;
    !bvh.any_hit(origin, light - origin, 0.0, LIGHT_END)
}

/// `normal` turned to the side of its surface that `viewer` sees from `point`:
/// the side a shadow ray leaves from (the reference's triangles are two-sided).
pub fn facing_viewer(normal: Vec3, point: Vec3, viewer: Vec3) -> Vec3 {
    if normal.dot(viewer - point) < 0.0 {
        -normal
    } else {
        normal
    }
}

pub struct Occlusion {
    bvh: Bvh,
}

impl Occlusion {
    /// Everything that can block light: the occluders, and the receiver as its two
    /// triangles (however finely it is tessellated for drawing, it is one plane).
    pub fn new(scene: &Scene) -> Self {
        let proxy = receiver_mesh(&ReceiverDesc { cells: 1, model: None, ..scene.receiver.clone() });
        let triangles: Vec<[Vec3; 3]> = scene
            .meshes
            .iter()
            .filter(|m| m.role == Role::Occluder)
            .chain(std::iter::once(&proxy))
            .flat_map(|m| m.triangles())
            .collect();
        Self { bvh: Bvh::new(triangles) }
    }

    pub fn triangle_count(&self) -> usize {
        self.bvh.triangles().len()
    }

    /// See [`light_reaches`].
    pub fn visible(&self, point: Vec3, normal: Vec3, light: Vec3) -> bool {
        light_reaches(&self.bvh, point, normal, light)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Plane;

    use crate::clip::TestRng as Rng;

    /// The same query with no acceleration: every triangle, every time.
    fn visible_brute_force(triangles: &[[Vec3; 3]], point: Vec3, normal: Vec3, light: Vec3) -> bool {
        if normal.dot(light - point) <= 0.0 {
            return false;
        }
        let origin = point + normal * EPSILON;
        let dir = light - origin;
        !triangles
            .iter()
            .any(|t| crate::raycast::intersect_triangle(origin, dir, t, 0.0).is_some_and(|s| s < LIGHT_END))
    }

    /// The BVH query equals brute force, on random scenes: random receivers, random
    /// triangle soups as occluders, random points and lights.
    #[test]
    fn visibility_matches_brute_force_on_random_scenes() {
        let mut rng = Rng(0xfeed);
        for scene_no in 0..20 {
            let normal = (Vec3::Y + rng.v(0.4)).normalize();
            let receiver = ReceiverDesc {
                plane: Plane { point: Vec3::ZERO, normal },
                size: 8.0,
                ..ReceiverDesc::default()
            };
            let mut scene = Scene::demo(receiver);
            // Replace the occluders with a random soup.
            scene.meshes.truncate(1);
            let mut soup = crate::scene::box_mesh(Vec3::splat(0.1));
            soup.positions.clear();
            soup.normals.clear();
            soup.indices.clear();
            for k in 0..200u32 {
                let c = rng.v(3.0) + Vec3::Y * 3.0;
                for _ in 0..3 {
                    soup.positions.push(c + rng.v(0.5));
                    soup.normals.push(Vec3::Y);
                }
                soup.indices.extend([3 * k, 3 * k + 1, 3 * k + 2]);
            }
            scene.meshes.push(soup);
            let occlusion = Occlusion::new(&scene);
            let proxy = receiver_mesh(&ReceiverDesc { cells: 1, model: None, ..scene.receiver.clone() });
            let all: Vec<[Vec3; 3]> = scene.meshes[1].triangles().chain(proxy.triangles()).collect();
            let mut disagree = 0;
            for _ in 0..500 {
                let point = Vec3::new(rng.f() * 4.0, 0.0, rng.f() * 4.0);
                let point = point - normal * normal.dot(point); // on the receiver
                let light = rng.v(5.0) + Vec3::Y * 7.0;
                disagree += (occlusion.visible(point, normal, light)
                    != visible_brute_force(&all, point, normal, light)) as usize;
            }
            assert_eq!(disagree, 0, "scene {scene_no}");
        }
    }

    #[test]
    fn facing_away_is_never_lit() {
        let scene = Scene::demo(ReceiverDesc::default());
        let occlusion = Occlusion::new(&scene);
        assert!(!occlusion.visible(Vec3::new(4.0, 0.0, 4.0), -Vec3::Y, Vec3::new(0.0, 6.0, 0.0)));
        assert!(occlusion.visible(Vec3::new(4.0, 0.0, 4.0), Vec3::Y, Vec3::new(4.0, 6.0, 4.0)));
    }
}
