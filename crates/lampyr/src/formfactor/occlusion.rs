//! Which triangles can hide part of one polygon from another (shaft culling, Haines & Wallace
//! 1991), and which lie in the beam from a point to a polygon; the triangles of a plane are
//! merged into convex polygons first, so that each of those is tested and clipped once.
//!
//! A triangle may shade a pair of polygons only if its plane passes between their corners and it
//! meets their shaft, the convex hull of both (tested against the hull's faces).
//!
//! A triangle whose plane has the whole scene on one side (a face of a convex enclosure, a
//! lone plate) can never block a segment between two scene points; such triangles are left out
//! of the occluder set once, so convex enclosures need no visibility work at all.

use rustc_hash::FxHashMap;

use crate::bvh::Bvh;
use crate::geometry::{Aabb, DVec3};
use crate::Scene;

/// The planes of the faces of the convex hull of two convex polygons other than their own planes,
/// as (a point, outward unit normal): each goes through an edge of one polygon and a corner of the
/// other, with every corner of both at most `eps` outside it. Two convex polygons' hull has no other
/// faces (a face through an edge of each is found from the edge and either end of the other).
fn shaft_planes(p: &[DVec3], q: &[DVec3], eps: f64) -> Vec<(DVec3, DVec3)> {
    let mut planes = Vec::new();
    for (a_poly, b_poly) in [(p, q), (q, p)] {
        for k in 0..a_poly.len() {
            let (a, b) = (a_poly[k], a_poly[(k + 1) % a_poly.len()]);
            for &v in b_poly {
                let normal = (b - a).cross(v - a);
                let length = normal.length();
                if length <= 1e-12 * (b - a).length() * (v - a).length() || length == 0.0 {
                    continue;
                }
                let m = normal / length;
                let (mut above, mut below) = (false, false);
                for w in p.iter().chain(q) {
                    let d = m.dot(*w - a);
                    above |= d > eps;
                    below |= d < -eps;
                }
                match (above, below) {
                    (false, _) => planes.push((a, m)),
                    (true, false) => planes.push((a, -m)),
                    (true, true) => {}
                }
            }
        }
    }
    planes
}

/// The scene's triangles that may block, each plane's merged into convex polygons
/// ([`super::coplanar`]: a wall of grid patches blocks as one rectangle), with a BVH over the
/// polygons' boxes.
pub struct Occluders {
    /// Over one degenerate triangle per polygon, the diagonal of its box (only its node boxes are
    /// used: polygon `k` is the BVH's triangle `k`).
    bvh: Option<Bvh>,
    /// Polygon `k`'s corners are `corners[starts[k]..starts[k + 1]]`.
    starts: Vec<u32>,
    corners: Vec<DVec3>,
    normals: Vec<DVec3>,
    boxes: Vec<Aabb>,
    /// The polygon holding each scene triangle, `u32::MAX` where it cannot block.
    of_triangle: Vec<u32>,
}

fn tolerance(points: impl IntoIterator<Item = DVec3>) -> f64 {
    crate::geometry::length_tolerance(&Aabb::from_points(points), 1e-9)
}

impl Occluders {
    /// Collects the triangles of `scene` that can block a segment between two scene points.
    pub fn new(scene: &Scene) -> Occluders {
        Occluders::with_viewpoints(scene, None)
    }

    /// Collects the triangles of `scene` that can block a segment from a point in `viewpoints`
    /// (a box that may lie outside the scene, holding receiver points) to a scene point: a plane
    /// is left out only if the scene and the whole box lie on one side of it.
    pub fn with_viewpoints(scene: &Scene, viewpoints: Option<Aabb>) -> Occluders {
        let bounds = scene.bvh.bounds();
        let bounds = viewpoints.map_or(bounds, |v| bounds.union(v));
        let eps = tolerance([bounds.min, bounds.max]);
        // Patches of one wall share a plane: decide each distinct plane once, and gather the
        // triangles of each plane that can block, in the order planes are first met.
        let key_step = eps.max(f64::MIN_POSITIVE);
        let mut planes: FxHashMap<[i64; 4], Option<usize>> = FxHashMap::default();
        let mut groups: Vec<Vec<u32>> = Vec::new();
        for (t, tri) in scene.triangles.iter().enumerate() {
            let n = scene.normals[t];
            if n == DVec3::ZERO {
                continue;
            }
            let d = n.dot(tri[0]);
            let key = [
                (n.x * 1e9).round() as i64,
                (n.y * 1e9).round() as i64,
                (n.z * 1e9).round() as i64,
                (d / key_step).round() as i64,
            ];
            let group = *planes.entry(key).or_insert_with(|| {
                // The support function of the scene and of the viewpoints' box corners.
                let support = |dir: DVec3| {
                    let boxed = viewpoints.map_or(f64::NEG_INFINITY, |v| {
                        let c = v.center();
                        let h = 0.5 * v.extent();
                        dir.dot(c) + dir.abs().dot(h)
                    });
                    scene.bvh.max_dot(dir).max(boxed)
                };
                let all_behind = support(n) <= d + eps;
                let all_in_front = -support(-n) >= d - eps;
                (!(all_behind || all_in_front)).then(|| {
                    groups.push(Vec::new());
                    groups.len() - 1
                })
            });
            if let Some(g) = group {
                groups[g].push(t as u32);
            }
        }
        let mut occluders = Occluders {
            bvh: None,
            starts: vec![0],
            corners: Vec::new(),
            normals: Vec::new(),
            boxes: Vec::new(),
            of_triangle: vec![u32::MAX; scene.triangles.len()],
        };
        for group in &groups {
            let normal = scene.normals[group[0] as usize];
            let tris: Vec<[DVec3; 3]> = group.iter().map(|&t| scene.triangles[t as usize]).collect();
            for merged in super::coplanar::merge_coplanar(&tris, normal) {
                let k = occluders.normals.len() as u32;
                for &t in &merged.triangles {
                    occluders.of_triangle[group[t as usize] as usize] = k;
                }
                occluders.boxes.push(Aabb::from_points(merged.corners.iter().copied()));
                occluders.corners.extend(merged.corners);
                occluders.starts.push(occluders.corners.len() as u32);
                occluders.normals.push(normal);
            }
        }
        let diagonals: Vec<[DVec3; 3]> = occluders.boxes.iter().map(|b| [b.min, b.max, b.max]).collect();
        occluders.bvh = (!diagonals.is_empty()).then(|| Bvh::build(&diagonals));
        occluders
    }

    /// Number of occluding polygons.
    pub fn len(&self) -> usize {
        self.normals.len()
    }
    pub fn is_empty(&self) -> bool {
        self.normals.is_empty()
    }

    /// Whether some triangle may hide part of polygon `q` from polygon `p` (conservative:
    /// `false` is certain). `p` faces along `np`, `q` along `nq`; each lies in front of the other.
    pub fn may_block(&self, p: &[DVec3], np: DVec3, q: &[DVec3], nq: DVec3) -> bool {
        let mut any = false;
        self.visit_shaft(p, np, q, nq, |_| {
            any = true;
            false
        });
        any
    }

    /// The occluders that may hide part of polygon `q` from polygon `p` (as [`Self::may_block`]
    /// decides: every other one hides nothing of it), as indices for [`Self::blocker`], into `out`.
    pub fn in_shaft(&self, p: &[DVec3], np: DVec3, q: &[DVec3], nq: DVec3, out: &mut Vec<u32>) {
        out.clear();
        self.visit_shaft(p, np, q, nq, |k| {
            out.push(k);
            true
        });
    }

    /// Occluder `k`'s corners (a convex polygon, m).
    pub fn blocker(&self, k: u32) -> &[DVec3] {
        &self.corners[self.starts[k as usize] as usize..self.starts[k as usize + 1] as usize]
    }

    /// Occluder `k`'s unit normal.
    pub fn normal(&self, k: u32) -> DVec3 {
        self.normals[k as usize]
    }

    /// Occluder `k`'s bounding box, m.
    pub fn bounds(&self, k: u32) -> &Aabb {
        &self.boxes[k as usize]
    }

    /// The occluder holding scene triangle `t`, if it can block (a target never shades itself).
    pub fn of_triangle(&self, t: u32) -> Option<u32> {
        self.of_triangle.get(t as usize).copied().filter(|&k| k != u32::MAX)
    }

    /// Calls `found(k)` for each occluder `k` that may hide part of `q` from `p`, until it returns
    /// false: one whose box meets the pair's, not behind either polygon's plane, whose plane
    /// passes between their corners, and that meets their shaft.
    fn visit_shaft(&self, p: &[DVec3], np: DVec3, q: &[DVec3], nq: DVec3, mut found: impl FnMut(u32) -> bool) {
        let Some(bvh) = &self.bvh else { return };
        let bounds = Aabb::from_points(p.iter().chain(q).copied());
        let eps = tolerance(p.iter().chain(q).copied());
        let going = std::cell::Cell::new(true);
        let mut hull: Option<Vec<(DVec3, DVec3)>> = None;
        bvh.visit_overlapping(
            |b| going.get() && b.overlaps(&bounds),
            |k| {
                if !going.get() || !self.boxes[k as usize].overlaps(&bounds) {
                    return;
                }
                let polygon = self.blocker(k);
                let behind = |origin: DVec3, n: DVec3| polygon.iter().all(|v| n.dot(*v - origin) <= eps);
                if behind(p[0], np) || behind(q[0], nq) {
                    return;
                }
                let nk = self.normals[k as usize];
                let side = |v: &DVec3| nk.dot(*v - polygon[0]);
                let mut pos = false;
                let mut neg = false;
                for v in p.iter().chain(q) {
                    let s = side(v);
                    pos |= s > eps;
                    neg |= s < -eps;
                }
                if !(pos && neg) {
                    return;
                }
                // The polygon's plane passes between the pair's corners; it can block only if
                // it meets the shaft, the convex hull of both.
                let planes = hull.get_or_insert_with(|| shaft_planes(p, q, eps));
                if planes.iter().any(|&(o, m)| polygon.iter().all(|v| m.dot(*v - o) > eps)) {
                    return;
                }
                going.set(found(k));
            },
        );
    }

    /// Calls `visit(k, corners)` for each occluder `k` whose box meets the box of the beam from
    /// `x` to polygon `target`.
    pub fn for_each_in_beam(&self, x: DVec3, target: &[DVec3], mut visit: impl FnMut(u32, &[DVec3])) {
        let Some(bvh) = &self.bvh else { return };
        let beam = Aabb::from_points(target.iter().copied().chain([x]));
        bvh.visit_overlapping(
            |b| b.overlaps(&beam),
            |k| {
                if self.boxes[k as usize].overlaps(&beam) {
                    visit(k, self.blocker(k))
                }
            },
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formfactor::test_scenes::{mesh_of, scene};

    fn v(x: f64, y: f64, z: f64) -> DVec3 {
        DVec3::new(x, y, z)
    }

    /// A floor square [0, 1]² facing up, a ceiling square [2, 3] × [0, 1] one metre above facing
    /// down, and a small horizontal plate at half height from x = x0 to x0 + 0.6 (in the pair's
    /// bounding box wherever x0 is in [0, 2.4], in their shaft only where it is in (0.4, 2)).
    fn pair_with_plate(x0: f64) -> (Occluders, Vec<DVec3>, Vec<DVec3>) {
        let floor = vec![v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(1.0, 1.0, 0.0), v(0.0, 1.0, 0.0)];
        let ceiling = vec![v(2.0, 0.0, 1.0), v(2.0, 1.0, 1.0), v(3.0, 1.0, 1.0), v(3.0, 0.0, 1.0)];
        let plate = vec![v(x0, 0.2, 0.5), v(x0 + 0.6, 0.2, 0.5), v(x0 + 0.6, 0.8, 0.5)];
        let mesh = mesh_of(&[floor.clone(), ceiling.clone(), plate]);
        (Occluders::new(&scene(&[&mesh])), floor, ceiling)
    }

    #[test]
    fn a_plate_in_the_shaft_may_block() {
        // At half height the shaft spans x from 1 to 2.
        for x0 in [0.5, 1.2, 1.9] {
            let (occluders, floor, ceiling) = pair_with_plate(x0);
            assert_eq!(occluders.len(), 1, "the plate alone can block");
            assert!(occluders.may_block(&floor, DVec3::Z, &ceiling, -DVec3::Z), "plate from x = {x0}");
        }
    }

    #[test]
    fn a_plate_beside_the_shaft_cannot_block() {
        // In the pair's bounding box and between the polygons' planes, but outside their hull.
        for x0 in [0.0, 0.35, 2.05, 2.4] {
            let (occluders, floor, ceiling) = pair_with_plate(x0);
            assert_eq!(occluders.len(), 1, "the plate alone can block");
            assert!(!occluders.may_block(&floor, DVec3::Z, &ceiling, -DVec3::Z), "plate from x = {x0}");
        }
    }

    #[test]
    fn shaft_planes_hold_both_polygons_and_cut_off_the_outside() {
        let floor = [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(1.0, 1.0, 0.0), v(0.0, 1.0, 0.0)];
        let ceiling = [v(2.0, 0.0, 1.0), v(2.0, 1.0, 1.0), v(3.0, 1.0, 1.0), v(3.0, 0.0, 1.0)];
        let planes = shaft_planes(&floor, &ceiling, 1e-12);
        // The slanted prism's four sides: 2z ≤ x ≤ 1 + 2z and 0 ≤ y ≤ 1.
        assert!(planes.len() >= 4);
        for &(o, m) in &planes {
            for w in floor.iter().chain(&ceiling) {
                assert!(m.dot(*w - o) <= 1e-12, "corner {w} outside the plane through {o} along {m}");
            }
        }
        let outside = |p: DVec3| planes.iter().any(|&(o, m)| m.dot(p - o) > 1e-9);
        assert!(!outside(v(1.5, 0.5, 0.5)));
        assert!(outside(v(0.5, 0.5, 0.5)));
        assert!(outside(v(1.5, 1.2, 0.5)));
        assert!(outside(v(2.5, 0.5, 0.5)));
    }
}
