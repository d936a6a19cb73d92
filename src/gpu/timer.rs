//! GPU time per render pass, from timestamp queries (WebGPU's `timestamp-query`,
//! Vulkan, Metal, D3D12; not WebGL2). Each pass a lesson begins through its
//! [`Target`](super::Target) asks for a pair of timestamps under its label; after
//! the frame the pairs are resolved and read back without blocking, and the
//! durations show up a frame or two later in [`PassTimer::last`].

use super::Gpu;
use crate::i18n::Tr;
use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};

/// Passes timed per frame at most (the shadow-volume lesson has the most: 5).
const MAX_PASSES: u32 = 16;

const PENDING: u8 = 0;
const MAPPED: u8 = 1;
const FAILED: u8 = 2;

/// Whether `gpu` can time passes: what the device needs to be created with.
pub const FEATURE: wgpu::Features = wgpu::Features::TIMESTAMP_QUERY;

pub struct PassTimer {
    queries: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    /// Nanoseconds per timestamp tick.
    period: f64,
    state: Mutex<State>,
    /// Called when a frame's timings have been read back (the app repaints then).
    on_ready: Mutex<Option<Ready>>,
}

type Ready = Arc<dyn Fn() + Send + Sync>;

#[derive(Default)]
struct State {
    /// This frame's passes, in order; pass `i` writes queries `2i` and `2i + 1`.
    labels: Vec<Tr>,
    in_flight: Vec<InFlight>,
    free: Vec<wgpu::Buffer>,
    last: Vec<(Tr, f64)>,
}

struct InFlight {
    buffer: wgpu::Buffer,
    labels: Vec<Tr>,
    status: Arc<AtomicU8>,
}

impl PassTimer {
    /// A timer, when the device has timestamp queries.
    pub fn new(gpu: &Gpu) -> Option<Self> {
        if !gpu.device.features().contains(FEATURE) {
            return None;
        }
        let queries = gpu.device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("pass timestamps"),
            ty: wgpu::QueryType::Timestamp,
            count: 2 * MAX_PASSES,
        });
        let resolve = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("pass timestamps (resolved)"),
            size: Self::BYTES,
            usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let period = f64::from(gpu.queue.get_timestamp_period());
        Some(Self { queries, resolve, period, state: Mutex::default(), on_ready: Mutex::default() })
    }

    const BYTES: u64 = 2 * MAX_PASSES as u64 * 8;

    fn state(&self) -> MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    /// Call `f` whenever a frame's timings arrive (from wgpu's callback: on the web,
    /// when the browser resolves the mapping; natively, inside a device poll).
    pub fn on_ready(&self, f: impl Fn() + Send + Sync + 'static) {
        *self.on_ready.lock().unwrap_or_else(|poisoned| poisoned.into_inner()) = Some(Arc::new(f));
    }

    /// A new frame: no pass timed yet.
    pub fn begin(&self) {
        self.state().labels.clear();
    }

    /// The timestamp writes for a pass called `label` (`None` once the frame has
    /// [`MAX_PASSES`]: that pass goes untimed).
    pub fn writes(&self, label: Tr) -> Option<wgpu::RenderPassTimestampWrites<'_>> {
        let mut state = self.state();
        let i = state.labels.len() as u32;
        if i >= MAX_PASSES {
            return None;
        }
        state.labels.push(label);
        Some(wgpu::RenderPassTimestampWrites {
            query_set: &self.queries,
            beginning_of_pass_write_index: Some(2 * i),
            end_of_pass_write_index: Some(2 * i + 1),
        })
    }

    /// After the frame's passes are submitted: resolve their timestamps and start
    /// reading them back.
    pub fn end(&self, gpu: &Gpu) {
        let mut state = self.state();
        // One read-back at a time: frames rendered meanwhile (a benchmark, a drag) are
        // timed on the GPU but not read; the next frame after it arrives is.
        if state.labels.is_empty() || !state.in_flight.is_empty() {
            return;
        }
        let n = state.labels.len() as u32;
        let buffer = state.free.pop().unwrap_or_else(|| {
            gpu.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("pass timestamps (read-back)"),
                size: Self::BYTES,
                usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                mapped_at_creation: false,
            })
        });
        let mut encoder = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("pass timestamps") });
        encoder.resolve_query_set(&self.queries, 0..2 * n, &self.resolve, 0);
        encoder.copy_buffer_to_buffer(&self.resolve, 0, &buffer, 0, u64::from(2 * n) * 8);
        gpu.queue.submit([encoder.finish()]);
        let status = Arc::new(AtomicU8::new(PENDING));
        let signal = status.clone();
        let ready = self.on_ready.lock().unwrap_or_else(|poisoned| poisoned.into_inner()).clone();
        buffer.slice(..u64::from(2 * n) * 8).map_async(wgpu::MapMode::Read, move |result| {
            signal.store(if result.is_ok() { MAPPED } else { FAILED }, Ordering::Release);
            if let Some(ready) = ready {
                ready();
            }
        });
        let labels = std::mem::take(&mut state.labels);
        state.in_flight.push(InFlight { buffer, labels, status });
    }

    /// Take the read-backs that have arrived; true when [`Self::last`] changed.
    pub fn poll(&self) -> bool {
        let mut state = self.state();
        let mut changed = false;
        let mut still = Vec::new();
        for flight in std::mem::take(&mut state.in_flight) {
            match flight.status.load(Ordering::Acquire) {
                PENDING => still.push(flight),
                MAPPED => {
                    let bytes = 2 * flight.labels.len() as u64 * 8;
                    let times: Vec<u64> = match flight.buffer.slice(..bytes).get_mapped_range() {
                        Ok(view) => bytemuck::pod_collect_to_vec(&view),
                        Err(e) => {
                            log::warn!("pass timestamps: {e}");
                            Vec::new()
                        }
                    };
                    flight.buffer.unmap();
                    if !times.is_empty() {
                        state.last = durations(&flight.labels, &times, self.period);
                        changed = true;
                    }
                    state.free.push(flight.buffer);
                }
                _ => log::warn!("pass timestamps: the GPU refused to map the read-back buffer"),
            }
        }
        state.in_flight = still;
        changed
    }

    /// Whether timings of a finished frame are still on their way.
    pub fn pending(&self) -> bool {
        !self.state().in_flight.is_empty()
    }

    /// The last frame read back: each label's GPU time (ms), passes with the same
    /// label summed, in the order the frame first used them.
    pub fn last(&self) -> Vec<(Tr, f64)> {
        self.state().last.clone()
    }
}

/// `(label, ms)` from begin/end tick pairs; a pair the GPU wrote out of order
/// (a timestamp reset) counts zero.
fn durations(labels: &[Tr], ticks: &[u64], period_ns: f64) -> Vec<(Tr, f64)> {
    let mut out: Vec<(Tr, f64)> = Vec::new();
    for (label, pair) in labels.iter().zip(ticks.chunks_exact(2)) {
        let ms = pair[1].saturating_sub(pair[0]) as f64 * period_ns / 1e6;
        match out.iter_mut().find(|(l, _)| l == label) {
            Some((_, total)) => *total += ms,
            None => out.push((*label, ms)),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_sum_passes_of_one_label_in_first_use_order() {
        let (map, camera) = (crate::i18n::tr("shadow map", "карта"), crate::i18n::tr("camera", "камера"));
        let ticks = [100, 1100, 2000, 2500, 3000, 3250];
        let d = durations(&[map, camera, map], &ticks, 2.0); // 2 ns per tick
        assert_eq!(d, vec![(map, 0.0025), (camera, 0.001)]);
        // A reset between the pair's writes gives zero, not a wrapped huge time.
        assert_eq!(durations(&[map], &[500, 100], 1.0), vec![(map, 0.0)]);
    }
}
