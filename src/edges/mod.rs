//! The ways in and out: the CLI (native), the web entry (wasm), the lecture's
//! deck, and the scene's export for other tools.

#[cfg(not(target_arch = "wasm32"))]
pub mod cli;
/// The lecture as a slide deck: read by the site builder and `shadowlab stills`, not the wasm.
#[cfg(not(target_arch = "wasm32"))]
pub mod deck;
#[cfg(not(target_arch = "wasm32"))]
pub mod export;
#[cfg(target_arch = "wasm32")]
pub mod web;
