//! Drawing a lesson straight into the screen's pass: the pass eframe begins on the
//! surface for egui, which draws the lesson's view through a paint callback.
//!
//! The usual path renders the lesson into its own [`super::Target`] and copies that
//! picture into egui's pass ([`super::ImagePipeline`]): a full-screen copy each
//! frame, which on WebGL2's CPU rasteriser (SwiftShader) is a quarter of the
//! shadow-maps frame (docs/PERFORMANCE.md has the figures). A lesson whose camera
//! work is one pass and its overlays (no stencil clears between passes, no mask-only
//! pass) records its draws once ([`super::pass`]); the stage replays them here,
//! inside egui's pass, on the surface itself.
//!
//! The screen's pass has the surface's colour format and a depth buffer without
//! stencil ([`SCREEN_DEPTH_FORMAT`], eframe's `depth_buffer: 24`), both cleared. On a
//! frame drawn this way its colour is cleared to the view's background
//! ([`SCREEN_CLEAR`]), which a clear writes for next to nothing, and the panels
//! beside the view are painted with a [`Fill`] of their colour: a view is most of the
//! screen, and on SwiftShader even one triangle over it costs what a clear does not
//! (docs/PERFORMANCE.md). Other frames clear to the panels' colour, and the view's
//! copy covers the rest.

use super::Gpu;

/// eframe's depth buffer for the screen's pass: 24 bits, no stencil
/// (`egui_wgpu::depth_format_from_bits(24, 0)`).
pub const SCREEN_DEPTH_BITS: u8 = 24;
pub const SCREEN_DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth24Plus;

/// Whether a lesson can draw into a screen of this colour format: the lessons'
/// shaders write sRGB-encoded values (`encode_srgb`), which an sRGB format would
/// encode again.
pub fn can_draw_into(format: wgpu::TextureFormat) -> bool {
    !format.is_srgb()
}

/// A pipeline's variant for the screen's pass (see [`super::ScenePipeline::on_screen`]),
/// built the first time it is asked for. Shared by its clones.
#[derive(Clone, Default)]
pub struct Variant(std::sync::Arc<std::sync::Mutex<Option<(wgpu::TextureFormat, wgpu::RenderPipeline)>>>);

impl Variant {
    /// The variant for `format`, built by `build` unless it was for that format.
    pub fn get(
        &self,
        format: wgpu::TextureFormat,
        build: impl FnOnce() -> wgpu::RenderPipeline,
    ) -> wgpu::RenderPipeline {
        let mut slot = self.0.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        match &*slot {
            Some((built, pipeline)) if *built == format => pipeline.clone(),
            _ => {
                let pipeline = build();
                *slot = Some((format, pipeline.clone()));
                pipeline
            }
        }
    }
}

/// The depth state of a pipeline in the screen's pass.
pub fn screen_depth(write: bool, compare: wgpu::CompareFunction) -> wgpu::DepthStencilState {
    wgpu::DepthStencilState { format: SCREEN_DEPTH_FORMAT, ..super::scene_depth(write, compare) }
}

/// The colour the screen is cleared to on a frame whose view is drawn on it: the
/// view's background, [`super::target::BACKGROUND`], as a target's scene pass
/// clears to it.
pub const SCREEN_CLEAR: wgpu::Color = super::target::BACKGROUND;

/// One colour over the pass's viewport (the panels' background on a frame drawn on
/// the screen): one triangle that neither tests nor writes depth.
pub struct Fill {
    pipeline: wgpu::RenderPipeline,
    colour: wgpu::Color,
}

impl Fill {
    /// A fill of `colour` as the pass stores it (sRGB-encoded for our formats).
    pub fn new(gpu: &Gpu, format: wgpu::TextureFormat, colour: wgpu::Color) -> Self {
        let module = gpu.shader(crate::gpu::shaders::IMAGE);
        let layout = gpu.device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("fill"),
            bind_group_layouts: &[],
            immediate_size: 0,
        });
        let constants = [("FILL_R", colour.r), ("FILL_G", colour.g), ("FILL_B", colour.b)];
        let pipeline = gpu.specialised_pipeline(
            super::PipelineSpec {
                label: "fill",
                layout: &layout,
                module: &module,
                vertex: "vs_image",
                buffers: &[],
                fragment: Some((
                    "fs_fill",
                    &[Some(wgpu::ColorTargetState {
                        format,
                        blend: None,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                )),
                depth: screen_depth(false, wgpu::CompareFunction::Always),
                primitive: Default::default(),
            },
            &constants,
        );
        Self { pipeline, colour }
    }

    pub fn colour(&self) -> wgpu::Color {
        self.colour
    }

    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_pipeline(&self.pipeline);
        pass.draw(0..3, 0..1);
    }
}
