//! Uniform structs with one description: [`gpu_struct!`](crate::gpu_struct) declares
//! the Rust side (`#[repr(C)]`, `Pod`) and records each field's name, offset, size
//! and scalar kind; a test holds that record against the WGSL struct of the same
//! name, as naga lays it out ([`check`]). A field added, moved or retyped on one side
//! only fails that test, where a size assert would pass a swapped pair.

/// One field of a [`GpuStruct`]: its name, byte offset, byte size, and the scalar
/// its elements are (`"f32"`, `"u32"`, `"i32"`).
#[derive(Clone, Copy, Debug)]
pub struct Field {
    pub name: &'static str,
    pub offset: usize,
    pub size: usize,
    pub scalar: &'static str,
}

/// A struct the GPU reads, as [`gpu_struct!`](crate::gpu_struct) records it.
pub trait GpuStruct: bytemuck::Pod {
    /// The struct's name, which the WGSL struct shares.
    const NAME: &'static str;
    const FIELDS: &'static [Field];
}

/// The scalar a Rust field type is made of: the last of `f32`, `u32`, `i32` its
/// spelling names (`[f32; 4]`, `[[f32; 4]; 4]`, `u32`).
pub const fn scalar_of(ty: &'static str) -> &'static str {
    let b = ty.as_bytes();
    let mut i = b.len();
    while i >= 3 {
        let (x, y, z) = (b[i - 3], b[i - 2], b[i - 1]);
        if y == b'3' && z == b'2' {
            match x {
                b'f' => return "f32",
                b'u' => return "u32",
                b'i' => return "i32",
                _ => {}
            }
        }
        i -= 1;
    }
    "?"
}

/// Declares a `#[repr(C)]`, `Pod` struct and its [`GpuStruct`] record, in one place:
///
/// ```ignore
/// shadowlab::gpu_struct! {
///     /// What the camera pass reads.
///     struct Uniforms {
///         clip_from_world: [f32; 16],
///         bias: f32,
///         _pad: [f32; 3],
///     }
/// }
/// ```
///
/// Fields whose names start with `_` are padding: [`check`] skips them on both sides
/// and compares the structs' sizes instead.
#[macro_export]
macro_rules! gpu_struct {
    ($(#[$meta:meta])* $vis:vis struct $name:ident {
        $($(#[$fmeta:meta])* $fvis:vis $field:ident : $ty:ty),* $(,)?
    }) => {
        $(#[$meta])*
        #[repr(C)]
        #[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
        $vis struct $name { $($(#[$fmeta])* $fvis $field: $ty),* }

        impl $crate::gpu::layout::GpuStruct for $name {
            const NAME: &'static str = stringify!($name);
            const FIELDS: &'static [$crate::gpu::layout::Field] = &[$(
                $crate::gpu::layout::Field {
                    name: stringify!($field),
                    offset: std::mem::offset_of!($name, $field),
                    size: std::mem::size_of::<$ty>(),
                    scalar: $crate::gpu::layout::scalar_of(stringify!($ty)),
                }
            ),*];
        }
    };
}

/// Whether `T` and the WGSL struct named `T::NAME` in `wgsl` (a whole module, the
/// prelude included) have the same fields in the same places: names, offsets, sizes
/// and scalar kinds of every field not named `_…`, and the same total size. The
/// message lists every difference. Native only (the tests'; the wasm has no naga
/// of its own).
#[cfg(not(target_arch = "wasm32"))]
pub fn check<T: GpuStruct>(wgsl: &str) -> Result<(), String> {
    let module = naga::front::wgsl::parse_str(wgsl).map_err(|e| e.emit_to_string(wgsl))?;
    let (_, ty) = module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some(T::NAME))
        .ok_or_else(|| format!("the WGSL has no struct {}", T::NAME))?;
    let naga::TypeInner::Struct { members, span } = &ty.inner else {
        return Err(format!("{} is not a struct in the WGSL", T::NAME));
    };
    let scalar = |inner: &naga::TypeInner| {
        let mut inner = inner;
        while let naga::TypeInner::Array { base, .. } = inner {
            inner = &module.types[*base].inner;
        }
        match inner.scalar() {
            Some(naga::Scalar { kind: naga::ScalarKind::Float, width: 4 }) => "f32",
            Some(naga::Scalar { kind: naga::ScalarKind::Uint, width: 4 }) => "u32",
            Some(naga::Scalar { kind: naga::ScalarKind::Sint, width: 4 }) => "i32",
            _ => "?",
        }
    };
    let wgsl_fields: Vec<(String, usize, usize, &str)> = members
        .iter()
        .filter_map(|m| {
            let name = m.name.clone().unwrap_or_default();
            let inner = &module.types[m.ty].inner;
            (!name.starts_with('_'))
                .then(|| (name, m.offset as usize, inner.size(module.to_ctx()) as usize, scalar(inner)))
        })
        .collect();
    let rust_fields: Vec<(String, usize, usize, &str)> = T::FIELDS
        .iter()
        .filter(|f| !f.name.starts_with('_'))
        .map(|f| (f.name.to_string(), f.offset, f.size, f.scalar))
        .collect();
    let mut problems = Vec::new();
    for k in 0..wgsl_fields.len().max(rust_fields.len()) {
        let (w, r) = (wgsl_fields.get(k), rust_fields.get(k));
        if w != r {
            let show = |f: Option<&(String, usize, usize, &str)>| {
                f.map_or("nothing".to_string(), |(n, o, s, k)| format!("{n}: {k}, {s} B at {o}"))
            };
            problems.push(format!("field {k}: WGSL has {}, Rust has {}", show(w), show(r)));
        }
    }
    if *span as usize != std::mem::size_of::<T>() {
        problems.push(format!("WGSL's struct is {span} B, Rust's {} B", std::mem::size_of::<T>()));
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(format!("{}:\n  {}", T::NAME, problems.join("\n  ")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    crate::gpu_struct! {
        struct Probe {
            m: [f32; 16],
            v: [f32; 4],
            count: u32,
            bias: f32,
            _pad: [f32; 2],
        }
    }

    const PROBE: &str =
        "struct Probe { m: mat4x4<f32>, v: vec4<f32>, count: u32, bias: f32, _p0: f32, _p1: f32 };";

    #[test]
    fn the_record_is_the_structs_layout() {
        let names: Vec<_> = Probe::FIELDS.iter().map(|f| (f.name, f.offset, f.size, f.scalar)).collect();
        assert_eq!(
            names,
            [
                ("m", 0, 64, "f32"),
                ("v", 64, 16, "f32"),
                ("count", 80, 4, "u32"),
                ("bias", 84, 4, "f32"),
                ("_pad", 88, 8, "f32")
            ]
        );
        assert_eq!(scalar_of("[[i32; 4]; 2]"), "i32");
    }

    #[test]
    fn a_matching_wgsl_struct_passes() {
        check::<Probe>(PROBE).unwrap();
    }

    #[test]
    fn every_kind_of_difference_is_named() {
        // Two fields swapped: the same size, which a size assert would pass.
        let swapped = PROBE.replace("count: u32, bias: f32", "bias: f32, count: u32");
        let e = check::<Probe>(&swapped).unwrap_err();
        assert!(e.contains("field 2") && e.contains("field 3"), "{e}");
        // A retyped field: u32 against f32, same size and place.
        let retyped = PROBE.replace("count: u32", "count: f32");
        assert!(check::<Probe>(&retyped).unwrap_err().contains("count"));
        // Padding added on one side: the named fields agree, the sizes do not.
        let long = PROBE.replace("_p1: f32", "_p1: f32, _p2: f32, _p3: f32, _p4: f32");
        assert!(
            check::<Probe>(&long).unwrap_err().contains("112 B"),
            "{}",
            check::<Probe>(&long).unwrap_err()
        );
        // Alignment: a vec4 after a scalar moves to the next 16 bytes in WGSL.
        let moved = "struct Probe { m: mat4x4<f32>, count: u32, v: vec4<f32>, bias: f32 };";
        assert!(check::<Probe>(moved).is_err());
        assert!(check::<Probe>("struct Other { x: f32 };").unwrap_err().contains("no struct Probe"));
    }
}
