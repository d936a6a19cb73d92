//! What a new lesson needs, proven by one: a settings struct, a shader, a type
//! that implements `Lesson` (one render path), and a `LessonDesc` row that writes
//! only what differs from the defaults. This one ("unshadowed") lights
//! the scene with no shadows at all, so against the ray-traced truth it must miss
//! every cast shadow and invent none: the machinery (settings table, pipelines,
//! mask, measurement, overview tile, the screen's pass) works for a lesson the
//! registry never saw. A lesson with a shadow map: `tests/new_map_lesson.rs`.

mod common;

use common::gpu;
use shadowlab::course::lesson::{Frame, Lesson, LessonDesc, OverviewEntry, State};
use shadowlab::course::measure::measure;
use shadowlab::course::stage::Stage;
use shadowlab::gpu::shaders::Shader;
use shadowlab::gpu::{
    draws, scene_depth, scene_targets, Gpu, Out, Passes, PipelineSpec, Recorded, ScenePipeline, SceneVertex,
    UniformBinding,
};
use shadowlab::i18n::tr;
use shadowlab::state::params::{Kind, Spec, Value};
use shadowlab::state::settings::Settings as _;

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

/// Only what differs from a row's defaults: the settings, the shader, the tile.
static DESC: LessonDesc = LessonDesc {
    shaders: &[SHADER],
    text_en: "# No shadows",
    text_ru: "# Без теней",
    overview: Some(OverviewEntry {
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
        variants: &[],
    }),
    ..LessonDesc::new(
        "unshadowed",
        tr("No shadows", "Без теней"),
        || Settings::SPECS,
        |gpu| Box::new(Unshadowed::new(gpu)),
    )
};

struct Unshadowed {
    binding: UniformBinding,
    pipeline: ScenePipeline,
}

impl Unshadowed {
    fn new(gpu: &Gpu) -> Self {
        let binding = gpu.uniform_binding("unshadowed", 96);
        let module = gpu.shader(SHADER);
        let pipeline = gpu.scene_pipeline(PipelineSpec {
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

/// The lesson's one render path: uniforms, then its camera pass's draws, which the
/// stage places into a target or the screen's pass.
impl Lesson for Unshadowed {
    fn render(&mut self, gpu: &Gpu, frame: &Frame<'_>, out: Out<'_>) -> Recorded {
        let s: Settings = frame.state.settings();
        let mut uniforms = frame.clip_from_world.to_cols_array().to_vec();
        uniforms.extend(frame.state.common.light.extend(s.brightness).to_array());
        uniforms.extend(frame.state.common.camera.eye().extend(1.0).to_array());
        gpu.queue.write_buffer(&self.binding.buffer, 0, bytemuck::cast_slice(&uniforms));
        let (pipeline, bind_group) = (self.pipeline.for_out(gpu, out), self.binding.bind_group.clone());
        let scene = frame.scene_gpu.clone();
        Recorded::Passes(Passes::scene(
            tr("scene", "сцена"),
            draws(move |pass, _view| {
                pass.set_pipeline(&pipeline);
                pass.set_bind_group(0, &bind_group, &[]);
                scene.draw_all(pass);
            }),
        ))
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

/// The lesson wrote one render path, and the stage places it on the screen too:
/// the view inside the screen's pass is the target's picture (the same draws,
/// shaders and rasterisation into another pass), to the bar of tests/screen.rs:
/// no pixel more than one level off, at most 0.1% off at all (measured: one pixel,
/// one level, where the view's origin moves a rounding).
#[test]
fn the_lesson_draws_on_the_screen_without_code_of_its_own() {
    use common::screen::{screen_picture, screen_size, target_picture, AT};
    let gpu = gpu();
    let (w, h) = (160, 100);
    assert!(DESC.on_screen, "a row's default");
    let mut stage = Stage::with_state(&gpu, State::new(&DESC, gpu.max_texture_size()));
    let expected = target_picture(&gpu, &mut stage, (w, h));
    let screen = screen_picture(&gpu, &mut stage, wgpu::TextureFormat::Bgra8Unorm, (w, h));
    let width = screen_size((w, h)).0;
    let offs: Vec<u8> = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| {
            let i = (((y + AT.1) * width + x + AT.0) * 4) as usize;
            let j = ((y * w + x) * 4) as usize;
            screen[i..i + 4].iter().zip(&expected[j..j + 4]).map(|(a, b)| a.abs_diff(*b)).max().unwrap()
        })
        .filter(|&d| d > 0)
        .collect();
    assert!(expected.chunks_exact(4).any(|p| p[0] > 100), "not a black image");
    let worst = offs.iter().copied().max().unwrap_or(0);
    assert!(worst <= 1, "a pixel of the screen's view {worst} levels off the target's");
    assert!(offs.len() <= (w * h / 1000) as usize, "{} pixels differ", offs.len());
}
