//! End-to-end tests of `lampyr room` (interreflection in a box room) and of `[radiosity]` in scene
//! files.

use std::path::Path;
use std::process::{Command, Output};

fn lampyr(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lampyr")).args(args).current_dir(dir).output().expect("the binary runs")
}

fn report(args: &[&str], dir: &Path) -> serde_json::Value {
    let out = lampyr(args, dir);
    assert!(out.status.success(), "failed: {}", String::from_utf8_lossy(&out.stderr));
    let folder = args.iter().position(|a| *a == "-o").map(|k| args[k + 1]).unwrap();
    serde_json::from_str(&std::fs::read_to_string(dir.join(folder).join("report.json")).unwrap()).unwrap()
}

const SMALL: [&str; 8] = ["--size", "2", "2", "2", "--segments-around", "4", "--resolution", "32"];

fn f(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn a_room_balances_its_energy_and_its_walls_add_to_the_work_plane() {
    let dir = tempfile::tempdir().unwrap();
    let mut args: Vec<&str> = vec!["room", "--patch-size", "0.5", "--maintenance-factor", "0.8", "-o", "out"];
    args.extend(SMALL);
    let r = report(&args, dir.path());
    let e = &r["energy"];
    let (emitted, absorbed, escaped, unshot) =
        (f(&e["emitted_lm"]), f(&e["absorbed_lm"]), f(&e["escaped_lm"]), f(&e["unshot_lm"]));
    assert!((emitted - 1500.0).abs() < 1e-6);
    assert!(f(&e["balance_relative_error"]).abs() < 1e-6);
    assert!((emitted - absorbed - escaped - unshot).abs() < 1e-6 * emitted);
    // A closed room: nothing escapes, and the solve stopped at its tolerance.
    assert!(escaped.abs() < 1e-5 * emitted, "{escaped}");
    assert!(unshot <= 1e-4 * emitted && r["radiosity"]["converged"] == true);
    // Per surface: each absorbs (1 − ρ) of what it receives.
    for s in e["surfaces"].as_array().unwrap() {
        let (received, absorbed, rho) = (f(&s["received_lm"]), f(&s["absorbed_lm"]), f(&s["reflectance"]));
        if s["kind"] == "opaque" {
            assert!((absorbed - (1.0 - rho) * received).abs() < 1e-9 * received.max(1.0), "{s}");
        }
    }
    // The work plane: more light with the walls than without; the indirect part is near the
    // integrating-sphere estimate Φ₁ / (A (1 − ρ̄)), Φ₁ the first reflected flux.
    let wp = &r["receivers"][0];
    let total = f(&wp["illuminance_lx"]["mean"]);
    let direct = f(&wp["direct"]["illuminance_lx"]["mean"]);
    assert!(total > direct * 1.2, "{total} {direct}");
    let maintained = &wp["maintained"];
    assert_eq!(f(&maintained["maintenance_factor"]), 0.8);
    assert!((f(&maintained["illuminance_lx"]["mean"]) - 0.8 * total).abs() < 1e-12 * total);
    let (mut first, mut area, mut rho_area) = (0.0, 0.0, 0.0);
    for s in e["surfaces"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|s| ["ceiling", "walls", "floor"].contains(&s["name"].as_str().unwrap()))
    {
        first += f(&s["reflectance"]) * f(&s["received_direct_lm"]);
        area += f(&s["area_m2"]);
        rho_area += f(&s["reflectance"]) * f(&s["area_m2"]);
    }
    let sphere = first / (area * (1.0 - rho_area / area));
    let indirect = total - direct;
    assert!((indirect / sphere - 1.0).abs() < 0.35, "indirect {indirect} lx against the sphere estimate {sphere} lx");
    for name in ["room.ply", "room.glb", "room.png", "room.toml", "illuminance_work-plane.csv"] {
        assert!(dir.path().join("out").join(name).is_file(), "{name}");
    }
    let csv = std::fs::read_to_string(dir.path().join("out/illuminance_work-plane.csv")).unwrap();
    assert!(csv.starts_with("i,j,x_m,y_m,z_m,illuminance_lx,direct_illuminance_lx"), "{csv}");
}

#[test]
fn black_walls_add_nothing_and_a_window_lets_light_out() {
    let dir = tempfile::tempdir().unwrap();
    let mut args: Vec<&str> =
        vec!["room", "--patch-size", "0.5", "--ceiling", "0", "--walls", "0", "--floor", "0", "-o", "black"];
    args.extend(SMALL);
    let r = report(&args, dir.path());
    let wp = &r["receivers"][0];
    let (total, direct) = (f(&wp["illuminance_lx"]["mean"]), f(&wp["direct"]["illuminance_lx"]["mean"]));
    // Only the lamp reflects (its base, ρ = 0.2), and that is in the direct light already.
    assert!((total - direct).abs() < 1e-9 * direct, "{total} {direct}");

    // A window: the scene file with an opening, through lampyr run.
    let mut print: Vec<&str> = vec!["room", "--print-scene", "--patch-size", "0.5"];
    print.extend(SMALL);
    let out = lampyr(&print, dir.path());
    let text = String::from_utf8(out.stdout).unwrap();
    let text = text.replace(
        "patch_size_m = 0.5\n",
        "patch_size_m = 0.5\n\n[[room.opening]]\nside = \"south\"\nat_m = [0.5, 0.5]\nsize_m = [1, 1]\n",
    );
    std::fs::write(dir.path().join("window.toml"), &text).unwrap();
    let r = report(&["run", "window.toml", "-o", "window"], dir.path());
    let e = &r["energy"];
    let (emitted, escaped) = (f(&e["emitted_lm"]), f(&e["escaped_lm"]));
    assert!(escaped > 0.01 * emitted, "{escaped}");
    assert!(f(&e["balance_relative_error"]).abs() < 1e-6);
    let walls = e["surfaces"].as_array().unwrap().iter().find(|s| s["name"] == "walls").unwrap();
    assert!((f(&walls["area_m2"]) - 15.0).abs() < 1e-9, "{walls}");

    // Bad options name the key and the line.
    std::fs::write(dir.path().join("bad.toml"), text.replace("tolerance = 1e-4", "tolerance = 0")).unwrap();
    let out = lampyr(&["run", "bad.toml", "-o", "bad"], dir.path());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("radiosity.tolerance") && err.contains("bad.toml:"), "{err}");
}

#[test]
fn a_point_source_lights_a_room_and_every_lumen_lands() {
    // A uniform 100 cd source (4π · 100 lm) in the middle of a closed 3 m cube of walls ρ = 0.5
    // everywhere: every lumen lands, and the work plane gains what the surfaces reflect.
    let dir = tempfile::tempdir().unwrap();
    let scene = r#"
[room]
size_m = [3, 3, 3]
ceiling_reflectance = 0.5
wall_reflectance = 0.5
floor_reflectance = 0.5
patch_size_m = 0.5

[[point_source]]
name = "bulb"
position_m = [1.5, 1.5, 1.5]
intensity_cd = 100

[[receiver]]
name = "work-plane"
kind = "grid"
centre_m = [1.5, 1.5, 0.75]
size_m = [3, 3]

[radiosity]
resolution = 64
"#;
    std::fs::write(dir.path().join("bulb.toml"), scene).unwrap();
    let r = report(&["run", "bulb.toml", "-o", "bulb"], dir.path());
    let e = &r["energy"];
    let flux = 400.0 * std::f64::consts::PI;
    assert!((f(&e["emitted_lm"]) - flux).abs() < 1e-6 * flux);
    assert!((f(&e["emitted_by_point_sources_lm"]) - flux).abs() < 1e-6 * flux);
    assert!(f(&e["escaped_lm"]).abs() < 1e-4 * flux, "{e}");
    assert!(f(&e["balance_relative_error"]).abs() < 1e-6);
    // Direct on the walls: the cube's six faces each take a sixth of the flux.
    for s in e["surfaces"].as_array().unwrap() {
        let share = f(&s["received_direct_lm"]) / flux;
        let faces = if s["name"] == "walls" { 4.0 } else { 1.0 };
        assert!((share - faces / 6.0).abs() < 1e-9, "{s}");
    }
    // In a closed room of uniform ρ the surfaces' mean radiosity is ρ/(1 − ρ) times their mean
    // direct illuminance (every lumen is absorbed at last), and a point sees about that mean: a
    // little more at the middle of a cube, whose walls are brightest at their centres (measured
    // +8%).
    let wp = &r["receivers"][0];
    let indirect = f(&wp["illuminance_lx"]["mean"]) - f(&wp["direct"]["illuminance_lx"]["mean"]);
    let mean_direct = flux / 54.0;
    assert!(indirect > mean_direct && indirect < 1.15 * mean_direct, "{indirect} against {mean_direct}");
    // What the surfaces absorb is all of it.
    let absorbed: f64 = e["surfaces"].as_array().unwrap().iter().map(|s| f(&s["absorbed_lm"])).sum();
    assert!((absorbed + f(&e["unshot_lm"]) - flux).abs() < 1e-6 * flux);
}

#[test]
fn the_gpu_gives_the_cpus_room_and_without_an_adapter_the_cpu_takes_over_with_a_note() {
    let dir = tempfile::tempdir().unwrap();
    let mut cpu: Vec<&str> = vec!["room", "--patch-size", "0.5", "-o", "cpu"];
    cpu.extend(SMALL);
    let mut gpu: Vec<&str> = vec!["room", "--patch-size", "0.5", "--device", "gpu", "-o", "gpu"];
    gpu.extend(SMALL);
    let c = report(&cpu, dir.path());
    assert_eq!(c["radiosity"]["form_factor_device"], "cpu");

    // No back end that this build has: the run goes on on the CPU and says why.
    let mut none: Vec<&str> = vec!["room", "--patch-size", "0.5", "--device", "gpu", "-o", "none"];
    none.extend(SMALL);
    let out = Command::new(env!("CARGO_BIN_EXE_lampyr"))
        .args(&none)
        .env("WGPU_BACKEND", "metal")
        .current_dir(dir.path())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(stderr.contains("no graphics adapter found") && stderr.contains("computed on the CPU"), "{stderr}");
    assert!(stderr.contains("hemicubes on the CPU"), "{stderr}");

    let out = lampyr(&gpu, dir.path());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    if !stderr.contains("form factors on the GPU") {
        assert!(std::env::var_os("LAMPYR_REQUIRE_GPU").is_none(), "LAMPYR_REQUIRE_GPU is set: {stderr}");
        eprintln!("skipping the GPU comparison: {stderr}");
        return;
    }
    let g: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("gpu/report.json")).unwrap()).unwrap();
    assert_eq!(g["radiosity"]["form_factor_device"], "gpu");
    let (lc, lg) = (&c["receivers"][0]["illuminance_lx"], &g["receivers"][0]["illuminance_lx"]);
    for key in ["mean", "min", "max"] {
        let (x, y) = (f(&lc[key]), f(&lg[key]));
        assert!((x - y).abs() < 2e-3 * x, "work plane {key}: CPU {x} lx, GPU {y} lx");
    }
    assert!(f(&g["energy"]["balance_relative_error"]).abs() < 1e-6);
}

#[test]
fn an_observer_in_a_room_is_rated_for_glare_against_the_rooms_interreflected_light() {
    let dir = tempfile::tempdir().unwrap();
    let panel = Path::new(env!("CARGO_MANIFEST_DIR")).join("../lampyr/tests/data/ugr/sample_11.ldt");
    let panel = panel.to_str().unwrap();
    let mut args = vec!["room", "--size", "4", "4", "2.8", "--resolution", "32", "--patch-size", "0.5"];
    args.extend(["--luminaire", panel, "--array", "2x2", "--mount-height", "2.8"]);
    args.extend(["--observer", "2", "0.3", "1.2", "-o", "out"]);
    let v = report(&args, dir.path());
    let o = &v["observers"][0];
    assert_eq!(o["name"], "observer");
    assert_eq!(o["background_from"], "radiosity");
    assert_eq!(o["line_of_sight"], serde_json::json!([0.0, 1.0, 0.0]));
    // The near row (y = 1 m) stands 1.6 m above the eye only 0.7 m ahead: H/R 2.3, beyond CIE 117's
    // field (1.9), so only the far row counts, and the rating is one a lit office can have.
    let seen: Vec<&str> =
        o["luminaires_seen"].as_array().unwrap().iter().map(|s| s["name"].as_str().unwrap()).collect();
    assert_eq!(seen.len(), 2, "{o}");
    assert!(seen.iter().all(|n| n.starts_with("luminaires[1,")), "{seen:?}");
    let ugr = f(&o["ugr"]);
    assert!(ugr > 5.0 && ugr < 30.0, "{ugr}");
    let out = lampyr(&args, dir.path());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains(&format!("observer observer    UGR {ugr:.1} (background")), "{text}");
    // The scene file it wrote says the same.
    let scene = std::fs::read_to_string(dir.path().join("out/room.toml")).unwrap();
    assert!(
        scene.contains("[[observer]]\nname = \"observer\"\nposition_m = [2, 0.3, 1.2]\nline_of_sight = [0, 1, 0]"),
        "{scene}"
    );
    // A line of sight needs an observer, and an observer numbers.
    let out = lampyr(&["room", "--sight", "1", "0", "0", "--print-scene"], dir.path());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--sight is the line of sight of an --observer"));
    let out = lampyr(&["room", "--observer", "1", "NaN", "1", "--print-scene"], dir.path());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--observer takes three finite numbers"));
}

#[test]
fn the_work_plane_takes_a_requirement_from_the_command_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = lampyr(&["room", "--maintained-lx", "500", "--uniformity", "0.6", "--print-scene"], dir.path());
    assert!(out.status.success());
    let scene = String::from_utf8_lossy(&out.stdout);
    assert!(scene.contains("size_m = [4, 4]\nrequirement = { maintained_lx = 500, uniformity = 0.6 }\n"), "{scene}");
    let out = lampyr(&["room", "--uniformity", "0.6", "--print-scene"], dir.path());
    assert!(String::from_utf8_lossy(&out.stdout).contains("requirement = { uniformity = 0.6 }"));
    let out = lampyr(&["room", "--print-scene"], dir.path());
    assert!(!String::from_utf8_lossy(&out.stdout).contains("requirement"));
    for (flag, value, says) in [
        ("--maintained-lx", "-1", "--maintained-lx must be a positive illuminance, got -1"),
        ("--uniformity", "1.5", "--uniformity must lie in (0, 1]"),
    ] {
        let out = lampyr(&["room", flag, value, "--print-scene"], dir.path());
        assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains(says), "{flag}");
    }
}
