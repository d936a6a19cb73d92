//! Shadow volumes found and extruded on the GPU (`extrude.wgsl`), where the device
//! has compute shaders (WebGPU, Vulkan): the meshes' welded vertices and their
//! triangles with neighbours go up once per scene, two dispatches run per change of
//! the light or the camera, and the volumes are drawn with the index counts the GPU
//! wrote itself (indirect draws). The CPU reads back only those counts and the
//! overdraw, a frame or so later; in the CLI and the tests (no frame budget) it waits
//! for them. WebGL2 keeps the CPU path (`shadow_volume`), the same volumes.

use super::Counts;
use crate::gpu::shaders::Shader;
use crate::gpu::{Gpu, Readback};
use crate::truth::silhouette::{Adjacency, NO_NEIGHBOUR};
use glam::{Mat4, Vec3};

pub const SHADER: Shader = Shader { file: "extrude.wgsl", source: include_str!("extrude.wgsl") };

/// Invocations per workgroup, as `@workgroup_size` in the shader.
const GROUP: u32 = 64;
/// One `DrawIndexedIndirectArgs`: five u32s.
const ARGS_BYTES: u64 = 20;
/// The three draws' arguments: the sides at 0, the caps at 20, the lines at 40.
const SIDES: u64 = 0;
const CAPS: u64 = ARGS_BYTES;
const LINES: u64 = 2 * ARGS_BYTES;

crate::gpu_struct! {
    /// What the lesson's passes read, as the WGSL struct (checked by naga in the tests).
    struct Extrude {
        clip_from_world: [f32; 16],
        /// xyz: the light; w: the inset.
        light: [f32; 4],
        vertices: u32,
        triangles: u32,
        caps: u32,
        caps_first: u32,
        lines_first: u32,
        capacity: u32,
        _pad: [u32; 2],
    }
}

/// The scene's occluders on the GPU, and the room their volumes may need.
struct Meshes {
    bind_group: wgpu::BindGroup,
    ends: wgpu::Buffer,
    indices: wgpu::Buffer,
    partials: wgpu::Buffer,
    vertices: u32,
    triangles: u32,
    caps_first: u32,
    lines_first: u32,
    capacity: u32,
}

pub struct GpuVolumes {
    device: wgpu::Device,
    layout: wgpu::BindGroupLayout,
    ends_pipeline: wgpu::ComputePipeline,
    extrude_pipeline: wgpu::ComputePipeline,
    /// Silhouette edges as lines (the CPU path's line renderer has its own copy).
    silhouette: wgpu::RenderPipeline,
    uniforms: wgpu::Buffer,
    args: wgpu::Buffer,
    meshes: Option<Meshes>,
    /// The light, caps or not, and the camera of the last extrusion.
    key: Option<(Vec3, bool, Mat4)>,
    pending: Option<Readback>,
    counts: Counts,
}

fn storage(binding: u32, read_only: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

impl GpuVolumes {
    /// The GPU path, where the device has compute shaders (see [`Gpu::compute`]).
    /// `silhouette` makes the lesson's line pipeline over [`GpuVolumes::draw_lines`]'s
    /// indices (its module's `vs_volume`).
    pub fn new(gpu: &Gpu, silhouette: impl FnOnce() -> wgpu::RenderPipeline) -> Option<Self> {
        if !gpu.compute {
            return None;
        }
        let module = gpu.shader(SHADER);
        let mut entries = vec![wgpu::BindGroupLayoutEntry {
            visibility: wgpu::ShaderStages::COMPUTE,
            ..crate::gpu::uniform_entry(0)
        }];
        entries.extend([storage(1, true), storage(2, true)]);
        entries.extend((3..=6).map(|b| storage(b, false)));
        let layout = gpu.device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("extrude"),
            entries: &entries,
        });
        let pipeline_layout = gpu.pipeline_layout("extrude", &layout);
        let pipeline = |entry| {
            gpu.device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(entry),
                layout: Some(&pipeline_layout),
                module: &module,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                cache: None,
            })
        };
        let args = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("extrude: draw arguments"),
            size: 3 * ARGS_BYTES,
            usage: wgpu::BufferUsages::STORAGE
                | wgpu::BufferUsages::INDIRECT
                | wgpu::BufferUsages::COPY_DST
                | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        Some(Self {
            device: gpu.device.clone(),
            ends_pipeline: pipeline("cs_ends"),
            extrude_pipeline: pipeline("cs_extrude"),
            layout,
            silhouette: silhouette(),
            uniforms: gpu.uniform_buffer("extrude", std::mem::size_of::<Extrude>()),
            args,
            meshes: None,
            key: None,
            pending: None,
            counts: Counts::default(),
        })
    }

    /// Upload a scene's occluders: their welded vertices and triangles with
    /// neighbours, one after another. Nothing is kept ([`GpuVolumes::holds_scene`]
    /// false) where a buffer or the dispatch would pass the device's limits: the
    /// lesson then extrudes on the CPU.
    pub fn set_meshes(&mut self, gpu: &Gpu, adjacencies: &[Adjacency]) {
        self.meshes = None;
        self.key = None;
        self.pending = None;
        self.counts = Counts::default();
        let mut positions: Vec<[f32; 4]> = Vec::new();
        let mut triangles: Vec<u32> = Vec::new();
        let mut paired = 0u64;
        for a in adjacencies {
            let (v0, t0) = (positions.len() as u32, (triangles.len() / 6) as u32);
            positions.extend(a.positions.iter().map(|p| p.extend(1.0).to_array()));
            for (tri, across) in a.triangles.iter().zip(&a.neighbours) {
                triangles.extend(tri.map(|v| v0 + v));
                triangles.extend(across.map(|t| if t == NO_NEIGHBOUR { NO_NEIGHBOUR } else { t0 + t }));
                paired += across.iter().filter(|t| **t != NO_NEIGHBOUR).count() as u64;
            }
        }
        let (vertices, count) = (positions.len() as u64, triangles.len() as u64 / 6);
        // Each paired edge is a silhouette at most once (from its lit side): two
        // triangles and a line; each triangle two caps.
        let edges = paired / 2;
        let (caps_first, lines_first) = (6 * edges, 6 * edges + 6 * count);
        let capacity = lines_first + 2 * edges;
        let limits = &gpu.limits;
        let binding = limits.max_storage_buffer_binding_size.min(limits.max_buffer_size);
        let groups = count.div_ceil(u64::from(GROUP)).max(1);
        let largest = (capacity * 4).max(vertices * 32).max(count * 24);
        if largest > binding
            || groups.max(vertices.div_ceil(u64::from(GROUP)))
                > u64::from(limits.max_compute_workgroups_per_dimension)
            || capacity > u64::from(u32::MAX)
        {
            return;
        }
        use wgpu::util::DeviceExt;
        use wgpu::BufferUsages as U;
        let init = |label, contents: &[u8]| {
            gpu.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                // A buffer of no bytes cannot be bound: one vec4 at least.
                contents: if contents.is_empty() { &[0; 16] } else { contents },
                usage: U::STORAGE,
            })
        };
        let empty = |label, bytes: u64, usage| {
            gpu.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: bytes.max(16),
                usage,
                mapped_at_creation: false,
            })
        };
        let positions = init("extrude: positions", bytemuck::cast_slice(&positions));
        let triangle_buffer = init("extrude: triangles", bytemuck::cast_slice(&triangles));
        let ends = empty("extrude: ends", vertices * 32, U::STORAGE | U::VERTEX);
        let indices = empty("extrude: indices", capacity * 4, U::STORAGE | U::INDEX);
        let partials = empty("extrude: coverage", groups * 4, U::STORAGE | U::COPY_SRC);
        let buffers = [&self.uniforms, &positions, &triangle_buffer, &ends, &indices, &self.args, &partials];
        let entries: Vec<wgpu::BindGroupEntry> = buffers
            .iter()
            .enumerate()
            .map(|(binding, b)| wgpu::BindGroupEntry {
                binding: binding as u32,
                resource: b.as_entire_binding(),
            })
            .collect();
        let bind_group = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("extrude"),
            layout: &self.layout,
            entries: &entries,
        });
        self.meshes = Some(Meshes {
            bind_group,
            ends,
            indices,
            partials,
            vertices: vertices as u32,
            triangles: count as u32,
            caps_first: caps_first as u32,
            lines_first: lines_first as u32,
            capacity: capacity as u32,
        });
    }

    /// Extrude for `light` (with the caps for z-fail), its coverage seen through
    /// `clip_from_world`, unless that is what the last extrusion did. `wait`: block
    /// until the counts are back (no frame budget: the CLI, the tests); otherwise
    /// they arrive in a later frame ([`GpuVolumes::poll`]).
    pub fn update(
        &mut self,
        gpu: &Gpu,
        light: Vec3,
        inset: f32,
        caps: bool,
        clip_from_world: Mat4,
        wait: bool,
    ) {
        let Some(m) = &self.meshes else { return };
        let key = (light, caps, clip_from_world);
        if self.key != Some(key) {
            self.key = Some(key);
            let uniforms = Extrude {
                clip_from_world: clip_from_world.to_cols_array(),
                light: light.extend(inset).to_array(),
                vertices: m.vertices,
                triangles: m.triangles,
                caps: caps as u32,
                caps_first: m.caps_first,
                lines_first: m.lines_first,
                capacity: m.capacity,
                _pad: [0; 2],
            };
            gpu.queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniforms));
            // Each draw appends from nothing, at the start of its region.
            let args: [u32; 15] = [0, 1, 0, 0, 0, 0, 1, m.caps_first, 0, 0, 0, 1, m.lines_first, 0, 0];
            gpu.queue.write_buffer(&self.args, 0, bytemuck::cast_slice(&args));
            let mut encoder =
                gpu.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("extrude") });
            {
                let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                    label: Some("extrude the shadow volumes"),
                    timestamp_writes: None,
                });
                pass.set_bind_group(0, &m.bind_group, &[]);
                pass.set_pipeline(&self.ends_pipeline);
                pass.dispatch_workgroups(m.vertices.div_ceil(GROUP).max(1), 1, 1);
                pass.set_pipeline(&self.extrude_pipeline);
                pass.dispatch_workgroups(m.triangles.div_ceil(GROUP).max(1), 1, 1);
            }
            let mut readback = Readback::copy_buffers(
                gpu,
                &mut encoder,
                &[(&self.args, 3 * ARGS_BYTES), (&m.partials, m.partials.size())],
            );
            gpu.queue.submit([encoder.finish()]);
            readback.request();
            // A newer extrusion replaces one still on its way.
            self.pending = Some(readback);
        }
        #[cfg(not(target_arch = "wasm32"))]
        if wait {
            if let Some(mut readback) = self.pending.take() {
                match readback.wait(gpu) {
                    Ok(bytes) => self.counts = counts(&bytes),
                    Err(e) => log::warn!("shadow volumes: reading the counts back: {e}"),
                }
            }
        }
        #[cfg(target_arch = "wasm32")]
        let _ = wait;
        self.poll();
    }

    /// Take the counts if they are back; whether some are still on their way.
    pub fn poll(&mut self) -> bool {
        // Natively wgpu calls back inside a poll; the browser calls back by itself.
        let _ = self.device.poll(wgpu::PollType::Poll);
        let Some(readback) = &self.pending else { return false };
        match readback.try_take() {
            None => return true,
            Some(Ok(bytes)) => self.counts = counts(&bytes),
            Some(Err(e)) => log::warn!("shadow volumes: reading the counts back: {e}"),
        }
        self.pending = None;
        false
    }

    /// Whether it has a scene's meshes ([`GpuVolumes::set_meshes`] took them).
    pub fn holds_scene(&self) -> bool {
        self.meshes.is_some()
    }

    /// The last extrusion's counts that are back (the latest, after a wait).
    pub fn counts(&self) -> Counts {
        self.counts
    }

    /// The volumes' vertices and the room for their indices.
    pub fn memory_bytes(&self) -> u64 {
        self.meshes.as_ref().map_or(0, |m| m.ends.size() + m.indices.size())
    }

    /// Bind the volumes' vertices and indices; false before a scene is set.
    fn bind(&self, pass: &mut wgpu::RenderPass<'_>) -> bool {
        let Some(m) = &self.meshes else { return false };
        pass.set_vertex_buffer(0, m.ends.slice(..));
        pass.set_index_buffer(m.indices.slice(..), wgpu::IndexFormat::Uint32);
        true
    }

    /// The sides, and the caps for z-fail, with the pass's pipeline (the stencil's).
    pub fn draw_volumes(&self, pass: &mut wgpu::RenderPass<'_>, caps: bool) {
        if self.bind(pass) {
            pass.draw_indexed_indirect(&self.args, SIDES);
            if caps {
                pass.draw_indexed_indirect(&self.args, CAPS);
            }
        }
    }

    /// The sides alone ("show volumes"), with the pass's pipeline.
    pub fn draw_sides(&self, pass: &mut wgpu::RenderPass<'_>) {
        if self.bind(pass) {
            pass.draw_indexed_indirect(&self.args, SIDES);
        }
    }

    /// The silhouette edges as lines, with the lesson's bind group set.
    pub fn draw_lines(&self, pass: &mut wgpu::RenderPass<'_>) {
        if self.bind(pass) {
            pass.set_pipeline(&self.silhouette);
            pass.draw_indexed_indirect(&self.args, LINES);
        }
    }
}

/// The read-back bytes: the three draws' arguments, then each workgroup's coverage.
/// (A `Vec<u8>` need not be aligned for u32s: each word is read from its bytes.)
fn counts(bytes: &[u8]) -> Counts {
    let word =
        |i: usize| u32::from_le_bytes([bytes[4 * i], bytes[4 * i + 1], bytes[4 * i + 2], bytes[4 * i + 3]]);
    let args = 3 * ARGS_BYTES as usize;
    let coverage = bytes[args..].chunks_exact(4).map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]));
    Counts { sides: word(0) / 3, caps: word(5) / 3, overdraw: coverage.sum() }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_uniforms_are_the_shaders() {
        crate::gpu::layout::check::<Extrude>(&SHADER.full_source()).unwrap();
    }
}
