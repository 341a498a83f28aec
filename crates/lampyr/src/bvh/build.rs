//! Binned SAH build (Wald 2007, "On fast construction of SAH-based bounding volume hierarchies"),
//! then flattening into 32-byte nodes with children side by side.
//!
//! Each split bins triangle centroids into [`BIN_COUNT`] bins per axis and takes the plane of
//! least surface-area-heuristic cost; a range becomes a leaf when that is cheaper (and it fits in
//! a leaf). Subtrees of more than [`PARALLEL_SUBTREE`] triangles are built with `rayon::join`;
//! ranges of more than [`PARALLEL_BINNING`] triangles are bounded and binned in parallel chunks.
//! Every reduction is exact (minima, maxima, counts), so the parallel build gives the same tree
//! as the serial one.

use super::traverse::{f32_round_down, f32_round_up};
use super::{leaf_ref, BuildOptions, Node, MAX_LEAF_SIZE, MAX_TRIANGLES, WIDTH};
use crate::geometry::{Aabb, DVec3};
use rayon::prelude::*;

/// Bins per axis.
const BIN_COUNT: usize = 16;
/// Ranges at least this large build their two subtrees in parallel.
const PARALLEL_SUBTREE: usize = 2048;
/// Ranges at least this large are bounded and binned in parallel chunks of this size.
const PARALLEL_BINNING: usize = 1 << 15;
/// SAH cost of visiting a node (its two child box tests), relative to one triangle test.
const TRAVERSAL_COST: f64 = 1.0;
/// SAH cost of one ray/triangle test.
const INTERSECTION_COST: f64 = 1.0;
/// Below this depth splits follow the SAH; from it on, ranges are halved at the median centroid
/// (so no input, however degenerate, makes the tree deeper than this plus log₂ of its size).
pub(crate) const MEDIAN_SPLIT_DEPTH: usize = 56;

/// What the builder needs of a triangle: its box and its box's centre.
#[derive(Clone, Copy, Debug)]
struct Primitive {
    bounds: Aabb,
    centroid: DVec3,
}

/// The tree before flattening.
enum Tree {
    Leaf { bounds: Aabb, first: u32, count: u32 },
    Interior { bounds: Aabb, children: Box<[Tree; 2]> },
}

struct Context<'a> {
    primitives: &'a [Primitive],
    options: BuildOptions,
}

/// Builds the flattened nodes, their boxes measured from the anchor (see [`anchor`], from the
/// root's bounds), the leaf order (for each slot, the input triangle index) and the anchor.
pub(super) fn build(triangles: &[[DVec3; 3]], options: BuildOptions) -> (Vec<Node>, Vec<u32>, DVec3) {
    let options = BuildOptions { max_leaf_size: options.max_leaf_size.clamp(1, MAX_LEAF_SIZE), ..options };
    assert!(
        triangles.len() <= MAX_TRIANGLES,
        "a hierarchy holds at most {MAX_TRIANGLES} triangles, not {}",
        triangles.len()
    );
    if triangles.is_empty() {
        return (Vec::new(), Vec::new(), DVec3::ZERO);
    }
    let primitive = |tri: &[DVec3; 3]| {
        let bounds = Aabb::from_points(tri.iter().copied());
        Primitive { bounds, centroid: bounds.center() }
    };
    let primitives: Vec<Primitive> = if options.parallel {
        triangles.par_iter().map(primitive).collect()
    } else {
        triangles.iter().map(primitive).collect()
    };
    let mut indices: Vec<u32> = (0..triangles.len() as u32).collect();
    let context = Context { primitives: &primitives, options };
    let tree = build_range(&context, &mut indices, 0, 0);

    let anchor = anchor(tree.bounds());
    let mut nodes = Vec::new();
    collapse(&tree, anchor, &mut nodes);
    // The traversal names a child by node index × WIDTH + slot in 32 bits.
    assert!(nodes.len() <= (u32::MAX as usize + 1) / super::WIDTH, "BVH of {} nodes is too large", nodes.len());
    (nodes, indices, anchor)
}

/// Box of the triangles and box of their centroids over `indices`.
fn range_bounds(context: &Context, indices: &[u32]) -> (Aabb, Aabb) {
    let fold = |(b, c): (Aabb, Aabb), &i: &u32| {
        let p = &context.primitives[i as usize];
        (b.union(p.bounds), c.grow(p.centroid))
    };
    let merge = |(b1, c1): (Aabb, Aabb), (b2, c2): (Aabb, Aabb)| (b1.union(b2), c1.union(c2));
    if context.options.parallel && indices.len() >= PARALLEL_BINNING {
        indices
            .par_chunks(PARALLEL_BINNING)
            .map(|chunk| chunk.iter().fold((Aabb::EMPTY, Aabb::EMPTY), fold))
            .reduce(|| (Aabb::EMPTY, Aabb::EMPTY), merge)
    } else {
        indices.iter().fold((Aabb::EMPTY, Aabb::EMPTY), fold)
    }
}

/// Bin boxes and counts for the three axes.
#[derive(Clone, Copy)]
struct Bins {
    bounds: [[Aabb; BIN_COUNT]; 3],
    counts: [[u32; BIN_COUNT]; 3],
}

impl Bins {
    fn empty() -> Bins {
        Bins { bounds: [[Aabb::EMPTY; BIN_COUNT]; 3], counts: [[0; BIN_COUNT]; 3] }
    }
    fn merge(mut self, other: &Bins) -> Bins {
        for axis in 0..3 {
            for bin in 0..BIN_COUNT {
                self.bounds[axis][bin] = self.bounds[axis][bin].union(other.bounds[axis][bin]);
                self.counts[axis][bin] += other.counts[axis][bin];
            }
        }
        self
    }
}

/// Maps centroids to bins along each axis of the centroid box.
#[derive(Clone, Copy)]
struct Binner {
    origin: DVec3,
    scale: DVec3,
}

impl Binner {
    fn new(centroids: &Aabb) -> Binner {
        let extent = centroids.extent();
        let scale = DVec3::from_array(extent.to_array().map(|e| if e > 0.0 { BIN_COUNT as f64 / e } else { 0.0 }));
        Binner { origin: centroids.min, scale }
    }
    #[inline]
    fn bin(&self, centroid: DVec3, axis: usize) -> usize {
        // `as usize` saturates: negative (and NaN) go to bin 0.
        (((centroid[axis] - self.origin[axis]) * self.scale[axis]) as usize).min(BIN_COUNT - 1)
    }
}

fn bin_range(context: &Context, indices: &[u32], binner: &Binner) -> Bins {
    let fill = |chunk: &[u32]| {
        let mut bins = Bins::empty();
        for &i in chunk {
            let p = &context.primitives[i as usize];
            for axis in 0..3 {
                let b = binner.bin(p.centroid, axis);
                bins.bounds[axis][b] = bins.bounds[axis][b].union(p.bounds);
                bins.counts[axis][b] += 1;
            }
        }
        bins
    };
    if context.options.parallel && indices.len() >= PARALLEL_BINNING {
        indices.par_chunks(PARALLEL_BINNING).map(fill).reduce(Bins::empty, |a, b| a.merge(&b))
    } else {
        fill(indices)
    }
}

/// The best SAH split: axis, first bin of the right side, cost (relative to one triangle test).
fn best_split(bins: &Bins, parent_area: f64) -> Option<(usize, usize, f64)> {
    let mut best: Option<(usize, usize, f64)> = None;
    for axis in 0..3 {
        // Right-to-left sweep: area × count of bins [k, BIN_COUNT).
        let mut right_cost = [0.0; BIN_COUNT];
        let (mut bounds, mut count) = (Aabb::EMPTY, 0u32);
        for k in (1..BIN_COUNT).rev() {
            bounds = bounds.union(bins.bounds[axis][k]);
            count += bins.counts[axis][k];
            right_cost[k] = if count > 0 { bounds.half_area() * count as f64 } else { f64::NAN };
        }
        let (mut bounds, mut count) = (Aabb::EMPTY, 0u32);
        for (k, &right) in right_cost.iter().enumerate().skip(1) {
            bounds = bounds.union(bins.bounds[axis][k - 1]);
            count += bins.counts[axis][k - 1];
            if count == 0 || right.is_nan() {
                continue;
            }
            let cost = TRAVERSAL_COST + INTERSECTION_COST * (bounds.half_area() * count as f64 + right) / parent_area;
            if cost.is_finite() && best.map_or(true, |(.., c)| cost < c) {
                best = Some((axis, k, cost));
            }
        }
    }
    best
}

/// Moves the indices whose centroid bin along `axis` is below `split` to the front; returns how many.
fn partition(context: &Context, indices: &mut [u32], binner: &Binner, axis: usize, split: usize) -> usize {
    let goes_left = |i: u32| binner.bin(context.primitives[i as usize].centroid, axis) < split;
    let (mut front, mut back) = (0, indices.len());
    while front < back {
        if goes_left(indices[front]) {
            front += 1;
        } else {
            back -= 1;
            indices.swap(front, back);
        }
    }
    front
}

/// Builds the subtree over `indices`, whose first element is slot `first` of the leaf order.
fn build_range(context: &Context, indices: &mut [u32], first: usize, depth: usize) -> Tree {
    let (bounds, centroids) = range_bounds(context, indices);
    let count = indices.len();
    let leaf = Tree::Leaf { bounds, first: first as u32, count: count as u32 };
    let max_leaf = context.options.max_leaf_size;
    if count == 1 {
        return leaf;
    }

    // Choose the split: SAH on binned centroids, or the median when the SAH cannot separate.
    let extent = centroids.extent();
    let widest = if extent.x >= extent.y && extent.x >= extent.z {
        0
    } else if extent.y >= extent.z {
        1
    } else {
        2
    };
    let mut mid = None;
    if depth < MEDIAN_SPLIT_DEPTH && extent[widest] > 0.0 {
        let binner = Binner::new(&centroids);
        let bins = bin_range(context, indices, &binner);
        if let Some((axis, split, cost)) = best_split(&bins, bounds.half_area()) {
            if count <= max_leaf && cost >= INTERSECTION_COST * count as f64 {
                return leaf;
            }
            let m = partition(context, indices, &binner, axis, split);
            if m > 0 && m < count {
                mid = Some(m);
            }
        }
    }
    let mid = match mid {
        Some(m) => m,
        None if count <= max_leaf => return leaf,
        None => {
            let m = count / 2;
            let key = |i: &u32| context.primitives[*i as usize].centroid[widest];
            indices.select_nth_unstable_by(m, |a, b| key(a).total_cmp(&key(b)));
            m
        }
    };

    // Build the two halves, in parallel when they are large.
    let (left, right) = indices.split_at_mut(mid);
    let (left, right) = if context.options.parallel && count >= PARALLEL_SUBTREE {
        rayon::join(
            || build_range(context, left, first, depth + 1),
            || build_range(context, right, first + mid, depth + 1),
        )
    } else {
        (build_range(context, left, first, depth + 1), build_range(context, right, first + mid, depth + 1))
    };
    Tree::Interior { bounds, children: Box::new([left, right]) }
}

impl Tree {
    fn bounds(&self) -> &Aabb {
        match self {
            Tree::Leaf { bounds, .. } | Tree::Interior { bounds, .. } => bounds,
        }
    }
}

/// Writes the wide node for `tree` at the end of `nodes` (its descendants after it) and
/// returns its index. The node's children are found by opening, while fewer than [`WIDTH`], the
/// interior child of largest surface area into its two children, up to [`WIDTH`] (a leaf becomes a node of one
/// leaf child: only for the root).
fn collapse(tree: &Tree, anchor: DVec3, nodes: &mut Vec<Node>) -> u32 {
    let index = nodes.len();
    nodes.push(Node::EMPTY);
    let mut children: Vec<&Tree> = match tree {
        Tree::Leaf { .. } => vec![tree],
        Tree::Interior { children, .. } => vec![&children[0], &children[1]],
    };
    while children.len() < WIDTH {
        let widest = children
            .iter()
            .enumerate()
            .filter(|(_, c)| matches!(c, Tree::Interior { .. }))
            .max_by(|(_, a), (_, b)| a.bounds().half_area().total_cmp(&b.bounds().half_area()))
            .map(|(i, _)| i);
        let Some(i) = widest else { break };
        let Tree::Interior { children: grandchildren, .. } = children[i] else { unreachable!() };
        children.splice(i..=i, [&grandchildren[0], &grandchildren[1]]);
    }
    for (slot, child) in children.into_iter().enumerate() {
        let bounds = child.bounds();
        let (min, max, from) = (bounds.min.to_array(), bounds.max.to_array(), anchor.to_array());
        for axis in 0..3 {
            let (low, high) = relative_bounds(min[axis], max[axis], from[axis]);
            nodes[index].bounds[axis][slot] = low;
            nodes[index].bounds[axis + 3][slot] = high;
        }
        nodes[index].child[slot] = match child {
            Tree::Leaf { first, count, .. } => leaf_ref(*first as usize, *count as usize),
            Tree::Interior { .. } => collapse(child, anchor, nodes),
        };
    }
    index as u32
}

/// A scene is measured from its centre along an axis (see [`anchor`]) where that centre lies
/// farther from the origin than this many times the scene's extent along it. Below it, boxes
/// measured from the origin are already within 1e-6 of the scene's extent of its geometry (an
/// `f32` step is 6e-8 of a coordinate), so scenes about the origin, or a few sizes from it, keep
/// their boxes as they were; above it, every coordinate lies within a thirty-second of the
/// centre, so that its difference from the centre is an `f64` exactly (Sterbenz's lemma needs a
/// factor of two), which lets users of the anchor move a scene back to the origin exactly.
const ANCHOR_RATIO: f64 = 16.0;

/// The point the node boxes are measured from: along each axis the centre of the triangles'
/// `bounds` where that lies more than [`ANCHOR_RATIO`] extents from the origin, else 0. Boxes are
/// kept in `f32`, whose steps are 6e-8 of the coordinate: measured from the origin, a block of
/// buildings in projected coordinates (5.2e6 m north) would get boxes no finer than half a metre;
/// measured from its centre, a few micrometres. Scenes around the origin keep boxes in absolute
/// coordinates, exactly as rounded from them.
fn anchor(bounds: &Aabb) -> DVec3 {
    // Halves first: no overflow for finite corners.
    let centre = bounds.min * 0.5 + bounds.max * 0.5;
    let extent = bounds.max - bounds.min;
    DVec3::select(centre.abs().cmpgt(extent * ANCHOR_RATIO), centre, DVec3::ZERO)
}

/// The `f32` interval stored for the bounds [min, max] along an axis measured from `anchor`: it
/// contains [min − anchor, max − anchor] exactly. The differences are rounded once in `f64`;
/// stepping them one `f64` step outward before rounding outward to `f32` covers that (the exact
/// difference is within half a step of the rounded one). With no anchor they are exact.
fn relative_bounds(min: f64, max: f64, anchor: f64) -> (f32, f32) {
    if anchor == 0.0 {
        return (f32_round_down(min), f32_round_up(max));
    }
    (f32_round_down(f64_next_down(min - anchor)), f32_round_up(f64_next_up(max - anchor)))
}

/// The `f64` interval that contains the stored `f32` interval [low, high] measured from `anchor`
/// ([`relative_bounds`] undone, outward).
#[inline]
pub(super) fn absolute_bounds(low: f32, high: f32, anchor: f64) -> (f64, f64) {
    if anchor == 0.0 {
        return (low as f64, high as f64);
    }
    (f64_next_down(low as f64 + anchor), f64_next_up(high as f64 + anchor))
}

/// The next `f64` above `x` (+∞ and NaN stay; both zeros step to the smallest positive number).
fn f64_next_up(x: f64) -> f64 {
    if x.is_nan() || x == f64::INFINITY {
        return x;
    }
    let g = x + 0.0;
    let bits = g.to_bits();
    f64::from_bits(if g >= 0.0 { bits + 1 } else { bits - 1 })
}

/// The next `f64` below `x`.
fn f64_next_down(x: f64) -> f64 {
    -f64_next_up(-x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_measured_from_an_anchor_contain_the_exact_differences() {
        assert_eq!(f64_next_up(1.0), 1.0 + f64::EPSILON);
        assert_eq!(f64_next_up(-0.0), f64::from_bits(1));
        assert_eq!(f64_next_down(0.0), -f64::from_bits(1));
        assert_eq!(f64_next_up(f64::MAX), f64::INFINITY);
        assert_eq!(f64_next_up(f64::NEG_INFINITY), -f64::MAX);
        assert_eq!(f64_next_down(-1.0), -1.0 - f64::EPSILON);
        // Corners and anchors of every magnitude up to 1e7 m (their differences mostly inexact
        // in f64), corners an f32 away from an anchor (by rounding), and corners straddling the
        // power of two 2²³ m from an anchor just below it (stored offsets that come back across
        // a binade): the exact difference x − a is checked as a two-term sum (x − a = d + e
        // exactly, Knuth's two-sum), so that "low ≤ x − a" reads low − d ≤ e.
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let binade = 8_388_608.0;
        for k in 0..60_000 {
            let magnitude = |u: f64| 1e7 * u.powi(6);
            let (x, a) = if k % 3 == 0 {
                (magnitude(next()) * (next() - 0.5).signum(), magnitude(next()) * (next() - 0.5).signum())
            } else if k % 3 == 1 {
                // x − a rounds to an f32 exactly while the exact difference lies off it.
                let a = magnitude(next()) * (next() - 0.5).signum();
                (a + (100.0 * (next() - 0.5)) as f32 as f64, a)
            } else {
                let a = binade - 1e-3 * next();
                (binade + 4e-3 * (next() - 0.25), a)
            };
            let (d, e) = two_sum(x, -a);
            let (low, high) = relative_bounds(x, x, a);
            assert!((low as f64 - d) <= e && e <= (high as f64 - d), "{x} {a}: {low} {high}");
            let (back_low, back_high) = absolute_bounds(low, high, a);
            let (s, t) = two_sum(low as f64, a);
            assert!(back_low - s <= t && back_low <= x, "{low} + {a}: {back_low}");
            let (s, t) = two_sum(high as f64, a);
            assert!(t <= back_high - s && x <= back_high, "{high} + {a}: {back_high}");
        }
        assert_eq!(relative_bounds(0.1, 0.3, 0.0), (f32_round_down(0.1), f32_round_up(0.3)));
        assert_eq!(absolute_bounds(0.1, 0.3, 0.0), (0.1f32 as f64, 0.3f32 as f64));
    }

    /// s + t = a + b exactly, s the rounded sum.
    fn two_sum(a: f64, b: f64) -> (f64, f64) {
        let s = a + b;
        let bb = s - a;
        (s, (a - (s - bb)) + (b - bb))
    }
}
