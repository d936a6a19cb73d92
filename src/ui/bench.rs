//! The page's `?bench=N`: the lesson's frame timed alone, as the three.js peer
//! times its `render()`. A frame is what the page draws for a changed state: the
//! lesson's passes into its target and the copy of that picture into a screen-sized
//! image (what the page's paint callback draws), or, where the page draws the lesson
//! straight on the screen (`gpu/screen.rs`: a lesson that can, passes not timed),
//! its passes into its own textures and its draws into that image with the screen's depth buffer;
//! finished on the GPU as three.js finishes its frames: on WebGL2 the
//! context's `finish()` and a 1-pixel `readPixels` (`finish()` alone is a flush in
//! Chromium), on WebGPU the queue's `onSubmittedWorkDone`. Frames follow each other at once; no UI frame and no animation frame
//! comes between them. The bench draws with its own [`Stage`] and targets, built
//! from the page's state, so the page's own frame is left as it was.
//!
//! `?bench-moving=N` times the same frames with the light one arrow-key step away
//! and back, every frame ([`Motion::MovingLight`]): each frame then redoes what a
//! key press's frame redoes for the moved light (visibility, volumes, a step of a
//! bake, under the page's budget for slow work).
//!
//! The page's whole frame (controls, compositing) is measured from outside by the
//! benchmark's key presses (`web/bench.mjs`); against the moving bench, that leaves
//! what the page's shell adds.

use crate::course::lesson::State;
use crate::course::stage::Stage;
use crate::gpu::screen;
use crate::gpu::{Gpu, GpuError, ImagePipeline, Target};
use std::future::Future;
use std::pin::Pin;
use std::sync::{Arc, Mutex};
use std::task::{Context, Poll, Waker};
use web_time::Instant;

/// Frames rendered and thrown away first: pipelines built, caches warm (the peer
/// page renders 5).
const WARM_UP: usize = 5;

/// How a frame is waited for.
pub enum Finish {
    /// Call this after the frame's submit; it returns once the GPU is done
    /// (WebGL2: `finish()` and a 1-pixel `readPixels`, see `web.rs`).
    Call(Box<dyn Fn()>),
    /// Wait for the queue to report the work done (WebGPU; natively a blocking poll).
    Queue,
}

/// What the benchmark's frames do between them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Motion {
    /// The same state every frame (`?bench=N`): the frame the three.js peer's bench
    /// times.
    Still,
    /// The light one arrow-key step (`params::LIGHT_STEP`) to the right, then back,
    /// frame after frame (`?bench-moving=N`): the work of a key press's frame.
    MovingLight,
}

/// A benchmark under way; its median, once done, from [`FrameBench::result`].
pub struct FrameBench {
    result: Arc<Mutex<Option<f64>>>,
}

impl FrameBench {
    /// Start timing `frames` frames of `state` at `width`×`height`, the image copied
    /// into `format` (the screen's), or drawn straight into it where `on_screen` (the
    /// page would draw the lesson there, see `App::on_screen`) and the lesson can. Slow work (a bake) is finished in the first,
    /// warm-up frame of a still bench; a moving one gives it the page's budget for a
    /// frame that follows a change ([`crate::ui::schedule::FRAME_BUDGET`]). `done` is called
    /// once the median is ready. In the browser this runs beside the page's event
    /// loop; natively it blocks.
    pub fn start(
        gpu: &Gpu,
        state: State,
        (width, height): (u32, u32),
        (format, on_screen): (wgpu::TextureFormat, bool),
        (frames, motion): (usize, Motion),
        finish: Finish,
        done: impl FnOnce() + 'static,
    ) -> Result<Self, GpuError> {
        let frame = BenchFrame::new(gpu, state, (width, height), (format, on_screen), motion)?;
        let result = Arc::new(Mutex::new(None));
        let out = result.clone();
        let run = async move {
            let median = frame.time(frames.max(1), &finish).await;
            *out.lock().unwrap_or_else(|poisoned| poisoned.into_inner()) = Some(median);
            done();
        };
        #[cfg(target_arch = "wasm32")]
        wasm_bindgen_futures::spawn_local(run);
        #[cfg(not(target_arch = "wasm32"))]
        pollster::block_on(run);
        Ok(Self { result })
    }

    /// The median frame time in milliseconds, once every frame is done.
    pub fn result(&self) -> Option<f64> {
        *self.result.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }
}

/// What one benchmark frame draws with.
struct BenchFrame {
    gpu: Gpu,
    stage: Stage,
    target: Target,
    copy: ImagePipeline,
    image: wgpu::BindGroup,
    screen: wgpu::TextureView,
    format: wgpu::TextureFormat,
    /// The screen's depth, where the lesson draws on the screen as the page would.
    on_screen: Option<wgpu::TextureView>,
    motion: Motion,
}

impl BenchFrame {
    fn new(
        gpu: &Gpu,
        state: State,
        (width, height): (u32, u32),
        (format, on_screen): (wgpu::TextureFormat, bool),
        motion: Motion,
    ) -> Result<Self, GpuError> {
        // Colour only, as the view's target.
        let target = Target::colour_only(gpu, width, height)?;
        let copy = ImagePipeline::new(gpu, format, None, false);
        let image = copy.bind_group(gpu, &target.color_view);
        let texture = |label, format| {
            let usage = wgpu::TextureUsages::RENDER_ATTACHMENT;
            gpu.texture_2d(label, (width, height), format, usage).create_view(&Default::default())
        };
        let screen = texture("bench screen", format);
        // As the page decides (`App::on_screen`).
        let on_screen =
            (on_screen && state.desc().on_screen && target.timer.is_none() && screen::can_draw_into(format))
                .then(|| texture("bench screen depth", screen::SCREEN_DEPTH_FORMAT));
        let mut stage = Stage::with_state(gpu, state);
        stage.redraw = true;
        stage.budget = (motion == Motion::MovingLight).then_some(crate::ui::schedule::FRAME_BUDGET);
        Ok(Self { stage, gpu: gpu.clone(), target, copy, image, screen, format, on_screen, motion })
    }

    /// The median of `frames` frames, after the warm-up.
    async fn time(mut self, frames: usize, finish: &Finish) -> f64 {
        let mut times = Vec::with_capacity(frames);
        let light = self.stage.state.common.light;
        for i in 0..WARM_UP + frames {
            let start = Instant::now();
            if self.motion == Motion::MovingLight {
                // A typed change, as the key makes it, so what follows the light (a
                // re-bake) follows it here too; the step is timed with the frame.
                let moved =
                    light + glam::Vec3::X * if i % 2 == 0 { crate::state::params::LIGHT_STEP } else { 0.0 };
                if let Err(e) = self.stage.state.change(crate::course::state::Change::Light(moved)) {
                    log::warn!("bench: cannot move the light: {e}");
                }
            }
            self.draw();
            match finish {
                Finish::Call(f) => f(),
                Finish::Queue => work_done(&self.gpu).await,
            }
            if i >= WARM_UP {
                times.push(start.elapsed().as_secs_f64() * 1e3);
            }
        }
        median(&mut times)
    }

    fn draw(&mut self) {
        let size = (self.target.width, self.target.height);
        let draws = if self.on_screen.is_some() {
            self.stage.render_on_screen(&self.gpu, self.format, size)
        } else {
            None
        };
        if draws.is_none() {
            self.stage.render(&self.gpu, &self.target);
        }
        let mut encoder = self.gpu.device.create_command_encoder(&Default::default());
        {
            let depth = self.on_screen.as_ref().filter(|_| draws.is_some()).map(|depth| {
                // As eframe's pass: cleared to far, not kept.
                wgpu::RenderPassDepthStencilAttachment {
                    view: depth,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }
            });
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("bench screen"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &self.screen,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        // As the page's pass: to the view's background on a frame drawn
                        // on it (the view is the whole screen here).
                        load: wgpu::LoadOp::Clear(if depth.is_some() {
                            screen::SCREEN_CLEAR
                        } else {
                            wgpu::Color::BLACK
                        }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: depth,
                ..Default::default()
            });
            match (&draws, &self.on_screen) {
                (Some(draws), Some(_)) => draws(&mut pass, [0.0, 0.0, size.0 as f32, size.1 as f32]),
                _ => self.copy.draw(&mut pass, &self.image),
            }
        }
        self.gpu.queue.submit([encoder.finish()]);
    }
}

/// Resolves once the queue's submitted work is done.
fn work_done(gpu: &Gpu) -> impl Future<Output = ()> {
    let signal = Signal::default();
    let set = signal.clone();
    gpu.queue.on_submitted_work_done(move || set.set());
    // Natively the callback runs inside a poll; the browser calls it by itself.
    #[cfg(not(target_arch = "wasm32"))]
    if let Err(e) = gpu.device.poll(wgpu::PollType::wait_indefinitely()) {
        log::error!("bench: waiting for the GPU: {e}");
        signal.set();
    }
    signal
}

/// A one-shot flag a callback sets and a future waits for.
#[derive(Clone, Default)]
struct Signal(Arc<Mutex<(bool, Option<Waker>)>>);

impl Signal {
    fn set(&self) {
        let mut inner = self.0.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        inner.0 = true;
        if let Some(waker) = inner.1.take() {
            waker.wake();
        }
    }
}

impl Future for Signal {
    type Output = ();
    fn poll(self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<()> {
        let mut inner = self.0.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        if inner.0 {
            Poll::Ready(())
        } else {
            inner.1 = Some(cx.waker().clone());
            Poll::Pending
        }
    }
}

pub use crate::course::stage::median;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_of_odd_and_even_counts() {
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&mut [4.0, 1.0, 3.0, 2.0]), 2.5);
        assert!(median(&mut []).is_nan());
    }
}
