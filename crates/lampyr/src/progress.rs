//! Progress of long work, and a way to stop it: one reporter for every layer.
//!
//! Long computations (form factors, radiosity rows, illuminance at many points, whole studies)
//! take a `&dyn Progress`. They announce their stages, count finished units of work from worker
//! threads, pass on notes the user should read before a long stage (the memory it will take), and
//! check between units of work whether they should stop. The command line draws bars from it, the
//! Python package calls back into Python and checks for Ctrl-C.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// What long work reports while it runs, and how it is stopped. Every method has a default that
/// does nothing, so an implementation keeps only what it shows.
pub trait Progress: Sync {
    /// A stage begins, with `total` units of work (0: unknown).
    fn stage(&self, _name: &str, _total: u64) {}
    /// The current stage's units of work, once known (a stage announced with 0 before its work was
    /// sized).
    fn set_total(&self, _total: u64) {}
    /// `done` more units of the current stage are finished.
    fn advance(&self, _done: u64) {}
    /// Whether the caller wants the work to stop (checked between units of work).
    fn cancelled(&self) -> bool {
        false
    }
    /// Something the user should read before a long stage starts (the memory it will take).
    fn note(&self, _message: &str) {}
}

/// No progress reported, never cancelled.
pub struct Silent;

impl Progress for Silent {}

/// A counter of finished units and a cancel flag, for callers that poll.
#[derive(Default)]
pub struct Counter {
    pub done: AtomicU64,
    pub cancel: AtomicBool,
}

impl Progress for Counter {
    fn advance(&self, done: u64) {
        self.done.fetch_add(done, Ordering::Relaxed);
    }
    fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_counter_counts_and_cancels() {
        let c = Counter::default();
        let p: &dyn Progress = &c;
        p.stage("rows", 10);
        p.advance(3);
        p.advance(4);
        assert_eq!(c.done.load(Ordering::Relaxed), 7);
        assert!(!p.cancelled());
        c.cancel.store(true, Ordering::Relaxed);
        assert!(p.cancelled());
        assert!(!Silent.cancelled());
    }
}
