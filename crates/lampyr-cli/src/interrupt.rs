//! Ctrl-C (SIGINT): the command stops at once with status 130 and says what it leaves behind.
//!
//! Every file is written to a temporary name and renamed when complete
//! ([`lampyr::io::atomic`]), so an interruption never leaves a half-written file under a real
//! name. Before the first file is written the command has written nothing: the output folders it
//! created for the run are removed again (when still empty) and it says so. While it writes, it
//! says which folder holds the complete files written so far.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// What an interruption leaves: the folders the command created for its output, and the folder it
/// is writing into (none before the first file).
struct Leftovers {
    created: Vec<PathBuf>,
    writing_into: Option<PathBuf>,
    /// The folder of a sweep's variants, each written whole or not at all.
    variants_into: Option<PathBuf>,
}

static LEFTOVERS: Mutex<Leftovers> =
    Mutex::new(Leftovers { created: Vec::new(), writing_into: None, variants_into: None });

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

/// Set once the work is handed over to a child process.
static HANDED_OVER: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Notes that the work is handed over to a child process: Ctrl-C is then the child's to handle.
pub fn handed_over() {
    HANDED_OVER.store(true, std::sync::atomic::Ordering::Relaxed);
}

/// Notes that the command now runs a sweep's variants into `folder`.
pub fn writing_variants_into(folder: &Path) {
    LEFTOVERS.lock().unwrap_or_else(|p| p.into_inner()).variants_into = Some(folder.to_path_buf());
}

/// The message of an interruption, after removing the still empty folders created for the output.
fn clean_up_and_describe() -> String {
    let leftovers = LEFTOVERS.lock().unwrap_or_else(|p| p.into_inner());
    if let Some(folder) = &leftovers.variants_into {
        return format!(
            "interrupted: the variants finished so far are in {}; the same command again runs only the others",
            folder.display()
        );
    }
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

/// Installs the Ctrl-C handler (the `ctrlc` crate, which runs it on a thread of its own, so it may
/// print and exit): it says what was written and exits with [`INTERRUPTED_STATUS`]. Where no handler
/// can be installed, Ctrl-C keeps its default action (the command stops silently).
pub fn install() {
    let _ = ctrlc::set_handler(|| {
        if HANDED_OVER.load(std::sync::atomic::Ordering::Relaxed) {
            // The child the work was handed to has the same Ctrl-C, says what it leaves and exits;
            // this command then exits with its status.
            return;
        }
        eprintln!("\nlampyr: {}", clean_up_and_describe());
        std::process::exit(INTERRUPTED_STATUS);
    });
}
