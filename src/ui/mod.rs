//! What the learner sees and touches, in egui: the app (its view, panels, keys and
//! frame scheduling), the controls, the lesson text with its figures, the Shader
//! tab, the exercises, the fonts, and the page's frame benchmark.

pub mod app;
pub mod bench;
pub mod controls;
pub mod exercises_ui;
#[cfg(not(target_arch = "wasm32"))]
pub mod figures;
pub mod fonts;
#[cfg(not(target_arch = "wasm32"))]
pub mod markdown;
pub mod model_ui;
pub mod schedule;
pub mod shader_editor;
#[cfg(not(target_arch = "wasm32"))]
pub mod tex;
