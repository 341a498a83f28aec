//! The files of a study, in one folder; each is written to a temporary name and renamed
//! ([`lampyr::io::atomic`]), so an interrupted run leaves no half-written file:
//!
//! - `report.json` ([`super::report`]), written last: a report from an earlier run is removed
//!   before the first file is written, so a folder that holds `report.json` holds the files of a run
//!   that finished writing (those it lists);
//! - `lamp.ies` (LM-63-2019) and `lamp.ldt` (EULUMDAT): the intensity distribution (named after
//!   the emitting surface where one emits: [`names::lamp_files`]);
//! - `illuminance_NAME.csv` for every receiver: its points and their illuminance;
//! - `illuminance_NAME.ply` (per-vertex `illuminance_lx`) and `lamp.ply` (named as `lamp.ies`;
//!   per-vertex `self_interception` and `exitance_lm_m2`) for MeshLab or ParaView;
//! - `lamp.glb` (named as `lamp.ies`): the lamp coloured by self-interception, for the page's 3D
//!   view and for glTF viewers;
//! - PNG and SVG pictures ([`lampyr::render`]);
//! - `report.html` ([`super::html`]), from the report and the folder's files, where `[output]
//!   html` and `report` are on; written just before `report.json`, which lists it.

use std::fmt::Write as _;
use std::path::Path;

use super::names::{self, receiver_stem};
use super::report::{report, Units};
use super::{ReceiverResult, Study};
use crate::scene_file::{GridShape, ReceiverSetup};
use lampyr::geometry::DVec3;
use lampyr::io::atomic::remove_stale_temporaries;
use lampyr::io::{write_atomically, write_ply_with_values};
use lampyr::lighting::Quantity;
use lampyr::photometry::computed::{luminous_size, today, ComputedLamp};
use lampyr::{Error, Mesh, MeshBuilder, Result};

/// Writes every file the study's output options ask for into `folder` (created if missing) and
/// returns their names, `report.json` last.
pub fn write_outputs(study: &Study, folder: &Path) -> Result<Vec<String>> {
    std::fs::create_dir_all(folder).map_err(|e| Error::io(folder, e))?;
    let out = &study.setup.output;
    // Leftovers of a run that was killed while writing here, and the report of an earlier run.
    remove_stale_temporaries(folder)?;
    let old_report = folder.join(names::REPORT);
    if out.report && old_report.is_file() {
        std::fs::remove_file(&old_report).map_err(|e| Error::io(&old_report, e))?;
    }
    let old_page = folder.join(names::REPORT_HTML);
    if out.report && old_page.is_file() {
        std::fs::remove_file(&old_page).map_err(|e| Error::io(&old_page, e))?;
    }
    let u = Units::of(study.setup.radiometric);
    let mut files = Vec::new();

    if let (Some(intensity), Some(lamp)) = (&study.intensity, &study.lamp) {
        let d = &intensity.distribution;
        // The emitting triangles' extent: a lamp's base gives no light.
        let corners = lamp.mesh.triangle_corners();
        let lit = corners.iter().zip(&lamp.emitting).filter(|(_, &e)| e).flat_map(|(c, _)| *c);
        let (size_m, round) = luminous_size(lit);
        let computed = ComputedLamp {
            name: lamp.surfaces.join("+"),
            flux: lamp.flux,
            flux_unit: u.flux.to_string(),
            input_watts: lamp.input_watts,
            size_m,
            round,
            issue_date: today(),
        };
        let names = names::lamp_files(&lamp.surfaces);
        if out.ies {
            computed.ies(d).write(folder.join(&names.ies))?;
            files.push(names.ies);
        }
        if out.ldt {
            computed.ldt(d, &names.ldt)?.write(folder.join(&names.ldt))?;
            files.push(names.ldt);
        }
    }

    for (r, setup) in study.receivers.iter().zip(&study.setup.receivers) {
        let stem = receiver_stem(u.illuminance_name(), &r.name);
        if out.csv {
            let name = format!("{stem}.csv");
            write_atomically(&folder.join(&name), receiver_csv(r, setup, &u).as_bytes())?;
            files.push(name);
        }
        if out.ply {
            if let Some((mesh, values)) = receiver_mesh(r, setup) {
                let name = format!("{stem}.ply");
                let key = format!("{}_{}", u.illuminance_name(), u.illuminance);
                write_ply_with_values(&folder.join(&name), &mesh, &[(&key, &values)])?;
                files.push(name);
            }
        }
    }
    if let (true, Some(lamp)) = (out.ply, &study.lamp) {
        let per_triangle_si: Vec<f64> = match &lamp.interception {
            Some(i) => i.patch_of_triangle.iter().map(|&p| i.patch_self_interception[p as usize]).collect(),
            None => vec![0.0; lamp.mesh.len()],
        };
        let si = vertex_values(&lamp.mesh, &per_triangle_si);
        let exitance = vertex_values(&lamp.mesh, &lamp.exitance);
        let key = format!("exitance_{}", u.exitance);
        let lamp_names = names::lamp_files(&lamp.surfaces);
        let values: [(&str, &[f32]); 2] = [("self_interception", &si), (&key, &exitance)];
        write_ply_with_values(&folder.join(&lamp_names.ply), &lamp.mesh, &values)?;
        files.push(lamp_names.ply);
        if !lamp.mesh.is_empty() {
            // Coloured by self-interception on the pictures' colour map, the base (no light) grey.
            let high = si.iter().copied().fold(0.0f32, f32::max).max(1e-10) as f64;
            let si64: Vec<f64> = si.iter().map(|&v| v as f64).collect();
            let mut colours = lampyr::render::colormap::linear_colours(&si64, 0.0, high);
            let emits = vertex_values(
                &lamp.mesh,
                &lamp.emitting.iter().map(|&e| if e { 1.0 } else { 0.0 }).collect::<Vec<_>>(),
            );
            for (c, e) in colours.iter_mut().zip(&emits) {
                if *e < 0.5 {
                    *c = [0.3; 3];
                }
            }
            lampyr::io::glb::write_glb(&folder.join(&lamp_names.glb), &lamp.mesh, &colours, &values)?;
            files.push(lamp_names.glb);
        }
    }
    if let (true, Some(inter)) = (out.ply, &study.interreflection) {
        let (mesh, luminance, illuminance) = super::interreflection::room_mesh(inter);
        let lum: Vec<f32> = luminance.iter().map(|&v| v as f32).collect();
        let ill: Vec<f32> = illuminance.iter().map(|&v| v as f32).collect();
        let (lkey, ikey) =
            (format!("luminance_{}", u.luminance), format!("{}_{}", u.illuminance_name(), u.illuminance));
        write_ply_with_values(&folder.join(names::ROOM_PLY), &mesh, &[(&lkey, &lum), (&ikey, &ill)])?;
        files.push(names::ROOM_PLY.into());
        let high = super::interreflection::room_illuminance_max(inter);
        let colours = lampyr::render::colormap::linear_colours(&illuminance, 0.0, high);
        lampyr::io::glb::write_glb(&folder.join(names::ROOM_GLB), &mesh, &colours, &[(&lkey, &lum), (&ikey, &ill)])?;
        files.push(names::ROOM_GLB.into());
    }
    if out.png {
        files.extend(super::pictures::write_pictures(study, folder)?);
    }
    if out.report {
        // The page first, from the report as it will be written; report.json last, listing both.
        if out.html {
            files.push(names::REPORT_HTML.into());
        }
        files.push(names::REPORT.into());
        let value = report(study, &files);
        if out.html {
            super::html::write_report_html_from(&value, folder)?;
        }
        let text = serde_json::to_string_pretty(&value).map_err(|e| Error::InvalidParameter(format!("report: {e}")))?;
        write_atomically(&folder.join(names::REPORT), (text + "\n").as_bytes())?;
    }
    Ok(files)
}

/// The receiver's points and values as CSV.
fn receiver_csv(r: &ReceiverResult, setup: &ReceiverSetup, u: &Units) -> String {
    // `illuminance_lx`, or `cylindrical_illuminance_lx` and the like for the other quantities.
    let prefix = match setup.quantity {
        Quantity::Planar => String::new(),
        q => format!("{}_", q.name().replace('-', "_")),
    };
    let quantity = format!("{prefix}{}_{}", u.illuminance_name(), u.illuminance);
    // With interreflection, a last column holds the direct light alone.
    let (direct_header, direct): (String, Vec<String>) = match &r.direct {
        Some(d) => (format!(",direct_{quantity}"), d.illuminance.iter().map(|e| format!(",{e}")).collect()),
        None => (String::new(), vec![String::new(); r.illuminance.len()]),
    };
    let mut s = String::new();
    match &setup.grid {
        Some(g) => {
            let _ = writeln!(s, "i,j,x_m,y_m,z_m,{quantity}{direct_header}");
            for (k, (p, e)) in setup.points.iter().zip(&r.illuminance).enumerate() {
                let _ = writeln!(s, "{},{},{},{},{},{}{}", k % g.nx, k / g.nx, p.x, p.y, p.z, e, direct[k]);
            }
        }
        None => {
            let _ = writeln!(s, "k,x_m,y_m,z_m,nx,ny,nz,{quantity}{direct_header}");
            for (k, ((p, n), e)) in setup.points.iter().zip(&setup.normals).zip(&r.illuminance).enumerate() {
                let _ = writeln!(s, "{k},{},{},{},{},{},{},{e}{}", p.x, p.y, p.z, n.x, n.y, n.z, direct[k]);
            }
        }
    }
    s
}

/// Area-weighted mean of the values of the triangles around each vertex, as f32.
pub fn vertex_values(mesh: &Mesh, triangle_values: &[f64]) -> Vec<f32> {
    mesh.vertex_means(triangle_values).iter().map(|&v| v as f32).collect()
}

/// A mesh of the receiver with per-vertex values: the grid's cells as quadrilaterals (each vertex the
/// mean of the cells around it), or the receiver's own mesh.
fn receiver_mesh(r: &ReceiverResult, setup: &ReceiverSetup) -> Option<(Mesh, Vec<f32>)> {
    if let Some(g) = &setup.grid {
        return Some(grid_mesh(g, &r.illuminance));
    }
    let mesh = setup.mesh.as_ref()?;
    (mesh.len() == r.illuminance.len()).then(|| (mesh.clone(), vertex_values(mesh, &r.illuminance)))
}

fn grid_mesh(g: &GridShape, values: &[f64]) -> (Mesh, Vec<f32>) {
    let (nx, ny) = (g.nx, g.ny);
    let [cu, cv] = g.cell_size_m();
    let origin = g.centre - g.u_axis * (0.5 * g.size_m[0]) - g.v_axis * (0.5 * g.size_m[1]);
    let mut b = MeshBuilder::new("grid");
    b.begin_object("grid");
    let mut vertex_value = Vec::with_capacity((nx + 1) * (ny + 1));
    for j in 0..=ny {
        for i in 0..=nx {
            let p: DVec3 = origin + g.u_axis * (i as f64 * cu) + g.v_axis * (j as f64 * cv);
            b.add_vertex(p);
            let mut sum = 0.0;
            let mut count = 0.0;
            for (ci, cj) in
                [(i.wrapping_sub(1), j.wrapping_sub(1)), (i, j.wrapping_sub(1)), (i.wrapping_sub(1), j), (i, j)]
            {
                if ci < nx && cj < ny {
                    sum += values[ci + nx * cj];
                    count += 1.0;
                }
            }
            vertex_value.push((sum / count) as f32);
        }
    }
    for j in 0..ny {
        for i in 0..nx {
            let v = |i: usize, j: usize| (i + (nx + 1) * j) as u32;
            let _ = b.add_polygon(&[v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)], lampyr::mesh::NO_MATERIAL);
        }
    }
    (b.finish(), vertex_value)
}
