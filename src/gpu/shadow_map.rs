//! The shadow-map machinery every map lesson shares (shadow maps, soft shadows,
//! cascades; point lights next): the map textures (one 2D map, an array of them, a
//! cube), the light's views each light pass renders with, the pass itself, and the
//! comparison samplers and layout the camera pass reads a depth map through. The
//! frustum a point light's map is fitted to is pure math, in
//! [`crate::truth::light_frustum`]; a sun's fits in [`crate::truth::cascades`].
//!
//! A light pass is the lesson's own shader (its `vs_depth`, which the Shader tab
//! shows and a student may edit) over one bind group the module owns: group 0,
//! binding [`LIGHT_VIEW_BINDING`], the prelude's WGSL `LightView` (`light_view` in
//! the lesson's WGSL), one per map layer at a dynamic offset. So every layer's pass
//! binds the same group at its own offset, and the camera pass's uniforms stay the
//! lesson's.

use super::{scene_depth, texture_entry, uniform_entry, Gpu, Out, PipelineSpec, SceneVertex};
use crate::i18n::Tr;
use crate::truth::light_frustum::LightFrustum;
use glam::Mat4;

/// The depth format of every map and of the light passes' depth buffers: 32-bit
/// float, the precision a light's depth range needs (24-bit fixed point loses the
/// far end of a cascade's box).
pub const MAP_DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Where a light pass's `LightView` is bound in group 0. Not 0: the camera pass's
/// uniforms are there, and a lesson's one WGSL module declares both.
pub const LIGHT_VIEW_BINDING: u32 = 3;

/// The most views a frame renders: a cube's six faces (cascades use up to four).
pub const MAX_LIGHT_VIEWS: usize = 6;

/// The views sit this far apart in their buffer: WebGPU's largest allowed minimum
/// uniform-offset alignment, so the same step is legal on every device.
const VIEW_STRIDE: u64 = 256;

crate::gpu_struct! {
    /// One light view, as the prelude's WGSL struct of the same name: where the
    /// light pass puts a vertex, and the depth range along the light's axis that
    /// passes storing scaled depth (soft shadows' moments, the inset's picture) use.
    pub struct LightView {
        pub clip_from_world: [f32; 16],
        pub near: f32,
        pub far: f32,
        pub _pad: [f32; 2],
    }
}

impl LightView {
    pub fn new(clip_from_world: Mat4, near: f32, far: f32) -> Self {
        Self { clip_from_world: clip_from_world.to_cols_array(), near, far, _pad: [0.0; 2] }
    }

    /// A point light's one perspective view.
    pub fn of_frustum(frustum: &LightFrustum) -> Self {
        Self::new(frustum.light_clip_from_world, frustum.near, frustum.far)
    }
}

/// How a map's texture is laid out: one 2D map, `n` layers of a 2D array, or the
/// six faces of a cube (+x, −x, +y, −y, +z, −z, WebGPU's order).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    Single,
    Layers(u32),
    Cube,
}

impl Shape {
    pub fn layers(self) -> u32 {
        match self {
            Shape::Single => 1,
            // WebGL2 makes a one-layer texture a plain 2D one, which an array view
            // cannot read: an array has at least two.
            Shape::Layers(n) => n.max(2),
            Shape::Cube => 6,
        }
    }

    /// The view the camera pass samples.
    pub fn dimension(self) -> wgpu::TextureViewDimension {
        match self {
            Shape::Single => wgpu::TextureViewDimension::D2,
            Shape::Layers(_) => wgpu::TextureViewDimension::D2Array,
            Shape::Cube => wgpu::TextureViewDimension::Cube,
        }
    }
}

/// A map texture: what the light passes render into, one view per layer, and the
/// one view the camera pass samples.
pub struct MapTexture {
    pub size: u32,
    pub shape: Shape,
    pub format: wgpu::TextureFormat,
    pub texture: wgpu::Texture,
    /// The view the camera pass reads ([`Shape::dimension`]).
    pub sampled: wgpu::TextureView,
    /// One 2D view per layer (cube face), to render into.
    pub layers: Vec<wgpu::TextureView>,
}

impl MapTexture {
    /// A `size`² map of `shape` in `format`, rendered into and sampled.
    pub fn new(gpu: &Gpu, label: &str, format: wgpu::TextureFormat, shape: Shape, size: u32) -> Self {
        Self::with_usage(gpu, label, format, shape, size, wgpu::TextureUsages::TEXTURE_BINDING)
    }

    /// A depth map ([`MAP_DEPTH_FORMAT`]), rendered into and sampled (and copied
    /// out, which the tests do).
    pub fn depth(gpu: &Gpu, label: &str, shape: Shape, size: u32) -> Self {
        let usage = wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_SRC;
        Self::with_usage(gpu, label, MAP_DEPTH_FORMAT, shape, size, usage)
    }

    /// A light pass's depth buffer that nothing samples (a colour map's, an inset's).
    pub fn depth_buffer(gpu: &Gpu, label: &str, size: u32) -> Self {
        let usage = wgpu::TextureUsages::empty();
        Self::with_usage(gpu, label, MAP_DEPTH_FORMAT, Shape::Single, size, usage)
    }

    /// `usage` besides `RENDER_ATTACHMENT`, which every map has.
    pub fn with_usage(
        gpu: &Gpu,
        label: &str,
        format: wgpu::TextureFormat,
        shape: Shape,
        size: u32,
        usage: wgpu::TextureUsages,
    ) -> Self {
        let texture = gpu.device.create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d { width: size, height: size, depth_or_array_layers: shape.layers() },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | usage,
            view_formats: &[],
        });
        let sampled = texture.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(shape.dimension()),
            ..Default::default()
        });
        let layers = (0..shape.layers())
            .map(|k| {
                texture.create_view(&wgpu::TextureViewDescriptor {
                    dimension: Some(wgpu::TextureViewDimension::D2),
                    base_array_layer: k,
                    array_layer_count: Some(1),
                    ..Default::default()
                })
            })
            .collect();
        Self { size, shape, format, texture, sampled, layers }
    }

    /// Whether this texture is already what a frame needs: the size, and at least
    /// the layers (an array is not shrunk when fewer are drawn).
    pub fn holds(&self, shape: Shape, size: u32) -> bool {
        self.size == size
            && match (self.shape, shape) {
                (Shape::Layers(_), Shape::Layers(_)) => self.layers.len() as u32 >= shape.layers(),
                (a, b) => a == b,
            }
    }

    /// Bytes of GPU memory: size² texels a layer.
    pub fn bytes(&self) -> u64 {
        u64::from(self.size).pow(2) * self.layers.len() as u64 * texel_bytes(self.format)
    }
}

/// Bytes a texel of a map takes, for the formats maps are made in (depth, moments,
/// pictures). Written out rather than asked of `TextureFormat::block_copy_size`,
/// whose table of every format would be the page's to download.
pub fn texel_bytes(format: wgpu::TextureFormat) -> u64 {
    use wgpu::TextureFormat as F;
    match format {
        F::R8Unorm => 1,
        F::Rg8Unorm | F::R16Float | F::Depth16Unorm => 2,
        F::Rg16Float
        | F::R32Float
        | F::Rgba8Unorm
        | F::Bgra8Unorm
        | F::Rgba8UnormSrgb
        | F::Bgra8UnormSrgb => 4,
        F::Depth32Float | F::Depth24Plus | F::Depth24PlusStencil8 => 4,
        F::Rg32Float | F::Rgba16Float | F::Depth32FloatStencil8 => 8,
        F::Rgba32Float => 16,
        // Not a map format the course uses: counted as four bytes, said in the log.
        _ => {
            log::warn!("texel_bytes: not a map format here; counted as 4 bytes");
            4
        }
    }
}

/// A frame's light views, one per map layer, in one uniform buffer; the bind group
/// every light pass binds (at the view's offset) and the pipeline layout of every
/// light-pass pipeline.
pub struct LightViews {
    buffer: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    pipeline_layout: wgpu::PipelineLayout,
}

impl LightViews {
    pub fn new(gpu: &Gpu, label: &str) -> Self {
        let device = &gpu.device;
        let buffer = gpu.uniform_buffer(label, (VIEW_STRIDE * MAX_LIGHT_VIEWS as u64) as usize);
        let size = wgpu::BufferSize::new(std::mem::size_of::<LightView>() as u64);
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some(label),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: LIGHT_VIEW_BINDING,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: true,
                    min_binding_size: size,
                },
                count: None,
            }],
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(label),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry {
                binding: LIGHT_VIEW_BINDING,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &buffer,
                    offset: 0,
                    size,
                }),
            }],
        });
        let pipeline_layout = gpu.pipeline_layout(label, &layout);
        Self { buffer, bind_group, pipeline_layout }
    }

    /// This frame's views, the first `MAX_LIGHT_VIEWS` of them.
    pub fn write(&self, gpu: &Gpu, views: &[LightView]) {
        let mut bytes = vec![0u8; VIEW_STRIDE as usize * views.len().min(MAX_LIGHT_VIEWS)];
        for (chunk, view) in bytes.chunks_exact_mut(VIEW_STRIDE as usize).zip(views) {
            chunk[..std::mem::size_of::<LightView>()].copy_from_slice(bytemuck::bytes_of(view));
        }
        gpu.queue.write_buffer(&self.buffer, 0, &bytes);
    }

    /// Bind view `k` (as written by [`write`](Self::write)) for the pass's draws.
    pub fn bind(&self, pass: &mut wgpu::RenderPass<'_>, k: usize) {
        debug_assert!(k < MAX_LIGHT_VIEWS, "light view {k} of {MAX_LIGHT_VIEWS}");
        pass.set_bind_group(0, &self.bind_group, &[(k as u64 * VIEW_STRIDE) as u32]);
    }

    /// A light pass's pipeline over the scene's vertices: the lesson's `vertex`
    /// entry (and `fragment`, for a map with colour), depth test `LessEqual`, both
    /// faces drawn (a wall seen edge-on still casts).
    pub fn pipeline(
        &self,
        gpu: &Gpu,
        label: &str,
        module: &wgpu::ShaderModule,
        vertex: &str,
        fragment: Option<(&str, &[Option<wgpu::ColorTargetState>])>,
    ) -> wgpu::RenderPipeline {
        gpu.pipeline(PipelineSpec {
            label,
            layout: &self.pipeline_layout,
            module,
            vertex,
            buffers: &[Some(SceneVertex::LAYOUT)],
            fragment,
            depth: wgpu::DepthStencilState {
                format: MAP_DEPTH_FORMAT,
                ..scene_depth(true, wgpu::CompareFunction::LessEqual)
            },
            primitive: Default::default(),
        })
    }
}

/// What one light pass renders into: a depth layer, kept (a depth map) or dropped
/// after the pass (the depth buffer of a map stored as colour), and the colour layer
/// with its clear value, if any.
pub struct LightTarget<'a> {
    pub depth: &'a wgpu::TextureView,
    pub keep_depth: bool,
    pub color: Option<(&'a wgpu::TextureView, wgpu::Color)>,
}

impl<'a> LightTarget<'a> {
    /// Depth only, kept: a depth map's layer.
    pub fn depth(view: &'a wgpu::TextureView) -> Self {
        Self { depth: view, keep_depth: true, color: None }
    }
}

/// Begin a light pass: its attachments cleared (depth to 1, the far plane), timed
/// as `label` when the frame's passes are. The lesson then sets its pipeline, binds
/// its view ([`LightViews::bind`]) and draws its casters.
pub fn light_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    target: LightTarget<'_>,
    label: Tr,
    out: Out<'_>,
) -> wgpu::RenderPass<'e> {
    let colors = [target.color.map(|(view, clear)| wgpu::RenderPassColorAttachment {
        view,
        depth_slice: None,
        resolve_target: None,
        ops: wgpu::Operations { load: wgpu::LoadOp::Clear(clear), store: wgpu::StoreOp::Store },
    })];
    let store = if target.keep_depth { wgpu::StoreOp::Store } else { wgpu::StoreOp::Discard };
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label.en),
        color_attachments: if target.color.is_some() { &colors[..] } else { &[] },
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view: target.depth,
            depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store }),
            stencil_ops: None,
        }),
        timestamp_writes: out.timestamps(label),
        ..Default::default()
    })
}

/// The first `count` layers of a depth map, one light pass each: layer k cleared,
/// drawn with `pipeline` and view k of `views` (as written for the frame), timed as
/// `label(k)`; `draw(pass, k)` draws layer k's casters (all of them, or those in
/// its frustum). The cascades' maps and a point light's cube faces.
#[allow(clippy::too_many_arguments)]
pub fn render_layers(
    encoder: &mut wgpu::CommandEncoder,
    map: &MapTexture,
    count: usize,
    views: &LightViews,
    pipeline: &wgpu::RenderPipeline,
    label: impl Fn(usize) -> Tr,
    out: Out<'_>,
    mut draw: impl FnMut(&mut wgpu::RenderPass<'_>, usize),
) {
    for (k, layer) in map.layers.iter().enumerate().take(count.min(MAX_LIGHT_VIEWS)) {
        let mut pass = light_pass(encoder, LightTarget::depth(layer), label(k), out);
        pass.set_pipeline(pipeline);
        views.bind(&mut pass, k);
        draw(&mut pass, k);
    }
}

/// The bind group layout of a camera pass that reads a depth map: its uniforms at
/// 0, the map at 1 (as `shape` lays it out), a comparison sampler at 2.
pub fn camera_layout(device: &wgpu::Device, label: &str, shape: Shape) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some(label),
        entries: &[
            uniform_entry(0),
            texture_entry(1, wgpu::TextureSampleType::Depth, shape.dimension()),
            wgpu::BindGroupLayoutEntry {
                binding: 2,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison),
                count: None,
            },
        ],
    })
}

/// A sampler that compares a point's depth with a depth map's (`LessEqual`: lit
/// where the point is no farther from the light than what the map stores); `Linear`
/// filtering averages the four nearest comparisons (2×2 PCF in hardware).
pub fn compare_sampler(device: &wgpu::Device, label: &str, filter: wgpu::FilterMode) -> wgpu::Sampler {
    device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some(label),
        mag_filter: filter,
        min_filter: filter,
        compare: Some(wgpu::CompareFunction::LessEqual),
        ..Default::default()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_light_view_is_the_preludes() {
        crate::gpu::layout::check::<LightView>(crate::gpu::shaders::COMMON).unwrap();
    }

    #[test]
    fn shapes_have_the_layers_and_views_they_promise() {
        assert_eq!(Shape::Single.layers(), 1);
        assert_eq!(Shape::Layers(1).layers(), 2, "an array has two layers at least (WebGL2)");
        assert_eq!(Shape::Layers(4).layers(), 4);
        assert_eq!(Shape::Cube.layers(), 6);
        assert_eq!(Shape::Cube.dimension(), wgpu::TextureViewDimension::Cube);
    }

    #[test]
    fn the_texel_sizes_are_wgpus() {
        use wgpu::TextureFormat as F;
        for format in [
            F::R8Unorm,
            F::Rg8Unorm,
            F::R16Float,
            F::Rg16Float,
            F::R32Float,
            F::Rgba8Unorm,
            F::Bgra8Unorm,
            F::Rgba8UnormSrgb,
            F::Bgra8UnormSrgb,
            F::Rg32Float,
            F::Rgba16Float,
            F::Rgba32Float,
        ] {
            assert_eq!(Some(texel_bytes(format) as u32), format.block_copy_size(None), "{format:?}");
        }
        for format in [F::Depth16Unorm, F::Depth32Float] {
            let depth = format.block_copy_size(Some(wgpu::TextureAspect::DepthOnly));
            assert_eq!(Some(texel_bytes(format) as u32), depth, "{format:?}");
        }
    }
}
