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

/// `println!` (`say!`) and `print!` (`say_raw!`) for the CLI's output, which end the
/// program quietly when its reader has gone (`shadowlab lessons | head`): Rust's own
/// macros panic there.
macro_rules! say {
    ($($arg:tt)*) => { $crate::edges::cli::write_out(format_args!("{}\n", format_args!($($arg)*))) };
}
macro_rules! say_raw {
    ($($arg:tt)*) => { $crate::edges::cli::write_out(format_args!($($arg)*)) };
}

/// Write to stdout; a closed pipe ends the program with success (the reader has
/// what it wanted), any other failure says so.
pub fn write_out(args: std::fmt::Arguments<'_>) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_fmt(args).and_then(|()| out.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("error: writing to stdout: {e}");
        std::process::exit(1);
    }
}

mod commands;

pub use commands::*;
use commands::{exercise, lang_of_env, GPU_FAILED};

pub const USAGE: &str = "\
shadowlab: an interactive course on real-time shadows

usage:
  shadowlab [app] [--lesson ID] [--lang en|ru] [--model FILE]   open the desktop app
  shadowlab lessons [--json]                     one line per lesson: id, then its --set keys;
                                                 --json: the registry (id, part, title, resolution)
  shadowlab shader --lesson ID [--with-prelude]  print the lesson's WGSL (after the shared prelude)
  shadowlab render --lesson ID --out img.png [--light X,Y,Z] [--plane-normal X,Y,Z]
                   [--res N] [--camera X,Y,Z] [--size WxH] [--set key=value]...
                   [--mask mask.png] [--scene scene.json] [--glb scene.glb] [--shader FILE.wgsl]
                                                 --scene: every triangle, the camera and the lights
                                                 as JSON; --glb: the same as glTF (a camera node, the
                                                 light as a KHR_lights_punctual spot or sun)
                   [--model FILE.glb|FILE.gltf]       a model in place of the occluders (every
                                                 lesson but cascades; render, compare, exercise,
                                                 inspect and bench take it); --set model=bunny
                                                 names a bundled one (bunny, bowl, knot,
                                                 knot-100k, knot-1m), model-scale, model-height,
                                                 model-yaw place it
  shadowlab thumbnails --out DIR                  each lesson's landing-page picture, DIR/<id>/thumbnail.png
                                                 (the committed ones: --out lessons)
  shadowlab stills --out DIR                      each live slide's picture for the decks' print view,
                                                 DIR/slide-NN.png (the committed ones: --out lessons/deck/stills)
  shadowlab exercise --lesson ID [--check N [--answer K]] [--light X,Y,Z] [--set key=value]...
  shadowlab exercise --states                    every exercise's solution and counter-example, JSON
                                                 the lesson's exercises; --check N: is exercise N met
                                                 in this state (against the ray tracer)? --answer K
                                                 answers question N with option K
  shadowlab bench [--lesson ID [--shader FILE.wgsl]] [--frames N] [--size WxH] [--model FILE]
                                                 median frame times, one line per case
  shadowlab bench --scaling [--lesson ID] [--frames N] [--size WxH] [--compute yes|no]
                                                 each technique (or one) with a torus knot of 10k,
                                                 100k and 1M triangles, and the exponent of its
                                                 growth; --compute: shadow volumes extruded in
                                                 compute shaders or on the CPU (default: compute
                                                 where the GPU is not a CPU's)
  shadowlab compare [--light X,Y,Z] [--plane-normal X,Y,Z] [--res N] [--camera X,Y,Z]
                    [--size WxH] [--set key=value]... [--frames N]
                                                 each technique's time and error against the
                                                 ray tracer, one line each (keys: shadowlab lessons, overview)
  shadowlab inspect --lesson ID --pixel X,Y [--size WxH] [--json] [STATE as for render]
                                                 why this pixel is lit or in shadow: the technique's
                                                 arithmetic there and the ray tracer's answer, as
                                                 key=value lines (visibility=, truth=, verdict=)
";

/// The lesson whose own subcommand is `name`, and the command.
fn lesson_command(
    name: &str,
) -> Option<(&'static crate::course::lesson::LessonDesc, &'static crate::course::command::LessonCommand)> {
    LESSONS.iter().find_map(|d| Some((*d, d.command.as_ref().filter(|c| c.name == name)?)))
}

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
    App {
        lesson: Option<String>,
        lang: Lang,
        /// A glTF model to load into the lesson (`--model FILE`).
        model: Option<PathBuf>,
    },
    /// One line per lesson, or (`--json`) the registry as JSON.
    Lessons {
        json: bool,
    },
    Shader {
        lesson: String,
        with_prelude: bool,
    },
    Thumbnails {
        out: PathBuf,
    },
    Stills {
        out: PathBuf,
    },
    ExerciseStates,
    Exercise {
        lesson: String,
        check: Option<usize>,
        answer: Option<usize>,
        settings: Vec<(String, String)>,
    },
    Render(RenderArgs),
    Bench {
        lesson: Option<String>,
        frames: usize,
        size: (u32, u32),
        /// A WGSL file drawn in place of the lesson's own shader.
        shader: Option<PathBuf>,
        /// A glTF model in place of the occluders (`--model FILE`).
        model: Option<String>,
    },
    /// `bench --scaling`: each technique as the scene grows (10k, 100k, 1M triangles).
    Scaling {
        frames: usize,
        size: (u32, u32),
        /// One technique's id; `None`: every technique.
        lesson: Option<String>,
        /// Use the device's compute shaders (`Some(true)`: even a CPU's), or not
        /// (`Some(false)`: the WebGL2 paths); `None`: as the app would.
        compute: Option<bool>,
    },
    /// A lesson's own subcommand ([`crate::course::command`]).
    Lesson {
        /// The lesson's id.
        lesson: &'static str,
        settings: Vec<(String, String)>,
        size: (u32, u32),
        out: PathBuf,
        /// One of the command's formats: `out`'s extension.
        format: &'static str,
    },
    Compare {
        settings: Vec<(String, String)>,
        frames: usize,
        size: (u32, u32),
    },
    Inspect {
        lesson: String,
        pixel: (u32, u32),
        size: (u32, u32),
        settings: Vec<(String, String)>,
        json: bool,
    },
    Help,
}

#[derive(Debug, PartialEq, Default)]
pub struct RenderArgs {
    pub lesson: String,
    pub out: PathBuf,
    pub mask: Option<PathBuf>,
    pub scene: Option<PathBuf>,
    /// The same scene as a GLB (`render --glb`).
    pub glb: Option<PathBuf>,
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
        if ["--with-prelude", "--states", "--json", "--scaling"].contains(&flag.as_str()) {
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
            let json = take_flag(&mut flags, "--json").is_some();
            done(&flags)?;
            Command::Lessons { json }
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
            let model = take_flag(&mut flags, "--model").map(PathBuf::from);
            done(&flags)?;
            Command::App { lesson, lang, model }
        }
        "compare" => {
            let frames = take_frames(&mut flags)?;
            let size = take_flag(&mut flags, "--size")
                .map(|s| parse_size(&s))
                .transpose()?
                .unwrap_or(commands::EXERCISE_VIEW);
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
            let glb = take_flag(&mut flags, "--glb").map(PathBuf::from);
            let shader = take_flag(&mut flags, "--shader").map(PathBuf::from);
            let size =
                take_flag(&mut flags, "--size").map(|s| parse_size(&s)).transpose()?.unwrap_or((1280, 720));
            let settings = take_settings(&mut flags)?;
            done(&flags)?;
            Command::Render(RenderArgs { lesson, out, mask, scene, glb, size, settings, shader })
        }
        "inspect" => {
            let lesson = check_lesson(
                &take_flag(&mut flags, "--lesson").ok_or_else(|| usage("inspect needs --lesson ID"))?,
            )?;
            let size = take_flag(&mut flags, "--size")
                .map(|s| parse_size(&s))
                .transpose()?
                .unwrap_or(commands::EXERCISE_VIEW);
            let text = take_flag(&mut flags, "--pixel").ok_or_else(|| usage("inspect needs --pixel X,Y"))?;
            let pixel = text
                .split_once(',')
                .and_then(|(x, y)| Some((x.trim().parse::<u32>().ok()?, y.trim().parse::<u32>().ok()?)))
                .ok_or_else(|| usage(format!("--pixel: expected X,Y (whole pixels), got `{text}`")))?;
            if pixel.0 >= size.0 || pixel.1 >= size.1 {
                return Err(usage(format!(
                    "--pixel {},{} is outside the {}x{} view (0..{}, 0..{})",
                    pixel.0,
                    pixel.1,
                    size.0,
                    size.1,
                    size.0 - 1,
                    size.1 - 1
                )));
            }
            let json = take_flag(&mut flags, "--json").is_some();
            let settings = take_settings(&mut flags)?;
            done(&flags)?;
            Command::Inspect { lesson, pixel, size, settings, json }
        }
        "bench" => {
            let lesson = take_flag(&mut flags, "--lesson").map(|l| check_lesson(&l)).transpose()?;
            let frames = take_frames(&mut flags)?;
            let size =
                take_flag(&mut flags, "--size").map(|s| parse_size(&s)).transpose()?.unwrap_or((1280, 720));
            let shader = take_flag(&mut flags, "--shader").map(PathBuf::from);
            if shader.is_some() && lesson.is_none() {
                return Err(usage("bench --shader needs --lesson ID (the shader is one lesson's)"));
            }
            let model = take_flag(&mut flags, "--model");
            let compute = take_flag(&mut flags, "--compute")
                .map(|v| match v.as_str() {
                    "yes" => Ok(true),
                    "no" => Ok(false),
                    _ => Err(usage(format!("--compute {v}: yes or no"))),
                })
                .transpose()?;
            if take_flag(&mut flags, "--scaling").is_some() {
                if shader.is_some() || model.is_some() {
                    return Err(usage("bench --scaling times the techniques with its own models; it takes --lesson, --frames, --size and --compute only"));
                }
                done(&flags)?;
                return Ok(Command::Scaling { frames, size, lesson, compute });
            }
            if compute.is_some() {
                return Err(usage("--compute goes with bench --scaling"));
            }
            done(&flags)?;
            Command::Bench { lesson, frames, size, shader, model }
        }
        // A lesson's own subcommand ([`crate::course::command`]), or none.
        name => {
            let Some((desc, command)) = lesson_command(name) else {
                return Err(usage(format!("unknown command `{name}`; try `shadowlab --help`")));
            };
            let out = PathBuf::from(
                take_flag(&mut flags, "--out")
                    .ok_or_else(|| usage(format!("{name} needs --out FILE ({})", command.format_list())))?,
            );
            let format = command.format_of(&out).map_err(usage)?;
            let size =
                take_flag(&mut flags, "--size").map(|s| parse_size(&s)).transpose()?.unwrap_or(command.size);
            let settings = take_settings(&mut flags)?;
            done(&flags)?;
            Command::Lesson { lesson: desc.id, settings, size, out, format }
        }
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

/// The state flags (`--light`, `--plane-normal`, `--res`, `--camera`, `--model FILE`,
/// `--set k=v`) as key=value pairs.
fn take_settings(flags: &mut Vec<(String, String)>) -> anyhow::Result<Vec<(String, String)>> {
    let mut settings = Vec::new();
    for (flag, key) in
        [("--light", "light"), ("--plane-normal", "normal"), ("--res", "res"), ("--camera", "camera")]
    {
        if let Some(v) = take_flag(flags, flag) {
            settings.push((key.to_string(), v));
        }
    }
    if let Some(path) = take_flag(flags, "--model") {
        settings.push((commands::MODEL_FILE.to_string(), path));
    }
    while let Some(kv) = take_flag(flags, "--set") {
        let (k, v) =
            kv.split_once('=').ok_or_else(|| usage(format!("--set: expected key=value, got `{kv}`")))?;
        settings.push((k.trim().to_string(), v.trim().to_string()));
    }
    Ok(settings)
}

/// Run a parsed non-app command.
pub fn run(command: &Command) -> anyhow::Result<()> {
    match command {
        Command::Help => {
            say_raw!("{USAGE}");
            // The lessons' own subcommands, from the registry.
            for (desc, command) in LESSONS.iter().filter_map(|d| Some((*d, d.command.as_ref()?))) {
                say!(
                    "  shadowlab {} [--size WxH] [--light X,Y,Z] [--camera X,Y,Z] [--set key=value]... --out FILE",
                    command.name
                );
                for line in command.help.lines().chain([format!("({} lesson)", desc.id).as_str()]) {
                    say!("{:49}{}", "", line.trim());
                }
            }
        }
        Command::Lessons { json: false } => lessons(),
        Command::Lessons { json: true } => say!("{}", crate::course::lessons::json()),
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
                            crate::state::exercise::Check::Truth(_)
                            | crate::state::exercise::Check::Pixel(_) => None,
                        };
                        serde_json::json!({ "solution": ex.solution, "counter": ex.counter, "answer": answer })
                    })
                    .collect();
                all.insert(desc.id.to_string(), list.into());
            }
            say!("{}", serde_json::Value::Object(all));
        }
        Command::Exercise { lesson, check, answer, settings } => {
            exercise(lesson, *check, *answer, settings, lang_of_env())?
        }
        Command::Render(args) => render(args)?,
        Command::Bench { lesson, frames, size, shader, model } => {
            bench(lesson.as_deref(), *frames, *size, shader.as_deref(), model.as_deref())?
        }
        Command::Compare { settings, frames, size } => compare(settings, *frames, *size)?,
        Command::Scaling { frames, size, lesson, compute } => {
            scaling(*frames, *size, lesson.as_deref(), *compute)?
        }
        Command::Lesson { lesson, settings, size, out, format } => {
            lesson_command_run(lesson, settings, *size, out, format)?
        }
        Command::Inspect { lesson, pixel, size, settings, json } => {
            inspect(lesson, *pixel, *size, settings, *json)?
        }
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
