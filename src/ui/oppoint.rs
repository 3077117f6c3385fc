//! The operating point in an engineer's terms (issue 11 item 5): pinion speed in rpm beside Ω,
//! and the load it carries (power P and pinion torque T_1) as a read-out.
//!
//! Ω stays the one control: a typed rpm becomes Ω through [`PhysicalScales::omega_from_rpm`]
//! and is then checked by Ω's own range ([`Control::Omega`]), so the limits and the message
//! are Ω's. The torque is [`OperatingPoint::of`]'s `T_1 = F_m R_1` (`= P / ω_1` at constant
//! power): one formula, the model's.

use crate::model::units::{OperatingPoint, PhysicalScales};
use crate::model::{Control, GearPairParams};

use super::controls::{group, range_message};

/// The page id of the pinion-speed number box.
pub const RPM_INPUT: &str = "op-rpm";

/// Ω of a typed pinion speed: a number (comma or point), > 0, whose Ω lies in Ω's range.
/// The error is the text shown beside the box, in rpm and Ω.
pub fn parse_rpm(params: &GearPairParams, text: &str) -> Result<f64, String> {
    let t = text.trim();
    if t.is_empty() {
        return Err("enter a pinion speed in rpm".to_string());
    }
    let rpm: f64 = t.replace(',', ".").parse().map_err(|_| {
        format!(
            "“{}” is not a number",
            t.chars().take(24).collect::<String>()
        )
    })?;
    if !rpm.is_finite() || rpm <= 0.0 {
        return Err(format!("pinion speed must be a number > 0 rpm, got {t}"));
    }
    let omega = PhysicalScales::of(params).omega_from_rpm(rpm);
    Control::Omega.check(omega).map_err(|e| {
        let r = Control::Omega.range();
        let s = PhysicalScales::of(params);
        format!(
            "{} rpm: {} (pinion {}…{} rpm)",
            group(rpm),
            range_message(&e),
            group(s.pinion_rpm(r.low)),
            group(s.pinion_rpm(r.high))
        )
    })
}

/// The rpm box's text at Ω: the pinion speed rounded to 0.01 rpm (a typed rpm comes back as
/// typed to that precision).
pub fn rpm_text(params: &GearPairParams, omega: f64) -> String {
    let rpm = PhysicalScales::of(params).pinion_rpm(omega);
    format!("{}", (rpm * 100.0).round() / 100.0)
}

/// The load read-out beside the rpm box at Ω: power P (kW) and pinion torque T_1 (N·m).
pub fn load_text(params: &GearPairParams, omega: f64) -> String {
    let op = OperatingPoint::of(params, omega);
    format!(
        "P = {} kW · T₁ = {} N·m",
        fmt_sig(op.power_kw),
        group(op.pinion_torque_nm)
    )
}

/// A value with one decimal below 1000, grouped above.
fn fmt_sig(v: f64) -> String {
    if v.abs() < 1000.0 {
        let r = (v * 10.0).round() / 10.0;
        format!("{r}")
    } else {
        group(v)
    }
}
