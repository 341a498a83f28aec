//! View factors, point form factors and view-factor matrices.

use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::points_and_normals;
use crate::errors;
use crate::mesh::PyMesh;
use lampyr::formfactor::area::{view_factor as engine_view_factor, AreaParams};
use lampyr::formfactor::matrix::{
    view_factor_matrix_dense, view_factor_matrix_sparse as engine_sparse, MatrixOptions, DEFAULT_TOLERANCE,
};
use lampyr::formfactor::{point_view_factors, Method, PointMethodParams};
use lampyr::patch::{patches, subdivide};
use lampyr::{Mesh, Scene};

#[allow(clippy::too_many_arguments)]
fn params(
    py: Python<'_>,
    method: &str,
    resolution: usize,
    samples: usize,
    seed: u64,
    source_subdivision: Option<usize>,
) -> PyResult<AreaParams> {
    let method: Method = method.parse().map_err(|e| errors::to_py(py, e))?;
    if !(1..=2048).contains(&resolution) {
        return Err(errors::parameter(py, format!("resolution must be between 1 and 2048, got {resolution}")));
    }
    if !(1..=1 << 24).contains(&samples) {
        return Err(errors::parameter(py, format!("samples must be between 1 and 16777216, got {samples}")));
    }
    if let Some(k) = source_subdivision {
        if !(1..=64).contains(&k) {
            return Err(errors::parameter(py, format!("source_subdivision must be between 1 and 64, got {k}")));
        }
    }
    Ok(AreaParams { method, point: PointMethodParams { resolution, samples, seed }, source_subdivision })
}

/// View factor F from `from_mesh` to `to_mesh` (front sides; averaged over from_mesh's area),
/// every triangle of both and of `blockers` occluding. Pass the same object twice for a mesh's
/// view factor to itself. Dimensionless.
#[pyfunction]
#[pyo3(signature = (from_mesh, to_mesh, blockers = Vec::new(), method = "analytic", resolution = 256, samples = 16384, seed = 0, source_subdivision = None))]
#[allow(clippy::too_many_arguments)]
fn view_factor(
    py: Python<'_>,
    from_mesh: Bound<'_, PyMesh>,
    to_mesh: Bound<'_, PyMesh>,
    blockers: Vec<PyRef<'_, PyMesh>>,
    method: &str,
    resolution: usize,
    samples: usize,
    seed: u64,
    source_subdivision: Option<usize>,
) -> PyResult<f64> {
    let p = params(py, method, resolution, samples, seed, source_subdivision)?;
    let same = from_mesh.is(&to_mesh);
    let from: Mesh = from_mesh.borrow().inner.clone();
    let to: Mesh = to_mesh.borrow().inner.clone();
    let blockers: Vec<Mesh> = blockers.iter().map(|b| b.inner.clone()).collect();
    errors::detached(py, || {
        let mut meshes = vec![&from];
        if !same {
            meshes.push(&to);
        }
        meshes.extend(blockers.iter());
        let scene = Scene::new(&meshes);
        Ok(engine_view_factor(&scene, scene.mesh_triangles(0), scene.mesh_triangles(if same { 0 } else { 1 }), &p))
    })
}

/// Point form factors F_{dA→mesh} from differential areas at `points` (N, 3) with unit
/// `normals` (N, 3, or one (3,) for all) to `to_mesh` (front sides), with `to_mesh` and `blockers` occluding:
/// an (N,) array. Multiply by the mesh's exitance M (lm/m²) for illuminance in lx.
#[pyfunction]
#[pyo3(signature = (points, normals, to_mesh, blockers = Vec::new(), method = "analytic", resolution = 256, samples = 16384, seed = 0))]
#[allow(clippy::too_many_arguments)]
fn point_form_factors<'py>(
    py: Python<'py>,
    points: &Bound<'py, PyAny>,
    normals: &Bound<'py, PyAny>,
    to_mesh: PyRef<'py, PyMesh>,
    blockers: Vec<PyRef<'py, PyMesh>>,
    method: &str,
    resolution: usize,
    samples: usize,
    seed: u64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let p = params(py, method, resolution, samples, seed, None)?;
    let queries = points_and_normals(py, points, normals)?;
    let to: Mesh = to_mesh.inner.clone();
    let blockers: Vec<Mesh> = blockers.iter().map(|b| b.inner.clone()).collect();
    let values: Vec<f64> = errors::detached(py, || {
        let mut meshes = vec![&to];
        meshes.extend(blockers.iter());
        let scene = Scene::new(&meshes);
        Ok(point_view_factors(&scene, &queries, scene.mesh_triangles(0), &p))
    })?;
    Ok(PyArray1::from_vec(py, values))
}

/// F (n, n) and the patch areas (n,), m².
type MatrixAndAreas<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<f64>>);

/// The patches of `meshes` (each face one patch, or cut to `patch_size` m), with their scene.
fn matrix_patches(
    meshes: &[PyRef<'_, PyMesh>],
    patch_size: Option<f64>,
) -> lampyr::Result<(Mesh, Vec<lampyr::patch::Patch>)> {
    let mut all = Mesh::default();
    for m in meshes {
        all.append(&m.inner);
    }
    let mesh = match patch_size {
        Some(s) => subdivide(&all, s)?,
        None => all,
    };
    let list = patches(&mesh);
    Ok((mesh, list))
}

fn matrix_options(py: Python<'_>, method: Method, tolerance: Option<f64>, threshold: f64) -> PyResult<MatrixOptions> {
    if tolerance.is_some() && method != Method::Analytic {
        return Err(errors::parameter(
            py,
            format!(
                "tolerance sets the analytic method's error; the {method} method's is set by resolution or samples"
            ),
        ));
    }
    let options = MatrixOptions { tolerance: tolerance.unwrap_or(DEFAULT_TOLERANCE), threshold };
    options.check().map_err(|e| errors::to_py(py, e))?;
    Ok(options)
}

/// The view-factor matrix between the patches of `meshes` (each face one patch, or cut to
/// `patch_size` m): returns (F, areas) with F[i, j] from patch i to patch j and areas in m².
/// `tolerance` is the analytic method's relative error per entry (default 1e-9).
#[pyfunction]
#[pyo3(signature = (meshes, patch_size = None, method = "analytic", resolution = 256, samples = 16384, seed = 0, tolerance = None))]
#[allow(clippy::too_many_arguments)]
fn view_factor_matrix<'py>(
    py: Python<'py>,
    meshes: Vec<PyRef<'py, PyMesh>>,
    patch_size: Option<f64>,
    method: &str,
    resolution: usize,
    samples: usize,
    seed: u64,
    tolerance: Option<f64>,
) -> PyResult<MatrixAndAreas<'py>> {
    let p = params(py, method, resolution, samples, seed, None)?;
    let options = matrix_options(py, p.method, tolerance, 0.0)?;
    let (mesh, list) = matrix_patches(&meshes, patch_size).map_err(|e| errors::to_py(py, e))?;
    let m = errors::detached(py, || {
        let scene = Scene::new(&[&mesh]);
        view_factor_matrix_dense(&scene, &list, &p, &options, &lampyr::progress::Silent)
    })?;
    let f = PyArray1::from_vec(py, m.values).reshape([m.n, m.n]).expect("n×n");
    Ok((f, PyArray1::from_vec(py, m.areas)))
}

/// The matrix kept sparse: a dict of numpy arrays `data`, `indices`, `indptr` (scipy's CSR
/// layout), `areas`, `row_sums`, `dropped` (what `threshold` left out of each row),
/// `estimated_error` (NaN for the sampling methods), and `n` and `stats`.
#[pyfunction]
#[pyo3(signature = (meshes, patch_size = None, method = "analytic", resolution = 256, samples = 16384, seed = 0, tolerance = None, threshold = 0.0))]
#[allow(clippy::too_many_arguments)]
fn view_factor_matrix_sparse<'py>(
    py: Python<'py>,
    meshes: Vec<PyRef<'py, PyMesh>>,
    patch_size: Option<f64>,
    method: &str,
    resolution: usize,
    samples: usize,
    seed: u64,
    tolerance: Option<f64>,
    threshold: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let p = params(py, method, resolution, samples, seed, None)?;
    let options = matrix_options(py, p.method, tolerance, threshold)?;
    let (mesh, list) = matrix_patches(&meshes, patch_size).map_err(|e| errors::to_py(py, e))?;
    let m = errors::detached(py, || {
        let scene = Scene::new(&[&mesh]);
        engine_sparse(&scene, &list, &p, &options, &lampyr::progress::Silent)
    })?;
    let d = PyDict::new(py);
    d.set_item("n", m.n)?;
    d.set_item("indptr", PyArray1::from_vec(py, m.indptr.iter().map(|&k| k as i64).collect()))?;
    d.set_item("indices", PyArray1::from_vec(py, m.indices.iter().map(|&j| j as i32).collect()))?;
    d.set_item("data", PyArray1::from_vec(py, m.values))?;
    d.set_item("areas", PyArray1::from_vec(py, m.areas))?;
    d.set_item("row_sums", PyArray1::from_vec(py, m.row_sums))?;
    d.set_item("dropped", PyArray1::from_vec(py, m.dropped))?;
    let errors = m.row_errors.unwrap_or_else(|| vec![f64::NAN; m.n]);
    d.set_item("estimated_error", PyArray1::from_vec(py, errors))?;
    let stats = PyDict::new(py);
    stats.set_item("pairs_facing_away", m.stats.pairs_facing_away)?;
    stats.set_item("pairs_unshaded", m.stats.pairs_unshaded)?;
    stats.set_item("contour_integrals", m.stats.distinct_contours)?;
    stats.set_item("gauss_rules", m.stats.rules)?;
    stats.set_item("pairs_shaded_or_clipped", m.stats.pairs_direct)?;
    d.set_item("stats", stats)?;
    Ok(d)
}

/// Runs the closed-form catalogue with `methods` (all when None): a list of dicts with name,
/// method, value, reference (the closed form), catalogue (its six-digit value), relative_error
/// and seconds.
#[pyfunction]
#[pyo3(signature = (methods = None))]
fn validate<'py>(py: Python<'py>, methods: Option<Vec<String>>) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let methods: Vec<Method> = match methods {
        None => Method::ALL.to_vec(),
        Some(names) => {
            names.iter().map(|n| n.parse::<Method>()).collect::<Result<_, _>>().map_err(|e| errors::to_py(py, e))?
        }
    };
    let results = errors::detached(py, || {
        let mut out = Vec::new();
        for case in lampyr::validation::catalogue() {
            for &method in &methods {
                out.push(lampyr::validation::run_case(&case, &AreaParams { method, ..Default::default() })?);
            }
        }
        Ok(out)
    })?;
    results
        .into_iter()
        .map(|r| {
            let d = PyDict::new(py);
            d.set_item("name", r.name)?;
            d.set_item("method", r.method.name())?;
            d.set_item("value", r.value)?;
            d.set_item("reference", r.reference)?;
            d.set_item("catalogue", r.catalogue)?;
            d.set_item("relative_error", r.relative_error)?;
            d.set_item("seconds", r.seconds)?;
            Ok(d)
        })
        .collect()
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(view_factor, m)?)?;
    m.add_function(wrap_pyfunction!(point_form_factors, m)?)?;
    m.add_function(wrap_pyfunction!(view_factor_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(view_factor_matrix_sparse, m)?)?;
    m.add_function(wrap_pyfunction!(validate, m)?)?;
    Ok(())
}
