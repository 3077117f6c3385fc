//! The guided tours (stories), natively: the story table is well formed (steps,
//! actions within the controls' ranges, presets that exist, pointed-at ids that are on the
//! page), every (story, step) goes through the URL and back, a broken step is clamped with a
//! notice, the panel's state machine, and the science each step's text claims, checked
//! against the library (the motion from rest, the contact regime, continuations up and down).
#![cfg(not(target_arch = "wasm32"))]

use hcrg::analysis::impact::ImpactRegime;
use hcrg::analysis::point::analyse;
use hcrg::analysis::sweep::{Direction, SweepParam, SweepSpec};
use hcrg::analysis::Window;
use hcrg::model::{Control, Controls, GearPairParams, GearSystem, REST};
use hcrg::presets::preset;
use hcrg::ui::controls::SPECS;
use hcrg::ui::stories::{
    already_shown, controls_of, link_of, Action, Claim, Effect, Msg, Point, StoryLink, StoryPanel,
    Target, View, DIAGRAM_ID, STORIES,
};
use hcrg::ui::url_state::{Extras, Link, SweepLink};
use proptest::prelude::*;
use rayon::prelude::*;

#[path = "support/continuation.rs"]
mod continuation;
use continuation::omega_branch;

// ---------------------------------------------------------------- the table

/// The ids the page has: those written in index.html and the control rows built from
/// `ui::controls::SPECS` (`{id}` the slider, `{id}-row` its row).
fn page_ids() -> Vec<String> {
    let html = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/index.html"))
        .expect("index.html");
    let mut ids: Vec<String> = html
        .split("id=\"")
        .skip(1)
        .filter_map(|rest| rest.split('"').next().map(str::to_string))
        .collect();
    for s in &SPECS {
        ids.push(s.id.to_string());
        ids.push(format!("{}-row", s.id));
    }
    ids
}

/// Sentences of a text (a full stop followed by a space or the end; "Fig. 7b" is no end).
fn sentences(text: &str) -> usize {
    let t = text
        .replace("Fig. ", "Fig ")
        .replace("Sect. ", "Sect ")
        .replace("Eq. ", "Eq ");
    t.matches(". ").count()
        + t.matches("? ").count()
        + usize::from(t.trim_end().ends_with(['.', '?', ':']))
}

/// Why `action` is not one the page can carry out, if it is not.
fn action_error(action: &Action) -> Option<String> {
    let set = match *action {
        Action::Keep => return None,
        Action::Live { set, .. } | Action::Sweep { set, .. } => set,
        Action::Branch { set, from, to, .. } => {
            if from.partial_cmp(&to) != Some(std::cmp::Ordering::Less) {
                return Some(format!("branch range {from}..{to}"));
            }
            set
        }
        Action::Preset(id) => {
            return preset(id).is_none().then(|| format!("no preset {id}"));
        }
    };
    for &(c, v) in set {
        if let Err(e) = c.check(v) {
            return Some(e.message());
        }
    }
    let has = |c: Control| set.iter().any(|&(k, _)| k == c);
    if has(Control::Bearing1) != has(Control::Bearing2) {
        return Some("b̄₁ and b̄₂ must change together (the page links them)".into());
    }
    if let Some(spec) = action.sweep_spec() {
        if let Err(e) = spec.validate(&controls_of(set)) {
            return Some(format!("sweep {}: {}", e.field, e.message));
        }
    }
    None
}

/// The tours are data (`src/ui/stories/stories.json`, included in the build): it parses into
/// the five stories of the paper's findings in its order, then the basins' story, with their
/// steps.
#[test]
fn the_tours_data_parses_into_the_stories_and_their_steps() {
    let got: Vec<(&str, usize)> = STORIES.iter().map(|s| (s.id, s.steps.len())).collect();
    assert_eq!(
        got,
        [
            ("jump", 6),
            ("hopf", 4),
            ("doubling", 5),
            ("backlash", 5),
            ("bearing", 4),
            ("basin", 4)
        ]
    );
    let first = &STORIES[0].steps[0];
    assert!(first
        .text
        .starts_with("Hold axes is on: the live charts keep their ranges"));
    assert_eq!(
        first.action,
        Action::Live {
            set: &[(Control::Omega, 0.88)],
            from_rest: true,
            hold: Some(true),
        }
    );
    let both = &STORIES[4].steps[1];
    assert_eq!(
        both.predict.map(|p| p.then),
        Some(Action::Live {
            set: &[
                (Control::Omega, 1.283),
                (Control::Bearing1, 3.0),
                (Control::Bearing2, 3.0)
            ],
            from_rest: false,
            hold: None,
        })
    );
    // One table: every read sees the same parsed stories.
    assert!(std::ptr::eq(STORIES.all(), &*STORIES));
}

#[test]
fn at_least_five_stories_each_of_at_least_three_steps_with_unique_ids() {
    assert!(STORIES.len() >= 5, "{} stories", STORIES.len());
    let mut ids: Vec<&str> = STORIES.iter().map(|s| s.id).collect();
    ids.sort_unstable();
    ids.dedup();
    assert_eq!(ids.len(), STORIES.len(), "story ids repeat");
    for s in STORIES {
        assert!(s.steps.len() >= 3, "{}: {} steps", s.id, s.steps.len());
        assert!(
            s.id.chars().all(|c| c.is_ascii_lowercase()),
            "{}: ids are plain words in the URL",
            s.id
        );
        // Predict-then-reveal where it helps: every story asks at least once.
        assert!(
            s.steps.iter().any(|st| st.predict.is_some()),
            "{}: nothing to predict",
            s.id
        );
        for (i, st) in s.steps.iter().enumerate() {
            let n = sentences(st.text);
            assert!(
                (1..=3).contains(&n),
                "{} step {}: {n} sentences",
                s.id,
                i + 1
            );
            if let Some(p) = &st.predict {
                assert!(p.question.ends_with('?'), "{} step {}", s.id, i + 1);
                let n = sentences(p.reveal);
                assert!(
                    (1..=3).contains(&n),
                    "{} step {} reveal: {n} sentences",
                    s.id,
                    i + 1
                );
            }
        }
    }
}

#[test]
fn every_action_is_valid_and_every_pointed_id_is_on_the_page() {
    let ids = page_ids();
    for s in STORIES {
        for (i, st) in s.steps.iter().enumerate() {
            let at = format!("{} step {}", s.id, i + 1);
            assert_eq!(action_error(&st.action), None, "{at}");
            if let Some(p) = &st.predict {
                assert_eq!(action_error(&p.then), None, "{at} reveal");
            }
            let id = st.point_at.element_id();
            assert!(
                ids.iter().any(|i| i == id),
                "{at}: #{id} is not on the page"
            );
            assert!(!st.point_at.label.is_empty(), "{at}: callout without words");
        }
    }
}

/// A step pointing at the diagram runs that diagram itself (a link to the step shows it), and
/// the point lies inside the sweep's range.
#[test]
fn diagram_points_lie_on_the_steps_own_sweep() {
    for s in STORIES {
        for (i, st) in s.steps.iter().enumerate() {
            let Target::Diagram { x, .. } = st.point_at.target else {
                continue;
            };
            let spec = st.action.sweep_spec().unwrap_or_else(|| {
                panic!(
                    "{} step {}: points at the diagram without a sweep",
                    s.id,
                    i + 1
                )
            });
            let (lo, hi) = (spec.from.min(spec.to), spec.from.max(spec.to));
            assert!(
                lo < x && x < hi,
                "{} step {}: x = {x} outside [{lo}, {hi}]",
                s.id,
                i + 1
            );
        }
    }
    assert_eq!(DIAGRAM_ID, "bifurcation");
}

// ---------------------------------------------------------------- the URL

#[test]
fn every_story_and_step_round_trips_through_the_url() {
    for s in STORIES {
        for step in 1..=s.steps.len() {
            let link = Link {
                story: Some(StoryLink { story: s.id, step }),
                ..Link::default()
            };
            let hash = link.to_hash();
            assert!(
                hash.contains(&format!("&story={}&step={step}", s.id)),
                "{hash}"
            );
            let (back, notices) = Link::parse(&hash);
            assert!(notices.is_empty(), "{hash}: {notices:?}");
            assert_eq!(back, link, "{hash}");
            // The panel opened from that link is at that step and writes the same link.
            let mut panel = StoryPanel::default();
            let fx = panel.update(Msg::FromLink(back.story));
            assert_eq!(panel.link(), back.story);
            assert!(fx.contains(&Effect::WriteHash) && fx.contains(&Effect::Render));
            let View::Step(v) = panel.view() else {
                panic!("not on a step")
            };
            assert_eq!((v.story.id, v.number), (s.id, step));
        }
    }
}

#[test]
fn a_step_out_of_range_is_clamped_with_a_notice() {
    let last = STORIES[0].steps.len();
    let id = STORIES[0].id;
    let parse = |h: &str| Link::parse(h);
    let (l, n) = parse(&format!("#story={id}&step=99"));
    assert_eq!(
        l.story,
        Some(StoryLink {
            story: id,
            step: last
        })
    );
    assert_eq!(n.len(), 1, "{n:?}");
    assert!(n[0].contains(&format!("has {last} steps")), "{n:?}");
    for bad in ["0", "-1", "abc", "2.5", ""] {
        let (l, n) = parse(&format!("#story={id}&step={bad}"));
        assert_eq!(
            l.story,
            Some(StoryLink { story: id, step: 1 }),
            "step={bad}"
        );
        assert_eq!(n.len(), 1, "step={bad}: {n:?}");
    }
    // No step: the first, silently.
    let (l, n) = parse(&format!("#story={id}"));
    assert_eq!(
        (l.story, n.len()),
        (Some(StoryLink { story: id, step: 1 }), 0)
    );
    // An unknown story and a step without one: dropped, with a notice.
    let (l, n) = parse("#story=nonesuch&step=2");
    assert_eq!((l.story, n.len()), (None, 1), "{n:?}");
    let (l, n) = parse("#step=2");
    assert_eq!((l.story, n.len()), (None, 1), "{n:?}");
    // The rest of the link is unaffected by the story's keys.
    let (l, n) = parse(&format!("#omega=1.3&story={id}&step=2&b=2"));
    assert!(n.is_empty(), "{n:?}");
    assert_eq!((l.page.controls.omega, l.page.controls.b), (1.3, 2.0));
    // link_of is the one place of these rules.
    assert_eq!(
        link_of(Some(id), Some("3")).0,
        Some(StoryLink {
            story: id,
            step: 3.min(last)
        })
    );
}

fn storylike() -> impl Strategy<Value = String> {
    let key = prop::sample::select(vec!["story", "step", "omega", "b", "sp", "preset", "x"]);
    let value = prop_oneof![
        prop::sample::select(STORIES.iter().map(|s| s.id.to_string()).collect::<Vec<_>>()),
        (0i64..12).prop_map(|v| v.to_string()),
        any::<i64>().prop_map(|v| v.to_string()),
        "[^&#]{0,10}",
    ];
    prop::collection::vec((key, value), 0..8).prop_map(|pairs| {
        let body: Vec<String> = pairs.iter().map(|(k, v)| format!("{k}={v}")).collect();
        format!("#{}", body.join("&"))
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    /// Any story-like hash gives a valid story link (a known story, a step in its range) or
    /// none with a notice for what was dropped, and what the page writes reads back to itself.
    #[test]
    fn story_links_give_a_valid_step_or_a_notice(hash in storylike()) {
        let (link, notices) = Link::parse(&hash);
        if let Some(l) = link.story {
            let s = STORIES.iter().find(|s| s.id == l.story).expect("a known story");
            prop_assert!((1..=s.steps.len()).contains(&l.step));
        } else {
            let keyed = hash
                .trim_start_matches('#')
                .split('&')
                .any(|p| p.starts_with("story=") || p.starts_with("step="));
            prop_assert!(!keyed || !notices.is_empty(), "{hash}: dropped silently");
        }
        let written = link.to_hash();
        let (again, more) = Link::parse(&written);
        prop_assert!(more.is_empty(), "{written} → {more:?}");
        prop_assert_eq!(again.to_hash(), written);
    }
}

// ---------------------------------------------------------------- the state machine

fn open(id: &str) -> (StoryPanel, Vec<Effect>) {
    let mut p = StoryPanel::default();
    let fx = p.update(Msg::Open(id.into()));
    (p, fx)
}

fn step_of(p: &StoryPanel) -> (usize, bool) {
    match p.view() {
        View::Step(v) => (v.number, v.revealed),
        other => panic!("{other:?}"),
    }
}

#[test]
fn open_next_back_reveal_close() {
    let s = &STORIES[0];
    let (mut p, fx) = open(s.id);
    assert_eq!(step_of(&p), (1, false));
    // Entering a step does its action, points, renders, focuses and writes the link.
    assert!(
        fx.contains(&Effect::Point(Some(s.steps[0].point_at))),
        "{fx:?}"
    );
    assert!(fx.contains(&Effect::Focus) && fx.contains(&Effect::WriteHash));
    assert!(
        fx.contains(&Effect::Hold(true)),
        "the jump story holds the axes: {fx:?}"
    );
    assert!(fx.iter().any(
        |e| matches!(e, Effect::SetLive { controls, from_rest: true } if controls.omega == 0.88)
    ));
    // Back before the first step: nothing.
    assert!(p.update(Msg::Back).is_empty());
    // Next to the last step, then nothing more.
    for n in 2..=s.steps.len() {
        let fx = p.update(Msg::Next);
        assert_eq!(step_of(&p), (n, false));
        assert!(fx.contains(&Effect::Point(Some(s.steps[n - 1].point_at))));
        assert_eq!(
            p.link(),
            Some(StoryLink {
                story: s.id,
                step: n
            })
        );
    }
    assert!(p.update(Msg::Next).is_empty());
    // Reveal on a step that asks: the answer and its experiment; a second time: nothing. The
    // paper's step (the one before the S-curve's) reveals the rest-start sweep.
    p.update(Msg::Back);
    let paper = s.steps.len() - 1;
    let predict = s.steps[paper - 1]
        .predict
        .expect("the jump story's paper step asks");
    let fx = p.update(Msg::Reveal);
    assert_eq!(step_of(&p), (paper, true));
    assert!(fx.contains(&Effect::Render));
    let Action::Sweep { reset, .. } = predict.then else {
        panic!("the paper step reveals the rest-start sweep")
    };
    assert!(reset);
    assert!(fx
        .iter()
        .any(|e| matches!(e, Effect::RunSweep(spec) if spec.reset)));
    assert!(p.update(Msg::Reveal).is_empty());
    // A step change hides the answer again.
    p.update(Msg::Back);
    assert_eq!(step_of(&p), (paper - 1, false));
    // The S-curve's step continues the orbits.
    let fx = p.update(Msg::Next);
    assert!(!fx.iter().any(|e| matches!(e, Effect::RunBranch(_))));
    let fx2 = p.update(Msg::Next);
    assert!(fx2
        .iter()
        .any(|e| matches!(e, Effect::RunBranch(spec) if spec.from == 0.85 && spec.to == 1.1)));
    // Close: the pointer goes, the link loses its story.
    let fx = p.update(Msg::Close);
    assert_eq!(p.view(), View::Closed);
    assert_eq!(p.link(), None);
    assert!(fx.contains(&Effect::Point(None)) && fx.contains(&Effect::WriteHash));
    assert!(p.update(Msg::Close).is_empty());
}

#[test]
fn reveal_needs_a_question_and_the_menu_toggles() {
    // A step without a prediction: Reveal does nothing.
    for s in STORIES {
        for (i, st) in s.steps.iter().enumerate() {
            let mut p = StoryPanel::default();
            p.update(Msg::FromLink(Some(StoryLink {
                story: s.id,
                step: i + 1,
            })));
            let fx = p.update(Msg::Reveal);
            assert_eq!(
                fx.is_empty(),
                st.predict.is_none(),
                "{} step {}",
                s.id,
                i + 1
            );
        }
    }
    let mut p = StoryPanel::default();
    let fx = p.update(Msg::Menu);
    assert_eq!(p.view(), View::Menu);
    assert!(fx.contains(&Effect::Focus));
    assert_eq!(p.link(), None);
    p.update(Msg::Menu);
    assert_eq!(p.view(), View::Closed);
    // An unknown story: a notice, the panel as it was.
    let fx = p.update(Msg::Open("nonesuch".into()));
    assert!(matches!(fx.as_slice(), [Effect::Notice(_)]), "{fx:?}");
    assert_eq!(p.view(), View::Closed);
}

#[test]
fn minimise_folds_a_step_and_keeps_it_through_next_and_back() {
    let mut p = StoryPanel::default();
    // Nothing to fold without a step.
    assert!(p.update(Msg::Minimise).is_empty());
    p.update(Msg::Menu);
    assert!(p.update(Msg::Minimise).is_empty());
    p.update(Msg::Open(STORIES[2].id.into()));
    let folded = |p: &StoryPanel| match p.view() {
        View::Step(v) => v.minimised,
        other => panic!("{other:?}"),
    };
    assert!(!folded(&p));
    let fx = p.update(Msg::Minimise);
    assert_eq!(fx, vec![Effect::Render, Effect::Focus]);
    assert!(folded(&p));
    // Steps go on folded (the pointer moves, the link follows).
    let fx = p.update(Msg::Next);
    assert!(folded(&p) && fx.contains(&Effect::WriteHash));
    let View::Step(v) = p.view() else { panic!() };
    assert_eq!(v.short_progress(), format!("2/{}", STORIES[2].steps.len()));
    p.update(Msg::Minimise);
    assert!(!folded(&p));
    // Closing unfolds: the next story opens whole.
    p.update(Msg::Minimise);
    p.update(Msg::Close);
    p.update(Msg::Open(STORIES[0].id.into()));
    assert!(!folded(&p));
}

#[test]
fn the_link_opens_moves_and_closes_the_panel() {
    let s = &STORIES[1];
    let mut p = StoryPanel::default();
    p.update(Msg::FromLink(Some(StoryLink {
        story: s.id,
        step: 3,
    })));
    assert_eq!(step_of(&p), (3, false));
    // The same link again (the page's own hash write coming back): nothing.
    assert!(p.update(Msg::FromLink(p.link())).is_empty());
    // A step beyond the story (built by hand): clamped to the last.
    p.update(Msg::FromLink(Some(StoryLink {
        story: s.id,
        step: 99,
    })));
    assert_eq!(step_of(&p).0, s.steps.len());
    // A link without a story closes a step.
    let fx = p.update(Msg::FromLink(None));
    assert_eq!(p.view(), View::Closed);
    assert!(fx.contains(&Effect::Point(None)));
    // … but not the list of stories (nothing of it is in the link).
    p.update(Msg::Menu);
    assert!(p.update(Msg::FromLink(None)).is_empty());
    assert_eq!(p.view(), View::Menu);
}

#[test]
fn a_sweep_already_shown_is_not_run_again() {
    let spec = STORIES[0].steps[3]
        .action
        .sweep_spec()
        .expect("the jump sweep");
    let shown = Extras {
        sweep: Some(SweepLink {
            spec: spec.clone(),
            transient: 300,
            periods: 100,
        }),
        preset: None,
    };
    assert!(already_shown(&shown, &spec));
    assert!(!already_shown(&Extras::default(), &spec));
    let other = SweepSpec {
        reset: !spec.reset,
        ..spec.clone()
    };
    assert!(!already_shown(&shown, &other));
}

// ---------------------------------------------------------------- the science

fn system(c: &Controls) -> GearSystem {
    GearSystem::from_controls(&GearPairParams::paper(), c, 256).unwrap()
}

/// The u section of the continuation over [from, to] in `direction` (value, u at τ = kT).
fn continued(from: f64, to: f64, points: usize, direction: Direction) -> Vec<(f64, f64)> {
    omega_branch(from, to, points, direction)
        .iter()
        .map(|p| (p.value, p.poincare[0][0]))
        .collect()
}

/// Whether a claim holds, with what was computed.
fn check(claim: &Claim) -> Result<(), String> {
    let rest = |set| analyse(&system(&controls_of(set)), REST, &Window::default(), false);
    match *claim {
        Claim::Motion { set, motion } => {
            let got = rest(set).motion;
            (got == motion).then_some(()).ok_or(format!(
                "{set:?}: {} (claimed {})",
                got.label(),
                motion.label()
            ))
        }
        Claim::Contact { set, regime } => {
            let a = rest(set);
            let got = ImpactRegime::from_range(a.run.u_min, controls_of(set).b);
            (got == regime).then_some(()).ok_or(format!(
                "{set:?}: {got:?}, u_min {} (claimed {regime:?})",
                a.run.u_min
            ))
        }
        Claim::Alike { a, b, fraction } => {
            let (x, y) = (rest(a), rest(b));
            let span = (x.run.u_max - x.run.u_min).max(y.run.u_max - y.run.u_min);
            let moved = (x.run.u_min - y.run.u_min)
                .abs()
                .max((x.run.u_max - y.run.u_max).abs());
            (x.motion == y.motion && moved < fraction * span)
                .then_some(())
                .ok_or(format!(
                    "{a:?} vs {b:?}: {} / {}, ends moved {moved} of span {span}",
                    x.motion.label(),
                    y.motion.label()
                ))
        }
        Claim::Hysteresis {
            from,
            to,
            points,
            at,
            by,
        } => {
            let near = |pts: Vec<(f64, f64)>| {
                pts.into_iter()
                    .min_by(|p, q| (p.0 - at).abs().total_cmp(&(q.0 - at).abs()))
                    .unwrap()
            };
            let up = near(continued(from, to, points, Direction::Up));
            let down = near(continued(from, to, points, Direction::Down));
            assert!((up.0 - at).abs() < 1e-9, "{at} is not a grid value");
            ((up.1 - down.1).abs() > by)
                .then_some(())
                .ok_or(format!("at Ω = {at}: up u {} vs down u {}", up.1, down.1))
        }
        Claim::Folds {
            from,
            to,
            at,
            within,
        } => {
            let r = hcrg::analysis::gear_branch::orbit_branches(
                &GearPairParams::paper(),
                &Controls::default(),
                &Window::default(),
                &hcrg::analysis::gear_branch::BranchSpec::new(SweepParam::Omega, from, to),
            )
            .map_err(|e| e.to_string())?;
            let mut folds: Vec<f64> = r
                .events
                .iter()
                .filter(|e| e.kind == hcrg::analysis::events::EventKind::Fold)
                .map(|e| e.value)
                .collect();
            folds.sort_by(f64::total_cmp);
            let near = folds.len() == at.len()
                && folds.iter().zip(at).all(|(f, a)| (f - a).abs() <= within);
            let (lo, hi) = (folds.first().copied(), folds.last().copied());
            let unstable_between = r.rows.iter().any(|row| {
                !row.stable
                    && lo.is_some_and(|l| row.value > l)
                    && hi.is_some_and(|h| row.value < h)
            });
            (near && unstable_between).then_some(()).ok_or(format!(
                "folds at {folds:?} (claimed {at:?} ± {within}), unstable between: {unstable_between}"
            ))
        }
        Claim::RestBasin {
            from,
            to,
            points,
            between,
        } => rest_basin(from, to, points, between),
        Claim::Jump {
            from,
            to,
            points,
            direction,
            between,
        } => {
            let pts = continued(from, to, points, direction);
            let (a, b) = pts
                .windows(2)
                .map(|w| (w[0], w[1]))
                .max_by(|p, q| (p.0 .1 - p.1 .1).abs().total_cmp(&(q.0 .1 - q.1 .1).abs()))
                .unwrap();
            let (lo, hi) = (a.0.min(b.0), a.0.max(b.0));
            (lo > between.0 - 1e-9 && hi < between.1 + 1e-9)
                .then_some(())
                .ok_or(format!(
                    "largest jump {direction:?} between Ω = {lo} and {hi}, claimed within {between:?}"
                ))
        }
    }
}

/// [`Claim::RestBasin`]: the fractions run `hcrg basins --param omega --fractions` makes (a
/// few seeded starts suffice: the rest start is the first seed, whatever the samples).
fn rest_basin(from: f64, to: f64, points: usize, between: (f64, f64)) -> Result<(), String> {
    use hcrg::analysis::basins::{self, FractionSpec, Span};
    let spec = FractionSpec {
        param: SweepParam::Omega,
        values: Span {
            from,
            to,
            count: points,
        },
        plane: hcrg::ui::basins_panel::DEFAULT_PLANE,
        samples: 16,
        seed: basins::DEFAULT_SEED,
    };
    let (params, base) = (GearPairParams::paper(), Controls::default());
    let values = basins::fractions(&params, &base, &Window::default(), &spec, |_| {})?;
    let ids = basins::match_across(&values);
    let changes = hcrg::basins_csv::rest_changes(&values, &ids);
    let [(a, b, _, _)] = changes[..] else {
        return Err(format!("the rest start changes basin at {changes:?}"));
    };
    let at = |v: f64| values.iter().find(|x| x.value == v).unwrap();
    let rest_span = |v: f64| {
        let x = at(v);
        let r = x.attractors[x.rest].attractor;
        r.u_max - r.u_min
    };
    let near = (a - between.0).abs() < 1e-9 && (b - between.1).abs() < 1e-9;
    let both = at(a).attractors.len() >= 2 && at(b).attractors.len() >= 2;
    (near && both && rest_span(a) < rest_span(b))
        .then_some(())
        .ok_or(format!(
            "the rest start changes basin between Ω = {a} and {b} (claimed {between:?}), its u \
             span {} -> {}, both orbits on either side: {both}",
            rest_span(a),
            rest_span(b)
        ))
}

/// Every claim a story's text makes, against the library (the claims run in parallel).
#[test]
fn every_claim_of_the_stories_holds_in_the_model() {
    let claims: Vec<(String, &Claim)> = STORIES
        .iter()
        .flat_map(|s| {
            s.steps.iter().enumerate().flat_map(move |(i, st)| {
                st.claims
                    .iter()
                    .map(move |c| (format!("{} step {}", s.id, i + 1), c))
            })
        })
        .collect();
    assert!(claims.len() >= 30, "{} claims", claims.len());
    let failures: Vec<String> = claims
        .par_iter()
        .filter_map(|(at, c)| check(c).err().map(|e| format!("{at}: {e}")))
        .collect();
    assert!(failures.is_empty(), "{failures:#?}");
}

/// The checker can fail: claims the model contradicts are refused.
#[test]
fn a_false_claim_is_refused() {
    use hcrg::analysis::classify::Motion;
    const W: Control = Control::Omega;
    assert!(check(&Claim::Motion {
        set: &[(W, 1.6)],
        motion: Motion::Periodic(1)
    })
    .is_err());
    assert!(check(&Claim::Contact {
        set: &[(W, 0.88)],
        regime: ImpactRegime::SingleSided
    })
    .is_err());
    assert!(check(&Claim::Jump {
        from: 0.88,
        to: 1.02,
        points: 15,
        direction: Direction::Up,
        between: (0.9, 0.91),
    })
    .is_err());
    assert!(check(&Claim::RestBasin {
        from: 0.9,
        to: 0.905,
        points: 2,
        between: (0.9, 0.905),
    })
    .is_err());
}

/// Each story's steps point at things named in its text (the callout is not decoration): a
/// diagram point's value appears in the step's text or answer, to three decimals.
#[test]
fn diagram_points_are_named_in_the_text() {
    for s in STORIES {
        for (i, st) in s.steps.iter().enumerate() {
            let Point {
                target: Target::Diagram { x, .. },
                label,
            } = st.point_at
            else {
                continue;
            };
            let all = format!(
                "{} {} {label}",
                st.text,
                st.predict.map(|p| p.reveal).unwrap_or_default()
            );
            let named = [format!("{x}"), format!("{x:.2}"), format!("{x:.1}")]
                .iter()
                .any(|t| all.contains(t.as_str()));
            assert!(named, "{} step {}: x = {x} not named in {all}", s.id, i + 1);
        }
    }
}
