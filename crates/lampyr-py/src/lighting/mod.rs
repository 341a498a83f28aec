//! Light from lamps: illuminance at arrays of points (surface emitters with their self-shadowing,
//! point sources, blockers), the lamp's self-interception and escape efficiency, its intensity
//! distribution and photometric distance. Every call runs in parallel without the GIL, stops on
//! Ctrl-C (the photometric distance only at its end), and shows progress on request
//! (`progress=True`). One file a module of the engine's `lighting`: `sources` (PointSource),
//! `illuminance`, `interception`, `intensity`, `distance`; here, the emitter every call describes
//! with the same keyword arguments.

use pyo3::prelude::*;

use crate::arrays::array_1d;
use crate::errors;
use crate::mesh::PyMesh;
use lampyr::lighting::emitter::INTERREFLECTION_STAGE;
use lampyr::lighting::interception::InterceptionParams;
use lampyr::lighting::{Emission, Emitter, EmitterSpec, IlluminanceMethod, PerTriangle};
use lampyr::Mesh;

/// Largest resolution of a view or hemicube, pixels (as on the command line).
pub const MAX_RESOLUTION: usize = lampyr_study::scene_file::MAX_RESOLUTION;
/// Most rays a patch for self-interception.
pub(crate) const MAX_RAYS: usize = lampyr_study::scene_file::MAX_RAYS_PER_PATCH;
/// Most hemisphere rays a point.
pub(crate) const MAX_SAMPLES: usize = 1 << 24;
/// Directions of the photometric-distance study by default, (C, γ) in degrees (those of `lampyr run`).
pub(crate) const DISTANCE_DIRECTIONS: [(f64, f64); 6] =
    [(0.0, 0.0), (0.0, 45.0), (0.0, 90.0), (90.0, 90.0), (0.0, 135.0), (0.0, 180.0)];

pub use lampyr::geometry::rotation_deg as rotation;

/// The stage that solves the interreflection within a lamp.
pub(crate) const INTERREFLECTION: &str = INTERREFLECTION_STAGE;

/// The first stage of a call whose own work is `stage`: the interreflection when there is one.
pub(crate) fn first_stage<'a>(emitter: &Emitter, stage: &'a str) -> &'a str {
    if emitter.interreflects() {
        INTERREFLECTION
    } else {
        stage
    }
}

/// A scalar (for the emitting triangles) or an array of one value a triangle of `mesh`.
fn per_triangle(py: Python<'_>, value: Option<&Bound<'_, PyAny>>, name: &str, mesh: &Mesh) -> PyResult<PerTriangle> {
    let Some(value) = value else {
        return Ok(PerTriangle::default());
    };
    if let Ok(v) = value.extract::<f64>() {
        return Ok(PerTriangle::Uniform(v));
    }
    Ok(PerTriangle::Each(array_1d(py, value, name, Some(mesh.len()))?))
}

/// The emitter the keyword arguments describe ([`EmitterSpec`]): one of `flux_lm` (lm, shared
/// evenly by area), `exitance` (lm/m²: a scalar on the emitting triangles or one value a triangle)
/// and `luminance` (cd/m², M = π L); `default_flux` when none is given (None: one is required).
#[allow(clippy::too_many_arguments)]
pub(crate) fn emitter(
    py: Python<'_>,
    mesh: &PyMesh,
    flux_lm: Option<f64>,
    exitance: Option<&Bound<'_, PyAny>>,
    luminance: Option<f64>,
    emit_objects: Option<Vec<String>>,
    reflectance: Option<&Bound<'_, PyAny>>,
    transmittance: Option<&Bound<'_, PyAny>>,
    rays_per_patch: usize,
    seed: u64,
    default_flux: Option<f64>,
) -> PyResult<Emitter> {
    let mesh = mesh.inner.clone();
    if !(1..=MAX_RAYS).contains(&rays_per_patch) {
        return Err(errors::parameter(
            py,
            format!("rays_per_patch must be between 1 and {MAX_RAYS}, got {rays_per_patch}"),
        ));
    }
    let emission = match (flux_lm, exitance, luminance, default_flux) {
        (Some(flux), None, None, _) | (None, None, None, Some(flux)) => Emission::Flux(flux),
        (None, Some(m), None, _) => Emission::Exitance(per_triangle(py, Some(m), "exitance", &mesh)?),
        (None, None, Some(l), _) => Emission::Luminance(l),
        (None, None, None, None) => {
            return Err(errors::parameter(py, "the emitter needs flux_lm (lm), exitance (lm/m²) or luminance (cd/m²)"))
        }
        _ => return Err(errors::parameter(py, "give one of flux_lm, exitance and luminance, not several")),
    };
    let spec = EmitterSpec {
        emission,
        emit_objects: emit_objects.unwrap_or_default(),
        reflectance: per_triangle(py, reflectance, "reflectance", &mesh)?,
        transmittance: per_triangle(py, transmittance, "transmittance", &mesh)?,
        interception: InterceptionParams { rays_per_patch, seed, ..Default::default() },
    };
    errors::settle(py, errors::catch(|| spec.emitter(mesh)))
}

/// The method's engine form.
pub(crate) fn method(py: Python<'_>, name: &str) -> PyResult<IlluminanceMethod> {
    name.parse().map_err(|e| errors::to_py(py, e))
}

pub(crate) fn check_resolution(py: Python<'_>, resolution: usize) -> PyResult<()> {
    if !(8..=MAX_RESOLUTION).contains(&resolution) {
        return Err(errors::parameter(
            py,
            format!("resolution must be between 8 and {MAX_RESOLUTION}, got {resolution}"),
        ));
    }
    Ok(())
}

/// A relative tolerance in (0, 0.5], or a `ParameterError` naming `tolerance`.
pub(crate) fn check_tolerance(py: Python<'_>, tolerance: f64) -> PyResult<()> {
    lampyr::lighting::check_tolerance(tolerance).map(|_| ()).map_err(|e| errors::parameter(py, e.to_string()))
}

mod distance;
mod illuminance;
mod intensity;
mod interception;
mod rays;
mod sources;

pub use distance::PyPhotometricDistance;
pub use interception::PyInterception;
pub use sources::PyPointSource;

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPointSource>()?;
    m.add_class::<PyInterception>()?;
    m.add_class::<distance::PyDistanceCurve>()?;
    m.add_class::<PyPhotometricDistance>()?;
    m.add_function(wrap_pyfunction!(illuminance::illuminance, m)?)?;
    m.add_function(wrap_pyfunction!(interception::self_interception, m)?)?;
    m.add_function(wrap_pyfunction!(intensity::intensity_distribution, m)?)?;
    m.add_function(wrap_pyfunction!(distance::photometric_distance, m)?)?;
    m.add_function(wrap_pyfunction!(rays::lamp_rays, m)?)?;
    Ok(())
}
