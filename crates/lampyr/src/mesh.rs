//! Triangle meshes: vertices in metres, counter-clockwise triangles (the front side), with the
//! objects and materials of the file they came from.

use crate::geometry::{newell_normal, triangle_area, triangle_cross, Aabb, DMat4, DVec3};
use crate::{Error, Result};

/// A named part of a mesh file (a 3DS object, an OBJ `o`/`g`, a glTF node, ...).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Object {
    pub name: String,
}

/// A material named by a mesh file.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Material {
    pub name: String,
    /// Diffuse colour, linear RGB in [0, 1], where the file gives one.
    pub diffuse: Option<[f32; 3]>,
}

/// Length unit of a mesh file's coordinates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Unit {
    Millimetre,
    Centimetre,
    #[default]
    Metre,
    Inch,
}

impl Unit {
    /// Metres per unit.
    pub fn metres(self) -> f64 {
        match self {
            Unit::Millimetre => 1e-3,
            Unit::Centimetre => 1e-2,
            Unit::Metre => 1.0,
            Unit::Inch => 0.0254,
        }
    }
}

impl std::str::FromStr for Unit {
    type Err = Error;
    fn from_str(s: &str) -> Result<Unit> {
        match s {
            "mm" => Ok(Unit::Millimetre),
            "cm" => Ok(Unit::Centimetre),
            "m" => Ok(Unit::Metre),
            "in" => Ok(Unit::Inch),
            _ => Err(Error::InvalidParameter(format!("unknown unit {s:?} (expected mm, cm, m or in)"))),
        }
    }
}

/// Marks a triangle with no material.
pub const NO_MATERIAL: u32 = u32::MAX;

/// A triangle mesh. Triangles wind counter-clockwise seen from their front side.
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    /// Name of the mesh (the file stem, or the generator's name).
    pub name: String,
    /// Vertex positions, m.
    pub vertices: Vec<DVec3>,
    /// Vertex indices of each triangle, counter-clockwise about its front normal.
    pub triangles: Vec<[u32; 3]>,
    /// For each triangle, the index of the file's polygon (face) it was cut from; triangles of one
    /// polygon are consecutive and share the index.
    pub triangle_face: Vec<u32>,
    /// For each triangle, its index into `objects`.
    pub triangle_object: Vec<u32>,
    /// For each triangle, its index into `materials`, or [`NO_MATERIAL`].
    pub triangle_material: Vec<u32>,
    pub objects: Vec<Object>,
    pub materials: Vec<Material>,
    /// What the reader noticed but could go on with (dropped degenerate triangles, ...).
    pub warnings: Vec<String>,
}

impl Mesh {
    /// Per-vertex means of per-triangle values, weighted by the triangles' areas. Vertices no triangle
    /// uses get 0.
    pub fn vertex_means(&self, triangle_values: &[f64]) -> Vec<f64> {
        let mut sum = vec![0.0; self.vertices.len()];
        let mut weight = vec![0.0; self.vertices.len()];
        for (t, tri) in self.triangles.iter().enumerate() {
            let [a, b, c] = self.triangle(t);
            let area = 0.5 * (b - a).cross(c - a).length();
            for &v in tri {
                sum[v as usize] += area * triangle_values[t];
                weight[v as usize] += area;
            }
        }
        sum.iter().zip(&weight).map(|(s, w)| if *w > 0.0 { s / w } else { 0.0 }).collect()
    }
    /// Number of triangles.
    pub fn len(&self) -> usize {
        self.triangles.len()
    }
    pub fn is_empty(&self) -> bool {
        self.triangles.is_empty()
    }
    /// Corner positions of triangle `t`, m.
    #[inline]
    pub fn triangle(&self, t: usize) -> [DVec3; 3] {
        let [a, b, c] = self.triangles[t];
        [self.vertices[a as usize], self.vertices[b as usize], self.vertices[c as usize]]
    }
    /// All triangles as corner positions, m.
    pub fn triangle_corners(&self) -> Vec<[DVec3; 3]> {
        (0..self.len()).map(|t| self.triangle(t)).collect()
    }
    /// Total area of the front sides, m².
    pub fn area(&self) -> f64 {
        (0..self.len())
            .map(|t| {
                let [a, b, c] = self.triangle(t);
                triangle_area(a, b, c)
            })
            .sum()
    }
    /// Bounding box of the vertices used by triangles, m.
    pub fn bounds(&self) -> Aabb {
        Aabb::from_points(self.triangles.iter().flatten().map(|&i| self.vertices[i as usize]))
    }
    /// Number of polygons (faces) of the source the triangles came from.
    pub fn face_count(&self) -> usize {
        self.triangle_face.last().map_or(0, |&f| f as usize + 1)
    }

    /// Applies an affine transform (positions). A transform with negative determinant (a mirror)
    /// flips the winding so that front sides stay front sides.
    pub fn transform(&mut self, m: DMat4) {
        for v in &mut self.vertices {
            *v = m.transform_point3(*v);
        }
        if m.determinant() < 0.0 {
            for t in &mut self.triangles {
                t.swap(1, 2);
            }
        }
    }
    /// Scales every coordinate by `factor` (for example [`Unit::metres`]).
    pub fn scale(&mut self, factor: f64) {
        for v in &mut self.vertices {
            *v *= factor;
        }
    }
    /// Reverses every triangle's winding: front becomes back.
    pub fn flip(&mut self) {
        for t in &mut self.triangles {
            t.swap(1, 2);
        }
    }

    /// Appends `other`, keeping its objects and materials as separate entries.
    pub fn append(&mut self, other: &Mesh) {
        let v0 = self.vertices.len() as u32;
        let f0 = self.face_count() as u32;
        let o0 = self.objects.len() as u32;
        let m0 = self.materials.len() as u32;
        self.vertices.extend_from_slice(&other.vertices);
        self.triangles.extend(other.triangles.iter().map(|t| t.map(|i| i + v0)));
        self.triangle_face.extend(other.triangle_face.iter().map(|f| f + f0));
        self.triangle_object.extend(other.triangle_object.iter().map(|o| o + o0));
        self.triangle_material
            .extend(other.triangle_material.iter().map(|&m| if m == NO_MATERIAL { m } else { m + m0 }));
        self.objects.extend(other.objects.iter().cloned());
        self.materials.extend(other.materials.iter().cloned());
        self.warnings.extend(other.warnings.iter().cloned());
    }

    /// The sub-mesh of the triangles for which `keep(triangle_index)` holds (vertices compacted).
    pub fn select(&self, keep: impl Fn(usize) -> bool) -> Mesh {
        let mut remap = vec![u32::MAX; self.vertices.len()];
        let mut out = Mesh {
            name: self.name.clone(),
            objects: self.objects.clone(),
            materials: self.materials.clone(),
            ..Default::default()
        };
        let mut last_face = None;
        let mut face = 0u32;
        for t in 0..self.len() {
            if !keep(t) {
                continue;
            }
            let tri = self.triangles[t].map(|i| {
                let r = &mut remap[i as usize];
                if *r == u32::MAX {
                    *r = out.vertices.len() as u32;
                    out.vertices.push(self.vertices[i as usize]);
                }
                *r
            });
            if last_face.is_some() && last_face != Some(self.triangle_face[t]) {
                face += 1;
            }
            last_face = Some(self.triangle_face[t]);
            out.triangles.push(tri);
            out.triangle_face.push(face);
            out.triangle_object.push(self.triangle_object[t]);
            out.triangle_material.push(self.triangle_material[t]);
        }
        out
    }

    /// Checks the invariants every reader and generator must give: finite vertices, indices in
    /// range, per-triangle arrays of equal length, faces numbered from 0 without gaps.
    pub fn check(&self) -> std::result::Result<(), String> {
        let n = self.triangles.len();
        if self.triangle_face.len() != n || self.triangle_object.len() != n || self.triangle_material.len() != n {
            return Err("per-triangle arrays differ in length".into());
        }
        if let Some(i) = self.vertices.iter().position(|v| !v.is_finite()) {
            return Err(format!("vertex {i} is not finite"));
        }
        let nv = self.vertices.len() as u32;
        for (t, tri) in self.triangles.iter().enumerate() {
            if tri.iter().any(|&i| i >= nv) {
                return Err(format!("triangle {t} uses a vertex out of range"));
            }
            if self.triangle_object[t] as usize >= self.objects.len() {
                return Err(format!("triangle {t} names object {} of {}", self.triangle_object[t], self.objects.len()));
            }
            let m = self.triangle_material[t];
            if m != NO_MATERIAL && m as usize >= self.materials.len() {
                return Err(format!("triangle {t} names material {m} of {}", self.materials.len()));
            }
            let f = self.triangle_face[t];
            let prev = if t == 0 { None } else { Some(self.triangle_face[t - 1]) };
            let ok = match prev {
                None => f == 0,
                Some(p) => f == p || f == p + 1,
            };
            if !ok {
                return Err(format!("triangle {t} has face {f} out of sequence"));
            }
        }
        Ok(())
    }
}

/// Why a polygon could not be added.
#[derive(Debug, Clone, PartialEq)]
pub enum PolygonError {
    /// The polygon uses vertex `index` but only `count` exist.
    IndexOutOfRange { index: i64, count: usize },
    /// Fewer than three corners.
    TooFewCorners(usize),
}

impl std::fmt::Display for PolygonError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PolygonError::IndexOutOfRange { index, count } => write!(f, "face uses vertex {index} of {count}"),
            PolygonError::TooFewCorners(n) => write!(f, "face has {n} corners (at least 3 needed)"),
        }
    }
}

/// Builds a [`Mesh`] polygon by polygon: triangulates, drops degenerate triangles and counts them.
#[derive(Debug)]
pub struct MeshBuilder {
    mesh: Mesh,
    object: u32,
    degenerate: usize,
    /// Polygons whose ear clipping ran out of its budget and were fanned.
    fanned: usize,
    next_face: u32,
    scratch: Vec<u32>,
}

impl MeshBuilder {
    pub fn new(name: impl Into<String>) -> Self {
        MeshBuilder {
            mesh: Mesh { name: name.into(), ..Default::default() },
            object: u32::MAX,
            degenerate: 0,
            fanned: 0,
            next_face: 0,
            scratch: Vec::new(),
        }
    }
    /// Number of vertices so far.
    pub fn vertex_count(&self) -> usize {
        self.mesh.vertices.len()
    }
    /// Reserves room for `vertices` more vertices (callers check counts against the file size first).
    pub fn reserve_vertices(&mut self, vertices: usize) {
        self.mesh.vertices.reserve(vertices);
    }
    /// Adds a vertex, m. The caller checks finiteness (to report where a bad value sits).
    pub fn add_vertex(&mut self, p: DVec3) -> u32 {
        self.mesh.vertices.push(p);
        (self.mesh.vertices.len() - 1) as u32
    }
    /// Starts a new object; the polygons that follow belong to it.
    pub fn begin_object(&mut self, name: impl Into<String>) -> u32 {
        self.mesh.objects.push(Object { name: name.into() });
        self.object = (self.mesh.objects.len() - 1) as u32;
        self.object
    }
    /// Makes the object called `name` current (the polygons that follow belong to it), starting it
    /// if no object has that name yet. Returns its index.
    pub fn use_object(&mut self, name: &str) -> u32 {
        match self.mesh.objects.iter().rposition(|o| o.name == name) {
            Some(i) => {
                self.object = i as u32;
                self.object
            }
            None => self.begin_object(name),
        }
    }
    /// Makes object `index` (as returned by [`MeshBuilder::begin_object`]) current again.
    pub fn set_object(&mut self, index: u32) {
        debug_assert!((index as usize) < self.mesh.objects.len());
        if (index as usize) < self.mesh.objects.len() {
            self.object = index;
        }
    }
    /// Adds a material and returns its index.
    pub fn add_material(&mut self, name: impl Into<String>, diffuse: Option<[f32; 3]>) -> u32 {
        self.mesh.materials.push(Material { name: name.into(), diffuse });
        (self.mesh.materials.len() - 1) as u32
    }
    /// Index of the material called `name`, if any.
    pub fn material_index(&self, name: &str) -> Option<u32> {
        self.mesh.materials.iter().position(|m| m.name == name).map(|i| i as u32)
    }
    /// Records a warning.
    pub fn warn(&mut self, message: impl Into<String>) {
        self.mesh.warnings.push(message.into());
    }

    /// Adds a polygon by vertex indices (counter-clockwise from the front). Convex and simple
    /// non-convex planar polygons are triangulated (ear clipping on the best-fit plane);
    /// zero-area triangles are dropped and counted. Returns how many triangles were added.
    pub fn add_polygon(&mut self, corners: &[u32], material: u32) -> std::result::Result<usize, PolygonError> {
        if corners.len() < 3 {
            return Err(PolygonError::TooFewCorners(corners.len()));
        }
        let count = self.mesh.vertices.len();
        if let Some(&bad) = corners.iter().find(|&&i| i as usize >= count) {
            return Err(PolygonError::IndexOutOfRange { index: bad as i64, count });
        }
        if self.object == u32::MAX {
            let name = self.mesh.name.clone();
            self.begin_object(name);
        }
        let mut scratch = std::mem::take(&mut self.scratch);
        scratch.clear();
        if !triangulate(&self.mesh.vertices, corners, &mut scratch) {
            self.fanned += 1;
        }
        let face = self.next_face;
        let mut added = 0;
        for tri in scratch.chunks_exact(3) {
            let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| self.mesh.vertices[i as usize]);
            let area = triangle_area(a, b, c);
            let scale = (b - a).length_squared().max((c - a).length_squared()).max((c - b).length_squared());
            if area.is_nan() || area <= 1e-14 * scale || a == b || b == c || a == c {
                self.degenerate += 1;
                continue;
            }
            self.mesh.triangles.push([tri[0], tri[1], tri[2]]);
            self.mesh.triangle_face.push(face);
            self.mesh.triangle_object.push(self.object);
            self.mesh.triangle_material.push(material);
            added += 1;
        }
        if added > 0 {
            self.next_face += 1;
        }
        self.scratch = scratch;
        Ok(added)
    }

    /// Finishes the mesh, adding warnings that count dropped degenerate triangles and polygons
    /// fanned because ear clipping them would take too long.
    pub fn finish(mut self) -> Mesh {
        if self.fanned > 0 {
            self.mesh.warnings.push(format!(
                "fanned {} non-convex polygon(s) with too many corners to ear-clip in time \
                 (more than {EAR_TESTS_PER_CORNER} tests a corner)",
                self.fanned
            ));
        }
        if self.degenerate > 0 {
            self.mesh.warnings.push(format!("dropped {} degenerate (zero-area) triangle(s)", self.degenerate));
        }
        if self.mesh.objects.is_empty() {
            let name = self.mesh.name.clone();
            self.mesh.objects.push(Object { name });
        }
        self.mesh
    }
}

/// Corner-in-ear tests that ear clipping may spend per corner of a polygon. Ear clipping takes time
/// quadratic in the corners (cubic at worst): past this budget the rest of the polygon is fanned, so
/// that a file's reading time stays proportional to its size.
pub const EAR_TESTS_PER_CORNER: usize = 1024;

/// Triangulates polygon `corners` (indices into `vertices`) into `out` (three indices a triangle).
/// Triangles and convex polygons are fanned; others are ear-clipped in the plane of Newell's normal,
/// within [`EAR_TESTS_PER_CORNER`] tests per corner. Returns false where that budget ran out and
/// the rest was fanned.
fn triangulate(vertices: &[DVec3], corners: &[u32], out: &mut Vec<u32>) -> bool {
    let n = corners.len();
    if n == 3 {
        out.extend_from_slice(corners);
        return true;
    }
    let pts: Vec<DVec3> = corners.iter().map(|&i| vertices[i as usize]).collect();
    let normal = newell_normal(&pts);
    let convex = (0..n).all(|i| triangle_cross(pts[i], pts[(i + 1) % n], pts[(i + 2) % n]).dot(normal) >= 0.0);
    if convex || normal == DVec3::ZERO {
        for i in 1..n - 1 {
            out.extend_from_slice(&[corners[0], corners[i], corners[i + 1]]);
        }
        return true;
    }
    // Ear clipping: repeatedly cut a convex corner whose triangle holds no other corner.
    let mut ring: Vec<usize> = (0..n).collect();
    let budget = EAR_TESTS_PER_CORNER.saturating_mul(n);
    let mut tests = 0usize;
    let mut within_budget = true;
    'clipping: while ring.len() > 3 {
        let m = ring.len();
        let mut cut = None;
        for k in 0..m {
            let (ia, ib, ic) = (ring[(k + m - 1) % m], ring[k], ring[(k + 1) % m]);
            let (a, b, c) = (pts[ia], pts[ib], pts[ic]);
            if triangle_cross(a, b, c).dot(normal) <= 0.0 {
                continue;
            }
            tests += m;
            if tests > budget {
                within_budget = false;
                break 'clipping;
            }
            // A corner that coincides with one of the ear's (a polygon bridged to its hole repeats
            // corners) does not block the ear.
            let inside = ring.iter().any(|&j| {
                let p = pts[j];
                j != ia && j != ib && j != ic && p != a && p != b && p != c && {
                    triangle_cross(a, b, p).dot(normal) >= 0.0
                        && triangle_cross(b, c, p).dot(normal) >= 0.0
                        && triangle_cross(c, a, p).dot(normal) >= 0.0
                }
            });
            if !inside {
                cut = Some(k);
                break;
            }
        }
        // A self-intersecting polygon can have no ear: fall back to a fan of what is left.
        let Some(k) = cut else { break };
        let m = ring.len();
        out.extend_from_slice(&[corners[ring[(k + m - 1) % m]], corners[ring[k]], corners[ring[(k + 1) % m]]]);
        ring.remove(k);
    }
    for i in 1..ring.len() - 1 {
        out.extend_from_slice(&[corners[ring[0]], corners[ring[i]], corners[ring[i + 1]]]);
    }
    within_budget
}

#[cfg(test)]
mod tests {
    use super::*;

    fn builder_with(points: &[(f64, f64, f64)]) -> MeshBuilder {
        let mut b = MeshBuilder::new("t");
        for &(x, y, z) in points {
            b.add_vertex(DVec3::new(x, y, z));
        }
        b
    }

    #[test]
    fn quad_becomes_two_triangles_of_one_face() {
        let mut b = builder_with(&[(0., 0., 0.), (1., 0., 0.), (1., 1., 0.), (0., 1., 0.)]);
        assert_eq!(b.add_polygon(&[0, 1, 2, 3], NO_MATERIAL), Ok(2));
        let m = b.finish();
        assert_eq!(m.triangle_face, vec![0, 0]);
        assert!((m.area() - 1.0).abs() < 1e-15);
        m.check().unwrap();
    }

    #[test]
    fn non_convex_polygon_keeps_its_area() {
        // An L shape of area 3.
        let mut b = builder_with(&[(0., 0., 0.), (2., 0., 0.), (2., 1., 0.), (1., 1., 0.), (1., 2., 0.), (0., 2., 0.)]);
        assert_eq!(b.add_polygon(&[0, 1, 2, 3, 4, 5], NO_MATERIAL), Ok(4));
        let m = b.finish();
        assert!((m.area() - 3.0).abs() < 1e-12, "{}", m.area());
        for t in 0..m.len() {
            let [a, b, c] = m.triangle(t);
            assert!(triangle_cross(a, b, c).z > 0.0, "triangle {t} flipped");
        }
    }

    #[test]
    fn polygon_bridged_to_its_hole_keeps_its_area() {
        // A 4 × 4 square with a 2 × 2 hole, joined by a bridge from (0,0) to (1,1): area 16 - 4 = 12.
        let mut b = builder_with(&[
            (0., 0., 0.),
            (4., 0., 0.),
            (4., 4., 0.),
            (0., 4., 0.),
            (1., 1., 0.),
            (1., 3., 0.),
            (3., 3., 0.),
            (3., 1., 0.),
        ]);
        assert_eq!(b.add_polygon(&[0, 1, 2, 3, 0, 4, 5, 6, 7, 4], NO_MATERIAL), Ok(8));
        let m = b.finish();
        assert!((m.area() - 12.0).abs() < 1e-12, "{}", m.area());
        for t in 0..m.len() {
            let [a, b, c] = m.triangle(t);
            assert!(triangle_cross(a, b, c).z > 0.0, "triangle {t} flipped");
        }
    }

    /// A comb of `teeth` teeth (counter-clockwise): a base 2·teeth × 1 with its top-left corner cut
    /// off (area 2·teeth − 1/2) and triangular teeth of base 1 and height 2 on it; area 3·teeth − 1/2.
    fn comb(teeth: usize) -> (MeshBuilder, Vec<u32>) {
        let mut points = vec![(0.0, 0.0, 0.0), (2.0 * teeth as f64, 0.0, 0.0)];
        for i in (0..teeth).rev() {
            let x = 2.0 * i as f64;
            points.extend([(x + 2.0, 1.0, 0.0), (x + 1.5, 3.0, 0.0), (x + 1.0, 1.0, 0.0)]);
        }
        let corners = (0..points.len() as u32).collect();
        (builder_with(&points), corners)
    }

    #[test]
    fn non_convex_polygons_are_ear_clipped_within_their_budget() {
        // 602 corners: ear clipping takes about n²/2 tests, within 1024 n.
        let (mut b, corners) = comb(200);
        b.add_polygon(&corners, NO_MATERIAL).unwrap();
        let m = b.finish();
        assert_eq!(m.len(), 600);
        assert!((m.area() - 599.5).abs() < 1e-9, "{}", m.area());
        assert!(m.warnings.is_empty(), "{:?}", m.warnings);
        for t in 0..m.len() {
            let [a, b, c] = m.triangle(t);
            assert!(triangle_cross(a, b, c).z > 0.0, "triangle {t} flipped");
        }
    }

    #[test]
    fn huge_non_convex_polygons_are_fanned_past_the_budget() {
        // 15,002 corners would take about 10^8 tests (minutes at worst for such a polygon): past
        // 1024 tests a corner the rest is fanned, and the mesh says so.
        let (mut b, corners) = comb(5000);
        let added = b.add_polygon(&corners, NO_MATERIAL).unwrap();
        let m = b.finish();
        assert!(added > 14_000 && added <= 15_000, "{added}");
        assert_eq!(m.warnings, ["fanned 1 non-convex polygon(s) with too many corners to ear-clip in time (more than 1024 tests a corner)"]);
    }

    #[test]
    fn degenerate_triangles_are_dropped_and_counted() {
        let mut b = builder_with(&[(0., 0., 0.), (1., 0., 0.), (2., 0., 0.), (0., 1., 0.)]);
        assert_eq!(b.add_polygon(&[0, 1, 2], NO_MATERIAL), Ok(0));
        assert_eq!(b.add_polygon(&[0, 1, 3], NO_MATERIAL), Ok(1));
        let m = b.finish();
        assert_eq!(m.len(), 1);
        assert_eq!(m.triangle_face, vec![0]);
        assert!(m.warnings.iter().any(|w| w.contains("1 degenerate")), "{:?}", m.warnings);
    }

    #[test]
    fn bad_indices_are_refused() {
        let mut b = builder_with(&[(0., 0., 0.), (1., 0., 0.), (0., 1., 0.)]);
        assert_eq!(b.add_polygon(&[0, 1, 7], NO_MATERIAL), Err(PolygonError::IndexOutOfRange { index: 7, count: 3 }));
        assert_eq!(b.add_polygon(&[0, 1], NO_MATERIAL), Err(PolygonError::TooFewCorners(2)));
    }

    #[test]
    fn mirror_transform_keeps_front_sides() {
        let mut b = builder_with(&[(0., 0., 0.), (1., 0., 0.), (0., 1., 0.)]);
        b.add_polygon(&[0, 1, 2], NO_MATERIAL).unwrap();
        let mut m = b.finish();
        m.transform(DMat4::from_scale(DVec3::new(1.0, 1.0, -1.0)));
        let [a, b2, c] = m.triangle(0);
        // The front (+z) maps through the mirror to -z: the winding must follow it.
        assert!(triangle_cross(a, b2, c).z < 0.0);
        assert_eq!(m.triangles[0], [0, 2, 1]);
    }

    #[test]
    fn units_parse() {
        assert_eq!("mm".parse::<Unit>().unwrap().metres(), 1e-3);
        assert_eq!("in".parse::<Unit>().unwrap().metres(), 0.0254);
        assert!("furlong".parse::<Unit>().is_err());
    }
}
