//! FFT amplitude spectrum of u against ω/ω_n (as the paper's Fig. 18), optionally on a log
//! scale and with the mesh-frequency multiples k Ω marked.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{area, empty, err, frame, tick, Metrics};

/// Options of the spectrum chart.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SpectrumOptions {
    /// Amplitude on a log scale ([`LOG_DECADES`] below the highest peak) instead of linear.
    pub log: bool,
    /// Mark the mesh frequency and its multiples.
    pub mesh_marks: bool,
}

/// Decades shown below the highest peak on the log scale.
pub const LOG_DECADES: f64 = 5.0;

fn superscript(k: i32) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut s = String::new();
    if k < 0 {
        s.push('⁻');
    }
    for ch in k.unsigned_abs().to_string().chars() {
        s.push(DIGITS[ch.to_digit(10).unwrap_or(0) as usize]);
    }
    s
}

/// The spectrum's axis titles: x, y on a linear scale, y on the log scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Titles<'a> {
    /// Frequency.
    pub x: &'a str,
    /// Amplitude, linear.
    pub y: &'a str,
    /// Amplitude, log scale.
    pub y_log: &'a str,
}

/// Draw the single-sided amplitude `amp` at frequencies `freq` (ω/ω_n or Hz); `omega` is the
/// mesh frequency in the same units (the marks k Ω).
pub fn draw(
    target: impl Into<super::Surface>,
    freq: &[f64],
    amp: &[f64],
    omega: f64,
    options: SpectrumOptions,
    titles: &Titles,
) -> Result<Metrics, String> {
    let surface = target.into();
    let (root, m) = area(&surface)?;
    let n = freq.len().min(amp.len());
    if n < 2 {
        empty(&root, &m, "no spectrum")?;
        return Ok(m);
    }
    // The DC bin is the mean deflection, not a vibration: leave it out.
    let (freq, amp) = (&freq[1..n], &amp[1..n]);
    let peak = amp
        .iter()
        .copied()
        .filter(|a| a.is_finite())
        .fold(0.0, f64::max)
        .max(1e-12);
    let x = (0.0, freq[freq.len() - 1]);
    let floor = peak * 10f64.powf(-LOG_DECADES);
    let value = |a: f64| {
        if options.log {
            a.max(floor).log10()
        } else {
            a
        }
    };
    let y = if options.log {
        super::held("spectrum.log", (floor.log10(), peak.log10() + 0.4))
    } else {
        // Head-room above the peak for the kΩ labels, so they never sit on a spike.
        super::held("spectrum.amp", (0.0, peak * 1.2))
    };
    let y_fmt = |v: &f64| {
        if options.log {
            let k = v.round();
            if (v - k).abs() < 1e-6 {
                format!("10{}", superscript(k as i32))
            } else {
                String::new()
            }
        } else {
            tick(*v)
        }
    };
    let mut chart = frame(
        &root,
        &m,
        x,
        y,
        titles.x,
        if options.log { titles.y_log } else { titles.y },
        &y_fmt,
        None,
    )?;
    if options.mesh_marks && omega > 0.0 {
        let ref_colour = m.ref_colour();
        let label_style = TextStyle::from((super::FONT, m.tick_font()).into_font())
            .color(&ref_colour)
            .pos(Pos::new(HPos::Center, VPos::Top));
        let mut k = 1;
        while k as f64 * omega <= x.1 && k <= 12 {
            let f = k as f64 * omega;
            super::dashed(
                &surface,
                &chart,
                &[(f, y.0), (f, y.1)],
                (m.px(5.0), m.px(5.0)),
                m.ref_colour(),
                m.line(1.2),
            )?;
            let label = if k == 1 {
                "Ω".to_string()
            } else {
                format!("{k}Ω")
            };
            chart
                .draw_series(std::iter::once(Text::new(
                    label,
                    (f, y.1),
                    label_style.clone(),
                )))
                .map_err(err)?;
            k += 1;
        }
    }
    chart
        .draw_series(LineSeries::new(
            freq.iter().zip(amp).map(|(f, a)| (*f, value(*a))),
            m.line_colour().stroke_width(m.line(1.8)),
        ))
        .map_err(err)?;
    root.present().map_err(err)?;
    Ok(m)
}
