//! The regime-map panel's state machine (`ui::map_panel`) and its URL keys (`ui::map_link`),
//! driven natively with real solves through `protocol::serve`.

use hcrg::analysis::engineering::IsoOptions;
use hcrg::analysis::live::LiveSolver;
use hcrg::analysis::map::{self, Axis, MapField, MapSpec, Shard, Ways};
use hcrg::analysis::sweep::{Direction, SweepParam};
use hcrg::analysis::Window;
use hcrg::gear::GearPairGeometry;
use hcrg::map_csv::{self, MapPair, MapSettings};
use hcrg::model::{Controls, GearPairParams};
use hcrg::protocol::{serve, MapGrid, Request, Response};
use hcrg::ui::map_link::{self, MapLink};
use hcrg::ui::map_panel::{
    coarse_spec, field_input, presets, Colour, Effect, Form, MapPanel, Msg, Phase, Send,
    COARSE_STRIDE, GEN_SHIFT,
};
use hcrg::ui::url_state::Link;

/// A short window: small maps solve in well under a second.
fn short() -> Window {
    map_link::window(20, 16)
}

fn spec(nx: usize, ny: usize) -> MapSpec {
    MapSpec {
        x: Axis {
            param: SweepParam::Omega,
            from: 0.5,
            to: 2.5,
            count: nx,
        },
        y: Axis {
            param: SweepParam::B,
            from: 0.5,
            to: 4.0,
            count: ny,
        },
        direction: Direction::Up,
    }
}

fn run_msg(s: MapSpec) -> Msg {
    Msg::Run {
        spec: s,
        ways: Ways::of(s.direction),
        base: Controls::default(),
        window: short(),
    }
}

/// Serve one send on a fresh worker (the map needs no worker state) and turn the answer
/// into the panel's message.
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
        Response::Error { id, field, message } => Msg::Failed {
            id,
            held: true,
            field,
            message,
        },
        other => panic!("unexpected answer {other:?}"),
    }
}

/// Drive the panel to the end with `workers` workers, answering each round's requests in a
/// shuffled order (a fixed permutation per round).
fn drive(panel: &mut MapPanel, workers: usize, seed: u64) -> usize {
    let idle: Vec<usize> = (0..workers).collect();
    let mut rounds = 0;
    let mut state = seed;
    loop {
        let mut sends = panel.deal(&idle);
        if sends.is_empty() {
            break;
        }
        // xorshift shuffle
        for i in (1..sends.len()).rev() {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            sends.swap(i, (state % (i as u64 + 1)) as usize);
        }
        for s in &sends {
            let msg = answer(s);
            panel.update(msg, 10.0 * rounds as f64);
        }
        rounds += 1;
    }
    rounds
}

fn bits(rows: &[Vec<map::Pixel>]) -> Vec<[u64; 4]> {
    rows.iter()
        .flatten()
        .map(|p| {
            [
                p.x.to_bits(),
                p.y.to_bits(),
                p.lle.to_bits(),
                p.u_min.to_bits() ^ p.u_max.to_bits().rotate_left(1),
            ]
        })
        .collect()
}

#[test]
fn a_small_map_on_one_and_three_workers_in_any_order_equals_map_solve_and_the_cli_csv() {
    let s = spec(9, 8);
    let params = GearPairParams::paper();
    let base = Controls::default();
    let reference = map::solve(&params, &base, &s, &short(), Shard::WHOLE, |_| {}).unwrap();
    let settings = MapSettings {
        params: params.clone(),
        base,
        spec: s,
        window: short(),
        pair: MapPair::over_controls(Some(GearPairGeometry::table1())),
        iso: IsoOptions::default(),
    };
    let cli_csv = map_csv::write(&settings, Shard::WHOLE, &reference);
    for (workers, seed) in [(1, 1), (3, 7), (3, 12345)] {
        let mut panel = MapPanel::default();
        panel.update(run_msg(s), 0.0);
        assert_eq!(panel.phase(), Phase::Running);
        drive(&mut panel, workers, seed);
        assert_eq!(panel.phase(), Phase::Done, "{workers} workers");
        let run = panel.run().unwrap();
        let rows = run.complete_rows().unwrap();
        assert_eq!(rows, reference);
        assert_eq!(bits(&rows), bits(&reference));
        assert_eq!(
            panel
                .csv(&params, &GearPairGeometry::table1(), &IsoOptions::default())
                .unwrap(),
            cli_csv
        );
        let st = panel.status(1000.0);
        assert_eq!(st.panel.state, "done");
        assert_eq!(st.pixels, 72);
        assert_eq!(st.percent, 100.0);
        assert!(!st.panel.can_cancel);
    }
}

#[test]
fn the_coarse_map_is_dealt_first_drawn_as_blocks_and_replaced_by_the_full_map() {
    let s = spec(9, 8);
    let c = coarse_spec(&s).expect("72 pixels get a coarse pass");
    assert_eq!((c.x.count, c.y.count), (3, 2));
    let xs = s.x.values();
    assert_eq!(c.x.values(), vec![xs[0], xs[4], xs[8]]);
    assert!(
        coarse_spec(&spec(7, 8)).is_none(),
        "56 pixels: no coarse pass"
    );

    let mut panel = MapPanel::default();
    panel.update(run_msg(s), 0.0);
    // The first request is the coarse map's two rows (one lane group), with its own grid.
    let sends = panel.deal(&[0, 1]);
    assert_eq!(sends.len(), 2);
    let Request::MapRows { grid, rows, .. } = &sends[0].request else {
        panic!()
    };
    assert_eq!(*grid, MapGrid::of(&c));
    assert_eq!(rows, &vec![0, 1]);
    let Request::MapRows { grid, rows, .. } = &sends[1].request else {
        panic!()
    };
    assert_eq!((*grid, rows.clone()), (MapGrid::of(&s), vec![0, 1]));
    let sends = &sends[..1];
    assert_eq!(panel.status(5.0).pixels, 0);
    assert!(panel
        .status(5.0)
        .panel
        .text
        .contains("coarse image: 0 of 2 rows"));
    for send in sends {
        let m = answer(send);
        panel.update(m, 20.0);
    }
    let st = panel.status(25.0);
    assert_eq!(st.coarse_rows, 2);
    assert_eq!(st.pixels, 0, "coarse pixels are not the map's pixels");
    assert_eq!(panel.timings().1, Some(20.0));
    // Every pixel now shows its coarse block: (col, row) shows coarse (col/4, row/4).
    let run = panel.run().unwrap();
    let coarse = map::solve(
        &GearPairParams::paper(),
        &Controls::default(),
        &c,
        &short(),
        Shard::WHOLE,
        |_| {},
    )
    .unwrap();
    for row in 0..8 {
        for col in 0..9 {
            let (p, is_coarse) = run.shown(col, row).unwrap();
            assert!(is_coarse);
            assert_eq!(p, coarse[row / COARSE_STRIDE][col / COARSE_STRIDE]);
        }
    }
    assert!(panel.describe(0, 0).unwrap().ends_with("(coarse)"));
    // Then the full rows, in order, two by two.
    let next = panel.deal(&[0]);
    let Request::MapRows { grid, rows, .. } = &next[0].request else {
        panic!()
    };
    assert_eq!((*grid, rows.clone()), (MapGrid::of(&s), vec![2, 3]));
    let m = answer(&next[0]);
    panel.update(m, 30.0);
    let run = panel.run().unwrap();
    assert!(!run.shown(3, 2).unwrap().1);
    assert!(run.shown(3, 1).unwrap().1);
    assert_eq!(panel.status(31.0).pixels, 18);
    assert!(panel.describe(3, 2).unwrap().starts_with("Ω = "));
}

#[test]
fn rows_go_out_in_lane_groups_that_shrink_towards_the_end() {
    use hcrg::analysis::map::LANE_ROWS;
    use hcrg::ui::map_panel::row_groups;
    for rows in [1, 2, 7, 25, 100, 333] {
        let g = row_groups(rows);
        // consecutive, covering every row once
        assert_eq!(g.first().unwrap().0, 0);
        assert_eq!(g.last().unwrap().1, rows);
        assert!(g.windows(2).all(|w| w[0].1 == w[1].0));
        let sizes: Vec<usize> = g.iter().map(|(a, b)| b - a).collect();
        assert!(sizes.iter().all(|n| (1..=LANE_ROWS).contains(n)));
        // never larger after smaller: the last requests are the short ones
        assert!(sizes.windows(2).all(|w| w[0] >= w[1]), "{rows}: {sizes:?}");
    }
    // the 200 x 100 preset: full lane groups first, 2-row groups (the simd128 width) last
    let g = row_groups(100);
    assert_eq!(g[0], (0, LANE_ROWS));
    assert_eq!(g.last().unwrap().1 - g.last().unwrap().0, 2);
    // a 100-row map is 19 requests (9 of 8 rows, 4 of 4, 6 of 2) rather than 100
    assert_eq!(g.len(), 19);
}

#[test]
fn cancel_stops_the_workers_drops_late_answers_and_keeps_the_rows() {
    let s = spec(6, 4);
    let mut panel = MapPanel::default();
    panel.update(run_msg(s), 0.0);
    let sends = panel.deal(&[0, 1]);
    let first = answer(&sends[0]);
    panel.update(first, 5.0);
    let fx = panel.update(Msg::Cancel, 6.0);
    assert_eq!(fx, vec![Effect::StopWorkers]);
    assert_eq!(panel.phase(), Phase::Cancelled);
    let st = panel.status(7.0);
    assert_eq!(
        (st.panel.state, st.pixels, st.panel.can_cancel),
        ("cancelled", 12, false)
    );
    // The second answer was in flight: it belongs to the old generation.
    let late = answer(&sends[1]);
    panel.update(late, 8.0);
    assert_eq!(panel.status(9.0).pixels, 12);
    assert!(panel.deal(&[0, 1]).is_empty());
    // Cancel when idle does nothing.
    assert!(panel.update(Msg::Cancel, 10.0).is_empty());
    // Ids carry the generation.
    assert!(sends.iter().all(|s| s.id >> GEN_SHIFT == 1));
}

#[test]
fn bad_input_names_its_field_and_keeps_the_last_good_map() {
    let s = spec(6, 4);
    let mut panel = MapPanel::default();
    panel.update(run_msg(s), 0.0);
    drive(&mut panel, 2, 3);
    assert_eq!(panel.phase(), Phase::Done);
    let base = Controls::default();
    let good = Form::of(&s);
    assert_eq!(good.spec(&base), Ok(s));
    let cases: Vec<(Form, &str)> = vec![
        (
            Form {
                nx: "0".into(),
                ..good.clone()
            },
            "map-nx",
        ),
        (
            Form {
                ny: "x".into(),
                ..good.clone()
            },
            "map-ny",
        ),
        (
            Form {
                y: "omega".into(),
                ..good.clone()
            },
            "map-y",
        ),
        (
            Form {
                x_to: "99".into(),
                ..good.clone()
            },
            "map-x-to",
        ),
        (
            Form {
                y_from: "5".into(),
                ..good.clone()
            },
            "map-y-from",
        ),
        (
            Form {
                nx: "3000".into(),
                ny: "3000".into(),
                ..good.clone()
            },
            "map-nx",
        ),
        (
            Form {
                x: "speed".into(),
                ..good.clone()
            },
            "map-x",
        ),
    ];
    for (form, field) in cases {
        let (f, message) = form.spec(&base).unwrap_err();
        assert_eq!(f, field, "{message}");
        let fx = panel.update(
            Msg::FormError {
                field: f,
                message: message.clone(),
            },
            100.0,
        );
        assert!(fx.is_empty(), "the last good map stays: {fx:?}");
        let st = panel.status(101.0);
        assert_eq!((st.panel.state, st.panel.invalid), ("error", Some(field)));
        assert_eq!(st.panel.message, message);
        assert_eq!(st.pixels, 24, "the last good map is kept");
        assert!(panel
            .csv(
                &GearPairParams::paper(),
                &GearPairGeometry::table1(),
                &IsoOptions::default()
            )
            .is_some());
    }
    // A Run with an invalid spec gets the same treatment (the MapError's flag -> the field).
    let bad = MapSpec {
        y: Axis { count: 0, ..s.y },
        ..s
    };
    panel.update(run_msg(bad), 200.0);
    let st = panel.status(201.0);
    assert_eq!(
        (st.panel.state, st.panel.invalid, st.pixels),
        ("error", Some("map-ny"), 24)
    );
    assert!(
        st.panel.message.starts_with("--ny: "),
        "{}",
        st.panel.message
    );
    assert_eq!(field_input(MapField::XFrom), Some("map-x-from"));
    assert_eq!(field_input(MapField::Shard), None);
    // A new good run clears the message.
    panel.update(run_msg(s), 300.0);
    assert_eq!(panel.status(301.0).panel.message, "");
    assert_eq!(panel.status(301.0).panel.invalid, None);
}

#[test]
fn a_worker_refusal_and_crashes_are_reported() {
    let s = spec(6, 4);
    let mut panel = MapPanel::default();
    panel.update(run_msg(s), 0.0);
    let sends = panel.deal(&[0]);
    // A worker refused the request, naming the flag.
    panel.update(
        Msg::Failed {
            id: sends[0].id,
            held: true,
            field: Some(hcrg::protocol::ErrorField::Map(MapField::YTo)),
            message: "--y-to: b = 99 is outside".into(),
        },
        1.0,
    );
    let st = panel.status(2.0);
    assert_eq!(
        (st.panel.state, st.panel.invalid),
        ("error", Some("map-y-to"))
    );
    // Crashes: the held row is dealt again; after MAX_CRASHES the map stops.
    panel.update(run_msg(s), 10.0);
    let sends = panel.deal(&[0]);
    let fx = panel.update(
        Msg::Crashed {
            requeue: Some(sends[0].index),
            message: "boom".into(),
        },
        11.0,
    );
    assert_eq!(fx, vec![Effect::Deal]);
    let again = panel.deal(&[0]);
    assert_eq!(again[0].index, sends[0].index);
    for _ in 0..3 {
        panel.update(
            Msg::Crashed {
                requeue: None,
                message: "boom".into(),
            },
            12.0,
        );
    }
    assert_eq!(panel.phase(), Phase::Error);
    assert!(panel
        .status(13.0)
        .panel
        .message
        .contains("crashed repeatedly"));
    // A stiffness change cancels a running map.
    panel.update(run_msg(s), 20.0);
    assert_eq!(
        panel.update(Msg::StiffnessChanged, 21.0),
        vec![Effect::StopWorkers]
    );
    assert_eq!(panel.phase(), Phase::Cancelled);
}

#[test]
fn zoom_recomputes_the_box_at_the_same_resolution_and_back_returns() {
    let s = spec(6, 4);
    let mut panel = MapPanel::default();
    panel.update(run_msg(s), 0.0);
    let sends = panel.deal(&[0]);
    let fx = panel.update(
        Msg::Zoom {
            x: (2.0, 1.0),
            y: (1.0, 3.0),
        },
        5.0,
    );
    let zoomed = MapSpec {
        x: Axis {
            from: 1.0,
            to: 2.0,
            ..s.x
        },
        y: Axis {
            from: 1.0,
            to: 3.0,
            ..s.y
        },
        ..s
    };
    assert_eq!(
        fx,
        vec![
            Effect::FillForm(zoomed),
            Effect::StopWorkers,
            Effect::Deal,
            Effect::Redraw,
            Effect::WriteHash
        ]
    );
    assert_eq!(panel.run().unwrap().spec, zoomed);
    assert_eq!(panel.status(6.0).panel.zoom_depth, 1);
    // The old map's answer is dropped.
    let late = answer(&sends[0]);
    panel.update(late, 7.0);
    assert_eq!(panel.status(8.0).pixels, 0);
    drive(&mut panel, 2, 5);
    let want = map::solve(
        &GearPairParams::paper(),
        &Controls::default(),
        &zoomed,
        &short(),
        Shard::WHOLE,
        |_| {},
    )
    .unwrap();
    assert_eq!(panel.run().unwrap().complete_rows().unwrap(), want);
    // A box outside the controls' range or too thin does nothing but a message / nothing.
    assert!(panel
        .update(
            Msg::Zoom {
                x: (1.0, 1.0),
                y: (1.0, 2.0)
            },
            9.0
        )
        .is_empty());
    assert!(panel
        .update(
            Msg::Zoom {
                x: (1.0, 9.0),
                y: (1.0, 2.0)
            },
            9.0
        )
        .is_empty());
    assert!(panel.status(9.0).panel.message.starts_with("zoom: --x-to"));
    let fx = panel.update(Msg::Back, 10.0);
    assert_eq!(fx[0], Effect::FillForm(s));
    assert_eq!(panel.run().unwrap().spec, s);
    assert_eq!(panel.status(11.0).panel.zoom_depth, 0);
}

#[test]
fn a_click_sets_the_live_panel_to_the_pixel() {
    let mut s = spec(6, 4);
    s.y.param = SweepParam::Bearing;
    s.y.from = 0.2;
    s.y.to = 2.0;
    let mut panel = MapPanel::default();
    panel.update(run_msg(s), 0.0);
    let fx = panel.update(Msg::Pick { col: 5, row: 1 }, 1.0);
    let (xs, ys) = (s.x.values(), s.y.values());
    let want = Controls {
        omega: xs[5],
        bearing1: ys[1],
        bearing2: ys[1],
        ..Controls::default()
    };
    assert_eq!(fx, vec![Effect::SetLive(want)]);
    assert!(panel.status(2.0).panel.picked.contains("Ω = 2.5"));
    assert!(panel.update(Msg::Pick { col: 6, row: 0 }, 3.0).is_empty());
}

#[test]
fn the_url_round_trips_and_broken_maps_drop_with_a_notice() {
    let base = Controls::default();
    for link in [
        MapLink {
            spec: spec(12, 6),
            ways: Ways::Up,
            curves: false,
            window: short(),
            colour: Colour::Lle,
        },
        MapLink {
            spec: MapSpec {
                direction: Direction::Down,
                ..presets()[3].spec
            },
            ways: Ways::Down,
            curves: false,
            window: Window::default(),
            colour: Colour::Motion,
        },
        MapLink {
            spec: MapSpec {
                x: Axis {
                    from: 0.1 + 0.2,
                    ..spec(3, 3).x
                },
                ..spec(3, 3)
            },
            ways: Ways::Up,
            curves: false,
            window: Window::default(),
            colour: Colour::Impact,
        },
    ] {
        let part = map_link::to_hash(&link);
        let page = Link::default().to_hash();
        let hash = page + &part;
        assert_eq!(map_link::parse(&hash, &base), (Some(link), vec![]));
        // The page's own parser skips the map's keys without a notice.
        let (_, notices) = Link::parse(&hash);
        assert!(notices.is_empty(), "{notices:?}");
    }
    assert_eq!(map_link::parse("#omega=1", &base), (None, vec![]));
    for (hash, starts) in [
        (
            "#mx=omega&mx0=0.5&mx1=2&mnx=0&my=b&my0=1&my1=2&mny=3",
            "map --nx",
        ),
        (
            "#mx=speed&mx0=0.5&mx1=2&mnx=3&my=b&my0=1&my1=2&mny=3",
            "map mx",
        ),
        ("#mx=omega&mx0=0.5&mx1=2&mnx=3&my=b&my0=1&my1=2", "map mny"),
        (
            "#mx=omega&mx0=0.5&mx1=2&mnx=3&my=b&my0=1&my1=2&mny=3&mtr=999999999",
            "map mtr",
        ),
    ] {
        let (l, n) = map_link::parse(hash, &base);
        assert_eq!(l, None);
        assert!(n[0].starts_with(starts), "{n:?}");
    }
    let (l, n) = map_link::parse(
        "#mx=omega&mx0=0.5&mx1=2&mnx=3&my=b&my0=1&my1=2&mny=3&mc=pink",
        &base,
    );
    assert_eq!(l.unwrap().colour, Colour::Motion);
    assert_eq!(n.len(), 1);
}

#[test]
fn presets_are_valid_maps_of_omega_over_each_other_parameter() {
    let ps = presets();
    let ids: Vec<&str> = ps.iter().map(|p| p.id).collect();
    assert_eq!(
        ids,
        [
            "map-omega-b",
            "map-omega-fe",
            "map-omega-zeta",
            "map-omega-bearing"
        ]
    );
    for p in &ps {
        assert_eq!(p.spec.x.param, SweepParam::Omega);
        assert_eq!(p.spec.validate(&Controls::default()), Ok(()), "{}", p.id);
        assert_eq!(format!("map-omega-{}", p.spec.y.param.name()), p.id);
    }
}

#[test]
fn index_html_has_the_panels_ids() {
    let html = std::fs::read_to_string("index.html").unwrap();
    for id in [
        "map-x",
        "map-y",
        "map-x-from",
        "map-x-to",
        "map-nx",
        "map-y-from",
        "map-y-to",
        "map-ny",
        "map-run",
        "map-cancel",
        "map",
        "map-status",
    ] {
        assert!(html.contains(&format!("id=\"{id}\"")), "#{id}");
    }
    // The x and y options are built from `ui::sweep::param_options` (tests/ui.rs checks them).
}

/// The CLI's map CSV for settings given in `HCRG_MAP_REF` (`x,from,to,nx,y,from,to,ny,
/// transient,periods,out`), written with `map::solve` + `map_csv::write` exactly as `hcrg map
/// --csv` writes it. The browser test uses it as the reference while `hcrg map` is not in
/// this branch. Run: `HCRG_MAP_REF=... cargo test --test ui_map -- --ignored write_reference`.
#[test]
#[ignore]
fn write_reference() {
    let Ok(v) = std::env::var("HCRG_MAP_REF") else {
        return;
    };
    let f: Vec<&str> = v.split(',').collect();
    let axis = |i: usize| Axis {
        param: SweepParam::parse(f[i]).unwrap(),
        from: f[i + 1].parse().unwrap(),
        to: f[i + 2].parse().unwrap(),
        count: f[i + 3].parse().unwrap(),
    };
    let spec = MapSpec {
        x: axis(0),
        y: axis(4),
        direction: Direction::Up,
    };
    let window = map_link::window(f[8].parse().unwrap(), f[9].parse().unwrap());
    let params = GearPairParams::paper();
    let base = Controls::default();
    let rows = map::solve(&params, &base, &spec, &window, Shard::WHOLE, |_| {}).unwrap();
    let settings = MapSettings {
        params,
        base,
        spec,
        window,
        pair: MapPair::over_controls(Some(GearPairGeometry::table1())),
        iso: IsoOptions::default(),
    };
    std::fs::write(f[10], map_csv::write(&settings, Shard::WHOLE, &rows)).unwrap();
}

#[test]
fn colours_lle_diverges_from_white_at_zero_and_every_class_has_a_label_and_its_own_colour() {
    use hcrg::ui::map_panel::{
        legend, lle_rgb, rgba, LLE_NEGATIVE, LLE_NONE, LLE_POSITIVE, LLE_ZERO,
    };
    assert_eq!(lle_rgb(0.0, 0.1), LLE_ZERO);
    assert_eq!(lle_rgb(-0.1, 0.1), LLE_NEGATIVE);
    assert_eq!(lle_rgb(0.5, 0.1), LLE_POSITIVE, "clamped at +span");
    assert_eq!(lle_rgb(f64::NAN, 0.1), LLE_NONE);
    // Symmetric: equal |λ| gives equal distance from white, towards opposite ends.
    let (n, p) = (lle_rgb(-0.05, 0.1), lle_rgb(0.05, 0.1));
    assert!(n[2] > n[0] && p[0] > p[2], "{n:?} {p:?}");
    for c in Colour::ALL {
        let l = legend(c);
        let mut colours: Vec<[u8; 3]> = l.iter().map(|(_, c)| *c).collect();
        colours.dedup();
        assert_eq!(colours.len(), l.len(), "{c:?}: distinct colours");
        assert!(l.iter().all(|(label, _)| !label.is_empty()));
    }
    let labels: Vec<&str> = legend(Colour::Motion).iter().map(|(l, _)| *l).collect();
    assert_eq!(
        labels,
        [
            "period-1",
            "period-2",
            "period ≥ 3",
            "quasi-periodic",
            "chaotic",
            "diverged"
        ]
    );
    // The image: nx * ny RGBA, top row = largest y; white where nothing is solved.
    let s = spec(6, 4);
    let mut panel = MapPanel::default();
    panel.update(run_msg(s), 0.0);
    let (bytes, drawn) = rgba(panel.run().unwrap(), Colour::Motion);
    assert_eq!((bytes.len(), drawn), (6 * 4 * 4, 0));
    assert!(bytes.iter().all(|b| *b == 255));
    let sends = panel.deal(&[0]);
    let m = answer(&sends[0]);
    panel.update(m, 1.0);
    let (bytes, drawn) = rgba(panel.run().unwrap(), Colour::Motion);
    assert_eq!(drawn, 12);
    // Rows 0 and 1 (smallest y) are the bottom image rows.
    assert!(bytes[..2 * 6 * 4].iter().all(|b| *b == 255));
    assert!(bytes[2 * 6 * 4..]
        .chunks(4)
        .any(|px| px[..3] != [255, 255, 255]));
}

#[test]
fn colour_by_k_v_is_sequential_over_the_shown_range_with_a_valued_legend() {
    use hcrg::ui::map_panel::{kv_legend, kv_rgb, kv_scale, legend_of, rgba, KV_NONE, KV_STOPS};
    let scale = [1.2, 2.0];
    assert_eq!(kv_rgb(1.2, scale), KV_STOPS[0]);
    assert_eq!(kv_rgb(2.0, scale), KV_STOPS[4]);
    assert_eq!(
        kv_rgb(1.6, scale),
        KV_STOPS[2],
        "the middle stop at the middle"
    );
    assert_eq!(kv_rgb(9.0, scale), KV_STOPS[4], "clamped");
    assert_eq!(kv_rgb(0.0, scale), KV_NONE, "a diverged pixel has K_v 0");
    assert_eq!(kv_rgb(f64::NAN, scale), KV_NONE);
    // sequential: perceived lightness rises monotonically along the map
    let light = |c: [u8; 3]| 0.2126 * c[0] as f64 + 0.7152 * c[1] as f64 + 0.0722 * c[2] as f64;
    let ramp: Vec<f64> = (0..=40)
        .map(|i| light(kv_rgb(1.2 + 0.8 * i as f64 / 40.0, scale)))
        .collect();
    assert!(ramp.windows(2).all(|w| w[1] >= w[0]), "{ramp:?}");
    let l = kv_legend(scale);
    assert_eq!(l.len(), KV_STOPS.len() + 1);
    assert_eq!(l[0].0, "K_v = 1.200");
    assert_eq!(l[4].0, "K_v = 2.000");
    assert!(l[5].0.contains("diverged"));
    // a solved map: the scale is its K_v range and each pixel's colour is its K_v's
    let s = spec(6, 4);
    let mut panel = MapPanel::default();
    panel.update(run_msg(s), 0.0);
    for send in panel.deal(&[0, 1]) {
        let m = answer(&send);
        panel.update(m, 1.0);
    }
    let run = panel.run().unwrap();
    assert!(run.is_complete());
    let px: Vec<_> = run.rows().iter().flatten().flatten().copied().collect();
    let k = kv_scale(px.iter());
    assert!(k[0] >= 1.0 && k[1] > k[0], "{k:?}");
    assert_eq!(run.scales().kv, k);
    let (bytes, _) = rgba(run, Colour::DynamicFactor);
    for (row, r) in run.rows().iter().enumerate() {
        for (col, p) in r.as_ref().unwrap().iter().enumerate() {
            let at = ((3 - row) * 6 + col) * 4;
            assert_eq!(
                bytes[at..at + 3],
                kv_rgb(p.dynamic_factor, k),
                "({col}, {row})"
            );
        }
    }
    let l = legend_of(Colour::DynamicFactor, Some(run));
    assert_eq!(l[0].0, format!("K_v = {:.3}", k[0]));
    assert_eq!(Colour::parse("kv"), Some(Colour::DynamicFactor));
    assert!(panel.describe(0, 0).unwrap().contains("K_v "));
}
