//! `hcrg basins`: the basins of attraction in the plane of starts (u0, u0'), whole or one
//! shard, or the basin fractions along a parameter. The science is `analysis::basins`, the
//! file formats `basins_csv`; this module only parses, checks and writes.

use std::path::PathBuf;

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};

use hcrg::analysis::basins::{self, FractionSpec, Plane, PlaneResult, Span};
use hcrg::analysis::map::Shard;
use hcrg::analysis::sweep::SweepParam;
use hcrg::basins_csv::{self, BasinSettings};

use crate::args::{sweep_param_parser, IntegratorArg, ModelArgs};
use crate::cli::{fail, Result, UserError};
use crate::commands::write_file;

/// `hcrg basins`' flags.
#[derive(Args, Clone)]
pub struct BasinsArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// First u0 of the box of starts (u in units of b_c; the bearings start at rest).
    #[arg(long, allow_negative_numbers = true, default_value_t = -5.0)]
    pub u_from: f64,
    /// Last u0 of the box (> --u-from).
    #[arg(long, allow_negative_numbers = true, default_value_t = 15.0)]
    pub u_to: f64,
    /// Starts along u0, ≥ 1.
    #[arg(long, default_value_t = 100)]
    pub nu: usize,
    /// First u0' of the box (u' = du/dτ).
    #[arg(long, allow_negative_numbers = true, default_value_t = -10.0)]
    pub du_from: f64,
    /// Last u0' of the box (> --du-from).
    #[arg(long, allow_negative_numbers = true, default_value_t = 10.0)]
    pub du_to: f64,
    /// Starts along u0' (rows), ≥ 1.
    #[arg(long, default_value_t = 100)]
    pub ndu: usize,
    /// Output CSV of the plane (`#` settings and `# attractor N = …` lines, then
    /// u0,du0,attractor,motion,period,u_min,u_max, rows of u0' each in ascending u0).
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// PNG image of the plane (whole planes only): each basin in its colour, the rest start,
    /// the attractors' and the saddle orbit's section points marked.
    #[arg(long)]
    pub png: Option<PathBuf>,
    /// Compute only shard i of K (1-based): rows of u0' i, i+K, … (join with `hcrg merge`).
    #[arg(long)]
    pub shard: Option<String>,
    /// Basin fractions along this parameter instead of a plane (with --from, --to, --points,
    /// --samples and --fractions).
    #[arg(long, value_parser = sweep_param_parser())]
    pub param: Option<SweepParam>,
    /// First value of the fractions run.
    #[arg(long, allow_negative_numbers = true)]
    pub from: Option<f64>,
    /// Last value of the fractions run (> --from).
    #[arg(long, allow_negative_numbers = true)]
    pub to: Option<f64>,
    /// Values of the fractions run, ≥ 1.
    #[arg(long, default_value_t = 71)]
    pub points: usize,
    /// Seeded starts drawn from the box at every value of the fractions run.
    #[arg(long, default_value_t = 2000)]
    pub samples: usize,
    /// Seed of the fractions run's starts (the same starts at every value).
    #[arg(long, default_value_t = basins::DEFAULT_SEED)]
    pub seed: u64,
    /// Output CSV of the fractions run: value,attractor,fraction,motion,period,u_min,u_max
    /// (attractors matched across values by period and u range), with a `#` line where the
    /// rest start changes basin.
    #[arg(long)]
    pub fractions: Option<PathBuf>,
}

fn user(e: impl std::fmt::Display) -> UserError {
    UserError(e.to_string())
}

impl BasinsArgs {
    fn plane(&self) -> Plane {
        Plane {
            u: Span {
                from: self.u_from,
                to: self.u_to,
                count: self.nu,
            },
            du: Span {
                from: self.du_from,
                to: self.du_to,
                count: self.ndu,
            },
        }
    }
}

/// `hcrg basins`.
pub fn run(a: &BasinsArgs) -> Result<()> {
    if matches!(a.model.integrator, IntegratorArg::Dopri) {
        return fail("--integrator: basins integrate with rk4 (starts run on lanes)");
    }
    match (&a.param, &a.fractions) {
        (Some(p), Some(path)) => fractions(a, *p, path),
        (Some(_), None) => fail("--fractions: a run along --param writes --fractions FILE"),
        (None, Some(_)) => fail("--param: --fractions needs the parameter it varies"),
        (None, None) => plane(a),
    }
}

fn plane(a: &BasinsArgs) -> Result<()> {
    let shard = match &a.shard {
        Some(s) => Shard::parse(s).map_err(user)?,
        None => Shard::WHOLE,
    };
    let plane = a.plane();
    plane.validate().map_err(user)?;
    if a.png.is_some() && shard != Shard::WHOLE {
        return fail("--png: a shard is part of a plane; draw the merged plane unsharded");
    }
    if a.csv.is_none() && a.png.is_none() {
        return fail("--csv: a plane writes --csv FILE, --png FILE or both");
    }
    let base = a.model.controls()?;
    let window = a.model.window.window()?;
    let params = a.model.params()?;
    let rows: Vec<usize> = shard.rows(plane.du.count).collect();
    let bar = progress_bar(
        (rows.len() * plane.u.count) as u64,
        "basins {bar:40} {pos}/{len} starts, {elapsed} elapsed, ~{eta} left",
    );
    let r = basins::solve_plane(&params, &base, &window, &plane, &rows, |n| {
        bar.inc(n as u64)
    });
    bar.finish_and_clear();
    let r = r.map_err(UserError)?;
    let settings = BasinSettings {
        params,
        base,
        plane,
        window,
    };
    let text = basins_csv::write(&settings, shard, &r);
    if let Some(path) = &a.png {
        let svg = plane_svg(&plane, &r, &text);
        let png = crate::plot::svg_to_png(&svg, 1.0).map_err(UserError)?;
        std::fs::write(path, png).map_err(|e| UserError(format!("{}: {e}", path.display())))?;
    }
    if let Some(path) = &a.csv {
        write_file(path, &text)?;
    }
    Ok(())
}

fn fractions(a: &BasinsArgs, param: SweepParam, path: &std::path::Path) -> Result<()> {
    if a.csv.is_some() || a.png.is_some() || a.shard.is_some() {
        return fail(
            "--fractions: a fractions run writes only --fractions (drop --csv, --png, --shard)",
        );
    }
    let (Some(from), Some(to)) = (a.from, a.to) else {
        return fail("--from: a fractions run needs --from and --to");
    };
    let base = a.model.controls()?;
    let window = a.model.window.window()?;
    let params = a.model.params()?;
    let spec = FractionSpec {
        param,
        values: Span {
            from,
            to,
            count: a.points,
        },
        plane: a.plane(),
        samples: a.samples,
        seed: a.seed,
    };
    spec.validate(&base).map_err(user)?;
    let bar = progress_bar(
        a.points as u64,
        "fractions {bar:40} {pos}/{len} values, {elapsed} elapsed, ~{eta} left",
    );
    let values = basins::fractions(&params, &base, &window, &spec, |n| bar.inc(n as u64));
    bar.finish_and_clear();
    let values = values.map_err(UserError)?;
    let ids = basins::match_across(&values);
    write_file(
        path,
        &basins_csv::write_fractions(&params, &base, &window, &spec, &values, &ids),
    )
}

/// A progress bar on stderr with `template` (the map's style).
fn progress_bar(len: u64, template: &str) -> ProgressBar {
    let bar = ProgressBar::new(len);
    bar.set_style(
        ProgressStyle::with_template(template).unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}

use hcrg::ui::basins_panel::colour;

fn xml_text(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The plane as an SVG: one rectangle per start (u0' upwards) in its attractor's colour, the
/// rest start (a ring), each attractor's section points (dots) and the saddle orbit's (a
/// cross) at their (u, u'), the legend from the file's attractor lines.
fn plane_svg(plane: &Plane, r: &PlaneResult, csv: &str) -> String {
    use std::fmt::Write as _;
    let (nu, ndu) = (plane.u.count, plane.du.count);
    let cell = |n: usize| (400.0 / n as f64).clamp(1.0, 8.0);
    let (cw, ch) = (cell(nu), cell(ndu));
    let (w, h) = (cw * nu as f64, ch * ndu as f64);
    let (left, top, legend) = (60.0, 20.0, 470.0);
    let (width, height) = (left + w + 20.0 + legend, top + h + 50.0);
    let sx = |u: f64| left + (u - plane.u.from) / (plane.u.to - plane.u.from) * w;
    let sy = |du: f64| top + h - (du - plane.du.from) / (plane.du.to - plane.du.from) * h;
    let inside = |u: f64, du: f64| {
        (plane.u.from..=plane.u.to).contains(&u) && (plane.du.from..=plane.du.to).contains(&du)
    };
    let mut s = String::new();
    let _ = write!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" font-family="sans-serif" font-size="12"><rect width="100%" height="100%" fill="white"/>"#
    );
    let numbers: Vec<usize> = csv
        .lines()
        .skip_while(|l| *l != basins_csv::HEADER)
        .skip(1)
        .filter_map(|l| l.split(',').nth(2)?.parse().ok())
        .collect();
    for (k, n) in numbers.iter().enumerate() {
        let (row, col) = (k / nu, k % nu);
        let _ = write!(
            s,
            r#"<rect x="{}" y="{}" width="{cw}" height="{ch}" fill="{}"/>"#,
            left + col as f64 * cw,
            top + h - (row as f64 + 1.0) * ch,
            colour(*n)
        );
    }
    for (i, a) in r.catalogue.iter().enumerate() {
        for p in &a.section {
            if inside(p[2], p[5]) {
                let _ = write!(
                    s,
                    r#"<circle cx="{}" cy="{}" r="4" fill="{}" stroke="black"/>"#,
                    sx(p[2]),
                    sy(p[5]),
                    colour(i + 1)
                );
            }
        }
    }
    if inside(0.0, 0.0) {
        let _ = write!(
            s,
            r#"<circle cx="{}" cy="{}" r="6" fill="none" stroke="white" stroke-width="2"/><circle cx="{}" cy="{}" r="6" fill="none" stroke="black"/>"#,
            sx(0.0),
            sy(0.0),
            sx(0.0),
            sy(0.0)
        );
    }
    if let Some(sd) = &r.saddle {
        let x = &sd.state;
        if inside(x[2], x[5]) {
            let (cx, cy) = (sx(x[2]), sy(x[5]));
            let _ = write!(
                s,
                r#"<path d="M{} {}L{} {}M{} {}L{} {}" stroke="black" stroke-width="2"/>"#,
                cx - 6.0,
                cy - 6.0,
                cx + 6.0,
                cy + 6.0,
                cx - 6.0,
                cy + 6.0,
                cx + 6.0,
                cy - 6.0
            );
        }
    }
    let _ = write!(
        s,
        r#"<rect x="{left}" y="{top}" width="{w}" height="{h}" fill="none" stroke="black"/><text x="{left}" y="{}">{}</text><text x="{}" y="{}" text-anchor="end">{}</text><text x="{}" y="{}" text-anchor="middle">u₀</text><text x="{}" y="{}" text-anchor="end">{}</text><text x="{}" y="{}" text-anchor="end">{}</text><text x="15" y="{}" text-anchor="middle" transform="rotate(-90 15 {})">u₀′</text>"#,
        top + h + 15.0,
        plane.u.from,
        left + w,
        top + h + 15.0,
        plane.u.to,
        left + w / 2.0,
        top + h + 35.0,
        left - 5.0,
        top + h,
        plane.du.from,
        left - 5.0,
        top + 10.0,
        plane.du.to,
        top + h / 2.0,
        top + h / 2.0,
    );
    let lx = left + w + 20.0;
    let mut ly = top;
    for line in csv.lines().filter(|l| l.starts_with("# attractor ")) {
        let n: usize = line
            .trim_start_matches("# attractor ")
            .split(' ')
            .next()
            .and_then(|t| t.parse().ok())
            .unwrap_or(1);
        let text = line.trim_start_matches("# ");
        let (head, kick) = text.split_once(", kick").unwrap_or((text, ""));
        let _ = write!(
            s,
            r#"<rect x="{lx}" y="{ly}" width="14" height="14" fill="{}" stroke="gray" stroke-width="0.5"/><text x="{}" y="{}">{}</text>"#,
            colour(n),
            lx + 20.0,
            ly + 11.0,
            xml_text(&shorten(head))
        );
        ly += 18.0;
        if !kick.is_empty() {
            let _ = write!(
                s,
                r#"<text x="{}" y="{}" font-size="10">{}</text>"#,
                lx + 20.0,
                ly + 8.0,
                xml_text(&format!("kick{kick}"))
            );
            ly += 16.0;
        }
    }
    let _ = write!(
        s,
        r#"<text x="{lx}" y="{}">ring: rest start; dots: attractors; cross: saddle</text>"#,
        ly + 14.0
    );
    s.push_str("</svg>");
    s
}

/// An attractor line's numbers at 4 decimals for the legend.
fn shorten(text: &str) -> String {
    text.split(' ')
        .map(|w| {
            let parts: Vec<String> = w
                .trim_end_matches(',')
                .split("..")
                .map(|p| match p.parse::<f64>() {
                    Ok(v) if p.contains('.') => format!("{v:.4}"),
                    _ => p.to_string(),
                })
                .collect();
            let joined = parts.join("..");
            if w.ends_with(',') {
                joined + ","
            } else {
                joined
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}
