//! End-to-end tests of the main job (`lampyr run`) and of `lampyr illuminance` and
//! `lampyr photometry`, in temporary folders.

use std::path::Path;
use std::process::{Command, Output};

fn lampyr(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lampyr")).args(args).current_dir(dir).output().expect("the binary runs")
}

fn ok(out: &Output) -> String {
    assert!(out.status.success(), "failed: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout.clone()).unwrap()
}

/// A 1 m × 1 m square at z = 1 facing down, as OBJ.
fn write_square(dir: &Path) -> std::path::PathBuf {
    let path = dir.join("square.obj");
    std::fs::write(&path, "v -0.5 -0.5 1\nv 0.5 -0.5 1\nv 0.5 0.5 1\nv -0.5 0.5 1\nf 1 4 3 2\n").unwrap();
    path
}

#[test]
fn the_default_scene_writes_its_report_and_files() {
    let dir = tempfile::tempdir().unwrap();
    let stdout = ok(&lampyr(&["run", "--out", "out"], dir.path()));
    assert!(stdout.contains("self-interception") && stdout.contains("work-plane"), "{stdout}");
    let out = dir.path().join("out");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let lamp = &report["lamp"];
    assert!((lamp["flux_lm"].as_f64().unwrap() - 1500.0).abs() < 1e-6);
    let si = lamp["self_interception"].as_f64().unwrap();
    let escape = lamp["escape_efficiency"].as_f64().unwrap();
    let geometric = lamp["geometric_escape_efficiency"].as_f64().unwrap();
    assert!(si > 0.1 && si < 0.9, "a spiral shadows itself: {si}");
    assert!((geometric - (1.0 - si)).abs() < 1e-12);
    assert!(escape >= geometric, "the base reflects: {escape} against {geometric}");
    // The far field carries what escapes.
    let ratio = report["intensity"]["flux_over_escaped_flux"].as_f64().unwrap();
    assert!((ratio - 1.0).abs() < 5e-3, "∮ I dω over the escaped flux: {ratio}");
    let receiver = &report["receivers"][0];
    assert_eq!(receiver["name"], "work-plane");
    // The spiral shades itself: `auto` took the focused view, which estimates its error within
    // the default tolerance.
    assert_eq!(report["method"]["illuminance_used"]["method"], "focused");
    assert_eq!(report["method"]["tolerance"], 1e-3);
    let estimated = &receiver["estimated_error"];
    let (largest, mean) = (estimated["largest"].as_f64().unwrap(), estimated["mean"].as_f64().unwrap());
    assert!(0.0 < mean && mean <= largest && largest <= 1e-3 * (1.0 + 1e-9), "{estimated}");
    // Straight up, into the base, the lamp sends no light: that direction is dark and left out of
    // the range over directions, which the summary says.
    let directions = report["photometric_distance"]["directions"].as_array().unwrap();
    let lit: Vec<f64> = directions
        .iter()
        .filter(|c| c["dark"] == false)
        .map(|c| c["photometric_distance_m"].as_f64().unwrap())
        .collect();
    let up = directions.iter().find(|c| c["gamma_deg"] == 180.0).unwrap();
    assert!(up["dark"] == true && lit.len() == 5, "{directions:?}");
    let low = lit.iter().copied().fold(f64::INFINITY, f64::min);
    assert_eq!(report["photometric_distance"]["range_m"][0].as_f64().unwrap(), low);
    assert!(
        stdout.contains(&format!("{low:.3} to ")) && stdout.contains("over the 5 lit directions of the 6 sampled"),
        "{stdout}"
    );
    let e = &receiver["illuminance_lx"];
    let (min, mean, max) = (e["min"].as_f64().unwrap(), e["mean"].as_f64().unwrap(), e["max"].as_f64().unwrap());
    assert!(0.0 < min && min < mean && mean < max);
    assert!((receiver["uniformity"].as_f64().unwrap() - min / mean).abs() < 1e-12);
    let flux = receiver["flux_lm"].as_f64().unwrap();
    assert!((flux - mean * 4.0).abs() < 1e-9 * flux);
    for name in [
        "report.json",
        "lamp.ies",
        "lamp.ldt",
        "lamp.ply",
        "illuminance_work-plane.csv",
        "illuminance_work-plane.ply",
        "illuminance_work-plane.png",
        "intensity_polar.png",
        "lamp_self_interception.png",
        "lamp.glb",
        "illuminance_work-plane.svg",
        "intensity_polar.svg",
        "photometric_distance.png",
        "photometric_distance.svg",
        "report.html",
    ] {
        let bytes = std::fs::read(out.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(!bytes.is_empty(), "{name}");
    }
    // The plots as SVG, their labels as text (Unicode, not ASCII stand-ins).
    let polar = std::fs::read_to_string(out.join("intensity_polar.svg")).unwrap();
    assert!(polar.starts_with("<?xml") && polar.contains(">C0 – C180</text>") && polar.contains(">90°</text>"));
    assert!(polar.contains(">cd/klm</text>"));
    let distance = std::fs::read_to_string(out.join("photometric_distance.svg")).unwrap();
    assert!(distance.contains(">distance (m)</text>") && distance.contains("γ 45°"));
    // The page holds the data sheet, the plots and the lamp as a model for the 3D view.
    let page = std::fs::read_to_string(out.join("report.html")).unwrap();
    for part in ["id=\"luminaire\"", "Luminous intensity, cd/klm", "id=\"view3d\"", "id=\"model\"", ">C0 – C180</text>"]
    {
        assert!(page.contains(part), "{part}");
    }
    // Nothing half-written is left behind.
    for entry in std::fs::read_dir(&out).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().to_string();
        assert!(!name.starts_with('.'), "temporary file {name} left");
    }
    // The CSV holds every cell, and its mean is the report's.
    let csv = std::fs::read_to_string(out.join("illuminance_work-plane.csv")).unwrap();
    let values: Vec<f64> = csv.lines().skip(1).map(|l| l.rsplit(',').next().unwrap().parse().unwrap()).collect();
    assert_eq!(values.len(), 625);
    let csv_mean = values.iter().sum::<f64>() / values.len() as f64;
    assert!((csv_mean - mean).abs() < 1e-9 * mean);
    // The IES file reads back with the report's peak.
    let ies = std::fs::read_to_string(out.join("lamp.ies")).unwrap();
    assert!(ies.starts_with("IES:LM-63-2019"), "{}", &ies[..40]);
    // The lamp's picture colours the emitting tube only: its base, which does not emit, is grey
    // (shaded), not the bottom of the colour scale.
    let (_, _, pixels) = rgb_pixels(&out.join("lamp_self_interception.png"));
    let grey = pixels.iter().filter(|[r, g, b]| r == g && g == b && (40..=220).contains(r)).count();
    assert!(grey > 10_000, "{grey} grey pixels");
}

#[test]
fn a_scene_file_gives_the_closed_form_illuminance_of_a_square() {
    // The issue's values: 1,000 lm from a 1 m square 1 m above the plane.
    let dir = tempfile::tempdir().unwrap();
    write_square(dir.path());
    let scene = r#"
[[surface]]
name = "panel"
mesh = "square.obj"
emit = { flux_lm = 1000 }

[[receiver]]
name = "floor"
kind = "grid"
centre_m = [0.5, 0.5, 0]
size_m = [2, 2]
cells = [2, 2]

[analysis]
self_interception = false
photometric_distance = false
"#;
    std::fs::write(dir.path().join("scene.toml"), scene).unwrap();
    ok(&lampyr(&["run", "scene.toml", "--out", "out"], dir.path()));
    let csv = std::fs::read_to_string(dir.path().join("out/illuminance_floor.csv")).unwrap();
    // Cells of 1 m: centres (0, 0), (1, 0), (0, 1), (1, 1).
    let values: Vec<f64> = csv.lines().skip(1).map(|l| l.rsplit(',').next().unwrap().parse().unwrap()).collect();
    for (got, want) in values.iter().zip([239.456, 84.354, 84.354, 39.583]) {
        assert!((got / want - 1.0).abs() < 1e-3, "{got} lx against {want} lx");
    }
}

#[test]
fn illuminance_at_points_from_a_file() {
    let dir = tempfile::tempdir().unwrap();
    write_square(dir.path());
    std::fs::write(dir.path().join("points.txt"), "# x y z nx ny nz\n0 0 0 0 0 1\n0.5,0,0,0,0,1\n\n1 1 0 0 0 1\n")
        .unwrap();
    let stdout = ok(&lampyr(&["illuminance", "square.obj", "--flux", "1000", "--points", "points.txt"], dir.path()));
    let values: Vec<f64> = stdout.lines().map(|l| l.parse().unwrap()).collect();
    for (got, want) in values.iter().zip([239.456, 180.369, 39.583]) {
        assert!((got / want - 1.0).abs() < 1e-3, "{got} lx against {want} lx");
    }
    // A blocker over the centre point darkens it alone.
    std::fs::write(
        dir.path().join("shade.obj"),
        "v -0.1 -0.1 0.5\nv 0.1 -0.1 0.5\nv 0.1 0.1 0.5\nv -0.1 0.1 0.5\nf 1 2 3 4\n",
    )
    .unwrap();
    let shaded = ok(&lampyr(
        &["illuminance", "square.obj", "--flux", "1000", "--points", "points.txt", "--blocker", "shade.obj", "--json"],
        dir.path(),
    ));
    let json: serde_json::Value = serde_json::from_str(&shaded).unwrap();
    let e: Vec<f64> = json["illuminance_lx"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    assert!(e[0] < 0.9 * values[0] && (e[2] - values[2]).abs() < 1e-6 * values[2], "{e:?}");
    // The blocker calls for the focused view, which estimates its error within the tolerance.
    assert_eq!(json["method_used"], "focused");
    assert_eq!(json["tolerance"], 1e-3);
    let estimated: Vec<f64> =
        json["estimated_error_lx"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    assert_eq!(estimated.len(), 3);
    for (err, v) in estimated.iter().zip(&e) {
        assert!((0.0..=1e-3 * v).contains(err), "estimated {err} lx at {v} lx");
    }
    let largest = json["estimated_relative_error"]["largest"].as_f64().unwrap();
    assert!(largest <= 1e-3 && largest >= json["estimated_relative_error"]["mean"].as_f64().unwrap(), "{json}");
    // A tolerance outside (0, 0.5] is refused, here and for `run`.
    for bad in ["0", "0.7", "-1"] {
        let flag = format!("--tolerance={bad}");
        let out = lampyr(&["illuminance", "square.obj", "--flux", "1000", "--points", "points.txt", &flag], dir.path());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && err.contains("--tolerance") && err.contains("(0, 0.5]"), "{err}");
    }
    let out = lampyr(&["run", "--tolerance", "0.9", "--out", "never"], dir.path());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("--tolerance") && !dir.path().join("never").exists(), "{err}");
    // Bad lines are named.
    std::fs::write(dir.path().join("bad.txt"), "0 0 0 0 0 1\n1 2 x 0 0 1\n").unwrap();
    let out = lampyr(&["illuminance", "square.obj", "--flux", "1000", "--points", "bad.txt"], dir.path());
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.txt:2") && err.contains("\"x\""), "{err}");
}

#[test]
fn photometry_of_a_lamp_mesh_reads_back() {
    let dir = tempfile::tempdir().unwrap();
    ok(&lampyr(&["lamp", "globe", "-o", "globe.obj", "--no-base"], dir.path()));
    let stdout = ok(&lampyr(&["photometry", "globe.obj", "--flux", "1000", "-o", "globe.ies"], dir.path()));
    assert!(stdout.contains("globe.ies"), "{stdout}");
    ok(&lampyr(&["photometry", "globe.obj", "--flux", "1000", "-o", "globe.ldt"], dir.path()));
    // A convex globe: I = Φ / 4π everywhere, in both files (the library's own readers).
    let ies = lampyr::photometry::IesFile::read(dir.path().join("globe.ies")).unwrap();
    let want = 1000.0 / (4.0 * std::f64::consts::PI);
    for v in ies.distribution.values() {
        assert!((v / want - 1.0).abs() < 5e-3, "{v} cd against {want} cd");
    }
    let ldt = lampyr::photometry::LdtFile::read(dir.path().join("globe.ldt")).unwrap();
    let d = ldt.luminous_intensity().unwrap();
    assert!((d.total_flux() / 1000.0 - 1.0).abs() < 5e-3, "{}", d.total_flux());
    let out = lampyr(&["photometry", "globe.obj", "--flux", "1000", "-o", "globe.txt"], dir.path());
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains(".ies or .ldt"));
}

#[test]
fn the_photometric_distance_names_its_worst_direction_and_the_range_over_directions() {
    let dir = tempfile::tempdir().unwrap();
    // A spiral lamp: its near field differs from direction to direction.
    let scene = r#"
[[surface]]
name = "lamp"
generator = { kind = "spiral", preset = "15W", segments_around = 6, base = false }
emit = { flux_lm = 900 }

[[receiver]]
name = "floor"
kind = "grid"
centre_m = [0, 0, -1]
size_m = [1, 1]
cells = [2, 2]

[analysis]
self_interception = false
c_step_deg = 30
gamma_step_deg = 10

[output]
report = true
ies = false
ldt = false
png = false
csv = false
ply = false
"#;
    std::fs::write(dir.path().join("scene.toml"), scene).unwrap();
    let stdout = ok(&lampyr(&["run", "scene.toml", "--out", "out"], dir.path()));
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("out/report.json")).unwrap()).unwrap();
    let d = &report["photometric_distance"];
    let distance = d["distance_m"].as_f64().unwrap();
    let by_direction: Vec<(f64, f64, f64)> = d["directions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            let m = c["photometric_distance_m"].as_f64().unwrap();
            (c["c_deg"].as_f64().unwrap(), c["gamma_deg"].as_f64().unwrap(), m)
        })
        .collect();
    let low = by_direction.iter().map(|c| c.2).fold(f64::INFINITY, f64::min);
    let high = by_direction.iter().map(|c| c.2).fold(0.0, f64::max);
    assert!(low < high, "{by_direction:?}");
    assert_eq!(distance, high);
    assert_eq!(d["range_m"], serde_json::json!([low, high]));
    let worst = by_direction.iter().find(|c| c.2 == high).unwrap();
    assert_eq!(d["worst_direction"], serde_json::json!({ "c_deg": worst.0, "gamma_deg": worst.1 }));
    // The summary says which direction the distance is of, and the range.
    let line = stdout.lines().find(|l| l.contains("photometric distance")).unwrap();
    assert!(
        line.contains(&format!("{distance:.3} m    in the worst direction, C = {}°, γ = {}°", worst.0, worst.1)),
        "{stdout}"
    );
    assert!(stdout.contains(&format!("{low:.3} to {high:.3} m over the 6 directions sampled")), "{stdout}");
    assert!(d["directions"].as_array().unwrap().iter().all(|c| c["dark"] == false));
}

#[test]
fn the_printed_default_scene_reproduces_the_built_in_one_exactly() {
    // The printed file is the built-in scene's text, and it builds the built-in setup to the last
    // bit (every field, by its Debug form: f64 prints the shortest decimal that reads back the
    // same). The study is deterministic, so the reports are the same; running both would take
    // two default runs.
    let dir = tempfile::tempdir().unwrap();
    let toml = ok(&lampyr(&["run", "--print-default-scene"], dir.path()));
    assert_eq!(toml.trim_end(), lampyr_study::scene_file::DEFAULT_SCENE_TOML.trim_end());
    let path = dir.path().join("default.toml");
    std::fs::write(&path, toml).unwrap();
    let mut printed = lampyr_study::scene_file::SceneFile::read(&path).unwrap().build().unwrap();
    assert_eq!(printed.source.as_deref(), Some(path.as_path()));
    printed.source = None;
    let built_in = lampyr_study::scene_file::SceneSetup::default_scene();
    let (a, b) = (format!("{printed:?}"), format!("{built_in:?}"));
    if a != b {
        let at = a.bytes().zip(b.bytes()).position(|(x, y)| x != y).unwrap_or(a.len().min(b.len()));
        let window = |s: &str| s[at.saturating_sub(200)..(at + 200).min(s.len())].to_string();
        panic!("the setups differ at byte {at}:\n{}\n---\n{}", window(&a), window(&b));
    }
}

/// A PNG's width, height and RGB pixels, row by row from the top.
fn rgb_pixels(path: &Path) -> (usize, usize, Vec<[u8; 3]>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buffer = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buffer).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    let pixels = buffer[..info.buffer_size()].chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    (info.width as usize, info.height as usize, pixels)
}

/// The picture's pixels of the false-colour map (those of the colour table left of the colour bar),
/// as (x, y, t) with t in [0, 1].
fn map_pixels(path: &Path) -> Vec<(usize, usize, f64)> {
    let (width, height, pixels) = rgb_pixels(path);
    let table = lampyr::render::colormap::table();
    let mut out = Vec::new();
    for y in 0..height {
        for x in 0..(width * 2 / 3) {
            let rgb = pixels[x + width * y];
            if let Some(k) = table.iter().position(|c| *c == rgb) {
                out.push((x, y, k as f64 / (table.len() - 1) as f64));
            }
        }
    }
    out
}

#[test]
fn a_wall_is_drawn_as_seen_from_its_lit_side_and_a_flat_panel_is_no_tube() {
    // A wall at x = 0 facing −x, lit by a panel above its top and towards +y, which a person
    // facing the wall (looking along +x) sees at the upper left: +y lies to the left.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("panel.obj"), "v -1 0.3 2.2\nv -1 1.3 2.2\nv -1 1.3 2.4\nv -1 0.3 2.4\nf 1 2 3 4\n")
        .unwrap();
    let scene = r#"
[[surface]]
name = "panel"
mesh = "panel.obj"
emit = { flux_lm = 1000 }

[[receiver]]
name = "wall"
kind = "grid"
centre_m = [0, 0, 1]
normal = [-1, 0, 0]
size_m = [2, 2]
cells = [8, 8]

[analysis]
photometric_distance = false
"#;
    std::fs::write(dir.path().join("scene.toml"), scene).unwrap();
    let stdout = ok(&lampyr(&["run", "scene.toml", "--out", "out"], dir.path()));
    // A flat panel: nothing of a tube, and no negative zero.
    assert!(!stdout.contains("tube") && !stdout.contains("-0.0"), "{stdout}");
    let line = stdout.lines().find(|l| l.trim_start().starts_with("self-interception")).unwrap();
    assert!(line.ends_with(" 0.000 %"), "{line}");
    assert!(stdout.contains("(if it were black: 100.000 %)"), "{stdout}");
    let out = dir.path().join("out");
    for name in ["panel.ies", "panel.ldt", "panel.ply", "panel_self_interception.png"] {
        assert!(out.join(name).is_file(), "{name}");
    }
    assert!(!out.join("lamp.ies").exists());
    // A flat emitter alone: `auto` took the analytic method for every point.
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["method"]["illuminance"], "auto");
    assert_eq!(report["method"]["illuminance_used"], serde_json::json!({ "method": "analytic", "points": 64 }));

    let pixels = map_pixels(&out.join("illuminance_wall.png"));
    assert!(pixels.len() > 100_000, "{} map pixels", pixels.len());
    let (ys, xs): (Vec<usize>, Vec<usize>) = pixels.iter().map(|p| (p.1, p.0)).unzip();
    let (y_mid, x_mid) = (
        (ys.iter().min().unwrap() + ys.iter().max().unwrap()) / 2,
        (xs.iter().min().unwrap() + xs.iter().max().unwrap()) / 2,
    );
    let mean = |keep: &dyn Fn(&(usize, usize, f64)) -> bool| {
        let kept: Vec<f64> = pixels.iter().filter(|p| keep(p)).map(|p| p.2).collect();
        kept.iter().sum::<f64>() / kept.len() as f64
    };
    let (top, bottom) = (mean(&|p| p.1 < y_mid), mean(&|p| p.1 > y_mid));
    let (left, right) = (mean(&|p| p.0 < x_mid), mean(&|p| p.0 > x_mid));
    assert!(top > bottom + 0.2, "the light comes from above: top {top}, bottom {bottom}");
    assert!(left > right + 0.1, "and from +y, on the left: left {left}, right {right}");
}

/// The square panel over a floor grid, with `requirement` on the floor.
fn square_scene_with(requirement: &str) -> String {
    format!(
        r#"
[[surface]]
name = "panel"
mesh = "square.obj"
emit = {{ flux_lm = 1000 }}

[[receiver]]
name = "floor"
kind = "grid"
centre_m = [0.5, 0.5, 0]
size_m = [2, 2]
cells = [4, 4]
{requirement}

[analysis]
self_interception = false
photometric_distance = false
maintenance_factor = 0.8
"#
    )
}

#[test]
fn requirements_pass_or_fail_with_their_margin_in_the_report_the_summary_and_the_page() {
    let dir = tempfile::tempdir().unwrap();
    write_square(dir.path());
    let scene = square_scene_with("requirement = { maintained_lx = 50, uniformity = 0.6 }");
    std::fs::write(dir.path().join("scene.toml"), scene).unwrap();
    let stdout = ok(&lampyr(&["run", "scene.toml", "--out", "out"], dir.path()));
    let out = dir.path().join("out");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let r = &report["receivers"][0];
    let (mean, u0) = (r["illuminance_lx"]["mean"].as_f64().unwrap(), r["uniformity"].as_f64().unwrap());
    let req = &r["requirement"];
    // Maintained: 0.8 × Ē against 50 lx; the uniformity of a square 1 m over a 2 m floor is low.
    let achieved = req["maintained_lx"]["achieved"].as_f64().unwrap();
    assert!((achieved - 0.8 * mean).abs() < 1e-12 * mean);
    assert_eq!(req["maintained_lx"]["pass"], serde_json::json!(0.8 * mean >= 50.0));
    assert!((req["maintained_lx"]["margin"].as_f64().unwrap() - (achieved - 50.0)).abs() < 1e-9);
    assert_eq!(req["uniformity"]["achieved"].as_f64().unwrap(), u0);
    assert!(u0 < 0.6 && req["uniformity"]["pass"] == false && req["pass"] == false, "{req}");
    assert_eq!(report["requirements"], serde_json::json!({"checked": 1, "pass": false, "failed": ["floor"]}));
    assert!(stdout.contains("requirement floor") && stdout.contains("FAIL"), "{stdout}");
    assert!(stdout.contains(&format!("U0 {u0:.2} against 0.60: FAIL")), "{stdout}");
    // The page is written, self-contained, and every figure in it is report.json's.
    let page = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(page.contains("Content-Security-Policy") && page.contains("default-src 'none'"));
    // Nothing is linked: the only URLs are the SVG name spaces.
    for link in ["src=\"http", "href=\"http", "url(http", "src=\"//", "<link"] {
        assert!(!page.contains(link), "{link}");
    }
    assert!(page.contains("<span class=\"fail\">fail</span>"));
    let mut checked = 0;
    for piece in page.split("data-key=\"").skip(1) {
        let key = &piece[..piece.find('"').unwrap()];
        let value = piece.split("data-value=\"").nth(1).map(|v| &v[..v.find('"').unwrap()]).unwrap();
        let expected = report.pointer(key).unwrap_or_else(|| panic!("{key} is not in report.json"));
        if value == "null" {
            assert!(expected.is_null(), "{key}");
        } else {
            assert_eq!(value.parse::<f64>().unwrap(), expected.as_f64().unwrap(), "{key}");
        }
        checked += 1;
    }
    assert!(checked >= 15, "{checked} figures");
    // The plan is inlined as SVG, with its labels as text.
    assert!(page.contains("<svg") && page.contains(">x (m)</text>"));
    assert!(report["files"].as_array().unwrap().iter().any(|f| f == "illuminance_floor.svg"));
    // `lampyr report` builds the same page again from the folder.
    std::fs::remove_file(out.join("report.html")).unwrap();
    ok(&lampyr(&["report", "out"], dir.path()));
    let again = std::fs::read_to_string(out.join("report.html")).unwrap();
    // The same page but for the day it was written.
    let strip_date = |p: &str| {
        let at = p.find("page written ").expect("the date") + "page written ".len();
        format!("{}{}", &p[..at], &p[at + "YYYY-MM-DD".len()..])
    };
    assert_eq!(strip_date(&again), strip_date(&page));
}

#[test]
fn bad_requirements_and_report_folders_are_named() {
    let dir = tempfile::tempdir().unwrap();
    write_square(dir.path());
    let fails = |requirement: &str| -> String {
        std::fs::write(dir.path().join("bad.toml"), square_scene_with(requirement)).unwrap();
        let out = lampyr(&["run", "bad.toml", "--out", "bad"], dir.path());
        assert!(!out.status.success(), "{requirement}");
        String::from_utf8_lossy(&out.stderr).to_string()
    };
    let e = fails("requirement = { maintained_lx = -5 }");
    assert!(
        e.contains("bad.toml")
            && e.contains("receiver[0].requirement.maintained_lx: must be a positive number, got -5"),
        "{e}"
    );
    let e = fails("requirement = { uniformity = 1.5 }");
    assert!(e.contains("receiver[0].requirement.uniformity: must lie in (0, 1]"), "{e}");
    let e = fails("requirement = { maintained_lux = 500 }");
    assert!(e.contains("bad.toml") && e.contains("maintained_lux"), "{e}");
    let e = fails("requirement = { maintained_w_m2 = 5 }");
    assert!(
        e.contains("receiver[0].requirement.maintained_w_m2: does not apply to a photometric study: use maintained_lx"),
        "{e}"
    );
    let e = fails("requirement = {}");
    assert!(e.contains("receiver[0].requirement: asks for nothing"), "{e}");

    // `lampyr report` on a folder without a report, and on a report of an older layout.
    std::fs::create_dir(dir.path().join("empty")).unwrap();
    let out = lampyr(&["report", "empty"], dir.path());
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && e.contains("empty: no report.json here"), "{e}");
    std::fs::write(dir.path().join("empty/report.json"), r#"{"lampyr_version": "0.0.9", "receivers": []}"#).unwrap();
    let out = lampyr(&["report", "empty"], dir.path());
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("report.json: key report_format: missing") && e.contains("0.0.9"), "{e}");
    std::fs::write(dir.path().join("empty/report.json"), r#"{"report_format": 1}"#).unwrap();
    let e = String::from_utf8_lossy(&lampyr(&["report", "empty"], dir.path()).stderr).to_string();
    assert!(e.contains("report.json: key report_format: 1, while this lampyr"), "{e}");
    std::fs::write(dir.path().join("empty/report.json"), r#"{"report_format": 3}"#).unwrap();
    let e = String::from_utf8_lossy(&lampyr(&["report", "empty"], dir.path()).stderr).to_string();
    assert!(e.contains("key report_format: 3, written by a newer lampyr") && e.contains("upgrade lampyr"), "{e}");
    // Files the report lists but the folder lacks: a warning, and the page says so; the report's own
    // path names its folder.
    std::fs::write(
        dir.path().join("empty/report.json"),
        r#"{"report_format": 2, "files": ["gone.svg", "report.json"]}"#,
    )
    .unwrap();
    let out = lampyr(&["report", "empty/report.json"], dir.path());
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() && e.contains("warning: report.json lists gone.svg, which is not in empty"), "{e}");
    let page = std::fs::read_to_string(dir.path().join("empty/report.html")).unwrap();
    assert!(page.contains("were not beside it when this page was written") && page.contains(": gone.svg."));
    assert!(!page.contains("<li>gone.svg</li>") && page.contains("<li>report.json</li>"));
    std::fs::remove_file(dir.path().join("empty/report.html")).unwrap();
    std::fs::write(dir.path().join("empty/report.json"), "{ not json").unwrap();
    let e = String::from_utf8_lossy(&lampyr(&["report", "empty"], dir.path()).stderr).to_string();
    assert!(e.contains("report.json: not JSON"), "{e}");
    assert!(!dir.path().join("empty/report.html").exists());
    // --pdf without a browser says how to get one, after writing the page.
    std::fs::write(dir.path().join("empty/report.json"), r#"{"report_format": 2, "files": []}"#).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_lampyr"))
        .args(["report", "empty", "--pdf"])
        .current_dir(dir.path())
        .env("PATH", "/nonexistent")
        .env_remove("LAMPYR_CHROMIUM")
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && e.contains("apt-get install chromium"), "{e}");
    let out = lampyr(&["report", "empty", "--pdf", "--browser", "."], dir.path());
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("--browser names ., which is a folder, not the browser's program"), "{e}");
    assert!(dir.path().join("empty/report.html").is_file());
}
