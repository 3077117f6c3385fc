//! Messages between the page and its web workers (serde), shared by both sides.
//!
//! The page sends a [`Request`]; a worker answers with a [`Response`]. Bulk numeric data
//! (waveform, phase portrait, Poincaré points, spectrum, sweep columns) are plain `Vec<f64>`
//! here; the worker copies them into `Float64Array`s and transfers their buffers.

use serde::{Deserialize, Serialize};

pub mod study;
pub use study::StudyRequest;

pub use crate::analysis::classify::Motion;
pub use crate::analysis::continuation::{BranchPoint, Carry, Extrema, Route};
pub use crate::analysis::events::{Event, EventKind};
pub use crate::analysis::gear_branch::{BranchField, BranchResult, BranchSpec};
pub use crate::analysis::impact::ImpactRegime;
pub use crate::analysis::live::Summary;
pub use crate::analysis::sweep::{ChunkPlan, Direction, SweepParam};
pub use crate::analysis::Window;
pub use crate::model::{Controls, State};
pub use basins::{BasinAnswer, BasinAttractor, BasinLabel, FractionValue};

pub mod basins;

/// A page -> worker message.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Request {
    /// Solve one parameter set for the live panel. `reset` restarts from rest instead of
    /// continuing from the last steady state.
    Live {
        /// Request id, echoed by the answer.
        id: u64,
        /// The controls of this request.
        controls: Controls,
        /// Integration window.
        window: Window,
        /// Restart from rest instead of continuing.
        reset: bool,
        /// Start from this state instead (a stable orbit's section state picked on a computed
        /// branch: the panel then shows that orbit); overrides `reset`.
        #[serde(default)]
        start: Option<State>,
    },
    /// Choose the mesh stiffness of every later request: the paper's Table 2, or the TVMS
    /// computed from a gear geometry (which also sets the teeth, module and pressure angle).
    /// The input power set by [`Request::SetLoad`] stays. The live state restarts from rest.
    /// Answered by [`Response::Stiffness`].
    SetStiffness {
        /// Request id, echoed by the answer.
        id: u64,
        /// The stiffness to use.
        source: StiffnessSource,
    },
    /// Set the input power P of every later request: the pair's `input_power_w` becomes
    /// `model::units::power_w_from_kw(power_kw)`, the CLI's `--power-kw` conversion, so page
    /// and CLI solve the same pair bit for bit. Checked against `model::limits::POWER_KW`. The
    /// live state continues (a load change is like a control change). Answered by
    /// [`Response::Load`].
    SetLoad {
        /// Request id, echoed by the answer.
        id: u64,
        /// P, kW.
        power_kw: f64,
    },
    /// Solve one continuation chunk of a sweep (see `analysis::sweep::plan_chunks` and
    /// `analysis::continuation::solve_chunk`). Answered by [`Response::SweepChunk`].
    SweepChunk {
        /// Request id, echoed by the answer.
        id: u64,
        /// The chunk to solve.
        chunk: ChunkPlan,
        /// Fixed values of the controls (the swept one is set per value).
        base: Controls,
        /// Integration window.
        window: Window,
        /// Where the chunk's first value starts: `None` = speculatively, from rest through the
        /// chunk's lead-in; `Some` = the true predecessor's exit (the lead-in is skipped).
        #[serde(default)]
        start: Option<Carry>,
    },
    /// The bifurcation events (`analysis::events::events_in`) between the neighbouring values
    /// `pairs[0]..pairs[1]` of `points`, a stretch of one finished branch. Answered by
    /// [`Response::SweepEvents`].
    SweepEvents {
        /// Request id, echoed by the answer.
        id: u64,
        /// The swept parameter.
        param: SweepParam,
        /// The branch's direction.
        direction: Direction,
        /// Fixed values of the controls.
        base: Controls,
        /// Integration window of the sweep.
        window: Window,
        /// The stretch of the branch: the pairs and [`EVENT_CONTEXT`] values either side (their
        /// Poincaré samples may be left empty: event detection reads the section size).
        points: Vec<BranchPoint>,
        /// The pairs (i, i + 1) to examine, i in `pairs[0]..pairs[1]` (indices into `points`).
        pairs: [usize; 2],
    },
    /// Continue the periodic orbits of `spec` (`analysis::gear_branch::orbit_branches`, what
    /// `hcrg branch` runs); answered by [`Response::Branch`].
    Branch {
        /// Request id, echoed by the answer.
        id: u64,
        /// The swept control, its range and the start.
        spec: BranchSpec,
        /// Fixed values of the other controls.
        base: Controls,
        /// Integration window.
        window: Window,
    },
    /// One orbit of a computed branch as a phase portrait
    /// (`analysis::gear_branch::orbit_path`); answered by [`Response::Orbit`].
    Orbit {
        /// Request id, echoed by the answer.
        id: u64,
        /// The swept control.
        param: SweepParam,
        /// Its value at the orbit.
        value: f64,
        /// Fixed values of the other controls.
        base: Controls,
        /// Integration window.
        window: Window,
        /// The orbit's state on the section τ = 0 mod T.
        state: State,
        /// Its period in mesh periods.
        period: usize,
    },
    /// Solve rows of a regime map (`analysis::map::solve_rows`); answered by
    /// [`Response::MapRows`].
    MapRows {
        /// Request id, echoed by the answer.
        id: u64,
        /// The map's axes and direction.
        grid: MapGrid,
        /// Fixed values of the other controls.
        base: Controls,
        /// Integration window.
        window: Window,
        /// Indices into the y axis of the rows to solve.
        rows: Vec<usize>,
    },
    /// Vary one geometry input at the live operating point (`analysis::design::design_study`,
    /// what `hcrg design` runs); answered by [`Response::DesignStudy`].
    DesignStudy {
        /// Request id, echoed by the answer.
        id: u64,
        /// The study.
        study: StudyRequest,
    },
    /// The Campbell diagram of the pair in use (`analysis::campbell::campbell`, what `hcrg
    /// campbell` runs); answered by [`Response::Campbell`].
    Campbell {
        /// Request id, echoed by the answer.
        id: u64,
        /// Lowest pinion speed, rpm.
        rpm_from: f64,
        /// Highest pinion speed, rpm.
        rpm_to: f64,
        /// Speeds, ends included.
        points: usize,
    },
    /// The bifurcation curves of one kind in a map's two parameters over its box
    /// (`analysis::map::curves_over`, what `hcrg map --curves` draws); answered by
    /// [`Response::MapCurves`].
    MapCurves {
        /// Request id, echoed by the answer.
        id: u64,
        /// The map's axes.
        grid: MapGrid,
        /// Fixed values of the other controls.
        base: Controls,
        /// Integration window.
        window: Window,
        /// The curves' kind.
        curve: crate::analysis::curve::CurveKind,
    },
    /// Label rows of a basins plane as `hcrg basins` does (`basins::prepare`, once per worker
    /// and box, then `basins::label_rows`); answered by [`Response::BasinRows`].
    BasinRows {
        /// Request id, echoed by the answer.
        id: u64,
        /// The box of starts.
        plane: crate::analysis::basins::Plane,
        /// The controls.
        base: Controls,
        /// Integration window.
        window: Window,
        /// The rows (u0' indices) to label.
        rows: Vec<usize>,
    },
    /// Basin fractions along a parameter (`basins::fractions`, `hcrg basins --param …
    /// --fractions`); answered by [`Response::BasinFractions`].
    BasinFractions {
        /// Request id, echoed by the answer.
        id: u64,
        /// The parameter, its values, the box and the samples.
        spec: crate::analysis::basins::FractionSpec,
        /// Fixed values of the other controls.
        base: Controls,
        /// Integration window.
        window: Window,
    },
}

/// Values a [`Request::SweepEvents`] stretch carries beyond its pairs on either side: event
/// detection looks at up to `events::CRISIS_SPAN` (3) values around a pair for a persistent
/// size jump, so a stretch with this many gives exactly what the whole branch gives.
pub const EVENT_CONTEXT: usize = 4;

/// A solved sweep chunk: its columns, what its first value started from (`entry`), what its
/// last value hands on (`exit`), and each value's branch data for event detection.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChunkAnswer {
    /// The columns, in sweep order.
    pub columns: Vec<Column>,
    /// What the chunk's first value started from.
    pub entry: Carry,
    /// What the chunk's last value hands on.
    pub exit: Carry,
    /// Each value's branch data, in sweep order, its Poincaré samples left empty (they travel
    /// once, in `columns`).
    pub points: Vec<BranchPoint>,
}

impl ChunkAnswer {
    /// The wire form of a solved chunk.
    pub fn of(c: &crate::analysis::continuation::ChunkResult) -> Self {
        Self {
            columns: c
                .points
                .iter()
                .map(|p| Column::from_point(&p.point))
                .collect(),
            entry: c.entry.clone(),
            exit: c.exit().clone(),
            points: c.points.iter().map(without_samples).collect(),
        }
    }
}

/// A branch point with its Poincaré samples left out (they travel in its [`Column`]).
fn without_samples(p: &BranchPoint) -> BranchPoint {
    let mut q = p.clone();
    q.point.poincare = Vec::new();
    q
}

/// One axis of a regime map on the wire (`analysis::map::Axis`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MapAxis {
    /// The swept control.
    pub param: SweepParam,
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Pixels along the axis.
    pub count: usize,
}

/// A regime map's axes on the wire (`analysis::map::MapSpec`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MapGrid {
    /// Horizontal axis.
    pub x: MapAxis,
    /// Vertical axis.
    pub y: MapAxis,
    /// Direction of each row's continuation.
    pub direction: Direction,
}

impl MapGrid {
    /// The library's spec.
    pub fn spec(&self) -> crate::analysis::map::MapSpec {
        let axis = |a: &MapAxis| crate::analysis::map::Axis {
            param: a.param,
            from: a.from,
            to: a.to,
            count: a.count,
        };
        crate::analysis::map::MapSpec {
            x: axis(&self.x),
            y: axis(&self.y),
            direction: self.direction,
        }
    }

    /// The wire form of a spec.
    pub fn of(spec: &crate::analysis::map::MapSpec) -> Self {
        let axis = |a: &crate::analysis::map::Axis| MapAxis {
            param: a.param,
            from: a.from,
            to: a.to,
            count: a.count,
        };
        Self {
            x: axis(&spec.x),
            y: axis(&spec.y),
            direction: spec.direction,
        }
    }
}

/// One pixel of a regime map on the wire (`analysis::map::Pixel`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MapPixel {
    /// Value of the x parameter.
    pub x: f64,
    /// Value of the y parameter.
    pub y: f64,
    /// Motion type.
    pub motion: Motion,
    /// Largest Lyapunov exponent (None on the wire for NaN: diverged).
    pub lle: Option<f64>,
    /// Contact regime.
    pub impact: ImpactRegime,
    /// Range of u over the sampled window.
    pub u_min: f64,
    /// Range of u over the sampled window.
    pub u_max: f64,
    /// Dynamic factor K_v (None on the wire for NaN).
    pub dynamic_factor: Option<f64>,
}

impl MapPixel {
    /// The wire form of a pixel.
    pub fn of(p: &crate::analysis::map::Pixel) -> Self {
        Self {
            x: p.x,
            y: p.y,
            motion: p.motion,
            lle: Some(p.lle).filter(|v| !v.is_nan()),
            impact: p.impact,
            u_min: p.u_min,
            u_max: p.u_max,
            dynamic_factor: Some(p.dynamic_factor).filter(|v| !v.is_nan()),
        }
    }

    /// The library's pixel (bit for bit the one solved).
    pub fn pixel(&self) -> crate::analysis::map::Pixel {
        crate::analysis::map::Pixel {
            x: self.x,
            y: self.y,
            motion: self.motion,
            lle: self.lle.unwrap_or(f64::NAN),
            impact: self.impact,
            u_min: self.u_min,
            u_max: self.u_max,
            dynamic_factor: self.dynamic_factor.unwrap_or(f64::NAN),
        }
    }
}

/// A worker's answer to [`Request::Live`]: the live solver's snapshot (summary, waveform,
/// phase portrait, Poincaré points, spectrum) with the request's id and controls. It derefs to
/// the snapshot, so `result.waveform_u` reads as on the snapshot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LiveResult {
    /// Request id, echoed by the answer.
    pub id: u64,
    /// The controls of this request.
    pub controls: Controls,
    /// Everything the live panel draws.
    #[serde(flatten)]
    pub snapshot: crate::analysis::live::Snapshot,
}

impl std::ops::Deref for LiveResult {
    type Target = crate::analysis::live::Snapshot;
    fn deref(&self) -> &Self::Target {
        &self.snapshot
    }
}

/// One column of a sweep: the Poincaré samples and classification at one parameter value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Column {
    /// Sweep direction of this column.
    pub direction: Direction,
    /// Swept parameter value.
    pub value: f64,
    /// Poincaré samples u.
    pub poincare_u: Vec<f64>,
    /// Poincaré samples u'.
    pub poincare_du: Vec<f64>,
    /// Motion at this value (on the wire its label, "period-2").
    pub motion: Motion,
    /// Period in mesh periods, if periodic.
    pub period: Option<u32>,
    /// Largest Lyapunov exponent per unit τ.
    pub lle: f64,
    /// Dynamic factor K_v = max F_d / F_m at this value (0 when diverged).
    #[serde(default)]
    pub dynamic_factor: f64,
}

/// Where the mesh stiffness comes from.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum StiffnessSource {
    /// The paper's Table 2 series.
    #[default]
    Table2,
    /// The improved potential-energy TVMS of this gear pair, fitted to order 8.
    Geometry {
        /// The gear pair.
        geometry: crate::gear::GearPairGeometry,
    },
}

/// Which stiffness a [`StiffnessResult`] describes (the kind of its [`StiffnessSource`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StiffnessKind {
    /// The paper's Table 2 series.
    Table2,
    /// Computed from a gear geometry.
    Geometry,
}

impl StiffnessKind {
    /// "table2" or "geometry" (the wire form, the page's `data-source`).
    pub fn label(&self) -> &'static str {
        match self {
            StiffnessKind::Table2 => "table2",
            StiffnessKind::Geometry => "geometry",
        }
    }

    /// The kind of a source.
    pub fn of(source: &StiffnessSource) -> Self {
        match source {
            StiffnessSource::Table2 => StiffnessKind::Table2,
            StiffnessSource::Geometry { .. } => StiffnessKind::Geometry,
        }
    }
}

/// The stiffness in use, for the page's TVMS chart and read-out.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StiffnessResult {
    /// Request id, echoed by the answer.
    pub id: u64,
    /// Table 2 or geometry.
    pub source: StiffnessKind,
    /// Mean mesh stiffness k0, N/m.
    pub k0_n_per_m: f64,
    /// Geometry only: contact ratio, pairs in contact, fit error, ISO 6336 band, warnings.
    pub contact_ratio: Option<f64>,
    /// Fewest pairs in contact (geometry only).
    pub pairs_min: Option<usize>,
    /// Most pairs in contact (geometry only).
    pub pairs_max: Option<usize>,
    /// Fourier fit rms error over k0 (geometry only).
    pub fit_rms_relative: Option<f64>,
    /// ISO 6336-1 mesh stiffness c_γα L, N/m (geometry only).
    pub iso_mesh_stiffness_n_per_m: Option<f64>,
    /// Model warnings (geometry only).
    pub warnings: Vec<String>,
    /// The curve over one mesh period: pinion angle (°), computed total stiffness (N/m; the
    /// series itself for Table 2), its Fourier reconstruction, and pairs in contact.
    pub pinion_angle_deg: Vec<f64>,
    /// Total mesh stiffness, N/m.
    pub total_n_per_m: Vec<f64>,
    /// Its Fourier reconstruction, N/m.
    pub fourier_n_per_m: Vec<f64>,
    /// Pairs in contact.
    pub pairs_in_contact: Vec<f64>,
}

impl StiffnessResult {
    /// Apply `source` to the paper's pair: the parameters to solve with, and what to show.
    pub fn apply(
        id: u64,
        source: &StiffnessSource,
    ) -> Result<(crate::model::GearPairParams, Self), crate::gear::GeometryError> {
        let paper = crate::model::GearPairParams::paper();
        match source {
            StiffnessSource::Table2 => {
                let series = &paper.stiffness;
                let period_deg = 360.0 / paper.teeth[0] as f64;
                let angles: Vec<f64> = (0..360).map(|i| i as f64 * period_deg / 360.0).collect();
                let k: Vec<f64> = angles
                    .iter()
                    .map(|a| series.stiffness_at(std::f64::consts::TAU * a / period_deg))
                    .collect();
                let result = Self {
                    id,
                    source: StiffnessKind::Table2,
                    k0_n_per_m: series.k0_n_per_m,
                    contact_ratio: None,
                    pairs_min: None,
                    pairs_max: None,
                    fit_rms_relative: None,
                    iso_mesh_stiffness_n_per_m: None,
                    warnings: Vec::new(),
                    pinion_angle_deg: angles,
                    total_n_per_m: k.clone(),
                    fourier_n_per_m: k,
                    pairs_in_contact: Vec::new(),
                };
                Ok((paper, result))
            }
            StiffnessSource::Geometry { geometry } => {
                let (params, r) = paper.with_gear_geometry(geometry)?;
                let result = Self {
                    id,
                    source: StiffnessKind::Geometry,
                    k0_n_per_m: r.k0,
                    contact_ratio: Some(r.contact_ratio),
                    pairs_min: Some(r.pairs_min),
                    pairs_max: Some(r.pairs_max),
                    fit_rms_relative: Some(r.fit_rms_relative),
                    iso_mesh_stiffness_n_per_m: Some(r.iso_mesh_stiffness_n_per_m),
                    warnings: r.warnings.clone(),
                    pinion_angle_deg: r.curve.pinion_angle_deg.clone(),
                    total_n_per_m: r.curve.total_n_per_m.clone(),
                    fourier_n_per_m: r.curve.fourier_n_per_m.clone(),
                    pairs_in_contact: r.curve.pairs_in_contact.iter().map(|n| *n as f64).collect(),
                };
                Ok((params, result))
            }
        }
    }
}

/// A worker -> page message. (Each message is built once and serialised at once, so the
/// size difference between variants costs nothing.)
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Response {
    /// The worker's wasm is loaded and its message handler set.
    Ready,
    /// The live panel's result.
    Live(LiveResult),
    /// One solved sweep chunk.
    SweepChunk {
        /// Request id, echoed by the answer.
        id: u64,
        /// The chunk: columns, entry and exit carries, branch data.
        answer: ChunkAnswer,
    },
    /// The events of a [`Request::SweepEvents`] stretch, in sweep order.
    SweepEvents {
        /// Request id, echoed by the answer.
        id: u64,
        /// The events, refined.
        events: Vec<Event>,
    },
    /// The stiffness now in use.
    Stiffness(StiffnessResult),
    /// The input power now in use ([`Request::SetLoad`] served).
    Load {
        /// Request id, echoed by the answer.
        id: u64,
        /// P, kW.
        power_kw: f64,
    },
    /// A request could not be served (bad input): `field` names the control.
    Error {
        /// Request id, echoed by the answer.
        id: u64,
        /// The control or input at fault, if one.
        field: Option<ErrorField>,
        /// One line naming what is wrong.
        message: String,
    },
    /// The worker panicked; the page restarts it.
    Panic {
        /// One line naming what is wrong.
        message: String,
    },
    /// The branches of a [`Request::Branch`].
    Branch {
        /// Request id, echoed by the answer.
        id: u64,
        /// Rows, branches and events, as `hcrg branch` writes them.
        result: BranchResult,
    },
    /// The orbit of a [`Request::Orbit`]: u and u′ along one period.
    Orbit {
        /// Request id, echoed by the answer.
        id: u64,
        /// u after every RK4 step, from the section state.
        u: Vec<f64>,
        /// u′ at the same steps.
        du: Vec<f64>,
    },
    /// Solved rows of a regime map: (row index, its pixels in ascending x), in request order.
    MapRows {
        /// Request id, echoed by the answer.
        id: u64,
        /// The rows.
        rows: Vec<(usize, Vec<MapPixel>)>,
    },
    /// The rows of a [`Request::DesignStudy`], as `hcrg design` writes them.
    DesignStudy {
        /// Request id, echoed by the answer.
        id: u64,
        /// The study.
        study: crate::analysis::design::DesignStudy,
    },
    /// The diagram of a [`Request::Campbell`].
    Campbell {
        /// Request id, echoed by the answer.
        id: u64,
        /// Natural frequencies, mesh orders and their crossings.
        campbell: crate::analysis::campbell::Campbell,
    },
    /// The curves of a [`Request::MapCurves`].
    MapCurves {
        /// Request id, echoed by the answer.
        id: u64,
        /// The curves found, none, or why they cannot be computed.
        curves: crate::analysis::map::KindCurves,
    },
    /// Labelled rows of a basins plane ([`Request::BasinRows`]).
    BasinRows {
        /// Request id, echoed by the answer.
        id: u64,
        /// The rows, their starts' attractors, the catalogue and the saddle.
        answer: BasinAnswer,
    },
    /// Basin fractions at every value of a [`Request::BasinFractions`].
    BasinFractions {
        /// Request id, echoed by the answer.
        id: u64,
        /// The values, ascending.
        values: Vec<FractionValue>,
    },
}

/// The input a refused request is about ([`Response::Error`]'s `field`); the page shows the
/// message beside it (`ui::input_id`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ErrorField {
    /// One of the controls ([`Controls::validate`]).
    Control(crate::model::Control),
    /// A geometry input of the stiffness panel ([`crate::gear::GeometryError::field`]).
    Geometry(crate::gear::GeometryField),
    /// A regime map's input ([`crate::analysis::map::MapError::field`]).
    Map(crate::analysis::map::MapField),
    /// The input power of a [`Request::SetLoad`] (the page's kW box).
    Power,
    /// An input of a [`Request::Branch`] or [`Request::Orbit`].
    Branch(BranchField),
    /// A range input of a [`Request::DesignStudy`].
    Study(crate::analysis::design::StudyField),
    /// An input of a [`Request::BasinRows`] or [`Request::BasinFractions`].
    Basin(crate::analysis::basins::BasinField),
}

impl LiveResult {
    /// Wrap a live solver's snapshot for the page.
    pub fn from_snapshot(
        id: u64,
        controls: Controls,
        snapshot: crate::analysis::live::Snapshot,
    ) -> Self {
        Self {
            id,
            controls,
            snapshot,
        }
    }
}

impl Column {
    /// A sweep point as sent to the page.
    pub fn from_point(p: &crate::analysis::sweep::SweepPoint) -> Self {
        Self {
            direction: p.direction,
            value: p.value,
            poincare_u: p.poincare.iter().map(|q| q[0]).collect(),
            poincare_du: p.poincare.iter().map(|q| q[1]).collect(),
            motion: p.motion,
            period: p.motion.period(),
            lle: p.lle,
            dynamic_factor: p.dynamic_factor,
        }
    }
}

/// Serve one request of a worker: the studies' requests ([`serve_study`]) and the rest
/// ([`serve_core`]). `live` carries the live panel's state between requests. Never panics on
/// bad input: errors come back as [`Response::Error`].
pub fn serve(live: &mut crate::analysis::live::LiveSolver, request: &Request) -> Response {
    serve_study(live, request).unwrap_or_else(|| serve_core(live, request))
}

/// Serve what the page's first worker binary does: the live panel, the pair (stiffness,
/// load), sweeps and maps (their rows and curves). A study's request (orbit continuation,
/// basins, design study, Campbell diagram) is refused: the study worker, loaded when a study
/// panel is first used, serves those ([`serve_study`]), so this binary does not carry their
/// code.
pub fn serve_core(live: &mut crate::analysis::live::LiveSolver, request: &Request) -> Response {
    match request {
        Request::Live {
            id,
            controls,
            window,
            reset,
            start,
        } => match controls.validate() {
            Err(e) => Response::Error {
                id: *id,
                field: Some(ErrorField::Control(e.control)),
                message: e.message(),
            },
            Ok(()) => match live.solve_from(controls, window, *reset, *start) {
                Ok(s) => Response::Live(LiveResult::from_snapshot(*id, *controls, s)),
                Err(e) => Response::Error {
                    id: *id,
                    field: None,
                    message: e.to_string(),
                },
            },
        },
        Request::SetStiffness { id, source } => match StiffnessResult::apply(*id, source) {
            Ok((params, result)) => {
                live.params = crate::model::GearPairParams {
                    input_power_w: live.params.input_power_w,
                    ..params
                };
                live.reset();
                Response::Stiffness(result)
            }
            Err(e) => Response::Error {
                id: *id,
                field: Some(ErrorField::Geometry(e.field())),
                message: e.to_string(),
            },
        },
        Request::SetLoad { id, power_kw } => {
            match crate::model::limits::POWER_KW.check(*power_kw) {
                Ok(kw) => {
                    live.params.input_power_w = crate::model::units::power_w_from_kw(kw);
                    Response::Load {
                        id: *id,
                        power_kw: kw,
                    }
                }
                Err(e) => Response::Error {
                    id: *id,
                    field: Some(ErrorField::Power),
                    message: format!("input power {} kW is outside {} kW", e.value, e.range),
                },
            }
        }
        Request::SweepChunk {
            id,
            chunk,
            base,
            window,
            start,
        } => {
            let family = crate::analysis::sweep::family(
                &live.params,
                *base,
                chunk.param,
                window.steps_per_period,
            );
            match crate::analysis::continuation::solve_chunk(&family, chunk, window, start.as_ref())
            {
                Ok(c) => Response::SweepChunk {
                    id: *id,
                    answer: ChunkAnswer::of(&c),
                },
                Err(e) => Response::Error {
                    id: *id,
                    field: None,
                    message: e.to_string(),
                },
            }
        }
        Request::SweepEvents {
            id,
            param,
            direction,
            base,
            window,
            points,
            pairs,
        } => match stretch_events(
            &live.params,
            *param,
            *direction,
            base,
            window,
            points,
            *pairs,
        ) {
            Ok(events) => Response::SweepEvents { id: *id, events },
            Err(message) => Response::Error {
                id: *id,
                field: None,
                message,
            },
        },
        Request::MapRows {
            id,
            grid,
            base,
            window,
            rows,
        } => serve_map_rows(&live.params, *id, grid, base, window, rows),
        Request::MapCurves {
            id,
            grid,
            base,
            window,
            curve,
        } => Response::MapCurves {
            id: *id,
            curves: crate::analysis::map::curves_over(
                &live.params,
                base,
                window,
                &grid.spec(),
                *curve,
            ),
        },
        Request::Branch { id, .. }
        | Request::Orbit { id, .. }
        | Request::BasinRows { id, .. }
        | Request::BasinFractions { id, .. }
        | Request::DesignStudy { id, .. }
        | Request::Campbell { id, .. } => Response::Error {
            id: *id,
            field: None,
            message: "this worker serves the live panel, sweeps and maps; studies go to the \
                      study worker"
                .into(),
        },
    }
}

/// Serve a study's request (orbit continuation, basins, design study, Campbell diagram);
/// `None` for the others ([`serve_core`] serves them).
pub fn serve_study(
    live: &mut crate::analysis::live::LiveSolver,
    request: &Request,
) -> Option<Response> {
    Some(match request {
        Request::Branch {
            id,
            spec,
            base,
            window,
        } => match crate::analysis::gear_branch::orbit_branches(&live.params, base, window, spec) {
            Ok(result) => Response::Branch { id: *id, result },
            Err(e) => branch_error(*id, e),
        },
        Request::Orbit {
            id,
            param,
            value,
            base,
            window,
            state,
            period,
        } => match crate::analysis::gear_branch::orbit_path(
            &live.params,
            base,
            window,
            *param,
            *value,
            state,
            *period,
        ) {
            Ok((u, du)) => Response::Orbit { id: *id, u, du },
            Err(e) => branch_error(*id, e),
        },
        Request::DesignStudy { id, study } => study::serve_study(&live.params, *id, study),
        Request::Campbell {
            id,
            rpm_from,
            rpm_to,
            points,
        } => study::serve_campbell(&live.params, *id, *rpm_from, *rpm_to, *points),
        Request::BasinRows {
            id,
            plane,
            base,
            window,
            rows,
        } => basins::serve_rows(&live.params, *id, plane, base, window, rows),
        Request::BasinFractions {
            id,
            spec,
            base,
            window,
        } => basins::serve_fractions(&live.params, *id, spec, base, window),
        _ => return None,
    })
}

/// A refused [`Request::Branch`] or [`Request::Orbit`]: the field when an input is at fault.
fn branch_error(id: u64, e: crate::analysis::gear_branch::BranchError) -> Response {
    let field = match &e {
        crate::analysis::gear_branch::BranchError::Spec { field, .. } => {
            Some(ErrorField::Branch(*field))
        }
        _ => None,
    };
    Response::Error {
        id,
        field,
        message: e.to_string(),
    }
}

/// [`Request::MapRows`]: validate (the error's field is the CLI flag), then
/// `analysis::map::solve_rows`.
fn serve_map_rows(
    params: &crate::model::GearPairParams,
    id: u64,
    grid: &MapGrid,
    base: &Controls,
    window: &Window,
    rows: &[usize],
) -> Response {
    let spec = grid.spec();
    if let Err(e) = spec.validate(base) {
        return Response::Error {
            id,
            field: Some(ErrorField::Map(e.field)),
            message: e.to_string(),
        };
    }
    match crate::analysis::map::solve_rows(params, base, &spec, window, rows, |_| {}) {
        Ok(solved) => Response::MapRows {
            id,
            rows: rows
                .iter()
                .zip(solved)
                .map(|(r, px)| (*r, px.iter().map(MapPixel::of).collect()))
                .collect(),
        },
        Err(message) => Response::Error {
            id,
            field: None,
            message,
        },
    }
}

/// The events of pairs `pairs[0]..pairs[1]` of a branch stretch (see [`Request::SweepEvents`]).
pub fn stretch_events(
    params: &crate::model::GearPairParams,
    param: SweepParam,
    direction: Direction,
    base: &Controls,
    window: &Window,
    points: &[BranchPoint],
    pairs: [usize; 2],
) -> Result<Vec<Event>, String> {
    window.validate().map_err(|e| format!("window: {e}"))?;
    if pairs[0] > pairs[1] || (pairs[1] > pairs[0] && pairs[1] >= points.len()) {
        return Err(format!(
            "events: pairs {}..{} do not fit a stretch of {} values",
            pairs[0],
            pairs[1],
            points.len()
        ));
    }
    let family = crate::analysis::sweep::family(params, *base, param, window.steps_per_period);
    let branch = crate::analysis::continuation::Branch {
        direction,
        points: points.to_vec(),
        accepted_chunks: 0,
    };
    crate::analysis::events::events_in(&family, &branch, window, pairs[0]..pairs[1])
        .map_err(|e| e.to_string())
}
