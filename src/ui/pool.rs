//! What the sweep and map panels share as a pool of workers dealing jobs and collecting
//! answers: the request to post ([`Send`]), request ids stamped with the run's
//! [`Generation`] (so answers of a cancelled or replaced run are recognised and dropped), and
//! the crashes a run tolerates ([`MAX_CRASHES`]).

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
}
