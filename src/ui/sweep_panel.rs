//! The sweep panel as a state machine: [`SweepPanel::update`] takes a [`Msg`] (a button, a
//! worker's answer, a drag on the diagram) and returns the [`Effect`]s the page carries out
//! (stop the workers, deal chunks, set the live panel, write the URL, redraw). What the panel
//! shows is a value computed from its state ([`SweepPanel::status`]); a transition never
//! touches the DOM, so every transition is tested natively.

use crate::analysis::events::Event;
use crate::analysis::sweep::{Direction, SweepParam, SweepSpec};
use crate::analysis::Window;
use crate::model::Controls;
use crate::protocol::{ChunkAnswer, StiffnessSource};

use super::controls::{fmt_value, plain, round_to_step};
use super::export::Chart;
use super::stiffness::with_header_line;
use super::sweep::{parse_directions, SweepRun};
use super::url_state::{Extras, SweepLink};

/// Where the panel is (`#sweep-status[data-state]`; never [`Phase::Error`]).
pub use super::pool::Phase;
use super::pool::{Dealer, PanelStatus};
pub use super::pool::{Send, GEN_SHIFT, MAX_CRASHES};

/// Least time between two redraws of the sweep charts while a sweep runs (ms). Redrawing a
/// growing diagram at every answer took a third of the main thread's time in the Fig. 4
/// continuation, and a worker's answer waiting behind a redraw leaves that worker idle; four
/// redraws a second still show the diagram grow.
pub const PROGRESS_REDRAW_MS: f64 = 250.0;

/// How long to wait before the next redraw of the sweep charts (ms; 0 = at the next frame):
/// while a sweep is running, until [`PROGRESS_REDRAW_MS`] after the last redraw; otherwise
/// (the first columns, the finished sweep, a zoom) at once.
pub fn redraw_delay_ms(running: bool, last_drawn_ms: Option<f64>, now_ms: f64) -> f64 {
    match last_drawn_ms {
        Some(t) if running => (t + PROGRESS_REDRAW_MS - now_ms).max(0.0),
        _ => 0.0,
    }
}

/// What happens to the panel. (A message is built once and consumed at once, so the size of
/// a chunk's answer costs nothing.)
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum Msg {
    /// Run `spec` over the fixed values `base` with `window` (a new sweep: the zoom history
    /// is cleared). `preset` is the paper figure it shows, if any.
    Run {
        /// What to sweep.
        spec: SweepSpec,
        /// The fixed values of the other controls.
        base: Controls,
        /// The integration window (None: the page's default).
        window: Option<Window>,
        /// The paper figure shown, if any.
        preset: Option<String>,
    },
    /// The form did not give a sweep: `field` (from, to, points, …) and why.
    FormError {
        /// The field's name.
        field: &'static str,
        /// Why it is wrong.
        message: String,
    },
    /// A response preset was applied to the live panel: a running sweep stops.
    ResponsePreset {
        /// The figure's id.
        preset: String,
    },
    /// The Cancel button.
    Cancel,
    /// A box dragged over the diagram: a new sweep over [lo, hi] (same number of points), the
    /// u range `y` if the box was tall enough.
    Zoom {
        /// Low end of the box (parameter value).
        lo: f64,
        /// High end of the box.
        hi: f64,
        /// The box's u range, if it was tall enough.
        y: Option<(f64, f64)>,
    },
    /// Back to the previous view.
    Back {
        /// To the first, un-zoomed view.
        reset: bool,
    },
    /// A worker answered chunk request `id`; `held` is the task index the pool had recorded
    /// for that worker and id.
    Chunk {
        /// The request id.
        id: u64,
        /// The task index the pool had for that worker and id.
        held: Option<usize>,
        /// The solved chunk.
        answer: ChunkAnswer,
    },
    /// A worker answered events request `id`.
    Events {
        /// The request id.
        id: u64,
        /// The task index the pool had for that worker and id.
        held: Option<usize>,
        /// The events of its stretch.
        events: Vec<Event>,
    },
    /// A worker refused request `id` (`held`: the pool had it outstanding).
    Failed {
        /// The request id.
        id: u64,
        /// The pool had it outstanding.
        held: bool,
        /// Why.
        message: String,
    },
    /// A worker crashed; `requeue` is the chunk it held.
    Crashed {
        /// The chunk the worker held, if any.
        requeue: Option<usize>,
        /// What the worker reported.
        message: String,
    },
    /// The mesh stiffness changed: a running sweep's columns would mix two stiffnesses.
    StiffnessChanged,
    /// The input power changed: a running sweep's columns would mix two loads.
    LoadChanged,
    /// A click on the diagram.
    Pick {
        /// The parameter value under the pointer.
        value: f64,
    },
}

/// What the page must do after a transition.
#[derive(Debug, Clone, PartialEq)]
pub enum Effect {
    /// Terminate the busy workers (fresh ones start).
    StopWorkers,
    /// Deal chunks to the idle workers ([`SweepPanel::deal`]).
    Deal,
    /// A sweep started: restart the clock of its timings.
    Started,
    /// Show this spec in the form.
    FillForm(SweepSpec),
    /// Set the live panel to these controls and solve them from rest.
    SetLive(Controls),
    /// Record the state in the URL.
    WriteHash,
    /// Redraw the diagram and the LLE chart (on the next frame).
    Redraw,
}

/// The task index of a request id (chunks below the plan's length, events above).
pub fn task_index(id: u64) -> usize {
    (id & (super::sweep::TRUE_START_BIT - 1)) as usize
}

impl Msg {
    /// The message of a worker's answer to a sweep request (`held`: the task index the pool
    /// had for it), if it is one.
    pub fn of_response(response: crate::protocol::Response, held: Option<usize>) -> Option<Msg> {
        use crate::protocol::Response;
        match response {
            Response::SweepChunk { id, answer } => Some(Msg::Chunk { id, held, answer }),
            Response::SweepEvents { id, events } => Some(Msg::Events { id, held, events }),
            _ => None,
        }
    }
}

/// What the panel shows, computed from the state (the page writes what changed).
#[derive(Debug, Clone, PartialEq)]
pub struct Status {
    /// What the map panel shows alike (Reset is enabled with Back; `invalid`: the form
    /// field, `from`, `to` or `points`).
    pub panel: PanelStatus,
    /// `data-columns` (None before the first sweep).
    pub columns: Option<usize>,
    /// The progress bar, 0 to 100 (None before the first sweep).
    pub percent: Option<f64>,
    /// The parameter value of the column set on the live panel (a marker on the diagram).
    pub selected: Option<f64>,
}

/// One view of the zoom history: the run, its u range and its time to finish.
#[derive(Debug, Clone)]
struct View {
    run: SweepRun,
    y: Option<(f64, f64)>,
    elapsed_ms: Option<f64>,
}

/// The sweep panel's state.
#[derive(Debug, Clone, Default)]
pub struct SweepPanel {
    run: Option<SweepRun>,
    dealer: Dealer,
    /// The integration window of sweeps (the link may set it; Fig. 4: 300 + 100 periods).
    window: Option<Window>,
    view_y: Option<(f64, f64)>,
    /// Earlier views, for Back; the first is the un-zoomed one.
    back: Vec<View>,
    selected: Option<f64>,
    preset: Option<String>,
    /// When the current sweep started and, once done, how long it took (ms).
    started_ms: f64,
    elapsed_ms: Option<f64>,
    message: String,
    invalid: Option<&'static str>,
    picked: String,
}

impl SweepPanel {
    /// The current run (the columns on the diagram), if any.
    pub fn run(&self) -> Option<&SweepRun> {
        self.run.as_ref()
    }

    /// Where the panel is.
    pub fn phase(&self) -> Phase {
        self.dealer.phase()
    }

    /// The paper figure shown, if any.
    pub fn preset(&self) -> Option<&str> {
        self.preset.as_deref()
    }

    /// The window sweeps use (the link's, or the page's default).
    pub fn window(&self) -> Window {
        self.window.unwrap_or_default()
    }

    /// The window set by the link or a preset (None: the page's default).
    pub fn window_setting(&self) -> Option<Window> {
        self.window
    }

    /// When the current sweep started (the `now_ms` of its `Run`, `Zoom` or `Back`).
    pub fn started_ms(&self) -> f64 {
        self.started_ms
    }

    /// The u range of the view (None: fit to the data).
    pub fn view_y(&self) -> Option<(f64, f64)> {
        self.view_y
    }

    /// The parameter value set on the live panel from the diagram.
    pub fn selected(&self) -> Option<f64> {
        self.selected
    }

    /// The sweep and preset as the URL records them (the un-zoomed sweep).
    pub fn extras(&self) -> Extras {
        let w = self.window();
        Extras {
            sweep: self.run.as_ref().map(|r| SweepLink {
                spec: self.back.first().map(|v| &v.run).unwrap_or(r).spec.clone(),
                transient: w.transient_periods,
                periods: w.sampled_periods,
            }),
            preset: self.preset.clone(),
        }
    }

    /// Apply a message at time `now_ms`; the effects are for the page to carry out, in order.
    pub fn update(&mut self, msg: Msg, now_ms: f64) -> Vec<Effect> {
        let mut fx = Vec::new();
        match msg {
            Msg::Run {
                spec,
                base,
                window,
                preset,
            } => {
                self.window = window;
                self.preset = preset;
                self.back.clear();
                self.view_y = None;
                self.start(spec, base, now_ms, &mut fx);
                fx.push(Effect::WriteHash);
            }
            Msg::FormError { field, message } => {
                self.message = format!("{field}: {message}");
                self.invalid = Some(field);
            }
            Msg::ResponsePreset { preset } => {
                // The caption names the diagram: while a sweep is on it (running or done) a
                // response preset sets only the live panel, and the sweep and its caption stay.
                if self.run.is_none() {
                    self.window = None;
                    self.preset = Some(preset);
                }
                fx.push(Effect::WriteHash);
            }
            Msg::Cancel => {
                if self.dealer.running() {
                    self.stop(&mut fx);
                }
            }
            Msg::Zoom { lo, hi, y } => self.zoom(lo, hi, y, now_ms, &mut fx),
            Msg::Back { reset } => self.back(reset, now_ms, &mut fx),
            Msg::Chunk { id, held, answer } => {
                if self.dealer.current(id) {
                    let index = held.unwrap_or(task_index(id));
                    if let Some(run) = self.run.as_mut() {
                        run.accept(index, id, answer);
                    }
                    self.finish_if_complete(now_ms);
                    fx.push(Effect::Redraw);
                }
                fx.push(Effect::Deal);
            }
            Msg::Events { id, held, events } => {
                if self.dealer.current(id) {
                    let index = held.unwrap_or(task_index(id));
                    if let Some(run) = self.run.as_mut() {
                        run.accept_events(index, events);
                    }
                    self.finish_if_complete(now_ms);
                    fx.push(Effect::Redraw);
                }
                fx.push(Effect::Deal);
            }
            Msg::Failed { id, held, message } => {
                if held && self.dealer.current(id) {
                    self.stop(&mut fx);
                    self.message = format!("the sweep stopped: {message}");
                }
            }
            Msg::Crashed { requeue, message } => {
                let stops = self.dealer.crashed();
                if let (Some(index), Some(run)) = (requeue, self.run.as_mut()) {
                    run.requeue(index);
                }
                if stops {
                    self.stop(&mut fx);
                    self.message =
                        format!("a sweep worker crashed repeatedly ({message}); sweep stopped");
                }
            }
            changed @ (Msg::StiffnessChanged | Msg::LoadChanged) => {
                if self.dealer.running() {
                    self.stop(&mut fx);
                    let what = if changed == Msg::LoadChanged {
                        "input power"
                    } else {
                        "mesh stiffness"
                    };
                    self.message = format!("the {what} changed: sweep cancelled; run it again");
                }
            }
            Msg::Pick { value } => self.pick(value, &mut fx),
        }
        fx
    }

    fn finish_if_complete(&mut self, now_ms: f64) {
        if self.run.as_ref().is_some_and(SweepRun::is_complete) {
            self.dealer.set_phase(Phase::Done);
            self.elapsed_ms = Some(now_ms - self.started_ms);
        }
    }

    /// The requests to post to the `idle` workers (none unless running): chunks and, for each
    /// finished direction, its events (see [`SweepRun::next_task`]).
    pub fn deal(&mut self, idle: &[usize]) -> Vec<Send> {
        let Some(run) = self.run.as_mut() else {
            return Vec::new();
        };
        self.dealer.deal(idle, |g| run.next_task(g.base()))
    }

    /// Start a sweep of `spec` over `base` (the zoom history is kept: the caller clears it).
    fn start(&mut self, spec: SweepSpec, base: Controls, now_ms: f64, fx: &mut Vec<Effect>) {
        if self.dealer.start() {
            fx.push(Effect::StopWorkers);
        }
        self.message.clear();
        self.invalid = None;
        self.selected = None;
        self.picked.clear();
        self.started_ms = now_ms;
        self.elapsed_ms = None;
        self.run = Some(SweepRun::new(spec, base, self.window()));
        fx.extend([Effect::Started, Effect::Deal, Effect::Redraw]);
    }

    /// Stop the workers: the answers still out belong to an old generation.
    fn stop(&mut self, fx: &mut Vec<Effect>) {
        fx.push(Effect::StopWorkers);
        self.dealer.stop(Phase::Cancelled);
    }

    fn zoom(&mut self, lo: f64, hi: f64, y: Option<(f64, f64)>, now: f64, fx: &mut Vec<Effect>) {
        let Some(run) = self.run.clone() else {
            return;
        };
        // The box's edges as a person would type them, relative to the zoomed sweep's step.
        let step = self.x_range().map(|(_, s)| s).unwrap_or(0.0);
        let (lo, hi) = (round_to_step(lo, step), round_to_step(hi, step));
        if hi - lo <= 1e-9 * (1.0 + hi.abs()) {
            return;
        }
        let spec = SweepSpec {
            from: lo,
            to: hi,
            ..run.spec.clone()
        };
        if let Err(e) = spec.validate(&run.base) {
            self.message = format!("zoom: {}", e.message);
            return;
        }
        if self.dealer.running() {
            self.stop(fx);
        }
        self.back.push(View {
            run,
            y: self.view_y,
            elapsed_ms: self.elapsed_ms,
        });
        self.view_y = y;
        fx.push(Effect::FillForm(spec.clone()));
        // The zoomed sweep keeps the first run's fixed values (not the live panel's).
        let base = self.back[0].run.base;
        self.start(spec, base, now, fx);
        fx.push(Effect::WriteHash);
    }

    fn back(&mut self, reset: bool, now: f64, fx: &mut Vec<Effect>) {
        let entry = if reset {
            let first = self.back.drain(..).next();
            first
        } else {
            self.back.pop()
        };
        let Some(view) = entry else { return };
        if self.dealer.running() {
            self.stop(fx);
        }
        fx.push(Effect::FillForm(view.run.spec.clone()));
        self.view_y = view.y;
        self.selected = None;
        if view.run.is_complete() {
            self.dealer.set_phase(Phase::Done);
            self.elapsed_ms = view.elapsed_ms;
            self.run = Some(view.run);
            fx.push(Effect::Redraw);
        } else {
            // An unfinished view is computed again (its workers were stopped).
            let (spec, base) = (view.run.spec.clone(), view.run.base);
            self.run = Some(view.run);
            self.start(spec, base, now, fx);
        }
        fx.push(Effect::WriteHash);
    }

    fn pick(&mut self, v: f64, fx: &mut Vec<Effect>) {
        let Some(run) = self.run.as_ref() else {
            return;
        };
        let prefer = run.spec.directions[0];
        let Some(col) = run.nearest(v, prefer) else {
            return;
        };
        // What a person can type, relative to the sweep's step (not 1.833166548).
        let step = self.x_range().map(|(_, s)| s).unwrap_or(0.0);
        let value = round_to_step(col.value, step);
        let controls = run.spec.param.apply(&run.base, value);
        self.picked = format!(
            "live panel set to {} = {} ({}, {} sweep) ↑",
            plain(run.spec.param.symbol()),
            fmt_value(value),
            col.motion.label(),
            col.direction.name()
        );
        self.selected = Some(value);
        fx.extend([Effect::SetLive(controls), Effect::WriteHash, Effect::Redraw]);
    }

    /// What the panel shows at `now_ms` with `workers` sweep workers.
    pub fn status(&self, now_ms: f64, workers: usize) -> Status {
        let elapsed = now_ms - self.started_ms;
        let text = match (&self.run, self.dealer.phase()) {
            (None, _) | (_, Phase::Idle) => "no sweep yet: pick a figure or press Run".into(),
            (Some(run), Phase::Running) if run.columns_complete() => format!(
                "finding bifurcations: {} columns in · {workers} workers · {:.1} s",
                run.total_columns,
                elapsed / 1000.0
            ),
            (Some(run), Phase::Running) => {
                let left = if run.columns_done > 0 {
                    let rate = elapsed / run.columns_done as f64;
                    format!(
                        ", about {:.0} s left",
                        (rate * (run.total_columns - run.columns_done) as f64 / 1000.0).ceil()
                    )
                } else {
                    String::new()
                };
                format!(
                    "running: {} / {} columns · {workers} workers · {:.1} s{left}",
                    run.columns_done,
                    run.total_columns,
                    elapsed / 1000.0
                )
            }
            (Some(run), Phase::Done) => format!(
                "done: {} columns, {} samples, {} events in {:.1} s ({workers} workers)",
                run.total_columns,
                run.samples(),
                run.events().len(),
                self.elapsed_ms.unwrap_or(0.0) / 1000.0
            ),
            // (a sweep is never in Error)
            (Some(run), Phase::Cancelled | Phase::Error) => format!(
                "cancelled at {} / {} columns",
                run.columns_done, run.total_columns
            ),
        };
        Status {
            panel: PanelStatus {
                state: self.dealer.phase().name(),
                text,
                elapsed_ms: self
                    .elapsed_ms
                    .filter(|_| self.dealer.phase() == Phase::Done),
                can_cancel: self.dealer.running(),
                zoom_depth: self.back.len(),
                message: self.message.clone(),
                invalid: self.invalid,
                picked: self.picked.clone(),
            },
            columns: self.run.as_ref().map(|r| r.columns_done),
            percent: self.run.as_ref().map(|r| r.percent()),
            selected: self.selected,
        }
    }

    /// The x range of the diagram (padded when the sweep is one point) and the grid spacing.
    pub fn x_range(&self) -> Option<((f64, f64), f64)> {
        let spec = &self.run.as_ref()?.spec;
        let (mut a, mut b) = (spec.from, spec.to);
        if b <= a {
            let pad = 0.005 * a.abs().max(1.0);
            a -= pad;
            b += pad;
        }
        Some((
            (a, b),
            (spec.to - spec.from) / (spec.points.max(2) - 1) as f64,
        ))
    }

    /// The stem of export file names: the figure's, else the swept parameter's.
    pub fn file_stem(&self) -> String {
        match (&self.preset, self.run.as_ref()) {
            (Some(p), _) => format!("hcrg-{p}"),
            (None, Some(r)) => format!("hcrg-{}-sweep", r.spec.param.name()),
            _ => "hcrg".to_string(),
        }
    }

    /// The CSV behind a sweep chart: the CLI's `--csv` (bifurcation) or summary (LLE) file,
    /// with one `# stiffness = …` line in its header.
    pub fn csv(&self, chart: Chart, stiffness: &StiffnessSource) -> Result<String, String> {
        let run = self.run.as_ref().ok_or("no sweep to export yet")?;
        let text = match chart {
            Chart::Bifurcation => run.bifurcation_csv(),
            Chart::Lle => run.summary_csv(),
            other => return Err(format!("{} is not a sweep chart", other.name())),
        };
        Ok(with_header_line(&text, stiffness))
    }
}

/// The form's default range of a swept parameter (the slider's range; ζ_m the paper's).
pub fn default_range(p: SweepParam) -> (f64, f64) {
    let s = super::controls::spec(p.controls()[0]);
    match p {
        // The paper's damping sweeps (Fig. 9) span 0.03 to 0.17.
        SweepParam::Zeta => (0.03, 0.17),
        _ => (s.min, s.max),
    }
}

/// The sweep form's texts.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Form {
    /// `#sweep-param`.
    pub param: String,
    /// `#sweep-from`.
    pub from: String,
    /// `#sweep-to`.
    pub to: String,
    /// `#sweep-points`.
    pub points: String,
    /// `#sweep-dir`.
    pub dir: String,
    /// `#sweep-reset` checked: every value starts from rest, as the paper (`SweepSpec::reset`).
    pub reset: bool,
}

impl Form {
    /// The form showing `spec`.
    pub fn of(spec: &SweepSpec) -> Self {
        Self {
            param: spec.param.name().to_string(),
            from: fmt_value(spec.from),
            to: fmt_value(spec.to),
            points: spec.points.to_string(),
            dir: super::sweep::directions_name(&spec.directions).to_string(),
            reset: spec.reset,
        }
    }

    /// The sweep the form asks for over `base`, or the field that is wrong and why.
    pub fn spec(&self, base: &Controls) -> Result<SweepSpec, (&'static str, String)> {
        let param = SweepParam::parse_control(&self.param)
            .ok_or(("param", "choose a parameter".to_string()))?;
        let num = |id: &'static str, t: &str| -> Result<f64, (&'static str, String)> {
            t.trim()
                .replace(',', ".")
                .parse::<f64>()
                .map_err(|_| (id, format!("“{}” is not a number", t.trim())))
        };
        let from = num("from", &self.from)?;
        let to = num("to", &self.to)?;
        let points = num("points", &self.points)?;
        let directions = parse_directions(&self.dir).unwrap_or_else(|| vec![Direction::Up]);
        super::sweep::page_spec(param, (from, to), points, directions, self.reset, base)
            .map_err(|e| (e.field, e.message))
    }
}

/// "fig14a" → 14 (presets are grouped by figure).
pub fn figure_number(id: &str) -> u32 {
    id.trim_start_matches("fig")
        .chars()
        .take_while(|c| c.is_ascii_digit())
        .collect::<String>()
        .parse()
        .unwrap_or(0)
}
