//! Drawing straight into the screen's pass (src/gpu/screen.rs) against the usual
//! path: the lesson rendered into its own target, on lavapipe. The page draws the
//! views of the lessons that can (shadow maps, vertex shadows, light maps) this way
//! where the device does not time passes (WebGL2), so the picture must be the
//! target's, pixel for pixel: the same shaders and the same rasterisation, into
//! another pass. The screen here is larger than the view, which
//! sits inside it off the origin as the view sits beside the controls, so a draw
//! placed against the pass rather than the view (the inset) would show. As on the
//! page, the screen is cleared to the view's background (`SCREEN_CLEAR`) and the
//! panel beside the view is a `Fill` of the panel's colour.

mod common;

use common::screen::{clear_rgba, AT, PANEL};
use common::{gpu, out_dir, state};
use shadowlab::course::stage::Stage;
use shadowlab::gpu::Gpu;

const W: u32 = 320;
const H: u32 = 200;
const SCREEN: (u32, u32) = (W + 64, H + 20);

fn target_picture(gpu: &Gpu, stage: &mut Stage) -> Vec<u8> {
    common::screen::target_picture(gpu, stage, (W, H))
}

fn screen_picture(gpu: &Gpu, stage: &mut Stage, format: wgpu::TextureFormat) -> Vec<u8> {
    common::screen::screen_picture(gpu, stage, format, (W, H))
}

fn check(lesson: &str, pairs: &[(&str, &str)], format: wgpu::TextureFormat) {
    let gpu = gpu();
    let mut stage = Stage::with_state(&gpu, state(&gpu, lesson, pairs));
    let expected = target_picture(&gpu, &mut stage);
    // A stage of its own: the screen's draws must prepare all they read themselves
    // (the shadow map, the vertices' visibility, the bake, the wireframe).
    let mut fresh = Stage::with_state(&gpu, state(&gpu, lesson, pairs));
    let screen = screen_picture(&gpu, &mut fresh, format);
    let settings: String = pairs.iter().map(|(k, v)| format!("-{k}{v}")).collect();
    let name = format!("screen-{lesson}{settings}-{format:?}");
    image::save_buffer(
        out_dir().join(format!("{name}.png")),
        &screen,
        SCREEN.0,
        SCREEN.1,
        image::ColorType::Rgba8,
    )
    .unwrap();
    // The inset's square (the lesson's `inset_viewport`: a third of the shorter side,
    // top right). Its picture is the map's preview sampled nearest at a ratio of 256
    // texels to 60 pixels, so a sample that lands on a texel's edge may take either
    // neighbour where the view's origin moved: measured 27 of its 3 600 pixels here.
    let side = (H as f32 * 0.3).floor() as u32;
    let margin = (side as f32 * 0.04).floor() as u32;
    let inset_shown = lesson == "shadow-maps" && !pairs.contains(&("inset", "0"));
    let in_inset = |x: u32, y: u32| {
        inset_shown && x >= W - side - margin && x < W - margin && y >= margin && y < margin + side
    };
    let (mut differing, mut inset_differing) = (0, 0);
    let mut worst = 0;
    for y in 0..SCREEN.1 {
        for x in 0..SCREEN.0 {
            let i = ((y * SCREEN.0 + x) * 4) as usize;
            let got = &screen[i..i + 4];
            let inside = (AT.0..AT.0 + W).contains(&x) && (AT.1..AT.1 + H).contains(&y);
            if !inside {
                let want = if x < AT.0 { PANEL } else { clear_rgba() };
                assert_eq!(got, want, "{name}: drawn outside the view at {x},{y}");
                continue;
            }
            let j = (((y - AT.1) * W + (x - AT.0)) * 4) as usize;
            let d = got.iter().zip(&expected[j..j + 4]).map(|(a, b)| a.abs_diff(*b)).max().unwrap();
            if in_inset(x - AT.0, y - AT.1) {
                inset_differing += (d > 0) as usize;
                continue;
            }
            worst = worst.max(d);
            differing += (d > 0) as usize;
            if d > 1 && std::env::var("SCREEN_DEBUG").is_ok() {
                eprintln!("{name}: {x},{y}: {got:?} vs {:?}", &expected[j..j + 4]);
            }
        }
    }
    // Not a blank view: the scene's many shades are there.
    let shades: std::collections::HashSet<&[u8]> = expected.chunks_exact(4).collect();
    assert!(shades.len() > 200, "{name}: the target's picture has only {} colours", shades.len());
    // Measured: the shaded scene identical, pixel for pixel, but for a light map's
    // bilinear lookups (2 pixels one level apart: the view's origin moves the
    // interpolation by a rounding). Without lines no pixel may be more than one
    // level off. A wireframe's edge pixels may fall either way (11 of the
    // vertex-shadows grid's here): a line's coverage depends on where it crosses a
    // pixel, and its depth test against a lifted plane on the depth format (the
    // screen's has no stencil). At most 0.1% of the view may differ.
    let lines = (lesson == "vertex-shadows" && !pairs.contains(&("wireframe", "0")))
        || (lesson == "shadow-maps" && pairs.contains(&("frustum", "1")));
    eprintln!("{name}: {differing} pixels differ (worst by {worst}), {inset_differing} of the inset");
    assert!(differing <= (W * H / 1000) as usize, "{name}: {differing} pixels differ, worst by {worst}");
    assert!(lines || worst <= 1, "{name}: a pixel off by {worst} levels, with no line drawn");
    assert!(
        inset_differing <= (side * side / 50) as usize,
        "{name}: {inset_differing} pixels of the inset differ"
    );
}

#[test]
fn the_screens_picture_is_the_targets() {
    use wgpu::TextureFormat::{Bgra8Unorm, Rgba8Unorm};
    check("shadow-maps", &[], Bgra8Unorm);
    check("shadow-maps", &[("inset", "1"), ("frustum", "1"), ("filter", "pcf"), ("res", "256")], Rgba8Unorm);
    check("shadow-maps", &[("inset", "0"), ("filter", "none"), ("res", "64")], Bgra8Unorm);
    // The wireframe on (the default) and off, one light and two.
    check("vertex-shadows", &[], Bgra8Unorm);
    check("vertex-shadows", &[("wireframe", "0"), ("light2-on", "0"), ("res", "64")], Rgba8Unorm);
    check("light-maps", &[], Bgra8Unorm);
    check("light-maps", &[("filter", "nearest"), ("res", "64"), ("light2-on", "1")], Rgba8Unorm);
}

#[test]
fn the_registry_says_which_lessons_draw_on_the_screen() {
    let gpu = gpu();
    for desc in shadowlab::course::lessons::LESSONS {
        let mut stage = Stage::with_state(&gpu, state(&gpu, desc.id, &[]));
        let draws = stage.render_on_screen(&gpu, wgpu::TextureFormat::Bgra8Unorm, (W, H)).is_some();
        assert_eq!(draws, desc.on_screen, "{}: `on_screen` in its registry row", desc.id);
    }
    // An sRGB screen would encode the lessons' encoded colours again.
    let mut stage = Stage::with_state(&gpu, state(&gpu, "shadow-maps", &[]));
    assert!(stage.render_on_screen(&gpu, wgpu::TextureFormat::Bgra8UnormSrgb, (W, H)).is_none());
}
