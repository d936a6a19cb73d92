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

use crate::gpu::{
    draws, scene_depth, scene_targets, uniform_entry, Gpu, Out, Passes, PipelineSpec, Recorded, SceneGpu,
    ScenePipeline, SceneVertex,
};
use crate::i18n::{tr, Lang};
use crate::lesson::{Action, Card, Claim, Frame, Lesson, LessonDesc, OverviewEntry, State};
use crate::lesson::{Check, Exercise};
use crate::lights::{light_samples, Light, AREA_RADIUS, LIGHT1_ON, LIGHT2, LIGHT2_ON, LIGHT2_POSITION};
use crate::params::{Spec, DEFAULT_LIGHT};
use crate::scene::Role;
use crate::settings::Settings as _;
use crate::shaders::Shader;
use crate::visibility::Occlusion;
use bake::{Bake, BakeInput};
use glam::Vec3;

crate::choice! {
    /// How the map is sampled: blended between texels, or each texel shown.
    pub enum Filter {
        Bilinear = ("bilinear", tr("bilinear", "билинейная")),
        Nearest = ("nearest", tr("nearest (show the texels)", "ближайший (видны тексели)")),
    }
}

crate::settings! {
    pub struct Settings {
        texels: u32 = 128, "texels", tr("Light-map texels per side", "Текселей карты освещения по стороне"),
            Size { min: 8, max: 1024, texture: true };
        rebake: bool = true, "rebake", tr("Re-bake automatically", "Пересчитывать автоматически"), Bool;
        light1_on: bool = true, "light1-on", LIGHT1_ON, Bool;
        light2_on: bool = false, "light2-on", LIGHT2_ON, Bool;
        light2: Vec3 = LIGHT2, "light2", LIGHT2_POSITION, Point;
        baked_light: Vec3 = DEFAULT_LIGHT, "baked-light", tr("Light 1 as baked", "Источник 1 при расчёте"), Point;
        moved_light: Vec3 = DEFAULT_LIGHT, "moved-light",
            tr("Move the light to (after the bake)", "Переместить источник в (после расчёта)"), Point;
        baked_light2: Vec3 = LIGHT2, "baked-light2", tr("Light 2 as baked", "Источник 2 при расчёте"), Point;
        filter: Filter = Filter::Bilinear, "filter", tr("Filtering", "Фильтрация"), Choice;
        samples: u32 = 1, "samples",
            tr("Area-light samples per texel", "Выборок протяжённого источника на тексель"), Int { min: 1, max: 16 };
        radius: f32 = 0.6, "radius", AREA_RADIUS, Float { min: 0.0, max: 2.0 };
    }
}

pub const SHADER: Shader = Shader { file: "light-maps.wgsl", source: include_str!("light-maps.wgsl") };

const CARD: Card = Card {
    thumbnail: "texels=16&filter=nearest&camera=3.3,4,5.4",
    outcome: tr(
        "Bake the light of every texel of a surface ahead of time, and say what that costs in memory and what it cannot follow.",
        "Заранее рассчитать свет каждого текселя поверхности и сказать, сколько это стоит памяти и за чем оно не успевает.",
    ),
    pros: &[Claim { text: tr("fast at render time", "быстро при рендеринге"), state: "texels=512" }],
    cons: &[
        Claim { text: tr("memory", "память"), state: "texels=1024" },
        Claim { text: tr("static", "статичность"), state: "rebake=0&light=-3,6,2" },
    ],
};

/// What a student does here (see `crate::exercise`).
const EXERCISES: &[Exercise] = &[
    Exercise {
        goal: tr(
            "Move the light without re-baking and see the baked shadows stay behind: agreement below 90%.",
            "Сдвиньте свет без перезапекания и посмотрите, как запечённые тени остаются на месте: совпадение ниже 90%.",
        ),
        hint: tr(
            "Turn re-baking off, then move the light (drag its dot or use the arrows).",
            "Выключите перезапекание, затем сдвиньте свет (тяните его точку или стрелками).",
        ),
        check: Check::Truth(|s, f| !s.settings::<Settings>().rebake && f.agreement < 0.9),
        solution: "rebake=0&moved-light=-3,6,2",
        counter: "rebake=1",
    },
    Exercise {
        goal: tr(
            "Re-baking on, find a small light map that still agrees at least 98.5%: no more than 32 texels a side.",
            "С перезапеканием найдите маленькую карту освещения, которая ещё совпадает не меньше чем на 98,5%: не больше 32 текселей по стороне.",
        ),
        hint: tr(
            "Halve the light map's size until the shadow's edge blurs too much, then go back one step.",
            "Уменьшайте карту вдвое, пока край тени не размоется слишком сильно, затем вернитесь на шаг.",
        ),
        check: Check::Truth(|s, f| s.settings::<Settings>().rebake && s.settings::<Settings>().texels <= 32 && f.agreement >= 0.985),
        solution: "rebake=1&texels=32",
        counter: "rebake=1&texels=16",
    },
    Exercise {
        goal: tr(
            "Predict, then try: double the light map's size (128² to 256²). How much more memory does it take?",
            "Предскажите, затем проверьте: увеличьте сторону карты вдвое (со 128² до 256²). Во сколько раз больше памяти она займёт?",
        ),
        hint: tr(
            "N² texels of 4 bytes: twice the side is four times the texels (64 KiB to 256 KiB).",
            "N² текселей по 4 байта: вдвое большая сторона — вчетверо больше текселей (с 64 КиБ до 256 КиБ).",
        ),
        check: Check::Predict {
            options: &[tr("2×", "в 2 раза"), tr("4×", "в 4 раза"), tr("8×", "в 8 раз")],
            answer: 1,
        },
        solution: "texels=256",
        counter: "texels=128",
    },
];

pub static DESC: LessonDesc = LessonDesc {
    resolution: Some("texels"),
    normalize: follow_lights,
    actions: &[Action { label: tr("Re-bake now", "Пересчитать сейчас"), apply: rebake }],
    bench_res: &[128, 256, 512, 1024],
    shaders: &[SHADER],
    text_en: crate::lesson_text!("en.md"),
    text_ru: crate::lesson_text!("ru.md"),
    card: CARD,
    exercises: EXERCISES,
    overview: Some(OverviewEntry {
        shared: &[
            (
                Spec::size(
                    "lm-texels",
                    tr("Light maps: texels per side", "Карты освещения: текселей по стороне"),
                    [8, 1024, 128],
                    true,
                ),
                "texels",
            ),
            (
                Spec::flag(
                    "lm-rebake",
                    tr("Light maps: re-bake automatically", "Карты освещения: пересчитывать автоматически"),
                    false,
                ),
                "rebake",
            ),
            (
                Spec::point(
                    "lm-baked-light",
                    tr("Light maps: light as baked", "Карты освещения: источник при расчёте"),
                    DEFAULT_LIGHT,
                ),
                "baked-light",
            ),
        ],
        tile: |state| {
            let s = Settings { light2_on: false, ..state.settings() };
            state.set_settings(&s);
        },
    }),
    ..LessonDesc::new(
        "light-maps",
        tr("Light maps", "Карты освещения"),
        || Settings::SPECS,
        |gpu| Box::new(LightMaps::new(gpu)),
    )
};

/// "Re-bake now": the baked lights become the current ones.
fn rebake(state: &mut State) {
    let s: Settings = state.settings();
    state.set_settings(&Settings { baked_light: state.common.light, baked_light2: s.light2, ..s });
}

/// With "re-bake automatically" on, the baked lights follow the lights.
/// `moved-light` (`--set rebake=off --set moved-light=X,Y,Z`) moves the light
/// *after* the bake: the bake keeps the old position, the light takes the new one.
/// Otherwise it just mirrors the light.
fn follow_lights(before: &State, state: &mut State) {
    let mut s: Settings = state.settings();
    let moved_before = before.settings::<Settings>().moved_light;
    if s.moved_light != moved_before && s.moved_light != state.common.light {
        s.baked_light = state.common.light;
        state.common.light = s.moved_light;
    }
    if s.rebake {
        s.baked_light = state.common.light;
        s.baked_light2 = s.light2;
    }
    s.moved_light = state.common.light;
    state.set_settings(&s);
}

/// What the bake of a state uses: the *baked* light positions.
pub fn bake_input(state: &State, receiver: crate::scene::ReceiverDesc) -> BakeInput {
    let s: Settings = state.settings();
    let (n, radius) = (s.samples.max(1), s.radius);
    let light =
        |on: bool, p: Vec3| if on { light_samples(p, &receiver.plane, n, radius) } else { Vec::new() };
    BakeInput {
        receiver,
        lights: vec![light(s.light1_on, s.baked_light), light(s.light2_on, s.baked_light2)],
        size: state.settings::<Settings>().texels,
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
    receiver_pipeline: ScenePipeline,
    occluder_pipeline: ScenePipeline,
    map: Option<MapTexture>,
    bake: Option<Bake>,
    occlusion: Option<(crate::scene::ReceiverDesc, Occlusion)>,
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
