//! The pictures' colour map, so that `lampyr.plot` colours a result as the command line's
//! pictures and the report do.

use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;

/// The colour map of lampyr's pictures: a (256, 3) array of sRGB colours, 0 to 255, from the low
/// end to the high end (`lampyr.plot.colormap()` makes it a matplotlib colour map).
#[pyfunction]
fn colour_map_table(py: Python<'_>) -> Bound<'_, PyArray2<u8>> {
    let table = lampyr::render::colormap::table();
    let flat: Vec<u8> = table.iter().flatten().copied().collect();
    PyArray1::from_vec(py, flat).reshape([table.len(), 3]).expect("256 × 3")
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(colour_map_table, m)?)?;
    Ok(())
}
