//! Array-likes in (lists, tuples, numpy arrays of any numeric dtype), checked with messages that
//! name the argument and its shape.

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::errors;
use lampyr::geometry::DVec3;

/// `obj` as a float64 numpy array.
fn as_float<'py>(py: Python<'py>, obj: &Bound<'py, PyAny>, name: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("numpy")?
        .call_method1("asarray", (obj, "float64"))
        .map_err(|e| errors::parameter(py, format!("{name} must be an array of numbers: {e}")))
}

/// A 2-D array: (rows, columns, values row by row).
pub fn array_2d(py: Python<'_>, obj: &Bound<'_, PyAny>, name: &str) -> PyResult<(usize, usize, Vec<f64>)> {
    let a = as_float(py, obj, name)?;
    let shape: Vec<usize> = a.getattr("shape")?.extract()?;
    let a = a
        .cast_into::<PyArray2<f64>>()
        .map_err(|_| errors::parameter(py, format!("{name} must be a 2-dimensional array, got shape {shape:?}")))?;
    let view = a.readonly();
    let view = view.as_array();
    Ok((view.nrows(), view.ncols(), view.iter().copied().collect()))
}

/// A 1-D array of `len` values (any length when `len` is None).
pub fn array_1d(py: Python<'_>, obj: &Bound<'_, PyAny>, name: &str, len: Option<usize>) -> PyResult<Vec<f64>> {
    let a = as_float(py, obj, name)?;
    let shape: Vec<usize> = a.getattr("shape")?.extract()?;
    let a = a
        .cast_into::<PyArray1<f64>>()
        .map_err(|_| errors::parameter(py, format!("{name} must be a 1-dimensional array, got shape {shape:?}")))?;
    if let Some(n) = len {
        if a.len() != n {
            return Err(errors::parameter(
                py,
                format!("{name} must hold {n} values (one a triangle), got {}", a.len()),
            ));
        }
    }
    let values: Vec<f64> = a.readonly().as_array().iter().copied().collect();
    if let Some((k, v)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(errors::parameter(py, format!("{name}[{k}] is not finite: {v}")));
    }
    Ok(values)
}

/// An (N, 3) array of finite vectors; a single vector of shape (3,) is taken as N = 1.
pub fn vectors(py: Python<'_>, obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<DVec3>> {
    let a = as_float(py, obj, name)?;
    let shape: Vec<usize> = a.getattr("shape")?.extract()?;
    let a = if shape == [3] { a.call_method1("reshape", ((1usize, 3usize),))? } else { a };
    let (rows, cols, flat) = array_2d(py, &a, name)?;
    if cols != 3 {
        return Err(errors::parameter(py, format!("{name} must be an (N, 3) array, got shape {shape:?}")));
    }
    let out: Vec<DVec3> = (0..rows).map(|i| DVec3::new(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2])).collect();
    if let Some((i, v)) = out.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(errors::parameter(py, format!("{name}[{i}] is not finite: {v}")));
    }
    Ok(out)
}

/// Points and unit normals, (N, 3) each, paired; normals must be non-zero.
pub fn points_and_normals(
    py: Python<'_>,
    points: &Bound<'_, PyAny>,
    normals: &Bound<'_, PyAny>,
) -> PyResult<Vec<(DVec3, DVec3)>> {
    let p = vectors(py, points, "points")?;
    let n = vectors(py, normals, "normals")?;
    // One normal for every point.
    let n = if n.len() == 1 && p.len() != 1 { vec![n[0]; p.len()] } else { n };
    if p.len() != n.len() {
        return Err(errors::parameter(
            py,
            format!("points and normals must have the same length, got {} and {}", p.len(), n.len()),
        ));
    }
    if let Some(i) = n.iter().position(|v| *v == DVec3::ZERO) {
        return Err(errors::parameter(py, format!("normals[{i}] is zero")));
    }
    Ok(p.into_iter().zip(n.into_iter().map(DVec3::normalize)).collect())
}

/// An (N, 3) float64 array of vectors.
pub fn to_array<'py>(py: Python<'py>, v: &[DVec3]) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = v.iter().flat_map(|v| v.to_array()).collect();
    PyArray1::from_vec(py, flat).reshape([v.len(), 3]).expect("N × 3")
}
