//! The CLI's commands that render: each lesson's picture, thumbnails, the decks'
//! stills, exercises, the benchmark and the comparison of every technique against
//! the ray tracer, all on a headless GPU.

use super::*;

/// `shadowlab compare`: every technique on the overview's state, timed and measured
/// against the ray tracer through `measure` (the tests' code path).
pub fn compare(settings: &[(String, String)], frames: usize, (w, h): (u32, u32)) -> anyhow::Result<()> {
    let gpu = headless_gpu()?;
    let overview = state_from(&gpu, lessons::comparison().id, settings)?;
    let target = Target::new(&gpu, w, h).map_err(|e| usage(format!("--size: {e}")))?;
    say!(
        "# adapter: {} ({:?}); size {w}x{h}; frame_ms = median of {frames} frames, render + GPU wait",
        gpu.adapter_info.name,
        gpu.adapter_info.backend
    );
    for desc in lessons::techniques() {
        let id = desc.id;
        let Some(state) = desc.tile_state(&overview, gpu.max_texture_size()) else { continue };
        let m = crate::course::measure::measure(&gpu, state.clone(), w, h, None)?;
        let mut stage = Stage::with_state(&gpu, state);
        let frame_ms = time_frames(&gpu, &mut stage, &target, frames, false);
        let pct = |n: usize| 100.0 * n as f64 / m.stats.covered.max(1) as f64;
        say!(
            "compare technique={id} res={} frame_ms={frame_ms:.2} error_pct={:.3} false_shadow_pct={:.3} missed_shadow_pct={:.3} covered={}",
            stage.state.resolution().map_or(0, |(_, res)| res),
            pct(m.stats.covered - m.stats.agree),
            pct(m.stats.false_shadow),
            pct(m.stats.missed_shadow),
            m.stats.covered
        );
    }
    Ok(())
}

/// A lesson's own subcommand (`shadowlab tradeoff`, the overview's), run on the
/// lesson's state with `settings`, writing `format` (the parser's reading of `out`): the file is opened first, so an unwritable path
/// fails before the work.
pub fn lesson_command_run(
    lesson: &str,
    settings: &[(String, String)],
    size: (u32, u32),
    out: &std::path::Path,
    format: &'static str,
) -> anyhow::Result<()> {
    let desc = lessons::find(lesson).context("a lesson checked by the parser")?;
    let command = desc.command.as_ref().context("a lesson command checked by the parser")?;
    let mut file = std::fs::File::create(out)
        .map_err(|e| usage(format!("--out: cannot write `{}`: {e}", out.display())))?;
    let gpu = headless_gpu()?;
    let state = state_from(&gpu, desc.id, settings)?;
    let run = crate::course::command::Run { size, format, settings: settings.to_vec() };
    let output = (command.run)(&gpu, &state, &run).map_err(anyhow::Error::msg)?;
    use std::io::Write as _;
    file.write_all(output.text.as_bytes()).with_context(|| format!("writing {}", out.display()))?;
    eprintln!("{}: {} -> {}", command.name, output.summary, out.display());
    Ok(())
}

/// Set when the GPU reported an error the command did not catch (wgpu would
/// otherwise panic); [`run`] then fails with exit code 1 instead of a crash.
pub(super) static GPU_FAILED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

pub fn headless_gpu() -> anyhow::Result<Gpu> {
    let gpu = pollster::block_on(Gpu::headless()).context("cannot render")?;
    gpu.device.on_uncaptured_error(std::sync::Arc::new(|e| {
        eprintln!("error: the GPU reported: {e}");
        GPU_FAILED.store(true, std::sync::atomic::Ordering::SeqCst);
    }));
    Ok(gpu)
}

/// The pair `--model FILE` becomes among a command's settings.
pub const MODEL_FILE: &str = "model-file";

/// A model file's triangles, or the loader's sentence as a usage error.
pub fn load_model_file(path: &str) -> anyhow::Result<std::sync::Arc<crate::truth::model::Model>> {
    let bytes = std::fs::read(path).map_err(|e| usage(format!("--model {path}: cannot read it: {e}")))?;
    let name =
        std::path::Path::new(path).file_name().map_or(path.into(), |n| n.to_string_lossy().into_owned());
    let model =
        crate::truth::model::gltf::load(&name, &bytes).map_err(|e| usage(format!("--model {path}: {e}")))?;
    if let Some(note) = &model.note {
        eprintln!("note: {name}: {note}");
    }
    Ok(std::sync::Arc::new(model))
}

/// Key=value settings onto a state, all or nothing: `--model FILE` first (so its
/// placement keys find it), then the rest. The notes say what was adjusted.
pub fn apply_settings(state: &mut State, settings: &[(String, String)]) -> anyhow::Result<Vec<String>> {
    let mut next = state.clone();
    let mut notes = Vec::new();
    if let Some((_, path)) = settings.iter().rev().find(|(k, _)| k == MODEL_FILE) {
        notes.extend(next.set_model(Some(load_model_file(path)?)).map_err(|e| usage(e.to_string()))?);
    }
    let rest = settings.iter().filter(|(k, _)| k != MODEL_FILE).map(|(k, v)| (k.as_str(), v.as_str()));
    notes.extend(next.apply_all(rest).map_err(|e| usage(e.to_string()))?);
    *state = next;
    Ok(notes)
}

/// Build a state from key=value settings; print notes about adjusted values.
pub fn state_from(gpu: &Gpu, lesson: &str, settings: &[(String, String)]) -> anyhow::Result<State> {
    let desc = lessons::find(lesson).ok_or_else(|| usage(format!("unknown lesson `{lesson}`")))?;
    let mut state = State::new(desc, gpu.max_texture_size());
    let notes = apply_settings(&mut state, settings)?;
    for note in notes {
        eprintln!("note: {note}");
    }
    if let Some(placed) = &state.model {
        placed
            .model
            .check_device(gpu.device.limits().max_buffer_size)
            .map_err(|e| usage(format!("--model: {e}")))?;
    }
    Ok(state)
}

pub fn render(args: &RenderArgs) -> anyhow::Result<()> {
    let gpu = headless_gpu()?;
    let state = state_from(&gpu, &args.lesson, &args.settings)?;
    let (w, h) = args.size;
    let target = Target::new(&gpu, w, h).map_err(|e| usage(format!("--size: {e}")))?;
    let mut stage = match &args.shader {
        None => Stage::with_state(&gpu, state),
        Some(path) => Stage::with_lesson(&gpu, state.clone(), edited_lesson(&gpu, state.desc(), path)?),
    };
    stage.render(&gpu, &target);
    let mut color = read_texture_rgba8(&gpu, &target.color)?;
    // The soft-shadows heatmap: the signed error against the area light's truth,
    // traced at the image's size (as the app paints it over the view, from its probe).
    if stage.desc().heatmap_on(&stage.state) {
        let mask = read_texture_rgba8(&gpu, target.mask()?)?;
        let state = stage.state.clone();
        let truth = crate::truth::reference::Truth::trace(state.tracer(stage.scene(&gpu), w, h));
        color = crate::truth::reference::soft_heatmap(&mask, &truth);
    }
    image::save_buffer(&args.out, &color, w, h, image::ColorType::Rgba8)
        .with_context(|| format!("writing {}", args.out.display()))?;
    if let Some(path) = &args.mask {
        let mask = read_texture_rgba8(&gpu, target.mask()?)?;
        let la: Vec<u8> = mask.chunks_exact(4).flat_map(|p| [p[0], if p[3] > 0 { 255 } else { 0 }]).collect();
        image::save_buffer(path, &la, w, h, image::ColorType::La8)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if args.scene.is_some() || args.glb.is_some() {
        let clip = stage.state.clip_from_world(w, h);
        let state = stage.state.clone();
        let scene = stage.scene(&gpu);
        let lights = crate::edges::export::lights(&state, scene);
        // The first light's position: a sun's is its stand-in far away.
        let light = lights.first().map_or(state.common.light, |l| glam::Vec3::from_array(l.position));
        let json = SceneJson::new(&args.lesson, scene, clip, light, lights, (w, h));
        if let Some(path) = &args.scene {
            std::fs::write(path, serde_json::to_string(&json)?)
                .with_context(|| format!("writing {}", path.display()))?;
        }
        if let Some(path) = &args.glb {
            std::fs::write(path, crate::edges::export::scene_glb(&json))
                .with_context(|| format!("writing {}", path.display()))?;
        }
    }
    Ok(())
}

/// The lesson built with the shader in `path`, or every problem with it.
fn edited_lesson(
    gpu: &Gpu,
    desc: &'static crate::course::lesson::LessonDesc,
    path: &std::path::Path,
) -> anyhow::Result<Box<dyn crate::course::lesson::Lesson>> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| usage(format!("--shader: cannot read {name}: {e}")))?;
    let problems = match crate::course::shader_edit::text_of(&bytes) {
        Err(problem) => vec![problem],
        Ok(text) => match pollster::block_on(crate::course::shader_edit::compile(gpu, desc, &text)) {
            Ok(lesson) => return Ok(lesson),
            Err(problems) => problems,
        },
    };
    Err(anyhow::Error::new(ShaderError(problems.iter().map(|p| p.render(&name)).collect())))
}

/// A lesson's thumbnail: its card's state rendered at [`THUMBNAIL_SIZE`], RGBA8.
pub fn render_thumbnail(
    gpu: &Gpu,
    desc: &'static crate::course::lesson::LessonDesc,
) -> anyhow::Result<Vec<u8>> {
    let (w, h) = crate::course::lesson::THUMBNAIL_SIZE;
    let mut state = State::new(desc, gpu.max_texture_size());
    state
        .apply_all(crate::course::lesson::query_pairs(desc.card.thumbnail))
        .with_context(|| format!("{}: the thumbnail's state", desc.id))?;
    let target = Target::new(gpu, w, h)?;
    let mut stage = Stage::with_state(gpu, state);
    // Slow work (a bake) finishes first: the CLI has no frame budget.
    stage.render(gpu, &target);
    Ok(read_texture_rgba8(gpu, &target.color)?)
}

/// The UI language of the command line: `LANG=ru…` gives Russian.
pub(super) fn lang_of_env() -> Lang {
    match std::env::var("LANG") {
        Ok(l) if l.starts_with("ru") => Lang::Ru,
        _ => Lang::En,
    }
}

/// The truth's figures for `state` at [`crate::state::exercise::CHECK_SIZE`]: what a check decides on.
pub fn exercise_figures(gpu: &Gpu, state: State) -> anyhow::Result<crate::state::exercise::Figures> {
    let (w, h) = crate::state::exercise::CHECK_SIZE;
    let m = crate::course::measure::measure(gpu, state, w, h, None)?;
    Ok(crate::state::exercise::Figures::of(&m.stats))
}

/// `shadowlab exercise`: list the lesson's exercises, or check one in a state.
pub(super) fn exercise(
    lesson: &str,
    check: Option<usize>,
    answer: Option<usize>,
    settings: &[(String, String)],
    lang: Lang,
) -> anyhow::Result<()> {
    let desc = lessons::find(lesson).expect("checked by the parser");
    let Some(n) = check else {
        if desc.exercises.is_empty() {
            say!("{lesson} has no exercises");
        }
        for (i, ex) in desc.exercises.iter().enumerate() {
            say!("{}. {}", i + 1, ex.goal.get(lang));
            if let crate::state::exercise::Check::Predict { options, .. } = ex.check {
                for (k, option) in options.iter().enumerate() {
                    say!("   {}) {}", k + 1, option.get(lang));
                }
            }
            say!("   (try: --set {})", ex.solution.replace('&', " --set "));
        }
        return Ok(());
    };
    let ex = desc
        .exercises
        .get(n - 1)
        .ok_or_else(|| usage(format!("--check {n}: {lesson} has {} exercises", desc.exercises.len())))?;
    if let crate::state::exercise::Check::Predict { options, answer: right } = ex.check {
        let Some(k) = answer else {
            return Err(usage(format!(
                "exercise {n} is a question: answer it with --answer 1..{}",
                options.len()
            )));
        };
        let option = options.get(k - 1).ok_or_else(|| usage(format!("--answer: 1..{}", options.len())))?;
        let right_option = options[right].get(lang);
        say!(
            "exercise lesson={lesson} n={n} answer={k} right={} answer_is={}",
            if k - 1 == right { "yes" } else { "no" },
            right + 1
        );
        say!("{}: {right_option}. {}", option.get(lang), ex.hint.get(lang));
        return Ok(());
    }
    // A pixel exercise is decided at the pinned pixel (`--set inspect=X,Y`,
    // fractions of the view), explained at the CLI inspector's view size.
    let pin_key = crate::course::inspect::PIN_KEY;
    let (pins, settings): (Vec<_>, Vec<_>) = settings.iter().cloned().partition(|(k, _)| k == pin_key);
    let settings = &settings[..];
    if ex.is_pixel() {
        let Some((_, text)) = pins.last() else {
            return Err(usage(format!(
                "exercise {n} asks for a pixel: pin it with --set inspect=X,Y (fractions of the view)"
            )));
        };
        let pick = crate::course::inspect::Pick::parse(text).map_err(usage)?;
        let mut state = State::new(desc, u32::MAX);
        for note in apply_settings(&mut state, settings)? {
            eprintln!("note: {note}");
        }
        let scene = desc.scene_of(&state);
        let inspection = crate::course::inspect::inspect(&state, &scene, pick, EXERCISE_VIEW);
        let met = ex.met_at(&state, &inspection);
        say!(
            "exercise lesson={lesson} n={n} met={} pixel={},{} verdict={}",
            if met { "yes" } else { "no" },
            inspection.pixel.0,
            inspection.pixel.1,
            inspection.verdict.key()
        );
        say!("{}", if met { crate::state::exercise::MET.get(lang) } else { ex.hint.get(lang) });
        return Ok(());
    }
    let gpu = headless_gpu()?;
    let state = state_from(&gpu, lesson, settings)?;
    let figures = exercise_figures(&gpu, state.clone())?;
    let met = ex.met(&state, &figures);
    say!(
        "exercise lesson={lesson} n={n} met={} agreement_pct={:.2} false_shadow_pct={:.2} missed_shadow_pct={:.2} coverage_mismatch_pct={:.2}",
        if met { "yes" } else { "no" },
        figures.agreement * 100.0,
        figures.false_shadow * 100.0,
        figures.missed_shadow * 100.0,
        figures.coverage_mismatch * 100.0,
    );
    say!("{}", if met { crate::state::exercise::MET.get(lang) } else { ex.hint.get(lang) });
    Ok(())
}

/// A live slide's still for the print view: the lesson with every step of the slide
/// shown, at [`crate::edges::deck::STILL_SIZE`], RGBA8.
pub fn render_still(gpu: &Gpu, live: &crate::edges::deck::Live) -> anyhow::Result<Vec<u8>> {
    let (w, h) = crate::edges::deck::STILL_SIZE;
    let mut state = State::new(live.lesson, gpu.max_texture_size());
    let query = live.final_state();
    state
        .apply_all(crate::course::lesson::query_pairs(&query))
        .with_context(|| format!("{}: the slide's state {query}", live.lesson.id))?;
    let target = Target::new(gpu, w, h)?;
    let mut stage = Stage::with_state(gpu, state);
    stage.render(gpu, &target);
    Ok(read_texture_rgba8(gpu, &target.color)?)
}

/// `shadowlab stills --out DIR`: DIR/slide-NN.png for every live slide of the decks
/// (both languages show the same states; the Russian deck is read).
pub fn stills(out: &std::path::Path) -> anyhow::Result<()> {
    let deck = crate::edges::deck::deck(Lang::Ru).map_err(anyhow::Error::msg)?;
    let gpu = headless_gpu()?;
    let (w, h) = crate::edges::deck::STILL_SIZE;
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    for (i, slide) in deck.slides.iter().enumerate() {
        let Some(live) = &slide.live else { continue };
        let path = out.join(crate::edges::deck::still_name(i + 1));
        save_png(&path, &render_still(&gpu, live)?, w, h)?;
        say!("{} {} bytes", path.display(), std::fs::metadata(&path)?.len());
    }
    Ok(())
}

/// `shadowlab thumbnails --out DIR`: DIR/<id>/thumbnail.png for every lesson.
pub fn thumbnails(out: &std::path::Path) -> anyhow::Result<()> {
    let gpu = headless_gpu()?;
    let (w, h) = crate::course::lesson::THUMBNAIL_SIZE;
    for desc in LESSONS {
        let pixels = render_thumbnail(&gpu, desc)?;
        let dir = out.join(desc.id);
        std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
        let path = dir.join("thumbnail.png");
        save_png(&path, &pixels, w, h)?;
        say!("{} {} bytes", path.display(), std::fs::metadata(&path)?.len());
    }
    Ok(())
}

/// An opaque RGBA8 image as a small RGB PNG (best compression, adaptive filters).
pub fn save_png(path: &std::path::Path, rgba: &[u8], w: u32, h: u32) -> anyhow::Result<()> {
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    use image::ImageEncoder;
    let rgb: Vec<u8> = rgba.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect();
    let file = std::fs::File::create(path).with_context(|| format!("writing {}", path.display()))?;
    PngEncoder::new_with_quality(std::io::BufWriter::new(file), CompressionType::Best, FilterType::Adaptive)
        .write_image(&rgb, w, h, image::ExtendedColorType::Rgb8)
        .with_context(|| format!("writing {}", path.display()))
}

/// `shadowlab shader`: the lesson's own WGSL, with the prelude first if asked.
pub fn shader(lesson: &str, with_prelude: bool) -> anyhow::Result<()> {
    let desc = lessons::find(lesson).ok_or_else(|| usage(format!("unknown lesson `{lesson}`")))?;
    let shader = crate::course::shader_edit::lesson_shader(desc).ok_or_else(|| {
        usage(format!("the lesson `{lesson}` has no shader of its own (it shows the others')"))
    })?;
    if with_prelude {
        say_raw!("{}", shader.full_source());
    } else {
        say_raw!("{}", shader.source);
    }
    Ok(())
}

pub fn lessons() {
    for desc in LESSONS {
        say!("{}", desc.describe());
    }
}

/// Median wall time of `frames` frames, each rendered and waited for. With
/// `moving`, the light steps back and forth every frame, so the lesson redoes
/// whatever depends on it (visibility, projections, bakes).
pub fn time_frames(gpu: &Gpu, stage: &mut Stage, target: &Target, frames: usize, moving: bool) -> f64 {
    let light = stage.state.common.light;
    let mut times = Vec::with_capacity(frames);
    for i in 0..frames + 3 {
        if moving {
            // A typed change, so what follows the light (a re-bake) follows it here too.
            let moved = light + glam::Vec3::X * if i % 2 == 0 { 0.05 } else { -0.05 };
            if let Err(e) = stage.state.change(crate::course::state::Change::Light(moved)) {
                log::warn!("bench: cannot move the light: {e}");
            }
        }
        if i == frames + 2 {
            // The timer reads one frame back at a time (the first one's is waiting):
            // take it, so the last frame's is read. Only the last frame pays for that.
            if let Some(timer) = &target.timer {
                timer.poll();
            }
        }
        let start = Instant::now();
        stage.render(gpu, target);
        if let Err(e) = gpu.device.poll(wgpu::PollType::wait_indefinitely()) {
            log::error!("bench: waiting for the GPU: {e}");
        }
        if i >= 3 {
            times.push(start.elapsed().as_secs_f64() * 1e3); // first three frames warm caches and pipelines
        }
    }
    // The last frame's pass times: its own wait above has mapped them.
    if let Some(timer) = &target.timer {
        timer.poll();
    }
    // The light we started from was valid, so this only puts it back.
    let _ = stage.state.change(crate::course::state::Change::Light(light));
    crate::ui::bench::median(&mut times)
}

/// `shader`: draw the lesson with this WGSL instead of its own (an edit timed
/// against the lesson's shader, one change at a time).
pub fn bench(
    lesson: Option<&str>,
    frames: usize,
    (w, h): (u32, u32),
    shader: Option<&std::path::Path>,
    model: Option<&str>,
) -> anyhow::Result<()> {
    let model = model.map(load_model_file).transpose()?;
    let gpu = headless_gpu()?;
    let target = Target::new(&gpu, w, h).map_err(|e| usage(format!("--size: {e}")))?;
    say!(
        "# adapter: {} ({:?}, {})",
        gpu.adapter_info.name,
        gpu.adapter_info.backend,
        gpu.adapter_info.driver
    );
    for desc in LESSONS.iter().filter(|d| lesson.is_none_or(|l| l == d.id)) {
        let mut stage = Stage::new(&gpu, desc);
        if let Some(model) = &model {
            if !desc.models {
                say!("# {}: draws its own scene, not the model", desc.id);
                continue;
            }
            stage.state.set_model(Some(model.clone())).map_err(|e| usage(e.to_string()))?;
        }
        if let Some(path) = shader {
            stage.set_lesson(edited_lesson(&gpu, desc, path)?);
        }
        // Every frame drawn whole, as a changed one is (the overview keeps unchanged tiles).
        stage.redraw = true;
        let (default, cap) = (stage.state.resolution(), stage.state.resolution_cap().unwrap_or(1));
        let resolutions: Vec<u32> = match default {
            None => vec![0],
            Some((_, res)) if desc.bench_res.is_empty() => vec![res, cap],
            Some(_) => desc.bench_res.iter().map(|r| (*r).min(cap)).collect(),
        };
        let variants: Vec<&str> =
            if desc.bench_states.is_empty() { vec![""] } else { desc.bench_states.to_vec() };
        for (res, variant) in resolutions.iter().flat_map(|r| variants.iter().map(move |v| (*r, *v))) {
            if !variant.is_empty() {
                let model = stage.state.model.take();
                stage.state = crate::course::lesson::State::new(desc, gpu.max_texture_size());
                stage.state.model = model;
                stage.state.apply_all(crate::course::lesson::query_pairs(variant))?;
            }
            if let Some((spec, _)) = default {
                stage.state.set_value(spec.key, crate::state::params::Value::Int(res as i32));
            }
            let median_ms = time_frames(&gpu, &mut stage, &target, frames, false);
            let moving_ms = time_frames(&gpu, &mut stage, &target, frames, true);
            let mut extra: String = stage.timings().iter().map(|(k, v)| format!(" {k}={v:.2}")).collect();
            let times = stage.frame_times(&target);
            if let Some(gpu_ms) = times.gpu_total() {
                extra.push_str(&format!(" gpu_ms={gpu_ms:.2}"));
            }
            if !variant.is_empty() {
                // Each pass's GPU time, where the device times passes.
                let passes: Vec<String> = times
                    .gpu
                    .iter()
                    .flatten()
                    .map(|(label, ms)| format!("{}:{ms:.3}", slug(label.en)))
                    .collect();
                extra = format!(
                    " state={variant}{extra} passes={}",
                    if passes.is_empty() { "-".into() } else { passes.join(",") }
                );
            }
            // The pixel inspector's CPU time for one pinned pixel of this state
            // (what a change costs on top of its frame while a pixel is pinned): the
            // median over nine pins spread over the view, once each after one to
            // warm what the inspector keeps between explanations.
            if desc.inspect.is_some() {
                let scene = stage.scene(&gpu).clone();
                let pins = [0.2f32, 0.5, 0.8]
                    .into_iter()
                    .flat_map(|y| [0.2f32, 0.5, 0.8].map(|x| crate::course::inspect::Pick { x, y }));
                let explain = |pick| crate::course::inspect::inspect(&stage.state, &scene, pick, (w, h));
                std::hint::black_box(explain(crate::course::inspect::Pick { x: 0.5, y: 0.5 }));
                let mut times: Vec<f64> = pins
                    .map(|pick| {
                        let start = Instant::now();
                        std::hint::black_box(explain(pick));
                        start.elapsed().as_secs_f64() * 1e3
                    })
                    .collect();
                times.sort_by(f64::total_cmp);
                extra.push_str(&format!(" inspect_ms={:.2}", times[times.len() / 2]));
            }
            say!("bench lesson={} res={res} size={w}x{h} median_ms={median_ms:.2} moving_light_ms={moving_ms:.2} frames={frames}{extra}", desc.id);
        }
    }
    Ok(())
}

/// The models `bench --scaling` grows the scene with: the torus knot at about 10k,
/// 100k and 1M triangles.
pub const SCALING_MODELS: [&str; 3] = ["knot", "knot-100k", "knot-1m"];

/// `shadowlab bench --scaling`: each technique's frame with the knot in place of
/// the occluders at each size of [`SCALING_MODELS`] (the light still, and moving,
/// which re-does what follows the light: silhouettes and volumes, per-vertex
/// visibility, a re-bake), then the exponent of its growth, k in time ∝ n^k, fitted
/// over the three sizes in log-log (1: linear in the triangles; near 0: the cost is
/// elsewhere, in the pixels).
pub fn scaling(
    frames: usize,
    (w, h): (u32, u32),
    lesson: Option<&str>,
    compute: Option<bool>,
) -> anyhow::Result<()> {
    if let Some(id) = lesson.filter(|id| !lessons::techniques().any(|d| d.id == *id)) {
        let ids: Vec<&str> = lessons::techniques().map(|d| d.id).collect();
        return Err(usage(format!(
            "bench --scaling --lesson {id}: not a technique; techniques: {}",
            ids.join(", ")
        )));
    }
    let mut gpu = headless_gpu()?;
    // Compute shaders where the device has them (even a CPU's), or not (as on WebGL2).
    if let Some(compute) = compute {
        gpu.compute = compute && gpu.can_compute;
    }
    let target = Target::new(&gpu, w, h).map_err(|e| usage(format!("--size: {e}")))?;
    say!(
        "# adapter: {} ({:?}, {}); compute shaders {}; the torus knot at each size in place of the occluders",
        gpu.adapter_info.name,
        gpu.adapter_info.backend,
        gpu.adapter_info.driver,
        if gpu.compute { "used" } else { "not used" }
    );
    let models: Vec<_> = SCALING_MODELS
        .iter()
        .map(|name| crate::truth::model::samples::get(name).map_err(|e| anyhow::anyhow!(e)))
        .collect::<anyhow::Result<_>>()?;
    // The ray tracer's BVH of each model (the truth the lessons are checked against),
    // built in the steps the probe's `Tracer::rows(4)` takes: the whole build, and
    // the longest step, which is what a page's frame waits for.
    if lesson.is_none() {
        let step = 4 * crate::truth::reference::BUILD_WORK_PER_ROW;
        for model in &models {
            let triangles: Vec<[glam::Vec3; 3]> = model.triangles().collect();
            let n = triangles.len();
            let start = Instant::now();
            let mut build = crate::truth::raycast::BvhBuild::new(triangles);
            let (mut steps, mut longest) = (0, 0.0f64);
            loop {
                let t = Instant::now();
                let done = build.step(step);
                longest = longest.max(t.elapsed().as_secs_f64() * 1e3);
                steps += 1;
                if done {
                    break;
                }
            }
            let _bvh = build.finish();
            let build_ms = start.elapsed().as_secs_f64() * 1e3;
            say!("scaling bvh triangles={n} build_ms={build_ms:.1} steps={steps} longest_step_ms={longest:.2} step_triangles={step}");
        }
    }
    for desc in lessons::techniques().filter(|d| lesson.is_none_or(|id| d.id == id)) {
        let mut points = Vec::new();
        for model in &models {
            let mut stage = Stage::new(&gpu, desc);
            stage.state.set_model(Some(model.clone())).map_err(|e| usage(e.to_string()))?;
            stage.redraw = true;
            let start = Instant::now();
            stage.render(&gpu, &target);
            let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
            let first_ms = start.elapsed().as_secs_f64() * 1e3;
            let still_ms = time_frames(&gpu, &mut stage, &target, frames, false);
            let moving_ms = time_frames(&gpu, &mut stage, &target, frames, true);
            let mut gpu_ms =
                stage.frame_times(&target).gpu_total().map_or(String::new(), |g| format!(" gpu_ms={g:.2}"));
            // The lesson's own figures (the light map's bake and atlas times and bytes).
            gpu_ms.extend(stage.timings().iter().map(|(k, v)| format!(" {k}={v:.2}")));
            let n = model.triangle_count();
            say!(
                "scaling technique={} triangles={n} size={w}x{h} first_frame_ms={first_ms:.1} median_ms={still_ms:.2} moving_light_ms={moving_ms:.2}{gpu_ms} frames={frames}",
                desc.id
            );
            points.push((n as f64, still_ms, moving_ms));
        }
        let k = |pick: fn(&(f64, f64, f64)) -> f64| {
            growth_exponent(&points.iter().map(|p| (p.0, pick(p))).collect::<Vec<_>>())
        };
        say!(
            "scaling technique={} exponent_still={:.2} exponent_moving={:.2} (time ∝ triangles^k, 10k to 1M)",
            desc.id,
            k(|p| p.1),
            k(|p| p.2)
        );
    }
    Ok(())
}

/// The least-squares slope of ln(time) against ln(n).
pub fn growth_exponent(points: &[(f64, f64)]) -> f64 {
    let logs: Vec<(f64, f64)> =
        points.iter().filter(|p| p.0 > 0.0 && p.1 > 0.0).map(|p| (p.0.ln(), p.1.ln())).collect();
    let count = logs.len() as f64;
    let (mx, my) =
        (logs.iter().map(|p| p.0).sum::<f64>() / count, logs.iter().map(|p| p.1).sum::<f64>() / count);
    let sxx: f64 = logs.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = logs.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    if sxx > 0.0 {
        sxy / sxx
    } else {
        f64::NAN
    }
}

/// A pass's label as one token of a bench line: lowercase words joined by `-`
/// (`light: depth and depth²` → `light-depth-and-depth²`).
fn slug(label: &str) -> String {
    let words: Vec<String> = label
        .split(|c: char| !c.is_alphanumeric() && c != '²')
        .filter(|w| !w.is_empty())
        .map(str::to_lowercase)
        .collect();
    words.join("-")
}

/// The view size `shadowlab inspect` and `shadowlab exercise` explain a pixel in
/// by default (a pin is a fraction of the view, so any size finds the same spot).
pub const EXERCISE_VIEW: (u32, u32) = (640, 360);

/// `shadowlab inspect`: one pixel explained, on the CPU (no GPU needed), as
/// `key=value` lines or one JSON object.
pub fn inspect(
    lesson: &str,
    pixel: (u32, u32),
    size: (u32, u32),
    settings: &[(String, String)],
    json: bool,
) -> anyhow::Result<()> {
    let desc = lessons::find(lesson).context("a lesson checked by parse")?;
    let mut state = State::new(desc, u32::MAX);
    for note in apply_settings(&mut state, settings)? {
        eprintln!("note: {note}");
    }
    let scene = desc.scene_of(&state);
    let pick = crate::course::inspect::Pick::at_pixel(pixel, size).context("a pixel checked by parse")?;
    let inspection = crate::course::inspect::inspect(&state, &scene, pick, size);
    let pairs = inspection.pairs();
    if json {
        let mut object = serde_json::Map::new();
        for (key, value) in pairs {
            match object.get_mut(key) {
                // Repeated keys (taps, crossings, vertices) become arrays, in order.
                Some(serde_json::Value::Array(items)) => items.push(value.into()),
                Some(first) => *first = serde_json::Value::Array(vec![first.take(), value.into()]),
                None => {
                    object.insert(key.to_string(), value.into());
                }
            }
        }
        say!("{}", serde_json::Value::Object(object));
    } else {
        for (key, value) in pairs {
            say!("{key}={value}");
        }
    }
    Ok(())
}
