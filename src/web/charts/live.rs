//! The live panel's four charts of one [`LiveView`]: drawn on the page (export, and browsers
//! without `OffscreenCanvas`) or in the live-chart worker ([`crate::web::painter`]).

use super::spectrum::SpectrumOptions;
use super::{extent, phase, poincare, spectrum, waveform, Surface};
use crate::ui::export::Chart;
use crate::ui::units::LiveView;

/// The x and y titles live chart `chart` of `v` is drawn with (`None`: not a live chart).
pub fn titles(
    chart: Chart,
    v: &LiveView,
    spectrum_options: SpectrumOptions,
) -> Option<(&str, &str)> {
    match chart {
        Chart::Waveform => Some((&v.wave_x_title, &v.wave_y_title)),
        Chart::Phase => Some((&v.u_title, &v.du_title)),
        Chart::Poincare => Some((&v.section_u_title, &v.section_du_title)),
        Chart::Spectrum if spectrum_options.log => Some((&v.freq_title, &v.amp_log_title)),
        Chart::Spectrum => Some((&v.freq_title, &v.amp_title)),
        Chart::Bifurcation | Chart::Lle | Chart::Kv => None,
    }
}

/// Draw the live chart `chart` of `v` (a result in the page's units,
/// [`crate::ui::units::live_view`]) on `surface`; gives the x and y titles it was drawn with.
pub fn draw<'v>(
    chart: Chart,
    surface: &Surface,
    v: &'v LiveView,
    spectrum_options: SpectrumOptions,
) -> Result<(&'v str, &'v str), String> {
    match chart {
        Chart::Waveform => {
            let axes = waveform::Axes {
                x: &v.wave_x_title,
                y: &v.wave_y_title,
                period: v.period,
                min_span: v.wave_min_span,
                hold_key: v.wave.hold_key(),
            };
            waveform::draw(surface.clone(), &v.wave_t, &v.wave_y, &v.wave_refs, &axes)?;
        }
        Chart::Phase => {
            phase::draw(
                surface.clone(),
                &v.u,
                &v.du,
                &v.poincare_u,
                &v.poincare_du,
                (&v.orbit_u, &v.orbit_du),
                (&v.unstable_u, &v.unstable_du),
                v.backlash,
                (&v.u_title, &v.du_title),
                v.phase_min_span,
            )?;
        }
        Chart::Poincare => {
            let (u0, u1) = extent(&v.u, 0.0);
            let (v0, v1) = extent(&v.du, 0.0);
            poincare::draw(
                surface.clone(),
                &v.poincare_u,
                &v.poincare_du,
                (&v.orbit_u, &v.orbit_du),
                (0.05 * (u1 - u0), 0.05 * (v1 - v0)),
                (&v.section_u_title, &v.section_du_title),
            )?;
        }
        Chart::Spectrum => {
            let titles = spectrum::Titles {
                x: &v.freq_title,
                y: &v.amp_title,
                y_log: &v.amp_log_title,
            };
            spectrum::draw(
                surface.clone(),
                &v.freq,
                &v.amp,
                v.mesh_freq,
                spectrum_options,
                &titles,
            )?;
        }
        Chart::Bifurcation | Chart::Lle | Chart::Kv => {}
    }
    titles(chart, v, spectrum_options)
        .ok_or_else(|| format!("{} is not a live chart", chart.name()))
}
