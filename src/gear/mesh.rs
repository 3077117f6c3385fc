//! Mesh stiffness over one mesh period: single-pair stiffness along the path of contact
//! (Eqs. 14, 16-17) and the parallel sum over every pair in contact (Eq. 18).
//!
//! The pinion angle θ runs over one mesh period `[0, 2π/z1)`; θ = 0 is the instant a pair
//! enters contact at the start of the path, `s_A`. Pair k (k = 0 the pair that entered
//! last) then touches at `s_k(θ) = s_A + r_b1 θ + k p_b` while `s_k ≤ s_E`. Any number of
//! pairs is handled: `⌈ε⌉` slots, of which ⌊ε⌋ or ⌈ε⌉ are in contact at any instant.

use super::geometry::PairGeometry;
use super::tooth::{ToothCompliance, ToothModel};

/// Hertzian contact compliance of Eq. 14, `1/k_h = 4 (1 − ν²) / (π E L)`, m/N.
pub fn hertz_compliance(youngs_modulus_pa: f64, poisson_ratio: f64, face_width_m: f64) -> f64 {
    4.0 * (1.0 - poisson_ratio * poisson_ratio)
        / (std::f64::consts::PI * youngs_modulus_pa * face_width_m)
}

/// The compliances of one tooth pair at one contact point (Eq. 16), m/N.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PairCompliance {
    /// 1/k_h.
    pub hertz: f64,
    /// Pinion tooth terms.
    pub pinion: ToothCompliance,
    /// Gear tooth terms.
    pub gear: ToothCompliance,
}

impl PairCompliance {
    /// Eq. 17: the single-pair stiffness `k_s = 1 / Σ compliances`, N/m.
    pub fn stiffness(&self) -> f64 {
        1.0 / (self.hertz + self.pinion.total() + self.gear.total())
    }
}

/// Stiffness of a gear pair, planned once: both teeth tabulated.
#[derive(Debug, Clone)]
pub struct MeshStiffnessModel {
    /// The pair's geometry.
    pub pair: PairGeometry,
    teeth: [ToothModel; 2],
    hertz: f64,
    shear_modulus_pa: f64,
}

/// Stiffness over one mesh period, sampled uniformly in pinion angle.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MeshPeriodSamples {
    /// Pinion angle from the start of the period, rad.
    pub pinion_angle_rad: Vec<f64>,
    /// Number of pairs in contact.
    pub pairs_in_contact: Vec<usize>,
    /// Total mesh stiffness (Eq. 18), N/m.
    pub total_n_per_m: Vec<f64>,
    /// `[pair][sample]` stiffness of each pair slot, 0 when out of contact, N/m.
    pub per_pair_n_per_m: Vec<Vec<f64>>,
}

impl MeshStiffnessModel {
    /// Plan the model for a validated pair.
    pub fn new(pair: &PairGeometry) -> Self {
        let teeth = [ToothModel::new(pair, 0), ToothModel::new(pair, 1)];
        let e = pair.youngs_modulus_pa;
        Self {
            hertz: hertz_compliance(e, pair.poisson_ratio, pair.face_width_m),
            shear_modulus_pa: e / (2.0 * (1.0 + pair.poisson_ratio)),
            pair: pair.clone(),
            teeth,
        }
    }

    /// Tooth models `[pinion, gear]`.
    pub fn teeth(&self) -> &[ToothModel; 2] {
        &self.teeth
    }

    /// Warnings raised while planning (Sainsot clamping).
    pub fn warnings(&self) -> Vec<String> {
        self.teeth
            .iter()
            .flat_map(|t| t.foundation.warnings.iter().cloned())
            .collect()
    }

    /// All compliance terms for a contact at path coordinate `s_m` (distance from N1 along
    /// the line of action, within `[s_A, s_E]`).
    pub fn pair_compliance(&self, s_m: f64) -> PairCompliance {
        let [r1, r2] = self.pair.contact_radii(s_m);
        let (e, g, l) = (
            self.pair.youngs_modulus_pa,
            self.shear_modulus_pa,
            self.pair.face_width_m,
        );
        PairCompliance {
            hertz: self.hertz,
            pinion: self.teeth[0].compliance(r1, e, g, l),
            gear: self.teeth[1].compliance(r2, e, g, l),
        }
    }

    /// Eq. 17 at path coordinate `s_m`, N/m.
    pub fn pair_stiffness(&self, s_m: f64) -> f64 {
        self.pair_compliance(s_m).stiffness()
    }

    /// Eq. 18 over one mesh period, `samples` uniform pinion angles from 0. A pair that
    /// leaves contact within half a sample spacing of a sample counts there for the share of
    /// the sample's cell it is still in contact (its stiffness at the end of contact times
    /// that share), so the samples, and the Fourier fit of them, move continuously with the
    /// geometry instead of jumping as the end of contact crosses a sample. The count of pairs
    /// in contact is the sample's own.
    pub fn sample_period(&self, samples: usize) -> MeshPeriodSamples {
        let p = &self.pair;
        let slots = p.max_pairs();
        let rb1 = p.gears[0].base_radius_m;
        let period = p.mesh_period_rad();
        let tol = 1e-12 * p.base_pitch_m;
        let cell = rb1 * period / samples as f64;
        let mut out = MeshPeriodSamples {
            pinion_angle_rad: Vec::with_capacity(samples),
            pairs_in_contact: Vec::with_capacity(samples),
            total_n_per_m: Vec::with_capacity(samples),
            per_pair_n_per_m: vec![vec![0.0; samples]; slots],
        };
        for n in 0..samples {
            let theta = period * n as f64 / samples as f64;
            let mut total = 0.0;
            let mut count = 0;
            // One slot more than the pairs: the pair that has just left contact.
            for k in 0..=slots {
                let s = p.path_start_m + rb1 * theta + k as f64 * p.base_pitch_m;
                let share = ((p.path_end_m - s) / cell + 0.5).clamp(0.0, 1.0);
                if share > 0.0 {
                    let k_pair = share * self.pair_stiffness(s.min(p.path_end_m));
                    if let Some(slot) = out.per_pair_n_per_m.get_mut(k) {
                        slot[n] = k_pair;
                    }
                    total += k_pair;
                }
                if s <= p.path_end_m + tol && k < slots {
                    count += 1;
                }
            }
            out.pinion_angle_rad.push(theta);
            out.pairs_in_contact.push(count);
            out.total_n_per_m.push(total);
        }
        out
    }
}
