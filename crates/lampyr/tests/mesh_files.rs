//! The mesh readers on real files (assimp's test models, see tests/data/assimp/README.md) and on
//! broken inputs made from them. The expected counts, names and boxes were worked out from the
//! files independently (counting faces in the text, walking the chunks and accessors by hand).

use std::path::{Path, PathBuf};

use lampyr::geometry::{triangle_cross, DVec3};
use lampyr::io::{load_mesh, load_mesh_bytes, Format, LoadOptions};
use lampyr::mesh::NO_MATERIAL;
use lampyr::{Mesh, Unit};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/assimp").join(name)
}

fn load(name: &str) -> Mesh {
    let mesh = load_mesh(&data(name), LoadOptions::default()).unwrap_or_else(|e| panic!("{name}: {e}"));
    mesh.check().unwrap_or_else(|e| panic!("{name}: {e}"));
    mesh
}

fn load_err(name: &str) -> String {
    load_mesh(&data(name), LoadOptions::default()).expect_err(name).to_string()
}

fn object_names(mesh: &Mesh) -> Vec<&str> {
    mesh.objects.iter().map(|o| o.name.as_str()).collect()
}

fn assert_close(got: DVec3, want: [f64; 3], tolerance: f64, what: &str) {
    let want = DVec3::from_array(want);
    assert!((got - want).abs().max_element() <= tolerance, "{what}: {got} vs {want}");
}

/// Signed volume enclosed by the triangles (positive for a closed mesh whose fronts face out), m³.
fn signed_volume(mesh: &Mesh) -> f64 {
    (0..mesh.len())
        .map(|t| {
            let [a, b, c] = mesh.triangle(t);
            a.dot(b.cross(c)) / 6.0
        })
        .sum()
}

// ---- 3DS ----

#[test]
fn tds_test1_has_nine_boxes_and_three_materials() {
    let m = load("3ds/test1.3ds");
    assert_eq!(object_names(&m), ["Box01", "Box02", "Box04", "Box05", "Box06", "Box07", "Box08", "Box09", "Box10"]);
    assert_eq!(m.len(), 108);
    assert!(m.triangle_object.chunks(12).enumerate().all(|(o, c)| c.iter().all(|&x| x == o as u32)));
    let names: Vec<&str> = m.materials.iter().map(|x| x.name.as_str()).collect();
    assert_eq!(names, ["2 - Default", "1 - Default", "3 - Default"]);
    assert!(m.materials.iter().all(|x| x.diffuse == Some([150.0 / 255.0; 3])));
    // Per-object groups: Box01 and Box10 use "2 - Default", Box05-07 "3 - Default", the rest "1 - Default".
    let per_object: Vec<u32> = m.triangle_material.chunks(12).map(|c| c[0]).collect();
    assert_eq!(per_object, [0, 1, 1, 2, 2, 2, 1, 1, 0]);
    let b = m.bounds();
    assert_close(b.min, [-10.343208312988281, -0.19416189193725586, -10.155074119567871], 1e-6, "min");
    assert_close(b.max, [9.850850105285645, 10.23027229309082, 10.24758243560791], 1e-6, "max");
    assert!((m.area() - 3453.478208).abs() < 1e-3, "{}", m.area());
}

#[test]
fn tds_cubes_with_alpha_has_a_material_per_cube() {
    let m = load("3ds/cubes_with_alpha.3DS");
    assert_eq!(object_names(&m), ["Quader01", "Quader02", "Quader03", "Quader04", "Quader05"]);
    assert_eq!(m.len(), 60);
    let names: Vec<&str> = m.materials.iter().map(|x| x.name.as_str()).collect();
    assert_eq!(names, ["04 - Default", "01 - Default", "05 - Default", "03 - Default", "Transparent"]);
    assert_eq!(m.materials[0].diffuse, Some([192.0 / 255.0, 0.0, 220.0 / 255.0]));
    let per_object: Vec<u32> = m.triangle_material.chunks(12).map(|c| c[0]).collect();
    assert_eq!(per_object, [0, 1, 2, 3, 4]);
    let b = m.bounds();
    assert_close(b.min, [-856.3109741210938, -55.10088348388672, -268.15911865234375], 1e-4, "min");
    assert_close(b.max, [98.81046295166016, 1227.140869140625, 248.43795776367188], 1e-4, "max");
}

#[test]
fn tds_fels_one_object_with_linear_colour() {
    let m = load("3ds/fels.3ds");
    assert_eq!(object_names(&m), ["Default"]);
    assert_eq!(m.len(), 768);
    assert_eq!(m.vertices.len(), 386);
    assert_eq!(m.materials.len(), 1);
    assert_eq!(m.materials[0].diffuse, Some([200.0 / 255.0; 3]));
    assert!(m.triangle_material.iter().all(|&x| x == 0));
    assert!((m.area() - 60.166715).abs() < 1e-4, "{}", m.area());
}

#[test]
fn tds_camera_is_not_an_object_and_units_scale() {
    let m = load("3ds/CameraRollAnimWithChildObject.3ds");
    assert_eq!(object_names(&m), ["Box01", "Box02"]);
    assert_eq!(m.len(), 24);
    assert!(m.materials.is_empty() && m.triangle_material.iter().all(|&x| x == NO_MATERIAL));
    let mm = load_mesh(&data("3ds/CameraRollAnimWithChildObject.3ds"), LoadOptions { unit: Unit::Millimetre }).unwrap();
    assert_close(
        mm.bounds().max,
        [45.86894607543945, 23.076923370361328, 38.746437072753906].map(|v| v * 1e-3),
        1e-9,
        "max (mm)",
    );
    assert!((mm.area() - 30058.849346e-6).abs() < 1e-8);
}

#[test]
fn tds_rotating_cube_is_closed_and_keeps_its_local_matrix() {
    let m = load("3ds/RotatingCube.3DS");
    assert_eq!(m.len(), 12);
    assert!((m.area() - 18997.894255).abs() < 1e-2);
    assert!(signed_volume(&m) > 0.0, "3DS faces wind counter-clockwise seen from outside");
    let bytes = std::fs::read(data("3ds/RotatingCube.3DS")).unwrap();
    let file = lampyr::io::tds::parse_3ds(Path::new("RotatingCube.3DS"), &bytes).unwrap();
    let matrix = file.objects[0].local_matrix.expect("0x4160");
    assert!((matrix.w_axis.x - 3.9886035919189453).abs() < 1e-6 && (matrix.w_axis.y + 5.698005676269531).abs() < 1e-6);
    assert_eq!(file.objects[0].smoothing_groups.len(), 12);
}

// ---- OBJ ----

#[test]
fn obj_box_of_quads() {
    let m = load("obj/box.obj");
    assert_eq!(m.face_count(), 6);
    assert_eq!(m.len(), 12);
    assert_eq!(object_names(&m), ["1"]);
    assert_eq!(m.materials[0].name, "Default");
    assert_eq!(m.materials[0].diffuse, None);
    assert!((signed_volume(&m) - 1.0).abs() < 1e-12);
    assert!((m.area() - 6.0).abs() < 1e-12);
}

#[test]
fn obj_mtl_colours_and_a_material_missing_from_the_library() {
    let m = load("obj/cube_usemtl.obj");
    assert_eq!(m.len(), 12);
    let names: Vec<&str> = m.materials.iter().map(|x| x.name.as_str()).collect();
    assert_eq!(names, ["mtl3", "mtl", "mtl2"]);
    assert_eq!(m.materials[1].diffuse, Some([1.0; 3]));
    assert_eq!(m.materials[0].diffuse, None);
    assert!(
        m.warnings.iter().any(|w| w.contains("material 'mtl3' is not in the material library")),
        "{:?}",
        m.warnings
    );
    assert_eq!(m.triangle_material, [0, 0, 1, 1, 1, 2, 2, 2, 2, 1, 1, 1]);
    assert_eq!(m.bounds().max, DVec3::ONE);
}

#[test]
fn obj_groups_quad_and_triangles() {
    let m = load("obj/regr_3429812.obj");
    assert_eq!(object_names(&m), ["rectangle", "triangle1", "triangle2"]);
    assert_eq!(m.face_count(), 3);
    assert_eq!(m.triangle_face, [0, 0, 1, 2]);
    assert_eq!(m.triangle_object, [0, 0, 1, 2]);
    assert_eq!(m.materials[0].name, "Trim");
    assert_eq!(m.materials[0].diffuse, Some([1.0; 3]));
}

#[test]
fn obj_concave_polygon_with_a_bridge_keeps_its_area() {
    let m = load("obj/concave_polygon.obj");
    assert_eq!(m.face_count(), 1);
    assert_eq!(object_names(&m), ["default"]);
    // Newell's area of the 66-corner polygon, computed from the file: 0.2454966872 m².
    assert!((m.area() - 0.2454966872).abs() < 1e-9, "{}", m.area());
    assert_eq!(m.materials[0].diffuse, Some([0.141176, 0.184314, 0.411765]));
}

#[test]
fn obj_empty_material_name_crlf_and_missing_library() {
    let m = load("obj/empty_mat.obj");
    assert_eq!(m.len(), 256);
    assert_eq!(m.materials[0].name, "");
    assert_eq!(m.materials[0].diffuse, Some([0.8; 3]));
    let b = m.bounds();
    assert_close(b.max, [1.0, 2.802455, 1.0], 1e-12, "max");
    let crlf = load("obj/cube_mtllib_after_g.obj");
    assert_eq!(crlf.len(), 12);
    assert_eq!(object_names(&crlf), ["Object"]);
    assert!(
        crlf.warnings.iter().any(|w| w == "line 2: material library 'cube_mtllib_after_g.mat' not found"),
        "{:?}",
        crlf.warnings
    );
}

// ---- STL ----

#[test]
fn stl_binary_files_are_welded() {
    let max = load("stl/3DSMaxExport.STL");
    assert_eq!(max.len(), 2000);
    assert_eq!(max.vertices.len(), 1042);
    assert!((max.area() - 1734.415734).abs() < 1e-3);
    assert_close(max.bounds().min, [-27.370040893554688, -2.42812180519104, 9.698570251464844], 1e-9, "min");
    // 56 of the 1368 facets repeat a corner: they are dropped and counted.
    let spider = load("stl/Spider_binary.stl");
    assert_eq!(spider.len(), 1368 - 56);
    assert_eq!(spider.vertices.len(), 722);
    assert!(
        spider.warnings.iter().any(|w| w == "dropped 56 degenerate (zero-area) triangle(s)"),
        "{:?}",
        spider.warnings
    );
}

#[test]
fn stl_ascii_files() {
    let sphere = load("stl/sphereWithHole.stl");
    assert_eq!(sphere.len(), 285);
    assert_eq!(sphere.vertices.len(), 146);
    assert_eq!(object_names(&sphere), ["tinysphere_withhole"]);
    assert!((sphere.area() - 27.418721).abs() < 1e-5);
    let two = load("stl/triangle_with_two_solids.stl");
    assert_eq!(object_names(&two), ["testTriangle_1", "testTriangle_2"]);
    assert_eq!(two.triangle_object, [0, 1]);
    assert!((two.area() - 2.5).abs() < 1e-12);
}

// ---- PLY ----

#[test]
fn ply_cubes_ascii_and_binary() {
    for (name, faces) in [("ply/cube.ply", 6), ("ply/cube_binary.ply", 12)] {
        let m = load(name);
        assert_eq!(m.face_count(), faces, "{name}");
        assert_eq!(m.len(), 12, "{name}");
        assert!((signed_volume(&m) - 1.0).abs() < 1e-12, "{name}");
        assert_eq!(m.bounds().max, DVec3::ONE);
    }
    let uv = load("ply/cube_uv.ply");
    assert_eq!(uv.vertices.len(), 24);
    assert_eq!(uv.face_count(), 6);
    assert_close(uv.bounds().min, [-1.0, -1.000001, -1.0], 1e-9, "min");
    let colour = load("ply/float-color.ply");
    assert_eq!(colour.len(), 1);
    assert!((colour.area() - 0.5 * 100.0 * 200.0).abs() < 1e-9);
}

// ---- glTF ----

#[test]
fn gltf_glb_with_parent_rotation() {
    let m = load("gltf/BoxBadNormals.glb");
    assert_eq!(object_names(&m), ["nodes_1"]);
    assert_eq!(m.len(), 12);
    assert_eq!(m.materials[0].name, "Red");
    assert_eq!(m.materials[0].diffuse, Some([0.8, 0.0, 0.0]));
    assert_close(m.bounds().min, [-0.5; 3], 1e-12, "min");
    assert!((signed_volume(&m) - 1.0).abs() < 1e-9, "{}", signed_volume(&m));
}

#[test]
fn gltf_trs_node_with_external_buffer() {
    let m = load("gltf/AnimatedMorphCube.gltf");
    assert_eq!(object_names(&m), ["AnimatedMorphCube"]);
    assert_eq!(m.len(), 12);
    assert_eq!(m.materials[0].name, "Material");
    // Positions of ±0.01 scaled by 100: a cube of side 2.
    let b = m.bounds();
    assert_close(b.min, [-1.0; 3], 1e-5, "min");
    assert_close(b.max, [1.0; 3], 1e-5, "max");
    assert!((signed_volume(&m) - 8.0).abs() < 1e-3);
}

#[test]
fn gltf_rotation_and_embedded_buffer() {
    let cameras = load("gltf/Cameras.gltf");
    assert_eq!(cameras.len(), 2);
    // Rotation about x by the quaternion (-0.383, 0, 0, 0.92375): y = (0, 1 - 2·0.383², -2·0.383·0.92375).
    let b = cameras.bounds();
    assert_close(b.min, [0.0, 0.0, -0.7075925], 1e-6, "min");
    assert_close(b.max, [1.0, 0.706622, 0.0], 1e-6, "max");
    let skin = load("gltf/simple_skin.gltf");
    assert_eq!(object_names(&skin), ["node 0"]);
    assert_eq!(skin.len(), 8);
    assert!((skin.area() - 2.0).abs() < 1e-9);
}

#[test]
fn gltf_primitive_modes() {
    for n in ["04", "05", "06", "11", "12", "15"] {
        let m = load(&format!("gltf/Mesh_PrimitiveMode/Mesh_PrimitiveMode_{n}.gltf"));
        assert_eq!(m.len(), 2, "mode file {n}");
        assert!((m.area() - 1.0).abs() < 1e-12, "mode file {n}");
        for t in 0..2 {
            let [a, b, c] = m.triangle(t);
            assert!(triangle_cross(a, b, c).z > 0.0, "mode file {n}: triangle {t} faces away");
        }
    }
    let points = load_err("gltf/Mesh_PrimitiveMode/Mesh_PrimitiveMode_00.gltf");
    assert!(points.ends_with("holds no triangles (skipped 1 primitive(s) of mode Points (not triangles))"), "{points}");
}

#[test]
fn gltf_broken_real_files() {
    let inf = load_err("gltf/BoxWithInfinites.glb");
    assert!(
        inf.ends_with("BoxWithInfinites.glb: mesh 0 primitive 0: POSITION accessor 2 vertex 0 has coordinate -inf"),
        "{inf}"
    );
    let range = load_err("gltf/IndexOutOfRange/IndexOutOfRange.gltf");
    assert!(range.ends_with("IndexOutOfRange.gltf: mesh 0 primitive 0: triangle 0 uses vertex 255 of 24"), "{range}");
    let cycle = load_err("gltf/RecursiveNodes.gltf");
    assert!(cycle.contains("RecursiveNodes.gltf: node 0 is reached twice (from node 1)"), "{cycle}");
}

#[test]
fn obj_broken_real_files() {
    let zero = load_err("obj/malformed.obj");
    assert!(zero.ends_with("malformed.obj:28: face uses vertex 0 (OBJ counts vertices from 1)"), "{zero}");
    let bare = load_err("obj/malformed2.obj");
    assert!(bare.ends_with("malformed2.obj:23: face has 0 corners (at least 3 needed)"), "{bare}");
}

// ---- Broken inputs made from the real files ----

fn bytes(name: &str) -> Vec<u8> {
    std::fs::read(data(name)).unwrap()
}

fn err_of(name: &str, bytes: &[u8]) -> String {
    let format = Format::from_path(Path::new(name)).unwrap();
    load_mesh_bytes(Path::new(name), bytes, format, LoadOptions::default()).expect_err(name).to_string()
}

#[test]
fn truncated_files_are_errors_that_say_where() {
    let tds = bytes("3ds/test1.3ds");
    for cut in [3, 6, 100, 1000, 5000, tds.len() - 1] {
        let e = err_of("t.3ds", &tds[..cut]);
        assert!(
            e.starts_with("t.3ds: ")
                && (e.contains("chunk 0x4D4D at byte 0 has length 10654 but the file ends") || e.contains("too short")),
            "{cut}: {e}"
        );
    }
    let stl = bytes("stl/Spider_binary.stl");
    let e = err_of("s.stl", &stl[..stl.len() - 25]);
    assert_eq!(e, "s.stl: binary STL header says 1368 facets (68484 bytes) but the file has 68459 bytes");
    let ply = bytes("ply/cube_binary.ply");
    let e = err_of("c.ply", &ply[..ply.len() - 3]);
    assert!(
        e.starts_with("c.ply: list 'vertex_indices' says 3 entries, more than the bytes that remain (byte 434)"),
        "{e}"
    );
    let ascii = bytes("ply/cube.ply");
    let e = err_of("c.ply", &ascii[..ascii.len() - 4]);
    assert!(e.starts_with("c.ply:23: the body ends in the middle of an element"), "{e}");
    let glb = bytes("gltf/BoxBadNormals.glb");
    let e = err_of("b.glb", &glb[..glb.len() / 2]);
    assert!(e.starts_with("b.glb: GLB header says 1924 bytes but the file has 962"), "{e}");
}

#[test]
fn headers_claiming_four_billion_faces() {
    let mut stl = bytes("stl/3DSMaxExport.STL");
    stl[80..84].copy_from_slice(&4_000_000_000u32.to_le_bytes());
    assert!(err_of("m.stl", &stl).starts_with("m.stl: binary STL header says 4000000000 facets"));
    let ply = String::from_utf8(bytes("ply/cube.ply")).unwrap().replace("element face 6", "element face 4000000000");
    let e = err_of("c.ply", ply.as_bytes());
    assert!(e.starts_with("c.ply:17: element 'face' says 4000000000 items but only 61 bytes remain"), "{e}");
    let mut tds = bytes("3ds/fels.3ds");
    // The face chunk 0x4120 at byte 5622 stores 768 faces; claim 65535.
    tds[5628..5630].copy_from_slice(&65535u16.to_le_bytes());
    assert_eq!(err_of("f.3ds", &tds), "f.3ds: chunk 0x4120 at byte 5622 says 65535 faces but holds 962");
}

#[test]
fn corrupted_indices_and_coordinates_name_the_element() {
    // fels.3ds: faces start at byte 5622 + 8; set face 3's first index past the 386 vertices.
    let mut tds = bytes("3ds/fels.3ds");
    tds[5630 + 3 * 8..5630 + 3 * 8 + 2].copy_from_slice(&500u16.to_le_bytes());
    assert_eq!(err_of("f.3ds", &tds), "f.3ds: chunk 0x4120 at byte 5622: face 3 uses vertex 500 of 386");
    // Vertex 10's y in the 0x4110 chunk at byte 204.
    let mut tds = bytes("3ds/fels.3ds");
    tds[204 + 8 + 10 * 12 + 4..][..4].copy_from_slice(&f32::NAN.to_le_bytes());
    assert_eq!(err_of("f.3ds", &tds), "f.3ds: chunk 0x4110 at byte 204: vertex 10 has coordinate NaN");
    let obj = String::from_utf8(bytes("obj/box.obj")).unwrap().replace("f 6 7 8 5", "f 6 7 9 5");
    assert_eq!(err_of("box.obj", obj.as_bytes()), "box.obj:28: face uses vertex 9 of 8");
    let obj = String::from_utf8(bytes("obj/box.obj")).unwrap().replace("v 0.5 0.5 -0.5", "v 0.5 nan -0.5");
    assert_eq!(err_of("box.obj", obj.as_bytes()), "box.obj:17: vertex coordinate NaN is not finite");
    let mut stl = bytes("stl/3DSMaxExport.STL");
    stl[84 + 50 * 7 + 12 + 8..][..4].copy_from_slice(&f32::INFINITY.to_le_bytes());
    assert_eq!(err_of("m.stl", &stl), "m.stl: facet 7 at byte 434: corner 0 has coordinate inf");
    let ply = String::from_utf8(bytes("ply/cube.ply")).unwrap().replace("4 2 6 7 3", "4 2 6 8 3");
    assert_eq!(err_of("c.ply", ply.as_bytes()), "c.ply:22: face 4 uses vertex 8 of 8");
}

#[test]
fn garbage_and_empty_files_with_valid_extensions() {
    let garbage: Vec<u8> = (0..4096u32).map(|i| (i.wrapping_mul(2654435761) >> 11) as u8).collect();
    for (name, expected) in [
        ("g.3ds", "g.3ds: not a 3DS file: the first chunk is 0x"),
        ("g.obj", "g.obj:1: "),
        ("g.ply", "g.ply: not a PLY file"),
        ("g.stl", "g.stl: binary STL header says"),
        ("g.gltf", "g.gltf: not valid glTF JSON"),
        ("g.glb", "g.glb: not valid glTF JSON"),
    ] {
        let e = err_of(name, &garbage);
        assert!(e.starts_with(expected), "{e:?} should start with {expected:?}");
        assert_eq!(err_of(name, b""), format!("{name}: the file is empty"));
    }
}

#[test]
fn damaged_copies_never_panic() {
    // Every real file, cut at many lengths and with bytes overwritten: each load returns, and a
    // failure names the file.
    let files = [
        "3ds/test1.3ds",
        "3ds/fels.3ds",
        "obj/box.obj",
        "stl/Spider_binary.stl",
        "stl/sphereWithHole.stl",
        "ply/cube_binary.ply",
        "ply/cube_uv.ply",
        "gltf/BoxBadNormals.glb",
        "gltf/simple_skin.gltf",
    ];
    for name in files {
        let original = bytes(name);
        let ext = Path::new(name).extension().unwrap().to_str().unwrap();
        let label = format!("damaged.{ext}");
        let format = Format::from_path(Path::new(&label)).unwrap();
        let mut state = 0x2545F4914F6CDD1Du64;
        for round in 0..200 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let mut copy = original.clone();
            if round % 2 == 0 {
                copy.truncate((state % original.len() as u64) as usize);
            } else {
                for k in 0..4 {
                    let at = ((state >> (k * 16)) % copy.len() as u64) as usize;
                    copy[at] = (state >> (8 * k)) as u8;
                }
            }
            if let Err(e) = load_mesh_bytes(Path::new(&label), &copy, format, LoadOptions::default()) {
                assert!(e.to_string().starts_with(&label), "{e}");
            }
        }
    }
}

// ---- Writers: real files written in every format and read back ----

/// A triangle's object name, and its material's name and colour.
type Label = (String, Option<(String, Option<[f32; 3]>)>);

/// Per triangle: its object's name and its material's name and colour.
fn labels(mesh: &Mesh) -> Vec<Label> {
    (0..mesh.len())
        .map(|t| {
            let object = mesh.objects[mesh.triangle_object[t] as usize].name.clone();
            let material = mesh.materials.get(mesh.triangle_material[t] as usize).map(|m| (m.name.clone(), m.diffuse));
            (object, material)
        })
        .collect()
}

#[test]
fn real_files_survive_every_writer() {
    let dir = tempfile::tempdir().unwrap();
    for name in [
        "3ds/test1.3ds",
        "3ds/cubes_with_alpha.3DS",
        "obj/cube_usemtl.obj",
        "obj/box.obj",
        "obj/empty_mat.obj",
        "ply/cube.ply",
        "gltf/BoxBadNormals.glb",
        "stl/sphereWithHole.stl",
    ] {
        let original = load(name);
        for ext in ["obj", "ply", "stl", "3ds"] {
            let path = dir.path().join(format!("copy.{ext}"));
            lampyr::io::save_mesh(&path, &original).unwrap_or_else(|e| panic!("{name} as {ext}: {e}"));
            let read = load_mesh(&path, LoadOptions::default()).unwrap_or_else(|e| panic!("{name} as {ext}: {e}"));
            read.check().unwrap();
            let what = format!("{name} as .{ext}");
            assert_eq!(read.len(), original.len(), "{what}");
            assert!(
                (read.area() - original.area()).abs() <= 1e-6 * original.area(),
                "{what}: {} vs {}",
                read.area(),
                original.area()
            );
            let (a, b) = (read.bounds(), original.bounds());
            let size = b.extent().max_element();
            assert!(
                (a.min - b.min).abs().max_element() <= 1e-6 * size
                    && (a.max - b.max).abs().max_element() <= 1e-6 * size,
                "{what}"
            );
            assert!(
                (signed_volume(&read) - signed_volume(&original)).abs() <= 1e-5 * size.powi(3),
                "{what}: windings kept"
            );
            if ext != "stl" {
                assert_eq!(labels(&read), labels(&original), "{what}");
            }
            if ext == "obj" || ext == "ply" {
                assert_eq!(read.face_count(), original.face_count(), "{what}");
            }
            if ext == "obj" {
                assert_eq!(read.vertices, original.vertices, "{what}: exact decimals");
            }
        }
    }
}
