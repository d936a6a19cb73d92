//! The parser (the `parse` feature).

use crate::{fnv1a, ModelError, Triangles, MAX_BYTES, MAX_TRIANGLES};
use ::gltf::json::{self, accessor, mesh::Mode, validation::Checked};
use base64::Engine;
use glam::{Mat4, Quat, Vec3};

/// Nodes nested deeper than this are refused (a file may also loop its nodes).
const MAX_DEPTH: usize = 64;

/// Reads a file's triangles, or says in one sentence why it cannot.
pub fn load(bytes: &[u8]) -> Result<Triangles, ModelError> {
    if bytes.len() > MAX_BYTES {
        return Err(ModelError::TooLarge { size: bytes.len() });
    }
    let looks_like_json = bytes.iter().find(|b| !b.is_ascii_whitespace()) == Some(&b'{');
    if !bytes.starts_with(b"glTF") && !looks_like_json {
        return Err(ModelError::NotGltf(
            "the file is not glTF: neither a binary .glb (it starts with \"glTF\") nor a .gltf's JSON".into(),
        ));
    }
    // The crate subtracts the header from its declared length unchecked (gltf
    // 1.4.1, binary.rs): a length under the header's 12 bytes is refused here.
    if bytes.starts_with(b"glTF") {
        let declared = bytes.get(8..12).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]));
        if declared.is_none_or(|n| n < 12) {
            return Err(ModelError::NotGltf(
                "the .glb is truncated or corrupt: its header is cut short".into(),
            ));
        }
    }
    let file = ::gltf::Gltf::from_slice_without_validation(bytes).map_err(|e| match e {
        ::gltf::Error::Binary(e) => ModelError::NotGltf(format!("the .glb is truncated or corrupt: {e}")),
        ::gltf::Error::Deserialize(e) => {
            ModelError::NotGltf(format!("the file's glTF JSON does not parse: {e}"))
        }
        e => ModelError::NotGltf(format!("the file is not glTF 2.0: {e}")),
    })?;
    let root = file.document.as_json();
    if let Some(ext) = root.extensions_required.first() {
        return Err(match ext.as_str() {
            "KHR_draco_mesh_compression" => ModelError::Compressed("Draco (KHR_draco_mesh_compression)"),
            "EXT_meshopt_compression" | "KHR_meshopt_compression" => {
                ModelError::Compressed("meshopt (EXT_meshopt_compression)")
            }
            other => ModelError::Extension(other.to_string()),
        });
    }
    validate(root)?;
    let buffers = buffers(root, file.blob.as_deref())?;

    let mut out = Out::default();
    let scene = root.scene.map(|s| s.value()).unwrap_or(0);
    match root.scenes.get(scene) {
        Some(scene) => {
            for node in &scene.nodes {
                out.node(root, &buffers, node.value(), Mat4::IDENTITY, 0)?;
            }
        }
        // No scene: every mesh as it is (the spec allows a file of meshes alone).
        None => {
            for mesh in 0..root.meshes.len() {
                out.mesh(root, &buffers, mesh, Mat4::IDENTITY)?;
            }
        }
    }
    let mut left_out = Vec::new();
    if !root.materials.is_empty() || !root.textures.is_empty() {
        left_out.push("materials and textures");
    }
    if !root.animations.is_empty() || !root.skins.is_empty() {
        left_out.push("animation and skins");
    }
    if out.skipped > 0 {
        left_out.push("points and lines");
    }
    let note = (!left_out.is_empty()).then(|| {
        format!("drawn as its triangles alone, in one colour: its {} are left out", left_out.join(", "))
    });
    if out.indices.is_empty() {
        return Err(ModelError::NoTriangles);
    }
    Ok(Triangles {
        positions: out.positions.iter().map(|p| p.to_array()).collect(),
        indices: out.indices,
        note,
        hash: fnv1a(bytes),
    })
}

fn validate(root: &json::Root) -> Result<(), ModelError> {
    use json::validation::Validate;
    // The crate's validator reads a primitive's POSITION accessor before it checks
    // that the accessor exists (gltf-json 1.4.1, mesh.rs): checked here first.
    for (m, mesh) in root.meshes.iter().enumerate() {
        for primitive in &mesh.primitives {
            let used = primitive.attributes.values().chain(&primitive.indices);
            if let Some(a) = used.map(|a| a.value()).find(|a| *a >= root.accessors.len()) {
                return Err(ModelError::Malformed(format!(
                    "the file is not valid glTF 2.0: a primitive of mesh {m} names accessor {a}, and there are {}",
                    root.accessors.len()
                )));
            }
        }
    }
    let mut first: Option<String> = None;
    root.validate(root, json::Path::new, &mut |path, error| {
        first.get_or_insert_with(|| format!("the file is not valid glTF 2.0: {} {error}", path()));
    });
    first.map_or(Ok(()), |e| Err(ModelError::Malformed(e)))
}

/// Every buffer's bytes: the GLB's binary chunk, or a `data:` URI decoded.
fn buffers<'a>(
    root: &json::Root,
    blob: Option<&'a [u8]>,
) -> Result<Vec<std::borrow::Cow<'a, [u8]>>, ModelError> {
    let mut out = Vec::new();
    for (i, buffer) in root.buffers.iter().enumerate() {
        let bytes: std::borrow::Cow<[u8]> = match &buffer.uri {
            None => blob
                .ok_or_else(|| {
                    ModelError::Malformed(format!(
                        "buffer {i} is the GLB's binary chunk, which the file lacks"
                    ))
                })?
                .into(),
            Some(uri) if uri.starts_with("data:") => {
                let (_, data) = uri
                    .split_once(";base64,")
                    .ok_or_else(|| ModelError::Malformed(format!("buffer {i}'s data URI is not base64")))?;
                base64::engine::general_purpose::STANDARD
                    .decode(data)
                    .map_err(|e| ModelError::Malformed(format!("buffer {i}'s base64 does not decode: {e}")))?
                    .into()
            }
            Some(uri) => {
                let shown: String = uri.chars().take(60).collect();
                return Err(ModelError::ExternalBuffer(i, shown));
            }
        };
        if (bytes.len() as u64) < buffer.byte_length.0 {
            return Err(ModelError::Malformed(format!(
                "buffer {i} has {} bytes, less than the {} it declares (truncated?)",
                bytes.len(),
                buffer.byte_length.0
            )));
        }
        out.push(bytes);
    }
    Ok(out)
}

#[derive(Default)]
struct Out {
    positions: Vec<Vec3>,
    indices: Vec<u32>,
    /// Primitives of points or lines.
    skipped: usize,
}

impl Out {
    fn node(
        &mut self,
        root: &json::Root,
        buffers: &[std::borrow::Cow<[u8]>],
        index: usize,
        parent: Mat4,
        depth: usize,
    ) -> Result<(), ModelError> {
        if depth > MAX_DEPTH {
            return Err(ModelError::Malformed(format!(
                "the scene's nodes nest deeper than {MAX_DEPTH} (or loop)"
            )));
        }
        let node = root.nodes.get(index).ok_or_else(|| ModelError::Malformed(format!("no node {index}")))?;
        let local = match node.matrix {
            Some(m) => Mat4::from_cols_array(&m),
            None => Mat4::from_scale_rotation_translation(
                Vec3::from(node.scale.unwrap_or([1.0; 3])),
                Quat::from_array(node.rotation.map_or([0.0, 0.0, 0.0, 1.0], |r| r.0)),
                Vec3::from(node.translation.unwrap_or([0.0; 3])),
            ),
        };
        let world = parent * local;
        if !world.is_finite() {
            return Err(ModelError::Malformed(format!("node {index}'s transform is not finite")));
        }
        if let Some(mesh) = node.mesh {
            self.mesh(root, buffers, mesh.value(), world)?;
        }
        for child in node.children.iter().flatten() {
            self.node(root, buffers, child.value(), world, depth + 1)?;
        }
        Ok(())
    }

    fn mesh(
        &mut self,
        root: &json::Root,
        buffers: &[std::borrow::Cow<[u8]>],
        index: usize,
        world: Mat4,
    ) -> Result<(), ModelError> {
        let mesh = root.meshes.get(index).ok_or_else(|| ModelError::Malformed(format!("no mesh {index}")))?;
        for primitive in &mesh.primitives {
            let mode = match primitive.mode {
                Checked::Valid(m) => m,
                Checked::Invalid => {
                    return Err(ModelError::Malformed("a primitive's mode is invalid".into()))
                }
            };
            if !matches!(mode, Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan) {
                self.skipped += 1;
                continue;
            }
            let position = primitive
                .attributes
                .iter()
                .find(|(s, _)| matches!(s, Checked::Valid(json::mesh::Semantic::Positions)))
                .map(|(_, a)| a.value())
                .ok_or_else(|| {
                    ModelError::Malformed(format!("a primitive of mesh {index} has no POSITION"))
                })?;
            let points = read_positions(root, buffers, position)?;
            let corners: Vec<u32> = match primitive.indices {
                Some(a) => read_indices(root, buffers, a.value())?,
                None => (0..points.len() as u32).collect(),
            };
            if let Some(&i) = corners.iter().find(|&&i| i as usize >= points.len()) {
                return Err(ModelError::IndexOutOfRange { index: i.into(), count: points.len() });
            }
            let base = self.positions.len();
            if let Some((k, p)) = points.iter().enumerate().find(|(_, p)| !p.is_finite()) {
                return Err(ModelError::NotFinite { index: base + k, value: format!("{p}") });
            }
            let triangles = triangle_list(mode, &corners);
            if self.indices.len() / 3 + triangles.len() / 3 > MAX_TRIANGLES {
                return Err(ModelError::TooManyTriangles {
                    count: self.indices.len() / 3 + triangles.len() / 3,
                });
            }
            // A mirroring transform turns the winding inside out: turn it back.
            let mirrored = world.determinant() < 0.0;
            self.positions.extend(points.iter().map(|p| world.transform_point3(*p)));
            for t in triangles.chunks_exact(3) {
                let t = if mirrored { [t[0], t[2], t[1]] } else { [t[0], t[1], t[2]] };
                self.indices.extend(t.map(|i| base as u32 + i));
            }
        }
        Ok(())
    }
}

/// A primitive's corners as a triangle list (strips alternate their winding).
fn triangle_list(mode: Mode, corners: &[u32]) -> Vec<u32> {
    match mode {
        Mode::TriangleStrip => (2..corners.len())
            .flat_map(|i| {
                let (a, b, c) = (corners[i - 2], corners[i - 1], corners[i]);
                if i % 2 == 0 {
                    [a, b, c]
                } else {
                    [b, a, c]
                }
            })
            .collect(),
        Mode::TriangleFan => {
            (2..corners.len()).flat_map(|i| [corners[0], corners[i - 1], corners[i]]).collect()
        }
        _ => corners[..corners.len() / 3 * 3].to_vec(),
    }
}

/// The bytes of each of an accessor's `count` elements of `size` bytes, checked
/// against its view and buffer.
fn elements<'b>(
    root: &json::Root,
    buffers: &'b [std::borrow::Cow<[u8]>],
    index: usize,
    size: usize,
) -> Result<Vec<&'b [u8]>, ModelError> {
    let bad = |what: String| ModelError::Malformed(format!("accessor {index}: {what}"));
    let a = root.accessors.get(index).ok_or_else(|| bad("does not exist".into()))?;
    if a.sparse.is_some() {
        return Err(bad("sparse accessors are not read".into()));
    }
    let count = usize::try_from(a.count.0).map_err(|_| bad("count too large".into()))?;
    if count > 3 * MAX_TRIANGLES + 2 {
        return Err(ModelError::TooManyTriangles { count: count / 3 });
    }
    let view_index = a.buffer_view.ok_or_else(|| bad("has no buffer view".into()))?.value();
    let view =
        root.buffer_views.get(view_index).ok_or_else(|| bad("its buffer view does not exist".into()))?;
    let buffer = buffers.get(view.buffer.value()).ok_or_else(|| bad("its buffer does not exist".into()))?;
    let view_start = view.byte_offset.map_or(0, |o| o.0);
    let view_end = view_start.checked_add(view.byte_length.0).ok_or_else(|| bad("view overflows".into()))?;
    if view_end > buffer.len() as u64 {
        return Err(bad(format!("its view ends at byte {view_end}, past its buffer's {}", buffer.len())));
    }
    let view_bytes = &buffer[view_start as usize..view_end as usize];
    let stride = view.byte_stride.map_or(size, |s| s.0);
    if stride < size {
        return Err(bad(format!("stride {stride} is less than its element's {size} bytes")));
    }
    let offset = a.byte_offset.map_or(0, |o| o.0) as usize;
    if count > 0 {
        let end = (count - 1)
            .checked_mul(stride)
            .and_then(|s| s.checked_add(offset))
            .and_then(|s| s.checked_add(size))
            .ok_or_else(|| bad("size overflows".into()))?;
        if end > view_bytes.len() {
            return Err(bad(format!(
                "its {count} elements end at byte {end}, past its view's {}",
                view_bytes.len()
            )));
        }
    }
    Ok((0..count).map(|i| &view_bytes[offset + i * stride..offset + i * stride + size]).collect())
}

fn component(a: &accessor::Accessor) -> Option<(accessor::ComponentType, accessor::Type)> {
    match (&a.component_type, &a.type_) {
        (Checked::Valid(c), Checked::Valid(t)) => Some((c.0, *t)),
        _ => None,
    }
}

fn read_positions(
    root: &json::Root,
    buffers: &[std::borrow::Cow<[u8]>],
    index: usize,
) -> Result<Vec<Vec3>, ModelError> {
    let a = root.accessors.get(index).ok_or_else(|| ModelError::Malformed(format!("no accessor {index}")))?;
    if component(a) != Some((accessor::ComponentType::F32, accessor::Type::Vec3)) {
        return Err(ModelError::Malformed(format!(
            "accessor {index}: positions must be three 32-bit floats (quantized positions are not read)"
        )));
    }
    let f = |b: &[u8], k: usize| f32::from_le_bytes([b[4 * k], b[4 * k + 1], b[4 * k + 2], b[4 * k + 3]]);
    Ok(elements(root, buffers, index, 12)?
        .into_iter()
        .map(|b| Vec3::new(f(b, 0), f(b, 1), f(b, 2)))
        .collect())
}

fn read_indices(
    root: &json::Root,
    buffers: &[std::borrow::Cow<[u8]>],
    index: usize,
) -> Result<Vec<u32>, ModelError> {
    use accessor::ComponentType as C;
    let a = root.accessors.get(index).ok_or_else(|| ModelError::Malformed(format!("no accessor {index}")))?;
    let size = match component(a) {
        Some((C::U8, accessor::Type::Scalar)) => 1,
        Some((C::U16, accessor::Type::Scalar)) => 2,
        Some((C::U32, accessor::Type::Scalar)) => 4,
        _ => {
            return Err(ModelError::Malformed(format!(
                "accessor {index}: indices must be unsigned 8-, 16- or 32-bit scalars"
            )))
        }
    };
    Ok(elements(root, buffers, index, size)?
        .into_iter()
        .map(|b| match size {
            1 => b[0] as u32,
            2 => u16::from_le_bytes([b[0], b[1]]) as u32,
            _ => u32::from_le_bytes([b[0], b[1], b[2], b[3]]),
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strips_and_fans_become_triangle_lists() {
        assert_eq!(triangle_list(Mode::TriangleStrip, &[0, 1, 2, 3, 4]), [0, 1, 2, 2, 1, 3, 2, 3, 4]);
        assert_eq!(triangle_list(Mode::TriangleFan, &[0, 1, 2, 3]), [0, 1, 2, 0, 2, 3]);
        assert_eq!(triangle_list(Mode::Triangles, &[0, 1, 2, 3]), [0, 1, 2]);
    }
}
