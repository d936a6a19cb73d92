//! The bundled models a link can name (`model=bunny`): the Stanford bunny (a GLB
//! converted once from the `bunny` npm package, `web/tools/bunny-glb.mjs`), an
//! open bowl that breaks shadow volumes on purpose, and a torus knot at three
//! sizes for the cost figures. Each is built once per process and shared.

use super::{Model, ModelError};
use glam::Vec3;
use std::sync::{Arc, OnceLock};

/// The bunny's file (Stanford 3D Scanning Repository, via npm `bunny` 1.0.1,
/// public domain): 1 839 vertices, 3 674 triangles.
#[cfg(not(target_arch = "wasm32"))]
pub const BUNNY_GLB: &[u8] = include_bytes!("../../../../lessons/models/bunny.glb");

/// The bunny file's hash: a dropped copy of it is known as the bundled bunny.
pub const BUNNY_HASH: u64 =
    shadowlab_model_loader::fnv1a(include_bytes!("../../../../lessons/models/bunny.glb"));

/// One bundled sample: its URL name and what the panel says of it.
pub struct Sample {
    pub name: &'static str,
    /// What the model is called once loaded.
    pub title: &'static str,
    pub label: shadowlab_i18n::Tr,
    /// Its file's hash, where it is a file (`lessons/models/<name>.glb`, which the
    /// site serves as `models/<name>.glb`); `None`: generated here.
    pub hash: Option<u64>,
    build: fn() -> Result<Model, ModelError>,
}

use shadowlab_i18n::Tr;

pub const SAMPLES: &[Sample] = &[
    Sample {
        name: "bunny",
        title: "Stanford bunny",
        label: Tr::new("Stanford bunny (3 674 triangles)", "Стэнфордский кролик (3 674 треугольника)"),
        hash: Some(BUNNY_HASH),
        build: bunny,
    },
    Sample {
        name: "bowl",
        title: "open bowl",
        label: Tr::new("Open bowl (breaks shadow volumes)", "Открытая чаша (ломает теневые объёмы)"),
        hash: None,
        build: || bowl(48, 12),
    },
    Sample {
        name: "knot",
        title: "torus knot",
        label: Tr::new("Torus knot, 10k triangles", "Торический узел, 10 тыс."),
        hash: None,
        build: || knot(10_000),
    },
    Sample {
        name: "knot-100k",
        title: "torus knot",
        label: Tr::new("Torus knot, 100k triangles", "Торический узел, 100 тыс."),
        hash: None,
        build: || knot(100_000),
    },
    Sample {
        name: "knot-1m",
        title: "torus knot",
        label: Tr::new("Torus knot, 1M triangles", "Торический узел, 1 млн"),
        hash: None,
        build: || knot(1_000_000),
    },
];

/// The sample called `name`, built on first use; `Err`: the sentence for the URL.
pub fn get(name: &str) -> Result<Arc<Model>, String> {
    type Built = std::sync::Mutex<Vec<(&'static str, Arc<Model>)>>;
    static BUILT: OnceLock<Built> = OnceLock::new();
    let sample = SAMPLES.iter().find(|s| s.name == name).ok_or_else(|| {
        let names: Vec<&str> = SAMPLES.iter().map(|s| s.name).collect();
        format!("model={name}: no such bundled model; the bundled ones are {} (or none)", names.join(", "))
    })?;
    let built = BUILT.get_or_init(Default::default);
    let mut built = built.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, m)) = built.iter().find(|(n, _)| *n == name) {
        return Ok(m.clone());
    }
    let mut model = (sample.build)().map_err(|e| format!("model={name}: {e}"))?;
    model.sample = Some(sample.name);
    model.name = sample.title.to_string();
    let model = Arc::new(model);
    built.push((sample.name, model.clone()));
    Ok(model)
}

#[cfg(not(target_arch = "wasm32"))]
fn bunny() -> Result<Model, ModelError> {
    super::gltf::load("bunny.glb", BUNNY_GLB)
}

/// On the page the file comes through the page's loader ([`Sample::hash`]).
#[cfg(target_arch = "wasm32")]
fn bunny() -> Result<Model, ModelError> {
    Err(ModelError::NotGltf("the page loads models/bunny.glb through its model loader".into()))
}

/// A hemispherical shell open at the top, one-sided (its faces outward, down and
/// out): `segments` around, `rings` from the bottom pole to the rim. Its rim is
/// `segments` open edges.
pub fn bowl(segments: u32, rings: u32) -> Result<Model, ModelError> {
    let mut positions = vec![Vec3::new(0.0, -1.0, 0.0)];
    for r in 1..=rings {
        let theta = std::f32::consts::FRAC_PI_2 * r as f32 / rings as f32;
        for s in 0..segments {
            let phi = std::f32::consts::TAU * s as f32 / segments as f32;
            positions.push(Vec3::new(theta.sin() * phi.cos(), -theta.cos(), -theta.sin() * phi.sin()));
        }
    }
    let ring = |r: u32, s: u32| 1 + (r - 1) * segments + s % segments;
    let mut indices = Vec::new();
    for s in 0..segments {
        indices.extend_from_slice(&[0, ring(1, s + 1), ring(1, s)]);
    }
    for r in 1..rings {
        for s in 0..segments {
            let (a, b, c, d) = (ring(r, s), ring(r, s + 1), ring(r + 1, s), ring(r + 1, s + 1));
            indices.extend_from_slice(&[a, b, d, a, d, c]);
        }
    }
    Model::new("open bowl", positions, indices, None)
}

/// A (2, 3) torus knot's tube, closed, with about `triangles` triangles.
pub fn knot(triangles: usize) -> Result<Model, ModelError> {
    // 2 × along × around triangles, the tube 12 times longer than around.
    let around = (((triangles as f32) / 24.0).sqrt().round() as u32).max(6);
    let along = around * 12;
    let curve = |t: f32| {
        let (p, q) = (2.0, 3.0);
        let r = 2.0 + (q * t).cos();
        Vec3::new(r * (p * t).cos(), -(q * t).sin(), r * (p * t).sin())
    };
    let mut positions = Vec::with_capacity((along * around) as usize);
    for i in 0..along {
        let t = std::f32::consts::TAU * i as f32 / along as f32;
        let dt = 1e-3;
        let (c, ahead) = (curve(t), curve(t + dt));
        let tangent = (ahead - c).normalize();
        let normal = tangent.cross(Vec3::Y).normalize();
        let binormal = tangent.cross(normal);
        for k in 0..around {
            let psi = std::f32::consts::TAU * k as f32 / around as f32;
            positions.push(c + (normal * psi.cos() + binormal * psi.sin()) * 0.45);
        }
    }
    let at = |i: u32, k: u32| (i % along) * around + k % around;
    let mut indices = Vec::with_capacity((along * around * 6) as usize);
    for i in 0..along {
        for k in 0..around {
            let (a, b, c, d) = (at(i, k), at(i + 1, k), at(i, k + 1), at(i + 1, k + 1));
            indices.extend_from_slice(&[a, c, d, a, d, b]);
        }
    }
    Model::new("torus knot", positions, indices, None)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_knots_have_about_their_triangles() {
        for n in [10_000, 100_000] {
            let k = knot(n).unwrap();
            let ratio = k.triangle_count() as f32 / n as f32;
            assert!((0.85..1.15).contains(&ratio), "{n}: {}", k.triangle_count());
        }
    }

    /// The knot's tube is closed and faces out: its signed volume (the divergence
    /// theorem over its faces) is positive, near the tube's π r² × length.
    #[test]
    fn the_knot_faces_out() {
        let k = knot(20_000).unwrap();
        let volume: f32 = k
            .indices
            .chunks_exact(3)
            .map(|t| {
                let [a, b, c] = [0, 1, 2].map(|i| k.positions[t[i] as usize]);
                a.dot(b.cross(c)) / 6.0
            })
            .sum();
        assert!(volume > 0.0, "{volume}");
        assert!(get("nope").unwrap_err().contains("bunny"));
    }
}
