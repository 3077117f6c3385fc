//! Regime maps: the motion over a grid of two control parameters, the others fixed. Each row
//! (fixed y) is a continuation in x from rest, as a sweep; rows are independent, so a map
//! gives the same pixels for any number of threads, workers or shards.

use serde::{Deserialize, Serialize};

use crate::integrate::lanes::{Backend, LaneError, LaneSet};
use crate::model::{Controls, GearPairParams, GearSystem, State};

use super::classify::Motion;
use super::continuation::{self, Carry, Family};
use super::engineering::MeshForcePeaks;
use super::impact::ImpactRegime;
use super::lyapunov::{initial_tangent, renormalise, ExponentSum};
use super::point::analyse_run;
use super::steady::{
    aligning_periods, run_observed, sane, Integrator, Record, SampleObserver, SteadyRun,
};
use super::sweep::{grid, ControlFamily, Direction, SweepParam};
use super::Window;

mod curves;
mod ways;
pub use curves::*;
pub use ways::*;

/// Most pixels one map may have: 4 million (a 2000 x 2000 map; its CSV is about 400 MB).
pub const MAX_PIXELS: usize = 4_000_000;

/// One axis of a map: `count` equally spaced values of `param` over [from, to].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    /// The swept control.
    pub param: SweepParam,
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values (pixels along the axis).
    pub count: usize,
}

impl Axis {
    /// The values of the axis, ascending ([`grid`]).
    pub fn values(&self) -> Vec<f64> {
        grid(self.from, self.to, self.count)
    }
}

/// What a map covers: x and y axes and the direction of the row continuations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapSpec {
    /// Horizontal axis (the continuation runs along it).
    pub x: Axis,
    /// Vertical axis (one row per value).
    pub y: Axis,
    /// Direction of each row's continuation in x.
    pub direction: Direction,
}

/// An input of a map ([`MapSpec`]'s axes and the [`Shard`]), crossing the wire as itself
/// (`"x_from"`, `"nx"`, ...) and named in messages by its CLI flag ([`MapField::flag`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MapField {
    /// The x parameter (`--x`).
    X,
    /// The x axis' first value (`--x-from`).
    XFrom,
    /// The x axis' last value (`--x-to`).
    XTo,
    /// The x axis' count (`--nx`).
    Nx,
    /// The y parameter (`--y`).
    Y,
    /// The y axis' first value (`--y-from`).
    YFrom,
    /// The y axis' last value (`--y-to`).
    YTo,
    /// The y axis' count (`--ny`).
    Ny,
    /// The share of the rows (`--shard`).
    Shard,
}

impl MapField {
    /// The CLI flag that sets it (`--nx`, `--shard`, ...).
    pub fn flag(self) -> &'static str {
        match self {
            MapField::X => "--x",
            MapField::XFrom => "--x-from",
            MapField::XTo => "--x-to",
            MapField::Nx => "--nx",
            MapField::Y => "--y",
            MapField::YFrom => "--y-from",
            MapField::YTo => "--y-to",
            MapField::Ny => "--ny",
            MapField::Shard => "--shard",
        }
    }
}

/// A map input out of range: the input and what is wrong with it, shown as
/// `--flag: message`.
#[derive(Debug, Clone, PartialEq)]
pub struct MapError {
    /// The input to change.
    pub field: MapField,
    /// What is wrong with it.
    pub message: String,
}

impl std::fmt::Display for MapError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.field.flag(), self.message)
    }
}

impl std::error::Error for MapError {}

fn map_error(field: MapField, message: String) -> MapError {
    MapError { field, message }
}

/// Check one axis: a count of at least 1, finite ends in order, both inside the control's
/// range. `fields` are the axis' `[from, to, count]` inputs.
fn validate_axis(axis: &Axis, base: &Controls, fields: [MapField; 3]) -> Result<(), MapError> {
    let [from, to, count] = fields;
    if axis.count == 0 {
        return Err(map_error(count, "must be at least 1, got 0".into()));
    }
    for (field, v) in [(from, axis.from), (to, axis.to)] {
        if !v.is_finite() {
            return Err(map_error(
                field,
                format!("must be a finite number, got {v}"),
            ));
        }
        if let Err(e) = axis.param.apply(base, v).validate() {
            return Err(map_error(field, e.message()));
        }
    }
    if axis.from > axis.to || (axis.from == axis.to && axis.count > 1) {
        return Err(map_error(
            from,
            format!(
                "need {} < {}, got {} and {}",
                from.flag(),
                to.flag(),
                axis.from,
                axis.to
            ),
        ));
    }
    Ok(())
}

impl MapSpec {
    /// Check the axes against the controls' ranges, the two parameters differ, and the
    /// pixel count is at most [`MAX_PIXELS`].
    pub fn validate(&self, base: &Controls) -> Result<(), MapError> {
        validate_axis(
            &self.x,
            base,
            [MapField::XFrom, MapField::XTo, MapField::Nx],
        )?;
        validate_axis(
            &self.y,
            base,
            [MapField::YFrom, MapField::YTo, MapField::Ny],
        )?;
        if self.x.param == self.y.param {
            return Err(map_error(
                MapField::Y,
                format!(
                    "must differ from {} (both are {})",
                    MapField::X.flag(),
                    self.x.param.name()
                ),
            ));
        }
        let pixels = self.x.count.saturating_mul(self.y.count);
        if pixels > MAX_PIXELS {
            return Err(map_error(
                MapField::Nx,
                format!(
                    "{} {} x {} {} = {pixels} pixels, more than {MAX_PIXELS}",
                    MapField::Nx.flag(),
                    self.x.count,
                    MapField::Ny.flag(),
                    self.y.count
                ),
            ));
        }
        Ok(())
    }

    /// Number of pixels.
    pub fn pixels(&self) -> usize {
        self.x.count * self.y.count
    }
}

/// A share of a map's rows for one of `count` independent jobs: shard `index` (1-based, as
/// cargo-nextest and Playwright number shards) has rows `index − 1`, `index − 1 + count`, ...
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 1-based shard number, 1 ≤ index ≤ count.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// The whole map as one shard.
    pub const WHOLE: Shard = Shard { index: 1, count: 1 };

    /// Shard `index` of `count`, checked.
    pub fn new(index: usize, count: usize) -> Result<Self, MapError> {
        if count == 0 {
            return Err(map_error(
                MapField::Shard,
                "needs at least 1 shard, got 0".into(),
            ));
        }
        if index == 0 || index > count {
            return Err(map_error(
                MapField::Shard,
                format!("shard {index}/{count}: the shard number must be in 1..={count}"),
            ));
        }
        Ok(Self { index, count })
    }

    /// Parse `i/K`.
    pub fn parse(text: &str) -> Result<Self, MapError> {
        let bad = || {
            map_error(
                MapField::Shard,
                format!("expected i/K (e.g. 2/4), got {text:?}"),
            )
        };
        let (i, k) = text.split_once('/').ok_or_else(bad)?;
        let i = i.trim().parse::<usize>().map_err(|_| bad())?;
        let k = k.trim().parse::<usize>().map_err(|_| bad())?;
        Self::new(i, k)
    }

    /// The rows of a map of `rows` rows that this shard computes, ascending.
    pub fn rows(&self, rows: usize) -> impl Iterator<Item = usize> {
        (self.index - 1..rows).step_by(self.count)
    }

    /// The shard that computes row `row`.
    pub fn of_row(row: usize, count: usize) -> usize {
        row % count + 1
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// One pixel of a map: the analysis of the steady state at (x, y).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pixel {
    /// Value of the x parameter.
    pub x: f64,
    /// Value of the y parameter.
    pub y: f64,
    /// Motion type (period-n, quasi-periodic, chaotic, diverged).
    pub motion: Motion,
    /// Largest Lyapunov exponent per unit τ (NaN when diverged).
    pub lle: f64,
    /// Contact regime of the teeth over the sampled window.
    pub impact: ImpactRegime,
    /// Range of u over the sampled window.
    pub u_min: f64,
    /// Range of u over the sampled window.
    pub u_max: f64,
    /// Dynamic factor K_v = max F_d / F_m: over the orbit's periods for a periodic pixel,
    /// over the sampled window otherwise, 0 when diverged (the sweep's `dynamic_factor`).
    pub dynamic_factor: f64,
}

/// The controls at pixel (x, y) of a map.
pub fn controls_at(spec: &MapSpec, base: &Controls, x: f64, y: f64) -> Controls {
    spec.x.param.apply(&spec.y.param.apply(base, y), x)
}

/// Solve one row of a map (y fixed): the branch-true continuation in x in the map's
/// direction from rest ([`continuation::solve_value`] value after value, the per-value solve
/// of the sweeps), so a row equals `hcrg bifurcation --direction up|down` over the same
/// values. Pixels come back in ascending x.
pub fn solve_row(
    params: &GearPairParams,
    base: &Controls,
    spec: &MapSpec,
    y: f64,
    window: &Window,
) -> Result<Vec<Pixel>, String> {
    Ok(solve_row_group(params, base, spec, &[y], window)?.remove(0))
}

/// Rows integrated side by side on SIMD lanes (a multiple of every backend's width).
pub const LANE_ROWS: usize = 8;

/// Several rows of a map solved in lockstep, column by column: each row is [`solve_row`]'s
/// continuation, value after value ([`continuation::solve_by_newton`], else
/// [`continuation::solve_integrated`]); the first windows of the rows that integrate at the
/// same column run together on SIMD lanes ([`steady_runs`], bit-equal to `steady::run`), so
/// every pixel is the one [`continuation::solve_value`] gives.
pub fn solve_row_group(
    params: &GearPairParams,
    base: &Controls,
    spec: &MapSpec,
    ys: &[f64],
    window: &Window,
) -> Result<Vec<Vec<Pixel>>, String> {
    let rows = control_rows(params, base, spec, window);
    solve_row_group_in(&rows, spec, ys, window)
}

/// The family of each row of a map over fixed physical inputs: `spec.x.param` over `base`
/// with `spec.y.param` set to the row's y.
fn control_rows<'a>(
    params: &'a GearPairParams,
    base: &'a Controls,
    spec: &'a MapSpec,
    window: &Window,
) -> impl Fn(f64) -> ControlFamily<'a> + Sync + 'a {
    let steps = window.steps_per_period;
    move |y: f64| ControlFamily {
        params,
        base: spec.y.param.apply(base, y),
        param: spec.x.param,
        steps,
    }
}

/// [`solve_row_group`] over any row families (`rows(y)`: the systems of row y over x, e.g. a
/// design map's [`DesignFamily`](super::design::DesignFamily)). A pixel whose value gives no
/// pair is [`Motion::Invalid`] and its row goes on from rest.
pub fn solve_row_group_in<F: Family>(
    rows_of: &(impl Fn(f64) -> F + Sync),
    spec: &MapSpec,
    ys: &[f64],
    window: &Window,
) -> Result<Vec<Vec<Pixel>>, String> {
    window.validate().map_err(|e| format!("window: {e}"))?;
    let mut xs = spec.x.values();
    if spec.direction == Direction::Down {
        xs.reverse();
    }
    let families: Vec<F> = ys.iter().map(|&y| rows_of(y)).collect();
    let sampled = window.sampled_periods as usize;
    let mut carries = vec![Carry::REST; ys.len()];
    let mut rows: Vec<Vec<Pixel>> = ys.iter().map(|_| Vec::with_capacity(xs.len())).collect();
    for &x in &xs {
        let mut systems: Vec<Option<GearSystem>> = Vec::with_capacity(ys.len());
        for f in &families {
            match f.system_at(x) {
                Ok(sys) => systems.push(Some(sys)),
                Err(super::sweep::SweepRunError::Invalid(_)) => systems.push(None),
                Err(e) => return Err(e.to_string()),
            }
        }
        let mut solved: Vec<Option<continuation::BranchPoint>> = vec![None; ys.len()];
        let mut pending: Vec<(usize, continuation::Fallback)> = Vec::new();
        for (r, sys) in systems.iter().enumerate() {
            let Some(sys) = sys else {
                solved[r] = Some(continuation::BranchPoint::invalid(x, spec.direction));
                continue;
            };
            match continuation::solve_by_newton(sys, x, spec.direction, window, &carries[r]) {
                Ok(bp) => solved[r] = Some(bp),
                Err(f) => pending.push((r, f)),
            }
        }
        let system = |r: usize| systems[r].as_ref();
        // Rows discarding the same transient (`continuation::transient_periods`) integrate
        // together, and the sampled window's mesh-force peaks (K_v of a value that is not a
        // confirmed orbit) are observed in the same pass as `continuation::solve_value`
        // observes them.
        let mut pending: Vec<(usize, continuation::Fallback, usize)> = pending
            .into_iter()
            .map(|(r, f)| {
                let t = continuation::transient_periods(window, &carries[r], &f) as usize;
                (r, f, t)
            })
            .collect();
        pending.sort_by_key(|p| p.2);
        let mut peaks: Vec<MeshForcePeaks> = pending
            .iter()
            .filter_map(|(r, _, _)| system(*r).map(MeshForcePeaks::of_system))
            .collect();
        let mut runs: Vec<SteadyRun> = Vec::with_capacity(pending.len());
        let mut lo = 0;
        while lo < pending.len() {
            let transient = pending[lo].2;
            let hi = lo + pending[lo..].partition_point(|p| p.2 == transient);
            let group = &pending[lo..hi];
            let sys: Vec<&GearSystem> = group.iter().filter_map(|(r, _, _)| system(*r)).collect();
            let starts: Vec<State> = group.iter().map(|(r, _, _)| carries[*r].state).collect();
            runs.extend(first_windows(
                &sys,
                &starts,
                transient,
                sampled,
                &mut peaks[lo..hi],
            )?);
            lo = hi;
        }
        let pending = pending.into_iter().map(|(r, f, _)| (r, f));
        for (((r, fallback), run0), peaks) in pending.zip(runs).zip(&peaks) {
            let sys = system(r).ok_or("a pixel lost its system")?;
            let a = analyse_run(sys, run0, window);
            solved[r] = Some(continuation::solve_integrated(
                sys,
                x,
                spec.direction,
                window,
                a,
                fallback,
                Some(peaks),
            ));
        }
        for (r, bp) in solved.into_iter().enumerate() {
            let bp = bp.ok_or("a pixel was not solved")?;
            rows[r].push(Pixel {
                x,
                y: ys[r],
                motion: bp.point.motion,
                lle: bp.point.lle,
                impact: match system(r) {
                    Some(sys) => ImpactRegime::from_range(bp.u_range[0], sys.constants.backlash),
                    None => ImpactRegime::from_range(f64::NAN, f64::NAN),
                },
                u_min: bp.u_range[0],
                u_max: bp.u_range[1],
                dynamic_factor: bp.point.dynamic_factor,
            });
            carries[r] = bp.exit;
        }
    }
    if spec.direction == Direction::Down {
        rows.iter_mut().for_each(|r| r.reverse());
    }
    Ok(rows)
}

/// The first windows (`transient` + `sampled` periods, exponent on, `peaks` observing) of
/// `systems` from `starts`: on SIMD lanes ([`steady_runs_observed`]), except one system alone
/// where the lanes are wide (a padded AVX-512 vector costs more than one scalar point; a
/// padded pair on SSE2 or wasm simd128 is still faster than the scalar step).
fn first_windows(
    systems: &[&GearSystem],
    starts: &[State],
    transient: usize,
    sampled: usize,
    peaks: &mut [MeshForcePeaks],
) -> Result<Vec<SteadyRun>, String> {
    if let ([sys], [start], [peaks]) = (systems, starts, &mut *peaks) {
        if Backend::best().width() > 2 {
            let record = Record {
                series: false,
                lyapunov: true,
            };
            let one = run_observed(
                sys,
                *start,
                transient,
                sampled,
                record,
                Integrator::Rk4,
                peaks,
            );
            return Ok(vec![one.map_err(|e| e.to_string())?]);
        }
    }
    steady_runs_observed(systems, starts, transient, sampled, true, peaks)
        .map_err(|e| e.to_string())
}

/// Solve the rows `rows` (indices into the y axis) of a map in groups of [`LANE_ROWS`]
/// ([`solve_row_group`]), the groups on all cores natively (rayon) and in order on wasm32;
/// `progress(row)` is called as each row finishes. Every pixel is its row's continuation, so
/// the pixels never depend on the number of threads, the grouping or the shard.
pub fn solve_rows(
    params: &GearPairParams,
    base: &Controls,
    spec: &MapSpec,
    window: &Window,
    rows: &[usize],
    progress: impl Fn(usize) + Sync,
) -> Result<Vec<Vec<Pixel>>, String> {
    let families = control_rows(params, base, spec, window);
    solve_rows_in(&families, spec, window, rows, progress)
}

/// [`solve_rows`] over any row families ([`solve_row_group_in`]).
pub fn solve_rows_in<F: Family>(
    rows_of: &(impl Fn(f64) -> F + Sync),
    spec: &MapSpec,
    window: &Window,
    rows: &[usize],
    progress: impl Fn(usize) + Sync,
) -> Result<Vec<Vec<Pixel>>, String> {
    let ys = spec.y.values();
    let one = |group: &[usize]| -> Result<Vec<Vec<Pixel>>, String> {
        let gy = group
            .iter()
            .map(|r| {
                ys.get(*r)
                    .copied()
                    .ok_or_else(|| format!("row {r} is outside the map's {} rows", ys.len()))
            })
            .collect::<Result<Vec<f64>, String>>()?;
        let out = solve_row_group_in(rows_of, spec, &gy, window)?;
        group.iter().for_each(|r| progress(*r));
        Ok(out)
    };
    #[cfg(not(target_arch = "wasm32"))]
    let groups: Vec<Result<Vec<Vec<Pixel>>, String>> = {
        use rayon::prelude::*;
        rows.par_chunks(LANE_ROWS).map(one).collect()
    };
    #[cfg(target_arch = "wasm32")]
    let groups: Vec<Result<Vec<Vec<Pixel>>, String>> = rows.chunks(LANE_ROWS).map(one).collect();
    let mut out = Vec::with_capacity(rows.len());
    for g in groups {
        out.extend(g?);
    }
    Ok(out)
}

/// Solve a whole map or one shard of it: the shard's rows ([`Shard::rows`]), validated
/// first. Returns the rows in ascending row order, each in ascending x.
pub fn solve(
    params: &GearPairParams,
    base: &Controls,
    spec: &MapSpec,
    window: &Window,
    shard: Shard,
    progress: impl Fn(usize) + Sync,
) -> Result<Vec<Vec<Pixel>>, String> {
    spec.validate(base).map_err(|e| e.to_string())?;
    let rows: Vec<usize> = shard.rows(spec.y.count).collect();
    solve_rows(params, base, spec, window, &rows, progress)
}

/// [`steady::run`](super::steady::run) of several parameter points at once on SIMD lanes
/// ([`LaneSet`]), without the recorded series: each result equals the scalar run's bit for
/// bit (its section, u range, LLE sums, divergence). A diverged lane is frozen at the period
/// it diverged in, as the scalar run stops there.
///
/// This is the first window of [`analyse`](super::point::analyse) (then
/// [`analyse_run`]), for the rows of [`solve_row_group`].
pub fn steady_runs(
    systems: &[&GearSystem],
    starts: &[State],
    transient: usize,
    sampled: usize,
    lyapunov: bool,
) -> Result<Vec<SteadyRun>, LaneError> {
    let mut none = vec![(); systems.len()];
    steady_runs_observed(systems, starts, transient, sampled, lyapunov, &mut none)
}

/// [`steady_runs`] with `observers[l]` seeing every step of lane `l`'s sampled window, as
/// [`run_observed`] shows it to its observer: the same states in the same order (the
/// window's start, then the state after each step, up to and including the period a lane
/// diverged in), so e.g. a [`MeshForcePeaks`] ends bit-equal to the scalar run's.
pub fn steady_runs_observed<O: SampleObserver>(
    systems: &[&GearSystem],
    starts: &[State],
    transient: usize,
    sampled: usize,
    lyapunov: bool,
    observers: &mut [O],
) -> Result<Vec<SteadyRun>, LaneError> {
    let set = LaneSet::new(systems)?;
    for len in [starts.len(), observers.len()] {
        if len != systems.len() {
            return Err(LaneError::Length {
                expected: systems.len(),
                got: len,
            });
        }
    }
    let n = set.steps_per_period();
    let mut out: Vec<SteadyRun> = systems
        .iter()
        .zip(starts)
        .map(|(s, x)| SteadyRun {
            final_state: *x,
            poincare: Vec::with_capacity(sampled),
            u: Vec::new(),
            du: Vec::new(),
            u_min: f64::INFINITY,
            u_max: f64::NEG_INFINITY,
            exponent: ExponentSum::EMPTY,
            diverged: false,
            period: s.constants.mesh_period(),
        })
        .collect();
    let mut x: Vec<State> = starts.to_vec();
    let mut w: Vec<State> = vec![initial_tangent(); starts.len()];
    let mut done = vec![false; starts.len()];
    let warmup = if lyapunov {
        aligning_periods(transient)
    } else {
        0
    };
    for p in 0..transient {
        if p + warmup >= transient {
            set.period_with_tangent(&mut x, &mut w, None)?;
            w.iter_mut().for_each(|w| {
                renormalise(w);
            });
        } else {
            set.period(&mut x, None)?;
        }
        for l in 0..x.len() {
            if !done[l] && !sane(&x[l]) {
                done[l] = true;
                out[l].diverged = true;
                out[l].final_state = x[l];
            }
        }
    }
    let mut ranges = vec![[f64::INFINITY, f64::NEG_INFINITY]; x.len()];
    if sampled > 0 {
        for (l, o) in observers.iter_mut().enumerate() {
            if !done[l] {
                o.sample(0, &x[l]);
            }
        }
    }
    for _ in 0..sampled {
        let mut observe = |l: usize, k: usize, s: &State| {
            if !done[l] {
                observers[l].sample((k + 1) % n, s);
            }
        };
        let tangents = if lyapunov { Some(&mut w[..]) } else { None };
        set.period_observed(&mut x, tangents, Some(&mut ranges), &mut observe)?;
        for l in 0..x.len() {
            if done[l] {
                continue;
            }
            let o = &mut out[l];
            o.u_min = ranges[l][0];
            o.u_max = ranges[l][1];
            o.final_state = x[l];
            if lyapunov {
                o.exponent.renormalise(&mut w[l]);
            }
            if !sane(&x[l]) {
                o.diverged = true;
                done[l] = true;
                continue;
            }
            o.poincare.push(x[l]);
        }
    }
    for (o, (x, d)) in out.iter_mut().zip(x.iter().zip(&done)) {
        if !d {
            o.final_state = *x;
        }
    }
    Ok(out)
}
