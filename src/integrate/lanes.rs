//! SIMD lanes: several parameter points of Eq. 8 integrated at once by fixed-step RK4, one
//! point per lane, each with its own [`GearSystem`] (its own step h, stiffness and STE tables,
//! constants).
//!
//! Every lane performs exactly the operations of the scalar [`rk4`](super::rk4) step, in the
//! same order, without fused multiply-add (the field is the one generic definition
//! [`eq8_field`] / [`eq8_tangent`]), so each lane's trajectory equals the scalar trajectory
//! bit for bit, natively and in wasm32.
//!
//! Backends ([`Backend`]): AVX-512F f64x8, AVX f64x4 (chosen at run time by CPU detection),
//! SSE2 f64x2 (the x86_64 baseline), wasm `simd128` f64x2 (when the wasm build enables the
//! target feature, as `.cargo/config.toml` does), and a scalar fallback of width 1.

use crate::model::system::{eq8_field, eq8_tangent, Arith, Eq8Coefficients};
use crate::model::{GearSystem, State, STATE_DIM};

/// A vector of `WIDTH` f64 lanes with the arithmetic of Eq. 8 ([`Arith`]).
pub trait Lane: Arith {
    /// Number of f64 lanes.
    const WIDTH: usize;
    /// The lanes from `v[..WIDTH]`.
    fn load(v: &[f64]) -> Self;
    /// Write the lanes to `out[..WIDTH]`.
    fn store(self, out: &mut [f64]);
}

impl Lane for f64 {
    const WIDTH: usize = 1;
    #[inline(always)]
    fn load(v: &[f64]) -> Self {
        v[0]
    }
    #[inline(always)]
    fn store(self, out: &mut [f64]) {
        out[0] = self;
    }
}

/// A lane implementation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Backend {
    /// One lane, plain f64 (any target).
    Scalar,
    /// x86_64 SSE2 f64x2 (baseline of every x86_64 CPU).
    Sse2,
    /// x86_64 AVX f64x4.
    Avx,
    /// x86_64 AVX-512F f64x8.
    Avx512,
    /// wasm32 `simd128` f64x2.
    Simd128,
}

impl Backend {
    /// Lanes per vector.
    pub fn width(self) -> usize {
        match self {
            Backend::Scalar => 1,
            Backend::Sse2 | Backend::Simd128 => 2,
            Backend::Avx => 4,
            Backend::Avx512 => 8,
        }
    }

    /// Whether this build and CPU can run the backend.
    pub fn available(self) -> bool {
        match self {
            Backend::Scalar => true,
            #[cfg(target_arch = "x86_64")]
            Backend::Sse2 => true,
            #[cfg(target_arch = "x86_64")]
            Backend::Avx => std::arch::is_x86_feature_detected!("avx"),
            #[cfg(target_arch = "x86_64")]
            Backend::Avx512 => std::arch::is_x86_feature_detected!("avx512f"),
            #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
            Backend::Simd128 => true,
            #[allow(unreachable_patterns)]
            _ => false,
        }
    }

    /// Every backend, narrowest first.
    pub const ALL: [Backend; 5] = [
        Backend::Scalar,
        Backend::Sse2,
        Backend::Simd128,
        Backend::Avx,
        Backend::Avx512,
    ];

    /// The backend used by default: the widest available (benches/lanes.rs measured
    /// AVX-512F f64x8 fastest on this project's machine, then AVX, then SSE2).
    pub fn best() -> Backend {
        [
            Backend::Avx512,
            Backend::Avx,
            Backend::Sse2,
            Backend::Simd128,
        ]
        .into_iter()
        .find(|b| b.available())
        .unwrap_or(Backend::Scalar)
    }
}

/// A set of parameter points that cannot share lanes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum LaneError {
    /// No system given.
    Empty,
    /// Lanes step in lockstep over one period grid, so all need the same N.
    StepsDiffer {
        /// Steps per period of the first system.
        first: usize,
        /// Steps per period of a system that differs from it.
        other: usize,
    },
    /// The backend does not run on this build or CPU.
    Unavailable(Backend),
    /// A slice of states, tangents or ranges does not have one entry per lane.
    Length {
        /// One per lane.
        expected: usize,
        /// The slice's length.
        got: usize,
    },
}

impl std::fmt::Display for LaneError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LaneError::Empty => f.write_str("no parameter points to integrate"),
            LaneError::StepsDiffer { first, other } => write!(
                f,
                "all lanes need the same steps per period, got {first} and {other}"
            ),
            LaneError::Unavailable(b) => write!(f, "lane backend {b:?} is not available here"),
            LaneError::Length { expected, got } => {
                write!(f, "expected one entry per lane ({expected}), got {got}")
            }
        }
    }
}

impl std::error::Error for LaneError {}

/// Coefficients per lane, in the order of [`Eq8Coefficients`].
const COEFFICIENTS: usize = 16;

fn coefficient_list(c: &Eq8Coefficients<f64>) -> [f64; COEFFICIENTS] {
    [
        c.minus_fb1,
        c.fb2,
        c.fm,
        c.zeta11,
        c.zeta13,
        c.zeta22,
        c.zeta23,
        c.zeta33,
        c.k11,
        c.k22,
        c.k13,
        c.k23,
        c.k_u,
        c.backlash,
        c.bearing_clearance[0],
        c.bearing_clearance[1],
    ]
}

/// One vector's worth of lanes, interleaved (`value * width + lane`).
#[derive(Debug, Clone)]
struct Group {
    /// h, h/2 (`0.5 * h`), h/6 (`h / 6.0`), as the scalar step computes them.
    steps: [Vec<f64>; 3],
    coefficients: Vec<f64>,
    stiffness: Vec<f64>,
    excitation: Vec<f64>,
}

/// Parameter points prepared for lane integration: their tables interleaved per vector of the
/// chosen backend (the last vector padded with copies of the last point).
#[derive(Debug, Clone)]
pub struct LaneSet {
    backend: Backend,
    lanes: usize,
    steps_per_period: usize,
    groups: Vec<Group>,
}

/// Interleave `f(system)` (one slice per system, equal lengths) lane by lane.
fn interleave<'a>(members: &[&'a GearSystem], f: impl Fn(&'a GearSystem) -> &'a [f64]) -> Vec<f64> {
    let len = f(members[0]).len();
    let mut out = Vec::with_capacity(len * members.len());
    for i in 0..len {
        out.extend(members.iter().map(|s| f(s)[i]));
    }
    out
}

impl LaneSet {
    /// Prepare `systems` for the default backend ([`Backend::best`]).
    pub fn new(systems: &[&GearSystem]) -> Result<Self, LaneError> {
        Self::with_backend(systems, Backend::best())
    }

    /// Prepare `systems` for a given backend.
    pub fn with_backend(systems: &[&GearSystem], backend: Backend) -> Result<Self, LaneError> {
        let first = systems.first().ok_or(LaneError::Empty)?;
        let n = first.steps_per_period();
        if let Some(other) = systems.iter().find(|s| s.steps_per_period() != n) {
            return Err(LaneError::StepsDiffer {
                first: n,
                other: other.steps_per_period(),
            });
        }
        if !backend.available() {
            return Err(LaneError::Unavailable(backend));
        }
        let w = backend.width();
        let groups = systems
            .chunks(w)
            .map(|chunk| {
                let last = chunk[chunk.len() - 1];
                let members: Vec<&GearSystem> =
                    (0..w).map(|l| *chunk.get(l).unwrap_or(&last)).collect();
                let per_lane = |f: &dyn Fn(&GearSystem) -> f64| -> Vec<f64> {
                    members.iter().map(|s| f(s)).collect()
                };
                let lists: Vec<[f64; COEFFICIENTS]> = members
                    .iter()
                    .map(|s| coefficient_list(s.coefficients()))
                    .collect();
                Group {
                    steps: [
                        per_lane(&|s| s.step()),
                        per_lane(&|s| 0.5 * s.step()),
                        per_lane(&|s| s.step() / 6.0),
                    ],
                    coefficients: (0..COEFFICIENTS)
                        .flat_map(|c| lists.iter().map(move |l| l[c]))
                        .collect(),
                    stiffness: interleave(&members, |s| s.stiffness_table()),
                    excitation: interleave(&members, |s| s.excitation_table()),
                }
            })
            .collect();
        Ok(Self {
            backend,
            lanes: systems.len(),
            steps_per_period: n,
            groups,
        })
    }

    /// Number of parameter points (lanes in use).
    pub fn len(&self) -> usize {
        self.lanes
    }

    /// Whether there are no lanes (never: [`LaneSet::new`] refuses an empty set).
    pub fn is_empty(&self) -> bool {
        self.lanes == 0
    }

    /// The backend these lanes run on.
    pub fn backend(&self) -> Backend {
        self.backend
    }

    /// Steps per period N shared by every lane.
    pub fn steps_per_period(&self) -> usize {
        self.steps_per_period
    }

    fn check(&self, len: usize) -> Result<(), LaneError> {
        if len == self.lanes {
            Ok(())
        } else {
            Err(LaneError::Length {
                expected: self.lanes,
                got: len,
            })
        }
    }

    /// One mesh period (N RK4 steps) of every lane: `states[l]` ends where
    /// [`rk4::period`](super::rk4::period) would take it under lane `l`'s system, bit for bit.
    /// With `u_range`, `u_range[l] = [u_min, u_max]` is folded with `f64::min` / `f64::max`
    /// over the state after every step, as `analysis::steady::run` folds it.
    pub fn period(
        &self,
        states: &mut [State],
        u_range: Option<&mut [[f64; 2]]>,
    ) -> Result<(), LaneError> {
        self.check(states.len())?;
        if let Some(r) = &u_range {
            self.check(r.len())?;
        }
        self.dispatch(states, None, u_range, None);
        Ok(())
    }

    /// One mesh period of every lane's state and tangent vector, bit for bit as
    /// [`rk4::period_with_tangent`](super::rk4::period_with_tangent); `u_range` as in
    /// [`LaneSet::period`].
    pub fn period_with_tangent(
        &self,
        states: &mut [State],
        tangents: &mut [State],
        u_range: Option<&mut [[f64; 2]]>,
    ) -> Result<(), LaneError> {
        self.check(states.len())?;
        self.check(tangents.len())?;
        if let Some(r) = &u_range {
            self.check(r.len())?;
        }
        self.dispatch(states, Some(tangents), u_range, None);
        Ok(())
    }

    /// [`LaneSet::period`] (without `tangents`) or [`LaneSet::period_with_tangent`], with
    /// `observe(lane, k, x)` called with lane `lane`'s state `x` after each step `k` ∈ 0..N,
    /// each lane's steps in order: the states `rk4::period` hands its closure, bit for bit
    /// (e.g. for the mesh-force peaks of `analysis::engineering`).
    pub fn period_observed(
        &self,
        states: &mut [State],
        tangents: Option<&mut [State]>,
        u_range: Option<&mut [[f64; 2]]>,
        observe: &mut dyn FnMut(usize, usize, &State),
    ) -> Result<(), LaneError> {
        self.check(states.len())?;
        if let Some(t) = &tangents {
            self.check(t.len())?;
        }
        if let Some(r) = &u_range {
            self.check(r.len())?;
        }
        self.dispatch(states, tangents, u_range, Some(observe));
        Ok(())
    }

    fn dispatch(
        &self,
        states: &mut [State],
        tangents: Option<&mut [State]>,
        u_range: Option<&mut [[f64; 2]]>,
        observe: Option<Observer<'_>>,
    ) {
        match self.backend {
            #[cfg(target_arch = "x86_64")]
            Backend::Sse2 => run_groups::<x86::F64x2>(self, states, tangents, u_range, observe),
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `with_backend` checked that the CPU has AVX.
            Backend::Avx => unsafe { x86::run_avx(self, states, tangents, u_range, observe) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `with_backend` checked that the CPU has AVX-512F.
            Backend::Avx512 => unsafe { x86::run_avx512(self, states, tangents, u_range, observe) },
            #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
            Backend::Simd128 => run_groups::<wasm::F64x2>(self, states, tangents, u_range, observe),
            _ => run_groups::<f64>(self, states, tangents, u_range, observe),
        }
    }
}

/// `observe(lane, step, state after the step)`.
type Observer<'a> = &'a mut dyn FnMut(usize, usize, &State);

/// `a + s b`, lane-wise, as [`axpy`](super::axpy).
#[inline(always)]
fn axpy<V: Lane>(a: &[V; STATE_DIM], s: V, b: &[V; STATE_DIM]) -> [V; STATE_DIM] {
    std::array::from_fn(|i| a[i] + s * b[i])
}

/// `x + h/6 (k1 + 2 (k2 + k3) + k4)`, as the scalar step.
#[inline(always)]
fn rk4_sum<V: Lane>(x: &mut [V; STATE_DIM], sixth: V, k: [&[V; STATE_DIM]; 4]) {
    let two = V::splat(2.0);
    for d in 0..STATE_DIM {
        x[d] = x[d] + sixth * (k[0][d] + two * (k[1][d] + k[2][d]) + k[3][d]);
    }
}

/// Every group through one period with lane type `V` (inlined into the backend's
/// target-feature function, so the whole loop is compiled with its instructions).
#[inline(always)]
fn run_groups<V: Lane>(
    set: &LaneSet,
    states: &mut [State],
    mut tangents: Option<&mut [State]>,
    mut u_range: Option<&mut [[f64; 2]]>,
    mut observe: Option<Observer<'_>>,
) {
    let w = V::WIDTH;
    let n = set.steps_per_period;
    for (g, group) in set.groups.iter().enumerate() {
        let lanes = g * w..((g + 1) * w).min(set.lanes);
        let used = lanes.len();
        let pad = |l: usize| lanes.start + l.min(used - 1);
        let load_states = |s: &[State]| -> [V; STATE_DIM] {
            std::array::from_fn(|d| {
                let mut v = [0.0; 8];
                for (l, vl) in v.iter_mut().enumerate().take(w) {
                    *vl = s[pad(l)][d];
                }
                V::load(&v)
            })
        };
        let mut x = load_states(states);
        let mut t = tangents.as_deref().map(load_states);
        let c = &group.coefficients;
        let cv = |i: usize| V::load(&c[i * w..]);
        let coefficients = Eq8Coefficients {
            minus_fb1: cv(0),
            fb2: cv(1),
            fm: cv(2),
            zeta11: cv(3),
            zeta13: cv(4),
            zeta22: cv(5),
            zeta23: cv(6),
            zeta33: cv(7),
            k11: cv(8),
            k22: cv(9),
            k13: cv(10),
            k23: cv(11),
            k_u: cv(12),
            backlash: cv(13),
            bearing_clearance: [cv(14), cv(15)],
        };
        let [h, half, sixth] = [0, 1, 2].map(|i| V::load(&group.steps[i]));
        let s = |i: usize| V::load(&group.stiffness[i * w..]);
        let e = |i: usize| V::load(&group.excitation[i * w..]);
        let mut ranges = [[f64::INFINITY, f64::NEG_INFINITY]; 8];
        if let Some(r) = u_range.as_deref() {
            for l in 0..used {
                ranges[l] = r[lanes.start + l];
            }
        }
        let mut u = [0.0; 8];
        for k in 0..n {
            let i = 2 * k;
            match t.as_mut() {
                None => {
                    let k1 = eq8_field(&coefficients, s(i), e(i), &x);
                    let k2 = eq8_field(&coefficients, s(i + 1), e(i + 1), &axpy(&x, half, &k1));
                    let k3 = eq8_field(&coefficients, s(i + 1), e(i + 1), &axpy(&x, half, &k2));
                    let k4 = eq8_field(&coefficients, s(i + 2), e(i + 2), &axpy(&x, h, &k3));
                    rk4_sum(&mut x, sixth, [&k1, &k2, &k3, &k4]);
                }
                Some(wv) => {
                    let k1 = eq8_field(&coefficients, s(i), e(i), &x);
                    let l1 = eq8_tangent(&coefficients, s(i), &x, wv);
                    let x2 = axpy(&x, half, &k1);
                    let w2 = axpy(wv, half, &l1);
                    let k2 = eq8_field(&coefficients, s(i + 1), e(i + 1), &x2);
                    let l2 = eq8_tangent(&coefficients, s(i + 1), &x2, &w2);
                    let x3 = axpy(&x, half, &k2);
                    let w3 = axpy(wv, half, &l2);
                    let k3 = eq8_field(&coefficients, s(i + 1), e(i + 1), &x3);
                    let l3 = eq8_tangent(&coefficients, s(i + 1), &x3, &w3);
                    let x4 = axpy(&x, h, &k3);
                    let w4 = axpy(wv, h, &l3);
                    let k4 = eq8_field(&coefficients, s(i + 2), e(i + 2), &x4);
                    let l4 = eq8_tangent(&coefficients, s(i + 2), &x4, &w4);
                    rk4_sum(&mut x, sixth, [&k1, &k2, &k3, &k4]);
                    rk4_sum(wv, sixth, [&l1, &l2, &l3, &l4]);
                }
            }
            if u_range.is_some() {
                x[2].store(&mut u);
                for l in 0..used {
                    ranges[l][0] = ranges[l][0].min(u[l]);
                    ranges[l][1] = ranges[l][1].max(u[l]);
                }
            }
            if let Some(f) = observe.as_deref_mut() {
                let mut lanes_x = [[0.0; 8]; STATE_DIM];
                for (d, v) in x.iter().enumerate() {
                    v.store(&mut lanes_x[d]);
                }
                for (l, lane) in lanes.clone().enumerate() {
                    let state: State = std::array::from_fn(|d| lanes_x[d][l]);
                    f(lane, k, &state);
                }
            }
        }
        let mut out = [0.0; 8];
        let mut store = |v: &[V; STATE_DIM], dst: &mut [State]| {
            for (d, vd) in v.iter().enumerate() {
                vd.store(&mut out);
                for l in 0..used {
                    dst[lanes.start + l][d] = out[l];
                }
            }
        };
        store(&x, states);
        if let (Some(tv), Some(dst)) = (t.as_ref(), tangents.as_deref_mut()) {
            store(tv, dst);
        }
        if let Some(r) = u_range.as_deref_mut() {
            r[lanes.clone()].copy_from_slice(&ranges[..used]);
        }
    }
}

/// Lane-steps per second of the lanes against the scalar RK4 step on one thread, for
/// benchmarks that cannot use criterion (the page's wasm build: `hcrg-bench-lanes`).
/// `benches/lanes.rs` measures the same points natively.
pub mod timing {
    use super::{Backend, LaneError, LaneSet};
    use crate::integrate::rk4;
    use crate::model::{Controls, GearPairParams, GearSystem, State, REST};

    /// Parameter points per measurement: a multiple of every backend's width.
    pub const POINTS: usize = 16;
    /// Steps per mesh period of every point.
    pub const STEPS: usize = 256;

    /// The benchmark's points: Ω = 0.8, 0.85, ... at the paper's other controls, each 50
    /// periods on from rest.
    pub fn points() -> (Vec<GearSystem>, Vec<State>) {
        let params = GearPairParams::paper();
        let systems: Vec<GearSystem> = (0..POINTS)
            .map(|i| {
                let c = Controls {
                    omega: 0.8 + 0.05 * i as f64,
                    ..Controls::default()
                };
                GearSystem::from_controls(&params, &c, STEPS).expect("the paper's controls")
            })
            .collect();
        let states = systems
            .iter()
            .map(|s| {
                let mut x = REST;
                for _ in 0..50 {
                    rk4::period(s, &mut x, |_, _| {});
                }
                x
            })
            .collect();
        (systems, states)
    }

    /// Who integrates: the scalar RK4 step point by point, or lanes on a backend.
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    pub enum Path {
        /// `rk4::period` / `rk4::period_with_tangent`, one point after the other.
        ScalarRk4,
        /// [`LaneSet`] on this backend.
        Lanes(Backend),
    }

    /// Lane-steps (one RK4 step of one point) per second over `periods` mesh periods of
    /// [`points`], state only or with the tangent vector, timed by `now_ms` (a clock in ms).
    pub fn lane_steps_per_second(
        path: Path,
        tangent: bool,
        periods: usize,
        now_ms: &dyn Fn() -> f64,
    ) -> Result<f64, LaneError> {
        let (systems, mut x) = points();
        let mut w = vec![[0.4; 6]; POINTS];
        let set = match path {
            Path::Lanes(b) => Some(LaneSet::with_backend(
                &systems.iter().collect::<Vec<_>>(),
                b,
            )?),
            Path::ScalarRk4 => None,
        };
        let t0 = now_ms();
        for _ in 0..periods {
            match (&set, tangent) {
                (Some(set), false) => set.period(&mut x, None)?,
                (Some(set), true) => set.period_with_tangent(&mut x, &mut w, None)?,
                (None, false) => {
                    for (s, x) in systems.iter().zip(x.iter_mut()) {
                        rk4::period(s, x, |_, _| {});
                    }
                }
                (None, true) => {
                    for ((s, x), w) in systems.iter().zip(x.iter_mut()).zip(w.iter_mut()) {
                        rk4::period_with_tangent(s, x, w, |_, _| {});
                    }
                }
            }
            // keep the tangent finite (the benches halve it too)
            w.iter_mut().flatten().for_each(|v| *v *= 0.5);
        }
        let ms = now_ms() - t0;
        std::hint::black_box(&x);
        Ok((periods * POINTS * STEPS) as f64 / (ms / 1000.0))
    }

    /// Whether `backend`'s lanes end where the scalar RK4 step ends, bit for bit, after
    /// `periods` mesh periods of [`points`] with the tangent vector (the check that goes with
    /// a wasm timing: the lanes did the scalar work).
    pub fn agrees_with_scalar(backend: Backend, periods: usize) -> Result<bool, LaneError> {
        let (systems, start) = points();
        let set = LaneSet::with_backend(&systems.iter().collect::<Vec<_>>(), backend)?;
        let (mut x, mut w) = (start.clone(), vec![[0.4; 6]; POINTS]);
        let (mut sx, mut sw) = (start, w.clone());
        for _ in 0..periods {
            set.period_with_tangent(&mut x, &mut w, None)?;
            for ((s, x), w) in systems.iter().zip(sx.iter_mut()).zip(sw.iter_mut()) {
                rk4::period_with_tangent(s, x, w, |_, _| {});
            }
        }
        let bits = |v: &[State]| -> Vec<u64> { v.iter().flatten().map(|f| f.to_bits()).collect() };
        Ok(bits(&x) == bits(&sx) && bits(&w) == bits(&sw))
    }
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    //! x86_64 lane types. The intrinsics are the IEEE operations of the scalar code: add,
    //! sub, mul (no FMA: the `fma` feature is never enabled here), and the clamp of the dead
    //! zone as `max(−c, x)` then `min(c, ·)`, whose operand order returns x itself for NaN
    //! and for |x| ≤ c, as the scalar `x.max(−c).min(c)` does (see `dead_zone_bits` tests).
    use core::arch::x86_64::*;

    use super::{LaneSet, State};
    use crate::model::system::Arith;

    macro_rules! lane_type {
        ($name:ident, $reg:ty, $width:expr, $feature:literal,
         $add:ident, $sub:ident, $mul:ident, $set1:ident, $loadu:ident, $storeu:ident,
         $max:ident, $min:ident, $xor:ident, $andnot:ident,
         slope: |$a:ident, $c:ident, $one:ident| $slope:expr) => {
            /// f64 lanes in one register.
            #[derive(Debug, Clone, Copy)]
            pub struct $name($reg);

            impl std::ops::Add for $name {
                type Output = Self;
                #[inline(always)]
                fn add(self, o: Self) -> Self {
                    // SAFETY: only used inside functions compiled with the feature (run_*),
                    // after `Backend::available` detected it.
                    Self(unsafe { $add(self.0, o.0) })
                }
            }
            impl std::ops::Sub for $name {
                type Output = Self;
                #[inline(always)]
                fn sub(self, o: Self) -> Self {
                    // SAFETY: as for add.
                    Self(unsafe { $sub(self.0, o.0) })
                }
            }
            impl std::ops::Mul for $name {
                type Output = Self;
                #[inline(always)]
                fn mul(self, o: Self) -> Self {
                    // SAFETY: as for add.
                    Self(unsafe { $mul(self.0, o.0) })
                }
            }
            impl Arith for $name {
                #[inline(always)]
                fn splat(v: f64) -> Self {
                    // SAFETY: as for add.
                    Self(unsafe { $set1(v) })
                }
                #[inline(always)]
                fn dead_zone(self, c: Self) -> Self {
                    // SAFETY: as for add.
                    unsafe {
                        let minus_c = $xor(c.0, $set1(-0.0));
                        let clamped = $min(c.0, $max(minus_c, self.0));
                        Self($sub(self.0, clamped))
                    }
                }
                #[inline(always)]
                fn dead_zone_slope(self, c: Self) -> Self {
                    // SAFETY: as for add.
                    unsafe {
                        let $a = $andnot($set1(-0.0), self.0);
                        let $c = c.0;
                        let $one = $set1(1.0);
                        Self($slope)
                    }
                }
            }
            impl super::Lane for $name {
                const WIDTH: usize = $width;
                #[inline(always)]
                fn load(v: &[f64]) -> Self {
                    assert!(v.len() >= $width);
                    // SAFETY: the slice holds WIDTH values (asserted); unaligned load.
                    Self(unsafe { $loadu(v.as_ptr()) })
                }
                #[inline(always)]
                fn store(self, out: &mut [f64]) {
                    assert!(out.len() >= $width);
                    // SAFETY: as for load.
                    unsafe { $storeu(out.as_mut_ptr(), self.0) }
                }
            }
        };
    }

    lane_type!(F64x2, __m128d, 2, "sse2",
        _mm_add_pd, _mm_sub_pd, _mm_mul_pd, _mm_set1_pd, _mm_loadu_pd, _mm_storeu_pd,
        _mm_max_pd, _mm_min_pd, _mm_xor_pd, _mm_andnot_pd,
        slope: |a, c, one| _mm_and_pd(_mm_cmpgt_pd(a, c), one));
    lane_type!(F64x4, __m256d, 4, "avx",
        _mm256_add_pd, _mm256_sub_pd, _mm256_mul_pd, _mm256_set1_pd, _mm256_loadu_pd,
        _mm256_storeu_pd, _mm256_max_pd, _mm256_min_pd, _mm256_xor_pd, _mm256_andnot_pd,
        slope: |a, c, one| _mm256_and_pd(_mm256_cmp_pd::<_CMP_GT_OQ>(a, c), one));
    lane_type!(F64x8, __m512d, 8, "avx512f",
        _mm512_add_pd, _mm512_sub_pd, _mm512_mul_pd, _mm512_set1_pd, _mm512_loadu_pd,
        _mm512_storeu_pd, _mm512_max_pd, _mm512_min_pd, xor512, andnot512,
        slope: |a, c, one| _mm512_maskz_mov_pd(_mm512_cmp_pd_mask::<_CMP_GT_OQ>(a, c), one));

    /// Sign flip by xor (AVX-512F has no `_pd` xor without AVX-512DQ).
    #[inline(always)]
    unsafe fn xor512(a: __m512d, b: __m512d) -> __m512d {
        _mm512_castsi512_pd(_mm512_xor_si512(
            _mm512_castpd_si512(a),
            _mm512_castpd_si512(b),
        ))
    }

    /// `!a & b` (AVX-512F has no `_pd` andnot without AVX-512DQ).
    #[inline(always)]
    unsafe fn andnot512(a: __m512d, b: __m512d) -> __m512d {
        _mm512_castsi512_pd(_mm512_andnot_si512(
            _mm512_castpd_si512(a),
            _mm512_castpd_si512(b),
        ))
    }

    /// The lane loop compiled with AVX.
    #[target_feature(enable = "avx")]
    pub(super) unsafe fn run_avx(
        set: &LaneSet,
        states: &mut [State],
        tangents: Option<&mut [State]>,
        u_range: Option<&mut [[f64; 2]]>,
        observe: Option<super::Observer<'_>>,
    ) {
        super::run_groups::<F64x4>(set, states, tangents, u_range, observe)
    }

    /// The lane loop compiled with AVX-512F.
    #[target_feature(enable = "avx512f")]
    pub(super) unsafe fn run_avx512(
        set: &LaneSet,
        states: &mut [State],
        tangents: Option<&mut [State]>,
        u_range: Option<&mut [[f64; 2]]>,
        observe: Option<super::Observer<'_>>,
    ) {
        super::run_groups::<F64x8>(set, states, tangents, u_range, observe)
    }
}

#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
mod wasm {
    //! wasm32 `simd128` f64x2. `f64x2_pmax(a, b)` is `a < b ? b : a` and `f64x2_pmin(a, b)`
    //! is `b < a ? b : a`, so the clamp below returns x itself for NaN and |x| ≤ c, as the
    //! scalar dead zone does.
    use core::arch::wasm32::*;

    use crate::model::system::Arith;

    /// Two f64 lanes.
    #[derive(Debug, Clone, Copy)]
    pub struct F64x2(v128);

    impl std::ops::Add for F64x2 {
        type Output = Self;
        #[inline(always)]
        fn add(self, o: Self) -> Self {
            Self(f64x2_add(self.0, o.0))
        }
    }
    impl std::ops::Sub for F64x2 {
        type Output = Self;
        #[inline(always)]
        fn sub(self, o: Self) -> Self {
            Self(f64x2_sub(self.0, o.0))
        }
    }
    impl std::ops::Mul for F64x2 {
        type Output = Self;
        #[inline(always)]
        fn mul(self, o: Self) -> Self {
            Self(f64x2_mul(self.0, o.0))
        }
    }
    impl Arith for F64x2 {
        #[inline(always)]
        fn splat(v: f64) -> Self {
            Self(f64x2_splat(v))
        }
        #[inline(always)]
        fn dead_zone(self, c: Self) -> Self {
            let minus_c = f64x2_neg(c.0);
            let clamped = f64x2_pmin(f64x2_pmax(self.0, minus_c), c.0);
            Self(f64x2_sub(self.0, clamped))
        }
        #[inline(always)]
        fn dead_zone_slope(self, c: Self) -> Self {
            let outside = f64x2_gt(f64x2_abs(self.0), c.0);
            Self(v128_and(outside, f64x2_splat(1.0)))
        }
    }
    impl super::Lane for F64x2 {
        const WIDTH: usize = 2;
        #[inline(always)]
        fn load(v: &[f64]) -> Self {
            Self(f64x2(v[0], v[1]))
        }
        #[inline(always)]
        fn store(self, out: &mut [f64]) {
            out[0] = f64x2_extract_lane::<0>(self.0);
            out[1] = f64x2_extract_lane::<1>(self.0);
        }
    }
}
