//! `[[observer]]`: an eye whose discomfort glare is rated (UGR, CIE 117) from every luminaire of
//! the scene: point sources and arrays of photometric files (each file must give its luminous
//! area) and lamp meshes. The background luminance is the one the observer states, else the
//! indirect light at the eye from the radiosity solve, else the room's by CIE 190's flux transfer.

use super::locate::Context;
use super::raw::{RawObserver, RawScene};
use super::setup::{ObserverSetup, PointSourceSetup, RoomSetup, SurfaceSetup};
use lampyr::geometry::DVec3;
use lampyr::glare::{ViewFrame, NO_LUMINOUS_AREA};
use lampyr::Result;

/// Checks an observer's keys, and that its background luminance can be had.
pub(crate) fn check_observer(o: &RawObserver, key: &str, scene: &RawScene, cx: &Context) -> Result<()> {
    let at = |name: &str| format!("{key}.{name}");
    if o.name.trim().is_empty() {
        return Err(cx.error(&at("name"), "must not be empty"));
    }
    for (name, v) in [("position_m", o.position_m), ("line_of_sight", o.line_of_sight)] {
        if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(cx.error(&format!("{key}.{name}[{i}]"), format!("must be a finite number, got {x}")));
        }
    }
    if ViewFrame::new(DVec3::from_array(o.line_of_sight)).is_none() {
        return Err(cx.error(
            &at("line_of_sight"),
            format!(
                "{:?} is zero or tilted more than {}° from the horizontal: the position index was drawn for \
                 a line of sight near the horizontal",
                o.line_of_sight,
                lampyr::glare::position::MAX_TILT_DEG
            ),
        ));
    }
    match o.background_luminance_cd_m2 {
        Some(b) if !(b.is_finite() && b > 0.0) => {
            return Err(cx.error(&at("background_luminance_cd_m2"), format!("must be positive, got {b}")));
        }
        Some(_) => {}
        None if scene.radiosity.is_some() => {}
        None if scene.room.is_none() => {
            return Err(cx.error(
                key,
                "has no background luminance: give background_luminance_cd_m2, or add [radiosity] (the \
                 indirect light at the eye) or a [room] (CIE 190's flux transfer)",
            ));
        }
        None => {
            if let Some(i) = scene.surface.iter().position(|s| s.emit.is_some()) {
                return Err(cx.error(
                    key,
                    format!(
                        "has no background luminance: the room's flux transfer counts photometric luminaires, \
                         and surface[{i}] emits; add [radiosity] or give background_luminance_cd_m2"
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// The key a point source was given at: its `[[point_source]]`, or the array it is a copy of.
fn source_key(raw: &RawScene, index: usize, source: &PointSourceSetup) -> String {
    if let Some(p) = raw.point_source.get(index) {
        let what = if p.photometry.is_some() { "photometry" } else { "intensity_cd" };
        return format!("point_source[{index}].{what}");
    }
    let array = raw.luminaire_array.iter().position(|a| source.name.starts_with(&format!("{}[", a.name)));
    array.map_or_else(|| "observer".to_string(), |k| format!("luminaire_array[{k}].photometry"))
}

/// Builds the observers once the luminaires are known: every point source must give a luminous
/// area, and no eye may be inside a luminaire (its luminous shape, or a lamp mesh's bounding
/// box) or outside the room (on its surfaces counts as inside).
pub(crate) fn build_observers(
    raw: &RawScene,
    cx: &Context,
    radiometric: bool,
    room: Option<&RoomSetup>,
    surfaces: &[SurfaceSetup],
    point_sources: &[PointSourceSetup],
) -> Result<Vec<ObserverSetup>> {
    if raw.observer.is_empty() {
        return Ok(Vec::new());
    }
    if radiometric {
        return Err(cx.error("observer", "UGR is photometric, and this scene emits radiant flux (W)"));
    }
    if let Some((k, p, why)) =
        point_sources.iter().enumerate().find_map(|(k, p)| p.luminous_area.as_ref().err().map(|why| (k, p, why)))
    {
        return Err(cx.error(
            &source_key(raw, k, p),
            format!("the point source {:?} cannot be rated for glare: {why}, and {NO_LUMINOUS_AREA}", p.name),
        ));
    }
    let mut out = Vec::with_capacity(raw.observer.len());
    for (i, o) in raw.observer.iter().enumerate() {
        let key = format!("observer[{i}].position_m");
        let eye = DVec3::from_array(o.position_m);
        for p in point_sources {
            let Ok(shape) = &p.luminous_area else { continue };
            if shape.contains(p.rotation.transpose() * (eye - p.position)) {
                return Err(cx.error(&key, format!("the eye is inside the luminaire {:?} (its luminous area)", p.name)));
            }
        }
        for s in surfaces.iter().filter(|s| s.emission.is_some()) {
            let b = s.mesh.bounds();
            if (0..3).all(|a| eye[a] >= b.min[a] && eye[a] <= b.max[a]) {
                return Err(
                    cx.error(&key, format!("the eye is inside the lamp {:?} (within its bounding box)", s.name))
                );
            }
        }
        if let Some(room) = room {
            let high = room.origin + DVec3::new(room.room.length, room.room.width, room.room.height);
            if (0..2).any(|a| eye[a] < room.origin[a] - 1e-9 || eye[a] > high[a] + 1e-9) {
                return Err(cx.error(&key, "the eye is outside the room"));
            }
            if eye.z <= room.origin.z || eye.z >= high.z {
                return Err(cx.error(&key, "the eye must be above the room's floor and below its ceiling"));
            }
            // The room's flux transfer takes the luminaires' plane above the eye's.
            let by_transfer = o.background_luminance_cd_m2.is_none() && raw.radiosity.is_none();
            if let Some(p) = point_sources.iter().find(|p| by_transfer && p.position.z <= eye.z) {
                return Err(cx.error(
                    &key,
                    format!(
                        "the luminaire {:?} is not above the eye, and the room's flux transfer (CIE 190) takes \
                         every luminaire above it: add [radiosity] or give background_luminance_cd_m2",
                        p.name
                    ),
                ));
            }
        }
        out.push(ObserverSetup {
            name: o.name.clone(),
            eye,
            view: ViewFrame::new(DVec3::from_array(o.line_of_sight)).expect("checked"),
            background_luminance: o.background_luminance_cd_m2,
        });
    }
    Ok(out)
}
