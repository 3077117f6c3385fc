//! The map panel's form (its inputs' texts, read into a map and written from one) and the
//! preset maps.

use crate::analysis::map::{Axis, MapSpec, Ways};
use crate::analysis::sweep::{Direction, SweepParam};
use crate::model::Controls;

use super::super::controls::fmt_value;
use super::field_input;

/// The form's texts (the inputs' values).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Form {
    /// `#map-x`.
    pub x: String,
    /// `#map-x-from`.
    pub x_from: String,
    /// `#map-x-to`.
    pub x_to: String,
    /// `#map-nx`.
    pub nx: String,
    /// `#map-y`.
    pub y: String,
    /// `#map-y-from`.
    pub y_from: String,
    /// `#map-y-to`.
    pub y_to: String,
    /// `#map-ny`.
    pub ny: String,
    /// `#map-dir` (up, down or both).
    pub dir: String,
}

impl Form {
    /// The map the form describes, checked against the controls' ranges: or the input at
    /// fault (its id) and why.
    pub fn spec(&self, base: &Controls) -> Result<MapSpec, (&'static str, String)> {
        let param = |s: &str, field: &'static str| {
            SweepParam::parse_control(s.trim()).ok_or((field, format!("unknown parameter “{s}”")))
        };
        let num = |s: &str, field: &'static str| {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or((field, format!("“{s}” is not a number")))
        };
        let count = |s: &str, field: &'static str| {
            s.trim()
                .parse::<usize>()
                .map_err(|_| (field, format!("“{s}” is not a whole number")))
        };
        let dir = self.ways()?.directions()[0];
        let spec = MapSpec {
            x: Axis {
                param: param(&self.x, "map-x")?,
                from: num(&self.x_from, "map-x-from")?,
                to: num(&self.x_to, "map-x-to")?,
                count: count(&self.nx, "map-nx")?,
            },
            y: Axis {
                param: param(&self.y, "map-y")?,
                from: num(&self.y_from, "map-y-from")?,
                to: num(&self.y_to, "map-y-to")?,
                count: count(&self.ny, "map-ny")?,
            },
            direction: dir,
        };
        spec.validate(base)
            .map_err(|e| (field_input(e.field).unwrap_or("map-x"), e.to_string()))?;
        Ok(spec)
    }

    /// The ways `#map-dir` names (up when empty).
    pub fn ways(&self) -> Result<Ways, (&'static str, String)> {
        match self.dir.trim() {
            "" => Ok(Ways::Up),
            d => Ways::parse(d).ok_or(("map-dir", format!("“{d}” is not up, down or both"))),
        }
    }

    /// The texts that show `spec` solved `ways`.
    pub fn of_ways(spec: &MapSpec, ways: Ways) -> Self {
        Self {
            dir: ways.name().into(),
            ..Self::of(spec)
        }
    }

    /// The texts that show `spec`.
    pub fn of(spec: &MapSpec) -> Self {
        Self {
            x: spec.x.param.name().into(),
            x_from: fmt_value(spec.x.from),
            x_to: fmt_value(spec.x.to),
            nx: spec.x.count.to_string(),
            y: spec.y.param.name().into(),
            y_from: fmt_value(spec.y.from),
            y_to: fmt_value(spec.y.to),
            ny: spec.y.count.to_string(),
            dir: spec.direction.name().into(),
        }
    }
}

/// One preset map: id, button text, the map (over the paper's Sect. 3 values of the others).
#[derive(Debug, Clone, PartialEq)]
pub struct MapPreset {
    /// `data-preset`.
    pub id: &'static str,
    /// The button's text.
    pub label: &'static str,
    /// The map.
    pub spec: MapSpec,
}

/// Presets: Ω × b, Ω × F_e, Ω × ζ_m, Ω × b̄, each at 200 × 100 pixels over Ω in [0.2, 3]
/// (Fig. 4's range) with the other controls at the paper's Sect. 3 values
/// (`Controls::default()`: b = 4, ζ_m = 0.04, F_e = 0.5, b̄ = 1).
pub fn presets() -> Vec<MapPreset> {
    let omega = Axis {
        param: SweepParam::Omega,
        from: 0.2,
        to: 3.0,
        count: 200,
    };
    let y = |param, from, to| Axis {
        param,
        from,
        to,
        count: 100,
    };
    let p = |id, label, y| MapPreset {
        id,
        label,
        spec: MapSpec {
            x: omega,
            y,
            direction: Direction::Up,
        },
    };
    vec![
        p("map-omega-b", "Ω × b", y(SweepParam::B, 0.2, 6.0)),
        p("map-omega-fe", "Ω × Fₑ", y(SweepParam::Fe, 0.05, 2.0)),
        p("map-omega-zeta", "Ω × ζₘ", y(SweepParam::Zeta, 0.03, 0.17)),
        p(
            "map-omega-bearing",
            "Ω × b̄",
            y(SweepParam::Bearing, 0.2, 4.0),
        ),
    ]
}
