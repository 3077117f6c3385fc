//! The page's logic, natively: URL state (a proptest over any hash), the request queue, the
//! sweep panel's state machine (driven with real solves, compared with the CLI's sweep) and
//! the exported CSV files.
#![cfg(not(target_arch = "wasm32"))]

use hcrg::analysis::live::LiveSolver;
use hcrg::analysis::sweep::{run_continuation, Direction, SweepParam, SweepSpec};
use hcrg::analysis::Window;
use hcrg::export::{bifurcation_rows, summary_rows};
use hcrg::gear::GearPairGeometry;
use hcrg::model::{Control, Controls, GearPairParams};
use hcrg::protocol::{serve, Carry, ChunkAnswer, Request, Response, StiffnessSource};
use hcrg::ui::export::{live_csv, Chart};
use hcrg::ui::queue::RequestQueue;
use hcrg::ui::sweep_panel::{Effect, Form, Msg, Phase, Send, SweepPanel, GEN_SHIFT};
use hcrg::ui::url_state::{notice, Link};
use proptest::prelude::*;

#[path = "support/panel.rs"]
mod panel;
use panel::{fake_answer, pick_response_preset};

// ---------------------------------------------------------------- URL state

/// What every parsed link must satisfy: controls in the model's ranges, b̄₂ = b̄₁ unless set
/// apart, a sweep that validates against the link's controls.
fn assert_valid(link: &Link) {
    let c = &link.page.controls;
    let kw = link.page.power_kw;
    assert!(hcrg::model::limits::POWER_KW.contains(kw), "kw = {kw}");
    for control in Control::ALL {
        let v = c.get(control);
        assert!(control.check(v).is_ok(), "{control} = {v}");
    }
    if !link.page.apart {
        assert_eq!(c.bearing2, c.bearing1);
    }
    if let Some(s) = &link.extras.sweep {
        assert!(s.spec.validate(c).is_ok(), "{:?}", s.spec);
        assert!(s.spec.points >= 1 && s.spec.points <= 20_000);
    }
}

/// Parse, write, parse again: the written hash reads back without a notice, to itself.
fn assert_round_trip(hash: &str) {
    let (link, notices) = Link::parse(hash);
    assert_valid(&link);
    assert_eq!(notices.is_empty(), notice(&notices).is_empty());
    let written = link.to_hash();
    let (again, more) = Link::parse(&written);
    assert!(more.is_empty(), "{written} → {more:?}");
    assert_eq!(again.to_hash(), written);
}

/// Hash-like strings: known keys (and some unknown) with numbers, words and junk.
fn hashlike() -> impl Strategy<Value = String> {
    let key = prop::sample::select(vec![
        "omega", "b", "zeta", "fe", "bearing1", "bearing2", "b1", "b2", "apart", "log", "marks",
        "sp", "sf", "st", "sn", "sd", "tr", "pe", "preset", "stiff", "gz1", "gz2", "gm", "ga",
        "gha", "gx1", "gx2", "gb", "gc", "grho", "kw", "x", "",
    ]);
    let value = prop_oneof![
        any::<f64>().prop_map(|v| v.to_string()),
        (-50.0f64..50.0).prop_map(|v| v.to_string()),
        (0u32..30_000).prop_map(|v| v.to_string()),
        prop::sample::select(vec![
            "1", "0", "on", "up", "down", "both", "omega", "b", "zeta", "fe", "bearing",
            "geometry", "table2", "fig4", "fig7b", "NaN", "inf", "-0", "1e308", "",
        ])
        .prop_map(str::to_string),
        "[^&#]{0,12}",
    ];
    prop::collection::vec((key, value), 0..14).prop_map(|pairs| {
        let body: Vec<String> = pairs.iter().map(|(k, v)| format!("{k}={v}")).collect();
        format!("#{}", body.join("&"))
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, failure_persistence: None, ..ProptestConfig::default() })]

    /// Any string as URL hash gives a valid state (with notices for what fell back), never a
    /// panic; what the page writes back reads back to itself.
    #[test]
    fn any_hash_gives_a_valid_state_or_a_notice(hash in any::<String>()) {
        assert_round_trip(&hash);
    }

    #[test]
    fn hashlike_strings_give_a_valid_state_or_a_notice(hash in hashlike()) {
        assert_round_trip(&hash);
    }

    /// Sweep links and geometries with values near and beyond their bounds.
    #[test]
    fn sweep_and_geometry_links_give_a_valid_state_or_a_notice(
        sp in prop::sample::select(vec!["omega", "b", "zeta", "fe", "bearing"]),
        from in prop_oneof![-1.0f64..25.0, Just(0.0), Just(1e-12)],
        to in prop_oneof![-1.0f64..25.0, 0.0f64..3.0, Just(5.0), Just(5.0 + 1e-12)],
        points in 0u32..25_000,
        dir in prop::sample::select(vec!["up", "down", "both", "sideways"]),
        tr in prop_oneof![0u32..1000, 0u32..200_000],
        pe in prop_oneof![8u32..1000, 0u32..200_000],
        b in 0.0f64..20.0,
        gm in -1.0f64..2000.0,
        gz1 in 0u32..20_000,
        gx1 in -6.0f64..6.0,
    ) {
        let hash = format!(
            "#b={b}&sp={sp}&sf={from}&st={to}&sn={points}&sd={dir}&tr={tr}&pe={pe}\
             &stiff=geometry&gm={gm}&gz1={gz1}&gx1={gx1}"
        );
        assert_round_trip(&hash);
    }
}

/// `kw=`: the input power in kW, absent for the paper's 200 kW, exact through the link (a
/// power from a typed torque reads back bit for bit); a bad value is a notice and 200 kW.
#[test]
fn the_power_travels_in_the_link() {
    let (l, n) = Link::parse("#kw=100");
    assert!(n.is_empty(), "{n:?}");
    assert_eq!(l.page.power_kw, 100.0);
    assert!(l.to_hash().contains("&kw=100"), "{}", l.to_hash());
    let (d, _) = Link::parse("#omega=1");
    assert_eq!(d.page.power_kw, 200.0);
    assert_eq!(d.page.power_kw, GearPairParams::paper().input_power_w / 1e3);
    assert!(!d.to_hash().contains("kw="), "{}", d.to_hash());
    let odd = 143.2394487827058_f64;
    let mut link = Link::default();
    link.page.power_kw = odd;
    let (back, n) = Link::parse(&link.to_hash());
    assert!(n.is_empty(), "{n:?}");
    assert_eq!(back.page.power_kw.to_bits(), odd.to_bits());
    for bad in ["0", "-5", "abc", "1e9", "NaN", "inf", ""] {
        let (l, n) = Link::parse(&format!("#kw={bad}"));
        assert_eq!(l.page.power_kw, 200.0, "{bad}");
        assert_eq!(n.len(), 1, "{bad}: {n:?}");
        assert!(n[0].starts_with("kw = "), "{n:?}");
    }
    // A comma is read as the boxes read it.
    assert_eq!(Link::parse("#kw=37,5").0.page.power_kw, 37.5);
}

#[test]
fn a_full_link_round_trips_exactly() {
    let mut link = Link::default();
    link.page.controls = Controls {
        omega: 1.37,
        b: 2.5,
        zeta: 0.07,
        fe: 0.3,
        bearing1: 0.8,
        bearing2: 1.6,
    };
    link.page.apart = true;
    link.page.log_spectrum = true;
    let (l, n) = Link::parse(&link.to_hash());
    assert!(n.is_empty(), "{n:?}");
    assert_eq!(l, link);
    // A sweep, a preset and a geometry travel too.
    let h = link.to_hash()
        + "&sp=b&sf=0.5&st=4&sn=300&sd=both&tr=100&pe=50&preset=fig7b&stiff=geometry&gz1=31";
    let (l, n) = Link::parse(&h);
    assert!(n.is_empty(), "{n:?}");
    let s = l.extras.sweep.as_ref().expect("a sweep");
    assert_eq!(
        (s.spec.param, s.spec.points, s.transient, s.periods),
        (SweepParam::B, 300, 100, 50)
    );
    assert_eq!(s.spec.directions, [Direction::Up, Direction::Down]);
    assert_eq!(l.extras.preset.as_deref(), Some("fig7b"));
    match &l.stiffness {
        StiffnessSource::Geometry { geometry } => assert_eq!(geometry.teeth[0], 31),
        other => panic!("{other:?}"),
    }
    assert_eq!(Link::parse(&l.to_hash()).0, l);
}

#[test]
fn links_name_the_bearings_by_key_and_still_read_the_old_aliases() {
    let written = Link::default().to_hash();
    assert!(
        written.starts_with("#omega=1&b=4&zeta=0.04&fe=0.5&bearing1=1&bearing2=1&apart=0"),
        "{written}"
    );
    // A link published before the keys were used: `b1`, `b2`.
    let (old, n) = Link::parse("#b1=2&b2=3");
    assert!(n.is_empty(), "{n:?}");
    let (new, _) = Link::parse("#bearing1=2&bearing2=3");
    assert_eq!(old, new);
    assert_eq!(
        (old.page.controls.bearing1, old.page.controls.bearing2),
        (2.0, 3.0)
    );
    assert!(
        old.page.apart,
        "b̄₂ given apart from b̄₁ sets the bearings apart"
    );
    assert!(old.to_hash().contains("&bearing1=2&bearing2=3&apart=1"));
    // Without b̄₂, b̄₂ follows b̄₁ (both names).
    for h in ["#b1=2.5", "#bearing1=2.5"] {
        let (l, n) = Link::parse(h);
        assert!(n.is_empty() && !l.page.apart, "{h}: {n:?}");
        assert_eq!(l.page.controls.bearing2, 2.5, "{h}");
    }
    let (_, n) = Link::parse("#b1=x");
    assert_eq!(n, ["b1 = “x” is not a number"]);
}

#[test]
fn bad_values_fall_back_with_one_notice_each() {
    let (l, n) = Link::parse("#omega=abc&b=-1&zeta=0.05&nope=1&marks=2&sp=omega&sn=0");
    assert_eq!(l.page.controls.omega, Controls::default().omega);
    assert_eq!(l.page.controls.b, Controls::default().b);
    assert_eq!(l.page.controls.zeta, 0.05);
    assert!(l.extras.sweep.is_none());
    // omega, b, the unknown key, marks, the sweep's points.
    assert_eq!(n.len(), 5, "{n:?}");
    assert!(notice(&n).starts_with("Some settings in the link were not valid"));
    let (_, n) = Link::parse(&format!("#{}", "x".repeat(600)));
    assert_eq!(n.len(), 1);
}

// ---------------------------------------------------------------- request queue

fn live(id: u64) -> Request {
    Request::Live {
        id,
        controls: Controls::default(),
        window: Window::default(),
        reset: false,
        start: None,
    }
}

#[test]
fn queue_serves_the_newest_live_request_first_and_the_others_in_order() {
    let mut q = RequestQueue::default();
    let chunk = |id: u64| Request::SweepChunk {
        id,
        chunk: SweepSpec {
            param: SweepParam::Omega,
            from: 1.0,
            to: 1.1,
            points: 2,
            directions: vec![Direction::Up],
            reset: false,
        }
        .plan()
        .remove(0),
        base: Controls::default(),
        window: Window::default(),
        start: None,
    };
    q.push(live(1));
    q.push(chunk(10));
    q.push(live(2));
    q.push(chunk(11));
    q.push(live(3));
    assert_eq!((q.len(), q.coalesced), (3, 2));
    let ids: Vec<u64> = std::iter::from_fn(|| q.pop())
        .map(|r| match r {
            Request::Live { id, .. } | Request::SweepChunk { id, .. } => id,
            other => panic!("{other:?}"),
        })
        .collect();
    assert_eq!(ids, [3, 10, 11]);
    assert!(q.is_empty());
}

/// A live request sent after a pair change (`SetLoad`, `SetStiffness`) is solved after it,
/// with the changed pair; one sent before it still goes first.
#[test]
fn queue_serves_a_pair_change_before_a_later_live_request() {
    let set_load = |id: u64| Request::SetLoad {
        id,
        power_kw: 100.0,
    };
    let ids = |q: &mut RequestQueue| -> Vec<u64> {
        std::iter::from_fn(|| q.pop())
            .map(|r| match r {
                Request::Live { id, .. }
                | Request::SetLoad { id, .. }
                | Request::SetStiffness { id, .. } => id,
                other => panic!("{other:?}"),
            })
            .collect()
    };
    let mut q = RequestQueue::default();
    q.push(live(1));
    q.push(set_load(20));
    q.push(live(2));
    assert_eq!(ids(&mut q), [20, 2]);
    // Live before the change: served first (it was meant for the old pair), then the change.
    q.push(live(3));
    q.push(set_load(21));
    assert_eq!(ids(&mut q), [3, 21]);
    // What came before the change is served before it; what came after it, after the live.
    q.push(Request::SetStiffness {
        id: 30,
        source: StiffnessSource::Table2,
    });
    q.push(set_load(22));
    q.push(live(4));
    q.push(set_load(23));
    assert_eq!(ids(&mut q), [30, 22, 4, 23]);
    assert!(q.is_empty());
}

// ---------------------------------------------------------------- sweep panel

fn spec(points: usize, directions: Vec<Direction>) -> SweepSpec {
    SweepSpec {
        param: SweepParam::Omega,
        from: 0.5,
        to: 0.8,
        points,
        directions,
        reset: false,
    }
}

fn window() -> Window {
    Window {
        transient_periods: 30,
        sampled_periods: 20,
        ..Window::default()
    }
}

fn base() -> Controls {
    Controls {
        b: 1.5,
        zeta: 0.06,
        ..Controls::default()
    }
}

fn run_msg(spec: SweepSpec, base: Controls) -> Msg {
    Msg::Run {
        spec,
        base,
        window: Some(window()),
        preset: None,
    }
}

/// Solve a posted request as a worker does: the panel's message of its answer.
fn solve(solver: &mut LiveSolver, s: &Send) -> Msg {
    let r = serve(solver, &s.request);
    match &r {
        Response::SweepChunk { id, .. } | Response::SweepEvents { id, .. } => {
            assert_eq!(*id, s.id)
        }
        other => panic!("expected a sweep answer, got {other:?}"),
    }
    Msg::of_response(r, Some(s.index)).expect("a sweep answer")
}

/// Deal to `workers` workers until done, answering each batch in reverse order.
fn finish(panel: &mut SweepPanel, workers: usize, now: &mut f64) {
    let mut solver = LiveSolver::new(GearPairParams::paper());
    let idle: Vec<usize> = (0..workers).collect();
    loop {
        let batch = panel.deal(&idle);
        if batch.is_empty() {
            break;
        }
        for s in batch.iter().rev() {
            let msg = solve(&mut solver, s);
            *now += 10.0;
            let fx = panel.update(msg, *now);
            assert!(fx.contains(&Effect::Deal) && fx.contains(&Effect::Redraw));
        }
    }
}

#[test]
fn the_panel_assembles_the_clis_sweep_whatever_the_worker_count() {
    let spec = spec(9, vec![Direction::Up, Direction::Down]);
    let params = GearPairParams::paper();
    let cli = run_continuation(&params, &base(), &window(), &spec.plan(), |_| {}).expect("sweep");
    for workers in [1, 3] {
        let mut panel = SweepPanel::default();
        let mut now = 1000.0;
        let fx = panel.update(run_msg(spec.clone(), base()), now);
        assert_eq!(
            fx,
            [
                Effect::Started,
                Effect::Deal,
                Effect::Redraw,
                Effect::WriteHash
            ]
        );
        assert_eq!(panel.phase(), Phase::Running);
        assert_eq!(panel.status(now, workers).panel.state, "running");
        finish(&mut panel, workers, &mut now);
        assert_eq!(panel.phase(), Phase::Done);
        let run = panel.run().expect("a run");
        assert_eq!(run.columns_done, 18);
        // Bit for bit the CLI's files (plus the stiffness line).
        let bif = panel
            .csv(Chart::Bifurcation, &StiffnessSource::Table2)
            .unwrap();
        assert!(bif.ends_with(&bifurcation_rows(&cli)), "{workers} workers");
        let sum = panel.csv(Chart::Lle, &StiffnessSource::Table2).unwrap();
        assert!(sum.ends_with(&summary_rows(&cli, &base(), SweepParam::Omega)));
        // The finished status does not run on with the clock.
        let s1 = panel.status(now + 5_000.0, workers);
        assert_eq!(s1, panel.status(now + 60_000.0, workers));
        assert_eq!(s1.panel.elapsed_ms, Some(now - 1000.0));
        assert!(
            s1.panel.text.starts_with("done: 18 columns"),
            "{}",
            s1.panel.text
        );
        assert!(!s1.panel.can_cancel);
    }
}

#[test]
fn exported_csv_files_carry_one_stiffness_line() {
    let mut panel = SweepPanel::default();
    let mut now = 0.0;
    panel.update(run_msg(spec(3, vec![Direction::Up]), base()), now);
    finish(&mut panel, 2, &mut now);
    let geometry = StiffnessSource::Geometry {
        geometry: GearPairGeometry::table1(),
    };
    let count = |t: &str| t.lines().filter(|l| l.starts_with("# stiffness =")).count();
    for source in [StiffnessSource::Table2, geometry] {
        for chart in [Chart::Bifurcation, Chart::Lle] {
            let text = panel.csv(chart, &source).unwrap();
            assert_eq!(count(&text), 1, "{chart:?}:\n{text}");
            // The line sits in the header, before the column names.
            let header_end = text.lines().position(|l| !l.starts_with('#')).unwrap();
            let at = text
                .lines()
                .position(|l| l.starts_with("# stiffness ="))
                .unwrap();
            assert!(at < header_end);
        }
        let mut solver = LiveSolver::new(GearPairParams::paper());
        let r = match serve(&mut solver, &live(7)) {
            Response::Live(r) => r,
            other => panic!("{other:?}"),
        };
        for chart in [
            Chart::Waveform,
            Chart::Phase,
            Chart::Poincare,
            Chart::Spectrum,
        ] {
            let text = live_csv(chart, &r, &Window::default(), &source).unwrap();
            assert_eq!(count(&text), 1, "{chart:?}");
        }
        assert!(live_csv(Chart::Lle, &r, &Window::default(), &source).is_none());
    }
    assert!(SweepPanel::default()
        .csv(Chart::Bifurcation, &StiffnessSource::Table2)
        .is_err());
}

/// A fake answer for a chunk (the state machine only checks values and directions; rest
/// in and out, so every chunk is accepted).
fn fake(_panel: &SweepPanel, s: &Send) -> ChunkAnswer {
    let Request::SweepChunk { chunk, .. } = &s.request else {
        panic!("not a chunk: {:?}", s.request)
    };
    fake_answer(chunk)
}

/// Deal to one worker and answer each chunk with [`fake`] (held by none) at `now` until none
/// is left.
fn answer_all_with_fakes(panel: &mut SweepPanel, now: f64) {
    while let Some(s) = panel.deal(&[0]).pop() {
        let columns = fake(panel, &s);
        panel.update(
            Msg::Chunk {
                id: s.id,
                held: None,
                answer: columns,
            },
            now,
        );
    }
}

#[test]
fn zoom_sweeps_over_the_first_runs_fixed_values_and_back_restores() {
    let mut panel = SweepPanel::default();
    let first = base();
    panel.update(run_msg(spec(40, vec![Direction::Up]), first), 0.0);
    let sends = panel.deal(&[0, 1]);
    // Zoom while running: the workers stop, the partial run is kept for Back.
    let fx = panel.update(
        Msg::Zoom {
            lo: 0.6,
            hi: 0.7,
            y: Some((-1.0, 1.0)),
        },
        50.0,
    );
    assert_eq!(fx[0], Effect::StopWorkers);
    assert!(
        matches!(&fx[1], Effect::FillForm(s) if s.from == 0.6 && s.to == 0.7 && s.points == 40)
    );
    assert!(fx.contains(&Effect::Started) && fx.contains(&Effect::WriteHash));
    let run = panel.run().unwrap();
    assert_eq!(
        run.base, first,
        "the zoom keeps the first run's fixed values"
    );
    assert_eq!((run.spec.from, run.spec.to), (0.6, 0.7));
    assert_eq!(panel.view_y(), Some((-1.0, 1.0)));
    assert_eq!(panel.status(60.0, 2).panel.zoom_depth, 1);
    // The link keeps the un-zoomed sweep.
    assert_eq!(panel.extras().sweep.unwrap().spec.to, 0.8);
    // An answer of the stopped sweep is dropped.
    let stale = &sends[0];
    panel.update(
        Msg::Chunk {
            id: stale.id,
            held: Some(stale.index),
            answer: ChunkAnswer {
                columns: vec![],
                entry: Carry::REST,
                exit: Carry::REST,
                points: vec![],
            },
        },
        70.0,
    );
    assert_eq!(panel.run().unwrap().columns_done, 0);
    // Finish the zoomed sweep, zoom again, go back twice.
    answer_all_with_fakes(&mut panel, 80.0);
    assert_eq!(panel.phase(), Phase::Done);
    panel.update(
        Msg::Zoom {
            lo: 0.62,
            hi: 0.64,
            y: None,
        },
        90.0,
    );
    assert_eq!(panel.run().unwrap().base, first);
    assert_eq!(panel.status(90.0, 1).panel.zoom_depth, 2);
    let fx = panel.update(Msg::Back { reset: false }, 100.0);
    assert_eq!(fx[0], Effect::StopWorkers);
    assert_eq!(
        panel.phase(),
        Phase::Done,
        "the finished zoom comes back as it was"
    );
    assert_eq!(panel.run().unwrap().spec.from, 0.6);
    assert_eq!(panel.run().unwrap().columns_done, 40);
    // Reset: back to the first, unfinished run, which is computed again.
    let fx = panel.update(Msg::Back { reset: true }, 110.0);
    assert!(fx.contains(&Effect::Started));
    assert_eq!(panel.phase(), Phase::Running);
    assert_eq!(panel.run().unwrap().spec.from, 0.5);
    assert_eq!(panel.status(110.0, 1).panel.zoom_depth, 0);
    assert!(panel.update(Msg::Back { reset: false }, 120.0).is_empty());
    // A zoom box narrower than the grid is ignored; one outside the range is refused.
    assert!(panel
        .update(
            Msg::Zoom {
                lo: 0.6,
                hi: 0.6,
                y: None
            },
            130.0
        )
        .is_empty());
    assert!(panel
        .update(
            Msg::Zoom {
                lo: 6.0,
                hi: 7.0,
                y: None
            },
            130.0
        )
        .is_empty());
    assert!(panel.status(130.0, 1).panel.message.starts_with("zoom: "));
}

#[test]
fn a_pick_sets_the_live_panel_to_the_nearest_column_over_the_sweeps_fixed_values() {
    let mut panel = SweepPanel::default();
    panel.update(run_msg(spec(4, vec![Direction::Up]), base()), 0.0);
    assert!(
        panel.update(Msg::Pick { value: 0.6 }, 1.0).is_empty(),
        "no column yet"
    );
    answer_all_with_fakes(&mut panel, 2.0);
    // Grid 0.5, 0.6, 0.7, 0.8: 0.64 is nearest 0.6.
    let fx = panel.update(Msg::Pick { value: 0.64 }, 3.0);
    let expected = Controls {
        omega: panel.run().unwrap().columns().nth(1).unwrap().value,
        ..base()
    };
    assert_eq!(
        fx,
        [Effect::SetLive(expected), Effect::WriteHash, Effect::Redraw]
    );
    let s = panel.status(3.0, 1);
    assert_eq!(s.selected, Some(expected.omega));
    assert!(
        s.panel
            .picked
            .starts_with("live panel set to Ω = 0.6 (period-1, up sweep)"),
        "{}",
        s.panel.picked
    );
    // A new run clears the pick.
    panel.update(run_msg(spec(4, vec![Direction::Up]), base()), 4.0);
    assert_eq!(panel.status(4.0, 1).selected, None);
}

#[test]
fn failures_crashes_and_a_stiffness_change_stop_a_running_sweep() {
    let running = || {
        let mut p = SweepPanel::default();
        p.update(run_msg(spec(20, vec![Direction::Up]), base()), 0.0);
        let sends = p.deal(&[0, 1]);
        (p, sends)
    };
    // A refusal of an outstanding request of this sweep stops it.
    let (mut p, sends) = running();
    let fx = p.update(
        Msg::Failed {
            id: sends[0].id,
            held: true,
            message: "bad".into(),
        },
        1.0,
    );
    assert_eq!(fx, [Effect::StopWorkers]);
    assert_eq!(p.phase(), Phase::Cancelled);
    assert_eq!(p.status(1.0, 2).panel.message, "the sweep stopped: bad");
    assert!(p.deal(&[0]).is_empty(), "nothing is dealt once stopped");
    // ... one of an older generation does not.
    let (mut p, sends) = running();
    let old = sends[0].id - (1 << GEN_SHIFT);
    assert!(p
        .update(
            Msg::Failed {
                id: old,
                held: true,
                message: "x".into()
            },
            1.0
        )
        .is_empty());
    assert_eq!(p.phase(), Phase::Running);
    // Crashes requeue their chunk; the fourth stops the sweep.
    let (mut p, sends) = running();
    for k in 0..3 {
        let fx = p.update(
            Msg::Crashed {
                requeue: Some(sends[0].index),
                message: "trap".into(),
            },
            k as f64,
        );
        assert!(fx.is_empty());
    }
    assert_eq!(
        p.deal(&[0])[0].index,
        sends[0].index,
        "the lost chunk goes first"
    );
    p.update(
        Msg::Crashed {
            requeue: None,
            message: "trap".into(),
        },
        5.0,
    );
    assert_eq!(p.phase(), Phase::Cancelled);
    assert!(p
        .status(5.0, 2)
        .panel
        .message
        .contains("crashed repeatedly (trap)"));
    // A load change cancels a running sweep, in its own words.
    let (mut p, _) = running();
    assert_eq!(p.update(Msg::LoadChanged, 1.0), [Effect::StopWorkers]);
    assert!(p
        .status(1.0, 2)
        .panel
        .message
        .starts_with("the input power changed"));
    assert!(p.update(Msg::LoadChanged, 2.0).is_empty());
    // A stiffness change cancels a running sweep, and nothing else.
    let (mut p, _) = running();
    assert_eq!(p.update(Msg::StiffnessChanged, 1.0), [Effect::StopWorkers]);
    assert!(p
        .status(1.0, 2)
        .panel
        .message
        .starts_with("the mesh stiffness changed"));
    assert!(p.update(Msg::StiffnessChanged, 2.0).is_empty());
    assert!(p.update(Msg::Cancel, 2.0).is_empty());
    let s = p.status(2.0, 2);
    assert_eq!(
        (s.panel.state, s.panel.text.as_str()),
        ("cancelled", "cancelled at 0 / 20 columns")
    );
    // Before any sweep.
    let idle = SweepPanel::default().status(0.0, 2);
    assert_eq!((idle.panel.state, idle.columns), ("idle", None));
    assert_eq!(idle.panel.text, "no sweep yet: pick a figure or press Run");
}

#[test]
fn the_form_names_the_field_that_is_wrong() {
    let c = Controls::default();
    let form = |from: &str, points: &str| Form {
        param: "omega".into(),
        from: from.into(),
        to: "2".into(),
        points: points.into(),
        dir: "both".into(),
        reset: false,
    };
    let ok = form("0,5", "300")
        .spec(&c)
        .expect("a decimal comma is accepted");
    assert_eq!((ok.from, ok.points), (0.5, 300));
    assert_eq!(ok.directions, [Direction::Up, Direction::Down]);
    assert_eq!(Form::of(&ok).spec(&c), Ok(ok));
    for (from, points, field) in [
        ("x", "300", "from"),
        ("0.5", "0", "points"),
        ("0.5", "20001", "points"),
        ("0.5", "2.5", "points"),
        ("5", "300", "from"),
    ] {
        assert_eq!(
            form(from, points).spec(&c).unwrap_err().0,
            field,
            "{from} {points}"
        );
    }
    let mut p = SweepPanel::default();
    p.update(
        Msg::FormError {
            field: "from",
            message: "out of range".into(),
        },
        0.0,
    );
    let s = p.status(0.0, 1);
    assert_eq!(
        (s.panel.message.as_str(), s.panel.invalid),
        ("from: out of range", Some("from"))
    );
    p.update(run_msg(spec(2, vec![Direction::Up]), base()), 0.0);
    let s = p.status(0.0, 1);
    assert_eq!((s.panel.message.as_str(), s.panel.invalid), ("", None));
}

#[test]
fn a_response_preset_leaves_the_sweep_and_names_the_files() {
    // A response preset sets the live panel only; a sweep on the diagram keeps
    // running under its own caption (tests/ui_faults.rs has the whole case).
    let mut p = SweepPanel::default();
    assert_eq!(p.file_stem(), "hcrg");
    let fx = pick_response_preset(&mut p, "fig8a", 0.5);
    assert_eq!(fx, [Effect::WriteHash]);
    assert_eq!((p.phase(), p.preset()), (Phase::Idle, Some("fig8a")));
    assert_eq!(p.file_stem(), "hcrg-fig8a");
    p.update(run_msg(spec(20, vec![Direction::Up]), base()), 0.0);
    assert_eq!(p.file_stem(), "hcrg-omega-sweep");
    let fx = pick_response_preset(&mut p, "fig8a", 1.0);
    assert_eq!(fx, [Effect::WriteHash]);
    assert_eq!((p.phase(), p.preset()), (Phase::Running, None));
    assert_eq!(
        p.window_setting(),
        Some(window()),
        "the sweep keeps its window"
    );
    assert_eq!(p.file_stem(), "hcrg-omega-sweep");
}

#[test]
fn values_at_the_bounds_survive_the_link() {
    // Values a rounding step from a bound (Ω ≥ 0.05) read back without a notice.
    for h in [
        "#omega=0.0500000000001",
        "#omega=0.05&sp=omega&sf=0.0500000000001&st=0.0500000000002&sn=2",
        "#sp=zeta&sf=0.000000000001&st=1&sn=10",
        "#b=19.9999999999999&fe=9.99999999999999",
    ] {
        assert_round_trip(h);
        let (_, n) = Link::parse(h);
        assert!(n.is_empty(), "{h}: {n:?}");
    }
}

// ---------------------------------------------------------------- controls

#[test]
fn every_control_has_one_row_in_its_definitions_order() {
    use hcrg::ui::controls::{physical, plain, spec, spec_by_id, SPECS};
    assert_eq!(SPECS.len(), Control::ALL.len());
    let p = GearPairParams::paper();
    let c = Controls::default();
    for (row, control) in SPECS.iter().zip(Control::ALL) {
        assert_eq!(row.control, control);
        assert_eq!(spec(control), row);
        assert_eq!(spec_by_id(row.id), Some(row));
        // One name: the page id is the key the CLI and the URL use.
        assert_eq!(row.id, control.key());
        // The slider stays inside what the model accepts.
        assert!(control.check(row.min).is_ok() && control.check(row.max).is_ok());
        assert!(row.step > 0.0 && row.step < row.max - row.min);
        assert!(physical(control, 1.0, &c, &p).starts_with('≙'));
    }
    assert_eq!(plain("b̄_1"), "b̄₁");
    assert_eq!(plain("ω_m / ω_n"), "ωₘ / ωₙ");
    assert_eq!(
        plain("× b_c"),
        "× b_c",
        "no subscript c in Unicode: kept as typed"
    );
    // The page's physical equivalents are the derived system's numbers.
    let sys = c.with(Control::Zeta, 0.1).derive(&p).unwrap();
    let cm = sys.scales.mesh_damping_n_s_per_m;
    assert_eq!(
        physical(Control::Zeta, 0.1, &c, &p),
        format!(
            "≙ mesh damping cₘ = {} N·s/m",
            hcrg::ui::controls::group(cm)
        )
    );
}

/// The page's parameter selects (sweep, map x and y) offer exactly the CLI's `--param`
/// values, in its order, each with its own text; index.html holds no copy of the list (the
/// DOM code fills the empty selects from `param_options` at start).
#[test]
fn the_parameter_selects_offer_the_clis_param_names() {
    use hcrg::ui::sweep::param_options;
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hcrg"))
        .args(["bifurcation", "--param", "no-such-parameter"])
        .output()
        .expect("hcrg runs");
    let err = String::from_utf8_lossy(&out.stderr);
    let cli: Vec<&str> = err
        .split("[possible values: ")
        .nth(1)
        .and_then(|s| s.split(']').next())
        .unwrap_or_else(|| panic!("clap lists the values: {err}"))
        .split(", ")
        .collect();
    let options = param_options();
    let values: Vec<&str> = options.iter().map(|(v, _)| *v).collect();
    // The page sweeps and maps the controls; the CLI also sweeps the design inputs after them.
    let design: Vec<&str> = hcrg::analysis::sweep::DESIGN_PARAMS
        .iter()
        .map(|p| p.name())
        .collect();
    assert_eq!([values.as_slice(), design.as_slice()].concat(), cli);
    let cli = &cli[..values.len()];
    assert_eq!(options[0].1, "Ω mesh frequency ratio");
    let mut texts: Vec<&str> = options.iter().map(|(_, t)| t.as_str()).collect();
    texts.sort_unstable();
    texts.dedup();
    assert_eq!(texts.len(), cli.len(), "distinct texts: {options:?}");
    assert!(options.iter().all(|(_, t)| !t.contains('_')), "{options:?}");

    let html = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/index.html"))
        .expect("index.html");
    for id in ["sweep-param", "map-x", "map-y"] {
        let start = html
            .find(&format!("<select id=\"{id}\""))
            .unwrap_or_else(|| panic!("#{id}"));
        let end = start + html[start..].find("</select>").expect("its end");
        assert!(
            !html[start..end].contains("<option"),
            "#{id} is filled at start"
        );
    }
}

/// The link's stricter bounds sit inside the library's (and say which).
#[test]
fn link_limits_sit_inside_the_librarys() {
    use hcrg::model::limits::{
        CLI_MIN_SAMPLED_PERIODS, PAGE_SWEEP_POINTS, SAMPLED_PERIODS, SWEEP_POINTS,
        TRANSIENT_PERIODS,
    };
    use hcrg::ui::url_state::{LINK_SAMPLED_PERIODS, LINK_TRANSIENT_PERIODS};
    assert_eq!(LINK_SAMPLED_PERIODS.low, CLI_MIN_SAMPLED_PERIODS as f64);
    assert_eq!(LINK_SAMPLED_PERIODS.high, SAMPLED_PERIODS.high);
    assert!(TRANSIENT_PERIODS.contains(LINK_TRANSIENT_PERIODS.high));
    assert!(SWEEP_POINTS.contains(PAGE_SWEEP_POINTS.high));
    let (_, n) = Link::parse("#sp=omega&sf=1&st=2&sn=20001");
    assert!(n[0].contains("[1, 20000]"), "{n:?}");
    let (l, n) = Link::parse("#sp=omega&sf=1&st=2&sn=20000&tr=100000&pe=8");
    assert!(n.is_empty() && l.extras.sweep.is_some(), "{n:?}");
}

/// The page's sweep check, shared by the sweep form and the URL link: points a whole number
/// within the page's stricter bound, then the library's own range check.
#[test]
fn page_spec_checks_points_then_the_library_ranges() {
    use hcrg::analysis::sweep::{Direction, SweepParam};
    use hcrg::model::limits::PAGE_SWEEP_POINTS;
    use hcrg::ui::sweep::page_spec;
    let base = hcrg::model::Controls::default();
    let up = || vec![Direction::Up];
    let spec = page_spec(SweepParam::Omega, (0.5, 1.5), 200.0, up(), false, &base).unwrap();
    assert_eq!((spec.from, spec.to, spec.points), (0.5, 1.5, 200));
    assert!(!spec.reset);
    let too_many = PAGE_SWEEP_POINTS.high + 1.0;
    for bad in [0.0, 2.5, too_many, f64::NAN] {
        let e = page_spec(SweepParam::Omega, (0.5, 1.5), bad, up(), false, &base).unwrap_err();
        assert_eq!(e.field, "points", "{bad}");
        assert!(e.message.contains("whole number"), "{}", e.message);
    }
    // Within the library's limit but above the page's: refused by the page's bound.
    assert!(too_many <= hcrg::analysis::sweep::MAX_POINTS as f64);
    let e = page_spec(SweepParam::Omega, (0.5, 99.0), 200.0, up(), false, &base).unwrap_err();
    assert_eq!(e.field, "to");
}

/// A running sweep redraws its charts at most every `PROGRESS_REDRAW_MS` (the main thread
/// stays free to deal the workers' next chunks); its first columns, a finished sweep and
/// anything drawn while no sweep runs are drawn at the next frame.
#[test]
fn a_running_sweep_redraws_at_most_four_times_a_second() {
    use hcrg::ui::sweep_panel::{redraw_delay_ms, PROGRESS_REDRAW_MS};
    assert_eq!(PROGRESS_REDRAW_MS, 250.0);
    assert_eq!(
        redraw_delay_ms(true, None, 1000.0),
        0.0,
        "first columns at once"
    );
    assert_eq!(redraw_delay_ms(true, Some(900.0), 1000.0), 150.0);
    assert_eq!(redraw_delay_ms(true, Some(700.0), 1000.0), 0.0);
    assert_eq!(
        redraw_delay_ms(false, Some(990.0), 1000.0),
        0.0,
        "finished: at once"
    );
}

/// A true-start request carries the frontier chunk and up to `CHAIN_CHUNKS − 1` following
/// ones nobody is solving (the worker does not wait for the page between them); a direction's
/// first chunk rides alone. A worker lost with a chained request has every chunk of it dealt
/// again, and the run still ends with every column.
#[test]
fn true_start_requests_carry_the_next_chunks_and_a_lost_one_deals_them_all_again() {
    use hcrg::analysis::sweep::{CHUNK_LEN, FIRST_CHUNK_LEN};
    use hcrg::ui::sweep::CHAIN_CHUNKS;
    let mut panel = SweepPanel::default();
    let points = FIRST_CHUNK_LEN + 10 * CHUNK_LEN;
    panel.update(run_msg(spec(points, vec![Direction::Up]), base()), 0.0);
    let values = |s: &Send| match &s.request {
        Request::SweepChunk { chunk, .. } => chunk.values.len(),
        r => panic!("not a chunk: {r:?}"),
    };
    // One worker: the first chunk alone, then the next chunks in chains of CHAIN_CHUNKS.
    let first = panel.deal(&[0]).pop().unwrap();
    assert_eq!(values(&first), FIRST_CHUNK_LEN);
    let fake_first = fake(&panel, &first);
    panel.update(
        Msg::Chunk {
            id: first.id,
            held: Some(first.index),
            answer: fake_first,
        },
        1.0,
    );
    let chained = panel.deal(&[0]).pop().unwrap();
    assert_eq!(values(&chained), CHAIN_CHUNKS * CHUNK_LEN);
    // Its worker dies: the chunks are dealt again, the first of them first.
    panel.update(
        Msg::Crashed {
            requeue: Some(chained.index),
            message: "lost".into(),
        },
        2.0,
    );
    let again = panel.deal(&[1]).pop().unwrap();
    assert_eq!(again.index, chained.index);
    assert_eq!(values(&again), CHAIN_CHUNKS * CHUNK_LEN);
    let fake_again = fake(&panel, &again);
    panel.update(
        Msg::Chunk {
            id: again.id,
            held: Some(again.index),
            answer: fake_again,
        },
        3.0,
    );
    assert_eq!(
        panel.run().unwrap().columns_done,
        FIRST_CHUNK_LEN + CHAIN_CHUNKS * CHUNK_LEN
    );
    // The rest completes the run.
    answer_all_with_fakes(&mut panel, 4.0);
    assert_eq!(panel.phase(), Phase::Done);
    assert_eq!(panel.run().unwrap().columns_done, points);
}

/// An answer that does not cover a chained request's values is refused and every chunk of
/// the request is dealt again.
#[test]
fn a_chained_request_answered_short_is_dealt_again() {
    use hcrg::analysis::sweep::{CHUNK_LEN, FIRST_CHUNK_LEN};
    use hcrg::ui::sweep::CHAIN_CHUNKS;
    let mut panel = SweepPanel::default();
    let points = FIRST_CHUNK_LEN + 6 * CHUNK_LEN;
    panel.update(run_msg(spec(points, vec![Direction::Up]), base()), 0.0);
    let first = panel.deal(&[0]).pop().unwrap();
    let answer = fake(&panel, &first);
    panel.update(
        Msg::Chunk {
            id: first.id,
            held: Some(first.index),
            answer,
        },
        1.0,
    );
    let chained = panel.deal(&[0]).pop().unwrap();
    // One chunk's worth of columns for a request of CHAIN_CHUNKS chunks.
    let short = fake_answer(&panel.run().unwrap().plans()[chained.index]);
    panel.update(
        Msg::Chunk {
            id: chained.id,
            held: Some(chained.index),
            answer: short,
        },
        2.0,
    );
    assert_eq!(panel.run().unwrap().columns_done, FIRST_CHUNK_LEN);
    let again = panel.deal(&[0]).pop().unwrap();
    assert_eq!(again.index, chained.index);
    let Request::SweepChunk { chunk, .. } = &again.request else {
        panic!("not a chunk")
    };
    assert_eq!(chunk.values.len(), CHAIN_CHUNKS * CHUNK_LEN);
    let answer = fake(&panel, &again);
    panel.update(
        Msg::Chunk {
            id: again.id,
            held: Some(again.index),
            answer,
        },
        3.0,
    );
    answer_all_with_fakes(&mut panel, 4.0);
    assert_eq!(panel.phase(), Phase::Done);
    assert_eq!(panel.run().unwrap().columns_done, points);
}

mod paint_queue {
    use hcrg::ui::paint::{PaintJob, PaintQueue};
    use proptest::prelude::*;

    #[test]
    fn one_order_is_drawn_at_a_time_and_only_the_newest_result_waits() {
        let mut q = PaintQueue::default();
        let first = q.offer(PaintJob::Result(1)).expect("idle: sent at once");
        assert_eq!(q.in_flight(), Some((first, &PaintJob::Result(1))));
        assert_eq!(q.offer(PaintJob::Result(2)), None);
        assert_eq!(
            q.offer(PaintJob::Redraw),
            None,
            "a redraw never displaces a result"
        );
        assert_eq!(q.offer(PaintJob::Result(3)), None);
        assert_eq!(q.skipped, 1, "result 2 was replaced before it was drawn");
        let (done, next) = q.drawn(first);
        assert_eq!(done, Some(PaintJob::Result(1)));
        let next = next.expect("the waiting result goes next");
        assert_eq!(q.in_flight(), Some((next, &PaintJob::Result(3))));
        assert_eq!(
            q.drawn(first),
            (None, None),
            "a stale answer changes nothing"
        );
        assert_eq!(q.drawn(next), (Some(PaintJob::Result(3)), None));
        assert!(q.is_idle());
    }

    #[test]
    fn a_redraw_waits_behind_a_result_and_a_result_replaces_it() {
        let mut q = PaintQueue::default();
        let o = q.offer(PaintJob::Result(1)).unwrap();
        assert_eq!(q.offer(PaintJob::Redraw), None);
        assert_eq!(q.offer(PaintJob::Result(2)), None);
        let (_, next) = q.drawn(o);
        assert_eq!(q.in_flight(), Some((next.unwrap(), &PaintJob::Result(2))));
        assert_eq!(q.skipped, 0, "a redraw replaced is not a skipped result");
    }

    #[test]
    fn a_lost_worker_gives_back_what_was_not_drawn_in_flight_first() {
        let mut q = PaintQueue::default();
        q.offer(PaintJob::Result(1));
        q.offer(PaintJob::Result(2));
        assert_eq!(q.drain(), vec![PaintJob::Result(1), PaintJob::Result(2)]);
        assert!(q.is_idle());
        assert!(
            q.offer(PaintJob::Redraw).is_some(),
            "idle again: the next job is sent"
        );
    }

    proptest! {
        /// Any sequence of offers and answers: at most one order in flight, every result either
        /// drawn, skipped or still queued, and the results drawn in increasing order.
        #[test]
        fn results_are_drawn_in_order_and_none_is_lost(ops in proptest::collection::vec(0u8..3, 1..60)) {
            let mut q = PaintQueue::default();
            let (mut offered, mut drawn) = (0u64, Vec::new());
            for op in ops {
                match op {
                    0 => { offered += 1; q.offer(PaintJob::Result(offered)); }
                    1 => { q.offer(PaintJob::Redraw); }
                    _ => {
                        if let Some((o, _)) = q.in_flight() {
                            if let (Some(PaintJob::Result(r)), _) = q.drawn(o) { drawn.push(r); }
                        }
                    }
                }
            }
            let left = q.drain().into_iter().filter(|j| matches!(j, PaintJob::Result(_))).count() as u64;
            prop_assert!(drawn.windows(2).all(|w| w[0] < w[1]));
            prop_assert_eq!(drawn.len() as u64 + q.skipped + left, offered);
        }
    }
}

mod refresh {
    use hcrg::ui::paint::{Refresh, RefreshNow, REFRESH_MS};
    use proptest::prelude::*;

    #[test]
    fn the_first_change_shows_at_once_and_a_burst_waits_for_one_trailing_refresh() {
        let mut r = Refresh::default();
        assert_eq!(r.offer(1000.0), RefreshNow::Now);
        assert_eq!(r.offer(1040.0), RefreshNow::After(REFRESH_MS - 40.0));
        assert_eq!(r.offer(1080.0), RefreshNow::Scheduled);
        r.fire(1000.0 + REFRESH_MS);
        assert_eq!(
            r.offer(1000.0 + REFRESH_MS + 10.0),
            RefreshNow::After(REFRESH_MS - 10.0)
        );
        r.fire(1000.0 + 2.0 * REFRESH_MS);
        assert_eq!(
            r.offer(5000.0),
            RefreshNow::Now,
            "after a pause: at once again"
        );
    }

    proptest! {
        /// Changes at any times, the scheduled refreshes run when due: refreshes are never
        /// closer than REFRESH_MS, and the last change is shown within REFRESH_MS of it.
        #[test]
        fn refreshes_are_spaced_and_the_last_change_is_shown(gaps in proptest::collection::vec(0.0f64..400.0, 1..80)) {
            let mut r = Refresh::default();
            let (mut t, mut shown, mut due): (f64, Vec<f64>, Option<f64>) = (0.0, Vec::new(), None);
            for g in gaps {
                let next = t + g;
                if let Some(d) = due.filter(|d| *d <= next) { r.fire(d); shown.push(d); due = None; }
                t = next;
                match r.offer(t) {
                    RefreshNow::Now => shown.push(t),
                    RefreshNow::After(ms) => due = Some(t + ms),
                    RefreshNow::Scheduled => prop_assert!(due.is_some()),
                }
            }
            if let Some(d) = due { r.fire(d); shown.push(d); }
            prop_assert!(shown.windows(2).all(|w| w[1] - w[0] >= REFRESH_MS - 1e-9), "{shown:?}");
            prop_assert!(*shown.last().unwrap() >= t && *shown.last().unwrap() <= t + REFRESH_MS);
        }
    }
}

mod hash_settle {
    use hcrg::ui::url_state::{HashSettle, Settled, HASH_SETTLE_MS};
    use proptest::prelude::*;

    #[test]
    fn a_drag_writes_no_hash_until_it_pauses_then_writes_once() {
        let mut h = HashSettle::default();
        assert_eq!(h.change(0.0), Some(HASH_SETTLE_MS));
        // A move every 16 ms for a second: no further timer, and the one armed waits.
        for i in 1..=62 {
            assert_eq!(h.change(f64::from(i) * 16.0), None);
        }
        let last = 62.0 * 16.0;
        assert_eq!(h.fire(HASH_SETTLE_MS), Settled::Wait(last));
        assert_eq!(h.fire(last + HASH_SETTLE_MS), Settled::Write);
        assert_eq!(
            h.change(5000.0),
            Some(HASH_SETTLE_MS),
            "a new change arms a new timer"
        );
    }

    proptest! {
        /// Changes at any times, the timer run when asked: the hash is written only when the
        /// state has been still for HASH_SETTLE_MS, and once after the last change, on time.
        #[test]
        fn writes_come_only_after_the_state_settles_and_the_last_change_is_written(
            gaps in proptest::collection::vec(0.0f64..500.0, 1..80),
        ) {
            let mut h = HashSettle::default();
            let (mut t, mut last_change, mut writes, mut due) = (0.0, 0.0, Vec::new(), None::<f64>);
            let mut changes = vec![];
            for g in gaps {
                let next = t + g;
                while let Some(d) = due.filter(|d| *d <= next) {
                    due = match h.fire(d) {
                        Settled::Write => { writes.push(d); None }
                        Settled::Wait(ms) => { prop_assert!(ms > 0.0); Some(d + ms) }
                    };
                }
                t = next;
                last_change = t;
                changes.push(t);
                match h.change(t) {
                    Some(ms) => { prop_assert!(due.is_none()); due = Some(t + ms); }
                    None => prop_assert!(due.is_some()),
                }
            }
            while let Some(d) = due {
                due = match h.fire(d) {
                    Settled::Write => { writes.push(d); None }
                    Settled::Wait(ms) => Some(d + ms),
                };
            }
            let last_write = *writes.last().unwrap();
            prop_assert!((last_write - (last_change + HASH_SETTLE_MS)).abs() <= 1.0, "{writes:?}");
            for w in &writes {
                let before = changes.iter().copied().filter(|c| c <= w).fold(f64::MIN, f64::max);
                prop_assert!(w - before >= HASH_SETTLE_MS - 1.0, "written {w} only {} ms after a change", w - before);
            }
        }
    }
}

mod live_gate {
    use hcrg::ui::live_gate::LiveGate;
    use proptest::prelude::*;

    #[test]
    fn a_single_change_posts_at_once_and_a_drag_waits_for_the_answer_then_an_idle_moment() {
        let mut g = LiveGate::default();
        assert!(g.change(), "nothing in flight: post now");
        g.posted(1);
        assert!(!g.change(), "a move while 1 is solved waits");
        assert!(!g.change());
        assert!(g.answered(1), "the answer asks for an idle moment");
        assert!(!g.change(), "a move before the idle moment still waits");
        assert!(g.idle(), "at the idle moment the newest controls go");
        g.posted(2);
        assert!(!g.answered(1), "a stale answer changes nothing");
        assert!(g.busy());
        assert!(!g.answered(2), "nothing waits behind 2");
        assert!(!g.busy());
        assert!(g.change());
    }

    #[test]
    fn a_request_posted_outside_the_stream_is_waited_for_and_stands_for_the_waiting_change() {
        let mut g = LiveGate::default();
        g.posted(1);
        assert!(!g.change());
        g.posted(2); // a typed value or a reset, with the newest controls
        assert!(!g.answered(1), "1 answered: 2 is still in flight");
        assert!(
            !g.answered(2),
            "the change was posted with 2: nothing more to post"
        );
        let mut g = LiveGate::default();
        g.posted(1);
        assert!(!g.change());
        assert!(g.answered(1));
        g.posted(2); // posted before the idle moment came
        assert!(!g.idle(), "2 is in flight: the idle moment posts nothing");
        g.reset();
        assert!(
            !g.busy() && g.change(),
            "after a worker restart nothing is in flight"
        );
    }

    #[derive(Debug, Clone)]
    enum Ev {
        Change,
        Answer,
        Idle,
        Explicit,
    }

    fn ev() -> impl Strategy<Value = Ev> {
        prop_oneof![
            4 => Just(Ev::Change),
            2 => Just(Ev::Answer),
            2 => Just(Ev::Idle),
            1 => Just(Ev::Explicit),
        ]
    }

    proptest! {
        /// Any order of changes, answers (the worker answers the newest request it holds),
        /// idle moments and requests posted outside the stream: at most one stream request
        /// is posted while another is unanswered, and once everything is answered and idle
        /// the newest change has been posted.
        #[test]
        fn one_in_flight_and_the_newest_change_always_reaches_the_solver(evs in proptest::collection::vec(ev(), 1..120)) {
            let mut g = LiveGate::default();
            let (mut next_id, mut unanswered, mut idle_asked) = (0u64, None::<u64>, false);
            // The change number the newest posted request carries, and the newest change.
            let (mut change_no, mut posted_change) = (0u64, 0u64);
            let mut post = |g: &mut LiveGate, unanswered: &mut Option<u64>, posted_change: &mut u64, change_no: u64| {
                next_id += 1;
                g.posted(next_id);
                *unanswered = Some(next_id);
                *posted_change = change_no;
            };
            for e in evs {
                match e {
                    Ev::Change => {
                        change_no += 1;
                        if g.change() {
                            prop_assert!(unanswered.is_none(), "posted while {unanswered:?} is unanswered");
                            post(&mut g, &mut unanswered, &mut posted_change, change_no);
                        }
                    }
                    Ev::Explicit => post(&mut g, &mut unanswered, &mut posted_change, change_no),
                    Ev::Answer => {
                        if let Some(id) = unanswered.take() {
                            idle_asked |= g.answered(id);
                        }
                    }
                    Ev::Idle => {
                        if std::mem::take(&mut idle_asked) && g.idle() {
                            prop_assert!(unanswered.is_none());
                            post(&mut g, &mut unanswered, &mut posted_change, change_no);
                        }
                    }
                }
            }
            // Drain: answer and let idle moments come until nothing is asked.
            for _ in 0..4 {
                if let Some(id) = unanswered.take() {
                    idle_asked |= g.answered(id);
                }
                if std::mem::take(&mut idle_asked) && g.idle() {
                    post(&mut g, &mut unanswered, &mut posted_change, change_no);
                }
            }
            prop_assert!(unanswered.is_none() && !g.busy());
            prop_assert_eq!(posted_change, change_no, "the newest change was posted");
        }
    }
}
