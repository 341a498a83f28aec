//! A whole study of a scene (the main job): the lamp's self-interception and escape efficiency, its
//! intensity distribution and photometric distance, and the illuminance on every receiver, with the
//! report and the files that carry them ([`output`]).
//!
//! Light here is the lamp's: the emitters' exitance after the interreflection within the lamp
//! (tube reflectance and transmittance), and the point sources. Interreflection between the lamp and
//! the other surfaces is not part of this study; every other surface only blocks.

pub mod glare;
pub mod grid_view;
pub mod html;
pub mod interreflection;
pub mod names;
pub mod output;
mod pictures;
pub mod report;
pub mod requirement;

use std::time::Instant;

use crate::scene_file::{ReceiverKind, ReceiverSetup, SceneSetup};
use lampyr::lighting::distance::{photometric_distance, PhotometricDistance};
use lampyr::lighting::intensity::intensity_distribution;
use lampyr::lighting::interception::{interception, Interception, InterceptionParams};
use lampyr::lighting::ray_source::{GridCells, PlacedRays};
use lampyr::lighting::{quantity_illuminance, IlluminanceParams, LightScene, PointSource, SurfaceSource};
use lampyr::photometry::IntensityDistribution;
use lampyr::progress::Progress;
use lampyr::{Error, Mesh, Result};

/// The lamp: the emitting surfaces taken together.
#[derive(Clone, Debug)]
pub struct LampResult {
    /// Names of the emitting surfaces.
    pub surfaces: Vec<String>,
    /// Every source triangle (all triangles of the emitting surfaces), for pictures and PLY files.
    pub mesh: Mesh,
    /// Rated input power of the lamps, W, where every emitting surface is a preset lamp.
    pub input_watts: Option<f64>,
    /// Flux leaving the emitting triangles, Σ M A, lm.
    pub flux: f64,
    /// Area of the emitting triangles, m².
    pub emitting_area: f64,
    pub interception: Option<Interception>,
    /// The exitance of each source triangle after interreflection within the lamp, lm/m².
    pub exitance: Vec<f64>,
    /// Whether each source triangle emits (the tube does, a lamp's base does not).
    pub emitting: Vec<bool>,
}

impl LampResult {
    /// Flux leaving the lamp: with interception, what escapes it; else all of it, lm.
    pub fn escaped_flux(&self) -> f64 {
        self.interception.as_ref().map_or(self.flux, |i| i.escaped_flux)
    }
}

/// Illuminance on one receiver and its figures.
#[derive(Clone, Debug)]
pub struct ReceiverResult {
    pub name: String,
    pub kind: ReceiverKind,
    /// Illuminance at each point, lx.
    pub illuminance: Vec<f64>,
    /// Area each point stands for, m².
    pub areas: Vec<f64>,
    pub min: f64,
    /// Area-weighted mean, lx.
    pub mean: f64,
    pub max: f64,
    /// E_min / E_mean (0 when the mean is 0).
    pub uniformity: f64,
    /// Σ E A, lm.
    pub flux: f64,
    /// Flux received over the flux the lamp emits (surface emitters and point sources).
    pub utilisation: f64,
    /// With interreflection: the figures of the direct light alone (the values above are direct
    /// plus the light of every surface).
    pub direct: Option<Box<ReceiverResult>>,
    /// The largest and the mean estimated relative error of the direct light over the points
    /// ([`lampyr::lighting::Illuminance::relative_errors`]); `None` where the method does not
    /// estimate it, and on the totals with interreflection (see `direct`).
    pub estimated_error: Option<(f64, f64)>,
}

impl ReceiverResult {
    /// The estimated error of the direct light, whether or not these figures include
    /// interreflection (see [`ReceiverResult::estimated_error`]).
    pub fn direct_light_error(&self) -> Option<(f64, f64)> {
        self.direct.as_deref().unwrap_or(self).estimated_error
    }
}

/// Near field against far field, and the intensity distribution's own flux.
#[derive(Clone, Debug)]
pub struct IntensityResult {
    pub distribution: IntensityDistribution,
    /// ∮ I dω, lm.
    pub flux: f64,
}

/// Everything a study found.
pub struct Study {
    pub setup: SceneSetup,
    pub params: IlluminanceParams,
    /// The method that served the receivers and the photometric distance: `params.method`, with
    /// `auto` resolved for the scene ([`lampyr::lighting::IlluminanceMethod::resolve`]).
    pub method_used: lampyr::lighting::IlluminanceMethod,
    pub lamp: Option<LampResult>,
    pub intensity: Option<IntensityResult>,
    pub distance: Option<PhotometricDistance>,
    pub receivers: Vec<ReceiverResult>,
    /// The observers' glare ratings.
    pub observers: Vec<glare::ObserverResult>,
    /// Flux of the point sources, ∮ I dω, lm.
    pub point_source_flux: f64,
    /// Seconds each stage took.
    pub timings: Vec<(String, f64)>,
    /// The interreflection between all surfaces, when the scene asks for it.
    pub interreflection: Option<interreflection::InterreflectionResult>,
}

/// Directions of the photometric-distance study: (C, γ), degrees.
const DISTANCE_DIRECTIONS: [(f64, f64); 6] =
    [(0.0, 0.0), (0.0, 45.0), (0.0, 90.0), (90.0, 90.0), (0.0, 135.0), (0.0, 180.0)];

/// Memory a study takes per triangle of its surfaces and mesh receivers: the mesh, the traced scene
/// with its BVH and, for an emitter, its source geometry (750 bytes a triangle measured on an emitter
/// of a million triangles, docs/robustness.md), bytes.
pub const BYTES_PER_TRIANGLE: u64 = 768;
/// Memory a study takes per receiver point: its position, normal, area and result, and its lines of
/// the CSV and PLY files, bytes.
pub const BYTES_PER_POINT: u64 = 256;
/// Most memory a study may take; past it [`run`] refuses before any work.
pub const MAX_STUDY_BYTES: u64 = 16 << 30;

/// What a study will hold, known before it runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MemoryNeed {
    /// Triangles of the surfaces and of the mesh receivers.
    pub triangles: usize,
    /// Measuring points of every receiver.
    pub points: usize,
    /// Memory they take, by [`BYTES_PER_TRIANGLE`] and [`BYTES_PER_POINT`], bytes.
    pub bytes: u64,
}

/// The memory a study of `setup` needs.
pub fn memory_need(setup: &SceneSetup) -> MemoryNeed {
    let surfaces: usize = setup.surfaces.iter().map(|s| s.mesh.len()).sum();
    let receivers: usize = setup.receivers.iter().filter_map(|r| r.mesh.as_ref()).map(Mesh::len).sum();
    let triangles = surfaces + receivers;
    let points: usize = setup.receivers.iter().map(|r| r.points.len()).sum();
    let bytes = (triangles as u64).saturating_mul(BYTES_PER_TRIANGLE) + (points as u64).saturating_mul(BYTES_PER_POINT);
    MemoryNeed { triangles, points, bytes }
}

impl MemoryNeed {
    /// An error, stating the need, where it is past [`MAX_STUDY_BYTES`].
    pub fn check(&self) -> Result<()> {
        if self.bytes <= MAX_STUDY_BYTES {
            return Ok(());
        }
        Err(Error::InvalidParameter(format!(
            "the study needs about {:.1} GiB ({} triangles, {} receiver points), more than the {} GiB it may take",
            self.bytes as f64 / (1u64 << 30) as f64,
            self.triangles,
            self.points,
            MAX_STUDY_BYTES >> 30
        )))
    }
}

/// Runs the study of `setup`; refuses one whose [`memory_need`] is past [`MAX_STUDY_BYTES`].
pub fn run(setup: SceneSetup, progress: &dyn Progress) -> Result<Study> {
    memory_need(&setup).check()?;
    names::check_receiver_names(setup.receivers.iter().map(|r| r.name.as_str()))?;
    let mut timings = Vec::new();
    let analysis = &setup.analysis;
    let method = analysis.illuminance_method;
    let params = IlluminanceParams {
        method,
        resolution: analysis.resolution,
        seed: setup.seed,
        tolerance: analysis.tolerance,
        ..Default::default()
    };

    // Emitters, blockers and point sources.
    let started = Instant::now();
    progress.stage("scene", 0);
    let exitances: Vec<Vec<f64>> = setup
        .surfaces
        .iter()
        .map(|s| {
            let m = s.emission.map_or(0.0, |e| e.exitance(s.emitting_area_m2()));
            (0..s.mesh.len()).map(|t| if s.emitting[t] { m } else { 0.0 }).collect()
        })
        .collect();
    let is_source: Vec<bool> = setup.surfaces.iter().map(|s| s.emission.is_some()).collect();
    let sources: Vec<SurfaceSource> = setup
        .surfaces
        .iter()
        .zip(&exitances)
        .zip(&is_source)
        .filter(|(_, &src)| src)
        .map(|((s, e), _)| SurfaceSource { mesh: &s.mesh, exitance: e })
        .collect();
    let blockers: Vec<&Mesh> = setup
        .surfaces
        .iter()
        .zip(&is_source)
        .filter(|(_, &src)| !src)
        .map(|(s, _)| &s.mesh)
        .chain(setup.receivers.iter().filter(|r| r.occludes).filter_map(|r| r.mesh.as_ref()))
        .collect();
    let point_sources: Vec<PointSource> = setup
        .point_sources
        .iter()
        .map(|p| PointSource {
            name: p.name.clone(),
            position: p.position,
            distribution: p.distribution.clone(),
            orientation: Some(p.rotation),
        })
        .collect();
    let point_source_flux: f64 = setup.point_sources.iter().map(|p| p.distribution.total_flux()).sum();
    let mut scene = LightScene::new(&sources, &blockers, point_sources)?;
    // How far each ray of the ray sources goes before the scene stops it.
    let ray_flux: f64 = setup.ray_sources.iter().map(|r| r.rays.total_flux()).sum();
    let free_paths: Vec<Vec<f64>> = setup.ray_sources.iter().map(|r| r.rays.free_paths(&scene.scene.bvh)).collect();
    timings.push(("scene".to_string(), started.elapsed().as_secs_f64()));

    // The lamp: self-interception and interreflection within it.
    let mut lamp = None;
    if !sources.is_empty() && scene.emitted_flux() > 0.0 {
        let mut mesh = Mesh::default();
        let mut reflectance = Vec::new();
        let mut transmittance = Vec::new();
        let mut names = Vec::new();
        // The lamps' rated power, where every emitting surface is a preset lamp.
        let mut input_watts = Some(0.0);
        for (s, _) in setup.surfaces.iter().zip(&is_source).filter(|(_, &src)| src) {
            input_watts = input_watts.zip(s.lamp.as_ref().and_then(|l| l.nominal_power_w())).map(|(a, b)| a + b);
            mesh.append(&s.mesh);
            reflectance.extend(&s.reflectance);
            transmittance.extend(&s.transmittance);
            names.push(s.name.clone());
        }
        mesh.name = names.join("+");
        let flux = scene.emitted_flux();
        let emitting_area: f64 = scene
            .exitance()
            .iter()
            .zip(0..)
            .filter(|(m, _)| **m > 0.0)
            .map(|(_, t)| {
                let [a, b, c] = mesh.triangle(t);
                lampyr::geometry::triangle_area(a, b, c)
            })
            .sum();
        let mut result = LampResult {
            surfaces: names,
            mesh,
            input_watts,
            flux,
            emitting_area,
            interception: None,
            exitance: scene.exitance().to_vec(),
            emitting: scene.exitance().iter().map(|&m| m > 0.0).collect(),
        };
        if analysis.self_interception {
            let started = Instant::now();
            let patch_size = setup
                .surfaces
                .iter()
                .zip(&is_source)
                .filter(|(_, &src)| src)
                .filter_map(|(s, _)| s.patch_size_m)
                .reduce(f64::min);
            let p = InterceptionParams {
                rays_per_patch: analysis.rays_per_patch,
                patch_size,
                seed: setup.seed,
                ..Default::default()
            };
            // Patches are found first; the stage's total is set when known.
            progress.stage("self-interception", 0);
            let found = interception(&scene, &reflectance, &transmittance, &p, progress)?;
            scene.set_exitance(&found.exitance)?;
            result.exitance = found.exitance.clone();
            result.interception = Some(found);
            timings.push(("self_interception".to_string(), started.elapsed().as_secs_f64()));
        }
        lamp = Some(result);
    }

    // Far field, and where it starts.
    let mut intensity = None;
    let mut distance = None;
    if lamp.is_some() && analysis.intensity {
        let started = Instant::now();
        let planes = (360.0 / analysis.c_step_deg).round() as u64;
        progress.stage("intensity distribution", planes);
        let d = intensity_distribution(
            &scene,
            analysis.c_step_deg,
            analysis.gamma_step_deg,
            None,
            analysis.resolution,
            analysis.tolerance,
            progress,
        )?;
        let flux = d.total_flux();
        intensity = Some(IntensityResult { distribution: d, flux });
        timings.push(("intensity".to_string(), started.elapsed().as_secs_f64()));
        if analysis.photometric_distance {
            let started = Instant::now();
            progress.stage("photometric distance", 0);
            distance = Some(photometric_distance(&scene, &DISTANCE_DIRECTIONS, None, 24, 0.01, &params)?);
            timings.push(("photometric_distance".to_string(), started.elapsed().as_secs_f64()));
        }
    }

    // Interreflection between all surfaces.
    let mut inter = None;
    if let Some(options) = &setup.radiosity {
        let started = Instant::now();
        // The emitters' own exitance (before the lamp's interreflection: the solve does that).
        let rays: Vec<&PlacedRays> = setup.ray_sources.iter().map(|r| &r.rays).collect();
        inter = Some(interreflection::solve_scene(
            &setup.surfaces,
            &exitances,
            &scene.point_sources,
            &rays,
            options,
            progress,
        )?);
        timings.push(("radiosity".to_string(), started.elapsed().as_secs_f64()));
    }

    // Receivers.
    let total_flux = lamp.as_ref().map_or(0.0, |l| l.flux) + point_source_flux + ray_flux;
    let mut receivers = Vec::new();
    for r in &setup.receivers {
        let started = Instant::now();
        // A cylindrical quantity measures each point on its vertical planes.
        let planes = (r.points.len() * r.quantity.planes_per_point()) as u64;
        progress.stage(&format!("illuminance on {}", r.name), planes);
        let points: Vec<_> = r.points.iter().copied().zip(r.normals.iter().copied()).collect();
        let mut e = quantity_illuminance(&scene, &points, &r.quantity, &params, progress)?;
        if !setup.ray_sources.is_empty() {
            add_rays(&mut e, r, setup.ray_sources.iter().map(|s| &s.rays).zip(&free_paths));
        }
        let estimated_error = e.relative_errors();
        let mut result = receiver_result(r.name.clone(), r.kind, e.values, r.areas.clone(), total_flux)?;
        result.estimated_error = estimated_error;
        if let Some(inter) = &inter {
            progress.stage(&format!("interreflected light on {}", r.name), planes);
            let indirect = interreflection::gather(inter, r, progress)?;
            let total: Vec<f64> = result.illuminance.iter().zip(&indirect).map(|(d, i)| d + i).collect();
            let direct = result;
            result = receiver_result(r.name.clone(), r.kind, total, r.areas.clone(), total_flux)?;
            result.direct = Some(Box::new(direct));
        }
        receivers.push(result);
        timings.push((format!("illuminance_{}", r.name), started.elapsed().as_secs_f64()));
    }
    // Glare at the observers.
    let started = Instant::now();
    let mut lamps = Vec::new();
    let mut first = 0;
    for (s, _) in setup.surfaces.iter().zip(&is_source).filter(|(_, &src)| src) {
        lamps.push((s.name.clone(), first..first + s.mesh.len()));
        first += s.mesh.len();
    }
    let observers = glare::rate_observers(&setup, &mut scene, &lamps, inter.as_ref(), &params, progress)?;
    if !observers.is_empty() {
        timings.push(("glare".to_string(), started.elapsed().as_secs_f64()));
    }
    if progress.cancelled() {
        return Err(Error::Cancelled);
    }
    let method_used = params.method.resolve(&scene);
    Ok(Study {
        setup,
        params,
        method_used,
        lamp,
        intensity,
        distance,
        receivers,
        observers,
        point_source_flux,
        timings,
        interreflection: inter,
    })
}

/// Adds the light of the ray sources' rays (each with how far its rays go) to the direct light
/// `e` of receiver `r` (planar, checked when the scene was built): each point's cell gets Σ Φ / A,
/// and its estimated error (three standard errors, as the focused view's) the rays'
/// 3 √(Σ Φ²) / A in quadrature.
fn add_rays<'a>(
    e: &mut lampyr::lighting::Illuminance,
    r: &ReceiverSetup,
    sources: impl Iterator<Item = (&'a PlacedRays, &'a Vec<f64>)>,
) {
    let cells =
        r.grid.map(|g| GridCells { centre: g.centre, u: g.u_axis, v: g.v_axis, size: g.size_m, nx: g.nx, ny: g.ny });
    let triangles = r.mesh.as_ref().filter(|_| cells.is_none()).map(|mesh| lampyr::Scene::new(&[mesh]));
    for (rays, free) in sources {
        let (flux, square) = match (&cells, &triangles) {
            (Some(cells), _) => rays.onto_grid(free, cells),
            (None, Some(triangles)) => rays.onto_triangles(free, triangles),
            (None, None) => return,
        };
        for k in 0..e.values.len().min(flux.len()) {
            let a = r.areas[k];
            if a > 0.0 {
                e.values[k] += flux[k] / a;
                if let Some(errors) = e.errors.as_mut() {
                    errors[k] = errors[k].hypot(3.0 * square[k].sqrt() / a);
                }
            }
        }
    }
}

fn receiver_result(
    name: String,
    kind: ReceiverKind,
    illuminance: Vec<f64>,
    areas: Vec<f64>,
    lamp_flux: f64,
) -> Result<ReceiverResult> {
    if illuminance.is_empty() {
        return Err(Error::InvalidParameter(format!("receiver {name} has no points")));
    }
    let area: f64 = areas.iter().sum();
    let flux: f64 = illuminance.iter().zip(&areas).map(|(e, a)| e * a).sum();
    let mean = if area > 0.0 { flux / area } else { illuminance.iter().sum::<f64>() / illuminance.len() as f64 };
    let min = illuminance.iter().copied().fold(f64::INFINITY, f64::min);
    let max = illuminance.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Ok(ReceiverResult {
        name,
        kind,
        min,
        mean,
        max,
        uniformity: if mean > 0.0 { min / mean } else { 0.0 },
        flux,
        utilisation: if lamp_flux > 0.0 { flux / lamp_flux } else { 0.0 },
        illuminance,
        areas,
        direct: None,
        estimated_error: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn memory_need_counts_triangles_and_points_and_refuses_past_the_limit() {
        let setup = SceneSetup::default_scene();
        let need = memory_need(&setup);
        let triangles: usize = setup.surfaces.iter().map(|s| s.mesh.len()).sum();
        assert_eq!((need.triangles, need.points), (triangles, 625));
        assert_eq!(need.bytes, triangles as u64 * BYTES_PER_TRIANGLE + 625 * BYTES_PER_POINT);
        assert!(need.check().is_ok());
        let big = MemoryNeed { triangles: 20_000_000, points: 10_000_000, bytes: 20_000_000 * 768 + 10_000_000 * 256 };
        let err = big.check().unwrap_err().to_string();
        assert!(
            err.contains("needs about 16.7 GiB (20000000 triangles, 10000000 receiver points), more than the 16 GiB"),
            "{err}"
        );
    }
}
