//! The basins panel's state machine (`ui::basins_panel`) on real answers of the worker's
//! handler (`protocol::serve`): the form's checks, coarse rows first, stale answers dropped,
//! cancel, the link, a click that starts the live panel there, the legend's shares, and the
//! page's CSV equal to what `hcrg basins` writes (the library's `solve_plane` and
//! `basins_csv::write`).

use hcrg::analysis::basins::{self, BasinField, Plane, Span};
use hcrg::analysis::live::LiveSolver;
use hcrg::analysis::map::Shard;
use hcrg::analysis::Window;
use hcrg::basins_csv::{self, BasinSettings};
use hcrg::model::units::PhysicalScales;
use hcrg::model::{Controls, GearPairParams};
use hcrg::protocol::{serve, ErrorField, Request, Response};
use hcrg::ui::basins_panel::{
    from_hash, tasks, BasinsPanel, Effect, Form, FractionsForm, Msg, COARSE_STRIDE,
};
use hcrg::ui::pool::Send;

fn at(omega: f64) -> Controls {
    Controls {
        omega,
        ..Controls::default()
    }
}

/// A small plane around both period-1 orbits and the saddle of the jump range.
fn small() -> Plane {
    Plane {
        u: Span {
            from: -2.0,
            to: 8.0,
            count: 7,
        },
        du: Span {
            from: -4.0,
            to: 4.0,
            count: 9,
        },
    }
}

fn run(p: &mut BasinsPanel, plane: Plane, omega: f64, now: f64) -> Vec<Effect> {
    p.update(
        Msg::Run {
            plane,
            base: at(omega),
            window: Window::default(),
            params: GearPairParams::paper(),
        },
        now,
    )
}

/// Serve a dealt request as a worker does.
fn answer(solver: &mut LiveSolver, s: &Send) -> Msg {
    match serve(solver, &s.request) {
        Response::BasinRows { id, answer } => Msg::Rows {
            id,
            held: Some(s.index),
            answer,
        },
        other => panic!("not rows: {other:?}"),
    }
}

/// Deal to two workers and answer until nothing is left; returns the sends in dealt order.
fn finish(p: &mut BasinsPanel, solver: &mut LiveSolver, mut now: f64) -> Vec<Send> {
    let mut all = Vec::new();
    loop {
        let sends = p.deal(&[0, 1]);
        if sends.is_empty() {
            return all;
        }
        for s in &sends {
            now += 10.0;
            let m = answer(solver, s);
            p.update(m, now);
        }
        all.extend(sends);
    }
}

fn form(u: [&str; 3], du: [&str; 3]) -> Form {
    Form {
        u_from: u[0].into(),
        u_to: u[1].into(),
        nu: u[2].into(),
        du_from: du[0].into(),
        du_to: du[1].into(),
        ndu: du[2].into(),
    }
}

#[test]
fn bad_form_input_names_its_field_and_never_starts_a_run() {
    let ok = ["-5", "15", "100"];
    let cases: [(Form, BasinField); 7] = [
        (form(["x", "15", "100"], ok), BasinField::UFrom),
        (form(["-5", "nan", "100"], ok), BasinField::UTo),
        (form(["-5", "15", "0"], ok), BasinField::Nu),
        (form(["-5", "15", "-3"], ok), BasinField::Nu),
        (form(["15", "-5", "100"], ok), BasinField::UFrom),
        (form(ok, ["-10", "10", "1.5"]), BasinField::Ndu),
        (
            form(["-5", "15", "4000"], ["-1e4", "10", "10"]),
            BasinField::DuFrom,
        ),
    ];
    for (f, field) in cases {
        let (got, message) = f.plane().expect_err("bad input");
        assert_eq!(got, field, "{f:?}: {message}");
        let mut p = BasinsPanel::default();
        let fx = p.update(Msg::FormError { field, message }, 0.0);
        assert!(fx.is_empty());
        let s = p.status(0.0);
        assert_eq!((s.state, s.invalid), ("idle", Some(field)));
        assert!(!s.message.is_empty());
        assert!(
            !s.message.contains("--"),
            "in the page's words: {}",
            s.message
        );
    }
    let too_many = form(["-5", "15", "4000"], ["-10", "10", "4000"]);
    assert_eq!(too_many.plane().unwrap_err().0, BasinField::Nu);
    assert_eq!(Form::default().plane().unwrap(), basins_default());
    // the decimal comma is read as a point
    let comma = form(["-5,5", "15", "10"], ["-1", "1", "3"]);
    assert_eq!(comma.plane().unwrap().u.from, -5.5);
    let base = Controls::default();
    let bad_samples = FractionsForm {
        samples: "0".into(),
        ..FractionsForm::default()
    };
    assert_eq!(
        bad_samples.spec(&Form::default(), &base).unwrap_err().0,
        BasinField::Samples
    );
    let reversed = FractionsForm {
        from: "0.96".into(),
        to: "0.88".into(),
        ..FractionsForm::default()
    };
    assert_eq!(
        reversed.spec(&Form::default(), &base).unwrap_err().0,
        BasinField::From
    );
    let spec = FractionsForm::default()
        .spec(&Form::default(), &base)
        .unwrap();
    assert_eq!(spec.seed, basins::DEFAULT_SEED);
}

fn basins_default() -> Plane {
    hcrg::ui::basins_panel::DEFAULT_PLANE
}

#[test]
fn coarse_rows_are_dealt_before_the_others_and_every_row_once() {
    for (nu, ndu) in [(100, 80), (7, 9), (300, 5), (1, 1)] {
        let t = tasks(nu, ndu);
        let order: Vec<usize> = t.iter().flatten().copied().collect();
        let mut sorted = order.clone();
        sorted.sort();
        assert_eq!(sorted, (0..ndu).collect::<Vec<_>>(), "{nu} x {ndu}");
        let coarse = ndu.div_ceil(COARSE_STRIDE);
        assert!(order[..coarse].iter().all(|r| r % COARSE_STRIDE == 0));
        assert!(t.iter().all(|g| !g.is_empty()));
    }
    let mut p = BasinsPanel::default();
    let fx = run(&mut p, basins_default(), 0.95, 0.0);
    assert!(fx.contains(&Effect::Deal) && fx.contains(&Effect::WriteHash));
    let first = p.deal(&[0, 1]);
    let rows = |s: &Send| match &s.request {
        Request::BasinRows { rows, .. } => rows.clone(),
        other => panic!("{other:?}"),
    };
    assert!(first.iter().all(|s| rows(s).iter().all(|r| r % 4 == 0)));
    assert_eq!(p.status(0.0).state, "running");
}

#[test]
fn the_page_labels_the_plane_as_the_cli_does_coarse_first() {
    let mut solver = LiveSolver::new(GearPairParams::paper());
    let mut p = BasinsPanel::default();
    run(&mut p, small(), 0.95, 0.0);
    // The coarse rows first: then every row shows (from its nearest row in).
    let coarse = p.deal(&[0]);
    let m = answer(&mut solver, &coarse[0]);
    p.update(m, 5.0);
    let run_ = p.run().unwrap();
    assert!(run_.coarse_complete() && !run_.is_complete());
    let (image, own) = run_.image();
    assert!(image.iter().all(|n| *n > 0), "{image:?}");
    assert_eq!(own, 3 * 7, "rows 0, 4 and 8 are their own");
    assert!(p.csv().is_none(), "no CSV before every row is in");
    finish(&mut p, &mut solver, 10.0);
    let s = p.status(100.0);
    assert_eq!((s.state, s.pixels, s.can_export), ("done", 63, true));
    let rows: Vec<usize> = (0..9).collect();
    let params = GearPairParams::paper();
    let (base, window) = (at(0.95), Window::default());
    let cli = basins::solve_plane(&params, &base, &window, &small(), &rows, |_| {}).unwrap();
    let settings = BasinSettings {
        params,
        base,
        plane: small(),
        window,
    };
    let text = basins_csv::write(&settings, Shard::WHOLE, &cli);
    assert_eq!(
        p.csv().unwrap(),
        text,
        "the page's CSV is the CLI's byte for byte"
    );
    // the legend: both orbits, shares summing to 1 that equal the file's, with their kicks
    let scales = PhysicalScales::of(&GearPairParams::paper());
    let legend = p.legend(&scales);
    assert_eq!(legend.len(), 2, "{legend:?}");
    let sum: f64 = legend.iter().map(|l| l.fraction).sum();
    assert!((sum - 1.0).abs() < 1e-12, "{sum}");
    for l in &legend {
        let line = text
            .lines()
            .find(|x| x.starts_with(&format!("# attractor {} =", l.number)))
            .unwrap();
        assert!(line.contains(&format!("fraction {}", l.fraction)), "{line}");
        assert!(
            l.text.contains("m/s") && l.text.contains("Δu₀′"),
            "{}",
            l.text
        );
    }
    assert!(legend[0].text.contains("where the rest start ends"));
    // the hover read-out names the attractor of a start
    let said = p.describe(3, 4).unwrap();
    let n = p.attractor_at(3, 4).unwrap();
    assert!(said.contains(&format!("attractor {n}")), "{said}");
    assert!(p.run().unwrap().saddle().is_some());
}

#[test]
fn stale_answers_are_dropped_and_cancel_stops_the_workers() {
    let mut solver = LiveSolver::new(GearPairParams::paper());
    let mut p = BasinsPanel::default();
    run(&mut p, small(), 0.95, 0.0);
    let old = p.deal(&[0, 1]);
    let stale = answer(&mut solver, &old[0]);
    // a new run replaces the first: its workers are stopped and its answers dropped
    let fx = run(&mut p, small(), 0.95, 1.0);
    assert!(fx.contains(&Effect::StopWorkers));
    assert!(p.update(stale.clone(), 2.0).is_empty());
    assert_eq!(p.status(2.0).pixels, 0);
    let sends = p.deal(&[0]);
    let fx = p.update(Msg::Cancel, 3.0);
    assert_eq!(fx, [Effect::StopWorkers]);
    let late = answer(&mut solver, &sends[0]);
    assert!(p.update(late, 4.0).is_empty(), "an answer after cancel");
    let s = p.status(4.0);
    assert_eq!((s.state, s.pixels, s.can_cancel), ("cancelled", 0, false));
    assert!(p.deal(&[0, 1]).is_empty());
    assert!(
        p.update(Msg::Cancel, 5.0).is_empty(),
        "nothing left to stop"
    );
}

#[test]
fn a_refused_request_stops_the_run_with_its_message_beside_the_field() {
    let mut solver = LiveSolver::new(GearPairParams::paper());
    let bad = Plane {
        u: Span {
            from: 3.0,
            to: 1.0,
            count: 4,
        },
        ..small()
    };
    let r = serve(
        &mut solver,
        &Request::BasinRows {
            id: 7,
            plane: bad,
            base: at(0.95),
            window: Window::default(),
            rows: vec![0],
        },
    );
    let Response::Error { id, field, message } = r else {
        panic!("{r:?}")
    };
    assert_eq!(
        (id, field.clone()),
        (7, Some(ErrorField::Basin(BasinField::UFrom)))
    );
    assert_eq!(
        hcrg::ui::input_id(&field.unwrap()),
        Some("basins-u-from"),
        "{message}"
    );
    let mut p = BasinsPanel::default();
    run(&mut p, small(), 0.95, 0.0);
    let s = p.deal(&[0]);
    let fx = p.update(
        Msg::Failed {
            id: s[0].id,
            field: Some(BasinField::UFrom),
            message: "--u-from: no".into(),
        },
        1.0,
    );
    assert_eq!(fx, [Effect::StopWorkers]);
    let st = p.status(1.0);
    assert_eq!(
        (st.state, st.invalid, st.message.as_str()),
        ("cancelled", Some(BasinField::UFrom), "u₀ from: no")
    );
}

#[test]
fn a_click_starts_the_live_panel_from_that_start_with_the_bearings_at_rest() {
    let mut p = BasinsPanel::default();
    run(&mut p, small(), 0.95, 0.0);
    let fx = p.update(Msg::Pick { col: 6, row: 0 }, 1.0);
    let Some(Effect::LiveStart { controls, state }) = fx.first() else {
        panic!("{fx:?}")
    };
    assert_eq!(*controls, at(0.95));
    assert_eq!(*state, basins::start_state(8.0, -4.0));
    assert_eq!([state[0], state[1], state[3], state[4]], [0.0; 4]);
    assert_eq!(p.picked(), Some((6, 0)));
    assert!(p.status(1.0).picked.contains("u₀ = 8.0000"));
    assert!(
        p.update(Msg::Pick { col: 7, row: 0 }, 2.0).is_empty(),
        "off the plane"
    );
}

#[test]
fn the_link_round_trips_the_plane_and_the_fractions() {
    let mut p = BasinsPanel::default();
    assert_eq!(p.hash(), "");
    run(&mut p, small(), 0.95, 0.0);
    let spec = FractionsForm::default()
        .spec(&Form::of(&small()), &at(0.95))
        .unwrap();
    let fx = p.update(
        Msg::Fractions {
            spec,
            base: at(0.95),
            window: Window::default(),
            params: GearPairParams::paper(),
        },
        1.0,
    );
    assert!(matches!(
        fx[0],
        Effect::PostFractions(Request::BasinFractions { .. })
    ));
    let h = p.hash();
    assert_eq!(h, "&au=-2,8,7&av=-4,4,9&af=0.88,0.96,17,200");
    let (link, notices) = from_hash(&format!("#omega=0.95{h}"));
    assert!(notices.is_empty(), "{notices:?}");
    assert_eq!(link.plane, Some(small()));
    assert_eq!(link.fractions, Some((spec.values, spec.samples)));
    let (page, notices) = hcrg::ui::url_state::from_hash(&format!("#omega=0.95{h}"));
    assert!(notices.is_empty(), "the page knows the keys: {notices:?}");
    assert_eq!(page.controls.omega, 0.95);
    for bad in [
        "#au=1,2",
        "#au=5,1,10&av=-1,1,3",
        "#af=0.9,0.8,3,10",
        "#av=a,b,c",
    ] {
        let (link, notices) = from_hash(bad);
        assert_eq!(link.plane, None, "{bad}");
        assert_eq!(link.fractions, None, "{bad}");
        assert_eq!(notices.len(), 1, "{bad}: {notices:?}");
    }
}

#[test]
fn the_fractions_come_from_the_library_and_stale_ones_are_dropped() {
    let mut solver = LiveSolver::new(GearPairParams::paper());
    let mut p = BasinsPanel::default();
    let form = FractionsForm {
        from: "0.9".into(),
        to: "0.95".into(),
        points: "3".into(),
        samples: "12".into(),
    };
    let base = Controls::default();
    let spec = form.spec(&Form::of(&small()), &base).unwrap();
    let go = |p: &mut BasinsPanel, now: f64| -> Request {
        let fx = p.update(
            Msg::Fractions {
                spec,
                base,
                window: Window::default(),
                params: GearPairParams::paper(),
            },
            now,
        );
        let posted = fx.iter().find_map(|e| match e {
            Effect::PostFractions(r) => Some(r.clone()),
            _ => None,
        });
        posted.unwrap_or_else(|| panic!("{fx:?}"))
    };
    let first = go(&mut p, 0.0);
    let second = go(&mut p, 1.0);
    assert!(matches!(&first, Request::BasinFractions { id: 1, .. }));
    let values = |r: &Request, solver: &mut LiveSolver| match serve(solver, r) {
        Response::BasinFractions { id, values } => Msg::FractionsAnswer { id, values },
        other => panic!("{other:?}"),
    };
    let old = values(&first, &mut solver);
    assert!(p.update(old, 2.0).is_empty(), "the first run was replaced");
    assert_eq!(p.status(2.0).fractions_state, "running");
    let m = values(&second, &mut solver);
    assert_eq!(p.update(m, 3.0), [Effect::RedrawFractions]);
    let shown = p.fractions().unwrap();
    let lib = basins::fractions(
        &GearPairParams::paper(),
        &base,
        &Window::default(),
        &spec,
        |_| {},
    )
    .unwrap();
    let ids = basins::match_across(&lib);
    let cli = basins_csv::write_fractions(
        &GearPairParams::paper(),
        &base,
        &Window::default(),
        &spec,
        &lib,
        &ids,
    );
    assert_eq!(shown.csv(), cli, "the fractions CSV is the CLI's");
    for l in shown.lines() {
        assert_eq!(l.points.len(), 3);
        assert!(l.points.iter().all(|(_, f)| (0.0..=1.0).contains(f)));
    }
    for k in 0..3 {
        let sum: f64 = shown.lines().iter().map(|l| l.points[k].1).sum();
        assert!((sum - 1.0).abs() < 1e-12, "{sum}");
    }
    assert_eq!(p.status(3.0).fractions_state, "done");
}

#[test]
fn the_page_has_every_element_the_panel_writes() {
    let html = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/index.html")).unwrap();
    let basins = html
        .find("id=\"basins-section\"")
        .expect("the basins section");
    let branch = html
        .find("id=\"branch-section\"")
        .expect("the branch section");
    assert!(branch < basins, "the basins follow the orbit continuation");
    let ids = hcrg::ui::basins_panel::FIELDS.map(|(_, id)| id);
    let more = [
        "basins-run",
        "basins-cancel",
        "basins",
        "basins-status",
        "basins-msg",
        "basins-legend",
        "basins-hover",
        "basins-picked",
        "basins-csv",
        "basins-png",
        "basins-fr-run",
        "basins-fractions",
        "basins-fr-status",
        "basins-fr-legend",
        "basins-fr-csv",
    ];
    for id in ids.iter().chain(&more) {
        assert_eq!(
            html.matches(&format!("id=\"{id}\"")).count(),
            1,
            "index.html has #{id} once"
        );
    }
    for (field, _) in hcrg::ui::basins_panel::FIELDS {
        assert!(ids.contains(&hcrg::ui::basins_panel::field_input(field)));
    }
}

proptest::proptest! {
    /// Any hash, however garbled: the panel's link parser never panics, and what it accepts is
    /// a plane and a fractions range the library takes.
    #[test]
    fn any_link_gives_a_valid_run_or_a_notice(
        u in "[-0-9.,e a]{0,16}",
        v in "[-0-9.,e a]{0,16}",
        f in "[-0-9.,e a]{0,20}",
    ) {
        let (link, notices) = from_hash(&format!("#au={u}&av={v}&af={f}"));
        if let Some(p) = link.plane {
            proptest::prop_assert!(p.validate().is_ok());
        }
        if let Some((values, samples)) = link.fractions {
            proptest::prop_assert!(values.from < values.to && values.count >= 1 && samples >= 1);
        }
        proptest::prop_assert!(link.plane.is_some() || !notices.is_empty());
    }
}
