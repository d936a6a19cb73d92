//! The light-map bake, pure CPU: for every texel of the receiver's map, its centre
//! as a point of the receiver, which lights it sees (ray casting through the shared
//! `Occlusion` BVH), and the Lambert term. Progressive: `step` does as many rows as
//! a time budget allows, so a big bake spreads over frames without threads (the web
//! has none), and a new change simply starts a new `Bake`.

use crate::truth::scene::{Plane, ReceiverDesc};
use crate::truth::visibility::Occlusion;
use glam::Vec3;
use web_time::{Duration, Instant};

/// What a bake depends on: the receiver, the lights (position, on), the map size,
/// and the area-light samples.
#[derive(Clone, Debug, PartialEq)]
pub struct BakeInput {
    pub receiver: ReceiverDesc,
    /// Each light as its sample positions (one for a point light); empty when off.
    pub lights: Vec<Vec<Vec3>>,
    pub size: u32,
}

/// One texel: the direct-light factor (Lambert × visibility, averaged over the lights
/// on) and the visibility alone (the lesson's mask), both in 0..=255.
pub type Texel = [u8; 4];

pub struct Bake {
    pub input: BakeInput,
    pub texels: Vec<Texel>,
    next_row: u32,
    elapsed: Duration,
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

impl Bake {
    pub fn new(input: BakeInput) -> Self {
        let n = input.size as usize;
        Self { texels: vec![[0, 0, 0, 255]; n * n], input, next_row: 0, elapsed: Duration::ZERO }
    }

    pub fn done(&self) -> bool {
        self.next_row >= self.input.size
    }

    pub fn progress(&self) -> f32 {
        self.next_row as f32 / self.input.size.max(1) as f32
    }

    /// Bake time so far (the whole bake's, once done).
    pub fn elapsed(&self) -> Duration {
        self.elapsed
    }

    /// Bake rows until `budget` is spent (`None`: to the end). Returns the rows done.
    pub fn step(&mut self, occlusion: &Occlusion, budget: Option<Duration>) -> std::ops::Range<u32> {
        let start = Instant::now();
        let first = self.next_row;
        let n = self.input.size;
        while self.next_row < n {
            let j = self.next_row;
            for i in 0..n {
                let point = texel_centre(&self.input.receiver, n, i, j);
                self.texels[(j * n + i) as usize] =
                    bake_texel(occlusion, &self.input.receiver.plane, point, &self.input.lights);
            }
            self.next_row += 1;
            if budget.is_some_and(|b| start.elapsed() >= b) {
                break;
            }
        }
        self.elapsed += start.elapsed();
        first..self.next_row
    }

    /// Bytes the map takes: N² × 4 (RGBA8).
    pub fn bytes(&self) -> usize {
        self.texels.len() * 4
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
        }
    }

    /// A bake spread over many tiny steps equals a one-shot bake, texel for texel.
    #[test]
    fn progressive_equals_one_shot() {
        let scene = Scene::demo(ReceiverDesc::default());
        let occlusion = Occlusion::new(&scene);
        let mut once = Bake::new(input(64));
        once.step(&occlusion, None);
        let mut steps = Bake::new(input(64));
        let mut calls = 0;
        while !steps.done() {
            let rows = steps.step(&occlusion, Some(Duration::ZERO));
            assert_eq!(rows.len(), 1, "a zero budget still makes progress, one row at a time");
            calls += 1;
        }
        assert_eq!(calls, 64);
        assert!(once.done());
        assert_eq!(once.texels, steps.texels);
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
        assert_eq!(Bake::new(input(256)).bytes(), 256 * 256 * 4);
    }
}
