//! A ray file as a light source in a scene: its rays placed in the world and followed to what they
//! meet first, so that receivers get the source's near field as the file records it (not only
//! its far field). A receiver's cell gets E = Σ Φ_ray / A_cell of the rays that reach its front
//! side before any occluder, with the standard error √(Σ Φ_ray²) / A_cell.

use rayon::prelude::*;

use crate::bvh::{Bvh, Ray};
use crate::geometry::{DMat3, DVec3};
use crate::photometry::tm25::RaySet;
use crate::{Error, Result};

/// Rays placed in a scene: start points (m) and unit directions in the world, each with its
/// luminous flux (lm).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlacedRays {
    pub origins: Vec<DVec3>,
    pub directions: Vec<DVec3>,
    pub flux: Vec<f64>,
}

impl PlacedRays {
    /// The rays of `set`, turned by `rotation` about the file's origin and moved to `position`,
    /// carrying the source's luminous flux: the header's where it gives one (rays of relative
    /// weight are scaled to it), a radiometric file's rays scaled to the header's luminous flux
    /// (refused without one), or `flux_lm` when given. `name` names the file in messages.
    pub fn place(set: &RaySet, position: DVec3, rotation: DMat3, flux_lm: Option<f64>, name: &str) -> Result<Self> {
        let (_, luminous) = set.flux_column();
        let sum = set.total_flux();
        let source = if luminous { set.source_flux() } else { set.header.luminous_flux as f64 };
        if !(sum > 0.0 && sum.is_finite()) {
            return Err(Error::InvalidParameter(format!("{name}: its rays carry no flux ({sum})")));
        }
        if !(source > 0.0 && source.is_finite()) {
            return Err(Error::InvalidParameter(format!(
                "{name}: its rays carry radiant flux (W) only and its header gives no luminous flux (4.7.1.4): it \
                 cannot light a photometric scene"
            )));
        }
        let scale = flux_lm.unwrap_or(source) / sum;
        let n = set.len();
        let mut rays = PlacedRays {
            origins: Vec::with_capacity(n),
            directions: Vec::with_capacity(n),
            flux: Vec::with_capacity(n),
        };
        for i in 0..n {
            let d = rotation * set.direction(i);
            if d == DVec3::ZERO {
                continue;
            }
            rays.origins.push(position + rotation * set.origin(i));
            rays.directions.push(d);
            rays.flux.push(set.flux(i) * scale);
        }
        Ok(rays)
    }

    /// Σ Φ, lm.
    pub fn total_flux(&self) -> f64 {
        self.flux.iter().sum()
    }

    /// The distance each ray goes before it meets a triangle of `occluders` (∞ where none).
    pub fn free_paths(&self, occluders: &Bvh) -> Vec<f64> {
        (0..self.origins.len())
            .into_par_iter()
            .map(|i| {
                let ray = Ray { origin: self.origins[i], dir: self.directions[i] };
                occluders.closest_hit(&ray, f64::INFINITY).map_or(f64::INFINITY, |h| h.t)
            })
            .collect()
    }

    /// The flux (Σ Φ) and Σ Φ² the rays bring to each cell of a rectangular grid, `nx` × `ny`
    /// cells over `size` along `u` and `v` (unit, perpendicular) about `centre`, receiving on the
    /// side of u × v; a ray counts if it crosses the grid's plane before `free[i]` (within 1e-9
    /// relative, so that a grid that occludes receives its own rays).
    pub fn onto_grid(&self, free: &[f64], grid: &GridCells) -> (Vec<f64>, Vec<f64>) {
        let n = grid.u.cross(grid.v);
        let (mut flux, mut square) = (vec![0.0; grid.nx * grid.ny], vec![0.0; grid.nx * grid.ny]);
        for (i, &limit) in free.iter().enumerate().take(self.origins.len()) {
            let (o, d) = (self.origins[i], self.directions[i]);
            let towards = d.dot(n);
            if towards >= 0.0 {
                continue;
            }
            let t = (grid.centre - o).dot(n) / towards;
            if !(t > 0.0 && t <= limit * (1.0 + 1e-9) + 1e-12) {
                continue;
            }
            let x = o + t * d - grid.centre;
            let (a, b) = (x.dot(grid.u) / grid.size[0] + 0.5, x.dot(grid.v) / grid.size[1] + 0.5);
            if !((0.0..1.0).contains(&a) && (0.0..1.0).contains(&b)) {
                continue;
            }
            let k = (a * grid.nx as f64) as usize + grid.nx * (b * grid.ny as f64) as usize;
            flux[k] += self.flux[i];
            square[k] += self.flux[i] * self.flux[i];
        }
        (flux, square)
    }

    /// The flux and Σ Φ² the rays bring to the front side of each triangle of `mesh` (its BVH)
    /// before `free[i]`.
    pub fn onto_triangles(&self, free: &[f64], mesh: &crate::Scene) -> (Vec<f64>, Vec<f64>) {
        let (mut flux, mut square) = (vec![0.0; mesh.len()], vec![0.0; mesh.len()]);
        for (i, &limit) in free.iter().enumerate().take(self.origins.len()) {
            let ray = Ray { origin: self.origins[i], dir: self.directions[i] };
            let Some(hit) = mesh.bvh.closest_hit(&ray, limit * (1.0 + 1e-9) + 1e-12) else { continue };
            let t = hit.triangle as usize;
            if mesh.normals[t].dot(self.directions[i]) < 0.0 {
                flux[t] += self.flux[i];
                square[t] += self.flux[i] * self.flux[i];
            }
        }
        (flux, square)
    }
}

/// A rectangular grid of cells, for [`PlacedRays::onto_grid`]: cell (i, j) is index i + nx j.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridCells {
    pub centre: DVec3,
    pub u: DVec3,
    pub v: DVec3,
    pub size: [f64; 2],
    pub nx: usize,
    pub ny: usize,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::photometry::tm25::LuminousRays;
    use crate::rng::Pcg32;

    #[test]
    fn a_lambertian_square_of_rays_lights_a_grid_as_the_closed_form_says() {
        // 400,000 rays from a 0.2 m square at z = 1 facing down, cosine-distributed, 1000 lm; a
        // 2 m × 2 m grid 1 m below it. Each cell against E of the square by the corner formula
        // (a Lambertian square: E = M F): within 5 standard errors, and on the whole within 1 %.
        let (n, flux) = (400_000, 1000.0);
        let mut rng = Pcg32::new(7, 1);
        let (mut origins, mut directions) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for _ in 0..n {
            origins.push(DVec3::new(0.2 * rng.next_f64() - 0.1, 0.2 * rng.next_f64() - 0.1, 1.0));
            let (r, phi) = (rng.next_f64().sqrt(), 2.0 * std::f64::consts::PI * rng.next_f64());
            directions.push(DVec3::new(r * phi.cos(), r * phi.sin(), -(1.0 - r * r).max(0.0).sqrt()));
        }
        let weights = vec![flux / n as f64; n];
        let set = RaySet::luminous(
            LuminousRays { origins: &origins, directions: &directions, flux: &weights },
            Default::default(),
            String::new(),
        )
        .unwrap();
        let rays = PlacedRays::place(&set, DVec3::ZERO, DMat3::IDENTITY, None, "square").unwrap();
        assert!((rays.total_flux() - flux).abs() < 1e-6 * flux);
        let grid = GridCells { centre: DVec3::ZERO, u: DVec3::X, v: DVec3::Y, size: [2.0, 2.0], nx: 8, ny: 8 };
        let free = vec![f64::INFINITY; rays.origins.len()];
        let (cell_flux, square) = rays.onto_grid(&free, &grid);
        let area = 0.25 * 0.25;
        let m = flux / 0.04;
        let (mut got, mut exact_sum) = (0.0, 0.0);
        for j in 0..8 {
            for i in 0..8 {
                let k = i + 8 * j;
                let centre = DVec3::new(-0.875 + 0.25 * i as f64, -0.875 + 0.25 * j as f64, 0.0);
                // E at the cell's centre from the square (four corner pieces), times the cell's area
                // by a 4 × 4 midpoint rule over the cell.
                let mut exact = 0.0;
                for a in 0..4 {
                    for b in 0..4 {
                        let p = centre + DVec3::new(-0.09375 + 0.0625 * a as f64, -0.09375 + 0.0625 * b as f64, 0.0);
                        exact += m * square_factor(p) * area / 16.0;
                    }
                }
                let sigma = square[k].sqrt();
                assert!(
                    (cell_flux[k] - exact).abs() < 5.0 * sigma + 1e-3 * exact,
                    "cell {i},{j}: {} vs {exact}",
                    cell_flux[k]
                );
                got += cell_flux[k];
                exact_sum += exact;
            }
        }
        assert!((got / exact_sum - 1.0).abs() < 0.01, "{got} {exact_sum}");
    }

    /// The point form factor from an upward-facing point `p` at z = 0 to the 0.2 m square at z = 1.
    fn square_factor(p: DVec3) -> f64 {
        let corner = |a: f64, b: f64| {
            let f = crate::formfactor::closed_form::parallel_rectangle_corner(a.abs(), b.abs(), 1.0);
            f * a.signum() * b.signum()
        };
        let (x0, x1, y0, y1) = (-0.1 - p.x, 0.1 - p.x, -0.1 - p.y, 0.1 - p.y);
        corner(x1, y1) - corner(x0, y1) - corner(x1, y0) + corner(x0, y0)
    }

    #[test]
    fn an_occluder_stops_rays_and_a_file_without_luminous_flux_is_refused() {
        let set = RaySet::luminous(
            LuminousRays { origins: &[DVec3::Z; 2], directions: &[DVec3::NEG_Z; 2], flux: &[0.5, 0.5] },
            Default::default(),
            String::new(),
        )
        .unwrap();
        let rays = PlacedRays::place(&set, DVec3::new(0.0, 0.0, 1.0), DMat3::IDENTITY, Some(10.0), "x").unwrap();
        assert_eq!(rays.origins[0], DVec3::new(0.0, 0.0, 2.0));
        assert!((rays.total_flux() - 10.0).abs() < 1e-12);
        let grid = GridCells { centre: DVec3::ZERO, u: DVec3::X, v: DVec3::Y, size: [1.0, 1.0], nx: 1, ny: 1 };
        assert_eq!(rays.onto_grid(&[f64::INFINITY; 2], &grid).0, vec![10.0]);
        // Blocked halfway: nothing lands.
        assert_eq!(rays.onto_grid(&[0.5; 2], &grid).0, vec![0.0]);
        let mut radiant = set.clone();
        radiant.header.known.luminous_flux = false;
        radiant.header.known.radiant_flux = true;
        radiant.header.luminous_flux = f32::NAN;
        let e = PlacedRays::place(&radiant, DVec3::ZERO, DMat3::IDENTITY, None, "r.TM25RAY").unwrap_err();
        assert!(e.to_string().contains("r.TM25RAY: its rays carry radiant flux (W) only"), "{e}");
    }
}
