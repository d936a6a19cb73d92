//! The trade-off plot's measurements, a few steps a frame: each point of the
//! [`plan`] rendered into one target at [`SIZE`] by its technique's stage (one stage
//! per technique, its state changed from point to point), warmed until its slow
//! work (a bake) is done, timed over [`TIMED_FRAMES`] frames one read-back at a
//! time, its mask read back without blocking and scored against the ray tracer's
//! truth for its scene, traced a few rows at a time meanwhile. The app calls
//! [`Sweep::update`] every frame; the CLI calls it with no budget and waits on
//! the GPU between calls. The points are the ones `shadowlab compare` would print
//! for the same states: the same truth, the same comparison.

use super::tradeoff::{plan, Point, PointSpec, SIZE};
use crate::course::lesson::State;
use crate::course::stage::median;
use crate::course::stage::Stage;
use crate::gpu::{Gpu, Readback, Target};
use crate::truth::reference::{MaskStats, Tracer, Truth, TruthMesh};
use crate::truth::scene::{ReceiverDesc, Scene};
use web_time::{Duration, Instant};

/// Frames timed per point (the median is kept).
pub const TIMED_FRAMES: usize = 3;

/// Where the point being measured stands.
enum Phase {
    /// Its stage is set up on the next step.
    Start,
    /// Frames until the lesson's slow work is done (a bake), then one more.
    Warm,
    /// Timed frames: each rendered once the timer has no read-back in flight, then
    /// its timings awaited.
    Timed { rendered: bool, gpu: Vec<f64>, cpu: Vec<f64> },
    /// The mask on its way back.
    Reading { readback: Option<Readback>, mask: Option<Vec<u8>>, gpu: Vec<f64>, cpu: Vec<f64>, memory: u64 },
}

/// Why a sweep is not measuring.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stopped {
    Done,
    /// Cancelled by the student: the points measured so far stay, labelled.
    Cancelled,
}

pub struct Sweep {
    plan: Vec<PointSpec>,
    /// Whether a plan has been made (a sweep started).
    planned: bool,
    size: (u32, u32),
    target: Option<Target>,
    stages: Vec<Stage>,
    next: usize,
    phase: Phase,
    points: Vec<Option<Point>>,
    /// The last sweep's points, shown until this one measures their curve's value.
    stale: Vec<Point>,
    truths: Vec<(ReceiverDesc, Truth)>,
    tracer: Option<(ReceiverDesc, Tracer)>,
    /// The view the truths are of.
    truth_view: Option<ViewKey>,
    stopped: Option<Stopped>,
    started: Option<Instant>,
    /// Wall time of the last finished sweep (ms).
    pub took_ms: Option<f64>,
    /// A sentence about what could not be measured (a target the device refused).
    pub problem: Option<String>,
}

impl Default for Sweep {
    fn default() -> Self {
        Self::new(SIZE)
    }
}

impl Sweep {
    pub fn new(size: (u32, u32)) -> Self {
        Self {
            plan: Vec::new(),
            planned: false,
            size,
            target: None,
            stages: Vec::new(),
            next: 0,
            phase: Phase::Start,
            points: Vec::new(),
            stale: Vec::new(),
            truths: Vec::new(),
            tracer: None,
            truth_view: None,
            stopped: None,
            started: None,
            took_ms: None,
            problem: None,
        }
    }

    /// Follow the overview's state (a new plan when it moved; the measured points
    /// stay until replaced), then measure for up to `budget` (`None`: until the
    /// GPU must be waited for). True when a point arrived.
    pub fn update(&mut self, gpu: &Gpu, overview: &State, budget: Option<Duration>) -> bool {
        // A new plan when a point's state moved (the light, the camera, a tile's
        // setting), not when the overview's copy of a knob did (a click on a point).
        let fresh = plan(overview, gpu.max_texture_size());
        let same = self.planned
            && fresh.len() == self.plan.len()
            && fresh.iter().zip(&self.plan).all(|(a, b)| a.state == b.state);
        if !same {
            self.restart_with(fresh, overview);
        }
        if self.stopped.is_some() || self.problem.is_some() {
            return false;
        }
        let start = Instant::now();
        let mut arrived = false;
        loop {
            match self.step(gpu, budget) {
                Step::Progress => {}
                Step::Point => arrived = true,
                Step::Wait => break,
            }
            if self.stopped.is_some() || budget.is_some_and(|b| start.elapsed() >= b) {
                break;
            }
        }
        arrived
    }

    /// Start again from the first point (the "Measure again" button).
    pub fn restart(&mut self, gpu: &Gpu, overview: &State) {
        self.restart_with(plan(overview, gpu.max_texture_size()), overview);
    }

    fn restart_with(&mut self, plan: Vec<PointSpec>, overview: &State) {
        // The newest figure of each state stays, until measured anew.
        let mut old: Vec<Point> = self.points.drain(..).flatten().collect();
        for p in std::mem::take(&mut self.stale) {
            if !old.iter().any(|q| (q.technique, q.variant, q.value) == (p.technique, p.variant, p.value)) {
                old.push(p);
            }
        }
        self.stale = old;
        self.plan = plan;
        self.points = vec![None; self.plan.len()];
        self.planned = true;
        self.next = 0;
        self.phase = Phase::Start;
        self.stopped = None;
        self.started = Some(Instant::now());
        self.took_ms = None;
        // Truths stay for the same light, plane, camera and size (a tile setting
        // changed), and only for the receivers the new plan has.
        if self.truth_view != Some(view_key(overview, self.size)) {
            self.truths.clear();
        }
        let receivers: Vec<ReceiverDesc> = self.plan.iter().map(|p| p.desc.receiver_of(&p.state)).collect();
        self.truths.retain(|(d, _)| receivers.contains(d));
        self.tracer = None;
        self.truth_view = Some(view_key(overview, self.size));
    }

    /// Stop measuring; what was measured stays (labelled as a partial sweep).
    pub fn cancel(&mut self) {
        if self.stopped.is_none() {
            self.stopped = Some(Stopped::Cancelled);
            self.phase = Phase::Start;
        }
    }

    pub fn stopped(&self) -> Option<Stopped> {
        self.stopped
    }

    /// Points measured of those planned.
    pub fn progress(&self) -> (usize, usize) {
        (self.points.iter().flatten().count(), self.plan.len())
    }

    /// Whether the sweep still has work (the app keeps repainting for it).
    pub fn busy(&self) -> bool {
        self.stopped.is_none() && self.problem.is_none() && self.planned
    }

    /// The points of this sweep, each with its plan index.
    pub fn points(&self) -> impl Iterator<Item = (usize, &Point)> {
        self.points.iter().enumerate().filter_map(|(i, p)| p.as_ref().map(|p| (i, p)))
    }

    /// The last sweep's points that this one has not measured again yet.
    pub fn stale(&self) -> impl Iterator<Item = &Point> {
        self.stale.iter().filter(|s| {
            !self
                .points
                .iter()
                .flatten()
                .any(|p| (p.technique, p.variant, p.value) == (s.technique, s.variant, s.value))
        })
    }

    /// The state a planned point was measured in.
    pub fn spec(&self, index: usize) -> Option<&PointSpec> {
        self.plan.get(index)
    }

    /// Whether the points' times are GPU times (the device times passes).
    pub fn timed_on_gpu(&self) -> bool {
        self.target.as_ref().is_some_and(|t| t.timer.is_some())
    }

    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    fn step(&mut self, gpu: &Gpu, budget: Option<Duration>) -> Step {
        if self.next >= self.plan.len() {
            self.stopped = Some(Stopped::Done);
            self.took_ms = self.started.map(|s| s.elapsed().as_secs_f64() * 1e3);
            return Step::Wait;
        }
        if self.target.as_ref().is_none_or(|t| (t.width, t.height) != self.size) {
            match Target::new(gpu, self.size.0, self.size.1) {
                Ok(t) => self.target = Some(t),
                Err(e) => {
                    self.problem =
                        Some(format!("the plot cannot render at {}×{}: {e}", self.size.0, self.size.1));
                    return Step::Wait;
                }
            }
        }
        if self.target.is_none() {
            return Step::Wait;
        }
        let spec = &self.plan[self.next];
        match &mut self.phase {
            Phase::Start => {
                let index = match self.stages.iter().position(|s| s.desc().id == spec.desc.id) {
                    Some(i) => i,
                    None => {
                        self.stages.push(Stage::with_state(gpu, spec.state.clone()));
                        self.stages.len() - 1
                    }
                };
                let stage = &mut self.stages[index];
                stage.state = spec.state.clone();
                // Every frame costs what a changed one does (nothing reused).
                stage.redraw = true;
                stage.budget = budget;
                self.phase = Phase::Warm;
                Step::Progress
            }
            Phase::Warm => {
                let id = spec.desc.id;
                let Some(target) = self.target.take() else { return Step::Wait };
                let stage = self.stage_of(id);
                stage.render(gpu, &target);
                let done = stage.progress().is_none();
                self.target = Some(target);
                if done {
                    self.phase = Phase::Timed { rendered: false, gpu: Vec::new(), cpu: Vec::new() };
                }
                Step::Wait
            }
            Phase::Timed { .. } => self.timed(gpu),
            Phase::Reading { .. } => self.reading(gpu),
        }
    }

    /// The stage of lesson `id`, made at its point's start.
    fn stage_of(&mut self, id: &str) -> &mut Stage {
        let i = self.stages.iter().position(|s| s.desc().id == id).unwrap_or(0);
        &mut self.stages[i]
    }

    fn timed(&mut self, gpu: &Gpu) -> Step {
        let id = self.plan[self.next].desc.id;
        let Some(target) = self.target.take() else { return Step::Wait };
        let step = (|| {
            let timer = target.timer.as_ref();
            let i = self.stages.iter().position(|s| s.desc().id == id)?;
            let stage = &mut self.stages[i];
            let Phase::Timed { rendered, gpu: gpu_ms, cpu } = &mut self.phase else { return None };
            if *rendered {
                // Its timings: arrived, or still on their way.
                if let Some(timer) = timer {
                    timer.poll();
                    if timer.pending() {
                        return Some(Step::Wait);
                    }
                    if let Some(ms) = stage.frame_times(&target).gpu_total() {
                        gpu_ms.push(ms);
                    }
                }
                *rendered = false;
                if cpu.len() < TIMED_FRAMES {
                    return Some(Step::Progress);
                }
                // Timed: read the last frame's mask back.
                let mut encoder = gpu.device.create_command_encoder(&Default::default());
                let mask = target.mask().ok()?;
                let mut readback = Readback::copy(gpu, &mut encoder, mask);
                gpu.queue.submit([encoder.finish()]);
                readback.request();
                let memory = stage.memory_bytes((target.width, target.height));
                self.phase = Phase::Reading {
                    readback: Some(readback),
                    mask: None,
                    gpu: std::mem::take(gpu_ms),
                    cpu: std::mem::take(cpu),
                    memory,
                };
                return Some(Step::Wait);
            }
            // A frame, timed once no earlier frame's timings are in flight.
            if let Some(timer) = timer {
                timer.poll();
                if timer.pending() {
                    return Some(Step::Wait);
                }
            }
            stage.render(gpu, &target);
            cpu.push(stage.frame_times(&target).cpu_ms);
            *rendered = true;
            Some(Step::Wait)
        })();
        self.target = Some(target);
        step.unwrap_or(Step::Wait)
    }

    fn reading(&mut self, _gpu: &Gpu) -> Step {
        let spec = &self.plan[self.next];
        let receiver = spec.desc.receiver_of(&spec.state);
        // The truth of this point's scene: traced once per receiver.
        if !self.truths.iter().any(|(d, _)| *d == receiver) {
            if self.tracer.as_ref().is_none_or(|(d, _)| *d != receiver) {
                let scene = Scene::demo(receiver.clone());
                let clip = spec.state.clip_from_world(self.size.0, self.size.1);
                let tracer = Tracer::new(
                    &TruthMesh::from_scene(&scene),
                    clip,
                    spec.state.truth_light(&scene),
                    self.size.0,
                    self.size.1,
                );
                self.tracer = Some((receiver.clone(), tracer));
            }
            if let Some((_, tracer)) = &mut self.tracer {
                tracer.rows(8);
                if !tracer.done() {
                    return Step::Progress;
                }
            }
            if let Some((d, tracer)) = self.tracer.take() {
                self.truths.push((d, tracer.finish()));
            }
        }
        let Phase::Reading { readback, mask, gpu, cpu, memory } = &mut self.phase else { return Step::Wait };
        if let Some(result) = readback.as_ref().and_then(Readback::try_take) {
            *readback = None;
            match result {
                Ok(pixels) => *mask = Some(pixels),
                Err(e) => {
                    log::warn!("trade-off plot, {}: {e}", spec.desc.id);
                    self.next += 1;
                    self.phase = Phase::Start;
                    return Step::Progress;
                }
            }
        }
        let Some(mask) = mask else { return Step::Wait };
        let Some((_, truth)) = self.truths.iter().find(|(d, _)| *d == receiver) else { return Step::Wait };
        let (stats, _) = MaskStats::compare(mask, truth, None);
        let pct = |n: usize| 100.0 * n as f64 / stats.covered.max(1) as f64;
        let curve = spec.curve();
        self.points[self.next] = Some(Point {
            technique: curve.lesson,
            variant: curve.variant,
            knob: spec.knob,
            value: spec.value,
            gpu_ms: (!gpu.is_empty()).then(|| median(gpu)),
            cpu_ms: median(cpu),
            memory_bytes: *memory,
            error_pct: pct(stats.covered - stats.agree),
            false_pct: pct(stats.false_shadow),
            missed_pct: pct(stats.missed_shadow),
        });
        self.next += 1;
        self.phase = Phase::Start;
        Step::Point
    }
}

enum Step {
    /// Something done; more can be done this frame.
    Progress,
    /// A point arrived.
    Point,
    /// Waiting on the GPU (or a frame's worth of GPU work submitted).
    Wait,
}

/// What the truth depends on besides the receiver: the light, plane, camera, size.
type ViewKey = (glam::Vec3, glam::Vec3, crate::truth::camera::OrbitCamera, (u32, u32));

fn view_key(s: &State, size: (u32, u32)) -> ViewKey {
    (s.common.light, s.common.plane_normal, s.common.camera, size)
}
