//! The regime map's CSV (`hcrg map --csv`) and the merge of its shards (`hcrg merge`), as pure
//! functions over text.
//!
//! A file is `#` settings lines (every input that changes a pixel, so merge can compare
//! them), a `# shard: i/K` line in a shard's file, the header [`HEADER`], then one line per
//! pixel, rows in (y, x) order. Numbers are written with Rust's shortest round-trip form, so
//! a value read back is the value computed.
//!
//! In physical units ([`write_in`]) the settings end in the [`units_line`] (so shards of
//! different units never merge), x and y are in their controls' units ([`axis_column`]), the
//! exponent is per second and the u range is δ in µm ([`header`]).
//!
//! The last column, `iso_kv`, is the ISO 6336-1 Method B K_v at each pixel's operating point,
//! of that pixel's pair ([`MapSettings::design_pair`] with its x and y set: its geometry and Ω),
//! empty where the pixel gives no pair or the standard's inputs leave its range; the choices
//! it was computed with are the `# iso:` settings line, the pair's geometry the `# pair:` one.
//!
//! A map solved both ways ([`write_both`]) says `# direction: both`, starts its header and
//! every data line with the pixel's way ([`WAY_COLUMN`]: `up` or `down`), and holds each row
//! twice, up then down; a shard holds whole rows, so its shards merge like a one-way map's.

use serde::Serialize;

use crate::analysis::design::{Derived, DesignPair, SharedTvms, Speed};
use crate::analysis::engineering::IsoOptions;
use crate::analysis::map::{MapSpec, Pixel, Shard, Ways};
use crate::analysis::sweep::SweepParam;
use crate::analysis::Window;
use crate::export::{param_quantity, value_column, CsvUnits};
use crate::gear::GearPairGeometry;
use crate::model::units::{column_name, units_line, PhysicalScales, Quantity, Units};
use crate::model::{Controls, GearPairParams};

/// First line of every map file.
pub const MAGIC: &str = "# hcrg map";
/// Column header (dimensionless units; [`header`] for either).
pub const HEADER: &str = "x,y,motion,period,lle,impact,u_min,u_max,dynamic_factor,iso_kv";
/// First column of a map solved both ways: the direction of the pixel's continuation.
pub const WAY_COLUMN: &str = "direction";
/// Prefix of the [`units_line`] of a physical file.
const UNITS_PREFIX: &str = "# units = ";
/// Prefix of the settings line that names the map's continuations ([`Ways`]).
const DIRECTION_PREFIX: &str = "# direction: ";
/// Prefix of the settings line that says which shard a file holds.
const SHARD_PREFIX: &str = "# shard: ";

/// Everything that decides a map's pixels.
#[derive(Debug, Clone, PartialEq)]
pub struct MapSettings {
    /// The physical gear pair.
    pub params: GearPairParams,
    /// The fixed controls (the two mapped ones are overridden per pixel).
    pub base: Controls,
    /// Axes and direction.
    pub spec: MapSpec,
    /// Integration window.
    pub window: Window,
    /// The pair's geometry and how a design axis sets it (with `params` and `base` the
    /// [`DesignPair`] of [`MapSettings::design_pair`]).
    pub pair: MapPair,
    /// ISO 6336-1 Method B choices of the `iso_kv` column.
    pub iso: IsoOptions,
}

/// What a map's pair is besides its parameters and controls: the gear geometry (the ISO
/// K_v's, and a design map's base pair), the derived inputs, whose stiffness, how the speed
/// and the load are held ([`DesignPair`]'s other fields).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapPair {
    /// The pair's gear geometry (`None`: no valid geometry was given; `iso_kv` is then empty).
    pub geometry: Option<GearPairGeometry>,
    /// The derived inputs derived again at each value of a geometry axis.
    pub derived: Derived,
    /// Whether each pixel's mesh stiffness is its geometry's TVMS, else `params`'.
    pub geometry_stiffness: bool,
    /// How the speed is held.
    pub speed: Speed,
    /// T₁, pinion torque, N·m, held at every pixel; `None`: the params' input power.
    pub torque_nm: Option<f64>,
}

impl MapPair {
    /// A map over two controls of the pair with `geometry` (its stiffness `params`' own, Ω
    /// and the load as the controls and `params` hold them).
    pub fn over_controls(geometry: Option<GearPairGeometry>) -> Self {
        Self {
            geometry,
            derived: Derived::default(),
            geometry_stiffness: false,
            speed: Speed::Omega,
            torque_nm: None,
        }
    }

    /// The map of a design pair (its params and controls are the map's `params` and `base`).
    pub fn of(pair: &DesignPair) -> Self {
        Self {
            geometry: pair.geometry.clone(),
            derived: pair.derived,
            geometry_stiffness: pair.geometry_stiffness,
            speed: pair.speed,
            torque_nm: pair.torque_nm,
        }
    }
}

impl MapSettings {
    /// The pair every pixel is, with its x and y set ([`DesignPair::with`]).
    pub fn design_pair(&self) -> DesignPair {
        DesignPair {
            geometry: self.pair.geometry.clone(),
            derived: self.pair.derived,
            geometry_stiffness: self.pair.geometry_stiffness,
            params: self.params.clone(),
            controls: self.base,
            speed: self.pair.speed,
            torque_nm: self.pair.torque_nm,
        }
    }
}

/// What a pixel's line reads of its pair besides the pixel: the ISO K_v and the pair's scales.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PixelPair {
    /// ISO 6336-1 Method B K_v (`None`: empty).
    pub iso_kv: Option<f64>,
    /// The pixel's pair's scales (a geometry axis moves ω_n and z_1 with it).
    pub scales: PhysicalScales,
}

/// The pair of each pixel of one row (y fixed) of `settings`' map, solved once per pixel from
/// the row's pair ([`DesignPair::with`], [`DesignPair::solved_with`], the TVMS of each
/// geometry from `tvms`, computed there once).
pub struct RowPairs<'a> {
    settings: &'a MapSettings,
    row: Option<DesignPair>,
    tvms: &'a SharedTvms,
}

impl<'a> RowPairs<'a> {
    /// Row `y` of `settings`' map.
    pub fn new(settings: &'a MapSettings, y: f64, tvms: &'a SharedTvms) -> Self {
        let row = settings.design_pair().with(settings.spec.y.param, y).ok();
        Self {
            settings,
            row,
            tvms,
        }
    }

    /// The pixel at `x`: its ISO K_v and scales (the map's `params`' scales where it gives no
    /// pair).
    pub fn at(&self, x: f64) -> PixelPair {
        let s = self.settings;
        let solved = self.row.as_ref().and_then(|row| {
            let pair = row.with(s.spec.x.param, x).ok()?;
            let (params, controls) = pair.solved_with(self.tvms).ok()?;
            Some((pair, params, controls))
        });
        match solved {
            Some((pair, params, controls)) => PixelPair {
                iso_kv: pair
                    .iso_kv(&params, &controls, &s.iso)
                    .filter(|k| k.is_finite()),
                scales: PhysicalScales::of(&params),
            },
            None => PixelPair {
                iso_kv: None,
                scales: PhysicalScales::of(&s.params),
            },
        }
    }
}

fn json<T: serde::Serialize>(v: &T) -> String {
    // Serialising plain data of numbers and enums cannot fail.
    serde_json::to_string(v).unwrap_or_default()
}

/// The `#` settings lines (without a shard line), each ending in a newline.
pub fn settings_lines(s: &MapSettings) -> String {
    settings_lines_of(s, Ways::of(s.spec.direction))
}

/// [`settings_lines`] of a map over `ways` (its `# direction:` line names them; a one-way
/// map's is [`settings_lines`]).
pub fn settings_lines_of(s: &MapSettings, ways: Ways) -> String {
    let axis = |name: &str, count_name: &str, a: &crate::analysis::map::Axis| {
        format!(
            "# {name}: {} from {} to {} {count_name} {}\n",
            a.param.name(),
            a.from,
            a.to,
            a.count
        )
    };
    format!(
        "{MAGIC}\n{}{}{DIRECTION_PREFIX}{}\n# window: {}\n# controls: {}\n# params: {}\n\
         # pair: {}\n# iso: {}\n",
        axis("x", "nx", &s.spec.x),
        axis("y", "ny", &s.spec.y),
        ways.name(),
        json(&s.window),
        json(&s.base),
        json(&s.params),
        json(&s.pair),
        json(&s.iso),
    )
}

/// [`settings_lines`] in `units`: in physical units followed by the [`units_line`].
pub fn settings_lines_in(s: &MapSettings, units: Units) -> String {
    settings_lines(s) + &units_line(units)
}

/// The column of a mapped parameter (`x` or `y` as `dimensionless`): in physical units its
/// value column as the sweeps name it ([`value_column`]: `n1_rpm`, `b_n_um`, `e_a_um`,
/// `b_bearing_um`); ζ_m, a ratio in both, keeps `dimensionless`.
pub fn axis_column(param: SweepParam, units: Units, dimensionless: &str) -> String {
    match (units, param_quantity(param)) {
        (Units::Physical, Some(_)) => value_column(param, units),
        _ => dimensionless.to_string(),
    }
}

/// The column header of a map over `x` × `y` in `units` ([`HEADER`] when dimensionless;
/// physical: the axes' columns, `lle_per_s`, `u_min_um`, `u_max_um`; `dynamic_factor` and
/// `iso_kv`, ratios, keep their names).
pub fn header(x: SweepParam, y: SweepParam, units: Units) -> String {
    if units == Units::Dimensionless {
        return HEADER.to_string();
    }
    let (rate, d) = (Some(Quantity::Rate), Some(Quantity::Deflection));
    format!(
        "{},{},motion,period,{},impact,{},{},dynamic_factor,iso_kv",
        axis_column(x, units, "x"),
        axis_column(y, units, "y"),
        column_name(rate, units, "lle", "lle"),
        column_name(d, units, "u_min", "u_min"),
        column_name(d, units, "u_max", "u_max"),
    )
}

/// [`pixel_line`] in `units` (the pixel's pair's scales) for a map of `spec`: x, y in their
/// controls' units (a design input in its own), the exponent per second, u_min and u_max as
/// δ in µm.
pub fn pixel_line_in(p: &Pixel, spec: &MapSpec, units: &CsvUnits, iso_kv: Option<f64>) -> String {
    if units.units == Units::Dimensionless {
        return pixel_line(p, iso_kv);
    }
    let d = Some(Quantity::Deflection);
    pixel_line(
        &Pixel {
            x: units.to(param_quantity(spec.x.param), p.x),
            y: units.to(param_quantity(spec.y.param), p.y),
            lle: units.to(Some(Quantity::Rate), p.lle),
            u_min: units.to(d, p.u_min),
            u_max: units.to(d, p.u_max),
            ..*p
        },
        iso_kv,
    )
}

/// One data line (with its newline), `iso_kv` its last column (empty for `None`); a pixel
/// that gives no pair to solve is its x, y and `invalid`, the other columns empty.
pub fn pixel_line(p: &Pixel, iso_kv: Option<f64>) -> String {
    if p.motion == crate::analysis::Motion::Invalid {
        return format!("{},{},invalid,,,,,,,\n", p.x, p.y);
    }
    let period = p.motion.period().map(|n| n.to_string()).unwrap_or_default();
    let iso = iso_kv.map(|k| k.to_string()).unwrap_or_default();
    format!(
        "{},{},{},{period},{},{},{},{},{},{iso}\n",
        p.x,
        p.y,
        p.motion.label(),
        p.lle,
        p.impact.label(),
        p.u_min,
        p.u_max,
        p.dynamic_factor
    )
}

/// The CSV of `rows` (a shard's rows in ascending order, each in ascending x; all rows for
/// [`Shard::WHOLE`], whose file has no shard line).
pub fn write(settings: &MapSettings, shard: Shard, rows: &[Vec<Pixel>]) -> String {
    write_in(settings, shard, rows, Units::Dimensionless)
}

/// [`write()`] in `units` (the pair's scales from `settings.params`); dimensionless is
/// [`write()`]'s file byte for byte.
pub fn write_in(settings: &MapSettings, shard: Shard, rows: &[Vec<Pixel>], units: Units) -> String {
    write_with(settings, shard, rows, units, "", &SharedTvms::new())
}

/// [`write_in`] with `invalid`'s `# invalid …` lines (a design map's pixels that give no
/// pair, with their reasons; the same in every shard, so [`merge`] compares them as
/// settings) after the settings, each geometry's TVMS (for the pixels' ISO K_v and scales)
/// from `tvms` (the solve's, so nothing is computed twice).
pub fn write_with(
    settings: &MapSettings,
    shard: Shard,
    rows: &[Vec<Pixel>],
    units: Units,
    invalid: &str,
    tvms: &SharedTvms,
) -> String {
    let ways = Ways::of(settings.spec.direction);
    write_ways(settings, ways, shard, &[rows], units, invalid, tvms)
}

/// [`write_with`] of a map solved both ways: `rows` = [up rows, down rows], each as
/// [`write_with`] takes them. The settings say `# direction: both`, the header starts with a
/// [`WAY_COLUMN`] column, and each row of the map is its up pixels (`up,…`, ascending x), then
/// its down pixels (`down,…`, ascending x): after the way, every line is the one-way file's.
pub fn write_both(
    settings: &MapSettings,
    shard: Shard,
    [up, down]: [&[Vec<Pixel>]; 2],
    units: Units,
    invalid: &str,
    tvms: &SharedTvms,
) -> String {
    write_ways(
        settings,
        Ways::Both,
        shard,
        &[up, down],
        units,
        invalid,
        tvms,
    )
}

/// The CSV of a map over `ways`, `rows[k]` the rows of its k-th direction.
fn write_ways(
    settings: &MapSettings,
    ways: Ways,
    shard: Shard,
    rows: &[&[Vec<Pixel>]],
    units: Units,
    invalid: &str,
    tvms: &SharedTvms,
) -> String {
    let mut out = settings_lines_of(settings, ways) + &units_line(units) + invalid;
    if shard != Shard::WHOLE {
        out.push_str(&format!("{SHARD_PREFIX}{shard}\n"));
    }
    let both = ways == Ways::Both;
    if both {
        out.push_str(WAY_COLUMN);
        out.push(',');
    }
    out.push_str(&header(settings.spec.x.param, settings.spec.y.param, units));
    out.push('\n');
    let count = rows.iter().map(|r| r.len()).max().unwrap_or(0);
    for r in 0..count {
        let y = rows.iter().find_map(|d| d.get(r)?.first()).map(|p| p.y);
        let pairs = RowPairs::new(settings, y.unwrap_or(f64::NAN), tvms);
        for (way, dir_rows) in ways.directions().iter().zip(rows) {
            for p in dir_rows.get(r).into_iter().flatten() {
                if both {
                    out.push_str(way.name());
                    out.push(',');
                }
                let pair = pairs.at(p.x);
                let csv_units = CsvUnits {
                    units,
                    scales: pair.scales,
                };
                out.push_str(&pixel_line_in(p, &settings.spec, &csv_units, pair.iso_kv));
            }
        }
    }
    out
}

/// The way a map's settings name on their `# direction:` line ([`Ways`]).
pub fn settings_ways(settings: &str) -> Option<Ways> {
    let line = settings
        .lines()
        .find_map(|l| l.strip_prefix(DIRECTION_PREFIX))?;
    Ways::parse(line)
}

/// Why shard files cannot be merged. Each names the file (as given to [`merge`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum MergeError {
    /// Nothing to merge.
    NoFiles,
    /// Not a shard of the format (a map shard written by [`write`](fn@write), ...).
    Foreign {
        /// The file.
        file: String,
        /// What it should have held ("map", "basins").
        kind: &'static str,
        /// Why it was not read as a shard.
        reason: String,
    },
    /// In other units than the first file.
    UnitsDiffer {
        /// The file.
        file: String,
        /// Its units.
        units: Units,
        /// The first file.
        first: String,
        /// The first file's units.
        first_units: Units,
    },
    /// Settings differ from the first file's.
    SettingsDiffer {
        /// The file.
        file: String,
        /// The first file, whose settings it was compared with.
        first: String,
    },
    /// A different number of shards than the first file's.
    ShardCountsDiffer {
        /// The file.
        file: String,
        /// Its shard count.
        count: usize,
        /// The first file's shard count.
        expected: usize,
    },
    /// Two files hold the same shard.
    Duplicate {
        /// The shard, as "i/n".
        shard: String,
        /// The file.
        file: String,
        /// The other file that holds it.
        other: String,
    },
    /// No file holds this shard.
    Missing {
        /// The shard, as "i/n".
        shard: String,
    },
    /// A shard file has the wrong number of pixels (a job stopped early?).
    Incomplete {
        /// The file.
        file: String,
        /// Pixel lines it holds.
        lines: usize,
        /// Pixel lines its shard should hold.
        expected: usize,
    },
}

impl std::fmt::Display for MergeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            MergeError::NoFiles => f.write_str("no shard files to merge"),
            MergeError::Foreign { file, kind, reason } => {
                write!(f, "{file}: not a {kind} shard ({reason})")
            }
            MergeError::UnitsDiffer {
                file,
                units,
                first,
                first_units,
            } => write!(
                f,
                "{file}: in {} units, but {first} is in {} units (--units)",
                units.key(),
                first_units.key()
            ),
            MergeError::SettingsDiffer { file, first } => {
                write!(f, "{file}: settings differ from {first}'s")
            }
            MergeError::ShardCountsDiffer {
                file,
                count,
                expected,
            } => write!(
                f,
                "{file}: a shard of {count}, but the first file is a shard of {expected}"
            ),
            MergeError::Duplicate { shard, file, other } => {
                write!(f, "{file}: shard {shard} is already in {other}")
            }
            MergeError::Missing { shard } => write!(f, "shard {shard} is missing"),
            MergeError::Incomplete {
                file,
                lines,
                expected,
            } => write!(
                f,
                "{file}: {lines} pixel lines, expected {expected} (incomplete shard)"
            ),
        }
    }
}

impl std::error::Error for MergeError {}

/// A sharded CSV format: what [`join`] needs to read and check its shard files. The map's
/// is [`MAP_FORMAT`]; `basins_csv` has its own.
pub struct ShardFormat {
    /// What the file holds, for messages ("map", "basins").
    pub kind: &'static str,
    /// Its first line.
    pub magic: &'static str,
    /// The column header its settings lines call for.
    pub header: fn(&str) -> Option<String>,
    /// (data lines per row, rows) its settings lines call for. Every data line has as many
    /// columns as the header.
    pub shape: fn(&str) -> Option<(usize, usize)>,
    /// Prefixes of `#` lines computed from the rows (not settings: they differ between shards
    /// and are recomputed after a join).
    pub derived: &'static [&'static str],
}

/// The map's shard format.
pub const MAP_FORMAT: ShardFormat = ShardFormat {
    kind: "map",
    magic: MAGIC,
    header: map_header,
    shape: map_shape,
    derived: &[],
};

fn map_header(settings: &str) -> Option<String> {
    let units = settings_units(settings)?;
    let x = axis_param(settings, "# x: ")?;
    let y = axis_param(settings, "# y: ")?;
    let one = header(x, y, units);
    Some(match settings_ways(settings)? {
        Ways::Both => format!("{WAY_COLUMN},{one}"),
        _ => one,
    })
}

fn map_shape(settings: &str) -> Option<(usize, usize)> {
    let ways = settings_ways(settings)?.directions().len();
    Some((
        axis_count(settings, "# x: ")? * ways,
        axis_count(settings, "# y: ")?,
    ))
}

/// A shard file split into its parts.
struct ShardFile<'a> {
    settings: String,
    shard: Shard,
    units: Units,
    header: String,
    nx: usize,
    ny: usize,
    derived: Vec<&'a str>,
    lines: Vec<&'a str>,
}

/// The count at the end of a `# x: ... nx N` settings line.
pub fn axis_count(settings: &str, prefix: &str) -> Option<usize> {
    settings
        .lines()
        .find(|l| l.starts_with(prefix))?
        .rsplit(' ')
        .next()?
        .parse()
        .ok()
}

/// The units a file's settings name (its [`units_line`]; none: dimensionless).
pub fn settings_units(settings: &str) -> Option<Units> {
    match settings.lines().find_map(|l| l.strip_prefix(UNITS_PREFIX)) {
        None => Some(Units::Dimensionless),
        Some(rest) => Units::from_key(rest.split(' ').next()?),
    }
}

/// The mapped parameter named on a `# x: P from ...` settings line.
fn axis_param(settings: &str, prefix: &str) -> Option<SweepParam> {
    let line = settings.lines().find_map(|l| l.strip_prefix(prefix))?;
    SweepParam::parse(line.split(' ').next()?)
}

fn parse_shard<'a>(
    name: &str,
    text: &'a str,
    format: &ShardFormat,
) -> Result<ShardFile<'a>, MergeError> {
    let foreign = |reason: &str| MergeError::Foreign {
        file: name.to_string(),
        kind: format.kind,
        reason: reason.to_string(),
    };
    if text.lines().next() != Some(format.magic) {
        return Err(foreign(&format!(
            "its first line is not `{}`",
            format.magic
        )));
    }
    let mut settings = String::new();
    let mut shard = None;
    let mut header_line = None;
    let mut derived = Vec::new();
    let mut lines = text.lines();
    for line in lines.by_ref() {
        if let Some(s) = line.strip_prefix(SHARD_PREFIX) {
            shard = Some(Shard::parse(s).map_err(|_| foreign("a malformed `# shard:` line"))?);
        } else if format.derived.iter().any(|p| line.starts_with(p)) {
            derived.push(line);
        } else if line.starts_with('#') {
            settings.push_str(line);
            settings.push('\n');
        } else {
            header_line = Some(line);
            break;
        }
    }
    let units = settings_units(&settings).ok_or_else(|| foreign("unknown `# units` line"))?;
    let header = (format.header)(&settings).ok_or_else(|| foreign("incomplete settings"))?;
    if header_line != Some(header.as_str()) {
        return Err(foreign("no column header"));
    }
    let shard = shard.ok_or_else(|| foreign("no `# shard: i/K` line, an unsharded file?"))?;
    let (nx, ny) = (format.shape)(&settings).ok_or_else(|| foreign("no size in the settings"))?;
    let lines: Vec<&str> = lines.collect();
    let columns = header.split(',').count();
    if let Some(bad) = lines.iter().find(|l| l.split(',').count() != columns) {
        return Err(foreign(&format!(
            "a line without {columns} columns: {bad:?}"
        )));
    }
    let expected = shard.rows(ny).count() * nx;
    if lines.len() != expected {
        return Err(MergeError::Incomplete {
            file: name.to_string(),
            lines: lines.len(),
            expected,
        });
    }
    Ok(ShardFile {
        settings,
        shard,
        units,
        header,
        nx,
        ny,
        derived,
        lines,
    })
}

/// Shard files read, checked and put back in row order ([`join`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Joined<'a> {
    /// The settings lines the shards share.
    pub settings: String,
    /// The column header.
    pub header: String,
    /// Every data line in the unsharded file's order, with the index of the file it came from.
    pub rows: Vec<(usize, &'a str)>,
    /// Each file's lines of the format's derived prefixes, in file order.
    pub derived: Vec<Vec<&'a str>>,
}

/// Read shard files `(name, contents)` of `format`, check they are the shards of one run
/// (the same settings, units and shard count, each shard once, every line present) and put
/// their data lines back in the unsharded file's order.
pub fn join<'a>(files: &[(&str, &'a str)], format: &ShardFormat) -> Result<Joined<'a>, MergeError> {
    let parsed = files
        .iter()
        .map(|(name, text)| parse_shard(name, text, format))
        .collect::<Result<Vec<_>, _>>()?;
    let first = parsed.first().ok_or(MergeError::NoFiles)?;
    let count = first.shard.count;
    let mut by_index: Vec<Option<usize>> = vec![None; count];
    for (i, f) in parsed.iter().enumerate() {
        if f.units != first.units {
            return Err(MergeError::UnitsDiffer {
                file: files[i].0.to_string(),
                units: f.units,
                first: files[0].0.to_string(),
                first_units: first.units,
            });
        }
        if f.settings != first.settings {
            return Err(MergeError::SettingsDiffer {
                file: files[i].0.to_string(),
                first: files[0].0.to_string(),
            });
        }
        if f.shard.count != count {
            return Err(MergeError::ShardCountsDiffer {
                file: files[i].0.to_string(),
                count: f.shard.count,
                expected: count,
            });
        }
        let slot = &mut by_index[f.shard.index - 1];
        if let Some(other) = *slot {
            return Err(MergeError::Duplicate {
                shard: f.shard.to_string(),
                file: files[i].0.to_string(),
                other: files[other].0.to_string(),
            });
        }
        *slot = Some(i);
    }
    if let Some(missing) = by_index.iter().position(Option::is_none) {
        return Err(MergeError::Missing {
            shard: Shard {
                index: missing + 1,
                count,
            }
            .to_string(),
        });
    }
    let (nx, ny) = (first.nx, first.ny);
    let mut rows = Vec::with_capacity(nx * ny);
    for row in 0..ny {
        let i = by_index[Shard::of_row(row, count) - 1].unwrap_or(0);
        let at = row / count * nx;
        rows.extend(parsed[i].lines[at..at + nx].iter().map(|l| (i, *l)));
    }
    Ok(Joined {
        settings: first.settings.clone(),
        header: first.header.clone(),
        rows,
        derived: parsed.iter().map(|f| f.derived.clone()).collect(),
    })
}

/// Join map shard files `(name, contents)` into the CSV an unsharded run writes (the same
/// settings lines, header and data lines, byte for byte). Refuses files that are not map
/// shards, shards of different settings or shard counts, a duplicated or a missing shard.
pub fn merge(files: &[(&str, &str)]) -> Result<String, MergeError> {
    let joined = join(files, &MAP_FORMAT)?;
    let mut out = joined.settings;
    out.push_str(&joined.header);
    out.push('\n');
    for (_, line) in joined.rows {
        out.push_str(line);
        out.push('\n');
    }
    Ok(out)
}
