//! SIMD lanes against the scalar RK4 step on one core: lane-steps per second (one lane-step is
//! one RK4 step of one parameter point), state only and with the tangent vector. Target: the
//! default backend at least 2x the scalar step.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};

use hcrg::integrate::lanes::{Backend, LaneSet};
use hcrg::integrate::rk4;
use hcrg::model::{Controls, GearPairParams, GearSystem, REST};

// The points of the page's wasm timing (`lanes::timing`, `hcrg-bench-lanes`), so the native
// and wasm figures are over the same work.
use hcrg::integrate::lanes::timing::{points, POINTS, STEPS};

fn lanes(c: &mut Criterion) {
    let (systems, start) = points();
    let refs: Vec<&GearSystem> = systems.iter().collect();
    let mut g = c.benchmark_group("lanes");
    g.throughput(Throughput::Elements((POINTS * STEPS) as u64));
    g.bench_function("scalar_rk4_state", |b| {
        let mut x = start.clone();
        b.iter(|| {
            for (s, x) in systems.iter().zip(x.iter_mut()) {
                rk4::period(s, x, |_, _| {});
            }
            black_box(&x);
        })
    });
    g.bench_function("scalar_rk4_tangent", |b| {
        let (mut x, mut w) = (start.clone(), vec![[0.4; 6]; POINTS]);
        b.iter(|| {
            for ((s, x), w) in systems.iter().zip(x.iter_mut()).zip(w.iter_mut()) {
                rk4::period_with_tangent(s, x, w, |_, _| {});
                w.iter_mut().for_each(|v| *v *= 0.5);
            }
            black_box(&x);
        })
    });
    for backend in Backend::ALL.into_iter().filter(|b| b.available()) {
        let set = LaneSet::with_backend(&refs, backend).unwrap();
        g.bench_function(format!("{backend:?}_state"), |b| {
            let mut x = start.clone();
            b.iter(|| {
                set.period(&mut x, None).unwrap();
                black_box(&x);
            })
        });
        g.bench_function(format!("{backend:?}_tangent"), |b| {
            let (mut x, mut w) = (start.clone(), vec![[0.4; 6]; POINTS]);
            b.iter(|| {
                set.period_with_tangent(&mut x, &mut w, None).unwrap();
                w.iter_mut().flatten().for_each(|v| *v *= 0.5);
                black_box(&x);
            })
        });
    }
    g.finish();
}

/// A 20 x 4 Ω x b map at the default window (300 + 100 periods, 256 steps) on all cores:
/// scale by 250 for the 200 x 100 map.
fn map(c: &mut Criterion) {
    use hcrg::analysis::map::{solve, Axis, MapSpec, Shard};
    use hcrg::analysis::sweep::{Direction, SweepParam};
    use hcrg::analysis::Window;
    let spec = MapSpec {
        x: Axis {
            param: SweepParam::Omega,
            from: 0.2,
            to: 3.0,
            count: 20,
        },
        y: Axis {
            param: SweepParam::B,
            from: 0.5,
            to: 10.0,
            count: 4,
        },
        direction: Direction::Up,
    };
    let (params, base, window) = (
        GearPairParams::paper(),
        Controls::default(),
        Window::default(),
    );
    let mut g = c.benchmark_group("map");
    g.sample_size(10);
    g.throughput(Throughput::Elements(spec.pixels() as u64));
    g.bench_function("omega_b_20x4_default_window", |b| {
        b.iter(|| black_box(solve(&params, &base, &spec, &window, Shard::WHOLE, |_| {}).unwrap()))
    });
    g.finish();
}

/// The first steady window of a map pixel (300 transient + 100 sampled periods with the LLE)
/// for 16 points: scalar `steady::run` per point vs `map::steady_runs` on lanes, one core.
fn first_window(c: &mut Criterion) {
    use hcrg::analysis::map::steady_runs;
    use hcrg::analysis::steady::{run, Record};
    let (systems, _) = points();
    let refs: Vec<&GearSystem> = systems.iter().collect();
    let record = Record {
        series: false,
        lyapunov: true,
    };
    let mut g = c.benchmark_group("first_window");
    g.sample_size(10);
    g.throughput(Throughput::Elements(POINTS as u64));
    g.bench_function("scalar_16_points_300+100", |b| {
        b.iter(|| {
            for s in &systems {
                black_box(run(s, REST, 300, 100, record));
            }
        })
    });
    g.bench_function("lanes_16_points_300+100", |b| {
        b.iter(|| black_box(steady_runs(&refs, &[REST; POINTS], 300, 100, true).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, lanes, map, first_window);
criterion_main!(benches);
