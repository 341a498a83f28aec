//! Patches: the elements of a radiosity or view-factor computation. A patch is one planar face
//! of a mesh (a triangle, or a quad or polygon kept whole) or a piece of one after subdivision.

use crate::geometry::{newell_normal, DVec3};
use crate::mesh::{Mesh, MeshBuilder};
use crate::{Error, Result};

/// One patch.
#[derive(Clone, Debug)]
pub struct Patch {
    /// Boundary loops whose union is the patch, counter-clockwise about `normal`: one loop for a
    /// planar face, or its triangles when the face is not planar or not a simple loop.
    pub polygons: Vec<Vec<DVec3>>,
    /// The triangles of the patch (corners, counter-clockwise), each convex.
    pub triangles: Vec<[DVec3; 3]>,
    /// Indices of those triangles in the mesh the patch was made from.
    pub triangle_indices: Vec<u32>,
    /// Area, m².
    pub area: f64,
    /// Unit front normal (area-weighted mean of the triangles').
    pub normal: DVec3,
    /// Area centroid, m.
    pub centroid: DVec3,
    /// The object (surface) of the source mesh it came from.
    pub surface: u32,
    /// Whether all its triangles lie in one plane.
    pub planar: bool,
}

impl Patch {
    /// The patch moved by `offset`, m (area and normal kept: a translation changes neither).
    pub fn moved(&self, offset: DVec3) -> Patch {
        Patch {
            polygons: self.polygons.iter().map(|l| l.iter().map(|&p| p + offset).collect()).collect(),
            triangles: self.triangles.iter().map(|t| t.map(|p| p + offset)).collect(),
            triangle_indices: self.triangle_indices.clone(),
            area: self.area,
            normal: self.normal,
            centroid: self.centroid + offset,
            surface: self.surface,
            planar: self.planar,
        }
    }
}

/// Subdivides every face of `mesh` so that no patch edge is longer than `max_edge` (m): planar
/// quads become grids of quads, other faces uniform grids of triangles (k² sub-triangles of a
/// triangle with k = ⌈longest edge / max_edge⌉), all well shaped. Faces of the result are patches.
pub fn subdivide(mesh: &Mesh, max_edge: f64) -> Result<Mesh> {
    let count = subdivided_patch_count(mesh, max_edge)?;
    if count > MAX_PATCHES {
        return Err(Error::InvalidParameter(format!(
            "patch size {max_edge} m would cut {} into {count} patches (at most {MAX_PATCHES}); choose a larger patch size",
            mesh.name
        )));
    }
    let mut b = MeshBuilder::new(mesh.name.clone());
    for o in &mesh.objects {
        b.begin_object(o.name.clone());
    }
    for m in &mesh.materials {
        b.add_material(m.name.clone(), m.diffuse);
    }
    for face in faces(mesh) {
        let first = face.start;
        let object = mesh.triangle_object[first];
        let material = mesh.triangle_material[first];
        b.set_object(object);
        if let Some(p) = convex_planar_quad(mesh, face.clone()) {
            let (ku, kv) = quad_cells(&p, max_edge);
            // Bilinear grid of (ku + 1) × (kv + 1) points.
            let mut idx = Vec::with_capacity((ku + 1) * (kv + 1));
            for j in 0..=kv {
                let t = j as f64 / kv as f64;
                for i in 0..=ku {
                    let s = i as f64 / ku as f64;
                    let point = p[0] * ((1.0 - s) * (1.0 - t))
                        + p[1] * (s * (1.0 - t))
                        + p[2] * (s * t)
                        + p[3] * ((1.0 - s) * t);
                    idx.push(b.add_vertex(point));
                }
            }
            for j in 0..kv {
                for i in 0..ku {
                    let c = |di: usize, dj: usize| idx[(j + dj) * (ku + 1) + i + di];
                    b.add_polygon(&[c(0, 0), c(1, 0), c(1, 1), c(0, 1)], material).expect("indices in range");
                }
            }
            continue;
        }
        for t in face {
            let [a, bb, c] = mesh.triangle(t);
            let longest = (bb - a).length().max((c - bb).length()).max((a - c).length());
            let k = (longest / max_edge).ceil().max(1.0) as usize;
            // Points (i, j) with i + j ≤ k at a + (i (b − a) + j (c − a)) / k.
            let mut idx = Vec::with_capacity((k + 1) * (k + 2) / 2);
            for j in 0..=k {
                for i in 0..=k - j {
                    idx.push(b.add_vertex(a + ((bb - a) * i as f64 + (c - a) * j as f64) / k as f64));
                }
            }
            // Row j starts at Σ_{r<j} (k + 1 − r) = j (k + 1) − j (j − 1) / 2.
            let at = |i: usize, j: usize| idx[j * (k + 1) - j * j.saturating_sub(1) / 2 + i];
            for j in 0..k {
                for i in 0..k - j {
                    b.add_polygon(&[at(i, j), at(i + 1, j), at(i, j + 1)], material).expect("indices in range");
                    if i + j + 1 < k {
                        b.add_polygon(&[at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)], material)
                            .expect("indices in range");
                    }
                }
            }
        }
    }
    Ok(b.finish())
}

/// Most patches [`subdivide`] makes; beyond it, it refuses (memory is bounded by the input).
pub const MAX_PATCHES: usize = 20_000_000;

/// How many patches [`subdivide`] would make of `mesh` with `max_edge` (m), without making them.
pub fn subdivided_patch_count(mesh: &Mesh, max_edge: f64) -> Result<usize> {
    if !(max_edge > 0.0 && max_edge.is_finite()) {
        return Err(Error::InvalidParameter(format!("patch size must be a positive length in metres, got {max_edge}")));
    }
    let mut count = 0f64;
    for face in faces(mesh) {
        if let Some(p) = convex_planar_quad(mesh, face.clone()) {
            let (ku, kv) = quad_cells_f64(&p, max_edge);
            count += ku * kv;
            continue;
        }
        for t in face {
            let [a, b, c] = mesh.triangle(t);
            let longest = (b - a).length().max((c - b).length()).max((a - c).length());
            let k = (longest / max_edge).ceil().max(1.0);
            count += k * k;
        }
    }
    Ok(if count > usize::MAX as f64 / 2.0 { usize::MAX } else { count as usize })
}

/// The corners of a face that is one planar, strictly convex quadrilateral.
fn convex_planar_quad(mesh: &Mesh, face: std::ops::Range<usize>) -> Option<Vec<DVec3>> {
    let l = boundary_loop(mesh, face.clone())?;
    if l.len() != 4 || !is_planar(mesh, face) {
        return None;
    }
    let p: Vec<DVec3> = l.iter().map(|&i| mesh.vertices[i as usize]).collect();
    let n = newell_normal(&p);
    let convex = (0..4).all(|i| (p[(i + 1) % 4] - p[i]).cross(p[(i + 2) % 4] - p[(i + 1) % 4]).dot(n) > 0.0);
    convex.then_some(p)
}

fn quad_cells_f64(p: &[DVec3], max_edge: f64) -> (f64, f64) {
    let ku = ((p[1] - p[0]).length().max((p[2] - p[3]).length()) / max_edge).ceil().max(1.0);
    let kv = ((p[3] - p[0]).length().max((p[2] - p[1]).length()) / max_edge).ceil().max(1.0);
    (ku, kv)
}

fn quad_cells(p: &[DVec3], max_edge: f64) -> (usize, usize) {
    let (ku, kv) = quad_cells_f64(p, max_edge);
    (ku as usize, kv as usize)
}

/// The triangle ranges of each face (consecutive triangles sharing `triangle_face`).
pub fn faces(mesh: &Mesh) -> Vec<std::ops::Range<usize>> {
    let mut out = Vec::new();
    let mut start = 0;
    for t in 1..=mesh.len() {
        if t == mesh.len() || mesh.triangle_face[t] != mesh.triangle_face[start] {
            out.push(start..t);
            start = t;
        }
    }
    out
}

fn is_planar(mesh: &Mesh, face: std::ops::Range<usize>) -> bool {
    let first = mesh.triangle(face.start);
    let n = (first[1] - first[0]).cross(first[2] - first[0]).normalize_or_zero();
    let scale = (first[1] - first[0]).length().max((first[2] - first[0]).length());
    face.into_iter().all(|t| {
        let c = mesh.triangle(t);
        let nt = (c[1] - c[0]).cross(c[2] - c[0]).normalize_or_zero();
        nt.dot(n) > 1.0 - 1e-10 && c.iter().all(|p| (n.dot(*p - first[0])).abs() <= 1e-9 * scale)
    })
}

/// The single boundary loop (vertex indices, in the triangles' winding) of a face, if its
/// triangles form a simple disk; `None` otherwise.
fn boundary_loop(mesh: &Mesh, face: std::ops::Range<usize>) -> Option<Vec<u32>> {
    if face.len() == 1 {
        return Some(mesh.triangles[face.start].to_vec());
    }
    let mut edges: Vec<(u32, u32)> = Vec::new();
    for t in face {
        let [a, b, c] = mesh.triangles[t];
        for (p, q) in [(a, b), (b, c), (c, a)] {
            if let Some(k) = edges.iter().position(|&(x, y)| x == q && y == p) {
                edges.swap_remove(k);
            } else {
                edges.push((p, q));
            }
        }
    }
    let start = edges.first()?.0;
    let mut loop_ = vec![start];
    let mut cur = edges[0].1;
    let mut used = 1;
    while cur != start {
        let next = edges.iter().filter(|e| e.0 == cur).map(|e| e.1).collect::<Vec<_>>();
        if next.len() != 1 {
            return None;
        }
        loop_.push(cur);
        cur = next[0];
        used += 1;
        if used > edges.len() {
            return None;
        }
    }
    (used == edges.len()).then_some(loop_)
}

/// The patches of a mesh: one per face (see [`subdivide`] to refine first).
pub fn patches(mesh: &Mesh) -> Vec<Patch> {
    let mut out = Vec::new();
    for face in faces(mesh) {
        let planar = is_planar(mesh, face.clone());
        let loop_ = if planar { boundary_loop(mesh, face.clone()) } else { None };
        match loop_ {
            Some(l) => out.push(make_patch(
                mesh,
                face.clone(),
                vec![l.iter().map(|&i| mesh.vertices[i as usize]).collect()],
                true,
            )),
            None if planar => {
                let polys = face.clone().map(|t| mesh.triangle(t).to_vec()).collect();
                out.push(make_patch(mesh, face.clone(), polys, true));
            }
            // A non-planar face: each triangle its own patch.
            None => {
                for t in face {
                    out.push(make_patch(mesh, t..t + 1, vec![mesh.triangle(t).to_vec()], true));
                }
            }
        }
    }
    out
}

/// Corners of `patches` on a lattice of a billionth of their extent, with the patches at each.
fn patches_at_corners(patches: &[Patch]) -> rustc_hash::FxHashMap<[i64; 3], Vec<u32>> {
    let bounds = crate::geometry::Aabb::from_points(patches.iter().flat_map(|p| p.polygons.iter().flatten().copied()));
    let step = crate::geometry::length_tolerance(&bounds, 1e-9);
    let mut at: rustc_hash::FxHashMap<[i64; 3], Vec<u32>> = rustc_hash::FxHashMap::default();
    for (k, p) in patches.iter().enumerate() {
        for v in p.polygons.iter().flatten() {
            let key = [(v.x / step).round() as i64, (v.y / step).round() as i64, (v.z / step).round() as i64];
            let list = at.entry(key).or_default();
            if list.last() != Some(&(k as u32)) {
                list.push(k as u32);
            }
        }
    }
    at
}

/// Pairs of patches (i < j) that share a corner without lying in one plane: the pairs whose
/// view factor the sampling methods get worst (a pixel grid or rays seen edge-on), and the
/// analytic method exactly.
pub fn touching_pairs(patches: &[Patch]) -> Vec<(u32, u32)> {
    let mut pairs = rustc_hash::FxHashSet::default();
    for list in patches_at_corners(patches).values() {
        for (x, &a) in list.iter().enumerate() {
            for &b in &list[x + 1..] {
                if patches[a as usize].normal.dot(patches[b as usize].normal).abs() < 1.0 - 1e-9 {
                    pairs.insert((a.min(b), a.max(b)));
                }
            }
        }
    }
    let mut out: Vec<(u32, u32)> = pairs.into_iter().collect();
    out.sort_unstable();
    out
}

/// Pairs of patches (i < j) with the same centroid, area and facing (to a billionth of the
/// scene's extent): a surface given twice, which an enclosure counts twice.
pub fn duplicate_patches(patches: &[Patch]) -> Vec<(u32, u32)> {
    let bounds = crate::geometry::Aabb::from_points(patches.iter().flat_map(|p| p.polygons.iter().flatten().copied()));
    let step = crate::geometry::length_tolerance(&bounds, 1e-9);
    let mut seen: rustc_hash::FxHashMap<[i64; 7], u32> = rustc_hash::FxHashMap::default();
    let mut out = Vec::new();
    for (i, p) in patches.iter().enumerate() {
        let (c, n) = (p.centroid / step, p.normal * 1e6);
        let key = [c.x, c.y, c.z, n.x, n.y, n.z, p.area / (step * step) * 1e-9].map(|v| v.round() as i64);
        match seen.entry(key) {
            std::collections::hash_map::Entry::Occupied(e) => out.push((*e.get(), i as u32)),
            std::collections::hash_map::Entry::Vacant(e) => {
                e.insert(i as u32);
            }
        }
    }
    out
}

fn make_patch(mesh: &Mesh, face: std::ops::Range<usize>, polygons: Vec<Vec<DVec3>>, planar: bool) -> Patch {
    let triangles: Vec<[DVec3; 3]> = face.clone().map(|t| mesh.triangle(t)).collect();
    let mut area = 0.0;
    let mut centroid = DVec3::ZERO;
    let mut normal = DVec3::ZERO;
    for &[a, b, c] in &triangles {
        let cr = (b - a).cross(c - a);
        let ta = 0.5 * cr.length();
        area += ta;
        centroid += (a + b + c) / 3.0 * ta;
        normal += cr;
    }
    let normal =
        if polygons.len() == 1 { newell_normal(&polygons[0]).normalize_or_zero() } else { normal.normalize_or_zero() };
    Patch {
        polygons,
        triangles,
        triangle_indices: face.clone().map(|t| t as u32).collect(),
        area,
        normal,
        centroid: if area > 0.0 { centroid / area } else { DVec3::ZERO },
        surface: mesh.triangle_object[face.start],
        planar,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::NO_MATERIAL;

    fn unit_quad() -> Mesh {
        let mut b = MeshBuilder::new("quad");
        for p in [DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y] {
            b.add_vertex(p);
        }
        b.add_polygon(&[0, 1, 2, 3], NO_MATERIAL).unwrap();
        b.finish()
    }

    #[test]
    fn a_quad_face_is_one_patch_with_its_boundary() {
        let p = patches(&unit_quad());
        assert_eq!(p.len(), 1);
        assert_eq!(p[0].polygons.len(), 1);
        assert_eq!(p[0].polygons[0].len(), 4);
        assert!((p[0].area - 1.0).abs() < 1e-15);
        assert!((p[0].normal - DVec3::Z).length() < 1e-15);
        assert!((p[0].centroid - DVec3::new(0.5, 0.5, 0.0)).length() < 1e-15);
    }

    #[test]
    fn subdivision_respects_the_edge_length_and_keeps_area() {
        let q = subdivide(&unit_quad(), 0.3).unwrap();
        let p = patches(&q);
        assert_eq!(p.len(), 16);
        assert!((p.iter().map(|p| p.area).sum::<f64>() - 1.0).abs() < 1e-14);
        // A lone triangle of longest edge √2 with patch size 0.3: k = 5, 25 sub-triangles.
        let mut b = MeshBuilder::new("tri");
        for v in [DVec3::ZERO, DVec3::X, DVec3::Y] {
            b.add_vertex(v);
        }
        b.add_polygon(&[0, 1, 2], NO_MATERIAL).unwrap();
        let t = subdivide(&b.finish(), 0.3).unwrap();
        t.check().unwrap();
        let p = patches(&t);
        assert_eq!(p.len(), 25);
        assert!((p.iter().map(|p| p.area).sum::<f64>() - 0.5).abs() < 1e-14);
        for patch in &p {
            assert!((patch.area - 0.02).abs() < 1e-14);
            for tri in &patch.triangles {
                for e in 0..3 {
                    assert!((tri[e] - tri[(e + 1) % 3]).length() <= 0.3 + 1e-12);
                }
                assert!(((tri[1] - tri[0]).cross(tri[2] - tri[0])).z > 0.0, "winding kept");
            }
        }
        assert!(subdivide(&t, 0.0).is_err());
    }

    #[test]
    fn a_non_convex_quad_is_cut_as_triangles_and_keeps_its_area() {
        let mut b = MeshBuilder::new("dart");
        for p in [DVec3::ZERO, DVec3::new(2.0, 0.0, 0.0), DVec3::new(0.6, 0.6, 0.0), DVec3::new(0.0, 2.0, 0.0)] {
            b.add_vertex(p);
        }
        b.add_polygon(&[0, 1, 2, 3], NO_MATERIAL).unwrap();
        let p = patches(&subdivide(&b.finish(), 0.25).unwrap());
        assert!((p.iter().map(|p| p.area).sum::<f64>() - 1.2).abs() < 1e-12);
        assert!(p.iter().all(|p| p.normal.z > 0.99), "every patch faces +z");
    }

    #[test]
    fn a_patch_size_that_would_exhaust_memory_is_refused_before_any_allocation() {
        let err = subdivide(&unit_quad(), 1e-5).unwrap_err().to_string();
        assert!(err.contains("10000000000 patches"), "{err}");
        assert_eq!(subdivided_patch_count(&unit_quad(), 0.3).unwrap(), 16);
    }
}
