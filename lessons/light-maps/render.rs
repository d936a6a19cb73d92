//! Light maps: the render part, the GPU side of the lesson (its pipelines, textures
//! and passes); the course part (settings, card, exercises, the registry row) is
//! `mod.rs` beside it.

use super::*;
use crate::gpu::{
    draws, scene_depth, scene_targets, uniform_entry, Gpu, Out, Passes, PipelineSpec, Recorded, SceneGpu,
    ScenePipeline, SceneVertex,
};

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Uniforms {
    clip_from_world: [f32; 16],
    light1: [f32; 4],
    light2: [f32; 4],
    eye_position: [f32; 4],
    plane_point: [f32; 4],
    tangent_u: [f32; 4],
    tangent_v: [f32; 4],
}

struct MapTexture {
    size: u32,
    texture: wgpu::Texture,
    /// Bilinear and nearest.
    bind_groups: [wgpu::BindGroup; 2],
}

pub struct LightMaps {
    uniforms: wgpu::Buffer,
    layout: wgpu::BindGroupLayout,
    samplers: [wgpu::Sampler; 2],
    receiver_pipeline: ScenePipeline,
    occluder_pipeline: ScenePipeline,
    map: Option<MapTexture>,
    bake: Option<Bake>,
    occlusion: Option<(crate::truth::scene::ReceiverDesc, Occlusion)>,
    last_bake_ms: f64,
}

impl LightMaps {
    pub fn new(gpu: &Gpu) -> Self {
        let device = &gpu.device;
        let module = gpu.shader(SHADER);
        let uniforms = gpu.uniform_buffer("light-maps uniforms", std::mem::size_of::<Uniforms>());
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("light-maps"),
            entries: &[
                uniform_entry(0),
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let sampler = |filter| {
            device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some("light map"),
                address_mode_u: wgpu::AddressMode::ClampToEdge,
                address_mode_v: wgpu::AddressMode::ClampToEdge,
                mag_filter: filter,
                min_filter: filter,
                ..Default::default()
            })
        };
        let samplers = [sampler(wgpu::FilterMode::Linear), sampler(wgpu::FilterMode::Nearest)];
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("light-maps"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = |entry: &str| {
            gpu.scene_pipeline(PipelineSpec {
                label: entry,
                layout: &pipeline_layout,
                module: &module,
                vertex: "vs_main",
                buffers: &[Some(SceneVertex::LAYOUT)],
                fragment: Some((entry, &scene_targets())),
                depth: scene_depth(true, wgpu::CompareFunction::Less),
                primitive: Default::default(),
            })
        };
        Self {
            receiver_pipeline: pipeline("fs_receiver"),
            occluder_pipeline: pipeline("fs_occluder"),
            uniforms,
            layout,
            samplers,
            map: None,
            bake: None,
            occlusion: None,
            last_bake_ms: 0.0,
        }
    }

    fn update_map_texture(&mut self, gpu: &Gpu, size: u32) {
        if self.map.as_ref().is_none_or(|m| m.size != size) {
            let texture = gpu.device.create_texture(&wgpu::TextureDescriptor {
                label: Some("light map"),
                size: wgpu::Extent3d { width: size, height: size, depth_or_array_layers: 1 },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: wgpu::TextureFormat::Rgba8Unorm,
                usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                view_formats: &[],
            });
            let view = texture.create_view(&Default::default());
            let bind_groups = [0, 1].map(|k| {
                gpu.textured_bind_group("light-maps", &self.layout, &self.uniforms, &view, &self.samplers[k])
            });
            self.map = Some(MapTexture { size, texture, bind_groups });
        }
    }

    /// Everything a frame needs before its pass, for either path: a step of the
    /// bake and the uniforms.
    fn prepare(&mut self, gpu: &Gpu, frame: &Frame<'_>) -> Settings {
        self.advance_bake(gpu, frame);
        let state = frame.state;
        let s: Settings = state.settings();
        let plane = frame.scene.receiver.plane;
        let (tu, tv) = plane.tangents();
        let uniforms = Uniforms {
            clip_from_world: frame.clip_from_world.to_cols_array(),
            light1: Light { position: state.common.light, on: s.light1_on }.to_uniform(),
            light2: Light { position: s.light2, on: s.light2_on }.to_uniform(),
            eye_position: state.common.camera.eye().extend(1.0).to_array(),
            plane_point: plane.point.extend(1.0).to_array(),
            tangent_u: tu.extend(frame.scene.receiver.size).to_array(),
            tangent_v: tv.extend(0.0).to_array(),
        };
        gpu.queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniforms));
        s
    }

    /// Start a bake when its input changed, advance it within the budget, upload the
    /// rows it finished.
    fn advance_bake(&mut self, gpu: &Gpu, frame: &Frame<'_>) {
        let input = bake_input(frame.state, frame.scene.receiver);
        if self.bake.as_ref().is_none_or(|b| b.input != input) {
            self.bake = Some(Bake::new(input)); // a new change interrupts the old bake
        }
        if self.occlusion.as_ref().is_none_or(|(r, _)| *r != frame.scene.receiver) {
            self.occlusion = Some((frame.scene.receiver, Occlusion::new(frame.scene)));
        }
        let size = frame.state.settings::<Settings>().texels;
        self.update_map_texture(gpu, size);
        let (Some(bake), Some((_, occlusion)), Some(map)) = (&mut self.bake, &self.occlusion, &self.map)
        else {
            return;
        };
        if bake.done() {
            return;
        }
        let rows = bake.step(occlusion, frame.budget);
        if !rows.is_empty() {
            let start = (rows.start * size) as usize;
            let end = (rows.end * size) as usize;
            gpu.queue.write_texture(
                wgpu::TexelCopyTextureInfo {
                    texture: &map.texture,
                    mip_level: 0,
                    origin: wgpu::Origin3d { x: 0, y: rows.start, z: 0 },
                    aspect: wgpu::TextureAspect::All,
                },
                bytemuck::cast_slice(&bake.texels[start..end]),
                wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(size * 4),
                    rows_per_image: Some(rows.len() as u32),
                },
                wgpu::Extent3d { width: size, height: rows.len() as u32, depth_or_array_layers: 1 },
            );
        }
        if bake.done() {
            self.last_bake_ms = bake.elapsed().as_secs_f64() * 1e3;
        }
    }
}

/// The scene pass's draws, into a target or the screen: the receiver with its map
/// (`receiver`), the occluders lit directly (`occluder`).
fn draw_scene(
    pass: &mut wgpu::RenderPass<'_>,
    scene: &SceneGpu,
    bind_group: &wgpu::BindGroup,
    [receiver, occluder]: [&wgpu::RenderPipeline; 2],
) {
    pass.set_bind_group(0, bind_group, &[]);
    scene.bind(pass);
    for mesh in &scene.meshes {
        pass.set_pipeline(if mesh.role == Role::Receiver { receiver } else { occluder });
        pass.draw_indexed(mesh.indices.clone(), 0, 0..1);
    }
}

impl Lesson for LightMaps {
    fn render(&mut self, gpu: &Gpu, frame: &Frame<'_>, out: Out<'_>) -> Recorded {
        let s = self.prepare(gpu, frame);
        let Some(map) = &self.map else { return Recorded::Drawn };
        let bind_group = map.bind_groups[s.filter as usize].clone();
        let [receiver, occluder] =
            [&self.receiver_pipeline, &self.occluder_pipeline].map(|p| p.for_out(gpu, out));
        let scene = frame.scene_gpu.clone();
        let camera = draws(move |pass, _view| draw_scene(pass, &scene, &bind_group, [&receiver, &occluder]));
        Recorded::Passes(Passes::scene(tr("scene with the light map", "сцена с картой освещённости"), camera))
    }

    fn progress(&self) -> Option<f32> {
        self.bake.as_ref().filter(|b| !b.done()).map(Bake::progress)
    }

    fn status(&self, lang: Lang) -> Vec<String> {
        let Some(bake) = &self.bake else { return Vec::new() };
        let n = bake.input.size;
        let mib = bake.bytes() as f64 / (1024.0 * 1024.0);
        let en = lang == Lang::En;
        let mut lines = vec![if en {
            format!("Light map: {n}×{n} texels × 4 bytes = {mib:.2} MiB")
        } else {
            format!("Карта освещения: {n}×{n} текселей × 4 байта = {mib:.2} МиБ")
        }];
        lines.push(if bake.done() {
            if en {
                format!("Baked in {:.0} ms", self.last_bake_ms)
            } else {
                format!("Рассчитана за {:.0} мс", self.last_bake_ms)
            }
        } else if en {
            format!("Baking… {:.0}%", bake.progress() * 100.0)
        } else {
            format!("Расчёт… {:.0}%", bake.progress() * 100.0)
        });
        lines
    }

    fn timings(&self) -> Vec<(&'static str, f64)> {
        vec![("bake_ms", self.last_bake_ms)]
    }
}
