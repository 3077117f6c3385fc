//! Speed of basins of attraction (`hcrg basins`): 100 × 100 and 400 × 400 planes at Ω = 0.95
//! (two coexisting period-1 orbits: the catalogue from 26 seeds, the saddle, both orbits'
//! kicks, then every start by recurrence on lanes), and the basin fractions of 2000 seeded
//! starts at 71 values of Ω in [0.88, 1.02], on all cores (rayon).

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};

use hcrg::analysis::basins::{fractions, solve_plane, FractionSpec, Plane, Span};
use hcrg::analysis::sweep::SweepParam;
use hcrg::analysis::Window;
use hcrg::model::{Controls, GearPairParams};

/// `hcrg basins`' default box at `n` × `n` starts.
fn plane(n: usize) -> Plane {
    Plane {
        u: Span {
            from: -5.0,
            to: 15.0,
            count: n,
        },
        du: Span {
            from: -10.0,
            to: 10.0,
            count: n,
        },
    }
}

fn basins(c: &mut Criterion) {
    let params = GearPairParams::paper();
    let window = Window::default();
    let mut g = c.benchmark_group("basins");
    g.sample_size(10).measurement_time(Duration::from_secs(30));
    g.bench_function("plane_100x100_omega_0.95", |b| {
        let base = Controls {
            omega: 0.95,
            ..Controls::default()
        };
        let rows: Vec<usize> = (0..100).collect();
        b.iter(|| {
            let r =
                solve_plane(&params, &base, &window, &plane(100), &rows, |_| {}).expect("a plane");
            black_box(r.starts.len())
        })
    });
    g.bench_function("plane_400x400_omega_0.95", |b| {
        let base = Controls {
            omega: 0.95,
            ..Controls::default()
        };
        let rows: Vec<usize> = (0..400).collect();
        b.iter(|| {
            let r =
                solve_plane(&params, &base, &window, &plane(400), &rows, |_| {}).expect("a plane");
            black_box(r.starts.len())
        })
    });
    g.bench_function("fractions_71_values_2000_samples_omega_0.88_1.02", |b| {
        let spec = FractionSpec {
            param: SweepParam::Omega,
            values: Span {
                from: 0.88,
                to: 1.02,
                count: 71,
            },
            plane: plane(1),
            samples: 2000,
            seed: 1,
        };
        b.iter(|| {
            let v = fractions(&params, &Controls::default(), &window, &spec, |_| {})
                .expect("fractions");
            black_box(v.len())
        })
    });
    g.finish();
}

criterion_group!(benches, basins);
criterion_main!(benches);
