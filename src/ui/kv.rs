//! The sweep panel's dynamic-factor chart as plain data: the model's K_v of each sweep
//! column and the ISO 6336-1 Method B K_v of the same pair
//! ([`crate::analysis::engineering::iso_dynamic_factor`]), against Ω or the pinion speed in
//! rpm ([`crate::model::units`]).

use crate::analysis::engineering::{iso_dynamic_factor, IsoOptions};
use crate::analysis::sweep::{Direction, SweepParam};
use crate::gear::geometry::PairGeometry;
use crate::gear::iso6336::{DynamicFactor, IsoError, KvLimit, DEFAULT_GRADE, GRADES};
use crate::model::controls::Control;
use crate::model::units::{label, PhysicalScales, Quantity, Units};
use crate::model::GearPairParams;
use crate::protocol::Column;

/// Points of the ISO curve across the chart (smooth at any canvas width: the curve's kinks
/// are the region bounds N_S, 1.15 and 1.5).
pub const ISO_POINTS: usize = 400;

/// The chart's x axis: the paper's Ω or the pinion speed n₁ in rpm.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum KvAxis {
    /// Ω = ω_m / ω_n.
    #[default]
    Omega,
    /// n₁ in rpm.
    Rpm,
}

impl KvAxis {
    /// Both axes, in the switch's order.
    pub const ALL: [KvAxis; 2] = [KvAxis::Omega, KvAxis::Rpm];

    /// The switch's value (`#sweep-kv-x`).
    pub fn key(self) -> &'static str {
        match self {
            KvAxis::Omega => "omega",
            KvAxis::Rpm => "rpm",
        }
    }

    /// The axis of a switch value.
    pub fn from_key(key: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|a| a.key() == key)
    }

    /// The axis that goes with the page's units (Ω with the paper's, rpm with physical).
    pub fn of_units(units: Units) -> Self {
        match units {
            Units::Dimensionless => KvAxis::Omega,
            Units::Physical => KvAxis::Rpm,
        }
    }

    fn units(self) -> Units {
        match self {
            KvAxis::Omega => Units::Dimensionless,
            KvAxis::Rpm => Units::Physical,
        }
    }

    /// The x axis title ([`crate::model::units::label`] of the speed).
    pub fn title(self) -> &'static str {
        label(Quantity::Speed, self.units())
    }

    /// Ω as a value on this axis.
    pub fn x(self, scales: &PhysicalScales, omega: f64) -> f64 {
        scales.to_units(Quantity::Speed, self.units(), omega)
    }
}

/// Whether the K_v chart applies to a sweep of `param` (only a sweep of Ω).
pub fn applies(param: SweepParam) -> bool {
    param == SweepParam::Control(Control::Omega)
}

/// The accuracy grade typed in `#iso-grade`: an integer within ISO 1328-1's grades, else the
/// message shown beside the field.
pub fn parse_grade(text: &str) -> Result<u8, String> {
    let t = text.trim();
    let g: i64 = t.parse().map_err(|_| {
        format!(
            "accuracy grade must be a whole number {}..{} (default {DEFAULT_GRADE})",
            GRADES.start(),
            GRADES.end()
        )
    })?;
    match u8::try_from(g) {
        Ok(g) if GRADES.contains(&g) => Ok(g),
        _ => Err(IsoError::Grade(g.clamp(0, 255) as u8).to_string()),
    }
}

/// The model's K_v of each settled column on `axis`, up and down sweeps apart, in column
/// order (a column with K_v 0, i.e. not settled, or non-finite is left out).
pub fn model_series(
    columns: &[&Column],
    axis: KvAxis,
    scales: &PhysicalScales,
) -> [Vec<(f64, f64)>; 2] {
    let of = |dir: Direction| {
        columns
            .iter()
            .filter(|c| c.direction == dir)
            .filter(|c| c.dynamic_factor.is_finite() && c.dynamic_factor > 0.0)
            .map(|c| (axis.x(scales, c.value), c.dynamic_factor))
            .collect::<Vec<_>>()
    };
    [of(Direction::Up), of(Direction::Down)]
}

/// The ISO curve's n points (n ≥ 2, end points included) over Ω in `omega` at grade
/// `grade`: each point's x on `axis` and Method B's answer there.
fn iso_points<'a>(
    params: &'a GearPairParams,
    pair: &'a PairGeometry,
    omega: (f64, f64),
    n: usize,
    grade: u8,
    axis: KvAxis,
) -> impl Iterator<Item = (f64, Result<DynamicFactor, IsoError>)> + 'a {
    let options = IsoOptions::at_grade(grade);
    let scales = PhysicalScales::of(params);
    let n = n.max(2);
    (0..n).map(move |i| {
        let w = omega.0 + (omega.1 - omega.0) * i as f64 / (n - 1) as f64;
        (
            axis.x(&scales, w),
            iso_dynamic_factor(params, pair, w, &options),
        )
    })
}

/// The ISO 6336-1 Method B K_v of the pair at grade `grade` over Ω in `omega` (n points,
/// end points included), on `axis`. A grade outside the standard's range is an error; a
/// point where the standard's other inputs leave its range is left out.
pub fn iso_series(
    params: &GearPairParams,
    pair: &PairGeometry,
    omega: (f64, f64),
    n: usize,
    grade: u8,
    axis: KvAxis,
) -> Result<Vec<(f64, f64)>, IsoError> {
    if !GRADES.contains(&grade) {
        return Err(IsoError::Grade(grade));
    }
    let mut out = Vec::with_capacity(n.max(2));
    for (x, r) in iso_points(params, pair, omega, n, grade, axis) {
        match r {
            Ok(d) if d.kv.is_finite() => out.push((x, d.kv)),
            Err(e @ IsoError::Grade(_)) => return Err(e),
            _ => {}
        }
    }
    Ok(out)
}

/// Where on `axis` the ISO curve of [`iso_series`] is not Method B's to give: the x range of
/// the points at which K_v exceeds 2 in the main resonance, so that ISO 6336-1 calls for
/// Method A there ([`KvLimit::MethodARequired`]); `None` where it does nowhere. The chart
/// labels that stretch with [`KvLimit::label`].
pub fn method_a_range(
    params: &GearPairParams,
    pair: &PairGeometry,
    omega: (f64, f64),
    n: usize,
    grade: u8,
    axis: KvAxis,
) -> Option<(f64, f64)> {
    iso_points(params, pair, omega, n, grade, axis)
        .filter(|(_, r)| {
            r.as_ref()
                .is_ok_and(|d| d.limit == KvLimit::MethodARequired)
        })
        .map(|(x, _)| x)
        .fold(None, |r, x| match r {
            None => Some((x, x)),
            Some((lo, hi)) => Some((f64::min(lo, x), f64::max(hi, x))),
        })
}

/// The K_v chart's data as CSV rows (the file's header carries the settings, and in rpm the
/// `# units` line): `direction,omega|n1_rpm,dynamic_factor,iso_kv`, one row per column in
/// column order, `iso_kv` the ISO 6336-1 K_v of the same pair at the column's Ω and `grade`
/// (empty where the standard's inputs leave its range, or the grade is outside it).
pub fn csv_rows(
    columns: &[&Column],
    axis: KvAxis,
    params: &GearPairParams,
    pair: &PairGeometry,
    grade: u8,
) -> String {
    let scales = PhysicalScales::of(params);
    let options = IsoOptions::at_grade(grade);
    let omega = Control::Omega;
    let x = crate::model::units::column_name(
        Some(Quantity::Speed),
        axis.units(),
        omega.key(),
        omega.def().column,
    );
    let mut s = format!("direction,{x},dynamic_factor,iso_kv\n");
    for c in columns {
        let iso = match iso_dynamic_factor(params, pair, c.value, &options) {
            Ok(d) if d.kv.is_finite() && GRADES.contains(&grade) => d.kv.to_string(),
            _ => String::new(),
        };
        s += &format!(
            "{},{},{},{iso}\n",
            c.direction.name(),
            axis.x(&scales, c.value),
            c.dynamic_factor
        );
    }
    s
}

/// The units a K_v file's x column is in (rpm is physical: its header gets the units line).
pub fn csv_units(axis: KvAxis) -> Units {
    axis.units()
}
