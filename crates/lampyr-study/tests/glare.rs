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
    standard_room_of("panel.ldt", rho, rotate)
}

fn standard_room_of(file: &str, rho: &str, rotate: &str) -> String {
    format!(
        "[room]\nsize_m = [8, 16, 3.2]\n{rho}\n\
         [[luminaire_array]]\nname = \"panel\"\nphotometry = \"{file}\"\nrows = 16\ncolumns = 8\n\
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
    // The room 4H × 8H. Unturned, the luminaires' C0 lies across the line of sight and C270
    // points back at the eye: for this luminaire, symmetric about C0–C180, that is the table's
    // endwise (C90 back at the eye). Turned 90° about z, C180 points back: crosswise, by its
    // symmetry about C90–C270. The room's reflectances pick the column.
    let row = table.rows[10];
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
fn an_asymmetric_luminaire_turned_as_the_docs_say_rates_as_its_table() {
    // Brighter towards C0 than C180 and towards C90 than C270, with a 0.6 m × 0.3 m opening: the
    // turns docs/glare.md gives put C0 (crosswise) or C90 (endwise) back at the eye.
    use lampyr::photometry::ies::{LuminousOpening, REQUIRED_KEYWORDS};
    use lampyr::photometry::{IesFile, IntensityDistribution, Symmetry};
    let dir = tempfile::tempdir().unwrap();
    let d = IntensityDistribution::from_fn(Symmetry::None, 15.0, 5.0, |c, g| {
        let c = c.to_radians();
        if g <= 90.0 {
            400.0 * g.to_radians().cos() * (1.0 + 0.6 * c.cos() + 0.3 * c.sin()) + 20.0
        } else {
            0.0
        }
    })
    .unwrap();
    let mut ies = IesFile::new(d.clone());
    for keyword in REQUIRED_KEYWORDS {
        ies.set_keyword(keyword, "test");
    }
    ies.opening = LuminousOpening::rectangle(0.3, 0.6);
    let path = dir.path().join("odd.ies");
    ies.write(&path).unwrap();
    let (lum, shape) = read_glare_luminaire(&path).unwrap();
    let row = ugr_table(&lum.distribution, shape, 0.5).unwrap().rows[10];
    for (rotate, expected, other) in [("[0, 0, -90]", row[0], row[5]), ("[0, 0, 180]", row[5], row[0])] {
        let s = run(dir.path(), &standard_room_of("odd.ies", "", rotate));
        let ugr = s.observers[0].ugr.unwrap();
        assert!(
            (ugr - expected.unwrap()).abs() < 0.01,
            "{rotate}: {ugr} against {expected:?} ({other:?} the other way)"
        );
    }
    // The two ways differ for it, so the test tells them apart.
    assert!((row[0].unwrap() - row[5].unwrap()).abs() > 0.1, "{row:?}");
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
    let from = Path::new(env!("CARGO_MANIFEST_DIR")).join("../lampyr/tests/data/ugr/sample_05.ldt");
    std::fs::copy(from, dir.path().join("down.ldt")).unwrap();
    let down = "[[point_source]]\nname = \"d\"\nposition_m = [2, 2, 2.8]\nphotometry = \"down.ldt\"\n";
    let observer =
        |at: &str, sight: &str| format!("[[observer]]\nname = \"o\"\nposition_m = {at}\nline_of_sight = {sight}\n");
    let cases = [
        (format!("{panel}{}", observer("[2, 0.5, 1.2]", "[0, 1, 0]")), "observer[0]: has no background luminance: give background_luminance_cd_m2, or add [radiosity]"),
        (format!("{room}{panel}{}", observer("[2, 0.5, 1.2]", "[0, 0, -1]")), "observer[0].line_of_sight: [0.0, 0.0, -1.0] is zero or tilted more than 45° from the horizontal"),
        // A downlight whose luminous area is a cylinder 75 mm across and 83 mm high: the eye in it.
        (format!("{room}{down}{}", observer("[2, 2.01, 2.84]", "[0, 1, 0]")), "observer[0].position_m: the eye is inside the luminaire \"d\""),
        (format!("{room}{panel}{}", observer("[2, 5, 1.2]", "[0, 1, 0]")), "observer[0].position_m: the eye is outside the room"),
        (format!("{room}{panel}{}", observer("[2, 1, 2.8]", "[0, 1, 0]")), "observer[0].position_m: the eye must be above the room's floor and below its ceiling"),
        (
            format!("{room}[[point_source]]\nname = \"low\"\nposition_m = [2, 3, 1.0]\nphotometry = \"panel.ldt\"\n{}", observer("[2, 1, 1.2]", "[0, 1, 0]")),
            "observer[0].position_m: the luminaire \"low\" is not above the eye, and the room's flux transfer (CIE 190) takes every luminaire above it",
        ),
        (
            format!("{room}[[point_source]]\nname = \"bare\"\nposition_m = [1, 1, 2.5]\nintensity_cd = 100\n{}", observer("[2, 0.5, 1.2]", "[0, 1, 0]")),
            "point_source[0].intensity_cd: the point source \"bare\" cannot be rated for glare: a uniform intensity_cd gives no luminous area",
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

#[test]
fn an_opening_of_no_shape_matters_only_to_glare_and_a_black_room_is_refused() {
    use lampyr::photometry::ies::{LuminousOpening, REQUIRED_KEYWORDS};
    use lampyr::photometry::{IesFile, IntensityDistribution};
    let dir = tempfile::tempdir().unwrap();
    let mut ies = IesFile::new(IntensityDistribution::uniform(100.0).unwrap());
    for keyword in REQUIRED_KEYWORDS {
        ies.set_keyword(keyword, "test");
    }
    ies.opening = LuminousOpening { width: 0.3, length: -0.2, height: 0.0 };
    ies.write(dir.path().join("odd.ies")).unwrap();
    let source = "[room]\nsize_m = [4, 4, 2.8]\n[[point_source]]\nname = \"p\"\nposition_m = [2, 2, 2.7]\nphotometry = \"odd.ies\"\n";
    // Without observers the file lights the scene as before.
    let path = dir.path().join("scene.toml");
    std::fs::write(&path, source).unwrap();
    assert!(SceneFile::read(&path).unwrap().build().is_ok());
    let observer = "[[observer]]\nname = \"o\"\nposition_m = [2, 0.5, 1.2]\nline_of_sight = [0, 1, 0]\n";
    let e = error(dir.path(), &format!("{source}{observer}"));
    assert!(e.contains("point_source[0].photometry: the point source \"p\" cannot be rated for glare: its luminous opening (width 0.3 m, length -0.2 m, height 0 m) is none of the shapes"), "{e}");
    // A black room gives no background to rate against.
    sample(dir.path());
    let black = "[room]\nsize_m = [4, 4, 2.8]\nceiling_reflectance = 0\nwall_reflectance = 0\nfloor_reflectance = 0\n\
                 [[point_source]]\nname = \"p\"\nposition_m = [2, 3, 2.8]\nphotometry = \"panel.ldt\"\n";
    std::fs::write(&path, format!("{black}{observer}")).unwrap();
    let setup = SceneFile::read(&path).unwrap().build().unwrap();
    let e = study::run(setup, &Silent).err().expect("refused").to_string();
    assert!(
        e.contains("observer \"o\": the background luminance is 0 cd/m² (by the room flux transfer (CIE 190))"),
        "{e}"
    );
}
