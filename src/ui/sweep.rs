//! A sweep on the page: its chunks dealt to the worker pool and the columns re-assembled.
//!
//! The chunks are fixed by [`SweepSpec::plan`]; [`SweepRun`] walks their boundaries in order
//! (see there), so whichever worker solves a chunk and in whatever order the chunks finish, the
//! assembled columns are the continuation's, the same as the CLI's `hcrg bifurcation`. Chunks
//! are dealt with the up and down directions interleaved, so both stream in.

use std::collections::VecDeque;

use crate::analysis::classify::Motion;
use crate::analysis::continuation::{Branch, BranchPoint, Carry};
use crate::analysis::events::{coexistence, to_csv, Event, EventKind};
use crate::analysis::sweep::{ChunkPlan, Direction, SweepError, SweepParam, SweepPoint, SweepSpec};
use crate::analysis::Window;
use crate::export::{bifurcation_rows, settings_header, summary_rows};
use crate::model::{Control, Controls};
use crate::protocol::{ChunkAnswer, Column, Request};

/// Motion classes of the colour band under the diagram.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MotionClass {
    /// Period-1 motion.
    Period1,
    /// Period-n motion, n > 1.
    PeriodN,
    /// Quasi-periodic motion.
    QuasiPeriodic,
    /// Chaotic motion (positive LLE).
    Chaotic,
    /// The state left every sane bound.
    Diverged,
}

impl MotionClass {
    /// The class of a column's motion.
    pub fn of(motion: Motion) -> Self {
        match motion {
            Motion::Periodic(1) => Self::Period1,
            Motion::Periodic(_) => Self::PeriodN,
            Motion::QuasiPeriodic => Self::QuasiPeriodic,
            Motion::Chaotic => Self::Chaotic,
            Motion::Diverged | Motion::Invalid => Self::Diverged,
        }
    }
}

/// A received column as the library's sweep point (for the CSV writers the CLI uses).
pub fn to_point(c: &Column) -> SweepPoint {
    SweepPoint {
        direction: c.direction,
        value: c.value,
        poincare: c
            .poincare_u
            .iter()
            .zip(&c.poincare_du)
            .map(|(u, du)| [*u, *du])
            .collect(),
        motion: c.motion,
        lle: c.lle,
        dynamic_factor: c.dynamic_factor,
    }
}

/// Plan indices in dealing order: chunk 0 up, chunk 0 down, chunk 1 up, … (plan order within
/// each direction).
pub fn dispatch_order(plans: &[ChunkPlan]) -> Vec<usize> {
    let up: Vec<usize> = (0..plans.len())
        .filter(|&i| plans[i].direction == Direction::Up)
        .collect();
    let down: Vec<usize> = (0..plans.len())
        .filter(|&i| plans[i].direction == Direction::Down)
        .collect();
    let mut order = Vec::with_capacity(plans.len());
    for k in 0..up.len().max(down.len()) {
        order.extend(up.get(k));
        order.extend(down.get(k));
    }
    order
}

/// Neighbouring pairs of a finished branch examined per [`Request::SweepEvents`]: enough
/// requests to share a 1400-value branch over a pool (35), few enough that each carries little.
pub const EVENT_PAIRS: usize = 40;

/// Chunks one true-start request carries at most (the frontier chunk and the next ones of its
/// direction that nobody is solving). Solved one after the other from a true start they are
/// exactly the separate requests' results, but their worker does not wait for the page to
/// walk and deal between them: on 2 workers walking 2 directions that wait was 12 % of each
/// worker's time in the Fig. 4 continuation (BENCHMARKS.md, "Fig. 4 on the page").
pub const CHAIN_CHUNKS: usize = 4;

/// Bit of a request id marking a chunk sent with its true predecessor's exit (not
/// speculatively); the task index is below it.
pub const TRUE_START_BIT: u64 = 1 << 23;

/// One request of the events of a finished branch.
#[derive(Debug, Clone)]
struct EventTask {
    /// Position of the branch in `spec.directions`.
    dir: usize,
    /// The pairs [lo, hi) of the branch.
    pairs: [usize; 2],
    out: bool,
    events: Option<Vec<Event>>,
}

/// One sweep in progress (or finished): the continuation walked over the pool.
///
/// Chunks are solved on any worker in any order: speculatively (from rest through their
/// lead-in) when their predecessor is not final yet, else from its exit. Each direction's
/// chunks are then taken in order (the boundary walk): a chunk is final when its entry is its
/// predecessor's exit bit for bit (`continuation::accepts`), otherwise it is sent again from that
/// exit. A chunk's result is a function of its entry, so the final columns are the sequential
/// continuation's, `sweep::run_continuation`'s, whatever the worker count and finish order. A
/// request from a true start carries the next chunks nobody is solving ([`CHAIN_CHUNKS`]);
/// its answer is split back into theirs, each entered from the exit before it.
/// When a direction is final its events are found on the workers, [`EVENT_PAIRS`] pairs a
/// request.
#[derive(Debug, Clone)]
pub struct SweepRun {
    /// The swept parameter, its range, points and directions.
    pub spec: SweepSpec,
    /// The fixed values of the other controls (the swept one is overwritten per column).
    pub base: Controls,
    /// The integration window of every column.
    pub window: Window,
    plans: Vec<ChunkPlan>,
    /// Plan indices of each direction (in `spec.directions` order), in sweep order.
    dirs: Vec<Vec<usize>>,
    /// Next position of each direction to make final.
    frontier: Vec<usize>,
    /// Chunks not dealt yet, in dealing order.
    pending: VecDeque<usize>,
    /// A speculative / true-start request of the chunk is out.
    out_spec: Vec<bool>,
    out_true: Vec<bool>,
    /// Answers waiting for the walk.
    waiting: Vec<Option<ChunkAnswer>>,
    /// Final chunks.
    results: Vec<Option<ChunkAnswer>>,
    events: Vec<EventTask>,
    event_pending: VecDeque<usize>,
    coexistence: Option<Vec<[f64; 2]>>,
    /// Next pair of each direction without an events request.
    events_next: Vec<usize>,
    /// The chunks after plan chunk `i` that ride on its true-start request ([`CHAIN_CHUNKS`]).
    chained: Vec<Vec<usize>>,
    /// Chunks solved again from their true predecessor (their speculative entry differed).
    pub resolved_chunks: usize,
    /// Columns final so far.
    pub columns_done: usize,
    /// Columns of the whole sweep.
    pub total_columns: usize,
}

impl SweepRun {
    /// A sweep of `spec` over the fixed values `base`, nothing dealt yet.
    pub fn new(spec: SweepSpec, base: Controls, window: Window) -> Self {
        let plans = spec.plan();
        let pending = dispatch_order(&plans).into();
        let total_columns = plans.iter().map(|p| p.values.len()).sum();
        let dirs: Vec<Vec<usize>> = spec
            .directions
            .iter()
            .map(|d| {
                let mut v: Vec<usize> = (0..plans.len())
                    .filter(|&i| plans[i].direction == *d)
                    .collect();
                v.sort_by_key(|&i| plans[i].index);
                v
            })
            .collect();
        let n = plans.len();
        Self {
            frontier: vec![0; dirs.len()],
            events_next: vec![0; dirs.len()],
            dirs,
            out_spec: vec![false; n],
            out_true: vec![false; n],
            chained: vec![Vec::new(); n],
            waiting: vec![None; n],
            results: vec![None; n],
            events: Vec::new(),
            event_pending: VecDeque::new(),
            coexistence: None,
            resolved_chunks: 0,
            spec,
            base,
            window,
            plans,
            pending,
            columns_done: 0,
            total_columns,
        }
    }

    /// The plan: every chunk, in the CLI's order.
    pub fn plans(&self) -> &[ChunkPlan] {
        &self.plans
    }

    /// Plan chunk `i`'s direction (its plan indices in sweep order) and its position there.
    fn place(&self, i: usize) -> Option<(&[usize], usize)> {
        let d = self.dirs.iter().find(|d| d.contains(&i))?;
        Some((d, d.iter().position(|&j| j == i)?))
    }

    /// Plan chunk `i` and the chunks riding on its true-start request, in sweep order.
    fn request_chunks(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        std::iter::once(i).chain(self.chained[i].iter().copied())
    }

    /// The final exit before plan chunk `i` (`Some(None)`: `i` starts its direction; `None`: its
    /// predecessor is not final yet).
    fn true_start(&self, i: usize) -> Option<Option<Carry>> {
        let (d, pos) = self.place(i)?;
        if pos == 0 {
            return Some(None);
        }
        self.results[d[pos - 1]]
            .as_ref()
            .map(|a| Some(a.exit.clone()))
    }

    fn chunk_request(&mut self, id: u64, i: usize, start: Option<Option<Carry>>) -> (u64, Request) {
        let certain = start.is_some();
        let mut chunk = self.plans[i].clone();
        if certain {
            self.out_true[i] = true;
            let chain = self.chain_after(i);
            for &j in &chain {
                self.out_true[j] = true;
                self.pending.retain(|&k| k != j);
                chunk.values.extend_from_slice(&self.plans[j].values);
            }
            self.chained[i] = chain;
        } else {
            self.out_spec[i] = true;
        }
        let id = id | if certain { TRUE_START_BIT } else { 0 } | i as u64;
        (
            id,
            Request::SweepChunk {
                id,
                chunk,
                base: self.base,
                window: self.window,
                start: start.flatten(),
            },
        )
    }

    /// The chunks that ride on plan chunk `i`'s true-start request: the next ones of its
    /// direction, up to [`CHAIN_CHUNKS`] in all, while nobody is solving them and no answer
    /// of theirs is in. None for a direction's first chunk (its first columns come quickly)
    /// and with `reset` (every chunk is independent, so they stay spread over the pool).
    fn chain_after(&self, i: usize) -> Vec<usize> {
        let Some((d, pos)) = self.place(i) else {
            return Vec::new();
        };
        if pos == 0 || self.spec.reset {
            return Vec::new();
        }
        d[pos + 1..]
            .iter()
            .copied()
            .take_while(|&j| {
                !self.out_spec[j]
                    && !self.out_true[j]
                    && self.waiting[j].is_none()
                    && self.results[j].is_none()
            })
            .take(CHAIN_CHUNKS - 1)
            .collect()
    }

    /// Split the answer to plan chunk `i`'s true-start request into the answers of `i` and of
    /// the chunks that rode on it, each entered from the exit before it (an answer without
    /// branch data, a test's stand-in, hands its own exit across).
    fn split_chain(&self, i: usize, answer: ChunkAnswer) -> Vec<(usize, ChunkAnswer)> {
        let mut out = Vec::new();
        let mut entry = answer.entry.clone();
        let mut cols = answer.columns.into_iter();
        let mut points = answer.points.into_iter();
        for j in self.request_chunks(i) {
            let n = self.plans[j].values.len();
            let columns: Vec<Column> = cols.by_ref().take(n).collect();
            let pts: Vec<BranchPoint> = points.by_ref().take(n).collect();
            let exit = pts
                .last()
                .map_or_else(|| answer.exit.clone(), |p| p.exit.clone());
            out.push((
                j,
                ChunkAnswer {
                    columns,
                    entry: std::mem::replace(&mut entry, exit.clone()),
                    exit,
                    points: pts,
                },
            ));
        }
        out
    }

    /// The next request to deal with request-id high bits `id` (the generation): its task index
    /// (below `plans().len()` a chunk, above it an events request), id and request.
    /// Priority: a chunk whose predecessor is final (the walk waits for it), then events, then
    /// speculative chunks further on, then a second, true-start copy of a chunk the walk waits
    /// for while its speculative copy is out.
    pub fn next_task(&mut self, id: u64) -> Option<(usize, u64, Request)> {
        for d in 0..self.dirs.len() {
            let Some(&i) = self.dirs[d].get(self.frontier[d]) else {
                continue;
            };
            let start = self.true_start(i);
            // A speculative copy out is doomed when the predecessor hands on no orbit: entries
            // agree bit for bit only on a shared periodic orbit.
            let doomed = self.out_spec[i]
                && !self.spec.reset
                && matches!(&start, Some(Some(c)) if c.orbit.is_none());
            if !self.out_true[i] && self.waiting[i].is_none() && (!self.out_spec[i] || doomed) {
                self.pending.retain(|&j| j != i);
                let (id, r) = self.chunk_request(id, i, start);
                return Some((i, id, r));
            }
        }
        if let Some(k) = self.event_pending.pop_front() {
            self.events[k].out = true;
            let t = &self.events[k];
            let lo = t.pairs[0].saturating_sub(crate::protocol::EVENT_CONTEXT);
            let hi = t.pairs[1] + 1 + crate::protocol::EVENT_CONTEXT;
            let points = self.branch_stretch(t.dir, lo, hi);
            let id = id | (self.plans.len() + k) as u64;
            let request = Request::SweepEvents {
                id,
                param: self.spec.param,
                direction: self.spec.directions[t.dir],
                base: self.base,
                window: self.window,
                points,
                pairs: [t.pairs[0] - lo, t.pairs[1] - lo],
            };
            return Some((self.plans.len() + k, id, request));
        }
        while let Some(i) = self.pending.pop_front() {
            if self.results[i].is_some() || self.out_spec[i] || self.out_true[i] {
                continue;
            }
            let start = self.true_start(i);
            let (id, r) = self.chunk_request(id, i, start);
            return Some((i, id, r));
        }
        for d in 0..self.dirs.len() {
            let Some(&i) = self.dirs[d].get(self.frontier[d]) else {
                continue;
            };
            if self.out_spec[i] && !self.out_true[i] && !self.spec.reset {
                let start = self.true_start(i);
                if start.is_some() {
                    let (id, r) = self.chunk_request(id, i, start);
                    return Some((i, id, r));
                }
            }
        }
        None
    }

    /// Deal task `index` again first (its worker died before answering).
    pub fn requeue(&mut self, index: usize) {
        if index < self.plans.len() {
            for j in std::mem::take(&mut self.chained[index]).into_iter().rev() {
                if self.results[j].is_none() {
                    self.out_true[j] = false;
                    self.pending.push_front(j);
                }
            }
            if self.results[index].is_none() {
                self.out_spec[index] = false;
                self.out_true[index] = false;
                self.pending.push_front(index);
            }
        } else if let Some(t) = self.events.get_mut(index - self.plans.len()) {
            if t.events.is_none() && t.out {
                t.out = false;
                self.event_pending.push_front(index - self.plans.len());
            }
        }
    }

    /// Take a chunk's answer to request `id` for plan chunk `index`, then walk. Refused (false)
    /// if the index is unknown or final, or the answer does not match the chunk's values.
    pub fn accept(&mut self, index: usize, id: u64, answer: ChunkAnswer) -> bool {
        if index >= self.plans.len() {
            return false;
        }
        if id & TRUE_START_BIT != 0 && !self.chained[index].is_empty() {
            let expected: usize = self
                .request_chunks(index)
                .map(|j| self.plans[j].values.len())
                .sum();
            if answer.columns.len() != expected {
                // Not the request's values: every chunk of it is dealt again.
                self.requeue(index);
                return false;
            }
            let parts = self.split_chain(index, answer);
            self.chained[index].clear();
            let mut all = true;
            for (j, part) in parts {
                all &= self.accept_one(j, id, part);
            }
            return all;
        }
        self.accept_one(index, id, answer)
    }

    /// [`Self::accept`] of one plan chunk's answer.
    fn accept_one(&mut self, index: usize, id: u64, answer: ChunkAnswer) -> bool {
        let Some(plan) = self.plans.get(index) else {
            return false;
        };
        let fits = answer.columns.len() == plan.values.len()
            && (answer.points.is_empty() || answer.points.len() == plan.values.len())
            && answer
                .columns
                .iter()
                .zip(&plan.values)
                .all(|(c, v)| c.value == *v && c.direction == plan.direction);
        if id & TRUE_START_BIT != 0 {
            self.out_true[index] = false;
        } else {
            self.out_spec[index] = false;
        }
        if !fits || self.results[index].is_some() || self.waiting[index].is_some() {
            return false;
        }
        self.waiting[index] = Some(answer);
        for d in 0..self.dirs.len() {
            self.walk(d);
        }
        true
    }

    /// Make final what the walk of direction `d` can: each waiting chunk whose entry is its
    /// predecessor's exit (a rejected one is dropped, and dealt again from that exit).
    fn walk(&mut self, d: usize) {
        let reset = self.spec.reset;
        while let Some(&i) = self.dirs[d].get(self.frontier[d]) {
            let Some(a) = self.waiting[i].take() else {
                break;
            };
            let ok = match self.frontier[d] {
                0 => a.entry == Carry::REST,
                f => {
                    let prev = self.results[self.dirs[d][f - 1]].as_ref();
                    reset || prev.is_some_and(|p| a.entry == p.exit)
                }
            };
            if !ok {
                self.resolved_chunks += 1;
                break;
            }
            self.columns_done += a.columns.len();
            self.results[i] = Some(a);
            self.frontier[d] += 1;
        }
        // Events of every stretch whose pairs and context are final (found on the workers while
        // the walk goes on).
        let final_values = self.final_len(d);
        let n = self.branch_len(d);
        let complete_data = self.dirs[d][..self.frontier[d]].iter().all(|&i| {
            self.results[i]
                .as_ref()
                .is_some_and(|a| !a.points.is_empty())
        });
        while complete_data && self.events_next[d] + 1 < n {
            let lo = self.events_next[d];
            let hi = (lo + EVENT_PAIRS).min(n - 1);
            if final_values < (hi + 1 + crate::protocol::EVENT_CONTEXT).min(n) {
                break;
            }
            self.event_pending.push_back(self.events.len());
            self.events.push(EventTask {
                dir: d,
                pairs: [lo, hi],
                out: false,
                events: None,
            });
            self.events_next[d] = hi;
        }
        if self.coexistence.is_some() {
            return;
        }
        if self.dirs.len() == 2
            && self
                .frontier
                .iter()
                .zip(&self.dirs)
                .all(|(f, d)| *f == d.len())
        {
            let branch = |d: usize| Branch {
                direction: self.spec.directions[d],
                points: self.branch_states(d),
                accepted_chunks: 0,
            };
            let (a, b) = (branch(0), branch(1));
            let (up, down) = if a.direction == Direction::Up {
                (a, b)
            } else {
                (b, a)
            };
            self.coexistence = Some(if up.points.len() == self.branch_len(0) {
                coexistence(&up, &down)
            } else {
                Vec::new()
            });
        }
    }

    /// Values of direction `d`.
    fn branch_len(&self, d: usize) -> usize {
        self.dirs[d]
            .iter()
            .map(|&i| self.plans[i].values.len())
            .sum()
    }

    /// The branch data of direction `d`'s final chunks, in sweep order.
    fn branch_states(&self, d: usize) -> Vec<BranchPoint> {
        self.dirs[d]
            .iter()
            .filter_map(|&i| self.results[i].as_ref())
            .flat_map(|a| a.points.iter().cloned())
            .collect()
    }

    /// Values of direction `d` with their branch data final (what [`Self::branch_states`]
    /// holds, counted without copying it).
    fn final_len(&self, d: usize) -> usize {
        self.dirs[d]
            .iter()
            .filter_map(|&i| self.results[i].as_ref())
            .map(|a| a.points.len())
            .sum()
    }

    /// The branch data of direction `d`'s final values `lo..hi` (fewer at the branch's end).
    fn branch_stretch(&self, d: usize, lo: usize, hi: usize) -> Vec<BranchPoint> {
        self.dirs[d]
            .iter()
            .map_while(|&i| self.results[i].as_ref())
            .flat_map(|a| &a.points)
            .skip(lo)
            .take(hi - lo)
            .cloned()
            .collect()
    }

    /// Take the answer of events task `index` (a task index above the plans). Refused (false)
    /// if unknown or already answered.
    pub fn accept_events(&mut self, index: usize, events: Vec<Event>) -> bool {
        let Some(t) = index
            .checked_sub(self.plans.len())
            .and_then(|k| self.events.get_mut(k))
        else {
            return false;
        };
        if t.events.is_some() {
            return false;
        }
        t.out = false;
        t.events = Some(events);
        true
    }

    /// Every column is final.
    pub fn columns_complete(&self) -> bool {
        self.columns_done == self.total_columns
    }

    /// Every column is final and every event is in.
    pub fn is_complete(&self) -> bool {
        self.columns_complete() && self.events.iter().all(|t| t.events.is_some())
    }

    /// Every branch's events are in (false while a branch is unfinished).
    pub fn events_complete(&self) -> bool {
        self.is_complete() && (0..self.dirs.len()).all(|d| self.final_len(d) == self.branch_len(d))
    }

    /// The events found so far, by direction (in `spec.directions` order), then in sweep order:
    /// the CLI's `--events` rows once [`Self::events_complete`].
    pub fn events(&self) -> Vec<Event> {
        let mut tasks: Vec<&EventTask> = self.events.iter().collect();
        tasks.sort_by_key(|t| (t.dir, t.pairs[0]));
        tasks
            .into_iter()
            .filter_map(|t| t.events.as_ref())
            .flatten()
            .cloned()
            .collect()
    }

    /// The ranges where the up and down branches are on different attractors
    /// (`events::coexistence`), once both are final.
    pub fn coexistence(&self) -> Option<&[[f64; 2]]> {
        self.coexistence.as_deref()
    }

    /// Percentage of columns finished (0 to 100).
    pub fn percent(&self) -> f64 {
        if self.total_columns == 0 {
            100.0
        } else {
            100.0 * self.columns_done as f64 / self.total_columns as f64
        }
    }

    /// Finished columns in plan order (all up chunks, then all down chunks: the CLI's order).
    pub fn columns(&self) -> impl Iterator<Item = &Column> {
        self.results.iter().flatten().flat_map(|a| a.columns.iter())
    }

    /// The finished columns as the library's sweep points, in plan order.
    pub fn points(&self) -> Vec<SweepPoint> {
        self.columns().map(to_point).collect()
    }

    /// Number of Poincaré samples received.
    pub fn samples(&self) -> usize {
        self.columns().map(|c| c.poincare_u.len()).sum()
    }

    /// The finished column nearest to `value` (either direction; `prefer` wins ties).
    pub fn nearest(&self, value: f64, prefer: Direction) -> Option<&Column> {
        self.columns().min_by(|a, b| {
            let da = (a.value - value).abs();
            let db = (b.value - value).abs();
            da.total_cmp(&db)
                .then_with(|| (a.direction != prefer).cmp(&(b.direction != prefer)))
        })
    }

    /// The sweep's protocol: `continuation` (each value from the previous one's state) or
    /// `reset` (rest at every value).
    pub fn protocol(&self) -> &'static str {
        if self.spec.reset {
            "reset"
        } else {
            "continuation"
        }
    }

    /// The `# key = value` lines the CLI writes for this sweep, with its `# protocol`.
    pub fn header(&self) -> String {
        let extra = [
            ("param", self.spec.param.name().to_string()),
            ("from", self.spec.from.to_string()),
            ("to", self.spec.to.to_string()),
            ("points", self.spec.points.to_string()),
            ("reset", self.spec.reset.to_string()),
            ("protocol", self.protocol().to_string()),
        ];
        settings_header("bifurcation", &self.base, &self.window, &extra)
    }

    /// The events as `# event = direction,kind,value,detail` header lines (the rows of the CLI's
    /// `--events` file, `events::to_csv`, each behind `# event = `).
    pub fn event_lines(&self) -> String {
        let rows = to_csv(&self.events());
        let mut lines = rows.lines();
        let columns = lines.next().unwrap_or_default();
        let state = if self.events_complete() {
            "complete"
        } else {
            "incomplete"
        };
        let mut s = format!("# events = {columns} ({state})\n");
        for row in lines {
            s.push_str("# event = ");
            s.push_str(row);
            s.push('\n');
        }
        s
    }

    /// The CLI's `--csv` file: one row per Poincaré sample, the events in its header.
    pub fn bifurcation_csv(&self) -> String {
        self.header() + &self.event_lines() + &bifurcation_rows(&self.points())
    }

    /// The CLI's `-summary.csv` file: motion, period and LLE per column.
    pub fn summary_csv(&self) -> String {
        self.header() + &summary_rows(&self.points(), &self.base, self.spec.param)
    }

    /// The CLI's `--events` file (`events::to_csv`).
    pub fn events_csv(&self) -> String {
        to_csv(&self.events())
    }
}

/// Directions from the page's / URL's name ("up", "down", "both").
pub fn parse_directions(name: &str) -> Option<Vec<Direction>> {
    match name {
        "up" => Some(vec![Direction::Up]),
        "down" => Some(vec![Direction::Down]),
        "both" => Some(vec![Direction::Up, Direction::Down]),
        _ => None,
    }
}

/// The page's / URL's name of a set of directions.
pub fn directions_name(d: &[Direction]) -> &'static str {
    match d {
        [Direction::Up] => "up",
        [Direction::Down] => "down",
        _ => "both",
    }
}

/// The options of a parameter `<select>` (the sweep's parameter, the map's x and y), in
/// [`SweepParam::ALL`]'s order: the CLI's `--param` name as value, "symbol meaning" as text
/// ("Ω mesh frequency ratio").
pub fn param_options() -> Vec<(&'static str, String)> {
    use super::controls::plain;
    SweepParam::ALL
        .iter()
        .map(|p| (p.name(), format!("{} {}", plain(p.symbol()), p.meaning())))
        .collect()
}

/// Axis name of a swept parameter: its meaning and symbol, lengths in units of b_c as on the
/// other charts.
pub fn axis_label(p: SweepParam) -> String {
    use super::controls::{plain, u_label};
    let Some(&c) = p.controls().first() else {
        return format!("{} {}", p.meaning(), plain(p.symbol()));
    };
    let name = match p {
        SweepParam::BothBearings => format!(
            "bearing half clearance {} = {}",
            plain(Control::Bearing1.symbol()),
            plain(Control::Bearing2.symbol())
        ),
        SweepParam::Control(c) => format!("{} {}", c.meaning(), plain(c.symbol())),
        SweepParam::Geometry(_) | SweepParam::Rpm => format!("{} {}", p.meaning(), p.symbol()),
    };
    match c {
        Control::Omega => format!("{name} = {}", plain(c.unit())),
        Control::Zeta => name,
        Control::B | Control::Fe | Control::Bearing1 | Control::Bearing2 => u_label(&name),
    }
}

/// The diagram's short label of an event kind: PD, NS, SN (a fold is a saddle-node), GR, and
/// CH / CR for chaos onset and crisis.
pub fn event_label(kind: EventKind) -> &'static str {
    match kind {
        EventKind::PeriodDoubling => "PD",
        EventKind::NeimarkSacker => "NS",
        EventKind::Fold => "SN",
        EventKind::Grazing => "GR",
        EventKind::ChaosOnset => "CH",
        EventKind::Crisis => "CR",
    }
}

/// One line about an event (the marker's tooltip, the list entry): label, kind, value of the
/// swept parameter, direction, and its detail (multipliers, boundary, exponents or sizes).
pub fn event_text(e: &Event, p: SweepParam) -> String {
    format!(
        "{} {} at {} = {:.4} ({} sweep): {}",
        event_label(e.kind),
        e.kind.name(),
        super::controls::plain(p.symbol()),
        e.value,
        e.direction.name(),
        e.detail
    )
}

/// Coexistence ranges as the page's `data-coexistence` attribute: `[[lo,hi],…]` (JSON).
pub fn coexistence_attr(ranges: &[[f64; 2]]) -> String {
    let parts: Vec<String> = ranges.iter().map(|[a, b]| format!("[{a},{b}]")).collect();
    format!("[{}]", parts.join(","))
}

/// The sweep a page form or link asks for over `base`: `points` a whole number in
/// [`PAGE_SWEEP_POINTS`](crate::model::limits::PAGE_SWEEP_POINTS) (field "points"), then
/// [`SweepSpec::validate`] (fields "from", "to", "points"). `reset`: every value from rest
/// (the paper's protocol, `hcrg bifurcation --reset`) instead of the continuation.
pub fn page_spec(
    param: SweepParam,
    (from, to): (f64, f64),
    points: f64,
    directions: Vec<Direction>,
    reset: bool,
    base: &Controls,
) -> Result<SweepSpec, SweepError> {
    let page = crate::model::limits::PAGE_SWEEP_POINTS;
    if !(points.fract() == 0.0 && page.contains(points)) {
        return Err(SweepError {
            field: "points",
            message: format!("must be a whole number in {page}"),
        });
    }
    let spec = SweepSpec {
        param,
        from,
        to,
        points: points as usize,
        directions,
        reset,
    };
    spec.validate(base)?;
    Ok(spec)
}

/// Event labels that would overlap, grouped: one label per group of events whose marks lie
/// within `width` (canvas px) of the group's first, at the group's mean position, reading the
/// short labels of its kinds joined by "/" and "×n" for n events (`SN`, `CH ×5`, `SN/PD ×2`).
#[derive(Debug, Clone, PartialEq)]
pub struct LabelGroup {
    /// Centre of the label, canvas px.
    pub x: f64,
    /// The label's text.
    pub text: String,
    /// Indices of the grouped events, in x order.
    pub members: Vec<usize>,
}

/// Group the labels of events at canvas positions `marks` (x px, kind) as [`LabelGroup`]s.
pub fn group_labels(marks: &[(f64, EventKind)], width: f64) -> Vec<LabelGroup> {
    let mut order: Vec<usize> = (0..marks.len())
        .filter(|&i| marks[i].0.is_finite())
        .collect();
    order.sort_by(|&a, &b| marks[a].0.total_cmp(&marks[b].0));
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for i in order {
        match groups.last_mut() {
            Some(g) if marks[i].0 - marks[g[0]].0 < width => g.push(i),
            _ => groups.push(vec![i]),
        }
    }
    groups
        .into_iter()
        .map(|members| {
            let mut kinds: Vec<&str> = Vec::new();
            for &i in &members {
                let l = event_label(marks[i].1);
                if !kinds.contains(&l) {
                    kinds.push(l);
                }
            }
            let n = members.len();
            let text = if n == 1 {
                kinds.join("/")
            } else {
                format!("{} ×{n}", kinds.join("/"))
            };
            let x = members.iter().map(|&i| marks[i].0).sum::<f64>() / n as f64;
            LabelGroup { x, text, members }
        })
        .collect()
}
