//! The live panel as a state machine: [`LivePanel::update`] takes a [`Msg`] (a slider moved, a
//! key typed, a timer fired, the solver answered) and returns the [`Effect`]s the page carries
//! out (post a live request, write an input, show a message, arm a timer, write the URL). A
//! transition never touches the DOM, so every rule of the panel is tested natively:
//!
//! - a slider's value is applied at once and posted through the [`LiveGate`] (one request in
//!   flight during a drag, the next at an idle moment), its inputs written at the next frame;
//! - a typed value waits in a [`TypedDraft`] until Enter, blur or a pause, and is checked at
//!   every keystroke (the message beside the box, never a request);
//! - b̄₂ follows b̄₁ unless the bearings are set apart ([`LivePanel::set`], through the
//!   model's one rule, [`Controls::set_linked`]);
//! - requests carry increasing ids; an answer older than the newest drawn, or issued before a
//!   restart from rest, is stale ([`LivePanel::accept`]);
//! - "hold axes" numbers each hold, so a drawing knows which held ranges it may reuse;
//! - a branch change between two drawn results is named ([`Jump`]);
//! - the URL hash is written once a stream of changes settles ([`HashSettle`]).

use std::collections::BTreeMap;

use crate::model::{Control, Controls, State};

use super::classroom::{Jump, URange};
use super::controls::{parse_value, plain};
use super::inputs::{Tick, TypedDraft, TYPING_PAUSE_MS};
use super::live_gate::LiveGate;
use super::url_state::{HashSettle, PageState, Settled};

/// How long a change waiting behind an answered live request waits for the main thread to be
/// idle before it is posted anyway ([`LiveGate`]): a page busy in every frame still gets a
/// result every solve plus this.
pub const LIVE_IDLE_WAIT_MS: u32 = 100;

/// A display option of the live panel (a checkbox beside the charts).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LiveOption {
    /// b̄₁ and b̄₂ set apart (`#apart`).
    Apart,
    /// The spectrum on a log scale (`#log`).
    LogSpectrum,
    /// The mesh-frequency multiples marked on the spectrum (`#marks`).
    MeshMarks,
}

impl LiveOption {
    /// Every option, in page order.
    pub const ALL: [LiveOption; 3] = [
        LiveOption::Apart,
        LiveOption::LogSpectrum,
        LiveOption::MeshMarks,
    ];

    /// The checkbox's id.
    pub fn id(self) -> &'static str {
        match self {
            LiveOption::Apart => "apart",
            LiveOption::LogSpectrum => "log",
            LiveOption::MeshMarks => "marks",
        }
    }

    /// Whether `state` has it on.
    pub fn of(self, state: &PageState) -> bool {
        match self {
            LiveOption::Apart => state.apart,
            LiveOption::LogSpectrum => state.log_spectrum,
            LiveOption::MeshMarks => state.mesh_marks,
        }
    }
}

/// What the status line says about the live solver.
#[derive(Debug, Clone, PartialEq)]
pub enum Status {
    /// A request is being solved.
    Solving,
    /// The state was dropped and a request from rest posted.
    Restarting,
    /// A typed value was not applied (its message is beside the box).
    NotApplied(Control),
}

impl Status {
    /// The status line's text.
    pub fn text(&self) -> String {
        match self {
            Status::Solving => "solving…".to_string(),
            Status::Restarting => "restarting from rest…".to_string(),
            Status::NotApplied(c) => format!(
                "{}: not applied; the last good result stays",
                plain(c.symbol())
            ),
        }
    }
}

/// What happens to the live panel.
#[derive(Debug, Clone, PartialEq)]
pub enum Msg {
    /// A slider moved to `value` (part of a drag: posted through the gate).
    Slide {
        /// The slider's control.
        control: Control,
        /// Its new value.
        value: f64,
    },
    /// A number box now reads `text`: checked, not applied.
    Keystroke {
        /// The box's control.
        control: Control,
        /// What the box reads.
        text: String,
    },
    /// A number box's pause timer fired.
    TypingPause {
        /// The box's control.
        control: Control,
    },
    /// Enter in a number box, or (`blur`) leaving it: what was typed is applied now.
    TypedDone {
        /// The box's control.
        control: Control,
        /// The box lost focus (rather than Enter).
        blur: bool,
    },
    /// A value given in another form (the pinion speed in rpm for Ω): applied now, the number
    /// box rewritten.
    Apply {
        /// The control.
        control: Control,
        /// Its checked value.
        value: f64,
    },
    /// A display option's checkbox changed.
    Option {
        /// Which.
        option: LiveOption,
        /// On or off.
        on: bool,
    },
    /// "Hold axes" on or off.
    HoldAxes(bool),
    /// Solve the current controls (the page opened, the pair or the load changed; "Restart
    /// from rest" with `from_rest`).
    Solve {
        /// Drop the carried state and start from rest.
        from_rest: bool,
    },
    /// "Defaults": the model's defaults, the view and units kept.
    Defaults,
    /// The live panel set to `controls` from elsewhere (a sweep column, a map pixel, a story
    /// step, a preset), solved from rest when `from_rest`.
    SetControls {
        /// The new controls.
        controls: Controls,
        /// Solve from rest rather than continue.
        from_rest: bool,
    },
    /// The live panel set to `controls` and started on a chosen orbit through `state` (a
    /// stable point of a computed branch), so it shows that orbit.
    StartOnOrbit {
        /// The controls at the orbit.
        controls: Controls,
        /// Its state on the section τ = 0 mod T.
        state: State,
    },
    /// A link was opened (the hash changed): its state replaces the page's.
    FromLink(PageState),
    /// The solver answered live request `id` (a result or a refusal).
    Answered {
        /// The request's id.
        id: u64,
    },
    /// The idle moment the panel asked for ([`Effect::WhenIdle`]) came.
    Idle,
    /// A result was drawn: its id, u range and Ω, for the jump line.
    Drawn {
        /// The result's id.
        id: u64,
        /// Its u range.
        range: URange,
        /// The Ω it was solved at.
        omega: f64,
    },
    /// The hash timer ([`Effect::HashTimer`]) fired.
    HashTimer,
    /// The solver was replaced after a crash: nothing is in flight; solve from rest.
    Restarted,
}

/// What the page does for the live panel.
#[derive(Debug, Clone, PartialEq)]
pub enum Effect {
    /// Post a live request `id` for `controls` (from rest when `reset`).
    Post {
        /// The request id (increasing).
        id: u64,
        /// The controls to solve.
        controls: Controls,
        /// From rest.
        reset: bool,
        /// From this state (a chosen orbit) instead.
        start: Option<State>,
    },
    /// Write a control's slider and physical value now, and its number box when
    /// `number_too`; its message cleared.
    Sync {
        /// The control.
        control: Control,
        /// The number box too.
        number_too: bool,
    },
    /// Write these controls' inputs (number boxes too) at the next animation frame, with the
    /// frame's other writes (a dragged slider; a write now would make its next pointer move
    /// lay the page out again), then say [`Status::Solving`].
    SyncNextFrame(Vec<Control>),
    /// Every input from the state (a link, defaults, a preset); drafts elsewhere dropped.
    SyncAll,
    /// The message beside a control's boxes ("" clears it).
    Message {
        /// The control.
        control: Control,
        /// The message.
        text: String,
    },
    /// The status line.
    Status(Status),
    /// Fire [`Msg::TypingPause`] for `control` after `ms`.
    TypingTimer {
        /// The box's control.
        control: Control,
        /// Delay, ms.
        ms: f64,
    },
    /// Fire [`Msg::HashTimer`] after `ms`.
    HashTimer {
        /// Delay, ms.
        ms: f64,
    },
    /// Write the URL hash now.
    WriteHash,
    /// Fire [`Msg::Idle`] at the main thread's next idle moment, at most `max_ms` later.
    WhenIdle {
        /// Longest wait, ms.
        max_ms: u32,
    },
    /// The bearing link changed: the second bearing's row shows it.
    ShowLink,
    /// The spectrum is drawn again (a display option changed).
    RedrawSpectrum,
    /// The live charts take held axis ranges afresh (`Some(epoch)`) or none.
    Hold(Option<u64>),
    /// The jump line is cleared (a restart from rest).
    ClearJump,
    /// A branch change: the jump line's text and the number of jumps named so far.
    Jump {
        /// The line.
        text: String,
        /// Jumps so far (`#jump[data-jumps]`).
        count: u64,
    },
}

/// The live panel's state.
#[derive(Debug, Clone, Default)]
pub struct LivePanel {
    state: PageState,
    drafts: BTreeMap<Control, TypedDraft>,
    gate: LiveGate,
    /// The last request id issued (live requests and the page's other requests share it).
    last_id: u64,
    /// Results with a smaller id were issued before a restart from rest: stale.
    drop_below: u64,
    /// Id of the newest result accepted for drawing.
    last_drawn: u64,
    /// "Hold axes": the epoch of the current hold.
    hold: Option<u64>,
    hold_epoch: u64,
    /// Id and u range of the last result drawn, for the jump line.
    last_range: Option<(u64, URange)>,
    jumps: u64,
    hash: HashSettle,
}

impl LivePanel {
    /// The panel at `state` (from the page's link).
    pub fn new(state: PageState) -> Self {
        Self {
            state,
            ..Self::default()
        }
    }

    /// What the panel shows.
    pub fn state(&self) -> &PageState {
        &self.state
    }

    /// The page-wide settings kept in the link beside the controls (view, units, waveform
    /// quantity, K_v axis, ISO grade, power) changed elsewhere: `f` changes them. The controls
    /// and the bearing link are the panel's and change only through [`LivePanel::update`].
    pub fn settings(&mut self, f: impl FnOnce(&mut PageState)) {
        let (controls, apart) = (self.state.controls, self.state.apart);
        f(&mut self.state);
        self.state.controls = controls;
        self.state.apart = apart;
    }

    /// A new request id for a request that is not live (the stiffness, the load): ids are
    /// shared so that the worker's answers are ordered.
    pub fn issue_id(&mut self) -> u64 {
        self.last_id += 1;
        self.last_id
    }

    /// The newest request id issued.
    pub fn last_id(&self) -> u64 {
        self.last_id
    }

    /// Whether a result of request `id` is drawn: newer than the one on screen and not
    /// issued before a restart from rest. Accepting it makes it the one on screen.
    pub fn accept(&mut self, id: u64) -> bool {
        if self.is_stale(id) || id <= self.last_drawn {
            return false;
        }
        self.last_drawn = id;
        true
    }

    /// Request `id` was issued before the last restart from rest.
    pub fn is_stale(&self, id: u64) -> bool {
        id < self.drop_below
    }

    /// Whether something typed in a control's box waits to be applied.
    pub fn is_typing(&self, control: Control) -> bool {
        self.drafts.get(&control).is_some_and(|d| d.is_pending())
    }

    /// The epoch of "hold axes", if on.
    pub fn hold(&self) -> Option<u64> {
        self.hold
    }

    /// Set `control` to `value`, the bearing link applied ([`Controls::set_linked`]: while the
    /// bearings are not apart they are one clearance). The controls that changed, the one set
    /// first.
    pub fn set(&mut self, control: Control, value: f64) -> Vec<Control> {
        self.state
            .controls
            .set_linked(control, value, self.state.apart)
            .to_vec()
    }

    /// The transition of `msg` at `now_ms`.
    pub fn update(&mut self, msg: Msg, now_ms: f64) -> Vec<Effect> {
        let mut fx = Vec::new();
        match msg {
            Msg::Slide { control, value } => {
                self.drafts.remove(&control);
                match control.check(value) {
                    Ok(v) => {
                        let changed = self.set(control, v);
                        fx.push(Effect::SyncNextFrame(changed));
                        self.changed(now_ms, &mut fx);
                    }
                    Err(e) => fx.push(Effect::Message {
                        control,
                        text: e.message(),
                    }),
                }
            }
            Msg::Keystroke { control, text } => {
                let message = parse_value(control, &text).err().unwrap_or_default();
                fx.push(Effect::Message {
                    control,
                    text: message,
                });
                self.drafts
                    .entry(control)
                    .or_default()
                    .keystroke(&text, now_ms);
                fx.push(Effect::TypingTimer {
                    control,
                    ms: TYPING_PAUSE_MS,
                });
            }
            Msg::TypingPause { control } => {
                if let Some(d) = self.drafts.get_mut(&control) {
                    match d.tick(now_ms) {
                        Tick::Commit(text) => self.typed(control, &text, now_ms, &mut fx),
                        Tick::Wait(ms) => fx.push(Effect::TypingTimer { control, ms }),
                        Tick::Idle => {}
                    }
                }
            }
            Msg::TypedDone { control, blur } => {
                let text =
                    self.drafts
                        .get_mut(&control)
                        .and_then(|d| if blur { d.blur() } else { d.enter() });
                if let Some(text) = text {
                    self.typed(control, &text, now_ms, &mut fx);
                }
            }
            Msg::Apply { control, value } => {
                self.drafts.remove(&control);
                self.apply(control, value, true, now_ms, &mut fx);
            }
            Msg::Option { option, on } => self.option(option, on, &mut fx),
            Msg::HoldAxes(on) => {
                self.hold_epoch += 1;
                self.hold = on.then_some(self.hold_epoch);
                fx.push(Effect::Hold(self.hold));
            }
            Msg::Solve { from_rest } => self.post(from_rest, &mut fx),
            Msg::Defaults => {
                let kept = self.state;
                self.state = PageState {
                    view: kept.view,
                    units: kept.units,
                    wave: kept.wave,
                    ..PageState::default()
                };
                self.drafts.clear();
                fx.extend([Effect::SyncAll, Effect::WriteHash]);
                self.post(true, &mut fx);
            }
            Msg::SetControls {
                controls,
                from_rest,
            } => {
                self.take_controls(controls, &mut fx);
                self.post(from_rest, &mut fx);
            }
            Msg::StartOnOrbit { controls, state } => {
                self.take_controls(controls, &mut fx);
                fx.push(Effect::Status(Status::Restarting));
                self.post_from(true, Some(state), &mut fx);
            }
            Msg::FromLink(state) => {
                self.state = state;
                self.drafts.clear();
                fx.push(Effect::SyncAll);
                self.post(false, &mut fx);
            }
            Msg::Answered { id } => {
                if self.gate.answered(id) {
                    fx.push(Effect::WhenIdle {
                        max_ms: LIVE_IDLE_WAIT_MS,
                    });
                }
            }
            Msg::Idle => {
                if self.gate.idle() {
                    self.post_quietly(false, &mut fx);
                }
            }
            Msg::Drawn { id, range, omega } => {
                if let Some((prev_id, prev)) = self.last_range {
                    if !self.is_stale(prev_id) {
                        if let Some(j) = Jump::between(prev, range) {
                            self.jumps += 1;
                            fx.push(Effect::Jump {
                                text: j.text(omega),
                                count: self.jumps,
                            });
                        }
                    }
                }
                self.last_range = Some((id, range));
            }
            Msg::HashTimer => match self.hash.fire(now_ms) {
                Settled::Write => fx.push(Effect::WriteHash),
                Settled::Wait(ms) => fx.push(Effect::HashTimer { ms }),
            },
            Msg::Restarted => {
                self.gate.reset();
                self.post(true, &mut fx);
            }
        }
        fx
    }

    /// A typed value committed (Enter, blur or pause): applied, or its message shown.
    fn typed(&mut self, control: Control, text: &str, now_ms: f64, fx: &mut Vec<Effect>) {
        match parse_value(control, text) {
            Ok(v) => self.apply(control, v, false, now_ms, fx),
            Err(m) => {
                fx.push(Effect::Message { control, text: m });
                fx.push(Effect::Status(Status::NotApplied(control)));
            }
        }
    }

    /// Apply a checked value: its inputs written now (the number box unless it holds what was
    /// typed), then posted as a change of a stream.
    fn apply(
        &mut self,
        control: Control,
        value: f64,
        number_too: bool,
        now_ms: f64,
        fx: &mut Vec<Effect>,
    ) {
        for c in self.set(control, value) {
            fx.push(Effect::Sync {
                control: c,
                number_too: number_too || c != control,
            });
        }
        fx.push(Effect::SyncNextFrame(Vec::new()));
        self.changed(now_ms, fx);
    }

    /// The controls changed in a stream: the hash written once they settle, a request posted
    /// now or once the one in flight is answered.
    fn changed(&mut self, now_ms: f64, fx: &mut Vec<Effect>) {
        if let Some(ms) = self.hash.change(now_ms) {
            fx.push(Effect::HashTimer { ms });
        }
        if self.gate.change() {
            self.post_quietly(false, fx);
        }
    }

    fn option(&mut self, option: LiveOption, on: bool, fx: &mut Vec<Effect>) {
        match option {
            LiveOption::Apart => {
                self.state.apart = on;
                fx.push(Effect::ShowLink);
                let (b1, b2) = (self.state.controls.bearing1, self.state.controls.bearing2);
                if !on && b2 != b1 {
                    self.set(Control::Bearing1, b1);
                    fx.push(Effect::Sync {
                        control: Control::Bearing2,
                        number_too: true,
                    });
                    fx.push(Effect::WriteHash);
                    self.post(false, fx);
                    return;
                }
            }
            LiveOption::LogSpectrum => {
                self.state.log_spectrum = on;
                fx.push(Effect::RedrawSpectrum);
            }
            LiveOption::MeshMarks => {
                self.state.mesh_marks = on;
                fx.push(Effect::RedrawSpectrum);
            }
        }
        fx.push(Effect::WriteHash);
    }

    /// Controls set from elsewhere: the bearings apart where they differ, drafts dropped, every
    /// input written.
    fn take_controls(&mut self, controls: Controls, fx: &mut Vec<Effect>) {
        self.state.controls = controls;
        self.state.apart = controls.bearing1 != controls.bearing2;
        self.drafts.clear();
        fx.push(Effect::SyncAll);
    }

    /// Post a live request, the status line saying so now.
    fn post(&mut self, reset: bool, fx: &mut Vec<Effect>) {
        fx.push(Effect::Status(if reset {
            Status::Restarting
        } else {
            Status::Solving
        }));
        self.post_quietly(reset, fx);
    }

    /// Post a live request; the status line follows with the inputs at the next frame.
    fn post_quietly(&mut self, reset: bool, fx: &mut Vec<Effect>) {
        self.post_from(reset, None, fx);
    }

    /// Post a live request from `start` when given (as a reset: older answers are dropped).
    fn post_from(&mut self, reset: bool, start: Option<State>, fx: &mut Vec<Effect>) {
        let id = self.issue_id();
        if reset {
            self.drop_below = id;
            fx.push(Effect::ClearJump);
        }
        self.gate.posted(id);
        fx.push(Effect::Post {
            id,
            controls: self.state.controls,
            reset,
            start,
        });
    }
}
