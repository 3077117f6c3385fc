//! The design study's chart (K_v, peak-to-peak DTE and the contact ratio ε against the varied
//! geometry input, three stacked plots on one x axis, impossible values marked) and the
//! Campbell diagram (natural frequencies against the mesh orders over pinion speed, their
//! crossings marked, with the last Ω sweep's K_v against speed under it).

use plotters::prelude::*;
use web_sys::HtmlCanvasElement;

use super::bifurcation::{Geom, Y_AREA_CSS_PX};
use super::{area, dashed, empty, err, extent, frame, rgb, tick, Area, Metrics, Surface};
use crate::analysis::campbell::{Campbell, MESH_ORDERS};
use crate::ui::study_panel::StudyPoint;

/// The model's K_v line (and the ε line).
const MODEL: RGBColor = RGBColor(31, 78, 153);
/// ISO 6336-1's K_v (dashed).
const ISO: RGBColor = RGBColor(214, 60, 30);
/// Peak-to-peak DTE.
const DTE: RGBColor = RGBColor(30, 130, 70);
/// Impossible values' marks.
const INVALID: RGBColor = RGBColor(150, 150, 150);

/// What the study chart draws.
pub struct StudyPlot<'a> {
    /// The solved values.
    pub points: &'a [StudyPoint],
    /// The impossible values.
    pub impossible: &'a [f64],
    /// The picked value, if any.
    pub picked: Option<f64>,
    /// The x axis title (the input with its unit).
    pub x_title: &'a str,
}

/// One of the stacked plots: its y title and its series (a dashed one optional).
struct Panel<'a> {
    title: &'a str,
    solid: (Vec<(f64, f64)>, RGBColor),
    dashed: Option<(Vec<(f64, f64)>, RGBColor)>,
}

/// Draw the study; returns the top plot's geometry (its x mapping is every plot's).
pub fn draw(canvas: &HtmlCanvasElement, plot: &StudyPlot) -> Result<Option<Geom>, String> {
    let surface = Surface::from(canvas);
    let (root, m) = area(&surface)?;
    if plot.points.is_empty() && plot.impossible.is_empty() {
        empty(
            &root,
            &m,
            "no study yet: pick an input and a range, then Run study",
        )?;
        return Ok(None);
    }
    let xs: Vec<f64> = plot
        .points
        .iter()
        .map(|p| p.value)
        .chain(plot.impossible.iter().copied())
        .collect();
    let x = extent(xs.iter(), 1e-9);
    let series = |f: &dyn Fn(&StudyPoint) -> Option<f64>| -> Vec<(f64, f64)> {
        plot.points
            .iter()
            .filter_map(|p| f(p).map(|y| (p.value, y)))
            .collect()
    };
    let panels = [
        Panel {
            title: "K_v",
            solid: (series(&|p| Some(p.kv)), MODEL),
            dashed: Some((series(&|p| p.iso_kv), ISO)),
        },
        Panel {
            title: "DTE p-p (µm)",
            solid: (series(&|p| Some(p.dte_pp_um)), DTE),
            dashed: None,
        },
        Panel {
            title: "ε",
            solid: (series(&|p| Some(p.contact_ratio)), MODEL),
            dashed: None,
        },
    ];
    let rows = root.split_evenly((3, 1));
    let mut top = None;
    for (i, (panel, sub)) in panels.iter().zip(&rows).enumerate() {
        let last = i + 1 == panels.len();
        let g = draw_panel(
            &surface,
            sub,
            &m,
            x,
            panel,
            plot,
            if last { plot.x_title } else { "" },
        )?;
        if i == 0 {
            top = g;
        }
    }
    root.present().map_err(err)?;
    Ok(top)
}

/// One stacked plot with the impossible values as grey bars and the picked value as a line.
fn draw_panel(
    surface: &Surface,
    root: &Area,
    m: &Metrics,
    x: (f64, f64),
    panel: &Panel,
    plot: &StudyPlot,
    x_title: &str,
) -> Result<Option<Geom>, String> {
    let ys: Vec<f64> = panel
        .solid
        .0
        .iter()
        .chain(panel.dashed.iter().flat_map(|d| d.0.iter()))
        .map(|p| p.1)
        .collect();
    let y = extent(ys.iter(), 1e-6);
    let mut chart = frame(
        root,
        m,
        x,
        y,
        x_title,
        panel.title,
        &|v| tick(*v),
        Some(m.px(Y_AREA_CSS_PX)),
    )?;
    for &v in plot.impossible {
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(v, y.0), (v, y.1)],
                INVALID.stroke_width(m.px(3.0)),
            )))
            .map_err(err)?;
    }
    if let Some(v) = plot.picked {
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(v, y.0), (v, y.1)],
                BLACK.stroke_width(m.px(1.5)),
            )))
            .map_err(err)?;
    }
    let (pts, colour) = &panel.solid;
    chart
        .draw_series(LineSeries::new(pts.clone(), colour.stroke_width(m.px(2.0))))
        .map_err(err)?;
    chart
        .draw_series(
            pts.iter()
                .map(|p| Circle::new(*p, m.px(2.5), colour.filled())),
        )
        .map_err(err)?;
    if let Some((pts, colour)) = &panel.dashed {
        dashed(
            surface,
            &chart,
            pts,
            (m.px(6.0), m.px(4.0)),
            *colour,
            m.px(1.8),
        )?;
    }
    Ok(Some(Geom::of(&chart, x, y, m)))
}

/// Draw the Campbell diagram of `c`, with `kv` (pinion rpm, model K_v of the last Ω sweep)
/// under it when there is one.
pub fn draw_campbell(
    canvas: &HtmlCanvasElement,
    c: Option<&Campbell>,
    kv: &[(f64, f64)],
) -> Result<(), String> {
    let surface = Surface::from(canvas);
    let (root, m) = area(&surface)?;
    let Some(c) = c.filter(|c| c.pinion_rpm.len() >= 2) else {
        empty(&root, &m, "computing the Campbell diagram…")?;
        return Ok(());
    };
    // The speeds up to a little past the last resonance (the diagram's file has them all).
    let last_crossing = c.crossings.iter().map(|x| x.pinion_rpm).fold(0.0, f64::max);
    let full = (c.pinion_rpm[0], c.pinion_rpm[c.pinion_rpm.len() - 1]);
    let rpm = (
        full.0,
        if last_crossing > full.0 {
            full.1.min(1.3 * last_crossing)
        } else {
            full.1
        },
    );
    let f_top = c.natural_frequencies_hz[2].max(1.0) * 1.25;
    let (upper, lower) = if kv.is_empty() {
        (root.clone(), None)
    } else {
        let (a, b) = root.split_vertically((m.height as f64 * 0.62) as u32);
        (a, Some(b))
    };
    let mut chart = frame(
        &upper,
        &m,
        rpm,
        (0.0, f_top),
        if lower.is_some() {
            ""
        } else {
            "pinion speed n₁ (rpm)"
        },
        "frequency (Hz)",
        &|v| tick(*v),
        Some(m.px(Y_AREA_CSS_PX)),
    )?;
    // Each order k × z₁ n₁ / 60 is a straight line through the origin: drawn from the first
    // speed to where it leaves the top of the plot.
    for k in 0..MESH_ORDERS as usize {
        let (Some(first), Some(last)) = (c.orders_hz.first(), c.orders_hz.last()) else {
            break;
        };
        let (f0, f1) = (first[k], last[k]);
        let at = |n: f64| f0 + (f1 - f0) * (n - full.0) / (full.1 - full.0);
        let top = if f1 > f0 {
            full.0 + (full.1 - full.0) * (f_top - f0) / (f1 - f0)
        } else {
            rpm.1
        };
        let n_end = top.min(rpm.1);
        let end = (n_end, at(n_end));
        let shade = 60 + (k as u8) * 25;
        chart
            .draw_series(LineSeries::new(
                [(rpm.0, f0), end],
                RGBColor(shade, shade, shade).stroke_width(m.px(1.2)),
            ))
            .map_err(err)?;
    }
    for f in c.natural_frequencies_hz {
        dashed(
            &surface,
            &chart,
            &[(rpm.0, f), (rpm.1, f)],
            (m.px(6.0), m.px(4.0)),
            MODEL,
            m.px(1.8),
        )?;
    }
    chart
        .draw_series(c.crossings.iter().map(|x| {
            let f = c.natural_frequencies_hz[x.mode - 1];
            Circle::new((x.pinion_rpm, f), m.px(4.0), ISO.filled())
        }))
        .map_err(err)?;
    if let Some(lower) = lower {
        let ys: Vec<f64> = kv.iter().map(|p| p.1).collect();
        let y = extent(ys.iter(), 1e-3);
        let mut k = frame(
            &lower,
            &m,
            rpm,
            y,
            "pinion speed n₁ (rpm)",
            "K_v (sweep)",
            &|v| tick(*v),
            Some(m.px(Y_AREA_CSS_PX)),
        )?;
        for x in &c.crossings {
            k.draw_series(std::iter::once(PathElement::new(
                vec![(x.pinion_rpm, y.0), (x.pinion_rpm, y.1)],
                rgb([240, 170, 150]).stroke_width(m.px(1.0)),
            )))
            .map_err(err)?;
        }
        let inside: Vec<(f64, f64)> = kv
            .iter()
            .copied()
            .filter(|p| p.0 >= rpm.0 && p.0 <= rpm.1)
            .collect();
        k.draw_series(
            inside
                .iter()
                .map(|p| Circle::new(*p, m.px(1.5), DTE.filled())),
        )
        .map_err(err)?;
    }
    root.present().map_err(err)
}
