//! Self-interception and escape efficiency of a lamp.
//!
//! The lamp's triangles are grouped into patches (cells of `patch_size` on a grid, split by the
//! octant of the normal and by material, so that a patch never wraps round a tube). From each patch
//! p, `rays_per_patch` rays leave stratified over its area and over the cosine-weighted hemisphere
//! (the Nusselt analog); the share that meets patch q is F_pq, and the share that meets the lamp at
//! all is the patch's self-interception S_p = Σ_q F_pq (dimensionless). The lamp's self-interception
//! is S = Σ_p Φ_p S_p / Σ_p Φ_p with Φ_p = M_p A_p the flux patch p emits.
//!
//! A black lamp loses what it intercepts: its geometric escape efficiency is 1 − S. A tube that
//! reflects (ρ) and transmits (τ) sends part of the intercepted light out again. The radiosity of
//! the lamp's own patches,
//!
//!   B_p = M_p + ρ′_p Σ_q F_pq B_q,   ρ′ = ρ + τ² / (1 − ρ),
//!
//! counts the light that enters the tube through the wall (τ), is scattered inside (each wall hit
//! reflects ρ, absorbs 1 − ρ − τ) and leaves through the wall again (τ / (1 − ρ) of it), as leaving
//! from the patch where it entered: a thin diffuse shell round a scattering cavity. The escaped flux is
//! Φ_esc = Σ_p A_p B_p (1 − S_p), and the escape efficiency Φ_esc / Σ_p Φ_p.

use rayon::prelude::*;
use rustc_hash::FxHashMap;

use super::sources::LightScene;
use crate::bvh::{offset_ray_origin, Bvh, Ray};
use crate::geometry::{orthonormal_basis, DVec3};
use crate::progress::Progress;
use crate::rng::{hash_words, Pcg32};
use crate::sampling::{sample_cosine_hemisphere, sample_triangle, stratified_grid_shape};
use crate::{Error, Result};

/// Parameters of the interception analysis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InterceptionParams {
    /// Rays from each patch.
    pub rays_per_patch: usize,
    /// Edge of the grid cells that group triangles into patches, m; `None`: cells of 1/600 of the
    /// lamp's area (about 1,500 patches on a tube lamp).
    pub patch_size: Option<f64>,
    pub seed: u64,
    /// Stop the radiosity iteration when the largest change of B is below this share of the largest B.
    pub tolerance: f64,
    pub max_iterations: usize,
}

impl Default for InterceptionParams {
    fn default() -> Self {
        InterceptionParams { rays_per_patch: 4096, patch_size: None, seed: 0, tolerance: 1e-12, max_iterations: 10_000 }
    }
}

/// Results of the interception analysis of the source meshes of a [`LightScene`].
#[derive(Clone, Debug)]
pub struct Interception {
    /// Patch of each source triangle.
    pub patch_of_triangle: Vec<u32>,
    /// Area of each patch, m².
    pub patch_area: Vec<f64>,
    /// S_p: share of the light leaving each patch that lands on the lamp.
    pub patch_self_interception: Vec<f64>,
    /// S: flux-weighted self-interception of the emitting patches.
    pub self_interception: f64,
    /// 1 − S: what escapes a black lamp.
    pub geometric_escape_efficiency: f64,
    /// Φ_esc / Φ with the tube's reflectance and transmittance.
    pub escape_efficiency: f64,
    /// Σ M_p A_p, lm.
    pub emitted_flux: f64,
    /// Σ A_p B_p (1 − S_p), lm.
    pub escaped_flux: f64,
    /// Exitance B of each source triangle (its patch's), after interreflection, lm/m².
    pub exitance: Vec<f64>,
    /// Iterations of the radiosity solve and the last relative change.
    pub iterations: usize,
    pub residual: f64,
    /// Rays cast in all.
    pub rays: u64,
}

/// Groups source triangles into patches; returns the patch of each triangle and the count.
fn group_patches(
    scene: &LightScene,
    reflectance: &[f64],
    transmittance: &[f64],
    size: Option<f64>,
) -> (Vec<u32>, usize) {
    let g = &scene.source;
    let total: f64 = g.areas.iter().sum();
    // Cells of a 600th of the area: with the split by normal, about 1,500 patches on a lamp.
    let cell = size.unwrap_or_else(|| (total / 600.0).sqrt()).max(1e-9);
    // Cell, octant of the normal, and the bits of exitance, reflectance and transmittance.
    type Key = (i64, i64, i64, u8, u64, u64, u64);
    let mut keys: FxHashMap<Key, u32> = FxHashMap::default();
    let patch = (0..g.triangles.len())
        .map(|t| {
            let c = g.centroids[t];
            let n = g.normals[t];
            let octant = u8::from(n.x >= 0.0) | u8::from(n.y >= 0.0) << 1 | u8::from(n.z >= 0.0) << 2;
            let key = (
                (c.x / cell).floor() as i64,
                (c.y / cell).floor() as i64,
                (c.z / cell).floor() as i64,
                octant,
                g.exitance[t].to_bits(),
                reflectance[t].to_bits(),
                transmittance[t].to_bits(),
            );
            let next = keys.len() as u32;
            *keys.entry(key).or_insert(next)
        })
        .collect();
    (patch, keys.len())
}

/// Self-interception and escape efficiency of the source meshes of `scene`, with the diffuse
/// `reflectance` and `transmittance` of each source triangle.
pub fn interception(
    scene: &LightScene,
    reflectance: &[f64],
    transmittance: &[f64],
    params: &InterceptionParams,
    progress: &dyn Progress,
) -> Result<Interception> {
    let g = &scene.source;
    let len = g.triangles.len();
    if reflectance.len() != len || transmittance.len() != len {
        return Err(Error::InvalidParameter(format!(
            "interception: {} reflectances and {} transmittances for {len} source triangles",
            reflectance.len(),
            transmittance.len()
        )));
    }
    for t in 0..len {
        let (r, tau) = (reflectance[t], transmittance[t]);
        if !(0.0..=1.0).contains(&r) || !(0.0..=1.0).contains(&tau) || r + tau > 1.0 + 1e-12 {
            return Err(Error::InvalidParameter(format!(
                "source triangle {t}: reflectance {r} and transmittance {tau} must lie in [0, 1] with a sum of at most 1"
            )));
        }
    }
    if params.rays_per_patch == 0 || params.rays_per_patch > 1 << 24 {
        return Err(Error::InvalidParameter(format!(
            "rays per patch must be between 1 and {}, got {}",
            1 << 24,
            params.rays_per_patch
        )));
    }
    if let Some(s) = params.patch_size {
        if !(s.is_finite() && s > 0.0) {
            return Err(Error::InvalidParameter(format!("patch size must be positive, got {s} m")));
        }
    }

    // Patches and their triangles.
    let (patch_of, patches) = group_patches(scene, reflectance, transmittance, params.patch_size);
    let mut members: Vec<Vec<u32>> = vec![Vec::new(); patches];
    for (t, &p) in patch_of.iter().enumerate() {
        members[p as usize].push(t as u32);
    }
    let patch_area: Vec<f64> = members.iter().map(|m| m.iter().map(|&t| g.areas[t as usize]).sum()).collect();
    progress.set_total(patches as u64);

    // Rays from each patch; hits counted per patch (the lamp alone shades: blockers are not the lamp).
    let triangles: Vec<[DVec3; 3]> = g.triangles.iter().map(|t| t.map(|v| g.vertices[v as usize])).collect();
    let bvh = Bvh::build(&triangles);
    let k = params.rays_per_patch;
    let rows: Vec<Vec<(u32, f64)>> = members
        .par_iter()
        .enumerate()
        .map(|(p, tris)| {
            if progress.cancelled() {
                return Err(Error::Cancelled);
            }
            let row = patch_rays(&bvh, &triangles, g, tris, &patch_of, patch_area[p], k, params.seed, p as u64);
            progress.advance(1);
            Ok(row)
        })
        .collect::<Result<_>>()?;
    let patch_si: Vec<f64> = rows.iter().map(|r| r.iter().map(|e| e.1).sum()).collect();

    // Emission per patch (every triangle of a patch shares its exitance).
    let m: Vec<f64> = members.iter().map(|m| m.first().map_or(0.0, |&t| g.exitance[t as usize])).collect();
    let rho_eff: Vec<f64> = members
        .iter()
        .map(|m| {
            let t = m[0] as usize;
            let (r, tau) = (reflectance[t], transmittance[t]);
            if r < 1.0 {
                r + tau * tau / (1.0 - r)
            } else {
                r
            }
        })
        .collect();
    let emitted: f64 = m.iter().zip(&patch_area).map(|(m, a)| m * a).sum();
    if emitted <= 0.0 {
        return Err(Error::InvalidParameter("interception: the lamp emits nothing".into()));
    }
    let si = m.iter().zip(&patch_area).zip(&patch_si).map(|((m, a), s)| m * a * s).sum::<f64>() / emitted;

    // Radiosity on the lamp's patches (Gauss-Seidel).
    let mut b = m.clone();
    let mut iterations = 0;
    let mut residual = 0.0;
    if rho_eff.iter().any(|&r| r > 0.0) {
        loop {
            iterations += 1;
            let mut change: f64 = 0.0;
            let mut largest: f64 = 0.0;
            for p in 0..patches {
                let gathered: f64 = rows[p].iter().map(|&(q, f)| f * b[q as usize]).sum();
                let new = m[p] + rho_eff[p] * gathered;
                change = change.max((new - b[p]).abs());
                largest = largest.max(new.abs());
                b[p] = new;
            }
            residual = if largest > 0.0 { change / largest } else { 0.0 };
            if residual <= params.tolerance {
                break;
            }
            if iterations >= params.max_iterations {
                return Err(Error::Solver(format!(
                    "interception: the radiosity solve did not reach a change of {:e} in {} iterations (last {residual:e}); \
                     a reflectance + transmittance near 1 converges slowly",
                    params.tolerance, params.max_iterations
                )));
            }
        }
    }
    let escaped: f64 = (0..patches).map(|p| patch_area[p] * b[p] * (1.0 - patch_si[p])).sum();
    let exitance = patch_of.iter().map(|&p| b[p as usize]).collect();
    Ok(Interception {
        patch_of_triangle: patch_of,
        patch_area,
        patch_self_interception: patch_si,
        self_interception: si,
        geometric_escape_efficiency: 1.0 - si,
        escape_efficiency: escaped / emitted,
        emitted_flux: emitted,
        escaped_flux: escaped,
        exitance,
        iterations,
        residual,
        rays: (k * patches) as u64,
    })
}

/// Casts `k` rays from a patch and returns (patch hit, share of rays) for every patch hit.
#[allow(clippy::too_many_arguments)]
fn patch_rays(
    bvh: &Bvh,
    triangles: &[[DVec3; 3]],
    g: &super::sources::SourceGeometry,
    tris: &[u32],
    patch_of: &[u32],
    area: f64,
    k: usize,
    seed: u64,
    patch: u64,
) -> Vec<(u32, f64)> {
    let mut rng = Pcg32::from_key(hash_words(&[seed, patch, 0x1a3b]));
    // Cumulative areas: ray r starts on the triangle that holds the stratified area value.
    let mut cumulative = Vec::with_capacity(tris.len());
    let mut acc = 0.0;
    for &t in tris {
        acc += g.areas[t as usize];
        cumulative.push(acc);
    }
    let (sx, sy) = stratified_grid_shape(k);
    let mut hits: FxHashMap<u32, u32> = FxHashMap::default();
    let mut cast = 0u32;
    for r in 0..k {
        let pick = ((r as f64 + rng.next_f64()) / k as f64) * area;
        let i = cumulative.partition_point(|&c| c < pick).min(tris.len() - 1);
        let t = tris[i] as usize;
        let x = sample_triangle(triangles[t], [rng.next_f64(), rng.next_f64()]);
        let n = g.normals[t];
        if n == DVec3::ZERO {
            continue;
        }
        // Directions stratified on the grid sx × sy (cells visited in a shuffled order by r).
        let cell = (r * 7919) % (sx * sy);
        let (ci, cj) = (cell % sx, cell / sx);
        let d_local = sample_cosine_hemisphere([
            (ci as f64 + rng.next_f64()) / sx as f64,
            (cj as f64 + rng.next_f64()) / sy as f64,
        ]);
        let (t1, t2) = orthonormal_basis(n);
        let dir = t1 * d_local.x + t2 * d_local.y + n * d_local.z;
        cast += 1;
        let ray = Ray { origin: offset_ray_origin(x, n), dir };
        if let Some(hit) = bvh.closest_hit(&ray, f64::INFINITY) {
            *hits.entry(patch_of[hit.triangle as usize]).or_insert(0) += 1;
        }
    }
    let mut row: Vec<(u32, f64)> = hits.into_iter().map(|(q, h)| (q, h as f64 / cast.max(1) as f64)).collect();
    row.sort_unstable_by_key(|e| e.0);
    row
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lamp::{GlobeLamp, Resolution};
    use crate::lighting::SurfaceSource;
    use crate::primitives;
    use crate::progress::Silent;
    use crate::Mesh;
    use glam::DMat4;

    fn scene_of(meshes: &[&Mesh], exitance: &[Vec<f64>]) -> LightScene {
        let sources: Vec<SurfaceSource> =
            meshes.iter().zip(exitance).map(|(m, e)| SurfaceSource { mesh: m, exitance: e }).collect();
        LightScene::new(&sources, &[], vec![]).unwrap()
    }

    #[test]
    fn a_globe_intercepts_nothing() {
        let mesh = GlobeLamp { resolution: Resolution::around(24), base: None, ..Default::default() }.mesh().unwrap();
        let e = vec![1000.0; mesh.len()];
        let scene = scene_of(&[&mesh], &[e]);
        let len = scene.source_len();
        let params = InterceptionParams { rays_per_patch: 256, ..Default::default() };
        let r = interception(&scene, &vec![0.5; len], &vec![0.3; len], &params, &Silent).unwrap();
        assert!(r.self_interception.abs() < 1e-6, "{}", r.self_interception);
        assert!((r.escape_efficiency - 1.0).abs() < 1e-6);
    }

    #[test]
    fn two_touching_long_tubes_see_each_other_as_infinite_cylinders_do() {
        // Radius 1, length 60 (aspect 30), touching along x = 0: F = 1/2 − 1/π for infinite ones.
        let radius = 1.0;
        let length = 60.0;
        let tube = |x: f64| {
            let mut m = primitives::cylinder(radius, length, 48, 240, true).unwrap();
            m.transform(DMat4::from_translation(DVec3::new(x, 0.0, 0.0)));
            m
        };
        let (a, b) = (tube(-radius), tube(radius));
        let lateral = |m: &Mesh| -> Vec<f64> {
            (0..m.len())
                .map(|t| {
                    let [p, q, r] = m.triangle(t);
                    let normal = (q - p).cross(r - p).normalize();
                    if normal.z.abs() < 0.5 {
                        1.0
                    } else {
                        0.0
                    }
                })
                .collect()
        };
        let scene = scene_of(&[&a, &b], &[lateral(&a), lateral(&b)]);
        let len = scene.source_len();
        let params = InterceptionParams { rays_per_patch: 2048, ..Default::default() };
        let r = interception(&scene, &vec![0.0; len], &vec![0.0; len], &params, &Silent).unwrap();
        let infinite = 0.5 - 1.0 / std::f64::consts::PI;
        // Near the ends a tube sees less of the other; over aspect 30 that costs about 1/30 of F or less.
        assert!(r.self_interception < infinite && r.self_interception > infinite * 0.95, "{}", r.self_interception);
        assert!((r.geometric_escape_efficiency + r.self_interception - 1.0).abs() < 1e-12);
    }

    /// Escaping share of `photons` emitted uniformly over the (equally bright) source triangles,
    /// each hit re-emitting with probability `rho`.
    fn random_walk_escape(scene: &LightScene, rho: f64, photons: usize) -> f64 {
        let triangles = &scene.scene.triangles;
        let normals = &scene.scene.normals;
        let total: f64 = scene.scene.areas.iter().sum();
        let mut cumulative = Vec::new();
        let mut acc = 0.0;
        for a in &scene.scene.areas {
            acc += a;
            cumulative.push(acc);
        }
        let mut rng = Pcg32::from_key(99);
        let point_on = |t: usize, rng: &mut Pcg32| {
            crate::sampling::sample_triangle(triangles[t], [rng.next_f64(), rng.next_f64()])
        };
        let mut escaped = 0;
        for _ in 0..photons {
            let pick = rng.next_f64() * total;
            let mut t = cumulative.partition_point(|&c| c < pick).min(triangles.len() - 1);
            let mut x = point_on(t, &mut rng);
            loop {
                let n = normals[t];
                let (t1, t2) = orthonormal_basis(n);
                let d = sample_cosine_hemisphere([rng.next_f64(), rng.next_f64()]);
                let ray = Ray { origin: offset_ray_origin(x, n), dir: t1 * d.x + t2 * d.y + n * d.z };
                match scene.scene.bvh.closest_hit(&ray, f64::INFINITY) {
                    None => {
                        escaped += 1;
                        break;
                    }
                    Some(hit) => {
                        if rng.next_f64() >= rho {
                            break;
                        }
                        t = hit.triangle as usize;
                        x = ray.origin + ray.dir * hit.t;
                    }
                }
            }
        }
        escaped as f64 / photons as f64
    }

    #[test]
    fn reflection_and_transmission_raise_the_escape() {
        let tube = |x: f64| {
            let mut m = primitives::cylinder(1.0, 10.0, 24, 20, true).unwrap();
            m.transform(DMat4::from_translation(DVec3::new(x, 0.0, 0.0)));
            m
        };
        let (a, b) = (tube(-1.05), tube(1.05));
        let e = |m: &Mesh| vec![100.0; m.len()];
        let scene = scene_of(&[&a, &b], &[e(&a), e(&b)]);
        let len = scene.source_len();
        let params = InterceptionParams { rays_per_patch: 512, ..Default::default() };
        let black = interception(&scene, &vec![0.0; len], &vec![0.0; len], &params, &Silent).unwrap();
        let grey = interception(&scene, &vec![0.4; len], &vec![0.4; len], &params, &Silent).unwrap();
        assert!((black.escape_efficiency - black.geometric_escape_efficiency).abs() < 1e-12);
        assert!(grey.escape_efficiency > black.escape_efficiency);
        // The same model by photons: each hit re-emits with probability ρ′ = 0.4 + 0.16 / 0.6 from
        // where it landed (the patch solve spreads it over the patch).
        let walk = random_walk_escape(&scene, 0.4 + 0.16 / 0.6, 200_000);
        assert!((grey.escape_efficiency / walk - 1.0).abs() < 0.01, "{} against {walk}", grey.escape_efficiency);
        assert!(grey.iterations > 1 && grey.residual <= 1e-12);
        let err = interception(&scene, &vec![0.7; len], &vec![0.4; len], &params, &Silent).unwrap_err();
        assert!(err.to_string().contains("reflectance 0.7"), "{err}");
    }
}
