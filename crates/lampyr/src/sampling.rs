//! Warps from the unit square to disks and hemispheres, each with its density and its inverse.
//!
//! Directions are in a local frame whose z axis is the surface normal.

use crate::geometry::DVec3;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

/// Shirley & Chiu's concentric map from the unit square \[0, 1\]² to the unit disk (Shirley & Chiu 1997,
/// "A low distortion map between disk and square"): area-preserving up to the constant π/4, so
/// stratified square samples stay stratified on the disk. Returns (x, y) with x² + y² ≤ 1.
pub fn sample_concentric_disk(u: [f64; 2]) -> [f64; 2] {
    let a = 2.0 * u[0] - 1.0;
    let b = 2.0 * u[1] - 1.0;
    if a == 0.0 && b == 0.0 {
        return [0.0, 0.0];
    }
    let (r, phi) = if a.abs() > b.abs() { (a, FRAC_PI_4 * (b / a)) } else { (b, FRAC_PI_2 - FRAC_PI_4 * (a / b)) };
    [r * phi.cos(), r * phi.sin()]
}

/// The inverse of [`sample_concentric_disk`]: the point of \[0, 1\]² that maps to (x, y) on the unit disk.
pub fn invert_concentric_disk(p: [f64; 2]) -> [f64; 2] {
    let [x, y] = p;
    let r = x.hypot(y);
    if r == 0.0 {
        return [0.5, 0.5];
    }
    let (a, b) = if x.abs() > y.abs() {
        // Wedge about the x axis: r = a, phi = (π/4) b / a, phi = atan(y / x).
        let a = r.copysign(x);
        (a, a * (y / x).atan() / FRAC_PI_4)
    } else {
        // Wedge about the y axis: r = b, π/2 − phi = (π/4) a / b, π/2 − phi = atan(x / y).
        let b = r.copysign(y);
        (b * (x / y).atan() / FRAC_PI_4, b)
    };
    [0.5 * (a + 1.0), 0.5 * (b + 1.0)]
}

/// Density of [`sample_concentric_disk`] per unit disk area: 1/π.
pub fn concentric_disk_pdf() -> f64 {
    1.0 / PI
}

/// A cosine-distributed direction on the hemisphere z ≥ 0 (Malley's method: a uniform point on the
/// disk lifted to the hemisphere). Unit length. Density [`cosine_hemisphere_pdf`].
pub fn sample_cosine_hemisphere(u: [f64; 2]) -> DVec3 {
    let [x, y] = sample_concentric_disk(u);
    DVec3::new(x, y, (1.0 - x * x - y * y).max(0.0).sqrt())
}

/// Density of [`sample_cosine_hemisphere`] per steradian: cosθ / π, with cosθ = z (0 below the horizon).
pub fn cosine_hemisphere_pdf(cos_theta: f64) -> f64 {
    cos_theta.max(0.0) / PI
}

/// The inverse of [`sample_cosine_hemisphere`]: the point of \[0, 1\]² that maps to unit direction `d`
/// (z ≥ 0).
pub fn invert_cosine_hemisphere(d: DVec3) -> [f64; 2] {
    invert_concentric_disk([d.x, d.y])
}

/// A uniform point on the triangle (a, b, c) from `u` in \[0, 1\]²: the square folded onto the
/// triangle along its diagonal (u + v > 1 maps to (1 − u, 1 − v)).
pub fn sample_triangle([a, b, c]: [DVec3; 3], u: [f64; 2]) -> DVec3 {
    let [mut u, mut v] = u;
    if u + v > 1.0 {
        (u, v) = (1.0 - u, 1.0 - v);
    }
    a + (b - a) * u + (c - a) * v
}

/// The shape (columns, rows) of a stratification grid of `n` cells, as square as divides `n`:
/// columns is the largest divisor of `n` not above √n (so 4096 gives 64 × 64, 1000 gives 25 × 40,
/// a prime p gives 1 × p).
pub fn stratified_grid_shape(n: usize) -> (usize, usize) {
    if n == 0 {
        return (0, 0);
    }
    let mut columns = (n as f64).sqrt() as usize;
    while columns * columns > n {
        columns -= 1;
    }
    while (columns + 1) * (columns + 1) <= n {
        columns += 1;
    }
    while n % columns != 0 {
        columns -= 1;
    }
    (columns, n / columns)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Pcg32;

    #[test]
    fn concentric_disk_round_trips() {
        let mut rng = Pcg32::from_key(1);
        for _ in 0..10_000 {
            let u = [rng.next_f64(), rng.next_f64()];
            let p = sample_concentric_disk(u);
            assert!(p[0] * p[0] + p[1] * p[1] <= 1.0 + 1e-15);
            let back = invert_concentric_disk(p);
            assert!((back[0] - u[0]).abs() < 1e-12 && (back[1] - u[1]).abs() < 1e-12, "{u:?} -> {p:?} -> {back:?}");
        }
        // Corners and edge midpoints of the square go to the rim.
        for u in [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0], [0.5, 1.0], [0.0, 0.5]] {
            let p = sample_concentric_disk(u);
            assert!((p[0].hypot(p[1]) - 1.0).abs() < 1e-15, "{u:?} -> {p:?}");
            let back = invert_concentric_disk(p);
            assert!((back[0] - u[0]).abs() < 1e-12 && (back[1] - u[1]).abs() < 1e-12, "{u:?} -> {back:?}");
        }
        assert_eq!(sample_concentric_disk([0.5, 0.5]), [0.0, 0.0]);
    }

    #[test]
    fn concentric_disk_preserves_area() {
        // Uniform square samples land uniformly on the disk: a quadrant holds a quarter of them.
        let mut rng = Pcg32::from_key(2);
        let n = 200_000;
        let inside_quadrant = (0..n)
            .filter(|_| {
                let p = sample_concentric_disk([rng.next_f64(), rng.next_f64()]);
                p[0] > 0.0 && p[1] > 0.0
            })
            .count();
        let fraction = inside_quadrant as f64 / n as f64;
        // Binomial standard deviation sqrt(p(1-p)/n) ≈ 0.00097; 4 sigma.
        assert!((fraction - 0.25).abs() < 0.0039, "{fraction}");
        // Radius below 1/2 holds a quarter of the disk's area.
        let inner = (0..n)
            .filter(|_| {
                let p = sample_concentric_disk([rng.next_f64(), rng.next_f64()]);
                p[0].hypot(p[1]) < 0.5
            })
            .count();
        assert!((inner as f64 / n as f64 - 0.25).abs() < 0.0039, "{inner}");
        assert!((concentric_disk_pdf() * PI - 1.0).abs() < 1e-15);
    }

    #[test]
    fn cosine_hemisphere_round_trips_and_is_unit() {
        let mut rng = Pcg32::from_key(3);
        for _ in 0..10_000 {
            let u = [rng.next_f64(), rng.next_f64()];
            let d = sample_cosine_hemisphere(u);
            assert!((d.length() - 1.0).abs() < 1e-12 && d.z >= 0.0);
            let back = invert_cosine_hemisphere(d);
            assert!((back[0] - u[0]).abs() < 1e-9 && (back[1] - u[1]).abs() < 1e-9, "{u:?} -> {back:?}");
        }
    }

    #[test]
    fn cosine_hemisphere_pdf_integrates_to_one_and_matches_the_samples() {
        // ∫ cosθ/π dω over the hemisphere = 1 (midpoint rule in θ, dω = 2π sinθ dθ).
        let m = 100_000;
        let integral: f64 = (0..m)
            .map(|i| {
                let theta = (i as f64 + 0.5) / m as f64 * FRAC_PI_2;
                cosine_hemisphere_pdf(theta.cos()) * 2.0 * PI * theta.sin() * (FRAC_PI_2 / m as f64)
            })
            .sum();
        assert!((integral - 1.0).abs() < 1e-9, "{integral}");
        assert_eq!(cosine_hemisphere_pdf(-0.5), 0.0);
        // Under this density E[cos²θ] = ∫ cos²θ (cosθ/π) dω = 1/2, and P(θ < α) = sin²α (the disk
        // radius is sinθ), so P(θ < 60°) = 3/4.
        let mut rng = Pcg32::from_key(4);
        let n = 200_000;
        let (mut z2, mut within60) = (0.0, 0usize);
        for _ in 0..n {
            let d = sample_cosine_hemisphere([rng.next_f64(), rng.next_f64()]);
            z2 += d.z * d.z;
            within60 += usize::from(d.z > 0.5);
        }
        // Var(z²) = E[z⁴] − 1/4 = 1/3 − 1/4 = 1/12; standard error sqrt(1/12 / n) ≈ 0.00065; 4 sigma.
        assert!((z2 / n as f64 - 0.5).abs() < 0.0026, "{}", z2 / n as f64);
        // Binomial standard error sqrt(3/16 / n) ≈ 0.00097; 4 sigma.
        assert!((within60 as f64 / n as f64 - 0.75).abs() < 0.0039);
    }

    #[test]
    fn grid_shapes_are_as_square_as_divisors_allow() {
        assert_eq!(stratified_grid_shape(4096), (64, 64));
        assert_eq!(stratified_grid_shape(1000), (25, 40));
        assert_eq!(stratified_grid_shape(13), (1, 13));
        assert_eq!(stratified_grid_shape(1), (1, 1));
        assert_eq!(stratified_grid_shape(0), (0, 0));
        for n in 1..500 {
            let (c, r) = stratified_grid_shape(n);
            assert_eq!(c * r, n);
            assert!(c <= r);
        }
    }
}
