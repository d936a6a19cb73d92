//! The GPU parts every lesson shares: the device, the offscreen target, the scene's
//! buffers, a line renderer, read-back, where a lesson's camera pass goes ([`pass`])
//! and drawing straight into the screen's pass ([`screen`]).

mod image;
pub mod layout;
mod lines;
pub mod pass;
mod readback;
mod scene_gpu;
pub mod screen;
pub mod shaders;
pub mod shadow_map;
mod target;
mod timer;

pub use image::ImagePipeline;
pub use lines::{LineRenderer, LineVertex};
pub use pass::{draws, Draws, Out, Passes, Recorded};
#[cfg(not(target_arch = "wasm32"))]
pub use readback::read_texture_rgba8;
pub use readback::Readback;
pub use scene_gpu::{SceneGpu, SceneVertex};
pub use target::{Target, TargetError, COLOR_FORMAT, DEPTH_FORMAT, MASK_FORMAT};
pub use timer::{PassTimer, FEATURE as TIMESTAMP_FEATURE};

/// The device a lesson renders with, whoever created it (eframe's window, the
/// browser, or a headless test).
#[derive(Clone)]
pub struct Gpu {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub limits: wgpu::Limits,
    pub adapter_info: wgpu::AdapterInfo,
    /// Whether the device runs compute shaders and indirect draws with the storage
    /// buffers the shadow volumes' extrusion binds (WebGPU, Vulkan): never on the
    /// GL backend, WebGL2's (which has none) and natively its stand-in.
    pub can_compute: bool,
    /// Whether the lessons use them: where the device can, unless it is a CPU's
    /// (lavapipe, SwiftShader), which runs the compute shader on the cores the CPU
    /// path would use, and slower (docs/PERFORMANCE.md). The tests and `bench
    /// --scaling --compute yes` set it to `can_compute`.
    pub compute: bool,
    /// A WGSL file's replacement text (an edited lesson shader, see
    /// `shader_edit.rs`): [`Gpu::shader`] compiles it in place of the file.
    shader_override: Option<std::sync::Arc<(&'static str, String)>>,
    /// The modules of the files as they are, each compiled once per device: parsing and
    /// validating a file with its prelude costs the wasm time on every compile
    /// (docs/PERFORMANCE.md), and on WebGL2 pipelines of one module share their GL
    /// programs (wgpu's program cache is keyed by module), which spares the browser
    /// compiling and linking the same program again (the view's copies, first without the
    /// screen's depth and then with it: 10 programs instead of 12 before the shadow-maps
    /// page's first frame).
    modules: std::sync::Arc<std::sync::Mutex<std::collections::HashMap<&'static str, wgpu::ShaderModule>>>,
}

#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    #[error("no GPU adapter found ({0}); on Debian install lavapipe: apt-get install mesa-vulkan-drivers libvulkan1")]
    NoAdapter(String),
    #[error("the GPU adapter refused to create a device: {0}")]
    NoDevice(String),
    #[error("reading an image back from the GPU failed: {0}")]
    Readback(String),
    #[error(transparent)]
    Target(#[from] TargetError),
}

impl Gpu {
    pub fn new(adapter: &wgpu::Adapter, device: wgpu::Device, queue: wgpu::Queue) -> Self {
        let flags = wgpu::DownlevelFlags::COMPUTE_SHADERS | wgpu::DownlevelFlags::INDIRECT_EXECUTION;
        let info = adapter.get_info();
        let can_compute = info.backend != wgpu::Backend::Gl
            && adapter.get_downlevel_capabilities().flags.contains(flags)
            && device.limits().max_storage_buffers_per_shader_stage >= 6;
        Self {
            limits: device.limits(),
            can_compute,
            compute: can_compute && info.device_type != wgpu::DeviceType::Cpu,
            device,
            queue,
            adapter_info: adapter.get_info(),
            shader_override: None,
            modules: Default::default(),
        }
    }

    /// The same device, compiling `source` in place of the WGSL file `file`.
    pub fn with_shader(&self, file: &'static str, source: &str) -> Self {
        Self { shader_override: Some(std::sync::Arc::new((file, source.to_string()))), ..self.clone() }
    }

    /// A device without a window, for the CLI, the benchmark and the tests. Honours
    /// `WGPU_BACKEND` and `WGPU_ADAPTER_NAME` (e.g. `WGPU_BACKEND=gl` for llvmpipe's
    /// GLES, the closest native stand-in for WebGL2).
    pub async fn headless() -> Result<Self, GpuError> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                force_fallback_adapter: false,
                compatible_surface: None,
                ..Default::default()
            })
            .await
            .map_err(|e| GpuError::NoAdapter(e.to_string()))?;
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("shadowlab"),
                // The adapter's own limits, so the map size can reach what the device allows.
                required_limits: adapter.limits(),
                // GPU time per pass where the adapter can tell it.
                required_features: adapter.features() & timer::FEATURE,
                ..Default::default()
            })
            .await
            .map_err(|e| GpuError::NoDevice(e.to_string()))?;
        Ok(Self::new(&adapter, device, queue))
    }

    pub fn max_texture_size(&self) -> u32 {
        self.limits.max_texture_dimension_2d
    }

    /// A shader module: the prelude, then `shader`'s file (or its replacement,
    /// see [`Gpu::with_shader`]).
    pub fn shader(&self, shader: crate::gpu::shaders::Shader) -> wgpu::ShaderModule {
        let compile = |source: String| {
            self.device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(shader.file),
                source: wgpu::ShaderSource::Wgsl(source.into()),
            })
        };
        match self.shader_override.as_deref() {
            // An edit is compiled as it is: its errors are the learner's to see.
            Some((file, text)) if *file == shader.file => compile(crate::gpu::shaders::with_prelude(text)),
            _ => {
                let mut modules = self.modules.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
                modules.entry(shader.file).or_insert_with(|| compile(shader.full_source())).clone()
            }
        }
    }

    /// A render pipeline from the parts that differ between the lessons' passes.
    pub fn pipeline(&self, spec: PipelineSpec<'_>) -> wgpu::RenderPipeline {
        self.specialised_pipeline(spec, &[])
    }

    /// The same, with values for the module's pipeline-overridable constants
    /// (WGSL `override`s): a shader variant, compiled with those values folded in.
    pub fn specialised_pipeline(
        &self,
        spec: PipelineSpec<'_>,
        constants: &[(&str, f64)],
    ) -> wgpu::RenderPipeline {
        let compilation_options = || wgpu::PipelineCompilationOptions { constants, ..Default::default() };
        self.device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(spec.label),
            layout: Some(spec.layout),
            vertex: wgpu::VertexState {
                module: spec.module,
                entry_point: Some(spec.vertex),
                compilation_options: compilation_options(),
                buffers: spec.buffers,
            },
            primitive: spec.primitive,
            depth_stencil: Some(spec.depth),
            multisample: Default::default(),
            fragment: spec.fragment.map(|(entry, targets)| wgpu::FragmentState {
                module: spec.module,
                entry_point: Some(entry),
                compilation_options: compilation_options(),
                targets,
            }),
            multiview_mask: None,
            cache: None,
        })
    }

    /// A pipeline of the scene pass (or of any pass over both images) in its two
    /// variants: `spec`'s targets are the image's and the mask's ([`scene_targets`]).
    pub fn scene_pipeline(&self, spec: PipelineSpec<'_>) -> ScenePipeline {
        self.specialised_scene_pipeline(spec, &[])
    }

    /// [`Gpu::scene_pipeline`] with values for the module's overridable constants
    /// (see [`Gpu::specialised_pipeline`]).
    pub fn specialised_scene_pipeline(
        &self,
        spec: PipelineSpec<'_>,
        constants: &[(&str, f64)],
    ) -> ScenePipeline {
        let colour_only = PipelineSpec {
            fragment: spec.fragment.map(|(entry, targets)| (entry, &targets[..targets.len().min(1)])),
            ..spec.clone()
        };
        ScenePipeline {
            colour_only: self.specialised_pipeline(colour_only, constants),
            both: self.specialised_pipeline(spec.clone(), constants),
            recipe: std::sync::Arc::new(Recipe::of(&spec, constants)),
            screen: Default::default(),
        }
    }

    /// The pipeline layout of one bind group (group 0): every pipeline here has one.
    pub fn pipeline_layout(&self, label: &str, layout: &wgpu::BindGroupLayout) -> wgpu::PipelineLayout {
        self.device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(label),
            bind_group_layouts: &[Some(layout)],
            immediate_size: 0,
        })
    }

    /// A uniform buffer of `size` bytes bound alone at group 0, binding 0, with the
    /// pipeline layout that has just that group (the lessons that need nothing else).
    pub fn uniform_binding(&self, label: &str, size: usize) -> UniformBinding {
        let buffer = self.uniform_buffer(label, size);
        let layout = self.device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some(label),
            entries: &[uniform_entry(0)],
        });
        let bind_group = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(label),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: buffer.as_entire_binding() }],
        });
        let pipeline_layout = self.pipeline_layout(label, &layout);
        UniformBinding { buffer, bind_group, pipeline_layout }
    }

    /// The bind group of a pass that reads one texture: the uniforms at binding 0,
    /// the texture at 1, its sampler at 2.
    pub fn textured_bind_group(
        &self,
        label: &str,
        layout: &wgpu::BindGroupLayout,
        uniforms: &wgpu::Buffer,
        view: &wgpu::TextureView,
        sampler: &wgpu::Sampler,
    ) -> wgpu::BindGroup {
        self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(label),
            layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: uniforms.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(view) },
                wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::Sampler(sampler) },
            ],
        })
    }

    /// A 2D texture of one mip level and one sample (every image the lessons draw into).
    pub fn texture_2d(
        &self,
        label: &str,
        (width, height): (u32, u32),
        format: wgpu::TextureFormat,
        usage: wgpu::TextureUsages,
    ) -> wgpu::Texture {
        self.device.create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage,
            view_formats: &[],
        })
    }

    pub fn uniform_buffer(&self, label: &str, size: usize) -> wgpu::Buffer {
        self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: size as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }
}

/// See [`Gpu::uniform_binding`].
pub struct UniformBinding {
    pub buffer: wgpu::Buffer,
    pub bind_group: wgpu::BindGroup,
    pub pipeline_layout: wgpu::PipelineLayout,
}

/// What differs between the lessons' render pipelines; the rest (one module for both
/// stages, no multisampling, no multiview, no cache) is the same everywhere.
#[derive(Clone)]
pub struct PipelineSpec<'a> {
    pub label: &'a str,
    pub layout: &'a wgpu::PipelineLayout,
    pub module: &'a wgpu::ShaderModule,
    pub vertex: &'a str,
    pub buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    /// Entry point and colour targets; `None` for a depth-only pass.
    pub fragment: Option<(&'a str, &'a [Option<wgpu::ColorTargetState>])>,
    pub depth: wgpu::DepthStencilState,
    pub primitive: wgpu::PrimitiveState,
}

/// A scene pipeline for both kinds of [`Target`]: writing the image and the mask, or
/// the image alone (a colour-only target: the app's view). The fragment shader is
/// the same; where the target has no mask its mask output is dropped. A third
/// variant, for the screen's pass ([`ScenePipeline::on_screen`]), is built when a
/// lesson first draws there.
pub struct ScenePipeline {
    both: wgpu::RenderPipeline,
    colour_only: wgpu::RenderPipeline,
    recipe: std::sync::Arc<Recipe>,
    screen: screen::Variant,
}

impl ScenePipeline {
    /// The variant whose attachments are `target`'s.
    pub fn get(&self, target: &Target) -> &wgpu::RenderPipeline {
        if target.has_mask() {
            &self.both
        } else {
            &self.colour_only
        }
    }

    /// The variant for the screen's pass (see [`screen`]): the image alone, into the
    /// screen's colour `format`, with the same depth test against the screen's depth.
    pub fn on_screen(&self, gpu: &Gpu, format: wgpu::TextureFormat) -> wgpu::RenderPipeline {
        self.screen.get(format, || self.recipe.build_for_screen(gpu, format))
    }

    /// The variant for a camera pass into `out`.
    pub fn for_out(&self, gpu: &Gpu, out: Out<'_>) -> wgpu::RenderPipeline {
        match out {
            Out::Target(target) => self.get(target).clone(),
            Out::Screen(format) => self.on_screen(gpu, format),
        }
    }
}

/// What a [`ScenePipeline`] keeps of its spec, to build its screen variant later.
struct Recipe {
    label: String,
    layout: wgpu::PipelineLayout,
    module: wgpu::ShaderModule,
    vertex: String,
    /// (stride, step, attributes) of each vertex buffer slot (`None`: a slot unused).
    buffers: Vec<Option<(u64, wgpu::VertexStepMode, Vec<wgpu::VertexAttribute>)>>,
    /// The fragment entry point and the image's target (its format replaced).
    fragment: Option<(String, Option<wgpu::ColorTargetState>)>,
    depth: wgpu::DepthStencilState,
    primitive: wgpu::PrimitiveState,
    constants: Vec<(String, f64)>,
}

impl Recipe {
    fn of(spec: &PipelineSpec<'_>, constants: &[(&str, f64)]) -> Self {
        Self {
            label: spec.label.to_string(),
            layout: spec.layout.clone(),
            module: spec.module.clone(),
            vertex: spec.vertex.to_string(),
            buffers: spec
                .buffers
                .iter()
                .map(|b| b.as_ref().map(|b| (b.array_stride, b.step_mode, b.attributes.to_vec())))
                .collect(),
            fragment: spec
                .fragment
                .map(|(entry, targets)| (entry.to_string(), targets.first().cloned().flatten())),
            depth: spec.depth.clone(),
            primitive: spec.primitive,
            constants: constants.iter().map(|(k, v)| (k.to_string(), *v)).collect(),
        }
    }

    fn build_for_screen(&self, gpu: &Gpu, format: wgpu::TextureFormat) -> wgpu::RenderPipeline {
        let buffers: Vec<_> = self
            .buffers
            .iter()
            .map(|slot| {
                slot.as_ref().map(|(stride, step, attributes)| wgpu::VertexBufferLayout {
                    array_stride: *stride,
                    step_mode: *step,
                    attributes,
                })
            })
            .collect();
        let targets = self
            .fragment
            .as_ref()
            .map(|(_, target)| [target.clone().map(|t| wgpu::ColorTargetState { format, ..t })]);
        let constants: Vec<(&str, f64)> = self.constants.iter().map(|(k, v)| (k.as_str(), *v)).collect();
        let label = format!("{}, on the screen", self.label);
        gpu.specialised_pipeline(
            PipelineSpec {
                label: &label,
                layout: &self.layout,
                module: &self.module,
                vertex: &self.vertex,
                buffers: &buffers,
                fragment: self
                    .fragment
                    .as_ref()
                    .zip(targets.as_ref())
                    .map(|((entry, _), t)| (entry.as_str(), &t[..])),
                depth: wgpu::DepthStencilState { format: screen::SCREEN_DEPTH_FORMAT, ..self.depth.clone() },
                primitive: self.primitive,
            },
            &constants,
        )
    }
}

/// The two colour targets every scene pipeline writes: the image and the mask, with
/// the same (no) blending. WebGL2 has no independent blend: a pipeline's targets
/// must share blend state and write mask, so anything that treats the image and the
/// mask differently (overlays, blended shadows) draws in a pass of its own with one
/// target ([`color_target`], [`mask_target`]).
pub fn scene_targets() -> [Option<wgpu::ColorTargetState>; 2] {
    [
        Some(wgpu::ColorTargetState {
            format: COLOR_FORMAT,
            blend: None,
            write_mask: wgpu::ColorWrites::ALL,
        }),
        Some(wgpu::ColorTargetState { format: MASK_FORMAT, blend: None, write_mask: wgpu::ColorWrites::ALL }),
    ]
}

/// The image alone (for a pass with only the colour attachment).
pub fn color_target(blend: Option<wgpu::BlendState>) -> [Option<wgpu::ColorTargetState>; 1] {
    [Some(wgpu::ColorTargetState { format: COLOR_FORMAT, blend, write_mask: wgpu::ColorWrites::ALL })]
}

/// The mask alone (for a pass with only the mask attachment).
pub fn mask_target(
    blend: Option<wgpu::BlendState>,
    write_mask: wgpu::ColorWrites,
) -> [Option<wgpu::ColorTargetState>; 1] {
    [Some(wgpu::ColorTargetState { format: MASK_FORMAT, blend, write_mask })]
}

/// Depth-stencil state of a scene pipeline on the shared target (no stencil use).
pub fn scene_depth(write: bool, compare: wgpu::CompareFunction) -> wgpu::DepthStencilState {
    wgpu::DepthStencilState {
        format: DEPTH_FORMAT,
        depth_write_enabled: Some(write),
        depth_compare: Some(compare),
        stencil: Default::default(),
        bias: Default::default(),
    }
}

/// A lesson's inset (the light's map, the view from above): a square of `share` of
/// the view's shorter side in its top right corner, with a small margin, as
/// `[x, y, side, side]` in pixels of the view `[x, y, width, height]`.
pub fn inset_viewport([x, y, width, height]: [f32; 4], share: f32) -> [f32; 4] {
    let side = (width.min(height) * share).floor().max(1.0);
    let margin = (side * 0.04).floor();
    [x + width - side - margin, y + margin, side, side]
}

/// A texture the fragment stage reads, at `binding`.
pub fn texture_entry(
    binding: u32,
    sample_type: wgpu::TextureSampleType,
    view_dimension: wgpu::TextureViewDimension,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture { sample_type, view_dimension, multisampled: false },
        count: None,
    }
}

pub fn uniform_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}
