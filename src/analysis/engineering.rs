//! Design quantities of a steady state in engineering units: dynamic factor, dynamic mesh
//! force, dynamic transmission error, rattle counts, bearing forces, for a quick design check.
//!
//! A [`DesignAccumulator`] observes the sampled window one integration step at a time (no
//! second integration) and [`DesignAccumulator::finish`] reduces it to a [`DesignSummary`].
//!
//! - Dynamic mesh force `F_d(t) = k_m(t) f(δ) + c_m δ̇` (N): the stiffness and damping terms
//!   of the mesh in Eq. 8 made dimensional, `F_d = m_e ω_n² b_c (k_33(τ) f̄_m(u) + 2ζ_33 u')`
//!   (`m_e ω_n² = k_0`, so this is `k_0 b_c` times the dimensionless form, and `F̄_m` times
//!   the same scale is F_m).
//! - `dynamic_factor = max F_d / F_m` over the sampled window, F_m the static (mean) mesh
//!   force at this speed ([`crate::model::Scales::mean_mesh_force_n`], the read-out's "mean
//!   mesh force"); `mesh_force_min_ratio = min F_d / F_m`; `mesh_force_rms_ratio =
//!   rms(F_d) / F_m` (root mean square of F_d itself, not about its mean).
//! - Dynamic transmission error δ = u b_c in µm: peak-to-peak `dte_pp_um` and rms about its
//!   mean `dte_rms_um`.
//! - Rattle: `separations_per_period`, the mean number of times per mesh period δ falls to b
//!   or below (the teeth part: `u > b` before, `u ≤ b` after); `back_flank_contacts_per_period`,
//!   the same for δ falling below −b. The window is closed cyclically (last sample to first),
//!   so a periodic orbit over whole periods is counted exactly.
//!   The contact regime is the read-out's [`super::live::Summary::impact`] and F_m its
//!   `mean_mesh_force_n` (one home each: the design fields sit beside them, flattened).
//! - Bearing forces: the peak of `|k_bi f̄_bi(ȳ_i)| b_c` (N), the bearing's elastic force of
//!   Eq. 8 through the model's own dead zone, so zero while inside its clearance. (Eq. 8's
//!   viscous bearing term acts inside the clearance too; it is not a contact force and is
//!   left out, as the definition requires zero there.)

use serde::{Deserialize, Serialize};

use crate::gear::{iso6336, PairGeometry};
use crate::model::clearance::dead_zone;
use crate::model::units::PhysicalScales;
use crate::model::{GearPairParams, GearSystem, State};

use super::steady::{SampleObserver, DIVERGENCE_BOUND};

/// What the sampled window was, for the design quantities.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WindowState {
    /// Every sample finite and within [`DIVERGENCE_BOUND`]: the quantities describe it.
    Settled,
    /// A sample left the bound (or was not finite): the quantities describe the samples
    /// before it, and the run is not a steady state.
    Diverged,
    /// No sample was observed: every quantity is 0.
    Empty,
}

/// The design quantities of one sampled window. Every number is finite.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignSummary {
    /// Settled, diverged (quantities up to the divergence) or empty (`window_state` on the
    /// wire: the design fields sit at the top level of the read-out's summary).
    #[serde(rename = "window_state")]
    pub state: WindowState,
    /// K_v = max F_d / F_m.
    pub dynamic_factor: f64,
    /// min F_d / F_m (≤ 0 where the teeth separate or the damping pulls).
    pub mesh_force_min_ratio: f64,
    /// rms(F_d) / F_m.
    pub mesh_force_rms_ratio: f64,
    /// min F_d, N.
    pub f_d_min_n: f64,
    /// max F_d, N.
    pub f_d_max_n: f64,
    /// Mean F_d over the window, N (equals F_m in a periodic steady state: the u row of
    /// Eq. 8 averaged over a period).
    pub f_d_mean_n: f64,
    /// Peak-to-peak of δ = u b_c, µm.
    pub dte_pp_um: f64,
    /// rms of δ about its mean, µm.
    pub dte_rms_um: f64,
    /// Mean δ, µm.
    pub dte_mean_um: f64,
    /// Mean number per mesh period of δ falling to b or below (the teeth part).
    pub separations_per_period: f64,
    /// Mean number per mesh period of δ falling below −b (back-flank contact).
    pub back_flank_contacts_per_period: f64,
    /// Peak radial force of the pinion bearing, N (0 while inside its clearance).
    pub bearing1_force_max_n: f64,
    /// Peak radial force of the gear bearing, N (0 while inside its clearance).
    pub bearing2_force_max_n: f64,
    /// Integration steps observed.
    #[serde(rename = "window_samples")]
    pub samples: usize,
    /// Mesh periods observed (`samples / N`).
    #[serde(rename = "window_periods")]
    pub periods: f64,
}

impl DesignSummary {
    /// The summary of an empty window: every quantity 0.
    pub const EMPTY: Self = Self {
        state: WindowState::Empty,
        dynamic_factor: 0.0,
        mesh_force_min_ratio: 0.0,
        mesh_force_rms_ratio: 0.0,
        f_d_min_n: 0.0,
        f_d_max_n: 0.0,
        f_d_mean_n: 0.0,
        dte_pp_um: 0.0,
        dte_rms_um: 0.0,
        dte_mean_um: 0.0,
        separations_per_period: 0.0,
        back_flank_contacts_per_period: 0.0,
        bearing1_force_max_n: 0.0,
        bearing2_force_max_n: 0.0,
        samples: 0,
        periods: 0.0,
    };
}

impl Default for DesignSummary {
    fn default() -> Self {
        Self::EMPTY
    }
}

/// A separation (u leaves contact: `> b` to `≤ b`) and a back-flank contact (`≥ −b` to
/// `< −b`) between two consecutive values of u, as 0/1 counts.
#[inline(always)]
fn crossings(backlash: f64, before: f64, after: f64) -> (usize, usize) {
    (
        usize::from(before > backlash && after <= backlash),
        usize::from(before >= -backlash && after < -backlash),
    )
}

/// Observes the sampled window one RK4 step at a time and reduces it to a [`DesignSummary`].
///
/// Built once per parameter set (it tabulates k_m/k_0 at the end of every grid step, the
/// same values as the integrator's table); [`Self::sample`] allocates nothing.
#[derive(Debug, Clone)]
pub struct DesignAccumulator {
    /// `m_e ω_n² b_c`, N per unit of the dimensionless force.
    force_scale_n: f64,
    /// k_33 mean (= k_0/(m_e ω_n²)).
    k33: f64,
    /// 2 ζ_33.
    two_zeta33: f64,
    /// k_m/k_0 at τ = (k + 1) h, the time of the state after step k.
    stiffness_after_step: Vec<f64>,
    backlash: f64,
    bearing_clearance: [f64; 2],
    /// `k_bi b_c`, N per unit of ȳ outside the clearance.
    bearing_scale_n: [f64; 2],
    mean_mesh_force_n: f64,
    /// b_c, m.
    nominal_dimension_m: f64,
    steps_per_period: usize,
    // running reductions (dimensionless)
    samples: usize,
    diverged: bool,
    f_min: f64,
    f_max: f64,
    f_sum: f64,
    f_sum_sq: f64,
    u_ref: f64,
    u_min: f64,
    u_max: f64,
    du_sum: f64,
    du_sum_sq: f64,
    first_u: f64,
    last_u: f64,
    separations: usize,
    back_flank: usize,
    /// [min, max] of ȳ_1 and ȳ_2 (the dead zone is monotone: its peak |f̄_b| is at one end).
    bearing_range: [[f64; 2]; 2],
}

impl DesignAccumulator {
    /// An empty accumulator for `sys` (the system being integrated, controls applied) and
    /// the physical pair it was derived from (only its bearing stiffnesses k_b1, k_b2 are
    /// read; every control-dependent value comes from `sys`).
    pub fn new(sys: &GearSystem, params: &GearPairParams) -> Self {
        Self::with_bearing_stiffness(sys, params.bearing_stiffness_n_per_m)
    }

    /// [`Self::new`] from the bearing stiffnesses k_b1, k_b2 (N/m) alone.
    fn with_bearing_stiffness(sys: &GearSystem, bearing_stiffness_n_per_m: [f64; 2]) -> Self {
        let c = &sys.constants;
        let n = sys.steps_per_period();
        // The integrator's table holds k_m/k_0 at τ = i T/(2N); the state after step k sits
        // at half-step i = 2(k + 1): the table's own values.
        let stiffness_after_step = (1..=n).map(|k| sys.stiffness_at_half_step(2 * k)).collect();
        let s = &c.scales;
        let wn = s.natural_frequency_rad_s;
        let bc = s.nominal_dimension_m;
        Self {
            force_scale_n: s.equivalent_mass_kg * wn * wn * bc,
            k33: c.k33_mean,
            two_zeta33: 2.0 * c.zeta33,
            stiffness_after_step,
            backlash: c.backlash,
            bearing_clearance: c.bearing_clearance,
            bearing_scale_n: [
                bearing_stiffness_n_per_m[0] * bc,
                bearing_stiffness_n_per_m[1] * bc,
            ],
            mean_mesh_force_n: s.mean_mesh_force_n,
            nominal_dimension_m: bc,
            steps_per_period: n,
            samples: 0,
            diverged: false,
            f_min: f64::INFINITY,
            f_max: f64::NEG_INFINITY,
            f_sum: 0.0,
            f_sum_sq: 0.0,
            u_ref: 0.0,
            u_min: f64::INFINITY,
            u_max: f64::NEG_INFINITY,
            du_sum: 0.0,
            du_sum_sq: 0.0,
            first_u: 0.0,
            last_u: 0.0,
            separations: 0,
            back_flank: 0,
            bearing_range: [[f64::INFINITY, f64::NEG_INFINITY]; 2],
        }
    }

    /// Dimensionless dynamic mesh force `k_33 (k_m/k_0) f̄_m(u) + 2ζ_33 u'` of state `x` after
    /// step `step_in_period` (times `m_e ω_n² b_c` it is F_d in N).
    #[inline(always)]
    fn mesh_force(&self, step_in_period: usize, x: &State) -> f64 {
        // a step index past the period (not produced by `rk4::period`) wraps round
        let s = match self.stiffness_after_step.get(step_in_period) {
            Some(&s) => s,
            None => self.stiffness_after_step[step_in_period % self.steps_per_period],
        };
        self.k33 * s * dead_zone(x[2], self.backlash) + self.two_zeta33 * x[5]
    }

    /// Dynamic mesh force F_d in N of state `x` after grid step `step_in_period`.
    pub fn mesh_force_n(&self, step_in_period: usize, x: &State) -> f64 {
        self.mesh_force(step_in_period, x) * self.force_scale_n
    }

    /// Observe the state `x` just after RK4 step `step_in_period` of its mesh period
    /// (τ = (k + 1) h within the period, as `rk4::period` hands it to its closure).
    /// After a sample that left [`DIVERGENCE_BOUND`] (or was not finite) further samples
    /// are ignored and the summary says [`WindowState::Diverged`].
    #[inline(always)]
    pub fn sample(&mut self, step_in_period: usize, x: &State) {
        if self.diverged {
            return;
        }
        // `|v| < bound` is false for NaN and ±∞ too
        if !x.iter().all(|v| v.abs() < DIVERGENCE_BOUND) {
            self.diverged = true;
            return;
        }
        let f = self.mesh_force(step_in_period, x);
        let u = x[2];
        if self.samples == 0 {
            // shift the moments of u by the first sample so the variance keeps its digits
            self.u_ref = u;
            self.first_u = u;
        } else {
            self.count_crossings(self.last_u, u);
        }
        self.samples += 1;
        self.last_u = u;
        self.f_min = self.f_min.min(f);
        self.f_max = self.f_max.max(f);
        self.f_sum += f;
        self.f_sum_sq += f * f;
        self.u_min = self.u_min.min(u);
        self.u_max = self.u_max.max(u);
        let d = u - self.u_ref;
        self.du_sum += d;
        self.du_sum_sq += d * d;
        for (range, &y) in self.bearing_range.iter_mut().zip(&x[..2]) {
            range[0] = range[0].min(y);
            range[1] = range[1].max(y);
        }
    }

    #[inline(always)]
    fn count_crossings(&mut self, before: f64, after: f64) {
        let (sep, back) = crossings(self.backlash, before, after);
        self.separations += sep;
        self.back_flank += back;
    }

    /// Peak `|f̄_bi(ȳ_i)|` over the window: f̄_b is non-decreasing, so it is reached at the
    /// smallest or the largest ȳ_i.
    fn bearing_peak(&self, i: usize) -> f64 {
        let [lo, hi] = self.bearing_range[i];
        let c = self.bearing_clearance[i];
        dead_zone(hi, c).max(-dead_zone(lo, c)).max(0.0)
    }

    /// The design quantities of the window observed so far.
    pub fn finish(&self) -> DesignSummary {
        let fm = self.mean_mesh_force_n;
        let state = if self.diverged {
            WindowState::Diverged
        } else if self.samples == 0 {
            WindowState::Empty
        } else {
            WindowState::Settled
        };
        if self.samples == 0 {
            return DesignSummary {
                state,
                ..DesignSummary::EMPTY
            };
        }
        let n = self.samples as f64;
        let scale = self.force_scale_n;
        let um = self.nominal_dimension_m * 1e6;
        let mean_d = self.du_sum / n;
        let var_u = (self.du_sum_sq / n - mean_d * mean_d).max(0.0);
        // close the window cyclically: last sample back to the first
        let (sep, back) = if self.samples > 1 {
            crossings(self.backlash, self.last_u, self.first_u)
        } else {
            (0, 0)
        };
        let periods = n / self.steps_per_period as f64;
        let f_rms = (self.f_sum_sq / n).sqrt() * scale;
        DesignSummary {
            state,
            dynamic_factor: self.f_max * scale / fm,
            mesh_force_min_ratio: self.f_min * scale / fm,
            mesh_force_rms_ratio: f_rms / fm,
            f_d_min_n: self.f_min * scale,
            f_d_max_n: self.f_max * scale,
            f_d_mean_n: self.f_sum / n * scale,
            dte_pp_um: (self.u_max - self.u_min) * um,
            dte_rms_um: var_u.sqrt() * um,
            dte_mean_um: (self.u_ref + mean_d) * um,
            separations_per_period: (self.separations + sep) as f64 / periods,
            back_flank_contacts_per_period: (self.back_flank + back) as f64 / periods,
            bearing1_force_max_n: self.bearing_peak(0) * self.bearing_scale_n[0],
            bearing2_force_max_n: self.bearing_peak(1) * self.bearing_scale_n[1],
            samples: self.samples,
            periods,
        }
    }
}

/// The step index k of the state at grid point `i` of its period (the state after step k sits
/// at τ ≡ (k + 1) h): how a [`SampleObserver`]'s grid point maps onto [`DesignAccumulator::sample`].
#[inline(always)]
fn step_of_grid_point(i: usize, n: usize) -> usize {
    if i == 0 {
        n - 1
    } else {
        i - 1
    }
}

/// As a [`SampleObserver`] of [`super::steady::run_observed`]: the window is the N·P states
/// after each step (the same samples as the run's `u` series); the window's start (grid point 0
/// before anything was observed, the previous period's end) is not counted again.
impl SampleObserver for DesignAccumulator {
    #[inline(always)]
    fn sample(&mut self, step_in_period: usize, x: &State) {
        if step_in_period == 0 && self.samples == 0 && !self.diverged {
            return;
        }
        let k = step_of_grid_point(step_in_period, self.steps_per_period);
        DesignAccumulator::sample(self, k, x);
    }
}

/// As a [`SampleObserver`]: the same window as [`DesignAccumulator`]'s.
impl SampleObserver for MeshForcePeaks {
    #[inline(always)]
    fn sample(&mut self, step_in_period: usize, x: &State) {
        if step_in_period == 0 && !self.started {
            self.started = true;
            return;
        }
        self.started = true;
        let k = step_of_grid_point(step_in_period, self.force.steps_per_period);
        MeshForcePeaks::sample(self, k, x);
    }
}

/// The light observer for sweeps and maps that need only the dynamic factor: the extremes
/// of F_d, with the same force as [`DesignAccumulator`] (about half its cost per step).
#[derive(Debug, Clone)]
pub struct MeshForcePeaks {
    force: DesignAccumulator,
    f_min: f64,
    f_max: f64,
    samples: usize,
    /// A [`SampleObserver`] call was seen (the first, the window's start, is skipped).
    started: bool,
}

/// K_v and the minimum force ratio of a window, from [`MeshForcePeaks`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ForcePeaks {
    /// K_v = max F_d / F_m (0 for an empty window).
    pub dynamic_factor: f64,
    /// min F_d / F_m (0 for an empty window).
    pub mesh_force_min_ratio: f64,
    /// Settled, diverged (a non-finite force was seen) or empty.
    pub state: WindowState,
}

impl MeshForcePeaks {
    /// An empty observer (the same construction as [`DesignAccumulator::new`]).
    pub fn new(sys: &GearSystem, params: &GearPairParams) -> Self {
        Self::from_force(DesignAccumulator::new(sys, params))
    }

    /// [`Self::new`] for a system alone: the mesh force needs nothing of the physical pair
    /// (only the full accumulator's bearing forces read its k_b).
    pub fn of_system(sys: &GearSystem) -> Self {
        Self::from_force(DesignAccumulator::with_bearing_stiffness(sys, [0.0; 2]))
    }

    fn from_force(force: DesignAccumulator) -> Self {
        Self {
            force,
            f_min: f64::INFINITY,
            f_max: f64::NEG_INFINITY,
            samples: 0,
            started: false,
        }
    }

    /// Observations counted (finite forces).
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Observe the state after step `step_in_period` (as [`DesignAccumulator::sample`]).
    /// A non-finite or huge force is not counted, so [`Self::finish`] sees fewer samples than
    /// expected and says diverged.
    #[inline(always)]
    pub fn sample(&mut self, step_in_period: usize, x: &State) {
        let f = self.force.mesh_force(step_in_period, x);
        // min/max skip a NaN; the count below does not include it
        self.f_min = self.f_min.min(f);
        self.f_max = self.f_max.max(f);
        self.samples += usize::from(f.abs() < DIVERGENCE_BOUND);
    }

    /// K_v and the minimum force ratio over `samples_expected` observed steps; diverged when
    /// any force was not finite or beyond [`DIVERGENCE_BOUND`].
    pub fn finish(&self, samples_expected: usize) -> ForcePeaks {
        let fm = self.force.mean_mesh_force_n;
        let scale = self.force.force_scale_n;
        if samples_expected == 0 || self.samples == 0 {
            let state = if samples_expected == 0 {
                WindowState::Empty
            } else {
                WindowState::Diverged
            };
            return ForcePeaks {
                dynamic_factor: 0.0,
                mesh_force_min_ratio: 0.0,
                state,
            };
        }
        ForcePeaks {
            dynamic_factor: self.f_max * scale / fm,
            mesh_force_min_ratio: self.f_min * scale / fm,
            state: if self.samples == samples_expected {
                WindowState::Settled
            } else {
                WindowState::Diverged
            },
        }
    }
}

/// Where Method B's c_γα and c' come from.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum IsoStiffnessSource {
    /// The model's mean mesh stiffness: `c_γα = k_0 / b`, `c' = c_γα / (0.75 ε_α + 0.25)`.
    /// The standard's resonance is then the model's (N = Ω), so the two K_v curves describe
    /// the same resonance; the default.
    #[default]
    Model,
    /// ISO 6336-1 clause 9.3's c' and c_γα of the pair's geometry
    /// ([`iso6336::iso_stiffness_at_load`], with its low-load reduction); N differs from Ω
    /// by the ratio of the two stiffnesses' square roots.
    Clause93,
}

impl IsoStiffnessSource {
    /// Words for a read-out.
    pub fn label(self) -> &'static str {
        match self {
            IsoStiffnessSource::Model => "model k_0/b",
            IsoStiffnessSource::Clause93 => "ISO 6336-1 9.3",
        }
    }
}

/// ISO 6336-1 Method B choices that the model does not hold: accuracy, material,
/// running-in, tip relief, application factor, and whose stiffness.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct IsoOptions {
    /// f_pb, f_f from a class (default [`iso6336::DEFAULT_GRADE`]) or given.
    pub deviations: iso6336::Deviations,
    /// y_p, y_f (default none: conservative).
    pub running_in: iso6336::RunningIn,
    /// σ_Hlim, N/mm² (default [`iso6336::DEFAULT_SIGMA_H_LIM_N_PER_MM2`]).
    pub sigma_h_lim_n_per_mm2: f64,
    /// C_a, µm; `None` (default: the paper's profiles have no specified modification) takes
    /// the running-in value C_ay of σ_Hlim.
    pub tip_relief_um: Option<f64>,
    /// K_A (default 1: the model's load is the nominal load).
    pub application_factor: f64,
    /// c_γα and c' from the model (default) or from clause 9.3.
    pub stiffness: IsoStiffnessSource,
}

impl Default for IsoOptions {
    fn default() -> Self {
        Self {
            deviations: iso6336::Deviations::default(),
            running_in: iso6336::RunningIn::default(),
            sigma_h_lim_n_per_mm2: iso6336::DEFAULT_SIGMA_H_LIM_N_PER_MM2,
            tip_relief_um: None,
            application_factor: 1.0,
            stiffness: IsoStiffnessSource::default(),
        }
    }
}

impl IsoOptions {
    /// The defaults with the deviations of ISO 1328-1 flank tolerance class `grade` (the
    /// page's choices: its only ISO input is the grade).
    pub fn at_grade(grade: u8) -> Self {
        Self {
            deviations: iso6336::Deviations::Grade { grade },
            ..Self::default()
        }
    }
}

/// mm per m.
const MM_PER_M: f64 = 1e3;
/// N/(mm·µm) per (N/m per mm of face width).
const ISO_STIFFNESS_PER_N_PER_M_MM: f64 = 1e-6;

/// Method B's inputs for the model's pair at Ω, so that K_v of the standard and of the
/// model describe the same gears at the same point:
///
/// - with [`IsoStiffnessSource::Model`], `c_γα = k_0 / b` (the model's mean mesh stiffness
///   per face width) and `c' = c_γα / (0.75 ε_α + 0.25)` (ISO 6336-1 Eq. 91 solved for c');
///   with [`IsoStiffnessSource::Clause93`], the standard's own c' and c_γα of the geometry
///   at this load;
/// - `m_red = m_e / b` (Eq. 6's reduced mass is the model's equivalent mass), so with the
///   model's stiffness the standard's resonance is the model's: `N = n_1 / n_E1 = Ω` exactly;
/// - `F_t = F_m cos α` (the model's F_m acts along the line of action; F_t at the reference
///   circle), n_1 the pinion speed at Ω; b and ε_α = ε_γ from the pair's geometry.
pub fn iso_input(
    params: &GearPairParams,
    pair: &PairGeometry,
    omega: f64,
    options: &IsoOptions,
) -> iso6336::DynamicFactorInput {
    let b_mm = pair.face_width_m * MM_PER_M;
    let eps = pair.contact_ratio;
    let ft = params.mean_mesh_force_n(omega) * libm::cos(params.pressure_angle_rad);
    let (c_gamma, c1) = match options.stiffness {
        IsoStiffnessSource::Model => {
            let c_gamma = params.stiffness.k0_n_per_m * ISO_STIFFNESS_PER_N_PER_M_MM / b_mm;
            (c_gamma, c_gamma / (0.75 * eps + 0.25))
        }
        IsoStiffnessSource::Clause93 => {
            let s = iso6336::iso_stiffness_at_load(pair, ft * options.application_factor / b_mm);
            (s.mesh_n_per_mm_um, s.single_n_per_mm_um)
        }
    };
    iso6336::DynamicFactorInput {
        pinion_teeth: params.teeth[0],
        wheel_teeth: params.teeth[1],
        module_mm: params.module_m * MM_PER_M,
        pressure_angle_deg: params.pressure_angle_rad.to_degrees(),
        face_width_mm: b_mm,
        contact_ratio: eps,
        mesh_stiffness_n_per_mm_um: c_gamma,
        single_stiffness_n_per_mm_um: c1,
        reduced_mass_kg_per_mm: params.equivalent_mass_kg() / b_mm,
        tangential_load_n: ft,
        application_factor: options.application_factor,
        pinion_rpm: PhysicalScales::of(params).pinion_rpm(omega),
        deviations: options.deviations,
        running_in: options.running_in,
        sigma_h_lim_n_per_mm2: options.sigma_h_lim_n_per_mm2,
        tip_relief_um: options.tip_relief_um,
    }
}

/// ISO 6336-1 Method B K_v of the model's pair at Ω ([`iso_input`], then
/// [`iso6336::dynamic_factor`]).
pub fn iso_dynamic_factor(
    params: &GearPairParams,
    pair: &PairGeometry,
    omega: f64,
    options: &IsoOptions,
) -> Result<iso6336::DynamicFactor, iso6336::IsoError> {
    iso6336::dynamic_factor(&iso_input(params, pair, omega, options))
}
