//! Lambert's contour formula for the form factor from a differential area to a polygon, and the
//! exact visible part of a triangle seen from a point with occluders (beam clipping).
//!
//! F_{dA→P} = (1 / 2π) Σ_k γ_k n · (R_k × R_{k+1}) / |R_k × R_{k+1}| with R_k the vectors from the
//! point to the corners and γ_k the angle between R_k and R_{k+1} (Lambert 1760; Baum, Rushmeier &
//! Winget 1989). It is exact for a polygon in full view that lies above the point's tangent plane.

use crate::geometry::{orthonormal_basis, DVec3};

/// Form factor from a differential area at `x` with unit normal `n` to the polygon `poly`
/// (counter-clockwise about its front normal, seen from its front, wholly above the tangent
/// plane of x, in full view). Dimensionless.
pub fn lambert_polygon(x: DVec3, n: DVec3, poly: &[DVec3]) -> f64 {
    let mut sum = 0.0;
    for k in 0..poly.len() {
        let r0 = poly[k] - x;
        let r1 = poly[(k + 1) % poly.len()] - x;
        let c = r0.cross(r1);
        let c_len = c.length();
        if c_len == 0.0 {
            continue;
        }
        let angle = c_len.atan2(r0.dot(r1));
        sum += angle * n.dot(c) / c_len;
    }
    -sum / (2.0 * std::f64::consts::PI)
}

/// Clips a convex or non-convex polygon to the half-space `normal · (p − origin) ≥ 0`
/// (Sutherland–Hodgman), into `out`.
pub fn clip_polygon(poly: &[DVec3], origin: DVec3, normal: DVec3, out: &mut Vec<DVec3>) {
    out.clear();
    if poly.is_empty() {
        return;
    }
    let dist = |p: DVec3| normal.dot(p - origin);
    // Wholly inside (the common case for a blocker and most planes of a beam): kept as it is.
    if poly.iter().all(|&p| dist(p) >= 0.0) {
        out.extend_from_slice(poly);
        return;
    }
    let mut prev = poly[poly.len() - 1];
    let mut d_prev = dist(prev);
    for &cur in poly {
        let d_cur = dist(cur);
        if d_cur >= 0.0 {
            if d_prev < 0.0 {
                out.push(prev + (cur - prev) * (d_prev / (d_prev - d_cur)));
            }
            out.push(cur);
        } else if d_prev >= 0.0 {
            out.push(prev + (cur - prev) * (d_prev / (d_prev - d_cur)));
        }
        prev = cur;
        d_prev = d_cur;
    }
    // A plane through a corner emits that corner twice, exactly or to an ulp: keep one.
    let size = poly.iter().fold(0.0f64, |m, p| m.max((*p - poly[0]).abs().max_element()));
    let close = |a: &DVec3, b: &DVec3| (*a - *b).abs().max_element() <= 1e-12 * size;
    out.dedup_by(|a, b| close(a, b));
    while out.len() > 1 && close(&out[0], &out[out.len() - 1]) {
        out.pop();
    }
}

/// Area of a planar polygon, m² (half the length of Newell's normal).
pub fn polygon_area(poly: &[DVec3]) -> f64 {
    0.5 * crate::geometry::newell_normal(poly).length()
}

type P2 = [f64; 2];

fn area2(poly: &[P2]) -> f64 {
    let mut a = 0.0;
    for k in 0..poly.len() {
        let p = poly[k];
        let q = poly[(k + 1) % poly.len()];
        a += p[0] * q[1] - p[1] * q[0];
    }
    0.5 * a
}

fn bounds2(poly: &[P2]) -> [f64; 4] {
    poly.iter().fold([f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY], |b, p| {
        [b[0].min(p[0]), b[1].min(p[1]), b[2].max(p[0]), b[3].max(p[1])]
    })
}

/// Removes from a counter-clockwise convex polygon the corners that repeat their predecessor
/// (within `tol`, m) and those on the straight line through their neighbours.
fn strictly_convex(poly: &mut Vec<P2>, tol: f64) {
    let mut changed = true;
    while changed && poly.len() >= 3 {
        changed = false;
        let n = poly.len();
        for k in 0..n {
            let a = poly[(k + n - 1) % n];
            let b = poly[k];
            let c = poly[(k + 1) % n];
            let (ab, bc) = ([b[0] - a[0], b[1] - a[1]], [c[0] - b[0], c[1] - b[1]]);
            let len_ab = (ab[0] * ab[0] + ab[1] * ab[1]).sqrt();
            let len_bc = (bc[0] * bc[0] + bc[1] * bc[1]).sqrt();
            let cross = ab[0] * bc[1] - ab[1] * bc[0];
            if len_ab <= tol || len_bc <= tol || cross <= tol * (len_ab + len_bc) {
                poly.remove(k);
                changed = true;
                break;
            }
        }
    }
}

/// Splits convex `poly` by the line through `a`, `b`: the part left of a→b into `inside`,
/// the part right of it into `outside`.
fn split_by_line(poly: &[P2], a: P2, b: P2, inside: &mut Vec<P2>, outside: &mut Vec<P2>) {
    inside.clear();
    outside.clear();
    let side = |p: P2| (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
    let n = poly.len();
    for k in 0..n {
        let p = poly[k];
        let q = poly[(k + 1) % n];
        let sp = side(p);
        let sq = side(q);
        if sp >= 0.0 {
            inside.push(p);
        }
        if sp <= 0.0 {
            outside.push(p);
        }
        if (sp > 0.0 && sq < 0.0) || (sp < 0.0 && sq > 0.0) {
            let t = sp / (sp - sq);
            let x = [p[0] + (q[0] - p[0]) * t, p[1] + (q[1] - p[1]) * t];
            inside.push(x);
            outside.push(x);
        }
    }
}

fn beam_key(x: DVec3, n: DVec3, target: &[DVec3]) -> [DVec3; 4] {
    [x, n, target[0], target[target.len() - 1]]
}

/// Scratch space and the result of the visible-part clipping: the visible region of a convex target
/// polygon as convex pieces in its own plane.
#[derive(Default)]
pub struct VisibleRegion {
    pieces: Vec<Vec<P2>>,
    next: Vec<Vec<P2>>,
    inside: Vec<P2>,
    outside: Vec<P2>,
    clip_a: Vec<DVec3>,
    clip_b: Vec<DVec3>,
    origin: DVec3,
    axis_u: DVec3,
    axis_v: DVec3,
    /// The half-spaces bounding the beam over the target from a viewpoint, as (origin, inward
    /// normal), in the order they clip, and what they were computed for (viewpoint, its normal,
    /// the target's first and last corners).
    beam: Vec<(DVec3, DVec3)>,
    beam_from: Option<[DVec3; 4]>,
    /// Whether any blocker removed part of the target.
    pub occluded: bool,
}

/// Most convex pieces kept for one target; beyond it the smallest are dropped (counted as
/// hidden). Bounded so that a pathological scene cannot run away.
const MAX_PIECES: usize = 4096;

impl VisibleRegion {
    /// Starts with the whole convex `target` (counter-clockwise about `target_normal`) visible.
    pub fn reset(&mut self, target: &[DVec3], target_normal: DVec3) {
        let (u, v) = orthonormal_basis(target_normal);
        self.origin = target[0];
        self.axis_u = u;
        self.axis_v = v;
        self.pieces.clear();
        let piece: Vec<P2> = target.iter().map(|&p| self.world_to_plane(p)).collect();
        self.pieces.push(piece);
        self.beam_from = None;
        self.occluded = false;
    }

    /// The half-spaces of the beam from `x` (normal `n`) over `target`: strictly in front of the
    /// target's plane (a neighbour in that plane shades nothing), away from x's own depth (a part
    /// at the viewpoint's depth would project to infinity), strictly above x's tangent plane (a
    /// surface in that plane, the source's own plate, hides nothing that x sees), and inside the
    /// side plane through x and each edge of the target.
    fn set_beam(&mut self, x: DVec3, n: DVec3, target: &[DVec3], target_normal: DVec3) {
        self.beam.clear();
        let depth_x = target_normal.dot(x - target[0]);
        let clearance = 1e-9 * depth_x;
        self.beam.push((target[0] + target_normal * clearance, target_normal));
        self.beam.push((x - target_normal * clearance, -target_normal));
        self.beam.push((x + n * clearance, n));
        let centroid = target.iter().copied().sum::<DVec3>() / target.len() as f64;
        let target_size = target.iter().fold(0.0f64, |m, p| m.max((*p - centroid).length()));
        for k in 0..target.len() {
            let p = target[k];
            let q = target[(k + 1) % target.len()];
            // A (near) zero-length edge has no side plane of its own; the others bound the beam.
            if (q - p).length() <= 1e-9 * target_size {
                continue;
            }
            let side_normal = (q - x).cross(p - x);
            // Inward: the side of the target's centroid, strictly inside a convex target (a
            // neighbouring corner may lie on this very plane).
            let inward = if side_normal.dot(centroid - x) < 0.0 { -side_normal } else { side_normal };
            self.beam.push((x, inward));
        }
        self.beam_from = Some(beam_key(x, n, target));
    }

    fn world_to_plane(&self, p: DVec3) -> P2 {
        let d = p - self.origin;
        [d.dot(self.axis_u), d.dot(self.axis_v)]
    }

    fn plane_to_world(&self, p: P2) -> DVec3 {
        self.origin + self.axis_u * p[0] + self.axis_v * p[1]
    }

    /// Removes from the visible region the shadow of `blocker` (any polygon, m) cast from the
    /// viewpoint `x` (with unit normal `n`) onto the target's plane. The target is convex, its
    /// corners `target` counter-clockwise about `target_normal`, and x lies in front of it.
    pub fn subtract_blocker(&mut self, x: DVec3, n: DVec3, target: &[DVec3], target_normal: DVec3, blocker: &[DVec3]) {
        if self.pieces.is_empty() {
            return;
        }
        // Keep the part of the blocker inside the beam from x over the target. A blocker wholly
        // outside one of its half-spaces would be clipped away whole: it is left at once.
        if self.beam_from != Some(beam_key(x, n, target)) {
            self.set_beam(x, n, target, target_normal);
        }
        if self.beam.iter().any(|&(o, m)| blocker.iter().all(|&v| m.dot(v - o) < 0.0)) {
            return;
        }
        let depth_x = target_normal.dot(x - target[0]);
        let mut a = std::mem::take(&mut self.clip_a);
        let mut b = std::mem::take(&mut self.clip_b);
        a.clear();
        a.extend_from_slice(blocker);
        for &(origin, normal) in &self.beam {
            if a.len() < 3 {
                break;
            }
            clip_polygon(&a, origin, normal, &mut b);
            std::mem::swap(&mut a, &mut b);
        }
        if a.len() >= 3 {
            // Project from x onto the target plane.
            let mut shadow: Vec<P2> = a
                .iter()
                .map(|&p| {
                    let depth_p = target_normal.dot(p - target[0]);
                    let t = depth_x / (depth_x - depth_p);
                    self.world_to_plane(x + (p - x) * t)
                })
                .collect();
            let area = area2(&shadow);
            if area < 0.0 {
                shadow.reverse();
            }
            // Clipping leaves repeated and collinear corners; a zero-length or straight-through
            // edge would split pieces wrongly, so keep a strictly convex outline.
            let scale = self.pieces.iter().flatten().fold(0.0f64, |m, p| m.max(p[0].abs()).max(p[1].abs()));
            strictly_convex(&mut shadow, 1e-12 * scale.max(f64::MIN_POSITIVE));
            let target_area: f64 = self.pieces.iter().map(|p| area2(p).abs()).sum();
            if shadow.len() >= 3 && area2(&shadow) > 1e-13 * target_area {
                self.subtract_convex(&shadow);
            }
        }
        self.clip_a = a;
        self.clip_b = b;
    }

    /// Removes the convex counter-clockwise polygon `shadow` from every piece.
    fn subtract_convex(&mut self, shadow: &[P2]) {
        let sb = bounds2(shadow);
        let target_area: f64 = self.pieces.iter().map(|p| area2(p).abs()).sum();
        let tiny = 1e-14 * target_area.max(f64::MIN_POSITIVE);
        let mut next = std::mem::take(&mut self.next);
        next.clear();
        let pieces = std::mem::take(&mut self.pieces);
        for piece in pieces {
            let pb = bounds2(&piece);
            if pb[2] <= sb[0] || sb[2] <= pb[0] || pb[3] <= sb[1] || sb[3] <= pb[1] {
                next.push(piece);
                continue;
            }
            let mut rest = piece;
            let mut cut = false;
            for k in 0..shadow.len() {
                let a = shadow[k];
                let b = shadow[(k + 1) % shadow.len()];
                split_by_line(&rest, a, b, &mut self.inside, &mut self.outside);
                if self.outside.len() >= 3 && area2(&self.outside).abs() > tiny {
                    next.push(self.outside.clone());
                    cut = true;
                }
                if self.inside.len() < 3 || area2(&self.inside).abs() <= tiny {
                    rest.clear();
                    break;
                }
                rest.clear();
                rest.extend_from_slice(&self.inside);
            }
            // `rest` now lies inside the shadow: it is hidden. If no edge cut the piece and
            // nothing of it is inside, it was kept whole above.
            if rest.len() >= 3 || cut {
                self.occluded = true;
            } else if !cut && rest.is_empty() {
                // Entirely outside the shadow but found by the bounding test: it was pushed as
                // an `outside` part already, or it was degenerate.
            }
        }
        if next.len() > MAX_PIECES {
            next.sort_by(|p, q| area2(q).abs().total_cmp(&area2(p).abs()));
            next.truncate(MAX_PIECES);
        }
        self.pieces = next;
    }

    /// Form factor from the differential area at `x` with unit normal `n` to the visible region.
    pub fn form_factor(&self, x: DVec3, n: DVec3) -> f64 {
        let mut poly = Vec::with_capacity(8);
        let mut f = 0.0;
        for piece in &self.pieces {
            poly.clear();
            poly.extend(piece.iter().map(|&p| self.plane_to_world(p)));
            f += lambert_polygon(x, n, &poly);
        }
        f
    }

    /// Visible area of the target, m².
    pub fn area(&self) -> f64 {
        self.pieces.iter().map(|p| area2(p).abs()).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A regular polygon of `n` corners with the area of the disk of radius r, centred on the
    /// z axis at height h, facing down (its front towards the origin).
    fn equal_area_disk(r: f64, h: f64, n: usize) -> Vec<DVec3> {
        let step = 2.0 * std::f64::consts::PI / n as f64;
        let rc = r * (step / step.sin()).sqrt();
        (0..n).rev().map(|k| DVec3::new(rc * (k as f64 * step).cos(), rc * (k as f64 * step).sin(), h)).collect()
    }

    #[test]
    fn point_to_coaxial_disk() {
        for (r, h) in [(1.0, 1.0), (0.5, 2.0), (3.0, 0.1)] {
            let f = lambert_polygon(DVec3::ZERO, DVec3::Z, &equal_area_disk(r, h, 2048));
            let exact = r * r / (h * h + r * r);
            assert!((f - exact).abs() < 1e-6 * exact, "r={r} h={h}: {f} vs {exact}");
        }
    }

    #[test]
    fn point_under_corner_of_square() {
        // (1/2π)[a/√(1+a²) atan(b/√(1+a²)) + b/√(1+b²) atan(a/√(1+b²))], a = b = 1: 0.138532.
        let sq = [DVec3::new(0., 0., 1.), DVec3::new(0., 1., 1.), DVec3::new(1., 1., 1.), DVec3::new(1., 0., 1.)];
        let f = lambert_polygon(DVec3::ZERO, DVec3::Z, &sq);
        let s = 0.5f64.sqrt();
        let exact = (2.0 * s * s.atan()) / (2.0 * std::f64::consts::PI);
        assert!((f - exact).abs() < 1e-14, "{f} vs {exact}");
        assert!((f - 0.138_532).abs() < 1e-6);
    }

    #[test]
    fn clipping_keeps_the_upper_half() {
        let sq = [DVec3::new(-1., -1., 0.), DVec3::new(1., -1., 0.), DVec3::new(1., 1., 0.), DVec3::new(-1., 1., 0.)];
        let mut out = Vec::new();
        clip_polygon(&sq, DVec3::ZERO, DVec3::Y, &mut out);
        assert!((polygon_area(&out) - 2.0).abs() < 1e-15);
        clip_polygon(&sq, DVec3::new(0., 2., 0.), DVec3::Y, &mut out);
        assert!(out.is_empty());
    }

    #[test]
    fn a_coaxial_blocker_removes_exactly_its_shadow() {
        // Target: a large square at height 2 facing down; blocker: a small square at height 1,
        // whose shadow from the origin is a square twice its size.
        let target =
            [DVec3::new(-2., -2., 2.), DVec3::new(-2., 2., 2.), DVec3::new(2., 2., 2.), DVec3::new(2., -2., 2.)];
        let tn = -DVec3::Z;
        let blocker = [
            DVec3::new(-0.25, -0.25, 1.),
            DVec3::new(0.25, -0.25, 1.),
            DVec3::new(0.25, 0.25, 1.),
            DVec3::new(-0.25, 0.25, 1.),
        ];
        let mut region = VisibleRegion::default();
        region.reset(&target, tn);
        region.subtract_blocker(DVec3::ZERO, DVec3::Z, &target, tn, &blocker);
        assert!(region.occluded);
        assert!((region.area() - (16.0 - 1.0)).abs() < 1e-12, "{}", region.area());
        let shadow = [
            DVec3::new(-0.5, -0.5, 2.),
            DVec3::new(-0.5, 0.5, 2.),
            DVec3::new(0.5, 0.5, 2.),
            DVec3::new(0.5, -0.5, 2.),
        ];
        let expected =
            lambert_polygon(DVec3::ZERO, DVec3::Z, &target) - lambert_polygon(DVec3::ZERO, DVec3::Z, &shadow);
        assert!((region.form_factor(DVec3::ZERO, DVec3::Z) - expected).abs() < 1e-13);
    }

    #[test]
    fn blockers_behind_the_target_or_beside_the_beam_change_nothing() {
        let target =
            [DVec3::new(-1., -1., 1.), DVec3::new(-1., 1., 1.), DVec3::new(1., 1., 1.), DVec3::new(1., -1., 1.)];
        let tn = -DVec3::Z;
        let mut region = VisibleRegion::default();
        region.reset(&target, tn);
        let behind = [DVec3::new(-0.5, -0.5, 1.5), DVec3::new(0.5, -0.5, 1.5), DVec3::new(0.0, 0.5, 1.5)];
        let beside = [DVec3::new(3., -0.5, 0.5), DVec3::new(4., -0.5, 0.5), DVec3::new(3.5, 0.5, 0.5)];
        let below = [DVec3::new(-0.5, -0.5, -0.5), DVec3::new(0.5, -0.5, -0.5), DVec3::new(0.0, 0.5, -0.5)];
        for b in [behind, beside, below] {
            region.subtract_blocker(DVec3::ZERO, DVec3::Z, &target, tn, &b);
        }
        assert!(!region.occluded);
        assert!((region.area() - 4.0).abs() < 1e-14);
    }

    #[test]
    fn overlapping_blockers_do_not_double_count() {
        let target =
            [DVec3::new(-1., -1., 1.), DVec3::new(-1., 1., 1.), DVec3::new(1., 1., 1.), DVec3::new(1., -1., 1.)];
        let tn = -DVec3::Z;
        let mut region = VisibleRegion::default();
        region.reset(&target, tn);
        // Two half-height squares covering [-0.4, 0.2] and [-0.2, 0.4] in x at z = 0.5:
        // shadows [-0.8, 0.4] and [-0.4, 0.8] overlap; union [-0.8, 0.8] × [-0.8, 0.8] → 2.56 m².
        let sq = |x0: f64, x1: f64| {
            [DVec3::new(x0, -0.4, 0.5), DVec3::new(x1, -0.4, 0.5), DVec3::new(x1, 0.4, 0.5), DVec3::new(x0, 0.4, 0.5)]
        };
        region.subtract_blocker(DVec3::ZERO, DVec3::Z, &target, tn, &sq(-0.4, 0.2));
        region.subtract_blocker(DVec3::ZERO, DVec3::Z, &target, tn, &sq(-0.2, 0.4));
        assert!((region.area() - (4.0 - 2.56)).abs() < 1e-12, "{}", region.area());
    }
}
