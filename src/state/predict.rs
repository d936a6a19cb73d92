//! "Predict, then see": a preset link in a lesson's text can first ask the student
//! what will happen, and only then set the lesson to its state and say whether the
//! prediction held (students who predict before a demonstration understand it
//! better than those who only watch: Crouch et al. 2004, Am. J. Phys. 72, 835).
//!
//! The question is the link's title:
//! `[lower the light](?light=6,1.6,3 "predict: What happens to the fill? | It grows* | It stays | It shrinks")`
//! — the question, then two or three choices, the right one marked with a trailing
//! `*`. The page shows it from the site's `data-predict` attributes, the desktop app
//! from the same title; both let the student skip the question.

use crate::i18n::{tr, Tr};

/// A question asked before a preset link applies its state.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Prediction {
    pub question: String,
    pub choices: Vec<String>,
    /// The index of the right choice.
    pub answer: usize,
}

pub const PREFIX: &str = "predict:";
pub const SKIP: Tr = tr("Skip: just show me", "Пропустить: просто покажите");
pub const HELD: Tr = tr("Your prediction held:", "Предсказание подтвердилось:");
pub const MISSED: Tr = tr("Not this time. What happens:", "На этот раз нет. Что происходит:");

impl Prediction {
    /// The prediction a link title asks for: `None` for an ordinary title, an error
    /// for a `predict:` title that does not say one question, 2–3 choices and one answer.
    pub fn from_title(title: &str) -> Option<Result<Prediction, String>> {
        let body = title.trim().strip_prefix(PREFIX)?;
        let mut parts = body.split('|').map(str::trim);
        let question = parts.next().unwrap_or("").to_string();
        let (mut choices, mut answers) = (Vec::new(), Vec::new());
        for (i, part) in parts.enumerate() {
            match part.strip_suffix('*') {
                Some(right) => {
                    answers.push(i);
                    choices.push(right.trim_end().to_string());
                }
                None => choices.push(part.to_string()),
            }
        }
        Some(if question.is_empty() {
            Err(format!("`{title}`: no question before the first `|`"))
        } else if !(2..=3).contains(&choices.len()) || choices.iter().any(String::is_empty) {
            Err(format!("`{title}`: {} choices, expected two or three", choices.len()))
        } else if answers.len() != 1 {
            Err(format!("`{title}`: {} choices marked right with `*`, expected one", answers.len()))
        } else {
            Ok(Prediction { question, choices, answer: answers[0] })
        })
    }

    /// What the page or the app says once a choice is made.
    pub fn verdict(&self, chosen: usize, lang: crate::i18n::Lang) -> String {
        let said = if chosen == self.answer { HELD } else { MISSED };
        format!("{} {}", said.get(lang), self.choices[self.answer])
    }
}

/// The predictions of a text's preset links, in order, with the link's query.
pub fn predictions(text: &str) -> Vec<(String, Result<Prediction, String>)> {
    use pulldown_cmark::{Event, Parser, Tag};
    Parser::new(text)
        .filter_map(|event| match event {
            Event::Start(Tag::Link { dest_url, title, .. }) if dest_url.starts_with('?') => {
                Prediction::from_title(&title).map(|p| (dest_url.trim_start_matches('?').to_string(), p))
            }
            _ => None,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::i18n::Lang;

    #[test]
    fn a_title_asks_one_question_with_one_right_choice() {
        let p = Prediction::from_title("predict: Softer? | Yes | No, as hard* ").unwrap().unwrap();
        assert_eq!(
            p,
            Prediction {
                question: "Softer?".into(),
                choices: vec!["Yes".into(), "No, as hard".into()],
                answer: 1
            }
        );
        assert_eq!(p.verdict(1, Lang::En), "Your prediction held: No, as hard");
        assert!(p.verdict(0, Lang::Ru).starts_with("На этот раз нет"));
        assert_eq!(Prediction::from_title("an ordinary title"), None);
        for bad in [
            "predict: | a* | b",
            "predict: Q? | a*",
            "predict: Q? | a | b",
            "predict: Q? | a* | b*",
            "predict: Q? | a* | b | c | d",
        ] {
            assert!(Prediction::from_title(bad).unwrap().is_err(), "{bad}");
        }
    }

    #[test]
    fn predictions_are_read_from_preset_links() {
        let text =
            "[one](?a=1 \"predict: Q? | x* | y\") and [two](?b=2) and [three](https://x \"predict: no\")";
        let found = predictions(text);
        assert_eq!(found.len(), 1);
        assert_eq!(found[0].0, "a=1");
        assert_eq!(found[0].1.as_ref().unwrap().answer, 0);
    }
}
