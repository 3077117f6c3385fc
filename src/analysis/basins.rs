//! Basins of attraction in the plane of starts (u0, u0') at τ = 0 with the bearings at rest
//! (y = y' = 0), so (0, 0) is the rest start; basin fractions along a parameter; and how big a
//! kick an orbit survives.
//!
//! **Method** (in the spirit of Attractors.jl's recurrence test). A *catalogue* of attractors
//! is found first from a fixed set of seed starts ([`seed_starts`]: the rest start and a
//! coarse grid of the box), each run through the full transient and the product's
//! classification ([`point::analyse`](super::point::analyse), the exponent of non-periodic
//! motion converged as `hcrg classify` does; a seed recognised by recurrence on the first
//! seed's attractor is that attractor). Every other start is integrated period by period
//! (several starts at once on SIMD lanes, refilled as starts finish) and stops as soon as its
//! section points at τ = 0 mod T land within a tolerance ([`recognition_tolerance`]) of one
//! catalogue attractor's section points for [`RECURRENCE_HITS`] consecutive periods (more for
//! longer orbits), or as soon as it lies in a stable orbit's capture region ([`capture`]: a
//! sublevel set of the orbit's Lyapunov form that the map was seen to shrink) and shrinks
//! there as the region promises. A start not recognised within the window's transient is run
//! again from its start through the full transient and classification ([`classify_start`])
//! and matched to the catalogue ([`same_attractor`]); an attractor no seed found is kept as found.
//!
//! Every start's outcome depends on that start alone (the catalogue is the same for every
//! row), so the plane is the same for any number of threads or shards.

use serde::{Deserialize, Serialize};

use crate::integrate::lanes::{Backend, LaneSet};
use crate::model::{Controls, GearPairParams, GearSystem, State, REST};

use super::classify::Motion;
use super::continuation::orbit_profile;
use super::lyapunov::SINGLE_POINT;
use super::point::{analyse, converge_exponent, PointAnalysis};
use super::shooting::newton_orbit;
use super::steady::sane;
use super::sweep::{grid, SweepParam};
use super::Window;

/// Most starts one plane (or one fractions value) may have: 4 million, as a map's pixels.
pub const MAX_STARTS: usize = 4_000_000;

/// Largest |u0| or |u0'| of a start: far beyond any orbit of the model (u is in units of b_c).
pub const MAX_START: f64 = 1e3;

/// Seed starts per side of the box ([`seed_starts`]): a 5 × 5 grid beside the rest start.
pub const SEED_GRID: usize = 5;

/// A seed after the first is run by recurrence for at most this fraction (1/n) of the
/// transient before it is analysed in full ([`catalogue`]).
const SEED_PATIENCE: usize = 3;

/// Consecutive section points near one attractor that recognise a start on it (at least;
/// a period-n orbit needs 2n).
pub const RECURRENCE_HITS: usize = 10;

/// A section point is near a periodic attractor when it lies within this fraction of
/// (1 + the attractor's largest coordinate) of one of its section points in every coordinate,
/// and within a tenth of the distance to every other known orbit ([`recognition_tolerance`]).
pub const PERIODIC_TOLERANCE: f64 = 1e-3;

/// A section point is near a non-periodic attractor when it lies within this fraction of the
/// attractor's spread of one of its [`NONPERIODIC_POINTS`] section points.
pub const NONPERIODIC_TOLERANCE: f64 = 0.02;

/// Section points kept of a non-periodic attractor for recognition.
pub const NONPERIODIC_POINTS: usize = 400;

/// Starts integrated side by side on lanes (a multiple of every backend's width).
const LANE_STARTS: usize = 16;

/// Starts per parallel job.
const CHUNK_STARTS: usize = 64;

/// u ranges of two attractors of the same kind agree within this fraction of
/// (1 + their spread) when they are the same attractor ([`same_attractor`]): periodic orbits
/// (the u range of the converged orbit).
const SAME_PERIODIC: f64 = 1e-3;

/// The same for non-periodic attractors (u ranges over finite windows).
const SAME_NONPERIODIC: f64 = 0.05;

/// The span above the basin's value over which the orbit branch is continued to find the
/// saddle ([`saddle`]).
pub const SADDLE_SPAN: f64 = 0.25;

/// An input of a basins run, named in messages by its CLI flag ([`BasinField::flag`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BasinField {
    /// The box's first u0 (`--u-from`).
    UFrom,
    /// The box's last u0 (`--u-to`).
    UTo,
    /// Starts along u0 (`--nu`).
    Nu,
    /// The box's first u0' (`--du-from`).
    DuFrom,
    /// The box's last u0' (`--du-to`).
    DuTo,
    /// Starts along u0' (`--ndu`).
    Ndu,
    /// The parameter of a fractions run (`--param`).
    Param,
    /// Its first value (`--from`).
    From,
    /// Its last value (`--to`).
    To,
    /// Its number of values (`--points`).
    Points,
    /// Seeded starts per value (`--samples`).
    Samples,
}

impl BasinField {
    /// The CLI flag that sets it.
    pub fn flag(self) -> &'static str {
        match self {
            BasinField::UFrom => "--u-from",
            BasinField::UTo => "--u-to",
            BasinField::Nu => "--nu",
            BasinField::DuFrom => "--du-from",
            BasinField::DuTo => "--du-to",
            BasinField::Ndu => "--ndu",
            BasinField::Param => "--param",
            BasinField::From => "--from",
            BasinField::To => "--to",
            BasinField::Points => "--points",
            BasinField::Samples => "--samples",
        }
    }
}

/// A basins input out of range, shown as `--flag: message`.
#[derive(Debug, Clone, PartialEq)]
pub struct BasinError {
    /// The input to change.
    pub field: BasinField,
    /// What is wrong with it.
    pub message: String,
}

impl std::fmt::Display for BasinError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.field.flag(), self.message)
    }
}

impl std::error::Error for BasinError {}

fn error<T>(field: BasinField, message: String) -> Result<T, BasinError> {
    Err(BasinError { field, message })
}

/// `count` equally spaced values over [from, to].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Span {
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values.
    pub count: usize,
}

impl Span {
    /// The values, ascending ([`grid`]).
    pub fn values(&self) -> Vec<f64> {
        grid(self.from, self.to, self.count)
    }
}

/// The box of starts: u0 along x, u0' along y (one row per u0').
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Plane {
    /// u0 values.
    pub u: Span,
    /// u0' values (rows).
    pub du: Span,
}

fn check_span(span: &Span, fields: [BasinField; 3], bound: f64) -> Result<(), BasinError> {
    let [from, to, count] = fields;
    if span.count == 0 {
        return error(count, "must be at least 1, got 0".into());
    }
    for (field, v) in [(from, span.from), (to, span.to)] {
        if !v.is_finite() {
            return error(field, format!("must be a finite number, got {v}"));
        }
        if v.abs() > bound {
            return error(field, format!("must be within ±{bound}, got {v}"));
        }
    }
    if span.from >= span.to {
        return error(
            from,
            format!(
                "need {} < {}, got {} and {}",
                from.flag(),
                to.flag(),
                span.from,
                span.to
            ),
        );
    }
    Ok(())
}

impl Plane {
    /// Check both spans (counts ≥ 1, finite ends in order within ±[`MAX_START`]) and the
    /// number of starts (at most [`MAX_STARTS`]).
    pub fn validate(&self) -> Result<(), BasinError> {
        use BasinField::*;
        check_span(&self.u, [UFrom, UTo, Nu], MAX_START)?;
        check_span(&self.du, [DuFrom, DuTo, Ndu], MAX_START)?;
        let n = self.u.count.saturating_mul(self.du.count);
        if n > MAX_STARTS {
            return error(
                Nu,
                format!(
                    "--nu {} x --ndu {} = {n} starts, more than {MAX_STARTS}",
                    self.u.count, self.du.count
                ),
            );
        }
        Ok(())
    }
}

/// The state of the start (u0, u0') at τ = 0: the bearings at rest, y = y' = 0.
pub fn start_state(u0: f64, du0: f64) -> State {
    let mut x = REST;
    x[2] = u0;
    x[5] = du0;
    x
}

/// The seed starts of a box: the rest start first, then a `SEED_GRID` × `SEED_GRID` grid of
/// the box (rows of u0', each in ascending u0).
pub fn seed_starts(plane: &Plane, per_side: usize) -> Vec<State> {
    let us = grid(plane.u.from, plane.u.to, per_side);
    let dus = grid(plane.du.from, plane.du.to, per_side);
    let mut out = vec![REST];
    for du in &dus {
        out.extend(us.iter().map(|u| start_state(*u, *du)));
    }
    out
}

/// One attractor of a basins run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Attractor {
    /// Its motion, as the product classifies it.
    pub motion: Motion,
    /// Least u: over the orbit for a confirmed periodic orbit, over the sampled window
    /// otherwise (NaN when diverged).
    pub u_min: f64,
    /// Greatest u (as `u_min`).
    pub u_max: f64,
    /// Its section points used for recognition (an orbit's n points; a non-periodic
    /// attractor's [`NONPERIODIC_POINTS`]).
    pub section: Vec<State>,
    /// A point of the orbit on the section when the orbit is confirmed by shooting.
    pub orbit: Option<State>,
    /// The smallest kick that sends it to another attractor (periodic attractors of a run
    /// with more than one attractor).
    pub kick: Option<Kick>,
}

impl Attractor {
    /// The attractor a full analysis `a` of `sys` reached.
    pub fn of_analysis(sys: &GearSystem, a: &PointAnalysis) -> Self {
        let (u_min, u_max) = (a.run.u_min, a.run.u_max);
        match (a.motion, &a.orbit) {
            (Motion::Diverged, _) => Attractor {
                motion: Motion::Diverged,
                u_min: f64::NAN,
                u_max: f64::NAN,
                section: Vec::new(),
                orbit: None,
                kick: None,
            },
            (Motion::Periodic(n), Some(o)) => {
                let p = orbit_profile(sys, &o.state, n as usize);
                Attractor {
                    motion: a.motion,
                    u_min: p.extrema.min[2],
                    u_max: p.extrema.max[2],
                    section: p.points,
                    orbit: Some(o.state),
                    kick: None,
                }
            }
            (Motion::Periodic(n), None) => {
                let k = a.run.poincare.len().saturating_sub(n as usize);
                Attractor {
                    motion: a.motion,
                    u_min,
                    u_max,
                    section: a.run.poincare[k..].to_vec(),
                    orbit: None,
                    kick: None,
                }
            }
            _ => {
                let mut section = a.run.poincare.clone();
                let mut x = a.final_state;
                let mut map = super::steady::PeriodMap::new(sys, super::steady::Integrator::Rk4);
                while section.len() < NONPERIODIC_POINTS && sane(&x) {
                    let _ =
                        map.advance(&mut x, None, super::steady::Sampling::PeriodEnd, |_, _| {});
                    section.push(x);
                }
                Attractor {
                    motion: a.motion,
                    u_min,
                    u_max,
                    section,
                    orbit: None,
                    kick: None,
                }
            }
        }
    }

    /// The (u, u') of its first section point (NaN when diverged).
    pub fn section_point(&self) -> [f64; 2] {
        self.section.first().map_or([f64::NAN; 2], |p| [p[2], p[5]])
    }
}

/// Kinds that may be one attractor: the same period, both non-periodic, or both diverged.
fn same_kind(a: Motion, b: Motion) -> bool {
    match (a, b) {
        (Motion::Periodic(m), Motion::Periodic(n)) => m == n,
        (Motion::Diverged, Motion::Diverged) => true,
        (Motion::Periodic(_), _) | (_, Motion::Periodic(_)) => false,
        (Motion::Diverged, _) | (_, Motion::Diverged) => false,
        _ => true,
    }
}

/// Whether two attractors, described by their motion and u range, are one: the same kind
/// (the same period; quasi-periodic and chaotic count as one kind, as the exponent of a
/// finite window may name the same set either way) and u ranges within `SAME_PERIODIC` (orbits)
/// or `SAME_NONPERIODIC` (other motion) of (1 + their spread). This is the rule the
/// catalogue, the found attractors and the merge of shards all use.
pub fn same_attractor(a: (Motion, f64, f64), b: (Motion, f64, f64)) -> bool {
    if !same_kind(a.0, b.0) {
        return false;
    }
    if a.0 == Motion::Diverged {
        return true;
    }
    let rel = if a.0.period().is_some() {
        SAME_PERIODIC
    } else {
        SAME_NONPERIODIC
    };
    let spread = (a.2 - a.1).abs().max((b.2 - b.1).abs());
    let tol = rel * (1.0 + spread);
    (a.1 - b.1).abs() <= tol && (a.2 - b.2).abs() <= tol
}

fn key(a: &Attractor) -> (Motion, f64, f64) {
    (a.motion, a.u_min, a.u_max)
}

fn sup_distance(a: &State, b: &State) -> f64 {
    (0..6).map(|d| (a[d] - b[d]).abs()).fold(0.0, f64::max)
}

fn nearest(section: &[State], x: &State) -> f64 {
    section
        .iter()
        .map(|p| sup_distance(p, x))
        .fold(f64::INFINITY, f64::min)
}

/// The recognition tolerance of `catalogue[i]` (∞-norm on the section): for a periodic
/// attractor [`PERIODIC_TOLERANCE`] × (1 + its largest coordinate), at most a tenth of the
/// distance from its points to every other attractor's points and to `others` (e.g. the
/// saddle's); for a non-periodic one [`NONPERIODIC_TOLERANCE`] × its spread; 0 (never
/// recognised) when diverged.
pub fn recognition_tolerance(catalogue: &[Attractor], i: usize, others: &[State]) -> f64 {
    let a = &catalogue[i];
    if a.section.is_empty() {
        return 0.0;
    }
    let scale = a
        .section
        .iter()
        .flat_map(|p| p.iter())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let mut tol = if a.motion.period().is_some() {
        PERIODIC_TOLERANCE * (1.0 + scale)
    } else {
        let spread = (0..6)
            .map(|d| {
                let (lo, hi) = a
                    .section
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |r, p| {
                        (r.0.min(p[d]), r.1.max(p[d]))
                    });
                hi - lo
            })
            .fold(0.0, f64::max);
        NONPERIODIC_TOLERANCE * spread + PERIODIC_TOLERANCE * (1.0 + scale)
    };
    let other_points = catalogue
        .iter()
        .enumerate()
        .filter(|(j, _)| *j != i)
        .flat_map(|(_, b)| b.section.iter())
        .chain(others);
    for q in other_points {
        tol = tol.min(0.1 * nearest(&a.section, q));
    }
    tol
}

/// What recognition needs of a catalogue: each attractor's section, tolerance and the
/// consecutive hits that recognise it.
#[derive(Debug, Clone)]
pub struct Recogniser {
    /// The attractors.
    pub catalogue: Vec<Attractor>,
    tolerances: Vec<f64>,
    hits: Vec<usize>,
    /// The capture region of each confirmed stable orbit ([`capture`]).
    pub captures: Vec<Option<Capture>>,
    /// Periods a start may run before it is given the full transient instead.
    pub max_periods: usize,
}

impl Recogniser {
    /// The recogniser of `catalogue` on `sys`, other known orbit points `others` (the
    /// saddle's) narrowing the tolerances and capture regions, a start running at most
    /// `max_periods` periods.
    pub fn new(
        sys: &GearSystem,
        catalogue: Vec<Attractor>,
        others: &[State],
        max_periods: usize,
    ) -> Self {
        let tolerances = (0..catalogue.len())
            .map(|i| recognition_tolerance(&catalogue, i, others))
            .collect();
        let captures = (0..catalogue.len())
            .map(|i| {
                let a = &catalogue[i];
                // A confirmed orbit's section is its orbit profile's n points.
                if a.orbit.is_none() || a.motion.period().is_none() {
                    return None;
                }
                let away: Vec<State> = catalogue
                    .iter()
                    .enumerate()
                    .filter(|(j, _)| *j != i)
                    .flat_map(|(_, b)| b.section.iter().copied())
                    .chain(others.iter().copied())
                    .collect();
                capture(sys, &a.section, &away)
            })
            .collect();
        let hits = catalogue
            .iter()
            .map(|a| match a.motion {
                Motion::Periodic(n) => RECURRENCE_HITS.max(2 * n as usize),
                _ => 3 * RECURRENCE_HITS,
            })
            .collect();
        Self {
            catalogue,
            tolerances,
            hits,
            captures,
            max_periods,
        }
    }

    /// The attractor whose section `x` lies near, if any (the nearest, relative to its
    /// tolerance).
    pub fn near(&self, x: &State) -> Option<usize> {
        let mut best: Option<(usize, f64)> = None;
        for (i, a) in self.catalogue.iter().enumerate() {
            let tol = self.tolerances[i];
            if tol <= 0.0 {
                continue;
            }
            let d = nearest(&a.section, x) / tol;
            if d <= 1.0 && best.is_none_or(|(_, b)| d < b) {
                best = Some((i, d));
            }
        }
        best.map(|(i, _)| i)
    }

    /// The capture region that holds `x`: (attractor, section point, V), if any.
    fn captured(&self, x: &State) -> Option<(usize, usize, f64)> {
        self.captures.iter().enumerate().find_map(|(i, c)| {
            let (k, v) = c.as_ref()?.enters(x)?;
            Some((i, k, v))
        })
    }
}

/// Where a start ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// On catalogue attractor `i`.
    Known(usize),
    /// On an attractor no seed found (its own full analysis).
    Found(Attractor),
}

/// A recurrence run's progress for one start.
#[derive(Debug, Clone, Copy)]
struct Track {
    periods: usize,
    candidate: usize,
    hits: usize,
    /// Inside a capture region: (attractor, section point, V, the period of the next return
    /// to that point, confirmations so far).
    inside: Option<(usize, usize, f64, usize, usize)>,
}

impl Track {
    /// Follow a capture: `Some(i)` once the start is confirmed in attractor `i`'s region.
    fn follow_capture(&mut self, rec: &Recogniser, x: &State) -> Option<usize> {
        if let Some((i, k, v, due, confirmed)) = self.inside {
            if self.periods < due {
                return None;
            }
            let Some(c) = rec.captures[i].as_ref() else {
                self.inside = None;
                return None;
            };
            let w = c.value(k, x);
            if w <= c.ratio[k] * v {
                if confirmed + 1 >= CAPTURE_CONFIRMATIONS {
                    return Some(i);
                }
                self.inside = Some((i, k, w, due + c.periods, confirmed + 1));
                return None;
            }
            self.inside = None;
        }
        if let Some((i, k, v)) = rec.captured(x) {
            let n = rec.captures[i].as_ref().map_or(1, |c| c.periods);
            self.inside = Some((i, k, v, self.periods + n, 0));
        }
        None
    }
}

/// Recognise `starts` by recurrence on lanes: `Some(i)` for a start recognised on catalogue
/// attractor `i`, `None` for one that was not within `max_periods` (or left every sane bound).
pub fn recognise(sys: &GearSystem, rec: &Recogniser, starts: &[State]) -> Vec<Option<usize>> {
    let mut out = vec![None; starts.len()];
    if starts.is_empty() {
        return out;
    }
    let lanes = LANE_STARTS.min(starts.len().next_multiple_of(Backend::best().width()));
    let members = vec![sys; lanes];
    let Ok(set) = LaneSet::new(&members) else {
        return out;
    };
    let mut xs = vec![REST; lanes];
    let mut slot: Vec<Option<(usize, Track)>> = vec![None; lanes];
    let mut next = 0;
    let fresh = Track {
        periods: 0,
        candidate: usize::MAX,
        hits: 0,
        inside: None,
    };
    for l in 0..lanes {
        if next < starts.len() {
            xs[l] = starts[next];
            slot[l] = Some((next, fresh));
            next += 1;
        }
    }
    while slot.iter().any(Option::is_some) {
        if set.period(&mut xs, None).is_err() {
            return out;
        }
        for l in 0..lanes {
            let Some((i, mut t)) = slot[l] else { continue };
            t.periods += 1;
            let done = if !sane(&xs[l]) {
                true
            } else {
                match rec.near(&xs[l]) {
                    Some(j) if j == t.candidate => t.hits += 1,
                    Some(j) => {
                        t.candidate = j;
                        t.hits = 1;
                    }
                    None => t.hits = 0,
                }
                let captured = t.follow_capture(rec, &xs[l]);
                if t.hits > 0 && t.hits >= rec.hits[t.candidate] {
                    out[i] = Some(t.candidate);
                    true
                } else if let Some(j) = captured {
                    out[i] = Some(j);
                    true
                } else {
                    t.periods >= rec.max_periods
                }
            };
            if done {
                if next < starts.len() {
                    xs[l] = starts[next];
                    slot[l] = Some((next, fresh));
                    next += 1;
                } else {
                    slot[l] = None;
                    xs[l] = REST;
                }
            } else {
                slot[l] = Some((i, t));
            }
        }
    }
    out
}

/// The full analysis from `start` (the transient and classification `hcrg classify` runs,
/// the exponent of non-periodic motion converged) as an attractor.
pub fn analyse_start(sys: &GearSystem, window: &Window, start: &State) -> Attractor {
    let mut a = analyse(sys, *start, window, false);
    converge_exponent(sys, &mut a, &SINGLE_POINT);
    Attractor::of_analysis(sys, &a)
}

/// The outcome of `start` by the full transient alone: its [`analyse_start`] attractor,
/// matched to the catalogue ([`same_attractor`]).
pub fn classify_start(
    sys: &GearSystem,
    window: &Window,
    catalogue: &[Attractor],
    start: &State,
) -> Outcome {
    let found = analyse_start(sys, window, start);
    match catalogue
        .iter()
        .position(|c| same_attractor(key(c), key(&found)))
    {
        Some(i) => Outcome::Known(i),
        None => Outcome::Found(found),
    }
}

/// Map `f` over `items` on all cores natively (rayon) and in order on wasm32, in chunks of
/// `chunk`; the results in order.
fn par_chunks<T: Sync, R: Send>(
    items: &[T],
    chunk: usize,
    f: impl Fn(&[T]) -> Vec<R> + Sync,
) -> Vec<R> {
    #[cfg(not(target_arch = "wasm32"))]
    let parts: Vec<Vec<R>> = {
        use rayon::prelude::*;
        items.par_chunks(chunk.max(1)).map(&f).collect()
    };
    #[cfg(target_arch = "wasm32")]
    let parts: Vec<Vec<R>> = items.chunks(chunk.max(1)).map(&f).collect();
    parts.into_iter().flatten().collect()
}

/// The outcomes of `starts`: recurrence on lanes ([`recognise`]), else the full transient
/// ([`classify_start`]); on all cores natively.
pub fn label_starts(
    sys: &GearSystem,
    window: &Window,
    rec: &Recogniser,
    starts: &[State],
) -> Vec<Outcome> {
    label_starts_observed(sys, window, rec, starts, &|_| {})
}

/// [`label_starts`] with `progress(n)` called as each chunk of `n` starts is labelled (from
/// any thread).
pub fn label_starts_observed(
    sys: &GearSystem,
    window: &Window,
    rec: &Recogniser,
    starts: &[State],
    progress: &(dyn Fn(usize) + Sync),
) -> Vec<Outcome> {
    par_chunks(starts, CHUNK_STARTS, |chunk| {
        let out = recognise(sys, rec, chunk)
            .into_iter()
            .zip(chunk)
            .map(|(r, s)| match r {
                Some(i) => Outcome::Known(i),
                None => classify_start(sys, window, &rec.catalogue, s),
            })
            .collect();
        progress(chunk.len());
        out
    })
}

/// The catalogue of `seeds`: each seed's [`analyse_start`] attractor, kept when no earlier
/// one is the same ([`same_attractor`]); in seed order, so the rest start's attractor is
/// first when the rest start is the first seed. The first seed is analysed alone; the others
/// are first run by recurrence against its attractor ([`recognise`]), and only those not
/// recognised on it are analysed (a recognised seed's attractor is the first one, which the
/// catalogue already holds).
pub fn catalogue(sys: &GearSystem, window: &Window, seeds: &[State]) -> Vec<Attractor> {
    let Some((first, rest)) = seeds.split_first() else {
        return Vec::new();
    };
    let mut out = vec![analyse_start(sys, window, first)];
    let patience = (window.transient_periods as usize / SEED_PATIENCE).max(1);
    let rec = Recogniser::new(sys, out.clone(), &[], patience);
    let known = par_chunks(rest, CHUNK_STARTS, |chunk| recognise(sys, &rec, chunk));
    let unknown: Vec<State> = rest
        .iter()
        .zip(&known)
        .filter(|(_, k)| k.is_none())
        .map(|(s, _)| *s)
        .collect();
    let found = par_chunks(&unknown, 1, |s| vec![analyse_start(sys, window, &s[0])]);
    for a in found {
        if !out.iter().any(|c| same_attractor(key(c), key(&a))) {
            out.push(a);
        }
    }
    out
}

/// Whether an outcome is on catalogue attractor `i`.
fn is(outcome: &Outcome, i: usize) -> bool {
    matches!(outcome, Outcome::Known(j) if *j == i)
}

/// The unstable period-n orbit between two coexisting orbits at Ω = `value` (a saddle), from
/// the orbit branch ([`super::gear_branch::orbit_branches`]) continued from each confirmed
/// orbit of `catalogue` over [value, value + [`SADDLE_SPAN`]] (through its fold back to
/// `value`): the unstable branch point nearest `value`, corrected at `value` by Newton.
/// `None` when no branch comes back unstable (one attractor, or a fold outside the span).
pub fn saddle(
    params: &GearPairParams,
    base: &Controls,
    window: &Window,
    catalogue: &[Attractor],
) -> Option<Saddle> {
    use super::gear_branch::{orbit_branches, BranchSpec};
    let sys = GearSystem::from_controls(params, base, window.steps_per_period as usize).ok()?;
    let value = base.omega;
    let to = (value + SADDLE_SPAN).min(crate::model::Control::Omega.range().high);
    if to <= value {
        return None;
    }
    for a in catalogue {
        let (Some(x0), Some(n)) = (a.orbit, a.motion.period()) else {
            continue;
        };
        let spec = BranchSpec {
            x0: Some(x0),
            ..BranchSpec::new(SweepParam::Omega, value, to)
        };
        let Ok(r) = orbit_branches(params, base, window, &spec) else {
            continue;
        };
        let near = r
            .rows
            .iter()
            .filter(|row| !row.stable && row.period == n as usize && row.branch == 1)
            .min_by(|a, b| (a.value - value).abs().total_cmp(&(b.value - value).abs()));
        if let Some(row) = near {
            if let Some(o) = newton_orbit(&sys, &row.state, n as usize, 20) {
                if !o.is_stable() {
                    return Some(Saddle {
                        state: o.state,
                        period: n as usize,
                    });
                }
            }
        }
    }
    None
}

/// The unstable orbit between two coexisting orbits ([`saddle`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Saddle {
    /// Its state on the section τ = 0 mod T.
    pub state: State,
    /// Its period in mesh periods.
    pub period: usize,
}

/// A whole basins plane (or the rows of one shard of it).
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneResult {
    /// The catalogue (with kicks when more than one attractor coexists).
    pub catalogue: Vec<Attractor>,
    /// Seed starts the catalogue came from.
    pub seeds: usize,
    /// The saddle orbit, when found.
    pub saddle: Option<Saddle>,
    /// The rows asked for (u0' indices, ascending), each in ascending u0.
    pub rows: Vec<usize>,
    /// Each start's attractor, rows after rows.
    pub starts: Vec<RowAttractor>,
}

/// What every start of a plane is labelled against (the same in every shard).
#[derive(Debug, Clone)]
pub struct Prepared {
    /// The system at the plane's controls.
    pub sys: GearSystem,
    /// The catalogue (with kicks) and its tolerances.
    pub recogniser: Recogniser,
    /// The saddle orbit, when found.
    pub saddle: Option<Saddle>,
    /// Seed starts the catalogue came from.
    pub seeds: usize,
}

/// The catalogue, saddle, kicks and recogniser of a plane at `base` (shared by every shard).
pub fn prepare(
    params: &GearPairParams,
    base: &Controls,
    window: &Window,
    plane: &Plane,
) -> Result<Prepared, String> {
    window.validate().map_err(|e| format!("window: {e}"))?;
    base.validate().map_err(|e| e.message())?;
    let sys = GearSystem::from_controls(params, base, window.steps_per_period as usize)
        .map_err(|e| e.to_string())?;
    let seeds = seed_starts(plane, SEED_GRID);
    let cat = catalogue(&sys, window, &seeds);
    let saddle = if cat.len() > 1 {
        saddle(params, base, window, &cat)
    } else {
        None
    };
    let others: Vec<State> = saddle.iter().map(|s| s.state).collect();
    let mut rec = Recogniser::new(&sys, cat, &others, window.transient_periods as usize);
    if rec.catalogue.len() > 1 {
        let kicks: Vec<Option<Kick>> = (0..rec.catalogue.len())
            .map(|i| kick(&sys, window, &rec, i))
            .collect();
        for (a, k) in rec.catalogue.iter_mut().zip(kicks) {
            a.kick = k;
        }
    }
    Ok(Prepared {
        sys,
        recogniser: rec,
        saddle,
        seeds: seeds.len(),
    })
}

/// Solve the rows `rows` (u0' indices) of a basins plane: the catalogue from the seeds, the
/// saddle and the kicks ([`prepare`]), then every start's outcome ([`label_rows`]);
/// `progress(n)` is called as each chunk of `n` starts is labelled.
pub fn solve_plane(
    params: &GearPairParams,
    base: &Controls,
    window: &Window,
    plane: &Plane,
    rows: &[usize],
    progress: impl Fn(usize) + Sync,
) -> Result<PlaneResult, String> {
    plane.validate().map_err(|e| e.to_string())?;
    let prepared = prepare(params, base, window, plane)?;
    label_rows(&prepared, window, plane, rows, progress)
}

/// Label the rows `rows` (u0' indices) of `plane` against `prepared` (the [`prepare`] of the
/// same controls, window and box): [`solve_plane`] after its preparation. A plane spread over
/// several workers prepares once per worker and labels its rows here; since the preparation
/// depends on the box and not on the counts, every row is labelled as [`solve_plane`] labels
/// it.
pub fn label_rows(
    prepared: &Prepared,
    window: &Window,
    plane: &Plane,
    rows: &[usize],
    progress: impl Fn(usize) + Sync,
) -> Result<PlaneResult, String> {
    plane.validate().map_err(|e| e.to_string())?;
    let rec = &prepared.recogniser;
    let us = plane.u.values();
    let dus = plane.du.values();
    let mut starts = Vec::with_capacity(rows.len() * us.len());
    for r in rows {
        let du = *dus
            .get(*r)
            .ok_or_else(|| format!("row {r} is outside the plane's {} rows", dus.len()))?;
        starts.extend(us.iter().map(|u| start_state(*u, du)));
    }
    let outcomes = label_starts_observed(&prepared.sys, window, rec, &starts, &progress);
    Ok(PlaneResult {
        starts: outcomes
            .iter()
            .map(|o| RowAttractor::of(o, &rec.catalogue))
            .collect(),
        catalogue: rec.catalogue.clone(),
        seeds: prepared.seeds,
        saddle: prepared.saddle,
        rows: rows.to_vec(),
    })
}

mod capture;
mod fractions;
mod kick;
mod numbering;
pub use capture::*;
pub use fractions::*;
pub use kick::*;
pub use numbering::*;
