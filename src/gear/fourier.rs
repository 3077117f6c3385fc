//! Fourier series of the mesh stiffness over one mesh period, any order (Eq. 19).
//!
//! For `N` samples uniform in phase `φ_n = 2π n / N` over one period, the least-squares
//! trigonometric polynomial of order `J < N/2` has the discrete Fourier coefficients
//! `k0 = mean`, `k_aj = (2/N) Σ k_n cos(j φ_n)`, `k_bj = (2/N) Σ k_n sin(j φ_n)`: the
//! fit is exactly those sums. The phase is the mesh phase of
//! [`MeshStiffnessSeries::stiffness_at`] (`φ = z1 θ1`, θ1 the pinion angle from the start
//! of the sampled period), so the series drops into the dynamic model in place of Table 2.

use super::series::MeshStiffnessSeries;

/// A fitted series and how well it reproduces the samples.
#[derive(Debug, Clone, PartialEq)]
pub struct FourierFit {
    /// The series, N/m.
    pub series: MeshStiffnessSeries,
    /// The series evaluated at the sample phases, N/m.
    pub reconstruction: Vec<f64>,
    /// `rms(fit − samples) / k0`.
    pub rms_relative: f64,
    /// `max |fit − samples| / k0`.
    pub max_relative: f64,
}

/// Largest order that a fit over `samples` points supports (`J < N/2`).
pub fn max_order(samples: usize) -> usize {
    samples.saturating_sub(1) / 2
}

/// Fit a series of order `order` to `values` sampled uniformly over one period starting
/// at phase 0. Returns `None` when `values` is empty or `order > max_order(values.len())`.
pub fn fit_fourier(values: &[f64], order: usize) -> Option<FourierFit> {
    let n = values.len();
    if n == 0 || order > max_order(n) {
        return None;
    }
    let nf = n as f64;
    let k0 = values.iter().sum::<f64>() / nf;
    let step = 2.0 * std::f64::consts::PI / nf;
    let harmonics: Vec<[f64; 2]> = (1..=order)
        .map(|j| {
            let (mut a, mut b) = (0.0, 0.0);
            for (i, v) in values.iter().enumerate() {
                // Reduce j·i mod N so the angle stays small and exact.
                let ph = ((j * i) % n) as f64 * step;
                let (s, c) = (libm::sin(ph), libm::cos(ph));
                a += v * c;
                b += v * s;
            }
            [2.0 * a / nf, 2.0 * b / nf]
        })
        .collect();
    let series = MeshStiffnessSeries {
        k0_n_per_m: k0,
        harmonics_n_per_m: harmonics,
    };
    let reconstruction: Vec<f64> = (0..n)
        .map(|i| series.stiffness_at(i as f64 * step))
        .collect();
    let (mut sq, mut mx) = (0.0f64, 0.0f64);
    for (f, v) in reconstruction.iter().zip(values) {
        let d = f - v;
        sq += d * d;
        mx = mx.max(d.abs());
    }
    let scale = k0.abs().max(f64::MIN_POSITIVE);
    Some(FourierFit {
        series,
        reconstruction,
        rms_relative: (sq / nf).sqrt() / scale,
        max_relative: mx / scale,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_a_trigonometric_polynomial_exactly() {
        let truth = MeshStiffnessSeries::table2();
        let n = 64;
        let v: Vec<f64> = (0..n)
            .map(|i| truth.stiffness_at(2.0 * std::f64::consts::PI * i as f64 / n as f64))
            .collect();
        let fit = fit_fourier(&v, 8).unwrap();
        assert!((fit.series.k0_n_per_m - truth.k0_n_per_m).abs() < 1e-6);
        for (a, b) in fit
            .series
            .harmonics_n_per_m
            .iter()
            .zip(&truth.harmonics_n_per_m)
        {
            assert!((a[0] - b[0]).abs() < 1e-5 && (a[1] - b[1]).abs() < 1e-5);
        }
        assert!(fit.rms_relative < 1e-12);
        assert!(fit_fourier(&v, 32).is_none());
        assert!(fit_fourier(&v, 31).is_some());
    }
}
