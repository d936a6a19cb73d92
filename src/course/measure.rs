//! Render a state headless and compare its mask with the ray-traced truth: the one
//! code path behind the tests' thresholds, `shadowlab render` checks and the
//! overview's error figures.

use crate::course::lesson::State;
use crate::course::stage::Stage;
use crate::gpu::{read_texture_rgba8, Gpu, GpuError, Target};
use crate::truth::area::{AreaLight, SampledLight};
pub use crate::truth::reference::heatmap;
use crate::truth::reference::{MaskStats, SoftStats, Tracer, Truth, TruthMesh, Verdict};
use crate::truth::scene::{Role, Scene};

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
    let state = stage.state.clone();
    let truth = Truth::trace(state.tracer(stage.scene(gpu), width, height));
    let (stats, verdicts) = MaskStats::compare(&mask, &truth, only);
    Ok(Measurement { width, height, color, mask, truth, stats, verdicts })
}

/// A soft mask measured against an area light: the visible share of the light at
/// every pixel (`truth::area`), traced with `samples` light samples.
pub struct SoftMeasurement {
    pub width: u32,
    pub height: u32,
    pub color: Vec<u8>,
    pub mask: Vec<u8>,
    pub truth: Truth,
    pub stats: SoftStats,
}

/// Render `state`, read back, trace the same view under the area light `light`
/// gives for the state and its scene, compare on the pixels of role `only` (or all).
pub fn measure_soft(
    gpu: &Gpu,
    state: State,
    (width, height): (u32, u32),
    light: fn(&State, &Scene) -> AreaLight,
    samples: u32,
    only: Option<Role>,
) -> Result<SoftMeasurement, GpuError> {
    let mut stage = Stage::with_state(gpu, state);
    let target = Target::new(gpu, width, height)?;
    stage.render(gpu, &target);
    let color = read_texture_rgba8(gpu, &target.color)?;
    let mask = read_texture_rgba8(gpu, target.mask()?)?;
    let clip = stage.state.clip_from_world(width, height);
    let state = stage.state.clone();
    let scene = stage.scene(gpu);
    let area = light(&state, scene);
    let light = SampledLight::new(area, samples);
    let truth = Truth::trace(Tracer::new(&TruthMesh::from_scene(scene), clip, light, width, height));
    let stats = SoftStats::compare(&mask, &truth, only);
    Ok(SoftMeasurement { width, height, color, mask, truth, stats })
}
