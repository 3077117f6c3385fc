//! The design-study panel ("Design study"): one geometry input of the geometry form varied
//! over a range at the live operating point (what `hcrg design` runs,
//! `analysis::design::design_study`), drawn as K_v (the model's and ISO 6336-1's), peak-to-peak
//! DTE and the contact ratio ε against the input, each impossible value marked with its
//! reason; and the pair's Campbell diagram (`analysis::campbell`, what `hcrg campbell` runs).
//!
//! One study at a time on the panel's own worker; Cancel stops that worker. A picked value
//! puts it into the geometry form and applies that geometry.

use crate::analysis::campbell::Campbell;
use crate::analysis::design::{study_values, DesignRow, DesignStudy, StudyField, VARIABLE_FIELDS};
use crate::gear::GeometryField;
use crate::model::limits::PAGE_DESIGN_POINTS;
use crate::protocol::{ErrorField, Request, StudyRequest};
use crate::ui::pool::Phase;

/// Speeds of the page's Campbell diagram.
pub const CAMPBELL_POINTS: usize = 201;

/// The form's texts, as typed.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Form {
    /// The varied input's key ([`GeometryField::key`]).
    pub field: String,
    /// First value.
    pub from: String,
    /// Last value.
    pub to: String,
    /// Number of values.
    pub points: String,
}

/// The page's input of a study range field (its message goes beside it).
pub fn field_input(field: StudyField) -> &'static str {
    match field {
        StudyField::From => "study-from",
        StudyField::To => "study-to",
        StudyField::Points => "study-points",
    }
}

/// The form's words for a range field.
fn field_name(field: StudyField) -> &'static str {
    match field {
        StudyField::From => "from",
        StudyField::To => "to",
        StudyField::Points => "points",
    }
}

/// The range the form asks for: the varied field, from, to and the number of values, checked
/// as the worker checks them ([`study_values`] with [`PAGE_DESIGN_POINTS`]); else the input
/// at fault and why.
pub fn range_of_form(
    form: &Form,
) -> Result<(GeometryField, f64, f64, usize), (StudyField, String)> {
    let field = VARIABLE_FIELDS
        .into_iter()
        .find(|f| f.key() == form.field)
        .ok_or((StudyField::From, "choose the input to vary".to_string()))?;
    let num = |f: StudyField, t: &str| -> Result<f64, (StudyField, String)> {
        let t = t.trim();
        t.replace(',', ".")
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or((
                f,
                format!(
                    "“{}” is not a number",
                    t.chars().take(24).collect::<String>()
                ),
            ))
    };
    let from = num(StudyField::From, &form.from)?;
    let to = num(StudyField::To, &form.to)?;
    let points = num(StudyField::Points, &form.points)?;
    if points.fract() != 0.0 || points < 0.0 {
        return Err((
            StudyField::Points,
            format!("must be a whole number in {PAGE_DESIGN_POINTS}, got {points}"),
        ));
    }
    let points = points as usize;
    study_values(from, to, points, PAGE_DESIGN_POINTS)?;
    Ok((field, from, to, points))
}

/// A finished study: what was asked and what came back.
#[derive(Debug, Clone, PartialEq)]
pub struct Shown {
    /// The request.
    pub request: StudyRequest,
    /// Its rows.
    pub study: DesignStudy,
    /// How long it took, ms.
    pub elapsed_ms: f64,
}

/// A message to the panel.
#[derive(Debug, Clone, PartialEq)]
pub enum Msg {
    /// "Run study".
    Run(StudyRequest),
    /// The form did not give a study: the input and why.
    FormError {
        /// The input at fault.
        field: StudyField,
        /// Why.
        message: String,
    },
    /// The geometry form is wrong: no study until it is right.
    GeometryError(String),
    /// The Cancel button.
    Cancel,
    /// The worker's study for request `id`.
    Answer {
        /// The request.
        id: u64,
        /// Its rows.
        study: DesignStudy,
    },
    /// Ask for the Campbell diagram over this pinion speed range (rpm).
    AskCampbell {
        /// Lowest speed.
        rpm_from: f64,
        /// Highest speed.
        rpm_to: f64,
    },
    /// The worker's Campbell diagram for request `id`.
    Campbell {
        /// The request.
        id: u64,
        /// The diagram.
        campbell: Campbell,
    },
    /// The worker refused request `id`.
    Refused {
        /// The request.
        id: u64,
        /// The input at fault, if one.
        field: Option<ErrorField>,
        /// One line.
        message: String,
    },
    /// The worker crashed (it is restarted): a study in flight is lost.
    Crashed {
        /// What happened.
        message: String,
    },
    /// A value of the chart was picked (its row in the shown study).
    Pick {
        /// The row.
        row: usize,
    },
    /// The load changed: the study shown (or running) runs again at the new load.
    LoadChanged,
    /// The applied stiffness changed (another pair in the live panel): its Campbell diagram
    /// is asked for again. The study's pairs are the geometry form's, so it stays.
    StiffnessChanged,
}

/// What the page does for the panel. (Effects are built and carried out one at a time, so
/// the size difference between variants costs nothing.)
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum Effect {
    /// Post this request to the panel's worker.
    Post(Request),
    /// Stop the panel's worker (a fresh one starts).
    StopWorker,
    /// Put `value` into the geometry form's `field` and apply the form.
    ApplyField {
        /// The input.
        field: GeometryField,
        /// Its value, in its display unit.
        value: f64,
    },
    /// Record the panel in the link.
    WriteHash,
    /// Redraw the charts.
    Redraw,
}

/// What the panel's view writes.
#[derive(Debug, Clone, PartialEq)]
pub struct Status {
    /// `data-state`.
    pub state: &'static str,
    /// The status line.
    pub text: String,
    /// Whether Cancel is enabled.
    pub can_cancel: bool,
    /// The message beside the form ("" when none).
    pub message: String,
    /// The range input at fault.
    pub invalid: Option<StudyField>,
    /// Values shown (`data-values`) and of them impossible (`data-invalid`).
    pub values: usize,
    /// See `values`.
    pub impossible: usize,
    /// How long the shown study took, ms (`data-elapsed-ms`).
    pub elapsed_ms: Option<f64>,
}

/// The panel's state.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StudyPanel {
    in_flight: Option<(u64, StudyRequest, f64)>,
    shown: Option<Shown>,
    cancelled: bool,
    message: String,
    invalid: Option<StudyField>,
    campbell: Option<Campbell>,
    campbell_id: Option<u64>,
    picked: Option<usize>,
    next_id: u64,
}

impl StudyPanel {
    /// The panel's ids start after `first_id` (they must not collide with the other requests
    /// the test hook logs).
    pub fn new(first_id: u64) -> Self {
        Self {
            next_id: first_id,
            ..Self::default()
        }
    }

    /// The shown study.
    pub fn shown(&self) -> Option<&Shown> {
        self.shown.as_ref()
    }

    /// The Campbell diagram, once computed.
    pub fn campbell(&self) -> Option<&Campbell> {
        self.campbell.as_ref()
    }

    /// Whether the Campbell diagram is neither shown nor asked for.
    pub fn needs_campbell(&self) -> bool {
        self.campbell.is_none() && self.campbell_id.is_none()
    }

    /// The picked row.
    pub fn picked(&self) -> Option<usize> {
        self.picked
    }

    /// Where the panel is.
    pub fn phase(&self) -> Phase {
        Phase::of_one_run(
            self.in_flight.is_some(),
            self.cancelled,
            self.shown.is_some(),
        )
    }

    fn issue_id(&mut self) -> u64 {
        self.next_id += 1;
        self.next_id
    }

    /// Handle one message at time `now_ms`.
    pub fn update(&mut self, msg: Msg, now_ms: f64) -> Vec<Effect> {
        let mut fx = Vec::new();
        match msg {
            Msg::Run(request) => {
                if self.in_flight.is_some() {
                    fx.push(Effect::StopWorker);
                    // a Campbell request out on the stopped worker is lost with it
                    self.campbell_id = None;
                }
                let id = self.issue_id();
                self.message.clear();
                self.invalid = None;
                self.cancelled = false;
                fx.push(Effect::Post(Request::DesignStudy {
                    id,
                    study: request.clone(),
                }));
                self.in_flight = Some((id, request, now_ms));
                fx.push(Effect::WriteHash);
            }
            Msg::FormError { field, message } => {
                self.message = format!("{}: {message}", field_name(field));
                self.invalid = Some(field);
            }
            Msg::GeometryError(message) => {
                self.message = message;
                self.invalid = None;
            }
            Msg::Cancel => {
                if self.in_flight.take().is_some() {
                    self.cancelled = true;
                    self.campbell_id = None;
                    fx.push(Effect::StopWorker);
                    fx.push(Effect::WriteHash);
                }
            }
            Msg::Answer { id, study } => {
                if let Some((_, request, t0)) = self.in_flight.take_if(|f| f.0 == id) {
                    self.shown = Some(Shown {
                        request,
                        study,
                        elapsed_ms: now_ms - t0,
                    });
                    self.picked = None;
                    fx.push(Effect::Redraw);
                }
            }
            Msg::AskCampbell { rpm_from, rpm_to } => {
                let id = self.issue_id();
                self.campbell_id = Some(id);
                fx.push(Effect::Post(Request::Campbell {
                    id,
                    rpm_from,
                    rpm_to,
                    points: CAMPBELL_POINTS,
                }));
            }
            Msg::Campbell { id, campbell } => {
                if self.campbell_id == Some(id) {
                    self.campbell_id = None;
                    self.campbell = Some(campbell);
                    fx.push(Effect::Redraw);
                }
            }
            Msg::Refused { id, field, message } => {
                if self.in_flight.as_ref().is_some_and(|f| f.0 == id) {
                    self.in_flight = None;
                    self.invalid = match field {
                        Some(ErrorField::Study(f)) => Some(f),
                        _ => None,
                    };
                    self.message = match field {
                        Some(ErrorField::Control(_)) => format!("pinion speed: {message}"),
                        _ => message,
                    };
                } else if self.campbell_id == Some(id) {
                    self.campbell_id = None;
                    self.message = message;
                }
            }
            Msg::Crashed { message } => {
                if self.in_flight.take().is_some() {
                    self.message = format!("the study stopped ({message}); run it again");
                }
                self.campbell_id = None;
            }
            Msg::StiffnessChanged => {
                self.campbell = None;
                self.campbell_id = None;
                fx.push(Effect::Redraw);
            }
            Msg::LoadChanged => {
                let again = match (&self.in_flight, &self.shown) {
                    (Some((_, r, _)), _) => Some(r.clone()),
                    (None, Some(s)) => Some(s.request.clone()),
                    (None, None) => None,
                };
                if let Some(r) = again {
                    fx.extend(self.update(Msg::Run(r), now_ms));
                }
            }
            Msg::Pick { row } => {
                let Some(s) = &self.shown else {
                    return fx;
                };
                if let Some(r) = s.study.rows.get(row) {
                    self.picked = Some(row);
                    if r.outcome.is_ok() {
                        fx.push(Effect::ApplyField {
                            field: s.study.field,
                            value: r.value,
                        });
                    }
                    fx.push(Effect::Redraw);
                }
            }
        }
        fx
    }

    /// The status the view writes, at `now_ms`.
    pub fn status(&self, now_ms: f64) -> Status {
        let (values, impossible) = self.shown.as_ref().map_or((0, 0), |s| {
            let rows = &s.study.rows;
            (
                rows.len(),
                rows.iter().filter(|r| r.outcome.is_err()).count(),
            )
        });
        let text = match (&self.in_flight, &self.shown) {
            (Some((_, r, t0)), _) => format!(
                "computing {} values of {}… {:.1} s",
                r.points,
                r.field.key(),
                (now_ms - t0) / 1000.0
            ),
            (None, Some(s)) => format!(
                "{values} values of {} at {:.0} rpm, {impossible} impossible, in {:.1} s",
                s.study.field.key(),
                s.study.pinion_rpm,
                s.elapsed_ms / 1000.0
            ),
            (None, None) if self.cancelled => "cancelled".to_string(),
            (None, None) => "no study yet: pick an input and a range, then Run study".to_string(),
        };
        Status {
            state: self.phase().name(),
            text: if self.cancelled && self.shown.is_some() {
                format!("cancelled; showing the last study ({text})")
            } else {
                text
            },
            can_cancel: self.in_flight.is_some(),
            message: self.message.clone(),
            invalid: self.invalid,
            values,
            impossible,
            elapsed_ms: self.shown.as_ref().map(|s| s.elapsed_ms),
        }
    }

    /// The row nearest to the field value `x`, within half a step of the shown values.
    pub fn nearest(&self, x: f64) -> Option<usize> {
        let rows = &self.shown.as_ref()?.study.rows;
        let step = match rows.len() {
            0 => return None,
            1 => f64::INFINITY,
            n => (rows[n - 1].value - rows[0].value).abs() / (n - 1) as f64,
        };
        let (i, d) = rows
            .iter()
            .enumerate()
            .map(|(i, r)| (i, (r.value - x).abs()))
            .min_by(|a, b| a.1.total_cmp(&b.1))?;
        (d <= 0.5 * step.max(1e-12) || step.is_infinite()).then_some(i)
    }

    /// The impossible values of the shown study, with their reasons.
    pub fn impossible(&self) -> Vec<(f64, String)> {
        let Some(s) = &self.shown else {
            return Vec::new();
        };
        s.study
            .rows
            .iter()
            .filter_map(|r| {
                r.outcome
                    .as_ref()
                    .err()
                    .map(|e| (r.value, e.reason(s.study.pinion_rpm)))
            })
            .collect()
    }

    /// The link's part: `&ds=addendum&dsf=1&dst=1.6&dsn=21` for the shown (or running) study.
    pub fn hash(&self) -> String {
        let r = match (&self.in_flight, &self.shown) {
            (Some((_, r, _)), _) => r,
            (None, Some(s)) => &s.request,
            (None, None) => return String::new(),
        };
        format!(
            "&ds={}&dsf={}&dst={}&dsn={}",
            r.field.key(),
            r.from,
            r.to,
            r.points
        )
    }
}

/// The link's keys of a study: the varied input, from, to, number of values.
pub const LINK_KEYS: [&str; 4] = ["ds", "dsf", "dst", "dsn"];

/// The study form of a hash (`None` when it has none): the texts go into the form, which is
/// then checked and run as if typed.
pub fn form_of_hash(hash: &str) -> Option<Form> {
    let h = hash.strip_prefix('#').unwrap_or(hash);
    let get = |k: &str| crate::ui::url_state::value_of(h, k).unwrap_or_default();
    let field = crate::ui::url_state::value_of(h, "ds")?;
    Some(Form {
        field,
        from: get("dsf"),
        to: get("dst"),
        points: get("dsn"),
    })
}

/// One value of a shown study as the chart draws it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StudyPoint {
    /// The value, in the field's display unit.
    pub value: f64,
    /// The model's K_v.
    pub kv: f64,
    /// ISO 6336-1 Method B K_v, where its inputs are in its range.
    pub iso_kv: Option<f64>,
    /// Peak-to-peak DTE, µm.
    pub dte_pp_um: f64,
    /// Transverse contact ratio ε.
    pub contact_ratio: f64,
}

/// The solved values of `rows`, in order.
pub fn points(rows: &[DesignRow]) -> Vec<StudyPoint> {
    rows.iter()
        .filter_map(|r| {
            let p = r.outcome.as_ref().ok()?;
            Some(StudyPoint {
                value: r.value,
                kv: p.dynamic_factor,
                iso_kv: p.iso_kv,
                dte_pp_um: p.dte_pp_um,
                contact_ratio: p.contact_ratio,
            })
        })
        .collect()
}
