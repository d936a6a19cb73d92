//! The numbers the lesson texts quote, measured rather than typed. A text writes
//! `{{fig:KEY}}` where it quotes a figure of its lesson; the desktop app and the site
//! builder put in the value from `lessons/figures.tsv` (through [`expand`]), and
//! `tests/text_figures.rs` re-measures every row of that table against the ray tracer
//! and fails when the printed value is off by more than one unit of its last digit.
//! `SHADOWLAB_UPDATE_FIGURES=1 cargo test --test text_figures` rewrites the table.
//!
//! Pure: the table and its formatting; the measuring is the test's (and `measure`'s).

use crate::i18n::Lang;
use crate::truth::scene::Role;

/// The table, one row per quoted figure (tab-separated; `#` starts a comment line).
pub const TABLE: &str = include_str!("../../lessons/figures.tsv");

/// What a row measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Metric {
    /// Pixels whose visibility agrees with the truth, % of the compared ones.
    Agreement,
    /// Pixels that disagree, %.
    Error,
    /// Drawn in shadow where the truth is lit, %.
    FalseShadow,
    /// Drawn lit where the truth is in shadow, %.
    MissedShadow,
    /// Shadow volumes: how many times over the volumes cover the screen.
    Overdraw,
    /// Against an area light (the soft-shadows lesson's truth, `truth::area`): the
    /// mean |drawn − true| visibility inside the true penumbra, % of full light.
    SoftPenumbra,
    /// The same signed (drawn − true): above 0 too light, % of full light.
    SoftBias,
    /// The share of the true umbra drawn brighter than 0.2, %.
    SoftUmbraBright,
}

impl Metric {
    pub const ALL: [(&'static str, Metric); 8] = [
        ("agreement", Metric::Agreement),
        ("error", Metric::Error),
        ("false", Metric::FalseShadow),
        ("missed", Metric::MissedShadow),
        ("overdraw", Metric::Overdraw),
        ("soft-penumbra", Metric::SoftPenumbra),
        ("soft-bias", Metric::SoftBias),
        ("soft-umbra-bright", Metric::SoftUmbraBright),
    ];

    pub fn name(self) -> &'static str {
        Self::ALL.iter().find(|(_, m)| *m == self).map_or("", |(n, _)| n)
    }

    /// Shares are printed as percentages; overdraw as a plain number.
    pub fn is_percent(self) -> bool {
        self != Metric::Overdraw
    }

    /// Measured against the area light's truth rather than the point light's.
    pub fn is_soft(self) -> bool {
        matches!(self, Metric::SoftPenumbra | Metric::SoftBias | Metric::SoftUmbraBright)
    }
}

/// One quoted figure: where it is measured and what the text prints.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    pub key: String,
    /// The lesson id, or `overview/ID` for that technique's tile in the overview's
    /// default state (what `shadowlab compare` measures).
    pub lesson: String,
    /// key=value pairs, `&`-separated, as in a URL (`-` for the lesson's defaults).
    pub state: String,
    /// The pixels compared: all covered ones, or one role's.
    pub on: Option<Role>,
    pub metric: Metric,
    /// As printed, in the metric's unit (percent for shares).
    pub value: f64,
    /// Digits after the decimal point, as printed.
    pub decimals: usize,
}

impl Figure {
    /// The state's pairs (none for `-`).
    pub fn pairs(&self) -> Vec<(&str, &str)> {
        if self.state == "-" {
            return Vec::new();
        }
        crate::state::query::pairs(&self.state)
    }

    /// A measured value in the row's own unit and rounding.
    pub fn printed(&self, value: f64, lang: Lang) -> String {
        let digits = format!("{value:.*}", self.decimals);
        let digits = if lang == Lang::Ru { digits.replace('.', ",") } else { digits };
        if self.metric.is_percent() {
            format!("{digits}%")
        } else {
            digits
        }
    }

    /// How far a measurement may be from the printed value: one unit of its last
    /// digit. lavapipe gives the same pixels run after run; the unit allows a
    /// rasteriser's rounding to move a figure across a rounding boundary.
    pub fn tolerance(&self) -> f64 {
        10f64.powi(-(self.decimals as i32))
    }

    /// The row as the table writes it, with `value` in place of its own.
    pub fn row(&self, value: f64) -> String {
        let on = match self.on {
            None => "all",
            Some(role) => role.as_str(),
        };
        format!(
            "{}\t{}\t{}\t{on}\t{}\t{value:.*}",
            self.key,
            self.lesson,
            self.state,
            self.metric.name(),
            self.decimals
        )
    }
}

/// Parse the table (`TABLE`, or a rewritten copy).
pub fn parse(table: &str) -> Result<Vec<Figure>, String> {
    let mut figures: Vec<Figure> = Vec::new();
    for (n, line) in table.lines().enumerate().map(|(i, l)| (i + 1, l.trim_end())) {
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let cols: Vec<&str> = line.split('\t').collect();
        let [key, lesson, state, on, metric, value] = cols[..] else {
            return Err(format!("figures.tsv:{n}: {} columns, expected 6 (tab-separated)", cols.len()));
        };
        let on = match on {
            "all" => None,
            "receiver" => Some(Role::Receiver),
            "occluder" => Some(Role::Occluder),
            other => return Err(format!("figures.tsv:{n}: `{other}` is not all, receiver or occluder")),
        };
        let metric = Metric::ALL
            .iter()
            .find(|(name, _)| *name == metric)
            .map(|(_, m)| *m)
            .ok_or_else(|| format!("figures.tsv:{n}: unknown metric `{metric}`"))?;
        let decimals = value.split_once('.').map_or(0, |(_, d)| d.len());
        let value = value.parse().map_err(|_| format!("figures.tsv:{n}: `{value}` is not a number"))?;
        if figures.iter().any(|f| f.key == key) {
            return Err(format!("figures.tsv:{n}: `{key}` twice"));
        }
        let figure = Figure {
            key: key.into(),
            lesson: lesson.into(),
            state: state.into(),
            on,
            metric,
            value,
            decimals,
        };
        figures.push(figure);
    }
    Ok(figures)
}

/// The table, parsed once. It is checked by the tests, so a broken row is a bug.
pub fn figures() -> &'static [Figure] {
    static FIGURES: std::sync::OnceLock<Vec<Figure>> = std::sync::OnceLock::new();
    FIGURES.get_or_init(|| parse(TABLE).unwrap_or_else(|e| panic!("{e}")))
}

/// The keys of the markers in a text, in order.
pub fn markers(text: &str) -> Vec<&str> {
    text.match_indices("{{fig:")
        .filter_map(|(i, _)| {
            let rest = &text[i + 6..];
            rest.find("}}").map(|end| &rest[..end])
        })
        .collect()
}

/// The text with every `{{fig:KEY}}` replaced by its printed figure. An unknown key
/// stays visible as `[KEY?]` (and fails the texts' test).
pub fn expand(text: &str, lang: Lang) -> String {
    if !text.contains("{{fig:") {
        return text.to_string();
    }
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find("{{fig:") {
        out.push_str(&rest[..i]);
        let after = &rest[i + 6..];
        let Some(end) = after.find("}}") else {
            out.push_str(&rest[i..]);
            return out;
        };
        let key = &after[..end];
        match figures().iter().find(|f| f.key == key) {
            Some(f) => out.push_str(&f.printed(f.value, lang)),
            None => out.push_str(&format!("[{key}?]")),
        }
        rest = &after[end + 2..];
    }
    out.push_str(rest);
    out
}

/// [`expand`] of a text that lives as long as the program (a lesson's), made once and
/// kept: the desktop app shows the text every frame.
pub fn expanded(text: &'static str, lang: Lang) -> &'static str {
    if !text.contains("{{fig:") {
        return text;
    }
    type Cache = std::collections::HashMap<(usize, Lang), &'static str>;
    static CACHE: std::sync::Mutex<Option<Cache>> = std::sync::Mutex::new(None);
    let mut cache = CACHE.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    cache
        .get_or_insert_with(Cache::new)
        .entry((text.as_ptr() as usize, lang))
        .or_insert_with(|| Box::leak(expand(text, lang).into_boxed_str()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_parse_print_and_round_trip() {
        let table = "# comment\nsm-64\tshadow-maps\tres=64\tall\tagreement\t98.8\n\
                     sv-8\tshadow-volumes\tres=8\tall\toverdraw\t0.55\n";
        let figures = parse(table).unwrap();
        assert_eq!(figures.len(), 2);
        assert_eq!(figures[0].printed(98.8, Lang::En), "98.8%");
        assert_eq!(figures[0].printed(98.8, Lang::Ru), "98,8%");
        assert_eq!(figures[1].printed(0.554, Lang::En), "0.55");
        assert!((figures[0].tolerance() - 0.1).abs() < 1e-12);
        assert_eq!(figures[0].row(98.84), table.lines().nth(1).unwrap());
        assert_eq!(figures[0].pairs(), [("res", "64")]);
    }

    #[test]
    fn bad_rows_say_where() {
        assert!(parse("a\tb\n").unwrap_err().contains(":1:"));
        assert!(parse("k\tl\t-\tall\tspeed\t1\n").unwrap_err().contains("speed"));
        assert!(parse("k\tl\t-\tsky\terror\t1\n").unwrap_err().contains("sky"));
        assert!(parse("k\tl\t-\tall\terror\t1\nk\tl\t-\tall\terror\t1\n").unwrap_err().contains("twice"));
    }

    #[test]
    fn markers_expand_and_unknown_ones_show() {
        let f = &figures()[0];
        let text = format!("at {{{{fig:{}}}}}, and {{{{fig:nope}}}}.", f.key);
        assert_eq!(markers(&text), [f.key.as_str(), "nope"]);
        assert_eq!(expand(&text, Lang::En), format!("at {}, and [nope?].", f.printed(f.value, Lang::En)));
    }

    #[test]
    fn the_table_parses() {
        assert!(!figures().is_empty());
    }
}
