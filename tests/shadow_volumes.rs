//! The shadow-volumes lesson against the ray-traced truth, on lavapipe, 640×360, and
//! its two paths (the GPU's extrusion, the CPU's) against each other.
//! The silhouette and watertightness tests are unit tests in crates/truth/src/silhouette.rs.

mod common;

use common::{gpu, save, state};
use shadowlab::course::lessons::shadow_volumes::ShadowVolumes;
use shadowlab::course::measure::{measure, measure_stage, Measurement};
use shadowlab::gpu::{Gpu, Target};
use shadowlab::truth::model::{samples, Model};
use shadowlab::Stage;
use std::sync::Arc;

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

/// A name, the lesson's settings, and the model in place of the occluders.
type Case<'a> = (&'a str, &'a [(&'a str, &'a str)], Option<&'a Arc<Model>>);

/// One path's frame: its figures, and its measurement against the ray tracer.
fn frame(gpu: &Gpu, mut stage: Stage) -> (Vec<(&'static str, f64)>, Measurement) {
    let target = Target::new(gpu, W, H).unwrap();
    stage.render(gpu, &target);
    let figures = stage.timings();
    (figures, measure_stage(gpu, stage, W, H, None).unwrap())
}

/// The GPU's extrusion (compute shaders, indirect draws) makes the volumes the CPU's
/// does: on the demo scene from outside and from inside, with z-pass, with the bunny
/// and with the open bowl, the two paths' triangle counts are equal, their overdraw
/// within 0.1% (f32 sums in another order), their masks differ in at most 0.05% of
/// the pixels (the volumes' corners are the same f32 arithmetic: measured, none),
/// and "show volumes" draws the same overlay (at most 1% of the pixels differ: the
/// GPU's silhouette lines run along the inset corners, the CPU's along the mesh's
/// own), which is not nothing (at least 2% of the picture). Comparing the two found
/// the CPU path's overlay drawing some caps in place of the later meshes' sides.
#[test]
fn the_gpu_extrudes_the_volumes_the_cpu_does() {
    // Lavapipe can run the compute shaders (the app leaves them to hardware GPUs).
    let mut gpu = gpu();
    assert!(gpu.can_compute, "lavapipe runs compute shaders: the GPU path is what this test is about");
    gpu.compute = true;
    let bunny = samples::get("bunny").unwrap();
    let bowl = samples::get("bowl").unwrap();
    let cases: [Case; 6] = [
        ("outside", &[("method", "zfail")], None),
        ("inside", &[("method", "zfail"), ("view", "inside")], None),
        ("zpass", &[("method", "zpass")], None),
        ("bunny", &[("method", "zfail")], Some(&bunny)),
        ("bowl", &[("method", "zfail")], Some(&bowl)),
        ("overlay", &[("method", "zfail"), ("show-volumes", "1"), ("show-stencil", "1")], None),
    ];
    for (name, pairs, model) in cases {
        let mut st = state(&gpu, "shadow-volumes", pairs);
        st.set_model(model.cloned()).unwrap();
        let on_gpu = Stage::with_state(&gpu, st.clone());
        let on_cpu = Stage::with_lesson(&gpu, st.clone(), Box::new(ShadowVolumes::on_cpu(&gpu)));
        let (gpu_figures, g) = frame(&gpu, on_gpu);
        let (cpu_figures, c) = frame(&gpu, on_cpu);
        save(&format!("shadow-volumes-gpu-{name}"), &g);
        save(&format!("shadow-volumes-cpu-{name}"), &c);
        let figure = |f: &[(&str, f64)], key| f.iter().find(|(k, _)| *k == key).unwrap().1;
        let (gt, ct) = (figure(&gpu_figures, "volume_triangles"), figure(&cpu_figures, "volume_triangles"));
        let (go, co) = (figure(&gpu_figures, "overdraw"), figure(&cpu_figures, "overdraw"));
        eprintln!(
            "{name}: triangles {gt} / {ct}, overdraw {go:.4} / {co:.4}, agreement {:.4} / {:.4}",
            g.stats.agreement(),
            c.stats.agreement()
        );
        assert!(gt > 100.0 && gt == ct, "{name}: {gt} volume triangles on the GPU, {ct} on the CPU");
        assert!(
            co > 0.05 && (go - co).abs() <= 1e-3 * co,
            "{name}: overdraw {go} on the GPU, {co} on the CPU"
        );
        let pixels = (W * H) as usize;
        let differing =
            |a: &[u8], b: &[u8]| a.chunks_exact(4).zip(b.chunks_exact(4)).filter(|(p, q)| p != q).count();
        let masks = differing(&g.mask, &c.mask);
        eprintln!("{name}: {masks} mask pixels differ");
        assert!(masks * 2000 <= pixels, "{name}: the masks differ in {masks} pixels");
        let colours = differing(&g.color, &c.color);
        assert!(colours * 100 <= pixels, "{name}: the pictures differ in {colours} pixels");
        assert!(g.stats.covered > 50_000, "{name}: the scene must be in view, not a black canvas");
        if name == "overlay" {
            let plain =
                measure(&gpu, state(&gpu, "shadow-volumes", &[("method", "zfail")]), W, H, None).unwrap();
            let overlaid = differing(&g.color, &plain.color);
            // Measured 4.9%: the volumes' sides and the shadows' counts in colour.
            assert!(overlaid * 50 > pixels, "the volumes and the stencil map must show: {overlaid} pixels");
        }
    }
}
