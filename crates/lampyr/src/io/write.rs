//! Mesh writers: OBJ (with its .mtl), binary PLY, binary STL and 3DS.
//!
//! Coordinates are written in metres, as the mesh holds them. Each file is written to a temporary
//! name in the same folder and renamed at the end, so an interrupted write leaves no half-written file.
//!
//! What each format keeps: OBJ keeps vertices exactly (shortest round-trip decimals), polygons
//! (the triangles of a face are joined back into one polygon where their outline is a simple loop),
//! objects (`o`) and materials (`usemtl`, with `Kd` in the .mtl). PLY keeps polygons, objects and
//! materials (as `comment` lines and the face properties `object` and `material`) with f32
//! coordinates. STL keeps triangles only, f32. 3DS keeps triangles, objects (named objects of at
//! most 65535 vertices and faces: bigger ones are split into parts named `name#2`, `name#3`, ...)
//! and materials, f32.

use std::collections::{BTreeMap, HashMap, HashSet};
use std::path::Path;

use super::atomic::write_atomically;
use super::Format;
use crate::geometry::triangle_normal;
use crate::mesh::NO_MATERIAL;
use crate::{Error, Mesh, Result};

/// Writes `mesh` in the format of the extension of `path` (.obj, .ply, .stl, .3ds; case-insensitive).
/// An OBJ with materials also gets its material library, `path` with the extension .mtl.
pub fn save_mesh(path: &Path, mesh: &Mesh) -> Result<()> {
    mesh.check().map_err(|m| Error::InvalidParameter(format!("cannot write an inconsistent mesh: {m}")))?;
    match Format::from_path(path) {
        Some(Format::Obj) => write_obj(path, mesh),
        Some(Format::Ply) => write_ply_with_values(path, mesh, &[]),
        Some(Format::Stl) => write_atomically(path, &stl_bytes(mesh)?),
        Some(Format::Tds) => write_atomically(path, &tds_bytes(mesh)?),
        _ => Err(Error::InvalidParameter(format!(
            "{}: cannot write this format (expected .obj, .ply, .stl or .3ds)",
            path.display()
        ))),
    }
}

/// Writes `mesh` as binary little-endian PLY with, for each `(name, values)`, a per-vertex f32
/// property `name` (one value per vertex, in vertex order), for viewers such as ParaView and MeshLab.
pub fn write_ply_with_values(path: &Path, mesh: &Mesh, vertex_values: &[(&str, &[f32])]) -> Result<()> {
    mesh.check().map_err(|m| Error::InvalidParameter(format!("cannot write an inconsistent mesh: {m}")))?;
    for (k, (name, values)) in vertex_values.iter().enumerate() {
        let valid = !name.is_empty() && name.bytes().all(|b| b.is_ascii_graphic());
        let taken = ["x", "y", "z"].contains(name) || vertex_values[..k].iter().any(|(n, _)| n == name);
        if !valid || taken {
            return Err(Error::InvalidParameter(format!(
                "PLY property name {name:?} is empty, not printable or taken"
            )));
        }
        if values.len() != mesh.vertices.len() {
            return Err(Error::InvalidParameter(format!(
                "property {name:?} has {} values for {} vertices",
                values.len(),
                mesh.vertices.len()
            )));
        }
    }
    write_atomically(path, &ply_bytes(mesh, vertex_values))
}

/// The mesh's faces as polygons: for each face, its corners and its first triangle. A face whose
/// triangles' outline is one simple loop becomes that loop, started where its first triangle starts
/// (so that a fan is rebuilt as it was); any other face is given as its separate triangles.
fn face_polygons(mesh: &Mesh) -> Vec<(Vec<u32>, usize)> {
    let mut out = Vec::new();
    let mut t = 0;
    while t < mesh.len() {
        let mut end = t + 1;
        while end < mesh.len() && mesh.triangle_face[end] == mesh.triangle_face[t] {
            end += 1;
        }
        match outline(&mesh.triangles[t..end]) {
            Some(polygon) => out.push((polygon, t)),
            None => out.extend((t..end).map(|k| (mesh.triangles[k].to_vec(), k))),
        }
        t = end;
    }
    out
}

/// The outline of a set of triangles, if it is one loop through distinct corners enclosing them all.
fn outline(triangles: &[[u32; 3]]) -> Option<Vec<u32>> {
    if triangles.len() == 1 {
        return Some(triangles[0].to_vec());
    }
    let edges: HashSet<(u32, u32)> = triangles.iter().flat_map(|&[a, b, c]| [(a, b), (b, c), (c, a)]).collect();
    let mut next: HashMap<u32, u32> = HashMap::new();
    for &(a, b) in &edges {
        if !edges.contains(&(b, a)) && next.insert(a, b).is_some() {
            return None; // a corner with two outgoing boundary edges
        }
    }
    if next.len() != triangles.len() + 2 {
        return None;
    }
    let start = triangles[0][0];
    let mut polygon = vec![start];
    let mut at = *next.get(&start)?;
    while at != start {
        if polygon.len() > next.len() {
            return None;
        }
        polygon.push(at);
        at = *next.get(&at)?;
    }
    (polygon.len() == next.len()).then_some(polygon)
}

fn write_obj(path: &Path, mesh: &Mesh) -> Result<()> {
    use std::fmt::Write as _;
    let mut text = String::new();
    let _ = writeln!(text, "# {} (metres): {} vertices, {} triangles", mesh.name, mesh.vertices.len(), mesh.len());
    let library = path.with_extension("mtl");
    let library_name = library.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    if !mesh.materials.is_empty() {
        let _ = writeln!(text, "mtllib {library_name}");
    }
    for v in &mesh.vertices {
        let _ = writeln!(text, "v {:?} {:?} {:?}", v.x, v.y, v.z);
    }
    let (mut object, mut material) = (u32::MAX, NO_MATERIAL);
    for (polygon, first) in face_polygons(mesh) {
        if mesh.triangle_object[first] != object {
            object = mesh.triangle_object[first];
            let _ = writeln!(text, "o {}", one_line(&mesh.objects[object as usize].name));
        }
        if mesh.triangle_material[first] != material {
            material = mesh.triangle_material[first];
            match mesh.materials.get(material as usize) {
                Some(m) => writeln!(text, "usemtl {}", one_line(&m.name)),
                None => writeln!(text, "usemtl"),
            }
            .ok();
        }
        text.push('f');
        for i in polygon {
            let _ = write!(text, " {}", i + 1);
        }
        text.push('\n');
    }
    if !mesh.materials.is_empty() {
        let mut mtl = String::new();
        for m in &mesh.materials {
            let _ = writeln!(mtl, "newmtl {}", one_line(&m.name));
            if let Some([r, g, b]) = m.diffuse {
                let _ = writeln!(mtl, "Kd {r:?} {g:?} {b:?}");
            }
        }
        write_atomically(&library, mtl.as_bytes())?;
    }
    write_atomically(path, text.as_bytes())
}

/// A name on one line (line breaks would end an OBJ statement or a PLY header line).
fn one_line(name: &str) -> String {
    name.replace(['\n', '\r'], " ")
}

fn ply_bytes(mesh: &Mesh, vertex_values: &[(&str, &[f32])]) -> Vec<u8> {
    use std::fmt::Write as _;
    // Polygons of more than 255 corners do not fit a uchar count: they go as triangles.
    let mut faces: Vec<(Vec<u32>, usize)> = Vec::new();
    for (polygon, first) in face_polygons(mesh) {
        if polygon.len() <= 255 {
            faces.push((polygon, first));
        } else {
            let f = mesh.triangle_face[first];
            faces.extend(
                (first..mesh.len())
                    .take_while(|&t| mesh.triangle_face[t] == f)
                    .map(|t| (mesh.triangles[t].to_vec(), t)),
            );
        }
    }
    let mut header = String::from("ply\nformat binary_little_endian 1.0\n");
    let _ = writeln!(header, "comment {} (coordinates in metres)", one_line(&mesh.name));
    for (i, o) in mesh.objects.iter().enumerate() {
        let _ = writeln!(header, "comment object {i} {}", one_line(&o.name));
    }
    for (i, m) in mesh.materials.iter().enumerate() {
        let name = one_line(&m.name);
        let _ = match m.diffuse {
            Some([r, g, b]) => writeln!(header, "comment material {i} {r:?} {g:?} {b:?} {name}"),
            None => writeln!(header, "comment material {i} - {name}"),
        };
    }
    let _ = writeln!(header, "element vertex {}", mesh.vertices.len());
    header.push_str("property float x\nproperty float y\nproperty float z\n");
    for (name, _) in vertex_values {
        let _ = writeln!(header, "property float {name}");
    }
    let _ = writeln!(header, "element face {}", faces.len());
    header.push_str("property list uchar int vertex_indices\nproperty int object\nproperty int material\nend_header\n");

    let mut out = header.into_bytes();
    out.reserve(mesh.vertices.len() * (12 + 4 * vertex_values.len()) + faces.len() * 21);
    for (v, p) in mesh.vertices.iter().enumerate() {
        for c in [p.x, p.y, p.z] {
            out.extend((c as f32).to_le_bytes());
        }
        for (_, values) in vertex_values {
            out.extend(values[v].to_le_bytes());
        }
    }
    for (polygon, first) in &faces {
        out.push(polygon.len() as u8);
        for &i in polygon {
            out.extend((i as i32).to_le_bytes());
        }
        out.extend((mesh.triangle_object[*first] as i32).to_le_bytes());
        let material = mesh.triangle_material[*first];
        out.extend((if material == NO_MATERIAL { -1 } else { material as i32 }).to_le_bytes());
    }
    out
}

fn stl_bytes(mesh: &Mesh) -> Result<Vec<u8>> {
    let count = u32::try_from(mesh.len())
        .map_err(|_| Error::InvalidParameter("more than 2^32 - 1 triangles for STL".into()))?;
    let mut out = vec![b' '; 80];
    let title = format!("lampyr binary STL (metres): {}", one_line(&mesh.name));
    let title: String = title.chars().filter(|c| c.is_ascii()).take(80).collect();
    out[..title.len()].copy_from_slice(title.as_bytes());
    out.extend(count.to_le_bytes());
    out.reserve(50 * mesh.len());
    for t in 0..mesh.len() {
        let [a, b, c] = mesh.triangle(t);
        let n = triangle_normal(a, b, c);
        for p in [n, a, b, c] {
            for x in [p.x, p.y, p.z] {
                out.extend((x as f32).to_le_bytes());
            }
        }
        out.extend([0, 0]);
    }
    Ok(out)
}

/// Builds nested 3DS chunks, patching each length when the chunk ends.
struct Chunks {
    out: Vec<u8>,
    open: Vec<usize>,
}

impl Chunks {
    fn begin(&mut self, id: u16) {
        self.open.push(self.out.len());
        self.out.extend(id.to_le_bytes());
        self.out.extend([0; 4]);
    }
    fn end(&mut self) -> Result<()> {
        let start = self.open.pop().unwrap_or_default();
        let length = u32::try_from(self.out.len() - start)
            .map_err(|_| Error::InvalidParameter("the mesh is too big for a 3DS file (4 GiB)".into()))?;
        self.out[start + 2..start + 6].copy_from_slice(&length.to_le_bytes());
        Ok(())
    }
    fn leaf(&mut self, id: u16, body: &[u8]) -> Result<()> {
        self.begin(id);
        self.out.extend_from_slice(body);
        self.end()
    }
    fn c_string(&mut self, s: &str) {
        self.out.extend(s.bytes().filter(|&b| b != 0));
        self.out.push(0);
    }
}

/// A 3DS named object: its vertices (mesh indices) and triangles (local indices, with mesh triangle).
struct Part {
    name: String,
    vertices: Vec<u32>,
    faces: Vec<([u16; 3], usize)>,
}

/// Splits the mesh into parts of at most 65535 vertices and faces, object by object.
fn tds_parts(mesh: &Mesh) -> Vec<Part> {
    let mut by_object: Vec<Vec<usize>> = vec![Vec::new(); mesh.objects.len()];
    for (t, &o) in mesh.triangle_object.iter().enumerate() {
        by_object[o as usize].push(t);
    }
    let mut parts = Vec::new();
    for (object, triangles) in mesh.objects.iter().zip(by_object) {
        let mut local: HashMap<u32, u16> = HashMap::new();
        let mut part = Part { name: object.name.clone(), vertices: Vec::new(), faces: Vec::new() };
        let mut number = 1;
        for t in triangles {
            let tri = mesh.triangles[t];
            let new = tri.iter().filter(|i| !local.contains_key(i)).count();
            if part.faces.len() == 65535 || part.vertices.len() + new > 65535 {
                number += 1;
                let next = Part { name: format!("{}#{number}", object.name), vertices: Vec::new(), faces: Vec::new() };
                parts.push(std::mem::replace(&mut part, next));
                local.clear();
            }
            let corners = tri.map(|i| {
                *local.entry(i).or_insert_with(|| {
                    part.vertices.push(i);
                    (part.vertices.len() - 1) as u16
                })
            });
            part.faces.push((corners, t));
        }
        if !part.faces.is_empty() {
            parts.push(part);
        }
    }
    parts
}

fn tds_bytes(mesh: &Mesh) -> Result<Vec<u8>> {
    let mut c = Chunks { out: Vec::new(), open: Vec::new() };
    c.begin(0x4D4D);
    c.leaf(0x0002, &3u32.to_le_bytes())?;
    c.begin(0x3D3D);
    c.leaf(0x3D3E, &3u32.to_le_bytes())?;
    for m in &mesh.materials {
        c.begin(0xAFFF);
        c.begin(0xA000);
        c.c_string(&m.name);
        c.end()?;
        if let Some(rgb) = m.diffuse {
            c.begin(0xA020);
            c.leaf(0x0011, &rgb.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8))?;
            let floats: Vec<u8> = rgb.iter().flat_map(|v| v.to_le_bytes()).collect();
            c.leaf(0x0013, &floats)?;
            c.end()?;
        }
        c.end()?;
    }
    c.leaf(0x0100, &1f32.to_le_bytes())?;
    for part in tds_parts(mesh) {
        c.begin(0x4000);
        c.c_string(&part.name);
        c.begin(0x4100);
        let mut body = (part.vertices.len() as u16).to_le_bytes().to_vec();
        for &v in &part.vertices {
            let p = mesh.vertices[v as usize];
            [p.x, p.y, p.z].iter().for_each(|&x| body.extend((x as f32).to_le_bytes()));
        }
        c.leaf(0x4110, &body)?;
        let identity: Vec<u8> =
            [1f32, 0., 0., 0., 1., 0., 0., 0., 1., 0., 0., 0.].iter().flat_map(|v| v.to_le_bytes()).collect();
        c.leaf(0x4160, &identity)?;
        c.begin(0x4120);
        c.out.extend((part.faces.len() as u16).to_le_bytes());
        for (corners, _) in &part.faces {
            corners.iter().chain(&[0x0007]).for_each(|i| c.out.extend(i.to_le_bytes()));
        }
        // One material group per material the part uses, in material order.
        let mut groups: BTreeMap<u32, Vec<u16>> = BTreeMap::new();
        for (f, &(_, t)) in part.faces.iter().enumerate() {
            let m = mesh.triangle_material[t];
            if m != NO_MATERIAL {
                groups.entry(m).or_default().push(f as u16);
            }
        }
        for (m, faces) in groups {
            c.begin(0x4130);
            c.c_string(&mesh.materials[m as usize].name);
            c.out.extend((faces.len() as u16).to_le_bytes());
            faces.iter().for_each(|f| c.out.extend(f.to_le_bytes()));
            c.end()?;
        }
        c.end()?; // 0x4120
        c.end()?; // 0x4100
        c.end()?; // 0x4000
    }
    c.end()?; // 0x3D3D
    c.end()?; // 0x4D4D
    Ok(c.out)
}

#[cfg(test)]
mod tests {
    use super::super::{load_mesh, LoadOptions};
    use super::*;
    use crate::geometry::DVec3;
    use crate::MeshBuilder;

    /// Two objects: a unit quad and an L-shaped hexagon (area 3) in "lamp"; a triangle in "shade".
    /// Materials: "white" with a colour, "bare" without; one face has none.
    fn sample() -> Mesh {
        let mut b = MeshBuilder::new("sample");
        let white = b.add_material("white", Some([0.9, 0.85, 0.8]));
        let bare = b.add_material("bare", None);
        for p in [(0., 0.), (1., 0.), (1., 1.), (0., 1.)] {
            b.add_vertex(DVec3::new(p.0, p.1, 0.125));
        }
        for p in [(0., 0.), (2., 0.), (2., 1.), (1., 1.), (1., 2.), (0., 2.)] {
            b.add_vertex(DVec3::new(p.0 + 3.0, p.1, -1.0 / 3.0));
        }
        b.add_vertex(DVec3::new(0.1, 0.2, 0.3));
        b.begin_object("lamp");
        b.add_polygon(&[0, 1, 2, 3], white).unwrap();
        b.add_polygon(&[4, 5, 6, 7, 8, 9], bare).unwrap();
        b.begin_object("shade");
        b.add_polygon(&[0, 2, 10], NO_MATERIAL).unwrap();
        b.finish()
    }

    /// A face's area, its sorted corner positions, its object's name and its material.
    type FaceSummary = (f64, Vec<[f64; 3]>, String, Option<(String, Option<[f32; 3]>)>);

    /// Per face: its area, its sorted corner positions, its object's name and its material.
    fn faces(mesh: &Mesh) -> Vec<FaceSummary> {
        let mut out: Vec<FaceSummary> = Vec::new();
        for t in 0..mesh.len() {
            let f = mesh.triangle_face[t] as usize;
            if out.len() == f {
                let material =
                    mesh.materials.get(mesh.triangle_material[t] as usize).map(|m| (m.name.clone(), m.diffuse));
                out.push((0.0, Vec::new(), mesh.objects[mesh.triangle_object[t] as usize].name.clone(), material));
            }
            let [a, b, c] = mesh.triangle(t);
            out[f].0 += crate::geometry::triangle_area(a, b, c);
            for p in [a, b, c] {
                if !out[f].1.contains(&p.to_array()) {
                    out[f].1.push(p.to_array());
                }
            }
        }
        for face in &mut out {
            face.1.sort_by(|a, b| a.partial_cmp(b).unwrap());
        }
        out
    }

    fn round_trip(ext: &str) -> (Mesh, Mesh) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(format!("sample.{ext}"));
        let original = sample();
        save_mesh(&path, &original).unwrap();
        let read = load_mesh(&path, LoadOptions::default()).unwrap();
        read.check().unwrap();
        let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert!(left.iter().all(|n| !n.to_string_lossy().contains(".partial")), "{left:?}");
        (original, read)
    }

    fn assert_positions_close(a: &[[f64; 3]], b: &[[f64; 3]], tolerance: f64) {
        assert_eq!(a.len(), b.len());
        for (p, q) in a.iter().zip(b) {
            assert!((DVec3::from_array(*p) - DVec3::from_array(*q)).abs().max_element() <= tolerance, "{p:?} vs {q:?}");
        }
    }

    #[test]
    fn obj_keeps_polygons_objects_materials_exactly() {
        let (original, read) = round_trip("obj");
        assert_eq!(read.vertices, original.vertices, "shortest round-trip decimals are exact");
        assert_eq!(faces(&read), faces(&original));
        assert_eq!(read.face_count(), 3);
        assert_eq!(read.triangles[..2], original.triangles[..2], "the quad's fan is rebuilt as it was");
    }

    #[test]
    fn ply_keeps_polygons_objects_materials_in_f32() {
        let (original, read) = round_trip("PLY");
        let (a, b) = (faces(&original), faces(&read));
        assert_eq!(a.len(), b.len());
        for (fa, fb) in a.iter().zip(&b) {
            assert!((fa.0 - fb.0).abs() < 1e-6, "area {} vs {}", fa.0, fb.0);
            assert_positions_close(&fa.1, &fb.1, 1e-7);
            assert_eq!((&fa.2, &fa.3), (&fb.2, &fb.3));
        }
        assert_eq!(read.objects, original.objects);
        assert_eq!(read.materials, original.materials);
    }

    #[test]
    fn stl_keeps_triangles() {
        let (original, read) = round_trip("stl");
        assert_eq!(read.len(), original.len());
        for t in 0..original.len() {
            let to = original.triangle(t).map(|p| p.to_array());
            let tr = read.triangle(t).map(|p| p.to_array());
            assert_positions_close(&to, &tr, 1e-7);
        }
        assert_eq!(read.vertices.len(), original.vertices.len(), "corners are welded back together");
    }

    #[test]
    fn tds_keeps_triangles_objects_and_materials() {
        let (original, read) = round_trip("3ds");
        assert_eq!(read.len(), original.len());
        assert_eq!(read.objects, original.objects);
        assert_eq!(read.materials, original.materials, "0x0013 keeps the f32 colour exactly");
        assert_eq!(read.triangle_object, original.triangle_object);
        assert_eq!(read.triangle_material, original.triangle_material);
        for t in 0..original.len() {
            let to = original.triangle(t).map(|p| p.to_array());
            let tr = read.triangle(t).map(|p| p.to_array());
            assert_positions_close(&to, &tr, 1e-7);
        }
    }

    #[test]
    fn tds_splits_objects_past_65535_faces() {
        let mut b = MeshBuilder::new("big");
        let n = 36_000u32;
        for i in 0..=n {
            b.add_vertex(DVec3::new(i as f64, 0.0, 0.0));
            b.add_vertex(DVec3::new(i as f64, 1.0, 0.0));
        }
        b.begin_object("strip");
        for i in 0..n {
            b.add_polygon(&[2 * i, 2 * i + 2, 2 * i + 3, 2 * i + 1], NO_MATERIAL).unwrap();
        }
        let mesh = b.finish();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("big.3ds");
        save_mesh(&path, &mesh).unwrap();
        let read = load_mesh(&path, LoadOptions::default()).unwrap();
        assert_eq!(read.len(), 72_000);
        assert_eq!(read.objects.iter().map(|o| o.name.as_str()).collect::<Vec<_>>(), ["strip", "strip#2"]);
        // After k quads the first part holds 2k + 2 vertices: the vertex limit 65535 stops it at
        // 32766 quads (65534 vertices), 65532 triangles.
        assert_eq!(read.triangle_object.iter().filter(|&&o| o == 0).count(), 65532);
        assert!((read.area() - n as f64).abs() < 1e-6);
    }

    #[test]
    fn ply_values_are_per_vertex_float_properties() {
        let mesh = sample();
        let radiosity: Vec<f32> = (0..mesh.vertices.len()).map(|i| i as f32 * 0.5).collect();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("values.ply");
        write_ply_with_values(&path, &mesh, &[("radiosity", &radiosity)]).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let end = bytes.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
        let header = std::str::from_utf8(&bytes[..end]).unwrap();
        assert!(header.contains(
            "element vertex 11\nproperty float x\nproperty float y\nproperty float z\nproperty float radiosity\n"
        ));
        // Vertex 3 is (0, 1, 0.125) with radiosity 1.5: 16 bytes a vertex.
        let v3: Vec<f32> =
            bytes[end + 48..end + 64].chunks(4).map(|c| f32::from_le_bytes(c.try_into().unwrap())).collect();
        assert_eq!(v3, [0.0, 1.0, 0.125, 1.5]);
        // The reader skips the extra property and finds the same mesh.
        let read = load_mesh(&path, LoadOptions::default()).unwrap();
        assert_eq!(read.face_count(), 3);

        let short = [1.0f32; 3];
        assert!(matches!(write_ply_with_values(&path, &mesh, &[("e", &short)]), Err(Error::InvalidParameter(_))));
        assert!(matches!(
            write_ply_with_values(&path, &mesh, &[("has space", &radiosity)]),
            Err(Error::InvalidParameter(_))
        ));
        assert!(matches!(write_ply_with_values(&path, &mesh, &[("x", &radiosity)]), Err(Error::InvalidParameter(_))));
    }

    #[test]
    fn failed_writes_leave_no_partial_file() {
        let dir = tempfile::tempdir().unwrap();
        // The target is a folder: the rename fails, and the temporary file is removed.
        let target = dir.path().join("taken.stl");
        std::fs::create_dir(&target).unwrap();
        std::fs::write(target.join("keep"), b"x").unwrap();
        let err = save_mesh(&target, &sample()).unwrap_err();
        assert!(matches!(err, Error::Io { .. }), "{err}");
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names, ["taken.stl"]);
        assert!(target.join("keep").exists());
        // A missing folder is an I/O error naming the file.
        let err = save_mesh(&dir.path().join("no/such/dir/m.obj"), &sample()).unwrap_err();
        assert!(err.to_string().contains("no/such/dir/m."), "{err}");
        assert!(matches!(save_mesh(&dir.path().join("m.gltf"), &sample()), Err(Error::InvalidParameter(_))));
    }

    #[test]
    fn outline_joins_fans_and_refuses_other_shapes() {
        assert_eq!(outline(&[[0, 1, 2], [0, 2, 3], [0, 3, 4]]), Some(vec![0, 1, 2, 3, 4]));
        // Two triangles sharing only a corner have no single outline.
        assert_eq!(outline(&[[0, 1, 2], [0, 3, 4]]), None);
        // Two triangles with opposite windings do not share an edge the right way.
        assert_eq!(outline(&[[0, 1, 2], [0, 1, 3]]), None);
    }
}
