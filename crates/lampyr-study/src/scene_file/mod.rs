//! Scene files: a TOML description of the emitting surfaces, point sources, receivers, analysis
//! and outputs of a run, parsed, checked and built into plain typed data in metres.
//!
//! ```toml
//! [[surface]]
//! name = "lamp"
//! generator = { kind = "spiral", preset = "23W" }
//! emit = { flux_lm = 1500 }
//!
//! [[receiver]]
//! name = "floor"
//! kind = "grid"
//! centre_m = [0, 0, -1]
//! size_m = [2, 2]
//! ```
//!
//! `docs/scene.md` documents every key, its unit and its default. Reading goes in two steps:
//! [`SceneFile::read`] (or [`SceneFile::parse`]) parses the text and checks everything that needs
//! no other file (an unknown or misspelt key, a value out of range, keys that exclude each other);
//! [`SceneFile::build`] then loads the meshes and photometry files, runs the generators, applies the
//! transforms and returns a [`SceneSetup`]. Every error of either step is an [`Error::Scene`]
//! naming the scene file, the line and the key:
//! `scene.toml:14: surface[1].emit.flux_lm: must be positive, got -3`.
//!
//! Relative paths inside a scene are taken from the scene file's folder.

mod array;
mod default;
mod generator;
pub(crate) mod locate;
mod observer;
mod raw;
mod ray_source;
mod receiver;
mod room;
mod setup;
mod source;
mod surface;
mod validate;

use std::path::{Path, PathBuf};

pub use default::DEFAULT_SCENE_TOML;
#[cfg(test)]
pub(crate) use receiver::grid_frame;
pub use receiver::{grid_spacing_m, MAX_RECEIVER_POINTS};
pub use setup::{
    AnalysisOptions, Emission, GridShape, IlluminanceMethod, ObserverSetup, OutputOptions, PointSourceSetup,
    RadiosityOptions, ReceiverKind, ReceiverSetup, Requirement, RoomSetup, SceneSetup, SurfaceSetup,
    MAX_RAYS_PER_PATCH, MAX_RESOLUTION,
};
pub use validate::{MAX_GENERATED_CELLS, MAX_SCENE_CELLS, MAX_SCENE_POINTS};

use lampyr::{Error, Result};
use locate::Context;
use raw::RawScene;

/// The text of a TOML file (a scene, a study): an error naming the file where it cannot be read or
/// is not UTF-8.
pub fn read_text(path: &Path) -> Result<String> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    String::from_utf8(bytes).map_err(|e| Error::Scene {
        path: path.to_path_buf(),
        line: None,
        key: String::new(),
        message: format!("is not UTF-8 text (byte {} is not)", e.utf8_error().valid_up_to()),
    })
}

/// A parsed and checked scene file, ready to [`build`](SceneFile::build).
#[derive(Debug)]
pub struct SceneFile {
    cx: Context,
    raw: RawScene,
}

impl SceneFile {
    /// Reads and checks the scene file at `path`.
    pub fn read(path: impl AsRef<Path>) -> Result<SceneFile> {
        let path = path.as_ref();
        SceneFile::parse(&read_text(path)?, path)
    }

    /// Parses and checks scene `text`; `path` names it in messages, and relative paths inside it
    /// are taken from its folder.
    pub fn parse(text: &str, path: impl AsRef<Path>) -> Result<SceneFile> {
        let cx = Context::new(text, path.as_ref());
        let raw: RawScene = toml::from_str(text).map_err(|e| cx.toml_error(text, &e))?;
        validate::validate(&raw, &cx)?;
        for (i, a) in raw.luminaire_array.iter().enumerate() {
            array::check_array(a, &format!("luminaire_array[{i}]"), &raw.surface, &cx)?;
        }
        for (i, o) in raw.observer.iter().enumerate() {
            observer::check_observer(o, &format!("observer[{i}]"), &raw, &cx)?;
        }
        for (i, r) in raw.ray_source.iter().enumerate() {
            ray_source::check_ray_source(r, &format!("ray_source[{i}]"), &raw, &cx)?;
        }
        Ok(SceneFile { cx, raw })
    }

    /// The scene file as named in messages.
    pub fn path(&self) -> &Path {
        &self.cx.path
    }

    /// The folder relative paths inside the scene are taken from.
    pub fn folder(&self) -> &Path {
        &self.cx.dir
    }

    /// Loads the meshes and photometry files, runs the generators and applies the transforms.
    pub fn build(&self) -> Result<SceneSetup> {
        let cx = &self.cx;
        let raw = &self.raw;
        let surfaces =
            raw.surface.iter().enumerate().map(|(i, s)| surface::build_surface(s, &format!("surface[{i}]"), cx));
        let point_sources = raw
            .point_source
            .iter()
            .enumerate()
            .map(|(i, p)| source::build_point_source(p, &format!("point_source[{i}]"), cx));
        let radiometric = raw.surface.iter().flat_map(|s| s.emit.iter().flat_map(|e| e.given())).any(|(_, _, w)| w);
        let receivers = raw
            .receiver
            .iter()
            .enumerate()
            .map(|(i, r)| receiver::build_receiver(r, &format!("receiver[{i}]"), cx, radiometric));
        let mut surfaces: Vec<SurfaceSetup> = surfaces.collect::<Result<_>>()?;
        let room = match &raw.room {
            Some(r) => Some(room::build_room(r, cx, &mut surfaces)?),
            None => None,
        };
        let mut point_sources: Vec<PointSourceSetup> = point_sources.collect::<Result<_>>()?;
        array::build_arrays(&raw.luminaire_array, cx, room.as_ref(), &mut surfaces, &mut point_sources)?;
        let observers = observer::build_observers(raw, cx, radiometric, room.as_ref(), &surfaces, &point_sources)?;
        let receivers: Vec<ReceiverSetup> = receivers.collect::<Result<_>>()?;
        let quantities: Vec<_> = receivers.iter().map(|r| r.quantity).collect();
        ray_source::check_receivers(raw, &quantities, cx)?;
        let ray_sources = raw
            .ray_source
            .iter()
            .enumerate()
            .map(|(i, r)| ray_source::build_ray_source(r, &format!("ray_source[{i}]"), cx))
            .collect::<Result<_>>()?;
        Ok(SceneSetup {
            source: Some(PathBuf::from(&cx.path)),
            seed: raw.settings.seed,
            radiometric,
            room,
            radiosity: raw.radiosity.clone(),
            surfaces,
            point_sources,
            receivers,
            observers,
            ray_sources,
            analysis: raw.analysis.clone(),
            output: raw.output.clone(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use lampyr::geometry::{triangle_cross, DVec3};
    use lampyr::lamp::{check, TUBE_OBJECT};
    use lampyr::photometry::{ies::REQUIRED_KEYWORDS, IesFile, IntensityDistribution};

    const DOCS: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/scene.md"));

    fn build(text: &str) -> SceneSetup {
        SceneFile::parse(text, "scene.toml").unwrap().build().unwrap()
    }

    /// The ```toml blocks of a Markdown text.
    fn toml_blocks(markdown: &str) -> Vec<String> {
        let mut blocks = Vec::new();
        let mut current: Option<String> = None;
        for line in markdown.lines() {
            match (&mut current, line.trim_end()) {
                (None, "```toml") => current = Some(String::new()),
                (Some(block), "```") => {
                    blocks.push(std::mem::take(block));
                    current = None;
                }
                (Some(block), _) => {
                    block.push_str(line);
                    block.push('\n');
                }
                (None, _) => {}
            }
        }
        blocks
    }

    /// The files the examples of `docs/scene.md` refer to: a 1200 mm × 600 mm desk top, a
    /// uniform 100 cd IES file, a 600 mm square panel's and an LED's ray file.
    fn write_fixtures(dir: &Path) {
        let desk = "o top\nv -600 -300 0\nv 600 -300 0\nv 600 300 0\nv -600 300 0\nf 1 2 3 4\n";
        std::fs::write(dir.join("desk.obj"), desk).unwrap();
        let mut ies = IesFile::new(IntensityDistribution::uniform(100.0).unwrap());
        for keyword in REQUIRED_KEYWORDS {
            ies.set_keyword(keyword, "lampyr test");
        }
        ies.write(dir.join("downlight.ies")).unwrap();
        ies.opening = lampyr::photometry::ies::LuminousOpening::rectangle(0.6, 0.6);
        ies.write(dir.join("panel.ies")).unwrap();
        // An LED's rays, along +z.
        let (origins, directions, flux) =
            (vec![DVec3::ZERO; 3], vec![DVec3::Z, DVec3::new(0.0, 0.6, 0.8), DVec3::X], vec![0.1; 3]);
        let rays = lampyr::photometry::tm25::LuminousRays { origins: &origins, directions: &directions, flux: &flux };
        let set = lampyr::photometry::tm25::RaySet::luminous(rays, Default::default(), String::new()).unwrap();
        set.write(dir.join("led.TM25RAY")).unwrap();
    }

    #[test]
    fn every_example_of_the_documentation_parses_and_builds() {
        let blocks = toml_blocks(DOCS);
        assert!(blocks.len() >= 3, "found {} examples", blocks.len());
        let dir = tempfile::tempdir().unwrap();
        write_fixtures(dir.path());
        for (i, block) in blocks.iter().enumerate() {
            let path = dir.path().join(format!("example-{i}.toml"));
            std::fs::write(&path, block).unwrap();
            let scene = SceneFile::read(&path).and_then(|s| s.build()).unwrap_or_else(|e| panic!("example {i}: {e}"));
            assert!(!scene.surfaces.is_empty() || !scene.point_sources.is_empty() || !scene.ray_sources.is_empty());
            assert!(!scene.receivers.is_empty(), "example {i}");
            assert_eq!(scene.source.as_deref(), Some(path.as_path()));
        }
        // The documentation shows the default scene as it is.
        assert!(blocks.iter().any(|b| b == DEFAULT_SCENE_TOML), "docs/scene.md lacks DEFAULT_SCENE_TOML verbatim");
    }

    #[test]
    fn the_complete_example_builds_what_it_says() {
        let blocks = toml_blocks(DOCS);
        let text = blocks.iter().find(|b| b.contains("name = \"desk\"")).expect("the complete example");
        let dir = tempfile::tempdir().unwrap();
        write_fixtures(dir.path());
        let path = dir.path().join("scene.toml");
        std::fs::write(&path, text).unwrap();
        let scene = SceneFile::read(&path).unwrap().build().unwrap();
        assert_eq!(scene.seed, 42);
        assert!(!scene.radiometric);
        // The desk: 1.2 m × 0.6 m from millimetres, at 0.75 m.
        let desk = scene.surfaces.iter().find(|s| s.name == "desk").unwrap();
        assert!((desk.mesh.area() - 0.72).abs() < 1e-12);
        assert!(desk.mesh.vertices.iter().all(|v| (v.z - 0.75).abs() < 1e-12));
        assert!(desk.emission.is_none() && desk.emitting.iter().all(|e| !e));
        // The room's floor reflects 0.3, its other faces 0.7.
        let room = scene.surfaces.iter().find(|s| s.name == "room").unwrap();
        for t in 0..room.mesh.len() {
            let floor = room.mesh.objects[room.mesh.triangle_object[t] as usize].name == "z-";
            assert_eq!(room.reflectance[t], if floor { 0.3 } else { 0.7 });
        }
        // The flipped panel faces into the room (+y).
        let panel = scene.surfaces.iter().find(|s| s.name == "panel").unwrap();
        let [a, b, c] = panel.mesh.triangle(0);
        assert!((triangle_cross(a, b, c).normalize() - DVec3::Y).length() < 1e-12);
        assert_eq!(panel.emission, Some(Emission::Luminance(500.0)));
        // The downlight is rescaled to 1000 lm.
        let downlight = &scene.point_sources[0];
        assert!((downlight.distribution.total_flux() - 1000.0).abs() < 1e-6);
        assert_eq!(scene.point_sources[1].distribution.max_intensity(), 60.0);
        // The floor grid follows EN 12464-1: d = 4 m, p = 0.2 × 5^log10(4) = 0.526 m.
        let floor = scene.receivers.iter().find(|r| r.name == "floor").unwrap();
        let grid = floor.grid.unwrap();
        assert_eq!((grid.nx, grid.ny), (8, 6));
        assert_eq!(
            scene.analysis.illuminance_method,
            IlluminanceMethod::FormFactor(lampyr::formfactor::Method::Hemicube)
        );
        assert!(!scene.output.ldt && !scene.output.ply && scene.output.png);
        let screen = scene.receivers.iter().find(|r| r.name == "screen").unwrap();
        assert!(screen.occludes && screen.kind == ReceiverKind::Mesh);
    }

    #[test]
    fn the_default_scene_file_builds_the_default_scene() {
        let parsed = build(DEFAULT_SCENE_TOML);
        let built = SceneSetup::default_scene();
        assert_eq!(built.source, None);
        assert_eq!(parsed.surfaces.len(), 1);
        let (a, b) = (&parsed.surfaces[0], &built.surfaces[0]);
        assert_eq!(a.name, b.name);
        assert_eq!(a.mesh.len(), b.mesh.len());
        assert_eq!(a.mesh.triangles, b.mesh.triangles);
        assert_eq!(a.mesh.vertices.len(), b.mesh.vertices.len());
        // The same bits: a shift of 1e-12 m changes the lamp's patches, and so every number after.
        let differing = a.mesh.vertices.iter().zip(&b.mesh.vertices).filter(|(p, q)| p != q).count();
        let first = a.mesh.vertices.iter().zip(&b.mesh.vertices).find(|(p, q)| p != q);
        assert_eq!(differing, 0, "{differing} vertices differ, the first: {first:?}");
        assert_eq!(a.mesh.objects, b.mesh.objects);
        assert_eq!(a.mesh.triangle_object, b.mesh.triangle_object);
        assert_eq!(a.mesh.triangle_face, b.mesh.triangle_face);
        assert_eq!(a.mesh.name, b.mesh.name);
        assert_eq!(a.lamp, b.lamp);
        assert_eq!(a.emission, b.emission);
        assert_eq!(a.emitting, b.emitting);
        assert_eq!(a.reflectance, b.reflectance);
        assert_eq!(a.transmittance, b.transmittance);
        assert_eq!(a.patch_size_m, b.patch_size_m);
        let (g, h) = (&parsed.receivers[0], &built.receivers[0]);
        assert_eq!((g.name.as_str(), g.kind, g.occludes), (h.name.as_str(), h.kind, h.occludes));
        assert_eq!(g.grid, h.grid);
        assert_eq!(g.points.len(), h.points.len());
        assert_eq!(g.points, h.points);
        assert_eq!(g.normals, h.normals);
        assert_eq!(g.areas, h.areas);
        assert_eq!(parsed.analysis, built.analysis);
        assert_eq!(parsed.output, built.output);
        assert_eq!((parsed.seed, parsed.radiometric), (built.seed, built.radiometric));
        assert!(parsed.room.is_none() && built.room.is_none());
        assert!(parsed.radiosity.is_none() && built.radiosity.is_none());
        assert!(parsed.point_sources.is_empty() && built.point_sources.is_empty());
    }

    #[test]
    fn the_default_scene_hangs_the_lamp_base_up_1_m_above_the_work_plane() {
        let scene = SceneSetup::default_scene();
        let lamp = &scene.surfaces[0];
        let mesh = &lamp.mesh;
        let z_range = |keep: &dyn Fn(usize) -> bool| {
            (0..mesh.len())
                .filter(|&t| keep(t))
                .flat_map(|t| mesh.triangle(t))
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p.z), hi.max(p.z)))
        };
        let (tube_low, tube_high) = z_range(&|t| lamp.emitting[t]);
        assert!((0.5 * (tube_low + tube_high) - 1.0).abs() < 1e-12);
        let base = surface::of_object(mesh, lampyr::lamp::BASE_OBJECT);
        let (base_low, _) = z_range(&|t| base[t]);
        assert!(base_low > tube_high, "the base hangs above the tube");
        // Emitting triangles are exactly the tube's; the base reflects 0.2, the rest nothing.
        assert_eq!(lamp.emitting, surface::of_object(mesh, TUBE_OBJECT));
        for (reflectance, on_base) in lamp.reflectance.iter().zip(&base) {
            assert_eq!(*reflectance, if *on_base { 0.2 } else { 0.0 });
        }
        assert_eq!(lamp.emission, Some(Emission::Flux(1500.0)));
        let exitance = lamp.emission.unwrap().exitance(lamp.emitting_area_m2());
        assert!((exitance * lamp.emitting_area_m2() - 1500.0).abs() < 1e-9);
        // The work-plane: 25 × 25 cells of 0.08 m at z = 0, facing up, under the lamp's axis.
        let plane = &scene.receivers[0];
        assert_eq!(plane.points.len(), 625);
        assert!((plane.area_m2() - 4.0).abs() < 1e-12);
        assert!(plane.normals.iter().all(|n| *n == DVec3::Z));
        assert!(plane.points.iter().all(|p| p.z == 0.0 && p.x.abs() < 1.0 && p.y.abs() < 1.0));
        assert_eq!(plane.grid.unwrap().cell_size_m(), [0.08, 0.08]);
        assert!(!plane.occludes);
    }

    #[test]
    fn a_rotated_and_translated_rectangle_lands_where_expected() {
        let text = r#"
            [[surface]]
            name = "panel"
            generator = { kind = "rectangle", width_m = 2, height_m = 1, nx = 2, ny = 1 }
            transform = { scale = 0.5, rotate_deg = [90, 0, 0], translate_m = [1, 2, 3] }
            emit = { exitance_lm_m2 = 100 }
        "#;
        let scene = build(text);
        let mesh = &scene.surfaces[0].mesh;
        // Scaled to 1 m × 0.5 m; turned 90° about x, so +y goes to +z and the +z normal to −y;
        // then moved by (1, 2, 3).
        let bounds = mesh.bounds();
        assert!((bounds.min - DVec3::new(0.5, 2.0, 2.75)).length() < 1e-12, "{:?}", bounds);
        assert!((bounds.max - DVec3::new(1.5, 2.0, 3.25)).length() < 1e-12, "{:?}", bounds);
        assert!((mesh.area() - 0.5).abs() < 1e-12);
        for t in 0..mesh.len() {
            let [a, b, c] = mesh.triangle(t);
            assert!((triangle_cross(a, b, c).normalize() + DVec3::Y).length() < 1e-12);
        }
        // Every triangle of a plain mesh emits.
        assert!(scene.surfaces[0].emitting.iter().all(|&e| e));
        // Rotations compose about x, then y, then z: (90, 0, 90) takes the +z normal to −y and
        // then to +x.
        let text = "[[surface]]\nname = \"p\"\ngenerator = { kind = \"rectangle\", width_m = 1, height_m = 1 }\n\
                    transform = { rotate_deg = [90, 0, 90] }\nemit = { flux_lm = 1 }\n";
        let mesh = &build(text).surfaces[0].mesh;
        let [a, b, c] = mesh.triangle(0);
        assert!((triangle_cross(a, b, c).normalize() - DVec3::X).length() < 1e-12);
    }

    #[test]
    fn a_lamp_emits_from_its_tube_alone_by_default() {
        let text =
            "[[surface]]\nname = \"cfl\"\ngenerator = { kind = \"spiral\", preset = \"15W\", segments_around = 8 }\n\
                    emit = { flux_lm = 900 }\n";
        let scene = build(text);
        let lamp = &scene.surfaces[0];
        let tube = surface::of_object(&lamp.mesh, TUBE_OBJECT);
        assert_eq!(lamp.emitting, tube);
        let emitting = lamp.emitting.iter().filter(|&&e| e).count();
        assert!(emitting > 0 && emitting < lamp.mesh.len(), "the base and tube ends do not emit");
        let area = check::object_area(&lamp.mesh, TUBE_OBJECT).unwrap();
        assert!((lamp.emitting_area_m2() - area).abs() < 1e-15);
        assert!(matches!(lamp.lamp, Some(lampyr::lamp::Lamp::Spiral(_))));
        // A globe emits from its envelope.
        let text =
            "[[surface]]\nname = \"g\"\ngenerator = { kind = \"globe\", diameter_mm = 80, segments_along = 3 }\n\
                    emit = { flux_lm = 900 }\n";
        let globe = &build(text).surfaces[0];
        assert_eq!(globe.emitting, surface::of_object(&globe.mesh, lampyr::lamp::GLOBE_OBJECT));
        assert!(globe.emitting.contains(&false), "its base does not emit");
        // emit_objects chooses other objects.
        let text = "[[surface]]\nname = \"cfl\"\ngenerator = { kind = \"spiral\", segments_around = 8 }\n\
                    emit = { flux_lm = 900 }\nemit_objects = [\"tube\", \"tube-ends\"]\n";
        let lamp = &build(text).surfaces[0];
        let tube = surface::of_object(&lamp.mesh, TUBE_OBJECT);
        let ends = surface::of_object(&lamp.mesh, lampyr::lamp::TUBE_ENDS_OBJECT);
        assert!(ends.contains(&true));
        for t in 0..lamp.mesh.len() {
            assert_eq!(lamp.emitting[t], tube[t] || ends[t]);
        }
    }

    #[test]
    fn parts_override_the_material_of_their_object() {
        let text = "[[surface]]\nname = \"cfl\"\ngenerator = { kind = \"spiral\", segments_around = 8 }\n\
                    reflectance = 0.3\ntransmittance = 0.6\nemit = { flux_lm = 900 }\n\
                    [[surface.part]]\nobject = \"base\"\nreflectance = 0.5\ntransmittance = 0.1\n\
                    [[surface.part]]\nobject = \"tube-ends\"\nreflectance = 0.05\n";
        let lamp = &build(text).surfaces[0];
        let base = surface::of_object(&lamp.mesh, "base");
        let ends = surface::of_object(&lamp.mesh, "tube-ends");
        assert!(base.contains(&true) && ends.contains(&true));
        for t in 0..lamp.mesh.len() {
            let expected = if base[t] {
                (0.5, 0.1)
            } else if ends[t] {
                (0.05, 0.6)
            } else {
                (0.3, 0.6)
            };
            assert_eq!((lamp.reflectance[t], lamp.transmittance[t]), expected, "triangle {t}");
        }
    }

    #[test]
    fn mesh_files_are_found_beside_the_scene_and_scaled_by_their_unit() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir_all(dir.path().join("scenes/meshes")).unwrap();
        let obj = "o plate\nv 0 0 0\nv 100 0 0\nv 100 50 0\nv 0 50 0\nf 1 2 3 4\no leg\nv 0 0 0\nv 0 0 -10\nv 10 0 -10\nf 5 6 7\n";
        std::fs::write(dir.path().join("scenes/meshes/plate.obj"), obj).unwrap();
        let scene = "[[surface]]\nname = \"plate\"\nmesh = \"meshes/plate.obj\"\nunit = \"cm\"\n\
                     transform = { translate_m = [0, 0, 2] }\nemit = { flux_lm = 10 }\nemit_objects = [\"plate\"]\n\
                     [[receiver]]\nname = \"copy\"\nkind = \"mesh\"\nmesh = \"meshes/plate.obj\"\nunit = \"mm\"\n";
        let path = dir.path().join("scenes/scene.toml");
        std::fs::write(&path, scene).unwrap();
        // Read from elsewhere: the mesh is still found beside the scene file.
        let built = SceneFile::read(&path).unwrap().build().unwrap();
        let plate = &built.surfaces[0];
        assert_eq!(plate.mesh.len(), 3);
        assert!((plate.emitting_area_m2() - 0.5).abs() < 1e-12, "1 m × 0.5 m from centimetres");
        assert_eq!(plate.emitting, vec![true, true, false]);
        assert!(plate.mesh.bounds().max.z == 2.0);
        // A mesh receiver: triangle centroids with face normals, in triangle order; it occludes.
        let copy = &built.receivers[0];
        assert_eq!(copy.points.len(), 3);
        assert!((copy.points[0] - DVec3::new(0.2, 0.05, 0.0) / 3.0).length() < 1e-12, "{}", copy.points[0]);
        let mesh = copy.mesh.as_ref().unwrap();
        for t in 0..mesh.len() {
            let [a, b, c] = mesh.triangle(t);
            assert!((copy.points[t] - (a + b + c) / 3.0).length() < 1e-15);
            assert!((copy.normals[t] - triangle_cross(a, b, c).normalize()).length() < 1e-15);
        }
        assert!((copy.area_m2() - mesh.area()).abs() < 1e-18);
        assert!(copy.occludes);
    }

    #[test]
    fn radiometric_scenes_are_marked() {
        let text =
            "[[surface]]\nname = \"a\"\ngenerator = { kind = \"disk\", radius_m = 1 }\nemit = { exitance_w_m2 = 2 }\n";
        let scene = build(text);
        assert!(scene.radiometric);
        assert_eq!(scene.surfaces[0].emission, Some(Emission::Exitance(2.0)));
        assert!(scene.receivers.is_empty());
    }

    #[test]
    fn sphere_receivers_default_to_16_subdivisions() {
        let text = "[[point_source]]\nname = \"p\"\nposition_m = [0, 0, 0]\nintensity_cd = 1\n\
                    [[receiver]]\nname = \"s\"\nkind = \"sphere\"\nradius_m = 2\ncentre_m = [0, 0, 1]\n";
        let scene = build(text);
        let sphere = &scene.receivers[0];
        assert_eq!(sphere.points.len(), 20 * 16 * 16);
        assert!(!sphere.occludes);
        assert!(sphere.points.iter().zip(&sphere.normals).all(|(p, n)| n.dot(DVec3::new(0.0, 0.0, 1.0) - *p) > 0.0));
        let source = &scene.point_sources[0];
        assert!((source.distribution.total_flux() - 4.0 * std::f64::consts::PI).abs() < 1e-9);
        assert_eq!(source.rotation, lampyr::geometry::DMat3::IDENTITY);
    }
}
