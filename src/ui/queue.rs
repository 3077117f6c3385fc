//! The worker's request queue: live requests coalesce (the newest wins), the other kinds are
//! served in arrival order.
//!
//! The worker queues messages as they arrive and serves one per macrotask, so the messages
//! that arrived during a solve are queued before the next one starts; of those only the
//! newest live request is solved. A live request goes first, except past a request that
//! changes the pair ([`Request::SetLoad`], [`Request::SetStiffness`]) sent before it: the live
//! request was meant for the changed pair, so that request (and what is queued before it) is
//! served first.

use std::collections::VecDeque;

use crate::protocol::Request;

/// Requests waiting to be served.
#[derive(Debug, Default)]
pub struct RequestQueue {
    live: Option<Request>,
    others: VecDeque<Request>,
    /// Requests at the front of `others` to serve before `live`: up to the last one that
    /// changes the pair and arrived before it.
    before_live: usize,
    /// Live requests replaced by a newer one before they were served.
    pub coalesced: u64,
}

impl RequestQueue {
    /// Queue a request: a live request replaces any live request still waiting.
    pub fn push(&mut self, request: Request) {
        match request {
            Request::Live { .. } => {
                if self.live.replace(request).is_some() {
                    self.coalesced += 1;
                }
                self.before_live = self
                    .others
                    .iter()
                    .rposition(changes_pair)
                    .map_or(0, |i| i + 1);
            }
            other => self.others.push_back(other),
        }
    }

    /// The next request to serve: the newest live request first (the user is waiting on it),
    /// after any pair change sent before it, then the other kinds in arrival order.
    pub fn pop(&mut self) -> Option<Request> {
        if self.before_live > 0 {
            self.before_live -= 1;
            return self.others.pop_front();
        }
        self.live.take().or_else(|| self.others.pop_front())
    }

    /// No request waits.
    pub fn is_empty(&self) -> bool {
        self.live.is_none() && self.others.is_empty()
    }

    /// Number of requests waiting (at most one live request).
    pub fn len(&self) -> usize {
        usize::from(self.live.is_some()) + self.others.len()
    }
}

/// Whether a request changes the pair later requests are solved with.
fn changes_pair(request: &Request) -> bool {
    matches!(
        request,
        Request::SetLoad { .. } | Request::SetStiffness { .. }
    )
}
