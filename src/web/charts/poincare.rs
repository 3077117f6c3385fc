//! The Poincaré map alone: the section points (u, u′) at τ = kT, T = 2π/Ω. When the motion is
//! a confirmed periodic orbit its own n points are drawn prominently and the sampled points
//! (still spiralling in when |μ| is close to 1) faded, so what is drawn agrees with the label.

use plotters::prelude::*;

use super::{area, empty, err, extent, frame, tick, Metrics};

/// Opacity of the sampled approach when the orbit's own points are drawn over it (standard
/// view; each view's is its palette's `approach_alpha`).
pub const APPROACH_ALPHA: f64 = crate::ui::classroom::Palette::STANDARD.approach_alpha;

/// Draw the section points and, if `orbit` (u, u′) is not empty, the confirmed orbit's own
/// points over them. `min_span` keeps a period-1 point from being zoomed into noise (pass a
/// fraction of the phase portrait's range). `titles` (x, y) name the data's units.
pub fn draw(
    target: impl Into<super::Surface>,
    pu: &[f64],
    pdu: &[f64],
    orbit: (&[f64], &[f64]),
    min_span: (f64, f64),
    titles: (&str, &str),
) -> Result<Metrics, String> {
    let surface = target.into();
    let (root, m) = area(&surface)?;
    let n = pu.len().min(pdu.len());
    if n == 0 {
        empty(&root, &m, "no section points")?;
        return Ok(m);
    }
    let k = orbit.0.len().min(orbit.1.len());
    let x = super::held(
        "poincare.u",
        extent(pu[..n].iter().chain(&orbit.0[..k]), min_span.0),
    );
    let y = super::held(
        "poincare.du",
        extent(pdu[..n].iter().chain(&orbit.1[..k]), min_span.1),
    );
    let y_fmt = |v: &f64| tick(*v);
    let mut chart = frame(&root, &m, x, y, titles.0, titles.1, &y_fmt, None)?;
    let r = m.dot(if n > 400 { 2.5 } else { 4.0 });
    let approach = if k > 0 {
        m.point_colour().mix(m.palette().approach_alpha).filled()
    } else {
        m.point_colour().filled()
    };
    chart
        .draw_series(
            pu[..n]
                .iter()
                .zip(&pdu[..n])
                // Held axes may not contain every point: one outside is not drawn at the edge.
                .filter(|(a, b)| (x.0..=x.1).contains(*a) && (y.0..=y.1).contains(*b))
                .map(|(a, b)| Circle::new((*a, *b), r, approach)),
        )
        .map_err(err)?;
    orbit_points(&mut chart, &m, &orbit.0[..k], &orbit.1[..k])?;
    root.present().map_err(err)?;
    Ok(m)
}

/// The orbit's own section points: large filled dots with a dark ring.
pub fn orbit_points<DB: DrawingBackend>(
    chart: &mut ChartContext<
        '_,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    m: &Metrics,
    u: &[f64],
    du: &[f64],
) -> Result<(), String> {
    let r = m.px(6.5);
    chart
        .draw_series(
            u.iter()
                .zip(du)
                .map(|(a, b)| Circle::new((*a, *b), r, m.point_colour().filled())),
        )
        .map_err(err)?;
    chart
        .draw_series(
            u.iter()
                .zip(du)
                .map(|(a, b)| Circle::new((*a, *b), r, m.ink().stroke_width(m.px(1.5)))),
        )
        .map_err(err)?;
    Ok(())
}
