//! Python bindings of lampyr: a thin layer over the engine, numpy arrays in and out. One file a
//! module of the engine; heavy calls release the GIL and can be interrupted (`progress`); engine
//! errors become exception classes by kind, and no panic reaches Python.

use pyo3::prelude::*;

mod arrays;
mod errors;
mod formfactor;
mod glare;
mod lamp;
mod lighting;
mod mesh;
mod photometry;
mod progress;
mod rayfile;
mod render;
mod scene;
mod study;
mod sweep;

/// For the test suite: panics on the worker thread of a long call (`in_worker`) or in a short
/// call, to show that a panic becomes `lampyr.InternalError` and never reaches Python as one.
#[pyfunction]
#[pyo3(signature = (in_worker = true))]
fn _panic_for_tests(py: Python<'_>, in_worker: bool) -> PyResult<()> {
    if in_worker {
        progress::run(py, None, "test", 0, |_| -> lampyr::Result<()> { panic!("a deliberate panic on the worker") })
    } else {
        errors::detached(py, || -> lampyr::Result<()> { panic!("a deliberate panic in a short call") })
    }
}

/// The native part of the `lampyr` Python package.
#[pymodule]
fn _lampyr(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    mesh::register(m)?;
    formfactor::register(m)?;
    glare::register(m)?;
    lamp::register(m)?;
    lighting::register(m)?;
    photometry::register(m)?;
    rayfile::register(m)?;
    render::register(m)?;
    scene::register(m)?;
    study::register(m)?;
    sweep::register(m)?;
    m.add_function(wrap_pyfunction!(_panic_for_tests, m)?)?;
    Ok(())
}
