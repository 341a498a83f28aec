//! A study on this machine: the variants that are not done, several at once on every core, then
//! the table.
//!
//! One variant alone keeps two cores only partly busy (its stages are parallel, its set-up and
//! its files are not), so variants run side by side, one a core, and their own parallel work
//! fills the gaps. Each gives the same bits as `lampyr run` of its scene: the results do not depend
//! on how the work is shared between threads.

use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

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
    let next = AtomicUsize::new(0);
    let stop = std::sync::atomic::AtomicBool::new(false);
    // One thread a core takes the next variant; the variants' parallel stages share the pool.
    let worker = || -> Result<()> {
        loop {
            let k = next.fetch_add(1, Ordering::Relaxed);
            let Some(job) = todo.get(k) else { return Ok(()) };
            if stop.load(Ordering::Relaxed) || progress.cancelled() {
                return Err(Error::Cancelled);
            }
            let result = run_job(job, &plan.keys, out, progress);
            let (_, did_run) = result.inspect_err(|_| stop.store(true, Ordering::Relaxed))?;
            if did_run {
                ran.fetch_add(1, Ordering::Relaxed);
            }
            progress.advance(1);
        }
    };
    let results: Vec<Result<()>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads().min(todo.len()).max(1)).map(|_| scope.spawn(worker)).collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or_else(|_| Err(Error::InvalidParameter("a variant's thread panicked".into()))))
            .collect()
    });
    // A real error before the cancellations it caused in the other threads.
    let mut cancelled = false;
    for result in results {
        match result {
            Ok(()) => {}
            Err(Error::Cancelled) => cancelled = true,
            Err(e) => return Err(e),
        }
    }
    if cancelled {
        return Err(Error::Cancelled);
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::variant::{variant_folder, SUMMARY_JSON};
    use crate::sweep::SWEEP_CSV;
    use lampyr::progress::{Counter, Silent};

    /// A small spiral lamp over a 3 × 3 grid, its studies coarse enough to take a fraction of a
    /// second.
    const BASE: &str = "[[surface]]\nname = \"lamp\"\n\
        generator = { kind = \"spiral\", preset = \"23W\", segments_around = 6, edge_length_mm = 12 }\n\
        emit = { flux_lm = 1500 }\n\n[[receiver]]\nname = \"floor\"\nkind = \"grid\"\ncentre_m = [0, 0, 1.2]\n\
        normal = [0, 0, -1]\nsize_m = [2, 2]\nspacing_m = 0.7\n\n[analysis]\nc_step_deg = 90\ngamma_step_deg = 45\nrays_per_patch = 16\n\
        resolution = 32\ntolerance = 0.05\nphotometric_distance = false\n\n\
        [output]\nreport = true\npng = false\nply = false\nies = false\nldt = false\ncsv = false\n";

    fn study(dir: &Path) -> Plan {
        std::fs::write(dir.join("scene.toml"), BASE).unwrap();
        let path = dir.join("study.toml");
        std::fs::write(&path, "base = \"scene.toml\"\n[vary]\n\"surface[0].generator.pitch_mm\" = [26, 8, 30]\n")
            .unwrap();
        Plan::read(&path).unwrap()
    }

    #[test]
    fn a_sweep_runs_what_is_missing_and_records_failures() {
        let dir = tempfile::tempdir().unwrap();
        let plan = study(dir.path());
        let out = dir.path().join("out");
        let first = run_local(&plan, &out, &Silent).unwrap();
        assert_eq!((first.ran, first.reused, first.failed), (3, 0, 1));
        let csv = std::fs::read_to_string(out.join(SWEEP_CSV)).unwrap();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 4, "{csv}");
        assert!(lines[0].starts_with("variant,surface[0].generator.pitch_mm,status,error,self_interception"), "{csv}");
        assert!(lines[0].ends_with("floor mean_lx,floor min_lx,floor U0"), "{csv}");
        assert!(lines[1].contains(",26,ok,,0."), "{csv}");
        assert!(lines[2].contains(",8,failed,") && lines[2].contains("neighbouring rings would touch"), "{csv}");
        // The failed variant's row has no numbers; the others have every one.
        assert!(lines[2].ends_with(",,,,,,,"), "{csv}");
        // The others have every number but the photometric distance, which the scene does not ask for.
        let fields: Vec<&str> = lines[3].split(',').collect();
        assert_eq!(fields.len(), 11, "{csv}");
        let empty: Vec<usize> = (0..fields.len()).filter(|&i| fields[i].is_empty()).collect();
        assert_eq!(empty, [3, 7], "{csv}");

        // Each variant gives what its scene gives run alone, to the bit.
        for (job, row) in plan.jobs.iter().zip(&first.rows) {
            if row.error.is_some() {
                continue;
            }
            let setup = crate::scene_file::SceneFile::parse(&job.scene_text, &job.scene_path).unwrap().build().unwrap();
            let alone = crate::study::run(setup, &Silent).unwrap();
            let lamp = alone.lamp.as_ref().unwrap().interception.as_ref().unwrap();
            assert_eq!(row.escape_efficiency.map(f64::to_bits), Some(lamp.escape_efficiency.to_bits()));
            assert_eq!(row.receivers[0].mean.to_bits(), alone.receivers[0].mean.to_bits());
            assert!(variant_folder(&out, &job.id).join("report.json").is_file());
        }

        // Again: nothing runs, the table is the same.
        let second = run_local(&plan, &out, &Silent).unwrap();
        assert_eq!((second.ran, second.reused, second.failed), (0, 3, 1));
        assert_eq!(std::fs::read_to_string(out.join(SWEEP_CSV)).unwrap(), csv);

        // A variant lost (an interrupted sweep): only it runs again, and the table comes out the same.
        std::fs::remove_dir_all(variant_folder(&out, &plan.jobs[2].id)).unwrap();
        let third = run_local(&plan, &out, &Silent).unwrap();
        assert_eq!((third.ran, third.reused), (1, 2));
        assert_eq!(std::fs::read_to_string(out.join(SWEEP_CSV)).unwrap(), csv);
    }

    #[test]
    fn a_cancelled_sweep_leaves_no_variant_half_written() {
        let dir = tempfile::tempdir().unwrap();
        let plan = study(dir.path());
        let out = dir.path().join("out");
        // A temporary folder a killed process left behind is cleared.
        let stale = out.join(crate::sweep::VARIANTS_DIR).join(".abc.1-0.partial");
        std::fs::create_dir_all(stale.join("inner")).unwrap();
        let cancel = Counter::default();
        cancel.cancel.store(true, std::sync::atomic::Ordering::Relaxed);
        assert!(matches!(run_local(&plan, &out, &cancel), Err(Error::Cancelled)));
        let left: Vec<_> = std::fs::read_dir(out.join(crate::sweep::VARIANTS_DIR)).unwrap().collect();
        assert!(left.is_empty(), "{left:?}");
        assert!(!variant_folder(&out, &plan.jobs[0].id).join(SUMMARY_JSON).exists());

        // Cancelled once the first variant is done: the ones running stop inside their studies and
        // leave nothing; the first stays.
        struct AfterFirst(Counter);
        impl Progress for AfterFirst {
            fn advance(&self, done: u64) {
                self.0.advance(done);
            }
            fn cancelled(&self) -> bool {
                self.0.done.load(std::sync::atomic::Ordering::Relaxed) >= 1
            }
        }
        let after_first = AfterFirst(Counter::default());
        assert!(matches!(run_local(&plan, &out, &after_first), Err(Error::Cancelled)));
        let names: Vec<String> = std::fs::read_dir(out.join(crate::sweep::VARIANTS_DIR))
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert!(names.iter().all(|n| !n.starts_with('.')), "a half-written variant: {names:?}");
        assert!((1..3).contains(&names.len()), "{names:?}");
        // Started again, it does the rest.
        let outcome = run_local(&plan, &out, &Silent).unwrap();
        assert_eq!((outcome.ran + outcome.reused, outcome.reused), (3, names.len()));
    }
}
