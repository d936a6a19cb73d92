//! The command line: `shadowlab lessons | shader | render | bench | compare | app`.
//! Bad arguments print one line and exit with code 2 (a shader that does not work,
//! one line per problem); no GPU adapter exits with 1.

use crate::course::lesson::State;
use crate::course::lessons::{self, LESSONS};
use crate::course::stage::Stage;
use crate::edges::export::SceneJson;
use crate::gpu::{read_texture_rgba8, Gpu, Target};
use crate::i18n::Lang;
use anyhow::{bail, Context};
use std::path::PathBuf;
use std::time::Instant;

pub const USAGE: &str = "\
shadowlab: an interactive course on real-time shadows

usage:
  shadowlab [app] [--lesson ID] [--lang en|ru]   open the desktop app
  shadowlab lessons                              one line per lesson: id, then its --set keys
  shadowlab shader --lesson ID [--with-prelude]  print the lesson's WGSL (after the shared prelude)
  shadowlab render --lesson ID --out img.png [--light X,Y,Z] [--plane-normal X,Y,Z]
                   [--res N] [--camera X,Y,Z] [--size WxH] [--set key=value]...
                   [--mask mask.png] [--scene scene.json] [--shader FILE.wgsl]
  shadowlab thumbnails --out DIR                  each lesson's landing-page picture, DIR/<id>/thumbnail.png
                                                 (the committed ones: --out lessons)
  shadowlab stills --out DIR                      each live slide's picture for the decks' print view,
                                                 DIR/slide-NN.png (the committed ones: --out lessons/deck/stills)
  shadowlab exercise --lesson ID [--check N [--answer K]] [--light X,Y,Z] [--set key=value]...
  shadowlab exercise --states                    every exercise's solution and counter-example, JSON
                                                 the lesson's exercises; --check N: is exercise N met
                                                 in this state (against the ray tracer)? --answer K
                                                 answers question N with option K
  shadowlab bench [--lesson ID] [--frames N] [--size WxH]
                                                 median frame times, one line per case
  shadowlab compare [--light X,Y,Z] [--plane-normal X,Y,Z] [--res N] [--camera X,Y,Z]
                    [--size WxH] [--set key=value]... [--frames N]
                                                 each technique's time and error against the
                                                 ray tracer, one line each (keys: shadowlab lessons, overview)
";

/// A usage error: exit code 2.
#[derive(Debug)]
pub struct UsageError(pub String);

impl std::fmt::Display for UsageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}
impl std::error::Error for UsageError {}

fn usage(msg: impl Into<String>) -> anyhow::Error {
    anyhow::Error::new(UsageError(msg.into()))
}

/// An edited shader that does not work: one `FILE:LINE:COL: message` per problem,
/// printed as they are; exit code 2.
#[derive(Debug)]
pub struct ShaderError(pub Vec<String>);

impl std::fmt::Display for ShaderError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0.join("\n"))
    }
}
impl std::error::Error for ShaderError {}

/// What to do, parsed from the arguments.
#[derive(Debug, PartialEq)]
pub enum Command {
    App { lesson: Option<String>, lang: Lang },
    Lessons,
    Shader { lesson: String, with_prelude: bool },
    Thumbnails { out: PathBuf },
    Stills { out: PathBuf },
    ExerciseStates,
    Exercise { lesson: String, check: Option<usize>, answer: Option<usize>, settings: Vec<(String, String)> },
    Render(RenderArgs),
    Bench { lesson: Option<String>, frames: usize, size: (u32, u32) },
    Compare { settings: Vec<(String, String)>, frames: usize, size: (u32, u32) },
    Help,
}

#[derive(Debug, PartialEq, Default)]
pub struct RenderArgs {
    pub lesson: String,
    pub out: PathBuf,
    pub mask: Option<PathBuf>,
    pub scene: Option<PathBuf>,
    pub size: (u32, u32),
    /// Settings in the state's key=value form (light, normal, res, camera, lesson keys).
    pub settings: Vec<(String, String)>,
    /// A WGSL file drawn in place of the lesson's own shader.
    pub shader: Option<PathBuf>,
}

pub fn parse_size(text: &str) -> anyhow::Result<(u32, u32)> {
    let bad = || usage(format!("--size: expected WxH such as 1280x720, got `{text}`"));
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    let (w, h): (u32, u32) = (w.trim().parse().map_err(|_| bad())?, h.trim().parse().map_err(|_| bad())?);
    if w == 0 || h == 0 {
        return Err(usage(format!("--size: the image must be at least 1x1, got {w}x{h}")));
    }
    Ok((w, h))
}

pub fn parse(args: &[String]) -> anyhow::Result<Command> {
    let (sub, rest) = match args.first().map(String::as_str) {
        None => ("app", args),
        Some(a) if a.starts_with('-') && a != "--help" && a != "-h" => ("app", args),
        Some(a) => (a, &args[1..]),
    };
    let mut flags: Vec<(String, String)> = Vec::new();
    let mut rest = rest.iter();
    while let Some(flag) = rest.next() {
        if flag == "--help" || flag == "-h" {
            return Ok(Command::Help);
        }
        if flag == "--with-prelude" || flag == "--states" {
            flags.push((flag.clone(), String::new()));
            continue;
        }
        if !flag.starts_with("--") {
            return Err(usage(format!("unexpected argument `{flag}`; try `shadowlab --help`")));
        }
        let v = rest.next().ok_or_else(|| usage(format!("{flag} needs a value")))?;
        flags.push((flag.clone(), v.clone()));
    }
    let check_lesson = |id: &str| -> anyhow::Result<String> {
        lessons::find(id)
            .map(|d| d.id.to_string())
            .ok_or_else(|| usage(format!("unknown lesson `{id}`; lessons: {}", lessons::ids())))
    };
    let done = |flags: &Vec<(String, String)>| -> anyhow::Result<()> {
        match flags.first() {
            None => Ok(()),
            Some((f, _)) => {
                Err(usage(format!("unknown or repeated option `{f}` for `{sub}`; try `shadowlab --help`")))
            }
        }
    };
    let command = match sub {
        "help" | "--help" | "-h" => Command::Help,
        "lessons" => {
            done(&flags)?;
            Command::Lessons
        }
        "thumbnails" => {
            let out = take_flag(&mut flags, "--out").ok_or_else(|| usage("thumbnails needs --out DIR"))?;
            done(&flags)?;
            Command::Thumbnails { out: PathBuf::from(out) }
        }
        "exercise" if take_flag(&mut flags, "--states").is_some() => {
            done(&flags)?;
            Command::ExerciseStates
        }
        "exercise" => {
            let lesson = check_lesson(
                &take_flag(&mut flags, "--lesson").ok_or_else(|| usage("exercise needs --lesson ID"))?,
            )?;
            let number = |flag: &str, v: String| {
                v.parse::<usize>()
                    .ok()
                    .filter(|n| *n >= 1)
                    .ok_or_else(|| usage(format!("{flag}: expected a number from 1, got `{v}`")))
            };
            let check = take_flag(&mut flags, "--check").map(|v| number("--check", v)).transpose()?;
            let answer = take_flag(&mut flags, "--answer").map(|v| number("--answer", v)).transpose()?;
            if answer.is_some() && check.is_none() {
                return Err(usage("--answer needs --check N (the question it answers)"));
            }
            let settings = take_settings(&mut flags)?;
            done(&flags)?;
            Command::Exercise { lesson, check, answer, settings }
        }
        "stills" => {
            let out = take_flag(&mut flags, "--out").ok_or_else(|| usage("stills needs --out DIR"))?;
            done(&flags)?;
            Command::Stills { out: PathBuf::from(out) }
        }
        "shader" => {
            let lesson = check_lesson(
                &take_flag(&mut flags, "--lesson").ok_or_else(|| usage("shader needs --lesson ID"))?,
            )?;
            let with_prelude = take_flag(&mut flags, "--with-prelude").is_some();
            done(&flags)?;
            Command::Shader { lesson, with_prelude }
        }
        "app" => {
            let lesson = take_flag(&mut flags, "--lesson").map(|l| check_lesson(&l)).transpose()?;
            let lang = match take_flag(&mut flags, "--lang") {
                None => Lang::En,
                Some(code) => Lang::from_code(&code)
                    .ok_or_else(|| usage(format!("--lang: expected en or ru, got `{code}`")))?,
            };
            done(&flags)?;
            Command::App { lesson, lang }
        }
        "compare" => {
            let frames = take_frames(&mut flags)?;
            let size =
                take_flag(&mut flags, "--size").map(|s| parse_size(&s)).transpose()?.unwrap_or((640, 360));
            let settings = take_settings(&mut flags)?;
            done(&flags)?;
            Command::Compare { settings, frames, size }
        }
        "render" => {
            let lesson = check_lesson(
                &take_flag(&mut flags, "--lesson").ok_or_else(|| usage("render needs --lesson ID"))?,
            )?;
            let out = PathBuf::from(
                take_flag(&mut flags, "--out").ok_or_else(|| usage("render needs --out img.png"))?,
            );
            let mask = take_flag(&mut flags, "--mask").map(PathBuf::from);
            let scene = take_flag(&mut flags, "--scene").map(PathBuf::from);
            let shader = take_flag(&mut flags, "--shader").map(PathBuf::from);
            let size =
                take_flag(&mut flags, "--size").map(|s| parse_size(&s)).transpose()?.unwrap_or((1280, 720));
            let settings = take_settings(&mut flags)?;
            done(&flags)?;
            Command::Render(RenderArgs { lesson, out, mask, scene, size, settings, shader })
        }
        "bench" => {
            let lesson = take_flag(&mut flags, "--lesson").map(|l| check_lesson(&l)).transpose()?;
            let frames = take_frames(&mut flags)?;
            let size =
                take_flag(&mut flags, "--size").map(|s| parse_size(&s)).transpose()?.unwrap_or((1280, 720));
            done(&flags)?;
            Command::Bench { lesson, frames, size }
        }
        other => return Err(usage(format!("unknown command `{other}`; try `shadowlab --help`"))),
    };
    Ok(command)
}

fn take_flag(flags: &mut Vec<(String, String)>, name: &str) -> Option<String> {
    let i = flags.iter().position(|(f, _)| f == name)?;
    Some(flags.remove(i).1)
}

fn take_frames(flags: &mut Vec<(String, String)>) -> anyhow::Result<usize> {
    match take_flag(flags, "--frames") {
        None => Ok(30),
        Some(f) => f
            .parse::<usize>()
            .ok()
            .filter(|n| *n > 0)
            .ok_or_else(|| usage(format!("--frames: expected a positive number, got `{f}`"))),
    }
}

/// The state flags (`--light`, `--plane-normal`, `--res`, `--camera`, `--set k=v`) as key=value pairs.
fn take_settings(flags: &mut Vec<(String, String)>) -> anyhow::Result<Vec<(String, String)>> {
    let mut settings = Vec::new();
    for (flag, key) in
        [("--light", "light"), ("--plane-normal", "normal"), ("--res", "res"), ("--camera", "camera")]
    {
        if let Some(v) = take_flag(flags, flag) {
            settings.push((key.to_string(), v));
        }
    }
    while let Some(kv) = take_flag(flags, "--set") {
        let (k, v) =
            kv.split_once('=').ok_or_else(|| usage(format!("--set: expected key=value, got `{kv}`")))?;
        settings.push((k.trim().to_string(), v.trim().to_string()));
    }
    Ok(settings)
}

/// `shadowlab compare`: every technique on the overview's state, timed and measured
/// against the ray tracer through `measure` (the tests' code path).
pub fn compare(settings: &[(String, String)], frames: usize, (w, h): (u32, u32)) -> anyhow::Result<()> {
    let gpu = headless_gpu()?;
    let overview = state_from(&gpu, "overview", settings)?;
    let target = Target::new(&gpu, w, h).map_err(|e| usage(format!("--size: {e}")))?;
    println!(
        "# adapter: {} ({:?}); size {w}x{h}; frame_ms = median of {frames} frames, render + GPU wait",
        gpu.adapter_info.name, gpu.adapter_info.backend
    );
    for desc in lessons::techniques() {
        let id = desc.id;
        let Some(state) = desc.tile_state(&overview, gpu.max_texture_size()) else { continue };
        let m = crate::course::measure::measure(&gpu, state.clone(), w, h, None)?;
        let mut stage = Stage::with_state(&gpu, state);
        let frame_ms = time_frames(&gpu, &mut stage, &target, frames, false);
        let pct = |n: usize| 100.0 * n as f64 / m.stats.covered.max(1) as f64;
        println!(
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

/// Set when the GPU reported an error the command did not catch (wgpu would
/// otherwise panic); [`run`] then fails with exit code 1 instead of a crash.
static GPU_FAILED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

pub fn headless_gpu() -> anyhow::Result<Gpu> {
    let gpu = pollster::block_on(Gpu::headless()).context("cannot render")?;
    gpu.device.on_uncaptured_error(std::sync::Arc::new(|e| {
        eprintln!("error: the GPU reported: {e}");
        GPU_FAILED.store(true, std::sync::atomic::Ordering::SeqCst);
    }));
    Ok(gpu)
}

/// Build a state from key=value settings; print notes about adjusted values.
pub fn state_from(gpu: &Gpu, lesson: &str, settings: &[(String, String)]) -> anyhow::Result<State> {
    let desc = lessons::find(lesson).ok_or_else(|| usage(format!("unknown lesson `{lesson}`")))?;
    let mut state = State::new(desc, gpu.max_texture_size());
    let notes = state
        .apply_all(settings.iter().map(|(k, v)| (k.as_str(), v.as_str())))
        .map_err(|e| usage(e.to_string()))?;
    for note in notes {
        eprintln!("note: {note}");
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
    let color = read_texture_rgba8(&gpu, &target.color)?;
    image::save_buffer(&args.out, &color, w, h, image::ColorType::Rgba8)
        .with_context(|| format!("writing {}", args.out.display()))?;
    if let Some(path) = &args.mask {
        let mask = read_texture_rgba8(&gpu, target.mask()?)?;
        let la: Vec<u8> = mask.chunks_exact(4).flat_map(|p| [p[0], if p[3] > 0 { 255 } else { 0 }]).collect();
        image::save_buffer(path, &la, w, h, image::ColorType::La8)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if let Some(path) = &args.scene {
        let clip = stage.state.clip_from_world(w, h);
        let light = stage.state.common.light;
        let json = SceneJson::new(&args.lesson, stage.scene(&gpu), clip, light, w, h);
        std::fs::write(path, serde_json::to_string(&json)?)
            .with_context(|| format!("writing {}", path.display()))?;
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
fn lang_of_env() -> Lang {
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
fn exercise(
    lesson: &str,
    check: Option<usize>,
    answer: Option<usize>,
    settings: &[(String, String)],
    lang: Lang,
) -> anyhow::Result<()> {
    let desc = lessons::find(lesson).expect("checked by the parser");
    let Some(n) = check else {
        if desc.exercises.is_empty() {
            println!("{lesson} has no exercises");
        }
        for (i, ex) in desc.exercises.iter().enumerate() {
            println!("{}. {}", i + 1, ex.goal.get(lang));
            if let crate::state::exercise::Check::Predict { options, .. } = ex.check {
                for (k, option) in options.iter().enumerate() {
                    println!("   {}) {}", k + 1, option.get(lang));
                }
            }
            println!("   (try: --set {})", ex.solution.replace('&', " --set "));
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
        println!(
            "exercise lesson={lesson} n={n} answer={k} right={} answer_is={}",
            if k - 1 == right { "yes" } else { "no" },
            right + 1
        );
        println!("{}: {right_option}. {}", option.get(lang), ex.hint.get(lang));
        return Ok(());
    }
    let gpu = headless_gpu()?;
    let state = state_from(&gpu, lesson, settings)?;
    let figures = exercise_figures(&gpu, state.clone())?;
    let met = ex.met(&state, &figures);
    println!(
        "exercise lesson={lesson} n={n} met={} agreement_pct={:.2} false_shadow_pct={:.2} missed_shadow_pct={:.2} coverage_mismatch_pct={:.2}",
        if met { "yes" } else { "no" },
        figures.agreement * 100.0,
        figures.false_shadow * 100.0,
        figures.missed_shadow * 100.0,
        figures.coverage_mismatch * 100.0,
    );
    println!("{}", if met { crate::state::exercise::MET.get(lang) } else { ex.hint.get(lang) });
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
        println!("{} {} bytes", path.display(), std::fs::metadata(&path)?.len());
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
        println!("{} {} bytes", path.display(), std::fs::metadata(&path)?.len());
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
        print!("{}", shader.full_source());
    } else {
        print!("{}", shader.source);
    }
    Ok(())
}

pub fn lessons() {
    for desc in LESSONS {
        println!("{}", desc.describe());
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
            // Through `apply`, so what follows the light (a re-bake) follows it here too.
            let moved = light + glam::Vec3::X * if i % 2 == 0 { 0.05 } else { -0.05 };
            if let Err(e) = stage.state.apply("light", &crate::state::params::format_vec3(moved)) {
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
    let _ = stage.state.apply("light", &crate::state::params::format_vec3(light));
    crate::ui::bench::median(&mut times)
}

pub fn bench(lesson: Option<&str>, frames: usize, (w, h): (u32, u32)) -> anyhow::Result<()> {
    let gpu = headless_gpu()?;
    let target = Target::new(&gpu, w, h).map_err(|e| usage(format!("--size: {e}")))?;
    println!(
        "# adapter: {} ({:?}, {})",
        gpu.adapter_info.name, gpu.adapter_info.backend, gpu.adapter_info.driver
    );
    for desc in LESSONS.iter().filter(|d| lesson.is_none_or(|l| l == d.id)) {
        let mut stage = Stage::new(&gpu, desc);
        // Every frame drawn whole, as a changed one is (the overview keeps unchanged tiles).
        stage.redraw = true;
        let (default, cap) = (stage.state.resolution(), stage.state.resolution_cap().unwrap_or(1));
        let resolutions: Vec<u32> = match default {
            None => vec![0],
            Some((_, res)) if desc.bench_res.is_empty() => vec![res, cap],
            Some(_) => desc.bench_res.iter().map(|r| (*r).min(cap)).collect(),
        };
        for res in resolutions {
            if let Some((spec, _)) = default {
                stage.state.set_value(spec.key, crate::state::params::Value::Int(res as i32));
            }
            let median_ms = time_frames(&gpu, &mut stage, &target, frames, false);
            let moving_ms = time_frames(&gpu, &mut stage, &target, frames, true);
            let mut extra: String = stage.timings().iter().map(|(k, v)| format!(" {k}={v:.2}")).collect();
            if let Some(gpu_ms) = stage.frame_times(&target).gpu_total() {
                extra.push_str(&format!(" gpu_ms={gpu_ms:.2}"));
            }
            println!("bench lesson={} res={res} size={w}x{h} median_ms={median_ms:.2} moving_light_ms={moving_ms:.2} frames={frames}{extra}", desc.id);
        }
    }
    Ok(())
}

/// Run a parsed non-app command.
pub fn run(command: &Command) -> anyhow::Result<()> {
    match command {
        Command::Help => print!("{USAGE}"),
        Command::Lessons => lessons(),
        Command::Shader { lesson, with_prelude } => shader(lesson, *with_prelude)?,
        Command::Thumbnails { out } => thumbnails(out)?,
        Command::Stills { out } => stills(out)?,
        Command::ExerciseStates => {
            // Every exercise's solution and counter-example (and a question's answer,
            // from 0), as JSON by lesson: for tests and scripts.
            let mut all = serde_json::Map::new();
            for desc in LESSONS {
                let list: Vec<serde_json::Value> = desc
                    .exercises
                    .iter()
                    .map(|ex| {
                        let answer = match ex.check {
                            crate::state::exercise::Check::Predict { answer, .. } => Some(answer),
                            crate::state::exercise::Check::Truth(_) => None,
                        };
                        serde_json::json!({ "solution": ex.solution, "counter": ex.counter, "answer": answer })
                    })
                    .collect();
                all.insert(desc.id.to_string(), list.into());
            }
            println!("{}", serde_json::Value::Object(all));
        }
        Command::Exercise { lesson, check, answer, settings } => {
            exercise(lesson, *check, *answer, settings, lang_of_env())?
        }
        Command::Render(args) => render(args)?,
        Command::Bench { lesson, frames, size } => bench(lesson.as_deref(), *frames, *size)?,
        Command::Compare { settings, frames, size } => compare(settings, *frames, *size)?,
        Command::App { .. } => bail!("the app is started by main"),
    }
    if GPU_FAILED.load(std::sync::atomic::Ordering::SeqCst) {
        bail!("the GPU reported errors (above); the output may be wrong");
    }
    Ok(())
}

/// Exit code for an error: 2 for usage, 1 otherwise.
pub fn exit_code(error: &anyhow::Error) -> i32 {
    if error.downcast_ref::<UsageError>().is_some() || error.downcast_ref::<ShaderError>().is_some() {
        2
    } else {
        1
    }
}
