//! Orbit continuation by pseudo-arclength: branches of period-n orbits of a section map
//! followed through their folds, stable and unstable parts alike, with the bifurcations met on
//! the way and the switch onto the doubled branch at each period doubling.
//!
//! **The problem.** A [`SectionMap`] gives P(x, λ), the state after `n` periods of the forcing
//! from the section, and its monodromy ∂P/∂x. A branch is a curve of solutions of
//! G(x, λ) = P(x, λ) − x = 0 in (x, λ). Its Jacobian is [M − I, ∂P/∂λ]; ∂P/∂λ is a central
//! difference in λ (the map is written over a fixed phase domain, so λ is an ordinary
//! parameter; see [`SectionMap::lambda_step`]).
//!
//! **The step** ([`continue_branch`]). Predictor z + h t along the unit tangent t of (x, λ);
//! corrector a chord iteration on [G; t·(z − z_k) − h] = 0 with the bordered matrix
//! [[M − I, ∂P/∂λ]; tᵀ] of the last point, factored once (one plain map per iteration, the
//! monodromy only at the solution); the new tangent solves
//! [[M − I, ∂P/∂λ]; t_kᵀ] t = [0; 1]. A step is taken when Newton converges within
//! [`ContinuationOptions::newton_iterations`], the corrector stays within half a step of the
//! predictor and the tangent turns by less than [`MAX_TURN_COS`]; otherwise it is halved. The
//! step grows by [`STEP_GROWTH`] after an easy corrector. A step across which a grazing monitor
//! ([`SectionMap::monitors`]) changes sign is retried at [`ContinuationOptions::graze_step`]: there
//! the section map's derivative changes fast.
//!
//! **Bifurcations** by test functions along the branch, each refined by regula falsi on the
//! arclength between the two points that bracket it: a fold where the tangent's λ-component
//! changes sign (a turning point; det(M − I) = 0 there, one multiplier at +1), a period
//! doubling where det(M + I) changes sign (a real multiplier through −1), a Neimark-Sacker
//! point where the number of complex multipliers outside the unit circle changes, and grazing
//! where a monitor changes sign.
//!
//! **Branch switching** ([`continue_with_switching`]). At a period doubling of a period-n
//! branch the period-2n branch leaves the orbit along the eigenvector v of the multiplier −1,
//! growing like the square root of the distance past the doubling: its first point is Newton
//! for period 2n at a λ just past the doubling from x* ± √|Δλ| v, and it is continued away
//! from the doubling, and its own doublings in turn, up to
//! [`ContinuationOptions::max_period`]. A doubled branch that comes back onto its parent (the
//! other end of a period-doubling bubble) ends there, and the parent's doubling at that end
//! opens no second copy of it.
//!
//! Plain data in, plain data out: every result is serde-serialisable for a web worker.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::events::EventKind;
use super::shooting::multipliers_of;

/// The section map of a periodically forced system with a parameter λ: what the
/// continuation needs of a vector field.
pub trait SectionMap {
    /// Dimension of the state on the section.
    fn dim(&self) -> usize;

    /// The state after `periods` forcing periods from `x` at λ, `None` where it cannot be
    /// evaluated (λ outside the model's range, or the motion diverged).
    fn flow(&self, x: &[f64], lambda: f64, periods: usize) -> Option<Vec<f64>>;

    /// [`Self::flow`] and its monodromy matrix ∂P/∂x (from the tangent system).
    fn flow_with_monodromy(
        &self,
        x: &[f64],
        lambda: f64,
        periods: usize,
    ) -> Option<(Vec<f64>, DMatrix<f64>)>;

    /// Signed distances of the orbit through `x` from the boundaries where the map's
    /// derivative changes fast (grazing): a sign change between two points is a grazing.
    /// None by default.
    fn monitors(&self, _x: &[f64], _lambda: f64, _periods: usize) -> Vec<f64> {
        Vec::new()
    }

    /// The half-width of the central difference for ∂P/∂λ at λ.
    fn lambda_step(&self, lambda: f64) -> f64 {
        1e-6 * (1.0 + lambda.abs())
    }
}

/// Settings of a continuation run (the defaults suit the gear pair in Ω; the Duffing
/// oscillator of the tests runs on them too).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContinuationOptions {
    /// The branch ends where λ leaves [low, high].
    pub lambda_range: [f64; 2],
    /// Points per branch at most.
    pub max_points: usize,
    /// First arclength step.
    pub initial_step: f64,
    /// Smallest arclength step before the branch is given up.
    pub min_step: f64,
    /// Largest arclength step.
    pub max_step: f64,
    /// Arclength step across a grazing (a monitor's sign change).
    pub graze_step: f64,
    /// Newton stops when ‖P(x) − x‖∞ < this × (1 + ‖x‖∞).
    pub newton_tolerance: f64,
    /// Corrector iterations allowed per step.
    pub newton_iterations: usize,
    /// Bifurcations are refined until the bracketing arclength is below this.
    pub refine_tolerance: f64,
    /// Doubled branches are opened up to this period.
    pub max_period: usize,
    /// End the branch at its first fold (the sweep's fold events need no more).
    pub stop_at_fold: bool,
}

impl Default for ContinuationOptions {
    fn default() -> Self {
        Self {
            lambda_range: [f64::NEG_INFINITY, f64::INFINITY],
            max_points: 2000,
            initial_step: 1e-3,
            min_step: 1e-8,
            max_step: 0.05,
            graze_step: 2e-3,
            newton_tolerance: 1e-10,
            newton_iterations: 12,
            refine_tolerance: 1e-8,
            max_period: 16,
            stop_at_fold: false,
        }
    }
}

/// A step whose tangent turns more (cosine below this) is halved.
pub const MAX_TURN_COS: f64 = 0.95;

/// Growth of the step after a corrector that converged in at most four iterations.
pub const STEP_GROWTH: f64 = 1.5;

/// A multiplier with |im| below this (relative to 1 + |re|) is real.
const REAL: f64 = 1e-9;

/// One point of a branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OrbitPoint {
    /// The parameter λ.
    pub lambda: f64,
    /// The orbit's state on the section.
    pub state: Vec<f64>,
    /// |Floquet multipliers|, descending.
    pub floquet_moduli: Vec<f64>,
    /// The multipliers [re, im] in the order of `floquet_moduli`.
    pub floquet_multipliers: Vec<[f64; 2]>,
    /// Every |μ| < 1.
    pub stable: bool,
    /// The λ-component of the unit tangent (its sign change is a fold).
    pub tangent_lambda: f64,
    /// The grazing monitors ([`SectionMap::monitors`]).
    pub monitors: Vec<f64>,
}

/// A bifurcation located on a branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Bifurcation {
    /// Fold, period doubling, Neimark-Sacker or grazing.
    pub kind: EventKind,
    /// The located point (its multipliers are the event's).
    pub at: OrbitPoint,
    /// For a grazing, the index of the monitor that changed sign.
    pub monitor: Option<usize>,
    /// The branch's points before it (it lies between points `after − 1` and `after`).
    pub after: usize,
}

/// Why a branch ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "reason")]
pub enum BranchEnd {
    /// λ left the range; the last point inside was at `lambda`.
    LeftRange {
        /// λ of the last point.
        lambda: f64,
    },
    /// The branch came back to its first point.
    Closed,
    /// [`ContinuationOptions::max_points`] reached.
    MaxPoints,
    /// The step fell below [`ContinuationOptions::min_step`] (no orbit could be corrected).
    StepTooSmall {
        /// λ of the last point.
        lambda: f64,
    },
    /// A doubled branch came back onto its parent (the other end of its bubble).
    MergedIntoParent {
        /// λ of the parent's doubling it merged at.
        lambda: f64,
    },
    /// The first fold was reached ([`ContinuationOptions::stop_at_fold`]).
    Fold {
        /// λ of the fold.
        lambda: f64,
    },
    /// The step fell below its minimum next to the edge of the values that give a system:
    /// a little beyond the last point the family has none (a design input's impossible
    /// geometry).
    NoSystem {
        /// λ of the last point.
        lambda: f64,
        /// Where the values without a system begin (the first found, to a relative 1e-9).
        edge: f64,
        /// Why the value at `edge` gives none, in the family's words.
        why: String,
    },
}

/// Where a switched branch came from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Parent {
    /// The parent's number.
    pub branch: usize,
    /// λ of the period doubling it was switched at.
    pub lambda: f64,
}

/// A continued branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContinuedBranch {
    /// Its number: 1 for the started branch, then in the order they were opened.
    pub id: usize,
    /// Period of its orbits in forcing periods.
    pub period: usize,
    /// For a switched branch, the doubling it started at.
    pub parent: Option<Parent>,
    /// Its points in continuation order.
    pub points: Vec<OrbitPoint>,
    /// Bifurcations met, in continuation order.
    pub bifurcations: Vec<Bifurcation>,
    /// Why it ended.
    pub end: BranchEnd,
}

/// A solved point with what the next step needs.
#[derive(Clone)]
struct Solved {
    z: DVector<f64>,
    m: DMatrix<f64>,
    /// ∂P/∂λ.
    p_lambda: DVector<f64>,
    tangent: DVector<f64>,
    iterations: usize,
    point: OrbitPoint,
}

fn sup(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// ‖a − b‖∞.
fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

/// The continuation of one section map at one period.
struct Engine<'a, S: SectionMap> {
    map: &'a S,
    period: usize,
    opts: &'a ContinuationOptions,
}

impl<S: SectionMap> Engine<'_, S> {
    fn dim(&self) -> usize {
        self.map.dim()
    }

    fn split<'z>(&self, z: &'z DVector<f64>) -> (&'z [f64], f64) {
        let d = self.dim();
        (&z.as_slice()[..d], z[d])
    }

    /// ∂P/∂λ at z by a central difference.
    fn p_lambda(&self, z: &DVector<f64>) -> Option<DVector<f64>> {
        let (x, l) = self.split(z);
        let h = self.map.lambda_step(l);
        let up = self.map.flow(x, l + h, self.period)?;
        let down = self.map.flow(x, l - h, self.period)?;
        let d = DVector::from_iterator(
            self.dim(),
            up.iter().zip(&down).map(|(a, b)| (a - b) / (2.0 * h)),
        );
        d.iter().all(|v| v.is_finite()).then_some(d)
    }

    /// The bordered matrix [[M − I, p_λ]; rowᵀ].
    fn bordered(
        &self,
        m: &DMatrix<f64>,
        p_lambda: &DVector<f64>,
        row: &DVector<f64>,
    ) -> DMatrix<f64> {
        let d = self.dim();
        let mut a = DMatrix::zeros(d + 1, d + 1);
        a.view_mut((0, 0), (d, d)).copy_from(m);
        for i in 0..d {
            a[(i, i)] -= 1.0;
            a[(i, d)] = p_lambda[i];
        }
        for j in 0..=d {
            a[(d, j)] = row[j];
        }
        a
    }

    /// Newton on [G(z); row·(z − anchor) − s] = 0 from `guess`, ∂P/∂λ frozen at `p_lambda`:
    /// with `frozen` = Some(M) a chord iteration (the bordered matrix of M factored once, one
    /// plain map per iteration, given up when the residual stops halving), else Newton with the
    /// monodromy of every iterate. Returns the solution, its monodromy and the iterations.
    fn correct(
        &self,
        guess: DVector<f64>,
        anchor: &DVector<f64>,
        row: &DVector<f64>,
        s: f64,
        p_lambda: &DVector<f64>,
        frozen: Option<&DMatrix<f64>>,
    ) -> Option<(DVector<f64>, DMatrix<f64>, usize)> {
        let d = self.dim();
        let chord = frozen.map(|m| self.bordered(m, p_lambda, row).lu());
        let mut z = guess;
        let mut last = f64::INFINITY;
        for it in 0..self.opts.newton_iterations {
            let (x, l) = self.split(&z);
            let [lo, hi] = self.opts.lambda_range;
            if lo.is_finite() && !(lo - 1.0..=hi + 1.0).contains(&l) {
                return None;
            }
            let (px, m) = match chord {
                Some(_) => (self.map.flow(x, l, self.period)?, None),
                None => {
                    let (px, m) = self.map.flow_with_monodromy(x, l, self.period)?;
                    (px, Some(m))
                }
            };
            let g: Vec<f64> = px.iter().zip(x).map(|(a, b)| a - b).collect();
            let arc = row.dot(&(&z - anchor)) - s;
            let residual = sup(&g) / (1.0 + sup(x));
            if !residual.is_finite() || !arc.is_finite() {
                return None;
            }
            if residual < self.opts.newton_tolerance
                && arc.abs() < self.opts.newton_tolerance * (1.0 + s.abs())
            {
                let m = match m {
                    Some(m) => m,
                    None => self.map.flow_with_monodromy(x, l, self.period)?.1,
                };
                return Some((z, m, it));
            }
            if chord.is_some() && residual > 0.5 * last {
                return None;
            }
            last = residual;
            let mut rhs = DVector::from_iterator(d + 1, g.iter().map(|v| -v).chain([-arc]));
            let solved = match (&chord, m) {
                (Some(lu), _) => lu.solve_mut(&mut rhs),
                (None, Some(m)) => self.bordered(&m, p_lambda, row).lu().solve_mut(&mut rhs),
                (None, None) => false,
            };
            if !solved {
                return None;
            }
            z += rhs;
        }
        None
    }

    /// The unit tangent at a solution, oriented along `previous`.
    fn tangent(
        &self,
        m: &DMatrix<f64>,
        p_lambda: &DVector<f64>,
        previous: &DVector<f64>,
    ) -> Option<DVector<f64>> {
        let d = self.dim();
        let a = self.bordered(m, p_lambda, previous);
        let mut rhs = DVector::zeros(d + 1);
        rhs[d] = 1.0;
        if !a.lu().solve_mut(&mut rhs) {
            return None;
        }
        let n = rhs.norm();
        if !(n.is_finite() && n > 0.0) {
            return None;
        }
        rhs /= n;
        if rhs.dot(previous) < 0.0 {
            rhs = -rhs;
        }
        Some(rhs)
    }

    /// Complete a corrected point: ∂P/∂λ, tangent, multipliers, monitors.
    fn finish(
        &self,
        z: DVector<f64>,
        m: DMatrix<f64>,
        iterations: usize,
        orient: &DVector<f64>,
    ) -> Option<Solved> {
        let p_lambda = self.p_lambda(&z)?;
        let tangent = self.tangent(&m, &p_lambda, orient)?;
        let (x, l) = self.split(&z);
        let (moduli, mu) = multipliers_of(&m);
        let point = OrbitPoint {
            lambda: l,
            state: x.to_vec(),
            stable: moduli[0] < 1.0,
            floquet_moduli: moduli,
            floquet_multipliers: mu,
            tangent_lambda: tangent[self.dim()],
            monitors: self.map.monitors(x, l, self.period),
        };
        Some(Solved {
            z,
            m,
            p_lambda,
            tangent,
            iterations,
            point,
        })
    }

    /// The point at arclength `s` from `from` along its tangent.
    fn step(&self, from: &Solved, s: f64) -> Option<Solved> {
        let guess = &from.z + s * &from.tangent;
        let (z, m, it) = self.correct(
            guess,
            &from.z,
            &from.tangent,
            s,
            &from.p_lambda,
            Some(&from.m),
        )?;
        self.finish(z, m, it, &from.tangent)
    }

    /// The first point: Newton at fixed λ from `x0`, the tangent oriented to increase λ when
    /// `direction` > 0.
    fn start(&self, x0: &[f64], lambda: f64, direction: f64) -> Option<Solved> {
        let d = self.dim();
        let z0 = DVector::from_iterator(d + 1, x0.iter().copied().chain([lambda]));
        let mut e = DVector::zeros(d + 1);
        e[d] = direction.signum();
        let p_lambda = self.p_lambda(&z0)?;
        let (z, m, it) = self.correct(z0.clone(), &z0, &e, 0.0, &p_lambda, None)?;
        self.finish(z, m, it, &e)
    }

    /// Regula falsi (Illinois) on the arclength s ∈ (0, h) from `a` for a sign change of
    /// `test` (`fa` at s = 0, `fb` at s = h): the located point.
    fn refine(
        &self,
        a: &Solved,
        h: f64,
        (fa, fb): (f64, f64),
        test: impl Fn(&Solved) -> f64,
    ) -> Option<Solved> {
        let (mut s0, mut f0, mut s1, mut f1) = (0.0, fa, h, fb);
        let mut best: Option<Solved> = None;
        let mut side = 0;
        for _ in 0..60 {
            if (s1 - s0).abs() <= self.opts.refine_tolerance {
                break;
            }
            let mut s = (s0 * f1 - s1 * f0) / (f1 - f0);
            if !(s.is_finite() && s > s0.min(s1) && s < s0.max(s1)) {
                s = 0.5 * (s0 + s1);
            }
            let trial = self.step(a, s)?;
            let fs = test(&trial);
            if !fs.is_finite() {
                return best.or(Some(trial));
            }
            if fs == 0.0 {
                return Some(trial);
            }
            if (fs > 0.0) == (f0 > 0.0) {
                s0 = s;
                f0 = fs;
                if side == -1 {
                    f1 *= 0.5;
                }
                side = -1;
            } else {
                s1 = s;
                f1 = fs;
                if side == 1 {
                    f0 *= 0.5;
                }
                side = 1;
            }
            best = Some(trial);
        }
        best
    }
}

/// det(M + I): changes sign where a real multiplier passes −1.
fn flip_test(s: &Solved) -> f64 {
    let mut a = s.m.clone();
    for i in 0..a.nrows() {
        a[(i, i)] += 1.0;
    }
    a.determinant()
}

/// Complex multipliers outside the unit circle.
fn complex_outside(p: &OrbitPoint) -> usize {
    p.floquet_multipliers
        .iter()
        .zip(&p.floquet_moduli)
        .filter(|(z, m)| z[1].abs() > REAL * (1.0 + z[0].abs()) && **m > 1.0)
        .count()
}

/// The largest modulus of a complex multiplier minus one (NaN when all are real).
fn torus_test(s: &Solved) -> f64 {
    let p = &s.point;
    p.floquet_multipliers
        .iter()
        .zip(&p.floquet_moduli)
        .find(|(z, _)| z[1].abs() > REAL * (1.0 + z[0].abs()))
        .map_or(f64::NAN, |(_, m)| m - 1.0)
}

/// The result of continuing one branch, with what switching needs at its doublings.
struct Traced {
    points: Vec<OrbitPoint>,
    bifurcations: Vec<Bifurcation>,
    /// At each period doubling: the located solution and the eigenvector of −1.
    doublings: Vec<Doubling>,
    end: BranchEnd,
}

/// A period doubling as branch switching needs it.
#[derive(Clone)]
struct Doubling {
    at: OrbitPoint,
    /// The eigenvector of the multiplier −1.
    flip: Vec<f64>,
}

/// The null vector of M + I (the eigenvector of the multiplier −1), by SVD.
fn flip_vector(m: &DMatrix<f64>) -> Vec<f64> {
    let mut a = m.clone();
    for i in 0..a.nrows() {
        a[(i, i)] += 1.0;
    }
    let svd = a.svd(false, true);
    let k = svd
        .singular_values
        .iter()
        .enumerate()
        .min_by(|x, y| x.1.total_cmp(y.1))
        .map_or(0, |(i, _)| i);
    svd.v_t.map_or_else(
        || vec![0.0; m.nrows()],
        |vt| vt.row(k).iter().copied().collect(),
    )
}

/// Continue one branch from a solved first point.
/// The parent a doubled branch may merge back into: the gap its first point had, and the λ of
/// the parent's other doublings (where a bubble closes).
struct MergeWatch {
    gap: f64,
    doublings: Vec<f64>,
}

impl MergeWatch {
    /// Where a merge seen at λ happened: the parent's doubling nearest to it.
    fn at(&self, lambda: f64) -> f64 {
        self.doublings
            .iter()
            .copied()
            .min_by(|a, b| (a - lambda).abs().total_cmp(&(b - lambda).abs()))
            .unwrap_or(lambda)
    }
}

fn trace<S: SectionMap>(e: &Engine<S>, first: Solved, parent: Option<&MergeWatch>) -> Traced {
    let o = e.opts;
    let mut out = Traced {
        points: vec![first.point.clone()],
        bifurcations: Vec::new(),
        doublings: Vec::new(),
        end: BranchEnd::MaxPoints,
    };
    // the gap ‖P^{n/2}(x) − x‖∞ of a doubled branch (its distance from the parent)
    let half_gap = |s: &Solved| -> f64 {
        let (x, l) = e.split(&s.z);
        e.map
            .flow(x, l, e.period / 2)
            .map_or(f64::INFINITY, |y| distance(&y, x))
    };
    let mut cur = first;
    let start_z = cur.z.clone();
    let mut travelled = 0.0f64;
    let mut h = o.initial_step;
    loop {
        if out.points.len() >= o.max_points {
            out.end = BranchEnd::MaxPoints;
            break;
        }
        if h < o.min_step {
            out.end = BranchEnd::StepTooSmall {
                lambda: cur.point.lambda,
            };
            break;
        }
        let Some(next) = e.step(&cur, h) else {
            h *= 0.5;
            continue;
        };
        let predicted = &cur.z + h * &cur.tangent;
        if (&next.z - &predicted).norm() > 0.5 * h || next.tangent.dot(&cur.tangent) < MAX_TURN_COS
        {
            h *= 0.5;
            continue;
        }
        let grazes: Vec<usize> = (0..cur.point.monitors.len().min(next.point.monitors.len()))
            .filter(|&i| (cur.point.monitors[i] > 0.0) != (next.point.monitors[i] > 0.0))
            .collect();
        if !grazes.is_empty() && h > o.graze_step {
            h = o.graze_step.max(0.25 * h).min(0.5 * h);
            continue;
        }
        let after = out.points.len();
        let fold = (cur.point.tangent_lambda > 0.0) != (next.point.tangent_lambda > 0.0);
        if fold {
            let located = e
                .refine(
                    &cur,
                    h,
                    (cur.point.tangent_lambda, next.point.tangent_lambda),
                    |s| s.point.tangent_lambda,
                )
                .unwrap_or_else(|| next.clone());
            if let Some(w) = parent {
                if half_gap(&located) < 10.0 * w.gap {
                    out.end = BranchEnd::MergedIntoParent {
                        lambda: w.at(located.point.lambda),
                    };
                    break;
                }
            }
            out.bifurcations.push(Bifurcation {
                kind: EventKind::Fold,
                at: located.point.clone(),
                monitor: None,
                after,
            });
            if o.stop_at_fold {
                out.end = BranchEnd::Fold {
                    lambda: located.point.lambda,
                };
                break;
            }
        }
        let (fa, fb) = (flip_test(&cur), flip_test(&next));
        if (fa > 0.0) != (fb > 0.0) {
            let located = e
                .refine(&cur, h, (fa, fb), flip_test)
                .unwrap_or_else(|| next.clone());
            out.doublings.push(Doubling {
                at: located.point.clone(),
                flip: flip_vector(&located.m),
            });
            out.bifurcations.push(Bifurcation {
                kind: EventKind::PeriodDoubling,
                at: located.point,
                monitor: None,
                after,
            });
        }
        if complex_outside(&cur.point) != complex_outside(&next.point) {
            let (fa, fb) = (torus_test(&cur), torus_test(&next));
            let located = if fa.is_finite() && fb.is_finite() && (fa > 0.0) != (fb > 0.0) {
                e.refine(&cur, h, (fa, fb), torus_test)
            } else {
                None
            };
            let at = located.map_or_else(|| next.point.clone(), |s| s.point);
            out.bifurcations.push(Bifurcation {
                kind: EventKind::NeimarkSacker,
                at,
                monitor: None,
                after,
            });
        }
        for i in grazes {
            let (ma, mb) = (cur.point.monitors[i], next.point.monitors[i]);
            let located = e
                .refine(&cur, h, (ma, mb), |s| {
                    s.point.monitors.get(i).copied().unwrap_or(f64::NAN)
                })
                .unwrap_or_else(|| {
                    if ma.abs() < mb.abs() {
                        cur.clone()
                    } else {
                        next.clone()
                    }
                });
            out.bifurcations.push(Bifurcation {
                kind: EventKind::Grazing,
                at: located.point,
                monitor: Some(i),
                after,
            });
        }
        let l = next.point.lambda;
        if l < o.lambda_range[0] || l > o.lambda_range[1] {
            // events beyond the range are not the branch's
            out.bifurcations
                .retain(|b| b.at.lambda >= o.lambda_range[0] && b.at.lambda <= o.lambda_range[1]);
            out.doublings
                .retain(|d| d.at.lambda >= o.lambda_range[0] && d.at.lambda <= o.lambda_range[1]);
            out.end = BranchEnd::LeftRange {
                lambda: cur.point.lambda,
            };
            break;
        }
        if let Some(w) = parent {
            if out.points.len() > 3 && half_gap(&next) < 0.25 * w.gap {
                out.end = BranchEnd::MergedIntoParent { lambda: w.at(l) };
                break;
            }
        }
        travelled += h;
        let easy = next.iterations <= 4;
        let hard = next.iterations >= 8;
        out.points.push(next.point.clone());
        cur = next;
        if parent.is_none() && travelled > 20.0 * h && (&cur.z - &start_z).norm() < h {
            out.end = BranchEnd::Closed;
            break;
        }
        if easy {
            h = (h * STEP_GROWTH).min(o.max_step);
        } else if hard {
            h *= 0.7;
        }
    }
    out
}

impl Traced {
    /// The branch as reported, and the doublings still to open from it.
    fn into_branch(
        self,
        id: usize,
        period: usize,
        parent: Option<Parent>,
    ) -> (ContinuedBranch, Vec<Doubling>) {
        let branch = ContinuedBranch {
            id,
            period,
            parent,
            points: self.points,
            bifurcations: self.bifurcations,
            end: self.end,
        };
        (branch, self.doublings)
    }
}

/// Branch 1: corrected at fixed λ from `x0`, then traced.
fn first_branch<S: SectionMap>(
    e: &Engine<S>,
    x0: &[f64],
    lambda: f64,
    direction: f64,
) -> Option<(ContinuedBranch, Vec<Doubling>)> {
    let first = e.start(x0, lambda, direction)?;
    Some(trace(e, first, None).into_branch(1, e.period, None))
}

/// Continue the branch of period-`period` orbits through `x0` (a guess, corrected at fixed λ
/// first) from `lambda`, towards increasing λ when `direction` > 0. `None` when no orbit is
/// found at the start.
pub fn continue_branch(
    map: &impl SectionMap,
    x0: &[f64],
    lambda: f64,
    period: usize,
    direction: f64,
    opts: &ContinuationOptions,
) -> Option<ContinuedBranch> {
    let e = Engine { map, period, opts };
    first_branch(&e, x0, lambda, direction).map(|(b, _)| b)
}

/// Distances in λ (relative to 1 + |λ|) from a period doubling at which its doubled orbit is
/// looked for, nearest first.
const SWITCH_DISTANCES: [f64; 4] = [1e-4, 1e-3, 1e-5, 1e-2];

/// Offsets along the flip eigenvector, in units of the square root of the distance in λ (the
/// doubled orbit grows like it), tried at each distance.
const SWITCH_OFFSETS: [f64; 3] = [1.0, 0.3, 3.0];

/// The first point of the doubled branch at a period doubling, and the parent gap it starts
/// with: Newton at fixed λ just past the doubling (either side) for the doubled period from the
/// parent's orbit moved along the flip eigenvector v by the square root of the distance (the
/// doubled orbit grows like it), kept when it is no longer the parent (‖P^n(x) − x‖ is not
/// small).
fn switch<S: SectionMap>(e: &Engine<S>, d: &Doubling) -> Option<(Solved, f64)> {
    let dim = e.dim();
    let at = &d.at;
    let n = d.flip.iter().map(|c| c * c).sum::<f64>().sqrt();
    if n.is_nan() || n <= 0.0 {
        return None;
    }
    let v: Vec<f64> = d.flip.iter().map(|c| c / n).collect();
    let anchor = DVector::from_iterator(dim + 1, at.state.iter().copied().chain([at.lambda]));
    let p_lambda = e.p_lambda(&anchor)?;
    let mut fixed = DVector::zeros(dim + 1);
    fixed[dim] = 1.0;
    let scale = 1.0 + sup(&at.state);
    for dl in SWITCH_DISTANCES {
        for side in [1.0, -1.0] {
            let l = at.lambda + side * dl * (1.0 + at.lambda.abs());
            for k in SWITCH_OFFSETS {
                let a = k * dl.sqrt() * scale;
                let guess = DVector::from_iterator(
                    dim + 1,
                    at.state.iter().zip(&v).map(|(x, c)| x + a * c).chain([l]),
                );
                let Some((z, m, it)) =
                    e.correct(guess.clone(), &guess, &fixed, 0.0, &p_lambda, None)
                else {
                    continue;
                };
                let (x, zl) = e.split(&z);
                let Some(y) = e.map.flow(x, zl, e.period / 2) else {
                    continue;
                };
                let gap = distance(&y, x);
                if gap < 0.1 * a {
                    continue; // Newton fell back onto the parent
                }
                let away = &z - &anchor;
                if let Some(first) = e.finish(z, m, it, &away) {
                    return Some((first, gap));
                }
            }
        }
    }
    None
}

/// [`continue_branch`] and, at every period doubling, the doubled branch (switched along the
/// flip eigenvector) continued in turn, up to `opts.max_period`: branch 1 first, then the
/// switched branches in the order they were opened.
pub fn continue_with_switching(
    map: &impl SectionMap,
    x0: &[f64],
    lambda: f64,
    period: usize,
    direction: f64,
    opts: &ContinuationOptions,
) -> Option<Vec<ContinuedBranch>> {
    let e = Engine { map, period, opts };
    let (first, doublings) = first_branch(&e, x0, lambda, direction)?;
    let mut out = vec![first];
    // (branch index in `out`, its doublings still to open)
    let mut queue: Vec<(usize, Vec<Doubling>)> = vec![(0, doublings)];
    let mut next = 0;
    while next < queue.len() {
        let (index, doublings) = std::mem::take(&mut queue[next]);
        next += 1;
        let (pid, pperiod) = (out[index].id, out[index].period);
        if 2 * pperiod > opts.max_period {
            continue;
        }
        let at_lambda: Vec<f64> = doublings.iter().map(|d| d.at.lambda).collect();
        // the parent's doubling a child merged back at: the nearest to its merge other than
        // the one it started from
        let merged_at = |b: &ContinuedBranch| -> Option<f64> {
            let start = b.parent.filter(|p| p.branch == pid)?.lambda;
            let BranchEnd::MergedIntoParent { lambda } = b.end else {
                return None;
            };
            at_lambda
                .iter()
                .copied()
                .filter(|l| *l != start)
                .min_by(|a, c| (a - lambda).abs().total_cmp(&(c - lambda).abs()))
        };
        for d in doublings {
            // the other end of a bubble already traced from its first end
            if out.iter().any(|b| merged_at(b) == Some(d.at.lambda)) {
                continue;
            }
            let child = Engine {
                map,
                period: 2 * pperiod,
                opts,
            };
            let Some((first, gap)) = switch(&child, &d) else {
                continue;
            };
            let parent = Parent {
                branch: pid,
                lambda: d.at.lambda,
            };
            // the gap a merge is told by: the first point's, at most that of a first point
            // found at the nearest distance tried (√1e-4 along the unit flip vector)
            let cap = 2.0 * SWITCH_DISTANCES[0].sqrt() * (1.0 + sup(&d.at.state));
            let watch = MergeWatch {
                gap: gap.min(cap),
                doublings: at_lambda
                    .iter()
                    .copied()
                    .filter(|l| *l != d.at.lambda)
                    .collect(),
            };
            let (branch, doublings) = trace(&child, first, Some(&watch)).into_branch(
                out.len() + 1,
                2 * pperiod,
                Some(parent),
            );
            out.push(branch);
            queue.push((out.len() - 1, doublings));
        }
    }
    Some(out)
}
