//! The sweep's dynamic factor K_v = max F_d / F_m against Ω or the pinion rpm: the model's
//! value of each column (up and down sweeps) and, green dashed, ISO 6336-1 Method B's K_v of the
//! same pair ([`crate::ui::kv`]); grey: K_v = 1 (the static load).

use plotters::prelude::*;
use web_sys::HtmlCanvasElement;

use super::bifurcation::{DOWN, UP, Y_AREA_CSS_PX};
use super::{area, empty, err, extent, frame, tick, Metrics, REF};

/// The ISO 6336-1 curve (dashed; the legend's `.sw.iso` has the same colour).
pub const ISO: RGBColor = RGBColor(30, 130, 70);

/// Draw the K_v chart over `x` (axis units) with x title `x_desc`; `model` is the up and
/// down sweeps' points, `iso` the standard's curve (may be empty).
pub fn draw(
    canvas: &HtmlCanvasElement,
    x: (f64, f64),
    x_desc: &str,
    model: &[Vec<(f64, f64)>; 2],
    iso: &[(f64, f64)],
) -> Result<Metrics, String> {
    let (root, m) = area(&canvas.into())?;
    if !(x.0.is_finite() && x.1.is_finite() && x.1 > x.0) {
        empty(&root, &m, "no dynamic factor yet")?;
        return Ok(m);
    }
    let in_x = |p: &&(f64, f64)| p.0 >= x.0 && p.0 <= x.1;
    let ys = model
        .iter()
        .flatten()
        .chain(iso.iter())
        .filter(in_x)
        .map(|p| &p.1);
    let (y0, y1) = extent(ys.chain([&1.0]), 0.5);
    let y_fmt = |v: &f64| tick(*v);
    let mut chart = frame(
        &root,
        &m,
        x,
        (y0.min(0.9), y1),
        x_desc,
        "K_v = max F_d / F_m",
        &y_fmt,
        Some(m.px(Y_AREA_CSS_PX)),
    )?;
    chart
        .draw_series(LineSeries::new(
            [(x.0, 1.0), (x.1, 1.0)],
            REF.stroke_width(m.px(1.2)),
        ))
        .map_err(err)?;
    if iso.len() >= 2 {
        chart
            .draw_series(DashedLineSeries::new(
                iso.iter().copied().filter(|p| p.0 >= x.0 && p.0 <= x.1),
                m.px(7.0),
                m.px(4.0),
                ISO.stroke_width(m.px(1.8)),
            ))
            .map_err(err)?;
    }
    for (pts, rgb) in model.iter().zip([UP, DOWN]) {
        let colour = RGBColor(rgb[0], rgb[1], rgb[2]);
        let mut pts: Vec<(f64, f64)> = pts.iter().copied().filter(|p| in_x(&p)).collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        chart
            .draw_series(LineSeries::new(pts.clone(), colour.stroke_width(m.px(1.6))))
            .map_err(err)?;
        chart
            .draw_series(
                pts.iter()
                    .map(|p| Circle::new(*p, m.px(2.0), colour.filled())),
            )
            .map_err(err)?;
    }
    root.present().map_err(err)?;
    Ok(m)
}
