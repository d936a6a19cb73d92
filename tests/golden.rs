//! Golden images: every lesson's default state (640×360, inset and overlays as by
//! default) compared with `tests/golden/<id>.png`. A missing reference fails; it is
//! never written by the test. To accept a deliberate change, render the new image
//! with `cargo run -- render --lesson <id> --size 640x360 --out tests/golden/<id>.png`,
//! look at it, and commit it.
//!
//! Metric: per pixel, the largest channel difference in [0, 1]. Pass when the mean
//! is ≤ 0.02 (the bound wgpu's own examples use with FLIP) and at most 1% of pixels
//! differ by more than 0.25 (a few edge pixels may flip between drivers). The
//! landing page's thumbnails are held to the same tolerance.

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
        let golden = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("tests/golden/{}.png", desc.id));
        failures.extend(compare(&format!("golden-{}", desc.id), &actual, (W, H), &golden).err());
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The app's view renders into a colour-only target (no mask; see
/// `Target::colour_only`): every scene pipeline then uses its one-target variant and
/// the passes that only feed the mask are skipped. What the student sees must not
/// change by a single byte: the same device, the same fragment shaders.
#[test]
fn the_view_without_a_mask_draws_the_same_image() {
    let gpu = gpu();
    let (both, colour_only) = (Target::new(&gpu, W, H).unwrap(), Target::colour_only(&gpu, W, H).unwrap());
    assert!(both.mask().is_ok());
    assert_eq!(colour_only.mask().err(), Some(shadowlab::gpu::TargetError::NoMask));
    for desc in LESSONS {
        let image = |target: &Target| {
            let mut stage = Stage::new(&gpu, desc);
            stage.render(&gpu, target);
            read_texture_rgba8(&gpu, &target.color).unwrap()
        };
        let (a, b) = (image(&both), image(&colour_only));
        let differing = a.chunks_exact(4).zip(b.chunks_exact(4)).filter(|(p, q)| p != q).count();
        assert_eq!(differing, 0, "{}: {differing} pixels differ without the mask", desc.id);
    }
}

/// `SceneGpu` keeps the meshes in the scene's order but lays their indices out with
/// the occluders first and the receiver last (front to back where it matters, see
/// `SceneGpu::new`): the ranges still cover every index once.
#[test]
fn the_receiver_is_drawn_last() {
    let gpu = gpu();
    let scene = shadowlab::truth::scene::Scene::demo(shadowlab::truth::scene::ReceiverDesc::default());
    let scene_gpu = shadowlab::gpu::SceneGpu::new(&gpu, &scene);
    let names: Vec<_> = scene_gpu.meshes.iter().map(|m| m.name).collect();
    assert_eq!(names, scene.meshes.iter().map(|m| m.name).collect::<Vec<_>>());
    let mut ranges: Vec<_> = scene_gpu.meshes.iter().map(|m| (m.indices.clone(), m.role)).collect();
    ranges.sort_by_key(|(r, _)| r.start);
    assert_eq!(
        ranges.last().map(|(r, role)| (r.end, *role)),
        Some((scene_gpu.index_count, shadowlab::truth::scene::Role::Receiver))
    );
    assert!(ranges.windows(2).all(|w| w[0].0.end == w[1].0.start) && ranges[0].0.start == 0);
    for (mesh, range) in scene.meshes.iter().zip(&scene_gpu.meshes) {
        assert_eq!(range.indices.len(), mesh.indices.len(), "{}", mesh.name);
    }
}

/// The landing page's thumbnails (`lessons/<id>/thumbnail.png`, written by
/// `shadowlab thumbnails --out lessons`) are what the renderer draws for each card's
/// state, with the same tolerance; a lesson without one fails.
#[test]
fn thumbnails_match_what_the_renderer_draws() {
    let gpu = gpu();
    let mut failures = Vec::new();
    for desc in LESSONS {
        let actual = shadowlab::edges::cli::render_thumbnail(&gpu, desc).unwrap();
        let path =
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("lessons/{}/thumbnail.png", desc.id));
        let bytes = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
        assert!(bytes <= 40_000, "{}: the thumbnail has {bytes} bytes; at most 40 000", desc.id);
        failures.extend(
            compare(
                &format!("thumbnail-{}", desc.id),
                &actual,
                shadowlab::course::lesson::THUMBNAIL_SIZE,
                &path,
            )
            .err(),
        );
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The decks' print-view stills (`lessons/deck/stills/slide-NN.png`, written by
/// `shadowlab stills --out lessons/deck/stills`) are what the renderer draws for
/// each live slide with all its steps shown, with the same tolerance.
#[test]
fn deck_stills_match_what_the_renderer_draws() {
    let gpu = gpu();
    let deck = shadowlab::edges::deck::deck(shadowlab::i18n::Lang::Ru).unwrap();
    let mut failures = Vec::new();
    let mut live = 0;
    for (i, slide) in deck.slides.iter().enumerate() {
        let Some(block) = &slide.live else { continue };
        live += 1;
        let actual = shadowlab::edges::cli::render_still(&gpu, block).unwrap();
        let name = shadowlab::edges::deck::still_name(i + 1);
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("lessons/deck/stills").join(&name);
        failures.extend(
            compare(&format!("still-{name}"), &actual, shadowlab::edges::deck::STILL_SIZE, &path).err(),
        );
    }
    assert!(live >= 6, "{live} live slides");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// `actual` (RGBA8, `size`) against the PNG at `reference`; on a failure the
/// actual image and a difference map are written to tests/out/<name>.*.png.
fn compare(name: &str, actual: &[u8], size: (u32, u32), reference: &std::path::Path) -> Result<(), String> {
    let (w, h) = size;
    let Ok(golden) = image::open(reference) else {
        return Err(format!("{name}: no reference at {}", reference.display()));
    };
    let golden = golden.to_rgba8();
    if golden.dimensions() != size {
        return Err(format!("{name}: reference is {:?}, expected {w}x{h}", golden.dimensions()));
    }
    let diffs: Vec<f32> = actual
        .chunks_exact(4)
        .zip(golden.as_raw().chunks_exact(4))
        .map(|(a, g)| (0..3).map(|k| (a[k] as f32 - g[k] as f32).abs() / 255.0).fold(0.0, f32::max))
        .collect();
    let mean = diffs.iter().sum::<f32>() / diffs.len() as f32;
    let large = diffs.iter().filter(|d| **d > 0.25).count() as f32 / diffs.len() as f32;
    eprintln!("{name}: mean difference {mean:.4}, {:.3}% pixels over 0.25", large * 100.0);
    if mean <= 0.02 && large <= 0.01 {
        return Ok(());
    }
    let dir = out_dir();
    image::save_buffer(dir.join(format!("{name}.actual.png")), actual, w, h, image::ColorType::Rgba8)
        .unwrap();
    let diff: Vec<u8> =
        diffs.iter().flat_map(|d| [(d * 4.0).min(1.0).mul_add(255.0, 0.0) as u8, 0, 0, 255]).collect();
    image::save_buffer(dir.join(format!("{name}.diff.png")), &diff, w, h, image::ColorType::Rgba8).unwrap();
    Err(format!("{name}: mean {mean:.4}, {:.2}% large; see tests/out/{name}.*.png", large * 100.0))
}
