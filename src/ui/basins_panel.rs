//! The basins panel ("Basins of attraction"): which attractor each start (u0, u0′) of a box
//! reaches, with the bearings at rest at τ = 0, at the live controls — what `hcrg basins`
//! writes, through the same library calls (`analysis::basins`), so the page's labels,
//! numbering and CSV equal the CLI's bit for bit — and the basin fractions against Ω
//! (`hcrg basins --param omega --fractions`).
//!
//! The plane's rows are dealt to a pool of workers, every [`COARSE_STRIDE`]-th row first (the
//! rows between are drawn from their nearest row in until their own arrive), then the rest.
//! Answers of a cancelled or replaced run are dropped (ids carry the run's generation).
//! Cancel stops the busy workers. A picked start sets the live panel running from that state.

use crate::analysis::basins::{
    self, match_across, number_attractors, start_state, Attractor, BasinField, FractionSpec,
    Numbered, Plane, PlaneResult, RowAttractor, Saddle, ValueFractions,
};
use crate::analysis::map::Shard;
use crate::analysis::Window;
use crate::basins_csv::{self, BasinSettings};
use crate::model::units::PhysicalScales;
use crate::model::{Controls, GearPairParams, State};
use crate::protocol::{BasinAnswer, FractionValue, Request};
use crate::ui::pool::{Dealer, Generation, Phase, Send, MAX_CRASHES};

mod form;
pub use form::*;

/// Rows dealt first: every `COARSE_STRIDE`-th row (a quarter of the plane), so the whole box
/// shows early.
pub const COARSE_STRIDE: usize = 4;

/// Rows are grouped into one request up to this many starts.
pub const TASK_STARTS: usize = 256;

/// Colours of the basins by attractor number (1-based, cycled), as `hcrg basins --png` draws
/// them.
pub const PALETTE: [&str; 8] = [
    "#4e79a7", "#f28e2b", "#59a14f", "#e15759", "#b07aa1", "#76b7b2", "#edc948", "#9c755f",
];

/// The colour of attractor `n` (1-based; cycled).
pub fn colour(n: usize) -> &'static str {
    PALETTE[(n.max(1) - 1) % PALETTE.len()]
}

/// The colour of attractor `n` as RGB bytes.
pub fn rgb(n: usize) -> [u8; 3] {
    let hex = colour(n).trim_start_matches('#');
    let byte = |i: usize| u8::from_str_radix(hex.get(i..i + 2).unwrap_or("00"), 16).unwrap_or(0);
    [byte(0), byte(2), byte(4)]
}

/// The plane of the current (or last) run and what has come in.
#[derive(Debug, Clone, PartialEq)]
pub struct BasinRun {
    /// The box of starts.
    pub plane: Plane,
    /// The controls.
    pub base: Controls,
    /// Integration window.
    pub window: Window,
    /// The pair solved (for the CSV's settings).
    pub params: GearPairParams,
    /// Each row's starts once in.
    rows: Vec<Option<Vec<RowAttractor>>>,
    /// The catalogue, saddle and seed count of the first answer.
    catalogue: Option<(Vec<Attractor>, Option<Saddle>, usize)>,
    /// Row groups, coarse first.
    tasks: Vec<Vec<usize>>,
    /// Tasks still to deal (in order).
    pending: Vec<usize>,
    started_ms: f64,
    coarse_ms: Option<f64>,
    elapsed_ms: Option<f64>,
}

/// The row groups of a plane of `nu` × `ndu` starts: every [`COARSE_STRIDE`]-th row first,
/// then the others, each group at most [`TASK_STARTS`] starts (at least one row).
pub fn tasks(nu: usize, ndu: usize) -> Vec<Vec<usize>> {
    let per = (TASK_STARTS / nu.max(1)).max(1);
    let coarse: Vec<usize> = (0..ndu).step_by(COARSE_STRIDE).collect();
    let fine: Vec<usize> = (0..ndu).filter(|r| r % COARSE_STRIDE != 0).collect();
    coarse
        .chunks(per)
        .chain(fine.chunks(per))
        .map(<[usize]>::to_vec)
        .collect()
}

impl BasinRun {
    fn new(plane: Plane, base: Controls, window: Window, params: GearPairParams, now: f64) -> Self {
        let tasks = tasks(plane.u.count, plane.du.count);
        Self {
            rows: vec![None; plane.du.count],
            pending: (0..tasks.len()).rev().collect(),
            tasks,
            plane,
            base,
            window,
            params,
            catalogue: None,
            started_ms: now,
            coarse_ms: None,
            elapsed_ms: None,
        }
    }

    /// Starts labelled so far.
    pub fn pixels_done(&self) -> usize {
        self.rows.iter().flatten().map(Vec::len).sum()
    }

    /// Whether every row is in.
    pub fn is_complete(&self) -> bool {
        self.rows.iter().all(Option::is_some)
    }

    /// Whether every coarse row is in.
    pub fn coarse_complete(&self) -> bool {
        self.rows.iter().step_by(COARSE_STRIDE).all(Option::is_some)
    }

    /// The catalogue (with kicks) once the first rows are in.
    pub fn catalogue(&self) -> &[Attractor] {
        self.catalogue.as_ref().map_or(&[], |c| &c.0)
    }

    /// The saddle orbit, when found.
    pub fn saddle(&self) -> Option<&Saddle> {
        self.catalogue.as_ref().and_then(|c| c.1.as_ref())
    }

    /// (elapsed, coarse) times of the run, ms.
    pub fn timings(&self) -> (Option<f64>, Option<f64>) {
        (self.elapsed_ms, self.coarse_ms)
    }

    fn listed(&self) -> Vec<RowAttractor> {
        (0..self.catalogue().len())
            .map(|i| RowAttractor::of(&basins::Outcome::Known(i), self.catalogue()))
            .collect()
    }

    /// The attractor numbers of the rows in (in row order, as `hcrg basins` numbers them) and
    /// the numbered attractors with their counts.
    pub fn numbered(&self) -> (Vec<(usize, Vec<usize>)>, Vec<Numbered>) {
        let rows: Vec<(usize, &Vec<RowAttractor>)> = self
            .rows
            .iter()
            .enumerate()
            .filter_map(|(r, s)| s.as_ref().map(|s| (r, s)))
            .collect();
        let all: Vec<RowAttractor> = rows.iter().flat_map(|(_, s)| s.iter().copied()).collect();
        let (numbers, list) = number_attractors(&self.listed(), &all);
        let nu = self.plane.u.count;
        let per_row = rows
            .iter()
            .zip(numbers.chunks(nu.max(1)))
            .map(|((r, _), n)| (*r, n.to_vec()))
            .collect();
        (per_row, list)
    }

    /// Each pixel's attractor number, rows of u0′ from the first (bottom) up, each in ascending
    /// u0: a row not in yet shows its nearest row in (0: nothing near yet). Also returns the
    /// pixels that are their own.
    pub fn image(&self) -> (Vec<usize>, usize) {
        let (nu, ndu) = (self.plane.u.count, self.plane.du.count);
        let (rows, _) = self.numbered();
        let mut out = vec![0; nu * ndu];
        let mut own = 0;
        for r in 0..ndu {
            let near = rows
                .iter()
                .filter(|(k, _)| k.abs_diff(r) < COARSE_STRIDE)
                .min_by_key(|(k, _)| (k.abs_diff(r), *k));
            if let Some((k, n)) = near {
                out[r * nu..(r + 1) * nu].copy_from_slice(n);
                own += usize::from(*k == r) * nu;
            }
        }
        (out, own)
    }

    /// The whole plane as `hcrg basins` returns it, once every row is in.
    pub fn result(&self) -> Option<PlaneResult> {
        let (catalogue, saddle, seeds) = self.catalogue.clone()?;
        let mut starts = Vec::with_capacity(self.plane.u.count * self.plane.du.count);
        for r in &self.rows {
            starts.extend(r.as_ref()?.iter().copied());
        }
        Some(PlaneResult {
            catalogue,
            seeds,
            saddle,
            rows: (0..self.plane.du.count).collect(),
            starts,
        })
    }

    /// The start (u0, u0′) of pixel (col, row).
    pub fn start_of(&self, col: usize, row: usize) -> Option<(f64, f64)> {
        let u = *self.plane.u.values().get(col)?;
        let du = *self.plane.du.values().get(row)?;
        Some((u, du))
    }
}

/// A finished fractions run.
#[derive(Debug, Clone, PartialEq)]
pub struct FractionsShown {
    /// What was asked.
    pub spec: FractionSpec,
    /// The fixed controls.
    pub base: Controls,
    /// The pair solved.
    pub params: GearPairParams,
    /// Integration window.
    pub window: Window,
    /// Each value's fractions.
    pub values: Vec<ValueFractions>,
    /// The attractors' numbers matched across values ([`match_across`]).
    pub ids: Vec<Vec<usize>>,
    /// How long it took, ms.
    pub elapsed_ms: f64,
}

/// One attractor's fraction against the parameter on the fractions chart.
#[derive(Debug, Clone, PartialEq)]
pub struct FractionLine {
    /// Its number (matched across values).
    pub id: usize,
    /// Its motion at its first value (`period-1`).
    pub motion: String,
    /// (value, fraction) at every value (0 where it is not met).
    pub points: Vec<(f64, f64)>,
}

impl FractionsShown {
    /// One line per matched attractor.
    pub fn lines(&self) -> Vec<FractionLine> {
        let mut out: Vec<FractionLine> = Vec::new();
        for (v, ids) in self.values.iter().zip(&self.ids) {
            for (n, id) in v.attractors.iter().zip(ids) {
                if !out.iter().any(|l| l.id == *id) {
                    out.push(FractionLine {
                        id: *id,
                        motion: n.attractor.motion.label(),
                        points: Vec::new(),
                    });
                }
            }
        }
        out.sort_by_key(|l| l.id);
        for l in &mut out {
            l.points = self
                .values
                .iter()
                .zip(&self.ids)
                .map(|(v, ids)| {
                    let count: usize = v
                        .attractors
                        .iter()
                        .zip(ids)
                        .filter(|(_, id)| **id == l.id)
                        .map(|(n, _)| n.count)
                        .sum();
                    (v.value, count as f64 / v.samples.max(1) as f64)
                })
                .collect();
        }
        out
    }

    /// Where the rest start changes basin: (before, after, from attractor, to attractor).
    pub fn rest_changes(&self) -> Vec<(f64, f64, usize, usize)> {
        basins_csv::rest_changes(&self.values, &self.ids)
    }

    /// The CSV `hcrg basins --param omega --fractions` writes for the same run.
    pub fn csv(&self) -> String {
        basins_csv::write_fractions(
            &self.params,
            &self.base,
            &self.window,
            &self.spec,
            &self.values,
            &self.ids,
        )
    }
}

/// A message to the panel.
#[derive(Debug, Clone, PartialEq)]
pub enum Msg {
    /// Run: the plane over the live controls `base`, the pair `params`, the window `window`.
    Run {
        /// The box of starts.
        plane: Plane,
        /// The live controls.
        base: Controls,
        /// Integration window.
        window: Window,
        /// The pair in use.
        params: GearPairParams,
    },
    /// A form input is not valid: the input and why.
    FormError {
        /// The input at fault.
        field: BasinField,
        /// Why.
        message: String,
    },
    /// The Cancel button: the plane's and the fractions' workers stop.
    Cancel,
    /// Rows of request `id` came in (`held`: the task the pool had for it).
    Rows {
        /// The request.
        id: u64,
        /// The task index the pool held.
        held: Option<usize>,
        /// The rows.
        answer: BasinAnswer,
    },
    /// A worker refused request `id`.
    Failed {
        /// The request.
        id: u64,
        /// The input at fault, if one.
        field: Option<BasinField>,
        /// One line.
        message: String,
    },
    /// A pool worker crashed (it was restarted); `requeue` is the task it held.
    Crashed {
        /// The task to deal again.
        requeue: Option<usize>,
        /// What it reported.
        message: String,
    },
    /// The start of pixel (col, row) was clicked.
    Pick {
        /// Column (u0 index).
        col: usize,
        /// Row (u0′ index).
        row: usize,
    },
    /// The pair changed (stiffness or load): a plane being computed is stopped.
    PairChanged,
    /// Run the fractions along Ω.
    Fractions {
        /// The run.
        spec: FractionSpec,
        /// The live controls.
        base: Controls,
        /// Integration window.
        window: Window,
        /// The pair in use.
        params: GearPairParams,
    },
    /// The fractions of request `id`.
    FractionsAnswer {
        /// The request.
        id: u64,
        /// The values.
        values: Vec<FractionValue>,
    },
    /// The fractions worker refused request `id`.
    FractionsFailed {
        /// The request.
        id: u64,
        /// The input at fault, if one.
        field: Option<BasinField>,
        /// One line.
        message: String,
    },
    /// The fractions worker crashed (it was restarted).
    FractionsCrashed {
        /// What it reported.
        message: String,
    },
}

/// What the page does for the panel. (Effects are built and carried out one at a time, so
/// the size difference between variants costs nothing.)
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum Effect {
    /// Stop the pool's busy workers (fresh ones start).
    StopWorkers,
    /// Deal requests to the idle workers ([`BasinsPanel::deal`]).
    Deal,
    /// Post this request to the fractions worker.
    PostFractions(Request),
    /// Stop the fractions worker (a fresh one starts).
    StopFractionsWorker,
    /// Start the live panel at these controls from this state (τ = 0).
    LiveStart {
        /// The run's controls.
        controls: Controls,
        /// The picked start.
        state: State,
    },
    /// Record the panel in the link.
    WriteHash,
    /// Redraw the plane and its legend.
    Redraw,
    /// Redraw the fractions chart.
    RedrawFractions,
}

/// The panel's state.
#[derive(Debug, Clone, Default)]
pub struct BasinsPanel {
    dealer: Dealer,
    run: Option<BasinRun>,
    message: String,
    invalid: Option<BasinField>,
    picked: Option<(usize, usize)>,
    fractions: Option<FractionsShown>,
    fractions_in_flight: Option<(u64, FractionSpec, Controls, Window, GearPairParams, f64)>,
    fractions_cancelled: bool,
    fractions_message: String,
    next_fractions_id: u64,
}

/// What the panel's view writes.
#[derive(Debug, Clone, PartialEq)]
pub struct Status {
    /// `#basins-status[data-state]`.
    pub state: &'static str,
    /// The status line.
    pub text: String,
    /// Starts labelled (`data-pixels`).
    pub pixels: usize,
    /// Whether Cancel is enabled.
    pub can_cancel: bool,
    /// Whether the plane can be exported (every row in).
    pub can_export: bool,
    /// The message beside the form ("" when none).
    pub message: String,
    /// The input at fault.
    pub invalid: Option<BasinField>,
    /// The note about the picked start.
    pub picked: String,
    /// `#basins-fr-status[data-state]`.
    pub fractions_state: &'static str,
    /// The fractions' status line.
    pub fractions_text: String,
}

/// One legend entry (`li[data-attractor][data-fraction]`).
#[derive(Debug, Clone, PartialEq)]
pub struct LegendItem {
    /// The attractor's number.
    pub number: usize,
    /// Its share of the starts labelled.
    pub fraction: f64,
    /// What it is, its share and how safe it is.
    pub text: String,
}

fn pct(f: f64) -> String {
    format!("{:.1} %", 100.0 * f)
}

fn u_range(a: &RowAttractor) -> String {
    if a.u_min.is_finite() && a.u_max.is_finite() {
        format!("u from {:.3} to {:.3}", a.u_min, a.u_max)
    } else {
        "no bounded u".to_string()
    }
}

impl BasinsPanel {
    /// The current (or last) plane.
    pub fn run(&self) -> Option<&BasinRun> {
        self.run.as_ref()
    }

    /// The shown fractions.
    pub fn fractions(&self) -> Option<&FractionsShown> {
        self.fractions.as_ref()
    }

    /// Where the plane's run is.
    pub fn phase(&self) -> Phase {
        self.dealer.phase()
    }

    /// Whether a plane or a fractions run is being computed.
    pub fn busy(&self) -> bool {
        self.dealer.running() || self.fractions_in_flight.is_some()
    }

    /// The picked pixel.
    pub fn picked(&self) -> Option<(usize, usize)> {
        self.picked
    }

    /// Handle one message at time `now_ms`.
    pub fn update(&mut self, msg: Msg, now_ms: f64) -> Vec<Effect> {
        let mut fx = Vec::new();
        match msg {
            Msg::Run {
                plane,
                base,
                window,
                params,
            } => {
                if self.dealer.start() {
                    fx.push(Effect::StopWorkers);
                }
                self.message.clear();
                self.invalid = None;
                self.picked = None;
                self.run = Some(BasinRun::new(plane, base, window, params, now_ms));
                fx.extend([Effect::Deal, Effect::Redraw, Effect::WriteHash]);
            }
            Msg::FormError { field, message } => {
                self.message = format!("{}: {message}", field_label(field));
                self.invalid = Some(field);
            }
            Msg::Cancel => {
                if self.dealer.running() {
                    self.dealer.stop(Phase::Cancelled);
                    fx.push(Effect::StopWorkers);
                }
                if self.fractions_in_flight.take().is_some() {
                    self.fractions_cancelled = true;
                    fx.push(Effect::StopFractionsWorker);
                }
            }
            Msg::Rows { id, held, answer } => self.rows(id, held, answer, now_ms, &mut fx),
            Msg::Failed { id, field, message } => {
                if self.dealer.current(id) {
                    self.dealer.stop(Phase::Cancelled);
                    self.message = refusal(field, &message);
                    self.invalid = field;
                    fx.push(Effect::StopWorkers);
                }
            }
            Msg::Crashed { requeue, message } => {
                if self.dealer.crashed() {
                    self.dealer.stop(Phase::Cancelled);
                    self.message = format!(
                        "the workers crashed more than {MAX_CRASHES} times ({message}); \
                         run it again"
                    );
                    fx.push(Effect::StopWorkers);
                } else if let (Some(i), Some(run)) = (requeue, self.run.as_mut()) {
                    if self.dealer.running() && run.rows.iter().any(Option::is_none) {
                        run.pending.push(i);
                        fx.push(Effect::Deal);
                    }
                }
            }
            Msg::Pick { col, row } => {
                if let Some(run) = &self.run {
                    if let Some((u, du)) = run.start_of(col, row) {
                        self.picked = Some((col, row));
                        fx.push(Effect::LiveStart {
                            controls: run.base,
                            state: start_state(u, du),
                        });
                        fx.push(Effect::Redraw);
                    }
                }
            }
            Msg::PairChanged => {
                if self.dealer.running() {
                    self.dealer.stop(Phase::Cancelled);
                    self.message =
                        "the gear pair changed: this plane was another pair's; run it again".into();
                    fx.push(Effect::StopWorkers);
                }
                if self.fractions_in_flight.take().is_some() {
                    self.fractions_message =
                        "the gear pair changed: run the fractions again".into();
                    fx.push(Effect::StopFractionsWorker);
                }
            }
            Msg::Fractions {
                spec,
                base,
                window,
                params,
            } => {
                if self.fractions_in_flight.is_some() {
                    fx.push(Effect::StopFractionsWorker);
                }
                self.next_fractions_id += 1;
                let id = self.next_fractions_id;
                self.fractions_cancelled = false;
                self.fractions_message.clear();
                if matches!(self.invalid, Some(f) if field_input(f).starts_with("basins-fr")) {
                    self.invalid = None;
                    self.message.clear();
                }
                fx.push(Effect::PostFractions(Request::BasinFractions {
                    id,
                    spec,
                    base,
                    window,
                }));
                self.fractions_in_flight = Some((id, spec, base, window, params, now_ms));
                fx.push(Effect::WriteHash);
            }
            Msg::FractionsAnswer { id, values } => {
                if let Some((_, spec, base, window, params, t0)) =
                    self.fractions_in_flight.take_if(|f| f.0 == id)
                {
                    let values: Vec<ValueFractions> =
                        values.iter().map(FractionValue::fractions).collect();
                    let ids = match_across(&values);
                    self.fractions = Some(FractionsShown {
                        spec,
                        base,
                        params,
                        window,
                        values,
                        ids,
                        elapsed_ms: now_ms - t0,
                    });
                    fx.push(Effect::RedrawFractions);
                }
            }
            Msg::FractionsFailed { id, field, message } => {
                if self.fractions_in_flight.take_if(|f| f.0 == id).is_some() {
                    self.fractions_message = refusal(field, &message);
                    if let Some(f) = field {
                        self.message = self.fractions_message.clone();
                        self.invalid = Some(f);
                    }
                }
            }
            Msg::FractionsCrashed { message } => {
                if self.fractions_in_flight.take().is_some() {
                    self.fractions_message = format!("the run stopped ({message}); run it again");
                }
            }
        }
        fx
    }

    fn rows(
        &mut self,
        id: u64,
        held: Option<usize>,
        answer: BasinAnswer,
        now_ms: f64,
        fx: &mut Vec<Effect>,
    ) {
        if !self.dealer.current(id) {
            return;
        }
        let Some(run) = self.run.as_mut() else {
            return;
        };
        let task = held.unwrap_or(Generation::index(id));
        let nu = run.plane.u.count;
        let expected = run.tasks.get(task);
        if expected != Some(&answer.rows) || answer.starts.len() != answer.rows.len() * nu {
            return;
        }
        let result = answer.result();
        if run.catalogue.is_none() {
            run.catalogue = Some((result.catalogue, result.saddle, result.seeds));
        }
        for (r, starts) in answer.rows.iter().zip(result.starts.chunks(nu.max(1))) {
            if let Some(slot) = run.rows.get_mut(*r) {
                *slot = Some(starts.to_vec());
            }
        }
        if run.coarse_ms.is_none() && run.coarse_complete() {
            run.coarse_ms = Some(now_ms - run.started_ms);
        }
        if run.is_complete() {
            run.elapsed_ms = Some(now_ms - run.started_ms);
            self.dealer.set_phase(Phase::Done);
        } else {
            fx.push(Effect::Deal);
        }
        fx.push(Effect::Redraw);
    }

    /// The requests for the `idle` workers: the next row groups, coarse first.
    pub fn deal(&mut self, idle: &[usize]) -> Vec<Send> {
        let Some(run) = self.run.as_mut() else {
            return Vec::new();
        };
        let (plane, base, window) = (run.plane, run.base, run.window);
        let tasks = &run.tasks;
        let pending = &mut run.pending;
        self.dealer.deal(idle, |g| {
            let i = pending.pop()?;
            let id = g.id(i);
            Some((
                i,
                id,
                Request::BasinRows {
                    id,
                    plane,
                    base,
                    window,
                    rows: tasks[i].clone(),
                },
            ))
        })
    }

    /// The status the view writes, at `now_ms`.
    pub fn status(&self, now_ms: f64) -> Status {
        let pixels = self.run.as_ref().map_or(0, BasinRun::pixels_done);
        let text = match (&self.run, self.phase()) {
            (None, _) => "no basins yet: Run labels every start of the box".to_string(),
            (Some(r), Phase::Running) => format!(
                "{}: {pixels} of {} starts labelled… {:.1} s",
                if r.coarse_complete() {
                    "filling in"
                } else {
                    "first every fourth row"
                },
                r.plane.u.count * r.plane.du.count,
                (now_ms - r.started_ms) / 1000.0
            ),
            (Some(r), Phase::Done) => format!(
                "{pixels} starts at Ω = {}: {} attractor{} ({:.1} s)",
                r.base.omega,
                r.catalogue().len().max(self.legend_len()),
                if r.catalogue().len().max(self.legend_len()) == 1 {
                    ""
                } else {
                    "s"
                },
                r.elapsed_ms.unwrap_or(0.0) / 1000.0
            ),
            (Some(_), _) => format!("cancelled: {pixels} starts labelled; Run starts again"),
        };
        let (fractions_state, fractions_text) = match (&self.fractions_in_flight, &self.fractions) {
            (Some((_, spec, _, _, _, t0)), _) => (
                "running",
                format!(
                    "fractions at {} values of Ω… {:.1} s",
                    spec.values.count,
                    (now_ms - t0) / 1000.0
                ),
            ),
            (None, _) if !self.fractions_message.is_empty() => {
                ("cancelled", self.fractions_message.clone())
            }
            (None, _) if self.fractions_cancelled => ("cancelled", "cancelled".into()),
            (None, Some(f)) => ("done", self.fractions_note(f)),
            (None, None) => (
                "idle",
                "no fractions yet: they show how the shares change with Ω".into(),
            ),
        };
        Status {
            state: self.phase().name(),
            text,
            pixels,
            can_cancel: self.busy(),
            can_export: self.run.as_ref().is_some_and(BasinRun::is_complete),
            message: self.message.clone(),
            invalid: self.invalid,
            picked: self.picked_note(),
            fractions_state,
            fractions_text,
        }
    }

    fn legend_len(&self) -> usize {
        self.run.as_ref().map_or(0, |r| r.numbered().1.len())
    }

    fn fractions_note(&self, f: &FractionsShown) -> String {
        let changes: Vec<String> = f
            .rest_changes()
            .iter()
            .map(|(a, b, from, to)| {
                format!("the rest start changes basin between Ω = {a} and {b} ({from} → {to})")
            })
            .collect();
        let what = if changes.is_empty() {
            "the rest start keeps its basin".to_string()
        } else {
            changes.join("; ")
        };
        format!(
            "{} values × {} starts: {what} ({:.1} s)",
            f.values.len(),
            f.spec.samples,
            f.elapsed_ms / 1000.0
        )
    }

    fn picked_note(&self) -> String {
        let (Some((col, row)), Some(run)) = (self.picked, &self.run) else {
            return String::new();
        };
        let Some((u, du)) = run.start_of(col, row) else {
            return String::new();
        };
        let on = self.attractor_at(col, row).map_or(String::new(), |n| {
            format!(" (in the basin of attractor {n})")
        });
        format!(
            "live panel started from u₀ = {u:.4}, u₀′ = {du:.4}{on}, the bearings at rest, τ = 0"
        )
    }

    /// The attractor number of pixel (col, row), when its row is in.
    pub fn attractor_at(&self, col: usize, row: usize) -> Option<usize> {
        let run = self.run.as_ref()?;
        let (rows, _) = run.numbered();
        let (_, n) = rows.iter().find(|(r, _)| *r == row)?;
        n.get(col).copied()
    }

    /// The hover read-out of pixel (col, row).
    pub fn describe(&self, col: usize, row: usize) -> Option<String> {
        let run = self.run.as_ref()?;
        let (u, du) = run.start_of(col, row)?;
        let at = format!("u₀ = {u:.4}, u₀′ = {du:.4}");
        let (rows, list) = run.numbered();
        let Some((_, n)) = rows.iter().find(|(r, _)| *r == row) else {
            return Some(format!("{at}: not labelled yet"));
        };
        let k = *n.get(col)?;
        let a = list.get(k.checked_sub(1)?)?.attractor;
        Some(format!(
            "{at} → attractor {k}: {}, {} (click to run it live)",
            a.motion.label(),
            u_range(&a)
        ))
    }

    /// The legend: every numbered attractor of the rows in, its share of them, and how safe it
    /// is (the smallest kick `basins::kick` found, in the plane and as a velocity kick in m/s
    /// at the pair's `scales`, as `hcrg basins` writes it). The shares sum to 1.
    pub fn legend(&self, scales: &PhysicalScales) -> Vec<LegendItem> {
        let Some(run) = &self.run else {
            return Vec::new();
        };
        let (_, list) = run.numbered();
        let total: usize = list.iter().map(|n| n.count).sum();
        list.iter()
            .enumerate()
            .map(|(i, n)| {
                let fraction = if total == 0 {
                    0.0
                } else {
                    n.count as f64 / total as f64
                };
                let a = &n.attractor;
                let rest = if i == 0 {
                    " (where the rest start ends)"
                } else {
                    ""
                };
                let kick = run.catalogue().get(i).and_then(|c| c.kick.as_ref()).map_or(
                    String::new(),
                    |k| {
                        // The CLI's words, its shift components named as the plane's axes.
                        let text = basins_csv::kick_text(k, scales)
                            .replace("(du ", "(Δu₀ ")
                            .replace(", ddu ", ", Δu₀′ ");
                        format!("; smallest kicks off it: {}", text.trim_start_matches(", "))
                    },
                );
                LegendItem {
                    number: i + 1,
                    fraction,
                    text: format!(
                        "{}: {}, {}{rest}: {} of the starts{kick}",
                        i + 1,
                        a.motion.label(),
                        u_range(a),
                        pct(fraction)
                    ),
                }
            })
            .collect()
    }

    /// The plane's CSV, byte for byte what `hcrg basins --csv` writes for the same settings,
    /// once every row is in.
    pub fn csv(&self) -> Option<String> {
        let run = self.run.as_ref()?;
        let r = run.result()?;
        let settings = BasinSettings {
            params: run.params.clone(),
            base: run.base,
            plane: run.plane,
            window: run.window,
        };
        Some(basins_csv::write(&settings, Shard::WHOLE, &r))
    }

    /// The downloads' file name without extension.
    pub fn file_stem(&self) -> String {
        self.run.as_ref().map_or("hcrg-basins".into(), |r| {
            format!(
                "hcrg-basins-omega-{}-{}x{}",
                r.base.omega, r.plane.u.count, r.plane.du.count
            )
        })
    }

    /// The link's suffix: the plane (and the fractions run) shown or running, "" when none.
    pub fn hash(&self) -> String {
        let mut h = String::new();
        if let Some(r) = &self.run {
            let (u, v) = (r.plane.u, r.plane.du);
            h += &format!(
                "&au={},{},{}&av={},{},{}",
                u.from, u.to, u.count, v.from, v.to, v.count
            );
        }
        let spec = self
            .fractions_in_flight
            .as_ref()
            .map(|f| f.1)
            .or(self.fractions.as_ref().map(|f| f.spec));
        if let Some(s) = spec {
            let v = s.values;
            h += &format!("&af={},{},{},{}", v.from, v.to, v.count, s.samples);
        }
        h
    }
}
