//! Edited shaders against the ray-traced truth, on lavapipe: the lesson's own WGSL
//! compiled back in draws the same mask as the built-in one, and the edit the
//! shadow-maps text suggests (dropping the bias) gives the acne the zero-bias test
//! measures. Edits that cannot work come back as problems at their lines.

mod common;

use common::{gpu, save, state};
use shadowlab::course::lessons::find;
use shadowlab::course::measure::{measure, measure_stage};
use shadowlab::course::shader_edit::{compile, lesson_shader};
use shadowlab::course::stage::Stage;

const W: u32 = 480;
const H: u32 = 270;

fn source(lesson: &str) -> String {
    lesson_shader(find(lesson).unwrap()).unwrap().source.to_string()
}

/// Every lesson's printed shader, compiled as an edit, gives the built-in mask
/// texel for texel: the edit path adds nothing of its own.
#[test]
fn the_unmodified_shader_draws_the_same_mask() {
    let gpu = gpu();
    for desc in shadowlab::LESSONS.iter().filter(|d| lesson_shader(d).is_some()) {
        let s = state(&gpu, desc.id, &[]);
        let built_in = measure(&gpu, s.clone(), W, H, None).unwrap();
        let lesson = pollster::block_on(compile(&gpu, desc, &source(desc.id)))
            .unwrap_or_else(|p| panic!("{}: {p:?}", desc.id));
        let edited = measure_stage(&gpu, Stage::with_lesson(&gpu, s, lesson), W, H, None).unwrap();
        assert!(built_in.stats.covered > (W * H / 4) as usize, "{}: a black canvas", desc.id);
        assert_eq!(edited.mask, built_in.mask, "{}", desc.id);
    }
}

/// The suggested edit: compare the unmoved point, no bias. Measured on lavapipe:
/// 46% of covered pixels false shadow, as with bias=0 slope=0 (the zero-bias
/// test's figure); we ask for 20%, the same bar.
#[test]
fn removing_the_bias_in_the_shader_gives_acne() {
    let gpu = gpu();
    let original = source("shadow-maps");
    let line = "let biased = world + to_light * (u.constant_bias + u.slope_bias * texel_footprint * slope);";
    assert!(original.contains(line), "the lesson text names this line; keep them in step");
    let edited = original.replace(line, "let biased = world;");
    let desc = find("shadow-maps").unwrap();
    let lesson = pollster::block_on(compile(&gpu, desc, &edited)).expect("the edit compiles");
    let s = state(&gpu, "shadow-maps", &[("inset", "0")]);
    let m = measure_stage(&gpu, Stage::with_lesson(&gpu, s, lesson), W, H, None).unwrap();
    save("shader-edit-no-bias", &m);
    let share = m.stats.false_shadow as f64 / m.stats.covered as f64;
    eprintln!("no bias in the shader: false shadow {share:.4}, agreement {:.4}", m.stats.agreement());
    assert!(share > 0.20, "false shadow share {share:.4}");
}

/// Problems come back at the file's lines, not the prelude's; nothing is built.
#[test]
fn broken_edits_are_problems_at_their_lines() {
    let gpu = gpu();
    let desc = find("projected-shadows").unwrap();
    let mut lines: Vec<String> = source(desc.id).lines().map(str::to_string).collect();
    lines[11] = "let = ;".into();
    let problems = pollster::block_on(compile(&gpu, desc, &lines.join("\n"))).err().expect("a syntax error");
    assert_eq!(problems[0].line, 12, "{problems:?}");
    // Compiles, but a binding the pipelines do not have.
    let rebound = source(desc.id).replacen("@binding(0)", "@binding(9)", 1);
    let problems = pollster::block_on(compile(&gpu, desc, &rebound)).err().expect("a binding mismatch");
    assert!(problems[0].message.contains("binding"), "{problems:?}");
    // The overview has no shader to edit.
    assert!(pollster::block_on(compile(&gpu, find("overview").unwrap(), "fn f() {}")).is_err());
}

/// Every edit a lesson's text suggests (its `wgsl-edit` blocks, the same in both
/// languages) applies to the lesson's shader, compiles, and changes the picture or
/// the mask (the agreement figure), in the state the block names. The figures the
/// texts quote are printed here.
#[test]
fn the_suggested_edits_compile_and_change_the_picture() {
    let gpu = gpu();
    let mut total = 0;
    for desc in shadowlab::LESSONS.iter().filter(|d| lesson_shader(d).is_some()) {
        let edits = shadowlab::course::shader_edit::suggested_edits(desc.text_en);
        assert_eq!(
            edits,
            shadowlab::course::shader_edit::suggested_edits(desc.text_ru),
            "{}: en and ru differ",
            desc.id
        );
        assert!((2..=4).contains(&edits.len()), "{}: {} suggested edits", desc.id, edits.len());
        for (k, edit) in edits.iter().enumerate() {
            let edited = edit
                .apply(&source(desc.id))
                .unwrap_or_else(|| panic!("{} edit {k}: {:?} not in the shader", desc.id, edit.remove));
            let pairs: Vec<(&str, &str)> =
                edit.settings.iter().map(|(k, v)| (k.as_str(), v.as_str())).collect();
            let s = state(&gpu, desc.id, &pairs);
            let before = measure(&gpu, s.clone(), W, H, None).unwrap();
            let lesson = pollster::block_on(compile(&gpu, desc, &edited))
                .unwrap_or_else(|p| panic!("{} edit {k}: {p:?}", desc.id));
            let after = measure_stage(&gpu, Stage::with_lesson(&gpu, s, lesson), W, H, None).unwrap();
            save(&format!("shader-edit-{}-{k}", desc.id), &after);
            eprintln!(
                "{} edit {k}: agreement {:.4} -> {:.4}, false shadow {} -> {}, missed {} -> {}",
                desc.id,
                before.stats.agreement(),
                after.stats.agreement(),
                before.stats.false_shadow,
                after.stats.false_shadow,
                before.stats.missed_shadow,
                after.stats.missed_shadow
            );
            let differ =
                |a: &[u8], b: &[u8]| a.chunks_exact(4).zip(b.chunks_exact(4)).filter(|(a, b)| a != b).count();
            let (picture, mask) = (differ(&after.color, &before.color), differ(&after.mask, &before.mask));
            eprintln!("  {picture} pixels of the picture changed, {mask} of the mask");
            // Something a student sees: the picture, or the agreement figure (the mask).
            assert!(picture > 100 || mask > 100, "{} edit {k}: nothing to see", desc.id);
            total += 1;
        }
    }
    assert!(total >= 10, "{total} suggested edits");
}
