//! The overview: its figures are the lessons' own (one code path), its heatmap
//! marks exactly the disagreeing pixels, and `shadowlab compare` prints parseable,
//! plausible figures.

mod common;

use common::{gpu, state};
use shadowlab::course::lessons::techniques;
use shadowlab::course::measure::measure;
use shadowlab::gpu::{read_texture_rgba8, Target};
use shadowlab::truth::reference::{Verdict, HEAT_FALSE_SHADOW, HEAT_MISSED_SHADOW};
use shadowlab::Stage;
use std::collections::HashMap;
use std::process::Command;

const TILE: (u32, u32) = (320, 180);

/// Render the overview at 3×2 tiles and read the composed image back.
fn overview(pairs: &[(&str, &str)]) -> (Vec<u8>, shadowlab::State) {
    let gpu = gpu();
    let s = state(&gpu, "overview", pairs);
    let target = Target::new(&gpu, TILE.0 * 3, TILE.1 * 2).unwrap();
    let mut stage = Stage::with_state(&gpu, s.clone());
    stage.render(&gpu, &target);
    assert!(stage.progress().is_none(), "headless, the overview finishes in one frame");
    let status = stage.status(shadowlab::i18n::Lang::En).join("\n");
    assert!(!status.contains('…'), "every technique measured:\n{status}");
    (read_texture_rgba8(&gpu, &target.color).unwrap(), s)
}

fn tile_pixels(image: &[u8], k: u32) -> Vec<[u8; 4]> {
    let (w, h) = TILE;
    let (x0, y0) = ((k % 3) * w, (k / 3) * h);
    let mut out = Vec::new();
    for y in y0..y0 + h {
        for x in x0..x0 + w {
            let i = ((y * w * 3 + x) * 4) as usize;
            out.push([image[i], image[i + 1], image[i + 2], image[i + 3]]);
        }
    }
    out
}

/// With the heatmap on, each tile is red exactly where its mask is a false shadow
/// and blue exactly where it is a missed one, by the lesson's own `measure`.
#[test]
fn heatmap_marks_exactly_the_disagreeing_pixels() {
    let gpu = gpu();
    let pairs = [("heatmap", "1"), ("light", "-3,6,2")];
    let (image, s) = overview(&pairs);
    image::save_buffer(
        common::out_dir().join("overview-heatmap.png"),
        &image,
        TILE.0 * 3,
        TILE.1 * 2,
        image::ColorType::Rgba8,
    )
    .unwrap();
    for (k, desc) in techniques().enumerate() {
        let id = desc.id;
        let m = measure(&gpu, desc.tile_state(&s, gpu.max_texture_size()).unwrap(), TILE.0, TILE.1, None)
            .unwrap();
        let tile = tile_pixels(&image, k as u32);
        for (i, v) in m.verdicts.iter().enumerate() {
            let red = tile[i] == HEAT_FALSE_SHADOW;
            let blue = tile[i] == HEAT_MISSED_SHADOW;
            assert_eq!(red, *v == Verdict::FalseShadow, "{id} pixel {i}");
            assert_eq!(blue, *v == Verdict::MissedShadow, "{id} pixel {i}");
        }
        eprintln!("{id}: {} false, {} missed", m.stats.false_shadow, m.stats.missed_shadow);
    }
}

/// Parse `compare key=value ...` lines.
fn compare(args: &[&str]) -> HashMap<String, HashMap<String, String>> {
    let out = Command::new(env!("CARGO_BIN_EXE_shadowlab"))
        .arg("compare")
        .args(args)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .filter(|l| l.starts_with("compare "))
        .map(|l| {
            let kv: HashMap<String, String> = l
                .split_whitespace()
                .skip(1)
                .filter_map(|p| p.split_once('='))
                .map(|(k, v)| (k.into(), v.into()))
                .collect();
            (kv["technique"].clone(), kv)
        })
        .collect()
}

fn num(row: &HashMap<String, String>, key: &str) -> f64 {
    row[key].parse().unwrap_or_else(|_| panic!("{key}={} is not a number", row[key]))
}

/// The figures `compare` prints are the per-lesson `measure` figures of the same
/// states: one code path. And they are plausible: z-fail shadow volumes have the
/// lowest error of the real-time techniques; shadow maps' error falls with size.
#[test]
fn compare_is_parseable_plausible_and_the_lessons_own() {
    let gpu = gpu();
    let rows = compare(&["--frames", "3", "--size", "320x180"]);
    assert_eq!(rows.len(), techniques().count());
    let s = state(&gpu, "overview", &[]);
    for desc in techniques() {
        let id = desc.id;
        let row = &rows[id];
        let m = measure(&gpu, desc.tile_state(&s, gpu.max_texture_size()).unwrap(), 320, 180, None).unwrap();
        let pct = 100.0 * (m.stats.covered - m.stats.agree) as f64 / m.stats.covered as f64;
        assert!(
            (num(row, "error_pct") - pct).abs() < 0.0005,
            "{id}: compare says {}, measure says {pct:.3}",
            row["error_pct"]
        );
        assert_eq!(num(row, "covered") as usize, m.stats.covered);
        assert!(num(row, "frame_ms") > 0.0);
    }
    let realtime = ["vertex-shadows", "projected-shadows", "shadow-volumes", "shadow-maps"];
    let best = realtime
        .iter()
        .min_by(|a, b| num(&rows[**a], "error_pct").total_cmp(&num(&rows[**b], "error_pct")))
        .unwrap();
    assert_eq!(*best, "shadow-volumes", "{rows:?}");
    let maps: Vec<f64> = ["64", "256", "2048"]
        .iter()
        .map(|r| {
            num(&compare(&["--frames", "1", "--size", "320x180", "--res", r])["shadow-maps"], "error_pct")
        })
        .collect();
    assert!(maps[0] > maps[1] && maps[1] > maps[2], "shadow maps' error should fall with size: {maps:?}");
}

/// The overview draws a tile again only when its state moves (frames while the
/// truth is traced keep the rest). A stage taken through changes, the light moved
/// and the heatmap switched on and off, ends with the very picture a fresh stage
/// draws of the last state.
#[test]
fn kept_tiles_show_what_a_fresh_frame_draws() {
    let gpu = gpu();
    let target = Target::new(&gpu, TILE.0 * 3, TILE.1 * 2).unwrap();
    let mut stage = Stage::with_state(&gpu, state(&gpu, "overview", &[]));
    for (key, value) in [("light", "-3,6,2"), ("heatmap", "1"), ("light", "1,5,-2"), ("heatmap", "0")] {
        stage.state.apply(key, value).unwrap();
        stage.render(&gpu, &target);
        stage.render(&gpu, &target); // unchanged: every tile kept
    }
    let kept = read_texture_rgba8(&gpu, &target.color).unwrap();
    let (fresh, _) = overview(&[("light", "1,5,-2")]);
    assert!(kept == fresh, "the kept picture differs from a fresh one");
}

/// `shadowlab tradeoff --out FILE.csv` at `size`: each row as header → value.
fn tradeoff_csv(size: &str, file: &str) -> Vec<HashMap<String, String>> {
    let path = common::out_dir().join(file);
    let out = Command::new(env!("CARGO_BIN_EXE_shadowlab"))
        .args(["tradeoff", "--size", size, "--out"])
        .arg(&path)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.join(","), shadowlab::course::lessons::overview::tradeoff::CSV_HEADER);
    lines
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            assert_eq!(cells.len(), header.len(), "{l}");
            header.iter().zip(cells).map(|(h, c)| (h.to_string(), c.to_string())).collect()
        })
        .collect()
}

/// The trade-off sweep on lavapipe: every curve is there with its knob's whole
/// range; the error falls as the shadow map and the receiver's cells grow; and the
/// CSV's figures are `shadowlab compare`'s for the same states (one code path).
///
/// The fall is non-strict with a margin of 0.1 percentage points for vertex
/// shadows: at 1 to 4 cells the sphere's shadow falls between the receiver's
/// vertices, so the first vertex that lands in it darkens a whole cell (false
/// shadow up, missed shadow down) and the total moves by a few hundredths (measured
/// +0.02 pp from 2 to 4 cells at 480×270, +0.07 pp at 320×180); from 4 cells on it
/// falls at every step.
/// Shadow maps (each filter) fall at every doubling; measured from 5–6% at 16²
/// to 0.03% at 4096².
#[test]
fn tradeoff_errors_fall_with_the_knob_and_are_compares_figures() {
    let rows = tradeoff_csv("320x180", "tradeoff.csv");
    let curve = |technique: &str, variant: &str| -> Vec<(u32, f64)> {
        let mut c: Vec<(u32, f64)> = rows
            .iter()
            .filter(|r| r["technique"] == technique && r["variant"] == variant)
            .map(|r| (r["value"].parse().unwrap(), num(r, "error_pct")))
            .collect();
        c.sort_by_key(|(v, _)| *v);
        c
    };
    for (technique, variant, margin) in [
        ("shadow-maps", "none", 0.0),
        ("shadow-maps", "2x2", 0.0),
        ("shadow-maps", "pcf", 0.0),
        ("vertex-shadows", "", 0.1),
    ] {
        let c = curve(technique, variant);
        assert!(c.len() >= 9, "{technique} {variant}: {c:?}");
        for pair in c.windows(2) {
            assert!(pair[1].1 <= pair[0].1 + margin, "{technique} {variant}: error rose: {c:?}");
        }
        assert!(c[0].1 > 4.0 * c[c.len() - 1].1, "{technique} {variant}: hardly falls: {c:?}");
    }
    for (technique, n) in [("projected-shadows", 7), ("shadow-volumes", 14), ("light-maps", 8)] {
        assert_eq!(rows.iter().filter(|r| r["technique"] == technique).count(), n, "{technique}");
    }
    // What the overview's text says of the plot: shadow volumes are exact at every
    // tessellation (a few pixels along the sphere's outline: under 0.25%, measured
    // at most 0.10%, 20 of the view's 20 000 covered pixels, z-fail at 8 segments);
    // vertex shadows stay put up to 4 cells (within the 0.1 pp above), then fall
    // ever more slowly (a doubling from 128 to 256 cells buys less than one from 16
    // to 32: measured 1.15× against 1.48× at 480×270); projected shadows jump at 2
    // light samples (the soft shadow a point-light truth counts as wrong), then fall
    // again as the samples fill the light (measured 0.29% → 1.32% → 0.34% at 64).
    for r in rows.iter().filter(|r| r["technique"] == "shadow-volumes") {
        assert!(num(r, "error_pct") < 0.25, "{r:?}");
    }
    let at = |c: &[(u32, f64)], v: u32| c.iter().find(|(k, _)| *k == v).unwrap().1;
    let vertex = curve("vertex-shadows", "");
    assert!((at(&vertex, 1) - at(&vertex, 4)).abs() < 0.1, "{vertex:?}");
    assert!(at(&vertex, 128) / at(&vertex, 256) < at(&vertex, 16) / at(&vertex, 32), "{vertex:?}");
    let projected = curve("projected-shadows", "");
    assert!(at(&projected, 2) > 2.0 * at(&projected, 1), "{projected:?}");
    assert!(projected.last().unwrap().1 < 0.5 * at(&projected, 2), "{projected:?}");
    // Every point has its cost and memory.
    for r in &rows {
        assert!(num(r, "cpu_ms") > 0.0 && num(r, "memory_bytes") > 0.0, "{r:?}");
    }
    // `compare` on states of the sweep: the overview's `sm-map-size` and `vs-cells`
    // set the tiles that the 2×2 shadow-map curve and the vertex-shadow curve hold.
    for (map, cells) in [("64", "32"), ("1024", "16")] {
        let printed = compare(&[
            "--size",
            "320x180",
            "--set",
            &format!("sm-map-size={map}"),
            "--set",
            &format!("vs-cells={cells}"),
        ]);
        let find = |technique: &str, variant: &str, value: &str| {
            rows.iter()
                .find(|r| r["technique"] == technique && r["variant"] == variant && r["value"] == value)
                .unwrap_or_else(|| panic!("{technique} {variant} {value} not swept"))
        };
        for (technique, variant, value) in [("shadow-maps", "2x2", map), ("vertex-shadows", "", cells)] {
            let row = find(technique, variant, value);
            let c = &printed[technique];
            for (csv_key, compare_key) in [
                ("error_pct", "error_pct"),
                ("false_pct", "false_shadow_pct"),
                ("missed_pct", "missed_shadow_pct"),
            ] {
                assert_eq!(row[csv_key], c[compare_key], "{technique} {value}: {csv_key}");
            }
        }
    }
}

/// `--out` that cannot be written, or is neither .csv nor .svg: exit 2, one line,
/// before any GPU work.
#[test]
fn tradeoff_refuses_a_bad_out_in_one_line() {
    for out in ["/nonexistent-dir/plot.csv", "plot.png", "plot"] {
        let o = Command::new(env!("CARGO_BIN_EXE_shadowlab"))
            .args(["tradeoff", "--out", out])
            .env("XDG_RUNTIME_DIR", std::env::temp_dir())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{out}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{out}: {err}");
        assert!(err.contains("--out"), "{out}: {err}");
    }
}

/// The landing pages' figure is the CLI's output on a software GPU (regenerate it
/// with `shadowlab tradeoff --out lessons/overview/tradeoff.svg` on lavapipe): a
/// dot per planned state, and the caption that says where it was measured.
#[test]
fn the_committed_plot_is_the_clis_on_a_software_gpu() {
    let svg = include_str!("../lessons/overview/tradeoff.svg");
    let overview = shadowlab::State::new(shadowlab::course::lessons::find("overview").unwrap(), 8192);
    let planned = shadowlab::course::lessons::overview::tradeoff::plan(&overview, 8192).len();
    assert_eq!(svg.matches("</title></circle>").count(), planned);
    // The caption, its lines joined (the SVG wraps it at the figure's width).
    let caption: Vec<&str> = svg
        .lines()
        .filter(|l| l.contains("fill=\"#555\""))
        .filter_map(|l| l.split('>').nth(1)?.split('<').next())
        .collect();
    let caption = caption.join(" ");
    assert!(
        caption.contains("a software GPU") && caption.starts_with("Measured by `shadowlab tradeoff`"),
        "{caption}"
    );
    assert!(svg.contains("Pareto front"));
}

/// The sweep as the app runs it, a little each frame: cancelled mid-way it keeps
/// the points measured so far and says it was cancelled; a moved light starts it
/// again, the earlier points shown as stale until measured anew.
#[test]
fn a_cancelled_sweep_keeps_its_points_and_a_moved_light_restarts_it() {
    use shadowlab::course::lessons::overview::sweep::{Stopped, Sweep};
    let gpu = gpu();
    let mut overview = state(&gpu, "overview", &[("plot", "1")]);
    let mut sweep = Sweep::new((160, 90));
    let budget = Some(std::time::Duration::from_millis(5));
    while sweep.progress().0 < 10 {
        sweep.update(&gpu, &overview, budget);
        gpu.device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
    }
    sweep.cancel();
    let (done, total) = sweep.progress();
    assert_eq!(sweep.stopped(), Some(Stopped::Cancelled));
    assert!(done >= 10 && done < total, "{done} of {total}");
    // Cancelled: nothing more is measured, what was measured stays.
    for _ in 0..20 {
        sweep.update(&gpu, &overview, budget);
    }
    assert_eq!(sweep.progress().0, done);
    assert!(sweep.points().all(|(_, p)| p.error_pct.is_finite() && p.cpu_ms > 0.0));
    // A moved light: a new sweep, the old points stale until replaced.
    overview.apply("light", "-3,6,2").unwrap();
    sweep.update(&gpu, &overview, budget);
    assert_eq!(sweep.stopped(), None);
    assert!(sweep.stale().count() >= done - sweep.progress().0);
    assert!(sweep.stale().count() > 0);
    // The plot's own controls (its x axis) and the overview's copy of a knob (what a
    // click on a point sets) do not restart it.
    while sweep.progress().0 < 3 {
        sweep.update(&gpu, &overview, budget);
        gpu.device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
    }
    let measured = sweep.progress().0;
    overview.apply("plot-x", "memory").unwrap();
    overview.apply("sm-map-size", "64").unwrap();
    sweep.update(&gpu, &overview, budget);
    assert!(sweep.progress().0 >= measured);
}
