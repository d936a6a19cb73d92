//! glTF 2.0 in, triangles out: a `.glb`, or a `.gltf` whose buffers are embedded
//! (`data:` URIs), read with the `gltf` crate's parser and validator. Every mesh
//! primitive of the default scene (the first scene where none is named), with its
//! nodes' transforms; triangles, strips and fans, indexed or not. Materials,
//! textures, animation, points and lines are left out, with one note saying so.
//!
//! The accessors are read here, not by the crate's reader: every offset, stride
//! and count is checked against the bytes there are first, so a file that lies
//! about its buffers is refused with a sentence, never read past its end.
//!
//! One crate for both sides: the shadowlab crate links it (the desktop app, the
//! CLI, the tests), and the site builds it as a wasm of its own (`pkg-model/`),
//! which the page fetches into a worker only when a student loads a model.

/// The largest file the loader reads.
pub const MAX_BYTES: usize = 64 << 20;
/// The most triangles a model may have: the ray caster's BVH and the GPU's buffers
/// for two million triangles take about 200 MB.
pub const MAX_TRIANGLES: usize = 2_000_000;
/// Why a file is not a model this course can draw: one sentence each.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    #[error("{0}")]
    NotGltf(String),
    #[error("the file is {size} bytes, more than the {} MB a model may have", MAX_BYTES >> 20)]
    TooLarge { size: usize },
    #[error("the model has {count} triangles, more than the {MAX_TRIANGLES} a model may have")]
    TooManyTriangles { count: usize },
    #[error("the model's buffer {0} is an external file ({1}); use a .glb or a .gltf with embedded (data:) buffers")]
    ExternalBuffer(usize, String),
    #[error("the model is compressed with {0}, which this loader does not read; export it uncompressed")]
    Compressed(&'static str),
    #[error("the model requires the extension {0}, which this loader does not read")]
    Extension(String),
    #[error("the model has no triangles in its scene")]
    NoTriangles,
    #[error("vertex {index} of the model is not a finite point ({value})")]
    NotFinite { index: usize, value: String },
    #[error("index {index} points past the {count} vertices of its primitive")]
    IndexOutOfRange { index: u64, count: usize },
    #[error("{0}")]
    Malformed(String),
    #[error("the model needs a GPU buffer of {} MB, more than the {} MB this device allows", bytes >> 20, limit >> 20)]
    TooLargeForDevice { bytes: u64, limit: u64 },
}

/// A file's triangles, in the model's own space (its nodes' transforms applied),
/// counter-clockwise seen from outside.
#[derive(Debug, Default)]
pub struct Triangles {
    pub positions: Vec<[f32; 3]>,
    pub indices: Vec<u32>,
    /// What was left out (materials, textures, animation, points and lines), one
    /// sentence; `None`: nothing.
    pub note: Option<String>,
    /// The file's FNV-1a hash ([`fnv1a`]): a bundled sample is known by it.
    pub hash: u64,
}

/// FNV-1a, 64 bits: the bundled samples' files are known by it (a `const fn`, so a
/// sample's hash is computed at compile time from its bytes).
pub const fn fnv1a(bytes: &[u8]) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    let mut i = 0;
    while i < bytes.len() {
        hash ^= bytes[i] as u64;
        hash = hash.wrapping_mul(0x0100_0000_01b3);
        i += 1;
    }
    hash
}

#[cfg(feature = "parse")]
mod parse;
#[cfg(feature = "parse")]
pub use parse::load;

/// The page's side: `load(bytes)` in the worker, its triangles as typed arrays.
#[cfg(all(target_arch = "wasm32", feature = "parse"))]
mod web {
    use wasm_bindgen::prelude::*;

    /// A loaded file, for the page's worker (`shadowlab-model-worker.js`).
    #[wasm_bindgen]
    pub struct Loaded(super::Triangles);

    #[wasm_bindgen]
    impl Loaded {
        /// x, y, z of each vertex.
        pub fn positions(&self) -> Vec<f32> {
            self.0.positions.iter().flatten().copied().collect()
        }
        pub fn indices(&self) -> Vec<u32> {
            self.0.indices.clone()
        }
        pub fn note(&self) -> Option<String> {
            self.0.note.clone()
        }
        /// The file's hash, as 16 hex digits.
        pub fn hash(&self) -> String {
            format!("{:016x}", self.0.hash)
        }
    }

    /// Parse a file's bytes; `Err`: the sentence that says why it is refused.
    #[wasm_bindgen]
    pub fn load(bytes: &[u8]) -> Result<Loaded, JsValue> {
        super::load(bytes).map(Loaded).map_err(|e| JsValue::from_str(&e.to_string()))
    }
}
