//! Editing a lesson's shader: compile a replacement for its WGSL file (after the
//! shared prelude, as the built-in one is), build the lesson's pipelines from it,
//! and report every problem at its line in the file. The same path serves the CLI
//! (`render --shader`), the desktop app and the page (the Shader tab).
//!
//! The driver (through wgpu) is the judge, not a second compiler of our own: the
//! module's compilation messages give lines (naga's on Vulkan and WebGL2, the
//! browser's on WebGPU), and the lesson's pipelines are created inside an error
//! scope, which catches an edit that compiles but no longer fits them (a missing
//! entry point, a changed binding).

use crate::course::lesson::{Lesson, LessonDesc};
use crate::gpu::shaders::Shader;
use crate::gpu::Gpu;

/// The largest shader file accepted (the lessons' are 2–6 KB).
pub const MAX_BYTES: usize = 256 * 1024;

/// One problem with an edited shader, at a line and column of the file (1-based).
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    pub line: u32,
    pub column: u32,
    pub message: String,
}

impl Problem {
    fn at_start(message: impl Into<String>) -> Self {
        Self { line: 1, column: 1, message: message.into() }
    }

    /// `FILE:LINE:COL: message`, as compilers write them.
    pub fn render(&self, file: &str) -> String {
        format!("{file}:{self}")
    }
}

/// `LINE:COL: message` (the Shader tab and the page's `data-shader-errors`).
impl std::fmt::Display for Problem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}: {}", self.line, self.column, self.message)
    }
}

/// The lesson's own shader (the one the Shader tab shows); `None` for the overview,
/// which has none.
pub fn lesson_shader(desc: &LessonDesc) -> Option<Shader> {
    desc.shaders.first().copied()
}

/// A file's bytes as shader text, or why not.
pub fn text_of(bytes: &[u8]) -> Result<String, Problem> {
    if bytes.len() > MAX_BYTES {
        return Err(Problem::at_start(format!(
            "the file has {} bytes; a shader may have at most {MAX_BYTES}",
            bytes.len()
        )));
    }
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let line = bytes[..e.valid_up_to()].iter().filter(|&&b| b == b'\n').count() as u32 + 1;
        Problem { line, column: 1, message: "not UTF-8 text (WGSL is UTF-8)".into() }
    })?;
    if text.trim().is_empty() {
        return Err(Problem::at_start("the file is empty"));
    }
    Ok(text.to_string())
}

/// Compile `source` as the lesson's shader and build the lesson with it. On
/// success the new lesson draws with the edited shader; otherwise nothing changed
/// and the problems say why, at lines of `source`.
pub async fn compile(
    gpu: &Gpu,
    desc: &'static LessonDesc,
    source: &str,
) -> Result<Box<dyn Lesson>, Vec<Problem>> {
    let shader = lesson_shader(desc).ok_or_else(|| {
        vec![Problem::at_start(format!("the lesson `{}` has no shader of its own", desc.id))]
    })?;
    if source.len() > MAX_BYTES {
        return Err(vec![Problem::at_start(format!("a shader may have at most {MAX_BYTES} bytes"))]);
    }
    let edited = gpu.with_shader(shader.file, source);
    let scope = gpu.device.push_error_scope(wgpu::ErrorFilter::Validation);
    let module = edited.shader(shader);
    let info = module.get_compilation_info().await;
    let mut problems: Vec<Problem> = info
        .messages
        .iter()
        .filter(|m| m.message_type == wgpu::CompilationMessageType::Error)
        .map(|m| locate(source, m))
        .collect();
    // Only a module that compiled is worth building pipelines from.
    let lesson = problems.is_empty().then(|| (desc.create)(&edited));
    if let Some(error) = scope.pop().await {
        if problems.is_empty() {
            problems.push(Problem::at_start(summary(&error.to_string())));
        }
    }
    match lesson {
        Some(lesson) if problems.is_empty() => Ok(lesson),
        _ => Err(problems),
    }
}

/// A compilation message at its place in `source` (the prelude's lines taken off;
/// columns in characters, not bytes).
fn locate(source: &str, message: &wgpu::CompilationMessage) -> Problem {
    let text = summary(&message.message);
    let Some(location) = message.location else { return Problem::at_start(text) };
    let prelude = crate::gpu::shaders::prelude_lines();
    if location.line_number <= prelude {
        return Problem::at_start(format!("{text} (in the shared prelude, line {})", location.line_number));
    }
    let line = location.line_number - prelude;
    let line_text = source.lines().nth(line as usize - 1).unwrap_or("");
    let bytes = (location.line_position.saturating_sub(1) as usize).min(line_text.len());
    let column = line_text.get(..bytes).map_or(bytes, |s| s.chars().count()) as u32 + 1;
    Problem { line, column, message: text }
}

/// One line from a message that may be a multi-line report (wgpu's validation
/// errors: a headline, then the cause; naga's: a caret diagram drawn with box
/// characters, written as escapes here so that the web font's check skips them).
fn summary(message: &str) -> String {
    let lines: Vec<&str> = message
        .lines()
        .map(str::trim)
        .filter(|l| {
            !l.is_empty()
                && !l.starts_with(['\u{250c}', '\u{2502}', '=', '^', '\u{2500}'])
                && !l.contains(" \u{2502}")
        })
        .filter(|l| !matches!(*l, "Validation Error" | "Caused by:"))
        .collect();
    let text = lines.iter().take(4).copied().collect::<Vec<_>>().join(": ");
    if text.is_empty() {
        message.trim().to_string()
    } else {
        text
    }
}

/// An edit a lesson's text suggests: a fenced block ```` ```wgsl-edit [key=value&…] ````
/// whose `-` lines are replaced by its `+` lines, in the state the settings give.
#[derive(Clone, Debug, PartialEq)]
pub struct SuggestedEdit {
    pub settings: Vec<(String, String)>,
    pub remove: Vec<String>,
    pub insert: Vec<String>,
}

impl SuggestedEdit {
    /// `source` with the edit made: the `-` lines (compared without their
    /// indentation) must occur exactly once, in a row. `None` when they do not.
    pub fn apply(&self, source: &str) -> Option<String> {
        let lines: Vec<&str> = source.lines().collect();
        let n = self.remove.len();
        let at: Vec<usize> = (0..=lines.len().saturating_sub(n))
            .filter(|&i| n > 0 && (0..n).all(|k| lines[i + k].trim() == self.remove[k].trim()))
            .collect();
        let [i] = at[..] else { return None };
        let mut out: Vec<&str> = lines[..i].to_vec();
        out.extend(self.insert.iter().map(String::as_str));
        out.extend(&lines[i + n..]);
        Some(out.join("\n") + if source.ends_with('\n') { "\n" } else { "" })
    }
}

/// The `wgsl-edit` blocks of a lesson's Markdown text, in order.
pub fn suggested_edits(markdown: &str) -> Vec<SuggestedEdit> {
    let mut edits = Vec::new();
    let mut current: Option<SuggestedEdit> = None;
    for line in markdown.lines() {
        let trimmed = line.trim();
        match &mut current {
            None => {
                if let Some(info) = trimmed.strip_prefix("```wgsl-edit") {
                    let settings = info
                        .split('&')
                        .filter_map(|kv| kv.trim().split_once('='))
                        .map(|(k, v)| (k.to_string(), v.to_string()))
                        .collect();
                    current = Some(SuggestedEdit { settings, remove: Vec::new(), insert: Vec::new() });
                }
            }
            Some(edit) => {
                if trimmed.starts_with("```") {
                    edits.extend(current.take());
                } else if let Some(rest) = trimmed.strip_prefix('-') {
                    edit.remove.push(rest.to_string());
                } else if let Some(rest) = trimmed.strip_prefix('+') {
                    edit.insert.push(rest.to_string());
                }
            }
        }
    }
    edits
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_files_are_refused_with_a_line() {
        assert_eq!(text_of(b"  \n ").unwrap_err().message, "the file is empty");
        let binary = text_of(b"fn a() {}\n\xff\xfe").unwrap_err();
        assert_eq!(binary.line, 2);
        assert!(text_of(&vec![b'a'; MAX_BYTES + 1]).is_err());
        assert_eq!(text_of(b"fn f() {}").unwrap(), "fn f() {}");
    }

    #[test]
    fn suggested_edits_are_read_and_applied() {
        let text = "Try:\n\n  ```wgsl-edit filter=pcf&pcf=5\n  -    return sum / n;\n  +    return sum;\n  +    // two\n  ```\n";
        let edits = suggested_edits(text);
        assert_eq!(edits.len(), 1);
        assert_eq!(edits[0].settings, vec![("filter".into(), "pcf".into()), ("pcf".into(), "5".into())]);
        let source = "fn f() -> f32 {\n        return sum / n;\n}\n";
        assert_eq!(edits[0].apply(source).unwrap(), "fn f() -> f32 {\n    return sum;\n    // two\n}\n");
        assert!(edits[0].apply("fn g() {}").is_none(), "not there");
        assert!(edits[0].apply("return sum / n;\nreturn sum / n;").is_none(), "twice");
    }

    #[test]
    fn problems_render_as_compilers_write_them() {
        let p = Problem { line: 12, column: 5, message: "expected `;`".into() };
        assert_eq!(p.render("edit.wgsl"), "edit.wgsl:12:5: expected `;`");
        let wgpu = "Validation Error\n\nCaused by:\n  In Device::create_render_pipeline\n    Entry point fs not found";
        assert_eq!(summary(wgpu), "In Device::create_render_pipeline: Entry point fs not found");
    }
}
