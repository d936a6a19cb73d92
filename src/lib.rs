//! shadowlab: an interactive course on real-time shadows, after the lecture
//! "Interactive computer graphics, part 4-1: shadows". One lesson per technique;
//! each renders with wgpu into a texture or the screen, so the same code runs in
//! the desktop app, in the browser and headless in tests.
//!
//! The folders are the layers, each importing only from those listed before it:
//! [`truth`] (pure math and the ray-traced truth; a crate of its own, so Cargo
//! holds it below the rest), [`state`] (a lesson's state and
//! settings, as data), [`gpu`] (the device, targets, pipelines, passes), [`course`]
//! (the lessons, their registry, the stage that renders them, the measurement
//! against the truth), [`ui`] (egui: the app, its panels, the text), and [`edges`]
//! (the CLI, the web entry, the deck, the scene export). [`i18n`], the two
//! languages, is under them all (a crate too).

pub mod course;
pub mod edges;
pub mod gpu;
pub mod state;
pub mod ui;
/// The two languages (its own crate, `crates/i18n`).
pub use shadowlab_i18n as i18n;
/// Pure math and the truth (its own crate, `crates/truth`: it cannot import a layer
/// above it).
pub use shadowlab_truth as truth;

pub use course::lesson::{Lesson, LessonDesc, State};
pub use course::lessons::LESSONS;
pub use course::stage::Stage;
