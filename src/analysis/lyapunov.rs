//! Lyapunov exponents from the variational equations, renormalised once per period
//! (Benettin et al. 1980; Wolf et al. 1985). The gear field is continuous and piecewise linear
//! in the clearances (Eqs. 9-10), so the a.e. Jacobian of Eq. 8 gives the tangent flow.

use nalgebra::DMatrix;

use crate::integrate::{rk4, Linearised};

/// A unit tangent vector with equal components: a generic start direction.
pub fn initial_tangent<const D: usize>() -> [f64; D] {
    [1.0 / (D as f64).sqrt(); D]
}

/// Euclidean norm.
pub fn norm<const D: usize>(v: &[f64; D]) -> f64 {
    v.iter().map(|a| a * a).sum::<f64>().sqrt()
}

/// Renormalise a tangent vector to unit length and return ln of its length (its growth since
/// the last renormalisation); a zero or non-finite vector is reset to [`initial_tangent`] and
/// gives NaN.
#[inline]
pub fn renormalise<const D: usize>(w: &mut [f64; D]) -> f64 {
    let n = norm(w);
    if n > 0.0 && n.is_finite() {
        w.iter_mut().for_each(|a| *a /= n);
        libm::log(n)
    } else {
        *w = initial_tangent();
        f64::NAN
    }
}

/// The one exponent accumulator (Benettin et al. 1980): the sum of ln growth of the tangent
/// vector over renormalised periods, with the sums a batch-means error bar needs. Every
/// exponent the crate reports (steady runs, RK4 and adaptive, single points, sweeps, the
/// Lorenz check) is summed here.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ExponentSum {
    /// Σ ln growth over the periods added.
    pub log_growth: f64,
    /// Periods added.
    pub periods: usize,
}

impl ExponentSum {
    /// Nothing accumulated.
    pub const EMPTY: Self = Self {
        log_growth: 0.0,
        periods: 0,
    };

    /// Add one period's ln growth (NaN propagates: a lost tangent vector poisons the estimate).
    #[inline]
    pub fn add(&mut self, ln_growth: f64) {
        self.log_growth += ln_growth;
        self.periods += 1;
    }

    /// Renormalise `w` after one period and add its growth.
    #[inline]
    pub fn renormalise(&mut self, w: &mut [f64; 6]) {
        self.add(renormalise(w));
    }

    /// Both windows together (this one first).
    pub fn merge(&self, later: &Self) -> Self {
        Self {
            log_growth: self.log_growth + later.log_growth,
            periods: self.periods + later.periods,
        }
    }

    /// Mean growth rate per unit time for periods of length `period`; NaN when empty.
    pub fn rate(&self, period: f64) -> f64 {
        if self.periods == 0 {
            f64::NAN
        } else {
            self.log_growth / (self.periods as f64 * period)
        }
    }
}

/// Advance state and tangent one period (the RK4 period map with a tangent vector),
/// renormalise the tangent, return ln(growth) ([`renormalise`]).
#[inline]
pub fn tangent_period<F: Linearised<D>, const D: usize>(
    f: &F,
    x: &mut [f64; D],
    w: &mut [f64; D],
    each: impl FnMut(usize, &[f64; D]),
) -> f64 {
    rk4::period_with_tangent(f, x, w, each);
    renormalise(w)
}

/// Largest Lyapunov exponent per unit time of a field on its period grid: `warmup` periods
/// to align the tangent vector, then the mean growth rate over `periods` periods.
pub fn largest_exponent<F: Linearised<D>, const D: usize>(
    f: &F,
    x: &mut [f64; D],
    warmup: usize,
    periods: usize,
) -> f64 {
    let mut w = initial_tangent();
    for _ in 0..warmup {
        tangent_period(f, x, &mut w, |_, _| {});
    }
    let mut acc = ExponentSum::EMPTY;
    for _ in 0..periods {
        acc.add(tangent_period(f, x, &mut w, |_, _| {}));
    }
    acc.rate(f.grid_step() * f.steps_per_period() as f64)
}

/// A converged exponent: the mean rate and its statistical error (both per unit time).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExponentEstimate {
    /// Mean growth rate per unit time.
    pub rate: f64,
    /// One standard error of `rate` from the spread of batch means.
    pub error: f64,
    /// All periods accumulated (the caller's window included).
    pub sum: ExponentSum,
}

/// Periods per batch of the batch-means error estimate: long against the correlation time of
/// the growth rates of the gear's chaotic attractors (a few tens of mesh periods).
pub const EXPONENT_BATCH: usize = 200;

/// Fewest batches before the error bar is trusted.
pub const MIN_BATCHES: usize = 8;

/// When a converged exponent is good enough.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Convergence {
    /// Standard error allowed, relative to |rate|.
    pub rel_error: f64,
    /// Standard error (per unit time) below which a near-zero exponent counts as converged.
    pub abs_floor: f64,
    /// Cap on the periods added.
    pub max_periods: usize,
}

/// The accuracy asked of a single point's exponents: 5 % statistical error, a 1e-4 per τ floor for
/// exponents near zero, at most 20000 mesh periods (a few seconds).
pub const SINGLE_POINT: Convergence = Convergence {
    rel_error: 0.05,
    abs_floor: 1e-4,
    max_periods: 20_000,
};

/// Run the tangent flow on from `(x, w)` until the exponent's standard error is below
/// `target.rel_error` of its magnitude (or below `target.abs_floor`), or until
/// `target.max_periods` periods have been added: batch means over [`EXPONENT_BATCH`] periods (Flyvbjerg
/// & Petersen 1989). `prior` (the caller's window) is included in the mean, not in the spread.
/// `advance` is one period of the field's period map with a tangent vector; this is the
/// function both the Lorenz check and the single-point classification call.
pub fn converged_exponent<const D: usize>(
    mut advance: impl FnMut(&mut [f64; D], &mut [f64; D]),
    x: &mut [f64; D],
    w: &mut [f64; D],
    period: f64,
    prior: ExponentSum,
    target: &Convergence,
) -> ExponentEstimate {
    let mut acc = ExponentBatches::new(prior, period);
    loop {
        let mut batch = ExponentSum::EMPTY;
        for _ in 0..EXPONENT_BATCH {
            advance(x, w);
            batch.add(renormalise(w));
        }
        if let Some(est) = acc.add(batch, target) {
            return est;
        }
    }
}

/// The batch-means bookkeeping of [`converged_exponent`]: batches of [`EXPONENT_BATCH`] periods
/// added one at a time until the estimate meets its [`Convergence`] target. Whoever drives the
/// tangent flow (one orbit at a time, or many on SIMD lanes) reaches the same estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct ExponentBatches {
    batches: Vec<f64>,
    total: ExponentSum,
    fresh: usize,
    period: f64,
}

impl ExponentBatches {
    /// Nothing added yet; `prior` (an earlier window's growth) counts in the mean, not in the
    /// spread; periods of length `period`.
    pub fn new(prior: ExponentSum, period: f64) -> Self {
        Self {
            batches: Vec::new(),
            total: prior,
            fresh: 0,
            period,
        }
    }

    /// Add one batch of [`EXPONENT_BATCH`] periods' growth; the estimate once it meets
    /// `target` (or `target.max_periods` is reached, or the rate is not finite), else `None`.
    pub fn add(&mut self, batch: ExponentSum, target: &Convergence) -> Option<ExponentEstimate> {
        self.fresh += EXPONENT_BATCH;
        self.total = self.total.merge(&batch);
        self.batches.push(batch.rate(self.period));
        let rate = self.total.rate(self.period);
        let error = batch_error(&self.batches);
        let done = self.batches.len() >= MIN_BATCHES
            && (error <= target.rel_error * rate.abs() || error <= target.abs_floor);
        (done || self.fresh + EXPONENT_BATCH > target.max_periods || !rate.is_finite()).then_some(
            ExponentEstimate {
                rate,
                error,
                sum: self.total,
            },
        )
    }
}

/// Standard error of the mean of the batch means (infinite with fewer than two).
fn batch_error(batches: &[f64]) -> f64 {
    let n = batches.len();
    if n < 2 {
        return f64::INFINITY;
    }
    let mean = batches.iter().sum::<f64>() / n as f64;
    let var = batches.iter().map(|b| (b - mean) * (b - mean)).sum::<f64>() / (n - 1) as f64;
    (var / n as f64).sqrt()
}

/// The whole Lyapunov spectrum per unit time (descending), by QR re-orthonormalisation of `D`
/// tangent vectors every period.
pub fn spectrum<F: Linearised<D>, const D: usize>(
    f: &F,
    x: &mut [f64; D],
    warmup: usize,
    periods: usize,
) -> [f64; D] {
    let mut ws: [[f64; D]; D] =
        std::array::from_fn(|i| std::array::from_fn(|j| (i == j) as u8 as f64));
    let mut sums = [0.0; D];
    for p in 0..warmup + periods {
        for k in 0..f.steps_per_period() {
            rk4::step_with_tangents(f, k, x, &mut ws);
        }
        let m = DMatrix::<f64>::from_fn(D, D, |r, c| ws[c][r]);
        let qr = m.qr();
        let (q, r) = (qr.q(), qr.r());
        for c in 0..D {
            let sign = r[(c, c)].signum();
            if p >= warmup {
                sums[c] += libm::log(r[(c, c)].abs());
            }
            ws[c] = std::array::from_fn(|i| q[(i, c)] * sign);
        }
    }
    let period = f.grid_step() * f.steps_per_period() as f64;
    let mut out = sums.map(|s| s / (periods as f64 * period));
    out.sort_by(|a, b| b.total_cmp(a));
    out
}
