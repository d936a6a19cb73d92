//! An image drawn into a viewport rectangle (`shaders/image.wgsl`): the app's
//! view of the lesson's target, drawn inside egui's pass by a paint callback, and
//! the shadow-maps inset of its depth map. Nearest texel by default; bilinear
//! ([`ImagePipeline::draw_smooth`]) where the image has fewer pixels than the view.

use super::Gpu;

pub struct ImagePipeline {
    layout: wgpu::BindGroupLayout,
    pub pipeline: wgpu::RenderPipeline,
    /// The bilinear variant, when asked for.
    smooth: Option<wgpu::RenderPipeline>,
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
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("image"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: false },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            }],
        });
        let module = gpu.shader(crate::shaders::IMAGE);
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("image"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let build = |fragment: &str| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("image"),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_image"),
                    compilation_options: Default::default(),
                    buffers: &[],
                },
                primitive: Default::default(),
                depth_stencil: depth.clone(),
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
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
        };
        let pipeline = build("fs_image");
        let smooth = smooth.then(|| build("fs_image_smooth"));
        Self { layout, pipeline, smooth }
    }

    /// What one image is bound with.
    pub fn bind_group(&self, gpu: &Gpu, view: &wgpu::TextureView) -> wgpu::BindGroup {
        gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("image"),
            layout: &self.layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::TextureView(view),
            }],
        })
    }

    /// Draw the image over the pass's current viewport, nearest texel.
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, image: &wgpu::BindGroup) {
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, image, &[]);
        pass.draw(0..3, 0..1);
    }

    /// Draw it filtered bilinearly (nearest where the variant was not built).
    pub fn draw_smooth(&self, pass: &mut wgpu::RenderPass<'_>, image: &wgpu::BindGroup) {
        pass.set_pipeline(self.smooth.as_ref().unwrap_or(&self.pipeline));
        pass.set_bind_group(0, image, &[]);
        pass.draw(0..3, 0..1);
    }
}
