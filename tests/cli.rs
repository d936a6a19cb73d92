//! The CLI as a user meets it: the three files of `render`, `lessons`, and one-line
//! errors with exit code 2 for bad input.

use std::process::Command;

fn shadowlab(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_shadowlab"))
        .args(args)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .expect("run shadowlab")
}

/// `args` (a `render` command) with `--out`, `--mask` and `--scene` into a temporary
/// folder of its own: the mask's and the scene's paths, and the run.
fn render_files(tag: &str, args: &[&str]) -> (std::path::PathBuf, std::path::PathBuf, std::process::Output) {
    let dir = std::env::temp_dir().join(format!("shadowlab-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (img, mask, scene) = (dir.join("img.png"), dir.join("mask.png"), dir.join("scene.json"));
    let files = [
        "--out",
        img.to_str().unwrap(),
        "--mask",
        mask.to_str().unwrap(),
        "--scene",
        scene.to_str().unwrap(),
    ];
    let o = shadowlab(&[args, &files[..]].concat());
    (mask, scene, o)
}

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn lessons_lists_ids_and_keys() {
    let o = shadowlab(&["lessons"]);
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    let line = text.lines().find(|l| l.starts_with("shadow-maps ")).expect("a shadow-maps line");
    for key in [
        "map-size=1024 (16..8192)",
        "(res sets map-size)",
        "bias=",
        "slope=",
        "filter=hardware",
        "pcf=",
        "inset=",
        "frustum=",
    ] {
        assert!(line.contains(key), "{key} missing from: {line}");
    }
}

#[test]
fn render_writes_image_mask_and_scene() {
    let dir = std::env::temp_dir().join(format!("shadowlab-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (img, mask, scene) = (dir.join("img.png"), dir.join("mask.png"), dir.join("scene.json"));
    let o = shadowlab(&[
        "render",
        "--lesson",
        "shadow-maps",
        "--out",
        img.to_str().unwrap(),
        "--mask",
        mask.to_str().unwrap(),
        "--scene",
        scene.to_str().unwrap(),
        "--size",
        "320x200",
        "--light",
        "1,6,2",
        "--res",
        "512",
        "--set",
        "filter=pcf",
        "--camera",
        "4,5,7",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let img = image::open(&img).unwrap();
    assert_eq!((img.width(), img.height()), (320, 200));
    let mask = image::open(&mask).unwrap();
    assert!(matches!(mask.color(), image::ColorType::La8), "mask is grey + alpha");
    let mask = mask.to_luma_alpha8();
    let covered = mask.pixels().filter(|p| p.0[1] == 255).count();
    let shadowed = mask.pixels().filter(|p| p.0[1] == 255 && p.0[0] < 128).count();
    assert!(covered > 320 * 200 / 4 && shadowed > 100, "covered {covered}, shadowed {shadowed}");
    assert!(mask.pixels().all(|p| p.0[1] == 0 || p.0[1] == 255));

    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&scene).unwrap()).unwrap();
    assert_eq!(json["lesson"], "shadow-maps");
    assert_eq!((json["width"].as_u64(), json["height"].as_u64()), (Some(320), Some(200)));
    assert_eq!(json["clip_from_world"].as_array().unwrap().len(), 16);
    assert_eq!(json["light_position"], serde_json::json!([1.0, 6.0, 2.0]));
    let lights = json["lights"].as_array().unwrap();
    assert_eq!(lights.len(), 1, "one point light");
    assert_eq!(
        (&lights[0]["kind"], &lights[0]["position"]),
        (&serde_json::json!("point"), &json["light_position"])
    );
    let meshes = json["meshes"].as_array().unwrap();
    assert_eq!(meshes.iter().filter(|m| m["role"] == "receiver").count(), 1);
    assert!(meshes.iter().filter(|m| m["role"] == "occluder").count() >= 3);
    for m in meshes {
        let n = m["positions"].as_array().unwrap().len() as u64;
        assert!(m["indices"].as_array().unwrap().iter().all(|i| i.as_u64().unwrap() < n));
    }
}

/// Recompute the truth from scene.json alone and check it against the mask: the
/// file holds everything needed.
#[test]
fn scene_json_is_enough_for_the_truth() {
    let dir = std::env::temp_dir().join(format!("shadowlab-truth-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (img, mask, scene) = (dir.join("img.png"), dir.join("mask.png"), dir.join("scene.json"));
    let o = shadowlab(&[
        "render",
        "--lesson",
        "shadow-maps",
        "--out",
        img.to_str().unwrap(),
        "--mask",
        mask.to_str().unwrap(),
        "--scene",
        scene.to_str().unwrap(),
        "--size",
        "320x180",
        "--res",
        "2048",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let json: shadowlab::edges::export::SceneJson =
        serde_json::from_str(&std::fs::read_to_string(&scene).unwrap()).unwrap();
    let truth = shadowlab::truth::reference::Truth::compute(
        &json.truth_meshes(),
        glam::Mat4::from_cols_array(&json.clip_from_world),
        json.light_position.into(),
        json.width,
        json.height,
    );
    let mask = image::open(&mask).unwrap().to_luma_alpha8();
    let rgba: Vec<u8> = mask.pixels().flat_map(|p| [p.0[0], 0, 0, p.0[1]]).collect();
    let (stats, _) = shadowlab::truth::reference::MaskStats::compare(&rgba, &truth, None);
    assert!(stats.agreement() > 0.99, "{stats:?}");
}

/// The soft-shadows lesson's scene.json holds its light whole (a disc, its centre,
/// the way it faces, its diameter), enough to recompute the area light's truth:
/// the mask agrees with it as `tests/soft_shadows.rs` measures (mean error over
/// the receiver 0.2% there for PCSS; the bar here, 1%, is the file's, not the
/// technique's). The stacked plate is among the meshes.
#[test]
fn scene_json_describes_the_area_light() {
    let args = [
        "render",
        "--lesson",
        "soft-shadows",
        "--size",
        "320x180",
        "--set",
        "light-size=1.5",
        "--set",
        "stacked=1",
    ];
    let (mask, scene, o) = render_files("area", &args);
    assert!(o.status.success(), "{}", stderr(&o));
    let json: shadowlab::edges::export::SceneJson =
        serde_json::from_str(&std::fs::read_to_string(&scene).unwrap()).unwrap();
    let [light] = &json.lights[..] else { panic!("one light: {:?}", json.lights) };
    assert_eq!((light.kind.as_str(), light.size), ("disc", 1.5));
    assert_eq!(light.position, json.light_position);
    assert!((glam::Vec3::from_array(light.facing).length() - 1.0).abs() < 1e-5);
    assert!(json.meshes.iter().any(|m| m.name == "plate"));
    use shadowlab::truth::{area, reference};
    let truth = reference::Truth::trace(reference::Tracer::new(
        &json.truth_meshes(),
        glam::Mat4::from_cols_array(&json.clip_from_world),
        area::SampledLight::new(light.to_area(), area::REFERENCE_SAMPLES),
        json.width,
        json.height,
    ));
    let mask = image::open(&mask).unwrap().to_luma_alpha8();
    let rgba: Vec<u8> = mask.pixels().flat_map(|p| [p.0[0], 0, 0, p.0[1]]).collect();
    let stats = reference::SoftStats::compare(&rgba, &truth, Some(shadowlab::truth::scene::Role::Receiver));
    assert!(stats.covered > 320 * 180 / 4 && stats.penumbra > 300, "{stats:?}");
    assert!(stats.mean_error < 0.01, "{stats:?}");
}

/// The smallest image is still an image: every lesson renders it without a GPU error.
#[test]
fn bench_at_one_pixel_runs_every_lesson() {
    let o = shadowlab(&["bench", "--size", "1x1", "--frames", "1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    for id in shadowlab::course::lessons::LESSONS.iter().map(|d| d.id) {
        assert!(out.contains(&format!("bench lesson={id} ")), "{id} missing from:\n{out}");
    }
}

/// A reader that stops early (`shadowlab lessons | head -1`) ends the output
/// quietly, with success: no panic about a broken pipe. The reader here is gone
/// before the program writes, so its first write meets the closed pipe.
#[test]
fn a_reader_that_stops_early_ends_the_output_quietly() {
    for args in [&["lessons"][..], &["--help"], &["shader", "--lesson", "shadow-maps", "--with-prelude"]] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_shadowlab"))
            .args(args)
            .env("XDG_RUNTIME_DIR", std::env::temp_dir())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .expect("run shadowlab");
        drop(child.stdout.take());
        let o = child.wait_with_output().unwrap();
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"), "{args:?}: {}", stderr(&o));
    }
}

#[test]
fn bad_input_is_one_line_and_exit_2() {
    for args in [
        vec!["render", "--lesson", "nope", "--out", "x.png"],
        vec!["render", "--lesson", "shadow-maps"],
        vec!["render", "--lesson", "shadow-maps", "--out", "x.png", "--plane-normal", "0,0,0"],
        vec!["render", "--lesson", "shadow-maps", "--out", "x.png", "--light", "1,0,1"],
        vec!["render", "--lesson", "shadow-maps", "--out", "x.png", "--light", "1,2"],
        vec!["render", "--lesson", "shadow-maps", "--out", "x.png", "--size", "0x0"],
        vec!["render", "--lesson", "shadow-maps", "--out", "x.png", "--size", "big"],
        vec!["render", "--lesson", "shadow-maps", "--out", "x.png", "--set", "filter=bogus"],
        vec!["render", "--lesson", "shadow-maps", "--out", "x.png", "--set", "nokey=1"],
        vec!["render", "--lesson", "shadow-maps", "--out", "x.png", "--set", "novalue"],
        vec!["render", "--lesson", "shadow-maps", "--out", "x.png", "--res", "many"],
        vec!["render", "--lesson", "shadow-maps", "--out", "x.png", "--bogus", "1"],
        vec!["render", "--lesson"],
        vec!["frobnicate"],
        vec!["bench", "--frames", "0"],
        vec!["bench", "--scaling", "--model", "x.glb"],
        vec!["bench", "--scaling", "--lesson", "cascades"],
        vec!["bench", "--scaling", "--lesson", "nope"],
        vec!["bench", "--compute", "yes"],
        vec!["bench", "--scaling", "--compute", "maybe"],
        vec!["render", "--lesson", "shadow-maps", "--out", "x.png", "--model", "/nonexistent/model.glb"],
        vec!["render", "--lesson", "shadow-maps", "--out", "x.png", "--set", "model=teapot"],
        vec!["render", "--lesson", "cascades", "--out", "x.png", "--set", "model=bunny"],
        vec!["render", "--lesson", "shadow-maps", "--out", "x.png", "--set", "model-scale=2"],
        vec!["app", "--lang", "de"],
    ] {
        let o = shadowlab(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let text = stderr(&o);
        let err: Vec<&str> =
            text.lines().filter(|l| l.starts_with("error: ") && !l.contains("XDG_RUNTIME_DIR")).collect();
        assert_eq!(err.len(), 1, "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"), "{args:?}");
    }
    assert!(!std::path::Path::new("x.png").exists(), "a failed render wrote a file");
}

/// `bench --scaling`'s exponent: the slope in log-log, 1 for time linear in the
/// triangles, 0.5 for its square root.
#[test]
fn the_growth_exponent_is_the_log_log_slope() {
    use shadowlab::edges::cli::growth_exponent;
    let linear = growth_exponent(&[(1e4, 2.0), (1e5, 20.0), (1e6, 200.0)]);
    assert!((linear - 1.0).abs() < 1e-9, "{linear}");
    let root = growth_exponent(&[(1e4, 1.0), (1e6, 10.0)]);
    assert!((root - 0.5).abs() < 1e-9, "{root}");
}

/// Clamped values are accepted with a note, not an error.
#[test]
fn out_of_range_values_are_clamped_with_a_note() {
    let out = std::env::temp_dir().join(format!("shadowlab-clamp-{}.png", std::process::id()));
    let o = shadowlab(&[
        "render",
        "--lesson",
        "shadow-maps",
        "--out",
        out.to_str().unwrap(),
        "--size",
        "64x64",
        "--res",
        "100000",
        "--set",
        "bias=99",
        "--plane-normal",
        "1,0.01,0",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let notes = stderr(&o);
    assert!(
        notes.contains("note: map-size = 100000")
            && notes.contains("note: bias")
            && notes.contains("note: the plane may tilt"),
        "{notes}"
    );
}

/// `shader` prints the lesson's file; `render --shader` takes it back, and refuses a
/// file that cannot work with one `FILE:LINE:COL: message` per problem, exit 2.
#[test]
fn render_takes_an_edited_shader_and_names_its_problems() {
    let dir = std::env::temp_dir().join(format!("shadowlab-cli-shader-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let printed = shadowlab(&["shader", "--lesson", "shadow-maps"]);
    assert!(printed.status.success());
    let source = String::from_utf8(printed.stdout).unwrap();
    assert!(source.contains("fn fs_main") && !source.contains("fn lambert"), "the file, not the prelude");
    let with_prelude =
        String::from_utf8(shadowlab(&["shader", "--lesson", "shadow-maps", "--with-prelude"]).stdout)
            .unwrap();
    assert!(with_prelude.ends_with(&source) && with_prelude.len() > source.len());
    let out = dir.join("img.png");
    let render = |file: &std::path::Path| {
        shadowlab(&[
            "render",
            "--lesson",
            "shadow-maps",
            "--size",
            "64x36",
            "--out",
            out.to_str().unwrap(),
            "--shader",
            file.to_str().unwrap(),
        ])
    };
    let good = dir.join("good.wgsl");
    std::fs::write(&good, &source).unwrap();
    let o = render(&good);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut lines: Vec<&str> = source.lines().collect();
    lines[11] = "fn broken( {";
    let cases = [
        ("syntax.wgsl", lines.join("\n").into_bytes(), ":12:"),
        ("binding.wgsl", source.replacen("@binding(1)", "@binding(7)", 1).into_bytes(), "binding"),
        ("entry.wgsl", source.replace("fn fs_main", "fn fs_other").into_bytes(), "fs_main"),
        ("empty.wgsl", Vec::new(), ":1:1: the file is empty"),
        ("binary.wgsl", vec![0xff, 0xfe, 0x00, 0x9c], "not UTF-8"),
    ];
    for (name, bytes, expected) in cases {
        let file = dir.join(name);
        std::fs::write(&file, bytes).unwrap();
        let o = render(&file);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {err}");
        assert!(err.starts_with(&format!("{}:", file.display())) && err.contains(expected), "{name}: {err}");
        assert!(!err.contains("panicked"), "{name}: {err}");
    }
}

/// `inspect` explains one pixel as `key=value` lines (always `visibility`, `truth`,
/// `verdict`) or JSON: an acne pixel of a bias-free map names acne; the sky has no
/// surface; a pixel outside the view is a usage error.
#[test]
fn inspect_explains_a_pixel_and_refuses_one_outside_the_view() {
    let acne = shadowlab(&[
        "inspect",
        "--lesson",
        "shadow-maps",
        "--pixel",
        "175,179",
        "--size",
        "320x180",
        "--set",
        "bias=0",
        "--set",
        "slope=0",
    ]);
    assert!(acne.status.success(), "{}", stderr(&acne));
    let text = String::from_utf8(acne.stdout).unwrap();
    for key in ["visibility=", "truth=lit", "verdict=false_shadow", "tap=", "fragment_depth=", "cause=Acne"] {
        assert!(text.lines().any(|l| l.starts_with(key)), "no {key} in:\n{text}");
    }
    let sky = shadowlab(&[
        "inspect",
        "--lesson",
        "shadow-volumes",
        "--pixel",
        "2,1",
        "--size",
        "320x180",
        "--json",
    ]);
    assert!(sky.status.success(), "{}", stderr(&sky));
    let json: serde_json::Value = serde_json::from_slice(&sky.stdout).unwrap();
    assert_eq!(json["verdict"], "no_surface");
    assert_eq!(json["truth"], "none");
    for bad in [["--pixel", "320,10"], ["--pixel", "a,b"]] {
        let o = shadowlab(&["inspect", "--lesson", "shadow-maps", "--size", "320x180", bad[0], bad[1]]);
        assert_eq!(o.status.code(), Some(2), "{bad:?}: {}", stderr(&o));
        assert_eq!(stderr(&o).lines().count(), 1, "one line: {}", stderr(&o));
    }
}

/// The cascades lesson's scene.json: the sun as a directional light (its direction
/// of travel, unit, downward), every one of the large scene's 17 192 triangles, and
/// the walker's camera; from the file alone the sun's truth is traced again, and
/// the mask agrees with it (99.9% in the lesson's default view, measured by
/// tests/text_figures.rs at 640×360; the bar here, 99%, is the file's).
#[test]
fn scene_json_gives_the_sun_as_a_directional_light() {
    let (mask, scene, o) = render_files("sun", &["render", "--lesson", "cascades", "--size", "320x180"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let json: shadowlab::edges::export::SceneJson =
        serde_json::from_str(&std::fs::read_to_string(&scene).unwrap()).unwrap();
    let [light] = &json.lights[..] else { panic!("one light: {:?}", json.lights) };
    assert_eq!(light.kind, "directional");
    let travel = glam::Vec3::from_array(light.direction.expect("a direction"));
    let expected = -shadowlab::truth::sun::Sun { azimuth: 225.0, elevation: 40.0 }.toward();
    assert!((travel - expected).length() < 1e-5, "{travel} vs {expected}");
    let triangles: usize = json.meshes.iter().map(|m| m.indices.len() / 3).sum();
    assert_eq!(triangles, 17_192);
    let camera = json.camera.clone().expect("the walker's camera");
    let walker = shadowlab::truth::large_scene::walk_view(0.6, 320.0 / 180.0);
    assert!((glam::Vec3::from_array(camera.eye) - walker.eye).length() < 1e-2, "{camera:?}");
    assert!((camera.fov_y_degrees - 60.0).abs() < 0.01 && (camera.near - 0.3).abs() < 1e-3, "{camera:?}");
    assert!((camera.far - 600.0).abs() < 1.0, "{camera:?}");
    use shadowlab::truth::reference;
    let truth = reference::Truth::trace(reference::Tracer::new(
        &json.truth_meshes(),
        glam::Mat4::from_cols_array(&json.clip_from_world),
        light.to_sampled(),
        json.width,
        json.height,
    ));
    let mask = image::open(&mask).unwrap().to_luma_alpha8();
    let rgba: Vec<u8> = mask.pixels().flat_map(|p| [p.0[0], 0, 0, p.0[1]]).collect();
    let (stats, _) = reference::MaskStats::compare(&rgba, &truth, None);
    assert!(stats.covered > 320 * 180 / 2, "the ground fills the view: {stats:?}");
    assert!(stats.agreement() > 0.99, "{stats:?}");
}

/// `render --glb` writes the scene of `--scene` as glTF: read back by the course's
/// own loader it is every triangle of scene.json (the receiver and the placed
/// model, in world space); its camera is scene.json's, at the image's aspect; its
/// light is a spot light at the light whose cone holds every point of the scene.
#[test]
fn render_glb_is_the_scene_json_as_gltf() {
    let dir = std::env::temp_dir().join(format!("shadowlab-glb-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let glb = dir.join("scene.glb");
    let args = ["render", "--lesson", "shadow-maps", "--size", "320x180", "--set", "model=knot", "--glb"];
    let (_, scene, o) = render_files("glb", &[&args[..], &[glb.to_str().unwrap()]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let json: shadowlab::edges::export::SceneJson =
        serde_json::from_str(&std::fs::read_to_string(&scene).unwrap()).unwrap();
    let bytes = std::fs::read(&glb).unwrap();
    let read = shadowlab::truth::model::gltf::load("scene.glb", &bytes).unwrap();

    let expected: Vec<[glam::Vec3; 3]> = json.truth_meshes().into_iter().flat_map(|m| m.triangles).collect();
    assert!(expected.len() > 9_000, "the knot and the receiver: {}", expected.len());
    let got: Vec<[glam::Vec3; 3]> = read.triangles().collect();
    assert_eq!(got.len(), expected.len());
    assert!(got.iter().zip(&expected).all(|(a, b)| a.iter().zip(b).all(|(p, q)| (*p - *q).length() < 1e-5)));

    // The JSON chunk: the camera and the light, as a glTF reader (three.js's) takes them.
    let len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    let gltf: serde_json::Value = serde_json::from_slice(&bytes[20..20 + len]).unwrap();
    let node =
        |name: &str| gltf["nodes"].as_array().unwrap().iter().find(|n| n["name"] == name).unwrap().clone();
    let matrix = |n: &serde_json::Value| {
        let m: Vec<f32> =
            n["matrix"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap() as f32).collect();
        glam::Mat4::from_cols_slice(&m)
    };
    let camera = json.camera.as_ref().unwrap();
    let perspective = &gltf["cameras"][0]["perspective"];
    assert!((perspective["aspectRatio"].as_f64().unwrap() - 320.0 / 180.0).abs() < 1e-4);
    assert!((perspective["yfov"].as_f64().unwrap() as f32 - camera.fov_y_degrees.to_radians()).abs() < 1e-4);
    let at = matrix(&node("camera"));
    let eye = glam::Vec3::from_array(camera.eye);
    let forward = (glam::Vec3::from_array(camera.target) - eye).normalize();
    assert!((at.transform_point3(glam::Vec3::ZERO) - eye).length() < 1e-4);
    let looks = at.transform_vector3(-glam::Vec3::Z);
    assert!((looks - forward).length() < 1e-4, "a glTF camera looks down its -Z: {looks} {forward}");

    let light = &gltf["extensions"]["KHR_lights_punctual"]["lights"][0];
    assert_eq!(light["type"], "spot");
    let outer = light["spot"]["outerConeAngle"].as_f64().unwrap() as f32;
    let at = matrix(&node("light"));
    let (position, axis) = (at.transform_point3(glam::Vec3::ZERO), at.transform_vector3(-glam::Vec3::Z));
    assert!((position - glam::Vec3::from_array(json.light_position)).length() < 1e-4);
    let widest =
        expected.iter().flatten().map(|p| (*p - position).normalize().dot(axis).acos()).fold(0.0, f32::max);
    assert!(widest < outer && outer < widest * 1.05, "the cone holds the scene: {widest} < {outer}");
}
