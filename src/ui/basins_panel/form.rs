//! The basins panel's forms (the plane's box and the fractions' range, read and checked by the
//! library's own checks) and its part of the link.

use crate::analysis::basins::{self, BasinField, FractionSpec, Plane, Span};
use crate::analysis::sweep::SweepParam;
use crate::model::Controls;

/// The box and counts the form starts with: the CLI's box around the two period-1 orbits of
/// the jump range (Fig. 4) and the saddle between them, 100 × 80 starts.
pub const DEFAULT_PLANE: Plane = Plane {
    u: Span {
        from: -5.0,
        to: 15.0,
        count: 100,
    },
    du: Span {
        from: -10.0,
        to: 10.0,
        count: 80,
    },
};

/// The fractions form's start: Ω over the lower fold (0.903) and the rest start's change of
/// basin, 17 values of 200 seeded starts (some tens of seconds on one worker).
pub const DEFAULT_FRACTIONS: (Span, usize) = (
    Span {
        from: 0.88,
        to: 0.96,
        count: 17,
    },
    200,
);

/// The page input of each form field.
pub const FIELDS: [(BasinField, &str); 10] = [
    (BasinField::UFrom, "basins-u-from"),
    (BasinField::UTo, "basins-u-to"),
    (BasinField::Nu, "basins-nu"),
    (BasinField::DuFrom, "basins-du-from"),
    (BasinField::DuTo, "basins-du-to"),
    (BasinField::Ndu, "basins-ndu"),
    (BasinField::From, "basins-fr-from"),
    (BasinField::To, "basins-fr-to"),
    (BasinField::Points, "basins-fr-points"),
    (BasinField::Samples, "basins-fr-samples"),
];

/// The input beside which a message about `field` is shown (the fractions button for the
/// parameter, which the page does not offer a choice of).
pub fn field_input(field: BasinField) -> &'static str {
    FIELDS
        .iter()
        .find(|(f, _)| *f == field)
        .map_or("basins-fr-run", |(_, id)| id)
}

/// The form's text, one box per input.
#[derive(Debug, Clone, PartialEq)]
pub struct Form {
    /// `#basins-u-from`.
    pub u_from: String,
    /// `#basins-u-to`.
    pub u_to: String,
    /// `#basins-nu`.
    pub nu: String,
    /// `#basins-du-from`.
    pub du_from: String,
    /// `#basins-du-to`.
    pub du_to: String,
    /// `#basins-ndu`.
    pub ndu: String,
}

impl Default for Form {
    fn default() -> Self {
        Self::of(&DEFAULT_PLANE)
    }
}

fn number(field: BasinField, t: &str) -> Result<f64, (BasinField, String)> {
    t.trim()
        .replace(',', ".")
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or((field, format!("“{}” is not a number", t.trim())))
}

fn count(field: BasinField, t: &str) -> Result<usize, (BasinField, String)> {
    t.trim()
        .parse::<usize>()
        .map_err(|_| (field, format!("“{}” is not a whole number ≥ 1", t.trim())))
}

impl Form {
    /// The form showing `plane`.
    pub fn of(plane: &Plane) -> Self {
        let v = crate::ui::controls::fmt_value;
        Self {
            u_from: v(plane.u.from),
            u_to: v(plane.u.to),
            nu: plane.u.count.to_string(),
            du_from: v(plane.du.from),
            du_to: v(plane.du.to),
            ndu: plane.du.count.to_string(),
        }
    }

    /// The plane it asks for, or the input at fault and why (the library's check,
    /// [`Plane::validate`], after the numbers are read).
    pub fn plane(&self) -> Result<Plane, (BasinField, String)> {
        use BasinField::*;
        let plane = Plane {
            u: Span {
                from: number(UFrom, &self.u_from)?,
                to: number(UTo, &self.u_to)?,
                count: count(Nu, &self.nu)?,
            },
            du: Span {
                from: number(DuFrom, &self.du_from)?,
                to: number(DuTo, &self.du_to)?,
                count: count(Ndu, &self.ndu)?,
            },
        };
        plane
            .validate()
            .map_err(|e| (e.field, page_message(&e.message)))?;
        Ok(plane)
    }
}

/// The fractions form's text.
#[derive(Debug, Clone, PartialEq)]
pub struct FractionsForm {
    /// `#basins-fr-from`.
    pub from: String,
    /// `#basins-fr-to`.
    pub to: String,
    /// `#basins-fr-points`.
    pub points: String,
    /// `#basins-fr-samples`.
    pub samples: String,
}

impl Default for FractionsForm {
    fn default() -> Self {
        Self::of(&DEFAULT_FRACTIONS.0, DEFAULT_FRACTIONS.1)
    }
}

impl FractionsForm {
    /// The form showing Ω over `values` with `samples` starts.
    pub fn of(values: &Span, samples: usize) -> Self {
        let v = crate::ui::controls::fmt_value;
        Self {
            from: v(values.from),
            to: v(values.to),
            points: values.count.to_string(),
            samples: samples.to_string(),
        }
    }

    /// The run along Ω it asks for, its starts drawn from the plane form's box, or the input
    /// at fault and why ([`FractionSpec::validate`] after the numbers are read).
    pub fn spec(&self, form: &Form, base: &Controls) -> Result<FractionSpec, (BasinField, String)> {
        use BasinField::*;
        let spec = FractionSpec {
            param: SweepParam::Omega,
            values: Span {
                from: number(From, &self.from)?,
                to: number(To, &self.to)?,
                count: count(Points, &self.points)?,
            },
            plane: form.plane()?,
            samples: count(Samples, &self.samples)?,
            seed: basins::DEFAULT_SEED,
        };
        spec.validate(base)
            .map_err(|e| (e.field, page_message(&e.message)))?;
        Ok(spec)
    }
}

/// The short name of a field in the form's messages.
pub fn field_label(field: BasinField) -> &'static str {
    match field {
        BasinField::UFrom => "u₀ from",
        BasinField::UTo => "u₀ to",
        BasinField::Nu => "u₀ starts",
        BasinField::DuFrom => "u₀′ from",
        BasinField::DuTo => "u₀′ to",
        BasinField::Ndu => "u₀′ starts",
        BasinField::Param => "parameter",
        BasinField::From => "Ω from",
        BasinField::To => "Ω to",
        BasinField::Points => "values",
        BasinField::Samples => "starts per value",
    }
}

/// A library message about the basins inputs in the page's words: each CLI flag
/// (`--u-from`) named as its box is (`u₀ from`).
pub fn page_message(text: &str) -> String {
    use BasinField::*;
    let all = [
        UFrom, UTo, Nu, DuFrom, DuTo, Ndu, Param, From, To, Points, Samples,
    ];
    all.iter().fold(text.to_string(), |t, f| {
        t.replace(f.flag(), field_label(*f))
    })
}

/// A refused request's message (`--flag: what`) beside its box: `label: what`.
pub fn refusal(field: Option<BasinField>, message: &str) -> String {
    match field {
        Some(f) => {
            let what = message
                .strip_prefix(&format!("{}: ", f.flag()))
                .unwrap_or(message);
            format!("{}: {}", field_label(f), page_message(what))
        }
        None => page_message(message),
    }
}

/// The link's keys: `au=-5,15,100&av=-10,10,80` (u₀ and u₀′: from, to, starts) and
/// `af=0.88,0.96,17,200` (the fractions: Ω from, to, values, starts per value).
pub const LINK_KEYS: [&str; 3] = ["au", "av", "af"];

/// The panel's runs in a link.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BasinsLink {
    /// The plane.
    pub plane: Option<Plane>,
    /// The fractions' Ω values and starts per value.
    pub fractions: Option<(Span, usize)>,
}

/// The panel's runs of a hash: a broken value is dropped with a notice.
pub fn from_hash(hash: &str) -> (BasinsLink, Vec<String>) {
    let h = hash.strip_prefix('#').unwrap_or(hash);
    let get = |k: &str| crate::ui::url_state::value_of(h, k);
    let mut notices = Vec::new();
    let parts = |k: &str, n: usize| -> Option<Result<Vec<String>, String>> {
        let v = get(k)?;
        let p: Vec<String> = v.split(',').map(|s| s.trim().to_string()).collect();
        Some(if p.len() == n {
            Ok(p)
        } else {
            Err(format!(
                "{k} = “{}” is not {n} values separated by commas",
                crate::ui::url_state::shown(&v)
            ))
        })
    };
    let mut link = BasinsLink::default();
    let mut form = Form::default();
    let mut have_plane = false;
    for (key, [from, to, count]) in [
        ("au", [&mut form.u_from, &mut form.u_to, &mut form.nu]),
        ("av", [&mut form.du_from, &mut form.du_to, &mut form.ndu]),
    ] {
        match parts(key, 3) {
            None => {}
            Some(Err(m)) => notices.push(m),
            Some(Ok(p)) => {
                *from = p[0].clone();
                *to = p[1].clone();
                *count = p[2].clone();
                have_plane = true;
            }
        }
    }
    if have_plane {
        match form.plane() {
            Ok(p) => link.plane = Some(p),
            Err((field, m)) => notices.push(format!("basins {}: {m}", field_label(field))),
        }
    }
    match parts("af", 4) {
        None => {}
        Some(Err(m)) => notices.push(m),
        Some(Ok(p)) => {
            let f = FractionsForm {
                from: p[0].clone(),
                to: p[1].clone(),
                points: p[2].clone(),
                samples: p[3].clone(),
            };
            match f.spec(&form, &Controls::default()) {
                Ok(s) => link.fractions = Some((s.values, s.samples)),
                Err((field, m)) => notices.push(format!("basins {}: {m}", field_label(field))),
            }
        }
    }
    (link, notices)
}
