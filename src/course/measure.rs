//! Render a state headless and compare its mask with the ray-traced truth: the one
//! code path behind the tests' thresholds, `shadowlab render` checks and the
//! overview's error figures.

use crate::course::lesson::State;
use crate::course::stage::Stage;
use crate::gpu::{read_texture_rgba8, Gpu, GpuError, Target};
pub use crate::truth::reference::heatmap;
use crate::truth::reference::{MaskStats, Truth, TruthMesh, Verdict};
use crate::truth::scene::Role;

pub struct Measurement {
    pub width: u32,
    pub height: u32,
    /// sRGB RGBA8, what the viewport shows.
    pub color: Vec<u8>,
    /// RGBA8: R = visibility, A = covered.
    pub mask: Vec<u8>,
    pub truth: Truth,
    pub stats: MaskStats,
    pub verdicts: Vec<Verdict>,
}

/// Render `state` at `width × height`, read back, ray-trace the same view, compare
/// (on the pixels whose true surface has role `only`, or all).
pub fn measure(
    gpu: &Gpu,
    state: State,
    width: u32,
    height: u32,
    only: Option<Role>,
) -> Result<Measurement, GpuError> {
    measure_stage(gpu, Stage::with_state(gpu, state), width, height, only)
}

/// [`measure`] for a stage already built (one drawing with an edited shader).
pub fn measure_stage(
    gpu: &Gpu,
    mut stage: Stage,
    width: u32,
    height: u32,
    only: Option<Role>,
) -> Result<Measurement, GpuError> {
    let target = Target::new(gpu, width, height)?;
    stage.render(gpu, &target);
    let color = read_texture_rgba8(gpu, &target.color)?;
    let mask = read_texture_rgba8(gpu, target.mask()?)?;
    let clip = stage.state.clip_from_world(width, height);
    let light = stage.state.common.light;
    let truth = Truth::compute(&TruthMesh::from_scene(stage.scene(gpu)), clip, light, width, height);
    let (stats, verdicts) = MaskStats::compare(&mask, &truth, only);
    Ok(Measurement { width, height, color, mask, truth, stats, verdicts })
}
