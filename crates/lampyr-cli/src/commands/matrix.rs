//! `lampyr view-factor-matrix MESH... -o FILE.csv|FILE.npy|FILE.mtx|FILE.npz`.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use lampyr::device::{view_factor_matrix_on, view_factor_matrix_sparse_on};
use lampyr::formfactor::matrix::{
    sparse_matrix_bytes, MatrixOptions, SparseViewFactors, ViewFactorMatrix, DEFAULT_TOLERANCE,
};
use lampyr::formfactor::Method;
use lampyr::patch::{duplicate_patches, patches, subdivide, touching_pairs};
use lampyr::{Mesh, Scene};

use super::{read_mesh, MethodArgs};
use crate::arrays::{f64_matrix_header, write_npz, Array, Values};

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
    /// With the analytic method: the relative error allowed in each entry F_ij, in (0, 1). Pairs
    /// far apart for their size get a Gauss rule instead of the exact contour integral; 1e-6 and
    /// 1e-4 are much faster on meshes whose patches differ (default 1e-9, as good as exact).
    #[arg(long, allow_negative_numbers = true)]
    pub tolerance: Option<f64>,
    /// Unit of the files' coordinates: mm, cm, m or in.
    #[arg(long, default_value = "m")]
    pub unit: String,
    /// Where the hemicubes or cubic tetrahedra are rendered: cpu, or gpu (a graphics card; the
    /// CPU, with a note, where there is none). The other methods always run on the CPU.
    #[arg(long, default_value = "cpu")]
    pub device: lampyr::device::Device,
    /// Output: .csv (a row a patch: index, surface, area, then F to every patch), .npy (the dense
    /// matrix), .mtx (Matrix Market, sparse) or .npz (scipy's CSR layout, for
    /// `scipy.sparse.load_npz`, with the areas, row sums, sky view factors, what the threshold
    /// left out, the estimated errors and the emissivities as arrays beside it). Beside each,
    /// NAME_rows.csv gives each row's area, sum, sky view factor, what was left out, its estimated
    /// error and its emissivity (and NAME_areas.npy the areas, beside .npy).
    #[arg(long, short = 'o')]
    pub output: PathBuf,
    /// With .mtx and .npz: leave out the entries F_ij at or below this (0 to 1, default 0: every
    /// entry that is not zero), as they are found, so that they take no memory.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub threshold: f64,
    /// A surface that stands for the sky (a dome over an urban scene): each row's sky view factor
    /// is its F to that surface's patches, not 1 − Σ_j F_ij. Repeat for several.
    #[arg(long)]
    pub sky: Vec<String>,
    /// Emissivity of the surfaces for a thermal solver, in (0, 1]: VALUE for all, or
    /// SURFACE=VALUE (repeat); written to the rows file and the .npz.
    #[arg(long)]
    pub emissivity: Vec<String>,
    /// Refuse matrices that need more memory than this, GiB.
    #[arg(long, default_value_t = 16.0)]
    pub memory_limit: f64,
}

pub fn run(args: Args) -> Result<()> {
    let params = args.method.params()?;
    if let Some(w) = params.method.warning() {
        eprintln!("lampyr: warning: {w}");
    }
    let ext = args.output.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    if !["csv", "npy", "mtx", "npz"].contains(&ext.as_str()) {
        bail!("{}: the output must end in .csv, .npy, .mtx or .npz", args.output.display());
    }
    if !(0.0..1.0).contains(&args.threshold) {
        bail!("--threshold {} must lie in [0, 1): a view factor is at most 1", args.threshold);
    }
    if args.threshold > 0.0 && ext != "mtx" && ext != "npz" {
        bail!("--threshold leaves entries out of a sparse matrix: write a .mtx or .npz file");
    }
    if args.tolerance.is_some() && params.method != Method::Analytic {
        bail!(
            "--tolerance sets the analytic method's error; the {} method's error is set by --resolution or --samples",
            params.method
        );
    }
    if args.threshold > 0.0 && !args.sky.is_empty() {
        bail!(
            "--sky with --threshold: a dome cut into patches has most of its entries below the threshold, and the \
             sky view factor would lose them; leave --threshold out"
        );
    }
    let options = MatrixOptions { tolerance: args.tolerance.unwrap_or(DEFAULT_TOLERANCE), threshold: args.threshold };
    options.check().map_err(|e| anyhow::anyhow!("--tolerance {}: {e}", options.tolerance))?;
    // Between surfaces, the threshold applies to the surfaces' entries, not to the patches'.
    let patch_options = if args.per_surface { MatrixOptions { threshold: 0.0, ..options } } else { options };
    super::check_output_file(&args.output)?;
    // Only the hemicube and the cubic tetrahedron are rendered on a device.
    if matches!(params.method, Method::Hemicube | Method::CubicTetrahedron) {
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
    let emissivity = emissivities(&args.emissivity, &surface_names)?;
    let sky = sky_surfaces(&args.sky, &surface_names)?;
    let mesh = match args.patch_size {
        Some(s) => subdivide(&all, s)?,
        None => all,
    };
    let patch_list = patches(&mesh);
    let n = patch_list.len();
    let name_of = |p: usize| format!("patch {p} ({})", surface_names[patch_list[p].surface as usize]);
    // Faces that cannot take part, or are there twice.
    let flat: Vec<usize> = (0..n).filter(|&p| patch_list[p].area <= 0.0).collect();
    if !flat.is_empty() {
        let some: Vec<String> = flat.iter().take(5).map(|&p| name_of(p)).collect();
        eprintln!(
            "lampyr: warning: {} patches have no area ({}{}): their rows are 0 and nothing reaches them",
            flat.len(),
            some.join(", "),
            if flat.len() > 5 { ", ..." } else { "" }
        );
    }
    let twice = duplicate_patches(&patch_list);
    if !twice.is_empty() {
        let some: Vec<String> = twice
            .iter()
            .take(3)
            .map(|&(a, b)| format!("{} and {}", name_of(a as usize), name_of(b as usize)))
            .collect();
        eprintln!(
            "lampyr: warning: {} pairs of patches lie on each other facing the same way ({}{}): a surface given twice; \
             each sees the rest of the scene, so an enclosure's total counts that surface twice",
            twice.len(),
            some.join("; "),
            if twice.len() > 3 { "; ..." } else { "" }
        );
    }
    if params.method != Method::Analytic {
        let touching = touching_pairs(&patch_list);
        if !touching.is_empty() {
            eprintln!(
                "lampyr: warning: {} pairs of patches meet at an edge or a corner at an angle; the {} method samples \
                 each from a point grid, which is worst right there (entries between such neighbours can be off by \
                 most of their value); --method analytic integrates them exactly",
                touching.len(),
                params.method
            );
        }
    }
    // The memory the matrix will need, stated (and refused past a limit) before any work. A dense
    // output is computed dense where it fits (in parallel, and the file is that size anyway),
    // else row by row from the sparse matrix; the sampling methods are always dense first.
    let gib = (1u64 << 30) as f64;
    let dense_bytes = n as f64 * n as f64 * 8.0 * 1.5;
    let dense_wanted = ext == "csv" || ext == "npy";
    let sparse = sparse_matrix_bytes(&patch_list);
    let dense_first =
        params.method != Method::Analytic || (dense_wanted && dense_bytes <= args.memory_limit * gib / 2.0);
    let bytes = if dense_first { dense_bytes + sparse } else { sparse };
    eprintln!("lampyr: {n} patches; the matrix needs about {:.1} MiB", bytes / (1 << 20) as f64);
    if bytes > args.memory_limit * gib {
        bail!(
            "{n} patches need about {:.1} GiB, above --memory-limit {}: raise it, or use a larger --patch-size (fewer patches)",
            bytes / gib,
            args.memory_limit
        );
    }
    let start = Instant::now();
    let scene = Scene::new(&[&mesh]);
    let bars = crate::progress::StageBars::default();
    let found = if dense_first {
        view_factor_matrix_on(&scene, &patch_list, &params, &patch_options, args.device, &bars)
            .map(|(m, d, w)| (Found::Dense(m), d, w))
    } else {
        view_factor_matrix_sparse_on(&scene, &patch_list, &params, &patch_options, args.device, &bars)
            .map(|(m, d, w)| (Found::Sparse(m), d, w))
    };
    bars.finish();
    let (mut matrix, device, why) = found?;
    let seconds = start.elapsed().as_secs_f64();
    if let Some(why) = why {
        eprintln!("lampyr: {why}: the matrix is computed on the CPU");
    } else if device == lampyr::device::Device::Gpu {
        eprintln!("lampyr: the matrix's {} rendered on the GPU", params.method);
    }
    let mut labels: Vec<String> = patch_list.iter().map(|p| surface_names[p.surface as usize].clone()).collect();
    let mut surface_of: Vec<u32> = patch_list.iter().map(|p| p.surface).collect();
    if args.per_surface {
        matrix = matrix.per_surface(&surface_of, surface_names.len());
        labels = surface_names.clone();
        surface_of = (0..surface_names.len() as u32).collect();
    }
    // The sparse files hold a sparse matrix; the dense ones either.
    if !dense_wanted {
        if let Found::Dense(d) = &matrix {
            matrix = Found::Sparse(SparseViewFactors::from_dense(d, options));
        }
    }
    let st = matrix.stats();
    if st.pairs_unshaded + st.pairs_direct > 0 {
        eprintln!(
            "lampyr: {} pairs in full view ({} contour integrals, {} Gauss rules), {} shaded or clipped, {} facing away",
            st.pairs_unshaded, st.distinct_contours, st.rules, st.pairs_direct, st.pairs_facing_away
        );
    }
    let rows = Rows::new(&matrix, &labels, &surface_of, &sky, emissivity.as_deref());
    let worst_row = rows.row_sums.iter().map(|s| (s - 1.0).abs()).fold(0.0, f64::max);
    let estimate = match &rows.errors {
        Some(e) => format!("; the largest estimated error of a row {:.1e}", e.iter().copied().fold(0.0, f64::max)),
        None => String::new(),
    };
    let n = rows.areas.len();
    eprintln!(
        "lampyr: {n}×{n} matrix in {seconds:.3} s; largest |row sum − 1| = {worst_row:.3e} (0 only for closed enclosures){estimate}"
    );
    let beside = |suffix: &str| {
        args.output
            .with_file_name(format!("{}_{suffix}", args.output.file_stem().unwrap_or_default().to_string_lossy()))
    };
    match (ext.as_str(), &matrix) {
        ("csv", _) => {
            write_csv(&args.output, &matrix, &labels)?;
            rows.write_csv(&beside("rows.csv"))?;
        }
        ("npy", _) => {
            write_atomic(&args.output, |w| {
                w.write_all(&f64_matrix_header(n, n))?;
                let mut bytes = vec![0u8; n * 8];
                matrix.for_each_dense_row(|row| {
                    for (out, v) in bytes.chunks_exact_mut(8).zip(row) {
                        out.copy_from_slice(&v.to_le_bytes());
                    }
                    w.write_all(&bytes)
                })
            })?;
            let areas = beside("areas.npy");
            write_atomic(&areas, |w| {
                Array { name: "areas", shape: vec![n], values: Values::F64(rows.areas) }.write(w)
            })?;
            rows.write_csv(&beside("rows.csv"))?;
        }
        (_, Found::Sparse(m)) => {
            if ext == "mtx" {
                write_mtx(&args.output, m)?;
            } else {
                rows.write_npz(&args.output, m)?;
            }
            rows.write_csv(&beside("rows.csv"))?;
            let largest = m.dropped.iter().copied().fold(0.0, f64::max);
            eprintln!(
                "lampyr: {} of {} entries kept{}; the most a row lost is {largest:.3e}",
                m.nnz(),
                n * n,
                if options.threshold > 0.0 { format!(" above {}", options.threshold) } else { String::new() },
            );
        }
        (_, Found::Dense(_)) => unreachable!("made sparse above"),
    }
    Ok(())
}

/// The matrix as computed: dense (a dense file, where it fits) or sparse.
enum Found {
    Dense(ViewFactorMatrix),
    Sparse(SparseViewFactors),
}

impl Found {
    fn stats(&self) -> lampyr::formfactor::matrix::MatrixStats {
        match self {
            Found::Dense(m) => m.stats,
            Found::Sparse(m) => m.stats,
        }
    }

    fn row_errors(&self) -> Option<&Vec<f64>> {
        match self {
            Found::Dense(m) => m.row_errors.as_ref(),
            Found::Sparse(m) => m.row_errors.as_ref(),
        }
    }

    fn areas(&self) -> &[f64] {
        match self {
            Found::Dense(m) => &m.areas,
            Found::Sparse(m) => &m.areas,
        }
    }

    /// The matrix between surfaces (dense: they are few), its rows' errors area-weighted.
    fn per_surface(&self, surface_of: &[u32], surfaces: usize) -> Found {
        let mut grouped = match self {
            Found::Dense(m) => m.grouped(surface_of, surfaces),
            Found::Sparse(m) => m.grouped(surface_of, surfaces),
        };
        grouped.row_errors = self.row_errors().map(|e| {
            let mut sum = vec![0.0; surfaces];
            for (p, &s) in surface_of.iter().enumerate() {
                sum[s as usize] += e[p] * self.areas()[p];
            }
            sum.iter().zip(&grouped.areas).map(|(e, a)| if *a > 0.0 { e / a } else { 0.0 }).collect()
        });
        Found::Dense(grouped)
    }

    /// Calls `f` with each row, dense.
    fn for_each_dense_row(&self, mut f: impl FnMut(&[f64]) -> std::io::Result<()>) -> std::io::Result<()> {
        match self {
            Found::Dense(m) => (0..m.n).try_for_each(|i| f(m.row(i))),
            Found::Sparse(m) => {
                let mut row = vec![0.0; m.n];
                for i in 0..m.n {
                    row.fill(0.0);
                    let (cols, vals) = m.row(i);
                    for (&j, &v) in cols.iter().zip(vals) {
                        row[j as usize] = v;
                    }
                    f(&row)?;
                }
                Ok(())
            }
        }
    }

    /// Σ of row i's entries for which `keep(column)` holds.
    fn row_sum_where(&self, i: usize, keep: impl Fn(usize) -> bool) -> f64 {
        match self {
            Found::Dense(m) => m.row(i).iter().enumerate().filter(|(j, _)| keep(*j)).map(|(_, v)| v).sum(),
            Found::Sparse(m) => {
                let (cols, vals) = m.row(i);
                cols.iter().zip(vals).filter(|(&j, _)| keep(j as usize)).map(|(_, v)| v).sum()
            }
        }
    }
}

/// The emissivity of each surface from `--emissivity` (VALUE or SURFACE=VALUE), or `None` when
/// none is given.
fn emissivities(given: &[String], surfaces: &[String]) -> Result<Option<Vec<f64>>> {
    if given.is_empty() {
        return Ok(None);
    }
    let parse = |text: &str| -> Result<f64> {
        let v: f64 = text.trim().parse().with_context(|| format!("--emissivity {text}: not a number"))?;
        anyhow::ensure!(v > 0.0 && v <= 1.0, "--emissivity {text} must lie in (0, 1]");
        Ok(v)
    };
    let mut all = None;
    let mut named = Vec::new();
    for g in given {
        match g.rsplit_once('=') {
            Some((name, value)) => named.push((name.to_string(), parse(value)?)),
            None => all = Some(parse(g)?),
        }
    }
    let mut out = vec![all.unwrap_or(f64::NAN); surfaces.len()];
    for (name, value) in named {
        let matches: Vec<usize> = (0..surfaces.len()).filter(|&s| surface_matches(&surfaces[s], &name)).collect();
        if matches.is_empty() {
            bail!("--emissivity {name}=...: no surface is named {name} (the surfaces: {})", surfaces.join(", "));
        }
        for s in matches {
            out[s] = value;
        }
    }
    if let Some(s) = out.iter().position(|e| e.is_nan()) {
        bail!("--emissivity: no value for surface {} (give VALUE for all, or {}=VALUE)", surfaces[s], surfaces[s]);
    }
    Ok(Some(out))
}

/// Whether surface "file:object" is the one named `name` (its full name or its object's).
fn surface_matches(surface: &str, name: &str) -> bool {
    surface == name || surface.split_once(':').is_some_and(|(_, object)| object == name)
}

/// Which surfaces `--sky` names.
fn sky_surfaces(names: &[String], surfaces: &[String]) -> Result<Vec<bool>> {
    let mut sky = vec![false; surfaces.len()];
    for name in names {
        let mut found = false;
        for (s, flag) in sky.iter_mut().enumerate() {
            if surface_matches(&surfaces[s], name) {
                *flag = true;
                found = true;
            }
        }
        if !found {
            bail!("--sky {name}: no surface is named {name} (the surfaces: {})", surfaces.join(", "));
        }
    }
    Ok(sky)
}

/// What the files say of each row besides its entries.
struct Rows<'a> {
    labels: &'a [String],
    surface_of: &'a [u32],
    areas: &'a [f64],
    row_sums: Vec<f64>,
    dropped: Vec<f64>,
    errors: Option<Vec<f64>>,
    sky_view: Vec<f64>,
    emissivity: Option<Vec<f64>>,
}

impl<'a> Rows<'a> {
    fn new(
        m: &'a Found,
        labels: &'a [String],
        surface_of: &'a [u32],
        sky: &[bool],
        emissivity: Option<&[f64]>,
    ) -> Rows<'a> {
        let (row_sums, dropped) = match m {
            Found::Dense(d) => (d.row_sums(), vec![0.0; d.n]),
            Found::Sparse(s) => (s.row_sums.clone(), s.dropped.clone()),
        };
        let dome = sky.iter().any(|&s| s);
        let sky_view =
            (0..row_sums.len())
                .map(|i| {
                    if dome {
                        m.row_sum_where(i, |j| sky[surface_of[j] as usize])
                    } else {
                        (1.0 - row_sums[i]).max(0.0)
                    }
                })
                .collect();
        let emissivity = emissivity.map(|e| surface_of.iter().map(|&s| e[s as usize]).collect());
        Rows {
            labels,
            surface_of,
            areas: m.areas(),
            row_sums,
            dropped,
            errors: m.row_errors().cloned(),
            sky_view,
            emissivity,
        }
    }

    /// A CSV a row: index, surface, area, the row's sum, its sky view factor (what the patch sees of
    /// no surface, the sky of an open scene, or of the --sky surfaces), the sum left out by the
    /// threshold, the estimated error of the row's sum (empty for the sampling methods), and the
    /// emissivity where given.
    fn write_csv(&self, path: &Path) -> Result<()> {
        write_atomic(path, |w| {
            write!(w, "index,surface,area_m2,row_sum,sky_view_factor,dropped,estimated_error")?;
            writeln!(w, "{}", if self.emissivity.is_some() { ",emissivity" } else { "" })?;
            for (i, label) in self.labels.iter().enumerate() {
                let error = self.errors.as_ref().map_or(String::new(), |e| format!("{:e}", e[i]));
                write!(
                    w,
                    "{i},{},{:e},{:e},{:e},{:e},{error}",
                    label.replace(',', ";"),
                    self.areas[i],
                    self.row_sums[i],
                    self.sky_view[i],
                    self.dropped[i]
                )?;
                match &self.emissivity {
                    Some(e) => writeln!(w, ",{}", e[i])?,
                    None => writeln!(w)?,
                }
            }
            Ok(())
        })
    }

    /// scipy's CSR arrays (`data`, `indices`, `indptr`, `format`, `shape`) and the rows' arrays.
    fn write_npz(&self, path: &Path, m: &SparseViewFactors) -> Result<()> {
        let indices: Vec<i32> = m.indices.iter().map(|&j| j as i32).collect();
        let indptr: Vec<i64> = m.indptr.iter().map(|&k| k as i64).collect();
        let shape = [m.n as i64, m.n as i64];
        let surface: Vec<i32> = self.surface_of.iter().map(|&s| s as i32).collect();
        let nan = vec![f64::NAN; m.n];
        let errors = self.errors.as_deref().unwrap_or(&nan);
        fn array<'v>(name: &'v str, values: Values<'v>, len: usize) -> Array<'v> {
            Array { name, shape: vec![len], values }
        }
        let mut arrays = vec![
            array("data", Values::F64(&m.values), m.nnz()),
            array("indices", Values::I32(&indices), m.nnz()),
            array("indptr", Values::I64(&indptr), m.n + 1),
            Array { name: "format", shape: vec![], values: Values::Bytes("csr") },
            array("shape", Values::I64(&shape), 2),
            array("areas", Values::F64(&m.areas), m.n),
            array("row_sums", Values::F64(&m.row_sums), m.n),
            array("sky_view_factor", Values::F64(&self.sky_view), m.n),
            array("dropped", Values::F64(&m.dropped), m.n),
            array("estimated_error", Values::F64(errors), m.n),
            array("surface", Values::I32(&surface), m.n),
            array("labels", Values::Text(self.labels), m.n),
        ];
        if let Some(e) = &self.emissivity {
            arrays.push(array("emissivity", Values::F64(e), m.n));
        }
        write_atomic(path, |w| write_npz(w, &arrays))
    }
}

/// Writes to `path` through a temporary file in the same folder, renamed at the end
/// ([`lampyr::io::write_atomically_with`]).
fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> std::io::Result<()>,
) -> Result<()> {
    lampyr::io::write_atomically_with(path, write).with_context(|| format!("cannot write {}", path.display()))
}

fn write_csv(path: &Path, m: &Found, labels: &[String]) -> Result<()> {
    let areas = m.areas();
    write_atomic(path, |w| {
        write!(w, "index,surface,area_m2")?;
        for j in 0..areas.len() {
            write!(w, ",F_{j}")?;
        }
        writeln!(w)?;
        let mut i = 0;
        m.for_each_dense_row(|row| {
            write!(w, "{i},{},{:e}", labels[i].replace(',', ";"), areas[i])?;
            for v in row {
                write!(w, ",{v:e}")?;
            }
            i += 1;
            writeln!(w)
        })
    })
}

/// Matrix Market (coordinate real general, 1-based) of the entries kept.
fn write_mtx(path: &Path, m: &SparseViewFactors) -> Result<()> {
    write_atomic(path, |w| {
        writeln!(w, "%%MatrixMarket matrix coordinate real general")?;
        writeln!(w, "% lampyr view-factor matrix: entry (i, j) is F_ij from patch i to patch j (1-based)")?;
        writeln!(
            w,
            "% entries at or below {} left out; areas and rows in the _rows.csv beside this file",
            m.options.threshold
        )?;
        writeln!(w, "{} {} {}", m.n, m.n, m.nnz())?;
        for i in 0..m.n {
            let (cols, vals) = m.row(i);
            for (&j, &v) in cols.iter().zip(vals) {
                writeln!(w, "{} {} {v:e}", i + 1, j + 1)?;
            }
        }
        Ok(())
    })
}
