//! Two-parameter curves of bifurcations: a fold, a period doubling or a grazing of a period-n
//! orbit continued in (p₁, p₂) by pseudo-arclength on an augmented system, through its turns,
//! with the codimension-two points met on the way (a cusp, a fold-flip, a grazing meeting a fold
//! or a doubling).
//!
//! **The defining system** ([`continue_curve`]). The unknowns are z = (x, p₁, p₂); the equations
//! are the orbit's, G(x, p) = P(x, p) − x = 0, and one scalar test function that vanishes at
//! the event, so the solutions form a curve in (x, p):
//! - a fold: g from the bordered system [[M − I, b], [cᵀ, 0]] [v; g] = [0; 1] (minimally
//!   augmented: g = 0 exactly where M − I is singular, one multiplier at +1), b and c the left
//!   and right null vectors of M − I at the last point, updated along the curve;
//! - a period doubling: the same with M + I (a multiplier at −1);
//! - a grazing: the grazing monitor ([`PlaneMap::monitors`]) of the grazed boundary;
//! - a Neimark–Sacker point: |μ|² − 1 of the complex pair of multipliers nearest the unit
//!   circle (the curve ends where that pair turns real, a strong resonance).
//!
//! M is the monodromy of the period-n map. The test function's gradient follows from the
//! bordered system's adjoint: with [[M ∓ I]ᵀ, c], [bᵀ, 0]] [w; g] = [0; 1],
//! ∂g/∂z_k = −wᵀ (∂M/∂z_k) v; its x-part is −wᵀ (M(x + εv) − M(x − εv)) / 2ε (the second
//! derivative of P is symmetric), its p-part a mixed central difference of four maps. A
//! grazing monitor's and the Neimark–Sacker test's gradients are central differences.
//!
//! **The continuation** is the orbit engine's ([`super::branch`]): predictor along the unit
//! tangent of z, a chord corrector on [H(z); t·(z − z_k) − h] = 0 with the Jacobian of the last
//! point, the new tangent from [[∂H/∂z]; t_kᵀ] t = [0; 1], the step halved when the corrector
//! fails, strays or turns the tangent too far. From its first point a curve is continued both
//! ways until it leaves the parameter box (or closes, or reaches its point count).
//!
//! **Codimension-two points** by test functions along the curve, each located by regula falsi
//! on the arclength: on a fold curve a cusp where the fold's quadratic coefficient
//! wᵀ P_xx[v, v] changes sign (the two fold curves of a hysteresis meet and the jump ends), a
//! fold-flip where det(M + I) changes sign; on a doubling curve a fold-flip where det(M − I)
//! changes sign; on a fold or doubling curve a grazing where a monitor changes sign; on a
//! grazing curve a fold or a doubling where det(M ∓ I) changes sign.
//!
//! Plain data in, plain data out: every result is serde-serialisable for a web worker.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::branch::{SectionMap, MAX_TURN_COS, STEP_GROWTH};
use super::events::EventKind;
use super::shooting::multipliers_of;

/// The section map of a periodically forced system with two parameters p = (p₁, p₂): what a
/// two-parameter curve needs of a vector field ([`SectionMap`] with a second parameter).
pub trait PlaneMap {
    /// Dimension of the state on the section.
    fn dim(&self) -> usize;

    /// The state after `periods` forcing periods from `x` at p, `None` where it cannot be
    /// evaluated (p outside the model's range, or the motion diverged).
    fn flow(&self, x: &[f64], p: [f64; 2], periods: usize) -> Option<Vec<f64>>;

    /// [`Self::flow`] and its monodromy matrix ∂P/∂x.
    fn flow_with_monodromy(
        &self,
        x: &[f64],
        p: [f64; 2],
        periods: usize,
    ) -> Option<(Vec<f64>, DMatrix<f64>)>;

    /// Signed distances of the orbit through `x` from the boundaries it can graze
    /// ([`SectionMap::monitors`]). None by default.
    fn monitors(&self, _x: &[f64], _p: [f64; 2], _periods: usize) -> Vec<f64> {
        Vec::new()
    }

    /// The half-width of a central difference in parameter `k` (0 or 1) at p.
    fn param_step(&self, p: [f64; 2], k: usize) -> f64 {
        1e-6 * (1.0 + p[k].abs())
    }
}

/// A [`PlaneMap`] at a fixed second parameter: the one-parameter section map in p₁ that the
/// orbit engine continues (its events are where the curves start).
pub struct AtSecond<'a, M: PlaneMap> {
    /// The two-parameter map.
    pub map: &'a M,
    /// The fixed p₂.
    pub second: f64,
}

impl<M: PlaneMap> SectionMap for AtSecond<'_, M> {
    fn dim(&self) -> usize {
        self.map.dim()
    }

    fn flow(&self, x: &[f64], lambda: f64, periods: usize) -> Option<Vec<f64>> {
        self.map.flow(x, [lambda, self.second], periods)
    }

    fn flow_with_monodromy(
        &self,
        x: &[f64],
        lambda: f64,
        periods: usize,
    ) -> Option<(Vec<f64>, DMatrix<f64>)> {
        self.map
            .flow_with_monodromy(x, [lambda, self.second], periods)
    }

    fn monitors(&self, x: &[f64], lambda: f64, periods: usize) -> Vec<f64> {
        self.map.monitors(x, [lambda, self.second], periods)
    }

    fn lambda_step(&self, lambda: f64) -> f64 {
        self.map.param_step([lambda, self.second], 0)
    }
}

/// The kind of a two-parameter curve: the one-parameter event it continues.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CurveKind {
    /// A multiplier at +1 (a turning point of the branch).
    Fold,
    /// A multiplier at −1.
    PeriodDoubling,
    /// The orbit touches a clearance boundary (one grazing monitor at zero).
    Grazing,
    /// A complex pair of multipliers on the unit circle (a torus is born).
    NeimarkSacker,
}

impl CurveKind {
    /// Every kind, in the order the CLI lists them.
    pub const ALL: [CurveKind; 4] = [
        CurveKind::Fold,
        CurveKind::PeriodDoubling,
        CurveKind::NeimarkSacker,
        CurveKind::Grazing,
    ];

    /// The one-parameter event a curve of this kind continues.
    pub fn event(self) -> EventKind {
        match self {
            CurveKind::Fold => EventKind::Fold,
            CurveKind::PeriodDoubling => EventKind::PeriodDoubling,
            CurveKind::Grazing => EventKind::Grazing,
            CurveKind::NeimarkSacker => EventKind::NeimarkSacker,
        }
    }

    /// `fold`, `period-doubling`, `grazing` (the event's name).
    pub fn name(self) -> &'static str {
        self.event().name()
    }

    /// The kind named `name` ([`Self::name`]).
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }

    /// The sign in M − σI whose singularity the curve holds: +1 for a fold, −1 for a doubling.
    fn shift(self) -> Option<f64> {
        match self {
            CurveKind::Fold => Some(1.0),
            CurveKind::PeriodDoubling => Some(-1.0),
            CurveKind::Grazing | CurveKind::NeimarkSacker => None,
        }
    }
}

/// A multiplier whose imaginary part is below this (relative to 1 + |re|) is real.
const COMPLEX: f64 = 1e-8;

/// The Neimark–Sacker test of a monodromy: |μ|² − 1 of its complex pair nearest the unit
/// circle; `None` when no multiplier is complex.
pub fn neimark_sacker_test(m: &DMatrix<f64>) -> Option<f64> {
    let (_, mu) = multipliers_of(m);
    mu.iter()
        .filter(|z| z[1].abs() > COMPLEX * (1.0 + z[0].abs()))
        .map(|z| z[0] * z[0] + z[1] * z[1] - 1.0)
        .min_by(|a, b| a.abs().total_cmp(&b.abs()))
}

/// A codimension-two point: where a curve meets another event.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CodimTwoKind {
    /// Two fold curves meet (the fold's quadratic coefficient vanishes): the hysteresis ends.
    Cusp,
    /// A fold and a period doubling at once (multipliers +1 and −1).
    FoldFlip,
    /// A fold orbit grazes a boundary.
    FoldGrazing,
    /// A period-doubling orbit grazes a boundary.
    FlipGrazing,
}

impl CodimTwoKind {
    /// `cusp`, `fold-flip`, `fold-grazing`, `flip-grazing`.
    pub fn name(self) -> &'static str {
        match self {
            CodimTwoKind::Cusp => "cusp",
            CodimTwoKind::FoldFlip => "fold-flip",
            CodimTwoKind::FoldGrazing => "fold-grazing",
            CodimTwoKind::FlipGrazing => "flip-grazing",
        }
    }
}

/// Settings of a curve run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CurveOptions {
    /// The box [p₁ low, p₁ high] × [p₂ low, p₂ high]; the curve ends where it leaves it.
    pub bounds: [[f64; 2]; 2],
    /// Points per curve at most (both ways together).
    pub max_points: usize,
    /// First arclength step.
    pub initial_step: f64,
    /// Smallest arclength step before the curve is given up.
    pub min_step: f64,
    /// Largest arclength step.
    pub max_step: f64,
    /// The corrector stops when ‖P(x) − x‖∞ < this × (1 + ‖x‖∞) and |test| < this.
    pub newton_tolerance: f64,
    /// Corrector iterations allowed per step.
    pub newton_iterations: usize,
    /// Codimension-two points are refined until the bracketing arclength is below this.
    pub refine_tolerance: f64,
}

impl Default for CurveOptions {
    fn default() -> Self {
        Self {
            bounds: [[f64::NEG_INFINITY, f64::INFINITY]; 2],
            max_points: 2000,
            initial_step: 1e-3,
            min_step: 1e-7,
            max_step: 0.02,
            newton_tolerance: 1e-9,
            newton_iterations: 10,
            refine_tolerance: 1e-7,
        }
    }
}

/// One point of a curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CurvePoint {
    /// (p₁, p₂).
    pub params: [f64; 2],
    /// The orbit's state on the section.
    pub state: Vec<f64>,
    /// |Floquet multipliers|, descending.
    pub floquet_moduli: Vec<f64>,
    /// The multipliers [re, im] in the order of `floquet_moduli`.
    pub floquet_multipliers: Vec<[f64; 2]>,
}

/// A codimension-two point located on a curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CodimTwoPoint {
    /// Cusp, fold-flip, fold-grazing or flip-grazing.
    pub kind: CodimTwoKind,
    /// The located point.
    pub at: CurvePoint,
    /// For a grazing, the index of the monitor that changed sign.
    pub monitor: Option<usize>,
}

/// Why one end of a curve ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "reason")]
pub enum CurveEnd {
    /// The curve left the box; the last point inside was at `params`.
    LeftBox {
        /// (p₁, p₂) of the last point.
        params: [f64; 2],
    },
    /// The curve came back to its first point.
    Closed,
    /// [`CurveOptions::max_points`] reached.
    MaxPoints,
    /// The step fell below [`CurveOptions::min_step`].
    StepTooSmall {
        /// (p₁, p₂) of the last point.
        params: [f64; 2],
    },
}

/// A continued curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Curve {
    /// Fold, period doubling or grazing.
    pub kind: CurveKind,
    /// Period of its orbits in forcing periods.
    pub period: usize,
    /// For a grazing curve, the monitor held at zero.
    pub monitor: Option<usize>,
    /// Its points from one end to the other; the start is point `start`.
    pub points: Vec<CurvePoint>,
    /// The index of the first point (the one-parameter event it was started from).
    pub start: usize,
    /// Codimension-two points met, in curve order.
    pub codim_two: Vec<CodimTwoPoint>,
    /// Why each end ended: [the end before `start`, the end after it].
    pub ends: [CurveEnd; 2],
}

/// Where a curve starts: a located one-parameter event.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveStart {
    /// Fold, period doubling or grazing.
    pub kind: CurveKind,
    /// The event's orbit state.
    pub state: Vec<f64>,
    /// The event's (p₁, p₂).
    pub params: [f64; 2],
    /// Period of the orbit in forcing periods.
    pub period: usize,
    /// For a grazing, the monitor that changed sign.
    pub monitor: Option<usize>,
}

/// The bordering vectors b, c of a fold or doubling curve's test function.
#[derive(Debug, Clone)]
struct Border {
    b: DVector<f64>,
    c: DVector<f64>,
}

/// A codimension-two test function's value at a point: its kind, the monitor it watches (for a
/// grazing) and the value whose sign change locates it.
type Test = (CodimTwoKind, Option<usize>, f64);

/// A solved point with what the next step needs.
#[derive(Clone)]
struct Solved {
    z: DVector<f64>,
    /// ∂H/∂z, (d + 1) × (d + 2).
    jac: DMatrix<f64>,
    /// The bordering the next points' test function uses (updated at this point).
    border: Option<Border>,
    tangent: DVector<f64>,
    iterations: usize,
    /// The codimension-two test functions here (see [`Defining::tests`]).
    tests: Vec<Test>,
    point: CurvePoint,
}

fn sup(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// M − σI.
fn shifted(m: &DMatrix<f64>, sigma: f64) -> DMatrix<f64> {
    let mut a = m.clone();
    for i in 0..a.nrows() {
        a[(i, i)] -= sigma;
    }
    a
}

/// The bordered system's solutions: v and g from [[A, b], [cᵀ, 0]] [v; g] = [0; 1], and w from
/// its adjoint [[Aᵀ, c], [bᵀ, 0]] [w; g] = [0; 1].
fn bordered_null(a: &DMatrix<f64>, border: &Border) -> Option<(DVector<f64>, f64, DVector<f64>)> {
    let d = a.nrows();
    let solve = |a: &DMatrix<f64>, right: &DVector<f64>, below: &DVector<f64>| {
        let mut k = DMatrix::zeros(d + 1, d + 1);
        k.view_mut((0, 0), (d, d)).copy_from(a);
        for i in 0..d {
            k[(i, d)] = right[i];
            k[(d, i)] = below[i];
        }
        let mut rhs = DVector::zeros(d + 1);
        rhs[d] = 1.0;
        k.lu().solve_mut(&mut rhs).then_some(rhs)
    };
    let vg = solve(a, &border.b, &border.c)?;
    let wg = solve(&a.transpose(), &border.c, &border.b)?;
    let ok = vg.iter().chain(wg.iter()).all(|v| v.is_finite());
    ok.then(|| {
        (
            vg.rows(0, d).into_owned(),
            vg[d],
            wg.rows(0, d).into_owned(),
        )
    })
}

/// The bordering of a singular A from its smallest singular value's vectors: b the left, c
/// the right null vector.
fn initial_border(a: &DMatrix<f64>) -> Option<Border> {
    let svd = a.clone().svd(true, true);
    let k = svd
        .singular_values
        .iter()
        .enumerate()
        .min_by(|x, y| x.1.total_cmp(y.1))?
        .0;
    let b = svd.u?.column(k).into_owned();
    let c = svd.v_t?.row(k).transpose();
    Some(Border { b, c })
}

/// The defining system of one curve.
struct Defining<'a, M: PlaneMap> {
    map: &'a M,
    kind: CurveKind,
    period: usize,
    monitor: Option<usize>,
    opts: &'a CurveOptions,
}

impl<M: PlaneMap> Defining<'_, M> {
    fn dim(&self) -> usize {
        self.map.dim()
    }

    fn split<'z>(&self, z: &'z DVector<f64>) -> (&'z [f64], [f64; 2]) {
        let d = self.dim();
        (&z.as_slice()[..d], [z[d], z[d + 1]])
    }

    /// The test function at (x, p) with its monodromy M: the bordered g, or the monitor.
    fn test(
        &self,
        x: &[f64],
        p: [f64; 2],
        m: &DMatrix<f64>,
        border: Option<&Border>,
    ) -> Option<f64> {
        match (self.kind.shift(), border) {
            (Some(sigma), Some(b)) => bordered_null(&shifted(m, sigma), b).map(|(_, g, _)| g),
            _ if self.kind == CurveKind::NeimarkSacker => neimark_sacker_test(m),
            _ => self
                .map
                .monitors(x, p, self.period)
                .get(self.monitor?)
                .copied()
                .filter(|v| v.is_finite()),
        }
    }

    /// H(z) = [P(x, p) − x; test] and the monodromy.
    fn residual(
        &self,
        z: &DVector<f64>,
        border: Option<&Border>,
    ) -> Option<(DVector<f64>, DMatrix<f64>)> {
        let (x, p) = self.split(z);
        let (px, m) = self.map.flow_with_monodromy(x, p, self.period)?;
        let g = self.test(x, p, &m, border)?;
        let h = DVector::from_iterator(
            self.dim() + 1,
            px.iter().zip(x).map(|(a, b)| a - b).chain([g]),
        );
        h.iter().all(|v| v.is_finite()).then_some((h, m))
    }

    /// ∂P/∂p_k by a central difference.
    fn p_param(&self, x: &[f64], p: [f64; 2], k: usize) -> Option<DVector<f64>> {
        let h = self.map.param_step(p, k);
        let (mut up, mut down) = (p, p);
        up[k] += h;
        down[k] -= h;
        let a = self.map.flow(x, up, self.period)?;
        let b = self.map.flow(x, down, self.period)?;
        Some(DVector::from_iterator(
            self.dim(),
            a.iter().zip(&b).map(|(a, b)| (a - b) / (2.0 * h)),
        ))
    }

    /// The half-width of the differences along a unit direction of the state at x.
    fn state_step(x: &[f64]) -> f64 {
        1e-5 * (1.0 + sup(x))
    }

    /// The gradient of the bordered test function (−wᵀ ∂M/∂z v), with the fold's quadratic
    /// coefficient wᵀ P_xx[v, v] (the cusp's test), the new bordering (w, v normalised) and
    /// the test's gradient row.
    fn bordered_gradient(
        &self,
        x: &[f64],
        p: [f64; 2],
        m: &DMatrix<f64>,
        sigma: f64,
        border: &Border,
    ) -> Option<(DVector<f64>, f64, Border)> {
        let d = self.dim();
        let (v, _, w) = bordered_null(&shifted(m, sigma), border)?;
        let vn = v.norm();
        if !(vn.is_finite() && vn > 0.0) {
            return None;
        }
        let e = Self::state_step(x) / vn;
        let along =
            |s: f64| -> Vec<f64> { x.iter().zip(v.iter()).map(|(a, b)| a + s * b).collect() };
        let (xp, xm) = (along(e), along(-e));
        let (_, mp) = self.map.flow_with_monodromy(&xp, p, self.period)?;
        let (_, mm) = self.map.flow_with_monodromy(&xm, p, self.period)?;
        // D = ∂M/∂x [v]: its rows by wᵀ give ∂(wᵀ M v)/∂x by the symmetry of P_xx
        let dm = (mp - mm) / (2.0 * e);
        let gx = -(dm.transpose() * &w);
        let quadratic = w.dot(&(&dm * &v));
        let mut grad = DVector::zeros(d + 2);
        grad.rows_mut(0, d).copy_from(&gx);
        for k in 0..2 {
            let h = self.map.param_step(p, k);
            let (mut up, mut down) = (p, p);
            up[k] += 100.0 * h;
            down[k] -= 100.0 * h;
            let h = 100.0 * h;
            let f = |y: &[f64], q: [f64; 2]| self.map.flow(y, q, self.period);
            let (a, b, c, dd) = (f(&xp, up)?, f(&xm, up)?, f(&xp, down)?, f(&xm, down)?);
            let mixed = DVector::from_iterator(
                d,
                (0..d).map(|i| (a[i] - b[i] - c[i] + dd[i]) / (4.0 * e * h)),
            );
            grad[d + k] = -w.dot(&mixed);
        }
        let wn = w.norm();
        let next = Border {
            b: &w / wn,
            c: &v / vn,
        };
        grad.iter()
            .all(|g| g.is_finite())
            .then_some((grad, quadratic, next))
    }

    /// The gradient of the grazing monitor, or of the Neimark–Sacker test, by central
    /// differences.
    fn monitor_gradient(&self, z: &DVector<f64>) -> Option<DVector<f64>> {
        let d = self.dim();
        let (x, p) = self.split(z);
        let mut grad = DVector::zeros(d + 2);
        for k in 0..d + 2 {
            let h = if k < d {
                1e-6 * (1.0 + sup(x))
            } else {
                self.map.param_step(p, k - d)
            };
            let at = |s: f64| -> Option<f64> {
                let mut y = z.clone();
                y[k] += s;
                let (x, p) = self.split(&y);
                if self.kind == CurveKind::NeimarkSacker {
                    let (_, m) = self.map.flow_with_monodromy(x, p, self.period)?;
                    return neimark_sacker_test(&m);
                }
                self.map
                    .monitors(x, p, self.period)
                    .get(self.monitor?)
                    .copied()
            };
            grad[k] = (at(h)? - at(-h)?) / (2.0 * h);
        }
        grad.iter().all(|g| g.is_finite()).then_some(grad)
    }

    /// The codimension-two test functions at a point of this curve.
    fn tests(&self, x: &[f64], p: [f64; 2], m: &DMatrix<f64>, quadratic: Option<f64>) -> Vec<Test> {
        let det = |sigma: f64| shifted(m, sigma).determinant();
        let mut out = Vec::new();
        match self.kind {
            CurveKind::Fold => {
                if let Some(q) = quadratic {
                    out.push((CodimTwoKind::Cusp, None, q));
                }
                out.push((CodimTwoKind::FoldFlip, None, det(-1.0)));
            }
            CurveKind::PeriodDoubling => out.push((CodimTwoKind::FoldFlip, None, det(1.0))),
            CurveKind::Grazing => {
                out.push((CodimTwoKind::FoldGrazing, self.monitor, det(1.0)));
                out.push((CodimTwoKind::FlipGrazing, self.monitor, det(-1.0)));
            }
            // its ends at a strong resonance (the pair turns real) end the curve instead
            CurveKind::NeimarkSacker => {}
        }
        let graze = match self.kind {
            CurveKind::Fold => Some(CodimTwoKind::FoldGrazing),
            CurveKind::PeriodDoubling => Some(CodimTwoKind::FlipGrazing),
            CurveKind::Grazing | CurveKind::NeimarkSacker => None,
        };
        if let Some(kind) = graze {
            for (i, v) in self.map.monitors(x, p, self.period).into_iter().enumerate() {
                out.push((kind, Some(i), v));
            }
        }
        out
    }

    /// The Jacobian ∂H/∂z at a solution, the bordering for the next points and the tests.
    fn linearise(
        &self,
        z: &DVector<f64>,
        m: &DMatrix<f64>,
        border: Option<&Border>,
    ) -> Option<(DMatrix<f64>, Option<Border>, Vec<Test>)> {
        let d = self.dim();
        let (x, p) = self.split(z);
        let mut jac = DMatrix::zeros(d + 1, d + 2);
        jac.view_mut((0, 0), (d, d)).copy_from(&shifted(m, 1.0));
        for k in 0..2 {
            let pk = self.p_param(x, p, k)?;
            jac.view_mut((0, d + k), (d, 1)).copy_from(&pk);
        }
        let (grad, quadratic, next) = match (self.kind.shift(), border) {
            (Some(sigma), Some(b)) => {
                let (g, q, n) = self.bordered_gradient(x, p, m, sigma, b)?;
                (g, Some(q), Some(n))
            }
            _ => (self.monitor_gradient(z)?, None, None),
        };
        jac.view_mut((d, 0), (1, d + 2))
            .copy_from(&grad.transpose());
        let tests = self.tests(x, p, m, quadratic);
        jac.iter()
            .all(|v| v.is_finite())
            .then_some((jac, next, tests))
    }

    /// Chord iteration on [H(z); row·(z − anchor) − s] = 0 from `guess` with the Jacobian
    /// `jac` (of a nearby point) and the test function's `border`: the solution, its monodromy
    /// and the iterations.
    fn correct(
        &self,
        guess: DVector<f64>,
        anchor: &DVector<f64>,
        row: &DVector<f64>,
        s: f64,
        jac: &DMatrix<f64>,
        border: Option<&Border>,
    ) -> Option<(DVector<f64>, DMatrix<f64>, usize)> {
        let d = self.dim();
        let mut k = DMatrix::zeros(d + 2, d + 2);
        k.view_mut((0, 0), (d + 1, d + 2)).copy_from(jac);
        k.view_mut((d + 1, 0), (1, d + 2))
            .copy_from(&row.transpose());
        let lu = k.lu();
        let tol = self.opts.newton_tolerance;
        let mut z = guess;
        let mut last = f64::INFINITY;
        for it in 0..self.opts.newton_iterations {
            let (h, m) = self.residual(&z, border)?;
            let (x, _) = self.split(&z);
            let arc = row.dot(&(&z - anchor)) - s;
            let orbit = sup(&h.as_slice()[..d]) / (1.0 + sup(x));
            let size = orbit.max(h[d].abs()).max(arc.abs());
            if !size.is_finite() {
                return None;
            }
            if orbit < tol && h[d].abs() < tol && arc.abs() < tol * (1.0 + s.abs()) {
                return Some((z, m, it));
            }
            if size > 0.5 * last {
                return None;
            }
            last = size;
            let mut rhs = DVector::from_iterator(d + 2, h.iter().map(|v| -v).chain([-arc]));
            if !lu.solve_mut(&mut rhs) {
                return None;
            }
            z += rhs;
        }
        None
    }

    /// The unit tangent at a solution with Jacobian `jac`, oriented along `previous`.
    fn tangent(&self, jac: &DMatrix<f64>, previous: &DVector<f64>) -> Option<DVector<f64>> {
        let d = self.dim();
        let mut k = DMatrix::zeros(d + 2, d + 2);
        k.view_mut((0, 0), (d + 1, d + 2)).copy_from(jac);
        k.view_mut((d + 1, 0), (1, d + 2))
            .copy_from(&previous.transpose());
        let mut rhs = DVector::zeros(d + 2);
        rhs[d + 1] = 1.0;
        if !k.lu().solve_mut(&mut rhs) {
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

    /// Complete a corrected point: Jacobian, bordering, tangent, multipliers, tests.
    fn finish(
        &self,
        z: DVector<f64>,
        m: DMatrix<f64>,
        iterations: usize,
        border: Option<&Border>,
        orient: &DVector<f64>,
    ) -> Option<Solved> {
        let (jac, next, tests) = self.linearise(&z, &m, border)?;
        let tangent = self.tangent(&jac, orient)?;
        let (x, p) = self.split(&z);
        let (moduli, mu) = multipliers_of(&m);
        let point = CurvePoint {
            params: p,
            state: x.to_vec(),
            floquet_moduli: moduli,
            floquet_multipliers: mu,
        };
        Some(Solved {
            z,
            jac,
            border: next.or_else(|| border.cloned()),
            tangent,
            iterations,
            tests,
            point,
        })
    }

    /// The point at arclength `s` from `from` along its tangent.
    fn step(&self, from: &Solved, s: f64) -> Option<Solved> {
        let guess = &from.z + s * &from.tangent;
        let border = from.border.as_ref();
        let (z, m, it) = self.correct(guess, &from.z, &from.tangent, s, &from.jac, border)?;
        self.finish(z, m, it, border, &from.tangent)
    }

    /// The first point: the event corrected at fixed p₂, its tangent oriented to increase p₂.
    fn start(&self, start: &CurveStart) -> Option<Solved> {
        let d = self.dim();
        let z0 = DVector::from_iterator(d + 2, start.state.iter().copied().chain(start.params));
        let (x, p) = self.split(&z0);
        let (_, m) = self.map.flow_with_monodromy(x, p, self.period)?;
        let border = self
            .kind
            .shift()
            .and_then(|s| initial_border(&shifted(&m, s)));
        let (jac, next, _) = self.linearise(&z0, &m, border.as_ref())?;
        let border = next.or(border);
        let mut fixed = DVector::zeros(d + 2);
        fixed[d + 1] = 1.0;
        let (z, m, it) = self
            .correct(z0.clone(), &z0, &fixed, 0.0, &jac, border.as_ref())
            .or_else(|| {
                // a first point far from the event: Newton with a fresh Jacobian each time
                let mut z = z0.clone();
                for _ in 0..self.opts.newton_iterations {
                    let (_, m) = self.residual(&z, border.as_ref())?;
                    let (jac, _, _) = self.linearise(&z, &m, border.as_ref())?;
                    if let Some(done) =
                        self.correct(z.clone(), &z0, &fixed, 0.0, &jac, border.as_ref())
                    {
                        return Some(done);
                    }
                    z = self.newton_update(&z, &z0, &fixed, &jac, border.as_ref())?;
                }
                None
            })?;
        let mut orient = DVector::zeros(d + 2);
        orient[d + 1] = 1.0;
        let first = self.finish(z, m, it, border.as_ref(), &orient)?;
        Some(first)
    }

    /// One Newton update of z with the Jacobian `jac` and the fixing row.
    fn newton_update(
        &self,
        z: &DVector<f64>,
        anchor: &DVector<f64>,
        row: &DVector<f64>,
        jac: &DMatrix<f64>,
        border: Option<&Border>,
    ) -> Option<DVector<f64>> {
        let d = self.dim();
        let (h, _) = self.residual(z, border)?;
        let arc = row.dot(&(z - anchor));
        let mut k = DMatrix::zeros(d + 2, d + 2);
        k.view_mut((0, 0), (d + 1, d + 2)).copy_from(jac);
        k.view_mut((d + 1, 0), (1, d + 2))
            .copy_from(&row.transpose());
        let mut rhs = DVector::from_iterator(d + 2, h.iter().map(|v| -v).chain([-arc]));
        k.lu().solve_mut(&mut rhs).then(|| z + rhs)
    }

    /// Regula falsi (Illinois) on the arclength s ∈ (0, h) from `a` for a sign change of test
    /// `index` (`fa` at s = 0, `fb` at s = h): the located point.
    fn refine(&self, a: &Solved, h: f64, (fa, fb): (f64, f64), index: usize) -> Option<Solved> {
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
            let Some(trial) = self.step(a, s) else {
                return best;
            };
            let fs = trial.tests.get(index).map_or(f64::NAN, |t| t.2);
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

    /// The point where the curve from `cur` to `next` (outside the box) crosses the box's edge,
    /// corrected onto the edge (the crossed parameter fixed at its bound).
    fn on_edge(&self, cur: &Solved, next: &Solved) -> Option<Solved> {
        let d = self.dim();
        let (a, b) = (cur.point.params, next.point.params);
        // the first bound crossed along the chord, as (t, coordinate, bound)
        let (t, k, bound) = (0..2)
            .flat_map(|k| self.opts.bounds[k].map(|bound| (k, bound)))
            .filter_map(|(k, bound)| {
                let t = (bound - a[k]) / (b[k] - a[k]);
                (t.is_finite() && (0.0..=1.0).contains(&t)).then_some((t, k, bound))
            })
            .min_by(|x, y| x.0.total_cmp(&y.0))?;
        let guess = &cur.z + t * (&next.z - &cur.z);
        let mut row = DVector::zeros(d + 2);
        row[d + k] = 1.0;
        let origin = DVector::zeros(d + 2);
        let border = cur.border.as_ref();
        let (z, m, it) = self.correct(guess, &origin, &row, bound, &cur.jac, border)?;
        self.finish(z, m, it, border, &cur.tangent)
    }

    fn inside(&self, p: [f64; 2]) -> bool {
        let [a, b] = self.opts.bounds;
        (a[0]..=a[1]).contains(&p[0]) && (b[0]..=b[1]).contains(&p[1])
    }

    /// Continue one way from `first` (its tangent reversed when `backward`), at most `budget`
    /// points after it: the points, the codimension-two points met, and why it ended.
    fn trace(
        &self,
        first: &Solved,
        backward: bool,
        budget: usize,
    ) -> (Vec<CurvePoint>, Vec<CodimTwoPoint>, CurveEnd) {
        let o = self.opts;
        let mut cur = first.clone();
        if backward {
            cur.tangent = -cur.tangent;
        }
        let mut points = Vec::new();
        let mut found = Vec::new();
        let mut travelled = 0.0f64;
        let mut h = o.initial_step;
        let end = loop {
            if points.len() >= budget {
                break CurveEnd::MaxPoints;
            }
            if h < o.min_step {
                break CurveEnd::StepTooSmall {
                    params: cur.point.params,
                };
            }
            let Some(next) = self.step(&cur, h) else {
                h *= 0.5;
                continue;
            };
            let predicted = &cur.z + h * &cur.tangent;
            if (&next.z - &predicted).norm() > 0.5 * h
                || next.tangent.dot(&cur.tangent) < MAX_TURN_COS
            {
                h *= 0.5;
                continue;
            }
            for (i, (a, b)) in cur.tests.iter().zip(&next.tests).enumerate() {
                if a.0 != b.0 || a.1 != b.1 || !(a.2.is_finite() && b.2.is_finite()) {
                    continue;
                }
                if (a.2 > 0.0) != (b.2 > 0.0) {
                    let at = self
                        .refine(&cur, h, (a.2, b.2), i)
                        .map_or_else(|| next.point.clone(), |s| s.point);
                    if self.inside(at.params) {
                        found.push(CodimTwoPoint {
                            kind: a.0,
                            at,
                            monitor: a.1,
                        });
                    }
                }
            }
            if !self.inside(next.point.params) {
                if let Some(edge) = self.on_edge(&cur, &next) {
                    if (&edge.z - &cur.z).norm() > o.min_step {
                        points.push(edge.point.clone());
                        cur = edge;
                    }
                }
                break CurveEnd::LeftBox {
                    params: cur.point.params,
                };
            }
            travelled += h;
            let easy = next.iterations <= 3;
            let hard = next.iterations >= 6;
            points.push(next.point.clone());
            cur = next;
            if travelled > 20.0 * h && (&cur.z - &first.z).norm() < h {
                break CurveEnd::Closed;
            }
            if easy {
                h = (h * STEP_GROWTH).min(o.max_step);
            } else if hard {
                h *= 0.7;
            }
        };
        (points, found, end)
    }
}

/// Continue the curve of `start.kind` through the located one-parameter event `start` of a
/// period-`start.period` orbit, both ways in (p₁, p₂) until it leaves `opts.bounds` (or closes,
/// or reaches `opts.max_points`). `None` when the event cannot be corrected onto the defining
/// system (no such event there, or a grazing without its monitor).
pub fn continue_curve(
    map: &impl PlaneMap,
    start: &CurveStart,
    opts: &CurveOptions,
) -> Option<Curve> {
    if start.kind == CurveKind::Grazing && start.monitor.is_none() {
        return None;
    }
    let e = Defining {
        map,
        kind: start.kind,
        period: start.period,
        monitor: start.monitor,
        opts,
    };
    let first = e.start(start)?;
    let budget = opts.max_points.saturating_sub(1);
    let (after, found_after, end_after) = e.trace(&first, false, budget);
    let (before, found_before, end_before) = if end_after == CurveEnd::Closed {
        (Vec::new(), Vec::new(), CurveEnd::Closed)
    } else {
        e.trace(&first, true, budget.saturating_sub(after.len()))
    };
    let start_index = before.len();
    let points: Vec<CurvePoint> = before
        .into_iter()
        .rev()
        .chain([first.point])
        .chain(after)
        .collect();
    let codim_two = found_before.into_iter().rev().chain(found_after).collect();
    Some(Curve {
        kind: start.kind,
        period: start.period,
        monitor: start.monitor,
        points,
        start: start_index,
        codim_two,
        ends: [end_before, end_after],
    })
}
