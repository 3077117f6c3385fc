//! Typed values in a number box: applied on Enter, on blur, or after a pause in typing,
//! never per keystroke.
//!
//! The live solver carries its state from one value to the next, so every applied value is a
//! step of a slow speed change. Applying each keystroke prefix would solve the intermediate
//! values too: typing 0.995 while coming down from Ω = 1.05 would pass through Ω = 0.9 (below
//! the ≈ 0.903 end of the large-amplitude branch) and drop the state onto the other branch.
//! A [`TypedDraft`] holds what is being typed until the person is done with it. Slider drags
//! do not go through it: each drag step is a small, intended change and is applied live.

/// Pause after the last keystroke before a typed value is applied, in ms: longer than the gap
/// between keystrokes of someone typing a number (≈ 150–300 ms), short enough that a value
/// typed without Enter still arrives without a wait that feels broken.
pub const TYPING_PAUSE_MS: f64 = 800.0;

/// What a number box's clock says when checked back ([`TypedDraft::tick`]).
#[derive(Debug, Clone, PartialEq)]
pub enum Tick {
    /// The pause has passed: apply this text.
    Commit(String),
    /// A keystroke came since: check again after this many ms.
    Wait(f64),
    /// Nothing is being typed.
    Idle,
}

/// The text typed in one number box and not yet applied.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TypedDraft {
    /// (text, time of the last keystroke in ms).
    pending: Option<(String, f64)>,
}

impl TypedDraft {
    /// A keystroke: the box now reads `text` (at `now_ms`). Nothing is applied; the caller
    /// checks back with [`Self::tick`] after [`TYPING_PAUSE_MS`].
    pub fn keystroke(&mut self, text: &str, now_ms: f64) {
        self.pending = Some((text.to_string(), now_ms));
    }

    /// Enter pressed: the typed text, if any, is applied now.
    pub fn enter(&mut self) -> Option<String> {
        self.pending.take().map(|(t, _)| t)
    }

    /// The box lost focus: as Enter.
    pub fn blur(&mut self) -> Option<String> {
        self.enter()
    }

    /// The clock at `now_ms`: commit once [`TYPING_PAUSE_MS`] passed since the last keystroke.
    pub fn tick(&mut self, now_ms: f64) -> Tick {
        match &self.pending {
            None => Tick::Idle,
            Some((_, at)) => {
                let left = at + TYPING_PAUSE_MS - now_ms;
                if left > 0.0 {
                    Tick::Wait(left)
                } else {
                    self.enter().map_or(Tick::Idle, Tick::Commit)
                }
            }
        }
    }

    /// Drop the draft (the slider moved, or the state was replaced from a link or preset).
    pub fn cancel(&mut self) {
        self.pending = None;
    }

    /// Whether something typed is waiting to be applied.
    pub fn is_pending(&self) -> bool {
        self.pending.is_some()
    }
}
