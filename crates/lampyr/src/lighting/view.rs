//! The geometry of a view aimed from a receiving point: its faces (a frame and the pixels on its
//! plane w = 1), camera coordinates and projection, and Lambert's factor above the tangent plane.
//! Shared by the focused view ([`super::focused`]) and the exact visible share
//! ([`super::visible`]).

use super::raster::{Raster, ScreenPoint};
use super::sources::LightScene;
use crate::formfactor::analytic::{clip_polygon, lambert_polygon};
use crate::geometry::DVec3;

/// Depths closer than this share of the distance count as equal.
pub(super) const MARGIN: f64 = 1e-9;

/// One planar face of the view: a frame (u, v, w), its window on the plane w = 1 and its pixels.
pub(super) struct ViewFace {
    pub(super) frame: [DVec3; 3],
    pub(super) raster: Raster,
}

/// Camera coordinates of the corners of scene triangle `id`: a source triangle's from the
/// projected vertices `camera`, a blocker's from the world.
pub(super) fn camera_corners(
    scene: &LightScene,
    camera: &[DVec3],
    frame: &[DVec3; 3],
    x: DVec3,
    id: u32,
) -> [DVec3; 3] {
    let g = &scene.source;
    if (id as usize) < g.triangles.len() {
        g.triangles[id as usize].map(|v| camera[v as usize])
    } else {
        scene.scene.triangles[id as usize].map(|p| to_camera(frame, x, p))
    }
}

/// Camera coordinates of p in frame (u, v, w) from x.
#[inline]
pub(super) fn to_camera(frame: &[DVec3; 3], x: DVec3, p: DVec3) -> DVec3 {
    let r = p - x;
    DVec3::new(frame[0].dot(r), frame[1].dot(r), frame[2].dot(r))
}

#[inline]
pub(super) fn project(q: DVec3) -> ScreenPoint {
    let inv = 1.0 / q.z;
    ScreenPoint { s: q.x * inv, t: q.y * inv, depth: inv }
}

/// Lambert's form factor from (x, n) to the part of `polygon` above the tangent plane.
pub(super) fn lambert_above(x: DVec3, n: DVec3, polygon: &[DVec3], scratch: &mut Vec<DVec3>) -> f64 {
    if polygon.iter().all(|p| n.dot(*p - x) >= 0.0) {
        return lambert_polygon(x, n, polygon).max(0.0);
    }
    clip_polygon(polygon, x, n, scratch);
    if scratch.len() < 3 {
        return 0.0;
    }
    lambert_polygon(x, n, scratch).max(0.0)
}
