//! The lessons' SVG figures for the desktop app (the site shows the same files as
//! SVG): embedded in the binary, rendered with resvg at the panel's width, labels
//! in the app's own Ubuntu font, cached as egui textures.

/// Every lesson's figures (`LessonDesc::figures`), by file name.
pub fn figures() -> impl Iterator<Item = &'static (&'static str, &'static [u8])> {
    crate::LESSONS.iter().flat_map(|desc| desc.figures)
}

/// The figure's file name in a text's image link (`../figures/NAME.svg`).
pub fn name_of(url: &str) -> &str {
    url.rsplit('/').next().unwrap_or(url)
}

/// The figures' font: the app's Ubuntu, loaded once. The figures ask for
/// "system-ui, sans-serif", and the app's font is that here.
fn fonts() -> std::sync::Arc<resvg::usvg::fontdb::Database> {
    static FONTS: std::sync::OnceLock<std::sync::Arc<resvg::usvg::fontdb::Database>> =
        std::sync::OnceLock::new();
    FONTS
        .get_or_init(|| {
            let mut fonts = resvg::usvg::fontdb::Database::new();
            fonts.load_font_data(epaint_default_fonts::UBUNTU_LIGHT.to_vec());
            fonts.set_sans_serif_family("Ubuntu");
            std::sync::Arc::new(fonts)
        })
        .clone()
}

/// Render a figure `width` pixels wide: (width, height, RGBA8, premultiplied).
pub fn render(svg: &[u8], width: u32) -> Result<(u32, u32, Vec<u8>), String> {
    let options = resvg::usvg::Options { fontdb: fonts(), ..Default::default() };
    let tree = resvg::usvg::Tree::from_data(svg, &options).map_err(|e| e.to_string())?;
    let size = tree.size();
    let scale = width as f32 / size.width();
    let height = (size.height() * scale).round().max(1.0) as u32;
    let mut pixmap = resvg::tiny_skia::Pixmap::new(width.max(1), height).ok_or("an empty figure")?;
    resvg::render(&tree, resvg::tiny_skia::Transform::from_scale(scale, scale), &mut pixmap.as_mut());
    Ok((width.max(1), height, pixmap.take()))
}

/// Draw figure `url` (a text's image link) as wide as the panel, or say why not.
/// Each figure keeps one texture, rendered again (and the old one freed) when the
/// panel's width changes.
pub fn figure_ui(ui: &mut egui::Ui, url: &str) {
    let name = name_of(url);
    let Some((_, svg)) = figures().find(|(n, _)| *n == name) else {
        ui.weak(format!("(figure {name} is not in the app)"));
        return;
    };
    let width = (ui.available_width() * ui.ctx().pixels_per_point()).round().clamp(64.0, 2048.0) as u32;
    let id = egui::Id::unique(("figure", name));
    let cached = ui.ctx().data(|d| d.get_temp::<(u32, egui::TextureHandle)>(id)).filter(|(w, _)| *w == width);
    let texture = match cached {
        Some((_, t)) => t,
        None => match render(svg, width) {
            Ok((w, h, rgba)) => {
                let image = egui::ColorImage::from_rgba_premultiplied([w as usize, h as usize], &rgba);
                let t = ui.ctx().load_texture(name, image, egui::TextureOptions::LINEAR);
                ui.ctx().data_mut(|d| d.insert_temp(id, (width, t.clone())));
                t
            }
            Err(e) => {
                ui.weak(format!("(figure {name}: {e})"));
                return;
            }
        },
    };
    let size = texture.size_vec2() / ui.ctx().pixels_per_point();
    ui.add(egui::Image::new((texture.id(), size)));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_figure_the_texts_show_is_in_the_app_and_renders_with_ink() {
        for desc in crate::LESSONS {
            for lang in crate::i18n::Lang::ALL {
                for (i, _) in desc.text(lang).match_indices("](../figures/") {
                    let rest = &desc.text(lang)[i + 2..];
                    let url = &rest[..rest.find(')').unwrap()];
                    assert!(
                        figures().any(|(n, _)| *n == name_of(url)),
                        "{}: {url} is in no lesson's figures",
                        desc.id
                    );
                }
            }
        }
        let out = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/out/figures");
        std::fs::create_dir_all(&out).unwrap();
        for (name, svg) in figures() {
            let (w, h, rgba) = render(svg, 320).unwrap_or_else(|e| panic!("{name}: {e}"));
            // For a look: what the desktop app draws.
            image::save_buffer(out.join(name.replace(".svg", ".png")), &rgba, w, h, image::ColorType::Rgba8)
                .unwrap();
            assert!(w == 320 && h > 50, "{name}: {w}x{h}");
            // Not a blank picture: the labels and lines differ from the background.
            let first = &rgba[..4];
            let different = rgba.chunks_exact(4).filter(|p| p != &first).count();
            assert!(
                different > (w * h) as usize / 50,
                "{name}: {different} pixels differ from the background"
            );
        }
    }
}
