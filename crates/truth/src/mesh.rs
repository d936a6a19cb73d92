//! The geometry every scene is made of: a mesh (triangles with normals, an albedo
//! and a role in the shadow story) and a plane. Below the demo scene
//! (`scene.rs`) and a loaded model (`model/`), which both build meshes.

use glam::{Mat4, Vec3};

/// What a mesh does in the shadow story.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// The surface the shadows fall on (the lecture's "plane").
    Receiver,
    /// An object that casts shadows (and receives them, on itself and on others).
    Occluder,
}

impl Role {
    pub fn as_str(self) -> &'static str {
        match self {
            Role::Receiver => "receiver",
            Role::Occluder => "occluder",
        }
    }
}

/// A triangle mesh in world space, counter-clockwise faces seen from outside.
#[derive(Clone, Debug)]
pub struct Mesh {
    pub name: &'static str,
    pub role: Role,
    /// Linear RGB albedo.
    pub albedo: Vec3,
    pub positions: Vec<Vec3>,
    /// Shading normals, one per position.
    pub normals: Vec<Vec3>,
    pub indices: Vec<u32>,
}

impl Mesh {
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// The triangles as world-space corner triples.
    pub fn triangles(&self) -> impl Iterator<Item = [Vec3; 3]> + '_ {
        self.indices.chunks_exact(3).map(|t| {
            [self.positions[t[0] as usize], self.positions[t[1] as usize], self.positions[t[2] as usize]]
        })
    }

    /// The mesh moved by `world_from_object` (normals by its inverse transpose).
    pub fn transformed(mut self, world_from_object: Mat4) -> Self {
        let normal_from_object = world_from_object.inverse().transpose();
        for p in &mut self.positions {
            *p = world_from_object.transform_point3(*p);
        }
        for n in &mut self.normals {
            *n = normal_from_object.transform_vector3(*n).normalize();
        }
        self
    }
}

/// A plane through `point` with unit `normal`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    pub point: Vec3,
    pub normal: Vec3,
}

impl Plane {
    pub fn signed_distance(&self, p: Vec3) -> f32 {
        self.normal.dot(p - self.point)
    }

    /// Two unit tangents (u, v) with u × v = normal, u as close to world +X as the
    /// plane allows, so a tilted receiver keeps its orientation readable.
    pub fn tangents(&self) -> (Vec3, Vec3) {
        let n = self.normal;
        let reference = if n.x.abs() < 0.9 { Vec3::X } else { Vec3::Z };
        let u = (reference - n * n.dot(reference)).normalize();
        // u × v = u × (n × u) = n, since u is unit and perpendicular to n.
        (u, n.cross(u))
    }
}
