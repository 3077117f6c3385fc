//! Fillet-foundation (gear body) compliance of Sainsot, Velex & Duverger (2004), Eq. 15:
//!
//! `1/k_f = cos²β / (E L) · [L* (u_f/S_f)² + M* (u_f/S_f) + P* (1 + Q* tan²β)]`,
//!
//! with each of L*, M*, P*, Q* a polynomial `X* = A/θ_f² + B h_f² + C h_f/θ_f + D/θ_f +
//! E h_f + F` fitted by Sainsot et al. to finite-element results.
//!
//! Definitions used here (public implementations disagree; these follow Sainsot's figure,
//! where the tooth is clamped on the root circle):
//! - `r_f` root radius, `r_int` hub bore radius, `h_f = r_f / r_int`;
//! - `θ_f`: half-angle, seen from the gear centre, from the tooth centreline to the point
//!   where the fillet meets the root circle (the generated trochoid's root end,
//!   [`GearGeometry::root_half_angle_rad`]);
//! - `S_f = 2 r_f sin θ_f`: the tooth's root thickness (chord at the root circle);
//! - `u_f = r_b / cos β − r_f`: distance along the centreline from the root circle to the
//!   point where the force line crosses the centreline, so that the root moment is
//!   exactly `F cos β · u_f` (β the load angle of [`crate::gear::tooth::load_angle`]).

use super::geometry::GearGeometry;

/// Sainsot's coefficients `[A, B, C, D, E, F]` for L*, M*, P*, Q* (Sainsot et al. 2004,
/// Table 1).
pub const SAINSOT_COEFFICIENTS: [[f64; 6]; 4] = [
    [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],
    [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086],
    [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],
    [
        -6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904,
    ],
];

/// Range of `h_f = r_f / r_int` over which the polynomials were fitted, as quoted in the
/// literature after Sainsot et al.; outside it h_f is clamped and a warning issued.
pub const H_F_RANGE: (f64, f64) = (1.4, 7.0);
/// Range of θ_f (rad) over which the polynomials were fitted (as for [`H_F_RANGE`]).
pub const THETA_F_RANGE: (f64, f64) = (0.01, 0.12);

/// Evaluate `X* = A/θ_f² + B h_f² + C h_f/θ_f + D/θ_f + E h_f + F` for the four rows.
pub fn sainsot_polynomials(h_f: f64, theta_f: f64) -> [f64; 4] {
    let mut out = [0.0; 4];
    for (o, c) in out.iter_mut().zip(SAINSOT_COEFFICIENTS.iter()) {
        *o = c[0] / (theta_f * theta_f)
            + c[1] * h_f * h_f
            + c[2] * h_f / theta_f
            + c[3] / theta_f
            + c[4] * h_f
            + c[5];
    }
    out
}

/// The foundation term of one gear, planned once (depends only on its geometry).
#[derive(Debug, Clone, PartialEq)]
pub struct SainsotFoundation {
    /// `[L*, M*, P*, Q*]` at the (clamped) h_f, θ_f.
    pub coefficients: [f64; 4],
    /// h_f actually used (after clamping).
    pub h_f: f64,
    /// θ_f actually used (after clamping), rad.
    pub theta_f: f64,
    /// Root thickness `S_f = 2 r_f sin θ_f` with the gear's own θ_f, m.
    pub s_f_m: f64,
    /// Root radius r_f, m.
    pub root_radius_m: f64,
    /// Base radius r_b, m.
    pub base_radius_m: f64,
    /// Warnings about clamping to the validity range (empty when inside).
    pub warnings: Vec<String>,
}

impl SainsotFoundation {
    /// Plan the term for `gear` (clamping h_f and θ_f to the validity range).
    pub fn new(gear: &GearGeometry) -> Self {
        let rf = gear.root_radius_m;
        let h_raw = rf / gear.hub_bore_radius_m;
        let t_raw = gear.root_half_angle_rad;
        let mut warnings = Vec::new();
        let h_f = h_raw.clamp(H_F_RANGE.0, H_F_RANGE.1);
        if h_f != h_raw {
            warnings.push(format!(
                "Sainsot fillet-foundation term: h_f = r_f/r_int = {h_raw:.3} for z = {} is outside \
                 its validity range [{}, {}]; clamped to {h_f}",
                gear.teeth, H_F_RANGE.0, H_F_RANGE.1
            ));
        }
        let theta_f = t_raw.clamp(THETA_F_RANGE.0, THETA_F_RANGE.1);
        if theta_f != t_raw {
            warnings.push(format!(
                "Sainsot fillet-foundation term: theta_f = {t_raw:.4} rad for z = {} is outside \
                 its validity range [{}, {}] rad; clamped to {theta_f}",
                gear.teeth, THETA_F_RANGE.0, THETA_F_RANGE.1
            ));
        }
        Self {
            coefficients: sainsot_polynomials(h_f, theta_f),
            h_f,
            theta_f,
            s_f_m: 2.0 * rf * libm::sin(t_raw),
            root_radius_m: rf,
            base_radius_m: gear.base_radius_m,
            warnings,
        }
    }

    /// `u_f = r_b / cos β − r_f`, m.
    pub fn u_f(&self, beta: f64) -> f64 {
        self.base_radius_m / libm::cos(beta) - self.root_radius_m
    }

    /// Eq. 15: compliance for load angle β, Young's modulus `e`, face width `width`, m/N.
    pub fn compliance(&self, beta: f64, e: f64, width: f64) -> f64 {
        let [l, m, p, q] = self.coefficients;
        let ratio = self.u_f(beta) / self.s_f_m;
        let (s, c) = (libm::sin(beta), libm::cos(beta));
        let t = s / c;
        c * c / (e * width) * (l * ratio * ratio + m * ratio + p * (1.0 + q * t * t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gear::geometry::GearPairGeometry;

    #[test]
    fn table1_inside_validity_range() {
        let pair = GearPairGeometry::table1().validate().unwrap();
        for g in &pair.gears {
            let f = SainsotFoundation::new(g);
            assert!(f.warnings.is_empty(), "{:?}", f.warnings);
            assert!(f.coefficients.iter().all(|c| c.is_finite()));
            // Typical magnitudes of the published fits.
            assert!(f.coefficients[0] > 6.0 && f.coefficients[0] < 7.5);
            assert!(f.compliance(0.3, 2.06e11, 0.025) > 0.0);
        }
    }

    #[test]
    fn small_bore_clamps_and_warns() {
        let mut geom = GearPairGeometry::table1();
        geom.hub_bore_radius_m = [0.002, 0.025];
        let pair = geom.validate().unwrap();
        let f = SainsotFoundation::new(&pair.gears[0]);
        assert_eq!(f.h_f, H_F_RANGE.1);
        assert_eq!(f.warnings.len(), 1);
        assert!(f.warnings[0].contains("h_f"));
    }
}
