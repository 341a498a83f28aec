//! Bounding volume hierarchy over triangles: closest-hit and any-hit ray queries, box queries and
//! the support function of the scene.
//!
//! - [`build`]: binned surface-area-heuristic build (Wald 2007, "On fast construction of SAH-based
//!   bounding volume hierarchies"), parallel over subtrees and, at the top levels, over bins.
//! - [`traverse`]: ordered front-to-back traversal with robust slab tests (Ize 2013, "Robust BVH
//!   ray traversal"), closest hit, any hit, box overlap and support queries.
//! - [`ray_triangle`]: watertight ray/triangle intersection (Woop, Benthin & Wald 2013).
//! - [`validation`]: the hierarchy's invariants.
//!
//! The binary tree is collapsed into a wide one (up to four children a node, 32 bytes per
//! child, boxes in `f32` rounded outward so that each contains the `f64` geometry it bounds,
//! measured from an anchor at the scene's centre where the scene lies far from the origin).
//! Triangles are kept in `f64`, in leaf order, and intersected in `f64`; where every coordinate is
//! exactly an `f32`, an `f32` copy is read instead (the same numbers in half the memory).

mod build;
pub(crate) mod ray_triangle;
mod traverse;
mod validation;

#[cfg(test)]
mod tests;

use crate::geometry::{Aabb, DVec3};
use rayon::prelude::*;

/// A ray `origin + t dir`, t in (0, t_max]. `dir` need not be unit length; `t` is in its units.
#[derive(Clone, Copy, Debug)]
pub struct Ray {
    /// Origin, m.
    pub origin: DVec3,
    /// Direction (any non-zero length; `t` counts in multiples of it).
    pub dir: DVec3,
}

/// The closest intersection of a ray.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Ray parameter of the hit (distance in units of `|dir|`).
    pub t: f64,
    /// Index of the triangle hit, in the order given to [`Bvh::build`].
    pub triangle: u32,
    /// Barycentric coordinates of the hit (weights of corners 1 and 2); the hit point is
    /// `(1 − u − v) p0 + u p1 + v p2`.
    pub u: f64,
    pub v: f64,
    /// Whether the ray met the triangle's front (counter-clockwise) side: dir · normal < 0.
    pub front: bool,
}

/// How a [`Bvh`] is built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BuildOptions {
    /// Build subtrees (and, near the root, bins) on the rayon thread pool.
    pub parallel: bool,
    /// Most triangles a leaf may hold (1 to [`MAX_LEAF_SIZE`]; others are brought into that
    /// range). The SAH makes smaller leaves where they pay.
    pub max_leaf_size: usize,
    /// When every corner coordinate is exactly an `f32` (meshes read in metres from
    /// single-precision files), also keep the corners as `f32` and intersect from that copy: the
    /// same geometry and the same answers in half the memory traffic.
    pub compact_when_lossless: bool,
}

impl Default for BuildOptions {
    fn default() -> Self {
        BuildOptions { parallel: true, max_leaf_size: 4, compact_when_lossless: true }
    }
}

/// Child slots of a node.
pub(crate) const WIDTH: usize = 4;

/// A node of the flattened hierarchy: [`WIDTH`] child slots, 28 bytes per child (a node takes
/// two 64-byte cache lines, the second partly padding).
///
/// Child boxes are stored axis by axis across the slots (`bounds[0..3]`: minima along x, y,
/// z; `bounds[3..6]`: maxima), in `f32` rounded outward from the `f64` bounds of the geometry
/// below, so that one ray is tested against several boxes at once (SIMD lanes). `child[i]` says
/// what slot `i` holds (see [`Slot`]): a node's index, a leaf (tagged with [`LEAF_TAG`], its
/// first triangle and its size packed below), or [`EMPTY_SLOT`]. An unused slot's box is
/// +∞ on every plane, so that no ray meets it whatever its direction.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(64))]
pub(crate) struct Node {
    pub(crate) bounds: [[f32; WIDTH]; 6],
    pub(crate) child: [u32; WIDTH],
}

/// Marks an unused child slot.
pub(crate) const EMPTY_SLOT: u32 = u32::MAX;
/// Marks a slot (and a pending traversal entry) that holds a leaf rather than a node.
pub(crate) const LEAF_TAG: u32 = 1 << 31;
/// Bits below a leaf's first triangle that hold its size less one.
const LEAF_SIZE_BITS: u32 = 3;
/// Most triangles a leaf may hold.
pub const MAX_LEAF_SIZE: usize = 1 << LEAF_SIZE_BITS;
/// Most triangles a hierarchy may hold: a leaf's first triangle has 28 bits.
pub const MAX_TRIANGLES: usize = 1 << (31 - LEAF_SIZE_BITS);

/// What a child slot holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Slot {
    Empty,
    /// The node of this index.
    Node(usize),
    /// Triangles `first .. first + count` of the leaf order.
    Leaf {
        first: usize,
        count: usize,
    },
}

/// The `child` entry of a leaf of `count` (1 ..= [`MAX_LEAF_SIZE`]) triangles from `first`
/// (below [`MAX_TRIANGLES`]).
pub(crate) fn leaf_ref(first: usize, count: usize) -> u32 {
    debug_assert!((1..=MAX_LEAF_SIZE).contains(&count) && first + count <= MAX_TRIANGLES);
    LEAF_TAG | ((first as u32) << LEAF_SIZE_BITS) | (count as u32 - 1)
}

/// The slot a `child` entry (or the low half of a pending traversal entry) names.
#[inline(always)]
pub(crate) fn decode_ref(r: u32) -> Slot {
    if r == EMPTY_SLOT {
        Slot::Empty
    } else if r & LEAF_TAG == 0 {
        Slot::Node(r as usize)
    } else {
        Slot::Leaf {
            first: ((r & !LEAF_TAG) >> LEAF_SIZE_BITS) as usize,
            count: (r & (MAX_LEAF_SIZE as u32 - 1)) as usize + 1,
        }
    }
}

impl Node {
    /// A node with every slot unused.
    pub(crate) const EMPTY: Node = Node { bounds: [[f32::INFINITY; WIDTH]; 6], child: [EMPTY_SLOT; WIDTH] };
    /// Whether slot `i` is used.
    #[inline]
    pub(crate) fn is_used(&self, i: usize) -> bool {
        self.child[i] != EMPTY_SLOT
    }
    /// What slot `i` holds.
    #[inline]
    pub(crate) fn slot(&self, i: usize) -> Slot {
        decode_ref(self.child[i])
    }
    /// The box of slot `i` in absolute coordinates, m, for boxes measured from `anchor` (the
    /// hierarchy's [`Bvh::anchor`]; callers outside this module go through [`Bvh::slot_aabb`]):
    /// the stored box exactly where the anchor is zero, else a box around it (each bound plus
    /// the anchor, rounded, then one `f64` step outward).
    #[inline]
    fn slot_aabb(&self, i: usize, anchor: DVec3) -> Aabb {
        let b = &self.bounds;
        let a = anchor.to_array();
        let axis = |k: usize| build::absolute_bounds(b[k][i], b[k + 3][i], a[k]);
        let (x, y, z) = (axis(0), axis(1), axis(2));
        Aabb { min: DVec3::new(x.0, y.0, z.0), max: DVec3::new(x.1, y.1, z.1) }
    }
    /// The union of the used slots' boxes, m, for boxes measured from `anchor`.
    fn aabb(&self, anchor: DVec3) -> Aabb {
        (0..WIDTH).filter(|&i| self.is_used(i)).fold(Aabb::EMPTY, |b, i| b.union(self.slot_aabb(i, anchor)))
    }
}

/// Deepest a hierarchy may be (root at depth 0); the builder splits by count past
/// [`build::MEDIAN_SPLIT_DEPTH`] so that no input reaches it.
pub(crate) const MAX_DEPTH: usize = 96;

/// Bounding volume hierarchy over a triangle list.
#[derive(Clone, Debug)]
pub struct Bvh {
    /// Flattened wide nodes; the root is node 0 (none when there are no triangles).
    nodes: Vec<Node>,
    /// Triangle corners in leaf order, m.
    pub(crate) triangles: Vec<[DVec3; 3]>,
    /// For each triangle in leaf order, its index in the input.
    indices: Vec<u32>,
    /// The corners of `triangles` as `f32` (x, y, z of each corner in turn) where that is exact,
    /// else empty.
    pub(crate) compact: Vec<[f32; 9]>,
    /// Entries the traversal stack needs (from the depth of the wide tree).
    stack_size: usize,
    /// The point the node boxes are measured from, m (see [`Bvh::anchor`]).
    anchor: DVec3,
}

impl Bvh {
    /// Builds the hierarchy over `triangles` (corner positions, m; finite), in parallel.
    pub fn build(triangles: &[[DVec3; 3]]) -> Bvh {
        Bvh::build_with(triangles, BuildOptions::default())
    }

    /// Builds the hierarchy over `triangles` (corner positions, m; finite) with `options`.
    /// Serial and parallel builds give the same hierarchy.
    ///
    /// # Panics
    /// With more than [`MAX_TRIANGLES`] (2²⁸, about 268 million) triangles, whose corners alone
    /// would take 18 GiB.
    pub fn build_with(triangles: &[[DVec3; 3]], options: BuildOptions) -> Bvh {
        let (nodes, indices, anchor) = build::build(triangles, options);
        let ordered: Vec<[DVec3; 3]> = indices.iter().map(|&i| triangles[i as usize]).collect();
        let stack_size = traverse::stack_size(node_depth(&nodes));
        let exact = |x: f64| x as f32 as f64 == x;
        let compact =
            if options.compact_when_lossless && ordered.iter().flatten().all(|p| p.to_array().into_iter().all(exact)) {
                ordered.iter().map(|t| std::array::from_fn(|k| t[k / 3][k % 3] as f32)).collect()
            } else {
                Vec::new()
            };
        Bvh { nodes, triangles: ordered, indices, compact, stack_size, anchor }
    }

    /// Number of triangles.
    pub fn len(&self) -> usize {
        self.triangles.len()
    }
    pub fn is_empty(&self) -> bool {
        self.triangles.is_empty()
    }
    /// Whether the corners are also kept, exactly, in single precision (see
    /// [`BuildOptions::compact_when_lossless`]).
    pub fn is_compact(&self) -> bool {
        !self.compact.is_empty()
    }
    /// Corners of the triangle at `slot` of the leaf order, m.
    #[inline(always)]
    pub(crate) fn corners(&self, slot: usize) -> [DVec3; 3] {
        match self.compact.get(slot) {
            Some(c) => [0, 3, 6].map(|k| DVec3::new(c[k] as f64, c[k + 1] as f64, c[k + 2] as f64)),
            None => self.triangles[slot],
        }
    }
    /// Number of (wide) nodes of the flattened hierarchy.
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }
    /// Bounds of all triangles, m (the root box: rounded outward to `f32` from the
    /// [`Bvh::anchor`], so it may exceed the corners by one `f32` step of a coordinate measured
    /// from there, and, where the anchor is not zero, by two `f64` steps more); [`Aabb::EMPTY`]
    /// when there are none.
    pub fn bounds(&self) -> Aabb {
        self.nodes.first().map_or(Aabb::EMPTY, |root| root.aabb(self.anchor))
    }
    /// The point the node boxes are measured from, m: along each axis the centre of the scene
    /// where the scene lies far from the origin compared with its size (projected coordinates),
    /// else 0. The boxes are kept in `f32` relative to it, so that they stay tight wherever the
    /// scene lies; triangles and hits stay in absolute `f64` coordinates.
    pub fn anchor(&self) -> DVec3 {
        self.anchor
    }
    /// The box of slot `i` of `node`, m.
    #[inline]
    pub(crate) fn slot_aabb(&self, node: &Node, i: usize) -> Aabb {
        node.slot_aabb(i, self.anchor)
    }
    /// The closest hit with t in (0, t_max]; `None` when nothing is hit. Rays that meet a shared
    /// edge or vertex of a closed mesh hit exactly one of its triangles there.
    pub fn closest_hit(&self, ray: &Ray, t_max: f64) -> Option<Hit> {
        traverse::closest_hit(self, ray, t_max)
    }

    /// Whether any triangle is hit with t in (0, t_max). Stops at the first hit found.
    pub fn any_hit(&self, ray: &Ray, t_max: f64) -> bool {
        traverse::any_hit(self, ray, t_max)
    }

    /// [`Bvh::closest_hit`] for every ray of `rays`, in parallel (rayon), into `out`. Each task
    /// interleaves the traversals of several rays so that their memory accesses overlap.
    ///
    /// # Panics
    /// If `out` and `rays` differ in length.
    pub fn closest_hit_batch(&self, rays: &[Ray], t_max: f64, out: &mut [Option<Hit>]) {
        assert_eq!(rays.len(), out.len(), "closest_hit_batch: one output slot per ray");
        rays.par_chunks(BATCH_CHUNK)
            .zip(out.par_chunks_mut(BATCH_CHUNK))
            .for_each(|(rays, out)| traverse::closest_hit_stream(self, rays, t_max, out));
    }

    /// [`Bvh::any_hit`] for every ray of `rays`, in parallel (rayon), into `out`, interleaved as
    /// in [`Bvh::closest_hit_batch`].
    ///
    /// # Panics
    /// If `out` and `rays` differ in length.
    pub fn any_hit_batch(&self, rays: &[Ray], t_max: f64, out: &mut [bool]) {
        assert_eq!(rays.len(), out.len(), "any_hit_batch: one output slot per ray");
        rays.par_chunks(BATCH_CHUNK)
            .zip(out.par_chunks_mut(BATCH_CHUNK))
            .for_each(|(rays, out)| traverse::any_hit_stream(self, rays, t_max, out));
    }

    /// Visits the hierarchy top-down, entering each node whose box passes `test` (boxes in m,
    /// conservative: they contain the triangles below), and calls `visit` with the index (input
    /// order) of every triangle in each leaf entered. Each triangle is visited at most once.
    pub fn visit_overlapping(&self, test: impl FnMut(&Aabb) -> bool, visit: impl FnMut(u32)) {
        traverse::visit_overlapping(self, test, visit)
    }

    /// [`Bvh::visit_overlapping`] with the test told what each box holds and what its parent's
    /// test found: `test(box, leaf, found)`, `leaf` the number of triangles of a leaf's box and 0
    /// for a node's, `found` what the parent's test returned (`root` for the root's children),
    /// returning what this box's children are to be told, or `None` where the box is not entered;
    /// `visit` is called with the leaf order's range of each leaf entered (the order of
    /// [`Bvh::leaf_triangle`]).
    pub(crate) fn visit_leaves<C: Copy>(
        &self,
        root: C,
        test: impl FnMut(&Aabb, usize, &C) -> Option<C>,
        visit: impl FnMut(std::ops::Range<usize>),
    ) {
        traverse::visit_leaves(self, root, test, visit)
    }

    /// The triangle at `slot` of the leaf order: its index in the input, and its corners, m.
    #[inline]
    pub(crate) fn leaf_triangle(&self, slot: usize) -> (u32, &[DVec3; 3]) {
        (self.indices[slot], &self.triangles[slot])
    }

    /// The support function of the scene: max over all triangle corners v of `dir · v` (m times
    /// the length of `dir`); −∞ when there are no triangles. Branch and bound on node boxes.
    pub fn max_dot(&self, dir: DVec3) -> f64 {
        traverse::max_dot(self, dir)
    }

    /// Checks the hierarchy's invariants: every triangle in exactly one leaf, child boxes inside
    /// their parents, leaf boxes containing their triangles, no empty node, depth within bounds.
    pub fn validate(&self) -> Result<(), String> {
        validation::validate(self)
    }
}

/// Levels of wide nodes from the root (1) to the deepest node; 0 for no nodes.
fn node_depth(nodes: &[Node]) -> usize {
    // Children come after their parents: one pass from the root down.
    let mut depth = vec![0usize; nodes.len()];
    if let Some(d) = depth.first_mut() {
        *d = 1;
    }
    for index in 0..nodes.len() {
        for slot in 0..WIDTH {
            if let Slot::Node(child) = nodes[index].slot(slot) {
                if child < nodes.len() {
                    depth[child] = depth[child].max(depth[index] + 1);
                }
            }
        }
    }
    depth.into_iter().max().unwrap_or(0)
}

/// Rays per parallel task of the batch queries.
const BATCH_CHUNK: usize = 256;

/// Absolute offset near the origin, m: 2⁻⁴⁰ ≈ 9.1e-13 m. It exceeds the rounding error of
/// intersecting triangles up to about a kilometre across.
const OFFSET_FLOAT_SCALE: f64 = 1.0 / (1u64 << 40) as f64;
/// Below this magnitude, m, a coordinate is moved by [`OFFSET_FLOAT_SCALE`]; above it, by
/// [`OFFSET_INT_SCALE`] ulps (16 m, where the two offsets are equal).
const OFFSET_ORIGIN: f64 = 16.0;
/// Offset in units in the last place of each coordinate (per unit of normal).
const OFFSET_INT_SCALE: f64 = 256.0;

/// Moves a point lying on a surface off it along the surface normal `n` (unit, pointing to the
/// side the ray will leave to), so that rays leaving it do not hit the surface itself at any scale
/// (Wächter & Binder 2019, "A fast and robust method for avoiding self-intersection", Ray Tracing
/// Gems ch. 6).
///
/// Each coordinate moves by 256·n_i units in the last place of the `f64` coordinate (relative
/// 5.7e-14·|p_i|), or by 2⁻⁴⁰ m·n_i (about 1e-12 m) where |p_i| < 16 m: far more than the
/// rounding of a point computed on a triangle, far less than any feature of a real scene.
pub fn offset_ray_origin(p: DVec3, n: DVec3) -> DVec3 {
    let offset = |p: f64, n: f64| -> f64 {
        if p.abs() < OFFSET_ORIGIN {
            return p + OFFSET_FLOAT_SCALE * n;
        }
        // Moving the bits by k moves the value by k ulps, away from zero when k > 0 for p > 0.
        let ulps = (OFFSET_INT_SCALE * n) as i64;
        let ulps = if p < 0.0 { -ulps } else { ulps };
        f64::from_bits((p.to_bits() as i64).wrapping_add(ulps) as u64)
    };
    DVec3::new(offset(p.x, n.x), offset(p.y, n.y), offset(p.z, n.z))
}
