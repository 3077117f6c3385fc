//! The bifurcation curves drawn over a map (`hcrg map --curves`, the page's `#map-curves`):
//! what is drawn ([`CurveOverlay`]: each curve's points in the map's (x, y), its kind's colour
//! and label, the codimension-two points), built from the curves of each kind
//! ([`KindCurves`], one [`curves_over`](crate::analysis::map::curves_over) per kind). The PNG
//! and the page draw the same overlay.

use crate::analysis::curve::{CodimTwoKind, CurveKind};
use crate::analysis::map::{Axis, KindCurves, MapSpec};
use crate::analysis::Window;
use crate::model::Controls;
use crate::protocol::{MapGrid, Request};

use super::{MapRun, Send};

/// One curve: its kind and its points (x, y) in order along it.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveLine {
    /// What it continues.
    pub kind: CurveKind,
    /// Its number in its kind's result.
    pub curve: usize,
    /// (x, y) along the curve.
    pub points: Vec<[f64; 2]>,
}

impl CurveLine {
    /// Where its label goes: a point along it at a fraction its kind sets (a quarter, half,
    /// three quarters of the way), so curves that meet do not stack their labels.
    pub fn label_at(&self) -> Option<[f64; 2]> {
        let k = CurveKind::ALL
            .iter()
            .position(|k| *k == self.kind)
            .unwrap_or(0);
        let at = self.points.len() * (k + 1) / (CurveKind::ALL.len() + 1);
        self.points.get(at).copied()
    }
}

/// A codimension-two point (cusp, fold-flip, …) at (x, y).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CodimMark {
    /// Its kind; its label is the kind's name.
    pub kind: CodimTwoKind,
    /// (x, y).
    pub at: [f64; 2],
}

/// Everything drawn over a map's pixels.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CurveOverlay {
    /// The curves, kind by kind in [`CurveKind::ALL`]'s order.
    pub lines: Vec<CurveLine>,
    /// The codimension-two points.
    pub marks: Vec<CodimMark>,
    /// One line per kind without curves (none on the branch, or why they failed).
    pub notes: Vec<String>,
}

/// Where the value `v` of `axis` is drawn along a side of `len` px from `start`: the centre of
/// its pixel (the pixels' values are the axis' grid), `flip` for y (increasing upwards).
fn along(axis: &Axis, v: f64, start: f64, len: f64, flip: bool) -> f64 {
    let n = axis.count as f64;
    let t = if axis.count > 1 && axis.to > axis.from {
        (v - axis.from) / (axis.to - axis.from) * (n - 1.0)
    } else {
        0.0
    };
    let at = (t + 0.5) / n * len;
    if flip {
        start + len - at
    } else {
        start + at
    }
}

/// Where (x, y) of the map `spec` lies on its image `[left, top, width, height]` (y up): a
/// pixel's value at its centre, linear between, so the curves meet the pixels they cross.
pub fn image_point(spec: &MapSpec, [x, y]: [f64; 2], [left, top, w, h]: [f64; 4]) -> [f64; 2] {
    [
        along(&spec.x, x, left, w, false),
        along(&spec.y, y, top, h, true),
    ]
}

/// Colour of each kind's curves (drawn over the map's colours, with a dark outline).
pub fn curve_rgb(kind: CurveKind) -> [u8; 3] {
    match kind {
        CurveKind::Fold => [0, 0, 0],
        CurveKind::PeriodDoubling => [255, 255, 255],
        CurveKind::Grazing => [230, 159, 0],
        CurveKind::NeimarkSacker => [86, 180, 233],
    }
}

/// The label of a kind's curves.
pub fn curve_label(kind: CurveKind) -> String {
    format!("{} curve", kind.name())
}

/// The legend of the curves: each kind's label and colour, then the codimension-two mark.
pub fn curve_legend() -> Vec<(String, [u8; 3])> {
    CurveKind::ALL
        .iter()
        .map(|k| (curve_label(*k), curve_rgb(*k)))
        .chain(std::iter::once((
            CODIM_TWO_LABEL.to_string(),
            CODIM_TWO_RGB,
        )))
        .collect()
}

/// Colour of the codimension-two marks.
pub const CODIM_TWO_RGB: [u8; 3] = [255, 0, 255];

/// The legend's label of the codimension-two marks.
pub const CODIM_TWO_LABEL: &str = "codimension-two point (cusp, …)";

/// The overlay of the curves of each kind.
pub fn overlay(kinds: &[(CurveKind, KindCurves)]) -> CurveOverlay {
    let mut out = CurveOverlay::default();
    for (kind, k) in kinds {
        match k {
            KindCurves::Found(r) => {
                for c in &r.curves {
                    out.lines.push(CurveLine {
                        kind: *kind,
                        curve: c.id,
                        points: r
                            .rows
                            .iter()
                            .filter(|p| p.curve == c.id)
                            .map(|p| p.params)
                            .collect(),
                    });
                }
                out.marks.extend(r.codim_two.iter().map(|p| CodimMark {
                    kind: p.kind,
                    at: p.params,
                }));
            }
            KindCurves::None(why) => out.notes.push(format!("no {} curve: {why}", kind.name())),
            KindCurves::Failed { message, .. } => {
                out.notes.push(format!("{}: {message}", curve_label(*kind)))
            }
        }
    }
    out
}

/// Request ids of curves requests carry this bit (the map's rows' ids never do: their
/// generation sits above [`GEN_SHIFT`](super::GEN_SHIFT) and stays far below it). Ids stay
/// below 2⁵³, so they cross the wire as exact JS numbers.
pub const CURVES_ID: u64 = 1 << 52;

/// Task indices of curves requests in the pool: this plus the kind's index in
/// [`CurveKind::ALL`] (above any map's plan index).
pub const CURVES_TASK: usize = (1 << super::GEN_SHIFT) - CurveKind::ALL.len();

/// The curves of one map being asked for and collected.
#[derive(Debug, Clone, PartialEq)]
struct Job {
    spec: MapSpec,
    base: Controls,
    window: Window,
    todo: Vec<CurveKind>,
    out: Vec<CurveKind>,
    done: Vec<(CurveKind, KindCurves)>,
}

/// The curves toggle and the curves of the current map: one request per kind
/// ([`Request::MapCurves`]) to the map's workers when they are free, the answers kept in
/// [`CurveKind::ALL`]'s order.
#[derive(Debug, Clone, Default)]
pub struct CurvesState {
    on: bool,
    serial: u64,
    job: Option<Job>,
}

/// The same map box (the rows' direction does not change the curves).
fn same_box(a: &MapSpec, b: &MapSpec) -> bool {
    (a.x, a.y) == (b.x, b.y)
}

fn kind_index(kind: CurveKind) -> usize {
    CurveKind::ALL.iter().position(|k| *k == kind).unwrap_or(0)
}

impl CurvesState {
    /// Whether the toggle is on.
    pub fn on(&self) -> bool {
        self.on
    }

    /// Set the toggle; off forgets the curves (answers still out are dropped).
    pub fn set_on(&mut self, on: bool) {
        self.on = on;
        if !on {
            self.job = None;
            self.serial += 1;
        }
    }

    /// Ask for the curves of `run`'s box unless they are asked for already.
    pub fn want(&mut self, run: &MapRun) {
        if let Some(j) = &self.job {
            if same_box(&j.spec, &run.spec) && (j.base, j.window) == (run.base, run.window) {
                return;
            }
        }
        self.serial += 1;
        self.job = Some(Job {
            spec: run.spec,
            base: run.base,
            window: run.window,
            todo: CurveKind::ALL.to_vec(),
            out: Vec::new(),
            done: Vec::new(),
        });
    }

    fn id(&self, kind: CurveKind) -> u64 {
        CURVES_ID | (self.serial << 8) | kind_index(kind) as u64
    }

    /// The requests to post to the `idle` workers: one kind each, while some are not sent.
    pub fn send(&mut self, idle: &[usize]) -> Vec<Send> {
        let mut out = Vec::new();
        for &worker in idle {
            let Some(job) = self.job.as_mut() else {
                break;
            };
            if job.todo.is_empty() {
                break;
            }
            let kind = job.todo.remove(0);
            job.out.push(kind);
            let (grid, base, window) = (MapGrid::of(&job.spec), job.base, job.window);
            let id = self.id(kind);
            out.push(Send {
                worker,
                id,
                index: CURVES_TASK + kind_index(kind),
                request: Request::MapCurves {
                    id,
                    grid,
                    base,
                    window,
                    curve: kind,
                },
            });
        }
        out
    }

    /// Take the answer to request `id`; whether it was one of the current curves.
    pub fn accept(&mut self, id: u64, curves: KindCurves) -> bool {
        let Some(kind) = CurveKind::ALL
            .into_iter()
            .find(|k| self.id(*k) == id && self.on)
        else {
            return false;
        };
        let Some(job) = self.job.as_mut() else {
            return false;
        };
        if !job.out.contains(&kind) {
            return false;
        }
        job.out.retain(|k| *k != kind);
        job.done.push((kind, curves));
        job.done.sort_by_key(|(k, _)| kind_index(*k));
        true
    }

    /// The kind of a curves request's task index ([`CURVES_TASK`]).
    pub fn task_kind(index: usize) -> Option<CurveKind> {
        CurveKind::ALL.get(index.checked_sub(CURVES_TASK)?).copied()
    }

    /// A worker holding the request of `kind` crashed: ask again.
    pub fn requeue(&mut self, kind: CurveKind) {
        if let Some(job) = self.job.as_mut() {
            if job.out.contains(&kind) {
                job.out.retain(|k| *k != kind);
                job.todo.push(kind);
            }
        }
    }

    /// The pair changed (its stiffness): the curves in are of another pair; ask afresh at the
    /// next map.
    pub fn forget(&mut self) {
        self.job = None;
        self.serial += 1;
    }

    /// The workers were stopped (a cancelled or replaced map): the requests out are asked
    /// again at the next deal.
    pub fn cancel(&mut self) {
        if let Some(job) = self.job.as_mut() {
            let out = std::mem::take(&mut job.out);
            job.todo.extend(out);
        }
    }

    /// The curves to draw over the map `spec` (None: off, another map, or none in yet).
    pub fn overlay(&self, spec: &MapSpec) -> Option<CurveOverlay> {
        let job = self
            .job
            .as_ref()
            .filter(|j| self.on && same_box(&j.spec, spec))?;
        (!job.done.is_empty()).then(|| overlay(&job.done))
    }

    /// What the curves line says: empty when off, the kinds in, then each kind's note.
    pub fn status(&self) -> String {
        let Some(job) = self.job.as_ref().filter(|_| self.on) else {
            return String::new();
        };
        let n = CurveKind::ALL.len();
        if job.done.len() < n {
            return format!("curves: {} of {n} kinds computed…", job.done.len());
        }
        let o = overlay(&job.done);
        let mut s = format!(
            "curves: {} curves, {} codimension-two points",
            o.lines.len(),
            o.marks.len()
        );
        for note in &o.notes {
            s.push_str(" · ");
            s.push_str(note);
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::sweep::{Direction, SweepParam};

    fn spec() -> MapSpec {
        let axis = |param, from, to, count| Axis {
            param,
            from,
            to,
            count,
        };
        MapSpec {
            x: axis(SweepParam::Omega, 1.0, 2.0, 3),
            y: axis(SweepParam::Zeta, 0.04, 0.08, 5),
            direction: Direction::Up,
        }
    }

    #[test]
    fn grid_values_land_on_their_pixel_centres_y_up() {
        let s = spec();
        let image = [10.0, 20.0, 300.0, 100.0];
        let near =
            |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9;
        for (p, want) in [
            ([1.0, 0.04], [60.0, 110.0]),
            ([2.0, 0.08], [260.0, 30.0]),
            ([1.5, 0.06], [160.0, 70.0]),
        ] {
            let got = image_point(&s, p, image);
            assert!(near(got, want), "{p:?}: {got:?}, want {want:?}");
        }
    }

    #[test]
    fn every_kind_has_its_own_colour_and_label_in_the_legend() {
        let legend = curve_legend();
        assert_eq!(legend.len(), CurveKind::ALL.len() + 1);
        for (i, a) in legend.iter().enumerate() {
            for b in &legend[i + 1..] {
                assert_ne!(a.1, b.1);
                assert_ne!(a.0, b.0);
            }
        }
    }

    #[test]
    fn kinds_without_curves_become_notes() {
        let o = overlay(&[
            (
                CurveKind::Fold,
                KindCurves::None("none on the branch".into()),
            ),
            (
                CurveKind::Grazing,
                KindCurves::Failed {
                    field: None,
                    message: "diverged".into(),
                },
            ),
        ]);
        assert!(o.lines.is_empty() && o.marks.is_empty());
        assert_eq!(
            o.notes,
            [
                "no fold curve: none on the branch",
                "grazing curve: diverged"
            ]
        );
    }
}
