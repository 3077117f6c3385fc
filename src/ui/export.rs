//! What the page's export buttons download: the charts by name, the file names, and the CSV
//! text behind each chart (the CLI's files, plus one `# stiffness = …` header line).

use crate::analysis::Window;
use crate::export::{
    bifurcation_rows_in, columns, settings_header, summary_rows_in, units_line, CsvUnits,
};
use crate::model::units::{column_name, PhysicalScales, Quantity, Units};
use crate::protocol::{LiveResult, StiffnessSource};

use super::units::WaveQuantity;

use super::stiffness::with_header_line;

/// The charts with export buttons (`#export-{name}-{png|csv}`), in page order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Chart {
    /// u(τ) over the last periods.
    Waveform,
    /// The phase portrait (u, u′).
    Phase,
    /// The Poincaré map (u, u′) at τ = kT.
    Poincare,
    /// The amplitude spectrum of u.
    Spectrum,
    /// The bifurcation diagram of the sweep.
    Bifurcation,
    /// The largest Lyapunov exponent along the sweep.
    Lle,
    /// The dynamic factor K_v along an Ω sweep, with the ISO 6336-1 curve.
    Kv,
}

impl Chart {
    /// Every chart, in page order.
    pub const ALL: [Chart; 7] = [
        Chart::Waveform,
        Chart::Phase,
        Chart::Poincare,
        Chart::Spectrum,
        Chart::Bifurcation,
        Chart::Lle,
        Chart::Kv,
    ];

    /// The live panel's four charts, in drawing order.
    pub const LIVE: [Chart; 4] = [
        Chart::Waveform,
        Chart::Phase,
        Chart::Poincare,
        Chart::Spectrum,
    ];

    /// The canvas id (and the name in export file names and button ids).
    pub fn name(self) -> &'static str {
        match self {
            Chart::Waveform => "waveform",
            Chart::Phase => "phase",
            Chart::Poincare => "poincare",
            Chart::Spectrum => "spectrum",
            Chart::Bifurcation => "bifurcation",
            Chart::Lle => "lle",
            Chart::Kv => "sweep-kv",
        }
    }

    /// A chart of the sweep panel (its data is the sweep, not the live result).
    pub fn is_sweep(self) -> bool {
        matches!(self, Chart::Bifurcation | Chart::Lle | Chart::Kv)
    }
}

/// Export formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// The chart drawn again at print resolution.
    Png,
    /// The data behind the chart.
    Csv,
}

impl Format {
    /// Both formats, in button order.
    pub const ALL: [Format; 2] = [Format::Png, Format::Csv];

    /// File extension and button id suffix.
    pub fn name(self) -> &'static str {
        match self {
            Format::Png => "png",
            Format::Csv => "csv",
        }
    }
}

/// The CSV behind a live chart: the CLI's `simulate`, `poincare` or `spectrum` file, with the
/// stiffness line in its header. `None` for a sweep chart.
pub fn live_csv(
    chart: Chart,
    r: &LiveResult,
    window: &Window,
    stiffness: &StiffnessSource,
) -> Option<String> {
    let dimensionless = LiveUnits {
        units: Units::Dimensionless,
        scales: PhysicalScales::of(&crate::model::GearPairParams::paper()),
        wave: WaveQuantity::Deflection,
    };
    live_csv_in(chart, r, window, stiffness, &dimensionless)
}

/// How the page's live CSV files write their numbers (the units switch and the waveform's
/// quantity).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiveUnits {
    /// Dimensionless or physical.
    pub units: Units,
    /// The scales of the pair solved.
    pub scales: PhysicalScales,
    /// With [`WaveQuantity::Force`] the waveform's file gets the `F_d_N` column.
    pub wave: WaveQuantity,
}

/// [`live_csv`] in `u`'s units: in physical units the CLI's `# units = …` line and its
/// unit-named columns (`t_ms,delta_um,ddelta_mm_s`, `f_hz,mesh_multiple,amplitude_um`); the
/// waveform of the force view adds `F_d_N` (N in either units).
pub fn live_csv_in(
    chart: Chart,
    r: &LiveResult,
    window: &Window,
    stiffness: &StiffnessSource,
    u: &LiveUnits,
) -> Option<String> {
    let (units, sc) = (u.units, &u.scales);
    let to = |q: Quantity, v: &[f64]| -> Vec<f64> {
        v.iter().map(|x| sc.to_units(q, units, *x)).collect()
    };
    let (d, v) = (Quantity::Deflection, Quantity::Velocity);
    let name = |q: Quantity, dimensionless: &str, physical: &str| {
        column_name(Some(q), units, dimensionless, physical)
    };
    let head = |what: &str, extra: &[(&str, String)]| {
        settings_header(what, &r.controls, window, extra) + &units_line(units)
    };
    let text = match chart {
        Chart::Waveform | Chart::Phase => {
            let mut names = vec![
                name(Quantity::Time, "tau", "t"),
                name(d, "u", "delta"),
                name(v, "du", "ddelta"),
            ];
            let mut cols = vec![
                to(Quantity::Time, &r.waveform_tau),
                to(d, &r.waveform_u),
                to(v, &r.waveform_du),
            ];
            if chart == Chart::Waveform && u.wave == WaveQuantity::Force {
                names.push(FORCE_COLUMN.to_string());
                cols.push(r.waveform_force_n.clone());
            }
            let names: Vec<&str> = names.iter().map(String::as_str).collect();
            let cols: Vec<&[f64]> = cols.iter().map(Vec::as_slice).collect();
            head("simulate", &[]) + &columns(&names, &cols)
        }
        Chart::Poincare => {
            head("poincare", &[])
                + &columns(
                    &[&name(d, "u", "delta"), &name(v, "du", "ddelta")],
                    &[&to(d, &r.poincare_u), &to(v, &r.poincare_du)],
                )
        }
        Chart::Spectrum => {
            let mult: Vec<f64> = r
                .spectrum_freq
                .iter()
                .map(|w| w / r.controls.omega)
                .collect();
            head(
                "spectrum",
                &[("window", "Hann, amplitude-corrected".into())],
            ) + &columns(
                &[
                    &name(Quantity::Frequency, "omega_over_omega_n", "f"),
                    "mesh_multiple",
                    &name(d, "amplitude", "amplitude"),
                ],
                &[
                    &to(Quantity::Frequency, &r.spectrum_freq),
                    &mult,
                    &to(d, &r.spectrum_amp),
                ],
            )
        }
        Chart::Bifurcation | Chart::Lle | Chart::Kv => return None,
    };
    Some(with_header_line(&text, stiffness))
}

/// The column of the dynamic mesh force in a waveform file, N.
pub const FORCE_COLUMN: &str = "F_d_N";

/// The CSV behind a sweep chart in `units` (the CLI's `bifurcation --units` files: the
/// diagram's samples, or the summary for the exponent chart), with the stiffness line; the
/// K_v chart's file is [`kv_csv`].
pub fn sweep_csv(
    chart: Chart,
    run: &super::sweep::SweepRun,
    units: &CsvUnits,
    stiffness: &StiffnessSource,
) -> Result<String, String> {
    let head = run.header() + &units_line(units.units);
    let text = match chart {
        Chart::Bifurcation => {
            head + &run.event_lines() + &bifurcation_rows_in(&run.points(), run.spec.param, units)
        }
        Chart::Lle => {
            head + &summary_rows_in(&run.points(), &run.base, run.spec.param, Some(units))
        }
        other => {
            return Err(format!(
                "{} is not the diagram or the LLE chart",
                other.name()
            ))
        }
    };
    Ok(with_header_line(&text, stiffness))
}

/// The K_v chart's CSV: the sweep's settings, the grade, in rpm the units line, then
/// [`super::kv::csv_rows`].
pub fn kv_csv(
    run: &super::sweep::SweepRun,
    axis: super::kv::KvAxis,
    params: &crate::model::GearPairParams,
    pair: &crate::gear::geometry::PairGeometry,
    grade: u8,
    stiffness: &StiffnessSource,
) -> String {
    let cols: Vec<&crate::protocol::Column> = run.columns().collect();
    let text = run.header()
        + &format!("# iso_grade = {grade}\n")
        + &units_line(super::kv::csv_units(axis))
        + &super::kv::csv_rows(&cols, axis, params, pair, grade);
    with_header_line(&text, stiffness)
}
