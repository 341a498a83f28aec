//! Engine errors become the exception classes of `lampyr.errors` (pure Python, so that each can
//! also subclass `ValueError` or `OSError`): one class a kind, with the engine's message.

use pyo3::exceptions::PyRuntimeError;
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
        lampyr::Error::InvalidParameter(_) => raise(py, "ParameterError", message),
        lampyr::Error::Photometry { .. } => raise(py, "PhotometryError", message),
        lampyr::Error::Scene { .. } => raise(py, "SceneError", message),
        lampyr::Error::Cancelled => pyo3::exceptions::PyKeyboardInterrupt::new_err(message),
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
