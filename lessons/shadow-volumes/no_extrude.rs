//! The WebGL2 wasm's stand-in for `extrude.rs`: WebGL2 has no compute shaders, so
//! that build leaves the GPU path's code and shader out (their bytes count against
//! the page's budget) and extrudes on the CPU. No value of [`GpuVolumes`] exists
//! here: [`GpuVolumes::new`] says so, and the methods are never reached.

use super::Counts;
use crate::gpu::Gpu;
use crate::truth::silhouette::Adjacency;
use glam::{Mat4, Vec3};

pub enum GpuVolumes {}

impl GpuVolumes {
    pub fn new(_gpu: &Gpu, _silhouette: impl FnOnce() -> wgpu::RenderPipeline) -> Option<Self> {
        None
    }

    pub fn set_meshes(&mut self, _gpu: &Gpu, _adjacencies: &[Adjacency]) {
        match *self {}
    }

    pub fn update(&mut self, _: &Gpu, _: Vec3, _: f32, _: bool, _: Mat4, _: bool) {
        match *self {}
    }

    pub fn holds_scene(&self) -> bool {
        match *self {}
    }

    pub fn poll(&mut self) -> bool {
        match *self {}
    }

    pub fn counts(&self) -> Counts {
        match *self {}
    }

    pub fn memory_bytes(&self) -> u64 {
        match *self {}
    }

    pub fn draw_volumes(&self, _pass: &mut wgpu::RenderPass<'_>, _caps: bool) {
        match *self {}
    }

    pub fn draw_sides(&self, _pass: &mut wgpu::RenderPass<'_>) {
        match *self {}
    }

    pub fn draw_lines(&self, _pass: &mut wgpu::RenderPass<'_>) {
        match *self {}
    }
}
