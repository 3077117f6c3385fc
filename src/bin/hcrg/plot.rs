//! SVG figures for the CLI (plotters' SVG backend). Dense scatter is reduced to one mark per
//! output pixel before drawing, so a 10⁵-point diagram stays a small file.

use std::collections::HashSet;
use std::ops::Range;

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use hcrg::analysis::gear_branch::BranchResult;
use hcrg::analysis::gear_curve::CurveResult;
use hcrg::analysis::point::PointAnalysis;
use hcrg::analysis::sweep::{Direction, SweepParam, SweepPoint};
use hcrg::export::{param_title, CsvUnits};
use hcrg::gear::TvmsReport;
use hcrg::model::units::{label, Quantity, Units};
use hcrg::model::GearSystem;
use hcrg::ui::units::SweepAxes;

const UP: RGBColor = RGBColor(20, 70, 160);
const DOWN: RGBColor = RGBColor(210, 80, 20);

/// [`range`] spanning at least `min_span` (a settled period-1 branch would otherwise fill
/// the axis with its last-digit scatter).
fn range_at_least(values: impl Iterator<Item = f64>, min_span: f64) -> (f64, f64) {
    let (lo, hi) = range(values);
    if hi - lo >= min_span {
        return (lo, hi);
    }
    let mid = 0.5 * (lo + hi);
    (mid - 0.5 * min_span, mid + 0.5 * min_span)
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-9);
    (lo - pad, hi + pad)
}

/// A chart's frame: margin and label areas in px, the axis labels' font size (plotters'
/// default when `None`).
#[derive(Debug, Clone, Copy)]
struct Frame {
    margin: u32,
    x_label_area: u32,
    y_label_area: u32,
    label_size: Option<u32>,
}

/// The bifurcation diagram and its LLE chart.
const DIAGRAM: Frame = Frame {
    margin: 12,
    x_label_area: 40,
    y_label_area: 80,
    label_size: Some(16),
};
/// One of the three response panels.
const PANEL: Frame = Frame {
    margin: 10,
    x_label_area: 35,
    y_label_area: 55,
    label_size: None,
};
/// The TVMS curve.
const TVMS: Frame = Frame {
    margin: 12,
    x_label_area: 40,
    y_label_area: 70,
    label_size: None,
};

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A chart over `x` × `y` on `area` in `frame`, with its caption (text, font size), mesh and
/// axis descriptions drawn; `None` when plotters cannot lay it out (the figure then lacks it).
fn framed<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    frame: Frame,
    caption: Option<(&str, u32)>,
    (x, y): (Range<f64>, Range<f64>),
    (x_desc, y_desc): (&str, &str),
) -> Option<Chart<'a, DB>> {
    let mut builder = ChartBuilder::on(area);
    if let Some((text, size)) = caption {
        builder.caption(text, ("sans-serif", size));
    }
    let mut chart = builder
        .margin(frame.margin)
        .x_label_area_size(frame.x_label_area)
        .y_label_area_size(frame.y_label_area)
        .build_cartesian_2d(x, y)
        .ok()?;
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(x_desc).y_desc(y_desc);
    if let Some(size) = frame.label_size {
        mesh.label_style(("sans-serif", size));
    }
    let _ = mesh.draw();
    Some(chart)
}

/// The axes of a sweep figure in the chosen units: the page's [`SweepAxes`] (one home for the
/// scale of each axis) with the figures' own titles, from `model::units::label`.
pub fn sweep_axes(param: SweepParam, units: &CsvUnits) -> SweepAxes {
    let u = units.units;
    SweepAxes {
        x_title: param_title(param, u),
        u_title: format!(
            "{} (Poincaré section, τ = kT)",
            label(Quantity::Deflection, u)
        ),
        lle_title: format!("LLE {}", label(Quantity::Rate, u)),
        ..SweepAxes::new(param, u, &units.scales)
    }
}

/// Bifurcation diagram (Poincaré u over the parameter) above its LLE chart, one x axis.
pub fn bifurcation_svg(pts: &[SweepPoint], axes: &SweepAxes, title: &str) -> String {
    let mut s = String::new();
    let (sx, su, sl) = (axes.x_scale, axes.u_scale, axes.lle_scale);
    {
        let root = SVGBackend::with_string(&mut s, (1200, 900)).into_drawing_area();
        let _ = root.fill(&WHITE);
        let (top, bottom) = root.split_vertically(560);
        let (x0, x1) = range(pts.iter().map(|p| p.value * sx));
        let (u0, u1) = range_at_least(
            pts.iter()
                .flat_map(|p| p.poincare.iter().map(|q| q[0] * su)),
            su,
        );
        let (l0, l1) = range(pts.iter().map(|p| p.lle * sl).chain([0.0]));
        if let Some(mut chart) = framed(
            &top,
            DIAGRAM,
            Some((title, 24)),
            (x0..x1, u0..u1),
            (&axes.x_title, &axes.u_title),
        ) {
            for (dir, color) in [(Direction::Up, UP), (Direction::Down, DOWN)] {
                let mut seen = HashSet::new();
                let marks: Vec<(f64, f64)> = pts
                    .iter()
                    .filter(|p| p.direction == dir)
                    .flat_map(|p| p.poincare.iter().map(move |q| (p.value * sx, q[0] * su)))
                    .filter(|(x, y)| {
                        let px = ((x - x0) / (x1 - x0) * 1100.0) as i64;
                        let py = ((y - u0) / (u1 - u0) * 500.0) as i64;
                        seen.insert((px, py))
                    })
                    .collect();
                let _ = chart.draw_series(
                    marks
                        .into_iter()
                        .map(|(x, y)| Circle::new((x, y), 1, color.filled())),
                );
            }
        }
        if let Some(mut chart) = framed(
            &bottom,
            DIAGRAM,
            None,
            (x0..x1, l0..l1),
            (&axes.x_title, &axes.lle_title),
        ) {
            let _ = chart.draw_series(LineSeries::new(
                [(x0, 0.0), (x1, 0.0)],
                BLACK.stroke_width(1),
            ));
            for (dir, color) in [(Direction::Up, UP), (Direction::Down, DOWN)] {
                let line: Vec<(f64, f64)> = pts
                    .iter()
                    .filter(|p| p.direction == dir && p.lle.is_finite())
                    .map(|p| (p.value * sx, p.lle * sl))
                    .collect();
                let _ = chart.draw_series(LineSeries::new(line, color.stroke_width(2)));
            }
        }
        let _ = root.present();
    }
    s
}

/// Orbit branches: max u over each orbit against the parameter, stable parts thick, unstable
/// parts thin, one colour per branch, the bifurcations marked.
pub fn branch_svg(r: &BranchResult, axes: &SweepAxes, title: &str) -> String {
    const COLOURS: [RGBColor; 4] = [UP, DOWN, RGBColor(30, 140, 60), RGBColor(130, 40, 160)];
    let mut s = String::new();
    let (sx, su) = (axes.x_scale, axes.u_scale);
    {
        let root = SVGBackend::with_string(&mut s, (1200, 700)).into_drawing_area();
        let _ = root.fill(&WHITE);
        let (x0, x1) = range(r.rows.iter().map(|p| p.value * sx));
        let (u0, u1) = range_at_least(r.rows.iter().map(|p| p.u_max * su), su);
        let y_title = format!(
            "max {} over the orbit",
            axes.u_title.split(" (P").next().unwrap_or("u")
        );
        if let Some(mut chart) = framed(
            &root,
            DIAGRAM,
            Some((title, 24)),
            (x0..x1, u0..u1),
            (&axes.x_title, &y_title),
        ) {
            for b in &r.branches {
                let colour = COLOURS[(b.id - 1) % COLOURS.len()];
                let rows: Vec<_> = r.rows.iter().filter(|p| p.branch == b.id).collect();
                for pair in rows.windows(2) {
                    let stable = pair[0].stable && pair[1].stable;
                    let style = if stable {
                        colour.stroke_width(3)
                    } else {
                        colour.mix(0.6).stroke_width(1)
                    };
                    let line = pair.iter().map(|p| (p.value * sx, p.u_max * su));
                    let _ = chart.draw_series(LineSeries::new(line, style));
                }
                for e in r.events.iter().filter(|e| e.branch == b.id) {
                    let nearest = rows.iter().min_by(|p, q| {
                        (p.value - e.value)
                            .abs()
                            .total_cmp(&(q.value - e.value).abs())
                    });
                    if let Some(p) = nearest {
                        let _ = chart.draw_series(std::iter::once(Cross::new(
                            (e.value * sx, p.u_max * su),
                            5,
                            BLACK.stroke_width(2),
                        )));
                    }
                }
            }
        }
        let _ = root.present();
    }
    s
}

/// Two-parameter curves in their box: one colour per curve, its one-parameter events (where it
/// started) as crosses, its codimension-two points as labelled circles.
pub fn curve_svg(r: &CurveResult, bounds: [[f64; 2]; 2], title: &str) -> String {
    const COLOURS: [RGBColor; 4] = [UP, DOWN, RGBColor(30, 140, 60), RGBColor(130, 40, 160)];
    let mut s = String::new();
    {
        let root = SVGBackend::with_string(&mut s, (1000, 800)).into_drawing_area();
        let _ = root.fill(&WHITE);
        let [[x0, x1], [y0, y1]] = bounds;
        let axes = (
            param_title(r.params[0], Units::Dimensionless),
            param_title(r.params[1], Units::Dimensionless),
        );
        if let Some(mut chart) = framed(
            &root,
            DIAGRAM,
            Some((title, 24)),
            (x0..x1, y0..y1),
            (&axes.0, &axes.1),
        ) {
            for c in &r.curves {
                let colour = COLOURS[(c.id - 1) % COLOURS.len()];
                let line = r
                    .rows
                    .iter()
                    .filter(|p| p.curve == c.id)
                    .map(|p| (p.params[0], p.params[1]));
                let _ = chart.draw_series(LineSeries::new(line, colour.stroke_width(3)));
                let starts = c
                    .events
                    .iter()
                    .map(|v| Cross::new((*v, r.base_value2), 6, BLACK.stroke_width(2)));
                let _ = chart.draw_series(starts);
            }
            for p in &r.codim_two {
                let at = (p.params[0], p.params[1]);
                let _ =
                    chart.draw_series(std::iter::once(Circle::new(at, 6, BLACK.stroke_width(2))));
                let _ = chart.draw_series(std::iter::once(Text::new(
                    p.kind.name(),
                    at,
                    ("sans-serif", 18),
                )));
            }
        }
        let _ = root.present();
    }
    s
}

/// Time waveform, phase portrait with Poincaré points, and spectrum of one steady state.
pub fn response_svg(
    sys: &GearSystem,
    a: &PointAnalysis,
    spectrum: &(Vec<f64>, Vec<f64>),
    title: &str,
    units: &CsvUnits,
) -> String {
    let u = units.units;
    let factor = |q: Quantity| units.scales.factor(Some(q), u);
    let (st, su, sv, sf) = (
        factor(Quantity::Time),
        factor(Quantity::Deflection),
        factor(Quantity::Velocity),
        factor(Quantity::Frequency),
    );
    let (u_title, du_title) = (label(Quantity::Deflection, u), label(Quantity::Velocity, u));
    let lle = match u {
        Units::Dimensionless => format!("LLE = {:.5}", a.lle),
        Units::Physical => format!(
            "LLE {} = {:.2}",
            label(Quantity::Rate, u),
            units.to(Some(Quantity::Rate), a.lle)
        ),
    };
    let mut s = String::new();
    {
        let root = SVGBackend::with_string(&mut s, (1500, 520)).into_drawing_area();
        let _ = root.fill(&WHITE);
        let root = root
            .titled(
                &format!("{title} — {}, {lle}", a.motion.label()),
                ("sans-serif", 22),
            )
            .unwrap_or(root);
        let panels = root.split_evenly((1, 3));
        let n = sys.steps_per_period();
        let h = sys.step();
        let keep = (20 * n).min(a.run.u.len());
        let start = a.run.u.len() - keep;
        let wave: Vec<(f64, f64)> = (start..a.run.u.len())
            .map(|i| (i as f64 * h * st, a.run.u[i] * su))
            .collect();
        let (t0, t1) = range(wave.iter().map(|p| p.0));
        let (u0, u1) = range(a.run.u.iter().map(|x| x * su));
        let t_title = format!("{} (from start of window)", label(Quantity::Time, u));
        if let Some(mut c) = framed(
            &panels[0],
            PANEL,
            Some(("time waveform", 18)),
            (t0..t1, u0..u1),
            (&t_title, u_title),
        ) {
            let _ = c.draw_series(LineSeries::new(wave, UP.stroke_width(1)));
        }
        let (v0, v1) = range(a.run.du.iter().map(|x| x * sv));
        if let Some(mut c) = framed(
            &panels[1],
            PANEL,
            Some(("phase portrait + Poincaré map", 18)),
            (u0..u1, v0..v1),
            (u_title, du_title),
        ) {
            let phase: Vec<(f64, f64)> = (start..a.run.u.len())
                .map(|i| (a.run.u[i] * su, a.run.du[i] * sv))
                .collect();
            let _ = c.draw_series(LineSeries::new(
                phase,
                RGBColor(120, 120, 120).stroke_width(1),
            ));
            let _ = c.draw_series(
                a.run
                    .poincare
                    .iter()
                    .map(|p| Circle::new((p[2] * su, p[5] * sv), 3, DOWN.filled())),
            );
        }
        let (f, amp) = spectrum;
        let limit = hcrg::analysis::live::spectrum_limit(sys.constants.omega) * sf;
        let line: Vec<(f64, f64)> = f.iter().zip(amp).map(|(w, a)| (w * sf, a * su)).collect();
        let (a0, a1) = range(line.iter().map(|p| p.1).chain([0.0]));
        let (spectrum_title, amp_title) = match u {
            Units::Dimensionless => ("FFT spectrum of u".to_string(), "amplitude".to_string()),
            Units::Physical => (
                "FFT spectrum of δ".to_string(),
                format!("amplitude {}", label(Quantity::Deflection, u)),
            ),
        };
        if let Some(mut c) = framed(
            &panels[2],
            PANEL,
            Some((&spectrum_title, 18)),
            (0.0..limit, a0.max(0.0)..a1),
            (label(Quantity::Frequency, u), &amp_title),
        ) {
            let _ = c.draw_series(LineSeries::new(line, UP.stroke_width(1)));
        }
        let _ = root.present();
    }
    s
}

/// The TVMS curve over one mesh period, each pair and the Fourier reconstruction.
pub fn tvms_svg(r: &TvmsReport) -> String {
    let mut s = String::new();
    {
        let root = SVGBackend::with_string(&mut s, (1100, 600)).into_drawing_area();
        let _ = root.fill(&WHITE);
        let c = &r.curve;
        let (x0, x1) = range(c.pinion_angle_deg.iter().copied());
        let (k0, k1) = range(
            c.total_n_per_m
                .iter()
                .chain(c.per_pair_n_per_m.iter().flatten())
                .map(|k| k / 1e8)
                .chain([0.0]),
        );
        let caption = format!("TVMS, ε = {:.3}, k0 = {:.4e} N/m", r.contact_ratio, r.k0);
        if let Some(mut chart) = framed(
            &root,
            TVMS,
            Some((&caption, 22)),
            (x0..x1, k0..k1),
            ("pinion angle θ_1 (°)", "stiffness (10⁸ N/m)"),
        ) {
            for pair in &c.per_pair_n_per_m {
                let line = c
                    .pinion_angle_deg
                    .iter()
                    .zip(pair)
                    .filter(|(_, k)| **k > 0.0)
                    .map(|(x, k)| (*x, k / 1e8));
                let _ = chart
                    .draw_series(line.map(|p| Circle::new(p, 1, RGBColor(150, 150, 150).filled())));
            }
            let total = c
                .pinion_angle_deg
                .iter()
                .zip(&c.total_n_per_m)
                .map(|(x, k)| (*x, k / 1e8));
            let _ = chart.draw_series(LineSeries::new(total, UP.stroke_width(2)));
            let fit = c
                .pinion_angle_deg
                .iter()
                .zip(&c.fourier_n_per_m)
                .map(|(x, k)| (*x, k / 1e8));
            let _ = chart.draw_series(LineSeries::new(fit, DOWN.stroke_width(2)));
        }
        let _ = root.present();
    }
    s
}

/// Rasterise an SVG figure to PNG at `scale` × its size, with text set in the system fonts.
/// Errors (no fonts on the machine, bad SVG) come back as a message; nothing panics.
pub fn svg_to_png(svg: &str, scale: f32) -> Result<Vec<u8>, String> {
    use resvg::{tiny_skia, usvg};
    let mut options = usvg::Options::default();
    options.fontdb_mut().load_system_fonts();
    // plotters writes font-family="sans-serif"; map it to a sans face this machine has.
    let family = [
        "DejaVu Sans",
        "Liberation Sans",
        "Noto Sans",
        "FreeSans",
        "Arial",
    ]
    .into_iter()
    .find(|f| {
        options
            .fontdb
            .faces()
            .any(|face| face.families.iter().any(|(name, _)| name == f))
    })
    .ok_or("no sans-serif system font for the PNG text (install fonts-dejavu-core)")?;
    options.fontdb_mut().set_sans_serif_family(family);
    let tree = usvg::Tree::from_str(svg, &options).map_err(|e| format!("SVG: {e}"))?;
    let size = tree
        .size()
        .to_int_size()
        .scale_by(scale)
        .ok_or("PNG size out of range")?;
    let mut pixmap =
        tiny_skia::Pixmap::new(size.width(), size.height()).ok_or("PNG size out of range")?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    pixmap.encode_png().map_err(|e| format!("PNG: {e}"))
}

/// A design study: the model's K_v and the ISO 6336-1 K_v (top) and the contact ratio ε
/// (bottom) against the varied input; invalid values are left out.
pub fn design_svg(study: &hcrg::analysis::design::DesignStudy, x_title: &str) -> String {
    let valid: Vec<(f64, &hcrg::analysis::design::DesignPoint)> = study
        .rows
        .iter()
        .filter_map(|r| r.outcome.as_ref().ok().map(|p| (r.value, p)))
        .collect();
    let mut s = String::new();
    {
        let root = SVGBackend::with_string(&mut s, (1000, 750)).into_drawing_area();
        let _ = root.fill(&WHITE);
        let (top, bottom) = root.split_vertically(450);
        let (x0, x1) = range(study.rows.iter().map(|r| r.value));
        let kv = valid
            .iter()
            .flat_map(|(_, p)| [Some(p.dynamic_factor), p.iso_kv])
            .flatten()
            .chain([1.0]);
        let (k0, k1) = range(kv);
        let caption = format!("design study over {x_title}: K_v (blue: model, orange: ISO 6336-1)");
        if let Some(mut chart) = framed(
            &top,
            TVMS,
            Some((&caption, 20)),
            (x0..x1, k0..k1),
            (x_title, "K_v"),
        ) {
            let model = valid.iter().map(|(x, p)| (*x, p.dynamic_factor));
            let _ = chart.draw_series(LineSeries::new(model.clone(), UP.stroke_width(2)));
            let _ = chart.draw_series(model.map(|p| Circle::new(p, 3, UP.filled())));
            let iso = valid.iter().filter_map(|(x, p)| p.iso_kv.map(|k| (*x, k)));
            let _ = chart.draw_series(LineSeries::new(iso, DOWN.stroke_width(2)));
        }
        let (e0, e1) = range_at_least(valid.iter().map(|(_, p)| p.contact_ratio), 0.1);
        if let Some(mut chart) = framed(
            &bottom,
            TVMS,
            None,
            (x0..x1, e0..e1),
            (x_title, "contact ratio ε"),
        ) {
            let eps = valid.iter().map(|(x, p)| (*x, p.contact_ratio));
            let _ = chart.draw_series(LineSeries::new(eps.clone(), BLACK.stroke_width(2)));
            let _ = chart.draw_series(eps.map(|p| Circle::new(p, 3, BLACK.filled())));
        }
        let _ = root.present();
    }
    s
}
