//! Ctrl-C (SIGINT): the command stops at once with status 130 and says what it leaves behind.
//!
//! Every file is written to a temporary name and renamed when complete
//! ([`lampyr::io::atomic`]), so an interruption never leaves a half-written file under a real
//! name. Before the first file is written the command has written nothing: the output folders it
//! created for the run are removed again (when still empty) and it says so. While it writes, it
//! says which folder holds the complete files written so far.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::Duration;

/// Set by the signal handler; read by the watcher thread.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// What an interruption leaves: the folders the command created for its output, and the folder it
/// is writing into (none before the first file).
struct Leftovers {
    created: Vec<PathBuf>,
    writing_into: Option<PathBuf>,
}

static LEFTOVERS: Mutex<Leftovers> = Mutex::new(Leftovers { created: Vec::new(), writing_into: None });

/// Exit status of a command stopped by SIGINT (128 + 2), as shells report it.
pub const INTERRUPTED_STATUS: i32 = 130;

/// Notes a folder this command created for its output, to be removed if it is interrupted before
/// it writes anything there.
pub fn created_folder(folder: &Path) {
    LEFTOVERS.lock().unwrap_or_else(|p| p.into_inner()).created.push(folder.to_path_buf());
}

/// Notes that the command now writes its files into `folder`.
pub fn writing_into(folder: &Path) {
    LEFTOVERS.lock().unwrap_or_else(|p| p.into_inner()).writing_into = Some(folder.to_path_buf());
}

/// The message of an interruption, after removing the still empty folders created for the output.
fn clean_up_and_describe() -> String {
    let leftovers = LEFTOVERS.lock().unwrap_or_else(|p| p.into_inner());
    match &leftovers.writing_into {
        None => {
            // `remove_dir` removes empty folders only.
            for folder in leftovers.created.iter().rev() {
                let _ = std::fs::remove_dir(folder);
            }
            "interrupted, nothing written".to_string()
        }
        Some(folder) => format!(
            "interrupted while writing into {}: the files there under their own names are complete, \
             the others are missing (report.json, written last, among them)",
            folder.display()
        ),
    }
}

/// Installs the SIGINT handler and the thread that acts on it: it prints what was written and exits
/// with [`INTERRUPTED_STATUS`].
pub fn install() {
    if !handle_sigint() {
        return;
    }
    let watcher = std::thread::Builder::new().name("interrupt".into()).spawn(|| loop {
        if INTERRUPTED.load(Ordering::SeqCst) {
            eprintln!("\nlampyr: {}", clean_up_and_describe());
            std::process::exit(INTERRUPTED_STATUS);
        }
        std::thread::sleep(Duration::from_millis(20));
    });
    if watcher.is_err() {
        // Without the watcher, Ctrl-C keeps its default action (the command stops silently).
        restore_default();
    }
}

#[cfg(unix)]
mod unix {
    use super::INTERRUPTED;
    use std::sync::atomic::Ordering;

    /// SIGINT, 2 on every Unix.
    pub const SIGINT: i32 = 2;
    /// `SIG_DFL`.
    pub const DEFAULT_ACTION: usize = 0;
    /// `SIG_IGN`.
    pub const IGNORE: usize = 1;
    /// `SIG_ERR`.
    pub const ERROR: usize = usize::MAX;

    /// Sets the flag and nothing else: the only thing a signal handler may safely do here.
    pub extern "C" fn on_sigint(_signal: i32) {
        INTERRUPTED.store(true, Ordering::SeqCst);
    }

    #[allow(unsafe_code)]
    extern "C" {
        /// The C library's `signal(2)`; its handler argument and result are `sighandler_t`, a
        /// function pointer, passed as an address.
        pub fn signal(signum: i32, handler: usize) -> usize;
    }
}

/// Points SIGINT at the handler; false where that is not possible (not Unix, or refused) or where
/// the command was started with SIGINT ignored (`nohup`, a background job), which stays so.
#[cfg(unix)]
fn handle_sigint() -> bool {
    let handler = unix::on_sigint as extern "C" fn(i32) as usize;
    // SAFETY: `signal` is the C library's, declared with its ABI; the handler only stores to an
    // atomic, which is async-signal-safe.
    #[allow(unsafe_code)]
    let previous = unsafe { unix::signal(unix::SIGINT, handler) };
    if previous == unix::IGNORE {
        // SAFETY: as above; SIG_IGN is a valid action.
        #[allow(unsafe_code)]
        unsafe {
            unix::signal(unix::SIGINT, unix::IGNORE);
        }
        return false;
    }
    previous != unix::ERROR
}

#[cfg(unix)]
fn restore_default() {
    // SAFETY: as in `handle_sigint`; SIG_DFL is a valid action.
    #[allow(unsafe_code)]
    unsafe {
        unix::signal(unix::SIGINT, unix::DEFAULT_ACTION);
    }
}

#[cfg(not(unix))]
fn handle_sigint() -> bool {
    false
}

#[cfg(not(unix))]
fn restore_default() {}
