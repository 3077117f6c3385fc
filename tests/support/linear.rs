//! The linear limit of Eq. 8 (k_m = k_0 mean, b = 0, b̄_i = 0) in matrix form, the
//! independent oracle of several tests: `M x'' + C x' + K x = F0 + [0, 0, F_e Ω² sin(Ωτ)]`
//! with the matrices as the paper prints Eq. 8, solved in the frequency domain.
#![allow(dead_code)] // each test file uses the part it needs

use hcrg::gear::MeshStiffnessSeries;
use hcrg::model::{Controls, DimensionlessSystem, GearPairParams, GearSystem};
use nalgebra::{Complex, Matrix3, Vector3};

/// `p` with a constant mesh stiffness k_m = k_0 (no TVMS harmonics in Eq. 20).
pub fn constant_stiffness(mut p: GearPairParams) -> GearPairParams {
    p.stiffness = MeshStiffnessSeries::constant(p.stiffness.k0_n_per_m);
    p
}

/// The default controls at Ω with closed bearings, b̄_1 = b̄_2 = 0 (Eq. 10 then linear).
pub fn closed_bearings(omega: f64) -> Controls {
    Controls {
        omega,
        bearing1: 0.0,
        bearing2: 0.0,
        ..Controls::default()
    }
}

/// The system of `p` at `c` on `steps` RK4 steps per period, and its linear limit.
pub fn system_and_limit(
    p: &GearPairParams,
    c: &Controls,
    steps: usize,
) -> (GearSystem, LinearLimit) {
    let sys = GearSystem::from_controls(p, c, steps).unwrap();
    let lin = LinearLimit::of(&sys.constants);
    (sys, lin)
}

/// M, C and K of the linear limit, and the static load F0.
pub struct LinearLimit {
    pub m: Matrix3<f64>,
    pub c: Matrix3<f64>,
    pub k: Matrix3<f64>,
    pub f0: Vector3<f64>,
}

impl LinearLimit {
    /// The matrices of `d` (its mean mesh stiffness).
    pub fn of(d: &DimensionlessSystem) -> Self {
        Self {
            m: Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 1.0, 1.0),
            c: 2.0
                * Matrix3::new(
                    d.zeta11, 0.0, d.zeta13, 0.0, d.zeta22, -d.zeta23, 0.0, 0.0, d.zeta33,
                ),
            k: Matrix3::new(
                d.k11,
                0.0,
                d.k13_mean,
                0.0,
                d.k22,
                -d.k23_mean,
                0.0,
                0.0,
                d.k33_mean,
            ),
            f0: Vector3::new(-d.fb1, d.fb2, d.fm),
        }
    }

    /// The static state K⁻¹ F0.
    pub fn static_state(&self) -> Vector3<f64> {
        self.k.lu().solve(&self.f0).expect("regular stiffness")
    }

    /// Complex amplitude X of the response to the STE excitation F̄_eh = F_e Ω² e^{iΩτ} on the
    /// u row (Eq. 8).
    pub fn error_response(&self, omega: f64, fe: f64) -> Vector3<Complex<f64>> {
        self.amplitude(omega, Vector3::new(0.0, 0.0, fe * omega * omega))
    }

    /// Complex amplitude X of the response to `force` e^{iΩτ}: (K − Ω² M + iΩ C) X = force.
    pub fn amplitude(&self, omega: f64, force: Vector3<f64>) -> Vector3<Complex<f64>> {
        let z = self.k.map(Complex::from)
            - self.m.map(Complex::from) * Complex::from(omega * omega)
            + self.c.map(Complex::from) * Complex::new(0.0, omega);
        z.lu()
            .solve(&force.map(Complex::from))
            .expect("regular dynamic stiffness")
    }
}
