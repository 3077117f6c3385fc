//! Bifurcation events along a continued sweep, each refined in the swept parameter:
//!
//! - `fold`: the followed periodic orbit ends at a turning point of its branch. Where the
//!   sweep's Newton continuation loses the orbit, a short pseudo-arclength continuation from the
//!   last orbit found ([`fold_on_branch`], [`super::branch`]) follows it to its turning point
//!   (a multiplier at +1 there); the fold is that turning point, whatever the grid;
//! - `period-doubling`: a real multiplier passes −1;
//! - `neimark-sacker`: a complex pair passes |μ| = 1 (the paper's "Hopf bifurcation");
//! - `grazing`: the orbit touches a clearance boundary. The vector field is continuous there, so
//!   the multipliers pass grazing without a sign; the monitors are the extremes of each boundary
//!   coordinate over the orbit: min u − b (tooth separation begins), min u + b (back-flank
//!   contact begins), max ȳ_i − b̄_i and min ȳ_i + b̄_i (bearing i's clearance closes);
//! - `chaos-onset`: the converged exponent (as `classify` reports it, with its error bar) goes
//!   from below zero to above zero, each beyond its error bar; a flip of the window estimate
//!   inside the error bar is not an event;
//! - `crisis`: a chaotic attractor's size on the section jumps by [`CRISIS_RATIO`] (chaotic on
//!   both sides); an orbit that ends is never a crisis.
//!
//! Events other than folds are refined by bisection to [`REFINE_TOLERANCE`].

use std::fmt;

use serde::{Deserialize, Serialize};

use super::branch::{continue_branch, Bifurcation, ContinuationOptions, SectionMap};
use super::classify::Motion;
use super::continuation::{
    continue_orbit, orbit_points, solve_after, solve_value, Branch, BranchPoint, Carry, Fallback,
    Family, OrbitSeed,
};
use super::gear_branch::GearSection;
use super::lyapunov::{ExponentSum, SINGLE_POINT};
use super::point::{converged_exponent_from, converged_exponents_from};
use super::shooting::{multipliers_of, PeriodicOrbit};
use super::sweep::{Direction, SweepRunError};
use super::Window;
use crate::model::{DimensionlessSystem, GearSystem};

/// Width in the swept parameter to which an event is refined.
pub const REFINE_TOLERANCE: f64 = 1e-4;

/// A chaotic attractor whose section size changes by this factor between neighbouring values
/// has gone through a crisis.
pub const CRISIS_RATIO: f64 = 1.5;

/// A multiplier with |im| below this is real.
const REAL: f64 = 1e-9;

/// The kind of a bifurcation event; `name` is the CSV's spelling.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EventKind {
    /// A periodic branch ends (real multiplier through +1, or no orbit nearby) and the sweep
    /// jumps.
    Fold,
    /// A real multiplier through −1.
    PeriodDoubling,
    /// A complex pair through |μ| = 1.
    NeimarkSacker,
    /// The orbit touches a clearance boundary ([`Boundary`]).
    Grazing,
    /// The motion turns chaotic.
    ChaosOnset,
    /// A chaotic attractor's size jumps.
    Crisis,
}

impl EventKind {
    /// `fold`, `period-doubling`, `neimark-sacker`, `grazing`, `chaos-onset`, `crisis`.
    pub fn name(&self) -> &'static str {
        match self {
            EventKind::Fold => "fold",
            EventKind::PeriodDoubling => "period-doubling",
            EventKind::NeimarkSacker => "neimark-sacker",
            EventKind::Grazing => "grazing",
            EventKind::ChaosOnset => "chaos-onset",
            EventKind::Crisis => "crisis",
        }
    }
}

/// A clearance boundary an orbit can graze.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Boundary {
    /// min u = b: tooth separation begins (or ends).
    ToothSeparation,
    /// min u = −b: back-flank contact begins (or ends).
    BackFlank,
    /// max ȳ_i = +b̄_i: bearing i's clearance closes on its positive side.
    BearingUpper {
        /// Bearing 1 or 2.
        bearing: u8,
    },
    /// min ȳ_i = −b̄_i: bearing i's clearance closes on its negative side.
    BearingLower {
        /// Bearing 1 or 2.
        bearing: u8,
    },
}

impl Boundary {
    /// All monitored boundaries.
    pub const ALL: [Boundary; 6] = [
        Boundary::ToothSeparation,
        Boundary::BackFlank,
        Boundary::BearingUpper { bearing: 1 },
        Boundary::BearingLower { bearing: 1 },
        Boundary::BearingUpper { bearing: 2 },
        Boundary::BearingLower { bearing: 2 },
    ];

    /// The monitor over an orbit's extremes: its sign says on which side of the boundary the
    /// orbit's extreme lies (positive = clear of it for the tooth boundaries, inside the
    /// clearance for the bearings).
    pub fn monitor(&self, c: &DimensionlessSystem, ext: &super::continuation::Extrema) -> f64 {
        match *self {
            Boundary::ToothSeparation => ext.min[2] - c.backlash,
            Boundary::BackFlank => ext.min[2] + c.backlash,
            Boundary::BearingUpper { bearing } => {
                c.bearing_clearance[bearing as usize - 1] - ext.max[bearing as usize - 1]
            }
            Boundary::BearingLower { bearing } => {
                ext.min[bearing as usize - 1] + c.bearing_clearance[bearing as usize - 1]
            }
        }
    }
}

impl fmt::Display for Boundary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Boundary::ToothSeparation => write!(f, "min u = b (tooth separation)"),
            Boundary::BackFlank => write!(f, "min u = -b (back-flank contact)"),
            Boundary::BearingUpper { bearing } => write!(f, "max y{bearing} = +b{bearing}"),
            Boundary::BearingLower { bearing } => write!(f, "min y{bearing} = -b{bearing}"),
        }
    }
}

/// What an event is about.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Detail {
    /// The critical Floquet multipliers [re, im] at the refined value.
    Multipliers(Vec<[f64; 2]>),
    /// The boundary grazed.
    Boundary(Boundary),
    /// The converged exponent per τ and its error bar, [rate, error], on either side (chaos
    /// onset).
    Exponents([[f64; 2]; 2]),
    /// The section size on either side (crisis).
    Sizes([f64; 2]),
}

impl fmt::Display for Detail {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Detail::Multipliers(m) => {
                let parts: Vec<String> = m
                    .iter()
                    .map(|z| format!("{:.5}{:+.5}i", z[0], z[1]))
                    .collect();
                write!(f, "mu = {}", parts.join(" "))
            }
            Detail::Boundary(b) => write!(f, "{b}"),
            Detail::Exponents([[a, ea], [b, eb]]) => {
                write!(f, "lle {a:.5} ± {ea:.5} -> {b:.5} ± {eb:.5}")
            }
            Detail::Sizes([a, b]) => write!(f, "size {a:.4} -> {b:.4}"),
        }
    }
}

/// One bifurcation event.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Event {
    /// Sweep direction it was met in.
    pub direction: Direction,
    /// What happened.
    pub kind: EventKind,
    /// Refined value of the swept parameter.
    pub value: f64,
    /// The multipliers, the boundary, or the exponents / sizes either side.
    pub detail: Detail,
}

/// Bisect on `like_start(v)` between `a` (true) and `b` (false) to [`REFINE_TOLERANCE`];
/// returns the last value found like `a` and the midpoint.
fn bisect(a: f64, b: f64, like_start: impl FnMut(f64) -> bool) -> (f64, f64) {
    let (a, b) = bracket(a, b, like_start);
    (a, 0.5 * (a + b))
}

/// [`bisect`]'s final bracket: the last value found like `a` and the first found unlike it.
fn bracket(mut a: f64, mut b: f64, mut like_start: impl FnMut(f64) -> bool) -> (f64, f64) {
    while (b - a).abs() > REFINE_TOLERANCE {
        let m = 0.5 * (a + b);
        if like_start(m) {
            a = m;
        } else {
            b = m;
        }
    }
    (a, b)
}

/// Where the orbit handed on by the pair's first value was found to end, by the orbit events'
/// refinement: stable and continued up to `last`, not continued as a stable orbit from
/// `failed` on (towards the pair's second value). The chaos-onset bisection reads it instead
/// of continuing the orbit again at each of its trials.
#[derive(Debug, Clone, Copy, PartialEq)]
struct OrbitEnd {
    last: f64,
    failed: f64,
}

impl OrbitEnd {
    /// v lies between the pair's first value `from` and `last` (the orbit is stable there).
    fn periodic_at(&self, from: f64, v: f64) -> bool {
        (v - from) * (self.last - v) >= 0.0
    }

    /// v lies at or beyond `failed`, away from the pair's first value `from`.
    fn past_at(&self, from: f64, v: f64) -> bool {
        (v - self.failed) * (self.failed - from) >= 0.0
    }
}

/// The multipliers on or beyond the unit circle (the critical ones), largest first.
fn critical(o: &PeriodicOrbit) -> Vec<[f64; 2]> {
    let top = o.floquet_moduli[0];
    o.floquet_multipliers
        .iter()
        .zip(&o.floquet_moduli)
        .filter(|(_, m)| **m >= top * (1.0 - 1e-6))
        .map(|(z, _)| *z)
        .collect()
}

/// Points the short continuation of [`fold_on_branch`] may take.
const END_POINTS: usize = 400;

/// How a followed orbit ends, from a short pseudo-arclength continuation of `seed`'s branch
/// towards `to` ([`super::branch::continue_branch`] over [`GearSection`], stopped at its first
/// fold): the first fold, period doubling or Neimark-Sacker point within one grid step
/// |to − seed.value| beyond `to`, located on the branch; a doubled orbit's turning point where
/// its halves meet is its parent's period doubling (`merged`). `None` when the branch runs on
/// past that without one.
pub fn fold_on_branch(family: &impl Family, seed: &OrbitSeed, to: f64) -> Option<BranchEndFound> {
    let w = (to - seed.value).abs();
    let (lo, hi) = (seed.value.min(to) - w, seed.value.max(to) + w);
    let opts = ContinuationOptions {
        lambda_range: [lo, hi],
        max_points: END_POINTS,
        initial_step: (0.1 * w).clamp(1e-6, 1e-2),
        stop_at_fold: true,
        ..ContinuationOptions::default()
    };
    let section = GearSection::new(family);
    let branch = continue_branch(
        &section,
        &seed.state,
        seed.value,
        seed.period,
        to - seed.value,
        &opts,
    )?;
    let mut end = branch.bifurcations.into_iter().find(|b| {
        matches!(
            b.kind,
            EventKind::Fold | EventKind::PeriodDoubling | EventKind::NeimarkSacker
        )
    })?;
    let mut merged = false;
    if end.kind == EventKind::Fold && seed.period.is_multiple_of(2) {
        // a doubled orbit whose branch turns where its two halves meet: it has merged into its
        // period-n parent, a period doubling met backwards (the parent's multipliers there)
        let half = seed.period / 2;
        let x = &end.at.state;
        let scale = 1.0 + x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if let Some((y, m)) = section.flow_with_monodromy(x, end.at.lambda, half) {
            let gap = y
                .iter()
                .zip(x)
                .fold(0.0f64, |g, (a, b)| g.max((a - b).abs()));
            if gap < MERGED * scale {
                merged = true;
                end.kind = EventKind::PeriodDoubling;
                (end.at.floquet_moduli, end.at.floquet_multipliers) = multipliers_of(&m);
            }
        }
    }
    Some(BranchEndFound {
        bifurcation: end,
        merged,
    })
}

/// How a followed orbit's branch ends ([`fold_on_branch`]).
#[derive(Debug, Clone, PartialEq)]
pub struct BranchEndFound {
    /// The fold, period doubling or Neimark-Sacker point, located on the branch.
    pub bifurcation: Bifurcation,
    /// A doubled orbit merged into its parent there (the bifurcation is then the parent's
    /// period doubling).
    pub merged: bool,
}

/// A period-2n orbit whose two halves are this close (relative to 1 + ‖x‖∞) at its branch's
/// turning point is its period-n parent at a period doubling.
const MERGED: f64 = 1e-4;

/// Which crossing an unstable continued orbit went through.
fn crossing(o: &PeriodicOrbit) -> EventKind {
    let z = o.floquet_multipliers[0];
    if z[1].abs() > REAL * (1.0 + z[0].abs()) {
        EventKind::NeimarkSacker
    } else if z[0] < 0.0 {
        EventKind::PeriodDoubling
    } else {
        EventKind::Fold
    }
}

/// The events between each pair of neighbouring values of a branch, refined, in sweep order.
pub fn detect(
    family: &impl Family,
    branch: &Branch,
    window: &Window,
) -> Result<Vec<Event>, SweepRunError> {
    events_in(
        family,
        branch,
        window,
        0..branch.points.len().saturating_sub(1),
    )
}

/// The events between values i and i + 1 of a branch, for each i in `pairs`, refined, in sweep
/// order; none for a pair where either value, or a value the refinement meets between them,
/// gives no pair to solve ([`Motion::Invalid`]). The converged exponents the chaos onsets need
/// are computed first, together on SIMD lanes; natively the pairs are
/// then refined in parallel (rayon). The result depends on neither.
pub fn events_in(
    family: &impl Family,
    branch: &Branch,
    window: &Window,
    pairs: std::ops::Range<usize>,
) -> Result<Vec<Event>, SweepRunError> {
    let known = onset_exponents(family, branch, pairs.clone());
    let at = |i: usize| events_known(family, branch, window, i, &known);
    #[cfg(not(target_arch = "wasm32"))]
    let per_pair: Vec<Result<Vec<Event>, SweepRunError>> = {
        use rayon::prelude::*;
        pairs.into_par_iter().map(at).collect()
    };
    #[cfg(target_arch = "wasm32")]
    let per_pair: Vec<Result<Vec<Event>, SweepRunError>> = pairs.map(at).collect();
    let mut out = Vec::new();
    for e in per_pair {
        out.extend(e?);
    }
    Ok(out)
}

/// The events between values i and i + 1 of a branch ([`events_in`] for one pair).
pub fn events_at(
    family: &impl Family,
    branch: &Branch,
    window: &Window,
    i: usize,
) -> Result<Vec<Event>, SweepRunError> {
    events_in(family, branch, window, i..i + 1)
}

/// [`events_at`] with the converged exponents already known (`known[j]` for value j, where
/// computed).
fn events_known(
    family: &impl Family,
    branch: &Branch,
    window: &Window,
    i: usize,
    known: &[Option<[f64; 2]>],
) -> Result<Vec<Event>, SweepRunError> {
    let pts = &branch.points;
    if [&pts[i], &pts[i + 1]]
        .iter()
        .any(|p| p.point.motion == Motion::Invalid)
    {
        return Ok(Vec::new());
    }
    match events_between(family, branch, window, i, known) {
        Err(SweepRunError::Invalid(_)) => Ok(Vec::new()),
        r => r,
    }
}

/// Whether the pair (p, q) is a regular value followed by a chaotic one, the pairs a chaos onset
/// is looked for in.
fn onset_pair(p: &BranchPoint, q: &BranchPoint) -> bool {
    p.point.motion != Motion::Chaotic && q.point.motion == Motion::Chaotic
}

/// The converged exponents ([`converged`]) the chaos onsets of `pairs` ask for, by value index:
/// the chaotic side of every regular → chaotic pair, then the regular side of those whose
/// chaotic side came out positive (the order [`chaos_events`] asks in), each batch on lanes
/// ([`converged_exponents_from`]), so each equals the one computed alone.
fn onset_exponents(
    family: &impl Family,
    branch: &Branch,
    pairs: std::ops::Range<usize>,
) -> Vec<Option<[f64; 2]>> {
    let pts = &branch.points;
    let mut known = vec![None; pts.len()];
    let valid = |p: &BranchPoint| p.point.motion != Motion::Invalid;
    let candidates: Vec<usize> = pairs
        .filter(|&i| valid(&pts[i]) && valid(&pts[i + 1]) && onset_pair(&pts[i], &pts[i + 1]))
        .collect();
    let run = |known: &mut Vec<Option<[f64; 2]>>, values: Vec<usize>| {
        let systems: Vec<(usize, GearSystem)> = values
            .into_iter()
            .filter(|&j| known[j].is_none())
            .filter_map(|j| {
                let p = &pts[j];
                match p.point.motion {
                    Motion::Periodic(_) | Motion::Diverged | Motion::Invalid => None,
                    _ => family.system_at(p.point.value).ok().map(|s| (j, s)),
                }
            })
            .collect();
        let jobs: Vec<(&GearSystem, crate::model::State)> = systems
            .iter()
            .map(|(j, s)| (s, pts[*j].exit.state))
            .collect();
        let found = converged_exponents_from(&jobs, &SINGLE_POINT);
        for ((j, _), est) in systems.iter().zip(found) {
            known[*j] = Some([est.rate, est.error]);
        }
    };
    run(&mut known, candidates.iter().map(|&i| i + 1).collect());
    let positive: Vec<usize> = candidates
        .into_iter()
        .filter(|&i| matches!(known[i + 1], Some(a) if a[0] - a[1] > 0.0))
        .collect();
    run(&mut known, positive);
    known
}

/// [`events_at`] between two values that both give a pair.
fn events_between(
    family: &impl Family,
    branch: &Branch,
    window: &Window,
    i: usize,
    known: &[Option<[f64; 2]>],
) -> Result<Vec<Event>, SweepRunError> {
    let mut out = Vec::new();
    let pts = &branch.points;
    let (p, q) = (&pts[i], &pts[i + 1]);
    let end = match (&p.exit.orbit, &p.orbit) {
        (Some(seed), Some(_)) => orbit_events(family, branch.direction, p, q, seed, &mut out)?,
        _ => None,
    };
    let persistent = persistent_jump(pts, i);
    out.extend(chaos_events(
        family,
        branch.direction,
        window,
        p,
        q,
        Known {
            size_jumps: persistent,
            end,
            exponents: [known[i], known[i + 1]],
        },
    )?);
    Ok(out)
}

fn orbit_events(
    family: &impl Family,
    direction: Direction,
    p: &BranchPoint,
    q: &BranchPoint,
    seed: &OrbitSeed,
    out: &mut Vec<Event>,
) -> Result<Option<OrbitEnd>, SweepRunError> {
    let (vp, vq) = (p.point.value, q.point.value);
    let orbit_at = |v: f64| -> Result<(GearSystem, Option<PeriodicOrbit>), SweepRunError> {
        let sys = family.system_at(v)?;
        let o = continue_orbit(&sys, seed, v);
        Ok((sys, o))
    };
    let stable_at = |v: f64| -> bool { matches!(orbit_at(v), Ok((_, Some(o))) if o.is_stable()) };
    let on_branch = |e: &Bifurcation| -> (Event, OrbitEnd) {
        let end = OrbitEnd {
            last: e.at.lambda,
            failed: e.at.lambda,
        };
        let event = Event {
            direction,
            kind: e.kind,
            value: e.at.lambda,
            detail: Detail::Multipliers(e.at.floquet_multipliers.clone()),
        };
        (event, end)
    };
    if let Some(lost) = &q.lost {
        let kind = crossing(lost);
        if kind == EventKind::Fold {
            // a real multiplier above +1: Newton reached the unstable part past a fold, or a
            // doubled orbit's multiplier passed +1 as it merges into its parent
            match fold_on_branch(family, seed, vq) {
                Some(e) if e.merged => return Ok(None),
                Some(e) if e.bifurcation.kind == kind => {
                    let (event, end) = on_branch(&e.bifurcation);
                    out.push(event);
                    return Ok(Some(end));
                }
                _ => {}
            }
        }
        let (last, failed) = bracket(vp, vq, stable_at);
        let value = 0.5 * (last + failed);
        let detail = match orbit_at(last)? {
            (_, Some(o)) => critical(&o),
            _ => critical(lost),
        };
        out.push(Event {
            direction,
            kind,
            value,
            detail: Detail::Multipliers(detail),
        });
        return Ok(Some(OrbitEnd { last, failed }));
    } else if q.branch_ended {
        // Where the branch ends at a turning point the fold is that point; an orbit lost
        // without one (it runs on past the next value, unstable or not found by the sweep's
        // Newton) is no fold, and never a crisis.
        // A doubled orbit that merges into its parent is no event here: the sweep reports the
        // period doubling where its own period changes.
        return Ok(fold_on_branch(family, seed, vq)
            .filter(|e| !e.merged)
            .map(|e| {
                let (event, end) = on_branch(&e.bifurcation);
                out.push(event);
                end
            }));
    } else if let (Some(ep), Some(eq), Some(oq)) = (&p.extrema, &q.extrema, &q.orbit) {
        if q.route != super::continuation::Route::Newton {
            return Ok(None);
        }
        if oq.period < seed.period {
            // a period-2n orbit merged into its period-n parent (a doubling met backwards)
            let (_, value) = bisect(vp, vq, |v| {
                matches!(orbit_at(v), Ok((sys, Some(o)))
                    if super::shooting::least_period(&sys, o.clone()).period == seed.period)
            });
            out.push(Event {
                direction,
                kind: EventKind::PeriodDoubling,
                value,
                detail: Detail::Multipliers(critical(oq)),
            });
            return Ok(None);
        }
        let (cp, cq) = (family.constants_at(vp)?, family.constants_at(vq)?);
        for b in Boundary::ALL {
            let (mp, mq) = (b.monitor(&cp, ep), b.monitor(&cq, eq));
            if (mp > 0.0) == (mq > 0.0) {
                continue;
            }
            let side = mp > 0.0;
            let (_, value) = bisect(vp, vq, |v| match orbit_at(v) {
                Ok((sys, Some(o))) => {
                    let (_, e) = orbit_points(&sys, &o);
                    (b.monitor(&sys.constants, &e) > 0.0) == side
                }
                _ => true,
            });
            out.push(Event {
                direction,
                kind: EventKind::Grazing,
                value,
                detail: Detail::Boundary(b),
            });
        }
    }
    Ok(None)
}

/// A value's exponent per τ as `classify` reports it, [rate, error]: exact for a periodic
/// motion (error 0), else run on from its final state until converged
/// ([`converged_exponent_from`] to [`SINGLE_POINT`]), unless already `known`.
fn converged(
    family: &impl Family,
    p: &BranchPoint,
    known: Option<[f64; 2]>,
) -> Result<[f64; 2], SweepRunError> {
    if let Some(k) = known {
        return Ok(k);
    }
    match p.point.motion {
        Motion::Periodic(_) => Ok([p.point.lle, 0.0]),
        Motion::Diverged | Motion::Invalid => Ok([f64::NAN, f64::NAN]),
        _ => {
            let sys = family.system_at(p.point.value)?;
            let est =
                converged_exponent_from(&sys, p.exit.state, ExponentSum::EMPTY, &SINGLE_POINT);
            Ok([est.rate, est.error])
        }
    }
}

/// What is known of a pair before its chaos tests: whether the chaotic attractor's size jumps
/// there for good ([`persistent_jump`]), where the orbit events found the first value's orbit
/// to end, and the two values' converged exponents where [`onset_exponents`] computed them.
#[derive(Debug, Clone, Copy, Default)]
struct Known {
    size_jumps: bool,
    end: Option<OrbitEnd>,
    exponents: [Option<[f64; 2]>; 2],
}

fn chaos_events(
    family: &impl Family,
    direction: Direction,
    window: &Window,
    p: &BranchPoint,
    q: &BranchPoint,
    known: Known,
) -> Result<Option<Event>, SweepRunError> {
    let Known {
        size_jumps,
        end,
        exponents,
    } = known;
    let (vp, vq) = (p.point.value, q.point.value);
    let at = |v: f64, carry: &Carry| -> Result<BranchPoint, SweepRunError> {
        let sys = family.system_at(v)?;
        Ok(solve_value(&sys, v, direction, window, carry))
    };
    let chaotic = |m: Motion| m == Motion::Chaotic;
    if onset_pair(p, q) {
        // Where the orbit events found p's orbit's end, a trial on its stable side is periodic
        // and one past its end needs no second continuation: it is found from p's state by
        // integration alone, as `solve_value` does once Newton fails there.
        let past_end = |v: f64| -> Result<BranchPoint, SweepRunError> {
            let sys = family.system_at(v)?;
            let ended = Fallback {
                lost: None,
                branch_ended: true,
            };
            Ok(solve_after(&sys, v, direction, window, &p.exit, ended))
        };
        let regular = |v: f64| -> bool {
            let trial = match end {
                Some(e) if e.periodic_at(vp, v) => return true,
                Some(e) if e.past_at(vp, v) => past_end(v),
                _ => at(v, &p.exit),
            };
            trial.map_or(true, |b| !chaotic(b.point.motion))
        };
        // The chaotic side first: in weak chaos most flips of the window's exponent are inside
        // the converged one's error bar, and then the regular side's exponent is not needed.
        // (A NaN exponent, a diverged side, is neither above nor below zero.)
        let after = converged(family, q, exponents[1])?;
        let positive = after[0] - after[1] > 0.0;
        if !positive {
            return Ok(None);
        }
        let before = converged(family, p, exponents[0])?;
        let negative = before[0] + before[1] < 0.0;
        if !negative {
            return Ok(None);
        }
        let (_, value) = bisect(vp, vq, regular);
        Ok(Some(Event {
            direction,
            kind: EventKind::ChaosOnset,
            value,
            detail: Detail::Exponents([before, after]),
        }))
    } else if size_jumps {
        let (sp, sq) = (p.section_size, q.section_size);
        let (_, value) = bisect(vp, vq, |v| {
            at(v, &p.exit).map_or(true, |b| {
                (b.section_size - sp).abs() < (b.section_size - sq).abs()
            })
        });
        Ok(Some(Event {
            direction,
            kind: EventKind::Crisis,
            value,
            detail: Detail::Sizes([sp, sq]),
        }))
    } else {
        Ok(None)
    }
}

/// Values either side of a pair that must share its size jump for a crisis: a 100-point section
/// of a chaotic attractor fluctuates in size from value to value.
const CRISIS_SPAN: usize = 3;

/// Whether the chaotic attractor's section size jumps by [`CRISIS_RATIO`] between values i and
/// i + 1 and stays jumped: the pair and the mean sizes of [`CRISIS_SPAN`] chaotic values on
/// each side all differ by the ratio.
fn persistent_jump(pts: &[BranchPoint], i: usize) -> bool {
    let ratio = |a: f64, b: f64| a.max(b) / a.min(b);
    let before = &pts[i.saturating_sub(CRISIS_SPAN - 1)..=i];
    let after = &pts[i + 1..(i + 1 + CRISIS_SPAN).min(pts.len())];
    let chaotic = |s: &[BranchPoint]| s.iter().all(|p| p.point.motion == Motion::Chaotic);
    if before.len() < CRISIS_SPAN
        || after.len() < CRISIS_SPAN
        || !chaotic(before)
        || !chaotic(after)
    {
        return false;
    }
    let mean = |s: &[BranchPoint]| s.iter().map(|p| p.section_size).sum::<f64>() / s.len() as f64;
    let (a, b) = (pts[i].section_size, pts[i + 1].section_size);
    let (ma, mb) = (mean(before), mean(after));
    ratio(a, b) > CRISIS_RATIO && ratio(ma, mb) > CRISIS_RATIO && (a < b) == (ma < mb)
}

/// Relative difference in section u above which an up and a down point are different
/// attractors.
pub const COEXISTENCE_TOLERANCE: f64 = 1e-3;

/// Shared values a coexistence range must span: a single value where the two directions
/// differ is the sampling noise of a chaotic or quasi-periodic attractor (its 100-point
/// section, its exponent's zero band), not two attractors.
pub const COEXISTENCE_MIN_VALUES: usize = 3;

/// Whether two points at the same value are on different attractors, robustly: different
/// periods, or periodic against non-periodic; both periodic of one period, section points
/// apart by more than [`COEXISTENCE_TOLERANCE`]; both quasi-periodic or chaotic (the two are
/// not told apart: the exponent's zero band flips between them), u ranges over the window
/// whose widths differ by more than [`CRISIS_RATIO`].
fn differ(a: &BranchPoint, b: &BranchPoint) -> bool {
    let irregular = |m: Motion| matches!(m, Motion::QuasiPeriodic | Motion::Chaotic);
    if irregular(a.point.motion) && irregular(b.point.motion) {
        let (s, t) = (a.u_range[1] - a.u_range[0], b.u_range[1] - b.u_range[0]);
        return s.max(t) > CRISIS_RATIO * s.min(t);
    }
    if a.point.motion != b.point.motion {
        return true;
    }
    match (&a.exit.orbit, &b.exit.orbit) {
        (Some(x), Some(y)) => {
            let scale = 1.0 + x.state.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            x.state
                .iter()
                .zip(&y.state)
                .any(|(p, q)| (p - q).abs() > COEXISTENCE_TOLERANCE * scale)
        }
        _ => {
            let (s, t) = (a.section_size, b.section_size);
            s.max(t) > CRISIS_RATIO * s.min(t)
        }
    }
}

/// The ranges [lo, hi] of the swept parameter where the up and down branches are on different
/// attractors (coexistence), from the values both share: runs of at least
/// [`COEXISTENCE_MIN_VALUES`] consecutive shared values that differ.
pub fn coexistence(up: &Branch, down: &Branch) -> Vec<[f64; 2]> {
    let mut pairs: Vec<(&BranchPoint, &BranchPoint)> = up
        .points
        .iter()
        .filter_map(|a| {
            down.points
                .iter()
                .find(|b| b.point.value == a.point.value)
                .map(|b| (a, b))
        })
        .collect();
    pairs.sort_by(|x, y| x.0.point.value.total_cmp(&y.0.point.value));
    let mut out: Vec<[f64; 2]> = Vec::new();
    let mut open: Option<([f64; 2], usize)> = None;
    let mut close = |open: Option<([f64; 2], usize)>| {
        if let Some((r, n)) = open {
            if n >= COEXISTENCE_MIN_VALUES {
                out.push(r);
            }
        }
    };
    for (a, b) in pairs {
        let v = a.point.value;
        if differ(a, b) {
            open = Some(open.map_or(([v, v], 1), |([lo, _], n)| ([lo, v], n + 1)));
        } else {
            close(open.take());
        }
    }
    close(open);
    out
}

/// Events as CSV, columns `direction,kind,value,detail` (details contain no commas).
pub fn to_csv(events: &[Event]) -> String {
    let mut s = String::from("direction,kind,value,detail\n");
    for e in events {
        s.push_str(&format!(
            "{},{},{},{}\n",
            e.direction.name(),
            e.kind.name(),
            e.value,
            e.detail
        ));
    }
    s
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use crate::analysis::continuation::run_continued;
    use crate::analysis::sweep::{family, plan_chunks, SweepParam};
    use crate::model::{Controls, GearPairParams};

    /// The chaos-onset bisection that reads the orbit events' refined end of the orbit (Ω ≈
    /// 1.683: the period-2 branch ends into chaos) finds exactly the value of the plain
    /// bisection, which continues the first value's orbit again at every trial.
    #[test]
    fn chaos_onset_with_the_orbit_end_equals_the_plain_bisection() {
        let params = GearPairParams::paper();
        let plans = plan_chunks(SweepParam::Omega, 1.675, 1.695, 6, &[Direction::Up], false);
        let f = family(&params, Controls::default(), SweepParam::Omega, 256);
        let w = Window::default();
        let b = &run_continued(&f, &plans, &w, |_| {}).unwrap()[0];
        let mut compared = 0;
        for pair in b.points.windows(2) {
            let (p, q) = (&pair[0], &pair[1]);
            let (Some(seed), Some(_)) = (&p.exit.orbit, &p.orbit) else {
                continue;
            };
            let end = orbit_events(&f, b.direction, p, q, seed, &mut Vec::new()).unwrap();
            if end.is_none() || q.point.motion != Motion::Chaotic {
                continue;
            }
            let with = Known {
                end,
                ..Known::default()
            };
            let with = chaos_events(&f, b.direction, &w, p, q, with).unwrap();
            let without = chaos_events(&f, b.direction, &w, p, q, Known::default()).unwrap();
            assert_eq!(with.as_ref().map(|e| e.kind), Some(EventKind::ChaosOnset));
            assert_eq!(with, without);
            compared += 1;
        }
        assert!(
            compared >= 1,
            "no orbit ending into chaos in {} values",
            b.points.len()
        );
    }

    /// The sweep family's constants are its systems' constants, bit for bit, for every swept
    /// control (the event monitors read them without tabulating the period).
    #[test]
    fn constants_at_are_the_systems_constants() {
        let params = GearPairParams::paper();
        for param in SweepParam::ALL {
            let f = family(&params, Controls::default(), param, 64);
            let r = param.controls()[0].range();
            for v in [r.low + 0.25 * (r.high - r.low), 0.5 * (r.low + r.high)] {
                let c = f.constants_at(v).unwrap();
                let s = f.system_at(v).unwrap().constants;
                assert_eq!(format!("{c:?}"), format!("{s:?}"), "{param:?} at {v}");
            }
        }
    }
}
