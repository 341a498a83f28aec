//! Design studies for `lampyr.sweep` and `lampyr.batch` (the pure-Python layer in `sweep.py`): a
//! study file or a list of scene files expanded into variants of plain text, one variant run into
//! its folder (what a Dask task calls), the table made from the folders, and the local run on
//! every core.

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::{errors, progress};
use lampyr_study::sweep::table::read_rows;
use lampyr_study::sweep::variant::remove_stale_variants;
use lampyr_study::sweep::{run_job, run_local, write_table, Job, Plan, Row};

/// The variants of a study: `keys`, the varied keys, and `jobs`, one dict a variant with `index`,
/// `id` (its folder's name), `values` (one string a key), `scene_text` and `scene_path`.
#[pyclass(name = "SweepPlan", module = "lampyr", frozen)]
pub struct PyPlan {
    plan: Plan,
}

#[pymethods]
impl PyPlan {
    #[getter]
    fn keys(&self) -> Vec<String> {
        self.plan.keys.clone()
    }

    #[getter]
    fn jobs<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.plan
            .jobs
            .iter()
            .map(|j| {
                let d = PyDict::new(py);
                d.set_item("index", j.index)?;
                d.set_item("id", &j.id)?;
                d.set_item("values", j.values.clone())?;
                d.set_item("scene_text", &j.scene_text)?;
                d.set_item("scene_path", j.scene_path.to_string_lossy().into_owned())?;
                Ok(d)
            })
            .collect()
    }

    /// The indices of the variants not done under `out` (no folder with a summary there).
    fn missing(&self, py: Python<'_>, out: PathBuf) -> PyResult<Vec<usize>> {
        let rows = errors::detached(py, || read_rows(&self.plan, &out))?;
        Ok(rows.iter().enumerate().filter(|(_, r)| r.is_none()).map(|(i, _)| i).collect())
    }

    fn __len__(&self) -> usize {
        self.plan.jobs.len()
    }

    fn __repr__(&self) -> String {
        format!("SweepPlan({} variants of {})", self.plan.jobs.len(), self.plan.keys.join(" × "))
    }
}

fn row_json(row: &Row) -> String {
    serde_json::to_string(row).unwrap_or_default()
}

/// The plan of the study file at `path`, checked: an unknown key, a key that does not apply, an
/// empty range raise `SceneError` naming the study file's line.
#[pyfunction]
fn read_sweep(py: Python<'_>, path: PathBuf) -> PyResult<PyPlan> {
    errors::detached(py, || Plan::read(&path)).map(|plan| PyPlan { plan })
}

/// The plan of a batch of scene files, each read and checked.
#[pyfunction]
fn batch_plan(py: Python<'_>, paths: Vec<PathBuf>) -> PyResult<PyPlan> {
    errors::detached(py, || Plan::batch(&paths)).map(|plan| PyPlan { plan })
}

/// Runs one variant, its scene given as text (read as `scene_path`), into its folder under `out`
/// unless it is there; returns (its row as JSON, whether it ran now). A failing scene is recorded
/// in the row; only an unwritable folder or Ctrl-C raise. `threads`, where given, is how many
/// threads its parallel stages take (a Dask task takes its share of the host's cores); else every
/// core.
#[pyfunction]
#[pyo3(signature = (scene_text, scene_path, keys, values, out, threads = None))]
fn run_variant(
    py: Python<'_>,
    scene_text: String,
    scene_path: PathBuf,
    keys: Vec<String>,
    values: Vec<String>,
    out: PathBuf,
    threads: Option<usize>,
) -> PyResult<(String, bool)> {
    if keys.len() != values.len() {
        return Err(errors::parameter(py, format!("{} keys but {} values", keys.len(), values.len())));
    }
    if threads == Some(0) {
        return Err(errors::parameter(py, "threads must be at least 1"));
    }
    let job = Job::new(0, values, scene_text, scene_path);
    let progress: Option<&Bound<'_, PyAny>> = None;
    let (row, ran) = progress::run(py, progress, "variant", 0, |monitor| match threads {
        None => run_job(&job, &keys, &out, monitor),
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| lampyr::Error::InvalidParameter(format!("cannot start {n} threads: {e}")))?
            .install(|| run_job(&job, &keys, &out, monitor)),
    })?;
    Ok((row_json(&row), ran))
}

/// Writes `sweep.csv` and the plots of `plan` into `out` from the variants' folders; returns a
/// dict with `files` (those written) and `rows` (one JSON string a variant that is done).
#[pyfunction]
fn write_sweep_table<'py>(py: Python<'py>, plan: &PyPlan, out: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    let (files, rows) = errors::detached(py, || write_table(&plan.plan, &out))?;
    table_dict(py, files, rows.iter().flatten())
}

/// The files and rows of a table, as the Python layer takes them.
fn table_dict<'py, 'a>(
    py: Python<'py>,
    files: Vec<String>,
    rows: impl Iterator<Item = &'a Row>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("files", files)?;
    d.set_item("rows", rows.map(row_json).collect::<Vec<_>>())?;
    Ok(d)
}

/// Removes the half-written variant folders that killed processes left under `out`; returns how
/// many. Call it before a sweep starts.
#[pyfunction]
fn remove_stale_sweep_variants(py: Python<'_>, out: PathBuf) -> PyResult<usize> {
    errors::detached(py, || remove_stale_variants(&out))
}

/// Runs every variant of `plan` not done under `out` on this machine, then the table; returns
/// the dict of [`write_sweep_table`] with `ran`, the variants run now.
#[pyfunction]
#[pyo3(signature = (plan, out, progress = None))]
fn sweep_local<'py>(
    py: Python<'py>,
    plan: &PyPlan,
    out: PathBuf,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let outcome = progress::run(py, progress.as_ref(), "variants", 0, |monitor| run_local(&plan.plan, &out, monitor))?;
    let d = table_dict(py, outcome.files, outcome.rows.iter())?;
    d.set_item("ran", outcome.ran)?;
    Ok(d)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPlan>()?;
    m.add_function(wrap_pyfunction!(read_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(batch_plan, m)?)?;
    m.add_function(wrap_pyfunction!(run_variant, m)?)?;
    m.add_function(wrap_pyfunction!(write_sweep_table, m)?)?;
    m.add_function(wrap_pyfunction!(remove_stale_sweep_variants, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_local, m)?)?;
    Ok(())
}
