//! The UI's fonts: Ubuntu Light (text) and Hack (monospace), each the other's
//! fallback. The desktop app embeds both whole (from `epaint_default_fonts`, the
//! files egui ships). The site serves Ubuntu Light cut down to [`UI_RANGES`]
//! (`cargo site build` writes `dist/fonts/text.ttf`), which the page fetches and hands
//! to the wasm: 25 KB instead of the 270 KB of both whole fonts. The web UI writes no
//! monospace text and no character Ubuntu lacks (the site's tests check), so Hack
//! stays off the page.

use std::sync::Arc;

/// The characters the UI writes, as inclusive ranges: Latin, Latin-1 (a learner may
/// type any of it into the Shader tab), lowercase Greek, Cyrillic, the punctuation,
/// super- and subscripts, and the few mathematical operators the lessons write
/// (minus, the root, infinity, ≈, ≠, ≤, ≥). A test checks every character in the
/// sources. Uppercase Greek, the arrows and the rest of the operators block, which
/// no UI text writes, are left out: 7 KB of the font a first visit fetches (2 KB
/// compressed).
pub const UI_RANGES: &[(char, char)] = &[
    (' ', '~'),
    ('\u{a0}', '\u{ff}'),
    ('\u{3b1}', '\u{3c9}'),
    ('\u{400}', '\u{45f}'),
    ('\u{2010}', '\u{2026}'),
    ('\u{2030}', '\u{203a}'),
    ('\u{2070}', '\u{208e}'),
    ('\u{2212}', '\u{2212}'),
    ('\u{221a}', '\u{221e}'),
    ('\u{2248}', '\u{2248}'),
    ('\u{2260}', '\u{2265}'),
];

/// Whether [`UI_RANGES`] keep `c`.
pub fn in_ui_ranges(c: char) -> bool {
    UI_RANGES.iter().any(|&(a, b)| (a..=b).contains(&c))
}

/// egui's fonts from the files' bytes: the text font, and the monospace one if any
/// (without it, monospace text is set in the text font).
pub fn definitions(text: Vec<u8>, mono: Option<Vec<u8>>) -> egui::FontDefinitions {
    let mut fonts = egui::FontDefinitions::empty();
    fonts.font_data.insert("text".into(), Arc::new(egui::FontData::from_owned(text)));
    let mut families = (vec!["text".to_owned()], vec!["text".to_owned()]);
    if let Some(mono) = mono {
        fonts.font_data.insert("mono".into(), Arc::new(egui::FontData::from_owned(mono)));
        families.0.push("mono".into());
        families.1.insert(0, "mono".into());
    }
    fonts.families.insert(egui::FontFamily::Proportional, families.0);
    fonts.families.insert(egui::FontFamily::Monospace, families.1);
    fonts
}

/// The whole fonts, for the desktop app.
#[cfg(not(target_arch = "wasm32"))]
pub fn embedded() -> egui::FontDefinitions {
    definitions(
        epaint_default_fonts::UBUNTU_LIGHT.to_vec(),
        Some(epaint_default_fonts::HACK_REGULAR.to_vec()),
    )
}

/// Every non-ASCII character in the Rust sources the wasm is built from (every UI
/// text is written there) and in the lessons' WGSL (the Shader tab shows it), with
/// the first file it is in. The desktop-only modules
/// (markdown, CLI) are left out: the desktop has the whole fonts.
#[cfg(not(target_arch = "wasm32"))]
pub fn web_source_chars(root: &std::path::Path) -> std::io::Result<std::collections::BTreeMap<char, String>> {
    const DESKTOP_ONLY: [&str; 7] =
        ["markdown.rs", "tex.rs", "cli.rs", "cli/commands.rs", "export.rs", "measure.rs", "main.rs"];
    let mut chars = std::collections::BTreeMap::new();
    let mut stack = vec![root.join("src"), root.join("crates"), root.join("lessons")];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir)? {
            let path = entry?.path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs" || e == "wgsl")
                && !DESKTOP_ONLY.iter().any(|f| path.ends_with(f))
            {
                for c in std::fs::read_to_string(&path)?.chars().filter(|c| !c.is_ascii()) {
                    chars.entry(c).or_insert_with(|| path.display().to_string());
                }
            }
        }
    }
    Ok(chars)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every character the web UI writes is kept by the site's font subset.
    #[test]
    fn the_subset_ranges_cover_every_character_the_sources_use() {
        let chars = web_source_chars(std::path::Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap();
        assert!(chars.contains_key(&'°') && chars.contains_key(&'я'), "the scan finds the UI's texts");
        let missing: Vec<_> = chars.iter().filter(|(c, _)| !in_ui_ranges(**c)).collect();
        assert!(missing.is_empty(), "add these to UI_RANGES (first seen in): {missing:?}");
    }
}
