//! Speed of two-parameter curves (`hcrg curve`): the gear's fold curve in (Ω, ζ_m) over
//! [0.85, 1.1] × [0.04, 0.12] from the Fig. 4 defaults, the branch run included, through its
//! cusp back to ζ_m = 0.04, rows (orbit extremes) included, on one core.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};

use hcrg::analysis::curve::CurveKind;
use hcrg::analysis::gear_curve::{bifurcation_curves, CurveSpec};
use hcrg::analysis::sweep::SweepParam;
use hcrg::analysis::Window;
use hcrg::model::{Controls, GearPairParams};

fn fold_curve() -> usize {
    let spec = CurveSpec::new(
        CurveKind::Fold,
        (SweepParam::Omega, 0.85, 1.1),
        (SweepParam::Zeta, 0.04, 0.12),
    );
    let r = bifurcation_curves(
        &GearPairParams::paper(),
        &Controls::default(),
        &Window::default(),
        &spec,
    )
    .expect("a fold curve");
    r.rows.len()
}

fn curves(c: &mut Criterion) {
    let mut g = c.benchmark_group("curve");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    g.bench_function("fold_omega_zeta_0.85_1.1_x_0.04_0.12_through_cusp", |b| {
        b.iter(|| black_box(fold_curve()))
    });
    g.finish();
}

criterion_group!(benches, curves);
criterion_main!(benches);
