//! Regime maps: pixels equal the point analysis and the sweep at the same settings, shards
//! merge into exactly the unsharded file, every refusal, every validation error names its
//! flag.

use hcrg::analysis::continuation::{solve_value, Carry};
use hcrg::analysis::engineering::IsoOptions;
use hcrg::analysis::impact::ImpactRegime;
use hcrg::analysis::map::{self, Axis, MapError, MapSpec, Pixel, Shard, MAX_PIXELS};
use hcrg::analysis::sweep::{plan_chunks, run_continuation, Direction, SweepParam};
use hcrg::analysis::Window;
use hcrg::gear::GearPairGeometry;
use hcrg::map_csv::{self, MapPair, MapSettings, MergeError};
use hcrg::model::{Controls, GearPairParams, GearSystem, REST};

#[path = "support/small_map.rs"]
mod small_map;
use small_map::spec;

fn short_window() -> Window {
    Window {
        transient_periods: 40,
        sampled_periods: 12,
        steps_per_period: 64,
        waveform_periods: 0,
    }
}

fn settings(direction: Direction) -> MapSettings {
    MapSettings {
        params: GearPairParams::paper(),
        base: Controls::default(),
        spec: spec(direction),
        window: short_window(),
        pair: MapPair::over_controls(Some(GearPairGeometry::table1())),
        iso: IsoOptions::default(),
    }
}

fn solve(s: &MapSettings, shard: Shard) -> Vec<Vec<Pixel>> {
    map::solve(&s.params, &s.base, &s.spec, &s.window, shard, |_| {}).unwrap()
}

fn bits(p: &Pixel) -> [u64; 6] {
    [p.x, p.y, p.lle, p.u_min, p.u_max, p.dynamic_factor].map(f64::to_bits)
}

#[test]
fn each_pixel_is_the_branch_true_continuation_along_its_row_and_matches_the_sweep() {
    let s = settings(Direction::Up);
    let rows = solve(&s, Shard::WHOLE);
    assert_eq!(rows.len(), 4);
    let ys = s.spec.y.values();
    let xs = s.spec.x.values();
    for (r, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), 6);
        // the sweeps' per-value solve, continued by hand from rest
        let mut carry = Carry::REST;
        for (j, p) in row.iter().enumerate() {
            let c = Controls {
                omega: xs[j],
                b: ys[r],
                ..Controls::default()
            };
            let sys = GearSystem::from_controls(&s.params, &c, 64).unwrap();
            let bp = solve_value(&sys, xs[j], Direction::Up, &s.window, &carry);
            carry = bp.exit.clone();
            assert_eq!((p.x, p.y), (xs[j], ys[r]));
            assert_eq!(p.motion, bp.point.motion, "row {r} pixel {j}");
            assert_eq!(p.lle.to_bits(), bp.point.lle.to_bits());
            assert_eq!(p.u_min.to_bits(), bp.u_range[0].to_bits());
            assert_eq!(p.u_max.to_bits(), bp.u_range[1].to_bits());
            // K_v: the sweep's per-value solve observes it (scalar), the map on its lanes
            assert_eq!(
                p.dynamic_factor.to_bits(),
                bp.point.dynamic_factor.to_bits(),
                "K_v of row {r} pixel {j}"
            );
            assert!(
                p.dynamic_factor >= 1.0 || p.motion == hcrg::analysis::classify::Motion::Diverged,
                "K_v = max F_d / F_m is at least 1 unless diverged: {}",
                p.dynamic_factor
            );
            assert_eq!(
                p.impact,
                ImpactRegime::from_range(bp.u_range[0], sys.constants.backlash)
            );
            // a confirmed orbit's u range is its own: integrating one more period from its
            // point stays inside it (the section u lies in [u_min, u_max])
            if let Some(o) = &bp.orbit {
                assert!(p.u_min <= o.state[2] && o.state[2] <= p.u_max);
            }
        }
        // the sweep over the same row: `hcrg bifurcation --direction up` (all chunks, walked)
        let plans = plan_chunks(SweepParam::Omega, 0.6, 2.1, 6, &[Direction::Up], false);
        let base = SweepParam::B.apply(&Controls::default(), ys[r]);
        let sweep = run_continuation(&s.params, &base, &s.window, &plans, |_| {}).unwrap();
        assert_eq!(sweep.len(), row.len());
        for (p, q) in row.iter().zip(&sweep) {
            assert_eq!(p.x.to_bits(), q.value.to_bits());
            assert_eq!(p.motion, q.motion);
            assert_eq!(p.lle.to_bits(), q.lle.to_bits());
            assert_eq!(p.dynamic_factor.to_bits(), q.dynamic_factor.to_bits());
        }
    }
    // integrated pixels (not a confirmed orbit) have K_v too, so the lane path observed it
    assert!(rows.iter().flatten().all(|p| p.dynamic_factor.is_finite()));
    // the map is not trivially uniform: the backlash changes the contact regime
    assert!(rows.iter().flatten().any(|p| p.impact != rows[0][0].impact));
}

#[test]
fn a_downward_map_starts_each_row_from_rest_at_the_largest_x() {
    let s = settings(Direction::Down);
    let rows = solve(&s, Shard::new(2, 4).unwrap());
    assert_eq!(rows.len(), 1);
    let row = &rows[0];
    let last = row.last().unwrap();
    let c = Controls {
        omega: 2.1,
        b: s.spec.y.values()[1],
        ..Controls::default()
    };
    let sys = GearSystem::from_controls(&s.params, &c, 64).unwrap();
    let a = solve_value(&sys, 2.1, Direction::Down, &s.window, &Carry::REST);
    assert_eq!(last.motion, a.point.motion);
    assert_eq!(last.lle.to_bits(), a.point.lle.to_bits());
    assert!(row.windows(2).all(|w| w[0].x < w[1].x));
}

#[test]
fn pixels_do_not_depend_on_the_number_of_threads() {
    let s = settings(Direction::Up);
    let all: Vec<usize> = (0..4).collect();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| map::solve_rows(&s.params, &s.base, &s.spec, &s.window, &all, |_| {}).unwrap());
    let many = solve(&s, Shard::WHOLE);
    for (a, b) in one.iter().flatten().zip(many.iter().flatten()) {
        assert_eq!(bits(a), bits(b));
        assert_eq!(a.motion, b.motion);
    }
}

/// The unsharded CSV and the three shard files of the 6 x 4 map.
fn files() -> (String, Vec<String>) {
    let s = settings(Direction::Up);
    let whole = map_csv::write(&s, Shard::WHOLE, &solve(&s, Shard::WHOLE));
    let shards = (1..=3)
        .map(|i| {
            let shard = Shard::new(i, 3).unwrap();
            map_csv::write(&s, shard, &solve(&s, shard))
        })
        .collect();
    (whole, shards)
}

fn named(shards: &[String]) -> Vec<(String, &str)> {
    shards
        .iter()
        .enumerate()
        .map(|(i, t)| (format!("part-{}.csv", i + 1), t.as_str()))
        .collect()
}

fn merge(files: &[(String, &str)]) -> Result<String, MergeError> {
    let refs: Vec<(&str, &str)> = files.iter().map(|(n, t)| (n.as_str(), *t)).collect();
    map_csv::merge(&refs)
}

#[test]
fn merged_shards_equal_the_unsharded_map_byte_for_byte() {
    let (whole, shards) = files();
    let lines: Vec<&str> = whole.lines().collect();
    let header = lines.iter().position(|l| *l == map_csv::HEADER).unwrap();
    assert!(lines[..header].iter().all(|l| l.starts_with('#')));
    assert_eq!(lines.len() - header - 1, 24, "one line per pixel");
    assert!(shards[0].contains("# shard: 1/3\n") && !whole.contains("# shard"));
    // rows in (y, x) order
    let yx: Vec<(f64, f64)> = lines[header + 1..]
        .iter()
        .map(|l| {
            let f: Vec<f64> = l.split(',').take(2).map(|v| v.parse().unwrap()).collect();
            (f[1], f[0])
        })
        .collect();
    assert!(yx.windows(2).all(|w| w[0] < w[1]));
    // motions labelled as `hcrg classify` labels them
    assert!(lines[header + 1..].iter().all(|l| {
        let m = l.split(',').nth(2).unwrap();
        m.starts_with("period-") || ["quasi-periodic", "chaotic", "diverged"].contains(&m)
    }));
    let mut files = named(&shards);
    assert_eq!(merge(&files).unwrap(), whole);
    files.reverse();
    assert_eq!(
        merge(&files).unwrap(),
        whole,
        "order of the files is irrelevant"
    );
}

fn refusal(files: &[(String, &str)]) -> MergeError {
    let e = merge(files).unwrap_err();
    let text = e.to_string();
    assert!(!text.contains('\n') && !text.is_empty(), "one line: {text}");
    e
}

#[test]
fn merge_refuses_missing_duplicated_foreign_and_different_shards() {
    let (whole, shards) = files();
    let files = named(&shards);
    assert!(matches!(
        refusal(&files[..2]),
        MergeError::Missing { shard } if shard == "3/3"
    ));
    let dup = vec![files[0].clone(), files[1].clone(), files[1].clone()];
    assert!(matches!(refusal(&dup), MergeError::Duplicate { shard, .. } if shard == "2/3"));
    let foreign = vec![files[0].clone(), ("notes.txt".into(), "hello,world\n")];
    assert!(matches!(
        refusal(&foreign),
        MergeError::Foreign { file, .. } if file == "notes.txt"
    ));
    let unsharded = vec![files[0].clone(), ("map.csv".into(), whole.as_str())];
    assert!(matches!(refusal(&unsharded), MergeError::Foreign { .. }));
    // a shard of another map: a longer transient
    let mut other = settings(Direction::Up);
    other.window.transient_periods += 1;
    let shard3 = Shard::new(3, 3).unwrap();
    let different = map_csv::write(&other, shard3, &solve(&other, shard3));
    let mixed = vec![
        files[0].clone(),
        files[1].clone(),
        ("x.csv".into(), different.as_str()),
    ];
    assert!(matches!(refusal(&mixed), MergeError::SettingsDiffer { file, .. } if file == "x.csv"));
    // a shard of a 2-way split
    let s = settings(Direction::Up);
    let half = Shard::new(2, 2).unwrap();
    let halves = map_csv::write(&s, half, &solve(&s, half));
    let counts = vec![files[0].clone(), ("h.csv".into(), halves.as_str())];
    assert!(matches!(
        refusal(&counts),
        MergeError::ShardCountsDiffer { .. }
    ));
    // a truncated shard
    let cut = &shards[1][..shards[1].trim_end().rfind('\n').unwrap() + 1];
    let truncated = vec![files[0].clone(), ("p2.csv".into(), cut), files[2].clone()];
    assert!(matches!(refusal(&truncated), MergeError::Incomplete { .. }));
    assert_eq!(map_csv::merge(&[]).unwrap_err(), MergeError::NoFiles);
}

fn flag(e: MapError) -> &'static str {
    assert!(e.to_string().starts_with(e.field.flag()));
    e.field.flag()
}

#[test]
fn bad_maps_and_shards_are_refused_naming_the_flag() {
    let base = Controls::default();
    let ok = spec(Direction::Up);
    assert_eq!(ok.validate(&base), Ok(()));
    let with = |f: &dyn Fn(&mut MapSpec)| {
        let mut s = ok;
        f(&mut s);
        flag(s.validate(&base).unwrap_err())
    };
    assert_eq!(with(&|s| s.x.count = 0), "--nx");
    assert_eq!(with(&|s| s.y.count = 0), "--ny");
    assert_eq!(with(&|s| s.y.param = SweepParam::Omega), "--y");
    assert_eq!(
        with(&|s| {
            s.x.count = 2001;
            s.y.count = MAX_PIXELS / 2000;
        }),
        "--nx"
    );
    assert_eq!(with(&|s| s.x.from = 0.0), "--x-from");
    assert_eq!(with(&|s| s.x.to = 6.0), "--x-to");
    assert_eq!(with(&|s| s.y.to = 25.0), "--y-to");
    assert_eq!(with(&|s| s.y.from = f64::NAN), "--y-from");
    assert_eq!(with(&|s| s.x.from = 3.0), "--x-from");
    for bad in ["0/3", "4/3", "1/0", "abc", "2"] {
        assert_eq!(flag(Shard::parse(bad).unwrap_err()), "--shard", "{bad}");
    }
    let s = Shard::parse("2/3").unwrap();
    assert_eq!(s.rows(8).collect::<Vec<_>>(), [1, 4, 7]);
    assert_eq!(Shard::of_row(7, 3), 2);
}

/// Five paper systems at 64 steps a period: periodic, impacting, chaotic-range and
/// diverging points (lane l integrates the l-th).
fn five_lane_systems() -> Vec<GearSystem> {
    let params = GearPairParams::paper();
    [(0.7, 0.5), (1.0, 4.0), (1.55, 0.0), (2.4, 2.0), (3.1, 8.0)]
        .iter()
        .map(|&(omega, b)| {
            let c = Controls {
                omega,
                b,
                ..Controls::default()
            };
            GearSystem::from_controls(&params, &c, 64).unwrap()
        })
        .collect()
}

#[test]
fn steady_runs_on_lanes_equal_the_scalar_steady_runs_bit_for_bit() {
    use hcrg::analysis::steady::{run, Record};
    let systems = five_lane_systems();
    let refs: Vec<&GearSystem> = systems.iter().collect();
    // lane 3 starts beyond the divergence bound: it must come back diverged, as scalar
    let mut starts = vec![REST; 5];
    starts[3][2] = 2e6;
    starts[1] = [0.3, -0.2, 5.0, 0.0, 0.1, -0.4];
    for lyapunov in [true, false] {
        for (transient, sampled) in [(30, 10), (0, 6), (5, 0)] {
            let lanes = map::steady_runs(&refs, &starts, transient, sampled, lyapunov).unwrap();
            for l in 0..5 {
                let record = Record {
                    series: false,
                    lyapunov,
                };
                let s = run(&systems[l], starts[l], transient, sampled, record);
                let a = &lanes[l];
                let what = format!("lane {l}, {transient}+{sampled}, lle {lyapunov}");
                assert_eq!(a.diverged, s.diverged, "{what}");
                assert_eq!(
                    a.final_state.map(f64::to_bits),
                    s.final_state.map(f64::to_bits)
                );
                assert_eq!(a.poincare, s.poincare, "{what}");
                assert_eq!(a.u_min.to_bits(), s.u_min.to_bits(), "{what}");
                assert_eq!(a.u_max.to_bits(), s.u_max.to_bits(), "{what}");
                assert_eq!(
                    a.exponent.log_growth.to_bits(),
                    s.exponent.log_growth.to_bits(),
                    "{what}"
                );
                assert_eq!(a.exponent.periods, s.exponent.periods);
                assert_eq!(a.lle().to_bits(), s.lle().to_bits());
            }
            assert!(lanes[3].diverged || transient + sampled == 0);
        }
    }
}

#[test]
fn mesh_force_peaks_observed_on_lanes_equal_the_scalar_run_s() {
    use hcrg::analysis::engineering::MeshForcePeaks;
    use hcrg::analysis::steady::{run_observed, Integrator, Record};
    let systems = five_lane_systems();
    let refs: Vec<&GearSystem> = systems.iter().collect();
    let mut starts = vec![REST; 5];
    starts[1] = [0.3, -0.2, 5.0, 0.0, 0.1, -0.4];
    // lane 3 diverges within the sampled window, lane 4 in the transient
    starts[3] = [0.0, 0.0, 0.0, 0.0, 0.0, 3e5];
    starts[4][2] = 2e6;
    for (transient, sampled) in [(30, 10), (0, 6), (5, 0)] {
        let mut lanes: Vec<MeshForcePeaks> =
            systems.iter().map(MeshForcePeaks::of_system).collect();
        let runs = map::steady_runs_observed(&refs, &starts, transient, sampled, true, &mut lanes)
            .unwrap();
        let n = 64 * sampled;
        for l in 0..5 {
            let mut scalar = MeshForcePeaks::of_system(&systems[l]);
            let record = Record {
                series: false,
                lyapunov: true,
            };
            let s = run_observed(
                &systems[l],
                starts[l],
                transient,
                sampled,
                record,
                Integrator::Rk4,
                &mut scalar,
            )
            .unwrap();
            let what = format!("lane {l}, {transient}+{sampled}");
            assert_eq!(runs[l].diverged, s.diverged, "{what}");
            assert_eq!(lanes[l].samples(), scalar.samples(), "{what}");
            let (a, b) = (lanes[l].finish(n), scalar.finish(n));
            assert_eq!(a.state, b.state, "{what}");
            assert_eq!(
                a.dynamic_factor.to_bits(),
                b.dynamic_factor.to_bits(),
                "{what}"
            );
            assert_eq!(
                a.mesh_force_min_ratio.to_bits(),
                b.mesh_force_min_ratio.to_bits(),
                "{what}"
            );
        }
        if sampled > 0 {
            // the settled lanes saw every step of the window and have a real K_v
            assert_eq!(lanes[0].samples(), n);
            assert!(lanes[0].finish(n).dynamic_factor > 1.0);
        }
    }
}

#[test]
fn rows_solved_together_on_lanes_equal_each_row_solved_alone() {
    // 8 rows over b (several integrate at the same column, so their first windows share
    // lanes) against each row alone (a group of one integrates on the scalar path)
    let s = settings(Direction::Up);
    let spec = MapSpec {
        y: Axis {
            count: 8,
            ..s.spec.y
        },
        x: Axis {
            from: 1.2,
            to: 2.4,
            count: 5,
            ..s.spec.x
        },
        ..s.spec
    };
    let ys = spec.y.values();
    let together = map::solve_row_group(&s.params, &s.base, &spec, &ys, &s.window).unwrap();
    for (y, row) in ys.iter().zip(&together) {
        let alone = map::solve_row(&s.params, &s.base, &spec, *y, &s.window).unwrap();
        assert_eq!(row.len(), alone.len());
        for (a, b) in row.iter().zip(&alone) {
            assert_eq!(bits(a), bits(b));
            assert_eq!((a.motion, a.impact), (b.motion, b.impact));
        }
    }
    // not all periodic: some pixels were integrated, not only continued by Newton
    assert!(together
        .iter()
        .flatten()
        .any(|p| !matches!(p.motion, hcrg::analysis::classify::Motion::Periodic(_))));
}
