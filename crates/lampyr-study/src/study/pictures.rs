//! Pictures of a study: a false-colour map of every grid receiver with iso-lux lines, a colour bar
//! and a scale bar, drawn as a person facing it sees it ([`GridView`]) and saying whether it holds
//! the interreflected light, the luminaires marked on plans; the polar intensity diagram (C0–C180
//! and C90–C270, cd/klm); these as PNG and as SVG. As PNG: a view of the lamp coloured by the
//! self-interception of its emitting triangles (in %, smoothed between triangles, the others grey);
//! with interreflection, a cut-away view of the room coloured by illuminance (smoothed within each
//! surface).

use std::path::Path;

use super::grid_view::GridView;
use super::names::{self, receiver_stem};
use super::report::Units;
use super::Study;
use lampyr::geometry::DVec3;
use lampyr::render::{
    illuminance_map, illuminance_map_svg, line_chart, line_chart_svg, mesh_view, polar_curves_from,
    polar_intensity_plot, polar_intensity_svg, ChartOpts, MapOpts, MeshViewOpts, PolarOpts, Projection, Series,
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
                match setup.quantity {
                    lampyr::lighting::Quantity::Planar => u.illuminance_name().to_string(),
                    q => format!("{} {}", q.name(), u.illuminance_name()),
                },
                r.mean,
                r.uniformity
            ),
            subtitle: view.caption(study.interreflection.is_some()),
            unit: e_unit.to_string(),
            u_label: view.labels[0].clone(),
            v_label: view.labels[1].clone(),
            reversed: view.reversed,
            markers: luminaire_marks(study, g, &view),
            ..Default::default()
        };
        let values = view.reorder(&r.illuminance);
        let stem = receiver_stem(u.illuminance_name(), &r.name);
        illuminance_map(&values, view.nx, view.ny, view.extent_m, &opts)?
            .save_png(folder.join(format!("{stem}.png")))?;
        illuminance_map_svg(&values, view.nx, view.ny, view.extent_m, &opts)?
            .save(folder.join(format!("{stem}.svg")))?;
        files.push(format!("{stem}.png"));
        files.push(format!("{stem}.svg"));
    }

    if let (Some(intensity), Some(lamp)) = (&study.intensity, &study.lamp) {
        let curves = polar_curves_from(&intensity.distribution, lamp.flux)?;
        let opts = PolarOpts {
            title: format!("{}: intensity distribution", lamp.surfaces.join(" + ")),
            unit: i_unit.to_string(),
            ..Default::default()
        };
        polar_intensity_plot(&curves, &opts)?.save_png(folder.join(names::POLAR_PNG))?;
        polar_intensity_svg(&curves, &opts)?.save(folder.join(names::POLAR_SVG))?;
        files.push(names::POLAR_PNG.into());
        files.push(names::POLAR_SVG.into());
    }

    if let Some(distance) = &study.distance {
        // The near field over the far field against distance, one line a lit direction: the law
        // E = I / d² holds where the line has come to 1.
        let series: Vec<Series> = distance
            .curves
            .iter()
            .filter(|c| !c.dark)
            .map(|c| Series {
                label: match c.photometric_distance_m {
                    Some(d) => format!("C {}°, γ {}°: {d:.2} m", c.c_deg, c.gamma_deg),
                    None => format!("C {}°, γ {}°: not reached", c.c_deg, c.gamma_deg),
                },
                points: (c.distance_m.iter().zip(c.near_field_lx.iter().zip(&c.far_field_lx)))
                    .filter(|(_, (_, &far))| far > 0.0)
                    .map(|(&d, (&near, &far))| (d, near / far))
                    .collect(),
            })
            .filter(|s| !s.points.is_empty())
            .collect();
        if !series.is_empty() {
            let opts = ChartOpts {
                title: format!(
                    "Photometric distance: {}",
                    distance.photometric_distance_m.map_or("not reached".into(), |d| format!("{d:.2} m"))
                ),
                x_label: "distance (m)".into(),
                y_label: format!(
                    "near field / far field (E d² / I), within {} %",
                    lampyr::render::ticks::format_tick(100.0 * distance.tolerance, 100.0 * distance.tolerance)
                ),
                ..Default::default()
            };
            line_chart(&series, &opts)?.save_png(folder.join(names::DISTANCE_PNG))?;
            line_chart_svg(&series, &opts)?.save(folder.join(names::DISTANCE_SVG))?;
            files.push(names::DISTANCE_PNG.into());
            files.push(names::DISTANCE_SVG.into());
        }
    }

    if let Some(inter) = &study.interreflection {
        // A cut-away view: the triangles that face the eye (the far walls, the floor, the lamp).
        // Corners are shared within a face of a surface (same surface, same normal to 1e-6), so the
        // view is smoothed across its patches but not across the edge between two faces.
        let system = &inter.system;
        let view = DVec3::new(1.0, -1.3, 0.9);
        let mut mesh = Mesh { name: "room".into(), ..Default::default() };
        let mut values = Vec::new();
        let mut corner_of: std::collections::HashMap<(usize, [i64; 3], [u64; 3]), u32> =
            std::collections::HashMap::new();
        for (k, surface) in system.surfaces().iter().enumerate() {
            for t in surface.triangles.start as usize..surface.triangles.end as usize {
                if system.scene().normals[t].dot(view) <= 0.0 {
                    continue;
                }
                let tri = system.scene().triangles[t];
                let facing = system.scene().normals[t].to_array().map(|c| (c * 1e6).round() as i64);
                let corners = tri.map(|p| {
                    *corner_of.entry((k, facing, p.to_array().map(f64::to_bits))).or_insert_with(|| {
                        mesh.vertices.push(p);
                        (mesh.vertices.len() - 1) as u32
                    })
                });
                mesh.triangles.push(corners);
                mesh.triangle_face.push(mesh.triangle_face.len() as u32);
                mesh.triangle_object.push(0);
                mesh.triangle_material.push(lampyr::mesh::NO_MATERIAL);
                values.push(inter.solution.irradiance[2 * system.triangle_patches()[t] as usize]);
            }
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
                smooth: true,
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
                smooth: true,
                ..Default::default()
            };
            let name = names::lamp_files(&lamp.surfaces).self_interception_png;
            mesh_view(&lamp.mesh, &values, &opts)?.save_png(folder.join(&name))?;
            files.push(name);
        }
    }
    Ok(files)
}

/// Where the luminaires are on a plan (a grid that faces up or down), in its picture's coordinates:
/// the point sources, and the middle of each emitting surface's bounding box; none on walls.
fn luminaire_marks(study: &Study, grid: &crate::scene_file::GridShape, view: &GridView) -> Vec<[f64; 2]> {
    if grid.normal().z.abs() <= std::f64::consts::FRAC_1_SQRT_2 {
        return Vec::new();
    }
    let point_sources = study.setup.point_sources.iter().map(|p| p.position);
    let surfaces = study.setup.surfaces.iter().filter(|s| s.emission.is_some() && !s.mesh.is_empty());
    let surfaces = surfaces.map(|s| s.mesh.bounds().center());
    point_sources.chain(surfaces).map(|p| [p.dot(view.right), p.dot(view.up)]).collect()
}
