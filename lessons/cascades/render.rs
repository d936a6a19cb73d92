//! Cascaded shadow maps: the render part, the GPU side of the lesson (its
//! pipelines, the texture array of the cascades' maps, their passes, the inset);
//! the course part (settings, the maps' math, card, exercises, the registry row) is
//! `mod.rs` beside it.

use super::*;
use crate::course::lesson::{Frame, Lesson};
use crate::gpu::shadow_map::{self, LightView, LightViews, MapTexture, Shape};
use crate::gpu::{
    draws, scene_depth, scene_targets, Gpu, ImagePipeline, LineRenderer, LineVertex, Out, Passes,
    PipelineSpec, Recorded, ScenePipeline, SceneVertex, Target, COLOR_FORMAT,
};
use crate::i18n::{Lang, Tr};
use crate::truth::scene::Role;

/// The inset from above, pixels a side (drawn into its own small target).
const INSET_SIZE: u32 = 256;

crate::gpu_struct! {
    /// The camera pass's uniforms, as the WGSL struct (checked by naga in the tests).
    struct Uniforms {
        clip_from_world: [f32; 16],
        sun_view: [f32; 16],
        cascade_scale: [[f32; 4]; 4],
        cascade_offset: [[f32; 4]; 4],
        eye: [f32; 4],
        walker_eye: [f32; 4],
        walker_forward: [f32; 4],
        toward: [f32; 4],
        splits: [f32; 4],
        texel: [f32; 4],
        near: f32,
        blend: f32,
        count: u32,
        flags: u32,
        resolution: f32,
        _pad: [f32; 3],
    }
}

const _: () = assert!(MAX_CASCADES as usize <= shadow_map::MAX_LIGHT_VIEWS);

const TINT: u32 = 1;
const HEATMAP: u32 = 2;
const LIMITED: u32 = 4;

/// The GPU passes' names, one per cascade (their GPU times in the panel and the
/// benchmark).
const CASCADE_LABELS: [Tr; 4] = [
    tr("cascade 1 depth", "каскад 1: глубина"),
    tr("cascade 2 depth", "каскад 2: глубина"),
    tr("cascade 3 depth", "каскад 3: глубина"),
    tr("cascade 4 depth", "каскад 4: глубина"),
];

/// The cascades' colours, as the shader's `cascade_color`.
const COLORS: [Vec3; 4] = [
    Vec3::new(1.0, 0.25, 0.2),
    Vec3::new(0.25, 0.85, 0.3),
    Vec3::new(0.25, 0.45, 1.0),
    Vec3::new(1.0, 0.85, 0.2),
];

struct Maps {
    maps: MapTexture,
    bind_group: wgpu::BindGroup,
    inset_bind_group: wgpu::BindGroup,
}

/// Each occluder's bounding sphere and index range, for culling per cascade.
struct Bounds {
    key: (usize, usize),
    occluders: Vec<(Vec3, f32, std::ops::Range<u32>)>,
}

pub struct CascadedShadows {
    uniforms: wgpu::Buffer,
    inset_uniforms: wgpu::Buffer,
    light_views: LightViews,
    layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    depth_pipeline: wgpu::RenderPipeline,
    camera: ScenePipeline,
    image: ImagePipeline,
    lines: LineRenderer,
    inset_lines: LineRenderer,
    inset: Option<Target>,
    inset_image: Option<wgpu::BindGroup>,
    maps: Option<Maps>,
    bounds: Option<Bounds>,
    max_layers: u32,
    /// What the last frame drew, for the panel.
    drawn: Drawn,
    /// The figures against the ray tracer, measured between frames.
    live: super::figures::Live,
}

#[derive(Clone, Default)]
struct Drawn {
    cascades: Option<Cascades>,
    /// Draw calls per cascade's depth pass, and occluders drawn in each.
    draw_calls: Vec<(u32, usize)>,
    /// The frame's other draws: the camera pass's one, the inset's picture, lines
    /// and image, the orbit view's lines.
    other_draws: u32,
    occluders: usize,
    triangles: usize,
    count_cut: Option<u32>,
}

impl CascadedShadows {
    pub fn new(gpu: &Gpu) -> Self {
        let device = &gpu.device;
        let module = gpu.shader(SHADER);
        let size = std::mem::size_of::<Uniforms>();
        let uniforms = gpu.uniform_buffer("cascades uniforms", size);
        let inset_uniforms = gpu.uniform_buffer("cascades inset uniforms", size);
        let light_views = LightViews::new(gpu, "cascades light views");
        let layout = shadow_map::camera_layout(device, "cascades", Shape::Layers(2));
        let sampler = shadow_map::compare_sampler(device, "cascades compare", wgpu::FilterMode::Nearest);
        let depth_pipeline = light_views.pipeline(gpu, "cascades depth", &module, "vs_depth", None);
        let main_layout = gpu.pipeline_layout("cascades", &layout);
        let camera = gpu.scene_pipeline(PipelineSpec {
            label: "cascades camera",
            layout: &main_layout,
            module: &module,
            vertex: "vs_main",
            buffers: &[Some(SceneVertex::LAYOUT)],
            fragment: Some(("fs_main", &scene_targets())),
            depth: scene_depth(true, wgpu::CompareFunction::Less),
            primitive: Default::default(),
        });
        let image = ImagePipeline::new(
            gpu,
            COLOR_FORMAT,
            Some(scene_depth(false, wgpu::CompareFunction::Always)),
            false,
        );
        Self {
            uniforms,
            inset_uniforms,
            light_views,
            layout,
            sampler,
            depth_pipeline,
            camera,
            image,
            lines: LineRenderer::new(gpu),
            inset_lines: LineRenderer::new(gpu),
            inset: None,
            inset_image: None,
            maps: None,
            bounds: None,
            max_layers: gpu.device.limits().max_texture_array_layers,
            drawn: Drawn::default(),
            live: Default::default(),
        }
    }

    /// (Re)create the array when the map size or the layers needed change (at least
    /// two: [`Shape::layers`]).
    fn update_maps(&mut self, gpu: &Gpu, size: u32, count: u32) {
        let shape = Shape::Layers(count);
        if self.maps.as_ref().is_some_and(|m| m.maps.holds(shape, size)) {
            return;
        }
        let maps = MapTexture::depth(gpu, "cascade maps", shape, size);
        let bind_group = |uniforms: &wgpu::Buffer| {
            gpu.textured_bind_group("cascades", &self.layout, uniforms, &maps.sampled, &self.sampler)
        };
        let (bind_group, inset_bind_group) = (bind_group(&self.uniforms), bind_group(&self.inset_uniforms));
        self.maps = Some(Maps { maps, bind_group, inset_bind_group });
    }

    /// Each occluder's bounding sphere, computed once per scene.
    fn update_bounds(&mut self, frame: &Frame<'_>) {
        let key = (frame.scene.meshes.len(), frame.scene.triangle_count());
        if self.bounds.as_ref().is_some_and(|b| b.key == key) {
            return;
        }
        let occluders = frame
            .scene
            .meshes
            .iter()
            .zip(&frame.scene_gpu.meshes)
            .filter(|(m, _)| m.role == Role::Occluder)
            .map(|(m, range)| {
                let (lo, hi) =
                    m.positions.iter().fold((Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)), |(lo, hi), p| {
                        (lo.min(*p), hi.max(*p))
                    });
                ((lo + hi) * 0.5, (hi - lo).length() * 0.5, range.indices.clone())
            })
            .collect();
        self.bounds = Some(Bounds { key, occluders });
    }
}

/// The index ranges of the occluders whose spheres touch `fit`'s box across the
/// sun's rays (every map's depth range holds all casters), adjacent ones merged
/// into one draw; and how many occluders that is.
fn culled(
    fit: &crate::truth::cascades::LightFit,
    occluders: &[(Vec3, f32, std::ops::Range<u32>)],
) -> (Vec<std::ops::Range<u32>>, usize) {
    let res = fit.resolution as f32;
    let scale = Vec2::new(2.0 / (res * fit.texel.x).max(1e-6), 2.0 / (res * fit.texel.y).max(1e-6));
    let mut ranges: Vec<std::ops::Range<u32>> = Vec::new();
    let mut count = 0;
    for (centre, radius, range) in occluders {
        let c = fit.clip_from_world.project_point3(*centre);
        if c.x.abs() > 1.0 + radius * scale.x || c.y.abs() > 1.0 + radius * scale.y {
            continue;
        }
        count += 1;
        match ranges.last_mut() {
            Some(last) if last.end == range.start => last.end = range.end,
            _ => ranges.push(range.clone()),
        }
    }
    (ranges, count)
}

use glam::Vec2;

/// The walker's frustum up to the shadow distance with a ring at every split, and
/// each map's footprint on the ground, in its cascade's colour.
fn frusta_lines(view: &ViewFrustum, cascades: &Cascades) -> Vec<LineVertex> {
    let mut lines = Vec::new();
    let mut edge = |a: Vec3, b: Vec3, c: Vec3| {
        lines.push(LineVertex::new(a, c));
        lines.push(LineVertex::new(b, c));
    };
    let far = *cascades.splits.last().unwrap_or(&view.far);
    let white = Vec3::splat(0.95);
    let all = view.slice_corners(view.near, far.min(view.far));
    for k in 0..4 {
        edge(all[k], all[4 + k], white);
    }
    for (i, d) in cascades.splits.iter().enumerate() {
        let ring = view.slice_corners(*d, *d);
        let color = if i == 0 { white } else { COLORS[(i - 1).min(3)] };
        for k in 0..4 {
            edge(ring[k], ring[(k + 1) % 4], color);
        }
    }
    // Each map's footprint on the ground: where the sun's rays through its square's
    // corners meet it (the box itself runs along the rays, hundreds of metres).
    for (i, fit) in cascades.fits.iter().enumerate() {
        let inverse = fit.clip_from_world.inverse();
        let c: Vec<Vec3> = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
            .iter()
            .map(|&(x, y)| {
                let (a, b) = (
                    inverse.project_point3(Vec3::new(x, y, 0.0)),
                    inverse.project_point3(Vec3::new(x, y, 1.0)),
                );
                let t = if (b.y - a.y).abs() > 1e-6 { -a.y / (b.y - a.y) } else { 0.0 };
                a + (b - a) * t + Vec3::Y * 0.05
            })
            .collect();
        let color = COLORS[i.min(3)];
        for k in 0..4 {
            edge(c[k], c[(k + 1) % 4], color);
        }
    }
    lines
}

/// The inset's camera: straight down over the walker, the walk's direction up,
/// wide enough for the shadow distance (or the whole ground for one map over it).
fn inset_view(view: &ViewFrustum, reach: f32) -> Mat4 {
    let up = Vec3::new(view.forward.x, 0.0, view.forward.z).try_normalize().unwrap_or(Vec3::Z);
    let centre = view.eye + up * (reach * 0.45);
    let half = reach * 0.6;
    Mat4::orthographic_rh(-half, half, -half, half, 1.0, 1000.0)
        * Mat4::look_at_rh(centre + Vec3::Y * 500.0, centre, up)
}

/// The inset from above in the view's top right corner: a third of its shorter side.
const INSET_SHARE: f32 = 0.33;

impl CascadedShadows {
    fn uniforms(
        frame: &Frame<'_>,
        s: &Settings,
        cascades: &Cascades,
        walker: &ViewFrustum,
        clip_from_world: Mat4,
        eye: Vec3,
        flags: u32,
    ) -> Uniforms {
        let (mut cascade_scale, mut cascade_offset) = ([[0.0; 4]; 4], [[0.0; 4]; 4]);
        let mut splits = [f32::MAX; 4];
        let mut texel = [0.0; 4];
        for (i, fit) in cascades.fits.iter().enumerate().take(4) {
            cascade_scale[i] = fit.scale.extend(0.0).to_array();
            cascade_offset[i] = fit.offset.extend(0.0).to_array();
            splits[i] = cascades.splits[i + 1];
            texel[i] = fit.texel.max_element();
        }
        let limited = if s.fit == Coverage::Scene { 0 } else { LIMITED };
        Uniforms {
            clip_from_world: clip_from_world.to_cols_array(),
            sun_view: crate::truth::cascades::light_from_world(toward(frame.state)).to_cols_array(),
            cascade_scale,
            cascade_offset,
            eye: eye.extend(1.0).to_array(),
            walker_eye: walker.eye.extend(1.0).to_array(),
            walker_forward: walker.forward.normalize().extend(0.0).to_array(),
            toward: toward(frame.state).extend(0.0).to_array(),
            splits,
            texel,
            near: cascades.splits[0],
            blend: if s.fit == Coverage::Cascades { s.blend } else { 0.0 },
            count: cascades.fits.len() as u32,
            flags: flags | limited,
            resolution: s.map_size as f32,
            _pad: [0.0; 3],
        }
    }
}

impl Lesson for CascadedShadows {
    /// The maps: layers × size² texels of 4 bytes (`Depth32Float`).
    fn memory_bytes(&self, _view: (u32, u32)) -> u64 {
        self.maps.as_ref().map_or(0, |m| m.maps.bytes())
    }

    /// Steps 1–3 submitted (the splits and fits on the CPU, each cascade's depth
    /// pass, the inset's picture); step 4, the camera pass, and the overlays as draws.
    fn render(&mut self, gpu: &Gpu, frame: &Frame<'_>, out: Out<'_>) -> Recorded {
        let state = frame.state;
        let s: Settings = state.settings();
        let aspect = match out {
            Out::Target(t) => t.width as f32 / t.height.max(1) as f32,
            // The screen's view, whose size the lesson is not told: its projection's.
            Out::Screen(_) => aspect_of(frame.clip_from_world),
        };
        let walker = super::walker(state, aspect);
        let cascades = maps(state, aspect);
        let count = (cascades.fits.len() as u32).min(self.max_layers.max(1));
        self.update_maps(gpu, s.map_size, count);
        self.update_bounds(frame);
        let (Some(maps), Some(bounds)) = (&self.maps, &self.bounds) else { return Recorded::Drawn };

        // Step 3: each cascade's depth, only the occluders in its box (the ground
        // casts onto nothing and is left out).
        // An orthographic box: no depth range the shader scales by.
        let views: Vec<LightView> =
            cascades.fits.iter().map(|fit| LightView::new(fit.clip_from_world, 0.0, 1.0)).collect();
        self.light_views.write(gpu, &views);
        let mut encoder =
            gpu.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("cascades") });
        let mut drawn = Drawn {
            triangles: frame.scene.triangle_count(),
            occluders: bounds.occluders.len(),
            other_draws: 1 + if s.inset { 3 } else { 0 } + u32::from(s.eye == Eye::Orbit),
            count_cut: (s.fit == Coverage::Cascades && drawn_count(&s) < s.cascades)
                .then_some(drawn_count(&s)),
            ..Drawn::default()
        };
        let scene = &frame.scene_gpu;
        let label = |i: usize| CASCADE_LABELS[i];
        shadow_map::render_layers(
            &mut encoder,
            &maps.maps,
            count as usize,
            &self.light_views,
            &self.depth_pipeline,
            label,
            out,
            |pass, i| {
                let (ranges, objects) = culled(&cascades.fits[i], &bounds.occluders);
                drawn.draw_calls.push((ranges.len() as u32, objects));
                scene.bind(pass);
                for range in ranges {
                    pass.draw_indexed(range, 0, 0..1);
                }
            },
        );

        let flags = if s.colors { TINT } else { 0 } | if s.heatmap { HEATMAP } else { 0 };
        let eye = picture_eye(state, aspect);
        let main = Self::uniforms(frame, &s, &cascades, &walker, frame.clip_from_world, eye, flags);
        gpu.queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&main));
        let orbit = s.eye == Eye::Orbit;
        let lines = frusta_lines(&walker, &cascades);
        if orbit {
            self.lines.set(gpu, frame.clip_from_world, &lines);
        }

        // The inset: the scene from straight above, tinted by cascade, with the
        // walker's frustum and each cascade's box.
        if s.inset && self.inset.is_none() {
            self.inset = Target::colour_only(gpu, INSET_SIZE, INSET_SIZE).ok();
            self.inset_image = self.inset.as_ref().map(|t| self.image.bind_group(gpu, &t.color_view));
        }
        let reach =
            if s.fit == Coverage::Scene { crate::truth::large_scene::GROUND_SIZE } else { s.distance };
        let above = inset_view(&walker, reach);
        let inset_uniforms =
            Self::uniforms(frame, &s, &cascades, &walker, above, walker.eye + Vec3::Y * 500.0, TINT);
        gpu.queue.write_buffer(&self.inset_uniforms, 0, bytemuck::bytes_of(&inset_uniforms));
        self.inset_lines.set(gpu, above, &lines);
        if let Some(inset) = self.inset.as_ref().filter(|_| s.inset) {
            let pipeline = self.camera.get(inset).clone();
            let bind_group = maps.inset_bind_group.clone();
            let scene = frame.scene_gpu.clone();
            let picture = draws(move |pass, _| {
                pass.set_pipeline(&pipeline);
                pass.set_bind_group(0, &bind_group, &[]);
                scene.draw_all(pass);
            });
            let (line_pipeline, inset_lines) =
                (self.inset_lines.pipeline(gpu, Out::Target(inset)), self.inset_lines.clone());
            let overlay = draws(move |pass, _| inset_lines.draw_with(&line_pipeline, pass));
            Passes::scene(tr("inset from above", "врезка сверху"), picture)
                .with_overlay(Some((tr("inset frusta", "врезка: пирамиды"), overlay)))
                .encode(&mut encoder, inset);
        }
        gpu.queue.submit([encoder.finish()]);
        drawn.cascades = Some(cascades);
        self.drawn = drawn;

        // Step 4: the camera pass.
        let pipeline = self.camera.for_out(gpu, out);
        let bind_group = maps.bind_group.clone();
        let scene = frame.scene_gpu.clone();
        let camera = draws(move |pass, _view| {
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &bind_group, &[]);
            scene.draw_all(pass);
        });
        let inset =
            self.inset_image.clone().filter(|_| s.inset).map(|image| (self.image.for_out(gpu, out), image));
        let lines = orbit.then(|| (self.lines.pipeline(gpu, out), self.lines.clone()));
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
        let label = tr("camera, cascade lookup", "камера, чтение каскадов");
        Recorded::Passes(
            Passes::scene(label, camera).with_overlay(Some((tr("overlays", "наложения"), overlay))),
        )
    }

    fn work(
        &mut self,
        state: &State,
        scene: &crate::truth::scene::Scene,
        budget: web_time::Duration,
    ) -> bool {
        self.live.work(state, scene, budget)
    }

    /// The live figures once measured: each map's wrong share and the shimmer, in
    /// percent (the page's `data-figures`).
    fn timings(&self) -> Vec<(&'static str, f64)> {
        const WRONG: [&str; 4] = ["wrong_pct_1", "wrong_pct_2", "wrong_pct_3", "wrong_pct_4"];
        let Ok(f) = self.live.current() else { return Vec::new() };
        let mut figures: Vec<(&'static str, f64)> =
            f.per_cascade.iter().zip(WRONG).map(|(t, name)| (name, t.share() * 100.0)).collect();
        figures.push(("shimmer_tight_pct", f.shimmer[0].share() * 100.0));
        figures.push(("shimmer_stable_pct", f.shimmer[1].share() * 100.0));
        figures
    }

    fn status(&self, lang: Lang) -> Vec<String> {
        let d = &self.drawn;
        let mut lines = Vec::new();
        let calls: u32 = d.draw_calls.iter().map(|(c, _)| c).sum::<u32>() + d.other_draws;
        lines.push(match lang {
            Lang::En => format!(
                "Scene: {} triangles, {} occluders; {calls} draw calls this frame (maps, camera, overlays)",
                d.triangles, d.occluders
            ),
            Lang::Ru => format!(
                "Сцена: треугольников — {}, заслоняющих объектов — {}; вызовов отрисовки за кадр — {calls} (карты, камера, наложения)",
                d.triangles, d.occluders
            ),
        });
        if let Some(c) = &d.cascades {
            for (i, (fit, w)) in c.fits.iter().zip(c.splits.windows(2)).enumerate() {
                let (calls, objects) = d.draw_calls.get(i).copied().unwrap_or((0, 0));
                let cm = fit.texel.max_element() * 100.0;
                lines.push(match lang {
                    Lang::En => format!(
                        "Map {}: {:.1}–{:.1} m, texel {cm:.1} cm, {objects} occluders in {calls} draws",
                        i + 1,
                        w[0],
                        w[1]
                    ),
                    Lang::Ru => format!(
                        "Карта {}: {:.1}–{:.1} м, тексель {cm:.1} см, заслоняющих объектов — {objects}, вызовов — {calls}",
                        i + 1,
                        w[0],
                        w[1]
                    ),
                });
            }
        }
        if let Some(n) = d.count_cut {
            lines.push(match lang {
                Lang::En => format!(
                    "Only {n} cascades at this map size: together they may take {} MiB.",
                    MAX_MAP_BYTES >> 20
                ),
                Lang::Ru => format!(
                    "При таком размере карты каскадов только {n}: вместе они могут занимать {} МиБ.",
                    MAX_MAP_BYTES >> 20
                ),
            });
        }
        lines.extend(figure_lines(&self.live, lang));
        if let Some(m) = &self.maps {
            let mib = self.memory_bytes((0, 0)) as f64 / (1024.0 * 1024.0);
            let (layers, size) = (m.maps.layers.len(), m.maps.size);
            lines.push(match lang {
                Lang::En if layers == 1 => format!("Map: 1 layer of {size}×{size}, {mib:.0} MiB"),
                Lang::En => format!("Maps: {layers} layers of {size}×{size}, {mib:.0} MiB"),
                Lang::Ru if layers == 1 => format!("Карта: 1 слой {size}×{size}, {mib:.0} МиБ"),
                Lang::Ru => format!("Карты: {layers} слоя по {size}×{size}, {mib:.0} МиБ"),
            });
        }
        lines
    }
}

/// The panel's lines of the live figures (`figures.rs`).
fn figure_lines(live: &super::figures::Live, lang: Lang) -> Vec<String> {
    use super::figures::{SHIMMER_STEP, SIZE};
    let pct = |t: &super::figures::Tally| format!("{:.2}%", t.share() * 100.0);
    match live.current() {
        Ok(f) => {
            let maps: Vec<String> =
                f.per_cascade.iter().enumerate().map(|(i, t)| format!("{} {}", i + 1, pct(t))).collect();
            let (w, h, cm) = (SIZE.0, SIZE.1, SHIMMER_STEP * 100.0);
            let [tight, stable] = &f.shimmer;
            vec![
                match lang {
                    Lang::En => format!("Wrong against the ray tracer ({w}×{h}), by map: {}", maps.join(", ")),
                    Lang::Ru => format!("Неверно по сравнению с трассировщиком ({w}×{h}), по картам: {}", maps.join(", ")),
                },
                match lang {
                    Lang::En => format!(
                        "Shimmer, a {cm:.0} cm step on: {} of the pixels change their verdict with tight fits, {} stabilised",
                        pct(tight),
                        pct(stable)
                    ),
                    Lang::Ru => format!(
                        "Мерцание, шаг {cm:.0} см: вердикт меняют {} пикселей при плотной подгонке, {} со стабилизацией",
                        pct(tight),
                        pct(stable)
                    ),
                },
            ]
        }
        Err(_) if live.playing() => vec![match lang {
            Lang::En => "The figures against the ray tracer are measured when the walk stops.".into(),
            Lang::Ru => "Сравнение с трассировщиком измеряется, когда идущий остановится.".into(),
        }],
        Err(Some(done)) => vec![match lang {
            Lang::En => format!("Measuring against the ray tracer: {:.0}%", done * 100.0),
            Lang::Ru => format!("Сравнение с трассировщиком: {:.0}%", done * 100.0),
        }],
        Err(None) => Vec::new(),
    }
}

/// Width over height of a perspective `clip_from_world` (its projection's x and y
/// scales): the screen's view, whose size the lesson is not told.
fn aspect_of(clip_from_world: Mat4) -> f32 {
    // clip_from_world = P · V with V orthonormal: P's columns' x and y scales are
    // the lengths of the first two rows' spatial parts.
    let row =
        |r: usize| Vec3::new(clip_from_world.col(0)[r], clip_from_world.col(1)[r], clip_from_world.col(2)[r]);
    let (sx, sy) = (row(0).length(), row(1).length());
    if sx > 0.0 && sy.is_finite() {
        sy / sx
    } else {
        16.0 / 9.0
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
