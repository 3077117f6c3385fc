//! The gear pair's branches of periodic orbits over one swept control ([`orbit_branches`]):
//! the continuation engine of [`super::branch`] over the gear's section map
//! ([`GearSection`]), started from the attractor at the range's first value.
//!
//! **The section map over the phase.** The RK4 grid has N steps per mesh period T = 2π/Ω,
//! so the map P(x, λ) integrates over the fixed phase interval θ = Ωτ ∈ [0, 2πn] whatever Ω
//! is; Ω is then an ordinary parameter and ∂P/∂Ω a central difference of two maps on the
//! same grid. Because the clearances keep the vector field continuous, the monodromy of the
//! tangent system is the map's derivative away from grazing orbits, once each RK4 step that
//! crosses a clearance boundary is split at the crossing (a fixed step straddling the kink
//! gives the map a staircase derivative, whose branch zigzags at a fold); grazing is watched by
//! the extremes of each clearance coordinate against its boundary ([`Boundary::monitor`]).

use std::cell::RefCell;
use std::rc::Rc;

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use super::branch::{
    continue_with_switching, BranchEnd, ContinuationOptions, ContinuedBranch, Parent, SectionMap,
};
use super::classify::Motion;
use super::continuation::{orbit_profile, section_points_observed, Family};
use super::events::{Boundary, Detail, EventKind};
use super::point::analyse;
use super::shooting::{least_period, newton_orbit, PeriodicOrbit};
use super::steady::sane;
use super::sweep::{family, SweepParam, SweepRunError};
use super::Window;
use crate::integrate::rk4;
use crate::model::{Controls, GearPairParams, GearSystem, State, REST};

/// Systems kept by a [`GearSection`] (λ and the two central-difference neighbours, and one
/// more).
const CACHED_SYSTEMS: usize = 4;

/// The systems of the last few parameter values used, most recent first: a new one is derived
/// from the most recent ([`GearSystem::at_constants`], its tables re-used), so the many nearby
/// values of a continuation tabulate the stiffness once.
pub(crate) struct SystemCache {
    entries: RefCell<Vec<([u64; 2], Rc<GearSystem>)>>,
    capacity: usize,
}

impl SystemCache {
    /// An empty cache of `capacity` systems.
    pub(crate) fn new(capacity: usize) -> Self {
        Self {
            entries: RefCell::new(Vec::new()),
            capacity,
        }
    }

    /// The system at `key` (from the cache when it was just used), else built by `build` from
    /// the most recent system (if any); `None` where `build` gives none.
    pub(crate) fn get(
        &self,
        key: [f64; 2],
        build: impl FnOnce(Option<&GearSystem>) -> Option<GearSystem>,
    ) -> Option<Rc<GearSystem>> {
        let key = key.map(f64::to_bits);
        let mut cache = self.entries.borrow_mut();
        if let Some(i) = cache.iter().position(|(k, _)| *k == key) {
            let hit = cache.remove(i);
            let sys = hit.1.clone();
            cache.insert(0, hit);
            return Some(sys);
        }
        let sys = Rc::new(build(cache.first().map(|(_, s)| s.as_ref()))?);
        cache.insert(0, (key, sys.clone()));
        cache.truncate(self.capacity);
        Some(sys)
    }
}

/// The gear's section map over a [`Family`] of systems (one per value of the swept control):
/// the first system tabulated, the others derived from the last one used
/// ([`GearSystem::at_constants`]), and kept for the next calls at the same value.
pub struct GearSection<'a, F: Family> {
    family: &'a F,
    cache: SystemCache,
}

impl<'a, F: Family> GearSection<'a, F> {
    /// The section map of `family`.
    pub fn new(family: &'a F) -> Self {
        Self {
            family,
            cache: SystemCache::new(CACHED_SYSTEMS),
        }
    }

    /// The system at λ (from the cache when it was just used), `None` outside the control's
    /// range.
    pub fn system(&self, lambda: f64) -> Option<Rc<GearSystem>> {
        self.cache.get([lambda, 0.0], |near| match near {
            Some(near) => Some(near.at_constants(self.family.constants_at(lambda).ok()?)),
            None => self.family.system_at(lambda).ok(),
        })
    }
}

/// The clearance boundaries where the vector field's Jacobian jumps: (coordinate, value) for
/// u = ±b and ȳ_i = ±b̄_i.
fn boundaries(sys: &GearSystem) -> [(usize, f64); 6] {
    let c = &sys.constants;
    let [b1, b2] = c.bearing_clearance;
    [
        (2, c.backlash),
        (2, -c.backlash),
        (0, b1),
        (0, -b1),
        (1, b2),
        (1, -b2),
    ]
}

/// The earliest σ ∈ (0, 1) of a step of length `h` from `x0` to `x1` at which a coordinate
/// crosses a boundary, on the cubic Hermite interpolant of its value and its velocity (the
/// state's own derivative components) at both ends.
fn earliest_crossing(bounds: &[(usize, f64); 6], x0: &State, x1: &State, h: f64) -> Option<f64> {
    let mut first: Option<f64> = None;
    for &(i, b) in bounds {
        let (p0, p1) = (x0[i] - b, x1[i] - b);
        if p0 == 0.0 || (p0 > 0.0) == (p1 > 0.0) {
            continue;
        }
        let (m0, m1) = (h * x0[i + 3], h * x1[i + 3]);
        let hermite = |t: f64| {
            let (t2, t3) = (t * t, t * t * t);
            (2.0 * t3 - 3.0 * t2 + 1.0) * p0
                + (t3 - 2.0 * t2 + t) * m0
                + (-2.0 * t3 + 3.0 * t2) * p1
                + (t3 - t2) * m1
        };
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for _ in 0..48 {
            let mid = 0.5 * (lo + hi);
            if (hermite(mid) > 0.0) == (p0 > 0.0) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let sigma = 0.5 * (lo + hi);
        if first.is_none_or(|f| sigma < f) {
            first = Some(sigma);
        }
    }
    first
}

/// One classical RK4 step of length `h` from τ with the field at any time; the tangents `ws`
/// (if given) with the dead zones' slopes of the step's midpoint state, so a step that ends on a
/// boundary takes the Jacobian of the side it lies on.
fn rk4_substep(sys: &GearSystem, tau: f64, h: f64, x: &mut State, ws: Option<&mut [State; 6]>) {
    let ax = |a: &State, s: f64, b: &State| -> State { std::array::from_fn(|i| a[i] + s * b[i]) };
    let k1 = sys.field_at(tau, x);
    let x2 = ax(x, 0.5 * h, &k1);
    let k2 = sys.field_at(tau + 0.5 * h, &x2);
    let x3 = ax(x, 0.5 * h, &k2);
    let k3 = sys.field_at(tau + 0.5 * h, &x3);
    let x4 = ax(x, h, &k3);
    let k4 = sys.field_at(tau + h, &x4);
    if let Some(ws) = ws {
        for w in ws.iter_mut() {
            let l1 = sys.tangent_at(tau, &x2, w);
            let l2 = sys.tangent_at(tau + 0.5 * h, &x2, &ax(w, 0.5 * h, &l1));
            let l3 = sys.tangent_at(tau + 0.5 * h, &x2, &ax(w, 0.5 * h, &l2));
            let l4 = sys.tangent_at(tau + h, &x2, &ax(w, h, &l3));
            for d in 0..6 {
                w[d] += h / 6.0 * (l1[d] + 2.0 * (l2[d] + l3[d]) + l4[d]);
            }
        }
    }
    for d in 0..6 {
        x[d] += h / 6.0 * (k1[d] + 2.0 * (k2[d] + k3[d]) + k4[d]);
    }
}

/// Boundary crossings resolved within one grid step at most.
const CROSSINGS_PER_STEP: usize = 3;

/// One grid step k of the period with its boundary crossings resolved: a step in which no
/// coordinate crosses a clearance boundary is the grid's RK4 step, bit for bit; one that
/// crosses is split at the crossing (located on the step's Hermite interpolant), so no RK4
/// stage straddles a kink of the field and the map stays smooth as the crossing moves along
/// the grid.
fn resolved_step(
    sys: &GearSystem,
    bounds: &[(usize, f64); 6],
    k: usize,
    x: &mut State,
    ws: Option<&mut [State; 6]>,
) {
    let (x0, h) = (*x, sys.step());
    let mut ws = ws;
    let saved = ws.as_deref().copied();
    match ws.as_deref_mut() {
        Some(w) => rk4::step_with_tangents(sys, k, x, w),
        None => rk4::step(sys, k, x),
    }
    let Some(mut sigma) = earliest_crossing(bounds, &x0, x, h) else {
        return;
    };
    *x = x0;
    if let (Some(w), Some(s)) = (ws.as_deref_mut(), saved) {
        *w = s;
    }
    let (mut tau, mut left) = (k as f64 * h, h);
    for _ in 0..CROSSINGS_PER_STEP {
        let part = sigma * left;
        rk4_substep(sys, tau, part, x, ws.as_deref_mut());
        tau += part;
        left -= part;
        let mut trial = *x;
        rk4_substep(sys, tau, left, &mut trial, None);
        // the coordinate just crossed sits on its boundary: only a later crossing counts
        match earliest_crossing(bounds, x, &trial, left) {
            Some(next) if next * left > 1e-9 * h => sigma = next,
            _ => break,
        }
    }
    rk4_substep(sys, tau, left, x, ws);
}

/// The period map with boundary crossings resolved ([`resolved_step`]), with the fundamental
/// matrix's columns `ws` when given.
fn resolved_period(sys: &GearSystem, x: &mut State, mut ws: Option<&mut [State; 6]>) {
    let bounds = boundaries(sys);
    for k in 0..sys.steps_per_period() {
        resolved_step(sys, &bounds, k, x, ws.as_deref_mut());
    }
}

fn state_of(x: &[f64]) -> Option<State> {
    x.try_into().ok()
}

/// The boundary-resolved map of `periods` mesh periods from `x` on `sys`.
pub(crate) fn section_flow(sys: &GearSystem, x: &[f64], periods: usize) -> Option<Vec<f64>> {
    let mut s = state_of(x)?;
    for _ in 0..periods {
        resolved_period(sys, &mut s, None);
    }
    sane(&s).then(|| s.to_vec())
}

/// [`section_flow`] and its monodromy from the tangent system.
pub(crate) fn section_flow_with_monodromy(
    sys: &GearSystem,
    x: &[f64],
    periods: usize,
) -> Option<(Vec<f64>, DMatrix<f64>)> {
    let mut s = state_of(x)?;
    let mut ws: [State; 6] =
        std::array::from_fn(|i| std::array::from_fn(|j| f64::from(u8::from(i == j))));
    for _ in 0..periods {
        resolved_period(sys, &mut s, Some(&mut ws));
    }
    let m = DMatrix::from_fn(6, 6, |r, c| ws[c][r]);
    (sane(&s) && m.iter().all(|v| v.is_finite())).then(|| (s.to_vec(), m))
}

/// The grazing monitors of the orbit through `x` on `sys` ([`Boundary::monitor`] over its
/// refined extremes), in the order of [`Boundary::ALL`].
pub(crate) fn section_monitors(sys: &GearSystem, x: &[f64], periods: usize) -> Vec<f64> {
    let Some(s) = state_of(x) else {
        return Vec::new();
    };
    let mut samples: [Vec<f64>; 3] = Default::default();
    let (_, mut ext) = section_points_observed(sys, &s, periods, |_, x| {
        for (c, v) in samples.iter_mut().zip(x) {
            c.push(*v);
        }
    });
    for (c, v) in samples.iter().enumerate() {
        ext.min[c] = refined_extreme(v, -1.0);
        ext.max[c] = refined_extreme(v, 1.0);
    }
    Boundary::ALL
        .iter()
        .map(|b| b.monitor(&sys.constants, &ext))
        .collect()
}

impl<F: Family> SectionMap for GearSection<'_, F> {
    fn dim(&self) -> usize {
        6
    }

    fn flow(&self, x: &[f64], lambda: f64, periods: usize) -> Option<Vec<f64>> {
        section_flow(&*self.system(lambda)?, x, periods)
    }

    fn flow_with_monodromy(
        &self,
        x: &[f64],
        lambda: f64,
        periods: usize,
    ) -> Option<(Vec<f64>, DMatrix<f64>)> {
        section_flow_with_monodromy(&*self.system(lambda)?, x, periods)
    }

    fn monitors(&self, x: &[f64], lambda: f64, periods: usize) -> Vec<f64> {
        self.system(lambda)
            .map_or_else(Vec::new, |sys| section_monitors(&sys, x, periods))
    }
}

/// The greatest (`sign` = 1) or least (−1) value of a periodic sequence of grid samples,
/// refined by the parabola through the extreme sample and its neighbours, so a monitor moves
/// smoothly with the orbit instead of jumping from sample to sample.
fn refined_extreme(v: &[f64], sign: f64) -> f64 {
    let n = v.len();
    let Some((k, _)) = v
        .iter()
        .enumerate()
        .max_by(|a, b| (sign * a.1).total_cmp(&(sign * b.1)))
    else {
        return f64::NAN;
    };
    if n < 3 {
        return v[k];
    }
    let (a, b, c) = (v[(k + n - 1) % n], v[k], v[(k + 1) % n]);
    let curvature = a - 2.0 * b + c;
    if curvature * sign >= 0.0 {
        return b;
    }
    b - (a - c) * (a - c) / (8.0 * curvature)
}

/// Most points one branch may have.
pub const MAX_BRANCH_POINTS: usize = 100_000;

/// Points per branch by default (`hcrg branch --max-points`).
pub const DEFAULT_BRANCH_POINTS: usize = 5000;

/// What `hcrg branch` asks for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BranchSpec {
    /// The swept control.
    pub param: SweepParam,
    /// Start of the range; the first branch starts on the attractor here.
    pub from: f64,
    /// End of the range.
    pub to: f64,
    /// Points per branch at most.
    pub max_points: usize,
    /// Start state instead of rest (Newton first, then the transient from it).
    pub x0: Option<State>,
}

impl BranchSpec {
    /// `param` over [from, to] from the attractor reached from rest at `from`, at most
    /// [`DEFAULT_BRANCH_POINTS`] per branch.
    pub fn new(param: SweepParam, from: f64, to: f64) -> Self {
        Self {
            param,
            from,
            to,
            max_points: DEFAULT_BRANCH_POINTS,
            x0: None,
        }
    }
}

/// One point of a branch as written and drawn.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BranchRow {
    /// Branch number (1 = the started branch).
    pub branch: usize,
    /// Index of the point on its branch, from 0.
    pub point: usize,
    /// The swept control's value.
    pub value: f64,
    /// Period in mesh periods.
    pub period: usize,
    /// Every |μ| < 1.
    pub stable: bool,
    /// The largest |μ|.
    pub floquet_max_modulus: f64,
    /// Least u over the orbit.
    pub u_min: f64,
    /// Greatest u over the orbit.
    pub u_max: f64,
    /// K_v over one period of the orbit.
    pub dynamic_factor: f64,
    /// The state on the section τ = 0 mod T.
    pub state: State,
}

/// One branch's identity and end.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BranchSummary {
    /// Its number.
    pub id: usize,
    /// Period in mesh periods.
    pub period: usize,
    /// For a switched branch, the doubling it started at.
    pub parent: Option<Parent>,
    /// Why it ended.
    pub end: BranchEnd,
}

/// A bifurcation on a branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BranchEvent {
    /// The branch it lies on.
    pub branch: usize,
    /// Fold, period doubling, Neimark-Sacker or grazing.
    pub kind: EventKind,
    /// The located value of the swept control.
    pub value: f64,
    /// The multipliers there, or the boundary grazed.
    pub detail: Detail,
}

/// Everything a branch run gives (serde: a worker can post it as it is).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BranchResult {
    /// The swept control.
    pub param: SweepParam,
    /// Every branch, in the order opened.
    pub branches: Vec<BranchSummary>,
    /// The points of every branch, branch by branch in continuation order.
    pub rows: Vec<BranchRow>,
    /// The bifurcations, branch by branch in continuation order.
    pub events: Vec<BranchEvent>,
}

/// An input of a branch run ([`BranchSpec`]'s fields) that can be at fault.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BranchField {
    /// Start of the range.
    From,
    /// End of the range.
    To,
    /// Points per branch.
    MaxPoints,
    /// The start state.
    X0,
}

impl BranchField {
    /// Its name as the CLI's flag (without `--`) and the messages' prefix.
    pub fn name(self) -> &'static str {
        match self {
            BranchField::From => "from",
            BranchField::To => "to",
            BranchField::MaxPoints => "max-points",
            BranchField::X0 => "x0",
        }
    }
}

/// Why a branch run could not start.
#[derive(Debug, Clone, PartialEq)]
pub enum BranchError {
    /// A control or the window out of range, or a meaningless system.
    Run(SweepRunError),
    /// The range, the point count or the start state is wrong.
    Spec {
        /// The input at fault.
        field: BranchField,
        /// What is wrong, one line.
        message: String,
    },
    /// The motion at the start is not a periodic orbit.
    NoPeriodicOrbit {
        /// The swept control.
        param: SweepParam,
        /// The start value.
        value: f64,
        /// The motion found there.
        motion: Motion,
    },
}

impl std::fmt::Display for BranchError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BranchError::Run(e) => write!(f, "{e}"),
            BranchError::Spec { field, message } => write!(f, "{}: {message}", field.name()),
            BranchError::NoPeriodicOrbit {
                param,
                value,
                motion,
            } => write!(
                f,
                "no periodic orbit at {} = {value:?} ({}): start where the motion is periodic, \
                 or give a start state",
                param.symbol(),
                motion.label()
            ),
        }
    }
}

impl std::error::Error for BranchError {}

impl From<SweepRunError> for BranchError {
    fn from(e: SweepRunError) -> Self {
        BranchError::Run(e)
    }
}

/// Newton iterations allowed for an orbit from a given start state.
const START_ITERATIONS: usize = 20;

/// The periodic orbit to start from at `sys`: from `x0` by Newton for the least period that
/// closes (an unstable orbit may be given this way), else the attractor reached from `x0` (or
/// rest) after the window's transient, confirmed by shooting.
fn start_orbit(
    sys: &GearSystem,
    window: &Window,
    x0: Option<State>,
) -> Result<PeriodicOrbit, Motion> {
    if let Some(x) = x0 {
        if let Some(o) = (1..=ContinuationOptions::default().max_period)
            .find_map(|n| newton_orbit(sys, &x, n, START_ITERATIONS))
        {
            return Ok(least_period(sys, o));
        }
    }
    let a = analyse(sys, x0.unwrap_or(REST), window, false);
    a.orbit.ok_or(a.motion)
}

/// The continuation options of a branch run over [from, to].
pub fn options(spec: &BranchSpec) -> ContinuationOptions {
    ContinuationOptions {
        lambda_range: [spec.from, spec.to],
        max_points: spec.max_points,
        ..ContinuationOptions::default()
    }
}

/// Continue the periodic orbits of `spec.param` from the attractor at `spec.from` (or the
/// orbit through `spec.x0`) over [from, to]: branch 1 through its folds, and at every period
/// doubling the doubled branch, up to period 16 ([`continue_with_switching`]).
pub fn orbit_branches(
    params: &GearPairParams,
    base: &Controls,
    window: &Window,
    spec: &BranchSpec,
) -> Result<BranchResult, BranchError> {
    let f = family(params, *base, spec.param, window.steps_per_period);
    orbit_branches_in(&f, base, window, spec)
}

/// [`orbit_branches`] over any family of systems (a design input's
/// [`DesignFamily`](super::design::DesignFamily): the TVMS of each value's geometry); `base`
/// the fixed controls the range is checked against. A value that gives no pair ends the
/// branch there, as a step no orbit could be corrected at.
pub fn orbit_branches_in(
    f: &impl Family,
    base: &Controls,
    window: &Window,
    spec: &BranchSpec,
) -> Result<BranchResult, BranchError> {
    let (section, branches) = continued_branches_in(f, base, window, spec)?;
    Ok(result(&section, spec.param, &branches))
}

/// The branches of [`orbit_branches_in`] as the engine gives them (each bifurcation with its
/// located orbit), with the section map they were continued on: what the rows are written
/// from, and where two-parameter curves start.
pub fn continued_branches_in<'f, F: Family>(
    f: &'f F,
    base: &Controls,
    window: &Window,
    spec: &BranchSpec,
) -> Result<(GearSection<'f, F>, Vec<ContinuedBranch>), BranchError> {
    let bad = |field, message: String| Err(BranchError::Spec { field, message });
    if !spec.from.is_finite() {
        return bad(
            BranchField::From,
            format!("must be a finite number, got {}", spec.from),
        );
    }
    if !spec.to.is_finite() || spec.to <= spec.from {
        return bad(
            BranchField::To,
            format!("need from < to, got {} and {}", spec.from, spec.to),
        );
    }
    if spec.max_points < 2 || spec.max_points > MAX_BRANCH_POINTS {
        return bad(
            BranchField::MaxPoints,
            format!(
                "must be in [2, {MAX_BRANCH_POINTS}], got {}",
                spec.max_points
            ),
        );
    }
    if let Some(x) = spec.x0.filter(|x| !sane(x)) {
        return bad(
            BranchField::X0,
            format!("must be six finite numbers, got {x:?}"),
        );
    }
    for (field, v) in [(BranchField::From, spec.from), (BranchField::To, spec.to)] {
        if let Err(e) = spec.param.apply(base, v).validate() {
            return bad(field, e.message());
        }
    }
    window.validate().map_err(SweepRunError::Window)?;
    let sys = f.system_at(spec.from)?;
    let orbit =
        start_orbit(&sys, window, spec.x0).map_err(|motion| BranchError::NoPeriodicOrbit {
            param: spec.param,
            value: spec.from,
            motion,
        })?;
    let section = GearSection::new(f);
    let branches = continue_with_switching(
        &section,
        &orbit.state,
        spec.from,
        orbit.period,
        1.0,
        &options(spec),
    )
    .ok_or(BranchError::NoPeriodicOrbit {
        param: spec.param,
        value: spec.from,
        motion: Motion::Periodic(orbit.period as u32),
    })?;
    let branches = branches
        .into_iter()
        .map(|b| edge_of_the_family(f, b))
        .collect();
    Ok((section, branches))
}

/// How far beyond a branch's last point [`edge_of_the_family`] looks for a value without a
/// system, relative to 1 + |λ|: from well above the smallest step (where the step halving
/// stops, [`ContinuationOptions::min_step`]) by factors of ten up to about a largest step.
const EDGE_PROBES: [f64; 5] = [1e-6, 1e-5, 1e-4, 1e-3, 1e-2];

/// The relative width, to 1 + |λ|, to which [`edge_of_the_family`] locates the edge.
const EDGE_TOLERANCE: f64 = 1e-9;

/// `b`, its end a [`BranchEnd::NoSystem`] when its step fell below the minimum next to the
/// edge of the family: a little beyond its last point, in the direction it was travelling,
/// the family gives no system (near such an edge, an impossible geometry, the pair changes
/// fast, so the steps shrink before it is reached). The edge is bisected between the last
/// value with a system and the first without.
fn edge_of_the_family<F: Family>(f: &F, mut b: ContinuedBranch) -> ContinuedBranch {
    let BranchEnd::StepTooSmall { lambda } = b.end else {
        return b;
    };
    let Some(last) = b.points.last() else {
        return b;
    };
    let scale = (1.0 + lambda.abs()) * last.tangent_lambda.signum();
    let invalid = |v: f64| match f.system_at(v) {
        Err(SweepRunError::Invalid(why)) => Some(why),
        _ => None,
    };
    let Some((mut bad, mut why)) = EDGE_PROBES
        .iter()
        .map(|d| lambda + d * scale)
        .find_map(|v| invalid(v).map(|why| (v, why)))
    else {
        return b;
    };
    let mut good = lambda;
    while (bad - good).abs() > EDGE_TOLERANCE * scale.abs() {
        let mid = 0.5 * (good + bad);
        match invalid(mid) {
            Some(w) => (bad, why) = (mid, w),
            None => good = mid,
        }
    }
    b.end = BranchEnd::NoSystem {
        lambda,
        edge: bad,
        why,
    };
    b
}

/// One orbit of a branch drawn as a phase portrait: u and u′ after every RK4 step of its
/// `period` mesh periods from its section state `state`, at `param` = `value` over the fixed
/// controls `base` (the state and period of a [`BranchRow`]; an unstable orbit too, which no
/// run from a start reaches).
pub fn orbit_path(
    params: &GearPairParams,
    base: &Controls,
    window: &Window,
    param: SweepParam,
    value: f64,
    state: &State,
    period: usize,
) -> Result<(Vec<f64>, Vec<f64>), BranchError> {
    if let Err(e) = param.apply(base, value).validate() {
        return Err(BranchError::Spec {
            field: BranchField::From,
            message: e.message(),
        });
    }
    if !sane(state) || period == 0 || period > ContinuationOptions::default().max_period {
        return Err(BranchError::Spec {
            field: BranchField::X0,
            message: format!("not an orbit's section state: {state:?}, period {period}"),
        });
    }
    window.validate().map_err(SweepRunError::Window)?;
    let sys = family(params, *base, param, window.steps_per_period).system_at(value)?;
    // The branch's own map (boundary crossings resolved), so the drawn orbit closes.
    let bounds = boundaries(&sys);
    let (mut x, mut u, mut du) = (*state, vec![state[2]], vec![state[5]]);
    for _ in 0..period {
        for k in 0..sys.steps_per_period() {
            resolved_step(&sys, &bounds, k, &mut x, None);
            u.push(x[2]);
            du.push(x[5]);
        }
    }
    Ok((u, du))
}

/// The rows, summaries and events of continued branches.
pub fn result<F: Family>(
    section: &GearSection<F>,
    param: SweepParam,
    branches: &[ContinuedBranch],
) -> BranchResult {
    let mut rows = Vec::new();
    let mut events = Vec::new();
    for b in branches {
        for (k, p) in b.points.iter().enumerate() {
            let (Some(sys), Some(state)) = (section.system(p.lambda), state_of(&p.state)) else {
                continue;
            };
            let profile = orbit_profile(&sys, &state, b.period);
            let row = BranchRow {
                branch: b.id,
                point: k,
                value: p.lambda,
                period: b.period,
                stable: p.stable,
                floquet_max_modulus: p.floquet_moduli[0],
                u_min: profile.extrema.min[2],
                u_max: profile.extrema.max[2],
                dynamic_factor: profile.dynamic_factor,
                state,
            };
            let numbers = [
                row.value,
                row.floquet_max_modulus,
                row.u_min,
                row.u_max,
                row.dynamic_factor,
            ];
            if numbers.iter().chain(&row.state).all(|v| v.is_finite()) {
                rows.push(row);
            }
        }
        for e in &b.bifurcations {
            let detail = match e.monitor {
                Some(i) if e.kind == EventKind::Grazing => Detail::Boundary(Boundary::ALL[i]),
                _ => Detail::Multipliers(e.at.floquet_multipliers.clone()),
            };
            events.push(BranchEvent {
                branch: b.id,
                kind: e.kind,
                value: e.at.lambda,
                detail,
            });
        }
    }
    BranchResult {
        param,
        branches: branches
            .iter()
            .map(|b| BranchSummary {
                id: b.id,
                period: b.period,
                parent: b.parent,
                end: b.end.clone(),
            })
            .collect(),
        rows,
        events,
    }
}
