//! Every WGSL module parses and validates with naga, without a GPU; and every
//! file in shaders/ is one of the modules (none is left untested).

use shadowlab::shaders::{source, SOURCES};

#[test]
fn every_shader_validates() {
    for (name, _) in SOURCES {
        let text = source(name);
        let module = naga::front::wgsl::parse_str(&text).unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(&text)));
        naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty())
            .validate(&module)
            .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(&text)));
    }
}

#[test]
fn every_file_is_a_module() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    for entry in std::fs::read_dir(dir).unwrap() {
        let name = entry.unwrap().file_name().into_string().unwrap();
        let stem = name.strip_suffix(".wgsl").unwrap_or_else(|| panic!("{name} in shaders/ is not WGSL"));
        assert!(stem == "common" || SOURCES.iter().any(|(n, _)| *n == stem), "shaders/{name} is not listed in src/shaders.rs");
    }
}
