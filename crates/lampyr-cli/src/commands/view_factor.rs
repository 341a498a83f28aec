//! `lampyr view-factor FROM TO`.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Result;
use lampyr::formfactor::area::view_factor;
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
    let spinner = crate::progress::spinner(format!("view factor by {}", params.method));
    let start = Instant::now();
    let scene = Scene::new(&meshes);
    let to_index = if same { 0 } else { 1 };
    let f = view_factor(&scene, scene.mesh_triangles(0), scene.mesh_triangles(to_index), &params);
    let seconds = start.elapsed().as_secs_f64();
    spinner.finish_and_clear();
    let from_area = from.area();
    let to_area = to.as_ref().unwrap_or(&from).area();
    if args.json {
        let out = serde_json::json!({
            "view_factor": f,
            "reciprocal_view_factor": if to_area > 0.0 { f * from_area / to_area } else { 0.0 },
            "method": params.method,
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
    }
    Ok(())
}
