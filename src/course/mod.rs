//! The course: the `Lesson` trait and the registry of lessons (each a folder under
//! `lessons/`), a lesson's `State`, the stage that renders a lesson's state, a lesson rebuilt from an
//! edited shader, and the measurement of a frame against the ray tracer.

#[cfg(not(target_arch = "wasm32"))]
pub mod command;
pub mod inspect;
pub mod lesson;
pub mod lessons;
#[cfg(not(target_arch = "wasm32"))]
pub mod measure;
pub mod panel;
pub mod probe;
pub mod shader_edit;
pub mod stage;
pub mod state;
/// The figures the texts quote, measured (the wasm has no texts: the page is the site's HTML).
#[cfg(not(target_arch = "wasm32"))]
pub mod text_figures;
