//! The view-factor matrix between all patches of a scene, F_ij (row i: from patch i), with
//! reciprocity A_i F_ij = A_j F_ji built in and row sums Σ_j F_ij = 1 in closed enclosures.
//!
//! By the analytic method each pair of patches that see each other whole gets the cheapest
//! treatment within the tolerance: a Gauss product rule where they are far apart for their size,
//! the exact contour integral where they are not ([`super::pair_rule`]). Where outlines repeat
//! up to a translation (the cells of a regular grid), pairs are computed once: outlines and their
//! relative offsets are keyed on a fine lattice, and pairs with the same key share one
//! evaluation. Pairs that something may shade get beam clipping. Rows are computed in blocks and
//! kept sparse, the entries at or below a threshold left out as they are found.

use rayon::prelude::*;
use rustc_hash::FxHashMap;

use super::area::{patch_pair_analytic_estimated, sampled_area_factors, AreaParams};
use super::contour::polygon_area_factor;
use super::occlusion::Occluders;
use super::pair_rule::{PatchRules, Rule};
pub use super::view_factors::{MatrixOptions, MatrixStats, SparseViewFactors, ViewFactorMatrix, DEFAULT_TOLERANCE};
use super::Method;
use crate::geometry::{Aabb, DVec3};
use crate::patch::Patch;
use crate::progress::{Progress, Silent};
use crate::Scene;

/// Key of a pair of polygons up to a common translation.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
struct PairKey {
    shape_from: u32,
    shape_to: u32,
    offset: [i64; 3],
}

/// What a pair of patches needs.
enum PairWork {
    Zero,
    /// In full view of each other, with the key it shares with its translates where outlines repeat.
    Unshaded(Option<PairKey>),
    Direct,
}

/// Computes the matrix between `patches`, whose triangles are those of `scene` at the indices
/// `patch.triangle_indices` (the scene is what shades).
pub fn view_factor_matrix(scene: &Scene, patches: &[Patch], params: &AreaParams) -> ViewFactorMatrix {
    view_factor_matrix_with(scene, patches, params, &Silent).expect("work that is never cancelled ends")
}

/// [`view_factor_matrix`], reporting to `progress` and stopping when it asks
/// ([`crate::Error::Cancelled`]). The sampling methods have one stage, a unit a row; the analytic
/// method one, a unit a pair ([`view_factor_matrix_sparse`] at the default tolerance).
pub fn view_factor_matrix_with(
    scene: &Scene,
    patches: &[Patch],
    params: &AreaParams,
    progress: &dyn Progress,
) -> crate::Result<ViewFactorMatrix> {
    view_factor_matrix_dense(scene, patches, params, &MatrixOptions::default(), progress)
}

/// The dense matrix to `options.tolerance` (the threshold leaves nothing out of a dense matrix),
/// with the estimated error of each row by the analytic method.
pub fn view_factor_matrix_dense(
    scene: &Scene,
    patches: &[Patch],
    params: &AreaParams,
    options: &MatrixOptions,
    progress: &dyn Progress,
) -> crate::Result<ViewFactorMatrix> {
    options.check()?;
    on_centred(scene, patches, |scene, patches| match params.method {
        Method::Analytic => Ok(analytic_blocks(scene, patches, params, options, true, progress)?.dense()),
        _ => sampled_dense(scene, patches, params, progress),
    })
}

/// The matrix as [`SparseViewFactors`], never dense with the analytic method: each pair in full
/// view by the cheapest treatment within `options.tolerance` ([`super::pair_rule`]), each pair
/// something may shade by beam clipping (its error estimated by halving the source's
/// subdivision), the entries at or below `options.threshold` left out as they are found. The
/// sampling methods compute the dense matrix and keep its entries above the threshold.
pub fn view_factor_matrix_sparse(
    scene: &Scene,
    patches: &[Patch],
    params: &AreaParams,
    options: &MatrixOptions,
    progress: &dyn Progress,
) -> crate::Result<SparseViewFactors> {
    options.check()?;
    on_centred(scene, patches, |scene, patches| match params.method {
        Method::Analytic => analytic_sparse(scene, patches, params, options, progress),
        _ => Ok(SparseViewFactors::from_dense(&sampled_dense(scene, patches, params, progress)?, *options)),
    })
}

/// `work` on the scene and its patches moved so that the scene's centre lies at the origin,
/// where the scene lies far from it compared with its size (facets in projected coordinates: the
/// BVH's anchor, [`crate::bvh::Bvh::anchor`], is not zero), else on them as they are. View
/// factors do not change under a translation, and this one is exact: along each axis it moves,
/// every coordinate lies within a thirty-second of the scene's centre, so that its difference
/// from the centre is an `f64` exactly (Sterbenz). Clipping and integrating then work on
/// coordinates of the scene's own size, with the digits that the offset would have taken. The
/// moved copies (the triangles with their BVH, the patches' outlines) are held while `work` runs.
fn on_centred<T>(scene: &Scene, patches: &[Patch], work: impl FnOnce(&Scene, &[Patch]) -> T) -> T {
    let anchor = scene.bvh.anchor();
    if anchor == DVec3::ZERO {
        return work(scene, patches);
    }
    let moved: Vec<Patch> = patches.iter().map(|p| p.moved(-anchor)).collect();
    work(&scene.moved(-anchor), &moved)
}

/// About how many bytes [`view_factor_matrix_sparse`] needs at its peak for `patches` with the
/// analytic method: the pairs that face each other (counted on a sample of pairs) stored once
/// while they are computed and twice in the result, the table of shared pairs where outlines
/// repeat and the Gauss points.
pub fn sparse_matrix_bytes(patches: &[Patch]) -> f64 {
    let n = patches.len();
    if n < 2 {
        return 0.0;
    }
    let pairs = (n * (n - 1) / 2) as f64;
    let facing = |i: usize, j: usize| {
        let (p, q) = (&patches[i], &patches[j]);
        let front = |a: &Patch, b: &Patch| a.polygons.iter().flatten().any(|v| b.normal.dot(*v - b.centroid) > 0.0);
        front(p, q) && front(q, p)
    };
    let mut rng = crate::rng::Pcg32::from_key(n as u64);
    let samples = 20_000.min(n * (n - 1) / 2);
    let mut seen = 0usize;
    for _ in 0..samples {
        let i = rng.next_u32() as usize % n;
        let mut j = rng.next_u32() as usize % (n - 1);
        if j >= i {
            j += 1;
        }
        seen += facing(i, j) as usize;
    }
    let nonzero = pairs * seen as f64 / samples as f64;
    // The table of shared pairs, 4 bytes each, where outlines repeat; the Gauss points of every
    // order (32 bytes each: 91 a quadrilateral, 273 a triangle).
    let shared = if Shapes::repeat(Shapes::of(patches).count, n) { 4.0 * pairs } else { 0.0 };
    let points: usize =
        patches.iter().map(|p| if p.polygons[0].len() == 4 { 91 } else { 273 * p.triangles.len() }).sum();
    nonzero * 36.0 + shared + (points * 32 + CHUNKS * n * 16 + n * 64) as f64
}

fn sampled_dense(
    scene: &Scene,
    patches: &[Patch],
    params: &AreaParams,
    progress: &dyn Progress,
) -> crate::Result<ViewFactorMatrix> {
    let n = patches.len();
    let mut values = vec![0.0; n * n];
    sampled_matrix(scene, patches, params, &mut values, progress)?;
    let areas = patches.iter().map(|p| p.area).collect();
    Ok(ViewFactorMatrix { n, values, areas, stats: MatrixStats::default(), row_errors: None })
}

/// Err(Cancelled) when `progress` asks to stop.
fn go_on(progress: &dyn Progress) -> crate::Result<()> {
    if progress.cancelled() {
        Err(crate::Error::Cancelled)
    } else {
        Ok(())
    }
}

/// The patch of each triangle of `scene`, or `u32::MAX` for triangles in none.
pub(crate) fn patch_of_triangles(scene: &Scene, patches: &[Patch]) -> Vec<u32> {
    let mut patch_of = vec![u32::MAX; scene.len()];
    for (p, patch) in patches.iter().enumerate() {
        for &t in &patch.triangle_indices {
            patch_of[t as usize] = p as u32;
        }
    }
    patch_of
}

fn sampled_matrix(
    scene: &Scene,
    patches: &[Patch],
    params: &AreaParams,
    values: &mut [f64],
    progress: &dyn Progress,
) -> crate::Result<()> {
    let n = patches.len();
    let target_of = patch_of_triangles(scene, patches);
    let m = params.source_subdivision.unwrap_or(1);
    progress.stage("view-factor rows", n as u64);
    values.par_chunks_mut(n.max(1)).enumerate().try_for_each(|(i, row)| {
        go_on(progress)?;
        let patch = &patches[i];
        sampled_area_factors(scene, &patch.triangles, patch.normal, &target_of, params, m, row);
        if patch.area > 0.0 {
            for v in row.iter_mut() {
                *v /= patch.area;
            }
        }
        progress.advance(1);
        Ok(())
    })
}

/// Blocks of rows computed apart, each on one thread, in a fixed number whatever the threads so
/// that every sum is taken in one order.
const CHUNKS: usize = 32;

/// Work items between two looks at `progress`: few enough locks, often enough to stop soon.
const BATCH: usize = 256;

/// Slot of a pair that contributes nothing.
const ZERO_SLOT: u32 = u32::MAX;
/// Slot of a pair evaluated on its own by beam clipping.
const DIRECT_SLOT: u32 = u32::MAX - 1;
/// Slot of a pair in full view without a key (a patch of several outlines).
const UNSHADED_SLOT: u32 = u32::MAX - 2;

/// What one block of rows found: each row's pairs j > i above the threshold (A_i F_ij), and the
/// sums of the estimated errors and of the pairs left out, on the rows' side and on the columns'.
struct Block {
    first: usize,
    starts: Vec<usize>,
    cols: Vec<u32>,
    area_factors: Vec<f64>,
    row_error: Vec<f64>,
    row_dropped: Vec<f64>,
    col_error: Vec<f64>,
    col_dropped: Vec<f64>,
    stats: MatrixStats,
}

/// The pairs of every block of rows, with the patch areas.
struct Blocks {
    blocks: Vec<Block>,
    /// A_i F_ij of the pairs i < j packed by rows (row i from i n − i (i + 1) / 2), for a dense
    /// result (empty otherwise: the blocks' lists hold the pairs).
    packed: Vec<f64>,
    areas: Vec<f64>,
}

impl Blocks {
    fn stats(&self) -> MatrixStats {
        self.blocks.iter().fold(MatrixStats::default(), |a, b| MatrixStats {
            pairs_facing_away: a.pairs_facing_away + b.stats.pairs_facing_away,
            pairs_unshaded: a.pairs_unshaded + b.stats.pairs_unshaded,
            distinct_contours: a.distinct_contours + b.stats.distinct_contours,
            rules: a.rules + b.stats.rules,
            pairs_direct: a.pairs_direct + b.stats.pairs_direct,
        })
    }

    /// The estimated error of each row in A_i F units, the blocks' sums in block order.
    fn errors(&self) -> Vec<f64> {
        let mut error = vec![0.0f64; self.areas.len()];
        for block in &self.blocks {
            for (r, e) in block.row_error.iter().enumerate() {
                error[block.first + r] += e;
            }
            for (j, e) in block.col_error.iter().enumerate() {
                error[j] += e;
            }
        }
        error
    }

    /// Calls `f(i, j, A_i F_ij)` for every pair i < j kept, in row order.
    fn for_each_pair(&self, mut f: impl FnMut(usize, usize, f64)) {
        for block in &self.blocks {
            for (r, w) in block.starts.windows(2).enumerate() {
                for k in w[0]..w[1] {
                    f(block.first + r, block.cols[k] as usize, block.area_factors[k]);
                }
            }
        }
    }

    /// The dense matrix: the packed pairs divided by each row's area on both sides of the
    /// diagonal.
    fn dense(&self) -> ViewFactorMatrix {
        let n = self.areas.len();
        let row_start = |i: usize| i * n - i * (i + 1) / 2;
        let packed = &self.packed;
        let mut values = vec![0.0; n * n];
        let areas = &self.areas;
        values.par_chunks_mut(n.max(1)).enumerate().for_each(|(i, row)| {
            if areas[i] <= 0.0 {
                return;
            }
            for (j, v) in row.iter_mut().enumerate() {
                let a_f = match j.cmp(&i) {
                    std::cmp::Ordering::Less => packed[row_start(j) + (i - j - 1)],
                    std::cmp::Ordering::Greater => packed[row_start(i) + (j - i - 1)],
                    std::cmp::Ordering::Equal => 0.0,
                };
                *v = a_f / areas[i];
            }
        });
        let row_errors = Some(per_area(&self.errors(), areas));
        ViewFactorMatrix { n, values, areas: areas.clone(), stats: self.stats(), row_errors }
    }
}

fn analytic_sparse(
    scene: &Scene,
    patches: &[Patch],
    params: &AreaParams,
    options: &MatrixOptions,
    progress: &dyn Progress,
) -> crate::Result<SparseViewFactors> {
    Ok(analytic_blocks(scene, patches, params, options, false, progress)?.sparse(options))
}

fn analytic_blocks(
    scene: &Scene,
    patches: &[Patch],
    params: &AreaParams,
    options: &MatrixOptions,
    dense: bool,
    progress: &dyn Progress,
) -> crate::Result<Blocks> {
    let n = patches.len();
    let occluders = Occluders::new(scene);
    let Shapes { info, count, size, step } = Shapes::of(patches);
    // Nearest lattice point by a cast, not f64::round (a call into libm on every pair without
    // SSE4.1); halves may go either way, which any rounding of a difference known to an ulp allows.
    let per_step = 1.0 / step;
    let nearest = |x: f64| (x * per_step + 0.5f64.copysign(x)) as i64;
    let quantize = |v: DVec3| [nearest(v.x), nearest(v.y), nearest(v.z)];
    // Pairs are shared only where outlines repeat (walls cut into grids); a mesh of outlines all
    // different (a jittered or organic mesh) has no translates to share.
    let share = Shapes::repeat(count, n);
    let rules = PatchRules::new(patches);
    let eps = 1e-12 * size;

    // Patches on one plane form a class; when there are few classes (walls cut into grids), the
    // side of each class against each other class's plane is decided once for all its pairs.
    let side = |polys: &[Vec<DVec3>], origin: DVec3, normal: DVec3| -> Side {
        let mut any = false;
        let mut all = true;
        for v in polys.iter().flatten() {
            let d = normal.dot(*v - origin);
            any |= d > eps;
            all &= d >= -eps;
        }
        Side { any, all }
    };
    let classes = plane_classes(patches, size);
    let class_sides: Option<(usize, Vec<Side>)> = classes.as_ref().map(|(count, class_of)| {
        let mut members: Vec<Vec<usize>> = vec![Vec::new(); *count];
        for (p, &c) in class_of.iter().enumerate() {
            members[c as usize].push(p);
        }
        let table = (0..count * count)
            .into_par_iter()
            .map(|k| {
                let (a, b) = (k / count, k % count);
                let plane = &patches[members[a][0]];
                members[b].iter().fold(Side { any: false, all: true }, |acc, &q| {
                    let s = side(&patches[q].polygons, plane.polygons[0][0], plane.normal);
                    Side { any: acc.any | s.any, all: acc.all & s.all }
                })
            })
            .collect();
        (*count, table)
    });

    // What pair i < j needs: nothing (they cannot see each other), the treatment of a pair in
    // full view, or a direct evaluation (clipped by each other's planes, several outlines, or
    // possibly shaded).
    let classify = |i: usize, j: usize| -> PairWork {
        let (pi, pj) = (&patches[i], &patches[j]);
        let (j_side, i_side) = match (&class_sides, &classes) {
            (Some((count, table)), Some((_, class_of))) => {
                let (ci, cj) = (class_of[i] as usize, class_of[j] as usize);
                let (j_side, i_side) = (table[ci * count + cj], table[cj * count + ci]);
                // A class partly in front of another plane: decide this pair on its own.
                let j_side =
                    if j_side.any && !j_side.all { side(&pj.polygons, pi.polygons[0][0], pi.normal) } else { j_side };
                let i_side =
                    if i_side.any && !i_side.all { side(&pi.polygons, pj.polygons[0][0], pj.normal) } else { i_side };
                (j_side, i_side)
            }
            _ => (side(&pj.polygons, pi.polygons[0][0], pi.normal), side(&pi.polygons, pj.polygons[0][0], pj.normal)),
        };
        if !j_side.any || !i_side.any {
            return PairWork::Zero;
        }
        if let (Some(si), Some(sj), true, true) = (info[i].shape, info[j].shape, i_side.all, j_side.all) {
            if !occluders.may_block(&pi.polygons[0], pi.normal, &pj.polygons[0], pj.normal) {
                // Quantise the difference, not the corners: a difference of grid points is
                // reproduced to an ulp wherever the pair sits, a rounded corner is not.
                let key = share.then(|| PairKey {
                    shape_from: si,
                    shape_to: sj,
                    offset: quantize(info[j].origin - info[i].origin),
                });
                return PairWork::Unshaded(key);
            }
        }
        PairWork::Direct
    };

    // A pair in full view: (A_i F_ij, its estimated error, whether by contour).
    let tolerance = options.tolerance;
    let unshaded_by = |i: usize, j: usize, (rule, e): (Rule, f64)| -> (f64, f64, bool) {
        let (pi, pj) = (&patches[i], &patches[j]);
        match rule {
            Rule::Gauss(m) => {
                let v = rules.area_factor(i, pi.normal, j, pj.normal, m);
                (v, e * v, false)
            }
            Rule::Contour => {
                let v = polygon_area_factor(&pi.polygons[0], &pj.polygons[0]).max(0.0);
                (v, e * v, true)
            }
        }
    };
    let unshaded = |i: usize, j: usize| unshaded_by(i, j, rules.choose_for(i, j, tolerance));
    // The pairs i < j: row i has n − i − 1. Blocks of rows with about equal numbers of pairs.
    let row_start = |i: usize| i * n - i * (i + 1) / 2;
    let pair_count = row_start(n);
    let blocks = CHUNKS.min(n.max(1));
    let bounds_rows = row_blocks(n, blocks);
    let threshold = options.threshold;
    let areas: Vec<f64> = patches.iter().map(|p| p.area).collect();
    let new_block = |b: usize| {
        let rows = bounds_rows[b + 1] - bounds_rows[b];
        Block {
            first: bounds_rows[b],
            starts: vec![0],
            cols: Vec::new(),
            area_factors: Vec::new(),
            row_error: vec![0.0; rows],
            row_dropped: vec![0.0; rows],
            col_error: vec![0.0; n],
            col_dropped: vec![0.0; n],
            stats: MatrixStats::default(),
        }
    };
    // Records pair (i, j) of the block: A_i F_ij, its estimated error; left out when both its
    // entries are at or below the threshold.
    // For a dense result, A_i F_ij goes to the block's part of one packed upper triangle instead
    // of the block's lists.
    let record = |block: &mut Block, packed: &mut [f64], i: usize, j: usize, a_f: f64, error: f64| {
        let r = i - block.first;
        block.row_error[r] += error;
        block.col_error[j] += error;
        if a_f <= 0.0 {
            return;
        }
        if dense {
            packed[row_start(i) - row_start(block.first) + (j - i - 1)] = a_f;
            return;
        }
        if keeps(a_f, areas[i], threshold) || keeps(a_f, areas[j], threshold) {
            block.cols.push(j as u32);
            block.area_factors.push(a_f);
        } else {
            block.row_dropped[r] += a_f;
            block.col_dropped[j] += a_f;
        }
    };
    let count = |stats: &mut MatrixStats, contour: bool| {
        if contour {
            stats.distinct_contours += 1;
        } else {
            stats.rules += 1;
        }
    };
    // A pair in full view on its own, counted, by the rule chosen for it: (A_i F_ij, its error).
    let in_view = |stats: &mut MatrixStats, i: usize, j: usize, choice: (Rule, f64)| {
        stats.pairs_unshaded += 1;
        let (v, e, contour) = unshaded_by(i, j, choice);
        count(stats, contour);
        (v, e)
    };
    // Evaluates and records pair (i, j) by its slot: facing away, shaded or clipped (beam
    // clipping), in full view on its own, or shared (the value of `shared(slot)`).
    let pair =
        |block: &mut Block, part: &mut [f64], i: usize, j: usize, slot: u32, shared: &dyn Fn(u32) -> (f64, f64)| {
            let (a_f, error) = match slot {
                ZERO_SLOT => {
                    block.stats.pairs_facing_away += 1;
                    return;
                }
                DIRECT_SLOT => {
                    block.stats.pairs_direct += 1;
                    let pj = &patches[j];
                    patch_pair_analytic_estimated(
                        &occluders,
                        &patches[i],
                        pj,
                        &pj.triangle_indices,
                        params.source_subdivision,
                        tolerance,
                        // Entries at or below the threshold are dropped: to the tolerance of it.
                        tolerance * threshold * areas[i].min(areas[j]),
                    )
                }
                UNSHADED_SLOT => in_view(&mut block.stats, i, j, rules.choose_for(i, j, tolerance)),
                local => {
                    block.stats.pairs_unshaded += 1;
                    shared(local)
                }
            };
            record(block, part, i, j, a_f, error);
        };

    // The packed upper triangle of a dense result, cut into the blocks' parts.
    let mut packed = vec![0.0f64; if dense { pair_count } else { 0 }];
    let mut parts: Vec<&mut [f64]> = Vec::with_capacity(blocks);
    let mut rest: &mut [f64] = &mut packed;
    for b in 0..blocks {
        let len = if dense { row_start(bounds_rows[b + 1]) - row_start(bounds_rows[b]) } else { 0 };
        let (head, tail) = rest.split_at_mut(len);
        parts.push(head);
        rest = tail;
    }
    let found: Vec<Block> = if !share {
        // Every pair on its own, as it comes.
        progress.stage("view-factor pairs", pair_count as u64);
        parts
            .into_par_iter()
            .enumerate()
            .map(|(b, part)| -> crate::Result<Block> {
                let mut block = new_block(b);
                let (mut slots, mut visible, mut choices) = (Vec::new(), Vec::new(), Vec::new());
                for i in bounds_rows[b]..bounds_rows[b + 1] {
                    go_on(progress)?;
                    // The row's pairs sorted first, the rules of those in full view chosen
                    // together.
                    slots.clear();
                    visible.clear();
                    for j in i + 1..n {
                        slots.push(match classify(i, j) {
                            PairWork::Zero => ZERO_SLOT,
                            PairWork::Unshaded(_) => {
                                visible.push(j as u32);
                                UNSHADED_SLOT
                            }
                            PairWork::Direct => DIRECT_SLOT,
                        });
                    }
                    rules.choose_row(i, &visible, tolerance, &mut choices);
                    let mut choice = choices.iter();
                    for (j, &slot) in (i + 1..n).zip(&slots) {
                        if slot == UNSHADED_SLOT {
                            let (v, e) =
                                in_view(&mut block.stats, i, j, *choice.next().expect("a rule a pair in view"));
                            record(&mut block, part, i, j, v, e);
                        } else {
                            pair(&mut block, part, i, j, slot, &|_| unreachable!("no shared pairs when streaming"));
                        }
                    }
                    block.starts.push(block.cols.len());
                    progress.advance((n - i - 1) as u64);
                }
                Ok(block)
            })
            .collect::<crate::Result<_>>()?
    } else {
        // Outlines repeat: pass 1 sorts the pairs and gives each distinct key a slot (the first
        // pair with the key, in row order, is its representative); pass 2 evaluates each key
        // once; pass 3 records every pair.
        // Pass 1 runs in one block a thread (each block's keys are merged one after the other:
        // fewer blocks, fewer merges); the representatives are the first pairs in row order
        // whatever the blocks.
        let threads = rayon::current_num_threads().clamp(1, n.max(1));
        let sort_rows = row_blocks(n, threads);
        progress.stage("sorting pairs (rows)", n as u64);
        struct Sorted {
            slots: Vec<u32>,
            local: Vec<(PairKey, (u32, u32))>,
        }
        let sorted: Vec<Sorted> = (0..threads)
            .into_par_iter()
            .map(|b| -> crate::Result<Sorted> {
                let mut map: FxHashMap<PairKey, u32> = FxHashMap::default();
                let mut out = Sorted {
                    slots: Vec::with_capacity(row_start(sort_rows[b + 1]) - row_start(sort_rows[b])),
                    local: Vec::new(),
                };
                for i in sort_rows[b]..sort_rows[b + 1] {
                    go_on(progress)?;
                    for j in i + 1..n {
                        out.slots.push(match classify(i, j) {
                            PairWork::Zero => ZERO_SLOT,
                            PairWork::Unshaded(Some(key)) => *map.entry(key).or_insert_with(|| {
                                out.local.push((key, (i as u32, j as u32)));
                                (out.local.len() - 1) as u32
                            }),
                            PairWork::Unshaded(None) => UNSHADED_SLOT,
                            PairWork::Direct => DIRECT_SLOT,
                        });
                    }
                    progress.advance(1);
                }
                Ok(out)
            })
            .collect::<crate::Result<_>>()?;
        let mut global: FxHashMap<PairKey, u32> = FxHashMap::default();
        let mut representatives: Vec<(u32, u32)> = Vec::new();
        let remaps: Vec<Vec<u32>> = sorted
            .iter()
            .map(|block| {
                block
                    .local
                    .iter()
                    .map(|(k, pair)| {
                        *global.entry(*k).or_insert_with(|| {
                            representatives.push(*pair);
                            (representatives.len() - 1) as u32
                        })
                    })
                    .collect()
            })
            .collect();
        drop(global);
        progress.stage("pairs in full view (distinct)", representatives.len() as u64);
        let evaluated: Vec<(f64, f64, bool)> = representatives
            .par_chunks(BATCH)
            .map(|batch| -> crate::Result<Vec<(f64, f64, bool)>> {
                go_on(progress)?;
                let values = batch.iter().map(|&(i, j)| unshaded(i as usize, j as usize)).collect();
                progress.advance(batch.len() as u64);
                Ok(values)
            })
            .collect::<crate::Result<Vec<_>>>()?
            .concat();
        let mut stats = MatrixStats::default();
        for &(_, _, contour) in &evaluated {
            count(&mut stats, contour);
        }
        progress.stage("every pair, the shaded ones clipped (rows)", n as u64);
        let mut found: Vec<Block> = parts
            .into_par_iter()
            .enumerate()
            .map(|(b, part)| -> crate::Result<Block> {
                let mut block = new_block(b);
                for i in bounds_rows[b]..bounds_rows[b + 1] {
                    go_on(progress)?;
                    // The sorting block of row i, and where its pairs start there.
                    let s = sort_rows.partition_point(|&r| r <= i) - 1;
                    let first = row_start(i) - row_start(sort_rows[s]);
                    let slots = &sorted[s].slots[first..first + (n - i - 1)];
                    let shared = |local: u32| {
                        let (v, e, _) = evaluated[remaps[s][local as usize] as usize];
                        (v, e)
                    };
                    for j in i + 1..n {
                        pair(&mut block, part, i, j, slots[j - i - 1], &shared);
                    }
                    block.starts.push(block.cols.len());
                    progress.advance(1);
                }
                Ok(block)
            })
            .collect::<crate::Result<_>>()?;
        found[0].stats.distinct_contours += stats.distinct_contours;
        found[0].stats.rules += stats.rules;
        found
    };
    Ok(Blocks { blocks: found, areas, packed })
}

impl Blocks {
    /// The compressed rows of both halves, the entries at or below the threshold left out.
    fn sparse(self, options: &MatrixOptions) -> SparseViewFactors {
        let n = self.areas.len();
        let areas = &self.areas;
        // Rows by A_i F_ij: what each keeps, what it loses to the threshold.
        let (indptr, indices, values, kept, mut dropped) = self.rows_in_order(options.threshold);
        let error = self.errors();
        for block in &self.blocks {
            for (r, d) in block.row_dropped.iter().enumerate() {
                dropped[block.first + r] += d;
            }
            for (total, d) in dropped.iter_mut().zip(&block.col_dropped) {
                *total += d;
            }
        }
        let sums: Vec<f64> = kept.iter().zip(&dropped).map(|(k, d)| k + d).collect();
        SparseViewFactors {
            n,
            row_sums: per_area(&sums, areas),
            dropped: per_area(&dropped, areas),
            row_errors: Some(per_area(&error, areas)),
            stats: self.stats(),
            areas: self.areas.clone(),
            indptr,
            indices,
            values,
            options: *options,
        }
    }

    /// The compressed rows in one pass over the pairs in row order: (indptr, indices, values,
    /// kept, dropped), the last two in A_i F units.
    fn rows_in_order(&self, threshold: f64) -> CompressedRows {
        let n = self.areas.len();
        let areas = &self.areas;
        let keeps = |a_f: f64, area: f64| keeps(a_f, area, threshold);
        let mut count = vec![0usize; n];
        self.for_each_pair(|i, j, a_f| {
            count[i] += keeps(a_f, areas[i]) as usize;
            count[j] += keeps(a_f, areas[j]) as usize;
        });
        let mut indptr = Vec::with_capacity(n + 1);
        indptr.push(0usize);
        for c in &count {
            indptr.push(indptr.last().copied().unwrap_or(0) + c);
        }
        let nnz = indptr[n];
        let mut indices = vec![0u32; nnz];
        let mut values = vec![0.0f64; nnz];
        let mut next: Vec<usize> = indptr[..n].to_vec();
        let mut kept = vec![0.0f64; n];
        let mut dropped = vec![0.0f64; n];
        // Row i's entries from earlier rows (columns below i) come in row order, then its own
        // (columns above i), so columns ascend.
        self.for_each_pair(|i, j, a_f| {
            for (row, col) in [(i, j), (j, i)] {
                if keeps(a_f, areas[row]) {
                    indices[next[row]] = col as u32;
                    values[next[row]] = a_f / areas[row];
                    next[row] += 1;
                    kept[row] += a_f;
                } else {
                    dropped[row] += a_f;
                }
            }
        });
        (indptr, indices, values, kept, dropped)
    }
}

/// Whether an entry F = `a_f` / `area` (from A_i F_ij) is kept above `threshold`.
fn keeps(a_f: f64, area: f64, threshold: f64) -> bool {
    area > 0.0 && a_f / area > threshold
}

/// Each row's `v` (in A_i F units) per its area, 0 for patches without area.
fn per_area(v: &[f64], areas: &[f64]) -> Vec<f64> {
    v.iter().zip(areas).map(|(x, &a)| if a > 0.0 { x / a } else { 0.0 }).collect()
}

/// Compressed rows: indptr, indices, values, and per row the A_i F kept and left out.
type CompressedRows = (Vec<usize>, Vec<u32>, Vec<f64>, Vec<f64>, Vec<f64>);

/// The first row of each of `blocks` blocks of rows with about equal numbers of pairs i < j (row
/// i has n − i − 1), and n at the end.
fn row_blocks(n: usize, blocks: usize) -> Vec<usize> {
    let row_start = |i: usize| i * n - i * (i + 1) / 2;
    let pair_count = row_start(n);
    let mut bounds = vec![0usize];
    for b in 1..blocks {
        let target = pair_count * b / blocks;
        let row = (bounds[b - 1]..n).find(|&i| row_start(i) >= target).unwrap_or(n);
        bounds.push(row);
    }
    bounds.push(n);
    bounds
}

/// The outlines of the patches up to a translation, on a lattice of the scene's size.
struct Shapes {
    info: Vec<PatchInfo>,
    /// Distinct outlines.
    count: usize,
    /// The scene's extent (plus coordinate rounding), m: keys and tolerances follow it, not the
    /// scene's distance from the origin.
    size: f64,
    /// The lattice's step, m: far below any meaningful difference of geometry.
    step: f64,
}

impl Shapes {
    /// Interns the outline of every single-loop patch relative to its first corner.
    fn of(patches: &[Patch]) -> Shapes {
        let bounds = Aabb::from_points(patches.iter().flat_map(|p| p.triangles.iter().flatten().copied()));
        let size = crate::geometry::length_tolerance(&bounds, 1.0);
        let step = size.max(f64::MIN_POSITIVE) * 2f64.powi(-36);
        let quantize =
            |v: DVec3| [(v.x / step).round() as i64, (v.y / step).round() as i64, (v.z / step).round() as i64];
        let mut shapes: FxHashMap<Vec<[i64; 3]>, u32> = FxHashMap::default();
        let info = patches
            .iter()
            .map(|p| {
                let poly = &p.polygons[0];
                let shape = (p.polygons.len() == 1).then(|| {
                    let key: Vec<[i64; 3]> = poly.iter().map(|&v| quantize(v - poly[0])).collect();
                    let next = shapes.len() as u32;
                    *shapes.entry(key).or_insert(next)
                });
                PatchInfo { shape, origin: poly[0] }
            })
            .collect();
        Shapes { info, count: shapes.len(), size, step }
    }

    /// Whether `count` distinct outlines among `n` patches repeat enough to share pairs (at most
    /// a quarter as many outlines as patches).
    fn repeat(count: usize, n: usize) -> bool {
        count > 0 && count * 4 <= n
    }
}

/// What the analytic method needs of each patch, precomputed.
struct PatchInfo {
    /// Shape id of the single outline, if the patch has one.
    shape: Option<u32>,
    /// First corner of the outline, m.
    origin: DVec3,
}

/// Where a set of points lies against a plane: some strictly in front, all weakly in front.
#[derive(Clone, Copy, Debug)]
struct Side {
    any: bool,
    all: bool,
}

/// Most plane classes for which the class-by-class table is kept.
const MAX_PLANE_CLASSES: usize = 1024;

/// Groups patches by plane (unit normal and offset on a fine lattice): the number of classes and
/// each patch's class, or `None` when there are more than [`MAX_PLANE_CLASSES`].
fn plane_classes(patches: &[Patch], size: f64) -> Option<(usize, Vec<u32>)> {
    let step = size * 1e-10;
    let mut ids: FxHashMap<[i64; 4], u32> = FxHashMap::default();
    let mut class_of = Vec::with_capacity(patches.len());
    for p in patches {
        if !p.planar || p.polygons.len() != 1 {
            return None;
        }
        let n = p.normal;
        let d = n.dot(p.polygons[0][0]);
        let key = [
            (n.x * 1e10).round() as i64,
            (n.y * 1e10).round() as i64,
            (n.z * 1e10).round() as i64,
            (d / step).round() as i64,
        ];
        let next = ids.len() as u32;
        class_of.push(*ids.entry(key).or_insert(next));
        if ids.len() > MAX_PLANE_CLASSES {
            return None;
        }
    }
    Some((ids.len(), class_of))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formfactor::test_scenes::inward_cube;
    use crate::patch::{patches as patches_of, subdivide};
    use crate::Mesh;

    #[test]
    fn closed_cube_rows_sum_to_one_and_reciprocity_holds() {
        let mesh = subdivide(&inward_cube(), 0.25).unwrap();
        let patches = patches_of(&mesh);
        assert_eq!(patches.len(), 96);
        let scene = Scene::new(&[&mesh]);
        let m = view_factor_matrix(&scene, &patches, &AreaParams::default());
        for (i, s) in m.row_sums().iter().enumerate() {
            assert!((s - 1.0).abs() < 1e-9, "row {i} sums to {s}");
        }
        // 6 faces of 16 cells: 6 · C(16, 2) coplanar pairs; the rest in full view, with distinct
        // offsets (2·4 − 1)² for each of 3 opposite face pairs and (2·4 − 1)·4² for each of 12
        // adjacent ones.
        assert_eq!(m.stats.pairs_facing_away, 6 * 120);
        assert_eq!(m.stats.pairs_unshaded, 96 * 95 / 2 - 720);
        assert_eq!(m.stats.distinct_contours + m.stats.rules, 3 * 49 + 12 * 7 * 16);
        assert_eq!(m.stats.pairs_direct, 0);
    }

    /// A closed unit cube (about the origin) of `cells` × `cells` quadrilaterals a face facing inward, every vertex
    /// inside a face moved in its plane by up to a quarter of a cell (as real meshes are: no two
    /// patches alike).
    fn jittered_cube(cells: usize) -> Mesh {
        let mut mesh = crate::primitives::box_mesh(DVec3::ONE, [cells; 3], crate::primitives::Facing::Inward).unwrap();
        let mut rng = crate::rng::Pcg32::from_key(11);
        let h = 1.0 / cells as f64;
        for v in &mut mesh.vertices {
            // The box spans −½ to ½.
            let on_side: Vec<bool> = (0..3).map(|k| (v[k].abs() - 0.5).abs() < 1e-12).collect();
            if on_side.iter().filter(|&&b| b).count() == 1 {
                for k in 0..3 {
                    if !on_side[k] {
                        v[k] += (rng.next_f64() - 0.5) * 0.5 * h;
                    }
                }
            }
        }
        mesh
    }

    #[test]
    fn each_tolerance_holds_entry_by_entry_and_the_row_estimates_cover_the_rows() {
        let mesh = jittered_cube(6);
        let list = patches_of(&mesh);
        let scene = Scene::new(&[&mesh]);
        let params = AreaParams::default();
        let at = |tolerance: f64| {
            let options = MatrixOptions { tolerance, ..Default::default() };
            view_factor_matrix_sparse(&scene, &list, &params, &options, &Silent).unwrap()
        };
        let reference = at(1e-12);
        for s in &reference.row_sums {
            assert!((s - 1.0).abs() < 1e-11, "{s}");
        }
        for tolerance in [1e-3, 1e-4, 1e-6, 1e-9] {
            let m = at(tolerance);
            assert_eq!(m.indices, reference.indices);
            let mut worst: f64 = 0.0;
            for (v, r) in m.values.iter().zip(&reference.values) {
                worst = worst.max((v - r).abs() / r);
            }
            assert!(worst <= tolerance, "tolerance {tolerance}: an entry is off by {worst:.2e}");
            let errors = m.row_errors.as_ref().unwrap();
            for (i, &estimate) in errors.iter().enumerate() {
                let actual = (m.row_sums[i] - reference.row_sums[i]).abs();
                assert!(actual <= estimate + 1e-14, "tolerance {tolerance}, row {i}: {actual:.2e} > {estimate:.2e}");
                assert!(estimate <= tolerance * m.row_sums[i], "row {i}: estimate {estimate:.2e}");
            }
            assert!(m.reciprocity_error() < 1e-15, "{}", m.reciprocity_error());
        }
        // Looser is cheaper: fewer contour integrals.
        let loose = at(1e-3).stats;
        assert!(loose.rules > 0 && loose.distinct_contours * 2 < reference.stats.distinct_contours, "{loose:?}");
    }

    /// Two squares a unit apart facing each other, cut by a wall touching both along a line
    /// (off their middles, and off any line the cells of the quadrature have): each side of one
    /// sees only the side of the other beyond the wall's foot, so the shaded pair is exactly
    /// the sum of the two pairs of sides in full view (contour integrals).
    #[test]
    fn a_shaded_pair_meets_the_tolerance_and_its_estimate_covers_its_error() {
        use crate::formfactor::contour::polygon_area_factor;
        use crate::formfactor::test_scenes::mesh_of;
        let v = DVec3::new;
        let (source, target) = (0usize, 1usize);
        let w = 0.3;
        let mesh = mesh_of(&[
            vec![v(-1.0, -1.0, 0.0), v(1.0, -1.0, 0.0), v(1.0, 1.0, 0.0), v(-1.0, 1.0, 0.0)],
            vec![v(-1.0, -1.0, 1.0), v(-1.0, 1.0, 1.0), v(1.0, 1.0, 1.0), v(1.0, -1.0, 1.0)],
            vec![v(w, -1.5, 0.0), v(w, 1.5, 0.0), v(w, 1.5, 1.0), v(w, -1.5, 1.0)],
        ]);
        let side = |x0: f64, x1: f64| {
            polygon_area_factor(
                &[v(x0, -1.0, 0.0), v(x1, -1.0, 0.0), v(x1, 1.0, 0.0), v(x0, 1.0, 0.0)],
                &[v(x0, -1.0, 1.0), v(x0, 1.0, 1.0), v(x1, 1.0, 1.0), v(x1, -1.0, 1.0)],
            )
        };
        let exact = (side(-1.0, w) + side(w, 1.0)) / 4.0;
        let list = patches_of(&mesh);
        let scene = Scene::new(&[&mesh]);
        let mut previous = f64::INFINITY;
        for tolerance in [1e-2, 1e-4, 1e-8] {
            let options = MatrixOptions { tolerance, ..Default::default() };
            let m = view_factor_matrix_sparse(&scene, &list, &AreaParams::default(), &options, &Silent).unwrap();
            assert_eq!(m.stats.pairs_direct, 3, "{:?}", m.stats);
            let row = m.indptr[source]..m.indptr[source + 1];
            let k = row.clone().find(|&k| m.indices[k] as usize == target).expect("an entry");
            let error = (m.values[k] - exact).abs();
            let estimate = m.row_errors.as_ref().unwrap()[source];
            assert!(error <= tolerance * exact, "tolerance {tolerance}: {:.6} against {exact:.6}", m.values[k]);
            assert!(error <= estimate, "tolerance {tolerance}: error {error:.2e}, estimate {estimate:.2e}");
            assert!(estimate <= previous, "tolerance {tolerance}: estimate {estimate:.2e}");
            previous = estimate;
        }
    }

    #[test]
    fn the_threshold_leaves_out_small_entries_and_says_how_much() {
        let mesh = jittered_cube(4);
        let list = patches_of(&mesh);
        let scene = Scene::new(&[&mesh]);
        let all = view_factor_matrix_sparse(&scene, &list, &AreaParams::default(), &MatrixOptions::default(), &Silent)
            .unwrap();
        let options = MatrixOptions { threshold: 2e-3, ..Default::default() };
        let some = view_factor_matrix_sparse(&scene, &list, &AreaParams::default(), &options, &Silent).unwrap();
        assert!(some.nnz() < all.nnz() && some.nnz() > 0);
        assert!(some.values.iter().all(|&v| v > 2e-3));
        for i in 0..all.n {
            let (_, vals) = some.row(i);
            let kept: f64 = vals.iter().sum();
            assert!((kept + some.dropped[i] - some.row_sums[i]).abs() < 1e-14);
            assert!((some.row_sums[i] - all.row_sums[i]).abs() < 1e-14);
            let (_, full) = all.row(i);
            let small: f64 = full.iter().filter(|&&v| v <= 2e-3).sum();
            assert!((some.dropped[i] - small).abs() < 1e-14, "row {i}: {} vs {small}", some.dropped[i]);
        }
        let dense = view_factor_matrix(&scene, &list, &AreaParams::default());
        assert_eq!(all.to_dense().values, dense.values);
    }

    #[test]
    fn whole_faces_of_a_cube_match_the_catalogue() {
        let mesh = subdivide(&inward_cube(), 0.5).unwrap();
        let patches = patches_of(&mesh);
        let scene = Scene::new(&[&mesh]);
        let m = view_factor_matrix(&scene, &patches, &AreaParams::default());
        // Group the 4 patches of each face (consecutive in the subdivided mesh).
        let group: Vec<u32> = (0..patches.len() as u32).map(|p| p / 4).collect();
        let f = m.grouped(&group, 6);
        // Face 0 (z = 0) and face 1 (z = 1) are opposite; face 2 (y = 0) is adjacent.
        assert!((f.get(0, 1) - 0.199_824_9).abs() < 1e-6, "{}", f.get(0, 1));
        assert!((f.get(0, 2) - 0.200_043_8).abs() < 1e-6, "{}", f.get(0, 2));
        assert_eq!(f.get(0, 0), 0.0);
    }

    /// Records the stages announced and the units done in each.
    #[derive(Default)]
    struct Stages {
        seen: std::sync::Mutex<Vec<(String, u64, u64)>>,
        cancel_after: Option<u64>,
    }

    impl Progress for Stages {
        fn stage(&self, name: &str, total: u64) {
            self.seen.lock().unwrap().push((name.to_string(), total, 0));
        }
        fn advance(&self, done: u64) {
            self.seen.lock().unwrap().last_mut().unwrap().2 += done;
        }
        fn cancelled(&self) -> bool {
            let seen = self.seen.lock().unwrap();
            self.cancel_after.is_some_and(|after| seen.iter().map(|s| s.2).sum::<u64>() >= after)
        }
    }

    #[test]
    fn every_stage_counts_up_to_its_total_and_the_work_stops_when_asked() {
        let mesh = subdivide(&inward_cube(), 0.5).unwrap();
        let patches = patches_of(&mesh);
        let n = patches.len() as u64;
        let scene = Scene::new(&[&mesh]);
        let analytic = Stages::default();
        let m = view_factor_matrix_with(&scene, &patches, &AreaParams::default(), &analytic).unwrap();
        let seen = analytic.seen.lock().unwrap().clone();
        // A cube's cells repeat: sorting the pairs, the distinct ones, then every pair.
        assert_eq!(seen.len(), 3, "{seen:?}");
        assert_eq!((seen[0].1, seen[2].1), (n, n));
        assert_eq!(seen[1].1 as usize, m.stats.distinct_contours + m.stats.rules);
        assert!(seen.iter().all(|(name, total, done)| total == done && !name.is_empty()), "{seen:?}");
        // Cells all different: one stage, a unit a pair.
        let jittered = jittered_cube(3);
        let cells = patches_of(&jittered);
        let stream = Stages::default();
        let js = Scene::new(&[&jittered]);
        let m = view_factor_matrix_with(&js, &cells, &AreaParams::default(), &stream).unwrap();
        let k = cells.len() as u64;
        let st = m.stats;
        assert_eq!(
            stream.seen.lock().unwrap().clone(),
            vec![("view-factor pairs".to_string(), k * (k - 1) / 2, k * (k - 1) / 2)]
        );
        assert_eq!((k * (k - 1) / 2) as usize, st.pairs_facing_away + st.pairs_unshaded + st.pairs_direct);
        let sampled = Stages::default();
        let params = AreaParams { method: Method::Hemisphere, ..Default::default() };
        view_factor_matrix_with(&scene, &patches, &params, &sampled).unwrap();
        assert_eq!(sampled.seen.lock().unwrap().clone(), vec![("view-factor rows".to_string(), n, n)]);
        for params in [AreaParams::default(), params] {
            let stop = Stages { cancel_after: Some(2), ..Default::default() };
            let stopped = view_factor_matrix_with(&scene, &patches, &params, &stop);
            assert!(matches!(stopped, Err(crate::Error::Cancelled)), "{}", params.method);
        }
    }
}
