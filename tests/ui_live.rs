//! The live panel's state machine, natively: drags through the gate, typed values, the
//! bearing link, stale answers, the jump line and the hash's debounce (examples and proptest).
#![cfg(not(target_arch = "wasm32"))]

use hcrg::model::{Control, Controls};
use hcrg::ui::inputs::TYPING_PAUSE_MS;
use hcrg::ui::live::{Effect, LiveOption, LivePanel, Msg, Status, LIVE_IDLE_WAIT_MS};
use hcrg::ui::url_state::{PageState, HASH_SETTLE_MS};
use proptest::prelude::*;

fn posts(fx: &[Effect]) -> Vec<(u64, Controls, bool)> {
    fx.iter()
        .filter_map(|e| match e {
            Effect::Post {
                id,
                controls,
                reset,
                ..
            } => Some((*id, *controls, *reset)),
            _ => None,
        })
        .collect()
}

fn slide(p: &mut LivePanel, control: Control, value: f64, now: f64) -> Vec<Effect> {
    p.update(Msg::Slide { control, value }, now)
}

#[test]
fn a_drag_keeps_one_request_in_flight_and_posts_the_newest_after_the_answer() {
    let mut p = LivePanel::default();
    let fx = slide(&mut p, Control::Omega, 1.1, 0.0);
    let first = posts(&fx);
    assert_eq!(first.len(), 1, "the first change goes at once");
    assert_eq!(first[0].1.omega, 1.1);
    assert!(fx.contains(&Effect::SyncNextFrame(vec![Control::Omega])));
    for (i, v) in [1.2, 1.3, 1.4].into_iter().enumerate() {
        let fx = slide(&mut p, Control::Omega, v, 10.0 * (i + 1) as f64);
        assert!(posts(&fx).is_empty(), "waits for the answer in flight");
    }
    let fx = p.update(Msg::Answered { id: first[0].0 }, 50.0);
    assert_eq!(
        fx,
        vec![Effect::WhenIdle {
            max_ms: LIVE_IDLE_WAIT_MS
        }]
    );
    let fx = p.update(Msg::Idle, 60.0);
    let next = posts(&fx);
    assert_eq!(next.len(), 1);
    assert_eq!(next[0].1.omega, 1.4, "the newest controls");
    assert!(next[0].0 > first[0].0);
    // Nothing waits now: the idle moment posts nothing more.
    let fx = p.update(Msg::Answered { id: next[0].0 }, 70.0);
    assert!(fx.is_empty());
}

#[test]
fn a_slider_value_outside_the_range_is_refused_beside_the_control() {
    let mut p = LivePanel::default();
    let fx = slide(&mut p, Control::B, -1.0, 0.0);
    assert!(posts(&fx).is_empty());
    assert!(matches!(
        &fx[..],
        [Effect::Message { control: Control::B, text }] if !text.is_empty()
    ));
    assert_eq!(p.state().controls.b, Controls::default().b);
}

#[test]
fn typed_text_is_checked_per_keystroke_and_applied_on_enter_blur_or_a_pause() {
    let mut p = LivePanel::default();
    let fx = p.update(
        Msg::Keystroke {
            control: Control::Omega,
            text: "0.9".into(),
        },
        0.0,
    );
    assert!(posts(&fx).is_empty(), "a keystroke never posts");
    assert!(fx.contains(&Effect::TypingTimer {
        control: Control::Omega,
        ms: TYPING_PAUSE_MS
    }));
    assert!(p.is_typing(Control::Omega));
    // Another keystroke 300 ms later: the first timer finds the pause not over yet.
    p.update(
        Msg::Keystroke {
            control: Control::Omega,
            text: "0.95".into(),
        },
        300.0,
    );
    let fx = p.update(
        Msg::TypingPause {
            control: Control::Omega,
        },
        TYPING_PAUSE_MS,
    );
    assert_eq!(
        fx,
        vec![Effect::TypingTimer {
            control: Control::Omega,
            ms: 300.0
        }]
    );
    let fx = p.update(
        Msg::TypingPause {
            control: Control::Omega,
        },
        300.0 + TYPING_PAUSE_MS,
    );
    let sent = posts(&fx);
    assert_eq!(sent.len(), 1);
    assert_eq!(sent[0].1.omega, 0.95);
    assert!(!p.is_typing(Control::Omega));
    assert!(
        fx.contains(&Effect::Sync {
            control: Control::Omega,
            number_too: false
        }),
        "the box keeps what was typed"
    );
    // Enter applies at once; a bad text is refused with its message, nothing posted.
    p.update(
        Msg::Keystroke {
            control: Control::Zeta,
            text: "abc".into(),
        },
        2000.0,
    );
    let fx = p.update(
        Msg::TypedDone {
            control: Control::Zeta,
            blur: false,
        },
        2010.0,
    );
    assert!(posts(&fx).is_empty());
    assert!(fx.contains(&Effect::Status(Status::NotApplied(Control::Zeta))));
    // Blur with nothing typed does nothing.
    assert!(p
        .update(
            Msg::TypedDone {
                control: Control::Fe,
                blur: true
            },
            2020.0
        )
        .is_empty());
}

#[test]
fn the_second_bearing_follows_the_first_until_set_apart() {
    let mut p = LivePanel::default();
    let fx = slide(&mut p, Control::Bearing1, 2.0, 0.0);
    assert_eq!(p.state().controls.bearing2, 2.0);
    assert!(fx.contains(&Effect::SyncNextFrame(vec![
        Control::Bearing1,
        Control::Bearing2
    ])));
    p.update(
        Msg::Option {
            option: LiveOption::Apart,
            on: true,
        },
        10.0,
    );
    slide(&mut p, Control::Bearing1, 3.0, 20.0);
    assert_eq!(
        (p.state().controls.bearing1, p.state().controls.bearing2),
        (3.0, 2.0)
    );
    // Linking them again brings b̄₂ to b̄₁ and solves it.
    let fx = p.update(
        Msg::Option {
            option: LiveOption::Apart,
            on: false,
        },
        30.0,
    );
    assert_eq!(p.state().controls.bearing2, 3.0);
    assert_eq!(posts(&fx).len(), 1);
    assert!(fx.contains(&Effect::ShowLink));
}

#[test]
fn answers_from_before_a_restart_or_older_than_the_screen_are_stale() {
    let mut p = LivePanel::default();
    let a = posts(&slide(&mut p, Control::Omega, 1.2, 0.0))[0].0;
    let fx = p.update(Msg::Solve { from_rest: true }, 10.0);
    assert!(fx.contains(&Effect::ClearJump));
    assert!(fx.contains(&Effect::Status(Status::Restarting)));
    let r = posts(&fx);
    assert!(r[0].2, "from rest");
    assert!(!p.accept(a), "issued before the restart");
    assert!(p.accept(r[0].0));
    assert!(!p.accept(r[0].0), "already on screen");
    // Ids issued for other requests are shared and increase.
    let other = p.issue_id();
    assert!(other > r[0].0);
    assert_eq!(p.last_id(), other);
}

#[test]
fn a_branch_change_is_named_but_not_across_a_restart() {
    let mut p = LivePanel::default();
    let a = posts(&slide(&mut p, Control::Omega, 0.99, 0.0))[0].0;
    assert!(p
        .update(
            Msg::Drawn {
                id: a,
                range: (4.25, 5.08),
                omega: 0.99
            },
            1.0
        )
        .is_empty());
    let b = p.issue_id();
    let fx = p.update(
        Msg::Drawn {
            id: b,
            range: (1.47, 6.64),
            omega: 1.0,
        },
        2.0,
    );
    assert!(
        matches!(&fx[..], [Effect::Jump { count: 1, text }] if text.starts_with("jump at Ω = 1"))
    );
    let r = posts(&p.update(Msg::Solve { from_rest: true }, 3.0))[0].0;
    let fx = p.update(
        Msg::Drawn {
            id: r,
            range: (4.25, 5.08),
            omega: 1.0,
        },
        4.0,
    );
    assert!(fx.is_empty(), "the range before a restart is not compared");
}

#[test]
fn the_hash_is_written_once_a_drag_settles() {
    let mut p = LivePanel::default();
    let fx = slide(&mut p, Control::Omega, 1.1, 0.0);
    assert!(fx.contains(&Effect::HashTimer { ms: HASH_SETTLE_MS }));
    let fx = slide(&mut p, Control::Omega, 1.2, 100.0);
    assert!(!fx.iter().any(|e| matches!(e, Effect::HashTimer { .. })));
    assert_eq!(
        p.update(Msg::HashTimer, HASH_SETTLE_MS),
        vec![Effect::HashTimer { ms: 100.0 }]
    );
    assert_eq!(
        p.update(Msg::HashTimer, 100.0 + HASH_SETTLE_MS),
        vec![Effect::WriteHash]
    );
}

#[test]
fn defaults_keep_the_view_and_units_and_restart_from_rest() {
    let mut p = LivePanel::new(PageState {
        view: hcrg::ui::url_state::View::Projector,
        ..PageState::default()
    });
    slide(&mut p, Control::B, 2.0, 0.0);
    let fx = p.update(Msg::Defaults, 10.0);
    assert_eq!(p.state().controls, Controls::default());
    assert_eq!(p.state().view, hcrg::ui::url_state::View::Projector);
    assert!(fx.contains(&Effect::SyncAll));
    assert!(posts(&fx)[0].2);
}

#[test]
fn settings_change_the_page_wide_options_but_never_the_controls() {
    let mut p = LivePanel::default();
    p.settings(|s| {
        s.power_kw = 100.0;
        s.controls.omega = 2.5;
        s.apart = true;
    });
    assert_eq!(p.state().power_kw, 100.0);
    assert_eq!(p.state().controls, Controls::default());
    assert!(!p.state().apart);
}

#[test]
fn hold_axes_numbers_each_hold() {
    let mut p = LivePanel::default();
    let a = p.update(Msg::HoldAxes(true), 0.0);
    let b = p.update(Msg::HoldAxes(false), 1.0);
    let c = p.update(Msg::HoldAxes(true), 2.0);
    assert_eq!(a, vec![Effect::Hold(Some(1))]);
    assert_eq!(b, vec![Effect::Hold(None)]);
    assert_eq!(c, vec![Effect::Hold(Some(3))]);
    assert_eq!(p.hold(), Some(3));
}

/// One user or worker event, for the proptest.
#[derive(Debug, Clone)]
enum Step {
    Slide(usize, f64),
    Type(usize, f64),
    Apart(bool),
    AnswerNewest,
    Idle,
    Reset,
}

fn step() -> impl Strategy<Value = Step> {
    prop_oneof![
        4 => (0..6usize, 0.0..3.0f64).prop_map(|(c, v)| Step::Slide(c, v)),
        2 => (0..6usize, 0.0..3.0f64).prop_map(|(c, v)| Step::Type(c, v)),
        1 => any::<bool>().prop_map(Step::Apart),
        3 => Just(Step::AnswerNewest),
        2 => Just(Step::Idle),
        1 => Just(Step::Reset),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, failure_persistence: None, ..ProptestConfig::default() })]

    /// Over any sequence of drags, typed values, link changes, answers and restarts: ids only
    /// increase, a drag never has two requests in flight, b̄₂ = b̄₁ whenever linked, and once
    /// the solver has answered and the page was idle the newest controls have been posted.
    #[test]
    fn the_live_panel_keeps_its_rules(steps in prop::collection::vec(step(), 1..60)) {
        let mut p = LivePanel::default();
        let mut now = 0.0;
        let mut last_id = 0;
        let mut in_flight: Option<u64> = None;
        let mut last_posted: Option<Controls> = None;
        for s in steps {
            now += 7.0;
            let fx = match s {
                Step::Slide(c, v) => slide(&mut p, Control::ALL[c], v, now),
                Step::Type(c, v) => {
                    let control = Control::ALL[c];
                    p.update(Msg::Keystroke { control, text: format!("{v}") }, now);
                    p.update(Msg::TypedDone { control, blur: true }, now)
                }
                Step::Apart(on) => p.update(Msg::Option { option: LiveOption::Apart, on }, now),
                Step::AnswerNewest => match in_flight.take() {
                    Some(id) => p.update(Msg::Answered { id }, now),
                    None => Vec::new(),
                },
                Step::Idle => p.update(Msg::Idle, now),
                Step::Reset => p.update(Msg::Solve { from_rest: true }, now),
            };
            let streamed = matches!(s, Step::Slide(..) | Step::Type(..) | Step::Idle);
            for (id, controls, _) in posts(&fx) {
                prop_assert!(id > last_id);
                if streamed {
                    prop_assert!(in_flight.is_none(), "two requests of a stream in flight");
                }
                last_id = id;
                in_flight = Some(id);
                last_posted = Some(controls);
            }
            let c = p.state().controls;
            if !p.state().apart {
                prop_assert_eq!(c.bearing2, c.bearing1);
            }
            for control in Control::ALL {
                prop_assert!(control.check(c.get(control)).is_ok());
            }
        }
        // Drain: answer what is in flight, then the idle moment.
        if let Some(id) = in_flight {
            p.update(Msg::Answered { id }, now + 1.0);
        }
        for (_, controls, _) in posts(&p.update(Msg::Idle, now + 2.0)) {
            last_posted = Some(controls);
        }
        if let Some(c) = last_posted {
            prop_assert_eq!(c, p.state().controls, "the newest controls were posted");
        }
    }
}
