//! `lampyr view-factor FROM TO`.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Result;
use lampyr::formfactor::area::{view_factor_with, Subdivision};
use lampyr::formfactor::Method;
use lampyr::Scene;

use super::{read_mesh, MethodArgs};

#[derive(clap::Args)]
pub struct Args {
    /// The emitting mesh (its front sides emit).
    pub from: PathBuf,
    /// The receiving mesh (its front sides receive). May be FROM itself.
    pub to: PathBuf,
    /// Further meshes that occlude (both sides).
    #[arg(long = "blocker", short = 'b')]
    pub blockers: Vec<PathBuf>,
    #[command(flatten)]
    pub method: MethodArgs,
    /// Unit of the files' coordinates: mm, cm, m or in.
    #[arg(long, default_value = "m")]
    pub unit: String,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: Args) -> Result<()> {
    let params = args.method.params()?;
    let warning = params.method.warning();
    if let Some(w) = warning {
        eprintln!("lampyr: warning: {w}");
    }
    let from = read_mesh(&args.from, &args.unit)?;
    let same = std::fs::canonicalize(&args.from).ok() == std::fs::canonicalize(&args.to).ok();
    let to = if same { None } else { Some(read_mesh(&args.to, &args.unit)?) };
    let blockers = args.blockers.iter().map(|b| read_mesh(b, &args.unit)).collect::<Result<Vec<_>>>()?;
    let mut meshes = vec![&from];
    if let Some(to) = &to {
        meshes.push(to);
    }
    meshes.extend(blockers.iter());
    // The analytic method visits every pair of triangles: say so before a long run.
    let pairs = from.len() as f64 * to.as_ref().unwrap_or(&from).len() as f64;
    if params.method == Method::Analytic && pairs > 1e7 {
        eprintln!(
            "lampyr: warning: the analytic method will visit {pairs:.2e} triangle pairs, which can take long; \
             --method hemisphere or hemicube costs one sample set per source point instead"
        );
    }
    if same && params.method == Method::Hemisphere && params.source_subdivision.is_none() {
        eprintln!(
            "lampyr: the view factor of a mesh to itself: {} source triangles, 7 points each, {} rays a point; \
             the bar shows the time left, and fewer --samples take less (the result comes with its standard error)",
            from.len(),
            params.point.samples
        );
    }
    let scene = Scene::new(&meshes);
    let to_index = if same { 0 } else { 1 };
    let (from_range, to_range) = (scene.mesh_triangles(0), scene.mesh_triangles(to_index));
    let start = Instant::now();
    // With the analytic method, shaded pairs are integrated over the source: a second pass at half
    // the subdivision (a quarter of the work) gives the change as an estimate of the error.
    let passes = if params.method == Method::Analytic { 2 } else { 1 };
    let bar = crate::progress::bar(format!("view factor by {}", params.method), passes * from_range.len() as u64);
    let progress = crate::progress::BarProgress(&bar);
    let first =
        view_factor_with(&scene, from_range.clone(), to_range.clone(), &params, Subdivision::AsChosen, &progress);
    let coarse = match &first {
        Ok((_, q)) if q.shaded_pairs > 0 => {
            Some(view_factor_with(&scene, from_range, to_range, &params, Subdivision::Halved, &progress))
        }
        _ => None,
    };
    bar.finish_and_clear();
    let (f, quadrature) = first?;
    let coarse = coarse.transpose()?;
    let seconds = start.elapsed().as_secs_f64();
    let from_area = from.area();
    let to_area = to.as_ref().unwrap_or(&from).area();
    let chosen = if params.source_subdivision.is_some() { "given" } else { "automatic" };
    // The estimate: where every shaded source had subdivision 1, halving changes nothing.
    let error = coarse
        .filter(|(_, c)| c.subdivision != quadrature.subdivision || quadrature.subdivision.1 > 1)
        .map(|(c, _)| (f - c).abs());
    // The hemisphere's independent binomial points: Var = Σ (w/A)² F_i (1 − F_i) / N, with the
    // mean F for each F_i.
    let sigma = (params.method == Method::Hemisphere).then(|| {
        let weights = quadrature.weight_squares / (from_area * from_area);
        ((f * (1.0 - f)).max(0.0) * weights / params.point.samples as f64).sqrt()
    });
    let exactness = match (params.method, coarse.is_some(), error) {
        (Method::Analytic, false, _) => "exact: no pair is shaded, each is a contour integral".to_string(),
        (Method::Analytic, true, Some(e)) => format!(
            "{} pairs shaded, integrated over the source at subdivision {} ({chosen}): estimated error {} \
             (the change from half that subdivision, not a bound)",
            quadrature.shaded_pairs,
            subdivision_text(quadrature.subdivision),
            if e > 0.0 { format!("±{e:.1e}") } else { "below 1e-16 (the two agree)".into() },
        ),
        (Method::Analytic, true, None) => format!(
            "{} pairs shaded, integrated over the source at subdivision 1 ({chosen}): no error estimate; \
             --source-subdivision 2 or more gives one",
            quadrature.shaded_pairs
        ),
        (Method::Hemisphere, ..) => format!(
            "sampled: {} points (subdivision {}) of {} rays, standard error about {:.1e}; \
             --samples trades time against it",
            quadrature.points,
            subdivision_text(quadrature.subdivision),
            params.point.samples,
            sigma.unwrap_or(0.0),
        ),
        _ => format!(
            "sampled: {} points (subdivision {}) of {} × {} pixels a face; the error is the method's discretisation",
            quadrature.points,
            subdivision_text(quadrature.subdivision),
            params.point.resolution,
            params.point.resolution
        ),
    };
    if args.json {
        let mut out = serde_json::json!({
            "view_factor": f,
            "reciprocal_view_factor": if to_area > 0.0 { f * from_area / to_area } else { 0.0 },
            "method": params.method,
            "accuracy": exactness,
            // The analytic method's change from half the subdivision, the hemisphere's standard error.
            "error_estimate": error.or(sigma),
            "shaded_pairs": quadrature.shaded_pairs,
            "warning": warning,
            "resolution": params.point.resolution,
            "samples": params.point.samples,
            "from": args.from,
            "to": args.to,
            "blockers": args.blockers,
            "from_area_m2": from_area,
            "to_area_m2": to_area,
            "from_triangles": from.len(),
            "to_triangles": to.as_ref().unwrap_or(&from).len(),
            "seconds": seconds,
        });
        // Only the settings of the method used.
        let unused: &[&str] = match params.method {
            Method::Analytic => &["resolution", "samples"],
            Method::Hemisphere => &["resolution", "shaded_pairs"],
            _ => &["samples", "shaded_pairs"],
        };
        if let Some(map) = out.as_object_mut() {
            for key in unused {
                map.remove(*key);
            }
        }
        crate::outln!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        crate::outln!(
            "F = {f:.9}  ({} → {}, {}; A_from = {from_area:.6} m², A_to = {to_area:.6} m², {seconds:.3} s)",
            args.from.display(),
            args.to.display(),
            params.method
        );
        crate::outln!("  {exactness}");
    }
    Ok(())
}

/// "6" or "2 to 24".
fn subdivision_text((low, high): (usize, usize)) -> String {
    if low == high {
        format!("{low}")
    } else {
        format!("{low} to {high}")
    }
}
