//! SIMD lanes against the scalar RK4 path: every lane's trajectory (and tangent, and u range)
//! equals the scalar one bit for bit, on every backend this CPU runs.

use hcrg::integrate::lanes::{Backend, LaneError, LaneSet};
use hcrg::integrate::rk4;
use hcrg::model::{Controls, GearPairParams, GearSystem, State};

/// xorshift64*: reproducible pseudo-random numbers without a dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

fn backends() -> Vec<Backend> {
    let b: Vec<Backend> = Backend::ALL.into_iter().filter(|b| b.available()).collect();
    assert!(b.contains(&Backend::Scalar));
    #[cfg(target_arch = "x86_64")]
    assert!(b.contains(&Backend::Sse2));
    b
}

/// Random controls, with some exactly-zero clearances (dead zones of width 0).
fn random_controls(rng: &mut Rng, i: usize) -> Controls {
    let zero_or = |rng: &mut Rng, hi: f64, zero: bool| if zero { 0.0 } else { rng.range(0.0, hi) };
    Controls {
        omega: rng.range(0.3, 3.0),
        b: zero_or(rng, 6.0, i % 5 == 1),
        zeta: rng.range(0.0, 0.1),
        fe: rng.range(0.0, 2.0),
        bearing1: zero_or(rng, 3.0, i % 4 == 2),
        bearing2: zero_or(rng, 3.0, i.is_multiple_of(3)),
    }
}

/// A start state inside or outside each dead zone, with the boundary cases (x = ±c, −0).
fn random_state(rng: &mut Rng, sys: &GearSystem, i: usize) -> State {
    let c = &sys.constants;
    let pick = |rng: &mut Rng, half: f64, case: usize| match case % 6 {
        0 => rng.range(-half, half),
        1 => half + rng.range(0.0, 5.0),
        2 => -half - rng.range(0.0, 5.0),
        3 => half,
        4 => -half,
        _ => -0.0,
    };
    [
        pick(rng, c.bearing_clearance[0], i),
        pick(rng, c.bearing_clearance[1], i / 2 + 1),
        pick(rng, c.backlash, i / 3 + 2),
        rng.range(-1.0, 1.0),
        rng.range(-1.0, 1.0),
        if i.is_multiple_of(7) {
            -0.0
        } else {
            rng.range(-2.0, 2.0)
        },
    ]
}

fn bits(x: &State) -> [u64; 6] {
    x.map(f64::to_bits)
}

fn systems(seed: u64, count: usize, steps: usize) -> (Vec<GearSystem>, Vec<State>) {
    let mut rng = Rng(seed);
    let params = GearPairParams::paper();
    let systems: Vec<GearSystem> = (0..count)
        .map(|i| GearSystem::from_controls(&params, &random_controls(&mut rng, i), steps).unwrap())
        .collect();
    let states = systems
        .iter()
        .enumerate()
        .map(|(i, s)| random_state(&mut rng, s, i))
        .collect();
    (systems, states)
}

#[test]
fn every_lane_follows_the_scalar_rk4_trajectory_bit_for_bit() {
    for backend in backends() {
        for (seed, count) in [(1u64, 1usize), (7, 3), (11, 8), (23, 13)] {
            let (systems, starts) = systems(seed, count, 64);
            let refs: Vec<&GearSystem> = systems.iter().collect();
            let set = LaneSet::with_backend(&refs, backend).unwrap();
            assert_eq!(set.len(), count);
            let mut lanes = starts.clone();
            let mut scalar = starts.clone();
            let mut ranges = vec![[f64::INFINITY, f64::NEG_INFINITY]; count];
            let mut scalar_ranges = ranges.clone();
            for p in 0..60 {
                set.period(&mut lanes, Some(&mut ranges)).unwrap();
                for (l, (sys, x)) in systems.iter().zip(scalar.iter_mut()).enumerate() {
                    let r = &mut scalar_ranges[l];
                    rk4::period(sys, x, |_, s| {
                        r[0] = r[0].min(s[2]);
                        r[1] = r[1].max(s[2]);
                    });
                }
                for l in 0..count {
                    assert_eq!(
                        bits(&lanes[l]),
                        bits(&scalar[l]),
                        "{backend:?}, seed {seed}, lane {l}, period {p}"
                    );
                    assert_eq!(
                        ranges[l].map(f64::to_bits),
                        scalar_ranges[l].map(f64::to_bits),
                        "{backend:?}, seed {seed}, lane {l}, u range"
                    );
                }
            }
            // the trajectories went somewhere: not all lanes stayed at their start
            assert!(lanes.iter().zip(&starts).any(|(a, b)| bits(a) != bits(b)));
        }
    }
}

#[test]
fn every_lane_follows_the_scalar_tangent_flow_bit_for_bit() {
    for backend in backends() {
        let (systems, starts) = systems(99, 6, 48);
        let refs: Vec<&GearSystem> = systems.iter().collect();
        let set = LaneSet::with_backend(&refs, backend).unwrap();
        let mut rng = Rng(5);
        let w0: Vec<State> = (0..6)
            .map(|_| std::array::from_fn(|_| rng.range(-1.0, 1.0)))
            .collect();
        let (mut x, mut w) = (starts.clone(), w0.clone());
        let (mut xs, mut ws) = (starts, w0);
        for p in 0..40 {
            set.period_with_tangent(&mut x, &mut w, None).unwrap();
            for l in 0..6 {
                rk4::period_with_tangent(&systems[l], &mut xs[l], &mut ws[l], |_, _| {});
                assert_eq!(bits(&x[l]), bits(&xs[l]), "{backend:?} lane {l} period {p}");
                assert_eq!(
                    bits(&w[l]),
                    bits(&ws[l]),
                    "{backend:?} tangent {l} period {p}"
                );
                // keep the tangent bounded the same way on both sides
                let n = w[l].iter().map(|a| a * a).sum::<f64>().sqrt();
                w[l].iter_mut().for_each(|a| *a /= n);
                ws[l].iter_mut().for_each(|a| *a /= n);
            }
        }
    }
}

#[test]
fn lanes_with_different_omega_have_different_steps_and_still_match() {
    let params = GearPairParams::paper();
    let omegas = [0.4, 1.0, 1.37, 2.9, 4.5];
    let systems: Vec<GearSystem> = omegas
        .iter()
        .map(|&omega| {
            let c = Controls {
                omega,
                ..Controls::default()
            };
            GearSystem::from_controls(&params, &c, 256).unwrap()
        })
        .collect();
    assert!(systems[0].step() != systems[1].step());
    let refs: Vec<&GearSystem> = systems.iter().collect();
    for backend in backends() {
        let set = LaneSet::with_backend(&refs, backend).unwrap();
        let mut x = vec![[0.0; 6]; 5];
        let mut xs = x.clone();
        for _ in 0..100 {
            set.period(&mut x, None).unwrap();
            for l in 0..5 {
                rk4::period(&systems[l], &mut xs[l], |_, _| {});
            }
        }
        for l in 0..5 {
            assert_eq!(bits(&x[l]), bits(&xs[l]), "{backend:?} Ω = {}", omegas[l]);
        }
    }
}

#[test]
fn lane_sets_refuse_what_cannot_share_lanes() {
    let params = GearPairParams::paper();
    let c = Controls::default();
    let a = GearSystem::from_controls(&params, &c, 64).unwrap();
    let b = GearSystem::from_controls(&params, &c, 128).unwrap();
    assert_eq!(LaneSet::new(&[]).unwrap_err(), LaneError::Empty);
    assert_eq!(
        LaneSet::new(&[&a, &b]).unwrap_err(),
        LaneError::StepsDiffer {
            first: 64,
            other: 128
        }
    );
    let set = LaneSet::new(&[&a, &a]).unwrap();
    let mut one = vec![[0.0; 6]];
    assert_eq!(
        set.period(&mut one, None).unwrap_err(),
        LaneError::Length {
            expected: 2,
            got: 1
        }
    );
    if let Some(b) = Backend::ALL.into_iter().find(|b| !b.available()) {
        assert_eq!(
            LaneSet::with_backend(&[&a], b).unwrap_err(),
            LaneError::Unavailable(b)
        );
    }
}

#[test]
fn observed_lanes_see_the_scalar_steps_states_bit_for_bit() {
    for backend in backends() {
        let (systems, starts) = systems(5, 5, 32);
        let refs: Vec<&GearSystem> = systems.iter().collect();
        let set = LaneSet::with_backend(&refs, backend).unwrap();
        for tangent in [false, true] {
            let (mut lanes, mut w) = (starts.clone(), vec![[0.5; 6]; 5]);
            let (mut scalar, mut sw) = (starts.clone(), w.clone());
            for p in 0..4 {
                let mut seen: Vec<Vec<(usize, [u64; 6])>> = vec![Vec::new(); 5];
                let mut observe = |l: usize, k: usize, s: &State| seen[l].push((k, bits(s)));
                let t = if tangent { Some(&mut w[..]) } else { None };
                set.period_observed(&mut lanes, t, None, &mut observe)
                    .unwrap();
                for (l, sys) in systems.iter().enumerate() {
                    let mut want = Vec::new();
                    if tangent {
                        rk4::period_with_tangent(sys, &mut scalar[l], &mut sw[l], |k, s| {
                            want.push((k, bits(s)))
                        });
                    } else {
                        rk4::period(sys, &mut scalar[l], |k, s| want.push((k, bits(s))));
                    }
                    assert_eq!(want.len(), 32);
                    assert_eq!(
                        seen[l], want,
                        "{backend:?}, tangent {tangent}, lane {l}, period {p}"
                    );
                    assert_eq!(bits(&lanes[l]), bits(&scalar[l]));
                }
            }
        }
    }
}

#[test]
fn the_timing_harness_counts_lane_steps_of_every_path() {
    use hcrg::integrate::lanes::timing::{lane_steps_per_second, Path, POINTS, STEPS};
    // a clock that advances 1 ms per reading: the rate is lane-steps per 1 ms
    let t = std::cell::Cell::new(0.0);
    let clock = || {
        t.set(t.get() + 1.0);
        t.get()
    };
    for path in [
        Path::ScalarRk4,
        Path::Lanes(Backend::Scalar),
        Path::Lanes(Backend::best()),
    ] {
        for tangent in [false, true] {
            let rate = lane_steps_per_second(path, tangent, 3, &clock).unwrap();
            assert_eq!(rate, (3 * POINTS * STEPS) as f64 * 1000.0, "{path:?}");
        }
    }
    assert!(
        lane_steps_per_second(Path::Lanes(Backend::Simd128), false, 1, &clock).is_err()
            || Backend::Simd128.available()
    );
}

#[test]
fn the_timing_points_agree_with_the_scalar_step_on_every_backend() {
    use hcrg::integrate::lanes::timing::agrees_with_scalar;
    for backend in backends() {
        assert!(agrees_with_scalar(backend, 30).unwrap(), "{backend:?}");
    }
}

#[test]
fn the_dead_zone_by_comparisons_is_the_max_min_clamp_for_every_number() {
    use hcrg::model::clearance::dead_zone;
    let mut rng = Rng(99);
    let mut xs: Vec<f64> = vec![
        0.0,
        -0.0,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::MIN_POSITIVE,
        -f64::MIN_POSITIVE,
    ];
    for c in [0.0, -0.0, 0.5, 1.0, 4.0] {
        for x in [c, -c, c + 1e-12, -c - 1e-12, c - 1e-12, 2.0 * c, -2.0 * c] {
            xs.push(x);
        }
    }
    xs.extend((0..2000).map(|_| rng.range(-12.0, 12.0)));
    for c in [0.0, 0.5, 1.0, 4.0, 1e-9] {
        for &x in &xs {
            let clamp = x - x.max(-c).min(c);
            assert_eq!(dead_zone(x, c).to_bits(), clamp.to_bits(), "x {x:e}, c {c}");
        }
        assert!(dead_zone(f64::NAN, c).is_nan());
    }
}

/// Converged exponents run together on lanes, each lane refilled as its exponent converges, are
/// the exponents run one at a time, bit for bit: chaotic, quasi-periodic and periodic motions at
/// different Ω (different step sizes), more of them than one vector holds, so lanes are
/// refilled mid-run.
#[test]
fn converged_exponents_on_lanes_are_the_one_at_a_time_exponents_bit_for_bit() {
    use hcrg::analysis::lyapunov::{Convergence, ExponentSum};
    use hcrg::analysis::point::{converged_exponent_from, converged_exponents_from};
    let params = GearPairParams::paper();
    // short caps keep the test quick; the lanes still converge at different batches
    let target = Convergence {
        rel_error: 0.05,
        abs_floor: 1e-4,
        max_periods: 3000,
    };
    let omegas = [1.2, 1.27, 0.95, 1.5, 2.35, 1.18, 0.6, 2.0, 1.1, 1.3, 2.6];
    let systems: Vec<GearSystem> = omegas
        .iter()
        .map(|&omega| {
            let c = Controls {
                omega,
                ..Controls::default()
            };
            GearSystem::from_controls(&params, &c, 256).unwrap()
        })
        .collect();
    let mut rng = Rng(17);
    let starts: Vec<State> = systems
        .iter()
        .enumerate()
        .map(|(i, s)| random_state(&mut rng, s, i))
        .collect();
    let jobs: Vec<(&GearSystem, State)> = systems.iter().zip(starts.iter().copied()).collect();
    let together = converged_exponents_from(&jobs, &target);
    assert_eq!(together.len(), jobs.len());
    let mut periods = std::collections::BTreeSet::new();
    for ((sys, x0), lanes) in jobs.iter().zip(&together) {
        let alone = converged_exponent_from(sys, *x0, ExponentSum::EMPTY, &target);
        assert_eq!(
            lanes.rate.to_bits(),
            alone.rate.to_bits(),
            "rate at Ω = {}",
            sys.constants.omega
        );
        assert_eq!(lanes.error.to_bits(), alone.error.to_bits());
        assert_eq!(lanes.sum, alone.sum);
        periods.insert(alone.sum.periods);
    }
    assert!(
        periods.len() > 1,
        "the lanes finished at different lengths: {periods:?}"
    );
}
