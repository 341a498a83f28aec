//! Light from lamps: illuminance at arrays of points (surface emitters with their self-shadowing,
//! point sources, blockers), the lamp's self-interception and escape efficiency, its intensity
//! distribution and photometric distance. Every call runs in parallel without the GIL, stops on
//! Ctrl-C (the photometric distance only at its end), and shows progress on request
//! (`progress=True`).

use std::f64::consts::PI;
use std::path::PathBuf;

use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;

use crate::arrays::{array_1d, points_and_normals};
use crate::errors;
use crate::mesh::PyMesh;
use crate::photometry::PyDistribution;
use crate::progress::{self, Monitor};
use lampyr::geometry::DMat3;
use lampyr::lighting::distance::{photometric_distance as engine_distance, DistanceCurve, PhotometricDistance};
use lampyr::lighting::intensity::intensity_distribution as engine_intensity;
use lampyr::lighting::interception::{interception, Interception, InterceptionParams};
use lampyr::lighting::{
    emitting_triangles, illuminance as engine_illuminance, uniform_exitance, IlluminanceMethod, IlluminanceParams,
    LightScene, PointSource, SurfaceSource,
};
use lampyr::photometry::{IesFile, IntensityDistribution, LdtFile};
use lampyr::study::Observer;
use lampyr::Mesh;

/// Largest resolution of a view or hemicube, pixels (as on the command line).
pub const MAX_RESOLUTION: usize = lampyr::scene_file::MAX_RESOLUTION;
/// Most rays a patch for self-interception.
const MAX_RAYS: usize = lampyr::scene_file::MAX_RAYS_PER_PATCH;
/// Most hemisphere rays a point.
const MAX_SAMPLES: usize = 1 << 24;
/// Directions of the photometric-distance study by default, (C, γ) in degrees (those of `lampyr run`).
const DISTANCE_DIRECTIONS: [(f64, f64); 6] =
    [(0.0, 0.0), (0.0, 45.0), (0.0, 90.0), (90.0, 90.0), (0.0, 135.0), (0.0, 180.0)];

/// The stage that solves the interreflection within a lamp.
const INTERREFLECTION: &str = "interreflection within the lamp";

/// R = R_z R_y R_x of angles in degrees, as scene files turn things.
pub fn rotation(degrees: [f64; 3]) -> DMat3 {
    let [x, y, z] = degrees.map(f64::to_radians);
    DMat3::from_rotation_z(z) * DMat3::from_rotation_y(y) * DMat3::from_rotation_x(x)
}

/// A lamp mesh and what it gives off, from the keyword arguments every lighting call takes.
struct Emitter {
    mesh: Mesh,
    /// Exitance leaving the front of each triangle before interreflection, lm/m².
    exitance: Vec<f64>,
    reflectance: Vec<f64>,
    transmittance: Vec<f64>,
    rays_per_patch: usize,
    seed: u64,
}

impl Emitter {
    /// Whether light the lamp intercepts leaves it again (a tube that reflects or transmits).
    fn interreflects(&self) -> bool {
        self.reflectance.iter().chain(&self.transmittance).any(|&v| v != 0.0)
    }

    /// The first stage of a call whose own work is `stage`: the interreflection when there is one.
    fn first_stage<'a>(&self, stage: &'a str) -> &'a str {
        if self.interreflects() {
            INTERREFLECTION
        } else {
            stage
        }
    }

    /// Interception parameters of the calls that solve the interreflection first (as `lampyr
    /// illuminance --reflectance` does).
    fn interception_params(&self) -> InterceptionParams {
        InterceptionParams { rays_per_patch: self.rays_per_patch, seed: self.seed, ..Default::default() }
    }

    /// The light scene of this emitter with `blockers` and `point_sources`, its exitance solved
    /// for the interreflection within the lamp when it reflects or transmits.
    fn scene(
        &self,
        blockers: &[Mesh],
        point_sources: Vec<PointSource>,
        monitor: &Monitor,
    ) -> lampyr::Result<LightScene> {
        let blockers: Vec<&Mesh> = blockers.iter().collect();
        let source = SurfaceSource { mesh: &self.mesh, exitance: &self.exitance };
        let mut scene = LightScene::new(&[source], &blockers, point_sources)?;
        if self.interreflects() {
            monitor.stage(INTERREFLECTION, 0);
            let found =
                interception(&scene, &self.reflectance, &self.transmittance, &self.interception_params(), monitor)?;
            scene.set_exitance(&found.exitance)?;
        }
        Ok(scene)
    }
}

/// A scalar, or an array of one value a triangle: `scalar` applies to the emitting triangles
/// only (the others get 0), as `lampyr illuminance --reflectance` applies it.
fn per_triangle(py: Python<'_>, value: Option<&Bound<'_, PyAny>>, name: &str, emitting: &[bool]) -> PyResult<Vec<f64>> {
    let Some(value) = value else {
        return Ok(vec![0.0; emitting.len()]);
    };
    if let Ok(v) = value.extract::<f64>() {
        if !v.is_finite() {
            return Err(errors::parameter(py, format!("{name} must be finite, got {v}")));
        }
        return Ok(emitting.iter().map(|&e| if e { v } else { 0.0 }).collect());
    }
    array_1d(py, value, name, Some(emitting.len()))
}

/// The emitter the keyword arguments describe: one of `flux_lm` (lm, shared evenly by area),
/// `exitance` (lm/m²: a scalar on the emitting triangles or one value a triangle) and `luminance`
/// (cd/m², M = π L); `default_flux` when none is given (None: one is required).
#[allow(clippy::too_many_arguments)]
fn emitter(
    py: Python<'_>,
    mesh: &PyMesh,
    flux_lm: Option<f64>,
    exitance: Option<&Bound<'_, PyAny>>,
    luminance: Option<f64>,
    emit_objects: Option<Vec<String>>,
    reflectance: Option<&Bound<'_, PyAny>>,
    transmittance: Option<&Bound<'_, PyAny>>,
    rays_per_patch: usize,
    seed: u64,
    default_flux: Option<f64>,
) -> PyResult<Emitter> {
    let mesh = mesh.inner.clone();
    if mesh.is_empty() {
        return Err(errors::parameter(py, format!("emitter {}: the mesh has no triangles", mesh.name)));
    }
    if !(1..=MAX_RAYS).contains(&rays_per_patch) {
        return Err(errors::parameter(
            py,
            format!("rays_per_patch must be between 1 and {MAX_RAYS}, got {rays_per_patch}"),
        ));
    }
    let given = [flux_lm.is_some(), exitance.is_some(), luminance.is_some()].iter().filter(|g| **g).count();
    if given > 1 {
        return Err(errors::parameter(py, "give one of flux_lm, exitance and luminance, not several"));
    }
    let flux_lm = match (given, default_flux) {
        (0, Some(flux)) => Some(flux),
        (0, None) => {
            return Err(errors::parameter(py, "the emitter needs flux_lm (lm), exitance (lm/m²) or luminance (cd/m²)"))
        }
        _ => flux_lm,
    };
    let objects = emit_objects.unwrap_or_default();
    let emitting = errors::settle(py, errors::catch(|| emitting_triangles(&mesh, &objects)))?;
    let exitance: Vec<f64> = if let Some(flux) = flux_lm {
        uniform_exitance(&mesh, &emitting, flux).map_err(|e| errors::parameter(py, format!("flux_lm: {e}")))?
    } else if let Some(l) = luminance {
        if !(l.is_finite() && l > 0.0) {
            return Err(errors::parameter(py, format!("luminance must be positive and finite, got {l} cd/m²")));
        }
        emitting.iter().map(|&e| if e { PI * l } else { 0.0 }).collect()
    } else {
        let m = exitance.expect("one of the three is given");
        if m.extract::<f64>().is_err() && !objects.is_empty() {
            return Err(errors::parameter(py, "give emit_objects or an exitance per triangle, not both"));
        }
        let values = per_triangle(py, Some(m), "exitance", &emitting)?;
        if let Some((t, v)) = values.iter().enumerate().find(|(_, v)| **v < 0.0) {
            return Err(errors::parameter(py, format!("exitance of triangle {t} is negative: {v} lm/m²")));
        }
        if !values.iter().any(|&v| v > 0.0) {
            return Err(errors::parameter(py, "exitance: no triangle emits"));
        }
        values
    };
    let reflectance = per_triangle(py, reflectance, "reflectance", &emitting)?;
    let transmittance = per_triangle(py, transmittance, "transmittance", &emitting)?;
    Ok(Emitter { mesh, exitance, reflectance, transmittance, rays_per_patch, seed })
}

/// The method's engine form.
fn method(py: Python<'_>, name: &str) -> PyResult<IlluminanceMethod> {
    name.parse().map_err(|e| errors::to_py(py, e))
}

fn check_resolution(py: Python<'_>, resolution: usize) -> PyResult<()> {
    if !(8..=MAX_RESOLUTION).contains(&resolution) {
        return Err(errors::parameter(
            py,
            format!("resolution must be between 8 and {MAX_RESOLUTION}, got {resolution}"),
        ));
    }
    Ok(())
}

/// A point source: E = I(ω) cos θ / d² where nothing blocks the segment to it (eq. 1 of the
/// paper). Intensity in cd, position in m.
#[pyclass(name = "PointSource", module = "lampyr", frozen)]
#[derive(Clone)]
pub struct PyPointSource {
    pub inner: PointSource,
}

#[pymethods]
impl PyPointSource {
    /// A point source at `position` (m) with one of: `intensity_cd`, the same in every direction;
    /// `distribution`, an IntensityDistribution (cd); `photometry`, an .ies or .ldt file (read as
    /// `read_photometry` reads it). `flux_lm` rescales it to that flux (alone: I = Φ / 4π).
    /// `rotate_deg` (about x, then y, then z) turns its photometric frame (γ = 0 down, C = 0
    /// along +x) into the world.
    #[new]
    #[pyo3(signature = (position, intensity_cd = None, *, distribution = None, photometry = None, flux_lm = None, rotate_deg = [0.0, 0.0, 0.0], name = "point source"))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        position: [f64; 3],
        intensity_cd: Option<f64>,
        distribution: Option<PyRef<'_, PyDistribution>>,
        photometry: Option<PathBuf>,
        flux_lm: Option<f64>,
        rotate_deg: [f64; 3],
        name: &str,
    ) -> PyResult<Self> {
        if position.iter().chain(&rotate_deg).any(|v| !v.is_finite()) {
            return Err(errors::parameter(py, format!("point source {name}: position and rotate_deg must be finite")));
        }
        let given =
            [intensity_cd.is_some(), distribution.is_some(), photometry.is_some()].iter().filter(|g| **g).count();
        if given > 1 {
            return Err(errors::parameter(py, "give one of intensity_cd, distribution and photometry"));
        }
        let mut d: IntensityDistribution = if let Some(d) = distribution {
            d.inner.clone()
        } else if let Some(path) = photometry {
            let ldt = match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
                Some("ldt") => true,
                Some("ies") => false,
                _ => return Err(errors::photometry(py, format!("{}: expected an .ies or .ldt file", path.display()))),
            };
            errors::detached(py, move || {
                if ldt {
                    LdtFile::read(&path)?.luminous_intensity()
                } else {
                    IesFile::read(&path).map(|f| f.luminaire_distribution())
                }
            })?
        } else {
            let i = match (intensity_cd, flux_lm) {
                (Some(i), _) => i,
                (None, Some(flux)) => flux / (4.0 * PI),
                (None, None) => {
                    return Err(errors::parameter(py, "give intensity_cd, distribution, photometry or flux_lm"))
                }
            };
            errors::settle(py, errors::catch(|| IntensityDistribution::uniform(i)))?
        };
        if let Some(flux) = flux_lm {
            let own = d.total_flux();
            if !(flux.is_finite() && flux > 0.0) {
                return Err(errors::parameter(py, format!("flux_lm must be positive and finite, got {flux}")));
            }
            if !(own > 0.0 && own.is_finite()) {
                return Err(errors::parameter(py, format!("cannot rescale a distribution of {own} lm to {flux} lm")));
            }
            d = d.scaled(flux / own);
        }
        let orientation = (rotate_deg != [0.0; 3]).then(|| rotation(rotate_deg));
        Ok(PyPointSource {
            inner: PointSource { name: name.to_string(), position: position.into(), distribution: d, orientation },
        })
    }

    /// Position, m.
    #[getter]
    fn position(&self) -> [f64; 3] {
        self.inner.position.to_array()
    }

    /// Intensity distribution in the source's own frame, cd.
    #[getter]
    fn distribution(&self) -> PyDistribution {
        PyDistribution::wrap(self.inner.distribution.clone())
    }

    /// Flux ∮ I dω, lm.
    #[getter]
    fn flux_lm(&self) -> f64 {
        self.inner.distribution.total_flux()
    }

    /// The rotation taking the photometric frame into the world, a 3 × 3 array.
    #[getter]
    fn rotation<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let m = self.inner.orientation.unwrap_or(DMat3::IDENTITY).transpose().to_cols_array();
        PyArray1::from_slice(py, &m).reshape([3, 3]).expect("3 × 3")
    }

    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    fn __repr__(&self) -> String {
        let p = self.inner.position;
        format!("PointSource({:?} at ({}, {}, {}) m, {:.4} lm)", self.inner.name, p.x, p.y, p.z, self.flux_lm())
    }
}

/// Illuminance E(x) = Σ_t M_t F_{x→t} + Σ_s I_s(ω) cos θ / d² (lx) at each point (N, 3) on the
/// side its normal (N, 3, or one (3,) for all) faces: from `emitter` (a Mesh, whose tube or globe
/// object emits where it has one, else every triangle, or `emit_objects`) of `flux_lm`, `exitance`
/// or `luminance`, shadowed by itself and by `blockers`; and from `point_sources`. `method`:
/// "focused" (one view aimed at the lamp, exact where triangles are in full view), "analytic"
/// (exact beam clipping, slow), "hemicube", "cubic-tetrahedron" or "hemisphere". A tube that
/// reflects or transmits first has its interreflection solved (`rays_per_patch`).
#[pyfunction]
#[pyo3(signature = (
    points, normals, emitter = None, *, flux_lm = None, exitance = None, luminance = None,
    emit_objects = None, reflectance = None,
    transmittance = None, blockers = Vec::new(),
    point_sources = Vec::new(), method = "focused", resolution = 192, samples = 16384, seed = 0,
    rays_per_patch = 4096, progress = None
))]
#[allow(clippy::too_many_arguments)]
fn illuminance<'py>(
    py: Python<'py>,
    points: &Bound<'py, PyAny>,
    normals: &Bound<'py, PyAny>,
    emitter: Option<PyRef<'py, PyMesh>>,
    flux_lm: Option<f64>,
    exitance: Option<Bound<'py, PyAny>>,
    luminance: Option<f64>,
    emit_objects: Option<Vec<String>>,
    reflectance: Option<Bound<'py, PyAny>>,
    transmittance: Option<Bound<'py, PyAny>>,
    blockers: Vec<PyRef<'py, PyMesh>>,
    point_sources: Vec<PyRef<'py, PyPointSource>>,
    method: &str,
    resolution: usize,
    samples: usize,
    seed: u64,
    rays_per_patch: usize,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let queries = points_and_normals(py, points, normals)?;
    let method = self::method(py, method)?;
    check_resolution(py, resolution)?;
    if !(1..=MAX_SAMPLES).contains(&samples) {
        return Err(errors::parameter(py, format!("samples must be between 1 and {MAX_SAMPLES}, got {samples}")));
    }
    let lamp = match &emitter {
        Some(mesh) => Some(self::emitter(
            py,
            mesh,
            flux_lm,
            exitance.as_ref(),
            luminance,
            emit_objects,
            reflectance.as_ref(),
            transmittance.as_ref(),
            rays_per_patch,
            seed,
            None,
        )?),
        None => {
            if flux_lm.is_some() || exitance.is_some() || luminance.is_some() || emit_objects.is_some() {
                return Err(errors::parameter(
                    py,
                    "flux_lm, exitance, luminance and emit_objects need an emitter mesh",
                ));
            }
            None
        }
    };
    let blockers: Vec<Mesh> = blockers.iter().map(|b| b.inner.clone()).collect();
    let sources: Vec<PointSource> = point_sources.iter().map(|s| s.inner.clone()).collect();
    let params = IlluminanceParams { method, resolution, samples, seed };
    let total = queries.len() as u64;
    let first = lamp.as_ref().map_or("illuminance", |l| l.first_stage("illuminance"));
    let first_total = if first == INTERREFLECTION { 0 } else { total };
    let values = progress::run(py, progress.as_ref(), first, first_total, |monitor| {
        let scene = match &lamp {
            Some(lamp) => lamp.scene(&blockers, sources, monitor)?,
            None => {
                let blockers: Vec<&Mesh> = blockers.iter().collect();
                LightScene::new(&[], &blockers, sources)?
            }
        };
        monitor.stage("illuminance", total);
        engine_illuminance(&scene, &queries, &params, monitor)
    })?;
    Ok(PyArray1::from_vec(py, values))
}

/// The self-interception and escape efficiency of a lamp, per patch and in all.
#[pyclass(name = "Interception", module = "lampyr", frozen)]
pub struct PyInterception {
    pub inner: Interception,
}

#[pymethods]
impl PyInterception {
    /// S = Σ_p Φ_p S_p / Σ_p Φ_p: the share of the emitted flux that lands on the lamp itself.
    #[getter]
    fn self_interception(&self) -> f64 {
        self.inner.self_interception
    }
    /// 1 − S: what escapes a black lamp.
    #[getter]
    fn geometric_escape_efficiency(&self) -> f64 {
        self.inner.geometric_escape_efficiency
    }
    /// Φ_esc / Φ with the tube's reflectance and transmittance.
    #[getter]
    fn escape_efficiency(&self) -> f64 {
        self.inner.escape_efficiency
    }
    /// Φ = Σ_p M_p A_p, lm.
    #[getter]
    fn emitted_flux_lm(&self) -> f64 {
        self.inner.emitted_flux
    }
    /// Φ_esc = Σ_p A_p B_p (1 − S_p), lm.
    #[getter]
    fn escaped_flux_lm(&self) -> f64 {
        self.inner.escaped_flux
    }
    /// Φ − Φ_esc: absorbed by the lamp, lm.
    #[getter]
    fn absorbed_flux_lm(&self) -> f64 {
        self.inner.emitted_flux - self.inner.escaped_flux
    }
    /// The patch of each triangle, an (M,) uint32 array.
    #[getter]
    fn patch_of_triangle<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u32>> {
        PyArray1::from_slice(py, &self.inner.patch_of_triangle)
    }
    /// Area of each patch, m².
    #[getter]
    fn patch_area_m2<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.patch_area)
    }
    /// S_p: the share of each patch's light that lands on the lamp.
    #[getter]
    fn patch_self_interception<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.patch_self_interception)
    }
    /// S_p of each triangle's patch, an (M,) array (for `plot.mesh_values`).
    #[getter]
    fn triangle_self_interception<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let i = &self.inner;
        PyArray1::from_vec(py, i.patch_of_triangle.iter().map(|&p| i.patch_self_interception[p as usize]).collect())
    }
    /// Exitance B of each triangle after the interreflection within the lamp, lm/m²; pass it as
    /// `exitance=` to the other calls to reuse it.
    #[getter]
    fn exitance<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.exitance)
    }
    /// Number of patches.
    #[getter]
    fn patches(&self) -> usize {
        self.inner.patch_area.len()
    }
    /// Rays cast in all.
    #[getter]
    fn rays(&self) -> u64 {
        self.inner.rays
    }
    /// Iterations of the radiosity solve (0 for a black lamp).
    #[getter]
    fn iterations(&self) -> usize {
        self.inner.iterations
    }
    /// The solve's last change of B over the largest B.
    #[getter]
    fn residual(&self) -> f64 {
        self.inner.residual
    }
    fn __repr__(&self) -> String {
        format!(
            "Interception(self_interception={:.6}, escape_efficiency={:.6}, {} patches)",
            self.inner.self_interception,
            self.inner.escape_efficiency,
            self.inner.patch_area.len()
        )
    }
}

/// Self-interception and escape efficiency of a lamp mesh: rays from each patch (cells of
/// `patch_size` m, 1/600 of the area by default) over the cosine-weighted hemisphere give F_pq;
/// S = Σ Φ_p S_p / Σ Φ_p. A tube that reflects (ρ) and transmits (τ) solves
/// B_p = M_p + ρ′_p Σ_q F_pq B_q, ρ′ = ρ + τ²/(1 − ρ), and Φ_esc = Σ A_p B_p (1 − S_p).
/// Emission as for `illuminance` (1 lm when none is given).
#[pyfunction]
#[pyo3(signature = (
    emitter, *, flux_lm = None, exitance = None, luminance = None, emit_objects = None,
    reflectance = None,
    transmittance = None,
    rays_per_patch = 4096, patch_size = None, seed = 0, tolerance = 1e-12, max_iterations = 10_000,
    progress = None
))]
#[allow(clippy::too_many_arguments)]
fn self_interception<'py>(
    py: Python<'py>,
    emitter: PyRef<'py, PyMesh>,
    flux_lm: Option<f64>,
    exitance: Option<Bound<'py, PyAny>>,
    luminance: Option<f64>,
    emit_objects: Option<Vec<String>>,
    reflectance: Option<Bound<'py, PyAny>>,
    transmittance: Option<Bound<'py, PyAny>>,
    rays_per_patch: usize,
    patch_size: Option<f64>,
    seed: u64,
    tolerance: f64,
    max_iterations: usize,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<PyInterception> {
    let lamp = self::emitter(
        py,
        &emitter,
        flux_lm,
        exitance.as_ref(),
        luminance,
        emit_objects,
        reflectance.as_ref(),
        transmittance.as_ref(),
        rays_per_patch,
        seed,
        Some(1.0),
    )?;
    if !(tolerance.is_finite() && tolerance > 0.0) || max_iterations == 0 {
        return Err(errors::parameter(
            py,
            format!("tolerance must be positive and max_iterations at least 1, got {tolerance} and {max_iterations}"),
        ));
    }
    let params = InterceptionParams { rays_per_patch, patch_size, seed, tolerance, max_iterations };
    let found = progress::run(py, progress.as_ref(), "self-interception", 0, |monitor| {
        let source = SurfaceSource { mesh: &lamp.mesh, exitance: &lamp.exitance };
        let scene = LightScene::new(&[source], &[], vec![])?;
        interception(&scene, &lamp.reflectance, &lamp.transmittance, &params, monitor)
    })?;
    Ok(PyInterception { inner: found })
}

/// The far-field intensity distribution I(C, γ) = Σ_t (M_t/π) A_t max(n_t·ω, 0) v_t(ω) (cd) of a
/// lamp mesh, self-occlusion included, C planes every `c_step` degrees (0 to 360 − c_step) and γ
/// every `gamma_step` (0 to 180). `rotate_deg` turns the photometric frame (γ = 0 down, C = 0
/// along +x) into the world. ∮ I dω is the flux that escapes the lamp.
#[pyfunction]
#[pyo3(signature = (
    emitter, *, flux_lm = None, exitance = None, luminance = None, emit_objects = None,
    reflectance = None,
    transmittance = None,
    c_step = 5.0, gamma_step = 5.0, resolution = 192, rotate_deg = None, rays_per_patch = 4096,
    seed = 0, progress = None
))]
#[allow(clippy::too_many_arguments)]
fn intensity_distribution<'py>(
    py: Python<'py>,
    emitter: PyRef<'py, PyMesh>,
    flux_lm: Option<f64>,
    exitance: Option<Bound<'py, PyAny>>,
    luminance: Option<f64>,
    emit_objects: Option<Vec<String>>,
    reflectance: Option<Bound<'py, PyAny>>,
    transmittance: Option<Bound<'py, PyAny>>,
    c_step: f64,
    gamma_step: f64,
    resolution: usize,
    rotate_deg: Option<[f64; 3]>,
    rays_per_patch: usize,
    seed: u64,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<PyDistribution> {
    let lamp = self::emitter(
        py,
        &emitter,
        flux_lm,
        exitance.as_ref(),
        luminance,
        emit_objects,
        reflectance.as_ref(),
        transmittance.as_ref(),
        rays_per_patch,
        seed,
        None,
    )?;
    check_resolution(py, resolution)?;
    let orientation = rotate_deg.map(rotation);
    let planes = if c_step > 0.0 && c_step.is_finite() { (360.0 / c_step).round() as u64 } else { 0 };
    let first = lamp.first_stage("intensity distribution");
    let first_total = if first == INTERREFLECTION { 0 } else { planes };
    let d = progress::run(py, progress.as_ref(), first, first_total, |monitor| {
        let scene = lamp.scene(&[], vec![], monitor)?;
        monitor.stage("intensity distribution", planes);
        engine_intensity(&scene, c_step, gamma_step, orientation, resolution, monitor)
    })?;
    Ok(PyDistribution::wrap(d))
}

/// Near and far field along one direction.
#[pyclass(name = "DistanceCurve", module = "lampyr", frozen)]
pub struct PyDistanceCurve {
    inner: DistanceCurve,
}

#[pymethods]
impl PyDistanceCurve {
    /// The direction's C angle in the photometric frame, degrees.
    #[getter]
    fn c_deg(&self) -> f64 {
        self.inner.c_deg
    }
    /// The direction's γ angle, degrees.
    #[getter]
    fn gamma_deg(&self) -> f64 {
        self.inner.gamma_deg
    }
    /// Far-field intensity towards the direction, cd.
    #[getter]
    fn intensity_cd(&self) -> f64 {
        self.inner.intensity_cd
    }
    /// Distances from the centre of the emitters, m.
    #[getter]
    fn distance_m<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.distance_m)
    }
    /// E_near: illuminance from the whole lamp on a receiver facing it, lx.
    #[getter]
    fn near_field_lx<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.near_field_lx)
    }
    /// E_far = I / d², lx.
    #[getter]
    fn far_field_lx<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.far_field_lx)
    }
    /// Smallest sampled distance beyond which |E_far/E_near − 1| ≤ tolerance, m (None: not reached).
    #[getter]
    fn photometric_distance_m(&self) -> Option<f64> {
        self.inner.photometric_distance_m
    }
    fn __repr__(&self) -> String {
        let d = self.inner.photometric_distance_m.map_or("not reached".to_string(), |d| format!("{d:.4} m"));
        format!("DistanceCurve(C {}°, γ {}°: {d})", self.inner.c_deg, self.inner.gamma_deg)
    }
}

/// Where a lamp starts to act as a point source.
#[pyclass(name = "PhotometricDistance", module = "lampyr", frozen)]
pub struct PyPhotometricDistance {
    pub inner: PhotometricDistance,
}

#[pymethods]
impl PyPhotometricDistance {
    /// The tolerance on |E_far / E_near − 1|.
    #[getter]
    fn tolerance(&self) -> f64 {
        self.inner.tolerance
    }
    /// The largest of the directions' photometric distances, m (None if one was not reached).
    #[getter]
    fn distance_m(&self) -> Option<f64> {
        self.inner.photometric_distance_m
    }
    /// The near and far field along each direction.
    #[getter]
    fn curves(&self) -> Vec<PyDistanceCurve> {
        self.inner.curves.iter().map(|c| PyDistanceCurve { inner: c.clone() }).collect()
    }
    fn __repr__(&self) -> String {
        let d = self.inner.photometric_distance_m.map_or("not reached".to_string(), |d| format!("{d:.4} m"));
        format!("PhotometricDistance({d}, tolerance {})", self.inner.tolerance)
    }
}

/// The photometric distance: along each direction (C, γ) of `directions` (degrees; by default
/// those of `lampyr run`), near field E_near(d) and far field I(ω)/d² at `samples` distances from
/// 1.5 R to 200 R (R the radius of the sphere round the emitters); the distance beyond which they
/// agree within `tolerance`, the worst over the directions.
#[pyfunction]
#[pyo3(signature = (
    emitter, *, flux_lm = None, exitance = None, luminance = None, emit_objects = None,
    reflectance = None,
    transmittance = None,
    directions = None, samples = 24, tolerance = 0.01, method = "focused", resolution = 192,
    rotate_deg = None, rays_per_patch = 4096, seed = 0,
    progress = None
))]
#[allow(clippy::too_many_arguments)]
fn photometric_distance<'py>(
    py: Python<'py>,
    emitter: PyRef<'py, PyMesh>,
    flux_lm: Option<f64>,
    exitance: Option<Bound<'py, PyAny>>,
    luminance: Option<f64>,
    emit_objects: Option<Vec<String>>,
    reflectance: Option<Bound<'py, PyAny>>,
    transmittance: Option<Bound<'py, PyAny>>,
    directions: Option<Vec<(f64, f64)>>,
    samples: usize,
    tolerance: f64,
    method: &str,
    resolution: usize,
    rotate_deg: Option<[f64; 3]>,
    rays_per_patch: usize,
    seed: u64,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<PyPhotometricDistance> {
    let lamp = self::emitter(
        py,
        &emitter,
        flux_lm,
        exitance.as_ref(),
        luminance,
        emit_objects,
        reflectance.as_ref(),
        transmittance.as_ref(),
        rays_per_patch,
        seed,
        None,
    )?;
    let method = self::method(py, method)?;
    check_resolution(py, resolution)?;
    if !(2..=10_000).contains(&samples) {
        return Err(errors::parameter(py, format!("samples must be between 2 and 10000, got {samples}")));
    }
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(errors::parameter(py, format!("tolerance must be positive, got {tolerance}")));
    }
    let directions = directions.unwrap_or_else(|| DISTANCE_DIRECTIONS.to_vec());
    if let Some((c, g)) = directions.iter().find(|(c, g)| !c.is_finite() || !(0.0..=180.0).contains(g)) {
        return Err(errors::parameter(py, format!("direction ({c}, {g}): C must be finite and γ in [0, 180] degrees")));
    }
    let orientation = rotate_deg.map(rotation);
    let params = IlluminanceParams { method, resolution, seed, ..Default::default() };
    let first = lamp.first_stage("photometric distance");
    let found = progress::run(py, progress.as_ref(), first, 0, |monitor| {
        let scene = lamp.scene(&[], vec![], monitor)?;
        monitor.stage("photometric distance", 0);
        engine_distance(&scene, &directions, orientation, samples, tolerance, &params)
    })?;
    Ok(PyPhotometricDistance { inner: found })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPointSource>()?;
    m.add_class::<PyInterception>()?;
    m.add_class::<PyDistanceCurve>()?;
    m.add_class::<PyPhotometricDistance>()?;
    m.add_function(wrap_pyfunction!(illuminance, m)?)?;
    m.add_function(wrap_pyfunction!(self_interception, m)?)?;
    m.add_function(wrap_pyfunction!(intensity_distribution, m)?)?;
    m.add_function(wrap_pyfunction!(photometric_distance, m)?)?;
    Ok(())
}
