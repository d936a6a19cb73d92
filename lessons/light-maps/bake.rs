//! The light-map bake, pure CPU: for every texel of the receiver's map, its centre
//! as a point of the receiver, which lights it sees (ray casting through the shared
//! `Occlusion` BVH), and the Lambert term; then the same for every texel of the
//! occluders' atlas (`atlas.rs`), at the point of the triangle it covers, and the
//! atlas's padding rings copied from their charts (dilation). Progressive: `step`
//! does as many rows as a time budget allows, so a big bake spreads over frames
//! without threads (the web has none), and a new change simply starts a new `Bake`.

use super::atlas::{Atlas, Source};
use crate::truth::scene::{Plane, ReceiverDesc, Scene};
use crate::truth::visibility::Occlusion;
use glam::Vec3;
use std::sync::Arc;
use web_time::{Duration, Instant};

/// The atlas a bake of `input` uses.
pub fn atlas_for(scene: &Scene, input: &BakeInput) -> Atlas {
    Atlas::new(scene, input.density(), input.padding, input.max_side)
}

/// What a bake depends on: the receiver, the lights (position, on), the map size,
/// and the area-light samples.
#[derive(Clone, Debug, PartialEq)]
pub struct BakeInput {
    pub receiver: ReceiverDesc,
    /// Each light as its sample positions (one for a point light); empty when off.
    pub lights: Vec<Vec<Vec3>>,
    pub size: u32,
    /// The atlas's padding between charts, texels.
    pub padding: u32,
    /// The device's largest texture side: the atlas shrinks its density to fit.
    pub max_side: u32,
}

impl BakeInput {
    /// Texels per world unit on the receiver, the atlas's density too.
    pub fn density(&self) -> f32 {
        self.size as f32 / self.receiver.size
    }

    /// What the atlas's layout depends on (not the lights: a moved light re-bakes
    /// into the same layout).
    pub fn atlas_key(&self) -> AtlasKey {
        (self.receiver.clone(), self.size, self.padding, self.max_side)
    }
}

/// See [`BakeInput::atlas_key`]: the scene (its receiver builds it), the density,
/// the padding, the device's limit.
pub type AtlasKey = (ReceiverDesc, u32, u32, u32);

/// One texel: the direct-light factor (Lambert × visibility, averaged over the lights
/// on) and the visibility alone (the lesson's mask), both in 0..=255.
pub type Texel = [u8; 4];

pub struct Bake {
    pub input: BakeInput,
    /// The receiver's map, `size × size`.
    pub texels: Vec<Texel>,
    pub atlas: Arc<Atlas>,
    /// The atlas's texels, `atlas.width × atlas.height`; for an occluder texel
    /// R = the light, G and B = each light's cast visibility (see [`bake_surface_texel`]).
    pub atlas_texels: Vec<Texel>,
    next_row: u32,
    next_atlas_row: u32,
    elapsed: Duration,
}

/// What one `step` baked: rows of the receiver's map and of the atlas (all of the
/// atlas once its padding is filled in at the end).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Baked {
    pub receiver: std::ops::Range<u32>,
    pub atlas: std::ops::Range<u32>,
}

/// The world-space centre of texel (i, j) of an `n × n` map over the receiver.
pub fn texel_centre(receiver: &ReceiverDesc, n: u32, i: u32, j: u32) -> Vec3 {
    let (u, v) = receiver.plane.tangents();
    let half = receiver.size * 0.5;
    let s = -half + receiver.size * (i as f32 + 0.5) / n as f32;
    let t = -half + receiver.size * (j as f32 + 0.5) / n as f32;
    receiver.plane.point + u * s + v * t
}

/// One texel's light, exactly as the bake computes it.
pub fn bake_texel(occlusion: &Occlusion, plane: &Plane, point: Vec3, lights: &[Vec<Vec3>]) -> Texel {
    let on = lights.iter().filter(|l| !l.is_empty()).count().max(1) as f32;
    let (mut light, mut visible) = (0.0f32, 0.0f32);
    for samples in lights.iter().filter(|l| !l.is_empty()) {
        let per = 1.0 / samples.len() as f32;
        for &l in samples {
            if occlusion.visible(point, plane.normal, l) {
                visible += per;
                light += per * plane.normal.dot((l - point).normalize()).max(0.0);
            }
        }
    }
    let q = |x: f32| (x / on * 255.0).round().clamp(0.0, 255.0) as u8;
    [q(light), q(visible), 0, 255]
}

/// One occluder texel's light, exactly as the bake computes it: R, the direct
/// light (Lambert on the shading normal × visibility, averaged over the lights on,
/// as on the receiver); G and B, light 1's and light 2's *cast* visibility, the
/// share of its samples that nothing blocks. A sample the triangle faces away
/// from counts as unblocked there: that side's darkness (the attached shadow) is
/// the triangle's own normal against the baked light, which the shader knows
/// exactly per pixel, where the map would round it to texels.
pub fn bake_surface_texel(occlusion: &Occlusion, source: &Source, lights: &[Vec<Vec3>]) -> Texel {
    let on = lights.iter().filter(|l| !l.is_empty()).count().max(1) as f32;
    let (p, face) = (source.point, source.face_normal);
    let mut light = 0.0f32;
    let mut cast = [1.0f32; 2];
    for (k, samples) in lights.iter().enumerate().filter(|(_, l)| !l.is_empty()) {
        let per = 1.0 / samples.len() as f32;
        let mut seen = 0.0;
        for &l in samples {
            let faces = face.dot(l - p) > 0.0;
            if !faces {
                seen += per;
            } else if occlusion.visible(p, face, l) {
                seen += per;
                light += per * source.normal.dot((l - p).normalize()).max(0.0);
            }
        }
        if k < 2 {
            cast[k] = seen;
        }
    }
    let q = |x: f32| (x * 255.0).round().clamp(0.0, 255.0) as u8;
    [q(light / on), q(cast[0]), q(cast[1]), 255]
}

impl Bake {
    /// A bake of `input` over `scene` (the scene `input.receiver` builds): the
    /// receiver's map and the atlas of its occluders, laid out now, baked by `step`.
    pub fn new(input: BakeInput, scene: &Scene) -> Self {
        let atlas = Arc::new(atlas_for(scene, &input));
        Self::with_atlas(input, atlas)
    }

    /// The same with the atlas laid out already (it depends on the scene, the
    /// density and the padding, not on the lights: a moved light re-bakes into it).
    pub fn with_atlas(input: BakeInput, atlas: Arc<Atlas>) -> Self {
        let n = input.size as usize;
        Self {
            texels: vec![[0, 0, 0, 255]; n * n],
            atlas_texels: vec![[0, 0, 0, 255]; (atlas.width * atlas.height) as usize],
            atlas,
            input,
            next_row: 0,
            next_atlas_row: 0,
            elapsed: Duration::ZERO,
        }
    }

    pub fn done(&self) -> bool {
        self.next_row >= self.input.size && self.next_atlas_row > self.atlas.height
    }

    /// Rows baked over all rows (the receiver's, the atlas's, its padding as one).
    pub fn progress(&self) -> f32 {
        let all = self.input.size + self.atlas.height + 1;
        (self.next_row + self.next_atlas_row) as f32 / all.max(1) as f32
    }

    /// Bake time so far (the whole bake's, once done).
    pub fn elapsed(&self) -> Duration {
        self.elapsed
    }

    /// Bake rows until `budget` is spent (`None`: to the end): the receiver's, then
    /// the atlas's, then the atlas's padding. Returns the rows done.
    pub fn step(&mut self, occlusion: &Occlusion, budget: Option<Duration>) -> Baked {
        let start = Instant::now();
        let (first, first_atlas) = (self.next_row, self.next_atlas_row);
        let (n, w, h) = (self.input.size, self.atlas.width, self.atlas.height);
        let mut filled = false;
        // One row (or the padding) at a time, so that even a zero budget makes progress.
        loop {
            if self.next_row < n {
                let j = self.next_row;
                for i in 0..n {
                    let point = texel_centre(&self.input.receiver, n, i, j);
                    self.texels[(j * n + i) as usize] =
                        bake_texel(occlusion, &self.input.receiver.plane, point, &self.input.lights);
                }
                self.next_row += 1;
            } else if self.next_atlas_row < h {
                let j = self.next_atlas_row;
                for t in j * w..(j + 1) * w {
                    if let Some(source) = &self.atlas.sources[t as usize] {
                        self.atlas_texels[t as usize] =
                            bake_surface_texel(occlusion, source, &self.input.lights);
                    }
                }
                self.next_atlas_row += 1;
            } else if self.next_atlas_row == h {
                for &(t, src) in &self.atlas.fill {
                    self.atlas_texels[t as usize] = self.atlas_texels[src as usize];
                }
                self.next_atlas_row = h + 1;
                filled = true;
            } else {
                break;
            }
            if budget.is_some_and(|b| start.elapsed() >= b) {
                break;
            }
        }
        self.elapsed += start.elapsed();
        let atlas = if filled { 0..h } else { first_atlas.min(h)..self.next_atlas_row.min(h) };
        Baked { receiver: first..self.next_row, atlas }
    }

    /// Bytes the receiver's map takes: N² × 4 (RGBA8).
    pub fn bytes(&self) -> usize {
        self.texels.len() * 4
    }

    /// Bytes the receiver's map and the atlas take together.
    pub fn total_bytes(&self) -> usize {
        self.bytes() + self.atlas.bytes()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::truth::scene::Scene;

    fn input(size: u32) -> BakeInput {
        BakeInput {
            receiver: ReceiverDesc::default(),
            lights: vec![vec![Vec3::new(2.5, 7.0, 3.0)], vec![Vec3::new(-4.0, 6.0, -1.5)]],
            size,
            padding: 2,
            max_side: 4096,
        }
    }

    /// A bake spread over many tiny steps equals a one-shot bake, texel for texel.
    #[test]
    fn progressive_equals_one_shot() {
        let scene = Scene::demo(ReceiverDesc::default());
        let occlusion = Occlusion::new(&scene);
        let mut once = Bake::new(input(64), &scene);
        once.step(&occlusion, None);
        let mut steps = Bake::new(input(64), &scene);
        let mut calls = 0;
        while !steps.done() {
            let rows = steps.step(&occlusion, Some(Duration::ZERO));
            assert_eq!(
                rows.receiver.len() + rows.atlas.len().min(1),
                1,
                "a zero budget still makes progress, one row at a time"
            );
            calls += 1;
        }
        let h = steps.atlas.height;
        assert_eq!(calls, 64 + h + 1, "the receiver's rows, the atlas's, its padding");
        assert!(once.done());
        assert_eq!(once.texels, steps.texels);
        assert_eq!(once.atlas_texels, steps.atlas_texels);
        assert!(
            once.atlas_texels.iter().any(|t| t[1] == 0) && once.atlas_texels.iter().any(|t| t[1] == 255),
            "the occluders cast shadows on each other, and are lit"
        );
        assert!(
            once.texels.iter().any(|t| t[1] == 0) && once.texels.iter().any(|t| t[1] == 255),
            "shadow and light both baked"
        );
    }

    #[test]
    fn texel_centres_tile_the_receiver() {
        let r = ReceiverDesc::default();
        let c = texel_centre(&r, 4, 0, 0);
        assert!(
            (c - Vec3::new(-3.75, 0.0, 3.75)).length() < 1e-5
                || (c - Vec3::new(-3.75, 0.0, -3.75)).length() < 1e-5,
            "{c}"
        );
        assert!(r.plane.signed_distance(texel_centre(&r, 7, 3, 5)).abs() < 1e-6);
        let bake = Bake::new(input(256), &Scene::demo(r));
        assert_eq!(bake.bytes(), 256 * 256 * 4);
        assert_eq!(bake.total_bytes(), bake.bytes() + (bake.atlas.width * bake.atlas.height) as usize * 4);
    }
}
