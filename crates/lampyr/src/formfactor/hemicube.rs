//! The hemicube (Cohen & Greenberg 1985, "The hemi-cube: a radiosity solution for complex
//! environments", SIGGRAPH '85): the scene is projected with a z-buffer onto the five faces of half a
//! cube centred on the point, and each pixel that sees a triangle's front side adds its delta form
//! factor to that triangle.
//!
//! Cube frame: z along the normal, x and y the tangent and bitangent of
//! [`orthonormal_basis`](crate::geometry::orthonormal_basis) of the normal turned about it by a
//! fixed angle, atan(1/φ) = 31.7° with φ the golden ratio ([`hemicube_axes`]): the cube's turn is
//! a fixed function of the normal, so the same normal always gives the same pixels. The top face is
//! the square [−1, 1]² of the plane z = 1, N × N pixels; the four side faces are the rectangles
//! [−1, 1] × [0, 1] of the planes x = ±1 and y = ±1, N × N/2 pixels each: 3N² pixels of edge 2/N
//! in all, 12 units of area.
//!
//! A pixel counts when the ray through its centre meets a triangle (see the rasteriser for the
//! fill rule, which gives a pixel centre on an edge shared by two triangles to exactly one). The
//! turn keeps such ties away from meshes aligned with the frame: the orthonormal basis of an axis
//! normal is made of axes, so without it the grid lines of a room's walls through the point would
//! run along the rows and diagonals of pixel centres, each line of them given wholly to one side.

use super::point::PointFormFactor;
use super::raster::{Face, Partition, WeightedFaces};
use crate::geometry::DVec3;
use crate::Scene;
use std::f64::consts::PI;

/// How the hemicube turns covered pixels into form factors.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Weighting {
    /// Each pixel weighs its delta form factor ([`delta_form_factor_top`], [`delta_form_factor_side`]),
    /// the weights scaled to sum to 1 (Cohen & Greenberg 1985).
    DeltaFormFactor,
    /// Each pixel weighs the same, 1/(3N²): the form factor is the covered share of the hemicube's
    /// surface, "the ratio of the projection of the emitting surface on the hemicube to the area of
    /// the hemicube, the sum of its five faces" (Dashkevich & Anisimov 2013), counted in pixels.
    ///
    /// Biased: it ignores that the cosine at the point and the projection's foreshortening make the
    /// pixels near the normal weigh up to 12/π ≈ 3.8 times the mean and those at the horizon nothing.
    /// Surfaces near the normal are under-counted, surfaces near the horizon over-counted; a closed
    /// surround still sums to 1. Measured at N = 256 (`examples/point_accuracy.rs`):
    ///
    /// | case (normal +z, targets facing the point) | exact F | pixel count | ratio |
    /// |---|---|---|---|
    /// | coaxial disk (512-gon) r/h = 0.25 | 0.058 82 | 0.016 42 | 0.279 |
    /// | coaxial disk r/h = 1 | 0.499 99 | 0.261 78 | 0.524 |
    /// | coaxial disk r/h = 4 | 0.941 18 | 0.808 84 | 0.859 |
    /// | unit square at height 1, under a corner | 0.138 53 | 0.079 73 | 0.576 |
    /// | walls x, y = ±1, 0 ≤ z ≤ 1 (to the horizon) | 0.445 87 | 0.681 09 | 1.528 |
    ///
    /// (Walls turned as the cube is, its side faces exactly, are over-counted by 1.495: 2/3
    /// against 0.445 87.)
    ///
    /// For a coaxial disk with r ≤ h the projection lies on the top face: pixel count gives
    /// π r²/(12 h²) against the exact r²/(h² + r²), a ratio (π/12)(1 + r²/h²) → 0.262 for small disks.
    PixelCount,
}

/// Delta form factor of a top-face pixel of area `area` centred at (x, y) on the plane z = 1:
/// ΔF = ΔA / (π (x² + y² + 1)²) (Cohen & Greenberg 1985). `area` in face units², ΔF dimensionless.
#[inline]
pub fn delta_form_factor_top(x: f64, y: f64, area: f64) -> f64 {
    let r2 = x * x + y * y + 1.0;
    area / (PI * r2 * r2)
}

/// Delta form factor of a side-face pixel of area `area` centred at height z over the tangent plane
/// and at y across, on the plane x = 1: ΔF = z ΔA / (π (y² + z² + 1)²) (Cohen & Greenberg 1985).
#[inline]
pub fn delta_form_factor_side(y: f64, z: f64, area: f64) -> f64 {
    let r2 = y * y + z * z + 1.0;
    z * area / (PI * r2 * r2)
}

/// The hemicube point method; keeps its item buffer and weights between calls (one per thread).
pub struct Hemicube {
    resolution: usize,
    weighting: Weighting,
    faces: WeightedFaces,
    unnormalised_sum: f64,
}

impl Hemicube {
    /// A hemicube with `resolution` pixels along the top face's edge, rounded up to an even number of
    /// at least 2 (the side faces are half as tall). With [`Weighting::DeltaFormFactor`] the delta
    /// form factors are scaled by the reciprocal of their sum ([`Hemicube::unnormalised_sum`]) so
    /// that a closed surround gives exactly 1.
    ///
    /// The unnormalised sum (the midpoint rule for ∫cosθ dω/π = 1 over the hemisphere) exceeds 1 by
    /// 0.542/N² (measured): 1.000 530 at N = 32, 1.000 033 at N = 128, 1.000 008 3 at N = 256,
    /// 1.000 000 52 at N = 1024.
    pub fn new(resolution: usize, weighting: Weighting) -> Hemicube {
        let n = Hemicube::rounded_resolution(resolution);
        let faces = hemicube_faces(n);
        let pixel_area = (2.0 / n as f64).powi(2);
        let mut faces = WeightedFaces::new(faces, Partition::Hemicube(hemicube_axes()), |k, u, v| {
            if k == 0 {
                delta_form_factor_top(u, v, pixel_area)
            } else {
                delta_form_factor_side(u, v, pixel_area)
            }
        });
        let unnormalised_sum = faces.weight_sum();
        match weighting {
            Weighting::DeltaFormFactor => faces.normalise(),
            Weighting::PixelCount => {
                let share = 1.0 / (3 * n * n) as f64;
                faces.weights.iter_mut().for_each(|w| *w = share);
            }
        }
        Hemicube { resolution: n, weighting, faces, unnormalised_sum }
    }

    /// The resolution a hemicube asked for `resolution` has: rounded up to an even number of at
    /// least 2.
    pub fn rounded_resolution(resolution: usize) -> usize {
        resolution.max(2).next_multiple_of(2)
    }

    /// Pixels along the top face's edge (N).
    pub fn resolution(&self) -> usize {
        self.resolution
    }

    pub fn weighting(&self) -> Weighting {
        self.weighting
    }

    /// Sum of the delta form factors of all 3N² pixels before scaling (dimensionless, just below 1).
    pub fn unnormalised_sum(&self) -> f64 {
        self.unnormalised_sum
    }

    /// The weight of every pixel as used: top face first (row by row, N × N), then the faces
    /// +x, −x, +y, −y (N × N/2 each).
    pub fn weights(&self) -> &[f64] {
        &self.faces.weights
    }
}

impl Hemicube {
    /// The form factors from the differential area at `point` with unit `normal` to each side of
    /// every triangle it sees: `sink(triangle, front, factor)`, `front` false where the triangle is
    /// seen from behind. The factors of one call add up to the share of the hemisphere that meets
    /// the scene (1 in a closed enclosure); what is left sees nothing.
    pub fn sided_factors(&mut self, scene: &Scene, point: DVec3, normal: DVec3, sink: &mut dyn FnMut(u32, bool, f64)) {
        self.faces.sided_factors(scene, point, normal, sink);
    }
}

impl PointFormFactor for Hemicube {
    fn point_factors(&mut self, scene: &Scene, point: DVec3, normal: DVec3, sink: &mut dyn FnMut(u32, f64)) {
        self.faces.point_factors(scene, point, normal, sink);
    }
}

/// Tangent of the hemicube's turn about the normal, from the local frame's tangent: 1/φ, φ the
/// golden ratio (a turn of 31.7°), the slope worst approximated by fractions of small whole
/// numbers. A line through the top face's centre meets pixel centres only where its slope is a
/// ratio of odd numbers, as the diagonals' 1 is: an edge through the eye along the frame's
/// diagonals then runs along none, and edges along the tangent or bitangent away from the eye
/// cross the rows of pixel centres instead of running along one.
const TURN_TANGENT: f64 = 0.618_033_988_749_894_9;

/// The hemicube's x and y axes in the local frame (tangent, bitangent, normal): the tangent and
/// bitangent turned about the normal by atan([`TURN_TANGENT`]).
pub(crate) fn hemicube_axes() -> [DVec3; 2] {
    let c = 1.0 / (1.0 + TURN_TANGENT * TURN_TANGENT).sqrt();
    let s = TURN_TANGENT * c;
    [DVec3::new(c, s, 0.0), DVec3::new(-s, c, 0.0)]
}

/// The five faces of a hemicube with `n` (even) pixels along the top face's edge, turned about
/// the normal as [`hemicube_axes`].
pub(crate) fn hemicube_faces(n: usize) -> Vec<Face> {
    let pixel = 2.0 / n as f64;
    let [x, y] = hemicube_axes();
    let top = Face { to_face: [x, y, DVec3::Z], columns: n, rows: n, u_min: -1.0, v_min: -1.0, pixel };
    // Side faces: u across, v up the normal (z), w outwards.
    let side = |u: DVec3, w: DVec3| Face {
        to_face: [u, DVec3::Z, w],
        columns: n,
        rows: n / 2,
        u_min: -1.0,
        v_min: 0.0,
        pixel,
    };
    vec![top, side(y, x), side(-y, -x), side(-x, y), side(x, -y)]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formfactor::closed_form;
    use crate::formfactor::test_scenes::*;

    fn single(method: &mut dyn PointFormFactor, scene: &Scene) -> f64 {
        factors_per_mesh(method, scene, DVec3::ZERO, DVec3::Z).iter().sum()
    }

    #[test]
    fn delta_factors_sum_to_one_and_are_symmetric() {
        for n in [32, 64, 256] {
            let cube = Hemicube::new(n, Weighting::DeltaFormFactor);
            let sum: f64 = cube.weights().iter().sum();
            assert!((sum - 1.0).abs() < 1e-12, "{n}: {sum}");
            // The midpoint rule's excess is 0.542/N².
            let excess = (cube.unnormalised_sum() - 1.0) * (n * n) as f64;
            assert!((excess - 0.542).abs() < 0.002, "{n}: {excess}");
            let w = cube.weights();
            // Top face: symmetric in x ↔ −x, y ↔ −y and x ↔ y.
            let top = |i: usize, j: usize| w[j * n + i];
            for j in 0..n {
                for i in 0..n {
                    assert_eq!(top(i, j), top(n - 1 - i, j));
                    assert_eq!(top(i, j), top(i, n - 1 - j));
                    assert!((top(i, j) - top(j, i)).abs() <= 1e-15 * top(i, j));
                }
            }
            // Side faces: all four alike, symmetric across, and matching the top face along the edge
            // where they meet up to the cosine (the top's row at the edge against the side's top row).
            let side = n * n / 2;
            for k in 1..4 {
                assert_eq!(&w[n * n..n * n + side], &w[n * n + k * side..n * n + (k + 1) * side]);
            }
            for j in 0..n / 2 {
                for i in 0..n {
                    assert_eq!(w[n * n + j * n + i], w[n * n + j * n + (n - 1 - i)]);
                }
            }
        }
        // The unnormalised sum converges to 1.
        let raw = Hemicube::new(1024, Weighting::DeltaFormFactor).unnormalised_sum();
        assert!((raw - 1.0).abs() < 6e-7, "{raw}");
    }

    #[test]
    fn corner_square_matches_the_closed_form() {
        let exact = closed_form::parallel_rectangle_corner(1.0, 1.0, 1.0);
        let square = rectangle(0.0, 0.0, 1.0, 1.0, 1.0, 1, true);
        let s = scene(&[&square]);
        let err = |n| (single(&mut Hemicube::new(n, Weighting::DeltaFormFactor), &s) - exact).abs() / exact;
        let (coarse, fine) = (err(64), err(256));
        assert!(fine < coarse, "{coarse} {fine}");
        assert!(fine < 0.005, "{fine}");
    }

    #[test]
    fn coaxial_disk_matches_the_closed_form_and_converges() {
        let (h, r, sides) = (1.0, 1.0, 512);
        let d = disk(h, r, sides, true);
        let exact = disk_exact(h, r, sides);
        assert!((exact - closed_form::coaxial_disk(h, r)).abs() < 2e-5);
        let s = scene(&[&d]);
        let err = |n| (single(&mut Hemicube::new(n, Weighting::DeltaFormFactor), &s) - exact).abs() / exact;
        let (coarse, default, fine) = (err(64), err(256), err(1024));
        // (Edge aliasing is erratic below 1e-4: 256 and 1024 give −3e-5 and +2e-5.)
        assert!(default < coarse && fine < coarse, "{coarse} {default} {fine}");
        assert!(default < 0.005, "{default}");
        // A disk seen near the horizon (mostly on the side faces).
        let (h, r) = (0.25, 2.0);
        let d = disk(h, r, sides, true);
        let exact = disk_exact(h, r, sides);
        let f = single(&mut Hemicube::new(256, Weighting::DeltaFormFactor), &scene(&[&d]));
        assert!((f - exact).abs() / exact < 0.005, "{f} vs {exact}");
    }

    #[test]
    fn blocker_takes_its_shadow_and_back_faces_block_without_counting() {
        // Target: disk of radius 1 at height 1. Blocker: disk of radius 0.25 at height 0.5, whose
        // shadow on the target is the disk of radius 0.5 (similar triangles, same polygon angles).
        let sides = 256;
        let target = disk(1.0, 1.0, sides, true);
        let visible = disk_exact(1.0, 1.0, sides) - disk_exact(1.0, 0.5, sides);
        let blocker_front = disk(0.5, 0.25, sides, true);
        let blocker_exact = disk_exact(0.5, 0.25, sides);
        let mut cube = Hemicube::new(256, Weighting::DeltaFormFactor);
        let s = scene(&[&target, &blocker_front]);
        let f = factors_per_mesh(&mut cube, &s, DVec3::ZERO, DVec3::Z);
        assert!((f[0] - visible).abs() / visible < 0.005, "{} vs {visible}", f[0]);
        assert!((f[1] - blocker_exact).abs() / blocker_exact < 0.01, "{} vs {blocker_exact}", f[1]);
        // The same blocker facing away: it counts for nothing, yet the target loses the same part.
        let blocker_back = disk(0.5, 0.25, sides, false);
        let s = scene(&[&target, &blocker_back]);
        let g = factors_per_mesh(&mut cube, &s, DVec3::ZERO, DVec3::Z);
        assert_eq!(g[1], 0.0);
        assert_eq!(g[0], f[0]);
    }

    #[test]
    fn closed_box_sums_to_exactly_one() {
        let b = inward_box(DVec3::new(-1.0, -1.5, 0.0), DVec3::new(2.0, 1.0, 1.7), 3);
        let s = scene(&[&b]);
        for weighting in [Weighting::DeltaFormFactor, Weighting::PixelCount] {
            let mut cube = Hemicube::new(64, weighting);
            // On the floor (its own triangles are in the tangent plane), and floating with a tilted normal.
            for (point, normal) in [
                (DVec3::new(0.3, -0.2, 0.0), DVec3::Z),
                (DVec3::new(0.5, 0.0, 0.0), DVec3::Z),
                (DVec3::new(0.2, 0.1, 0.8), DVec3::new(1.0, -2.0, 3.0).normalize()),
                (DVec3::new(0.0, 0.0, 0.85), DVec3::new(0.0, 1.0, 0.0)),
            ] {
                let total: f64 = factors_per_mesh(&mut cube, &s, point, normal).iter().sum();
                assert!((total - 1.0).abs() < 1e-12, "{weighting:?} {point} {normal}: {total}");
            }
        }
    }

    #[test]
    fn a_diagonal_over_the_eye_splits_its_square_evenly() {
        // A square above the point cut along its diagonal over the point: the two triangles are
        // images of each other under a half-turn about the normal, as the pixel grid is, so each
        // pixel of one has its image in the other, except the pixels whose centres lie on the
        // diagonal. On an unturned cube the diagonal runs through a whole line of them, all given
        // to one triangle: 2.1 % more to it at N = 64, 1.1 % at 128, 0.53 % at 256 (measured).
        let a = 0.8;
        // Wound clockwise seen from above: facing down, towards the point.
        let square = [
            vec![DVec3::new(-a, -a, 1.0), DVec3::new(a, a, 1.0), DVec3::new(a, -a, 1.0)],
            vec![DVec3::new(-a, -a, 1.0), DVec3::new(-a, a, 1.0), DVec3::new(a, a, 1.0)],
        ];
        let s = scene(&[&mesh_of(&square[..1]), &mesh_of(&square[1..])]);
        for n in [64, 128, 256] {
            let mut cube = Hemicube::new(n, Weighting::DeltaFormFactor);
            let f = factors_per_mesh(&mut cube, &s, DVec3::ZERO, DVec3::Z);
            let exact = closed_form::parallel_rectangle_corner(a, a, 1.0);
            assert!((f[0] + f[1] - 4.0 * exact).abs() < 2e-3 * 4.0 * exact, "N = {n}: {f:?} against {}", 4.0 * exact);
            let imbalance = (f[0] - f[1]).abs() / (f[0] + f[1]);
            assert!(imbalance < 5e-4, "N = {n}: {f:?}, {imbalance:.2e} more to one");
        }
    }

    #[test]
    fn a_gridded_room_loses_no_pixel() {
        // A closed room's walls cut into a grid of cells, hemicubes at cells' centres and corners
        // on every wall: every pixel sees a triangle (the fill rule gives a pixel centre on an
        // edge two triangles share to one of them), so no hemicube sums to less than 1.
        let size = DVec3::new(4.0, 3.0, 2.5);
        let room = crate::primitives::box_mesh(size, [16, 12, 10], crate::primitives::Facing::Inward).unwrap();
        let s = scene(&[&room]);
        let n = 128;
        let mut cube = Hemicube::new(n, Weighting::PixelCount);
        let pixel = 1.0 / (3 * n * n) as f64;
        let mut lost = 0.0f64;
        for patch in crate::patch::patches(&room).iter().step_by(3) {
            let corner = patch.polygons[0][0];
            for p in [patch.centroid, corner, (patch.centroid + corner) * 0.5] {
                let inside = (0..3).all(|a| p[a].abs() < 0.5 * size[a] - 1e-9 || patch.normal[a] != 0.0);
                if !inside {
                    continue; // on an edge of the room, which then sees only part of it
                }
                let total: f64 = factors_per_mesh(&mut cube, &s, p, patch.normal).iter().sum();
                lost = lost.max((1.0 - total) / pixel);
            }
        }
        assert!(lost < 0.5, "a hemicube lost {lost} pixels");
    }

    #[test]
    fn triangles_below_the_tangent_plane_count_only_their_upper_part() {
        // A square wall standing across the tangent plane, from z = −1 to z = 1, at x = 1 facing the
        // point: only its upper half counts, which is the corner-rectangle case turned on its side
        // (height 1 across y ∈ [−1, 1]: two corner rectangles 1 × 1 at distance 1, seen sideways).
        let wall = mesh_of(&[vec![
            DVec3::new(1.0, -1.0, -1.0),
            DVec3::new(1.0, -1.0, 1.0),
            DVec3::new(1.0, 1.0, 1.0),
            DVec3::new(1.0, 1.0, -1.0),
        ]]);
        let upper = [
            DVec3::new(1.0, -1.0, 0.0),
            DVec3::new(1.0, -1.0, 1.0),
            DVec3::new(1.0, 1.0, 1.0),
            DVec3::new(1.0, 1.0, 0.0),
        ];
        let exact = closed_form::polygon(DVec3::ZERO, DVec3::Z, &upper);
        let f = single(&mut Hemicube::new(256, Weighting::DeltaFormFactor), &scene(&[&wall]));
        assert!((f - exact).abs() / exact < 0.005, "{f} vs {exact}");
        // Wholly below the tangent plane: nothing.
        let below = rectangle(-1.0, -1.0, 1.0, 1.0, -0.5, 2, false);
        assert_eq!(
            factors_per_mesh(
                &mut Hemicube::new(32, Weighting::DeltaFormFactor),
                &scene(&[&below]),
                DVec3::ZERO,
                DVec3::Z
            ),
            [0.0]
        );
    }

    #[test]
    fn pixel_count_bias_is_as_documented() {
        let sides = 512;
        let mut count = Hemicube::new(256, Weighting::PixelCount);
        // A disk with r = h lies on the top face: π r²/(12 h²) = π/12 against the exact 1/2.
        let d = disk(1.0, 1.0, sides, true);
        let f = single(&mut count, &scene(&[&d]));
        // (The 512-gon's area is the disk's to 3e-5; a circle of 128 pixels' radius counts its area to
        // about a pixel per pixel of radius.)
        assert!((f - PI / 12.0).abs() < 5e-4, "{f}");
        assert!(f < 0.53 * disk_exact(1.0, 1.0, sides));
        // Walls to the horizon: the four side faces of a unit cube turned as the hemicube is (its
        // side faces), over-counted by half.
        let [x, y] = hemicube_axes();
        let walls: Vec<Vec<DVec3>> = [(x, y), (-x, -y), (y, -x), (-y, x)]
            .iter()
            .map(|&(w, u)| vec![w - u, w - u + DVec3::Z, w + u + DVec3::Z, w + u])
            .collect();
        let walls = mesh_of(&walls);
        let s = scene(&[&walls]);
        let f = single(&mut count, &s);
        assert!((f - 2.0 / 3.0).abs() < 1e-12, "{f}");
        let exact = 1.0 - 4.0 * closed_form::parallel_rectangle_corner(1.0, 1.0, 1.0);
        let g = single(&mut Hemicube::new(256, Weighting::DeltaFormFactor), &s);
        assert!((g - exact).abs() < 1e-4, "{g} vs {exact}");
        assert!(f / exact > 1.49 && f / exact < 1.50);
    }

    #[test]
    fn resolution_is_rounded_to_even_and_results_are_deterministic() {
        assert_eq!(Hemicube::new(7, Weighting::DeltaFormFactor).resolution(), 8);
        assert_eq!(Hemicube::new(0, Weighting::DeltaFormFactor).resolution(), 2);
        let d = disk(1.0, 0.7, 64, true);
        let s = scene(&[&d]);
        let normal = DVec3::new(0.1, 0.2, 1.0).normalize();
        let mut a = Vec::new();
        let mut b = Vec::new();
        Hemicube::new(128, Weighting::DeltaFormFactor)
            .point_factors(&s, DVec3::ZERO, normal, &mut |t, f| a.push((t, f)));
        let mut cube = Hemicube::new(128, Weighting::DeltaFormFactor);
        cube.point_factors(&s, DVec3::new(5.0, 5.0, 5.0), DVec3::Z, &mut |_, _| {});
        cube.point_factors(&s, DVec3::ZERO, normal, &mut |t, f| b.push((t, f)));
        assert_eq!(a, b);
        let mut ids: Vec<u32> = a.iter().map(|&(t, _)| t).collect();
        ids.sort_unstable();
        ids.dedup();
        assert_eq!(ids.len(), a.len(), "each triangle reported once");
    }
}
