//! Physical units of the dimensionless system and the operating point in an engineer's terms.
//!
//! The scales are the paper's (Sect. 2.1, after Eq. 7): `δ = u b_c`, `δ̇ = u' ω_n b_c`,
//! `t = τ / ω_n`, `ω_n = sqrt(k_0 / m_e)`; a frequency ω/ω_n is `ω_n/(2π)` Hz per unit; the
//! mesh frequency ratio Ω is a pinion speed through `ω_1 = Ω ω_n / z_1` (every mesh period
//! one pinion tooth passes). All of them come from [`GearPairParams`] (never a copied
//! constant), so a changed b_c, k_0, mass or tooth count moves every axis with it.

use std::f64::consts::TAU;

use serde::{Deserialize, Serialize};

use super::controls::Control;
use super::params::{ForceModel, GearPairParams};

/// Which quantities charts, read-outs and CSV files show: the paper's dimensionless ones
/// or physical ones (δ in µm, velocity in mm/s, time in ms, frequency in Hz, speed in rpm).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Units {
    /// u, u', τ, ω/ω_n, Ω as in Eq. 8.
    #[default]
    Dimensionless,
    /// δ (µm), δ̇ (mm/s), t (ms), f (Hz), n_1 (rpm), F (N).
    Physical,
}

impl Units {
    /// Both choices, in the order a switch shows them.
    pub const ALL: [Units; 2] = [Units::Dimensionless, Units::Physical];

    /// The wire / URL / CLI name (`dimensionless`, `physical`), the same as serde's.
    pub fn key(self) -> &'static str {
        match self {
            Units::Dimensionless => "dimensionless",
            Units::Physical => "physical",
        }
    }

    /// Parse a [`Units::key`].
    pub fn from_key(key: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|u| u.key() == key)
    }
}

/// A quantity that charts and CSV columns show, in either [`Units`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// Mesh deflection: u, or δ = u b_c in µm.
    Deflection,
    /// Deflection rate: u', or δ̇ = u' ω_n b_c in mm/s.
    Velocity,
    /// Time: τ, or t = τ / ω_n in ms.
    Time,
    /// Frequency: ω/ω_n, or f = (ω/ω_n) ω_n / 2π in Hz.
    Frequency,
    /// Operating speed: Ω, or the pinion speed n_1 in rpm.
    Speed,
    /// A rate per unit time (the largest Lyapunov exponent): per τ, or λ ω_n per second.
    Rate,
}

impl Quantity {
    /// Every quantity.
    pub const ALL: [Quantity; 6] = [
        Quantity::Deflection,
        Quantity::Velocity,
        Quantity::Time,
        Quantity::Frequency,
        Quantity::Speed,
        Quantity::Rate,
    ];

    /// The physical unit as a label shows it (`µm`, `mm/s`, `ms`, `Hz`, `rpm`, `1/s`).
    pub fn unit(self) -> &'static str {
        match self {
            Quantity::Deflection => "µm",
            Quantity::Velocity => "mm/s",
            Quantity::Time => "ms",
            Quantity::Frequency => "Hz",
            Quantity::Speed => "rpm",
            Quantity::Rate => "1/s",
        }
    }

    /// The ASCII unit suffix of a physical CSV column (`delta_um`, `t_ms`, `n1_rpm`).
    pub fn column_unit(self) -> &'static str {
        match self {
            Quantity::Deflection => "um",
            Quantity::Velocity => "mm_s",
            Quantity::Time => "ms",
            Quantity::Frequency => "hz",
            Quantity::Speed => "rpm",
            Quantity::Rate => "per_s",
        }
    }

    /// The physical quantity a control of Eq. 8 stands for: Ω a pinion speed, b, F_e and
    /// the bearing clearances lengths in units of b_c (µm); ζ_m has none (a damping ratio).
    pub fn of_control(control: Control) -> Option<Quantity> {
        match control {
            Control::Omega => Some(Quantity::Speed),
            Control::B | Control::Fe | Control::Bearing1 | Control::Bearing2 => {
                Some(Quantity::Deflection)
            }
            Control::Zeta => None,
        }
    }
}

/// The `# units = …` header line of a CSV file in physical units (empty in the paper's own
/// units, so those files read as they always have).
pub fn units_line(units: Units) -> String {
    match units {
        Units::Dimensionless => String::new(),
        Units::Physical => format!(
            "# units = {} (t in ms, displacements in µm, velocities in mm/s, frequencies in Hz, \
             speeds in pinion rpm, rates in 1/s, forces in N)\n",
            units.key()
        ),
    }
}

/// A CSV column name of `quantity` in `units`: the dimensionless name as it always was, or
/// the physical name with its unit (`t_ms`, `delta_um`, `f_hz`); a quantity without a
/// physical unit (`None`) keeps its dimensionless name.
pub fn column_name(
    quantity: Option<Quantity>,
    units: Units,
    dimensionless: &str,
    physical: &str,
) -> String {
    match (units, quantity) {
        (Units::Physical, Some(q)) => format!("{physical}_{}", q.column_unit()),
        _ => dimensionless.to_string(),
    }
}

/// Axis title / CSV header of a quantity in the chosen units, e.g. `"u"` or `"δ (µm)"`.
pub fn label(quantity: Quantity, units: Units) -> &'static str {
    match (units, quantity) {
        (Units::Dimensionless, Quantity::Deflection) => "u",
        (Units::Dimensionless, Quantity::Velocity) => "u′",
        (Units::Dimensionless, Quantity::Time) => "τ",
        (Units::Dimensionless, Quantity::Frequency) => "ω/ω_n",
        (Units::Dimensionless, Quantity::Speed) => "Ω",
        (Units::Physical, Quantity::Deflection) => "δ (µm)",
        (Units::Physical, Quantity::Velocity) => "δ̇ (mm/s)",
        (Units::Physical, Quantity::Time) => "t (ms)",
        (Units::Physical, Quantity::Frequency) => "f (Hz)",
        (Units::Physical, Quantity::Speed) => "n₁ (rpm)",
        (Units::Dimensionless, Quantity::Rate) => "λ (per τ)",
        (Units::Physical, Quantity::Rate) => "λ (1/s)",
    }
}

/// µm per m.
const UM_PER_M: f64 = 1e6;
/// mm per m.
const MM_PER_M: f64 = 1e3;
/// ms per s.
const MS_PER_S: f64 = 1e3;
/// rpm per rad/s.
const RPM_PER_RAD_S: f64 = 60.0 / TAU;
/// W per kW.
const W_PER_KW: f64 = 1e3;

/// The physical scales of one gear pair: b_c, ω_n and z_1, read from [`GearPairParams`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PhysicalScales {
    /// b_c, m.
    pub nominal_dimension_m: f64,
    /// ω_n = sqrt(k_0 / m_e), rad/s.
    pub natural_frequency_rad_s: f64,
    /// z_1, pinion teeth.
    pub pinion_teeth: u32,
}

impl PhysicalScales {
    /// The scales of a pair (b_c, ω_n from k_0 and m_e, z_1).
    pub fn of(params: &GearPairParams) -> Self {
        Self {
            nominal_dimension_m: params.nominal_dimension_m,
            natural_frequency_rad_s: params.natural_frequency_rad_s(),
            pinion_teeth: params.teeth[0],
        }
    }

    /// δ in µm from u: `u b_c`.
    pub fn deflection_um(&self, u: f64) -> f64 {
        u * self.nominal_dimension_m * UM_PER_M
    }

    /// u from δ in µm.
    pub fn deflection_from_um(&self, um: f64) -> f64 {
        um / (self.nominal_dimension_m * UM_PER_M)
    }

    /// δ̇ in mm/s from u': `u' ω_n b_c`.
    pub fn velocity_mm_s(&self, du: f64) -> f64 {
        du * self.natural_frequency_rad_s * self.nominal_dimension_m * MM_PER_M
    }

    /// δ̇ in m/s from u': `u' ω_n b_c` (a kick's velocity, `hcrg basins`).
    pub fn velocity_m_s(&self, du: f64) -> f64 {
        self.velocity_mm_s(du) / MM_PER_M
    }

    /// u' from δ̇ in mm/s.
    pub fn velocity_from_mm_s(&self, mm_s: f64) -> f64 {
        mm_s / (self.natural_frequency_rad_s * self.nominal_dimension_m * MM_PER_M)
    }

    /// t in ms from τ: `τ / ω_n`.
    pub fn time_ms(&self, tau: f64) -> f64 {
        tau / self.natural_frequency_rad_s * MS_PER_S
    }

    /// τ from t in ms.
    pub fn time_from_ms(&self, ms: f64) -> f64 {
        ms / MS_PER_S * self.natural_frequency_rad_s
    }

    /// f in Hz from a frequency ratio ω/ω_n: `(ω/ω_n) ω_n / 2π`.
    pub fn frequency_hz(&self, ratio: f64) -> f64 {
        ratio * self.natural_frequency_rad_s / TAU
    }

    /// ω/ω_n from f in Hz.
    pub fn frequency_from_hz(&self, hz: f64) -> f64 {
        hz * TAU / self.natural_frequency_rad_s
    }

    /// Pinion speed n_1 in rpm at mesh frequency ratio Ω: `Ω ω_n / z_1` in rad/s
    /// (the same expression as [`GearPairParams::pinion_speed_rad_s`]).
    pub fn pinion_rpm(&self, omega: f64) -> f64 {
        omega * self.natural_frequency_rad_s / self.pinion_teeth as f64 * RPM_PER_RAD_S
    }

    /// Ω at pinion speed n_1 in rpm.
    pub fn omega_from_rpm(&self, rpm: f64) -> f64 {
        rpm / RPM_PER_RAD_S * self.pinion_teeth as f64 / self.natural_frequency_rad_s
    }

    /// A rate per second from a rate per unit τ: `λ ω_n`.
    pub fn rate_per_s(&self, per_tau: f64) -> f64 {
        per_tau * self.natural_frequency_rad_s
    }

    /// A rate per unit τ from a rate per second.
    pub fn rate_from_per_s(&self, per_s: f64) -> f64 {
        per_s / self.natural_frequency_rad_s
    }

    /// A value of `quantity` given in the dimensionless form, in `units`.
    pub fn to_units(&self, quantity: Quantity, units: Units, value: f64) -> f64 {
        match units {
            Units::Dimensionless => value,
            Units::Physical => match quantity {
                Quantity::Deflection => self.deflection_um(value),
                Quantity::Velocity => self.velocity_mm_s(value),
                Quantity::Time => self.time_ms(value),
                Quantity::Frequency => self.frequency_hz(value),
                Quantity::Speed => self.pinion_rpm(value),
                Quantity::Rate => self.rate_per_s(value),
            },
        }
    }

    /// [`Self::to_units`] of an optional quantity: a quantity without a physical unit (`None`,
    /// as ζ_m) is the same number in both.
    pub fn to_units_of(&self, quantity: Option<Quantity>, units: Units, value: f64) -> f64 {
        match quantity {
            Some(q) => self.to_units(q, units, value),
            None => value,
        }
    }

    /// The factor `to_units(quantity, units, ·)` multiplies by (every conversion is linear
    /// through 0, so a chart may draw dimensionless data on an axis scaled by this factor).
    pub fn factor(&self, quantity: Option<Quantity>, units: Units) -> f64 {
        self.to_units_of(quantity, units, 1.0)
    }
}

/// The load of the operating point as an engineer states it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", content = "value", rename_all = "snake_case")]
pub enum Load {
    /// Input power P, kW (the paper's 200 kW).
    PowerKw(f64),
    /// Pinion torque T_1, N·m.
    TorqueNm(f64),
}

/// An operating-point input an engineer typed that the model cannot use.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OperatingError {
    /// The CLI flag / page field (`rpm`, `power-kw`, `torque-nm`).
    pub field: String,
    /// What is wrong, in the field's words.
    pub message: String,
}

impl std::fmt::Display for OperatingError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "--{}: {}", self.field, self.message)
    }
}

impl std::error::Error for OperatingError {}

fn positive_input(field: &str, what: &str, value: f64) -> Result<f64, OperatingError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(OperatingError {
            field: field.to_string(),
            message: format!("{what} must be a finite number > 0, got {value}"),
        })
    }
}

/// The operating point of a pair at Ω in both vocabularies.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OperatingPoint {
    /// Ω = ω_m / ω_n.
    pub omega: f64,
    /// Pinion speed n_1, rpm.
    pub pinion_rpm: f64,
    /// Mesh frequency ω_m / 2π, Hz.
    pub mesh_frequency_hz: f64,
    /// Power transmitted at this speed, kW (`T_1 ω_1`).
    pub power_kw: f64,
    /// Pinion torque T_1 = F_m R_1, N·m.
    pub pinion_torque_nm: f64,
    /// Mean mesh force F_m at this speed, N (as the model has it).
    pub mean_mesh_force_n: f64,
}

impl OperatingPoint {
    /// The operating point of `params` at Ω, with the force model's F_m.
    pub fn of(params: &GearPairParams, omega: f64) -> Self {
        let scales = PhysicalScales::of(params);
        let fm = params.mean_mesh_force_n(omega);
        let torque = fm * params.base_radius_m(0);
        Self {
            omega,
            pinion_rpm: scales.pinion_rpm(omega),
            mesh_frequency_hz: scales.frequency_hz(omega),
            power_kw: torque * params.pinion_speed_rad_s(omega) / W_PER_KW,
            pinion_torque_nm: torque,
            mean_mesh_force_n: fm,
        }
    }
}

/// The input power P in W of a power in kW: `kW × 1000`. The one conversion of the CLI's
/// `--power-kw`, the page's kW box and `kw=` key, and the worker's `SetLoad`, so page and
/// CLI set the same `input_power_w` bit for bit.
pub fn power_w_from_kw(kw: f64) -> f64 {
    kw * W_PER_KW
}

/// The input power P of a pair in kW (`input_power_w / 1000`).
pub fn power_kw_of(params: &GearPairParams) -> f64 {
    params.input_power_w / W_PER_KW
}

/// The same pair with input power P = `kw` kW ([`power_w_from_kw`]); under the paper's
/// constant-power model every Ω keeps this P and its torque follows (`T_1 = P / ω_1`).
pub fn with_power_kw(params: &GearPairParams, kw: f64) -> GearPairParams {
    GearPairParams {
        input_power_w: power_w_from_kw(kw),
        ..params.clone()
    }
}

/// Ω at a pinion speed in rpm, checked (finite, > 0).
pub fn omega_at_rpm(params: &GearPairParams, rpm: f64) -> Result<f64, OperatingError> {
    let rpm = positive_input("rpm", "pinion speed (rpm)", rpm)?;
    Ok(PhysicalScales::of(params).omega_from_rpm(rpm))
}

/// The same pair carrying `load` at Ω: the input power P that gives this power, or this
/// pinion torque, at Ω under the pair's force model (constant power: `P = T_1 ω_1(Ω)`;
/// constant torque: `P = T_1 ω_1(Ω_ref)`, so F_m stays `T_1 / R_1` at every speed).
pub fn with_load(
    params: &GearPairParams,
    omega: f64,
    load: Load,
) -> Result<GearPairParams, OperatingError> {
    let omega = positive_input("omega", "Ω", omega)?;
    let torque_nm = match load {
        Load::PowerKw(kw) => {
            let kw = positive_input("power-kw", "power (kW)", kw)?;
            kw * W_PER_KW / params.pinion_speed_rad_s(omega)
        }
        Load::TorqueNm(t) => positive_input("torque-nm", "pinion torque (N·m)", t)?,
    };
    let at = match params.force_model {
        ForceModel::ConstantPower => omega,
        ForceModel::ConstantTorque { reference_omega } => reference_omega,
    };
    Ok(GearPairParams {
        input_power_w: torque_nm * params.pinion_speed_rad_s(at),
        ..params.clone()
    })
}

// proptest is a native-only dev-dependency (it does not build for wasm32).
#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn the_paper_operating_point_carries_200_kw_at_every_speed() {
        let p = GearPairParams::paper();
        for omega in [0.3, 1.0, 2.5] {
            let op = OperatingPoint::of(&p, omega);
            assert!((op.power_kw - 200.0).abs() < 1e-9, "{op:?}");
            // F_m R_1 = T_1 and n_1 from ω_1 = Ω ω_n / z_1
            let w1 = omega * p.natural_frequency_rad_s() / 29.0;
            assert!((op.pinion_rpm - w1 * 60.0 / TAU).abs() < 1e-9 * op.pinion_rpm);
            assert!((op.pinion_torque_nm - 200e3 / w1).abs() < 1e-9 * op.pinion_torque_nm);
        }
    }

    #[test]
    fn the_rpm_matches_the_model_scales() {
        let p = GearPairParams::paper();
        let c = crate::model::DimensionlessSystem::derive(&p, 1.3).unwrap();
        let s = PhysicalScales::of(&p);
        assert!((s.pinion_rpm(1.3) - c.scales.pinion_rpm).abs() < 1e-9 * c.scales.pinion_rpm);
        assert!(
            (s.frequency_hz(1.3) - c.scales.mesh_frequency_hz).abs()
                < 1e-9 * c.scales.mesh_frequency_hz
        );
    }

    #[test]
    fn labels_say_which_units() {
        assert_eq!(label(Quantity::Deflection, Units::Dimensionless), "u");
        assert_eq!(label(Quantity::Deflection, Units::Physical), "δ (µm)");
        assert_eq!(label(Quantity::Speed, Units::Physical), "n₁ (rpm)");
        for q in Quantity::ALL {
            assert_ne!(label(q, Units::Dimensionless), label(q, Units::Physical));
            assert!(label(q, Units::Physical).ends_with(&format!("({})", q.unit())));
        }
    }

    #[test]
    fn units_cross_the_wire_in_lowercase() {
        assert_eq!(
            serde_json::to_string(&Units::Physical).unwrap(),
            "\"physical\""
        );
        let u: Units = serde_json::from_str("\"dimensionless\"").unwrap();
        assert_eq!(u, Units::Dimensionless);
        for u in Units::ALL {
            assert_eq!(Units::from_key(u.key()), Some(u));
            assert_eq!(
                serde_json::to_string(&u).unwrap(),
                format!("\"{}\"", u.key())
            );
        }
        assert_eq!(Units::from_key("Physical"), None);
    }

    #[test]
    fn bad_operating_inputs_are_named() {
        let p = GearPairParams::paper();
        let e = omega_at_rpm(&p, -5.0).unwrap_err();
        assert_eq!(e.field, "rpm");
        assert!(e.to_string().starts_with("--rpm: "));
        let e = with_load(&p, 1.0, Load::PowerKw(f64::NAN)).unwrap_err();
        assert_eq!(e.field, "power-kw");
        let e = with_load(&p, 1.0, Load::TorqueNm(0.0)).unwrap_err();
        assert_eq!(e.field, "torque-nm");
    }

    #[test]
    fn constant_torque_keeps_the_torque_at_every_speed() {
        let p = GearPairParams {
            force_model: ForceModel::ConstantTorque {
                reference_omega: 0.7,
            },
            ..GearPairParams::paper()
        };
        let q = with_load(&p, 1.9, Load::TorqueNm(150.0)).unwrap();
        for omega in [0.2, 1.9, 3.0] {
            let t = OperatingPoint::of(&q, omega).pinion_torque_nm;
            assert!((t - 150.0).abs() < 1e-9, "{t}");
        }
    }

    proptest! {
        #[test]
        fn conversions_round_trip(x in -1e4f64..1e4, bc_um in 0.5f64..100.0, k0 in 1e7f64..1e10) {
            let mut p = GearPairParams::paper();
            p.nominal_dimension_m = bc_um * 1e-6;
            p.stiffness.k0_n_per_m = k0;
            let s = PhysicalScales::of(&p);
            let tol = 1e-12 * x.abs().max(1e-300);
            prop_assert!((s.deflection_from_um(s.deflection_um(x)) - x).abs() <= tol);
            prop_assert!((s.velocity_from_mm_s(s.velocity_mm_s(x)) - x).abs() <= tol);
            prop_assert!((s.time_from_ms(s.time_ms(x)) - x).abs() <= tol);
            prop_assert!((s.frequency_from_hz(s.frequency_hz(x)) - x).abs() <= tol);
            prop_assert!((s.omega_from_rpm(s.pinion_rpm(x)) - x).abs() <= tol);
            prop_assert!((s.rate_from_per_s(s.rate_per_s(x)) - x).abs() <= tol);
            // to_units is linear through 0: its factor times x (the charts' axis scaling)
            for q in Quantity::ALL {
                let v = s.to_units(q, Units::Physical, x);
                prop_assert!((s.factor(Some(q), Units::Physical) * x - v).abs() <= 1e-12 * v.abs().max(1e-300));
            }
            // δ = u b_c exactly as the paper scales it
            prop_assert!((s.deflection_um(x) - x * bc_um).abs() <= 1e-12 * (x * bc_um).abs().max(1e-300));
        }

        #[test]
        fn rpm_and_load_round_trip(omega in 0.05f64..5.0, kw in 1.0f64..2000.0, nm in 1.0f64..5000.0) {
            let p = GearPairParams::paper();
            let rpm = OperatingPoint::of(&p, omega).pinion_rpm;
            let back = omega_at_rpm(&p, rpm).unwrap();
            prop_assert!((back - omega).abs() <= 1e-12 * omega);
            let q = with_load(&p, omega, Load::PowerKw(kw)).unwrap();
            let op = OperatingPoint::of(&q, omega);
            prop_assert!((op.power_kw - kw).abs() <= 1e-9 * kw);
            let q = with_load(&p, omega, Load::TorqueNm(nm)).unwrap();
            let op = OperatingPoint::of(&q, omega);
            prop_assert!((op.pinion_torque_nm - nm).abs() <= 1e-9 * nm);
            // the torque entered and the power entered describe the same point
            let q2 = with_load(&p, omega, Load::PowerKw(op.power_kw)).unwrap();
            prop_assert!((q2.input_power_w - q.input_power_w).abs() <= 1e-9 * q.input_power_w);
        }
    }
}
