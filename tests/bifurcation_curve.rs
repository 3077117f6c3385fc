//! Two-parameter bifurcation curves against independent facts: a Duffing oscillator's fold
//! curve and cusp where harmonic balance puts them, the gear's fold curve in (Ω, ζ_m) through
//! the turning points of `orbit_branches`, its points folds of the one-parameter branch there,
//! and its cusp where the two turning points merge.

use nalgebra::DMatrix;

use hcrg::analysis::branch::{continue_branch, ContinuationOptions};
use hcrg::analysis::curve::{
    continue_curve, AtSecond, CodimTwoKind, CurveKind, CurveOptions, CurveStart, PlaneMap,
};
use hcrg::analysis::events::EventKind;
use hcrg::analysis::gear_branch::{orbit_branches, BranchSpec};
use hcrg::analysis::gear_curve::{bifurcation_curves, CurveError, CurveField, CurveSpec};
use hcrg::analysis::sweep::SweepParam;
use hcrg::analysis::Window;
use hcrg::model::{Control, Controls, GearPairParams};

/// The Duffing oscillator x'' + δx' + x + βx³ = γ cos ωt over the phase θ = ωt ∈ [0, 2π] with
/// p = (ω, γ): state (x, dx/dt), RK4 on a fixed phase grid, the tangent system beside it.
struct Duffing {
    delta: f64,
    beta: f64,
    steps: usize,
}

impl Duffing {
    /// d/dθ of (x, v, w columns) at phase θ.
    fn field(&self, theta: f64, [omega, gamma]: [f64; 2], s: &[f64; 6]) -> [f64; 6] {
        let [x, v, a, b, c, d] = *s;
        let acc = gamma * theta.cos() - self.delta * v - x - self.beta * x * x * x;
        let k = -1.0 - 3.0 * self.beta * x * x;
        [
            v / omega,
            acc / omega,
            c / omega,
            d / omega,
            (k * a - self.delta * c) / omega,
            (k * b - self.delta * d) / omega,
        ]
    }

    /// (x, v) and the columns of ∂(x, v)/∂(x0, v0) after `periods` forcing periods.
    fn run(&self, x: &[f64], p: [f64; 2], periods: usize) -> [f64; 6] {
        let mut s = [x[0], x[1], 1.0, 0.0, 0.0, 1.0];
        let h = std::f64::consts::TAU / self.steps as f64;
        for _ in 0..periods {
            for i in 0..self.steps {
                let t = i as f64 * h;
                let add = |s: &[f64; 6], k: &[f64; 6], c: f64| -> [f64; 6] {
                    std::array::from_fn(|j| s[j] + c * k[j])
                };
                let k1 = self.field(t, p, &s);
                let k2 = self.field(t + 0.5 * h, p, &add(&s, &k1, 0.5 * h));
                let k3 = self.field(t + 0.5 * h, p, &add(&s, &k2, 0.5 * h));
                let k4 = self.field(t + h, p, &add(&s, &k3, h));
                s = std::array::from_fn(|j| {
                    s[j] + h / 6.0 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j])
                });
            }
        }
        s
    }
}

impl PlaneMap for Duffing {
    fn dim(&self) -> usize {
        2
    }

    fn flow(&self, x: &[f64], p: [f64; 2], periods: usize) -> Option<Vec<f64>> {
        let s = self.run(x, p, periods);
        Some(vec![s[0], s[1]])
    }

    fn flow_with_monodromy(
        &self,
        x: &[f64],
        p: [f64; 2],
        periods: usize,
    ) -> Option<(Vec<f64>, DMatrix<f64>)> {
        let s = self.run(x, p, periods);
        Some((
            vec![s[0], s[1]],
            DMatrix::from_row_slice(2, 2, &[s[2], s[3], s[4], s[5]]),
        ))
    }
}

/// Harmonic balance x ≈ A cos(ωt − φ): γ² = a[(s + ca)² + (δω)²] with a = A², s = 1 − ω²,
/// c = ¾β. Its folds at fixed ω are where ∂γ²/∂a = 0: 3c²a² + 4csa + s² + δ²ω² = 0, so
/// a± = (−2s ± √(s² − 3δ²ω²)) / 3c, real beyond the cusp where s² = 3δ²ω². The fold curve in
/// (ω, γ): [(ω, γ−), (ω, γ+)] at ω, `None` before the cusp.
fn harmonic_balance_fold_curve(d: &Duffing, omega: f64) -> Option<[f64; 2]> {
    let (s, c) = (1.0 - omega * omega, 0.75 * d.beta);
    let dw2 = (d.delta * omega).powi(2);
    let disc = s * s - 3.0 * dw2;
    if disc < 0.0 || s > 0.0 {
        return None;
    }
    let gamma = |a: f64| (a * ((s + c * a).powi(2) + dw2)).sqrt();
    let r = disc.sqrt();
    Some([
        gamma((-2.0 * s - r) / (3.0 * c)),
        gamma((-2.0 * s + r) / (3.0 * c)),
    ])
}

/// The harmonic-balance cusp (ω_c, γ_c): ω_c² − √3 δ ω_c − 1 = 0, a_c = −2s/3c,
/// γ_c² = (4/3) δ² ω_c² a_c.
fn harmonic_balance_cusp(d: &Duffing) -> [f64; 2] {
    let r3 = 3f64.sqrt();
    let w = 0.5 * (r3 * d.delta + (3.0 * d.delta * d.delta + 4.0).sqrt());
    let a = 2.0 * (w * w - 1.0) / (2.25 * d.beta);
    [w, (4.0 / 3.0 * d.delta * d.delta * w * w * a).sqrt()]
}

const DUFFING: Duffing = Duffing {
    delta: 0.05,
    beta: 0.02,
    steps: 400,
};

/// The folds of the Duffing branch at γ over ω ∈ [0.6, 1.5], as curve starts.
fn duffing_folds(d: &Duffing, gamma: f64) -> Vec<CurveStart> {
    let slice = AtSecond {
        map: d,
        second: gamma,
    };
    let mut x = vec![0.0, 0.0];
    for _ in 0..300 {
        x = d.flow(&x, [0.6, gamma], 1).unwrap();
    }
    let opts = ContinuationOptions {
        lambda_range: [0.6, 1.5],
        ..ContinuationOptions::default()
    };
    let b = continue_branch(&slice, &x, 0.6, 1, 1.0, &opts).expect("a branch");
    b.bifurcations
        .iter()
        .filter(|e| e.kind == EventKind::Fold)
        .map(|e| CurveStart {
            kind: CurveKind::Fold,
            state: e.at.state.clone(),
            params: [e.at.lambda, gamma],
            period: 1,
            monitor: None,
        })
        .collect()
}

/// The relative distance of (ω, γ) from the harmonic-balance fold curve, sampled finely
/// between its cusp and ω = 1.6 (both of its branches).
fn distance_from_harmonic_balance(d: &Duffing, [w, g]: [f64; 2]) -> f64 {
    let wc = harmonic_balance_cusp(d)[0];
    let n = 20_000;
    (0..=n)
        .filter_map(|i| {
            let o = wc + (1.6 - wc) * i as f64 / n as f64;
            harmonic_balance_fold_curve(d, o).map(|gs| (o, gs))
        })
        .flat_map(|(o, gs)| gs.map(|h| ((o - w) / w).hypot((h - g) / g)))
        .fold(f64::INFINITY, f64::min)
}

fn nearest(mu: &[[f64; 2]], target: f64) -> f64 {
    mu.iter()
        .map(|z| (z[0] - target).hypot(z[1]))
        .fold(f64::INFINITY, f64::min)
}

/// The Duffing oscillator's fold curve in (ω, γ), continued from the jump-down fold at γ = 0.2,
/// turns at a cusp and comes back through the jump-up fold at γ = 0.2: every point has a
/// multiplier at +1 (1e-6) and lies within 0.5 % of harmonic balance's fold locus, and the cusp
/// is within 0.05 % (ω) and 0.5 % (γ) of harmonic balance's closed form.
#[test]
fn duffing_fold_curve_and_cusp_are_where_harmonic_balance_puts_them() {
    let d = DUFFING;
    let folds = duffing_folds(&d, 0.2);
    assert_eq!(folds.len(), 2);
    let opts = CurveOptions {
        bounds: [[0.6, 1.5], [0.05, 0.3]],
        ..CurveOptions::default()
    };
    let c = continue_curve(&d, &folds[0], &opts).expect("a curve");
    assert!(c.points.len() > 50, "{}", c.points.len());
    for p in &c.points {
        assert!(nearest(&p.floquet_multipliers, 1.0) < 1e-6, "{p:?}");
        let off = distance_from_harmonic_balance(&d, p.params);
        assert!(off < 5e-3, "{:?} is {off} from harmonic balance", p.params);
    }
    // through the other fold at γ = 0.2: a chord of the curve crosses γ = 0.2 at its ω
    let other = folds[1].params[0];
    let through = c.points.windows(2).any(|w| {
        let (a, b) = (w[0].params, w[1].params);
        if (a[1] - 0.2) * (b[1] - 0.2) > 0.0 {
            return false;
        }
        let t = (0.2 - a[1]) / (b[1] - a[1]);
        (a[0] + t * (b[0] - a[0]) - other).abs() < 1e-4
    });
    assert!(through, "no crossing of γ = 0.2 at ω = {other}");
    let cusps: Vec<_> = c
        .codim_two
        .iter()
        .filter(|p| p.kind == CodimTwoKind::Cusp)
        .collect();
    assert_eq!(cusps.len(), 1, "{:?}", c.codim_two);
    let [w, g] = cusps[0].at.params;
    let [hw, hg] = harmonic_balance_cusp(&d);
    assert!((w - hw).abs() < 5e-4 * hw, "cusp ω {w} vs {hw}");
    assert!((g - hg).abs() < 5e-3 * hg, "cusp γ {g} vs {hg}");
    // the cusp is where the hysteresis ends: two folds just above its γ, none just below
    assert_eq!(duffing_folds(&d, 1.02 * g).len(), 2);
    assert_eq!(duffing_folds(&d, 0.98 * g).len(), 0);
}

/// The gear's curves of `kind` over Ω × ζ_m = `omega` × `zeta` at the paper's defaults.
fn gear_curves(
    kind: CurveKind,
    (w0, w1): (f64, f64),
    (z0, z1): (f64, f64),
) -> hcrg::analysis::gear_curve::CurveResult {
    let spec = CurveSpec::new(
        kind,
        (SweepParam::Omega, w0, w1),
        (SweepParam::Zeta, z0, z1),
    );
    bifurcation_curves(
        &GearPairParams::paper(),
        &Controls::default(),
        &Window::default(),
        &spec,
    )
    .unwrap()
}

fn gear_fold_curve() -> hcrg::analysis::gear_curve::CurveResult {
    gear_curves(CurveKind::Fold, (0.85, 1.1), (0.04, 0.12))
}

/// The folds of `orbit_branches` over Ω 0.85–1.1 at ζ_m = `zeta`.
fn gear_folds(zeta: f64) -> Vec<(f64, Vec<[f64; 2]>)> {
    let base = Controls::default().with(Control::Zeta, zeta);
    let r = orbit_branches(
        &GearPairParams::paper(),
        &base,
        &Window::default(),
        &BranchSpec::new(SweepParam::Omega, 0.85, 1.1),
    )
    .unwrap();
    r.events
        .iter()
        .filter(|e| e.kind == EventKind::Fold)
        .map(|e| match &e.detail {
            hcrg::analysis::events::Detail::Multipliers(m) => (e.value, m.clone()),
            other => panic!("{other:?}"),
        })
        .collect()
}

/// At the Fig. 4 defaults the gear's fold curve in (Ω, ζ_m) is one curve: it starts and ends on
/// ζ_m = 0.04 exactly at the two turning points of `orbit_branches` (0.9027 and 1.0008, to
/// 1e-6), every point has a multiplier within 1e-6 of +1, and between them it turns at one cusp
/// (near ζ_m = 0.1006) with no other codimension-two point.
#[test]
fn the_gear_fold_curve_joins_both_turning_points_through_a_cusp() {
    let r = gear_fold_curve();
    assert_eq!(r.curves.len(), 1, "{:?}", r.curves);
    let c = &r.curves[0];
    let folds = gear_folds(0.04);
    assert_eq!(folds.len(), 2);
    let mut events = c.events.clone();
    events.sort_by(f64::total_cmp);
    assert!((events[0] - 0.9027).abs() < 2e-3 && (events[1] - 1.0008).abs() < 2e-3);
    let (first, last) = (&r.rows[0], r.rows.last().unwrap());
    for end in [first, last] {
        assert_eq!(end.params[1], 0.04);
        assert!(
            folds.iter().any(|f| (f.0 - end.params[0]).abs() < 1e-6),
            "{:?} vs {folds:?}",
            end.params
        );
    }
    for row in &r.rows {
        assert!(
            nearest(&row.floquet_multipliers, 1.0) < 1e-6,
            "{:?}: {:?}",
            row.params,
            row.floquet_multipliers
        );
        assert!((0.85..=1.1).contains(&row.params[0]) && (0.04..=0.12).contains(&row.params[1]));
    }
    assert_eq!(r.codim_two.len(), 1, "{:?}", r.codim_two);
    let cusp = &r.codim_two[0];
    assert_eq!(cusp.kind, CodimTwoKind::Cusp);
    assert!((cusp.params[1] - 0.1006).abs() < 1e-3, "{cusp:?}");
    assert!((cusp.params[0] - 1.0305).abs() < 1e-3, "{cusp:?}");
    let top = r.rows.iter().map(|p| p.params[1]).fold(0.0, f64::max);
    assert!((top - cusp.params[1]).abs() < 1e-4, "{top}");
}

/// Two methods, one answer: at the damping of points of the fold curve (one on each side of
/// the cusp, near ζ_m = 0.07) `orbit_branches` finds a fold at the curve's Ω, to 1e-4, with a
/// multiplier within 1e-2 of +1.
#[test]
fn curve_points_are_folds_of_the_branch_at_their_damping() {
    let r = gear_fold_curve();
    let near = |upper: bool| {
        r.rows
            .iter()
            .filter(|p| (p.params[0] > 1.0) == upper)
            .min_by(|a, b| {
                (a.params[1] - 0.07)
                    .abs()
                    .total_cmp(&(b.params[1] - 0.07).abs())
            })
            .unwrap()
    };
    for row in [near(false), near(true)] {
        let folds = gear_folds(row.params[1]);
        let hit = folds
            .iter()
            .find(|f| (f.0 - row.params[0]).abs() < 1e-4)
            .unwrap_or_else(|| panic!("{:?} vs {folds:?}", row.params));
        assert!(nearest(&hit.1, 1.0) < 1e-2, "{hit:?}");
    }
}

/// The cusp is where the hysteresis ends: just below its damping the branch has two folds,
/// just above it none.
#[test]
fn the_cusp_is_where_the_two_turning_points_merge() {
    let r = gear_fold_curve();
    let zeta = r.codim_two[0].params[1];
    assert_eq!(gear_folds(zeta - 2e-3).len(), 2);
    assert_eq!(gear_folds(zeta + 2e-3).len(), 0);
}

/// The period doubling of the period-1 branch near Ω = 1.5646, continued in (Ω, ζ_m): every
/// point has a multiplier within 1e-6 of −1, and it crosses ζ_m = 0.04 at the branch's doubling.
#[test]
fn the_period_doubling_curve_holds_a_multiplier_at_minus_one() {
    let r = gear_curves(CurveKind::PeriodDoubling, (1.5, 1.62), (0.02, 0.08));
    assert_eq!(r.curves.len(), 1, "{:?}", r.curves);
    assert!(r.rows.len() > 10);
    for row in &r.rows {
        assert_eq!(row.kind, CurveKind::PeriodDoubling);
        assert!(nearest(&row.floquet_multipliers, -1.0) < 1e-6, "{row:?}");
    }
    assert!((r.curves[0].events[0] - 1.5646).abs() < 1e-3);
}

/// A grazing curve holds its monitor at zero: at its points the orbit's least u is the backlash
/// b (tooth separation begins), to 1e-4 (the rows' u_min is the least grid sample, the monitor
/// the extreme refined between samples, which lies below it by the grid's curvature error).
#[test]
fn the_grazing_curve_touches_its_boundary() {
    let r = gear_curves(CurveKind::Grazing, (0.85, 1.1), (0.02, 0.12));
    assert!(!r.curves.is_empty());
    let b = Controls::default().b;
    for row in r.rows.iter().filter(|p| p.curve == 1) {
        assert!(row.u_min >= b && row.u_min - b < 1e-4, "{row:?}");
    }
}

/// Bad input is refused naming the input at fault.
#[test]
fn bad_input_names_the_field() {
    let run = |spec: CurveSpec| {
        bifurcation_curves(
            &GearPairParams::paper(),
            &Controls::default(),
            &Window::default(),
            &spec,
        )
    };
    let fold = |p: (SweepParam, f64, f64), q: (SweepParam, f64, f64)| {
        run(CurveSpec::new(CurveKind::Fold, p, q)).unwrap_err()
    };
    let field = |e: CurveError| match e {
        CurveError::Spec { field, .. } => field,
        other => panic!("{other}"),
    };
    let (om, ze) = (SweepParam::Omega, SweepParam::Zeta);
    assert_eq!(
        field(fold((om, 1.1, 0.85), (ze, 0.04, 0.12))),
        CurveField::To
    );
    assert_eq!(
        field(fold((om, 0.85, 1.1), (ze, 0.12, 0.04))),
        CurveField::To2
    );
    assert_eq!(
        field(fold((om, 0.85, 1.1), (om, 0.9, 1.0))),
        CurveField::Param2
    );
    assert_eq!(
        field(fold((om, 0.85, 1.1), (ze, 0.05, 0.12))),
        CurveField::From2
    );
    assert_eq!(
        field(fold((SweepParam::Rpm, 1e3, 2e3), (ze, 0.04, 0.12))),
        CurveField::Param
    );
    let e = run(CurveSpec::new(
        CurveKind::PeriodDoubling,
        (om, 0.85, 1.0),
        (ze, 0.04, 0.12),
    ))
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "kind: no period-doubling on the branch from Ω = 0.85 to 1 (at ζ_m = 0.04)"
    );
}

/// The Neimark–Sacker point of the period-1 branch near Ω = 1.0529 (the orbit the up sweep
/// leaves for a torus), continued in (Ω, ζ_m): every point has a complex pair of multipliers
/// within 1e-6 of the unit circle, the curve crosses ζ_m = 0.04 at the branch's own
/// Neimark–Sacker point, and at another damping the one-parameter branch finds its
/// Neimark–Sacker point where the curve says (two methods, one answer).
#[test]
fn the_neimark_sacker_curve_holds_a_complex_pair_on_the_unit_circle() {
    let (from, to) = (1.02, 1.08);
    let r = gear_curves(CurveKind::NeimarkSacker, (from, to), (0.03, 0.06));
    assert!(!r.curves.is_empty());
    let rows: Vec<_> = r.rows.iter().filter(|p| p.curve == 1).collect();
    assert!(rows.len() > 5, "{} points", rows.len());
    for row in &rows {
        assert_eq!(row.kind, CurveKind::NeimarkSacker);
        let on_circle = row
            .floquet_multipliers
            .iter()
            .filter(|z| z[1].abs() > 1e-6)
            .map(|z| (z[0].hypot(z[1]) - 1.0).abs())
            .fold(f64::INFINITY, f64::min);
        assert!(on_circle < 1e-6, "{row:?}");
    }
    assert!(
        (r.curves[0].events[0] - 1.0529).abs() < 1e-3,
        "{:?}",
        r.curves[0]
    );
    let row = rows
        .iter()
        .min_by(|a, b| {
            (a.params[1] - 0.05)
                .abs()
                .total_cmp(&(b.params[1] - 0.05).abs())
        })
        .unwrap();
    let base = Controls::default().with(Control::Zeta, row.params[1]);
    let branch = orbit_branches(
        &GearPairParams::paper(),
        &base,
        &Window::default(),
        &BranchSpec::new(SweepParam::Omega, from, to),
    )
    .unwrap();
    let ns: Vec<f64> = branch
        .events
        .iter()
        .filter(|e| e.kind == EventKind::NeimarkSacker)
        .map(|e| e.value)
        .collect();
    assert!(
        ns.iter().any(|v| (v - row.params[0]).abs() < 1e-4),
        "curve at ζ_m = {}: Ω = {}; branch's Neimark–Sacker points {ns:?}",
        row.params[1],
        row.params[0]
    );
}
