//! The current view's agreement with the ray-traced truth, measured small while the
//! Shader tab is open, so that an edit's effect is a number as well as a picture,
//! and in a lesson with an area light all the while the controls are shown: the
//! soft figures against the light's visible share, and their signed heatmap.
//! The lesson renders its mask into a [`PROBE_WIDTH`]-wide target of the view's
//! aspect, read back without blocking; the CPU ray caster traces the same view a
//! few rows per frame meanwhile (the overview's figures, the same comparison).

use crate::course::lesson::State;
use crate::course::stage::Stage;
use crate::gpu::{Gpu, Readback, Target};
use crate::truth::reference::{soft_heatmap, MaskStats, SoftStats, Tracer};
use crate::truth::scene::Role;
use web_time::{Duration, Instant};

/// The probe's width in pixels: 160 × 90 for a 16:9 view, 14 400 rays, a few
/// frames' spare time in the browser; enough to tell 46% acne from 0.1%.
pub const PROBE_WIDTH: u32 = crate::state::exercise::CHECK_WIDTH;

/// CPU time a frame gives the ray caster.
const TRACE_BUDGET: Duration = Duration::from_millis(6);

/// A figure: the view measured at `width × height`.
#[derive(Clone, Debug, PartialEq)]
pub struct Agreement {
    pub width: u32,
    pub height: u32,
    /// The shader version it was measured with.
    pub version: u64,
    pub stats: MaskStats,
    /// Under an area light: the drawn visibility against the share of the light
    /// each floor pixel sees, and the signed error as an RGBA8 image (red: too
    /// dark, blue: too light).
    pub soft: Option<(SoftStats, Vec<u8>)>,
    /// The pixels the technique gets wrong, RGBA8 over the view: red where it draws
    /// shadow on lit ground, blue where it misses a shadow, clear elsewhere.
    pub wrong: Vec<u8>,
}

/// The wrong pixels of a comparison as an overlay ([`Agreement::wrong`]).
pub fn wrong_pixels(verdicts: &[crate::truth::reference::Verdict]) -> Vec<u8> {
    use crate::truth::reference::Verdict;
    verdicts
        .iter()
        .flat_map(|v| match v {
            Verdict::FalseShadow => [255, 60, 60, 220],
            Verdict::MissedShadow => [60, 140, 255, 220],
            Verdict::Agree | Verdict::Uncovered => [0, 0, 0, 0],
        })
        .collect()
}

type Key = (State, u64, u32, u32);

/// A measurement under way: its mask on the way back, its truth being traced.
struct Running {
    key: Key,
    readback: Option<Readback>,
    mask: Option<Vec<u8>>,
    tracer: Tracer,
}

#[derive(Default)]
pub struct Probe {
    target: Option<Target>,
    running: Option<Running>,
    measured: Option<Key>,
    pub last: Option<Agreement>,
    /// Figures measured so far: a new `last` has a new count (what an image made
    /// of it, the heatmap's texture, is kept by).
    pub count: u64,
}

/// The state a figure is of: its lesson's view-only settings
/// ([`crate::course::lesson::LessonDesc::view_only`], a heatmap's toggle) at their
/// defaults, since they show a figure and change none.
fn measured(state: &State) -> State {
    let mut state = state.clone();
    let desc = state.desc();
    for spec in desc.specs().iter().filter(|s| desc.view_only.contains(&s.key)) {
        state.set_value(spec.key, spec.default);
    }
    state
}

fn size(aspect: f32) -> (u32, u32) {
    (PROBE_WIDTH, ((PROBE_WIDTH as f32 / aspect.max(0.1)).round() as u32).clamp(16, 320))
}

impl Probe {
    /// Measure the stage's view again when its state or its shader (`version`)
    /// changed, carry on with a measurement under way, and say whether a new
    /// figure arrived. `aspect` is the view's width over its height.
    pub fn update(&mut self, gpu: &Gpu, stage: &mut Stage, version: u64, aspect: f32) -> bool {
        let (w, h) = size(aspect);
        let key = (measured(&stage.state), version, w, h);
        if self.running.is_none() && self.measured.as_ref() != Some(&key) && stage.progress().is_none() {
            self.start(gpu, stage, key);
        }
        let Some(run) = &mut self.running else { return false };
        if let Some(result) = run.readback.as_ref().and_then(Readback::try_take) {
            run.readback = None;
            match result {
                Ok(pixels) => run.mask = Some(pixels),
                Err(e) => {
                    log::warn!("the truth probe's read-back failed: {e}");
                    self.measured = Some(run.key.clone());
                    self.running = None;
                    return false;
                }
            }
        }
        let start = Instant::now();
        while !run.tracer.done() && start.elapsed() < TRACE_BUDGET {
            run.tracer.rows(4);
        }
        if !(run.tracer.done() && run.mask.is_some()) {
            return false;
        }
        let Some(Running { key, mask: Some(mask), tracer, .. }) = self.running.take() else { return false };
        let truth = tracer.finish();
        let (stats, verdicts) = MaskStats::compare(&mask, &truth, None);
        let soft =
            key.0.desc().area_light.is_some().then(|| {
                (SoftStats::compare(&mask, &truth, Some(Role::Receiver)), soft_heatmap(&mask, &truth))
            });
        let wrong = wrong_pixels(&verdicts);
        self.last = Some(Agreement { width: key.2, height: key.3, version: key.1, stats, soft, wrong });
        self.measured = Some(key);
        self.count += 1;
        true
    }

    /// Whether [`Probe::update`] would render `state` this frame: it draws with the
    /// lesson, so the view is then not drawn on the screen (the probe would
    /// overwrite the uniforms the screen's draws read).
    pub fn will_render(&self, state: &State, version: u64, aspect: f32) -> bool {
        let (w, h) = size(aspect);
        self.running.is_none()
            && self
                .measured
                .as_ref()
                .is_none_or(|k| (&k.0, k.1, k.2, k.3) != (&measured(state), version, w, h))
    }

    /// The last figure, if it was measured with the shader `version` (one of an
    /// earlier shader is not this one's).
    pub fn figure(&self, version: u64) -> Option<&Agreement> {
        self.last.as_ref().filter(|a| a.version == version)
    }

    /// The last figure, if it is of `state` drawn with the shader `version` (and
    /// nothing newer is being measured).
    pub fn current(&self, state: &State, version: u64) -> Option<&Agreement> {
        let key = self.measured.as_ref()?;
        (self.running.is_none() && key.0 == measured(state) && key.1 == version).then_some(())?;
        self.last.as_ref()
    }

    /// Whether a measurement is under way (the app keeps repainting for it).
    pub fn busy(&self) -> bool {
        self.running.is_some()
    }

    /// How far the measurement under way is, 0 to 1: its ray tracer's BVH (a large
    /// model's takes a while), then its rows.
    pub fn progress(&self) -> Option<f32> {
        self.running.as_ref().map(|r| r.tracer.progress())
    }

    fn start(&mut self, gpu: &Gpu, stage: &mut Stage, key: Key) {
        let (w, h) = (key.2, key.3);
        if self.target.as_ref().is_none_or(|t| (t.width, t.height) != (w, h)) {
            match Target::new(gpu, w, h) {
                Ok(t) => self.target = Some(t),
                Err(e) => {
                    log::warn!("the truth probe cannot render at {w}×{h}: {e}");
                    self.measured = Some(key);
                    return;
                }
            }
        }
        let Some(target) = &self.target else { return };
        // Made by `Target::new`, so it has its mask; the `else` only spells that out.
        let Ok(mask) = target.mask() else { return };
        stage.render(gpu, target);
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        let mut readback = Readback::copy(gpu, &mut encoder, mask);
        gpu.queue.submit([encoder.finish()]);
        readback.request();
        let state = &key.0;
        let scene = state.desc().scene_of(state);
        let tracer = state.tracer(&scene, w, h);
        self.running = Some(Running { key, readback: Some(readback), mask: None, tracer });
    }
}

#[cfg(test)]
mod tests {
    use crate::course::lessons::LESSONS;

    /// A view-only key that names no setting of its lesson would leave the probe
    /// measuring again on a toggle it was meant to ignore.
    #[test]
    fn every_view_only_key_is_a_setting_of_its_lesson() {
        for desc in LESSONS {
            for key in desc.view_only {
                assert!(desc.specs().iter().any(|s| s.key == *key), "{}: `{key}` is no setting", desc.id);
            }
        }
    }
}
