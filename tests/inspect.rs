//! The pixel inspector (src/course/inspect.rs and each lesson's `inspect.rs`) is the
//! technique's real arithmetic, not a story: over several states of each lesson,
//! its failure states among them, random pixels' final values must be the GPU
//! mask's (the lesson rendered on lavapipe) within one 8-bit level, and its truth
//! the reference ray tracer's. Bar: 99.5% of the pixels per lesson; every
//! disagreement is printed. Where the two may part: a pixel whose sample falls on a
//! triangle's edge (the rasteriser's tie rule), and a depth comparison closer than
//! float rounding (the GPU interpolates the point, the CPU intersects the ray).
//! The states with the shadow map's hardware 2×2 filter are held to three levels
//! instead of one, and this is why: the sampler keeps the four weights in fixed
//! point (the inspector takes them to 1/256, which matched best; measured, 8 of the
//! 220 pixels of those two states then differ by 2 or 3 levels, none by more).

mod common;

use common::{gpu, state};
use shadowlab::course::inspect::{inspect_with, Pick, Rays, Verdict};
use shadowlab::course::measure::measure;

const W: u32 = 320;
const H: u32 = 180;

/// A deterministic stream of pixels (a linear congruential generator).
struct Pixels(u64);

impl Iterator for Pixels {
    type Item = (u32, u32);
    fn next(&mut self) -> Option<(u32, u32)> {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let r = (self.0 >> 33) as u32;
        Some((r % W, (r / W) % H))
    }
}

/// Check `per_state` covered pixels of each state, each within its number of 8-bit
/// levels of the mask.
fn check(lesson: &str, states: &[(&[(&str, &str)], i32)], per_state: usize) {
    let gpu = gpu();
    let (mut compared, mut agreeing) = (0, 0);
    let mut listed = Vec::new();
    for (k, &(pairs, levels)) in states.iter().enumerate() {
        let state = state(&gpu, lesson, pairs);
        let m = measure(&gpu, state.clone(), W, H, None).unwrap();
        let scene = state.desc().scene_of(&state);
        let rays = Rays::new(&scene);
        let mut taken = 0;
        for (i, j) in Pixels(k as u64 * 7919 + 17).take(per_state * 20) {
            let index = (j * W + i) as usize;
            let covered = m.mask[index * 4 + 3] > 0;
            let truth = m.truth.pixels[index];
            if !covered || truth.mesh.is_none() {
                continue;
            }
            let inspection =
                inspect_with(&state, &scene, &rays, Pick::at_pixel((i, j), (W, H)).unwrap(), (W, H));
            assert_ne!(
                inspection.verdict,
                Verdict::NoSurface,
                "{lesson} {pairs:?} {i},{j}: a surface in the truth"
            );
            let explanation = inspection.explanation.as_ref().expect("every lesson has an inspector");
            let gpu_value = m.mask[index * 4];
            let cpu_value = (explanation.visibility * 255.0).round() as i32;
            let truth_agrees = inspection.truth.is_some_and(|t| t.lit == truth.lit);
            compared += 1;
            if (cpu_value - gpu_value as i32).abs() <= levels && truth_agrees {
                agreeing += 1;
            } else {
                listed.push(format!(
                    "{lesson} {pairs:?} pixel {i},{j}: inspector {cpu_value}, GPU mask {gpu_value}; truth {} vs reference {}",
                    inspection.truth.is_some_and(|t| t.lit),
                    truth.lit
                ));
            }
            taken += 1;
            if taken == per_state {
                break;
            }
        }
        assert_eq!(taken, per_state, "{lesson} {pairs:?}: too few covered pixels");
    }
    for line in &listed {
        eprintln!("{line}");
    }
    let share = agreeing as f64 / compared as f64;
    eprintln!("{lesson}: {agreeing} of {compared} pixels agree ({:.2}%)", 100.0 * share);
    assert!(compared >= 500, "{lesson}: {compared} pixels compared");
    assert!(share >= 0.995, "{lesson}: {agreeing} of {compared} agree");
}

#[test]
fn soft_shadows_inspector_is_the_mask() {
    check(
        "soft-shadows",
        &[
            (&[("method", "hard")], 1),
            (&[("method", "pcf"), ("pcf-radius", "2")], 1),
            (&[("method", "pcss")], 1),
            (&[("method", "pcss"), ("search-samples", "1"), ("filter-samples", "4")], 1),
            (&[("method", "vsm"), ("stacked", "1"), ("blur", "3"), ("map-size", "256")], 1),
            (&[("method", "esm"), ("blur", "2"), ("map-size", "256")], 1),
        ],
        110,
    );
}

#[test]
fn shadow_maps_inspector_is_the_mask() {
    check(
        "shadow-maps",
        &[
            (&[], 3),
            (&[("bias", "0"), ("slope", "0")], 3),
            (&[("map-size", "64"), ("filter", "none")], 1),
            (&[("filter", "pcf"), ("pcf", "5")], 1),
            (&[("bias", "0.4"), ("light", "-3,3,2"), ("filter", "none")], 1),
        ],
        110,
    );
}

/// The cascades lesson's inspector against its mask: the cascades (blend band
/// and all), one map over the view, one over the scene, a tight fit, and the
/// orbit view (whose pixels see the walker's cascades from outside).
#[test]
fn cascades_inspector_is_the_mask() {
    check(
        "cascades",
        &[
            (&[], 3),
            (&[("fit", "view")], 1),
            (&[("fit", "scene"), ("map-size", "1024")], 1),
            (&[("stabilize", "0"), ("walk", "0.2"), ("blend", "0.3")], 1),
            (&[("view", "orbit"), ("camera", "0,6,8")], 1),
        ],
        110,
    );
}

#[test]
fn shadow_volumes_inspector_is_the_mask() {
    check(
        "shadow-volumes",
        &[
            (&[], 1),
            (&[("method", "zpass")], 1),
            (&[("method", "zpass"), ("view", "inside")], 1),
            (&[("view", "inside")], 1),
            (&[("segments", "8")], 1),
        ],
        110,
    );
}

#[test]
fn projected_shadows_inspector_is_the_mask() {
    check(
        "projected-shadows",
        &[
            (&[], 1),
            (&[("blend-once", "0"), ("samples", "8")], 1),
            (&[("clip", "0")], 1),
            (&[("samples", "16"), ("radius", "1")], 1),
            (&[("formula", "slide")], 1),
        ],
        110,
    );
}

#[test]
fn vertex_shadows_inspector_is_the_mask() {
    check(
        "vertex-shadows",
        &[
            (&[], 1),
            (&[("cells", "4"), ("light2-on", "0")], 1),
            (&[("cells", "64")], 1),
            (&[("light", "-2,3,1")], 1),
            (&[("cells", "1")], 1),
        ],
        110,
    );
}

#[test]
fn light_maps_inspector_is_the_mask() {
    check(
        "light-maps",
        &[
            (&[], 1),
            (&[("filter", "nearest"), ("texels", "32")], 1),
            (&[("rebake", "0"), ("moved-light", "-2,5,1")], 1),
            (&[("light2-on", "1")], 1),
            (&[("samples", "8"), ("texels", "64")], 1),
            // Close to the occluders, through the atlas: with padding, without (seams),
            // nearest, and two lights.
            (&[("camera", "1.5,3.5,3")], 1),
            (&[("camera", "1.5,3.5,3"), ("padding", "0")], 1),
            (&[("camera", "1.5,3.5,3"), ("padding", "0"), ("filter", "nearest"), ("texels", "32")], 1),
            (&[("camera", "-1,3,4"), ("light2-on", "1"), ("padding", "1")], 1),
        ],
        110,
    );
}

/// Every "ask a pixel why" link in the texts pins a pixel that shows what its
/// paragraph says, at several view sizes (a page, an embed, a phone, the CLI's; the
/// overview's among views of its link's shape), and
/// the paragraph's fix makes the same pixel agree (or, for double blending, leaves
/// one layer).
#[test]
fn every_inspect_link_in_the_texts_shows_what_its_paragraph_says() {
    use shadowlab::course::inspect::{inspect, Inspection, PIN_KEY};
    use shadowlab::course::lesson::{query_pairs, State};
    use shadowlab::i18n::Lang;
    type Claim = fn(&Inspection) -> bool;
    /// The lesson, what its link shows, the paragraph's fix and what it shows then.
    type Row = (&'static str, Claim, &'static [(&'static str, &'static str)], Claim);
    let claims: [Row; 7] = [
        (
            "soft-shadows",
            |i| i.number("penumbra").is_some_and(|w| w > 0.5),
            &[("light-size", "0.5")],
            |i| i.number("penumbra").is_some_and(|w| w < 0.5),
        ),
        (
            "shadow-maps",
            |i| {
                i.verdict == Verdict::FalseShadow
                    && i.explanation
                        .as_ref()
                        .and_then(|e| e.cause.as_ref())
                        .is_some_and(|c| c.0.starts_with("Acne"))
            },
            &[("bias", "0.02"), ("slope", "1.5")],
            |i| i.verdict == Verdict::Agree,
        ),
        (
            "shadow-volumes",
            |i| {
                i.verdict == Verdict::FalseShadow
                    && i.explanation
                        .as_ref()
                        .is_some_and(|e| e.steps.iter().any(|s| s.key == "camera_inside"))
            },
            &[("method", "zfail")],
            |i| i.verdict == Verdict::Agree,
        ),
        (
            "projected-shadows",
            |i| {
                i.explanation
                    .as_ref()
                    .is_some_and(|e| e.steps.iter().any(|s| s.key == "layers" && s.value == "2"))
            },
            &[("blend-once", "1")],
            |i| {
                i.explanation
                    .as_ref()
                    .is_some_and(|e| e.steps.iter().any(|s| s.key == "layers" && s.value == "1"))
            },
        ),
        (
            "vertex-shadows",
            |i| i.verdict == Verdict::MissedShadow,
            &[("cells", "64")],
            |i| i.verdict == Verdict::Agree,
        ),
        (
            "light-maps",
            |i| {
                i.verdict == Verdict::FalseShadow
                    && i.explanation
                        .as_ref()
                        .is_some_and(|e| e.steps.iter().any(|s| s.key == "stale" && s.value == "1"))
            },
            &[("rebake", "1")],
            |i| i.verdict == Verdict::Agree,
        ),
        (
            "overview",
            |i| {
                let tile = |id: &str| i.views.iter().find(|v| v.id == id).map(|v| v.verdict);
                tile("vertex-shadows") == Some(Verdict::MissedShadow)
                    && tile("shadow-volumes") == Some(Verdict::Agree)
                    && tile("shadow-maps") == Some(Verdict::Agree)
            },
            &[("vs-cells", "64")],
            |i| i.views.iter().any(|v| v.id == "vertex-shadows" && v.verdict == Verdict::Agree),
        ),
    ];
    for (lesson, shows, fix, fixed) in claims {
        let desc = shadowlab::course::lessons::find(lesson).unwrap();
        let text = desc.text(Lang::En);
        let links: Vec<&str> = text
            .split("](?")
            .skip(1)
            .filter_map(|rest| rest.split(')').next())
            .map(|q| q.split(" \"").next().unwrap_or(q))
            .filter(|q| q.contains(&format!("{PIN_KEY}=")))
            .collect();
        assert_eq!(links.len(), 1, "{lesson}: one inspect link, got {links:?}");
        // The overview's grid follows the view's shape (3×2 when wide, 2×3 when tall),
        // so its pin keeps its tile among views of one shape: 16:9 ones.
        let sizes = if lesson == "overview" {
            [(640, 360), (1280, 720), (960, 540), (1600, 900)]
        } else {
            [(640, 360), (900, 700), (1280, 720), (535, 461)]
        };
        for size in sizes {
            let mut state = State::new(desc, 8192);
            let mut pick = None;
            for (k, v) in query_pairs(links[0]) {
                if k == PIN_KEY {
                    pick = Some(Pick::parse(v).unwrap());
                } else {
                    state.apply(k, v).unwrap();
                }
            }
            let pick = pick.unwrap();
            let scene = desc.scene_of(&state);
            let seen = inspect(&state, &scene, pick, size);
            assert!(shows(&seen), "{lesson} at {size:?}: the link shows {:?}", seen.pairs());
            state.apply_all(fix.iter().copied()).unwrap();
            let scene = desc.scene_of(&state);
            let after = inspect(&state, &scene, pick, size);
            assert!(fixed(&after), "{lesson} at {size:?}: after {fix:?}: {:?}", after.pairs());
        }
    }
}

/// The overview: a pick in any tile explains the same spot of every tile, each by
/// its own technique, and each tile's value is what that tile's mask holds there
/// (the tiles' masks are composed into the view's mask at the tiles' places). The
/// bar is the lessons' own: one level, three for the shadow map's hardware 2×2
/// filter (its tile keeps the lesson's default filter); 99.5% of the comparisons.
#[test]
fn overview_pick_is_every_tiles_mask_at_the_same_spot() {
    use shadowlab::course::inspect::inspect;
    use shadowlab::course::stage::Stage;
    use shadowlab::gpu::{read_texture_rgba8, Target};
    const VIEW: (u32, u32) = (960, 540);
    let gpu = gpu();
    let state = state(&gpu, "overview", &[]);
    let mut stage = Stage::with_state(&gpu, state.clone());
    let target = Target::new(&gpu, VIEW.0, VIEW.1).unwrap();
    stage.render(&gpu, &target);
    let mask = read_texture_rgba8(&gpu, target.mask().unwrap()).unwrap();
    let scene = state.desc().scene_of(&state);
    let (mut compared, mut agreeing, mut picks) = (0, 0, 0);
    let mut listed = Vec::new();
    let mut seed = 99u64;
    while picks < 120 {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let r = (seed >> 33) as u32;
        let pick = Pick::at_pixel((r % VIEW.0, (r / VIEW.0) % VIEW.1), VIEW).unwrap();
        let inspection = inspect(&state, &scene, pick, VIEW);
        if inspection.verdict == Verdict::NoSurface {
            continue;
        }
        picks += 1;
        let area = inspection.area;
        let within = (inspection.pixel.0 - area.x, inspection.pixel.1 - area.y);
        let explanation = inspection.explanation.as_ref().unwrap();
        let techniques = shadowlab::course::lessons::techniques().count();
        assert_eq!(inspection.views.len(), techniques + 1, "each technique's tile and the reference");
        for view in inspection.views.iter().filter(|v| v.id != "reference") {
            assert_eq!(view.area.size(), area.size(), "tiles share one size");
            let (x, y) = (view.area.x + within.0, view.area.y + within.1);
            let index = ((y * VIEW.0 + x) * 4) as usize;
            if mask[index + 3] == 0 {
                continue; // the rasteriser's edge: the tile has no surface at this pixel
            }
            let value = explanation.number(view.id).expect("every tile's value");
            let cpu = (value * 255.0).round() as i32;
            let levels = if view.id == "shadow-maps" { 3 } else { 1 };
            compared += 1;
            if (cpu - mask[index] as i32).abs() <= levels {
                agreeing += 1;
            } else {
                listed.push(format!("{} at {x},{y}: inspector {cpu}, tile mask {}", view.id, mask[index]));
            }
        }
    }
    for line in &listed {
        eprintln!("{line}");
    }
    let share = agreeing as f64 / compared as f64;
    eprintln!("overview: {agreeing} of {compared} tile values agree ({:.2}%)", 100.0 * share);
    assert!(compared >= 500, "{compared} compared");
    assert!(share >= 0.995, "{agreeing} of {compared}");
}
