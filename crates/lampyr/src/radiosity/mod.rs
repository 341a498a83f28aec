//! Radiosity with interreflection: every surface of a scene exchanges diffuse light with every other.
//!
//! Each patch p has a front and a back side, its elements e = 2p (front) and 2p + 1 (back). The
//! radiosity B_e (lm/m²) of an element is what it emits plus what it reflects of the light arriving
//! on its own side and transmits of the light arriving on the other:
//!
//!   B_e = E_e + ρ_e H_e + τ_e H_ē,   H_e = Σ_f (A_f / A_e) F_fe B_f,
//!
//! with H_e the irradiance (lx) of side e, ē the other side of the same patch and F_fe the form
//! factor from element f to element e (dimensionless). F_fe comes from a hemicube at f (the shooter's
//! view, [`crate::formfactor::Hemicube::sided_factors`]), so that the light leaving f is shared out
//! exactly: Σ_e F_fe plus the share that sees nothing (escapes through openings) is 1, and the energy
//! balance emitted = absorbed + escaped holds to rounding whatever the hemicube's resolution.
//!
//! Three kinds of surface ([`SurfaceKind`]):
//! - [`SurfaceKind::Opaque`]: a front side that reflects ρ; its back absorbs what reaches it.
//! - [`SurfaceKind::TwoSided`]: both sides reflect ρ and transmit τ to the other (a thin diffuser).
//! - [`SurfaceKind::Lamp`]: the shell of a closed emitter, as in [`crate::lighting::interception`]:
//!   its triangles are grouped into patches, each patch's form factors are the area-weighted mean of
//!   hemicubes at each of its triangles, and the light it intercepts leaves again with
//!   ρ′ = ρ + τ²/(1 − ρ) (the light that passes the wall is scattered in the cavity and comes out).
//!
//! The system is solved by shooting ([`Solver`]): progressive refinement (Cohen, Chen, Wallace &
//! Greenberg 1988), which shoots the element with the most unshot flux first, or Gauss–Seidel sweeps,
//! which shoot every element's unshot flux in turn. Both stop when the unshot flux falls below
//! `tolerance` times the emitted flux (the relative residual), or at a maximum with
//! [`Radiosity::converged`] false. Form factors are stored sparse in f32 when they fit in
//! `memory_limit` ([`plan`] says how much they take before anything is computed) or, for progressive
//! refinement, computed on demand from each shooter.

pub mod room;
mod rows;

use std::time::Instant;

use rayon::prelude::*;

use crate::device::Device;
use crate::geometry::{triangle_area, triangle_cross, DVec3};
use crate::mesh::Mesh;
use crate::progress::Progress;
use crate::{Error, Result, Scene};

pub use rows::Rows;

/// How a surface takes part in the exchange.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SurfaceKind {
    /// Front side reflects; the back absorbs.
    #[default]
    Opaque,
    /// Both sides reflect and transmit.
    TwoSided,
    /// The shell of a closed emitter (a lamp's tube): front side only, effective reflectance ρ′.
    Lamp,
}

/// A surface of a radiosity scene.
#[derive(Clone, Debug)]
pub struct RadiositySurface {
    pub name: String,
    /// Its mesh; each face is one patch (subdivide it first, [`crate::patch::subdivide`]); the
    /// triangles of a [`SurfaceKind::Lamp`] are grouped into patches by [`SystemParams::lamp_cell`].
    pub mesh: Mesh,
    pub kind: SurfaceKind,
    /// Diffuse reflectance, 0 to 1.
    pub reflectance: f64,
    /// Diffuse transmittance, 0 to 1, with reflectance + transmittance ≤ 1.
    pub transmittance: f64,
    /// Exitance of its front side, lm/m² (0: it does not emit).
    pub exitance: f64,
}

/// How the system is built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SystemParams {
    /// Hemicube resolution (pixels along the top face's edge) at the patches of ordinary surfaces.
    pub resolution: usize,
    /// Hemicube resolution at the triangles of lamps.
    pub lamp_resolution: usize,
    /// Edge of the grid cells that group a lamp's triangles into patches, m; `None`: cells of 1/600
    /// of the lamp's area, as [`crate::lighting::interception`] does.
    pub lamp_cell: Option<f64>,
}

impl Default for SystemParams {
    fn default() -> Self {
        SystemParams { resolution: 128, lamp_resolution: 128, lamp_cell: None }
    }
}

/// The solver.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Solver {
    /// Sweeps shooting every element's unshot flux in order.
    #[default]
    GaussSeidel,
    /// Progressive refinement: the element with the most unshot flux shoots next.
    Progressive,
}

impl Storage {
    pub fn name(self) -> &'static str {
        match self {
            Storage::Auto => "auto",
            Storage::Stored => "stored",
            Storage::OnDemand => "on-demand",
        }
    }
}

impl Solver {
    pub fn name(self) -> &'static str {
        match self {
            Solver::GaussSeidel => "gauss-seidel",
            Solver::Progressive => "progressive",
        }
    }
}

impl std::str::FromStr for Solver {
    type Err = Error;
    fn from_str(s: &str) -> Result<Solver> {
        match s {
            "gauss-seidel" | "gauss_seidel" | "gs" => Ok(Solver::GaussSeidel),
            "progressive" | "shooting" => Ok(Solver::Progressive),
            _ => Err(Error::InvalidParameter(format!("unknown solver {s:?} (expected gauss-seidel or progressive)"))),
        }
    }
}

/// Where the form factors live during the solve.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Storage {
    /// Stored when they fit in the memory limit; otherwise computed on demand (progressive
    /// refinement) or refused (Gauss–Seidel).
    #[default]
    Auto,
    /// Stored, or refused when they do not fit.
    Stored,
    /// Computed from each shooter when it shoots (progressive refinement only).
    OnDemand,
}

/// How the system is solved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveParams {
    pub solver: Solver,
    /// Stop when the unshot flux is at most this share of the emitted flux.
    pub tolerance: f64,
    /// Most sweeps (Gauss–Seidel) or shots (progressive refinement).
    pub max_iterations: usize,
    pub storage: Storage,
    /// Most bytes the stored form factors may take.
    pub memory_limit: u64,
    /// Where the stored form factors' hemicubes are rendered (those computed on demand always are
    /// on the CPU).
    pub device: Device,
}

impl Default for SolveParams {
    fn default() -> Self {
        SolveParams {
            solver: Solver::GaussSeidel,
            tolerance: 1e-4,
            max_iterations: 10_000,
            storage: Storage::Auto,
            memory_limit: 8 << 30,
            device: Device::Cpu,
        }
    }
}

/// The patches of a radiosity scene and the scene they see.
pub struct System {
    pub surfaces: Vec<SurfaceInfo>,
    /// Area of each patch, m².
    pub patch_area: Vec<f64>,
    /// Surface of each patch.
    pub patch_surface: Vec<u32>,
    /// Unit front normal of each patch (area-weighted).
    pub patch_normal: Vec<DVec3>,
    /// Patch of each triangle of the scene (surfaces' triangles in order).
    pub triangle_patch: Vec<u32>,
    /// Where each patch's hemicubes stand: (point, front normal, weight), `sample_start[p]..[p+1]`.
    pub samples: Vec<(DVec3, DVec3, f64)>,
    pub sample_start: Vec<u32>,
    /// Per element (2 per patch): reflectance, transmittance to the other side, exitance.
    pub reflectance: Vec<f64>,
    pub transmittance: Vec<f64>,
    pub exitance: Vec<f64>,
    /// Whether the element shoots (has a row): fronts, and backs of two-sided patches.
    pub active: Vec<bool>,
    pub scene: Scene,
    pub params: SystemParams,
}

/// One surface of a [`System`].
#[derive(Clone, Debug)]
pub struct SurfaceInfo {
    pub name: String,
    pub kind: SurfaceKind,
    pub reflectance: f64,
    pub transmittance: f64,
    pub exitance: f64,
    /// Its patches, a range of patch indices.
    pub patches: std::ops::Range<u32>,
    /// Its triangles in the scene.
    pub triangles: std::ops::Range<u32>,
    pub area: f64,
}

impl System {
    /// Number of patches.
    pub fn patch_count(&self) -> usize {
        self.patch_area.len()
    }
    /// Number of elements (two per patch).
    pub fn element_count(&self) -> usize {
        2 * self.patch_area.len()
    }
    /// Area of element `e`, m².
    pub fn element_area(&self, e: usize) -> f64 {
        self.patch_area[e / 2]
    }
    /// Flux emitted by all elements, lm.
    pub fn emitted_flux(&self) -> f64 {
        self.exitance.iter().enumerate().map(|(e, m)| m * self.element_area(e)).sum()
    }
    /// The rows' hemicube resolution at patch p, as the hemicube rounds it.
    fn resolution_of(&self, p: usize) -> usize {
        let s = &self.surfaces[self.patch_surface[p] as usize];
        let asked = if s.kind == SurfaceKind::Lamp { self.params.lamp_resolution } else { self.params.resolution };
        crate::formfactor::Hemicube::rounded_resolution(asked)
    }

    /// The hemicubes of patch p: (point, unit normal, share of the patch's area).
    fn samples_of(&self, p: usize) -> &[(DVec3, DVec3, f64)] {
        &self.samples[self.sample_start[p] as usize..self.sample_start[p + 1] as usize]
    }
}

/// Builds the system of `surfaces`.
///
/// Errors: a reflectance or transmittance outside [0, 1] or with a sum above 1, a negative or
/// non-finite exitance, a transmittance on an opaque surface, an empty scene, or a bad resolution.
pub fn build_system(surfaces: &[RadiositySurface], params: &SystemParams) -> Result<System> {
    for (name, res) in [("resolution", params.resolution), ("lamp resolution", params.lamp_resolution)] {
        if !(2..=4096).contains(&res) {
            return Err(Error::InvalidParameter(format!(
                "radiosity: hemicube {name} must be from 2 to 4096, got {res}"
            )));
        }
    }
    if let Some(c) = params.lamp_cell {
        if !(c.is_finite() && c > 0.0) {
            return Err(Error::InvalidParameter(format!("radiosity: lamp cell must be positive, got {c} m")));
        }
    }
    let mut infos = Vec::new();
    let mut patch_area = Vec::new();
    let mut patch_surface = Vec::new();
    let mut patch_normal = Vec::new();
    let mut triangle_patch = Vec::new();
    let mut samples = Vec::new();
    let mut sample_start = vec![0u32];
    let mut reflectance = Vec::new();
    let mut transmittance = Vec::new();
    let mut exitance = Vec::new();
    let mut active = Vec::new();
    for (k, s) in surfaces.iter().enumerate() {
        let (rho, tau, m) = (s.reflectance, s.transmittance, s.exitance);
        let fail = |what: String| Err(Error::InvalidParameter(format!("radiosity: surface {:?}: {what}", s.name)));
        if !(0.0..=1.0).contains(&rho) || !(0.0..=1.0).contains(&tau) || rho + tau > 1.0 + 1e-12 {
            return fail(format!(
                "reflectance {rho} and transmittance {tau} must lie in [0, 1] with a sum of at most 1"
            ));
        }
        if !(m.is_finite() && m >= 0.0) {
            return fail(format!("exitance must be zero or positive, got {m} lm/m²"));
        }
        if s.kind == SurfaceKind::Opaque && tau > 0.0 {
            return fail(format!("an opaque surface cannot transmit (transmittance {tau}); make it two-sided"));
        }
        let first_patch = patch_area.len() as u32;
        let first_triangle = triangle_patch.len() as u32;
        let corners = s.mesh.triangle_corners();
        let areas: Vec<f64> = corners.iter().map(|&[a, b, c]| triangle_area(a, b, c)).collect();
        let normals: Vec<DVec3> =
            corners.iter().map(|&[a, b, c]| triangle_cross(a, b, c).normalize_or_zero()).collect();
        let (groups, count) = match s.kind {
            SurfaceKind::Lamp => group_lamp(&corners, &normals, &areas, params.lamp_cell),
            _ => {
                let faces = &s.mesh.triangle_face;
                let mut map = rustc_hash::FxHashMap::default();
                let g: Vec<u32> = faces
                    .iter()
                    .map(|f| {
                        let next = map.len() as u32;
                        *map.entry(*f).or_insert(next)
                    })
                    .collect();
                (g, map.len())
            }
        };
        let mut members: Vec<Vec<u32>> = vec![Vec::new(); count];
        for (t, &g) in groups.iter().enumerate() {
            members[g as usize].push(t as u32);
        }
        for tris in &members {
            let area: f64 = tris.iter().map(|&t| areas[t as usize]).sum();
            let weighted: DVec3 = tris.iter().map(|&t| normals[t as usize] * areas[t as usize]).sum();
            let normal = weighted.normalize_or_zero();
            patch_area.push(area);
            patch_surface.push(k as u32);
            patch_normal.push(normal);
            match s.kind {
                SurfaceKind::Lamp => {
                    for &t in tris {
                        let [a, b, c] = corners[t as usize];
                        samples.push(((a + b + c) / 3.0, normals[t as usize], areas[t as usize] / area));
                    }
                }
                _ => {
                    let centroid: DVec3 = tris
                        .iter()
                        .map(|&t| {
                            let [a, b, c] = corners[t as usize];
                            (a + b + c) / 3.0 * areas[t as usize]
                        })
                        .sum::<DVec3>()
                        / area;
                    samples.push((centroid, normal, 1.0));
                }
            }
            sample_start.push(samples.len() as u32);
            let (front_rho, front_tau) = match s.kind {
                SurfaceKind::Lamp if rho < 1.0 => (rho + tau * tau / (1.0 - rho), 0.0),
                SurfaceKind::Lamp => (rho, 0.0),
                _ => (rho, tau),
            };
            let two = s.kind == SurfaceKind::TwoSided;
            reflectance.extend([front_rho, if two { rho } else { 0.0 }]);
            transmittance.extend([front_tau, if two { tau } else { 0.0 }]);
            exitance.extend([m, 0.0]);
            active.extend([area > 0.0 && normal != DVec3::ZERO, two && area > 0.0 && normal != DVec3::ZERO]);
        }
        triangle_patch.extend(groups.iter().map(|g| g + first_patch));
        infos.push(SurfaceInfo {
            name: s.name.clone(),
            kind: s.kind,
            reflectance: rho,
            transmittance: tau,
            exitance: m,
            patches: first_patch..patch_area.len() as u32,
            triangles: first_triangle..triangle_patch.len() as u32,
            area: areas.iter().sum(),
        });
    }
    if patch_area.is_empty() {
        return Err(Error::InvalidParameter("radiosity: the scene has no triangles".into()));
    }
    let meshes: Vec<&Mesh> = surfaces.iter().map(|s| &s.mesh).collect();
    let scene = Scene::new(&meshes);
    Ok(System {
        surfaces: infos,
        patch_area,
        patch_surface,
        patch_normal,
        triangle_patch,
        samples,
        sample_start,
        reflectance,
        transmittance,
        exitance,
        active,
        scene,
        params: *params,
    })
}

/// Groups a lamp's triangles into patches: cells of a grid, split by the octant of the normal (so
/// that a patch never wraps round a tube).
fn group_lamp(corners: &[[DVec3; 3]], normals: &[DVec3], areas: &[f64], cell: Option<f64>) -> (Vec<u32>, usize) {
    let total: f64 = areas.iter().sum();
    let cell = cell.unwrap_or_else(|| (total / 600.0).sqrt()).max(1e-9);
    let mut keys: rustc_hash::FxHashMap<(i64, i64, i64, u8), u32> = rustc_hash::FxHashMap::default();
    let groups = corners
        .iter()
        .zip(normals)
        .map(|(&[a, b, c], n)| {
            let m = (a + b + c) / 3.0;
            let octant = u8::from(n.x >= 0.0) | u8::from(n.y >= 0.0) << 1 | u8::from(n.z >= 0.0) << 2;
            let key = ((m.x / cell).floor() as i64, (m.y / cell).floor() as i64, (m.z / cell).floor() as i64, octant);
            let next = keys.len() as u32;
            *keys.entry(key).or_insert(next)
        })
        .collect();
    (groups, keys.len())
}

/// What storing the form factors takes, estimated before they are computed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plan {
    /// Rows (shooting elements).
    pub rows: usize,
    /// Mean entries per row, measured on a sample of rows.
    pub mean_entries: f64,
    /// Bytes of the stored form factors (8 per entry: a u32 index and an f32 factor).
    pub bytes: u64,
    /// Hemicubes to render (one per patch side, one per lamp triangle).
    pub hemicubes: usize,
}

/// Estimates the memory the stored form factors of `system` take, from up to 64 rows spread over
/// the elements (computed and thrown away).
pub fn plan(system: &System) -> Plan {
    let rows: Vec<usize> = (0..system.element_count()).filter(|&e| system.active[e]).collect();
    let step = (rows.len() / 64).max(1);
    let sample: Vec<usize> = rows.iter().copied().step_by(step).take(64).collect();
    let entries: usize = sample.par_iter().map_init(rows::Renderer::default, |r, &e| r.row(system, e).len()).sum();
    let mean = if sample.is_empty() { 0.0 } else { entries as f64 / sample.len() as f64 };
    let hemicubes = rows.iter().map(|&e| (system.sample_start[e / 2 + 1] - system.sample_start[e / 2]) as usize).sum();
    Plan {
        rows: rows.len(),
        mean_entries: mean,
        bytes: (mean * rows.len() as f64 * 8.0) as u64 + 24 * rows.len() as u64,
        hemicubes,
    }
}

/// Flux of one surface, lm.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceEnergy {
    pub name: String,
    pub area_m2: f64,
    pub emitted_lm: f64,
    /// Light arriving on its sides (both sides added).
    pub received_lm: f64,
    /// Light arriving straight from the emitters, before any reflection.
    pub received_direct_lm: f64,
    pub absorbed_lm: f64,
    /// Mean illuminance of its front side, lx, with interreflection and direct only.
    pub mean_illuminance_lx: f64,
    pub mean_direct_illuminance_lx: f64,
}

/// The solution.
#[derive(Clone, Debug)]
pub struct Radiosity {
    /// Radiosity (exitance) of each element, lm/m²; its luminance is B/π cd/m².
    pub radiosity: Vec<f64>,
    /// Irradiance of each element's side, lx.
    pub irradiance: Vec<f64>,
    /// Irradiance straight from the emitters, lx.
    pub direct_irradiance: Vec<f64>,
    pub surfaces: Vec<SurfaceEnergy>,
    /// Flux emitted by the surfaces and the point sources, lm.
    pub emitted_lm: f64,
    /// Of it, the point sources' (external light), lm.
    pub point_source_lm: f64,
    pub absorbed_lm: f64,
    /// Light that met nothing (left through openings).
    pub escaped_lm: f64,
    /// Light received but not yet shot when the solve stopped (counted in B, not yet passed on).
    pub unshot_lm: f64,
    /// Unshot over emitted flux.
    pub residual: f64,
    pub converged: bool,
    /// Sweeps (Gauss–Seidel) or shots (progressive refinement).
    pub iterations: usize,
    pub solver: Solver,
    /// Whether the form factors were stored (else computed on demand).
    pub stored: bool,
    /// Bytes the stored form factors took.
    pub form_factor_bytes: u64,
    pub hemicubes: usize,
    pub form_factor_seconds: f64,
    /// The device that rendered the stored form factors' hemicubes (the CPU where the GPU was asked
    /// for and there is none, and for form factors computed on demand).
    pub form_factor_device: Device,
    pub solve_seconds: f64,
}

impl Radiosity {
    /// A sentence for the user when the solve stopped short of its tolerance, else `None`.
    pub fn warning(&self, tolerance: f64) -> Option<String> {
        (!self.converged).then(|| {
            format!(
                "the radiosity solve stopped after {} {} with a residual of {:.3e}, above the tolerance {:.1e}: \
                 raise max_iterations or the tolerance",
                self.iterations,
                if self.solver == Solver::GaussSeidel { "sweeps" } else { "shots" },
                self.residual,
                tolerance
            )
        })
    }
}

/// Light that reaches the patches from sources outside the system (point sources with their
/// intensity distributions), before any reflection.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ExternalLight {
    /// Irradiance of each element (two per patch), lx.
    pub irradiance: Vec<f64>,
    /// Flux the sources emit, lm; what does not reach a patch escapes.
    pub flux: f64,
}

/// The irradiance of every element from point sources, and their flux. The flux a triangle gets
/// from a source is ∫ I(ω) V(ω) dω over the solid angle it fills: its four halved-edge parts each
/// with its exact solid angle (van Oosterom & Strackee 1983), the intensity I and the visibility V
/// (a shadow ray) at its centroid. An isotropic source in full view is exact; the side of the
/// triangle that faces the source receives.
pub fn point_source_light(system: &System, sources: &[crate::lighting::PointSource]) -> ExternalLight {
    use crate::bvh::{offset_ray_origin, Ray};
    let n = system.element_count();
    let flux = sources.iter().map(|s| s.distribution.total_flux()).sum();
    if sources.is_empty() {
        return ExternalLight { irradiance: vec![0.0; n], flux };
    }
    let scene = &system.scene;
    let per_triangle: Vec<[f64; 2]> = (0..scene.len())
        .into_par_iter()
        .map(|t| {
            let [a, b, c] = scene.triangles[t];
            let normal = scene.normals[t];
            let centroid = (a + b + c) / 3.0;
            let (ab, bc, ca) = ((a + b) / 2.0, (b + c) / 2.0, (c + a) / 2.0);
            let parts = [[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]];
            let mut sides = [0.0; 2];
            for s in sources {
                let facing = normal.dot(s.position - centroid);
                if facing == 0.0 || !facing.is_finite() {
                    continue;
                }
                let (side, n) = if facing > 0.0 { (0, normal) } else { (1, -normal) };
                for part in &parts {
                    let x = (part[0] + part[1] + part[2]) / 3.0;
                    let towards = (x - s.position).normalize_or_zero();
                    let local = match s.orientation {
                        Some(rotation) => rotation.transpose() * towards,
                        None => towards,
                    };
                    let intensity = s.distribution.intensity(local);
                    if intensity <= 0.0 {
                        continue;
                    }
                    let origin = offset_ray_origin(x, n);
                    if scene.bvh.any_hit(&Ray { origin, dir: s.position - origin }, 1.0 - 1e-9) {
                        continue;
                    }
                    sides[side] += intensity * solid_angle(part.map(|p| p - s.position));
                }
            }
            sides
        })
        .collect();
    let mut irradiance = vec![0.0; n];
    for (t, sides) in per_triangle.iter().enumerate() {
        let p = system.triangle_patch[t] as usize;
        for side in 0..2 {
            irradiance[2 * p + side] += sides[side];
        }
    }
    for (e, h) in irradiance.iter_mut().enumerate() {
        let a = system.element_area(e);
        *h = if a > 0.0 { *h / a } else { 0.0 };
    }
    ExternalLight { irradiance, flux }
}

/// The solid angle (sr) of the triangle with corners `v` (relative to the eye): van Oosterom &
/// Strackee, tan(Ω/2) = |a·(b×c)| / (abc + (a·b)c + (a·c)b + (b·c)a).
fn solid_angle(v: [DVec3; 3]) -> f64 {
    let [a, b, c] = v;
    let (la, lb, lc) = (a.length(), b.length(), c.length());
    let numerator = a.dot(b.cross(c)).abs();
    let denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    2.0 * numerator.atan2(denominator)
}

/// Solves `system`; see [`solve_with`].
pub fn solve(system: &System, params: &SolveParams, progress: &dyn Progress) -> Result<Radiosity> {
    solve_with(system, params, None, progress)
}

/// Solves `system` with the light of `external` sources added. `progress` sees the stages "form factors" (rows) and "solve" (iterations) and
/// can cancel.
///
/// Errors: a tolerance that is not positive, stored form factors above the memory limit (with
/// [`Storage::Stored`], or Gauss–Seidel), on-demand storage with Gauss–Seidel, a scene that emits
/// nothing, [`Error::Cancelled`].
pub fn solve_with(
    system: &System,
    params: &SolveParams,
    external: Option<&ExternalLight>,
    progress: &dyn Progress,
) -> Result<Radiosity> {
    if !(params.tolerance.is_finite() && params.tolerance > 0.0) {
        return Err(Error::InvalidParameter(format!(
            "radiosity: tolerance must be positive, got {}",
            params.tolerance
        )));
    }
    if params.max_iterations == 0 {
        return Err(Error::InvalidParameter("radiosity: max_iterations must be at least 1".into()));
    }
    if let Some(x) = external {
        if x.irradiance.len() != system.element_count() || !(x.flux.is_finite() && x.flux >= 0.0) {
            return Err(Error::InvalidParameter(format!(
                "radiosity: {} external irradiances for {} elements, flux {}",
                x.irradiance.len(),
                system.element_count(),
                x.flux
            )));
        }
    }
    let external_flux = external.map_or(0.0, |x| x.flux);
    let emitted = system.emitted_flux() + external_flux;
    if emitted <= 0.0 {
        return Err(Error::InvalidParameter("radiosity: nothing emits light".into()));
    }
    let stored = match (params.storage, params.solver) {
        (Storage::OnDemand, Solver::GaussSeidel) => {
            return Err(Error::Solver(
                "Gauss–Seidel needs stored form factors; use the progressive solver to compute them on demand".into(),
            ))
        }
        (Storage::OnDemand, Solver::Progressive) => false,
        (storage, solver) => {
            let plan = plan(system);
            let fits = plan.bytes <= params.memory_limit;
            progress.note(&format!(
                "radiosity: {} patches, {} hemicubes; the stored form factors will take about {} \
                 ({} rows of {:.0} entries; limit {}){}",
                system.patch_count(),
                plan.hemicubes,
                byte_size(plan.bytes),
                plan.rows,
                plan.mean_entries,
                byte_size(params.memory_limit),
                if fits || solver == Solver::GaussSeidel || storage == Storage::Stored {
                    ""
                } else {
                    ": above it, so they are computed on demand"
                }
            ));
            if !fits && (storage == Storage::Stored || solver == Solver::GaussSeidel) {
                return Err(Error::Solver(format!(
                    "the stored form factors need about {:.2} GiB ({} rows of {:.0} entries), above the limit of {:.2} GiB: \
                     raise the memory limit, make the patches larger, or use the progressive solver, which computes \
                     them on demand",
                    gib(plan.bytes),
                    plan.rows,
                    plan.mean_entries,
                    gib(params.memory_limit)
                )));
            }
            fits
        }
    };

    let t0 = Instant::now();
    let rows = if stored { Some(Rows::compute(system, params.device, progress)?) } else { None };
    let form_factor_seconds = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let mut state = State::new(system);
    if let Some(x) = external {
        state.receive_external(system, x);
    }
    let mut source = RowSource {
        system,
        stored: rows.as_ref(),
        renderer: rows::Renderer::default(),
        buffer: Vec::new(),
        hemicubes: 0,
    };

    // Light straight from the emitters.
    for e in 0..system.element_count() {
        if system.exitance[e] > 0.0 && system.active[e] {
            let flux = system.exitance[e] * system.element_area(e);
            for &(f, factor) in source.row(e) {
                state.direct[f as usize] += flux * factor as f64 / system.element_area(f as usize);
            }
        }
    }

    let mut iterations = 0;
    let mut converged = state.unshot_flux() <= params.tolerance * emitted;
    match params.solver {
        Solver::GaussSeidel => {
            progress.stage("solve", 0);
            while !converged && iterations < params.max_iterations {
                if progress.cancelled() {
                    return Err(Error::Cancelled);
                }
                for e in 0..system.element_count() {
                    if state.unshot[e] > 0.0 && system.active[e] {
                        state.shoot(system, e, source.row(e));
                    }
                }
                iterations += 1;
                progress.advance(1);
                converged = state.unshot_flux() <= params.tolerance * emitted;
            }
        }
        Solver::Progressive => {
            progress.stage("solve", 0);
            let areas: Vec<f64> = (0..system.element_count()).map(|e| system.element_area(e)).collect();
            while !converged && iterations < params.max_iterations {
                if iterations % 64 == 0 && progress.cancelled() {
                    return Err(Error::Cancelled);
                }
                let (e, _) = state
                    .unshot
                    .iter()
                    .zip(&areas)
                    .enumerate()
                    .map(|(e, (u, a))| (e, u * a))
                    .fold((0, 0.0), |best, x| if x.1 > best.1 { x } else { best });
                state.shoot(system, e, source.row(e));
                iterations += 1;
                if iterations % 64 == 0 {
                    progress.advance(64);
                    converged = state.unshot_flux() <= params.tolerance * emitted;
                }
            }
            converged = state.unshot_flux() <= params.tolerance * emitted;
        }
    }
    let solve_seconds = t1.elapsed().as_secs_f64();
    let unshot = state.unshot_flux();

    // Per surface.
    let mut surfaces = Vec::new();
    let mut absorbed_total = 0.0;
    for s in &system.surfaces {
        let mut energy = SurfaceEnergy {
            name: s.name.clone(),
            area_m2: s.area,
            emitted_lm: 0.0,
            received_lm: 0.0,
            received_direct_lm: 0.0,
            absorbed_lm: 0.0,
            mean_illuminance_lx: 0.0,
            mean_direct_illuminance_lx: 0.0,
        };
        let mut front = (0.0, 0.0);
        for p in s.patches.clone() {
            for e in [2 * p as usize, 2 * p as usize + 1] {
                let a = system.element_area(e);
                energy.emitted_lm += system.exitance[e] * a;
                energy.received_lm += state.received[e];
                energy.received_direct_lm += state.direct[e] * a;
                energy.absorbed_lm += state.absorbed[e];
            }
            let a = system.patch_area[p as usize];
            front.0 += state.received[2 * p as usize];
            front.1 += state.direct[2 * p as usize] * a;
        }
        if s.area > 0.0 {
            energy.mean_illuminance_lx = front.0 / s.area;
            energy.mean_direct_illuminance_lx = front.1 / s.area;
        }
        absorbed_total += energy.absorbed_lm;
        surfaces.push(energy);
    }
    let irradiance = (0..system.element_count()).map(|e| state.received[e] / system.element_area(e)).collect();
    let hemicubes = match &rows {
        Some(r) => r.hemicubes,
        None => source.hemicubes,
    };
    Ok(Radiosity {
        radiosity: state.radiosity,
        irradiance,
        direct_irradiance: state.direct,
        surfaces,
        emitted_lm: emitted,
        point_source_lm: external_flux,
        absorbed_lm: absorbed_total,
        escaped_lm: state.escaped,
        unshot_lm: unshot,
        residual: unshot / emitted,
        converged,
        iterations,
        solver: params.solver,
        stored,
        form_factor_bytes: rows.as_ref().map_or(0, |r| r.bytes()),
        hemicubes,
        form_factor_seconds,
        form_factor_device: rows.as_ref().map_or(Device::Cpu, |r| r.device),
        solve_seconds,
    })
}

fn gib(bytes: u64) -> f64 {
    bytes as f64 / (1u64 << 30) as f64
}

/// "12.3 MiB", "2.34 GiB".
pub fn byte_size(bytes: u64) -> String {
    if bytes >= 1 << 30 {
        format!("{:.2} GiB", gib(bytes))
    } else {
        format!("{:.1} MiB", bytes as f64 / (1u64 << 20) as f64)
    }
}

/// Each shooter's row: the stored one, or one rendered on demand.
struct RowSource<'a> {
    system: &'a System,
    stored: Option<&'a Rows>,
    renderer: rows::Renderer,
    buffer: Vec<(u32, f32)>,
    /// Hemicubes rendered on demand.
    hemicubes: usize,
}

impl RowSource<'_> {
    fn row(&mut self, e: usize) -> &[(u32, f32)] {
        match self.stored {
            Some(rows) => rows.row(e),
            None => {
                self.buffer = self.renderer.row(self.system, e);
                let p = e / 2;
                self.hemicubes += (self.system.sample_start[p + 1] - self.system.sample_start[p]) as usize;
                &self.buffer
            }
        }
    }
}

/// The shooting state, per element.
struct State {
    area: Vec<f64>,
    radiosity: Vec<f64>,
    unshot: Vec<f64>,
    /// Flux received, lm.
    received: Vec<f64>,
    /// Irradiance straight from the emitters, lx.
    direct: Vec<f64>,
    /// Flux absorbed, lm.
    absorbed: Vec<f64>,
    escaped: f64,
}

impl State {
    fn new(system: &System) -> State {
        let n = system.element_count();
        let unshot = (0..n).map(|e| if system.active[e] { system.exitance[e] } else { 0.0 }).collect();
        State {
            area: (0..n).map(|e| system.element_area(e)).collect(),
            radiosity: system.exitance.clone(),
            unshot,
            received: vec![0.0; n],
            direct: vec![0.0; n],
            absorbed: vec![0.0; n],
            escaped: 0.0,
        }
    }

    /// Light from outside the system arrives: each element absorbs, reflects and transmits it as
    /// if shot; what reaches no element escapes.
    fn receive_external(&mut self, system: &System, x: &ExternalLight) {
        let mut landed = 0.0;
        for (f, &h) in x.irradiance.iter().enumerate() {
            if h <= 0.0 {
                continue;
            }
            let a = self.area[f];
            let phi = h * a;
            landed += phi;
            self.received[f] += phi;
            self.direct[f] += h;
            let reflected = system.reflectance[f] * phi;
            let transmitted = system.transmittance[f] * phi;
            self.absorbed[f] += phi - reflected - transmitted;
            if reflected > 0.0 {
                self.radiosity[f] += reflected / a;
                self.unshot[f] += reflected / a;
            }
            if transmitted > 0.0 {
                self.radiosity[f ^ 1] += transmitted / a;
                self.unshot[f ^ 1] += transmitted / a;
            }
        }
        self.escaped += x.flux - landed;
    }

    /// Flux received but not yet passed on, lm.
    fn unshot_flux(&self) -> f64 {
        self.unshot.iter().zip(&self.area).map(|(u, a)| u * a).sum()
    }

    /// Element `e` shoots its unshot flux along `row`: each receiver absorbs, reflects (to its own
    /// unshot) and transmits (to its other side's); what the row misses escapes.
    fn shoot(&mut self, system: &System, e: usize, row: &[(u32, f32)]) {
        let flux = self.unshot[e] * self.area[e];
        self.unshot[e] = 0.0;
        let mut sent = 0.0;
        for &(f, factor) in row {
            let f = f as usize;
            let phi = flux * factor as f64;
            sent += phi;
            self.received[f] += phi;
            let reflected = system.reflectance[f] * phi;
            let transmitted = system.transmittance[f] * phi;
            self.absorbed[f] += phi - reflected - transmitted;
            let a = self.area[f];
            if reflected > 0.0 {
                self.radiosity[f] += reflected / a;
                self.unshot[f] += reflected / a;
            }
            if transmitted > 0.0 {
                self.radiosity[f ^ 1] += transmitted / a;
                self.unshot[f ^ 1] += transmitted / a;
            }
        }
        self.escaped += flux - sent;
    }
}

#[cfg(test)]
mod tests;
