//! The map panel solved both ways, coloured by coexistence and with the curves toggle
//! (`ui::map_panel`, `ui::map_panel::curves`, `ui::map_link`), driven natively with real row
//! solves through `protocol::serve`: the page's both-ways map is the CLI's, its link carries
//! `md=both`, `mc=coexistence` and `mcv=1`, and the toggle asks the workers for the curves.

use hcrg::analysis::curve::CurveKind;
use hcrg::analysis::engineering::IsoOptions;
use hcrg::analysis::live::LiveSolver;
use hcrg::analysis::map::{self, coexists, Axis, KindCurves, MapField, MapSpec, Shard, Ways};
use hcrg::analysis::sweep::{Direction, SweepParam};
use hcrg::analysis::Window;
use hcrg::gear::GearPairGeometry;
use hcrg::map_csv::{self, MapPair, MapSettings};
use hcrg::model::units::Units;
use hcrg::model::{Controls, GearPairParams};
use hcrg::protocol::{serve, MapGrid, Request, Response};
use hcrg::ui::map_link::{self, MapLink};
use hcrg::ui::map_panel::curves::{CurvesState, CURVES_TASK};
use hcrg::ui::map_panel::{
    pair_rgb, rgba, Colour, Effect, Form, MapPanel, Msg, Phase, Scales, Send, COEXISTENCE_RGB,
};

fn short() -> Window {
    map_link::window(20, 16)
}

/// Ω over the jump region × ζ_m, 6 × 4 pixels.
fn spec() -> MapSpec {
    MapSpec {
        x: Axis {
            param: SweepParam::Omega,
            from: 0.88,
            to: 1.02,
            count: 6,
        },
        y: Axis {
            param: SweepParam::Zeta,
            from: 0.04,
            to: 0.1,
            count: 4,
        },
        direction: Direction::Up,
    }
}

fn run_both(panel: &mut MapPanel) -> Vec<Effect> {
    panel.update(
        Msg::Run {
            spec: spec(),
            ways: Ways::Both,
            base: Controls::default(),
            window: short(),
        },
        0.0,
    )
}

/// Serve one send on a fresh worker and turn the answer into the panel's message.
fn answer(send: &Send) -> Msg {
    let mut live = LiveSolver::new(GearPairParams::paper());
    match serve(&mut live, &send.request) {
        Response::MapRows { id, rows } => Msg::Rows {
            id,
            held: Some(send.index),
            rows: rows
                .into_iter()
                .map(|(r, px)| (r, px.iter().map(|p| p.pixel()).collect()))
                .collect(),
        },
        other => panic!("unexpected answer {other:?}"),
    }
}

/// Deal to `workers` idle workers and answer every map request until none is left; the
/// curves requests dealt on the way are returned unanswered.
fn drive(panel: &mut MapPanel, workers: usize) -> Vec<Send> {
    let idle: Vec<usize> = (0..workers).collect();
    let mut curves = Vec::new();
    loop {
        let sends = panel.deal(&idle);
        if sends.is_empty() {
            return curves;
        }
        for s in sends {
            if matches!(s.request, Request::MapCurves { .. }) {
                curves.push(s);
            } else {
                let msg = answer(&s);
                panel.update(msg, 1.0);
            }
        }
    }
}

/// A both-ways map on the page deals every row group once up and once down through
/// `Request::MapRows` (the grid's direction saying which), and its rows, its CSV and its
/// coexistence pixels are the CLI's: `map::solve_rows_both`, `map_csv::write_both`.
#[test]
fn a_both_ways_map_deals_each_row_up_and_down_and_equals_the_cli() {
    let mut panel = MapPanel::default();
    run_both(&mut panel);
    let sends = panel.deal(&[0, 1, 2, 3, 4, 5]);
    let dirs: Vec<Direction> = sends
        .iter()
        .map(|s| match &s.request {
            Request::MapRows { grid, .. } => grid.direction,
            other => panic!("{other:?}"),
        })
        .collect();
    assert!(dirs.contains(&Direction::Up) && dirs.contains(&Direction::Down));
    for s in &sends {
        let msg = answer(s);
        panel.update(msg, 1.0);
    }
    drive(&mut panel, 3);
    assert_eq!(panel.phase(), Phase::Done);
    let run = panel.run().unwrap();
    assert_eq!(run.ways, Ways::Both);
    assert_eq!(panel.status(2.0).pixels, 2 * 24);
    let rows: Vec<usize> = (0..4).collect();
    let (params, base) = (GearPairParams::paper(), Controls::default());
    let [up, down] =
        map::solve_rows_both(&params, &base, &spec(), &short(), &rows, |_| {}).unwrap();
    assert_eq!(run.complete_rows_of(0).unwrap(), up);
    assert_eq!(run.complete_rows_of(1).unwrap(), down);
    let settings = MapSettings {
        params: params.clone(),
        base,
        spec: spec(),
        window: short(),
        pair: MapPair::over_controls(Some(GearPairGeometry::table1())),
        iso: IsoOptions::default(),
    };
    let csv = map_csv::write_both(
        &settings,
        Shard::WHOLE,
        [&up, &down],
        Units::Dimensionless,
        "",
        &hcrg::analysis::design::SharedTvms::new(),
    );
    assert_eq!(
        panel
            .csv(&params, &GearPairGeometry::table1(), &IsoOptions::default())
            .unwrap(),
        csv
    );

    // The coexistence colouring: the image's colour of every pixel is the pair's.
    let (bytes, drawn) = rgba(run, Colour::Coexistence);
    assert_eq!(drawn, 24);
    let scales = Scales::of(up.iter().flatten());
    let mut coexisting = 0;
    for (r, (u_row, d_row)) in up.iter().zip(&down).enumerate() {
        for (c, (u, d)) in u_row.iter().zip(d_row).enumerate() {
            let at = ((3 - r) * 6 + c) * 4;
            let want = pair_rgb(u, Some(d), Colour::Coexistence, &scales);
            assert_eq!(bytes[at..at + 3], want, "({c}, {r})");
            if coexists(u, d) {
                assert_eq!(want, COEXISTENCE_RGB);
                coexisting += 1;
            }
        }
    }
    assert!(
        coexisting > 0,
        "the jump region holds two attractors somewhere"
    );
    let hover = panel.describe(2, 0).unwrap();
    assert!(hover.contains("down:"), "{hover}");
}

/// The link of a both-ways map coloured by coexistence with the curves on writes `md=both`,
/// `mc=coexistence` and `mcv=1` and reads them back; a bad `mcv` or `md` is a notice.
#[test]
fn the_link_carries_both_ways_coexistence_and_the_curves_toggle() {
    let base = Controls::default();
    let link = MapLink {
        spec: spec(),
        ways: Ways::Both,
        curves: true,
        window: short(),
        colour: Colour::Coexistence,
    };
    let hash = map_link::to_hash(&link);
    for key in ["&md=both", "&mc=coexistence", "&mcv=1"] {
        assert!(hash.contains(key), "{key} in {hash}");
    }
    assert_eq!(map_link::parse(&hash, &base), (Some(link), vec![]));
    let off = MapLink {
        curves: false,
        ways: Ways::Up,
        ..link
    };
    let h = map_link::to_hash(&off);
    assert!(!h.contains("mcv") && !h.contains("md="), "{h}");
    let (l, n) = map_link::parse(&(h.clone() + "&mcv=yes"), &base);
    assert!(!l.unwrap().curves);
    assert!(n[0].contains("mcv"), "{n:?}");
    let (l, n) = map_link::parse(&(h + "&md=sideways"), &base);
    assert_eq!(l, None);
    assert!(n[0].contains("up, down or both"), "{n:?}");
}

/// The form's `both` is a both-ways map whose spec is the up one; it shows a both-ways map
/// back as `both`.
#[test]
fn the_form_reads_and_shows_both_ways() {
    let base = Controls::default();
    let f = Form::of_ways(&spec(), Ways::Both);
    assert_eq!(f.dir, "both");
    assert_eq!(f.ways(), Ok(Ways::Both));
    assert_eq!(f.spec(&base), Ok(spec()));
    let bad = Form {
        dir: "left".into(),
        ..f
    };
    assert_eq!(bad.ways().unwrap_err().0, "map-dir");
}

/// The coexistence colouring of a one-way map says what to change (and draws motion).
#[test]
fn coexistence_on_a_one_way_map_says_to_solve_both_ways() {
    let mut panel = MapPanel::default();
    panel.update(Msg::Colour(Colour::Coexistence), 0.0);
    panel.update(
        Msg::Run {
            spec: spec(),
            ways: Ways::Up,
            base: Controls::default(),
            window: short(),
        },
        0.0,
    );
    let msg = panel.status(1.0).panel.message;
    assert!(msg.contains("both ways"), "{msg}");
    let mut both = MapPanel::default();
    both.update(Msg::Colour(Colour::Coexistence), 0.0);
    run_both(&mut both);
    assert_eq!(both.status(1.0).panel.message, "");
}

/// With the toggle on, the panel asks the map's workers for the curves of every kind of the
/// map's box once (`Request::MapCurves`, after the rows, to workers the rows leave idle),
/// takes the answers into the overlay it draws, asks again after a crash, drops answers once
/// the toggle is off, and the link has `mcv=1` while it is on.
#[test]
fn the_curves_toggle_asks_the_workers_for_every_kind_and_draws_the_answers() {
    let mut panel = MapPanel::default();
    run_both(&mut panel);
    assert!(
        drive(&mut panel, 2).is_empty(),
        "no curves while the toggle is off"
    );
    let fx = panel.update(Msg::Curves(true), 5.0);
    assert!(fx.contains(&Effect::Deal) && fx.contains(&Effect::WriteHash));
    assert!(panel.curves_on());
    let sends = panel.deal(&[0, 1, 2, 3]);
    assert_eq!(sends.len(), CurveKind::ALL.len());
    let kinds: Vec<CurveKind> = sends
        .iter()
        .map(|s| match &s.request {
            Request::MapCurves {
                grid,
                curve,
                base,
                window,
                ..
            } => {
                let want = MapGrid::of(&spec());
                assert_eq!((grid.x, grid.y), (want.x, want.y));
                assert_eq!((*base, *window), (Controls::default(), short()));
                *curve
            }
            other => panic!("{other:?}"),
        })
        .collect();
    assert_eq!(kinds, CurveKind::ALL);
    assert!(panel.deal(&[0, 1]).is_empty(), "each kind is asked once");
    assert!(panel
        .curves_status()
        .contains(&format!("0 of {}", CurveKind::ALL.len())));

    // A crash of the worker holding the grazing request asks for it again.
    let grazing = &sends[3];
    assert_eq!(
        CurvesState::task_kind(grazing.index),
        Some(CurveKind::Grazing)
    );
    assert!(grazing.index >= CURVES_TASK);
    panel.update(
        Msg::Crashed {
            requeue: Some(grazing.index),
            message: "test".into(),
        },
        6.0,
    );
    assert_eq!(
        panel.phase(),
        Phase::Done,
        "a curves crash does not stop the map"
    );
    let again = panel.deal(&[3]);
    assert_eq!(again.len(), 1);
    assert!(matches!(
        again[0].request,
        Request::MapCurves {
            curve: CurveKind::Grazing,
            ..
        }
    ));

    let fx = panel.update(
        Msg::CurvesAnswer {
            id: sends[0].id,
            curves: KindCurves::None("no fold here".into()),
        },
        7.0,
    );
    assert!(fx.contains(&Effect::Redraw));
    let o = panel.overlay().expect("an overlay once an answer is in");
    assert_eq!(o.notes, vec!["no fold curve: no fold here".to_string()]);
    for (s, why) in [
        (&sends[1], "none"),
        (&sends[2], "none here"),
        (&again[0], "none either"),
    ] {
        panel.update(
            Msg::CurvesAnswer {
                id: s.id,
                curves: KindCurves::Failed {
                    field: Some(MapField::YFrom),
                    message: why.into(),
                },
            },
            8.0,
        );
    }
    let status = panel.curves_status();
    assert!(status.starts_with("curves: 0 curves"), "{status}");
    assert_eq!(panel.overlay().unwrap().notes.len(), CurveKind::ALL.len());

    // Off: the overlay goes and late answers are dropped.
    panel.update(Msg::Curves(false), 9.0);
    assert_eq!(panel.overlay(), None);
    let fx = panel.update(
        Msg::CurvesAnswer {
            id: sends[0].id,
            curves: KindCurves::None("late".into()),
        },
        10.0,
    );
    assert!(!fx.contains(&Effect::Redraw));
    // On again with a map: asked afresh.
    panel.update(Msg::Curves(true), 11.0);
    assert_eq!(panel.deal(&[0, 1, 2]).len(), 3);
}

/// A map run with the toggle on (as a link with `mcv=1` starts one) asks for its curves after
/// its rows, and a zoom asks for the new box's.
#[test]
fn a_map_run_with_the_toggle_on_asks_for_its_curves_and_a_zoom_for_the_new_box() {
    let mut panel = MapPanel::default();
    panel.set_curves(true);
    run_both(&mut panel);
    let curves = drive(&mut panel, 2);
    assert_eq!(curves.len(), CurveKind::ALL.len());
    panel.update(
        Msg::Zoom {
            x: (0.9, 1.0),
            y: (0.04, 0.06),
        },
        3.0,
    );
    let curves = drive(&mut panel, 2);
    assert_eq!(curves.len(), CurveKind::ALL.len());
    let Request::MapCurves { grid, .. } = &curves[0].request else {
        panic!()
    };
    assert_eq!((grid.x.from, grid.x.to), (0.9, 1.0));
    assert_eq!(panel.ways(), Ways::Both);
}

/// The page's selects offer what the panel reads: `#map-dir` every way by its name with its
/// label (“both ways”), `#map-colour` every colouring by its name, and the curves toggle and
/// its status line are there.
#[test]
fn index_html_offers_every_way_every_colouring_and_the_curves_toggle() {
    let html = std::fs::read_to_string("index.html").unwrap();
    for w in Ways::ALL {
        let option = format!(r#"<option value="{}">{}</option>"#, w.name(), w.label());
        assert!(html.contains(&option), "{option}");
    }
    for c in Colour::ALL {
        assert!(
            html.contains(&format!(r#"<option value="{}">"#, c.name())),
            "{c:?}"
        );
    }
    for id in ["map-curves", "map-curves-status"] {
        assert!(html.contains(&format!(r#"id="{id}""#)), "#{id}");
    }
}

/// `Request::MapCurves` and its answer cross the wire as themselves (JSON round trip, the
/// kind by name), and a worker answers with the library's `curves_over` for the request's
/// box: at the Fig. 4 values the fold curves through both turning points. Curves ids stay
/// exact as JS numbers.
#[test]
fn map_curves_requests_round_trip_and_are_served_by_curves_over() {
    let box_ = MapSpec {
        y: Axis {
            to: 0.08,
            ..spec().y
        },
        ..spec()
    };
    let request = Request::MapCurves {
        id: hcrg::ui::map_panel::curves::CURVES_ID | 7 << 8,
        grid: MapGrid::of(&box_),
        base: Controls::default(),
        window: Window::default(),
        curve: CurveKind::Fold,
    };
    let json = serde_json::to_string(&request).unwrap();
    assert!(
        json.contains(r#""kind":"map_curves""#) && json.contains(r#""curve":"fold""#),
        "{json}"
    );
    assert_eq!(serde_json::from_str::<Request>(&json).unwrap(), request);
    let Request::MapCurves { id, .. } = request else {
        unreachable!()
    };
    assert!(id < 1 << 53);
    let mut live = LiveSolver::new(GearPairParams::paper());
    let answer = serve(&mut live, &request);
    let Response::MapCurves { id: back, curves } = &answer else {
        panic!("{answer:?}")
    };
    assert_eq!(*back, id);
    let want = map::curves_over(
        &GearPairParams::paper(),
        &Controls::default(),
        &Window::default(),
        &box_,
        CurveKind::Fold,
    );
    assert_eq!(curves, &want);
    let KindCurves::Found(r) = curves else {
        panic!("{curves:?}")
    };
    let mut events: Vec<f64> = r.curves.iter().flat_map(|c| c.events.clone()).collect();
    events.sort_by(f64::total_cmp);
    assert_eq!(events.len(), 2, "{events:?}");
    let json = serde_json::to_string(&answer).unwrap();
    assert_eq!(serde_json::from_str::<Response>(&json).unwrap(), answer);
}
