//! The shadow-volumes lesson against the ray-traced truth, on lavapipe, 640×360.
//! The silhouette and watertightness tests are unit tests in src/truth/silhouette.rs.

mod common;

use common::{gpu, save, state};
use shadowlab::course::measure::{measure, Measurement};

const W: u32 = 640;
const H: u32 = 360;

fn run(name: &str, pairs: &[(&str, &str)]) -> Measurement {
    let gpu = gpu();
    let m = measure(&gpu, state(&gpu, "shadow-volumes", pairs), W, H, None).unwrap();
    save(&format!("shadow-volumes-{name}"), &m);
    eprintln!("{name}: agreement {:.4} {:?}", m.stats.agreement(), m.stats);
    assert!(m.stats.covered > 50_000, "{name}: the scene must be in view, not a black canvas");
    m
}

/// z-fail is right from outside and from inside a volume: ≥ 99.5% of the covered
/// pixels (the course's bar for an exact technique). Measured 99.93% outside, 99.98% inside: what is left
/// are pixels on shadow edges and on the curved objects' terminators, where a
/// triangle's lit/unlit verdict and the rasteriser's pixel centres meet.
#[test]
fn z_fail_agrees_outside_and_inside() {
    let outside = run("zfail-outside", &[("method", "zfail")]);
    let inside = run("zfail-inside", &[("method", "zfail"), ("view", "inside")]);
    assert!(outside.stats.agreement() >= 0.995, "{:.4}", outside.stats.agreement());
    assert!(inside.stats.agreement() >= 0.995, "{:.4}", inside.stats.agreement());
}

/// z-pass agrees as well as z-fail from outside (measured 99.98%), and fails badly
/// from inside: measured 8.4% agreement — the count is off by one everywhere.
#[test]
fn z_pass_breaks_inside_a_volume() {
    let outside = run("zpass-outside", &[("method", "zpass")]);
    let zfail = run("zfail-outside-2", &[("method", "zfail")]);
    let inside = run("zpass-inside", &[("method", "zpass"), ("view", "inside")]);
    assert!(
        (outside.stats.agreement() - zfail.stats.agreement()).abs() < 0.002,
        "z-pass {:.4} vs z-fail {:.4}",
        outside.stats.agreement(),
        zfail.stats.agreement()
    );
    assert!(
        inside.stats.agreement() < 0.7,
        "z-pass inside a volume should be visibly wrong: {:.4}",
        inside.stats.agreement()
    );
}

/// Moving the light, close to an occluder too, keeps z-fail right (measured
/// 99.89%–99.97% for these five lights).
#[test]
fn z_fail_follows_the_light() {
    for light in ["-3,6,2", "0,9,0", "4,2.5,-3", "1.3,3.2,-0.6", "-2.6,1.6,0.9"] {
        let m = run(&format!("zfail-light-{light}"), &[("method", "zfail"), ("light", light)]);
        assert!(m.stats.agreement() >= 0.995, "{light}: {:.4}", m.stats.agreement());
    }
}
