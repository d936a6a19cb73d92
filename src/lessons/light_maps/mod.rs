//! # Light maps
//!
//! What the learner should see: the receiver's lighting baked into a texture,
//! texel by texel, with ray-cast shadows from every light; drawing it is one
//! texture read. Three things to feel: memory (N² × 4 bytes, shown), texel density
//! (lower N: blocky or blurry shadows; "nearest" shows the texels), and that it is
//! static: turn off "re-bake automatically", move the light, and the baked shadow
//! stays where it was until "Re-bake now". A big bake runs progressively over
//! frames with a progress bar (no threads on the web) and restarts on any change.

pub mod bake;

use crate::gpu::{scene_depth, PipelineSpec, scene_targets, uniform_entry, Gpu, SceneVertex, Target};
use crate::i18n::{tr, Lang};
use crate::lesson::{Action, Frame, Lesson, LessonDesc, State};
use crate::lessons::projected_shadows::light_samples;
use crate::params::{Kind, ResKnob, Spec, Value};
use crate::scene::Role;
use crate::visibility::Occlusion;
use bake::{Bake, BakeInput};
use glam::Vec3;

pub const FILTERS: &[(&str, crate::i18n::Tr)] = &[("bilinear", tr("bilinear", "билинейная")), ("nearest", tr("nearest (show the texels)", "ближайший (видны тексели)"))];

const LIGHT2: Vec3 = Vec3::new(-4.0, 6.0, -1.5);

pub static DESC: LessonDesc = LessonDesc {
    id: "light-maps",
    title: tr("Light maps", "Карты освещения"),
    res: ResKnob { label: tr("Light-map texels per side", "Текселей карты освещения по стороне"), min: 8, max: 1024, default: 128, texture_sized: true },
    specs: &[
        Spec { key: "rebake", label: tr("Re-bake automatically", "Пересчитывать автоматически"), kind: Kind::Bool, default: Value::Bool(true) },
        Spec { key: "light1-on", label: tr("Light 1 on", "Источник 1 включён"), kind: Kind::Bool, default: Value::Bool(true) },
        Spec { key: "light2-on", label: tr("Light 2 on", "Источник 2 включён"), kind: Kind::Bool, default: Value::Bool(false) },
        Spec { key: "light2", label: tr("Light 2 position", "Положение источника 2"), kind: Kind::Point, default: Value::Point(LIGHT2) },
        Spec { key: "baked-light", label: tr("Light 1 as baked", "Источник 1 при расчёте"), kind: Kind::Point, default: Value::Point(crate::params::DEFAULT_LIGHT) },
        Spec { key: "moved-light", label: tr("Move the light to (after the bake)", "Переместить источник в (после расчёта)"), kind: Kind::Point, default: Value::Point(crate::params::DEFAULT_LIGHT) },
        Spec { key: "baked-light2", label: tr("Light 2 as baked", "Источник 2 при расчёте"), kind: Kind::Point, default: Value::Point(LIGHT2) },
        Spec { key: "filter", label: tr("Filtering", "Фильтрация"), kind: Kind::Choice(FILTERS), default: Value::Choice(0) },
        Spec { key: "samples", label: tr("Area-light samples per texel", "Выборок протяжённого источника на тексель"), kind: Kind::Int { min: 1, max: 16 }, default: Value::Int(1) },
        Spec { key: "radius", label: tr("Area-light radius", "Радиус протяжённого источника"), kind: Kind::Float { min: 0.0, max: 2.0 }, default: Value::Float(0.6) },
    ],
    receiver: crate::lesson::default_receiver,
    create: |gpu| Box::new(LightMaps::new(gpu)),
    normalize: follow_lights,
    actions: &[Action { label: tr("Re-bake now", "Пересчитать сейчас"), apply: rebake }],
    bench_res: &[128, 256, 512, 1024],
    text_en: include_str!("../../../lessons/en/light-maps.md"),
    text_ru: include_str!("../../../lessons/ru/light-maps.md"),
};

/// "Re-bake now": the baked lights become the current ones.
fn rebake(state: &mut State) {
    let (l1, l2) = (crate::params::format_vec3(state.common.light), crate::params::format_vec3(state.point("light2")));
    // Both are current, valid light positions, so these cannot fail.
    let _ = state.apply("baked-light", &l1);
    let _ = state.apply("baked-light2", &l2);
}

/// With "re-bake automatically" on, the baked lights follow the lights.
/// `moved-light` (the issue's `--set rebake=off --set moved-light=X,Y,Z`) moves the
/// light *after* the bake: the bake keeps the old position, the light takes the
/// new one. Otherwise it just mirrors the light.
fn follow_lights(state: &mut State, changed: &str) {
    let specs = state.desc().specs;
    let find = |key: &str| specs.iter().position(|s| s.key == key).expect("light-maps specs");
    let moved = state.point("moved-light");
    if changed == "moved-light" && moved != state.common.light {
        state.values[find("baked-light")] = Value::Point(state.common.light);
        state.common.light = moved;
    }
    if state.flag("rebake") {
        state.values[find("baked-light")] = Value::Point(state.common.light);
        state.values[find("baked-light2")] = state.values[find("light2")];
    }
    state.values[find("moved-light")] = Value::Point(state.common.light);
}

/// What the bake of a state uses: the *baked* light positions.
pub fn bake_input(state: &State, receiver: crate::scene::ReceiverDesc) -> BakeInput {
    let (n, radius) = (state.int("samples").max(1) as u32, state.float("radius"));
    let light = |on: bool, p: Vec3| if on { light_samples(p, &receiver.plane, n, radius) } else { Vec::new() };
    BakeInput {
        receiver,
        lights: vec![light(state.flag("light1-on"), state.point("baked-light")), light(state.flag("light2-on"), state.point("baked-light2"))],
        size: state.common.res,
    }
}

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
    receiver_pipeline: wgpu::RenderPipeline,
    occluder_pipeline: wgpu::RenderPipeline,
    map: Option<MapTexture>,
    bake: Option<Bake>,
    occlusion: Option<(crate::scene::ReceiverDesc, Occlusion)>,
    last_bake_ms: f64,
}

impl LightMaps {
    pub fn new(gpu: &Gpu) -> Self {
        let device = &gpu.device;
        let module = gpu.shader("light-maps");
        let uniforms = gpu.uniform_buffer("light-maps uniforms", std::mem::size_of::<Uniforms>());
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("light-maps"),
            entries: &[
                uniform_entry(0),
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture { sample_type: wgpu::TextureSampleType::Float { filterable: true }, view_dimension: wgpu::TextureViewDimension::D2, multisampled: false },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry { binding: 2, visibility: wgpu::ShaderStages::FRAGMENT, ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering), count: None },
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
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor { label: Some("light-maps"), bind_group_layouts: &[Some(&layout)], immediate_size: 0 });
        let pipeline = |entry: &str| {
            gpu.pipeline(PipelineSpec { label: entry, layout: &pipeline_layout, module: &module, vertex: "vs_main", buffers: &[Some(SceneVertex::LAYOUT)], fragment: Some((entry, &scene_targets())), depth: scene_depth(true, wgpu::CompareFunction::Less), primitive: Default::default() })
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

    fn map_texture(&mut self, gpu: &Gpu, size: u32) -> &MapTexture {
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
                gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("light-maps"),
                    layout: &self.layout,
                    entries: &[
                        wgpu::BindGroupEntry { binding: 0, resource: self.uniforms.as_entire_binding() },
                        wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(&view) },
                        wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::Sampler(&self.samplers[k]) },
                    ],
                })
            });
            self.map = Some(MapTexture { size, texture, bind_groups });
        }
        self.map.as_ref().expect("created above")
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
        let size = frame.state.common.res;
        self.map_texture(gpu, size);
        let (bake, (_, occlusion), map) = (self.bake.as_mut().expect("set above"), self.occlusion.as_ref().expect("set above"), self.map.as_ref().expect("set above"));
        if bake.done() {
            return;
        }
        let rows = bake.step(occlusion, frame.budget);
        if !rows.is_empty() {
            let start = (rows.start * size) as usize;
            let end = (rows.end * size) as usize;
            gpu.queue.write_texture(
                wgpu::TexelCopyTextureInfo { texture: &map.texture, mip_level: 0, origin: wgpu::Origin3d { x: 0, y: rows.start, z: 0 }, aspect: wgpu::TextureAspect::All },
                bytemuck::cast_slice(&bake.texels[start..end]),
                wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(size * 4), rows_per_image: Some(rows.len() as u32) },
                wgpu::Extent3d { width: size, height: rows.len() as u32, depth_or_array_layers: 1 },
            );
        }
        if bake.done() {
            self.last_bake_ms = bake.elapsed().as_secs_f64() * 1e3;
        }
    }
}

impl Lesson for LightMaps {
    fn render(&mut self, gpu: &Gpu, frame: &Frame<'_>, target: &Target) {
        self.advance_bake(gpu, frame);
        let s = frame.state;
        let plane = frame.scene.receiver.plane;
        let (tu, tv) = plane.tangents();
        let uniforms = Uniforms {
            clip_from_world: frame.clip_from_world.to_cols_array(),
            light1: s.common.light.extend(s.flag("light1-on") as u32 as f32).to_array(),
            light2: s.point("light2").extend(s.flag("light2-on") as u32 as f32).to_array(),
            eye_position: s.common.camera.eye().extend(1.0).to_array(),
            plane_point: plane.point.extend(1.0).to_array(),
            tangent_u: tu.extend(frame.scene.receiver.size).to_array(),
            tangent_v: tv.extend(0.0).to_array(),
        };
        gpu.queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniforms));
        let map = self.map.as_ref().expect("created by advance_bake");
        let bind_group = &map.bind_groups[(s.choice("filter") == "nearest") as usize];
        let mut encoder = gpu.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("light-maps") });
        {
            let mut pass = target.scene_pass(&mut encoder, "light-maps");
            pass.set_bind_group(0, bind_group, &[]);
            frame.scene_gpu.bind(&mut pass);
            for mesh in &frame.scene_gpu.meshes {
                pass.set_pipeline(if mesh.role == Role::Receiver { &self.receiver_pipeline } else { &self.occluder_pipeline });
                pass.draw_indexed(mesh.indices.clone(), 0, 0..1);
            }
        }
        gpu.queue.submit([encoder.finish()]);
    }

    fn progress(&self) -> Option<f32> {
        self.bake.as_ref().filter(|b| !b.done()).map(Bake::progress)
    }

    fn status(&self, lang: Lang) -> Vec<String> {
        let Some(bake) = &self.bake else { return Vec::new() };
        let n = bake.input.size;
        let mib = bake.bytes() as f64 / (1024.0 * 1024.0);
        let en = lang == Lang::En;
        let mut lines = vec![if en { format!("Light map: {n}×{n} texels × 4 bytes = {mib:.2} MiB") } else { format!("Карта освещения: {n}×{n} текселей × 4 байта = {mib:.2} МиБ") }];
        lines.push(if bake.done() {
            if en { format!("Baked in {:.0} ms", self.last_bake_ms) } else { format!("Рассчитана за {:.0} мс", self.last_bake_ms) }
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
