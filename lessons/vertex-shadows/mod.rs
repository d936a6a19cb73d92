//! # Vertex shadows
//!
//! What the learner should see: shadows that exist only at vertices. Each vertex
//! asks every light whether it can see it (a ray through a BVH, on the CPU, when a
//! light or the geometry changes, not every frame); its colour comes from the
//! lighting model with those answers, and the triangle is filled by Gouraud
//! interpolation. On a coarse receiver the shadow smears across whole cells or
//! vanishes between vertices; refine the grid (the resolution knob) and it
//! sharpens. Two lights, each with its own switch: where one is blocked and the
//! other not, the surface is half lit.

use crate::gpu::{
    draws, scene_depth, scene_targets, Gpu, LineRenderer, LineVertex, Out, Passes, PipelineSpec, Recorded,
    SceneGpu, ScenePipeline, SceneVertex,
};
use crate::i18n::{tr, Lang};
use crate::lesson::{Card, Claim, Frame, Lesson, LessonDesc, OverviewEntry, State};
use crate::lesson::{Check, Exercise};
use crate::lights::{Light, LIGHT1_ON, LIGHT2, LIGHT2_ON, LIGHT2_POSITION};
use crate::params::Spec;
use crate::scene::{ReceiverDesc, Role, Scene};
use crate::settings::Settings as _;
use crate::shaders::Shader;
use crate::visibility::Occlusion;
use glam::Vec3;
use web_time::Instant;
use wgpu::util::DeviceExt;

crate::settings! {
    pub struct Settings {
        cells: u32 = 16, "cells", tr("Receiver cells per side", "Ячеек приёмника по стороне"),
            Size { min: 1, max: 256, texture: false };
        light1_on: bool = true, "light1-on", LIGHT1_ON, Bool;
        light2_on: bool = true, "light2-on", LIGHT2_ON, Bool;
        light2: Vec3 = LIGHT2, "light2", LIGHT2_POSITION, Point;
        wireframe: bool = true, "wireframe",
            tr("Show the receiver's vertices (wireframe)", "Показать вершины приёмника (каркас)"), Bool;
    }
}

pub const SHADER: Shader =
    Shader { file: "vertex-shadows.wgsl", source: include_str!("vertex-shadows.wgsl") };

const CARD: Card = Card {
    thumbnail: "cells=4&wireframe=1&camera=3.3,4,5.4",
    outcome: tr(
        "Say why a shadow computed at the vertices smears across a coarse mesh, and how fine a mesh makes it right.",
        "Объяснить, почему тень, посчитанная в вершинах, размазывается по грубой сетке, и какая сетка её исправляет.",
    ),
    pros: &[
        Claim { text: tr("simple", "простота"), state: "wireframe=1" },
        Claim { text: tr("fast", "скорость"), state: "cells=16" },
        Claim { text: tr("dynamic", "динамичность"), state: "light=-2,5,2" },
    ],
    cons: &[Claim {
        text: tr("the shadow is interpolated across the primitive", "тень интерполируется по примитиву"),
        state: "cells=2&wireframe=1",
    }],
};

/// What a student does here (see `crate::exercise`).
const EXERCISES: &[Exercise] = &[
    Exercise {
        goal: tr(
            "With the second light off, find a tessellation at which vertex shadows agree at least 98% with the ray tracer.",
            "Выключив второй источник, найдите разбиение, при котором вершинные тени совпадают с трассировкой не меньше чем на 98%.",
        ),
        hint: tr(
            "Not yet: the shadow's edge can be no sharper than a cell. Give the receiver more cells.",
            "Пока нет: край тени не может быть резче клетки. Дайте приёмнику больше клеток.",
        ),
        check: Check::Truth(|s, f| !s.settings::<Settings>().light2_on && f.agreement >= 0.98),
        solution: "cells=32&light2-on=0",
        counter: "cells=16&light2-on=0",
    },
    Exercise {
        goal: tr(
            "Predict, then try: at 1 cell (only the receiver's four corners are lit or not), what becomes of the shadows?",
            "Предскажите, затем проверьте: при 1 клетке (освещены или нет только четыре угла приёмника) что станет с тенями?",
        ),
        hint: tr(
            "Every point of the cell takes its light from the corners; no corner is in shadow, so the shadows are gone.",
            "Каждая точка клетки берёт свет из углов; ни один угол не в тени, поэтому теней нет.",
        ),
        check: Check::Predict {
            options: &[
                tr("They stay as sharp as now", "Останутся такими же резкими"),
                tr("They disappear from the receiver", "Исчезнут с приёмника"),
                tr("They grow darker", "Станут темнее"),
            ],
            answer: 1,
        },
        solution: "cells=1",
        counter: "cells=16",
    },
    Exercise {
        goal: tr(
            "With one light (the second off), reach at least 98.5% agreement with no more than 64 cells.",
            "С одним источником (второй выключен) добейтесь совпадения не меньше 98,5% не больше чем при 64 клетках.",
        ),
        hint: tr(
            "Turn the second light off (the ray tracer here follows the first), then double the cells until the edge is close enough.",
            "Выключите второй источник (трассировщик здесь следует за первым), затем удваивайте клетки, пока край не станет достаточно точным.",
        ),
        check: Check::Truth(|s, f| !s.settings::<Settings>().light2_on && s.settings::<Settings>().cells <= 64 && f.agreement >= 0.985),
        solution: "cells=64&light2-on=0",
        counter: "cells=32&light2-on=0",
    },
];

pub static DESC: LessonDesc = LessonDesc {
    resolution: Some("cells"),
    receiver: |state| ReceiverDesc {
        plane: state.common.plane(),
        size: 10.0,
        cells: state.settings::<Settings>().cells,
        ..ReceiverDesc::default()
    },
    shaders: &[SHADER],
    text_en: crate::lesson_text!("en.md"),
    text_ru: crate::lesson_text!("ru.md"),
    card: CARD,
    exercises: EXERCISES,
    overview: Some(OverviewEntry {
        shared: &[(
            Spec::size(
                "vs-cells",
                tr("Vertex shadows: receiver cells", "Вершинные тени: ячеек приёмника"),
                [1, 256, 16],
                false,
            ),
            "cells",
        )],
        tile: |state| {
            let s = Settings { light2_on: false, wireframe: false, ..state.settings() };
            state.set_settings(&s);
        },
    }),
    ..LessonDesc::new(
        "vertex-shadows",
        tr("Vertex shadows", "Вершинные тени"),
        || Settings::SPECS,
        |gpu| Box::new(VertexShadows::new(gpu)),
    )
};

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Uniforms {
    clip_from_world: [f32; 16],
    light1: [f32; 4],
    light2: [f32; 4],
    eye_position: [f32; 4],
}

/// The lights of a state: position, and whether it is on.
pub fn lights(state: &State) -> [Light; 2] {
    let s: Settings = state.settings();
    [Light { position: state.common.light, on: s.light1_on }, Light { position: s.light2, on: s.light2_on }]
}

/// Per vertex of every mesh, in the scene's order: which of the two lights it sees.
pub fn vertex_visibility(scene: &Scene, occlusion: &Occlusion, lights: &[Light; 2]) -> Vec<[f32; 2]> {
    scene
        .meshes
        .iter()
        .flat_map(|m| m.positions.iter().zip(&m.normals))
        .map(|(p, n)| lights.map(|l| if l.on && occlusion.visible(*p, *n, l.position) { 1.0 } else { 0.0 }))
        .collect()
}

type Key = (ReceiverDesc, [Light; 2]);

pub struct VertexShadows {
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    pipeline: ScenePipeline,
    lines: LineRenderer,
    visibility: Option<wgpu::Buffer>,
    key: Option<Key>,
    /// The BVH depends on the geometry only: rebuilt when the receiver changes, not the light.
    occlusion: Option<(ReceiverDesc, Occlusion)>,
    wire_key: Option<(ReceiverDesc, glam::Mat4)>,
    last_ms: f64,
    vertices: usize,
    triangles: usize,
}

impl VertexShadows {
    pub fn new(gpu: &Gpu) -> Self {
        let module = gpu.shader(SHADER);
        let crate::gpu::UniformBinding { buffer: uniforms, bind_group, pipeline_layout } =
            gpu.uniform_binding("vertex-shadows", std::mem::size_of::<Uniforms>());
        let pipeline = gpu.scene_pipeline(PipelineSpec {
            label: "vertex-shadows",
            layout: &pipeline_layout,
            module: &module,
            vertex: "vs_main",
            buffers: &[
                Some(SceneVertex::LAYOUT),
                Some(wgpu::VertexBufferLayout {
                    array_stride: 8,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &wgpu::vertex_attr_array![3 => Float32x2],
                }),
            ],
            fragment: Some(("fs_main", &scene_targets())),
            depth: scene_depth(true, wgpu::CompareFunction::Less),
            primitive: Default::default(),
        });
        Self {
            uniforms,
            bind_group,
            pipeline,
            lines: LineRenderer::new(gpu),
            visibility: None,
            key: None,
            occlusion: None,
            wire_key: None,
            last_ms: 0.0,
            vertices: 0,
            triangles: 0,
        }
    }

    /// Everything a frame needs before its passes, for either path: the visibility,
    /// the wireframe (returns whether it is shown) and the uniforms.
    fn prepare(&mut self, gpu: &Gpu, frame: &Frame<'_>) -> bool {
        self.update_visibility(gpu, frame);
        let wireframe = frame.state.settings::<Settings>().wireframe;
        if wireframe {
            self.update_wireframe(gpu, frame);
        }
        let [light1, light2] = lights(frame.state);
        let uniforms = Uniforms {
            clip_from_world: frame.clip_from_world.to_cols_array(),
            light1: light1.to_uniform(),
            light2: light2.to_uniform(),
            eye_position: frame.state.common.camera.eye().extend(1.0).to_array(),
        };
        gpu.queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniforms));
        wireframe
    }

    /// Recompute the per-vertex visibility when a light or the geometry changed.
    fn update_visibility(&mut self, gpu: &Gpu, frame: &Frame<'_>) {
        let lights = lights(frame.state);
        let key = (frame.scene.receiver, lights);
        if self.key == Some(key) {
            return;
        }
        let start = Instant::now();
        if self.occlusion.as_ref().is_none_or(|(r, _)| *r != frame.scene.receiver) {
            self.occlusion = Some((frame.scene.receiver, Occlusion::new(frame.scene)));
        }
        let Some((_, occlusion)) = &self.occlusion else { return };
        let visibility = vertex_visibility(frame.scene, occlusion, &lights);
        self.last_ms = start.elapsed().as_secs_f64() * 1e3;
        self.vertices = visibility.len();
        self.triangles = occlusion.triangle_count();
        self.visibility = Some(gpu.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("vertex visibility"),
            contents: bytemuck::cast_slice(&visibility),
            usage: wgpu::BufferUsages::VERTEX,
        }));
        self.key = Some(key);
    }

    /// The receiver's grid lines, lifted a hair off the plane.
    fn update_wireframe(&mut self, gpu: &Gpu, frame: &Frame<'_>) {
        let key = (frame.scene.receiver, frame.clip_from_world);
        if self.wire_key == Some(key) {
            return;
        }
        let Some(receiver) = frame.scene.meshes.iter().find(|m| m.role == Role::Receiver) else { return };
        let n = frame.scene.receiver.cells as usize;
        let lift = frame.scene.receiver.plane.normal * 2e-3;
        let color = Vec3::new(0.25, 0.45, 0.9);
        let at = |i: usize, j: usize| receiver.positions[j * (n + 1) + i] + lift;
        let mut lines = Vec::with_capacity((n + 1) * 4);
        for k in 0..=n {
            lines.extend([
                LineVertex::new(at(k, 0), color),
                LineVertex::new(at(k, n), color),
                LineVertex::new(at(0, k), color),
                LineVertex::new(at(n, k), color),
            ]);
        }
        self.lines.set(gpu, frame.clip_from_world, &lines);
        self.wire_key = Some(key);
    }
}

/// The scene pass's draws, into a target or the screen: every mesh, each vertex with
/// its visibility (nothing before the visibility is computed).
fn draw_scene(
    pass: &mut wgpu::RenderPass<'_>,
    pipeline: &wgpu::RenderPipeline,
    bind_group: &wgpu::BindGroup,
    visibility: Option<&wgpu::Buffer>,
    scene: &SceneGpu,
) {
    if let Some(visibility) = visibility {
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, bind_group, &[]);
        pass.set_vertex_buffer(1, visibility.slice(..));
        scene.draw_all(pass);
    }
}

impl Lesson for VertexShadows {
    fn render(&mut self, gpu: &Gpu, frame: &Frame<'_>, out: Out<'_>) -> Recorded {
        let wireframe = self.prepare(gpu, frame);
        let pipeline = self.pipeline.for_out(gpu, out);
        let bind_group = self.bind_group.clone();
        let visibility = self.visibility.clone();
        let scene = frame.scene_gpu.clone();
        let camera = draws(move |pass, _view| {
            draw_scene(pass, &pipeline, &bind_group, visibility.as_ref(), &scene);
        });
        let wireframe = wireframe.then(|| {
            let (pipeline, lines) = (self.lines.pipeline(gpu, out), self.lines.clone());
            (tr("wireframe", "каркас"), draws(move |pass, _view| lines.draw_with(&pipeline, pass)))
        });
        Recorded::Passes(Passes::scene(tr("scene (Gouraud)", "сцена (Гуро)"), camera).with_overlay(wireframe))
    }

    fn status(&self, lang: Lang) -> Vec<String> {
        vec![match lang {
            Lang::En => format!("Visibility: {} vertices × 2 lights in {:.1} ms (BVH over {} triangles), recomputed only when a light or the receiver changes", self.vertices, self.last_ms, self.triangles),
            Lang::Ru => format!("Видимость: {} вершин × 2 источника за {:.1} мс (BVH по {} треугольникам), пересчёт только при изменении света или приёмника", self.vertices, self.last_ms, self.triangles),
        }]
    }

    fn timings(&self) -> Vec<(&'static str, f64)> {
        vec![("visibility_ms", self.last_ms)]
    }
}
