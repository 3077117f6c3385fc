//! The dimensionless system of Eq. 8: constants derived from the physical inputs, and its
//! right-hand side with the mesh period tabulated once.
//!
//! State `x = [ȳ_1, ȳ_2, u, ȳ_1', ȳ_2', u']`, primes are d/dτ, τ = ω_n t.
//! Trigonometric functions come from `libm` (not the platform's maths library), so a trajectory is
//! the same bit for bit natively and in wasm32, chaotic ones included.
//! Solving Eq. 8 for the accelerations (its mass matrix has rows [1 0 0; 0 1 0; −1 1 1]):
//!
//! ```text
//! ȳ_1'' = −F̄_b1 − 2ζ_11 ȳ_1' − 2ζ_13 u' − k_11 f̄_b1(ȳ_1) − k_13(τ) f̄_m(u)
//! ȳ_2'' =  F̄_b2 − 2ζ_22 ȳ_2' + 2ζ_23 u' − k_22 f̄_b2(ȳ_2) + k_23(τ) f̄_m(u)
//! u''   =  F̄_m + F̄_eh(τ) − 2ζ_33 u' − k_33(τ) f̄_m(u) + ȳ_1'' − ȳ_2''
//! ```

use std::f64::consts::TAU;

use serde::{Deserialize, Serialize};

use super::clearance::{dead_zone, dead_zone_slope};
use super::limits::{MODEL_TEETH, NON_NEGATIVE, POSITIVE, PRESSURE_ANGLE_RAD};
use super::params::GearPairParams;

/// Dimension of the state vector.
pub const STATE_DIM: usize = 6;
/// State `[ȳ_1, ȳ_2, u, ȳ_1', ȳ_2', u']`.
pub type State = [f64; STATE_DIM];

/// The constants of Eq. 8 at one operating point, derived from [`GearPairParams`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DimensionlessSystem {
    /// Excitation frequency ratio Ω = ω_m / ω_n: mesh frequency over the natural frequency
    /// (Eq. 8).
    pub omega: f64,
    /// Pinion bearing damping ratio ζ_11 = c_b1 / (2 m_1 ω_n) (Eq. 8).
    pub zeta11: f64,
    /// Gear bearing damping ratio ζ_22 = c_b2 / (2 m_2 ω_n) (Eq. 8).
    pub zeta22: f64,
    /// Mesh damping on the pinion, ζ_13 = c_m / (2 m_1 ω_n) (Eq. 8).
    pub zeta13: f64,
    /// Mesh damping on the gear, ζ_23 = c_m / (2 m_2 ω_n) (Eq. 8).
    pub zeta23: f64,
    /// Mesh damping on the relative displacement, ζ_33 = c_m / (2 m_e ω_n) (Eq. 8).
    pub zeta33: f64,
    /// Pinion bearing stiffness k_11 = k_b1 / (m_1 ω_n²) (Eq. 8).
    pub k11: f64,
    /// Gear bearing stiffness k_22 = k_b2 / (m_2 ω_n²) (Eq. 8).
    pub k22: f64,
    /// Mean of k_13 = k_m / (m_1 ω_n²), k_m at its mean k_0 (Eq. 8).
    pub k13_mean: f64,
    /// Mean of k_23 = k_m / (m_2 ω_n²), k_m at its mean k_0 (Eq. 8).
    pub k23_mean: f64,
    /// Mean of k_33 = k_m / (m_e ω_n²) (Eq. 8); 1 by the choice ω_n = sqrt(k_0 / m_e).
    pub k33_mean: f64,
    /// Relative TVMS harmonics `[k_aj / k_0, k_bj / k_0]`, j = 1, 2, … (Eq. 20 at φ = jΩτ).
    pub stiffness_harmonics: Vec<[f64; 2]>,
    /// Mean mesh force F̄_m = F_m / (m_e ω_n² b_c) (Eq. 8).
    pub fm: f64,
    /// Pinion bearing preload F̄_b1 = F_b1 / (m_1 ω_n² b_c) (Eq. 8).
    pub fb1: f64,
    /// Gear bearing preload F̄_b2 = F_b2 / (m_2 ω_n² b_c) (Eq. 8).
    pub fb2: f64,
    /// Error fluctuation F_e = e_a / b_c; the STE excitation is F̄_eh = F_e Ω² sin(Ωτ + φ)
    /// (Eqs. 3 and 8).
    pub fe: f64,
    /// Initial phase φ of the STE, rad (Eq. 3).
    pub ste_phase_rad: f64,
    /// Gear backlash b = b_n / b_c, the half-width of the mesh dead zone (Eq. 9).
    pub backlash: f64,
    /// Bearing radial clearances b̄_i = b_i / b_c, i = 1, 2 (Eq. 10).
    pub bearing_clearance: [f64; 2],
    /// The dimensional scales behind these constants, for read-outs in physical units.
    pub scales: Scales,
}

/// Dimensional scales behind the dimensionless system (Eqs. 6-7): multiply a dimensionless
/// value by its scale to read it in SI units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scales {
    /// Natural frequency of the gear pair ω_n = sqrt(k_0 / m_e), rad/s; τ = ω_n t (Eq. 7).
    pub natural_frequency_rad_s: f64,
    /// Equivalent mass m_e = I_1 I_2 / (I_1 R_2² + I_2 R_1²), kg (Eq. 6).
    pub equivalent_mass_kg: f64,
    /// Mesh damping c_m = 2 ζ_m sqrt(k_0 m_e), N s/m (Eq. 6).
    pub mesh_damping_n_s_per_m: f64,
    /// Nominal dimension b_c, m: δ = u b_c, y_i = ȳ_i b_c (Eq. 7).
    pub nominal_dimension_m: f64,
    /// Mean force transmitted by the pair F_m = T_1 / R_1, N (Eq. 6).
    pub mean_mesh_force_n: f64,
    /// Pinion speed at this Ω, rpm.
    pub pinion_rpm: f64,
    /// Meshing frequency ω_m / 2π = Ω ω_n / 2π, Hz.
    pub mesh_frequency_hz: f64,
}

/// A physical input of [`DimensionlessSystem::derive`], as a [`ModelError`] names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelField {
    /// The frequency ratio Ω.
    Omega,
    /// A gear's number of teeth.
    Teeth,
    /// The module m.
    Module,
    /// The pressure angle.
    PressureAngle,
    /// A gear's mass.
    Mass,
    /// A gear's polar moment of inertia.
    Inertia,
    /// A bearing's stiffness.
    BearingStiffness,
    /// A bearing's damping.
    BearingDamping,
    /// A bearing's half clearance.
    BearingClearance,
    /// A bearing's preload.
    BearingPreload,
    /// The mean mesh stiffness k_0.
    MeanStiffness,
    /// The harmonics of the mesh stiffness.
    StiffnessHarmonics,
    /// The input power.
    InputPower,
    /// The nominal dimension b_c.
    NominalDimension,
    /// The amplitude e_a of the transmission error.
    ErrorAmplitude,
    /// The half backlash b_n.
    Backlash,
    /// The mesh damping ratio ζ_m.
    MeshDampingRatio,
    /// The phase of the transmission error.
    StePhase,
}

impl ModelField {
    /// The input's name in messages (`module_m`, `omega (Ω)`, ...).
    pub fn name(self) -> &'static str {
        match self {
            ModelField::Omega => "omega (Ω)",
            ModelField::Teeth => "teeth",
            ModelField::Module => "module_m",
            ModelField::PressureAngle => "pressure angle",
            ModelField::Mass => "mass_kg",
            ModelField::Inertia => "inertia_kg_m2",
            ModelField::BearingStiffness => "bearing_stiffness_n_per_m",
            ModelField::BearingDamping => "bearing_damping_n_s_per_m",
            ModelField::BearingClearance => "bearing_clearance_half_m",
            ModelField::BearingPreload => "bearing_preload_n",
            ModelField::MeanStiffness => "mean mesh stiffness k0",
            ModelField::StiffnessHarmonics => "stiffness harmonics",
            ModelField::InputPower => "input_power_w",
            ModelField::NominalDimension => "nominal_dimension_m (b_c)",
            ModelField::ErrorAmplitude => "error_amplitude_m (e_a)",
            ModelField::Backlash => "backlash_half_m (b_n)",
            ModelField::MeshDampingRatio => "mesh_damping_ratio (ζ_m)",
            ModelField::StePhase => "ste_phase_rad",
        }
    }
}

/// A physical input that makes the dimensionless system meaningless; its message names the
/// input (e.g. "module_m must be finite and > 0, got 0").
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ModelError {
    /// Outside [`limits::POSITIVE`](super::limits::POSITIVE).
    NotPositive {
        /// The input.
        field: ModelField,
        /// Its value.
        value: f64,
    },
    /// Outside [`limits::NON_NEGATIVE`](super::limits::NON_NEGATIVE).
    NotNonNegative {
        /// The input.
        field: ModelField,
        /// Its value.
        value: f64,
    },
    /// Not finite (an input of any sign).
    NotFinite {
        /// The input.
        field: ModelField,
    },
    /// A gear with fewer teeth than [`MODEL_TEETH`] allows.
    TooFewTeeth {
        /// Which gear: 0 the pinion, 1 the wheel.
        gear: usize,
        /// Its teeth.
        teeth: u32,
    },
    /// A pressure angle outside [`PRESSURE_ANGLE_RAD`].
    PressureAngle {
        /// The angle, rad.
        value_rad: f64,
    },
}

impl ModelError {
    /// The input to change.
    pub fn field(&self) -> ModelField {
        match *self {
            ModelError::NotPositive { field, .. }
            | ModelError::NotNonNegative { field, .. }
            | ModelError::NotFinite { field } => field,
            ModelError::TooFewTeeth { .. } => ModelField::Teeth,
            ModelError::PressureAngle { .. } => ModelField::PressureAngle,
        }
    }
}

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let name = self.field().name();
        match *self {
            ModelError::NotPositive { value, .. } => {
                write!(f, "{name} must be finite and > 0, got {value}")
            }
            ModelError::NotNonNegative { value, .. } => {
                write!(f, "{name} must be finite and >= 0, got {value}")
            }
            ModelError::NotFinite { .. } => write!(f, "{name} must be finite"),
            ModelError::TooFewTeeth { gear, teeth } => {
                let min = MODEL_TEETH.low;
                write!(f, "{name} z{} must be >= {min}, got {teeth}", gear + 1)
            }
            ModelError::PressureAngle { value_rad } => {
                let r = PRESSURE_ANGLE_RAD;
                let deg = r.high.to_degrees().floor();
                write!(
                    f,
                    "{name} must be in ({}, {deg}°), got {value_rad} rad",
                    r.low
                )
            }
        }
    }
}

impl std::error::Error for ModelError {}

fn positive(field: ModelField, value: f64) -> Result<f64, ModelError> {
    POSITIVE
        .check(value)
        .map_err(|_| ModelError::NotPositive { field, value })
}

fn non_negative(field: ModelField, value: f64) -> Result<f64, ModelError> {
    NON_NEGATIVE
        .check(value)
        .map_err(|_| ModelError::NotNonNegative { field, value })
}

fn finite(field: ModelField, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ModelError::NotFinite { field })
    }
}

impl DimensionlessSystem {
    /// Derive every constant of Eq. 8 from the physical inputs at frequency ratio Ω.
    pub fn derive(p: &GearPairParams, omega: f64) -> Result<Self, ModelError> {
        use ModelField::*;
        positive(Omega, omega)?;
        for (gear, &teeth) in p.teeth.iter().enumerate() {
            if !MODEL_TEETH.contains(f64::from(teeth)) {
                return Err(ModelError::TooFewTeeth { gear, teeth });
            }
        }
        positive(Module, p.module_m)?;
        if !PRESSURE_ANGLE_RAD.contains(p.pressure_angle_rad) {
            return Err(ModelError::PressureAngle {
                value_rad: p.pressure_angle_rad,
            });
        }
        for i in 0..2 {
            positive(Mass, p.mass_kg[i])?;
            positive(Inertia, p.inertia_kg_m2[i])?;
            non_negative(BearingStiffness, p.bearing_stiffness_n_per_m[i])?;
            non_negative(BearingDamping, p.bearing_damping_n_s_per_m[i])?;
            non_negative(BearingClearance, p.bearing_clearance_half_m[i])?;
            finite(BearingPreload, p.bearing_preload_n[i])?;
        }
        let k0 = positive(MeanStiffness, p.stiffness.k0_n_per_m)?;
        for v in p.stiffness.harmonics_n_per_m.iter().flatten() {
            finite(StiffnessHarmonics, *v)?;
        }
        positive(InputPower, p.input_power_w)?;
        let bc = positive(NominalDimension, p.nominal_dimension_m)?;
        non_negative(ErrorAmplitude, p.error_amplitude_m)?;
        non_negative(Backlash, p.backlash_half_m)?;
        non_negative(MeshDampingRatio, p.mesh_damping_ratio)?;
        finite(StePhase, p.ste_phase_rad)?;

        let me = p.equivalent_mass_kg();
        let wn = p.natural_frequency_rad_s();
        let wn2 = wn * wn;
        let [m1, m2] = p.mass_kg;
        let cm = 2.0 * p.mesh_damping_ratio * (k0 * me).sqrt();
        let fm_n = p.mean_mesh_force_n(omega);
        let pinion_rad_s = p.pinion_speed_rad_s(omega);
        Ok(Self {
            omega,
            zeta11: p.bearing_damping_n_s_per_m[0] / (2.0 * m1 * wn),
            zeta22: p.bearing_damping_n_s_per_m[1] / (2.0 * m2 * wn),
            zeta13: cm / (2.0 * m1 * wn),
            zeta23: cm / (2.0 * m2 * wn),
            zeta33: cm / (2.0 * me * wn),
            k11: p.bearing_stiffness_n_per_m[0] / (m1 * wn2),
            k22: p.bearing_stiffness_n_per_m[1] / (m2 * wn2),
            k13_mean: k0 / (m1 * wn2),
            k23_mean: k0 / (m2 * wn2),
            k33_mean: k0 / (me * wn2),
            stiffness_harmonics: p
                .stiffness
                .harmonics_n_per_m
                .iter()
                .map(|[a, b]| [a / k0, b / k0])
                .collect(),
            fm: fm_n / (me * wn2 * bc),
            fb1: p.bearing_preload_n[0] / (m1 * wn2 * bc),
            fb2: p.bearing_preload_n[1] / (m2 * wn2 * bc),
            fe: p.error_amplitude_m / bc,
            ste_phase_rad: p.ste_phase_rad,
            backlash: p.backlash_half_m / bc,
            bearing_clearance: [
                p.bearing_clearance_half_m[0] / bc,
                p.bearing_clearance_half_m[1] / bc,
            ],
            scales: Scales {
                natural_frequency_rad_s: wn,
                equivalent_mass_kg: me,
                mesh_damping_n_s_per_m: cm,
                nominal_dimension_m: bc,
                mean_mesh_force_n: fm_n,
                pinion_rpm: pinion_rad_s * 60.0 / TAU,
                mesh_frequency_hz: omega * wn / TAU,
            },
        })
    }

    /// Mesh period T = 2π/Ω in τ.
    pub fn mesh_period(&self) -> f64 {
        TAU / self.omega
    }

    /// Relative mesh stiffness k_m(τ)/k_0 (Eq. 20 with ω_m t = Ωτ).
    pub fn relative_stiffness(&self, tau: f64) -> f64 {
        let phase = self.omega * tau;
        self.stiffness_harmonics
            .iter()
            .enumerate()
            .fold(1.0, |k, (j, [a, b])| {
                let jp = (j + 1) as f64 * phase;
                k + a * libm::cos(jp) + b * libm::sin(jp)
            })
    }

    /// STE excitation F̄_eh(τ) = F_e Ω² sin(Ωτ + φ) (Eq. 8).
    pub fn error_excitation(&self, tau: f64) -> f64 {
        self.fe * self.omega * self.omega * libm::sin(self.omega * tau + self.ste_phase_rad)
    }

    /// Sum of the Lyapunov spectrum: the trace of the Jacobian, −2(ζ_11+ζ_22+ζ_13+ζ_23+ζ_33)
    /// (= trace(−M⁻¹C), constant because damping is linear).
    pub fn jacobian_trace(&self) -> f64 {
        -2.0 * (self.zeta11 + self.zeta22 + self.zeta13 + self.zeta23 + self.zeta33)
    }

    /// The coefficients of Eq. 8 in the form [`eq8_field`] and [`eq8_tangent`] read them.
    pub fn coefficients(&self) -> Eq8Coefficients<f64> {
        Eq8Coefficients {
            minus_fb1: -self.fb1,
            fb2: self.fb2,
            fm: self.fm,
            zeta11: self.zeta11,
            zeta13: self.zeta13,
            zeta22: self.zeta22,
            zeta23: self.zeta23,
            zeta33: self.zeta33,
            k11: self.k11,
            k22: self.k22,
            k13: self.k13_mean,
            k23: self.k23_mean,
            k_u: self.k33_mean + self.k13_mean + self.k23_mean,
            backlash: self.backlash,
            bearing_clearance: self.bearing_clearance,
        }
    }

    /// Right-hand side of Eq. 8 given the relative stiffness `s = k_m/k_0` and the STE
    /// excitation `feh` at the current time ([`eq8_field`]).
    #[inline(always)]
    pub fn field(&self, s: f64, feh: f64, x: &State) -> State {
        eq8_field(&self.coefficients(), s, feh, x)
    }

    /// Tangent (variational) field J(x)·w with the a.e. Jacobian of [`Self::field`]
    /// ([`eq8_tangent`]).
    #[inline(always)]
    pub fn tangent(&self, s: f64, x: &State, w: &State) -> State {
        eq8_tangent(&self.coefficients(), s, x, w)
    }
}

/// The arithmetic Eq. 8 needs, lane by lane: `f64` for the scalar path, SIMD vectors of
/// `f64` for the lanes (`integrate::lanes`). Every implementation performs, in each lane,
/// exactly the IEEE operation the `f64` one performs (no fused multiply-add), so a lane's
/// result equals the scalar result bit for bit.
pub trait Arith:
    Copy + std::ops::Add<Output = Self> + std::ops::Sub<Output = Self> + std::ops::Mul<Output = Self>
{
    /// Every lane `v`.
    fn splat(v: f64) -> Self;
    /// [`dead_zone`] lane by lane (Eqs. 9-10), equal bit for bit to it.
    fn dead_zone(self, half_clearance: Self) -> Self;
    /// [`dead_zone_slope`] lane by lane.
    fn dead_zone_slope(self, half_clearance: Self) -> Self;
}

impl Arith for f64 {
    #[inline(always)]
    fn splat(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn dead_zone(self, half_clearance: Self) -> Self {
        dead_zone(self, half_clearance)
    }
    #[inline(always)]
    fn dead_zone_slope(self, half_clearance: Self) -> Self {
        dead_zone_slope(self, half_clearance)
    }
}

/// The constants of Eq. 8 as the field reads them, one value per lane (`T = f64` for one
/// parameter point). Derived values (`minus_fb1`, `k_u`) are computed once by
/// [`DimensionlessSystem::coefficients`]; negation and the sum are the same operations the
/// field performed inline, so the results are unchanged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Eq8Coefficients<T> {
    /// −F̄_b1.
    pub minus_fb1: T,
    /// F̄_b2.
    pub fb2: T,
    /// F̄_m.
    pub fm: T,
    /// ζ_11.
    pub zeta11: T,
    /// ζ_13.
    pub zeta13: T,
    /// ζ_22.
    pub zeta22: T,
    /// ζ_23.
    pub zeta23: T,
    /// ζ_33.
    pub zeta33: T,
    /// k_11.
    pub k11: T,
    /// k_22.
    pub k22: T,
    /// Mean of k_13.
    pub k13: T,
    /// Mean of k_23.
    pub k23: T,
    /// k_33 + k_13 + k_23 (means): u'' gets −k_u s f̄_m(u) through ȳ_1'' − ȳ_2''.
    pub k_u: T,
    /// b.
    pub backlash: T,
    /// b̄_1, b̄_2.
    pub bearing_clearance: [T; 2],
}

/// Right-hand side of Eq. 8 (module docs) at relative stiffness `s = k_m/k_0` and STE
/// excitation `feh`. The mesh-force terms of the three rows are gathered into one product
/// `s f̄_m(u)` (u'' gets −(k_33 + k_13 + k_23) of it through ȳ_1'' − ȳ_2''), which shortens
/// the dependency chain of the hot loop.
#[inline(always)]
pub fn eq8_field<T: Arith>(c: &Eq8Coefficients<T>, s: T, feh: T, x: &[T; STATE_DIM]) -> [T; 6] {
    let [y1, y2, u, v1, v2, vu] = *x;
    let two = T::splat(2.0);
    let mesh = s * u.dead_zone(c.backlash);
    let free1 = c.minus_fb1
        - two * (c.zeta11 * v1 + c.zeta13 * vu)
        - c.k11 * y1.dead_zone(c.bearing_clearance[0]);
    let free2 = c.fb2
        - two * (c.zeta22 * v2 - c.zeta23 * vu)
        - c.k22 * y2.dead_zone(c.bearing_clearance[1]);
    let free_u = c.fm + feh - two * c.zeta33 * vu + free1 - free2;
    eq8_rows(c, [v1, v2, vu], [free1, free2, free_u], mesh)
}

/// The rows of Eq. 8 (and of its tangent) from the velocities `v`, the accelerations' parts
/// without the mesh force `free` (ȳ_1'', ȳ_2'', u'') and the mesh term `mesh` (s f̄_m(u), or
/// its variation): the mesh force enters ȳ_1'' with −k_13, ȳ_2'' with +k_23 and u'' with
/// −k_u.
#[inline(always)]
fn eq8_rows<T: Arith>(c: &Eq8Coefficients<T>, v: [T; 3], free: [T; 3], mesh: T) -> [T; 6] {
    [
        v[0],
        v[1],
        v[2],
        free[0] - c.k13 * mesh,
        free[1] + c.k23 * mesh,
        free[2] - c.k_u * mesh,
    ]
}

/// Tangent (variational) field J(x)·w of [`eq8_field`] with its a.e. Jacobian.
#[inline(always)]
pub fn eq8_tangent<T: Arith>(
    c: &Eq8Coefficients<T>,
    s: T,
    x: &[T; STATE_DIM],
    w: &[T; STATE_DIM],
) -> [T; 6] {
    let [y1, y2, u, ..] = *x;
    let [w1, w2, wu, wv1, wv2, wvu] = *w;
    let minus_two = T::splat(-2.0);
    let mesh = u.dead_zone_slope(c.backlash) * s * wu;
    let free1 = minus_two * (c.zeta11 * wv1 + c.zeta13 * wvu)
        - c.k11 * y1.dead_zone_slope(c.bearing_clearance[0]) * w1;
    let free2 = minus_two * (c.zeta22 * wv2 - c.zeta23 * wvu)
        - c.k22 * y2.dead_zone_slope(c.bearing_clearance[1]) * w2;
    let free_u = minus_two * c.zeta33 * wvu + free1 - free2;
    eq8_rows(c, [wv1, wv2, wvu], [free1, free2, free_u], mesh)
}

/// Eq. 8 ready to integrate: the constants plus the stiffness and STE excitation
/// tabulated at the half-steps of a fixed-step grid of `steps_per_period` steps per mesh period
/// (planned once per parameter set; the hot loop only indexes).
#[derive(Debug, Clone)]
pub struct GearSystem {
    /// The constants of Eq. 8 the tables were built from.
    pub constants: DimensionlessSystem,
    steps_per_period: usize,
    /// h = T / N, τ.
    step: f64,
    /// `2 N + 1` samples of k_m/k_0 at τ = i T / (2N).
    stiffness_table: Vec<f64>,
    /// `2 N + 1` samples of F̄_eh at τ = i T / (2N).
    excitation_table: Vec<f64>,
    /// The constants as the field reads them.
    coefficients: Eq8Coefficients<f64>,
}

impl GearSystem {
    /// k_m/k_0 at half-step `i` of the period grid (τ = i T / (2N), i ∈ 0..=2N): the values the
    /// integrator uses, for observers that need the mesh force at the grid points.
    pub fn stiffness_at_half_step(&self, i: usize) -> f64 {
        self.stiffness_table[i]
    }

    /// Tabulate the mesh period on a grid of `steps_per_period` RK4 steps (≥ 8).
    pub fn new(constants: DimensionlessSystem, steps_per_period: usize) -> Self {
        let n = steps_per_period.max(8);
        let dt = constants.mesh_period() / (2 * n) as f64;
        let taus = (0..=2 * n).map(|i| i as f64 * dt);
        let stiffness_table = taus
            .clone()
            .map(|t| constants.relative_stiffness(t))
            .collect();
        let excitation_table = taus.map(|t| constants.error_excitation(t)).collect();
        Self {
            step: constants.mesh_period() / n as f64,
            coefficients: constants.coefficients(),
            constants,
            steps_per_period: n,
            stiffness_table,
            excitation_table,
        }
    }

    /// The system at other constants on the same grid, its tables re-used where they do not
    /// depend on what changed (for the continuation's many nearby systems: planned once, run
    /// many times). The grid is locked to the phase Ωτ, so the stiffness table, a function of
    /// the phase, is kept while the harmonics are the same; the STE table F_e Ω² sin(Ωτ + φ) is
    /// rescaled by F_e Ω² while φ is the same. Otherwise (or from a zero excitation) the tables
    /// are built afresh as [`Self::new`] builds them. The values agree with `new`'s to rounding.
    pub fn at_constants(&self, constants: DimensionlessSystem) -> Self {
        let old = &self.constants;
        let amplitude = |c: &DimensionlessSystem| c.fe * c.omega * c.omega;
        if constants.stiffness_harmonics != old.stiffness_harmonics
            || constants.ste_phase_rad != old.ste_phase_rad
            || amplitude(old) == 0.0
        {
            return Self::new(constants, self.steps_per_period);
        }
        let ratio = amplitude(&constants) / amplitude(old);
        Self {
            step: constants.mesh_period() / self.steps_per_period as f64,
            coefficients: constants.coefficients(),
            steps_per_period: self.steps_per_period,
            stiffness_table: self.stiffness_table.clone(),
            excitation_table: self.excitation_table.iter().map(|e| e * ratio).collect(),
            constants,
        }
    }

    /// Steps per mesh period N.
    pub fn steps_per_period(&self) -> usize {
        self.steps_per_period
    }

    /// Step size h = T / N in τ.
    pub fn step(&self) -> f64 {
        self.step
    }

    /// Field at grid half-step `i` (τ = i h / 2 within the period, 0 ≤ i ≤ 2N).
    #[inline(always)]
    pub fn field_on_grid(&self, i: usize, x: &State) -> State {
        eq8_field(
            &self.coefficients,
            self.stiffness_table[i],
            self.excitation_table[i],
            x,
        )
    }

    /// Tangent field at grid half-step `i`.
    #[inline(always)]
    pub fn tangent_on_grid(&self, i: usize, x: &State, w: &State) -> State {
        eq8_tangent(&self.coefficients, self.stiffness_table[i], x, w)
    }

    /// The constants as [`eq8_field`] reads them.
    pub fn coefficients(&self) -> &Eq8Coefficients<f64> {
        &self.coefficients
    }

    /// k_m/k_0 at the `2 N + 1` grid half-steps τ = i h / 2 of the period.
    pub fn stiffness_table(&self) -> &[f64] {
        &self.stiffness_table
    }

    /// F̄_eh at the `2 N + 1` grid half-steps.
    pub fn excitation_table(&self) -> &[f64] {
        &self.excitation_table
    }

    /// Field at any τ (for the adaptive integrator).
    pub fn field_at(&self, tau: f64, x: &State) -> State {
        let c = &self.constants;
        c.field(c.relative_stiffness(tau), c.error_excitation(tau), x)
    }

    /// Tangent field at any τ.
    pub fn tangent_at(&self, tau: f64, x: &State, w: &State) -> State {
        let c = &self.constants;
        c.tangent(c.relative_stiffness(tau), x, w)
    }
}

impl GearSystem {
    /// The system of a physical pair with the page's/CLI's controls applied, on a grid of
    /// `steps_per_period` steps.
    pub fn from_controls(
        params: &GearPairParams,
        controls: &super::Controls,
        steps_per_period: usize,
    ) -> Result<Self, ModelError> {
        let constants =
            DimensionlessSystem::derive(&params.with_controls(controls), controls.omega)?;
        Ok(Self::new(constants, steps_per_period))
    }
}

/// The state at rest: all displacements and velocities zero.
pub const REST: State = [0.0; STATE_DIM];

#[cfg(test)]
mod tests {
    use super::*;

    /// Each refused input is named in one line, in the words the CLI prints.
    #[test]
    fn model_errors_name_the_input_and_its_value() {
        let paper = GearPairParams::paper();
        let refused = |edit: &dyn Fn(&mut GearPairParams), omega: f64| {
            let mut p = paper.clone();
            edit(&mut p);
            DimensionlessSystem::derive(&p, omega)
                .unwrap_err()
                .to_string()
        };
        assert_eq!(
            refused(&|_| {}, 0.0),
            "omega (Ω) must be finite and > 0, got 0"
        );
        assert_eq!(
            refused(&|p| p.module_m = f64::NAN, 1.0),
            "module_m must be finite and > 0, got NaN"
        );
        assert_eq!(
            refused(&|p| p.teeth[1] = 4, 1.0),
            "teeth z2 must be >= 5, got 4"
        );
        assert_eq!(
            refused(&|p| p.pressure_angle_rad = 1.0, 1.0),
            "pressure angle must be in (0, 57°), got 1 rad"
        );
        assert_eq!(
            refused(&|p| p.backlash_half_m = -1e-6, 1.0),
            "backlash_half_m (b_n) must be finite and >= 0, got -0.000001"
        );
        assert_eq!(
            refused(&|p| p.bearing_preload_n[0] = f64::INFINITY, 1.0),
            "bearing_preload_n must be finite"
        );
        assert_eq!(
            refused(&|p| p.stiffness.harmonics_n_per_m[0][1] = f64::NAN, 1.0),
            "stiffness harmonics must be finite"
        );
        let e = DimensionlessSystem::derive(
            &GearPairParams {
                mass_kg: [0.0, 1.0],
                ..paper.clone()
            },
            1.0,
        )
        .unwrap_err();
        assert_eq!(
            e,
            ModelError::NotPositive {
                field: ModelField::Mass,
                value: 0.0
            }
        );
    }
}
