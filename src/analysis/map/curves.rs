//! The two-parameter bifurcation curves in a map's two parameters, drawn over its pixels:
//! [`curves_over`] runs [`bifurcation_curves`] in (x, y) over the map's box, the branch
//! started at the first x and the fixed controls' y value, as `hcrg curve` does.

use serde::{Deserialize, Serialize};

use crate::analysis::curve::CurveKind;
use crate::analysis::gear_branch::BranchError;
use crate::analysis::gear_curve::{
    bifurcation_curves, CurveError, CurveField, CurveResult, CurveSpec,
};
use crate::analysis::Window;
use crate::model::{Controls, GearPairParams};

use super::{MapField, MapSpec};

/// The curves of one kind over a map (serde: a worker posts it as it is).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum KindCurves {
    /// The curves found.
    Found(CurveResult),
    /// The branch has no event of this kind, or none could be continued: why, one line.
    None(String),
    /// The curves cannot be computed over this map: the map input at fault (if one) and why.
    Failed {
        /// The map input to change.
        field: Option<MapField>,
        /// What is wrong, one line.
        message: String,
    },
}

/// The map input a curve input is ([`CurveField`] of p₁ = x, p₂ = y).
fn map_field(field: CurveField) -> Option<MapField> {
    match field {
        CurveField::Param => Some(MapField::X),
        CurveField::From => Some(MapField::XFrom),
        CurveField::To => Some(MapField::XTo),
        CurveField::Param2 => Some(MapField::Y),
        CurveField::From2 => Some(MapField::YFrom),
        CurveField::To2 => Some(MapField::YTo),
        CurveField::Kind | CurveField::MaxPoints => None,
    }
}

/// The curves of `kind` in the map's (x, y) over its box ([`bifurcation_curves`] of
/// `CurveSpec::new(kind, (x, x_from, x_to), (y, y_from, y_to))`): the branch runs over x from
/// x_from at the y value of `base`, which must lie in the map's y range. A design input as an
/// axis, or no periodic orbit at x_from, fails naming the map's input.
pub fn curves_over(
    params: &GearPairParams,
    base: &Controls,
    window: &Window,
    spec: &MapSpec,
    kind: CurveKind,
) -> KindCurves {
    let (x, y) = (spec.x, spec.y);
    let q = y.param.controls().first().map(|c| base.get(*c));
    if let Some(q) = q.filter(|q| !(y.from..=y.to).contains(q)) {
        return KindCurves::Failed {
            field: Some(MapField::YFrom),
            message: format!(
                "the curves start on the branch at {} = {q}, outside the map's {} .. {}: set {} \
                 inside it",
                y.param.symbol(),
                y.from,
                y.to,
                y.param.name()
            ),
        };
    }
    let curve = CurveSpec::new(kind, (x.param, x.from, x.to), (y.param, y.from, y.to));
    match bifurcation_curves(params, base, window, &curve) {
        Ok(r) => KindCurves::Found(r),
        Err(CurveError::Spec {
            field: CurveField::Kind,
            message,
        }) => KindCurves::None(message),
        Err(CurveError::Spec { field, message }) => KindCurves::Failed {
            field: map_field(field),
            message,
        },
        Err(CurveError::Branch(e @ BranchError::NoPeriodicOrbit { .. })) => KindCurves::Failed {
            field: Some(MapField::XFrom),
            message: e.to_string(),
        },
        Err(e) => KindCurves::Failed {
            field: None,
            message: e.to_string(),
        },
    }
}
