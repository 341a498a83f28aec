//! End-to-end tests of the `lampyr` binary in temporary folders.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn lampyr(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lampyr")).args(args).output().expect("the binary runs")
}

fn json(out: &Output) -> serde_json::Value {
    assert!(out.status.success(), "failed: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("valid JSON on stdout")
}

/// A unit square at height z, facing up or down, as OBJ.
fn square(dir: &Path, name: &str, z: f64, up: bool) -> PathBuf {
    let order = if up { "f 1 2 3 4" } else { "f 4 3 2 1" };
    let text = format!("v -0.5 -0.5 {z}\nv 0.5 -0.5 {z}\nv 0.5 0.5 {z}\nv -0.5 0.5 {z}\n{order}\n");
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn view_factor_between_parallel_squares_matches_the_closed_form() {
    let dir = tempfile::tempdir().unwrap();
    let from = square(dir.path(), "from.obj", 0.0, true);
    let to = square(dir.path(), "to.obj", 1.0, false);
    let v = json(&lampyr(&["view-factor", from.to_str().unwrap(), to.to_str().unwrap(), "--json"]));
    let f = v["view_factor"].as_f64().unwrap();
    assert!((f - 0.199_824_9).abs() < 1e-6, "{f}");
    assert_eq!(v["method"], "analytic");
    assert!((v["from_area_m2"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    assert!((v["to_area_m2"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    assert!(v["seconds"].as_f64().unwrap() >= 0.0);
}

#[test]
fn the_analytic_method_says_whether_it_is_exact_and_else_the_subdivision_and_error() {
    let dir = tempfile::tempdir().unwrap();
    let from = square(dir.path(), "from.obj", 0.0, true);
    let to = square(dir.path(), "to.obj", 1.0, false);
    let (from, to) = (from.to_str().unwrap(), to.to_str().unwrap());
    let out = lampyr(&["view-factor", from, to]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("exact: no pair is shaded"), "{text}");
    // A 0.3 m square halfway shades part of the view: integrated over the source.
    let blocker = dir.path().join("blocker.obj");
    std::fs::write(&blocker, "v -0.15 -0.15 0.5\nv 0.15 -0.15 0.5\nv 0.15 0.15 0.5\nv -0.15 0.15 0.5\nf 1 2 3 4\n")
        .unwrap();
    let blocker = blocker.to_str().unwrap();
    let out = lampyr(&["view-factor", from, to, "-b", blocker]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("pairs shaded, integrated over the source at subdivision"), "{text}");
    assert!(text.contains("(automatic): estimated error ±"), "{text}");
    let v = json(&lampyr(&["view-factor", from, to, "-b", blocker, "--json"]));
    let converged = json(&lampyr(&["view-factor", from, to, "-b", blocker, "--source-subdivision", "48", "--json"]));
    let (f, error, fine) = (
        v["view_factor"].as_f64().unwrap(),
        v["error_estimate"].as_f64().unwrap(),
        converged["view_factor"].as_f64().unwrap(),
    );
    assert!(v["shaded_pairs"].as_u64().unwrap() > 0 && error > 0.0);
    assert!((f - fine).abs() <= error, "{f} ± {error:e} against {fine}");
    assert!(converged["error_estimate"].as_f64().unwrap() < error / 10.0);
    let free = json(&lampyr(&["view-factor", from, to, "--json"]));
    assert!(free["error_estimate"].is_null() && free["shaded_pairs"] == 0);
}

#[test]
fn a_mesh_s_view_factor_to_itself_by_rays_says_its_standard_error() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("groove.obj");
    std::fs::write(&path, "v 0 -10 0\nv 1 -10 0\nv 1 10 0\nv 0 10 0\nv 0 -10 1\nv 0 10 1\nf 1 2 3 4\nf 1 4 6 5\n")
        .unwrap();
    let p = path.to_str().unwrap();
    let out = lampyr(&["view-factor", p, p, "-m", "hemisphere", "--samples", "4096", "--json"]);
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(stderr.contains("the view factor of a mesh to itself: 4 source triangles, 7 points each"), "{stderr}");
    let v = json(&out);
    let accuracy = v["accuracy"].as_str().unwrap();
    // 4 triangles × 7 points (one point set a triangle: the source is part of the target).
    assert!(accuracy.starts_with("sampled: 28 points (subdivision 1) of 4096 rays"), "{accuracy}");
    let f = v["view_factor"].as_f64().unwrap();
    let analytic = json(&lampyr(&["view-factor", p, p, "--json"]))["view_factor"].as_f64().unwrap();
    let sigma = (f * (1.0 - f) / (28.0 * 4096.0)).sqrt();
    assert!((f - analytic).abs() < 5.0 * sigma + 2e-3, "{f} against {analytic} (σ {sigma:e})");
}

#[test]
fn a_blocker_that_covers_the_receiver_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let from = square(dir.path(), "from.obj", 0.0, true);
    let to = square(dir.path(), "to.obj", 1.0, false);
    // A 4 m × 4 m plate halfway hides the whole receiver from the whole emitter.
    let blocker = dir.path().join("blocker.obj");
    std::fs::write(&blocker, "v -2 -2 0.5\nv 2 -2 0.5\nv 2 2 0.5\nv -2 2 0.5\nf 1 2 3 4\n").unwrap();
    for method in ["analytic", "hemicube", "hemisphere"] {
        let v = json(&lampyr(&[
            "view-factor",
            from.to_str().unwrap(),
            to.to_str().unwrap(),
            "--blocker",
            blocker.to_str().unwrap(),
            "--method",
            method,
            "--json",
        ]));
        let f = v["view_factor"].as_f64().unwrap();
        assert!(f.abs() < 1e-9, "{method}: {f}");
    }
}

#[test]
fn sampling_methods_agree_with_the_analytic_one() {
    let dir = tempfile::tempdir().unwrap();
    let from = square(dir.path(), "from.obj", 0.0, true);
    let to = square(dir.path(), "to.obj", 1.0, false);
    for method in ["hemicube", "cubic-tetrahedron", "hemisphere"] {
        let v = json(&lampyr(&["view-factor", from.to_str().unwrap(), to.to_str().unwrap(), "-m", method, "--json"]));
        let f = v["view_factor"].as_f64().unwrap();
        assert!((f - 0.199_825).abs() < 0.005 * 0.199_825, "{method}: {f}");
    }
}

#[test]
fn a_v_groove_sees_itself() {
    // Two 1 m × 20 m plates meeting at 90° along the y axis, faces inward: for infinitely long
    // plates F_12 = 1 − sin 45° = 0.29289, so the groove's view factor to itself is that value
    // (each plate sees only the other); the ends lower it slightly.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("groove.obj");
    std::fs::write(&path, "v 0 -10 0\nv 1 -10 0\nv 1 10 0\nv 0 10 0\nv 0 -10 1\nv 0 10 1\nf 1 2 3 4\nf 1 4 6 5\n")
        .unwrap();
    let p = path.to_str().unwrap();
    let v = json(&lampyr(&["view-factor", p, p, "--json"]));
    let f = v["view_factor"].as_f64().unwrap();
    let infinite = 1.0 - std::f64::consts::FRAC_1_SQRT_2;
    assert!(f < infinite && f > infinite - 0.02, "{f}");
    assert!((v["from_area_m2"].as_f64().unwrap() - 40.0).abs() < 1e-9);
}

#[test]
fn validate_reports_every_case() {
    let v = json(&lampyr(&["validate", "--only", "analytic", "--json"]));
    let cases = v.as_array().unwrap();
    assert!(cases.len() >= 10);
    for c in cases {
        let e = c["relative_error"].as_f64().unwrap();
        assert!(e.abs() < 1e-6, "{c}");
    }
}

#[test]
fn mesh_info_describes_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("two.obj");
    std::fs::write(
        &path,
        "o first\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\no second\nv 0 0 1\nv 2 0 1\nv 0 2 1\nf 5 6 7\n",
    )
    .unwrap();
    let v = json(&lampyr(&["mesh", "info", path.to_str().unwrap(), "--json"]));
    assert_eq!(v["triangles"], 3);
    assert!((v["area_m2"].as_f64().unwrap() - 3.0).abs() < 1e-12);
    let names: Vec<&str> = v["objects"].as_array().unwrap().iter().map(|o| o["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["first", "second"]);
    // Millimetres: the areas scale by 1e-6.
    let v = json(&lampyr(&["mesh", "info", path.to_str().unwrap(), "--unit", "mm", "--json"]));
    assert!((v["area_m2"].as_f64().unwrap() - 3e-6).abs() < 1e-18);
}

#[test]
fn a_broken_file_names_the_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.obj");
    std::fs::write(&path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n").unwrap();
    let out = lampyr(&["mesh", "info", path.to_str().unwrap()]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.starts_with("lampyr: "), "{err}");
    assert!(err.contains("bad.obj:4"), "{err}");
}

/// A closed cube of side 1 as OBJ, faces inward.
fn inward_cube(dir: &Path) -> PathBuf {
    let path = dir.join("cube.obj");
    let mut text = String::new();
    for k in 0..8 {
        text += &format!("v {} {} {}\n", k & 1, (k >> 1) & 1, (k >> 2) & 1);
    }
    for f in [[2, 4, 3, 1], [7, 8, 6, 5], [5, 6, 2, 1], [4, 8, 7, 3], [3, 7, 5, 1], [6, 8, 4, 2]] {
        text += &format!("f {} {} {} {}\n", f[0], f[1], f[2], f[3]);
    }
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn matrix_of_a_closed_cube_is_closed_and_reciprocal() {
    let dir = tempfile::tempdir().unwrap();
    let cube = inward_cube(dir.path());
    let csv = dir.path().join("f.csv");
    let out =
        lampyr(&["view-factor-matrix", cube.to_str().unwrap(), "--patch-size", "0.5", "-o", csv.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<Vec<String>> = text.lines().skip(1).map(|l| l.split(',').map(str::to_owned).collect()).collect();
    assert_eq!(rows.len(), 24);
    let areas: Vec<f64> = rows.iter().map(|r| r[2].parse().unwrap()).collect();
    let f: Vec<Vec<f64>> = rows.iter().map(|r| r[3..].iter().map(|v| v.parse().unwrap()).collect()).collect();
    for (i, row) in f.iter().enumerate() {
        let sum: f64 = row.iter().sum();
        assert!((sum - 1.0).abs() < 1e-9, "row {i}: {sum}");
        for j in 0..24 {
            assert!((areas[i] * row[j] - areas[j] * f[j][i]).abs() < 1e-12);
        }
    }
    // NPY: header, shape and the same numbers.
    let npy = dir.path().join("f.npy");
    let out =
        lampyr(&["view-factor-matrix", cube.to_str().unwrap(), "--patch-size", "0.5", "-o", npy.to_str().unwrap()]);
    assert!(out.status.success());
    let bytes = std::fs::read(&npy).unwrap();
    assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00");
    let header_len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    let header = std::str::from_utf8(&bytes[10..10 + header_len]).unwrap();
    assert!(header.contains("'shape': (24, 24)"), "{header}");
    assert_eq!((10 + header_len) % 64, 0);
    let first = f64::from_le_bytes(bytes[10 + header_len + 8..10 + header_len + 16].try_into().unwrap());
    assert!((first - f[0][1]).abs() < 1e-15);
    assert!(dir.path().join("f_areas.npy").exists());
    // Per surface: one surface (the cube), F = 1.
    let out = lampyr(&["view-factor-matrix", cube.to_str().unwrap(), "--per-surface", "-o", csv.to_str().unwrap()]);
    assert!(out.status.success());
    let text = std::fs::read_to_string(&csv).unwrap();
    let row: Vec<&str> = text.lines().nth(1).unwrap().split(',').collect();
    assert!((row[3].parse::<f64>().unwrap() - 1.0).abs() < 1e-9, "{row:?}");
}

#[test]
fn every_command_that_writes_checks_its_output_before_any_work() {
    // A path under a regular file can be written by no one, root included.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("somefile");
    std::fs::write(&file, "not a folder").unwrap();
    let square = square(dir.path(), "lamp.obj", 0.0, false);
    let cube = inward_cube(dir.path());
    let (lamp, cube, under) = (square.to_str().unwrap(), cube.to_str().unwrap(), file.join("out"));
    let under = under.to_str().unwrap();
    let (ies, csv, obj) = (format!("{under}.ies"), format!("{under}.csv"), format!("{under}.obj"));
    let ldt = ugr_sample(11);
    let ldt = ldt.to_str().unwrap();
    let commands: [Vec<&str>; 6] = [
        // The default scene computes for many seconds before it writes.
        vec!["run", "-o", under],
        vec!["room", "-o", under],
        vec!["photometry", lamp, "--flux", "100", "-o", &ies],
        vec!["view-factor-matrix", cube, "-o", &csv],
        vec!["lamp", "spiral", "--preset", "23W", "-o", &obj],
        vec!["ugr", ldt, "-o", &csv],
    ];
    for args in commands {
        let start = std::time::Instant::now();
        let out = lampyr(&args);
        let seconds = start.elapsed().as_secs_f64();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.starts_with("lampyr: cannot write"), "{args:?}: {err}");
        assert!(err.contains("somefile"), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?}");
        assert!(seconds < 5.0, "{args:?}: the error came after {seconds:.1} s");
    }
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "not a folder");
}

/// The last line of stdout, and the two counts of a verdict "K of N within tolerance".
fn verdict(out: &Output) -> (usize, usize) {
    let stdout = String::from_utf8_lossy(&out.stdout);
    let last = stdout.lines().last().unwrap_or_default().to_string();
    let counts = last.strip_suffix(" within tolerance").and_then(|c| c.split_once(" of "));
    let (k, n) = counts.unwrap_or_else(|| panic!("no verdict: {last:?}"));
    (k.parse().unwrap(), n.parse().unwrap())
}

#[test]
fn validate_ends_with_a_verdict_and_fails_when_a_result_misses_its_tolerance() {
    let out = lampyr(&["validate", "--only", "analytic"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let (k, n) = verdict(&out);
    assert!(n >= 10 && k == n, "{k} of {n}");
    // Hemicubes of 4 pixels a face edge miss their 0.5 %.
    let out = lampyr(&["validate", "--only", "hemicube", "--resolution", "4"]);
    assert_eq!(out.status.code(), Some(1));
    let (k, n) = verdict(&out);
    assert!(n >= 10 && k < n, "{k} of {n}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.starts_with("lampyr: ") && err.contains(&format!("{} outside tolerance", n - k)), "{err}");
}

#[test]
fn negative_numbers_reach_lampyr_s_own_checks() {
    let dir = tempfile::tempdir().unwrap();
    let lamp = square(dir.path(), "lamp.obj", 0.0, false);
    let (lamp, ies) = (lamp.to_str().unwrap(), dir.path().join("lamp.ies"));
    let ies = ies.to_str().unwrap();
    let out_dir = dir.path().join("room");
    let room = out_dir.to_str().unwrap();
    for (args, says) in [
        (vec!["photometry", lamp, "--flux", "-5", "-o", ies], "the flux must be positive and finite, got -5"),
        (vec!["room", "--ceiling", "-0.5", "-o", room], "--ceiling is a reflectance between 0 and 1, got -0.5"),
        (vec!["room", "--flux", "-1500", "-o", room], "--flux must be positive, got -1500 lm"),
    ] {
        let out = lampyr(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.starts_with("lampyr: ") && err.contains(says), "{args:?}: {err}");
        assert!(!err.contains("'--"), "{args:?}: clap's tip: {err}");
    }
    assert!(!dir.path().join("lamp.ies").exists());
}

#[test]
fn pixel_count_warns_on_every_use() {
    let dir = tempfile::tempdir().unwrap();
    let from = square(dir.path(), "from.obj", 0.0, true);
    let to = square(dir.path(), "to.obj", 1.0, false);
    let cube = inward_cube(dir.path());
    let csv = dir.path().join("f.csv");
    let (from, to, cube, csv) =
        (from.to_str().unwrap(), to.to_str().unwrap(), cube.to_str().unwrap(), csv.to_str().unwrap());
    let out = lampyr(&["view-factor", from, to, "-m", "pixel-count", "--json"]);
    let v = json(&out);
    let warning = v["warning"].as_str().expect("a warning in the JSON").to_string();
    assert!(warning.contains("biased") && warning.contains("--method analytic"), "{warning}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(&format!("lampyr: warning: {warning}")), "{err}");
    // The text output, the matrix and the catalogue warn too.
    for args in [
        vec!["view-factor", from, to, "-m", "pixel-count"],
        vec!["view-factor-matrix", cube, "-m", "pixel-count", "--resolution", "32", "-o", csv],
        vec!["validate", "--only", "pixel-count", "--resolution", "32"],
    ] {
        let out = lampyr(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{args:?}: {err}");
        assert!(err.contains(&format!("lampyr: warning: {warning}")), "{args:?}: {err}");
    }
    // The exact method warns of nothing.
    let out = lampyr(&["view-factor", from, to, "--json"]);
    assert!(json(&out)["warning"].is_null());
    assert!(!String::from_utf8_lossy(&out.stderr).contains("warning"));
}

/// `--device gpu` on an adapter that renders in software (Mesa's llvmpipe, where the machine has
/// no graphics card) says so before the work, and on a graphics card says nothing of it.
#[cfg(feature = "gpu")]
#[test]
fn a_software_graphics_adapter_is_named_before_the_work() {
    // The adapter the command will find: the same environment (WGPU_BACKEND) in this process.
    let gpu = match lampyr::gpu::Gpu::shared() {
        Ok(gpu) => gpu,
        Err(e) if std::env::var_os("LAMPYR_REQUIRE_GPU").is_none() => {
            eprintln!("skipping the GPU test: {e}");
            return;
        }
        Err(e) => panic!("LAMPYR_REQUIRE_GPU is set and there is no GPU: {e}"),
    };
    let name = gpu.description().to_ascii_lowercase();
    let software = name.contains("llvmpipe") || name.contains("lavapipe") || name.contains("software");
    let dir = tempfile::tempdir().unwrap();
    let cube = inward_cube(dir.path());
    let csv = dir.path().join("f.csv");
    let (cube, csv) = (cube.to_str().unwrap(), csv.to_str().unwrap());
    let out =
        lampyr(&["view-factor-matrix", cube, "-m", "hemicube", "--resolution", "16", "--device", "gpu", "-o", csv]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    let note = err.lines().find(|l| l.starts_with("lampyr: note: the graphics adapter"));
    assert_eq!(note.is_some(), software, "{name}: {err}");
    if let Some(note) = note {
        assert!(note.contains(&gpu.description()) && note.contains("slower than --device cpu"), "{note}");
        // Before the work: ahead of the matrix's own report.
        assert!(err.find(note).unwrap() < err.find("rendered on the GPU").unwrap(), "{err}");
    }
}

/// The README's error example is the command's own message; the default output folders of
/// `lampyr run` and `lampyr room` are kept out of git.
#[test]
fn the_readme_shows_the_real_error_and_git_ignores_the_default_outputs() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let (_, after) = readme.split_once("`lampyr mesh info bad.obj` prints").expect("the README's error example");
    let shown = after.split("```text\n").nth(1).and_then(|b| b.split("\n```").next()).expect("a text block");
    let dir = tempfile::tempdir().unwrap();
    // The README's bad.obj: its fourth line, `f 1 2 9`, names a vertex it does not have.
    std::fs::write(dir.path().join("bad.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_lampyr"))
        .args(["mesh", "info", "bad.obj"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(String::from_utf8_lossy(&out.stderr).trim_end(), shown);
    let ignored = std::fs::read_to_string(root.join(".gitignore")).unwrap();
    for folder in ["lampyr-out/", "lampyr-room/"] {
        assert!(ignored.lines().any(|l| l == folder), ".gitignore lacks {folder}");
    }
}

fn ugr_sample(n: usize) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../lampyr/tests/data/ugr/sample_{n:02}.ldt"))
}

#[test]
fn ugr_prints_a_luminaires_table_and_writes_it_as_csv() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("table.csv");
    let file = ugr_sample(11);
    let out = lampyr(&["ugr", file.to_str().unwrap(), "-o", csv.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(text.contains("UGR table of sample_11 (CIE 190; 650 lm from each luminaire"), "{text}");
    // Relux prints 13.2 and 14.8 too for the 4H × 8H room at 70/50/20, crosswise and endwise.
    let row = text.lines().find(|l| l.starts_with("4H × 8H")).expect("the 4H × 8H row");
    let cells: Vec<&str> = row.split_whitespace().collect();
    assert_eq!(cells[3], "13.2", "{row}");
    assert_eq!(cells[8], "14.8", "{row}");
    let written = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(written.lines().count(), 20);
    assert!(written.lines().nth(11).unwrap().starts_with("4,8,13.19,"), "{written}");
    assert!(!text.contains("the file declares"), "{text}");
    // A file whose intensities integrate to 0.7 % more than the flux it declares says so.
    let out = lampyr(&["ugr", ugr_sample(1).to_str().unwrap()]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("12417 lm from each luminaire"), "{text}");
    assert!(text.contains("the file declares 12334 lm, lamps × LORL"), "{text}");
    // The same numbers as JSON.
    let v = json(&lampyr(&["ugr", file.to_str().unwrap(), "--json"]));
    assert_eq!(v["rooms"].as_array().unwrap().len(), 19);
    let cell = v["rooms"][10]["ugr"][0].as_f64().unwrap();
    assert!((cell - 13.2).abs() < 0.05, "{cell}");
    assert_eq!(v["columns"][5], "endwise 70/50/20");
    // A file without a luminous area, a spacing that fits no room: errors that say so.
    let point = dir.path().join("point.ies");
    std::fs::write(&point, "IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 3 1 1 2 0 0 0\n1 1 100\n0 45 90\n0\n100 100 50\n")
        .unwrap();
    let out = lampyr(&["ugr", point.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("point.ies: its luminous opening is 0 × 0 × 0 m, a point: UGR needs the luminous area"),
        "{err}"
    );
    let out = lampyr(&["ugr", file.to_str().unwrap(), "--spacing-to-height", "0.3"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("spacing-to-height ratio 0.3 must divide every standard room"), "{err}");
}

#[test]
fn a_sparse_matrix_keeps_the_entries_above_its_threshold_and_says_what_each_row_lost() {
    let dir = tempfile::tempdir().unwrap();
    let cube = inward_cube(dir.path());
    let (cube, csv, mtx) = (cube.to_str().unwrap(), dir.path().join("f.csv"), dir.path().join("f.mtx"));
    let dense = lampyr(&["view-factor-matrix", cube, "--patch-size", "0.5", "-o", csv.to_str().unwrap()]);
    assert!(dense.status.success());
    let text = std::fs::read_to_string(&csv).unwrap();
    let f: Vec<Vec<f64>> =
        text.lines().skip(1).map(|l| l.split(',').skip(3).map(|v| v.parse().unwrap()).collect()).collect();
    let out = lampyr(&[
        "view-factor-matrix",
        cube,
        "--patch-size",
        "0.5",
        "--threshold",
        "0.05",
        "-o",
        mtx.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&mtx).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('%'));
    assert!(text.starts_with("%%MatrixMarket matrix coordinate real general\n"));
    let size: Vec<usize> = lines.next().unwrap().split(' ').map(|v| v.parse().unwrap()).collect();
    let entries: Vec<(usize, usize, f64)> = lines
        .map(|l| {
            let v: Vec<&str> = l.split(' ').collect();
            (v[0].parse().unwrap(), v[1].parse().unwrap(), v[2].parse().unwrap())
        })
        .collect();
    let above = f.iter().flatten().filter(|&&v| v > 0.05).count();
    assert_eq!(size, vec![24, 24, above]);
    assert_eq!(entries.len(), above);
    for &(i, j, v) in &entries {
        assert_eq!(v, f[i - 1][j - 1], "({i}, {j})");
    }
    // The rows: sum 1 in a closed cube, no sky, and what was left out is the rest of the dense row.
    let rows = std::fs::read_to_string(dir.path().join("f_rows.csv")).unwrap();
    assert!(rows.starts_with("index,surface,area_m2,row_sum,sky_view_factor,dropped,estimated_error\n"));
    for (i, line) in rows.lines().skip(1).enumerate() {
        let v: Vec<f64> = line.split(',').skip(2).map(|v| v.parse().unwrap()).collect();
        let dropped: f64 = f[i].iter().filter(|&&x| x <= 0.05).sum();
        assert!((v[1] - 1.0).abs() < 1e-9 && v[2] < 1e-9 && (v[3] - dropped).abs() < 1e-12, "{line}");
        assert!(v[4] > 0.0 && v[4] <= 1e-9, "the estimated error: {line}");
    }
    // Bad thresholds, and a threshold for a dense file.
    for (threshold, file, says) in [
        ("1.5", "g.mtx", "--threshold 1.5 must lie in [0, 1)"),
        ("-0.1", "g.mtx", "--threshold -0.1 must lie in [0, 1)"),
        ("0.1", "g.csv", "--threshold leaves entries out of a sparse matrix: write a .mtx or .npz file"),
    ] {
        let file = dir.path().join(file);
        let out = lampyr(&["view-factor-matrix", cube, "--threshold", threshold, "-o", file.to_str().unwrap()]);
        assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains(says), "{threshold} {file:?}");
    }
}

#[test]
fn matrix_options_out_of_range_say_which_and_why() {
    let dir = tempfile::tempdir().unwrap();
    let cube = inward_cube(dir.path());
    let cube = cube.to_str().unwrap();
    let out_file = dir.path().join("f.npz");
    let out_file = out_file.to_str().unwrap();
    for (extra, says) in [
        (vec!["--tolerance", "0"], "the matrix tolerance is a relative error in (0, 1)"),
        (vec!["--tolerance", "1"], "the matrix tolerance is a relative error in (0, 1)"),
        (vec!["--tolerance", "1e-6", "-m", "hemicube"], "--tolerance sets the analytic method's error"),
        (vec!["--emissivity", "1.5"], "--emissivity 1.5 must lie in (0, 1]"),
        (vec!["--emissivity", "floor=0.5"], "no surface is named floor (the surfaces: cube:"),
        (vec!["--sky", "dome"], "--sky dome: no surface is named dome"),
        (vec!["--memory-limit", "1e-9"], "above --memory-limit"),
        (vec!["--sky", "dome", "--threshold", "0.1"], "--sky with --threshold"),
    ] {
        let mut args = vec!["view-factor-matrix", cube, "-o", out_file];
        args.extend(extra.iter().copied());
        let out = lampyr(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && err.contains(says), "{extra:?}: {err}");
    }
}

#[test]
fn a_sky_dome_gives_the_sky_view_factor_and_the_hemicube_is_fenced_where_patches_touch() {
    // A floor under a dome of four walls and a roof (one open box, the top its own object):
    // the sky view factor of the floor is its F to the roof, and 1 − the rest when no dome is named.
    let dir = tempfile::tempdir().unwrap();
    let obj = dir.path().join("court.obj");
    std::fs::write(
        &obj,
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
         o floor\nf 1 2 3 4\no walls\nf 1 5 6 2\nf 2 6 7 3\nf 3 7 8 4\nf 4 8 5 1\no roof\nf 5 8 7 6\n",
    )
    .unwrap();
    let (o, mtx) = (obj.to_str().unwrap(), dir.path().join("f.mtx"));
    let run = |extra: &[&str]| {
        let mut args = vec!["view-factor-matrix", o, "-o", mtx.to_str().unwrap()];
        args.extend_from_slice(extra);
        let out = lampyr(&args);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let rows = std::fs::read_to_string(dir.path().join("f_rows.csv")).unwrap();
        let floor: Vec<String> = rows.lines().nth(1).unwrap().split(',').map(String::from).collect();
        (
            floor[4].parse::<f64>().unwrap(),
            floor[3].parse::<f64>().unwrap(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    // Unit cube: floor to roof 0.199825 (Howell C-11).
    let (sky, sum, _) = run(&["--sky", "roof"]);
    assert!((sky - 0.199_825).abs() < 1e-6 && (sum - 1.0).abs() < 1e-9, "{sky} {sum}");
    let (open, _, _) = run(&[]);
    assert!(open < 1e-9, "closed: {open}");
    let (_, _, err) = run(&["-m", "hemicube", "--resolution", "16"]);
    assert!(
        err.contains("pairs of patches meet at an edge or a corner at an angle") && err.contains("--method analytic"),
        "{err}"
    );
}
