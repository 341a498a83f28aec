//! `lampyr.illuminance`: lx at arrays of points.

use numpy::PyArray1;
use pyo3::prelude::*;

use super::{
    check_resolution, emitter as emitter_of, first_stage, method as method_of, PyPointSource, INTERREFLECTION,
    MAX_SAMPLES,
};
use crate::arrays::points_and_normals;
use crate::errors;
use crate::mesh::PyMesh;
use crate::progress;
use lampyr::lighting::{illuminance as engine_illuminance, IlluminanceParams, LightScene, PointSource};
use lampyr::progress::Progress;
use lampyr::Mesh;

/// Illuminance E(x) = Σ_t M_t F_{x→t} + Σ_s I_s(ω) cos θ / d² (lx) at each point (N, 3) on the
/// side its normal (N, 3, or one (3,) for all) faces: from `emitter` (a Mesh, whose tube or globe
/// object emits where it has one, else every triangle, or `emit_objects`) of `flux_lm`, `exitance`
/// or `luminance`, shadowed by itself and by `blockers`; and from `point_sources`. `method`:
/// "auto" (the analytic method for a flat emitter alone, else the focused view), "focused" (one
/// view aimed at the lamp, exact where triangles are in full view), "analytic" (exact beam
/// clipping, slow where the lamp shades itself), "hemicube", "cubic-tetrahedron" or "hemisphere". A tube that
/// reflects or transmits first has its interreflection solved (`rays_per_patch`).
#[pyfunction]
#[pyo3(signature = (
    points, normals, emitter = None, *, flux_lm = None, exitance = None, luminance = None,
    emit_objects = None, reflectance = None,
    transmittance = None, blockers = Vec::new(),
    point_sources = Vec::new(), method = "auto", resolution = 192, samples = 16384, seed = 0,
    rays_per_patch = 4096, progress = None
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
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let queries = points_and_normals(py, points, normals)?;
    let method = method_of(py, method)?;
    check_resolution(py, resolution)?;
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
    let params = IlluminanceParams { method, resolution, samples, seed };
    let total = queries.len() as u64;
    let first = lamp.as_ref().map_or("illuminance", |l| first_stage(l, "illuminance"));
    let first_total = if first == INTERREFLECTION { 0 } else { total };
    let values = progress::run(py, progress.as_ref(), first, first_total, |monitor| {
        let scene = match &lamp {
            Some(lamp) => lamp.light_scene(&blockers.iter().collect::<Vec<_>>(), sources, monitor)?,
            None => {
                let blockers: Vec<&Mesh> = blockers.iter().collect();
                LightScene::new(&[], &blockers, sources)?
            }
        };
        monitor.stage("illuminance", total);
        engine_illuminance(&scene, &queries, &params, monitor)
    })?;
    Ok(PyArray1::from_vec(py, values))
}
