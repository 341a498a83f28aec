//! Engine errors become the exception classes of `lampyr.errors` (pure Python, so that each can
//! also subclass `ValueError`, `OSError` or `RuntimeError`): one class a kind, with the engine's
//! message. A panic in the engine is caught here and raised as `InternalError`, never as pyo3's
//! `PanicException` (which is not an `Exception`).

use std::any::Any;
use std::panic::{catch_unwind, AssertUnwindSafe};

use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError};
use pyo3::prelude::*;

fn raise(py: Python<'_>, class: &str, message: String) -> PyErr {
    let made = py.import("lampyr.errors").and_then(|m| m.getattr(class)).and_then(|c| c.call1((message.clone(),)));
    match made {
        Ok(value) => PyErr::from_value(value),
        Err(_) => PyRuntimeError::new_err(message),
    }
}

/// Converts an engine error into the matching Python exception.
pub fn to_py(py: Python<'_>, e: lampyr::Error) -> PyErr {
    let message = e.to_string();
    match e {
        lampyr::Error::Io { .. } => raise(py, "FileError", message),
        lampyr::Error::Mesh { .. } | lampyr::Error::UnsupportedFormat { .. } => raise(py, "MeshError", message),
        lampyr::Error::Solver(_) => raise(py, "SolverError", message),
        lampyr::Error::Device(_) => raise(py, "DeviceError", message),
        lampyr::Error::InvalidParameter(_) => raise(py, "ParameterError", message),
        lampyr::Error::Photometry { .. } => raise(py, "PhotometryError", message),
        lampyr::Error::Scene { .. } => raise(py, "SceneError", message),
        lampyr::Error::Cancelled => PyKeyboardInterrupt::new_err(message),
    }
}

/// A parameter error raised by the binding itself.
pub fn parameter(py: Python<'_>, message: impl Into<String>) -> PyErr {
    raise(py, "ParameterError", message.into())
}

/// A mesh error raised by the binding itself.
pub fn mesh(py: Python<'_>, message: impl Into<String>) -> PyErr {
    raise(py, "MeshError", message.into())
}

/// The text of a panic's payload.
fn panic_text(payload: &(dyn Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string())
}

/// The `InternalError` for a caught panic.
pub fn internal(py: Python<'_>, payload: &(dyn Any + Send)) -> PyErr {
    raise(py, "InternalError", format!("internal error in the lampyr engine (a bug): {}", panic_text(payload)))
}

/// An engine call's outcome: its result, or the payload of the panic it raised.
pub type Caught<T> = std::result::Result<lampyr::Result<T>, Box<dyn Any + Send>>;

/// Runs `f`, catching a panic.
pub fn catch<T>(f: impl FnOnce() -> lampyr::Result<T>) -> Caught<T> {
    catch_unwind(AssertUnwindSafe(f))
}

/// The Python result of a caught engine call.
pub fn settle<T>(py: Python<'_>, caught: Caught<T>) -> PyResult<T> {
    match caught {
        Ok(Ok(value)) => Ok(value),
        Ok(Err(e)) => Err(to_py(py, e)),
        Err(payload) => Err(internal(py, payload.as_ref())),
    }
}

/// Runs a short engine call without the GIL, catching panics and converting errors.
pub fn detached<T: Send>(py: Python<'_>, f: impl FnOnce() -> lampyr::Result<T> + Send) -> PyResult<T> {
    let caught = py.detach(|| catch(f));
    settle(py, caught)
}
