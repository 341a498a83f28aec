//! External light: the irradiance that point sources (with their intensity distributions) give
//! every element before any reflection, with the shadows of every triangle.

use rayon::prelude::*;

use super::System;
use crate::geometry::DVec3;

/// Light that reaches the patches from sources outside the system (point sources with their
/// intensity distributions), before any reflection.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ExternalLight {
    /// Irradiance of each element (two per patch), lx.
    pub irradiance: Vec<f64>,
    /// Flux the sources emit, lm; what does not reach a patch escapes.
    pub flux: f64,
}

/// Largest solid angle (sr) of a part of a triangle whose intensity and visibility are taken at
/// its centroid; larger parts are halved again, up to [`MAX_PART_DEPTH`] times.
pub const MAX_PART_SOLID_ANGLE: f64 = 3e-4;
/// Most halvings of a triangle's parts beyond the first.
pub const MAX_PART_DEPTH: u32 = 6;

/// The irradiance of every element from point sources, and their flux. The flux a triangle gets
/// from a source is ∫ I(ω) V(ω) dω over the solid angle it fills: its four halved-edge parts, each
/// halved again while it fills more than [`MAX_PART_SOLID_ANGLE`] (a wall beside a luminaire),
/// each with its exact solid angle (van Oosterom & Strackee 1983), the intensity I and the
/// visibility V (a shadow ray) at its centroid. An isotropic source in full view is exact; the
/// side of the triangle that faces the source receives.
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
                // Parts that fill much of the source's sphere (a wall beside a luminaire) are split
                // further, so that I and V at a centroid stand for the part.
                let mut stack: Vec<([DVec3; 3], u32)> = parts.iter().map(|&p| (p, 0)).collect();
                while let Some((part, depth)) = stack.pop() {
                    let omega = solid_angle(part.map(|p| p - s.position));
                    if omega > MAX_PART_SOLID_ANGLE && depth < MAX_PART_DEPTH {
                        let [a, b, c] = part;
                        let (ab, bc, ca) = ((a + b) / 2.0, (b + c) / 2.0, (c + a) / 2.0);
                        for q in [[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]] {
                            stack.push((q, depth + 1));
                        }
                        continue;
                    }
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
                    sides[side] += intensity * omega;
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

/// The irradiance of every element from a ray file's rays placed in the scene: each ray's flux
/// lands on the side it meets of the first triangle it meets; what meets none escapes.
pub fn ray_light(system: &System, rays: &crate::lighting::ray_source::PlacedRays) -> ExternalLight {
    use crate::bvh::Ray;
    let n = system.element_count();
    let scene = &system.scene;
    let hits: Vec<Option<(usize, f64)>> = (0..rays.origins.len())
        .into_par_iter()
        .map(|i| {
            let ray = Ray { origin: rays.origins[i], dir: rays.directions[i] };
            let hit = scene.bvh.closest_hit(&ray, f64::INFINITY)?;
            let t = hit.triangle as usize;
            let side = usize::from(scene.normals[t].dot(rays.directions[i]) > 0.0);
            Some((2 * system.triangle_patch[t] as usize + side, rays.flux[i]))
        })
        .collect();
    let mut irradiance = vec![0.0; n];
    for (e, flux) in hits.into_iter().flatten() {
        irradiance[e] += flux;
    }
    for (e, h) in irradiance.iter_mut().enumerate() {
        let a = system.element_area(e);
        *h = if a > 0.0 { *h / a } else { 0.0 };
    }
    ExternalLight { irradiance, flux: rays.total_flux() }
}

impl ExternalLight {
    /// Both lights together: irradiance and flux summed.
    pub fn plus(mut self, other: &ExternalLight) -> ExternalLight {
        for (a, b) in self.irradiance.iter_mut().zip(&other.irradiance) {
            *a += b;
        }
        self.flux += other.flux;
        self
    }
}

/// The solid angle (sr) of the triangle with corners `v` (relative to the eye): van Oosterom &
/// Strackee, tan(Ω/2) = |a·(b×c)| / (abc + (a·b)c + (a·c)b + (b·c)a).
pub(super) fn solid_angle(v: [DVec3; 3]) -> f64 {
    let [a, b, c] = v;
    let (la, lb, lc) = (a.length(), b.length(), c.length());
    let numerator = a.dot(b.cross(c)).abs();
    let denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    2.0 * numerator.atan2(denominator)
}
