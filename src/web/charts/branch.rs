//! The S-curve: the continued orbits' chosen quantity against the swept parameter, stable
//! parts solid and unstable parts dashed, one colour per branch, each bifurcation a dot on its
//! branch with a label at the top (labels that would overlap grouped).

use plotters::prelude::*;
use web_sys::HtmlCanvasElement;

use super::bifurcation::{Geom, Y_AREA_CSS_PX};
use super::{area, ctx2d, dashed, empty, err, extent, frame, tick, Metrics, Surface};
use crate::analysis::events::EventKind;
use crate::ui::branch_panel::Stretch;
use crate::ui::sweep::group_labels;

/// Colours of branches 1, 2, … (cycled).
pub const BRANCH_COLOURS: [[u8; 3]; 5] = [
    [31, 78, 153],
    [214, 60, 30],
    [30, 130, 70],
    [140, 60, 160],
    [200, 130, 0],
];

/// The colour of branch `id` (1-based).
pub fn branch_colour(id: usize) -> RGBColor {
    let c = BRANCH_COLOURS[(id.max(1) - 1) % BRANCH_COLOURS.len()];
    RGBColor(c[0], c[1], c[2])
}

/// What the chart draws: dimensionless data and the factors its axes are labelled with.
pub struct BranchPlot<'a> {
    /// The stretches of one stability.
    pub stretches: &'a [Stretch],
    /// The bifurcations: (kind, parameter, quantity on its branch, branch).
    pub events: &'a [(EventKind, f64, f64, usize)],
    /// The picked point, if any.
    pub picked: Option<(f64, f64)>,
    /// The parameter's axis title and axis units per dimensionless unit.
    pub x: (&'a str, f64),
    /// The quantity's axis title and axis units per dimensionless unit.
    pub y: (&'a str, f64),
}

/// Draw the S-curve; returns the plot area's geometry in the data's dimensionless values.
pub fn draw(canvas: &HtmlCanvasElement, plot: &BranchPlot) -> Result<Option<Geom>, String> {
    let surface = Surface::from(canvas);
    let (root, m) = area(&surface)?;
    let xs: Vec<f64> = plot
        .stretches
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0))
        .collect();
    let ys: Vec<f64> = plot
        .stretches
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .collect();
    if xs.is_empty() {
        empty(&root, &m, "no branches yet: press Continue orbits")?;
        return Ok(None);
    }
    let x = extent(xs.iter(), 1e-6);
    let (y0, y1) = extent(ys.iter(), 1e-6);
    let pad = 0.05 * (y1 - y0);
    // Room above the data for the event labels.
    let y = (
        y0 - pad,
        y1 + if plot.events.is_empty() {
            pad
        } else {
            0.18 * (y1 - y0)
        },
    );
    let (sx, sy) = (plot.x.1, plot.y.1);
    let chart = frame(
        &root,
        &m,
        (x.0 * sx, x.1 * sx),
        (y.0 * sy, y.1 * sy),
        plot.x.0,
        plot.y.0,
        &|v| tick(*v),
        Some(m.px(Y_AREA_CSS_PX)),
    )?;
    let mut chart = chart;
    let scaled = |pts: &[(f64, f64)]| -> Vec<(f64, f64)> {
        pts.iter().map(|p| (p.0 * sx, p.1 * sy)).collect()
    };
    for s in plot.stretches {
        let colour = branch_colour(s.branch);
        let pts = scaled(&s.points);
        if s.stable {
            chart
                .draw_series(LineSeries::new(pts, colour.stroke_width(m.px(2.2))))
                .map_err(err)?;
        } else {
            dashed(
                &surface,
                &chart,
                &pts,
                (m.px(7.0), m.px(5.0)),
                colour,
                m.px(1.8),
            )?;
        }
    }
    for (_, v, q, b) in plot.events {
        chart
            .draw_series(std::iter::once(Circle::new(
                (v * sx, q * sy),
                m.px(4.0),
                branch_colour(*b).filled(),
            )))
            .map_err(err)?;
    }
    if let Some((v, q)) = plot.picked {
        chart
            .draw_series(std::iter::once(Circle::new(
                (v * sx, q * sy),
                m.px(6.0),
                BLACK.stroke_width(m.px(2.0)),
            )))
            .map_err(err)?;
    }
    let geom = Geom::of(&chart, x, y, &m);
    root.present().map_err(err)?;
    drop(chart);
    draw_labels(canvas, &geom, &m, plot.events)?;
    Ok(Some(geom))
}

/// The events' labels in a row under the top of the plot, grouped where they would overlap,
/// each with a dotted line down to its first event's dot.
fn draw_labels(
    canvas: &HtmlCanvasElement,
    g: &Geom,
    m: &Metrics,
    events: &[(EventKind, f64, f64, usize)],
) -> Result<(), String> {
    let ctx = ctx2d(canvas)?;
    let marks: Vec<(f64, EventKind)> = events
        .iter()
        .map(|(k, v, q, _)| (g.to_px(*v, *q).0, *k))
        .collect();
    let h = m.px(16.0) as f64;
    let top = g.top as f64 + m.px(2.0) as f64;
    ctx.save();
    ctx.set_font(&format!("700 {}px {}", m.font(11.0), super::FONT));
    ctx.set_text_align("center");
    ctx.set_text_baseline("middle");
    let dash = js_sys::Array::of2(&(m.px(2.0) as f64).into(), &(m.px(3.0) as f64).into());
    for group in group_labels(&marks, m.px(34.0) as f64) {
        let w = ctx
            .measure_text(&group.text)
            .map(|t| t.width())
            .unwrap_or(20.0)
            + m.px(8.0) as f64;
        let left = (group.x - w / 2.0)
            .max(g.left as f64)
            .min((g.left + g.width) as f64 - w);
        let (k, v, q, b) = events[group.members[0]];
        let _ = k;
        let c = branch_colour(b);
        let colour = format!("rgb({},{},{})", c.0, c.1, c.2);
        let (px, py) = g.to_px(v, q);
        let _ = ctx.set_line_dash(&dash);
        ctx.set_line_width(m.px(1.0) as f64);
        ctx.set_stroke_style_str(&colour);
        ctx.begin_path();
        ctx.move_to(px.round() + 0.5, top + h);
        ctx.line_to(px.round() + 0.5, py);
        ctx.stroke();
        let _ = ctx.set_line_dash(&js_sys::Array::new());
        ctx.set_fill_style_str(&colour);
        ctx.fill_rect(left, top, w, h);
        ctx.set_fill_style_str("#fff");
        let _ = ctx.fill_text(&group.text, left + w / 2.0, top + h / 2.0 + 0.5);
    }
    ctx.restore();
    Ok(())
}
