//! The UI's two fonts: Ubuntu Light (text) and Hack (monospace), each the other's
//! fallback. The desktop app embeds them whole (from `epaint_default_fonts`, the
//! files egui ships); the site serves subsets of them (`cargo site build` writes
//! `dist/fonts/`, keeping [`UI_RANGES`]) that the page fetches and hands to the wasm,
//! so a first visit downloads tens of kilobytes of fonts instead of 270.

use std::sync::Arc;

/// The characters the UI writes, as inclusive ranges: Latin, Latin-1, Greek,
/// Cyrillic, the punctuation, super- and subscripts, arrows, mathematical operators
/// and triangles the lessons use. A test checks every character in the sources.
pub const UI_RANGES: &[(char, char)] = &[
    (' ', '~'),
    ('\u{a0}', '\u{ff}'),
    ('\u{391}', '\u{3c9}'),
    ('\u{400}', '\u{45f}'),
    ('\u{2010}', '\u{2026}'),
    ('\u{2030}', '\u{203a}'),
    ('\u{2070}', '\u{208e}'),
    ('\u{2190}', '\u{2194}'),
    ('\u{2200}', '\u{226f}'),
    ('\u{25b2}', '\u{25bf}'),
];

/// Whether [`UI_RANGES`] keep `c`.
pub fn in_ui_ranges(c: char) -> bool {
    UI_RANGES.iter().any(|&(a, b)| (a..=b).contains(&c))
}

/// egui's fonts from the two files' bytes.
pub fn definitions(text: Vec<u8>, mono: Vec<u8>) -> egui::FontDefinitions {
    let mut fonts = egui::FontDefinitions::empty();
    fonts.font_data.insert("text".into(), Arc::new(egui::FontData::from_owned(text)));
    fonts.font_data.insert("mono".into(), Arc::new(egui::FontData::from_owned(mono)));
    fonts.families.insert(egui::FontFamily::Proportional, vec!["text".into(), "mono".into()]);
    fonts.families.insert(egui::FontFamily::Monospace, vec!["mono".into(), "text".into()]);
    fonts
}

/// The whole fonts, for the desktop app.
#[cfg(not(target_arch = "wasm32"))]
pub fn embedded() -> egui::FontDefinitions {
    definitions(epaint_default_fonts::UBUNTU_LIGHT.to_vec(), epaint_default_fonts::HACK_REGULAR.to_vec())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every character in the Rust sources the wasm is built from (every UI text is
    /// written there) is kept by the site's font subsets. The desktop-only modules
    /// (markdown, CLI) are left out: the desktop has the whole fonts.
    const DESKTOP_ONLY: [&str; 5] = ["markdown.rs", "cli.rs", "export.rs", "measure.rs", "main.rs"];

    #[test]
    fn the_subset_ranges_cover_every_character_the_sources_use() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut missing = std::collections::BTreeMap::new();
        let mut files = 0;
        for dir in ["src", "lessons"] {
            let mut stack = vec![root.join(dir)];
            while let Some(d) = stack.pop() {
                for entry in std::fs::read_dir(&d).unwrap() {
                    let path = entry.unwrap().path();
                    if path.is_dir() {
                        stack.push(path);
                    } else if path.extension().is_some_and(|e| e == "rs")
                        && !DESKTOP_ONLY.iter().any(|f| path.ends_with(f))
                    {
                        files += 1;
                        let text = std::fs::read_to_string(&path).unwrap();
                        for c in text.chars().filter(|c| !c.is_ascii() && !in_ui_ranges(*c)) {
                            missing.entry(c).or_insert_with(|| path.display().to_string());
                        }
                    }
                }
            }
        }
        assert!(files > 20, "found only {files} source files");
        assert!(missing.is_empty(), "add these to UI_RANGES (first seen in): {missing:?}");
    }
}
