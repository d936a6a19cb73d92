//! The shared shadow-map module on a real device: every shape's layers are
//! separate images, and each light pass lands in the layer it was given, with the
//! light view it bound. A depth written by view k into layer k is read back from
//! layer k and from no other; a cube's six faces included (what a point light's
//! map needs), and an array's layers (the cascades').

mod common;

use glam::{Mat4, Vec3};
use shadowlab::gpu::shaders::Shader;
use shadowlab::gpu::shadow_map::{light_pass, LightTarget, LightView, LightViews, MapTexture, Shape};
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
        for (k, layer) in map.layers.iter().enumerate() {
            let mut pass = light_pass(
                &mut encoder,
                LightTarget::depth(layer),
                tr("test layer", "тестовый слой"),
                shadowlab::gpu::Out::Target(&target),
            );
            pass.set_pipeline(&pipeline);
            views.bind(&mut pass, k);
            pass.set_vertex_buffer(0, vertices.slice(..));
            pass.draw(0..3, 0..1);
        }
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
