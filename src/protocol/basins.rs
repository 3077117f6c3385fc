//! The basins panel's part of the protocol: a plane's labelled rows and the basin fractions
//! along a parameter on the wire, and how a worker serves them with the library calls
//! `hcrg basins` makes, so the page's labels and numbering equal the CLI's bit for bit.
//!
//! A u range is `None` on the wire where the library has NaN (a diverged attractor has none),
//! so every answer survives JSON as well as the page's structured clone.

use std::cell::RefCell;

use serde::{Deserialize, Serialize};

use crate::analysis::basins::{
    self, Attractor, FractionSpec, Kick, Numbered, Plane, PlaneResult, Prepared, RowAttractor,
    Saddle, ValueFractions,
};
use crate::analysis::classify::Motion;
use crate::analysis::Window;
use crate::model::{Controls, GearPairParams, State};

use super::{ErrorField, Response};

fn finite(v: f64) -> Option<f64> {
    Some(v).filter(|v| !v.is_nan())
}

fn or_nan(v: Option<f64>) -> f64 {
    v.unwrap_or(f64::NAN)
}

/// One start's attractor on the wire ([`RowAttractor`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BasinLabel {
    /// The catalogue attractor it is on, if one (0-based).
    pub catalogue: Option<usize>,
    /// Its motion.
    pub motion: Motion,
    /// Least u (None: diverged).
    pub u_min: Option<f64>,
    /// Greatest u (None: diverged).
    pub u_max: Option<f64>,
}

impl BasinLabel {
    /// The wire form of a row attractor.
    pub fn of(a: &RowAttractor) -> Self {
        Self {
            catalogue: a.catalogue,
            motion: a.motion,
            u_min: finite(a.u_min),
            u_max: finite(a.u_max),
        }
    }

    /// The library's row attractor (bit for bit the one labelled).
    pub fn row(&self) -> RowAttractor {
        RowAttractor {
            catalogue: self.catalogue,
            motion: self.motion,
            u_min: or_nan(self.u_min),
            u_max: or_nan(self.u_max),
        }
    }
}

/// A catalogue attractor on the wire ([`Attractor`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BasinAttractor {
    /// Its motion.
    pub motion: Motion,
    /// Least u (None: diverged).
    pub u_min: Option<f64>,
    /// Greatest u (None: diverged).
    pub u_max: Option<f64>,
    /// Its section points.
    pub section: Vec<State>,
    /// Its orbit's section state, when confirmed by shooting.
    pub orbit: Option<State>,
    /// The smallest kick that sends it to another attractor.
    pub kick: Option<Kick>,
}

impl BasinAttractor {
    /// The wire form of an attractor.
    pub fn of(a: &Attractor) -> Self {
        Self {
            motion: a.motion,
            u_min: finite(a.u_min),
            u_max: finite(a.u_max),
            section: a.section.clone(),
            orbit: a.orbit,
            kick: a.kick,
        }
    }

    /// The library's attractor.
    pub fn attractor(&self) -> Attractor {
        Attractor {
            motion: self.motion,
            u_min: or_nan(self.u_min),
            u_max: or_nan(self.u_max),
            section: self.section.clone(),
            orbit: self.orbit,
            kick: self.kick,
        }
    }
}

/// Labelled rows of a plane ([`PlaneResult`] on the wire).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BasinAnswer {
    /// The rows (u0' indices), in request order.
    pub rows: Vec<usize>,
    /// Each start's attractor, rows after rows, each row in ascending u0.
    pub starts: Vec<BasinLabel>,
    /// The catalogue (with kicks), the same in every answer of a plane.
    pub catalogue: Vec<BasinAttractor>,
    /// The saddle orbit, when found.
    pub saddle: Option<Saddle>,
    /// Seed starts the catalogue came from.
    pub seeds: usize,
}

impl BasinAnswer {
    /// The wire form of solved rows.
    pub fn of(r: &PlaneResult) -> Self {
        Self {
            rows: r.rows.clone(),
            starts: r.starts.iter().map(BasinLabel::of).collect(),
            catalogue: r.catalogue.iter().map(BasinAttractor::of).collect(),
            saddle: r.saddle,
            seeds: r.seeds,
        }
    }

    /// The library's result.
    pub fn result(&self) -> PlaneResult {
        PlaneResult {
            catalogue: self
                .catalogue
                .iter()
                .map(BasinAttractor::attractor)
                .collect(),
            seeds: self.seeds,
            saddle: self.saddle,
            rows: self.rows.clone(),
            starts: self.starts.iter().map(BasinLabel::row).collect(),
        }
    }
}

/// The fractions at one value ([`ValueFractions`] on the wire).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FractionValue {
    /// The parameter's value.
    pub value: f64,
    /// The attractors met (catalogue first) and their start counts.
    pub attractors: Vec<(BasinLabel, usize)>,
    /// Samples (the fractions' denominator).
    pub samples: usize,
    /// Index into `attractors` of the rest start's attractor.
    pub rest: usize,
}

impl FractionValue {
    /// The wire form of one value's fractions.
    pub fn of(v: &ValueFractions) -> Self {
        Self {
            value: v.value,
            attractors: v
                .attractors
                .iter()
                .map(|n| (BasinLabel::of(&n.attractor), n.count))
                .collect(),
            samples: v.samples,
            rest: v.rest,
        }
    }

    /// The library's value fractions.
    pub fn fractions(&self) -> ValueFractions {
        ValueFractions {
            value: self.value,
            attractors: self
                .attractors
                .iter()
                .map(|(a, count)| Numbered {
                    attractor: a.row(),
                    count: *count,
                })
                .collect(),
            samples: self.samples,
            rest: self.rest,
        }
    }
}

/// What a plane's preparation depends on: the pair, controls, window and the box (not the
/// counts: the seeds are a grid of the box).
#[derive(Debug, Clone, PartialEq)]
struct PreparedFor {
    params: GearPairParams,
    base: Controls,
    window: Window,
    bounds: [f64; 4],
}

thread_local! {
    /// The last plane's preparation in this worker: its later rows reuse it.
    static PREPARED: RefCell<Option<(PreparedFor, Prepared)>> = const { RefCell::new(None) };
}

fn refused(id: u64, e: basins::BasinError) -> Response {
    Response::Error {
        id,
        field: Some(ErrorField::Basin(e.field)),
        message: e.to_string(),
    }
}

/// [`super::Request::BasinRows`]: check the box, prepare it once per worker (catalogue,
/// saddle, kicks: [`basins::prepare`]) and label the rows ([`basins::label_rows`]), which is
/// what [`basins::solve_plane`] does for `hcrg basins`.
pub fn serve_rows(
    params: &GearPairParams,
    id: u64,
    plane: &Plane,
    base: &Controls,
    window: &Window,
    rows: &[usize],
) -> Response {
    if let Err(e) = plane.validate() {
        return refused(id, e);
    }
    let key = PreparedFor {
        params: params.clone(),
        base: *base,
        window: *window,
        bounds: [plane.u.from, plane.u.to, plane.du.from, plane.du.to],
    };
    let solved = PREPARED.with(|slot| {
        let mut slot = slot.borrow_mut();
        if slot.as_ref().is_none_or(|(k, _)| *k != key) {
            *slot = None;
            let prepared = basins::prepare(params, base, window, plane)?;
            *slot = Some((key, prepared));
        }
        match slot.as_ref() {
            Some((_, prepared)) => basins::label_rows(prepared, window, plane, rows, |_| {}),
            None => Err("the plane could not be prepared".to_string()),
        }
    });
    match solved {
        Ok(r) => Response::BasinRows {
            id,
            answer: BasinAnswer::of(&r),
        },
        Err(message) => Response::Error {
            id,
            field: None,
            message,
        },
    }
}

/// [`super::Request::BasinFractions`]: [`basins::fractions`], as `hcrg basins --param …
/// --fractions` runs it.
pub fn serve_fractions(
    params: &GearPairParams,
    id: u64,
    spec: &FractionSpec,
    base: &Controls,
    window: &Window,
) -> Response {
    if let Err(e) = spec.validate(base) {
        return refused(id, e);
    }
    match basins::fractions(params, base, window, spec, |_| {}) {
        Ok(values) => Response::BasinFractions {
            id,
            values: values.iter().map(FractionValue::of).collect(),
        },
        Err(message) => Response::Error {
            id,
            field: None,
            message,
        },
    }
}
