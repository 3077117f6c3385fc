//! A design study: 41 addendum values h_a* ∈ [1.0, 1.3] on Table 1's pair at 13 337 rpm and
//! 200 kW, each a TVMS (360 samples, 8th order) and a steady state from rest over the default
//! window (300 + 100 periods of 256 steps) with the design quantities and the ISO K_v.
//!
//! A design map: pinion speed 1 000–30 000 rpm (100 values) × h_a* ∈ [1.0, 1.3] (40 rows) on
//! the same pair and load, each row the continuation in rpm from rest (`hcrg map --x rpm
//! --y addendum`), each geometry's TVMS computed once, the rows on all cores.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use hcrg::analysis::design::{
    design_study, linspace, Derived, DesignFamily, DesignPair, DesignStudyInput, SharedTvms, Speed,
};
use hcrg::analysis::engineering::IsoOptions;
use hcrg::analysis::map::{self, Axis, MapSpec};
use hcrg::analysis::sweep::{Direction, SweepParam};
use hcrg::analysis::Window;
use hcrg::gear::{GearPairGeometry, GeometryField};
use hcrg::model::{Controls, GearPairParams};

fn study(c: &mut Criterion) {
    let input = DesignStudyInput {
        geometry: GearPairGeometry::table1(),
        derived: Derived {
            hub_bore: true,
            center_distance: true,
        },
        field: GeometryField::Addendum,
        values: linspace(1.0, 1.3, 41),
        params: GearPairParams::paper(),
        controls: Controls::default(),
        pinion_rpm: 13_337.0,
        torque_nm: None,
        window: Window::default(),
        iso: IsoOptions::default(),
    };
    let mut g = c.benchmark_group("design");
    g.sample_size(10);
    g.bench_function("study_addendum_41_values_300+100_periods", |b| {
        b.iter(|| design_study(black_box(&input)))
    });
    g.finish();
}

fn design_map(c: &mut Criterion) {
    let pair = DesignPair {
        geometry: Some(GearPairGeometry::table1()),
        derived: Derived {
            hub_bore: true,
            center_distance: true,
        },
        geometry_stiffness: true,
        params: GearPairParams::paper(),
        controls: Controls::default(),
        speed: Speed::Rpm(13_337.0),
        torque_nm: None,
    };
    let spec = MapSpec {
        x: Axis {
            param: SweepParam::Rpm,
            from: 1_000.0,
            to: 30_000.0,
            count: 100,
        },
        y: Axis {
            param: SweepParam::Geometry(GeometryField::Addendum),
            from: 1.0,
            to: 1.3,
            count: 40,
        },
        direction: Direction::Up,
    };
    let window = Window::default();
    let rows: Vec<usize> = (0..spec.y.count).collect();
    let mut g = c.benchmark_group("design");
    g.sample_size(10);
    g.bench_function("map_rpm_100_x_addendum_40_300+100_periods", |b| {
        b.iter(|| {
            let tvms = SharedTvms::new();
            let row = |y: f64| {
                DesignFamily::over(
                    pair.with(spec.y.param, y),
                    spec.x.param,
                    window.steps_per_period,
                    &tvms,
                )
            };
            map::solve_rows_in(&row, black_box(&spec), &window, &rows, |_| {})
        })
    });
    g.finish();
}

criterion_group!(benches, study, design_map);
criterion_main!(benches);
