//! `hcrg design`: one geometry input varied at an operating point
//! (`hcrg::analysis::design`), as CSV and SVG.

use std::path::PathBuf;

use clap::Args;

use hcrg::analysis::design::{
    csv_rows, design_study, refusal, study_values, variable_field, Derived, DesignStudyInput,
    Refusal, VARIABLE_FIELDS,
};
use hcrg::model::limits::CLI_DESIGN_POINTS;

use crate::args::ModelArgs;
use crate::cli::{fail, Result, UserError};
use crate::commands::{output, write_file};
use crate::convert::finite;
use crate::plot;

#[derive(Args, Clone)]
pub struct DesignArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// The geometry input to vary: teeth1, teeth2, module-mm, pressure-angle-deg, addendum,
    /// shift1, shift2 or face-width-mm (in the unit its flag takes).
    #[arg(long)]
    pub vary: String,
    /// First value.
    #[arg(long, allow_negative_numbers = true)]
    pub from: f64,
    /// Last value (≥ --from).
    #[arg(long, allow_negative_numbers = true)]
    pub to: f64,
    /// Number of values, ends included.
    #[arg(long)]
    pub points: usize,
    /// CSV: value,contact_ratio,k_mean_n_per_m,k_ripple_pct,motion,dynamic_factor,dte_pp_um,
    /// dte_rms_um,separations_per_period,iso_kv, after `# invalid <value> = <reason>` lines
    /// (stdout if omitted).
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// SVG: K_v (model and ISO 6336-1) and ε against the varied input.
    #[arg(long)]
    pub svg: Option<PathBuf>,
}

/// The study's inputs from the flags, checked.
pub fn input(a: &DesignArgs) -> Result<DesignStudyInput> {
    let Some(field) = variable_field(&a.vary) else {
        let keys: Vec<&str> = VARIABLE_FIELDS.iter().map(|f| f.key()).collect();
        return fail(format!(
            "--vary: `{}` is not a geometry field the study varies; one of {}",
            a.vary,
            keys.join(", ")
        ));
    };
    let values = study_values(a.from, a.to, a.points, CLI_DESIGN_POINTS)
        .map_err(|(field, why)| UserError(format!("--{}: {why}", field.flag())))?;
    let m = &a.model;
    let Some(rpm) = m.rpm else {
        return fail("--rpm: the study needs the pinion speed in rpm");
    };
    let g = &m.geometry;
    let geometry = g.geometry()?;
    let derived = Derived {
        hub_bore: g.hub_bore_mm.is_none() && g.hub_bore1_mm.is_none() && g.hub_bore2_mm.is_none(),
        center_distance: g.center_distance_mm.is_none(),
    };
    let input = DesignStudyInput {
        geometry,
        derived,
        field,
        values,
        params: m.pair()?,
        controls: m.controls.controls()?,
        pinion_rpm: crate::convert::positive("rpm", rpm)?,
        torque_nm: m.torque_nm.map(|t| finite("torque-nm", t)).transpose()?,
        window: m.window.window()?,
        iso: m.iso.options()?,
    };
    Ok(input)
}

pub fn run(a: &DesignArgs) -> Result<()> {
    let input = input(a)?;
    let study = design_study(&input);
    match refusal(&study) {
        Some(Refusal::Speed(why)) => return fail(format!("--rpm: {why}")),
        Some(Refusal::Range(why)) => {
            return fail(format!(
                "--from/--to: no value of --{} in [{}, {}] gives a pair to solve (first: {why})",
                a.vary, a.from, a.to
            ))
        }
        None => {}
    }
    let flag = format!("--{}", a.vary);
    let header = hcrg::export::design_header(&a.vary, a.from, a.to, a.points, input.pinion_rpm);
    output(&a.csv, &(header + &csv_rows(&study)))?;
    if let Some(svg) = &a.svg {
        write_file(svg, &plot::design_svg(&study, &flag))?;
    }
    Ok(())
}
