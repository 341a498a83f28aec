//! The built-in default scene: a 23 W spiral lamp hung base-up 1 m above a work-plane.

use super::receiver::grid_receiver;
use super::setup::{AnalysisOptions, Emission, GridShape, OutputOptions, SceneSetup, SurfaceSetup};
use super::surface::{of_object, rotation};
use lampyr::geometry::{DMat4, DVec3};
use lampyr::lamp::{Lamp, SpiralCfl, BASE_OBJECT, TUBE_OBJECT};

/// The default scene as a scene file: the same scene as [`SceneSetup::default_scene`]. The lamp is
/// turned 180° about x (base up, tube down) and raised so that the middle of the tube's height lies
/// 1 m above the work-plane.
pub const DEFAULT_SCENE_TOML: &str = r#"# The default scene: a 23 W spiral lamp (1,500 lm) hung base-up, the middle of its tube
# 1 m above a 2 m x 2 m work-plane measured in 0.08 m cells; its intensity in C planes 15 deg apart.

[[surface]]
name = "lamp"
generator = { kind = "spiral", preset = "23W", segments_around = 16 }
# Tube down; 1 m plus half the tube's height of 0.10629815762 m, every digit of it: the lamp's
# patches, and so every result, change with a shift of 1e-12 m.
transform = { rotate_deg = [180, 0, 0], translate_m = [0, 0, 1.053149078810233] }
emit = { flux_lm = 1500 }

[[surface.part]]
object = "base"
reflectance = 0.2

[[receiver]]
name = "work-plane"
kind = "grid"
centre_m = [0, 0, 0]
normal = [0, 0, 1]
size_m = [2, 2]
spacing_m = 0.08

[analysis]
c_step_deg = 15
"#;

/// Height of the work-plane below the middle of the lamp's tube, m.
const MOUNTING_HEIGHT_M: f64 = 1.0;
/// Flux of the default lamp, lm.
const DEFAULT_FLUX_LM: f64 = 1500.0;
/// Quadrilaterals around the default lamp's tube (about 18,000 triangles in all).
const SEGMENTS_AROUND: usize = 16;
/// Reflectance of the lamp's base.
const BASE_REFLECTANCE: f64 = 0.2;

impl SceneSetup {
    /// The built-in default scene ([`DEFAULT_SCENE_TOML`]): the 23 W spiral preset with its base,
    /// emitting 1,500 lm from its tube (reflectance 0; the base 0.2), hung base-up with the middle
    /// of the tube 1 m above a 2 m × 2 m horizontal work-plane centred below it at z = 0, measured
    /// upward in 25 × 25 cells of 0.08 m; the intensity distribution in C planes 15° apart.
    pub fn default_scene() -> SceneSetup {
        let mut spiral = SpiralCfl::preset("23W").expect("the 23W spiral preset exists");
        spiral.resolution.segments_around = SEGMENTS_AROUND;
        let lamp = Lamp::Spiral(spiral);
        let mut mesh = lamp.mesh().expect("the 23W spiral preset meshes");
        mesh.name = "lamp".into();

        // Hang it: turn the tube down, then raise the middle of its height to the mounting height.
        let tube = of_object(&mesh, TUBE_OBJECT);
        let lift = lift_m(&mesh, &tube);
        mesh.transform(
            DMat4::from_translation(DVec3::new(0.0, 0.0, lift)) * DMat4::from_mat3(rotation([180.0, 0.0, 0.0])),
        );

        let base = of_object(&mesh, BASE_OBJECT);
        let reflectance = base.iter().map(|&b| if b { BASE_REFLECTANCE } else { 0.0 }).collect();
        let surface = SurfaceSetup {
            name: "lamp".into(),
            transmittance: vec![0.0; mesh.len()],
            mesh,
            lamp: Some(lamp),
            emission: Some(Emission::Flux(DEFAULT_FLUX_LM)),
            emitting: tube,
            reflectance,
            patch_size_m: None,
        };
        let grid =
            GridShape { nx: 25, ny: 25, centre: DVec3::ZERO, u_axis: DVec3::X, v_axis: DVec3::Y, size_m: [2.0; 2] };
        SceneSetup {
            room: None,
            radiosity: None,
            source: None,
            seed: 0,
            radiometric: false,
            surfaces: vec![surface],
            point_sources: Vec::new(),
            receivers: vec![grid_receiver("work-plane", grid, false)],
            observers: Vec::new(),
            ray_sources: Vec::new(),
            analysis: AnalysisOptions { c_step_deg: 15.0, ..AnalysisOptions::default() },
            output: OutputOptions::default(),
        }
    }
}

/// How far the lamp `mesh` (base down, as made) must rise, once turned tube down about x, for the
/// middle of its `tube` triangles' height to lie at the mounting height, m: turned, z becomes −z,
/// so the middle goes to −(low + high)/2.
fn lift_m(mesh: &lampyr::Mesh, tube: &[bool]) -> f64 {
    let (low, high) = (0..mesh.len())
        .filter(|&t| tube[t])
        .flat_map(|t| mesh.triangle(t))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(low, high), p| (low.min(p.z), high.max(p.z)));
    MOUNTING_HEIGHT_M + 0.5 * (low + high)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_scene_file_holds_the_lamp_s_height_to_the_last_bit() {
        // The tube's height range, as `default_scene` measures it before hanging the lamp.
        let mut spiral = SpiralCfl::preset("23W").unwrap();
        spiral.resolution.segments_around = SEGMENTS_AROUND;
        let mesh = Lamp::Spiral(spiral).mesh().unwrap();
        let lift = lift_m(&mesh, &of_object(&mesh, TUBE_OBJECT));
        // Rust prints the shortest decimal that reads back as the same f64.
        let line = format!("translate_m = [0, 0, {lift}]");
        assert!(DEFAULT_SCENE_TOML.contains(&line), "the default scene file lacks {line}");
    }
}
