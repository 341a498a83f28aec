//! `lampyr.Lamp` and the lamp functions: the parametric lamps of `lampyr lamp` (spiral and U-tube
//! CFLs, straight tubes, a globe, with their housing), with the same presets, defaults and option
//! names (lengths in millimetres, as on the command line and in scene files), as meshes in metres.

use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors;
use crate::mesh::PyMesh;
use lampyr::lamp::{
    check, t_number_diameter, Along, Base, GlobeLamp, Lamp, LimbLayout, Resolution, SpiralCfl, StraightTube, UTubeCfl,
    Winding, GLOBE_OBJECT, TUBE_OBJECT,
};

/// The options of a lamp, as `lampyr lamp` takes them (lengths in mm).
#[derive(Clone, Debug, Default)]
struct Options {
    tube_diameter_mm: Option<f64>,
    t_number: Option<f64>,
    coil_diameter_mm: Option<f64>,
    pitch_mm: Option<f64>,
    turns: Option<f64>,
    winding: Option<String>,
    leg_length_mm: Option<f64>,
    bend_radius_mm: Option<f64>,
    limbs: Option<usize>,
    limb_length_mm: Option<f64>,
    limb_spacing_mm: Option<f64>,
    layout: Option<String>,
    bridge_height_mm: Option<f64>,
    bridge_bend_radius_mm: Option<f64>,
    length_mm: Option<f64>,
    diameter_mm: Option<f64>,
    base: Option<bool>,
    base_diameter_mm: Option<f64>,
    base_gap_mm: Option<f64>,
    segments_around: Option<usize>,
    segments_along: Option<usize>,
    edge_length_mm: Option<f64>,
}

/// The kinds of lamp, as `lampyr lamp` names them.
const KINDS: [&str; 4] = ["spiral", "u-tube", "straight", "globe"];

/// Millimetres to metres.
fn metres(mm: Option<f64>) -> Option<f64> {
    mm.map(|v| v * 1e-3)
}

/// Sets `target` to `value` when given.
fn set<T>(target: &mut T, value: Option<T>) {
    if let Some(v) = value {
        *target = v;
    }
}

impl Options {
    /// Refuses options that do not apply to `kind`, as the command line does.
    fn check_apply(&self, kind: &str) -> Result<(), String> {
        let (spiral, u_tube, straight, globe) = (&["spiral"][..], &["u-tube"][..], &["straight"][..], &["globe"][..]);
        let tubes: &[&str] = &["spiral", "u-tube", "straight"];
        let based: &[&str] = &["spiral", "u-tube", "globe"];
        let options: [(&str, bool, &[&str]); 19] = [
            ("tube_diameter_mm", self.tube_diameter_mm.is_some(), tubes),
            ("t_number", self.t_number.is_some(), tubes),
            ("coil_diameter_mm", self.coil_diameter_mm.is_some(), spiral),
            ("pitch_mm", self.pitch_mm.is_some(), spiral),
            ("turns", self.turns.is_some(), spiral),
            ("winding", self.winding.is_some(), spiral),
            ("leg_length_mm", self.leg_length_mm.is_some(), spiral),
            ("bend_radius_mm", self.bend_radius_mm.is_some(), spiral),
            ("limbs", self.limbs.is_some(), u_tube),
            ("limb_length_mm", self.limb_length_mm.is_some(), u_tube),
            ("limb_spacing_mm", self.limb_spacing_mm.is_some(), u_tube),
            ("layout", self.layout.is_some(), u_tube),
            ("bridge_height_mm", self.bridge_height_mm.is_some(), u_tube),
            ("bridge_bend_radius_mm", self.bridge_bend_radius_mm.is_some(), u_tube),
            ("length_mm", self.length_mm.is_some(), straight),
            ("diameter_mm", self.diameter_mm.is_some(), globe),
            ("base", self.base.is_some(), based),
            ("base_diameter_mm", self.base_diameter_mm.is_some(), based),
            ("base_gap_mm", self.base_gap_mm.is_some(), based),
        ];
        for (name, given, kinds) in options {
            if given && !kinds.contains(&kind) {
                return Err(format!("{name} does not apply to a {kind} lamp (only to {})", kinds.join(", ")));
            }
        }
        if self.tube_diameter_mm.is_some() && self.t_number.is_some() {
            return Err("give tube_diameter_mm or t_number, not both".into());
        }
        if self.segments_along.is_some() && self.edge_length_mm.is_some() {
            return Err("give segments_along or edge_length_mm, not both".into());
        }
        Ok(())
    }

    fn resolution(&self, resolution: Resolution) -> Resolution {
        resolution.with_options(self.segments_around, self.segments_along, metres(self.edge_length_mm))
    }

    /// The preset's base with the base options applied: `base=False` removes it; `base=True` or a
    /// base option gives a preset without one (the two-pin 1U-11W) the default base.
    fn base(&self, base: Option<Base>) -> Option<Base> {
        if self.base == Some(false) {
            return None;
        }
        let asked = self.base == Some(true) || self.base_diameter_mm.is_some() || self.base_gap_mm.is_some();
        let mut base = match base {
            Some(base) => base,
            None if asked => Base::default(),
            None => return None,
        };
        if let Some(d) = metres(self.base_diameter_mm) {
            base.top_diameter = Some(d);
        }
        set(&mut base.gap, metres(self.base_gap_mm));
        Some(base)
    }

    /// The lamp: the preset (or the kind's default) with each option given replacing its parameter.
    fn lamp(&self, kind: &str, preset: Option<&str>) -> lampyr::Result<Lamp> {
        let bad = |m: String| lampyr::Error::InvalidParameter(m);
        self.check_apply(kind).map_err(bad)?;
        let tube_diameter = metres(self.tube_diameter_mm).or(self.t_number.map(t_number_diameter));
        Ok(match kind {
            "spiral" => {
                let mut l = preset.map(SpiralCfl::preset).transpose()?.unwrap_or_default();
                set(&mut l.tube_diameter, tube_diameter);
                set(&mut l.coil_diameter, metres(self.coil_diameter_mm));
                set(&mut l.pitch, metres(self.pitch_mm));
                set(&mut l.turns, self.turns);
                match self.winding.as_deref() {
                    None => {}
                    Some("single") => l.winding = Winding::Single,
                    Some("double") => l.winding = Winding::Double,
                    Some(w) => return Err(bad(format!("winding must be \"single\" or \"double\", got {w:?}"))),
                }
                set(&mut l.leg_length, metres(self.leg_length_mm));
                set(&mut l.bend_radius, metres(self.bend_radius_mm));
                l.base = self.base(l.base);
                l.resolution = self.resolution(l.resolution);
                Lamp::Spiral(l)
            }
            "u-tube" => {
                let mut l = preset.map(UTubeCfl::preset).transpose()?.unwrap_or_default();
                set(&mut l.tube_diameter, tube_diameter);
                set(&mut l.limbs, self.limbs);
                set(&mut l.limb_length, metres(self.limb_length_mm));
                set(&mut l.limb_spacing, metres(self.limb_spacing_mm));
                match self.layout.as_deref() {
                    None => {}
                    Some("ring") => l.layout = LimbLayout::Ring,
                    Some("rows") => l.layout = LimbLayout::Rows,
                    Some(w) => return Err(bad(format!("layout must be \"ring\" or \"rows\", got {w:?}"))),
                }
                set(&mut l.bridge_height, metres(self.bridge_height_mm));
                set(&mut l.bridge_bend_radius, metres(self.bridge_bend_radius_mm));
                l.base = self.base(l.base);
                l.resolution = self.resolution(l.resolution);
                Lamp::UTube(l)
            }
            "straight" => {
                let mut l = preset.map(StraightTube::preset).transpose()?.unwrap_or_default();
                set(&mut l.tube_diameter, tube_diameter);
                set(&mut l.length, metres(self.length_mm));
                l.resolution = self.resolution(l.resolution);
                Lamp::Straight(l)
            }
            "globe" => {
                if let Some(p) = preset {
                    return Err(bad(format!("the globe has no presets (got preset {p:?}); give diameter_mm")));
                }
                let mut l = GlobeLamp::default();
                set(&mut l.diameter, metres(self.diameter_mm));
                l.base = self.base(l.base);
                l.resolution = self.resolution(l.resolution);
                Lamp::Globe(l)
            }
            other => return Err(bad(format!("unknown lamp kind {other:?} (expected {})", KINDS.join(", ")))),
        })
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

/// Kind names as the command line and scene files write them ("u_tube" is taken too).
fn kind_name(kind: &str) -> String {
    kind.trim().to_ascii_lowercase().replace('_', "-")
}

#[pymethods]
impl PyLamp {
    /// A lamp of `kind` ("spiral", "u-tube", "straight", "globe"): the preset (or the kind's
    /// default: spiral 23W, u-tube 3U-15W, straight T8-36W, a 60 mm globe) with every option given
    /// replacing its parameter, exactly as `lampyr lamp KIND --preset P --OPTION-mm V` does.
    #[new]
    #[pyo3(signature = (
        kind, preset = None, *, tube_diameter_mm = None, t_number = None, coil_diameter_mm = None,
        pitch_mm = None, turns = None, winding = None, leg_length_mm = None, bend_radius_mm = None,
        limbs = None, limb_length_mm = None, limb_spacing_mm = None, layout = None,
        bridge_height_mm = None, bridge_bend_radius_mm = None, length_mm = None, diameter_mm = None,
        base = None, base_diameter_mm = None, base_gap_mm = None, segments_around = None,
        segments_along = None, edge_length_mm = None
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        kind: &str,
        preset: Option<String>,
        tube_diameter_mm: Option<f64>,
        t_number: Option<f64>,
        coil_diameter_mm: Option<f64>,
        pitch_mm: Option<f64>,
        turns: Option<f64>,
        winding: Option<String>,
        leg_length_mm: Option<f64>,
        bend_radius_mm: Option<f64>,
        limbs: Option<usize>,
        limb_length_mm: Option<f64>,
        limb_spacing_mm: Option<f64>,
        layout: Option<String>,
        bridge_height_mm: Option<f64>,
        bridge_bend_radius_mm: Option<f64>,
        length_mm: Option<f64>,
        diameter_mm: Option<f64>,
        base: Option<bool>,
        base_diameter_mm: Option<f64>,
        base_gap_mm: Option<f64>,
        segments_around: Option<usize>,
        segments_along: Option<usize>,
        edge_length_mm: Option<f64>,
    ) -> PyResult<Self> {
        let options = Options {
            tube_diameter_mm,
            t_number,
            coil_diameter_mm,
            pitch_mm,
            turns,
            winding,
            leg_length_mm,
            bend_radius_mm,
            limbs,
            limb_length_mm,
            limb_spacing_mm,
            layout,
            bridge_height_mm,
            bridge_bend_radius_mm,
            length_mm,
            diameter_mm,
            base,
            base_diameter_mm,
            base_gap_mm,
            segments_around,
            segments_along,
            edge_length_mm,
        };
        let kind = kind_name(kind);
        let lamp = errors::settle(
            py,
            errors::catch(|| {
                let lamp = options.lamp(&kind, preset.as_deref())?;
                lamp.validate()?;
                Ok(lamp)
            }),
        )?;
        Ok(PyLamp { inner: lamp, preset })
    }

    /// The preset names of `kind`.
    #[staticmethod]
    fn presets(py: Python<'_>, kind: &str) -> PyResult<Vec<String>> {
        let names: Vec<&str> = match kind_name(kind).as_str() {
            "spiral" => SpiralCfl::presets().into_iter().map(|p| p.0).collect(),
            "u-tube" => UTubeCfl::presets().into_iter().map(|p| p.0).collect(),
            "straight" => StraightTube::presets().into_iter().map(|p| p.0).collect(),
            "globe" => Vec::new(),
            other => {
                return Err(errors::parameter(
                    py,
                    format!("unknown lamp kind {other:?} (expected {})", KINDS.join(", ")),
                ))
            }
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
        match self.inner {
            Lamp::Globe(_) => GLOBE_OBJECT,
            _ => TUBE_OBJECT,
        }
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
                d.set_item("winding", if l.winding == Winding::Single { "single" } else { "double" })?;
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
                d.set_item("layout", if l.layout == LimbLayout::Rows { "rows" } else { "ring" })?;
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
