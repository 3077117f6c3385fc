//! The operating point in rpm beside Ω (issue 11 item 5): src/ui/oppoint.rs.

use hcrg::model::units::PhysicalScales;
use hcrg::model::{Control, GearPairParams};
use hcrg::ui::oppoint::{load_text, parse_rpm, rpm_text};
use std::f64::consts::TAU;

#[test]
fn rpm_to_omega_to_rpm_round_trips() {
    let p = GearPairParams::paper();
    let s = PhysicalScales::of(&p);
    for rpm in [1000.0, 5000.0, 13337.0, 20000.0, 31415.9] {
        let omega = parse_rpm(&p, &format!("{rpm}")).unwrap();
        let back = s.pinion_rpm(omega);
        assert!(
            (back - rpm).abs() < 1e-12 * rpm,
            "{rpm} -> {omega} -> {back}"
        );
    }
}

#[test]
fn rpm_is_the_closed_form_of_omega() {
    // ω_m = Ω ω_n, ω_1 = ω_m / z_1, n_1 = ω_1 · 60 / 2π.
    let p = GearPairParams::paper();
    let omega = parse_rpm(&p, "13337").unwrap();
    let closed = 13337.0 * TAU / 60.0 * p.teeth[0] as f64 / p.natural_frequency_rad_s();
    assert!(
        (omega - closed).abs() < 1e-12 * closed,
        "{omega} vs {closed}"
    );
    // The paper's pair at 13 337 rpm sits at Ω ≈ 1.
    assert!((omega - 1.0).abs() < 1e-3, "{omega}");
    // The box shows the typed value back.
    assert_eq!(rpm_text(&p, omega), "13337");
}

#[test]
fn a_comma_is_a_decimal_point() {
    let p = GearPairParams::paper();
    assert_eq!(parse_rpm(&p, "13337,5"), parse_rpm(&p, "13337.5"));
}

#[test]
fn bad_speeds_give_messages() {
    let p = GearPairParams::paper();
    for bad in ["", "abc", "-5", "0", "inf", "NaN"] {
        let e = parse_rpm(&p, bad).unwrap_err();
        assert!(!e.is_empty(), "{bad:?}");
    }
    assert!(parse_rpm(&p, "-5").unwrap_err().contains("> 0 rpm"));
    // Above Ω's range: Ω's own limit, said in rpm too.
    let s = PhysicalScales::of(&p);
    let high = Control::Omega.range().high;
    let too_fast = s.pinion_rpm(high) * 1.5;
    let e = parse_rpm(&p, &format!("{too_fast}")).unwrap_err();
    assert!(e.contains("Ω") && e.contains("rpm"), "{e}");
    assert!(Control::Omega.check(s.omega_from_rpm(too_fast)).is_err());
}

#[test]
fn load_read_out_is_the_paper_power_and_its_torque() {
    // Constant power: P = 200 kW at every speed, T_1 = P / ω_1.
    let p = GearPairParams::paper();
    for omega in [0.5, 1.0, 2.0] {
        let w1 = omega * p.natural_frequency_rad_s() / p.teeth[0] as f64;
        let torque = 200e3 / w1;
        let text = load_text(&p, omega);
        assert!(text.starts_with("P = 200 kW"), "{text}");
        let grouped = hcrg::ui::controls::group(torque);
        assert!(
            text.contains(&format!("T₁ = {grouped} N·m")),
            "{text} vs {torque}"
        );
    }
}
