//! When the lesson's view draws a frame, and how much CPU time a frame gives slow
//! lesson work (a light-map bake, the overview's ray-traced truth): the app's
//! frame-scheduling rules as a plain type, apart from egui and the GPU.
//!
//! - A frame is drawn only when what the view shows changes (the state, the view's
//!   size); a repaint of the same picture copies the view's target.
//! - The frame after a change gives slow work [`FRAME_BUDGET`], so that dragging stays
//!   smooth. Work it leaves unfinished goes on over the next frames, each with as much
//!   time as the rest of the last frame took to show, within
//!   [`FRAME_BUDGET`]..[`SETTLING_BUDGET`].
//! - While the learner is still changing things ([`INTERACTING`]), those frames wait
//!   [`SETTLING_PAUSE`], so that the next change's frame finds the GPU free; once they
//!   stop, at once.
//! - A frame drawn straight on the screen leaves the view's target stale; the next
//!   repaint of the same picture fills it once, so later repaints copy it.
//!
//! docs/PERFORMANCE.md has the measurements behind the numbers.

use web_time::{Duration, Instant};

/// How soon the panel shows newly arrived GPU times: not at once, so that the repaint
/// merges with the next frame while the user is still moving things.
pub const TIMINGS_REFRESH: Duration = Duration::from_millis(250);

/// CPU time the frame after a change gives slow lesson work, so dragging stays smooth.
pub const FRAME_BUDGET: Duration = Duration::from_millis(12);

/// The most CPU time a frame gives slow work that goes on for an unchanged state.
pub const SETTLING_BUDGET: Duration = Duration::from_millis(48);

/// For this long after the state last changed, the learner counts as still changing
/// things (keys repeating, a drag going on).
pub const INTERACTING: Duration = Duration::from_millis(300);

/// While the learner is changing things, unfinished slow work waits this long before
/// its next frame, which would otherwise queue on the GPU ahead of the next change's.
pub const SETTLING_PAUSE: Duration = Duration::from_millis(60);

/// What the app does after a frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Next {
    /// Nothing: the picture is complete; the next frame comes with the next change.
    Idle,
    /// Draw again after this long (zero: at once): slow work is unfinished.
    DrawAfter(Duration),
}

/// The scheduling state of one view. `K` says what the view shows (the app: the
/// lesson's state and the view's size in pixels).
#[derive(Debug)]
pub struct Schedule<K> {
    /// What the view shows, complete; `None` until the next frame is drawn.
    shown: Option<K>,
    /// What the last frame left unfinished, and when that frame began.
    settling: Option<(K, Instant)>,
    /// When what the view shows last changed.
    changed_at: Option<Instant>,
    /// The last frame went on the screen, not into the view's target.
    target_stale: bool,
}

impl<K> Default for Schedule<K> {
    fn default() -> Self {
        Self { shown: None, settling: None, changed_at: None, target_stale: false }
    }
}

impl<K: Clone + PartialEq> Schedule<K> {
    /// The next frame draws, whatever it shows (a new lesson or shader, a new target).
    pub fn invalidate(&mut self) {
        self.shown = None;
    }

    /// The view shows a complete picture.
    pub fn is_shown(&self) -> bool {
        self.shown.is_some()
    }

    /// Whether the last frame went on the screen (the view's target is stale).
    pub fn on_screen(&self) -> bool {
        self.target_stale
    }

    /// Whether `key` needs a frame now, and if so the CPU time its slow work may take.
    /// `last_render`: how long the last frame's own rendering took, which is not time
    /// spent showing it.
    pub fn frame(&mut self, key: &K, now: Instant, last_render: Duration) -> Option<Duration> {
        if self.shown.as_ref() == Some(key) {
            return None;
        }
        Some(match &self.settling {
            Some((settling, start)) if settling == key => {
                rest_of_frame(now.saturating_duration_since(*start), last_render)
            }
            _ => {
                self.changed_at = Some(now);
                FRAME_BUDGET
            }
        })
    }

    /// A frame of `key`, begun at `start`, was drawn (`on_screen`: on the screen, not
    /// into the view's target), leaving slow work `unfinished` or not.
    pub fn drawn(&mut self, key: K, start: Instant, unfinished: bool, on_screen: bool) -> Next {
        self.target_stale = on_screen;
        if unfinished {
            let since_change = self.changed_at.map_or(INTERACTING, |at| start.saturating_duration_since(at));
            self.shown = None;
            self.settling = Some((key, start));
            Next::DrawAfter(settling_delay(since_change))
        } else {
            self.shown = Some(key);
            self.settling = None;
            Next::Idle
        }
    }

    /// A repaint of the same picture: whether the view's target must be filled first
    /// (the last frame went on the screen). It counts as filled from now on.
    pub fn fill_stale_target(&mut self) -> bool {
        std::mem::take(&mut self.target_stale)
    }
}

/// The CPU time slow work gets in the frame after one that took `frame` from its
/// start to the next, `own` of it spent on the frame's own rendering or work: the
/// rest (the time the frame took to show), within [`FRAME_BUDGET`]..[`SETTLING_BUDGET`].
/// On a fast device a frame is shown in a few milliseconds and the work keeps
/// [`FRAME_BUDGET`]; on a CPU rasteriser, where showing one takes 60 ms, the work gets
/// a comparable share instead of a sixth.
fn rest_of_frame(frame: Duration, own: Duration) -> Duration {
    frame.saturating_sub(own).clamp(FRAME_BUDGET, SETTLING_BUDGET)
}

/// The budget of slow work that runs a slice a frame while the picture it feeds does
/// not change (the trade-off plot's sweep), by the rule a lesson's own unfinished work
/// follows ([`Schedule::frame`]): [`FRAME_BUDGET`] for the first slice, then the rest
/// of the last frame.
#[derive(Debug, Default)]
pub struct Pacer {
    /// When the last slice began, and how long it took.
    last: Option<(Instant, Duration)>,
}

impl Pacer {
    /// The next slice's budget, at `now`.
    pub fn budget(&self, now: Instant) -> Duration {
        match self.last {
            Some((start, used)) => rest_of_frame(now.saturating_duration_since(start), used),
            None => FRAME_BUDGET,
        }
    }

    /// A slice began at `start` and took `used`.
    pub fn worked(&mut self, start: Instant, used: Duration) {
        self.last = Some((start, used));
    }

    /// The work paused (the learner interacts, or it is done): the next slice is a
    /// first one again, whatever time passed meanwhile.
    pub fn pause(&mut self) {
        self.last = None;
    }
}

/// How long unfinished slow work waits before its next frame, `since_change` after
/// the state last changed: [`SETTLING_PAUSE`] while the learner is still changing
/// things ([`INTERACTING`]); none once they have stopped, so that the work finishes
/// as soon as it can.
pub fn settling_delay(since_change: Duration) -> Duration {
    if since_change < INTERACTING {
        SETTLING_PAUSE
    } else {
        Duration::ZERO
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MS: Duration = Duration::from_millis(1);

    #[test]
    fn unfinished_work_pauses_while_the_learner_is_changing_things() {
        // Just after a change and while keys still repeat: a pause before the next
        // frame of unfinished work, so that the next key's frame finds the GPU free.
        assert_eq!(settling_delay(Duration::ZERO), SETTLING_PAUSE);
        assert_eq!(settling_delay(INTERACTING - MS), SETTLING_PAUSE);
        // Once the learner has stopped: at once.
        assert_eq!(settling_delay(INTERACTING), Duration::ZERO);
        assert_eq!(settling_delay(Duration::MAX), Duration::ZERO);
        // The pause is shorter than the window, or it would outlast it.
        assert!(SETTLING_PAUSE < INTERACTING);
    }

    #[test]
    fn paced_work_gets_the_rest_of_the_last_frame() {
        let t0 = Instant::now();
        let mut p = Pacer::default();
        assert_eq!(p.budget(t0), FRAME_BUDGET, "the first slice");
        // A fast device: 12 ms of work in a 16.7 ms frame leaves less than the floor.
        p.worked(t0, FRAME_BUDGET);
        assert_eq!(p.budget(t0 + 17 * MS), FRAME_BUDGET);
        // A slow device: the frame took 12 ms of work and 30 ms to show.
        assert_eq!(p.budget(t0 + 42 * MS), 30 * MS);
        // A CPU rasteriser, 60 ms to show: never more than the settling budget.
        p.worked(t0 + 42 * MS, 30 * MS);
        assert_eq!(p.budget(t0 + 132 * MS), SETTLING_BUDGET);
        // After a pause the time that passed is not a frame's.
        p.pause();
        assert_eq!(p.budget(t0 + 20_000 * MS), FRAME_BUDGET);
    }

    #[test]
    fn a_frame_is_drawn_only_when_the_picture_changes() {
        let t0 = Instant::now();
        let mut s = Schedule::default();
        assert_eq!(s.frame(&1, t0, Duration::ZERO), Some(FRAME_BUDGET), "the first frame draws");
        assert_eq!(s.drawn(1, t0, false, false), Next::Idle);
        assert!(s.is_shown());
        assert_eq!(s.frame(&1, t0 + 5 * MS, Duration::ZERO), None, "the same picture: no frame");
        assert_eq!(s.frame(&2, t0 + 9 * MS, Duration::ZERO), Some(FRAME_BUDGET), "a change draws");
        s.drawn(2, t0 + 9 * MS, false, false);
        s.invalidate();
        assert_eq!(s.frame(&2, t0 + 20 * MS, Duration::ZERO), Some(FRAME_BUDGET), "invalidated: draws again");
    }

    #[test]
    fn unfinished_work_goes_on_with_the_time_the_last_frame_took_to_show() {
        let t0 = Instant::now();
        let mut s = Schedule::default();
        assert_eq!(s.frame(&7, t0, Duration::ZERO), Some(FRAME_BUDGET));
        // Unfinished, just after the change: the next frame after a pause.
        assert_eq!(s.drawn(7, t0, true, false), Next::DrawAfter(SETTLING_PAUSE));
        assert!(!s.is_shown());
        // The next frame of the same state gets what the last one took beyond its own
        // rendering, within the two budgets.
        assert_eq!(s.frame(&7, t0 + 40 * MS, 10 * MS), Some(30 * MS));
        assert_eq!(s.frame(&7, t0 + 5 * MS, 2 * MS), Some(FRAME_BUDGET));
        assert_eq!(s.frame(&7, t0 + 500 * MS, 10 * MS), Some(SETTLING_BUDGET));
        // Long after the change: at once.
        assert_eq!(s.drawn(7, t0 + INTERACTING, true, false), Next::DrawAfter(Duration::ZERO));
        // Finished: nothing more to draw.
        assert_eq!(s.drawn(7, t0 + INTERACTING + 40 * MS, false, false), Next::Idle);
        assert_eq!(s.frame(&7, t0 + INTERACTING + 50 * MS, Duration::ZERO), None);
        // A change in the middle of unfinished work restarts the budget and the window.
        s.drawn(7, t0, true, false);
        assert_eq!(s.frame(&8, t0 + 70 * MS, 10 * MS), Some(FRAME_BUDGET));
        assert_eq!(s.drawn(8, t0 + 70 * MS, true, false), Next::DrawAfter(SETTLING_PAUSE));
    }

    #[test]
    fn a_frame_on_the_screen_leaves_the_target_to_fill_once() {
        let t0 = Instant::now();
        let mut s = Schedule::default();
        s.frame(&1, t0, Duration::ZERO);
        s.drawn(1, t0, false, true);
        assert!(s.on_screen());
        assert!(s.fill_stale_target(), "the first repaint fills the target");
        assert!(!s.fill_stale_target(), "later ones copy it");
        assert!(!s.on_screen());
        s.frame(&2, t0, Duration::ZERO);
        s.drawn(2, t0, false, false);
        assert!(!s.fill_stale_target(), "a frame into the target leaves nothing to fill");
    }
}
