//! Analysis of one parameter set: steady state, classification (refined by a longer window or
//! by Newton shooting when the first look is ambiguous), LLE.

use crate::model::{GearSystem, State};

use super::classify::{
    by_exponent, detect_period, lle_zero_band, period_candidates, Motion, MAX_PERIOD,
};
use super::lyapunov::{converged_exponent, initial_tangent, Convergence, ExponentSum};
use super::shooting::{least_period, shoot, PeriodicOrbit};
use super::steady::{
    run, run_observed, Integrator, PeriodMap, Record, SampleObserver, Sampling, SteadyRun,
    ALIGN_PERIODS,
};
use super::Window;

/// The analysis of one steady state.
#[derive(Debug, Clone, PartialEq)]
pub struct PointAnalysis {
    /// The run over the requested window (its series and section are what the user sees).
    pub run: SteadyRun,
    /// The type of the steady motion (period-n, quasi-periodic, chaotic or diverged).
    pub motion: Motion,
    /// LLE per unit τ: exact, ln|μ_max|/(nT), for an orbit confirmed by shooting; otherwise
    /// the finite-window estimate (or the converged one, after [`converge_exponent`]).
    pub lle: f64,
    /// The finite-window estimate per unit τ (over the extended window when one was needed).
    pub lle_window: f64,
    /// Standard error of `lle`: 0 when exact, NaN when not estimated (a plain window).
    pub lle_error: f64,
    /// The tangent growth behind `lle_window`.
    pub exponent: ExponentSum,
    /// The periodic orbit found by shooting, when the motion is periodic and shooting converged.
    pub orbit: Option<PeriodicOrbit>,
    /// State to continue from (end of the last integrated window).
    pub final_state: State,
}

/// The first look at a run, without refinement: diverged, a repeating section (period-n), or
/// the LLE's verdict (quasi-periodic or chaotic).
pub fn first_look(run: SteadyRun) -> PointAnalysis {
    let lle = run.lle();
    let motion = if run.diverged {
        Motion::Diverged
    } else if let Some(n) = detect_period(&run.poincare, MAX_PERIOD) {
        Motion::Periodic(n as u32)
    } else {
        by_exponent(lle, run.exponent.periods as f64 * run.period)
    };
    PointAnalysis {
        final_state: run.final_state,
        motion,
        lle,
        lle_window: lle,
        lle_error: f64::NAN,
        exponent: run.exponent,
        orbit: None,
        run,
    }
}

impl PointAnalysis {
    /// LLE per mesh period (`lle` × T).
    pub fn lle_per_period(&self) -> f64 {
        self.lle * self.run.period
    }

    /// Set the orbit (if any), its period as the motion, and its exact exponent as `lle`.
    fn with_orbit(mut self, orbit: Option<PeriodicOrbit>) -> Self {
        if let Some(o) = &orbit {
            self.motion = Motion::Periodic(o.period as u32);
            self.lle = o.lle(self.run.period);
            self.lle_error = 0.0;
        }
        self.orbit = orbit;
        self
    }
}

/// A section whose n-step residual is within this many repeat tolerances (about a tenth of its
/// spread) is worth a shooting attempt for period n.
const NEARLY_REPEATS: f64 = 1e4;

/// How many extra sampled windows an ambiguous state gets.
const EXTENSIONS: usize = 3;

/// Steady state from `x0` over `window`, classified. An ambiguous result (no repeat but
/// LLE < 0, or |LLE| inside the zero band) is looked at again over a window `EXTENSIONS`
/// times longer, and candidate periods are confirmed by Newton shooting (which also gives the
/// Floquet multipliers).
pub fn analyse(sys: &GearSystem, x0: State, window: &Window, series: bool) -> PointAnalysis {
    analyse_observed(sys, x0, window, series, &mut ())
}

/// [`analyse`] with `observer` seeing every step of the requested window (the run the user
/// sees, [`PointAnalysis::run`]; not the extensions), in the same pass.
pub fn analyse_observed<O: SampleObserver>(
    sys: &GearSystem,
    x0: State,
    window: &Window,
    series: bool,
    observer: &mut O,
) -> PointAnalysis {
    let run0 = match run_observed(
        sys,
        x0,
        window.transient_periods as usize,
        window.sampled_periods as usize,
        Record {
            series,
            lyapunov: true,
        },
        Integrator::Rk4,
        observer,
    ) {
        Ok(r) => r,
        Err(_) => unreachable!("RK4 never fails"),
    };
    analyse_run(sys, run0, window)
}

/// [`analyse`] after its first window: `run0` is `steady::run` over `window` with the
/// exponent on (computed here or elsewhere, e.g. several points at once on SIMD lanes with
/// `analysis::map::steady_runs`, which gives the same bits).
pub fn analyse_run(sys: &GearSystem, run0: SteadyRun, window: &Window) -> PointAnalysis {
    let sampled = window.sampled_periods as usize;
    let mut result = first_look(run0);
    let t = result.run.period;
    match result.motion {
        Motion::Diverged => return result,
        Motion::Periodic(n) => {
            let orbit =
                shoot(sys, &result.final_state, n as usize, 6).map(|o| least_period(sys, o));
            return result.with_orbit(orbit);
        }
        _ => {}
    }
    let mut exponent = result.exponent;
    let mut lle = result.lle;
    if lle < lle_zero_band(exponent.periods as f64 * t) {
        let mut x = result.final_state;
        for _ in 0..EXTENSIONS {
            let more = run(
                sys,
                x,
                0,
                sampled,
                Record {
                    series: false,
                    lyapunov: true,
                },
            );
            if more.diverged {
                result.motion = Motion::Diverged;
                result.final_state = more.final_state;
                return result;
            }
            x = more.final_state;
            exponent = exponent.merge(&more.exponent);
            lle = exponent.rate(t);
            if let Some(n) = detect_period(&more.poincare, MAX_PERIOD) {
                result.motion = Motion::Periodic(n as u32);
                result.set_window(lle, exponent);
                result.final_state = x;
                let orbit = shoot(sys, &x, n, 6).map(|o| least_period(sys, o));
                return result.with_orbit(orbit);
            }
            if lle > lle_zero_band(exponent.periods as f64 * t) {
                break;
            }
            if lle < 0.0 {
                // A slowly converging orbit (|μ| close to 1) has not settled to the repeat
                // tolerance yet; Newton shooting converges on it regardless of |μ|.
                for n in period_candidates(&more.poincare, MAX_PERIOD, 3, NEARLY_REPEATS) {
                    if let Some(orbit) = shoot(sys, &x, n, 8).map(|o| least_period(sys, o)) {
                        result.final_state = orbit.state;
                        result.set_window(lle, exponent);
                        return result.with_orbit(Some(orbit));
                    }
                }
            }
        }
        result.final_state = x;
    }
    result.set_window(lle, exponent);
    result.motion = by_exponent(lle, exponent.periods as f64 * t);
    result
}

impl PointAnalysis {
    /// Record the (extended) window estimate as both `lle` and `lle_window`.
    fn set_window(&mut self, lle: f64, exponent: ExponentSum) {
        self.lle = lle;
        self.lle_window = lle;
        self.exponent = exponent;
    }
}

/// For quasi-periodic or chaotic motion, align a fresh tangent vector over [`ALIGN_PERIODS`]
/// from the analysis' final state, then run the exponent on until it has converged to
/// `target` ([`converged_exponent`], the window's growth included) and set `lle` and its error
/// bar `lle_error`; the motion is re-read from the converged value.
/// Periodic (exact exponent) and diverged analyses are left as they are.
pub fn converge_exponent(sys: &GearSystem, a: &mut PointAnalysis, target: &Convergence) {
    if !matches!(a.motion, Motion::QuasiPeriodic | Motion::Chaotic) {
        return;
    }
    let est = converged_exponent_from(sys, a.final_state, a.exponent, target);
    a.lle = est.rate;
    a.lle_error = est.error;
    if est.rate.is_finite() {
        a.motion = by_exponent(est.rate, est.sum.periods as f64 * a.run.period);
    }
}

/// The exponent run on from a state on the attractor until it has converged to `target`
/// (after 20 periods of tangent alignment), `prior` (an earlier window's growth from the
/// same motion) included in the mean: the estimate and error bar [`converge_exponent`] reports.
pub fn converged_exponent_from(
    sys: &GearSystem,
    x0: State,
    prior: ExponentSum,
    target: &Convergence,
) -> super::lyapunov::ExponentEstimate {
    let t = sys.constants.mesh_period();
    let mut map = PeriodMap::new(sys, super::steady::Integrator::Rk4);
    let mut x = x0;
    let mut w: State = initial_tangent();
    let mut align = ExponentSum::EMPTY;
    for _ in 0..ALIGN_PERIODS {
        let _ = map.advance(&mut x, Some(&mut w), Sampling::PeriodEnd, |_, _| {});
        align.renormalise(&mut w);
    }
    converged_exponent(
        |x, w| {
            let _ = map.advance(x, Some(w), Sampling::PeriodEnd, |_, _| {});
        },
        &mut x,
        &mut w,
        t,
        prior,
        target,
    )
}

/// [`converged_exponent_from`] for many (system, state) pairs at once (no prior window), each
/// estimate bit for bit the one that function gives: the tangent flows run on SIMD lanes
/// ([`LaneSet`](crate::integrate::lanes::LaneSet), whose periods equal the scalar RK4 periods), and a lane whose exponent has
/// converged takes the next pair. Natively the pairs are shared among rayon's threads.
pub fn converged_exponents_from(
    jobs: &[(&GearSystem, State)],
    target: &Convergence,
) -> Vec<super::lyapunov::ExponentEstimate> {
    #[cfg(not(target_arch = "wasm32"))]
    {
        use rayon::prelude::*;
        let threads = rayon::current_num_threads().clamp(1, jobs.len().max(1));
        let parts: Vec<Vec<(usize, super::lyapunov::ExponentEstimate)>> = (0..threads)
            .into_par_iter()
            .map(|t| {
                let mine: Vec<usize> = (t..jobs.len()).step_by(threads).collect();
                let part: Vec<(&GearSystem, State)> = mine.iter().map(|&j| jobs[j]).collect();
                mine.into_iter()
                    .zip(exponents_on_lanes(&part, target))
                    .collect()
            })
            .collect();
        let mut out: Vec<Option<super::lyapunov::ExponentEstimate>> = vec![None; jobs.len()];
        for (j, est) in parts.into_iter().flatten() {
            out[j] = Some(est);
        }
        out.into_iter()
            .map(|e| e.expect("every pair run"))
            .collect()
    }
    #[cfg(target_arch = "wasm32")]
    exponents_on_lanes(jobs, target)
}

/// One lane's converging exponent in [`exponents_on_lanes`].
struct LaneExponent {
    job: usize,
    aligned: usize,
    in_batch: usize,
    batch: ExponentSum,
    batches: super::lyapunov::ExponentBatches,
}

/// [`converged_exponents_from`] on one thread: as many lanes as the backend's vector holds,
/// refilled from `jobs` as their exponents converge.
fn exponents_on_lanes(
    jobs: &[(&GearSystem, State)],
    target: &Convergence,
) -> Vec<super::lyapunov::ExponentEstimate> {
    use super::lyapunov::{renormalise, ExponentBatches, EXPONENT_BATCH};
    use crate::integrate::lanes::{Backend, LaneSet};
    let width = Backend::best().width();
    let mut out = vec![None; jobs.len()];
    let (mut lanes, mut x, mut w) = (Vec::new(), Vec::new(), Vec::new());
    let mut next = 0;
    let mut set: Option<LaneSet> = None;
    loop {
        while lanes.len() < width && next < jobs.len() {
            let (sys, start) = jobs[next];
            lanes.push(LaneExponent {
                job: next,
                aligned: 0,
                in_batch: 0,
                batch: ExponentSum::EMPTY,
                batches: ExponentBatches::new(ExponentSum::EMPTY, sys.constants.mesh_period()),
            });
            x.push(start);
            w.push(initial_tangent());
            next += 1;
            set = None;
        }
        if lanes.is_empty() {
            break;
        }
        if set.is_none() {
            let systems: Vec<&GearSystem> = lanes.iter().map(|l| jobs[l.job].0).collect();
            match LaneSet::new(&systems) {
                Ok(s) => set = Some(s),
                Err(_) => {
                    // no lanes for these systems: each one on its own
                    for l in lanes.drain(..) {
                        let (sys, start) = jobs[l.job];
                        out[l.job] = Some(converged_exponent_from(
                            sys,
                            start,
                            ExponentSum::EMPTY,
                            target,
                        ));
                    }
                    x.clear();
                    w.clear();
                    continue;
                }
            }
        }
        let lane_set = set.as_ref().expect("built above");
        lane_set
            .period_with_tangent(&mut x, &mut w, None)
            .expect("one state and tangent per lane");
        let mut l = 0;
        while l < lanes.len() {
            let growth = renormalise(&mut w[l]);
            let lane = &mut lanes[l];
            let done = if lane.aligned < ALIGN_PERIODS {
                lane.aligned += 1;
                None
            } else {
                lane.batch.add(growth);
                lane.in_batch += 1;
                if lane.in_batch == EXPONENT_BATCH {
                    lane.in_batch = 0;
                    let batch = std::mem::replace(&mut lane.batch, ExponentSum::EMPTY);
                    lane.batches.add(batch, target)
                } else {
                    None
                }
            };
            match done {
                Some(est) => {
                    out[lane.job] = Some(est);
                    lanes.swap_remove(l);
                    x.swap_remove(l);
                    w.swap_remove(l);
                    set = None;
                }
                None => l += 1,
            }
        }
    }
    out.into_iter()
        .map(|e| e.expect("every pair run"))
        .collect()
}
