//! PNG pictures of a study: a false-colour map of every grid receiver with iso-lux lines and a
//! colour bar, drawn as a person facing it sees it ([`GridView`]) and saying whether it holds the
//! interreflected light; the polar intensity diagram (C0–C180 and C90–C270, cd/klm); a view of the
//! lamp coloured by the self-interception of its emitting triangles (in %, the others grey); with
//! interreflection, a cut-away view of the room coloured by illuminance.

use std::path::Path;

use super::grid_view::GridView;
use super::names::{self, receiver_stem};
use super::report::Units;
use super::Study;
use lampyr::geometry::DVec3;
use lampyr::render::{
    illuminance_map, mesh_view, polar_curves_from, polar_intensity_plot, MapOpts, MeshViewOpts, PolarOpts, Projection,
};
use lampyr::{Mesh, Result};

/// Writes the study's pictures into `folder`; returns their names.
pub fn write_pictures(study: &Study, folder: &Path) -> Result<Vec<String>> {
    let u = Units::of(study.setup.radiometric);
    let (e_unit, i_unit) = if study.setup.radiometric { ("W/m²", "W/sr/kW") } else { ("lx", "cd/klm") };
    let mut files = Vec::new();

    // Every grid receiver as a map, seen from the side it measures, up up, in room coordinates.
    for (r, setup) in study.receivers.iter().zip(&study.setup.receivers) {
        let Some(g) = &setup.grid else { continue };
        let view = GridView::of(g);
        let opts = MapOpts {
            title: format!(
                "{}: {} (mean {:.1} {e_unit}, U0 {:.2})",
                r.name,
                u.illuminance_name(),
                r.mean,
                r.uniformity
            ),
            subtitle: view.caption(study.interreflection.is_some()),
            unit: e_unit.to_string(),
            u_label: view.labels[0].clone(),
            v_label: view.labels[1].clone(),
            reversed: view.reversed,
            ..Default::default()
        };
        let image = illuminance_map(&view.reorder(&r.illuminance), view.nx, view.ny, view.extent_m, &opts)?;
        let name = format!("{}.png", receiver_stem(u.illuminance_name(), &r.name));
        image.save_png(folder.join(&name))?;
        files.push(name);
    }

    if let (Some(intensity), Some(lamp)) = (&study.intensity, &study.lamp) {
        let curves = polar_curves_from(&intensity.distribution, lamp.flux)?;
        let opts = PolarOpts {
            title: format!("{}: intensity distribution", lamp.surfaces.join(" + ")),
            unit: i_unit.to_string(),
            ..Default::default()
        };
        polar_intensity_plot(&curves, &opts)?.save_png(folder.join(names::POLAR_PNG))?;
        files.push(names::POLAR_PNG.into());
    }

    if let Some(inter) = &study.interreflection {
        // A cut-away view: the triangles that face the eye (the far walls, the floor, the lamp).
        let system = &inter.system;
        let view = DVec3::new(1.0, -1.3, 0.9);
        let mut mesh = Mesh { name: "room".into(), ..Default::default() };
        let mut values = Vec::new();
        for (t, tri) in system.scene().triangles.iter().enumerate() {
            if system.scene().normals[t].dot(view) <= 0.0 {
                continue;
            }
            let v0 = mesh.vertices.len() as u32;
            mesh.vertices.extend(tri);
            mesh.triangles.push([v0, v0 + 1, v0 + 2]);
            mesh.triangle_face.push(mesh.triangle_face.len() as u32);
            mesh.triangle_object.push(0);
            mesh.triangle_material.push(lampyr::mesh::NO_MATERIAL);
            values.push(inter.solution.irradiance[2 * system.triangle_patches()[t] as usize]);
        }
        mesh.objects.push(lampyr::mesh::Object { name: "room".into() });
        if !mesh.is_empty() {
            let high = super::interreflection::room_illuminance_max(inter);
            let opts = MeshViewOpts {
                title: format!("{} with interreflection", u.illuminance_name()),
                value_label: e_unit.to_string(),
                range: Some((0.0, high)),
                view_direction: view,
                projection: Projection::Perspective { field_of_view_deg: 50.0 },
                ..Default::default()
            };
            mesh_view(&mesh, &values, &opts)?.save_png(folder.join(names::ROOM_PNG))?;
            files.push(names::ROOM_PNG.into());
        }
    }

    if let Some(lamp) = &study.lamp {
        if let Some(i) = &lamp.interception {
            // In %, on the emitting triangles only: the base does not emit, and is grey.
            let values: Vec<f64> = (i.patch_of_triangle.iter().zip(&lamp.emitting))
                .map(|(&p, &emits)| if emits { 100.0 * i.patch_self_interception[p as usize] } else { f64::NAN })
                .collect();
            let opts = MeshViewOpts {
                title: format!(
                    "{}: self-interception {}",
                    lamp.surfaces.join(" + "),
                    super::report::percent(i.self_interception, 1)
                ),
                value_label: "self-interception (%)".into(),
                range: Some((0.0, values.iter().copied().filter(|v| v.is_finite()).fold(0.0, f64::max).max(1e-10))),
                ..Default::default()
            };
            let name = names::lamp_files(&lamp.surfaces).self_interception_png;
            mesh_view(&lamp.mesh, &values, &opts)?.save_png(folder.join(&name))?;
            files.push(name);
        }
    }
    Ok(files)
}
