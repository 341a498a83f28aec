//! Exact form factors between two fully visible polygons by the contour (line) integral of
//! Sparrow (1963): A_i F_ij = (1/2π) ∮_{∂i} ∮_{∂j} ln r  dx_i · dx_j  (m²).
//!
//! Valid for planar polygons that see each other whole and each lie in front of the other's
//! plane; polygons that share an edge or a corner are fine (the integrand is integrable).
//! Edge pairs are integrated exactly when parallel (a closed form) and otherwise with the inner
//! integral in closed form and the outer one by tanh-sinh quadrature, split at the point of
//! closest approach so that near-singular pairs converge.

use super::quadrature::{gauss_legendre_8, tanh_sinh};
use crate::geometry::DVec3;

/// G(x, h) = ∫_0^x ½ ln(h² + t²) dt (+ const) = ½ x ln(h² + x²) − x + h atan(x / h).
#[inline]
fn line_log_antiderivative(x: f64, h: f64) -> f64 {
    let r2 = h * h + x * x;
    let log_term = if r2 > 0.0 { 0.5 * x * r2.ln() } else { 0.0 };
    let atan_term = if h > 0.0 { h * (x / h).atan() } else { 0.0 };
    log_term - x + atan_term
}

/// K(x, h) = ∫ G(x, h) dx, up to terms linear in x that cancel in the four-corner sum:
/// ¼ (x² − h²) ln(h² + x²) − ¾ x² + h x atan(x / h).
#[inline]
fn line_log_double_antiderivative(x: f64, h: f64) -> f64 {
    let r2 = h * h + x * x;
    let log_term = if r2 > 0.0 { 0.25 * (x * x - h * h) * r2.ln() } else { 0.0 };
    let atan_term = if h > 0.0 { h * x * (x / h).atan() } else { 0.0 };
    log_term - 0.75 * x * x + atan_term
}

/// ∫_0^L ln |p − (c + v ê)| dv for a point p and the segment from c along unit ê of length L.
#[inline]
fn point_segment_log_integral(p: DVec3, c: DVec3, unit_dir: DVec3, length: f64) -> f64 {
    let w = p - c;
    let along = w.dot(unit_dir);
    let h = (w - unit_dir * along).length();
    line_log_antiderivative(length - along, h) - line_log_antiderivative(-along, h)
}

/// Closest distance between segments [a, b] and [c, d], m, and the parameter on [a, b] (0..1)
/// of the closest point (Ericson 2005, "Real-Time Collision Detection", §5.1.9).
fn segment_segment_closest(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> (f64, f64) {
    let d1 = b - a;
    let d2 = d - c;
    let r = a - c;
    let aa = d1.length_squared();
    let ee = d2.length_squared();
    let f = d2.dot(r);
    let cc = d1.dot(r);
    let bb = d1.dot(d2);
    let denom = aa * ee - bb * bb;
    let mut s = if denom > 1e-14 * aa * ee { ((bb * f - cc * ee) / denom).clamp(0.0, 1.0) } else { 0.0 };
    let mut t = (bb * s + f) / ee;
    if t < 0.0 {
        t = 0.0;
        s = (-cc / aa).clamp(0.0, 1.0);
    } else if t > 1.0 {
        t = 1.0;
        s = ((bb - cc) / aa).clamp(0.0, 1.0);
    }
    (((a + d1 * s) - (c + d2 * t)).length(), s)
}

/// A straight edge: start, unit direction, length (m).
#[derive(Clone, Copy, Debug)]
struct Edge {
    start: DVec3,
    end: DVec3,
    unit: DVec3,
    length: f64,
}

impl Edge {
    #[inline]
    fn new(start: DVec3, end: DVec3) -> Edge {
        let e = end - start;
        let length = e.length();
        Edge { start, end, unit: if length > 0.0 { e / length } else { DVec3::ZERO }, length }
    }
}

/// ∫ over edge ab ∫ over edge cd of ln r dx₁·dx₂ for two straight edges, m².
pub fn edge_pair_log_integral(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> f64 {
    edge_pair(&Edge::new(a, b), &Edge::new(c, d))
}

fn edge_pair(p: &Edge, q: &Edge) -> f64 {
    let (len1, len2) = (p.length, q.length);
    if len1 == 0.0 || len2 == 0.0 {
        return 0.0;
    }
    let (u1, u2) = (p.unit, q.unit);
    let cos = u1.dot(u2);
    if cos.abs() < 1e-15 {
        return 0.0;
    }
    let (a, b, c, d) = (p.start, p.end, q.start, q.end);
    let cross = u1.cross(u2).length_squared();
    if cross < 1e-24 {
        // Parallel edges: a closed form. With w = c − a split into ξ along ê₁ and h across,
        // ∫_0^{L1}∫_0^{L2} ln √(h² + (u − v − ξ)²) dv du = K(L1−ξ) − K(−ξ) − K(L1−L2−ξ) + K(−L2−ξ)
        // where the second edge runs along ê₁ (its direction sign is carried by cos).
        let w = c - a;
        let xi = w.dot(u1);
        let h = (w - u1 * xi).length();
        // Parametrise the second edge along ê₁: it starts at ξ₀ and ends at ξ₀ + sign L2.
        let (start, end) = if cos > 0.0 { (xi, xi + len2) } else { (xi - len2, xi) };
        let k = |x: f64| line_log_double_antiderivative(x, h);
        let value = k(len1 - start) - k(-start) - k(len1 - end) + k(-end);
        return value * cos.signum();
    }
    // General position: closed-form inner integral along [c, d], quadrature along [a, b].
    let e1 = b - a;
    let inner = |s: f64| point_segment_log_integral(a + e1 * s, c, u2, len2);
    let (distance, s_closest) = segment_segment_closest(a, b, c, d);
    let integral = if distance > 2.0 * (len1 + len2) {
        gauss_legendre_8(0.0, 1.0, inner)
    } else if s_closest <= 0.0 || s_closest >= 1.0 {
        tanh_sinh(0.0, 1.0, inner)
    } else {
        tanh_sinh(0.0, s_closest, inner) + tanh_sinh(s_closest, 1.0, inner)
    };
    integral * len1 * cos
}

/// The edges of a closed polygon.
fn edges_of(poly: &[DVec3], out: &mut Vec<Edge>) {
    out.clear();
    out.extend((0..poly.len()).map(|k| Edge::new(poly[k], poly[(k + 1) % poly.len()])));
}

/// A_i F_ij, m², between polygons `from` and `to` (corners counter-clockwise about their front
/// normals), by Sparrow's contour integral. The caller guarantees full mutual visibility and that
/// each polygon lies in front of the other's plane (clip with [`super::analytic::clip_polygon`]).
pub fn polygon_area_factor(from: &[DVec3], to: &[DVec3]) -> f64 {
    thread_local! {
        static EDGES: std::cell::RefCell<(Vec<Edge>, Vec<Edge>)> = const { std::cell::RefCell::new((Vec::new(), Vec::new())) };
    }
    EDGES.with(|cell| {
        let (from_edges, to_edges) = &mut *cell.borrow_mut();
        edges_of(from, from_edges);
        edges_of(to, to_edges);
        let mut sum = 0.0;
        for p in from_edges.iter() {
            for q in to_edges.iter() {
                sum += edge_pair(p, q);
            }
        }
        // With both contours counter-clockwise about their front normals the sum carries the sign.
        sum / (2.0 * std::f64::consts::PI)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(z: f64, size: f64, up: bool) -> Vec<DVec3> {
        let s = size;
        let mut p = vec![DVec3::new(0., 0., z), DVec3::new(s, 0., z), DVec3::new(s, s, z), DVec3::new(0., s, z)];
        if !up {
            p.reverse();
        }
        p
    }

    #[test]
    fn parallel_squares_match_closed_form() {
        // Unit squares 1 apart, facing each other: 0.199825 (Howell, C-11).
        let from = square(0.0, 1.0, true);
        let to = square(1.0, 1.0, false);
        let f = polygon_area_factor(&from, &to);
        assert!((f - 0.199_824_9).abs() < 2e-7, "{f}");
    }

    #[test]
    fn parallel_edge_closed_form_matches_quadrature() {
        let (a, b) = (DVec3::ZERO, DVec3::new(1.0, 0.0, 0.0));
        let (c, d) = (DVec3::new(0.3, 0.4, 0.2), DVec3::new(1.7, 0.4, 0.2));
        let exact = edge_pair_log_integral(a, b, c, d);
        let u2 = (d - c).normalize();
        let numeric = tanh_sinh(0.0, 1.0, |s| point_segment_log_integral(a + (b - a) * s, c, u2, 1.4));
        assert!((exact - numeric).abs() < 1e-12, "{exact} vs {numeric}");
        // Reversing one edge flips the sign.
        assert!((edge_pair_log_integral(a, b, d, c) + exact).abs() < 1e-12);
    }

    #[test]
    fn coincident_edges_have_the_closed_form_value() {
        // ∫_0^1∫_0^1 ln|u − v| du dv = −3/2.
        let (a, b) = (DVec3::ZERO, DVec3::X);
        assert!((edge_pair_log_integral(a, b, a, b) + 1.5).abs() < 1e-13);
    }

    #[test]
    fn skew_edges_touching_at_a_corner_converge() {
        // Perpendicular edges give zero; at 60° the pair sharing a corner must match a fine
        // midpoint double sum of the log kernel to its accuracy.
        let (a, b) = (DVec3::ZERO, DVec3::X);
        let d = DVec3::new(0.5, 0.75f64.sqrt(), 0.0);
        let v = edge_pair_log_integral(a, b, a, d);
        let n = 2000;
        let mut brute = 0.0;
        for i in 0..n {
            for j in 0..n {
                let p = (b - a) * ((i as f64 + 0.5) / n as f64);
                let q = d * ((j as f64 + 0.5) / n as f64);
                brute += (p - q).length().ln();
            }
        }
        brute *= 0.5 / (n * n) as f64;
        assert!((v - brute).abs() < 2e-4, "{v} vs {brute}");
    }
}
