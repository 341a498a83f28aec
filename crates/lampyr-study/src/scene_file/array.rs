//! `[[luminaire_array]]`: one luminaire repeated in rows and columns, as rooms are lit. The
//! luminaire is a photometric file (IES, EULUMDAT or TM-25: each copy a point source) or a
//! `[[surface]]` that emits (each copy a lamp mesh with its self-shadowing); every copy takes part
//! in the direct light, the interreflection and the glare like one given by hand.
//!
//! Copy (row r, column c), both counted from 0, stands at
//!
//!   (x₀ + (c − (columns − 1)/2) s_x, y₀ + (r − (rows − 1)/2) s_y, h)
//!
//! with (x₀, y₀) = `centre_m` (the room's centre where there is a room, else the origin),
//! (s_x, s_y) = `spacing_m` and h = `mounting_height_m`: its photometric centre for a file, the
//! centre of its bounding box for a surface, which is first turned by `rotate_deg` about that
//! centre. A surface an array repeats is the array's luminaire and takes no part itself. With a
//! `[room]`, every copy must lie inside it (on the ceiling counts as inside).

use super::locate::Context;
use super::raw::{RawLuminaireArray, RawSurface};
use super::setup::{PointSourceSetup, RoomSetup, SurfaceSetup};
use super::source::read_distribution;
use super::surface::rotation;
use super::validate::MAX_SCENE_CELLS;
use lampyr::geometry::{DMat4, DVec3};
use lampyr::Result;

/// Most luminaires one array may hold.
pub const MAX_ARRAY_LUMINAIRES: usize = 10_000;

impl RawLuminaireArray {
    /// The centre of each copy, row after row, with its row and column.
    fn positions(&self, room: Option<&RoomSetup>) -> Vec<(usize, usize, DVec3)> {
        let centre = match (self.centre_m, room) {
            (Some(c), _) => c,
            (None, Some(r)) => [r.origin.x + 0.5 * r.room.length, r.origin.y + 0.5 * r.room.width],
            (None, None) => [0.0, 0.0],
        };
        let mut out = Vec::with_capacity(self.rows * self.columns);
        for r in 0..self.rows {
            for c in 0..self.columns {
                let x = centre[0] + (c as f64 - 0.5 * (self.columns - 1) as f64) * self.spacing_m[0];
                let y = centre[1] + (r as f64 - 0.5 * (self.rows - 1) as f64) * self.spacing_m[1];
                out.push((r, c, DVec3::new(x, y, self.mounting_height_m)));
            }
        }
        out
    }
}

/// Checks what can be checked without reading files: the keys, counts, spacings and the surface.
pub(crate) fn check_array(a: &RawLuminaireArray, key: &str, surfaces: &[RawSurface], cx: &Context) -> Result<()> {
    let at = |name: &str| format!("{key}.{name}");
    if a.name.trim().is_empty() {
        return Err(cx.error(&at("name"), "must not be empty"));
    }
    match (&a.photometry, &a.surface) {
        (Some(_), Some(_)) | (None, None) => {
            return Err(cx.error(
                key,
                "give photometry (an .ies, .ldt or .TM25RAY file) or surface (a [[surface]] that emits), one of them",
            ))
        }
        (Some(file), None) => {
            if lampyr::photometry::PhotometryFormat::of(std::path::Path::new(file)).is_none() {
                return Err(cx.error(
                    &at("photometry"),
                    format!("expected {}, got {file:?}", lampyr::photometry::file::FORMATS),
                ));
            }
        }
        (None, Some(name)) => {
            let Some(s) = surfaces.iter().find(|s| &s.name == name) else {
                let names: Vec<&str> = surfaces.iter().map(|s| s.name.as_str()).collect();
                return Err(cx.error(
                    &at("surface"),
                    format!("no surface is named {name:?} (the surfaces: {})", names.join(", ")),
                ));
            };
            if s.emit.is_none() {
                return Err(cx.error(
                    &at("surface"),
                    format!("the surface {name:?} does not emit: an array repeats a luminaire"),
                ));
            }
            if a.flux_lm.is_some() {
                return Err(
                    cx.error(&at("flux_lm"), "rescales a photometry file; a surface's flux is its emit table's")
                );
            }
        }
    }
    if let Some(flux) = a.flux_lm {
        if !(flux.is_finite() && flux > 0.0) {
            return Err(cx.error(&at("flux_lm"), format!("must be positive, got {flux}")));
        }
    }
    for (name, n) in [("rows", a.rows), ("columns", a.columns)] {
        if n == 0 {
            return Err(cx.error(&at(name), "must be at least 1"));
        }
    }
    if a.rows.saturating_mul(a.columns) > MAX_ARRAY_LUMINAIRES {
        return Err(cx.error(
            key,
            format!("{} × {} luminaires, more than the {MAX_ARRAY_LUMINAIRES} an array may hold", a.rows, a.columns),
        ));
    }
    for (i, s) in a.spacing_m.iter().enumerate() {
        if !(s.is_finite() && *s > 0.0) {
            return Err(cx.error(&format!("{key}.spacing_m[{i}]"), format!("must be positive, got {s}")));
        }
    }
    let mut numbers: Vec<(String, f64)> = vec![("mounting_height_m".into(), a.mounting_height_m)];
    numbers.extend(a.centre_m.iter().flatten().enumerate().map(|(i, v)| (format!("centre_m[{i}]"), *v)));
    numbers.extend(a.rotate_deg.iter().enumerate().map(|(i, v)| (format!("rotate_deg[{i}]"), *v)));
    if let Some((name, v)) = numbers.iter().find(|(_, v)| !v.is_finite()) {
        return Err(cx.error(&at(name), format!("must be a finite number, got {v}")));
    }
    Ok(())
}

/// Whether `p` lies inside the room or on its surfaces (a luminaire on the ceiling), within 1e-9 m.
fn inside(room: &RoomSetup, p: DVec3) -> bool {
    let size = DVec3::new(room.room.length, room.room.width, room.room.height);
    let (low, high) = (room.origin, room.origin + size);
    (0..3).all(|a| p[a] >= low[a] - 1e-9 && p[a] <= high[a] + 1e-9)
}

/// The copies of the arrays: point sources appended to `point_sources`; surfaces repeated in
/// `surfaces` (the repeated surface removed). Errors name the array, the copy and the room.
pub(crate) fn build_arrays(
    arrays: &[RawLuminaireArray],
    cx: &Context,
    room: Option<&RoomSetup>,
    surfaces: &mut Vec<SurfaceSetup>,
    point_sources: &mut Vec<PointSourceSetup>,
) -> Result<()> {
    let outside = |key: &str, r: usize, c: usize, p: DVec3, room: &RoomSetup, what: &str| {
        let far = room.origin + DVec3::new(room.room.length, room.room.width, room.room.height);
        cx.error(
            key,
            format!(
                "the luminaire of row {r}, column {c} {what} ({:.3}, {:.3}, {:.3}) m, outside the room \
                 ({:.3} to {:.3}, {:.3} to {:.3}, {:.3} to {:.3} m): change centre_m, spacing_m or mounting_height_m",
                p.x, p.y, p.z, room.origin.x, far.x, room.origin.y, far.y, room.origin.z, far.z
            ),
        )
    };
    let mut repeated = Vec::new();
    for (k, a) in arrays.iter().enumerate() {
        let key = format!("luminaire_array[{k}]");
        let turn = rotation(a.rotate_deg);
        if let Some(file) = &a.photometry {
            let (distribution, luminous_area) = read_distribution(file, a.flux_lm, &key, cx)?;
            for (r, c, p) in a.positions(room) {
                if let Some(room) = room.filter(|room| !inside(room, p)) {
                    return Err(outside(&key, r, c, p, room, "stands at"));
                }
                point_sources.push(PointSourceSetup {
                    name: format!("{}[{r},{c}]", a.name),
                    position: p,
                    distribution: distribution.clone(),
                    rotation: turn,
                    luminous_area: luminous_area.clone(),
                });
            }
        } else if let Some(name) = &a.surface {
            let template = surfaces.iter().find(|s| &s.name == name).expect("checked").clone();
            let copies = a.rows * a.columns;
            let triangles = copies.saturating_mul(template.mesh.len());
            if triangles > MAX_SCENE_CELLS {
                return Err(cx.error(
                    &key,
                    format!(
                        "{copies} copies of the surface {name:?} ({} triangles each) make {triangles} triangles, \
                         more than the {MAX_SCENE_CELLS} a scene may have: fewer copies, or a coarser lamp",
                        template.mesh.len()
                    ),
                ));
            }
            repeated.push(name.clone());
            let bounds = template.mesh.bounds();
            let centre = 0.5 * (bounds.min + bounds.max);
            for (r, c, p) in a.positions(room) {
                let mut copy = template.clone();
                copy.name = format!("{}[{r},{c}]", a.name);
                let place = DMat4::from_translation(p) * DMat4::from_mat3(turn) * DMat4::from_translation(-centre);
                copy.mesh.transform(place);
                copy.mesh.name = copy.name.clone();
                if let Some(room) = room {
                    let b = copy.mesh.bounds();
                    for corner in [b.min, b.max] {
                        if !inside(room, corner) {
                            return Err(outside(&key, r, c, corner, room, "reaches"));
                        }
                    }
                }
                surfaces.push(copy);
            }
        }
    }
    surfaces.retain(|s| !repeated.contains(&s.name));
    // Copies are named after their array: no name may be taken twice.
    let surface_names = surfaces.iter().map(|s| s.name.as_str());
    let source_names = point_sources.iter().map(|s| s.name.as_str());
    for names in [surface_names.collect::<Vec<_>>(), source_names.collect()] {
        let mut seen = std::collections::HashSet::new();
        if let Some(n) = names.into_iter().find(|n| !seen.insert(*n)) {
            return Err(cx.error("luminaire_array", format!("the name {n:?} is taken twice: name the array otherwise")));
        }
    }
    Ok(())
}
