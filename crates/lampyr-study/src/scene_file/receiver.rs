//! Receivers: grids of cells on a rectangle, meshes, and inward-facing spheres, as measuring points
//! with normals and the area each stands for.

use super::locate::Context;
use super::raw::RawReceiver;
use super::setup::DEFAULT_RECEIVER_SUBDIVISIONS;
use super::setup::{GridShape, ReceiverKind, ReceiverSetup, Requirement};
use super::surface::place_shape;
use lampyr::geometry::{triangle_area, triangle_cross, DMat4, DVec3};
use lampyr::lighting::Quantity;
use lampyr::primitives::geodesic_sphere;
use lampyr::{Mesh, Result};

/// Most measuring points one receiver may have.
pub const MAX_RECEIVER_POINTS: usize = 10_000_000;

/// Largest grid spacing for a calculation area whose longer side is `d_m` (m), m: the rule of
/// EN 12464-1 (2011, 2021), p = 0.2 × 5^log10(d). A 1 m area gets 0.2 m, a 10 m area 1 m.
pub fn grid_spacing_m(d_m: f64) -> f64 {
    0.2 * 5f64.powf(d_m.log10())
}

/// Cells of at most `spacing` (m) along a side of `length` (m): ⌈length / spacing⌉, at least 1
/// (a quotient within rounding of a whole number counts as that number).
fn cells_along(length: f64, spacing: f64) -> usize {
    let n = length / spacing;
    let n = if (n - n.round()).abs() <= 1e-9 * n.round().max(1.0) { n.round() } else { n.ceil() };
    (n as usize).max(1)
}

/// The number of cells along each side of a `size` (m) grid: `cells` as given, cells of at most
/// `spacing` (m), or, with neither, cells of at most the EN 12464-1 spacing of the longer side
/// ([`grid_spacing_m`]).
pub(crate) fn grid_cells(size: [f64; 2], cells: Option<[usize; 2]>, spacing: Option<f64>) -> [usize; 2] {
    if let Some(cells) = cells {
        return cells;
    }
    let spacing = spacing.unwrap_or_else(|| grid_spacing_m(size[0].max(size[1])));
    size.map(|side| cells_along(side, spacing))
}

/// The unit normal, u axis and v axis = normal × u of a grid: the normal as given (default +z); u
/// the given axis projected onto the plane, by default +x projected onto it (+y if the normal lies
/// along x). The message says what is wrong.
pub(crate) fn grid_frame(
    normal: Option<[f64; 3]>,
    u_axis: Option<[f64; 3]>,
) -> std::result::Result<(DVec3, DVec3, DVec3), String> {
    let normal = normal.map_or(DVec3::Z, DVec3::from_array);
    let length = normal.length();
    if !(length > 1e-12 && length.is_finite()) {
        return Err(format!("must be a non-zero direction, got {:?}", normal.to_array()));
    }
    let normal = normal / length;
    let project = |u: DVec3| u - u.dot(normal) * normal;
    let u = match u_axis {
        Some(u) => {
            let u = DVec3::from_array(u);
            let in_plane = project(u);
            let in_plane_length = in_plane.length();
            if in_plane_length.is_nan() || in_plane_length <= 1e-9 * u.length() {
                return Err(format!("must not be zero or parallel to the normal, got {:?}", u.to_array()));
            }
            in_plane.normalize()
        }
        None => {
            let x = project(DVec3::X);
            if x.length() > 1e-6 {
                x.normalize()
            } else {
                project(DVec3::Y).normalize()
            }
        }
    };
    Ok((normal, u, normal.cross(u)))
}

/// A grid receiver: the centres of `shape`'s cells, point `i + nx j`, each standing for one cell's
/// area `size_m[0] size_m[1] / (nx ny)`, all with the grid's normal.
pub(crate) fn grid_receiver(name: &str, shape: GridShape, occludes: bool) -> ReceiverSetup {
    let GridShape { nx, ny, centre, u_axis, v_axis, size_m } = shape;
    let mut points = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let u = ((i as f64 + 0.5) / nx as f64 - 0.5) * size_m[0];
            let v = ((j as f64 + 0.5) / ny as f64 - 0.5) * size_m[1];
            points.push(centre + u * u_axis + v * v_axis);
        }
    }
    let cell_area = size_m[0] * size_m[1] / (nx * ny) as f64;
    ReceiverSetup {
        name: name.to_string(),
        kind: ReceiverKind::Grid,
        normals: vec![shape.normal(); points.len()],
        areas: vec![cell_area; points.len()],
        points,
        grid: Some(shape),
        mesh: None,
        occludes,
        quantity: Quantity::Planar,
        requirement: None,
    }
}

/// Each triangle's centroid (m), unit front normal and area (m²), in triangle order.
fn triangle_points(mesh: &Mesh) -> (Vec<DVec3>, Vec<DVec3>, Vec<f64>) {
    let corners = mesh.triangle_corners();
    let points = corners.iter().map(|[a, b, c]| (*a + *b + *c) / 3.0).collect();
    let normals = corners.iter().map(|&[a, b, c]| triangle_cross(a, b, c).normalize_or_zero()).collect();
    let areas = corners.iter().map(|&[a, b, c]| triangle_area(a, b, c)).collect();
    (points, normals, areas)
}

/// A receiver measured on the front sides of `mesh`'s triangles.
pub(crate) fn mesh_receiver(name: &str, kind: ReceiverKind, mesh: Mesh, occludes: bool) -> ReceiverSetup {
    let (points, normals, areas) = triangle_points(&mesh);
    let quantity = Quantity::Planar;
    ReceiverSetup {
        name: name.to_string(),
        kind,
        points,
        normals,
        areas,
        grid: None,
        mesh: Some(mesh),
        occludes,
        quantity,
        requirement: None,
    }
}

/// A geodesic sphere of `radius` (m) around `centre` with `subdivisions` of the icosahedron's
/// edges (20 · subdivisions² triangles), facing inward.
pub(crate) fn sphere_receiver(
    name: &str,
    centre: DVec3,
    radius: f64,
    subdivisions: usize,
    occludes: bool,
) -> Result<ReceiverSetup> {
    let mut mesh = geodesic_sphere(radius, subdivisions)?;
    mesh.flip();
    mesh.transform(DMat4::from_translation(centre));
    mesh.name = name.to_string();
    Ok(mesh_receiver(name, ReceiverKind::Sphere, mesh, occludes))
}

/// What a receiver's points measure (`quantity`, `facing`), checked.
pub(crate) fn receiver_quantity(r: &RawReceiver, key: &str, cx: &Context) -> Result<Quantity> {
    if let Some(f) = r.facing {
        if let Some(i) = f.iter().position(|v| !v.is_finite()) {
            return Err(cx.error(&format!("{key}.facing[{i}]"), format!("must be a finite number, got {}", f[i])));
        }
    }
    let name = r.quantity.as_deref().unwrap_or("planar");
    Quantity::new(name, r.facing.map(lampyr::geometry::DVec3::from_array)).map_err(|m| {
        let at = if m.contains("facing") { "facing" } else { "quantity" };
        cx.error(&format!("{key}.{at}"), m)
    })
}

/// The receiver's `requirement`, checked: a positive, finite maintained illuminance in the study's
/// unit (`maintained_lx`, or `maintained_w_m2` where the study is radiometric) and a uniformity in
/// (0, 1].
pub(crate) fn receiver_requirement(
    r: &RawReceiver,
    key: &str,
    cx: &Context,
    radiometric: bool,
) -> Result<Option<Requirement>> {
    let Some(raw) = &r.requirement else { return Ok(None) };
    let key = format!("{key}.requirement");
    let (wanted, other) =
        if radiometric { ("maintained_w_m2", "maintained_lx") } else { ("maintained_lx", "maintained_w_m2") };
    let (given, wrong) =
        if radiometric { (raw.maintained_w_m2, raw.maintained_lx) } else { (raw.maintained_lx, raw.maintained_w_m2) };
    if wrong.is_some() {
        let study = if radiometric { "a radiometric study (its emitters give watts)" } else { "a photometric study" };
        return Err(cx.error(&format!("{key}.{other}"), format!("does not apply to {study}: use {wanted}")));
    }
    if let Some(v) = given {
        if !(v.is_finite() && v > 0.0) {
            return Err(cx.error(&format!("{key}.{wanted}"), format!("must be a positive number, got {v}")));
        }
    }
    if let Some(v) = raw.uniformity {
        if !(v > 0.0 && v <= 1.0) {
            return Err(
                cx.error(&format!("{key}.uniformity"), format!("must lie in (0, 1] (U0 = Emin / Emean), got {v}"))
            );
        }
    }
    if given.is_none() && raw.uniformity.is_none() {
        return Err(cx.error(&key, format!("asks for nothing: give {wanted}, uniformity or both")));
    }
    Ok(Some(Requirement { maintained: given, uniformity: raw.uniformity }))
}

/// Builds a checked receiver.
pub(crate) fn build_receiver(r: &RawReceiver, key: &str, cx: &Context, radiometric: bool) -> Result<ReceiverSetup> {
    let mut receiver = build_receiver_shape(r, key, cx)?;
    receiver.requirement = receiver_requirement(r, key, cx, radiometric)?;
    Ok(receiver)
}

/// Builds a checked receiver's points.
fn build_receiver_shape(r: &RawReceiver, key: &str, cx: &Context) -> Result<ReceiverSetup> {
    let centre = r.centre_m.map_or(DVec3::ZERO, DVec3::from_array);
    let occludes = r.occludes.unwrap_or(r.kind == ReceiverKind::Mesh);
    match r.kind {
        ReceiverKind::Grid => {
            let size_m = r.size_m.ok_or_else(|| cx.error(key, "a grid receiver needs size_m"))?;
            let (_, u_axis, v_axis) =
                grid_frame(r.normal, r.u_axis).map_err(|m| cx.error(&format!("{key}.normal"), m))?;
            let [nx, ny] = grid_cells(size_m, r.cells, r.spacing_m);
            let mut grid = grid_receiver(&r.name, GridShape { nx, ny, centre, u_axis, v_axis, size_m }, occludes);
            grid.quantity = receiver_quantity(r, key, cx)?;
            Ok(grid)
        }
        ReceiverKind::Mesh => {
            let (mesh, _) = place_shape(r.shape(), key, cx)?;
            Ok(mesh_receiver(&r.name, ReceiverKind::Mesh, mesh, occludes))
        }
        ReceiverKind::Sphere => {
            let radius = r.radius_m.ok_or_else(|| cx.error(key, "a sphere receiver needs radius_m"))?;
            let subdivisions = r.subdivisions.unwrap_or(DEFAULT_RECEIVER_SUBDIVISIONS);
            sphere_receiver(&r.name, centre, radius, subdivisions, occludes).map_err(|e| cx.error(key, e.to_string()))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn en_12464_spacing_follows_its_formula() {
        assert!((grid_spacing_m(10.0) - 1.0).abs() < 1e-12);
        assert!((grid_spacing_m(1.0) - 0.2).abs() < 1e-12);
        assert!((grid_spacing_m(100.0) - 5.0).abs() < 1e-12);
        // A 2 m side: p = 0.2 × 5^0.30103 = 0.325 m, so ⌈2 / 0.325⌉ = 7 cells.
        assert!((grid_spacing_m(2.0) - 0.2 * 5f64.powf(2f64.log10())).abs() < 1e-15);
        assert_eq!(grid_cells([2.0, 1.0], None, None), [7, 4]);
        assert_eq!(grid_cells([2.0, 1.0], None, Some(0.04)), [50, 25]);
        assert_eq!(grid_cells([2.0, 1.0], Some([3, 5]), None), [3, 5]);
        assert_eq!(cells_along(0.3, 0.1), 3);
        assert_eq!(cells_along(0.31, 0.1), 4);
    }

    #[test]
    fn grid_frames_are_right_handed_and_in_plane() {
        let (n, u, v) = grid_frame(None, None).unwrap();
        assert_eq!((n, u, v), (DVec3::Z, DVec3::X, DVec3::Y));
        let (n, u, v) = grid_frame(Some([2.0, 0.0, 0.0]), None).unwrap();
        assert_eq!((n, u), (DVec3::X, DVec3::Y));
        assert!((v - DVec3::Z).length() < 1e-15);
        let (n, u, v) = grid_frame(Some([0.0, -1.0, 1.0]), Some([1.0, 1.0, 0.0])).unwrap();
        assert!(n.dot(u).abs() < 1e-15 && (u.cross(v) - n).length() < 1e-15 && (u.length() - 1.0).abs() < 1e-15);
        assert!(grid_frame(Some([0.0; 3]), None).is_err());
        assert!(grid_frame(None, Some([0.0, 0.0, 3.0])).is_err());
    }

    #[test]
    fn grid_points_are_cell_centres_whose_areas_sum_to_the_rectangle() {
        let (_, u_axis, v_axis) = grid_frame(Some([1.0, 0.0, 0.0]), Some([0.0, 0.0, 1.0])).unwrap();
        let centre = DVec3::new(3.0, 1.0, 1.5);
        let shape = GridShape { nx: 4, ny: 3, centre, u_axis, v_axis, size_m: [2.0, 1.5] };
        let g = grid_receiver("wall", shape, false);
        assert_eq!(g.points.len(), 12);
        assert!((g.area_m2() - 3.0).abs() < 1e-12);
        assert!(g.normals.iter().all(|n| (*n - DVec3::X).length() < 1e-15));
        // u along +z, v = x × z = −y. Point i + nx j: first cell at the (−u, −v) corner.
        assert_eq!(u_axis, DVec3::Z);
        assert!((v_axis + DVec3::Y).length() < 1e-15);
        let expect = |i: f64, j: f64| centre + ((i + 0.5) * 0.5 - 1.0) * DVec3::Z - ((j + 0.5) * 0.5 - 0.75) * DVec3::Y;
        assert!((g.points[0] - expect(0.0, 0.0)).length() < 1e-12);
        assert!((g.points[1 + 4 * 2] - expect(1.0, 2.0)).length() < 1e-12);
        assert!((g.points[0] - DVec3::new(3.0, 1.5, 0.75)).length() < 1e-12);
        let mean = g.points.iter().sum::<DVec3>() / 12.0;
        assert!((mean - centre).length() < 1e-12);
    }

    #[test]
    fn sphere_receiver_faces_inward_and_its_areas_sum_to_the_polyhedron() {
        let centre = DVec3::new(1.0, -2.0, 0.5);
        let s = sphere_receiver("sphere", centre, 2.0, 4, false).unwrap();
        let mesh = s.mesh.as_ref().unwrap();
        assert_eq!(s.points.len(), 20 * 16);
        assert!((s.area_m2() - mesh.area()).abs() < 1e-12 * mesh.area());
        let outward = geodesic_sphere(2.0, 4).unwrap();
        assert!((s.area_m2() - outward.area()).abs() < 1e-12 * outward.area());
        assert!(s.area_m2() < 4.0 * std::f64::consts::PI * 4.0);
        for (p, n) in s.points.iter().zip(&s.normals) {
            let towards_centre = (centre - *p).normalize();
            assert!(n.dot(towards_centre) > 0.99, "{n} at {p}");
            assert!((n.length() - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn a_grid_measures_its_quantity_and_a_bad_one_is_named() {
        use crate::scene_file::SceneFile;
        let source = "[[point_source]]\nname = \"p\"\nposition_m = [0, 0, 3]\nintensity_cd = 100\n";
        let grid =
            |extra: &str| format!("{source}[[receiver]]\nname = \"g\"\nkind = \"grid\"\nsize_m = [1, 1]\n{extra}");
        let scene = SceneFile::parse(&grid("quantity = \"semi-cylindrical\"\nfacing = [0, 2, 5]\n"), "s.toml")
            .unwrap()
            .build()
            .unwrap();
        assert_eq!(scene.receivers[0].quantity, Quantity::SemiCylindrical { facing: DVec3::Y });
        let error = |extra: &str| match SceneFile::parse(&grid(extra), "s.toml").and_then(|f| f.build()) {
            Ok(_) => String::new(),
            Err(e) => e.to_string(),
        };
        assert_eq!(
            error("quantity = \"vertical\"\n"),
            "s.toml:5: receiver[0].facing: the vertical illuminance needs a facing direction"
        );
        assert_eq!(
            error("quantity = \"cylindrical\"\nfacing = [1, 0, 0]\n"),
            "s.toml:10: receiver[0].facing: the cylindrical illuminance takes no facing direction"
        );
        assert!(error("quantity = \"vertical\"\nfacing = [0, 0, 1]\n")
            .contains("receiver[0].facing: the facing direction must be finite and not vertical"));
        assert!(error("quantity = \"horizontal\"\n").contains("receiver[0].quantity: unknown quantity \"horizontal\" (expected planar, vertical, cylindrical, semi-cylindrical)"));
        let sphere = format!(
            "{source}[[receiver]]\nname = \"s\"\nkind = \"sphere\"\nradius_m = 1\nquantity = \"cylindrical\"\n"
        );
        let e = SceneFile::parse(&sphere, "s.toml").and_then(|f| f.build()).unwrap_err().to_string();
        assert!(e.contains("receiver[0].quantity: does not apply to a sphere receiver (only to grid)"), "{e}");
    }
}
