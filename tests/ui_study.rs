//! The design-study panel's logic (`ui::study_panel`), natively: its form checks, stale answers,
//! cancel, picks and link; and the page's study and Campbell diagram, served by the worker's
//! protocol, against `hcrg design` and `hcrg campbell` for the same inputs, byte for byte.

use hcrg::analysis::design::{Derived, StudyField};
use hcrg::analysis::live::LiveSolver;
use hcrg::analysis::Window;
use hcrg::gear::{GearPairGeometry, GeometryField};
use hcrg::model::{Controls, GearPairParams};
use hcrg::protocol::{serve, ErrorField, Request, Response, StudyRequest};
use hcrg::ui::pool::Phase;
use hcrg::ui::study_panel::{form_of_hash, range_of_form, Effect, Form, Msg, StudyPanel};

#[path = "support/cli.rs"]
mod cli;
use cli::{hcrg, stdout};

fn window() -> Window {
    Window {
        transient_periods: 20,
        sampled_periods: 8,
        steps_per_period: 64,
        ..Window::default()
    }
}

/// The request the page makes for an addendum study at Table 1's pair.
fn request(from: f64, to: f64, points: usize, rpm: f64) -> StudyRequest {
    StudyRequest {
        geometry: GearPairGeometry::table1(),
        derived: Derived {
            hub_bore: true,
            center_distance: true,
        },
        field: GeometryField::Addendum,
        from,
        to,
        points,
        controls: Controls::default(),
        pinion_rpm: rpm,
        window: window(),
        iso_grade: hcrg::gear::iso6336::DEFAULT_GRADE,
    }
}

fn form(field: &str, from: &str, to: &str, points: &str) -> Form {
    Form {
        field: field.into(),
        from: from.into(),
        to: to.into(),
        points: points.into(),
    }
}

/// The worker the page's panel talks to, with the load set as the page sets it.
fn worker(power_kw: f64) -> LiveSolver {
    let mut live = LiveSolver::new(GearPairParams::paper());
    let r = serve(&mut live, &Request::SetLoad { id: 1, power_kw });
    assert!(matches!(r, Response::Load { .. }), "{r:?}");
    live
}

#[test]
fn the_form_names_the_range_box_at_fault() {
    let field = |f: Form| range_of_form(&f).err().map(|e| e.0);
    assert_eq!(
        field(form("addendum", "x", "1.6", "5")),
        Some(StudyField::From)
    );
    assert_eq!(field(form("addendum", "1", "", "5")), Some(StudyField::To));
    assert_eq!(
        field(form("addendum", "1.6", "1", "5")),
        Some(StudyField::To)
    );
    assert_eq!(
        field(form("addendum", "1", "1.6", "2.5")),
        Some(StudyField::Points)
    );
    assert_eq!(
        field(form("addendum", "1", "1.6", "1")),
        Some(StudyField::Points)
    );
    assert_eq!(
        field(form("addendum", "1", "1.6", "100000")),
        Some(StudyField::Points)
    );
    assert_eq!(
        field(form("hub-bore", "1", "1.6", "5")),
        Some(StudyField::From)
    );
    assert_eq!(
        range_of_form(&form("teeth1", "25", "33,0", "9")),
        Ok((GeometryField::Teeth(0), 25.0, 33.0, 9))
    );
}

#[test]
fn the_pages_study_is_hcrg_designs_file_byte_for_byte() {
    let (rpm, kw) = ("9000", "150");
    let mut live = worker(150.0);
    let r = request(1.0, 1.6, 4, 9000.0);
    let Response::DesignStudy { study, .. } = serve(
        &mut live,
        &Request::DesignStudy {
            id: 7,
            study: r.clone(),
        },
    ) else {
        panic!("no study");
    };
    let page = hcrg::export::design_header("addendum", r.from, r.to, r.points, study.pinion_rpm)
        + &hcrg::analysis::design::csv_rows(&study);
    let out = hcrg(&[
        "design",
        "--vary",
        "addendum",
        "--from",
        "1",
        "--to",
        "1.6",
        "--points",
        "4",
        "--rpm",
        rpm,
        "--power-kw",
        kw,
        "--transient",
        "20",
        "--periods",
        "8",
        "--steps",
        "64",
    ]);
    assert_eq!(page, stdout(&out));
    // and the panel shows it: four values, as many impossible as the file's `# invalid` lines
    let mut panel = StudyPanel::new(0);
    let fx = panel.update(Msg::Run(r), 0.0);
    let Some(Effect::Post(Request::DesignStudy { id, .. })) = fx.first().cloned() else {
        panic!("{fx:?}");
    };
    panel.update(Msg::Answer { id, study }, 1500.0);
    let s = panel.status(1500.0);
    assert_eq!((s.state, s.values), ("done", 4));
    assert_eq!(s.impossible, page.matches("# invalid").count());
    assert_eq!(s.elapsed_ms, Some(1500.0));
}

#[test]
fn the_pages_campbell_diagram_is_hcrg_campbells_file_byte_for_byte() {
    let mut live = worker(150.0);
    let Response::Campbell { campbell, .. } = serve(
        &mut live,
        &Request::Campbell {
            id: 3,
            rpm_from: 1000.0,
            rpm_to: 40000.0,
            points: 201,
        },
    ) else {
        panic!("no diagram");
    };
    let out = hcrg(&[
        "campbell",
        "--rpm-from",
        "1000",
        "--rpm-to",
        "40000",
        "--points",
        "201",
    ]);
    assert_eq!(hcrg::analysis::campbell::csv_rows(&campbell), stdout(&out));
    assert!(!campbell.crossings.is_empty());
}

#[test]
fn a_range_with_no_working_pair_is_refused_beside_from_and_a_bad_speed_beside_the_rpm_box() {
    let mut live = worker(150.0);
    // addendum 3 to 4: pointed tips at every value
    let r = serve(
        &mut live,
        &Request::DesignStudy {
            id: 1,
            study: request(3.0, 4.0, 3, 9000.0),
        },
    );
    let Response::Error { field, message, .. } = r else {
        panic!("{r:?}");
    };
    assert_eq!(field, Some(ErrorField::Study(StudyField::From)));
    assert!(message.contains("no value"), "{message}");
    let r = serve(
        &mut live,
        &Request::DesignStudy {
            id: 2,
            study: request(1.0, 1.6, 3, 1.0e7),
        },
    );
    let Response::Error { field, .. } = r else {
        panic!("{r:?}");
    };
    assert_eq!(
        field,
        Some(ErrorField::Control(hcrg::model::Control::Omega))
    );
    let r = serve(
        &mut live,
        &Request::DesignStudy {
            id: 3,
            study: request(1.0, f64::NAN, 3, 9000.0),
        },
    );
    assert!(matches!(
        r,
        Response::Error {
            field: Some(ErrorField::Study(StudyField::To)),
            ..
        }
    ));
    // the panel keeps its message beside the box and its last study
    let mut panel = StudyPanel::new(0);
    panel.update(Msg::Run(request(1.0, 1.6, 3, 9000.0)), 0.0);
    panel.update(
        Msg::Refused {
            id: 1,
            field: Some(ErrorField::Study(StudyField::Points)),
            message: "too many".into(),
        },
        1.0,
    );
    let s = panel.status(1.0);
    assert_eq!(s.invalid, Some(StudyField::Points));
    assert_eq!(s.message, "too many");
    assert_eq!(s.state, "idle");
}

#[test]
fn stale_answers_are_ignored_and_cancel_stops_the_worker() {
    let mut live = worker(150.0);
    let mut panel = StudyPanel::new(100);
    let first = request(1.0, 1.3, 2, 9000.0);
    panel.update(Msg::Run(first.clone()), 0.0);
    let fx = panel.update(Msg::Run(request(1.2, 1.5, 3, 9000.0)), 10.0);
    assert_eq!(fx[0], Effect::StopWorker, "a second run stops the first");
    let Response::DesignStudy { study, .. } = serve(
        &mut live,
        &Request::DesignStudy {
            id: 101,
            study: first,
        },
    ) else {
        panic!();
    };
    assert!(panel
        .update(Msg::Answer { id: 101, study }, 20.0)
        .is_empty());
    assert_eq!(panel.phase(), Phase::Running);
    let fx = panel.update(Msg::Cancel, 30.0);
    assert!(fx.contains(&Effect::StopWorker));
    assert_eq!(panel.phase(), Phase::Cancelled);
    assert!(panel.shown().is_none());
}

#[test]
fn a_picked_value_applies_its_geometry_and_an_impossible_one_does_not() {
    let mut live = worker(150.0);
    let r = request(1.0, 2.5, 4, 9000.0);
    let Response::DesignStudy { study, .. } = serve(
        &mut live,
        &Request::DesignStudy {
            id: 1,
            study: r.clone(),
        },
    ) else {
        panic!();
    };
    let valid = study.rows.iter().position(|r| r.outcome.is_ok()).unwrap();
    let invalid = study
        .rows
        .iter()
        .position(|r| r.outcome.is_err())
        .expect("addendum 2.5 has pointed tips");
    let mut panel = StudyPanel::new(0);
    panel.update(Msg::Run(r), 0.0);
    panel.update(
        Msg::Answer {
            id: 1,
            study: study.clone(),
        },
        1.0,
    );
    let fx = panel.update(Msg::Pick { row: valid }, 2.0);
    assert!(fx.contains(&Effect::ApplyField {
        field: GeometryField::Addendum,
        value: study.rows[valid].value,
    }));
    let fx = panel.update(Msg::Pick { row: invalid }, 3.0);
    assert!(!fx.iter().any(|e| matches!(e, Effect::ApplyField { .. })));
    assert_eq!(panel.picked(), Some(invalid));
    assert_eq!(panel.nearest(study.rows[valid].value + 0.01), Some(valid));
    // the impossible value is listed with the geometry check's reason
    let listed = panel.impossible();
    assert_eq!(
        listed.len(),
        study.rows.iter().filter(|r| r.outcome.is_err()).count()
    );
    assert!(listed[0].1.starts_with("addendum") || !listed[0].1.is_empty());
}

#[test]
fn the_link_carries_the_study_and_reads_back_as_the_same_range() {
    let mut panel = StudyPanel::new(0);
    let r = StudyRequest {
        field: GeometryField::ProfileShift(0),
        ..request(-0.3, 0.4, 8, 9000.0)
    };
    panel.update(Msg::Run(r), 0.0);
    let hash = format!("#o=1.2{}", panel.hash());
    let f = form_of_hash(&hash).expect("a study in the link");
    assert_eq!(
        range_of_form(&f),
        Ok((GeometryField::ProfileShift(0), -0.3, 0.4, 8))
    );
    assert!(form_of_hash("#o=1.2").is_none());
}

#[test]
fn a_load_change_runs_the_shown_study_again_and_a_stiffness_change_asks_campbell_again() {
    let mut panel = StudyPanel::new(0);
    assert!(panel.needs_campbell());
    let fx = panel.update(
        Msg::AskCampbell {
            rpm_from: 1000.0,
            rpm_to: 2000.0,
        },
        0.0,
    );
    assert!(matches!(fx[0], Effect::Post(Request::Campbell { .. })));
    assert!(!panel.needs_campbell());
    panel.update(Msg::StiffnessChanged, 1.0);
    assert!(panel.needs_campbell());
    assert!(
        panel.update(Msg::LoadChanged, 2.0).is_empty(),
        "nothing shown: nothing to run"
    );
    panel.update(Msg::Run(request(1.0, 1.3, 2, 9000.0)), 3.0);
    let fx = panel.update(Msg::LoadChanged, 4.0);
    assert!(fx
        .iter()
        .any(|e| matches!(e, Effect::Post(Request::DesignStudy { .. }))));
}
