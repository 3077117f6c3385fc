//! One tooth as a non-uniform cantilever on the root circle: bending, shear and axial
//! compressive compliances by the improved potential-energy method (Eqs. 11-13; Ma et
//! al., the paper's Ref. \[39\]).
//!
//! The beam is clamped at the root circle (which may lie below the base circle) and its
//! profile is the real one cut by the rack: the trochoid traced by the rack's tip fillet
//! from the root circle up to the form radius, then the involute up to the contact point.
//! With the tooth centreline as the y axis and `x(y)` the half thickness of the section at
//! height y, a unit normal force at the contact point `(x_β, y_β)` with load angle β
//! (between the force and the section, [`load_angle`]) gives
//!
//! - Eq. 11: `1/k_b = ∫ [cos β (y_β − y) − x_β sin β]² / (E I_y) dy`, `I_y = (2x)³ L / 12`;
//! - Eq. 12: `1/k_s = ∫ 1.2 cos²β / (G A_y) dy`, `A_y = 2 x L`, `G = E / (2(1 + ν))`;
//! - Eq. 13: `1/k_a = ∫ sin²β / (E A_y) dy`,
//!
//! each integral running from the root circle to `y_β`, over the transition curve (rack
//! parameter from −π/2 to −α, Ma's γ from π/2 to α) and over the involute. Expanding the
//! square in Eq. 11, every integral is a combination of four geometric moments
//! `∫ ỹⁿ 3/(2x³) dy` (n = 0, 1, 2, ỹ = y − y_root) and `∫ 1/(2x) dy`, tabulated once per
//! gear; an evaluation adds the short stretch from the nearest node to `y_β` by
//! Gauss-Legendre quadrature, so it is exact to quadrature precision at any contact point.

use super::fillet::SainsotFoundation;
use super::geometry::{GearGeometry, PairGeometry};

/// Shear correction factor 1.2 of Eq. 12.
pub const SHEAR_FACTOR: f64 = 1.2;

/// 8-point Gauss-Legendre nodes on [−1, 1].
const GL_X: [f64; 8] = [
    -0.960_289_856_497_536_3,
    -0.796_666_477_413_626_7,
    -0.525_532_409_916_329,
    -0.183_434_642_495_649_8,
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];
/// 8-point Gauss-Legendre weights.
const GL_W: [f64; 8] = [
    0.101_228_536_290_376_26,
    0.222_381_034_453_374_47,
    0.313_706_645_877_887_3,
    0.362_683_783_378_362,
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_47,
    0.101_228_536_290_376_26,
];

/// Panels (8 Gauss points each) over the transition curve.
pub const TROCHOID_PANELS: usize = 48;
/// Panels (8 Gauss points each) over the involute, root of the table for evaluations.
pub const INVOLUTE_PANELS: usize = 96;

/// A point of the tooth profile in the tooth frame with `dy/dp` for its parameter p.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfilePoint {
    /// Half thickness x (distance from the centreline), m.
    pub x_m: f64,
    /// Height y along the centreline from the gear centre, m.
    pub y_m: f64,
    /// dy/dp for the curve's parameter p.
    pub dy_dp: f64,
}

/// Transition curve (fillet) at rack parameter ψ ∈ [−π/2, −α]: the rack's tip-fillet
/// circle (centre `(a_c, b_c)` in the rolling-line frame, radius ρ) touches the gear where
/// its outward normal, at angle ψ, points away from the pitch point. The rack has then
/// rolled by `φ = (a_c − b_c cot ψ) / r`; the contact point, rotated into the gear frame, is
/// `X = P_x cos φ + P_y sin φ`, `Y = −P_x sin φ + P_y cos φ` with
/// `P_x = b_c cot ψ + ρ cos ψ`, `P_y = r + b_c + ρ sin ψ`. ψ = −π/2 is the root circle,
/// ψ = −α the start of the involute.
pub fn trochoid_point(gear: &GearGeometry, psi: f64) -> ProfilePoint {
    let r = gear.pitch_radius_m;
    let a = gear.rack_fillet.center_x_m;
    let b = gear.rack_fillet.center_y_m;
    let rho = gear.rack_fillet.radius_m;
    let (sp, cp) = (libm::sin(psi), libm::cos(psi));
    let cot = cp / sp;
    let phi = (a - b * cot) / r;
    let dphi = b / (r * sp * sp);
    let px = b * cot + rho * cp;
    let py = r + b + rho * sp;
    let dpx = -b / (sp * sp) - rho * sp;
    let dpy = rho * cp;
    let (sf, cf) = (libm::sin(phi), libm::cos(phi));
    let x = px * cf + py * sf;
    let y = -px * sf + py * cf;
    let dy = -dpx * sf - px * cf * dphi + dpy * cf - py * sf * dphi;
    ProfilePoint {
        x_m: -x, // the fillet forms the tooth's left side (X < 0)
        y_m: y,
        dy_dp: dy,
    }
}

/// Involute at radius R: half-angle `θ(R) = θ_b − inv α_R`, `x = R sin θ`, `y = R cos θ`,
/// `dy/dR = cos θ + sin θ tan α_R` (using `dθ/dR = −tan α_R / R`).
pub fn involute_point(gear: &GearGeometry, radius_m: f64) -> ProfilePoint {
    let c = (gear.base_radius_m / radius_m).min(1.0);
    let alpha_r = libm::acos(c);
    let theta = gear.involute_half_angle(radius_m);
    let (st, ct) = (libm::sin(theta), libm::cos(theta));
    ProfilePoint {
        x_m: radius_m * st,
        y_m: radius_m * ct,
        dy_dp: ct + st * libm::tan(alpha_r),
    }
}

/// Load angle β at contact radius R on the involute: the angle between the contact
/// force (along the line of action, tangent to the base circle) and the tooth section,
/// `β = α_R − θ(R)` with `α_R = arccos(r_b/R)`. The force line crosses the centreline at
/// `y = r_b / cos β`.
pub fn load_angle(gear: &GearGeometry, radius_m: f64) -> f64 {
    let c = (gear.base_radius_m / radius_m).min(1.0);
    libm::acos(c) - gear.involute_half_angle(radius_m)
}

/// Compliances of one tooth for a unit normal load at one contact point, m/N.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ToothCompliance {
    /// 1/k_b, Eq. 11.
    pub bending: f64,
    /// 1/k_s, Eq. 12.
    pub shear: f64,
    /// 1/k_a, Eq. 13.
    pub axial: f64,
    /// 1/k_f, Eq. 15 (Sainsot).
    pub fillet: f64,
}

impl ToothCompliance {
    /// Sum of the four terms, m/N.
    pub fn total(&self) -> f64 {
        self.bending + self.shear + self.axial + self.fillet
    }
}

/// Geometric moments of the section from the root to some height:
/// `[∫ 3/(2x³) dy, ∫ ỹ 3/(2x³) dy, ∫ ỹ² 3/(2x³) dy, ∫ 1/(2x) dy]` (ỹ = y − y_root),
/// so that `∫ dy/(E I) = m0 / (E L)` etc.
type Moments = [f64; 4];

fn moments_integrand(p: ProfilePoint, y_root: f64, w: f64) -> Moments {
    let yt = p.y_m - y_root;
    let inv_x = 1.0 / p.x_m;
    let b = 1.5 * inv_x * inv_x * inv_x * p.dy_dp * w;
    [b, b * yt, b * yt * yt, 0.5 * inv_x * p.dy_dp * w]
}

fn add(a: &mut Moments, b: Moments) {
    for i in 0..4 {
        a[i] += b[i];
    }
}

/// One tooth, planned once: the profile's moment tables and its foundation.
#[derive(Debug, Clone)]
pub struct ToothModel {
    gear: GearGeometry,
    y_root: f64,
    r0: f64,
    dr: f64,
    /// Cumulative moments from the root to the involute node k (node 0 = form radius).
    cumulative: Vec<Moments>,
    /// Sainsot's fillet-foundation term for this gear.
    pub foundation: SainsotFoundation,
}

impl ToothModel {
    /// Tabulate the tooth of `pair.gears[index]`.
    pub fn new(pair: &PairGeometry, index: usize) -> Self {
        let gear = pair.gears[index].clone();
        let alpha = pair.pressure_angle_rad;
        let root = trochoid_point(&gear, -std::f64::consts::FRAC_PI_2);
        let y_root = root.y_m;
        // Transition curve: ψ from −π/2 (root) to −α (form radius).
        let mut acc: Moments = [0.0; 4];
        let (p0, p1) = (-std::f64::consts::FRAC_PI_2, -alpha);
        let hp = (p1 - p0) / TROCHOID_PANELS as f64;
        for k in 0..TROCHOID_PANELS {
            let mid = p0 + (k as f64 + 0.5) * hp;
            for j in 0..8 {
                let p = trochoid_point(&gear, mid + 0.5 * hp * GL_X[j]);
                add(&mut acc, moments_integrand(p, y_root, 0.5 * hp * GL_W[j]));
            }
        }
        // Involute from the form radius to the tip.
        let r0 = gear.form_radius_m;
        let dr = (gear.tip_radius_m - r0) / INVOLUTE_PANELS as f64;
        let mut cumulative = Vec::with_capacity(INVOLUTE_PANELS + 1);
        cumulative.push(acc);
        for k in 0..INVOLUTE_PANELS {
            let a = r0 + k as f64 * dr;
            add(&mut acc, involute_moments(&gear, a, a + dr, y_root));
            cumulative.push(acc);
        }
        let foundation = SainsotFoundation::new(&gear);
        Self {
            gear,
            y_root,
            r0,
            dr,
            cumulative,
            foundation,
        }
    }

    /// The gear this tooth belongs to.
    pub fn gear(&self) -> &GearGeometry {
        &self.gear
    }

    /// Height of the root section (where the fillet meets the root circle), m.
    pub fn root_height_m(&self) -> f64 {
        self.y_root
    }

    /// Moments from the root to contact radius `radius_m` on the involute.
    fn moments_to(&self, radius_m: f64) -> Moments {
        let t = ((radius_m - self.r0) / self.dr).floor();
        let k = (t.max(0.0) as usize).min(INVOLUTE_PANELS - 1);
        let a = self.r0 + k as f64 * self.dr;
        let mut m = self.cumulative[k];
        add(
            &mut m,
            involute_moments(&self.gear, a, radius_m, self.y_root),
        );
        m
    }

    /// Compliances for a unit normal load at contact radius `radius_m` (Eqs. 11-13, 15),
    /// m/N, for Young's modulus `e`, shear modulus `g` and face width `width`.
    pub fn compliance(&self, radius_m: f64, e: f64, g: f64, width: f64) -> ToothCompliance {
        let beta = load_angle(&self.gear, radius_m);
        let (s, c) = (libm::sin(beta), libm::cos(beta));
        let p = involute_point(&self.gear, radius_m);
        let [m0, m1, m2, ma] = self.moments_to(radius_m);
        // Eq. 11 with M(ỹ) = D − c ỹ, D = c ỹ_β − x_β s.
        let d = c * (p.y_m - self.y_root) - p.x_m * s;
        let bend = (d * d * m0 - 2.0 * d * c * m1 + c * c * m2).max(0.0);
        let el = e * width;
        ToothCompliance {
            bending: bend / el,
            shear: SHEAR_FACTOR * c * c * ma / (g * width),
            axial: s * s * ma / el,
            fillet: self.foundation.compliance(beta, e, width),
        }
    }
}

/// Moments over the involute between radii a and b (8-point Gauss-Legendre).
fn involute_moments(gear: &GearGeometry, a: f64, b: f64, y_root: f64) -> Moments {
    let mut m = [0.0; 4];
    let h = 0.5 * (b - a);
    if h == 0.0 {
        return m;
    }
    let mid = 0.5 * (a + b);
    for j in 0..8 {
        let p = involute_point(gear, mid + h * GL_X[j]);
        add(&mut m, moments_integrand(p, y_root, h * GL_W[j]));
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gear::geometry::GearPairGeometry;

    #[test]
    fn trochoid_meets_root_circle_and_involute() {
        for geom in [
            GearPairGeometry::table1(),
            GearPairGeometry::standard([20, 20], 0.002, 0.02),
            GearPairGeometry::standard([60, 90], 0.002, 0.02),
        ] {
            let pair = geom.validate().unwrap();
            for (i, gear) in pair.gears.iter().enumerate() {
                let root = trochoid_point(gear, -std::f64::consts::FRAC_PI_2);
                let rr = root.x_m.hypot(root.y_m);
                assert!(
                    (rr - gear.root_radius_m).abs() < 1e-12,
                    "gear {i} root radius"
                );
                let ang = root.x_m.atan2(root.y_m);
                assert!((ang - gear.root_half_angle_rad).abs() < 1e-12, "θ_f");
                let end = trochoid_point(gear, -pair.pressure_angle_rad);
                let re = end.x_m.hypot(end.y_m);
                assert!((re - gear.form_radius_m).abs() < 1e-10, "form radius");
                let inv = involute_point(gear, re);
                assert!((inv.x_m - end.x_m).abs() < 1e-10, "joins the involute");
                assert!((inv.y_m - end.y_m).abs() < 1e-10);
                // The fillet rises monotonically from the root.
                let n = 200;
                let mut last = root.y_m;
                for k in 1..=n {
                    let psi = -std::f64::consts::FRAC_PI_2
                        + (std::f64::consts::FRAC_PI_2 - pair.pressure_angle_rad) * k as f64
                            / n as f64;
                    let p = trochoid_point(gear, psi);
                    assert!(p.y_m >= last - 1e-15);
                    last = p.y_m;
                }
            }
        }
    }

    #[test]
    fn trochoid_derivative_matches_finite_difference() {
        let pair = GearPairGeometry::table1().validate().unwrap();
        let gear = &pair.gears[0];
        for psi in [-1.5, -1.2, -0.8, -0.4] {
            let h = 1e-6;
            let fd =
                (trochoid_point(gear, psi + h).y_m - trochoid_point(gear, psi - h).y_m) / (2.0 * h);
            let an = trochoid_point(gear, psi).dy_dp;
            assert!((fd - an).abs() < 1e-6 * an.abs().max(1e-6), "{fd} vs {an}");
        }
        for r in [0.0412, 0.044, 0.047] {
            let h = 1e-8;
            let fd =
                (involute_point(gear, r + h).y_m - involute_point(gear, r - h).y_m) / (2.0 * h);
            assert!((fd - involute_point(gear, r).dy_dp).abs() < 1e-6);
        }
    }

    #[test]
    fn tabulated_moments_are_converged() {
        // Compare the tabulated evaluation with a much finer direct quadrature.
        let pair = GearPairGeometry::table1().validate().unwrap();
        let tooth = ToothModel::new(&pair, 0);
        let gear = tooth.gear();
        let r = 0.0455;
        let fine = {
            let mut acc = [0.0; 4];
            let n = 2000;
            let (p0, p1) = (-std::f64::consts::FRAC_PI_2, -pair.pressure_angle_rad);
            for k in 0..n {
                let a = p0 + (p1 - p0) * k as f64 / n as f64;
                let b = p0 + (p1 - p0) * (k + 1) as f64 / n as f64;
                for j in 0..8 {
                    let p = trochoid_point(gear, 0.5 * (a + b) + 0.5 * (b - a) * GL_X[j]);
                    add(
                        &mut acc,
                        moments_integrand(p, tooth.root_height_m(), 0.5 * (b - a) * GL_W[j]),
                    );
                }
            }
            let r0 = gear.form_radius_m;
            for k in 0..n {
                let a = r0 + (r - r0) * k as f64 / n as f64;
                let b = r0 + (r - r0) * (k + 1) as f64 / n as f64;
                add(
                    &mut acc,
                    involute_moments(gear, a, b, tooth.root_height_m()),
                );
            }
            acc
        };
        let tab = tooth.moments_to(r);
        for i in 0..4 {
            assert!(
                (tab[i] - fine[i]).abs() < 1e-10 * fine[i].abs(),
                "moment {i}"
            );
        }
    }
}
