//! `lampyr.photometric_distance`: near field against far field.

use numpy::PyArray1;
use pyo3::prelude::*;

use super::{check_resolution, emitter as emitter_of, first_stage, method as method_of, rotation, DISTANCE_DIRECTIONS};
use crate::errors;
use crate::mesh::PyMesh;
use crate::progress;
use lampyr::lighting::distance::{photometric_distance as engine_distance, DistanceCurve, PhotometricDistance};
use lampyr::lighting::IlluminanceParams;
use lampyr::progress::Progress;

/// Near and far field along one direction.
#[pyclass(name = "DistanceCurve", module = "lampyr", frozen)]
pub struct PyDistanceCurve {
    inner: DistanceCurve,
}

#[pymethods]
impl PyDistanceCurve {
    /// The direction's C angle in the photometric frame, degrees.
    #[getter]
    fn c_deg(&self) -> f64 {
        self.inner.c_deg
    }
    /// The direction's γ angle, degrees.
    #[getter]
    fn gamma_deg(&self) -> f64 {
        self.inner.gamma_deg
    }
    /// Far-field intensity towards the direction, cd.
    #[getter]
    fn intensity_cd(&self) -> f64 {
        self.inner.intensity_cd
    }
    /// Distances from the centre of the emitters, m.
    #[getter]
    fn distance_m<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.distance_m)
    }
    /// E_near: illuminance from the whole lamp on a receiver facing it, lx.
    #[getter]
    fn near_field_lx<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.near_field_lx)
    }
    /// E_far = I / d², lx.
    #[getter]
    fn far_field_lx<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.far_field_lx)
    }
    /// Smallest sampled distance beyond which |E_far/E_near − 1| ≤ tolerance, m (None: not reached).
    #[getter]
    fn photometric_distance_m(&self) -> Option<f64> {
        self.inner.photometric_distance_m
    }
    /// Whether the lamp sends next to no light this way (at most 10⁻⁶ of its mean intensity): such
    /// a direction does not count towards the photometric distance.
    #[getter]
    fn dark(&self) -> bool {
        self.inner.dark
    }
    fn __repr__(&self) -> String {
        let d = self.inner.photometric_distance_m.map_or("not reached".to_string(), |d| format!("{d:.4} m"));
        let dark = if self.inner.dark { ", dark" } else { "" };
        format!("DistanceCurve(C {}°, γ {}°: {d}{dark})", self.inner.c_deg, self.inner.gamma_deg)
    }
}

/// Where a lamp starts to act as a point source.
#[pyclass(name = "PhotometricDistance", module = "lampyr", frozen)]
pub struct PyPhotometricDistance {
    pub inner: PhotometricDistance,
}

#[pymethods]
impl PyPhotometricDistance {
    /// The tolerance on |E_far / E_near − 1|.
    #[getter]
    fn tolerance(&self) -> f64 {
        self.inner.tolerance
    }
    /// The largest of the directions' photometric distances, m (None if one was not reached).
    #[getter]
    fn distance_m(&self) -> Option<f64> {
        self.inner.photometric_distance_m
    }
    /// The near and far field along each direction.
    #[getter]
    fn curves(&self) -> Vec<PyDistanceCurve> {
        self.inner.curves.iter().map(|c| PyDistanceCurve { inner: c.clone() }).collect()
    }
    fn __repr__(&self) -> String {
        let d = self.inner.photometric_distance_m.map_or("not reached".to_string(), |d| format!("{d:.4} m"));
        format!("PhotometricDistance({d}, tolerance {})", self.inner.tolerance)
    }
}

/// The photometric distance: along each direction (C, γ) of `directions` (degrees; by default
/// those of `lampyr run`), near field E_near(d) and far field I(ω)/d² at `samples` distances from
/// 1.5 R to 200 R (R the radius of the sphere round the emitters); the distance beyond which they
/// agree within `tolerance`, the worst over the directions.
#[pyfunction]
#[pyo3(signature = (
    emitter, *, flux_lm = None, exitance = None, luminance = None, emit_objects = None,
    reflectance = None,
    transmittance = None,
    directions = None, samples = 24, tolerance = 0.01, method = "auto", resolution = 384,
    rotate_deg = None, rays_per_patch = 4096, seed = 0,
    progress = None
))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn photometric_distance<'py>(
    py: Python<'py>,
    emitter: PyRef<'py, PyMesh>,
    flux_lm: Option<f64>,
    exitance: Option<Bound<'py, PyAny>>,
    luminance: Option<f64>,
    emit_objects: Option<Vec<String>>,
    reflectance: Option<Bound<'py, PyAny>>,
    transmittance: Option<Bound<'py, PyAny>>,
    directions: Option<Vec<(f64, f64)>>,
    samples: usize,
    tolerance: f64,
    method: &str,
    resolution: usize,
    rotate_deg: Option<[f64; 3]>,
    rays_per_patch: usize,
    seed: u64,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<PyPhotometricDistance> {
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
    let method = method_of(py, method)?;
    check_resolution(py, resolution)?;
    if !(2..=10_000).contains(&samples) {
        return Err(errors::parameter(py, format!("samples must be between 2 and 10000, got {samples}")));
    }
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(errors::parameter(py, format!("tolerance must be positive, got {tolerance}")));
    }
    let directions = directions.unwrap_or_else(|| DISTANCE_DIRECTIONS.to_vec());
    if let Some((c, g)) = directions.iter().find(|(c, g)| !c.is_finite() || !(0.0..=180.0).contains(g)) {
        return Err(errors::parameter(py, format!("direction ({c}, {g}): C must be finite and γ in [0, 180] degrees")));
    }
    let orientation = rotate_deg.map(rotation);
    let params = IlluminanceParams { method, resolution, seed, ..Default::default() };
    let first = first_stage(&lamp, "photometric distance");
    let found = progress::run(py, progress.as_ref(), first, 0, |monitor| {
        let scene = lamp.light_scene(&[], vec![], monitor)?;
        monitor.stage("photometric distance", 0);
        engine_distance(&scene, &directions, orientation, samples, tolerance, &params)
    })?;
    Ok(PyPhotometricDistance { inner: found })
}
