//! The checks of a gear-pair geometry's inputs: each input's allowed range ([`Bounds`] and
//! the `*_BOUNDS` constants with their reasons), the errors that name the input they are about
//! ([`GeometryError`], [`GeometryField`]) and [`input_errors`], every input checked on its
//! own. The checks of the pair as a whole are [`PairGeometry::new`]'s.
//!
//! [`PairGeometry::new`]: super::PairGeometry::new

use serde::{Deserialize, Serialize};
use std::fmt;

use super::GearPairGeometry;

/// Bounds of an input's allowed range, in SI units: `lo < v` (or `lo ≤ v`) and `v ≤ hi`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Lower bound.
    pub lo: f64,
    /// Upper bound (inclusive).
    pub hi: f64,
    /// Whether the lower bound is excluded.
    pub lo_open: bool,
}

impl Bounds {
    /// Whether `v` lies inside.
    pub fn contains(&self, v: f64) -> bool {
        (if self.lo_open {
            v > self.lo
        } else {
            v >= self.lo
        }) && v <= self.hi
    }
}

/// Why a geometry was rejected. Each error names its input as a [`GeometryField`];
/// [`GeometryError::reason`] says what is wrong without naming it (in the units of
/// [`GeometryField::unit`]), so a page or a command line can put its own label in front.
#[derive(Debug, Clone, PartialEq)]
pub enum GeometryError {
    /// An input is NaN or infinite.
    NotFinite {
        /// The input.
        field: GeometryField,
    },
    /// An input lies outside its allowed range (`value` in SI units).
    OutOfRange {
        /// The input.
        field: GeometryField,
        /// Its value, SI units.
        value: f64,
        /// What is allowed, SI units.
        allowed: Bounds,
    },
    /// Too few teeth to be a gear.
    TooFewTeeth {
        /// 0 pinion, 1 gear.
        gear: usize,
        /// Its teeth.
        teeth: u32,
        /// Fewest accepted ([`MIN_TEETH`]).
        min: u32,
    },
    /// The rack cuts away the involute near the base circle.
    Undercut {
        /// 0 pinion, 1 gear.
        gear: usize,
        /// Its teeth.
        teeth: u32,
        /// Fewest teeth without undercut for this shift and rack.
        min_teeth: f64,
    },
    /// The two tip fillets of the rack overlap: ρ* too large for the rack tooth.
    RackFilletTooLarge {
        /// ρ*.
        value: f64,
        /// Largest ρ* that fits.
        max: f64,
    },
    /// The shift lifts the rack's tip-fillet centre above the rolling line
    /// (`x ≥ h_a* + c* − ρ*`).
    ShiftTooLarge {
        /// 0 pinion, 1 gear.
        gear: usize,
        /// The shift x.
        value: f64,
        /// `h_a* + c* − ρ*`.
        max: f64,
    },
    /// The tip circle lies at or below the start of the involute (addendum too small).
    TipBelowForm {
        /// 0 pinion, 1 gear.
        gear: usize,
    },
    /// The hub bore reaches the root circle: there is no gear body under the teeth.
    BoreNotBelowRoot {
        /// 0 pinion, 1 gear.
        gear: usize,
        /// r_int, m.
        bore_m: f64,
        /// r_f, m.
        root_m: f64,
    },
    /// The tooth tip comes to a point (or below) before the tip circle.
    PointedTip {
        /// 0 pinion, 1 gear.
        gear: usize,
        /// Chordal thickness at the tip circle, m.
        tip_thickness_m: f64,
    },
    /// One gear's tip reaches the other's root circle.
    TipClash {
        /// The gear whose tip clashes: 0 pinion, 1 gear.
        gear: usize,
        /// `a' − r_a − r_f(mate)`, m (≤ 0).
        clearance_m: f64,
    },
    /// The mating tip reaches below the start of the involute (into the fillet).
    TipFilletInterference {
        /// The gear whose flank is reached: 0 pinion, 1 gear.
        gear: usize,
        /// Radius the mating tip reaches, m.
        contact_radius_m: f64,
        /// Start of the involute, m.
        form_radius_m: f64,
    },
    /// The centre distance is below the zero-backlash distance (the flanks would overlap).
    CenterDistanceTooSmall {
        /// a', m.
        value_m: f64,
        /// The zero-backlash a', m.
        min_m: f64,
    },
    /// The transverse contact ratio is below 1: the mesh is not continuous.
    ContactRatioBelowOne {
        /// ε.
        contact_ratio: f64,
    },
    /// A sampling parameter of the analysis is out of range.
    Sampling {
        /// "samples" or "order".
        input: &'static str,
        /// Its value.
        value: usize,
        /// What is allowed.
        allowed: String,
    },
}

/// "the pinion's" / "the gear's".
fn whose(gear: usize) -> &'static str {
    if gear == 0 {
        "the pinion's"
    } else {
        "the gear's"
    }
}

/// A number for a message (no trailing zeros beyond what it needs).
fn num(v: f64) -> String {
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

impl GeometryError {
    /// The input this error is about, as a value.
    pub fn field(&self) -> GeometryField {
        use GeometryError::*;
        use GeometryField as F;
        match *self {
            NotFinite { field } | OutOfRange { field, .. } => field,
            TooFewTeeth { gear, .. } | Undercut { gear, .. } => F::Teeth(gear),
            RackFilletTooLarge { .. } => F::RackTipRadius,
            ShiftTooLarge { gear, .. } => F::ProfileShift(gear),
            TipBelowForm { .. } | PointedTip { .. } => F::Addendum,
            BoreNotBelowRoot { gear, .. } => F::HubBore(gear),
            TipClash { .. } | CenterDistanceTooSmall { .. } => F::CenterDistance,
            TipFilletInterference { .. } | ContactRatioBelowOne { .. } => F::Pair,
            Sampling { .. } => F::Sampling,
        }
    }

    /// What is wrong, without naming the input (the page puts its label in front, the
    /// command line its flag); numbers in the input's display unit ([`GeometryField::unit`]).
    pub fn reason(&self) -> String {
        use GeometryError::*;
        let mm = |v: f64| num(v * 1e3);
        match self {
            NotFinite { .. } => "not a finite number".into(),
            OutOfRange {
                field,
                value,
                allowed,
            } => {
                let (unit, k) = field.unit();
                let u = if unit.is_empty() {
                    String::new()
                } else {
                    format!(" {unit}")
                };
                format!(
                    "{}{u} is outside {}{}, {}]{u}",
                    num(value * k),
                    if allowed.lo_open { "(" } else { "[" },
                    num(allowed.lo * k),
                    num(allowed.hi * k),
                )
            }
            TooFewTeeth { teeth, min, .. } => {
                format!("{teeth} is too few: at least {min} teeth")
            }
            Undercut {
                teeth, min_teeth, ..
            } => format!(
                "{teeth} teeth are undercut by the rack: at least {min_teeth:.1} teeth for this \
                 profile shift (or raise the profile shift, or lower the addendum or tip clearance)"
            ),
            RackFilletTooLarge { value, max } => format!(
                "{} is too large: the rack's tip fillets overlap; at most {max:.4} for this \
                 addendum, tip clearance and pressure angle",
                num(*value)
            ),
            ShiftTooLarge { value, max, .. } => format!(
                "{} is too large: the rack's tip fillet would cut above the pitch circle; \
                 below hₐ* + c* − ρ* = {max:.4}",
                num(*value)
            ),
            TipBelowForm { gear } => format!(
                "too small: {} tip circle lies below the start of its involute",
                whose(*gear)
            ),
            BoreNotBelowRoot { gear, bore_m, root_m } => format!(
                "{} mm must be less than {} root radius, {} mm",
                mm(*bore_m),
                whose(*gear),
                mm(*root_m)
            ),
            PointedTip {
                gear,
                tip_thickness_m,
            } => format!(
                "too large: {} teeth come to a point below the tip circle (tip thickness {:.3} mm); \
                 lower the addendum or the profile shift",
                whose(*gear),
                tip_thickness_m * 1e3
            ),
            TipClash { gear, clearance_m } => format!(
                "too small: {} tip clashes with the mating root (tip clearance {:.3} mm); raise the \
                 centre distance or the tip clearance, or lower the addendum",
                whose(*gear),
                clearance_m * 1e3
            ),
            TipFilletInterference {
                gear,
                contact_radius_m,
                form_radius_m,
            } => format!(
                "the mating tip reaches radius {:.3} mm on {} flank, below the start of its \
                 involute at {:.3} mm (tip-to-fillet interference)",
                contact_radius_m * 1e3,
                whose(*gear),
                form_radius_m * 1e3
            ),
            CenterDistanceTooSmall { value_m, min_m } => format!(
                "{} mm is below the zero-backlash centre distance {:.4} mm of these teeth and shifts",
                mm(*value_m),
                min_m * 1e3
            ),
            ContactRatioBelowOne { contact_ratio } => format!(
                "contact ratio {contact_ratio:.4} < 1: the mesh is not continuous (raise the \
                 addendum or the teeth, or lower the centre distance)"
            ),
            Sampling { value, allowed, .. } => format!("{value} is out of range: allowed {allowed}"),
        }
    }
}

impl fmt::Display for GeometryError {
    /// `name: reason`, with the library's name of the input ([`GeometryField::name`]).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = match self {
            GeometryError::Sampling { input, .. } => input,
            e => e.field().name(),
        };
        write!(f, "{name}: {}", self.reason())
    }
}

impl std::error::Error for GeometryError {}

/// Minimum number of teeth accepted before any other check.
pub const MIN_TEETH: u32 = 6;
/// Maximum number of teeth accepted.
pub const MAX_TEETH: u32 = 2000;

/// Allowed module m, m: above 10 µm (a fine-pitch gear) up to 100 mm.
pub const MODULE_BOUNDS: Bounds = Bounds {
    lo: 1e-5,
    hi: 0.1,
    lo_open: true,
};
/// Allowed pressure angle α, degrees (the involute and Sainsot's fits are for 14.5°-25°
/// gears; 10°-35° leaves room for studies).
pub const PRESSURE_ANGLE_BOUNDS: Bounds = Bounds {
    lo: 10.0,
    hi: 35.0,
    lo_open: false,
};
/// Allowed addendum coefficient h_a*.
pub const ADDENDUM_BOUNDS: Bounds = Bounds {
    lo: 0.5,
    hi: 2.0,
    lo_open: false,
};
/// Allowed tip-clearance coefficient c* (above 0: the root must be deeper than the mating tip).
pub const TIP_CLEARANCE_BOUNDS: Bounds = Bounds {
    lo: 0.0,
    hi: 1.0,
    lo_open: true,
};
/// Allowed rack tip-radius coefficient ρ* (the fit on the rack tooth is checked apart).
pub const RACK_TIP_RADIUS_BOUNDS: Bounds = Bounds {
    lo: 0.0,
    hi: 1.0,
    lo_open: false,
};
/// Allowed profile-shift coefficient x.
pub const SHIFT_BOUNDS: Bounds = Bounds {
    lo: -1.5,
    hi: 1.5,
    lo_open: false,
};
/// Allowed face width L, m.
pub const FACE_WIDTH_BOUNDS: Bounds = Bounds {
    lo: 0.0,
    hi: 2.0,
    lo_open: true,
};
/// Allowed Young's modulus E, Pa (0.1 GPa polymers to 10 000 GPa).
pub const YOUNGS_MODULUS_BOUNDS: Bounds = Bounds {
    lo: 1e8,
    hi: 1e13,
    lo_open: false,
};
/// Allowed Poisson's ratio ν (0 ≤ ν ≤ 0.5 for an isotropic stable solid).
pub const POISSON_BOUNDS: Bounds = Bounds {
    lo: 0.0,
    hi: 0.5,
    lo_open: false,
};
/// Allowed hub bore radius r_int, m (below the root radius is checked apart).
pub const HUB_BORE_BOUNDS: Bounds = Bounds {
    lo: 0.0,
    hi: 10.0,
    lo_open: true,
};
/// Allowed working centre distance a', m (at least the zero-backlash distance is checked
/// apart).
pub const CENTER_DISTANCE_BOUNDS: Bounds = Bounds {
    lo: 0.0,
    hi: 20.0,
    lo_open: true,
};

fn check(field: GeometryField, v: f64, allowed: Bounds) -> Result<f64, GeometryError> {
    if !v.is_finite() {
        return Err(GeometryError::NotFinite { field });
    }
    if allowed.contains(v) {
        Ok(v)
    } else {
        Err(GeometryError::OutOfRange {
            field,
            value: v,
            allowed,
        })
    }
}

/// Every single-input check of `g`, each on its own (an error for every bad input, in the
/// order of the fields); the checks that involve several inputs follow in
/// [`PairGeometry::new`](super::PairGeometry::new).
pub fn input_errors(g: &GearPairGeometry) -> Vec<GeometryError> {
    use GeometryField as F;
    let mut out = Vec::new();
    for (i, &z) in g.teeth.iter().enumerate() {
        if z < MIN_TEETH {
            out.push(GeometryError::TooFewTeeth {
                gear: i,
                teeth: z,
                min: MIN_TEETH,
            });
        } else if z > MAX_TEETH {
            out.push(GeometryError::OutOfRange {
                field: F::Teeth(i),
                value: z as f64,
                allowed: Bounds {
                    lo: MIN_TEETH as f64,
                    hi: MAX_TEETH as f64,
                    lo_open: false,
                },
            });
        }
    }
    let mut push = |r: Result<f64, GeometryError>| {
        if let Err(e) = r {
            out.push(e);
        }
    };
    push(check(F::Module, g.module_m, MODULE_BOUNDS));
    push(check(
        F::PressureAngle,
        g.pressure_angle_deg,
        PRESSURE_ANGLE_BOUNDS,
    ));
    push(check(F::Addendum, g.addendum_coefficient, ADDENDUM_BOUNDS));
    push(check(
        F::TipClearance,
        g.tip_clearance_coefficient,
        TIP_CLEARANCE_BOUNDS,
    ));
    push(check(
        F::RackTipRadius,
        g.rack_tip_radius_coefficient,
        RACK_TIP_RADIUS_BOUNDS,
    ));
    for i in 0..2 {
        push(check(F::ProfileShift(i), g.profile_shift[i], SHIFT_BOUNDS));
    }
    push(check(F::FaceWidth, g.face_width_m, FACE_WIDTH_BOUNDS));
    push(check(
        F::YoungsModulus,
        g.youngs_modulus_pa,
        YOUNGS_MODULUS_BOUNDS,
    ));
    push(check(F::Poisson, g.poisson_ratio, POISSON_BOUNDS));
    for i in 0..2 {
        push(check(
            F::HubBore(i),
            g.hub_bore_radius_m[i],
            HUB_BORE_BOUNDS,
        ));
    }
    if let Some(a) = g.center_distance_m {
        push(check(F::CenterDistance, a, CENTER_DISTANCE_BOUNDS));
    }
    out
}

impl GearPairGeometry {
    /// Every reason `self` is rejected: one error per bad input (each checked on its own),
    /// or, when every input is in range, the first check of the pair that fails
    /// ([`Self::validate`]). Empty when the geometry is valid.
    pub fn errors(&self) -> Vec<GeometryError> {
        let single = input_errors(self);
        if !single.is_empty() {
            return single;
        }
        self.validate().err().into_iter().collect()
    }
}

/// The input of a [`GearPairGeometry`] an error is about, as a value (the page puts the
/// message beside its control without reading the message text).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GeometryField {
    /// z_1 (0) or z_2 (1).
    Teeth(usize),
    /// m.
    Module,
    /// α.
    PressureAngle,
    /// h_a*.
    Addendum,
    /// c*.
    TipClearance,
    /// ρ*.
    RackTipRadius,
    /// x_1 (0) or x_2 (1).
    ProfileShift(usize),
    /// L.
    FaceWidth,
    /// E.
    YoungsModulus,
    /// ν.
    Poisson,
    /// Hub bore radius of the pinion (0) or the gear (1).
    HubBore(usize),
    /// a'.
    CenterDistance,
    /// Samples or Fourier order of the TVMS computation.
    Sampling,
    /// The pair as a whole (tip interference between both gears, contact ratio below one).
    Pair,
}

impl GeometryField {
    /// The library's name of the input (the [`GearPairGeometry`] field), used by
    /// [`GeometryError`]'s `Display`; pages and command lines use their own labels.
    pub fn name(self) -> &'static str {
        use GeometryField::*;
        match self {
            Teeth(0) => "z1 (teeth[0])",
            Teeth(_) => "z2 (teeth[1])",
            Module => "module_m",
            PressureAngle => "pressure_angle_deg",
            Addendum => "addendum_coefficient",
            TipClearance => "tip_clearance_coefficient",
            RackTipRadius => "rack_tip_radius_coefficient",
            ProfileShift(0) => "x1 (profile_shift[0])",
            ProfileShift(_) => "x2 (profile_shift[1])",
            FaceWidth => "face_width_m",
            YoungsModulus => "youngs_modulus_pa",
            Poisson => "poisson_ratio",
            HubBore(0) => "hub_bore_radius_m[0]",
            HubBore(_) => "hub_bore_radius_m[1]",
            CenterDistance => "center_distance_m",
            Sampling => "sampling",
            Pair => "gear pair",
        }
    }

    /// The input's key, its command-line flag without the dashes (`teeth1`, `module-mm`,
    /// `shift2`, …), in the unit of [`Self::unit`].
    pub const fn key(self) -> &'static str {
        use GeometryField::*;
        match self {
            Teeth(0) => "teeth1",
            Teeth(_) => "teeth2",
            Module => "module-mm",
            PressureAngle => "pressure-angle-deg",
            Addendum => "addendum",
            TipClearance => "tip-clearance",
            RackTipRadius => "rack-tip-radius",
            ProfileShift(0) => "shift1",
            ProfileShift(_) => "shift2",
            FaceWidth => "face-width-mm",
            YoungsModulus => "youngs-gpa",
            Poisson => "poisson",
            HubBore(0) => "hub-bore1-mm",
            HubBore(_) => "hub-bore2-mm",
            CenterDistance => "center-distance-mm",
            Sampling => "samples",
            Pair => "gear-pair",
        }
    }

    /// The input's symbol in the paper's notation (z₁, m, α, h_a*, x₁, L, …).
    pub fn symbol(self) -> &'static str {
        use GeometryField::*;
        match self {
            Teeth(0) => "z₁",
            Teeth(_) => "z₂",
            Module => "m",
            PressureAngle => "α",
            Addendum => "h_a*",
            TipClearance => "c*",
            RackTipRadius => "ρ*",
            ProfileShift(0) => "x₁",
            ProfileShift(_) => "x₂",
            FaceWidth => "L",
            YoungsModulus => "E",
            Poisson => "ν",
            HubBore(0) => "r_int,1",
            HubBore(_) => "r_int,2",
            CenterDistance => "a′",
            Sampling => "samples",
            Pair => "pair",
        }
    }

    /// What the input is, in words with its unit (for axis titles and help).
    pub fn meaning(self) -> &'static str {
        use GeometryField::*;
        match self {
            Teeth(0) => "pinion teeth",
            Teeth(_) => "wheel teeth",
            Module => "module, mm",
            PressureAngle => "pressure angle, °",
            Addendum => "addendum coefficient",
            TipClearance => "tip clearance coefficient",
            RackTipRadius => "rack tip radius coefficient",
            ProfileShift(0) => "pinion profile shift coefficient",
            ProfileShift(_) => "wheel profile shift coefficient",
            FaceWidth => "face width, mm",
            YoungsModulus => "Young's modulus, GPa",
            Poisson => "Poisson's ratio",
            HubBore(0) => "pinion hub bore radius, mm",
            HubBore(_) => "wheel hub bore radius, mm",
            CenterDistance => "centre distance, mm",
            Sampling => "TVMS samples or Fourier order",
            Pair => "the gear pair",
        }
    }

    /// This input's value in its display unit ([`Self::unit`]) as an SI value: mm divided
    /// by 10³, GPa multiplied by 10⁹ (exact for the decimal values typed, so a page and a
    /// command line that both use this agree bit for bit).
    pub fn to_si(self, shown: f64) -> f64 {
        match self.unit().0 {
            "mm" => shown / 1e3,
            "GPa" => shown * 1e9,
            _ => shown,
        }
    }

    /// An SI value in this input's display unit (the inverse of [`Self::to_si`]).
    pub fn from_si(self, si: f64) -> f64 {
        match self.unit().0 {
            "mm" => si * 1e3,
            "GPa" => si / 1e9,
            _ => si,
        }
    }

    /// The unit messages give this input's values in and the factor from its SI value:
    /// mm for lengths, GPa for E, degrees for α (the units of the page's fields and the
    /// command line's flags).
    pub fn unit(self) -> (&'static str, f64) {
        use GeometryField::*;
        match self {
            Module | FaceWidth | HubBore(_) | CenterDistance => ("mm", 1e3),
            YoungsModulus => ("GPa", 1e-9),
            PressureAngle => ("°", 1.0),
            _ => ("", 1.0),
        }
    }
}
