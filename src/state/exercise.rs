//! Exercises: goals about the picture that the truth decides. Each lesson has a few
//! (`LessonDesc::exercises`). A *truth* exercise is met when its condition holds for
//! the current state and for the view measured against the CPU ray tracer at
//! [`CHECK_SIZE`] (the same figures in the page, the desktop app and
//! `shadowlab exercise`); a *predict* exercise asks a question first, and the
//! student answers it, tries the state that shows it, and reveals the answer.
//!
//! A *pixel* exercise asks the student to find a pixel: it is met when the pixel
//! pinned in the inspector (`crate::course::inspect`) is explained as the goal
//! says (its numbers, its verdict), in the current state.
//!
//! Every exercise names a state that meets it and one that does not (a pixel
//! exercise's with its `inspect=X,Y` pin); the tests check both verdicts, and the
//! page offers the first as "show a solution".

use crate::i18n::{tr, Tr};
use crate::truth::reference::MaskStats;

/// The size the truth is measured at for a check: the Shader tab's probe width, 16:9.
pub const CHECK_SIZE: (u32, u32) = (CHECK_WIDTH, 90);

/// The width of the small views that measure against the truth: an exercise's check,
/// and the Shader tab's agreement figure (`crate::course::probe`).
pub const CHECK_WIDTH: u32 = 160;

pub const MET: Tr = tr("Met: the ray tracer agrees.", "Выполнено: трассировщик согласен.");

/// An exercise on a state of type `S` (the lesson's `State`) and a pixel explained
/// of type `P` (the inspector's `Inspection`); course data does not need to know
/// what either holds, only that a check reads them.
pub struct Exercise<S: 'static, P: 'static = ()> {
    pub goal: Tr,
    /// Said when the goal is not met (or, for a question, after the answer).
    pub hint: Tr,
    pub check: Check<S, P>,
    /// A state (URL query) that meets the goal, or shows a question's answer.
    pub solution: &'static str,
    /// A state that does not meet it (the tests' counter-example).
    pub counter: &'static str,
}

pub enum Check<S: 'static, P: 'static = ()> {
    /// Met when this holds for the state (its typed settings) and the view's
    /// comparison with the truth.
    Truth(fn(&S, &Figures) -> bool),
    /// Met when this holds for the state and the pinned pixel's explanation.
    Pixel(fn(&S, &P) -> bool),
    /// A question: its options, and which one is right.
    Predict { options: &'static [Tr], answer: usize },
}

/// The comparison with the truth, as shares of the compared pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Figures {
    pub agreement: f64,
    pub false_shadow: f64,
    pub missed_shadow: f64,
    /// Pixels drawn where the truth has no surface (or none drawn where it has),
    /// as a share of the compared ones: a shadow hanging in the air.
    pub coverage_mismatch: f64,
}

impl Figures {
    pub fn of(stats: &MaskStats) -> Self {
        let share = |n: usize| n as f64 / stats.covered.max(1) as f64;
        Figures {
            agreement: stats.agreement(),
            false_shadow: share(stats.false_shadow),
            missed_shadow: share(stats.missed_shadow),
            coverage_mismatch: share(stats.coverage_mismatch),
        }
    }
}

impl<S, P> Exercise<S, P> {
    pub fn is_question(&self) -> bool {
        matches!(self.check, Check::Predict { .. })
    }

    pub fn is_pixel(&self) -> bool {
        matches!(self.check, Check::Pixel(_))
    }

    /// Whether a truth exercise is met (a question is never "met": it is answered;
    /// a pixel exercise is met at a pixel, [`Exercise::met_at`]).
    pub fn met(&self, state: &S, figures: &Figures) -> bool {
        match self.check {
            Check::Truth(condition) => condition(state, figures),
            Check::Pixel(_) | Check::Predict { .. } => false,
        }
    }

    /// Whether a pixel exercise is met at this pinned pixel.
    pub fn met_at(&self, state: &S, pixel: &P) -> bool {
        match self.check {
            Check::Pixel(condition) => condition(state, pixel),
            Check::Truth(_) | Check::Predict { .. } => false,
        }
    }
}
