//! `lampyr.Scene`: a scene file (TOML, `docs/scene.md`) parsed, checked and built, or the built-in
//! default scene; what it holds, with its analysis and output options adjustable.

use std::path::PathBuf;

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::to_array;
use crate::errors;
use crate::mesh::PyMesh;
use lampyr_study::scene_file::{
    AnalysisOptions, IlluminanceMethod, SceneFile, SceneSetup, DEFAULT_SCENE_TOML, MAX_RAYS_PER_PATCH, MAX_RESOLUTION,
};

/// A scene ready to run: surfaces (meshes placed in m, with their emission and materials), point
/// sources, receivers (points, normals and areas), and the analysis and output options.
#[pyclass(name = "Scene", module = "lampyr", frozen)]
#[derive(Clone)]
pub struct PyScene {
    pub setup: SceneSetup,
}

/// A step (degrees) that divides `range` into a whole number of at most 10⁵ steps.
fn divides(step: f64, range: f64) -> bool {
    let n = range / step;
    step > 0.0 && n.is_finite() && (n - n.round()).abs() <= 1e-9 * n.max(1.0) && n.round() <= 1e5
}

#[pymethods]
impl PyScene {
    /// The scene file as given (None for the built-in default scene).
    #[getter]
    fn source(&self) -> Option<PathBuf> {
        self.setup.source.clone()
    }

    /// Whether emission is radiometric (W, W/m²) rather than photometric (lm, lx).
    #[getter]
    fn radiometric(&self) -> bool {
        self.setup.radiometric
    }

    /// The seed of everything sampled.
    #[getter]
    fn seed(&self) -> u64 {
        self.setup.seed
    }

    /// Names of the surfaces, in file order.
    #[getter]
    fn surface_names(&self) -> Vec<String> {
        self.setup.surfaces.iter().map(|s| s.name.clone()).collect()
    }

    /// Names of the receivers, in file order.
    #[getter]
    fn receiver_names(&self) -> Vec<String> {
        self.setup.receivers.iter().map(|r| r.name.clone()).collect()
    }

    /// Names of the point sources.
    #[getter]
    fn point_source_names(&self) -> Vec<String> {
        self.setup.point_sources.iter().map(|p| p.name.clone()).collect()
    }

    /// The placed mesh of surface `name`, m.
    fn surface_mesh(&self, py: Python<'_>, name: &str) -> PyResult<PyMesh> {
        let s = self.setup.surfaces.iter().find(|s| s.name == name).ok_or_else(|| {
            errors::parameter(py, format!("no surface named {name:?} (surfaces: {:?})", self.surface_names()))
        })?;
        Ok(PyMesh { inner: s.mesh.clone() })
    }

    /// Which triangles of surface `name` emit, an (M,) bool array.
    fn surface_emitting<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<bool>>> {
        let s = self.setup.surfaces.iter().find(|s| s.name == name).ok_or_else(|| {
            errors::parameter(py, format!("no surface named {name:?} (surfaces: {:?})", self.surface_names()))
        })?;
        Ok(PyArray1::from_slice(py, &s.emitting))
    }

    /// Receiver `name`'s measuring points (N, 3) m, unit normals (N, 3) and areas (N,) m².
    #[allow(clippy::type_complexity)]
    fn receiver_points<'py>(
        &self,
        py: Python<'py>,
        name: &str,
    ) -> PyResult<(Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<f64>>)> {
        let r = self.setup.receivers.iter().find(|r| r.name == name).ok_or_else(|| {
            errors::parameter(py, format!("no receiver named {name:?} (receivers: {:?})", self.receiver_names()))
        })?;
        Ok((to_array(py, &r.points), to_array(py, &r.normals), PyArray1::from_slice(py, &r.areas)))
    }

    /// The analysis options: self_interception, intensity, c_step_deg, gamma_step_deg,
    /// photometric_distance, illuminance_method, resolution, tolerance, rays_per_patch.
    #[getter]
    fn analysis<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let a = &self.setup.analysis;
        let d = PyDict::new(py);
        d.set_item("self_interception", a.self_interception)?;
        d.set_item("intensity", a.intensity)?;
        d.set_item("c_step_deg", a.c_step_deg)?;
        d.set_item("gamma_step_deg", a.gamma_step_deg)?;
        d.set_item("photometric_distance", a.photometric_distance)?;
        d.set_item("illuminance_method", a.illuminance_method.name())?;
        d.set_item("resolution", a.resolution)?;
        d.set_item("tolerance", a.tolerance)?;
        d.set_item("rays_per_patch", a.rays_per_patch)?;
        Ok(d)
    }

    /// The output options: which files `run(out=...)` writes (report, ies, ldt, png, csv, ply).
    #[getter]
    fn output<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let o = &self.setup.output;
        let d = PyDict::new(py);
        let keys = [
            ("report", o.report),
            ("ies", o.ies),
            ("ldt", o.ldt),
            ("png", o.png),
            ("csv", o.csv),
            ("ply", o.ply),
            ("html", o.html),
        ];
        for (k, v) in keys {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    /// A copy with the analysis options given changed (the keys of a scene file's `[analysis]`).
    #[pyo3(signature = (*, self_interception = None, intensity = None, c_step_deg = None, gamma_step_deg = None, photometric_distance = None, illuminance_method = None, resolution = None, tolerance = None, rays_per_patch = None, maintenance_factor = None))]
    #[allow(clippy::too_many_arguments)]
    fn with_analysis(
        &self,
        py: Python<'_>,
        self_interception: Option<bool>,
        intensity: Option<bool>,
        c_step_deg: Option<f64>,
        gamma_step_deg: Option<f64>,
        photometric_distance: Option<bool>,
        illuminance_method: Option<&str>,
        resolution: Option<usize>,
        tolerance: Option<f64>,
        rays_per_patch: Option<usize>,
        maintenance_factor: Option<f64>,
    ) -> PyResult<Self> {
        let mut a: AnalysisOptions = self.setup.analysis.clone();
        let bad = |m: String| Err(errors::parameter(py, m));
        if let Some(v) = self_interception {
            a.self_interception = v;
        }
        if let Some(v) = intensity {
            a.intensity = v;
        }
        if let Some(v) = photometric_distance {
            a.photometric_distance = v;
        }
        if let Some(v) = c_step_deg {
            if !divides(v, 360.0) {
                return bad(format!("c_step_deg must divide 360° (into at most 100000 steps), got {v}"));
            }
            a.c_step_deg = v;
        }
        if let Some(v) = gamma_step_deg {
            if !divides(v, 180.0) {
                return bad(format!("gamma_step_deg must divide 180° (into at most 100000 steps), got {v}"));
            }
            a.gamma_step_deg = v;
        }
        if let Some(name) = illuminance_method {
            a.illuminance_method = match name.parse() {
                Ok(m) => m,
                Err(_) => {
                    let known = IlluminanceMethod::names();
                    return bad(format!("unknown illuminance_method {name:?} (expected {known})"));
                }
            };
        }
        if let Some(v) = resolution {
            if !(1..=MAX_RESOLUTION).contains(&v) {
                return bad(format!("resolution must be between 1 and {MAX_RESOLUTION}, got {v}"));
            }
            a.resolution = v;
        }
        if let Some(v) = tolerance {
            crate::lighting::check_tolerance(py, v)?;
            a.tolerance = v;
        }
        if let Some(v) = rays_per_patch {
            if !(1..=MAX_RAYS_PER_PATCH).contains(&v) {
                return bad(format!("rays_per_patch must be between 1 and {MAX_RAYS_PER_PATCH}, got {v}"));
            }
            a.rays_per_patch = v;
        }
        if let Some(v) = maintenance_factor {
            if !(v > 0.0 && v <= 1.0) {
                return bad(format!("maintenance_factor must lie in (0, 1], got {v}"));
            }
            a.maintenance_factor = v;
        }
        let mut setup = self.setup.clone();
        setup.analysis = a;
        Ok(PyScene { setup })
    }

    /// A copy with the output options given changed (the keys of a scene file's `[output]`).
    #[pyo3(signature = (*, report = None, ies = None, ldt = None, png = None, csv = None, ply = None, html = None))]
    #[allow(clippy::too_many_arguments)]
    fn with_output(
        &self,
        report: Option<bool>,
        ies: Option<bool>,
        ldt: Option<bool>,
        png: Option<bool>,
        csv: Option<bool>,
        ply: Option<bool>,
        html: Option<bool>,
    ) -> Self {
        let mut setup = self.setup.clone();
        let o = &mut setup.output;
        for (slot, value) in [
            (&mut o.report, report),
            (&mut o.ies, ies),
            (&mut o.ldt, ldt),
            (&mut o.png, png),
            (&mut o.csv, csv),
            (&mut o.ply, ply),
            (&mut o.html, html),
        ] {
            if let Some(v) = value {
                *slot = v;
            }
        }
        PyScene { setup }
    }

    /// Runs the study (the main job, as `lampyr run`): see `lampyr.run`.
    #[pyo3(signature = (out = None, progress = None))]
    fn run(
        &self,
        py: Python<'_>,
        out: Option<PathBuf>,
        progress: Option<Bound<'_, PyAny>>,
    ) -> PyResult<crate::study::PyReport> {
        crate::study::run_setup(py, self.setup.clone(), out, progress.as_ref())
    }

    fn __repr__(&self) -> String {
        let source =
            self.setup.source.as_ref().map_or("built-in default scene".to_string(), |p| p.display().to_string());
        format!(
            "Scene({source:?}: {} surfaces, {} point sources, {} receivers)",
            self.setup.surfaces.len(),
            self.setup.point_sources.len(),
            self.setup.receivers.len()
        )
    }
}

/// Reads, checks and builds the scene file at `path` (meshes and photometry files beside it are
/// found from its folder). Errors (SceneError) name the file, the line and the key.
#[pyfunction]
pub fn load_scene(py: Python<'_>, path: PathBuf) -> PyResult<PyScene> {
    errors::detached(py, move || SceneFile::read(&path)?.build()).map(|setup| PyScene { setup })
}

/// Parses, checks and builds scene `text` (TOML); `path` names it in messages, and relative paths
/// inside it are taken from its folder (the current folder by default).
#[pyfunction]
#[pyo3(signature = (text, path = PathBuf::from("scene.toml")))]
fn parse_scene(py: Python<'_>, text: &str, path: PathBuf) -> PyResult<PyScene> {
    errors::detached(py, move || SceneFile::parse(text, &path)?.build()).map(|setup| PyScene { setup })
}

/// The built-in default scene: a 23 W spiral lamp of 1,500 lm hung base-up, the middle of its
/// tube 1 m above a 2 m × 2 m work-plane of 25 × 25 cells (`DEFAULT_SCENE_TOML`).
#[pyfunction]
fn default_scene(py: Python<'_>) -> PyResult<PyScene> {
    errors::detached(py, || Ok(SceneSetup::default_scene())).map(|setup| PyScene { setup })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyScene>()?;
    m.add_function(wrap_pyfunction!(load_scene, m)?)?;
    m.add_function(wrap_pyfunction!(parse_scene, m)?)?;
    m.add_function(wrap_pyfunction!(default_scene, m)?)?;
    m.add("DEFAULT_SCENE_TOML", DEFAULT_SCENE_TOML)?;
    Ok(())
}
