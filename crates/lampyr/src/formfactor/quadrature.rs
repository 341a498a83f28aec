//! Quadrature rules: a degree-5 rule on triangles and the tanh-sinh rule on intervals.

use std::sync::OnceLock;

use crate::geometry::DVec3;

/// Dunavant's 7-point rule, exact for polynomials of degree 5 on a triangle
/// (Dunavant 1985, "High degree efficient symmetrical Gaussian quadrature rules for the triangle").
/// Each entry: barycentric weights of the three corners, and the weight (the weights sum to 1).
pub const TRIANGLE_DEGREE5: [([f64; 3], f64); 7] = {
    const A1: f64 = 0.059_715_871_789_770;
    const B1: f64 = 0.470_142_064_105_115;
    const W1: f64 = 0.132_394_152_788_506;
    const A2: f64 = 0.797_426_985_353_087;
    const B2: f64 = 0.101_286_507_323_456;
    const W2: f64 = 0.125_939_180_544_827;
    [
        ([1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0], 0.225),
        ([A1, B1, B1], W1),
        ([B1, A1, B1], W1),
        ([B1, B1, A1], W1),
        ([A2, B2, B2], W2),
        ([B2, A2, B2], W2),
        ([B2, B2, A2], W2),
    ]
};

/// Calls `f(corners)` for each of the m² congruent sub-triangles of triangle (a, b, c): rows of
/// upright ones (a corner, then the steps along ab and ac) and the inverted ones between them.
pub fn for_each_sub_triangle(a: DVec3, b: DVec3, c: DVec3, m: usize, mut f: impl FnMut([DVec3; 3])) {
    let m = m.max(1);
    let step_u = (b - a) / m as f64;
    let step_v = (c - a) / m as f64;
    for i in 0..m {
        for j in 0..m - i {
            let p = a + step_u * i as f64 + step_v * j as f64;
            f([p, p + step_u, p + step_v]);
            if i + j + 1 < m {
                f([p + step_u, p + step_u + step_v, p + step_v]);
            }
        }
    }
}

/// Calls `f(point, weight)` for the points of a degree-5 rule on each of the m² congruent
/// sub-triangles of triangle (a, b, c); the weights sum to the triangle's area.
pub fn for_each_triangle_point(a: DVec3, b: DVec3, c: DVec3, m: usize, mut f: impl FnMut(DVec3, f64)) {
    let m = m.max(1);
    let sub_area = 0.5 * (b - a).cross(c - a).length() / (m * m) as f64;
    for_each_sub_triangle(a, b, c, m, |corners| {
        for (bary, w) in TRIANGLE_DEGREE5 {
            f(corners[0] * bary[0] + corners[1] * bary[1] + corners[2] * bary[2], w * sub_area);
        }
    });
}

/// The degree-5 rule on triangle `c`: ∫ f over it.
pub fn triangle_rule(c: &[DVec3; 3], mut f: impl FnMut(DVec3) -> f64) -> f64 {
    let area = 0.5 * (c[1] - c[0]).cross(c[2] - c[0]).length();
    let mut sum = 0.0;
    for (bary, w) in TRIANGLE_DEGREE5 {
        sum += w * f(c[0] * bary[0] + c[1] * bary[1] + c[2] * bary[2]);
    }
    area * sum
}

/// The four triangles of `c` cut at its edges' midpoints.
pub fn quarters(c: &[DVec3; 3]) -> [[DVec3; 3]; 4] {
    let (ab, bc, ca) = ((c[0] + c[1]) * 0.5, (c[1] + c[2]) * 0.5, (c[2] + c[0]) * 0.5);
    [[c[0], ab, ca], [ab, c[1], bc], [ca, bc, c[2]], [ab, bc, ca]]
}

/// Nodes of the tanh-sinh rule on [0, 1] (Takahasi & Mori 1974): (x, 1 − x, weight).
/// Computing 1 − x apart keeps full precision near the upper end.
fn tanh_sinh_nodes() -> &'static [(f64, f64, f64)] {
    static NODES: OnceLock<Vec<(f64, f64, f64)>> = OnceLock::new();
    NODES.get_or_init(|| {
        let h = 1.0 / 8.0;
        let half_pi = std::f64::consts::FRAC_PI_2;
        let mut nodes = Vec::new();
        for k in -40i32..=40 {
            let t = k as f64 * h;
            let s = half_pi * t.sinh();
            let x = 1.0 / (1.0 + (-2.0 * s).exp());
            let one_minus_x = 1.0 / (1.0 + (2.0 * s).exp());
            let weight = 0.5 * h * half_pi * t.cosh() / (s.cosh() * s.cosh());
            if weight < 1e-18 || x < 1e-15 || one_minus_x < 1e-15 {
                continue;
            }
            nodes.push((x, one_minus_x, weight));
        }
        nodes
    })
}

/// ∫_a^b f(x) dx by the tanh-sinh rule, which converges fast even with integrable endpoint
/// singularities (ln x, x ln x). Nodes near either end are placed from that end.
pub fn tanh_sinh(a: f64, b: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
    let len = b - a;
    if len == 0.0 {
        return 0.0;
    }
    let mut sum = 0.0;
    for &(x, one_minus_x, w) in tanh_sinh_nodes() {
        let point = if x < 0.5 { a + len * x } else { b - len * one_minus_x };
        sum += w * f(point);
    }
    sum * len
}

/// Gauss–Legendre nodes and weights on [0, 1], 8 points (exact to degree 15).
pub const GAUSS_LEGENDRE_8: [(f64, f64); 8] = {
    const X: [f64; 4] =
        [0.183_434_642_495_649_8, 0.525_532_409_916_329, 0.796_666_477_413_626_7, 0.960_289_856_497_536_3];
    const W: [f64; 4] =
        [0.362_683_783_378_362, 0.313_706_645_877_887_3, 0.222_381_034_453_374_5, 0.101_228_536_290_376_3];
    [
        (0.5 - 0.5 * X[3], 0.5 * W[3]),
        (0.5 - 0.5 * X[2], 0.5 * W[2]),
        (0.5 - 0.5 * X[1], 0.5 * W[1]),
        (0.5 - 0.5 * X[0], 0.5 * W[0]),
        (0.5 + 0.5 * X[0], 0.5 * W[0]),
        (0.5 + 0.5 * X[1], 0.5 * W[1]),
        (0.5 + 0.5 * X[2], 0.5 * W[2]),
        (0.5 + 0.5 * X[3], 0.5 * W[3]),
    ]
};

/// Most points of [`gauss_legendre_nodes`].
pub const GAUSS_LEGENDRE_MAX: usize = 16;

/// Gauss–Legendre nodes and weights on [0, 1] with `m` points (1 to [`GAUSS_LEGENDRE_MAX`]),
/// exact to degree 2m − 1: the roots of P_m by Newton's method from Tricomi's estimate.
pub fn gauss_legendre_nodes(m: usize) -> &'static [(f64, f64)] {
    static NODES: OnceLock<Vec<Vec<(f64, f64)>>> = OnceLock::new();
    let all = NODES.get_or_init(|| {
        (1..=GAUSS_LEGENDRE_MAX)
            .map(|m| {
                let mut nodes: Vec<(f64, f64)> = (1..=m)
                    .map(|k| {
                        let mut x = (std::f64::consts::PI * (k as f64 - 0.25) / (m as f64 + 0.5)).cos();
                        let mut derivative = 1.0;
                        for _ in 0..100 {
                            // P_m(x) and P_m'(x) by the three-term recurrence.
                            let (mut p0, mut p1) = (1.0, x);
                            for j in 2..=m {
                                let p2 = ((2 * j - 1) as f64 * x * p1 - (j - 1) as f64 * p0) / j as f64;
                                p0 = p1;
                                p1 = p2;
                            }
                            derivative = m as f64 * (x * p1 - p0) / (x * x - 1.0);
                            let step = p1 / derivative;
                            x -= step;
                            if step.abs() < 1e-16 {
                                break;
                            }
                        }
                        let w = 2.0 / ((1.0 - x * x) * derivative * derivative);
                        (0.5 * (1.0 - x), 0.5 * w)
                    })
                    .collect();
                nodes.sort_by(|a, b| a.0.total_cmp(&b.0));
                nodes
            })
            .collect()
    });
    &all[m.clamp(1, GAUSS_LEGENDRE_MAX) - 1]
}

/// ∫_a^b f(x) dx by 8-point Gauss–Legendre (for smooth integrands).
pub fn gauss_legendre_8(a: f64, b: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
    let len = b - a;
    GAUSS_LEGENDRE_8.iter().map(|&(x, w)| w * f(a + len * x)).sum::<f64>() * len
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangle_rule_is_exact_to_degree_five() {
        let (a, b, c) = (DVec3::ZERO, DVec3::new(2.0, 0.0, 0.0), DVec3::new(0.0, 3.0, 0.0));
        for m in [1, 3] {
            let mut area = 0.0;
            let mut moment = 0.0;
            for_each_triangle_point(a, b, c, m, |p, w| {
                area += w;
                moment += w * p.x.powi(3) * p.y.powi(2);
            });
            assert!((area - 3.0).abs() < 1e-13);
            // ∫∫ x³ y² over the triangle x/2 + y/3 ≤ 1: 2⁴ 3³ · 3! 2! / 7! = 432 · 12 / 5040.
            let exact = 16.0 * 27.0 * 6.0 * 2.0 / 5040.0;
            assert!((moment - exact).abs() < 1e-12 * exact, "m={m}: {moment} vs {exact}");
        }
    }

    #[test]
    fn tanh_sinh_handles_log_endpoint_singularities() {
        // ∫_0^1 ln x dx = −1; ∫_0^1 x ln x dx = −1/4; ∫_0^1 ln(1 − x) dx = −1.
        assert!((tanh_sinh(0.0, 1.0, f64::ln) + 1.0).abs() < 1e-12);
        assert!((tanh_sinh(0.0, 1.0, |x| x * x.ln()) + 0.25).abs() < 1e-12);
        let v = tanh_sinh(0.0, 2.0, |x| (2.0 - x).ln());
        assert!((v - (2.0 * 2f64.ln() - 2.0)).abs() < 1e-12, "{v}");
    }

    #[test]
    fn gauss_legendre_nodes_of_every_order_are_exact_to_their_degree() {
        for m in 1..=GAUSS_LEGENDRE_MAX {
            let nodes = gauss_legendre_nodes(m);
            assert_eq!(nodes.len(), m);
            for degree in 0..2 * m {
                let v: f64 = nodes.iter().map(|&(x, w)| w * x.powi(degree as i32)).sum();
                let exact = 1.0 / (degree + 1) as f64;
                assert!((v - exact).abs() < 1e-14, "m = {m}, degree {degree}: {v} vs {exact}");
            }
        }
        let eight: Vec<(f64, f64)> = GAUSS_LEGENDRE_8.to_vec();
        for (a, b) in gauss_legendre_nodes(8).iter().zip(&eight) {
            assert!((a.0 - b.0).abs() < 1e-15 && (a.1 - b.1).abs() < 1e-15);
        }
    }

    #[test]
    fn gauss_legendre_is_exact_to_degree_fifteen() {
        let v = gauss_legendre_8(-1.0, 2.0, |x| x.powi(15) + x.powi(4));
        let exact = (2f64.powi(16) - 1.0) / 16.0 + (32.0 + 1.0) / 5.0;
        assert!((v - exact).abs() < 1e-9 * exact);
    }
}
