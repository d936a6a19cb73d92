//! The vertex-shadows lesson against the ray-traced truth, on lavapipe, 640×360,
//! default view, on the receiver (the tessellation knob is the receiver's).
//! The visibility routine itself is tested against brute force in crates/truth/src/visibility.rs.

mod common;

use common::{gpu, save, state};
use shadowlab::course::measure::measure;
use shadowlab::truth::reference::{Truth, TruthMesh};
use shadowlab::truth::scene::{ReceiverDesc, Role, Scene};

const W: u32 = 640;
const H: u32 = 360;

/// Agreement grows with tessellation and the finest grid gets close to the truth.
/// Measured on lavapipe: 4 → 0.9310, 16 → 0.9787, 64 → 0.9942, 256 → 0.9987. The bar
/// for 256 cells is 0.99, not a looser 0.97: at 256 cells a cell is
/// 0.04 units, 1–2 pixels in this view, so the interpolated edge can only be off by
/// about a pixel along the shadow's rim (~1% of the receiver's pixels lie on it),
/// and the measurement leaves 0.13% — the bar keeps room for rasteriser differences
/// while still failing a technique that smears by more than a cell.
#[test]
fn agreement_grows_with_tessellation() {
    let gpu = gpu();
    let mut previous = 0.0;
    for cells in ["4", "16", "64", "256"] {
        let m = measure(
            &gpu,
            state(&gpu, "vertex-shadows", &[("res", cells), ("light2-on", "0"), ("wireframe", "0")]),
            W,
            H,
            Some(Role::Receiver),
        )
        .unwrap();
        save(&format!("vertex-shadows-{cells}"), &m);
        let a = m.stats.agreement();
        eprintln!("{cells} cells: receiver agreement {a:.4} {:?}", m.stats);
        assert!(m.stats.covered > 50_000, "the receiver fills the view");
        assert!(a > previous, "{cells} cells: {a:.4} is not above {previous:.4}");
        previous = a;
    }
    assert!(previous >= 0.99, "256 cells: {previous:.4}");
}

/// Two lights: where the truth says one light is blocked and the other is not, the
/// mask (the lights' average visibility) is one half.
#[test]
fn one_light_of_two_gives_half() {
    let gpu = gpu();
    let s = state(&gpu, "vertex-shadows", &[("res", "256"), ("wireframe", "0")]);
    let (l1, l2) =
        (s.common.light, s.settings::<shadowlab::course::lessons::vertex_shadows::Settings>().light2);
    let m = measure(&gpu, s.clone(), W, H, Some(Role::Receiver)).unwrap();
    save("vertex-shadows-two-lights", &m);
    let scene = Scene::demo(ReceiverDesc {
        plane: s.common.plane(),
        size: 10.0,
        cells: 256,
        ..ReceiverDesc::default()
    });
    let clip = s.clip_from_world(W, H);
    let meshes = TruthMesh::from_scene(&scene);
    let (t1, t2) = (Truth::compute(&meshes, clip, l1, W, H), Truth::compute(&meshes, clip, l2, W, H));
    let (mut half, mut n) = (0usize, 0usize);
    for i in 0..(W * H) as usize {
        let (a, b) = (t1.pixels[i], t2.pixels[i]);
        if a.role == Some(Role::Receiver) && a.lit != b.lit && m.mask[i * 4 + 3] > 0 {
            n += 1;
            // 0.5 in 8 bits is 127 or 128; allow the rounding of interpolation.
            half += (((m.mask[i * 4] as i32) - 128).abs() <= 8) as usize;
        }
    }
    eprintln!("{half} of {n} one-light pixels are half lit");
    assert!(n > 3000, "the two lights' shadows must be in view");
    // Measured 96.3% (17443 of 18119): the rest is the rim of each shadow, smeared by interpolation.
    assert!(half as f64 / n as f64 > 0.9, "{half} of {n}");
}
