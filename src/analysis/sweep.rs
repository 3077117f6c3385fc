//! Parameter sweeps (bifurcation diagrams): the plan in chunks, the family of systems, and the
//! continued sweep (`run_branches` (native), [`continuation`]).

use serde::{Deserialize, Serialize};

/// A swept parameter: one control of Eq. 8, or both bearing clearances at once (the CLI's
/// `--param bearing`), or a design input: a gear geometry input (its TVMS recomputed at every
/// value) or the pinion speed in rpm. Name, symbol, range and how it sets [`Controls`] come
/// from the control's one definition ([`Control`]), a geometry input's from [`GeometryField`].
/// On the wire it is its name ("omega", "bearing", "addendum", "rpm").
///
/// A design input does not set the controls ([`SweepParam::apply`] leaves them); its values
/// are solved by [`crate::analysis::design::DesignFamily`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SweepParam {
    /// One control.
    Control(Control),
    /// b̄ = b̄_1 = b̄_2.
    BothBearings,
    /// A gear geometry input (one of [`VARIABLE_FIELDS`]), in its flag's unit.
    Geometry(GeometryField),
    /// n₁, the pinion speed in rpm (Ω through the pair's natural frequency).
    Rpm,
}

/// Sweep direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// The parameter increases along the sweep (`from` → `to`).
    Up,
    /// The parameter decreases along the sweep (`to` → `from`).
    Down,
}

use crate::analysis::design::VARIABLE_FIELDS;
use crate::gear::GeometryField;
use crate::model::{
    Control, ControlError, Controls, DimensionlessSystem, GearPairParams, GearSystem, ModelError,
};

#[cfg(not(target_arch = "wasm32"))]
use super::continuation::Branch;
use super::continuation::{self, Family};
use super::window::WindowError;
use super::Window;

#[allow(non_upper_case_globals)]
impl SweepParam {
    /// Ω.
    pub const Omega: SweepParam = SweepParam::Control(Control::Omega);
    /// b.
    pub const B: SweepParam = SweepParam::Control(Control::B);
    /// ζ_m.
    pub const Zeta: SweepParam = SweepParam::Control(Control::Zeta);
    /// F_e.
    pub const Fe: SweepParam = SweepParam::Control(Control::Fe);
    /// b̄ = b̄_1 = b̄_2.
    pub const Bearing: SweepParam = SweepParam::BothBearings;
}

/// The design inputs a sweep, a map axis or a branch can vary: the gear geometry inputs of a
/// design study ([`VARIABLE_FIELDS`]), then the pinion speed.
pub const DESIGN_PARAMS: [SweepParam; 9] = {
    let f = VARIABLE_FIELDS;
    [
        SweepParam::Geometry(f[0]),
        SweepParam::Geometry(f[1]),
        SweepParam::Geometry(f[2]),
        SweepParam::Geometry(f[3]),
        SweepParam::Geometry(f[4]),
        SweepParam::Geometry(f[5]),
        SweepParam::Geometry(f[6]),
        SweepParam::Geometry(f[7]),
        SweepParam::Rpm,
    ]
};

impl SweepParam {
    /// The control parameters (what the page sweeps and maps), in the CLI's order; the
    /// design inputs follow in [`DESIGN_PARAMS`].
    pub const ALL: [SweepParam; 5] = [
        SweepParam::Omega,
        SweepParam::B,
        SweepParam::Zeta,
        SweepParam::Fe,
        SweepParam::Bearing,
    ];

    /// The controls this parameter sets (the first one stands for it: key, range); none for
    /// a design input.
    pub fn controls(&self) -> &'static [Control] {
        match self {
            SweepParam::Control(c) => {
                let all: &'static [Control; 6] = &Control::ALL;
                std::slice::from_ref(&all[*c as usize])
            }
            SweepParam::BothBearings => Control::Bearing1.linked(false),
            SweepParam::Geometry(_) | SweepParam::Rpm => &[],
        }
    }

    /// Whether this is a design input (a geometry input or the speed in rpm), solved by
    /// [`crate::analysis::design::DesignFamily`] rather than over fixed physical inputs.
    pub const fn is_design(&self) -> bool {
        matches!(self, SweepParam::Geometry(_) | SweepParam::Rpm)
    }

    /// CLI / URL name: the control's key, "bearing", the geometry input's flag
    /// ([`GeometryField::key`]) or "rpm".
    pub const fn name(&self) -> &'static str {
        match self {
            SweepParam::Control(c) => c.key(),
            SweepParam::BothBearings => "bearing",
            SweepParam::Geometry(f) => f.key(),
            SweepParam::Rpm => "rpm",
        }
    }

    /// Symbol in the paper: the control's, "b̄" for both bearings, the geometry input's
    /// ([`GeometryField::symbol`]) or "n₁".
    pub fn symbol(&self) -> &'static str {
        match self {
            SweepParam::Control(c) => c.symbol(),
            SweepParam::BothBearings => "b̄",
            SweepParam::Geometry(f) => f.symbol(),
            SweepParam::Rpm => "n₁",
        }
    }

    /// What it is: the control's meaning, "bearing half clearance (both bearings)", the
    /// geometry input's, or "pinion speed, rpm".
    pub fn meaning(&self) -> &'static str {
        match self {
            SweepParam::Control(c) => c.meaning(),
            SweepParam::BothBearings => "bearing half clearance (both bearings)",
            SweepParam::Geometry(f) => f.meaning(),
            SweepParam::Rpm => "pinion speed, rpm",
        }
    }

    /// Parse a CLI / URL name: a control parameter ([`Self::ALL`]) or a design input
    /// ([`DESIGN_PARAMS`]).
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL
            .into_iter()
            .chain(DESIGN_PARAMS)
            .find(|p| p.name() == name)
    }

    /// Parse the name of a control parameter only ([`Self::ALL`]: what the page sweeps and
    /// maps; a design input's name gives `None`).
    pub fn parse_control(name: &str) -> Option<Self> {
        Self::parse(name).filter(|p| !p.is_design())
    }

    /// `base` with this parameter set to `value` (`bearing` sets b̄_1 = b̄_2: b̄_2 follows
    /// b̄_1, [`Controls::set_linked`]); a design input leaves the controls as they are.
    pub fn apply(&self, base: &Controls, value: f64) -> Controls {
        match self {
            SweepParam::Control(c) => base.with(*c, value),
            SweepParam::BothBearings => base.with_linked(Control::Bearing1, value, false),
            SweepParam::Geometry(_) | SweepParam::Rpm => *base,
        }
    }
}

impl Serialize for SweepParam {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for SweepParam {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        SweepParam::parse(&name)
            .ok_or_else(|| serde::de::Error::custom(format!("unknown sweep parameter \"{name}\"")))
    }
}

impl Direction {
    /// The direction's name on the wire, in CSV files and on the CLI ("up", "down").
    pub fn name(&self) -> &'static str {
        match self {
            Direction::Up => "up",
            Direction::Down => "down",
        }
    }
}

/// Values solved per continuation chunk (fixed, so results never depend on the worker count).
pub const CHUNK_LEN: usize = 20;
/// Values in the first chunk of each direction: short, so the first columns reach the screen
/// quickly; fixed like [`CHUNK_LEN`], so results still never depend on the worker count.
pub const FIRST_CHUNK_LEN: usize = 5;

/// Where each chunk starts: 0, then every [`CHUNK_LEN`] values after the first chunk.
fn chunk_starts(len: usize) -> impl Iterator<Item = usize> {
    std::iter::once(0)
        .chain((FIRST_CHUNK_LEN..len).step_by(CHUNK_LEN))
        .filter(move |s| *s < len.max(1))
}

/// Values of the preceding chunk re-solved (not reported) to bring the continuation onto its
/// branch before a chunk's first value.
pub const LEAD_IN: usize = 3;

/// One unit of sweep work: a run of consecutive values in sweep order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChunkPlan {
    /// The swept control of Eq. 8.
    pub param: SweepParam,
    /// The direction this chunk belongs to.
    pub direction: Direction,
    /// Position of this chunk in its direction (0 = first).
    pub index: usize,
    /// Values solved before `values` and not reported (continuation lead-in).
    pub lead_in: Vec<f64>,
    /// Values reported, in sweep order.
    pub values: Vec<f64>,
    /// Restart every value from rest instead of continuing.
    pub reset: bool,
}

/// The `points` equally spaced values of [from, to].
pub fn grid(from: f64, to: f64, points: usize) -> Vec<f64> {
    if points == 1 {
        return vec![from];
    }
    (0..points)
        .map(|i| from + (to - from) * i as f64 / (points - 1) as f64)
        .collect()
}

/// Split a sweep over `points` values of [from, to] into chunks per direction: the first of
/// [`FIRST_CHUNK_LEN`] values, the rest of [`CHUNK_LEN`].
pub fn plan_chunks(
    param: SweepParam,
    from: f64,
    to: f64,
    points: usize,
    directions: &[Direction],
    reset: bool,
) -> Vec<ChunkPlan> {
    let up = grid(from, to, points);
    let mut plans = Vec::new();
    for &direction in directions {
        let order: Vec<f64> = match direction {
            Direction::Up => up.clone(),
            Direction::Down => up.iter().rev().copied().collect(),
        };
        for (index, start) in chunk_starts(order.len()).enumerate() {
            let end = (start
                + if start == 0 {
                    FIRST_CHUNK_LEN
                } else {
                    CHUNK_LEN
                })
            .min(order.len());
            let lead = if reset { 0 } else { start.min(LEAD_IN) };
            plans.push(ChunkPlan {
                param,
                direction,
                index,
                lead_in: order[start - lead..start].to_vec(),
                values: order[start..end].to_vec(),
                reset,
            });
        }
    }
    plans
}

/// One column of a sweep result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepPoint {
    /// The direction of the sweep this column belongs to.
    pub direction: Direction,
    /// The swept parameter's value (dimensionless, as in Eq. 8).
    pub value: f64,
    /// Poincaré samples (u, u').
    pub poincare: Vec<[f64; 2]>,
    /// The motion classified from the section and the exponent.
    pub motion: super::classify::Motion,
    /// Largest Lyapunov exponent of Eq. 8 at this value, per unit τ.
    pub lle: f64,
    /// Dynamic factor K_v = max F_d / F_m over the value's window, or over one period of its
    /// confirmed orbit (`engineering::MeshForcePeaks`); 0 when diverged.
    pub dynamic_factor: f64,
}

/// Why a sweep could not be run: a value's controls out of range, a window outside its
/// limits, a physically meaningless system, or (never expected) a direction's walker that did
/// not finish.
#[derive(Debug, Clone, PartialEq)]
pub enum SweepRunError {
    /// A control (the swept one at some value, or a fixed one) outside its range.
    Control(ControlError),
    /// The window outside its limits.
    Window(WindowError),
    /// Physical parameters that make the system meaningless.
    Model(ModelError),
    /// A direction's walker ended without a result (a worker died).
    Unfinished(Direction),
    /// The value gives no pair to solve (a design input's impossible geometry, or a speed
    /// outside Ω's range): the sweep writes the value as [`Motion::Invalid`](super::Motion)
    /// and goes on from rest.
    Invalid(String),
    /// A design input given where only a control can be swept (a family over fixed physical
    /// inputs, [`family`]).
    NotAControl(SweepParam),
}

impl std::fmt::Display for SweepRunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SweepRunError::Control(e) => write!(f, "{e}"),
            SweepRunError::Window(e) => write!(f, "window: {e}"),
            SweepRunError::Model(e) => write!(f, "{e}"),
            SweepRunError::Unfinished(d) => write!(f, "the {} sweep did not finish", d.name()),
            SweepRunError::Invalid(why) => write!(f, "{why}"),
            SweepRunError::NotAControl(p) => write!(
                f,
                "{} is a design input: it is swept over a gear geometry, not over fixed \
                 physical inputs",
                p.name()
            ),
        }
    }
}

impl std::error::Error for SweepRunError {}

impl From<ControlError> for SweepRunError {
    fn from(e: ControlError) -> Self {
        SweepRunError::Control(e)
    }
}

impl From<WindowError> for SweepRunError {
    fn from(e: WindowError) -> Self {
        SweepRunError::Window(e)
    }
}

impl From<ModelError> for SweepRunError {
    fn from(e: ModelError) -> Self {
        SweepRunError::Model(e)
    }
}

/// The system at each value of `param` over `base` (controls validated), on `steps` steps per
/// period: the [`Family`] a sweep of the page's and CLI's controls runs over.
pub fn family<'a>(
    params: &'a GearPairParams,
    base: Controls,
    param: SweepParam,
    steps: u32,
) -> impl Family + 'a {
    ControlFamily {
        params,
        base,
        param,
        steps,
    }
}

/// [`family`]: one swept control over fixed others.
pub(crate) struct ControlFamily<'a> {
    pub(crate) params: &'a GearPairParams,
    pub(crate) base: Controls,
    pub(crate) param: SweepParam,
    pub(crate) steps: u32,
}

impl Family for ControlFamily<'_> {
    fn system_at(&self, v: f64) -> Result<GearSystem, SweepRunError> {
        Ok(GearSystem::new(self.constants_at(v)?, self.steps as usize))
    }

    fn constants_at(&self, v: f64) -> Result<DimensionlessSystem, SweepRunError> {
        if self.param.is_design() {
            return Err(SweepRunError::NotAControl(self.param));
        }
        let c = self.param.apply(&self.base, v);
        c.validate()?;
        Ok(DimensionlessSystem::derive(
            &self.params.with_controls(&c),
            c.omega,
        )?)
    }
}

/// Solve one chunk speculatively (from rest through its lead-in, then continuation;
/// [`continuation::solve_chunk`] with no start) and return its columns: what the page's
/// workers serve today. Its error is the wire's message (`protocol` sends it as text); to
/// follow the true predecessor use [`continuation::solve_chunk`] with `Some(start)` and
/// [`continuation::accepts`].
pub fn run_chunk(
    params: &GearPairParams,
    base: &Controls,
    plan: &ChunkPlan,
    window: &Window,
) -> Result<Vec<SweepPoint>, String> {
    let f = family(params, *base, plan.param, window.steps_per_period);
    continuation::solve_chunk(&f, plan, window, None)
        .map(|c| c.sweep_points())
        .map_err(|e| e.to_string())
}

/// The sweep as a continuation on all cores ([`continuation::run_continued`]), one
/// [`Branch`] per direction in plan order: equal to the sequential continuation bit for bit for
/// any thread count. `progress` is told each chunk as it is final.
#[cfg(not(target_arch = "wasm32"))]
pub fn run_branches(
    params: &GearPairParams,
    base: &Controls,
    window: &Window,
    plans: &[ChunkPlan],
    progress: impl Fn(&ChunkPlan) + Sync,
) -> Result<Vec<Branch>, SweepRunError> {
    let Some(first) = plans.first() else {
        return Ok(Vec::new());
    };
    let f = family(params, *base, first.param, window.steps_per_period);
    continuation::run_continued(&f, plans, window, progress)
}

/// [`run_branches`] as columns, the directions one after the other.
#[cfg(not(target_arch = "wasm32"))]
pub fn run_continuation(
    params: &GearPairParams,
    base: &Controls,
    window: &Window,
    plans: &[ChunkPlan],
    progress: impl Fn(&ChunkPlan) + Sync,
) -> Result<Vec<SweepPoint>, SweepRunError> {
    Ok(run_branches(params, base, window, plans, progress)?
        .into_iter()
        .flat_map(|b| b.points.into_iter().map(|p| p.point))
        .collect())
}

/// A whole sweep as the user specifies it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepSpec {
    /// The swept control of Eq. 8.
    pub param: SweepParam,
    /// First value of the range (dimensionless, as in Eq. 8).
    pub from: f64,
    /// Last value of the range.
    pub to: f64,
    /// Values per direction, evenly spaced from `from` to `to`.
    pub points: usize,
    /// The directions swept, each continued on its own (up, down or both for hysteresis).
    pub directions: Vec<Direction>,
    /// Restart every value from rest instead of continuing from the previous value.
    pub reset: bool,
}

/// A sweep input out of range; `field` is "from", "to" or "points".
#[derive(Debug, Clone, PartialEq)]
pub struct SweepError {
    /// The input at fault: "from", "to" or "points".
    pub field: &'static str,
    /// What is wrong with it, as one line.
    pub message: String,
}

/// Most values one sweep may have per direction (`model::limits::SWEEP_POINTS`).
pub const MAX_POINTS: usize = crate::model::limits::SWEEP_POINTS.high as usize;

impl SweepSpec {
    /// Check the range and the count against the swept control's allowed range.
    pub fn validate(&self, base: &Controls) -> Result<(), SweepError> {
        let err = |field, message: String| Err(SweepError { field, message });
        if !self.from.is_finite() {
            return err(
                "from",
                format!("must be a finite number, got {}", self.from),
            );
        }
        if !self.to.is_finite() {
            return err("to", format!("must be a finite number, got {}", self.to));
        }
        if self.points == 0 || self.points > MAX_POINTS {
            return err(
                "points",
                format!("must be in [1, {MAX_POINTS}], got {}", self.points),
            );
        }
        if self.from > self.to || (self.from == self.to && self.points > 1) {
            return err(
                "from",
                format!("need from < to, got {} and {}", self.from, self.to),
            );
        }
        if self.directions.is_empty() {
            return err("points", "no direction chosen".into());
        }
        for (field, v) in [("from", self.from), ("to", self.to)] {
            if let Err(e) = self.param.apply(base, v).validate() {
                return err(field, e.message());
            }
        }
        Ok(())
    }

    /// The chunks of this sweep ([`plan_chunks`]).
    pub fn plan(&self) -> Vec<ChunkPlan> {
        plan_chunks(
            self.param,
            self.from,
            self.to,
            self.points,
            &self.directions,
            self.reset,
        )
    }
}
