//! A corpus of broken files (tests/data/broken/, made by its make_corpus.py; the inputs that fuzzing
//! found are kept there too), each with the error it must give: the file's name, then the element
//! at fault (line, chunk and byte, face, accessor, key) and what is wrong. A few are odd but valid
//! (degenerate and non-manifold meshes): for those the test says what the engine does with them.
//! Every file of the corpus must be listed here, but the scene files, which the studies crate reads
//! (`crates/lampyr-study/tests/broken_scene_files.rs`).

#[path = "support/expected_errors.rs"]
mod expected_errors;

use std::path::{Path, PathBuf};

use lampyr::io::{load_mesh, LoadOptions};
use lampyr::lighting::{illuminance, IlluminanceParams, LightScene, SurfaceSource};
use lampyr::photometry::{IesFile, LdtFile};
use lampyr::progress::Silent;
use lampyr::{Mesh, Scene};

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/broken")
}

/// The error reading the file at `path` gives, by the reader its extension names.
fn error_of(path: &Path) -> String {
    let result: lampyr::Result<()> = match path.extension().and_then(|e| e.to_str()).unwrap_or("") {
        "ies" => IesFile::read(path).map(drop),
        "ldt" => LdtFile::read(path).map(drop),
        _ => load_mesh(path, LoadOptions::default()).map(drop),
    };
    match result {
        Ok(()) => "(read without error)".to_string(),
        Err(e) => e.to_string(),
    }
}

/// Each broken file and the message it must give after its path: `:LINE: ...` or `: ...`. A `…`
/// stands for any text (a path, the rest of a long list).
const BROKEN: &[(&str, &str)] = &[
    // 3DS: chunk ids and byte offsets.
    ("3ds/truncated.3ds", ": chunk 0x4D4D at byte 0 has length 96 but the file ends at byte 70"),
    ("3ds/chunk-overruns-parent.3ds", ": chunk 0x4110 at byte 36 has length 400 but its parent 0x4100 ends at byte 96"),
    ("3ds/face-count-overruns-chunk.3ds", ": chunk 0x4120 at byte 80 says 65535 faces but holds 1"),
    ("3ds/face-index-out-of-range.3ds", ": chunk 0x4120 at byte 80: face 0 uses vertex 3 of 3"),
    ("3ds/nan-vertex.3ds", ": chunk 0x4110 at byte 36: vertex 1 has coordinate NaN"),
    ("3ds/infinite-vertex.3ds", ": chunk 0x4110 at byte 36: vertex 2 has coordinate -inf"),
    ("3ds/zero-area.3ds", ": holds no triangles (dropped 1 degenerate (zero-area) triangle(s))"),
    ("3ds/garbage.3ds", ": not a 3DS file: the first chunk is 0xBB00, not 0x4D4D"),
    ("3ds/empty.3ds", ": the file is empty"),
    // OBJ: lines.
    ("obj/negative-index.obj", ":6: face uses vertex -9 but only 4 vertices precede it"),
    ("obj/index-out-of-range.obj", ":6: face uses vertex 5 of 4"),
    ("obj/index-zero.obj", ":5: face uses vertex 0 (OBJ counts vertices from 1)"),
    ("obj/nan-vertex.obj", ":3: vertex coordinate NaN is not finite"),
    ("obj/infinite-vertex.obj", ":2: vertex coordinate inf is not finite"),
    ("obj/zero-area.obj", ": holds no triangles (dropped 2 degenerate (zero-area) triangle(s))"),
    ("obj/truncated.obj", ":5: face has 2 corners (at least 3 needed)"),
    ("obj/garbage.obj", ":1: binary data (byte 0x00 at column 1) in a text file"),
    ("obj/empty.obj", ": the file is empty"),
    // STL: facets and bytes, or lines.
    ("stl/truncated-binary.stl", ": binary STL header says 2 facets (184 bytes) but the file has 150 bytes"),
    ("stl/four-billion-facets.stl", ": binary STL header says 4000000000 facets (200000000084 bytes) but the file has 134 bytes"),
    ("stl/nan-binary.stl", ": facet 1 at byte 134: corner 2 has coordinate NaN"),
    ("stl/infinite-ascii.stl", ":6: vertex coordinate inf is not finite"),
    ("stl/truncated-ascii.stl", ": the file ends inside the facet of line 2"),
    ("stl/zero-area.stl", ": holds no triangles (dropped 1 degenerate (zero-area) triangle(s))"),
    ("stl/garbage.stl", ": binary STL header says 3811011760 facets (190550588084 bytes) but the file has 512 bytes"),
    ("stl/empty.stl", ": the file is empty"),
    // PLY: lines (ASCII) or bytes (binary), and the element.
    ("ply/negative-index.ply", ":13: face 0 uses vertex -1 of 3"),
    ("ply/nan-vertex.ply", ":11: vertex 1 has coordinate NaN"),
    ("ply/truncated.ply", ":12: the body ends in the middle of an element"),
    ("ply/four-billion-faces.ply", ": element 'face' says 4000000000 items but only 13 bytes remain (at least 4000000000 needed) (byte 214)"),
    ("ply/index-out-of-range.ply", ": face 0 uses vertex 7 of 3 (byte 214)"),
    ("ply/nan-float-index.ply", ": face 0 uses vertex NaN of 3 (byte 212)"),
    ("ply/garbage.ply", ": not a PLY file (it does not start with a 'ply' line)"),
    ("ply/empty.ply", ": the file is empty"),
    // glTF: nodes, meshes, primitives and accessors.
    ("gltf/node-cycle.gltf", ": node 1 is reached twice (from node 2): the node graph has a cycle or a shared child"),
    ("gltf/nodes-nest-too-deep.gltf", ": nodes nest deeper than 256 levels (at node 256)"),
    ("gltf/nan-position.gltf", ": mesh 0 primitive 0: POSITION accessor 0 vertex 2 has coordinate NaN"),
    ("gltf/node-scale-overflows.gltf", ": mesh 0 primitive 0: vertex 0 is not finite once transformed by node 9"),
    ("gltf/index-out-of-range.gltf", ": mesh 0 primitive 0: triangle 0 uses vertex 9 of 3"),
    ("gltf/negative-index.gltf", ": not valid glTF JSON: invalid type: integer `-1`, expected index into child of root at line 38 column 13"),
    ("gltf/accessor-count-overruns-view.gltf", ": mesh 0 primitive 0: accessor 0 has 4000000000 elements of 12 bytes (stride 12) from byte 0, more than buffer view 0 holds (36 bytes)"),
    ("gltf/instancing-bomb.gltf", ": the scene instances 104857600 vertices and 34952500 triangles (3199 MiB), more than this file may (16777531 vertices, 16780996 triangles)"),
    ("gltf/fuzz-position-accessor-out-of-range.gltf", ": invalid glTF: meshes[0].primitives[0].attributes.POSITION: accessor 5 of 2"),
    ("gltf/truncated.glb", ": GLB header says 52 bytes but the file has 30"),
    ("gltf/garbage.glb", ": not valid glTF JSON: expected value at line 1 column 1"),
    ("gltf/empty.gltf", ": the file is empty"),
    // IES and EULUMDAT: lines.
    ("ies/truncated.ies", ":11: expected 3 candela values, found 1"),
    ("ies/negative-candela.ies", ":11: candela value -20 (horizontal angle 0°, vertical angle 45°) is negative"),
    ("ies/nan-candela.ies", ":11: expected candela values (value 2 of 3), found 'nan'"),
    ("ies/two-billion-angles.ies", ":9: expected 2000000000 vertical angles, found 7"),
    ("ies/angles-out-of-order.ies", ":9: vertical angles must increase: 90° (value 2) is followed by 45°"),
    ("ies/garbage.ies", ":1: binary data (character U+0000 at column 1) in a text file"),
    ("ies/empty.ies", ": empty file"),
    ("eulumdat/truncated.ldt", ":33: expected 10 direct ratios, found 6"),
    ("eulumdat/four-billion-lamp-sets.ldt", ":26: 4000000000 lamp sets need 24000000000 lines, found 23"),
    ("eulumdat/negative-intensity.ldt", ":48: luminous intensity -50 (C 0°, γ 45°) is negative"),
    ("eulumdat/infinite-intensity.ldt", ":48: expected luminous intensities (value 2 of 3), found 'inf'"),
    ("eulumdat/garbage.ldt", ":1: binary data (character U+0000 at column 1) in a text file"),
    ("eulumdat/empty.ldt", ":1: expected the company identification on line 1, found the end of the file"),
];

#[test]
fn every_broken_file_gives_its_error_naming_the_file_and_the_element() {
    let wrong = expected_errors::mismatches(&corpus(), BROKEN, error_of);
    assert!(wrong.is_empty(), "{} of {} files gave another message:\n{}", wrong.len(), BROKEN.len(), wrong.join("\n"));
}

#[test]
fn every_file_of_the_corpus_is_checked() {
    let mut files = Vec::new();
    for dir in std::fs::read_dir(corpus()).unwrap() {
        let dir = dir.unwrap();
        // Scene files are read by the studies crate: crates/lampyr-study/tests/broken_scene_files.rs.
        if !dir.file_type().unwrap().is_dir() || dir.file_name() == "scene" {
            continue;
        }
        for file in std::fs::read_dir(dir.path()).unwrap() {
            let file = file.unwrap().file_name().into_string().unwrap();
            files.push(format!("{}/{file}", dir.file_name().into_string().unwrap()));
        }
    }
    let listed: Vec<&str> = BROKEN.iter().map(|c| c.0).chain(ODD_BUT_VALID).collect();
    let unlisted: Vec<&String> = files.iter().filter(|f| !listed.contains(&f.as_str())).collect();
    assert!(unlisted.is_empty(), "files of the corpus that no test reads: {unlisted:?}");
    assert_eq!(files.len(), listed.len(), "files listed that the corpus lacks");
}

/// Files that are odd but valid, checked one by one below.
const ODD_BUT_VALID: [&str; 2] = ["obj/some-degenerate.obj", "obj/non-manifold.obj"];

fn load(name: &str) -> Mesh {
    let mesh = load_mesh(&corpus().join(name), LoadOptions::default()).unwrap();
    mesh.check().unwrap();
    mesh
}

#[test]
fn degenerate_triangles_are_dropped_and_counted() {
    // One good triangle, one through three collinear corners and one with a corner twice.
    let mesh = load("obj/some-degenerate.obj");
    assert_eq!(mesh.triangles, [[0, 1, 2]]);
    assert_eq!(mesh.warnings, ["dropped 2 degenerate (zero-area) triangle(s)"]);
    assert_eq!(mesh.area(), 0.5);
}

#[test]
fn non_manifold_meshes_are_read_as_they_are_and_lit() {
    // Three triangles on the edge 1–2 (a fin) and the first given twice: all four are kept, with no
    // warning; the engine needs no manifold (each triangle is a surface of its own).
    let mesh = load("obj/non-manifold.obj");
    assert_eq!(mesh.triangles, [[0, 1, 2], [1, 0, 3], [0, 1, 4], [0, 1, 2]]);
    assert!(mesh.warnings.is_empty(), "{:?}", mesh.warnings);
    assert_eq!(mesh.area(), 2.0);
    let scene = Scene::new(&[&mesh]);
    scene.bvh.validate().unwrap();
    // Lit by 1 lm/m² from every triangle, a point far above sees the three triangles in z = 0 that
    // face up, the repeated one twice (two surfaces in one place both emit; neither hides the other);
    // the fin faces −y and sends nothing up. E → M A / (π d²) as d grows, A = 3 × 0.5 m².
    let exitance = vec![1.0; mesh.len()];
    let lights = LightScene::new(&[SurfaceSource { mesh: &mesh, exitance: &exitance }], &[], vec![]).unwrap();
    let d = 100.0;
    let points = [(lampyr::geometry::DVec3::new(0.25, 0.25, d), -lampyr::geometry::DVec3::Z)];
    let e = illuminance(&lights, &points, &IlluminanceParams::default(), &Silent).unwrap()[0];
    let far = 1.5 / (std::f64::consts::PI * d * d);
    assert!((e / far - 1.0).abs() < 1e-3, "{e} against {far}");
}
