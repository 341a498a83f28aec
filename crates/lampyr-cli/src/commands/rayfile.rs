//! `lampyr rayfile`: rays that leave a lamp mesh, as an IES TM-25 ray file.

use std::path::PathBuf;

use anyhow::{bail, Result};
use lampyr::lighting::rays::{escaping_rays, EscapingRays, RaysOfLamp, MAX_RAYS};
use lampyr::photometry::tm25::FIXED_HEADER_BYTES;

use super::emitter::LampArgs;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub lamp: LampArgs,
    /// The ray file to write (.TM25RAY).
    #[arg(long, short = 'o')]
    pub output: PathBuf,
    /// Rays in the file: each carries the same luminous flux, and their sum estimates the flux that
    /// leaves the lamp with a standard error of about Φ √(p(1 − p)/N), p the share that escapes.
    #[arg(long, default_value_t = 1_000_000)]
    pub rays: usize,
    /// Seed of the sampling (the rays and the interreflection within the lamp): the same seed gives
    /// the same file (but for its creation time).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// The light source's name in the file (default: the mesh's).
    #[arg(long)]
    pub name: Option<String>,
}

pub fn run(args: Args) -> Result<()> {
    let extension = args.output.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    if extension.as_deref() != Some("tm25ray") {
        bail!("{}: the output must end in .TM25RAY", args.output.display());
    }
    if args.rays == 0 || args.rays > MAX_RAYS {
        bail!("--rays must be between 1 and {MAX_RAYS}, got {}", args.rays);
    }
    super::check_output_file(&args.output)?;
    let file_bytes = FIXED_HEADER_BYTES as u64 + 28 * args.rays as u64;
    let memory = EscapingRays::memory_bytes(args.rays);
    eprintln!(
        "lampyr: {} rays: about {:.0} MB of memory, a {:.1} MB file",
        args.rays,
        memory as f64 / 1e6,
        file_bytes as f64 / 1e6
    );
    // The seed drives the interreflection's rays and the file's, as Python's `lamp_rays` does.
    let (mesh, scene) = args.lamp.scene_with_seed(&[], args.seed)?;
    let bar = crate::progress::bar("rays", args.rays as u64);
    let progress = crate::progress::BarProgress(&bar);
    let rays = escaping_rays(&scene, args.rays, args.seed, &progress)?;
    bar.finish_and_clear();
    let about = RaysOfLamp {
        name: args.name.clone().unwrap_or_else(|| mesh.name.clone()),
        emitted_flux: args.lamp.flux,
        reflectance: args.lamp.reflectance.to_string(),
        transmittance: args.lamp.transmittance.to_string(),
        seed: args.seed,
        data_reference: args.lamp.emitter.display().to_string(),
    };
    let set = rays.ray_set(&about)?;
    set.write(&args.output)?;
    crate::outln!(
        "{}: {} rays, {:.3} lm ± {:.3} lm (standard error) of {:.3} lm emitted: {:.2} % escape ({} rays traced)",
        args.output.display(),
        set.len(),
        rays.total_flux(),
        rays.standard_error(),
        args.lamp.flux,
        100.0 * rays.total_flux() / args.lamp.flux,
        rays.attempts
    );
    Ok(())
}
