//! Evidence for the TVMS-from-geometry module (`src/gear`): its stiffness against the paper's
//! Tables 1 and 2 and against the ISO 6336-1 stiffness band.
//!
//! Measured for the paper's Table 1 pair (`GearPairGeometry::table1()`: c* = 0.25,
//! ρ* = 0.30, E = 206 GPa, ν = 0.3, a' = 89.7 mm), 360 samples, order 8:
//! - contact ratio ε = 2.1027 (Table 1: 2.10);
//! - k0 = 5.4421e8 N/m against Table 2's 5.589e8 N/m: deviation −2.63 %
//!   (−1.469e7 N/m); asserted within ±10 % below;
//! - fit rms 3.00 % of k0 (max 15.4 %, at the jumps), three-pair share 0.1028 vs
//!   ε − 2 = 0.1027;
//! - ISO 6336-1 band: c'·b = 2.66e8 N/m, c_γα·b = 4.86e8 N/m (k0 / c_γα b = 1.12);
//! - the fitted harmonics follow Table 2's in sign and size (the whole series is within
//!   2 % rms of Table 2's, asserted < 5 %).

use hcrg::gear::mesh::MeshStiffnessModel;
use hcrg::gear::series::{MeshStiffnessSeries, TABLE2_K0_N_PER_M};
use hcrg::gear::*;
use proptest::prelude::*;
use std::f64::consts::PI;

/// Share of the period spent with `n` pairs in contact.
fn share(report: &TvmsReport, n: usize) -> f64 {
    let c = &report.curve.pairs_in_contact;
    c.iter().filter(|&&p| p == n).count() as f64 / c.len() as f64
}

/// Number of changes of the pair count around the (cyclic) period.
fn transitions(report: &TvmsReport) -> usize {
    let c = &report.curve.pairs_in_contact;
    (0..c.len())
        .filter(|&i| c[i] != c[(i + 1) % c.len()])
        .count()
}

fn rms_relative(a: &[f64], b: &[f64], scale: f64) -> f64 {
    let s: f64 = a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum();
    (s / a.len() as f64).sqrt() / scale
}

#[test]
fn table1_contact_ratio_and_pair_alternation() {
    let r = compute_tvms(&GearPairGeometry::table1(), 3600, 8).unwrap();
    assert!(
        (2.08..=2.12).contains(&r.contact_ratio),
        "ε = {}",
        r.contact_ratio
    );
    assert_eq!((r.pairs_min, r.pairs_max), (2, 3));
    // One three-pair stretch per period: 2 -> 3 -> 2.
    assert_eq!(transitions(&r), 2);
    let three = share(&r, 3);
    let expected = r.contact_ratio - 2.0;
    assert!(
        (three - expected).abs() <= 0.01 * expected,
        "three-pair share {three} vs ε − 2 = {expected}"
    );
    // The reported shares agree with the curve.
    let reported: f64 = r.pairs_share.iter().find(|s| s.0 == 3).unwrap().1;
    assert_eq!(reported, three);
    // The one warning: x1 = −0.1 < x2 = 0, outside ISO 6336-1 q''s stated condition x1 ≥ x2.
    assert_eq!(r.warnings.len(), 1, "{:?}", r.warnings);
    assert!(r.warnings[0].contains("x1 ≥ x2"), "{:?}", r.warnings);
}

#[test]
fn table1_mean_stiffness_against_table2() {
    let r = compute_tvms(&GearPairGeometry::table1(), 360, 8).unwrap();
    let dev = (r.k0 - TABLE2_K0_N_PER_M) / TABLE2_K0_N_PER_M;
    println!(
        "k0 = {:.6e} N/m, Table 2 = {:.4e}, deviation = {:+.3} %",
        r.k0,
        TABLE2_K0_N_PER_M,
        100.0 * dev
    );
    assert!(dev.abs() < 0.10, "k0 deviation {:.2} %", 100.0 * dev);
    // k0 is the mean of the computed curve and the series' constant term.
    let mean = r.curve.total_n_per_m.iter().sum::<f64>() / r.curve.total_n_per_m.len() as f64;
    assert!((mean - r.k0).abs() < 1e-9 * r.k0);
    assert_eq!(r.series.k0_n_per_m, r.k0);
    // The whole fitted series is close to Table 2's, not only its mean.
    let t2 = MeshStiffnessSeries::table2();
    let n = 720;
    let ours: Vec<f64> = (0..n)
        .map(|i| r.series.stiffness_at(2.0 * PI * i as f64 / n as f64))
        .collect();
    let theirs: Vec<f64> = (0..n)
        .map(|i| t2.stiffness_at(2.0 * PI * i as f64 / n as f64))
        .collect();
    let d = rms_relative(&ours, &theirs, TABLE2_K0_N_PER_M);
    println!("rms(series − Table 2 series) = {:.3} % of k0", 100.0 * d);
    assert!(d < 0.05, "series differs from Table 2 by {d}");
}

#[test]
fn fitted_series_reproduces_curve_to_reported_error() {
    for order in [1usize, 4, 8, 20] {
        let r = compute_tvms(&GearPairGeometry::table1(), 360, order).unwrap();
        assert_eq!(r.harmonics.len(), order);
        let curve = &r.curve;
        // The reconstruction is the series evaluated at the sample phases.
        for (i, f) in curve.fourier_n_per_m.iter().enumerate() {
            let phase = 2.0 * PI * i as f64 / curve.fourier_n_per_m.len() as f64;
            assert!((r.series.stiffness_at(phase) - f).abs() < 1e-6 * r.k0);
        }
        let rms = rms_relative(&curve.fourier_n_per_m, &curve.total_n_per_m, r.k0);
        assert!(
            (rms - r.fit_rms_relative).abs() < 1e-12,
            "{rms} vs {}",
            r.fit_rms_relative
        );
        if order == 8 {
            println!("order 8: fit rms = {:.3} % of k0", 100.0 * rms);
            assert!(rms < 0.05);
        }
    }
    // Higher order fits the jumps better.
    let e8 = compute_tvms(&GearPairGeometry::table1(), 360, 8).unwrap();
    let e30 = compute_tvms(&GearPairGeometry::table1(), 360, 30).unwrap();
    assert!(e30.fit_rms_relative < e8.fit_rms_relative);
}

#[test]
fn curve_is_consistent() {
    let r = compute_tvms(&GearPairGeometry::table1(), 360, 8).unwrap();
    let c = &r.curve;
    assert_eq!(c.pinion_angle_deg.len(), 360);
    assert!((c.pinion_angle_deg[1] - 360.0 / 29.0 / 360.0).abs() < 1e-12);
    assert_eq!(c.per_pair_n_per_m.len(), 3);
    for i in 0..360 {
        let sum: f64 = c.per_pair_n_per_m.iter().map(|p| p[i]).sum();
        assert!((sum - c.total_n_per_m[i]).abs() < 1e-6);
        // The pairs in contact carry stiffness; so may the one that left contact within half
        // a sample (its share of the sample's cell).
        let n = c.per_pair_n_per_m.iter().filter(|p| p[i] > 0.0).count();
        assert!(
            n == c.pairs_in_contact[i] || n == c.pairs_in_contact[i] + 1,
            "sample {i}: {n} pairs carry stiffness, {} in contact",
            c.pairs_in_contact[i]
        );
    }
    // Each pair's stiffness is continuous from one slot to the next (pair k at the end of
    // the period is pair k+1 at its start).
    for k in 0..2 {
        let a = c.per_pair_n_per_m[k][359];
        let b = c.per_pair_n_per_m[k + 1][0];
        assert!((a - b).abs() < 0.01 * b, "slot {k}: {a} vs {b}");
    }
    // A single pair is stiffest near the middle of its path.
    let model = MeshStiffnessModel::new(&GearPairGeometry::table1().validate().unwrap());
    let p = &model.pair;
    let mid = model.pair_stiffness(0.5 * (p.path_start_m + p.path_end_m));
    assert!(mid > model.pair_stiffness(p.path_start_m));
    assert!(mid > model.pair_stiffness(p.path_end_m));
}

#[test]
fn ordinary_pair_alternates_one_two() {
    let g = GearPairGeometry::standard([20, 20], 0.002, 0.02);
    let r = compute_tvms(&g, 3600, 8).unwrap();
    assert!(
        r.contact_ratio > 1.0 && r.contact_ratio < 2.0,
        "{}",
        r.contact_ratio
    );
    assert_eq!((r.pairs_min, r.pairs_max), (1, 2));
    assert_eq!(transitions(&r), 2);
    let two = share(&r, 2);
    let expected = r.contact_ratio - 1.0;
    assert!((two - expected).abs() <= 0.01 * expected);
    // θ_f = 0.15 rad for z = 20 lies outside Sainsot's range: clamped, with a warning.
    assert!(r.warnings.iter().any(|w| w.contains("theta_f")));
}

#[test]
fn more_than_three_pairs_are_summed() {
    // A very high contact ratio spur pair (ε ≈ 3.2): 3 <-> 4 pairs.
    let mut g = GearPairGeometry::standard([80, 80], 0.001, 0.01);
    g.pressure_angle_deg = 15.0;
    g.addendum_coefficient = 1.5;
    g.rack_tip_radius_coefficient = 0.2;
    let r = compute_tvms(&g, 3600, 8).unwrap();
    assert!(r.contact_ratio > 3.0, "{}", r.contact_ratio);
    assert_eq!((r.pairs_min, r.pairs_max), (3, 4));
    assert_eq!(r.curve.per_pair_n_per_m.len(), 4);
    let four = share(&r, 4);
    let expected = r.contact_ratio - 3.0;
    assert!((four - expected).abs() <= 0.01 * expected);
}

#[test]
fn stiffness_scales_linearly_with_face_width_and_modulus() {
    let base = GearPairGeometry::table1();
    let r0 = compute_tvms(&base, 360, 8).unwrap();
    let mut wide = base.clone();
    wide.face_width_m *= 2.0;
    let rw = compute_tvms(&wide, 360, 8).unwrap();
    let mut stiff = base.clone();
    stiff.youngs_modulus_pa *= 1.5;
    let re = compute_tvms(&stiff, 360, 8).unwrap();
    for i in 0..360 {
        let k = r0.curve.total_n_per_m[i];
        assert!((rw.curve.total_n_per_m[i] / k - 2.0).abs() < 1e-12);
        assert!((re.curve.total_n_per_m[i] / k - 1.5).abs() < 1e-12);
    }
    assert!((rw.k0 / r0.k0 - 2.0).abs() < 1e-12);
    assert!((re.k0 / r0.k0 - 1.5).abs() < 1e-12);
    // A different Poisson ratio changes it (the test can tell the terms apart).
    let mut nu = base.clone();
    nu.poisson_ratio = 0.25;
    assert!(compute_tvms(&nu, 360, 8).unwrap().k0 > r0.k0);
}

#[test]
fn mean_stiffness_within_iso_band() {
    for g in [
        GearPairGeometry::table1(),
        GearPairGeometry::standard([20, 20], 0.002, 0.02),
    ] {
        let r = compute_tvms(&g, 360, 8).unwrap();
        let ratio = r.k0 / r.iso_mesh_stiffness_n_per_m;
        println!(
            "z = {:?}: k0 = {:.4e}, ISO c'b = {:.4e}, c_γα b = {:.4e}, ratio {ratio:.3}",
            g.teeth, r.k0, r.iso_single_pair_stiffness_n_per_m, r.iso_mesh_stiffness_n_per_m
        );
        assert!((0.5..2.0).contains(&ratio), "k0 / (c_γα b) = {ratio}");
        assert!(r.iso_single_pair_stiffness_n_per_m < r.iso_mesh_stiffness_n_per_m);
    }
    // ISO figures for Table 1 by hand: q' = 0.062002, c'_th = 16.128, C_M C_R C_B = 0.66.
    let r = compute_tvms(&GearPairGeometry::table1(), 360, 8).unwrap();
    let c1 = 0.8 * 0.825 / 0.062_002_5;
    assert!((r.iso_single_pair_stiffness_n_per_m / (c1 * 0.025e9) - 1.0).abs() < 1e-3);
}

fn err_of(g: &GearPairGeometry) -> String {
    compute_tvms(g, 360, 8).unwrap_err().to_string()
}

#[test]
fn bad_geometry_is_a_clear_error() {
    let t1 = GearPairGeometry::table1();

    let mut g = t1.clone();
    g.teeth[0] = 4;
    let e = err_of(&g);
    assert!(e.contains("z1") && e.contains("too few"), "{e}");

    let mut g = GearPairGeometry::standard([12, 40], 0.002, 0.02);
    g.hub_bore_radius_m = [0.003, 0.01];
    let e = err_of(&g);
    assert!(e.contains("z1") && e.contains("undercut"), "{e}");
    assert!(matches!(
        g.validate().unwrap_err(),
        GeometryError::Undercut { .. }
    ));

    let mut g = t1.clone();
    g.module_m = f64::NAN;
    let e = err_of(&g);
    assert!(e.contains("module_m") && e.contains("finite"), "{e}");

    let mut g = t1.clone();
    g.center_distance_m = Some(0.0895);
    let e = err_of(&g);
    assert!(e.contains("center_distance_m"), "{e}");

    let mut g = t1.clone();
    // Large positive shifts at the zero-backlash distance without tip shortening leave
    // less clearance than c* m: the tips reach the mating roots.
    g.tip_clearance_coefficient = 0.01;
    g.profile_shift = [0.5, 0.5];
    g.center_distance_m = None;
    let v = g.validate().unwrap_err();
    assert!(matches!(v, GeometryError::TipClash { .. }), "{v}");
    assert!(v.to_string().contains("clash"));

    let mut g = GearPairGeometry::standard([20, 20], 0.002, 0.02);
    g.addendum_coefficient = 0.5;
    let v = g.validate().unwrap_err();
    assert!(
        matches!(v, GeometryError::ContactRatioBelowOne { .. }),
        "{v}"
    );
    assert!(v.to_string().contains("contact ratio"));

    let mut g = t1.clone();
    g.rack_tip_radius_coefficient = 0.38;
    assert!(err_of(&g).contains("rack_tip_radius_coefficient"));

    let mut g = t1.clone();
    g.hub_bore_radius_m[1] = 0.05;
    assert!(err_of(&g).contains("hub_bore_radius_m[1]"));

    let mut g = t1.clone();
    g.poisson_ratio = 0.7;
    assert!(err_of(&g).contains("poisson_ratio"));

    // Sampling inputs.
    let e = compute_tvms(&t1, 360, 180).unwrap_err().to_string();
    assert!(e.contains("order"), "{e}");
    let e = compute_tvms(&t1, 2, 0).unwrap_err().to_string();
    assert!(e.contains("samples"), "{e}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, failure_persistence: None, ..ProptestConfig::default() })]
    #[test]
    fn random_valid_geometries_give_finite_positive_stiffness(
        z1 in 18u32..60,
        dz in 0u32..60,
        module_mm in 1.0f64..6.0,
        alpha in 17.5f64..25.0,
        ha in 0.8f64..1.3,
        x1 in -0.2f64..0.5,
        x2 in -0.2f64..0.5,
        width_mm in 5.0f64..60.0,
        bore in 0.2f64..0.6,
        rho in 0.05f64..0.3,
    ) {
        let z2 = z1 + dz;
        let m = module_mm * 1e-3;
        let root = |z: u32, x: f64| m * (z as f64 / 2.0 - (ha + 0.25 - x));
        let g = GearPairGeometry {
            teeth: [z1, z2],
            module_m: m,
            pressure_angle_deg: alpha,
            addendum_coefficient: ha,
            tip_clearance_coefficient: 0.25,
            rack_tip_radius_coefficient: rho,
            profile_shift: [x1, x2],
            face_width_m: width_mm * 1e-3,
            hub_bore_radius_m: [bore * root(z1, x1), bore * root(z2, x2)],
            youngs_modulus_pa: 2.06e11,
            poisson_ratio: 0.3,
            center_distance_m: None,
        };
        match compute_tvms(&g, 180, 8) {
            Ok(r) => {
                prop_assert!(r.pairs_min >= 1);
                prop_assert!(r.pairs_max <= r.pairs_min + 1);
                prop_assert!(r.contact_ratio >= 1.0);
                prop_assert!(r.k0.is_finite() && r.k0 > 0.0);
                prop_assert!(r.fit_rms_relative.is_finite());
                for k in &r.curve.total_n_per_m {
                    prop_assert!(k.is_finite() && *k > 0.0);
                }
                for pair in &r.curve.per_pair_n_per_m {
                    prop_assert!(pair.iter().all(|k| k.is_finite() && *k >= 0.0));
                }
                let ratio = r.k0 / r.iso_mesh_stiffness_n_per_m;
                prop_assert!(ratio > 0.3 && ratio < 3.0, "k0/ISO = {}", ratio);
            }
            // Invalid draws (e.g. a rack fillet too large for a tall tooth) must say why.
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
    }
}

/// The sampled TVMS moves continuously with the geometry: over addendum steps of 1e-5 (the
/// end of contact crosses a sample about every 2e-3), no step changes k_0 or a harmonic by
/// more than a few times the median step (a sample switching in or out of contact would
/// jump by about a pair's stiffness / 360, hundreds of times more).
#[test]
fn the_tvms_moves_continuously_with_the_addendum() {
    let at = |a: f64| {
        let mut g = GearPairGeometry::table1();
        g.addendum_coefficient = a;
        let r = compute_tvms(&g, 360, 8).unwrap();
        let mut v = vec![r.k0];
        v.extend(r.harmonics.iter().flat_map(|h| *h));
        v
    };
    let series: Vec<Vec<f64>> = (0..=400).map(|i| at(1.0 + 1e-5 * i as f64)).collect();
    for c in 0..series[0].len() {
        let mut steps: Vec<f64> = series
            .windows(2)
            .map(|w| (w[1][c] - w[0][c]).abs())
            .collect();
        let largest = steps.iter().cloned().fold(0.0, f64::max);
        steps.sort_by(f64::total_cmp);
        let median = steps[steps.len() / 2];
        assert!(
            largest < 5.0 * median + 1e-9 * series[0][0],
            "coefficient {c}: largest step {largest}, median {median}"
        );
    }
}
