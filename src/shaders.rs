//! Every WGSL file, embedded. Each module is `common.wgsl` followed by its own
//! file (WGSL has no `#include`), so the shared vertex layout and lighting are
//! written once. The naga test validates exactly these strings.

pub const COMMON: &str = include_str!("../shaders/common.wgsl");

/// (name, file contents) for every shader module.
pub const SOURCES: &[(&str, &str)] = &[
    ("inset", include_str!("../shaders/inset.wgsl")),
    ("light-maps", include_str!("../shaders/light-maps.wgsl")),
    ("lines", include_str!("../shaders/lines.wgsl")),
    ("projected-shadows", include_str!("../shaders/projected-shadows.wgsl")),
    ("shadow-maps", include_str!("../shaders/shadow-maps.wgsl")),
    ("shadow-volumes", include_str!("../shaders/shadow-volumes.wgsl")),
    ("vertex-shadows", include_str!("../shaders/vertex-shadows.wgsl")),
];

/// The full source of a module: the common prelude, then the file.
pub fn source(name: &str) -> String {
    let (_, body) = SOURCES.iter().find(|(n, _)| *n == name).unwrap_or_else(|| panic!("no shader named {name}"));
    format!("{COMMON}\n{body}")
}
