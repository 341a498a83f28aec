//! The view-factor matrix between all patches of a scene, F_ij (row i: from patch i), with
//! reciprocity A_i F_ij = A_j F_ji built in and row sums Σ_j F_ij = 1 in closed enclosures.
//!
//! By the analytic method each pair of patches that see each other whole gets the exact contour
//! integral. Pairs whose geometry repeats up to a translation (the cells of a regular grid) are
//! computed once: patch outlines and their relative offsets are keyed on a fine lattice, and
//! pairs with the same key share one evaluation.

use rayon::prelude::*;
use rustc_hash::FxHashMap;

use super::area::{patch_pair_analytic, sampled_area_factors, AreaParams};
use super::contour::polygon_area_factor;
use super::occlusion::Occluders;
use super::Method;
use crate::geometry::{Aabb, DVec3};
use crate::patch::Patch;
use crate::progress::{Progress, Silent};
use crate::Scene;

/// A dense view-factor matrix with the patch areas.
#[derive(Clone, Debug)]
pub struct ViewFactorMatrix {
    /// Number of patches.
    pub n: usize,
    /// F_ij in row-major order (row i is from patch i), dimensionless.
    pub values: Vec<f64>,
    /// Patch areas, m².
    pub areas: Vec<f64>,
    /// How the pairs were computed.
    pub stats: MatrixStats,
}

/// How the pairs of a matrix were computed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct MatrixStats {
    /// Unordered pairs that cannot see each other (coplanar, or behind each other's planes).
    pub pairs_facing_away: usize,
    /// Pairs in full view of each other, by the contour integral.
    pub pairs_unshaded: usize,
    /// Distinct contour integrals among those (pairs equal up to a translation share one).
    pub distinct_contours: usize,
    /// Pairs clipped by each other's planes or possibly shaded, integrated on their own.
    pub pairs_direct: usize,
}

impl ViewFactorMatrix {
    /// F_ij.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.values[i * self.n + j]
    }
    /// Row i.
    pub fn row(&self, i: usize) -> &[f64] {
        &self.values[i * self.n..(i + 1) * self.n]
    }
    /// Σ_j F_ij for each row.
    pub fn row_sums(&self) -> Vec<f64> {
        (0..self.n).map(|i| self.row(i).iter().sum()).collect()
    }
    /// The largest |A_i F_ij − A_j F_ji| / max(A_i F_ij, A_j F_ji) over all pairs.
    pub fn reciprocity_error(&self) -> f64 {
        let mut worst: f64 = 0.0;
        for i in 0..self.n {
            for j in i + 1..self.n {
                let a = self.areas[i] * self.get(i, j);
                let b = self.areas[j] * self.get(j, i);
                let m = a.abs().max(b.abs());
                if m > 0.0 {
                    worst = worst.max((a - b).abs() / m);
                }
            }
        }
        worst
    }
    /// Groups patches: F_IJ = Σ_{i∈I, j∈J} A_i F_ij / A_I, with `group[i]` the group of patch i.
    pub fn grouped(&self, group: &[u32], groups: usize) -> ViewFactorMatrix {
        let mut area = vec![0.0; groups];
        let mut sum = vec![0.0; groups * groups];
        for i in 0..self.n {
            let gi = group[i] as usize;
            area[gi] += self.areas[i];
            for j in 0..self.n {
                sum[gi * groups + group[j] as usize] += self.areas[i] * self.get(i, j);
            }
        }
        for gi in 0..groups {
            for gj in 0..groups {
                if area[gi] > 0.0 {
                    sum[gi * groups + gj] /= area[gi];
                }
            }
        }
        ViewFactorMatrix { n: groups, values: sum, areas: area, stats: self.stats }
    }
}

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
    Keyed(PairKey),
    Direct,
}

/// Computes the matrix between `patches`, whose triangles are those of `scene` at the indices
/// `patch.triangle_indices` (the scene is what shades).
pub fn view_factor_matrix(scene: &Scene, patches: &[Patch], params: &AreaParams) -> ViewFactorMatrix {
    view_factor_matrix_with(scene, patches, params, &Silent).expect("work that is never cancelled ends")
}

/// [`view_factor_matrix`], reporting to `progress` and stopping when it asks
/// ([`crate::Error::Cancelled`]). The sampling methods have one stage, a unit a row; the analytic
/// method three: sorting the pairs (a unit a row), the distinct contour integrals between pairs in
/// full view, and the pairs something may shade (a unit a pair each).
pub fn view_factor_matrix_with(
    scene: &Scene,
    patches: &[Patch],
    params: &AreaParams,
    progress: &dyn Progress,
) -> crate::Result<ViewFactorMatrix> {
    let n = patches.len();
    let areas: Vec<f64> = patches.iter().map(|p| p.area).collect();
    let mut values = vec![0.0; n * n];
    let stats = match params.method {
        Method::Analytic => analytic_matrix(scene, patches, params, &mut values, progress)?,
        _ => {
            sampled_matrix(scene, patches, params, &mut values, progress)?;
            MatrixStats::default()
        }
    };
    Ok(ViewFactorMatrix { n, values, areas, stats })
}

/// Work items between two looks at `progress`: few enough locks, often enough to stop soon.
const BATCH: usize = 256;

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

/// What the analytic method needs of each patch, precomputed.
struct PatchInfo {
    /// Shape id of the single outline, if the patch has one.
    shape: Option<u32>,
    /// First corner of the outline, m.
    origin: DVec3,
}

fn analytic_matrix(
    scene: &Scene,
    patches: &[Patch],
    params: &AreaParams,
    values: &mut [f64],
    progress: &dyn Progress,
) -> crate::Result<MatrixStats> {
    let n = patches.len();
    let occluders = Occluders::new(scene);
    let bounds = Aabb::from_points(patches.iter().flat_map(|p| p.triangles.iter().flatten().copied()));
    // Keys and tolerances follow the scene's extent (plus coordinate rounding), not its
    // distance from the origin.
    let size = crate::geometry::length_tolerance(&bounds, 1.0);
    // Lattice step for keys: far below any meaningful difference of geometry.
    let step = size.max(f64::MIN_POSITIVE) * 2f64.powi(-36);
    let quantize = |v: DVec3| [(v.x / step).round() as i64, (v.y / step).round() as i64, (v.z / step).round() as i64];

    // Intern the outline of every single-loop patch relative to its first corner.
    let mut shapes: FxHashMap<Vec<[i64; 3]>, u32> = FxHashMap::default();
    let info: Vec<PatchInfo> = patches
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

    // What pair i < j needs: nothing (they cannot see each other), a keyed contour, or a direct
    // evaluation (clipped by each other's planes, several outlines, or possibly shaded).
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
                let offset = quantize(info[j].origin - info[i].origin);
                return PairWork::Keyed(PairKey { shape_from: si, shape_to: sj, offset });
            }
        }
        PairWork::Direct
    };

    // The pairs i < j in a packed upper triangle: row i starts at i n − i (i + 1) / 2.
    let row_start = |i: usize| i * n - i * (i + 1) / 2;
    let pair_count = row_start(n);
    // Contiguous blocks of rows with about equal numbers of pairs, one a thread.
    let blocks = rayon::current_num_threads().max(1);
    let mut bounds_rows = vec![0usize];
    for b in 1..blocks {
        let target = pair_count * b / blocks;
        let row = (bounds_rows[b - 1]..n).find(|&i| row_start(i) >= target).unwrap_or(n);
        bounds_rows.push(row);
    }
    bounds_rows.push(n);

    // Pass 1, per block: classify each pair; give each distinct key a local slot; list direct pairs.
    progress.stage("sorting pairs (rows)", n as u64);
    let mut slots = vec![ZERO_SLOT; pair_count];
    let mut chunks: Vec<&mut [u32]> = Vec::with_capacity(blocks);
    let mut rest: &mut [u32] = &mut slots;
    for b in 0..blocks {
        let len = row_start(bounds_rows[b + 1]) - row_start(bounds_rows[b]);
        let (head, tail) = rest.split_at_mut(len);
        chunks.push(head);
        rest = tail;
    }
    struct BlockKeys {
        local: Vec<(PairKey, (u32, u32))>,
        direct: Vec<(u32, u32)>,
        keyed_pairs: usize,
    }
    let found: Vec<BlockKeys> = chunks
        .into_par_iter()
        .enumerate()
        .map(|(b, chunk)| -> crate::Result<BlockKeys> {
            let mut map: FxHashMap<PairKey, u32> = FxHashMap::default();
            let mut local = Vec::new();
            let mut direct = Vec::new();
            let mut keyed_pairs = 0;
            let first = row_start(bounds_rows[b]);
            for i in bounds_rows[b]..bounds_rows[b + 1] {
                go_on(progress)?;
                for j in i + 1..n {
                    let at = row_start(i) + (j - i - 1) - first;
                    chunk[at] = match classify(i, j) {
                        PairWork::Keyed(k) => {
                            keyed_pairs += 1;
                            *map.entry(k).or_insert_with(|| {
                                local.push((k, (i as u32, j as u32)));
                                (local.len() - 1) as u32
                            })
                        }
                        PairWork::Direct => {
                            direct.push((i as u32, j as u32));
                            DIRECT_SLOT
                        }
                        PairWork::Zero => ZERO_SLOT,
                    };
                }
                progress.advance(1);
            }
            Ok(BlockKeys { local, direct, keyed_pairs })
        })
        .collect::<crate::Result<_>>()?;

    // Merge the blocks' keys into global slots.
    let mut global: FxHashMap<PairKey, u32> = FxHashMap::default();
    let mut representatives: Vec<(u32, u32)> = Vec::new();
    let remaps: Vec<Vec<u32>> = found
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

    // Pass 2: each distinct key once, and each direct pair.
    progress.stage("contour integrals (pairs in full view)", representatives.len() as u64);
    let keyed_values: Vec<f64> = representatives
        .par_chunks(BATCH)
        .map(|batch| -> crate::Result<Vec<f64>> {
            go_on(progress)?;
            let area_factor = |&(i, j): &(u32, u32)| {
                polygon_area_factor(&patches[i as usize].polygons[0], &patches[j as usize].polygons[0]).max(0.0)
            };
            let values = batch.iter().map(area_factor).collect();
            progress.advance(batch.len() as u64);
            Ok(values)
        })
        .collect::<crate::Result<Vec<_>>>()?
        .concat();
    let direct: Vec<(u32, u32)> = found.iter().flat_map(|b| b.direct.iter().copied()).collect();
    progress.stage("shaded or clipped pairs", direct.len() as u64);
    let direct_values: FxHashMap<(u32, u32), f64> = direct
        .par_iter()
        .map(|&(i, j)| -> crate::Result<((u32, u32), f64)> {
            go_on(progress)?;
            let pj = &patches[j as usize];
            let a_f = patch_pair_analytic(
                &occluders,
                &patches[i as usize],
                pj,
                &pj.triangle_indices,
                params.source_subdivision,
            );
            progress.advance(1);
            Ok(((i, j), a_f))
        })
        .collect::<crate::Result<Vec<_>>>()?
        .into_iter()
        .collect();

    // Pass 3: A_i F_ij of every pair i < j, packed, block by block.
    let mut area_factors = vec![0.0f64; pair_count];
    let mut out_chunks: Vec<&mut [f64]> = Vec::with_capacity(blocks);
    let mut rest: &mut [f64] = &mut area_factors;
    for b in 0..blocks {
        let (head, tail) = rest.split_at_mut(row_start(bounds_rows[b + 1]) - row_start(bounds_rows[b]));
        out_chunks.push(head);
        rest = tail;
    }
    out_chunks.into_par_iter().enumerate().for_each(|(b, out)| {
        let first = row_start(bounds_rows[b]);
        let remap = &remaps[b];
        for i in bounds_rows[b]..bounds_rows[b + 1] {
            let row = row_start(i) - first;
            for j in i + 1..n {
                let at = row + (j - i - 1);
                out[at] = match slots[first + at] {
                    ZERO_SLOT => 0.0,
                    DIRECT_SLOT => direct_values[&(i as u32, j as u32)],
                    local => keyed_values[remap[local as usize] as usize],
                };
            }
        }
    });
    // Pass 4: F_ij = A_i F_ij / A_i on both sides of the diagonal (reciprocity by construction).
    values.par_chunks_mut(n).enumerate().for_each(|(i, row)| {
        let area = patches[i].area;
        if area <= 0.0 {
            return;
        }
        for (j, v) in row.iter_mut().enumerate() {
            let area_factor = match j.cmp(&i) {
                std::cmp::Ordering::Less => area_factors[row_start(j) + (i - j - 1)],
                std::cmp::Ordering::Greater => area_factors[row_start(i) + (j - i - 1)],
                std::cmp::Ordering::Equal => 0.0,
            };
            *v = area_factor / area;
        }
    });
    let pairs_unshaded = found.iter().map(|b| b.keyed_pairs).sum();
    Ok(MatrixStats {
        pairs_facing_away: pair_count - pairs_unshaded - direct.len(),
        pairs_unshaded,
        distinct_contours: representatives.len(),
        pairs_direct: direct.len(),
    })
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

/// Slot of a pair that contributes nothing.
const ZERO_SLOT: u32 = u32::MAX;
/// Slot of a pair evaluated on its own.
const DIRECT_SLOT: u32 = u32::MAX - 1;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formfactor::test_scenes::inward_cube;
    use crate::patch::{patches as patches_of, subdivide};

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
        assert_eq!(m.stats.distinct_contours, 3 * 49 + 12 * 7 * 16);
        assert_eq!(m.stats.pairs_direct, 0);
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
        assert_eq!(seen.len(), 3, "{seen:?}");
        assert_eq!(seen[0].1, n);
        assert_eq!(seen[1].1, m.stats.distinct_contours as u64);
        assert_eq!(seen[2].1, m.stats.pairs_direct as u64);
        assert!(seen.iter().all(|(name, total, done)| total == done && !name.is_empty()), "{seen:?}");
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
