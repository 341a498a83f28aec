//! `lampyr.self_interception` and its `Interception`.

use numpy::PyArray1;
use pyo3::prelude::*;

use super::emitter as emitter_of;
use crate::errors;
use crate::mesh::PyMesh;
use crate::progress;
use lampyr::lighting::interception::{interception, Interception, InterceptionParams};
use lampyr::lighting::{LightScene, SurfaceSource};

/// The self-interception and escape efficiency of a lamp, per patch and in all.
#[pyclass(name = "Interception", module = "lampyr", frozen)]
pub struct PyInterception {
    pub inner: Interception,
}

#[pymethods]
impl PyInterception {
    /// S = Σ_p Φ_p S_p / Σ_p Φ_p: the share of the emitted flux that lands on the lamp itself.
    #[getter]
    fn self_interception(&self) -> f64 {
        self.inner.self_interception
    }
    /// 1 − S: what escapes a black lamp.
    #[getter]
    fn geometric_escape_efficiency(&self) -> f64 {
        self.inner.geometric_escape_efficiency
    }
    /// Φ_esc / Φ with the tube's reflectance and transmittance.
    #[getter]
    fn escape_efficiency(&self) -> f64 {
        self.inner.escape_efficiency
    }
    /// Φ = Σ_p M_p A_p, lm.
    #[getter]
    fn emitted_flux_lm(&self) -> f64 {
        self.inner.emitted_flux
    }
    /// Φ_esc = Σ_p A_p B_p (1 − S_p), lm.
    #[getter]
    fn escaped_flux_lm(&self) -> f64 {
        self.inner.escaped_flux
    }
    /// Φ − Φ_esc: absorbed by the lamp, lm.
    #[getter]
    fn absorbed_flux_lm(&self) -> f64 {
        self.inner.emitted_flux - self.inner.escaped_flux
    }
    /// The patch of each triangle, an (M,) uint32 array.
    #[getter]
    fn patch_of_triangle<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u32>> {
        PyArray1::from_slice(py, &self.inner.patch_of_triangle)
    }
    /// Area of each patch, m².
    #[getter]
    fn patch_area_m2<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.patch_area)
    }
    /// S_p: the share of each patch's light that lands on the lamp.
    #[getter]
    fn patch_self_interception<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.patch_self_interception)
    }
    /// S_p of each triangle's patch, an (M,) array (for `plot.mesh_values`).
    #[getter]
    fn triangle_self_interception<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let i = &self.inner;
        PyArray1::from_vec(py, i.patch_of_triangle.iter().map(|&p| i.patch_self_interception[p as usize]).collect())
    }
    /// Exitance B of each triangle after the interreflection within the lamp, lm/m²; pass it as
    /// `exitance=` to the other calls to reuse it.
    #[getter]
    fn exitance<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.exitance)
    }
    /// Number of patches.
    #[getter]
    fn patches(&self) -> usize {
        self.inner.patch_area.len()
    }
    /// Rays cast in all.
    #[getter]
    fn rays(&self) -> u64 {
        self.inner.rays
    }
    /// Iterations of the radiosity solve (0 for a black lamp).
    #[getter]
    fn iterations(&self) -> usize {
        self.inner.iterations
    }
    /// The solve's last change of B over the largest B.
    #[getter]
    fn residual(&self) -> f64 {
        self.inner.residual
    }
    fn __repr__(&self) -> String {
        format!(
            "Interception(self_interception={:.6}, escape_efficiency={:.6}, {} patches)",
            self.inner.self_interception,
            self.inner.escape_efficiency,
            self.inner.patch_area.len()
        )
    }
}

/// Self-interception and escape efficiency of a lamp mesh: rays from each patch (cells of
/// `patch_size` m, 1/600 of the area by default) over the cosine-weighted hemisphere give F_pq;
/// S = Σ Φ_p S_p / Σ Φ_p. A tube that reflects (ρ) and transmits (τ) solves
/// B_p = M_p + ρ′_p Σ_q F_pq B_q, ρ′ = ρ + τ²/(1 − ρ), and Φ_esc = Σ A_p B_p (1 − S_p).
/// Emission as for `illuminance` (1 lm when none is given).
#[pyfunction]
#[pyo3(signature = (
    emitter, *, flux_lm = None, exitance = None, luminance = None, emit_objects = None,
    reflectance = None,
    transmittance = None,
    rays_per_patch = 4096, patch_size = None, seed = 0, tolerance = 1e-12, max_iterations = 10_000,
    progress = None
))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn self_interception<'py>(
    py: Python<'py>,
    emitter: PyRef<'py, PyMesh>,
    flux_lm: Option<f64>,
    exitance: Option<Bound<'py, PyAny>>,
    luminance: Option<f64>,
    emit_objects: Option<Vec<String>>,
    reflectance: Option<Bound<'py, PyAny>>,
    transmittance: Option<Bound<'py, PyAny>>,
    rays_per_patch: usize,
    patch_size: Option<f64>,
    seed: u64,
    tolerance: f64,
    max_iterations: usize,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<PyInterception> {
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
        Some(1.0),
    )?;
    if !(tolerance.is_finite() && tolerance > 0.0) || max_iterations == 0 {
        return Err(errors::parameter(
            py,
            format!("tolerance must be positive and max_iterations at least 1, got {tolerance} and {max_iterations}"),
        ));
    }
    let params = InterceptionParams { rays_per_patch, patch_size, seed, tolerance, max_iterations };
    let found = progress::run(py, progress.as_ref(), "self-interception", 0, |monitor| {
        let source = SurfaceSource { mesh: &lamp.mesh, exitance: &lamp.exitance };
        let scene = LightScene::new(&[source], &[], vec![])?;
        interception(&scene, &lamp.reflectance, &lamp.transmittance, &params, monitor)
    })?;
    Ok(PyInterception { inner: found })
}
