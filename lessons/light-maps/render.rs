//! Light maps: the render part, the GPU side of the lesson (its pipelines, textures
//! and passes); the course part (settings, card, exercises, the registry row) is
//! `mod.rs` beside it.

use super::atlas::Atlas;
use super::bake::{atlas_for, AtlasKey, Baked};
use super::*;
use crate::gpu::{
    draws, scene_depth, scene_targets, uniform_entry, Gpu, ImagePipeline, LineRenderer, LineVertex, Out,
    Passes, PipelineSpec, Recorded, SceneGpu, ScenePipeline, SceneVertex,
};
use std::sync::Arc;
use wgpu::util::DeviceExt;

/// Builds the receiver's and the occluders' pipelines, lit or the texel-density
/// view (entry points of their own: see the shader).
type BuildPipelines = dyn Fn(&Gpu, bool) -> [ScenePipeline; 2];

crate::gpu_struct! {
    /// What the lesson's passes read, as the WGSL struct (checked by naga in the tests).
    struct Uniforms {
        clip_from_world: [f32; 16],
        /// The lights *as baked* (w = 1 when on): the occluders' attached shadow.
        light1: [f32; 4],
        light2: [f32; 4],
        eye_position: [f32; 4],
        plane_point: [f32; 4],
        /// w: the receiver's size.
        tangent_u: [f32; 4],
        /// w: the receiver's map side, texels.
        tangent_v: [f32; 4],
        /// x, y: the atlas's size in texels; z: the density the receiver's map has
        /// (texels per world unit).
        atlas: [f32; 4],
        /// The pinned pixel's texel: x, y; z = 1 in the receiver's map, 2 in the
        /// atlas, 0 for none.
        pin: [f32; 4],
    }
}

/// An occluder vertex with its place in the atlas (texel coordinates over the
/// atlas's size): one per triangle corner, since a vertex on a chart's border has
/// a place in each chart it borders.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct AtlasVertex {
    position: [f32; 3],
    normal: [f32; 3],
    albedo: [f32; 3],
    uv: [f32; 2],
}

impl AtlasVertex {
    const LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<AtlasVertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x3, 3 => Float32x2],
    };
}

/// The occluders unwrapped into the atlas.
fn atlas_vertices(scene: &crate::truth::scene::Scene, atlas: &Atlas) -> Vec<AtlasVertex> {
    let size = glam::Vec2::new(atlas.width as f32, atlas.height as f32);
    let mut out = Vec::new();
    for (mi, m) in scene.meshes.iter().enumerate().filter(|(_, m)| m.role == Role::Occluder) {
        for (t, (_, corners)) in atlas.corners[mi].iter().enumerate() {
            for (&i, corner) in m.indices[t * 3..t * 3 + 3].iter().zip(corners) {
                let i = i as usize;
                out.push(AtlasVertex {
                    position: m.positions[i].to_array(),
                    normal: m.normals[i].to_array(),
                    albedo: m.albedo.to_array(),
                    uv: (*corner / size).to_array(),
                });
            }
        }
    }
    out
}

struct AtlasGpu {
    key: AtlasKey,
    atlas: Arc<Atlas>,
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    vertices: wgpu::Buffer,
    count: u32,
    /// The inset's picture of the atlas: baked light as grey, padding texels
    /// tinted red, empty texels dark blue.
    preview: wgpu::Texture,
    /// Which texels are padding (dilated).
    dilated: Vec<bool>,
    inset_bind_group: wgpu::BindGroup,
}

struct MapTexture {
    size: u32,
    texture: wgpu::Texture,
    view: wgpu::TextureView,
}

pub struct LightMaps {
    uniforms: wgpu::Buffer,
    layout: wgpu::BindGroupLayout,
    samplers: [wgpu::Sampler; 2],
    /// The receiver's and the occluders' pipelines, lit; the texel-density view's
    /// pair is built when first shown.
    pipelines: [ScenePipeline; 2],
    density_pipelines: Option<[ScenePipeline; 2]>,
    /// What builds a pair of them: lit or the texel-density view.
    build: Box<BuildPipelines>,
    map: Option<MapTexture>,
    atlas: Option<AtlasGpu>,
    /// Bilinear and nearest, over the current map and atlas.
    bind_groups: Option<[wgpu::BindGroup; 2]>,
    inset: ImagePipeline,
    /// The charts' outlines, in the inset.
    outlines: LineRenderer,
    bake: Option<Bake>,
    occlusion: Option<(crate::truth::scene::ReceiverDesc, Occlusion)>,
    last_bake_ms: f64,
    /// What laying the atlas out took (once per scene, density and padding).
    layout_ms: f64,
}

impl LightMaps {
    pub fn new(gpu: &Gpu) -> Self {
        let device = &gpu.device;
        let module = gpu.shader(SHADER);
        let uniforms = gpu.uniform_buffer("light-maps uniforms", std::mem::size_of::<Uniforms>());
        let texture = |binding| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: true },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("light-maps"),
            entries: &[
                uniform_entry(0),
                texture(1),
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
                texture(3),
            ],
        });
        let sampler = |filter| {
            device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some("light map"),
                address_mode_u: wgpu::AddressMode::ClampToEdge,
                address_mode_v: wgpu::AddressMode::ClampToEdge,
                mag_filter: filter,
                min_filter: filter,
                ..Default::default()
            })
        };
        let samplers = [sampler(wgpu::FilterMode::Linear), sampler(wgpu::FilterMode::Nearest)];
        let pipeline_layout = gpu.pipeline_layout("light-maps", &layout);
        let build = move |gpu: &Gpu, density: bool| {
            let pipeline = |vertex: &str, layout_of: wgpu::VertexBufferLayout<'static>, entry: &str| {
                let spec = PipelineSpec {
                    label: entry,
                    layout: &pipeline_layout,
                    module: &module,
                    vertex,
                    buffers: &[Some(layout_of)],
                    fragment: Some((entry, &scene_targets())),
                    depth: scene_depth(true, wgpu::CompareFunction::Less),
                    primitive: Default::default(),
                };
                gpu.scene_pipeline(spec)
            };
            let suffix = if density { "_density" } else { "" };
            [
                pipeline("vs_main", SceneVertex::LAYOUT, &format!("fs_receiver{suffix}")),
                pipeline("vs_atlas", AtlasVertex::LAYOUT, &format!("fs_occluder{suffix}")),
            ]
        };
        // The inset is drawn in the overlay pass, which has the target's depth.
        let inset = ImagePipeline::new(
            gpu,
            crate::gpu::COLOR_FORMAT,
            Some(scene_depth(false, wgpu::CompareFunction::Always)),
            false,
        );
        Self {
            pipelines: build(gpu, false),
            density_pipelines: None,
            build: Box::new(build),
            uniforms,
            layout,
            samplers,
            map: None,
            atlas: None,
            bind_groups: None,
            inset,
            outlines: LineRenderer::new(gpu),
            bake: None,
            occlusion: None,
            last_bake_ms: 0.0,
            layout_ms: 0.0,
        }
    }

    /// The receiver's map texture at `size`, and the atlas for `key`; the bind
    /// groups over both when either changed.
    fn update_textures(&mut self, gpu: &Gpu, frame: &Frame<'_>, size: u32, key: AtlasKey, input: &BakeInput) {
        let mut changed = false;
        let new_texture = |label, (width, height)| {
            gpu.device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: wgpu::TextureFormat::Rgba8Unorm,
                usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                view_formats: &[],
            })
        };
        if self.map.as_ref().is_none_or(|m| m.size != size) {
            let texture = new_texture("light map", (size, size));
            let view = texture.create_view(&Default::default());
            self.map = Some(MapTexture { size, texture, view });
            changed = true;
        }
        if self.atlas.as_ref().is_none_or(|a| a.key != key) {
            let start = web_time::Instant::now();
            let atlas = Arc::new(atlas_for(frame.scene, input));
            self.layout_ms = start.elapsed().as_secs_f64() * 1e3;
            let texture = new_texture("light-map atlas", (atlas.width, atlas.height));
            let view = texture.create_view(&Default::default());
            let vertices = atlas_vertices(frame.scene, &atlas);
            let buffer = gpu.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("atlas vertices"),
                contents: bytemuck::cast_slice(&vertices),
                usage: wgpu::BufferUsages::VERTEX,
            });
            let preview = new_texture("light-map atlas preview", (atlas.width, atlas.height));
            let inset_bind_group = self.inset.bind_group(gpu, &preview.create_view(&Default::default()));
            let mut dilated = vec![false; (atlas.width * atlas.height) as usize];
            for &(t, _) in &atlas.fill {
                dilated[t as usize] = true;
            }
            self.atlas = Some(AtlasGpu {
                key,
                atlas,
                texture,
                view,
                vertices: buffer,
                count: vertices.len() as u32,
                preview,
                dilated,
                inset_bind_group,
            });
            changed = true;
        }
        if changed || self.bind_groups.is_none() {
            let (Some(map), Some(atlas)) = (&self.map, &self.atlas) else { return };
            self.bind_groups = Some([0, 1].map(|k| {
                gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("light-maps"),
                    layout: &self.layout,
                    entries: &[
                        wgpu::BindGroupEntry { binding: 0, resource: self.uniforms.as_entire_binding() },
                        wgpu::BindGroupEntry {
                            binding: 1,
                            resource: wgpu::BindingResource::TextureView(&map.view),
                        },
                        wgpu::BindGroupEntry {
                            binding: 2,
                            resource: wgpu::BindingResource::Sampler(&self.samplers[k]),
                        },
                        wgpu::BindGroupEntry {
                            binding: 3,
                            resource: wgpu::BindingResource::TextureView(&atlas.view),
                        },
                    ],
                })
            }));
        }
    }

    /// Everything a frame needs before its pass, for either path: a step of the
    /// bake and the uniforms.
    fn prepare(&mut self, gpu: &Gpu, frame: &Frame<'_>) -> Settings {
        self.advance_bake(gpu, frame);
        let state = frame.state;
        let s: Settings = state.settings();
        let plane = frame.scene.receiver.plane;
        let (tu, tv) = plane.tangents();
        let (aw, ah) = self.atlas.as_ref().map_or((1, 1), |a| (a.atlas.width, a.atlas.height));
        let pin = pinned_texel(frame, self.atlas.as_ref().map(|a| &*a.atlas));
        let uniforms = Uniforms {
            clip_from_world: frame.clip_from_world.to_cols_array(),
            light1: Light { position: s.baked_light, on: s.light1_on }.to_uniform(),
            light2: Light { position: s.baked_light2, on: s.light2_on }.to_uniform(),
            eye_position: state.common.camera.eye().extend(1.0).to_array(),
            plane_point: plane.point.extend(1.0).to_array(),
            tangent_u: tu.extend(frame.scene.receiver.size).to_array(),
            tangent_v: tv.extend(s.texels as f32).to_array(),
            atlas: [aw as f32, ah as f32, s.texels as f32 / frame.scene.receiver.size, 0.0],
            pin: match pin {
                Some((which, [x, y])) => [x as f32, y as f32, which as f32, 0.0],
                None => [0.0; 4],
            },
        };
        gpu.queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniforms));
        if s.atlas {
            if let Some(a) = &self.atlas {
                let pinned = pin.filter(|(which, _)| *which == 2).map(|(_, t)| t);
                self.outlines.set(gpu, glam::Mat4::IDENTITY, &chart_outlines(&a.atlas, pinned));
            }
        }
        s
    }

    /// Start a bake when its input changed, advance it within the budget, upload the
    /// rows it finished.
    fn advance_bake(&mut self, gpu: &Gpu, frame: &Frame<'_>) {
        let input = bake_input(frame.state, frame.scene.receiver.clone());
        let key = input.atlas_key();
        self.update_textures(gpu, frame, input.size, key, &input);
        let Some(atlas) = &self.atlas else { return };
        if self.bake.as_ref().is_none_or(|b| b.input != input) {
            // A new change interrupts the old bake; the layout is kept.
            self.bake = Some(Bake::with_atlas(input, atlas.atlas.clone()));
        }
        if self.occlusion.as_ref().is_none_or(|(r, _)| *r != frame.scene.receiver) {
            self.occlusion = Some((frame.scene.receiver.clone(), Occlusion::new(frame.scene)));
        }
        let (Some(bake), Some((_, occlusion)), Some(map)) = (&mut self.bake, &self.occlusion, &self.map)
        else {
            return;
        };
        if bake.done() {
            return;
        }
        let Baked { receiver, atlas: rows } = bake.step(occlusion, frame.budget);
        // The texels of `rows` of an image `width` wide.
        let rows_of = |width: u32, rows: &std::ops::Range<u32>| {
            (rows.start * width) as usize..(rows.end * width) as usize
        };
        let n = bake.input.size;
        upload_rows(gpu, &map.texture, n, receiver.clone(), &bake.texels[rows_of(n, &receiver)]);
        let (a, w) = (&atlas.atlas, atlas.atlas.width);
        let range = rows_of(w, &rows);
        let preview: Vec<Texel> = range
            .clone()
            .map(|i| {
                let t = bake.atlas_texels[i];
                match (a.sources[i].is_some(), atlas.dilated[i]) {
                    (true, _) => [t[0], t[0], t[0], 255],
                    (false, true) => [t[0].max(60), t[0] / 2, t[0] / 2, 255],
                    (false, false) => [24, 28, 56, 255],
                }
            })
            .collect();
        upload_rows(gpu, &atlas.texture, w, rows.clone(), &bake.atlas_texels[range]);
        upload_rows(gpu, &atlas.preview, w, rows, &preview);
        if bake.done() {
            self.last_bake_ms = bake.elapsed().as_secs_f64() * 1e3;
        }
    }
}

/// Upload `rows` of an image `width` texels wide: `texels` are those rows' own.
fn upload_rows(gpu: &Gpu, texture: &wgpu::Texture, width: u32, rows: std::ops::Range<u32>, texels: &[Texel]) {
    if rows.is_empty() {
        return;
    }
    gpu.queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d { x: 0, y: rows.start, z: 0 },
            aspect: wgpu::TextureAspect::All,
        },
        bytemuck::cast_slice(texels),
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(width * 4),
            rows_per_image: Some(rows.len() as u32),
        },
        wgpu::Extent3d { width, height: rows.len() as u32, depth_or_array_layers: 1 },
    );
}

use super::bake::Texel;

/// Each chart's rectangle as lines in the inset's clip space (the atlas's top left
/// at (−1, 1)); the pinned texel and its chart in yellow.
fn chart_outlines(atlas: &Atlas, pinned: Option<[u32; 2]>) -> Vec<LineVertex> {
    let (w, h) = (atlas.width as f32, atlas.height as f32);
    let at = |x: f32, y: f32| Vec3::new(x / w * 2.0 - 1.0, 1.0 - y / h * 2.0, 0.0);
    let mut lines = Vec::new();
    let mut rect = |[x, y, cw, ch]: [f32; 4], colour: Vec3| {
        let corners = [at(x, y), at(x + cw, y), at(x + cw, y + ch), at(x, y + ch)];
        for k in 0..4 {
            lines.push(LineVertex::new(corners[k], colour));
            lines.push(LineVertex::new(corners[(k + 1) % 4], colour));
        }
    };
    let (cyan, yellow) = (Vec3::new(0.3, 0.9, 1.0), Vec3::new(1.0, 0.9, 0.2));
    let pinned_chart = pinned
        .and_then(|[x, y]| atlas.source_texel(y * atlas.width + x))
        .and_then(|t| atlas.sources[t as usize])
        .map(|s| s.chart as usize);
    for (k, c) in atlas.charts.iter().enumerate() {
        rect(c.rect.map(|v| v as f32), if Some(k) == pinned_chart { yellow } else { cyan });
    }
    if let Some([x, y]) = pinned {
        // At least two inset pixels wide, whatever the atlas's size.
        let grow = (atlas.width.max(atlas.height) as f32 / 200.0).max(0.0);
        rect([x as f32 - grow, y as f32 - grow, 1.0 + 2.0 * grow, 1.0 + 2.0 * grow], yellow);
    }
    lines
}

/// The texel the pinned pixel reads (the one its point lies in): 1 and (i, j) in
/// the receiver's map, 2 and (i, j) in the atlas.
fn pinned_texel(frame: &Frame<'_>, atlas: Option<&Atlas>) -> Option<(u32, [u32; 2])> {
    let surface = frame.pinned?;
    let mesh = frame.scene.meshes.get(surface.mesh)?;
    if mesh.role == Role::Receiver {
        let n = frame.state.settings::<Settings>().texels;
        let r = &frame.scene.receiver;
        let (tu, tv) = r.plane.tangents();
        let p = surface.point - r.plane.point;
        let texel = |d: f32| ((d / r.size + 0.5) * n as f32).floor().clamp(0.0, n as f32 - 1.0) as u32;
        return Some((1, [texel(p.dot(tu)), texel(p.dot(tv))]));
    }
    let atlas = atlas?;
    let p = atlas.texel_position(surface.mesh, surface.triangle, surface.barycentric)?;
    let clamp = |v: f32, n: u32| v.floor().clamp(0.0, n as f32 - 1.0) as u32;
    Some((2, [clamp(p.x, atlas.width), clamp(p.y, atlas.height)]))
}

/// The inset's rectangle (`[x, y, width, height]`, pixels) in the top right corner
/// of the view: the atlas's aspect, at most a third of the view's shorter side tall.
fn inset_viewport([x, y, width, height]: [f32; 4], (aw, ah): (u32, u32)) -> [f32; 4] {
    let side = (width.min(height) * 0.35).floor().max(1.0);
    let aspect = aw as f32 / ah.max(1) as f32;
    let (w, h) =
        if aspect >= 1.0 { (side, (side / aspect).max(1.0)) } else { ((side * aspect).max(1.0), side) };
    let margin = (side * 0.04).floor();
    [x + width - w.floor() - margin, y + margin, w.floor(), h.floor()]
}

/// The scene pass's draws, into a target or the screen: the receiver with its map
/// (`receiver`), the occluders with the atlas (`occluder`).
fn draw_scene(
    pass: &mut wgpu::RenderPass<'_>,
    scene: &SceneGpu,
    occluders: (&wgpu::Buffer, u32),
    bind_group: &wgpu::BindGroup,
    [receiver, occluder]: [&wgpu::RenderPipeline; 2],
) {
    pass.set_bind_group(0, bind_group, &[]);
    scene.bind(pass);
    pass.set_pipeline(receiver);
    for mesh in scene.meshes.iter().filter(|m| m.role == Role::Receiver) {
        pass.draw_indexed(mesh.indices.clone(), 0, 0..1);
    }
    // (A scene without occluders has an empty buffer, which cannot be sliced.)
    if occluders.1 > 0 {
        pass.set_pipeline(occluder);
        pass.set_vertex_buffer(0, occluders.0.slice(..));
        pass.draw(0..occluders.1, 0..1);
    }
}

impl Lesson for LightMaps {
    /// The receiver's light map and the occluders' atlas, 4 bytes a texel.
    fn memory_bytes(&self, _view: (u32, u32)) -> u64 {
        self.bake.as_ref().map_or(0, |b| b.total_bytes() as u64)
    }

    fn render(&mut self, gpu: &Gpu, frame: &Frame<'_>, out: Out<'_>) -> Recorded {
        let s = self.prepare(gpu, frame);
        let (Some(groups), Some(atlas)) = (&self.bind_groups, &self.atlas) else { return Recorded::Drawn };
        let bind_group = groups[s.filter as usize].clone();
        if s.view == View::Density && self.density_pipelines.is_none() {
            self.density_pipelines = Some((self.build)(gpu, true));
        }
        let pipelines = match (&self.density_pipelines, s.view) {
            (Some(density), View::Density) => density,
            _ => &self.pipelines,
        };
        let [receiver, occluder] = [&pipelines[0], &pipelines[1]].map(|p| p.for_out(gpu, out));
        let scene = frame.scene_gpu.clone();
        let (vertices, count) = (atlas.vertices.clone(), atlas.count);
        let camera = draws(move |pass, _view| {
            draw_scene(pass, &scene, (&vertices, count), &bind_group, [&receiver, &occluder])
        });
        let mut passes =
            Passes::scene(tr("scene with the light maps", "сцена с картами освещённости"), camera);
        if s.atlas {
            let image = (self.inset.for_out(gpu, out), atlas.inset_bind_group.clone());
            let lines = (self.outlines.pipeline(gpu, out), self.outlines.clone());
            let size = (atlas.atlas.width, atlas.atlas.height);
            let overlay = draws(move |pass, view| {
                let [x, y, w, h] = inset_viewport(view, size);
                pass.set_viewport(x, y, w, h, 0.0, 1.0);
                ImagePipeline::draw_with(&image.0, pass, &image.1);
                lines.1.draw_with(&lines.0, pass);
            });
            passes = passes.with_overlay(Some((tr("atlas inset", "врезка атласа"), overlay)));
        }
        Recorded::Passes(passes)
    }

    fn progress(&self) -> Option<f32> {
        self.bake.as_ref().filter(|b| !b.done()).map(Bake::progress)
    }

    fn status(&self, lang: Lang) -> Vec<String> {
        let Some(bake) = &self.bake else { return Vec::new() };
        let n = bake.input.size;
        let mib = |b: usize| b as f64 / (1024.0 * 1024.0);
        let a = &bake.atlas;
        let en = lang == Lang::En;
        let mut lines = vec![
            if en {
                format!("Receiver's map: {n}×{n} texels × 4 bytes = {:.2} MiB", mib(bake.bytes()))
            } else {
                format!("Карта приёмника: {n}×{n} текселей × 4 байта = {:.2} МиБ", mib(bake.bytes()))
            },
            if en {
                format!(
                    "Occluders' atlas: {} charts in {}×{} texels = {:.2} MiB; together {:.2} MiB",
                    a.charts.len(),
                    a.width,
                    a.height,
                    mib(a.bytes()),
                    mib(bake.total_bytes())
                )
            } else {
                format!(
                    "Атлас объектов: {} островов в {}×{} текселях = {:.2} МиБ; всего {:.2} МиБ",
                    a.charts.len(),
                    a.width,
                    a.height,
                    mib(a.bytes()),
                    mib(bake.total_bytes())
                )
            },
        ];
        if a.density < a.wanted_density * 0.999 {
            lines.push(if en {
                format!(
                    "The atlas's density is lowered to {:.1} texels per unit (the receiver has {:.1}) to fit the device's largest texture",
                    a.density, a.wanted_density
                )
            } else {
                format!(
                    "Плотность атласа снижена до {:.1} текселя на единицу (у приёмника {:.1}), чтобы поместиться в наибольшую текстуру устройства",
                    a.density, a.wanted_density
                )
            });
        }
        lines.push(if bake.done() {
            if en {
                format!("Baked in {:.0} ms", self.last_bake_ms)
            } else {
                format!("Рассчитана за {:.0} мс", self.last_bake_ms)
            }
        } else if en {
            format!("Baking… {:.0}%", bake.progress() * 100.0)
        } else {
            format!("Расчёт… {:.0}%", bake.progress() * 100.0)
        });
        lines
    }

    fn timings(&self) -> Vec<(&'static str, f64)> {
        let (all, atlas) = self.bake.as_ref().map_or((0, 0), |b| (b.total_bytes(), b.atlas.bytes()));
        vec![
            ("bake_ms", self.last_bake_ms),
            ("atlas_layout_ms", self.layout_ms),
            ("lightmap_bytes", all as f64),
            ("atlas_bytes", atlas as f64),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_uniforms_are_the_shaders() {
        crate::gpu::layout::check::<Uniforms>(&SHADER.full_source()).unwrap();
    }
}
