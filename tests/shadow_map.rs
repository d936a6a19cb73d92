//! The shared shadow-map module on a real device: every shape's layers are
//! separate images, and each light pass (`render_layers`) lands in the layer it was
//! given, with the light view it bound. A depth written by view k into layer k is read back from
//! layer k and from no other; a cube's six faces included (what a point light's
//! map needs), and an array's layers (the cascades').

mod common;

use glam::{Mat4, Vec3};
use shadowlab::gpu::shaders::Shader;
use shadowlab::gpu::shadow_map::{render_layers, LightView, LightViews, MapTexture, Shape};
use shadowlab::gpu::{SceneVertex, Target};
use shadowlab::i18n::tr;
use wgpu::util::DeviceExt;

/// The smallest light pass: the lesson's `vs_depth` with the shared binding.
const SHADER: Shader = Shader {
    file: "shadow-map-test.wgsl",
    source: "@group(0) @binding(3) var<uniform> light_view: LightView;
@vertex
fn vs_depth(v: SceneVertex) -> @builtin(position) vec4<f32> {
    return light_view.clip_from_world * vec4<f32>(v.position, 1.0);
}",
};

const SIZE: u32 = 8;

/// The depth view `k` writes: a plane at z = 0 moved to (k + 1) / 8.
fn depth_of(k: usize) -> f32 {
    (k as f32 + 1.0) / 8.0
}

/// Each layer's texels, read back: `SIZE`² floats a layer.
fn read_layers(gpu: &shadowlab::gpu::Gpu, map: &MapTexture) -> Vec<Vec<f32>> {
    let row = 256u32; // SIZE × 4 bytes, padded to the copy alignment
    let layers = map.layers.len() as u32;
    let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("depth read-back"),
        size: u64::from(row * SIZE * layers),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture: &map.texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::DepthOnly,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(row),
                rows_per_image: Some(SIZE),
            },
        },
        wgpu::Extent3d { width: SIZE, height: SIZE, depth_or_array_layers: layers },
    );
    gpu.queue.submit([encoder.finish()]);
    buffer.slice(..).map_async(wgpu::MapMode::Read, |r| r.expect("mapped"));
    gpu.device.poll(wgpu::PollType::wait_indefinitely()).expect("the copy");
    let bytes = buffer.slice(..).get_mapped_range().expect("mapped").to_vec();
    (0..layers as usize)
        .map(|k| {
            (0..SIZE as usize)
                .flat_map(|y| {
                    let at = (k * SIZE as usize + y) * row as usize;
                    bytemuck::cast_slice::<u8, f32>(&bytes[at..at + 4 * SIZE as usize]).to_vec()
                })
                .collect()
        })
        .collect()
}

#[test]
fn each_view_lands_in_its_own_layer_for_every_shape() {
    let gpu = common::gpu();
    let module = gpu.shader(SHADER);
    let views = LightViews::new(&gpu, "test light views");
    let pipeline = views.pipeline(&gpu, "test depth", &module, "vs_depth", None);
    // One triangle over the whole square, at z = 0.
    let vertex =
        |x: f32, y: f32| SceneVertex { position: [x, y, 0.0], normal: [0.0, 0.0, 1.0], albedo: [1.0; 3] };
    let triangle = [vertex(-1.0, -1.0), vertex(3.0, -1.0), vertex(-1.0, 3.0)];
    let vertices = gpu.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("test triangle"),
        contents: bytemuck::cast_slice(&triangle),
        usage: wgpu::BufferUsages::VERTEX,
    });
    let target = Target::colour_only(&gpu, 1, 1).expect("a 1×1 target");
    for shape in [Shape::Single, Shape::Layers(4), Shape::Cube] {
        let map = MapTexture::depth(&gpu, "test map", shape, SIZE);
        assert_eq!(map.layers.len() as u32, shape.layers());
        let light: Vec<LightView> = (0..map.layers.len())
            .map(|k| LightView::new(Mat4::from_translation(Vec3::new(0.0, 0.0, depth_of(k))), 0.0, 1.0))
            .collect();
        views.write(&gpu, &light);
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        let label = |_| tr("test layer", "тестовый слой");
        let out = shadowlab::gpu::Out::Target(&target);
        render_layers(&mut encoder, &map, map.layers.len(), &views, &pipeline, label, out, |pass, _| {
            pass.set_vertex_buffer(0, vertices.slice(..));
            pass.draw(0..3, 0..1);
        });
        gpu.queue.submit([encoder.finish()]);
        let layers = read_layers(&gpu, &map);
        for (k, texels) in layers.iter().enumerate() {
            for d in texels {
                assert!((d - depth_of(k)).abs() < 1e-6, "{shape:?} layer {k}: {d}, not {}", depth_of(k));
            }
        }
        assert_eq!(map.bytes(), u64::from(SIZE * SIZE * 4) * map.layers.len() as u64, "{shape:?}");
        assert!(map.holds(shape, SIZE) && !map.holds(shape, SIZE * 2));
    }
}

/// Samples a depth cube along each of a list of directions, one pixel each.
const SAMPLE: Shader = Shader {
    file: "cube-sample-test.wgsl",
    source: "struct Directions { d: array<vec4<f32>, 64> };
@group(0) @binding(0) var<uniform> dirs: Directions;
@group(0) @binding(1) var cube: texture_depth_cube;
@group(0) @binding(2) var nearest: sampler;
@vertex
fn vs_full(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let xy = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u)) * 2.0 - 1.0;
    return vec4<f32>(xy, 0.0, 1.0);
}
@fragment
fn fs_sample(@builtin(position) at: vec4<f32>) -> @location(0) vec4<f32> {
    let d = textureSampleLevel(cube, nearest, dirs.d[u32(at.x)].xyz, 0);
    return vec4<f32>(d, 0.0, 0.0, 1.0);
}",
};

/// A point light in the middle of the demo scene renders its six faces into a depth
/// cube (`Shape::Cube`, `truth::light_frustum::cube_faces`), and the cube, sampled
/// on the GPU along 64 directions, gives what the ray tracer finds along each: the
/// distance to the nearest surface (to 1%, measured along the face's axis), or the
/// far plane where the ray leaves the scene. A face drawn mirrored or turned would
/// put other surfaces under most of its directions (a mirrored +y face: 54 of 64).
/// The bar, 60 of 64, leaves room for a direction that grazes a silhouette or the
/// floor, where the 256² face's texel holds another depth: measured 63 of 64 on
/// lavapipe, the one off by 1.05% on the floor seen at a grazing angle.
#[test]
fn a_point_lights_cube_holds_what_the_ray_tracer_sees() {
    use shadowlab::truth::light_frustum::{cube_face_of, cube_faces};
    use shadowlab::truth::raycast::Bvh;
    use shadowlab::truth::scene::Scene;

    let gpu = common::gpu();
    let scene = Scene::demo(Default::default());
    let light = Vec3::new(0.2, 1.4, 0.3);
    let (near, far) = (0.05, 30.0);
    let faces = cube_faces(light, near, far);
    let size = 256;
    let map = MapTexture::depth(&gpu, "test cube", Shape::Cube, size);
    let views = LightViews::new(&gpu, "test cube views");
    views.write(&gpu, &faces.map(|m| LightView::new(m, near, far)));
    let pipeline = views.pipeline(&gpu, "test cube depth", &gpu.shader(SHADER), "vs_depth", None);
    let scene_gpu = shadowlab::gpu::SceneGpu::new(&gpu, &scene);
    let target = Target::colour_only(&gpu, 1, 1).expect("a 1×1 target");
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    let label = |_| tr("cube face", "грань куба");
    let out = shadowlab::gpu::Out::Target(&target);
    render_layers(&mut encoder, &map, 6, &views, &pipeline, label, out, |pass, _| scene_gpu.draw_all(pass));
    gpu.queue.submit([encoder.finish()]);

    // 64 directions, every face's share, seeded.
    let mut seed = 11u64;
    let mut next = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((seed >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
    };
    let dirs: Vec<Vec3> = std::iter::repeat_with(|| Vec3::new(next(), next(), next()))
        .filter(|d| d.length() > 0.2)
        .map(Vec3::normalize)
        .take(64)
        .collect();
    let depths = sample_cube(&gpu, &map, &dirs);

    let bvh = Bvh::new(scene.meshes.iter().flat_map(|m| m.triangles()).collect());
    let along_axis = |z: f32| near * far / (far - z * (far - near)); // depth → distance on the axis
    let mut agree = 0;
    let mut faces_hit = [0; 6];
    for (dir, depth) in dirs.iter().zip(&depths) {
        let face = cube_face_of(*dir);
        let axis = dir.abs().max_element();
        let expected = match bvh.closest_hit(light, *dir, 1e-4, far * 2.0) {
            Some(hit) if hit.t * axis < far => Some(hit.t * axis),
            _ => None,
        };
        let ok = match expected {
            Some(d) => (along_axis(*depth) - d).abs() <= 0.01 * d,
            None => *depth >= 1.0,
        };
        if ok {
            agree += 1;
            faces_hit[face] += 1;
        } else {
            eprintln!("{dir}: face {face}, cube {:.4}, truth {expected:?}", along_axis(*depth));
        }
    }
    assert!(agree >= 60, "{agree} of 64 directions agree with the ray tracer");
    assert!(faces_hit.iter().all(|&n| n > 0), "every face checked: {faces_hit:?}");
    // Not a cube cleared and never drawn: most directions hit the room's surfaces.
    assert!(depths.iter().filter(|d| **d < 1.0).count() > 16, "{depths:?}");
}

/// The cube's depth along each direction, sampled in a fragment shader.
fn sample_cube(gpu: &shadowlab::gpu::Gpu, map: &MapTexture, dirs: &[Vec3]) -> Vec<f32> {
    let n = dirs.len() as u32;
    let module = gpu.shader(SAMPLE);
    let mut bytes = vec![0f32; 64 * 4];
    for (k, d) in dirs.iter().enumerate() {
        bytes[4 * k..4 * k + 3].copy_from_slice(&d.to_array());
    }
    let uniforms = gpu.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("directions"),
        contents: bytemuck::cast_slice(&bytes),
        usage: wgpu::BufferUsages::UNIFORM,
    });
    let layout = gpu.device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("cube sample"),
        entries: &[
            shadowlab::gpu::uniform_entry(0),
            shadowlab::gpu::texture_entry(
                1,
                wgpu::TextureSampleType::Depth,
                wgpu::TextureViewDimension::Cube,
            ),
            wgpu::BindGroupLayoutEntry {
                binding: 2,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::NonFiltering),
                count: None,
            },
        ],
    });
    let sampler = gpu.device.create_sampler(&Default::default());
    let bind_group = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("cube sample"),
        layout: &layout,
        entries: &[
            wgpu::BindGroupEntry { binding: 0, resource: uniforms.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(&map.sampled) },
            wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::Sampler(&sampler) },
        ],
    });
    let pipeline_layout = gpu.pipeline_layout("cube sample", &layout);
    let pipeline = gpu.device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("cube sample"),
        layout: Some(&pipeline_layout),
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs_full"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs_sample"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::TextureFormat::R32Float.into())],
        }),
        primitive: Default::default(),
        depth_stencil: None,
        multisample: Default::default(),
        multiview_mask: None,
        cache: None,
    });
    let out = gpu.texture_2d(
        "cube samples",
        (n, 1),
        wgpu::TextureFormat::R32Float,
        wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
    );
    let view = out.create_view(&Default::default());
    let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("cube samples read-back"),
        size: 256,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("cube sample"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })],
            ..Default::default()
        });
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind_group, &[]);
        pass.draw(0..3, 0..1);
    }
    encoder.copy_texture_to_buffer(
        out.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(256),
                rows_per_image: Some(1),
            },
        },
        wgpu::Extent3d { width: n, height: 1, depth_or_array_layers: 1 },
    );
    gpu.queue.submit([encoder.finish()]);
    buffer.slice(..).map_async(wgpu::MapMode::Read, |r| r.expect("mapped"));
    gpu.device.poll(wgpu::PollType::wait_indefinitely()).expect("the copy");
    let bytes = buffer.slice(..).get_mapped_range().expect("mapped").to_vec();
    bytemuck::cast_slice::<u8, f32>(&bytes)[..n as usize].to_vec()
}
