//! A lesson's own subcommand of the CLI (the overview's `shadowlab tradeoff`),
//! declared in its row ([`LessonDesc::command`](crate::course::lesson::LessonDesc))
//! and parsed, checked and run by the CLI for any lesson that declares one:
//! `shadowlab <name> [--size WxH] [STATE] --out FILE`, the state as `render` takes
//! it, the file's extension one of its formats. Native only: the page has no CLI.

use crate::course::lesson::State;
use crate::gpu::Gpu;

pub struct LessonCommand {
    /// `shadowlab <name>`.
    pub name: &'static str,
    /// What it does, for `shadowlab --help` (lines under its usage line).
    pub help: &'static str,
    /// The files it writes, by extension (lower case, no dot).
    pub formats: &'static [&'static str],
    /// The image size it draws at unless `--size` says.
    pub size: (u32, u32),
    /// Compute the file's text from the lesson's `state` (its settings applied).
    pub run: fn(&Gpu, &State, &Run) -> Result<Output, String>,
}

/// What a run was asked for.
pub struct Run {
    pub size: (u32, u32),
    /// One of the command's formats: the `--out` file's extension.
    pub format: &'static str,
    /// The state's settings as given (`key=value` pairs), for a caption; empty:
    /// the lesson's default state.
    pub settings: Vec<(String, String)>,
}

/// What a run produced: the file's text, and the line the CLI prints when done.
pub struct Output {
    pub text: String,
    pub summary: String,
}

impl LessonCommand {
    /// The format an `--out` file asks for, by its extension.
    pub fn format_of(&self, out: &std::path::Path) -> Result<&'static str, String> {
        let ext = out.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        self.formats
            .iter()
            .copied()
            .find(|f| ext.as_deref() == Some(*f))
            .ok_or_else(|| format!("--out: expected a {} file, got `{}`", self.format_list(), out.display()))
    }

    /// ".csv or .svg".
    pub fn format_list(&self) -> String {
        let dotted: Vec<String> = self.formats.iter().map(|f| format!(".{f}")).collect();
        match dotted.split_last() {
            Some((last, [])) => last.clone(),
            Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
            None => String::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_out_files_extension_picks_the_format() {
        let command = LessonCommand {
            name: "probe",
            help: "",
            formats: &["csv", "svg"],
            size: (1, 1),
            run: |_, _, _| Err(String::new()),
        };
        assert_eq!(command.format_of(std::path::Path::new("a/b.SVG")), Ok("svg"));
        assert_eq!(command.format_of(std::path::Path::new("b.csv")), Ok("csv"));
        let e = command.format_of(std::path::Path::new("plot.png")).unwrap_err();
        assert_eq!(e, "--out: expected a .csv or .svg file, got `plot.png`");
        assert!(command.format_of(std::path::Path::new("plot")).is_err());
    }
}
