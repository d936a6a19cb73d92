//! An image drawn into a viewport rectangle (`shaders/image.wgsl`): the app's
//! view of the lesson's target, drawn inside egui's pass by a paint callback, and
//! the shadow-maps inset of its depth map. Nearest texel by default; bilinear
//! ([`ImagePipeline::draw_smooth`]) where the image has fewer pixels than the view.
//! Both sample (see the shader's header for why not `textureLoad`), clamped to the
//! edge.

use super::Gpu;

pub struct ImagePipeline {
    layout: wgpu::BindGroupLayout,
    pipeline_layout: wgpu::PipelineLayout,
    module: wgpu::ShaderModule,
    nearest: wgpu::Sampler,
    /// The smooth variant's sampler.
    linear: Option<wgpu::Sampler>,
    pub pipeline: wgpu::RenderPipeline,
    /// The bilinear variant, when asked for.
    smooth: Option<wgpu::RenderPipeline>,
    /// The nearest variant for the screen's pass, once asked for.
    screen: super::screen::Variant,
}

impl ImagePipeline {
    /// Drawing into `format`; `depth` is the pass's depth-stencil state, if it has one
    /// (the image neither tests nor writes it); `smooth` also builds the bilinear variant.
    pub fn new(
        gpu: &Gpu,
        format: wgpu::TextureFormat,
        depth: Option<wgpu::DepthStencilState>,
        smooth: bool,
    ) -> Self {
        let device = &gpu.device;
        // Bilinear filtering needs a filterable image (the view's colour is); the
        // nearest-only layout takes any float image.
        let entry = |binding, ty| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty,
            count: None,
        };
        let sampler = wgpu::BindingType::Sampler(if smooth {
            wgpu::SamplerBindingType::Filtering
        } else {
            wgpu::SamplerBindingType::NonFiltering
        });
        let mut entries = vec![
            entry(
                0,
                wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: smooth },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
            ),
            entry(1, sampler),
        ];
        if smooth {
            entries.push(entry(2, sampler));
        }
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("image"),
            entries: &entries,
        });
        let make_sampler = |filter| {
            device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some("image"),
                mag_filter: filter,
                min_filter: filter,
                ..Default::default()
            })
        };
        let nearest = make_sampler(wgpu::FilterMode::Nearest);
        let linear = smooth.then(|| make_sampler(wgpu::FilterMode::Linear));
        let module = gpu.shader(crate::gpu::shaders::IMAGE);
        let pipeline_layout = gpu.pipeline_layout("image", &layout);
        let pipeline = build(device, &pipeline_layout, &module, "fs_image", format, depth.clone());
        let smooth =
            smooth.then(|| build(device, &pipeline_layout, &module, "fs_image_smooth", format, depth));
        Self {
            layout,
            pipeline_layout,
            module,
            nearest,
            linear,
            pipeline,
            smooth,
            screen: Default::default(),
        }
    }

    /// The nearest-texel pipeline for the screen's pass (see [`super::screen`]),
    /// drawing the same bind groups; it neither tests nor writes the screen's depth.
    pub fn on_screen(&self, gpu: &Gpu, format: wgpu::TextureFormat) -> wgpu::RenderPipeline {
        let depth = super::screen::screen_depth(false, wgpu::CompareFunction::Always);
        self.screen.get(format, || {
            build(&gpu.device, &self.pipeline_layout, &self.module, "fs_image", format, Some(depth))
        })
    }

    /// The nearest pipeline for an overlay into `out`: this one's (built for a
    /// target's overlay pass) or the screen's variant.
    pub fn for_out(&self, gpu: &Gpu, out: super::Out<'_>) -> wgpu::RenderPipeline {
        match out {
            super::Out::Target(_) => self.pipeline.clone(),
            super::Out::Screen(format) => self.on_screen(gpu, format),
        }
    }

    /// Draw the image with `pipeline` (this one's or [`ImagePipeline::on_screen`]).
    pub fn draw_with(
        pipeline: &wgpu::RenderPipeline,
        pass: &mut wgpu::RenderPass<'_>,
        image: &wgpu::BindGroup,
    ) {
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, image, &[]);
        pass.draw(0..3, 0..1);
    }

    /// What one image is bound with.
    pub fn bind_group(&self, gpu: &Gpu, view: &wgpu::TextureView) -> wgpu::BindGroup {
        let mut entries = vec![
            wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(view) },
            wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::Sampler(&self.nearest) },
        ];
        if let Some(linear) = &self.linear {
            entries
                .push(wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::Sampler(linear) });
        }
        gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("image"),
            layout: &self.layout,
            entries: &entries,
        })
    }

    /// Draw the image over the pass's current viewport, nearest texel.
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, image: &wgpu::BindGroup) {
        Self::draw_with(&self.pipeline, pass, image);
    }

    /// Draw it filtered bilinearly (nearest where the variant was not built).
    pub fn draw_smooth(&self, pass: &mut wgpu::RenderPass<'_>, image: &wgpu::BindGroup) {
        pass.set_pipeline(self.smooth.as_ref().unwrap_or(&self.pipeline));
        pass.set_bind_group(0, image, &[]);
        pass.draw(0..3, 0..1);
    }
}

/// An image pipeline into `format` with fragment entry `fragment` (its `_to_srgb`
/// form into an sRGB format).
fn build(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    fragment: &str,
    format: wgpu::TextureFormat,
    depth: Option<wgpu::DepthStencilState>,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("image"),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("vs_image"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: Default::default(),
        depth_stencil: depth,
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(&if format.is_srgb() {
                format!("{fragment}_to_srgb")
            } else {
                fragment.to_string()
            }),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}
