//! Basin fractions along a parameter: the same seeded starts ([`sample_starts`], drawn by
//! [`SplitMix64`], the same on every platform) labelled at every value, and the attractors
//! matched across values ([`match_across`]).

use super::*;

/// A splitmix64 generator: the seeded starts of a fractions run, the same on every platform.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// The generator seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform number in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// `count` starts drawn uniformly from the box of `plane` (its counts unused) with `seed`.
pub fn sample_starts(plane: &Plane, count: usize, seed: u64) -> Vec<State> {
    let mut g = SplitMix64::new(seed);
    (0..count)
        .map(|_| {
            let u = plane.u.from + (plane.u.to - plane.u.from) * g.unit();
            let du = plane.du.from + (plane.du.to - plane.du.from) * g.unit();
            start_state(u, du)
        })
        .collect()
}

/// Basin fractions at one value of a parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct ValueFractions {
    /// The parameter's value.
    pub value: f64,
    /// The attractors met (catalogue first), with their start counts.
    pub attractors: Vec<Numbered>,
    /// Samples (the fractions' denominator).
    pub samples: usize,
    /// Index into `attractors` of the rest start's attractor.
    pub rest: usize,
}

/// The seed of a fractions run's starts unless another is asked for (`hcrg basins --seed`).
pub const DEFAULT_SEED: u64 = 1;

/// Seeds per side of the box in a fractions run (beside the rest start).
pub const FRACTION_SEED_GRID: usize = 3;

/// What a fractions run asks for.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FractionSpec {
    /// The varied control.
    pub param: SweepParam,
    /// Its values.
    pub values: Span,
    /// The box the samples are drawn from.
    pub plane: Plane,
    /// Seeded starts per value.
    pub samples: usize,
    /// The seed.
    pub seed: u64,
}

impl FractionSpec {
    /// Check the values (in the control's range, from < to, points ≥ 1), the box and the
    /// sample count (1 to [`MAX_STARTS`]).
    pub fn validate(&self, base: &Controls) -> Result<(), BasinError> {
        use BasinField::*;
        let v = self.values;
        if v.count == 0 {
            return error(Points, "must be at least 1, got 0".into());
        }
        for (field, x) in [(From, v.from), (To, v.to)] {
            if !x.is_finite() {
                return error(field, format!("must be a finite number, got {x}"));
            }
            if let Err(e) = self.param.apply(base, x).validate() {
                return error(field, e.message());
            }
        }
        if v.from >= v.to {
            return error(
                From,
                format!("need --from < --to, got {} and {}", v.from, v.to),
            );
        }
        if v.count > MAX_STARTS {
            return error(Points, format!("at most {MAX_STARTS}, got {}", v.count));
        }
        if self.samples == 0 || self.samples > MAX_STARTS {
            return error(
                Samples,
                format!("must be in [1, {MAX_STARTS}], got {}", self.samples),
            );
        }
        let box_only = Plane {
            u: Span {
                count: 1,
                ..self.plane.u
            },
            du: Span {
                count: 1,
                ..self.plane.du
            },
        };
        box_only.validate()
    }
}

/// The fractions at every value of `spec` (values on all cores natively): at each value the
/// catalogue from the rest start and a `FRACTION_SEED_GRID` grid of the box, then the same
/// seeded samples ([`sample_starts`]) labelled by recurrence; `progress(1)` as each value is
/// done.
pub fn fractions(
    params: &GearPairParams,
    base: &Controls,
    window: &Window,
    spec: &FractionSpec,
    progress: impl Fn(usize) + Sync,
) -> Result<Vec<ValueFractions>, String> {
    spec.validate(base).map_err(|e| e.to_string())?;
    window.validate().map_err(|e| format!("window: {e}"))?;
    let samples = sample_starts(&spec.plane, spec.samples, spec.seed);
    let seeds = seed_starts(&spec.plane, FRACTION_SEED_GRID);
    let values = spec.values.values();
    let one = |value: f64| -> Result<ValueFractions, String> {
        let controls = spec.param.apply(base, value);
        let sys = GearSystem::from_controls(params, &controls, window.steps_per_period as usize)
            .map_err(|e| e.to_string())?;
        let cat = catalogue(&sys, window, &seeds);
        let rec = Recogniser::new(&sys, cat, &[], window.transient_periods as usize);
        let outcomes = label_starts(&sys, window, &rec, &samples);
        let listed: Vec<RowAttractor> = (0..rec.catalogue.len())
            .map(|i| RowAttractor::of(&Outcome::Known(i), &rec.catalogue))
            .collect();
        let rows: Vec<RowAttractor> = outcomes
            .iter()
            .map(|o| RowAttractor::of(o, &rec.catalogue))
            .collect();
        let (_, attractors) = number_attractors(&listed, &rows);
        progress(1);
        Ok(ValueFractions {
            value,
            attractors,
            samples: samples.len(),
            rest: 0,
        })
    };
    let solved = par_chunks(&values, 1, |v| vec![one(v[0])]);
    solved.into_iter().collect()
}

/// The attractors of a fractions run matched across values: each value's attractor takes the
/// number of the attractor of the previous value that is the same kind with the nearest u
/// range (within a quarter of 1 + its spread), else a new number. Returns, per value, the
/// global number of each of its attractors (1-based).
pub fn match_across(values: &[ValueFractions]) -> Vec<Vec<usize>> {
    let mut out: Vec<Vec<usize>> = Vec::with_capacity(values.len());
    let mut next = 1;
    let mut previous: Vec<(usize, RowAttractor)> = Vec::new();
    for v in values {
        let mut taken: Vec<usize> = Vec::new();
        let mut ids = Vec::with_capacity(v.attractors.len());
        for n in &v.attractors {
            let a = n.attractor;
            let best = previous
                .iter()
                .filter(|(id, p)| !taken.contains(id) && same_kind(p.motion, a.motion))
                .map(|(id, p)| {
                    let spread = (a.u_max - a.u_min).abs().max((p.u_max - p.u_min).abs());
                    let d =
                        ((a.u_min - p.u_min).abs() + (a.u_max - p.u_max).abs()) / (1.0 + spread);
                    (*id, if d.is_nan() { 0.0 } else { d })
                })
                .filter(|(_, d)| *d <= 0.25)
                .min_by(|x, y| x.1.total_cmp(&y.1));
            let id = match best {
                Some((id, _)) => id,
                None => {
                    next += 1;
                    next - 1
                }
            };
            taken.push(id);
            ids.push(id);
        }
        previous = ids
            .iter()
            .zip(&v.attractors)
            .map(|(id, n)| (*id, n.attractor))
            .collect();
        out.push(ids);
    }
    out
}
