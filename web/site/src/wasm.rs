//! Compile the crate to wasm once for the whole site and run wasm-bindgen on it.

use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};
use std::process::Command;

const TARGET: &str = "wasm32-unknown-unknown";

/// Install the wasm target with rustup when it is missing.
fn ensure_target() -> Result<()> {
    let installed = Command::new("rustup").args(["target", "list", "--installed"]).output();
    match installed {
        Ok(out) if String::from_utf8_lossy(&out.stdout).lines().any(|l| l.trim() == TARGET) => Ok(()),
        Ok(_) => {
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
        Err(_) => Ok(()),
    }
}

/// The site's two builds of the wasm: WebGPU, for the browsers that have it (the
/// page asks for an adapter first), and WebGL2 for the others: the WebGL2 backend
/// brings wgpu-core and naga (WGSL to GLSL), 40% of its module.
#[derive(Clone, Copy, Debug)]
pub enum Build {
    WebGpu,
    WebGl2,
}

impl Build {
    pub const ALL: [Build; 2] = [Build::WebGpu, Build::WebGl2];

    /// Its folder under `dist/` (the page loads `<dir>/shadowlab.js`).
    pub fn dir(self) -> &'static str {
        match self {
            Build::WebGpu => "pkg",
            Build::WebGl2 => "pkg-webgl2",
        }
    }

    fn features(self) -> &'static [&'static str] {
        match self {
            Build::WebGpu => &["--no-default-features", "--features", "webgpu"],
            Build::WebGl2 => &["--no-default-features", "--features", "webgl"],
        }
    }
}

/// `cargo build --lib --target wasm32-unknown-unknown --profile web` with the
/// build's features; returns the .wasm (the next build overwrites it: bind it first).
pub fn compile(root: &Path, build: Build) -> Result<PathBuf> {
    ensure_target()?;
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    eprintln!(
        "site: compiling the lessons to wasm, {build:?} (profile `web`; the first build takes minutes)"
    );
    let status = Command::new(cargo)
        .current_dir(root)
        .args(["build", "--lib", "--locked", "-p", "shadowlab", "--target", TARGET, "--profile", "web"])
        .args(build.features())
        .status()
        .context("running cargo")?;
    if !status.success() {
        bail!("the wasm build failed");
    }
    let target_dir =
        std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| root.join("target"));
    let wasm = target_dir.join(TARGET).join("web").join("shadowlab.wasm");
    if !wasm.exists() {
        bail!("the wasm build did not produce {}", wasm.display());
    }
    Ok(wasm)
}

/// JS bindings for the browser (`--target web`: an ES module with `init()`).
pub fn bindgen(wasm: &Path, out: &Path) -> Result<()> {
    let mut b = wasm_bindgen_cli_support::Bindgen::new();
    // Names and producers are for debuggers; on the wire they are dead weight.
    b.input_path(wasm)
        .web(true)?
        .typescript(false)
        .remove_name_section(true)
        .remove_producers_section(true)
        .out_name("shadowlab");
    b.generate(out).map_err(|e| anyhow::anyhow!("wasm-bindgen: {e:#}"))?;
    Ok(())
}
