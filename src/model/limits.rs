//! Every bound on the size of a request, each with its reason. A stricter bound of one consumer
//! (the page) is its own constant here, saying why.

use super::range::Range;

/// A physical magnitude that sizes the pair (Ω, module, masses, inertias, k_0, input power,
/// b_c) and the CLI's flags for them: finite and > 0. Each one divides, or is under a square
/// root, in the dimensionless constants of Eq. 8 (Eq. 6), so zero or less leaves them
/// meaningless.
pub const POSITIVE: Range = Range::open_closed(0.0, f64::INFINITY);

/// A physical magnitude that may vanish (bearing stiffness, damping and clearance, e_a, b_n,
/// ζ_m) and the CLI's flags for them: finite and >= 0. Zero switches its effect off; below
/// zero it has no physical meaning (a stiffness or damping that feeds energy in, clearances
/// that overlap).
pub const NON_NEGATIVE: Range = Range::closed(0.0, f64::INFINITY);

/// Teeth of each gear of the pair the model accepts: at least 5, where the involute pair still
/// meshes at all (the geometry's TVMS asks for more, `gear::geometry::MIN_TEETH`).
pub const MODEL_TEETH: Range = Range::counts(5, u32::MAX as usize);

/// Pressure angle α, rad: (0, 1) (up to about 57°). Its cosine sets the base circle and the
/// line of action (Eq. 1); at 0 there is no base circle, and past 1 rad no spur pair meshes.
pub const PRESSURE_ANGLE_RAD: Range = Range::open(0.0, 1.0);

/// RK4 steps per mesh period N. At least 8: fewer cannot follow the mesh period's own
/// harmonics; at most 65536: beyond it round-off in τ = kh outgrows the truncation error.
pub const STEPS_PER_PERIOD: Range = Range::counts(8, 65_536);

/// Sampled mesh periods. At least 4: the period-n detection compares the second half of the
/// section with itself; at most 100000 so one request stays bounded in time and memory.
pub const SAMPLED_PERIODS: Range = Range::counts(4, 100_000);

/// Transient mesh periods discarded before sampling: at most a million (minutes of work at
/// the default 256 steps), so a typo cannot start a run of hours.
pub const TRANSIENT_PERIODS: Range = Range::counts(0, 1_000_000);

/// Values of one sweep per direction: at most 100000 (every column keeps its Poincaré samples
/// in memory).
pub const SWEEP_POINTS: Range = Range::counts(1, 100_000);

/// The page's stricter bound on sweep points: 20000 columns of up to 100 Poincaré samples each
/// are what one browser tab keeps and redraws at every zoom without stalling.
pub const PAGE_SWEEP_POINTS: Range = Range::counts(1, 20_000);

/// Fewest sampled periods the CLI accepts: 8, twice the library's floor, so the period-n
/// detection of `classify` and the figures has at least four repeats to compare.
pub const CLI_MIN_SAMPLED_PERIODS: usize = 8;

/// Fewest RK4 steps per period the CLI accepts: 16, twice the library's floor, so a command
/// line never produces a run too coarse to draw.
pub const CLI_MIN_STEPS_PER_PERIOD: usize = 16;

/// `hcrg figures --density`, the share of each figure's sweep points computed: (0, 1]. More
/// than all of them is not a thinning, and at zero no point is left.
pub const CLI_FIGURE_DENSITY: Range = Range::open_closed(0.0, 1.0);

/// Relative tolerance of the CLI's Dormand-Prince 5(4) (`--rtol`): 1e-14 to 1e-2. Tighter
/// asks for less than f64 round-off accumulates over the steps of a period (the step size
/// collapses); looser is no longer a cross-check of RK4.
pub const CLI_RTOL: Range = Range::closed(1e-14, 1e-2);

/// Angle samples per mesh period of `hcrg tvms`: 16 (a Fourier fit of order 8 needs more than
/// 2 × 8) to 100000 (a curve file a spreadsheet still opens). The library's own bounds are
/// `gear::tvms::MIN_SAMPLES`..`MAX_SAMPLES`.
pub const CLI_TVMS_SAMPLES: Range = Range::counts(16, 100_000);

/// Fourier orders of `hcrg tvms`'s fit: 1 to 64.
pub const CLI_TVMS_ORDER: Range = Range::counts(1, 64);
/// Values of a design study (`hcrg design --points`; each a TVMS and a steady state, about
/// 25 ms, so 10 000 is some minutes on one core), and speeds of a Campbell diagram
/// (`hcrg campbell --points`).
pub const CLI_DESIGN_POINTS: Range = Range::counts(1, 10_000);

/// Values of the page's design study (`#study-points`): each is a TVMS and a steady state in
/// the panel's worker (about 60 ms in wasm), so 201 values take some seconds.
pub const PAGE_DESIGN_POINTS: Range = Range::counts(2, 201);

/// Input power P of the page's kW box, its `kw=` link key, the worker's `SetLoad` and the
/// CLI's `--power-kw` (and the power a `--torque-nm` or a typed torque comes to): 0.01 kW to
/// 20000 kW, 1/20000 to 100 times the paper's 200 kW. Below 10 W the mean mesh force of the
/// paper's pair at Ω = 1 (0.18 N) is lost in the excitation of the transmission error
/// (e_a k_0 ≈ 2.8 kN), so K_v = F_d / F_m (~10⁴) means nothing; above 20 MW its static
/// deflection F_m / k_0 at Ω = 1 is about 60 b_c (0.6 mm), past any tooth's elastic range: a
/// typed zero too many, not a load.
pub const POWER_KW: Range = Range::closed(0.01, 20_000.0);
