//! RGBA8 textures back to the CPU. One [`Readback`] does it in steps, so the
//! browser (which cannot block) polls it over frames; [`read_texture_rgba8`] does
//! the same steps at once, blocking (native only: the CLI and the tests).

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
}

/// Copy an RGBA8 texture to the CPU and wait for it.
#[cfg(not(target_arch = "wasm32"))]
pub fn read_texture_rgba8(gpu: &Gpu, texture: &wgpu::Texture) -> Result<Vec<u8>, GpuError> {
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    let mut readback = Readback::copy(gpu, &mut encoder, texture);
    gpu.queue.submit([encoder.finish()]);
    readback.request();
    gpu.device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| GpuError::Readback(e.to_string()))?;
    readback.try_take().unwrap_or_else(|| Err(GpuError::Readback("the GPU did not finish the copy".into())))
}
