//! Guided tours ("stories") through the paper's findings for a lecture or a student on
//! their own, as data.
//!
//! A [`Story`] is a few [`Step`]s; each step says two or three sentences, may ask the student
//! to predict before a "Reveal" shows the answer, sets the page (live controls and hold axes,
//! a paper preset or a sweep: an [`Action`]) and points at the chart or read-out it talks
//! about ([`Point`]). The claims a step's text makes about the model are listed with it
//! ([`Claim`]) and checked against the library by the native tests (`tests/ui_stories.rs`).
//! The stories themselves are the file `stories/stories.json`, included in the build and
//! parsed once ([`STORIES`]): each type below reads its JSON form (enums by their snake-case
//! names, `{"live": {...}}`, `"keep"`; a [`Set`] as `{"omega": 1.283, "b": 0.6}`).
//!
//! [`StoryPanel::update`] is the panel's state machine: a [`Msg`] (a button, a key, the URL) in,
//! the [`Effect`]s the page carries out (set the live panel, run a sweep, point at an element,
//! write the URL) out; what the panel shows is [`StoryPanel::view`]. The step is in the URL as
//! `story=jump&step=3` (1-based), so a lecturer can hand out a link to step 3.

use crate::analysis::classify::Motion;
use crate::analysis::impact::ImpactRegime;
use crate::analysis::sweep::{Direction, SweepParam, SweepSpec};
use crate::model::{Control, Controls};
use serde::Deserialize;

use super::url_state::Extras;

mod data;

/// Controls changed from the paper's defaults ([`Controls::default`]); b̄₂ is listed with b̄₁
/// when both bearings change.
pub type Set = &'static [(Control, f64)];

/// The paper's defaults with `set` applied.
pub fn controls_of(set: Set) -> Controls {
    set.iter()
        .fold(Controls::default(), |c, &(control, v)| c.with(control, v))
}

/// What a step (or its reveal) does to the page.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Action {
    /// Leave the page as it is (the student acts).
    Keep,
    /// The live panel at the paper's defaults with `set` applied; solved from rest, or from the
    /// state on screen (a slow change, as the slider does); hold axes switched if `hold` says.
    Live {
        /// The controls changed from the defaults.
        #[serde(deserialize_with = "data::set")]
        set: Set,
        /// Start from rest (otherwise the carried state continues).
        from_rest: bool,
        /// Switch hold axes on or off (None: leave it).
        #[serde(default)]
        hold: Option<bool>,
    },
    /// A paper figure ([`crate::presets`]): its controls on the live panel and, for a sweep
    /// figure, its sweep.
    Preset(#[serde(deserialize_with = "data::leak_str")] &'static str),
    /// A sweep over the defaults with `set` applied (also put on the live panel, from rest).
    Sweep {
        /// The controls changed from the defaults (the swept one is overwritten along it).
        #[serde(deserialize_with = "data::set")]
        set: Set,
        /// The swept parameter.
        param: SweepParam,
        /// First value.
        from: f64,
        /// Last value.
        to: f64,
        /// Values per direction.
        points: usize,
        /// The directions drawn.
        #[serde(deserialize_with = "data::leak_slice")]
        directions: &'static [Direction],
        /// Every value from rest (the paper's protocol) instead of a continuation.
        reset: bool,
    },
    /// The orbit continuation over the defaults with `set` applied (also put on the live
    /// panel, from rest): the periodic orbits of `param` over [from, to], stable and unstable.
    Branch {
        /// The controls changed from the defaults.
        #[serde(deserialize_with = "data::set")]
        set: Set,
        /// The continued parameter.
        param: SweepParam,
        /// First value (the orbit found there is continued).
        from: f64,
        /// Last value.
        to: f64,
    },
}

impl Action {
    /// The sweep this action runs, if it runs one: a sweep action's, or a sweep preset's.
    pub fn sweep_spec(&self) -> Option<SweepSpec> {
        match *self {
            Action::Sweep {
                param,
                from,
                to,
                points,
                directions,
                reset,
                ..
            } => Some(SweepSpec {
                param,
                from,
                to,
                points,
                directions: directions.to_vec(),
                reset,
            }),
            Action::Preset(id) => crate::presets::preset(id).and_then(|p| p.sweep_spec()),
            Action::Keep | Action::Live { .. } | Action::Branch { .. } => None,
        }
    }
}

/// What a step points at.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Target {
    /// An element of the page by id (a chart's canvas, a read-out, a control row `{id}-row`).
    Element(#[serde(deserialize_with = "data::leak_str")] &'static str),
    /// A data coordinate on the bifurcation diagram (`#bifurcation`): the swept parameter's
    /// value `x` and, if given, the u value `y`. The step's own action runs that sweep.
    Diagram {
        /// The swept parameter's value.
        x: f64,
        /// A u value (None: a vertical line at `x`).
        #[serde(default)]
        y: Option<f64>,
    },
}

/// The diagram's canvas, on which [`Target::Diagram`] coordinates lie.
pub const DIAGRAM_ID: &str = "bifurcation";

/// A step's pointer: the target and the few words of its callout.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Point {
    /// What is pointed at.
    pub target: Target,
    /// The callout's words ("u range", "period doubling").
    #[serde(deserialize_with = "data::leak_str")]
    pub label: &'static str,
}

impl Point {
    /// The id of the element the page outlines: the target's, or the diagram's.
    pub fn element_id(&self) -> &'static str {
        match self.target {
            Target::Element(id) => id,
            Target::Diagram { .. } => DIAGRAM_ID,
        }
    }
}

/// Predict, then reveal: the question shown with the step, the answer after "Reveal".
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Predict {
    /// What the student is asked to predict.
    #[serde(deserialize_with = "data::leak_str")]
    pub question: &'static str,
    /// The answer.
    #[serde(deserialize_with = "data::leak_str")]
    pub reveal: &'static str,
    /// What "Reveal" does to the page (the experiment that answers the question).
    pub then: Action,
}

/// A claim a step's text makes about the model, checked against the library by the tests.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Claim {
    /// From rest at these controls the motion is `motion` (`analysis::point::analyse`).
    Motion {
        /// The controls changed from the defaults.
        #[serde(deserialize_with = "data::set")]
        set: Set,
        /// The motion.
        motion: Motion,
    },
    /// From rest at these controls the contact regime is `regime` (teeth in contact, parting,
    /// or hitting the back flank: u_min against ±b).
    Contact {
        /// The controls changed from the defaults.
        #[serde(deserialize_with = "data::set")]
        set: Set,
        /// The regime.
        regime: ImpactRegime,
    },
    /// Two settings give the same motion and u ranges whose ends differ by less than
    /// `fraction` of the span.
    Alike {
        /// One setting.
        #[serde(deserialize_with = "data::set")]
        a: Set,
        /// The other.
        #[serde(deserialize_with = "data::set")]
        b: Set,
        /// Largest change of either end of the u range, as a fraction of its span.
        fraction: f64,
    },
    /// A continuation of Ω up over [from, to] and one down over it disagree at `at`: their
    /// Poincaré u differ by more than `by` (two coexisting branches, hysteresis).
    Hysteresis {
        /// Low end.
        from: f64,
        /// High end.
        to: f64,
        /// Values per direction.
        points: usize,
        /// Where they disagree (a grid value).
        at: f64,
        /// Smallest difference of the section's u.
        by: f64,
    },
    /// The periodic orbits continued in Ω over [from, to] (from the attractor at `from`, the
    /// defaults otherwise: `hcrg branch`) turn at folds at the values `at` (within `within`)
    /// and are unstable between them.
    Folds {
        /// Low end.
        from: f64,
        /// High end.
        to: f64,
        /// The folds, ascending.
        #[serde(deserialize_with = "data::leak_slice")]
        at: &'static [f64],
        /// Largest distance of a fold from its claimed value.
        within: f64,
    },
    /// The basin fractions along Ω over [from, to] (`points` values, at the defaults, over
    /// the basins panel's default box: `hcrg basins --param omega --fractions`) have the rest
    /// start change basin once, between the neighbouring values `between`, from the orbit
    /// with the smaller u range to the one with the larger, both orbits there on either side.
    RestBasin {
        /// Low end.
        from: f64,
        /// High end.
        to: f64,
        /// Values.
        points: usize,
        /// The two values either side of the change.
        between: (f64, f64),
    },
    /// A continuation of Ω over [from, to] in `direction` has its largest change of the
    /// Poincaré u between two neighbouring values inside `between` (the jump off a fold).
    Jump {
        /// Low end.
        from: f64,
        /// High end.
        to: f64,
        /// Values.
        points: usize,
        /// The direction walked.
        direction: Direction,
        /// The interval holding both values of the jump.
        between: (f64, f64),
    },
}

/// One step of a story.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Step {
    /// Two or three sentences.
    #[serde(deserialize_with = "data::leak_str")]
    pub text: &'static str,
    /// Predict, then reveal (None: nothing to predict).
    #[serde(default)]
    pub predict: Option<Predict>,
    /// What entering the step does to the page.
    pub action: Action,
    /// What the text talks about.
    pub point_at: Point,
    /// The claims of the text that the library can check.
    #[serde(deserialize_with = "data::leak_slice")]
    pub claims: &'static [Claim],
}

/// A guided tour.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Story {
    /// The id in the URL (`story=jump`).
    #[serde(deserialize_with = "data::leak_str")]
    pub id: &'static str,
    /// The title.
    #[serde(deserialize_with = "data::leak_str")]
    pub title: &'static str,
    /// The steps, in order.
    #[serde(deserialize_with = "data::leak_slice")]
    pub steps: &'static [Step],
}

/// Every story, in the order of the paper: the steps' text, settings, pointers and claims are
/// data (`stories/stories.json`, included in the build and parsed once), the claims checked
/// against the library by the tests. Reads as a `&'static [Story]` (`STORIES.iter()`,
/// `STORIES[0]`, `for s in STORIES`).
pub const STORIES: Stories = Stories(());

/// The table of [`STORIES`]: a handle that reads as the parsed `&'static [Story]`.
#[derive(Debug, Clone, Copy)]
pub struct Stories(());

impl Stories {
    /// Every story.
    pub fn all(self) -> &'static [Story] {
        data::all()
    }
}

impl std::ops::Deref for Stories {
    type Target = [Story];

    fn deref(&self) -> &[Story] {
        data::all()
    }
}

impl IntoIterator for Stories {
    type Item = &'static Story;
    type IntoIter = std::slice::Iter<'static, Story>;

    fn into_iter(self) -> Self::IntoIter {
        data::all().iter()
    }
}

/// The story with this id.
pub fn story(id: &str) -> Option<&'static Story> {
    STORIES.iter().find(|s| s.id == id)
}

/// The story and step in the link: `story=jump&step=3`, `step` 1-based.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StoryLink {
    /// The story's id (one of [`STORIES`]).
    pub story: &'static str,
    /// The step, 1-based, within the story's steps.
    pub step: usize,
}

/// The hash keys of a story; `url_state::from_hash` skips them.
pub const KEYS: [&str; 2] = ["story", "step"];

/// The story link of a hash's `story` and `step` values: an unknown story is dropped, a step
/// that is not a whole number starts at 1, one beyond the story's steps is clamped to its
/// last; each with a notice. A step without a story is ignored with a notice.
pub fn link_of(
    story_value: Option<&str>,
    step_value: Option<&str>,
) -> (Option<StoryLink>, Vec<String>) {
    let mut notices = Vec::new();
    let Some(name) = story_value else {
        if let Some(s) = step_value {
            notices.push(format!(
                "step = “{}” without a story was ignored",
                super::controls::quoted(s)
            ));
        }
        return (None, notices);
    };
    let Some(s) = story(name) else {
        notices.push(format!("unknown story “{}”", super::controls::quoted(name)));
        return (None, notices);
    };
    let last = s.steps.len();
    let step = match step_value.map(|v| (v, v.trim().parse::<usize>())) {
        None => 1,
        Some((_, Ok(n))) if (1..=last).contains(&n) => n,
        Some((_, Ok(n))) if n > last => {
            notices.push(format!(
                "story “{}” has {last} steps: step {n} shows step {last}",
                s.id
            ));
            last
        }
        Some((v, _)) => {
            notices.push(format!(
                "step = “{}” is not a step of story “{}” (1 to {last}): it starts at step 1",
                super::controls::quoted(v),
                s.id
            ));
            1
        }
    };
    (Some(StoryLink { story: s.id, step }), notices)
}

/// The hash part (starting with `&`) of a story link; empty for none.
pub fn to_hash(link: Option<&StoryLink>) -> String {
    link.map(|l| format!("&story={}&step={}", l.story, l.step))
        .unwrap_or_default()
}

/// Whether the sweep panel already shows the sweep `want` (its un-zoomed spec is `want`), so a
/// step that runs it again need not: Next and Back through steps over one diagram keep it.
pub fn already_shown(shown: &Extras, want: &SweepSpec) -> bool {
    shown.sweep.as_ref().is_some_and(|l| &l.spec == want)
}

/// A message to the story panel.
#[derive(Debug, Clone, PartialEq)]
pub enum Msg {
    /// The header's "Stories" button: show the list of stories (or close it).
    Menu,
    /// Start a story at its first step.
    Open(String),
    /// The next step (→, PageDown, the Next button); nothing after the last.
    Next,
    /// The step before (←, PageUp, the Back button); nothing before the first.
    Back,
    /// Show the answer of the step's prediction and run its experiment.
    Reveal,
    /// Fold the panel to a slim strip (its step, Back and Next) or unfold it: the page gets
    /// its width back while the lecturer talks over the charts.
    Minimise,
    /// Close the panel (Escape, the close button).
    Close,
    /// The URL's story and step (at load or on a hash change).
    FromLink(Option<StoryLink>),
}

/// What the page must do after a transition, in order.
#[derive(Debug, Clone, PartialEq)]
pub enum Effect {
    /// Switch hold axes (its checkbox and the charts).
    Hold(bool),
    /// Set the live panel to these controls and solve them, from rest or from the state on
    /// screen.
    SetLive {
        /// The controls.
        controls: Controls,
        /// Start from rest.
        from_rest: bool,
    },
    /// Apply this paper preset (a sweep preset already shown only sets the live panel).
    RunPreset(&'static str),
    /// Run this sweep over the live panel's controls (unless it is shown already).
    RunSweep(SweepSpec),
    /// Continue the orbits of this run over the live panel's controls (unless shown already).
    RunBranch(crate::analysis::gear_branch::BranchSpec),
    /// Point at this (None: remove the pointer).
    Point(Option<Point>),
    /// Move the keyboard focus to the panel.
    Focus,
    /// Draw the panel from [`StoryPanel::view`].
    Render,
    /// Record the state in the URL.
    WriteHash,
    /// Show this notice (an unknown story).
    Notice(String),
}

/// Where the panel is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
enum Place {
    /// Closed.
    #[default]
    Closed,
    /// The list of stories.
    Menu,
    /// A story's step (indices into [`STORIES`] and its steps).
    Step {
        story: usize,
        step: usize,
        revealed: bool,
    },
}

/// What the panel shows.
#[derive(Debug, Clone, PartialEq)]
pub enum View {
    /// Nothing.
    Closed,
    /// The list of stories.
    Menu,
    /// A step.
    Step(StepView),
}

/// A step as the panel shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct StepView {
    /// The story.
    pub story: &'static Story,
    /// The step number, 1-based.
    pub number: usize,
    /// The story's number of steps.
    pub count: usize,
    /// The step.
    pub step: &'static Step,
    /// The answer has been revealed.
    pub revealed: bool,
    /// The panel is folded to a slim strip ([`Msg::Minimise`]).
    pub minimised: bool,
}

impl StepView {
    /// "2/5", the folded panel's progress.
    pub fn short_progress(&self) -> String {
        format!("{}/{}", self.number, self.count)
    }

    /// "Step 3 of 5".
    pub fn progress(&self) -> String {
        format!("Step {} of {}", self.number, self.count)
    }

    /// Back is possible.
    pub fn can_back(&self) -> bool {
        self.number > 1
    }

    /// Next is possible.
    pub fn can_next(&self) -> bool {
        self.number < self.count
    }
}

/// The story panel's state.
#[derive(Debug, Clone, Default)]
pub struct StoryPanel {
    place: Place,
    /// Folded to a slim strip (only while a step is shown).
    minimised: bool,
}

/// The effects of carrying out `action`.
fn act(action: &Action, fx: &mut Vec<Effect>) {
    match *action {
        Action::Keep => {}
        Action::Live {
            set,
            from_rest,
            hold,
        } => {
            if let Some(on) = hold {
                fx.push(Effect::Hold(on));
            }
            fx.push(Effect::SetLive {
                controls: controls_of(set),
                from_rest,
            });
        }
        Action::Preset(id) => fx.push(Effect::RunPreset(id)),
        Action::Sweep { set, .. } => {
            if let Some(spec) = action.sweep_spec() {
                fx.push(Effect::SetLive {
                    controls: controls_of(set),
                    from_rest: true,
                });
                fx.push(Effect::RunSweep(spec));
            }
        }
        Action::Branch {
            set,
            param,
            from,
            to,
        } => {
            fx.push(Effect::SetLive {
                controls: controls_of(set),
                from_rest: true,
            });
            fx.push(Effect::RunBranch(
                crate::analysis::gear_branch::BranchSpec::new(param, from, to),
            ));
        }
    }
}

impl StoryPanel {
    /// What the panel shows.
    pub fn view(&self) -> View {
        match self.place {
            Place::Closed => View::Closed,
            Place::Menu => View::Menu,
            Place::Step {
                story,
                step,
                revealed,
            } => {
                let s = &STORIES.all()[story];
                View::Step(StepView {
                    story: s,
                    number: step + 1,
                    count: s.steps.len(),
                    step: &s.steps[step],
                    revealed,
                    minimised: self.minimised,
                })
            }
        }
    }

    /// The story and step for the URL (None unless a step is shown).
    pub fn link(&self) -> Option<StoryLink> {
        match self.place {
            Place::Step { story, step, .. } => Some(StoryLink {
                story: STORIES.all()[story].id,
                step: step + 1,
            }),
            _ => None,
        }
    }

    /// Whether the panel is open (the list or a step).
    pub fn is_open(&self) -> bool {
        self.place != Place::Closed
    }

    /// Go to step `step` (0-based, within range) of story `story`, doing its action.
    fn enter(&mut self, story: usize, step: usize, fx: &mut Vec<Effect>) {
        self.place = Place::Step {
            story,
            step,
            revealed: false,
        };
        let s = &STORIES.all()[story].steps[step];
        act(&s.action, fx);
        fx.push(Effect::Point(Some(s.point_at)));
        fx.push(Effect::Render);
        fx.push(Effect::WriteHash);
    }

    /// Apply a message; the effects are for the page to carry out, in order.
    pub fn update(&mut self, msg: Msg) -> Vec<Effect> {
        let mut fx = Vec::new();
        match msg {
            Msg::Menu => {
                if self.place == Place::Menu {
                    return self.update(Msg::Close);
                }
                let was_step = matches!(self.place, Place::Step { .. });
                self.place = Place::Menu;
                self.minimised = false;
                if was_step {
                    fx.push(Effect::Point(None));
                }
                fx.extend([Effect::Render, Effect::Focus]);
                if was_step {
                    fx.push(Effect::WriteHash);
                }
            }
            Msg::Open(id) => match STORIES.iter().position(|s| s.id == id) {
                Some(i) => {
                    self.minimised = false;
                    self.enter(i, 0, &mut fx);
                    fx.push(Effect::Focus);
                }
                None => fx.push(Effect::Notice(format!(
                    "unknown story “{}”",
                    super::controls::quoted(&id)
                ))),
            },
            Msg::Next | Msg::Back => {
                if let Place::Step { story, step, .. } = self.place {
                    let last = STORIES.all()[story].steps.len() - 1;
                    let to = if msg == Msg::Next {
                        (step < last).then_some(step + 1)
                    } else {
                        step.checked_sub(1)
                    };
                    if let Some(to) = to {
                        self.enter(story, to, &mut fx);
                    }
                }
            }
            Msg::Reveal => {
                if let Place::Step {
                    story,
                    step,
                    revealed: false,
                } = self.place
                {
                    if let Some(p) = &STORIES.all()[story].steps[step].predict {
                        self.place = Place::Step {
                            story,
                            step,
                            revealed: true,
                        };
                        act(&p.then, &mut fx);
                        fx.push(Effect::Render);
                    }
                }
            }
            Msg::Minimise => {
                if matches!(self.place, Place::Step { .. }) {
                    self.minimised = !self.minimised;
                    fx.extend([Effect::Render, Effect::Focus]);
                }
            }
            Msg::Close => {
                if self.place != Place::Closed {
                    let was_step = matches!(self.place, Place::Step { .. });
                    self.place = Place::Closed;
                    self.minimised = false;
                    fx.extend([Effect::Point(None), Effect::Render]);
                    if was_step {
                        fx.push(Effect::WriteHash);
                    }
                }
            }
            Msg::FromLink(link) => match link {
                Some(l) if Some(l) != self.link() => {
                    let found = STORIES.iter().position(|s| s.id == l.story);
                    if let Some(i) = found {
                        let step = l.step.clamp(1, STORIES.all()[i].steps.len()) - 1;
                        self.enter(i, step, &mut fx);
                        // A lecturer's link: → works at once.
                        fx.push(Effect::Focus);
                    }
                }
                Some(_) => {}
                None => {
                    if matches!(self.place, Place::Step { .. }) {
                        fx = self.update(Msg::Close);
                    }
                }
            },
        }
        fx
    }
}
