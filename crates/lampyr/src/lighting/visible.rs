//! The exact visible share of an emitting triangle in the focused view: its image minus the images
//! of the nearer triangles drawn over it ([`super::refine`]), taken where an occlusion boundary
//! crosses the triangle; the pixels decide where the clipping cannot (an occluder behind the eye,
//! too many occluders).

use super::positive;
use super::raster::EMPTY;
use super::refine::{Clipper, Piece};
use super::sources::LightScene;
use super::view::{camera_corners, lambert_above, to_camera, ViewFace, MARGIN};
use crate::formfactor::analytic::clip_polygon;
use crate::geometry::DVec3;

/// Most occluders one triangle's exact share is clipped against (beyond, the pixels decide).
const MAX_OCCLUDERS: usize = 512;

/// How far [`Refine::exact_share`] goes.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum Clip {
    /// Clips the triangle, or takes it as hidden where something nearer holds every pixel of its
    /// box.
    Triangle,
    /// Clips the triangle even so: a sliver of it may show between the pixel centres.
    Slivers,
    /// Only tells whether nothing nearer shows in its box (1), else gives up (`None`).
    NothingNearer,
}

/// What the exact share of a triangle in the focused view needs.
pub(super) struct Refine<'a> {
    pub(super) scene: &'a LightScene,
    pub(super) x: DVec3,
    pub(super) face: &'a ViewFace,
    pub(super) camera: &'a [DVec3],
    pub(super) clipper: &'a mut Clipper,
    pub(super) found: &'a mut Vec<u32>,
    pub(super) rejected: &'a mut Vec<u32>,
    /// Per source triangle: screen box and nearest depth [s_lo, s_hi, t_lo, t_hi, z_min].
    pub(super) boxes: &'a [[f64; 5]],
    /// Per scene triangle: the stamp of the last target that looked at it.
    pub(super) stamps: &'a mut Vec<u32>,
    pub(super) stamp: &'a mut u32,
    pub(super) front: &'a mut Vec<DVec3>,
}

impl Refine<'_> {
    /// Whether the image of scene triangle `id` meets the box [s_lo, s_hi, t_lo, t_hi] (true when it
    /// reaches behind the eye).
    fn box_meets(&self, id: u32, b: [f64; 4]) -> bool {
        let q = camera_corners(self.scene, self.camera, &self.face.frame, self.x, id);
        if q.iter().any(|p| !positive(p.z)) {
            return true;
        }
        let s = q.map(|p| p.x / p.z);
        let t = q.map(|p| p.y / p.z);
        s[0].max(s[1]).max(s[2]) >= b[0]
            && s[0].min(s[1]).min(s[2]) <= b[1]
            && t[0].max(t[1]).max(t[2]) >= b[2]
            && t[0].min(t[1]).min(t[2]) <= b[3]
    }

    /// The image-plane triangle of scene triangle `id` (source or blocker), if wholly in front.
    fn image(&self, id: u32) -> Option<Piece> {
        let q = camera_corners(self.scene, self.camera, &self.face.frame, self.x, id);
        if q.iter().any(|p| !positive(p.z)) {
            return None;
        }
        Piece::triangle(q.map(|p| [p.x / p.z, p.y / p.z]))
    }

    /// The visible share of emitting source triangle `t`: 1 when nothing nearer lies within a pixel
    /// of its image, 0 when it covers pixel centres and something nearer holds every pixel there,
    /// else its image minus the images of the parts in front of its plane of every triangle drawn
    /// over its box. `None` when an occluder reaches behind the eye or there are too many (the
    /// pixels decide then); `clip` says how far to go.
    pub(super) fn exact_share(self, t: usize, n: DVec3, covers_pixels: bool, clip: Clip) -> Option<f64> {
        let g = &self.scene.source;
        let raster = &self.face.raster;
        let target = self.image(t as u32)?;
        let tri = g.triangles[t].map(|v| self.camera[v as usize]);
        let (mut s_lo, mut s_hi, mut t_lo, mut t_hi) =
            (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for q in &tri {
            let (s, tt) = (q.x / q.z, q.y / q.z);
            s_lo = s_lo.min(s);
            s_hi = s_hi.max(s);
            t_lo = t_lo.min(tt);
            t_hi = t_hi.max(tt);
        }
        // A triangle that covers pixel centres is judged on its own box; one too small to cover any,
        // on its box and the pixels around.
        let (i0, i1, j0, j1) = raster.pixel_window(s_lo, s_hi, t_lo, t_hi, 1)?;
        // Depth of the target's plane under a pixel: 1/z is affine on the screen.
        let v = tri.map(|q| [q.x / q.z, q.y / q.z, 1.0 / q.z]);
        let area2 = (v[1][0] - v[0][0]) * (v[2][1] - v[0][1]) - (v[2][0] - v[0][0]) * (v[1][1] - v[0][1]);
        if !positive(area2.abs()) {
            return None;
        }
        let (e1, e2) = (
            [v[1][0] - v[0][0], v[1][1] - v[0][1], v[1][2] - v[0][2]],
            [v[2][0] - v[0][0], v[2][1] - v[0][1], v[2][2] - v[0][2]],
        );
        let ds = (e1[2] * e2[1] - e2[2] * e1[1]) / area2;
        let dt = (e2[2] * e1[0] - e1[2] * e2[0]) / area2;
        let d0 = v[0][2] - ds * v[0][0] - dt * v[0][1];
        let centre_z = to_camera(&self.face.frame, self.x, g.centroids[t]).z;
        // The target and the triangles that share a corner with it: its own surface, which cannot
        // hide it.
        let corners = g.triangles[t];
        let source_len = g.triangles.len() as u32;
        let mine = |w: u32| w < source_len && g.triangles[w as usize].iter().any(|v| corners.contains(v));
        // Whether what a pixel shows is in front: nearer than the target's plane beyond rounding.
        // Its own surface a ring away may pass as nearer where it curves (a saddle): clipping
        // against it then removes nothing.
        let decision_margin = MARGIN * centre_z;
        let in_front = |z: f64, s: f64, tt: f64| {
            let plane = ds * s + dt * tt + d0;
            plane > 0.0 && z < 1.0 / plane - decision_margin
        };
        self.found.clear();
        self.rejected.clear();
        let mut all_nearer = true;
        for j in j0..=j1 {
            for i in i0..=i1 {
                let p = j * raster.columns + i;
                let w = raster.items[p];
                if w == EMPTY || mine(w) {
                    all_nearer = false;
                } else if in_front(1.0 / raster.depth[p], raster.s_centre(i), raster.t_centre(j)) {
                    if !self.found.contains(&w) && !self.rejected.contains(&w) {
                        // Only a winner whose image meets the target's box can hide part of it.
                        if self.box_meets(w, [s_lo, s_hi, t_lo, t_hi]) {
                            if clip == Clip::NothingNearer {
                                return None; // something nearer shows in its box
                            }
                            self.found.push(w);
                        } else {
                            self.rejected.push(w);
                        }
                    }
                    all_nearer &= true;
                } else {
                    all_nearer = false;
                }
            }
        }
        if self.found.is_empty() {
            return Some(1.0);
        }
        if clip == Clip::NothingNearer {
            return None;
        }
        if all_nearer && covers_pixels && clip == Clip::Triangle {
            return Some(0.0);
        }
        let plane_normal = (tri[1] - tri[0]).cross(tri[2] - tri[0]).normalize_or_zero();
        // The eye (the camera's origin) is on this side of the target's plane.
        let side = -plane_normal.dot(tri[0]).signum();
        let clearance = 1e-9 * centre_z;
        let target_farthest = tri[0].z.max(tri[1].z).max(tri[2].z);
        let frame = self.face.frame;
        let x = self.x;
        let camera = self.camera;
        let scene = self.scene;
        let front = &mut *self.front;
        // The image of the part of triangle `o` in front of the target's plane, if any; `Err` when
        // it reaches behind the eye.
        let mut front_part = |o: u32| -> Result<Option<Piece>, ()> {
            let q = camera_corners(scene, camera, &frame, x, o);
            if q.iter().all(|p| p.z >= target_farthest) {
                return Ok(None); // wholly beyond the target's farthest corner
            }
            let d: [f64; 3] = q.map(|p| side * plane_normal.dot(p - tri[0]));
            if d.iter().all(|&v| v <= clearance) {
                return Ok(None);
            }
            if q.iter().any(|p| !positive(p.z)) {
                return Err(());
            }
            Ok(if d.iter().all(|&v| v > clearance) {
                Piece::triangle(q.map(|p| [p.x / p.z, p.y / p.z]))
            } else {
                clip_polygon(&q, tri[0] + plane_normal * (side * clearance), plane_normal * side, front);
                let corners: Vec<[f64; 2]> = front.iter().map(|p| [p.x / p.z, p.y / p.z]).collect();
                Piece::polygon(&corners)
            })
        };
        // First what wins the pixels (most of what hides), then every other triangle drawn over
        // what is left (those between, hidden themselves, win no pixel).
        self.clipper.begin(&target);
        for k in 0..self.found.len() {
            if let Some(piece) = front_part(self.found[k]).ok()? {
                if !self.clipper.take_away(&piece) {
                    return Some(0.0);
                }
            }
        }
        let [l0, l1, m0, m1] = self.clipper.left_bounds();
        let (a0, a1, b0, b1) = raster.tile_window(l0, l1, m0, m1)?;
        let direct = self.found.len();
        // A fresh stamp for this target; the winners are marked as done.
        *self.stamp = self.stamp.wrapping_add(1);
        if *self.stamp == 0 {
            self.stamps.fill(0);
            *self.stamp = 1;
        }
        let stamp = *self.stamp;
        for &w in self.found.iter() {
            self.stamps[w as usize] = stamp;
        }
        for j in b0..=b1 {
            for i in a0..=a1 {
                for &o in raster.tile(i, j) {
                    // Each candidate once per target (tiles list a triangle in every tile it meets).
                    let slot = &mut self.stamps[o as usize];
                    if o as usize == t || *slot == stamp {
                        continue;
                    }
                    *slot = stamp;
                    if self.found.len() >= direct + MAX_OCCLUDERS {
                        return None;
                    }
                    self.found.push(o);
                    if let Some(b) = self.boxes.get(o as usize) {
                        // Its screen box and depths (source triangles, found as drawn).
                        if b[0] > l1 || b[1] < l0 || b[2] > m1 || b[3] < m0 || b[4] >= target_farthest {
                            continue;
                        }
                    }
                    if let Some(piece) = front_part(o).ok()? {
                        let p = piece.points();
                        let overlaps = p.iter().any(|c| c[0] >= l0)
                            && p.iter().any(|c| c[0] <= l1)
                            && p.iter().any(|c| c[1] >= m0)
                            && p.iter().any(|c| c[1] <= m1);
                        if overlaps && !self.clipper.take_away(&piece) {
                            return Some(0.0);
                        }
                    }
                }
            }
        }
        // Back onto the target's plane, in world axes about the receiver (world − x): Lambert's
        // formula and the pieces' winding then work on coordinates of the lamp's size, whatever
        // its distance from the origin (in projected coordinates, x + a millimetre piece would
        // keep a few digits of it).
        let to_world = |p: [f64; 2]| {
            let d = DVec3::new(p[0], p[1], 1.0);
            let q = d * (plane_normal.dot(tri[0]) / plane_normal.dot(d));
            frame[0] * q.x + frame[1] * q.y + frame[2] * q.z
        };
        if self.clipper.overflowed() {
            return None;
        }
        let corners = g.triangles[t].map(|v| g.vertices[v as usize] - x);
        let mut scratch = Vec::new();
        let whole = lambert_above(DVec3::ZERO, n, &corners, &mut scratch);
        if !positive(whole) {
            return Some(0.0);
        }
        let mut seen = 0.0;
        let mut world = Vec::with_capacity(8);
        for piece in self.clipper.left() {
            world.clear();
            world.extend(piece.points().iter().map(|&p| to_world(p)));
            // The image may be mirrored: wind each piece as the triangle winds.
            if crate::geometry::newell_normal(&world).dot(g.normals[t]) < 0.0 {
                world.reverse();
            }
            seen += lambert_above(DVec3::ZERO, n, &world, &mut scratch);
        }
        Some((seen / whole).clamp(0.0, 1.0))
    }
}
