//! Shadow volumes: the render part, the GPU side of the lesson (its pipelines, textures
//! and passes); the course part (settings, card, exercises, the registry row) is
//! `mod.rs` beside it.

use super::extrude::GpuVolumes;
use super::*;
use crate::gpu::{
    color_target, scene_depth, scene_targets, Gpu, LineRenderer, LineVertex, Out, PipelineSpec, Recorded,
    ScenePipeline, SceneVertex, COLOR_FORMAT, MASK_FORMAT,
};
use wgpu::util::DeviceExt;

/// How far the volumes start behind the lit surfaces (scene units): about 16 steps
/// of the 24-bit depth buffer at 10 units from the camera, far below a pixel.
const VOLUME_INSET: f32 = 2e-3;

crate::gpu_struct! {
    /// What the lesson's passes read, as the WGSL struct (checked by naga in the tests).
    struct Uniforms {
        clip_from_world: [f32; 16],
        light_position: [f32; 4],
        eye_position: [f32; 4],
        overlay_color: [f32; 4],
    }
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

/// The light, the sphere's segments, the receiver, and whether the caps are in.
type VolumesKey = (Vec3, u32, crate::truth::scene::ReceiverDesc, bool);

/// The volumes extruded on the CPU (WebGL2's path, and any scene too large for the
/// GPU's), for one light.
struct Volumes {
    key: VolumesKey,
    buffer: Option<wgpu::Buffer>,
    sides: u32,
    caps: u32,
    triangles: Vec<[Vec4; 3]>,
    silhouette: Vec<LineVertex>,
    /// The camera the overdraw was summed for.
    overdraw_for: Option<Mat4>,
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
    adjacency: Option<(crate::truth::scene::ReceiverDesc, Vec<Adjacency>)>,
    /// The occluders that are not closed meshes, with their edges' counts.
    open: Vec<(&'static str, crate::truth::silhouette::Topology)>,
    /// The GPU's extrusion, where the device has compute shaders; this scene's
    /// volumes are its where it holds the scene (see [`ShadowVolumes::on_gpu`]).
    on_gpu: Option<GpuVolumes>,
    /// The CPU's volumes, where they are not.
    volumes: Option<Volumes>,
    counts: Counts,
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
    /// The lesson, extruding on the GPU where the device can and is not a CPU's
    /// ([`Gpu::compute`]).
    pub fn new(gpu: &Gpu) -> Self {
        Self::with_path(gpu, true)
    }

    /// The lesson extruding on the CPU whatever the device (the tests compare both).
    pub fn on_cpu(gpu: &Gpu) -> Self {
        Self::with_path(gpu, false)
    }

    /// The GPU's extrusion where it holds this scene (the device has compute shaders
    /// and the scene fits its limits); `None`: the CPU's volumes.
    fn on_gpu(&self) -> Option<&GpuVolumes> {
        self.on_gpu.as_ref().filter(|g| g.holds_scene())
    }

    fn with_path(gpu: &Gpu, compute: bool) -> Self {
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
        let on_gpu = compute
            .then(|| {
                GpuVolumes::new(gpu, || {
                    gpu.pipeline(PipelineSpec {
                        primitive: wgpu::PrimitiveState {
                            topology: wgpu::PrimitiveTopology::LineList,
                            ..Default::default()
                        },
                        ..parts.spec(
                            "volumes: silhouette",
                            "vs_volume",
                            "fs_silhouette",
                            &volume_buffers,
                            scene_depth(false, C::LessEqual),
                            &color_target(None),
                        )
                    })
                })
            })
            .flatten();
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
            open: Vec::new(),
            on_gpu,
            volumes: None,
            counts: Counts::default(),
        }
    }

    /// The scene's edge adjacency, built again when its meshes change (and sent to
    /// the GPU's extrusion, which takes it if it fits).
    fn update_adjacency(&mut self, gpu: &Gpu, frame: &Frame<'_>) {
        if self.adjacency.as_ref().is_some_and(|(r, _)| *r == frame.scene.receiver) {
            return;
        }
        let meshes: Vec<Adjacency> = frame.scene.occluders().map(Adjacency::new).collect();
        self.open = meshes.iter().filter(|a| !a.topology.is_closed()).map(|a| (a.name, a.topology)).collect();
        if let Some(g) = &mut self.on_gpu {
            g.set_meshes(gpu, &meshes);
        }
        self.adjacency = Some((frame.scene.receiver.clone(), meshes));
        self.volumes = None;
    }

    /// The CPU's volumes for the frame's light, and their overdraw for its camera.
    fn update_volumes(&mut self, gpu: &Gpu, frame: &Frame<'_>, zfail: bool, clip_from_world: Mat4) {
        let light = frame.state.common.light;
        let key = (light, frame.state.settings::<Settings>().segments, frame.scene.receiver.clone(), zfail);
        if self.volumes.as_ref().is_none_or(|v| v.key != key) {
            self.volumes = Some(self.extrude_on_cpu(gpu, key, light, zfail));
        }
        let Some(v) = &mut self.volumes else { return };
        // Summed over every volume triangle: once per camera, not every frame.
        if v.overdraw_for != Some(clip_from_world) {
            v.overdraw_for = Some(clip_from_world);
            self.counts.overdraw = v.triangles.iter().map(|t| screen_coverage(clip_from_world, t)).sum();
        }
        self.counts.sides = v.sides;
        self.counts.caps = v.caps;
    }

    fn extrude_on_cpu(&self, gpu: &Gpu, key: VolumesKey, light: Vec3, zfail: bool) -> Volumes {
        let mut triangles = Vec::new();
        let mut silhouette = Vec::new();
        let (mut sides, mut caps) = (0, 0);
        // Every mesh's sides first, then the caps: "show volumes" draws the sides
        // alone, the buffer's first `sides` triangles.
        let mut all_caps = Vec::new();
        let adjacencies = self.adjacency.as_ref().map_or(&[][..], |(_, a)| a);
        for adjacency in adjacencies {
            let volume = shadow_volume(adjacency, light, VOLUME_INSET);
            sides += volume.sides.len() as u32;
            triangles.extend_from_slice(&volume.sides);
            if zfail {
                caps += volume.caps.len() as u32;
                all_caps.extend_from_slice(&volume.caps);
            }
            for &(a, b) in &volume.silhouette {
                let c = Vec3::new(1.0, 0.9, 0.2);
                silhouette.push(LineVertex::new(adjacency.positions[a as usize], c));
                silhouette.push(LineVertex::new(adjacency.positions[b as usize], c));
            }
        }
        triangles.extend(all_caps);
        let flat: Vec<[f32; 4]> = triangles.iter().flat_map(|t| t.map(|p| p.to_array())).collect();
        let buffer = (!flat.is_empty()).then(|| {
            gpu.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("shadow volumes"),
                contents: bytemuck::cast_slice(&flat),
                usage: wgpu::BufferUsages::VERTEX,
            })
        });
        Volumes { key, buffer, sides, caps, triangles, silhouette, overdraw_for: None }
    }
}

impl Lesson for ShadowVolumes {
    /// The extruded volumes' vertices (and, on the GPU, the room for their indices)
    /// and the stencil byte per pixel they count in.
    fn memory_bytes(&self, (w, h): (u32, u32)) -> u64 {
        let volumes = match self.on_gpu() {
            Some(g) => g.memory_bytes(),
            None => self.volumes.as_ref().and_then(|v| v.buffer.as_ref()).map_or(0, wgpu::Buffer::size),
        };
        volumes + u64::from(w) * u64::from(h)
    }

    fn render(&mut self, gpu: &Gpu, frame: &Frame<'_>, out: Out<'_>) -> Recorded {
        // Several passes over its own picture: into a target only (`on_screen` off).
        let Some(target) = out.target() else { return Recorded::Drawn };
        let (state, s) = (frame.state, frame.state.settings::<Settings>());
        let zfail = s.method == Method::ZFail;
        let clip_from_world = state.common.camera.clip_from_world_infinite(target.aspect());
        self.update_adjacency(gpu, frame);
        if let Some(g) = self.on_gpu.as_mut().filter(|g| g.holds_scene()) {
            let light = state.common.light;
            g.update(gpu, light, VOLUME_INSET, zfail, clip_from_world, frame.budget.is_none());
            self.counts = g.counts();
        } else {
            self.update_volumes(gpu, frame, zfail, clip_from_world);
        }
        // The fields, not `self.on_gpu()`: the line renderer is borrowed beside them.
        let on_gpu = self.on_gpu.as_ref().filter(|g| g.holds_scene());
        let volumes = self.volumes.as_ref().filter(|_| on_gpu.is_none());
        let uniforms = Uniforms {
            clip_from_world: clip_from_world.to_cols_array(),
            light_position: state.common.light.extend(1.0).to_array(),
            eye_position: state.common.camera.eye().extend(1.0).to_array(),
            overlay_color: [1.0, 0.85, 0.2, 0.12],
        };
        gpu.queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniforms));
        let (show_volumes, show_stencil) = (s.show_volumes, s.show_stencil);
        if let (true, Some(v)) = (show_volumes, volumes) {
            self.lines.set(gpu, clip_from_world, &v.silhouette);
        }
        let mut encoder = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("shadow-volumes") });
        {
            let mut pass = target.scene_pass(
                &mut encoder,
                tr("ambient, volumes into the stencil, lit", "фон, объёмы в буфер трафарета, свет"),
            );
            pass.set_bind_group(0, &self.bind_group, &[]);
            // Step 1: ambient only, with depth.
            pass.set_pipeline(self.ambient.get(target));
            frame.scene_gpu.draw_all(&mut pass);
            // Step 2: the volumes into the stencil buffer.
            pass.set_pipeline(self.stencil[(!zfail) as usize].get(target));
            if let Some(g) = on_gpu {
                g.draw_volumes(&mut pass, zfail);
            } else if let Some((v, buffer)) = volumes.and_then(|v| Some((v, v.buffer.as_ref()?))) {
                pass.set_vertex_buffer(0, buffer.slice(..));
                pass.draw(0..v.triangles.len() as u32 * 3, 0..1);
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
                pass.set_pipeline(&self.volume_overlay);
                if let Some(g) = on_gpu {
                    g.draw_sides(&mut pass);
                    g.draw_lines(&mut pass);
                } else if let Some(v) = volumes {
                    if let Some(buffer) = &v.buffer {
                        pass.set_vertex_buffer(0, buffer.slice(..));
                        pass.draw(0..v.sides * 3, 0..1);
                    }
                    self.lines.draw(&mut pass);
                }
            }
        }
        gpu.queue.submit([encoder.finish()]);
        Recorded::Drawn
    }

    /// The GPU's counts of a frame already drawn, when they come back.
    fn work(
        &mut self,
        _state: &State,
        _scene: &crate::truth::scene::Scene,
        _budget: web_time::Duration,
    ) -> bool {
        let Some(g) = self.on_gpu.as_mut().filter(|g| g.holds_scene()) else { return false };
        let pending = g.poll();
        self.counts = g.counts();
        pending
    }

    fn status(&self, lang: Lang) -> Vec<String> {
        if self.adjacency.is_none() {
            return Vec::new();
        }
        let c = &self.counts;
        let en = lang == Lang::En;
        let mut lines = vec![if en {
            format!(
                "Cost: {} volume triangles ({} sides, {} caps), covering the screen {:.1}× over (overdraw)",
                c.sides + c.caps,
                c.sides,
                c.caps,
                c.overdraw
            )
        } else {
            format!("Цена: {} треугольников объёмов ({} боковых, {} крышек), экран покрыт {:.1} раза (перерисовка)", c.sides + c.caps, c.sides, c.caps, c.overdraw)
        }];
        for (name, t) in &self.open {
            lines.push(super::not_closed(name, *t).get(lang).to_string());
        }
        lines
    }

    fn timings(&self) -> Vec<(&'static str, f64)> {
        let c = &self.counts;
        vec![("volume_triangles", (c.sides + c.caps) as f64), ("overdraw", c.overdraw as f64)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_uniforms_are_the_shaders() {
        crate::gpu::layout::check::<Uniforms>(&SHADER.full_source()).unwrap();
    }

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
