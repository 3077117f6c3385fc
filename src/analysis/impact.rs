//! Impact regime of the mesh from the range of u (Kahraman & Singh's classification): where u
//! goes relative to the backlash dead zone |u| ≤ b of Eq. 9.

use serde::{Deserialize, Serialize};

/// Contact regime of the teeth over a steady state. On the wire it is its
/// [`label`](ImpactRegime::label).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(into = "&'static str", try_from = "String")]
pub enum ImpactRegime {
    /// u > b throughout: the teeth stay in contact.
    NoImpact,
    /// u drops into the backlash (|u| ≤ b) but never below −b: the teeth separate and re-impact
    /// the drive flank.
    SingleSided,
    /// u < −b somewhere: the back flank is hit too.
    DoubleSided,
}

impl ImpactRegime {
    /// Classify from u_min and the half backlash b.
    pub fn from_range(u_min: f64, backlash: f64) -> Self {
        if u_min > backlash {
            ImpactRegime::NoImpact
        } else if u_min >= -backlash {
            ImpactRegime::SingleSided
        } else {
            ImpactRegime::DoubleSided
        }
    }

    /// Every regime, from no impact to double-sided.
    pub const ALL: [ImpactRegime; 3] = [
        ImpactRegime::NoImpact,
        ImpactRegime::SingleSided,
        ImpactRegime::DoubleSided,
    ];

    /// Words for the read-out, the CLI and the wire.
    pub fn label(&self) -> &'static str {
        match self {
            ImpactRegime::NoImpact => "no impact",
            ImpactRegime::SingleSided => "single-sided impact",
            ImpactRegime::DoubleSided => "double-sided impact",
        }
    }
}

impl From<ImpactRegime> for &'static str {
    fn from(r: ImpactRegime) -> Self {
        r.label()
    }
}

impl TryFrom<String> for ImpactRegime {
    type Error = String;
    fn try_from(label: String) -> Result<Self, String> {
        ImpactRegime::ALL
            .into_iter()
            .find(|r| r.label() == label)
            .ok_or_else(|| format!("unknown impact regime \"{label}\""))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boundaries_at_plus_and_minus_b() {
        assert_eq!(
            ImpactRegime::from_range(4.0 + 1e-12, 4.0),
            ImpactRegime::NoImpact
        );
        assert_eq!(
            ImpactRegime::from_range(4.0, 4.0),
            ImpactRegime::SingleSided
        );
        assert_eq!(
            ImpactRegime::from_range(-4.0, 4.0),
            ImpactRegime::SingleSided
        );
        assert_eq!(
            ImpactRegime::from_range(-4.0 - 1e-12, 4.0),
            ImpactRegime::DoubleSided
        );
    }

    #[test]
    fn wire_form_is_the_label() {
        for r in ImpactRegime::ALL {
            let json = serde_json::to_string(&r).unwrap();
            assert_eq!(json, format!("\"{}\"", r.label()));
            assert_eq!(serde_json::from_str::<ImpactRegime>(&json).unwrap(), r);
        }
        assert!(serde_json::from_str::<ImpactRegime>("\"hit\"").is_err());
    }
}
