//! `lampyr sweep STUDY.toml --out DIR`: a design study, every variant of a base scene run on this
//! machine's cores into its own folder, and `sweep.csv` with the plots. With `--scheduler`, the
//! same study on a Dask cluster, handed over to the Python package (`python -m lampyr sweep`).

use std::path::PathBuf;

use anyhow::{bail, Result};
use lampyr_study::sweep::{run_local, Plan, SWEEP_CSV, VARIANTS_DIR};

#[derive(clap::Args)]
pub struct Args {
    /// The study file (TOML, see docs/design-study.md): a base scene and the keys to vary.
    pub study: PathBuf,
    /// Folder for sweep.csv, the plots and a folder a variant under variants/ (created if missing).
    /// A study run again into the same folder runs only the variants not done there.
    #[arg(long, short = 'o', default_value = "lampyr-sweep")]
    pub out: PathBuf,
    /// A Dask scheduler (tcp://HOST:8786) to run the variants on, through the Python package
    /// (`pip install 'lampyr[dask]'`); the Python it runs is $LAMPYR_PYTHON, else python3.
    #[arg(long)]
    pub scheduler: Option<String>,
    /// Check the study and list its variants without running any.
    #[arg(long)]
    pub dry_run: bool,
}

/// Runs the same study with `python -m lampyr sweep`, which has Dask.
fn hand_over(args: &Args, scheduler: &str) -> Result<()> {
    let python = std::env::var_os("LAMPYR_PYTHON").unwrap_or_else(|| "python3".into());
    let probe = std::process::Command::new(&python)
        .args(["-c", "import lampyr, dask.distributed"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status();
    if !probe.is_ok_and(|s| s.success()) {
        bail!(
            "--scheduler runs the sweep through lampyr's Python package with Dask, which {} cannot import: \
             install it with `pip install 'lampyr[dask]'` (or point LAMPYR_PYTHON at a Python that has it), \
             or leave --scheduler out to run on this machine",
            python.to_string_lossy()
        );
    }
    crate::interrupt::handed_over();
    let status = std::process::Command::new(&python)
        .args(["-m", "lampyr", "sweep"])
        .arg(&args.study)
        .arg("--out")
        .arg(&args.out)
        .args(["--scheduler", scheduler])
        .status()?;
    if !status.success() {
        // A child killed by a signal exits as shells report it, 128 + the signal.
        #[cfg(unix)]
        let signal = std::os::unix::process::ExitStatusExt::signal(&status);
        #[cfg(not(unix))]
        let signal: Option<i32> = None;
        std::process::exit(status.code().unwrap_or_else(|| 128 + signal.unwrap_or(0)));
    }
    Ok(())
}

pub fn run(args: Args) -> Result<()> {
    // Everything is checked before anything runs.
    let plan = Plan::read(&args.study)?;
    if args.dry_run {
        let joined = if plan.combine == lampyr_study::sweep::Combine::Zip { " zipped with " } else { " × " };
        crate::outln!("{} of {}", variants(plan.jobs.len()), plan.keys.join(joined));
        for job in &plan.jobs {
            crate::outln!("{}  {}", job.id, settings(plan.keys.iter().zip(&job.values)));
        }
        return Ok(());
    }
    if let Some(scheduler) = &args.scheduler {
        return hand_over(&args, scheduler);
    }
    super::check_output_folder(&args.out)?;
    crate::interrupt::writing_variants_into(&args.out);
    eprintln!(
        "lampyr: {} on {} threads into {}",
        variants(plan.jobs.len()),
        lampyr_study::sweep::local::threads(),
        args.out.join(VARIANTS_DIR).display()
    );
    let bars = crate::progress::StageBars::default();
    let outcome = run_local(&plan, &args.out, &bars);
    bars.finish();
    let outcome = outcome?;
    crate::outln!(
        "lampyr sweep: {}: {}, {} run now, {} done before, {} failed",
        args.study.display(),
        variants(plan.jobs.len()),
        outcome.ran,
        outcome.reused,
        outcome.failed
    );
    let best = outcome
        .rows
        .iter()
        .filter(|r| r.error.is_none())
        .filter_map(|r| Some((r.escape_efficiency?, r)))
        .max_by(|a, b| a.0.total_cmp(&b.0));
    if let Some((e, row)) = best {
        crate::outln!(
            "highest escape efficiency {:.3} % at {}",
            100.0 * e,
            settings(row.values.iter().map(|(k, v)| (k, v)))
        );
    }
    for row in outcome.rows.iter().filter(|r| r.error.is_some()) {
        let given = settings(row.values.iter().map(|(k, v)| (k, v)));
        eprintln!("lampyr: variant {} ({given}) failed: {}", row.id, row.error.as_deref().unwrap_or(""));
    }
    // The table comes first, then the plots.
    let plots = outcome.files.get(1..).unwrap_or_default();
    if plots.is_empty() {
        crate::outln!("{SWEEP_CSV} in {}", args.out.display());
    } else {
        crate::outln!("{SWEEP_CSV} in {}, with {}", args.out.display(), plots.join(", "));
    }
    Ok(())
}

/// A variant's values: `key = value, key = value`.
fn settings<'a>(pairs: impl Iterator<Item = (&'a String, &'a String)>) -> String {
    pairs.map(|(k, v)| format!("{k} = {v}")).collect::<Vec<_>>().join(", ")
}

/// "1 variant", "3 variants".
fn variants(n: usize) -> String {
    if n == 1 {
        "1 variant".into()
    } else {
        format!("{n} variants")
    }
}
