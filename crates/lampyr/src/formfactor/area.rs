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
use super::quadrature::for_each_triangle_point;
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
    let (p, np, q, nq) = (from.outline, from.normal, to.outline, to.normal);
    // Each must have some part strictly in front of the other's plane: coplanar polygons
    // (a two-sided plate's faces) exchange nothing.
    let eps = crate::geometry::length_tolerance(&crate::geometry::Aabb::from_points(p.iter().chain(q).copied()), 1e-12);
    let strictly_in_front =
        |poly: &[DVec3], origin: DVec3, normal: DVec3| poly.iter().any(|v| normal.dot(*v - origin) > eps);
    if !strictly_in_front(p, q[0], nq) || !strictly_in_front(q, p[0], np) {
        return 0.0;
    }
    let (Some(pc), Some(qc)) = (front_part(p, q[0], nq), front_part(q, p[0], np)) else { return 0.0 };
    // The occluders in the pair's shaft, once for every quadrature point: each beam below lies
    // in the shaft, and the others hide nothing of it.
    let mut blockers = Vec::new();
    occluders.in_shaft(&pc, np, &qc, nq, &mut blockers);
    if blockers.is_empty() {
        return polygon_area_factor(&pc, &qc).max(0.0);
    }
    // Shaded: quadrature over the source triangles with the visible part of the target, clipped
    // whole where its outline is convex, else triangle by triangle. The occluders that hold the
    // target's own triangles lie in its plane and shade nothing of it.
    tally.shaded_pairs += 1;
    let own: Vec<u32> = to.ids.iter().filter_map(|&t| occluders.of_triangle(t)).collect();
    let whole = strictly_convex_about(q, nq);
    let mut region = VisibleRegion::default();
    let mut total = 0.0;
    for src in from.triangles {
        let Some(sp) = front_part(src, q[0], nq) else { continue };
        let m = refine.of(subdivision.unwrap_or_else(|| auto_subdivision(diameter(&sp), polygon_distance(&sp, &qc))));
        tally.used(m);
        for k in 1..sp.len() - 1 {
            for_each_triangle_point(sp[0], sp[k], sp[k + 1], m, |x, w| {
                let f = if whole {
                    visible_factor_among(occluders, &blockers, &mut region, x, np, q, nq, &own)
                } else {
                    to.triangles
                        .iter()
                        .map(|tri| visible_factor_among(occluders, &blockers, &mut region, x, np, tri, nq, &own))
                        .sum()
                };
                total += w * f;
            });
        }
    }
    total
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
    if region.occluded {
        region.form_factor(x, n)
    } else {
        lambert_polygon(x, n, &target)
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

/// [`visible_factor`] to the convex polygon `target` with only `blockers` (indices for
/// [`Occluders::blocker`]) shading, less the occluders `own` (those in the target's plane): the
/// blockers in the shaft of a pair whose beams all lie in it.
#[allow(clippy::too_many_arguments)]
fn visible_factor_among(
    occluders: &Occluders,
    blockers: &[u32],
    region: &mut VisibleRegion,
    x: DVec3,
    n: DVec3,
    target: &[DVec3],
    target_normal: DVec3,
    own: &[u32],
) -> f64 {
    if target_normal.dot(x - target[0]) <= 0.0 {
        return 0.0;
    }
    let Some(target) = front_part(target, x, n) else { return 0.0 };
    region.reset(&target, target_normal);
    let beam = Aabb::from_points(target.iter().copied().chain([x]));
    for &k in blockers {
        if !own.contains(&k) && occluders.bounds(k).overlaps(&beam) {
            region.subtract_blocker(x, n, &target, target_normal, occluders.blocker(k));
        }
    }
    if region.occluded {
        region.form_factor(x, n)
    } else {
        lambert_polygon(x, n, &target)
    }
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
            sum += pair_analytic(occluders, from, to, subdivision, refine, tally);
        }
    }
    sum
}

/// [`patch_pair_analytic`] with an estimate of its error, m²: where something shades the pair,
/// the change when the source's subdivision is halved, or doubled where it is 1 already (the
/// quadrature's error falls with the subdivision: the change bounds the finer one's); where
/// nothing does, the contour integral's
/// ([`super::pair_rule::CONTOUR_ERROR`]).
pub fn patch_pair_analytic_estimated(
    occluders: &Occluders,
    i: &Patch,
    j: &Patch,
    j_ids: &[u32],
    subdivision: Option<usize>,
) -> (f64, f64) {
    let mut tally = Quadrature::default();
    let value = patch_pair_with(occluders, i, j, j_ids, subdivision, Subdivision::AsChosen, &mut tally);
    if tally.shaded_pairs == 0 {
        return (value, super::pair_rule::CONTOUR_ERROR * value);
    }
    if tally.subdivision.1 <= 1 {
        let fine =
            patch_pair_with(occluders, i, j, j_ids, subdivision, Subdivision::Doubled, &mut Quadrature::default());
        return (fine, (value - fine).abs());
    }
    let coarse = patch_pair_with(occluders, i, j, j_ids, subdivision, Subdivision::Halved, &mut Quadrature::default());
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
