//! Form factors between finite areas: F_ij = (1/A_i) ∫_{A_i} ∫_{A_j} cosθ_i cosθ_j V / (π r²) dA_j dA_i.
//!
//! The analytic method gives each pair of polygons that see each other whole the exact contour
//! integral; a pair that some triangle may shade is integrated over the source with the exact
//! visible part of the target at each point (beam clipping and Lambert's formula). The sampling
//! methods place quadrature points over the source and call the point method at each: a hemicube
//! at one centroid gives the point factor, not the area factor.

use rayon::prelude::*;

use super::analytic::{clip_polygon, lambert_polygon, polygon_area, VisibleRegion};
use super::contour::polygon_area_factor;
use super::methods::point_method;
use super::occlusion::Occluders;
use super::point::PointMethodParams;
use super::quadrature::{for_each_sub_triangle, for_each_triangle_point, quarters, triangle_rule};
use super::Method;
use crate::geometry::{Aabb, DVec3};
use crate::patch::Patch;
use crate::progress::{Progress, Silent};
use crate::Scene;

/// Parameters of an area-to-area computation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AreaParams {
    pub method: Method,
    /// Resolution, rays and seed of the sampling methods.
    pub point: PointMethodParams,
    /// Subdivision of each source triangle for quadrature (k² sub-triangles, 7 points each);
    /// `None` chooses from the size of the source relative to its distance to the target.
    pub source_subdivision: Option<usize>,
}

impl Default for AreaParams {
    fn default() -> Self {
        AreaParams { method: Method::Analytic, point: PointMethodParams::default(), source_subdivision: None }
    }
}

/// The front part of polygon `poly` as seen from plane (origin, normal), or `None` if empty.
fn front_part(poly: &[DVec3], origin: DVec3, normal: DVec3) -> Option<Vec<DVec3>> {
    if poly.iter().all(|p| normal.dot(*p - origin) >= 0.0) {
        return Some(poly.to_vec());
    }
    let mut out = Vec::new();
    clip_polygon(poly, origin, normal, &mut out);
    (out.len() >= 3 && polygon_area(&out) > 0.0).then_some(out)
}

/// Subdivision level for quadrature over a source of size `size` at distance `distance`.
fn auto_subdivision(size: f64, distance: f64) -> usize {
    if distance <= 0.0 {
        return 12;
    }
    ((2.0 * size / distance).ceil() as usize).clamp(1, 12)
}

/// A size of a triangle for quadrature: √(2 × area), the leg of the right isosceles triangle of
/// the same area. A sliver (a sector of a fan) is sampled by its area, not its length: the rule is
/// exact to degree 5 whatever the shape.
fn quadrature_size(tri: &[DVec3; 3]) -> f64 {
    (2.0 * 0.5 * (tri[1] - tri[0]).cross(tri[2] - tri[0]).length()).sqrt()
}

fn diameter(poly: &[DVec3]) -> f64 {
    let mut d: f64 = 0.0;
    for a in poly {
        for b in poly {
            d = d.max((*a - *b).length_squared());
        }
    }
    d.sqrt()
}

fn polygon_distance(p: &[DVec3], q: &[DVec3]) -> f64 {
    // A cheap lower-bound-ish measure: the smallest corner-to-corner distance.
    let mut d = f64::INFINITY;
    for a in p {
        for b in q {
            d = d.min((*a - *b).length());
        }
    }
    d
}

/// One side of a polygon pair: a planar outline, its unit normal and its triangles (convex
/// pieces, with their scene indices where they are the target).
#[derive(Clone, Copy)]
pub struct PolygonSide<'a> {
    pub outline: &'a [DVec3],
    pub normal: DVec3,
    pub triangles: &'a [[DVec3; 3]],
    pub ids: &'a [u32],
}

/// A_i F_ij, m², from polygon `from` to polygon `to`, both planar and counter-clockwise about
/// their normals, with every occluder of `occluders` shading.
pub fn polygon_pair_analytic(
    occluders: &Occluders,
    from: PolygonSide<'_>,
    to: PolygonSide<'_>,
    subdivision: Option<usize>,
) -> f64 {
    pair_analytic(occluders, from, to, subdivision, Subdivision::AsChosen, &mut Quadrature::default())
}

/// The subdivision of each source triangle: as given or chosen, or half that (rounded up), for an
/// estimate of the quadrature's error from the change.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Subdivision {
    AsChosen,
    Halved,
    Doubled,
}

impl Subdivision {
    fn of(self, m: usize) -> usize {
        match self {
            Subdivision::AsChosen => m,
            Subdivision::Halved => m.div_ceil(2),
            Subdivision::Doubled => 2 * m,
        }
    }
}

/// What the quadrature over the sources did: with the analytic method, how many pairs some
/// triangle may shade (integrated over the source; the others are exact contour integrals); with a
/// sampling method, how many points it sampled and Σ w², the sum of the squares of their weights
/// (m⁴: the variance of the area average of independent point estimates of variance σ² each is
/// σ² Σ w² / A²); and the smallest and largest subdivision of a source triangle it used ((0, 0)
/// when none).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Quadrature {
    pub shaded_pairs: u64,
    pub points: u64,
    pub weight_squares: f64,
    pub subdivision: (usize, usize),
}

impl Quadrature {
    fn used(&mut self, m: usize) {
        self.subdivision =
            if self.subdivision.1 == 0 { (m, m) } else { (self.subdivision.0.min(m), self.subdivision.1.max(m)) };
    }
    fn merge(mut self, other: Quadrature) -> Quadrature {
        self.shaded_pairs += other.shaded_pairs;
        self.points += other.points;
        self.weight_squares += other.weight_squares;
        if other.subdivision.1 > 0 {
            self.used(other.subdivision.0);
            self.used(other.subdivision.1);
        }
        self
    }
}

/// What a polygon pair needs: its value (nothing shades it), or quadrature over the source with
/// the shaft's blockers.
enum PairSetup {
    Value(f64),
    /// The shaft's blockers, and the front parts of the source and the target.
    Shaded {
        blockers: Vec<u32>,
        source: Vec<DVec3>,
        target: Vec<DVec3>,
    },
}

fn pair_setup(occluders: &Occluders, from: &PolygonSide<'_>, to: &PolygonSide<'_>) -> PairSetup {
    let (p, np, q, nq) = (from.outline, from.normal, to.outline, to.normal);
    // Each must have some part strictly in front of the other's plane: coplanar polygons
    // (a two-sided plate's faces) exchange nothing.
    let eps = crate::geometry::length_tolerance(&crate::geometry::Aabb::from_points(p.iter().chain(q).copied()), 1e-12);
    let strictly_in_front =
        |poly: &[DVec3], origin: DVec3, normal: DVec3| poly.iter().any(|v| normal.dot(*v - origin) > eps);
    if !strictly_in_front(p, q[0], nq) || !strictly_in_front(q, p[0], np) {
        return PairSetup::Value(0.0);
    }
    let (Some(pc), Some(qc)) = (front_part(p, q[0], nq), front_part(q, p[0], np)) else {
        return PairSetup::Value(0.0);
    };
    // The occluders in the pair's shaft, once for every quadrature point: each beam below lies
    // in the shaft, and the others hide nothing of it.
    let mut blockers = Vec::new();
    occluders.in_shaft(&pc, np, &qc, nq, &mut blockers);
    if blockers.is_empty() {
        return PairSetup::Value(polygon_area_factor(&pc, &qc).max(0.0));
    }
    PairSetup::Shaded { blockers, source: pc, target: qc }
}

/// F from a point of a shaded pair's source to the visible part of its target: clipped whole
/// where the target's outline is convex, else triangle by triangle. The occluders that hold the
/// target's own triangles lie in its plane and shade nothing of it.
struct ShadedTarget<'a> {
    occluders: &'a Occluders,
    blockers: Vec<u32>,
    own: Vec<u32>,
    /// The convex parts clipped, in front of the source's plane (every point of the source lies
    /// in it, so they are the same for all): the target's, or each of its triangles'.
    parts: Vec<Vec<DVec3>>,
    target_normal: DVec3,
    source_normal: DVec3,
    region: VisibleRegion,
}

impl<'a> ShadedTarget<'a> {
    /// `front` is the target's part in front of the source's plane.
    fn new(
        occluders: &'a Occluders,
        blockers: Vec<u32>,
        from: &PolygonSide<'_>,
        to: &PolygonSide<'_>,
        front: Vec<DVec3>,
    ) -> Self {
        let parts = if strictly_convex_about(to.outline, to.normal) {
            vec![front]
        } else {
            to.triangles.iter().filter_map(|tri| front_part(tri, from.outline[0], from.normal)).collect()
        };
        ShadedTarget {
            occluders,
            blockers,
            own: to.ids.iter().filter_map(|&t| occluders.of_triangle(t)).collect(),
            parts,
            target_normal: to.normal,
            source_normal: from.normal,
            region: VisibleRegion::default(),
        }
    }

    /// F from `x` to the visible part of the target, or with `hidden`, to the part hidden.
    fn at(&mut self, x: DVec3, hidden: bool) -> f64 {
        // The scratch space apart from the rest, which it is used beside.
        let mut region = std::mem::take(&mut self.region);
        let mut f = 0.0;
        for part in &self.parts {
            f += visible_factor_among(self, &mut region, part, x, hidden);
        }
        self.region = region;
        f
    }
}

/// [`polygon_pair_analytic`] with each shaded source's subdivision (given or chosen) as `refine`
/// says, counting in `tally`.
fn pair_analytic(
    occluders: &Occluders,
    from: PolygonSide<'_>,
    to: PolygonSide<'_>,
    subdivision: Option<usize>,
    refine: Subdivision,
    tally: &mut Quadrature,
) -> f64 {
    let (blockers, qc) = match pair_setup(occluders, &from, &to) {
        PairSetup::Value(v) => return v,
        PairSetup::Shaded { blockers, target, .. } => (blockers, target),
    };
    tally.shaded_pairs += 1;
    let (q0, nq) = (to.outline[0], to.normal);
    let mut target = ShadedTarget::new(occluders, blockers, &from, &to, qc.clone());
    let mut total = 0.0;
    for src in from.triangles {
        let Some(sp) = front_part(src, q0, nq) else { continue };
        let m = refine.of(subdivision.unwrap_or_else(|| auto_subdivision(diameter(&sp), polygon_distance(&sp, &qc))));
        tally.used(m);
        for k in 1..sp.len() - 1 {
            for_each_triangle_point(sp[0], sp[k], sp[k + 1], m, |x, w| total += w * target.at(x, false));
        }
    }
    total
}

/// Most cells of one shaded pair split beyond the first (each split costs 112 points): a pair
/// the shadows' edges cross at length stops there, its estimate saying how far it got.
const MAX_SPLITS: usize = 64;

/// A cell of the adaptive quadrature: a triangle, the rule's value on its four quarters and the
/// change from the rule's value on it whole (its error estimate).
struct Cell {
    error: f64,
    corners: [DVec3; 3],
    quarters: [f64; 4],
}

impl PartialEq for Cell {
    fn eq(&self, other: &Self) -> bool {
        self.error.total_cmp(&other.error).is_eq()
    }
}
impl Eq for Cell {}
impl PartialOrd for Cell {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Cell {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.error.total_cmp(&other.error)
    }
}

/// Most planes a shaded pair's source is cut along ([`contact_planes`]).
const MAX_CUTS: usize = 8;

/// The planes of the blockers that stand on the source (meet its plane within its box without
/// lying in it) and cut it: along such a line the hidden part of the target jumps (on one side
/// the blocker hides what is beyond it, on the other what is before), which no rule integrates
/// well, so the source is cut there first.
fn contact_planes(occluders: &Occluders, blockers: &[u32], source: &[DVec3], normal: DVec3) -> Vec<(DVec3, DVec3)> {
    let bounds = Aabb::from_points(source.iter().copied());
    let eps = crate::geometry::length_tolerance(&bounds, 1e-9);
    let grown = Aabb { min: bounds.min - DVec3::splat(eps), max: bounds.max + DVec3::splat(eps) };
    let mut cuts: Vec<(DVec3, DVec3)> = Vec::new();
    for &k in blockers {
        if cuts.len() == MAX_CUTS {
            break;
        }
        if !occluders.bounds(k).overlaps(&grown) {
            continue;
        }
        let corners = occluders.blocker(k);
        let height = |v: &DVec3| normal.dot(*v - source[0]);
        let (low, high) =
            corners.iter().map(height).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), h| (a.min(h), b.max(h)));
        if low > eps || high < -eps || (low >= -eps && high <= eps) {
            continue;
        }
        let (origin, n) = (corners[0], occluders.normal(k));
        let side = |v: &DVec3| n.dot(*v - origin);
        let cuts_it = source.iter().any(|v| side(v) > eps) && source.iter().any(|v| side(v) < -eps);
        let known = cuts.iter().any(|&(o, m)| (m.dot(n).abs() - 1.0).abs() < 1e-12 && m.dot(origin - o).abs() <= eps);
        if cuts_it && !known {
            cuts.push((origin, n));
        }
    }
    cuts
}

/// Convex polygon `poly` cut along each of `planes` (origin, normal) into convex pieces.
fn cut_by(poly: Vec<DVec3>, planes: &[(DVec3, DVec3)]) -> Vec<Vec<DVec3>> {
    let mut pieces = vec![poly];
    for &(origin, n) in planes {
        let mut next = Vec::with_capacity(pieces.len() * 2);
        for piece in pieces {
            for normal in [n, -n] {
                let mut out = Vec::new();
                clip_polygon(&piece, origin, normal, &mut out);
                if out.len() >= 3 && polygon_area(&out) > 0.0 {
                    next.push(out);
                }
            }
        }
        pieces = next;
    }
    pieces
}

/// [`pair_analytic`] to a relative `tolerance` or an absolute error `allowed` (m², whichever is
/// the larger), with its error estimate, m².
///
/// A shaded pair is the pair in full view (the exact contour integral) less the integral over the
/// source of F to the part of the target hidden at each point. That part is 0 wherever nothing
/// is hidden and has no singularity where the patches touch (the full view's integrand does):
/// only the shadows' edges, where it has kinks, are hard. The source is cut into cells (half the
/// chosen subdivision), each cell's degree-5 rule compared with the rule on its four quarters, and
/// the cell with the largest change split, until the changes sum to what is allowed (or
/// [`MAX_SPLITS`] splits): only the cells the shadows' edges cross are split.
fn pair_analytic_within(
    occluders: &Occluders,
    from: PolygonSide<'_>,
    to: PolygonSide<'_>,
    tolerance: f64,
    allowed: f64,
    tally: &mut Quadrature,
) -> (f64, f64) {
    let (blockers, full, qc) = match pair_setup(occluders, &from, &to) {
        PairSetup::Value(v) => return (v, super::pair_rule::CONTOUR_ERROR * v),
        PairSetup::Shaded { blockers, source, target } => {
            (blockers, polygon_area_factor(&source, &target).max(0.0), target)
        }
    };
    tally.shaded_pairs += 1;
    let (q0, nq) = (to.outline[0], to.normal);
    let mut target = ShadedTarget::new(occluders, blockers, &from, &to, qc.clone());
    let cell = |corners: [DVec3; 3], whole: f64, target: &mut ShadedTarget<'_>| {
        let parts = quarters(&corners).map(|h| triangle_rule(&h, |x| target.at(x, true)));
        Cell { error: (parts.iter().sum::<f64>() - whole).abs(), corners, quarters: parts }
    };
    let mut cells = std::collections::BinaryHeap::new();
    let (mut area, mut hidden, mut error) = (0.0, 0.0, 0.0);
    let cuts = contact_planes(occluders, &target.blockers, from.outline, from.normal);
    for src in from.triangles {
        let Some(sp) = front_part(src, q0, nq) else { continue };
        let m = auto_subdivision(diameter(&sp), polygon_distance(&sp, &qc)).div_ceil(2);
        tally.used(2 * m);
        for piece in cut_by(sp, &cuts) {
            area += polygon_area(&piece);
            for k in 1..piece.len() - 1 {
                for_each_sub_triangle(piece[0], piece[k], piece[k + 1], m, |c| {
                    let whole = triangle_rule(&c, |x| target.at(x, true));
                    let first = cell(c, whole, &mut target);
                    hidden += first.quarters.iter().sum::<f64>();
                    error += first.error;
                    cells.push(first);
                });
            }
        }
    }
    // The contour integral's own error, and below 1e-14 of the source's area (F_ij to 1e-14)
    // what is left is rounding.
    let floor = allowed.max(1e-14 * area) + super::pair_rule::CONTOUR_ERROR * full;
    let mut splits = 0;
    while error > tolerance * (full - hidden) && error > floor && splits < MAX_SPLITS {
        let Some(worst) = cells.pop() else { break };
        splits += 1;
        error -= worst.error;
        for (c, whole) in quarters(&worst.corners).into_iter().zip(worst.quarters) {
            let split = cell(c, whole, &mut target);
            hidden += split.quarters.iter().sum::<f64>() - whole;
            error += split.error;
            cells.push(split);
        }
    }
    // The sums above drift by rounding as cells are split: afresh.
    let hidden: f64 = cells.iter().map(|c| c.quarters.iter().sum::<f64>()).sum();
    let error: f64 = cells.iter().map(|c| c.error).sum::<f64>() + super::pair_rule::CONTOUR_ERROR * full;
    ((full - hidden).max(0.0), error)
}

/// F from a differential area at x (normal n) to the visible part of triangle `tri`.
pub fn visible_factor(
    occluders: &Occluders,
    region: &mut VisibleRegion,
    x: DVec3,
    n: DVec3,
    tri: &[DVec3; 3],
    tri_normal: DVec3,
    tri_id: u32,
) -> f64 {
    if tri_normal.dot(x - tri[0]) <= 0.0 {
        return 0.0;
    }
    let Some(target) = front_part(tri, x, n) else { return 0.0 };
    region.reset(&target, tri_normal);
    let own = occluders.of_triangle(tri_id);
    occluders.for_each_in_beam(x, &target, |k, blocker| {
        if Some(k) != own {
            region.subtract_blocker(x, n, &target, tri_normal, blocker);
        }
    });
    seen(region, x, n, &target, false)
}

/// F from `x` (normal `n`) to what `region` left of convex polygon `target` after its blockers
/// were subtracted, or with `hidden`, to what they took (0 where they took nothing).
fn seen(region: &VisibleRegion, x: DVec3, n: DVec3, target: &[DVec3], hidden: bool) -> f64 {
    match (region.occluded, hidden) {
        (false, false) => lambert_polygon(x, n, target),
        (false, true) => 0.0,
        (true, false) => region.form_factor(x, n),
        (true, true) => (lambert_polygon(x, n, target) - region.form_factor(x, n)).max(0.0),
    }
}

/// Whether the planar loop `poly` is strictly convex and counter-clockwise about `normal`.
fn strictly_convex_about(poly: &[DVec3], normal: DVec3) -> bool {
    let n = poly.len();
    n >= 3
        && (0..n).all(|k| {
            let (a, b, c) = (poly[k], poly[(k + 1) % n], poly[(k + 2) % n]);
            (b - a).cross(c - b).dot(normal) > 0.0
        })
}

/// [`visible_factor`] from `x` on a shaded pair's source to one convex `part` of its target in
/// front of the source's plane, with only the pair's blockers (those in its shaft, in which every
/// beam of the pair lies) shading, less those in the target's plane. With `hidden`, F to the part
/// they hide instead.
fn visible_factor_among(
    target: &ShadedTarget<'_>,
    region: &mut VisibleRegion,
    part: &[DVec3],
    x: DVec3,
    hidden: bool,
) -> f64 {
    let (n, part_normal) = (target.source_normal, target.target_normal);
    if part_normal.dot(x - part[0]) <= 0.0 {
        return 0.0;
    }
    region.reset(part, part_normal);
    let beam = Aabb::from_points(part.iter().copied().chain([x]));
    for &k in &target.blockers {
        if !target.own.contains(&k) && target.occluders.bounds(k).overlaps(&beam) {
            region.subtract_blocker(x, n, part, part_normal, target.occluders.blocker(k));
        }
    }
    seen(region, x, n, part, hidden)
}

/// A_i F_ij, m², between two patches, with every triangle of the scene shading, by the analytic
/// method. `j_ids` are the scene indices of `j`'s triangles.
pub fn patch_pair_analytic(
    occluders: &Occluders,
    i: &Patch,
    j: &Patch,
    j_ids: &[u32],
    subdivision: Option<usize>,
) -> f64 {
    patch_pair_with(occluders, i, j, j_ids, subdivision, Subdivision::AsChosen, &mut Quadrature::default())
}

fn patch_pair_with(
    occluders: &Occluders,
    i: &Patch,
    j: &Patch,
    j_ids: &[u32],
    subdivision: Option<usize>,
    refine: Subdivision,
    tally: &mut Quadrature,
) -> f64 {
    let mut sum = 0.0;
    for_each_polygon_pair(i, j, j_ids, |from, to| {
        sum += pair_analytic(occluders, from, to, subdivision, refine, tally)
    });
    sum
}

/// Calls `f(from, to)` for each polygon of `i` with each polygon of `j` (a patch of several
/// outlines is one polygon per triangle).
fn for_each_polygon_pair<'a>(
    i: &'a Patch,
    j: &'a Patch,
    j_ids: &'a [u32],
    mut f: impl FnMut(PolygonSide<'a>, PolygonSide<'a>),
) {
    let split_i = i.polygons.len() > 1;
    let split_j = j.polygons.len() > 1;
    for (a, pa) in i.polygons.iter().enumerate() {
        let tris_a: &[[DVec3; 3]] = if split_i { std::slice::from_ref(&i.triangles[a]) } else { &i.triangles };
        for (b, qb) in j.polygons.iter().enumerate() {
            let (tris_b, ids_b): (&[[DVec3; 3]], &[u32]) = if split_j {
                (std::slice::from_ref(&j.triangles[b]), std::slice::from_ref(&j_ids[b]))
            } else {
                (&j.triangles, j_ids)
            };
            let from = PolygonSide { outline: pa, normal: i.normal, triangles: tris_a, ids: &[] };
            let to = PolygonSide { outline: qb, normal: j.normal, triangles: tris_b, ids: ids_b };
            f(from, to);
        }
    }
}

/// [`patch_pair_analytic`] with an estimate of its error, m². Where nothing shades the pair, the
/// contour integral's error ([`super::pair_rule::CONTOUR_ERROR`]). Where something does: with
/// the subdivision chosen, adaptive quadrature to the relative `tolerance` or to an absolute
/// error `allowed`, m², whichever is the larger ([`pair_analytic_within`]; a matrix with a
/// threshold allows the tolerance of it, the entries below it being dropped); with a
/// subdivision given, the change when it is halved, or doubled where it is 1 already (the
/// quadrature's error falls with the subdivision: the change bounds the finer one's).
pub fn patch_pair_analytic_estimated(
    occluders: &Occluders,
    i: &Patch,
    j: &Patch,
    j_ids: &[u32],
    subdivision: Option<usize>,
    tolerance: f64,
    allowed: f64,
) -> (f64, f64) {
    let Some(given) = subdivision else {
        let mut tally = Quadrature::default();
        let (mut value, mut error) = (0.0, 0.0);
        let allowed = allowed / (i.polygons.len() * j.polygons.len()) as f64;
        for_each_polygon_pair(i, j, j_ids, |from, to| {
            let (v, e) = pair_analytic_within(occluders, from, to, tolerance, allowed, &mut tally);
            value += v;
            error += e;
        });
        return (value, error);
    };
    let mut tally = Quadrature::default();
    let value = patch_pair_with(occluders, i, j, j_ids, Some(given), Subdivision::AsChosen, &mut tally);
    if tally.shaded_pairs == 0 {
        return (value, super::pair_rule::CONTOUR_ERROR * value);
    }
    if given <= 1 {
        let fine =
            patch_pair_with(occluders, i, j, j_ids, Some(given), Subdivision::Doubled, &mut Quadrature::default());
        return (fine, (value - fine).abs());
    }
    let coarse = patch_pair_with(occluders, i, j, j_ids, Some(given), Subdivision::Halved, &mut Quadrature::default());
    (value, (value - coarse).abs())
}

/// Σ over quadrature points x on `source` of w(x) F_{dA(x)→t}, accumulated per target index:
/// `target_of[scene triangle]` gives the index in `out` (or `u32::MAX` for triangles not counted).
/// Sampling methods only.
pub fn sampled_area_factors(
    scene: &Scene,
    source_triangles: &[[DVec3; 3]],
    source_normal: DVec3,
    target_of: &[u32],
    params: &AreaParams,
    subdivision: usize,
    out: &mut [f64],
) {
    let mut method = point_method(params.method, &params.point).expect("a sampling method");
    for tri in source_triangles {
        for_each_triangle_point(tri[0], tri[1], tri[2], subdivision, |x, w| {
            method.point_factors(scene, x, source_normal, &mut |t, f| {
                let k = target_of[t as usize];
                if k != u32::MAX {
                    out[k as usize] += w * f;
                }
            });
        });
    }
}

/// View factor F from mesh `from` to mesh `to` (averaged over `from`'s front area), with every
/// triangle of `scene` shading. `scene` must contain the triangles of `from` and `to` at the
/// given index ranges (so that they shade too).
pub fn view_factor(
    scene: &Scene,
    from: std::ops::Range<usize>,
    to: std::ops::Range<usize>,
    params: &AreaParams,
) -> f64 {
    view_factor_with(scene, from, to, params, Subdivision::AsChosen, &Silent).map_or(0.0, |(f, _)| f)
}

/// [`view_factor`] with each source's subdivision (given or chosen) as `refine` says, one unit of
/// `progress` a source triangle and a stop between them ([`crate::Error::Cancelled`]); with what
/// the analytic method's quadrature did.
///
/// With a sampling method a source triangle that is part of the target (the view factor of a mesh
/// to itself) is sampled at one set of 7 points unless a subdivision is given: its
/// target lies at every distance from it, down to its own edges, so that no subdivision by
/// distance applies, and the sampling error of each point outweighs the quadrature's.
pub fn view_factor_with(
    scene: &Scene,
    from: std::ops::Range<usize>,
    to: std::ops::Range<usize>,
    params: &AreaParams,
    refine: Subdivision,
    progress: &dyn Progress,
) -> crate::Result<(f64, Quadrature)> {
    let from_area: f64 = scene.areas[from.clone()].iter().sum();
    if from_area <= 0.0 {
        return Ok((0.0, Quadrature::default()));
    }
    let stopped = || if progress.cancelled() { Err(crate::Error::Cancelled) } else { Ok(()) };
    let (total, tally) = match params.method {
        Method::Analytic => {
            let occluders = Occluders::new(scene);
            from.clone()
                .into_par_iter()
                .map(|s| {
                    stopped()?;
                    let p = &scene.triangles[s];
                    let np = scene.normals[s];
                    let mut tally = Quadrature::default();
                    let mut sum = 0.0;
                    for t in to.clone() {
                        if t == s {
                            continue;
                        }
                        let q = &scene.triangles[t];
                        let id = [t as u32];
                        let from = PolygonSide { outline: p, normal: np, triangles: std::slice::from_ref(p), ids: &[] };
                        let to = PolygonSide {
                            outline: q,
                            normal: scene.normals[t],
                            triangles: std::slice::from_ref(q),
                            ids: &id,
                        };
                        sum += pair_analytic(&occluders, from, to, params.source_subdivision, refine, &mut tally);
                    }
                    progress.advance(1);
                    Ok((sum, tally))
                })
                .try_reduce(|| (0.0, Quadrature::default()), |a, b| Ok((a.0 + b.0, a.1.merge(b.1))))?
        }
        _ => {
            let mut target_of = vec![u32::MAX; scene.len()];
            for t in to.clone() {
                target_of[t] = 0;
            }
            let to_bounds = crate::geometry::Aabb::from_points(to.clone().flat_map(|t| scene.triangles[t]));
            from.clone()
                .into_par_iter()
                .map(|s| {
                    stopped()?;
                    let tri = scene.triangles[s];
                    let m = refine.of(params.source_subdivision.unwrap_or_else(|| {
                        if to.contains(&s) {
                            return 1;
                        }
                        let c = (tri[0] + tri[1] + tri[2]) / 3.0;
                        let d = (c - c.clamp(to_bounds.min, to_bounds.max)).length();
                        auto_subdivision(quadrature_size(&tri), d)
                    }));
                    let mut out = [0.0];
                    sampled_area_factors(scene, &[tri], scene.normals[s], &target_of, params, m, &mut out);
                    progress.advance(1);
                    let mut weight_squares = 0.0;
                    for_each_triangle_point(tri[0], tri[1], tri[2], m, |_, w| weight_squares += w * w);
                    let mut tally = Quadrature { points: (7 * m * m) as u64, weight_squares, ..Default::default() };
                    tally.used(m);
                    Ok((out[0], tally))
                })
                .try_reduce(|| (0.0, Quadrature::default()), |a, b| Ok((a.0 + b.0, a.1.merge(b.1))))?
        }
    };
    Ok((total / from_area, tally))
}
