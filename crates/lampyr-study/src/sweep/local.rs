//! A study on this machine: the variants that are not done, several at once on every core, then
//! the table.
//!
//! One variant alone keeps two cores only partly busy (its stages are parallel, its set-up and
//! its files are not), so variants run side by side, and their own parallel work fills the gaps.

use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;

use super::variant::{remove_stale_variants, run_job, Row};
use super::{table, Plan};
use lampyr::progress::Progress;
use lampyr::{Error, Result};

/// What a sweep did.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// Variants run now.
    pub ran: usize,
    /// Variants found done from an earlier run.
    pub reused: usize,
    /// Variants that failed (now or before): their rows hold the error.
    pub failed: usize,
    /// Files written into the output folder (the table and plots).
    pub files: Vec<String>,
    /// Every variant's row, in the plan's order.
    pub rows: Vec<Row>,
}

/// Runs every variant of `plan` that is not done into `out`, then writes the table. Reports the
/// stage `variants` with one unit a variant to run; stops between variants (and inside them) when
/// `progress` is cancelled, with [`Error::Cancelled`], keeping every variant that finished.
pub fn run_local(plan: &Plan, out: &Path, progress: &dyn Progress) -> Result<Outcome> {
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    remove_stale_variants(out)?;
    let done = table::read_rows(plan, out)?;
    let todo: Vec<_> = plan.jobs.iter().zip(&done).filter(|(_, r)| r.is_none()).map(|(j, _)| j).collect();
    progress.stage("variants", todo.len() as u64);
    let ran = AtomicUsize::new(0);
    todo.par_iter().with_max_len(1).try_for_each(|job| {
        if progress.cancelled() {
            return Err(Error::Cancelled);
        }
        let (_, did_run) = run_job(job, &plan.keys, out, progress)?;
        if did_run {
            ran.fetch_add(1, Ordering::Relaxed);
        }
        progress.advance(1);
        Ok(())
    })?;
    let (files, rows) = table::write_table(plan, out)?;
    let rows: Vec<Row> = rows.into_iter().flatten().collect();
    let ran = ran.into_inner();
    Ok(Outcome {
        ran,
        reused: plan.jobs.len() - ran,
        failed: rows.iter().filter(|r| r.error.is_some()).count(),
        files,
        rows,
    })
}

/// Threads the variants run on (every core, or `RAYON_NUM_THREADS`).
pub fn threads() -> usize {
    rayon::current_num_threads()
}
