//! A student's own model: the glTF loader against triangles the test writes
//! itself, its refusals (one sentence each, nothing changed), a fuzz of mutated
//! files, the shadow-volumes lesson's edge counts against an independent count,
//! and every lesson's mask with the Stanford bunny against the ray tracer, held to
//! the same bar as the lesson's own scene.

mod common;

use common::{gpu, save, state};
use glam::{Mat4, Quat, Vec3};
use shadowlab::course::lesson::State;
use shadowlab::course::measure::measure;
use shadowlab::truth::model::gltf::{glb, load, Primitive};
use shadowlab::truth::model::{samples, Model, ModelError, MAX_BYTES};
use shadowlab::truth::silhouette::Adjacency;
use std::collections::HashMap;
use std::sync::Arc;

fn triangles_of(model: &Model) -> Vec<[Vec3; 3]> {
    model.triangles().collect()
}

fn close(a: &[[Vec3; 3]], b: &[[Vec3; 3]]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(x, y)| x.iter().zip(y).all(|(p, q)| (*p - *q).length() < 1e-5))
}

/// Two primitives under their own nodes: an indexed triangle list moved by a
/// translation and a turn, and an unindexed strip scaled by a mirror (which the
/// loader turns back to counter-clockwise). The world triangles are computed here,
/// by hand, from the same corners.
#[test]
fn a_written_gltf_loads_into_exactly_its_world_triangles() {
    let quad = vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
    let list_matrix = Mat4::from_rotation_translation(Quat::from_rotation_y(0.5), Vec3::new(1.0, 2.0, 3.0));
    let strip = vec![Vec3::ZERO, Vec3::Z, Vec3::X, Vec3::new(1.0, 0.0, 1.0), Vec3::new(2.0, 0.0, 0.0)];
    let mirror = Mat4::from_scale(Vec3::new(-2.0, 1.0, 1.0));
    let bytes = glb(&[
        Primitive {
            positions: quad.clone(),
            indices: Some(vec![0, 1, 2, 0, 2, 3]),
            mode: 4,
            matrix: list_matrix,
        },
        Primitive { positions: strip.clone(), indices: None, mode: 5, matrix: mirror },
    ]);
    let model = load("written.glb", &bytes).unwrap();

    let at = |m: Mat4, p: Vec3| m.transform_point3(p);
    let mut expected: Vec<[Vec3; 3]> =
        [[0, 1, 2], [0, 2, 3]].iter().map(|t| t.map(|i| at(list_matrix, quad[i]))).collect();
    // The strip: (0 1 2), (2 1 3) as its odd triangle runs, (2 3 4); mirrored, each reversed.
    for [a, b, c] in [[0, 1, 2], [2, 1, 3], [2, 3, 4]] {
        expected.push([a, c, b].map(|i| at(mirror, strip[i])));
    }
    let got = triangles_of(&model);
    assert!(close(&got, &expected), "got {got:?}\nexpected {expected:?}");
    assert!(model.note.is_none());

    // The same file as a .gltf with its buffer embedded as a data URI reads the same.
    let mut json = embedded(&bytes);
    let embedded = load("written.gltf", &serde_json::to_vec(&json).unwrap()).unwrap();
    assert!(close(&triangles_of(&embedded), &expected));

    // Every node of the default scene counts, children with their parents' transforms.
    json["nodes"][0]["children"] = serde_json::json!([1]);
    json["scenes"][0]["nodes"] = serde_json::json!([0]);
    let nested = load("nested.gltf", &serde_json::to_vec(&json).unwrap()).unwrap();
    let got = triangles_of(&nested);
    let child = list_matrix * mirror;
    let strip_world: Vec<[Vec3; 3]> = [[0, 1, 2], [2, 1, 3], [2, 3, 4]]
        .iter()
        .map(|[a, b, c]| [*a, *c, *b].map(|i| at(child, strip[i])))
        .collect();
    assert!(close(&got[2..], &strip_world), "the child node is under its parent's transform");
}

/// A GLB (as `glb` writes it: the JSON chunk, then the binary one) as a `.gltf`'s
/// JSON, its buffer embedded as a data URI.
fn embedded(glb: &[u8]) -> serde_json::Value {
    use base64::Engine as _;
    let json_len = u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize;
    let mut json: serde_json::Value = serde_json::from_slice(&glb[20..20 + json_len]).unwrap();
    let bin = &glb[20 + json_len + 8..];
    let data = base64::engine::general_purpose::STANDARD.encode(bin);
    json["buffers"][0]["uri"] = format!("data:application/octet-stream;base64,{data}").into();
    json
}

/// A written file with one thing wrong, as JSON text.
fn edited(edit: impl FnOnce(&mut serde_json::Value)) -> Vec<u8> {
    let bytes = glb(&[Primitive {
        positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
        indices: Some(vec![0, 1, 2]),
        mode: 4,
        matrix: Mat4::IDENTITY,
    }]);
    let mut json = embedded(&bytes);
    edit(&mut json);
    serde_json::to_vec(&json).unwrap()
}

/// Each bad file gets its one sentence, and the state that was asked to take it
/// keeps its scene.
#[test]
fn bad_files_are_refused_with_a_sentence() {
    let good = glb(&[Primitive {
        positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
        indices: Some(vec![0, 1, 2]),
        mode: 4,
        matrix: Mat4::IDENTITY,
    }]);
    let nan_bin = glb(&[Primitive {
        positions: vec![Vec3::ZERO, Vec3::new(f32::NAN, 0.0, 0.0), Vec3::Y],
        indices: None,
        mode: 4,
        matrix: Mat4::IDENTITY,
    }]);
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("not glTF", b"solid cube\nfacet normal 0 0 1\n".to_vec(), "not glTF"),
        ("a PNG", b"\x89PNG\r\n\x1a\n0000".to_vec(), "not glTF"),
        ("truncated", good[..good.len() - 7].to_vec(), "truncated or corrupt"),
        ("header only", good[..12].to_vec(), "truncated or corrupt"),
        ("external buffer", edited(|j| j["buffers"][0]["uri"] = "mesh.bin".into()), "external file"),
        (
            "Draco",
            edited(|j| j["extensionsRequired"] = serde_json::json!(["KHR_draco_mesh_compression"])),
            "Draco",
        ),
        (
            "meshopt",
            edited(|j| j["extensionsRequired"] = serde_json::json!(["EXT_meshopt_compression"])),
            "meshopt",
        ),
        ("no triangles", edited(|j| j["meshes"][0]["primitives"][0]["mode"] = 1.into()), "no triangles"),
        ("no scene meshes", edited(|j| j["scenes"][0]["nodes"] = serde_json::json!([])), "no triangles"),
        ("NaN", nan_bin, "not a finite point"),
        (
            "index out of range",
            edited(|j| {
                // Positions keep 3 vertices; the indices' view is re-pointed at the
                // positions' bytes from the second vertex, (1, 0, 0): 1.0 read as a u32 is huge.
                j["bufferViews"][1] = j["bufferViews"][0].clone();
                j["accessors"][1]["byteOffset"] = 12.into();
                j["accessors"][1]["count"] = 3.into();
            }),
            "points past",
        ),
        (
            "a view past its buffer",
            edited(|j| j["bufferViews"][0]["byteLength"] = 4096.into()),
            "past its buffer",
        ),
        ("too many triangles", edited(|j| j["accessors"][1]["count"] = 30_000_000.into()), "more than the"),
        ("not JSON", b"{ \"asset\": ".to_vec(), "does not parse"),
        (
            "quantized positions",
            edited(|j| j["accessors"][0]["componentType"] = 5122.into()),
            "32-bit floats",
        ),
    ];
    let mut st = State::new(shadowlab::course::lessons::find("shadow-maps").unwrap(), 8192);
    let before = st.clone();
    for (what, bytes, says) in cases {
        let e = load("bad", &bytes).map(|m| m.triangle_count()).unwrap_err().to_string();
        assert!(e.contains(says), "{what}: `{e}` does not say `{says}`");
        assert!(!e.contains('\n') && e.len() < 400, "{what}: one sentence: {e}");
        assert_eq!(st, before);
    }
    let huge = vec![0u8; MAX_BYTES + 1];
    assert!(matches!(load("huge", &huge), Err(ModelError::TooLarge { .. })));
    assert!(load("huge", &huge).unwrap_err().to_string().contains("64 MB"));
    // A bad model name in a link changes nothing either, and says which names there are.
    let e = st.apply("model", "teapot").unwrap_err().to_string();
    assert!(e.contains("bunny") && e.contains("bowl"), "{e}");
    assert_eq!(st, before);
    assert!(st.apply("model-scale", "2").unwrap_err().to_string().contains("no model"));
    assert_eq!(st, before);
    // The cascades' scene is its own.
    let mut cascades = State::new(shadowlab::course::lessons::find("cascades").unwrap(), 8192);
    let e = cascades.apply("model", "bunny").unwrap_err().to_string();
    assert!(e.contains("own scene"), "{e}");
}

/// A small, seeded generator (the test's own, so the cases are the same everywhere).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        self.0 >> 33
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// 6 000 mutated files through the loader: flipped bytes, cut files, spliced
/// chunks, and numbers in the JSON changed to odd ones. None may panic; each
/// refusal has a sentence, and each file that loads has finite, in-range
/// triangles.
#[test]
fn mutated_files_never_panic() {
    let seeds = [
        samples::BUNNY_GLB.to_vec(),
        glb(&[
            Primitive {
                positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z],
                indices: Some(vec![0, 1, 2, 0, 2, 3]),
                mode: 4,
                matrix: Mat4::from_translation(Vec3::ONE),
            },
            Primitive {
                positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::ONE],
                indices: None,
                mode: 6,
                matrix: Mat4::IDENTITY,
            },
        ]),
        edited(|_| {}),
    ];
    let odd =
        ["-1", "0", "4294967295", "18446744073709551615", "1e309", "null", "\"x\"", "[]", "3", "99999999"];
    let mut rng = Rng(0x5eed_0042);
    let (mut loaded, mut refused) = (0, 0);
    for case in 0..6_000 {
        let seed = &seeds[case % seeds.len()];
        let mut bytes = seed.clone();
        match rng.below(4) {
            0 => {
                for _ in 0..1 + rng.below(8) {
                    let i = rng.below(bytes.len());
                    bytes[i] ^= 1 << rng.below(8);
                }
            }
            1 => bytes.truncate(rng.below(bytes.len())),
            2 => {
                let (a, b) = (rng.below(bytes.len()), rng.below(bytes.len()));
                let piece: Vec<u8> = bytes[a.min(b)..a.max(b)].to_vec();
                let at = rng.below(bytes.len());
                bytes.splice(at..at, piece);
            }
            _ => {
                // A number in the JSON replaced by an odd value.
                let text = String::from_utf8_lossy(&bytes).into_owned();
                let digits: Vec<usize> = text
                    .char_indices()
                    .filter(|(i, c)| {
                        c.is_ascii_digit() && *i < 4096 && !text[..*i].ends_with(|p: char| p.is_ascii_digit())
                    })
                    .map(|(i, _)| i)
                    .collect();
                if let Some(&at) = digits.get(rng.below(digits.len())) {
                    let end = text[at..]
                        .find(|c: char| !c.is_ascii_digit() && c != '.')
                        .map_or(text.len(), |e| at + e);
                    let value = odd[rng.below(odd.len())];
                    let mut out = bytes[..at].to_vec();
                    out.extend_from_slice(value.as_bytes());
                    out.extend_from_slice(&bytes[end..]);
                    bytes = out;
                }
            }
        }
        match load("fuzz", &bytes) {
            Ok(model) => {
                loaded += 1;
                assert!(model.positions.iter().all(|p| p.is_finite()), "case {case}");
                assert!(model.indices.iter().all(|&i| (i as usize) < model.positions.len()), "case {case}");
                assert!(model.triangle_count() > 0);
            }
            Err(e) => {
                refused += 1;
                assert!(e.to_string().len() > 10, "case {case}: `{e}` says nothing");
            }
        }
    }
    println!("fuzz: {loaded} loaded, {refused} refused");
    assert!(loaded > 100 && refused > 1000, "the mutations reach both: {loaded} loaded, {refused} refused");
}

/// The edges counted here, independently of the lesson's adjacency: corners
/// welded by exact position, each undirected edge with its triangles' directions.
fn independent_edge_counts(mesh: &shadowlab::truth::scene::Mesh) -> (usize, usize) {
    let mut ids: HashMap<[u32; 3], usize> = HashMap::new();
    let mut id = |p: Vec3| {
        let n = ids.len();
        *ids.entry(p.to_array().map(|c| (c + 0.0).to_bits())).or_insert(n)
    };
    let mut edges: HashMap<(usize, usize), Vec<bool>> = HashMap::new();
    for t in mesh.indices.chunks_exact(3) {
        let v = [0, 1, 2].map(|k| id(mesh.positions[t[k] as usize]));
        if v[0] == v[1] || v[1] == v[2] || v[0] == v[2] {
            continue;
        }
        for k in 0..3 {
            let (a, b) = (v[k], v[(k + 1) % 3]);
            edges.entry((a.min(b), a.max(b))).or_default().push(a < b);
        }
    }
    let open = edges.values().filter(|d| d.len() == 1).count();
    let bad = edges.values().filter(|d| d.len() > 2 || (d.len() == 2 && d[0] == d[1])).count();
    (open, bad)
}

#[test]
fn open_edges_are_counted_and_closed_meshes_report_none() {
    let plane = shadowlab::truth::scene::Plane { point: Vec3::ZERO, normal: Vec3::Y };
    for (name, expected_open) in [("bowl", Some(48)), ("knot", Some(0)), ("bunny", None)] {
        let model = samples::get(name).unwrap();
        let mesh = shadowlab::truth::model::Placed::new(model).mesh(&plane);
        let t = Adjacency::new(&mesh).topology;
        let (open, bad) = independent_edge_counts(&mesh);
        println!("{name}: {} open, {} non-manifold edges", t.open_edges, t.non_manifold_edges);
        assert_eq!((t.open_edges, t.non_manifold_edges), (open, bad), "{name}");
        if let Some(expected) = expected_open {
            assert_eq!(t.open_edges, expected, "{name}: the bowl's rim has 48 edges, the knot none");
        }
    }
    for mesh in shadowlab::truth::scene::Scene::demo(Default::default()).occluders() {
        assert!(Adjacency::new(mesh).topology.is_closed(), "{} is closed", mesh.name);
    }
}

/// Each lesson on its default state, with its own occluders and with the bunny in
/// their place: the bunny's mask must agree with the ray tracer to the same bar.
/// The bars are the lessons' own tests' default-state bars (99%, shadow volumes
/// 99.5%; vertex shadows, which shades the receiver per vertex of a coarse grid,
/// 90%, and light maps 97%, whose texels blur the edge), at the tests' 320×180.
#[test]
fn every_lesson_agrees_with_the_bunny_as_with_its_own_scene() {
    let gpu = gpu();
    let bunny = samples::get("bunny").unwrap();
    let bars = [
        ("vertex-shadows", 0.90),
        ("projected-shadows", 0.99),
        ("shadow-volumes", 0.995),
        ("shadow-maps", 0.99),
        ("light-maps", 0.97),
        ("soft-shadows", 0.99),
    ];
    for (lesson, bar) in bars {
        let own = state(&gpu, lesson, &[]);
        let mut with = own.clone();
        with.set_model(Some(bunny.clone())).unwrap();
        let a = measure(&gpu, own, 320, 180, None).unwrap();
        let b = measure(&gpu, with, 320, 180, None).unwrap();
        save(&format!("model-{lesson}-bunny"), &b);
        println!("{lesson}: own scene {:.4}, bunny {:.4}", a.stats.agreement(), b.stats.agreement());
        assert!(a.stats.agreement() >= bar, "{lesson}, own scene: {:.4} < {bar}", a.stats.agreement());
        assert!(b.stats.agreement() >= bar, "{lesson}, bunny: {:.4} < {bar}", b.stats.agreement());
        // Not the empty floor: the bunny's shadow is in the truth, a few % of the view.
        let shadowed = b.truth.pixels.iter().filter(|p| p.mesh.is_some() && !p.lit).count();
        assert!(shadowed * 100 > b.stats.covered, "{lesson}: the bunny casts {shadowed} shadowed pixels");
    }
}

/// The open bowl breaks shadow volumes, as the lesson says it does, and only them:
/// shadow maps draw it as the ray tracer does.
#[test]
fn the_open_bowl_breaks_the_stencil_count() {
    let gpu = gpu();
    let bowl = samples::get("bowl").unwrap();
    let mut results = Vec::new();
    for lesson in ["shadow-volumes", "shadow-maps"] {
        let mut st = state(&gpu, lesson, &[]);
        st.set_model(Some(Arc::clone(&bowl))).unwrap();
        let m = measure(&gpu, st, 320, 180, None).unwrap();
        save(&format!("model-{lesson}-bowl"), &m);
        println!("{lesson}, bowl: {:.4}", m.stats.agreement());
        results.push(m.stats.agreement());
    }
    assert!(results[0] < 0.95, "shadow volumes over an open mesh: {:.4}", results[0]);
    assert!(results[1] >= 0.99, "shadow maps over the bowl: {:.4}", results[1]);
}
