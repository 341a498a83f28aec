//! `lampyr.illuminance`: lx at arrays of points.

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use pyo3::IntoPyObjectExt;

use super::{
    check_resolution, check_tolerance, emitter as emitter_of, first_stage, method as method_of, PyPointSource,
    INTERREFLECTION, MAX_SAMPLES,
};
use crate::arrays::points_and_normals;
use crate::errors;
use crate::mesh::PyMesh;
use crate::progress;
use lampyr::geometry::DVec3;
use lampyr::lighting::{quantity_illuminance, IlluminanceParams, LightScene, PointSource, Quantity};
use lampyr::progress::Progress;
use lampyr::Mesh;

/// Illuminance E(x) = Σ_t M_t F_{x→t} + Σ_s I_s(ω) cos θ / d² (lx) at each point (N, 3) on the
/// side its normal (N, 3, or one (3,) for all) faces: from `emitter` (a Mesh, whose tube or globe
/// object emits where it has one, else every triangle, or `emit_objects`) of `flux_lm`, `exitance`
/// or `luminance`, shadowed by itself and by `blockers`; and from `point_sources`. `method`:
/// "auto" (the analytic method for a flat emitter alone, else the focused view), "focused" (one
/// view aimed at the lamp, exact where triangles are in full view), "analytic" (exact beam
/// clipping, slow where the lamp shades itself), "hemicube", "cubic-tetrahedron" or "hemisphere". A tube that
/// reflects or transmits first has its interreflection solved (`rays_per_patch`). `tolerance`: the
/// relative error the focused view aims at for each point, in (0, 0.5]. `quantity`: "planar" (on
/// the normal), "vertical" (on a vertical plane facing `facing`), "cylindrical" or
/// "semi-cylindrical" (facing `facing`), as EN 12464-1 and EN 13201 define them (z is up). With
/// `with_error=True` the result is a pair (lx, estimated error in lx; the error is None for the
/// sampling methods).
#[pyfunction]
#[pyo3(signature = (
    points, normals, emitter = None, *, flux_lm = None, exitance = None, luminance = None,
    emit_objects = None, reflectance = None,
    transmittance = None, blockers = Vec::new(),
    point_sources = Vec::new(), method = "auto", resolution = 384, samples = 16384, seed = 0,
    rays_per_patch = 4096, tolerance = 1e-3, quantity = "planar", facing = None, with_error = false,
    progress = None
))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn illuminance<'py>(
    py: Python<'py>,
    points: &Bound<'py, PyAny>,
    normals: &Bound<'py, PyAny>,
    emitter: Option<PyRef<'py, PyMesh>>,
    flux_lm: Option<f64>,
    exitance: Option<Bound<'py, PyAny>>,
    luminance: Option<f64>,
    emit_objects: Option<Vec<String>>,
    reflectance: Option<Bound<'py, PyAny>>,
    transmittance: Option<Bound<'py, PyAny>>,
    blockers: Vec<PyRef<'py, PyMesh>>,
    point_sources: Vec<PyRef<'py, PyPointSource>>,
    method: &str,
    resolution: usize,
    samples: usize,
    seed: u64,
    rays_per_patch: usize,
    tolerance: f64,
    quantity: &str,
    facing: Option<[f64; 3]>,
    with_error: bool,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let queries = points_and_normals(py, points, normals)?;
    let quantity = Quantity::new(quantity, facing.map(DVec3::from_array)).map_err(|m| errors::parameter(py, m))?;
    let method = method_of(py, method)?;
    check_resolution(py, resolution)?;
    check_tolerance(py, tolerance)?;
    if !(1..=MAX_SAMPLES).contains(&samples) {
        return Err(errors::parameter(py, format!("samples must be between 1 and {MAX_SAMPLES}, got {samples}")));
    }
    let lamp = match &emitter {
        Some(mesh) => Some(emitter_of(
            py,
            mesh,
            flux_lm,
            exitance.as_ref(),
            luminance,
            emit_objects,
            reflectance.as_ref(),
            transmittance.as_ref(),
            rays_per_patch,
            seed,
            None,
        )?),
        None => {
            if flux_lm.is_some() || exitance.is_some() || luminance.is_some() || emit_objects.is_some() {
                return Err(errors::parameter(
                    py,
                    "flux_lm, exitance, luminance and emit_objects need an emitter mesh",
                ));
            }
            None
        }
    };
    let blockers: Vec<Mesh> = blockers.iter().map(|b| b.inner.clone()).collect();
    let sources: Vec<PointSource> = point_sources.iter().map(|s| s.inner.clone()).collect();
    let params = IlluminanceParams { method, resolution, samples, seed, tolerance };
    let total = (queries.len() * quantity.planes_per_point()) as u64;
    let first = lamp.as_ref().map_or("illuminance", |l| first_stage(l, "illuminance"));
    let first_total = if first == INTERREFLECTION { 0 } else { total };
    let result = progress::run(py, progress.as_ref(), first, first_total, |monitor| {
        let scene = match &lamp {
            Some(lamp) => lamp.light_scene(&blockers.iter().collect::<Vec<_>>(), sources, monitor)?,
            None => {
                let blockers: Vec<&Mesh> = blockers.iter().collect();
                LightScene::new(&[], &blockers, sources)?
            }
        };
        monitor.stage("illuminance", total);
        quantity_illuminance(&scene, &queries, &quantity, &params, monitor)
    })?;
    let values = PyArray1::from_vec(py, result.values).into_any();
    if !with_error {
        return Ok(values);
    }
    let errors = match result.errors {
        Some(errors) => PyArray1::from_vec(py, errors).into_any(),
        None => py.None().into_bound_py_any(py)?,
    };
    Ok(PyTuple::new(py, [values, errors])?.into_any())
}
