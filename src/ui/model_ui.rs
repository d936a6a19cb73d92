//! The controls' "Model" section: a bundled sample or the lesson's own occluders,
//! "Open model…", a `.glb`/`.gltf` dropped on the window or the page, the
//! placement sliders, and what the loaded model is. A refused file says why and
//! leaves the lesson's scene as it was.
//!
//! The desktop app reads and parses a file on a thread and opens files through a
//! dialog drawn in egui (it needs no system dialog library). The page parses in a
//! worker, with the loader's own wasm (`web/static/shadowlab-models.js`), opens
//! the browser's file picker, and tells the app when a load begins and ends.

use crate::course::lesson::{Change, State};
use crate::course::state::Place;
use crate::i18n::{tr, Lang, Tr};
#[cfg(not(target_arch = "wasm32"))]
use crate::truth::model::gltf;
use crate::truth::model::{samples, Model, ModelError};
use crate::ui::controls::Message;
#[cfg(not(target_arch = "wasm32"))]
use std::path::{Path, PathBuf};
use std::sync::Arc;

pub const MODEL: Tr = tr("Model", "Модель");
pub const OWN: Tr = tr("the lesson's own occluders", "свои объекты урока");
pub const OPEN: Tr = tr("Open model…", "Открыть модель…");
const LOADING: Tr = tr("Loading", "Загружается");
const DROP_HINT: Tr = tr("or drop a .glb / .gltf on the window", "или перетащите .glb / .gltf в окно");
const TRIANGLES: Tr = tr("triangles", "треугольников");
const OWN_FILE: Tr = tr(
    "Your own file: a copied link carries the lesson's state, not the file.",
    "Ваш собственный файл: скопированная ссылка несёт состояние урока, но не файл.",
);
#[cfg(not(target_arch = "wasm32"))]
const CANCEL: Tr = tr("Cancel", "Отмена");
#[cfg(not(target_arch = "wasm32"))]
const UP: Tr = tr("Up", "Вверх");

/// A file being read and parsed off the UI thread (on the page: in its worker).
struct Loading {
    name: String,
    #[cfg(not(target_arch = "wasm32"))]
    job: std::thread::JoinHandle<Result<Model, ModelError>>,
}

/// The section's own state: a load under way, the open dialog.
pub struct ModelPanel {
    loading: Option<Loading>,
    /// The device's largest buffer: a model that needs a larger one is refused.
    max_buffer: u64,
    #[cfg(not(target_arch = "wasm32"))]
    dialog: Option<FileDialog>,
}

/// What the section asks of the app, besides the state it changed.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Asked {
    pub changed: bool,
    /// "Open model…" on the page: the host opens the browser's file picker.
    pub open: bool,
}

impl Default for ModelPanel {
    fn default() -> Self {
        Self::for_device(u64::MAX)
    }
}

impl ModelPanel {
    pub fn for_device(max_buffer: u64) -> Self {
        Self {
            loading: None,
            max_buffer,
            #[cfg(not(target_arch = "wasm32"))]
            dialog: None,
        }
    }

    /// The page began loading `name` (its worker parses it).
    #[cfg(target_arch = "wasm32")]
    pub fn begin(&mut self, name: &str) {
        self.loading = Some(Loading { name: name.into() });
    }

    /// A load ended (the page's worker, or the thread): the model goes into the
    /// state, or its refusal into the message.
    pub fn finish(
        &mut self,
        name: &str,
        loaded: Result<Model, ModelError>,
        state: &mut State,
        message: &mut Message,
    ) {
        self.loading = None;
        let loaded = loaded.and_then(|m| m.check_device(self.max_buffer).map(|()| m));
        *message = match loaded {
            Ok(model) => {
                let note = model.note.clone();
                match state.set_model(Some(Arc::new(model))) {
                    Ok(_) => note.map_or(Message::None, |n| Message::Note(format!("{name}: {n}"))),
                    Err(e) => Message::Error(e.to_string()),
                }
            }
            Err(e) => Message::Error(format!("{name}: {e}")),
        };
    }

    pub fn loading(&self) -> bool {
        self.loading.is_some()
    }

    /// Start loading the file at `path` (the dialog's choice, a dropped file).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn load_path(&mut self, path: &Path) {
        let name =
            path.file_name().map_or_else(|| path.display().to_string(), |n| n.to_string_lossy().into());
        let (path, shown) = (path.to_path_buf(), name.clone());
        let job = std::thread::spawn(move || {
            let bytes = std::fs::read(&path)
                .map_err(|e| ModelError::NotGltf(format!("cannot read {}: {e}", path.display())))?;
            gltf::load(&shown, &bytes)
        });
        self.loading = Some(Loading { name, job });
    }

    /// A file dropped on the window this frame (the first, if several).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn take_dropped(&mut self, ctx: &egui::Context) {
        let dropped = ctx.input(|i| i.raw.dropped_files.clone());
        if let Some(path) = dropped.first().map(|f| f.path().to_path_buf()) {
            self.load_path(&path);
        }
    }

    /// A finished load goes into the state (or its refusal into the message).
    /// (Called each frame by the app, whichever tab is shown.)
    #[cfg(not(target_arch = "wasm32"))]
    pub fn poll(&mut self, ctx: &egui::Context, state: &mut State, message: &mut Message) {
        let Some(loading) = &self.loading else { return };
        if !loading.job.is_finished() {
            ctx.request_repaint_after(std::time::Duration::from_millis(50));
            return;
        }
        let Some(loading) = self.loading.take() else { return };
        let loaded =
            loading.job.join().unwrap_or_else(|_| Err(ModelError::Malformed("the loader stopped".into())));
        self.finish(&loading.name, loaded, state, message);
    }

    /// The section.
    pub fn ui(&mut self, ui: &mut egui::Ui, state: &mut State, lang: Lang, message: &mut Message) -> Asked {
        let mut asked = Asked::default();
        if !state.desc().models {
            return asked;
        }
        let before = state.clone();
        let heading = ui.strong(MODEL.get(lang));
        let current = state.model.as_ref().map(|p| p.model.sample.unwrap_or("file"));
        let shown = match &state.model {
            None => OWN.get(lang).to_string(),
            Some(p) => p
                .model
                .sample
                .and_then(|s| samples::SAMPLES.iter().find(|x| x.name == s))
                .map_or_else(|| p.model.name.clone(), |s| s.label.get(lang).to_string()),
        };
        let mut pick: Option<Option<&'static str>> = None;
        let combo = egui::ComboBox::from_id_salt("model").selected_text(shown).truncate();
        let shown = combo.width(ui.available_width()).show_ui(ui, |ui| {
            if ui.selectable_label(current.is_none(), OWN.get(lang)).clicked() {
                pick = Some(None);
            }
            for sample in samples::SAMPLES {
                if ui.selectable_label(current == Some(sample.name), sample.label.get(lang)).clicked() {
                    pick = Some(Some(sample.name));
                }
            }
        });
        // The heading above names the box for screen readers.
        shown.response.labelled_by(heading.id);
        if let Some(pick) = pick {
            let model = match pick.map(samples::get).transpose() {
                Ok(model) => state.set_model(model).map_err(|e| e.to_string()),
                Err(e) => Err(e),
            };
            *message = match model {
                Ok(_) => Message::None,
                Err(e) => Message::Error(e),
            };
        }
        ui.horizontal(|ui| {
            if ui.add_enabled(self.loading.is_none(), egui::Button::new(OPEN.get(lang))).clicked() {
                #[cfg(not(target_arch = "wasm32"))]
                {
                    self.dialog = Some(FileDialog::new());
                }
                asked.open = true;
            }
            ui.weak(DROP_HINT.get(lang));
        });
        if let Some(loading) = &self.loading {
            ui.horizontal(|ui| {
                ui.spinner();
                ui.label(format!("{} {}…", LOADING.get(lang), loading.name));
            });
        }
        if let Some(placed) = state.model.clone() {
            ui.label(format!(
                "{}: {} {}",
                placed.model.name,
                placed.model.triangle_count(),
                TRIANGLES.get(lang)
            ));
            if placed.model.sample.is_none() {
                ui.weak(OWN_FILE.get(lang));
            }
            let mut changes = Vec::new();
            for place in Place::ALL {
                let mut v = place.of(&placed);
                let (lo, hi) = place.range();
                if ui
                    .add(egui::Slider::new(&mut v, lo..=hi).text(place.label().get(lang)).max_decimals(2))
                    .changed()
                {
                    changes.push(Change::Place(place, v));
                }
            }
            for change in changes {
                *message = match state.change(change) {
                    Ok(note) => note.map_or(Message::None, Message::Note),
                    Err(e) => Message::Error(e.to_string()),
                };
            }
        }
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(dialog) = &mut self.dialog {
            match dialog.ui(ui.ctx(), lang) {
                Some(Some(path)) => {
                    self.dialog = None;
                    self.load_path(&path);
                }
                Some(None) => self.dialog = None,
                None => {}
            }
        }
        asked.changed = *state != before;
        asked
    }
}

/// "Open model…": a window listing a folder's subfolders and model files.
#[cfg(not(target_arch = "wasm32"))]
struct FileDialog {
    folder: PathBuf,
    typed: String,
}

#[cfg(not(target_arch = "wasm32"))]
impl FileDialog {
    fn new() -> Self {
        let folder = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("/"));
        Self { typed: folder.display().to_string(), folder }
    }

    /// `Some(Some(file))`: chosen; `Some(None)`: cancelled; `None`: still open.
    fn ui(&mut self, ctx: &egui::Context, lang: Lang) -> Option<Option<PathBuf>> {
        let mut outcome = None;
        let mut open = true;
        egui::Window::new(OPEN.get(lang)).open(&mut open).collapsible(false).default_width(420.0).show(
            ctx,
            |ui| {
                ui.horizontal(|ui| {
                    if ui.button(UP.get(lang)).clicked() {
                        if let Some(parent) = self.folder.parent() {
                            self.folder = parent.to_path_buf();
                            self.typed = self.folder.display().to_string();
                        }
                    }
                    let field = ui.text_edit_singleline(&mut self.typed);
                    if field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter)) {
                        let typed = PathBuf::from(&self.typed);
                        if typed.is_dir() {
                            self.folder = typed;
                        } else if typed.is_file() {
                            outcome = Some(Some(typed));
                        }
                    }
                });
                ui.separator();
                let mut entries: Vec<(bool, PathBuf)> = std::fs::read_dir(&self.folder)
                    .map(|dir| {
                        dir.flatten()
                            .map(|e| e.path())
                            .filter(|p| {
                                let hidden =
                                    p.file_name().is_some_and(|n| n.to_string_lossy().starts_with('.'));
                                let model = p.extension().is_some_and(|e| {
                                    e.eq_ignore_ascii_case("glb") || e.eq_ignore_ascii_case("gltf")
                                });
                                !hidden && (p.is_dir() || model)
                            })
                            .map(|p| (!p.is_dir(), p))
                            .collect()
                    })
                    .unwrap_or_default();
                entries.sort();
                egui::ScrollArea::vertical().max_height(320.0).show(ui, |ui| {
                    for (is_file, path) in entries {
                        let name =
                            path.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned());
                        let label = if is_file { name } else { format!("{name}/") };
                        if ui.selectable_label(false, label).clicked() {
                            if is_file {
                                outcome = Some(Some(path));
                            } else {
                                self.typed = path.display().to_string();
                                self.folder = path;
                            }
                        }
                    }
                });
                ui.separator();
                if ui.button(CANCEL.get(lang)).clicked() {
                    outcome = Some(None);
                }
            },
        );
        if !open {
            outcome = Some(None);
        }
        outcome
    }
}

/// The section as a user meets it (egui_kittest).
#[cfg(test)]
mod tests {
    use super::*;
    use crate::course::lessons::find;
    use egui_kittest::kittest::Queryable;
    use egui_kittest::Harness;

    #[test]
    fn a_sample_from_the_list_replaces_the_occluders_and_its_sliders_place_it() {
        let state = State::new(find("shadow-maps").unwrap(), 8192);
        let mut harness = Harness::builder()
            .with_size(egui::vec2(360.0, 800.0))
            .with_context_setup(|ctx| ctx.set_fonts(crate::ui::fonts::embedded()))
            .build_ui_state(
                |ui, (panel, state, message): &mut (ModelPanel, State, Message)| {
                    // As the app does each frame: a finished load lands, then the section.
                    panel.poll(ui.ctx(), state, message);
                    panel.ui(ui, state, Lang::En, message);
                },
                (ModelPanel::default(), state, Message::None),
            );
        harness.run();
        assert!(harness.query_by_label_contains("Model scale").is_none(), "no sliders without a model");
        harness.get_by_role_and_label(egui::accesskit::Role::ComboBox, MODEL.en).click();
        harness.run();
        harness.get_by_label("Stanford bunny (3 674 triangles)").click();
        harness.run();
        let placed = harness.state().1.model.clone().expect("the bunny is loaded");
        assert_eq!(placed.model.sample, Some("bunny"));
        assert!(harness.query_by_label_contains("Stanford bunny: 3674 triangles").is_some());
        assert!(harness.query_all_by_label_contains("Model scale").next().is_some());
        assert_eq!(harness.state().2, Message::None);
        // A file that is not glTF is refused with its sentence; the bunny stays.
        let path = std::env::temp_dir().join("shadowlab-not-a-model.glb");
        std::fs::write(&path, b"hello").unwrap();
        harness.state_mut().0.load_path(&path);
        // One frame at a time: while it loads the section asks for frames.
        for _ in 0..500 {
            harness.step();
            if harness.state().0.loading.is_none() {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(10));
        }
        harness.run();
        assert!(
            matches!(&harness.state().2, Message::Error(e) if e.contains("not glTF")),
            "{:?}",
            harness.state().2
        );
        assert_eq!(harness.state().1.model.as_ref().and_then(|p| p.model.sample), Some("bunny"));
    }
}
