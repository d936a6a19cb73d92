//! What a seventh lesson needs, proven by one: a settings struct, a shader, a type
//! that implements `Lesson`, and a `LessonDesc` row. This one ("unshadowed") lights
//! the scene with no shadows at all, so against the ray-traced truth it must miss
//! every cast shadow and invent none: the machinery (settings table, pipelines,
//! mask, measurement, overview tile) works for a lesson the registry never saw.

mod common;

use common::gpu;
use shadowlab::gpu::{scene_depth, scene_targets, Gpu, PipelineSpec, SceneVertex, Target, UniformBinding};
use shadowlab::i18n::tr;
use shadowlab::lesson::{Frame, Lesson, LessonDesc, OverviewEntry, State};
use shadowlab::measure::measure;
use shadowlab::params::{Kind, ResKnob, Spec, Value};
use shadowlab::settings::Settings as _;
use shadowlab::shaders::Shader;

shadowlab::settings! {
    pub struct Settings {
        brightness: f32 = 1.0, "brightness", tr("Brightness", "Яркость"), Float { min: 0.25, max: 1.0 };
    }
}

const SHADER: Shader = Shader {
    file: "unshadowed.wgsl",
    source: r#"
struct Uniforms { clip_from_world: mat4x4<f32>, light_position: vec4<f32>, eye_position: vec4<f32> };
@group(0) @binding(0) var<uniform> u: Uniforms;

@vertex
fn vs_main(v: SceneVertex) -> SceneVaryings { return scene_varyings(v, u.clip_from_world); }

@fragment
fn fs_main(in: SceneVaryings) -> SceneOut {
    let eye = u.eye_position.xyz;
    let to_light = normalize(u.light_position.xyz - in.world);
    let vis = select(0.0, 1.0, dot(face_normal(in.world, eye), to_light) > 0.0);
    let normal = toward_viewer(normalize(in.normal), in.world, eye);
    return scene_out(lambert(in.albedo, normal, to_light, vis) * u.light_position.w, vis);
}
"#,
};

static DESC: LessonDesc = LessonDesc {
    id: "unshadowed",
    title: tr("No shadows", "Без теней"),
    res: ResKnob {
        label: tr("Unused", "Не используется"), min: 1, max: 1, default: 1, texture_sized: false
    },
    specs: || Settings::SPECS,
    receiver: shadowlab::lesson::default_receiver,
    create: |gpu| Box::new(Unshadowed::new(gpu)),
    normalize: shadowlab::lesson::no_normalize,
    actions: &[],
    bench_res: &[],
    shaders: &[SHADER],
    on_screen: false,
    text_en: "# No shadows",
    text_ru: "# Без теней",
    exercises: &[],
    card: shadowlab::lesson::Card {
        thumbnail: "",
        outcome: tr("Nothing to learn here", "Здесь нечему учиться"),
        pros: &[],
        cons: &[],
    },
    overview: Some(OverviewEntry {
        knob: None,
        shared: &[(
            Spec {
                key: "un-brightness",
                label: tr("b", "b"),
                kind: Kind::Float { min: 0.25, max: 1.0 },
                default: Value::Float(0.5),
            },
            "brightness",
        )],
        tile: |_| {},
    }),
};

struct Unshadowed {
    binding: UniformBinding,
    pipeline: wgpu::RenderPipeline,
}

impl Unshadowed {
    fn new(gpu: &Gpu) -> Self {
        let binding = gpu.uniform_binding("unshadowed", 96);
        let module = gpu.shader(SHADER);
        let pipeline = gpu.pipeline(PipelineSpec {
            label: "unshadowed",
            layout: &binding.pipeline_layout,
            module: &module,
            vertex: "vs_main",
            buffers: &[Some(SceneVertex::LAYOUT)],
            fragment: Some(("fs_main", &scene_targets())),
            depth: scene_depth(true, wgpu::CompareFunction::Less),
            primitive: Default::default(),
        });
        Self { binding, pipeline }
    }
}

impl Lesson for Unshadowed {
    fn render(&mut self, gpu: &Gpu, frame: &Frame<'_>, target: &Target) {
        let s: Settings = frame.state.settings();
        let mut uniforms = frame.clip_from_world.to_cols_array().to_vec();
        uniforms.extend(frame.state.common.light.extend(s.brightness).to_array());
        uniforms.extend(frame.state.common.camera.eye().extend(1.0).to_array());
        gpu.queue.write_buffer(&self.binding.buffer, 0, bytemuck::cast_slice(&uniforms));
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        {
            let mut pass = target.scene_pass(&mut encoder, shadowlab::i18n::tr("scene", "сцена"));
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &self.binding.bind_group, &[]);
            frame.scene_gpu.draw_all(&mut pass);
        }
        gpu.queue.submit([encoder.finish()]);
    }
}

#[test]
fn a_lesson_outside_the_registry_renders_measures_and_tiles() {
    let gpu = gpu();
    let mut state = State::new(&DESC, gpu.max_texture_size());
    assert_eq!(state.apply("brightness", "0.5").unwrap(), None);
    assert!(state.apply("brightness", "7").unwrap().unwrap().contains("out of range"));
    assert_eq!(state.settings::<Settings>().brightness, 1.0);
    assert!(state.apply("shadows", "1").is_err(), "an unknown key is refused");
    assert!(DESC.describe().contains("brightness=1 (0.25..1)"));

    let m = measure(&gpu, state.clone(), 320, 180, None).unwrap();
    common::save("new-lesson", &m);
    let pct = |n: usize| 100.0 * n as f64 / m.stats.covered.max(1) as f64;
    // No shadows drawn: every cast shadow is missed (the demo scene has some on
    // the receiver), and nothing lit is called shadow but a few terminator pixels.
    assert!(m.stats.covered > 320 * 180 / 4, "the scene is drawn");
    assert!(pct(m.stats.missed_shadow) > 2.0, "missed {:.2}%", pct(m.stats.missed_shadow));
    assert!(pct(m.stats.false_shadow) < 0.5, "false shadow {:.2}%", pct(m.stats.false_shadow));
    assert!(m.color.chunks_exact(4).any(|p| p[0] > 100), "not a black image");

    // As an overview tile: the overview's shared key sets the lesson's own setting.
    let mut overview = State::new(&DESC, gpu.max_texture_size());
    overview.common.light = glam::Vec3::new(-3.0, 6.0, 2.0);
    let tile = DESC.tile_state(&overview, gpu.max_texture_size()).unwrap();
    assert_eq!(tile.common.light, overview.common.light);
}
