//! Shadow volumes: the render part, the GPU side of the lesson (its pipelines, textures
//! and passes); the course part (settings, card, exercises, the registry row) is
//! `mod.rs` beside it.

use super::*;
use crate::gpu::{
    color_target, scene_depth, scene_targets, Gpu, LineRenderer, LineVertex, Out, PipelineSpec, Recorded,
    ScenePipeline, SceneVertex, COLOR_FORMAT, MASK_FORMAT,
};
use wgpu::util::DeviceExt;

/// How far the volumes start behind the lit surfaces (scene units): about 16 steps
/// of the 24-bit depth buffer at 10 units from the camera, far below a pixel.
const VOLUME_INSET: f32 = 2e-3;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Uniforms {
    clip_from_world: [f32; 16],
    light_position: [f32; 4],
    eye_position: [f32; 4],
    overlay_color: [f32; 4],
}

/// The fraction of the screen a homogeneous triangle covers, clipped to the view
/// (near plane and the four sides): summed over a volume, its overdraw.
pub fn screen_coverage(clip_from_world: Mat4, tri: &[Vec4; 3]) -> f32 {
    let mut poly: Vec<Vec4> = tri.iter().map(|p| clip_from_world * *p).collect();
    // Keep w > ε (in front of the eye) and −w ≤ x, y ≤ w (on screen).
    let planes = [
        Vec4::new(0.0, 0.0, 0.0, 1.0),
        Vec4::new(1.0, 0.0, 0.0, 1.0),
        Vec4::new(-1.0, 0.0, 0.0, 1.0),
        Vec4::new(0.0, 1.0, 0.0, 1.0),
        Vec4::new(0.0, -1.0, 0.0, 1.0),
    ];
    for (k, plane) in planes.iter().enumerate() {
        let epsilon = if k == 0 { 1e-5 } else { 0.0 };
        poly = crate::truth::clip::clip_polygon(&poly, |p| plane.dot(p) - epsilon);
        if poly.len() < 3 {
            return 0.0;
        }
    }
    let ndc: Vec<glam::Vec2> = poly.iter().map(|p| p.truncate().truncate() / p.w).collect();
    let twice_area: f32 = (0..ndc.len()).map(|i| ndc[i].perp_dot(ndc[(i + 1) % ndc.len()])).sum();
    twice_area.abs() / 2.0 / 4.0 // NDC spans 2 × 2
}

struct Volumes {
    key: (Vec3, u32, crate::truth::scene::ReceiverDesc, bool),
    buffer: Option<wgpu::Buffer>,
    sides: u32,
    caps: u32,
    triangles: Vec<[Vec4; 3]>,
    silhouette: Vec<LineVertex>,
    skipped: Vec<String>,
}

pub struct ShadowVolumes {
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    ambient: ScenePipeline,
    lit: ScenePipeline,
    /// z-fail, z-pass.
    stencil: [ScenePipeline; 2],
    volume_overlay: wgpu::RenderPipeline,
    stencil_overlay: wgpu::RenderPipeline,
    lines: LineRenderer,
    /// Edge adjacency depends on the meshes only, not on the light: built once per scene.
    adjacency: Option<(crate::truth::scene::ReceiverDesc, Vec<Result<Adjacency, String>>)>,
    volumes: Option<Volumes>,
    overdraw: f32,
}

/// What every pipeline of this lesson shares: its layout and its module. No culling:
/// the stencil counts both faces of the volumes.
struct Parts<'a> {
    layout: &'a wgpu::PipelineLayout,
    module: &'a wgpu::ShaderModule,
}

impl<'a> Parts<'a> {
    fn spec(
        &self,
        label: &'a str,
        vertex: &'a str,
        fragment: &'a str,
        buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
        depth: wgpu::DepthStencilState,
        targets: &'a [Option<wgpu::ColorTargetState>],
    ) -> PipelineSpec<'a> {
        PipelineSpec {
            label,
            layout: self.layout,
            module: self.module,
            vertex,
            buffers,
            fragment: Some((fragment, targets)),
            depth,
            primitive: wgpu::PrimitiveState { cull_mode: None, ..Default::default() },
        }
    }
}

impl ShadowVolumes {
    pub fn new(gpu: &Gpu) -> Self {
        let module = gpu.shader(SHADER);
        let crate::gpu::UniformBinding { buffer: uniforms, bind_group, pipeline_layout } =
            gpu.uniform_binding("shadow-volumes", std::mem::size_of::<Uniforms>());
        let volume_layout = wgpu::VertexBufferLayout {
            array_stride: 16,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &wgpu::vertex_attr_array![0 => Float32x4],
        };
        let parts = Parts { layout: &pipeline_layout, module: &module };
        // The scene pass's pipelines (both targets, or the colour alone) and the
        // overlays' (the image only).
        let scene = |label, vs, fs, buffers, depth, targets| {
            gpu.scene_pipeline(parts.spec(label, vs, fs, buffers, depth, targets))
        };
        let pipeline = |label, vs, fs, buffers, depth, targets| {
            gpu.pipeline(parts.spec(label, vs, fs, buffers, depth, targets))
        };
        use wgpu::{CompareFunction as C, StencilOperation as S};
        let face = |compare, depth_fail_op, pass_op| wgpu::StencilFaceState {
            compare,
            fail_op: S::Keep,
            depth_fail_op,
            pass_op,
        };
        let stencil = |front, back| wgpu::StencilState { front, back, read_mask: 0xff, write_mask: 0xff };
        let scene_buffers = [Some(SceneVertex::LAYOUT)];
        let both = scene_targets();
        let ambient = scene(
            "volumes: ambient",
            "vs_scene",
            "fs_ambient",
            &scene_buffers,
            scene_depth(true, C::Less),
            &both,
        );
        let lit_depth = wgpu::DepthStencilState {
            stencil: stencil(face(C::Equal, S::Keep, S::Keep), face(C::Equal, S::Keep, S::Keep)),
            ..scene_depth(false, C::Equal)
        };
        let lit = scene("volumes: lit", "vs_scene", "fs_lit", &scene_buffers, lit_depth, &both);
        // Count into the stencil; no colour.
        let no_color = [
            Some(wgpu::ColorTargetState {
                format: COLOR_FORMAT,
                blend: None,
                write_mask: wgpu::ColorWrites::empty(),
            }),
            Some(wgpu::ColorTargetState {
                format: MASK_FORMAT,
                blend: None,
                write_mask: wgpu::ColorWrites::empty(),
            }),
        ];
        let volume_buffers = [Some(volume_layout.clone())];
        // z-fail: count the volume faces *behind* the visible surface (depth fails):
        // back faces +1, front faces −1. Needs closed volumes (caps).
        let zfail =
            stencil(face(C::Always, S::DecrementWrap, S::Keep), face(C::Always, S::IncrementWrap, S::Keep));
        // z-pass: count the faces *in front* of it: front +1, back −1. Breaks when
        // the camera is inside a volume (its entry face is behind the near plane).
        let zpass =
            stencil(face(C::Always, S::Keep, S::IncrementWrap), face(C::Always, S::Keep, S::DecrementWrap));
        let count = |label, s| {
            scene(
                label,
                "vs_volume",
                "fs_volume",
                &volume_buffers,
                wgpu::DepthStencilState { stencil: s, ..scene_depth(false, C::Less) },
                &no_color,
            )
        };
        let stencil_pipelines = [count("volumes: z-fail", zfail), count("volumes: z-pass", zpass)];
        let translucent = color_target(Some(wgpu::BlendState::ALPHA_BLENDING));
        let volume_overlay = pipeline(
            "volumes: overlay",
            "vs_volume",
            "fs_volume_overlay",
            &volume_buffers,
            scene_depth(false, C::Less),
            &translucent,
        );
        let equal = face(C::Equal, S::Keep, S::Keep);
        let stencil_overlay = pipeline(
            "volumes: stencil map",
            "vs_fullscreen",
            "fs_stencil_color",
            &[],
            wgpu::DepthStencilState { stencil: stencil(equal, equal), ..scene_depth(false, C::Always) },
            &translucent,
        );
        Self {
            uniforms,
            bind_group,
            ambient,
            lit,
            stencil: stencil_pipelines,
            volume_overlay,
            stencil_overlay,
            lines: LineRenderer::new(gpu),
            adjacency: None,
            volumes: None,
            overdraw: 0.0,
        }
    }

    fn update_volumes(&mut self, gpu: &Gpu, frame: &Frame<'_>, zfail: bool) {
        let light = frame.state.common.light;
        let key = (light, frame.state.settings::<Settings>().segments, frame.scene.receiver, zfail);
        if self.volumes.as_ref().is_some_and(|v| v.key == key) {
            return;
        }
        if self.adjacency.as_ref().is_none_or(|(r, _)| *r != frame.scene.receiver) {
            let meshes =
                frame.scene.occluders().map(|m| Adjacency::new(m).map_err(|e| e.to_string())).collect();
            self.adjacency = Some((frame.scene.receiver, meshes));
        }
        let mut triangles = Vec::new();
        let mut silhouette = Vec::new();
        let mut skipped = Vec::new();
        let (mut sides, mut caps) = (0, 0);
        let adjacencies = self.adjacency.as_ref().map_or(&[][..], |(_, a)| a);
        for adjacency in adjacencies {
            let adjacency = match adjacency {
                Ok(a) => a,
                Err(e) => {
                    skipped.push(e.clone());
                    continue;
                }
            };
            let volume = shadow_volume(adjacency, light, VOLUME_INSET);
            sides += volume.sides.len() as u32;
            triangles.extend_from_slice(&volume.sides);
            if zfail {
                caps += volume.caps.len() as u32;
                triangles.extend_from_slice(&volume.caps);
            }
            for (a, b) in adjacency.silhouette(light) {
                let c = Vec3::new(1.0, 0.9, 0.2);
                silhouette.push(LineVertex::new(adjacency.positions[a as usize], c));
                silhouette.push(LineVertex::new(adjacency.positions[b as usize], c));
            }
        }
        let flat: Vec<[f32; 4]> = triangles.iter().flat_map(|t| t.map(|p| p.to_array())).collect();
        let buffer = (!flat.is_empty()).then(|| {
            gpu.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("shadow volumes"),
                contents: bytemuck::cast_slice(&flat),
                usage: wgpu::BufferUsages::VERTEX,
            })
        });
        self.volumes = Some(Volumes { key, buffer, sides, caps, triangles, silhouette, skipped });
    }
}

impl Lesson for ShadowVolumes {
    /// The extruded volumes' vertices and the stencil byte per pixel they count in.
    fn memory_bytes(&self, (w, h): (u32, u32)) -> u64 {
        let volumes = self.volumes.as_ref().and_then(|v| v.buffer.as_ref()).map_or(0, wgpu::Buffer::size);
        volumes + u64::from(w) * u64::from(h)
    }

    fn render(&mut self, gpu: &Gpu, frame: &Frame<'_>, out: Out<'_>) -> Recorded {
        // Several passes over its own picture: into a target only (`on_screen` off).
        let Some(target) = out.target() else { return Recorded::Drawn };
        let (state, s) = (frame.state, frame.state.settings::<Settings>());
        let zfail = s.method == Method::ZFail;
        let clip_from_world = state.common.camera.clip_from_world_infinite(target.aspect());
        self.update_volumes(gpu, frame, zfail);
        let Some(volumes) = &self.volumes else { return Recorded::Drawn };
        self.overdraw = volumes.triangles.iter().map(|t| screen_coverage(clip_from_world, t)).sum();
        let uniforms = Uniforms {
            clip_from_world: clip_from_world.to_cols_array(),
            light_position: state.common.light.extend(1.0).to_array(),
            eye_position: state.common.camera.eye().extend(1.0).to_array(),
            overlay_color: [1.0, 0.85, 0.2, 0.12],
        };
        gpu.queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniforms));
        let (show_volumes, show_stencil) = (s.show_volumes, s.show_stencil);
        if show_volumes {
            self.lines.set(gpu, clip_from_world, &volumes.silhouette);
        }
        let mut encoder = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("shadow-volumes") });
        {
            let mut pass = target.scene_pass(
                &mut encoder,
                tr("ambient, volumes into the stencil, lit", "фон, объёмы в трафарет, свет"),
            );
            pass.set_bind_group(0, &self.bind_group, &[]);
            // Step 1: ambient only, with depth.
            pass.set_pipeline(self.ambient.get(target));
            frame.scene_gpu.draw_all(&mut pass);
            // Step 2: the volumes into the stencil buffer.
            if let Some(buffer) = &volumes.buffer {
                pass.set_pipeline(self.stencil[(!zfail) as usize].get(target));
                pass.set_vertex_buffer(0, buffer.slice(..));
                pass.draw(0..volumes.triangles.len() as u32 * 3, 0..1);
            }
            // Step 3: the lit scene where the count is zero.
            pass.set_pipeline(self.lit.get(target));
            pass.set_stencil_reference(0);
            frame.scene_gpu.draw_all(&mut pass);
        }
        if show_volumes || show_stencil {
            let mut pass = target.overlay_pass(&mut encoder, tr("overlays", "наложения"), false);
            pass.set_bind_group(0, &self.bind_group, &[]);
            if show_stencil {
                pass.set_pipeline(&self.stencil_overlay);
                for (k, count) in [1u32, 2, 3, 4, 255, 254].into_iter().enumerate() {
                    pass.set_stencil_reference(count);
                    pass.draw(3 * k as u32..3 * k as u32 + 3, 0..1);
                }
            }
            if show_volumes {
                if let Some(buffer) = &volumes.buffer {
                    pass.set_pipeline(&self.volume_overlay);
                    pass.set_vertex_buffer(0, buffer.slice(..));
                    pass.draw(0..volumes.sides * 3, 0..1);
                }
                self.lines.draw(&mut pass);
            }
        }
        gpu.queue.submit([encoder.finish()]);
        Recorded::Drawn
    }

    fn status(&self, lang: Lang) -> Vec<String> {
        let Some(v) = &self.volumes else { return Vec::new() };
        let en = lang == Lang::En;
        let mut lines = vec![if en {
            format!(
                "Cost: {} volume triangles ({} sides, {} caps), covering the screen {:.1}× over (overdraw)",
                v.sides + v.caps,
                v.sides,
                v.caps,
                self.overdraw
            )
        } else {
            format!("Цена: {} треугольников объёмов ({} боковых, {} крышек), экран покрыт {:.1} раза (перерисовка)", v.sides + v.caps, v.sides, v.caps, self.overdraw)
        }];
        for skipped in &v.skipped {
            lines.push(if en {
                format!("Skipped (no volume): {skipped}")
            } else {
                format!("Пропущен (нет объёма): {skipped}")
            });
        }
        lines
    }

    fn timings(&self) -> Vec<(&'static str, f64)> {
        let v = self.volumes.as_ref();
        vec![
            ("volume_triangles", v.map_or(0.0, |v| (v.sides + v.caps) as f64)),
            ("overdraw", self.overdraw as f64),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_inside_view_is_inside_the_volume_and_above_the_plane() {
        let camera = inside_view(crate::state::params::DEFAULT_LIGHT).unwrap();
        let eye = camera.eye();
        assert!(eye.y > 0.2);
        // On the ray from the light through the sphere's centre, beyond the sphere.
        let d = (SPHERE_CENTRE - crate::state::params::DEFAULT_LIGHT).normalize();
        let along = (eye - SPHERE_CENTRE).dot(d);
        assert!(along > SPHERE_RADIUS && (eye - SPHERE_CENTRE - d * along).length() < 1e-3);
    }

    #[test]
    fn coverage_of_a_full_screen_triangle() {
        let tri =
            [Vec4::new(-1.0, -1.0, 0.5, 1.0), Vec4::new(3.0, -1.0, 0.5, 1.0), Vec4::new(-1.0, 3.0, 0.5, 1.0)];
        assert!((screen_coverage(Mat4::IDENTITY, &tri) - 1.0).abs() < 1e-5);
        let behind = tri.map(|p| Vec4::new(p.x, p.y, p.z, -1.0));
        assert_eq!(screen_coverage(Mat4::IDENTITY, &behind), 0.0);
    }
}
