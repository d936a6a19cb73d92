//! The lecture as a slide deck. `lessons/deck/lecture.ru.md` is the lecture itself
//! (one `# ` heading per slide); `lessons/deck/ru.md` and `en.md` are the decks, slide
//! for slide in its order: each slide's text, and on a technique's slides a live
//! lesson with steps that the slide's fragments walk through. The Russian deck's
//! speaker notes are the lecture's own text; the English deck's are its translation.
//!
//! Pure parsing and checking; the site writes the HTML (`web/site/src/deck.rs`) and
//! `shadowlab stills` renders each live slide's last step for the print view.
//!
//! A slide in a deck file:
//!
//! ````text
//! # Title (the lecture's heading)
//! Markdown text of the slide…
//!
//! ```live shadow-maps
//! res=1024
//! res=64 | Map 64²: staircase edges
//! bias=0&slope=0 | No bias: acne
//! ```
//!
//! Notes:
//! What the lecturer says (English deck only).
//! ````
//!
//! The live block's first line is the slide's state; each further line is a step
//! (a fragment): a state that applies on top of the ones before it, and its caption.

use crate::course::lesson::{query_pairs, LessonDesc, State};
use crate::i18n::Lang;

pub const LECTURE: &str = include_str!("../../lessons/deck/lecture.ru.md");
const DECK_RU: &str = include_str!("../../lessons/deck/ru.md");
const DECK_EN: &str = include_str!("../../lessons/deck/en.md");

/// The print view's picture of a live slide (`lessons/deck/stills/slide-NN.png`).
/// How an appendix slide's title starts (the slides after the lecture's own).
pub const APPENDIX: crate::i18n::Tr = crate::i18n::tr("Beyond the lecture:", "За пределами лекции:");

pub const STILL_SIZE: (u32, u32) = (640, 360);

pub struct Deck {
    pub slides: Vec<Slide>,
}

pub struct Slide {
    pub title: String,
    /// The slide's text (Markdown with `$…$` formulas).
    pub body: String,
    pub live: Option<Live>,
    /// Speaker notes (Markdown).
    pub notes: String,
}

/// A live lesson on a slide.
pub struct Live {
    pub lesson: &'static LessonDesc,
    /// The state the slide opens with (URL query form).
    pub state: String,
    pub steps: Vec<Step>,
}

pub struct Step {
    /// Applied on top of the slide's state and the steps before this one.
    pub state: String,
    pub caption: String,
}

impl Live {
    /// The state after the first `shown` steps: the slide's, then each step's, in
    /// order, later keys overriding earlier ones (one query string).
    pub fn state_after(&self, shown: usize) -> String {
        let mut pairs: Vec<(&str, &str)> = Vec::new();
        for query in std::iter::once(self.state.as_str())
            .chain(self.steps.iter().take(shown).map(|s| s.state.as_str()))
        {
            for (k, v) in query_pairs(query) {
                match pairs.iter_mut().find(|(key, _)| *key == k) {
                    Some(pair) => pair.1 = v,
                    None => pairs.push((k, v)),
                }
            }
        }
        crate::state::query::join(&pairs)
    }

    /// The states the deck sends to its lesson, with 0, 1, … every step shown. Each
    /// names every key the block names (one that only a later step sets has the
    /// lesson's default before it), so that a step back restores what it changed.
    pub fn deck_states(&self) -> Vec<String> {
        let defaults = State::new(self.lesson, 8192).to_pairs();
        let mut keys: Vec<&str> = Vec::new();
        for query in std::iter::once(self.state.as_str()).chain(self.steps.iter().map(|s| s.state.as_str())) {
            for (k, _) in query_pairs(query) {
                if !keys.contains(&k) {
                    keys.push(k);
                }
            }
        }
        (0..=self.steps.len())
            .map(|shown| {
                let after = self.state_after(shown);
                let pairs = query_pairs(&after);
                keys.iter()
                    .map(|key| {
                        let value = pairs.iter().find(|(k, _)| k == key).map(|(_, v)| v.to_string());
                        let value =
                            value.or_else(|| defaults.iter().find(|(k, _)| k == key).map(|(_, v)| v.clone()));
                        format!("{key}={}", value.unwrap_or_default())
                    })
                    .collect::<Vec<_>>()
                    .join("&")
            })
            .collect()
    }

    /// The state with every step shown (the print view's picture).
    pub fn final_state(&self) -> String {
        self.state_after(self.steps.len())
    }
}

/// The slides of the lecture: (heading, text), the heading without Markdown emphasis.
pub fn lecture_slides(text: &str) -> Vec<(String, String)> {
    let mut slides: Vec<(String, String)> = Vec::new();
    for line in text.lines() {
        if let Some(title) = line.strip_prefix("# ") {
            slides.push((title.replace("**", "").trim().to_string(), String::new()));
        } else if let Some((_, body)) = slides.last_mut() {
            body.push_str(line);
            body.push('\n');
        }
    }
    for (_, body) in &mut slides {
        *body = body.trim().to_string();
    }
    slides
}

/// The deck of a language, checked (see [`parse`]).
pub fn deck(lang: Lang) -> Result<Deck, String> {
    match lang {
        Lang::Ru => parse(DECK_RU),
        Lang::En => parse(DECK_EN),
    }
}

/// Parse a deck file. Every live block must name a lesson and give states that
/// the lesson takes without a complaint (a deck never shows a clamped value).
pub fn parse(text: &str) -> Result<Deck, String> {
    let mut slides: Vec<Slide> = Vec::new();
    // Where a line goes: the body, a live block, or the notes.
    #[derive(PartialEq)]
    enum In {
        Body,
        Live,
        Notes,
    }
    let mut place = In::Body;
    // Whether the live block being read has had its first line (the slide's state).
    let mut has_state = false;
    for (n, line) in text.lines().enumerate() {
        let at = |e: String| format!("deck line {}: {e}", n + 1);
        if let Some(title) = line.strip_prefix("# ") {
            slides.push(Slide {
                title: title.trim().to_string(),
                body: String::new(),
                live: None,
                notes: String::new(),
            });
            place = In::Body;
            continue;
        }
        let Some(slide) = slides.last_mut() else {
            if line.trim().is_empty() {
                continue;
            }
            return Err(at("text before the first slide's `# ` heading".into()));
        };
        match place {
            In::Body | In::Notes if line.starts_with("```live") => {
                if slide.live.is_some() {
                    return Err(at(format!("slide `{}` has a second live block", slide.title)));
                }
                let id = line["```live".len()..].trim();
                let lesson = crate::course::lessons::find(id).ok_or_else(|| {
                    at(format!("unknown lesson `{id}` (lessons: {})", crate::course::lessons::ids()))
                })?;
                slide.live = Some(Live { lesson, state: String::new(), steps: Vec::new() });
                place = In::Live;
                has_state = false;
            }
            In::Live if line.trim() == "```" => place = In::Body,
            In::Live => {
                let live = slide.live.as_mut().expect("in a live block");
                if !has_state {
                    live.state = line.trim().to_string();
                    has_state = true;
                } else {
                    let (state, caption) = line
                        .split_once('|')
                        .ok_or_else(|| at(format!("a step is `STATE | caption`, not `{line}`")))?;
                    live.steps
                        .push(Step { state: state.trim().to_string(), caption: caption.trim().to_string() });
                }
            }
            In::Body if line.trim() == "Notes:" => place = In::Notes,
            In::Body => {
                slide.body.push_str(line);
                slide.body.push('\n');
            }
            In::Notes => {
                slide.notes.push_str(line);
                slide.notes.push('\n');
            }
        }
    }
    if place == In::Live {
        return Err("the deck ends inside a live block".into());
    }
    for slide in &mut slides {
        slide.body = slide.body.trim().to_string();
        slide.notes = slide.notes.trim().to_string();
        if let Some(live) = &slide.live {
            check(&slide.title, live)?;
        }
    }
    Ok(Deck { slides })
}

/// Every state the deck sends, as the lesson would take it from a URL: each pair
/// known and in range.
fn check(title: &str, live: &Live) -> Result<(), String> {
    for query in live.deck_states() {
        let mut state = State::new(live.lesson, 8192);
        for (k, v) in query_pairs(&query) {
            match state.apply(k, v) {
                Ok(None) => {}
                Ok(Some(note)) => return Err(format!("slide `{title}`: {k}={v} is adjusted: {note}")),
                Err(e) => return Err(format!("slide `{title}`: {k}={v}: {e}")),
            }
        }
    }
    Ok(())
}

/// The file name of a live slide's still (slides are numbered from 1).
pub fn still_name(slide: usize) -> String {
    format!("slide-{slide:02}.png")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_decks_parse_and_follow_the_lecture_slide_for_slide() {
        let lecture = lecture_slides(LECTURE);
        assert_eq!(lecture.len(), 12, "the lecture has 12 slides");
        let ru = deck(Lang::Ru).unwrap();
        let en = deck(Lang::En).unwrap();
        // The lecture's slides, then the appendix: a slide per lesson past it.
        assert_eq!(ru.slides.len(), en.slides.len());
        assert!(ru.slides.len() > lecture.len(), "an appendix after the lecture");
        for (i, (slide, (title, _))) in ru.slides.iter().zip(&lecture).enumerate() {
            assert_eq!(&slide.title, title, "Russian slide {} is the lecture's", i + 1);
        }
        for (ru, en) in ru.slides.iter().zip(&en.slides).skip(lecture.len()) {
            assert!(ru.title.starts_with(APPENDIX.ru), "`{}` is an appendix slide", ru.title);
            assert!(en.title.starts_with(APPENDIX.en), "`{}` is an appendix slide", en.title);
            assert!(ru.live.is_some(), "`{}` is live", ru.title);
        }
        // The two decks show the same lessons in the same states, step for step.
        for (i, (a, b)) in ru.slides.iter().zip(&en.slides).enumerate() {
            match (&a.live, &b.live) {
                (None, None) => {}
                (Some(a), Some(b)) => {
                    assert_eq!(a.lesson.id, b.lesson.id, "slide {}", i + 1);
                    assert_eq!(a.state, b.state, "slide {}", i + 1);
                    let steps = |l: &Live| l.steps.iter().map(|s| s.state.clone()).collect::<Vec<_>>();
                    assert_eq!(steps(a), steps(b), "slide {}", i + 1);
                }
                _ => panic!("slide {}: live in one language only", i + 1),
            }
            assert!(!b.notes.is_empty(), "English slide {} has no speaker notes", i + 1);
        }
        // Every technique has a live slide.
        for desc in crate::LESSONS {
            assert!(
                ru.slides.iter().any(|s| s.live.as_ref().is_some_and(|l| l.lesson.id == desc.id)),
                "no live slide for {}",
                desc.id
            );
        }
    }

    #[test]
    fn the_course_copy_of_the_lecture_is_the_lecture() {
        // The lecture as the course was given it; where that copy is at hand, ours must be it.
        let original =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/lecture/shadows-lecture.ru.md");
        if let Ok(text) = std::fs::read_to_string(&original) {
            assert_eq!(text, LECTURE, "lessons/deck/lecture.ru.md differs from {}", original.display());
        }
        assert!(LECTURE.contains("Интерактивная Компьютерная Графика"));
    }

    #[test]
    fn steps_override_earlier_values_in_order() {
        let live = Live {
            lesson: crate::course::lessons::find("shadow-maps").unwrap(),
            state: "res=1024&bias=0.02".into(),
            steps: vec![
                Step { state: "res=64".into(), caption: String::new() },
                Step { state: "bias=0&slope=0".into(), caption: String::new() },
            ],
        };
        assert_eq!(live.state_after(0), "res=1024&bias=0.02");
        assert_eq!(live.state_after(1), "res=64&bias=0.02");
        assert_eq!(live.final_state(), "res=64&bias=0&slope=0");
        // What the deck sends names `slope` from the start, at the lesson's default.
        assert_eq!(
            live.deck_states(),
            ["res=1024&bias=0.02&slope=1.5", "res=64&bias=0.02&slope=1.5", "res=64&bias=0&slope=0"]
        );
    }

    #[test]
    fn a_bad_live_block_is_refused_with_its_line() {
        let bad_lesson = parse("# A\n```live no-such\n\n```\n").err().expect("refused");
        assert!(bad_lesson.contains("line 2") && bad_lesson.contains("no-such"), "{bad_lesson}");
        let bad_key = parse("# A\n```live shadow-maps\nres=64\nwobble=1 | x\n```\n").err().expect("refused");
        assert!(bad_key.contains("wobble"), "{bad_key}");
        let clamped = parse("# A\n```live shadow-maps\nres=99999\n```\n").err().expect("refused");
        assert!(clamped.contains("adjusted"), "{clamped}");
        let no_caption = parse("# A\n```live shadow-maps\nres=64\nres=128\n```\n").err().expect("refused");
        assert!(no_caption.contains("STATE | caption"), "{no_caption}");
        assert!(parse("# A\n```live shadow-maps\nres=64\n").is_err());
    }
}
