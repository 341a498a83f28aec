//! Meshes of the closed-form cases, shared by the tests of the point methods.

use super::closed_form;
use crate::geometry::DVec3;
use crate::mesh::NO_MATERIAL;
use crate::{Mesh, MeshBuilder, Scene};

/// A mesh of one polygon per entry of `polygons` (corners counter-clockwise about the front).
pub fn mesh_of(polygons: &[Vec<DVec3>]) -> Mesh {
    let mut b = MeshBuilder::new("test");
    for poly in polygons {
        let corners: Vec<u32> = poly.iter().map(|&p| b.add_vertex(p)).collect();
        b.add_polygon(&corners, NO_MATERIAL).unwrap();
    }
    b.finish()
}

/// A regular `sides`-gon of circumradius `radius` centred on the z axis at height `height`, as a fan
/// of `sides` triangles about its centre, facing down (−z) when `facing_down`.
pub fn disk(height: f64, radius: f64, sides: usize, facing_down: bool) -> Mesh {
    let rim = closed_form::regular_polygon(DVec3::new(0.0, 0.0, height), radius, sides);
    let centre = DVec3::new(0.0, 0.0, height);
    let fans: Vec<Vec<DVec3>> = (0..sides)
        .map(|k| {
            let (a, b) = (rim[k], rim[(k + 1) % sides]);
            if facing_down {
                vec![centre, b, a]
            } else {
                vec![centre, a, b]
            }
        })
        .collect();
    mesh_of(&fans)
}

/// The exact factor from the origin (normal +z) to [`disk`] facing down (Lambert's formula).
pub fn disk_exact(height: f64, radius: f64, sides: usize) -> f64 {
    let mut rim = closed_form::regular_polygon(DVec3::new(0.0, 0.0, height), radius, sides);
    rim.reverse();
    closed_form::polygon(DVec3::ZERO, DVec3::Z, &rim)
}

/// The rectangle [x0, x1] × [y0, y1] at height z, cut into `cells` × `cells` squares of two
/// triangles each, facing down when `facing_down`.
pub fn rectangle(x0: f64, y0: f64, x1: f64, y1: f64, z: f64, cells: usize, facing_down: bool) -> Mesh {
    let at = |i: usize, j: usize| {
        DVec3::new(x0 + (x1 - x0) * i as f64 / cells as f64, y0 + (y1 - y0) * j as f64 / cells as f64, z)
    };
    let mut quads = Vec::new();
    for j in 0..cells {
        for i in 0..cells {
            let q = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
            quads.push(if facing_down { vec![q[0], q[3], q[2]] } else { vec![q[0], q[1], q[2]] });
            quads.push(if facing_down { vec![q[0], q[2], q[1]] } else { vec![q[0], q[2], q[3]] });
        }
    }
    mesh_of(&quads)
}

/// The box [min, max] with every face facing inwards, each face cut into `cells` × `cells` squares
/// of two triangles.
pub fn inward_box(min: DVec3, max: DVec3, cells: usize) -> Mesh {
    let mut polygons = Vec::new();
    let corner = |bits: [bool; 3]| {
        DVec3::new(
            if bits[0] { max.x } else { min.x },
            if bits[1] { max.y } else { min.y },
            if bits[2] { max.z } else { min.z },
        )
    };
    // Each face: an origin corner and two edge vectors whose cross product points inwards.
    for axis in 0..3 {
        for high in [false, true] {
            let (a1, a2) = ((axis + 1) % 3, (axis + 2) % 3);
            let mut o = [false; 3];
            o[axis] = high;
            let origin = corner(o);
            let mut e1 = DVec3::ZERO;
            e1[a1] = max[a1] - min[a1];
            let mut e2 = DVec3::ZERO;
            e2[a2] = max[a2] - min[a2];
            // e1 × e2 points along +axis: inwards on the low face, outwards on the high one.
            let (e1, e2) = if high { (e2, e1) } else { (e1, e2) };
            let at = |i: usize, j: usize| origin + e1 * (i as f64 / cells as f64) + e2 * (j as f64 / cells as f64);
            for j in 0..cells {
                for i in 0..cells {
                    polygons.push(vec![at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
                    polygons.push(vec![at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
                }
            }
        }
    }
    mesh_of(&polygons)
}

/// The scene of `meshes`.
pub fn scene(meshes: &[&Mesh]) -> Scene {
    Scene::new(meshes)
}

/// Sum of the factors a method reports per mesh of `scene` from `point` with `normal`.
pub fn factors_per_mesh(
    method: &mut dyn super::PointFormFactor,
    scene: &Scene,
    point: DVec3,
    normal: DVec3,
) -> Vec<f64> {
    let mut per_mesh = vec![0.0; scene.mesh_start.len() - 1];
    method.point_factors(scene, point, normal, &mut |t, f| per_mesh[scene.triangle_mesh[t as usize] as usize] += f);
    per_mesh
}

/// The unit cube [0, 1]³, one quadrilateral a face, facing inward.
pub fn inward_cube() -> Mesh {
    let mut b = MeshBuilder::new("cube");
    for z in [0.0, 1.0] {
        for y in [0.0, 1.0] {
            for x in [0.0, 1.0] {
                b.add_vertex(DVec3::new(x, y, z));
            }
        }
    }
    // Outward-CCW faces of the cube, reversed to face inward.
    let faces = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    for f in faces {
        let mut f = f.to_vec();
        f.reverse();
        b.add_polygon(&f, NO_MATERIAL).unwrap();
    }
    b.finish()
}
