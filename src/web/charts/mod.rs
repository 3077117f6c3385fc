//! The page's charts, drawn with plotters on a 2D canvas context ([`backend`]).
//!
//! Each chart is a function of plain slices, so the browser tests can draw synthetic data.
//! A chart draws on a [`Surface`]: a page canvas, sized to its CSS box times the device pixel
//! ratio (sharp on a projector), or an `OffscreenCanvas` in the live-chart worker, sized as
//! the page measured it ([`live`]); fonts and line widths scale with it.

pub mod backend;
pub mod basins;
pub mod bifurcation;
pub mod branch;
pub mod kv;
pub mod live;
pub mod map;
pub mod map_curves;
pub mod phase;
pub mod poincare;
pub mod spectrum;
pub mod study;
pub mod tvms;
pub mod waveform;

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use wasm_bindgen::JsCast as _;
use web_sys::HtmlCanvasElement;

use backend::Canvas2d;

use crate::ui::classroom::Palette;

/// An sRGB triple of a [`Palette`] as a plotters colour.
pub const fn rgb(c: [u8; 3]) -> RGBColor {
    RGBColor(c[0], c[1], c[2])
}

/// Ink for text and axes (standard view; the live charts read [`Metrics::palette`]).
pub const INK: RGBColor = rgb(Palette::STANDARD.ink);
/// Grid lines.
pub const GRID: RGBColor = rgb(Palette::STANDARD.grid);
/// Minor grid lines.
pub const GRID_LIGHT: RGBColor = rgb(Palette::STANDARD.grid_light);
/// Trajectory line.
pub const LINE: RGBColor = rgb(Palette::STANDARD.line);
/// Poincaré points.
pub const POINT: RGBColor = rgb(Palette::STANDARD.point);
/// Reference lines (±b, mesh multiples).
pub const REF: RGBColor = rgb(Palette::STANDARD.reference);
/// Font family of all chart text.
pub const FONT: &str = "system-ui, 'Segoe UI', 'DejaVu Sans', sans-serif";

/// How the live charts draw, as multiples of the standard view's sizes and a palette: the one
/// place line widths, dot radii, chart text sizes and colours are chosen (projector mode
/// makes them larger and bolder for the back of a lecture hall).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Style {
    /// Line widths.
    pub line: f64,
    /// Dot radii.
    pub dot: f64,
    /// Tick and axis text.
    pub text: f64,
    /// Smallest tick text, CSS px (the axis names are 12 % larger).
    pub text_min: f64,
    /// Colours.
    pub palette: Palette,
}

impl Style {
    /// The standard view.
    pub const STANDARD: Style = Style {
        line: 1.0,
        dot: 1.0,
        text: 1.0,
        text_min: 0.0,
        palette: Palette::STANDARD,
    };
    /// Projector mode: lines ≥ 3 px, dots ≥ 6 px radius, tick text ≥ 18 px (read from the back
    /// of a room at 1280×720, and in a chart's cell at 125 % zoom), the high-contrast palette.
    pub const PROJECTOR: Style = Style {
        line: 2.0,
        dot: 1.6,
        text: 1.2,
        text_min: 18.0,
        palette: Palette::PROJECTOR,
    };

    /// The style of a view.
    pub fn of(view: crate::ui::url_state::View) -> Style {
        match view {
            crate::ui::url_state::View::Standard => Style::STANDARD,
            crate::ui::url_state::View::Projector => Style::PROJECTOR,
        }
    }
}

thread_local! {
    static STYLE: std::cell::Cell<Style> = const { std::cell::Cell::new(Style::STANDARD) };
}

/// Set the style every chart drawn from now on reads (through [`Metrics`]).
pub fn set_style(s: Style) {
    STYLE.with(|c| c.set(s));
}

thread_local! {
    /// Held axis ranges by chart axis while "Hold axes" is on (`None`: off).
    static HELD: std::cell::RefCell<Option<std::collections::BTreeMap<&'static str, (f64, f64)>>> =
        const { std::cell::RefCell::new(None) };
}

/// "Hold axes" on or off: while on, each live chart axis keeps the range it had
/// when first drawn, so a jump is seen as a jump and not rescaled away; off forgets them.
pub fn set_hold(on: bool) {
    HELD.with(|h| *h.borrow_mut() = on.then(std::collections::BTreeMap::new));
}

/// The range to draw axis `key` over: `computed`, or while holding the range held for it.
pub fn held(key: &'static str, computed: (f64, f64)) -> (f64, f64) {
    HELD.with(|h| match h.borrow_mut().as_mut() {
        Some(map) => *map.entry(key).or_insert(computed),
        None => computed,
    })
}

/// The size of `text` in the charts' font at `size` canvas px (the canvas's own
/// `measureText`, cached: [`backend::measure`]).
pub fn text_size(root: &Area, text: &str, size: f64) -> Option<(u32, u32)> {
    root.estimate_text_size(text, &TextStyle::from((FONT, size).into_font()))
        .ok()
}

/// Sizes of one drawing, in canvas pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Metrics {
    /// Canvas width, canvas pixels.
    pub width: u32,
    /// Canvas height, canvas pixels.
    pub height: u32,
    /// Device pixels per CSS pixel.
    pub scale: f64,
    /// Line, dot and text scale of the view.
    pub style: Style,
}

impl Metrics {
    /// A line `css_px` wide in the standard view, scaled by the view's style.
    pub fn line(&self, css_px: f64) -> u32 {
        self.px(css_px * self.style.line)
    }
    /// A dot of radius `css_px` in the standard view, scaled by the view's style.
    pub fn dot(&self, css_px: f64) -> u32 {
        self.px(css_px * self.style.dot)
    }
    /// `css_px` CSS pixels in canvas pixels, rounded, at least 1.
    pub fn px(&self, css_px: f64) -> u32 {
        (css_px * self.scale).round().max(1.0) as u32
    }
    /// A font size of `css_px` CSS pixels in canvas pixels.
    pub fn font(&self, css_px: f64) -> f64 {
        css_px * self.scale
    }
    /// Tick labels, axis names.
    pub fn tick_font(&self) -> f64 {
        let base = if self.width as f64 / self.scale > 420.0 {
            15.0
        } else {
            13.0
        };
        self.font((base * self.style.text).max(self.style.text_min))
    }
    /// The view's colours.
    pub fn palette(&self) -> &Palette {
        &self.style.palette
    }
    /// Trajectory line colour.
    pub fn line_colour(&self) -> RGBColor {
        rgb(self.style.palette.line)
    }
    /// Section point colour.
    pub fn point_colour(&self) -> RGBColor {
        rgb(self.style.palette.point)
    }
    /// Reference line colour.
    pub fn ref_colour(&self) -> RGBColor {
        rgb(self.style.palette.reference)
    }
    /// Axis and text colour.
    pub fn ink(&self) -> RGBColor {
        rgb(self.style.palette.ink)
    }
    /// Axis descriptions: 12 % larger than the tick labels.
    pub fn desc_font(&self) -> f64 {
        self.tick_font() * 1.12
    }
}

/// A canvas's backing-store size: canvas pixels, and device pixels per CSS pixel.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PixelSize {
    /// Width, canvas pixels.
    pub width: u32,
    /// Height, canvas pixels.
    pub height: u32,
    /// Canvas pixels per CSS pixel.
    pub scale: f64,
}

impl PixelSize {
    /// The metrics of a drawing of this size in the current [`Style`].
    fn metrics(self) -> Metrics {
        Metrics {
            width: self.width,
            height: self.height,
            scale: self.scale,
            style: STYLE.with(|c| c.get()),
        }
    }
}

/// The page's device pixels per CSS pixel (at most 3).
fn device_pixel_ratio() -> f64 {
    web_sys::window()
        .map(|w| w.device_pixel_ratio())
        .filter(|r| r.is_finite() && *r > 0.0)
        .unwrap_or(1.0)
        .min(3.0)
}

/// The backing-store size a page canvas is drawn at: its CSS box × devicePixelRatio, or
/// `None` while it has no box (hidden, or an off-screen export canvas).
pub fn screen_size(canvas: &HtmlCanvasElement) -> Option<PixelSize> {
    let scale = device_pixel_ratio();
    let (cw, ch) = css_size(canvas);
    (cw > 0 && ch > 0).then(|| PixelSize {
        width: (cw as f64 * scale).round() as u32,
        height: (ch as f64 * scale).round() as u32,
        scale,
    })
}

/// Size the canvas's backing store to its CSS box × devicePixelRatio (only when it
/// changed: setting the size clears the canvas, which is redrawn anyway).
pub fn fit(canvas: &HtmlCanvasElement) -> Metrics {
    if let Some(size) = screen_size(canvas) {
        if canvas.width() != size.width {
            canvas.set_width(size.width);
        }
        if canvas.height() != size.height {
            canvas.set_height(size.height);
        }
        size.metrics()
    } else {
        // Off-screen (print export): the backing store is sized already; `data-scale` says
        // how many pixels make one CSS pixel, so fonts and lines scale with it.
        let scale = canvas
            .get_attribute("data-scale")
            .and_then(|s| s.parse::<f64>().ok())
            .filter(|s| s.is_finite() && *s > 0.0)
            .unwrap_or(1.0);
        Metrics {
            width: canvas.width(),
            height: canvas.height(),
            scale,
            style: STYLE.with(|c| c.get()),
        }
    }
}

thread_local! {
    /// CSS box sizes of the watched canvases by id, as their ResizeObserver last reported.
    static SIZES: std::cell::RefCell<std::collections::BTreeMap<String, (i32, i32)>> =
        const { std::cell::RefCell::new(std::collections::BTreeMap::new()) };
}

/// A canvas's CSS box: the size its ResizeObserver reported ([`watch_sizes`]), else measured.
/// Reading `clientWidth` after a DOM write forces a synchronous layout of the whole page (at
/// 4× CPU throttle ~20 ms per live update), so watched canvases never do.
fn css_size(canvas: &HtmlCanvasElement) -> (i32, i32) {
    let id = canvas.id();
    if !id.is_empty() {
        // A hidden canvas (0 × 0) is measured: it is about to be shown.
        if let Some(size) = SIZES.with(|s| s.borrow().get(&id).copied()) {
            if size.0 > 0 && size.1 > 0 {
                return size;
            }
        }
    }
    (canvas.client_width(), canvas.client_height())
}

/// Watch the CSS boxes of the canvases `ids` with one ResizeObserver (its callback runs after
/// layout, so reading the sizes there costs no extra layout); `on_change` runs when one changed.
pub fn watch_sizes(ids: &[&str], on_change: impl Fn() + 'static) {
    use wasm_bindgen::JsCast;
    let cb = wasm_bindgen::closure::Closure::<dyn FnMut(js_sys::Array)>::new(
        move |entries: js_sys::Array| {
            let mut changed = false;
            for e in entries.iter() {
                let Ok(e) = e.dyn_into::<web_sys::ResizeObserverEntry>() else {
                    continue;
                };
                let t = e.target();
                let size = (t.client_width(), t.client_height());
                let old = SIZES.with(|s| s.borrow_mut().insert(t.id(), size));
                // The first report of each canvas is its size at start: drawn already.
                changed |= old.is_some_and(|o| o != size);
            }
            if changed {
                on_change();
            }
        },
    );
    let Ok(observer) = web_sys::ResizeObserver::new(cb.as_ref().unchecked_ref()) else {
        return;
    };
    cb.forget();
    for id in ids {
        if let Some(e) = super::dom::by_id(id) {
            observer.observe(&e);
        }
    }
}

/// What a chart draws on.
#[derive(Debug, Clone)]
pub enum Surface {
    /// A canvas on the page, sized to its CSS box at each draw ([`fit`]).
    Page(HtmlCanvasElement),
    /// An `OffscreenCanvas` in the live-chart worker, drawn at the size the page measured.
    Offscreen(web_sys::OffscreenCanvas, PixelSize),
}

impl From<&HtmlCanvasElement> for Surface {
    fn from(canvas: &HtmlCanvasElement) -> Self {
        Surface::Page(canvas.clone())
    }
}

impl Surface {
    /// Size the backing store for this draw and give the drawing's metrics.
    fn fit(&self) -> Metrics {
        match self {
            Surface::Page(canvas) => fit(canvas),
            Surface::Offscreen(canvas, size) => {
                if canvas.width() != size.width {
                    canvas.set_width(size.width);
                }
                if canvas.height() != size.height {
                    canvas.set_height(size.height);
                }
                size.metrics()
            }
        }
    }

    /// The 2D context plotters draws on. An `OffscreenCanvasRenderingContext2D` has the same
    /// drawing methods as a page canvas's, and wasm-bindgen calls them by name.
    pub fn ctx2d(&self) -> Result<web_sys::CanvasRenderingContext2d, String> {
        let context = match self {
            Surface::Page(canvas) => canvas.get_context("2d"),
            Surface::Offscreen(canvas, _) => canvas.get_context("2d"),
        };
        context
            .ok()
            .flatten()
            .map(|c| c.unchecked_into())
            .ok_or_else(|| "canvas has no 2d context".to_string())
    }
}

/// A drawing area over a whole canvas.
pub type Area = DrawingArea<Canvas2d, Shift>;

/// A background-filled drawing area over the whole surface.
pub fn area(surface: &Surface) -> Result<(Area, Metrics), String> {
    let m = surface.fit();
    let root = Canvas2d::new(surface.ctx2d()?, (m.width, m.height)).into_drawing_area();
    root.fill(&rgb(m.style.palette.background)).map_err(err)?;
    Ok((root, m))
}

/// A page canvas's 2D context (the one plotters draws on).
pub fn ctx2d(canvas: &HtmlCanvasElement) -> Result<web_sys::CanvasRenderingContext2d, String> {
    Surface::from(canvas).ctx2d()
}

/// A dashed polyline through `points` (data coordinates of `chart`) as one stroke with the
/// canvas's own line dash (`dash`: on and off, canvas pixels), in `colour`, `width` canvas
/// pixels wide. Plotters' `DashedLineSeries` strokes every dash as a path of its own, about
/// fifty strokes per chart-wide line, and on a slow laptop those strokes were a large part
/// of a live chart's raster time (BENCHMARKS.md "Slow laptop").
pub fn dashed(
    surface: &Surface,
    chart: &Chart,
    points: &[(f64, f64)],
    dash: (u32, u32),
    colour: RGBColor,
    width: u32,
) -> Result<(), String> {
    let ctx = surface.ctx2d()?;
    ctx.save();
    let pattern = js_sys::Array::of2(&f64::from(dash.0).into(), &f64::from(dash.1).into());
    let _ = ctx.set_line_dash(&pattern);
    ctx.set_line_width(f64::from(width));
    ctx.set_stroke_style_str(&format!("rgb({},{},{})", colour.0, colour.1, colour.2));
    ctx.begin_path();
    for (i, p) in points.iter().enumerate() {
        let (x, y) = chart.backend_coord(p);
        let (x, y) = (f64::from(x), f64::from(y));
        if i == 0 {
            ctx.move_to(x, y);
        } else {
            ctx.line_to(x, y);
        }
    }
    ctx.stroke();
    ctx.restore();
    Ok(())
}

/// A plotters error as the one-line message the page shows.
pub fn err<E: std::fmt::Debug>(e: E) -> String {
    format!("drawing failed: {e:?}")
}

/// Range of finite values, padded by 6 % and at least `min_span` wide.
pub fn extent<'a>(data: impl IntoIterator<Item = &'a f64>, min_span: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &v in data {
        if v.is_finite() {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if lo > hi {
        return (-1.0, 1.0);
    }
    let min_span = min_span.max(1e-9);
    if hi - lo < min_span {
        let mid = 0.5 * (hi + lo);
        lo = mid - 0.5 * min_span;
        hi = mid + 0.5 * min_span;
    }
    let pad = 0.06 * (hi - lo);
    (lo - pad, hi + pad)
}

/// Tick label: few digits, a real minus sign ([`crate::ui::controls::tick_label`]).
pub fn tick(v: f64) -> String {
    crate::ui::controls::tick_label(v)
}

/// Labels of an axis over `range` with `n` labels requested: the distance between the ticks
/// plotters draws there, so a tick a rounding residue away from 0 is labelled 0
/// ([`crate::ui::controls::snap_tick`]).
fn tick_step(range: (f64, f64), n: usize) -> f64 {
    use plotters::coord::ranged1d::Ranged;
    if !(range.0.is_finite() && range.1.is_finite() && range.1 > range.0) {
        return 0.0;
    }
    let coord: RangedCoordf64 = (range.0..range.1).into();
    let points = coord.key_points(n);
    match points.as_slice() {
        [a, b, ..] => (b - a).abs(),
        _ => (range.1 - range.0) / n.max(1) as f64,
    }
}

/// Labels requested on the x and y axes.
const X_LABELS: usize = 6;
/// x labels with the projector's larger tick text.
const X_LABELS_LARGE: usize = 4;
const Y_LABELS: usize = 5;

pub use crate::ui::controls::u_label;

/// A message centred on an empty chart.
pub fn empty(root: &Area, m: &Metrics, message: &str) -> Result<(), String> {
    let colour = m.ref_colour();
    let style = TextStyle::from((FONT, m.desc_font()).into_font())
        .color(&colour)
        .pos(plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Center,
            plotters::style::text_anchor::VPos::Center,
        ));
    root.draw(&Text::new(
        message.to_string(),
        (m.width as i32 / 2, m.height as i32 / 2),
        style,
    ))
    .map_err(err)?;
    root.present().map_err(err)
}

/// The chart context `frame` returns.
pub type Chart<'a> = ChartContext<'a, Canvas2d, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Cartesian chart with labelled axes and a light grid, over `x` × `y`. The y label area is
/// `y_area` canvas pixels wide (charts stacked on one x axis keep the same plot left edge),
/// or with `None` as wide as the tick labels need.
#[allow(clippy::too_many_arguments)]
pub fn frame<'a>(
    root: &'a Area,
    m: &Metrics,
    x: (f64, f64),
    y: (f64, f64),
    x_desc: &str,
    y_desc: &str,
    y_fmt: &dyn Fn(&f64) -> String,
    y_area: Option<u32>,
) -> Result<Chart<'a>, String> {
    let y_area = y_area.unwrap_or_else(|| {
        let y_step = tick_step(y, Y_LABELS);
        let snapped = |v: &f64| y_fmt(&crate::ui::controls::snap_tick(*v, y_step));
        y_label_area(root, m, y, &snapped)
    });
    let tick = m.tick_font();
    // Room under the plot for the tick labels and the axis name at their sizes.
    let x_area = m
        .px(50.0)
        .max((tick + m.desc_font()).ceil() as u32 + m.px(12.0));
    let (top, right, left, bottom) = (m.px(12.0), m.px(18.0), m.px(6.0), m.px(4.0));
    // Axis names too long for the plot's sides are shortened, never clipped.
    let fit = |name: &str, len: u32| {
        let all = crate::ui::classroom::label_candidates(name);
        all.iter()
            .find(|s| text_size(root, s, m.desc_font()).is_none_or(|(w, _)| w <= len))
            .or(all.last())
            .cloned()
            .unwrap_or_default()
    };
    // The area's own size (a chart stacked in part of a canvas has less than the canvas).
    let (area_w, area_h) = root.dim_in_pixel();
    let plot_h = area_h.saturating_sub(top + bottom + x_area);
    let plot_w = area_w.saturating_sub(left + right + y_area);
    let (x_desc, y_desc) = (fit(x_desc, plot_w), fit(y_desc, plot_h));
    let mut chart = ChartBuilder::on(root)
        .margin_top(top)
        .margin_right(right)
        .margin_left(left)
        .margin_bottom(bottom)
        .x_label_area_size(x_area)
        .y_label_area_size(y_area)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(err)?;
    // Larger tick text (projector mode) gets fewer x labels, so they never run together.
    let x_labels = if m.style.text > 1.0 {
        X_LABELS_LARGE
    } else {
        X_LABELS
    };
    let (x_step, y_step) = (tick_step(x, x_labels), tick_step(y, Y_LABELS));
    let x_fmt = |v: &f64| self::tick(crate::ui::controls::snap_tick(*v, x_step));
    let y_fmt = |v: &f64| y_fmt(&crate::ui::controls::snap_tick(*v, y_step));
    chart
        .configure_mesh()
        .x_labels(x_labels)
        .y_labels(Y_LABELS)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style((FONT, tick).into_font().color(&m.ink()))
        .axis_desc_style((FONT, m.desc_font()).into_font().color(&m.ink()))
        .x_desc(x_desc)
        .y_desc(y_desc)
        .bold_line_style(rgb(m.palette().grid).stroke_width(m.px(1.0)))
        .light_line_style(rgb(m.palette().grid_light).stroke_width(m.px(1.0)))
        .axis_style(m.ink().stroke_width(m.line(1.0)))
        .draw()
        .map_err(err)?;
    Ok(chart)
}

/// Width of the y label area: the widest tick label of the 5 plotters will draw, plus the
/// rotated axis name and gaps, so long labels such as "−0.015" never run into the name.
fn y_label_area(root: &Area, m: &Metrics, y: (f64, f64), y_fmt: &dyn Fn(&f64) -> String) -> u32 {
    use plotters::coord::ranged1d::Ranged;
    let base = m.px(70.0);
    if !(y.0.is_finite() && y.1.is_finite() && y.1 > y.0) {
        return base;
    }
    let range: RangedCoordf64 = (y.0..y.1).into();
    let widest = range
        .key_points(Y_LABELS)
        .iter()
        .filter_map(|v| text_size(root, &y_fmt(v), m.tick_font()))
        .map(|(w, _)| w)
        .max()
        .unwrap_or(0);
    let desc = m.desc_font().ceil() as u32;
    base.max(widest + desc + m.px(24.0))
}

/// Every `k`-th index so that at most `max` points are drawn (the canvas cannot show more
/// than a few per pixel anyway).
pub fn stride(len: usize, max: usize) -> usize {
    len.div_ceil(max.max(1)).max(1)
}
