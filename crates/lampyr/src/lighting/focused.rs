//! Point form factors to the visible parts of the emitting triangles, from one view aimed at them.
//!
//! From a receiver point x with unit normal n, the emitters lie inside a sphere (centre c, radius R)
//! and so inside the cone from x of half-angle α = asin(R / |c − x|). One perspective image over
//! that cone, n × n pixels, renders every source triangle and every occluder that may meet the cone
//! into an item buffer. Each emitting triangle t seen from the front then gets
//!
//!   F_t = F_Lambert(t) × (pixels t wins) / (pixel centres t covers),
//!
//! the exact point-to-triangle form factor (Lambert's formula above the tangent plane, or
//! A cosθ cosθ_t / (π r²) at the centroid where r exceeds 50 times the triangle's longest edge, an
//! error below (1/50)² of the triangle's share) times its visible fraction measured in the image.
//! A triangle in full view wins every pixel it covers, so its factor is exact whatever the
//! resolution; only triangles cut by an occlusion boundary carry a pixel error, of about half a pixel
//! along the boundary. A triangle that covers no pixel centre is visible when nothing stands more
//! than two of its sizes in front of its centroid.
//!
//! Points too close for one view (|c − x| < R / sin 60°) use the five faces of a hemicube about n
//! instead, with the same counting. The illuminance is E(x) = Σ_t M_t F_t, lx, with M_t the exitance
//! of triangle t (lm/m²).

use super::positive;
use super::raster::{Raster, EMPTY};
use super::refine::Clipper;
use super::sources::LightScene;
use super::view::{project, to_camera, ViewFace};
use super::visible::{Clip, Refine};
use crate::formfactor::analytic::{clip_polygon, lambert_polygon};
use crate::geometry::{orthonormal_basis, DVec3};

/// Beyond this many longest edges the centroid formula replaces Lambert's.
const FAR_RATIO: f64 = 50.0;
/// Covered weight of a triangle whose cluster was found hidden.
const HIDDEN: f64 = -1.0;
/// Standard errors in the error estimate of [`FocusedView::factors`].
pub const ERROR_SIGMAS: f64 = 3.0;

/// Per-thread buffers of the focused view.
pub struct FocusedView {
    resolution: usize,
    focused: ViewFace,
    cube: Vec<ViewFace>,
    camera: Vec<DVec3>,
    covered: Vec<f64>,
    visible: Vec<f64>,
    /// Whether each source triangle's pixels are weighed (else counted).
    weighted: Vec<bool>,
    /// Whether each source triangle was drawn as an emitter seen from the front.
    counted: Vec<bool>,
    clipper: Clipper,
    rejected: Vec<u32>,
    boxes: Vec<[f64; 5]>,
    stamps: Vec<u32>,
    stamp: u32,
    found: Vec<u32>,
    front: Vec<DVec3>,
    clipped: Vec<DVec3>,
    candidates: Vec<u32>,
    order: Vec<(f64, u32)>,
    /// Pixels each source triangle wins, and of those the ones beside an occlusion boundary: across
    /// from a neighbour in the row and across from one in the column.
    won: Vec<u32>,
    boundary: Vec<[u32; 2]>,
    entries: Vec<Entry>,
    /// Per source triangle, its index in `entries` (`u32::MAX`: none).
    entry_of: Vec<u32>,
    /// Clusters with the variance of their triangles' contributions.
    ranked: Vec<(f64, u32)>,
    tolerance: f64,
}

/// One emitting triangle's factor in full view, its share from the pixels and the standard error
/// of its contribution M F share, lx; for a sliver (a triangle that wins no pixel beside a
/// boundary), the error its neighbours' boundary pixels already count, which becomes its own once
/// they are clipped.
#[derive(Clone, Copy)]
struct Entry {
    t: u32,
    f: f64,
    share: f64,
    error: f64,
    sliver: f64,
}

impl FocusedView {
    /// Buffers for images of `resolution` × `resolution` pixels (at least 8).
    pub fn new(resolution: usize) -> FocusedView {
        let n = resolution.max(8);
        let face =
            |columns, rows| ViewFace { frame: [DVec3::X, DVec3::Y, DVec3::Z], raster: Raster::new(columns, rows) };
        FocusedView {
            resolution: n,
            focused: face(n, n),
            cube: vec![face(n, n), face(n, n / 2), face(n, n / 2), face(n, n / 2), face(n, n / 2)],
            camera: Vec::new(),
            covered: Vec::new(),
            visible: Vec::new(),
            weighted: Vec::new(),
            counted: Vec::new(),
            clipper: Clipper::default(),
            rejected: Vec::new(),
            boxes: Vec::new(),
            stamps: Vec::new(),
            stamp: 0,
            found: Vec::new(),
            front: Vec::new(),
            clipped: Vec::new(),
            candidates: Vec::new(),
            order: Vec::new(),
            won: Vec::new(),
            boundary: Vec::new(),
            entries: Vec::new(),
            entry_of: Vec::new(),
            ranked: Vec::new(),
            tolerance: 0.0,
        }
    }

    /// Buffers for images of `resolution` × `resolution` pixels that clip exactly only the
    /// triangles needed to bring the estimated relative error of each point's illuminance below
    /// `tolerance` ([`FocusedView::factors`]); 0 clips every triangle an occlusion boundary crosses.
    pub fn with_tolerance(resolution: usize, tolerance: f64) -> FocusedView {
        FocusedView { tolerance: tolerance.max(0.0), ..FocusedView::new(resolution) }
    }

    pub fn resolution(&self) -> usize {
        self.resolution
    }

    /// Illuminance at `x` (unit normal `n`) from the surface emitters of `scene`, lx: Σ_t M_t F_t.
    pub fn illuminance(&mut self, scene: &LightScene, x: DVec3, n: DVec3) -> f64 {
        self.illuminance_and_error(scene, x, n).0
    }

    /// Illuminance at `x` (unit normal `n`), lx, and the estimated error of it, lx
    /// ([`FocusedView::factors`]).
    pub fn illuminance_and_error(&mut self, scene: &LightScene, x: DVec3, n: DVec3) -> (f64, f64) {
        let exitance = &scene.source.exitance;
        let mut e = 0.0;
        let error = self.factors(scene, x, n, |t, f| e += exitance[t] * f);
        (e, error)
    }

    /// Calls `sink(source triangle, F)` for every emitting source triangle with a visible part,
    /// F the point form factor from (x, n) to that part (dimensionless), and returns the estimated
    /// error of Σ_t M_t F_t, lx.
    ///
    /// Each triangle's visible share is first taken from the pixels: the pixels it wins over the
    /// pixels it covers. Its error comes from the pixels beside an occlusion boundary that crosses
    /// it, each off by up to half its area either way, of one sign along a stretch of boundary that
    /// runs with the pixel rows or columns: with h such pixels across the rows and v across the
    /// columns, a standard error of √(h² + v²) / √12 pixels. A triangle that wins no pixel beside
    /// one a boundary crosses may show a sliver between pixel centres, as crossed along its width;
    /// its neighbour's boundary pixels already count that error, so it counts only once the
    /// neighbour is clipped (and then the sliver is clipped too). Then whole clusters of triangles,
    /// those with the largest errors of M_t F_t first, are clipped exactly until [`ERROR_SIGMAS`]
    /// standard errors of what is left, summed in quadrature, are at most the tolerance times the
    /// illuminance. The estimate returned is that remainder. Points so close that the view is a
    /// hemicube's five faces are not clipped: their estimate may exceed the tolerance. With
    /// tolerance 0 every triangle with something nearer over its box is clipped.
    pub fn factors(&mut self, scene: &LightScene, x: DVec3, n: DVec3, mut sink: impl FnMut(usize, f64)) -> f64 {
        let g = &scene.source;
        let n = n.normalize_or_zero();
        if g.emitting.is_empty() || n == DVec3::ZERO || !x.is_finite() {
            return 0.0;
        }
        let to_centre = g.centre - x;
        let d = to_centre.length();
        if n.dot(to_centre) < -g.radius {
            return 0.0; // every emitter lies below the tangent plane
        }
        let source_len = g.triangles.len();
        self.covered.clear();
        self.covered.resize(source_len, 0.0);
        self.visible.clear();
        self.visible.resize(source_len, 0.0);
        self.weighted.clear();
        self.weighted.resize(source_len, false);
        self.counted.clear();
        self.counted.resize(source_len, false);
        self.won.clear();
        self.won.resize(source_len, 0);
        self.boundary.clear();
        self.boundary.resize(source_len, [0, 0]);

        let cube = d * (60f64).to_radians().sin() <= g.radius;
        if cube {
            self.render_cube(scene, x, n);
        } else if !self.render_focused(scene, x, n, to_centre / d, d) {
            return 0.0;
        } else {
            if self.stamps.len() != scene.scene.len() {
                self.stamps = vec![0; scene.scene.len()];
                self.stamp = 0;
            }
            // Screen boxes and nearest depths of the source triangles, for the exact shares.
            let camera = &self.camera;
            self.boxes.clear();
            self.boxes.extend(g.triangles.iter().map(|tri| {
                let q = tri.map(|v| camera[v as usize]);
                if q.iter().any(|p| !positive(p.z)) {
                    return [f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY];
                }
                let s = q.map(|p| p.x / p.z);
                let t = q.map(|p| p.y / p.z);
                [
                    s[0].min(s[1]).min(s[2]),
                    s[0].max(s[1]).max(s[2]),
                    t[0].min(t[1]).min(t[2]),
                    t[0].max(t[1]).max(t[2]),
                    q[0].z.min(q[1].z).min(q[2].z),
                ]
            }));
        }

        // Visible pixels per triangle, and those beside an occlusion boundary.
        let FocusedView {
            focused,
            cube: cube_faces,
            camera,
            covered,
            visible,
            weighted,
            counted,
            clipper,
            rejected,
            boxes,
            stamps,
            stamp,
            found,
            clipped,
            front,
            won,
            boundary,
            entries,
            entry_of,
            ranked,
            tolerance,
            ..
        } = self;
        let faces: &[ViewFace] = if cube { cube_faces } else { std::slice::from_ref(focused) };
        let adjacent = |a: usize, b: usize| {
            let (ta, tb) = (g.triangles[a], g.triangles[b]);
            ta.iter().any(|v| tb.contains(v))
        };
        for face in faces {
            let raster = &face.raster;
            let (columns, rows) = (raster.columns, raster.rows);
            for (p, &item) in raster.items.iter().enumerate() {
                let t = item as usize;
                if t < source_len && counted[t] {
                    visible[t] += if weighted[t] { raster.pixel_weight(p) } else { 1.0 };
                    won[t] += 1;
                }
                if item == EMPTY {
                    continue;
                }
                // The right and upper neighbours: where two surfaces that do not touch meet, the
                // farther one has an occlusion boundary between the two pixel centres.
                let (i, j) = (p % columns, p / columns);
                for (across, q) in [(i + 1 < columns).then_some(p + 1), (j + 1 < rows).then_some(p + columns)]
                    .into_iter()
                    .enumerate()
                    .filter_map(|(k, q)| Some((k, q?)))
                {
                    let other = raster.items[q];
                    if other == item || other == EMPTY {
                        continue;
                    }
                    let o = other as usize;
                    if t < source_len && o < source_len && adjacent(t, o) {
                        continue;
                    }
                    let farther = if raster.depth[p] < raster.depth[q] { t } else { o };
                    if farther < source_len && counted[farther] {
                        boundary[farther][across] += 1;
                    }
                }
            }
        }

        // Each emitting triangle seen from the front: its exact factor in full view and its share
        // from the pixels, with the standard error of that share.
        entries.clear();
        entry_of.clear();
        entry_of.resize(source_len, u32::MAX);
        let mut total = 0.0;
        let exact_all = *tolerance == 0.0 && !cube;
        for &t in &g.emitting {
            let t = t as usize;
            let [a, b, c] = g.triangles[t].map(|v| g.vertices[v as usize]);
            if g.normals[t].dot(x - a) <= 0.0 {
                continue;
            }
            let (share, sigma) = if covered[t] == HIDDEN {
                (0.0, 0.0)
            } else if covered[t] > 0.0 {
                let share = pixel_share(covered[t], visible[t], faces, x, g.centroids[t], g.sizes[t]);
                // Mean weight of a won pixel, to turn pixel counts into the share's units.
                let pixel = if won[t] > 0 { visible[t] / won[t] as f64 } else { covered[t] };
                (share, stretches_error(boundary[t]) * pixel / covered[t])
            } else {
                // Too small to cover a pixel centre: seen or hidden by its centroid's pixel.
                (pixel_share(covered[t], visible[t], faces, x, g.centroids[t], g.sizes[t]), 0.5)
            };
            // A triangle the pixels hide may show a sliver beside a boundary: it stays a candidate
            // for clipping unless its whole cluster is hidden.
            if covered[t] == HIDDEN {
                continue;
            }
            let heights = [n.dot(a - x), n.dot(b - x), n.dot(c - x)];
            if heights.iter().all(|&h| h <= 0.0) {
                continue;
            }
            let r = g.centroids[t] - x;
            let r2 = r.length_squared();
            let f = if heights.iter().all(|&h| h >= 0.0) && r2 > (FAR_RATIO * g.sizes[t]).powi(2) {
                g.areas[t] * n.dot(r) * (-g.normals[t].dot(r)) / (std::f64::consts::PI * r2 * r2)
            } else if heights.iter().all(|&h| h >= 0.0) {
                lambert_polygon(x, n, &[a, b, c])
            } else {
                clip_polygon(&[a, b, c], x, n, clipped);
                if clipped.len() < 3 {
                    continue;
                }
                lambert_polygon(x, n, clipped)
            };
            if !positive(f) {
                continue;
            }
            total += g.exitance[t] * f * share;
            entry_of[t] = entries.len() as u32;
            entries.push(Entry { t: t as u32, f, share, error: g.exitance[t] * f * sigma.min(1.0), sliver: 0.0 });
        }

        // A triangle that wins no pixel beside one that a boundary crosses may show a sliver
        // between the pixel centres, as crossed along its width. The boundary pixels of the
        // neighbour that won those centres count that error already (the pixel pairs across the
        // boundary are its), so the sliver's is kept aside until that neighbour is clipped.
        for entry in entries.iter_mut().filter(|_| !cube) {
            let t = entry.t as usize;
            if won[t] == 0 && covered[t] > 0.0 && entry.error == 0.0 {
                let beside = g.neighbours[t].iter().any(|&o| o != u32::MAX && boundary[o as usize] != [0, 0]);
                // Its covered pixels, counted (weighed ones over the weight at its centroid).
                let count = if weighted[t] {
                    let raster = &faces[0].raster;
                    let p = project(to_camera(&faces[0].frame, x, g.centroids[t]));
                    raster
                        .pixel_at(p.s, p.t)
                        .map_or(1.0, |p| covered[t] / raster.pixel_weight(p).max(f64::MIN_POSITIVE))
                } else {
                    covered[t]
                };
                if beside && count >= 1.0 {
                    let crossing = (2.0 * count).sqrt().ceil();
                    entry.sliver = g.exitance[t] * entry.f * (boundary_error(crossing) / count).min(1.0);
                }
            }
        }

        // The exact visible share of triangle t in the focused view ([`Refine::exact_share`]).
        macro_rules! exact_share {
            ($t:expr, $covers:expr, $clip:expr) => {
                Refine {
                    scene,
                    x,
                    face: &faces[0],
                    camera,
                    clipper: &mut *clipper,
                    rejected: &mut *rejected,
                    boxes,
                    stamps: &mut *stamps,
                    stamp: &mut *stamp,
                    found: &mut *found,
                    front: &mut *front,
                }
                .exact_share($t, n, $covers, $clip)
            };
        }
        // A triangle that lost pixels away from any boundary is hidden behind nearer surfaces, or
        // lies under a surface of its own (a triangle given twice, a fold), which its box tells.
        if !cube && !exact_all {
            for entry in entries.iter_mut() {
                let t = entry.t as usize;
                if entry.error == 0.0 && entry.sliver == 0.0 && entry.share < 1.0 && covered[t] > 0.0 {
                    // Only nothing nearer at all counts: a sliver's share is left to its cluster, with
                    // the neighbour that won its pixel.
                    if exact_share!(t, true, Clip::NothingNearer) == Some(1.0) {
                        total += g.exitance[t] * entry.f * (1.0 - entry.share);
                        entry.share = 1.0;
                    }
                }
            }
        }

        // Exact shares, where the view allows them, cluster by cluster, the clusters with the largest
        // errors first. A whole cluster at a time: along a boundary the pixels give a whole pixel to
        // the triangle whose centre shows and nothing to its neighbour whose sliver shows, errors
        // that cancel in the sum and would not if only one of the two were clipped.
        let mut variance: f64 = entries.iter().map(|e| e.error * e.error).sum();
        if !cube {
            ranked.clear();
            ranked.extend(g.clusters.iter().enumerate().filter_map(|(k, cluster)| {
                let v: f64 = g.order[cluster.members.clone()]
                    .iter()
                    .filter_map(|&t| entries.get(entry_of[t as usize] as usize))
                    .map(|e| e.error * e.error)
                    .sum();
                (exact_all || v > 0.0).then_some((v, k as u32))
            }));
            if !exact_all {
                ranked.sort_unstable_by(|a, b| b.0.total_cmp(&a.0));
            }
            for &(_, k) in ranked.iter() {
                // Against the illuminance as clipped so far.
                if !exact_all && variance <= (*tolerance * total / ERROR_SIGMAS).powi(2) {
                    break;
                }
                let members = &g.order[g.clusters[k as usize].members.clone()];
                for &t in members {
                    let Some(entry) = entries.get_mut(entry_of[t as usize] as usize) else { continue };
                    let t = t as usize;
                    let clip = if won[t] == 0 && entry.sliver > 0.0 { Clip::Slivers } else { Clip::Triangle };
                    if let Some(share) = exact_share!(t, covered[t] > 0.0, clip) {
                        variance -= entry.error * entry.error;
                        total += g.exitance[t] * entry.f * (share - entry.share);
                        entry.share = share;
                        entry.error = 0.0;
                        entry.sliver = 0.0;
                    }
                }
                // The slivers beside the clipped triangles, in other clusters: their error is now
                // their own.
                for &t in members {
                    for &o in &g.neighbours[t as usize] {
                        // `o` is u32::MAX across an open edge: no entry.
                        let Some(entry) = entry_of.get(o as usize).and_then(|&e| entries.get_mut(e as usize)) else {
                            continue;
                        };
                        if entry.sliver == 0.0 {
                            continue;
                        }
                        let o = o as usize;
                        if let Some(share) = exact_share!(o, covered[o] > 0.0, Clip::Slivers) {
                            total += g.exitance[o] * entry.f * (share - entry.share);
                            entry.share = share;
                        } else {
                            variance += entry.sliver * entry.sliver;
                        }
                        entry.sliver = 0.0;
                    }
                }
            }
        }
        for entry in entries.iter() {
            if entry.share > 0.0 {
                sink(entry.t as usize, entry.f * entry.share);
            }
        }
        ERROR_SIGMAS * variance.max(0.0).sqrt()
    }

    /// One view over the emitters' cone. Returns false when nothing of it lies above the tangent plane.
    fn render_focused(&mut self, scene: &LightScene, x: DVec3, n: DVec3, w: DVec3, d: f64) -> bool {
        let g = &scene.source;
        let (u, v) = orthonormal_basis(w);
        let half = g.radius / (d * d - g.radius * g.radius).sqrt() * (1.0 + 1e-9);
        // Tangent plane on the screen: n · (u s + v t + w) ≥ 0.
        let h = [n.dot(u), n.dot(v), n.dot(w)];
        let reach = half * (h[0].abs() + h[1].abs());
        if h[2] + reach < 0.0 {
            return false;
        }
        let pixel = 2.0 * half / self.resolution as f64;
        self.focused.frame = [u, v, w];
        self.focused.raster.keep_tiles();
        self.focused.raster.reset(-half, -half, pixel, Some(h));
        let frame = self.focused.frame;
        let near = 1e-9 * d;
        // Occluders beyond the sources that may meet the cone, nearer than its far end.
        let (sin_a, cos_a) = (g.radius / d, (1.0 - (g.radius / d).powi(2)).max(0.0).sqrt());
        let far = d + g.radius;
        self.candidates.clear();
        let source_len = g.triangles.len() as u32;
        let candidates = &mut self.candidates;
        if let Some(blockers) = &scene.blockers {
            blockers.visit_overlapping(
                |bounds| {
                    let centre = (bounds.min + bounds.max) * 0.5;
                    let rho = (bounds.max - bounds.min).length() * 0.5;
                    let r = centre - x;
                    let along = r.dot(w);
                    let dist = r.length();
                    if along < -rho || dist - rho > far {
                        return false;
                    }
                    let perp = (dist * dist - along * along).max(0.0).sqrt();
                    perp * cos_a - along * sin_a <= rho
                },
                |t| candidates.push(source_len + t),
            );
        }
        for &t in &self.candidates {
            let tri = scene.scene.triangles[t as usize];
            draw_occluder(&tri, t, x, n, frame, near, &mut self.focused.raster, &mut self.clipped);
        }
        let raster = &mut self.focused.raster;
        let (covered, weighted, counted) = (&mut self.covered, &mut self.weighted, &mut self.counted);
        draw_sources(
            scene,
            x,
            frame,
            near,
            raster,
            &mut self.camera,
            covered,
            weighted,
            counted,
            &mut self.order,
            true,
        );
        true
    }

    /// The five faces of a hemicube about n, for points close to the emitters.
    fn render_cube(&mut self, scene: &LightScene, x: DVec3, n: DVec3) {
        let (t1, t2) = orthonormal_basis(n);
        let frames = [[t1, t2, n], [t2, n, t1], [-t2, n, -t1], [-t1, n, t2], [t1, n, -t2]];
        let extent = scene.scene.bvh.bounds();
        let near = 1e-9 * (extent.max - extent.min).length().max((scene.source.centre - x).length());
        for (k, face) in self.cube.iter_mut().enumerate() {
            face.frame = frames[k];
            let cell = 2.0 / self.resolution as f64;
            let t_min = if k == 0 { -1.0 } else { 0.0 };
            let h = if k == 0 { [0.0, 0.0, 1.0] } else { [0.0, 1.0, 0.0] };
            face.raster.reset(-1.0, t_min, cell, Some(h));
            let raster = &mut face.raster;
            let (covered, weighted, counted) = (&mut self.covered, &mut self.weighted, &mut self.counted);
            draw_sources(
                scene,
                x,
                face.frame,
                near,
                raster,
                &mut self.camera,
                covered,
                weighted,
                counted,
                &mut self.order,
                false,
            );
            let source_len = scene.source.triangles.len();
            for t in source_len..scene.scene.len() {
                let tri = scene.scene.triangles[t];
                draw_occluder(&tri, t as u32, x, n, face.frame, near, &mut face.raster, &mut self.clipped);
            }
        }
    }
}

/// Renders every source triangle into `raster`, counting covered pixels of the emitting front ones.
#[allow(clippy::too_many_arguments)]
fn draw_sources(
    scene: &LightScene,
    x: DVec3,
    frame: [DVec3; 3],
    near: f64,
    raster: &mut Raster,
    camera: &mut Vec<DVec3>,
    covered: &mut [f64],
    weighted: &mut [bool],
    counted_out: &mut [bool],
    order: &mut Vec<(f64, u32)>,
    cull: bool,
) {
    let g = &scene.source;
    camera.clear();
    camera.extend(g.vertices.iter().map(|&p| to_camera(&frame, x, p)));
    // Clusters nearest first, so that those hidden behind them are found and skipped.
    order.clear();
    order.extend(g.clusters.iter().enumerate().map(|(k, c)| ((c.centre - x).length_squared(), k as u32)));
    order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
    let mut clipped = Vec::new();
    for &(_, k) in order.iter() {
        let cluster = &g.clusters[k as usize];
        let members = &g.order[cluster.members.clone()];
        if cull && raster.sphere_hidden(to_camera(&frame, x, cluster.centre), cluster.radius) {
            for &t in members {
                covered[t as usize] = HIDDEN;
            }
            continue;
        }
        for &t in members {
            let t = t as usize;
            let tri = &g.triangles[t];
            let a = g.vertices[tri[0] as usize];
            let front = g.normals[t].dot(x - a) > 0.0;
            if !front && g.closed[t] {
                continue; // the back of a closed surface is hidden by its front
            }
            let q = tri.map(|v| camera[v as usize]);
            if q.iter().all(|p| p.z <= near) {
                continue;
            }
            let counted = front && g.exitance[t] > 0.0;
            counted_out[t] |= counted;
            let item = t as u32;
            // Clipped triangles and the hemicube's faces (no culling) always weigh their pixels.
            let c = if q.iter().all(|p| p.z > near) {
                let v = q.map(project);
                let width = v[0].s.max(v[1].s).max(v[2].s) - v[0].s.min(v[1].s).min(v[2].s);
                let height = v[0].t.max(v[1].t).max(v[2].t) - v[0].t.min(v[1].t).min(v[2].t);
                let weigh = counted && (!cull || raster.worth_weighing(width, height));
                weighted[t] |= weigh;
                raster.draw(&v, item, weigh)
            } else {
                weighted[t] |= counted;
                draw_clipped(&q, near, raster, item, &mut clipped)
            };
            if counted {
                covered[t] += c;
            }
        }
    }
}

/// Renders an occluding triangle (world corners), unless it lies on or below the tangent plane.
#[allow(clippy::too_many_arguments)]
fn draw_occluder(
    tri: &[DVec3; 3],
    id: u32,
    x: DVec3,
    n: DVec3,
    frame: [DVec3; 3],
    near: f64,
    raster: &mut Raster,
    clipped: &mut Vec<DVec3>,
) {
    let size = (tri[1] - tri[0]).abs().max_element().max((tri[2] - tri[0]).abs().max_element());
    let tolerance = 1e-9 * (size + (tri[0] - x).abs().max_element());
    if tri.iter().all(|p| n.dot(*p - x) <= tolerance) {
        return;
    }
    let q = tri.map(|p| to_camera(&frame, x, p));
    if q.iter().all(|p| p.z <= near) {
        return;
    }
    if q.iter().all(|p| p.z > near) {
        raster.draw(&q.map(project), id, false);
    } else {
        draw_clipped(&q, near, raster, id, clipped);
    }
}

/// Clips a camera-space triangle to z ≥ near and draws the fan; returns the covered pixels.
fn draw_clipped(q: &[DVec3; 3], near: f64, raster: &mut Raster, item: u32, clipped: &mut Vec<DVec3>) -> f64 {
    clip_polygon(q, DVec3::new(0.0, 0.0, near), DVec3::Z, clipped);
    let mut covered = 0.0;
    for k in 1..clipped.len().saturating_sub(1) {
        let tri = [clipped[0], clipped[k], clipped[k + 1]];
        if tri.iter().all(|p| p.z > 0.0) {
            covered += raster.draw(&tri.map(project), item, true);
        }
    }
    covered
}

/// The standard error, in pixels, of the visible area counted by pixel centres on one triangle
/// that a boundary crosses beside `pixels` of them. Each such pixel is off by up to half its area
/// either way, and along a straight boundary the errors add up (all of one sign where it runs along
/// the pixel rows): uniform over ±pixels / 2.
fn boundary_error(pixels: f64) -> f64 {
    pixels / 12f64.sqrt()
}

/// The standard error, in pixels, of the visible area counted on one triangle whose boundary
/// pixels are `[across a row, across a column]`: h of them beside a neighbour in the row (where the
/// boundary runs up the image) and v beside one in the column (where it runs along the rows). Along
/// a straight stretch that runs with the rows every pixel centre lies at the same offset from it and
/// the v errors add up, [`boundary_error`] of v; so do the h of one that runs with the columns. The
/// two stretches are off by amounts that do not depend on each other (the sides of a square seen
/// square-on): √(h² + v²) / √12. A slanted straight boundary makes both: at 45°, with h = v = n,
/// every pixel centre again lies at the same offset from it and its errors add up to n / √12, within
/// the estimate; at slopes between, they vary along it and add up to less.
fn stretches_error([h, v]: [u32; 2]) -> f64 {
    boundary_error(((h as f64) * (h as f64) + (v as f64) * (v as f64)).sqrt())
}

/// The visible share from pixels alone: the weight of the pixels a triangle wins over the weight
/// of those it covers, or the centroid test for a triangle that covers none.
fn pixel_share(covered: f64, visible: f64, faces: &[ViewFace], x: DVec3, centroid: DVec3, size: f64) -> f64 {
    if covered > 0.0 {
        (visible / covered).min(1.0)
    } else if centroid_visible(faces, x, centroid, size) {
        1.0
    } else {
        0.0
    }
}

/// Whether a triangle too small to cover a pixel centre is seen: nothing in its centroid's pixel
/// lies more than two of its sizes nearer.
fn centroid_visible(faces: &[ViewFace], x: DVec3, centroid: DVec3, size: f64) -> bool {
    for face in faces {
        let q = to_camera(&face.frame, x, centroid);
        if q.z <= 0.0 {
            continue;
        }
        let p = project(q);
        let Some(pixel) = face.raster.pixel_at(p.s, p.t) else { continue };
        if face.raster.items[pixel] == EMPTY {
            return true;
        }
        let nearest = 1.0 / face.raster.depth[pixel];
        return nearest >= q.z - 2.0 * size;
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formfactor::analytic::VisibleRegion;
    use crate::formfactor::area::visible_factor;
    use crate::formfactor::occlusion::Occluders;
    use crate::lamp::{Resolution, SpiralCfl};
    use crate::lighting::{IlluminanceParams, SurfaceSource};

    /// The 23 W spiral at 8 quadrilaterals around, its tube emitting 1 lm/m².
    fn spiral() -> LightScene {
        let mut lamp = SpiralCfl::preset("23W").unwrap();
        lamp.resolution = Resolution::around(8);
        let mesh = lamp.mesh().unwrap();
        let tube = mesh.objects.iter().position(|o| o.name == crate::lamp::TUBE_OBJECT).unwrap() as u32;
        let e: Vec<f64> = mesh.triangle_object.iter().map(|&o| if o == tube { 1.0 } else { 0.0 }).collect();
        LightScene::new(&[SurfaceSource { mesh: &mesh, exitance: &e }], &[], vec![]).unwrap()
    }

    /// From above (down the coil, where the turns hide each other most), from the side, from below
    /// past the base, and obliquely close in.
    const POINTS: [(DVec3, DVec3); 4] = [
        (DVec3::new(0.0, 0.0, 1.0), DVec3::new(0.0, 0.0, -1.0)),
        (DVec3::new(0.6, 0.2, 0.08), DVec3::new(-1.0, 0.0, 0.0)),
        (DVec3::new(0.5, 0.0, -1.0), DVec3::Z),
        (DVec3::new(0.12, 0.05, 0.3), DVec3::new(-0.287_347_885_566_345_4, 0.0, -0.957_826_285_221_151_3)),
    ];

    /// Σ F over the emitting triangles by exact beam clipping.
    fn exact(scene: &LightScene, x: DVec3, n: DVec3) -> f64 {
        let occluders = Occluders::with_viewpoints(&scene.scene, Some(crate::geometry::Aabb::from_points([x])));
        let mut region = VisibleRegion::default();
        g_emitting(scene)
            .map(|t| {
                let tri = &scene.scene.triangles[t];
                visible_factor(&occluders, &mut region, x, n, tri, scene.scene.normals[t], t as u32)
            })
            .sum()
    }

    /// A spiral lamp shadowing itself: the focused view with every boundary triangle clipped
    /// against exact beam clipping.
    #[test]
    fn a_self_shadowing_spiral_matches_exact_beam_clipping() {
        let scene = spiral();
        let mut view = FocusedView::new(IlluminanceParams::default().resolution);
        for (x, n) in POINTS {
            let exact = exact(&scene, x, n);
            let mut focused = 0.0;
            view.factors(&scene, x, n, |_, f| focused += f);
            assert!(exact > 0.0);
            assert!((focused / exact - 1.0).abs() < 1e-4, "at {x}: focused {focused} against exact {exact}");
        }
    }

    /// The same spiral in projected coordinates (450 km east, 5,200 km north), every boundary
    /// triangle clipped: the visible pieces are taken back about the receiver, not to the world's
    /// coordinates (where a millimetre piece keeps few digits), so the values are those near the
    /// origin.
    #[test]
    fn a_self_shadowing_spiral_far_from_the_origin_gives_what_it_gives_near_it() {
        let mut lamp = SpiralCfl::preset("23W").unwrap();
        lamp.resolution = Resolution::around(8);
        let offset = DVec3::new(4.5e5, 5.2e6, 0.0);
        let mut far = lamp.mesh().unwrap();
        far.vertices.iter_mut().for_each(|v| *v += offset);
        let tube = far.objects.iter().position(|o| o.name == crate::lamp::TUBE_OBJECT).unwrap() as u32;
        let e: Vec<f64> = far.triangle_object.iter().map(|&o| if o == tube { 1.0 } else { 0.0 }).collect();
        let far = LightScene::new(&[SurfaceSource { mesh: &far, exitance: &e }], &[], vec![]).unwrap();
        let near = spiral();
        let resolution = IlluminanceParams::default().resolution;
        for (x, n) in POINTS {
            let (a, _) = FocusedView::with_tolerance(resolution, 1e-9).illuminance_and_error(&near, x, n);
            let (b, _) = FocusedView::with_tolerance(resolution, 1e-9).illuminance_and_error(&far, x + offset, n);
            // 2e-6 apart down the coil (the pixels fall a little differently, and what they decide
            // of an occluder thinner than a pixel stays), 5e-9 or less elsewhere; 3.4 % apart down
            // the coil with the pieces taken back to world coordinates.
            assert!((b / a - 1.0).abs() < 1e-5, "at {x}: {b} far off against {a} near the origin");
        }
    }

    /// The estimated error against the true one (exact beam clipping) on the self-shadowing spiral
    /// at coarse pixels, where the pixels alone are off by up to 2 %: at every tolerance down to
    /// 1e-3 the estimate is at least half the true error and the true error is within twice the
    /// tolerance; tightening the tolerance converges to the exact answer.
    #[test]
    fn the_estimated_error_covers_the_true_one_and_tightening_converges() {
        let scene = spiral();
        let mut points = POINTS.to_vec();
        points.push((DVec3::new(-0.7, 0.7, -0.2), DVec3::new(0.7, -0.7, 0.3).normalize()));
        let exact: Vec<f64> = points.iter().map(|&(x, n)| exact(&scene, x, n)).collect();
        let resolution = 64;
        let mut largest = Vec::new();
        for tolerance in [0.5, 3e-2, 1e-2, 3e-3, 1e-3, 1e-9] {
            let mut view = FocusedView::with_tolerance(resolution, tolerance);
            let mut worst: f64 = 0.0;
            for (&(x, n), &exact) in points.iter().zip(&exact) {
                let (f, estimate) = view.illuminance_and_error(&scene, x, n);
                let error = (f - exact).abs();
                worst = worst.max(error / exact);
                if tolerance < 1e-3 {
                    continue; // below the residual of the clipping itself (an occluder thinner than a pixel)
                }
                assert!(estimate >= error / 2.0, "tolerance {tolerance} at {x}: estimated {estimate}, true {error}");
                // The estimate is a few standard errors, not a bound: within it, doubled.
                assert!(error <= 2.0 * tolerance * exact, "tolerance {tolerance} at {x}: {f} against {exact}");
            }
            largest.push(worst);
        }
        assert!(largest[0] > 1e-2, "the pixels alone are off: {largest:?}");
        // Each tightening from 1e-2 on brings the largest error down, at 1e-3 below a tenth of the
        // pixels' alone (and within the tolerance checked above).
        assert!(largest[2..5].windows(2).all(|w| w[1] < w[0]), "tightening brings the error down: {largest:?}");
        assert!(largest[4] < largest[0] / 10.0, "tightening brings the error down: {largest:?}");
        // To the clipping's own residual at these coarse pixels (0.03 % here; an occluder narrower
        // than a pixel at the edge of a triangle's box can be missed).
        assert!(largest[5] < 5e-4, "and converges: {largest:?}");
    }

    /// A square blocker seen square-on under a square emitter, and turned by 45°: the sides of its
    /// image run with the pixel rows and columns, or along their diagonals, each side's pixel errors
    /// of one sign. The estimate covers the true error and the tolerance holds, with the pixels
    /// alone off by more than it.
    #[test]
    fn a_square_blocker_seen_square_on_meets_the_tolerance() {
        let mut emitter = crate::primitives::rectangle(1.0, 1.0, 1, 1).unwrap();
        emitter.transform(
            glam::DMat4::from_translation(DVec3::new(0.0, 0.0, 1.0))
                * glam::DMat4::from_rotation_x(std::f64::consts::PI),
        );
        let e = vec![1.0; emitter.len()];
        let (x, n) = (DVec3::ZERO, DVec3::Z);
        let resolution = IlluminanceParams::default().resolution;
        for turn in [0.0, 45f64.to_radians()] {
            let mut blocker = crate::primitives::rectangle(0.2, 0.2, 1, 1).unwrap();
            blocker.transform(
                glam::DMat4::from_translation(DVec3::new(0.0, 0.0, 0.5)) * glam::DMat4::from_rotation_z(turn),
            );
            let scene =
                LightScene::new(&[SurfaceSource { mesh: &emitter, exitance: &e }], &[&blocker], vec![]).unwrap();
            let exact = exact(&scene, x, n);
            let (pixels, _) = FocusedView::with_tolerance(resolution, 0.5).illuminance_and_error(&scene, x, n);
            assert!(
                (pixels / exact - 1.0).abs() > 1e-3,
                "turned {turn}: the pixels alone are off: {pixels} against {exact}"
            );
            for tolerance in [0.5, 1e-2, 3e-3, 1e-3] {
                let (f, estimate) =
                    FocusedView::with_tolerance(resolution, tolerance).illuminance_and_error(&scene, x, n);
                let error = (f - exact).abs();
                assert!(
                    estimate >= error / 2.0,
                    "turned {turn}, tolerance {tolerance}: estimated {estimate}, true {error}"
                );
                if tolerance < 0.5 {
                    assert!(
                        error <= 2.0 * tolerance * exact,
                        "turned {turn}, tolerance {tolerance}: {f} against {exact}"
                    );
                }
            }
        }
    }

    fn g_emitting(scene: &LightScene) -> impl Iterator<Item = usize> + '_ {
        scene.source.emitting.iter().map(|&t| t as usize)
    }
}
