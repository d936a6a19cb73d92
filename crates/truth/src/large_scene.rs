//! The cascades lesson's large scene: a 320 m square ground with over two hundred
//! occluders of four kinds (posts, walls, a row of arches, thin slatted fences)
//! laid out by a seeded generator, and the closed path a walker follows through
//! it. Each occluder is a shared object mesh of its kind placed by a transform, so
//! the GPU can draw a kind as one instanced draw; [`Layout::scene`] gives the same
//! triangles in world space for the ray tracer and `scene.json`. Pure glam, and
//! its own small random generator, so the layout is the same on every platform.

use crate::cascades::ViewFrustum;
use crate::scene::{box_mesh, receiver_mesh, Mesh, Plane, ReceiverDesc, Scene};
use glam::{Mat4, Quat, Vec3};

/// The ground's side, metres.
pub const GROUND_SIZE: f32 = 320.0;
/// The seed the lesson's layout is generated from.
pub const DEFAULT_SEED: u32 = 1978;
/// The ground's cells per side: 10 m squares (2 048 triangles). Not for the
/// shading: a GPU interpolates a fragment's world position across its triangle,
/// and over one 320 m triangle SwiftShader (the browsers' renderer on a machine
/// without a GPU) was centimetres off, enough to read the map's texel beside the
/// right one at an occluder's foot: 3% of the exercise check's pixels disagreed
/// with lavapipe's. Over 10 m cells both agree with the ray tracer within 0.1%.
pub const GROUND_CELLS: u32 = 32;

/// The walker's eye above the ground, metres.
pub const EYE_HEIGHT: f32 = 1.7;
/// How far from the path's centre line nothing is placed, metres.
const PATH_CLEARANCE: f32 = 2.5;

/// The occluders' kinds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Kind {
    /// A square post, 0.15–0.4 m across, 2–7 m tall: small in the map, easily
    /// lost to a coarse texel.
    Post,
    /// A long, thin, low wall: a long straight shadow edge that crawls.
    Wall,
    /// An arch of the colonnade over the path: two pillars and a vault of nine
    /// stones, shadows with holes in them.
    Arch,
    /// A fence panel of 4 cm slats 10 cm apart: thinner than a far cascade's texel.
    Fence,
}

impl Kind {
    pub const ALL: [Kind; 4] = [Kind::Post, Kind::Wall, Kind::Arch, Kind::Fence];

    pub fn name(self) -> &'static str {
        match self {
            Kind::Post => "post",
            Kind::Wall => "wall",
            Kind::Arch => "arch",
            Kind::Fence => "fence",
        }
    }

    /// The kind's mesh in its object space, standing on y = 0 around the origin.
    /// Posts and walls are a unit box (half extents 0.5) that the placement
    /// scales; arches and fence panels are placed at their own size.
    pub fn object_mesh(self) -> Mesh {
        let albedo = match self {
            Kind::Post => Vec3::new(0.55, 0.42, 0.30),
            Kind::Wall => Vec3::new(0.70, 0.66, 0.60),
            Kind::Arch => Vec3::new(0.80, 0.62, 0.45),
            Kind::Fence => Vec3::new(0.45, 0.50, 0.40),
        };
        let parts: Vec<Mat4> = match self {
            Kind::Post | Kind::Wall => vec![Mat4::from_translation(Vec3::Y * 0.5)],
            Kind::Arch => {
                // Pillars 0.8 m square, 4 m tall, 5 m apart (centre to centre); a
                // vault of nine stones on a 2.5 m radius from 4 m up.
                let mut parts = vec![
                    Mat4::from_scale_rotation_translation(
                        Vec3::new(0.8, 4.0, 0.8),
                        Quat::IDENTITY,
                        Vec3::new(-2.5, 2.0, 0.0),
                    ),
                    Mat4::from_scale_rotation_translation(
                        Vec3::new(0.8, 4.0, 0.8),
                        Quat::IDENTITY,
                        Vec3::new(2.5, 2.0, 0.0),
                    ),
                ];
                for k in 0..9 {
                    let a = std::f32::consts::PI * (k as f32 + 0.5) / 9.0;
                    parts.push(Mat4::from_scale_rotation_translation(
                        Vec3::new(0.95, 0.6, 0.8),
                        Quat::from_rotation_z(a - std::f32::consts::FRAC_PI_2),
                        Vec3::new(2.5 * a.cos(), 4.0 + 2.5 * a.sin(), 0.0),
                    ));
                }
                parts
            }
            Kind::Fence => {
                // A 3 m panel: two rails and 30 slats, 1.2 m tall.
                let mut parts = vec![
                    Mat4::from_scale_rotation_translation(
                        Vec3::new(3.0, 0.06, 0.04),
                        Quat::IDENTITY,
                        Vec3::new(0.0, 0.3, 0.0),
                    ),
                    Mat4::from_scale_rotation_translation(
                        Vec3::new(3.0, 0.06, 0.04),
                        Quat::IDENTITY,
                        Vec3::new(0.0, 1.0, 0.0),
                    ),
                ];
                for k in 0..30 {
                    parts.push(Mat4::from_scale_rotation_translation(
                        Vec3::new(0.04, 1.2, 0.03),
                        Quat::IDENTITY,
                        Vec3::new(-1.45 + 0.1 * k as f32, 0.6, 0.04),
                    ));
                }
                parts
            }
        };
        let unit = box_mesh(Vec3::splat(0.5));
        let mut mesh = Mesh {
            name: self.name(),
            albedo,
            positions: vec![],
            normals: vec![],
            indices: vec![],
            ..unit.clone()
        };
        for part in parts {
            append(&mut mesh, &unit, part);
        }
        mesh
    }
}

/// `other` moved by `world_from_object` ([`Mesh::transformed`]), added to `mesh`.
fn append(mesh: &mut Mesh, other: &Mesh, world_from_object: Mat4) {
    let base = mesh.positions.len() as u32;
    let moved = other.clone().transformed(world_from_object);
    mesh.positions.extend(moved.positions);
    mesh.normals.extend(moved.normals);
    mesh.indices.extend(moved.indices.iter().map(|i| base + i));
}

/// One placed occluder.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Item {
    pub kind: Kind,
    pub world_from_object: Mat4,
}

/// The generated layout: every occluder, by kind and transform.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    pub items: Vec<Item>,
}

/// A small deterministic generator (SplitMix32-like), so the layout does not depend
/// on a crate's algorithm or version.
struct Random(u32);

impl Random {
    fn next(&mut self) -> f32 {
        self.0 = self.0.wrapping_add(0x9E37_79B9);
        let mut z = self.0;
        z = (z ^ (z >> 16)).wrapping_mul(0x85EB_CA6B);
        z = (z ^ (z >> 13)).wrapping_mul(0xC2B2_AE35);
        (z ^ (z >> 16)) as f32 / 4_294_967_296.0
    }

    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.next()
    }
}

/// The walker's path: a closed loop around the ground's middle, radius 70–100 m
/// (three lobes), at `t` in 0..1 (clamped; 0 and 1 are the same place).
pub fn path_point(t: f32) -> Vec3 {
    let a = std::f32::consts::TAU * if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let r = 85.0 + 15.0 * (3.0 * a).sin();
    Vec3::new(r * a.cos(), 0.0, r * a.sin())
}

/// The walker's view at `t` along the path: eye height, looking ahead along the
/// path and a little down, 60° vertical field of view, 0.3 m to 600 m.
pub fn walk_view(t: f32, aspect: f32) -> ViewFrustum {
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let here = path_point(t);
    let ahead = path_point((t + 0.002) % 1.0) - here;
    let level = ahead.try_normalize().unwrap_or(Vec3::X);
    let forward = (level - Vec3::Y * 0.12).normalize();
    ViewFrustum {
        eye: here + Vec3::Y * EYE_HEIGHT,
        forward,
        fov_y: 60f32.to_radians(),
        aspect: if aspect.is_finite() { aspect.clamp(0.1, 10.0) } else { 16.0 / 9.0 },
        near: 0.3,
        far: 600.0,
    }
}

/// The path's length, metres (measured over 2 000 steps; the tests check it).
pub const PATH_LENGTH: f32 = 570.0;

/// A point `offset` metres to the side of the path at `t` (positive: away from the
/// loop's middle), with the path's unit direction there and the unit outward side.
fn beside_path(t: f32, offset: f32) -> (Vec3, Vec3, Vec3) {
    let here = path_point(t);
    let along = (path_point((t + 0.001) % 1.0) - path_point((t + 0.999) % 1.0)).normalize();
    let out = along.cross(Vec3::Y).normalize();
    let out = if out.dot(here) < 0.0 { -out } else { out };
    (here + out * offset, along, out)
}

/// The turn about +Y that takes an object's +X to `along` (level).
fn yaw_of(along: Vec3) -> f32 {
    (-along.z).atan2(along.x)
}

/// The shortest distance from `p` (on the ground) to the path, sampled finely
/// enough for the clearance (the path is about 550 m long; 2 000 samples are
/// 0.3 m apart).
fn distance_to_path(p: Vec3) -> f32 {
    (0..2000)
        .map(|k| path_point(k as f32 / 2000.0).distance(Vec3::new(p.x, 0.0, p.z)))
        .fold(f32::MAX, f32::min)
}

impl Layout {
    /// The layout of `seed`: 12 arches in a row over the path; 60 posts and 30
    /// fence panels lining the path; 50 walls and 60 more posts scattered over the
    /// ground. None stands on the path, none overlaps another (bounding circles).
    pub fn generate(seed: u32) -> Self {
        let mut rng = Random(seed);
        let mut items = Vec::new();
        let mut taken: Vec<(Vec3, f32)> = Vec::new();
        // The arches: a colonnade over the path, 5 m apart, which the walker
        // walks through: the pillars stand 2.1 m either side of the centre line.
        for k in 0..12 {
            let (at, along, _) = beside_path(0.6 + k as f32 * 5.0 / PATH_LENGTH, 0.0);
            // The arch's opening faces its object +Z: turn its +X across the path.
            let across = along.cross(Vec3::Y);
            let world_from_object =
                Mat4::from_rotation_translation(Quat::from_rotation_y(yaw_of(across)), at);
            items.push(Item { kind: Kind::Arch, world_from_object });
            taken.push((at, 3.4));
        }
        // Along the path, where the walker's near field is: posts on its outer
        // side every 9 m, 3.5 m out, whose shadows cross it, and three runs of ten
        // fence panels on its inner side, 3 m in.
        for k in 0..60 {
            let (at, along, _) = beside_path(k as f32 / 60.0, 3.5);
            let w = rng.range(0.15, 0.3);
            let scale = Vec3::new(w, rng.range(3.0, 6.0), w);
            let world_from_object =
                Mat4::from_scale_rotation_translation(scale, Quat::from_rotation_y(yaw_of(along)), at);
            items.push(Item { kind: Kind::Post, world_from_object });
            taken.push((at, w));
        }
        for run in 0..3 {
            for k in 0..10 {
                // 3 m panels end to end: a run is 30 m of the about 550 m path.
                let t = run as f32 / 3.0 + 0.05 + k as f32 * 3.0 / PATH_LENGTH;
                let (at, along, _) = beside_path(t, -3.0);
                let world_from_object =
                    Mat4::from_rotation_translation(Quat::from_rotation_y(yaw_of(along)), at);
                items.push(Item { kind: Kind::Fence, world_from_object });
                taken.push((at, 1.5));
            }
        }
        let half = GROUND_SIZE * 0.5 - 6.0;
        let mut place = |rng: &mut Random, kind: Kind, count: usize| {
            let mut placed = 0;
            let mut tries = 0;
            while placed < count && tries < count * 200 {
                tries += 1;
                let at = Vec3::new(rng.range(-half, half), 0.0, rng.range(-half, half));
                let yaw = rng.range(0.0, std::f32::consts::TAU);
                let (scale, radius) = match kind {
                    Kind::Post => {
                        let w = rng.range(0.15, 0.4);
                        (Vec3::new(w, rng.range(2.0, 7.0), w), w)
                    }
                    Kind::Wall => {
                        let l = rng.range(4.0, 15.0);
                        (Vec3::new(l, rng.range(1.5, 4.0), 0.3), l * 0.5)
                    }
                    _ => (Vec3::ONE, 1.6),
                };
                if at.x.abs().max(at.z.abs()) + radius > GROUND_SIZE * 0.5 - 1.0
                    || distance_to_path(at) < PATH_CLEARANCE + radius
                    || taken.iter().any(|(c, r)| c.distance(at) < r + radius + 0.5)
                {
                    continue;
                }
                taken.push((at, radius));
                let world_from_object =
                    Mat4::from_scale_rotation_translation(scale, Quat::from_rotation_y(yaw), at);
                items.push(Item { kind, world_from_object });
                placed += 1;
            }
        };
        place(&mut rng, Kind::Wall, 50);
        place(&mut rng, Kind::Post, 60);
        Self { items }
    }

    /// How many occluders of `kind`.
    pub fn count(&self, kind: Kind) -> usize {
        self.items.iter().filter(|i| i.kind == kind).count()
    }

    /// The ground: y = 0, [`GROUND_SIZE`] square.
    pub fn ground() -> ReceiverDesc {
        ReceiverDesc {
            plane: Plane { point: Vec3::ZERO, normal: Vec3::Y },
            size: GROUND_SIZE,
            cells: GROUND_CELLS,
            ..ReceiverDesc::default()
        }
    }

    /// Every triangle in world space: the ground, then each occluder as a mesh of
    /// its own (the ray tracer's and `scene.json`'s scene).
    pub fn scene(&self) -> Scene {
        let ground = Self::ground();
        let mut meshes =
            vec![Mesh { name: "ground", albedo: Vec3::new(0.62, 0.66, 0.52), ..receiver_mesh(&ground) }];
        let objects: Vec<(Kind, Mesh)> = Kind::ALL.iter().map(|k| (*k, k.object_mesh())).collect();
        for item in &self.items {
            let object = &objects.iter().find(|(k, _)| *k == item.kind).expect("every kind has a mesh").1;
            let mut mesh = Mesh { positions: vec![], normals: vec![], indices: vec![], ..object.clone() };
            append(&mut mesh, object, item.world_from_object);
            meshes.push(mesh);
        }
        Scene { receiver: ground, meshes }
    }

    /// The box of everything that can cast a shadow (the ground and the tallest
    /// occluder), as its eight corners: the depth range every sun map must hold.
    pub fn casters() -> Vec<Vec3> {
        let (h, top) = (GROUND_SIZE * 0.5, 12.0);
        (0..8)
            .map(|k| {
                let pick = |bit: usize, a: f32, b: f32| if k & bit == 0 { a } else { b };
                Vec3::new(pick(1, -h, h), pick(2, 0.0, top), pick(4, -h, h))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::area::SampledLight;
    use crate::reference::{Tracer, Truth, TruthMesh};
    use crate::sun::Sun;

    #[test]
    fn the_layout_is_seeded_large_and_clear_of_the_path() {
        let a = Layout::generate(DEFAULT_SEED);
        assert_eq!(a, Layout::generate(DEFAULT_SEED), "the same seed, the same layout");
        assert_ne!(a, Layout::generate(DEFAULT_SEED + 1));
        // The lesson's texts say 212 (the issue asks for at least 200).
        assert_eq!(a.items.len(), 212, "{} occluders", a.items.len());
        for (kind, want) in [(Kind::Arch, 12), (Kind::Post, 120), (Kind::Wall, 50), (Kind::Fence, 30)] {
            assert_eq!(a.count(kind), want, "{kind:?}");
        }
        let scene = a.scene();
        let top = Layout::casters().iter().map(|c| c.y).fold(0.0, f32::max);
        for mesh in scene.occluders() {
            for p in &mesh.positions {
                assert!(
                    p.x.abs() < GROUND_SIZE * 0.5
                        && p.z.abs() < GROUND_SIZE * 0.5
                        && p.y >= -1e-4
                        && p.y <= top,
                    "{}: {p}",
                    mesh.name
                );
            }
        }
        // Nothing stands on the walker's path, at any point of it.
        let bvh = crate::raycast::Bvh::new(scene.occluders().flat_map(Mesh::triangles).collect());
        for k in 0..500 {
            let p = path_point(k as f32 / 500.0) + Vec3::Y * EYE_HEIGHT;
            assert!(
                !bvh.any_hit(p, -Vec3::Y * EYE_HEIGHT, 0.0, 0.999),
                "something stands on the path at {p}"
            );
        }
        assert!(scene.triangle_count() > 5_000, "{} triangles", scene.triangle_count());
    }

    #[test]
    fn the_walk_is_closed_and_looks_ahead() {
        let length: f32 = (0..2000)
            .map(|k| path_point(k as f32 / 2000.0).distance(path_point((k + 1) as f32 / 2000.0)))
            .sum();
        assert!((length / PATH_LENGTH - 1.0).abs() < 0.01, "the path is {length} m");
        let (a, b) = (walk_view(0.0, 1.5), walk_view(1.0, 1.5));
        assert!(a.eye.distance(b.eye) < 1e-3 && a.forward.distance(b.forward) < 1e-2, "a loop");
        for k in 0..100 {
            let v = walk_view(k as f32 / 100.0, 16.0 / 9.0);
            assert!(
                (v.eye.y - EYE_HEIGHT).abs() < 1e-6
                    && v.forward.y < 0.0
                    && (v.forward.length() - 1.0).abs() < 1e-5
            );
            let next = walk_view((k as f32 + 0.5) / 100.0, 16.0 / 9.0);
            assert!((next.eye - v.eye).dot(v.forward) > 0.0, "it walks the way it looks");
        }
        for bad in [f32::NAN, -3.0, 7.0] {
            assert!(walk_view(bad, f32::NAN).eye.is_finite());
        }
    }

    /// The sun through the reference tracer over the large scene: the ground seen
    /// from the walk, just before the colonnade, is striped with the arches'
    /// shadows (measured: 7 878 of 25 900 ground pixels at 320 × 180; the bar,
    /// between a tenth and a half), and a lone post's shadow ends where parallel
    /// rays say it does.
    #[test]
    fn the_sun_shadows_the_large_scene_as_parallel_rays_do() {
        let layout = Layout::generate(DEFAULT_SEED);
        let scene = layout.scene();
        let meshes = TruthMesh::from_scene(&scene);
        let sun = Sun { azimuth: 225.0, elevation: 40.0 };
        let view = walk_view(0.59, 16.0 / 9.0);
        let truth = Truth::trace(Tracer::new(
            &meshes,
            view.clip_from_world(),
            SampledLight::sun(sun.toward()),
            320,
            180,
        ));
        let ground: Vec<_> = truth.pixels.iter().filter(|p| p.mesh == Some(0)).collect();
        let shadowed = ground.iter().filter(|p| !p.lit).count();
        assert!(
            ground.len() > 10_000 && shadowed * 10 > ground.len() && shadowed * 2 < ground.len(),
            "{shadowed} of {} ground pixels shadowed",
            ground.len()
        );
        // A post with nothing else within 20 m: a point on the ground along the
        // shadow's direction, short of its tip, is in its shadow; past the tip, lit.
        let far_from_all = |item: &Item| {
            let at = item.world_from_object.w_axis.truncate();
            layout
                .items
                .iter()
                .all(|o| o == item || o.world_from_object.w_axis.truncate().distance(at) > 20.0)
        };
        let post =
            layout.items.iter().find(|i| i.kind == Kind::Post && far_from_all(i)).expect("a lone post");
        let (scale, _, at) = post.world_from_object.to_scale_rotation_translation();
        let toward = sun.toward();
        let level = Vec3::new(toward.x, 0.0, toward.z).normalize();
        let length = scale.y / sun.elevation.to_radians().tan();
        let light = SampledLight::sun(toward);
        let bvh = crate::raycast::Bvh::new(scene.meshes.iter().flat_map(Mesh::triangles).collect());
        let viewer = at + Vec3::new(0.0, 30.0, 1.0);
        let inside = at - level * (length * 0.8);
        let past = at - level * (length + 0.6);
        assert_eq!(
            light.visibility(&bvh, inside, Vec3::Y, viewer),
            0.0,
            "inside the post's shadow at {inside}"
        );
        assert_eq!(light.visibility(&bvh, past, Vec3::Y, viewer), 1.0, "past its tip at {past}");
    }
}
