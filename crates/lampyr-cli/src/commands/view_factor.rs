//! `lampyr view-factor FROM TO`.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Result;
use lampyr::formfactor::area::view_factor_with;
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
    if params.method == lampyr::formfactor::Method::Analytic && pairs > 1e7 {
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
    let bar = crate::progress::bar(format!("view factor by {}", params.method), from_range.len() as u64);
    let progress = crate::progress::BarProgress(&bar);
    let (coarse, quadrature) = view_factor_with(&scene, from_range.clone(), to_range.clone(), &params, 1, &progress)?;
    bar.finish_and_clear();
    // Where the analytic method integrated shaded pairs over the source, the same again at twice
    // the subdivision: the finer value, and the change as its error estimate.
    let (f, error) = if quadrature.shaded_pairs > 0 {
        let bar = crate::progress::bar("error estimate (2× subdivision)", from_range.len() as u64);
        let progress = crate::progress::BarProgress(&bar);
        let (fine, _) = view_factor_with(&scene, from_range, to_range, &params, 2, &progress)?;
        bar.finish_and_clear();
        (fine, Some((fine - coarse).abs()))
    } else {
        (coarse, None)
    };
    let seconds = start.elapsed().as_secs_f64();
    let from_area = from.area();
    let to_area = to.as_ref().unwrap_or(&from).area();
    let exactness = match (params.method, error) {
        (Method::Analytic, None) => "exact: no pair is shaded, each is a contour integral".to_string(),
        (Method::Analytic, Some(e)) => format!(
            "{} pairs shaded, integrated over the source at subdivision {}, twice the {} {}: error ±{e:.1e} \
             (the change from that)",
            quadrature.shaded_pairs,
            subdivision_text((2 * quadrature.subdivision.0, 2 * quadrature.subdivision.1)),
            if params.source_subdivision.is_some() { "given" } else { "automatic" },
            subdivision_text(quadrature.subdivision),
        ),
        (Method::Hemisphere, _) => {
            // Binomial: F(1 − F) over the rays in all; stratification only lowers it.
            let rays = quadrature.points as f64 * params.point.samples as f64;
            format!(
                "sampled: {} points (subdivision {}) of {} rays, standard error at most about {:.1e}; \
                 --samples trades time against it",
                quadrature.points,
                subdivision_text(quadrature.subdivision),
                params.point.samples,
                (f * (1.0 - f)).max(0.0).sqrt() / rays.max(1.0).sqrt()
            )
        }
        _ => format!(
            "sampled: {} points (subdivision {}) of {} × {} pixels a face; the error is the method's discretisation",
            quadrature.points,
            subdivision_text(quadrature.subdivision),
            params.point.resolution,
            params.point.resolution
        ),
    };
    if args.json {
        let out = serde_json::json!({
            "view_factor": f,
            "reciprocal_view_factor": if to_area > 0.0 { f * from_area / to_area } else { 0.0 },
            "method": params.method,
            "accuracy": exactness,
            "error_estimate": error,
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
