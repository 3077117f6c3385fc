//! The bifurcation diagram (Poincaré samples of u against the swept parameter) and the LLE
//! chart under it, on one parameter axis.
//!
//! Axes, grid and labels come from plotters; the samples (10⁵-10⁶ of them) are written as
//! pixels into one `ImageData` over the plot area, not drawn as one canvas call each. Up and
//! down sweeps are overlaid in two colours; a colour band at the foot of the plot area shows
//! the motion type per column.

use plotters::prelude::*;
use wasm_bindgen::Clamped;
use web_sys::{HtmlCanvasElement, ImageData};

use crate::analysis::events::Event;
use crate::analysis::sweep::Direction;
use crate::protocol::Column;
use crate::ui::sweep::MotionClass;
pub use crate::ui::units::SweepAxes;

use super::{area, ctx2d, err, extent, frame, tick, Area, Chart, Metrics, REF};

/// Up-sweep samples.
pub const UP: [u8; 3] = [31, 78, 153];
/// Down-sweep samples.
pub const DOWN: [u8; 3] = [214, 60, 30];
/// The column set on the live panel.
pub const SELECTED: [u8; 3] = [0, 150, 80];
/// Shade of the coexistence ranges (up and down branches differ).
pub const COEXIST: [u8; 3] = [255, 196, 60];
/// Opacity of that shade over the plot area.
const COEXIST_ALPHA: f64 = 0.28;

/// What is marked on the diagram beside the samples.
#[derive(Debug, Clone, Copy, Default)]
pub struct Marks<'a> {
    /// Bifurcation events (labelled PD, NS, SN, GR, CH, CR).
    pub events: &'a [Event],
    /// Ranges where the up and down branches differ (shaded).
    pub coexistence: &'a [[f64; 2]],
}

/// Where a label of events lands on the canvas (canvas px), for the page's tap targets: one
/// label per group of events that would overlap ([`crate::ui::sweep::group_labels`]).
#[derive(Debug, Clone, PartialEq)]
pub struct LabelBox {
    /// Indices of the events it labels, in x order (the first gives its colour).
    pub events: Vec<usize>,
    /// Its text ("SN", "CH ×5").
    pub text: String,
    /// Left edge.
    pub x: f64,
    /// Top edge.
    pub y: f64,
    /// Width.
    pub w: f64,
    /// Height.
    pub h: f64,
}

/// Label boxes of the events in view, in one row under the top of the plot area: events
/// whose labels would overlap share one ("CH ×5"), and a box that would still touch the one
/// to its left moves right.
pub fn label_boxes(g: &Geom, m: &Metrics, events: &[Event]) -> Vec<LabelBox> {
    let (one, h, gap) = (m.px(24.0) as f64, m.px(16.0) as f64, m.px(2.0) as f64);
    let marks: Vec<(f64, crate::analysis::events::EventKind)> = events
        .iter()
        .map(|e| {
            let x = if e.value >= g.x.0 && e.value <= g.x.1 {
                g.to_px(e.value, g.y.1).0
            } else {
                f64::NAN
            };
            (x, e.kind)
        })
        .collect();
    let (lo, hi) = (g.left as f64, (g.left + g.width) as f64);
    let mut out: Vec<LabelBox> = Vec::new();
    for group in crate::ui::sweep::group_labels(&marks, one + gap) {
        let chars = group.text.chars().count() as f64;
        let w = one.max(m.px(7.0) as f64 * chars + m.px(8.0) as f64);
        let after = out.last().map_or(lo, |b| b.x + b.w + gap);
        let x = (group.x - w / 2.0).max(after).min(hi - w).max(lo);
        out.push(LabelBox {
            events: group.members,
            text: group.text,
            x,
            y: g.top as f64 + gap,
            w,
            h,
        });
    }
    out
}

/// Colour of a motion class in the band.
pub fn band_colour(c: MotionClass) -> [u8; 3] {
    match c {
        MotionClass::Period1 => [150, 205, 150],
        MotionClass::PeriodN => [110, 170, 230],
        MotionClass::QuasiPeriodic => [245, 200, 80],
        MotionClass::Chaotic => [160, 70, 170],
        MotionClass::Diverged => [70, 70, 70],
    }
}

/// What part of the data is shown.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// Parameter range on the x axis.
    pub x: (f64, f64),
    /// u range (None: fit to the data).
    pub y: Option<(f64, f64)>,
    /// Spacing of the sweep's grid (width of one column in the band).
    pub spacing: f64,
    /// The parameter value set on the live panel (a marker line).
    pub selected: Option<f64>,
}

/// Where the plot area landed on the canvas and what it maps (for clicks and drags).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geom {
    /// Left edge of the plot area, canvas pixels.
    pub left: i32,
    /// Top edge of the plot area, canvas pixels.
    pub top: i32,
    /// Plot area width, canvas pixels.
    pub width: i32,
    /// Plot area height, canvas pixels.
    pub height: i32,
    /// Data range on the x axis (the swept parameter), low to high.
    pub x: (f64, f64),
    /// Data range on the y axis, low to high.
    pub y: (f64, f64),
    /// Canvas pixels per CSS pixel.
    pub scale: f64,
}

impl Geom {
    /// The plot area of `chart`, showing the data ranges `x` × `y`.
    pub fn of(chart: &Chart, x: (f64, f64), y: (f64, f64), m: &Metrics) -> Geom {
        let (xr, yr) = chart.plotting_area().get_pixel_range();
        Geom {
            left: xr.start,
            top: yr.start,
            width: (xr.end - xr.start).max(1),
            height: (yr.end - yr.start).max(1),
            x,
            y,
            scale: m.scale,
        }
    }
    /// Record the plot area on `canvas` for tests and tools: `data-left`, `-top`, `-width`,
    /// `-height` in CSS px and the data range `data-x0`, `-x1`, `-y0`, `-y1`.
    pub fn write_attrs(&self, canvas: &web_sys::Element) {
        let s = self.scale;
        for (k, v) in [
            ("data-left", self.left as f64 / s),
            ("data-top", self.top as f64 / s),
            ("data-width", self.width as f64 / s),
            ("data-height", self.height as f64 / s),
            ("data-x0", self.x.0),
            ("data-x1", self.x.1),
            ("data-y0", self.y.0),
            ("data-y1", self.y.1),
        ] {
            let _ = canvas.set_attribute(k, &v.to_string());
        }
    }

    /// Canvas pixel of a data point.
    pub fn to_px(&self, x: f64, y: f64) -> (f64, f64) {
        (
            self.left as f64 + (x - self.x.0) / (self.x.1 - self.x.0) * self.width as f64,
            self.top as f64 + (self.y.1 - y) / (self.y.1 - self.y.0) * self.height as f64,
        )
    }
    /// Data point of a canvas pixel.
    pub fn from_px(&self, px: f64, py: f64) -> (f64, f64) {
        (
            self.x.0 + (px - self.left as f64) / self.width as f64 * (self.x.1 - self.x.0),
            self.y.1 - (py - self.top as f64) / self.height as f64 * (self.y.1 - self.y.0),
        )
    }
    /// Whether a canvas pixel lies inside the plot area (edges included).
    pub fn contains(&self, px: f64, py: f64) -> bool {
        px >= self.left as f64
            && px <= (self.left + self.width) as f64
            && py >= self.top as f64
            && py <= (self.top + self.height) as f64
    }
}

/// Fraction of the plot height taken by the motion band.
const BAND_FRACTION: f64 = 0.06;
/// The y label area of both sweep charts (CSS px): the same for both so their plot areas
/// line up, wide enough for labels such as "−0.015" beside the axis name.
pub const Y_AREA_CSS_PX: f64 = 96.0;

/// A chart under the sweep's x axis (the view's range in `axes`' x unit, under its name) over
/// the dimensionless `y`, drawn times `y_axis.0` under the name `y_axis.1`, with the y label
/// area [`Y_AREA_CSS_PX`] that keeps the stacked charts' plots in line.
fn sweep_frame<'a>(
    root: &'a Area,
    m: &Metrics,
    view: &View,
    axes: &SweepAxes,
    y: (f64, f64),
    y_axis: (f64, &str),
) -> Result<Chart<'a>, String> {
    let sx = axes.x_scale;
    frame(
        root,
        m,
        (view.x.0 * sx, view.x.1 * sx),
        (y.0 * y_axis.0, y.1 * y_axis.0),
        &axes.x_title,
        y_axis.1,
        &|v| tick(*v),
        Some(m.px(Y_AREA_CSS_PX)),
    )
}

/// u range of the finished, non-diverged columns.
pub fn u_extent(columns: &[&Column]) -> (f64, f64) {
    extent(
        columns
            .iter()
            .filter(|c| c.motion != crate::analysis::Motion::Diverged)
            .flat_map(|c| c.poincare_u.iter()),
        0.1,
    )
}

/// Draw the diagram; returns the plot area's geometry (in the columns' dimensionless values:
/// the axes are labelled through `axes`' factors, the data and the geometry stay as they are).
pub fn draw(
    canvas: &HtmlCanvasElement,
    columns: &[&Column],
    axes: &SweepAxes,
    view: &View,
    marks: &Marks,
) -> Result<(Geom, Vec<LabelBox>), String> {
    let (root, m) = area(&canvas.into())?;
    let (y0, y1) = view.y.unwrap_or_else(|| u_extent(columns));
    // Room above the data for the event labels.
    let y1 = if marks.events.is_empty() {
        y1
    } else {
        y1 + (y1 - y0) * 0.16
    };
    // Room for the band under the data, keeping the tick labels true.
    let y_lo = y0 - (y1 - y0) * BAND_FRACTION / (1.0 - BAND_FRACTION);
    let chart = sweep_frame(
        &root,
        &m,
        view,
        axes,
        (y_lo, y1),
        (axes.u_scale, &axes.u_title),
    )?;
    let geom = Geom::of(&chart, view.x, (y_lo, y1), &m);
    root.present().map_err(err)?;
    drop(chart);
    paint(canvas, &geom, &m, columns, view, marks.coexistence)?;
    let boxes = label_boxes(&geom, &m, marks.events);
    draw_events(canvas, &geom, &m, marks.events, &boxes)?;
    Ok((geom, boxes))
}

/// Event markers: a dashed line at each event's value in its sweep's colour, and its label.
fn draw_events(
    canvas: &HtmlCanvasElement,
    g: &Geom,
    m: &Metrics,
    events: &[Event],
    boxes: &[LabelBox],
) -> Result<(), String> {
    let ctx = ctx2d(canvas)?;
    let band_top = g.top as f64 + g.height as f64 * (1.0 - BAND_FRACTION);
    let dash = js_sys::Array::of2(&(m.px(4.0) as f64).into(), &(m.px(3.0) as f64).into());
    let colour_of = |e: &Event| {
        let rgb = if e.direction == Direction::Up {
            UP
        } else {
            DOWN
        };
        format!("rgb({},{},{})", rgb[0], rgb[1], rgb[2])
    };
    for b in boxes {
        let Some(first) = b.events.first().map(|&i| &events[i]) else {
            continue;
        };
        let colour = colour_of(first);
        ctx.save();
        let _ = ctx.set_line_dash(&dash);
        ctx.set_line_width(m.px(1.25) as f64);
        for e in b.events.iter().map(|&i| &events[i]) {
            let (x, _) = g.to_px(e.value, g.y.1);
            ctx.set_stroke_style_str(&colour_of(e));
            ctx.begin_path();
            ctx.move_to(x.round() + 0.5, b.y + b.h);
            ctx.line_to(x.round() + 0.5, band_top);
            ctx.stroke();
        }
        let _ = ctx.set_line_dash(&js_sys::Array::new());
        ctx.set_fill_style_str(&colour);
        ctx.fill_rect(b.x, b.y, b.w, b.h);
        ctx.set_fill_style_str("#fff");
        ctx.set_font(&format!("700 {}px {}", m.font(11.0), super::FONT));
        ctx.set_text_align("center");
        ctx.set_text_baseline("middle");
        let _ = ctx.fill_text(&b.text, b.x + b.w / 2.0, b.y + b.h / 2.0 + 0.5);
        ctx.restore();
    }
    Ok(())
}

/// One sample's `dot` × `dot` square at pixel (x, y) (its top left), clipped to the `limit`
/// (width, height) of the sample area, in `rgb`. The page's UI binary is optimised for size,
/// so the diagram's hot loop is written out here (clipped once, indexed directly) rather than
/// left to inlining.
#[inline(always)]
fn stamp(
    data: &mut [u8],
    stride: usize,
    (x, y): (i32, i32),
    dot: i32,
    limit: (i32, i32),
    rgb: [u8; 3],
) {
    let (x0, x1) = (x.max(0), (x + dot).min(limit.0));
    let (y0, y1) = (y.max(0), (y + dot).min(limit.1));
    for yy in y0..y1 {
        let row = yy as usize * stride;
        for xx in x0..x1 {
            let i = row + xx as usize * 4;
            data[i] = rgb[0];
            data[i + 1] = rgb[1];
            data[i + 2] = rgb[2];
            data[i + 3] = 255;
        }
    }
}

/// Write the samples, the band and the marker as pixels into the plot area.
fn paint(
    canvas: &HtmlCanvasElement,
    g: &Geom,
    m: &Metrics,
    columns: &[&Column],
    view: &View,
    coexistence: &[[f64; 2]],
) -> Result<(), String> {
    let ctx = ctx2d(canvas)?;
    let (w, h) = (g.width, g.height);
    let image = ctx
        .get_image_data(g.left as f64, g.top as f64, w as f64, h as f64)
        .map_err(|e| format!("getImageData failed: {e:?}"))?;
    let mut data = image.data().0;
    let band_h = ((h as f64) * BAND_FRACTION).round().max(2.0) as i32;
    let band_top = h - band_h;
    let sx = w as f64 / (g.x.1 - g.x.0);
    let sy = h as f64 / (g.y.1 - g.y.0);
    let visible = columns
        .iter()
        .filter(|c| c.value >= g.x.0 && c.value <= g.x.1)
        .count()
        .max(1);
    // Dots scale with the display (CSS px times devicePixelRatio) and with the room a column has.
    let dot = if (visible as f64) * 3.0 < w as f64 {
        m.px(2.5) as i32
    } else {
        m.px(1.5) as i32
    };
    let both = columns.iter().any(|c| c.direction == Direction::Up)
        && columns.iter().any(|c| c.direction == Direction::Down);
    // Both sweeps shown: the down dots are drawn first and larger, the up dots over them, so
    // where the branches coincide an up dot sits inside a down ring and both are seen.
    let ring = if both { m.px(1.0) as i32 } else { 0 };
    let half = (view.spacing * sx * 0.5).max(0.5);
    let stride = w as usize * 4;
    let blend = |data: &mut [u8], i: usize, rgb: [u8; 3], a: f64| {
        for k in 0..3 {
            data[i + k] = (data[i + k] as f64 * (1.0 - a) + rgb[k] as f64 * a).round() as u8;
        }
        data[i + 3] = 255;
    };
    for [lo, hi] in coexistence {
        let x0 = (((lo - view.spacing * 0.5) - g.x.0) * sx).floor().max(0.0) as i32;
        let x1 = ((((hi + view.spacing * 0.5) - g.x.0) * sx).ceil() as i32).min(w);
        for y in 0..band_top.max(0) {
            for x in x0..x1 {
                blend(
                    &mut data,
                    y as usize * stride + x as usize * 4,
                    COEXIST,
                    COEXIST_ALPHA,
                );
            }
        }
    }
    let down_first = columns
        .iter()
        .filter(|c| c.direction == Direction::Down)
        .chain(columns.iter().filter(|c| c.direction == Direction::Up));
    for c in down_first {
        if !(c.value >= g.x.0 - view.spacing && c.value <= g.x.1 + view.spacing) {
            continue;
        }
        let (rgb, dot) = if c.direction == Direction::Up {
            (UP, dot)
        } else {
            (DOWN, dot + 2 * ring)
        };
        let px = ((c.value - g.x.0) * sx).floor() as i32 - dot / 2;
        for &u in &c.poincare_u {
            if !u.is_finite() {
                continue;
            }
            let py = ((g.y.1 - u) * sy).floor();
            if !(py > -10.0 && py < h as f64 + 10.0) {
                continue;
            }
            let py = py as i32 - dot / 2;
            stamp(&mut data, stride, (px, py), dot, (w, band_top), rgb);
        }
    }
    // The band: one span per column, up sweep over down sweep when both are shown.
    let cell = m.px(5.0) as i32;
    for c in columns {
        let centre = (c.value - g.x.0) * sx;
        let (x0, x1) = (
            (centre - half).floor().max(0.0) as i32,
            ((centre + half).ceil() as i32).min(w),
        );
        let class = MotionClass::of(c.motion);
        let fill = band_colour(class);
        let ink = crate::ui::classroom::band_mark_colour(fill);
        let (r0, r1) = match (both, c.direction) {
            (false, _) => (band_top, h),
            (true, Direction::Up) => (band_top, band_top + band_h / 2),
            (true, Direction::Down) => (band_top + band_h / 2, h),
        };
        for y in r0.max(0)..r1.min(h) {
            for x in x0..x1 {
                let i = y as usize * stride + x as usize * 4;
                // Told apart by pattern as well as colour (colour-blind readers); a dark top edge.
                let rgb = if y == band_top {
                    [40, 40, 40]
                } else if crate::ui::classroom::band_mark(class, x, y, cell) {
                    ink
                } else {
                    fill
                };
                data[i] = rgb[0];
                data[i + 1] = rgb[1];
                data[i + 2] = rgb[2];
                data[i + 3] = 255;
            }
        }
    }
    if let Some(v) = view.selected {
        let x = ((v - g.x.0) * sx).round() as i32;
        let lw = m.px(1.5) as i32;
        for y in 0..h {
            for dx in 0..lw {
                let xx = x + dx - lw / 2;
                if xx >= 0 && xx < w && (y / m.px(3.0) as i32) % 2 == 0 {
                    let i = y as usize * stride + xx as usize * 4;
                    data[i..i + 3].copy_from_slice(&SELECTED);
                    data[i + 3] = 255;
                }
            }
        }
    }
    let image = ImageData::new_with_u8_clamped_array_and_sh(Clamped(&data[..]), w as u32, h as u32)
        .map_err(|e| format!("ImageData failed: {e:?}"))?;
    ctx.put_image_data(&image, g.left as f64, g.top as f64)
        .map_err(|e| format!("putImageData failed: {e:?}"))?;
    Ok(())
}

/// The largest Lyapunov exponent per column (per unit τ), with λ = 0 marked; same x axis as
/// the diagram.
pub fn draw_lle(
    canvas: &HtmlCanvasElement,
    columns: &[&Column],
    axes: &SweepAxes,
    view: &View,
) -> Result<Geom, String> {
    let (sx, sl) = (axes.x_scale, axes.lle_scale);
    let (root, m) = area(&canvas.into())?;
    let in_view: Vec<&&Column> = columns
        .iter()
        .filter(|c| c.value >= view.x.0 && c.value <= view.x.1 && c.lle.is_finite())
        .collect();
    let (mut y0, mut y1) = extent(in_view.iter().map(|c| &c.lle).chain([&0.0]), 0.02);
    if y1 <= 0.0 {
        y1 = 0.01;
    }
    if y0 >= 0.0 {
        y0 = -0.01;
    }
    let mut chart = sweep_frame(&root, &m, view, axes, (y0, y1), (sl, &axes.lle_title))?;
    chart
        .draw_series(LineSeries::new(
            [(view.x.0 * sx, 0.0), (view.x.1 * sx, 0.0)],
            REF.stroke_width(m.px(1.5)),
        ))
        .map_err(err)?;
    for (dir, rgb) in [(Direction::Up, UP), (Direction::Down, DOWN)] {
        let colour = RGBColor(rgb[0], rgb[1], rgb[2]);
        let mut pts: Vec<(f64, f64)> = in_view
            .iter()
            .filter(|c| c.direction == dir)
            .map(|c| (c.value * sx, c.lle * sl))
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        if pts.is_empty() {
            continue;
        }
        chart
            .draw_series(LineSeries::new(pts, colour.stroke_width(m.px(1.5))))
            .map_err(err)?;
    }
    if let Some(v) = view.selected {
        let c = RGBColor(SELECTED[0], SELECTED[1], SELECTED[2]);
        chart
            .draw_series(LineSeries::new(
                [(v * sx, y0 * sl), (v * sx, y1 * sl)],
                c.stroke_width(m.px(1.5)),
            ))
            .map_err(err)?;
    }
    let geom = Geom::of(&chart, view.x, (y0, y1), &m);
    root.present().map_err(err)?;
    Ok(geom)
}
