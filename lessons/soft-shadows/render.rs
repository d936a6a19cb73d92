//! Soft shadows: the render part, the GPU side of the lesson (its pipelines, its
//! two map textures and its passes); the course part (settings, card, exercises,
//! the registry row) is `mod.rs` beside it.

use super::*;
use crate::course::lesson::{Frame, Lesson};
use crate::gpu::shadow_map::{
    light_pass, LightTarget, LightView, LightViews, MapTexture, Shape, MAP_DEPTH_FORMAT,
};
use crate::gpu::{
    draws, scene_depth, scene_targets, uniform_entry, Gpu, Out, Passes, PipelineSpec, Recorded,
    ScenePipeline, SceneVertex,
};
use crate::i18n::{Lang, Tr};
use crate::truth::light_frustum::LightFrustum;

/// Depth and depth² along the light's axis. Two 32-bit floats: VSM's variance is a
/// difference of two close numbers, which half floats would round away. Not
/// filterable everywhere, so the shader filters by hand (`textureLoad`).
const MAP_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rg32Float;

crate::gpu_struct! {
    /// The camera and blur passes' uniforms, as the WGSL struct (checked by naga in
    /// the tests).
    struct Uniforms {
        clip_from_world: [f32; 16],
        light_clip_from_world: [f32; 16],
        light_position: [f32; 4],
        eye_position: [f32; 4],
        light_axis: [f32; 4],
        bias: f32,
        slope_bias: f32,
        light_near: f32,
        light_far: f32,
        tan_half_fov: f32,
        map_size: f32,
        light_size: f32,
        pcf_radius: i32,
        search_samples: u32,
        filter_samples: u32,
        blur_radius: i32,
        min_variance: f32,
        bleed: f32,
        esm_c: f32,
        _pad: [f32; 2],
    }
}

struct Map {
    size: u32,
    /// The map (read by the camera pass) and its copy (the first blur's output).
    views: [MapTexture; 2],
    /// The light pass's depth buffer (the blurs borrow it, untouched).
    depth: MapTexture,
    /// Binding each of the two as `map`: [0] reads the map, [1] the copy.
    bind_groups: [wgpu::BindGroup; 2],
}

pub struct SoftShadows {
    uniforms: wgpu::Buffer,
    light_views: LightViews,
    layout: wgpu::BindGroupLayout,
    pipeline_layout: wgpu::PipelineLayout,
    module: wgpu::ShaderModule,
    light_pipeline: wgpu::RenderPipeline,
    /// VSM across, VSM down, ESM across, ESM down; built when first used.
    blur_pipelines: [Option<wgpu::RenderPipeline>; 4],
    /// One camera pipeline per method, built when first used.
    camera_pipelines: [Option<ScenePipeline>; 5],
    map: Option<Map>,
    frustum: Option<LightFrustum>,
    shown: Option<Settings>,
}

impl SoftShadows {
    pub fn new(gpu: &Gpu) -> Self {
        let device = &gpu.device;
        let module = gpu.shader(SHADER);
        let uniforms = gpu.uniform_buffer("soft-shadows uniforms", std::mem::size_of::<Uniforms>());
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("soft-shadows"),
            entries: &[
                uniform_entry(0),
                crate::gpu::texture_entry(
                    1,
                    wgpu::TextureSampleType::Float { filterable: false },
                    wgpu::TextureViewDimension::D2,
                ),
            ],
        });
        let pipeline_layout = gpu.pipeline_layout("soft-shadows", &layout);
        let map_target = [Some(wgpu::ColorTargetState {
            format: MAP_FORMAT,
            blend: None,
            write_mask: wgpu::ColorWrites::ALL,
        })];
        let light_views = LightViews::new(gpu, "soft-shadows light view");
        let light_pipeline = light_views.pipeline(
            gpu,
            "soft-shadows light",
            &module,
            "vs_light",
            Some(("fs_light", &map_target)),
        );
        Self {
            uniforms,
            light_views,
            layout,
            pipeline_layout,
            module,
            light_pipeline,
            blur_pipelines: Default::default(),
            camera_pipelines: Default::default(),
            map: None,
            frustum: None,
            shown: None,
        }
    }

    fn camera_pipeline(&mut self, gpu: &Gpu, method: Method) -> &ScenePipeline {
        let k = method as usize;
        if self.camera_pipelines[k].is_none() {
            let spec = PipelineSpec {
                label: "soft-shadows camera",
                layout: &self.pipeline_layout,
                module: &self.module,
                vertex: "vs_main",
                buffers: &[Some(SceneVertex::LAYOUT)],
                fragment: Some(("fs_main", &scene_targets())),
                depth: scene_depth(true, wgpu::CompareFunction::Less),
                primitive: Default::default(),
            };
            self.camera_pipelines[k] = Some(gpu.specialised_scene_pipeline(spec, &[("METHOD", k as f64)]));
        }
        self.camera_pipelines[k].as_ref().expect("built above")
    }

    fn blur_pipeline(&mut self, gpu: &Gpu, method: Method, down: bool) -> wgpu::RenderPipeline {
        let k = 2 * (method == Method::Esm) as usize + down as usize;
        if self.blur_pipelines[k].is_none() {
            let target = [Some(wgpu::ColorTargetState {
                format: MAP_FORMAT,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })];
            let spec = PipelineSpec {
                label: "soft-shadows blur",
                layout: &self.pipeline_layout,
                module: &self.module,
                vertex: "vs_blur",
                buffers: &[],
                fragment: Some(("fs_blur", &target)),
                // The pass borrows the light pass's depth buffer, untouched.
                depth: wgpu::DepthStencilState {
                    format: MAP_DEPTH_FORMAT,
                    ..scene_depth(false, wgpu::CompareFunction::Always)
                },
                primitive: Default::default(),
            };
            let constants = [("METHOD", method as u32 as f64), ("BLUR_DOWN", if down { 1.0 } else { 0.0 })];
            self.blur_pipelines[k] = Some(gpu.specialised_pipeline(spec, &constants));
        }
        self.blur_pipelines[k].clone().expect("built above")
    }

    /// (Re)create the map and its copy when the size changes.
    fn update_map(&mut self, gpu: &Gpu, size: u32) {
        if self.map.as_ref().is_some_and(|m| m.size == size) {
            return;
        }
        let map = |label| MapTexture::new(gpu, label, MAP_FORMAT, Shape::Single, size);
        let views = [map("soft-shadows map"), map("soft-shadows map copy")];
        let depth = MapTexture::depth_buffer(gpu, "soft-shadows map depth", size);
        let bind_group = |view: &wgpu::TextureView| {
            gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("soft-shadows"),
                layout: &self.layout,
                entries: &[
                    wgpu::BindGroupEntry { binding: 0, resource: self.uniforms.as_entire_binding() },
                    wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(view) },
                ],
            })
        };
        let bind_groups = [bind_group(&views[0].sampled), bind_group(&views[1].sampled)];
        self.map = Some(Map { size, views, depth, bind_groups });
    }
}

impl Map {
    fn bytes(&self) -> u64 {
        self.views.iter().chain([&self.depth]).map(MapTexture::bytes).sum()
    }
}

/// A pass that draws one full-screen triangle into `view` (the blur).
#[allow(clippy::too_many_arguments)]
fn blur_pass(
    encoder: &mut wgpu::CommandEncoder,
    view: &wgpu::TextureView,
    depth: &wgpu::TextureView,
    pipeline: &wgpu::RenderPipeline,
    bind_group: &wgpu::BindGroup,
    out: Out<'_>,
    label: Tr,
) {
    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label.en),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view: depth,
            depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Load, store: wgpu::StoreOp::Discard }),
            stencil_ops: None,
        }),
        timestamp_writes: out.timestamps(label),
        ..Default::default()
    });
    pass.set_pipeline(pipeline);
    pass.set_bind_group(0, bind_group, &[]);
    pass.draw(0..3, 0..1);
}

impl Lesson for SoftShadows {
    /// The map, its blur copy (8 B a texel each) and the light pass's depth (4 B):
    /// size² × 20 bytes.
    fn memory_bytes(&self, _view: (u32, u32)) -> u64 {
        self.map.as_ref().map_or(0, Map::bytes)
    }

    fn render(&mut self, gpu: &Gpu, frame: &Frame<'_>, out: Out<'_>) -> Recorded {
        let state = frame.state;
        let s: Settings = state.settings();
        let light = state.common.light;
        let frustum = LightFrustum::of_scene(frame.scene, light);
        self.frustum = Some(frustum);
        self.shown = Some(s);
        // PCSS of a point light has no penumbra to estimate: drawn hard (status).
        let method = if s.method == Method::Pcss && s.light_size <= 0.0 { Method::Hard } else { s.method };
        let blur = blur_radius(&s);
        let uniforms = Uniforms {
            clip_from_world: frame.clip_from_world.to_cols_array(),
            light_clip_from_world: frustum.light_clip_from_world.to_cols_array(),
            light_position: light.extend(1.0).to_array(),
            eye_position: state.common.camera.eye().extend(1.0).to_array(),
            light_axis: frustum.axis.extend(0.0).to_array(),
            bias: s.bias,
            slope_bias: s.slope,
            light_near: frustum.near,
            light_far: frustum.far,
            tan_half_fov: (frustum.fov_y * 0.5).tan(),
            map_size: s.map_size as f32,
            light_size: s.light_size,
            pcf_radius: s.pcf_radius as i32,
            search_samples: s.search_samples.max(1),
            filter_samples: s.filter_samples.max(1),
            blur_radius: blur as i32,
            min_variance: s.min_variance,
            bleed: s.bleed.min(0.95),
            esm_c: s.esm_c.max(1.0),
            _pad: [0.0; 2],
        };
        gpu.queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniforms));
        self.light_views.write(gpu, &[LightView::of_frustum(&frustum)]);
        self.update_map(gpu, s.map_size);
        let filtered = matches!(method, Method::Vsm | Method::Esm) && blur > 0;
        let blurs =
            filtered.then(|| [self.blur_pipeline(gpu, method, false), self.blur_pipeline(gpu, method, true)]);
        let camera = self.camera_pipeline(gpu, method).for_out(gpu, out);
        let Some(map) = &self.map else { return Recorded::Drawn };

        let mut encoder = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("soft-shadows") });
        {
            let label = tr("light: depth and depth²", "источник: глубина и её квадрат");
            // Nothing drawn is as far as the far plane: depth 1, depth² 1.
            let far = wgpu::Color { r: 1.0, g: 1.0, b: 0.0, a: 1.0 };
            let target = LightTarget {
                depth: &map.depth.layers[0],
                keep_depth: false,
                color: Some((&map.views[0].layers[0], far)),
            };
            let mut pass = light_pass(&mut encoder, target, label, out);
            pass.set_pipeline(&self.light_pipeline);
            self.light_views.bind(&mut pass, 0);
            frame.scene_gpu.draw_all(&mut pass);
        }
        if let Some([across, down]) = &blurs {
            // Across: the map into its copy; down: the copy back into the map.
            blur_pass(
                &mut encoder,
                &map.views[1].layers[0],
                &map.depth.layers[0],
                across,
                &map.bind_groups[0],
                out,
                tr("blur across", "размытие по x"),
            );
            blur_pass(
                &mut encoder,
                &map.views[0].layers[0],
                &map.depth.layers[0],
                down,
                &map.bind_groups[1],
                out,
                tr("blur down", "размытие по y"),
            );
        }
        gpu.queue.submit([encoder.finish()]);

        let bind_group = map.bind_groups[0].clone();
        let scene = frame.scene_gpu.clone();
        let draw = draws(move |pass, _view| {
            pass.set_pipeline(&camera);
            pass.set_bind_group(0, &bind_group, &[]);
            scene.draw_all(pass);
        });
        Recorded::Passes(Passes::scene(tr("camera, filtered lookup", "камера, фильтрованное чтение"), draw))
    }

    fn status(&self, lang: Lang) -> Vec<String> {
        let (Some(s), Some(map)) = (&self.shown, &self.map) else { return Vec::new() };
        let mib = map.bytes() as f64 / (1024.0 * 1024.0);
        let mut lines = vec![match lang {
            Lang::En => {
                format!("Map: {0}×{0} texels of depth and depth², {mib:.1} MiB with its blur copy", map.size)
            }
            Lang::Ru => format!(
                "Карта: {0}×{0} текселей глубины и её квадрата, {mib:.1} МиБ с копией для размытия",
                map.size
            ),
        }];
        if s.method == Method::Pcss && s.light_size <= 0.0 {
            lines.push(
                tr(
                    "A point light has no penumbra: PCSS is drawn as the hard shadow.",
                    "У точечного источника нет полутени: PCSS рисуется как жёсткая тень.",
                )
                .get(lang)
                .to_string(),
            );
        }
        let blur = blur_radius(s);
        if matches!(s.method, Method::Vsm | Method::Esm) && blur < s.blur {
            lines.push(match lang {
                Lang::En => {
                    format!("The blur is capped at a quarter of the map: {blur} texels, not {}.", s.blur)
                }
                Lang::Ru => format!("Размытие ограничено четвертью карты: {blur} текселей, а не {}.", s.blur),
            });
        }
        if self.frustum.is_some_and(|f| f.clipped) {
            lines.push(
                tr(
                    "The light is too close: part of the scene is outside the map and counts as lit.",
                    "Свет слишком близко: часть сцены вне карты и считается освещённой.",
                )
                .get(lang)
                .to_string(),
            );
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
