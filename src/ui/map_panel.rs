//! The regime-map panel as a state machine: [`MapPanel::update`] takes a [`Msg`] (Run, Cancel,
//! a worker's rows, a click, a dragged box) and returns the [`Effect`]s the page carries out.
//! Rows are dealt to the worker pool in groups ([`row_groups`], [`MapPanel::deal`]), so a
//! worker solves a group's rows together on SIMD lanes; every pixel comes from
//! `analysis::map::solve_rows` on a worker, so the map equals `hcrg map`'s.
//!
//! Progressive refinement: a map of at least [`COARSE_MIN_PIXELS`] pixels first solves every
//! [`COARSE_STRIDE`]-th row and column as its own coarse map (drawn as blocks), then the full
//! map's rows replace the blocks. The final pixels are all the full map's.
//!
//! A map may be solved both ways ([`Ways::Both`]): every row group is then dealt up and down,
//! and each way's rows are kept. The bifurcation curves over the map (the curves toggle) are
//! [`curves`]' state, dealt to the workers the rows leave idle.
//!
//! What the pixels look like (colourings, colour maps, legends, the RGBA image) is
//! [`colour`]'s, the form and the presets are `form`'s, both re-exported here.

use std::collections::{BTreeSet, VecDeque};

use crate::analysis::design::SharedTvms;
use crate::analysis::engineering::IsoOptions;
use crate::analysis::map::{
    coexists, controls_at, in_direction, Axis, MapField, MapSpec, Pixel, Ways, LANE_ROWS,
};
use crate::analysis::Window;
use crate::gear::GearPairGeometry;
use crate::map_csv::{self, MapPair, MapSettings};
use crate::model::{Controls, GearPairParams};
use crate::protocol::{MapGrid, Request};

use super::controls::{fmt_value, plain};

/// Where the panel is (`#map-status[data-state]`).
pub use super::pool::Phase;
use super::pool::{Dealer, Generation, PanelStatus};
pub use super::pool::{Send, GEN_SHIFT, MAX_CRASHES};

pub mod colour;
pub mod curves;
mod form;
pub use colour::*;
pub use form::*;

/// The coarse image solves every 4th row and column (1/16 of the pixels) first.
pub const COARSE_STRIDE: usize = 4;

/// Maps smaller than this are solved directly (a coarse pass would not show sooner).
pub const COARSE_MIN_PIXELS: usize = 64;

/// A piece of work: rows `from..to` of the coarse map or of the full map.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Job {
    /// Rows of the coarse map.
    Coarse(usize, usize),
    /// Rows of the full map.
    Fine(usize, usize),
}

/// The requests of a map of `rows` rows: groups of [`LANE_ROWS`] consecutive rows (a worker
/// integrates a group's rows side by side on SIMD lanes, `analysis::map::solve_row_group`),
/// halved, then pairs (the SIMD width of wasm `simd128`) near the end, so the workers run out
/// of work together.
pub fn row_groups(rows: usize) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = 0;
    while start < rows {
        let left = rows - start;
        let size = if left >= 4 * LANE_ROWS {
            LANE_ROWS
        } else if left >= 2 * LANE_ROWS {
            LANE_ROWS / 2
        } else {
            2
        };
        let end = (start + size).min(rows);
        out.push((start, end));
        start = end;
    }
    out
}

/// One map being solved or solved: its settings, the coarse and full rows in (each way's, for
/// a map solved both ways).
#[derive(Debug, Clone)]
pub struct MapRun {
    /// The full map (its direction: the first of its ways).
    pub spec: MapSpec,
    /// The continuations solved along each row.
    pub ways: Ways,
    /// The fixed controls.
    pub base: Controls,
    /// Integration window of every pixel.
    pub window: Window,
    /// The coarse map (every [`COARSE_STRIDE`]-th row and column), if the map is large enough.
    pub coarse: Option<MapSpec>,
    /// Per way: the coarse rows and the full rows.
    coarse_rows: Vec<Vec<Option<Vec<Pixel>>>>,
    rows: Vec<Vec<Option<Vec<Pixel>>>>,
    /// The jobs: (way index, job), each group of rows once per way in turn.
    plan: Vec<(usize, Job)>,
    queue: VecDeque<usize>,
    out: BTreeSet<usize>,
}

/// The coarse map of `spec`: every [`COARSE_STRIDE`]-th value of each axis, as its own map
/// (None when the map is small).
pub fn coarse_spec(spec: &MapSpec) -> Option<MapSpec> {
    if spec.pixels() < COARSE_MIN_PIXELS {
        return None;
    }
    let axis = |a: &Axis| {
        let count = (a.count - 1) / COARSE_STRIDE + 1;
        let values = a.values();
        Axis {
            count,
            to: values[(count - 1) * COARSE_STRIDE],
            ..*a
        }
    };
    Some(MapSpec {
        x: axis(&spec.x),
        y: axis(&spec.y),
        direction: spec.direction,
    })
}

impl MapRun {
    /// A map to solve over `ways`: the coarse rows first, then the full rows, each group of
    /// rows up then down for a map solved both ways.
    pub fn new(spec: MapSpec, ways: Ways, base: Controls, window: Window) -> Self {
        let spec = in_direction(&spec, ways.directions()[0]);
        let coarse = coarse_spec(&spec);
        let n = ways.directions().len();
        let mut plan: Vec<(usize, Job)> = Vec::new();
        if let Some(c) = &coarse {
            for (a, b) in row_groups(c.y.count) {
                plan.extend((0..n).map(|k| (k, Job::Coarse(a, b))));
            }
        }
        for (a, b) in row_groups(spec.y.count) {
            plan.extend((0..n).map(|k| (k, Job::Fine(a, b))));
        }
        Self {
            spec,
            ways,
            base,
            window,
            coarse_rows: vec![vec![None; coarse.map(|c| c.y.count).unwrap_or(0)]; n],
            coarse,
            rows: vec![vec![None; spec.y.count]; n],
            queue: (0..plan.len()).collect(),
            plan,
            out: BTreeSet::new(),
        }
    }

    /// The next job to post (plan index, way index and job).
    fn next(&mut self) -> Option<(usize, (usize, Job))> {
        let i = self.queue.pop_front()?;
        self.out.insert(i);
        Some((i, self.plan[i]))
    }

    /// Put a job back (its worker crashed).
    fn requeue(&mut self, index: usize) {
        if self.out.remove(&index) {
            self.queue.push_front(index);
        }
    }

    /// Take the answer of plan index `index`: rows (row index, pixels).
    fn accept(&mut self, index: usize, rows: Vec<(usize, Vec<Pixel>)>) {
        let Some((k, job)) = self.plan.get(index).copied() else {
            return;
        };
        self.out.remove(&index);
        for (r, px) in rows {
            let slot = match job {
                Job::Coarse(a, b) if (a..b).contains(&r) => self.coarse_rows[k].get_mut(r),
                Job::Fine(a, b) if (a..b).contains(&r) => self.rows[k].get_mut(r),
                _ => None,
            };
            if let Some(s) = slot {
                *s = Some(px);
            }
        }
    }

    /// Every full row of every way is in.
    pub fn is_complete(&self) -> bool {
        self.rows.iter().flatten().all(Option::is_some)
    }

    /// Pixels of the full map solved (over every way).
    pub fn pixels_done(&self) -> usize {
        self.rows.iter().flatten().flatten().map(Vec::len).sum()
    }

    /// Pixels of the full map to solve (over every way).
    pub fn pixels_total(&self) -> usize {
        self.spec.pixels() * self.rows.len()
    }

    /// Rows of the coarse map solved (and its row count), over every way.
    pub fn coarse_done(&self) -> (usize, usize) {
        let all = self.coarse_rows.iter().flatten();
        (all.clone().filter(|r| r.is_some()).count(), all.count())
    }

    /// The full map's rows of its first way (None: not solved yet).
    pub fn rows(&self) -> &[Option<Vec<Pixel>>] {
        &self.rows[0]
    }

    /// The full map's rows of way `k` (0: the first, 1: down of a map solved both ways).
    pub fn rows_of(&self, k: usize) -> Option<&[Option<Vec<Pixel>>]> {
        self.rows.get(k).map(Vec::as_slice)
    }

    /// What pixel (col, row) of the full map shows: its own pixel, else the coarse block
    /// covering it (`true`), else nothing (the first way's).
    pub fn shown(&self, col: usize, row: usize) -> Option<(Pixel, bool)> {
        self.shown_of(0, col, row)
    }

    /// [`shown`](Self::shown) of the map continued down when it is solved both ways.
    pub fn shown_down(&self, col: usize, row: usize) -> Option<Pixel> {
        (self.ways == Ways::Both)
            .then(|| self.shown_of(1, col, row).map(|(p, _)| p))
            .flatten()
    }

    fn shown_of(&self, k: usize, col: usize, row: usize) -> Option<(Pixel, bool)> {
        if let Some(p) = self
            .rows
            .get(k)?
            .get(row)?
            .as_ref()
            .and_then(|r| r.get(col))
        {
            return Some((*p, false));
        }
        let c = self
            .coarse_rows
            .get(k)?
            .get(row / COARSE_STRIDE)?
            .as_ref()?
            .get(col / COARSE_STRIDE)?;
        Some((*c, true))
    }

    /// The colour scales of the pixels shown (own or coarse).
    pub fn scales(&self) -> Scales {
        let (nx, ny) = (self.spec.x.count, self.spec.y.count);
        let shown: Vec<Pixel> = (0..ny)
            .flat_map(|row| (0..nx).filter_map(move |col| self.shown(col, row)))
            .map(|(p, _)| p)
            .collect();
        Scales::of(shown.iter())
    }

    /// The rows of the full map (its first way) once complete.
    pub fn complete_rows(&self) -> Option<Vec<Vec<Pixel>>> {
        self.complete_rows_of(0)
    }

    /// The rows of way `k` once complete.
    pub fn complete_rows_of(&self, k: usize) -> Option<Vec<Vec<Pixel>>> {
        self.rows.get(k)?.iter().cloned().collect()
    }
}

/// What happens to the panel.
#[derive(Debug, Clone, PartialEq)]
pub enum Msg {
    /// Run a new map over the fixed values `base` with `window`, its rows continued `ways`.
    Run {
        /// The map.
        spec: MapSpec,
        /// Up, down or both ways (this decides the rows' direction, not `spec.direction`).
        ways: Ways,
        /// The fixed values of the other controls.
        base: Controls,
        /// The integration window.
        window: Window,
    },
    /// The form did not give a map: `field` (the input's id) and why.
    FormError {
        /// The input's id (`map-nx`, ...).
        field: &'static str,
        /// Why it is wrong.
        message: String,
    },
    /// The Cancel button.
    Cancel,
    /// A worker answered request `id` with `rows`; `held` is the plan index the pool had.
    Rows {
        /// The request id.
        id: u64,
        /// The plan index the pool had for that worker and id.
        held: Option<usize>,
        /// (row index, pixels).
        rows: Vec<(usize, Vec<Pixel>)>,
    },
    /// A worker refused request `id`.
    Failed {
        /// The request id.
        id: u64,
        /// The pool had it outstanding.
        held: bool,
        /// The input at fault, if one.
        field: Option<crate::protocol::ErrorField>,
        /// Why.
        message: String,
    },
    /// A worker crashed; `requeue` is the plan index it held.
    Crashed {
        /// The plan index the worker held.
        requeue: Option<usize>,
        /// What the worker reported.
        message: String,
    },
    /// The mesh stiffness changed: a running map would mix two stiffnesses.
    StiffnessChanged,
    /// A box dragged over the map (parameter values): a new map over it, same resolution.
    Zoom {
        /// x range of the box.
        x: (f64, f64),
        /// y range of the box.
        y: (f64, f64),
    },
    /// Back to the map before the last zoom.
    Back,
    /// A click on pixel (col, row): set the live panel there.
    Pick {
        /// Column (x index).
        col: usize,
        /// Row (y index).
        row: usize,
    },
    /// The colouring changed.
    Colour(Colour),
    /// The curves toggle (`#map-curves`): draw the bifurcation curves over the map.
    Curves(bool),
    /// A worker answered a curves request `id` ([`curves::CurvesState::send`]).
    CurvesAnswer {
        /// The request id.
        id: u64,
        /// The curves of one kind.
        curves: crate::analysis::map::KindCurves,
    },
}

/// What the page must do after a transition.
#[derive(Debug, Clone, PartialEq)]
pub enum Effect {
    /// Terminate the busy workers (fresh ones start).
    StopWorkers,
    /// Deal rows to the idle workers ([`MapPanel::deal`]).
    Deal,
    /// Show this map in the form.
    FillForm(MapSpec),
    /// Set the live panel to these controls and solve them from rest.
    SetLive(Controls),
    /// Record the state in the URL.
    WriteHash,
    /// Redraw the map.
    Redraw,
}

/// What the panel shows, computed from the state.
#[derive(Debug, Clone, PartialEq)]
pub struct Status {
    /// What the sweep panel shows alike (`invalid`: the input's id).
    pub panel: PanelStatus,
    /// `data-pixels`: pixels of the full map finished.
    pub pixels: usize,
    /// `data-coarse`: rows of the coarse map finished.
    pub coarse_rows: usize,
    /// The progress bar, 0 to 100.
    pub percent: f64,
}

/// The panel's state.
#[derive(Debug, Clone, Default)]
pub struct MapPanel {
    run: Option<MapRun>,
    curves: curves::CurvesState,
    dealer: Dealer,
    colour: Colour,
    back: Vec<MapSpec>,
    started_ms: f64,
    elapsed_ms: Option<f64>,
    first_coarse_ms: Option<f64>,
    message: String,
    invalid: Option<&'static str>,
    picked: String,
}

/// The form's input for a map input, named after its flag (`--nx` -> `map-nx`); `None` for
/// the shard, which the form has no box for.
pub fn field_input(field: MapField) -> Option<&'static str> {
    FIELDS
        .iter()
        .find(|f| f.strip_prefix("map-") == field.flag().strip_prefix("--"))
        .copied()
}

/// The form's input ids, in order.
pub const FIELDS: [&str; 9] = [
    "map-x",
    "map-x-from",
    "map-x-to",
    "map-nx",
    "map-y",
    "map-y-from",
    "map-y-to",
    "map-ny",
    "map-dir",
];

impl MapPanel {
    /// The current map, if any.
    pub fn run(&self) -> Option<&MapRun> {
        self.run.as_ref()
    }

    /// Where the panel is.
    pub fn phase(&self) -> Phase {
        self.dealer.phase()
    }

    /// The colouring.
    pub fn colour(&self) -> Colour {
        self.colour
    }

    /// Set the colouring without a message (the link's, at start).
    pub fn set_colour(&mut self, c: Colour) {
        self.colour = c;
    }

    /// The current map's ways (up without a map).
    pub fn ways(&self) -> Ways {
        self.run.as_ref().map_or(Ways::Up, |r| r.ways)
    }

    /// Whether the curves toggle is on.
    pub fn curves_on(&self) -> bool {
        self.curves.on()
    }

    /// Set the curves toggle without a message (the link's, at start, before its map runs).
    pub fn set_curves(&mut self, on: bool) {
        self.curves.set_on(on);
    }

    /// The curves to draw over the current map (None: toggle off or nothing in yet).
    pub fn overlay(&self) -> Option<curves::CurveOverlay> {
        self.curves.overlay(&self.run.as_ref()?.spec)
    }

    /// What the curves line (`#map-curves-status`) says.
    pub fn curves_status(&self) -> String {
        self.curves.status()
    }

    /// When the current map started and when its first coarse image was complete (ms).
    pub fn timings(&self) -> (f64, Option<f64>, Option<f64>) {
        (self.started_ms, self.first_coarse_ms, self.elapsed_ms)
    }

    /// Apply a message at time `now_ms`; the effects are for the page to carry out, in order.
    pub fn update(&mut self, msg: Msg, now_ms: f64) -> Vec<Effect> {
        let mut fx = Vec::new();
        match msg {
            Msg::Run {
                spec,
                ways,
                base,
                window,
            } => {
                match spec.validate(&base) {
                    Ok(()) => {
                        self.back.clear();
                        self.start(MapRun::new(spec, ways, base, window), now_ms, &mut fx);
                    }
                    Err(e) => {
                        self.form_error(field_input(e.field).unwrap_or("map-x"), e.to_string())
                    }
                }
                fx.push(Effect::WriteHash);
            }
            Msg::FormError { field, message } => self.form_error(field, message),
            Msg::Cancel => {
                if self.dealer.running() {
                    self.stop(Phase::Cancelled, &mut fx);
                }
            }
            Msg::Rows { id, held, rows } => {
                if self.dealer.current(id) {
                    let index = held.unwrap_or(Generation::index(id));
                    if let Some(run) = self.run.as_mut() {
                        run.accept(index, rows);
                        let (c, n) = run.coarse_done();
                        if n > 0 && c == n && self.first_coarse_ms.is_none() {
                            self.first_coarse_ms = Some(now_ms - self.started_ms);
                        }
                        if run.is_complete() {
                            self.dealer.set_phase(Phase::Done);
                            self.elapsed_ms = Some(now_ms - self.started_ms);
                        }
                    }
                    fx.push(Effect::Redraw);
                }
                fx.push(Effect::Deal);
            }
            Msg::Failed {
                id,
                held,
                field,
                message,
            } => {
                if held && self.dealer.current(id) {
                    self.stop(Phase::Error, &mut fx);
                    self.invalid = field.as_ref().and_then(super::input_id);
                    self.message = format!("the map stopped: {message}");
                }
            }
            Msg::Crashed { requeue, message } => {
                if let Some(kind) = requeue.and_then(curves::CurvesState::task_kind) {
                    self.curves.requeue(kind);
                    fx.push(Effect::Deal);
                    return fx;
                }
                let stops = self.dealer.crashed();
                if let (Some(index), Some(run)) = (requeue, self.run.as_mut()) {
                    run.requeue(index);
                }
                if stops {
                    self.stop(Phase::Error, &mut fx);
                    self.message =
                        format!("a map worker crashed repeatedly ({message}); map stopped");
                } else if self.dealer.running() {
                    fx.push(Effect::Deal);
                }
            }
            Msg::StiffnessChanged => {
                self.curves.forget();
                if self.dealer.running() {
                    self.stop(Phase::Cancelled, &mut fx);
                    self.message = "the mesh stiffness changed: map cancelled; run it again".into();
                }
            }
            Msg::Zoom { x, y } => self.zoom(x, y, now_ms, &mut fx),
            Msg::Back => {
                if let (Some(spec), Some(run)) = (self.back.pop(), self.run.as_ref()) {
                    let next = MapRun::new(spec, run.ways, run.base, run.window);
                    fx.push(Effect::FillForm(spec));
                    self.start(next, now_ms, &mut fx);
                    fx.push(Effect::WriteHash);
                }
            }
            Msg::Pick { col, row } => self.pick(col, row, &mut fx),
            Msg::Colour(c) => {
                self.colour = c;
                fx.extend([Effect::Redraw, Effect::WriteHash]);
            }
            Msg::Curves(on) => {
                self.curves.set_on(on);
                if let (true, Some(run)) = (on, self.run.as_ref()) {
                    self.curves.want(run);
                }
                fx.extend([Effect::Deal, Effect::Redraw, Effect::WriteHash]);
            }
            Msg::CurvesAnswer { id, curves } => {
                if self.curves.accept(id, curves) {
                    fx.push(Effect::Redraw);
                }
                fx.push(Effect::Deal);
            }
        }
        fx
    }

    fn form_error(&mut self, field: &'static str, message: String) {
        self.message = message;
        self.invalid = Some(field);
        if !self.dealer.running() {
            self.dealer.set_phase(Phase::Error);
        }
    }

    /// The rows to post to the `idle` workers (none unless running), then the curves
    /// requests still to send to the workers left.
    pub fn deal(&mut self, idle: &[usize]) -> Vec<Send> {
        let Some(run) = self.run.as_mut() else {
            return Vec::new();
        };
        let mut sends = self.dealer.deal(idle, |g: Generation| {
            let (index, (k, job)) = run.next()?;
            let id = g.id(index);
            let (spec, (a, b)) = match job {
                Job::Coarse(a, b) => (run.coarse.unwrap_or(run.spec), (a, b)),
                Job::Fine(a, b) => (run.spec, (a, b)),
            };
            let spec = in_direction(&spec, run.ways.directions()[k]);
            let request = Request::MapRows {
                id,
                grid: MapGrid::of(&spec),
                base: run.base,
                window: run.window,
                rows: (a..b).collect(),
            };
            Some((index, id, request))
        });
        let left: Vec<usize> = idle.iter().skip(sends.len()).copied().collect();
        sends.extend(self.curves.send(&left));
        sends
    }

    fn start(&mut self, run: MapRun, now: f64, fx: &mut Vec<Effect>) {
        if self.dealer.start() {
            fx.push(Effect::StopWorkers);
            self.curves.cancel();
        }
        self.message.clear();
        self.invalid = None;
        self.picked.clear();
        self.started_ms = now;
        self.elapsed_ms = None;
        self.first_coarse_ms = None;
        if self.curves.on() {
            self.curves.want(&run);
        }
        self.run = Some(run);
        fx.extend([Effect::Deal, Effect::Redraw]);
    }

    fn stop(&mut self, phase: Phase, fx: &mut Vec<Effect>) {
        fx.push(Effect::StopWorkers);
        self.dealer.stop(phase);
        self.curves.cancel();
    }

    fn zoom(&mut self, x: (f64, f64), y: (f64, f64), now: f64, fx: &mut Vec<Effect>) {
        let Some(run) = self.run.as_ref() else {
            return;
        };
        let (old, ways, base, window) = (run.spec, run.ways, run.base, run.window);
        let lo_hi = |(a, b): (f64, f64)| (a.min(b), a.max(b));
        let ((x0, x1), (y0, y1)) = (lo_hi(x), lo_hi(y));
        let tiny = |a: f64, b: f64| b - a <= 1e-9 * (1.0 + b.abs());
        if tiny(x0, x1) || tiny(y0, y1) {
            return;
        }
        let spec = MapSpec {
            x: Axis {
                from: x0,
                to: x1,
                ..old.x
            },
            y: Axis {
                from: y0,
                to: y1,
                ..old.y
            },
            ..old
        };
        if let Err(e) = spec.validate(&base) {
            self.message = format!("zoom: {e}");
            return;
        }
        self.back.push(old);
        fx.push(Effect::FillForm(spec));
        self.start(MapRun::new(spec, ways, base, window), now, fx);
        fx.push(Effect::WriteHash);
    }

    fn pick(&mut self, col: usize, row: usize, fx: &mut Vec<Effect>) {
        let Some(run) = self.run.as_ref() else {
            return;
        };
        let (xs, ys) = (run.spec.x.values(), run.spec.y.values());
        let (Some(&x), Some(&y)) = (xs.get(col), ys.get(row)) else {
            return;
        };
        let c = controls_at(&run.spec, &run.base, x, y);
        self.picked = format!(
            "live panel set to {} = {}, {} = {}",
            plain(run.spec.x.param.symbol()),
            fmt_value(x),
            plain(run.spec.y.param.symbol()),
            fmt_value(y)
        );
        fx.push(Effect::SetLive(c));
    }

    /// The panel's status at `now_ms`.
    pub fn status(&self, now_ms: f64) -> Status {
        let (pixels, total, coarse) = self
            .run
            .as_ref()
            .map(|r| (r.pixels_done(), r.pixels_total(), r.coarse_done()))
            .unwrap_or((0, 0, (0, 0)));
        let secs = |ms: f64| format!("{:.1} s", ms / 1000.0);
        let text = match self.dealer.phase() {
            Phase::Idle => "no map yet: choose the axes and Run".to_string(),
            Phase::Running => {
                let t = secs(now_ms - self.started_ms);
                if coarse.0 < coarse.1 {
                    format!("coarse image: {} of {} rows · {t}", coarse.0, coarse.1)
                } else {
                    format!("{pixels} of {total} pixels · {t}")
                }
            }
            Phase::Done => format!(
                "done: {total} pixels in {}",
                secs(self.elapsed_ms.unwrap_or(0.0))
            ),
            Phase::Cancelled => format!("cancelled: {pixels} of {total} pixels"),
            Phase::Error => "not run: see the message".to_string(),
        };
        let percent = if total == 0 {
            0.0
        } else {
            100.0 * pixels as f64 / total as f64
        };
        Status {
            panel: PanelStatus {
                state: self.dealer.phase().name(),
                text,
                elapsed_ms: self.elapsed_ms,
                can_cancel: self.dealer.running(),
                zoom_depth: self.back.len(),
                message: match colour_refusal(self.colour, self.ways()) {
                    Some(why) if self.message.is_empty() && self.run.is_some() => why,
                    _ => self.message.clone(),
                },
                invalid: self.invalid,
                picked: self.picked.clone(),
            },
            pixels,
            coarse_rows: coarse.0,
            percent,
        }
    }

    /// The hover text of pixel (col, row).
    pub fn describe(&self, col: usize, row: usize) -> Option<String> {
        let run = self.run.as_ref()?;
        let (p, coarse) = run.shown(col, row)?;
        let lle = if p.lle.is_nan() {
            "—".to_string()
        } else {
            format!("{:.4}", p.lle)
        };
        let down = match run.shown_down(col, row) {
            Some(d) if coexists(&p, &d) => format!(
                " · down: {}, u in [{:.3}, {:.3}]: {COEXISTENCE_LABEL}",
                d.motion.label(),
                d.u_min,
                d.u_max
            ),
            Some(_) => " · down: the same attractor".to_string(),
            None => String::new(),
        };
        Some(format!(
            "{} = {}, {} = {}: {}, LLE {lle}, {}, u in [{:.3}, {:.3}], K_v {:.4}{}{down}",
            plain(run.spec.x.param.symbol()),
            fmt_value(p.x),
            plain(run.spec.y.param.symbol()),
            fmt_value(p.y),
            p.motion.label(),
            p.impact.label(),
            p.u_min,
            p.u_max,
            p.dynamic_factor,
            if coarse { " (coarse)" } else { "" }
        ))
    }

    /// The CSV of the finished map of the pair `params` with `geometry` (its `iso_kv` column
    /// with the Method B choices `iso`): exactly `hcrg map --csv`'s for the same settings.
    pub fn csv(
        &self,
        params: &GearPairParams,
        geometry: &GearPairGeometry,
        iso: &IsoOptions,
    ) -> Option<String> {
        let run = self.run.as_ref()?;
        let rows = run.complete_rows()?;
        let settings = MapSettings {
            params: params.clone(),
            base: run.base,
            spec: run.spec,
            window: run.window,
            pair: MapPair::over_controls(Some(geometry.clone())),
            iso: *iso,
        };
        let whole = crate::analysis::map::Shard::WHOLE;
        if run.ways == Ways::Both {
            let down = run.complete_rows_of(1)?;
            let units = crate::model::units::Units::Dimensionless;
            return Some(map_csv::write_both(
                &settings,
                whole,
                [&rows, &down],
                units,
                "",
                &SharedTvms::new(),
            ));
        }
        Some(map_csv::write(&settings, whole, &rows))
    }

    /// The file name stem of exports: `map-omega-b`.
    pub fn file_stem(&self) -> String {
        self.run
            .as_ref()
            .map(|r| format!("map-{}-{}", r.spec.x.param.name(), r.spec.y.param.name()))
            .unwrap_or_else(|| "map".into())
    }
}
