//! `hcrg map` (a regime map over two controls, whole or one shard) and `hcrg merge` (shards
//! joined into exactly the unsharded file). The science is `analysis::map`, the file format
//! `map_csv`; this module only parses, reports progress and writes.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};

use hcrg::analysis::curve::CurveKind;
use hcrg::analysis::design::{DesignFamily, SharedTvms};
use hcrg::analysis::map::{self, Axis, KindCurves, MapSpec, Pixel, Shard, Ways};
use hcrg::analysis::sweep::SweepParam;
use hcrg::export::{param_quantity, param_title, CsvUnits};
use hcrg::map_csv::{self, MapPair, MapSettings};
use hcrg::model::units::{Quantity, Units};
use hcrg::ui::map_panel::curves::{self, image_point, CurveOverlay};
use hcrg::ui::map_panel::{
    colour_refusal, kv_legend, legend as colour_legend, pair_rgb, Colour, Scales,
};

use crate::args::{sweep_param_parser, units_parser, IntegratorArg, ModelArgs};
use crate::cli::{fail, Result, UserError};

/// Direction of each row's continuation in x.
#[derive(Clone, Copy, ValueEnum)]
pub enum MapDirection {
    /// Increasing x, each row from rest at --x-from.
    Up,
    /// Decreasing x, each row from rest at --x-to.
    Down,
    /// Both: each row up from rest at --x-from and down from rest at --x-to (a hysteresis
    /// map; `--colour coexistence` shows where the two end on different attractors).
    Both,
}

impl MapDirection {
    /// The continuations it asks for.
    fn ways(self) -> Ways {
        match self {
            MapDirection::Up => Ways::Up,
            MapDirection::Down => Ways::Down,
            MapDirection::Both => Ways::Both,
        }
    }
}

/// `hcrg map`'s flags.
#[derive(Args, Clone)]
pub struct MapArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Horizontal parameter (each row is a continuation along it).
    #[arg(long, value_parser = sweep_param_parser())]
    pub x: SweepParam,
    /// First x value.
    #[arg(long, allow_negative_numbers = true)]
    pub x_from: f64,
    /// Last x value (> --x-from).
    #[arg(long, allow_negative_numbers = true)]
    pub x_to: f64,
    /// Number of x values (pixels per row), ≥ 1.
    #[arg(long)]
    pub nx: usize,
    /// Vertical parameter (one row per value; must differ from --x).
    #[arg(long, value_parser = sweep_param_parser())]
    pub y: SweepParam,
    /// First y value.
    #[arg(long, allow_negative_numbers = true)]
    pub y_from: f64,
    /// Last y value (> --y-from).
    #[arg(long, allow_negative_numbers = true)]
    pub y_to: f64,
    /// Number of y values (rows), ≥ 1.
    #[arg(long)]
    pub ny: usize,
    /// Continuation direction along each row.
    #[arg(long, value_enum, default_value = "up")]
    pub direction: MapDirection,
    /// Output CSV (`#` settings lines, then
    /// x,y,motion,period,lle,impact,u_min,u_max,dynamic_factor,iso_kv in (y, x) order, iso_kv
    /// the ISO 6336-1 K_v of each pixel's pair; with --direction both each line starts with
    /// its direction, up or down, and every row is its up pixels then its down pixels); stdout
    /// if neither --csv nor --png is given.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// PNG image of the map with a legend (whole maps only), coloured as --colour says.
    #[arg(long)]
    pub png: Option<PathBuf>,
    /// What the PNG's colours show: the page's map colourings (`#map-colour`, `mc=` in its
    /// links), with the page's colours and legends.
    #[arg(long, default_value = "motion", value_parser = colour_parser())]
    pub colour: Colour,
    /// Units of the CSV and the PNG's axes: the paper's dimensionless values, or physical ones
    /// (a `# units = physical` line; x and y in their controls' units — Ω as pinion rpm
    /// `n1_rpm`, b as `b_n_um`, F_e as `e_a_um`, b̄ as `b_bearing_um`, ζ_m a ratio, a design
    /// input in its own unit —, `lle_per_s`, `u_min_um`, `u_max_um`, each pixel in its own
    /// pair's scales), as `bifurcation --units`.
    #[arg(long, default_value = "dimensionless", value_parser = units_parser())]
    pub units: Units,
    /// Draw the fold, period-doubling, Neimark–Sacker and grazing curves in (--x, --y) over the
    /// PNG's pixels, labelled by kind, with their codimension-two points (cusp, ...): `hcrg
    /// curve` over the map's box, the branch started at --x-from and the fixed value of --y.
    /// Needs --png and two controls as the axes.
    #[arg(long)]
    pub curves: bool,
    /// Compute only shard i of K (1-based): rows i, i+K, i+2K, ... (join with `hcrg merge`).
    #[arg(long)]
    pub shard: Option<String>,
}

/// `--colour`'s values: the page's map colourings by their select / URL names.
fn colour_parser() -> impl clap::builder::TypedValueParser<Value = Colour> {
    use clap::builder::{PossibleValuesParser, TypedValueParser};
    PossibleValuesParser::new(Colour::ALL.map(|c| c.name()))
        .map(|name| Colour::parse(&name).expect("a possible value"))
}

/// `hcrg merge`'s flags.
#[derive(Args, Clone)]
pub struct MergeArgs {
    /// Output CSV: exactly the file an unsharded `hcrg map` (or `hcrg basins`) writes.
    #[arg(long)]
    pub csv: PathBuf,
    /// The shard files (`hcrg map --shard i/K --csv ...` or `hcrg basins --shard i/K --csv
    /// ...`), in any order.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
}

fn user(e: impl std::fmt::Display) -> UserError {
    UserError(e.to_string())
}

/// The checked settings and shard of a `hcrg map` command line (the settings' direction is
/// the first of its ways).
pub fn settings(a: &MapArgs) -> Result<(MapSettings, Shard)> {
    let shard = match &a.shard {
        Some(s) => Shard::parse(s).map_err(user)?,
        None => Shard::WHOLE,
    };
    if matches!(a.model.integrator, IntegratorArg::Dopri) {
        return fail("--integrator: a map integrates with rk4 (the sweeps' continuation)");
    }
    let design = a.x.is_design() || a.y.is_design();
    let geometry_axis = [a.x, a.y]
        .iter()
        .any(|p| matches!(p, SweepParam::Geometry(_)));
    let speed_axis = [a.x, a.y]
        .iter()
        .any(|p| param_quantity(*p) == Some(Quantity::Speed));
    if a.units == Units::Physical && geometry_axis && speed_axis {
        return fail(
            "--units: Ω in rpm differs with each geometry's natural frequency, so a physical \
             map over a geometry input takes the speed as rpm: use --x rpm (or --y rpm) for Ω",
        );
    }
    let (base, params, pair) = if design {
        let pair = a.model.design_pair(&[a.x, a.y])?;
        (pair.controls, pair.params.clone(), MapPair::of(&pair))
    } else {
        let geometry = a.model.geometry.geometry().ok();
        (
            a.model.controls()?,
            a.model.params()?,
            MapPair::over_controls(geometry),
        )
    };
    let iso = a.model.iso.options()?;
    let window = a.model.window.window()?;
    let spec = MapSpec {
        x: Axis {
            param: a.x,
            from: a.x_from,
            to: a.x_to,
            count: a.nx,
        },
        y: Axis {
            param: a.y,
            from: a.y_from,
            to: a.y_to,
            count: a.ny,
        },
        direction: a.direction.ways().directions()[0],
    };
    spec.validate(&base).map_err(user)?;
    if a.png.is_some() && shard != Shard::WHOLE {
        return fail("--png: a shard is part of a map; draw the merged map unsharded");
    }
    if let Some(why) = colour_refusal(a.colour, a.direction.ways()) {
        return fail(format!("--colour: {why} (--direction both)"));
    }
    if a.curves && a.png.is_none() {
        return fail("--curves: the curves are drawn over the map's PNG; give --png");
    }
    if a.curves && design {
        return fail(format!(
            "--curves: curves are continued in two of the controls ({}), not a design input",
            SweepParam::ALL.map(|p| p.name()).join(", ")
        ));
    }
    Ok((
        MapSettings {
            params,
            base,
            spec,
            window,
            pair,
            iso,
        },
        shard,
    ))
}

/// `hcrg map`.
pub fn run(a: &MapArgs) -> Result<()> {
    let (s, shard) = settings(a)?;
    let ways = a.direction.ways();
    let rows: Vec<usize> = shard.rows(s.spec.y.count).collect();
    let total = rows.len() * s.spec.x.count * ways.directions().len();
    let bar = ProgressBar::new(total as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "map {bar:40} {pos}/{len} pixels, {elapsed} elapsed, ~{eta} left",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let nx = s.spec.x.count as u64;
    let tvms = SharedTvms::new();
    let mut invalid = String::new();
    let mut solved: Vec<Vec<Vec<Pixel>>> = Vec::new();
    let design = s.spec.x.param.is_design() || s.spec.y.param.is_design();
    let pair = design.then(|| s.design_pair());
    for &direction in ways.directions() {
        let spec = map::in_direction(&s.spec, direction);
        let one = if let Some(pair) = &pair {
            let steps = s.window.steps_per_period;
            let row =
                |y: f64| DesignFamily::over(pair.with(spec.y.param, y), spec.x.param, steps, &tvms);
            if invalid.is_empty() {
                invalid = invalid_lines(&spec, &row, a.model.rpm.is_some())?;
            }
            map::solve_rows_in(&row, &spec, &s.window, &rows, |_| bar.inc(nx))
        } else {
            map::solve_rows(&s.params, &s.base, &spec, &s.window, &rows, |_| bar.inc(nx))
        };
        solved.push(one.map_err(UserError)?);
    }
    bar.finish_and_clear();
    let text = match solved.as_slice() {
        [one] => map_csv::write_with(&s, shard, one, a.units, &invalid, &tvms),
        [up, down] => map_csv::write_both(&s, shard, [up, down], a.units, &invalid, &tvms),
        _ => return fail("--direction: a map is solved one or both ways"),
    };
    if let Some(path) = &a.png {
        let units = CsvUnits {
            units: a.units,
            ..CsvUnits::dimensionless(&s.params)
        };
        let overlay = if a.curves {
            Some(map_overlay(&s)?)
        } else {
            None
        };
        let svg = map_svg(
            &s.spec,
            &solved[0],
            solved.get(1),
            &units,
            a.colour,
            overlay.as_ref(),
        );
        let png = crate::plot::svg_to_png(&svg, 1.0).map_err(UserError)?;
        std::fs::write(path, png).map_err(|e| UserError(format!("{}: {e}", path.display())))?;
    }
    match &a.csv {
        Some(path) => {
            std::fs::write(path, text).map_err(|e| UserError(format!("{}: {e}", path.display())))?
        }
        None if a.png.is_none() => {
            use std::io::Write as _;
            let _ = std::io::stdout().write_all(text.as_bytes());
        }
        None => {}
    }
    Ok(())
}

/// The curves of every kind over the map `s` ([`map::curves_over`]), as they are drawn; a
/// kind that cannot be computed here stops the command, naming the flag to change.
pub fn map_curves(s: &MapSettings) -> Result<Vec<(CurveKind, KindCurves)>> {
    let mut out = Vec::new();
    for kind in CurveKind::ALL {
        let k = map::curves_over(&s.params, &s.base, &s.window, &s.spec, kind);
        if let KindCurves::Failed { field, message } = &k {
            let flag = field.map_or("--curves", |f| f.flag());
            return fail(format!("{flag}: {} curves: {message}", kind.name()));
        }
        out.push((kind, k));
    }
    Ok(out)
}

/// The overlay of [`map_curves`].
fn map_overlay(s: &MapSettings) -> Result<CurveOverlay> {
    Ok(curves::overlay(&map_curves(s)?))
}

/// The `# invalid y = Y, x = A … B = reason` lines of a design map, for the whole map (so
/// every shard writes the same lines and merge compares them as settings): each row's runs
/// of consecutive x values that give no pair for the same reason. Refuses a map where no
/// pixel gives a pair, naming the flag at fault.
fn invalid_lines<'t>(
    spec: &MapSpec,
    row: &impl Fn(f64) -> DesignFamily<'t>,
    speed_held: bool,
) -> Result<String> {
    let mut s = String::new();
    let (mut total, mut bad, mut first, mut all_speed) = (0usize, 0usize, None, true);
    let xs = spec.x.values();
    for y in spec.y.values() {
        let f = row(y);
        let mut run: Option<(f64, f64, String)> = None;
        let flush = |s: &mut String, run: &mut Option<(f64, f64, String)>| {
            if let Some((a, b, why)) = run.take() {
                let x = if a == b {
                    format!("{a}")
                } else {
                    format!("{a} … {b}")
                };
                s.push_str(&format!("# invalid y = {y}, x = {x} = {why}\n"));
            }
        };
        for &x in &xs {
            total += 1;
            match f.pair_at(x) {
                Ok(_) => flush(&mut s, &mut run),
                Err(why) => {
                    bad += 1;
                    all_speed &= why.contains("outside Ω's range");
                    first.get_or_insert_with(|| why.clone());
                    match &mut run {
                        Some((_, b, w)) if *w == why => *b = x,
                        _ => {
                            flush(&mut s, &mut run);
                            run = Some((x, x, why));
                        }
                    }
                }
            }
        }
        flush(&mut s, &mut run);
    }
    if total > 0 && bad == total {
        let why = first.unwrap_or_default();
        let speed = speed_held || [spec.x.param, spec.y.param].contains(&SweepParam::Rpm);
        if speed && all_speed {
            return fail(format!("--rpm: {why}"));
        }
        return fail(format!(
            "--x-from/--y-from: no pixel of the map gives a pair to solve (first: {why})"
        ));
    }
    Ok(s)
}

/// `hcrg merge`.
pub fn merge(a: &MergeArgs) -> Result<()> {
    let mut texts = Vec::with_capacity(a.files.len());
    for f in &a.files {
        let text =
            std::fs::read_to_string(f).map_err(|e| UserError(format!("{}: {e}", f.display())))?;
        texts.push((f.display().to_string(), text));
    }
    let files: Vec<(&str, &str)> = texts
        .iter()
        .map(|(n, t)| (n.as_str(), t.as_str()))
        .collect();
    let basins = files
        .first()
        .is_some_and(|(_, t)| t.lines().next() == Some(hcrg::basins_csv::MAGIC));
    let merged = if basins {
        hcrg::basins_csv::merge(&files)
    } else {
        map_csv::merge(&files)
    }
    .map_err(user)?;
    std::fs::write(&a.csv, merged).map_err(|e| UserError(format!("{}: {e}", a.csv.display())))
}

/// `text` safe inside an SVG text element.
fn xml_text(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Pixel size in the image: the map is drawn at least 400 px wide, at most 4 px per pixel.
fn cell(n: usize) -> f64 {
    (400.0 / n as f64).clamp(1.0, 4.0)
}

/// An axis end in `units`: as given when dimensionless, else 4 significant digits without
/// trailing zeros.
fn tick(units: &CsvUnits, param: SweepParam, v: f64) -> String {
    match units.units {
        Units::Dimensionless => v.to_string(),
        Units::Physical => {
            let v = units.to(param_quantity(param), v);
            let digits = if v == 0.0 || !v.is_finite() {
                0
            } else {
                (3 - v.abs().log10().floor() as i32).max(0) as usize
            };
            let s = format!("{v:.digits$}");
            if s.contains('.') {
                s.trim_end_matches('0').trim_end_matches('.').to_string()
            } else {
                s
            }
        }
    }
}

/// `#rrggbb` of an RGB triple.
fn hex([r, g, b]: [u8; 3]) -> String {
    format!("#{r:02x}{g:02x}{b:02x}")
}

/// The map as an SVG: one rectangle per pixel (y increasing upwards) in the page's colours of
/// `colour` (a K_v or exponent scale over the whole map, as the page's for a finished map;
/// `down`: the rows continued down of a map solved both ways, which the coexistence colouring
/// compares), axes' ranges and titles in `units`, the page's legend, and `overlay`'s curves
/// over the pixels.
fn map_svg(
    spec: &MapSpec,
    rows: &[Vec<Pixel>],
    down: Option<&Vec<Vec<Pixel>>>,
    units: &CsvUnits,
    colour: Colour,
    overlay: Option<&CurveOverlay>,
) -> String {
    use std::fmt::Write as _;
    let scales = Scales::of(rows.iter().flatten());
    let (cw, ch) = (cell(spec.x.count), cell(spec.y.count));
    let (w, h) = (cw * spec.x.count as f64, ch * spec.y.count as f64);
    let mut entries: Vec<(String, [u8; 3])> = match colour {
        Colour::DynamicFactor => kv_legend(scales.kv),
        c => colour_legend(c)
            .into_iter()
            .map(|(l, rgb)| (l.to_string(), rgb))
            .collect(),
    };
    if overlay.is_some() {
        entries.extend(curves::curve_legend());
    }
    let notes = overlay.map_or(&[][..], |o| o.notes.as_slice());
    let longest = entries
        .iter()
        .map(|(l, _)| l.chars().count())
        .max()
        .unwrap_or(0);
    let legend = (20.0 + 7.0 * longest as f64).max(150.0);
    let (left, top) = (60.0, 20.0);
    let noted = notes.iter().map(|n| n.chars().count()).max().unwrap_or(0);
    let width = (left + w + 20.0 + legend).max(left + 6.0 * noted as f64);
    let notes_top = (top + h + 52.0).max(top + 20.0 * entries.len() as f64 + 14.0);
    let height = (top + h + 50.0).max(notes_top + 16.0 * notes.len() as f64);
    let mut s = String::new();
    let _ = write!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" font-family="sans-serif" font-size="12"><rect width="100%" height="100%" fill="white"/>"#
    );
    for (r, row) in rows.iter().enumerate() {
        let yp = top + h - (r as f64 + 1.0) * ch;
        for (j, p) in row.iter().enumerate() {
            let d = down.and_then(|d| d.get(r)).and_then(|d| d.get(j));
            let _ = write!(
                s,
                r#"<rect x="{}" y="{yp}" width="{cw}" height="{ch}" fill="{}"/>"#,
                left + j as f64 * cw,
                hex(pair_rgb(p, d, colour, &scales))
            );
        }
    }
    if let Some(o) = overlay {
        s.push_str(&overlay_svg(spec, o, [left, top, w, h]));
    }
    let (x, y) = (spec.x, spec.y);
    let _ = write!(
        s,
        r#"<rect x="{left}" y="{top}" width="{w}" height="{h}" fill="none" stroke="black"/><text x="{left}" y="{}">{}</text><text x="{}" y="{}" text-anchor="end">{}</text><text x="{}" y="{}" text-anchor="middle">{}</text><text x="{}" y="{}" text-anchor="end">{}</text><text x="{}" y="{}" text-anchor="end">{}</text><text x="15" y="{}" text-anchor="middle" transform="rotate(-90 15 {})">{}</text>"#,
        top + h + 15.0,
        tick(units, x.param, x.from),
        left + w,
        top + h + 15.0,
        tick(units, x.param, x.to),
        left + w / 2.0,
        top + h + 35.0,
        param_title(x.param, units.units),
        left - 5.0,
        top + h,
        tick(units, y.param, y.from),
        left - 5.0,
        top + 10.0,
        tick(units, y.param, y.to),
        top + h / 2.0,
        top + h / 2.0,
        param_title(y.param, units.units),
    );
    for (k, note) in notes.iter().enumerate() {
        let _ = write!(
            s,
            r#"<text x="{left}" y="{}" font-size="11">{}</text>"#,
            notes_top + 16.0 * k as f64,
            xml_text(note)
        );
    }
    for (k, (label, rgb)) in entries.iter().enumerate() {
        let ly = top + k as f64 * 20.0;
        let lx = left + w + 20.0;
        let _ = write!(
            s,
            r#"<rect x="{lx}" y="{ly}" width="14" height="14" fill="{}" stroke="gray" stroke-width="0.5"/><text x="{}" y="{}">{}</text>"#,
            hex(*rgb),
            lx + 20.0,
            ly + 11.0,
            xml_text(label)
        );
    }
    s.push_str("</svg>");
    s
}

/// The curves of `o` over the map box `[left, top, w, h]`: each curve a polyline in its
/// kind's colour on a dark outline (clipped to the box), each codimension-two point a ring;
/// the labels (the kind at its place along a curve, a point's kind beside it) over them,
/// inside the box, turned leftwards in its right half so they stay in the picture.
fn overlay_svg(spec: &MapSpec, o: &CurveOverlay, [left, top, w, h]: [f64; 4]) -> String {
    use std::fmt::Write as _;
    let at = |p: [f64; 2]| image_point(spec, p, [left, top, w, h]);
    let inside = |[x, y]: [f64; 2]| (left..=left + w).contains(&x) && (top..=top + h).contains(&y);
    let mut s = format!(
        r#"<clipPath id="map-box"><rect x="{left}" y="{top}" width="{w}" height="{h}"/></clipPath><g clip-path="url(#map-box)">"#
    );
    let mut labels: Vec<([f64; 2], String, f64)> = Vec::new();
    for line in &o.lines {
        let pts: Vec<String> = line
            .points
            .iter()
            .map(|p| {
                let [x, y] = at(*p);
                format!("{x:.2},{y:.2}")
            })
            .collect();
        let pts = pts.join(" ");
        let _ = write!(
            s,
            r#"<polyline points="{pts}" fill="none" stroke="black" stroke-width="4"/><polyline points="{pts}" fill="none" stroke="{}" stroke-width="2" data-kind="{}"/>"#,
            hex(curves::curve_rgb(line.kind)),
            line.kind.name()
        );
        if let Some(p) = line.label_at().map(at).filter(|p| inside(*p)) {
            labels.push((p, curves::curve_label(line.kind), -4.0));
        }
    }
    for m in &o.marks {
        let [x, y] = at(m.at);
        let _ = write!(
            s,
            r#"<circle cx="{x:.2}" cy="{y:.2}" r="5" fill="none" stroke="{}" stroke-width="2.5" data-kind="{}"/>"#,
            hex(curves::CODIM_TWO_RGB),
            m.kind.name(),
        );
        if inside([x, y]) {
            labels.push(([x, y], m.kind.name().to_string(), 12.0));
        }
    }
    s.push_str("</g>");
    let mut placed: Vec<[f64; 2]> = Vec::new();
    for ([x, y], text, dy) in labels {
        // Step a label down past the ones already placed near it.
        let mut y = y + dy;
        while placed
            .iter()
            .any(|p| (p[0] - x).abs() < 90.0 && (p[1] - y).abs() < 13.0)
        {
            y += 13.0;
        }
        placed.push([x, y]);
        let (dx, anchor) = if x > left + w / 2.0 {
            (-7.0, "end")
        } else {
            (7.0, "start")
        };
        let _ = write!(
            s,
            r#"<text x="{:.2}" y="{:.2}" text-anchor="{anchor}" fill="black" stroke="white" stroke-width="3" paint-order="stroke">{}</text>"#,
            x + dx,
            y,
            xml_text(&text)
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use hcrg::analysis::classify::Motion;
    use hcrg::analysis::impact::ImpactRegime;
    use hcrg::analysis::sweep::Direction;
    use hcrg::model::GearPairParams;
    use hcrg::ui::map_panel::COEXISTENCE_LABEL;

    /// The PNG's axes in physical units: titles with their units, ends converted (Ω = 1 as
    /// the pair's pinion rpm, b = 2 as 2 b_c in µm); dimensionless: symbols and the values.
    #[test]
    fn map_svg_axes_read_in_the_chosen_units() {
        let params = GearPairParams::default();
        let axis = |param, from, to| Axis {
            param,
            from,
            to,
            count: 1,
        };
        let spec = MapSpec {
            x: axis(SweepParam::Omega, 1.0, 2.0),
            y: axis(SweepParam::B, 2.0, 3.0),
            direction: Direction::Up,
        };
        let pixel = Pixel {
            x: 1.0,
            y: 2.0,
            motion: Motion::Periodic(1),
            lle: -0.1,
            impact: ImpactRegime::NoImpact,
            u_min: 0.5,
            u_max: 1.5,
            dynamic_factor: 1.0,
        };
        let rows = vec![vec![pixel]];
        let mut units = CsvUnits::dimensionless(&params);
        let svg = map_svg(&spec, &rows, None, &units, Colour::Motion, None);
        assert!(
            svg.contains(">Ω</text>") && svg.contains(">b</text>"),
            "{svg}"
        );
        assert!(
            svg.contains(">1</text>") && svg.contains(">3</text>"),
            "{svg}"
        );
        units.units = Units::Physical;
        let svg = map_svg(&spec, &rows, None, &units, Colour::Motion, None);
        assert!(svg.contains(">n₁ (rpm)</text>"), "{svg}");
        assert!(svg.contains(">b (µm)</text>"), "{svg}");
        let wn = (params.stiffness.k0_n_per_m / params.equivalent_mass_kg()).sqrt();
        let rpm = wn / params.teeth[0] as f64 * 60.0 / std::f64::consts::TAU;
        let bc_um = params.nominal_dimension_m * 1e6;
        assert!(svg.contains(&format!(">{:.0}</text>", rpm)), "{rpm}: {svg}");
        let b = format!("{:.0}", 2.0 * bc_um);
        assert!(svg.contains(&format!(">{b}</text>")), "{b}: {svg}");
        assert!(!svg.contains(">Ω</text>"));
    }

    /// Each colouring draws a pixel in the page's colour for it and the page's legend: K_v on
    /// the map's own K_v range (its ends labelled), λ's legend text escaped for SVG.
    #[test]
    fn map_svg_colours_and_legends_are_the_pages() {
        let params = GearPairParams::default();
        let axis = |param, from, to, count| Axis {
            param,
            from,
            to,
            count,
        };
        let spec = MapSpec {
            x: axis(SweepParam::Omega, 1.0, 2.0, 2),
            y: axis(SweepParam::B, 2.0, 3.0, 1),
            direction: Direction::Up,
        };
        let pixel = |x: f64, motion, lle, impact, kv| Pixel {
            x,
            y: 2.0,
            motion,
            lle,
            impact,
            u_min: 0.5,
            u_max: 1.5,
            dynamic_factor: kv,
        };
        let rows = vec![vec![
            pixel(1.0, Motion::Periodic(1), -0.1, ImpactRegime::NoImpact, 1.25),
            pixel(2.0, Motion::Chaotic, 0.05, ImpactRegime::DoubleSided, 2.5),
        ]];
        let units = CsvUnits::dimensionless(&params);
        let scales = Scales::of(rows.iter().flatten());
        for colour in Colour::ALL {
            let svg = map_svg(&spec, &rows, None, &units, colour, None);
            for p in &rows[0] {
                let fill = format!(r#"fill="{}""#, hex(pair_rgb(p, None, colour, &scales)));
                assert!(svg.contains(&fill), "{colour:?}: {fill} in {svg}");
            }
            match colour {
                Colour::DynamicFactor => {
                    assert!(svg.contains(">K_v = 1.250</text>"), "{svg}");
                    assert!(svg.contains(">K_v = 2.500</text>"), "{svg}");
                }
                Colour::Lle => assert!(svg.contains(">λ &lt; 0 (stable)</text>"), "{svg}"),
                Colour::Motion => assert!(svg.contains(">chaotic</text>"), "{svg}"),
                Colour::Coexistence => assert!(
                    svg.contains(&format!(">{}</text>", xml_text(COEXISTENCE_LABEL))),
                    "{svg}"
                ),
                Colour::Impact => assert!(
                    svg.contains(&format!(">{}</text>", ImpactRegime::DoubleSided.label())),
                    "{svg}"
                ),
            }
            assert!(!svg.contains("NaN"), "{svg}");
        }
    }

    /// A map solved both ways is drawn in the coexistence colour exactly where its up and
    /// down pixels are two attractors, and the curves overlay puts each curve point where
    /// `image_point` says, labelled by kind, with each codimension-two point ringed and named.
    #[test]
    fn map_svg_marks_coexistence_and_draws_the_overlay_where_its_points_are() {
        use hcrg::analysis::curve::CodimTwoKind;
        use hcrg::ui::map_panel::curves::{CodimMark, CurveLine};
        use hcrg::ui::map_panel::COEXISTENCE_RGB;
        let params = GearPairParams::default();
        let axis = |param, from, to, count| Axis {
            param,
            from,
            to,
            count,
        };
        let spec = MapSpec {
            x: axis(SweepParam::Omega, 0.9, 1.0, 2),
            y: axis(SweepParam::Zeta, 0.04, 0.06, 2),
            direction: Direction::Up,
        };
        let pixel = |x: f64, y: f64, u: [f64; 2]| Pixel {
            x,
            y,
            motion: Motion::Periodic(1),
            lle: -0.1,
            impact: ImpactRegime::NoImpact,
            u_min: u[0],
            u_max: u[1],
            dynamic_factor: 1.5,
        };
        let (low, high) = ([4.2, 5.1], [1.5, 6.6]);
        let up = vec![
            vec![pixel(0.9, 0.04, low), pixel(1.0, 0.04, low)],
            vec![pixel(0.9, 0.06, low), pixel(1.0, 0.06, low)],
        ];
        let mut down = up.clone();
        down[0][1] = pixel(1.0, 0.04, high);
        let units = CsvUnits::dimensionless(&params);
        let overlay = CurveOverlay {
            lines: vec![CurveLine {
                kind: CurveKind::Fold,
                curve: 1,
                points: vec![[0.9, 0.04], [0.95, 0.05], [1.0, 0.06]],
            }],
            marks: vec![CodimMark {
                kind: CodimTwoKind::Cusp,
                at: [1.0, 0.06],
            }],
            notes: vec!["no grazing curve: none".into()],
        };
        let svg = map_svg(
            &spec,
            &up,
            Some(&down),
            &units,
            Colour::Coexistence,
            Some(&overlay),
        );
        let purple = format!(r#"fill="{}""#, hex(COEXISTENCE_RGB));
        assert_eq!(svg.matches(&purple).count(), 2, "one pixel and the legend");
        let (cw, ch) = (cell(2), cell(2));
        let box_ = [60.0, 20.0, 2.0 * cw, 2.0 * ch];
        let pts: Vec<String> = overlay.lines[0]
            .points
            .iter()
            .map(|p| {
                let [x, y] = image_point(&spec, *p, box_);
                format!("{x:.2},{y:.2}")
            })
            .collect();
        assert!(
            svg.contains(&format!(r#"points="{}""#, pts.join(" "))),
            "{pts:?} in {svg}"
        );
        let [cx, cy] = image_point(&spec, [1.0, 0.06], box_);
        assert!(
            svg.contains(&format!(r#"cx="{cx:.2}" cy="{cy:.2}""#)),
            "{svg}"
        );
        assert!(svg.contains(">fold curve</text>") && svg.contains(">cusp</text>"));
        assert!(svg.contains(">no grazing curve: none</text>"), "{svg}");
        let without = map_svg(&spec, &up, Some(&down), &units, Colour::Coexistence, None);
        assert!(!without.contains("polyline"));
    }
}
