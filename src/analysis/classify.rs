//! Motion classification of a steady state from its Poincaré section and LLE.
//!
//! Period-n: the section repeats with period n (tolerance relative to its spread).
//! Otherwise the LLE decides: ≈ 0 quasi-periodic, > 0 chaotic, < 0 a periodic orbit that has not
//! settled yet (then Newton shooting finds it).

use serde::{Deserialize, Serialize};

use crate::model::State;

/// Longest period looked for.
pub const MAX_PERIOD: usize = 32;

/// The type of a steady motion. On the wire it is its [`label`](Motion::label).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(into = "String", try_from = "String")]
pub enum Motion {
    /// Period-n motion: the Poincaré section repeats after n mesh periods ("period-n").
    Periodic(u32),
    /// Quasi-periodic motion: the section fills a closed curve, LLE ≈ 0.
    QuasiPeriodic,
    /// Chaotic motion: the section is a scattered set, LLE > 0.
    Chaotic,
    /// The state left every sane bound or became non-finite (no steady motion).
    Diverged,
    /// No pair to solve at this value of a design study (impossible geometry, or a speed
    /// outside Ω's range for the pair): nothing was integrated.
    Invalid,
}

impl Motion {
    /// "period-n", "quasi-periodic", "chaotic", "diverged", "invalid".
    pub fn label(&self) -> String {
        match self {
            Motion::Periodic(n) => format!("period-{n}"),
            Motion::QuasiPeriodic => "quasi-periodic".into(),
            Motion::Chaotic => "chaotic".into(),
            Motion::Diverged => "diverged".into(),
            Motion::Invalid => "invalid".into(),
        }
    }

    /// The motion a [`label`](Motion::label) names.
    pub fn from_label(label: &str) -> Option<Self> {
        match label {
            "quasi-periodic" => Some(Motion::QuasiPeriodic),
            "chaotic" => Some(Motion::Chaotic),
            "diverged" => Some(Motion::Diverged),
            "invalid" => Some(Motion::Invalid),
            l => l
                .strip_prefix("period-")?
                .parse()
                .ok()
                .map(Motion::Periodic),
        }
    }

    /// Period in mesh periods, if periodic.
    pub fn period(&self) -> Option<u32> {
        match self {
            Motion::Periodic(n) => Some(*n),
            _ => None,
        }
    }
}

impl From<Motion> for String {
    fn from(m: Motion) -> Self {
        m.label()
    }
}

impl TryFrom<String> for Motion {
    type Error = String;
    fn try_from(label: String) -> Result<Self, String> {
        Motion::from_label(&label).ok_or_else(|| format!("unknown motion \"{label}\""))
    }
}

/// Largest coordinate range over the set (its spread), and its largest magnitude.
fn spread_and_scale(points: &[State]) -> (f64, f64) {
    let mut spread = 0.0f64;
    let mut scale = 0.0f64;
    for d in 0..6 {
        let (lo, hi) = points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p[d]), hi.max(p[d]))
            });
        spread = spread.max(hi - lo);
        scale = scale.max(lo.abs()).max(hi.abs());
    }
    (spread, scale)
}

/// Return residuals r_n = max_k ‖p_{k+n} − p_k‖∞ over the last half of the set, relative to
/// the tolerance `1e-8 (1 + scale) + 1e-5 spread`, for n = 1..=max (index n−1). Values ≤ 1 mean
/// "repeats with period n".
pub fn return_residuals(points: &[State], max: usize) -> Vec<f64> {
    let (spread, scale) = spread_and_scale(points);
    let tol = 1e-8 * (1.0 + scale) + 1e-5 * spread;
    let start = points.len() / 2;
    (1..=max)
        .map(|n| {
            if points.len() < start + 2 * n {
                return f64::INFINITY;
            }
            let r = (start..points.len() - n)
                .map(|k| {
                    (0..6)
                        .map(|d| (points[k + n][d] - points[k][d]).abs())
                        .fold(0.0, f64::max)
                })
                .fold(0.0, f64::max);
            r / tol
        })
        .collect()
}

/// Smallest n ≤ `max` with which the section repeats, if any.
pub fn detect_period(points: &[State], max: usize) -> Option<usize> {
    return_residuals(points, max)
        .iter()
        .position(|r| *r <= 1.0)
        .map(|i| i + 1)
}

/// Candidate periods ranked by how nearly the section repeats (best first), keeping only those
/// whose residual is at most `max_ratio` tolerances (see [`return_residuals`]).
pub fn period_candidates(points: &[State], max: usize, count: usize, max_ratio: f64) -> Vec<usize> {
    let r = return_residuals(points, max);
    let mut idx: Vec<usize> = (0..r.len()).filter(|i| r[*i] <= max_ratio).collect();
    idx.sort_by(|a, b| r[*a].total_cmp(&r[*b]));
    // prefer the smallest n among near-equal residuals (multiples of the true period tie)
    idx.truncate(count);
    idx.sort_by(|a, b| {
        let (ra, rb) = (r[*a], r[*b]);
        if ra <= 2.0 * rb && rb <= 2.0 * ra {
            a.cmp(b)
        } else {
            ra.total_cmp(&rb)
        }
    });
    idx.into_iter().map(|i| i + 1).collect()
}

/// |LLE| below which the estimate over `window_tau` of dimensionless time is taken as zero:
/// the finite-time estimate of a zero exponent fluctuates like O(1/t).
pub fn lle_zero_band(window_tau: f64) -> f64 {
    (2.0 / window_tau).max(2e-4)
}

/// Classify a non-periodic, non-diverged state by its LLE.
pub fn by_exponent(lle: f64, window_tau: f64) -> Motion {
    if lle > lle_zero_band(window_tau) {
        Motion::Chaotic
    } else {
        Motion::QuasiPeriodic
    }
}
