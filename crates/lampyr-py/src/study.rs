//! `lampyr.run` and its `Report`: the main job of `lampyr run` (the lamp's self-interception and
//! escape efficiency, intensity distribution, photometric distance, and the illuminance on every
//! receiver), its numbers as attributes and the receivers' values as numpy arrays, optionally
//! writing the output folder of `lampyr run --out`.

use std::path::PathBuf;
use std::sync::Arc;

use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::to_array;
use crate::errors;
use crate::lighting::{PyInterception, PyPhotometricDistance};
use crate::mesh::PyMesh;
use crate::photometry::PyDistribution;
use crate::progress;
use crate::scene::{load_scene, PyScene};
use lampyr_study::scene_file::{GridShape, SceneSetup};
use lampyr_study::study::output::write_outputs;
use lampyr_study::study::report::report;
use lampyr_study::study::{run as run_study, Study};

/// Runs the study of `setup` (writing into `out` when given) without the GIL.
pub fn run_setup(
    py: Python<'_>,
    setup: SceneSetup,
    out: Option<PathBuf>,
    progress: Option<&Bound<'_, PyAny>>,
) -> PyResult<PyReport> {
    let (study, files) = progress::run(py, progress, "scene", 0, move |monitor| {
        let study = run_study(setup, monitor)?;
        let files = match &out {
            Some(folder) => write_outputs(&study, folder)?,
            None => Vec::new(),
        };
        Ok((study, files))
    })?;
    Ok(PyReport { study: Arc::new(study), files })
}

/// Runs the main job, as `lampyr run [SCENE] --out DIR` does: `scene` is a Scene, the path of a
/// scene file, or None for the built-in default scene; `out`, when given, is the folder that gets
/// report.json, lamp.ies and lamp.ldt (named after the emitting surface when one emits), CSV,
/// PLY and PNG files. Returns the Report.
#[pyfunction]
#[pyo3(signature = (scene = None, out = None, progress = None))]
fn run<'py>(
    py: Python<'py>,
    scene: Option<Bound<'py, PyAny>>,
    out: Option<PathBuf>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<PyReport> {
    let setup = match scene {
        None => SceneSetup::default_scene(),
        Some(s) => match s.cast::<PyScene>() {
            Ok(scene) => scene.get().setup.clone(),
            Err(_) => {
                let path: PathBuf = s
                    .extract()
                    .map_err(|_| errors::parameter(py, "scene must be a Scene, the path of a scene file, or None"))?;
                load_scene(py, path)?.setup
            }
        },
    };
    run_setup(py, setup, out, progress.as_ref())
}

/// The lamp of a study: the emitting surfaces taken together.
#[pyclass(name = "LampReport", module = "lampyr", frozen)]
pub struct PyLampReport {
    study: Arc<Study>,
}

impl PyLampReport {
    fn lamp(&self) -> &lampyr_study::study::LampResult {
        self.study.lamp.as_ref().expect("a lamp report has a lamp")
    }
}

#[pymethods]
impl PyLampReport {
    /// Names of the emitting surfaces.
    #[getter]
    fn surfaces(&self) -> Vec<String> {
        self.lamp().surfaces.clone()
    }
    /// Every triangle of the emitting surfaces, m.
    #[getter]
    fn mesh(&self) -> PyMesh {
        PyMesh { inner: self.lamp().mesh.clone() }
    }
    /// Flux leaving the emitting triangles, Σ M A, lm (W in a radiometric scene).
    #[getter]
    fn flux_lm(&self) -> f64 {
        self.lamp().flux
    }
    /// Area of the emitting triangles, m².
    #[getter]
    fn emitting_area_m2(&self) -> f64 {
        self.lamp().emitting_area
    }
    /// Mean exitance Φ / A, lm/m².
    #[getter]
    fn mean_exitance_lm_m2(&self) -> f64 {
        self.lamp().flux / self.lamp().emitting_area
    }
    /// Mean luminance Φ / (π A), cd/m².
    #[getter]
    fn mean_luminance_cd_m2(&self) -> f64 {
        self.mean_exitance_lm_m2() / std::f64::consts::PI
    }
    /// S: the share of the emitted flux that lands on the lamp (None when not computed).
    #[getter]
    fn self_interception(&self) -> Option<f64> {
        self.lamp().interception.as_ref().map(|i| i.self_interception)
    }
    /// 1 − S (None when not computed).
    #[getter]
    fn geometric_escape_efficiency(&self) -> Option<f64> {
        self.lamp().interception.as_ref().map(|i| i.geometric_escape_efficiency)
    }
    /// Φ_esc / Φ with the surfaces' reflectance and transmittance (None when not computed).
    #[getter]
    fn escape_efficiency(&self) -> Option<f64> {
        self.lamp().interception.as_ref().map(|i| i.escape_efficiency)
    }
    /// Flux leaving the lamp, lm: what escapes it, or all of it without the interception analysis.
    #[getter]
    fn escaped_flux_lm(&self) -> f64 {
        self.lamp().escaped_flux()
    }
    /// Φ − Φ_esc, lm (None when not computed).
    #[getter]
    fn absorbed_flux_lm(&self) -> Option<f64> {
        self.lamp().interception.as_ref().map(|i| i.emitted_flux - i.escaped_flux)
    }
    /// The whole interception analysis, per patch (None when not computed).
    #[getter]
    fn interception(&self) -> Option<PyInterception> {
        self.lamp().interception.clone().map(|inner| PyInterception { inner })
    }
    /// Exitance of each triangle of `mesh` after the interreflection within the lamp, lm/m².
    #[getter]
    fn exitance<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.lamp().exitance)
    }
    fn __repr__(&self) -> String {
        let l = self.lamp();
        let show = |v: Option<f64>| v.map_or("None".to_string(), |v| format!("{v:.6}"));
        format!(
            "LampReport({:?}, {:.3} lm, self_interception={}, escape_efficiency={})",
            l.surfaces.join("+"),
            l.flux,
            show(self.self_interception()),
            show(self.escape_efficiency())
        )
    }
}

/// The illuminance on one receiver and its figures (lx, lm; W/m², W in a radiometric scene).
#[pyclass(name = "ReceiverReport", module = "lampyr", frozen)]
pub struct PyReceiverReport {
    study: Arc<Study>,
    index: usize,
}

impl PyReceiverReport {
    fn result(&self) -> &lampyr_study::study::ReceiverResult {
        &self.study.receivers[self.index]
    }
    fn setup(&self) -> &lampyr_study::scene_file::ReceiverSetup {
        &self.study.setup.receivers[self.index]
    }
    fn grid(&self) -> Option<&GridShape> {
        self.setup().grid.as_ref()
    }
    fn planar(&self) -> bool {
        self.setup().quantity == lampyr::lighting::Quantity::Planar
    }
}

#[pymethods]
impl PyReceiverReport {
    #[getter]
    fn name(&self) -> String {
        self.result().name.clone()
    }
    /// "grid", "mesh" or "sphere".
    #[getter]
    fn kind(&self) -> String {
        format!("{:?}", self.result().kind).to_lowercase()
    }
    /// What the points measure: "planar", "vertical", "cylindrical" or "semi-cylindrical".
    #[getter]
    fn quantity(&self) -> &'static str {
        self.setup().quantity.name()
    }
    /// The horizontal unit direction a vertical or semi-cylindrical quantity faces (else None).
    #[getter]
    fn facing(&self) -> Option<[f64; 3]> {
        self.setup().quantity.facing().map(|f| f.to_array())
    }
    /// Measuring points, (N, 3) m.
    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_array(py, &self.setup().points)
    }
    /// Unit normals of the measured side, (N, 3).
    #[getter]
    fn normals<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_array(py, &self.setup().normals)
    }
    /// Area each point stands for, (N,) m².
    #[getter]
    fn areas_m2<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.result().areas)
    }
    /// Illuminance at each point, (N,) lx.
    #[getter]
    fn illuminance_lx<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.result().illuminance)
    }
    /// Smallest illuminance, lx.
    #[getter]
    fn min_lx(&self) -> f64 {
        self.result().min
    }
    /// Area-weighted mean illuminance Σ E A / Σ A, lx.
    #[getter]
    fn mean_lx(&self) -> f64 {
        self.result().mean
    }
    /// Largest illuminance, lx.
    #[getter]
    fn max_lx(&self) -> f64 {
        self.result().max
    }
    /// Uniformity U0 = E_min / E_mean.
    #[getter]
    fn uniformity(&self) -> f64 {
        self.result().uniformity
    }
    /// The largest and the mean estimated relative error of the direct light over the points,
    /// as a pair; None where the method does not estimate it.
    #[getter]
    fn estimated_error(&self) -> Option<(f64, f64)> {
        self.result().direct_light_error()
    }
    /// What the receiver must reach (the scene file's `requirement`), checked as report.json gives
    /// it: a dict with `pass` and, per figure asked for (`maintained_lx`, `uniformity`), its
    /// `required`, `achieved` (Ē_m = MF × Ē; U0), `margin` and `pass`; None where nothing is asked.
    #[getter]
    fn requirement<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        let Some(req) = &self.setup().requirement else { return Ok(None) };
        let mf = self.study.setup.analysis.maintenance_factor;
        let checks = lampyr_study::study::requirement::checks(req, self.result(), mf, self.study.setup.radiometric);
        let text = lampyr_study::study::requirement::to_json(&checks).to_string();
        py.import("json")?.call_method1("loads", (text,)).map(Some)
    }
    /// Flux received, Σ E A, lm (None where the points measure other than their plane's
    /// illuminance: a cylindrical or vertical quantity receives no flux of the receiver's area).
    #[getter]
    fn flux_lm(&self) -> Option<f64> {
        self.planar().then_some(self.result().flux)
    }
    /// Flux received over the flux the lamp and the point sources emit (None as for `flux_lm`).
    #[getter]
    fn utilisation(&self) -> Option<f64> {
        self.planar().then_some(self.result().utilisation)
    }
    /// (nx, ny) cells of a grid receiver (None for others).
    #[getter]
    fn grid_shape(&self) -> Option<(usize, usize)> {
        self.grid().map(|g| (g.nx, g.ny))
    }
    /// A grid's illuminance as an (ny, nx) array, lx: `grid_lx[j, i]` at cell (i, j), i along
    /// u_axis and j along v_axis (None for other receivers).
    #[getter]
    fn grid_lx<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        let g = self.grid()?;
        PyArray1::from_slice(py, &self.result().illuminance).reshape([g.ny, g.nx]).ok()
    }
    /// A grid's cell centres along u_axis and along v_axis from its centre, m: (u (nx,), v (ny,)).
    #[getter]
    #[allow(clippy::type_complexity)]
    fn grid_uv_m<'py>(&self, py: Python<'py>) -> Option<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>)> {
        let g = self.grid()?;
        let axis =
            |n: usize, size: f64| -> Vec<f64> { (0..n).map(|i| ((i as f64 + 0.5) / n as f64 - 0.5) * size).collect() };
        Some((PyArray1::from_vec(py, axis(g.nx, g.size_m[0])), PyArray1::from_vec(py, axis(g.ny, g.size_m[1]))))
    }
    /// A grid's frame: dict of centre_m, u_axis, v_axis, normal and size_m (None for others).
    #[getter]
    fn grid_frame<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(g) = self.grid() else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        d.set_item("centre_m", g.centre.to_array())?;
        d.set_item("u_axis", g.u_axis.to_array())?;
        d.set_item("v_axis", g.v_axis.to_array())?;
        d.set_item("normal", g.normal().to_array())?;
        d.set_item("size_m", g.size_m)?;
        Ok(Some(d))
    }
    /// A grid as a person facing its measured side sees it (the study's pictures): dict of lx, an
    /// (ny', nx') array with row 0 at the bottom; x_m (nx',) and y_m (ny',), the cell centres in
    /// room coordinates along the picture's right and up; x_label and y_label ("y (m)");
    /// x_reversed and y_reversed (the named coordinate falls to the right or upward); seen_from;
    /// caption (what light the map holds, and seen_from).
    /// None for other receivers.
    #[getter]
    fn grid_view<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(g) = self.grid() else {
            return Ok(None);
        };
        let view = lampyr_study::study::grid_view::GridView::of(g);
        let [x0, x1, y0, y1] = view.extent_m;
        // Picture coordinates, then the named coordinate: minus them where reversed.
        let centres = |low: f64, high: f64, n: usize, reversed: bool| -> Vec<f64> {
            let sign = if reversed { -1.0 } else { 1.0 };
            (0..n).map(|i| sign * (low + (i as f64 + 0.5) * (high - low) / n as f64)).collect()
        };
        let d = PyDict::new(py);
        let values = view.reorder(&self.result().illuminance);
        d.set_item("lx", PyArray1::from_vec(py, values).reshape([view.ny, view.nx])?)?;
        d.set_item("x_m", PyArray1::from_vec(py, centres(x0, x1, view.nx, view.reversed[0])))?;
        d.set_item("y_m", PyArray1::from_vec(py, centres(y0, y1, view.ny, view.reversed[1])))?;
        d.set_item("x_label", &view.labels[0])?;
        d.set_item("y_label", &view.labels[1])?;
        d.set_item("x_reversed", view.reversed[0])?;
        d.set_item("y_reversed", view.reversed[1])?;
        d.set_item("seen_from", &view.seen_from)?;
        d.set_item("caption", view.caption(self.result().direct.is_some()))?;
        Ok(Some(d))
    }
    /// With interreflection (`[radiosity]`): the direct light alone at each point, (N,) lx (the
    /// other figures are direct plus the light of every surface); None without.
    #[getter]
    fn direct_lx<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.result().direct.as_ref().map(|d| PyArray1::from_slice(py, &d.illuminance))
    }
    /// With interreflection: the area-weighted mean of the direct light alone, lx; None without.
    #[getter]
    fn direct_mean_lx(&self) -> Option<f64> {
        self.result().direct.as_ref().map(|d| d.mean)
    }
    /// With interreflection: the uniformity of the direct light alone; None without.
    #[getter]
    fn direct_uniformity(&self) -> Option<f64> {
        self.result().direct.as_ref().map(|d| d.uniformity)
    }
    /// The receiver's mesh (mesh and sphere receivers; None for grids).
    #[getter]
    fn mesh(&self) -> Option<PyMesh> {
        self.setup().mesh.clone().map(|inner| PyMesh { inner })
    }
    fn __repr__(&self) -> String {
        let r = self.result();
        format!(
            "ReceiverReport({:?}, {} points, min {:.3} / mean {:.3} / max {:.3} lx, U0 {:.4}, {:.3} lm)",
            r.name,
            r.illuminance.len(),
            r.min,
            r.mean,
            r.max,
            r.uniformity,
            r.flux
        )
    }
}

/// Everything a study found (`lampyr.run`).
#[pyclass(name = "Report", module = "lampyr", frozen)]
pub struct PyReport {
    study: Arc<Study>,
    files: Vec<String>,
}

impl PyReport {
    fn section<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
        if self.study.interreflection.is_none() {
            return Ok(None);
        }
        let text = report(&self.study, &self.files)[key].to_string();
        py.import("json")?.call_method1("loads", (text,)).map(Some)
    }
}

/// Names, values and areas of every patch: (names (P,), values (P,), areas (P,)).
type PatchValues<'py> = (Vec<String>, Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

#[pymethods]
impl PyReport {
    /// The lamp (None when no surface emits).
    #[getter]
    fn lamp(&self) -> Option<PyLampReport> {
        self.study.lamp.as_ref().map(|_| PyLampReport { study: self.study.clone() })
    }
    /// The lamp's intensity distribution I(C, γ), cd (None when not computed).
    #[getter]
    fn intensity(&self) -> Option<PyDistribution> {
        self.study.intensity.as_ref().map(|i| PyDistribution::wrap(i.distribution.clone()))
    }
    /// ∮ I dω of the intensity distribution, lm (None when not computed).
    #[getter]
    fn intensity_flux_lm(&self) -> Option<f64> {
        self.study.intensity.as_ref().map(|i| i.flux)
    }
    /// Near field against far field (None when not computed).
    #[getter]
    fn photometric_distance(&self) -> Option<PyPhotometricDistance> {
        self.study.distance.clone().map(|inner| PyPhotometricDistance { inner })
    }
    /// The receivers, in scene order.
    #[getter]
    fn receivers(&self) -> Vec<PyReceiverReport> {
        (0..self.study.receivers.len()).map(|index| PyReceiverReport { study: self.study.clone(), index }).collect()
    }
    /// The receiver called `name`.
    fn receiver(&self, py: Python<'_>, name: &str) -> PyResult<PyReceiverReport> {
        let names: Vec<&str> = self.study.receivers.iter().map(|r| r.name.as_str()).collect();
        match names.iter().position(|n| *n == name) {
            Some(index) => Ok(PyReceiverReport { study: self.study.clone(), index }),
            None => Err(errors::parameter(py, format!("no receiver named {name:?} (receivers: {names:?})"))),
        }
    }
    /// Flux of the point sources, ∮ I dω, lm.
    #[getter]
    fn point_source_flux_lm(&self) -> f64 {
        self.study.point_source_flux
    }
    /// Whether the numbers are radiometric (W, W/m², W/sr in the places of lm, lx, cd).
    #[getter]
    fn radiometric(&self) -> bool {
        self.study.setup.radiometric
    }
    /// The illuminance method and its resolution.
    #[getter]
    fn method(&self) -> (String, usize) {
        (self.study.params.method.name().to_string(), self.study.params.resolution)
    }
    /// Seconds each stage took.
    #[getter]
    fn timings_s<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, seconds) in &self.study.timings {
            d.set_item(name, seconds)?;
        }
        Ok(d)
    }
    /// The files written into the output folder (empty when none was given).
    #[getter]
    fn files(&self) -> Vec<String> {
        self.files.clone()
    }
    /// The observers' glare ratings (`[[observer]]`), as in report.json: a list of dicts with
    /// name, position_m, line_of_sight, ugr (None where no luminaire is seen),
    /// background_luminance_cd_m2, background_from ("given", "radiosity" or "room flux transfer
    /// (CIE 190)") and luminaires_seen (each one's name, luminance_cd_m2, solid_angle_sr,
    /// position_index and share of the sum, the largest first); empty without observers.
    #[getter]
    fn observers<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let section = report(&self.study, &self.files).get("observers").cloned().unwrap_or(serde_json::json!([]));
        py.import("json")?.call_method1("loads", (section.to_string(),))
    }
    /// The report as `lampyr run` writes it into report.json, as a dict.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = report(&self.study, &self.files).to_string();
        py.import("json")?.call_method1("loads", (text,))
    }
    /// With interreflection (`[radiosity]`): the energy balance as in report.json, a dict with
    /// emitted_lm, absorbed_lm, escaped_lm, unshot_lm, balance_relative_error and per surface its
    /// fluxes and mean illuminance; None without.
    #[getter]
    fn energy<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.section(py, "energy")
    }
    /// With interreflection: the solve (solver, residual, iterations, converged, memory, timings), a
    /// dict; None without.
    #[getter]
    fn radiosity<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.section(py, "radiosity")
    }
    /// With interreflection: the radiosity B (lm/m²) of every patch's front side, with the patch's
    /// surface name and area (m²), as (names (P,), B (P,), area (P,)); None without.
    fn patch_radiosity<'py>(&self, py: Python<'py>) -> Option<PatchValues<'py>> {
        let inter = self.study.interreflection.as_ref()?;
        let system = &inter.system;
        let names = system.patch_surfaces().iter().map(|&s| system.surfaces()[s as usize].name.clone()).collect();
        let b: Vec<f64> = inter.solution.radiosity.iter().step_by(2).copied().collect();
        Some((names, PyArray1::from_vec(py, b), PyArray1::from_slice(py, system.patch_areas())))
    }
    /// Writes the files of `lampyr run --out` into `folder` (created if missing); returns their names.
    fn write(&self, py: Python<'_>, folder: PathBuf) -> PyResult<Vec<String>> {
        let study = self.study.clone();
        errors::detached(py, move || write_outputs(&study, &folder))
    }
    fn __repr__(&self) -> String {
        let source =
            self.study.setup.source.as_ref().map_or("built-in default scene".to_string(), |p| p.display().to_string());
        format!("Report({source:?}: {} receivers)", self.study.receivers.len())
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyReport>()?;
    m.add_class::<PyLampReport>()?;
    m.add_class::<PyReceiverReport>()?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    Ok(())
}
