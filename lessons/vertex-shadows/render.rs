//! Vertex shadows: the render part, the GPU side of the lesson (its pipelines, textures
//! and passes); the course part (settings, card, exercises, the registry row) is
//! `mod.rs` beside it.

use super::*;
use crate::gpu::{
    draws, scene_depth, scene_targets, Gpu, LineRenderer, LineVertex, Out, Passes, PipelineSpec, Recorded,
    SceneGpu, ScenePipeline, SceneVertex,
};
use web_time::Instant;
use wgpu::util::DeviceExt;

crate::gpu_struct! {
    /// What the lesson's passes read, as the WGSL struct (checked by naga in the tests).
    struct Uniforms {
        clip_from_world: [f32; 16],
        light1: [f32; 4],
        light2: [f32; 4],
        eye_position: [f32; 4],
    }
}

/// The lights of a state: position, and whether it is on.
pub fn lights(state: &State) -> [Light; 2] {
    let s: Settings = state.settings();
    [Light { position: state.common.light, on: s.light1_on }, Light { position: s.light2, on: s.light2_on }]
}

/// Per vertex of every mesh, in the scene's order: which of the two lights it sees.
pub fn vertex_visibility(scene: &Scene, occlusion: &Occlusion, lights: &[Light; 2]) -> Vec<[f32; 2]> {
    scene
        .meshes
        .iter()
        .flat_map(|m| m.positions.iter().zip(&m.normals))
        .map(|(p, n)| lights.map(|l| if l.on && occlusion.visible(*p, *n, l.position) { 1.0 } else { 0.0 }))
        .collect()
}

type Key = (ReceiverDesc, [Light; 2]);

pub struct VertexShadows {
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    pipeline: ScenePipeline,
    lines: LineRenderer,
    visibility: Option<wgpu::Buffer>,
    key: Option<Key>,
    /// The BVH depends on the geometry only: rebuilt when the receiver changes, not the light.
    occlusion: Option<(ReceiverDesc, Occlusion)>,
    wire_key: Option<(ReceiverDesc, glam::Mat4)>,
    last_ms: f64,
    vertices: usize,
    triangles: usize,
}

impl VertexShadows {
    pub fn new(gpu: &Gpu) -> Self {
        let module = gpu.shader(SHADER);
        let crate::gpu::UniformBinding { buffer: uniforms, bind_group, pipeline_layout } =
            gpu.uniform_binding("vertex-shadows", std::mem::size_of::<Uniforms>());
        let pipeline = gpu.scene_pipeline(PipelineSpec {
            label: "vertex-shadows",
            layout: &pipeline_layout,
            module: &module,
            vertex: "vs_main",
            buffers: &[
                Some(SceneVertex::LAYOUT),
                Some(wgpu::VertexBufferLayout {
                    array_stride: 8,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &wgpu::vertex_attr_array![3 => Float32x2],
                }),
            ],
            fragment: Some(("fs_main", &scene_targets())),
            depth: scene_depth(true, wgpu::CompareFunction::Less),
            primitive: Default::default(),
        });
        Self {
            uniforms,
            bind_group,
            pipeline,
            lines: LineRenderer::new(gpu),
            visibility: None,
            key: None,
            occlusion: None,
            wire_key: None,
            last_ms: 0.0,
            vertices: 0,
            triangles: 0,
        }
    }

    /// Everything a frame needs before its passes, for either path: the visibility,
    /// the wireframe (returns whether it is shown) and the uniforms.
    fn prepare(&mut self, gpu: &Gpu, frame: &Frame<'_>) -> bool {
        self.update_visibility(gpu, frame);
        let wireframe = frame.state.settings::<Settings>().wireframe;
        if wireframe {
            self.update_wireframe(gpu, frame);
        }
        let [light1, light2] = lights(frame.state);
        let uniforms = Uniforms {
            clip_from_world: frame.clip_from_world.to_cols_array(),
            light1: light1.to_uniform(),
            light2: light2.to_uniform(),
            eye_position: frame.state.common.camera.eye().extend(1.0).to_array(),
        };
        gpu.queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniforms));
        wireframe
    }

    /// Recompute the per-vertex visibility when a light or the geometry changed.
    fn update_visibility(&mut self, gpu: &Gpu, frame: &Frame<'_>) {
        let lights = lights(frame.state);
        let key = (frame.scene.receiver.clone(), lights);
        if self.key.as_ref() == Some(&key) {
            return;
        }
        let start = Instant::now();
        if self.occlusion.as_ref().is_none_or(|(r, _)| *r != frame.scene.receiver) {
            self.occlusion = Some((frame.scene.receiver.clone(), Occlusion::new(frame.scene)));
        }
        let Some((_, occlusion)) = &self.occlusion else { return };
        let visibility = vertex_visibility(frame.scene, occlusion, &lights);
        self.last_ms = start.elapsed().as_secs_f64() * 1e3;
        self.vertices = visibility.len();
        self.triangles = occlusion.triangle_count();
        self.visibility = Some(gpu.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("vertex visibility"),
            contents: bytemuck::cast_slice(&visibility),
            usage: wgpu::BufferUsages::VERTEX,
        }));
        self.key = Some(key);
    }

    /// The receiver's grid lines, lifted a hair off the plane.
    fn update_wireframe(&mut self, gpu: &Gpu, frame: &Frame<'_>) {
        let key = (frame.scene.receiver.clone(), frame.clip_from_world);
        if self.wire_key.as_ref() == Some(&key) {
            return;
        }
        let Some(receiver) = frame.scene.meshes.iter().find(|m| m.role == Role::Receiver) else { return };
        let n = frame.scene.receiver.cells as usize;
        let lift = frame.scene.receiver.plane.normal * 2e-3;
        let color = Vec3::new(0.25, 0.45, 0.9);
        let at = |i: usize, j: usize| receiver.positions[j * (n + 1) + i] + lift;
        let mut lines = Vec::with_capacity((n + 1) * 4);
        for k in 0..=n {
            lines.extend([
                LineVertex::new(at(k, 0), color),
                LineVertex::new(at(k, n), color),
                LineVertex::new(at(0, k), color),
                LineVertex::new(at(n, k), color),
            ]);
        }
        self.lines.set(gpu, frame.clip_from_world, &lines);
        self.wire_key = Some(key);
    }
}

/// The scene pass's draws, into a target or the screen: every mesh, each vertex with
/// its visibility (nothing before the visibility is computed).
fn draw_scene(
    pass: &mut wgpu::RenderPass<'_>,
    pipeline: &wgpu::RenderPipeline,
    bind_group: &wgpu::BindGroup,
    visibility: Option<&wgpu::Buffer>,
    scene: &SceneGpu,
) {
    if let Some(visibility) = visibility {
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, bind_group, &[]);
        pass.set_vertex_buffer(1, visibility.slice(..));
        scene.draw_all(pass);
    }
}

impl Lesson for VertexShadows {
    /// One visibility per receiver vertex and light (f32 each).
    fn memory_bytes(&self, _view: (u32, u32)) -> u64 {
        self.visibility.as_ref().map_or(0, wgpu::Buffer::size)
    }

    fn render(&mut self, gpu: &Gpu, frame: &Frame<'_>, out: Out<'_>) -> Recorded {
        let wireframe = self.prepare(gpu, frame);
        let pipeline = self.pipeline.for_out(gpu, out);
        let bind_group = self.bind_group.clone();
        let visibility = self.visibility.clone();
        let scene = frame.scene_gpu.clone();
        let camera = draws(move |pass, _view| {
            draw_scene(pass, &pipeline, &bind_group, visibility.as_ref(), &scene);
        });
        let wireframe = wireframe.then(|| {
            let (pipeline, lines) = (self.lines.pipeline(gpu, out), self.lines.clone());
            (tr("wireframe", "каркас"), draws(move |pass, _view| lines.draw_with(&pipeline, pass)))
        });
        Recorded::Passes(Passes::scene(tr("scene (Gouraud)", "сцена (Гуро)"), camera).with_overlay(wireframe))
    }

    fn status(&self, lang: Lang) -> Vec<String> {
        vec![match lang {
            Lang::En => format!("Visibility: {} vertices × 2 lights in {:.1} ms (BVH over {} triangles), recomputed only when a light or the receiver changes", self.vertices, self.last_ms, self.triangles),
            Lang::Ru => format!("Видимость: {} вершин × 2 источника за {:.1} мс (BVH по {} треугольникам), пересчёт только при изменении света или приёмника", self.vertices, self.last_ms, self.triangles),
        }]
    }

    fn timings(&self) -> Vec<(&'static str, f64)> {
        vec![("visibility_ms", self.last_ms)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_uniforms_are_the_shaders() {
        crate::gpu::layout::check::<Uniforms>(&SHADER.full_source()).unwrap();
    }
}
