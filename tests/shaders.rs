//! Every WGSL module parses and validates with naga, without a GPU; and every
//! `.wgsl` file in `shaders/` and in the lesson folders is compiled by the program
//! (listed in `lessons::shaders`), so none is left untested.

use shadowlab::course::lessons::shaders as all;
use shadowlab::gpu::shaders::COMMON;

#[test]
fn every_shader_validates() {
    for shader in all() {
        let text = shader.full_source();
        let module = naga::front::wgsl::parse_str(&text)
            .unwrap_or_else(|e| panic!("{}: {}", shader.file, e.emit_to_string(&text)));
        naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty())
            .validate(&module)
            .unwrap_or_else(|e| panic!("{}: {}", shader.file, e.emit_to_string(&text)));
    }
}

#[test]
fn every_file_is_a_module() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let listed: Vec<&str> = all().iter().map(|s| s.file).collect();
    let mut dirs = vec![root.join("shaders")];
    dirs.extend(
        std::fs::read_dir(root.join("lessons")).unwrap().map(|e| e.unwrap().path()).filter(|p| p.is_dir()),
    );
    let mut seen = 0;
    for dir in dirs {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            if !name.ends_with(".wgsl") || name == "common.wgsl" {
                continue;
            }
            assert!(
                listed.contains(&name.as_str()),
                "{} is not in any registry row's shaders",
                path.display()
            );
            let text = std::fs::read_to_string(&path).unwrap();
            assert!(
                all().iter().any(|s| s.file == name && s.source == text),
                "{} is not the embedded text",
                path.display()
            );
            seen += 1;
        }
    }
    assert_eq!(seen, listed.len(), "every listed shader is a file");
    assert!(!COMMON.is_empty());
}
