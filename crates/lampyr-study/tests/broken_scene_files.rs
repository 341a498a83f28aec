//! The broken scene files of the corpus (`crates/lampyr/tests/data/broken/scene/`, made by its
//! `make_corpus.py`), each with the error it must give: the file's name, the line and the key at
//! fault, and what is wrong. Every scene file of the corpus must be listed here.

#[path = "../../lampyr/tests/support/expected_errors.rs"]
mod expected_errors;

use std::path::{Path, PathBuf};

use lampyr_study::scene_file::SceneFile;

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../lampyr/tests/data/broken/scene")
}

/// Each broken file and the message it must give after its path: `:LINE: ...` or `: ...`. A `…`
/// stands for any text (a path, the rest of a long list).
const BROKEN: &[(&str, &str)] = &[
    ("misspelt-key.toml", ":4: surface[0].emmit: unknown field `emmit`, expected one of `name`, …"),
    ("negative-flux.toml", ":4: surface[0].emit.flux_lm: must be positive, got -800"),
    ("nan-flux.toml", ":4: surface[0].emit.flux_lm: must be positive, got NaN"),
    ("broken-toml.toml", ":5: unclosed array table, expected `]`"),
    ("huge-grid.toml", ":10: receiver[0].cells: asks for 100000 × 100000 points, more than the 10000000 a receiver may have"),
    ("missing-mesh.toml", ":3: surface[0].mesh: …no-such-lamp.obj: No such file or directory (os error 2)"),
    ("broken-mesh.toml", ":3: surface[0].mesh: …nan-vertex.obj:3: vertex coordinate NaN is not finite"),
    ("too-many-points.toml", ":18: receiver[2]: takes the scene's receivers to 27000000 points, more than the 20000000 a scene may have"),
    ("too-many-cells.toml", ":16: surface[3].generator: takes the scene's generated cells to 27000000, more than the 20000000 a scene may have"),
    ("garbage.toml", ": is not UTF-8 text (byte 1 is not)"),
    ("empty.toml", ": nothing emits: give a surface an emit table, or add a point_source"),
];

#[test]
fn every_broken_scene_file_gives_its_error_naming_the_file_line_and_key() {
    let wrong =
        expected_errors::mismatches(&corpus(), BROKEN, |path| match SceneFile::read(path).and_then(|s| s.build()) {
            Ok(_) => "(read without error)".to_string(),
            Err(e) => e.to_string(),
        });
    assert!(wrong.is_empty(), "{} of {} files gave another message:\n{}", wrong.len(), BROKEN.len(), wrong.join("\n"));
}

#[test]
fn every_scene_file_of_the_corpus_is_checked() {
    let mut files: Vec<String> =
        std::fs::read_dir(corpus()).unwrap().map(|f| f.unwrap().file_name().into_string().unwrap()).collect();
    files.sort();
    let mut listed: Vec<String> = BROKEN.iter().map(|c| c.0.to_string()).collect();
    listed.sort();
    assert_eq!(files, listed);
}
