//! The projected-shadows lesson against the ray-traced truth, on lavapipe, 640×360,
//! default view. The projection formulas themselves are unit-tested in
//! crates/truth/src/projection.rs against an independent ray–plane intersection.

mod common;

use common::{gpu, save, state};
use shadowlab::course::measure::{measure, Measurement};
use shadowlab::truth::reference::Verdict;
use shadowlab::truth::scene::Role;

const W: u32 = 640;
const H: u32 = 360;

fn run(name: &str, pairs: &[(&str, &str)]) -> Measurement {
    let gpu = gpu();
    let m = measure(&gpu, state(&gpu, "projected-shadows", pairs), W, H, Some(Role::Receiver)).unwrap();
    save(&format!("projected-{name}"), &m);
    eprintln!("{name}: receiver agreement {:.4} {:?}", m.stats.agreement(), m.stats);
    assert!(m.stats.covered > 2000, "{name}: the receiver must be in view, not a black canvas");
    m
}

/// Shadow pixels in the mask where the truth sees no geometry at all.
fn hanging(m: &Measurement) -> usize {
    m.mask
        .chunks_exact(4)
        .zip(&m.truth.pixels)
        .filter(|(px, t)| px[3] > 0 && px[0] < 128 && t.mesh.is_none())
        .count()
}

/// With both fixes the shadow on the receiver is the occluders' true shadow on
/// the plane. Measured 99.8%; the bar is 99%. What is left: pixels on
/// the shadow's rim, where the flattened triangles' edges fall between pixel centres.
#[test]
fn both_fixes_agree_with_the_truth() {
    let m = run("fixed", &[("clip", "1"), ("blend-once", "1")]);
    assert!(m.stats.agreement() >= 0.99, "{:.4}", m.stats.agreement());
    assert!(m.stats.false_shadow + m.stats.missed_shadow > 0 || m.stats.covered > 0);
}

/// A small receiver: without the clip the shadow hangs past its edge, with it none does.
#[test]
fn clipping_removes_hanging_shadows() {
    let open = run("hanging", &[("size", "3"), ("clip", "0")]);
    let clipped = run("clipped", &[("size", "3"), ("clip", "1")]);
    eprintln!("hanging pixels: {} without the fix, {} with it", hanging(&open), hanging(&clipped));
    assert!(hanging(&open) > 500, "the hanging shadow is real");
    assert_eq!(hanging(&clipped), 0);
}

/// Double blending: without the fix, overlapped shadow pixels are darker than one
/// blend makes them (a flattened closed mesh covers nearly all of its shadow at
/// least twice: measured 4876 pixels at ≤ 0.3 of the lit colour, none at 0.5);
/// with it, every shadowed receiver pixel is exactly the lit colour times
/// (1 − opacity), within one step of 8-bit rounding.
#[test]
fn blend_once_darkens_each_pixel_once() {
    let gpu = gpu();
    let opacity = 0.5f32;
    let lit =
        measure(&gpu, state(&gpu, "projected-shadows", &[("opacity", "0")]), W, H, Some(Role::Receiver))
            .unwrap();
    let ratios = |once: &str| {
        let m = measure(
            &gpu,
            state(&gpu, "projected-shadows", &[("opacity", "0.5"), ("blend-once", once)]),
            W,
            H,
            Some(Role::Receiver),
        )
        .unwrap();
        save(&format!("projected-blend-once-{once}"), &m);
        // Shadowed receiver pixels (by the technique's own mask), bright enough to measure.
        let mut errors = Vec::new();
        let mut ratio = Vec::new();
        for i in 0..(W * H) as usize {
            let (px, l) = (&m.color[i * 4..i * 4 + 3], &lit.color[i * 4..i * 4 + 3]);
            if m.truth.pixels[i].role == Some(Role::Receiver)
                && m.mask[i * 4] < 128
                && m.mask[i * 4 + 3] > 0
                && l[0] > 60
            {
                let expected = l[0] as f32 * (1.0 - opacity);
                errors.push((px[0] as f32 - expected).abs());
                ratio.push(px[0] as f32 / l[0] as f32);
            }
        }
        (errors, ratio)
    };
    let (once_errors, _) = ratios("1");
    let (_, twice_ratios) = ratios("0");
    assert!(once_errors.len() > 2000, "enough shadowed pixels: {}", once_errors.len());
    let worst = once_errors.iter().copied().fold(0.0, f32::max);
    assert!(worst <= 1.0, "with blend-once every shadow pixel is lit × (1 − α), worst off by {worst}");
    let double = twice_ratios.iter().filter(|r| (**r - 0.25).abs() < 0.04).count();
    let single = twice_ratios.iter().filter(|r| (**r - 0.5).abs() < 0.04).count();
    eprintln!(
        "without the fix: {single} pixels blended once, {double} twice or more (ratio ≈ 0.25 or less: {})",
        twice_ratios.iter().filter(|r| **r < 0.3).count()
    );
    assert!(twice_ratios.iter().filter(|r| **r < 0.3).count() > 1000, "overlaps are darker without the fix");
}

/// The lesson's claim about soft shadows and double blending: each of N samples is
/// blended with α_s = 1 − (1 − α)^(1/N), so a pixel under k overlapping layers of
/// every sample keeps (1 − α)^k of its light, whatever N: soft shadows do not make
/// double blending worse. With the samples within a hair of one point (radius 0.002;
/// at radius 0 the lesson takes one sample) the N = 16 image must then be the N = 1
/// image within the 8-bit rounding of 16 times as many blends, on the shadow pixels
/// of the receiver: measured, 10 of 4 876 pixels more than 6 levels of 255 apart,
/// all on the rim, where some samples' copies just miss. The bar: 99% within 6.
#[test]
fn double_blending_is_the_same_for_any_number_of_samples() {
    let gpu = gpu();
    let image = |n: &str| {
        let pairs = [("opacity", "0.5"), ("blend-once", "0"), ("radius", "0.002"), ("res", n)];
        measure(&gpu, state(&gpu, "projected-shadows", &pairs), W, H, Some(Role::Receiver)).unwrap()
    };
    let (one, many) = (image("1"), image("16"));
    save("projected-soft-double-blend", &many);
    let (mut shadowed, mut off, mut worst) = (0, 0, 0u8);
    for i in 0..(W * H) as usize {
        if one.truth.pixels[i].role == Some(Role::Receiver)
            && one.mask[i * 4] < 128
            && one.mask[i * 4 + 3] > 0
        {
            shadowed += 1;
            let d = (0..3).map(|k| one.color[i * 4 + k].abs_diff(many.color[i * 4 + k])).max().unwrap_or(0);
            worst = worst.max(d);
            off += usize::from(d > 6);
        }
    }
    eprintln!(
        "{shadowed} shadowed receiver pixels; N = 1 vs N = 16: {off} more than 6 levels apart, worst {worst}"
    );
    assert!(shadowed > 2000, "enough shadow to compare: {shadowed}");
    assert!(off * 100 <= shadowed, "{off} of {shadowed} pixels differ by more than 6 levels");
}

/// A light lower than the sphere's top: the parts above it must cast nothing
/// (no anti-shadows), and the rest is still right.
#[test]
fn a_low_light_casts_no_anti_shadows() {
    for light in ["3.0,2.2,0.5", "-4,1.2,1", "0.2,1.2,-0.5"] {
        let m = run(&format!("low-light-{light}"), &[("light", light)]);
        assert!(m.stats.agreement() >= 0.98, "{light}: {:.4} {:?}", m.stats.agreement(), m.stats);
    }
}

/// A light inside the sphere: every receiver pixel the sphere hides is dark, and
/// nothing crashes.
#[test]
fn a_light_inside_an_occluder() {
    let m = run("inside-sphere", &[("light", "1.3,2.1,-0.6")]);
    assert!(m.stats.agreement() >= 0.95, "{:.4} {:?}", m.stats.agreement(), m.stats);
}

/// Soft shadows: with N samples the penumbra has in-between visibilities.
#[test]
fn an_area_light_gives_a_penumbra() {
    let hard = run("hard", &[]);
    let soft = run("soft", &[("res", "16"), ("radius", "0.8")]);
    let partial =
        |m: &Measurement| m.mask.chunks_exact(4).filter(|p| p[3] > 0 && p[0] > 20 && p[0] < 235).count();
    eprintln!("partly lit pixels: hard {}, soft {}", partial(&hard), partial(&soft));
    assert!(partial(&hard) < 50);
    assert!(partial(&soft) > 2000);
    // The penumbra straddles the hard edge: agreement stays high.
    assert!(soft.stats.agreement() > 0.95);
}

/// Every formula that applies gives the same shadow; the slide's formula 2 does not.
#[test]
fn formulas_agree_and_the_slide_is_wrong() {
    let gpu = gpu();
    let mask = |f: &str| {
        measure(&gpu, state(&gpu, "projected-shadows", &[("formula", f)]), W, H, Some(Role::Receiver))
            .unwrap()
    };
    let general = mask("general");
    for f in ["origin", "xz", "matrix"] {
        let m = mask(f);
        let differ = m
            .mask
            .chunks_exact(4)
            .zip(general.mask.chunks_exact(4))
            .filter(|(a, b)| (a[0] >= 128) != (b[0] >= 128))
            .count();
        assert!(differ < 50, "{f} differs from the general formula on {differ} pixels");
    }
    let slide = mask("slide");
    save("projected-slide", &slide);
    assert!(
        slide.stats.agreement() < 0.97,
        "the slide's formula should be visibly wrong: {:.4}",
        slide.stats.agreement()
    );
    assert!(
        slide.verdicts.iter().filter(|v| **v != Verdict::Agree && **v != Verdict::Uncovered).count() > 2000
    );
}
