//! `[[ray_source]]`: a ray file's near field on receivers against the surface it was sampled from,
//! its light in a room's interreflection, and what it cannot go with.

use std::path::Path;

use lampyr::geometry::DVec3;
use lampyr::photometry::tm25::{LuminousRays, RaySet};
use lampyr::progress::Silent;
use lampyr::rng::Pcg32;
use lampyr_study::scene_file::SceneFile;
use lampyr_study::study;

/// `n` rays of 1000 lm in all from a Lambertian 0.2 m square centred on the origin, facing down.
fn write_square_rays(path: &Path, n: usize, seed: u64) {
    let mut rng = Pcg32::new(seed, 3);
    let (mut origins, mut directions) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for _ in 0..n {
        origins.push(DVec3::new(0.2 * rng.next_f64() - 0.1, 0.2 * rng.next_f64() - 0.1, 0.0));
        let (r, phi) = (rng.next_f64().sqrt(), 2.0 * std::f64::consts::PI * rng.next_f64());
        directions.push(DVec3::new(r * phi.cos(), r * phi.sin(), -(1.0 - r * r).max(0.0).sqrt()));
    }
    let flux = vec![1000.0 / n as f64; n];
    let rays = LuminousRays { origins: &origins, directions: &directions, flux: &flux };
    RaySet::luminous(rays, Default::default(), String::new()).unwrap().write(path).unwrap();
}

fn run(dir: &Path, text: &str) -> study::Study {
    let path = dir.join("scene.toml");
    std::fs::write(&path, text).unwrap();
    study::run(SceneFile::read(&path).unwrap().build().unwrap(), &Silent).unwrap()
}

const SQUARE: &str =
    "[[surface]]\nname = \"square\"\ngenerator = { kind = \"rectangle\", width_m = 0.2, height_m = 0.2 }\n\
                      transform = { translate_m = [0, 0, 1] }\nflip = true\nemit = { flux_lm = 1000 }\n";
const GRID: &str =
    "[[receiver]]\nname = \"floor\"\nkind = \"grid\"\ncentre_m = [0, 0, 0]\nsize_m = [2, 2]\ncells = [8, 8]\n\
                    [analysis]\nself_interception = false\nintensity = false\nphotometric_distance = false\n";

#[test]
fn a_ray_file_lights_a_grid_as_the_surface_it_was_sampled_from() {
    let dir = tempfile::tempdir().unwrap();
    write_square_rays(&dir.path().join("square.TM25RAY"), 400_000, 11);
    let surface = run(dir.path(), &format!("{SQUARE}{GRID}"));
    let rays = run(
        dir.path(),
        &format!("[[ray_source]]\nname = \"rays\"\nfile = \"square.TM25RAY\"\nposition_m = [0, 0, 1]\n{GRID}"),
    );
    let (a, b) = (&surface.receivers[0], &rays.receivers[0]);
    // The rays' standard errors are in the estimate (three of them, as the focused view's).
    let (largest, mean) = b.estimated_error.expect("an estimate");
    assert!(largest > 0.0 && mean > 0.0 && mean < 0.1, "{largest} {mean}");
    for (k, (ea, eb)) in a.illuminance.iter().zip(&b.illuminance).enumerate() {
        // Within 5 standard errors of the cell's count of rays (each 1000 lm / 400,000).
        let count = eb * b.areas[k] / (1000.0 / 400_000.0);
        let sigma = eb / count.sqrt();
        assert!((ea - eb).abs() <= 5.0 * sigma + 1e-3 * ea, "cell {k}: surface {ea} lx, rays {eb} lx ({count} rays)");
    }
    assert!((b.flux / a.flux - 1.0).abs() < 0.01, "{} {}", a.flux, b.flux);
    assert!((b.utilisation - b.flux / 1000.0).abs() < 1e-9);
    let v = study::report::report(&rays, &[]);
    assert_eq!(v["inputs"]["ray_sources"][0]["rays"], 400_000);
}

#[test]
fn a_rooms_surfaces_get_every_ray_and_reflect_them() {
    let dir = tempfile::tempdir().unwrap();
    write_square_rays(&dir.path().join("square.TM25RAY"), 20_000, 5);
    let room = |rho: f64| {
        format!(
            "[room]\nsize_m = [3, 3, 2.5]\npatch_size_m = 0.5\nceiling_reflectance = {rho}\nwall_reflectance = {rho}\n\
             floor_reflectance = {rho}\n[[ray_source]]\nname = \"rays\"\nfile = \"square.TM25RAY\"\n\
             position_m = [1.5, 1.5, 2.4]\nflux_lm = 600\n[[receiver]]\nname = \"floor\"\nkind = \"grid\"\n\
             centre_m = [1.5, 1.5, 0.8]\nsize_m = [3, 3]\ncells = [6, 6]\n[radiosity]\nresolution = 32\n"
        )
    };
    // Black: every ray lands once, and the floor's direct light is the rays'.
    let black = run(dir.path(), &room(0.0));
    let e = &black.interreflection.as_ref().unwrap().solution;
    assert!((e.emitted_lm - 600.0).abs() < 1e-9, "{}", e.emitted_lm);
    assert!(e.escaped_lm.abs() < 1e-9 * 600.0, "{}", e.escaped_lm);
    assert!((e.absorbed_lm - 600.0).abs() < 1e-9 * 600.0);
    // Grey: the walls add to the floor, the energy balances.
    let grey = run(dir.path(), &room(0.5));
    let g = &grey.interreflection.as_ref().unwrap().solution;
    assert!(((g.emitted_lm - g.absorbed_lm - g.escaped_lm - g.unshot_lm) / g.emitted_lm).abs() < 1e-12);
    let (direct, total) = (grey.receivers[0].direct.as_ref().unwrap().mean, grey.receivers[0].mean);
    assert!(total > 1.2 * direct, "{direct} {total}");
}

#[test]
fn what_a_ray_source_cannot_go_with_is_told_by_key() {
    let dir = tempfile::tempdir().unwrap();
    write_square_rays(&dir.path().join("square.TM25RAY"), 100, 1);
    let source = "[room]\nsize_m = [3, 3, 2.5]\n[[ray_source]]\nname = \"rays\"\nfile = \"square.TM25RAY\"\nposition_m = [1.5, 1.5, 2.4]\n";
    let grid = "[[receiver]]\nname = \"floor\"\nkind = \"grid\"\ncentre_m = [1.5, 1.5, 0.8]\nsize_m = [3, 3]\n";
    let cases = [
        (
            format!("{source}{grid}quantity = \"cylindrical\"\n"),
            "receiver[0].quantity: the ray sources' rays land on a receiver's cells",
        ),
        (
            format!(
                "{source}{grid}[[observer]]\nname = \"o\"\nposition_m = [1.5, 0.2, 1.2]\nline_of_sight = [0, 1, 0]\n"
            ),
            "ray_source[0]: a ray source gives no luminance to rate",
        ),
        (source.replace("square.TM25RAY", "square.ies") + grid, "ray_source[0].file: expected an IES TM-25 ray file"),
        (source.replace("square.TM25RAY", "missing.TM25RAY") + grid, "ray_source[0].file:"),
        (format!("{source}flux_lm = -1\n{grid}"), "ray_source[0].flux_lm: must be positive, got -1"),
    ];
    for (text, expected) in cases {
        let path = dir.path().join("scene.toml");
        std::fs::write(&path, &text).unwrap();
        let e =
            SceneFile::read(&path).and_then(|f| f.build()).err().unwrap_or_else(|| panic!("built: {text}")).to_string();
        assert!(e.contains(expected), "{e}\nexpected: {expected}");
    }
}

#[test]
fn a_sphere_about_a_ray_source_receives_every_ray() {
    // Mesh receivers get rays on their triangles: an inward sphere about the source takes all.
    let dir = tempfile::tempdir().unwrap();
    write_square_rays(&dir.path().join("square.TM25RAY"), 10_000, 2);
    let s = run(
        dir.path(),
        "[[ray_source]]\nname = \"rays\"\nfile = \"square.TM25RAY\"\n\
         [[receiver]]\nname = \"sphere\"\nkind = \"sphere\"\ncentre_m = [0, 0, 0]\nradius_m = 2\nsubdivisions = 3\n\
         [analysis]\nself_interception = false\nintensity = false\nphotometric_distance = false\n",
    );
    assert!((s.receivers[0].flux - 1000.0).abs() < 1e-9 * 1000.0, "{}", s.receivers[0].flux);
}
