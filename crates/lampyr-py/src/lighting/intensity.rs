//! `lampyr.intensity_distribution`: I(C, γ) of a lamp mesh.

use pyo3::prelude::*;

use super::{check_resolution, emitter as emitter_of, first_stage, rotation, INTERREFLECTION};
use crate::mesh::PyMesh;
use crate::photometry::PyDistribution;
use crate::progress;
use lampyr::lighting::intensity::intensity_distribution as engine_intensity;
use lampyr::progress::Progress;

/// The far-field intensity distribution I(C, γ) = Σ_t (M_t/π) A_t max(n_t·ω, 0) v_t(ω) (cd) of a
/// lamp mesh, self-occlusion included, C planes every `c_step` degrees (0 to 360 − c_step) and γ
/// every `gamma_step` (0 to 180). `rotate_deg` turns the photometric frame (γ = 0 down, C = 0
/// along +x) into the world. ∮ I dω is the flux that escapes the lamp.
#[pyfunction]
#[pyo3(signature = (
    emitter, *, flux_lm = None, exitance = None, luminance = None, emit_objects = None,
    reflectance = None,
    transmittance = None,
    c_step = 5.0, gamma_step = 5.0, resolution = 384, rotate_deg = None, rays_per_patch = 4096,
    seed = 0, tolerance = 1e-3, progress = None
))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn intensity_distribution<'py>(
    py: Python<'py>,
    emitter: PyRef<'py, PyMesh>,
    flux_lm: Option<f64>,
    exitance: Option<Bound<'py, PyAny>>,
    luminance: Option<f64>,
    emit_objects: Option<Vec<String>>,
    reflectance: Option<Bound<'py, PyAny>>,
    transmittance: Option<Bound<'py, PyAny>>,
    c_step: f64,
    gamma_step: f64,
    resolution: usize,
    rotate_deg: Option<[f64; 3]>,
    rays_per_patch: usize,
    seed: u64,
    tolerance: f64,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<PyDistribution> {
    super::check_tolerance(py, tolerance)?;
    let lamp = emitter_of(
        py,
        &emitter,
        flux_lm,
        exitance.as_ref(),
        luminance,
        emit_objects,
        reflectance.as_ref(),
        transmittance.as_ref(),
        rays_per_patch,
        seed,
        None,
    )?;
    check_resolution(py, resolution)?;
    let orientation = rotate_deg.map(rotation);
    let planes = if c_step > 0.0 && c_step.is_finite() { (360.0 / c_step).round() as u64 } else { 0 };
    let first = first_stage(&lamp, "intensity distribution");
    let first_total = if first == INTERREFLECTION { 0 } else { planes };
    let d = progress::run(py, progress.as_ref(), first, first_total, |monitor| {
        let scene = lamp.light_scene(&[], vec![], monitor)?;
        monitor.stage("intensity distribution", planes);
        engine_intensity(&scene, c_step, gamma_step, orientation, resolution, tolerance, monitor)
    })?;
    Ok(PyDistribution::wrap(d))
}
