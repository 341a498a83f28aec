//! Surfaces: a mesh file or a generator, placed by its transform, with its emitting triangles and
//! per-triangle materials.

use super::generator;
use super::locate::Context;
use super::raw::{RawSurface, RawTransform, Shape};
use super::setup::{Emission, SurfaceSetup};
use lampyr::geometry::{DMat4, DVec3};
use lampyr::io::{load_mesh, LoadOptions};
use lampyr::lamp::Lamp;
use lampyr::{Mesh, Result, Unit};

pub(crate) use lampyr::geometry::rotation_deg as rotation;

/// The placement M = T R S: scale by `scale`, rotate by [`rotation`] of `rotate_deg`, then
/// translate by `translate_m` (m).
pub(crate) fn placement(transform: &RawTransform) -> DMat4 {
    DMat4::from_translation(DVec3::from_array(transform.translate_m))
        * DMat4::from_mat3(rotation(transform.rotate_deg))
        * DMat4::from_scale(DVec3::splat(transform.scale))
}

/// The shape's mesh in metres, placed (unit, then transform, then flip), and the lamp it was
/// generated from. Errors name the key at fault: the mesh file, the preset, the generator.
pub(crate) fn place_shape(shape: Shape<'_>, key: &str, cx: &Context) -> Result<(Mesh, Option<Lamp>)> {
    let (mut mesh, lamp) = match (shape.mesh, shape.generator) {
        (Some(file), None) => {
            let unit = shape.unit.map_or(Unit::Metre, Unit::from);
            let mesh = load_mesh(&cx.resolve(file), LoadOptions { unit })
                .map_err(|e| cx.error(&format!("{key}.mesh"), e.to_string()))?;
            (mesh, None)
        }
        (None, Some(g)) => {
            let at = format!("{key}.generator");
            match generator::lamp(g).map_err(|e| cx.error(&format!("{at}.preset"), e.to_string()))? {
                Some(lamp) => (lamp.mesh().map_err(|e| cx.error(&at, e.to_string()))?, Some(lamp)),
                None => (generator::primitive(g).map_err(|e| cx.error(&at, e.to_string()))?, None),
            }
        }
        _ => return Err(cx.error(key, "give either a mesh file (mesh = \"...\") or a generator")),
    };
    if let Some(transform) = shape.transform {
        mesh.transform(placement(transform));
    }
    if shape.flip {
        mesh.flip();
    }
    Ok((mesh, lamp))
}

/// For each triangle, whether its object is called `name`.
pub(crate) fn of_object(mesh: &Mesh, name: &str) -> Vec<bool> {
    let matches: Vec<bool> = mesh.objects.iter().map(|o| o.name == name).collect();
    mesh.triangle_object.iter().map(|&o| matches.get(o as usize).copied().unwrap_or(false)).collect()
}

/// "no object "x" in the mesh (its objects: a, b)".
fn no_such_object(mesh: &Mesh, name: &str) -> String {
    let mut names: Vec<&str> = mesh.objects.iter().map(|o| o.name.as_str()).collect();
    names.dedup();
    format!("no object {name:?} in the mesh (its objects: {})", names.join(", "))
}

/// Builds a checked surface.
pub(crate) fn build_surface(s: &RawSurface, key: &str, cx: &Context) -> Result<SurfaceSetup> {
    let (mut mesh, lamp) = place_shape(s.shape(), key, cx)?;
    mesh.name = s.name.clone();
    let n = mesh.len();

    // Which triangles emit: the objects named, the lamp's emitter, or the whole mesh.
    let emission = s.emit.as_ref().and_then(|e| e.given().first().map(|&(name, value, _)| (name, value)));
    let mut emitting = vec![false; n];
    if emission.is_some() {
        match (&s.emit_objects, &lamp) {
            (Some(objects), _) => {
                for (j, name) in objects.iter().enumerate() {
                    let selected = of_object(&mesh, name);
                    if !selected.contains(&true) {
                        return Err(cx.error(&format!("{key}.emit_objects[{j}]"), no_such_object(&mesh, name)));
                    }
                    emitting.iter_mut().zip(selected).for_each(|(e, s)| *e |= s);
                }
            }
            (None, Some(lamp)) => emitting = of_object(&mesh, lamp.emitting_object()),
            (None, None) => emitting.fill(true),
        }
        if !emitting.contains(&true) {
            return Err(cx.error(&format!("{key}.emit"), "no triangle of the mesh emits"));
        }
    }
    let emission = emission.map(|(name, value)| match name {
        "flux_lm" | "flux_w" => Emission::Flux(value),
        "exitance_lm_m2" | "exitance_w_m2" => Emission::Exitance(value),
        _ => Emission::Luminance(value),
    });

    // Materials: the surface's, then each part's over its object.
    let mut reflectance = vec![s.reflectance; n];
    let mut transmittance = vec![s.transmittance; n];
    for (j, part) in s.part.iter().enumerate() {
        let selected = of_object(&mesh, &part.object);
        if !selected.contains(&true) {
            return Err(cx.error(&format!("{key}.part[{j}].object"), no_such_object(&mesh, &part.object)));
        }
        for t in (0..n).filter(|&t| selected[t]) {
            reflectance[t] = part.reflectance.unwrap_or(s.reflectance);
            transmittance[t] = part.transmittance.unwrap_or(s.transmittance);
        }
    }
    Ok(SurfaceSetup {
        name: s.name.clone(),
        mesh,
        lamp,
        emission,
        emitting,
        reflectance,
        transmittance,
        patch_size_m: s.patch_size_m,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn rotations_apply_about_x_then_y_then_z() {
        // 90° about x takes +y to +z; then 90° about z leaves +z alone, so +y ends on +z.
        let r = rotation([90.0, 0.0, 90.0]);
        assert!((r * DVec3::Y - DVec3::Z).length() < 1e-12);
        // +x: untouched by x, then taken to +y by z.
        assert!((r * DVec3::X - DVec3::Y).length() < 1e-12);
        let expected =
            lampyr::geometry::DMat3::from_rotation_z(FRAC_PI_2) * lampyr::geometry::DMat3::from_rotation_x(FRAC_PI_2);
        assert!(r.abs_diff_eq(expected, 1e-12));
    }

    #[test]
    fn placement_scales_then_rotates_then_translates() {
        let t = RawTransform { scale: 2.0, rotate_deg: [0.0, 0.0, 90.0], translate_m: [1.0, 2.0, 3.0] };
        let p = placement(&t).transform_point3(DVec3::new(1.0, 0.0, 0.0));
        assert!((p - DVec3::new(1.0, 4.0, 3.0)).length() < 1e-12, "{p}");
    }
}

#[cfg(test)]
mod build_error_tests {
    use crate::scene_file::SceneFile;

    /// The message of the error building `text` (from a scene file in `dir`) gives.
    fn build_error(dir: &std::path::Path, text: &str) -> String {
        let path = dir.join("scene.toml");
        std::fs::write(&path, text).unwrap();
        SceneFile::read(&path).unwrap().build().expect_err("the scene is refused").to_string()
    }

    #[test]
    fn a_missing_or_malformed_mesh_file_names_the_scene_line_and_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let scene = dir.path().join("scene.toml");
        let text = "[[surface]]\nname = \"s\"\nemit = { flux_lm = 1 }\nmesh = \"nothing.obj\"\n";
        let err = build_error(dir.path(), text);
        let prefix = format!("{}:4: surface[0].mesh: {}", scene.display(), dir.path().join("nothing.obj").display());
        assert!(err.starts_with(&prefix), "{err}");
        std::fs::write(dir.path().join("bad.obj"), "v 0 0 0\nv 1 0 0\nf 1 2 9\n").unwrap();
        let text = "[[surface]]\nname = \"s\"\nemit = { flux_lm = 1 }\n\n\nmesh = \"bad.obj\"\nunit = \"mm\"\n";
        let err = build_error(dir.path(), text);
        let prefix = format!("{}:6: surface[0].mesh: {}:3:", scene.display(), dir.path().join("bad.obj").display());
        assert!(err.starts_with(&prefix), "{err}");
    }

    #[test]
    fn objects_named_must_be_in_the_mesh() {
        let dir = tempfile::tempdir().unwrap();
        let lamp = "[[surface]]\nname = \"s\"\ngenerator = { kind = \"spiral\", segments_around = 6 }\nemit = { flux_lm = 1 }\n";
        let err = build_error(dir.path(), &format!("{lamp}emit_objects = [\"tube\", \"glass\"]\n"));
        assert!(
            err.ends_with(
                ":5: surface[0].emit_objects[1]: no object \"glass\" in the mesh (its objects: tube, tube-ends, base)"
            ),
            "{err}"
        );
        let err = build_error(dir.path(), &format!("{lamp}[[surface.part]]\nobject = \"cap\"\nreflectance = 0.1\n"));
        assert!(err.contains(":6: surface[0].part[0].object: no object \"cap\""), "{err}");
        let err = build_error(
            dir.path(),
            "[[surface]]\nname = \"s\"\ngenerator = { kind = \"spiral\", preset = \"99W\" }\nemit = { flux_lm = 1 }\n",
        );
        assert!(err.contains(":3: surface[0].generator.preset: unknown spiral preset \"99W\""), "{err}");
        // The lamp's own checks name the parameter.
        let err = build_error(
            dir.path(),
            "[[surface]]\nname = \"s\"\ngenerator = { kind = \"spiral\", pitch_mm = 1 }\nemit = { flux_lm = 1 }\n",
        );
        assert!(err.contains(":3: surface[0].generator: ") && err.contains("pitch"), "{err}");
    }
}
