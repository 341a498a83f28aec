//! Long engine calls: run on a worker thread with the GIL released, while the calling thread polls
//! for Ctrl-C and draws the progress display.
//!
//! Python runs signal handlers only on its main thread, and `PyErr_CheckSignals` does nothing on
//! any other, so the engine's worker threads cannot notice a Ctrl-C themselves. The calling thread
//! therefore waits in slices of [`POLL`]: between slices it takes the GIL, calls
//! `py.check_signals()` and, when that raises `KeyboardInterrupt`, sets the cancel flag that the
//! engine's `cancelled()` reads ([`Monitor`] implements `lampyr::progress::Progress`). The engine stops within one unit of work and returns `Error::Cancelled`;
//! the `KeyboardInterrupt` is raised.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc;
use std::sync::Mutex;
use std::time::Duration;

use pyo3::prelude::*;

use crate::errors;

/// Stack of the worker thread, bytes: that of a program's main thread, where the command line runs
/// the same engine code.
const WORKER_STACK: usize = 8 << 20;

/// How often the calling thread looks for Ctrl-C and redraws the progress display.
const POLL: Duration = Duration::from_millis(50);

/// A stage of a long call: its name, its units of work (0: unknown), and the units done when
/// it ended (`None` while it runs).
type Stage = (String, u64, Option<u64>);

/// Progress counters and the cancel flag, shared with the engine's worker threads.
pub struct Monitor {
    stages: Mutex<Vec<Stage>>,
    done: AtomicU64,
    cancel: AtomicBool,
}

impl Monitor {
    fn new(stage: &str, total: u64) -> Monitor {
        Monitor {
            stages: Mutex::new(vec![(stage.to_string(), total, None)]),
            done: AtomicU64::new(0),
            cancel: AtomicBool::new(false),
        }
    }

    /// The stages from `first` on, as (name, done, total): those that ended with their final
    /// count, the running one with the count so far.
    fn since(&self, first: usize) -> Vec<(String, u64, u64)> {
        let Ok(stages) = self.stages.lock() else {
            return Vec::new();
        };
        let done = self.done.load(Ordering::Relaxed);
        stages.iter().skip(first).cloned().map(|(name, total, ended)| (name, ended.unwrap_or(done), total)).collect()
    }
}

impl lampyr::progress::Progress for Monitor {
    fn stage(&self, name: &str, total: u64) {
        if let Ok(mut stages) = self.stages.lock() {
            let done = self.done.swap(0, Ordering::Relaxed);
            let first = stages.len() == 1;
            match stages.last_mut() {
                // The stage a call announced before its work began, begun again: one stage.
                Some(last) if first && last.0 == name && done == 0 => last.1 = total,
                Some(last) => {
                    last.2 = Some(done);
                    stages.push((name.to_string(), total, None));
                }
                None => stages.push((name.to_string(), total, None)),
            }
        }
    }
    fn set_total(&self, total: u64) {
        if let Ok(mut stages) = self.stages.lock() {
            if let Some(last) = stages.last_mut() {
                last.1 = total;
            }
        }
    }
    fn advance(&self, done: u64) {
        self.done.fetch_add(done, Ordering::Relaxed);
    }
    fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }
}

/// The progress display `progress` asks for (`lampyr._progress.display`; not given, a bar when
/// stderr is a terminal), or `None`.
fn display<'py>(py: Python<'py>, progress: Option<&Bound<'py, PyAny>>) -> PyResult<Option<Bound<'py, PyAny>>> {
    let progress = progress.cloned().unwrap_or_else(|| py.None().into_bound(py));
    let shown = py.import("lampyr._progress")?.call_method1("display", (progress,))?;
    Ok((!shown.is_none()).then_some(shown))
}

/// Runs `work` on a worker thread without the GIL, in parallel inside the engine, raising
/// `KeyboardInterrupt` on Ctrl-C and drawing progress as `progress` asks (False or None, True,
/// or a callable `progress(stage, done, total)`). `stage` and `total` name the first stage and
/// its units of work (0: unknown). Panics become `InternalError`.
pub fn run<T: Send>(
    py: Python<'_>,
    progress: Option<&Bound<'_, PyAny>>,
    stage: &str,
    total: u64,
    work: impl FnOnce(&Monitor) -> lampyr::Result<T> + Send,
) -> PyResult<T> {
    let shown = display(py, progress)?;
    let monitor = Monitor::new(stage, total);
    let mut interrupt: Option<PyErr> = None;
    let mut display_error: Option<PyErr> = None;
    // Every stage is shown, however short: those that ended between two looks with their final count.
    let mut shown_stages = 0;
    let mut show = |shown: &Bound<'_, PyAny>| -> PyResult<()> {
        let stages = monitor.since(shown_stages);
        let ended = stages.len().saturating_sub(1);
        for (name, done, total) in stages {
            shown.call_method1("update", (name, done, total))?;
        }
        shown_stages += ended;
        Ok(())
    };
    let outcome = std::thread::scope(|scope| {
        let (sender, mut receiver) = mpsc::channel();
        let monitor = &monitor;
        let worker =
            std::thread::Builder::new().name("lampyr".into()).stack_size(WORKER_STACK).spawn_scoped(scope, move || {
                let outcome = errors::catch(|| work(monitor));
                let _ = sender.send(outcome);
            });
        if let Err(e) = worker {
            let payload: Box<dyn std::any::Any + Send> = Box::new(format!("cannot start a worker thread: {e}"));
            return Some(Err(payload));
        }
        loop {
            // A receiver is not Sync: it travels into the GIL-free wait and back.
            let (back, waited) = py.detach(move || {
                let waited = receiver.recv_timeout(POLL);
                (receiver, waited)
            });
            receiver = back;
            match waited {
                Ok(outcome) => return Some(outcome),
                Err(mpsc::RecvTimeoutError::Disconnected) => return None,
                Err(mpsc::RecvTimeoutError::Timeout) => {}
            }
            if interrupt.is_none() {
                if let Err(e) = py.check_signals() {
                    monitor.cancel.store(true, Ordering::Relaxed);
                    interrupt = Some(e);
                }
            }
            if let (Some(shown), None) = (&shown, &display_error) {
                if let Err(e) = show(shown) {
                    // A display that fails (a callback that raises) stops the work too.
                    monitor.cancel.store(true, Ordering::Relaxed);
                    display_error = Some(e);
                }
            }
        }
    });
    if let Some(shown) = &shown {
        if display_error.is_none() && interrupt.is_none() {
            show(shown)?;
        }
        shown.call_method0("close")?;
    }
    if let Some(e) = interrupt.or(display_error) {
        return Err(e);
    }
    match outcome {
        Some(outcome) => errors::settle(py, outcome),
        None => Err(errors::internal(py, &"the worker thread stopped without a result")),
    }
}
