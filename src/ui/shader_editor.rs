//! The Shader tab: the lesson's WGSL file, coloured and numbered, editable. An edit
//! is compiled once the text has rested for [`COMPILE_PAUSE`] (`shader_edit.rs`);
//! if it works, its lesson replaces the drawing one, otherwise the last good one
//! keeps drawing and the problems are listed at their lines. Natively the compile
//! finishes at once; in the browser (WebGPU's compilation messages and error
//! scopes are promises) it finishes a frame or two later.

use crate::course::lesson::{Lesson, LessonDesc};
use crate::course::shader_edit::{compile, lesson_shader, Problem};
use crate::gpu::Gpu;
use crate::i18n::{tr, Lang, Tr};
use std::cell::RefCell;
use std::rc::Rc;
use web_time::{Duration, Instant};

/// How long the text must rest before it is compiled.
pub const COMPILE_PAUSE: Duration = Duration::from_millis(600);

const BUILT_IN: Tr = tr("The lesson's own shader.", "Собственный шейдер урока.");
const COMPILING: Tr = tr("Compiling…", "Компиляция…");
const EDITED: Tr = tr("Your edit is drawing.", "Рисует ваш вариант.");
const BROKEN: Tr = tr(
    "The edit does not work; the last shader that did keeps drawing.",
    "Правка не работает; рисует последний рабочий шейдер.",
);
const RESET: Tr = tr("Reset to the lesson's shader", "Вернуть шейдер урока");
const HINT: Tr = tr(
    "After the shared prelude (vertex layout, lighting). Edits compile after a pause.",
    "Идёт после общего начала (вершины, освещение). Правка компилируется после паузы.",
);

/// Where the edited shader stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// The lesson's own text is drawing.
    BuiltIn,
    Compiling,
    /// An edit compiled and is drawing.
    Edited,
    /// The last edit has problems; the last good shader draws.
    Error,
}

impl Status {
    /// The word the page reports (`data-shader`).
    pub fn code(self) -> &'static str {
        match self {
            Status::BuiltIn => "built-in",
            Status::Compiling => "compiling",
            Status::Edited => "edited",
            Status::Error => "error",
        }
    }
}

type Outcome = Result<Box<dyn Lesson>, Vec<Problem>>;

pub struct ShaderEditor {
    desc: &'static LessonDesc,
    original: &'static str,
    pub text: String,
    /// The text last given to the compiler.
    attempted: String,
    /// When the text last changed (`None`: compile at once, a loaded edit).
    changed_at: Option<Instant>,
    pub problems: Vec<Problem>,
    pub status: Status,
    /// Counts the lessons this editor has swapped in (the truth probe re-measures).
    pub version: u64,
    /// A finished compile: its text and outcome (filled by a future in the browser).
    finished: Rc<RefCell<Option<(String, Outcome)>>>,
    in_flight: bool,
    /// What to keep for the next visit, once an edit goes to the compiler: the
    /// text, or `None` when it is the lesson's own again.
    to_store: Option<Option<String>>,
}

impl ShaderEditor {
    /// The editor of `desc`'s shader; `None` for a lesson without one (the overview).
    pub fn new(desc: &'static LessonDesc) -> Option<Self> {
        let original = lesson_shader(desc)?.source;
        Some(Self {
            desc,
            original,
            text: original.to_string(),
            attempted: original.to_string(),
            changed_at: None,
            problems: Vec::new(),
            status: Status::BuiltIn,
            version: 0,
            finished: Default::default(),
            in_flight: false,
            to_store: None,
        })
    }

    pub fn file(&self) -> &'static str {
        lesson_shader(self.desc).map_or("", |s| s.file)
    }

    pub fn is_edited(&self) -> bool {
        self.text != self.original
    }

    /// Start from a stored edit; it is compiled at the next [`ShaderEditor::poll`].
    pub fn load(&mut self, text: String) {
        self.text = text;
        // Not `now - COMPILE_PAUSE`: a page's clock starts at 0 and cannot go back.
        self.changed_at = None;
    }

    /// Back to the lesson's text (compiled at the next poll, at once).
    pub fn reset(&mut self) {
        self.load(self.original.to_string());
    }

    /// Compile the text once it has rested, and take a finished compile: `Some`
    /// lesson to draw with from now on.
    pub fn poll(&mut self, gpu: &Gpu, ctx: &egui::Context) -> Option<Box<dyn Lesson>> {
        if !self.in_flight && self.text != self.attempted {
            let rest = self.changed_at.map_or(COMPILE_PAUSE, |t| t.elapsed());
            if rest < COMPILE_PAUSE {
                ctx.request_repaint_after(COMPILE_PAUSE - rest);
            } else {
                self.start(gpu, ctx);
            }
        }
        let (text, outcome) = self.finished.borrow_mut().take()?;
        self.in_flight = false;
        match outcome {
            Ok(lesson) => {
                self.problems.clear();
                self.status = if text == self.original { Status::BuiltIn } else { Status::Edited };
                self.version += 1;
                Some(lesson)
            }
            Err(problems) => {
                self.problems = problems;
                self.status = Status::Error;
                None
            }
        }
    }

    /// The text to keep (see `to_store`), once.
    pub fn take_to_store(&mut self) -> Option<Option<String>> {
        self.to_store.take()
    }

    fn start(&mut self, gpu: &Gpu, ctx: &egui::Context) {
        let text = self.text.clone();
        self.attempted = text.clone();
        self.to_store = Some(self.is_edited().then(|| text.clone()));
        self.status = Status::Compiling;
        let desc = self.desc;
        if text == self.original {
            // The lesson's own shader is known to work.
            *self.finished.borrow_mut() = Some((text, Ok((desc.create)(gpu))));
            return;
        }
        #[cfg(not(target_arch = "wasm32"))]
        {
            let outcome = pollster::block_on(compile(gpu, desc, &text));
            *self.finished.borrow_mut() = Some((text, outcome));
            let _ = ctx;
        }
        #[cfg(target_arch = "wasm32")]
        {
            self.in_flight = true;
            let (gpu, finished, ctx) = (gpu.clone(), self.finished.clone(), ctx.clone());
            wasm_bindgen_futures::spawn_local(async move {
                let outcome = compile(&gpu, desc, &text).await;
                *finished.borrow_mut() = Some((text, outcome));
                ctx.request_repaint();
            });
        }
    }

    /// The tab's contents; returns the editor's rectangle (the page reports it).
    pub fn ui(&mut self, ui: &mut egui::Ui, lang: Lang) -> egui::Rect {
        let status = match self.status {
            Status::BuiltIn if self.is_edited() => COMPILING,
            Status::BuiltIn => BUILT_IN,
            Status::Compiling => COMPILING,
            Status::Edited => EDITED,
            Status::Error => BROKEN,
        };
        ui.label(status.get(lang));
        let error = ui.visuals().error_fg_color;
        for p in &self.problems {
            ui.colored_label(error, p.to_string());
        }
        let reset = ui.add_enabled(self.is_edited(), egui::Button::new(RESET.get(lang)));
        ui.data_mut(|d| d.insert_temp(egui::Id::unique(RESET_BUTTON), reset.rect));
        if reset.clicked() {
            self.reset();
        }
        ui.weak(format!("{} · {}", self.file(), HINT.get(lang)));
        let bad_lines: Vec<u32> = self.problems.iter().map(|p| p.line).collect();
        let font = egui::TextStyle::Monospace.resolve(ui.style());
        let mut editor_rect = egui::Rect::NOTHING;
        egui::ScrollArea::both().id_salt("shader-source").auto_shrink([false, true]).show(ui, |ui| {
            ui.horizontal_top(|ui| {
                let lines = self.text.lines().count().max(1) + usize::from(self.text.ends_with('\n'));
                ui.label(line_numbers(lines, &bad_lines, &font, ui.visuals()));
                let mut layouter = |ui: &egui::Ui, text: &dyn egui::TextBuffer, _wrap: f32| {
                    let job = highlight(text.as_str(), &font, ui.visuals().dark_mode);
                    ui.fonts_mut(|f| f.layout_job(job))
                };
                let response = ui.add(
                    egui::TextEdit::multiline(&mut self.text)
                        .code_editor()
                        .frame(egui::Frame::NONE)
                        .desired_width(f32::INFINITY)
                        .desired_rows(lines.max(20))
                        .layouter(&mut layouter),
                );
                editor_rect = response.rect;
                if response.changed() {
                    self.changed_at = Some(Instant::now());
                }
            });
        });
        editor_rect
    }
}

/// Where the page's host finds the Reset button (egui temporary data, a `Rect`).
pub const RESET_BUTTON: &str = "shadowlab-shader-reset";

/// "1\n2\n…" in the editor's font, the lines with problems in the error colour.
fn line_numbers(
    lines: usize,
    bad: &[u32],
    font: &egui::FontId,
    visuals: &egui::Visuals,
) -> egui::text::LayoutJob {
    let width = lines.to_string().len();
    let mut job = egui::text::LayoutJob::default();
    for n in 1..=lines {
        let colour =
            if bad.contains(&(n as u32)) { visuals.error_fg_color } else { visuals.weak_text_color() };
        let sep = if n < lines { "\n" } else { "" };
        job.append(&format!("{n:>width$}{sep}"), 0.0, egui::TextFormat::simple(font.clone(), colour));
    }
    job
}

/// What a piece of WGSL is, for its colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Token {
    Plain,
    Comment,
    Keyword,
    Type,
    Number,
    Attribute,
}

const KEYWORDS: &[&str] = &[
    "fn",
    "let",
    "var",
    "const",
    "override",
    "struct",
    "return",
    "if",
    "else",
    "for",
    "while",
    "loop",
    "break",
    "continue",
    "switch",
    "case",
    "default",
    "discard",
    "true",
    "false",
    "uniform",
    "storage",
    "private",
    "function",
    "workgroup",
    "read",
    "write",
    "read_write",
    "alias",
    "enable",
];
const TYPES: &[&str] = &[
    "f32",
    "f16",
    "i32",
    "u32",
    "bool",
    "vec2",
    "vec3",
    "vec4",
    "mat2x2",
    "mat3x3",
    "mat4x4",
    "mat3x4",
    "mat4x3",
    "array",
    "atomic",
    "ptr",
    "sampler",
    "sampler_comparison",
    "texture_2d",
    "texture_depth_2d",
    "texture_3d",
    "texture_cube",
    "vec2f",
    "vec3f",
    "vec4f",
    "vec2u",
    "vec3u",
    "vec4u",
    "vec2i",
    "vec3i",
    "vec4i",
    "mat4x4f",
];

/// WGSL cut into coloured pieces: comments, keywords, types, numbers and
/// attributes; the rest plain. Concatenated, the pieces are the text.
pub fn tokens(text: &str) -> Vec<(Token, &str)> {
    let bytes = text.as_bytes();
    let mut out: Vec<(Token, &str)> = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let start = i;
        let c = bytes[i];
        let kind = if text[i..].starts_with("//") {
            i = text[i..].find('\n').map_or(bytes.len(), |n| i + n);
            Token::Comment
        } else if c == b'@' || c.is_ascii_alphabetic() || c == b'_' {
            i += 1;
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                i += 1;
            }
            let word = &text[start..i];
            if c == b'@' {
                Token::Attribute
            } else if KEYWORDS.contains(&word) {
                Token::Keyword
            } else if TYPES.contains(&word) {
                Token::Type
            } else {
                Token::Plain
            }
        } else if c.is_ascii_digit() {
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'.') {
                i += 1;
            }
            Token::Number
        } else {
            // Up to the next character that may start something else.
            i += text[i..].chars().next().map_or(1, char::len_utf8);
            while i < bytes.len()
                && !(bytes[i] == b'@'
                    || bytes[i] == b'/'
                    || bytes[i].is_ascii_alphanumeric()
                    || bytes[i] == b'_')
            {
                i += text[i..].chars().next().map_or(1, char::len_utf8);
            }
            Token::Plain
        };
        match out.last_mut() {
            Some((last, piece)) if *last == kind && kind == Token::Plain => {
                *piece = &text[start - piece.len()..i];
            }
            _ => out.push((kind, &text[start..i])),
        }
    }
    out
}

fn highlight(text: &str, font: &egui::FontId, dark: bool) -> egui::text::LayoutJob {
    use egui::Color32 as C;
    let colour = |t: Token| match (t, dark) {
        (Token::Plain, true) => C::from_rgb(220, 220, 215),
        (Token::Plain, false) => C::from_rgb(30, 30, 30),
        (Token::Comment, _) => C::from_rgb(120, 150, 110),
        (Token::Keyword, _) => C::from_rgb(200, 120, 220),
        (Token::Type, _) => C::from_rgb(90, 170, 230),
        (Token::Number, _) => C::from_rgb(230, 170, 90),
        (Token::Attribute, _) => C::from_rgb(230, 200, 90),
    };
    let mut job = egui::text::LayoutJob::default();
    for (token, piece) in tokens(text) {
        job.append(piece, 0.0, egui::TextFormat::simple(font.clone(), colour(token)));
    }
    // No wrapping: each line of the text is one row, beside its number.
    job.wrap.max_width = f32::INFINITY;
    job
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_cover_the_text_and_name_its_parts() {
        let text =
            "@group(0) @binding(1) var t: texture_2d<f32>; // the map\nfn f() -> f32 { return 1.5e3; }×";
        let pieces = tokens(text);
        assert_eq!(pieces.iter().map(|(_, p)| *p).collect::<String>(), text);
        let kind = |s: &str| pieces.iter().find(|(_, p)| *p == s).map(|(k, _)| *k);
        assert_eq!(kind("@group"), Some(Token::Attribute));
        assert_eq!(kind("var"), Some(Token::Keyword));
        assert_eq!(kind("texture_2d"), Some(Token::Type));
        assert_eq!(kind("// the map"), Some(Token::Comment));
        assert_eq!(kind("1.5e3"), Some(Token::Number));
        assert_eq!(kind("return"), Some(Token::Keyword));
        for desc in crate::LESSONS.iter().filter_map(|d| lesson_shader(d)) {
            let joined: String = tokens(desc.source).iter().map(|(_, p)| *p).collect();
            assert_eq!(joined, desc.source, "{}", desc.file);
        }
    }
}
