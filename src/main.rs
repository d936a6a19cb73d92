//! The desktop app and the CLI in one binary: no arguments opens the app.

// wgpu's GLES probe logs an error on machines without an EGL driver even when
// Vulkan works; that noise is silenced unless RUST_LOG asks for it.
fn main() {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn,wgpu_hal::gles=off"))
        .init();
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = shadowlab::edges::cli::parse(&args).and_then(|command| match command {
        shadowlab::edges::cli::Command::App { lesson, lang, model } => {
            shadowlab::ui::app::run_native(lesson.as_deref(), lang, model)
        }
        other => shadowlab::edges::cli::run(&other),
    });
    if let Err(error) = result {
        match error.downcast_ref::<shadowlab::edges::cli::ShaderError>() {
            // One `FILE:LINE:COL: message` per line, for editors to jump to.
            Some(problems) => eprintln!("{problems}"),
            None => eprintln!("error: {error:#}"),
        }
        std::process::exit(shadowlab::edges::cli::exit_code(&error));
    }
}
