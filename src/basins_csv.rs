//! The basins CSV (`hcrg basins --csv`), the merge of its shards, and the fractions CSV
//! (`hcrg basins --fractions`), as pure functions over text.
//!
//! A plane file is `#` settings lines (every input that changes a start's attractor, the
//! catalogue's size and the saddle, so shards can be compared), a `# shard: i/K` line in a
//! shard's file, the `# attractor N = …` lines (from its rows), the header [`HEADER`], then
//! one line per start, rows of u0' in ascending order, each in ascending u0. Numbers are
//! Rust's shortest round-trip form, so a value read back is the value computed; that is what
//! lets [`merge`] renumber the attractors of joined shards exactly as the unsharded run does.

use crate::analysis::basins::{
    number_attractors, Attractor, FractionSpec, Kick, Numbered, Plane, PlaneResult, RowAttractor,
    ValueFractions, KICK_MAX,
};
use crate::analysis::classify::Motion;
use crate::analysis::map::Shard;
use crate::analysis::Window;
use crate::map_csv::{axis_count, join, MergeError, ShardFormat};
use crate::model::units::PhysicalScales;
use crate::model::{Controls, GearPairParams};

/// First line of every basins plane file.
pub const MAGIC: &str = "# hcrg basins";
/// Column header of a plane file.
pub const HEADER: &str = "u0,du0,attractor,motion,period,u_min,u_max";
/// First line of a fractions file.
pub const FRACTIONS_MAGIC: &str = "# hcrg basin fractions";
/// Column header of a fractions file.
pub const FRACTIONS_HEADER: &str = "value,attractor,fraction,motion,period,u_min,u_max";
/// Prefix of an attractor line.
const ATTRACTOR_PREFIX: &str = "# attractor ";
/// Prefix of the catalogue line.
const CATALOGUE_PREFIX: &str = "# catalogue: ";
/// Prefix of the line that says which shard a file holds.
const SHARD_PREFIX: &str = "# shard: ";

/// The basins shard format ([`join`]).
pub const BASINS_FORMAT: ShardFormat = ShardFormat {
    kind: "basins",
    magic: MAGIC,
    header: |_| Some(HEADER.to_string()),
    shape: |s| Some((axis_count(s, "# u0: ")?, axis_count(s, "# du0: ")?)),
    derived: &[ATTRACTOR_PREFIX],
};

/// Everything that decides a plane's outcomes.
#[derive(Debug, Clone, PartialEq)]
pub struct BasinSettings {
    /// The physical gear pair.
    pub params: GearPairParams,
    /// The controls.
    pub base: Controls,
    /// The box of starts.
    pub plane: Plane,
    /// Integration window (the transient is the most a start runs before its full analysis).
    pub window: Window,
}

fn json<T: serde::Serialize>(v: &T) -> String {
    // Serialising plain data of numbers and enums cannot fail.
    serde_json::to_string(v).unwrap_or_default()
}

/// A number as written: shortest round-trip, empty when not finite.
fn number(v: f64) -> String {
    if v.is_finite() {
        v.to_string()
    } else {
        String::new()
    }
}

/// The settings lines (without a shard line), each ending in a newline.
pub fn settings_lines(s: &BasinSettings, r: &PlaneResult) -> String {
    let saddle = match &r.saddle {
        Some(sd) => format!(
            "u0 = {}, du0 = {} (period-{})",
            sd.state[2], sd.state[5], sd.period
        ),
        None => "none".into(),
    };
    format!(
        "{MAGIC}\n# u0: from {} to {} nu {}\n# du0: from {} to {} ndu {}\n# window: {}\n\
         # controls: {}\n# params: {}\n{CATALOGUE_PREFIX}{} attractor{} from {} seed starts\n\
         # saddle: {saddle}\n",
        s.plane.u.from,
        s.plane.u.to,
        s.plane.u.count,
        s.plane.du.from,
        s.plane.du.to,
        s.plane.du.count,
        json(&s.window),
        json(&s.base),
        json(&s.params),
        r.catalogue.len(),
        if r.catalogue.len() == 1 { "" } else { "s" },
        r.seeds,
    )
}

/// The kick part of an attractor line: the smallest kick |Δu, Δu'| with its components and
/// the smallest velocity kick, dimensionless and in m/s ([`PhysicalScales::velocity_m_s`]).
pub fn kick_text(kick: &Kick, scales: &PhysicalScales) -> String {
    let plane = match kick.radius {
        Some(r) => format!(
            "kick {r:.4} (du {}, ddu {})",
            fixed4(kick.du_shift),
            fixed4(kick.ddu_shift)
        ),
        None => format!("kick none up to {KICK_MAX}"),
    };
    let velocity = match kick.velocity {
        Some(v) => format!("velocity kick {v:.4} = {:.4} m/s", scales.velocity_m_s(v)),
        None => format!("velocity kick none up to {KICK_MAX}"),
    };
    format!(", {plane}, {velocity}")
}

/// `v` at 4 decimals, without a sign on a value that rounds to zero.
fn fixed4(v: f64) -> String {
    let s = format!("{v:.4}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        "0.0000".into()
    } else {
        s
    }
}

/// One `# attractor N = <motion>, u <min>..<max>, fraction <f>` line (and `tail`).
pub fn attractor_line(number: usize, a: &RowAttractor, fraction: f64, tail: &str) -> String {
    format!(
        "{ATTRACTOR_PREFIX}{number} = {}, u {}..{}, fraction {fraction}{tail}\n",
        a.motion.label(),
        number_or_none(a.u_min),
        number_or_none(a.u_max),
    )
}

fn number_or_none(v: f64) -> String {
    if v.is_finite() {
        v.to_string()
    } else {
        "none".into()
    }
}

/// A row after its u0 and du0: `attractor,motion,period,u_min,u_max` and the newline.
fn row_tail(n: usize, a: &RowAttractor) -> String {
    let period = a.motion.period().map(|n| n.to_string()).unwrap_or_default();
    format!(
        "{n},{},{period},{},{}\n",
        a.motion.label(),
        number(a.u_min),
        number(a.u_max)
    )
}

/// The catalogue as row attractors.
fn listed(catalogue: &[Attractor]) -> Vec<RowAttractor> {
    catalogue
        .iter()
        .enumerate()
        .map(|(i, a)| RowAttractor {
            catalogue: Some(i),
            motion: a.motion,
            u_min: a.u_min,
            u_max: a.u_max,
        })
        .collect()
}

/// The attractor lines of numbered attractors over `total` rows, `tails[i]` after catalogue
/// attractor i's line.
fn attractor_lines(list: &[Numbered], total: usize, tails: &[String]) -> String {
    list.iter()
        .enumerate()
        .map(|(i, n)| {
            let fraction = if total == 0 {
                0.0
            } else {
                n.count as f64 / total as f64
            };
            let tail = tails.get(i).map_or("", String::as_str);
            attractor_line(i + 1, &n.attractor, fraction, tail)
        })
        .collect()
}

/// The plane CSV of `r` (a shard's rows for a shard; its attractor lines then give the
/// shard's own fractions, which [`merge`] recomputes).
pub fn write(settings: &BasinSettings, shard: Shard, r: &PlaneResult) -> String {
    let scales = PhysicalScales::of(&settings.params);
    let mut out = settings_lines(settings, r);
    if shard != Shard::WHOLE {
        out.push_str(&format!("{SHARD_PREFIX}{shard}\n"));
    }
    let (numbers, list) = number_attractors(&listed(&r.catalogue), &r.starts);
    let tails: Vec<String> = r
        .catalogue
        .iter()
        .map(|a| {
            a.kick
                .as_ref()
                .map_or(String::new(), |k| kick_text(k, &scales))
        })
        .collect();
    out.push_str(&attractor_lines(&list, r.starts.len(), &tails));
    out.push_str(HEADER);
    out.push('\n');
    let us = settings.plane.u.values();
    let dus = settings.plane.du.values();
    let mut k = 0;
    for row in &r.rows {
        for u in &us {
            out.push_str(&format!(
                "{u},{},{}",
                dus[*row],
                row_tail(numbers[k], &r.starts[k])
            ));
            k += 1;
        }
    }
    out
}

/// An attractor line read back: its motion, u range and what follows its fraction.
fn parse_attractor_line(line: &str) -> Option<(RowAttractor, String)> {
    let rest = line.strip_prefix(ATTRACTOR_PREFIX)?;
    let (_, rest) = rest.split_once(" = ")?;
    let (motion, rest) = rest.split_once(", u ")?;
    let (range, rest) = rest.split_once(", fraction ")?;
    let (lo, hi) = range.split_once("..")?;
    let tail = rest
        .find(", ")
        .map_or(String::new(), |i| rest[i..].to_string());
    let value = |t: &str| -> Option<f64> {
        if t == "none" {
            Some(f64::NAN)
        } else {
            t.parse().ok()
        }
    };
    Some((
        RowAttractor {
            catalogue: None,
            motion: Motion::from_label(motion)?,
            u_min: value(lo)?,
            u_max: value(hi)?,
        },
        tail,
    ))
}

fn same_bits(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

fn foreign(file: &str, reason: &str) -> MergeError {
    MergeError::Foreign {
        file: file.to_string(),
        kind: "basins",
        reason: reason.to_string(),
    }
}

/// Join `hcrg basins --shard i/K` files `(name, contents)` into exactly the file the
/// unsharded run writes: the rows in order ([`join`]), the attractors numbered again over all
/// rows ([`number_attractors`]) and their lines and fractions recomputed.
pub fn merge(files: &[(&str, &str)]) -> Result<String, MergeError> {
    let joined = join(files, &BASINS_FORMAT)?;
    let name = |i: usize| files.get(i).map_or("", |f| f.0);
    let catalogue_len: usize = joined
        .settings
        .lines()
        .find_map(|l| l.strip_prefix(CATALOGUE_PREFIX))
        .and_then(|l| l.split(' ').next())
        .and_then(|n| n.parse().ok())
        .ok_or_else(|| foreign(name(0), "no `# catalogue:` line"))?;
    let mut per_file: Vec<Vec<(RowAttractor, String)>> = Vec::new();
    for (i, lines) in joined.derived.iter().enumerate() {
        let parsed = lines
            .iter()
            .map(|l| parse_attractor_line(l))
            .collect::<Option<Vec<_>>>()
            .ok_or_else(|| foreign(name(i), "a malformed `# attractor` line"))?;
        if parsed.len() < catalogue_len {
            return Err(foreign(name(i), "fewer attractor lines than the catalogue"));
        }
        per_file.push(parsed);
    }
    let catalogue: Vec<RowAttractor> = per_file[0][..catalogue_len]
        .iter()
        .enumerate()
        .map(|(i, (a, _))| RowAttractor {
            catalogue: Some(i),
            ..*a
        })
        .collect();
    let tails: Vec<String> = per_file[0][..catalogue_len]
        .iter()
        .map(|(_, t)| t.clone())
        .collect();
    let mut rows = Vec::with_capacity(joined.rows.len());
    let mut heads = Vec::with_capacity(joined.rows.len());
    for (file, line) in &joined.rows {
        let f: Vec<&str> = line.split(',').collect();
        let bad = || foreign(name(*file), &format!("a malformed row: {line:?}"));
        let value = |t: &str| -> Option<f64> {
            if t.is_empty() {
                Some(f64::NAN)
            } else {
                t.parse().ok()
            }
        };
        let mut a = RowAttractor {
            catalogue: None,
            motion: Motion::from_label(f[3]).ok_or_else(bad)?,
            u_min: value(f[5]).ok_or_else(bad)?,
            u_max: value(f[6]).ok_or_else(bad)?,
        };
        a.catalogue = catalogue.iter().position(|c| {
            c.motion == a.motion && same_bits(c.u_min, a.u_min) && same_bits(c.u_max, a.u_max)
        });
        rows.push(a);
        heads.push((f[0], f[1]));
    }
    let (numbers, list) = number_attractors(&catalogue, &rows);
    let mut out = joined.settings.clone();
    out.push_str(&attractor_lines(&list, rows.len(), &tails));
    out.push_str(&joined.header);
    out.push('\n');
    for ((head, n), a) in heads.iter().zip(&numbers).zip(&rows) {
        // the row's own u0, du0 text, then the renumbered rest
        out.push_str(&format!("{},{},{}", head.0, head.1, row_tail(*n, a)));
    }
    Ok(out)
}

/// Where the rest start changes basin along a fractions run: `(before, after, from, to)`
/// for each pair of neighbouring values whose rest start lies on different (matched)
/// attractors.
pub fn rest_changes(
    values: &[ValueFractions],
    ids: &[Vec<usize>],
) -> Vec<(f64, f64, usize, usize)> {
    let rest: Vec<usize> = values
        .iter()
        .zip(ids)
        .map(|(v, id)| id.get(v.rest).copied().unwrap_or(0))
        .collect();
    (1..values.len())
        .filter(|k| rest[*k] != rest[k - 1])
        .map(|k| (values[k - 1].value, values[k].value, rest[k - 1], rest[k]))
        .collect()
}

/// The fractions CSV: settings lines, the rest start's basin changes, then one line per value
/// and attractor (matched across values, `ids` from `match_across`).
pub fn write_fractions(
    params: &GearPairParams,
    base: &Controls,
    window: &Window,
    spec: &FractionSpec,
    values: &[ValueFractions],
    ids: &[Vec<usize>],
) -> String {
    let p = spec.param.name();
    let mut out = format!(
        "{FRACTIONS_MAGIC}\n# param: {p} from {} to {} points {}\n# box: u0 from {} to {}, du0 \
         from {} to {}\n# samples: {} seed {}\n# window: {}\n# controls: {}\n# params: {}\n",
        spec.values.from,
        spec.values.to,
        spec.values.count,
        spec.plane.u.from,
        spec.plane.u.to,
        spec.plane.du.from,
        spec.plane.du.to,
        spec.samples,
        spec.seed,
        json(window),
        json(base),
        json(params),
    );
    let changes = rest_changes(values, ids);
    if changes.is_empty() {
        let id = ids
            .first()
            .zip(values.first())
            .and_then(|(i, v)| i.get(v.rest))
            .copied()
            .unwrap_or(0);
        out.push_str(&format!("# rest start: on attractor {id} at every value\n"));
    }
    for (a, b, from, to) in changes {
        out.push_str(&format!(
            "# rest start changes basin between {p} = {a} and {b} (attractor {from} -> {to})\n"
        ));
    }
    out.push_str(FRACTIONS_HEADER);
    out.push('\n');
    for (v, id) in values.iter().zip(ids) {
        let mut listed: Vec<(&Numbered, &usize)> = v.attractors.iter().zip(id).collect();
        listed.sort_by_key(|(_, g)| **g);
        for (n, g) in listed {
            let a = n.attractor;
            let period = a.motion.period().map(|n| n.to_string()).unwrap_or_default();
            out.push_str(&format!(
                "{},{g},{},{},{period},{},{}\n",
                v.value,
                n.count as f64 / v.samples.max(1) as f64,
                a.motion.label(),
                number(a.u_min),
                number(a.u_max)
            ));
        }
    }
    out
}
