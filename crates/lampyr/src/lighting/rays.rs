//! Rays that leave a lamp, for ray files (IES TM-25): a sample of the light its source meshes send
//! out after the interreflection within them, less what the lamp intercepts.
//!
//! Each attempt picks a source triangle with probability A_t B_t / Σ A B (B the exitance after the
//! interreflection, so the light the tube reflects and transmits is in it), a point uniform on it
//! and a direction from the cosine-weighted hemisphere over its front (a Lambertian emitter), and
//! traces the ray against the lamp's own triangles; a ray that meets none escapes. The sampling
//! stops at the n-th escaping ray, after N attempts, so N is negative-binomial and
//! p = (n − 1)/(N − 1) estimates the share that escapes without bias. Every ray carries the same
//! flux, Σ A B · p / n, so that the rays' total Σ A B · p estimates the escaped flux Φ_esc, with
//! the standard error Σ A B √(p (1 − p) / N).
//!
//! Attempts come in blocks of [`BLOCK`], each with its own random stream keyed by the seed and
//! the block's index, and the rays are kept in block order up to the one that makes the count: the
//! result does not depend on the number of threads.

use rayon::prelude::*;

use super::sources::LightScene;
use crate::bvh::{offset_ray_origin, Bvh, Ray};
use crate::geometry::{orthonormal_basis, DVec3};
use crate::photometry::tm25::{now_iso8601, LuminousRays, RaySet};
use crate::progress::Progress;
use crate::rng::{hash_words, Pcg32};
use crate::sampling::{sample_cosine_hemisphere, sample_triangle};
use crate::{Error, Result};

/// Attempts of one block.
pub const BLOCK: usize = 4096;
/// Most rays one sample may hold (1.7 GB in memory with their ray file, a 560 MB file): the
/// largest vendor files hold 20 million.
pub const MAX_RAYS: usize = 20_000_000;
/// The sampling stops with an error when fewer than this share of the attempts escape.
pub const MIN_ESCAPE: f64 = 1e-4;

/// Escaping rays of a lamp.
#[derive(Clone, Debug)]
pub struct EscapingRays {
    /// Start points on the lamp's surface, m.
    pub origins: Vec<DVec3>,
    /// Unit directions.
    pub directions: Vec<DVec3>,
    /// The flux of each ray, lm: Σ A B · p / n, p = (n − 1)/(N − 1).
    pub flux_per_ray: f64,
    /// Rays traced, escaping or not.
    pub attempts: u64,
    /// Σ A B: the flux leaving the source triangles after the interreflection within them, lm.
    pub leaving_flux: f64,
}

impl EscapingRays {
    /// The rays' total flux, lm: the estimate of the escaped flux.
    pub fn total_flux(&self) -> f64 {
        self.flux_per_ray * self.origins.len() as f64
    }

    /// The standard error of [`EscapingRays::total_flux`], lm.
    pub fn standard_error(&self) -> f64 {
        let p = escape_share(self.origins.len(), self.attempts);
        self.leaving_flux * (p * (1.0 - p) / self.attempts.max(1) as f64).sqrt()
    }

    /// Bytes `rays` rays take in memory with their ray file: start and direction (48 bytes), the
    /// file's 28 and the flux of each (8).
    pub fn memory_bytes(rays: usize) -> u64 {
        rays as u64 * (2 * std::mem::size_of::<DVec3>() as u64 + 28 + 8)
    }

    /// These rays as a photometric TM-25 ray file (start points in mm, luminous flux per ray),
    /// its description filled in from `about`, created now.
    pub fn ray_set(&self, about: &RaysOfLamp) -> Result<RaySet> {
        let version = env!("CARGO_PKG_VERSION");
        let description = [
            about.name.clone(),
            "unknown".into(),
            format!("lampyr {version}"),
            format!("lampyr {version}"),
            format!(
                "lampyr {version}: {} rays sampled from the lamp's geometry ({} traced, seed {}), its \
                 self-interception and the tube's reflectance {} and transmittance {} included",
                self.origins.len(),
                self.attempts,
                about.seed,
                about.reflectance,
                about.transmittance
            ),
            "none: a simulation".into(),
            format!(
                "{} lm leaving the emitting surface before the interreflection within the lamp",
                about.emitted_flux
            ),
            format!(
                "luminous flux of the rays {:.6} lm, standard error {:.3e} lm; start points on the lamp's surface",
                self.total_flux(),
                self.standard_error()
            ),
            about.data_reference.clone(),
        ];
        let flux = vec![self.flux_per_ray; self.origins.len()];
        let rays = LuminousRays { origins: &self.origins, directions: &self.directions, flux: &flux };
        RaySet::luminous(rays, description, now_iso8601())
    }
}

/// What a lamp's ray file says about the lamp and how its rays were made.
#[derive(Clone, Debug, Default)]
pub struct RaysOfLamp {
    /// The light source's name (4.7.3.1).
    pub name: String,
    /// The flux leaving the emitting surface before the interreflection within the lamp, lm.
    pub emitted_flux: f64,
    /// The tube's reflectance and transmittance, as given (a number, or "per triangle").
    pub reflectance: String,
    pub transmittance: String,
    pub seed: u64,
    /// The lamp's geometry: its mesh file, say (4.7.3.9).
    pub data_reference: String,
}

/// `rays` rays that leave the source meshes of `scene` (the blockers of the scene play no part:
/// a ray file describes the lamp alone), from the random streams of `seed`.
pub fn escaping_rays(scene: &LightScene, rays: usize, seed: u64, progress: &dyn Progress) -> Result<EscapingRays> {
    if rays == 0 || rays > MAX_RAYS {
        return Err(Error::InvalidParameter(format!(
            "the number of rays must be between 1 and {MAX_RAYS}, got {rays}"
        )));
    }
    let g = &scene.source;
    let weights: Vec<f64> = (0..g.triangles.len())
        .map(|t| if g.normals[t] == DVec3::ZERO { 0.0 } else { g.areas[t] * g.exitance[t] })
        .collect();
    let leaving: f64 = weights.iter().sum();
    if !(leaving > 0.0 && leaving.is_finite()) {
        return Err(Error::InvalidParameter("the lamp emits nothing: no rays can leave it".into()));
    }
    let mut cumulative = Vec::with_capacity(weights.len());
    let mut acc = 0.0;
    for w in &weights {
        acc += w;
        cumulative.push(acc);
    }
    let triangles: Vec<[DVec3; 3]> = g.triangles.iter().map(|t| t.map(|v| g.vertices[v as usize])).collect();
    let bvh = Bvh::build(&triangles);

    // One block's escaping rays and the index of each within the block.
    let block = |b: u64| -> Vec<(u32, DVec3, DVec3)> {
        let mut rng = Pcg32::from_key(hash_words(&[seed, b, 0x7a25]));
        let mut out = Vec::new();
        for k in 0..BLOCK {
            let pick = rng.next_f64() * leaving;
            let t = cumulative.partition_point(|&c| c <= pick).min(weights.len() - 1);
            // A zero-weight triangle cannot be picked: partition_point passes over it.
            let x = sample_triangle(triangles[t], [rng.next_f64(), rng.next_f64()]);
            let n = g.normals[t];
            let local = sample_cosine_hemisphere([rng.next_f64(), rng.next_f64()]);
            let (t1, t2) = orthonormal_basis(n);
            let dir = (t1 * local.x + t2 * local.y + n * local.z).normalize();
            if !bvh.any_hit(&Ray { origin: offset_ray_origin(x, n), dir }, f64::INFINITY) {
                out.push((k as u32, x, dir));
            }
        }
        out
    };

    progress.set_total(rays as u64);
    let mut origins = Vec::with_capacity(rays);
    let mut directions = Vec::with_capacity(rays);
    let mut attempts: u64 = 0;
    let mut next: u64 = 0;
    let per_round = (4 * rayon::current_num_threads()) as u64;
    while origins.len() < rays {
        if progress.cancelled() {
            return Err(Error::Cancelled);
        }
        let blocks: Vec<Vec<(u32, DVec3, DVec3)>> = (next..next + per_round).into_par_iter().map(block).collect();
        next += per_round;
        let before = origins.len();
        for escaped in blocks {
            let missing = rays - origins.len();
            if escaped.len() >= missing {
                // The ray that makes the count ends the sample, and its attempt is the last one.
                if missing > 0 {
                    attempts += escaped[missing - 1].0 as u64 + 1;
                }
                for &(_, x, d) in &escaped[..missing] {
                    origins.push(x);
                    directions.push(d);
                }
                break;
            }
            attempts += BLOCK as u64;
            for (_, x, d) in escaped {
                origins.push(x);
                directions.push(d);
            }
        }
        progress.advance((origins.len() - before) as u64);
        if origins.len() < rays && (origins.len() as f64) < MIN_ESCAPE * attempts as f64 && attempts >= 1 << 20 {
            return Err(Error::Solver(format!(
                "{} of {attempts} rays left the lamp (less than {MIN_ESCAPE}): it keeps its light in; \
                 check that the emitting surface faces out",
                origins.len()
            )));
        }
    }
    let n = origins.len();
    let flux_per_ray = leaving * escape_share(n, attempts) / n as f64;
    Ok(EscapingRays { origins, directions, flux_per_ray, attempts, leaving_flux: leaving })
}

/// The unbiased share of escaping rays when sampling stopped at the `n`-th of `attempts`:
/// (n − 1)/(N − 1), and 1 when every attempt escaped.
fn escape_share(n: usize, attempts: u64) -> f64 {
    if n as u64 >= attempts {
        1.0
    } else {
        (n as f64 - 1.0) / (attempts as f64 - 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lighting::SurfaceSource;
    use crate::progress::Silent;
    use crate::Mesh;

    fn scene_of(mesh: &Mesh, exitance: f64) -> LightScene {
        let e = vec![exitance; mesh.len()];
        LightScene::new(&[SurfaceSource { mesh, exitance: &e }], &[], vec![]).unwrap()
    }

    #[test]
    fn a_flat_emitter_loses_nothing_and_its_rays_are_lambertian() {
        // A 0.1 m square facing −z with M = 1000 lm/m²: 10 lm, all of it escapes.
        let mut mesh = crate::primitives::rectangle(0.1, 0.1, 2, 2).unwrap();
        mesh.flip();
        mesh.transform(glam::DMat4::from_translation(DVec3::new(0.05, 0.05, 0.0)));
        let scene = scene_of(&mesh, 1000.0);
        let rays = escaping_rays(&scene, 20_000, 7, &Silent).unwrap();
        assert_eq!(rays.origins.len(), 20_000);
        assert_eq!(rays.attempts, 20_000);
        assert!((rays.total_flux() - 10.0).abs() < 1e-9);
        assert_eq!(rays.standard_error(), 0.0);
        // Lambertian: the mean of cos θ over the rays is 2/3 (± 4 standard errors, σ = √(1/18 / n)).
        let mean: f64 = rays.directions.iter().map(|d| -d.z).sum::<f64>() / 20_000.0;
        assert!((mean - 2.0 / 3.0).abs() < 4.0 * (1.0 / 18.0 / 20_000f64).sqrt(), "{mean}");
        assert!(rays.directions.iter().all(|d| d.z < 0.0 && (d.length() - 1.0).abs() < 1e-12));
        assert!(rays.origins.iter().all(|p| p.z == 0.0 && p.x >= 0.0 && p.x <= 0.1 && p.y >= 0.0 && p.y <= 0.1));
        // The same seed, the same rays, whatever the threads.
        let again = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(|| escaping_rays(&scene, 20_000, 7, &Silent).unwrap());
        assert_eq!(again.origins, rays.origins);
        assert!(escaping_rays(&scene, 0, 7, &Silent).is_err());
    }

    #[test]
    fn a_box_open_at_the_top_lets_out_what_its_opening_sees() {
        // The inside of a unit cube without its top, its floor alone emitting: the share of the
        // floor's light that leaves through the opening is the floor-to-top view factor of two
        // parallel unit squares at distance 1, 0.199825 (Howell's catalogue, C-11).
        let cube = crate::primitives::box_mesh(DVec3::ONE, [2, 2, 2], crate::primitives::Facing::Inward).unwrap();
        let normal = |m: &Mesh, t: usize| {
            let [a, b, c] = m.triangle(t);
            (b - a).cross(c - a).normalize()
        };
        // Keep the five faces whose normals (facing in) are not −z (the top).
        let inside = cube.select(|t| normal(&cube, t).z > -0.5);
        let exitance: Vec<f64> =
            (0..inside.len()).map(|t| if normal(&inside, t).z > 0.5 { 1.0 } else { 0.0 }).collect();
        let scene = LightScene::new(&[SurfaceSource { mesh: &inside, exitance: &exitance }], &[], vec![]).unwrap();
        let rays = escaping_rays(&scene, 40_000, 3, &Silent).unwrap();
        let share = rays.total_flux() / rays.leaving_flux;
        let se = rays.standard_error() / rays.leaving_flux;
        assert!((share - 0.199825).abs() < 4.0 * se, "{share} ± {se}");
        assert!(rays.directions.iter().all(|d| d.z > 0.0));
        assert!(rays.origins.iter().all(|p| (p.z + 0.5).abs() < 1e-12));
    }
}
