//! `lampyr.RayFile`, `read_rayfile` and `write_rayfile`: IES TM-25 ray files as numpy arrays.

use std::path::PathBuf;

use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{array_1d, vectors};
use crate::errors;
use crate::photometry::PyDistribution;
use lampyr::photometry::tm25::{now_iso8601, LuminousRays, RaySet, DESCRIPTION_FIELDS};

/// An IES TM-25 ray file: its rays as the file holds them (start points in mm, 4-byte floats) and
/// its header. `read_rayfile` reads one, `write_rayfile` and `lamp_rays` make one.
#[pyclass(name = "RayFile", module = "lampyr", frozen)]
pub struct PyRayFile {
    pub inner: RaySet,
}

/// `v` (f32, row after row) as an (n, columns) array.
fn matrix<'py>(py: Python<'py>, v: Vec<f32>, columns: usize) -> PyResult<Bound<'py, PyArray2<f32>>> {
    let rows = v.len() / columns.max(1);
    PyArray1::from_vec(py, v).reshape([rows, columns])
}

/// A header flux: None where the file says unknown (NaN).
fn known(v: f32) -> Option<f64> {
    (!v.is_nan()).then_some(v as f64)
}

#[pymethods]
impl PyRayFile {
    fn __len__(&self) -> usize {
        self.inner.len()
    }

    /// The names of each ray's items, in file order: x y z (mm), kx ky kz, then the fluxes and the
    /// other items the file carries (`luminous_flux` in lm, `radiant_flux` in W, ...).
    #[getter]
    fn items(&self) -> Vec<String> {
        self.inner.header.items()
    }

    /// Every item of every ray, shape (rays, items), float32 as in the file.
    #[getter]
    fn data<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        matrix(py, self.inner.data().to_vec(), self.inner.items())
    }

    /// Start points, mm, shape (rays, 3), float32 as in the file.
    #[getter]
    fn positions_mm<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        self.columns(py, 0..3)
    }

    /// Start points, m, shape (rays, 3), float64.
    #[getter]
    fn positions_m<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let v: Vec<f64> = (0..self.inner.len()).flat_map(|i| self.inner.origin(i).to_array()).collect();
        PyArray1::from_vec(py, v).reshape([self.inner.len(), 3])
    }

    /// Directions as in the file, shape (rays, 3), float32.
    #[getter]
    fn directions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        self.columns(py, 3..6)
    }

    /// Each ray's flux: luminous (lm) where the file carries it, else radiant (W); see `photometric`.
    #[getter]
    fn flux<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f32>> {
        let (column, _) = self.inner.flux_column();
        let k = self.inner.items();
        PyArray1::from_vec(py, self.inner.data().chunks_exact(k).map(|r| r[column]).collect())
    }

    /// Whether `flux` is luminous (lm) rather than radiant (W).
    #[getter]
    fn photometric(&self) -> bool {
        self.inner.flux_column().1
    }

    /// The header's total luminous flux, lm (None: unknown).
    #[getter]
    fn luminous_flux_lm(&self) -> Option<f64> {
        known(self.inner.header.luminous_flux)
    }

    /// The header's total radiant flux, W (None: unknown).
    #[getter]
    fn radiant_flux_w(&self) -> Option<f64> {
        known(self.inner.header.radiant_flux)
    }

    /// The sum of the rays' fluxes (lm or W, as `flux`).
    fn total_flux(&self) -> f64 {
        self.inner.total_flux()
    }

    /// The source's total flux: the header's where it gives one above zero, else the rays' sum
    /// (some writers give each ray a relative weight and the total in the header).
    fn source_flux(&self) -> f64 {
        self.inner.source_flux()
    }

    /// The header as a dict, keys named after the standard's fields.
    #[getter]
    fn header<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let h = &self.inner.header;
        let d = PyDict::new(py);
        d.set_item("version", h.version)?;
        d.set_item("creation_method", h.creation_method)?;
        d.set_item("luminous_flux_lm", known(h.luminous_flux))?;
        d.set_item("radiant_flux_w", known(h.radiant_flux))?;
        d.set_item("rays", self.inner.len())?;
        d.set_item("created", &h.created)?;
        d.set_item("start_position", h.start_position)?;
        d.set_item("spectral_data", h.spectral_data)?;
        d.set_item("single_wavelength_nm", known(h.single_wavelength))?;
        d.set_item("min_wavelength_nm", known(h.min_wavelength))?;
        d.set_item("max_wavelength_nm", known(h.max_wavelength))?;
        let description = PyDict::new(py);
        for (field, text) in DESCRIPTION_FIELDS.iter().zip(&h.description) {
            description.set_item(field.replace(' ', "_"), text)?;
        }
        d.set_item("description", description)?;
        let tables: Vec<Vec<[f32; 2]>> = h.spectral_tables.clone();
        d.set_item("spectral_tables", tables)?;
        d.set_item("additional_items", h.additional_items.clone())?;
        d.set_item("additional_text", h.additional_text.trim_end_matches('\0'))?;
        Ok(d)
    }

    /// The far field of the rays: their flux binned by direction around a grid of C planes every
    /// `c_step` and γ every `gamma_step` degrees (γ = 0 along −z of the rays' coordinates), as an
    /// IntensityDistribution (cd, or W/sr for a radiometric file), and the standard error of each
    /// value √(Σ flux²)/Ω, shape (C planes, γ angles).
    #[pyo3(signature = (c_step = 5.0, gamma_step = 5.0))]
    fn far_field<'py>(
        &self,
        py: Python<'py>,
        c_step: f64,
        gamma_step: f64,
    ) -> PyResult<(PyDistribution, Bound<'py, PyArray2<f64>>)> {
        let (d, errors) = errors::detached(py, || self.inner.far_field(c_step, gamma_step))?;
        let planes = d.c_angles().len();
        let errors = PyArray1::from_vec(py, errors).reshape([planes, d.gamma_angles().len()])?;
        Ok((PyDistribution::wrap(d), errors))
    }

    /// Writes the file (never half-written).
    fn write(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        errors::detached(py, || self.inner.write(&path))
    }

    fn __repr__(&self) -> String {
        let unit = if self.inner.flux_column().1 { "lm" } else { "W" };
        format!(
            "RayFile({} rays, {:.6} {unit}, {:?})",
            self.inner.len(),
            self.inner.total_flux(),
            self.inner.header.description[0]
        )
    }
}

impl PyRayFile {
    fn columns<'py>(&self, py: Python<'py>, range: std::ops::Range<usize>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let k = self.inner.items();
        let width = range.len();
        let v: Vec<f32> = self.inner.data().chunks_exact(k).flat_map(|r| r[range.clone()].iter().copied()).collect();
        matrix(py, v, width)
    }
}

/// Reads an IES TM-25 ray file (TM-25-13 or -20); errors name the byte and the field.
#[pyfunction]
fn read_rayfile(py: Python<'_>, path: PathBuf) -> PyResult<PyRayFile> {
    errors::detached(py, move || RaySet::read(&path)).map(|inner| PyRayFile { inner })
}

/// Writes rays as a photometric IES TM-25 ray file and returns it: start points `positions_m`
/// (m, shape (n, 3); stored in mm), directions (made unit), the luminous flux of each ray
/// `flux_lm` (a scalar for all or one a ray); `name`, `manufacturer` and `description` (a dict
/// of further fields of the standard's description block by name, see `RayFile.header`) fill
/// the header; the total luminous flux is the rays' sum.
#[pyfunction]
#[pyo3(signature = (path, positions_m, directions, flux_lm, *, name = "unknown", manufacturer = "unknown", description = None))]
#[allow(clippy::too_many_arguments)]
fn write_rayfile(
    py: Python<'_>,
    path: PathBuf,
    positions_m: &Bound<'_, PyAny>,
    directions: &Bound<'_, PyAny>,
    flux_lm: &Bound<'_, PyAny>,
    name: &str,
    manufacturer: &str,
    description: Option<&Bound<'_, PyDict>>,
) -> PyResult<PyRayFile> {
    let origins = vectors(py, positions_m, "positions_m")?;
    let directions = vectors(py, directions, "directions")?;
    let flux = match flux_lm.extract::<f64>() {
        Ok(v) => vec![v; origins.len()],
        Err(_) => array_1d(py, flux_lm, "flux_lm", Some(origins.len()))?,
    };
    let keys: Vec<String> = DESCRIPTION_FIELDS.iter().map(|f| f.replace(' ', "_")).collect();
    let mut text: [String; 9] = std::array::from_fn(|_| "unknown".to_string());
    text[0] = name.to_string();
    text[1] = manufacturer.to_string();
    text[3] = format!("lampyr {}", env!("CARGO_PKG_VERSION"));
    if let Some(d) = description {
        for (key, value) in d.iter() {
            let key: String = key.extract()?;
            let k = keys.iter().position(|k| *k == key).ok_or_else(|| {
                errors::parameter(py, format!("description: unknown field {key:?}; the fields are {}", keys.join(", ")))
            })?;
            text[k] = value.extract()?;
        }
    }
    let inner = errors::detached(py, || {
        let set = RaySet::luminous(
            LuminousRays { origins: &origins, directions: &directions, flux: &flux },
            text,
            now_iso8601(),
        )?;
        set.write(&path)?;
        Ok(set)
    })?;
    Ok(PyRayFile { inner })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyRayFile>()?;
    m.add_function(wrap_pyfunction!(read_rayfile, m)?)?;
    m.add_function(wrap_pyfunction!(write_rayfile, m)?)?;
    Ok(())
}
