//! The light-maps lesson against the ray-traced truth, on lavapipe, 640×360,
//! default view, on the receiver (the only light-mapped surface). The bake's own
//! progressive-vs-one-shot equality is a unit test in lessons/light-maps/bake.rs.

mod common;

use common::{gpu, save, state};
use shadowlab::course::lessons::light_maps::{
    bake::{bake_texel, texel_centre, Bake},
    bake_input,
};
use shadowlab::course::measure::measure;
use shadowlab::truth::raycast::Bvh;
use shadowlab::truth::reference::{light_visible, TruthMesh};
use shadowlab::truth::scene::{ReceiverDesc, Role, Scene};
use shadowlab::truth::visibility::Occlusion;

const W: u32 = 640;
const H: u32 = 360;

/// At every texel centre the bake says what the reference ray caster says. Exact up
/// to float error: the two use different BVHs (occluders + a two-triangle receiver
/// vs every drawn triangle) and offsets, so a texel grazing a silhouette may flip;
/// we allow 0.1% and measured 0 of 65 536.
#[test]
fn bake_matches_the_truth_at_texel_centres() {
    let gpu = gpu();
    let s = state(&gpu, "light-maps", &[("res", "256")]);
    let receiver = ReceiverDesc { plane: s.common.plane(), ..ReceiverDesc::default() };
    let scene = Scene::demo(receiver.clone());
    let input = bake_input(&s, receiver.clone());
    let occlusion = Occlusion::new(&scene);
    let mut bake = Bake::new(input.clone(), &scene);
    bake.step(&occlusion, None);
    let all: Vec<_> = TruthMesh::from_scene(&scene).into_iter().flat_map(|m| m.triangles).collect();
    let bvh = Bvh::new(all);
    let light = s.common.light;
    let viewer = light; // the receiver's lit side
    let n = input.size;
    let mut differ = 0;
    for j in 0..n {
        for i in 0..n {
            let p = texel_centre(&receiver, n, i, j);
            let truth = light_visible(&bvh, p, receiver.plane.normal, viewer, light);
            let baked = bake.texels[(j * n + i) as usize][1] == 255;
            differ += (truth != baked) as usize;
            assert_eq!(
                bake.texels[(j * n + i) as usize],
                bake_texel(&occlusion, &receiver.plane, p, &input.lights)
            );
        }
    }
    eprintln!("{differ} of {} texels differ from the reference", n * n);
    assert!(differ as f64 <= 0.001 * (n * n) as f64);
    assert!(bake.texels.iter().filter(|t| t[1] == 0).count() > 1000, "there is shadow to compare");
}

/// The rendered mask against the per-pixel truth, at several map sizes: agreement
/// grows with texel density. Measured: 8 → 0.9608, 32 → 0.9909, 128 → 0.9978,
/// 1024 → 0.9997. The bar at 1024 is 0.99, above a looser 0.98: at 1024 texels a
/// texel is 0.01 units, under a pixel here, so only the bilinear blend across the
/// shadow's edge (about one pixel wide, ~1% of the receiver's pixels lie on an edge)
/// can disagree; measured 0.03% — the bar leaves room for other rasterisers.
#[test]
fn agreement_grows_with_texel_density() {
    let gpu = gpu();
    let mut previous = 0.0;
    for res in ["8", "32", "128", "1024"] {
        let m =
            measure(&gpu, state(&gpu, "light-maps", &[("res", res)]), W, H, Some(Role::Receiver)).unwrap();
        save(&format!("light-maps-{res}"), &m);
        let a = m.stats.agreement();
        eprintln!("{res} texels: receiver agreement {a:.4} {:?}", m.stats);
        assert!(m.stats.covered > 50_000);
        assert!(a > previous, "{res}: {a:.4} not above {previous:.4}");
        previous = a;
    }
    assert!(previous >= 0.99, "1024 texels: {previous:.4}");
}

/// Static: move the light without re-baking and the receiver still shows the old
/// lighting (it matches the old truth, not the new); after a re-bake, the new.
#[test]
fn the_bake_stays_until_rebaked() {
    let gpu = gpu();
    let (old, new) = ("2.5,7,3", "-3,6,2");
    // The CLI/URL interface: bake at the (default) light, then move it without re-baking.
    let stale = state(&gpu, "light-maps", &[("res", "512"), ("rebake", "off"), ("moved-light", new)]);
    assert_eq!(stale.common.light, glam::Vec3::new(-3.0, 6.0, 2.0));
    assert_eq!(
        stale.settings::<shadowlab::course::lessons::light_maps::Settings>().baked_light,
        glam::Vec3::new(2.5, 7.0, 3.0)
    );
    // The same state said as data: where it was baked, where the light is.
    let same =
        state(&gpu, "light-maps", &[("res", "512"), ("rebake", "0"), ("baked-light", old), ("light", new)]);
    assert_eq!(same, stale);
    let m = measure(&gpu, stale.clone(), W, H, Some(Role::Receiver)).unwrap();
    save("light-maps-stale", &m);
    // The same image ray-traced for the old light: the stale bake matches that one.
    let old_light = measure(
        &gpu,
        state(&gpu, "light-maps", &[("res", "512"), ("light", old)]),
        W,
        H,
        Some(Role::Receiver),
    )
    .unwrap();
    let (stale_vs_new, stale_vs_old) = (m.stats.agreement(), agreement(&m.mask, &old_light.truth));
    eprintln!("stale bake: {stale_vs_new:.4} against the new light, {stale_vs_old:.4} against the old one");
    assert!(stale_vs_old > 0.99 && stale_vs_new < 0.95);

    let mut fresh = stale;
    (fresh.desc().actions[0].apply)(&mut fresh); // "Re-bake now"
    let m = measure(&gpu, fresh, W, H, Some(Role::Receiver)).unwrap();
    save("light-maps-rebaked", &m);
    assert!(m.stats.agreement() > 0.99, "after the re-bake: {:.4}", m.stats.agreement());
}

fn agreement(mask: &[u8], truth: &shadowlab::truth::reference::Truth) -> f64 {
    shadowlab::truth::reference::MaskStats::compare(mask, truth, Some(Role::Receiver)).0.agreement()
}

/// The page's `?bench-moving=N` runs natively too (it blocks until its median is in):
/// it steps the light in a stage of its own, each step a re-bake under the page's
/// budget for a frame after a key press. (In the browser, `site.test.mjs` checks that the
/// page's own light stays put.)
#[test]
fn the_moving_bench_gives_a_median() {
    use shadowlab::ui::bench::{Finish, FrameBench, Motion};
    let gpu = gpu();
    let page = state(&gpu, "light-maps", &[("res", "64")]);
    let format = shadowlab::gpu::COLOR_FORMAT;
    let bench = FrameBench::start(
        &gpu,
        page,
        (64, 36),
        (format, true),
        (4, Motion::MovingLight),
        Finish::Queue,
        || {},
    )
    .expect("a 64×36 bench");
    let ms = bench.result().expect("natively the median is in when start returns");
    assert!(ms.is_finite() && ms > 0.0, "median {ms} ms");
}

/// At every covered atlas texel the bake's cast visibility, where the triangle
/// faces the light, is what the reference ray caster says at the texel's point.
/// Exact up to float error (a ray grazing a silhouette may flip; 0.1% allowed).
#[test]
fn atlas_matches_the_truth_at_its_texels() {
    let gpu = gpu();
    let s = state(&gpu, "light-maps", &[]);
    let receiver = ReceiverDesc { plane: s.common.plane(), ..ReceiverDesc::default() };
    let scene = Scene::demo(receiver.clone());
    let input = bake_input(&s, receiver.clone());
    let mut bake = Bake::new(input, &scene);
    bake.step(&Occlusion::new(&scene), None);
    let all: Vec<_> = TruthMesh::from_scene(&scene).into_iter().flat_map(|m| m.triangles).collect();
    let bvh = Bvh::new(all);
    let light = s.common.light;
    let (mut differ, mut covered, mut shadowed) = (0, 0, 0);
    for (t, source) in bake.atlas.sources.iter().enumerate() {
        let Some(src) = source else { continue };
        covered += 1;
        let viewer = src.point + src.face_normal; // outside, as the camera sees it
        let truth = light_visible(&bvh, src.point, src.face_normal, viewer, light);
        let faces = src.face_normal.dot(light - src.point) > 0.0;
        let baked = faces && bake.atlas_texels[t][1] >= 128;
        shadowed += (faces && bake.atlas_texels[t][1] == 0) as usize;
        differ += (truth != baked) as usize;
    }
    eprintln!("{differ} of {covered} atlas texels differ from the reference; {shadowed} in a cast shadow");
    assert!(differ as f64 <= 0.001 * covered as f64);
    assert!(shadowed > 100, "the occluders shadow each other: {shadowed} texels");
}

/// The occluders are light-mapped as well as the receiver: in the default state
/// and over 30 random light, camera and receiver-tilt states, every state agrees
/// with the truth on at least 99% of its pixels and 98% of the occluders' pixels.
/// Before the atlas the occluders were lit directly: the worst of such states
/// agreed 98.65% overall and 85% on the occluders.
#[test]
fn occluders_agree_with_the_truth_in_random_states() {
    let gpu = gpu();
    let mut seed = 0x5eed_0038u64;
    // xorshift64: uniform in [lo, hi).
    let mut range = |lo: f32, hi: f32| {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        lo + (hi - lo) * ((seed >> 40) as f32 / (1u64 << 24) as f32)
    };
    let mut states = vec![vec![]];
    for _ in 0..30 {
        let light = glam::Vec3::new(range(-5.0, 5.0), range(2.5, 8.0), range(-5.0, 5.0));
        let angle = range(0.0, std::f32::consts::TAU);
        let camera = glam::Vec3::new(angle.cos() * range(6.0, 10.0), range(2.5, 7.0), angle.sin() * 8.0);
        let normal = glam::Vec3::new(range(-0.25, 0.25), 1.0, range(-0.25, 0.25)).normalize();
        let f = |v: glam::Vec3| format!("{},{},{}", v.x, v.y, v.z);
        states.push(vec![("light", f(light)), ("camera", f(camera)), ("normal", f(normal))]);
    }
    let (mut worst_all, mut worst_occluders) = (1.0f64, 1.0f64);
    for (k, pairs) in states.iter().enumerate() {
        let pairs: Vec<(&str, &str)> = pairs.iter().map(|(a, b)| (*a, b.as_str())).collect();
        let m = measure(&gpu, state(&gpu, "light-maps", &pairs), W, H, None).unwrap();
        let occluders =
            shadowlab::truth::reference::MaskStats::compare(&m.mask, &m.truth, Some(Role::Occluder)).0;
        let (all, occ) = (m.stats.agreement(), occluders.agreement());
        eprintln!("state {k}: {all:.4} overall, {occ:.4} on {} occluder pixels {pairs:?}", occluders.covered);
        if k == 0 {
            save("light-maps-atlas", &m);
        }
        assert!(occluders.covered > 2000, "state {k}: the occluders are in view");
        worst_all = worst_all.min(all);
        worst_occluders = worst_occluders.min(occ);
    }
    eprintln!("worst: {worst_all:.4} overall, {worst_occluders:.4} on the occluders");
    assert!(worst_all >= 0.99 && worst_occluders >= 0.98);
}

/// Padding cures the seams: close to the occluders, with bilinear filtering,
/// padding 0 lets the lookup at a chart's edge read empty texels and loses
/// agreement on the occluders; one texel of padding (dilation) gives it back, and
/// more changes nothing a pixel shows.
#[test]
fn padding_removes_the_seams() {
    let gpu = gpu();
    let mut figures = Vec::new();
    for padding in ["0", "1", "2", "4"] {
        for camera in ["1.5,3.5,3", "-1,3,4", "4,3,-1"] {
            let s = state(&gpu, "light-maps", &[("camera", camera), ("padding", padding)]);
            let m = measure(&gpu, s, W, H, None).unwrap();
            let occ =
                shadowlab::truth::reference::MaskStats::compare(&m.mask, &m.truth, Some(Role::Occluder)).0;
            eprintln!("padding {padding} camera {camera}: occluders {:.4} ({:?})", occ.agreement(), occ);
            if camera == "1.5,3.5,3" {
                save(&format!("light-maps-padding-{padding}"), &m);
            }
            figures.push((padding, camera, occ.agreement()));
        }
    }
    // Measured on the occluders (three views): padding 0 → 95.5%, 96.1%, 97.4%;
    // padding 1 → 99.87%, 99.59%, 99.92%; 2 and 4 the same as 1 to the pixel.
    for (k, camera) in ["1.5,3.5,3", "-1,3,4", "4,3,-1"].into_iter().enumerate() {
        let at = |p: usize| figures[p * 3 + k].2;
        assert!(at(0) < at(1) - 0.01, "{camera}: padding 0 shows seams: {:.4} vs {:.4}", at(0), at(1));
        assert!(at(1) >= 0.99, "{camera}: padding 1 {:.4}", at(1));
        for p in [2, 3] {
            assert!(
                (at(p) - at(1)).abs() < 0.0005,
                "{camera}: padding {} {:.4} vs 1: {:.4}",
                figures[p * 3].0,
                at(p),
                at(1)
            );
        }
    }
}
