use super::{color_target, scene_depth, Gpu, PipelineSpec};
use glam::{Mat4, Vec3};

/// A coloured line-list vertex (wireframes: light frusta, tessellation grids).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct LineVertex {
    pub position: [f32; 3],
    pub color: [f32; 3],
}

impl LineVertex {
    pub fn new(position: Vec3, color: Vec3) -> Self {
        Self { position: position.to_array(), color: color.to_array() }
    }
}

/// Draws world-space line lists over the scene, depth-tested, in an overlay pass on
/// the image only (the mask is left alone: a wireframe is a teaching overlay).
#[derive(Clone)]
pub struct LineRenderer {
    pipeline: wgpu::RenderPipeline,
    pipeline_layout: wgpu::PipelineLayout,
    module: wgpu::ShaderModule,
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    vertices: Option<wgpu::Buffer>,
    count: u32,
    /// The variant for the screen's pass, once asked for.
    screen: super::screen::Variant,
}

impl LineRenderer {
    pub fn new(gpu: &Gpu) -> Self {
        let module = gpu.shader(crate::gpu::shaders::LINES);
        // The camera: one matrix.
        let super::UniformBinding { buffer: uniforms, bind_group, pipeline_layout } =
            gpu.uniform_binding("lines", 64);
        let pipeline =
            build(gpu, &pipeline_layout, &module, color_target(None), scene_depth(false, DEPTH_TEST));
        Self {
            pipeline,
            pipeline_layout,
            module,
            uniforms,
            bind_group,
            vertices: None,
            count: 0,
            screen: Default::default(),
        }
    }

    /// The pipeline for the screen's pass (see [`super::screen`]): into `format`,
    /// depth-tested against the screen's depth.
    pub fn on_screen(&self, gpu: &Gpu, format: wgpu::TextureFormat) -> wgpu::RenderPipeline {
        self.screen.get(format, || {
            let target =
                [Some(wgpu::ColorTargetState { format, blend: None, write_mask: wgpu::ColorWrites::ALL })];
            build(
                gpu,
                &self.pipeline_layout,
                &self.module,
                target,
                super::screen::screen_depth(false, DEPTH_TEST),
            )
        })
    }

    /// The pipeline for an overlay into `out`: a target's overlay pass (the image
    /// alone) or the screen's pass.
    pub fn pipeline(&self, gpu: &Gpu, out: super::Out<'_>) -> wgpu::RenderPipeline {
        match out {
            super::Out::Target(_) => self.pipeline.clone(),
            super::Out::Screen(format) => self.on_screen(gpu, format),
        }
    }

    /// Replace the lines (pairs of vertices) and the camera.
    pub fn set(&mut self, gpu: &Gpu, clip_from_world: Mat4, lines: &[LineVertex]) {
        use wgpu::util::DeviceExt;
        gpu.queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&clip_from_world.to_cols_array()));
        self.count = lines.len() as u32;
        self.vertices = (!lines.is_empty()).then(|| {
            gpu.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("lines"),
                contents: bytemuck::cast_slice(lines),
                usage: wgpu::BufferUsages::VERTEX,
            })
        });
    }

    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>) {
        self.draw_with(&self.pipeline, pass);
    }

    /// Draw the lines with `pipeline` (this renderer's or [`LineRenderer::on_screen`]).
    pub fn draw_with(&self, pipeline: &wgpu::RenderPipeline, pass: &mut wgpu::RenderPass<'_>) {
        if let Some(vertices) = &self.vertices {
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, &self.bind_group, &[]);
            pass.set_vertex_buffer(0, vertices.slice(..));
            pass.draw(0..self.count, 0..1);
        }
    }
}

/// Lines are drawn where they are not behind the scene.
const DEPTH_TEST: wgpu::CompareFunction = wgpu::CompareFunction::LessEqual;

fn build(
    gpu: &Gpu,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    target: [Option<wgpu::ColorTargetState>; 1],
    depth: wgpu::DepthStencilState,
) -> wgpu::RenderPipeline {
    gpu.pipeline(PipelineSpec {
        label: "lines",
        layout,
        module,
        vertex: "vs_main",
        buffers: &[Some(wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<LineVertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3],
        })],
        fragment: Some(("fs_main", &target)),
        depth,
        primitive: wgpu::PrimitiveState { topology: wgpu::PrimitiveTopology::LineList, ..Default::default() },
    })
}
