//! # Overview: the lecture's comparison table, measured
//!
//! What the learner should see: the same scene and light rendered by all five
//! techniques at once, beside a ray-traced reference, with each technique's time
//! and its share of wrong pixels; the heatmap paints the wrong pixels (red: false
//! shadow, blue: missed shadow). Move the light: every tile follows except the
//! light map, until it is re-baked.
//!
//! The error figures come from the same `Truth` and `MaskStats::compare` as every
//! lesson's own tests (`measure`), on the same states: one code path, not two.

use crate::gpu::{Gpu, Target};
use crate::i18n::{tr, Lang, Tr};
use crate::lesson::{find, Action, Frame, Lesson, LessonDesc, State};
use crate::params::{format_vec3, Kind, ResKnob, Spec, Value};
use crate::reference::{heatmap, MaskStats, Tracer, Truth, TruthMesh, Verdict};
use crate::scene::Scene;
use crate::stage::Stage;
use glam::Vec3;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use web_time::Instant;

/// The five techniques, in the lecture's order; the sixth tile is the reference.
pub const TECHNIQUES: [&str; 5] = ["vertex-shadows", "projected-shadows", "shadow-volumes", "shadow-maps", "light-maps"];

const REBAKE: Tr = tr("Re-bake the light map", "Пересчитать карту освещения");

pub static DESC: LessonDesc = LessonDesc {
    id: "overview",
    title: tr("Overview: all five compared", "Обзор: все пять рядом"),
    res: ResKnob { label: tr("Shadow map size (its tile)", "Размер карты теней (её плитка)"), min: 16, max: 8192, default: 1024, texture_sized: true },
    specs: &[
        Spec { key: "vs-cells", label: tr("Vertex shadows: receiver cells", "Вершинные тени: ячеек приёмника"), kind: Kind::Int { min: 1, max: 256 }, default: Value::Int(16) },
        Spec { key: "ps-samples", label: tr("Projected shadows: light samples", "Проекционные тени: выборок света"), kind: Kind::Int { min: 1, max: 64 }, default: Value::Int(1) },
        Spec { key: "sv-segments", label: tr("Shadow volumes: sphere segments", "Теневые объёмы: сегментов сферы"), kind: Kind::Int { min: 8, max: 512 }, default: Value::Int(32) },
        Spec { key: "lm-texels", label: tr("Light maps: texels per side", "Карты освещения: текселей по стороне"), kind: Kind::Int { min: 8, max: 1024 }, default: Value::Int(128) },
        Spec { key: "lm-rebake", label: tr("Light maps: re-bake automatically", "Карты освещения: пересчитывать автоматически"), kind: Kind::Bool, default: Value::Bool(false) },
        Spec { key: "lm-baked-light", label: tr("Light maps: light as baked", "Карты освещения: источник при расчёте"), kind: Kind::Point, default: Value::Point(crate::params::DEFAULT_LIGHT) },
        Spec { key: "heatmap", label: tr("Error heatmap", "Карта ошибок"), kind: Kind::Bool, default: Value::Bool(false) },
    ],
    receiver: crate::lesson::default_receiver,
    create: |gpu| Box::new(Overview::new(gpu)),
    normalize: |state, _| {
        if state.flag("lm-rebake") {
            let light = format_vec3(state.common.light);
            set(state, "lm-baked-light", &light);
        }
    },
    actions: &[Action { label: REBAKE, apply: |state| {
        let light = format_vec3(state.common.light);
        set(state, "lm-baked-light", &light);
    } }],
    bench_res: &[],
    text_en: include_str!("../../../lessons/en/overview.md"),
    text_ru: include_str!("../../../lessons/ru/overview.md"),
};

/// Set a value that is valid by construction (derived from another valid one).
fn set(state: &mut State, key: &str, value: &str) {
    let i = state.desc().specs.iter().position(|s| s.key == key).unwrap_or_else(|| panic!("{} has no {key}", state.lesson));
    let (v, _) = state.desc().specs[i].parse(value).unwrap_or_else(|e| panic!("{key}={value}: {e}"));
    state.values[i] = v;
}

/// Technique `id`'s state inside the overview's: the same light, plane and camera,
/// its own resolution knob, its teaching overlays off, one light.
pub fn technique_state(overview: &State, id: &str, max_texture_size: u32) -> State {
    let mut s = State::new(find(id).expect("a course lesson"), max_texture_size);
    s.common.light = overview.common.light;
    s.common.plane_normal = overview.common.plane_normal;
    s.common.camera = overview.common.camera;
    let res = match id {
        "vertex-shadows" => overview.int("vs-cells") as u32,
        "projected-shadows" => overview.int("ps-samples") as u32,
        "shadow-volumes" => overview.int("sv-segments") as u32,
        "light-maps" => overview.int("lm-texels") as u32,
        _ => overview.common.res,
    };
    s.common.res = res.clamp(s.desc().res.min, s.res_cap);
    let pairs: &[(&str, String)] = match id {
        "vertex-shadows" => &[("light2-on", "0".into()), ("wireframe", "0".into())],
        "shadow-maps" => &[("inset", "0".into()), ("frustum", "0".into())],
        "light-maps" => &[("rebake", "0".into()), ("light2-on", "0".into()), ("baked-light", format_vec3(overview.point("lm-baked-light")))],
        _ => &[],
    };
    for (k, v) in pairs {
        set(&mut s, k, v);
    }
    s
}

/// A mask on its way back from the GPU (asynchronous: the browser cannot block).
struct Readback {
    buffer: wgpu::Buffer,
    ready: Arc<AtomicBool>,
    padded_row: u32,
    /// `map_async` called (after the copy was submitted).
    requested: bool,
}

struct Tile {
    id: &'static str,
    stage: Stage,
    target: Target,
    cpu_ms: f64,
    /// The state and size the mask below belongs to.
    measured: Option<(State, u32, u32)>,
    readback: Option<Readback>,
    mask: Option<Vec<u8>>,
    stats: Option<(MaskStats, Vec<Verdict>)>,
}

type TruthKey = (Vec3, Vec3, crate::camera::OrbitCamera, u32, u32);

pub struct Overview {
    tiles: Vec<Tile>,
    tile_size: (u32, u32),
    view_height: u32,
    tracer: Option<(TruthKey, Tracer)>,
    truth: Option<(TruthKey, Truth)>,
}

impl Overview {
    pub fn new(_gpu: &Gpu) -> Self {
        Self { tiles: Vec::new(), tile_size: (0, 0), view_height: 0, tracer: None, truth: None }
    }

    /// A tile row's height as a fraction of the view's.
    fn row_fraction(&self) -> f32 {
        self.tile_size.1 as f32 / self.view_height.max(1) as f32
    }

    fn ensure_tiles(&mut self, gpu: &Gpu, size: (u32, u32), overview: &State) {
        if self.tile_size == size && self.tiles.len() == TECHNIQUES.len() {
            return;
        }
        self.tiles = TECHNIQUES
            .iter()
            .map(|&id| Tile {
                id,
                stage: Stage::with_state(gpu, technique_state(overview, id, gpu.max_texture_size())),
                target: Target::new(gpu, size.0, size.1).expect("tile sizes are at least 1×1 and within the view"),
                cpu_ms: 0.0,
                measured: None,
                readback: None,
                mask: None,
                stats: None,
            })
            .collect();
        self.tile_size = size;
    }

    fn advance_truth(&mut self, frame: &Frame<'_>) {
        let s = frame.state;
        let (w, h) = self.tile_size;
        let key = (s.common.light, s.common.plane_normal, s.common.camera, w, h);
        if self.truth.as_ref().is_some_and(|(k, _)| *k == key) {
            return;
        }
        if self.tracer.as_ref().is_none_or(|(k, _)| *k != key) {
            let scene = Scene::demo(frame.scene.receiver);
            self.tracer = Some((key, Tracer::new(&TruthMesh::from_scene(&scene), s.clip_from_world(w, h), s.common.light, w, h)));
        }
        let (_, tracer) = self.tracer.as_mut().expect("set above");
        let start = Instant::now();
        while !tracer.done() {
            tracer.rows(4);
            if frame.budget.is_some_and(|b| start.elapsed() >= b) {
                break;
            }
        }
        if tracer.done() {
            let (key, tracer) = self.tracer.take().expect("present");
            self.truth = Some((key, tracer.finish()));
        }
    }
}

fn start_readback(gpu: &Gpu, encoder: &mut wgpu::CommandEncoder, texture: &wgpu::Texture) -> Readback {
    let (w, h) = (texture.width(), texture.height());
    let padded_row = (w * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor { label: Some("overview mask"), size: (padded_row * h) as u64, usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ, mapped_at_creation: false });
    encoder.copy_texture_to_buffer(texture.as_image_copy(), wgpu::TexelCopyBufferInfo { buffer: &buffer, layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(padded_row), rows_per_image: Some(h) } }, texture.size());
    Readback { buffer, ready: Arc::new(AtomicBool::new(false)), padded_row, requested: false }
}

/// The reference tile as a picture: lit surfaces light, shadowed ones dark.
fn reference_image(truth: &Truth) -> Vec<u8> {
    truth
        .pixels
        .iter()
        .flat_map(|p| match (p.mesh, p.lit) {
            (None, _) => [53, 56, 66, 255],
            (Some(_), true) => [225, 222, 212, 255],
            (Some(_), false) => [70, 70, 72, 255],
        })
        .collect()
}

impl Lesson for Overview {
    fn render(&mut self, gpu: &Gpu, frame: &Frame<'_>, target: &Target) {
        let s = frame.state;
        // Three by two tiles, none taller than 4:3 (a narrow view would stretch them).
        let tile_w = (target.width / 3).max(1);
        let size = (tile_w, (target.height / 2).min(tile_w * 3 / 4).max(1));
        self.ensure_tiles(gpu, size, s);
        self.view_height = target.height;
        self.advance_truth(frame);
        let mut encoder = gpu.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("overview") });
        // Clear the whole view (tiles may not fill it to the last pixel).
        drop(target.scene_pass(&mut encoder, "overview clear"));
        for (k, tile) in self.tiles.iter_mut().enumerate() {
            tile.stage.state = technique_state(s, tile.id, gpu.max_texture_size());
            tile.stage.budget = frame.budget;
            let start = Instant::now();
            tile.stage.render(gpu, &tile.target);
            tile.cpu_ms = start.elapsed().as_secs_f64() * 1e3;
            let origin = wgpu::Origin3d { x: (k as u32 % 3) * size.0, y: (k as u32 / 3) * size.1, z: 0 };
            for (from, to) in [(&tile.target.color, &target.color), (&tile.target.mask, &target.mask)] {
                encoder.copy_texture_to_texture(from.as_image_copy(), wgpu::TexelCopyTextureInfo { texture: to, mip_level: 0, origin, aspect: wgpu::TextureAspect::All }, from.size());
            }
            // A new state (once its slow work is done) gets its mask read back.
            let key = (tile.stage.state.clone(), size.0, size.1);
            if tile.stage.progress().is_none() && tile.measured.as_ref() != Some(&key) {
                tile.readback = Some(start_readback(gpu, &mut encoder, &tile.target.mask));
                tile.measured = Some(key);
                tile.mask = None;
                tile.stats = None;
            }
        }
        gpu.queue.submit([encoder.finish()]);
        for r in self.tiles.iter_mut().filter_map(|t| t.readback.as_mut()).filter(|r| !r.requested) {
            let ready = r.ready.clone();
            r.buffer.slice(..).map_async(wgpu::MapMode::Read, move |result| ready.store(result.is_ok(), Ordering::Release));
            r.requested = true;
        }
        if frame.budget.is_none() {
            // Headless (CLI, tests): finish now.
            let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
        }
        let truth = self.truth.as_ref().map(|(_, t)| t);
        for tile in &mut self.tiles {
            if let Some(r) = tile.readback.as_ref().filter(|r| r.ready.load(Ordering::Acquire)) {
                let data = r.buffer.slice(..).get_mapped_range().expect("mapped");
                let row = (size.0 * 4) as usize;
                tile.mask = Some((0..size.1 as usize).flat_map(|j| data[j * r.padded_row as usize..j * r.padded_row as usize + row].to_vec()).collect());
                drop(data);
                tile.readback = None;
            }
            if let (Some(mask), Some(truth), None) = (&tile.mask, truth, &tile.stats) {
                tile.stats = Some(MaskStats::compare(mask, truth, None));
            }
        }
        // The reference tile, and the heatmaps over the technique tiles.
        let write = |image: &[u8], k: u32| {
            gpu.queue.write_texture(
                wgpu::TexelCopyTextureInfo { texture: &target.color, mip_level: 0, origin: wgpu::Origin3d { x: (k % 3) * size.0, y: (k / 3) * size.1, z: 0 }, aspect: wgpu::TextureAspect::All },
                image,
                wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(size.0 * 4), rows_per_image: Some(size.1) },
                wgpu::Extent3d { width: size.0, height: size.1, depth_or_array_layers: 1 },
            );
        };
        if let Some(truth) = truth {
            write(&reference_image(truth), 5);
        }
        if s.flag("heatmap") {
            for (k, tile) in self.tiles.iter().enumerate() {
                if let (Some((_, verdicts)), Some(mask)) = (&tile.stats, &tile.mask) {
                    write(&heatmap(verdicts, mask), k as u32);
                }
            }
        }
    }

    fn progress(&self) -> Option<f32> {
        let pending = self.tiles.iter().any(|t| t.stats.is_none() || t.stage.progress().is_some());
        match (&self.tracer, pending) {
            (Some((_, tracer)), _) => Some(tracer.progress()),
            (None, true) => Some(0.99),
            (None, false) => None,
        }
    }

    fn status(&self, lang: Lang) -> Vec<String> {
        let en = lang == Lang::En;
        let mut lines = vec![if en { "CPU time per tile (encode + submit; the GPU works on asynchronously), wrong pixels against the ray tracer:".to_string() } else { "Время CPU на плитку (кодирование и отправка; GPU работает асинхронно), неверные пиксели относительно трассировки:".to_string() }];
        for tile in &self.tiles {
            let title = find(tile.id).map_or(tile.id, |d| d.title.get(lang));
            lines.push(match &tile.stats {
                Some((st, _)) => {
                    let pct = |n: usize| 100.0 * n as f64 / st.covered.max(1) as f64;
                    if en {
                        format!("{title} ({}): {:.1} ms, {:.2}% wrong ({:.2}% false shadow, {:.2}% missed)", tile.stage.state.common.res, tile.cpu_ms, pct(st.covered - st.agree), pct(st.false_shadow), pct(st.missed_shadow))
                    } else {
                        format!("{title} ({}): {:.1} мс, {:.2}% неверно ({:.2}% ложной тени, {:.2}% пропущенной)", tile.stage.state.common.res, tile.cpu_ms, pct(st.covered - st.agree), pct(st.false_shadow), pct(st.missed_shadow))
                    }
                }
                None => format!("{title}: {:.1} ms, …", tile.cpu_ms),
            });
        }
        lines
    }

    fn labels(&self, lang: Lang) -> Vec<([f32; 2], String)> {
        let mut labels: Vec<([f32; 2], String)> = self
            .tiles
            .iter()
            .enumerate()
            .map(|(k, tile)| {
                let title = find(tile.id).map_or(tile.id, |d| d.title.get(lang));
                let figure = tile.stats.as_ref().map(|(s, _)| format!(" · {:.2}%", 100.0 * (1.0 - s.agreement()))).unwrap_or_default();
                ([(k % 3) as f32 / 3.0, (k / 3) as f32 * self.row_fraction()], format!("{title}{figure}"))
            })
            .collect();
        labels.push(([2.0 / 3.0, self.row_fraction()], tr("Ray-traced reference", "Эталон: трассировка лучей").get(lang).to_string()));
        labels
    }
}
