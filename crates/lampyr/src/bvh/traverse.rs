//! Queries on the flattened hierarchy: closest hit and any hit (ordered front to back, explicit
//! stack), box overlap and the support function.
//!
//! A ray's traversal is a small state machine advanced one node at a time. Where one child box is
//! met the traversal goes straight into it (a leaf is tested at once); where several are, they are
//! ordered by a sorting network on 64-bit keys (entry-distance bits, then the child's entry) and
//! all pushed with a fixed number of stores, so that few branches depend on the data. The batch
//! queries interleave eight rays' traversals, one node of each in turn, so that their cache misses
//! overlap.
//!
//! Slab tests run in `f32` on the outward-rounded node boxes and are made conservative as in
//! Ize 2013 ("Robust BVH ray traversal", JCGT 2(2)): the exit distance is scaled by 1 + 2γ, with
//! γ covering the roundings of the direction, its reciprocal, the subtraction and the product. The
//! ray origin is replaced by two `f32` values strictly below and above it; minima planes are
//! measured from the upper one and maxima planes from the lower one, which makes the interval
//! wider whichever way the ray goes, so the rounding of the origin is covered as well. A direction
//! component of zero gives an infinite reciprocal; the strict bracketing keeps the plane distances
//! non-zero when the origin is inside the slab, so no NaN appears where the box is hit. Entry
//! distances are limited to `f32::MAX`: boxes entered beyond it are not searched.

use super::ray_triangle::{intersect, ShearedRay, TriangleHit};
use super::{decode_ref, Bvh, Hit, Node, Ray, Slot, LEAF_TAG, MAX_DEPTH, WIDTH};
use crate::geometry::{Aabb, DVec3};
use glam::Vec4;

/// The scale of the exit distance: 1 + 12·2⁻²³, above 1 + 2γ(6) ≈ 1 + 6·2⁻²³ (γ(n) = n·u / (1 − n·u),
/// u = 2⁻²⁴), with room for the rounding of the scaling itself.
const EXIT_SCALE: f32 = 1.0 + 12.0 * f32::EPSILON;

/// A ray prepared for `f32` slab tests against the boxes of a node.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SlabRay {
    /// Per axis, the two `f32` values strictly above and strictly below the origin, each in all
    /// four lanes. Minima planes are measured from the upper one and maxima planes from the lower
    /// one, so that the interval is the wider for it whichever way the ray goes.
    above: [Vec4; 3],
    below: [Vec4; 3],
    /// Reciprocal of the direction, per axis (±∞ for a zero component), in all four lanes.
    inv_dir: [Vec4; 3],
}

impl SlabRay {
    /// The ray prepared for the boxes of a hierarchy measured from `anchor` ([`Bvh::anchor`]):
    /// its origin is measured from there too, rounded once in `f64`, which the `f32` brackets
    /// (at least half an `f32` step beyond) cover.
    pub(crate) fn new(ray: &Ray, anchor: DVec3) -> SlabRay {
        let o = (ray.origin - anchor).to_array();
        let d32 = ray.dir.to_array().map(|x| x as f32);
        SlabRay {
            above: o.map(|x| Vec4::splat(f32_above(x))),
            below: o.map(|x| Vec4::splat(-f32_above(-x))),
            inv_dir: d32.map(|x| Vec4::splat(1.0 / x)),
        }
    }

    /// For each slot of `node`, the entry distance of the ray into its box if it meets it with t
    /// in [0, t_max] (conservatively), else +∞, and the mask of the slots met (bit i for slot i).
    /// `t_max` is finite (see [`f32_limit`]): with +∞ the unused slots would be met too. Four boxes
    /// at a time (SIMD lanes).
    #[inline(always)]
    pub(crate) fn entry(&self, node: &Node, t_max: f32) -> ([f32; WIDTH], u32) {
        let mut out = [0.0; WIDTH];
        let mut met = 0;
        for (quad, out) in out.chunks_exact_mut(4).enumerate() {
            let (t, mask) = self.entry_quad(node, quad, t_max);
            out.copy_from_slice(&t);
            met |= mask << (4 * quad);
        }
        (out, met)
    }

    /// [`SlabRay::entry`] for slots 4·quad .. 4·quad + 4.
    ///
    /// Along each axis the near plane is the nearer of the two (the minimum of their distances)
    /// and the far plane the farther, whichever way the ray goes. A NaN (0·∞) arises only where
    /// the direction has no component along an axis and the origin lies outside that slab, so the
    /// ray misses the box: whatever the lane-wise min and max make of it, the box is missed or
    /// conservatively kept. An unused slot (+∞ on every plane) is missed: its distances are all
    /// +∞ along an axis the ray goes up, all −∞ along one it goes down.
    #[inline(always)]
    fn entry_quad(&self, node: &Node, quad: usize, t_max: f32) -> ([f32; 4], u32) {
        let b = &node.bounds;
        let row = |r: usize| Vec4::from_slice(&b[r][4 * quad..4 * quad + 4]);
        let plane = |axis: usize| {
            let low = (row(axis) - self.above[axis]) * self.inv_dir[axis];
            let high = (row(axis + 3) - self.below[axis]) * self.inv_dir[axis];
            (low.min(high), low.max(high))
        };
        let (near_x, far_x) = plane(0);
        let (near_y, far_y) = plane(1);
        let (near_z, far_z) = plane(2);
        let near = near_x.max(near_y).max(near_z.max(Vec4::ZERO));
        let far = (far_x.min(far_y).min(far_z) * EXIT_SCALE).min(Vec4::splat(t_max));
        let met = near.cmple(far);
        (Vec4::select(met, near, Vec4::INFINITY).to_array(), met.bitmask())
    }
}

/// An `f32` strictly above `x`, within four steps of it: the nearest `f32` (a finite one) moved
/// up by at least two steps. Cheaper than the next `f32` exactly, and wider bounds only make the
/// slab test more conservative.
#[inline(always)]
fn f32_above(x: f64) -> f32 {
    let f = (x as f32).clamp(-f32::MAX, f32::MAX);
    // |f|·2⁻²² is at least two steps of f (one step is at most |f|·2⁻²³ for a normal f), and the
    // smallest normal covers f = 0 and subnormals; the rounded sum is then at least one step
    // above f, and x is within half a step of f (or beyond the largest f32, which the sum
    // exceeds by rounding to +∞, or below the most negative one, which f already exceeds).
    f + (f.abs() * (1.0 / 4_194_304.0) + f32::MIN_POSITIVE)
}

/// The `f32` limit on entry distances for a ray parameter `t` (> 0, or +∞): at or above `t`, and
/// at most `f32::MAX`, so that an unused slot (entered at +∞) is never met. Boxes entered beyond
/// `f32::MAX` direction lengths are therefore not searched.
#[inline(always)]
fn f32_limit(t: f64) -> f32 {
    f32_above(t).min(f32::MAX)
}

// The four roundings below compute both candidates and select, without branches.

/// The smallest `f32` at or above `x`.
pub(crate) fn f32_round_up(x: f64) -> f32 {
    let f = x as f32;
    let up = f32_next_up(f);
    if (f as f64) < x {
        up
    } else {
        f
    }
}

/// The largest `f32` at or below `x`.
pub(crate) fn f32_round_down(x: f64) -> f32 {
    let f = x as f32;
    let down = f32_next_down(f);
    if (f as f64) > x {
        down
    } else {
        f
    }
}

/// The next `f32` above `f` (+∞ and NaN stay), without branches: −0 is made +0, then the bit
/// pattern moves one step up for a non-negative value, one step down for a negative one.
fn f32_next_up(f: f32) -> f32 {
    let g = f + 0.0;
    let bits = g.to_bits();
    let stepped = if g >= 0.0 { bits.wrapping_add(1) } else { bits.wrapping_sub(1) };
    let keep = g.is_nan() || g == f32::INFINITY;
    f32::from_bits(if keep { bits } else { stepped })
}

fn f32_next_down(f: f32) -> f32 {
    -f32_next_up(-f)
}

/// Size of the traversal stack for any tree: a node pushes at most [`WIDTH`] entries and takes one.
const STACK_SIZE: usize = (WIDTH - 1) * MAX_DEPTH + WIDTH;
/// Size of the stack kept on the call stack by ray queries; deeper trees use a heap stack.
pub(crate) const INLINE_STACK_SIZE: usize = 64;

/// Stack entries needed by a tree of wide nodes `depth` levels deep (root at level 1): at most
/// WIDTH − 1 more a level, and room for WIDTH entries written past the top.
pub(crate) fn stack_size(depth: usize) -> usize {
    (WIDTH - 1) * depth + 1 + WIDTH
}

/// Compare-exchange pairs that sort [`WIDTH`] keys (Batcher's odd-even merge sort).
const SORTING_NETWORK: &[(usize, usize)] = match WIDTH {
    4 => &[(0, 1), (2, 3), (0, 2), (1, 3), (1, 2)],
    8 => &[
        (0, 1),
        (2, 3),
        (4, 5),
        (6, 7),
        (0, 2),
        (1, 3),
        (4, 6),
        (5, 7),
        (1, 2),
        (5, 6),
        (0, 4),
        (1, 5),
        (2, 6),
        (3, 7),
        (2, 4),
        (3, 5),
        (1, 2),
        (3, 4),
        (5, 6),
    ],
    _ => panic!("no sorting network for this node width"),
};

/// A pending child on the traversal stack, packed in 64 bits: the bits of the distance at which
/// the ray enters its box (≥ 0 or +∞, so the bits order like the numbers) above, and the child's
/// entry of its parent's [`Node::child`] below (a node's index, or a leaf). Sorting these keys
/// sorts the children by distance.
type Pending = u64;

const NO_PENDING: Pending = 0;

#[inline(always)]
fn pending(t_enter: f32, child: u32) -> Pending {
    (u64::from(t_enter.to_bits()) << 32) | u64::from(child)
}

#[inline(always)]
fn pending_t_enter(p: Pending) -> f32 {
    f32::from_bits((p >> 32) as u32)
}

/// A traversal stack: entries written at any depth the traversal reaches.
trait Stack {
    fn at(&mut self, depth: usize) -> &mut Pending;
}

impl Stack for [Pending; INLINE_STACK_SIZE] {
    /// The depth wraps around (a power of two), which costs no bounds check; trees whose stack
    /// would not fit take a heap stack instead, so it never wraps.
    #[inline(always)]
    fn at(&mut self, depth: usize) -> &mut Pending {
        &mut self[depth % INLINE_STACK_SIZE]
    }
}

impl Stack for Vec<Pending> {
    #[inline(always)]
    fn at(&mut self, depth: usize) -> &mut Pending {
        &mut self[depth]
    }
}

/// What a ray query does at the leaves it meets.
trait LeafQuery {
    /// Tests triangles `first .. first + count` (leaf order); may shrink `limit`, the largest t
    /// still of interest. Returns whether the query is answered (the traversal stops).
    fn leaf(&mut self, bvh: &Bvh, first: usize, count: usize, limit: &mut f64) -> bool;
}

/// Corners stored as `f32` (x, y, z of each in turn), widened exactly, m.
#[inline(always)]
fn widen(c: &[f32; 9]) -> [DVec3; 3] {
    [0, 3, 6].map(|k| DVec3::new(c[k] as f64, c[k + 1] as f64, c[k + 2] as f64))
}

/// The closest hit so far: its slot in leaf order and the hit.
struct Closest {
    sheared: ShearedRay,
    best: Option<(usize, TriangleHit)>,
}

impl LeafQuery for Closest {
    #[inline(always)]
    fn leaf(&mut self, bvh: &Bvh, first: usize, count: usize, limit: &mut f64) -> bool {
        let mut test = |slot: usize, corners: &[DVec3; 3]| {
            if let Some(h) = intersect(&self.sheared, corners, *limit) {
                *limit = h.t;
                self.best = Some((slot, h));
            }
        };
        match bvh.compact.get(first..first + count) {
            Some(compact) => compact.iter().enumerate().for_each(|(k, c)| test(first + k, &widen(c))),
            None => bvh.triangles[first..first + count].iter().enumerate().for_each(|(k, c)| test(first + k, c)),
        }
        false
    }
}

impl Closest {
    fn hit(&self, bvh: &Bvh) -> Option<Hit> {
        self.best.map(|(slot, h)| Hit { t: h.t, triangle: bvh.indices[slot], u: h.u, v: h.v, front: h.front })
    }
}

/// Whether some triangle is hit with t in (0, t_max).
struct AnyHit {
    sheared: ShearedRay,
    t_max: f64,
    found: bool,
}

impl LeafQuery for AnyHit {
    #[inline(always)]
    fn leaf(&mut self, bvh: &Bvh, first: usize, count: usize, limit: &mut f64) -> bool {
        // A hit at exactly t_max does not count.
        self.found = (first..first + count)
            .any(|slot| intersect(&self.sheared, &bvh.corners(slot), *limit).is_some_and(|h| h.t < self.t_max));
        self.found
    }
}

/// The state of one ray's traversal, advanced one node at a time by [`Traversal::step`], so
/// that several rays can be interleaved (their memory accesses then overlap).
struct Traversal<Q, S> {
    query: Q,
    slab: SlabRay,
    /// Largest t still of interest, and the same rounded up to `f32`.
    limit: f64,
    limit32: f32,
    stack: S,
    depth: usize,
    /// The node to test next.
    current: usize,
    done: bool,
}

impl<Q: LeafQuery, S: Stack> Traversal<Q, S> {
    fn new(bvh: &Bvh, ray: &Ray, t_max: f64, query: Q, stack: S) -> Self {
        let done = bvh.nodes.is_empty() || t_max.is_nan() || t_max <= 0.0;
        let slab = SlabRay::new(ray, bvh.anchor);
        Traversal { query, slab, limit: t_max, limit32: f32_limit(t_max), stack, depth: 0, current: 0, done }
    }

    /// Tests the current node's children, pushes those met (farthest first, so the nearest pops
    /// next), then pops, testing leaves on the way, up to the next node that may hold something
    /// nearer than the limit. Returns whether the traversal is over.
    #[inline(always)]
    fn step(&mut self, bvh: &Bvh) -> bool {
        if self.done {
            return true;
        }
        let node = &bvh.nodes[self.current];
        let (t, met) = self.slab.entry(node, self.limit32);
        let count = met.count_ones() as usize;
        if count == 1 {
            // One box met (half the nodes an incoherent ray visits): enter it at once.
            let child = node.child[met.trailing_zeros() as usize];
            if child & LEAF_TAG == 0 {
                self.current = child as usize;
                return false;
            }
            if self.leaf(bvh, child) {
                return true;
            }
        } else if count > 1 {
            // Sort the children by entry distance without branches (a sorting network on the keys).
            let mut keys: [Pending; WIDTH] = std::array::from_fn(|i| pending(t[i], node.child[i]));
            for &(i, j) in SORTING_NETWORK {
                let (low, high) = (keys[i].min(keys[j]), keys[i].max(keys[j]));
                keys[i] = low;
                keys[j] = high;
            }
            // Push the children met, farthest first so that the nearest pops next. All WIDTH
            // entries are written whatever the count (those past the new depth are never read).
            for j in 0..WIDTH {
                *self.stack.at(self.depth + j) = keys[count.wrapping_sub(1 + j) % WIDTH];
            }
            self.depth += count;
        }
        while self.depth > 0 {
            self.depth -= 1;
            let top = *self.stack.at(self.depth);
            if pending_t_enter(top) > self.limit32 {
                continue;
            }
            let child = top as u32;
            if child & LEAF_TAG == 0 {
                self.current = child as usize;
                return false;
            }
            if self.leaf(bvh, child) {
                return true;
            }
        }
        self.done = true;
        true
    }

    /// Tests the leaf `child` (a [`Node::child`] entry) and narrows the limit; returns whether
    /// the query is answered.
    #[inline(always)]
    fn leaf(&mut self, bvh: &Bvh, child: u32) -> bool {
        if let Slot::Leaf { first, count } = decode_ref(child) {
            if self.query.leaf(bvh, first, count, &mut self.limit) {
                self.done = true;
                return true;
            }
            self.limit32 = f32_limit(self.limit);
        }
        false
    }

    /// Starts over with another ray and query, keeping the stack's storage.
    fn restart(&mut self, bvh: &Bvh, ray: &Ray, t_max: f64, query: Q) {
        self.query = query;
        self.slab = SlabRay::new(ray, bvh.anchor);
        self.limit = t_max;
        self.limit32 = f32_limit(t_max);
        self.depth = 0;
        self.current = 0;
        self.done = bvh.nodes.is_empty() || t_max.is_nan() || t_max <= 0.0;
    }

    /// Runs the traversal to its end and returns the query.
    fn run(mut self, bvh: &Bvh) -> Q {
        while !self.step(bvh) {}
        self.query
    }
}

/// Runs `query` for `ray` on a stack on the call stack, or on the heap for very deep trees.
fn run_query<Q: LeafQuery>(bvh: &Bvh, ray: &Ray, t_max: f64, query: Q) -> Q {
    if bvh.stack_size <= INLINE_STACK_SIZE {
        Traversal::new(bvh, ray, t_max, query, [NO_PENDING; INLINE_STACK_SIZE]).run(bvh)
    } else {
        Traversal::new(bvh, ray, t_max, query, vec![NO_PENDING; bvh.stack_size]).run(bvh)
    }
}

pub(super) fn closest_hit(bvh: &Bvh, ray: &Ray, t_max: f64) -> Option<Hit> {
    run_query(bvh, ray, t_max, Closest { sheared: ShearedRay::new(ray), best: None }).hit(bvh)
}

pub(super) fn any_hit(bvh: &Bvh, ray: &Ray, t_max: f64) -> bool {
    run_query(bvh, ray, t_max, AnyHit { sheared: ShearedRay::new(ray), t_max, found: false }).found
}

/// Rays traversed together, one node of each in turn, by the batch queries.
const STREAM_LANES: usize = 8;

/// Answers `query(ray)` for every ray of `rays` into `out` with `finish`, interleaving
/// [`STREAM_LANES`] traversals: incoherent rays are bound by memory latency, and independent
/// rays let the processor overlap their cache misses.
fn stream<Q: LeafQuery, T>(
    bvh: &Bvh,
    rays: &[Ray],
    t_max: f64,
    out: &mut [T],
    query: impl Fn(&Ray) -> Q,
    finish: impl Fn(&Q) -> T,
) {
    if bvh.stack_size > INLINE_STACK_SIZE {
        for (ray, slot) in rays.iter().zip(out) {
            *slot = finish(&run_query(bvh, ray, t_max, query(ray)));
        }
        return;
    }
    let Some(first) = rays.first() else { return };
    // A fixed set of lanes, each holding the index of its ray (usize::MAX once idle): the loop
    // over them has a fixed trip count.
    let mut lanes: [(usize, Traversal<Q, [Pending; INLINE_STACK_SIZE]>); STREAM_LANES] = std::array::from_fn(|k| {
        let mut traversal = Traversal::new(bvh, first, t_max, query(first), [NO_PENDING; INLINE_STACK_SIZE]);
        if k < rays.len() {
            traversal.restart(bvh, &rays[k], t_max, query(&rays[k]));
            (k, traversal)
        } else {
            traversal.done = true;
            (usize::MAX, traversal)
        }
    });
    let mut next = STREAM_LANES.min(rays.len());
    let mut active = next;
    while active > 0 {
        for (index, traversal) in lanes.iter_mut() {
            if traversal.step(bvh) && *index != usize::MAX {
                out[*index] = finish(&traversal.query);
                if next < rays.len() {
                    traversal.restart(bvh, &rays[next], t_max, query(&rays[next]));
                    *index = next;
                    next += 1;
                } else {
                    *index = usize::MAX;
                    active -= 1;
                }
            }
        }
    }
}

/// [`closest_hit`] for each ray of `rays`, interleaved.
pub(super) fn closest_hit_stream(bvh: &Bvh, rays: &[Ray], t_max: f64, out: &mut [Option<Hit>]) {
    stream(bvh, rays, t_max, out, |ray| Closest { sheared: ShearedRay::new(ray), best: None }, |q| q.hit(bvh));
}

/// [`any_hit`] for each ray of `rays`, interleaved.
pub(super) fn any_hit_stream(bvh: &Bvh, rays: &[Ray], t_max: f64, out: &mut [bool]) {
    stream(bvh, rays, t_max, out, |ray| AnyHit { sheared: ShearedRay::new(ray), t_max, found: false }, |q| q.found);
}

pub(super) fn visit_overlapping(bvh: &Bvh, mut test: impl FnMut(&Aabb) -> bool, mut visit: impl FnMut(u32)) {
    visit_leaves(bvh, (), |b, _, _| test(b).then_some(()), |leaf| bvh.indices[leaf].iter().for_each(|&i| visit(i)))
}

/// [`visit_overlapping`] with the leaf's triangle count (0 for a node) and what the parent's test
/// found (`root` for the root's children) given to `test`, which returns what its children are to
/// be told (`None`: the box is not entered), and the leaf order's range of each leaf entered given
/// to `visit`.
pub(super) fn visit_leaves<C: Copy>(
    bvh: &Bvh,
    root: C,
    mut test: impl FnMut(&Aabb, usize, &C) -> Option<C>,
    mut visit: impl FnMut(std::ops::Range<usize>),
) {
    let nodes = &bvh.nodes[..];
    if nodes.is_empty() {
        return;
    }
    let mut stack = [(0u32, root); STACK_SIZE];
    let mut depth = 1;
    while depth > 0 {
        depth -= 1;
        let (index, found) = stack[depth];
        let node = &nodes[index as usize];
        // Slots in reverse so that the first is taken first.
        for slot in (0..WIDTH).rev().filter(|&i| node.is_used(i)) {
            let child = node.slot(slot);
            let leaf = if let Slot::Leaf { count, .. } = child { count } else { 0 };
            let Some(told) = test(&bvh.slot_aabb(node, slot), leaf, &found) else {
                continue;
            };
            match child {
                Slot::Leaf { first, count } => visit(first..first + count),
                Slot::Node(child) => {
                    stack[depth] = (child as u32, told);
                    depth += 1;
                }
                Slot::Empty => {}
            }
        }
    }
}

/// An upper bound of `dir · x` over the box of slot `i` of `node` that the computed `dir · v`
/// of any corner v inside cannot exceed, rounding included.
#[inline]
fn box_max_dot(bvh: &Bvh, node: &Node, i: usize, dir: DVec3) -> f64 {
    let b = bvh.slot_aabb(node, i);
    let d = dir.to_array();
    let (lo, hi) = (b.min.to_array(), b.max.to_array());
    let mut bound = 0.0;
    let mut magnitude = 0.0;
    for axis in 0..3 {
        bound += (d[axis] * lo[axis]).max(d[axis] * hi[axis]);
        magnitude += d[axis].abs() * lo[axis].abs().max(hi[axis].abs());
    }
    // Both the bound and the corners' dot products carry at most a few ulps of `magnitude`.
    bound + 8.0 * f64::EPSILON * magnitude
}

pub(super) fn max_dot(bvh: &Bvh, dir: DVec3) -> f64 {
    let nodes = &bvh.nodes[..];
    let mut best = f64::NEG_INFINITY;
    if nodes.is_empty() {
        return best;
    }
    // Pending (slot, bound): depth first, the most promising child first.
    let mut stack = [(Slot::Node(0), f64::INFINITY); STACK_SIZE];
    let mut depth = 1;
    while depth > 0 {
        depth -= 1;
        let (slot, bound) = stack[depth];
        if bound < best {
            continue;
        }
        let node = match slot {
            Slot::Leaf { first, count } => {
                for tri in &bvh.triangles[first..first + count] {
                    for v in tri {
                        best = best.max(dir.dot(*v));
                    }
                }
                continue;
            }
            Slot::Node(child) => &nodes[child],
            Slot::Empty => continue,
        };
        let mut slots = [(0.0, 0usize); WIDTH];
        let mut used = 0;
        for i in (0..WIDTH).filter(|&i| node.is_used(i)) {
            slots[used] = (box_max_dot(bvh, node, i, dir), i);
            used += 1;
        }
        slots[..used].sort_by(|a, b| a.0.total_cmp(&b.0));
        for &(slot_bound, slot) in &slots[..used] {
            if slot_bound >= best {
                stack[depth] = (node.slot(slot), slot_bound);
                depth += 1;
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strict_brackets_and_outward_rounding() {
        for x in [0.0, -0.0, 1.0, -1.0, 0.1, -0.1, 1e-40, 3.0e38, 20.000_000_000_1, f64::from(f32::MAX)] {
            let (lo, hi) = (-f32_above(-x), f32_above(x));
            assert!((lo as f64) < x && x < hi as f64, "{x}: {lo} {hi}");
            // Within four steps of the nearest f32.
            let near = x as f32;
            let steps = |a: f32, b: f32| (a.to_bits() as i64 - b.to_bits() as i64).abs();
            if near.abs() >= f32::MIN_POSITIVE && near.abs() < f32::MAX / 2.0 {
                assert!(steps(hi, near) <= 4 && steps(lo, near) <= 4, "{x}: {lo} {near} {hi}");
            }
            let (down, up) = (f32_round_down(x), f32_round_up(x));
            assert!((down as f64) <= x && x <= up as f64);
            if x == x as f32 as f64 {
                assert_eq!(down as f64, x);
                assert_eq!(up as f64, x);
            }
        }
        // Numbers of every magnitude an f32 holds, and between f32s.
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..20_000 {
            state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            let mantissa = 1.0 + (state >> 11) as f64 / (1u64 << 53) as f64;
            let exponent = (state % 250) as i32 - 125;
            let x = if state & (1 << 10) == 0 { mantissa } else { -mantissa } * 2f64.powi(exponent);
            assert!(((-f32_above(-x)) as f64) < x && x < f32_above(x) as f64, "{x}");
            assert!(f32_limit(x.abs()) as f64 >= x.abs());
        }
        // Beyond the range of f32: the brackets stay ordered and finite where they can.
        for x in [1e39, -1e39, 1e300, -1e300] {
            assert!(((-f32_above(-x)) as f64) < x && x < f32_above(x) as f64, "{x}");
        }
        assert_eq!(f32_limit(f64::INFINITY), f32::MAX);
        assert_eq!(f32_round_up(f64::INFINITY), f32::INFINITY);
        assert_eq!(f32_round_up(1e300), f32::INFINITY);
        assert_eq!(f32_round_down(1e300), f32::MAX);
        assert_eq!(f32_next_up(-0.0).to_bits(), 1);
        assert_eq!(f32_next_up(0.0).to_bits(), 1);
        assert_eq!(f32_next_down(0.0).to_bits(), 0x8000_0001);
        assert_eq!(f32_next_up(f32::MAX), f32::INFINITY);
        assert_eq!(f32_next_up(f32::NEG_INFINITY), -f32::MAX);
        assert_eq!(f32_next_up(f32::INFINITY), f32::INFINITY);
        assert_eq!(f32_next_up(-1.0), -1.0 + f32::EPSILON / 2.0);
    }

    /// A node whose slot 0 holds the box (min, max); the other slots are unused.
    fn node(min: [f32; 3], max: [f32; 3]) -> Node {
        let mut n = Node::EMPTY;
        for axis in 0..3 {
            n.bounds[axis][0] = min[axis];
            n.bounds[axis + 3][0] = max[axis];
        }
        n.child[0] = super::super::leaf_ref(0, 1);
        n
    }

    impl SlabRay {
        fn entry_one(&self, node: &Node, t_max: f32) -> f32 {
            let (t, met) = self.entry(node, t_max);
            assert_eq!(&t[1..], &[f32::INFINITY; WIDTH - 1], "unused slots are never met");
            assert_eq!(met, u32::from(t[0] != f32::INFINITY));
            t[0]
        }
    }

    #[test]
    fn slab_test_with_axis_parallel_rays_on_the_box_faces() {
        let unit = node([0.0; 3], [1.0; 3]);
        // Rays lying in a face plane, parallel to it: the face belongs to the box.
        for origin in [DVec3::new(-1.0, 1.0, 0.5), DVec3::new(-1.0, 0.0, 0.5), DVec3::new(-1.0, 1.0, 1.0)] {
            for dir in [DVec3::X, DVec3::new(1.0, -0.0, 0.0)] {
                let t = SlabRay::new(&Ray { origin, dir }, DVec3::ZERO).entry_one(&unit, f32::MAX);
                assert!((0.99..=1.0).contains(&t), "{origin} {dir}: {t}");
            }
        }
        // Parallel rays outside the slab miss.
        let above = Ray { origin: DVec3::new(-1.0, 1.5, 0.5), dir: DVec3::X };
        assert_eq!(SlabRay::new(&above, DVec3::ZERO).entry_one(&unit, f32::MAX), f32::INFINITY);
        // A box behind the origin, or beyond t_max, is missed; one around the origin is entered at 0.
        let r = SlabRay::new(&Ray { origin: DVec3::new(2.0, 0.5, 0.5), dir: DVec3::X }, DVec3::ZERO);
        assert_eq!(r.entry_one(&unit, f32::MAX), f32::INFINITY);
        let r = SlabRay::new(&Ray { origin: DVec3::new(-3.0, 0.5, 0.5), dir: DVec3::X }, DVec3::ZERO);
        assert_eq!(r.entry_one(&unit, 2.5), f32::INFINITY);
        assert!(r.entry_one(&unit, 3.0) <= 3.0);
        let r = SlabRay::new(&Ray { origin: DVec3::splat(0.5), dir: -DVec3::Y }, DVec3::ZERO);
        assert_eq!(r.entry_one(&unit, 1e-3), 0.0);
    }

    #[test]
    fn unused_slots_are_never_met_whatever_the_direction() {
        let unit = node([0.0; 3], [1.0; 3]);
        let components = [-1.0, -0.0, 0.0, 1.0];
        for x in components {
            for y in components {
                for z in components {
                    let dir = DVec3::new(x, y, z);
                    if dir == DVec3::ZERO {
                        continue;
                    }
                    for origin in [DVec3::splat(0.5), DVec3::splat(-2.0), DVec3::new(0.5, 0.5, 3.0)] {
                        for limit in [f32_limit(f64::INFINITY), f32_limit(10.0)] {
                            // entry_one asserts that no unused slot is met.
                            let t = SlabRay::new(&Ray { origin, dir }, DVec3::ZERO).entry_one(&unit, limit);
                            if origin == DVec3::splat(0.5) {
                                assert_eq!(t, 0.0, "{dir}");
                            }
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn slab_test_accepts_rays_grazing_a_flat_box() {
        // A zero-thickness box (a quad's) met at a grazing angle at its far edge.
        let flat = node([0.0, 0.0, 5.0], [1.0, 1.0, 5.0]);
        let origin = DVec3::new(-1e6, 0.999_999, 5.0 - 1e-9);
        let target = DVec3::new(1.0, 0.999_999, 5.0);
        let dir = target - origin;
        let t = SlabRay::new(&Ray { origin, dir }, DVec3::ZERO).entry_one(&flat, f32::MAX);
        assert!(t <= 1.0, "{t}");
    }
}
