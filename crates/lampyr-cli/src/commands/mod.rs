//! One module a subcommand; each parses its arguments into the engine's types and prints.

pub mod emitter;
pub mod lamp;
pub mod matrix;
pub mod mesh_info;
pub mod rayfile;
pub mod report;
pub mod room;
pub mod run;
pub mod sweep;
pub mod ugr;
pub mod validate;
pub mod view_factor;

use std::path::Path;

use anyhow::{bail, Context, Result};
use lampyr::formfactor::area::AreaParams;
use lampyr::formfactor::{Method, PointMethodParams};
use lampyr::io::{load_mesh, LoadOptions};
use lampyr::{Mesh, Unit};

/// Largest hemicube / cubic-tetrahedron resolution: 2048² pixels a face, about 150 MB of buffers a thread.
pub const MAX_RESOLUTION: usize = 2048;
/// Most hemisphere rays per point.
pub const MAX_SAMPLES: usize = 1 << 24;

/// Options shared by the form-factor commands.
#[derive(clap::Args, Clone, Debug)]
pub struct MethodArgs {
    /// Form-factor method: analytic, hemicube, cubic-tetrahedron, hemisphere or pixel-count.
    #[arg(long, short = 'm', default_value = "analytic")]
    pub method: String,
    /// Hemicube / cubic-tetrahedron resolution (pixels along a face edge).
    #[arg(long, default_value_t = PointMethodParams::default().resolution)]
    pub resolution: usize,
    /// Rays per point for the hemisphere method.
    #[arg(long, default_value_t = PointMethodParams::default().samples)]
    pub samples: usize,
    /// Seed of the hemisphere method.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Subdivision k of each source triangle for quadrature (k² parts, 7 points each);
    /// chosen from size and distance when not given.
    #[arg(long)]
    pub source_subdivision: Option<usize>,
}

impl MethodArgs {
    pub fn params(&self) -> Result<AreaParams> {
        let method: Method = self.method.parse()?;
        anyhow::ensure!(
            (1..=MAX_RESOLUTION).contains(&self.resolution),
            "--resolution must be between 1 and {MAX_RESOLUTION}, got {}",
            self.resolution
        );
        anyhow::ensure!(
            (1..=MAX_SAMPLES).contains(&self.samples),
            "--samples must be between 1 and {MAX_SAMPLES}, got {}",
            self.samples
        );
        if let Some(k) = self.source_subdivision {
            anyhow::ensure!((1..=64).contains(&k), "--source-subdivision must be between 1 and 64, got {k}");
        }
        Ok(AreaParams {
            method,
            point: PointMethodParams { resolution: self.resolution, samples: self.samples, seed: self.seed },
            source_subdivision: self.source_subdivision,
        })
    }
}

/// Reads a mesh file in `unit`.
pub fn read_mesh(path: &Path, unit: &str) -> Result<Mesh> {
    let unit: Unit = unit.parse()?;
    let mesh = load_mesh(path, LoadOptions { unit })?;
    for w in &mesh.warnings {
        eprintln!("lampyr: warning: {}: {w}", path.display());
    }
    anyhow::ensure!(!mesh.is_empty(), "{}: the mesh has no triangles", path.display());
    Ok(mesh)
}

/// `--tolerance`, checked against the engine's rule ([`lampyr::lighting::check_tolerance`]).
pub fn check_tolerance_flag(tolerance: f64) -> Result<f64> {
    lampyr::lighting::check_tolerance(tolerance).map_err(|_| {
        anyhow::anyhow!("--tolerance must be a relative error in (0, 0.5] (1e-3 is 0.1 %), got {tolerance}")
    })
}

/// Makes sure files can be written into `folder` before any work is done: creates it when missing
/// (to be removed again if the command is interrupted before it writes there), then writes a probe
/// file in it and removes the probe.
pub fn check_output_folder(folder: &Path) -> Result<()> {
    let missing: Vec<&Path> =
        folder.ancestors().filter(|a| !a.as_os_str().is_empty()).take_while(|a| !a.exists()).collect();
    std::fs::create_dir_all(folder).with_context(|| format!("cannot write into {}", folder.display()))?;
    for created in missing.iter().rev() {
        crate::interrupt::created_folder(created);
    }
    probe(folder)
}

/// Makes sure `file` can be written before any work is done: its folder must exist and take a probe
/// file.
pub fn check_output_file(file: &Path) -> Result<()> {
    let folder = match file.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if !folder.exists() {
        bail!("cannot write {}: the folder {} does not exist", file.display(), folder.display());
    }
    if !folder.is_dir() {
        bail!("cannot write {}: {} is not a folder", file.display(), folder.display());
    }
    probe(folder).with_context(|| format!("cannot write {}", file.display()))
}

/// Creates and removes a probe file (under a temporary name, which a later run clears if this one
/// is killed in between) in `folder`.
fn probe(folder: &Path) -> Result<()> {
    let probe = lampyr::io::atomic::temporary_path(&folder.join("write-check"))?;
    std::fs::write(&probe, b"").with_context(|| format!("cannot write into {}", folder.display()))?;
    std::fs::remove_file(&probe).with_context(|| format!("cannot remove {}", probe.display()))?;
    Ok(())
}

/// Says, before the work, when `device` is the GPU and the graphics adapter renders in software on
/// the CPU (Mesa's llvmpipe): hemicubes there take longer than on the CPU path.
pub fn note_software_gpu(device: lampyr::device::Device) {
    #[cfg(feature = "gpu")]
    if device == lampyr::device::Device::Gpu {
        if let Ok(gpu) = lampyr::gpu::Gpu::shared() {
            if gpu.is_software() {
                eprintln!(
                    "lampyr: note: the graphics adapter, {}, renders in software on the CPU, \
                     which is usually slower than --device cpu",
                    gpu.description()
                );
            }
        }
    }
    #[cfg(not(feature = "gpu"))]
    let _ = device;
}
