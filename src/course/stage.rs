//! A lesson on stage: its state, its GPU object and the scene built from the state.
//! The app, the CLI, the benchmark and the tests all render through this.

use crate::course::lesson::{Frame, Lesson, LessonDesc, State};
use crate::gpu::{Draws, Gpu, Out, Recorded, SceneGpu, Target};
use crate::i18n::Lang;
use crate::truth::scene::{ReceiverDesc, Scene};

/// See [`Stage::frame_times`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrameTimes {
    /// GPU milliseconds per pass label; `None` without timestamp queries (WebGL2).
    pub gpu: Option<Vec<(crate::i18n::Tr, f64)>>,
    pub cpu_ms: f64,
    /// The lesson's own figures ([`crate::course::lesson::Lesson::timings`]: a
    /// bake's time, a map's bytes).
    pub figures: Vec<(&'static str, f64)>,
}

impl FrameTimes {
    /// The GPU total, when the device times passes and a frame has been read back.
    pub fn gpu_total(&self) -> Option<f64> {
        self.gpu.as_ref().filter(|p| !p.is_empty()).map(|p| p.iter().map(|(_, ms)| ms).sum())
    }

    /// The panel's lines.
    pub fn lines(&self, lang: crate::i18n::Lang) -> Vec<String> {
        let en = lang == crate::i18n::Lang::En;
        match (&self.gpu, self.gpu_total()) {
            (Some(passes), Some(total)) => {
                let mut lines = vec![if en {
                    format!("GPU time, last frame: {total:.2} ms")
                } else {
                    format!("Время GPU, последний кадр: {total:.2} мс")
                }];
                lines.extend(passes.iter().map(|(label, ms)| {
                    format!("  {}: {ms:.2} {}", label.get(lang), if en { "ms" } else { "мс" })
                }));
                lines
            }
            (Some(_), None) => {
                vec![if en { "GPU time: measuring…" } else { "Время GPU: измеряется…" }.into()]
            }
            (None, _) => vec![if en {
                format!(
                    "CPU time to record the frame: {:.2} ms (this backend reports no GPU time)",
                    self.cpu_ms
                )
            } else {
                format!(
                    "Время CPU на запись кадра: {:.2} мс (этот бэкенд не сообщает время GPU)",
                    self.cpu_ms
                )
            }],
        }
    }
}

/// The median of `values` (the mean of the middle two for an even count; NaN for
/// none): how the benchmark and the trade-off plot sum up timed frames.
pub fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    match n {
        0 => f64::NAN,
        _ if n % 2 == 1 => values[n / 2],
        _ => (values[n / 2 - 1] + values[n / 2]) / 2.0,
    }
}

pub struct Stage {
    pub state: State,
    /// CPU time per frame for slow work (see [`Frame::budget`]); `None` in the CLI and tests.
    pub budget: Option<web_time::Duration>,
    /// See [`Frame::redraw`]; set by the benchmark.
    pub redraw: bool,
    /// See [`Frame::pinned`]; set by the app while a pixel is pinned.
    pub pinned: Option<crate::course::inspect::Surface>,
    lesson: Box<dyn Lesson>,
    receiver: ReceiverDesc,
    scene: Scene,
    scene_gpu: SceneGpu,
    /// CPU time the last [`Stage::render`] took (recording and submitting the frame).
    cpu_ms: f64,
}

impl Stage {
    pub fn new(gpu: &Gpu, desc: &'static LessonDesc) -> Self {
        Self::with_state(gpu, State::new(desc, gpu.max_texture_size()))
    }

    pub fn with_state(gpu: &Gpu, state: State) -> Self {
        let lesson = (state.desc().create)(gpu);
        Self::with_lesson(gpu, state, lesson)
    }

    /// A stage drawing with `lesson` (one built from an edited shader, see
    /// `shader_edit.rs`).
    pub fn with_lesson(gpu: &Gpu, state: State, lesson: Box<dyn Lesson>) -> Self {
        let desc = state.desc();
        let receiver = desc.receiver_of(&state);
        let scene = (desc.scene)(receiver.clone());
        Self {
            budget: None,
            redraw: false,
            pinned: None,
            lesson,
            scene_gpu: SceneGpu::new(gpu, &scene),
            receiver,
            scene,
            state,
            cpu_ms: 0.0,
        }
    }

    pub fn desc(&self) -> &'static LessonDesc {
        self.state.desc()
    }

    /// Draw with `lesson` from now on (the same technique, rebuilt from an edited
    /// shader); the state stays.
    pub fn set_lesson(&mut self, lesson: Box<dyn Lesson>) {
        self.lesson = lesson;
    }

    /// The scene as the current state asks for it (rebuilt when the receiver changes).
    pub fn scene(&mut self, gpu: &Gpu) -> &Scene {
        let receiver = self.desc().receiver_of(&self.state);
        if receiver != self.receiver {
            self.scene = (self.desc().scene)(receiver.clone());
            self.scene_gpu = SceneGpu::new(gpu, &self.scene);
            self.receiver = receiver;
        }
        &self.scene
    }

    /// Render a frame into `target`; where the device has timestamp queries its
    /// passes are timed (see [`Stage::frame_times`]).
    pub fn render(&mut self, gpu: &Gpu, target: &Target) {
        self.record(gpu, (target.width, target.height), |lesson, frame| {
            if let Some(timer) = &target.timer {
                timer.begin();
            }
            if let Recorded::Passes(passes) = lesson.render(gpu, frame, Out::Target(target)) {
                let mut encoder = gpu
                    .device
                    .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("camera") });
                passes.encode(&mut encoder, target);
                gpu.queue.submit([encoder.finish()]);
            }
            if let Some(timer) = &target.timer {
                timer.end(gpu);
            }
        });
    }

    /// A frame of `width`×`height` pixels drawn straight into the screen's pass (see
    /// [`crate::gpu::screen`]), when the lesson records its camera pass as draws
    /// (its row's `on_screen`) and the screen's format suits them: the work before
    /// that pass submitted, the pass's draws returned. The passes are not timed on
    /// the GPU (the screen's pass is egui's); the CPU time of recording them is
    /// ([`Stage::frame_times`]).
    pub fn render_on_screen(
        &mut self,
        gpu: &Gpu,
        screen: wgpu::TextureFormat,
        (width, height): (u32, u32),
    ) -> Option<Draws> {
        if !self.desc().on_screen || !crate::gpu::screen::can_draw_into(screen) {
            return None;
        }
        self.record(gpu, (width, height), |lesson, frame| {
            match lesson.render(gpu, frame, Out::Screen(screen)) {
                Recorded::Passes(passes) => Some(passes.into_draws()),
                Recorded::Drawn => None,
            }
        })
    }

    /// `draw` given the lesson and the frame of the current state at `width`×`height`
    /// (the scene rebuilt first if the state asks for another), its CPU time kept
    /// for [`Stage::frame_times`].
    fn record<R>(
        &mut self,
        gpu: &Gpu,
        (width, height): (u32, u32),
        draw: impl FnOnce(&mut dyn Lesson, &Frame<'_>) -> R,
    ) -> R {
        let start = web_time::Instant::now();
        self.scene(gpu);
        let frame = Frame {
            state: &self.state,
            scene: &self.scene,
            scene_gpu: &self.scene_gpu,
            clip_from_world: self.state.clip_from_world(width, height),
            budget: self.budget,
            redraw: self.redraw,
            pinned: self.pinned,
        };
        let out = draw(self.lesson.as_mut(), &frame);
        self.cpu_ms = start.elapsed().as_secs_f64() * 1e3;
        out
    }

    /// What the last frames cost: the GPU time of each pass where the device can
    /// tell (a frame or two behind), and the CPU time of recording the last one.
    pub fn frame_times(&self, target: &Target) -> FrameTimes {
        let gpu = target.timer.as_ref().map(|t| {
            let mut passes = t.last();
            passes.extend(self.lesson.inner_gpu_times());
            passes
        });
        FrameTimes { gpu, cpu_ms: self.cpu_ms, figures: self.lesson.timings() }
    }

    /// What the last [`Stage::render`] took on the CPU (its slow work included).
    pub fn render_time(&self) -> web_time::Duration {
        web_time::Duration::from_secs_f64(self.cpu_ms / 1e3)
    }

    pub fn status(&self, lang: Lang) -> Vec<String> {
        self.lesson.status(lang)
    }

    pub fn one_view(&self) -> bool {
        self.lesson.one_view()
    }

    pub fn labels(&self, lang: Lang) -> Vec<([f32; 2], String)> {
        self.lesson.labels(lang)
    }

    pub fn progress(&self) -> Option<f32> {
        self.lesson.progress()
    }

    /// See [`Lesson::work`].
    pub fn work(&mut self, gpu: &Gpu, budget: web_time::Duration) -> bool {
        self.scene(gpu);
        self.lesson.work(&self.state, &self.scene, budget)
    }

    pub fn gpu_times_pending(&self) -> bool {
        self.lesson.gpu_times_pending()
    }

    pub fn timings(&self) -> Vec<(&'static str, f64)> {
        self.lesson.timings()
    }

    /// See [`Lesson::memory_bytes`].
    pub fn memory_bytes(&self, view: (u32, u32)) -> u64 {
        self.lesson.memory_bytes(view)
    }
}
