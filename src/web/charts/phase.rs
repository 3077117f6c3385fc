//! Phase portrait (u, u′) with the Poincaré points (τ = kT) marked on it; for a confirmed
//! periodic orbit its own n section points prominently and the sampled approach faded.

use plotters::prelude::*;

use super::{area, empty, err, extent, frame, tick, Metrics};

/// Draw the trajectory (u, du) and the section points (pu, pdu), and the confirmed orbit's
/// own section points `orbit` if any; `backlash` marks u = ±b. `titles` (x, y) and
/// `min_span` (x, y) are in the units of the data (`ui::units::live_view`).
#[allow(clippy::too_many_arguments)]
pub fn draw(
    target: impl Into<super::Surface>,
    u: &[f64],
    du: &[f64],
    pu: &[f64],
    pdu: &[f64],
    orbit: (&[f64], &[f64]),
    unstable: (&[f64], &[f64]),
    backlash: f64,
    titles: (&str, &str),
    min_span: (f64, f64),
) -> Result<Metrics, String> {
    let ku = unstable.0.len().min(unstable.1.len());
    let k = orbit.0.len().min(orbit.1.len());
    let surface = target.into();
    let (root, m) = area(&surface)?;
    let (fade, line_fade) = if k > 0 {
        (m.palette().approach_alpha, m.palette().line_fade)
    } else {
        (1.0, 1.0)
    };
    let n = u.len().min(du.len());
    if n < 2 {
        empty(&root, &m, "no trajectory")?;
        return Ok(m);
    }
    let x = super::held(
        "phase.u",
        extent(u[..n].iter().chain(pu).chain(&unstable.0[..ku]), min_span.0),
    );
    let y = super::held(
        "phase.du",
        extent(
            du[..n].iter().chain(pdu).chain(&unstable.1[..ku]),
            min_span.1,
        ),
    );
    let y_fmt = |v: &f64| tick(*v);
    let mut chart = frame(&root, &m, x, y, titles.0, titles.1, &y_fmt, None)?;
    for r in [backlash, -backlash] {
        if r > x.0 && r < x.1 {
            super::dashed(
                &surface,
                &chart,
                &[(r, y.0), (r, y.1)],
                (m.px(6.0), m.px(5.0)),
                m.ref_colour(),
                m.line(1.5),
            )?;
        }
    }
    let step = super::stride(n, 3 * m.width as usize);
    chart
        .draw_series(LineSeries::new(
            u[..n]
                .iter()
                .zip(&du[..n])
                .step_by(step)
                .map(|(a, b)| (*a, *b)),
            m.line_colour()
                .mix(m.palette().line_alpha * line_fade)
                .stroke_width(m.line(1.5)),
        ))
        .map_err(err)?;
    let r = m.dot(4.5);
    chart
        .draw_series(
            pu.iter()
                .zip(pdu)
                .map(|(a, b)| Circle::new((*a, *b), r, m.point_colour().mix(fade).filled())),
        )
        .map_err(err)?;
    super::poincare::orbit_points(&mut chart, &m, &orbit.0[..k], &orbit.1[..k])?;
    if ku >= 2 {
        // The unstable orbit of a computed branch: no run reaches it, so it is drawn dashed.
        let pts: Vec<(f64, f64)> = unstable.0[..ku]
            .iter()
            .zip(&unstable.1[..ku])
            .map(|(a, b)| (*a, *b))
            .collect();
        super::dashed(
            &surface,
            &chart,
            &pts,
            (m.px(6.0), m.px(4.0)),
            super::branch::branch_colour(2),
            m.line(2.0),
        )?;
    }
    root.present().map_err(err)?;
    Ok(m)
}
