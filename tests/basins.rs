//! Basins of attraction (`analysis::basins`): the recurrence labels equal the full transient's,
//! two period-1 orbits share the plane inside the jump range and one takes it all outside and
//! in the linear limit,
//! the rest start lands where a plain analysis from rest does, kicks and the saddle, fractions
//! along Ω, and the numbering that shards and the whole plane share.

use hcrg::analysis::basins::{
    self, classify_start, label_starts, number_attractors, same_attractor, sample_starts,
    FractionSpec, Outcome, Plane, Recogniser, RowAttractor, Span,
};
use hcrg::analysis::classify::Motion;
use hcrg::analysis::point::analyse;
use hcrg::analysis::sweep::SweepParam;
use hcrg::analysis::Window;
use hcrg::model::{Controls, GearPairParams, GearSystem, REST};

fn at(omega: f64) -> (GearPairParams, Controls, Window, GearSystem) {
    let params = GearPairParams::default();
    let controls = Controls {
        omega,
        ..Controls::default()
    };
    let window = Window::default();
    let sys = GearSystem::from_controls(&params, &controls, 256).unwrap();
    (params, controls, window, sys)
}

/// The default box of `hcrg basins` at `n` × `n` starts.
fn plane(n: usize) -> Plane {
    Plane {
        u: Span {
            from: -5.0,
            to: 15.0,
            count: n,
        },
        du: Span {
            from: -10.0,
            to: 10.0,
            count: n,
        },
    }
}

fn recogniser(sys: &GearSystem, window: &Window) -> Recogniser {
    let seeds = basins::seed_starts(&plane(2), basins::SEED_GRID);
    let cat = basins::catalogue(sys, window, &seeds);
    Recogniser::new(sys, cat, &[], window.transient_periods as usize)
}

/// 200 random starts of the box at Ω = 0.95 (two coexisting orbits) and 100 at Ω = 0.905
/// (just above the fold at 0.9027, where the large orbit's basin is thin): each start stopped
/// by recurrence lands on the attractor its full transient and classification reach.
#[test]
fn recurrence_labels_equal_the_full_transient_labels_for_random_starts() {
    for (omega, count, seed) in [(0.95, 200, 7), (0.905, 100, 11)] {
        let (_, _, window, sys) = at(omega);
        let rec = recogniser(&sys, &window);
        assert_eq!(rec.catalogue.len(), 2, "Ω = {omega}: {:?}", rec.catalogue);
        let starts = sample_starts(&plane(2), count, seed);
        let fast = label_starts(&sys, &window, &rec, &starts);
        let mut seen = [0usize; 2];
        for (s, f) in starts.iter().zip(&fast) {
            let full = classify_start(&sys, &window, &rec.catalogue, s);
            assert_eq!(*f, full, "Ω = {omega}, start u0 = {}, du0 = {}", s[2], s[5]);
            if let Outcome::Known(i) = f {
                seen[*i] += 1;
            }
        }
        assert!(seen.iter().all(|n| *n > 0), "Ω = {omega}: {seen:?}");
    }
}

/// Points of each capture region, on its boundary V = c (where it is least sure) and inside,
/// along directions the region was not built from: every one reaches the region's orbit by its
/// full transient and classification. At Ω = 0.905 (near the fold, a thin basin), 0.95 and
/// 1.0 (near the other fold), with the saddle among the other orbit points as `hcrg basins`
/// has it.
#[test]
fn every_start_in_a_capture_region_reaches_its_orbit_by_the_full_transient() {
    let mut rng = basins::SplitMix64::new(5);
    let mut checked = 0;
    for omega in [0.905, 0.95, 1.0] {
        let (params, base, window, sys) = at(omega);
        let prepared = basins::prepare(&params, &base, &window, &plane(2)).unwrap();
        let rec = &prepared.recogniser;
        for (i, c) in rec.captures.iter().enumerate() {
            let Some(c) = c else { continue };
            let q = c.forms[0];
            let chol = q.cholesky().unwrap();
            let l_t_inv = chol.l().transpose().try_inverse().unwrap();
            for j in 0..24 {
                let z = nalgebra::Vector6::from_fn(|_, _| rng.unit() - 0.5);
                let r = if j % 2 == 0 { 1.0 } else { rng.unit() };
                let d = l_t_inv * z.normalize() * (r * c.levels[0]).sqrt();
                let x: hcrg::model::State = std::array::from_fn(|k| c.points[0][k] + d[k]);
                let v = basins::form_value(&q, &c.points[0], &x);
                assert!(v <= c.levels[0] * (1.0 + 1e-9), "{v} > {}", c.levels[0]);
                let full = classify_start(&sys, &window, &rec.catalogue, &x);
                assert_eq!(
                    full,
                    Outcome::Known(i),
                    "Ω = {omega}, region {i}, point {x:?}"
                );
                checked += 1;
            }
        }
    }
    assert!(
        checked >= 4 * 24,
        "only {checked} points: too few capture regions"
    );
}

/// The capture regions only stop starts earlier: a 24 × 24 plane at Ω = 0.905 and at 0.95
/// labelled with them equals the plane labelled by the recognition tolerance alone.
#[test]
fn capture_regions_leave_every_label_of_a_plane_unchanged() {
    for omega in [0.905, 0.95] {
        let (params, base, window, sys) = at(omega);
        let p = plane(24);
        let prepared = basins::prepare(&params, &base, &window, &p).unwrap();
        let rec = &prepared.recogniser;
        assert!(rec.captures.iter().any(Option::is_some), "Ω = {omega}");
        let mut plain = rec.clone();
        plain.captures = vec![None; plain.captures.len()];
        let starts: Vec<hcrg::model::State> =
            p.du.values()
                .iter()
                .flat_map(|du| {
                    p.u.values()
                        .into_iter()
                        .map(move |u| basins::start_state(u, *du))
                })
                .collect();
        let fast = label_starts(&sys, &window, rec, &starts);
        let slow = label_starts(&sys, &window, &plain, &starts);
        assert_eq!(fast, slow, "Ω = {omega}");
    }
}

/// Inside the jump range (Ω = 0.95, between the folds at 0.9027 and 1.0008) two period-1
/// orbits coexist, the large tooth-separating one and the small one, both with a share of
/// the plane; each has a kick that sends it to the other, and the saddle lies between them.
#[test]
fn inside_the_jump_range_two_period_1_orbits_share_the_plane() {
    let (params, base, window, _) = at(0.95);
    let p = plane(12);
    let rows: Vec<usize> = (0..12).collect();
    let r = basins::solve_plane(&params, &base, &window, &p, &rows, |_| {}).unwrap();
    assert_eq!(r.catalogue.len(), 2);
    let (numbers, list) = number_attractors(
        &r.catalogue
            .iter()
            .enumerate()
            .map(|(i, a)| RowAttractor {
                catalogue: Some(i),
                motion: a.motion,
                u_min: a.u_min,
                u_max: a.u_max,
            })
            .collect::<Vec<_>>(),
        &r.starts,
    );
    assert_eq!(numbers.len(), 144);
    assert_eq!(list.len(), 2, "no attractor beyond the catalogue");
    for n in &list {
        assert_eq!(n.attractor.motion, Motion::Periodic(1));
        assert!(n.count > 0, "{list:?}");
    }
    let large = &r.catalogue[0];
    let small = &r.catalogue[1];
    assert!((large.u_min - 1.6057).abs() < 1e-3 && (large.u_max - 6.4783).abs() < 1e-3);
    assert!(small.u_min > 4.0 && small.u_max < 5.2, "{small:?}");
    for a in &r.catalogue {
        let k = a.kick.expect("a kick for each coexisting orbit");
        let radius = k.radius.expect("some kick leaves each orbit");
        assert!(radius > 0.0 && radius < 5.0, "{k:?}");
        assert!((k.du_shift.hypot(k.ddu_shift) - radius).abs() < 1e-9);
        assert!(k.velocity.unwrap() >= radius);
    }
    let saddle = r.saddle.expect("the saddle between the orbits");
    assert_eq!(saddle.period, 1);
    let (_, _, _, sys) = at(0.95);
    let o = hcrg::analysis::shooting::newton_orbit(&sys, &saddle.state, 1, 10).unwrap();
    assert!(o.floquet_moduli[0] > 1.0, "{:?}", o.floquet_moduli);
}

/// Outside the jump range (Ω = 0.85) one attractor takes every start, with no kick and no
/// saddle.
#[test]
fn outside_the_jump_range_one_attractor_takes_every_start() {
    let (params, base, window, _) = at(0.85);
    let p = plane(10);
    let rows: Vec<usize> = (0..10).collect();
    let r = basins::solve_plane(&params, &base, &window, &p, &rows, |_| {}).unwrap();
    assert_eq!(r.catalogue.len(), 1);
    assert!(r.starts.iter().all(|a| a.catalogue == Some(0)));
    assert_eq!(r.catalogue[0].motion, Motion::Periodic(1));
    assert!(r.catalogue[0].kick.is_none() && r.saddle.is_none());
}

/// The linear limit: at F_e = 0.05 the error is too small to part the teeth (Ω = 0.95, inside
/// the jump range at the paper's F_e = 0.5), so the model is linear there: its orbit keeps u
/// above the backlash b throughout, and it is the one attractor, fraction 1, of every start.
#[test]
fn in_the_linear_limit_one_orbit_takes_every_start() {
    let (params, base, window, _) = at(0.95);
    let base = Controls { fe: 0.05, ..base };
    let p = plane(12);
    let rows: Vec<usize> = (0..12).collect();
    let r = basins::solve_plane(&params, &base, &window, &p, &rows, |_| {}).unwrap();
    assert_eq!(r.catalogue.len(), 1, "{:?}", r.catalogue);
    assert!(r.starts.iter().all(|a| a.catalogue == Some(0)));
    let orbit = &r.catalogue[0];
    assert_eq!(orbit.motion, Motion::Periodic(1));
    assert!(
        orbit.u_min > base.b,
        "u {}..{} against b = {}",
        orbit.u_min,
        orbit.u_max,
        base.b
    );
    assert!(orbit.kick.is_none() && r.saddle.is_none());
}

/// The rest start is the catalogue's first seed, so its attractor is the one a plain analysis
/// from rest reaches (the large orbit above Ω ≈ 0.906, the small one below).
#[test]
fn the_rest_start_lands_where_the_analysis_from_rest_does() {
    for omega in [0.9, 0.95] {
        let (_, _, window, sys) = at(omega);
        let rec = recogniser(&sys, &window);
        let a = analyse(&sys, REST, &window, false);
        let first = &rec.catalogue[0];
        assert_eq!(first.motion, a.motion);
        assert!((first.u_max - a.run.u_max).abs() < 1e-3, "Ω = {omega}");
        let out = label_starts(&sys, &window, &rec, &[REST]);
        assert_eq!(out, vec![Outcome::Known(0)]);
    }
}

/// Fractions along Ω: one attractor (fraction 1) below the lower fold, two between the folds
/// with fractions summing to 1, the small orbit matched across values, and the rest start
/// changing basin between 0.90 and 0.92.
#[test]
fn fractions_along_omega_match_attractors_across_values() {
    let (params, base, window, _) = at(0.9);
    let spec = FractionSpec {
        param: SweepParam::Omega,
        values: Span {
            from: 0.88,
            to: 0.96,
            count: 5,
        },
        plane: plane(1),
        samples: 200,
        seed: 1,
    };
    let v = basins::fractions(&params, &base, &window, &spec, |_| {}).unwrap();
    let ids = basins::match_across(&v);
    assert_eq!(v.len(), 5);
    assert_eq!(v[0].attractors.len(), 1);
    assert_eq!(v[0].attractors[0].count, 200);
    for value in &v[2..] {
        assert_eq!(value.attractors.len(), 2, "{}", value.value);
        let total: usize = value.attractors.iter().map(|n| n.count).sum();
        assert_eq!(total, 200);
        assert!(value.attractors.iter().all(|n| n.count > 0));
    }
    // the small orbit keeps its number from 0.88 on
    let small_at = |k: usize| {
        let i = v[k]
            .attractors
            .iter()
            .position(|n| n.attractor.u_max - n.attractor.u_min < 1.5)
            .unwrap();
        ids[k][i]
    };
    assert!((0..5).all(|k| small_at(k) == small_at(0)), "{ids:?}");
    let changes = hcrg::basins_csv::rest_changes(&v, &ids);
    assert_eq!(changes.len(), 1, "{changes:?}");
    assert_eq!(changes[0].0, 0.9);
    assert!((changes[0].1 - 0.92).abs() < 1e-12, "{changes:?}");
}

fn row(catalogue: Option<usize>, u_min: f64, u_max: f64) -> RowAttractor {
    RowAttractor {
        catalogue,
        motion: Motion::Periodic(1),
        u_min,
        u_max,
    }
}

/// Numbering: catalogue attractors first (listed with no rows), then found attractors in the
/// order of their first row, a found row joining the same earlier found attractor.
#[test]
fn attractors_are_numbered_catalogue_first_then_found_in_row_order() {
    let cat = [row(Some(0), 1.0, 2.0), row(Some(1), 3.0, 4.0)];
    let rows = [
        row(None, 7.0, 9.0),
        row(Some(1), 3.0, 4.0),
        row(None, 5.0, 6.0),
        row(None, 7.0 + 1e-6, 9.0),
    ];
    let (numbers, list) = number_attractors(&cat, &rows);
    assert_eq!(numbers, vec![3, 2, 4, 3]);
    assert_eq!(
        list.iter().map(|n| n.count).collect::<Vec<_>>(),
        vec![0, 1, 2, 1]
    );
    assert!(same_attractor(
        (Motion::Periodic(1), 7.0, 9.0),
        (Motion::Periodic(1), 7.0 + 1e-6, 9.0)
    ));
    assert!(!same_attractor(
        (Motion::Periodic(1), 7.0, 9.0),
        (Motion::Periodic(2), 7.0, 9.0)
    ));
    assert!(same_attractor(
        (Motion::Chaotic, 1.0, 9.0),
        (Motion::QuasiPeriodic, 1.1, 9.2)
    ));
}

/// Bad boxes and fractions runs are refused naming their flag, never a panic or NaN.
#[test]
fn bad_boxes_name_their_flag() {
    let mut p = plane(0);
    assert!(p.validate().unwrap_err().to_string().starts_with("--nu: "));
    p = plane(3);
    p.du.to = p.du.from;
    assert!(p
        .validate()
        .unwrap_err()
        .to_string()
        .starts_with("--du-from: "));
    p = plane(3);
    p.u.to = f64::NAN;
    assert!(p
        .validate()
        .unwrap_err()
        .to_string()
        .starts_with("--u-to: "));
    p = plane(3000);
    assert!(p
        .validate()
        .unwrap_err()
        .to_string()
        .contains("more than 4000000"));
    let spec = FractionSpec {
        param: SweepParam::Omega,
        values: Span {
            from: 0.9,
            to: 0.9,
            count: 3,
        },
        plane: plane(1),
        samples: 10,
        seed: 1,
    };
    let base = Controls::default();
    assert!(spec
        .validate(&base)
        .unwrap_err()
        .to_string()
        .starts_with("--from: "));
    let spec = FractionSpec {
        samples: 0,
        values: Span {
            to: 1.0,
            ..spec.values
        },
        ..spec
    };
    assert!(spec
        .validate(&base)
        .unwrap_err()
        .to_string()
        .starts_with("--samples: "));
}

/// Shards whose rows hold attractors no seed found (numbered differently in each shard)
/// merge into exactly the whole plane's file: the rows renumbered, the attractor lines and
/// fractions recomputed, the catalogue's kick kept.
#[test]
fn merged_shards_renumber_found_attractors_as_the_whole_plane_does() {
    use hcrg::analysis::basins::{Attractor, Kick, PlaneResult};
    use hcrg::analysis::map::Shard;
    use hcrg::basins_csv::{merge, write, BasinSettings};
    let settings = BasinSettings {
        params: GearPairParams::default(),
        base: Controls::default(),
        plane: Plane {
            u: Span {
                from: 0.0,
                to: 1.0,
                count: 2,
            },
            du: Span {
                from: 0.0,
                to: 3.0,
                count: 4,
            },
        },
        window: Window::default(),
    };
    let known = Attractor {
        motion: Motion::Periodic(1),
        u_min: 1.0,
        u_max: 2.0,
        section: vec![REST],
        orbit: Some(REST),
        kick: Some(Kick {
            radius: Some(0.5),
            du_shift: 0.3,
            ddu_shift: 0.4,
            velocity: Some(0.6),
        }),
    };
    let found = |u_min: f64, u_max: f64| RowAttractor {
        catalogue: None,
        motion: Motion::Periodic(2),
        u_min,
        u_max,
    };
    let k = row(Some(0), 1.0, 2.0);
    let starts = [
        [k, found(7.0, 9.0)],
        [found(3.0, 4.0), found(7.0 + 1e-6, 9.0)],
        [k, found(3.0 + 1e-6, 4.0)],
        [found(5.0, 6.0), k],
    ];
    let result = |rows: Vec<usize>| PlaneResult {
        catalogue: vec![known.clone()],
        seeds: 26,
        saddle: None,
        starts: rows.iter().flat_map(|r| starts[*r]).collect(),
        rows,
    };
    let whole = write(&settings, Shard::WHOLE, &result(vec![0, 1, 2, 3]));
    assert!(whole.contains("# attractor 1 = period-1, u 1..2, fraction 0.375, kick 0.5000"));
    assert!(whole.contains("# attractor 2 = period-2, u 7..9, fraction 0.25\n"));
    assert!(whole.contains("# attractor 3 = period-2, u 3..4, fraction 0.25\n"));
    assert!(whole.contains("# attractor 4 = period-2, u 5..6, fraction 0.125\n"));
    let shards: Vec<(String, String)> = (1..=3)
        .map(|i| {
            let shard = Shard::new(i, 3).unwrap();
            let text = write(&settings, shard, &result(shard.rows(4).collect()));
            (format!("part-{i}.csv"), text)
        })
        .collect();
    let files: Vec<(&str, &str)> = shards
        .iter()
        .rev()
        .map(|(n, t)| (n.as_str(), t.as_str()))
        .collect();
    assert_eq!(merge(&files).unwrap(), whole);
    assert!(merge(&files[..2]).is_err());
}
