//! Every figure a lesson text quotes (`{{fig:KEY}}`, rows of `lessons/figures.tsv`),
//! re-measured on lavapipe at 640×360 against the ray tracer. A printed figure may be
//! off by at most one unit of its last digit (`Figure::tolerance`): the text is then
//! true to its rounding, and a change that moves a figure further fails here, with
//! the table to paste. `SHADOWLAB_UPDATE_FIGURES=1` writes the measured table instead.

mod common;

use common::{gpu, save, state};
use shadowlab::course::lesson::State;
use shadowlab::course::lessons::find;
use shadowlab::course::lessons::soft_shadows::area_light;
use shadowlab::course::measure::{measure, measure_soft, measure_stage};
use shadowlab::course::shader_edit::{compile, lesson_shader, suggested_edits};
use shadowlab::course::stage::Stage;
use shadowlab::course::text_figures::{figures, Figure, Metric, TABLE};
use shadowlab::gpu::{Gpu, Target};
use shadowlab::truth::area::REFERENCE_SAMPLES;

const W: u32 = 640;
const H: u32 = 360;

/// The row's lesson, its state, and the shader edit it applies (if any).
fn setup(gpu: &Gpu, f: &Figure) -> (State, Option<String>) {
    let pairs = f.pairs();
    if let Some(technique) = f.lesson.strip_prefix("overview/") {
        let overview = state(gpu, "overview", &pairs);
        let desc = find(technique).expect("a technique");
        let tile = desc.tile_state(&overview, gpu.max_texture_size()).expect("an overview tile");
        return (tile, None);
    }
    if let Some((id, edit)) = f.lesson.split_once("/edit:") {
        let desc = find(id).expect("a lesson");
        let n: usize = edit.parse().expect("edit:N");
        let edit = suggested_edits(desc.raw_text(shadowlab::i18n::Lang::En))
            .into_iter()
            .nth(n)
            .unwrap_or_else(|| panic!("{}: no suggested edit {n}", f.key));
        let source = lesson_shader(desc).expect("a shader").source;
        let edited = edit.apply(source).unwrap_or_else(|| panic!("{}: the edit does not apply", f.key));
        let mut all: Vec<(&str, &str)> =
            edit.settings.iter().map(|(k, v)| (k.as_str(), v.as_str())).collect();
        all.extend(pairs);
        return (state(gpu, id, &all), Some(edited));
    }
    (state(gpu, &f.lesson, &pairs), None)
}

fn measured(gpu: &Gpu, f: &Figure) -> f64 {
    let (s, edited) = setup(gpu, f);
    let stage = match &edited {
        Some(source) => {
            let lesson =
                pollster::block_on(compile(gpu, s.desc(), source)).unwrap_or_else(|p| panic!("{p:?}"));
            Stage::with_lesson(gpu, s.clone(), lesson)
        }
        None => Stage::with_state(gpu, s.clone()),
    };
    if f.metric == Metric::Overdraw {
        let mut stage = stage;
        let target = Target::new(gpu, W, H).unwrap();
        stage.render(gpu, &target);
        let timings = stage.timings();
        return timings.iter().find(|(k, _)| *k == "overdraw").map(|(_, v)| *v).expect("an overdraw figure");
    }
    if f.metric.is_soft() {
        assert!(
            edited.is_none() && f.lesson == "soft-shadows",
            "{}: soft metrics are the soft-shadows lesson's",
            f.key
        );
        let m = measure_soft(gpu, s, (W, H), area_light, REFERENCE_SAMPLES, f.on).unwrap();
        assert!(m.stats.covered > 20_000, "{}: the scene must be in view, not a black canvas", f.key);
        return 100.0
            * match f.metric {
                Metric::SoftPenumbra => m.stats.penumbra_error,
                Metric::SoftBias => m.stats.penumbra_bias,
                _ => m.stats.umbra_bright,
            };
    }
    let m = match edited {
        Some(_) => measure_stage(gpu, stage, W, H, f.on).unwrap(),
        None => measure(gpu, s, W, H, f.on).unwrap(),
    };
    save(&format!("figure-{}", f.key), &m);
    assert!(m.stats.covered > 20_000, "{}: the scene must be in view, not a black canvas", f.key);
    let share = |n: usize| 100.0 * n as f64 / m.stats.covered as f64;
    match f.metric {
        Metric::Agreement => 100.0 * m.stats.agreement(),
        Metric::Error => share(m.stats.covered - m.stats.agree),
        Metric::FalseShadow => share(m.stats.false_shadow),
        Metric::MissedShadow => share(m.stats.missed_shadow),
        Metric::Overdraw | Metric::SoftPenumbra | Metric::SoftBias | Metric::SoftUmbraBright => {
            unreachable!()
        }
    }
}

#[test]
fn every_quoted_figure_is_what_the_lesson_measures() {
    let gpu = gpu();
    let all: Vec<&Figure> = figures().iter().collect();
    // The rows are measured on as many threads as there are cores (up to 4): the ray
    // tracer is single-threaded, and most of each row's time. In a fresh clone's run
    // on two cores the test took 103 s, on one thread 145 s. Each row has its own
    // Stage; they share the device.
    let next = std::sync::atomic::AtomicUsize::new(0);
    let values = std::sync::Mutex::new(vec![f64::NAN; all.len()]);
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get()).clamp(1, 4);
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some(f) = all.get(i) else { break };
                let value = measured(&gpu, f);
                values.lock().unwrap()[i] = value;
            });
        }
    });
    let values = values.into_inner().unwrap();
    let mut off = Vec::new();
    let mut rows = Vec::new();
    for (f, &value) in all.into_iter().zip(&values) {
        eprintln!(
            "{:<18} printed {:>8}  measured {value:.4}",
            f.key,
            f.printed(f.value, shadowlab::i18n::Lang::En)
        );
        if (value - f.value).abs() > f.tolerance() + 1e-9 {
            off.push(format!("{}: the texts print {}, measured {value:.4}", f.key, f.value));
        }
        rows.push((f.key.clone(), f.row(value)));
    }
    // The measured table: the same lines, the values replaced.
    let table: String = TABLE
        .lines()
        .map(|line| {
            let key = line.split('\t').next().unwrap_or("");
            rows.iter()
                .find(|(k, _)| k == key && !line.starts_with('#'))
                .map_or(line.to_string(), |(_, r)| r.clone())
        })
        .map(|l| l + "\n")
        .collect();
    if std::env::var_os("SHADOWLAB_UPDATE_FIGURES").is_some() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/lessons/figures.tsv");
        std::fs::write(path, &table).unwrap();
        eprintln!("wrote {path}");
        return;
    }
    assert!(
        off.is_empty(),
        "{} figure(s) off by more than their rounding:\n{}\n\nthe measured table (SHADOWLAB_UPDATE_FIGURES=1 writes it):\n{table}",
        off.len(),
        off.join("\n")
    );
}
