//! glTF files natively: the loader (the `shadowlab-model-loader` crate, which the
//! page runs as a wasm of its own) into a [`Model`], and a small GLB writer for the
//! tests' files, the fuzz test's seeds and `shadowlab render --glb`.

use super::{Model, ModelError};
use glam::{Mat4, Vec3};

/// Reads a model from a file's bytes; `name` is what the panel will call it. A
/// bundled sample's own file is known as that sample (its link says `model=bunny`).
pub fn load(name: &str, bytes: &[u8]) -> Result<Model, ModelError> {
    Model::from_triangles(name, shadowlab_model_loader::load(bytes)?)
}

/// A primitive to write ([`glb`]): its positions, its indices (`None`: unindexed),
/// its mode (4 triangles, 5 a strip, 6 a fan) and its node's matrix.
pub struct Primitive {
    pub positions: Vec<Vec3>,
    pub indices: Option<Vec<u32>>,
    pub mode: u32,
    pub matrix: Mat4,
}

/// A GLB of these primitives, each its own mesh under its own node (32-bit
/// indices): the tests' files, and the fuzz test's seeds.
pub fn glb(primitives: &[Primitive]) -> Vec<u8> {
    let (json, bin) = document(primitives);
    pack(&json, &bin)
}

/// The glTF JSON of [`glb`]'s file and its binary buffer, for a writer that adds to
/// the document (names, a camera, lights) before [`pack`]ing it.
pub fn document(primitives: &[Primitive]) -> (serde_json::Value, Vec<u8>) {
    let mut bin: Vec<u8> = Vec::new();
    let (mut accessors, mut views, mut meshes, mut nodes) = (vec![], vec![], vec![], vec![]);
    let mut view = |bin: &mut Vec<u8>, bytes: &[u8]| {
        let offset = bin.len();
        bin.extend_from_slice(bytes);
        while !bin.len().is_multiple_of(4) {
            bin.push(0);
        }
        views.push(serde_json::json!({ "buffer": 0, "byteOffset": offset, "byteLength": bytes.len() }));
        views.len() - 1
    };
    for (i, p) in primitives.iter().enumerate() {
        let bytes: Vec<u8> =
            p.positions.iter().flat_map(|v| v.to_array()).flat_map(f32::to_le_bytes).collect();
        let lo = p.positions.iter().fold(Vec3::splat(f32::MAX), |a, v| a.min(*v));
        let hi = p.positions.iter().fold(Vec3::splat(f32::MIN), |a, v| a.max(*v));
        let v = view(&mut bin, &bytes);
        accessors
            .push(serde_json::json!({ "bufferView": v, "componentType": 5126, "count": p.positions.len(),
            "type": "VEC3", "min": lo.to_array(), "max": hi.to_array() }));
        let mut primitive =
            serde_json::json!({ "attributes": { "POSITION": accessors.len() - 1 }, "mode": p.mode });
        if let Some(indices) = &p.indices {
            let bytes: Vec<u8> = indices.iter().flat_map(|i| i.to_le_bytes()).collect();
            let v = view(&mut bin, &bytes);
            accessors.push(serde_json::json!({ "bufferView": v, "componentType": 5125, "count": indices.len(), "type": "SCALAR" }));
            primitive["indices"] = (accessors.len() - 1).into();
        }
        meshes.push(serde_json::json!({ "primitives": [primitive] }));
        nodes.push(serde_json::json!({ "mesh": i, "matrix": p.matrix.to_cols_array() }));
    }
    let json = serde_json::json!({
        "asset": { "version": "2.0", "generator": "shadowlab" },
        "scene": 0,
        "scenes": [{ "nodes": (0..primitives.len()).collect::<Vec<_>>() }],
        "nodes": nodes, "meshes": meshes, "accessors": accessors, "bufferViews": views,
        "buffers": [{ "byteLength": bin.len() }],
    });
    (json, bin)
}

/// A GLB: the JSON chunk (padded with spaces), then the binary one.
pub fn pack(json: &serde_json::Value, bin: &[u8]) -> Vec<u8> {
    let mut text = serde_json::to_vec(json).unwrap_or_default();
    while !text.len().is_multiple_of(4) {
        text.push(b' ');
    }
    let total = 12 + 8 + text.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(text.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&text);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(bin);
    out
}
