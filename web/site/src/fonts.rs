//! The UI's font for the site: Ubuntu Light (the file egui ships, from
//! `epaint_default_fonts`), cut down to the characters the UI writes
//! (`shadowlab::ui::fonts::UI_RANGES`) and without its TrueType hinting program (egui
//! then hints with skrifa's autohinter). The page fetches it and hands it to the
//! wasm, which embeds no font: 27 KB of brotli instead of 270 for egui's two fonts.

use anyhow::{anyhow, Result};
use fontcull_klippa::{subset_font, Plan, SubsetFlags};
use fontcull_read_fonts::collections::IntSet;
use fontcull_skrifa::FontRef;
use std::path::Path;

/// (file under `dist/fonts/`, the whole font).
pub const FONTS: [(&str, &[u8]); 1] = [("text.ttf", epaint_default_fonts::UBUNTU_LIGHT)];

/// The characters kept.
fn kept() -> IntSet<u32> {
    let mut set = IntSet::empty();
    for &(a, b) in shadowlab::ui::fonts::UI_RANGES {
        set.insert_range(a as u32..=b as u32);
    }
    set
}

/// `font` with only the UI's characters (and the glyphs their layout needs).
pub fn subset(font: &[u8]) -> Result<Vec<u8>> {
    let font = FontRef::new(font).map_err(|e| anyhow!("reading the font: {e}"))?;
    let none = IntSet::empty();
    let plan = Plan::new(
        &none,
        &kept(),
        &font,
        SubsetFlags::SUBSET_FLAGS_NO_HINTING,
        &IntSet::empty(),
        &IntSet::all(),
        &IntSet::all(),
        &IntSet::empty(),
        &IntSet::empty(),
    );
    subset_font(&font, &plan).map_err(|e| anyhow!("subsetting the font: {e:?}"))
}

/// Write `dist/fonts/*.ttf`.
pub fn write(dist: &Path) -> Result<()> {
    std::fs::create_dir_all(dist.join("fonts"))?;
    for (name, font) in FONTS {
        std::fs::write(dist.join("fonts").join(name), subset(font)?)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use fontcull_skrifa::MetadataProvider;

    /// Subsetting loses no character of the UI's ranges that the whole font has and
    /// keeps none beyond them; the subset has every letter of Latin, Cyrillic and
    /// Greek, and every character the web UI's sources write.
    #[test]
    fn the_subset_keeps_exactly_the_ui_characters() {
        let wanted: Vec<char> = shadowlab::ui::fonts::UI_RANGES
            .iter()
            .flat_map(|&(a, b)| (a as u32..=b as u32).filter_map(char::from_u32))
            .collect();
        let (name, whole) = FONTS[0];
        let cut = subset(whole).unwrap();
        assert!(cut.len() * 2 < whole.len(), "{name}: {} of {} bytes", cut.len(), whole.len());
        let (whole, cut) = (FontRef::new(whole).unwrap(), FontRef::new(&cut).unwrap());
        for &c in &wanted {
            let had = whole.charmap().map(c).is_some();
            assert_eq!(cut.charmap().map(c).is_some(), had, "{name}: U+{:04X} {c}", c as u32);
        }
        assert!(cut.charmap().map('😀').is_none() && cut.charmap().map('\u{4e00}').is_none());
        let letters = ('A'..='Z').chain('a'..='z').chain('А'..='я').chain('α'..='ω').chain('0'..='9');
        for c in letters.filter(|c| *c != 'ς') {
            assert!(cut.charmap().map(c).is_some(), "{name} lacks U+{:04X} {c}", c as u32);
        }
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        for (c, file) in shadowlab::ui::fonts::web_source_chars(&root).unwrap() {
            assert!(
                cut.charmap().map(c).is_some(),
                "{file} writes U+{:04X} {c}, which {name} lacks",
                c as u32
            );
        }
    }
}
