//! `[room]`: a box room's surfaces, "ceiling", "walls" and "floor", added to the scene's.

use super::locate::Context;
use super::raw::RawRoom;
use super::setup::{RoomSetup, SurfaceSetup};
use lampyr::geometry::{DMat4, DVec3};
use lampyr::radiosity::room::{Opening, Room, Side};
use lampyr::Result;

/// Builds the room of `raw` and appends its surfaces to `surfaces`. Errors name the key at fault.
pub(crate) fn build_room(raw: &RawRoom, cx: &Context, surfaces: &mut Vec<SurfaceSetup>) -> Result<RoomSetup> {
    let defaults = Room::default();
    let mut openings = Vec::new();
    for (k, o) in raw.opening.iter().enumerate() {
        let side: Side =
            o.side.parse().map_err(|e: lampyr::Error| cx.error(&format!("room.opening[{k}].side"), e.to_string()))?;
        openings.push(Opening { side, u: o.at_m[0], v: o.at_m[1], width: o.size_m[0], height: o.size_m[1] });
    }
    let room = Room {
        length: raw.size_m[0],
        width: raw.size_m[1],
        height: raw.size_m[2],
        ceiling_reflectance: raw.ceiling_reflectance.unwrap_or(defaults.ceiling_reflectance),
        wall_reflectance: raw.wall_reflectance.unwrap_or(defaults.wall_reflectance),
        floor_reflectance: raw.floor_reflectance.unwrap_or(defaults.floor_reflectance),
        patch_size: raw.patch_size_m.unwrap_or(defaults.patch_size),
        openings,
    };
    let origin = DVec3::from_array(raw.origin_m.unwrap_or([0.0; 3]));
    if !origin.is_finite() {
        return Err(cx.error("room.origin_m", format!("must be finite, got {:?}", origin.to_array())));
    }
    let built = room.surfaces().map_err(|e| {
        let message = e.to_string();
        let key = if message.contains("opening") {
            "room.opening"
        } else if message.contains("reflectance") {
            "room"
        } else if message.contains("patch") {
            "room.patch_size_m"
        } else {
            "room.size_m"
        };
        cx.error(key, message.trim_start_matches("room: ").to_string())
    })?;
    for s in built {
        if surfaces.iter().any(|other| other.name == s.name) {
            return Err(cx.error("room", format!("the room's surface {:?} has the name of another surface", s.name)));
        }
        let mut mesh = s.mesh;
        mesh.transform(DMat4::from_translation(origin));
        let n = mesh.len();
        surfaces.push(SurfaceSetup {
            name: s.name,
            mesh,
            lamp: None,
            emission: None,
            emitting: vec![false; n],
            reflectance: vec![s.reflectance; n],
            transmittance: vec![0.0; n],
            patch_size_m: None,
        });
    }
    Ok(RoomSetup { room, origin })
}
