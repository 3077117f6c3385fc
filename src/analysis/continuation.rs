//! Sweeps as continuations: within a direction every value starts from what the
//! previous value handed on, as a slow speed change on a test rig does, and periodic orbits are
//! continued as orbits.
//!
//! **One value** ([`solve_value`]). When the previous value handed on a confirmed periodic
//! orbit, Newton shooting from it (secant predictor over the last two values) finds this value's
//! orbit, its stability read from the Floquet multipliers: a stable orbit needs no transient.
//! Where Newton fails (the branch ended: a fold) or the orbit is unstable (period doubling,
//! Neimark-Sacker), the attractor is found by time integration ([`analyse`](super::point::analyse)) from the last
//! state, discarding the window's whole transient after such a jump and a third of it from the
//! previous value's quasi-periodic or chaotic motion ([`transient_periods`]). A value hands on a
//! [`Carry`]: the state to start from and, for a confirmed orbit, the orbit itself.
//!
//! **Dynamic factor.** Each value carries K_v = max F_d / F_m ([`MeshForcePeaks`]): over one
//! period of its confirmed orbit (integrated once with the observer, the same periods
//! [`orbit_points`] integrates), or over the sampled window of its time integration (observed
//! in the same pass).
//!
//! **Canonical hand-over.** A confirmed orbit is handed on as one *canonical* point: of its n
//! section points the lexicographically least after rounding every coordinate to a multiple of
//! [`QUANTUM`]. Two runs that reach the same orbit from different starts (their Newton iterates
//! differ by rounding noise) then hand on the same `Carry`, bit for bit.
//!
//! **Parallel = sequential.** A chunk ([`ChunkPlan`]) solved *speculatively* starts from rest
//! at its lead-in values; its [`ChunkResult::entry`] is what the lead-in handed to its first
//! value. The boundary walk ([`accepts`]) takes a chunk's speculative result only when its entry
//! equals, bit for bit, the exit of the chunk before it as finally solved; otherwise the chunk is
//! re-solved from that exit ([`solve_chunk`] with `Some(start)`). Because a chunk's result is a
//! deterministic function of its entry, every accepted chunk is exactly what the sequential run
//! ([`run_sequential`]) computes, so the sweep equals the sequential continuation for any number
//! of threads or workers. Entries agree when the lead-in and the true predecessor reach the same
//! periodic orbit; chunks starting on quasi-periodic or chaotic motion, or on the other branch of
//! a coexistence range, are re-solved. With `reset` every value starts from rest and every chunk
//! is accepted.
//!
//! **For a worker pool** the walk is four pure steps per direction: `plan_chunks` → `solve_chunk
//! (plan, None)` on any worker, in any order → walking the plans in order, `accepts(previous,
//! speculative)` → if not, `solve_chunk(plan, Some(previous.exit()))`. `run_continued` (native) does
//! this on rayon: one walker per direction (all cores when there are as many directions as
//! cores), and speculative chunks on any further threads, far end first.

use serde::{Deserialize, Serialize};

use crate::model::{DimensionlessSystem, GearSystem, State, REST};

use super::classify::Motion;
use super::engineering::{MeshForcePeaks, WindowState};
use super::point::{analyse_observed, PointAnalysis};
use super::shooting::{least_period, newton_orbit, PeriodicOrbit};
use super::steady::{Integrator, PeriodMap, Sampling};
use super::sweep::{ChunkPlan, Direction, SweepPoint, SweepRunError};
use super::Window;

/// Grid of the canonical hand-over state, in units of b_c (2⁻²⁴ ≈ 6e-8): far above the rounding
/// noise of a converged Newton point, far below anything that changes the next value's attractor.
pub const QUANTUM: f64 = 1.0 / 16_777_216.0;

/// Newton iterations allowed when continuing an orbit from the previous value.
pub const NEWTON_ITERATIONS: usize = 8;

/// A continued orbit may move at most this far (‖Δx‖∞ relative to 1 + ‖x‖∞) from the previous
/// value's, plus [`STEP_GROWTH`] times the secant's last step; a farther Newton limit is another
/// orbit (past a fold Newton may land on the coexisting branch), and counts as the branch ending.
pub const MAX_ORBIT_STEP: f64 = 0.05;

/// How much faster than over the last step a continued orbit may move (near a fold it speeds up
/// like the square root of the distance).
pub const STEP_GROWTH: f64 = 4.0;

/// A confirmed periodic orbit handed from one value to the next.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OrbitSeed {
    /// Parameter value it was found at.
    pub value: f64,
    /// Period in mesh periods.
    pub period: usize,
    /// Its canonical point on the section.
    pub state: State,
    /// The same orbit's canonical point at the value before (for the secant predictor).
    pub previous: Option<(f64, State)>,
}

/// What one value hands to the next.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Carry {
    /// State to start time integration from.
    pub state: State,
    /// The orbit to continue by Newton, when the value's motion was a confirmed orbit.
    pub orbit: Option<OrbitSeed>,
}

impl Carry {
    /// Rest, no orbit: the start of every direction (and of every value with `reset`).
    pub const REST: Carry = Carry {
        state: REST,
        orbit: None,
    };
}

/// Extremes of each coordinate over an orbit (every RK4 step of its n periods), the monitors
/// of grazing: min u against ±b, ȳ_i against ±b̄_i.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Extrema {
    /// Least value of each coordinate.
    pub min: State,
    /// Greatest value of each coordinate.
    pub max: State,
}

/// How a value was solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Route {
    /// Newton from the previous value's orbit (no time integration).
    Newton,
    /// Time integration from the handed-on state.
    Integrated,
}

/// One value of a continued branch (on the wire in `protocol::ChunkAnswer` and
/// `protocol::Request::SweepEvents`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BranchPoint {
    /// The column as drawn and written.
    pub point: SweepPoint,
    /// Newton continuation or time integration.
    pub route: Route,
    /// The confirmed (stable) periodic orbit, if the motion is periodic.
    pub orbit: Option<PeriodicOrbit>,
    /// The previous value's orbit continued to this value when it exists but is unstable
    /// (the multipliers that crossed the unit circle).
    pub lost: Option<PeriodicOrbit>,
    /// The previous value's orbit could not be continued here (its branch ended).
    pub branch_ended: bool,
    /// Coordinate extremes over the confirmed orbit.
    pub extrema: Option<Extrema>,
    /// Range of u over the Poincaré points (the attractor's size on the section).
    pub section_size: f64,
    /// Range [min, max] of u over every step: of the confirmed orbit, else of the sampled window.
    pub u_range: [f64; 2],
    /// What this value hands to the next.
    pub exit: Carry,
}

impl BranchPoint {
    /// A value that gives no pair to solve ([`SweepRunError::Invalid`]): motion
    /// [`Motion::Invalid`], nothing sampled, the exponent and K_v NaN ("not computed"), and
    /// rest handed on (the next value starts afresh, as after a jump).
    pub fn invalid(value: f64, direction: Direction) -> Self {
        BranchPoint {
            point: SweepPoint {
                direction,
                value,
                poincare: Vec::new(),
                motion: Motion::Invalid,
                lle: f64::NAN,
                dynamic_factor: f64::NAN,
            },
            route: Route::Integrated,
            orbit: None,
            lost: None,
            branch_ended: false,
            extrema: None,
            section_size: 0.0,
            u_range: [f64::NAN, f64::NAN],
            exit: Carry::REST,
        }
    }
}

/// The system at `value`, or `None` where the value gives no pair to solve (any other error
/// stops the sweep).
fn valid_system(family: &impl Family, value: f64) -> Result<Option<GearSystem>, SweepRunError> {
    match family.system_at(value) {
        Ok(sys) => Ok(Some(sys)),
        Err(SweepRunError::Invalid(_)) => Ok(None),
        Err(e) => Err(e),
    }
}

/// [`solve_value`] over a family: a value that gives no pair is [`BranchPoint::invalid`].
fn solve_in_family(
    family: &impl Family,
    value: f64,
    direction: Direction,
    window: &Window,
    carry: &Carry,
) -> Result<BranchPoint, SweepRunError> {
    Ok(match valid_system(family, value)? {
        Some(sys) => solve_value(&sys, value, direction, window, carry),
        None => BranchPoint::invalid(value, direction),
    })
}

fn sup(x: &State) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

fn quantise(x: &State) -> State {
    x.map(|v| (v / QUANTUM).round() * QUANTUM)
}

/// The start guess for `value` from a seed: the secant through its last two points.
fn predict(seed: &OrbitSeed, value: f64) -> State {
    match seed.previous {
        Some((v0, x0)) if v0 != seed.value => {
            let r = (value - seed.value) / (seed.value - v0);
            std::array::from_fn(|i| seed.state[i] + r * (seed.state[i] - x0[i]))
        }
        _ => seed.state,
    }
}

/// Continue `seed` to this system by Newton (predictor first, then the seed's own point).
pub fn continue_orbit(sys: &GearSystem, seed: &OrbitSeed, value: f64) -> Option<PeriodicOrbit> {
    let near = |o: &PeriodicOrbit| {
        let d = o
            .state
            .iter()
            .zip(&seed.state)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        let last = seed.previous.map_or(0.0, |(_, p)| {
            p.iter()
                .zip(&seed.state)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
        });
        d <= MAX_ORBIT_STEP * (1.0 + sup(&seed.state)) + STEP_GROWTH * last
    };
    let guess = predict(seed, value);
    newton_orbit(sys, &guess, seed.period, NEWTON_ITERATIONS)
        .filter(near)
        .or_else(|| {
            (guess != seed.state)
                .then(|| newton_orbit(sys, &seed.state, seed.period, NEWTON_ITERATIONS))
                .flatten()
                .filter(near)
        })
}

/// The orbit's n section points (starting at its own point) and its coordinate extremes, over
/// n periods of the period map.
pub fn orbit_points(sys: &GearSystem, orbit: &PeriodicOrbit) -> (Vec<State>, Extrema) {
    orbit_points_observed(sys, orbit, |_, _| {})
}

/// [`orbit_points`] with `each(k, x)` seeing the state after every RK4 step k of the orbit's
/// n periods (as [`PeriodMap::advance`] hands them on).
pub fn orbit_points_observed(
    sys: &GearSystem,
    orbit: &PeriodicOrbit,
    each: impl FnMut(usize, &State),
) -> (Vec<State>, Extrema) {
    section_points_observed(sys, &orbit.state, orbit.period, each)
}

/// The section points of the motion from `x` over `periods` periods of the period map (from
/// `x` itself) and its coordinate extremes over every RK4 step, `each(k, x)` seeing each step.
pub fn section_points_observed(
    sys: &GearSystem,
    x: &State,
    periods: usize,
    mut each: impl FnMut(usize, &State),
) -> (Vec<State>, Extrema) {
    let mut map = PeriodMap::new(sys, Integrator::Rk4);
    let mut x = *x;
    let mut ext = Extrema { min: x, max: x };
    let mut pts = vec![x];
    for k in 0..periods {
        let _ = map.advance(&mut x, None, Sampling::PeriodEnd, |k, s| {
            each(k, s);
            for (d, v) in s.iter().enumerate() {
                ext.min[d] = ext.min[d].min(*v);
                ext.max[d] = ext.max[d].max(*v);
            }
        });
        if k + 1 < periods {
            pts.push(x);
        }
    }
    (pts, ext)
}

/// An orbit's section points, coordinate extremes and dynamic factor, from one integration of
/// its n periods.
#[derive(Debug, Clone, PartialEq)]
pub struct OrbitProfile {
    /// Its n section points, from its own point.
    pub points: Vec<State>,
    /// Coordinate extremes over every RK4 step.
    pub extrema: Extrema,
    /// K_v = max F_d / F_m over the n periods ([`MeshForcePeaks`]); 0 when not settled.
    pub dynamic_factor: f64,
}

/// The [`OrbitProfile`] of the orbit through `x` of period `periods` (stable or not).
pub fn orbit_profile(sys: &GearSystem, x: &State, periods: usize) -> OrbitProfile {
    let mut peaks = MeshForcePeaks::of_system(sys);
    let (points, extrema) = section_points_observed(sys, x, periods, |k, s| peaks.sample(k, s));
    OrbitProfile {
        points,
        extrema,
        dynamic_factor: settled_factor(peaks.finish(periods * sys.steps_per_period())),
    }
}

/// K_v of a settled window, 0 otherwise (diverged or empty).
fn settled_factor(p: super::engineering::ForcePeaks) -> f64 {
    if p.state == WindowState::Settled {
        p.dynamic_factor
    } else {
        0.0
    }
}

fn section_size(pts: &[[f64; 2]]) -> f64 {
    let (lo, hi) = pts
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p[0]), hi.max(p[0]))
        });
    if lo.is_finite() {
        hi - lo
    } else {
        f64::NAN
    }
}

/// A value whose motion is the confirmed orbit `orbit`: its section points repeated over the
/// sampled window, the exact exponent, and the canonical hand-over.
fn from_orbit(
    sys: &GearSystem,
    value: f64,
    direction: Direction,
    window: &Window,
    orbit: PeriodicOrbit,
    before: Option<&OrbitSeed>,
    route: Route,
) -> BranchPoint {
    let OrbitProfile {
        points: pts,
        extrema,
        dynamic_factor,
    } = orbit_profile(sys, &orbit.state, orbit.period);
    let sampled = (window.sampled_periods as usize).max(pts.len());
    let poincare: Vec<[f64; 2]> = (0..sampled)
        .map(|k| {
            let p = &pts[(k + 1) % pts.len()];
            [p[2], p[5]]
        })
        .collect();
    let canonical = pts
        .iter()
        .map(quantise)
        .min_by(|a, b| {
            a.iter()
                .zip(b)
                .map(|(x, y)| x.total_cmp(y))
                .find(|o| o.is_ne())
                .unwrap_or(std::cmp::Ordering::Equal)
        })
        .unwrap_or(orbit.state);
    let previous = before
        .filter(|s| s.period == orbit.period)
        .map(|s| (s.value, s.state));
    BranchPoint {
        point: SweepPoint {
            direction,
            value,
            motion: Motion::Periodic(orbit.period as u32),
            lle: orbit.lle(sys.constants.mesh_period()),
            poincare: poincare.clone(),
            dynamic_factor,
        },
        route,
        section_size: section_size(&poincare),
        u_range: [extrema.min[2], extrema.max[2]],
        exit: Carry {
            state: canonical,
            orbit: Some(OrbitSeed {
                value,
                period: orbit.period,
                state: canonical,
                previous,
            }),
        },
        orbit: Some(orbit),
        lost: None,
        branch_ended: false,
        extrema: Some(extrema),
    }
}

/// Solve one value from what the previous value handed on (see the module docs):
/// [`solve_by_newton`], else [`solve_integrated`] over [`analyse`](super::point::analyse) from the handed-on state.
pub fn solve_value(
    sys: &GearSystem,
    value: f64,
    direction: Direction,
    window: &Window,
    carry: &Carry,
) -> BranchPoint {
    match solve_by_newton(sys, value, direction, window, carry) {
        Ok(bp) => bp,
        Err(fallback) => solve_after(sys, value, direction, window, carry, fallback),
    }
}

/// The integrated half of [`solve_value`], once Newton gave `fallback`: the point analysis of
/// `carry.state` over the window with [`transient_periods`], observed for K_v.
pub fn solve_after(
    sys: &GearSystem,
    value: f64,
    direction: Direction,
    window: &Window,
    carry: &Carry,
    fallback: Fallback,
) -> BranchPoint {
    let mut peaks = MeshForcePeaks::of_system(sys);
    let started = Window {
        transient_periods: transient_periods(window, carry, &fallback),
        ..*window
    };
    let a = analyse_observed(sys, carry.state, &started, false, &mut peaks);
    solve_integrated(sys, value, direction, window, a, fallback, Some(&peaks))
}

/// Mesh periods a value integrated from `carry` discards before sampling, once Newton gave
/// `fallback`: the window's whole transient from rest, and where the previous value's orbit
/// ended or lost stability here (the motion moves to another attractor: a jump);
/// [`Window::continued_transient_periods`] from the previous value's quasi-periodic or
/// chaotic motion, which one grid step of the swept parameter leaves next to this value's
/// attractor.
pub fn transient_periods(window: &Window, carry: &Carry, fallback: &Fallback) -> u32 {
    let jump = fallback.lost.is_some() || fallback.branch_ended;
    if *carry == Carry::REST || jump {
        window.transient_periods
    } else {
        window.continued_transient_periods()
    }
}

/// What became of the previous value's orbit when Newton did not give this value's motion.
#[derive(Debug, Clone, PartialEq)]
pub struct Fallback {
    /// The continued orbit, unstable here.
    pub lost: Option<PeriodicOrbit>,
    /// The orbit could not be continued.
    pub branch_ended: bool,
}

/// The first half of [`solve_value`]: the handed-on orbit continued by Newton, when it is
/// stable here; otherwise what became of it (then [`solve_integrated`] from `carry.state`).
pub fn solve_by_newton(
    sys: &GearSystem,
    value: f64,
    direction: Direction,
    window: &Window,
    carry: &Carry,
) -> Result<BranchPoint, Fallback> {
    let mut fallback = Fallback {
        lost: None,
        branch_ended: false,
    };
    if let Some(seed) = &carry.orbit {
        match continue_orbit(sys, seed, value) {
            Some(o) if o.is_stable() => {
                let o = least_period(sys, o);
                let before = (o.period == seed.period).then_some(seed);
                return Ok(from_orbit(
                    sys,
                    value,
                    direction,
                    window,
                    o,
                    before,
                    Route::Newton,
                ));
            }
            Some(o) => fallback.lost = Some(o),
            None => fallback.branch_ended = true,
        }
    }
    Err(fallback)
}

/// The second half of [`solve_value`]: the value from `a`, the point analysis of the
/// handed-on state. `peaks` observed `a`'s sampled window (the dynamic factor of a value that
/// is not a confirmed orbit); `None` where nobody observed it (the map's lane path, whose
/// pixels carry no K_v), and then that value's `dynamic_factor` is NaN, "not computed".
pub fn solve_integrated(
    sys: &GearSystem,
    value: f64,
    direction: Direction,
    window: &Window,
    a: PointAnalysis,
    fallback: Fallback,
    peaks: Option<&MeshForcePeaks>,
) -> BranchPoint {
    let mut bp = match a.orbit {
        Some(o) if !a.run.diverged => {
            from_orbit(sys, value, direction, window, o, None, Route::Integrated)
        }
        _ => {
            let poincare: Vec<[f64; 2]> = a.run.poincare.iter().map(|p| [p[2], p[5]]).collect();
            BranchPoint {
                section_size: section_size(&poincare),
                u_range: [a.run.u_min, a.run.u_max],
                point: SweepPoint {
                    direction,
                    value,
                    poincare,
                    motion: a.motion,
                    lle: a.lle,
                    dynamic_factor: peaks.map_or(f64::NAN, |p| {
                        settled_factor(
                            p.finish(window.sampled_periods as usize * sys.steps_per_period()),
                        )
                    }),
                },
                route: Route::Integrated,
                orbit: None,
                lost: None,
                branch_ended: false,
                extrema: None,
                exit: Carry {
                    state: if a.run.diverged { REST } else { a.final_state },
                    orbit: None,
                },
            }
        }
    };
    bp.lost = fallback.lost;
    bp.branch_ended = fallback.branch_ended;
    bp
}

/// A chunk of a continued sweep as solved from one entry.
#[derive(Debug, Clone, PartialEq)]
pub struct ChunkResult {
    /// What the chunk's first value started from (the lead-in's hand-over, or the true
    /// predecessor's).
    pub entry: Carry,
    /// Its values in sweep order.
    pub points: Vec<BranchPoint>,
}

impl ChunkResult {
    /// What the chunk's last value hands on.
    pub fn exit(&self) -> &Carry {
        self.points.last().map_or(&self.entry, |p| &p.exit)
    }

    /// The columns, as drawn and written.
    pub fn sweep_points(&self) -> Vec<SweepPoint> {
        self.points.iter().map(|p| p.point.clone()).collect()
    }
}

/// The system at one value of the swept parameter.
pub trait Family: Sync {
    /// The system at `value`, or why it cannot be built.
    fn system_at(&self, value: f64) -> Result<GearSystem, SweepRunError>;

    /// The constants of Eq. 8 at `value` without the tabulated mesh period (what the event
    /// monitors read, once per pair of values); by default the system's.
    fn constants_at(&self, value: f64) -> Result<DimensionlessSystem, SweepRunError> {
        self.system_at(value).map(|s| s.constants)
    }
}

impl<F: Fn(f64) -> Result<GearSystem, SweepRunError> + Sync> Family for F {
    fn system_at(&self, value: f64) -> Result<GearSystem, SweepRunError> {
        self(value)
    }
}

/// Solve a chunk. `start`: `None` = speculatively, from rest through its lead-in values;
/// `Some(carry)` = from the true predecessor's hand-over (the lead-in is skipped). With
/// `plan.reset` every value starts from rest.
pub fn solve_chunk(
    family: &impl Family,
    plan: &ChunkPlan,
    window: &Window,
    start: Option<&Carry>,
) -> Result<ChunkResult, SweepRunError> {
    window.validate().map_err(SweepRunError::Window)?;
    let mut carry = match start {
        Some(c) => c.clone(),
        None => {
            let mut c = Carry::REST;
            if !plan.reset {
                for &v in &plan.lead_in {
                    c = solve_in_family(family, v, plan.direction, window, &c)?.exit;
                }
            }
            c
        }
    };
    let entry = carry.clone();
    if plan.reset && plan.values.len() > 1 {
        if let Some(points) = solve_from_rest_on_lanes(family, plan, window)? {
            return Ok(ChunkResult { entry, points });
        }
    }
    let mut points = Vec::with_capacity(plan.values.len());
    for &v in &plan.values {
        if plan.reset {
            carry = Carry::REST;
        }
        let bp = solve_in_family(family, v, plan.direction, window, &carry)?;
        carry = bp.exit.clone();
        points.push(bp);
    }
    Ok(ChunkResult { entry, points })
}

/// A rest-start chunk (`plan.reset`): every value is [`solve_value`] from [`Carry::REST`],
/// whose transients from the same start run side by side on SIMD lanes ([`LaneSet`], each
/// lane the scalar RK4 bit for bit), then each value's sampled window, observed for K_v, and
/// its analysis as the scalar solve does them. `None` when the values cannot share lanes
/// (then the scalar loop runs), among them a chunk with a value that gives no pair.
fn solve_from_rest_on_lanes(
    family: &impl Family,
    plan: &ChunkPlan,
    window: &Window,
) -> Result<Option<Vec<BranchPoint>>, SweepRunError> {
    use super::lyapunov::{initial_tangent, renormalise};
    use super::steady::{aligning_periods, empty_run, sampled_window, sane, Record};
    use crate::integrate::lanes::LaneSet;

    let systems = plan
        .values
        .iter()
        .map(|&v| valid_system(family, v))
        .collect::<Result<Option<Vec<GearSystem>>, SweepRunError>>()?;
    let Some(systems) = systems else {
        return Ok(None);
    };
    let refs: Vec<&GearSystem> = systems.iter().collect();
    let Ok(set) = LaneSet::new(&refs) else {
        return Ok(None);
    };
    let (transient, sampled) = (
        window.transient_periods as usize,
        window.sampled_periods as usize,
    );
    let record = Record {
        series: false,
        lyapunov: true,
    };
    // The transient of `steady::run_observed`, every lane at once.
    let lanes = systems.len();
    let mut x = vec![REST; lanes];
    let mut w = vec![initial_tangent(); lanes];
    let mut diverged: Vec<Option<State>> = vec![None; lanes];
    let warmup = aligning_periods(transient);
    let lane_error = |_| SweepRunError::Unfinished(plan.direction);
    for p in 0..transient {
        if p + warmup >= transient {
            set.period_with_tangent(&mut x, &mut w, None)
                .map_err(lane_error)?;
            w.iter_mut().for_each(|w| {
                renormalise(w);
            });
        } else {
            set.period(&mut x, None).map_err(lane_error)?;
        }
        for l in 0..lanes {
            if diverged[l].is_none() && !sane(&x[l]) {
                diverged[l] = Some(x[l]);
            }
        }
    }
    let mut points = Vec::with_capacity(lanes);
    for (l, (sys, &v)) in systems.iter().zip(&plan.values).enumerate() {
        let mut peaks = MeshForcePeaks::of_system(sys);
        let mut out = empty_run(sys, REST, sampled, record);
        let run0 = match diverged[l] {
            Some(at) => {
                out.diverged = true;
                out.final_state = at;
                out
            }
            None => {
                let mut map = PeriodMap::new(sys, Integrator::Rk4);
                match sampled_window(&mut map, x[l], w[l], sampled, record, &mut peaks, out) {
                    Ok(r) => r,
                    Err(_) => unreachable!("RK4 never fails"),
                }
            }
        };
        let a = super::point::analyse_run(sys, run0, window);
        let fallback = Fallback {
            lost: None,
            branch_ended: false,
        };
        points.push(solve_integrated(
            sys,
            v,
            plan.direction,
            window,
            a,
            fallback,
            Some(&peaks),
        ));
    }
    Ok(Some(points))
}

/// Whether `next` (solved from any entry) is what the sequential continuation gives after
/// `previous`: its entry is `previous`'s exit bit for bit, or `reset` makes entries irrelevant.
pub fn accepts(previous: &ChunkResult, next: &ChunkResult, reset: bool) -> bool {
    reset || next.entry == *previous.exit()
}

/// The plans of one direction, in sweep order.
fn direction_plans(plans: &[ChunkPlan], direction: Direction) -> Vec<&ChunkPlan> {
    let mut mine: Vec<&ChunkPlan> = plans.iter().filter(|p| p.direction == direction).collect();
    mine.sort_by_key(|p| p.index);
    mine
}

/// The directions of a plan, in first-appearance order.
fn directions(plans: &[ChunkPlan]) -> Vec<Direction> {
    let mut d: Vec<Direction> = Vec::new();
    for p in plans {
        if !d.contains(&p.direction) {
            d.push(p.direction);
        }
    }
    d
}

/// One direction of a continued sweep: its values in sweep order.
#[derive(Debug, Clone, PartialEq)]
pub struct Branch {
    /// Sweep direction.
    pub direction: Direction,
    /// Its values, in sweep order.
    pub points: Vec<BranchPoint>,
    /// Chunks whose speculative result was taken (the rest were solved from the true
    /// predecessor).
    pub accepted_chunks: usize,
}

/// The plain sequential continuation, one value after the other from rest in each direction:
/// the reference every parallel schedule must equal.
pub fn run_sequential(
    family: &impl Family,
    plans: &[ChunkPlan],
    window: &Window,
) -> Result<Vec<Branch>, SweepRunError> {
    directions(plans)
        .into_iter()
        .map(|direction| {
            let mut carry = Carry::REST;
            let mut points = Vec::new();
            for plan in direction_plans(plans, direction) {
                let c = solve_chunk(family, plan, window, Some(&carry))?;
                carry = c.exit().clone();
                points.extend(c.points);
            }
            Ok(Branch {
                direction,
                points,
                accepted_chunks: 0,
            })
        })
        .collect()
}

/// The boundary walk of one direction over speculative results (`speculative(i)` for its i-th
/// chunk, `None` when there is none yet): accept where [`accepts`], re-solve from the true
/// predecessor otherwise. `done(i)` is told each chunk as it is final.
pub fn walk(
    family: &impl Family,
    plans: &[&ChunkPlan],
    window: &Window,
    mut speculative: impl FnMut(usize) -> Option<ChunkResult>,
    mut done: impl FnMut(usize),
) -> Result<(Vec<BranchPoint>, usize), SweepRunError> {
    let mut points = Vec::new();
    let mut accepted = 0;
    let mut previous: Option<ChunkResult> = None;
    for (i, plan) in plans.iter().enumerate() {
        let start = previous.as_ref().map_or(Carry::REST, |p| p.exit().clone());
        let chunk = match speculative(i) {
            Some(s)
                if previous
                    .as_ref()
                    .map_or(s.entry == Carry::REST, |p| accepts(p, &s, plan.reset)) =>
            {
                accepted += 1;
                s
            }
            _ => solve_chunk(family, plan, window, Some(&start))?,
        };
        done(i);
        points.extend(chunk.points.iter().cloned());
        previous = Some(chunk);
    }
    Ok((points, accepted))
}

/// The continued sweep on all cores (rayon): one walker per direction, speculative chunks on
/// the remaining threads (none when there are no more threads than directions). Equal to
/// [`run_sequential`] for any number of threads; `progress` is told each chunk as it is final.
#[cfg(not(target_arch = "wasm32"))]
pub fn run_continued(
    family: &impl Family,
    plans: &[ChunkPlan],
    window: &Window,
    progress: impl Fn(&ChunkPlan) + Sync,
) -> Result<Vec<Branch>, SweepRunError> {
    use std::sync::Mutex;

    enum Slot {
        Pending,
        Taken,
        Done(Result<ChunkResult, SweepRunError>),
    }
    let dirs = directions(plans);
    let per_dir: Vec<Vec<&ChunkPlan>> = dirs.iter().map(|d| direction_plans(plans, *d)).collect();
    let slots: Vec<Vec<Mutex<Slot>>> = per_dir
        .iter()
        .map(|ps| ps.iter().map(|_| Mutex::new(Slot::Pending)).collect())
        .collect();
    let speculate = rayon::current_num_threads() > dirs.len();
    type Walked = Result<(Vec<BranchPoint>, usize), SweepRunError>;
    let results: Vec<Mutex<Option<Walked>>> = dirs.iter().map(|_| Mutex::new(None)).collect();
    let take = |d: usize, i: usize| -> Option<ChunkResult> {
        let mut s = slots[d][i].lock().unwrap_or_else(|e| e.into_inner());
        match std::mem::replace(&mut *s, Slot::Taken) {
            Slot::Done(Ok(r)) => Some(r),
            _ => None,
        }
    };
    rayon::scope(|scope| {
        for d in 0..dirs.len() {
            let (per_dir, take, results, progress) = (&per_dir, &take, &results, &progress);
            scope.spawn(move |_| {
                let r = walk(
                    family,
                    &per_dir[d],
                    window,
                    |i| take(d, i),
                    |i| progress(per_dir[d][i]),
                );
                *results[d].lock().unwrap_or_else(|e| e.into_inner()) = Some(r);
            });
        }
        if speculate {
            // far end first, interleaving the directions: furthest from the walkers
            let longest = per_dir.iter().map(Vec::len).max().unwrap_or(0);
            for back in 0..longest {
                for d in 0..dirs.len() {
                    let Some(i) = per_dir[d].len().checked_sub(back + 1) else {
                        continue;
                    };
                    if i == 0 {
                        continue;
                    }
                    let (per_dir, slots) = (&per_dir, &slots);
                    scope.spawn(move |_| {
                        {
                            let mut s = slots[d][i].lock().unwrap_or_else(|e| e.into_inner());
                            if !matches!(*s, Slot::Pending) {
                                return;
                            }
                            *s = Slot::Taken;
                        }
                        let r = solve_chunk(family, per_dir[d][i], window, None);
                        let mut s = slots[d][i].lock().unwrap_or_else(|e| e.into_inner());
                        *s = Slot::Done(r);
                    });
                }
            }
        }
    });
    dirs.iter()
        .zip(results)
        .map(|(direction, r)| {
            let (points, accepted_chunks) = r
                .into_inner()
                .unwrap_or_else(|e| e.into_inner())
                .unwrap_or(Err(SweepRunError::Unfinished(*direction)))?;
            Ok(Branch {
                direction: *direction,
                points,
                accepted_chunks,
            })
        })
        .collect()
}
