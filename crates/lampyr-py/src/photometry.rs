//! Intensity distributions I(C, γ) as numpy arrays, and their IES LM-63 and EULUMDAT files.
//!
//! Conventions of the CIE C-γ system: γ = 0° points down (−z), γ = 180° up; C = 0° contains +x and
//! C = 90° +y. Angles in degrees, intensities in cd (EULUMDAT's stored cd/klm where said).

use std::path::PathBuf;

use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyString};

use crate::arrays::{array_2d, vectors};
use crate::errors;
use crate::mesh::PyMesh;
use lampyr::photometry::computed::{luminous_size, today, ComputedLamp};
use lampyr::photometry::eulumdat::{LuminaireDimensions, LuminousArea};
use lampyr::photometry::ies::{file_generation_type, REQUIRED_KEYWORDS};
use lampyr::photometry::{IesFile, IesVersion, IntensityDistribution, LampSet, LdtFile, PhotometryFormat, Symmetry};

/// Symmetries by name.
const SYMMETRIES: [(&str, Symmetry); 5] = [
    ("none", Symmetry::None),
    ("rotational", Symmetry::Rotational),
    ("quadrant", Symmetry::Quadrant),
    ("c0-c180", Symmetry::PlaneC0C180),
    ("c90-c270", Symmetry::PlaneC90C270),
];

fn symmetry_name(s: Symmetry) -> &'static str {
    SYMMETRIES.iter().find(|(_, v)| *v == s).map_or("none", |(n, _)| n)
}

/// A luminous intensity distribution I(C, γ) on a grid of C planes and γ angles (degrees), cd,
/// bilinear between the nodes and folded by its symmetry. Φ = ∮ I dω = ∫∫ I sin γ dγ dC (lm) is
/// exact for the bilinear interpolant.
#[pyclass(name = "IntensityDistribution", module = "lampyr", frozen)]
#[derive(Clone)]
pub struct PyDistribution {
    pub inner: IntensityDistribution,
}

impl PyDistribution {
    pub fn wrap(inner: IntensityDistribution) -> Self {
        PyDistribution { inner }
    }
}

#[pymethods]
impl PyDistribution {
    /// A distribution from its grid: `values[i, j]` is the intensity (cd) at C = `c_angles[i]`,
    /// γ = `gamma_angles[j]`. `symmetry` ("none", "rotational", "quadrant", "c0-c180",
    /// "c90-c270") says which C planes are stored: none, C 0° to below or at 360°; rotational,
    /// the single plane 0°; quadrant 0°–90°; c0-c180 0°–180°; c90-c270 90°–270°.
    #[new]
    #[pyo3(signature = (c_angles, gamma_angles, values, symmetry = "none"))]
    fn new(
        py: Python<'_>,
        c_angles: Vec<f64>,
        gamma_angles: Vec<f64>,
        values: &Bound<'_, PyAny>,
        symmetry: &str,
    ) -> PyResult<Self> {
        let symmetry =
            SYMMETRIES.iter().find(|(n, _)| n.eq_ignore_ascii_case(symmetry)).map(|(_, s)| *s).ok_or_else(|| {
                errors::parameter(
                    py,
                    format!("unknown symmetry {symmetry:?} (expected none, rotational, quadrant, c0-c180 or c90-c270)"),
                )
            })?;
        let (rows, cols, flat) = array_2d(py, values, "values")?;
        if rows != c_angles.len() || cols != gamma_angles.len() {
            return Err(errors::parameter(
                py,
                format!(
                    "values must be (len(c_angles), len(gamma_angles)) = ({}, {}), got ({rows}, {cols})",
                    c_angles.len(),
                    gamma_angles.len()
                ),
            ));
        }
        let inner =
            errors::settle(py, errors::catch(|| IntensityDistribution::new(symmetry, c_angles, gamma_angles, flat)))?;
        Ok(PyDistribution { inner })
    }

    /// The same intensity (cd) in every direction: Φ = 4π I.
    #[staticmethod]
    fn uniform(py: Python<'_>, intensity_cd: f64) -> PyResult<Self> {
        errors::settle(py, errors::catch(|| IntensityDistribution::uniform(intensity_cd))).map(PyDistribution::wrap)
    }

    /// "none", "rotational", "quadrant", "c0-c180" or "c90-c270".
    #[getter]
    fn symmetry(&self) -> &'static str {
        symmetry_name(self.inner.symmetry())
    }

    /// The stored C planes, degrees, increasing.
    #[getter]
    fn c_angles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.c_angles())
    }

    /// The γ angles, degrees from nadir, increasing.
    #[getter]
    fn gamma_angles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.gamma_angles())
    }

    /// Intensities, cd: a (len(c_angles), len(gamma_angles)) array.
    #[getter]
    fn values<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let shape = [self.inner.c_angles().len(), self.inner.gamma_angles().len()];
        PyArray1::from_slice(py, self.inner.values()).reshape(shape).expect("C × γ")
    }

    /// The largest intensity of the grid, cd.
    #[getter]
    fn max_intensity_cd(&self) -> f64 {
        self.inner.max_intensity()
    }

    /// Φ = ∮ I dω, lm.
    #[getter]
    fn total_flux_lm(&self) -> f64 {
        self.inner.total_flux()
    }

    /// Φ(γ < 90°) / Φ.
    #[getter]
    fn downward_fraction(&self) -> f64 {
        self.inner.downward_fraction()
    }

    /// Φ(γ > 90°) / Φ.
    #[getter]
    fn upward_fraction(&self) -> f64 {
        self.inner.upward_fraction()
    }

    /// Every C plane of the full circle that the stored planes stand for, degrees.
    #[getter]
    fn full_c_angles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.inner.full_c_angles())
    }

    /// I(C, γ), cd, at angles in degrees (any C; γ in [0°, 180°]), bilinear between nodes; 0
    /// outside the grid's γ range. Scalars give a float; arrays broadcast against each other.
    fn intensity_at<'py>(
        &self,
        py: Python<'py>,
        c: &Bound<'py, PyAny>,
        gamma: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        if let (Ok(c), Ok(g)) = (c.extract::<f64>(), gamma.extract::<f64>()) {
            return Ok(self.inner.intensity_at(c, g).into_pyobject(py)?.into_any());
        }
        let np = py.import("numpy")?;
        let as_float = |a: &Bound<'py, PyAny>| np.call_method1("asarray", (a, "float64"));
        let pair = np.call_method1("broadcast_arrays", (as_float(c)?, as_float(gamma)?))?;
        let (c, g): (Bound<'py, PyAny>, Bound<'py, PyAny>) = pair.extract()?;
        let shape = c.getattr("shape")?;
        let c: Vec<f64> = np.call_method1("ravel", (c,))?.call_method0("tolist")?.extract()?;
        let g: Vec<f64> = np.call_method1("ravel", (g,))?.call_method0("tolist")?.extract()?;
        let values: Vec<f64> = c.iter().zip(&g).map(|(&c, &g)| self.inner.intensity_at(c, g)).collect();
        PyArray1::from_vec(py, values).call_method1("reshape", (shape,))
    }

    /// I towards each unit direction of an (N, 3) array in the photometric frame, cd.
    fn intensity<'py>(&self, py: Python<'py>, directions: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let d = vectors(py, directions, "directions")?;
        Ok(PyArray1::from_vec(py, d.iter().map(|&v| self.inner.intensity(v)).collect()))
    }

    /// Flux through the zone γ ∈ [gamma_from, gamma_to] (degrees) over all C, lm.
    fn zonal_flux(&self, gamma_from: f64, gamma_to: f64) -> f64 {
        self.inner.zonal_flux(gamma_from, gamma_to)
    }

    /// Fluxes of consecutive zones of `zone_width` degrees from nadir: a list of
    /// (gamma_from, gamma_to, flux_lm).
    #[pyo3(signature = (zone_width = 10.0))]
    fn zonal_fluxes(&self, py: Python<'_>, zone_width: f64) -> PyResult<Vec<(f64, f64, f64)>> {
        let zones = errors::settle(py, errors::catch(|| self.inner.zonal_fluxes(zone_width)))?;
        Ok(zones.into_iter().map(|z| (z.gamma_from, z.gamma_to, z.flux)).collect())
    }

    /// Every intensity times `factor`.
    fn scaled(&self, factor: f64) -> Self {
        PyDistribution::wrap(self.inner.scaled(factor))
    }

    /// This distribution (cd) in cd/klm of a lamp flux (lm): I × 1000 / Φ_lamp.
    fn to_cd_per_klm(&self, py: Python<'_>, lamp_flux_lm: f64) -> PyResult<Self> {
        errors::settle(py, errors::catch(|| self.inner.to_cd_per_klm(lamp_flux_lm))).map(PyDistribution::wrap)
    }

    /// This distribution, read as cd/klm, in cd for a lamp flux (lm): I × Φ_lamp / 1000.
    #[allow(clippy::wrong_self_convention)]
    fn from_cd_per_klm(&self, py: Python<'_>, lamp_flux_lm: f64) -> PyResult<Self> {
        errors::settle(py, errors::catch(|| self.inner.from_cd_per_klm(lamp_flux_lm))).map(PyDistribution::wrap)
    }

    /// The same distribution with every plane of the full circle stored (symmetry "none").
    fn to_no_symmetry(&self) -> Self {
        PyDistribution::wrap(self.inner.to_no_symmetry())
    }

    fn __repr__(&self) -> String {
        format!(
            "IntensityDistribution({}, {} C planes × {} γ angles, max {:.4} cd, Φ {:.4} lm)",
            self.symmetry(),
            self.inner.c_angles().len(),
            self.inner.gamma_angles().len(),
            self.inner.max_intensity(),
            self.inner.total_flux()
        )
    }
}

/// The bytes of `data`, a str or bytes.
fn bytes_of(py: Python<'_>, data: &Bound<'_, PyAny>) -> PyResult<Vec<u8>> {
    if data.cast::<PyString>().is_ok() {
        return Ok(data.extract::<String>()?.into_bytes());
    }
    if let Ok(b) = data.cast::<PyBytes>() {
        return Ok(b.as_bytes().to_vec());
    }
    Err(errors::parameter(py, "the file's content must be str or bytes"))
}

fn version_name(v: IesVersion) -> &'static str {
    match v {
        IesVersion::Lm63_1986 => "LM-63-1986",
        IesVersion::Lm63_1991 => "LM-63-1991",
        IesVersion::Lm63_1995 => "LM-63-1995",
        IesVersion::Lm63_2002 => "LM-63-2002",
        IesVersion::Lm63_2019 => "LM-63-2019",
    }
}

/// The keywords every file `lampyr` writes carries, as `lampyr photometry` and `lampyr run` set them.
fn default_keywords(ies: &mut IesFile, luminaire: &str) {
    ies.set_keyword("TEST", "computed by lampyr (no measurement)");
    ies.set_keyword("TESTLAB", "lampyr");
    ies.set_keyword("ISSUEDATE", today());
    ies.set_keyword("MANUFAC", "lampyr lamp model");
    if !luminaire.is_empty() {
        ies.set_keyword("LUMINAIRE", luminaire);
    }
    ies.file_generation_type = file_generation_type::COMPUTER_SIMULATION;
}

/// An IES LM-63 file (read: 1986 to 2019; written: LM-63-2019): its header and its intensity
/// distribution (cd, type C photometry). Lengths in m.
#[pyclass(name = "IesFile", module = "lampyr")]
pub struct PyIesFile {
    inner: IesFile,
}

#[pymethods]
impl PyIesFile {
    /// A file for `distribution` (cd) in absolute photometry, with the keywords LM-63-2019
    /// requires ([TEST], [TESTLAB], [ISSUEDATE], [MANUFAC]) set as `lampyr photometry` sets them
    /// unless `keywords` (a dict, names without brackets) gives them.
    #[new]
    #[pyo3(signature = (distribution, keywords = None, luminaire = ""))]
    fn new(
        distribution: PyRef<'_, PyDistribution>,
        keywords: Option<Bound<'_, PyDict>>,
        luminaire: &str,
    ) -> PyResult<Self> {
        let mut ies = IesFile::new(distribution.inner.clone());
        default_keywords(&mut ies, luminaire);
        if let Some(keywords) = keywords {
            for (k, v) in keywords.iter() {
                ies.set_keyword(&k.extract::<String>()?, v.extract::<String>()?);
            }
        }
        Ok(PyIesFile { inner: ies })
    }

    /// Reads an IES file.
    #[staticmethod]
    fn read(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        errors::detached(py, move || IesFile::read(&path)).map(|inner| PyIesFile { inner })
    }

    /// Parses the text (str or bytes) of an IES file; `name` stands for it in messages.
    #[staticmethod]
    #[pyo3(signature = (text, name = "<string>"))]
    fn parse(py: Python<'_>, text: &Bound<'_, PyAny>, name: &str) -> PyResult<Self> {
        let bytes = bytes_of(py, text)?;
        errors::detached(py, || IesFile::parse(&bytes, name)).map(|inner| PyIesFile { inner })
    }

    /// The distribution: the file's candela values times its multiplier, cd.
    #[getter]
    fn distribution(&self) -> PyDistribution {
        PyDistribution::wrap(self.inner.distribution.clone())
    }

    #[setter(distribution)]
    fn set_distribution(&mut self, distribution: PyRef<'_, PyDistribution>) {
        self.inner.distribution = distribution.inner.clone();
    }

    /// The luminaire's intensity in use, cd: the distribution × ballast factor (× the
    /// ballast-lamp photometric factor of files before LM-63-2002).
    fn luminaire_distribution(&self) -> PyDistribution {
        PyDistribution::wrap(self.inner.luminaire_distribution())
    }

    /// The edition it was read from: "LM-63-1986" to "LM-63-2019".
    #[getter]
    fn version(&self) -> &'static str {
        version_name(self.inner.version)
    }

    /// Keywords in file order: a list of (name, value), names without brackets.
    #[getter]
    fn keywords(&self) -> Vec<(String, String)> {
        self.inner.keywords.clone()
    }

    /// The value of the first keyword `name` (case-insensitive), or None.
    fn keyword(&self, name: &str) -> Option<String> {
        self.inner.keyword(name).map(String::from)
    }

    /// Sets keyword `name` to `value`, replacing its first occurrence.
    fn set_keyword(&mut self, name: &str, value: String) {
        self.inner.set_keyword(name, value);
    }

    /// Number of lamps.
    #[getter]
    fn lamp_count(&self) -> u32 {
        self.inner.lamp_count
    }

    /// Rated lumens per lamp, lm; −1 for absolute photometry.
    #[getter]
    fn lumens_per_lamp(&self) -> f64 {
        self.inner.lumens_per_lamp
    }

    #[setter(lumens_per_lamp)]
    fn set_lumens_per_lamp(&mut self, value: f64) {
        self.inner.lumens_per_lamp = value;
    }

    /// Whether the candela values are absolute (lumens per lamp −1).
    #[getter]
    fn is_absolute(&self) -> bool {
        self.inner.is_absolute()
    }

    /// Ballast factor (dimensionless).
    #[getter]
    fn ballast_factor(&self) -> f64 {
        self.inner.ballast_factor
    }

    #[setter(ballast_factor)]
    fn set_ballast_factor(&mut self, value: f64) {
        self.inner.ballast_factor = value;
    }

    /// Input power of the luminaire, W.
    #[getter]
    fn input_watts(&self) -> f64 {
        self.inner.input_watts
    }

    #[setter(input_watts)]
    fn set_input_watts(&mut self, value: f64) {
        self.inner.input_watts = value;
    }

    /// LM-63-2019's file generation type (1.0001 computer simulation, 1.00001 undefined, ...).
    #[getter]
    fn file_generation_type(&self) -> f64 {
        self.inner.file_generation_type
    }

    /// The luminous opening (width, length, height), m, signed as LM-63-2019 encodes its shape
    /// (all 0: a point; negative: a round shape's diameter).
    #[getter]
    fn opening(&self) -> (f64, f64, f64) {
        let o = self.inner.opening;
        (o.width, o.length, o.height)
    }

    #[setter(opening)]
    fn set_opening(&mut self, opening: (f64, f64, f64)) {
        self.inner.opening =
            lampyr::photometry::LuminousOpening { width: opening.0, length: opening.1, height: opening.2 };
    }

    /// The file's text in LM-63-2019 (lines ending in CR LF).
    fn to_string(&self, py: Python<'_>) -> PyResult<String> {
        errors::settle(py, errors::catch(|| self.inner.to_lm63_2019()))
    }

    /// Writes the file in LM-63-2019.
    fn write(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let ies = self.inner.clone();
        errors::detached(py, move || ies.write(&path))
    }

    fn __repr__(&self) -> String {
        format!(
            "IesFile({}, {})",
            version_name(self.inner.version),
            PyDistribution::wrap(self.inner.distribution.clone()).__repr__()
        )
    }
}

/// A EULUMDAT (.ldt) file: its header and its intensity distribution, stored in cd/klm of the
/// first lamp set's flux. Dimensions in mm, as the format has them.
#[pyclass(name = "LdtFile", module = "lampyr")]
pub struct PyLdtFile {
    inner: LdtFile,
}

#[pymethods]
impl PyLdtFile {
    /// A file for `distribution` (cd) from one set of `lamp_count` lamps of total flux
    /// `lamp_flux_lm` (which sets the cd/klm scale): DFF and LORL from the distribution.
    #[new]
    #[pyo3(signature = (distribution, lamp_flux_lm, lamp_type = "", lamp_count = 1, wattage_w = 0.0, luminaire_name = "", company = "lampyr"))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        distribution: PyRef<'_, PyDistribution>,
        lamp_flux_lm: f64,
        lamp_type: &str,
        lamp_count: i64,
        wattage_w: f64,
        luminaire_name: &str,
        company: &str,
    ) -> PyResult<Self> {
        let set = LampSet {
            count: lamp_count,
            lamp_type: lamp_type.to_string(),
            total_flux: lamp_flux_lm,
            colour: String::new(),
            colour_rendering: String::new(),
            wattage: wattage_w,
        };
        let mut ldt = errors::settle(py, errors::catch(|| LdtFile::new(&distribution.inner, set)))?;
        ldt.company = company.to_string();
        ldt.luminaire_name = luminaire_name.to_string();
        Ok(PyLdtFile { inner: ldt })
    }

    /// Reads a EULUMDAT file.
    #[staticmethod]
    fn read(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        errors::detached(py, move || LdtFile::read(&path)).map(|inner| PyLdtFile { inner })
    }

    /// Parses the text (str or bytes) of a EULUMDAT file; `name` stands for it in messages.
    #[staticmethod]
    #[pyo3(signature = (text, name = "<string>"))]
    fn parse(py: Python<'_>, text: &Bound<'_, PyAny>, name: &str) -> PyResult<Self> {
        let bytes = bytes_of(py, text)?;
        errors::detached(py, || LdtFile::parse(&bytes, name)).map(|inner| PyLdtFile { inner })
    }

    /// The stored distribution, cd/klm (before the conversion factor).
    #[getter]
    fn intensities(&self) -> PyDistribution {
        PyDistribution::wrap(self.inner.intensities.clone())
    }

    /// Luminous intensity, cd: cd/klm × conversion factor × Φ / 1000 (Φ of the first lamp set).
    fn luminous_intensity(&self, py: Python<'_>) -> PyResult<PyDistribution> {
        errors::settle(py, errors::catch(|| self.inner.luminous_intensity())).map(PyDistribution::wrap)
    }

    /// The lamp sets: dicts of count, lamp_type, total_flux_lm, colour, colour_rendering, wattage_w.
    #[getter]
    fn lamp_sets<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.inner
            .lamp_sets
            .iter()
            .map(|s| {
                let d = PyDict::new(py);
                d.set_item("count", s.count)?;
                d.set_item("lamp_type", &s.lamp_type)?;
                d.set_item("total_flux_lm", s.total_flux)?;
                d.set_item("colour", &s.colour)?;
                d.set_item("colour_rendering", &s.colour_rendering)?;
                d.set_item("wattage_w", s.wattage)?;
                Ok(d)
            })
            .collect()
    }

    /// Company identification (line 1).
    #[getter]
    fn company(&self) -> String {
        self.inner.company.clone()
    }

    #[setter(company)]
    fn set_company(&mut self, value: String) {
        self.inner.company = value;
    }

    /// Luminaire name.
    #[getter]
    fn luminaire_name(&self) -> String {
        self.inner.luminaire_name.clone()
    }

    #[setter(luminaire_name)]
    fn set_luminaire_name(&mut self, value: String) {
        self.inner.luminaire_name = value;
    }

    /// File name field.
    #[getter]
    fn file_name(&self) -> String {
        self.inner.file_name.clone()
    }

    #[setter(file_name)]
    fn set_file_name(&mut self, value: String) {
        self.inner.file_name = value;
    }

    /// Ityp: 0 point source without symmetry, 1 symmetric about the vertical axis, 2 linear,
    /// 3 point source with other symmetry.
    #[getter]
    fn type_indicator(&self) -> u8 {
        self.inner.type_indicator
    }

    /// Downward flux fraction, % of the luminaire's flux.
    #[getter]
    fn downward_flux_fraction(&self) -> f64 {
        self.inner.downward_flux_fraction
    }

    /// Light output ratio, % of the lamps' flux.
    #[getter]
    fn light_output_ratio(&self) -> f64 {
        self.inner.light_output_ratio
    }

    /// Conversion factor of the intensities (dimensionless).
    #[getter]
    fn conversion_factor(&self) -> f64 {
        self.inner.conversion_factor
    }

    /// Tilt of the luminaire during measurement, degrees.
    #[getter]
    fn tilt(&self) -> f64 {
        self.inner.tilt
    }

    /// Direct ratios for room indices 0.6 to 5 (10 values).
    #[getter]
    fn direct_ratios<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.direct_ratios)
    }

    /// Outer dimensions of the luminaire (length or diameter, width, height), mm.
    #[getter]
    fn luminaire_dimensions_mm(&self) -> (f64, f64, f64) {
        let LuminaireDimensions { length, width, height } = self.inner.luminaire;
        (length, width, height)
    }

    #[setter(luminaire_dimensions_mm)]
    fn set_luminaire_dimensions_mm(&mut self, value: (f64, f64, f64)) {
        self.inner.luminaire = LuminaireDimensions { length: value.0, width: value.1, height: value.2 };
    }

    /// Luminous area (length or diameter, width), mm.
    #[getter]
    fn luminous_area_mm(&self) -> (f64, f64) {
        let LuminousArea { length, width, .. } = self.inner.luminous_area;
        (length, width)
    }

    /// The file's text (lines ending in CR LF).
    fn to_string(&self, py: Python<'_>) -> PyResult<String> {
        errors::settle(py, errors::catch(|| self.inner.to_ldt_string()))
    }

    /// Writes the file.
    fn write(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let ldt = self.inner.clone();
        errors::detached(py, move || ldt.write(&path))
    }

    fn __repr__(&self) -> String {
        format!(
            "LdtFile({:?}, {})",
            self.inner.luminaire_name,
            PyDistribution::wrap(self.inner.intensities.clone()).__repr__()
        )
    }
}

/// The luminous intensity (cd) of an .ies, .ldt or .TM25RAY file, as a scene's point source takes
/// it: an IES file's candela × multiplier × ballast factor; a EULUMDAT file's cd/klm × lamp flux /
/// 1000; a ray file's far field, its rays binned every 5° in C and γ.
#[pyfunction]
fn read_photometry(py: Python<'_>, path: PathBuf) -> PyResult<PyDistribution> {
    errors::detached(py, move || lampyr::photometry::read_luminaire(&path)).map(PyDistribution::wrap)
}

/// Writes `distribution` (cd) as .ies (LM-63-2019) or .ldt (EULUMDAT) by the extension, with the
/// header `lampyr photometry` writes (`photometry::computed`): `name` as the luminaire, `flux_lm`
/// the lamp flux (lm) that sets EULUMDAT's cd/klm (default: the distribution's own Φ), today's
/// date, and the luminous dimensions of `emitter` (a mesh, m) where it is given.
#[pyfunction]
#[pyo3(signature = (path, distribution, flux_lm = None, name = "lamp", emitter = None))]
fn write_photometry(
    py: Python<'_>,
    path: PathBuf,
    distribution: PyRef<'_, PyDistribution>,
    flux_lm: Option<f64>,
    name: &str,
    emitter: Option<PyRef<'_, PyMesh>>,
) -> PyResult<()> {
    let ldt = match PhotometryFormat::of(&path) {
        Some(PhotometryFormat::Ies) => false,
        Some(PhotometryFormat::Eulumdat) => true,
        _ => return Err(errors::parameter(py, format!("{}: the output must end in .ies or .ldt", path.display()))),
    };
    let d = distribution.inner.clone();
    let (size_m, round) =
        emitter.map_or((lampyr::geometry::DVec3::ZERO, false), |m| luminous_size(m.inner.vertices.iter().copied()));
    let computed = ComputedLamp {
        name: name.to_string(),
        flux: flux_lm.unwrap_or_else(|| d.total_flux()),
        flux_unit: "lm".into(),
        input_watts: None,
        size_m,
        round,
        issue_date: today(),
    };
    errors::detached(py, move || if ldt { computed.ldt(&d, "")?.write(&path) } else { computed.ies(&d).write(&path) })
}

/// The keywords an IES LM-63-2019 file must carry.
#[pyfunction]
fn ies_required_keywords() -> Vec<&'static str> {
    REQUIRED_KEYWORDS.to_vec()
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyDistribution>()?;
    m.add_class::<PyIesFile>()?;
    m.add_class::<PyLdtFile>()?;
    m.add_function(wrap_pyfunction!(read_photometry, m)?)?;
    m.add_function(wrap_pyfunction!(write_photometry, m)?)?;
    m.add_function(wrap_pyfunction!(ies_required_keywords, m)?)?;
    Ok(())
}
