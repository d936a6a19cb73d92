//! Shadow maps: the render part, the GPU side of the lesson (its pipelines, textures
//! and passes); the course part (settings, card, exercises, the registry row) is
//! `mod.rs` beside it.

use super::*;
use crate::gpu::shadow_map::{self, light_pass, LightTarget, LightView, LightViews, MapTexture, Shape};
use crate::gpu::{
    draws, scene_depth, scene_targets, Gpu, ImagePipeline, LineRenderer, LineVertex, Out, Passes,
    PipelineSpec, Recorded, ScenePipeline, SceneVertex, COLOR_FORMAT,
};

const PREVIEW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// The inset's picture of the map is at most this many texels a side: the inset is a
/// third of the view's height, and a picture the size of a 2048² map would cost more
/// than the map itself. Up to this size it has the map's own texels.
const PREVIEW_MAX: u32 = 256;

crate::gpu_struct! {
    /// The camera pass's uniforms, as the WGSL struct (checked by naga in the tests).
    struct Uniforms {
        clip_from_world: [f32; 16],
        light_clip_from_world: [f32; 16],
        light_position: [f32; 4],
        eye_position: [f32; 4],
        light_axis: [f32; 4],
        constant_bias: f32,
        slope_bias: f32,
        pcf_size: u32,
        tan_half_fov: f32,
        map_size: f32,
        _pad: [f32; 3],
    }
}

struct ShadowMap {
    map: MapTexture,
    /// With the nearest and with the linear comparison sampler.
    bind_groups: [wgpu::BindGroup; 2],
    /// The light's view as an image (near bright, far dark) for the inset, drawn by
    /// its own pass at `min(size, PREVIEW_MAX)` texels a side, with its own depth.
    preview: MapTexture,
    preview_depth: MapTexture,
    inset_bind_group: wgpu::BindGroup,
}

pub struct ShadowMaps {
    uniforms: wgpu::Buffer,
    layout: wgpu::BindGroupLayout,
    light_views: LightViews,
    nearest: wgpu::Sampler,
    linear: wgpu::Sampler,
    depth_pipeline: wgpu::RenderPipeline,
    depth_preview_pipeline: wgpu::RenderPipeline,
    /// The camera pass without PCF and with it (see [`PCF_OVERRIDE`]).
    main_pipelines: [ScenePipeline; 2],
    inset: ImagePipeline,
    lines: LineRenderer,
    map: Option<ShadowMap>,
    frustum: Option<LightFrustum>,
}

impl ShadowMaps {
    pub fn new(gpu: &Gpu) -> Self {
        let device = &gpu.device;
        let module = gpu.shader(SHADER);
        let uniforms = gpu.uniform_buffer("shadow-maps uniforms", std::mem::size_of::<Uniforms>());

        // The light passes see only the light's view: the map they write cannot be
        // bound too.
        let light_views = LightViews::new(gpu, "shadow-maps light view");
        let layout = shadow_map::camera_layout(device, "shadow-maps", Shape::Single);
        let nearest = shadow_map::compare_sampler(device, "nearest compare", wgpu::FilterMode::Nearest);
        let linear = shadow_map::compare_sampler(device, "linear compare", wgpu::FilterMode::Linear);
        let depth_pipeline = light_views.pipeline(gpu, "shadow depth", &module, "vs_depth", None);
        let preview_target = [Some(wgpu::ColorTargetState {
            format: PREVIEW_FORMAT,
            blend: None,
            write_mask: wgpu::ColorWrites::ALL,
        })];
        let depth_preview_pipeline = light_views.pipeline(
            gpu,
            "shadow depth + preview",
            &module,
            "vs_depth_preview",
            Some(("fs_depth_preview", &preview_target)),
        );
        let main_layout = gpu.pipeline_layout("shadow-maps", &layout);
        let camera_spec = PipelineSpec {
            label: "shadow-maps camera",
            layout: &main_layout,
            module: &module,
            vertex: "vs_main",
            buffers: &[Some(SceneVertex::LAYOUT)],
            fragment: Some(("fs_main", &scene_targets())),
            depth: scene_depth(true, wgpu::CompareFunction::Less),
            primitive: Default::default(),
        };
        let main_pipelines =
            [false, true].map(|pcf| gpu.specialised_scene_pipeline(camera_spec.clone(), &pcf_constant(pcf)));
        // The inset is drawn in the overlay pass, which has the target's depth.
        let inset = ImagePipeline::new(
            gpu,
            COLOR_FORMAT,
            Some(scene_depth(false, wgpu::CompareFunction::Always)),
            false,
        );
        Self {
            uniforms,
            layout,
            light_views,
            depth_preview_pipeline,
            nearest,
            linear,
            depth_pipeline,
            main_pipelines,
            inset,
            lines: LineRenderer::new(gpu),
            map: None,
            frustum: None,
        }
    }

    /// (Re)create the map when its size changes.
    fn update_map(&mut self, gpu: &Gpu, size: u32) {
        if self.map.as_ref().is_some_and(|m| m.map.holds(Shape::Single, size)) {
            return;
        }
        let map = MapTexture::depth(gpu, "shadow map", Shape::Single, size);
        let preview_size = size.min(PREVIEW_MAX);
        let preview = MapTexture::new(gpu, "shadow map preview", PREVIEW_FORMAT, Shape::Single, preview_size);
        let preview_depth = MapTexture::depth_buffer(gpu, "shadow map preview depth", preview_size);
        let bind_group = |sampler: &wgpu::Sampler| {
            gpu.textured_bind_group("shadow-maps", &self.layout, &self.uniforms, &map.sampled, sampler)
        };
        let bind_groups = [bind_group(&self.nearest), bind_group(&self.linear)];
        let inset_bind_group = self.inset.bind_group(gpu, &preview.sampled);
        self.map = Some(ShadowMap { map, bind_groups, preview, preview_depth, inset_bind_group });
    }
}

/// The frustum's edges as a yellow wireframe, plus a line from the light to its aim.
fn frustum_lines(frustum: &LightFrustum, light: Vec3) -> Vec<LineVertex> {
    let corners = frustum.corners();
    let color = Vec3::new(1.0, 0.85, 0.2);
    let mut lines: Vec<LineVertex> = LightFrustum::EDGES
        .iter()
        .flat_map(|&(a, b)| [LineVertex::new(corners[a], color), LineVertex::new(corners[b], color)])
        .collect();
    for c in &corners[..4] {
        lines.push(LineVertex::new(light, color * 0.6));
        lines.push(LineVertex::new(*c, color * 0.6));
    }
    lines
}

impl ShadowMaps {
    /// The scene from the light: step 1, depth only into the map (`picture: false`),
    /// or the inset's picture of it, an image with its own small depth buffer.
    fn light_pass(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        map: &ShadowMap,
        frame: &Frame<'_>,
        out: Out<'_>,
        picture: bool,
    ) {
        let (label, target, pipeline) = if picture {
            let label = tr("inset picture", "картинка врезки");
            let background = wgpu::Color { r: 0.05, g: 0.05, b: 0.05, a: 1.0 };
            let target = LightTarget {
                depth: &map.preview_depth.sampled,
                keep_depth: false,
                color: Some((&map.preview.sampled, background)),
            };
            (label, target, &self.depth_preview_pipeline)
        } else {
            (tr("shadow map", "карта теней"), LightTarget::depth(&map.map.layers[0]), &self.depth_pipeline)
        };
        let mut pass = light_pass(encoder, target, label, out);
        pass.set_pipeline(pipeline);
        self.light_views.bind(&mut pass, 0);
        frame.scene_gpu.draw_all(&mut pass);
    }

    /// Everything a frame needs before its camera pass, for either path: the
    /// uniforms, the frustum's lines, the map at the state's size.
    fn prepare(&mut self, gpu: &Gpu, frame: &Frame<'_>) -> Settings {
        let state = frame.state;
        let s: Settings = state.settings();
        let light = state.common.light;
        let frustum = LightFrustum::of_scene(frame.scene, light);
        self.frustum = Some(frustum);
        let uniforms = Uniforms {
            clip_from_world: frame.clip_from_world.to_cols_array(),
            light_clip_from_world: frustum.light_clip_from_world.to_cols_array(),
            light_position: light.extend(1.0).to_array(),
            eye_position: state.common.camera.eye().extend(1.0).to_array(),
            light_axis: frustum.axis.extend(0.0).to_array(),
            constant_bias: s.bias,
            slope_bias: s.slope,
            pcf_size: s.pcf.max(1),
            tan_half_fov: (frustum.fov_y * 0.5).tan(),
            map_size: s.map_size as f32,
            _pad: [0.0; 3],
        };
        gpu.queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniforms));
        self.light_views.write(gpu, &[LightView::of_frustum(&frustum)]);
        if s.frustum {
            self.lines.set(gpu, frame.clip_from_world, &frustum_lines(&frustum, light));
        }
        self.update_map(gpu, s.map_size);
        s
    }
}

/// The light's map in the view's top right corner: 0.3 of its shorter side.
const INSET_SHARE: f32 = 0.3;

/// The value of [`PCF_OVERRIDE`] for a pipeline with PCF or without.
fn pcf_constant(pcf: bool) -> [(&'static str, f64); 1] {
    [(PCF_OVERRIDE, if pcf { 1.0 } else { 0.0 })]
}

impl Lesson for ShadowMaps {
    /// The depth map: size² texels of 4 bytes (`Depth32Float`).
    fn memory_bytes(&self, _view: (u32, u32)) -> u64 {
        self.map.as_ref().map_or(0, |m| m.map.bytes())
    }

    /// Step 1 into the map (and the inset's picture of it) submitted; step 2, the
    /// camera pass that compares against the map, and the overlays as draws.
    fn render(&mut self, gpu: &Gpu, frame: &Frame<'_>, out: Out<'_>) -> Recorded {
        let s = self.prepare(gpu, frame);
        let Some(map) = &self.map else { return Recorded::Drawn };
        let mut encoder =
            gpu.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("shadow-maps") });
        self.light_pass(&mut encoder, map, frame, out, false);
        if s.inset {
            self.light_pass(&mut encoder, map, frame, out, true);
        }
        gpu.queue.submit([encoder.finish()]);

        let pipeline = self.main_pipelines[(s.filter == Filter::Pcf) as usize].for_out(gpu, out);
        // The hardware 2×2 filter reads through the linear comparison sampler.
        let bind_group = map.bind_groups[(s.filter == Filter::Hardware) as usize].clone();
        let scene = frame.scene_gpu.clone();
        let camera = draws(move |pass, _view| {
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &bind_group, &[]);
            scene.draw_all(pass);
        });
        let inset = s.inset.then(|| (self.inset.for_out(gpu, out), map.inset_bind_group.clone()));
        let lines = s.frustum.then(|| (self.lines.pipeline(gpu, out), self.lines.clone()));
        let overlay = (s.frustum || s.inset).then(|| {
            let overlay = draws(move |pass, view| {
                if let Some((pipeline, lines)) = &lines {
                    lines.draw_with(pipeline, pass);
                }
                if let Some((pipeline, image)) = &inset {
                    let [x, y, side, _] = crate::gpu::inset_viewport(view, INSET_SHARE);
                    pass.set_viewport(x, y, side, side, 0.0, 1.0);
                    ImagePipeline::draw_with(pipeline, pass, image);
                }
            });
            (tr("overlays", "наложения"), overlay)
        });
        let label = tr("camera, map lookup", "камера, чтение карты");
        Recorded::Passes(Passes::scene(label, camera).with_overlay(overlay))
    }

    fn status(&self, lang: Lang) -> Vec<String> {
        let mut lines = Vec::new();
        if let Some(map) = &self.map {
            let mib = map.map.bytes() as f64 / (1024.0 * 1024.0);
            // The inset's picture: an RGBA8 image and its depth, 4 + 4 bytes a texel.
            let kib = (map.preview.bytes() + map.preview_depth.bytes()) as f64 / 1024.0;
            lines.push(match lang {
                Lang::En => {
                    format!(
                        "Map: {0}×{0} depth texels, {mib:.1} MiB (+ {kib:.0} KiB for the inset)",
                        map.map.size
                    )
                }
                Lang::Ru => {
                    format!(
                        "Карта: {0}×{0} текселей глубины, {mib:.1} МиБ (+ {kib:.0} КиБ на врезку)",
                        map.map.size
                    )
                }
            });
        }
        if let Some(f) = &self.frustum {
            lines.push(match lang {
                Lang::En => format!(
                    "Light frustum: {:.0}° wide, near {:.2}, far {:.2}",
                    f.fov_y.to_degrees(),
                    f.near,
                    f.far
                ),
                Lang::Ru => format!(
                    "Пирамида света: {:.0}°, ближняя {:.2}, дальняя {:.2}",
                    f.fov_y.to_degrees(),
                    f.near,
                    f.far
                ),
            });
            if f.clipped {
                lines.push(match lang {
                    Lang::En => format!("The light is too close: part of the scene is outside the one {MAX_FOV_DEGREES}° map and counts as lit."),
                    Lang::Ru => format!("Свет слишком близко: часть сцены вне карты {MAX_FOV_DEGREES}° и считается освещённой."),
                });
            }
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

    #[test]
    fn the_shader_declares_the_pcf_override_the_pipelines_set() {
        let line = format!("override {PCF_OVERRIDE}: bool = false;");
        assert!(SHADER.source.contains(&line), "shadow-maps.wgsl lacks `{line}`");
    }
}
