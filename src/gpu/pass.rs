//! One render path per lesson. A lesson records a frame once: its work into its own
//! textures (a shadow map, a bake's upload) is submitted at once, and its camera
//! pass comes back as [`Passes`], draws the stage places. Where they go is the
//! stage's choice, an [`Out`]: the lesson's [`Target`] (the CLI, the tests, the
//! overview's tiles, the view on devices that time passes) or the screen's pass on
//! the canvas ([`super::screen`]). The pipelines a lesson draws with are picked
//! for the same `Out` ([`super::ScenePipeline::for_out`],
//! [`super::LineRenderer::pipeline`], [`super::ImagePipeline::for_out`]), so a
//! lesson that writes its draws once gets both places.
//!
//! A lesson whose camera work is several passes over its own picture (stencil
//! counts cleared between them, a mask-only pass, the overview's tiles) draws into
//! the target itself and says [`Recorded::Drawn`]; its row keeps `on_screen` off.

use super::Target;
use crate::i18n::Tr;

/// Where a frame's camera pass goes.
#[derive(Clone, Copy)]
pub enum Out<'a> {
    /// A pass the stage begins on the lesson's target: colour (and the mask where
    /// the target keeps one), depth-stencil, all cleared; its passes timed where
    /// the device can.
    Target(&'a Target),
    /// egui's pass on the canvas: this colour format, depth without stencil, both
    /// cleared; not timed (see [`super::screen`]).
    Screen(wgpu::TextureFormat),
}

impl<'a> Out<'a> {
    /// The timestamp writes of a pass labelled `label` into the lesson's own
    /// textures, where this frame's passes are timed (a target's, on a device with
    /// timestamp queries).
    pub fn timestamps(&self, label: Tr) -> Option<wgpu::RenderPassTimestampWrites<'a>> {
        match self {
            Out::Target(target) => target.timestamps(label),
            Out::Screen(_) => None,
        }
    }

    /// The target, when the frame goes into one.
    pub fn target(&self) -> Option<&'a Target> {
        match self {
            Out::Target(target) => Some(target),
            Out::Screen(_) => None,
        }
    }
}

/// Draws recorded for a pass, replayed by whoever begins it. The argument is the
/// view's rectangle in the pass, in pixels (`[x, y, width, height]`), for draws
/// placed inside it (an inset); the pass's viewport is that rectangle when they are
/// called. They can be called again for the same frame (a repaint) while nothing
/// else has drawn with the lesson.
pub type Draws = std::sync::Arc<dyn Fn(&mut wgpu::RenderPass<'_>, [f32; 4]) + Send + Sync>;

/// A closure as [`Draws`].
pub fn draws(f: impl Fn(&mut wgpu::RenderPass<'_>, [f32; 4]) + Send + Sync + 'static) -> Draws {
    std::sync::Arc::new(f)
}

/// A frame's camera pass as a lesson records it.
pub struct Passes {
    /// The pass's name in the GPU times.
    pub label: Tr,
    /// The scene through the camera: writes the image (and the mask on a target
    /// that keeps one) and depth.
    pub scene: Draws,
    /// Teaching overlays over the image alone (wireframes, an inset), depth-tested
    /// against the scene's: on a target, a pass of its own (WebGL2 has no
    /// per-attachment write masks to keep them off the mask); on the screen, after
    /// the scene in the same pass.
    pub overlay: Option<(Tr, Draws)>,
}

impl Passes {
    /// The scene's draws alone.
    pub fn scene(label: Tr, scene: Draws) -> Self {
        Self { label, scene, overlay: None }
    }

    /// With overlays (when `overlay` is `Some`).
    pub fn with_overlay(mut self, overlay: Option<(Tr, Draws)>) -> Self {
        self.overlay = overlay;
        self
    }

    /// Record the passes into `target` with `encoder`: the scene pass, cleared,
    /// then the overlay pass over its picture.
    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder, target: &Target) {
        let view = [0.0, 0.0, target.width as f32, target.height as f32];
        {
            let mut pass = target.scene_pass(encoder, self.label);
            (self.scene)(&mut pass, view);
        }
        if let Some((label, overlay)) = &self.overlay {
            let mut pass = target.overlay_pass(encoder, *label, false);
            overlay(&mut pass, view);
        }
    }

    /// Everything as one pass's draws: the screen's.
    pub fn into_draws(self) -> Draws {
        match self.overlay {
            None => self.scene,
            Some((_, overlay)) => {
                let scene = self.scene;
                draws(move |pass, view| {
                    scene(pass, view);
                    overlay(pass, view);
                })
            }
        }
    }
}

/// What a lesson's [`crate::course::lesson::Lesson::render`] leaves to the stage.
pub enum Recorded {
    /// The camera pass, for the stage to place.
    Passes(Passes),
    /// The lesson drew into the target itself (several passes over its picture).
    Drawn,
}
