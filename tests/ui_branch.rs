//! The orbit-continuation panel's state machine (`ui::branch_panel`) on a real run of the
//! Fig. 4 jump range: what it posts, what it shows, which orbits it names at a value, and
//! that a picked orbit is what the live panel and the phase portrait then show (checked by
//! the live solver and by plain integration, not by the panel's own numbers).

use hcrg::analysis::events::EventKind;
use hcrg::analysis::gear_branch::{orbit_branches, BranchField, BranchResult, BranchSpec};
use hcrg::analysis::live::LiveSolver;
use hcrg::analysis::sweep::SweepParam;
use hcrg::analysis::Window;
use hcrg::model::{Controls, GearPairParams};
use hcrg::protocol::{serve, Request, Response};
use hcrg::ui::branch_panel::{
    from_hash, param_value, spec_of_form, BranchPanel, BranchQuantity, Effect, Msg, Phase,
};
use hcrg::ui::sweep::group_labels;
use hcrg::ui::sweep_panel::Form;

fn jump_spec() -> BranchSpec {
    BranchSpec::new(SweepParam::Omega, 0.85, 1.1)
}

fn jump_result() -> BranchResult {
    orbit_branches(
        &GearPairParams::paper(),
        &Controls::default(),
        &Window::default(),
        &jump_spec(),
    )
    .unwrap()
}

/// A panel that ran the jump range and got its answer.
fn done_panel() -> (BranchPanel, BranchResult) {
    let mut p = BranchPanel::new(100);
    let w = Window::default();
    let fx = run_jump(&mut p, 0.0);
    let id = posted_id(&fx).expect("a branch request");
    let r = jump_result();
    p.update(
        Msg::Answer {
            id,
            result: r.clone(),
        },
        &w,
        400.0,
    );
    (p, r)
}

/// The panel's effects of running the jump range at `now_ms`.
fn run_jump(p: &mut BranchPanel, now_ms: f64) -> Vec<Effect> {
    let msg = Msg::Run {
        spec: jump_spec(),
        base: Controls::default(),
    };
    p.update(msg, &Window::default(), now_ms)
}

fn posted_id(fx: &[Effect]) -> Option<u64> {
    fx.iter().find_map(|e| match e {
        Effect::Post(Request::Branch { id, .. } | Request::Orbit { id, .. }) => Some(*id),
        _ => None,
    })
}

#[test]
fn a_run_posts_one_request_and_shows_only_its_own_answer() {
    let mut p = BranchPanel::new(7);
    let w = Window::default();
    assert_eq!(p.phase(), Phase::Idle);
    assert_eq!(p.status(0.0).state, "idle");
    let fx = run_jump(&mut p, 0.0);
    let id = posted_id(&fx).unwrap();
    assert!(id > 7);
    assert!(fx.contains(&Effect::WriteHash));
    let s = p.status(250.0);
    assert_eq!((s.state, s.can_cancel), ("running", true));
    // An answer to another id (an older run) is not this run's.
    let r = jump_result();
    p.update(
        Msg::Answer {
            id: id + 5,
            result: r.clone(),
        },
        &w,
        300.0,
    );
    assert_eq!(p.phase(), Phase::Running);
    let fx = p.update(
        Msg::Answer {
            id,
            result: r.clone(),
        },
        &w,
        600.0,
    );
    assert!(fx.contains(&Effect::Redraw));
    let s = p.status(700.0);
    assert_eq!(s.state, "done");
    assert_eq!(s.points, r.rows.len());
    assert_eq!(s.unstable, r.rows.iter().filter(|r| !r.stable).count());
    assert!(s.unstable > 0, "the S-curve's middle is unstable");
    assert!(!s.can_cancel);
}

#[test]
fn cancel_stops_the_worker_and_a_late_answer_is_dropped() {
    let mut p = BranchPanel::new(0);
    let w = Window::default();
    let fx = run_jump(&mut p, 0.0);
    let id = posted_id(&fx).unwrap();
    let fx = p.update(Msg::Cancel, &w, 10.0);
    assert!(fx.contains(&Effect::StopWorker));
    assert_eq!(p.status(20.0).state, "cancelled");
    p.update(
        Msg::Answer {
            id,
            result: jump_result(),
        },
        &w,
        30.0,
    );
    assert_eq!(p.phase(), Phase::Cancelled);
    assert!(p.shown().is_none());
    // Cancel with nothing running does nothing.
    assert!(p.update(Msg::Cancel, &w, 40.0).is_empty());
}

#[test]
fn a_refusal_keeps_the_last_good_branches_and_names_the_field() {
    let (mut p, r) = done_panel();
    let w = Window::default();
    let fx = p.update(
        Msg::Run {
            spec: BranchSpec::new(SweepParam::Omega, 2.0, 2.5),
            base: Controls::default(),
        },
        &w,
        1000.0,
    );
    let id = posted_id(&fx).unwrap();
    p.update(
        Msg::Refused {
            id,
            field: Some(BranchField::From),
            message: "no periodic orbit at Ω = 2.0 (chaotic)".into(),
        },
        &w,
        1100.0,
    );
    let s = p.status(1200.0);
    assert_eq!(s.state, "done");
    assert_eq!(s.points, r.rows.len());
    assert_eq!(s.invalid, Some(BranchField::From));
    assert!(s.message.contains("no periodic orbit"), "{}", s.message);
}

/// The stretches cover every row once (plus the shared joins), alternate stability along a
/// branch, and the jump range has an unstable stretch between two stable ones.
#[test]
fn stretches_split_the_branch_where_its_stability_changes() {
    let (p, r) = done_panel();
    let st = p.stretches();
    let joins = st.windows(2).filter(|w| w[0].branch == w[1].branch).count();
    let drawn: usize = st.iter().map(|s| s.points.len()).sum();
    assert_eq!(drawn, r.rows.len() + joins);
    for w in st.windows(2).filter(|w| w[0].branch == w[1].branch) {
        assert_ne!(w[0].stable, w[1].stable);
        assert_eq!(w[0].points.last(), w[1].points.first(), "unbroken curve");
    }
    let first: Vec<bool> = st
        .iter()
        .filter(|s| s.branch == 1)
        .map(|s| s.stable)
        .collect();
    assert!(first.len() >= 3, "{first:?}");
    assert!(first[0] && !first[1] && first[2], "{first:?}");
}

/// At Ω = 0.95 (between the folds at 0.9027 and 1.0008) the panel names two stable period-1
/// orbits; the live solver started on each one's section state stays on it (its u range is
/// the branch's), so a click on either shows that orbit. At 0.85 there is one.
#[test]
fn two_stable_orbits_coexist_inside_the_jump_range_and_the_live_panel_shows_either() {
    let (p, r) = done_panel();
    let at = |omega: f64| Controls {
        omega,
        ..Controls::default()
    };
    assert_eq!(p.coexisting(&at(0.85)).len(), 1);
    let both = p.coexisting(&at(0.95));
    assert_eq!(both.len(), 2, "{both:?}");
    assert!(both.iter().all(|o| o.period == 1));
    let (lo, hi) = (both[0].u.1.min(both[1].u.1), both[0].u.1.max(both[1].u.1));
    assert!(
        hi - lo > 0.5,
        "a small and a large orbit: u max {lo} and {hi}"
    );
    // Pick the stable row nearest Ω = 0.95 on each stable stretch and run the live solver.
    let w = Window::default();
    let mut seen = Vec::new();
    for (i, row) in r.rows.iter().enumerate() {
        if !row.stable || (row.value - 0.95).abs() > 0.004 {
            continue;
        }
        if seen.iter().any(|u: &f64| (u - row.u_max).abs() < 0.05) {
            continue;
        }
        seen.push(row.u_max);
        let mut panel = p.clone();
        let fx = panel.update(Msg::Pick { row: i }, &w, 0.0);
        let (controls, state) = fx
            .iter()
            .find_map(|e| match e {
                Effect::LiveOnOrbit { controls, state } => Some((*controls, *state)),
                _ => None,
            })
            .expect("a stable pick starts the live panel on the orbit");
        assert_eq!(param_value(SweepParam::Omega, &controls), Some(row.value));
        let mut live = LiveSolver::new(GearPairParams::paper());
        let snap = live.solve_from(&controls, &w, true, Some(state)).unwrap();
        let s = &snap.summary;
        assert_eq!(s.period, Some(1));
        assert!(
            (s.u_max - row.u_max).abs() < 1e-3 && (s.u_min - row.u_min).abs() < 1e-3,
            "live u {}..{} vs branch {}..{}",
            s.u_min,
            s.u_max,
            row.u_min,
            row.u_max
        );
        // The read-out names the other orbit, not this one.
        let others = p.others(&controls, (s.u_min, s.u_max));
        assert_eq!(others.len(), 1, "{others:?}");
        assert!((others[0].u.1 - s.u_max).abs() > 0.5);
    }
    assert_eq!(seen.len(), 2, "both stable orbits picked: {seen:?}");
}

/// A picked unstable point asks its worker for its orbit; the orbit served closes on itself
/// after one period (≤ 1e-9 in u and u′): it is a periodic orbit, although no run reaches it.
#[test]
fn an_unstable_pick_draws_a_closed_orbit_that_running_does_not_reach() {
    let (mut p, r) = done_panel();
    let w = Window::default();
    let i = r
        .rows
        .iter()
        .position(|row| !row.stable && (row.value - 0.95).abs() < 0.01)
        .expect("an unstable orbit near Ω = 0.95");
    let fx = p.update(Msg::Pick { row: i }, &w, 0.0);
    assert!(fx
        .iter()
        .any(|e| matches!(e, Effect::SetLive(c) if c.omega == r.rows[i].value)));
    let request = fx
        .iter()
        .find_map(|e| match e {
            Effect::Post(q @ Request::Orbit { .. }) => Some(q.clone()),
            _ => None,
        })
        .expect("an orbit request");
    let id = posted_id(&fx).unwrap();
    let mut live = LiveSolver::new(GearPairParams::paper());
    let Response::Orbit { id: got, u, du } = serve(&mut live, &request) else {
        panic!("not an orbit");
    };
    assert_eq!(got, id);
    let n = u.len();
    assert_eq!(n, Window::default().steps_per_period as usize + 1);
    assert!((u[n - 1] - u[0]).abs() <= 1e-9 && (du[n - 1] - du[0]).abs() <= 1e-9);
    assert!(p.status(0.0).picked.contains("cannot be reached"));
    let fx = p.update(Msg::Orbit { id, u, du }, &w, 10.0);
    assert!(fx.contains(&Effect::Ghost));
    assert!(p.picked().unwrap().orbit.is_some());
    // Moving the live panel away drops the drawn orbit.
    let away = Controls {
        omega: 0.97,
        ..Controls::default()
    };
    let fx = p.update(Msg::LiveControls(away), &w, 20.0);
    assert!(fx.contains(&Effect::Ghost));
    assert!(p.picked().is_none());
    // And the live solver from that unstable state leaves it: the rest of the window is on
    // one of the stable orbits, whose u range differs from the unstable one's.
    let controls = SweepParam::Omega.apply(&Controls::default(), r.rows[i].value);
    let snap = LiveSolver::new(GearPairParams::paper())
        .solve_from(&controls, &w, true, Some(r.rows[i].state))
        .unwrap();
    assert!((snap.summary.u_max - r.rows[i].u_max).abs() > 0.05);
}

#[test]
fn events_and_their_marks_sit_on_their_branch() {
    let (p, r) = done_panel();
    let ev = p.events();
    assert_eq!(ev.len(), r.events.len());
    let folds: Vec<_> = ev.iter().filter(|e| e.0 == EventKind::Fold).collect();
    assert_eq!(folds.len(), 2);
    assert!(folds.iter().all(|e| e.2.starts_with("SN fold at Ω = ")));
    let marks = p.event_marks();
    assert_eq!(marks.len(), r.events.len());
    for (m, e) in marks.iter().zip(&r.events) {
        assert_eq!(m.1, e.value);
        let on_branch = r
            .rows
            .iter()
            .filter(|row| row.branch == e.branch)
            .any(|row| row.u_max == m.2);
        assert!(on_branch);
    }
}

#[test]
fn the_quantity_changes_what_is_drawn_and_the_link_keeps_it() {
    let (mut p, r) = done_panel();
    let w = Window::default();
    let fx = p.update(Msg::Quantity(BranchQuantity::DtePp), &w, 0.0);
    assert!(fx.contains(&Effect::Redraw) && fx.contains(&Effect::WriteHash));
    let st = p.stretches();
    assert_eq!(st[0].points[0].1, r.rows[0].u_max - r.rows[0].u_min);
    let h = p.hash();
    assert_eq!(h, "&bp=omega&bf=0.85&bt=1.1&bq=dte_pp");
    let (link, notices) = from_hash(&format!("#omega=1{h}"), &Controls::default());
    assert!(notices.is_empty(), "{notices:?}");
    let link = link.unwrap();
    assert_eq!(link.spec(), jump_spec());
    assert_eq!(link.quantity, BranchQuantity::DtePp);
    for q in BranchQuantity::ALL {
        assert_eq!(BranchQuantity::from_key(q.key()), Some(q));
    }
}

#[test]
fn a_broken_link_drops_the_run_with_a_notice() {
    let base = Controls::default();
    for bad in [
        "#bp=teeth&bf=1&bt=2",
        "#bp=addendum&bf=1&bt=1.2",
        "#bp=omega&bf=x&bt=2",
        "#bp=omega&bf=2&bt=1",
        "#bp=omega&bf=0.9&bt=1&bq=speed",
        "#bp=zeta&bf=0.1&bt=9",
    ] {
        let (link, notices) = from_hash(bad, &base);
        assert!(link.is_none(), "{bad}");
        assert_eq!(notices.len(), 1, "{bad}: {notices:?}");
    }
    assert_eq!(from_hash("#omega=1", &base), (None, Vec::new()));
}

#[test]
fn the_form_names_the_range_box_at_fault() {
    let base = Controls::default();
    let form = |from: &str, to: &str| Form {
        param: "omega".into(),
        from: from.into(),
        to: to.into(),
        ..Form::default()
    };
    assert_eq!(spec_of_form(&form("0.85", "1.1"), &base), Ok(jump_spec()));
    assert_eq!(spec_of_form(&form("0,85", "1,1"), &base), Ok(jump_spec()));
    assert_eq!(
        spec_of_form(&form("abc", "1.1"), &base).unwrap_err().0,
        BranchField::From
    );
    assert_eq!(
        spec_of_form(&form("1.1", "0.9"), &base).unwrap_err().0,
        BranchField::To
    );
    assert_eq!(
        spec_of_form(&form("0.9", "NaN"), &base).unwrap_err().0,
        BranchField::To
    );
    assert_eq!(
        spec_of_form(&form("-1", "1"), &base).unwrap_err().0,
        BranchField::From
    );
}

#[test]
fn overlapping_labels_are_grouped_not_stacked() {
    let marks = [
        (100.0, EventKind::ChaosOnset),
        (104.0, EventKind::ChaosOnset),
        (300.0, EventKind::Fold),
        (108.0, EventKind::ChaosOnset),
        (310.0, EventKind::PeriodDoubling),
        (500.0, EventKind::Grazing),
    ];
    let g = group_labels(&marks, 30.0);
    let texts: Vec<&str> = g.iter().map(|g| g.text.as_str()).collect();
    assert_eq!(texts, ["CH ×3", "SN/PD ×2", "GR"]);
    assert_eq!(g[0].members, [0, 1, 3]);
    assert_eq!(g[0].x, 104.0);
    // Labels never closer than the width: the groups' first marks are at least that far apart.
    for w in g.windows(2) {
        assert!(marks[w[1].members[0]].0 - marks[w[0].members[0]].0 >= 30.0);
    }
}

#[test]
fn a_new_pair_runs_the_same_continuation_again() {
    let (mut p, _) = done_panel();
    let w = Window::default();
    let fx = p.update(Msg::PairChanged, &w, 0.0);
    let id = posted_id(&fx).expect("the run again");
    assert!(fx.contains(&Effect::Redraw));
    assert!(!fx.contains(&Effect::StopWorker), "nothing was running");
    assert!(p.shown().is_none());
    assert_eq!(p.phase(), Phase::Running);
    assert!(p.hash().contains("bf=0.85&bt=1.1"));
    // While running: the worker stops and the run starts once more.
    let fx = p.update(Msg::PairChanged, &w, 1.0);
    assert!(fx.contains(&Effect::StopWorker));
    assert!(posted_id(&fx).is_some_and(|n| n > id));
    // With nothing shown or running, nothing happens.
    let mut idle = BranchPanel::new(0);
    assert!(idle.update(Msg::PairChanged, &w, 0.0).is_empty());
}
