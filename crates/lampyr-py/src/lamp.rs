//! `lampyr.Lamp` and the lamp functions: the parametric lamps of `lampyr lamp` (spiral and U-tube
//! CFLs, straight tubes, a globe, with their housing), with the same presets, defaults and option
//! names (lengths in millimetres, as on the command line and in scene files), as meshes in metres.

use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors;
use crate::mesh::PyMesh;
use lampyr::lamp::{
    check, Along, Base, Lamp, LampKind, LampOptions, LampSpec, Resolution, SpiralCfl, StraightTube, UTubeCfl,
};

/// A Python value of a lamp option as JSON, for the engine's [`LampOptions`]; `None` for `None`.
fn json_of(key: &str, value: &Bound<'_, PyAny>) -> PyResult<Option<serde_json::Value>> {
    use pyo3::types::{PyBool, PyFloat, PyInt, PyString};
    use serde_json::Value;
    Ok(Some(if value.is_none() {
        return Ok(None);
    } else if value.is_instance_of::<PyBool>() {
        Value::Bool(value.extract()?)
    } else if value.is_instance_of::<PyInt>() {
        Value::from(value.extract::<i64>()?)
    } else if value.is_instance_of::<PyFloat>() {
        Value::from(value.extract::<f64>()?)
    } else if value.is_instance_of::<PyString>() {
        Value::String(value.extract()?)
    } else {
        let kind = value.get_type().name()?;
        return Err(pyo3::exceptions::PyTypeError::new_err(format!(
            "{key} must be a number, a bool or a str, not {kind}"
        )));
    }))
}

/// The lamp's specification from the keywords of `Lamp(...)`: every key must be an option of
/// [`LampOptions`] (else `TypeError`, as for any unknown keyword); each value is read alone first,
/// so that a wrong one is named.
fn spec_of(
    kind: &str,
    preset: Option<String>,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<lampyr::Result<LampSpec>> {
    let mut map = serde_json::Map::new();
    if let Some(preset) = preset {
        map.insert("preset".into(), preset.into());
    }
    for (key, value) in options.into_iter().flat_map(|d| d.iter()) {
        let key: String = key.extract()?;
        if key == "preset" || !LampOptions::keys().contains(&key.as_str()) {
            return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                "Lamp() got an unexpected keyword argument '{key}'"
            )));
        }
        if let Some(value) = json_of(&key, &value)? {
            map.insert(key, value);
        }
    }
    Ok((|| {
        let kind: LampKind = kind.parse()?;
        for (key, value) in &map {
            let one = serde_json::Value::Object([(key.clone(), value.clone())].into_iter().collect());
            serde_json::from_value::<LampOptions>(one).map_err(|e| bad(key, e))?;
        }
        let options = serde_json::from_value(serde_json::Value::Object(map)).map_err(|e| bad("lamp options", e))?;
        Ok(LampSpec { kind, options })
    })())
}

/// A lamp option the engine cannot read.
fn bad(key: &str, e: serde_json::Error) -> lampyr::Error {
    let message = e.to_string();
    // The engine's own messages name the option already ("winding must be ...").
    if message.starts_with(key) {
        lampyr::Error::InvalidParameter(message)
    } else {
        lampyr::Error::InvalidParameter(format!("{key}: {message}"))
    }
}

/// A parametric lamp standing on z = 0 with its axis along +z (a straight tube lies along x,
/// centred on the origin). Lengths of the options in mm, of the mesh in m. Objects: "tube" (or
/// "globe"), the emitter; "tube-ends"; "base", the housing and screw cap.
#[pyclass(name = "Lamp", module = "lampyr", frozen)]
pub struct PyLamp {
    pub inner: Lamp,
    preset: Option<String>,
}

#[pymethods]
impl PyLamp {
    /// A lamp of `kind` ("spiral", "u-tube", "straight", "globe"): the preset (or the kind's
    /// default: spiral 23W, u-tube 3U-15W, straight T8-36W, a 60 mm globe) with every option given
    /// replacing its parameter, exactly as `lampyr lamp KIND --preset P --OPTION-mm V` does.
    #[new]
    #[pyo3(signature = (kind, preset = None, **options))]
    fn new(py: Python<'_>, kind: &str, preset: Option<String>, options: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let spec = spec_of(kind, preset.clone(), options)?;
        let lamp = errors::settle(
            py,
            errors::catch(|| {
                let lamp = spec?.lamp()?;
                lamp.validate()?;
                Ok(lamp)
            }),
        )?;
        Ok(PyLamp { inner: lamp, preset })
    }

    /// The preset names of `kind`.
    #[staticmethod]
    fn presets(py: Python<'_>, kind: &str) -> PyResult<Vec<String>> {
        let kind = kind.parse::<LampKind>().map_err(|e| errors::to_py(py, e))?;
        let names: Vec<&str> = match kind {
            LampKind::Spiral => SpiralCfl::presets().into_iter().map(|p| p.0).collect(),
            LampKind::UTube => UTubeCfl::presets().into_iter().map(|p| p.0).collect(),
            LampKind::Straight => StraightTube::presets().into_iter().map(|p| p.0).collect(),
            LampKind::Globe => Vec::new(),
        };
        Ok(names.into_iter().map(String::from).collect())
    }

    /// The closed, outward mesh, m.
    fn mesh(&self, py: Python<'_>) -> PyResult<PyMesh> {
        let lamp = self.inner.clone();
        let mesh = errors::detached(py, move || lamp.mesh())?;
        Ok(PyMesh { inner: mesh })
    }

    /// "spiral", "u-tube", "straight" or "globe".
    #[getter]
    fn kind(&self) -> &'static str {
        self.inner.kind()
    }

    /// The preset the lamp started from (None: the kind's default).
    #[getter]
    fn preset(&self) -> Option<String> {
        self.preset.clone()
    }

    /// The object of the mesh that emits: "globe" for a globe, else "tube".
    #[getter]
    fn emitter_object(&self) -> &'static str {
        self.inner.emitting_object()
    }

    /// Emitting area of the exact (not discretised) shape, m²: 2π r L for a tube of radius r
    /// round a centre-line of length L, 4π R² for a globe.
    #[getter]
    fn emitter_area_m2(&self) -> f64 {
        self.inner.emitter_area_m2()
    }

    /// Rated flux of the preset, lm (None for a custom lamp).
    #[getter]
    fn nominal_flux_lm(&self) -> Option<f64> {
        self.inner.nominal_flux_lm()
    }

    /// The lamp's parameters, lengths in mm (the option names), with its base (None without one).
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let mm = |v: f64| v * 1e3;
        let base = |d: &Bound<'py, PyDict>, base: &Option<Base>| -> PyResult<()> {
            match base {
                Some(b) => {
                    let inner = PyDict::new(py);
                    inner.set_item("top_diameter_mm", b.top_diameter.map(mm))?;
                    inner.set_item("housing_height_mm", mm(b.housing_height))?;
                    inner.set_item("neck_diameter_mm", mm(b.neck_diameter))?;
                    inner.set_item("cap_diameter_mm", mm(b.cap_diameter))?;
                    inner.set_item("cap_length_mm", mm(b.cap_length))?;
                    inner.set_item("gap_mm", mm(b.gap))?;
                    d.set_item("base", inner)
                }
                None => d.set_item("base", py.None()),
            }
        };
        let resolution = |d: &Bound<'py, PyDict>, r: &Resolution| -> PyResult<()> {
            d.set_item("segments_around", r.segments_around)?;
            match r.along {
                Along::Square => d.set_item("along", "square cells"),
                Along::Segments(n) => d.set_item("segments_along", n),
                Along::EdgeLength(h) => d.set_item("edge_length_mm", mm(h)),
            }
        };
        match &self.inner {
            Lamp::Spiral(l) => {
                d.set_item("tube_diameter_mm", mm(l.tube_diameter))?;
                d.set_item("coil_diameter_mm", mm(l.coil_diameter))?;
                d.set_item("pitch_mm", mm(l.pitch))?;
                d.set_item("turns", l.turns)?;
                d.set_item("winding", l.winding.name())?;
                d.set_item("leg_length_mm", mm(l.leg_length))?;
                d.set_item("bend_radius_mm", mm(l.bend_radius))?;
                base(&d, &l.base)?;
                resolution(&d, &l.resolution)?;
            }
            Lamp::UTube(l) => {
                d.set_item("tube_diameter_mm", mm(l.tube_diameter))?;
                d.set_item("limbs", l.limbs)?;
                d.set_item("limb_length_mm", mm(l.limb_length))?;
                d.set_item("limb_spacing_mm", mm(l.limb_spacing))?;
                d.set_item("layout", l.layout.name())?;
                d.set_item("bridge_height_mm", mm(l.bridge_height))?;
                d.set_item("bridge_bend_radius_mm", mm(l.bridge_bend_radius))?;
                base(&d, &l.base)?;
                resolution(&d, &l.resolution)?;
            }
            Lamp::Straight(l) => {
                d.set_item("tube_diameter_mm", mm(l.tube_diameter))?;
                d.set_item("length_mm", mm(l.length))?;
                resolution(&d, &l.resolution)?;
            }
            Lamp::Globe(l) => {
                d.set_item("diameter_mm", mm(l.diameter))?;
                base(&d, &l.base)?;
                resolution(&d, &l.resolution)?;
            }
        }
        Ok(d)
    }

    fn __repr__(&self) -> String {
        let preset = self.preset.as_deref().map(|p| format!(", preset={p:?}")).unwrap_or_default();
        format!("Lamp({:?}{preset}, emitter area {:.6} m²)", self.inner.kind(), self.inner.emitter_area_m2())
    }
}

/// The area of object `name` of a mesh, m² (0 when it has none): the emitter of a lamp mesh.
#[pyfunction]
fn object_area(mesh: PyRef<'_, PyMesh>, name: &str) -> f64 {
    check::object_area(&mesh.inner, name).unwrap_or(0.0)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyLamp>()?;
    m.add_function(wrap_pyfunction!(object_area, m)?)?;
    Ok(())
}
