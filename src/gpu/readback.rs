//! RGBA8 textures (and buffers' bytes) back to the CPU. One [`Readback`] does it
//! in steps, so the browser (which cannot block) polls it over frames;
//! [`read_texture_rgba8`] and [`Readback::wait`] do the same steps at once,
//! blocking (native only: the CLI and the tests).

use super::{Gpu, GpuError};
use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::Arc;

const PENDING: u8 = 0;
const MAPPED: u8 = 1;
const FAILED: u8 = 2;

/// A texture's copy on its way to the CPU.
pub struct Readback {
    buffer: wgpu::Buffer,
    status: Arc<AtomicU8>,
    padded_row: u32,
    width: u32,
    height: u32,
    requested: bool,
}

impl Readback {
    /// Record the copy of `texture` (RGBA8) into `encoder`.
    pub fn copy(gpu: &Gpu, encoder: &mut wgpu::CommandEncoder, texture: &wgpu::Texture) -> Self {
        let (width, height) = (texture.width(), texture.height());
        let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let padded_row = (width * 4).div_ceil(align) * align;
        let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("read-back"),
            size: (padded_row * height) as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        encoder.copy_texture_to_buffer(
            texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded_row),
                    rows_per_image: Some(height),
                },
            },
            texture.size(),
        );
        Self { buffer, status: Arc::new(AtomicU8::new(PENDING)), padded_row, width, height, requested: false }
    }

    /// Record the copy of the first bytes of each of `sources` (a multiple of 4
    /// each), one after another, into one buffer: its bytes, concatenated.
    pub fn copy_buffers(
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        sources: &[(&wgpu::Buffer, u64)],
    ) -> Self {
        let size: u64 = sources.iter().map(|(_, bytes)| bytes).sum();
        let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("read-back"),
            size: size.max(4),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut at = 0;
        for (source, bytes) in sources {
            encoder.copy_buffer_to_buffer(source, 0, &buffer, at, *bytes);
            at += bytes;
        }
        // One row of `size` bytes.
        let row = size as u32;
        Self {
            buffer,
            status: Arc::new(AtomicU8::new(PENDING)),
            padded_row: row,
            width: row / 4,
            height: 1,
            requested: false,
        }
    }

    /// Ask for the mapping, once the encoder with the copy has been submitted.
    pub fn request(&mut self) {
        if self.requested {
            return;
        }
        let status = self.status.clone();
        self.buffer.slice(..).map_async(wgpu::MapMode::Read, move |result| {
            status.store(if result.is_ok() { MAPPED } else { FAILED }, Ordering::Release);
        });
        self.requested = true;
    }

    /// The pixels, rows tightly packed: `None` while the GPU is still on it.
    pub fn try_take(&self) -> Option<Result<Vec<u8>, GpuError>> {
        match self.status.load(Ordering::Acquire) {
            PENDING => None,
            MAPPED => Some(self.rows()),
            _ => Some(Err(GpuError::Readback("the GPU refused to map the read-back buffer".into()))),
        }
    }

    fn rows(&self) -> Result<Vec<u8>, GpuError> {
        let data = self.buffer.slice(..).get_mapped_range().map_err(|e| GpuError::Readback(e.to_string()))?;
        let (row, padded) = ((self.width * 4) as usize, self.padded_row as usize);
        let mut out = Vec::with_capacity(row * self.height as usize);
        for r in 0..self.height as usize {
            out.extend_from_slice(&data[r * padded..r * padded + row]);
        }
        Ok(out)
    }

    /// Ask for the mapping (the copy's encoder submitted) and wait for the bytes.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn wait(&mut self, gpu: &Gpu) -> Result<Vec<u8>, GpuError> {
        self.request();
        // On a device shared by threads (the text figures' test measures on several),
        // another thread's poll may be the one running this buffer's callback, a moment
        // after ours returned: poll again until it has run (the GPU itself is done).
        for _ in 0..2_000 {
            gpu.device
                .poll(wgpu::PollType::wait_indefinitely())
                .map_err(|e| GpuError::Readback(e.to_string()))?;
            if let Some(result) = self.try_take() {
                return result;
            }
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
        Err(GpuError::Readback("the GPU did not finish the copy".into()))
    }
}

/// Copy an RGBA8 texture to the CPU and wait for it.
#[cfg(not(target_arch = "wasm32"))]
pub fn read_texture_rgba8(gpu: &Gpu, texture: &wgpu::Texture) -> Result<Vec<u8>, GpuError> {
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    let mut readback = Readback::copy(gpu, &mut encoder, texture);
    gpu.queue.submit([encoder.finish()]);
    readback.wait(gpu)
}
