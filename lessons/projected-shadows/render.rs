//! Projected shadows: the render part, the GPU side of the lesson (its pipelines, textures
//! and passes); the course part (settings, card, exercises, the registry row) is
//! `mod.rs` beside it.

use super::*;
use crate::gpu::{
    color_target, mask_target, scene_depth, scene_targets, Gpu, Out, PipelineSpec, Recorded, ScenePipeline,
    SceneVertex,
};
use wgpu::util::DeviceExt;

/// Shadow polygons float this far above the receiver (world units): enough to win
/// the depth test against it, far below a pixel.
const LIFT: f32 = 2e-3;
/// Stencil value of the receiver's pixels; light sample k tags a pixel 254 − k.
const RECEIVER_TAG: u32 = 255;

crate::gpu_struct! {
    /// What the lesson's passes read, as the WGSL struct (checked by naga in the tests).
    struct Uniforms {
        clip_from_world: [f32; 16],
        light_position: [f32; 4],
        eye_position: [f32; 4],
        sample_alpha: f32,
        sample_weight: f32,
        _pad: [f32; 2],
    }
}

/// The flattened occluders for one state, on the CPU.
#[derive(Clone, Debug, Default)]
pub struct ShadowGeometry {
    /// Triangle corners on the plane, all samples one after the other.
    pub vertices: Vec<[f32; 3]>,
    /// Vertex range of each light sample.
    pub samples: Vec<std::ops::Range<u32>>,
    /// Occluder triangles wholly or partly cut away (above the light or below the plane).
    pub clipped: usize,
    pub light_inside: Option<&'static str>,
}

/// Project every occluder triangle for every light sample.
pub fn shadow_geometry(scene: &Scene, formula: Formula, lights: &[Vec3]) -> ShadowGeometry {
    let plane = scene.receiver.plane;
    let mut g = ShadowGeometry { light_inside: light_inside(scene, lights[0]), ..Default::default() };
    for &light in lights {
        let start = g.vertices.len() as u32;
        for mesh in scene.occluders() {
            for tri in mesh.triangles() {
                let poly = if formula == Formula::Slide {
                    tri.to_vec()
                } else {
                    clip_to_shadow_slab(tri, &plane, light, LIFT)
                };
                if poly.len() != 3 || poly != tri {
                    g.clipped += 1;
                }
                let Some(flat): Option<Vec<Vec3>> =
                    poly.iter().map(|p| project(formula, *p, light, &plane)).collect()
                else {
                    continue;
                };
                for k in 1..flat.len().saturating_sub(1) {
                    for p in [flat[0], flat[k], flat[k + 1]] {
                        g.vertices.push((p + plane.normal * LIFT).to_array());
                    }
                }
            }
        }
        g.samples.push(start..g.vertices.len() as u32);
    }
    g
}

/// The occluder the light is inside, if any (odd number of crossings on a ray).
fn light_inside(scene: &Scene, light: Vec3) -> Option<&'static str> {
    scene.occluders().find_map(|mesh| {
        let dir = Vec3::new(1.0, 0.123, 0.457);
        let hits = mesh
            .triangles()
            .filter(|t| crate::truth::raycast::intersect_triangle(light, dir, t, 0.0).is_some())
            .count();
        (hits % 2 == 1).then_some(mesh.name)
    })
}

/// What the shadow geometry depends on: light, plane normal, samples, radius, formula.
type GeometryKey = (Vec3, Vec3, u32, u32, Formula);

pub struct ProjectedShadows {
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    scene_pipeline: ScenePipeline,
    /// Redraws the scene's stencil marks (before the mask pass).
    stencil_pipeline: wgpu::RenderPipeline,
    /// Indexed by (clip, blend-once): onto the image, onto the mask.
    shadow_color: [[wgpu::RenderPipeline; 2]; 2],
    shadow_mask: [[wgpu::RenderPipeline; 2]; 2],
    geometry: ShadowGeometry,
    buffer: Option<wgpu::Buffer>,
    key: Option<GeometryKey>,
    formula: Formula,
    tilted: bool,
}

fn stencil(compare: wgpu::CompareFunction, pass_op: wgpu::StencilOperation) -> wgpu::StencilState {
    let face = wgpu::StencilFaceState {
        compare,
        fail_op: wgpu::StencilOperation::Keep,
        depth_fail_op: wgpu::StencilOperation::Keep,
        pass_op,
    };
    wgpu::StencilState { front: face, back: face, read_mask: 0xff, write_mask: 0xff }
}

/// The stencil test of the shadow pass, per fix. With "blend once", sample k writes
/// its tag 254 − k and passes only where the value is greater than its tag: the
/// receiver (255) or pixels that earlier samples tagged, never its own twice.
fn shadow_stencil(clip: bool, once: bool) -> wgpu::StencilState {
    use wgpu::{CompareFunction as C, StencilOperation as S};
    match (clip, once) {
        (true, true) => stencil(C::Less, S::Replace),
        (true, false) => stencil(C::Equal, S::Keep), // reference: the receiver's tag
        (false, true) => stencil(C::NotEqual, S::Replace),
        (false, false) => stencil(C::Always, S::Keep),
    }
}

impl ProjectedShadows {
    pub fn new(gpu: &Gpu) -> Self {
        let module = gpu.shader(SHADER);
        let crate::gpu::UniformBinding { buffer: uniforms, bind_group, pipeline_layout } =
            gpu.uniform_binding("projected-shadows", std::mem::size_of::<Uniforms>());

        // The scene from `vs_scene`/`fs_scene`, with the targets each use adds.
        let scene_spec = |label, depth| PipelineSpec {
            label,
            layout: &pipeline_layout,
            module: &module,
            vertex: "vs_scene",
            buffers: &[Some(SceneVertex::LAYOUT)],
            fragment: None,
            depth,
            primitive: Default::default(),
        };
        let mark = stencil(wgpu::CompareFunction::Always, wgpu::StencilOperation::Replace);
        let both = scene_targets();
        let scene_pipeline = gpu.scene_pipeline(PipelineSpec {
            fragment: Some(("fs_scene", &both)),
            ..scene_spec(
                "projected scene",
                wgpu::DepthStencilState {
                    stencil: mark.clone(),
                    ..scene_depth(true, wgpu::CompareFunction::Less)
                },
            )
        });
        // The same marks again over the finished depth buffer: visible fragments pass.
        let marks_only = mask_target(None, wgpu::ColorWrites::empty());
        let stencil_pipeline = gpu.pipeline(PipelineSpec {
            fragment: Some(("fs_scene", &marks_only)),
            ..scene_spec(
                "projected stencil marks",
                wgpu::DepthStencilState {
                    stencil: mark,
                    ..scene_depth(false, wgpu::CompareFunction::LessEqual)
                },
            )
        });

        // Image: black over what is there, alpha kept. Mask: visibility minus 1/N, alpha 1.
        let color_blend = wgpu::BlendState {
            color: wgpu::BlendComponent::OVER,
            alpha: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::Zero,
                dst_factor: wgpu::BlendFactor::One,
                operation: wgpu::BlendOperation::Add,
            },
        };
        let mask_blend = wgpu::BlendState {
            color: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::One,
                dst_factor: wgpu::BlendFactor::One,
                operation: wgpu::BlendOperation::ReverseSubtract,
            },
            alpha: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::One,
                dst_factor: wgpu::BlendFactor::One,
                operation: wgpu::BlendOperation::Max,
            },
        };
        let color_targets = color_target(Some(color_blend));
        let mask_targets = mask_target(Some(mask_blend), wgpu::ColorWrites::RED | wgpu::ColorWrites::ALPHA);
        let shadow = |clip: bool, once: bool, entry: &str, targets: &[Option<wgpu::ColorTargetState>]| {
            let mut depth = scene_depth(false, wgpu::CompareFunction::LessEqual);
            depth.stencil = shadow_stencil(clip, once);
            gpu.pipeline(PipelineSpec {
                label: "projected shadow",
                layout: &pipeline_layout,
                module: &module,
                vertex: "vs_shadow",
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: 12,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &wgpu::vertex_attr_array![0 => Float32x3],
                })],
                fragment: Some((entry, targets)),
                depth,
                primitive: Default::default(),
            })
        };
        let variants = |entry: &str, targets: &[Option<wgpu::ColorTargetState>]| {
            [false, true].map(|clip| [false, true].map(|once| shadow(clip, once, entry, targets)))
        };
        let shadow_color = variants("fs_shadow_color", &color_targets);
        let shadow_mask = variants("fs_shadow_mask", &mask_targets);
        Self {
            uniforms,
            bind_group,
            scene_pipeline,
            stencil_pipeline,
            shadow_color,
            shadow_mask,
            geometry: ShadowGeometry::default(),
            buffer: None,
            key: None,
            formula: Formula::General,
            tilted: false,
        }
    }

    fn update_geometry(&mut self, gpu: &Gpu, frame: &Frame<'_>, s: &Settings) {
        let state = frame.state;
        let key = (state.common.light, state.common.plane_normal, s.samples, s.radius.to_bits(), s.formula);
        if self.key == Some(key) {
            return;
        }
        self.formula = s.formula;
        self.tilted = state.common.plane_normal.y < 1.0 - 1e-6;
        let lights = light_samples(state.common.light, &frame.scene.receiver.plane, s.samples, s.radius);
        self.geometry = shadow_geometry(frame.scene, self.formula, &lights);
        self.buffer = (!self.geometry.vertices.is_empty()).then(|| {
            gpu.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("projected shadows"),
                contents: bytemuck::cast_slice(&self.geometry.vertices),
                usage: wgpu::BufferUsages::VERTEX,
            })
        });
        self.key = Some(key);
    }
}

impl Lesson for ProjectedShadows {
    /// The flattened triangles (every light sample's) and the stencil byte per
    /// pixel its fixes count in.
    fn memory_bytes(&self, (w, h): (u32, u32)) -> u64 {
        self.buffer.as_ref().map_or(0, wgpu::Buffer::size) + u64::from(w) * u64::from(h)
    }

    fn render(&mut self, gpu: &Gpu, frame: &Frame<'_>, out: Out<'_>) -> Recorded {
        // Several passes over its own picture: into a target only (`on_screen` off).
        let Some(target) = out.target() else { return Recorded::Drawn };
        let (state, s) = (frame.state, frame.state.settings::<Settings>());
        self.update_geometry(gpu, frame, &s);
        let n = self.geometry.samples.len().max(1) as f32;
        let opacity = s.opacity.clamp(0.0, 1.0);
        let uniforms = Uniforms {
            clip_from_world: frame.clip_from_world.to_cols_array(),
            light_position: state.common.light.extend(1.0).to_array(),
            eye_position: state.common.camera.eye().extend(1.0).to_array(),
            // N samples that all cover a pixel darken it by `opacity` in all.
            sample_alpha: 1.0 - (1.0 - opacity).powf(1.0 / n),
            sample_weight: 1.0 / n,
            _pad: [0.0; 2],
        };
        gpu.queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniforms));
        let (clip, once) = (s.clip, s.blend_once);

        let mut encoder = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("projected-shadows") });
        // The receiver's visible pixels get the tag 255; occluders in front reset theirs to 0.
        let mark_scene = |pass: &mut wgpu::RenderPass<'_>| {
            frame.scene_gpu.bind(pass);
            for role in [Role::Receiver, Role::Occluder] {
                pass.set_stencil_reference(if role == Role::Receiver { RECEIVER_TAG } else { 0 });
                for mesh in frame.scene_gpu.meshes.iter().filter(|m| m.role == role) {
                    pass.draw_indexed(mesh.indices.clone(), 0, 0..1);
                }
            }
        };
        // Each light sample's flattened occluders, with its stencil reference.
        let draw_shadows =
            |pass: &mut wgpu::RenderPass<'_>, pipeline: &wgpu::RenderPipeline, buffer: &wgpu::Buffer| {
                pass.set_pipeline(pipeline);
                pass.set_bind_group(0, &self.bind_group, &[]);
                pass.set_vertex_buffer(0, buffer.slice(..));
                for (k, range) in self.geometry.samples.iter().enumerate() {
                    let tag = RECEIVER_TAG - 1 - k as u32;
                    pass.set_stencil_reference(if clip && !once { RECEIVER_TAG } else { tag });
                    pass.draw(range.clone(), 0..1);
                }
            };
        {
            // Step 1: the lit scene, marking the receiver in the stencil buffer.
            let mut pass =
                target.scene_pass(&mut encoder, tr("scene, receiver marked", "сцена, пометка приёмника"));
            pass.set_pipeline(self.scene_pipeline.get(target));
            pass.set_bind_group(0, &self.bind_group, &[]);
            mark_scene(&mut pass);
        }
        if let Some(buffer) = &self.buffer {
            // Step 2: the flattened occluders darken the image where the stencil allows.
            {
                let mut pass = target.overlay_pass(
                    &mut encoder,
                    tr("shadows on the image", "тени на изображении"),
                    false,
                );
                draw_shadows(&mut pass, &self.shadow_color[clip as usize][once as usize], buffer);
            }
            // The same again for the mask, from the same stencil marks (where the
            // target has a mask: the view has none).
            if let Some(mut pass) =
                target.mask_pass(&mut encoder, tr("shadows on the mask", "тени в маске"), true)
            {
                pass.set_pipeline(&self.stencil_pipeline);
                pass.set_bind_group(0, &self.bind_group, &[]);
                mark_scene(&mut pass);
                draw_shadows(&mut pass, &self.shadow_mask[clip as usize][once as usize], buffer);
            }
        }
        gpu.queue.submit([encoder.finish()]);
        Recorded::Drawn
    }

    fn status(&self, lang: Lang) -> Vec<String> {
        let formula = match self.formula {
            Formula::Xz => "V = A − L,  W = V·(h1 + h2)/h2,  B = L + W",
            Formula::Origin => "B = L + (A − L)·t,  t = −(N·L) / (N·(A − L))",
            Formula::Slide => "W = (A − L)·(N·A)/|N|,  B = L + W",
            Formula::General => "B = L + (A − L)·(N·(C − L)) / (N·(A − L))",
            Formula::Matrix => "B = M·A,  M = (P·L)·I − L·P^T",
        };
        let en = lang == Lang::En;
        let mut lines = vec![format!("{} {formula}", if en { "In use:" } else { "Используется:" })];
        let triangles = self.geometry.vertices.len() / 3;
        lines.push(if en {
            format!("{triangles} shadow triangles for {} light sample(s); {} occluder triangles cut at the light's height or the plane", self.geometry.samples.len(), self.geometry.clipped)
        } else {
            format!("{triangles} теневых треугольников на {} выборок света; {} треугольников обрезано по высоте света или по плоскости", self.geometry.samples.len(), self.geometry.clipped)
        });
        if self.formula == Formula::Xz && self.tilted {
            lines.push(if en { "Formula 1 assumes the receiver is the plane XZ; it is tilted, so the shadow lands on XZ instead.".into() } else { "Формула 1 считает приёмник плоскостью XZ; он наклонён, и тень ложится на XZ, а не на него.".into() });
        }
        if self.formula == Formula::Slide {
            lines.push(if en {
                "The slide's formula 2 is wrong: its points are not even on the plane (see the errata)."
                    .into()
            } else {
                "Формула 2 со слайда ошибочна: её точки даже не лежат на плоскости (см. опечатки).".into()
            });
        }
        if let Some(name) = self.geometry.light_inside {
            lines.push(if en {
                format!("The light is inside the {name}: it lights nothing outside it.")
            } else {
                format!("Источник внутри объекта «{name}»: снаружи он ничего не освещает.")
            });
        }
        lines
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
