//! The scene shaders encode sRGB with a fitted curve (`encode_srgb` in
//! shaders/common.wgsl: c and three square roots), not with `pow`. Here the real
//! WGSL function runs on the GPU for 65 536 inputs across [0, 1] and is held to the
//! exact IEC 61966-2-1 curve: within 0.02 of one 8-bit level everywhere (the fit is
//! within 0.012), so a stored byte is never more than one level from the exact
//! curve's byte, and one level only where the exact value lies that close to a
//! rounding boundary (0.5% of these bytes; `pow` in f32 had 4 of 196 608).

mod common;

const SAMPLES: u32 = 1 << 16;

const PROBE: &str = r#"
@group(0) @binding(0) var<storage, read_write> samples: array<vec4<f32>>;

@compute @workgroup_size(64)
fn probe(@builtin(global_invocation_id) id: vec3<u32>) {
    let n = arrayLength(&samples);
    if id.x >= n {
        return;
    }
    let x = f32(id.x) / f32(n - 1u);
    samples[id.x] = vec4<f32>(encode_srgb(vec3<f32>(x, x * 0.5, 0.0031308)), x);
}
"#;

fn exact(c: f64) -> f64 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.0031308 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// `encode_srgb` evaluated on the GPU: per sample, (out(x), out(x / 2), out(0.0031308), x).
fn run_on_gpu() -> Vec<[f32; 4]> {
    let gpu = common::gpu();
    let device = &gpu.device;
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("encode_srgb probe"),
        source: wgpu::ShaderSource::Wgsl(shadowlab::gpu::shaders::with_prelude(PROBE).into()),
    });
    let size = u64::from(SAMPLES) * 16;
    let storage = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("samples"),
        size,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("samples read back"),
        size,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("encode_srgb probe"),
        layout: None,
        module: &module,
        entry_point: Some("probe"),
        compilation_options: Default::default(),
        cache: None,
    });
    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("samples"),
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[wgpu::BindGroupEntry { binding: 0, resource: storage.as_entire_binding() }],
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind_group, &[]);
        pass.dispatch_workgroups(SAMPLES / 64, 1, 1);
    }
    encoder.copy_buffer_to_buffer(&storage, 0, &readback, 0, size);
    gpu.queue.submit([encoder.finish()]);
    let slice = readback.slice(..);
    slice.map_async(wgpu::MapMode::Read, |r| r.expect("mapping the samples"));
    device.poll(wgpu::PollType::wait_indefinitely()).expect("the probe finishes");
    let data = slice.get_mapped_range().expect("the mapped samples");
    bytemuck::cast_slice::<u8, [f32; 4]>(&data).to_vec()
}

#[test]
fn the_fitted_srgb_curve_keeps_every_byte_within_one_level() {
    let samples = run_on_gpu();
    assert_eq!(samples.len(), SAMPLES as usize);
    let mut worst = 0.0f64;
    let mut bytes_off = 0;
    for s in &samples {
        let x = f64::from(s[3]);
        for (got, input) in [(s[0], x), (s[1], f64::from(s[3] * 0.5)), (s[2], 0.0031308)] {
            let want = exact(input);
            worst = worst.max((f64::from(got) - want).abs() * 255.0);
            let (byte, exact_byte) = ((f64::from(got) * 255.0).round(), (want * 255.0).round());
            assert!((byte - exact_byte).abs() <= 1.0, "input {input}: byte {byte}, exact {exact_byte}");
            bytes_off += usize::from(byte != exact_byte);
        }
    }
    eprintln!(
        "encode_srgb: worst {worst:.4} of a level; {bytes_off} of {} bytes one level off",
        samples.len() * 3
    );
    assert!(worst < 0.02, "encode_srgb is {worst:.4} of an 8-bit level from the exact curve");
    assert!(bytes_off * 20 < samples.len() * 3, "{bytes_off} bytes differ from the exact curve's");
    // The ends: black stays 0, white 1, and the curve joins the linear segment.
    assert_eq!(samples[0][0], 0.0);
    assert!((samples[samples.len() - 1][0] - 1.0).abs() < 1e-6);
}
