use super::Gpu;

/// Copy an RGBA8 texture to the CPU, tightly packed rows. Blocks until the GPU is
/// done, so it is native-only (the browser cannot block).
pub fn read_texture_rgba8(gpu: &Gpu, texture: &wgpu::Texture) -> Vec<u8> {
    let (width, height) = (texture.width(), texture.height());
    let row = width * 4;
    let padded = row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("read-back"),
        size: (padded * height) as u64,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(padded), rows_per_image: Some(height) },
        },
        texture.size(),
    );
    gpu.queue.submit([encoder.finish()]);
    let slice = buffer.slice(..);
    slice.map_async(wgpu::MapMode::Read, |r| r.expect("mapping a read-back buffer"));
    gpu.device.poll(wgpu::PollType::wait_indefinitely()).expect("waiting for the GPU");
    let data = slice.get_mapped_range().expect("mapped range");
    let mut out = Vec::with_capacity((row * height) as usize);
    for r in 0..height as usize {
        out.extend_from_slice(&data[r * padded as usize..r * padded as usize + row as usize]);
    }
    out
}
