//! Frame timing that works where blocking is impossible (the browser): each frame is
//! submitted, and its time runs until the GPU reports the work done.

use crate::gpu::{Gpu, Target};
use crate::stage::Stage;
use std::sync::{Arc, Mutex};
use web_time::Instant;

type Done = Arc<Mutex<Option<Instant>>>;

pub struct FrameBench {
    wanted: usize,
    times: Vec<f64>,
    in_flight: Option<(Instant, Done)>,
}

impl FrameBench {
    pub fn new(frames: usize) -> Self {
        Self { wanted: frames.max(1), times: Vec::new(), in_flight: None }
    }

    /// Advance: collect a finished frame, start the next. Returns the median in
    /// milliseconds once all frames are done.
    pub fn step(&mut self, gpu: &Gpu, stage: &mut Stage, target: &Target) -> Option<f64> {
        if let Some((start, done)) = &self.in_flight {
            let Some(end) = *done.lock().unwrap_or_else(|poisoned| poisoned.into_inner()) else {
                return None; // the GPU is still on it
            };
            self.times.push((end - *start).as_secs_f64() * 1e3);
            self.in_flight = None;
        }
        if self.times.len() >= self.wanted {
            return Some(median(&mut self.times));
        }
        // Frames back to back: no vsync between submit and completion.
        while self.in_flight.is_none() {
            let start = Instant::now();
            stage.render(gpu, target);
            let done: Done = Arc::default();
            let signal = done.clone();
            gpu.queue.on_submitted_work_done(move || {
                *signal.lock().unwrap_or_else(|poisoned| poisoned.into_inner()) = Some(Instant::now());
            });
            self.in_flight = Some((start, done));
        }
        None
    }
}

pub fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    match n {
        0 => f64::NAN,
        _ if n % 2 == 1 => values[n / 2],
        _ => (values[n / 2 - 1] + values[n / 2]) / 2.0,
    }
}
