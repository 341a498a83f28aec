//! `lampyr.lamp_rays`: rays that leave a lamp mesh, as a TM-25 ray file.

use pyo3::prelude::*;

use super::{emitter as emitter_of, first_stage, INTERREFLECTION};
use crate::errors;
use crate::mesh::PyMesh;
use crate::progress;
use crate::rayfile::PyRayFile;
use lampyr::lighting::rays::{escaping_rays, RaysOfLamp, MAX_RAYS};
use lampyr::progress::Progress;

/// A reflectance or transmittance of the emitting triangles, for the file's description: its value
/// where they share one, else "per triangle".
fn said(values: &[f64], exitance: &[f64]) -> String {
    let mut emitting = values.iter().zip(exitance).filter(|(_, m)| **m > 0.0).map(|(v, _)| *v);
    let first = emitting.next().unwrap_or(0.0);
    if emitting.all(|v| v == first) {
        first.to_string()
    } else {
        "per triangle".into()
    }
}

/// `rays` rays that leave a lamp mesh, sampled from its emitting triangles after the
/// interreflection within it (the tube's `reflectance` and `transmittance`) less what the lamp
/// intercepts, every ray with the same luminous flux; their sum estimates the escaped flux with
/// a standard error of about Φ √(p(1 − p)/N). Returns the RayFile (start points in mm on the
/// lamp's surface); `.write(path)` writes it. The emitter's keywords are `illuminance`'s.
#[pyfunction]
#[pyo3(signature = (
    emitter, *, rays = 1_000_000, flux_lm = None, exitance = None, luminance = None, emit_objects = None,
    reflectance = None, transmittance = None, rays_per_patch = 4096, seed = 0, name = None, progress = None
))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn lamp_rays<'py>(
    py: Python<'py>,
    emitter: PyRef<'py, PyMesh>,
    rays: usize,
    flux_lm: Option<f64>,
    exitance: Option<Bound<'py, PyAny>>,
    luminance: Option<f64>,
    emit_objects: Option<Vec<String>>,
    reflectance: Option<Bound<'py, PyAny>>,
    transmittance: Option<Bound<'py, PyAny>>,
    rays_per_patch: usize,
    seed: u64,
    name: Option<String>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<PyRayFile> {
    if rays == 0 || rays > MAX_RAYS {
        return Err(errors::parameter(py, format!("rays must be between 1 and {MAX_RAYS}, got {rays}")));
    }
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
    let first = first_stage(&lamp, "rays");
    let first_total = if first == INTERREFLECTION { 0 } else { rays as u64 };
    let mesh = &emitter.inner;
    let about = RaysOfLamp {
        name: name.unwrap_or_else(|| mesh.name.clone()),
        emitted_flux: lamp
            .exitance
            .iter()
            .zip(mesh.triangle_corners())
            .map(|(m, [a, b, c])| m * lampyr::geometry::triangle_area(a, b, c))
            .sum(),
        reflectance: said(&lamp.reflectance, &lamp.exitance),
        transmittance: said(&lamp.transmittance, &lamp.exitance),
        seed,
        data_reference: format!("mesh {:?} ({} triangles)", mesh.name, mesh.len()),
    };
    let set = progress::run(py, progress.as_ref(), first, first_total, |monitor| {
        let scene = lamp.light_scene(&[], vec![], monitor)?;
        monitor.stage("rays", rays as u64);
        escaping_rays(&scene, rays, seed, monitor)?.ray_set(&about)
    })?;
    Ok(PyRayFile { inner: set })
}
