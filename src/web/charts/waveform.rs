//! Time waveform over the last mesh periods: u(τ) with the contact thresholds u = ±b, or in
//! physical units δ(t), or the dynamic mesh force F_d(t) with F_m and 0 marked — whatever
//! [`crate::ui::units::live_view`] gives it, with its labelled lines.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{area, empty, err, extent, frame, tick, Metrics};

/// Mesh periods of the waveform shown (the most recent ones).
pub const PERIODS_SHOWN: f64 = 10.0;

/// The waveform's axes: titles, one mesh period in x units, the smallest y span.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axes<'a> {
    /// x title.
    pub x: &'a str,
    /// y title.
    pub y: &'a str,
    /// One mesh period in x units.
    pub period: f64,
    /// The smallest y span drawn.
    pub min_span: f64,
    /// The key the y range is held under ("hold axes").
    pub hold_key: &'static str,
}

/// Draw `u` (any y quantity) against `tau` (any time axis) with the labelled lines `refs`.
pub fn draw(
    target: impl Into<super::Surface>,
    tau: &[f64],
    u: &[f64],
    refs: &[crate::ui::units::RefLine],
    axes: &Axes,
) -> Result<Metrics, String> {
    let surface = target.into();
    let (root, m) = area(&surface)?;
    let n = tau.len().min(u.len());
    if n < 2 {
        empty(&root, &m, "no waveform")?;
        return Ok(m);
    }
    let period = axes.period;
    let t_end = tau[n - 1];
    let t_start = (t_end - PERIODS_SHOWN * period).max(tau[0]);
    let first = tau.partition_point(|t| *t < t_start).min(n - 1);
    let (tau, u) = (&tau[first..n], &u[first..n]);
    let (mut lo, mut hi) = extent(u, axes.min_span);
    // Keep the thresholds in view when they are near the motion (and those that ask, always).
    for (r, keep) in refs.iter().map(|r| (r.value, r.keep_in_view)) {
        if keep || (r > lo - 0.5 * (hi - lo) && r < hi + 0.5 * (hi - lo)) {
            lo = lo.min(r - 0.05 * (hi - lo));
            hi = hi.max(r + 0.05 * (hi - lo));
        }
    }
    let (lo, hi) = super::held(axes.hold_key, (lo, hi));
    let y_fmt = |v: &f64| tick(*v);
    let mut chart = frame(
        &root,
        &m,
        (tau[0], tau[tau.len() - 1]),
        (lo, hi),
        axes.x,
        axes.y,
        &y_fmt,
        None,
    )?;
    let (plot_w, plot_h) = chart.plotting_area().dim_in_pixel();
    let (x0, x1) = (tau[0], tau[tau.len() - 1]);
    let ref_colour = m.ref_colour();
    let style = TextStyle::from((super::FONT, m.tick_font()).into_font()).color(&ref_colour);
    let mut labels = Vec::new();
    for (r, label) in refs.iter().map(|r| (r.value, r.label.as_str())) {
        if r > lo && r < hi {
            super::dashed(
                &surface,
                &chart,
                &[(x0, r), (x1, r)],
                (m.px(6.0), m.px(5.0)),
                m.ref_colour(),
                m.line(1.5),
            )?;
            // The label goes into a clear spot next to the line: left or right end, above or
            // below, whichever the signal does not cross; on a white patch in any case.
            let (tw, th) =
                super::text_size(&root, label, m.tick_font()).unwrap_or((m.px(40.0), m.px(15.0)));
            let pad = m.px(4.0) as f64;
            let dx = (tw as f64 + 2.0 * pad) * (x1 - x0) / plot_w.max(1) as f64;
            let dy = (th as f64 + 2.0 * pad) * (hi - lo) / plot_h.max(1) as f64;
            let gap = m.px(2.0) as f64 * (hi - lo) / plot_h.max(1) as f64;
            let spots = [(true, true), (true, false), (false, true), (false, false)];
            let clear = |(left, above): (bool, bool)| {
                let (a, b) = if left { (x0, x0 + dx) } else { (x1 - dx, x1) };
                let (c, d) = if above {
                    (r + gap, r + gap + dy)
                } else {
                    (r - gap - dy, r - gap)
                };
                d < hi
                    && c > lo
                    && !tau
                        .iter()
                        .zip(u)
                        .any(|(t, v)| *t >= a && *t <= b && *v >= c && *v <= d)
            };
            let (left, above) = spots
                .into_iter()
                .find(|s| clear(*s))
                .unwrap_or((true, true));
            let (a, b) = if left { (x0, x0 + dx) } else { (x1 - dx, x1) };
            let (c, d) = if above {
                (r + gap, r + gap + dy)
            } else {
                (r - gap - dy, r - gap)
            };
            labels.push((label.to_string(), (a, c), (b, d)));
        }
    }
    let step = super::stride(tau.len(), 2 * m.width as usize);
    chart
        .draw_series(LineSeries::new(
            tau.iter().zip(u).step_by(step).map(|(t, v)| (*t, *v)),
            m.line_colour().stroke_width(m.line(1.8)),
        ))
        .map_err(err)?;
    // Labels last: where the signal crosses every spot, the patch keeps the label legible.
    for (label, (a, c), (b, d)) in labels {
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(a, c), (b, d)],
                super::rgb(m.palette().background).mix(0.85).filled(),
            )))
            .map_err(err)?;
        chart
            .draw_series(std::iter::once(Text::new(
                label,
                (0.5 * (a + b), 0.5 * (c + d)),
                style.clone().pos(Pos::new(HPos::Center, VPos::Center)),
            )))
            .map_err(err)?;
    }
    root.present().map_err(err)?;
    Ok(m)
}
