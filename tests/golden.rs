//! Golden images: every lesson's default state (640×360, inset and overlays as by
//! default) compared with `tests/golden/<id>.png`. A missing reference fails; it is
//! never written by the test. To accept a deliberate change, render the new image
//! with `cargo run -- render --lesson <id> --size 640x360 --out tests/golden/<id>.png`,
//! look at it, and commit it.
//!
//! Metric: per pixel, the largest channel difference in [0, 1]. Pass when the mean
//! is ≤ 0.02 (the bound wgpu's own examples use with FLIP) and at most 1% of pixels
//! differ by more than 0.25 (a few edge pixels may flip between drivers).

mod common;

use common::{gpu, out_dir};
use shadowlab::gpu::{read_texture_rgba8, Target};
use shadowlab::{Stage, LESSONS};
use std::path::PathBuf;

const W: u32 = 640;
const H: u32 = 360;

#[test]
fn default_states_match_their_golden_images() {
    let gpu = gpu();
    let target = Target::new(&gpu, W, H).unwrap();
    let mut failures = Vec::new();
    for desc in LESSONS {
        let mut stage = Stage::new(&gpu, desc);
        stage.render(&gpu, &target);
        let actual = read_texture_rgba8(&gpu, &target.color).unwrap();
        let golden_path =
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("tests/golden/{}.png", desc.id));
        let Ok(golden) = image::open(&golden_path) else {
            failures.push(format!("{}: no reference at {}", desc.id, golden_path.display()));
            continue;
        };
        let golden = golden.to_rgba8();
        if golden.dimensions() != (W, H) {
            failures.push(format!("{}: reference is {:?}, expected {W}x{H}", desc.id, golden.dimensions()));
            continue;
        }
        let diffs: Vec<f32> = actual
            .chunks_exact(4)
            .zip(golden.as_raw().chunks_exact(4))
            .map(|(a, g)| (0..3).map(|k| (a[k] as f32 - g[k] as f32).abs() / 255.0).fold(0.0, f32::max))
            .collect();
        let mean = diffs.iter().sum::<f32>() / diffs.len() as f32;
        let large = diffs.iter().filter(|d| **d > 0.25).count() as f32 / diffs.len() as f32;
        eprintln!("{}: mean difference {mean:.4}, {:.3}% pixels over 0.25", desc.id, large * 100.0);
        if mean > 0.02 || large > 0.01 {
            let dir = out_dir();
            image::save_buffer(
                dir.join(format!("golden-{}.actual.png", desc.id)),
                &actual,
                W,
                H,
                image::ColorType::Rgba8,
            )
            .unwrap();
            let diff: Vec<u8> = diffs
                .iter()
                .flat_map(|d| [(d * 4.0).min(1.0).mul_add(255.0, 0.0) as u8, 0, 0, 255])
                .collect();
            image::save_buffer(
                dir.join(format!("golden-{}.diff.png", desc.id)),
                &diff,
                W,
                H,
                image::ColorType::Rgba8,
            )
            .unwrap();
            failures.push(format!(
                "{}: mean {mean:.4}, {:.2}% large; see tests/out/golden-{}.*.png",
                desc.id,
                large * 100.0,
                desc.id
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
