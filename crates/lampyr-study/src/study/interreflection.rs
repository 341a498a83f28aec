//! The radiosity stage of a study: every surface of the scene (the room's, the lamp's, the others')
//! exchanges light ([`lampyr::radiosity`]), and each receiver gets, on top of the lamp's direct light,
//! the light of every surface it sees.
//!
//! The scene's surfaces become radiosity surfaces: the emitting triangles of a surface a lamp shell
//! ([`SurfaceKind::Lamp`]), its other triangles (the lamp's base) and every other surface opaque, or
//! two-sided where they transmit; surfaces with a `patch_size_m` are subdivided to it.
//!
//! At a receiving point the light from the surfaces is gathered with a hemicube of
//! `receiver_resolution`: Σ_e F_{p→e} B_e over the elements it sees, the lamps' surfaces (every
//! triangle of a surface that emits: the tube and its base) left out, since their light reaches the
//! point as direct light (computed exactly, with the lamp's self-shadowing and the interreflection
//! within the lamp). What a lamp reflects of the room's light back into the room is in the solve (it
//! lights the surfaces) but not gathered at the points from the lamp itself: a lamp covers well under
//! 1e-3 of a point's hemisphere and reflects part of the little light that reaches it, so this
//! leaves out far less than 1e-3 of the indirect light.

use crate::scene_file::{RadiosityOptions, ReceiverSetup, SurfaceSetup};
use lampyr::formfactor::{Hemicube, Weighting};
use lampyr::geometry::DVec3;
use lampyr::lighting::quantity;
use lampyr::progress::Progress;
use lampyr::radiosity::{self, Radiosity, RadiositySurface, SolveParams, SurfaceKind, System, SystemParams};
use lampyr::{Error, Mesh, Result};
use rayon::prelude::*;

/// The solve and what it gave.
pub struct InterreflectionResult {
    pub options: RadiosityOptions,
    pub system: System,
    pub solution: Radiosity,
    /// Source surface (index into the scene's surfaces) of each radiosity surface.
    pub surface_of: Vec<usize>,
    /// Whether each radiosity surface is part of a lamp (a scene surface that emits): its light
    /// reaches the receivers as direct light.
    pub part_of_lamp: Vec<bool>,
    /// The mesh of each radiosity surface (its triangles are the system's, in order).
    pub meshes: Vec<Mesh>,
}

/// The radiosity surfaces of the scene's `surfaces`, with `exitance` per triangle (lm/m²), and for
/// each the scene surface it came from.
pub fn radiosity_surfaces(
    surfaces: &[SurfaceSetup],
    exitance: &[Vec<f64>],
) -> Result<(Vec<RadiositySurface>, Vec<usize>)> {
    let mut out = Vec::new();
    let mut from = Vec::new();
    for (k, s) in surfaces.iter().enumerate() {
        // Groups of triangles alike in emission and material, in order of first appearance.
        let mut keys: Vec<(u64, u64, u64)> = Vec::new();
        let mut group = vec![0usize; s.mesh.len()];
        for t in 0..s.mesh.len() {
            let key = (exitance[k][t].to_bits(), s.reflectance[t].to_bits(), s.transmittance[t].to_bits());
            group[t] = match keys.iter().position(|&x| x == key) {
                Some(g) => g,
                None => {
                    keys.push(key);
                    keys.len() - 1
                }
            };
        }
        for (g, &(m, rho, tau)) in keys.iter().enumerate() {
            let (m, rho, tau) = (f64::from_bits(m), f64::from_bits(rho), f64::from_bits(tau));
            let mut mesh = s.mesh.select(|t| group[t] == g);
            let kind = if m > 0.0 {
                SurfaceKind::Lamp
            } else if tau > 0.0 {
                SurfaceKind::TwoSided
            } else {
                SurfaceKind::Opaque
            };
            if kind != SurfaceKind::Lamp {
                if let Some(size) = s.patch_size_m {
                    mesh = lampyr::patch::subdivide(&mesh, size)
                        .map_err(|e| Error::InvalidParameter(format!("surface {:?}: {e}", s.name)))?;
                }
            }
            let name = if keys.len() == 1 {
                s.name.clone()
            } else {
                let object = mesh
                    .triangle_object
                    .first()
                    .and_then(|&o| mesh.objects.get(o as usize))
                    .map(|o| o.name.clone())
                    .unwrap_or_else(|| format!("part {g}"));
                format!("{}/{object}", s.name)
            };
            mesh.name = name.clone();
            out.push(RadiositySurface { name, mesh, kind, reflectance: rho, transmittance: tau, exitance: m });
            from.push(k);
        }
    }
    Ok((out, from))
}

/// Builds and solves the radiosity system of the scene, the point sources' and the ray sources'
/// light included.
pub fn solve_scene(
    surfaces: &[SurfaceSetup],
    exitance: &[Vec<f64>],
    point_sources: &[lampyr::lighting::PointSource],
    rays: &[&lampyr::lighting::ray_source::PlacedRays],
    options: &RadiosityOptions,
    progress: &dyn Progress,
) -> Result<InterreflectionResult> {
    let (rsurfaces, surface_of) = radiosity_surfaces(surfaces, exitance)?;
    progress.stage("radiosity patches", 0);
    let system = radiosity::build_system(
        &rsurfaces,
        &SystemParams { resolution: options.resolution, lamp_resolution: options.lamp_resolution, lamp_cell: None },
    )?;
    let params = SolveParams {
        solver: options.solver,
        tolerance: options.tolerance,
        max_iterations: options.max_iterations,
        storage: options.storage,
        memory_limit: (options.memory_limit_gib * (1u64 << 30) as f64) as u64,
        device: options.device,
    };
    let mut external = (!point_sources.is_empty()).then(|| {
        progress.stage("point sources on the patches", 0);
        radiosity::point_source_light(&system, point_sources)
    });
    for r in rays {
        progress.stage("rays on the patches", 0);
        let light = radiosity::ray_light(&system, r);
        external = Some(match external {
            Some(e) => e.plus(&light),
            None => light,
        });
    }
    let solution = radiosity::solve_with(&system, &params, external.as_ref(), progress)?;
    let part_of_lamp = surface_of.iter().map(|&k| surfaces[k].emission.is_some()).collect();
    let meshes = rsurfaces.into_iter().map(|s| s.mesh).collect();
    Ok(InterreflectionResult { options: options.clone(), system, solution, surface_of, part_of_lamp, meshes })
}

/// The light of the surfaces (the lamps' own surfaces left out) at each point of `receiver`, lx,
/// in the receiver's quantity.
pub fn gather(result: &InterreflectionResult, receiver: &ReceiverSetup, progress: &dyn Progress) -> Result<Vec<f64>> {
    let points: Vec<(DVec3, DVec3)> = receiver.points.iter().copied().zip(receiver.normals.iter().copied()).collect();
    // A cylindrical or vertical quantity is gathered on its vertical planes and combined.
    let (planes, weights) = quantity::expand(&receiver.quantity, &points);
    gather_planar(result, &planes, progress).map(|v| quantity::combine(&v, &weights))
}

/// The light of the surfaces (the lamps' own surfaces left out) on the plane of each
/// `(point, unit normal)`, lx.
pub fn gather_planar(
    result: &InterreflectionResult,
    planes: &[(DVec3, DVec3)],
    progress: &dyn Progress,
) -> Result<Vec<f64>> {
    let system = &result.system;
    let b = &result.solution.radiosity;
    let lamp: Vec<bool> = system.patch_surfaces().iter().map(|&s| result.part_of_lamp[s as usize]).collect();
    let resolution = result.options.receiver_resolution;
    planes
        .par_chunks(64)
        .map_init(
            || Hemicube::new(resolution, Weighting::DeltaFormFactor),
            |cube, chunk| {
                if progress.cancelled() {
                    return Err(Error::Cancelled);
                }
                let values: Vec<f64> = chunk
                    .iter()
                    .map(|&(p, n)| {
                        let mut e = 0.0;
                        cube.sided_factors(system.scene(), p, n, &mut |t, front, w| {
                            let patch = system.triangle_patches()[t as usize] as usize;
                            if !lamp[patch] {
                                e += w * b[2 * patch + usize::from(!front)];
                            }
                        });
                        e
                    })
                    .collect();
                progress.advance(chunk.len() as u64);
                Ok(values)
            },
        )
        .collect::<Result<Vec<Vec<f64>>>>()
        .map(|v| v.concat())
}

/// The largest front-side illuminance of the surfaces that are not part of a lamp (the top of a
/// colour scale: a lamp's own tube is far brighter than anything it lights), lx; at least 1e-12.
pub fn room_illuminance_max(result: &InterreflectionResult) -> f64 {
    let system = &result.system;
    (0..system.patch_count())
        .filter(|&p| !result.part_of_lamp[system.patch_surfaces()[p] as usize])
        .map(|p| result.solution.irradiance[2 * p])
        .fold(0.0, f64::max)
        .max(1e-12)
}

/// Per-vertex values of every radiosity surface, merged into one mesh for files: (mesh, luminance
/// of the front side cd/m², illuminance of the front side lx), per vertex (area-weighted means of
/// the patches around it, within each surface).
pub fn room_mesh(result: &InterreflectionResult) -> (Mesh, Vec<f64>, Vec<f64>) {
    let system = &result.system;
    let mut mesh = Mesh::default();
    let mut luminance = Vec::new();
    let mut illuminance = Vec::new();
    for (s, part) in system.surfaces().iter().zip(&result.meshes) {
        let patch = |t: usize| 2 * system.triangle_patches()[s.triangles.start as usize + t] as usize;
        let lum: Vec<f64> =
            (0..part.len()).map(|t| result.solution.radiosity[patch(t)] / std::f64::consts::PI).collect();
        let ill: Vec<f64> = (0..part.len()).map(|t| result.solution.irradiance[patch(t)]).collect();
        luminance.extend(part.vertex_means(&lum));
        illuminance.extend(part.vertex_means(&ill));
        mesh.append(part);
    }
    mesh.name = "room".into();
    (mesh, luminance, illuminance)
}
