//! The page <-> worker protocol: round trips, bad input as errors, and sweep chunks that
//! reproduce the CLI's sweep exactly.

use hcrg::analysis::continuation::{solve_chunk, walk};
use hcrg::analysis::live::LiveSolver;
use hcrg::analysis::map::MapField;
use hcrg::analysis::sweep::{family, run_continuation, Direction, SweepParam, SweepSpec};
use hcrg::gear::GeometryField;
use hcrg::model::{Control, GearPairParams};
use hcrg::protocol::{
    serve, Controls, ErrorField, Motion, Request, Response, StiffnessKind, Window,
};
use hcrg::ui::controls;

fn solver() -> LiveSolver {
    LiveSolver::new(GearPairParams::paper())
}

/// The worker's answer to a `SweepChunk` request for `chunk` with no start.
fn served_chunk(
    s: &mut LiveSolver,
    chunk: hcrg::analysis::sweep::ChunkPlan,
    base: Controls,
    window: Window,
) -> hcrg::protocol::ChunkAnswer {
    let request = Request::SweepChunk {
        id: 9,
        chunk,
        base,
        window,
        start: None,
    };
    match serve(s, &request) {
        Response::SweepChunk { answer, .. } => answer,
        other => panic!("{other:?}"),
    }
}

#[test]
fn requests_round_trip_through_json() {
    let spec = SweepSpec {
        param: SweepParam::B,
        from: 0.2,
        to: 1.0,
        points: 30,
        directions: vec![Direction::Up, Direction::Down],
        reset: false,
    };
    let reqs = vec![
        Request::Live {
            id: 7,
            controls: Controls::default(),
            window: Window::default(),
            reset: true,
            start: None,
        },
        Request::SweepChunk {
            id: 8,
            chunk: spec.plan()[1].clone(),
            base: Controls::default(),
            window: Window::default(),
            start: None,
        },
        Request::SweepChunk {
            id: 9,
            chunk: spec.plan()[2].clone(),
            base: Controls::default(),
            window: Window::default(),
            start: Some(hcrg::protocol::Carry {
                state: [0.1, -0.2, 1.0 / 3.0, 1e-17, 0.0, 5.0],
                orbit: None,
            }),
        },
    ];
    for r in reqs {
        let text = serde_json::to_string(&r).unwrap();
        let back: Request = serde_json::from_str(&text).unwrap();
        assert_eq!(back, r);
    }
    assert!(serde_json::to_string(&reqs_kind())
        .unwrap()
        .contains("\"kind\":\"live\""));
}

fn reqs_kind() -> Request {
    Request::Live {
        id: 1,
        controls: Controls::default(),
        window: Window::default(),
        reset: false,
        start: None,
    }
}

#[test]
fn live_request_gives_all_chart_data() {
    let mut s = solver();
    let r = serve(
        &mut s,
        &Request::Live {
            id: 3,
            controls: Controls {
                omega: 1.6,
                ..Controls::default()
            },
            window: Window::default(),
            reset: false,
            start: None,
        },
    );
    let Response::Live(r) = r else {
        panic!("not live: {r:?}")
    };
    assert_eq!(r.id, 3);
    assert_eq!(r.summary.motion, Motion::Periodic(2));
    assert_eq!(r.waveform_u.len(), 20 * 256);
    assert_eq!(r.waveform_tau.len(), r.waveform_u.len());
    assert_eq!(r.poincare_u.len(), 100);
    assert!(r.spectrum_freq.len() == r.spectrum_amp.len() && r.spectrum_freq.len() > 100);
    assert!(*r.spectrum_freq.last().unwrap() <= 6.0 * 1.6 + 1e-9);
    // the waveform is the tail of the sampled window: its last sample is the last section point
    assert!((r.waveform_u.last().unwrap() - r.poincare_u.last().unwrap()).abs() < 1e-12);
    let json = serde_json::to_string(&Response::Live(r)).unwrap();
    let back: Response = serde_json::from_str(&json).unwrap();
    assert!(matches!(back, Response::Live(_)));
}

#[test]
fn bad_controls_come_back_as_errors_naming_the_field() {
    let mut s = solver();
    for (controls, field) in [
        (
            Controls {
                omega: f64::NAN,
                ..Controls::default()
            },
            Control::Omega,
        ),
        (
            Controls {
                b: -1.0,
                ..Controls::default()
            },
            Control::B,
        ),
        (
            Controls {
                bearing2: 99.0,
                ..Controls::default()
            },
            Control::Bearing2,
        ),
    ] {
        let r = serve(
            &mut s,
            &Request::Live {
                id: 1,
                controls,
                window: Window::default(),
                reset: false,
                start: None,
            },
        );
        match r {
            Response::Error {
                field: Some(f),
                message,
                ..
            } => {
                assert_eq!(f, ErrorField::Control(field));
                assert_eq!(hcrg::ui::input_id(&f), Some(controls::spec(field).id));
                assert!(message.contains("range"), "{message}");
            }
            other => panic!("{other:?}"),
        }
    }
}

/// Chunks served one by one (as the page's worker pool does, in any order) are the chunk
/// solve the page's walk takes (`continuation::solve_chunk` with no start), and walking the
/// chunk boundaries over them gives the CLI's continued sweep exactly.
#[test]
fn sweep_chunks_reproduce_the_cli_sweep() {
    use rayon::prelude::*;
    let spec = SweepSpec {
        param: SweepParam::Omega,
        from: 1.5,
        to: 2.1,
        points: 44,
        directions: vec![Direction::Up, Direction::Down],
        reset: false,
    };
    let window = Window {
        transient_periods: 150,
        sampled_periods: 40,
        ..Window::default()
    };
    let base = Controls::default();
    let params = GearPairParams::paper();
    let plans = spec.plan();
    let f = family(&params, base, spec.param, window.steps_per_period);
    let speculative: Vec<_> = plans
        .par_iter()
        .map(|p| solve_chunk(&f, p, &window, None).unwrap())
        .collect();
    let native: Vec<_> = speculative.iter().flat_map(|c| c.sweep_points()).collect();
    let continued = run_continuation(&params, &base, &window, &plans, |_| {}).unwrap();
    let mut walked = Vec::new();
    for d in &spec.directions {
        let mine: Vec<usize> = (0..plans.len())
            .filter(|&i| plans[i].direction == *d)
            .collect();
        let dir_plans: Vec<_> = mine.iter().map(|&i| &plans[i]).collect();
        let (points, _) = walk(
            &f,
            &dir_plans,
            &window,
            |k| Some(speculative[mine[k]].clone()),
            |_| {},
        )
        .unwrap();
        walked.extend(points.into_iter().map(|p| p.point));
    }
    assert_eq!(
        walked, continued,
        "the walk over served chunks is the continuation"
    );
    let mut s = solver();
    let mut served = Vec::new();
    for chunk in spec.plan().into_iter().rev() {
        let answer = served_chunk(&mut s, chunk.clone(), base, window);
        served.push((chunk, answer.columns));
    }
    served.reverse();
    let columns: Vec<_> = served.into_iter().flat_map(|(_, c)| c).collect();
    assert_eq!(columns.len(), native.len());
    for (c, n) in columns.iter().zip(&native) {
        assert_eq!(c.value, n.value);
        assert_eq!(c.motion, n.motion);
        assert_eq!(c.lle.to_bits(), n.lle.to_bits());
        let u: Vec<f64> = n.poincare.iter().map(|p| p[0]).collect();
        assert_eq!(c.poincare_u, u);
    }
    assert!(
        columns.iter().any(|c| c.motion == Motion::Chaotic)
            && columns.iter().any(|c| c.motion == Motion::Periodic(2))
    );
}

#[test]
fn bad_windows_are_errors_not_panics() {
    let mut s = solver();
    let spec = SweepSpec {
        param: SweepParam::Fe,
        from: 0.0,
        to: 1.0,
        points: 5,
        directions: vec![Direction::Up],
        reset: false,
    };
    for window in [
        Window {
            steps_per_period: 0,
            ..Window::default()
        },
        Window {
            sampled_periods: 0,
            ..Window::default()
        },
        Window {
            waveform_periods: 500,
            ..Window::default()
        },
    ] {
        let chunk = spec.plan()[0].clone();
        let r = serve(
            &mut s,
            &Request::SweepChunk {
                id: 2,
                chunk,
                base: Controls::default(),
                window,
                start: None,
            },
        );
        assert!(matches!(r, Response::Error { .. }), "{r:?}");
        let r = serve(
            &mut s,
            &Request::Live {
                id: 3,
                controls: Controls::default(),
                window,
                reset: false,
                start: None,
            },
        );
        assert!(matches!(r, Response::Error { .. }), "{r:?}");
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(40))]
    /// Any controls in range give a finite summary or an explicit "diverged" — never NaN.
    #[test]
    fn any_controls_in_range_give_finite_results(
        omega in 0.05f64..5.0, b in 0.0f64..20.0, zeta in 0.0f64..1.0,
        fe in 0.0f64..10.0, b1 in 0.0f64..20.0, b2 in 0.0f64..20.0,
    ) {
        let mut s = solver();
        let controls = Controls { omega, b, zeta, fe, bearing1: b1, bearing2: b2 };
        let window = Window { transient_periods: 30, sampled_periods: 12, steps_per_period: 64, waveform_periods: 4 };
        match serve(&mut s, &Request::Live { id: 1, controls, window, reset: true, start: None }) {
            Response::Live(r) => {
                if r.summary.motion == Motion::Diverged {
                    proptest::prop_assert!(r.spectrum_amp.is_empty());
                } else {
                    proptest::prop_assert!(r.summary.u_min.is_finite() && r.summary.u_max.is_finite());
                    proptest::prop_assert!(r.summary.lle.is_finite(), "lle {}", r.summary.lle);
                    proptest::prop_assert!(r.waveform_u.iter().chain(&r.spectrum_amp).all(|v| v.is_finite()));
                }
            }
            other => proptest::prop_assert!(false, "{other:?}"),
        }
    }
}

/// The page can switch the mesh stiffness to the geometry's TVMS and back to Table 2.
#[test]
fn stiffness_from_geometry_and_back() {
    use hcrg::gear::GearPairGeometry;
    use hcrg::protocol::StiffnessSource;
    let mut s = solver();
    let geometry = GearPairGeometry::table1();
    let r = serve(
        &mut s,
        &Request::SetStiffness {
            id: 4,
            source: StiffnessSource::Geometry {
                geometry: geometry.clone(),
            },
        },
    );
    let Response::Stiffness(st) = r else {
        panic!("{r:?}")
    };
    assert_eq!(st.source, StiffnessKind::Geometry);
    assert!((2.08..2.12).contains(&st.contact_ratio.unwrap()));
    assert_eq!((st.pairs_min, st.pairs_max), (Some(2), Some(3)));
    assert!((st.k0_n_per_m / 5.589e8 - 1.0).abs() < 0.1);
    assert_eq!(st.pinion_angle_deg.len(), st.total_n_per_m.len());
    assert_eq!(s.params.stiffness.k0_n_per_m, st.k0_n_per_m);
    // the dynamics now run on the geometric stiffness
    let live = serve(
        &mut s,
        &Request::Live {
            id: 5,
            controls: Controls {
                omega: 0.5,
                ..Controls::default()
            },
            window: Window::default(),
            reset: false,
            start: None,
        },
    );
    let Response::Live(l) = live else {
        panic!("{live:?}")
    };
    assert_eq!(l.summary.motion, Motion::Periodic(1));
    // bad geometry names its input
    let bad = GearPairGeometry {
        teeth: [6, 31],
        ..geometry
    };
    match serve(
        &mut s,
        &Request::SetStiffness {
            id: 6,
            source: StiffnessSource::Geometry { geometry: bad },
        },
    ) {
        Response::Error {
            field: Some(f),
            message,
            ..
        } => {
            assert_eq!(f, ErrorField::Geometry(GeometryField::Teeth(0)));
            assert_eq!(hcrg::ui::input_id(&f), Some("geo-z1"));
            assert!(message.contains("z1"), "{message}");
        }
        other => panic!("{other:?}"),
    }
    // back to Table 2
    let Response::Stiffness(t2) = serve(
        &mut s,
        &Request::SetStiffness {
            id: 7,
            source: StiffnessSource::Table2,
        },
    ) else {
        panic!()
    };
    assert_eq!(t2.k0_n_per_m, 5.589e8);
    assert_eq!(s.params, hcrg::model::GearPairParams::paper());
    let mean = t2.total_n_per_m.iter().sum::<f64>() / t2.total_n_per_m.len() as f64;
    assert!(
        (mean / 5.589e8 - 1.0).abs() < 1e-9,
        "Table 2 curve mean {mean}"
    );
}

#[test]
fn chunk_plan_covers_every_value_once_in_order() {
    use hcrg::analysis::sweep::{grid, CHUNK_LEN, FIRST_CHUNK_LEN, LEAD_IN};
    for points in [1, 3, 5, 6, 25, 26, 1400] {
        let spec = SweepSpec {
            param: SweepParam::Omega,
            from: 0.2,
            to: 3.0,
            points,
            directions: vec![Direction::Up, Direction::Down],
            reset: false,
        };
        let plans = spec.plan();
        for dir in [Direction::Up, Direction::Down] {
            let mine: Vec<_> = plans.iter().filter(|p| p.direction == dir).collect();
            let values: Vec<f64> = mine.iter().flat_map(|p| p.values.clone()).collect();
            let mut want = grid(0.2, 3.0, points);
            if dir == Direction::Down {
                want.reverse();
            }
            assert_eq!(values, want, "points {points}");
            assert!(mine[0].values.len() <= FIRST_CHUNK_LEN && mine[0].lead_in.is_empty());
            for (i, p) in mine.iter().enumerate().skip(1) {
                assert_eq!(p.index, i);
                assert!(p.values.len() <= CHUNK_LEN);
                assert_eq!(
                    p.lead_in.len(),
                    LEAD_IN.min(FIRST_CHUNK_LEN + (i - 1) * CHUNK_LEN)
                );
            }
        }
    }
}

/// Ω's lower bound (`model::OMEGA_MIN`) is where the fixed-step integration stops handling a
/// slow mesh: at the page's 64 steps per period the paper's point settles at the bound and
/// diverges a little below it (RK4's step 2π/(Ω N) leaves its stability interval); the bound
/// itself is what validation rejects beneath.
#[test]
fn omega_lower_bound_is_where_rk4_still_settles() {
    use hcrg::analysis::steady::{run, Record};
    use hcrg::model::{GearSystem, OMEGA_MIN, REST};
    let settles = |omega: f64| {
        let c = Controls {
            omega,
            ..Controls::default()
        };
        let sys = GearSystem::from_controls(&GearPairParams::paper(), &c, 64).unwrap();
        let nothing = Record {
            series: false,
            lyapunov: false,
        };
        !run(&sys, REST, 300, 20, nothing).diverged
    };
    assert!(settles(OMEGA_MIN));
    assert!(!settles(0.8 * OMEGA_MIN));
    let below = Controls {
        omega: 0.99 * OMEGA_MIN,
        ..Controls::default()
    };
    let r = serve(
        &mut solver(),
        &Request::Live {
            id: 3,
            controls: below,
            window: Window::default(),
            reset: true,
            start: None,
        },
    );
    match r {
        Response::Error { field, message, .. } => {
            assert_eq!(field, Some(ErrorField::Control(Control::Omega)));
            assert_eq!(
                message,
                format!(
                    "Ω = {} is outside the allowed range [0.05, 5]",
                    0.99 * OMEGA_MIN
                )
            );
        }
        other => panic!("{other:?}"),
    }
}

/// Enums cross the wire as their one label: a summary's motion and impact, a column's motion
/// and a stiffness result's kind serialise to the words the read-out and the CSV show.
#[test]
fn wire_enums_are_their_labels() {
    use hcrg::protocol::ImpactRegime;
    for m in [
        Motion::Periodic(1),
        Motion::Periodic(17),
        Motion::QuasiPeriodic,
        Motion::Chaotic,
        Motion::Diverged,
    ] {
        let json = serde_json::to_string(&m).unwrap();
        assert_eq!(json, format!("\"{}\"", m.label()));
        assert_eq!(serde_json::from_str::<Motion>(&json).unwrap(), m);
        assert_eq!(Motion::from_label(&m.label()), Some(m));
    }
    for bad in ["\"period-\"", "\"period-x\"", "\"periodic\"", "7"] {
        assert!(serde_json::from_str::<Motion>(bad).is_err(), "{bad}");
    }
    for k in [StiffnessKind::Table2, StiffnessKind::Geometry] {
        let json = serde_json::to_string(&k).unwrap();
        assert_eq!(json, format!("\"{}\"", k.label()));
    }
    let mut s = solver();
    let r = serve(
        &mut s,
        &Request::Live {
            id: 1,
            controls: Controls::default(),
            window: Window {
                transient_periods: 50,
                sampled_periods: 20,
                steps_per_period: 64,
                waveform_periods: 4,
            },
            reset: true,
            start: None,
        },
    );
    let Response::Live(l) = r else {
        panic!("{r:?}")
    };
    let v = serde_json::to_value(&l.summary).unwrap();
    assert_eq!(v["motion"], l.summary.motion.label());
    assert_eq!(v["impact"], l.summary.impact.label());
    assert!(ImpactRegime::ALL.iter().any(|i| v["impact"] == i.label()));
}

/// The error's field crosses the wire as an enum: `{"control":"omega"}`,
/// `{"geometry":{"teeth":0}}`, `{"map":"nx"}`, and comes back equal; the other
/// keys of an error are unchanged.
#[test]
fn error_fields_serialise_as_tagged_enums_and_round_trip() {
    for (field, json) in [
        (
            Some(ErrorField::Control(Control::Omega)),
            r#"{"kind":"error","id":3,"field":{"control":"omega"},"message":"m"}"#,
        ),
        (
            Some(ErrorField::Geometry(GeometryField::Teeth(0))),
            r#"{"kind":"error","id":3,"field":{"geometry":{"teeth":0}},"message":"m"}"#,
        ),
        (
            Some(ErrorField::Geometry(GeometryField::Module)),
            r#"{"kind":"error","id":3,"field":{"geometry":"module"},"message":"m"}"#,
        ),
        (
            Some(ErrorField::Map(MapField::Nx)),
            r#"{"kind":"error","id":3,"field":{"map":"nx"},"message":"m"}"#,
        ),
        (
            Some(ErrorField::Basin(
                hcrg::analysis::basins::BasinField::DuFrom,
            )),
            r#"{"kind":"error","id":3,"field":{"basin":"du_from"},"message":"m"}"#,
        ),
        (
            None,
            r#"{"kind":"error","id":3,"field":null,"message":"m"}"#,
        ),
    ] {
        let r = Response::Error {
            id: 3,
            field,
            message: "m".into(),
        };
        let text = serde_json::to_string(&r).unwrap();
        assert_eq!(text, json);
        let back: Response = serde_json::from_str(&text).unwrap();
        assert_eq!(back, r);
    }
}

/// Each error field names its page input: controls their rows, geometry inputs theirs (the
/// Apply button for the pair as a whole), map flags the form's inputs (none for `--shard`).
#[test]
fn input_id_maps_every_kind_of_field() {
    use hcrg::ui::input_id;
    for c in Control::ALL {
        assert_eq!(
            input_id(&ErrorField::Control(c)),
            Some(controls::spec(c).id)
        );
    }
    let geo = |g| input_id(&ErrorField::Geometry(g));
    assert_eq!(geo(GeometryField::Teeth(1)), Some("geo-z2"));
    assert_eq!(geo(GeometryField::ProfileShift(1)), Some("geo-x2"));
    assert_eq!(geo(GeometryField::RackTipRadius), Some("geo-rho"));
    assert_eq!(geo(GeometryField::Pair), Some("geo-apply"));
    assert_eq!(geo(GeometryField::YoungsModulus), Some("geo-e"));
    let map = |f| input_id(&ErrorField::Map(f));
    assert_eq!(map(MapField::XFrom), Some("map-x-from"));
    assert_eq!(map(MapField::Shard), None);
}

/// A chunk's branch data crosses the wire as the library's own `BranchPoint` (no mirror type):
/// the served answer survives a JSON round trip exactly, and each point is the chunk's
/// branch point as `continuation::solve_chunk` gives it, less its Poincaré samples, which
/// travel once, in the columns.
#[test]
fn chunk_answers_carry_the_librarys_branch_points() {
    use hcrg::protocol::ChunkAnswer;
    let spec = SweepSpec {
        param: SweepParam::Omega,
        from: 1.9,
        to: 2.0,
        points: 6,
        directions: vec![Direction::Up],
        reset: false,
    };
    let window = Window {
        transient_periods: 100,
        sampled_periods: 30,
        ..Window::default()
    };
    let (params, base) = (GearPairParams::paper(), Controls::default());
    let plan = spec.plan()[0].clone();
    let f = family(&params, base, spec.param, window.steps_per_period);
    let native = solve_chunk(&f, &plan, &window, None).unwrap();
    let answer = served_chunk(&mut solver(), plan, base, window);
    let back: ChunkAnswer = serde_json::from_str(&serde_json::to_string(&answer).unwrap()).unwrap();
    assert_eq!(back, answer);
    assert_eq!(answer.points.len(), native.points.len());
    assert!(native.points.iter().all(|n| !n.point.poincare.is_empty()));
    for ((p, n), c) in answer
        .points
        .iter()
        .zip(&native.points)
        .zip(&answer.columns)
    {
        assert!(p.point.poincare.is_empty());
        assert_eq!(c.poincare_u.len(), n.point.poincare.len());
        let mut n = n.clone();
        n.point.poincare.clear();
        assert_eq!(*p, n);
    }
}

/// `SetLoad` sets the pair's input power exactly as the CLI's `--power-kw` does (kW × 1000):
/// the mean mesh force F_m = P / (ω_1 R_1) halves at half the power, and the live answer is
/// bit for bit the one of a solver built with `input_power_w = 100e3`.
#[test]
fn set_load_sets_the_power_of_the_live_solve() {
    let window = Window {
        transient_periods: 40,
        sampled_periods: 16,
        steps_per_period: 128,
        waveform_periods: 4,
    };
    let live = |id| Request::Live {
        id,
        controls: Controls::default(),
        window,
        reset: true,
        start: None,
    };
    let summary = |r: Response| match r {
        Response::Live(l) => l,
        other => panic!("{other:?}"),
    };
    let mut s = solver();
    let at_200 = summary(serve(&mut s, &live(1)));
    assert!(
        (at_200.summary.mean_mesh_force_n - 3503.0).abs() < 1.0,
        "{}",
        at_200.summary.mean_mesh_force_n
    );
    match serve(
        &mut s,
        &Request::SetLoad {
            id: 2,
            power_kw: 100.0,
        },
    ) {
        Response::Load { id, power_kw } => assert_eq!((id, power_kw), (2, 100.0)),
        other => panic!("{other:?}"),
    }
    assert_eq!(s.params.input_power_w, 100e3);
    let at_100 = summary(serve(&mut s, &live(3)));
    let half = at_200.summary.mean_mesh_force_n / 2.0;
    assert!(
        (at_100.summary.mean_mesh_force_n - half).abs() <= 1e-9 * half,
        "{} vs {half}",
        at_100.summary.mean_mesh_force_n
    );
    // The same pair built directly (the CLI's `p.input_power_w = 100 * 1e3`): bit for bit.
    let direct = GearPairParams {
        input_power_w: 100.0 * 1e3,
        ..GearPairParams::paper()
    };
    let mut d = LiveSolver::new(direct);
    let direct = summary(serve(&mut d, &live(3)));
    // Compared as their JSON (a NaN field would make `==` false even bit for bit).
    let json = |r: &hcrg::protocol::LiveResult| serde_json::to_string(r).unwrap();
    assert_eq!(json(&at_100), json(&direct));
    assert_ne!(at_100.summary, at_200.summary);
}

/// A load change is like a control change: the live state continues (no restart from rest),
/// and a later `SetStiffness` keeps the power.
#[test]
fn set_load_continues_and_set_stiffness_keeps_the_power() {
    use hcrg::protocol::StiffnessSource;
    let window = Window {
        transient_periods: 10,
        sampled_periods: 8,
        steps_per_period: 64,
        waveform_periods: 4,
    };
    let live = |id, reset| Request::Live {
        id,
        controls: Controls {
            omega: 1.3,
            ..Controls::default()
        },
        window,
        reset,
        start: None,
    };
    // Served: 200 kW, then SetLoad 50 kW, then a continuing solve.
    let mut s = solver();
    serve(&mut s, &live(1, true));
    serve(
        &mut s,
        &Request::SetLoad {
            id: 2,
            power_kw: 50.0,
        },
    );
    let served = serve(&mut s, &live(3, false));
    // By hand: the same solver continuing with its power changed in place.
    let mut c = solver();
    serve(&mut c, &live(1, true));
    c.params.input_power_w = 50e3;
    let continued = serve(&mut c, &live(3, false));
    // And from rest at 50 kW (what a reset would give; a short transient tells them apart).
    let mut r = solver();
    r.params.input_power_w = 50e3;
    let rest = serve(&mut r, &live(3, true));
    let json = |r: &Response| serde_json::to_string(r).unwrap();
    assert_eq!(json(&served), json(&continued));
    assert_ne!(json(&served), json(&rest));
    // SetStiffness (a geometry, then Table 2) keeps the 50 kW.
    for source in [
        StiffnessSource::Geometry {
            geometry: hcrg::gear::GearPairGeometry::table1(),
        },
        StiffnessSource::Table2,
    ] {
        let r = serve(&mut s, &Request::SetStiffness { id: 4, source });
        assert!(matches!(r, Response::Stiffness(_)), "{r:?}");
        assert_eq!(s.params.input_power_w, 50e3);
    }
    assert_eq!(
        s.params,
        GearPairParams {
            input_power_w: 50e3,
            ..GearPairParams::paper()
        }
    );
}

/// A power outside `model::limits::POWER_KW` is refused, named as the kW box, and the pair
/// keeps its power.
#[test]
fn bad_loads_are_refused_and_named() {
    let mut s = solver();
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e9, 0.001] {
        match serve(
            &mut s,
            &Request::SetLoad {
                id: 5,
                power_kw: bad,
            },
        ) {
            Response::Error {
                id,
                field: Some(f),
                message,
            } => {
                assert_eq!(id, 5);
                assert_eq!(f, ErrorField::Power);
                assert_eq!(hcrg::ui::input_id(&f), Some(hcrg::ui::oppoint::POWER_INPUT));
                assert!(message.contains("kW"), "{message}");
            }
            other => panic!("{bad}: {other:?}"),
        }
        assert_eq!(s.params.input_power_w, 200e3);
    }
    // SetLoad and its answer cross the wire as tagged JSON.
    let r = Request::SetLoad {
        id: 6,
        power_kw: 100.0,
    };
    let text = serde_json::to_string(&r).unwrap();
    assert!(text.contains("\"kind\":\"set_load\""), "{text}");
    assert_eq!(serde_json::from_str::<Request>(&text).unwrap(), r);
}

/// Basin rows on the wire: the request and answer survive JSON, the answer is the library's
/// `solve_plane` for those rows bit for bit, a diverged start's missing u range comes back as
/// NaN, and a bad box is refused naming its field.
#[test]
fn basin_rows_on_the_wire_are_the_clis_rows() {
    use hcrg::analysis::basins::{self, BasinField, Plane, RowAttractor, Span};
    use hcrg::protocol::BasinLabel;
    let plane = Plane {
        u: Span {
            from: -2.0,
            to: 8.0,
            count: 4,
        },
        du: Span {
            from: -4.0,
            to: 4.0,
            count: 5,
        },
    };
    let base = Controls {
        omega: 0.95,
        ..Controls::default()
    };
    let request = Request::BasinRows {
        id: 9,
        plane,
        base,
        window: Window::default(),
        rows: vec![4, 1],
    };
    let text = serde_json::to_string(&request).unwrap();
    assert_eq!(serde_json::from_str::<Request>(&text).unwrap(), request);
    let mut s = solver();
    let r = serve(&mut s, &request);
    let back: Response = serde_json::from_str(&serde_json::to_string(&r).unwrap()).unwrap();
    assert_eq!(back, r);
    let Response::BasinRows { id, answer } = r else {
        panic!("{r:?}")
    };
    let lib = basins::solve_plane(
        &GearPairParams::paper(),
        &base,
        &Window::default(),
        &plane,
        &[4, 1],
        |_| {},
    )
    .unwrap();
    assert_eq!((id, answer.result()), (9, lib));
    // the same worker's next rows reuse its preparation and still equal the library's
    let again = serve(
        &mut s,
        &Request::BasinRows {
            id: 10,
            plane,
            base,
            window: Window::default(),
            rows: vec![0],
        },
    );
    let Response::BasinRows { answer, .. } = again else {
        panic!("{again:?}")
    };
    let lib0 = basins::solve_plane(
        &GearPairParams::paper(),
        &base,
        &Window::default(),
        &plane,
        &[0],
        |_| {},
    )
    .unwrap();
    assert_eq!(answer.result(), lib0);
    let diverged = RowAttractor {
        catalogue: None,
        motion: Motion::Diverged,
        u_min: f64::NAN,
        u_max: f64::NAN,
    };
    let wire = BasinLabel::of(&diverged);
    let json = serde_json::to_string(&wire).unwrap();
    let row = serde_json::from_str::<BasinLabel>(&json).unwrap().row();
    assert!(row.u_min.is_nan() && row.u_max.is_nan() && row.motion == Motion::Diverged);
    let bad = serve(
        &mut s,
        &Request::BasinRows {
            id: 11,
            plane: Plane {
                du: Span {
                    count: 0,
                    ..plane.du
                },
                ..plane
            },
            base,
            window: Window::default(),
            rows: vec![0],
        },
    );
    assert!(
        matches!(
            bad,
            Response::Error {
                id: 11,
                field: Some(ErrorField::Basin(BasinField::Ndu)),
                ..
            }
        ),
        "{bad:?}"
    );
}
