//! Shared by the GPU tests: one headless device (lavapipe in CI), states from
//! key=value pairs, and artefacts written under tests/out/ for a person to open.

#![allow(dead_code)]

pub mod screen;

use shadowlab::course::lesson::State;
use shadowlab::course::lessons::find;
use shadowlab::course::measure::{heatmap, Measurement};
use shadowlab::gpu::Gpu;
use std::path::PathBuf;

pub fn gpu() -> Gpu {
    pollster::block_on(Gpu::headless())
        .unwrap_or_else(|e| panic!("these tests render on a GPU adapter (lavapipe in CI): {e}"))
}

pub fn state(gpu: &Gpu, lesson: &str, pairs: &[(&str, &str)]) -> State {
    let mut state = State::new(find(lesson).expect("a registry lesson"), gpu.max_texture_size());
    state.apply_all(pairs.iter().copied()).expect("valid test settings");
    state
}

pub fn out_dir() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/out");
    std::fs::create_dir_all(&dir).expect("tests/out");
    dir
}

/// Save the image, the mask and the error heatmap of a measurement as PNGs.
pub fn save(name: &str, m: &Measurement) {
    let dir = out_dir();
    let (w, h) = (m.width, m.height);
    image::save_buffer(dir.join(format!("{name}.png")), &m.color, w, h, image::ColorType::Rgba8).unwrap();
    let mask: Vec<u8> = m.mask.chunks_exact(4).flat_map(|p| [p[0], p[0], p[0], p[3].max(40)]).collect();
    image::save_buffer(dir.join(format!("{name}.mask.png")), &mask, w, h, image::ColorType::Rgba8).unwrap();
    image::save_buffer(
        dir.join(format!("{name}.errors.png")),
        &heatmap(&m.verdicts, &m.mask),
        w,
        h,
        image::ColorType::Rgba8,
    )
    .unwrap();
}
