//! The radiosity system: the patches of every surface, each with two elements (its sides), their
//! reflectance, transmittance and exitance, and where their hemicubes stand. Built once by
//! [`build_system`], which checks every surface; its fields are private to `radiosity`, so that
//! the arrays always agree (two elements a patch, one patch a triangle).

use super::{RadiositySurface, SurfaceKind, SystemParams};
use crate::geometry::{triangle_area, triangle_cross, DVec3};
use crate::mesh::Mesh;
use crate::{Error, Result, Scene};

/// The patches of a radiosity scene and the scene they see.
pub struct System {
    pub(super) surfaces: Vec<SurfaceInfo>,
    /// Area of each patch, m².
    pub(super) patch_area: Vec<f64>,
    /// Surface of each patch.
    pub(super) patch_surface: Vec<u32>,
    /// Unit front normal of each patch (area-weighted).
    pub(super) patch_normal: Vec<DVec3>,
    /// Patch of each triangle of the scene (surfaces' triangles in order).
    pub(super) triangle_patch: Vec<u32>,
    /// Where each patch's hemicubes stand: (point, front normal, weight), `sample_start[p]..[p+1]`.
    pub(super) samples: Vec<(DVec3, DVec3, f64)>,
    pub(super) sample_start: Vec<u32>,
    /// Per element (2 per patch): reflectance, transmittance to the other side, exitance.
    pub(super) reflectance: Vec<f64>,
    pub(super) transmittance: Vec<f64>,
    pub(super) exitance: Vec<f64>,
    /// Whether the element shoots (has a row): fronts, and backs of two-sided patches.
    pub(super) active: Vec<bool>,
    pub(super) scene: Scene,
    pub(super) params: SystemParams,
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
    /// The surfaces, in the order given.
    pub fn surfaces(&self) -> &[SurfaceInfo] {
        &self.surfaces
    }
    /// Area of each patch, m².
    pub fn patch_areas(&self) -> &[f64] {
        &self.patch_area
    }
    /// Surface of each patch.
    pub fn patch_surfaces(&self) -> &[u32] {
        &self.patch_surface
    }
    /// Unit front normal of each patch (area-weighted).
    pub fn patch_normals(&self) -> &[DVec3] {
        &self.patch_normal
    }
    /// Patch of each triangle of the scene (the surfaces' triangles in order).
    pub fn triangle_patches(&self) -> &[u32] {
        &self.triangle_patch
    }
    /// Reflectance of each element (for a lamp's front, the effective ρ′).
    pub fn reflectances(&self) -> &[f64] {
        &self.reflectance
    }
    /// Exitance of each element, lm/m².
    pub fn exitances(&self) -> &[f64] {
        &self.exitance
    }
    /// The scene of every surface's triangles, which the hemicubes see.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }
    /// The parameters the system was built with.
    pub fn params(&self) -> &SystemParams {
        &self.params
    }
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
    pub(super) fn resolution_of(&self, p: usize) -> usize {
        let s = &self.surfaces[self.patch_surface[p] as usize];
        let asked = if s.kind == SurfaceKind::Lamp { self.params.lamp_resolution } else { self.params.resolution };
        crate::formfactor::Hemicube::rounded_resolution(asked)
    }

    /// The hemicubes of patch p: (point, unit normal, share of the patch's area).
    pub(super) fn samples_of(&self, p: usize) -> &[(DVec3, DVec3, f64)] {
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
