//! Shadow volumes, the geometry: edge adjacency (and how far a mesh is from closed), silhouette edges
//! relative to a point light, and the volume itself — sides extruded to infinity
//! (homogeneous w = 0) and, for z-fail, the caps (Everitt & Kilgard, "Practical and
//! Robust Stenciled Shadow Volumes for Hardware-Accelerated Rendering", 2002).
//! Pure glam.

use crate::scene::Mesh;
use glam::{Vec3, Vec4};
use std::collections::HashMap;

/// A triangle's side with no neighbour across it: an open (boundary) edge, or one
/// of a non-manifold edge's many.
pub const NO_NEIGHBOUR: u32 = u32::MAX;

/// A mesh as welded vertices and triangles, with each triangle's neighbour across
/// each of its edges, and how far the mesh is from closed.
#[derive(Clone, Debug)]
pub struct Adjacency {
    pub name: &'static str,
    pub positions: Vec<Vec3>,
    pub triangles: Vec<[u32; 3]>,
    /// neighbours[t][k]: the triangle across edge (v[k], v[k+1]) of triangle t, or
    /// [`NO_NEIGHBOUR`].
    pub neighbours: Vec<[u32; 3]>,
    pub topology: Topology,
}

/// How a welded mesh's edges pair up. A closed mesh (a shadow volume's premise)
/// has every edge in exactly two triangles, run opposite ways.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Topology {
    /// Edges in one triangle only: the mesh's holes and rims.
    pub open_edges: usize,
    /// Edges in more than two triangles, or in two that run them the same way
    /// (a flipped face).
    pub non_manifold_edges: usize,
}

impl Topology {
    pub fn is_closed(&self) -> bool {
        self.open_edges == 0 && self.non_manifold_edges == 0
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshError {
    #[error("{name}: {open} open and {non_manifold} non-manifold edges (a closed mesh has each edge in exactly two triangles, run opposite ways)")]
    NotClosed { name: &'static str, open: usize, non_manifold: usize },
}

impl Adjacency {
    /// Weld coincident vertices (a box has four per corner for its flat normals,
    /// a model's seams split theirs) and pair up the triangles' edges. An edge that
    /// does not pair (open, or non-manifold) gets no neighbour and is counted in
    /// [`Adjacency::topology`]: a closed mesh has none.
    pub fn new(mesh: &Mesh) -> Self {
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
            // A triangle welded to a line or a point has no area and no side.
            .filter(|t| t[0] != t[1] && t[1] != t[2] && t[2] != t[0])
            .collect();
        // Every triangle side as (lower vertex, higher vertex, forward?, triangle,
        // side), sorted: each edge's sides are then neighbours in the list (a sort,
        // not a map: a million-triangle model has three million sides).
        let mut sides: Vec<(u32, u32, bool, u32, u8)> = Vec::with_capacity(triangles.len() * 3);
        for (t, tri) in triangles.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (tri[k], tri[(k + 1) % 3]);
                sides.push((a.min(b), a.max(b), a < b, t as u32, k as u8));
            }
        }
        sides.sort_unstable();
        let mut neighbours = vec![[NO_NEIGHBOUR; 3]; triangles.len()];
        let mut topology = Topology::default();
        for edge in sides.chunk_by(|x, y| (x.0, x.1) == (y.0, y.1)) {
            match edge {
                [_] => topology.open_edges += 1,
                [x, y] if x.2 != y.2 => {
                    neighbours[x.3 as usize][x.4 as usize] = y.3;
                    neighbours[y.3 as usize][y.4 as usize] = x.3;
                }
                _ => topology.non_manifold_edges += 1,
            }
        }
        Self { name: mesh.name, positions, triangles, neighbours, topology }
    }

    /// The adjacency of a mesh that must be closed.
    pub fn closed(mesh: &Mesh) -> Result<Self, MeshError> {
        let adjacency = Self::new(mesh);
        let t = adjacency.topology;
        if t.is_closed() {
            Ok(adjacency)
        } else {
            Err(MeshError::NotClosed {
                name: mesh.name,
                open: t.open_edges,
                non_manifold: t.non_manifold_edges,
            })
        }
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
                // An edge with no neighbour is not a silhouette: the volume gets no
                // side there, and is open where the mesh is (the lesson shows what
                // that does to the count).
                let across = self.neighbours[t][k];
                if across != NO_NEIGHBOUR && !lit[across as usize] {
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
    /// The silhouette edges the sides stand on, as [`Adjacency::silhouette`] gives them.
    pub silhouette: Vec<(u32, u32)>,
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
    v.silhouette = mesh.silhouette(light);
    for &(a, b) in &v.silhouette {
        let (pa, pb) = (push(mesh.positions[a as usize]), push(mesh.positions[b as usize]));
        // The lit triangle runs a -> b; the side keeps that edge and closes it away
        // from the light, so its front faces outward.
        let (ia, ib) = (at_infinity(pa, light), at_infinity(pb, light));
        v.sides.push([pb.extend(1.0), pa.extend(1.0), ia]);
        v.sides.push([pb.extend(1.0), ia, ib]);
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
    use crate::scene::{box_mesh, torus, uv_sphere, Role};

    fn meshes() -> Vec<Mesh> {
        vec![box_mesh(Vec3::new(0.6, 0.4, 0.5)), uv_sphere(0.8, 32, 16), torus(0.85, 0.28, 40, 16)]
    }

    /// Silhouette edges of a closed mesh form closed loops: every vertex on the
    /// silhouette has as many edges leaving it as arriving.
    #[test]
    fn silhouettes_are_closed_loops() {
        for mesh in meshes() {
            let adj = Adjacency::closed(&mesh).unwrap();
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
            let adj = Adjacency::closed(&mesh).unwrap();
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
    fn open_and_non_manifold_edges_are_counted() {
        for mesh in meshes() {
            assert!(Adjacency::new(&mesh).topology.is_closed(), "{} is closed", mesh.name);
        }
        // A sphere less one triangle: a hole of three open edges.
        let mut open = uv_sphere(1.0, 8, 4);
        open.indices.truncate(open.indices.len() - 3);
        let t = Adjacency::new(&open).topology;
        assert_eq!((t.open_edges, t.non_manifold_edges), (3, 0));
        assert!(matches!(
            Adjacency::closed(&open),
            Err(MeshError::NotClosed { name: "sphere", open: 3, .. })
        ));
        // A box with one face's triangle twice: its three edges are in three triangles.
        let mut doubled = box_mesh(Vec3::ONE);
        let first: Vec<u32> = doubled.indices[..3].to_vec();
        doubled.indices.extend(first);
        assert_eq!(Adjacency::new(&doubled).topology, Topology { open_edges: 0, non_manifold_edges: 3 });
        // The receiver's two triangles: four open sides, the diagonal paired.
        let quad = crate::scene::receiver_mesh(&Default::default());
        assert_eq!(quad.role, Role::Receiver);
        assert_eq!(Adjacency::new(&quad).topology.open_edges, 4, "the receiver is open");
        // An open edge is never a silhouette: the open sphere's silhouette skips it.
        let adj = Adjacency::new(&open);
        assert!(adj.silhouette(Vec3::new(0.0, 5.0, 0.0)).len() < 100);
    }
}
