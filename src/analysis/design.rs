//! A design study: one geometry input varied over a range at a fixed operating point (pinion
//! speed and load), and for each value what a designer reads off: the contact ratio, the mean
//! mesh stiffness and its ripple, the steady motion, the model's K_v, the dynamic
//! transmission error, tooth separations and the ISO 6336-1 K_v.
//!
//! Each value is the geometry's TVMS (potential-energy method, [`TvmsCache`] computes it once
//! per geometry), the pair with that stiffness at the operating point, and the steady state
//! from rest over the window, observed by [`DesignAccumulator`] in the same pass, exactly as
//! `hcrg classify --stiffness geometry` solves one point. A value whose geometry is impossible
//! (undercut, pointed tip, interference, contact ratio below one, …) or whose speed leaves Ω's
//! range is a row with its reason, never an abort.

use serde::{Deserialize, Serialize};

use crate::analysis::continuation::Family;
use crate::analysis::engineering::{iso_dynamic_factor, DesignAccumulator, IsoOptions};
use crate::analysis::point::analyse_observed;
use crate::analysis::sweep::{SweepParam, SweepRunError};
use crate::analysis::{Motion, Window};
use crate::gear::iso6336::KvLimit;
use crate::gear::{compute_tvms, GearPairGeometry, GeometryError, GeometryField, TvmsReport};
use crate::model::units::{omega_at_rpm, with_load, Load};
use crate::model::{Control, Controls, DimensionlessSystem, GearPairParams, GearSystem, REST};

/// The geometry inputs a study can vary, in the order the help lists them.
pub const VARIABLE_FIELDS: [GeometryField; 8] = [
    GeometryField::Teeth(0),
    GeometryField::Teeth(1),
    GeometryField::Module,
    GeometryField::PressureAngle,
    GeometryField::Addendum,
    GeometryField::ProfileShift(0),
    GeometryField::ProfileShift(1),
    GeometryField::FaceWidth,
];

/// The variable field of a key (`teeth1`, `module-mm`, … as [`GeometryField::key`] has it).
pub fn variable_field(key: &str) -> Option<GeometryField> {
    VARIABLE_FIELDS.into_iter().find(|f| f.key() == key)
}

/// `geometry` with `field` set to `value` in its display unit ([`GeometryField::unit`]: mm,
/// degrees, or a coefficient; teeth a whole number). Err: why the value cannot be set.
pub fn set_field(
    geometry: &mut GearPairGeometry,
    field: GeometryField,
    value: f64,
) -> Result<(), String> {
    use GeometryField as F;
    if !value.is_finite() {
        return Err(format!("{value} is not a finite number"));
    }
    match field {
        F::Teeth(i) => {
            if value.fract() != 0.0 || !(0.0..=f64::from(u32::MAX)).contains(&value) {
                return Err(format!("{value} teeth is not a whole number of teeth"));
            }
            geometry.teeth[i.min(1)] = value as u32;
        }
        F::Module => geometry.module_m = field.to_si(value),
        F::PressureAngle => geometry.pressure_angle_deg = value,
        F::Addendum => geometry.addendum_coefficient = value,
        F::ProfileShift(i) => geometry.profile_shift[i.min(1)] = value,
        F::FaceWidth => geometry.face_width_m = field.to_si(value),
        other => return Err(format!("{} is not a variable field", other.key())),
    }
    Ok(())
}

/// Which of the geometry's derived inputs are derived again at every value (the ones the
/// user left unset), so that, say, a larger module keeps the hub bore inside the root.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Derived {
    /// Both hub bores from [`GearPairGeometry::derived_hub_bore_radius_m`].
    pub hub_bore: bool,
    /// The centre distance from [`GearPairGeometry::derived_center_distance_m`].
    pub center_distance: bool,
}

/// The study's inputs, plain data.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignStudyInput {
    /// The pair's geometry at which the other inputs stay.
    pub geometry: GearPairGeometry,
    /// The derived inputs to derive again at every value.
    pub derived: Derived,
    /// The varied input (one of [`VARIABLE_FIELDS`]).
    pub field: GeometryField,
    /// Its values, in its display unit.
    pub values: Vec<f64>,
    /// Masses, inertias, bearings, power, force model (mesh stiffness, teeth, module and
    /// pressure angle are replaced by the geometry's).
    pub params: GearPairParams,
    /// The other controls (Ω is set from the speed at every value).
    pub controls: Controls,
    /// n₁, pinion speed, rpm.
    pub pinion_rpm: f64,
    /// T₁, pinion torque, N·m, held at every value; `None`: the params' input power.
    pub torque_nm: Option<f64>,
    /// Transient, sampled periods, steps per period.
    pub window: Window,
    /// ISO 6336-1 Method B choices.
    pub iso: IsoOptions,
}

/// One valid value's results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignPoint {
    /// Ω at the speed for this geometry's natural frequency.
    pub omega: f64,
    /// ε, transverse contact ratio.
    pub contact_ratio: f64,
    /// k_0, mean mesh stiffness, N/m.
    pub k_mean_n_per_m: f64,
    /// (k_max − k_min) / k_0 of the computed TVMS, %.
    pub k_ripple_pct: f64,
    /// The steady motion (window classification, as a sweep labels it).
    pub motion: Motion,
    /// K_v = max F_d / F_m over the sampled window.
    pub dynamic_factor: f64,
    /// DTE peak-to-peak, µm.
    pub dte_pp_um: f64,
    /// DTE rms, µm.
    pub dte_rms_um: f64,
    /// Tooth separations per mesh period.
    pub separations_per_period: f64,
    /// ISO 6336-1 Method B K_v after its limits (`None` where its inputs leave its range).
    pub iso_kv: Option<f64>,
    /// Which ISO limit applied.
    pub iso_limit: Option<KvLimit>,
}

/// Why a value gives no pair to solve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Invalid {
    /// The value cannot be set (a fractional number of teeth, not finite).
    Value {
        /// What is wrong.
        reason: String,
    },
    /// The geometry describes no pair (undercut, pointed tip, interference, ε below one, …).
    Geometry {
        /// The input the geometry check names.
        field: GeometryField,
        /// The check's words.
        reason: String,
    },
    /// The operating speed is outside Ω's range for this pair's natural frequency.
    Speed {
        /// Ω the speed comes to.
        omega: f64,
    },
    /// The model refuses the pair at this point (load or parameters out of its range).
    Model {
        /// The model's words.
        reason: String,
    },
}

impl Invalid {
    /// One line for a CSV comment or a message.
    pub fn reason(&self, pinion_rpm: f64) -> String {
        match self {
            Invalid::Value { reason } | Invalid::Model { reason } => reason.clone(),
            Invalid::Geometry { field, reason } => format!("{}: {reason}", field.key()),
            Invalid::Speed { omega } => format!(
                "{pinion_rpm} rpm is Ω = {omega:.4} for this pair, outside Ω's range {}",
                Control::Omega.range()
            ),
        }
    }
}

/// One value of the study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignRow {
    /// The value, in the field's display unit.
    pub value: f64,
    /// Its results, or why the value gives no pair to solve.
    pub outcome: Result<DesignPoint, Invalid>,
}

/// The study's result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignStudy {
    /// The varied input.
    pub field: GeometryField,
    /// n₁, rpm (for the reasons of [`Invalid::Speed`]).
    pub pinion_rpm: f64,
    /// One row per value, in the input's order.
    pub rows: Vec<DesignRow>,
}

/// Samples per mesh period and Fourier order of a geometry's TVMS (those of
/// [`GearPairParams::with_gear_geometry`], so a study's value equals the one-point solve).
const TVMS_SAMPLES: usize = 360;
/// See [`TVMS_SAMPLES`].
const TVMS_ORDER: usize = 8;

/// The TVMS of each geometry met, computed once (a study over the same values at another
/// operating point, or another study through the same geometry, reuses it).
#[derive(Debug, Default)]
pub struct TvmsCache {
    entries: Vec<(GearPairGeometry, Result<TvmsReport, GeometryError>)>,
}

impl TvmsCache {
    /// An empty cache.
    pub fn new() -> Self {
        Self::default()
    }

    /// The TVMS of `geometry` (its check's first error when it describes no pair).
    pub fn get(&mut self, geometry: &GearPairGeometry) -> &Result<TvmsReport, GeometryError> {
        let i = match self.entries.iter().position(|(g, _)| g == geometry) {
            Some(i) => i,
            None => {
                let r = match geometry.errors().into_iter().next() {
                    Some(e) => Err(e),
                    None => compute_tvms(geometry, TVMS_SAMPLES, TVMS_ORDER),
                };
                self.entries.push((geometry.clone(), r));
                self.entries.len() - 1
            }
        };
        &self.entries[i].1
    }

    /// Geometries computed so far.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether nothing was computed yet.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}

/// The geometry at `value` with the derived inputs derived again.
pub fn geometry_at(input: &DesignStudyInput, value: f64) -> Result<GearPairGeometry, Invalid> {
    let mut g = input.geometry.clone();
    set_field(&mut g, input.field, value).map_err(|reason| Invalid::Value { reason })?;
    if input.derived.hub_bore {
        g.hub_bore_radius_m = [g.derived_hub_bore_radius_m(); 2];
    }
    if input.derived.center_distance {
        g.center_distance_m = g.derived_center_distance_m();
    }
    Ok(g)
}

/// A geometry check's error as the reason a value gives no pair.
fn geometry_invalid(e: &GeometryError) -> Invalid {
    Invalid::Geometry {
        field: e.field(),
        reason: e.reason(),
    }
}

/// How the operating speed is held while a design input varies.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Speed {
    /// The pinion speed n₁ in rpm is held: Ω follows each pair's natural frequency
    /// ([`omega_at_rpm`], as `--rpm` sets it).
    Rpm(f64),
    /// Ω of the controls is held (as `--omega` sets it).
    Omega,
}

/// The pair `params` with the TVMS `report` of `geometry` (when given) at the operating
/// point: its parameters (the load at the speed) and controls (Ω of the speed, the other
/// controls `controls`'). The one conversion a design study and a design sweep share.
pub fn pair_at(
    params: &GearPairParams,
    controls: &Controls,
    tvms: Option<(&GearPairGeometry, &TvmsReport)>,
    speed: Speed,
    torque_nm: Option<f64>,
) -> Result<(GearPairParams, Controls), Invalid> {
    let model = |e: &dyn std::fmt::Display| Invalid::Model {
        reason: e.to_string(),
    };
    let params = match tvms {
        Some((g, report)) => params.with_tvms(g, report),
        None => params.clone(),
    };
    let omega = match speed {
        Speed::Rpm(rpm) => {
            let omega = omega_at_rpm(&params, rpm).map_err(|e| model(&e))?;
            Control::Omega
                .check(omega)
                .map_err(|_| Invalid::Speed { omega })?
        }
        Speed::Omega => controls.omega,
    };
    let params = match torque_nm {
        Some(t) => with_load(&params, omega, Load::TorqueNm(t)).map_err(|e| model(&e))?,
        None => params,
    };
    let controls = Controls { omega, ..*controls };
    Ok((params, controls))
}

/// The pair at `value` ready to integrate: its parameters (the geometry's stiffness, the
/// load at the speed) and controls (Ω of the speed), with the TVMS report.
fn point_setup(
    input: &DesignStudyInput,
    value: f64,
    cache: &mut TvmsCache,
) -> Result<(GearPairParams, Controls, TvmsReport, GearPairGeometry), Invalid> {
    let g = geometry_at(input, value)?;
    let report = cache.get(&g).as_ref().map_err(geometry_invalid)?.clone();
    let (params, controls) = pair_at(
        &input.params,
        &input.controls,
        Some((&g, &report)),
        Speed::Rpm(input.pinion_rpm),
        input.torque_nm,
    )?;
    Ok((params, controls, report, g))
}

/// One value of the study.
pub fn design_point(
    input: &DesignStudyInput,
    value: f64,
    cache: &mut TvmsCache,
) -> Result<DesignPoint, Invalid> {
    let (params, controls, report, g) = point_setup(input, value, cache)?;
    let sys = GearSystem::from_controls(&params, &controls, input.window.steps_per_period as usize)
        .map_err(|e| Invalid::Model {
            reason: e.to_string(),
        })?;
    let mut acc = DesignAccumulator::new(&sys, &params);
    let a = analyse_observed(&sys, REST, &input.window, false, &mut acc);
    let d = acc.finish();
    let [k_min, k_max] = report.stiffness_range_n_per_m;
    let iso = g
        .validate()
        .ok()
        .and_then(|pair| iso_dynamic_factor(&params, &pair, controls.omega, &input.iso).ok());
    Ok(DesignPoint {
        omega: controls.omega,
        contact_ratio: report.contact_ratio,
        k_mean_n_per_m: report.k0,
        k_ripple_pct: (k_max - k_min) / report.k0 * 100.0,
        motion: a.motion,
        dynamic_factor: d.dynamic_factor,
        dte_pp_um: d.dte_pp_um,
        dte_rms_um: d.dte_rms_um,
        separations_per_period: d.separations_per_period,
        iso_kv: iso.map(|r| r.kv),
        iso_limit: iso.map(|r| r.limit),
    })
}

/// The study over every value, the TVMS of each geometry from `cache` (computed there once).
pub fn design_study_cached(input: &DesignStudyInput, cache: &mut TvmsCache) -> DesignStudy {
    DesignStudy {
        field: input.field,
        pinion_rpm: input.pinion_rpm,
        rows: input
            .values
            .iter()
            .map(|&value| DesignRow {
                value,
                outcome: design_point(input, value, cache),
            })
            .collect(),
    }
}

/// [`design_study_cached`] with a cache of its own.
pub fn design_study(input: &DesignStudyInput) -> DesignStudy {
    design_study_cached(input, &mut TvmsCache::new())
}

/// An input of a study's range, named where it is refused (the CLI's `--from`, `--to`,
/// `--points`; the page's range boxes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StudyField {
    /// First value.
    From,
    /// Last value.
    To,
    /// Number of values.
    Points,
}

impl StudyField {
    /// The CLI flag's name (without `--`).
    pub fn flag(self) -> &'static str {
        match self {
            StudyField::From => "from",
            StudyField::To => "to",
            StudyField::Points => "points",
        }
    }
}

/// The values of a study from `from` to `to` in `points` steps ([`linspace`]), with the range
/// checked: both ends finite, `to ≥ from`, `points` in `limit` (the CLI's
/// [`CLI_DESIGN_POINTS`](crate::model::limits::CLI_DESIGN_POINTS), the page's
/// [`PAGE_DESIGN_POINTS`](crate::model::limits::PAGE_DESIGN_POINTS)). Err: the input at
/// fault and why, in words that fit beside either.
pub fn study_values(
    from: f64,
    to: f64,
    points: usize,
    limit: crate::model::Range,
) -> Result<Vec<f64>, (StudyField, String)> {
    for (field, v) in [(StudyField::From, from), (StudyField::To, to)] {
        if !v.is_finite() {
            return Err((field, format!("must be a finite number, got {v}")));
        }
    }
    if to < from {
        return Err((StudyField::To, format!("must be ≥ from ({from}), got {to}")));
    }
    if limit.check_count(points).is_err() {
        return Err((
            StudyField::Points,
            format!("must be a whole number in {limit}, got {points}"),
        ));
    }
    Ok(linspace(from, to, points))
}

/// Why a study as a whole answers nothing: every value invalid.
#[derive(Debug, Clone, PartialEq)]
pub enum Refusal {
    /// The speed is outside Ω's range (for every geometry): the speed is at fault.
    Speed(String),
    /// No value of the range gives a pair: the range is at fault (the first value's reason).
    Range(String),
}

/// `None` when some value of `study` was solved; else why none was.
pub fn refusal(study: &DesignStudy) -> Option<Refusal> {
    let invalid: Vec<&Invalid> = study
        .rows
        .iter()
        .map(|r| r.outcome.as_ref().err())
        .collect::<Option<Vec<_>>>()?;
    let first = invalid.first()?;
    Some(
        match invalid.iter().find(|i| matches!(i, Invalid::Speed { .. })) {
            Some(speed) => Refusal::Speed(speed.reason(study.pinion_rpm)),
            None => Refusal::Range(first.reason(study.pinion_rpm)),
        },
    )
}

/// `points` values from `from` to `to`, ends included (one point: `from`), each rounded to
/// 12 significant digits so that a typed grid gives its decimal values (1.4, not
/// 1.4000000000000001) and a whole-number grid of teeth whole numbers.
pub fn linspace(from: f64, to: f64, points: usize) -> Vec<f64> {
    let tidy = |x: f64| format!("{x:.11e}").parse::<f64>().unwrap_or(x);
    match points {
        0 => Vec::new(),
        1 => vec![from],
        n => (0..n)
            .map(|i| tidy(from + (to - from) * i as f64 / (n - 1) as f64))
            .collect(),
    }
}

/// The study as CSV: `# invalid <value> = <reason>` lines for the values that give no pair,
/// then `value,contact_ratio,k_mean_n_per_m,k_ripple_pct,motion,dynamic_factor,dte_pp_um,
/// dte_rms_um,separations_per_period,iso_kv`, one row per value in order (an invalid value's
/// row has motion `invalid` and the other columns empty; `iso_kv` is empty where the
/// standard's inputs leave its range).
pub fn csv_rows(study: &DesignStudy) -> String {
    let mut s = String::new();
    for r in &study.rows {
        if let Err(why) = &r.outcome {
            s += &format!("# invalid {} = {}\n", r.value, why.reason(study.pinion_rpm));
        }
    }
    s += "value,contact_ratio,k_mean_n_per_m,k_ripple_pct,motion,dynamic_factor,dte_pp_um,\
          dte_rms_um,separations_per_period,iso_kv\n";
    for r in &study.rows {
        s += &match &r.outcome {
            Ok(p) => format!(
                "{},{},{},{},{},{},{},{},{},{}\n",
                r.value,
                p.contact_ratio,
                p.k_mean_n_per_m,
                p.k_ripple_pct,
                p.motion.label(),
                p.dynamic_factor,
                p.dte_pp_um,
                p.dte_rms_um,
                p.separations_per_period,
                p.iso_kv.map(|k| k.to_string()).unwrap_or_default()
            ),
            Err(_) => format!("{},,,,invalid,,,,,\n", r.value),
        };
    }
    s
}

/// The pair a design sweep, map or branch varies, plain data: the gear geometry, the other
/// physical inputs, the fixed controls and how the speed and load are held. Each value of a
/// swept design input ([`SweepParam::is_design`]) is this pair with that input set
/// ([`DesignPair::with`]), solved as `hcrg classify` solves one point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignPair {
    /// The pair's geometry (`None`: no valid geometry was given; then only the speed and the
    /// controls can vary and the stiffness is `params`').
    pub geometry: Option<GearPairGeometry>,
    /// The derived inputs to derive again when a geometry input changes.
    pub derived: Derived,
    /// Whether the mesh stiffness is the geometry's TVMS (always when a geometry input is
    /// swept), else `params`' own (the paper's Table 2).
    pub geometry_stiffness: bool,
    /// Masses, inertias, bearings, power, force model and, without `geometry_stiffness`,
    /// the stiffness.
    pub params: GearPairParams,
    /// The fixed controls (Ω among them when the speed is [`Speed::Omega`]).
    pub controls: Controls,
    /// How the speed is held.
    pub speed: Speed,
    /// T₁, pinion torque, N·m, held at every value; `None`: the params' input power.
    pub torque_nm: Option<f64>,
}

impl DesignPair {
    /// This pair with `param` set to `value`: a control (Ω then held as Ω), a geometry input
    /// (in its flag's unit, the unset derived inputs derived again; the stiffness is then the
    /// geometry's) or the speed in rpm.
    pub fn with(&self, param: SweepParam, value: f64) -> Result<DesignPair, Invalid> {
        let mut p = self.clone();
        match param {
            SweepParam::Control(_) | SweepParam::BothBearings => {
                p.controls = param.apply(&self.controls, value);
                if param == SweepParam::Omega {
                    p.speed = Speed::Omega;
                }
            }
            SweepParam::Rpm => p.speed = Speed::Rpm(value),
            SweepParam::Geometry(field) => {
                let Some(g) = p.geometry.as_mut() else {
                    return Err(Invalid::Value {
                        reason: format!("--{}: no gear geometry to vary", field.key()),
                    });
                };
                set_field(g, field, value).map_err(|reason| Invalid::Value { reason })?;
                if self.derived.hub_bore {
                    g.hub_bore_radius_m = [g.derived_hub_bore_radius_m(); 2];
                }
                if self.derived.center_distance {
                    g.center_distance_m = g.derived_center_distance_m();
                }
                p.geometry_stiffness = true;
            }
        }
        Ok(p)
    }

    /// The pair's parameters and controls at its operating point ([`pair_at`]), the TVMS of
    /// its geometry from `tvms`.
    pub fn solved_with(&self, tvms: &SharedTvms) -> Result<(GearPairParams, Controls), Invalid> {
        let report = match (&self.geometry, self.geometry_stiffness) {
            (Some(g), true) => Some((g, tvms.get(g).map_err(|e| geometry_invalid(&e))?)),
            (None, true) => {
                return Err(Invalid::Value {
                    reason: "no gear geometry for the mesh stiffness".into(),
                })
            }
            (_, false) => None,
        };
        pair_at(
            &self.params,
            &self.controls,
            report.as_ref().map(|(g, r)| (*g, r)),
            self.speed,
            self.torque_nm,
        )
    }

    /// The ISO 6336-1 Method B K_v of this pair solved as `params` at `controls`
    /// ([`Self::solved_with`]): of its geometry at its Ω ([`iso_dynamic_factor`]); `None`
    /// without a geometry that describes a pair, or where the standard's inputs leave its
    /// range.
    pub fn iso_kv(
        &self,
        params: &GearPairParams,
        controls: &Controls,
        options: &IsoOptions,
    ) -> Option<f64> {
        let geometry = self.geometry.as_ref()?.validate().ok()?;
        iso_dynamic_factor(params, &geometry, controls.omega, options)
            .ok()
            .map(|d| d.kv)
    }

    /// The speed in rpm for reasons ([`Invalid::reason`]): the held rpm, else Ω's.
    fn rpm(&self) -> f64 {
        match self.speed {
            Speed::Rpm(n) => n,
            Speed::Omega => crate::model::units::PhysicalScales::of(&self.params)
                .pinion_rpm(self.controls.omega),
        }
    }
}

/// A [`TvmsCache`] shared by threads (the rows of a map): each geometry's TVMS computed once,
/// outside the lock.
#[derive(Debug, Default)]
pub struct SharedTvms {
    cache: std::sync::Mutex<Vec<(GearPairGeometry, Result<TvmsReport, GeometryError>)>>,
}

impl SharedTvms {
    /// An empty cache.
    pub fn new() -> Self {
        Self::default()
    }

    /// The TVMS of `geometry` (its check's first error when it describes no pair), as
    /// [`TvmsCache::get`] computes it.
    pub fn get(&self, geometry: &GearPairGeometry) -> Result<TvmsReport, GeometryError> {
        let lock = || self.cache.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, r)) = lock().iter().find(|(g, _)| g == geometry) {
            return r.clone();
        }
        let r = TvmsCache::new().get(geometry).clone();
        let mut c = lock();
        if !c.iter().any(|(g, _)| g == geometry) {
            c.push((geometry.clone(), r.clone()));
        }
        r
    }

    /// Geometries computed so far.
    pub fn len(&self) -> usize {
        self.cache.lock().map_or(0, |c| c.len())
    }

    /// Whether nothing was computed yet.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// One value's pair, or why it has none (one line).
type Solved = Result<(GearPairParams, Controls), String>;

/// The systems of a design sweep: `param` over a [`DesignPair`], each value's pair
/// ([`DesignPair::with`], [`DesignPair::solved_with`]) computed once and kept; a value that
/// gives no pair is [`SweepRunError::Invalid`] with its reason, which the sweep writes as a
/// row with motion `invalid`.
pub struct DesignFamily<'a> {
    base: Result<DesignPair, Invalid>,
    param: SweepParam,
    steps: u32,
    tvms: &'a SharedTvms,
    solved: std::sync::Mutex<Vec<(u64, Solved)>>,
}

impl<'a> DesignFamily<'a> {
    /// `param` over `base` on `steps` steps per period, the TVMS from `tvms`.
    pub fn new(base: DesignPair, param: SweepParam, steps: u32, tvms: &'a SharedTvms) -> Self {
        Self::over(Ok(base), param, steps, tvms)
    }

    /// [`Self::new`] over a base that may itself give no pair (a map row whose y value is
    /// impossible: every value of the row is then invalid for that reason).
    pub fn over(
        base: Result<DesignPair, Invalid>,
        param: SweepParam,
        steps: u32,
        tvms: &'a SharedTvms,
    ) -> Self {
        Self {
            base,
            param,
            steps,
            tvms,
            solved: std::sync::Mutex::new(Vec::new()),
        }
    }

    /// The pair at `value`: its parameters and controls, or why it has none.
    pub fn pair_at(&self, value: f64) -> Solved {
        let key = value.to_bits();
        let lock = || self.solved.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, r)) = lock().iter().find(|(k, _)| *k == key) {
            return r.clone();
        }
        let r = self.solve(value);
        lock().push((key, r.clone()));
        r
    }

    fn solve(&self, value: f64) -> Solved {
        let base = self.base.as_ref().map_err(|e| e.reason(f64::NAN))?;
        let pair = base
            .with(self.param, value)
            .map_err(|e| e.reason(base.rpm()))?;
        pair.solved_with(self.tvms)
            .map_err(|e| e.reason(pair.rpm()))
    }

    /// The ISO 6336-1 Method B K_v at `value` (`None` where the value gives no pair or the
    /// standard's inputs leave its range), of the value's geometry ([`DesignPair::iso_kv`]).
    pub fn iso_kv(&self, value: f64, options: &IsoOptions) -> Option<f64> {
        let (params, controls) = self.pair_at(value).ok()?;
        let base = self.base.as_ref().ok()?;
        let pair = base.with(self.param, value).ok()?;
        pair.iso_kv(&params, &controls, options)
    }
}

impl Family for DesignFamily<'_> {
    fn system_at(&self, value: f64) -> Result<GearSystem, SweepRunError> {
        Ok(GearSystem::new(
            self.constants_at(value)?,
            self.steps as usize,
        ))
    }

    fn constants_at(&self, value: f64) -> Result<DimensionlessSystem, SweepRunError> {
        let (params, controls) = self.pair_at(value).map_err(SweepRunError::Invalid)?;
        controls.validate()?;
        Ok(DimensionlessSystem::derive(
            &params.with_controls(&controls),
            controls.omega,
        )?)
    }
}
