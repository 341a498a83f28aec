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
                "{:?} is zero or vertical: the position index measures a luminaire's place against the \
                 vertical plane through the line of sight",
                o.line_of_sight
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

/// Builds the observers once the luminaires are known: every point source must give a luminous
/// area, and no eye may be inside a luminaire or outside the room.
pub(crate) fn build_observers(
    raw: &[RawObserver],
    cx: &Context,
    radiometric: bool,
    room: Option<&RoomSetup>,
    surfaces: &[SurfaceSetup],
    point_sources: &[PointSourceSetup],
) -> Result<Vec<ObserverSetup>> {
    if raw.is_empty() {
        return Ok(Vec::new());
    }
    if radiometric {
        return Err(cx.error("observer", "UGR is photometric, and this scene emits radiant flux (W)"));
    }
    if let Some(p) = point_sources.iter().find(|p| p.luminous_area.is_none()) {
        return Err(cx.error(
            "observer",
            format!("the point source {:?} {NO_LUMINOUS_AREA}; a uniform intensity_cd has none", p.name),
        ));
    }
    let mut out = Vec::with_capacity(raw.len());
    for (i, o) in raw.iter().enumerate() {
        let key = format!("observer[{i}]");
        let eye = DVec3::from_array(o.position_m);
        for p in point_sources {
            let r = p.luminous_area.map_or(0.0, |s| s.radius());
            if eye.distance(p.position) <= r {
                return Err(cx.error(
                    &format!("{key}.position_m"),
                    format!("the eye is inside the luminaire {:?} (within {r:.3} m of its centre)", p.name),
                ));
            }
        }
        for s in surfaces.iter().filter(|s| s.emission.is_some()) {
            let b = s.mesh.bounds();
            if (0..3).all(|a| eye[a] >= b.min[a] && eye[a] <= b.max[a]) {
                return Err(cx.error(
                    &format!("{key}.position_m"),
                    format!("the eye is inside the lamp {:?} (within its bounding box)", s.name),
                ));
            }
        }
        if let Some(room) = room {
            let high = room.origin + DVec3::new(room.room.length, room.room.width, room.room.height);
            if (0..3).any(|a| eye[a] <= room.origin[a] || eye[a] >= high[a]) {
                return Err(cx.error(&format!("{key}.position_m"), "the eye is outside the room"));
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
