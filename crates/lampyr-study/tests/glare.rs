//! Glare at observers in scenes: a standard room built as a scene rates as the luminaire's UGR
//! table says; more and brighter luminaires glare more; lamp meshes and point sources take part;
//! what cannot be rated is told by key.

use std::path::{Path, PathBuf};

use lampyr::glare::{read_glare_luminaire, ugr_table};
use lampyr::progress::Silent;
use lampyr_study::scene_file::SceneFile;
use lampyr_study::study::{self, glare::BackgroundSource};

fn sample(dir: &Path) -> PathBuf {
    let from = Path::new(env!("CARGO_MANIFEST_DIR")).join("../lampyr/tests/data/ugr/sample_11.ldt");
    let to = dir.join("panel.ldt");
    std::fs::copy(from, &to).unwrap();
    to
}

fn run(dir: &Path, text: &str) -> study::Study {
    let path = dir.join("scene.toml");
    std::fs::write(&path, text).unwrap();
    let setup = SceneFile::read(&path).unwrap().build().unwrap();
    study::run(setup, &Silent).unwrap()
}

fn error(dir: &Path, text: &str) -> String {
    let path = dir.join("scene.toml");
    std::fs::write(&path, text).unwrap();
    match SceneFile::read(&path).and_then(|f| f.build()) {
        Ok(_) => panic!("built: {text}"),
        Err(e) => e.to_string(),
    }
}

/// CIE 190's room 4H × 8H (H = 2 m from the eye at 1.2 m to the ceiling at 3.2 m), the luminaire
/// every 0.5 H, the observer at the middle of the wall y = 0 looking along +y.
fn standard_room(rho: &str, rotate: &str) -> String {
    format!(
        "[room]\nsize_m = [8, 16, 3.2]\n{rho}\n\
         [[luminaire_array]]\nname = \"panel\"\nphotometry = \"panel.ldt\"\nrows = 16\ncolumns = 8\n\
         spacing_m = [1, 1]\nmounting_height_m = 3.2\nrotate_deg = {rotate}\n\
         [[observer]]\nname = \"wall\"\nposition_m = [4, 1e-6, 1.2]\nline_of_sight = [0, 1, 0]\n"
    )
}

#[test]
fn a_standard_room_built_as_a_scene_rates_as_the_luminaires_ugr_table() {
    let dir = tempfile::tempdir().unwrap();
    let file = sample(dir.path());
    let (lum, shape) = read_glare_luminaire(&file).unwrap();
    let table = ugr_table(&lum.distribution, shape, 0.5).unwrap();
    let row = table.rows[10]; // 4H × 8H
                              // Unturned, the luminaires' C0 lies across the line of sight: seen endwise. Turned 90° about
                              // z, C0 lies along it: crosswise. The room's reflectances pick the column.
    let cases = [
        ("", "[0, 0, 0]", row[5]),
        ("", "[0, 0, 90]", row[0]),
        ("ceiling_reflectance = 0.5\nwall_reflectance = 0.3", "[0, 0, 0]", row[8]),
        ("ceiling_reflectance = 0.3\nwall_reflectance = 0.3", "[0, 0, 90]", row[4]),
    ];
    for (rho, rotate, expected) in cases {
        let s = run(dir.path(), &standard_room(rho, rotate));
        let o = &s.observers[0];
        assert_eq!(o.background_source, BackgroundSource::RoomFluxTransfer);
        let (ugr, expected) = (o.ugr.unwrap(), expected.unwrap());
        assert!((ugr - expected).abs() < 0.01, "{rho} {rotate}: {ugr} against the table's {expected}");
        // Every luminaire ahead counts (those at |T| > 3R are left out by the position index).
        assert!(o.seen.len() > 100 && o.seen.len() <= 128, "{}", o.seen.len());
    }
}

#[test]
fn more_luminaires_and_brighter_ones_glare_more() {
    let dir = tempfile::tempdir().unwrap();
    let file_flux = read_glare_luminaire(&sample(dir.path())).unwrap().0.distribution.total_flux();
    let array = |name: &str, flux: &str, y: f64| {
        format!(
            "[[luminaire_array]]\nname = \"{name}\"\nphotometry = \"panel.ldt\"\n{flux}rows = 2\ncolumns = 3\n\
             spacing_m = [1.2, 1.2]\ncentre_m = [2, {y}]\nmounting_height_m = 2.8\n"
        )
    };
    let observer = "[[observer]]\nname = \"o\"\nposition_m = [2, 0.5, 1.2]\nline_of_sight = [0, 1, 0]\n\
                    background_luminance_cd_m2 = 40\n";
    let ugr = |text: String| run(dir.path(), &text).observers[0].ugr.unwrap();
    let one = ugr(format!("{}{observer}", array("a", "", 3.0)));
    let two = ugr(format!("{}{}{observer}", array("a", "", 3.0), array("b", "", 6.0)));
    let bright = ugr(format!("{}{observer}", array("a", "flux_lm = 1300\n", 3.0)));
    assert!(two > one, "{one} {two}");
    // Twice the light (the file's 650 lm made 1300) at the same background: Σ L²ω four times,
    // + 8 log₁₀ 4.
    let k = 1300.0 / file_flux;
    assert!((k - 2.0).abs() < 0.01, "{file_flux}");
    assert!((bright - one - 8.0 * (k * k).log10()).abs() < 1e-9, "{one} {bright}");
    // Given, the background is taken as it is.
    let s = run(dir.path(), &format!("{}{observer}", array("a", "", 3.0)));
    assert_eq!(s.observers[0].background_source, BackgroundSource::Given);
    assert_eq!(s.observers[0].background_luminance, 40.0);
}

#[test]
fn the_radiosity_solve_gives_the_background_and_lamp_meshes_glare_too() {
    let dir = tempfile::tempdir().unwrap();
    sample(dir.path());
    // A 4 m × 4 m room with two panels as point sources and a glowing ceiling panel as a mesh.
    let text = "[room]\nsize_m = [4, 4, 2.8]\npatch_size_m = 0.5\n\
                [[luminaire_array]]\nname = \"panel\"\nphotometry = \"panel.ldt\"\nrows = 1\ncolumns = 2\n\
                spacing_m = [2, 1]\ncentre_m = [2, 2.5]\nmounting_height_m = 2.8\n\
                [[surface]]\nname = \"glow\"\ngenerator = { kind = \"rectangle\", width_m = 0.6, height_m = 0.6, nx = 2, ny = 2 }\n\
                transform = { translate_m = [2, 3.5, 2.79] }\nflip = true\nemit = { luminance_cd_m2 = 3000 }\n\
                [radiosity]\n\
                [[observer]]\nname = \"o\"\nposition_m = [2, 0.5, 1.2]\nline_of_sight = [0, 1, 0]\n";
    let s = run(dir.path(), text);
    let o = &s.observers[0];
    assert_eq!(o.background_source, BackgroundSource::Radiosity);
    let names: Vec<&str> = o.seen.iter().map(|l| l.name.as_str()).collect();
    assert!(names.contains(&"glow") && names.contains(&"panel[0,0]") && names.contains(&"panel[0,1]"), "{names:?}");
    let glow = o.seen.iter().find(|l| l.name == "glow").unwrap().term;
    // The mesh's luminance is its own, and its solid angle about the panel's 0.36 m² over r².
    assert!((glow.luminance - 3000.0).abs() < 1e-9, "{}", glow.luminance);
    let to = lampyr::geometry::DVec3::new(2.0, 3.5, 2.79) - o.setup.eye;
    let omega = 0.36 * (to.z / to.length()) / to.length_squared();
    assert!((glow.solid_angle / omega - 1.0).abs() < 0.02, "{} {omega}", glow.solid_angle);
    // The indirect light at the eye: of the order of the walls' by the flux transfer.
    assert!(o.background_luminance > 5.0 && o.background_luminance < 200.0, "{}", o.background_luminance);
    assert!(o.ugr.unwrap() > 10.0 && o.ugr.unwrap() < 35.0, "{:?}", o.ugr);
}

#[test]
fn what_cannot_be_rated_is_told_by_key() {
    let dir = tempfile::tempdir().unwrap();
    sample(dir.path());
    let panel = "[[point_source]]\nname = \"p\"\nposition_m = [2, 2, 2.8]\nphotometry = \"panel.ldt\"\n";
    let room = "[room]\nsize_m = [4, 4, 2.8]\n";
    let observer =
        |at: &str, sight: &str| format!("[[observer]]\nname = \"o\"\nposition_m = {at}\nline_of_sight = {sight}\n");
    let cases = [
        (format!("{panel}{}", observer("[2, 0.5, 1.2]", "[0, 1, 0]")), "observer[0]: has no background luminance: give background_luminance_cd_m2, or add [radiosity]"),
        (format!("{room}{panel}{}", observer("[2, 0.5, 1.2]", "[0, 0, -1]")), "observer[0].line_of_sight: [0.0, 0.0, -1.0] is zero or vertical"),
        (format!("{room}{panel}{}", observer("[2, 2.1, 2.75]", "[0, 1, 0]")), "observer[0].position_m: the eye is inside the luminaire \"p\""),
        (format!("{room}{panel}{}", observer("[2, 5, 1.2]", "[0, 1, 0]")), "observer[0].position_m: the eye is outside the room"),
        (
            format!("{room}[[point_source]]\nname = \"bare\"\nposition_m = [1, 1, 2.5]\nintensity_cd = 100\n{}", observer("[2, 0.5, 1.2]", "[0, 1, 0]")),
            "observer: the point source \"bare\" gives no luminous area",
        ),
        (
            format!("{room}{panel}[[surface]]\nname = \"glow\"\ngenerator = {{ kind = \"rectangle\", width_m = 0.6, height_m = 0.6 }}\ntransform = {{ translate_m = [2, 3, 2.7] }}\nemit = {{ flux_lm = 100 }}\n{}", observer("[2, 0.5, 1.2]", "[0, 1, 0]")),
            "the room's flux transfer counts photometric luminaires, and surface[0] emits",
        ),
        (
            format!("{room}{panel}{}background_luminance_cd_m2 = -3\n", observer("[2, 0.5, 1.2]", "[0, 1, 0]")),
            "observer[0].background_luminance_cd_m2: must be positive, got -3",
        ),
    ];
    for (text, expected) in cases {
        let e = error(dir.path(), &text);
        assert!(e.contains(expected), "{e}\nexpected: {expected}");
        assert!(e.contains("scene.toml"), "{e}");
    }
}
