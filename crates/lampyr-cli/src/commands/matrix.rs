//! `lampyr view-factor-matrix MESH... -o FILE.csv|FILE.npy|FILE.mtx`.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use lampyr::device::view_factor_matrix_on;
use lampyr::formfactor::matrix::ViewFactorMatrix;
use lampyr::patch::{patches, subdivide, subdivided_patch_count};
use lampyr::{Mesh, Scene};

use super::{read_mesh, MethodArgs};

#[derive(clap::Args)]
pub struct Args {
    /// Meshes of the scene; all of them occlude.
    #[arg(required = true)]
    pub meshes: Vec<PathBuf>,
    /// Largest patch edge, m (by default each face of the input is one patch).
    #[arg(long, allow_negative_numbers = true)]
    pub patch_size: Option<f64>,
    /// Between surfaces (each mesh's named objects) rather than patches.
    #[arg(long)]
    pub per_surface: bool,
    #[command(flatten)]
    pub method: MethodArgs,
    /// Unit of the files' coordinates: mm, cm, m or in.
    #[arg(long, default_value = "m")]
    pub unit: String,
    /// Where the hemicubes or cubic tetrahedra are rendered: cpu, or gpu (a graphics card; the
    /// CPU, with a note, where there is none). The other methods always run on the CPU.
    #[arg(long, default_value = "cpu")]
    pub device: lampyr::device::Device,
    /// Output: .csv (a row a patch: index, surface, area, then F to every patch) or .npy (the
    /// matrix; the areas go to NAME_areas.npy beside it) or .mtx (Matrix Market, sparse: the
    /// entries above --threshold; NAME_rows.csv beside it gives each row's area, sum, sky view
    /// factor and what the threshold left out).
    #[arg(long, short = 'o')]
    pub output: PathBuf,
    /// With .mtx: leave out the entries F_ij at or below this (0 to 1, default 0: every entry that
    /// is not zero).
    #[arg(long, default_value_t = 0.0)]
    pub threshold: f64,
}

pub fn run(args: Args) -> Result<()> {
    let params = args.method.params()?;
    if let Some(w) = params.method.warning() {
        eprintln!("lampyr: warning: {w}");
    }
    let ext = args.output.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    if ext != "csv" && ext != "npy" && ext != "mtx" {
        bail!("{}: the output must end in .csv, .npy or .mtx", args.output.display());
    }
    if !(0.0..1.0).contains(&args.threshold) {
        bail!("--threshold {} must lie in [0, 1): a view factor is at most 1", args.threshold);
    }
    if args.threshold > 0.0 && ext != "mtx" {
        bail!("--threshold leaves entries out of a sparse matrix: write a .mtx file");
    }
    super::check_output_file(&args.output)?;
    // Only the hemicube and the cubic tetrahedron are rendered on a device.
    if matches!(params.method, lampyr::formfactor::Method::Hemicube | lampyr::formfactor::Method::CubicTetrahedron) {
        super::note_software_gpu(args.device);
    }
    // One mesh of all inputs; surface names are "file:object".
    let mut all = Mesh { name: "the scene".into(), ..Mesh::default() };
    let mut surface_names = Vec::new();
    for path in &args.meshes {
        let mesh = read_mesh(path, &args.unit)?;
        let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        surface_names.extend(mesh.objects.iter().map(|o| format!("{stem}:{}", o.name)));
        all.append(&mesh);
    }
    // The memory the matrix will need, stated (and refused past a limit) before any work.
    let estimate = match args.patch_size {
        Some(s) => subdivided_patch_count(&all, s)?,
        None => all.face_count(),
    };
    let bytes = estimate as f64 * estimate as f64 * 8.0 * 2.5;
    eprintln!("lampyr: about {estimate} patches; the matrix needs about {:.1} MiB", bytes / (1 << 20) as f64);
    if bytes > 16.0 * (1u64 << 30) as f64 {
        bail!(
            "{estimate} patches need {:.1} GiB for a dense matrix; use a larger --patch-size or --per-surface",
            bytes / (1u64 << 30) as f64
        );
    }
    let mesh = match args.patch_size {
        Some(s) => subdivide(&all, s)?,
        None => all,
    };
    let patch_list = patches(&mesh);
    let start = Instant::now();
    let scene = Scene::new(&[&mesh]);
    let bars = crate::progress::StageBars::default();
    let found = view_factor_matrix_on(&scene, &patch_list, &params, args.device, &bars);
    bars.finish();
    let (mut matrix, device, why) = found?;
    let seconds = start.elapsed().as_secs_f64();
    if let Some(why) = why {
        eprintln!("lampyr: {why}: the matrix is computed on the CPU");
    } else if device == lampyr::device::Device::Gpu {
        eprintln!("lampyr: the matrix's {} rendered on the GPU", params.method);
    }
    let mut labels: Vec<String> = patch_list.iter().map(|p| surface_names[p.surface as usize].clone()).collect();
    if args.per_surface {
        let group: Vec<u32> = patch_list.iter().map(|p| p.surface).collect();
        matrix = matrix.grouped(&group, surface_names.len());
        labels = surface_names.clone();
    }
    let st = matrix.stats;
    if st.pairs_unshaded + st.pairs_direct > 0 {
        eprintln!(
            "lampyr: {} pairs in full view ({} distinct contour integrals), {} shaded or clipped, {} facing away",
            st.pairs_unshaded, st.distinct_contours, st.pairs_direct, st.pairs_facing_away
        );
    }
    let worst_row = matrix.row_sums().iter().map(|s| (s - 1.0).abs()).fold(0.0, f64::max);
    eprintln!(
        "lampyr: {}×{} matrix in {seconds:.3} s; largest |row sum − 1| = {worst_row:.3e} (0 only for closed enclosures)",
        matrix.n, matrix.n
    );
    match ext.as_str() {
        "csv" => write_csv(&args.output, &matrix, &labels)?,
        "mtx" => {
            let rows = args
                .output
                .with_file_name(format!("{}_rows.csv", args.output.file_stem().unwrap_or_default().to_string_lossy()));
            let (kept, largest_dropped) = write_mtx(&args.output, &rows, &matrix, &labels, args.threshold)?;
            eprintln!(
                "lampyr: {kept} of {} entries above {} kept; the most a row lost is {largest_dropped:.3e} (in {})",
                matrix.n * matrix.n,
                args.threshold,
                rows.display()
            );
        }
        _ => {
            write_npy(&args.output, &matrix.values, &[matrix.n, matrix.n])?;
            let areas = args
                .output
                .with_file_name(format!("{}_areas.npy", args.output.file_stem().unwrap_or_default().to_string_lossy()));
            write_npy(&areas, &matrix.areas, &[matrix.n])?;
        }
    }
    Ok(())
}

/// Writes to `path` through a temporary file in the same folder, renamed at the end
/// ([`lampyr::io::write_atomically_with`]).
fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> std::io::Result<()>,
) -> Result<()> {
    lampyr::io::write_atomically_with(path, write).with_context(|| format!("cannot write {}", path.display()))
}

fn write_csv(path: &Path, m: &ViewFactorMatrix, labels: &[String]) -> Result<()> {
    write_atomic(path, |w| {
        write!(w, "index,surface,area_m2")?;
        for j in 0..m.n {
            write!(w, ",F_{j}")?;
        }
        writeln!(w)?;
        for (i, label) in labels.iter().enumerate() {
            write!(w, "{i},{},{:e}", label.replace(',', ";"), m.areas[i])?;
            for v in m.row(i) {
                write!(w, ",{v:e}")?;
            }
            writeln!(w)?;
        }
        Ok(())
    })
}

/// Matrix Market (coordinate real general, 1-based) of the entries above `threshold`, and beside it
/// a CSV a row: index, surface, area, the row's sum, its sky view factor 1 − Σ_j F_ij (what the
/// patch sees of no surface: the sky of an open scene, 0 in a closed one) and the sum of the entries
/// left out. Returns the entries kept and the largest sum left out of a row.
fn write_mtx(
    path: &Path,
    rows: &Path,
    m: &ViewFactorMatrix,
    labels: &[String],
    threshold: f64,
) -> Result<(usize, f64)> {
    let kept: usize = (0..m.n).map(|i| m.row(i).iter().filter(|&&v| v > threshold && v != 0.0).count()).sum();
    write_atomic(path, |w| {
        writeln!(w, "%%MatrixMarket matrix coordinate real general")?;
        writeln!(w, "% lampyr view-factor matrix: entry (i, j) is F_ij from patch i to patch j (1-based)")?;
        writeln!(w, "% entries at or below {threshold} left out; areas and rows in the _rows.csv beside this file")?;
        writeln!(w, "{} {} {kept}", m.n, m.n)?;
        for i in 0..m.n {
            for (j, &v) in m.row(i).iter().enumerate() {
                if v > threshold && v != 0.0 {
                    writeln!(w, "{} {} {v:e}", i + 1, j + 1)?;
                }
            }
        }
        Ok(())
    })?;
    let mut largest = 0.0f64;
    write_atomic(rows, |w| {
        writeln!(w, "index,surface,area_m2,row_sum,sky_view_factor,dropped")?;
        for (i, label) in labels.iter().enumerate() {
            let row = m.row(i);
            let sum: f64 = row.iter().sum();
            let dropped: f64 = row.iter().filter(|&&v| v <= threshold).sum();
            largest = largest.max(dropped);
            let sky = (1.0 - sum).max(0.0);
            writeln!(w, "{i},{},{:e},{sum:e},{sky:e},{dropped:e}", label.replace(',', ";"), m.areas[i])?;
        }
        Ok(())
    })?;
    Ok((kept, largest))
}

/// NumPy .npy version 1.0, little-endian f64, C order.
fn write_npy(path: &Path, data: &[f64], shape: &[usize]) -> Result<()> {
    let shape_text = match shape {
        [n] => format!("({n},)"),
        _ => format!("({})", shape.iter().map(|s| s.to_string()).collect::<Vec<_>>().join(", ")),
    };
    let mut header = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': {shape_text}, }}");
    // Magic (6) + version (2) + length (2) + header + '\n' padded to a multiple of 64.
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    write_atomic(path, |w| {
        w.write_all(b"\x93NUMPY\x01\x00")?;
        w.write_all(&(header.len() as u16).to_le_bytes())?;
        w.write_all(header.as_bytes())?;
        for v in data {
            w.write_all(&v.to_le_bytes())?;
        }
        Ok(())
    })
}
