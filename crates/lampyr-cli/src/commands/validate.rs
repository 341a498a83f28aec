//! `lampyr validate`: the closed-form catalogue with every method.

use anyhow::Result;
use lampyr::formfactor::area::AreaParams;
use lampyr::formfactor::Method;
use lampyr::validation::{catalogue, run_case};

use super::MethodArgs;

#[derive(clap::Args)]
pub struct Args {
    /// Methods to run (all when not given); repeat for several.
    #[arg(long = "only", value_name = "METHOD")]
    pub only: Vec<String>,
    /// Hemicube / cubic-tetrahedron resolution.
    #[arg(long, default_value_t = lampyr::formfactor::PointMethodParams::default().resolution)]
    pub resolution: usize,
    /// Hemisphere rays per point.
    #[arg(long, default_value_t = lampyr::formfactor::PointMethodParams::default().samples)]
    pub samples: usize,
    /// Print a JSON array of results.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: Args) -> Result<()> {
    let base = MethodArgs {
        method: "analytic".into(),
        resolution: args.resolution,
        samples: args.samples,
        seed: 0,
        source_subdivision: None,
    }
    .params()?;
    let methods: Vec<Method> = if args.only.is_empty() {
        lampyr::formfactor::available_methods()
    } else {
        args.only.iter().map(|m| m.parse()).collect::<Result<_, _>>()?
    };
    for warning in methods.iter().filter_map(|m| m.warning()) {
        eprintln!("lampyr: warning: {warning}");
    }
    let cases = catalogue();
    let bar = indicatif::ProgressBar::new((cases.len() * methods.len()) as u64);
    let mut results = Vec::new();
    for case in &cases {
        for &method in &methods {
            bar.set_message(format!("{} by {method}", case.name));
            let r = run_case(case, &AreaParams { method, ..base })?;
            results.push(r);
            bar.inc(1);
        }
    }
    bar.finish_and_clear();
    if args.json {
        crate::outln!("{}", serde_json::to_string_pretty(&results)?);
    } else {
        crate::outln!(
            "{:<36} {:<18} {:>12} {:>12} {:>11} {:>9} {:>9}",
            "case",
            "method",
            "value",
            "reference",
            "rel. error",
            "tolerance",
            "seconds"
        );
        for r in &results {
            let tolerance = match (r.tolerance, r.within_tolerance) {
                (Some(t), Some(true)) => format!("{t:.0e}"),
                (Some(t), _) => format!("{t:.0e} (!)"),
                (None, _) => "-".to_string(),
            };
            crate::outln!(
                "{:<36} {:<18} {:>12.7} {:>12.6} {:>11.2e} {:>9} {:>9.3}",
                r.name,
                r.method.name(),
                r.value,
                r.reference,
                r.relative_error,
                tolerance,
                r.seconds
            );
        }
    }
    // The verdict: every judged result within its method's tolerance, or an error naming the others.
    let judged: Vec<_> = results.iter().filter(|r| r.within_tolerance.is_some()).collect();
    let outside: Vec<String> = judged
        .iter()
        .filter(|r| r.within_tolerance == Some(false))
        .map(|r| format!("{} by {} ({:+.2e})", r.name, r.method, r.relative_error))
        .collect();
    let unjudged = results.len() - judged.len();
    let note = if unjudged > 0 {
        format!(" ({unjudged} by pixel-count not judged: the method is biased)")
    } else {
        String::new()
    };
    let verdict = format!("{} of {} within tolerance{note}", judged.len() - outside.len(), judged.len());
    if args.json {
        eprintln!("lampyr: {verdict}");
    } else {
        crate::outln!("{verdict}");
    }
    if !outside.is_empty() {
        anyhow::bail!("{} outside tolerance: {}", outside.len(), outside.join(", "));
    }
    Ok(())
}
