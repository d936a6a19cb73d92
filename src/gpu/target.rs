use super::{Gpu, PassTimer};
use crate::i18n::Tr;

/// The image: what the viewport shows, sRGB-encoded bytes. Shaders light in linear
/// space and encode at the end (`scene_out` in common.wgsl) rather than using an
/// `…Srgb` format: egui samples textures as gamma-encoded, and WebGL2 cannot view an
/// sRGB texture as plain unorm, so plain unorm is the one format that displays the
/// same in the window, the browser and the PNG.
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// The mask: R = light visibility the technique computed (1 lit, 0 shadow), A = 1
/// where geometry was drawn. Linear, so 0.5 means half-lit.
pub const MASK_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// Depth with stencil: the stencil lessons (projected shadows, shadow volumes) need it.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth24PlusStencil8;

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum TargetError {
    #[error("the image must be at least 1×1 pixels (got {0}×{1})")]
    Empty(u32, u32),
    #[error("{0}×{1} is larger than this device allows ({2} per side)")]
    TooLarge(u32, u32, u32),
    #[error("this target keeps no mask (it was made for the view, which shows the image alone)")]
    NoMask,
}

/// An offscreen frame: colour, mask and depth-stencil, all `width × height`; or
/// colour and depth-stencil alone ([`Target::colour_only`]).
pub struct Target {
    pub width: u32,
    pub height: u32,
    pub color: wgpu::Texture,
    pub color_view: wgpu::TextureView,
    /// The mask, and its view; `None` on a colour-only target.
    mask: Option<(wgpu::Texture, wgpu::TextureView)>,
    pub depth_view: wgpu::TextureView,
    /// GPU time per pass, where the device has timestamp queries.
    pub timer: Option<PassTimer>,
}

impl Target {
    /// Colour, mask and depth: what the tests, the CLI, the overview's tiles and the
    /// Shader tab's probe measure against the ray tracer.
    pub fn new(gpu: &Gpu, width: u32, height: u32) -> Result<Self, TargetError> {
        Self::build(gpu, width, height, true)
    }

    /// Colour and depth, no mask: the app's view (and the benchmark's frame, which
    /// stands for it). Every scene pipeline has a colour-only variant
    /// ([`super::ScenePipeline`]) and passes that only feed the mask are skipped:
    /// on WebGL2's SwiftShader a second full-screen attachment costs about half as
    /// much again as the first, for a picture nobody looks at.
    pub fn colour_only(gpu: &Gpu, width: u32, height: u32) -> Result<Self, TargetError> {
        Self::build(gpu, width, height, false)
    }

    fn build(gpu: &Gpu, width: u32, height: u32, with_mask: bool) -> Result<Self, TargetError> {
        if width == 0 || height == 0 {
            return Err(TargetError::Empty(width, height));
        }
        let max = gpu.max_texture_size();
        if width > max || height > max {
            return Err(TargetError::TooLarge(width, height, max));
        }
        let make = |label, format, usage| gpu.texture_2d(label, (width, height), format, usage);
        use wgpu::TextureUsages as U;
        // COPY_DST: the overview composes its tiles into one target by copies.
        let color = make(
            "target colour",
            COLOR_FORMAT,
            U::RENDER_ATTACHMENT | U::TEXTURE_BINDING | U::COPY_SRC | U::COPY_DST,
        );
        let mask = with_mask.then(|| {
            let mask = make(
                "target mask",
                MASK_FORMAT,
                U::RENDER_ATTACHMENT | U::TEXTURE_BINDING | U::COPY_SRC | U::COPY_DST,
            );
            let view = mask.create_view(&Default::default());
            (mask, view)
        });
        let depth = make("target depth", DEPTH_FORMAT, U::RENDER_ATTACHMENT);
        Ok(Self {
            width,
            height,
            color_view: color.create_view(&Default::default()),
            depth_view: depth.create_view(&Default::default()),
            color,
            mask,
            timer: PassTimer::new(gpu),
        })
    }

    /// The mask texture (see [`MASK_FORMAT`]); an error on a colour-only target.
    pub fn mask(&self) -> Result<&wgpu::Texture, TargetError> {
        self.mask.as_ref().map(|(texture, _)| texture).ok_or(TargetError::NoMask)
    }

    pub fn has_mask(&self) -> bool {
        self.mask.is_some()
    }

    /// The timestamp writes of a pass labelled `label`, when passes are timed.
    /// Every pass a lesson begins on this target passes them on.
    pub fn timestamps(&self, label: Tr) -> Option<wgpu::RenderPassTimestampWrites<'_>> {
        self.timer.as_ref()?.writes(label)
    }

    pub fn aspect(&self) -> f32 {
        self.width as f32 / self.height as f32
    }

    /// Colour and mask attachments, cleared: background colour, mask alpha 0 (the
    /// colour alone on a colour-only target).
    fn cleared_attachments(&self) -> Vec<Option<wgpu::RenderPassColorAttachment<'_>>> {
        let attach = |view, clear| {
            Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations { load: wgpu::LoadOp::Clear(clear), store: wgpu::StoreOp::Store },
            })
        };
        let mut attachments = vec![attach(&self.color_view, BACKGROUND)];
        if let Some((_, view)) = &self.mask {
            attachments.push(attach(view, wgpu::Color::TRANSPARENT));
        }
        attachments
    }

    /// The scene pass: colour and mask cleared (background, alpha 0), depth to far,
    /// stencil to 0. Every lesson's first camera pass; its pipelines are
    /// [`super::ScenePipeline`]s, which pick the variant for the target.
    pub fn scene_pass<'a>(
        &'a self,
        encoder: &'a mut wgpu::CommandEncoder,
        label: Tr,
    ) -> wgpu::RenderPass<'a> {
        encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some(label.en),
            color_attachments: &self.cleared_attachments(),
            depth_stencil_attachment: Some(self.cleared_depth()),
            timestamp_writes: self.timestamps(label),
            ..Default::default()
        })
    }

    /// A pass over the image, keeping what the scene pass drew, with its depth; the
    /// stencil is kept or cleared to 0.
    pub fn overlay_pass<'a>(
        &'a self,
        encoder: &'a mut wgpu::CommandEncoder,
        label: Tr,
        clear_stencil: bool,
    ) -> wgpu::RenderPass<'a> {
        self.pass_over(&self.color_view, encoder, label, clear_stencil)
    }

    /// The same over the mask; `None` on a colour-only target, where work that only
    /// feeds the mask is skipped.
    pub fn mask_pass<'a>(
        &'a self,
        encoder: &'a mut wgpu::CommandEncoder,
        label: Tr,
        clear_stencil: bool,
    ) -> Option<wgpu::RenderPass<'a>> {
        let (_, view) = self.mask.as_ref()?;
        Some(self.pass_over(view, encoder, label, clear_stencil))
    }

    fn pass_over<'a>(
        &'a self,
        view: &'a wgpu::TextureView,
        encoder: &'a mut wgpu::CommandEncoder,
        label: Tr,
        clear_stencil: bool,
    ) -> wgpu::RenderPass<'a> {
        encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some(label.en),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations { load: wgpu::LoadOp::Load, store: wgpu::StoreOp::Store },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &self.depth_view,
                depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Load, store: wgpu::StoreOp::Store }),
                stencil_ops: Some(wgpu::Operations {
                    load: if clear_stencil { wgpu::LoadOp::Clear(0) } else { wgpu::LoadOp::Load },
                    store: wgpu::StoreOp::Store,
                }),
            }),
            timestamp_writes: self.timestamps(label),
            ..Default::default()
        })
    }

    /// Depth cleared to far, stencil to 0.
    fn cleared_depth(&self) -> wgpu::RenderPassDepthStencilAttachment<'_> {
        wgpu::RenderPassDepthStencilAttachment {
            view: &self.depth_view,
            depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Store }),
            stencil_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(0), store: wgpu::StoreOp::Store }),
        }
    }
}

/// Background: a dark slate (linear 0.035, 0.04, 0.055, sRGB-encoded here), so black
/// shadows still read as shadows.
pub const BACKGROUND: wgpu::Color = wgpu::Color { r: 0.206, g: 0.221, b: 0.260, a: 1.0 };
