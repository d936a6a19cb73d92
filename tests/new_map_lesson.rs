//! What a new shadow-map lesson needs, proven by one outside the registry ("one
//! map"): its WGSL (a `vs_depth` over the prelude's `LightView`, a camera pass), a
//! uniform struct declared once (`gpu_struct!`, checked against the WGSL by naga),
//! and a `Lesson` that asks the shared module (`shadowlab::gpu::shadow_map`) for
//! the rest: the map texture, the light's view, the light pass, the camera pass's
//! layout and comparison sampler, and the frustum (`truth::light_frustum`). No
//! pipeline, pass or texture code of its own: the point-light lesson will be the
//! next such user, with cube maps (`Shape::Cube`).
//!
//! In the course, such a lesson is its folder (`lessons/<id>/`: `mod.rs`,
//! `render.rs`, `<id>.wgsl`, `en.md`, `ru.md`, `thumbnail.png`) plus one line in
//! the registry (`src/course/lessons.rs`), a row in `lessons/figures.tsv` for each
//! figure its texts quote, `tests/<id>.rs` and its golden image
//! (`docs/ARCHITECTURE.md`, "Adding a lesson").

mod common;

use common::gpu;
use shadowlab::course::lesson::{Frame, Lesson, LessonDesc, State};
use shadowlab::course::measure::measure;
use shadowlab::gpu::shaders::Shader;
use shadowlab::gpu::shadow_map::{self, light_pass, LightTarget, LightView, LightViews, MapTexture, Shape};
use shadowlab::gpu::{
    draws, scene_depth, scene_targets, Gpu, Out, Passes, PipelineSpec, Recorded, ScenePipeline, SceneVertex,
};
use shadowlab::i18n::tr;
use shadowlab::state::settings::Settings as _;
use shadowlab::truth::light_frustum::LightFrustum;

shadowlab::settings! {
    pub struct Settings {
        bias: f32 = 0.02, "bias", tr("Bias", "Смещение"), Float { min: 0.0, max: 0.2 };
    }
}

const SHADER: Shader = Shader {
    file: "one-map.wgsl",
    source: r#"
struct Uniforms {
    clip_from_world: mat4x4<f32>,
    light_clip_from_world: mat4x4<f32>,
    light_position: vec4<f32>,
    eye_position: vec4<f32>,
    bias: f32,
    _pad0: f32,
    _pad1: f32,
    _pad2: f32,
};
@group(0) @binding(0) var<uniform> u: Uniforms;
@group(0) @binding(1) var map: texture_depth_2d;
@group(0) @binding(2) var map_sampler: sampler_comparison;
@group(0) @binding(3) var<uniform> light_view: LightView;

@vertex
fn vs_depth(v: SceneVertex) -> @builtin(position) vec4<f32> {
    return light_view.clip_from_world * vec4<f32>(v.position, 1.0);
}

@vertex
fn vs_main(v: SceneVertex) -> SceneVaryings { return scene_varyings(v, u.clip_from_world); }

@fragment
fn fs_main(in: SceneVaryings) -> SceneOut {
    let eye = u.eye_position.xyz;
    let to_light = normalize(u.light_position.xyz - in.world);
    let face = face_normal(in.world, eye);
    // Off the surface along its normal and toward the light, against acne.
    let p = in.world + (face + to_light) * u.bias;
    let clip = u.light_clip_from_world * vec4<f32>(p, 1.0);
    let ndc = clip.xyz / clip.w;
    let uv = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5);
    let lit = textureSampleCompareLevel(map, map_sampler, uv, ndc.z);
    let vis = select(0.0, lit, dot(face, to_light) > 0.0);
    let normal = toward_viewer(normalize(in.normal), in.world, eye);
    return scene_out(lambert(in.albedo, normal, to_light, vis), vis);
}
"#,
};

shadowlab::gpu_struct! {
    struct Uniforms {
        clip_from_world: [f32; 16],
        light_clip_from_world: [f32; 16],
        light_position: [f32; 4],
        eye_position: [f32; 4],
        bias: f32,
        _pad: [f32; 3],
    }
}

const MAP_SIZE: u32 = 1024;

static DESC: LessonDesc = LessonDesc {
    shaders: &[SHADER],
    text_en: "# One map",
    text_ru: "# Одна карта",
    ..LessonDesc::new(
        "one-map",
        tr("One map", "Одна карта"),
        || Settings::SPECS,
        |gpu| Box::new(OneMap::new(gpu)),
    )
};

struct OneMap {
    uniforms: wgpu::Buffer,
    layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    light_views: LightViews,
    depth: wgpu::RenderPipeline,
    camera: ScenePipeline,
    map: Option<(MapTexture, wgpu::BindGroup)>,
}

impl OneMap {
    fn new(gpu: &Gpu) -> Self {
        let module = gpu.shader(SHADER);
        let uniforms = gpu.uniform_buffer("one-map", std::mem::size_of::<Uniforms>());
        let layout = shadow_map::camera_layout(&gpu.device, "one-map", Shape::Single);
        let sampler = shadow_map::compare_sampler(&gpu.device, "one-map", wgpu::FilterMode::Nearest);
        let light_views = LightViews::new(gpu, "one-map light view");
        let depth = light_views.pipeline(gpu, "one-map depth", &module, "vs_depth", None);
        let pipeline_layout = gpu.pipeline_layout("one-map", &layout);
        let camera = gpu.scene_pipeline(PipelineSpec {
            label: "one-map camera",
            layout: &pipeline_layout,
            module: &module,
            vertex: "vs_main",
            buffers: &[Some(SceneVertex::LAYOUT)],
            fragment: Some(("fs_main", &scene_targets())),
            depth: scene_depth(true, wgpu::CompareFunction::Less),
            primitive: Default::default(),
        });
        Self { uniforms, layout, sampler, light_views, depth, camera, map: None }
    }
}

impl Lesson for OneMap {
    fn render(&mut self, gpu: &Gpu, frame: &Frame<'_>, out: Out<'_>) -> Recorded {
        let s: Settings = frame.state.settings();
        let light = frame.state.common.light;
        let frustum = LightFrustum::of_scene(frame.scene, light);
        let uniforms = Uniforms {
            clip_from_world: frame.clip_from_world.to_cols_array(),
            light_clip_from_world: frustum.light_clip_from_world.to_cols_array(),
            light_position: light.extend(1.0).to_array(),
            eye_position: frame.state.common.camera.eye().extend(1.0).to_array(),
            bias: s.bias,
            _pad: [0.0; 3],
        };
        gpu.queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniforms));
        self.light_views.write(gpu, &[LightView::of_frustum(&frustum)]);
        if self.map.as_ref().is_none_or(|(map, _)| !map.holds(Shape::Single, MAP_SIZE)) {
            let map = MapTexture::depth(gpu, "one-map", Shape::Single, MAP_SIZE);
            let bind_group =
                gpu.textured_bind_group("one-map", &self.layout, &self.uniforms, &map.sampled, &self.sampler);
            self.map = Some((map, bind_group));
        }
        let Some((map, bind_group)) = &self.map else { return Recorded::Drawn };
        // Step 1: the scene from the light into the map.
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        {
            let mut pass =
                light_pass(&mut encoder, LightTarget::depth(&map.layers[0]), tr("map", "карта"), out);
            pass.set_pipeline(&self.depth);
            self.light_views.bind(&mut pass, 0);
            frame.scene_gpu.draw_all(&mut pass);
        }
        gpu.queue.submit([encoder.finish()]);
        // Step 2: the camera pass, as draws the stage places.
        let (pipeline, bind_group) = (self.camera.for_out(gpu, out), bind_group.clone());
        let scene = frame.scene_gpu.clone();
        Recorded::Passes(Passes::scene(
            tr("camera, map lookup", "камера, чтение карты"),
            draws(move |pass, _view| {
                pass.set_pipeline(&pipeline);
                pass.set_bind_group(0, &bind_group, &[]);
                scene.draw_all(pass);
            }),
        ))
    }

    fn memory_bytes(&self, _view: (u32, u32)) -> u64 {
        self.map.as_ref().map_or(0, |(map, _)| map.bytes())
    }
}

#[test]
fn its_uniforms_are_its_shaders() {
    shadowlab::gpu::layout::check::<Uniforms>(&SHADER.full_source()).unwrap();
}

/// The one map against the ray tracer in the default view: the shadow-maps
/// lesson's own default (1024², a slope-scaled bias, 2×2 filter) agrees on 99.91%
/// at 640×360; this plainer map (one nearest comparison, a fixed offset) must agree
/// on at least 99% too (measured 99.86% on lavapipe: 0.06% false shadow, 0.08%
/// missed, at the stairs of its edges), and must draw the shadows at all: the
/// unshadowed lesson of tests/new_lesson.rs misses more than 2% of the view.
#[test]
fn a_map_lesson_built_on_the_shared_module_agrees_with_the_truth() {
    let gpu = gpu();
    let state = State::new(&DESC, gpu.max_texture_size());
    let m = measure(&gpu, state, 640, 360, None).unwrap();
    common::save("new-map-lesson", &m);
    let pct = |n: usize| 100.0 * n as f64 / m.stats.covered.max(1) as f64;
    eprintln!(
        "one map: agreement {:.4}, false shadow {:.3}%, missed {:.3}%",
        m.stats.agreement(),
        pct(m.stats.false_shadow),
        pct(m.stats.missed_shadow)
    );
    assert!(m.stats.covered > 640 * 360 / 4, "the scene is drawn");
    assert!(m.mask.chunks_exact(4).any(|p| p[3] > 0 && p[0] < 8), "some pixels are in shadow");
    assert!(m.stats.agreement() >= 0.99, "{:.4}", m.stats.agreement());
}
