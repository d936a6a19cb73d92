//! What a lesson may draw in the view's place (the overview's trade-off plot):
//! declared by the lesson ([`LessonDesc::panel`](crate::course::lesson::LessonDesc)),
//! drawn by the shell for any lesson that declares one. The shell keeps the panel
//! while it is shown, gives it a slice of each frame for its work while the student
//! is not interacting, and applies what it asks for through the same checks as a
//! control's change.

use crate::course::lesson::State;
use crate::course::state::Change;
use crate::gpu::Gpu;
use crate::i18n::Lang;

/// A lesson's panel: in which states it replaces the view, and how one is made.
pub struct PanelDesc {
    pub shown: fn(&State) -> bool,
    pub create: fn() -> Box<dyn ViewPanel>,
}

/// A panel the shell keeps while it is shown (made again after it was not).
pub trait ViewPanel {
    /// Spend up to `budget` on its work (the overview's sweep measuring states).
    fn work(&mut self, gpu: &Gpu, state: &State, budget: web_time::Duration);
    /// Whether work is left: the shell then gives it frames.
    fn busy(&self) -> bool;
    /// Draw the panel filling `ui`, its first line `indent` points in (past the
    /// shell's button over the view's corner).
    fn ui(&mut self, ui: &mut egui::Ui, gpu: &Gpu, state: &State, lang: Lang, indent: f32) -> PanelOut;
}

/// What a panel drew, and what the student asked of it.
#[derive(Default)]
pub struct PanelOut {
    pub ask: Option<Ask>,
    /// Where the panel's items are on the screen (`name@x,y` in points) and how far
    /// its work is (`done/total`, `done`, `cancelled`): the page hears both
    /// (`Host::plot`), and its tests find the items by them.
    pub positions: Vec<String>,
    pub progress: String,
}

/// What a click in a panel asks for.
#[derive(Clone, Debug, PartialEq)]
pub enum Ask {
    /// A change to this lesson's state.
    Change(Change),
    /// Another lesson, opened in this state.
    Open(State),
}
