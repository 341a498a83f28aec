//! Item-buffer rasterisation of a scene onto the planar faces of a projection solid (the five faces
//! of a hemicube, the three of a cubic tetrahedron), seen from a point.
//!
//! Each face is the plane w = 1 of its own orthonormal frame (u, v, w), reached from the local frame
//! (tangent, bitangent, normal) of the point by a rotation, and carries a grid of square pixels.
//! For every pixel the buffer keeps the nearest triangle along the ray through the pixel's centre and
//! whether that ray meets its front side.
//!
//! Coverage is decided by homogeneous edge functions (Olano & Greer 1997, "Triangle scan conversion
//! using 2D homogeneous coordinates"): the ray d = (s, t, 1) through a pixel centre meets triangle
//! (A, B, C) at a positive distance exactly when d = αA + βB + γC with α, β, γ > 0, that is when
//! sgn(det) (B×C)·d, sgn(det) (C×A)·d and sgn(det) (A×B)·d, det = A·(B×C), are all positive. This
//! needs no clipping for correctness, also for triangles reaching behind the eye; clipping against the
//! face's view frustum (near plane, the four sides, the tangent plane) only bounds the rows scanned
//! and culls. A pixel centre exactly on an edge goes to one side by a top-left rule on the edge
//! function's gradient (a > 0, or a = 0 and b > 0, for E = a s + b t + c), which is antisymmetric
//! between the two triangles of a shared edge because their edge functions are exact negatives
//! (the cross products of the same vertices in opposite order) and are evaluated in the same order
//! (E = a s_i + (b t_j + c), the row term hoisted; an accumulated increment would break this).
//! Depth is the plane's 1/w = ((B−A)×(C−A))·d / det, affine in (s, t); nearer is larger, and of
//! equal depths (coincident surfaces) the lower triangle index wins, so that the buffers do not
//! depend on the order in which triangles are drawn.

use super::point::FactorAccumulator;
use crate::geometry::{orthonormal_basis, Aabb, DVec3};
use crate::Scene;

/// Item-buffer entry of a pixel no triangle covers (zero, so that fresh buffers need not be
/// written: the pages of a new buffer are only touched where drawn).
const EMPTY: u32 = 0;
/// Set in an item-buffer entry when the pixel's ray meets the triangle's front side.
const FRONT: u32 = 1 << 31;
/// Set in an item-buffer entry when the pixel's ray meets the triangle's back side.
const BACK: u32 = 1 << 30;
/// The triangle's index in an item-buffer entry that is not [`EMPTY`].
const ID: u32 = BACK - 1;

/// A planar face of a projection solid: a grid of `columns` × `rows` square pixels of edge `pixel`
/// on the plane w = 1 of the face frame, its lower-left corner at (u_min, v_min).
#[derive(Clone, Debug)]
pub(crate) struct Face {
    /// Rows of the rotation from the local frame (tangent, bitangent, normal) to the face frame:
    /// u = to_face[0]·p, v = to_face[1]·p, w = to_face[2]·p.
    pub to_face: [DVec3; 3],
    pub columns: usize,
    pub rows: usize,
    pub u_min: f64,
    pub v_min: f64,
    /// Pixel edge on the plane w = 1 (the face lies at distance 1 from the point).
    pub pixel: f64,
}

impl Face {
    /// Centre of pixel column `i`, in face units.
    #[inline]
    pub fn u_centre(&self, i: usize) -> f64 {
        self.u_min + (i as f64 + 0.5) * self.pixel
    }
    /// Centre of pixel row `j`, in face units.
    #[inline]
    pub fn v_centre(&self, j: usize) -> f64 {
        self.v_min + (j as f64 + 0.5) * self.pixel
    }
}

/// A face with its place in the shared buffers, its pixel centres and its view frustum.
struct FaceSlot {
    face: Face,
    offset: usize,
    u_centres: Vec<f64>,
    v_centres: Vec<f64>,
    /// Half-spaces L·(u, v, w) ≥ 0 bounding the frustum: four sides, then the tangent plane z ≥ 0.
    /// The near plane w ≥ near comes after them (bit 5), per triangle.
    planes: [DVec3; 5],
    /// The same six planes' normals in the local frame (for outcodes before any transform).
    local_planes: [DVec3; 6],
    /// Lengths of the four side planes' normals of `planes`.
    side_norms: [f64; 4],
    /// 1 / the pixel edge.
    inv_pixel: f64,
}

impl FaceSlot {
    /// The columns whose centres a triangle projecting onto u in [lo, hi] may cover: those the
    /// rasteriser scans, SCAN_MARGIN pixels past the bounds.
    #[inline]
    fn columns_scanned(&self, lo: f64, hi: f64) -> Option<(usize, usize)> {
        self.scanned(lo, hi, self.face.u_min, self.face.columns)
    }

    /// [`FaceSlot::columns_scanned`] for the rows and v in [lo, hi].
    #[inline]
    fn rows_scanned(&self, lo: f64, hi: f64) -> Option<(usize, usize)> {
        self.scanned(lo, hi, self.face.v_min, self.face.rows)
    }

    #[inline]
    fn scanned(&self, lo: f64, hi: f64, start: f64, count: usize) -> Option<(usize, usize)> {
        let inv_pixel = self.inv_pixel;
        integer_range((lo - start) * inv_pixel - 0.5 - SCAN_MARGIN, (hi - start) * inv_pixel - 0.5 + SCAN_MARGIN, count)
    }
}

/// How the faces share the directions above the tangent plane, when the solid is known: lets a
/// triangle whose corners all fall on one face skip the other faces' frustum tests (the frustums are
/// convex and do not overlap).
#[derive(Clone, Copy, Debug)]
pub(crate) enum Partition {
    /// No shortcut: every face's frustum is tested.
    #[cfg(test)]
    Unknown,
    /// The hemicube's faces in the order top, +x, −x, +y, −y, its x and y axes these (local frame,
    /// perpendicular to the normal).
    Hemicube([DVec3; 2]),
    /// The three faces of a cube's corner with these axes (local frame), face k along axis k.
    CubeCorner([DVec3; 3]),
}

impl Partition {
    /// The face whose closed frustum holds local point `l` (at depth ≥ `near`), where known.
    #[inline]
    fn face_of(&self, l: DVec3, near: f64) -> Option<usize> {
        match self {
            #[cfg(test)]
            Partition::Unknown => None,
            Partition::Hemicube(axes) => {
                let (x, y) = (axes[0].dot(l), axes[1].dot(l));
                let (ax, ay) = (x.abs(), y.abs());
                if l.z < 0.0 {
                    None
                } else if ax <= l.z && ay <= l.z {
                    (l.z >= near).then_some(0)
                } else if ax >= ay {
                    (ax >= near).then_some(if x >= 0.0 { 1 } else { 2 })
                } else {
                    (ay >= near).then_some(if y >= 0.0 { 3 } else { 4 })
                }
            }
            Partition::CubeCorner(axes) => {
                let c = [axes[0].dot(l), axes[1].dot(l), axes[2].dot(l)];
                if l.z < 0.0 {
                    return None;
                }
                let k = if c[0] >= c[1] && c[0] >= c[2] {
                    0
                } else if c[1] >= c[2] {
                    1
                } else {
                    2
                };
                (c[k] >= near).then_some(k)
            }
        }
    }
}

/// Least share of a scene's triangles that the hierarchy's culling must remove to be kept on:
/// its tests, traversal and drawing in the hierarchy's order cost a tenth to a fifth of drawing
/// every triangle where nothing is culled (a ceiling grid, a room), and removing 40 % of a
/// sphere's triangles (20,480 of them, N = 256) did not pay (measured).
const CULLING_PAYS: f64 = 0.6;

/// Renders that draw every triangle after one whose culling did not pay.
const UNCULLED_RENDERS: u32 = 31;

/// Fewest triangles of a leaf of the scene's hierarchy whose box is tested before they are drawn.
const TESTED_LEAF: usize = 4;

/// Most pixel centres of one face whose rays a box of the hierarchy is tested against: a box whose
/// projection may hold more is entered untested (its children are tested instead; a box as large
/// as a few pixels mostly holds a centre).
const TESTED_CENTRES: usize = 16;
const _: () = assert!(TESTED_CENTRES <= u32::BITS as usize, "the centres met are kept as bits of a u32");

/// Pixels by which the rows and columns scanned for a triangle reach past the bounds of its
/// projection (the edge tests decide within them).
const SCAN_MARGIN: f64 = 1e-7;

/// Bit of the near plane in an outcode.
const NEAR_BIT: u32 = 1 << 5;

/// An item buffer over a set of faces: per pixel the nearest triangle and its facing, kept between
/// calls (one per thread).
pub(crate) struct ItemBuffer {
    slots: Vec<FaceSlot>,
    partition: Partition,
    /// 1/w of the nearest surface per pixel (0: nothing), face units.
    depth: Vec<f64>,
    /// Nearest triangle per pixel, with [`FRONT`] or [`BACK`] by the side seen, or [`EMPTY`].
    items: Vec<u32>,
    /// The triangles of the scene's hierarchy that may cover a pixel centre (leaf order), kept
    /// between calls.
    seen: Vec<u32>,
    /// Renders left that draw every triangle without culling ([`ItemBuffer::render`]).
    unculled: u32,
    /// Per face, the pixels drawn since the buffers were last cleared (every pixel outside holds
    /// depth 0 and [`EMPTY`]): what the next render clears and what is gathered.
    drawn: Vec<Drawn>,
    /// Per face, the world directions of its axes u, v, w in the render under way: the ray through
    /// pixel centre (u, v) runs along u·axes[0] + v·axes[1] + axes[2].
    world_axes: Vec<[DVec3; 3]>,
    /// The largest pixel edge of the faces (face units).
    largest_pixel: f64,
}

impl ItemBuffer {
    pub fn new(faces: Vec<Face>, partition: Partition) -> ItemBuffer {
        let mut offset = 0;
        let slots: Vec<FaceSlot> = faces
            .into_iter()
            .map(|face| {
                let u_max = face.u_min + face.columns as f64 * face.pixel;
                let v_max = face.v_min + face.rows as f64 * face.pixel;
                // The local z of face point (u, v, w) is the z components of the rows.
                let tangent = DVec3::new(face.to_face[0].z, face.to_face[1].z, face.to_face[2].z);
                let planes = [
                    DVec3::new(1.0, 0.0, -face.u_min),
                    DVec3::new(-1.0, 0.0, u_max),
                    DVec3::new(0.0, 1.0, -face.v_min),
                    DVec3::new(0.0, -1.0, v_max),
                    tangent,
                ];
                let to_local = |l: DVec3| l.x * face.to_face[0] + l.y * face.to_face[1] + l.z * face.to_face[2];
                let local_planes = [
                    to_local(planes[0]),
                    to_local(planes[1]),
                    to_local(planes[2]),
                    to_local(planes[3]),
                    to_local(planes[4]),
                    face.to_face[2],
                ];
                let slot = FaceSlot {
                    local_planes,
                    side_norms: [0, 1, 2, 3].map(|k| planes[k].length()),
                    inv_pixel: 1.0 / face.pixel,
                    u_centres: (0..face.columns).map(|i| face.u_centre(i)).collect(),
                    v_centres: (0..face.rows).map(|j| face.v_centre(j)).collect(),
                    planes,
                    offset,
                    face,
                };
                offset += slot.face.columns * slot.face.rows;
                slot
            })
            .collect();
        let faces = slots.len();
        let largest_pixel = slots.iter().map(|s| s.face.pixel).fold(0.0, f64::max);
        ItemBuffer {
            slots,
            partition,
            depth: vec![0.0; offset],
            items: vec![EMPTY; offset],
            seen: Vec::new(),
            unculled: 0,
            drawn: vec![Drawn::NONE; faces],
            world_axes: Vec::new(),
            largest_pixel,
        }
    }

    /// Number of pixels over all faces.
    pub fn pixel_count(&self) -> usize {
        self.items.len()
    }

    /// Calls `f(face index, pixel index in the shared buffers, u, v)` for every pixel centre.
    pub fn for_each_pixel(&self, mut f: impl FnMut(usize, usize, f64, f64)) {
        for (k, slot) in self.slots.iter().enumerate() {
            for (j, &v) in slot.v_centres.iter().enumerate() {
                for (i, &u) in slot.u_centres.iter().enumerate() {
                    f(k, slot.offset + j * slot.face.columns + i, u, v);
                }
            }
        }
    }

    /// Renders every triangle of `scene` seen from `point`, with the local frame `frame` = (tangent,
    /// bitangent, normal) (world, orthonormal, right-handed).
    ///
    /// The scene's hierarchy culls the boxes that cover no pixel centre (a far or small part of
    /// the scene falls between the centres) or lie below the tangent plane, and the triangles left
    /// are drawn in the hierarchy's order, while that culls enough: where a render culls less than
    /// [`CULLING_PAYS`] of the triangles, the next [`UNCULLED_RENDERS`] draw every triangle in the
    /// scene's order. Either way the buffers come out the same (`culling_by_the_hierarchy_changes_nothing`).
    pub fn render(&mut self, scene: &Scene, point: DVec3, frame: [DVec3; 3]) {
        if self.unculled > 0 {
            self.unculled -= 1;
            self.render_every_triangle(scene, point, frame);
            return;
        }
        let mut seen = std::mem::take(&mut self.seen);
        seen.clear();
        let to_world = |l: DVec3| l.x * frame[0] + l.y * frame[1] + l.z * frame[2];
        self.world_axes.clear();
        self.world_axes.extend(self.slots.iter().map(|slot| slot.face.to_face.map(to_world)));
        // A box inside one whose meeting pixel centres are known is tested against those alone;
        // else a leaf of a few triangles is drawn untested (its test would cost more than their
        // culls), and any other box is tested in full.
        let test = |b: &Aabb, leaf: usize, found: &Option<Centres>| match found {
            Some(centres) => self.centres_meeting(centres, b, point).map(Some),
            None if leaf != 0 && leaf < TESTED_LEAF => Some(None),
            None => self.box_may_cover(b, point, &frame),
        };
        scene.bvh.visit_leaves(None, test, |leaf| seen.extend(leaf.start as u32..leaf.end as u32));
        // In the hierarchy's own copy of the corners, whose leaf order the traversal follows.
        self.draw(scene, seen.iter().map(|&slot| scene.bvh.leaf_triangle(slot as usize)), point, frame);
        if ((scene.len() - seen.len()) as f64) < CULLING_PAYS * scene.len() as f64 {
            self.unculled = UNCULLED_RENDERS;
        }
        self.seen = seen;
    }

    /// [`ItemBuffer::render`] drawing every triangle, in the scene's order.
    pub fn render_every_triangle(&mut self, scene: &Scene, point: DVec3, frame: [DVec3; 3]) {
        self.draw(scene, scene.triangles.iter().enumerate().map(|(id, t)| (id as u32, t)), point, frame);
    }

    /// Clears the buffers and draws `triangles` (each with its index in `scene`).
    fn draw<'a>(
        &mut self,
        scene: &Scene,
        triangles: impl Iterator<Item = (u32, &'a [DVec3; 3])>,
        point: DVec3,
        frame: [DVec3; 3],
    ) {
        for (k, slot) in self.slots.iter().enumerate() {
            for range in std::mem::replace(&mut self.drawn[k], Drawn::NONE).rows(slot) {
                self.depth[range.clone()].fill(0.0);
                self.items[range].fill(EMPTY);
            }
        }
        debug_assert!(scene.len() <= ID as usize + 1, "triangle ids share their top bits with the facing flags");
        let point_scale = point.abs().max_element();
        for (id, tri) in triangles {
            let id = id as usize;
            // To the local frame; cull what lies wholly on or below the tangent plane.
            let to_local = |v: DVec3| {
                let r = v - point;
                DVec3::new(frame[0].dot(r), frame[1].dot(r), frame[2].dot(r))
            };
            let local = [to_local(tri[0]), to_local(tri[1]), to_local(tri[2])];
            let extent =
                local[0].abs().max_element().max(local[1].abs().max_element()).max(local[2].abs().max_element());
            // Coplanar with the point up to rounding of the frame (relative to the triangle's
            // distance) and of the point (a few of its own ulps: 5e-9 m at 5.2e6 m, not the
            // 5 mm that a share of its distance from the origin would be).
            let tolerance = 1e-9 * extent + 1e-15 * point_scale;
            if local.iter().all(|l| l.z <= tolerance) {
                continue;
            }
            let front = scene.normals[id].dot(point - tri[0]) > 0.0;
            let tag = id as u32 | if front { FRONT } else { BACK };
            let near = 1e-9 * extent;
            // The frustums do not overlap: a triangle wholly inside one touches no other.
            let home = self.partition.face_of(local[0], near);
            if home.is_some()
                && home == self.partition.face_of(local[1], near)
                && home == self.partition.face_of(local[2], near)
            {
                self.rasterise(home.unwrap_or_default(), &local, near, tag, true);
                continue;
            }
            for k in 0..self.slots.len() {
                if self.rasterise(k, &local, near, tag, false) {
                    break;
                }
            }
        }
    }

    /// Whether a triangle inside box `b` (world) may cover a pixel centre, seen from `point` with
    /// local frame `frame`: `None` only where no point of the box is above the tangent plane, or
    /// where on every face the ray through no pixel centre meets the box (widened for rounding).
    /// (A triangle covers a pixel when the pixel's ray meets it, at a point inside the box.) The
    /// candidate centres of a face are those within the projection of the box's bounding sphere;
    /// where they are few and on one face, the ones whose rays meet the box come back.
    fn box_may_cover(&self, b: &Aabb, point: DVec3, frame: &[DVec3; 3]) -> Option<Option<Centres>> {
        let half = (b.max - b.min) * 0.5;
        let rel = b.min + half - point;
        let d = DVec3::new(frame[0].dot(rel), frame[1].dot(rel), frame[2].dot(rel));
        // At least the length: the margins below only grow.
        let distance = d.abs().element_sum();
        // The sphere about the box, widened for the rounding of the transform.
        let r = half.length() * (1.0 + 1e-9) + 1e-12 * distance;
        if d.z + r <= 0.0 {
            return None; // on or below the tangent plane: its triangles are culled one by one anyway
        }
        // The box widened by what a drawn triangle's computed coverage may reach beyond it: the
        // rows and columns scanned reach SCAN_MARGIN pixels past the triangle's projection (at
        // most twice that many pixel edges times the depth in the world); the edge tests of a
        // triangle seen under an angle θ err by about ε/θ, at most √ε ≈ 1.5e-8 of the distance
        // (where θ ≈ √ε; a smaller triangle's coverage stays within the scanned rows and
        // columns); and the corners taken to the point and the rays' directions round by a few
        // ulps of the coordinates. Enough for any box inside it too (nearer the point than its
        // distance and radius added up).
        let scale = point.abs().max_element() + b.min.abs().max(b.max.abs()).max_element();
        let pad = 1e-7 * (2.0 * r + distance) + 2.0 * SCAN_MARGIN * self.largest_pixel * (distance + r) + 1e-14 * scale;
        let half = half + DVec3::splat(pad);
        // The face the centre's direction falls on decides alone where the sphere lies wholly
        // inside its frustum (the frustums do not overlap); else every face is asked.
        let home = self.partition.face_of(d, 0.0);
        if let Some(k) = home {
            match self.box_on_face(k, rel, half, pad, d, r) {
                (Meets::Centres(centres), true) => return Some(Some(centres)),
                (Meets::Centres(_) | Meets::Maybe, _) => return Some(None),
                (Meets::No, true) => return None,
                (Meets::No, false) => {}
            }
        }
        let elsewhere = |k: usize| !matches!(self.box_on_face(k, rel, half, pad, d, r).0, Meets::No);
        (0..self.slots.len()).filter(|&k| Some(k) != home).any(elsewhere).then_some(None)
    }

    /// Whether the box of half extents `half` (world, widened by `pad`) about `rel` from the
    /// point, inside the sphere of radius `r` about its local position `d`, may meet the ray
    /// through a pixel centre of face `k`, and whether the sphere lies wholly inside the face's
    /// frustum (by the four sides). Past [`TESTED_CENTRES`] candidate centres, or where the sphere
    /// reaches the face's eye plane, the box may.
    #[inline]
    fn box_on_face(&self, k: usize, rel: DVec3, half: DVec3, pad: f64, d: DVec3, r: f64) -> (Meets, bool) {
        let slot = &self.slots[k];
        let face = &slot.face;
        let m = &face.to_face;
        let f = DVec3::new(m[0].dot(d), m[1].dot(d), m[2].dot(d));
        let mut inside = true;
        for (p, n) in slot.planes[..4].iter().zip(&slot.side_norms) {
            let distance = p.dot(f);
            if distance < -r * n {
                return (Meets::No, false); // wholly outside this face's frustum
            }
            inside &= distance >= r * n;
        }
        let (near, far) = (f.z - r, f.z + r);
        if near <= 0.0 {
            return (Meets::Maybe, inside);
        }
        // The projection of the cube about the sphere: each bound from the nearer or farther
        // depth by the sign of its numerator.
        let (to_near, to_far) = (1.0 / near, 1.0 / far);
        let bounds = |x: f64| {
            let (lo, hi) = (x - r, x + r);
            (lo * if lo < 0.0 { to_near } else { to_far }, hi * if hi > 0.0 { to_near } else { to_far })
        };
        let ((s_lo, s_hi), (t_lo, t_hi)) = (bounds(f.x), bounds(f.y));
        // The rows and columns the rasteriser would scan for a triangle inside.
        let (Some((i_first, i_last)), Some((j_first, j_last))) =
            (slot.columns_scanned(s_lo, s_hi), slot.rows_scanned(t_lo, t_hi))
        else {
            return (Meets::No, inside);
        };
        let columns = i_last - i_first + 1;
        if columns * (j_last - j_first + 1) > TESTED_CENTRES {
            return (Meets::Maybe, inside);
        }
        // The whole box lies beyond the face's eye plane (near > 0), so a line through the eye
        // that meets it meets it ahead.
        let axes = &self.world_axes[k];
        let mut mask = 0;
        for (row, &v) in slot.v_centres[j_first..=j_last].iter().enumerate() {
            let up = v * axes[1] + axes[2];
            for (column, &u) in slot.u_centres[i_first..=i_last].iter().enumerate() {
                if line_meets_box(rel, half, u * axes[0] + up) {
                    mask |= 1 << (row * columns + column);
                }
            }
        }
        if mask == 0 {
            return (Meets::No, inside);
        }
        (Meets::Centres(Centres { face: k, i_first, j_first, columns, mask, pad }), inside)
    }

    /// Of the pixel centres `centres` whose rays meet a box about box `b`, those whose rays meet
    /// `b` (widened by the same margin), from `point`; `None` where none does.
    #[inline]
    fn centres_meeting(&self, centres: &Centres, b: &Aabb, point: DVec3) -> Option<Centres> {
        let half = (b.max - b.min) * 0.5;
        let rel = b.min + half - point;
        let half = half + DVec3::splat(centres.pad);
        let (slot, axes) = (&self.slots[centres.face], &self.world_axes[centres.face]);
        let mut mask = 0;
        let mut bits = centres.mask;
        while bits != 0 {
            let bit = bits.trailing_zeros();
            bits &= bits - 1;
            let (i, j) = (bit as usize % centres.columns, bit as usize / centres.columns);
            let (u, v) = (slot.u_centres[centres.i_first + i], slot.v_centres[centres.j_first + j]);
            let up = v * axes[1] + axes[2];
            if line_meets_box(rel, half, u * axes[0] + up) {
                mask |= 1 << bit;
            }
        }
        (mask != 0).then_some(Centres { mask, ..*centres })
    }

    /// Adds each pixel's weight to the triangle whose front side it sees. `weights` has one entry per
    /// pixel in buffer order; pixels of weight 0 are skipped.
    pub fn gather(&self, weights: &[f64], acc: &mut FactorAccumulator) {
        for range in self.drawn_rows() {
            for (&item, &w) in self.items[range.clone()].iter().zip(&weights[range]) {
                if item & FRONT != 0 && w > 0.0 {
                    acc.add(item & ID, w);
                }
            }
        }
    }

    /// The buffer ranges of the drawn pixels' rows, in buffer order (outside them every pixel is
    /// empty).
    fn drawn_rows(&self) -> impl Iterator<Item = std::ops::Range<usize>> + '_ {
        self.slots.iter().zip(&self.drawn).flat_map(|(slot, drawn)| drawn.rows(slot))
    }

    /// Adds each pixel's weight to the side of the triangle it sees: triangle `id`'s front as `id`,
    /// its back as `id + triangles` (`triangles`: the scene's count). Empty pixels are skipped.
    pub fn gather_sided(&self, weights: &[f64], triangles: usize, acc: &mut FactorAccumulator) {
        let back_offset = triangles as u32;
        for range in self.drawn_rows() {
            for (&item, &w) in self.items[range.clone()].iter().zip(&weights[range]) {
                if item != EMPTY && w > 0.0 {
                    let id = item & ID;
                    acc.add(if item & FRONT != 0 { id } else { id + back_offset }, w);
                }
            }
        }
    }

    /// The item-buffer entry of a pixel: the triangle and whether its front is seen.
    #[cfg(test)]
    pub fn item(&self, pixel: usize) -> Option<(u32, bool)> {
        let item = self.items[pixel];
        (item != EMPTY).then_some((item & ID, item & FRONT != 0))
    }

    /// Scan-converts one triangle (local-frame corners) into face `k`. Returns whether the triangle
    /// lies wholly inside the face's frustum (`known_inside`: the caller knows it does).
    fn rasterise(&mut self, k: usize, local: &[DVec3; 3], near: f64, tag: u32, known_inside: bool) -> bool {
        let slot = &self.slots[k];
        let face = &slot.face;

        // Outcodes against the frustum, in the local frame; trivial reject.
        let outcode = |l: DVec3| {
            let p = &slot.local_planes;
            u32::from(p[0].dot(l) < 0.0)
                | u32::from(p[1].dot(l) < 0.0) << 1
                | u32::from(p[2].dot(l) < 0.0) << 2
                | u32::from(p[3].dot(l) < 0.0) << 3
                | u32::from(p[4].dot(l) < 0.0) << 4
                | u32::from(p[5].dot(l) < near) << 5
        };
        let codes = if known_inside { [0; 3] } else { [outcode(local[0]), outcode(local[1]), outcode(local[2])] };
        if codes[0] & codes[1] & codes[2] != 0 {
            return false;
        }
        let m = &face.to_face;
        let to_face = |l: DVec3| DVec3::new(m[0].dot(l), m[1].dot(l), m[2].dot(l));
        let x = [to_face(local[0]), to_face(local[1]), to_face(local[2])];

        // Bounds of the projection, clipped to the frustum where the triangle crosses it.
        let crossed = codes[0] | codes[1] | codes[2];
        let inside = crossed == 0;
        let (mut s_lo, mut s_hi, mut t_lo, mut t_hi) =
            (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        let mut grow = |p: DVec3| {
            let r = 1.0 / p.z;
            let (s, t) = (p.x * r, p.y * r);
            s_lo = s_lo.min(s);
            s_hi = s_hi.max(s);
            t_lo = t_lo.min(t);
            t_hi = t_hi.max(t);
        };
        if crossed == 0 {
            x.iter().for_each(|&p| grow(p));
        } else {
            let mut poly = Polygon::from_triangle(&x);
            for (bit, plane) in slot.planes.iter().enumerate() {
                if crossed & (1 << bit) != 0 {
                    poly.clip(*plane, 0.0);
                }
            }
            if crossed & NEAR_BIT != 0 {
                poly.clip(DVec3::Z, near);
            }
            if poly.len < 3 {
                return false;
            }
            poly.points[..poly.len].iter().for_each(|&p| grow(p));
        }

        // Rows and columns whose centres may be covered (padded by a hair: the edge tests decide).
        let Some((i_first, i_last)) = slot.columns_scanned(s_lo, s_hi) else { return inside };
        let Some((j_first, j_last)) = slot.rows_scanned(t_lo, t_hi) else { return inside };
        self.drawn[k].include(i_first, i_last, j_first, j_last);

        // Edge functions, oriented positive inside, and the depth plane.
        let det = x[0].dot(x[1].cross(x[2]));
        if det == 0.0 || !det.is_finite() {
            return inside; // the triangle's plane passes through the eye: seen edge-on, it covers nothing
        }
        let sign = det.signum();
        let edges = [x[1].cross(x[2]) * sign, x[2].cross(x[0]) * sign, x[0].cross(x[1]) * sign];
        let is_top_left = |g: DVec3| g.x > 0.0 || (g.x == 0.0 && g.y > 0.0);
        let top_left = [is_top_left(edges[0]), is_top_left(edges[1]), is_top_left(edges[2])];
        let inv_depth = (x[1] - x[0]).cross(x[2] - x[0]) / det;

        // Scan rows: on wide triangles per row the span from the three edges, then the per-pixel tests.
        let spans = i_last - i_first >= 4;
        let neg_inv_gx = [-1.0 / edges[0].x, -1.0 / edges[1].x, -1.0 / edges[2].x];
        let columns = face.columns;
        let offset = slot.offset;
        let (u_centres, v_centres) = (&slot.u_centres, &slot.v_centres);
        let depth = &mut self.depth;
        let items = &mut self.items;
        'rows: for (j, &t) in v_centres.iter().enumerate().take(j_last + 1).skip(j_first) {
            let row = [edges[0].y * t + edges[0].z, edges[1].y * t + edges[1].z, edges[2].y * t + edges[2].z];
            let (mut i_lo, mut i_hi) = (i_first, i_last);
            if spans {
                let (mut lo, mut hi) = (s_lo, s_hi);
                for e in 0..3 {
                    let g = edges[e].x;
                    if g > 0.0 {
                        lo = lo.max(row[e] * neg_inv_gx[e]);
                    } else if g < 0.0 {
                        hi = hi.min(row[e] * neg_inv_gx[e]);
                    } else if row[e] < 0.0 {
                        continue 'rows;
                    }
                }
                // One pixel of slack on each side (the bounds are rounded); the exact tests decide.
                let Some((lo, hi)) = slot.columns_scanned(lo - face.pixel, hi + face.pixel) else {
                    continue;
                };
                (i_lo, i_hi) = (lo.max(i_first), hi.min(i_last));
            }
            // Each edge's test is monotone along the row (the rounded a·s + c is, for any sign
            // of a), so the covered centres of a row run without a gap: found from both ends, the
            // run's inside needs no edge test.
            let covered = |s: f64| {
                let e0 = edges[0].x * s + row[0];
                let e1 = edges[1].x * s + row[1];
                let e2 = edges[2].x * s + row[2];
                (e0 > 0.0 || (e0 == 0.0 && top_left[0]))
                    && (e1 > 0.0 || (e1 == 0.0 && top_left[1]))
                    && (e2 > 0.0 || (e2 == 0.0 && top_left[2]))
            };
            let Some(first) = (i_lo..=i_hi).find(|&i| covered(u_centres[i])) else { continue };
            let last = (first..=i_hi).rev().find(|&i| covered(u_centres[i])).unwrap_or(first);
            let depth_row = inv_depth.y * t + inv_depth.z;
            let base = offset + j * columns;
            for (i, &s) in u_centres.iter().enumerate().take(last + 1).skip(first) {
                let z = inv_depth.x * s + depth_row;
                let p = base + i;
                // Equal depths (coincident surfaces) go to the lower triangle index, whatever
                // the order of drawing.
                if z > depth[p] || (z == depth[p] && z > 0.0 && tag & ID < items[p] & ID) {
                    depth[p] = z;
                    items[p] = tag;
                }
            }
        }
        inside
    }
}

/// What a box of the hierarchy may meet on one face.
enum Meets {
    /// The ray through no pixel centre.
    No,
    /// The rays through these pixel centres, and no other of the face.
    Centres(Centres),
    /// Not known: too many candidate centres, or the box reaches the face's eye plane.
    Maybe,
}

/// Pixel centres of one face whose rays meet a box of the hierarchy, which are all a box inside it
/// can meet there: bit `j · columns + i` of `mask` for the centre of column `i_first + i` and row
/// `j_first + j`. `pad` is the margin by which the boxes are widened for rounding.
#[derive(Clone, Copy, Debug)]
struct Centres {
    face: usize,
    i_first: usize,
    j_first: usize,
    columns: usize,
    mask: u32,
    pad: f64,
}

/// The pixels of a face that may have been drawn: columns `i_first..=i_last` of rows
/// `j_first..=j_last` (none where first > last).
#[derive(Clone, Copy, Debug)]
struct Drawn {
    i_first: usize,
    i_last: usize,
    j_first: usize,
    j_last: usize,
}

impl Drawn {
    const NONE: Drawn = Drawn { i_first: usize::MAX, i_last: 0, j_first: usize::MAX, j_last: 0 };

    /// Widens the rectangle to hold columns `i_first..=i_last` of rows `j_first..=j_last`.
    #[inline]
    fn include(&mut self, i_first: usize, i_last: usize, j_first: usize, j_last: usize) {
        self.i_first = self.i_first.min(i_first);
        self.i_last = self.i_last.max(i_last);
        self.j_first = self.j_first.min(j_first);
        self.j_last = self.j_last.max(j_last);
    }

    /// The buffer ranges of the rectangle's rows on the face of `slot`, in buffer order.
    fn rows(self, slot: &FaceSlot) -> impl Iterator<Item = std::ops::Range<usize>> + '_ {
        let columns = slot.face.columns;
        let rows = if self.i_first <= self.i_last { self.j_first..self.j_last + 1 } else { 0..0 };
        rows.map(move |j| slot.offset + j * columns + self.i_first..slot.offset + j * columns + self.i_last + 1)
    }
}

/// Whether the line through the origin along `dir` meets the box of half extents `half` about
/// `centre` (closed): the separating axes of a line and a box are the line's direction crossed
/// with the box's three axes, and along each the box's centre must lie within its half width.
#[inline]
fn line_meets_box(centre: DVec3, half: DVec3, dir: DVec3) -> bool {
    let m = centre.cross(dir);
    let a = dir.abs();
    m.x.abs() <= half.y * a.z + half.z * a.y
        && m.y.abs() <= half.x * a.z + half.z * a.x
        && m.z.abs() <= half.x * a.y + half.y * a.x
}

/// The indices k in [0, count) with `first` ≤ k ≤ `last` (real bounds, NaN giving none), without
/// a libm call for the rounding.
#[inline]
fn integer_range(first: f64, last: f64, count: usize) -> Option<(usize, usize)> {
    let top = count as f64 - 1.0;
    if last.is_nan() || first.is_nan() || last < 0.0 || first > top {
        return None;
    }
    let (first, last) = (first.max(0.0), last.min(top));
    let ceil = first as usize + usize::from((first as usize as f64) < first);
    let floor = last as usize;
    (ceil <= floor).then_some((ceil, floor))
}

/// Faces with a weight per pixel: a point form factor is the sum of the weights of the pixels that
/// see a triangle's front side.
pub(crate) struct WeightedFaces {
    pub buffer: ItemBuffer,
    /// Weight of each pixel in buffer order (dimensionless).
    pub weights: Vec<f64>,
    accumulator: FactorAccumulator,
}

impl WeightedFaces {
    /// The faces with `weight(face index, u, v)` at each pixel centre.
    pub fn new(
        faces: Vec<Face>,
        partition: Partition,
        mut weight: impl FnMut(usize, f64, f64) -> f64,
    ) -> WeightedFaces {
        let buffer = ItemBuffer::new(faces, partition);
        let mut weights = vec![0.0; buffer.pixel_count()];
        buffer.for_each_pixel(|k, p, u, v| weights[p] = weight(k, u, v));
        WeightedFaces { buffer, weights, accumulator: FactorAccumulator::default() }
    }

    /// Sum of the weights.
    pub fn weight_sum(&self) -> f64 {
        self.weights.iter().sum()
    }

    /// Divides every weight by their sum, so that they add up to 1.
    pub fn normalise(&mut self) {
        let sum = self.weight_sum();
        self.weights.iter_mut().for_each(|w| *w /= sum);
    }

    /// Renders from `point` with the frame derived from `normal` ([`orthonormal_basis`], so the
    /// orientation about the normal is a fixed function of the normal) and reports the summed
    /// weights per front-seen triangle.
    pub fn point_factors(&mut self, scene: &Scene, point: DVec3, normal: DVec3, sink: &mut dyn FnMut(u32, f64)) {
        let normal = normal.normalize_or_zero();
        if normal == DVec3::ZERO || !point.is_finite() {
            return;
        }
        let (tangent, bitangent) = orthonormal_basis(normal);
        self.buffer.render(scene, point, [tangent, bitangent, normal]);
        self.accumulator.prepare(scene.len());
        self.buffer.gather(&self.weights, &mut self.accumulator);
        self.accumulator.drain(sink);
    }

    /// Like [`WeightedFaces::point_factors`], but reports the triangles seen from behind too:
    /// `sink(triangle, front, weight)`.
    pub fn sided_factors(&mut self, scene: &Scene, point: DVec3, normal: DVec3, sink: &mut dyn FnMut(u32, bool, f64)) {
        let normal = normal.normalize_or_zero();
        if normal == DVec3::ZERO || !point.is_finite() {
            return;
        }
        let (tangent, bitangent) = orthonormal_basis(normal);
        self.buffer.render(scene, point, [tangent, bitangent, normal]);
        let n = scene.len();
        self.accumulator.prepare(2 * n);
        self.buffer.gather_sided(&self.weights, n, &mut self.accumulator);
        self.accumulator.drain(&mut |id, w| {
            let front = (id as usize) < n;
            sink(if front { id } else { id - n as u32 }, front, w)
        });
    }
}

/// A convex polygon of at most 3 + 6 corners (a triangle clipped by six planes), face coordinates.
struct Polygon {
    points: [DVec3; 9],
    len: usize,
}

impl Polygon {
    fn from_triangle(t: &[DVec3; 3]) -> Polygon {
        let mut points = [DVec3::ZERO; 9];
        points[..3].copy_from_slice(t);
        Polygon { points, len: 3 }
    }

    /// Keeps the part with plane·p ≥ offset (Sutherland & Hodgman 1974).
    fn clip(&mut self, plane: DVec3, offset: f64) {
        let mut out = [DVec3::ZERO; 9];
        let mut len = 0;
        for i in 0..self.len {
            let (p, q) = (self.points[i], self.points[(i + 1) % self.len]);
            let (dp, dq) = (plane.dot(p) - offset, plane.dot(q) - offset);
            if dp >= 0.0 && len < 9 {
                out[len] = p;
                len += 1;
            }
            if (dp >= 0.0) != (dq >= 0.0) && len < 9 {
                out[len] = p + (q - p) * (dp / (dp - dq));
                len += 1;
            }
        }
        self.points = out;
        self.len = len;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formfactor::test_scenes::*;

    /// A 16 × 16 grid on [−1, 1]² of the plane z = 1 (the hemicube's top face at N = 16).
    fn top_face() -> ItemBuffer {
        ItemBuffer::new(
            vec![Face {
                to_face: [DVec3::X, DVec3::Y, DVec3::Z],
                columns: 16,
                rows: 16,
                u_min: -1.0,
                v_min: -1.0,
                pixel: 0.125,
            }],
            Partition::Unknown,
        )
    }

    fn covered(buffer: &ItemBuffer) -> Vec<Option<(u32, bool)>> {
        (0..buffer.pixel_count()).map(|p| buffer.item(p)).collect()
    }

    fn render(buffer: &mut ItemBuffer, polygons: &[Vec<DVec3>]) -> Vec<Option<(u32, bool)>> {
        let s = scene(&[&mesh_of(polygons)]);
        buffer.render(&s, DVec3::ZERO, [DVec3::X, DVec3::Y, DVec3::Z]);
        covered(buffer)
    }

    #[test]
    fn the_partition_shortcut_changes_nothing() {
        // Random triangles around the point, many crossing faces, the tangent plane and the eye's
        // planes: the item buffers with and without the shortcut agree pixel for pixel.
        let mut rng = crate::rng::Pcg32::from_key(5);
        let mut r = || 4.0 * rng.next_f64() - 2.0;
        let polygons: Vec<Vec<DVec3>> = (0..300)
            .map(|_| {
                let c = DVec3::new(r(), r(), r());
                (0..3).map(|_| c + 0.3 * DVec3::new(r(), r(), r())).collect()
            })
            .collect();
        let s = scene(&[&mesh_of(&polygons)]);
        let frame = [DVec3::X, DVec3::Y, DVec3::Z];
        let solids = [
            (super::super::hemicube::hemicube_faces(32), Partition::Hemicube(super::super::hemicube::hemicube_axes())),
            (
                super::super::tetrahedron::tetrahedron_faces(24),
                Partition::CubeCorner(super::super::tetrahedron::cube_axes()),
            ),
        ];
        for (faces, partition) in solids {
            let mut plain = ItemBuffer::new(faces.clone(), Partition::Unknown);
            let mut quick = ItemBuffer::new(faces, partition);
            plain.render(&s, DVec3::ZERO, frame);
            quick.render(&s, DVec3::ZERO, frame);
            assert_eq!(covered(&plain), covered(&quick));
            assert!(covered(&plain).iter().filter(|i| i.is_some()).count() > 100);
        }
    }

    #[test]
    fn culling_by_the_hierarchy_changes_nothing() {
        // Triangles of every size about the point (some twice), and a small dense sphere far off whose
        // triangles mostly fall between pixel centres: the buffers drawn with and without the
        // hierarchy's culling agree pixel for pixel, for both solids, from points inside the
        // clutter, beside it and far from it.
        let mut rng = crate::rng::Pcg32::from_key(11);
        let mut r = |scale: f64| scale * (2.0 * rng.next_f64() - 1.0);
        let mut polygons: Vec<Vec<DVec3>> = Vec::new();
        for size in [0.02, 0.2, 1.0] {
            for _ in 0..300 {
                let c = DVec3::new(r(3.0), r(3.0), r(3.0));
                polygons.push((0..3).map(|_| c + DVec3::new(r(size), r(size), r(size))).collect());
            }
        }
        // Coincident surfaces: copies of some of them, half turned over, whose equal depths must
        // go to the same triangle whatever the order of drawing.
        let copies: Vec<Vec<DVec3>> = polygons
            .iter()
            .step_by(7)
            .enumerate()
            .map(|(k, p)| if k % 2 == 0 { p.clone() } else { p.iter().rev().copied().collect() })
            .collect();
        polygons.extend(copies);
        let mut sphere = crate::primitives::geodesic_sphere(0.05, 4).unwrap();
        sphere.vertices.iter_mut().for_each(|v| *v += DVec3::new(0.3, -0.2, 1.5));
        let s = scene(&[&mesh_of(&polygons), &sphere]);
        let solids = [
            (super::super::hemicube::hemicube_faces(64), Partition::Hemicube(super::super::hemicube::hemicube_axes())),
            (
                super::super::tetrahedron::tetrahedron_faces(48),
                Partition::CubeCorner(super::super::tetrahedron::cube_axes()),
            ),
        ];
        let mut culled_away = 0;
        for (faces, partition) in solids {
            let mut culled = ItemBuffer::new(faces.clone(), partition);
            let mut every = ItemBuffer::new(faces, partition);
            for (point, normal) in [
                (DVec3::ZERO, DVec3::Z),
                (DVec3::new(0.3, -0.2, 0.0), DVec3::new(0.1, 0.2, 1.0).normalize()),
                (DVec3::new(2.5, 1.0, -0.5), DVec3::new(-1.0, 0.3, 0.2).normalize()),
                (DVec3::new(0.3, -0.2, -6.0), DVec3::Z),
            ] {
                let (t, b) = orthonormal_basis(normal);
                culled.unculled = 0; // culled whether it pays or not
                culled.render(&s, point, [t, b, normal]);
                every.render_every_triangle(&s, point, [t, b, normal]);
                assert_eq!(covered(&culled), covered(&every), "from {point}");
                culled_away += s.len() - culled.seen.len();
            }
        }
        // The culling is real: far from the clutter most of the sphere is skipped.
        assert!(culled_away > s.len(), "{culled_away} triangles culled in all");
    }

    #[test]
    fn culling_by_pixel_centres_changes_nothing_on_a_fine_sphere() {
        // A sphere of 20,480 triangles mostly smaller than a pixel, seen from points all round it
        // (its image on one face, across the edge of two, on a side face), near the origin, a few
        // hundred metres off and in projected coordinates far from it: the culling by the boxes
        // that the pixel centres' rays meet leaves the buffers as drawing every triangle does, and
        // skips most triangles (far off too: the hierarchy's boxes are measured from the scene's
        // centre, so they stay finer than the sphere's triangles).
        let fine = crate::primitives::geodesic_sphere(0.05, 32).unwrap();
        let solids = [
            (super::super::hemicube::hemicube_faces(128), Partition::Hemicube(super::super::hemicube::hemicube_axes())),
            (
                super::super::tetrahedron::tetrahedron_faces(96),
                Partition::CubeCorner(super::super::tetrahedron::cube_axes()),
            ),
        ];
        for origin in [DVec3::ZERO, DVec3::new(350.0, -220.0, 40.0), DVec3::new(4.5e5, 5.2e6, 120.0)] {
            let mut sphere = fine.clone();
            sphere.vertices.iter_mut().for_each(|v| *v += origin);
            let s = scene(&[&sphere]);
            for (faces, partition) in solids.clone() {
                let mut culled = ItemBuffer::new(faces.clone(), partition);
                let mut every = ItemBuffer::new(faces, partition);
                let (mut drawn, mut renders) = (0, 0);
                for radius in [0.0, 0.4, 1.0, 2.5] {
                    for k in 0..6 {
                        let azimuth = k as f64 * std::f64::consts::PI / 3.0 + 0.1;
                        let point = origin + DVec3::new(radius * azimuth.cos(), radius * azimuth.sin(), -1.0);
                        let (t, b) = orthonormal_basis(DVec3::Z);
                        culled.unculled = 0; // culled whether it pays or not
                        culled.render(&s, point, [t, b, DVec3::Z]);
                        every.render_every_triangle(&s, point, [t, b, DVec3::Z]);
                        assert_eq!(covered(&culled), covered(&every), "from {point}");
                        drawn += culled.seen.len();
                        renders += 1;
                    }
                }
                assert!(covered(&every).iter().any(|i| i.is_some()));
                assert!(drawn < renders * s.len() / 20, "from {origin}: {drawn} triangles drawn in {renders} renders");
            }
        }
    }

    #[test]
    fn a_low_wall_near_the_tangent_plane_is_drawn_far_from_the_origin_too() {
        // A square 4 mm high standing 5 cm from the point, within a few millimetres above the
        // tangent plane: drawn from the point near the origin and in projected coordinates alike (a
        // coplanar-cull tolerance of a share of the point's distance from the origin would be
        // 5 mm there and would drop it).
        let wall = |origin: DVec3| {
            let p = |y: f64, z: f64| origin + DVec3::new(0.05, y, z);
            vec![p(-0.02, 0.0005), p(0.02, 0.0005), p(0.02, 0.0045), p(-0.02, 0.0045)]
        };
        let mut seen = Vec::new();
        for origin in [DVec3::ZERO, DVec3::new(4.5e5, 5.2e6, 120.0)] {
            let s = scene(&[&mesh_of(&[wall(origin)])]);
            let mut buffer = ItemBuffer::new(
                super::super::hemicube::hemicube_faces(128),
                Partition::Hemicube(super::super::hemicube::hemicube_axes()),
            );
            let (t, b) = orthonormal_basis(DVec3::Z);
            buffer.render(&s, origin, [t, b, DVec3::Z]);
            seen.push(covered(&buffer));
        }
        assert!(seen[0].iter().filter(|i| i.is_some()).count() > 10);
        assert_eq!(seen[0], seen[1]);
    }

    #[test]
    fn integer_ranges_round_inwards_and_clamp() {
        assert_eq!(integer_range(0.2, 3.7, 10), Some((1, 3)));
        assert_eq!(integer_range(1.0, 3.0, 10), Some((1, 3)));
        assert_eq!(integer_range(-5.0, 0.5, 10), Some((0, 0)));
        assert_eq!(integer_range(8.5, 20.0, 10), Some((9, 9)));
        assert_eq!(integer_range(2.2, 2.8, 10), None);
        assert_eq!(integer_range(-3.0, -0.1, 10), None);
        assert_eq!(integer_range(9.5, 12.0, 10), None);
        assert_eq!(integer_range(f64::NAN, 3.0, 10), None);
        assert_eq!(integer_range(f64::NEG_INFINITY, f64::INFINITY, 10), Some((0, 9)));
    }

    #[test]
    fn shared_edges_through_pixel_centres_go_to_exactly_one_side() {
        // A square split along its diagonal u = v, which passes through the centres of the pixels
        // (i, i); another split along u = −v; and a fan about the centre of pixel (9, 9), whose
        // spokes run through pixel centres. Rendered alone, the parts cover disjoint pixel sets
        // whose union is what the whole covers.
        let z = 1.0;
        let p = |u: f64, v: f64| DVec3::new(u, v, z);
        let centre = p(0.1875, 0.1875);
        let rim = [p(-0.8, -0.8), p(0.9, -0.8), p(0.9, 0.9), p(-0.8, 0.9)];
        let cases: Vec<Vec<Vec<DVec3>>> = vec![
            vec![vec![p(-0.9, -0.9), p(0.9, 0.9), p(-0.9, 0.9)], vec![p(-0.9, -0.9), p(0.9, -0.9), p(0.9, 0.9)]],
            vec![vec![p(0.9, -0.9), p(-0.9, 0.9), p(-0.9, -0.9)], vec![p(0.9, -0.9), p(0.9, 0.9), p(-0.9, 0.9)]],
            (0..4).map(|k| vec![centre, rim[k], rim[(k + 1) % 4]]).collect(),
        ];
        let mut buffer = top_face();
        for parts in cases {
            let mut union = vec![false; buffer.pixel_count()];
            let mut total = 0;
            for part in &parts {
                let alone = render(&mut buffer, std::slice::from_ref(part));
                for (p, item) in alone.iter().enumerate() {
                    if item.is_some() {
                        assert!(!union[p], "pixel {p} covered twice");
                        union[p] = true;
                        total += 1;
                    }
                }
            }
            let whole = render(&mut buffer, &parts);
            let whole_count = whole.iter().filter(|i| i.is_some()).count();
            assert_eq!(whole_count, total);
            assert!(whole.iter().zip(&union).all(|(w, &u)| w.is_some() == u));
        }
    }

    #[test]
    fn the_nearest_surface_wins_and_facing_is_recorded() {
        // Squares spanning u ∈ [u0, u1], v ∈ [−0.5, 0.5] of the face, at heights 2 and 1 facing the
        // point (the nearer listed second), and at 0.5 facing away.
        let square = |z: f64, down: bool, u0: f64, u1: f64| {
            let c = [(u0, -0.5), (u1, -0.5), (u1, 0.5), (u0, 0.5)].map(|(u, v)| DVec3::new(u * z, v * z, z));
            if down {
                vec![c[0], c[3], c[2], c[1]]
            } else {
                c.to_vec()
            }
        };
        let mut buffer = top_face();
        let items = render(
            &mut buffer,
            &[square(2.0, true, -1.0, 0.2), square(1.0, true, -0.5, 0.5), square(0.5, false, 0.25, 1.0)],
        );
        let at = |u: f64, v: f64| items[((v + 1.0) / 0.125) as usize * 16 + ((u + 1.0) / 0.125) as usize];
        assert!(matches!(at(-0.9, 0.1), Some((t, true)) if t < 2), "{:?}", at(-0.9, 0.1)); // the far square only
        assert!(matches!(at(-0.3, 0.1), Some((t, true)) if (2..4).contains(&t))); // the near one before the far
        assert!(matches!(at(0.4, 0.1), Some((t, false)) if t >= 4)); // the nearest, seen from its back
        assert!(matches!(at(0.6, 0.1), Some((t, false)) if t >= 4));
        assert_eq!(at(0.9, 0.9), None);
    }

    #[test]
    fn triangles_through_and_behind_the_eye_cover_exactly_their_forward_part() {
        // A triangle with a corner below the tangent plane, behind and beside the point: the covered
        // pixels are exactly those whose ray meets it at a positive distance (checked ray by ray).
        let tri = vec![DVec3::new(-3.0, -2.0, -1.0), DVec3::new(2.0, -0.5, 1.5), DVec3::new(-0.5, 2.5, 0.8)];
        let mut buffer = top_face();
        let items = render(&mut buffer, std::slice::from_ref(&tri));
        let s = scene(&[&mesh_of(&[tri])]);
        let mut hits = 0;
        for j in 0..16 {
            for i in 0..16 {
                let (u, v) = (-1.0 + (i as f64 + 0.5) * 0.125, -1.0 + (j as f64 + 0.5) * 0.125);
                let ray = crate::bvh::Ray { origin: DVec3::ZERO, dir: DVec3::new(u, v, 1.0) };
                let hit = s.bvh.closest_hit(&ray, f64::INFINITY);
                assert_eq!(hit.is_some(), items[j * 16 + i].is_some(), "pixel ({i}, {j})");
                hits += usize::from(hit.is_some());
            }
        }
        assert!(hits > 20 && hits < 256, "{hits}");
    }
}
