//! Capture regions: neighbourhoods of a stable periodic orbit that every start entering them
//! is seen to stay in and converge from, so a start that enters one is recognised on the orbit
//! a few periods later instead of after its whole approach to the recognition tolerance.
//!
//! Around each section point p of a confirmed stable period-n orbit, with M its n-period
//! monodromy matrix, the quadratic form V(x) = (x − p)ᵀ Q (x − p) of the discrete Lyapunov
//! equation Mᵀ Q M − Q = −I shrinks along the linearised map by the factor 1 − 1/λ_max(Q) at
//! least per turn. Over m = [`CAPTURE_ORBITS`] turns the true map is asked to shrink it by
//! ρ = 1 − (1 − (1 − 1/λ_max)^m)/2, halfway between no decrease and the linear one: the
//! *capture level* c is the largest level of a ladder at which the m-turn map, from every
//! sampled point of the ellipsoid V = c and of every smaller level, lands at V ≤ ρ c. The set
//! {V ≤ c} is then mapped into itself by the m-turn map and shrinks, so a start in it
//! converges to the orbit. The level also stays below a quarter of V at every other known
//! orbit point (the other attractors', the saddle's) and inside half the orbit's own scale.
//! A start is recognised on the orbit when its section point lies in {V ≤ c} and, m turns
//! later, V has shrunk by ρ ([`CAPTURE_CONFIRMATIONS`] such returns).

use nalgebra::{Matrix6, Vector6};

use crate::integrate::lanes::{Backend, LaneSet};
use crate::model::{GearSystem, State};

use super::super::shooting::flow_with_monodromy;

/// Returns to the same section point, each shrinking V by the ratio, that confirm a capture.
pub const CAPTURE_CONFIRMATIONS: usize = 1;

/// Turns of the orbit (n periods each) over which V must shrink: the region is positively
/// invariant under the map over this many turns, which holds at a larger level than over one
/// turn once the map is nonlinear.
pub const CAPTURE_ORBITS: usize = 4;

/// The capture level stays below this fraction of V at every other known orbit point.
const AWAY: f64 = 0.25;

/// Levels of the ladder tried, each half the next.
const LADDER: usize = 10;

/// Doublings of Smith's iteration for the Lyapunov equation (the series to M^(2^k)).
const SMITH_DOUBLINGS: usize = 40;

/// The capture region of one stable periodic orbit.
#[derive(Debug, Clone, PartialEq)]
pub struct Capture {
    /// The orbit's section points p_k.
    pub points: Vec<State>,
    /// Q_k for each point: Mᵀ Q M − Q = −I with M the n-period monodromy at p_k.
    pub forms: Vec<Matrix6<f64>>,
    /// The capture level c of each point.
    pub levels: Vec<f64>,
    /// The factor by which V must shrink over `periods` periods inside the region.
    pub ratio: Vec<f64>,
    /// Periods between two checks of V: [`CAPTURE_ORBITS`] turns of the period-n orbit.
    pub periods: usize,
}

/// V(x) = (x − p)ᵀ Q (x − p).
pub fn form_value(q: &Matrix6<f64>, p: &State, x: &State) -> f64 {
    let d = Vector6::from_fn(|i, _| x[i] - p[i]);
    d.dot(&(q * d))
}

/// The solution Q of Mᵀ Q M − Q = −I (Smith's doubling: Q = Σ (Mᵀ)^k M^k), or `None` when
/// M is not a contraction (the series does not converge) or the result is not finite.
pub fn lyapunov_form(m: &Matrix6<f64>) -> Option<Matrix6<f64>> {
    let mut q = Matrix6::<f64>::identity();
    let mut a = *m;
    for _ in 0..SMITH_DOUBLINGS {
        q += a.transpose() * q * a;
        a = a * a;
        let rest = a.abs().max();
        if !rest.is_finite() || rest > 1e150 {
            return None;
        }
        if rest < 1e-17 {
            let q = 0.5 * (q + q.transpose());
            return q.iter().all(|v| v.is_finite()).then_some(q);
        }
    }
    None
}

/// The sampled directions on the unit sphere of R⁶: the 12 signed axes and the 64 corners of
/// the cube, normalised.
fn directions() -> Vec<Vector6<f64>> {
    let mut out = Vec::with_capacity(76);
    for i in 0..6 {
        for s in [1.0, -1.0] {
            out.push(Vector6::from_fn(|r, _| if r == i { s } else { 0.0 }));
        }
    }
    let corner = 1.0 / libm::sqrt(6.0);
    for bits in 0..64u32 {
        out.push(Vector6::from_fn(|r, _| {
            if bits >> r & 1 == 1 {
                -corner
            } else {
                corner
            }
        }));
    }
    out
}

/// The points of the ellipsoid V = `level` around `p` along `dirs` (x = p + √level L⁻ᵀ z for
/// Q = L Lᵀ).
fn surface(l_t_inv: &Matrix6<f64>, p: &State, level: f64, dirs: &[Vector6<f64>]) -> Vec<State> {
    let r = libm::sqrt(level);
    dirs.iter()
        .map(|z| {
            let d = l_t_inv * z;
            std::array::from_fn(|i| p[i] + r * d[i])
        })
        .collect()
}

/// `states` after `periods` mesh periods each, on lanes (the scalar RK4 bit for bit).
fn flow_all(sys: &GearSystem, states: &[State], periods: usize) -> Option<Vec<State>> {
    let width = Backend::best().width();
    let lanes = 16usize.next_multiple_of(width);
    let members = vec![sys; lanes];
    let set = LaneSet::new(&members).ok()?;
    let mut out = Vec::with_capacity(states.len());
    for chunk in states.chunks(lanes) {
        let mut xs = vec![chunk[0]; lanes];
        xs[..chunk.len()].copy_from_slice(chunk);
        for _ in 0..periods {
            set.period(&mut xs, None).ok()?;
        }
        out.extend_from_slice(&xs[..chunk.len()]);
    }
    Some(out)
}

/// The capture region of the stable orbit whose n section points are `points` (its orbit
/// profile's, in order from the shooting state), kept away from the orbit points `others`;
/// `None` when the orbit is not a contraction or no level of the ladder passes.
pub fn capture(sys: &GearSystem, points: &[State], others: &[State]) -> Option<Capture> {
    let n = points.len();
    if n == 0 {
        return None;
    }
    let scale = points
        .iter()
        .flat_map(|p| p.iter())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let dirs = directions();
    let mut forms = Vec::with_capacity(n);
    let mut levels = Vec::with_capacity(n);
    let mut ratio = Vec::with_capacity(n);
    for p in points {
        let (_, m) = flow_with_monodromy(sys, p, n);
        let q = lyapunov_form(&m)?;
        let chol = q.cholesky()?;
        let l_t_inv = chol.l().transpose().try_inverse()?;
        let q_inv = chol.inverse();
        let lambda_max = q.symmetric_eigenvalues().max();
        let rho = 1.0 - 0.5 * (1.0 - (1.0 - 1.0 / lambda_max).powi(CAPTURE_ORBITS as i32));
        let widest = (0..6).map(|d| q_inv[(d, d)]).fold(0.0f64, f64::max);
        let half_scale = 0.5 * (1.0 + scale);
        let mut top = half_scale * half_scale / widest;
        for o in others.iter().chain(points.iter().filter(|o| *o != p)) {
            top = top.min(AWAY * form_value(&q, p, o));
        }
        if !(top.is_finite() && top > 0.0) {
            return None;
        }
        let mut level = None;
        for j in (0..LADDER).rev() {
            let c = top * 0.5f64.powi(j as i32);
            let ends = flow_all(sys, &surface(&l_t_inv, p, c, &dirs), n * CAPTURE_ORBITS)?;
            if ends.iter().all(|y| form_value(&q, p, y) <= rho * c) {
                level = Some(c);
            } else {
                break;
            }
        }
        forms.push(q);
        levels.push(level?);
        ratio.push(rho);
    }
    Some(Capture {
        points: points.to_vec(),
        forms,
        levels,
        ratio,
        periods: n * CAPTURE_ORBITS,
    })
}

impl Capture {
    /// The section point whose region holds `x`, with its V, if any.
    pub fn enters(&self, x: &State) -> Option<(usize, f64)> {
        (0..self.points.len()).find_map(|k| {
            let v = form_value(&self.forms[k], &self.points[k], x);
            (v <= self.levels[k]).then_some((k, v))
        })
    }

    /// V of `x` about section point `k`.
    pub fn value(&self, k: usize, x: &State) -> f64 {
        form_value(&self.forms[k], &self.points[k], x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lyapunov_form_solves_its_equation() {
        let m = Matrix6::from_fn(|r, c| {
            if r == c {
                0.9 - 0.1 * r as f64
            } else {
                0.05 * ((r + 2 * c) % 3) as f64 - 0.05
            }
        });
        let q = lyapunov_form(&m).expect("a contraction");
        let residual = m.transpose() * q * m - q + Matrix6::identity();
        assert!(residual.abs().max() < 1e-10, "{residual}");
    }

    #[test]
    fn an_expanding_map_has_no_form() {
        for growth in [1.0, 1.01, 3.0] {
            let m = Matrix6::<f64>::identity() * growth;
            assert!(lyapunov_form(&m).is_none(), "growth {growth}");
        }
    }
}
