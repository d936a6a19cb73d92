//! `scene.json`: what `shadowlab render --scene` writes, so anyone can recompute the
//! ground truth independently: the exact triangles drawn, the camera and the light.

use crate::truth::reference::TruthMesh;
use crate::truth::scene::{Role, Scene};
use glam::{Mat4, Vec3};
use serde::{Deserialize, Serialize};

#[derive(Serialize, Deserialize, Debug, Clone)]
pub struct SceneJson {
    pub lesson: String,
    pub width: u32,
    pub height: u32,
    /// Column-major, wgpu clip space (depth 0..1).
    pub clip_from_world: [f32; 16],
    pub light_position: [f32; 3],
    pub meshes: Vec<MeshJson>,
}

#[derive(Serialize, Deserialize, Debug, Clone)]
pub struct MeshJson {
    pub name: String,
    /// "receiver" or "occluder".
    pub role: String,
    pub positions: Vec<[f32; 3]>,
    pub indices: Vec<u32>,
}

impl SceneJson {
    pub fn new(
        lesson: &str,
        scene: &Scene,
        clip_from_world: Mat4,
        light: Vec3,
        width: u32,
        height: u32,
    ) -> Self {
        Self {
            lesson: lesson.into(),
            width,
            height,
            clip_from_world: clip_from_world.to_cols_array(),
            light_position: light.to_array(),
            meshes: scene
                .meshes
                .iter()
                .map(|m| MeshJson {
                    name: m.name.into(),
                    role: m.role.as_str().into(),
                    positions: m.positions.iter().map(|p| p.to_array()).collect(),
                    indices: m.indices.clone(),
                })
                .collect(),
        }
    }

    /// The triangles, for [`crate::truth::reference::Truth::compute`].
    pub fn truth_meshes(&self) -> Vec<TruthMesh> {
        self.meshes
            .iter()
            .map(|m| TruthMesh {
                role: if m.role == "receiver" { Role::Receiver } else { Role::Occluder },
                triangles: m
                    .indices
                    .chunks_exact(3)
                    .map(|t| [0, 1, 2].map(|k| Vec3::from_array(m.positions[t[k] as usize])))
                    .collect(),
            })
            .collect()
    }
}
