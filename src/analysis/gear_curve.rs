//! The gear pair's two-parameter bifurcation curves ([`bifurcation_curves`]): the events of
//! one kind on the orbit branches of `hcrg branch` ([`super::gear_branch`]), each continued in
//! two controls by [`super::curve::continue_curve`] over the gear's boundary-resolved section map
//! in the plane ([`GearPlane`]).

use std::rc::Rc;

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use super::branch::ContinuedBranch;
use super::continuation::{orbit_profile, Family};
use super::curve::{
    continue_curve, CodimTwoKind, Curve, CurveEnd, CurveKind, CurveOptions, CurvePoint, CurveStart,
    PlaneMap,
};
use super::events::Boundary;
use super::gear_branch::{
    continued_branches_in, section_flow, section_flow_with_monodromy, section_monitors,
    BranchError, BranchSpec, SystemCache, MAX_BRANCH_POINTS,
};
use super::sweep::{family, SweepParam};
use super::Window;
use crate::model::{Controls, GearPairParams, GearSystem, State};

/// Systems kept by a [`GearPlane`]: a point, its four central-difference neighbours and the
/// four corners of the mixed differences.
const CACHED_PLANE_SYSTEMS: usize = 10;

/// The gear's section map over two controls (p₁, p₂) at fixed others: the map of
/// [`super::gear_branch::GearSection`] with a second parameter.
pub struct GearPlane<'a> {
    params: &'a GearPairParams,
    base: Controls,
    swept: [SweepParam; 2],
    steps: u32,
    cache: SystemCache,
}

impl<'a> GearPlane<'a> {
    /// The map of `swept` = [p₁, p₂] over `base`, `steps` RK4 steps per mesh period.
    pub fn new(
        params: &'a GearPairParams,
        base: Controls,
        swept: [SweepParam; 2],
        steps: u32,
    ) -> Self {
        Self {
            params,
            base,
            swept,
            steps,
            cache: SystemCache::new(CACHED_PLANE_SYSTEMS),
        }
    }

    /// The system at p (from the cache when it was just used), `None` outside the controls'
    /// ranges.
    pub fn system(&self, p: [f64; 2]) -> Option<Rc<GearSystem>> {
        let row = family(
            self.params,
            self.swept[1].apply(&self.base, p[1]),
            self.swept[0],
            self.steps,
        );
        self.cache.get(p, |near| match near {
            Some(near) => Some(near.at_constants(row.constants_at(p[0]).ok()?)),
            None => row.system_at(p[0]).ok(),
        })
    }
}

impl PlaneMap for GearPlane<'_> {
    fn dim(&self) -> usize {
        6
    }

    fn flow(&self, x: &[f64], p: [f64; 2], periods: usize) -> Option<Vec<f64>> {
        section_flow(&*self.system(p)?, x, periods)
    }

    fn flow_with_monodromy(
        &self,
        x: &[f64],
        p: [f64; 2],
        periods: usize,
    ) -> Option<(Vec<f64>, DMatrix<f64>)> {
        section_flow_with_monodromy(&*self.system(p)?, x, periods)
    }

    fn monitors(&self, x: &[f64], p: [f64; 2], periods: usize) -> Vec<f64> {
        self.system(p)
            .map_or_else(Vec::new, |sys| section_monitors(&sys, x, periods))
    }
}

/// Points per curve by default (`hcrg curve --max-points`).
pub const DEFAULT_CURVE_POINTS: usize = 2000;

/// What `hcrg curve` asks for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CurveSpec {
    /// The event continued.
    pub kind: CurveKind,
    /// The branch's control p₁.
    pub param: SweepParam,
    /// Start of p₁'s range; the branch starts on the attractor here.
    pub from: f64,
    /// End of p₁'s range.
    pub to: f64,
    /// The second control p₂.
    pub param2: SweepParam,
    /// Start of p₂'s range.
    pub from2: f64,
    /// End of p₂'s range.
    pub to2: f64,
    /// Points per curve at most.
    pub max_points: usize,
}

impl CurveSpec {
    /// The curves of `kind` in (param, param2) over the box [from, to] × [from2, to2], at most
    /// [`DEFAULT_CURVE_POINTS`] points each.
    pub fn new(
        kind: CurveKind,
        (param, from, to): (SweepParam, f64, f64),
        (param2, from2, to2): (SweepParam, f64, f64),
    ) -> Self {
        Self {
            kind,
            param,
            from,
            to,
            param2,
            from2,
            to2,
            max_points: DEFAULT_CURVE_POINTS,
        }
    }

    /// The one-parameter branch run the curves start from.
    pub fn branch(&self) -> BranchSpec {
        BranchSpec::new(self.param, self.from, self.to)
    }
}

/// An input of a curve run ([`CurveSpec`]'s fields) that can be at fault.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CurveField {
    /// The event continued.
    Kind,
    /// p₁.
    Param,
    /// Start of p₁'s range.
    From,
    /// End of p₁'s range.
    To,
    /// p₂.
    Param2,
    /// Start of p₂'s range.
    From2,
    /// End of p₂'s range.
    To2,
    /// Points per curve.
    MaxPoints,
}

impl CurveField {
    /// Its name as the CLI's flag (without `--`) and the messages' prefix.
    pub fn name(self) -> &'static str {
        match self {
            CurveField::Kind => "kind",
            CurveField::Param => "param",
            CurveField::From => "from",
            CurveField::To => "to",
            CurveField::Param2 => "param2",
            CurveField::From2 => "from2",
            CurveField::To2 => "to2",
            CurveField::MaxPoints => "max-points",
        }
    }
}

/// Why a curve run could not start.
#[derive(Debug, Clone, PartialEq)]
pub enum CurveError {
    /// The branch run the curves start from failed.
    Branch(BranchError),
    /// An input is wrong.
    Spec {
        /// The input at fault.
        field: CurveField,
        /// What is wrong, one line.
        message: String,
    },
}

impl CurveError {
    fn spec<T>(field: CurveField, message: String) -> Result<T, CurveError> {
        Err(CurveError::Spec { field, message })
    }
}

impl std::fmt::Display for CurveError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CurveError::Branch(e) => write!(f, "{e}"),
            CurveError::Spec { field, message } => write!(f, "{}: {message}", field.name()),
        }
    }
}

impl std::error::Error for CurveError {}

impl From<BranchError> for CurveError {
    fn from(e: BranchError) -> Self {
        CurveError::Branch(e)
    }
}

/// One point of a curve as written and drawn.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CurveRow {
    /// Curve number, from 1.
    pub curve: usize,
    /// Index of the point on its curve, from 0, from one end to the other.
    pub point: usize,
    /// The curve's kind.
    pub kind: CurveKind,
    /// (p₁, p₂).
    pub params: [f64; 2],
    /// Period in mesh periods.
    pub period: usize,
    /// Least u over the orbit.
    pub u_min: f64,
    /// Greatest u over the orbit.
    pub u_max: f64,
    /// The largest |μ|.
    pub floquet_max_modulus: f64,
    /// The multipliers [re, im], largest modulus first.
    pub floquet_multipliers: Vec<[f64; 2]>,
    /// The state on the section τ = 0 mod T.
    pub state: State,
}

/// One curve's identity and ends.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CurveSummary {
    /// Its number.
    pub id: usize,
    /// Period of its orbits in mesh periods.
    pub period: usize,
    /// For a grazing curve, the boundary grazed.
    pub boundary: Option<Boundary>,
    /// The branch whose event it started from.
    pub branch: usize,
    /// p₁ of the one-parameter events it passes through (the first is its start), at the base
    /// value of p₂.
    pub events: Vec<f64>,
    /// Why each end ended (the end before its start, the end after).
    pub ends: [CurveEnd; 2],
}

/// A codimension-two point on a curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CodimTwoRow {
    /// The curve it lies on.
    pub curve: usize,
    /// Cusp, fold-flip, fold-grazing or flip-grazing.
    pub kind: CodimTwoKind,
    /// (p₁, p₂).
    pub params: [f64; 2],
    /// For a grazing, the boundary.
    pub boundary: Option<Boundary>,
}

/// Everything a curve run gives (serde: a worker can post it as it is).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CurveResult {
    /// The event continued.
    pub kind: CurveKind,
    /// [p₁, p₂].
    pub params: [SweepParam; 2],
    /// The base value of p₂ (where the branch was run).
    pub base_value2: f64,
    /// Every curve.
    pub curves: Vec<CurveSummary>,
    /// The points of every curve, curve by curve.
    pub rows: Vec<CurveRow>,
    /// The codimension-two points, curve by curve in curve order.
    pub codim_two: Vec<CodimTwoRow>,
}

/// A swept parameter a curve can run over: a control (not a design input, whose systems come
/// from a geometry).
fn check_param(field: CurveField, p: SweepParam) -> Result<(), CurveError> {
    if p.is_design() {
        return CurveError::spec(
            field,
            format!(
                "{} is a design input; curves are continued in two of the controls ({})",
                p.name(),
                SweepParam::ALL.map(|p| p.name()).join(", ")
            ),
        );
    }
    Ok(())
}

/// A range [from, to] of `param` that is finite, ordered and inside the control's range.
fn check_range(
    base: &Controls,
    param: SweepParam,
    (from_field, from): (CurveField, f64),
    (to_field, to): (CurveField, f64),
) -> Result<(), CurveError> {
    if !from.is_finite() {
        return CurveError::spec(from_field, format!("must be a finite number, got {from}"));
    }
    if !to.is_finite() || to <= from {
        return CurveError::spec(
            to_field,
            format!(
                "need --{} < --{}, got {from} and {to}",
                from_field.name(),
                to_field.name()
            ),
        );
    }
    for (field, v) in [(from_field, from), (to_field, to)] {
        if let Err(e) = param.apply(base, v).validate() {
            return CurveError::spec(field, e.message());
        }
    }
    Ok(())
}

/// The base value of p₂ (its first control's value in `base`).
fn base_value(base: &Controls, p: SweepParam) -> f64 {
    p.controls().first().map_or(f64::NAN, |c| base.get(*c))
}

/// Check a spec against the fixed controls.
fn check(spec: &CurveSpec, base: &Controls) -> Result<(), CurveError> {
    check_param(CurveField::Param, spec.param)?;
    check_param(CurveField::Param2, spec.param2)?;
    let shared = spec
        .param
        .controls()
        .iter()
        .any(|c| spec.param2.controls().contains(c));
    if shared {
        return CurveError::spec(
            CurveField::Param2,
            format!(
                "{} and {} set the same control: the second parameter must be another",
                spec.param.name(),
                spec.param2.name()
            ),
        );
    }
    check_range(
        base,
        spec.param,
        (CurveField::From, spec.from),
        (CurveField::To, spec.to),
    )?;
    check_range(
        base,
        spec.param2,
        (CurveField::From2, spec.from2),
        (CurveField::To2, spec.to2),
    )?;
    let q = base_value(base, spec.param2);
    if !(spec.from2..=spec.to2).contains(&q) {
        return CurveError::spec(
            CurveField::From2,
            format!(
                "the branch is run at {} = {q} (its --{} value), outside [{}, {}]",
                spec.param2.name(),
                spec.param2.name(),
                spec.from2,
                spec.to2
            ),
        );
    }
    if spec.max_points < 2 || spec.max_points > MAX_BRANCH_POINTS {
        return CurveError::spec(
            CurveField::MaxPoints,
            format!(
                "must be in [2, {MAX_BRANCH_POINTS}], got {}",
                spec.max_points
            ),
        );
    }
    Ok(())
}

/// The starts of the curves: every event of `kind` on the branches, with its branch.
fn starts(branches: &[ContinuedBranch], kind: CurveKind, q: f64) -> Vec<(usize, CurveStart)> {
    branches
        .iter()
        .flat_map(|b| {
            b.bifurcations
                .iter()
                .filter(|e| e.kind == kind.event())
                .map(move |e| {
                    let start = CurveStart {
                        kind,
                        state: e.at.state.clone(),
                        params: [e.at.lambda, q],
                        period: b.period,
                        monitor: e.monitor,
                    };
                    (b.id, start)
                })
        })
        .collect()
}

/// Whether a curve passes through the one-parameter event at (`lambda`, q) with orbit `state`:
/// a chord between two of its points crosses p₂ = q within `tol` of it (relative to p₁ and to
/// the state).
fn passes_through(curve: &Curve, lambda: f64, q: f64, state: &[f64], tol: f64) -> bool {
    curve.points.windows(2).any(|w| {
        let (a, b) = (&w[0], &w[1]);
        let (qa, qb) = (a.params[1] - q, b.params[1] - q);
        if qa * qb > 0.0 {
            return false;
        }
        let t = if qa == qb { 0.0 } else { qa / (qa - qb) };
        let at = |u: f64, v: f64| u + t * (v - u);
        let near = |u: f64, v: f64, s: f64| (at(u, v) - s).abs() < tol * (1.0 + s.abs());
        near(a.params[0], b.params[0], lambda)
            && a.state
                .iter()
                .zip(&b.state)
                .zip(state)
                .all(|((u, v), s)| near(*u, *v, *s))
    })
}

/// The tolerance, relative to p₁ and the state, within which a curve passes through an event
/// (the chord between its points is a straight cut of the curve: its gap is small, not zero).
const SAME_EVENT: f64 = 1e-3;

/// The curve rows of one curve (orbit extremes on the systems they lie on; rows that are not
/// finite are left out).
fn rows_of(plane: &GearPlane, id: usize, c: &Curve) -> Vec<CurveRow> {
    c.points
        .iter()
        .enumerate()
        .filter_map(|(k, p): (usize, &CurvePoint)| {
            let sys = plane.system(p.params)?;
            let state: State = p.state.as_slice().try_into().ok()?;
            let profile = orbit_profile(&sys, &state, c.period);
            let row = CurveRow {
                curve: id,
                point: k,
                kind: c.kind,
                params: p.params,
                period: c.period,
                u_min: profile.extrema.min[2],
                u_max: profile.extrema.max[2],
                floquet_max_modulus: p.floquet_moduli.first().copied().unwrap_or(f64::NAN),
                floquet_multipliers: p.floquet_multipliers.clone(),
                state,
            };
            let numbers = [row.u_min, row.u_max, row.floquet_max_modulus];
            numbers
                .iter()
                .chain(&row.params)
                .chain(&row.state)
                .all(|v| v.is_finite())
                .then_some(row)
        })
        .collect()
}

/// The curves of `spec.kind` in (`spec.param`, `spec.param2`): the branches of
/// [`super::gear_branch::orbit_branches`] over [from, to] at the base value of `param2`, and
/// each of their events of that kind continued in the plane until its curve leaves the box
/// [from, to] × [from2, to2] ([`continue_curve`]). An event that a curve already computed passes
/// through starts no second copy of it.
pub fn bifurcation_curves(
    params: &GearPairParams,
    base: &Controls,
    window: &Window,
    spec: &CurveSpec,
) -> Result<CurveResult, CurveError> {
    check(spec, base)?;
    let q = base_value(base, spec.param2);
    let f = family(params, *base, spec.param, window.steps_per_period);
    let (_, branches) = continued_branches_in(&f, base, window, &spec.branch())?;
    let found = starts(&branches, spec.kind, q);
    if found.is_empty() {
        return CurveError::spec(
            CurveField::Kind,
            format!(
                "no {} on the branch from {} = {} to {} (at {} = {q})",
                spec.kind.name(),
                spec.param.symbol(),
                spec.from,
                spec.to,
                spec.param2.symbol()
            ),
        );
    }
    let plane = GearPlane::new(
        params,
        *base,
        [spec.param, spec.param2],
        window.steps_per_period,
    );
    let opts = CurveOptions {
        bounds: [[spec.from, spec.to], [spec.from2, spec.to2]],
        max_points: spec.max_points,
        ..CurveOptions::default()
    };
    let mut curves: Vec<(CurveSummary, Curve)> = Vec::new();
    for (branch, start) in found {
        let lambda = start.params[0];
        let same = curves.iter_mut().find(|(_, c)| {
            c.period == start.period
                && c.monitor == start.monitor
                && passes_through(c, lambda, q, &start.state, SAME_EVENT)
        });
        if let Some((summary, _)) = same {
            summary.events.push(lambda);
            continue;
        }
        let Some(curve) = continue_curve(&plane, &start, &opts) else {
            continue;
        };
        let summary = CurveSummary {
            id: curves.len() + 1,
            period: curve.period,
            boundary: curve.monitor.map(|i| Boundary::ALL[i]),
            branch,
            events: vec![lambda],
            ends: curve.ends.clone(),
        };
        curves.push((summary, curve));
    }
    if curves.is_empty() {
        return CurveError::spec(
            CurveField::Kind,
            format!(
                "the {} events on the branch from {} = {} to {} could not be continued in {}",
                spec.kind.name(),
                spec.param.symbol(),
                spec.from,
                spec.to,
                spec.param2.symbol()
            ),
        );
    }
    let mut rows = Vec::new();
    let mut codim_two = Vec::new();
    for (s, c) in &curves {
        rows.extend(rows_of(&plane, s.id, c));
        codim_two.extend(c.codim_two.iter().map(|p| CodimTwoRow {
            curve: s.id,
            kind: p.kind,
            params: p.at.params,
            boundary: p.monitor.map(|i| Boundary::ALL[i]),
        }));
    }
    Ok(CurveResult {
        kind: spec.kind,
        params: [spec.param, spec.param2],
        base_value2: q,
        curves: curves.into_iter().map(|(s, _)| s).collect(),
        rows,
        codim_two,
    })
}
