//! Tests of the whole hierarchy: agreement with brute force, invariants, watertightness,
//! parallel against serial build, box and support queries, self-intersection at any scale.

use super::ray_triangle::{intersect, ShearedRay, TriangleHit};
use super::*;
use crate::geometry::{orthonormal_basis, triangle_cross, DMat4};
use crate::primitives::{box_mesh, cylinder, geodesic_sphere, rectangle, tube, Facing};
use crate::Mesh;

/// SplitMix64 (Steele, Lea & Flood 2014): a small seeded generator for reproducible tests.
pub(crate) struct Rng(u64);

impl Rng {
    pub(crate) fn new(seed: u64) -> Rng {
        Rng(seed)
    }
    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub(crate) fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub(crate) fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    pub(crate) fn in_box(&mut self, b: &Aabb) -> DVec3 {
        DVec3::new(self.range(b.min.x, b.max.x), self.range(b.min.y, b.max.y), self.range(b.min.z, b.max.z))
    }
    /// Uniform on the unit sphere.
    pub(crate) fn direction(&mut self) -> DVec3 {
        let z = self.range(-1.0, 1.0);
        let phi = self.range(0.0, std::f64::consts::TAU);
        let r = (1.0 - z * z).sqrt();
        DVec3::new(r * phi.cos(), r * phi.sin(), z)
    }
    /// A direction in the hemisphere about unit `n`, half of them grazing (cos θ down to 1e-7).
    fn hemisphere(&mut self, n: DVec3) -> DVec3 {
        let cos = if self.unit() < 0.5 { self.range(0.0, 1.0).max(1e-3) } else { 10f64.powf(self.range(-7.0, -2.0)) };
        let sin = (1.0 - cos * cos).sqrt();
        let phi = self.range(0.0, std::f64::consts::TAU);
        let (t, b) = orthonormal_basis(n);
        n * cos + (t * phi.cos() + b * phi.sin()) * sin
    }
    /// Barycentric weights (w0, w1, w2), each at least `margin`.
    fn barycentric(&mut self, margin: f64) -> [f64; 3] {
        let (mut u, mut v) = (self.unit(), self.unit());
        if u + v > 1.0 {
            (u, v) = (1.0 - u, 1.0 - v);
        }
        let scale = 1.0 - 3.0 * margin;
        [margin + scale * (1.0 - u - v), margin + scale * u, margin + scale * v]
    }
}

fn point_on(tri: &[DVec3; 3], w: [f64; 3]) -> DVec3 {
    tri[0] * w[0] + tri[1] * w[1] + tri[2] * w[2]
}

fn unit_normal(tri: &[DVec3; 3]) -> DVec3 {
    triangle_cross(tri[0], tri[1], tri[2]).normalize()
}

fn random_soup(rng: &mut Rng, count: usize) -> Vec<[DVec3; 3]> {
    let space = Aabb { min: DVec3::splat(-1.0), max: DVec3::splat(1.0) };
    (0..count)
        .map(|_| {
            let c = rng.in_box(&space);
            let size = rng.range(0.01, 0.3);
            [c + rng.direction() * size, c + rng.direction() * size, c + rng.direction() * size]
        })
        .collect()
}

fn brute_closest(tris: &[[DVec3; 3]], ray: &Ray, t_max: f64) -> Option<(u32, TriangleHit)> {
    let sheared = ShearedRay::new(ray);
    let mut best = None;
    let mut limit = t_max;
    for (i, tri) in tris.iter().enumerate() {
        if let Some(h) = intersect(&sheared, tri, limit) {
            limit = h.t;
            best = Some((i as u32, h));
        }
    }
    best
}

fn brute_any(tris: &[[DVec3; 3]], ray: &Ray, t_max: f64) -> bool {
    let sheared = ShearedRay::new(ray);
    tris.iter().any(|tri| intersect(&sheared, tri, t_max).is_some_and(|h| h.t < t_max))
}

/// Checks closest_hit and any_hit against brute force on `rays`; returns how many hit.
fn agree_with_brute_force(tris: &[[DVec3; 3]], rays: &[(Ray, f64)]) -> usize {
    let bvh = Bvh::build(tris);
    bvh.validate().unwrap();
    let mut hits = 0;
    for (k, (ray, t_max)) in rays.iter().enumerate() {
        let got = bvh.closest_hit(ray, *t_max);
        let want = brute_closest(tris, ray, *t_max);
        match (got, want) {
            (None, None) => {}
            (Some(g), Some((i, w))) => {
                hits += 1;
                // Equal t: the same triangle, or a tie between two at exactly that distance.
                assert_eq!(g.t, w.t, "ray {k}: {ray:?}");
                if g.triangle == i {
                    assert_eq!((g.u, g.v, g.front), (w.u, w.v, w.front), "ray {k}");
                } else {
                    let other = intersect(&ShearedRay::new(ray), &tris[g.triangle as usize], *t_max).unwrap();
                    assert_eq!(other.t, w.t, "ray {k}");
                }
            }
            (g, w) => panic!("ray {k} {ray:?}: bvh {g:?}, brute force {w:?}"),
        }
        assert_eq!(bvh.any_hit(ray, *t_max), brute_any(tris, ray, *t_max), "ray {k}: {ray:?}");
    }
    hits
}

fn random_rays(rng: &mut Rng, bounds: &Aabb, count: usize) -> Vec<(Ray, f64)> {
    let margin = bounds.extent() * 0.2 + DVec3::splat(0.5);
    let grown = Aabb { min: bounds.min - margin, max: bounds.max + margin };
    (0..count)
        .map(|k| {
            let ray = Ray { origin: rng.in_box(&grown), dir: rng.direction() * rng.range(0.1, 10.0) };
            let t_max = if k % 3 == 0 { rng.range(0.0, 2.0) } else { f64::INFINITY };
            (ray, t_max)
        })
        .collect()
}

#[test]
fn agrees_with_brute_force_on_random_soup() {
    let mut rng = Rng::new(1);
    for count in [1, 2, 7, 100, 3000] {
        let tris = random_soup(&mut rng, count);
        let rays = random_rays(&mut rng, &Aabb::from_points(tris.iter().flatten().copied()), 2000);
        let hits = agree_with_brute_force(&tris, &rays);
        if count >= 3000 {
            assert!(hits > 200, "{count} triangles: only {hits} hits");
        }
    }
}

#[test]
fn agrees_with_brute_force_on_structured_meshes() {
    let mut rng = Rng::new(2);
    let meshes = [
        geodesic_sphere(1.0, 12).unwrap(),
        box_mesh(DVec3::new(3.0, 2.0, 1.0), [6, 4, 2], Facing::Inward).unwrap(),
        cylinder(0.2, 2.0, 32, 8, true).unwrap(),
        rectangle(2.0, 2.0, 16, 16).unwrap(),
    ];
    for mesh in &meshes {
        let tris = mesh.triangle_corners();
        let bounds = mesh.bounds();
        let mut rays = random_rays(&mut rng, &bounds, 2000);
        // Axis-parallel rays and rays in axis planes: zero direction components.
        for k in 0..600 {
            let mut dir = DVec3::ZERO;
            dir[k % 3] = if k % 2 == 0 { 1.0 } else { -1.0 };
            if k % 5 == 0 {
                dir[(k + 1) % 3] = rng.range(-1.0, 1.0);
            }
            let mut origin = rng.in_box(&bounds);
            origin[k % 3] = if dir[k % 3] > 0.0 { bounds.min[k % 3] - 1.0 } else { bounds.max[k % 3] + 1.0 };
            rays.push((Ray { origin, dir }, f64::INFINITY));
        }
        assert!(agree_with_brute_force(&tris, &rays) > 300, "{}", mesh.name);
    }
}

#[test]
fn validates_degenerate_and_small_inputs() {
    let empty = Bvh::build(&[]);
    empty.validate().unwrap();
    assert!(empty.is_empty() && empty.bounds().is_empty());
    let ray = Ray { origin: DVec3::ZERO, dir: DVec3::X };
    assert_eq!(empty.closest_hit(&ray, f64::INFINITY), None);
    assert!(!empty.any_hit(&ray, f64::INFINITY));
    assert_eq!(empty.max_dot(DVec3::X), f64::NEG_INFINITY);

    // Many copies of one triangle: no SAH split exists, the builder halves by count.
    let tri = [DVec3::new(1.0, -1.0, -1.0), DVec3::new(1.0, 1.0, -1.0), DVec3::new(1.0, 0.0, 1.0)];
    let copies = Bvh::build(&vec![tri; 1000]);
    copies.validate().unwrap();
    assert!(copies.closest_hit(&ray, f64::INFINITY).is_some_and(|h| h.t == 1.0));

    // Zero-area triangles are held but never hit.
    let flat = [DVec3::ZERO, DVec3::X, DVec3::X * 2.0];
    let bvh = Bvh::build(&[flat, tri]);
    bvh.validate().unwrap();
    assert_eq!(bvh.closest_hit(&ray, f64::INFINITY).map(|h| h.triangle), Some(1));
}

#[test]
fn validate_reports_broken_hierarchies() {
    let mut rng = Rng::new(3);
    let good = Bvh::build(&random_soup(&mut rng, 200));
    good.validate().unwrap();
    let mut shrunk = good.clone();
    shrunk.nodes[1].bounds[3][0] = shrunk.nodes[1].bounds[0][0];
    assert!(shrunk.validate().is_err());
    let mut emptied = good.clone();
    emptied.nodes[1] = Node::EMPTY;
    assert!(emptied.validate().is_err());
    let mut duplicated = good.clone();
    duplicated.indices[1] = duplicated.indices[0];
    assert!(duplicated.validate().unwrap_err().contains("twice"));
    let mut moved = good.clone();
    moved.triangles[0][0].x += 10.0;
    assert!(moved.validate().unwrap_err().contains("outside"));
}

#[test]
fn parallel_build_equals_serial_build() {
    // Large enough for parallel binning at the top levels.
    let mesh = geodesic_sphere(2.0, 48).unwrap();
    let tris = mesh.triangle_corners();
    assert!(tris.len() > 40_000);
    let parallel = Bvh::build_with(&tris, BuildOptions { parallel: true, ..Default::default() });
    let serial = Bvh::build_with(&tris, BuildOptions { parallel: false, ..Default::default() });
    parallel.validate().unwrap();
    // Shallow enough for the batch queries' interleaved traversal (its stacks live inline).
    assert!(parallel.stack_size <= super::traverse::INLINE_STACK_SIZE, "stack of {}", parallel.stack_size);
    assert_eq!(parallel.nodes, serial.nodes);
    assert_eq!(parallel.indices, serial.indices);
    let mut rng = Rng::new(4);
    let rays: Vec<Ray> = random_rays(&mut rng, &mesh.bounds(), 4000).into_iter().map(|(r, _)| r).collect();
    let mut batch = vec![None; rays.len()];
    parallel.closest_hit_batch(&rays, f64::INFINITY, &mut batch);
    let mut any = vec![false; rays.len()];
    parallel.any_hit_batch(&rays, f64::INFINITY, &mut any);
    for (k, ray) in rays.iter().enumerate() {
        assert_eq!(batch[k], serial.closest_hit(ray, f64::INFINITY));
        assert_eq!(any[k], batch[k].is_some());
    }
}

/// Rays from `origins` aimed exactly at every vertex and at points along every edge of `mesh`;
/// returns, per ray, how many triangles the intersector accepts (over all t > 0).
fn crossings_through_edges_and_vertices(mesh: &Mesh, origins: &[DVec3], rng: &mut Rng) -> Vec<(usize, bool)> {
    let tris = mesh.triangle_corners();
    let mut targets: Vec<DVec3> = mesh.vertices.clone();
    for t in &mesh.triangles {
        for k in 0..3 {
            let (a, b) = (mesh.vertices[t[k] as usize], mesh.vertices[t[(k + 1) % 3] as usize]);
            targets.push(a + (b - a) * 0.5);
            targets.push(a + (b - a) * rng.unit());
        }
    }
    let bvh = Bvh::build(&tris);
    let mut out = Vec::new();
    for &origin in origins {
        for &target in &targets {
            let ray = Ray { origin, dir: target - origin };
            let sheared = ShearedRay::new(&ray);
            let count = tris.iter().filter(|tri| intersect(&sheared, tri, f64::INFINITY).is_some()).count();
            let closest = bvh.closest_hit(&ray, f64::INFINITY);
            // The closest hit is at the target, on a triangle touching it.
            let at_target = closest.is_some_and(|h| (h.t - 1.0).abs() < 1e-9);
            out.push((count, at_target));
        }
    }
    out
}

#[test]
fn rays_through_shared_edges_and_vertices_never_fall_through() {
    let mut rng = Rng::new(5);
    let meshes = [
        geodesic_sphere(1.0, 5).unwrap(),
        box_mesh(DVec3::new(2.0, 2.0, 2.0), [3, 4, 5], Facing::Outward).unwrap(),
        cylinder(0.5, 1.0, 12, 3, true).unwrap(),
    ];
    for mesh in &meshes {
        // The centre (symmetric: rays along the diagonals of coplanar quads) and off-centre points.
        let inside = [DVec3::ZERO, DVec3::new(0.1, -0.2, 0.05), DVec3::new(-0.3, 0.1, 0.2)];
        for (k, (count, at_target)) in
            crossings_through_edges_and_vertices(mesh, &inside, &mut rng).into_iter().enumerate()
        {
            assert_eq!(count, 1, "{}: ray {k} from inside crosses the surface {count} times", mesh.name);
            assert!(at_target, "{}: ray {k}", mesh.name);
        }
        // From outside a convex solid, a line crosses its surface an even number of times.
        let outside = [DVec3::new(3.0, 0.0, 0.0), DVec3::new(2.0, 3.0, -4.0), DVec3::new(0.0, 0.0, 3.0)];
        for (k, (count, _)) in crossings_through_edges_and_vertices(mesh, &outside, &mut rng).into_iter().enumerate() {
            assert!(count % 2 == 0, "{}: ray {k} from outside crosses {count} times", mesh.name);
        }
    }
}

/// Visits `bvh` with the box `query` and checks that every triangle of `tris` whose box meets it
/// is visited, each at most once; returns how many were visited.
fn visits_every_overlap(bvh: &Bvh, tris: &[[DVec3; 3]], query: &Aabb) -> usize {
    let mut visited = vec![0u32; tris.len()];
    bvh.visit_overlapping(|b| b.overlaps(query), |t| visited[t as usize] += 1);
    assert!(visited.iter().all(|&v| v <= 1));
    for (t, tri) in tris.iter().enumerate() {
        if Aabb::from_points(tri.iter().copied()).overlaps(query) {
            assert_eq!(visited[t], 1, "triangle {t} overlaps {query:?} but was not visited");
        }
    }
    visited.iter().filter(|&&v| v == 1).count()
}

#[test]
fn visit_overlapping_finds_every_overlapping_triangle_once() {
    let mut rng = Rng::new(6);
    let tris = random_soup(&mut rng, 2000);
    let bvh = Bvh::build(&tris);
    let space = Aabb { min: DVec3::splat(-1.2), max: DVec3::splat(1.2) };
    for _ in 0..200 {
        let c = rng.in_box(&space);
        let h = DVec3::splat(rng.range(0.01, 0.5));
        visits_every_overlap(&bvh, &tris, &Aabb { min: c - h, max: c + h });
    }
    let mut all = vec![0u32; tris.len()];
    bvh.visit_overlapping(|_| true, |t| all[t as usize] += 1);
    assert!(all.iter().all(|&v| v == 1));
    let mut none = 0;
    bvh.visit_overlapping(|_| false, |_| none += 1);
    assert_eq!(none, 0);
    // A small box far from most triangles prunes most of the tree.
    let query = Aabb { min: DVec3::splat(0.9), max: DVec3::splat(1.0) };
    let mut count = 0;
    bvh.visit_overlapping(|b| b.overlaps(&query), |_| count += 1);
    assert!(count < tris.len() / 10, "{count}");
}

#[test]
fn max_dot_is_the_support_function() {
    let mut rng = Rng::new(7);
    for tris in [random_soup(&mut rng, 5000), geodesic_sphere(3.0, 20).unwrap().triangle_corners()] {
        let bvh = Bvh::build(&tris);
        let mut dirs: Vec<DVec3> = (0..300).map(|_| rng.direction() * rng.range(0.1, 5.0)).collect();
        dirs.extend([DVec3::X, -DVec3::Y, DVec3::Z, DVec3::ZERO]);
        for dir in dirs {
            let want = tris.iter().flatten().map(|v| dir.dot(*v)).fold(f64::NEG_INFINITY, f64::max);
            assert_eq!(bvh.max_dot(dir), want, "{dir}");
        }
    }
}

/// A hall 20 m × 12 m × 4 m (inward, 1 m cells) spanning x from 5 m to 25 m, and a capped lamp
/// tube of 9 mm diameter and 1.2 m length along x, 20 m from the origin.
fn hall_and_tube() -> (Mesh, usize) {
    let mut hall = box_mesh(DVec3::new(20.0, 12.0, 4.0), [20, 12, 4], Facing::Inward).unwrap();
    hall.transform(DMat4::from_translation(DVec3::new(15.0, 0.0, 2.0)));
    let mut lamp = cylinder(0.0045, 1.2, 24, 4, true).unwrap();
    lamp.transform(
        DMat4::from_translation(DVec3::new(19.4, 1.0, 3.2)) * DMat4::from_rotation_y(std::f64::consts::FRAC_PI_2),
    );
    let hall_triangles = hall.len();
    hall.append(&lamp);
    (hall, hall_triangles)
}

#[test]
fn rays_leaving_a_surface_never_hit_it_at_any_scale() {
    let (scene, hall_triangles) = hall_and_tube();
    let lamp_centre = DVec3::new(20.0, 1.0, 3.2);
    assert!((lamp_centre.length() - 20.3).abs() < 0.1);
    let tris = scene.triangle_corners();
    let bvh = Bvh::build(&tris);
    bvh.validate().unwrap();
    let mut rng = Rng::new(8);
    let mut grazing = 0;
    for (t, tri) in tris.iter().enumerate() {
        let n = unit_normal(tri);
        // Both sides of the lamp (inside the closed tube, out into the hall); the inside of the hall.
        let sides: &[f64] = if t < hall_triangles { &[1.0] } else { &[1.0, -1.0] };
        for &side in sides {
            for _ in 0..40 {
                let p = point_on(tri, rng.barycentric(1e-3));
                let dir = rng.hemisphere(n * side);
                grazing += usize::from(dir.dot(n).abs() < 1e-4);
                let ray = Ray { origin: offset_ray_origin(p, n * side), dir };
                let hit = bvh.closest_hit(&ray, f64::INFINITY);
                // Every ray stays inside a closed surface, so it must hit something else.
                let hit = hit.unwrap_or_else(|| panic!("triangle {t}: {ray:?} escaped"));
                assert_ne!(hit.triangle as usize, t, "triangle {t} hit itself: {ray:?} at t = {}", hit.t);
            }
        }
    }
    assert!(grazing > 1000, "{grazing}");
}

#[test]
fn grazing_rays_aimed_at_a_real_neighbour_hit_it() {
    let (scene, _) = hall_and_tube();
    let mut lamp = tube(0.0045, 0.5, 256, 1, Facing::Inward).unwrap();
    lamp.transform(DMat4::from_translation(DVec3::new(-20.0, 0.3, 2.0)));
    let mut rng = Rng::new(9);
    for mesh in [&scene, &lamp] {
        let tris = mesh.triangle_corners();
        let bvh = Bvh::build(&tris);
        let normals: Vec<DVec3> = tris.iter().map(unit_normal).collect();
        let mut tested = 0;
        for (a, tri_a) in tris.iter().enumerate() {
            // Pairs of non-coplanar triangles sharing a vertex whose fronts face each other.
            let centroid = |t: &[DVec3; 3]| (t[0] + t[1] + t[2]) / 3.0;
            let faces = |x: usize, y: usize| normals[x].dot(centroid(&tris[y]) - tris[x][0]) > 1e-9;
            let neighbours = (0..tris.len()).filter(|&b| {
                normals[a].dot(normals[b]) < 1.0 - 1e-9
                    && tris[b].iter().any(|v| tri_a.contains(v))
                    && faces(a, b)
                    && faces(b, a)
            });
            for b in neighbours.take(2) {
                let p = point_on(tri_a, rng.barycentric(1e-3));
                let mut w = rng.barycentric(1e-3);
                // Aim low at the neighbour, near its edge with `a`'s plane, for grazing angles.
                if rng.unit() < 0.5 {
                    let shared = tris[b].iter().position(|v| tri_a.contains(v)).unwrap();
                    w = [1e-4; 3];
                    w[shared] = 1.0 - 2e-4;
                }
                let q = point_on(&tris[b], w);
                let ray = Ray { origin: offset_ray_origin(p, normals[a]), dir: q - p };
                let hit = bvh.closest_hit(&ray, f64::INFINITY);
                assert_eq!(hit.map(|h| h.triangle as usize), Some(b), "{a} → {b}: {ray:?}");
                tested += 1;
            }
        }
        assert!(tested > 100, "{tested}");
    }
}

#[test]
fn offset_moves_points_a_tiny_amount_to_the_normal_side() {
    let mut rng = Rng::new(10);
    for scale in [1e-3, 1.0, 20.0, 1e4] {
        for _ in 0..100 {
            let p = rng.direction() * scale;
            let n = rng.direction();
            let q = offset_ray_origin(p, n);
            let moved = (q - p).dot(n);
            assert!(moved > 0.0, "{p} {n}");
            assert!((q - p).length() < 1e-12 + 1e-13 * scale, "{p}: moved {}", (q - p).length());
        }
    }
    assert!(offset_ray_origin(DVec3::ZERO, DVec3::Z).z > 0.0);
}

#[test]
fn compact_single_precision_copy_gives_the_same_answers() {
    let mut mesh = geodesic_sphere(1.5, 10).unwrap();
    assert!(!Bvh::build(&mesh.triangle_corners()).is_compact(), "f64 corners are not f32-exact");
    for v in &mut mesh.vertices {
        *v = DVec3::new(v.x as f32 as f64, v.y as f32 as f64, v.z as f32 as f64);
    }
    let tris = mesh.triangle_corners();
    let compact = Bvh::build(&tris);
    let wide = Bvh::build_with(&tris, BuildOptions { compact_when_lossless: false, ..Default::default() });
    assert!(compact.is_compact() && !wide.is_compact());
    compact.validate().unwrap();
    let mut rng = Rng::new(11);
    for (ray, t_max) in random_rays(&mut rng, &mesh.bounds(), 3000) {
        assert_eq!(compact.closest_hit(&ray, t_max), wide.closest_hit(&ray, t_max));
        assert_eq!(compact.any_hit(&ray, t_max), wide.any_hit(&ray, t_max));
    }
}

#[test]
fn far_from_the_origin_boxes_stay_tight_and_hits_stay_exact() {
    // A fine sphere and a gridded box in projected coordinates (UTM-like: 450 km east, 5,200 km
    // north): the boxes are measured from the scene's centre, so that a leaf's box exceeds its
    // triangles by micrometres, not by the half metre of an f32 step at 5.2e6 m; every query
    // agrees with brute force, and a small query box prunes as it does near the origin.
    let offset = DVec3::new(4.5e5, 5.2e6, 120.0);
    let mut rng = Rng::new(12);
    for mut mesh in
        [geodesic_sphere(1.0, 16).unwrap(), box_mesh(DVec3::new(3.0, 2.0, 1.0), [12, 8, 4], Facing::Inward).unwrap()]
    {
        let near_origin = Bvh::build(&mesh.triangle_corners());
        assert_eq!(near_origin.anchor(), DVec3::ZERO);
        mesh.vertices.iter_mut().for_each(|v| *v += offset);
        let tris = mesh.triangle_corners();
        let bvh = Bvh::build(&tris);
        bvh.validate().unwrap();
        let bounds = mesh.bounds();
        assert!((bvh.anchor() - bounds.center()).abs().max_element() < 1e-9, "{}", bvh.anchor());
        assert!(bvh.bounds().min.cmple(bounds.min).all() && bounds.max.cmple(bvh.bounds().max).all());
        assert!((bvh.bounds().extent() - bounds.extent()).abs().max_element() < 1e-5, "{:?}", bvh.bounds());

        // Each leaf's box against its triangles' own bounds.
        let last = std::cell::Cell::new(Aabb::EMPTY);
        let mut worst: f64 = 0.0;
        bvh.visit_leaves(
            (),
            |b, _, _| {
                last.set(*b);
                Some(())
            },
            |range| {
                let own = Aabb::from_points(range.flat_map(|slot| *bvh.leaf_triangle(slot).1));
                let b = last.get();
                assert!(b.min.cmple(own.min).all() && own.max.cmple(b.max).all(), "{b:?} {own:?}");
                worst = worst.max((b.min - own.min).abs().max((b.max - own.max).abs()).max_element());
            },
        );
        assert!(worst < 1e-5, "{}: a leaf box exceeds its triangles by {worst} m", mesh.name);

        let mut rays = random_rays(&mut rng, &bounds, 1500);
        // Rays aimed at the surface from inside and outside: many hits.
        for _ in 0..500 {
            let origin = rng.in_box(&bounds);
            let target = tris[rng.next_u64() as usize % tris.len()][0];
            rays.push((Ray { origin, dir: target - origin }, f64::INFINITY));
        }
        assert!(agree_with_brute_force(&tris, &rays) > 400, "{}", mesh.name);

        // A small query box finds every triangle whose box meets it, once, and prunes about as
        // much as the same query near the origin.
        let corner = tris[tris.len() / 3][0];
        let half = bounds.extent() * 0.025;
        let query = Aabb { min: corner - half, max: corner + half };
        let count = visits_every_overlap(&bvh, &tris, &query);
        let mut near = 0;
        let query0 = Aabb { min: query.min - offset, max: query.max - offset };
        near_origin.visit_overlapping(|b| b.overlaps(&query0), |_| near += 1);
        assert!(
            count > 0 && count <= near + near / 4 && count < tris.len() / 10,
            "{}: {count} against {near}",
            mesh.name
        );

        // The support function, which prunes by the boxes, is the brute-force maximum.
        for _ in 0..200 {
            let dir = rng.direction() * rng.range(0.1, 5.0);
            let want = tris.iter().flatten().map(|v| dir.dot(*v)).fold(f64::NEG_INFINITY, f64::max);
            assert_eq!(bvh.max_dot(dir), want, "{}: {dir}", mesh.name);
        }
    }
}
