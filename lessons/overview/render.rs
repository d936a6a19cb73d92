//! The overview: the render part, the GPU side of the lesson (its pipelines, textures
//! and passes); the course part (settings, card, exercises, the registry row) is
//! `mod.rs` beside it.

use super::*;
use crate::gpu::{Gpu, Out, Readback, Recorded, Target};
use web_time::Instant;

/// Tiles in a grid: the techniques, then the reference; two rows while they fit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    pub cols: u32,
    pub rows: u32,
}

impl Grid {
    pub fn for_tiles(tiles: u32) -> Self {
        let cols = tiles.div_ceil(2).max(1);
        Self { cols, rows: tiles.div_ceil(cols).max(1) }
    }

    /// The grid whose tiles are largest in a `width × height` view, and their size.
    /// A tile's aspect is kept between 4:3 and 16:9 (a cell outside that range gets a
    /// tile of the nearest aspect inside it), so with the course's six tiles a wide
    /// view gets 3 × 2, a squarer or taller one 2 × 3, and the tiles use the height
    /// they are given.
    pub fn for_view(tiles: u32, width: u32, height: u32) -> (Self, (u32, u32)) {
        let mut best: Option<(u64, Self, (u32, u32))> = None;
        for cols in 1..=tiles.max(1) {
            let grid = Self { cols, rows: tiles.div_ceil(cols).max(1) };
            let (cell_w, cell_h) = (width / grid.cols, height / grid.rows);
            let h = cell_h.min(cell_w * 3 / 4);
            let w = cell_w.min(h * 16 / 9);
            let size = (w.max(1), h.max(1));
            let area = w as u64 * h as u64;
            // Ties go to the grid with fewer rows (the one the lesson has always had).
            if best.as_ref().is_none_or(|(a, g, _)| area > *a || (area == *a && grid.rows < g.rows)) {
                best = Some((area, grid, size));
            }
        }
        let (_, grid, size) = best.expect("at least one grid");
        (grid, size)
    }

    /// The top-left pixel of tile `k` of size `tile`.
    fn origin(self, k: u32, tile: (u32, u32)) -> wgpu::Origin3d {
        wgpu::Origin3d { x: (k % self.cols) * tile.0, y: (k / self.cols) * tile.1, z: 0 }
    }
}

struct Tile {
    desc: &'static LessonDesc,
    stage: Stage,
    target: Target,
    /// The state and size the mask below belongs to.
    measured: Option<(State, u32, u32)>,
    readback: Option<Readback>,
    mask: Option<Vec<u8>>,
    stats: Option<(MaskStats, Vec<Verdict>)>,
    /// What its place in the view shows: the state drawn, and whether the heatmap
    /// was painted over it. A tile whose state has not moved is not drawn again.
    shown: Option<(State, bool)>,
}

impl Tile {
    /// Take the mask once the GPU has it, then score it against the truth.
    fn collect(&mut self, truth: Option<&Truth>) {
        if let Some(result) = self.readback.as_ref().and_then(Readback::try_take) {
            match result {
                Ok(mask) => self.mask = Some(mask),
                Err(e) => log::error!("overview, {}: {e}", self.desc.id),
            }
            self.readback = None;
        }
        if let (Some(mask), Some(truth), None) = (&self.mask, truth, &self.stats) {
            self.stats = Some(MaskStats::compare(mask, truth, None));
        }
    }
}

type TruthKey = (Vec3, Vec3, crate::truth::camera::OrbitCamera, u32, u32);

pub struct Overview {
    tiles: Vec<Tile>,
    tile_size: (u32, u32),
    grid: Grid,
    view_height: u32,
    tracer: Option<(TruthKey, Tracer)>,
    truth: Option<(TruthKey, Truth)>,
    /// The last view had fewer pixels than the grid has tiles.
    too_small: bool,
    /// The view's image the tiles were last composed into (a new one, or a new
    /// tile size, is cleared and composed afresh), and the truth its reference
    /// tile shows.
    composed_into: Option<wgpu::Texture>,
    reference_shown: Option<TruthKey>,
}

impl Overview {
    pub fn new(_gpu: &Gpu) -> Self {
        let grid = Grid::for_tiles(techniques().count() as u32 + 1);
        Self {
            tiles: Vec::new(),
            tile_size: (0, 0),
            grid,
            view_height: 0,
            tracer: None,
            truth: None,
            too_small: false,
            composed_into: None,
            reference_shown: None,
        }
    }

    /// Each tile's last frame time (ms) and whether it is GPU time: where the device
    /// has timestamp queries and a frame has been read back; else the CPU time of
    /// recording it (the GPU works on asynchronously).
    fn tile_times(&self) -> Vec<(f64, bool)> {
        self.tiles
            .iter()
            .map(|tile| {
                if let Some(timer) = &tile.target.timer {
                    timer.poll();
                }
                let t = tile.stage.frame_times(&tile.target);
                t.gpu_total().map_or((t.cpu_ms, false), |ms| (ms, true))
            })
            .collect()
    }

    /// A tile row's height as a fraction of the view's.
    /// The techniques and the reference.
    fn tile_count(&self) -> u32 {
        techniques().count() as u32 + 1
    }

    fn row_fraction(&self) -> f32 {
        self.tile_size.1 as f32 / self.view_height.max(1) as f32
    }

    fn ensure_tiles(&mut self, gpu: &Gpu, size: (u32, u32), overview: &State) {
        if self.tile_size == size && !self.tiles.is_empty() {
            return;
        }
        self.tiles.clear();
        for desc in techniques() {
            let Some(state) = desc.tile_state(overview, gpu.max_texture_size()) else { continue };
            let target = match Target::new(gpu, size.0, size.1) {
                Ok(target) => target,
                Err(e) => {
                    log::error!("overview tile {}: {e}", desc.id);
                    continue;
                }
            };
            let stage = Stage::with_state(gpu, state);
            self.tiles.push(Tile {
                desc,
                stage,
                target,
                measured: None,
                readback: None,
                mask: None,
                stats: None,
                shown: None,
            });
        }
        self.tile_size = size;
    }

    /// Trace the truth for the current light and camera, within `budget` (the
    /// frame's, less what the tiles spent; at least a few rows a frame).
    fn advance_truth(&mut self, frame: &Frame<'_>, budget: Option<web_time::Duration>) {
        let s = frame.state;
        let (w, h) = self.tile_size;
        let key = (s.common.light, s.common.plane_normal, s.common.camera, w, h);
        if self.truth.as_ref().is_some_and(|(k, _)| *k == key) {
            return;
        }
        if self.tracer.as_ref().is_none_or(|(k, _)| *k != key) {
            let scene = Scene::demo(frame.scene.receiver.clone());
            let clip_from_world = s.clip_from_world(w, h);
            let tracer =
                Tracer::new(&TruthMesh::from_scene(&scene), clip_from_world, s.truth_light(&scene), w, h);
            self.tracer = Some((key, tracer));
        }
        let Some((_, tracer)) = &mut self.tracer else { return };
        let start = Instant::now();
        while !tracer.done() {
            tracer.rows(4);
            if budget.is_some_and(|b| start.elapsed() >= b) {
                break;
            }
        }
        if tracer.done() {
            if let Some((key, tracer)) = self.tracer.take() {
                self.truth = Some((key, tracer.finish()));
            }
        }
    }

    /// Render every tile whose state moved into its own target and copy it into
    /// place; once the truth for the current light and camera is traced, read back
    /// the masks not yet measured. (Not before: the score needs the truth anyway,
    /// and a read-back waits for the GPU, so a frame in the middle of a drag would
    /// pay for one it cannot use.)
    fn render_tiles(
        &mut self,
        gpu: &Gpu,
        frame: &Frame<'_>,
        budget_left: impl Fn() -> Option<web_time::Duration>,
        target: &Target,
        encoder: &mut wgpu::CommandEncoder,
    ) {
        let size = self.tile_size;
        let heatmap = own_settings(frame.state).heatmap;
        let truth_ready = self.truth.is_some() && self.tracer.is_none();
        for (k, tile) in self.tiles.iter_mut().enumerate() {
            if let Some(state) = tile.desc.tile_state(frame.state, gpu.max_texture_size()) {
                tile.stage.state = state;
            }
            tile.stage.budget = budget_left();
            tile.stage.redraw = frame.redraw;
            let busy = tile.stage.progress().is_some();
            let painted = heatmap && tile.stats.is_some();
            let moved =
                tile.shown.as_ref().is_none_or(|(state, p)| *state != tile.stage.state || *p != painted);
            if busy || frame.redraw || moved {
                tile.stage.render(gpu, &tile.target);
                let origin = self.grid.origin(k as u32, size);
                // The tiles' masks too, where the view keeps one (the tests and the CLI).
                let masks = tile.target.mask().ok().zip(target.mask().ok());
                for (from, to) in std::iter::once((&tile.target.color, &target.color)).chain(masks) {
                    let to = wgpu::TexelCopyTextureInfo {
                        texture: to,
                        mip_level: 0,
                        origin,
                        aspect: wgpu::TextureAspect::All,
                    };
                    encoder.copy_texture_to_texture(from.as_image_copy(), to, from.size());
                }
                tile.shown = Some((tile.stage.state.clone(), false));
            }
            // A new state (once its slow work is done) gets its mask read back.
            let measured = tile
                .measured
                .as_ref()
                .is_some_and(|(state, w, h)| *state == tile.stage.state && (*w, *h) == size);
            if !measured {
                tile.mask = None;
                tile.stats = None;
                if truth_ready && tile.stage.progress().is_none() && tile.readback.is_none() {
                    // Tiles are made with masks; the `if let` only spells that out.
                    if let Ok(mask) = tile.target.mask() {
                        tile.readback = Some(Readback::copy(gpu, encoder, mask));
                        tile.measured = Some((tile.stage.state.clone(), size.0, size.1));
                    }
                }
            }
        }
    }

    /// Paint `image` (a tile-sized RGBA8 picture) over tile `k`.
    fn write_tile(&self, gpu: &Gpu, target: &Target, image: &[u8], k: u32) {
        let (w, h) = self.tile_size;
        gpu.queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &target.color,
                mip_level: 0,
                origin: self.grid.origin(k, self.tile_size),
                aspect: wgpu::TextureAspect::All,
            },
            image,
            wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(w * 4), rows_per_image: Some(h) },
            wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
        );
    }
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
    fn render(&mut self, gpu: &Gpu, frame: &Frame<'_>, out: Out<'_>) -> Recorded {
        // Several passes over its own picture: into a target only (`on_screen` off).
        let Some(target) = out.target() else { return Recorded::Drawn };
        let mut encoder =
            gpu.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("overview") });
        // A view with fewer pixels than tiles (`bench --size 1x1`) shows only that.
        let (grid, size) = Grid::for_view(self.tile_count(), target.width, target.height);
        self.too_small = target.width < grid.cols || target.height < grid.rows;
        // A new image, or new tiles: clear the whole view (tiles may not fill it to
        // the last pixel) and draw every tile into it again.
        if self.too_small
            || frame.redraw
            || self.composed_into.as_ref() != Some(&target.color)
            || self.tile_size != size
        {
            drop(target.scene_pass(&mut encoder, tr("clear", "очистка")));
            self.composed_into = Some(target.color.clone());
            self.reference_shown = None;
            for tile in &mut self.tiles {
                tile.shown = None;
            }
        }
        if self.too_small {
            self.composed_into = None;
            gpu.queue.submit([encoder.finish()]);
            return Recorded::Drawn;
        }
        // The grid follows the view's shape (its tiles are rebuilt when their size changes).
        self.grid = grid;
        self.ensure_tiles(gpu, size, frame.state);
        self.view_height = target.height;
        // One budget for the frame's slow work, shared: the tiles' first (a re-bake
        // is part of the picture), then the truth's, each getting what is left of
        // it. Headless (no budget) the truth comes first, so that the masks are read
        // back against it in this very frame.
        let start = Instant::now();
        let left = || frame.budget.map(|b| b.saturating_sub(start.elapsed()));
        if frame.budget.is_none() {
            self.advance_truth(frame, None);
        }
        self.render_tiles(gpu, frame, left, target, &mut encoder);
        if frame.budget.is_some() {
            self.advance_truth(frame, left());
        }
        gpu.queue.submit([encoder.finish()]);
        for readback in self.tiles.iter_mut().filter_map(|t| t.readback.as_mut()) {
            readback.request();
        }
        if frame.budget.is_none() {
            // Headless (CLI, tests): finish now.
            if let Err(e) = gpu.device.poll(wgpu::PollType::wait_indefinitely()) {
                log::error!("overview: waiting for the GPU: {e}");
            }
        }
        let truth = self.truth.as_ref().map(|(_, t)| t);
        for tile in &mut self.tiles {
            tile.collect(truth);
        }
        // The reference tile, and the heatmaps over the technique tiles (each once).
        if let Some((key, truth)) = &self.truth {
            if self.reference_shown.as_ref() != Some(key) {
                self.write_tile(gpu, target, &reference_image(truth), self.tiles.len() as u32);
                self.reference_shown = Some(*key);
            }
        }
        if own_settings(frame.state).heatmap {
            for k in 0..self.tiles.len() {
                let tile = &self.tiles[k];
                if let (Some((_, verdicts)), Some(mask), Some((_, false))) =
                    (&tile.stats, &tile.mask, &tile.shown)
                {
                    self.write_tile(gpu, target, &heatmap(verdicts, mask), k as u32);
                    if let Some((_, painted)) = &mut self.tiles[k].shown {
                        *painted = true;
                    }
                }
            }
        }
        Recorded::Drawn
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
        if self.too_small {
            let (cols, rows) = (self.grid.cols, self.grid.rows);
            return vec![if en {
                format!("The view is too small for the {cols}×{rows} tiles.")
            } else {
                format!("Вид слишком мал для {cols}×{rows} плиток.")
            }];
        }
        let times = self.tile_times();
        let gpu = times.iter().all(|&(_, gpu)| gpu);
        let mut lines = vec![match (gpu, en) {
            (true, true) => "GPU time per tile (last frame), wrong pixels against the ray tracer:",
            (true, false) => "Время GPU на плитку (последний кадр), неверные пиксели относительно трассировки:",
            (false, true) => "CPU time per tile (recording; this backend reports no GPU time), wrong pixels against the ray tracer:",
            (false, false) => "Время CPU на плитку (запись; этот бэкенд не сообщает время GPU), неверные пиксели относительно трассировки:",
        }
        .to_string()];
        let ms = if en { "ms" } else { "мс" };
        for (tile, &(time, _)) in self.tiles.iter().zip(&times) {
            let title = tile.desc.title.get(lang);
            let res =
                tile.stage.state.resolution().map_or(String::new(), |(spec, v)| format!("{}={v}", spec.key));
            lines.push(match &tile.stats {
                Some((st, _)) => {
                    let pct = |n: usize| 100.0 * n as f64 / st.covered.max(1) as f64;
                    let (wrong, false_shadow, missed) = (pct(st.covered - st.agree), pct(st.false_shadow), pct(st.missed_shadow));
                    if en {
                        format!("{title} ({res}): {time:.2} ms, {wrong:.2}% wrong ({false_shadow:.2}% false shadow, {missed:.2}% missed)")
                    } else {
                        format!("{title} ({res}): {time:.2} мс, {wrong:.2}% неверно ({false_shadow:.2}% ложной тени, {missed:.2}% пропущенной)")
                    }
                }
                None => format!("{title}: {time:.2} {ms}, …"),
            });
        }
        if gpu {
            let mut ranked: Vec<(&str, f64)> =
                self.tiles.iter().zip(&times).map(|(tile, &(t, _))| (tile.desc.title.get(lang), t)).collect();
            ranked.sort_by(|a, b| a.1.total_cmp(&b.1));
            let order: Vec<String> = ranked.iter().map(|(title, t)| format!("{title} {t:.2} {ms}")).collect();
            lines.push(format!(
                "{} {}",
                if en { "Fastest first:" } else { "От быстрого к медленному:" },
                order.join(" < ")
            ));
        }
        lines
    }

    fn inner_gpu_times(&self) -> Vec<(crate::i18n::Tr, f64)> {
        let times = self.tile_times();
        self.tiles
            .iter()
            .zip(times)
            .filter(|(_, (_, gpu))| *gpu)
            .map(|(t, (ms, _))| (t.desc.title, ms))
            .collect()
    }

    fn gpu_times_pending(&self) -> bool {
        self.tiles.iter().any(|tile| tile.target.timer.as_ref().is_some_and(|t| t.pending()))
    }

    fn one_view(&self) -> bool {
        false
    }

    fn labels(&self, lang: Lang) -> Vec<([f32; 2], String)> {
        let (cols, row) = (self.grid.cols as f32, self.row_fraction());
        let at =
            |k: usize| [(k as u32 % self.grid.cols) as f32 / cols, (k as u32 / self.grid.cols) as f32 * row];
        let mut labels: Vec<([f32; 2], String)> = self
            .tiles
            .iter()
            .enumerate()
            .map(|(k, tile)| {
                let title = tile.desc.title.get(lang);
                let figure = tile
                    .stats
                    .as_ref()
                    .map(|(s, _)| format!(" · {:.2}%", 100.0 * (1.0 - s.agreement())))
                    .unwrap_or_default();
                (at(k), format!("{title}{figure}"))
            })
            .collect();
        labels.push((
            at(self.tiles.len()),
            tr("Ray-traced reference", "Эталон: трассировка лучей").get(lang).to_string(),
        ));
        labels
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_fits_every_technique_and_the_reference() {
        assert_eq!(Grid::for_tiles(6), Grid { cols: 3, rows: 2 });
        assert_eq!(Grid::for_tiles(7), Grid { cols: 4, rows: 2 });
        assert_eq!(Grid::for_tiles(2), Grid { cols: 1, rows: 2 });
        for n in 1..20 {
            let g = Grid::for_tiles(n);
            assert!(g.cols * g.rows >= n);
        }
    }

    #[test]
    fn the_grid_follows_the_view_and_uses_its_height() {
        // A wide view: three across; tiles of 4:3 at most.
        assert_eq!(Grid::for_view(6, 640, 360), (Grid { cols: 3, rows: 2 }, (213, 159)));
        // The lesson page at 960×640 (a 535×461 view beside the controls): two across,
        // three down, and the tiles fill the height.
        let (grid, (w, h)) = Grid::for_view(6, 535, 461);
        assert_eq!(grid, Grid { cols: 2, rows: 3 });
        assert!(h * 3 >= 450 && w * 2 >= 500, "{w}x{h}");
        for (width, height) in [(1, 1), (1920, 1080), (300, 900), (5000, 10)] {
            let (grid, (w, h)) = Grid::for_view(6, width, height);
            assert!(grid.cols * grid.rows >= 6 && w >= 1 && h >= 1);
            assert!(
                w * grid.cols <= width.max(grid.cols) && h * grid.rows <= height.max(grid.rows),
                "{width}x{height}"
            );
        }
    }

    /// Each technique's shared settings, in registry order, its resolution first;
    /// then the overview's own.
    #[test]
    fn the_controls_come_from_the_registry_in_order() {
        let keys: Vec<&str> = specs().iter().map(|s| s.key).collect();
        let mut expected = Vec::new();
        for desc in crate::course::lessons::techniques() {
            let shared = desc.overview.as_ref().unwrap().shared;
            assert_eq!(Some(shared[0].1), desc.resolution, "{}: the tile's resolution first", desc.id);
            expected.extend(shared.iter().map(|(spec, _)| spec.key));
        }
        expected.extend(["heatmap", "plot", "plot-x"]);
        assert_eq!(keys, expected);
        assert!(keys.starts_with(&["vs-cells", "ps-samples", "sv-segments", "sm-map-size", "lm-texels"]));
    }
}
