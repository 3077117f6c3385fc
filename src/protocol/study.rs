//! The design study and Campbell diagram requests of the page's design-study panel, served
//! by the same library calls `hcrg design` and `hcrg campbell` make.

use serde::{Deserialize, Serialize};

use crate::analysis::campbell::{campbell, Campbell};
use crate::analysis::design::{
    design_study, refusal, study_values, Derived, DesignStudyInput, Refusal, StudyField,
};
use crate::analysis::engineering::IsoOptions;
use crate::analysis::Window;
use crate::gear::{GearPairGeometry, GeometryField};
use crate::model::limits::{CLI_DESIGN_POINTS, PAGE_DESIGN_POINTS};
use crate::model::{Controls, GearPairParams};

use super::{ErrorField, Response};

/// A design study as the page asks for it: one geometry input over a range at the live
/// operating point, with the pair's masses, bearings and load the worker holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyRequest {
    /// The geometry the other inputs stay at.
    pub geometry: GearPairGeometry,
    /// The derived inputs derived again at every value.
    pub derived: Derived,
    /// The varied input.
    pub field: GeometryField,
    /// First value, in the field's display unit.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values, ends included.
    pub points: usize,
    /// The live controls (Ω is set from the speed at every value).
    pub controls: Controls,
    /// n₁, pinion speed, rpm.
    pub pinion_rpm: f64,
    /// Integration window.
    pub window: Window,
    /// ISO 1328-1 flank tolerance class of the ISO 6336-1 K_v (the K_v chart's).
    pub iso_grade: u8,
}

impl StudyRequest {
    /// The library's input over the pair `params` (its power is the load held), or the range
    /// input at fault. The page's points limit is [`PAGE_DESIGN_POINTS`].
    pub fn input(&self, params: &GearPairParams) -> Result<DesignStudyInput, (StudyField, String)> {
        Ok(DesignStudyInput {
            geometry: self.geometry.clone(),
            derived: self.derived,
            field: self.field,
            values: study_values(self.from, self.to, self.points, PAGE_DESIGN_POINTS)?,
            params: params.clone(),
            controls: self.controls,
            pinion_rpm: self.pinion_rpm,
            torque_nm: None,
            window: self.window,
            iso: IsoOptions::at_grade(self.iso_grade),
        })
    }
}

/// Serve a [`StudyRequest`]: the study, or why it answers nothing (a range input, or the
/// speed, which the page's rpm box holds).
pub fn serve_study(params: &GearPairParams, id: u64, request: &StudyRequest) -> Response {
    let error = |field, message| Response::Error { id, field, message };
    let input = match request.input(params) {
        Ok(i) => i,
        Err((field, why)) => return error(Some(ErrorField::Study(field)), why),
    };
    let study = design_study(&input);
    match refusal(&study) {
        Some(Refusal::Speed(why)) => {
            error(Some(ErrorField::Control(crate::model::Control::Omega)), why)
        }
        Some(Refusal::Range(why)) => error(
            Some(ErrorField::Study(StudyField::From)),
            format!(
                "no value in [{}, {}] gives a pair to solve (first: {why})",
                request.from, request.to
            ),
        ),
        None => Response::DesignStudy { id, study },
    }
}

/// Serve a Campbell request over the pair `params`: `points` speeds from `rpm_from` to
/// `rpm_to` (checked as `hcrg campbell` checks them).
pub fn serve_campbell(
    params: &GearPairParams,
    id: u64,
    rpm_from: f64,
    rpm_to: f64,
    points: usize,
) -> Response {
    let ok = rpm_from.is_finite()
        && rpm_from > 0.0
        && rpm_to.is_finite()
        && rpm_to > rpm_from
        && CLI_DESIGN_POINTS.check_count(points).is_ok();
    if !ok {
        return Response::Error {
            id,
            field: None,
            message: format!(
                "Campbell diagram: need 0 < rpm from < rpm to and points in {CLI_DESIGN_POINTS}, got {rpm_from}, {rpm_to}, {points}"
            ),
        };
    }
    let campbell: Campbell = campbell(params, rpm_from, rpm_to, points);
    Response::Campbell { id, campbell }
}
