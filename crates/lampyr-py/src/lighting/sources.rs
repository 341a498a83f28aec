//! `lampyr.PointSource`: a point with an intensity distribution.

use std::f64::consts::PI;
use std::path::PathBuf;

use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;

use super::rotation;
use crate::errors;
use crate::photometry::PyDistribution;
use lampyr::geometry::DMat3;
use lampyr::lighting::PointSource;
use lampyr::photometry::IntensityDistribution;

/// A point source: E = I(ω) cos θ / d² where nothing blocks the segment to it (eq. 1 of the
/// paper). Intensity in cd, position in m.
#[pyclass(name = "PointSource", module = "lampyr", frozen)]
#[derive(Clone)]
pub struct PyPointSource {
    pub inner: PointSource,
}

#[pymethods]
impl PyPointSource {
    /// A point source at `position` (m) with one of: `intensity_cd`, the same in every direction;
    /// `distribution`, an IntensityDistribution (cd); `photometry`, an .ies, .ldt or .TM25RAY file (read as
    /// `read_photometry` reads it). `flux_lm` rescales it to that flux (alone: I = Φ / 4π).
    /// `rotate_deg` (about x, then y, then z) turns its photometric frame (γ = 0 down, C = 0
    /// along +x) into the world.
    #[new]
    #[pyo3(signature = (position, intensity_cd = None, *, distribution = None, photometry = None, flux_lm = None, rotate_deg = [0.0, 0.0, 0.0], name = "point source"))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        position: [f64; 3],
        intensity_cd: Option<f64>,
        distribution: Option<PyRef<'_, PyDistribution>>,
        photometry: Option<PathBuf>,
        flux_lm: Option<f64>,
        rotate_deg: [f64; 3],
        name: &str,
    ) -> PyResult<Self> {
        if position.iter().chain(&rotate_deg).any(|v| !v.is_finite()) {
            return Err(errors::parameter(py, format!("point source {name}: position and rotate_deg must be finite")));
        }
        let given =
            [intensity_cd.is_some(), distribution.is_some(), photometry.is_some()].iter().filter(|g| **g).count();
        if given > 1 {
            return Err(errors::parameter(py, "give one of intensity_cd, distribution and photometry"));
        }
        let mut d: IntensityDistribution = if let Some(d) = distribution {
            d.inner.clone()
        } else if let Some(path) = photometry {
            errors::detached(py, move || lampyr::photometry::read_luminaire(&path))?
        } else {
            let i = match (intensity_cd, flux_lm) {
                (Some(i), _) => i,
                (None, Some(flux)) => flux / (4.0 * PI),
                (None, None) => {
                    return Err(errors::parameter(py, "give intensity_cd, distribution, photometry or flux_lm"))
                }
            };
            errors::settle(py, errors::catch(|| IntensityDistribution::uniform(i)))?
        };
        if let Some(flux) = flux_lm {
            let own = d.total_flux();
            if !(flux.is_finite() && flux > 0.0) {
                return Err(errors::parameter(py, format!("flux_lm must be positive and finite, got {flux}")));
            }
            if !(own > 0.0 && own.is_finite()) {
                return Err(errors::parameter(py, format!("cannot rescale a distribution of {own} lm to {flux} lm")));
            }
            d = d.scaled(flux / own);
        }
        let orientation = (rotate_deg != [0.0; 3]).then(|| rotation(rotate_deg));
        Ok(PyPointSource {
            inner: PointSource { name: name.to_string(), position: position.into(), distribution: d, orientation },
        })
    }

    /// Position, m.
    #[getter]
    fn position(&self) -> [f64; 3] {
        self.inner.position.to_array()
    }

    /// Intensity distribution in the source's own frame, cd.
    #[getter]
    fn distribution(&self) -> PyDistribution {
        PyDistribution::wrap(self.inner.distribution.clone())
    }

    /// Flux ∮ I dω, lm.
    #[getter]
    fn flux_lm(&self) -> f64 {
        self.inner.distribution.total_flux()
    }

    /// The rotation taking the photometric frame into the world, a 3 × 3 array.
    #[getter]
    fn rotation<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let m = self.inner.orientation.unwrap_or(DMat3::IDENTITY).transpose().to_cols_array();
        PyArray1::from_slice(py, &m).reshape([3, 3]).expect("3 × 3")
    }

    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    fn __repr__(&self) -> String {
        let p = self.inner.position;
        format!("PointSource({:?} at ({}, {}, {}) m, {:.4} lm)", self.inner.name, p.x, p.y, p.z, self.flux_lm())
    }
}
