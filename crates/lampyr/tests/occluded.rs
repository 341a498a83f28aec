//! Occluded view factors: every method against exact values and an independent brute force.
//!
//! References (see `support/occluded_cases.rs`):
//! - exact: closed forms (Howell C-11, C-14, the enclosure rule), the separable exact value for
//!   parallel axis-aligned rectangles with an axis-aligned blocker, and, for a point under a disk
//!   with a smaller disk between, F = F(disk) − F(shadow of the blocker) by Lambert's formula;
//! - brute force: stratified double area sampling with BVH shadow rays, unbiased, with the
//!   standard error of 16 (or 8) independent replicates. It is accepted within [`QUANTILE`]
//!   standard errors: 4.5, above the two-sided 99.9 % point of Student's t with 15 degrees of
//!   freedom (4.07). Seeds are fixed, so the suite is deterministic.
//!
//! Tolerances of the sampling methods (hemicube and cubic tetrahedron at N = 256, hemisphere at
//! 16 384 rays, the defaults) were measured first and set a little above the largest error seen on
//! each case; the measured errors are in the comments and in docs/accuracy.md.
//!

#[path = "support/occluded_cases.rs"]
mod cases;

use cases::*;
use lampyr::formfactor::analytic::{clip_polygon, VisibleRegion};
use lampyr::formfactor::area::Subdivision::{self, AsChosen};
use lampyr::formfactor::area::{view_factor, view_factor_with, AreaParams};
use lampyr::formfactor::{point_view_factor, Method, PointMethodParams};
use lampyr::geometry::DVec3;
use lampyr::mesh::NO_MATERIAL;
use lampyr::progress::{Counter, Silent};
use lampyr::validation::Geometry;
use lampyr::{Mesh, MeshBuilder, Scene};
use std::f64::consts::PI;

/// Standard errors within which a value must agree with the brute force.
const QUANTILE: f64 = 4.5;

/// The sampling methods checked against the references (pixel count is biased by design).
const SAMPLING: [Method; 3] = [Method::Hemicube, Method::CubicTetrahedron, Method::Hemisphere];

fn params(method: Method, source_subdivision: Option<usize>) -> AreaParams {
    AreaParams { method, point: PointMethodParams::default(), source_subdivision }
}

fn area_factor(case: &AreaCase, method: Method, source_subdivision: Option<usize>) -> f64 {
    view_factor(&case.scene, case.from.clone(), case.to.clone(), &params(method, source_subdivision))
}

fn relative(value: f64, reference: f64) -> f64 {
    (value - reference) / reference
}

/// Lambert's contour formula, F from a point at `x` with normal `n` to a polygon in full view
/// (counter-clockwise seen from its front), written out here so that the references do not
/// depend on the library's own.
fn lambert(x: DVec3, n: DVec3, polygon: &[DVec3]) -> f64 {
    let mut sum = 0.0;
    for k in 0..polygon.len() {
        let (r0, r1) = (polygon[k] - x, polygon[(k + 1) % polygon.len()] - x);
        let c = r0.cross(r1);
        sum += c.length().atan2(r0.dot(r1)) * n.dot(c) / c.length();
    }
    -sum / (2.0 * PI)
}

/// A regular `sides`-gon of circumradius `radius` centred on the z axis at height `z`, turned by
/// `phase` sectors, as a fan of triangles about its centre, facing down (−z) or up; with its rim
/// counter-clockwise about the front.
fn fan_disk(radius: f64, z: f64, sides: usize, down: bool, phase: f64) -> (Mesh, Vec<DVec3>) {
    let mut rim: Vec<DVec3> = (0..sides)
        .map(|k| {
            let angle = 2.0 * PI * (k as f64 + phase) / sides as f64;
            DVec3::new(radius * angle.cos(), radius * angle.sin(), z)
        })
        .collect();
    if down {
        rim.reverse();
    }
    let mut b = MeshBuilder::new("disk");
    let centre = b.add_vertex(DVec3::new(0.0, 0.0, z));
    let corners: Vec<u32> = rim.iter().map(|&p| b.add_vertex(p)).collect();
    for k in 0..sides {
        b.add_polygon(&[centre, corners[k], corners[(k + 1) % sides]], NO_MATERIAL).expect("a sector");
    }
    (b.finish(), rim)
}

// ---------------------------------------------------------------------------------------------
// a. Parallel squares with a blocker halfway.

/// Blockers at z = 0.5 between the unit squares: (centre x, centre y, half side).
const PARTIAL_BLOCKERS: [(f64, f64, f64); 2] = [(0.0, 0.0, 0.2), (0.3, 0.1, 0.2)];

#[test]
fn separable_reference_reproduces_howell_c11() {
    let free = parallel_blocked_exact([-0.5, 0.5], [-0.5, 0.5], [-0.5, 0.5], [-0.5, 0.5], 1.0, None);
    let c11 = Geometry::ParallelRectangles { a: 1.0, b: 1.0, c: 1.0 }.closed_form();
    assert!((free - c11).abs() < 1e-13, "{free} vs {c11}");
    // A 2 × 1 by 1 × 2 pair offset sideways and 0.5 apart has no closed form here; check the
    // reference instead against splitting the target in two (the integral is additive).
    let whole = parallel_blocked_exact([0.0, 2.0], [0.0, 1.0], [0.5, 1.5], [-0.5, 1.5], 0.5, None);
    let halves = parallel_blocked_exact([0.0, 2.0], [0.0, 1.0], [0.5, 1.5], [-0.5, 0.3], 0.5, None)
        + parallel_blocked_exact([0.0, 2.0], [0.0, 1.0], [0.5, 1.5], [0.3, 1.5], 0.5, None);
    assert!((whole - halves).abs() < 1e-13, "{whole} vs {halves}");
}

#[test]
fn brute_force_agrees_with_the_separable_reference() {
    // Measured at cell 1/16, 16 replicates: errors of 0.6, 1.1 and 0.3 standard errors
    // (standard errors 5.3e-5, 5.5e-5, 6.5e-5).
    let mut cases = vec![parallel_squares_blocked(None)];
    cases.extend(PARTIAL_BLOCKERS.map(|b| parallel_squares_blocked(Some(b))));
    for case in &cases {
        let exact = case.exact.unwrap();
        let b = brute_force(&case.scene, &case.from_plates, &case.to_plates, 1.0 / 16.0, 16);
        assert!(b.standard_error > 0.0 && b.standard_error < 1e-4, "{}: {b:?}", case.name);
        assert!(b.accepts(exact, QUANTILE, 0.0), "{}: brute force {b:?} vs exact {exact}", case.name);
    }
}

#[test]
fn a_partial_blocker_lowers_the_view_factor_and_the_analytic_method_finds_it() {
    let free = parallel_squares_blocked(None).exact.unwrap();
    for blocker in PARTIAL_BLOCKERS {
        let case = parallel_squares_blocked(Some(blocker));
        let exact = case.exact.unwrap();
        assert!(exact < free - 0.03, "{}: {exact} vs {free}", case.name);
        // At the default source subdivision the shaded pair is integrated with 3 × 3 sub-triangles
        // a source triangle; the visible factor has kinks where shadow edges cross the target's,
        // so the rule is not exact: measured +5.4e-4 (centred) and +5.7e-6 (off-centre).
        let default = area_factor(&case, Method::Analytic, None);
        assert!(relative(default, exact).abs() < 1e-3, "{}: {default} vs {exact}", case.name);
        // 24 × 24: measured +5.8e-7 and −4.4e-7.
        let fine = area_factor(&case, Method::Analytic, Some(24));
        assert!(relative(fine, exact).abs() < 2e-6, "{}: {fine} vs {exact}", case.name);
        let b = brute_force(&case.scene, &case.from_plates, &case.to_plates, 1.0 / 16.0, 16);
        assert!(b.accepts(default, QUANTILE, 0.0), "{}: analytic {default} vs brute force {b:?}", case.name);
    }
}

#[test]
fn sampling_methods_match_the_exact_value_with_a_blocker() {
    // Measured relative errors (no blocker, centred, off-centre):
    // hemicube −2.0e-5, +1.07e-3, +3.3e-4; cubic tetrahedron +8.9e-6, +1.07e-3, +3.4e-4;
    // hemisphere +2.7e-4, +1.3e-3, +5.6e-4. (The centred blocker's +1.07e-3 is the same for both
    // solids, turned about the normal so that the squares' edges cross their pixel rows: the
    // source's quadrature over the shadow's kinks. An unturned hemicube, its pixel rows along the
    // edges, gave −7.3e-4, +1.7e-4 and −4.6e-4.)
    let tolerance = |m: Method| match m {
        Method::Hemicube | Method::CubicTetrahedron => 1.5e-3,
        _ => 2e-3,
    };
    let mut cases = vec![parallel_squares_blocked(None)];
    cases.extend(PARTIAL_BLOCKERS.map(|b| parallel_squares_blocked(Some(b))));
    for case in &cases {
        let exact = case.exact.unwrap();
        for method in SAMPLING {
            let f = area_factor(case, method, None);
            assert!(relative(f, exact).abs() < tolerance(method), "{} by {method}: {f} vs {exact}", case.name);
        }
        // Pixel counting weighs every pixel alike: what lies near the normal is under-counted
        // (measured 0.417, 0.379 and 0.417 of the exact value).
        let pixel_count = area_factor(case, Method::PixelCount, None);
        assert!(pixel_count > 0.3 * exact && pixel_count < 0.5 * exact, "{}: pixel count {pixel_count}", case.name);
    }
}

#[test]
fn a_blocker_that_covers_the_target_gives_zero() {
    // Half side 0.5 (the plates' size: every shadow edge falls on a target edge for the source's
    // edge points) and 0.6 (a margin).
    for half in [0.5, 0.6] {
        let case = parallel_squares_blocked(Some((0.0, 0.0, half)));
        assert_eq!(case.exact, Some(0.0));
        for method in Method::ALL {
            let f = area_factor(&case, method, None);
            assert!((0.0..1e-12).contains(&f), "{} by {method}: {f}", case.name);
        }
        let b = brute_force(&case.scene, &case.from_plates, &case.to_plates, 1.0 / 16.0, 2);
        assert_eq!(b.value, 0.0, "{}", case.name);
    }
}

// ---------------------------------------------------------------------------------------------
// b. A point under a disk with a smaller opaque disk between.

/// The point case: the differential area at `x` (normal +z) under a 64-gon of radius 1 at
/// height 1 facing down, with a 64-gon of radius 0.25 at height 0.5 between (turned by
/// `phase` sectors, facing down or up). Its shadow on the big disk is the blocker scaled by 2
/// about x, so F = F(big) − F(shadow) exactly. A 0.1 m floor square under the point stands for
/// the surface the differential area lies on (see the free-point test below).
fn point_under_blocked_disk(x: DVec3, phase: f64, blocker_down: bool, floor: bool) -> (Scene, f64) {
    let sides = 64;
    let (big, big_rim) = fan_disk(1.0, 1.0, sides, true, 0.0);
    let (small, small_rim) = fan_disk(0.25, 0.5, sides, blocker_down, phase);
    let mut shadow: Vec<DVec3> = small_rim.iter().map(|&p| x + (p - x) * 2.0).collect();
    if !blocker_down {
        shadow.reverse();
    }
    let exact = lambert(x, DVec3::Z, &big_rim) - lambert(x, DVec3::Z, &shadow);
    let floor_mesh = mesh_of("floor", &[Plate::horizontal(-0.05, 0.05, -0.05, 0.05, 0.0, true)], 1);
    let scene = if floor { Scene::new(&[&big, &small, &floor_mesh]) } else { Scene::new(&[&big, &small]) };
    (scene, exact)
}

#[test]
fn point_under_a_disk_with_a_blocker_disk_matches_the_shadow_formula() {
    // For true disks F = r²/(h² + r²) − s²/(h² + s²) with s = a h2 / h1: 0.5 − 0.2 = 0.3; the
    // 64-gons give 0.300 024 at this point. Measured relative errors (facing down, facing up):
    // analytic 1e-15; hemicube +4.8e-5, +4.8e-5; cubic tetrahedron +4.2e-4, +4.2e-4; hemisphere
    // −2.8e-3, −2.8e-3.
    let tolerance = |m: Method| match m {
        Method::Analytic => 1e-12,
        Method::Hemicube => 5e-4,
        Method::CubicTetrahedron => 8e-4,
        _ => 4e-3,
    };
    let x = DVec3::new(0.013, -0.007, 0.0);
    for down in [true, false] {
        let (scene, exact) = point_under_blocked_disk(x, 0.37, down, true);
        assert!((exact - 0.3).abs() < 1e-3, "{exact}");
        let free = lambert(x, DVec3::Z, &fan_disk(1.0, 1.0, 64, true, 0.0).1);
        assert!(exact < free - 0.19);
        for method in [Method::Analytic, Method::Hemicube, Method::CubicTetrahedron, Method::Hemisphere] {
            let f = point_view_factor(&scene, x, DVec3::Z, scene.mesh_triangles(0), &params(method, None));
            assert!(relative(f, exact).abs() < tolerance(method), "{method}, blocker down {down}: {f} vs {exact}");
        }
    }
}

#[test]
fn analytic_point_factor_sees_a_blocker_from_a_point_off_the_scene() {
    // Without the floor square every scene point lies at z ≥ 0.5, so `Occluders::new` treats the
    // blocker disk's plane as a face of a convex hull and drops it: got 0.499 98 (the unblocked
    // disk), expected 0.300 02.
    let x = DVec3::new(0.013, -0.007, 0.0);
    let (scene, exact) = point_under_blocked_disk(x, 0.37, true, false);
    let f = point_view_factor(&scene, x, DVec3::Z, scene.mesh_triangles(0), &params(Method::Analytic, None));
    assert!(relative(f, exact).abs() < 1e-12, "{f} vs {exact}");
}

#[test]
fn analytic_point_factor_on_the_axis_of_fan_disks() {
    // Point at the centre: got 0.304 54 (aligned sectors, +1.6 %) and 1.556 (blocker turned by
    // 0.37 sector, +419 %, more than 1); expected 0.299 86. The sampling methods are within 0.3 %.
    for phase in [0.0, 0.37] {
        let (scene, exact) = point_under_blocked_disk(DVec3::ZERO, phase, true, true);
        let f =
            point_view_factor(&scene, DVec3::ZERO, DVec3::Z, scene.mesh_triangles(0), &params(Method::Analytic, None));
        assert!(relative(f, exact).abs() < 1e-12, "phase {phase}: {f} vs {exact}");
    }
}

// ---------------------------------------------------------------------------------------------
// c. Bent emitters, self view factors, enclosures.

#[test]
fn v_emitter_beside_a_receiver_matches_the_brute_force() {
    // Plate B of the 120° V hides the lower part of the receiver from plate A. Measured: brute
    // force 0.015 926 2 ± 5.6e-6 (cell 1/16, 16 replicates); analytic 0.015 926 36 (default),
    // 0.015 926 380 (24 × 24); hemicube −2.3e-3, cubic tetrahedron +7.6e-4, hemisphere +3.1e-5.
    let case = v_emitter_side_receiver();
    let analytic = area_factor(&case, Method::Analytic, None);
    let fine = area_factor(&case, Method::Analytic, Some(24));
    assert!(relative(analytic, fine).abs() < 1e-5, "{analytic} vs {fine}");
    let b = brute_force(&case.scene, &case.from_plates, &case.to_plates, 1.0 / 16.0, 16);
    assert!(b.accepts(fine, QUANTILE, 0.0), "analytic {fine} vs brute force {b:?}");
    // Without plate B the receiver would be seen whole: the shading is real.
    let open = AreaCase::from_parts("A alone", &case.from_plates[..1], &case.to_plates, &[]);
    let unshaded_from_a = area_factor(&open, Method::Analytic, None);
    let [a, b_plate] = [case.from_plates[0], case.from_plates[1]];
    let only_a = AreaCase::from_parts("A with B as a blocker", &[a], &case.to_plates, &[b_plate]);
    let shaded_from_a = area_factor(&only_a, Method::Analytic, Some(24));
    assert!(shaded_from_a < 0.9 * unshaded_from_a, "{shaded_from_a} vs {unshaded_from_a}");
    let tolerance = |m: Method| match m {
        Method::Hemicube => 3e-3,
        Method::CubicTetrahedron => 1.5e-3,
        _ => 1e-3,
    };
    for method in SAMPLING {
        let f = area_factor(&case, method, None);
        assert!(relative(f, fine).abs() < tolerance(method), "{method}: {f} vs {fine}");
    }
}

/// The brute force for the wide receiver: cell 1/12, 8 replicates (at cell 1/32 and 16
/// replicates it gives 0.336 000 ± 1.4e-5, in 30 s).
fn wide_receiver_brute_force(case: &AreaCase) -> BruteForce {
    brute_force(&case.scene, &case.from_plates, &case.to_plates, 1.0 / 12.0, 8)
}

#[test]
fn v_emitter_under_a_wide_receiver_sampling_methods_match_the_brute_force() {
    // Each plate of the 90° V hides the far side of the receiver from the other. Measured against
    // 0.336 000, relative: hemicube +9.0e-5, cubic tetrahedron +1.1e-4, hemisphere −4.8e-5 with
    // 2 × 2 sub-triangles a source triangle (used here, for time); +6.3e-5, +2.1e-5, −7.0e-5 at
    // the default subdivision.
    let case = v_emitter_under_wide_receiver();
    let b = wide_receiver_brute_force(&case);
    for method in SAMPLING {
        let f = area_factor(&case, method, Some(2));
        assert!((f - b.value).abs() < 5e-4 * b.value + QUANTILE * b.standard_error, "{method}: {f} vs {b:?}");
    }
}

#[test]
fn v_emitter_under_a_wide_receiver_analytic_matches_the_brute_force() {
    // Got 0.347 50 at the default subdivision (+3.4 %), 0.337 31, 0.339 12, 0.338 27, 0.338 58 at
    // 6, 12, 24, 48 (no convergence); expected 0.336 000 ± 1.4e-5.
    let case = v_emitter_under_wide_receiver();
    let b = wide_receiver_brute_force(&case);
    let f = area_factor(&case, Method::Analytic, None);
    assert!(b.accepts(f, QUANTILE, 0.0), "analytic {f} vs brute force {b:?}");
}

#[test]
fn a_plate_cannot_shade_its_own_view() {
    // The 90° V's plate A alone with the wide receiver, which crosses A's plane at x = 1.2. No
    // ray leaving A's front can meet A, so the point factor is Lambert's formula on the part of
    // the receiver in front of A. 41 of a 20 × 20 grid of points on A are wrong, e.g. at
    // A.origin + 0.225 u + 0.025 v: got 0.376 28, expected 0.246 23.
    let [a, _] = v_groove(90f64.to_radians(), 1.0, 1.0);
    let receiver = Plate::horizontal(-2.0, 2.0, -0.5, 0.5, 1.2, false);
    let scene = Scene::new(&[&mesh_of("receiver", &[receiver], 1), &mesh_of("a", &[a], 1)]);
    let n = a.normal();
    let mut wrong = Vec::new();
    for j in 0..20 {
        for i in 0..20 {
            let x = a.origin + a.u * ((i as f64 + 0.5) / 20.0) + a.v * ((j as f64 + 0.5) / 20.0);
            let mut exact = 0.0;
            for t in 0..2 {
                let mut front = Vec::new();
                clip_polygon(&scene.triangles[t], x, n, &mut front);
                if front.len() >= 3 {
                    exact += lambert(x, n, &front);
                }
            }
            let f = point_view_factor(&scene, x, n, scene.mesh_triangles(0), &params(Method::Analytic, None));
            if (f - exact).abs() > 1e-9 {
                wrong.push((i, j, f, exact));
            }
        }
    }
    assert!(wrong.is_empty(), "{} points wrong, e.g. {:?}", wrong.len(), &wrong[..wrong.len().min(4)]);
}

#[test]
fn a_repeated_blocker_corner_changes_nothing() {
    // The library's own coaxial-blocker case (a 0.5 m square at height 1 over a 4 m square at
    // height 2, seen from the origin: visible area 15 m²) with one corner of the blocker listed
    // twice. Got 21.25 m² (more than the whole target). `clip_polygon` makes such corners itself:
    // a plane through a corner whose successor lies outside emits that corner twice.
    let target = [DVec3::new(-2., -2., 2.), DVec3::new(-2., 2., 2.), DVec3::new(2., 2., 2.), DVec3::new(2., -2., 2.)];
    let blocker = [
        DVec3::new(-0.25, -0.25, 1.),
        DVec3::new(0.25, -0.25, 1.),
        DVec3::new(0.25, -0.25, 1.),
        DVec3::new(0.25, 0.25, 1.),
        DVec3::new(-0.25, 0.25, 1.),
    ];
    let mut region = VisibleRegion::default();
    region.reset(&target, -DVec3::Z);
    region.subtract_blocker(DVec3::ZERO, DVec3::Z, &target, -DVec3::Z, &blocker);
    assert!((region.area() - 15.0).abs() < 1e-12, "{}", region.area());
}

#[test]
fn v_groove_self_view_factor_at_90_degrees_is_howell_c14() {
    // Two 1 × 1 plates at 90°: F_self = F_12 (equal plates), Howell C-14 with l = w = h = 1.
    // Cut into 3 × 3 quads a plate, the coplanar pairs must add nothing. Measured with 2 × 2
    // sub-triangles a source triangle: hemicube +4.3e-4, cubic tetrahedron −7.1e-5, hemisphere
    // −7.5e-6 (the default subdivision, 12 × 12 next to the shared edge, takes 1–6 s a method).
    let c14 = Geometry::PerpendicularRectangles { l: 1.0, w: 1.0, h: 1.0 }.closed_form();
    for cells in [1, 3] {
        let case = v_groove_self(90.0, 1.0, 1.0, cells);
        let f = area_factor(&case, Method::Analytic, None);
        assert!((f - c14).abs() < 1e-9, "{cells} cells: {f} vs {c14}");
    }
    let case = v_groove_self(90.0, 1.0, 1.0, 1);
    for method in SAMPLING {
        let f = area_factor(&case, method, Some(2));
        assert!(relative(f, c14).abs() < 1e-3, "{method}: {f} vs {c14}");
    }
}

#[test]
fn long_v_grooves_tend_to_one_minus_sin_half_angle() {
    // Infinitely long plates of equal width at angle θ: F_12 = 1 − sin(θ/2) (Howell C-2 variant).
    // Finite plates of length L lose the exchange past the ends: F(L) = F∞ − C/L + D/L³ + …;
    // fitted from L = 20, 40, 80 (width 1), F∞ comes out within 3e-10 and C (the end effect)
    // is 0.144 34 at 60° and 0.058 97 at 120°: 2.9 % and 4.4 % of F∞ at L = 10.
    for (angle, end_effect) in [(60.0f64, 0.14434), (120.0, 0.05897)] {
        let infinite = 1.0 - (0.5 * angle.to_radians()).sin();
        let f: Vec<f64> = [20.0, 40.0, 80.0]
            .iter()
            .map(|&l| area_factor(&v_groove_self(angle, 1.0, l, 1), Method::Analytic, None))
            .collect();
        // Solve F(L) = a − c/L + d/L³ at the three lengths.
        let (l1, l2, l3) = (20.0f64, 40.0f64, 80.0f64);
        let rows = [[1.0, -1.0 / l1, l1.powi(-3)], [1.0, -1.0 / l2, l2.powi(-3)], [1.0, -1.0 / l3, l3.powi(-3)]];
        let [a, c, _] = solve3(rows, [f[0], f[1], f[2]]);
        assert!((a - infinite).abs() < 1e-8, "{angle}°: extrapolated {a} vs {infinite}");
        assert!((c - end_effect).abs() < 1e-4, "{angle}°: end effect {c}");
        assert!(f[2] < infinite && infinite - f[2] < 1.1 * end_effect / 80.0);
    }
}

/// Solves the 3 × 3 system `rows` · x = `rhs` by Cramer's rule.
fn solve3(rows: [[f64; 3]; 3], rhs: [f64; 3]) -> [f64; 3] {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(rows);
    [0, 1, 2].map(|k| {
        let mut m = rows;
        for r in 0..3 {
            m[r][k] = rhs[r];
        }
        det(m) / d
    })
}

#[test]
fn a_closed_box_sees_itself_whole() {
    for cells in [1, 3] {
        let case = box_self(cells);
        let f = area_factor(&case, Method::Analytic, None);
        assert!((f - 1.0).abs() < 1e-12, "{cells} cells: {f}");
    }
    let case = box_self(1);
    for method in SAMPLING {
        let f = area_factor(&case, method, Some(1));
        assert!((f - 1.0).abs() < 1e-12, "{method}: {f}");
    }
}

/// The inner surface of the unit box with a thin opaque slab at its centre, the closed box
/// [0.25, 0.75]² × [0.49, 0.51] facing outward (a plate with two sides that do not coincide, so
/// that z-buffers and closest hits never tie between them): the scene and the ranges of the box
/// and of the slab.
fn box_with_slab() -> (Scene, std::ops::Range<usize>, std::ops::Range<usize>) {
    let (lo, hi) = (DVec3::new(0.25, 0.25, 0.49), DVec3::new(0.75, 0.75, 0.51));
    let d = hi - lo;
    let (x, y, z) = (DVec3::X * d.x, DVec3::Y * d.y, DVec3::Z * d.z);
    // u × v points out of the slab.
    let slab = [
        Plate::new(lo, y, x),
        Plate::new(lo + z, x, y),
        Plate::new(lo, x, z),
        Plate::new(lo + y, z, x),
        Plate::new(lo, z, y),
        Plate::new(lo + x, y, z),
    ];
    let scene = Scene::new(&[&mesh_of("box", &unit_box_faces(), 1), &mesh_of("slab", &slab, 1)]);
    let (walls, baffle) = (scene.mesh_triangles(0), scene.mesh_triangles(1));
    (scene, walls, baffle)
}

/// Slab area / box area: 0.54 / 6.
const SLAB_SHARE: f64 = 0.09;

#[test]
fn a_box_with_a_baffle_keeps_reciprocity_and_the_slab_sees_only_the_box() {
    // F(slab → box) = 1 (a convex solid sees only its surround), so reciprocity gives
    // F(box → slab) = A_slab / A_box.
    let (scene, walls, baffle) = box_with_slab();
    let analytic = params(Method::Analytic, None);
    let out = view_factor(&scene, baffle.clone(), walls.clone(), &analytic);
    assert!((out - 1.0).abs() < 1e-12, "slab to box: {out}");
    let back = view_factor(&scene, walls.clone(), baffle.clone(), &analytic);
    assert!((back - SLAB_SHARE).abs() < 1e-12, "box to slab: {back}");
}

#[test]
fn floor_to_ceiling_through_a_baffle_matches_the_separable_value() {
    // The unit box's floor to its ceiling past a 0.5 × 0.5 plate at half height (no walls):
    // the separable exact value 0.099 506 3. Measured: analytic at the default subdivision
    // (3 × 3 a source triangle) −2.2e-3; at 6 × 6 +8e-9 and at 24 × 24 +2e-12 (with k even the
    // kinks of the visible factor, at x = 0.5 and y = 0.5, lie on sub-triangle edges).
    let faces = unit_box_faces();
    let plate = Plate::horizontal(0.25, 0.75, 0.25, 0.75, 0.5, true);
    let exact = parallel_blocked_exact(
        [0.0, 1.0],
        [0.0, 1.0],
        [0.0, 1.0],
        [0.0, 1.0],
        1.0,
        Some(([0.25, 0.75], [0.25, 0.75], 0.5)),
    );
    let scene = Scene::new(&[
        &mesh_of("floor", &[faces[0]], 1),
        &mesh_of("ceiling", &[faces[1]], 1),
        &mesh_of("plate", &[plate], 1),
    ]);
    let (floor, ceiling) = (scene.mesh_triangles(0), scene.mesh_triangles(1));
    let default = view_factor(&scene, floor.clone(), ceiling.clone(), &params(Method::Analytic, None));
    assert!(relative(default, exact).abs() < 4e-3, "{default} vs {exact}");
    let fine = view_factor(&scene, floor, ceiling, &params(Method::Analytic, Some(24)));
    assert!(relative(fine, exact).abs() < 1e-6, "{fine} vs {exact}");
}

#[test]
fn a_box_with_a_baffle_closes() {
    // Σ_j F_box→j = 1 over the box itself and the slab. Pairs that the slab may shade are
    // integrated over the source by quadrature, the others exactly, so the sum is 1 only up to
    // the quadrature error, which must fall as the subdivision grows (measured: 1.5e-4, 3.7e-5,
    // 2.2e-5, −3.6e-6, −7.1e-7 at k = 2, 4, 8, 16, 32; 2.5e-4 at the default).
    let (scene, walls, baffle) = box_with_slab();
    let closure = |k: Option<usize>| {
        let p = params(Method::Analytic, k);
        view_factor(&scene, walls.clone(), walls.clone(), &p) + view_factor(&scene, walls.clone(), baffle.clone(), &p)
            - 1.0
    };
    assert!(closure(None).abs() < 5e-4, "{}", closure(None));
    let (coarse, fine) = (closure(Some(4)), closure(Some(32)));
    assert!(fine.abs() < 2e-6 && fine.abs() < coarse.abs() / 10.0, "k=4: {coarse:e}, k=32: {fine:e}");
}

#[test]
fn a_box_with_a_baffle_closes_for_the_sampling_methods() {
    let (scene, walls, _) = box_with_slab();
    for method in SAMPLING {
        let everything = view_factor(&scene, walls.clone(), 0..scene.len(), &params(method, Some(1)));
        // The hemicube loses a few pixels where a pixel centre falls on an edge of the slab's
        // outline and the back face there wins the tie: measured −1.1e-6 in total (1.0e-5 at 6
        // of the 84 source points, the centroids at thirds of the walls).
        let tolerance = if method == Method::Hemicube { 5e-6 } else { 1e-12 };
        assert!((everything - 1.0).abs() < tolerance, "{method}: {everything}");
    }
}

#[test]
fn halving_the_subdivision_of_shaded_pairs_estimates_the_error_it_leaves() {
    // What `lampyr view-factor` reports: the value at the subdivision, and its change from half
    // that subdivision as the error. Measured (centred, off-centre blocker): estimates 5.5e-4 and
    // 3.6e-4 of F, errors 5.4e-4 and 5.7e-6 (those of the test above).
    for blocker in PARTIAL_BLOCKERS {
        let case = parallel_squares_blocked(Some(blocker));
        let exact = case.exact.unwrap();
        let p = params(Method::Analytic, None);
        let at =
            |refine| view_factor_with(&case.scene, case.from.clone(), case.to.clone(), &p, refine, &Silent).unwrap();
        let ((f, tally), (coarse, coarse_tally)) = (at(Subdivision::AsChosen), at(Subdivision::Halved));
        assert_eq!(f, area_factor(&case, Method::Analytic, None));
        assert!(tally.shaded_pairs > 0 && tally.shaded_pairs == coarse_tally.shaded_pairs, "{tally:?}");
        let half = |m: usize| m.div_ceil(2);
        assert_eq!(coarse_tally.subdivision, (half(tally.subdivision.0), half(tally.subdivision.1)));
        let estimate = (f - coarse).abs();
        assert!((f - exact).abs() <= estimate, "{}: {f} ± {estimate:e} vs {exact}", case.name);
    }
    // In full view nothing is integrated over the source.
    let free = parallel_squares_blocked(None);
    let p = params(Method::Analytic, None);
    let (f, tally) =
        view_factor_with(&free.scene, free.from.clone(), free.to.clone(), &p, Subdivision::AsChosen, &Silent).unwrap();
    assert_eq!((tally.shaded_pairs, tally.subdivision), (0, (0, 0)));
    assert!(relative(f, free.exact.unwrap()).abs() < 1e-12);
}

#[test]
fn a_mesh_seen_from_itself_is_sampled_at_one_point_set_a_triangle_and_can_be_stopped() {
    // The target lies at every distance from the source, so no subdivision by distance applies:
    // 7 points a triangle. Measured on the 90° groove cut into 3 × 3 quads a plate: hemicube
    // +2.8e-4, cubic tetrahedron +1.3e-5, hemisphere −1.3e-5 of C-14.
    let c14 = Geometry::PerpendicularRectangles { l: 1.0, w: 1.0, h: 1.0 }.closed_form();
    let case = v_groove_self(90.0, 1.0, 1.0, 3);
    for method in SAMPLING {
        let progress = Counter::default();
        let (f, tally) = view_factor_with(
            &case.scene,
            case.from.clone(),
            case.to.clone(),
            &params(method, None),
            AsChosen,
            &progress,
        )
        .unwrap();
        assert_eq!(tally.points, 7 * case.from.len() as u64);
        // Σ w² of the 7-point rule: 0.1508 of each triangle's area squared.
        let squares: f64 = case.from.clone().map(|t| case.scene.areas[t].powi(2)).sum();
        assert!((tally.weight_squares / squares - 0.150_79).abs() < 1e-4, "{}", tally.weight_squares / squares);
        assert_eq!(progress.done.load(std::sync::atomic::Ordering::Relaxed), case.from.len() as u64);
        assert!(relative(f, c14).abs() < 1e-3, "{method}: {f} vs {c14}");
    }
    let stop = Counter::default();
    stop.cancel.store(true, std::sync::atomic::Ordering::Relaxed);
    let stopped = view_factor_with(
        &case.scene,
        case.from.clone(),
        case.to.clone(),
        &params(Method::Analytic, None),
        AsChosen,
        &stop,
    );
    assert!(matches!(stopped, Err(lampyr::Error::Cancelled)));
}
