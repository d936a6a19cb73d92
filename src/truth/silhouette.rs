//! Shadow volumes, the geometry: edge adjacency of closed meshes, silhouette edges
//! relative to a point light, and the volume itself — sides extruded to infinity
//! (homogeneous w = 0) and, for z-fail, the caps (Everitt & Kilgard, "Practical and
//! Robust Stenciled Shadow Volumes for Hardware-Accelerated Rendering", 2002).
//! Pure glam.

use crate::truth::scene::Mesh;
use glam::{Vec3, Vec4};
use std::collections::HashMap;

/// A mesh as welded vertices and triangles, with each triangle's neighbour across
/// each of its edges.
#[derive(Clone, Debug)]
pub struct Adjacency {
    pub name: &'static str,
    pub positions: Vec<Vec3>,
    pub triangles: Vec<[u32; 3]>,
    /// neighbours[t][k]: the triangle across edge (v[k], v[k+1]) of triangle t.
    pub neighbours: Vec<[u32; 3]>,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshError {
    #[error("{name}: edge {a}–{b} has {count} triangles (a closed mesh needs exactly 2)")]
    NotManifold { name: &'static str, a: u32, b: u32, count: usize },
    #[error("{name}: two triangles run edge {a}–{b} the same way (inconsistent winding)")]
    Winding { name: &'static str, a: u32, b: u32 },
}

impl Adjacency {
    /// Weld coincident vertices (a box has four per corner for its flat normals)
    /// and pair up the triangles' edges. Fails on open or non-manifold meshes.
    pub fn new(mesh: &Mesh) -> Result<Self, MeshError> {
        let mut welded: HashMap<[i64; 3], u32> = HashMap::new();
        let mut positions = Vec::new();
        let remap: Vec<u32> = mesh
            .positions
            .iter()
            .map(|p| {
                let key = (*p * 1e4).round().as_i64vec3().to_array();
                *welded.entry(key).or_insert_with(|| {
                    positions.push(*p);
                    positions.len() as u32 - 1
                })
            })
            .collect();
        let triangles: Vec<[u32; 3]> = mesh
            .indices
            .chunks_exact(3)
            .map(|t| [remap[t[0] as usize], remap[t[1] as usize], remap[t[2] as usize]])
            .collect();
        // Directed edge -> (triangle, edge index): one entry each, no list per edge
        // (a sphere of 512 segments has 780 000 of them; a list each took most of
        // the second this took).
        let mut directed: HashMap<(u32, u32), (u32, usize)> = HashMap::with_capacity(triangles.len() * 3);
        for (t, tri) in triangles.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (tri[k], tri[(k + 1) % 3]);
                if directed.insert((a, b), (t as u32, k)).is_some() {
                    return Err(MeshError::Winding { name: mesh.name, a, b });
                }
            }
        }
        let mut neighbours = vec![[u32::MAX; 3]; triangles.len()];
        for (&(a, b), &(t, k)) in &directed {
            let Some(&(back, _)) = directed.get(&(b, a)) else {
                return Err(MeshError::NotManifold { name: mesh.name, a, b, count: 1 });
            };
            neighbours[t as usize][k] = back;
        }
        Ok(Self { name: mesh.name, positions, triangles, neighbours })
    }

    fn corners(&self, t: usize) -> [Vec3; 3] {
        self.triangles[t].map(|i| self.positions[i as usize])
    }

    /// Whether triangle `t` faces the light (its front side sees it).
    pub fn faces_light(&self, t: usize, light: Vec3) -> bool {
        let [a, b, c] = self.corners(t);
        (b - a).cross(c - a).dot(light - a) > 0.0
    }

    /// Silhouette edges: one side lit, the other not. Each as (a, b) in the order it
    /// runs in its *lit* triangle.
    pub fn silhouette(&self, light: Vec3) -> Vec<(u32, u32)> {
        let lit: Vec<bool> = (0..self.triangles.len()).map(|t| self.faces_light(t, light)).collect();
        let mut edges = Vec::new();
        for (t, tri) in self.triangles.iter().enumerate() {
            if !lit[t] {
                continue;
            }
            for k in 0..3 {
                if !lit[self.neighbours[t][k] as usize] {
                    edges.push((tri[k], tri[(k + 1) % 3]));
                }
            }
        }
        edges
    }
}

/// Homogeneous triangles of a shadow volume. Finite corners have w = 1; corners
/// "at infinity" are the direction away from the light with w = 0, which an
/// infinite-far-plane projection draws correctly.
#[derive(Clone, Debug, Default)]
pub struct Volume {
    pub sides: Vec<[Vec4; 3]>,
    /// Light-facing triangles in place (near cap) and the same at infinity,
    /// reversed (far cap): only z-fail needs them.
    pub caps: Vec<[Vec4; 3]>,
    pub silhouette_edges: usize,
}

fn at_infinity(p: Vec3, light: Vec3) -> Vec4 {
    (p - light).extend(0.0)
}

/// The shadow volume of a closed mesh for a point light, outward-facing. Its finite
/// corners are moved `inset` away from the light, into the object: the near cap
/// then lies just behind the lit surface instead of on it, so the depth test puts
/// it behind that surface for certain, not by a coin toss of rounding (z-fighting).
pub fn shadow_volume(mesh: &Adjacency, light: Vec3, inset: f32) -> Volume {
    let mut v = Volume::default();
    let push = |p: Vec3| p + (p - light).normalize_or_zero() * inset;
    for (a, b) in mesh.silhouette(light) {
        let (pa, pb) = (push(mesh.positions[a as usize]), push(mesh.positions[b as usize]));
        // The lit triangle runs a -> b; the side keeps that edge and closes it away
        // from the light, so its front faces outward.
        let (ia, ib) = (at_infinity(pa, light), at_infinity(pb, light));
        v.sides.push([pb.extend(1.0), pa.extend(1.0), ia]);
        v.sides.push([pb.extend(1.0), ia, ib]);
        v.silhouette_edges += 1;
    }
    for t in 0..mesh.triangles.len() {
        if mesh.faces_light(t, light) {
            let [a, b, c] = mesh.corners(t).map(push);
            v.caps.push([a.extend(1.0), b.extend(1.0), c.extend(1.0)]);
            v.caps.push([at_infinity(a, light), at_infinity(c, light), at_infinity(b, light)]);
        }
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::truth::scene::{box_mesh, torus, uv_sphere, Role};

    fn meshes() -> Vec<Mesh> {
        vec![box_mesh(Vec3::new(0.6, 0.4, 0.5)), uv_sphere(0.8, 32, 16), torus(0.85, 0.28, 40, 16)]
    }

    /// Silhouette edges of a closed mesh form closed loops: every vertex on the
    /// silhouette has as many edges leaving it as arriving.
    #[test]
    fn silhouettes_are_closed_loops() {
        for mesh in meshes() {
            let adj = Adjacency::new(&mesh).unwrap();
            for light in [Vec3::new(2.0, 5.0, 1.0), Vec3::new(-3.0, 0.5, 4.0), Vec3::new(0.1, 0.2, 6.0)] {
                let edges = adj.silhouette(light);
                assert!(!edges.is_empty(), "{}: no silhouette", mesh.name);
                let mut balance: HashMap<u32, i32> = HashMap::new();
                for (a, b) in &edges {
                    *balance.entry(*a).or_default() += 1;
                    *balance.entry(*b).or_default() -= 1;
                }
                assert!(balance.values().all(|d| *d == 0), "{}: open silhouette for {light}", mesh.name);
            }
        }
    }

    /// The volume, with "infinity" replaced by a finite distance, is watertight
    /// (every directed edge has its reverse) and outward (positive volume).
    #[test]
    fn volumes_are_watertight_and_outward() {
        for mesh in meshes() {
            let adj = Adjacency::new(&mesh).unwrap();
            let light = Vec3::new(2.0, 5.0, 1.0);
            let volume = shadow_volume(&adj, light, 2e-3);
            let finite = |p: Vec4| if p.w == 0.0 { light + p.truncate() * 20.0 } else { p.truncate() };
            let key = |p: Vec3| (p * 1e3).round().as_i64vec3().to_array();
            let mut edges: HashMap<([i64; 3], [i64; 3]), i32> = HashMap::new();
            let mut signed_volume = 0.0;
            for tri in volume.sides.iter().chain(&volume.caps) {
                let t = tri.map(finite);
                signed_volume += t[0].dot(t[1].cross(t[2])) / 6.0;
                for k in 0..3 {
                    let (a, b) = (key(t[k]), key(t[(k + 1) % 3]));
                    *edges.entry((a, b)).or_default() += 1;
                    *edges.entry((b, a)).or_default() -= 1;
                }
            }
            assert!(edges.values().all(|c| *c == 0), "{}: the volume leaks", mesh.name);
            assert!(signed_volume > 0.0, "{}: the volume faces inward ({signed_volume})", mesh.name);
        }
    }

    #[test]
    fn open_and_non_manifold_meshes_are_refused() {
        let mut open = uv_sphere(1.0, 8, 4);
        open.indices.truncate(open.indices.len() - 3);
        assert!(matches!(Adjacency::new(&open), Err(MeshError::NotManifold { name: "sphere", .. })));
        let mut doubled = box_mesh(Vec3::ONE);
        let first: Vec<u32> = doubled.indices[..3].to_vec();
        doubled.indices.extend(first);
        assert!(Adjacency::new(&doubled).is_err());
        let quad = crate::truth::scene::receiver_mesh(&Default::default());
        assert_eq!(quad.role, Role::Receiver);
        assert!(Adjacency::new(&quad).is_err(), "the receiver is open");
    }
}
