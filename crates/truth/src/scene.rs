//! The canonical demo scene that every lesson draws: a finite receiver plane and
//! three occluders floating above it. Plain data (glam + triangle lists), no wgpu,
//! so the ray caster, the CLI's `scene.json` and the GPU upload all see exactly the
//! same triangles.

use glam::{Mat4, Quat, Vec3};

pub use crate::mesh::{Mesh, Plane, Role};

/// How the receiver is built.
#[derive(Clone, Debug, PartialEq)]
pub struct ReceiverDesc {
    pub plane: Plane,
    /// Side length of the square receiver.
    pub size: f32,
    /// Grid cells per side (the vertex-shadows lesson's tessellation knob).
    pub cells: u32,
    /// The sphere's segments around (half as many rings): the shadow-volumes
    /// lesson's cost knob. Not the receiver's, but part of what the scene is built from.
    pub sphere_segments: u32,
    /// A thin plate low over the floor (the soft-shadows lesson's stacked occluder:
    /// two occluders at different depths over one receiver point, where variance
    /// shadow maps bleed light). Not the receiver's either.
    pub stacked: bool,
    /// A loaded model in place of the demo's occluders (`model=`, a dropped file).
    /// Not the receiver's either: the scene's key holds all it is built from.
    pub model: Option<crate::model::Placed>,
}

impl Default for ReceiverDesc {
    fn default() -> Self {
        Self {
            plane: Plane { point: Vec3::ZERO, normal: Vec3::Y },
            size: 10.0,
            cells: 1,
            sphere_segments: 32,
            stacked: false,
            model: None,
        }
    }
}

/// Where the demo's sphere floats, and its radius (lessons aim presets at it).
pub const SPHERE_CENTRE: Vec3 = Vec3::new(1.3, 2.1, -0.6);
pub const SPHERE_RADIUS: f32 = 0.8;

/// The stacked plate (`ReceiverDesc::stacked`): low over the floor, where the edge
/// of the sphere's shadow (from the default light) crosses it: two occluders far
/// apart in depth over the floor beside the plate.
pub const PLATE_CENTRE: Vec3 = Vec3::new(1.6, 0.35, -1.4);
pub const PLATE_HALF: Vec3 = Vec3::new(0.7, 0.03, 0.45);

/// The scene: meshes in world space plus the receiver's plane.
#[derive(Clone, Debug)]
pub struct Scene {
    pub receiver: ReceiverDesc,
    pub meshes: Vec<Mesh>,
}

impl Scene {
    /// The demo scene: a box resting on the receiver (contact shadows show
    /// peter-panning), a sphere (curved: self-shadowing terminator) and a torus
    /// (non-convex: it shadows itself through its hole and overlaps the sphere's
    /// shadow).
    /// A model in the receiver's description takes all the occluders' place.
    pub fn demo(receiver: ReceiverDesc) -> Self {
        if let Some(placed) = &receiver.model {
            let meshes = vec![receiver_mesh(&receiver), placed.mesh(&receiver.plane)];
            return Self { receiver: receiver.clone(), meshes };
        }
        let meshes = vec![
            receiver_mesh(&receiver),
            box_mesh(Vec3::splat(0.6)).transformed(Mat4::from_rotation_translation(
                Quat::from_rotation_y(0.5),
                Vec3::new(-1.8, 0.6, 0.4),
            )),
            uv_sphere(SPHERE_RADIUS, receiver.sphere_segments.max(4), (receiver.sphere_segments / 2).max(3))
                .transformed(Mat4::from_translation(SPHERE_CENTRE)),
            torus(0.85, 0.28, 40, 16).transformed(Mat4::from_rotation_translation(
                Quat::from_rotation_x(0.9) * Quat::from_rotation_z(0.3),
                Vec3::new(0.2, 1.6, 1.6),
            )),
        ];
        let mut meshes = meshes;
        if receiver.stacked {
            meshes.push(Mesh {
                name: "plate",
                albedo: Vec3::new(0.35, 0.45, 0.8),
                ..box_mesh(PLATE_HALF).transformed(Mat4::from_translation(PLATE_CENTRE))
            });
        }
        Self { receiver, meshes }
    }

    pub fn occluders(&self) -> impl Iterator<Item = &Mesh> {
        self.meshes.iter().filter(|m| m.role == Role::Occluder)
    }

    pub fn triangle_count(&self) -> usize {
        self.meshes.iter().map(Mesh::triangle_count).sum()
    }
}

/// The receiver as a `cells × cells` grid in its plane, centred on the plane point.
pub fn receiver_mesh(desc: &ReceiverDesc) -> Mesh {
    let (u, v) = desc.plane.tangents();
    let n = desc.cells.max(1);
    let half = desc.size * 0.5;
    let mut positions = Vec::with_capacity(((n + 1) * (n + 1)) as usize);
    for j in 0..=n {
        for i in 0..=n {
            let s = -half + desc.size * i as f32 / n as f32;
            let t = -half + desc.size * j as f32 / n as f32;
            positions.push(desc.plane.point + u * s + v * t);
        }
    }
    let mut indices = Vec::with_capacity((n * n * 6) as usize);
    let row = n + 1;
    for j in 0..n {
        for i in 0..n {
            let a = j * row + i;
            let (b, c, d) = (a + 1, a + row, a + row + 1);
            // Counter-clockwise seen from the normal's side (u × v = normal).
            indices.extend_from_slice(&[a, b, d, a, d, c]);
        }
    }
    Mesh {
        name: "receiver",
        role: Role::Receiver,
        albedo: Vec3::new(0.80, 0.78, 0.72),
        normals: vec![desc.plane.normal; positions.len()],
        positions,
        indices,
    }
}

/// An axis-aligned box with half extents `h`, four vertices per face (flat normals).
pub fn box_mesh(h: Vec3) -> Mesh {
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    let mut indices = Vec::new();
    for axis in 0..3 {
        for sign in [-1.0f32, 1.0] {
            let mut n = Vec3::ZERO;
            n[axis] = sign;
            // Two tangents with t1 × t2 = n.
            let t1 = Vec3::from_array(std::array::from_fn(|k| if k == (axis + 1) % 3 { 1.0 } else { 0.0 }));
            let t2 = n.cross(t1);
            let base = positions.len() as u32;
            for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                positions.push((n + t1 * a + t2 * b) * h);
                normals.push(n);
            }
            // t1 × t2 = n, so (−,−), (+,−), (+,+) run counter-clockwise seen from n.
            indices.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
        }
    }
    Mesh {
        name: "box",
        role: Role::Occluder,
        albedo: Vec3::new(0.85, 0.35, 0.25),
        positions,
        normals,
        indices,
    }
}

/// A UV sphere; the poles are shared vertices so the mesh is closed.
pub fn uv_sphere(radius: f32, segments: u32, rings: u32) -> Mesh {
    let mut positions = vec![Vec3::Y * radius];
    for r in 1..rings {
        let theta = std::f32::consts::PI * r as f32 / rings as f32;
        for s in 0..segments {
            let phi = std::f32::consts::TAU * s as f32 / segments as f32;
            positions
                .push(Vec3::new(theta.sin() * phi.cos(), theta.cos(), -theta.sin() * phi.sin()) * radius);
        }
    }
    positions.push(-Vec3::Y * radius);
    let south = positions.len() as u32 - 1;
    let ring = |r: u32, s: u32| 1 + (r - 1) * segments + s % segments;
    let mut indices = Vec::new();
    for s in 0..segments {
        indices.extend_from_slice(&[0, ring(1, s), ring(1, s + 1)]);
        indices.extend_from_slice(&[south, ring(rings - 1, s + 1), ring(rings - 1, s)]);
    }
    for r in 1..rings - 1 {
        for s in 0..segments {
            let (a, b, c, d) = (ring(r, s), ring(r, s + 1), ring(r + 1, s), ring(r + 1, s + 1));
            indices.extend_from_slice(&[a, c, d, a, d, b]);
        }
    }
    Mesh {
        name: "sphere",
        role: Role::Occluder,
        albedo: Vec3::new(0.25, 0.55, 0.85),
        normals: positions.iter().map(|p| p.normalize()).collect(),
        positions,
        indices,
    }
}

/// A torus around the object's Y axis: major radius `big`, tube radius `small`.
pub fn torus(big: f32, small: f32, segments: u32, sides: u32) -> Mesh {
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    for s in 0..segments {
        let phi = std::f32::consts::TAU * s as f32 / segments as f32;
        let centre = Vec3::new(phi.cos(), 0.0, -phi.sin());
        for k in 0..sides {
            let psi = std::f32::consts::TAU * k as f32 / sides as f32;
            let n = centre * psi.cos() + Vec3::Y * psi.sin();
            positions.push(centre * big + n * small);
            normals.push(n);
        }
    }
    let at = |s: u32, k: u32| (s % segments) * sides + k % sides;
    let mut indices = Vec::new();
    for s in 0..segments {
        for k in 0..sides {
            let (a, b, c, d) = (at(s, k), at(s + 1, k), at(s, k + 1), at(s + 1, k + 1));
            indices.extend_from_slice(&[a, b, d, a, d, c]);
        }
    }
    Mesh {
        name: "torus",
        role: Role::Occluder,
        albedo: Vec3::new(0.35, 0.75, 0.35),
        positions,
        normals,
        indices,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every face's winding agrees with its shading normal: outward, counter-clockwise.
    #[test]
    fn faces_wind_outward() {
        let scene = Scene::demo(ReceiverDesc::default());
        for mesh in &scene.meshes {
            for t in mesh.indices.chunks_exact(3) {
                let [a, b, c] = [0, 1, 2].map(|k| mesh.positions[t[k] as usize]);
                let face = (b - a).cross(c - a);
                let shading: Vec3 = t.iter().map(|&i| mesh.normals[i as usize]).sum();
                assert!(face.dot(shading) > 0.0, "{} has an inward face", mesh.name);
            }
        }
    }

    #[test]
    fn receiver_lies_in_its_plane_for_any_normal() {
        for normal in [Vec3::Y, Vec3::new(0.3, 1.0, -0.2).normalize(), Vec3::new(1.0, 0.2, 0.0).normalize()] {
            let desc = ReceiverDesc {
                plane: Plane { point: Vec3::new(0.5, -1.0, 2.0), normal },
                size: 4.0,
                cells: 3,
                ..Default::default()
            };
            let mesh = receiver_mesh(&desc);
            assert_eq!(mesh.positions.len(), 16);
            assert_eq!(mesh.triangle_count(), 18);
            for p in &mesh.positions {
                assert!(desc.plane.signed_distance(*p).abs() < 1e-5);
            }
            let (u, v) = desc.plane.tangents();
            assert!((u.cross(v) - normal).length() < 1e-5);
        }
    }
}
