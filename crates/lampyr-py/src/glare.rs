//! Glare: a luminaire's UGR table (CIE 190) from its photometric file.

use std::path::PathBuf;

use numpy::PyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors;
use lampyr::glare::{read_glare_luminaire, ugr_table as table_of, UgrTable, STANDARD_ROOMS};

/// The UGR table (CIE 190) of the luminaire of an .ies or .ldt file (which must give its luminous
/// area), the luminaires every `spacing_to_height` × H (0.25 for catalogues), as `lampyr ugr`
/// computes it. Returns a dict: `values` (19, 10) ndarray of UGR (NaN where no luminaire is
/// seen): one row per standard room, five columns crosswise then five endwise for the
/// reflectances 70/50/20, 70/30/20, 50/50/20, 50/30/20, 30/30/20 (ceiling/walls/floor, %);
/// `rooms` [(X/H, Y/H)] (X across the line of sight); `columns`; `flux_lm` (the luminaire's);
/// `spacing_to_height`; `luminaire` (the file's name for it).
#[pyfunction]
#[pyo3(signature = (path, spacing_to_height = 0.25))]
pub fn ugr_table<'py>(py: Python<'py>, path: PathBuf, spacing_to_height: f64) -> PyResult<Bound<'py, PyDict>> {
    if !(spacing_to_height.is_finite() && spacing_to_height > 0.0) {
        return Err(errors::parameter(
            py,
            format!("spacing_to_height must be a positive number, got {spacing_to_height:?}"),
        ));
    }
    let (file, table) = errors::detached(py, move || {
        let (file, shape) = read_glare_luminaire(&path)?;
        let table = table_of(&file.distribution, shape, spacing_to_height)?;
        Ok((file, table))
    })?;
    let rows: Vec<Vec<f64>> = table.rows.iter().map(|r| r.iter().map(|v| v.unwrap_or(f64::NAN)).collect()).collect();
    let d = PyDict::new(py);
    d.set_item("values", PyArray2::from_vec2(py, &rows)?)?;
    d.set_item("rooms", STANDARD_ROOMS.iter().map(|r| (r.across, r.along)).collect::<Vec<_>>())?;
    d.set_item("columns", UgrTable::column_names())?;
    d.set_item("flux_lm", file.distribution.total_flux())?;
    d.set_item("spacing_to_height", table.spacing_to_height)?;
    d.set_item("luminaire", file.name)?;
    Ok(d)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(ugr_table, m)?)?;
    Ok(())
}
