//! The mesh stiffness over one mesh period: the computed total (potential-energy method),
//! its Fourier reconstruction (what the solver uses) and the pairs in contact (shaded).

use plotters::prelude::*;
use web_sys::HtmlCanvasElement;

use super::{area, empty, err, extent, frame, tick, Metrics, LINE, POINT};

/// Shading of the angles where the most pairs are in contact.
const PAIRS_SHADE: RGBColor = RGBColor(226, 236, 250);

/// Draw k(θ₁) in 10⁸ N/m against the pinion angle θ₁ in degrees. `pairs` may be empty
/// (Table 2 has no contact pattern).
pub fn draw(
    canvas: &HtmlCanvasElement,
    angle_deg: &[f64],
    total_n_per_m: &[f64],
    fourier_n_per_m: &[f64],
    pairs: &[f64],
) -> Result<Metrics, String> {
    let (root, m) = area(&canvas.into())?;
    let n = angle_deg.len().min(total_n_per_m.len());
    let finite = |v: &f64| v.is_finite();
    if n < 2 || !angle_deg[..n].iter().all(finite) || angle_deg[n - 1] <= angle_deg[0] {
        empty(&root, &m, "no stiffness curve")?;
        return Ok(m);
    }
    let x = &angle_deg[..n];
    let k: Vec<f64> = total_n_per_m[..n].iter().map(|v| v * 1e-8).collect();
    let f: Vec<f64> = fourier_n_per_m.iter().take(n).map(|v| v * 1e-8).collect();
    let (lo, hi) = extent(k.iter().chain(f.iter()), 0.2);
    let y_fmt = |v: &f64| tick(*v);
    let mut chart = frame(
        &root,
        &m,
        (x[0], x[n - 1]),
        (lo, hi),
        "pinion angle θ₁ (°)",
        "mesh stiffness (10⁸ N/m)",
        &y_fmt,
        None,
    )?;
    // Pairs in contact: shade the spans where the most pairs carry the load.
    if pairs.len() >= n {
        let most = pairs[..n].iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let mut i = 0;
        while i < n {
            if pairs[i] == most && most.is_finite() {
                let start = i;
                while i < n && pairs[i] == most {
                    i += 1;
                }
                let end = i.min(n - 1);
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(x[start], lo), (x[end], hi)],
                        PAIRS_SHADE.filled(),
                    )))
                    .map_err(err)?;
            } else {
                i += 1;
            }
        }
    }
    let step = super::stride(n, 4 * m.width as usize);
    chart
        .draw_series(LineSeries::new(
            x.iter().zip(&k).step_by(step).map(|(a, v)| (*a, *v)),
            LINE.stroke_width(m.px(2.0)),
        ))
        .map_err(err)?;
    if f.len() == n && f.iter().zip(&k).any(|(a, b)| a != b) {
        chart
            .draw_series(DashedLineSeries::new(
                x.iter().zip(&f).step_by(step).map(|(a, v)| (*a, *v)),
                m.px(6.0),
                m.px(4.0),
                POINT.stroke_width(m.px(1.6)),
            ))
            .map_err(err)?;
    }
    root.present().map_err(err)?;
    Ok(m)
}
