//! WGSL sources. A lesson's shaders live in its folder (`lessons/<id>/*.wgsl`) and
//! are listed in its registry row; the shared ones are here. WGSL has no
//! `#include`, so every module is the prelude `shaders/common.wgsl` followed by its
//! own file: the vertex layout and the lighting are written once.

/// The prelude every module starts with.
pub const COMMON: &str = include_str!("../../shaders/common.wgsl");

/// One WGSL file: its name (for messages and labels) and its text, embedded.
#[derive(Clone, Copy, Debug)]
pub struct Shader {
    pub file: &'static str,
    pub source: &'static str,
}

impl Shader {
    /// What is compiled: the prelude, then the file.
    pub fn full_source(&self) -> String {
        with_prelude(self.source)
    }
}

/// The prelude, then `source`: what a module compiles.
pub fn with_prelude(source: &str) -> String {
    format!("{COMMON}\n{source}")
}

/// How many lines come before the file's first line in [`with_prelude`]'s text.
pub fn prelude_lines() -> u32 {
    format!("{COMMON}\n").matches('\n').count() as u32
}

/// The line renderer's shader (wireframes, frusta, silhouettes).
pub const LINES: Shader = Shader { file: "lines.wgsl", source: include_str!("../../shaders/lines.wgsl") };

/// An image drawn 1:1 (the app's viewport, the shadow-maps inset).
pub const IMAGE: Shader = Shader { file: "image.wgsl", source: include_str!("../../shaders/image.wgsl") };

/// The shaders every lesson shares (each lesson's own are in its row of the
/// registry: `crate::course::lessons::shaders` lists them all).
pub const SHARED: [Shader; 2] = [LINES, IMAGE];
