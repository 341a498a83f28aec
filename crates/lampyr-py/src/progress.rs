//! Long engine calls: run on a worker thread with the GIL released, while the calling thread polls
//! for Ctrl-C and draws the progress display.
//!
//! Python runs signal handlers only on its main thread, and `PyErr_CheckSignals` does nothing on
//! any other, so the engine's worker threads cannot notice a Ctrl-C themselves. The calling thread
//! therefore waits in slices of [`POLL`]: between slices it takes the GIL, calls
//! `py.check_signals()` and, when that raises `KeyboardInterrupt`, sets the cancel flag that the
//! engine's `cancelled()` reads ([`Monitor`] implements both `lighting::Progress` and
//! `study::Observer`). The engine stops within one unit of work and returns `Error::Cancelled`;
//! the `KeyboardInterrupt` is raised.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc;
use std::sync::Mutex;
use std::time::Duration;

use pyo3::prelude::*;

use crate::errors;

/// How often the calling thread looks for Ctrl-C and redraws the progress display.
const POLL: Duration = Duration::from_millis(50);

/// Progress counters and the cancel flag, shared with the engine's worker threads.
pub struct Monitor {
    stage: Mutex<(String, u64)>,
    done: AtomicU64,
    cancel: AtomicBool,
}

impl Monitor {
    fn new(stage: &str, total: u64) -> Monitor {
        Monitor {
            stage: Mutex::new((stage.to_string(), total)),
            done: AtomicU64::new(0),
            cancel: AtomicBool::new(false),
        }
    }

    /// The current stage, its total (0: unknown) and the units done.
    fn snapshot(&self) -> (String, u64, u64) {
        let stage = self.stage.lock().map(|s| s.clone()).unwrap_or_default();
        (stage.0, stage.1, self.done.load(Ordering::Relaxed))
    }
}

impl lampyr::lighting::Progress for Monitor {
    fn advance(&self, done: u64) {
        self.done.fetch_add(done, Ordering::Relaxed);
    }
    fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }
}

impl lampyr::study::Observer for Monitor {
    fn stage(&self, name: &str, total: u64) {
        if let Ok(mut stage) = self.stage.lock() {
            *stage = (name.to_string(), total);
        }
        self.done.store(0, Ordering::Relaxed);
    }
    fn advance(&self, done: u64) {
        self.done.fetch_add(done, Ordering::Relaxed);
    }
    fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }
}

/// The progress display `progress` asks for (`lampyr._progress.display`), or `None`.
fn display<'py>(py: Python<'py>, progress: Option<&Bound<'py, PyAny>>) -> PyResult<Option<Bound<'py, PyAny>>> {
    let Some(progress) = progress else {
        return Ok(None);
    };
    let shown = py.import("lampyr._progress")?.call_method1("display", (progress,))?;
    Ok((!shown.is_none()).then_some(shown))
}

/// Runs `work` on a worker thread without the GIL, in parallel inside the engine, raising
/// `KeyboardInterrupt` on Ctrl-C and drawing progress as `progress` asks (False, True, or a
/// callable `progress(stage, done, total)`; None as False). `stage` and `total` name the first stage and its
/// units of work (0: unknown). Panics become `InternalError`.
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
    let outcome = std::thread::scope(|scope| {
        let (sender, mut receiver) = mpsc::channel();
        let monitor = &monitor;
        scope.spawn(move || {
            let outcome = errors::catch(|| work(monitor));
            let _ = sender.send(outcome);
        });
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
                let (name, total, done) = monitor.snapshot();
                if let Err(e) = shown.call_method1("update", (name, done, total)) {
                    // A display that fails (a callback that raises) stops the work too.
                    monitor.cancel.store(true, Ordering::Relaxed);
                    display_error = Some(e);
                }
            }
        }
    });
    if let Some(shown) = &shown {
        if display_error.is_none() && interrupt.is_none() {
            let (name, total, done) = monitor.snapshot();
            let _ = shown.call_method1("update", (name, done, total));
        }
        shown.call_method0("close")?;
    }
    if let Some(e) = interrupt.or(display_error) {
        return Err(e);
    }
    match outcome {
        Some(outcome) => errors::settle(py, outcome),
        None => Err(pyo3::exceptions::PyRuntimeError::new_err("the lampyr worker thread stopped without a result")),
    }
}
