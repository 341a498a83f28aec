//! Light from lamps: illuminance at arrays of points (surface emitters with their self-shadowing,
//! point sources, blockers), the lamp's self-interception and escape efficiency, its intensity
//! distribution and photometric distance. Every call runs in parallel without the GIL, stops on
//! Ctrl-C (the photometric distance only at its end), and shows progress on request
//! (`progress=True`). One file a module of the engine's `lighting`: `sources` (PointSource),
//! `illuminance`, `interception`, `intensity`, `distance`; here, the emitter every call describes
//! with the same keyword arguments.

use std::f64::consts::PI;

use pyo3::prelude::*;

use crate::arrays::array_1d;
use crate::errors;
use crate::mesh::PyMesh;
use crate::progress::Monitor;
use lampyr::lighting::interception::{interception, InterceptionParams};
use lampyr::lighting::{
    emitting_triangles, uniform_exitance, IlluminanceMethod, LightScene, PointSource, SurfaceSource,
};
use lampyr::progress::Progress;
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

/// The stage that solves the interreflection within a lamp.
pub(crate) const INTERREFLECTION: &str = "interreflection within the lamp";

pub use lampyr::geometry::rotation_deg as rotation;

/// A lamp mesh and what it gives off, from the keyword arguments every lighting call takes.
pub(crate) struct Emitter {
    pub mesh: Mesh,
    /// Exitance leaving the front of each triangle before interreflection, lm/m².
    pub exitance: Vec<f64>,
    pub reflectance: Vec<f64>,
    pub transmittance: Vec<f64>,
    rays_per_patch: usize,
    seed: u64,
}

impl Emitter {
    /// Whether light the lamp intercepts leaves it again (a tube that reflects or transmits).
    fn interreflects(&self) -> bool {
        self.reflectance.iter().chain(&self.transmittance).any(|&v| v != 0.0)
    }

    /// The first stage of a call whose own work is `stage`: the interreflection when there is one.
    pub fn first_stage<'a>(&self, stage: &'a str) -> &'a str {
        if self.interreflects() {
            INTERREFLECTION
        } else {
            stage
        }
    }

    /// Interception parameters of the calls that solve the interreflection first (as `lampyr
    /// illuminance --reflectance` does).
    fn interception_params(&self) -> InterceptionParams {
        InterceptionParams { rays_per_patch: self.rays_per_patch, seed: self.seed, ..Default::default() }
    }

    /// The light scene of this emitter with `blockers` and `point_sources`, its exitance solved
    /// for the interreflection within the lamp when it reflects or transmits.
    fn scene(
        &self,
        blockers: &[Mesh],
        point_sources: Vec<PointSource>,
        monitor: &Monitor,
    ) -> lampyr::Result<LightScene> {
        let blockers: Vec<&Mesh> = blockers.iter().collect();
        let source = SurfaceSource { mesh: &self.mesh, exitance: &self.exitance };
        let mut scene = LightScene::new(&[source], &blockers, point_sources)?;
        if self.interreflects() {
            monitor.stage(INTERREFLECTION, 0);
            let found =
                interception(&scene, &self.reflectance, &self.transmittance, &self.interception_params(), monitor)?;
            scene.set_exitance(&found.exitance)?;
        }
        Ok(scene)
    }
}

/// A scalar, or an array of one value a triangle: `scalar` applies to the emitting triangles
/// only (the others get 0), as `lampyr illuminance --reflectance` applies it.
fn per_triangle(py: Python<'_>, value: Option<&Bound<'_, PyAny>>, name: &str, emitting: &[bool]) -> PyResult<Vec<f64>> {
    let Some(value) = value else {
        return Ok(vec![0.0; emitting.len()]);
    };
    if let Ok(v) = value.extract::<f64>() {
        if !v.is_finite() {
            return Err(errors::parameter(py, format!("{name} must be finite, got {v}")));
        }
        return Ok(emitting.iter().map(|&e| if e { v } else { 0.0 }).collect());
    }
    array_1d(py, value, name, Some(emitting.len()))
}

/// The emitter the keyword arguments describe: one of `flux_lm` (lm, shared evenly by area),
/// `exitance` (lm/m²: a scalar on the emitting triangles or one value a triangle) and `luminance`
/// (cd/m², M = π L); `default_flux` when none is given (None: one is required).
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
    if mesh.is_empty() {
        return Err(errors::parameter(py, format!("emitter {}: the mesh has no triangles", mesh.name)));
    }
    if !(1..=MAX_RAYS).contains(&rays_per_patch) {
        return Err(errors::parameter(
            py,
            format!("rays_per_patch must be between 1 and {MAX_RAYS}, got {rays_per_patch}"),
        ));
    }
    let given = [flux_lm.is_some(), exitance.is_some(), luminance.is_some()].iter().filter(|g| **g).count();
    if given > 1 {
        return Err(errors::parameter(py, "give one of flux_lm, exitance and luminance, not several"));
    }
    let flux_lm = match (given, default_flux) {
        (0, Some(flux)) => Some(flux),
        (0, None) => {
            return Err(errors::parameter(py, "the emitter needs flux_lm (lm), exitance (lm/m²) or luminance (cd/m²)"))
        }
        _ => flux_lm,
    };
    let objects = emit_objects.unwrap_or_default();
    let emitting = errors::settle(py, errors::catch(|| emitting_triangles(&mesh, &objects)))?;
    let exitance: Vec<f64> = if let Some(flux) = flux_lm {
        uniform_exitance(&mesh, &emitting, flux).map_err(|e| errors::parameter(py, format!("flux_lm: {e}")))?
    } else if let Some(l) = luminance {
        if !(l.is_finite() && l > 0.0) {
            return Err(errors::parameter(py, format!("luminance must be positive and finite, got {l} cd/m²")));
        }
        emitting.iter().map(|&e| if e { PI * l } else { 0.0 }).collect()
    } else {
        let m = exitance.expect("one of the three is given");
        if m.extract::<f64>().is_err() && !objects.is_empty() {
            return Err(errors::parameter(py, "give emit_objects or an exitance per triangle, not both"));
        }
        let values = per_triangle(py, Some(m), "exitance", &emitting)?;
        if let Some((t, v)) = values.iter().enumerate().find(|(_, v)| **v < 0.0) {
            return Err(errors::parameter(py, format!("exitance of triangle {t} is negative: {v} lm/m²")));
        }
        if !values.iter().any(|&v| v > 0.0) {
            return Err(errors::parameter(py, "exitance: no triangle emits"));
        }
        values
    };
    let reflectance = per_triangle(py, reflectance, "reflectance", &emitting)?;
    let transmittance = per_triangle(py, transmittance, "transmittance", &emitting)?;
    Ok(Emitter { mesh, exitance, reflectance, transmittance, rays_per_patch, seed })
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

mod distance;
mod illuminance;
mod intensity;
mod interception;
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
    Ok(())
}
