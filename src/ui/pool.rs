//! What the sweep and map panels share as a pool of workers dealing jobs and collecting
//! answers: where a run is ([`Phase`]), the request to post ([`Send`]), request ids stamped
//! with the run's [`Generation`] (so answers of a cancelled or replaced run are recognised and
//! dropped), the crashes a run tolerates ([`MAX_CRASHES`]), and the [`Dealer`] that keeps
//! these three for a panel.

use crate::protocol::Request;

/// Request ids carry the run's generation above this bit and the task index below it.
pub const GEN_SHIFT: u32 = 24;

/// Crash reports of workers tolerated in one run (a sweep or a map) before it is stopped.
pub const MAX_CRASHES: u32 = 3;

/// One request to post: worker slot, request id, task index and the request.
#[derive(Debug, Clone, PartialEq)]
pub struct Send {
    /// Index of the worker in the pool.
    pub worker: usize,
    /// Request id (generation above [`GEN_SHIFT`], task index below).
    pub id: u64,
    /// Task index: a chunk's or row group's index in the plan (for a sweep, above the plan an
    /// events request).
    pub index: usize,
    /// The request.
    pub request: Request,
}

/// The current run's generation: moved on by every start, stop and cancel, so an answer whose
/// id carries an older one is stale.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Generation(u64);

impl Generation {
    /// Move on to a new generation (the answers still out become stale).
    pub fn next(&mut self) {
        self.0 += 1;
    }

    /// The id bits of this generation: the generation above [`GEN_SHIFT`], 0 below.
    pub fn base(self) -> u64 {
        self.0 << GEN_SHIFT
    }

    /// The request id of task `index` in this generation.
    pub fn id(self, index: usize) -> u64 {
        self.base() | index as u64
    }

    /// Whether request id `id` belongs to this generation.
    pub fn owns(self, id: u64) -> bool {
        id >> GEN_SHIFT == self.0
    }

    /// The task index carried in request id `id`.
    pub fn index(id: u64) -> usize {
        (id & ((1 << GEN_SHIFT) - 1)) as usize
    }
}

/// Where a panel's run is (`data-state`). A sweep is never in [`Phase::Error`]: a map is, after
/// bad input or a refused request.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Phase {
    /// Nothing run yet.
    #[default]
    Idle,
    /// Tasks (a sweep's chunks, a map's rows) are out on the workers.
    Running,
    /// Every task is in.
    Done,
    /// Stopped before the end (cancel, zoom, error, stiffness change); what is in stays.
    Cancelled,
    /// Bad input or a refused request; the last good map stays.
    Error,
}

impl Phase {
    /// The name in `data-state`.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Idle => "idle",
            Phase::Running => "running",
            Phase::Done => "done",
            Phase::Cancelled => "cancelled",
            Phase::Error => "error",
        }
    }

    /// The phase of a panel with one run at a time on a worker of its own (the orbit
    /// continuation, the design study): running while a run is in flight, else cancelled after
    /// a Cancel, done once a result is shown, else idle.
    pub fn of_one_run(in_flight: bool, cancelled: bool, shown: bool) -> Self {
        match (in_flight, cancelled, shown) {
            (true, _, _) => Phase::Running,
            (false, true, _) => Phase::Cancelled,
            (false, false, true) => Phase::Done,
            (false, false, false) => Phase::Idle,
        }
    }
}

/// What a pool panel (the sweep's, the map's) shows of its run and its form, alike for both:
/// computed from the panel's state; the page writes what changed.
#[derive(Debug, Clone, PartialEq)]
pub struct PanelStatus {
    /// `data-state` ([`Phase::name`]).
    pub state: &'static str,
    /// The status line.
    pub text: String,
    /// `data-elapsed-ms` of a finished run.
    pub elapsed_ms: Option<f64>,
    /// The Cancel button is enabled.
    pub can_cancel: bool,
    /// Zoom levels below the current view (Back is enabled when > 0).
    pub zoom_depth: usize,
    /// The message beside the form.
    pub message: String,
    /// The form input marked invalid (the panel's name for it).
    pub invalid: Option<&'static str>,
    /// The note of the point set on the live panel.
    pub picked: String,
}

/// A panel's side of its worker pool: the run's [`Phase`], its [`Generation`] and the worker
/// crashes it has seen. It decides whether an answer counts, starts and stops runs, says when
/// crashes stop one, and deals the requests.
#[derive(Debug, Clone, Copy, Default)]
pub struct Dealer {
    phase: Phase,
    generation: Generation,
    crashes: u32,
}

impl Dealer {
    /// Where the run is.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// Whether a run is on.
    pub fn running(&self) -> bool {
        self.phase == Phase::Running
    }

    /// Move to `phase` in the same generation (a run finished, a finished view shown again,
    /// bad input while nothing runs).
    pub fn set_phase(&mut self, phase: Phase) {
        self.phase = phase;
    }

    /// Whether an answer to request `id` counts: it is of this run and the run is on.
    pub fn current(&self, id: u64) -> bool {
        self.generation.owns(id) && self.running()
    }

    /// Start a run: a new generation (the answers still out become stale), no crashes yet.
    /// Returns whether a run was on (its workers must be stopped).
    pub fn start(&mut self) -> bool {
        let was_running = self.running();
        self.generation.next();
        self.crashes = 0;
        self.phase = Phase::Running;
        was_running
    }

    /// Stop the run in `phase` (cancelled, error): the answers still out become stale.
    pub fn stop(&mut self, phase: Phase) {
        self.generation.next();
        self.phase = phase;
    }

    /// Count a worker's crash; returns whether it stops the run (one is on and more than
    /// [`MAX_CRASHES`] crashes were counted since it started).
    pub fn crashed(&mut self) -> bool {
        self.crashes += 1;
        self.running() && self.crashes > MAX_CRASHES
    }

    /// The requests to post to the `idle` workers, none unless a run is on: `next` gives the
    /// run's next task (index, request id, request) in this generation, until it has none.
    pub fn deal(
        &self,
        idle: &[usize],
        mut next: impl FnMut(Generation) -> Option<(usize, u64, Request)>,
    ) -> Vec<Send> {
        if !self.running() {
            return Vec::new();
        }
        idle.iter()
            .map_while(|&worker| {
                let (index, id, request) = next(self.generation)?;
                Some(Send {
                    worker,
                    id,
                    index,
                    request,
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_carry_their_generation_and_task_index() {
        let mut g = Generation::default();
        let old = g.id(7);
        g.next();
        let ids: Vec<u64> = [0, 1, 5_000, (1 << GEN_SHIFT) - 1]
            .map(|i| g.id(i))
            .to_vec();
        for (id, i) in ids.iter().zip([0, 1, 5_000, (1 << GEN_SHIFT) - 1]) {
            assert!(g.owns(*id));
            assert_eq!(Generation::index(*id), i);
        }
        assert!(!g.owns(old), "an answer of the previous run is stale");
        assert_eq!(Generation::index(old), 7);
        assert_eq!(g.base(), 1 << GEN_SHIFT);
        g.next();
        assert!(ids.iter().all(|id| !g.owns(*id)));
    }

    /// A request of task `index` (its content does not matter to the dealer).
    fn task(index: usize, id: u64) -> Option<(usize, u64, Request)> {
        Some((
            index,
            id,
            Request::SetStiffness {
                id,
                source: crate::protocol::StiffnessSource::Table2,
            },
        ))
    }

    #[test]
    fn the_dealer_deals_only_while_running_and_one_task_per_idle_worker() {
        let mut d = Dealer::default();
        assert_eq!(d.phase(), Phase::Idle);
        assert!(d.deal(&[0, 1], |g| task(0, g.id(0))).is_empty());
        assert!(!d.start(), "nothing was running");
        // three tasks for four idle workers: the fourth gets none
        let mut left = 0..3;
        let sends = d.deal(&[5, 6, 7, 8], |g| {
            left.next().and_then(|i| task(i, g.id(i)))
        });
        assert_eq!(
            sends
                .iter()
                .map(|s| (s.worker, s.index))
                .collect::<Vec<_>>(),
            [(5, 0), (6, 1), (7, 2)]
        );
        assert!(sends.iter().all(|s| d.current(s.id)));
        // a restart while running: the old answers are stale
        assert!(d.start(), "a run was on");
        assert!(sends.iter().all(|s| !d.current(s.id)));
        let id = d.deal(&[0], |g| task(4, g.id(4)))[0].id;
        assert_eq!(Generation::index(id), 4);
        // a finished run deals nothing and no answer counts
        d.set_phase(Phase::Done);
        assert!(!d.current(id));
        assert!(d.deal(&[0], |g| task(0, g.id(0))).is_empty());
    }

    #[test]
    fn a_stopped_run_drops_its_answers_and_the_fourth_crash_stops_a_run() {
        let mut d = Dealer::default();
        d.start();
        let id = d.deal(&[0], |g| task(1, g.id(1)))[0].id;
        d.stop(Phase::Cancelled);
        assert_eq!(d.phase(), Phase::Cancelled);
        assert!(!d.current(id));
        assert!(!d.crashed(), "a crash outside a run stops nothing");
        d.start();
        let stops: Vec<bool> = (0..=MAX_CRASHES).map(|_| d.crashed()).collect();
        assert_eq!(stops.iter().filter(|s| **s).count(), 1);
        assert!(stops[MAX_CRASHES as usize], "{stops:?}");
        // a new run starts with no crashes counted
        d.start();
        assert!(!d.crashed());
    }
}
