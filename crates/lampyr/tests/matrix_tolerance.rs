//! The view-factor matrix at each tolerance against the closed-form catalogue: every finite-area
//! case cut into patches, the matrix computed to the tolerance and summed back to the two
//! surfaces, its error below the tolerance; and the same matrix far from the origin (facets in
//! projected coordinates, as city models come).

use lampyr::formfactor::area::AreaParams;
use lampyr::formfactor::matrix::{view_factor_matrix_sparse, MatrixOptions};
use lampyr::geometry::DVec3;
use lampyr::patch::{patches, subdivide};
use lampyr::progress::Silent;
use lampyr::validation::catalogue;
use lampyr::{Mesh, Scene};

/// F from `from` to `to` through the matrix between their patches (cells of about `cell` m).
fn by_matrix(from: &Mesh, to: &Mesh, cell: f64, tolerance: f64) -> (f64, usize, usize) {
    let mut all = from.clone();
    all.append(to);
    let mesh = subdivide(&all, cell).unwrap();
    let list = patches(&mesh);
    let scene = Scene::new(&[&mesh]);
    let options = MatrixOptions { tolerance, ..Default::default() };
    let m = view_factor_matrix_sparse(&scene, &list, &AreaParams::default(), &options, &Silent).unwrap();
    // Each mesh is one surface (object) of the merged mesh.
    assert_eq!(mesh.objects.len(), 2);
    let group: Vec<u32> = list.iter().map(|p| p.surface).collect();
    (m.grouped(&group, 2).get(0, 1), m.stats.rules, list.len())
}

#[test]
fn every_finite_case_of_the_catalogue_holds_each_tolerance() {
    let mut rules = 0;
    for case in catalogue().iter().filter(|c| !c.geometry.is_point_case()) {
        let (from, to) = case.geometry.meshes();
        let exact = case.geometry.closed_form();
        // Disks are polygons of 256 sides, fans of slivers: one patch each way is enough.
        let cell = if case.name.contains("disk") { 100.0 } else { 0.125 };
        for tolerance in [1e-3, 1e-4, 1e-6, 1e-9] {
            let (f, used, n) = by_matrix(&from, &to, cell, tolerance);
            rules += used;
            // The disks' polygons stand for the disks to below 1e-8 (the catalogue's own note).
            let error = (f - exact).abs() / exact;
            assert!(error <= tolerance.max(1e-8), "{} ({n} patches) at {tolerance}: error {error:.2e}", case.name);
        }
    }
    assert!(rules > 0, "no pair was far enough for a Gauss rule: the test tests nothing of them");
}

#[test]
fn facets_far_from_the_origin_give_the_matrix_they_give_at_it() {
    // A closed box cut into cells, then moved 500 km east and 4,500 km north (UTM-like).
    let near = subdivide(
        &lampyr::primitives::box_mesh(DVec3::new(3.0, 2.0, 1.0), [6, 4, 2], lampyr::primitives::Facing::Inward)
            .unwrap(),
        1.0,
    )
    .unwrap();
    let mut far = near.clone();
    for v in &mut far.vertices {
        *v += DVec3::new(500_000.0, 4_500_000.0, 120.0);
    }
    for tolerance in [1e-9, 1e-6] {
        let options = MatrixOptions { tolerance, ..Default::default() };
        let at = |mesh: &Mesh| {
            let list = patches(mesh);
            let scene = Scene::new(&[mesh]);
            view_factor_matrix_sparse(&scene, &list, &AreaParams::default(), &options, &Silent).unwrap()
        };
        let (a, b) = (at(&near), at(&far));
        assert_eq!(a.indices, b.indices);
        let worst = a.values.iter().zip(&b.values).map(|(x, y)| (x - y).abs() / x).fold(0.0, f64::max);
        // The box's corners are multiples of 0.5 m, so that adding the offset is exact and the far
        // mesh is the near one moved. It is computed moved back by its centre, exactly
        // (Sterbenz): the same box up to the rounding of its patches' centroids, so every entry
        // agrees to the last digits, whatever the tolerance. (Computed at 4.5e6 m, the Gauss
        // rules' points would carry 1e-9 m of rounding.) Real projected data, rounded to
        // centimetres, is a slightly different mesh from any copy at the origin.
        assert!(worst < 1e-13, "at {tolerance}: {worst:.2e}");
        for s in &b.row_sums {
            assert!((s - 1.0).abs() < 1e-7_f64.max(2.0 * tolerance), "{s}");
        }
    }
}
