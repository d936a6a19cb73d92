//! Compile the crate to wasm once for the whole site and run wasm-bindgen on it.

use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};
use std::process::Command;

const TARGET: &str = "wasm32-unknown-unknown";

/// The toolchain the site's wasm is built with where rustup can install it: a pinned
/// nightly, for three unstable options that together take 5% off the brotli wasm
/// (measured on the WebGL2 build: 73 KB of 1.45 MB before wasm-bindgen), what
/// brings a first visit on WebGL2 under 1.3 MB: std rebuilt with the crate
/// (`-Zbuild-std`), so that LTO sees into it; panics that abort at once, with no
/// formatting of a message nobody on the page reads (`-Cpanic=immediate-abort`:
/// a panic, a bug the browser tests fail on, is a wasm trap, `RuntimeError:
/// unreachable` in the console); and no
/// file:line of each panic site (`-Zlocation-detail=none`). A fourth,
/// `-Zfmt-debug=shallow`, makes every derived `Debug` print its type's or variant's
/// name without its fields: 34 KB off the WebGL2 brotli wasm (2.6%, 1 326 426 →
/// 1 292 150 bytes before wasm-bindgen, measured 2026-12-24), most of it wgpu's and
/// naga's error types. What the page writes never rests on a derived `Debug` (a
/// refused value is named by `Value`'s `Display`), nor does the Shader tab's error
/// line (its first line, on WebGL2 naga's: "Entry point fs_main at Fragment is
/// invalid", a unit variant's name, printed whole); the price is in the console's
/// warnings, whose wgpu and naga errors name their types without the fields.
/// Without rustup, or
/// where the toolchain cannot be installed, or with `SHADOWLAB_STABLE_WASM=1`, the
/// active (stable) toolchain builds it, 5% larger, with panic messages.
const NIGHTLY: &str = "nightly-2026-05-20";
/// Added to `.cargo/config.toml`'s wasm flags (cargo joins the two lists).
const NIGHTLY_FLAGS: &str = r#"target.wasm32-unknown-unknown.rustflags=["-Zlocation-detail=none", "-Zunstable-options", "-Cpanic=immediate-abort", "-Zfmt-debug=shallow"]"#;

/// Which toolchain builds the wasm (see [`NIGHTLY`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Toolchain {
    Nightly,
    Stable,
}

impl Toolchain {
    /// The pinned nightly, installed with its std sources and the wasm target (and
    /// clippy, for `clippy`) when missing; the active toolchain where that cannot be
    /// done.
    pub fn pick(clippy: bool) -> Self {
        if std::env::var_os("SHADOWLAB_STABLE_WASM").is_some_and(|v| v == "1") {
            return Toolchain::Stable;
        }
        let has = |kind, want| rustup_has(Some(NIGHTLY), kind, want) == Some(true);
        let ready = || {
            has("target", TARGET) && has("component", "rust-src") && (!clippy || has("component", "clippy"))
        };
        if Command::new("rustup").arg("--version").output().is_err() {
            return Toolchain::Stable;
        }
        if !ready() {
            eprintln!("site: installing {NIGHTLY} with rust-src and {TARGET} (the wasm's toolchain, see web/site/src/wasm.rs)");
            let installed = Command::new("rustup")
                .args([
                    "toolchain",
                    "install",
                    NIGHTLY,
                    "--profile",
                    "minimal",
                    "--component",
                    if clippy { "rust-src,clippy" } else { "rust-src" },
                    "--target",
                    TARGET,
                ])
                .status()
                .is_ok_and(|s| s.success());
            if !installed || !ready() {
                eprintln!("site: warning: {NIGHTLY} could not be installed; building the wasm with the active toolchain (about 5% larger)");
                return Toolchain::Stable;
            }
        }
        Toolchain::Nightly
    }
}

/// Whether `rustup [+toolchain] <kind> list --installed` names `want` (`kind`:
/// "target" or "component"); `None` where rustup cannot be run.
fn rustup_has(toolchain: Option<&str>, kind: &str, want: &str) -> Option<bool> {
    let mut command = Command::new("rustup");
    // A toolchain not installed: say so rather than install it (rustup's default
    // would, silently, with the default profile).
    command.env("RUSTUP_AUTO_INSTALL", "0");
    if let Some(toolchain) = toolchain {
        command.arg(format!("+{toolchain}"));
    }
    let out = command.args([kind, "list", "--installed"]).output().ok()?;
    // A component with a host is listed with it ("clippy-x86_64-unknown-linux-gnu").
    let listed = |l: &str| l == want || l.strip_prefix(want).is_some_and(|rest| rest.starts_with('-'));
    Some(out.status.success() && String::from_utf8_lossy(&out.stdout).lines().any(|l| listed(l.trim())))
}

/// Install the wasm target with rustup when it is missing.
fn ensure_target() -> Result<()> {
    match rustup_has(None, "target", TARGET) {
        Some(true) => Ok(()),
        Some(false) => {
            eprintln!("site: installing the {TARGET} target (rustup target add {TARGET})");
            let ok = Command::new("rustup")
                .args(["target", "add", TARGET])
                .status()
                .context("running rustup")?
                .success();
            if !ok {
                bail!("`rustup target add {TARGET}` failed");
            }
            Ok(())
        }
        // No rustup: the toolchain may still have the target (a distribution's rustc).
        None => Ok(()),
    }
}

/// The site's two builds of the wasm: WebGPU, for the browsers that have it (the
/// page asks for an adapter first), and WebGL2 for the others: the WebGL2 backend
/// brings wgpu-core and naga (WGSL to GLSL), 40% of its module.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Build {
    WebGpu,
    WebGl2,
    /// The glTF loader (web/model-loader), a wasm of its own: the page fetches it
    /// into a worker when a student loads a model, never on a first visit.
    Model,
}

impl Build {
    /// The lessons' two builds (the model loader is built beside them).
    pub const ALL: [Build; 2] = [Build::WebGpu, Build::WebGl2];

    /// Its folder under `dist/` (the page loads `<dir>/<name>.js`).
    pub fn dir(self) -> &'static str {
        match self {
            Build::WebGpu => "pkg",
            Build::WebGl2 => "pkg-webgl2",
            Build::Model => "pkg-model",
        }
    }

    /// The JS glue's and the wasm's name in its folder.
    pub fn name(self) -> &'static str {
        match self {
            Build::Model => "shadowlab_model",
            _ => "shadowlab",
        }
    }

    fn package(self) -> &'static str {
        match self {
            Build::Model => "shadowlab-model-loader",
            _ => "shadowlab",
        }
    }

    fn features(self) -> &'static [&'static str] {
        match self {
            Build::WebGpu => &["--no-default-features", "--features", "webgpu"],
            Build::WebGl2 => &["--no-default-features", "--features", "webgl"],
            Build::Model => &["--features", "parse"],
        }
    }
}

/// `cargo rustc --lib --crate-type cdylib --target wasm32-unknown-unknown --profile
/// web` with the build's features, on `toolchain`; returns the .wasm (the next build
/// overwrites it: bind it first). The crate is an rlib in Cargo.toml; the wasm's
/// cdylib is asked for here alone.
pub fn compile(root: &Path, build: Build, toolchain: Toolchain, clippy: bool) -> Result<PathBuf> {
    let mut command = match toolchain {
        Toolchain::Stable => {
            ensure_target()?;
            Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
        }
        Toolchain::Nightly => {
            // Through rustup, whatever `cargo` is first on PATH.
            let mut command = Command::new("rustup");
            command.args(["run", NIGHTLY, "cargo"]);
            command
        }
    };
    eprintln!(
        "site: compiling the lessons to wasm, {build:?} (profile `web`, {toolchain:?}; the first build takes minutes)"
    );
    command
        .current_dir(root)
        .args(["rustc", "--lib", "--crate-type", "cdylib", "--locked", "-p", build.package()])
        .args(["--target", TARGET, "--profile", "web"])
        .args(build.features())
        // A clippy-driver that lints the native build (`.ci/test` sets it for the
        // workspace) is the active toolchain's; the wasm's, where asked for, is this
        // build's own.
        .env_remove("RUSTC_WORKSPACE_WRAPPER")
        .env_remove("CLIPPY_ARGS");
    if clippy {
        // The lints of the crate (the workspace member) alone: std and the
        // dependencies are compiled by rustc as before, and clippy-driver compiles
        // the crate as rustc would.
        let mut which = Command::new("rustup");
        which.arg("which");
        if toolchain == Toolchain::Nightly {
            which.args(["--toolchain", NIGHTLY]);
        }
        let out = which.arg("clippy-driver").output().context("running `rustup which clippy-driver`")?;
        if !out.status.success() {
            bail!("clippy-driver not found for the {toolchain:?} toolchain: `rustup component add clippy`");
        }
        let driver = String::from_utf8_lossy(&out.stdout).trim().to_string();
        command
            .env("RUSTC_WORKSPACE_WRAPPER", driver)
            .env("CLIPPY_ARGS", "-D__CLIPPY_HACKERY__warnings__CLIPPY_HACKERY__");
    }
    if toolchain == Toolchain::Nightly {
        command.args(["-Zbuild-std=std,panic_abort", "--config", NIGHTLY_FLAGS]);
        // The outer `cargo run` names its own toolchain's tools; this build has its own.
        command.env_remove("RUSTC").env_remove("RUSTDOC").env_remove("RUSTUP_TOOLCHAIN");
    }
    let status = command.status().context("running cargo")?;
    if !status.success() {
        bail!("the wasm build failed");
    }
    let target_dir =
        std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| root.join("target"));
    let wasm =
        target_dir.join(TARGET).join("web").join(format!("{}.wasm", build.package().replace('-', "_")));
    if !wasm.exists() {
        bail!("the wasm build did not produce {}", wasm.display());
    }
    Ok(wasm)
}

/// JS bindings for the browser (`--target web`: an ES module with `init()`).
pub fn bindgen(wasm: &Path, out: &Path, name: &str) -> Result<()> {
    let mut b = wasm_bindgen_cli_support::Bindgen::new();
    // Names and producers are for debuggers; on the wire they are dead weight.
    b.input_path(wasm)
        .web(true)?
        .typescript(false)
        .remove_name_section(true)
        .remove_producers_section(true)
        .out_name(name);
    b.generate(out).map_err(|e| anyhow::anyhow!("wasm-bindgen: {e:#}"))?;
    Ok(())
}
