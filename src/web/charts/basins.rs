//! The basins plane on a canvas (one image pixel per start as `ImageData`, scaled up without
//! smoothing, u₀′ upwards; the rest start a ring, the attractors' section points dots, the
//! saddle orbit's a cross, the picked start a square) and the basin fractions against Ω
//! (one line per attractor, the rest start's change of basin a dashed line). The numbers and
//! colours come from `ui::basins_panel` (tested natively).

use plotters::prelude::*;
use wasm_bindgen::{Clamped, JsCast};
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement, ImageData};

use crate::ui::basins_panel::{rgb, FractionLine};

use super::map::Geom;
use super::{area, dashed, empty, err, fit, frame, tick, Surface, FONT};

/// What the plane's chart draws.
pub struct PlanePlot<'a> {
    /// Starts along u₀ and along u₀′.
    pub counts: (usize, usize),
    /// Each pixel's attractor number (0: not in), rows of u₀′ from the bottom.
    pub image: &'a [usize],
    /// The box: u₀ from, to.
    pub u: (f64, f64),
    /// The box: u₀′ from, to.
    pub du: (f64, f64),
    /// Section points (u, u′) of each attractor, by number.
    pub attractors: &'a [(usize, f64, f64)],
    /// The saddle orbit's section point.
    pub saddle: Option<(f64, f64)>,
    /// The picked start.
    pub picked: Option<(f64, f64)>,
}

fn context(canvas: &HtmlCanvasElement) -> Result<CanvasRenderingContext2d, String> {
    canvas
        .get_context("2d")
        .map_err(err)?
        .ok_or("canvas has no 2d context")?
        .dyn_into()
        .map_err(|_| "not a 2d context".to_string())
}

/// Draw the plane (or a hint when `plot` is None); returns the image's place.
pub fn draw_plane(canvas: &HtmlCanvasElement, plot: Option<&PlanePlot>) -> Result<Geom, String> {
    let m = fit(canvas);
    let ctx = context(canvas)?;
    let s = m.scale;
    let (w, h) = (m.width as f64 / s, m.height as f64 / s);
    let _ = ctx.set_transform(s, 0.0, 0.0, s, 0.0, 0.0);
    ctx.set_fill_style_str("#fff");
    ctx.fill_rect(0.0, 0.0, w, h);
    let (left, right, top, bottom) = (64.0, 14.0, 10.0, 44.0);
    let (pw, ph) = ((w - left - right).max(10.0), (h - top - bottom).max(10.0));
    let font = if w > 420.0 { 14.0 } else { 12.0 };
    ctx.set_font(&format!("{font}px {FONT}"));
    ctx.set_fill_style_str("#191c24");
    let Some(p) = plot else {
        ctx.set_text_align("center");
        let _ = ctx.fill_text(
            "Run labels every start of the box by the attractor it reaches",
            w / 2.0,
            h / 2.0,
        );
        return Ok(Geom {
            left,
            top,
            width: pw,
            height: ph,
            nx: 1,
            ny: 1,
        });
    };
    let (nx, ny) = p.counts;
    let mut bytes = vec![255u8; nx * ny * 4];
    for (k, n) in p.image.iter().enumerate().take(nx * ny) {
        let (row, col) = (k / nx, k % nx);
        // image rows run top down; plane rows bottom up
        let at = ((ny - 1 - row) * nx + col) * 4;
        let c = if *n == 0 { [235, 236, 240] } else { rgb(*n) };
        bytes[at..at + 3].copy_from_slice(&c);
    }
    let image = ImageData::new_with_u8_clamped_array_and_sh(Clamped(&bytes), nx as u32, ny as u32)
        .map_err(err)?;
    let off: HtmlCanvasElement = super::super::dom::document()
        .create_element("canvas")
        .map_err(err)?
        .dyn_into()
        .map_err(|_| "not a canvas".to_string())?;
    off.set_width(nx as u32);
    off.set_height(ny as u32);
    context(&off)?
        .put_image_data(&image, 0.0, 0.0)
        .map_err(err)?;
    ctx.set_image_smoothing_enabled(false);
    ctx.draw_image_with_html_canvas_element_and_dw_and_dh(&off, left, top, pw, ph)
        .map_err(err)?;
    ctx.set_stroke_style_str("#191c24");
    ctx.set_line_width(1.0);
    ctx.stroke_rect(left, top, pw, ph);
    // Data to CSS px: the box's ends at the first and last pixel centres.
    let span = |a: (f64, f64), n: usize, len: f64, v: f64| {
        let cell = len / n as f64;
        if n < 2 {
            return cell / 2.0;
        }
        cell / 2.0 + (v - a.0) / (a.1 - a.0) * (len - cell)
    };
    let sx = |u: f64| left + span(p.u, nx, pw, u);
    let sy = |du: f64| top + ph - span(p.du, ny, ph, du);
    let inside = |u: f64, du: f64| (p.u.0..=p.u.1).contains(&u) && (p.du.0..=p.du.1).contains(&du);
    for (n, u, du) in p.attractors {
        if inside(*u, *du) {
            let c = rgb(*n);
            ctx.set_fill_style_str(&format!("rgb({},{},{})", c[0], c[1], c[2]));
            ctx.begin_path();
            let _ = ctx.arc(sx(*u), sy(*du), 4.0, 0.0, std::f64::consts::TAU);
            ctx.fill();
            ctx.stroke();
        }
    }
    if inside(0.0, 0.0) {
        for (colour, width) in [("#fff", 3.0), ("#191c24", 1.5)] {
            ctx.set_stroke_style_str(colour);
            ctx.set_line_width(width);
            ctx.begin_path();
            let _ = ctx.arc(sx(0.0), sy(0.0), 6.0, 0.0, std::f64::consts::TAU);
            ctx.stroke();
        }
    }
    if let Some((u, du)) = p.saddle.filter(|(u, du)| inside(*u, *du)) {
        let (x, y) = (sx(u), sy(du));
        for (colour, width) in [("#fff", 4.0), ("#191c24", 2.0)] {
            ctx.set_stroke_style_str(colour);
            ctx.set_line_width(width);
            ctx.begin_path();
            ctx.move_to(x - 6.0, y - 6.0);
            ctx.line_to(x + 6.0, y + 6.0);
            ctx.move_to(x - 6.0, y + 6.0);
            ctx.line_to(x + 6.0, y - 6.0);
            ctx.stroke();
        }
    }
    if let Some((u, du)) = p.picked {
        ctx.set_stroke_style_str("#191c24");
        ctx.set_line_width(2.0);
        ctx.stroke_rect(sx(u) - 5.0, sy(du) - 5.0, 10.0, 10.0);
    }
    ctx.set_fill_style_str("#191c24");
    ctx.set_text_align("center");
    ctx.set_text_baseline("top");
    for v in [p.u.0, 0.5 * (p.u.0 + p.u.1), p.u.1] {
        let x = sx(v);
        ctx.fill_rect(x - 0.5, top + ph, 1.0, 5.0);
        let _ = ctx.fill_text(&tick(v), x, top + ph + 6.0);
    }
    let _ = ctx.fill_text("u₀ (start)", left + pw / 2.0, top + ph + 24.0);
    ctx.set_text_align("right");
    ctx.set_text_baseline("middle");
    for v in [p.du.0, 0.5 * (p.du.0 + p.du.1), p.du.1] {
        let y = sy(v);
        ctx.fill_rect(left - 5.0, y - 0.5, 5.0, 1.0);
        let _ = ctx.fill_text(&tick(v), left - 7.0, y);
    }
    ctx.save();
    let _ = ctx.translate(12.0, top + ph / 2.0);
    let _ = ctx.rotate(-std::f64::consts::FRAC_PI_2);
    ctx.set_text_align("center");
    let _ = ctx.fill_text("u₀′ (start)", 0.0, 0.0);
    ctx.restore();
    Ok(Geom {
        left,
        top,
        width: pw,
        height: ph,
        nx,
        ny,
    })
}

/// The basin fractions against Ω, with the rest start's changes of basin (before, after,
/// from, to) as dashed lines half way between.
pub fn draw_fractions(
    canvas: &HtmlCanvasElement,
    lines: &[FractionLine],
    changes: &[(f64, f64, usize, usize)],
) -> Result<(), String> {
    let surface = Surface::from(canvas);
    let (root, m) = area(&surface)?;
    let xs: Vec<f64> = lines
        .iter()
        .flat_map(|l| l.points.iter().map(|p| p.0))
        .collect();
    if xs.is_empty() {
        return empty(&root, &m, "no fractions yet: press Fractions against Ω");
    }
    let x0 = xs.iter().copied().fold(f64::INFINITY, f64::min);
    let x1 = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let x = if x1 > x0 {
        (x0, x1)
    } else {
        (x0 - 0.01, x0 + 0.01)
    };
    let mut chart = frame(
        &root,
        &m,
        x,
        (0.0, 1.0),
        "Ω",
        "share of the starts",
        &|v| tick(*v),
        None,
    )?;
    for l in lines {
        let c = rgb(l.id);
        let colour = RGBColor(c[0], c[1], c[2]);
        chart
            .draw_series(LineSeries::new(
                l.points.clone(),
                colour.stroke_width(m.px(2.2)),
            ))
            .map_err(err)?;
        chart
            .draw_series(
                l.points
                    .iter()
                    .map(|p| Circle::new(*p, m.px(3.0), colour.filled())),
            )
            .map_err(err)?;
    }
    for (a, b, _, _) in changes {
        let v = 0.5 * (a + b);
        dashed(
            &surface,
            &chart,
            &[(v, 0.0), (v, 1.0)],
            (m.px(6.0), m.px(4.0)),
            RGBColor(25, 28, 36),
            m.px(1.5),
        )?;
    }
    root.present().map_err(err)?;
    Ok(())
}
