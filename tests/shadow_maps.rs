//! The shadow-maps lesson against the ray-traced truth, on lavapipe, at 640×360 in
//! the default view. The thresholds come from measurements on lavapipe (in
//! comments); each test also saves image, mask and error heatmap under tests/out/
//! (red: false shadow, blue: missed shadow).

mod common;

use common::{gpu, save, state};
use shadowlab::course::measure::{measure, Measurement};

const W: u32 = 640;
const H: u32 = 360;

fn run(name: &str, pairs: &[(&str, &str)]) -> Measurement {
    let gpu = gpu();
    let mut pairs = pairs.to_vec();
    pairs.push(("inset", "0"));
    let m = measure(&gpu, state(&gpu, "shadow-maps", &pairs), W, H, None).unwrap();
    save(&format!("shadow-maps-{name}"), &m);
    eprintln!("{name}: agreement {:.4} {:?}", m.stats.agreement(), m.stats);
    assert!(
        m.stats.covered > (W * H / 4) as usize,
        "{name}: the scene must cover the view, not a black canvas"
    );
    m
}

fn disagreement(m: &Measurement) -> f64 {
    1.0 - m.stats.agreement()
}

/// Partly lit pixels: the filtered edges.
fn soft_pixels(m: &Measurement) -> usize {
    m.mask.chunks_exact(4).filter(|p| p[3] > 0 && p[0] > 8 && p[0] < 247).count()
}

/// A 2048² map agrees with the truth on ≥ 99% of covered pixels (the bar for a map that fine;
/// measured 99.95%: what is left are edge pixels where the 2×2 filter is split).
/// At 64² the stairs are real: measured 98.8%, 24× the disagreement; we ask for 5×.
#[test]
fn resolution_matters() {
    let fine = run("res2048", &[("res", "2048")]);
    let coarse = run("res64", &[("res", "64")]);
    assert!(fine.stats.agreement() >= 0.99, "2048²: {:.4}", fine.stats.agreement());
    assert!(
        disagreement(&coarse) >= 5.0 * disagreement(&fine),
        "64² {:.4} vs 2048² {:.4}",
        coarse.stats.agreement(),
        fine.stats.agreement()
    );
    // Both kinds of error at the stairs: shadow spilling out and lit notches in.
    assert!(coarse.stats.false_shadow > 100 && coarse.stats.missed_shadow > 100);
}

/// The default state is good too (measured 99.91% at 1024²).
#[test]
fn default_state_agrees() {
    let m = run("default", &[]);
    assert!(m.stats.agreement() >= 0.99, "{:.4}", m.stats.agreement());
}

/// Zero bias: lit surfaces shadow themselves. Measured: 46% of covered pixels are
/// false shadow (vs 0.04% at the default bias); we ask for 20%.
#[test]
fn zero_bias_gives_acne() {
    let m = run("acne", &[("bias", "0"), ("slope", "0")]);
    let share = m.stats.false_shadow as f64 / m.stats.covered as f64;
    assert!(share > 0.20, "false shadow share {share:.4}");
}

/// A large constant bias detaches shadows from their casters (peter-panning): the
/// compared point jumps past thin parts and contact areas. Measured at bias 1.5:
/// 1218 missed-shadow pixels (1.25%) vs 42 at the default; we ask for 10× and 0.5%.
#[test]
fn large_bias_gives_peter_panning() {
    let default = run("default-bias", &[]);
    let m = run("peter-panning", &[("bias", "1.5")]);
    assert!(
        m.stats.missed_shadow >= 10 * default.stats.missed_shadow.max(1),
        "{} vs {}",
        m.stats.missed_shadow,
        default.stats.missed_shadow
    );
    assert!(m.stats.missed_shadow as f64 / m.stats.covered as f64 > 0.005);
}

/// Filtering softens the stairs: at 64², one nearest sample gives hard 0/1 edges,
/// hardware 2×2 comparison gives partial values, PCF 5×5 more of them.
#[test]
fn filtering_softens_edges() {
    let none = run("res64-none", &[("res", "64"), ("filter", "none")]);
    let hw = run("res64-hardware", &[("res", "64"), ("filter", "hardware")]);
    let pcf = run("res64-pcf5", &[("res", "64"), ("filter", "pcf"), ("pcf", "5")]);
    let (n, h, p) = (soft_pixels(&none), soft_pixels(&hw), soft_pixels(&pcf));
    eprintln!("soft pixels: none {n}, hardware {h}, pcf5 {p}");
    assert!(n * 20 < h, "hardware filtering should give soft edges: {n} vs {h}");
    assert!(h < p, "a 5×5 kernel is softer than 2×2: {h} vs {p}");
}

/// The overlays are drawn in the image only: the mask stays the technique's.
#[test]
fn overlays_change_the_image_not_the_mask() {
    let gpu = gpu();
    let plain =
        measure(&gpu, state(&gpu, "shadow-maps", &[("inset", "0"), ("frustum", "0")]), W, H, None).unwrap();
    let overlays =
        measure(&gpu, state(&gpu, "shadow-maps", &[("inset", "1"), ("frustum", "1")]), W, H, None).unwrap();
    save("shadow-maps-overlays", &overlays);
    assert_eq!(plain.mask, overlays.mask);
    // The inset occupies the top-right corner: a third of it must differ.
    let side = (W.min(H) as f32 * 0.3) as u32;
    let (mut differ, mut total) = (0, 0);
    for y in 8..side {
        for x in W - side..W - 8 {
            let i = ((y * W + x) * 4) as usize;
            total += 1;
            differ += (plain.color[i..i + 3] != overlays.color[i..i + 3]) as usize;
        }
    }
    assert!(differ * 3 > total, "inset: {differ} of {total} pixels changed");
}

/// A light inside the scene, a light grazing the receiver and a tilted receiver:
/// nothing breaks, and the technique still mostly agrees where its map reaches.
#[test]
fn awkward_states_render() {
    for (name, pairs) in [
        ("low-light", vec![("light", "6,0.6,2")]),
        ("light-in-the-scene", vec![("light", "0.2,3.6,1.6")]),
        ("tilted", vec![("normal", "0.4,1,0.2"), ("light", "-2,8,1")]),
    ] {
        let m = run(name, &pairs);
        assert!(m.stats.agreement() > 0.9, "{name}: {:.4}", m.stats.agreement());
    }
}

/// The panel's GPU times: on a device with timestamp queries (lavapipe has them),
/// each of the lesson's passes gets a non-zero time under its own label.
#[test]
fn each_pass_is_timed_on_the_gpu() {
    let gpu = gpu();
    if !gpu.device.features().contains(shadowlab::gpu::TIMESTAMP_FEATURE) {
        eprintln!("skipped: {} has no timestamp queries", gpu.adapter_info.name);
        return;
    }
    let target = shadowlab::gpu::Target::new(&gpu, 320, 200).unwrap();
    let mut stage = shadowlab::Stage::with_state(&gpu, state(&gpu, "shadow-maps", &[("frustum", "on")]));
    stage.render(&gpu, &target);
    gpu.device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
    let timer = target.timer.as_ref().expect("a timer where the device has timestamps");
    assert!(timer.poll(), "the frame's timestamps were read back");
    let times = stage.frame_times(&target);
    let passes: Vec<(&str, f64)> = times.gpu.unwrap().iter().map(|(label, ms)| (label.en, *ms)).collect();
    let labels: Vec<&str> = passes.iter().map(|(l, _)| *l).collect();
    assert_eq!(labels, ["shadow map", "inset picture", "camera, map lookup", "overlays"]);
    assert!(passes.iter().all(|&(_, ms)| ms > 0.0 && ms < 10_000.0), "{passes:?}");
    assert!(times.cpu_ms > 0.0);
}
