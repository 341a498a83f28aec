//! Triangles of one plane merged into fewer convex polygons covering the same area, so that a wall
//! cut into a grid of patches shades as a few rectangles instead of hundreds of triangles.
//!
//! Greedy, as Hertel and Mehlhorn (1983) partition a polygon into convex pieces: two polygons that
//! share a whole edge (the same two corners, met in opposite directions) become one where their
//! union is convex; a corner left on a straight line is dropped. Triangles that meet only in part
//! of an edge (a T-junction) are not merged, so the result covers exactly the union of the input,
//! never more: each merged polygon is the union of the triangles it lists.

use rustc_hash::FxHashMap;

use crate::geometry::{orthonormal_basis, DVec3};

/// Most corners a merged polygon may have: merging stops there (a finely tessellated disk becomes
/// a few polygons, not one of thousands of corners).
pub const MAX_CORNERS: usize = 32;

/// Relative tolerance of the straightness and convexity tests (sine of the angle at a corner).
const STRAIGHT: f64 = 1e-12;

/// A convex polygon of the merge: its corners (counter-clockwise about the plane's normal) and the
/// indices (into the input) of the triangles it is the union of.
#[derive(Clone, Debug, PartialEq)]
pub struct Merged {
    pub corners: Vec<DVec3>,
    pub triangles: Vec<u32>,
}

struct Polygon {
    /// Corner ids, counter-clockwise about the normal.
    corners: Vec<u32>,
    triangles: Vec<u32>,
}

/// Merges `triangles` (all in one plane with unit normal `normal`, of either winding) into convex
/// polygons, in a deterministic order. Triangles of (near) zero area come back alone.
pub fn merge_coplanar(triangles: &[[DVec3; 3]], normal: DVec3) -> Vec<Merged> {
    let (axis_u, axis_v) = orthonormal_basis(normal);
    let mut ids: FxHashMap<[u64; 3], u32> = FxHashMap::default();
    let mut points: Vec<DVec3> = Vec::new();
    let mut plane: Vec<[f64; 2]> = Vec::new();
    let corner_ids: Vec<[u32; 3]> = triangles
        .iter()
        .map(|tri| {
            tri.map(|p| {
                *ids.entry(p.to_array().map(f64::to_bits)).or_insert_with(|| {
                    points.push(p);
                    plane.push([p.dot(axis_u), p.dot(axis_v)]);
                    (points.len() - 1) as u32
                })
            })
        })
        .collect();
    let mut polygons: Vec<Option<Polygon>> = Vec::with_capacity(triangles.len());
    let mut alone = Vec::new();
    for (t, &c) in corner_ids.iter().enumerate() {
        let mut c = c;
        if c[0] == c[1] || c[1] == c[2] || c[0] == c[2] {
            alone.push(t as u32);
            continue;
        }
        let area = cross(&plane, c[0], c[1], c[2]);
        let scale = length2(&plane, c[0], c[1]).max(length2(&plane, c[0], c[2]));
        if area.abs() <= STRAIGHT * scale {
            alone.push(t as u32);
            continue;
        }
        if area < 0.0 {
            c.swap(1, 2);
        }
        polygons.push(Some(Polygon { corners: c.to_vec(), triangles: vec![t as u32] }));
    }
    // Directed edge → the polygon that has it. A repeated edge (overlapping duplicates) keeps its
    // first polygon; the others are not merged across it.
    let mut edges: FxHashMap<(u32, u32), u32> = FxHashMap::default();
    for (k, polygon) in polygons.iter().enumerate() {
        for e in polygon_edges(&polygon.as_ref().expect("all present").corners) {
            edges.entry(e).or_insert(k as u32);
        }
    }
    let mut queue: std::collections::VecDeque<u32> = (0..polygons.len() as u32).collect();
    while let Some(p) = queue.pop_front() {
        let Some(current) = &polygons[p as usize] else { continue };
        let mut merged = None;
        for (a, b) in polygon_edges(&current.corners) {
            let Some(&q) = edges.get(&(b, a)) else { continue };
            if q == p {
                continue;
            }
            let Some(other) = &polygons[q as usize] else { continue };
            if let Some(union) = convex_union(&plane, &current.corners, &other.corners, a, b) {
                merged = Some((q, union));
                break;
            }
        }
        let Some((q, union)) = merged else { continue };
        let first = polygons[p as usize].take().expect("present");
        let second = polygons[q as usize].take().expect("present");
        for (owner, polygon) in [(p, &first), (q, &second)] {
            for e in polygon_edges(&polygon.corners) {
                if edges.get(&e) == Some(&owner) {
                    edges.remove(&e);
                }
            }
        }
        for e in polygon_edges(&union) {
            edges.entry(e).or_insert(p);
        }
        let mut members = first.triangles;
        members.extend(second.triangles);
        polygons[p as usize] = Some(Polygon { corners: union, triangles: members });
        queue.push_back(p);
    }
    let mut out: Vec<Merged> = polygons
        .into_iter()
        .flatten()
        .map(|mut polygon| {
            polygon.triangles.sort_unstable();
            Merged {
                corners: polygon.corners.iter().map(|&c| points[c as usize]).collect(),
                triangles: polygon.triangles,
            }
        })
        .collect();
    out.extend(alone.into_iter().map(|t| Merged { corners: triangles[t as usize].to_vec(), triangles: vec![t] }));
    out.sort_by_key(|m| m.triangles[0]);
    out
}

fn polygon_edges(corners: &[u32]) -> impl Iterator<Item = (u32, u32)> + '_ {
    (0..corners.len()).map(|k| (corners[k], corners[(k + 1) % corners.len()]))
}

/// (b − a) × (c − b) in the plane: positive where the path a → b → c turns left.
fn cross(plane: &[[f64; 2]], a: u32, b: u32, c: u32) -> f64 {
    let (a, b, c) = (plane[a as usize], plane[b as usize], plane[c as usize]);
    (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0])
}

fn length2(plane: &[[f64; 2]], a: u32, b: u32) -> f64 {
    let (a, b) = (plane[a as usize], plane[b as usize]);
    (b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)
}

fn dot(plane: &[[f64; 2]], a: u32, b: u32, c: u32) -> f64 {
    let (a, b, c) = (plane[a as usize], plane[b as usize], plane[c as usize]);
    (b[0] - a[0]) * (c[0] - b[0]) + (b[1] - a[1]) * (c[1] - b[1])
}

/// The union of convex polygons `p` (with edge a → b) and `q` (with edge b → a) if it is convex
/// and has at most [`MAX_CORNERS`] corners, with corners on a straight line dropped.
fn convex_union(plane: &[[f64; 2]], p: &[u32], q: &[u32], a: u32, b: u32) -> Option<Vec<u32>> {
    // p from b round to a, then q from a round to b without its last corner.
    fn from(poly: &[u32], start: u32) -> impl Iterator<Item = u32> + '_ {
        let k = poly.iter().position(|&c| c == start).expect("edge corner");
        (0..poly.len()).map(move |i| poly[(k + i) % poly.len()])
    }
    let mut union: Vec<u32> = from(p, b).collect();
    union.extend(from(q, a).skip(1).take(q.len() - 2));
    // Only the corners at a and b changed; a reflex one there refuses the merge.
    let n = union.len();
    let at_a = p.len() - 1;
    let mut drop = [false; 2];
    for (slot, k) in [at_a, 0].into_iter().enumerate() {
        let (prev, here, next) = (union[(k + n - 1) % n], union[k], union[(k + 1) % n]);
        let turn = cross(plane, prev, here, next);
        let scale = (length2(plane, prev, here) * length2(plane, here, next)).sqrt();
        if turn < -STRAIGHT * scale {
            return None;
        }
        if turn <= STRAIGHT * scale {
            // Straight on, or folded back on itself (a degenerate union: refused).
            if dot(plane, prev, here, next) <= 0.0 {
                return None;
            }
            drop[slot] = true;
        }
    }
    let union: Vec<u32> = union
        .into_iter()
        .enumerate()
        .filter(|&(k, _)| !((k == at_a && drop[0]) || (k == 0 && drop[1])))
        .map(|(_, c)| c)
        .collect();
    (union.len() <= MAX_CORNERS).then_some(union)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> DVec3 {
        DVec3::new(x, y, 0.0)
    }

    /// An nx × ny grid of unit squares, each split into two triangles along a diagonal.
    fn grid(nx: usize, ny: usize) -> Vec<[DVec3; 3]> {
        let mut out = Vec::new();
        for i in 0..nx {
            for j in 0..ny {
                let (x, y) = (i as f64, j as f64);
                let (a, b, c, d) = (v(x, y), v(x + 1.0, y), v(x + 1.0, y + 1.0), v(x, y + 1.0));
                out.push([a, b, c]);
                out.push([a, c, d]);
            }
        }
        out
    }

    fn area(corners: &[DVec3]) -> f64 {
        crate::formfactor::analytic::polygon_area(corners)
    }

    fn is_convex(corners: &[DVec3]) -> bool {
        let n = corners.len();
        (0..n).all(|k| {
            let (a, b, c) = (corners[k], corners[(k + 1) % n], corners[(k + 2) % n]);
            (b - a).cross(c - b).z > 0.0
        })
    }

    #[test]
    fn a_grid_becomes_one_rectangle() {
        let tris = grid(10, 23);
        let merged = merge_coplanar(&tris, DVec3::Z);
        assert_eq!(merged.len(), 1, "{merged:?}");
        let m = &merged[0];
        assert_eq!(m.corners.len(), 4);
        assert_eq!(m.triangles, (0..tris.len() as u32).collect::<Vec<_>>());
        assert!((area(&m.corners) - 230.0).abs() < 1e-9);
        assert!(is_convex(&m.corners));
    }

    #[test]
    fn an_l_shape_stays_convex_pieces_of_its_whole_area_and_either_winding_is_taken() {
        // A 3 × 3 grid without its top-right 2 × 2: an L of 5 squares, the triangles reversed.
        let tris: Vec<[DVec3; 3]> = grid(3, 3)
            .into_iter()
            .filter(|t| {
                let c = (t[0] + t[1] + t[2]) / 3.0;
                !(c.x > 1.0 && c.y > 1.0)
            })
            .map(|[a, b, c]| [a, c, b])
            .collect();
        let merged = merge_coplanar(&tris, DVec3::Z);
        assert!(merged.len() >= 2 && merged.len() <= 3, "{merged:?}");
        let mut seen: Vec<u32> = merged.iter().flat_map(|m| m.triangles.clone()).collect();
        seen.sort_unstable();
        assert_eq!(seen, (0..tris.len() as u32).collect::<Vec<_>>(), "each triangle in one polygon");
        let total: f64 = merged.iter().map(|m| area(&m.corners)).sum();
        assert!((total - 5.0).abs() < 1e-12, "{total}");
        for m in &merged {
            assert!(is_convex(&m.corners), "{m:?}");
            // Each polygon is exactly the union of its triangles.
            let parts: f64 = m.triangles.iter().map(|&t| area(&tris[t as usize]).abs()).sum();
            assert!((area(&m.corners) - parts).abs() < 1e-12);
        }
    }

    #[test]
    fn triangles_meeting_at_a_corner_or_in_part_of_an_edge_are_not_merged() {
        // Two squares touching at (1, 1); a unit square beside a half-height one (a T-junction).
        let corner = [[v(0.0, 0.0), v(1.0, 0.0), v(1.0, 1.0)], [v(1.0, 1.0), v(2.0, 1.0), v(2.0, 2.0)]];
        assert_eq!(merge_coplanar(&corner, DVec3::Z).len(), 2);
        let t = [
            [v(0.0, 0.0), v(1.0, 0.0), v(1.0, 1.0)],
            [v(0.0, 0.0), v(1.0, 1.0), v(0.0, 1.0)],
            [v(1.0, 0.0), v(2.0, 0.0), v(2.0, 0.5)],
            [v(1.0, 0.0), v(2.0, 0.5), v(1.0, 0.5)],
        ];
        let merged = merge_coplanar(&t, DVec3::Z);
        assert_eq!(merged.len(), 2, "{merged:?}");
        assert!(merged.iter().all(|m| m.corners.len() == 4));
    }

    #[test]
    fn a_fan_stops_at_the_corner_limit_and_degenerate_triangles_stay_alone() {
        let rim: Vec<DVec3> =
            (0..100).map(|k| (k as f64) * std::f64::consts::TAU / 100.0).map(|a| v(a.cos(), a.sin())).collect();
        let mut tris: Vec<[DVec3; 3]> = (0..100).map(|k| [v(0.0, 0.0), rim[k], rim[(k + 1) % 100]]).collect();
        tris.push([v(5.0, 5.0), v(6.0, 5.0), v(7.0, 5.0)]);
        let merged = merge_coplanar(&tris, DVec3::Z);
        assert!(merged.iter().all(|m| m.corners.len() <= MAX_CORNERS));
        assert!(merged.len() >= 4 && merged.len() < 20, "{}", merged.len());
        let total: f64 = merged[..merged.len() - 1].iter().map(|m| area(&m.corners)).sum();
        let fan: f64 = tris[..100].iter().map(|t| area(t)).sum();
        assert!((total - fan).abs() < 1e-12 * fan);
        assert_eq!(merged.last().unwrap().triangles, vec![100]);
    }
}
