//! The cheapest treatment of a pair of patches in full view of each other that meets a relative
//! tolerance: a Gauss product rule over both patches (the double area integral of the kernel
//! cosθ_i cosθ_j / (π r²)) where they lie far apart for their size, Sparrow's contour integral
//! ([`super::contour`]) where they do not.
//!
//! The kernel is analytic wherever r ≠ 0, so an m-point Gauss–Legendre rule along a patch of
//! half-size h converges as ρ^(−2m), ρ = t + √(1 + t²), with t = g / h the gap g between the
//! patches' bounding spheres over the larger radius: the kernel's nearest complex singularity
//! bounds the Bernstein ellipse in which it is analytic (Trefethen 2008, "Is Gauss quadrature
//! better than Clenshaw–Curtis?"). The estimate [`estimate`] is that rate with a constant taken
//! from the worst of many random pairs and a margin; the tests hold it above the true error.

use super::quadrature::gauss_legendre_nodes;
use crate::geometry::DVec3;
use crate::patch::Patch;

/// Most Gauss points along each direction of a patch (m² points a quadrilateral, 3 m² a triangle).
pub const MAX_ORDER: usize = 6;

/// The estimate's constant for each order m (from 1): about 4 times the largest true error over
/// ρ^(−2m) and the grazing factors seen on 5,400 pairs of quadrilaterals and of triangles, random
/// and from a jittered cube's cells (the tests: 35, 19, 14, 0.16, 0.044 and 0.0016 on
/// quadrilaterals, less on triangles, leaving out errors below 1e-12, which are rounding; m = 4
/// keeps 3, four times the 0.74 that an earlier set of pairs, an 8-cell cube's, showed).
const RATE_CONSTANT: [f64; MAX_ORDER] = [140.0, 80.0, 55.0, 3.0, 0.2, 0.01];

/// The relative rounding error of the rule's sums (the tests see at most 2e-14).
const ROUNDING: f64 = 1e-13;

/// Gap over size below which the contour integral is always used.
const NEAR: f64 = 0.25;

/// Relative error estimate of the m-point product rule for a pair with gap over size `t`, whose
/// patches are `grazing_i` and `grazing_j` ([`grazing`]) against each other's planes.
///
/// Where a patch nearly touches the other's plane, the cosine there, a linear factor L of the
/// kernel, falls to 0 across the patch, and the rule's error of L g (2m L′ g^(2m−1) beside
/// L g^(2m)) grows against the integral by about 2m t (L_max − L_min) / (L_max + L_min).
pub fn estimate(t: f64, m: usize, grazing_i: f64, grazing_j: f64) -> f64 {
    if t <= 0.0 {
        return f64::INFINITY;
    }
    let rho = t + (1.0 + t * t).sqrt();
    estimate_at(rho.powi(-2 * m as i32), t, m, grazing_i, grazing_j)
}

/// [`estimate`] with ρ^(−2m) given.
#[inline]
fn estimate_at(rho_power: f64, t: f64, m: usize, grazing_i: f64, grazing_j: f64) -> f64 {
    let k = 2.0 * m as f64 * t;
    RATE_CONSTANT[m - 1] * rho_power * (1.0 + k * grazing_i) * (1.0 + k * grazing_j) + ROUNDING
}

/// How far the cosine over `outline` towards a plane through `origin` with unit normal `normal`
/// falls across it: (h_max − h_min) / (h_max + h_min) of its corners' heights over the plane,
/// from 0 (parallel to it) to 1 (touching it).
pub fn grazing(outline: &[DVec3], origin: DVec3, normal: DVec3) -> f64 {
    // Plain comparisons (the heights are finite): cheaper than f64::min and max, and this runs
    // for every pair of a matrix.
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for v in outline {
        let h = normal.dot(*v - origin);
        let h = if h > 0.0 { h } else { 0.0 };
        lo = if h < lo { h } else { lo };
        hi = if h > hi { h } else { hi };
    }
    if hi <= 0.0 {
        1.0
    } else {
        (hi - lo) / (hi + lo)
    }
}

/// How one pair is integrated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rule {
    /// The m × m-point product rule on each patch.
    Gauss(usize),
    /// The contour integral (exact to rounding).
    Contour,
}

/// Relative error taken for the contour integral of a close pair: its tanh-sinh rule converges to
/// rounding (the tests see 3e-11 at most, on pairs that graze each other's planes).
pub const CONTOUR_ERROR: f64 = 1e-10;

/// Relative error of the contour integral at separation `t`: [`CONTOUR_ERROR`], or far apart,
/// where it loses digits to cancellation as (distance / size)², 1e-12 t² (2e-12 seen at t = 3,
/// 1e-10 at t = 24).
pub fn contour_error(t: f64) -> f64 {
    CONTOUR_ERROR.max(1e-12 * t * t)
}

/// Kernel evaluations that cost as much as one contour integral per pair of edges (about 900 ns
/// for two quadrilaterals, 16 pairs of edges, against 2 to 3 ns an evaluation): a rule dearer than
/// the contour integral is never chosen.
pub const CONTOUR_COST_PER_EDGE_PAIR: f64 = 25.0;

/// Quadrature points of every patch at each order 1..=[`MAX_ORDER`], with bounding spheres.
pub struct PatchRules {
    /// Start of (patch, order) in the points: `starts[p * MAX_ORDER + m - 1]`, and one past the end.
    starts: Vec<u32>,
    /// The points' coordinates, m, apart (so that the kernel's loop runs on several at once).
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    /// Their weights, m² (each patch's sum to its area).
    weights: Vec<f64>,
    centre: Vec<DVec3>,
    radius: Vec<f64>,
    /// Edges of each patch's outline.
    edges: Vec<u32>,
    /// Each patch's unit normal and its outline's corners from `corner_starts[p]`, for the grazing
    /// factors.
    normals: Vec<DVec3>,
    corners: Vec<DVec3>,
    corner_starts: Vec<u32>,
}

/// Points of a polygon, coordinates apart.
#[derive(Default)]
struct Points {
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    w: Vec<f64>,
}

impl Points {
    fn push(&mut self, p: DVec3, w: f64) {
        self.x.push(p.x);
        self.y.push(p.y);
        self.z.push(p.z);
        self.w.push(w);
    }
}

impl PatchRules {
    /// The rules of `patches`; a patch of several outlines gets none (it is never integrated
    /// this way).
    pub fn new(patches: &[Patch]) -> PatchRules {
        let mut starts = Vec::with_capacity(patches.len() * MAX_ORDER + 1);
        let mut points = Points::default();
        let mut centre = Vec::with_capacity(patches.len());
        let mut radius = Vec::with_capacity(patches.len());
        for p in patches {
            let outline = &p.polygons[0];
            let (c, _) = bounding_sphere(outline);
            centre.push(c);
            radius.push(p.polygons.iter().flatten().fold(0.0f64, |r, v| r.max((*v - c).length())));
            for m in 1..=MAX_ORDER {
                starts.push(points.w.len() as u32);
                if p.polygons.len() != 1 || !p.planar {
                    continue;
                }
                let mut push = |x: DVec3, w: f64| points.push(x, w);
                if outline.len() == 4 && convex_quad(outline) {
                    quad_points(outline, m, &mut push);
                } else {
                    for t in &p.triangles {
                        triangle_points(t, m, &mut push);
                    }
                }
            }
        }
        starts.push(points.w.len() as u32);
        let edges = patches.iter().map(|p| p.polygons[0].len() as u32).collect();
        let normals = patches.iter().map(|p| p.normal).collect();
        let mut corners = Vec::new();
        let mut corner_starts = vec![0];
        for p in patches {
            corners.extend_from_slice(&p.polygons[0]);
            corner_starts.push(corners.len() as u32);
        }
        PatchRules {
            starts,
            x: points.x,
            y: points.y,
            z: points.z,
            weights: points.w,
            centre,
            radius,
            edges,
            normals,
            corners,
            corner_starts,
        }
    }

    fn range(&self, p: usize, m: usize) -> std::ops::Range<usize> {
        let k = p * MAX_ORDER + m - 1;
        self.starts[k] as usize..self.starts[k + 1] as usize
    }

    /// Whether patch `p` has points (it is one planar outline).
    pub fn has_points(&self, p: usize) -> bool {
        !self.range(p, 1).is_empty()
    }

    /// Gap between the bounding spheres of patches `i` and `j` over the larger radius.
    #[inline]
    pub fn separation(&self, i: usize, j: usize) -> f64 {
        let gap = (self.centre[j] - self.centre[i]).length() - self.radius[i] - self.radius[j];
        gap / self.radius[i].max(self.radius[j]).max(f64::MIN_POSITIVE)
    }

    /// [`choose`] for patches `i` and `j`, each wholly in front of the other.
    pub fn choose_for(&self, i: usize, j: usize, tolerance: f64) -> (Rule, f64) {
        self.choose_with(i, j, self.geometry(i, j), tolerance)
    }

    /// [`PatchRules::choose_for`] for patch `i` and each of the patches `js` (each wholly in
    /// front of `i`, and `i` in front of it), into `out`. The separations and grazing factors are
    /// found first for all of them, a loop whose square roots and divisions run side by side.
    pub fn choose_row(&self, i: usize, js: &[u32], tolerance: f64, out: &mut Vec<(Rule, f64)>) {
        let geometry: Vec<[f64; 3]> = js.iter().map(|&j| self.geometry(i, j as usize)).collect();
        out.clear();
        out.extend(js.iter().zip(geometry).map(|(&j, g)| self.choose_with(i, j as usize, g, tolerance)));
    }

    /// The separation of patches `i` and `j` and the grazing factors of each against the other.
    #[inline]
    fn geometry(&self, i: usize, j: usize) -> [f64; 3] {
        [self.separation(i, j), self.grazing(i, j), self.grazing(j, i)]
    }

    /// [`choose`] for patches `i` and `j` with their [`PatchRules::geometry`].
    #[inline]
    fn choose_with(&self, i: usize, j: usize, [t, gi, gj]: [f64; 3], tolerance: f64) -> (Rule, f64) {
        if !self.has_points(i) || !self.has_points(j) {
            return (Rule::Contour, contour_error(t));
        }
        let points = self.range(i, 1).len() * self.range(j, 1).len();
        let edges = (self.edges[i] * self.edges[j]) as usize;
        choose(t, tolerance, points, edges, gi, gj)
    }

    /// [`grazing`] of patch `i`'s outline against patch `j`'s plane.
    #[inline]
    fn grazing(&self, i: usize, j: usize) -> f64 {
        let outline = |p: usize| &self.corners[self.corner_starts[p] as usize..self.corner_starts[p + 1] as usize];
        grazing(outline(i), outline(j)[0], self.normals[j])
    }

    /// A_i F_ij, m², by the m-point product rule over patches `i` (normal `ni`) and `j` (normal
    /// `nj`), each in front of the other.
    pub fn area_factor(&self, i: usize, ni: DVec3, j: usize, nj: DVec3, m: usize) -> f64 {
        let (ri, rj) = (self.range(i, m), self.range(j, m));
        let at = |r: &std::ops::Range<usize>| {
            [&self.x[r.clone()], &self.y[r.clone()], &self.z[r.clone()], &self.weights[r.clone()]]
        };
        kernel_sum(at(&ri), ni, at(&rj), nj)
    }
}

/// The cheapest rule for a pair at separation `t` (grazing each other's planes as
/// `grazing_i`, `grazing_j`) whose estimate is at most `tolerance`, and that estimate: the product
/// rule of the lowest order that meets it, unless that costs more than the contour integral.
/// `points` is the product of the two patches' points at order 1, `edges` of their outlines' edges.
#[inline]
pub fn choose(t: f64, tolerance: f64, points: usize, edges: usize, grazing_i: f64, grazing_j: f64) -> (Rule, f64) {
    let contour = contour_error(t);
    if t > NEAR {
        // Dearer than the contour integral only where that misses the tolerance itself.
        let contour_cost = if contour > tolerance { f64::INFINITY } else { edges as f64 * CONTOUR_COST_PER_EDGE_PAIR };
        let rho = t + (1.0 + t * t).sqrt();
        let step = 1.0 / (rho * rho);
        let mut rho_power = 1.0;
        for m in 1..=MAX_ORDER {
            if (points * m.pow(4)) as f64 > contour_cost {
                break;
            }
            rho_power *= step;
            let e = estimate_at(rho_power, t, m, grazing_i, grazing_j);
            if e <= tolerance {
                return (Rule::Gauss(m), e);
            }
        }
    }
    (Rule::Contour, contour)
}

/// Centre (of the corners) and radius of the bounding sphere about it of `outline`, m.
pub fn bounding_sphere(outline: &[DVec3]) -> (DVec3, f64) {
    let c = outline.iter().copied().sum::<DVec3>() / outline.len() as f64;
    (c, outline.iter().fold(0.0f64, |r, v| r.max((*v - c).length())))
}

/// (1/π) Σ_a Σ_b w_a w_b (n_i · r)(−n_j · r) / r⁴, r = y_b − x_a, at least 0, for points x of a
/// planar patch (normal n_i) and y of another (n_j), coordinates and weights apart. On the planes,
/// n_i · r = n_i · (y − x_0) depends on y alone and −n_j · r = n_j · (x − y_0) on x alone.
fn kernel_sum(xs: [&[f64]; 4], ni: DVec3, ys: [&[f64]; 4], nj: DVec3) -> f64 {
    // The common sizes (both patches quadrilaterals at orders 1 to 4, or both triangles at 1 to 3) with
    // their sizes known, so that the loops unroll and run several points at once.
    macro_rules! fixed {
        ($($n:literal)*) => {
            match (xs[3].len(), ys[3].len()) {
                $(($n, $n) => return kernel_sum_fixed::<$n, $n>(xs, ni, ys, nj),)*
                _ => {}
            }
        };
    }
    fixed!(1 4 9 16 3 12 27);
    kernel_sum_any(xs, ni, ys, nj)
}

/// [`kernel_sum`] for `P` points on the source and `Q` on the target.
#[inline(never)]
fn kernel_sum_fixed<const P: usize, const Q: usize>(xs: [&[f64]; 4], ni: DVec3, ys: [&[f64]; 4], nj: DVec3) -> f64 {
    let fixed = |s: &[f64]| -> [f64; P] { s.try_into().expect("P points") };
    let (px, py, pz, pw) = (fixed(xs[0]), fixed(xs[1]), fixed(xs[2]), fixed(xs[3]));
    let fixed = |s: &[f64]| -> [f64; Q] { s.try_into().expect("Q points") };
    let (qx, qy, qz, qw) = (fixed(ys[0]), fixed(ys[1]), fixed(ys[2]), fixed(ys[3]));
    let (x0, y0) = (DVec3::new(px[0], py[0], pz[0]), DVec3::new(qx[0], qy[0], qz[0]));
    let heights: [f64; Q] = std::array::from_fn(|b| qw[b] * ni.dot(DVec3::new(qx[b], qy[b], qz[b]) - x0));
    let mut sum = 0.0;
    for a in 0..P {
        let (ax, ay, az) = (px[a], py[a], pz[a]);
        let height = nj.dot(DVec3::new(ax, ay, az) - y0);
        let mut inner = 0.0;
        for b in 0..Q {
            let (dx, dy, dz) = (qx[b] - ax, qy[b] - ay, qz[b] - az);
            let r2 = dx * dx + dy * dy + dz * dz;
            inner += heights[b] / (r2 * r2);
        }
        sum += pw[a] * height * inner;
    }
    (sum / std::f64::consts::PI).max(0.0)
}

/// [`kernel_sum`] for any number of points.
fn kernel_sum_any(xs: [&[f64]; 4], ni: DVec3, ys: [&[f64]; 4], nj: DVec3) -> f64 {
    let ([px, py, pz, pw], [qx, qy, qz, qw]) = (xs, ys);
    if pw.is_empty() || qw.is_empty() {
        return 0.0;
    }
    let (x0, y0) = (DVec3::new(px[0], py[0], pz[0]), DVec3::new(qx[0], qy[0], qz[0]));
    // w_b n_i · (y_b − x_0): each target point's weight times its height over the source's plane.
    let height_of = |b: usize| qw[b] * ni.dot(DVec3::new(qx[b], qy[b], qz[b]) - x0);
    let mut on_stack = [0.0f64; 48];
    let on_heap: Vec<f64>;
    let heights: &[f64] = if qw.len() <= on_stack.len() {
        for (b, h) in on_stack[..qw.len()].iter_mut().enumerate() {
            *h = height_of(b);
        }
        &on_stack[..qw.len()]
    } else {
        on_heap = (0..qw.len()).map(height_of).collect();
        &on_heap
    };
    let lanes = qw.len() / 4 * 4;
    let mut sum = 0.0;
    for a in 0..pw.len() {
        let (ax, ay, az) = (px[a], py[a], pz[a]);
        let height = nj.dot(DVec3::new(ax, ay, az) - y0);
        // Four sums side by side, so that the divisions run two or four at a time.
        let mut inner = [0.0f64; 4];
        let quads = qx[..lanes]
            .chunks_exact(4)
            .zip(qy[..lanes].chunks_exact(4))
            .zip(qz[..lanes].chunks_exact(4))
            .zip(heights[..lanes].chunks_exact(4));
        for (((cx, cy), cz), ch) in quads {
            for k in 0..4 {
                let (dx, dy, dz) = (cx[k] - ax, cy[k] - ay, cz[k] - az);
                let r2 = dx * dx + dy * dy + dz * dz;
                inner[k] += ch[k] / (r2 * r2);
            }
        }
        for b in lanes..qw.len() {
            let (dx, dy, dz) = (qx[b] - ax, qy[b] - ay, qz[b] - az);
            let r2 = dx * dx + dy * dy + dz * dz;
            inner[0] += heights[b] / (r2 * r2);
        }
        sum += pw[a] * height * ((inner[0] + inner[1]) + (inner[2] + inner[3]));
    }
    (sum / std::f64::consts::PI).max(0.0)
}

/// Whether the planar quadrilateral `q` is strictly convex (its bilinear map does not fold).
fn convex_quad(q: &[DVec3]) -> bool {
    let n = crate::geometry::newell_normal(q);
    (0..4).all(|k| (q[(k + 1) % 4] - q[k]).cross(q[(k + 2) % 4] - q[(k + 1) % 4]).dot(n) > 0.0)
}

/// The m × m Gauss points of the planar quadrilateral `q` through its bilinear map, with weights
/// that sum to its area.
fn quad_points(q: &[DVec3], m: usize, push: &mut impl FnMut(DVec3, f64)) {
    let nodes = gauss_legendre_nodes(m);
    for &(s, ws) in nodes {
        for &(t, wt) in nodes {
            let x = q[0] * ((1.0 - s) * (1.0 - t)) + q[1] * (s * (1.0 - t)) + q[2] * (s * t) + q[3] * ((1.0 - s) * t);
            let ds = (q[1] - q[0]) * (1.0 - t) + (q[2] - q[3]) * t;
            let dt = (q[3] - q[0]) * (1.0 - s) + (q[2] - q[1]) * s;
            push(x, ws * wt * ds.cross(dt).length());
        }
    }
}

/// The points of triangle `t`: the m × m points of [`quad_points`] on each of the three
/// quadrilaterals that join a corner, the midpoints of its edges and the centroid. (A collapsed
/// square would put a quadrilateral's corner at a triangle's corner and lose an order there.)
fn triangle_points(t: &[DVec3; 3], m: usize, push: &mut impl FnMut(DVec3, f64)) {
    let centroid = (t[0] + t[1] + t[2]) / 3.0;
    for k in 0..3 {
        let (a, b, c) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
        quad_points(&[a, (a + b) * 0.5, centroid, (a + c) * 0.5], m, push);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formfactor::contour::polygon_area_factor;
    use crate::formfactor::test_scenes::mesh_of;
    use crate::geometry::orthonormal_basis;
    use crate::rng::Pcg32 as Rng;

    fn patch_of(poly: Vec<DVec3>) -> Patch {
        crate::patch::patches(&mesh_of(&[poly])).remove(0)
    }

    /// A random convex planar quadrilateral (or triangle) about `c`, facing `n`, of size about `s`.
    fn random_polygon(rng: &mut Rng, c: DVec3, n: DVec3, s: f64, corners: usize) -> Vec<DVec3> {
        let (u, v) = orthonormal_basis(n);
        let aspect = 1.0 + 2.0 * rng.next_f64();
        let turn = rng.next_f64() * std::f64::consts::TAU;
        (0..corners)
            .map(|k| {
                let a = turn + std::f64::consts::TAU * (k as f64 + 0.3 * (rng.next_f64() - 0.5)) / corners as f64;
                c + u * (s * aspect * a.cos()) + v * (s * a.sin())
            })
            .collect()
    }

    /// Random pairs of patches, each wholly in front of the other, at separations 0.3 to 30.
    fn random_pairs(corners: usize) -> Vec<(Patch, Patch)> {
        let mut rng = Rng::from_key(7 + corners as u64);
        let mut out = Vec::new();
        while out.len() < 600 {
            let dir = DVec3::new(rng.next_f64() - 0.5, rng.next_f64() - 0.5, rng.next_f64() - 0.5).normalize();
            let distance = 10f64.powf(rng.next_f64() * 2.0 - 0.3);
            let n1 =
                (dir + DVec3::new(rng.next_f64() - 0.5, rng.next_f64() - 0.5, rng.next_f64() - 0.5) * 1.6).normalize();
            let n2 =
                (-dir + DVec3::new(rng.next_f64() - 0.5, rng.next_f64() - 0.5, rng.next_f64() - 0.5) * 1.6).normalize();
            let p = random_polygon(&mut rng, DVec3::ZERO, n1, 0.5, corners);
            let size = 0.5 * (0.3 + rng.next_f64());
            let q = random_polygon(&mut rng, dir * distance, n2, size, corners);
            let in_front = |a: &[DVec3], o: DVec3, n: DVec3| a.iter().all(|v| n.dot(*v - o) > 1e-9);
            if in_front(&q, p[0], n1) && in_front(&p, q[0], n2) {
                out.push((patch_of(p), patch_of(q)));
            }
        }
        // Pairs on perpendicular planes, each touching the other's plane (the cells of two faces
        // of a box along their common edge): the cosine over one patch falls to 0 at its edge.
        while out.len() < 900 {
            let (a, b) = (0.5 * (0.3 + rng.next_f64()), 0.5 * (0.3 + rng.next_f64()));
            let mut p = random_polygon(&mut rng, DVec3::ZERO, DVec3::Z, a, corners);
            let low = p.iter().fold(f64::INFINITY, |m, v| m.min(v.y));
            p.iter_mut().for_each(|v| v.y -= low);
            let mut q = random_polygon(&mut rng, DVec3::ZERO, DVec3::Y, b, corners);
            let low = q.iter().fold(f64::INFINITY, |m, v| m.min(v.z));
            let shift = DVec3::new(6.0 * (rng.next_f64() - 0.5), 0.0, 4.0 * rng.next_f64() - low);
            q.iter_mut().for_each(|v| *v += shift);
            out.push((patch_of(p), patch_of(q)));
        }
        // Cells of a closed cube's faces with every vertex inside a face moved by up to a quarter
        // cell (general quadrilaterals, as meshes have), split into triangles for 3 corners.
        let mut cube = crate::primitives::box_mesh(DVec3::ONE, [24; 3], crate::primitives::Facing::Inward).unwrap();
        for v in &mut cube.vertices {
            let on_side: Vec<bool> = (0..3).map(|k| (v[k].abs() - 0.5).abs() < 1e-12).collect();
            if on_side.iter().filter(|&&b| b).count() == 1 {
                for k in (0..3).filter(|&k| !on_side[k]) {
                    v[k] += (rng.next_f64() - 0.5) * 0.5 / 24.0;
                }
            }
        }
        let cells: Vec<Patch> =
            crate::patch::patches(&cube)
                .into_iter()
                .flat_map(|p| {
                    if corners == 4 {
                        vec![p]
                    } else {
                        p.triangles.iter().map(|t| patch_of(t.to_vec())).collect()
                    }
                })
                .collect();
        while out.len() < 2700 {
            let (i, j) = (rng.next_u32() as usize % cells.len(), rng.next_u32() as usize % cells.len());
            let (p, q) = (&cells[i].polygons[0], &cells[j].polygons[0]);
            let in_front = |a: &[DVec3], o: DVec3, n: DVec3| a.iter().all(|v| n.dot(*v - o) >= 0.0);
            let facing = cells[i].normal.dot(cells[j].normal) < 0.5;
            if i != j && facing && in_front(q, p[0], cells[i].normal) && in_front(p, q[0], cells[j].normal) {
                out.push((cells[i].clone(), cells[j].clone()));
            }
        }
        out
    }

    /// A_i F_ij by the 16-point product rule, computed on its own.
    fn reference_rule(a: &Patch, b: &Patch) -> f64 {
        let mut xs = Vec::new();
        let mut ys = Vec::new();
        for (p, out) in [(a, &mut xs), (b, &mut ys)] {
            let mut push = |x: DVec3, w: f64| out.push((x, w));
            if p.polygons[0].len() == 4 {
                quad_points(&p.polygons[0], 16, &mut push);
            } else {
                triangle_points(&p.triangles[0], 16, &mut push);
            }
        }
        let mut sum = 0.0;
        for &(x, wx) in &xs {
            for &(y, wy) in &ys {
                let r = y - x;
                sum += wx * wy * (a.normal.dot(r) * -b.normal.dot(r)) / r.length_squared().powi(2);
            }
        }
        sum / std::f64::consts::PI
    }

    #[test]
    fn the_estimate_bounds_the_true_error_of_every_order() {
        for corners in [4, 3] {
            let pairs = random_pairs(corners);
            let patches: Vec<Patch> = pairs.iter().flat_map(|(a, b)| [a.clone(), b.clone()]).collect();
            let rules = PatchRules::new(&patches);
            let mut worst: f64 = 0.0;
            for k in 0..pairs.len() {
                let (i, j) = (2 * k, 2 * k + 1);
                let (a, b) = (&patches[i], &patches[j]);
                let t = rules.separation(i, j);
                if t <= NEAR {
                    continue;
                }
                // The contour integral loses digits to cancellation as (distance / size)²: far
                // off, the 16-point rule is the reference, checked against the contour where both
                // are good.
                let contour = polygon_area_factor(&a.polygons[0], &b.polygons[0]);
                let (exact, accuracy) = if t < 1.5 { (contour, CONTOUR_ERROR) } else { (reference_rule(a, b), 0.0) };
                if (1.5..4.0).contains(&t) {
                    let r = reference_rule(a, b);
                    assert!((r - contour).abs() < CONTOUR_ERROR * contour, "t = {t}: {r} vs {contour}");
                }
                for m in 1..=MAX_ORDER {
                    let value = rules.area_factor(i, a.normal, j, b.normal, m);
                    let error = (value - exact).abs() / exact;
                    let (gi, gj) = (
                        grazing(&a.polygons[0], b.polygons[0][0], b.normal),
                        grazing(&b.polygons[0], a.polygons[0][0], a.normal),
                    );
                    let bound = estimate(t, m, gi, gj);
                    worst = worst.max(error / bound);
                    assert!(
                        error <= bound + accuracy,
                        "{corners} corners, t = {t:.3}, m = {m}: error {error:.3e} above the estimate {bound:.3e}"
                    );
                }
            }
            // The margin is real: the worst pair uses a good part of it, not a thousandth.
            assert!(worst > 0.05, "{corners} corners: the estimate is {:.0}× too loose", 1.0 / worst);
            eprintln!("{corners} corners: worst error / estimate {worst:.3}");
        }
    }

    #[test]
    fn the_fixed_size_sums_equal_the_general_one() {
        for corners in [4, 3] {
            let pairs = random_pairs(corners);
            let patches: Vec<Patch> = pairs.iter().take(200).flat_map(|(a, b)| [a.clone(), b.clone()]).collect();
            let rules = PatchRules::new(&patches);
            let at = |p: usize, m: usize| {
                let r = rules.range(p, m);
                [&rules.x[r.clone()], &rules.y[r.clone()], &rules.z[r.clone()], &rules.weights[r]]
            };
            for k in 0..patches.len() / 2 {
                let (i, j) = (2 * k, 2 * k + 1);
                for m in 1..=MAX_ORDER {
                    let (ni, nj) = (patches[i].normal, patches[j].normal);
                    let fast = kernel_sum(at(i, m), ni, at(j, m), nj);
                    let general = kernel_sum_any(at(i, m), ni, at(j, m), nj);
                    assert!(
                        (fast - general).abs() <= 1e-14 * general,
                        "{corners} corners, m = {m}: {fast} against {general}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_row_chooses_as_each_pair_alone() {
        let pairs = random_pairs(4);
        let patches: Vec<Patch> = pairs.iter().take(300).flat_map(|(a, b)| [a.clone(), b.clone()]).collect();
        let rules = PatchRules::new(&patches);
        let mut out = Vec::new();
        for tolerance in [1e-2, 1e-6, 1e-9] {
            for k in 0..patches.len() / 2 {
                let i = 2 * k;
                // Every other patch of the set as a target of i (not all in front of it: the
                // choice is arithmetic on their geometry, the same either way).
                let js: Vec<u32> = (1..patches.len()).step_by(2).map(|j| j as u32).collect();
                rules.choose_row(i, &js, tolerance, &mut out);
                assert_eq!(out.len(), js.len());
                for (&j, got) in js.iter().zip(&out) {
                    assert_eq!(*got, rules.choose_for(i, j as usize, tolerance), "pair ({i}, {j}) at {tolerance}");
                    // The grazing factors from the kept planes and corners are the outlines' own.
                    let (a, b) = (&patches[i], &patches[j as usize]);
                    assert_eq!(rules.grazing(i, j as usize), grazing(&a.polygons[0], b.polygons[0][0], b.normal));
                    assert_eq!(rules.grazing(j as usize, i), grazing(&b.polygons[0], a.polygons[0][0], a.normal));
                }
            }
        }
    }

    #[test]
    fn the_weights_sum_to_the_area() {
        let mut rng = Rng::from_key(3);
        for corners in [3, 4, 5] {
            let p = patch_of(random_polygon(&mut rng, DVec3::new(1.0, 2.0, 3.0), DVec3::Y, 0.7, corners));
            let rules = PatchRules::new(std::slice::from_ref(&p));
            for m in 1..=MAX_ORDER {
                let sum: f64 = rules.weights[rules.range(0, m)].iter().sum();
                assert!((sum - p.area).abs() < 1e-13 * p.area, "{corners} corners, m = {m}: {sum} vs {}", p.area);
            }
        }
    }

    #[test]
    fn the_rule_chosen_meets_the_tolerance_and_costs_less_than_the_contour() {
        for tolerance in [1e-3, 1e-6, 1e-9] {
            for t in [0.1, 0.5, 1.0, 3.0, 10.0, 100.0] {
                let (rule, e) = choose(t, tolerance, 1, 16, 0.0, 0.0);
                assert!(e <= tolerance, "t = {t}, tol {tolerance}: {rule:?} estimated at {e}");
                if let Rule::Gauss(m) = rule {
                    assert!(m == 1 || estimate(t, m - 1, 0.0, 0.0) > tolerance, "a cheaper order would do");
                    assert!((m.pow(4)) as f64 <= 16.0 * CONTOUR_COST_PER_EDGE_PAIR);
                }
            }
        }
        assert_eq!(choose(0.1, 1e-3, 1, 16, 0.0, 0.0).0, Rule::Contour);
        assert_eq!(choose(1000.0, 1e-3, 1, 16, 0.0, 0.0).0, Rule::Gauss(1));
        // Triangles have three times the points: a rule worth it for quadrilaterals may not be.
        assert_eq!(choose(4.0, 1e-6, 1, 16, 0.0, 0.0).0, Rule::Gauss(4));
        assert_eq!(choose(4.0, 1e-6, 9, 9, 0.0, 0.0).0, Rule::Contour);
        // Far apart the contour integral loses digits: past the tolerance, a dearer rule is taken.
        let (rule, e) = choose(300.0, 1e-9, 9, 9, 0.0, 0.0);
        assert!(matches!(rule, Rule::Gauss(_)) && e <= 1e-9, "{rule:?} {e}");
        assert_eq!(choose(3000.0, 1e-14, 9, 9, 1.0, 1.0), (Rule::Contour, contour_error(3000.0)));
    }
}
