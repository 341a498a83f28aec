//! Luminaire arrays: an array's light is the sum of its luminaires' placed one by one, its copies
//! stand where the rule says, and arrays that cannot be built are told by key.

use std::path::Path;

use lampyr::photometry::ies::REQUIRED_KEYWORDS;
use lampyr::photometry::{IesFile, IntensityDistribution, Symmetry};
use lampyr::progress::Silent;
use lampyr_study::scene_file::SceneFile;
use lampyr_study::study;

/// A downlight with a C dependence (so that rotations show): I = 300 (1 + cos γ)(1 + ½ cos C) cd
/// below the horizon.
fn write_downlight(dir: &Path) {
    let d = IntensityDistribution::from_fn(Symmetry::None, 15.0, 5.0, |c, g| {
        if g <= 90.0 {
            300.0 * (1.0 + g.to_radians().cos()) * (1.0 + 0.5 * c.to_radians().cos())
        } else {
            0.0
        }
    })
    .unwrap();
    let mut ies = IesFile::new(d);
    for keyword in REQUIRED_KEYWORDS {
        ies.set_keyword(keyword, "test");
    }
    ies.write(dir.join("down.ies")).unwrap();
}

const RECEIVER: &str =
    "[[receiver]]\nname = \"floor\"\nkind = \"grid\"\ncentre_m = [2, 1.5, 0.8]\nsize_m = [4, 3]\ncells = [8, 6]\n";

fn run(dir: &Path, text: &str) -> (Vec<f64>, lampyr_study::scene_file::SceneSetup) {
    let path = dir.join("scene.toml");
    std::fs::write(&path, text).unwrap();
    let setup = SceneFile::read(&path).unwrap().build().unwrap();
    let kept = setup.clone();
    let study = study::run(setup, &Silent).unwrap();
    (study.receivers[0].illuminance.clone(), kept)
}

#[test]
fn an_arrays_light_is_the_sum_of_its_luminaires_one_by_one() {
    let dir = tempfile::tempdir().unwrap();
    write_downlight(dir.path());
    let room = "[room]\nsize_m = [4, 3, 3]\n";
    let array =
        "[[luminaire_array]]\nname = \"down\"\nphotometry = \"down.ies\"\nflux_lm = 1000\nrows = 2\ncolumns = 3\n\
                 spacing_m = [1.2, 1.0]\nmounting_height_m = 2.8\nrotate_deg = [0, 0, 30]\n";
    let analysis = "[analysis]\nintensity = false\nphotometric_distance = false\n";
    let (together, setup) = run(dir.path(), &format!("{room}{array}{RECEIVER}{analysis}"));
    assert_eq!(setup.point_sources.len(), 6);
    // Copy (r, c) at (2 + (c − 1) 1.2, 1.5 + (r − ½) 1.0, 2.8): the room's centre is the default.
    let names: Vec<&str> = setup.point_sources.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["down[0,0]", "down[0,1]", "down[0,2]", "down[1,0]", "down[1,1]", "down[1,2]"]);
    let p = setup.point_sources[5].position;
    assert!((p - lampyr::geometry::DVec3::new(3.2, 2.0, 2.8)).length() < 1e-12, "{p}");
    assert!((setup.point_sources[0].distribution.total_flux() - 1000.0).abs() < 1e-9);
    let mut sum = vec![0.0; together.len()];
    for ps in &setup.point_sources {
        let one = format!(
            "{room}[[point_source]]\nname = \"one\"\nposition_m = [{}, {}, {}]\nphotometry = \"down.ies\"\nflux_lm = 1000\n\
             rotate_deg = [0, 0, 30]\n{RECEIVER}{analysis}",
            ps.position.x, ps.position.y, ps.position.z
        );
        let (e, _) = run(dir.path(), &one);
        sum.iter_mut().zip(&e).for_each(|(s, e)| *s += e);
    }
    for (k, (a, b)) in together.iter().zip(&sum).enumerate() {
        assert!((a - b).abs() <= 1e-12 * b.max(1.0), "point {k}: array {a} lx, one by one {b} lx");
    }
    // The rotation turns the distribution: without it the values differ.
    let (plain, _) =
        run(dir.path(), &format!("{room}{}{RECEIVER}{analysis}", array.replace("rotate_deg = [0, 0, 30]\n", "")));
    assert!(plain.iter().zip(&together).any(|(a, b)| (a - b).abs() > 1e-3 * b));
}

#[test]
fn a_lamp_surface_is_repeated_and_takes_no_part_itself() {
    let dir = tempfile::tempdir().unwrap();
    let lamp = "[[surface]]\nname = \"lamp\"\ngenerator = { kind = \"globe\", segments_around = 8 }\nemit = { flux_lm = 800 }\n";
    let array =
        "[[luminaire_array]]\nname = \"globes\"\nsurface = \"lamp\"\nrows = 1\ncolumns = 2\nspacing_m = [2, 1]\n\
                 centre_m = [2, 1.5]\nmounting_height_m = 2.5\n";
    let analysis = "[analysis]\nintensity = false\nphotometric_distance = false\nself_interception = false\n";
    let (e, setup) = run(dir.path(), &format!("{lamp}{array}{RECEIVER}{analysis}"));
    let names: Vec<&str> = setup.surfaces.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["globes[0,0]", "globes[0,1]"]);
    for (s, x) in setup.surfaces.iter().zip([1.0, 3.0]) {
        let b = s.mesh.bounds();
        let centre = 0.5 * (b.min + b.max);
        assert!((centre - lampyr::geometry::DVec3::new(x, 1.5, 2.5)).length() < 1e-9, "{centre}");
        assert!(s.emission.is_some());
    }
    // The same as the two surfaces given by hand where the array put them.
    let centre = {
        let s = &setup.surfaces[0];
        let b = s.mesh.bounds();
        let own = SceneFile::parse(lamp, "x.toml").unwrap().build().unwrap();
        let ob = own.surfaces[0].mesh.bounds();
        0.5 * (b.min + b.max) - 0.5 * (ob.min + ob.max)
    };
    let by_hand: String = [0.0, 2.0]
        .iter()
        .enumerate()
        .map(|(k, dx)| {
            format!(
                "[[surface]]\nname = \"g{k}\"\ngenerator = {{ kind = \"globe\", segments_around = 8 }}\nemit = {{ flux_lm = 800 }}\n\
                 transform = {{ translate_m = [{}, {}, {}] }}\n",
                centre.x + dx,
                centre.y,
                centre.z
            )
        })
        .collect();
    let (hand, _) = run(dir.path(), &format!("{by_hand}{RECEIVER}{analysis}"));
    for (a, b) in e.iter().zip(&hand) {
        assert!((a - b).abs() <= 1e-9 * b.max(1.0), "array {a} lx, by hand {b} lx");
    }
}

#[test]
fn arrays_that_cannot_be_built_are_told_by_key() {
    let dir = tempfile::tempdir().unwrap();
    write_downlight(dir.path());
    let error = |text: &str| {
        let path = dir.path().join("bad.toml");
        std::fs::write(&path, format!("{text}{RECEIVER}")).unwrap();
        match SceneFile::read(&path).and_then(|s| s.build()) {
            Ok(_) => "(built)".to_string(),
            Err(e) => e.to_string().replace(&path.display().to_string(), "bad.toml"),
        }
    };
    let array = |extra: &str| {
        format!("[[luminaire_array]]\nname = \"a\"\nrows = 2\ncolumns = 2\nspacing_m = [1, 1]\nmounting_height_m = 2.5\n{extra}")
    };
    let room = "[room]\nsize_m = [4, 3, 3]\n";
    let e = error(&format!("{room}{}", array("photometry = \"down.ies\"\ncentre_m = [3.8, 1.5]\n")));
    assert!(e.starts_with("bad.toml:3: luminaire_array[0]: the luminaire of row 0, column 1 stands at (4.300, 1.000, 2.500) m, outside the room (0.000 to 4.000"), "{e}");
    let e = error(&format!("{room}{}", array("photometry = \"down.ies\"\n").replace("= 2.5", "= 3.5")));
    assert!(e.contains("row 0, column 0 stands at (1.500, 1.000, 3.500) m, outside the room"), "{e}");
    assert!(error(&array("")).contains("luminaire_array[0]: give photometry"));
    assert!(error(&array("photometry = \"down.txt\"\n")).contains("luminaire_array[0].photometry: expected an .ies"));
    assert!(error(&array("surface = \"nowhere\"\n"))
        .contains("luminaire_array[0].surface: no surface is named \"nowhere\""));
    let wall = "[[surface]]\nname = \"wall\"\ngenerator = { kind = \"rectangle\", width_m = 1, height_m = 1 }\n";
    let e = error(&format!("{wall}{}", array("surface = \"wall\"\n")));
    assert!(e.contains("luminaire_array[0].surface: the surface \"wall\" does not emit"), "{e}");
    let e = error(&array("photometry = \"down.ies\"\n").replace("rows = 2", "rows = 0"));
    assert!(e.contains("luminaire_array[0].rows: must be at least 1"), "{e}");
    let e = error(&array("photometry = \"down.ies\"\n").replace("[1, 1]", "[1, -1]"));
    assert!(e.contains("luminaire_array[0].spacing_m[1]: must be positive, got -1"), "{e}");
    let e = error(&array("photometry = \"missing.ies\"\n"));
    assert!(e.contains("luminaire_array[0].photometry:") && e.contains("missing.ies"), "{e}");
    let e = error(
        &array("photometry = \"down.ies\"\n").replace("rows = 2", "rows = 200").replace("columns = 2", "columns = 200"),
    );
    assert!(e.contains("200 × 200 luminaires, more than the 10000 an array may hold"), "{e}");
    // A lamp mesh that sticks out of the room.
    let lamp = "[[surface]]\nname = \"lamp\"\ngenerator = { kind = \"globe\", segments_around = 8 }\nemit = { flux_lm = 800 }\n";
    let e = error(&format!(
        "{room}{lamp}{}",
        array("surface = \"lamp\"\n").replace("mounting_height_m = 2.5", "mounting_height_m = 2.97")
    ));
    assert!(e.contains("the luminaire of row 0, column 0 reaches") && e.contains("outside the room"), "{e}");
}
