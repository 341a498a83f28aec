//! A scene as built from its file: plain typed data, lengths in metres, every mesh loaded, generated,
//! placed and checked.

use std::path::PathBuf;

use serde::Deserialize;

use lampyr::geometry::{DMat3, DVec3};
use lampyr::lamp::Lamp;
pub use lampyr::lighting::IlluminanceMethod;
use lampyr::lighting::Quantity;
use lampyr::photometry::IntensityDistribution;
use lampyr::Mesh;

/// Everything a run needs, in metres.
#[derive(Clone, Debug)]
pub struct SceneSetup {
    /// The scene file it was built from, as given to [`SceneFile::read`](super::SceneFile::read) or
    /// [`SceneFile::parse`](super::SceneFile::parse) (`None` for [`SceneSetup::default_scene`]).
    pub source: Option<PathBuf>,
    /// Seed for anything sampled.
    pub seed: u64,
    /// Whether emission is radiometric (W, W/m², W/(m² sr)) rather than photometric (lm, lm/m²,
    /// cd/m²); a scene is one or the other.
    pub radiometric: bool,
    pub surfaces: Vec<SurfaceSetup>,
    pub point_sources: Vec<PointSourceSetup>,
    pub receivers: Vec<ReceiverSetup>,
    pub observers: Vec<ObserverSetup>,
    pub ray_sources: Vec<RaySourceSetup>,
    pub analysis: AnalysisOptions,
    pub output: OutputOptions,
    /// The box room whose surfaces ("ceiling", "walls", "floor") close the surfaces, if any.
    pub room: Option<RoomSetup>,
    /// Interreflection between all surfaces, when asked for.
    pub radiosity: Option<RadiosityOptions>,
}

/// `[room]` as built: the room and where its corner stands.
#[derive(Clone, Debug, PartialEq)]
pub struct RoomSetup {
    pub room: lampyr::radiosity::room::Room,
    /// The corner (0, 0, 0) of the room, m.
    pub origin: DVec3,
}

/// `[radiosity]`: interreflection between every surface (the room's, the lamp's, the others').
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct RadiosityOptions {
    /// "gauss-seidel" (default) or "progressive".
    pub solver: lampyr::radiosity::Solver,
    /// Stop when the unshot flux is at most this share of the emitted flux (default 1e-4).
    pub tolerance: f64,
    /// Most sweeps (Gauss-Seidel) or shots (progressive) (default 10000).
    pub max_iterations: usize,
    /// Hemicube resolution at the patches (default 128).
    pub resolution: usize,
    /// Hemicube resolution at each lamp triangle (default 128).
    pub lamp_resolution: usize,
    /// Hemicube resolution at the receivers' points, for the light from the surfaces (default 256).
    pub receiver_resolution: usize,
    /// "auto" (default), "stored" or "on-demand" (progressive only).
    pub storage: lampyr::radiosity::Storage,
    /// Most memory the stored form factors may take, GiB (default 8).
    pub memory_limit_gib: f64,
    /// Where the stored form factors' hemicubes are rendered: "cpu" (default) or "gpu".
    pub device: lampyr::device::Device,
}

impl Default for RadiosityOptions {
    fn default() -> Self {
        RadiosityOptions {
            solver: lampyr::radiosity::Solver::GaussSeidel,
            tolerance: 1e-4,
            max_iterations: 10_000,
            resolution: 128,
            lamp_resolution: 128,
            receiver_resolution: 256,
            storage: lampyr::radiosity::Storage::Auto,
            memory_limit_gib: 8.0,
            device: lampyr::device::Device::Cpu,
        }
    }
}

/// A surface: a placed mesh with its emission and per-triangle materials.
#[derive(Clone, Debug)]
pub struct SurfaceSetup {
    pub name: String,
    /// The mesh, placed in the scene (unit, transform and flip applied), m.
    pub mesh: Mesh,
    /// The lamp model it was generated from, in the lamp's own frame (before the transform).
    pub lamp: Option<Lamp>,
    /// What the emitting triangles give off, if anything.
    pub emission: Option<Emission>,
    /// For each triangle, whether it emits (all `false` without emission).
    pub emitting: Vec<bool>,
    /// For each triangle, its diffuse reflectance ρ in [0, 1] (after part overrides).
    pub reflectance: Vec<f64>,
    /// For each triangle, its diffuse transmittance τ in [0, 1], ρ + τ ≤ 1 (after part overrides).
    pub transmittance: Vec<f64>,
    /// Largest patch edge for radiosity, m; `None`: one patch per face.
    pub patch_size_m: Option<f64>,
}

impl SurfaceSetup {
    /// Area of the emitting triangles, m².
    pub fn emitting_area_m2(&self) -> f64 {
        (0..self.mesh.len())
            .filter(|&t| self.emitting[t])
            .map(|t| {
                let [a, b, c] = self.mesh.triangle(t);
                lampyr::geometry::triangle_area(a, b, c)
            })
            .sum()
    }
}

/// How much a surface emits, uniformly and diffusely (Lambertian) over its emitting triangles, in
/// the scene's units: photometric (lm, lm/m², cd/m²) or, when [`SceneSetup::radiometric`],
/// radiometric (W, W/m², W/(m² sr)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Emission {
    /// Total flux Φ of the emitting triangles, lm (W).
    Flux(f64),
    /// Exitance M, lm/m² (W/m²).
    Exitance(f64),
    /// Luminance L, cd/m² (radiance, W/(m² sr)).
    Luminance(f64),
}

impl Emission {
    /// Exitance M of emitting triangles of total area `emitting_area_m2` (m²), lm/m² (W/m²):
    /// M = Φ / A for a flux, M for an exitance, M = π L for a Lambertian luminance L.
    pub fn exitance(&self, emitting_area_m2: f64) -> f64 {
        match *self {
            Emission::Flux(flux) => flux / emitting_area_m2,
            Emission::Exitance(exitance) => exitance,
            Emission::Luminance(luminance) => std::f64::consts::PI * luminance,
        }
    }
}

/// A point source with a luminous intensity distribution.
#[derive(Clone, Debug)]
pub struct PointSourceSetup {
    pub name: String,
    /// Position, m.
    pub position: DVec3,
    /// Luminous intensity I(C, γ), cd, in the distribution's photometric frame (γ = 0 along −z,
    /// C = 0° along +x), rescaled to the flux asked for.
    pub distribution: IntensityDistribution,
    /// Rotation R taking the photometric frame into the world: R = R_z R_y R_x of `rotate_deg`.
    pub rotation: DMat3,
    /// The luminous area its photometry file gives, or why there is none (a uniform source, a ray
    /// file, an IES opening of no shape); only glare needs it.
    pub luminous_area: std::result::Result<lampyr::glare::LuminousShape, String>,
}

/// `[[ray_source]]` as built: the file's rays placed in the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct RaySourceSetup {
    pub name: String,
    /// The ray file, as resolved.
    pub file: std::path::PathBuf,
    pub rays: lampyr::lighting::ray_source::PlacedRays,
}

/// `[[observer]]` as built: an eye whose discomfort glare is rated (UGR, CIE 117).
#[derive(Clone, Debug, PartialEq)]
pub struct ObserverSetup {
    pub name: String,
    /// The eye, m.
    pub eye: DVec3,
    /// The line of sight and the vertical of the view.
    pub view: lampyr::glare::ViewFrame,
    /// The background luminance the scene states, cd/m²; else it comes from the radiosity solve
    /// or the room.
    pub background_luminance: Option<f64>,
}

/// What kind of receiver.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum ReceiverKind {
    /// A rectangle of cells, measured at the cell centres.
    Grid,
    /// A mesh, measured at its triangles' centroids on their front sides.
    Mesh,
    /// A geodesic sphere facing inward, measured at its triangles' centroids.
    Sphere,
}

/// Where light is measured: points with their normals and the area each stands for.
#[derive(Clone, Debug)]
pub struct ReceiverSetup {
    pub name: String,
    pub kind: ReceiverKind,
    /// Measuring points, m.
    pub points: Vec<DVec3>,
    /// Unit normals of the measured side, one a point.
    pub normals: Vec<DVec3>,
    /// Area each point stands for, m²; their sum is the receiver's area.
    pub areas: Vec<f64>,
    /// The grid's shape (grids only).
    pub grid: Option<GridShape>,
    /// The mesh (mesh and sphere receivers): the points are its triangles' centroids with their
    /// face normals, in triangle order.
    pub mesh: Option<Mesh>,
    /// Whether the receiver also blocks light.
    pub occludes: bool,
    /// What its points measure (grids; planar for the others).
    pub quantity: Quantity,
    /// What it must reach, in EN 12464-1's terms (`requirement = { maintained_lx = 500,
    /// uniformity = 0.6 }`); `None` where nothing is asked.
    pub requirement: Option<Requirement>,
}

/// What a receiver must reach: the maintained mean Ē_m = MF × Ē of its quantity (lx, or W/m² in a
/// radiometric study) at least `maintained`, and the uniformity U₀ = E_min / Ē at least
/// `uniformity`. Each is checked where given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Requirement {
    pub maintained: Option<f64>,
    pub uniformity: Option<f64>,
}

impl ReceiverSetup {
    /// The receiver's area, m²: Σ areas.
    pub fn area_m2(&self) -> f64 {
        self.areas.iter().sum()
    }
}

/// A rectangular grid of `nx` × `ny` cells: point `i + nx j` is the centre of cell (i, j),
/// `centre + ((i + ½)/nx − ½) size_m[0] u_axis + ((j + ½)/ny − ½) size_m[1] v_axis`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridShape {
    pub nx: usize,
    pub ny: usize,
    /// Centre of the rectangle, m.
    pub centre: DVec3,
    /// Unit direction of `size_m[0]` (and of i).
    pub u_axis: DVec3,
    /// Unit direction of `size_m[1]` (and of j): normal × u_axis.
    pub v_axis: DVec3,
    /// Side lengths along u_axis and v_axis, m.
    pub size_m: [f64; 2],
}

impl GridShape {
    /// The unit normal of the measured side: u_axis × v_axis.
    pub fn normal(&self) -> DVec3 {
        self.u_axis.cross(self.v_axis)
    }
    /// Side of one cell along u and v, m.
    pub fn cell_size_m(&self) -> [f64; 2] {
        [self.size_m[0] / self.nx as f64, self.size_m[1] / self.ny as f64]
    }
}

/// Segments around a disk or cylinder when not given.
pub(crate) const DEFAULT_SEGMENTS: usize = 32;
/// Subdivisions of a generated sphere's icosahedron edges when not given.
pub(crate) const DEFAULT_SUBDIVISIONS: usize = 8;
/// Subdivisions of a sphere receiver's icosahedron edges when not given.
pub(crate) const DEFAULT_RECEIVER_SUBDIVISIONS: usize = 16;

/// Largest image or hemicube resolution, pixels.
pub const MAX_RESOLUTION: usize = 2048;
/// Most rays a patch for self-interception sampling.
pub const MAX_RAYS_PER_PATCH: usize = 1 << 24;

/// `[analysis]`: what is computed, and how finely.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct AnalysisOptions {
    /// Compute how much of the lamp's light it intercepts itself (default true).
    pub self_interception: bool,
    /// Compute the luminous intensity distribution (default true).
    pub intensity: bool,
    /// Step between C planes, degrees; divides 360 (default 5).
    pub c_step_deg: f64,
    /// Step between γ angles, degrees; divides 180 (default 5).
    pub gamma_step_deg: f64,
    /// Report the photometric distance, beyond which the lamp acts as a point source within a
    /// tolerance (default true).
    pub photometric_distance: bool,
    /// How illuminance on the receivers is computed (default focused).
    pub illuminance_method: IlluminanceMethod,
    /// Pixels across the lamp's image (focused) or along a hemicube face (default 384), 1 to
    /// [`MAX_RESOLUTION`].
    pub resolution: usize,
    /// The relative error the focused view aims at for each value (default 1e-3), in (0, 0.5]
    /// ([`lampyr::lighting::FocusedView::with_tolerance`]).
    pub tolerance: f64,
    /// Rays a patch for self-interception (default 4096), 1 to [`MAX_RAYS_PER_PATCH`].
    pub rays_per_patch: usize,
    /// Maintenance factor MF in (0, 1] (default 1): the report's maintained illuminance is MF times
    /// the computed (new) one, as EN 12464-1 asks.
    pub maintenance_factor: f64,
}

impl Default for AnalysisOptions {
    fn default() -> Self {
        AnalysisOptions {
            self_interception: true,
            intensity: true,
            c_step_deg: 5.0,
            gamma_step_deg: 5.0,
            photometric_distance: true,
            illuminance_method: IlluminanceMethod::Auto,
            resolution: lampyr::lighting::DEFAULT_RESOLUTION,
            tolerance: lampyr::lighting::DEFAULT_TOLERANCE,
            rays_per_patch: 4096,
            maintenance_factor: 1.0,
        }
    }
}

/// `[output]`: which files a run writes (all by default).
#[derive(Clone, Debug, Deserialize, PartialEq, Eq)]
#[serde(default, deny_unknown_fields)]
pub struct OutputOptions {
    /// A report of the results.
    pub report: bool,
    /// The intensity distribution as IES LM-63-2019.
    pub ies: bool,
    /// The intensity distribution as EULUMDAT.
    pub ldt: bool,
    /// Images of the receivers' illuminance.
    pub png: bool,
    /// The receivers' values as CSV.
    pub csv: bool,
    /// The receivers coloured by their values, as PLY.
    pub ply: bool,
    /// `report.html`, the page for a reader, built from the report and the files (needs `report`).
    pub html: bool,
}

impl Default for OutputOptions {
    fn default() -> Self {
        OutputOptions { report: true, ies: true, ldt: true, png: true, csv: true, ply: true, html: true }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn emission_gives_exitance() {
        assert!((Emission::Flux(1500.0).exitance(0.03) - 50_000.0).abs() < 1e-9);
        assert_eq!(Emission::Exitance(200.0).exitance(5.0), 200.0);
        assert!((Emission::Luminance(1000.0).exitance(5.0) - 1000.0 * PI).abs() < 1e-9);
    }

    #[test]
    fn grid_shape_normal_and_cells() {
        let g = GridShape { nx: 4, ny: 2, centre: DVec3::ZERO, u_axis: DVec3::X, v_axis: DVec3::Y, size_m: [2.0, 1.0] };
        assert_eq!(g.normal(), DVec3::Z);
        assert_eq!(g.cell_size_m(), [0.5, 0.5]);
    }
}
