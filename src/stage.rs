//! A lesson on stage: its state, its GPU object and the scene built from the state.
//! The app, the CLI, the benchmark and the tests all render through this.

use crate::gpu::{Gpu, SceneGpu, Target};
use crate::i18n::Lang;
use crate::lesson::{Frame, Lesson, LessonDesc, State};
use crate::scene::{ReceiverDesc, Scene};

pub struct Stage {
    pub state: State,
    /// CPU time per frame for slow work (see [`Frame::budget`]); `None` in the CLI and tests.
    pub budget: Option<web_time::Duration>,
    lesson: Box<dyn Lesson>,
    receiver: ReceiverDesc,
    scene: Scene,
    scene_gpu: SceneGpu,
}

impl Stage {
    pub fn new(gpu: &Gpu, desc: &'static LessonDesc) -> Self {
        Self::with_state(gpu, State::new(desc, gpu.max_texture_size()))
    }

    pub fn with_state(gpu: &Gpu, state: State) -> Self {
        let desc = state.desc();
        let receiver = (desc.receiver)(&state);
        let scene = Scene::demo(receiver);
        Self {
            budget: None,
            lesson: (desc.create)(gpu),
            scene_gpu: SceneGpu::new(gpu, &scene),
            receiver,
            scene,
            state,
        }
    }

    pub fn desc(&self) -> &'static LessonDesc {
        self.state.desc()
    }

    /// The scene as the current state asks for it (rebuilt when the receiver changes).
    pub fn scene(&mut self, gpu: &Gpu) -> &Scene {
        let receiver = (self.desc().receiver)(&self.state);
        if receiver != self.receiver {
            self.scene = Scene::demo(receiver);
            self.scene_gpu = SceneGpu::new(gpu, &self.scene);
            self.receiver = receiver;
        }
        &self.scene
    }

    pub fn render(&mut self, gpu: &Gpu, target: &Target) {
        self.scene(gpu);
        let frame = Frame {
            state: &self.state,
            scene: &self.scene,
            scene_gpu: &self.scene_gpu,
            clip_from_world: self.state.clip_from_world(target.width, target.height),
            budget: self.budget,
        };
        self.lesson.render(gpu, &frame, target);
    }

    pub fn status(&self, lang: Lang) -> Vec<String> {
        self.lesson.status(lang)
    }

    pub fn labels(&self, lang: Lang) -> Vec<([f32; 2], String)> {
        self.lesson.labels(lang)
    }

    pub fn progress(&self) -> Option<f32> {
        self.lesson.progress()
    }

    pub fn timings(&self) -> Vec<(&'static str, f64)> {
        self.lesson.timings()
    }
}
