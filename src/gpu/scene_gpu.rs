use super::Gpu;
use crate::truth::scene::{Role, Scene};
use wgpu::util::DeviceExt;

/// One vertex of the scene as the shaders see it.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct SceneVertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub albedo: [f32; 3],
}

impl SceneVertex {
    pub const LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<SceneVertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x3],
    };
}

/// A mesh's slice of the shared index buffer.
#[derive(Clone, Debug)]
pub struct MeshRange {
    pub name: &'static str,
    pub role: Role,
    pub indices: std::ops::Range<u32>,
}

/// The scene's meshes in one vertex and one index buffer (cloned as handles: the
/// screen's draws keep one, see `screen.rs`).
#[derive(Clone)]
pub struct SceneGpu {
    pub vertices: wgpu::Buffer,
    pub indices: wgpu::Buffer,
    /// In the scene's order (their ranges are not: see [`SceneGpu::new`]).
    pub meshes: Vec<MeshRange>,
    pub index_count: u32,
}

impl SceneGpu {
    pub fn new(gpu: &Gpu, scene: &Scene) -> Self {
        let mut vertices = Vec::new();
        let mut bases = Vec::new();
        for mesh in &scene.meshes {
            bases.push(vertices.len() as u32);
            vertices.extend(mesh.positions.iter().zip(&mesh.normals).map(|(p, n)| SceneVertex {
                position: p.to_array(),
                normal: n.to_array(),
                albedo: mesh.albedo.to_array(),
            }));
        }
        // Indices: the occluders first, the receiver last, so that `draw_all` draws
        // front to back where it matters: the receiver's pixels behind an occluder
        // fail the depth test before they are shaded (three.js sorts its opaque
        // objects for the same reason). The picture is the same in any order.
        let mut order: Vec<usize> = (0..scene.meshes.len()).collect();
        order.sort_by_key(|&i| scene.meshes[i].role == Role::Receiver);
        let mut indices = Vec::new();
        let mut meshes = vec![None; scene.meshes.len()];
        for i in order {
            let (mesh, start) = (&scene.meshes[i], indices.len() as u32);
            indices.extend(mesh.indices.iter().map(|j| j + bases[i]));
            meshes[i] =
                Some(MeshRange { name: mesh.name, role: mesh.role, indices: start..indices.len() as u32 });
        }
        let meshes = meshes.into_iter().flatten().collect();
        let buffer = |label, contents: &[u8], usage| {
            gpu.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
        };
        Self {
            vertices: buffer("scene vertices", bytemuck::cast_slice(&vertices), wgpu::BufferUsages::VERTEX),
            indices: buffer("scene indices", bytemuck::cast_slice(&indices), wgpu::BufferUsages::INDEX),
            index_count: indices.len() as u32,
            meshes,
        }
    }

    /// Bind the vertex and index buffers (then draw `meshes[i].indices`).
    pub fn bind(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
    }

    /// Bind the buffers and draw every mesh.
    pub fn draw_all(&self, pass: &mut wgpu::RenderPass<'_>) {
        self.bind(pass);
        pass.draw_indexed(0..self.index_count, 0, 0..1);
    }
}
