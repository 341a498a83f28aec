//! The Guth position index p: how much less a glare source troubles an observer the farther it
//! lies from the line of sight.
//!
//! Above the line of sight p is CIE 117:1995 Table 4.1, read by bilinear interpolation in H/R and
//! T/R, where R is the source's distance along the line of sight, T its distance across it and H
//! its height above it. The table is the field in which CIE 117 counts a source: beyond it
//! (T/R > 3, H/R > 1.9, or a cell the table leaves blank) the source is left out of the sum, as
//! it is behind the observer (R ≤ 0).
//!
//! Below the line of sight, where the table says nothing, p is the Luckiesh–Guth formula of the
//! IES Lighting Handbook with the angle τ set to 90°, as Iwata and Osterhaus proposed (CIE 2010),
//! within the same lateral field T/R ≤ 3 (the two meet at the line of sight's level with a step:
//! at T/R = 3 the table gives 4.22, the formula 4.67):
//! ln p = (35.2 − 0.31889 τ − 1.22 e^(−2τ/9)) 10⁻³ σ + (21 + 0.26667 τ − 0.002963 τ²) 10⁻⁵ σ²,
//! σ the angle (degrees) between the line of sight and the direction to the source.
//!
//! The table's value at T/R = 2.7, H/R = 0.6 reads 7.50 in the published text, out of line with
//! its neighbours (7.00 above it, 7.08 below, 6.50 and 7.70 beside it): it is taken as the
//! misprint of 7.05 it evidently is.

use crate::geometry::DVec3;

/// Steps of the table in T/R (rows) and H/R (columns).
const STEP: f64 = 0.1;
const NAN: f64 = f64::NAN;

/// CIE 117:1995 Table 4.1: p by T/R (rows, 0 to 3.0) and H/R (columns, 0 to 1.9), NaN where the
/// table is blank.
#[rustfmt::skip]
const TABLE: [[f64; 20]; 31] = [
    [ 1.00,  1.26,  1.53,  1.90,  2.35,  2.86,  3.50,  4.20,  5.00,  6.00,  7.00,  8.10,  9.25, 10.35, 11.70, 13.15, 14.70, 16.20,   NAN,   NAN], // T/R = 0.0
    [ 1.05,  1.22,  1.46,  1.80,  2.20,  2.75,  3.40,  4.10,  4.80,  5.80,  6.80,  8.00,  9.10, 10.30, 11.60, 13.00, 14.60, 16.10,   NAN,   NAN], // T/R = 0.1
    [ 1.12,  1.30,  1.50,  1.80,  2.20,  2.66,  3.18,  3.88,  4.60,  5.50,  6.50,  7.60,  8.75,  9.85, 11.20, 12.70, 14.00, 15.70,   NAN,   NAN], // T/R = 0.2
    [ 1.22,  1.38,  1.60,  1.97,  2.25,  2.70,  3.25,  3.90,  4.60,  5.45,  6.45,  7.40,  8.40,  9.50, 10.85, 12.10, 13.70, 15.00,   NAN,   NAN], // T/R = 0.3
    [ 1.32,  1.47,  1.70,  1.96,  2.35,  2.80,  3.30,  3.90,  4.60,  5.40,  6.40,  7.30,  8.30,  9.40, 10.60, 11.90, 13.20, 14.60, 16.00,   NAN], // T/R = 0.4
    [ 1.43,  1.60,  1.82,  2.10,  2.48,  2.91,  3.40,  3.98,  4.70,  5.50,  6.40,  7.30,  8.30,  9.40, 10.50, 11.75, 13.00, 14.40, 15.70,   NAN], // T/R = 0.5
    [ 1.55,  1.72,  1.98,  2.30,  2.65,  3.10,  3.60,  4.10,  4.80,  5.50,  6.40,  7.35,  8.40,  9.40, 10.50, 11.70, 13.00, 14.10, 15.40,   NAN], // T/R = 0.6
    [ 1.70,  1.88,  2.12,  2.48,  2.87,  3.30,  3.78,  4.30,  4.88,  5.60,  6.50,  7.40,  8.50,  9.50, 10.50, 11.70, 12.85, 14.00, 15.20,   NAN], // T/R = 0.7
    [ 1.82,  2.00,  2.32,  2.70,  3.08,  3.50,  3.92,  4.50,  5.10,  5.75,  6.60,  7.50,  8.60,  9.50, 10.60, 11.75, 12.80, 14.00, 15.10,   NAN], // T/R = 0.8
    [ 1.96,  2.20,  2.54,  2.90,  3.30,  3.70,  4.20,  4.75,  5.30,  6.00,  6.75,  7.70,  8.70,  9.65, 10.75, 11.80, 12.90, 14.00, 15.00, 16.00], // T/R = 0.9
    [ 2.11,  2.40,  2.75,  3.10,  3.50,  3.91,  4.40,  5.00,  5.60,  6.20,  7.00,  7.90,  8.80,  9.75, 10.80, 11.90, 12.95, 14.00, 15.00, 16.00], // T/R = 1.0
    [ 2.30,  2.55,  2.92,  3.30,  3.72,  4.20,  4.70,  5.25,  5.80,  6.55,  7.20,  8.15,  9.00,  9.90, 10.95, 12.00, 13.00, 14.00, 15.00, 16.00], // T/R = 1.1
    [ 2.40,  2.75,  3.12,  3.50,  3.90,  4.35,  4.85,  5.50,  6.05,  6.70,  7.50,  8.30,  9.20, 10.00, 11.02, 12.10, 13.10, 14.00, 15.00, 16.00], // T/R = 1.2
    [ 2.55,  2.90,  3.30,  3.70,  4.20,  4.65,  5.20,  5.70,  6.30,  7.00,  7.70,  8.55,  9.35, 10.20, 11.20, 12.25, 13.20, 14.00, 15.00, 16.00], // T/R = 1.3
    [ 2.70,  3.10,  3.50,  3.90,  4.35,  4.85,  5.35,  5.85,  6.50,  7.25,  8.00,  8.70,  9.50, 10.40, 11.40, 12.40, 13.25, 14.05, 15.00, 16.00], // T/R = 1.4
    [ 2.85,  3.15,  3.65,  4.10,  4.55,  5.00,  5.50,  6.20,  6.80,  7.50,  8.20,  8.85,  9.70, 10.55, 11.50, 12.50, 13.30, 14.05, 15.02, 16.00], // T/R = 1.5
    [ 2.95,  3.40,  3.80,  4.25,  4.75,  5.20,  5.75,  6.30,  7.00,  7.65,  8.40,  9.00,  9.80, 10.80, 11.75, 12.60, 13.40, 14.20, 15.10, 16.00], // T/R = 1.6
    [ 3.10,  3.55,  4.00,  4.50,  4.90,  5.40,  5.95,  6.50,  7.20,  7.80,  8.50,  9.20, 10.00, 10.85, 11.85, 12.75, 13.45, 14.20, 15.10, 16.00], // T/R = 1.7
    [ 3.25,  3.70,  4.20,  4.65,  5.10,  5.60,  6.10,  6.75,  7.40,  8.00,  8.65,  9.35, 10.10, 11.00, 11.90, 12.80, 13.50, 14.20, 15.10, 16.00], // T/R = 1.8
    [ 3.43,  3.86,  4.30,  4.75,  5.20,  5.70,  6.30,  6.90,  7.50,  8.17,  8.80,  9.50, 10.20, 11.00, 12.00, 12.82, 13.55, 14.20, 15.10, 16.00], // T/R = 1.9
    [ 3.50,  4.00,  4.50,  4.90,  5.35,  5.80,  6.40,  7.10,  7.70,  8.30,  8.90,  9.60, 10.40, 11.10, 12.00, 12.85, 13.60, 14.30, 15.10, 16.00], // T/R = 2.0
    [ 3.60,  4.17,  4.65,  5.05,  5.50,  6.00,  6.60,  7.20,  7.82,  8.45,  9.00,  9.75, 10.50, 11.20, 12.10, 12.90, 13.70, 14.35, 15.10, 16.00], // T/R = 2.1
    [ 3.75,  4.25,  4.72,  5.20,  5.60,  6.10,  6.70,  7.35,  8.00,  8.55,  9.15,  9.85, 10.60, 11.30, 12.10, 12.90, 13.70, 14.40, 15.15, 16.00], // T/R = 2.2
    [ 3.85,  4.35,  4.80,  5.25,  5.70,  6.22,  6.80,  7.40,  8.10,  8.65,  9.30,  9.90, 10.70, 11.40, 12.20, 12.95, 13.70, 14.40, 15.20, 16.00], // T/R = 2.3
    [ 3.95,  4.40,  4.90,  5.35,  5.80,  6.30,  6.90,  7.50,  8.20,  8.80,  9.40, 10.00, 10.80, 11.50, 12.25, 13.00, 13.75, 14.45, 15.20, 16.00], // T/R = 2.4
    [ 4.00,  4.50,  4.96,  5.40,  5.85,  6.40,  6.95,  7.55,  8.25,  8.85,  9.50, 10.05, 10.85, 11.55, 12.30, 13.00, 13.80, 14.50, 15.25, 16.00], // T/R = 2.5
    [ 4.07,  4.55,  5.05,  5.47,  5.95,  6.46,  7.00,  7.65,  8.35,  8.95,  9.55, 10.10, 10.90, 11.60, 12.32, 13.00, 13.80, 14.50, 15.25, 16.00], // T/R = 2.6
    [ 4.10,  4.60,  5.10,  5.53,  6.00,  6.50,  7.05,  7.70,  8.40,  9.00,  9.60, 10.16, 10.92, 11.63, 12.35, 13.00, 13.80, 14.50, 15.25, 16.00], // T/R = 2.7
    [ 4.15,  4.62,  5.15,  5.56,  6.05,  6.55,  7.08,  7.73,  8.45,  9.05,  9.65, 10.20, 10.95, 11.65, 12.35, 13.00, 13.80, 14.50, 15.25, 16.00], // T/R = 2.8
    [ 4.20,  4.65,  5.17,  5.60,  6.07,  6.57,  7.12,  7.75,  8.50,  9.10,  9.70, 10.23, 10.95, 11.65, 12.35, 13.00, 13.80, 14.50, 15.25, 16.00], // T/R = 2.9
    [ 4.22,  4.67,  5.20,  5.65,  6.12,  6.60,  7.15,  7.80,  8.55,  9.12,  9.70, 10.23, 10.95, 11.65, 12.35, 13.00, 13.80, 14.50, 15.25, 16.00], // T/R = 3.0
];

/// The position index from CIE 117 Table 4.1 for a source at `h_r` = H/R ≥ 0 and `t_r` = |T/R|,
/// or `None` outside the table (the source is not counted).
pub fn table_position_index(h_r: f64, t_r: f64) -> Option<f64> {
    let t_r = t_r.abs();
    if !(h_r >= 0.0 && t_r.is_finite() && h_r.is_finite()) {
        return None;
    }
    let (rows, cols) = (TABLE.len(), TABLE[0].len());
    // On a node (within rounding), exactly on it.
    let snap = |x: f64| if (x - x.round()).abs() < 1e-9 { x.round() } else { x };
    let (fi, fj) = (snap(t_r / STEP), snap(h_r / STEP));
    if fi > (rows - 1) as f64 + 1e-9 || fj > (cols - 1) as f64 + 1e-9 {
        return None;
    }
    let i = (fi.floor() as usize).min(rows - 2);
    let j = (fj.floor() as usize).min(cols - 2);
    let (u, v) = ((fi - i as f64).clamp(0.0, 1.0), (fj - j as f64).clamp(0.0, 1.0));
    let corner = |di: usize, dj: usize, w: f64| if w == 0.0 { 0.0 } else { w * TABLE[i + di][j + dj] };
    let p = corner(0, 0, (1.0 - u) * (1.0 - v))
        + corner(1, 0, u * (1.0 - v))
        + corner(0, 1, (1.0 - u) * v)
        + corner(1, 1, u * v);
    p.is_finite().then_some(p)
}

/// The Luckiesh–Guth formula of the position index for a source at `sigma_deg` degrees from the
/// line of sight, in a plane at `tau_deg` degrees from the vertical plane through the line of
/// sight.
pub fn luckiesh_guth(tau_deg: f64, sigma_deg: f64) -> f64 {
    let (t, s) = (tau_deg, sigma_deg);
    let linear = (35.2 - 0.31889 * t - 1.22 * (-2.0 * t / 9.0).exp()) * 1e-3 * s;
    let quadratic = (21.0 + 0.26667 * t - 0.002963 * t * t) * 1e-5 * s * s;
    (linear + quadratic).exp()
}

/// How far a line of sight may tilt from the horizontal, degrees.
pub const MAX_TILT_DEG: f64 = 45.0;

/// An observer's line of sight and the vertical of its view, in which a source's place is told:
/// R along the line of sight, T across it, H in the vertical plane through it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewFrame {
    /// Unit line of sight.
    pub sight: DVec3,
    /// Unit vector across the line of sight, to the observer's right.
    pub across: DVec3,
    /// Unit vector up, perpendicular to the line of sight, in the vertical plane through it.
    pub up: DVec3,
}

impl ViewFrame {
    /// The frame of a line of sight `sight` (any length), with the world's +z as up; `None` for a
    /// line of sight that is zero, not finite or more than [`MAX_TILT_DEG`] from the horizontal
    /// (the position index was drawn for a line of sight near it).
    pub fn new(sight: DVec3) -> Option<Self> {
        let sight = sight.normalize_or_zero();
        let up = DVec3::Z - sight * sight.z;
        if sight == DVec3::ZERO || !sight.is_finite() || sight.z.abs() > MAX_TILT_DEG.to_radians().sin() + 1e-12 {
            return None;
        }
        let up = up.normalize();
        Some(ViewFrame { sight, across: sight.cross(up), up })
    }

    /// The position index of a source in direction `direction` from the eye (any length), or
    /// `None` where CIE 117 does not count it (behind the eye, beyond the table, a zero direction).
    pub fn position_index(&self, direction: DVec3) -> Option<f64> {
        let (r, t, h) = (direction.dot(self.sight), direction.dot(self.across), direction.dot(self.up));
        if r.is_nan() || r <= 0.0 {
            return None;
        }
        if h >= 0.0 {
            return table_position_index(h / r, t / r);
        }
        // The table's lateral field, T/R ≤ 3, holds below the line of sight too.
        if (t / r).abs() > 3.0 + 1e-9 {
            return None;
        }
        let sigma = direction.angle_between(self.sight).to_degrees();
        Some(luckiesh_guth(90.0, sigma))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_read_at_its_nodes_and_between_them() {
        assert_eq!(table_position_index(0.0, 0.0), Some(1.0));
        assert_eq!(table_position_index(1.0, 0.0), Some(7.0));
        assert_eq!(table_position_index(0.5, 1.0), Some(3.91));
        assert_eq!(table_position_index(0.0, 3.0), Some(4.22));
        assert_eq!(table_position_index(1.9, 3.0), Some(16.0));
        // Halfway between H/R 0.5 and 0.6 on the line of sight's vertical plane.
        assert!((table_position_index(0.55, 0.0).unwrap() - (2.86 + 3.50) / 2.0).abs() < 1e-12);
        // The sign of T does not matter.
        assert_eq!(table_position_index(0.3, -0.7), table_position_index(0.3, 0.7));
        // Beyond the table and in its blank cells, the source is not counted.
        assert_eq!(table_position_index(0.5, 3.01), None);
        assert_eq!(table_position_index(1.95, 1.0), None);
        assert_eq!(table_position_index(1.85, 0.0), None);
        assert_eq!(table_position_index(-0.1, 0.0), None);
        assert_eq!(table_position_index(f64::NAN, 0.0), None);
    }

    #[test]
    fn the_table_agrees_with_the_luckiesh_guth_formula_it_was_drawn_from() {
        // A check of every cell's transcription against the formula: they differ by up to 12 %
        // (the table was smoothed from the observations), so this catches a misread leading
        // digit; the smoothness test below catches smaller slips.
        let mut worst: f64 = 0.0;
        for (i, row) in TABLE.iter().enumerate() {
            for (j, &p) in row.iter().enumerate() {
                if p.is_nan() {
                    continue;
                }
                let (t_r, h_r) = (i as f64 * STEP, j as f64 * STEP);
                let d = DVec3::new(t_r, 1.0, h_r);
                let sigma = d.angle_between(DVec3::Y).to_degrees();
                // τ: the angle of the plane through the line of sight and the source from the vertical.
                let tau = if t_r == 0.0 && h_r == 0.0 { 0.0 } else { t_r.atan2(h_r).to_degrees() };
                let rel = (p / luckiesh_guth(tau, sigma) - 1.0).abs();
                assert!(rel < 0.12, "T/R {t_r:.1}, H/R {h_r:.1}: table {p}, formula {}", luckiesh_guth(tau, sigma));
                worst = worst.max(rel);
            }
        }
        assert!(worst > 0.01, "{worst}");
    }

    #[test]
    fn every_inner_cell_lies_near_the_mean_of_its_four_neighbours() {
        // The table is smooth: within 4 % of its neighbours' mean everywhere (3.9 % the most). The
        // published 7.50 at T/R 2.7, H/R 0.6 is 5.7 % off, as a misread digit would be.
        let check = |table: &[[f64; 20]; 31]| {
            let mut worst: (f64, usize, usize) = (0.0, 0, 0);
            for i in 1..table.len() - 1 {
                for j in 1..table[0].len() - 1 {
                    let n = [table[i - 1][j], table[i + 1][j], table[i][j - 1], table[i][j + 1]];
                    if table[i][j].is_nan() || n.iter().any(|v| v.is_nan()) {
                        continue;
                    }
                    let off = (table[i][j] - n.iter().sum::<f64>() / 4.0).abs() / table[i][j];
                    if off > worst.0 {
                        worst = (off, i, j);
                    }
                }
            }
            worst
        };
        let (off, i, j) = check(&TABLE);
        assert!(off < 0.04, "T/R {:.1}, H/R {:.1}: {off}", i as f64 * STEP, j as f64 * STEP);
        let mut printed = TABLE;
        printed[27][6] = 7.50;
        assert_eq!(check(&printed).1, 27);
        assert!(check(&printed).0 > 0.05);
    }

    #[test]
    fn a_view_frame_places_sources_about_the_line_of_sight() {
        let f = ViewFrame::new(DVec3::new(0.0, 2.0, 0.0)).unwrap();
        assert_eq!(f.up, DVec3::Z);
        assert_eq!(f.across, DVec3::X);
        // Straight ahead: 1; up at 45° ahead: 7; behind: not counted.
        assert_eq!(f.position_index(DVec3::Y), Some(1.0));
        assert_eq!(f.position_index(DVec3::new(0.0, 1.0, 1.0)), Some(7.0));
        assert_eq!(f.position_index(DVec3::new(0.0, -1.0, 1.0)), None);
        // Left and right alike.
        assert_eq!(f.position_index(DVec3::new(-0.5, 1.0, 0.2)), f.position_index(DVec3::new(0.5, 1.0, 0.2)));
        // Below the line of sight a source troubles more than as far above it (Iwata's finding),
        // and more the closer it is to the line of sight.
        let below = f.position_index(DVec3::new(0.0, 1.0, -0.5)).unwrap();
        let above = f.position_index(DVec3::new(0.0, 1.0, 0.5)).unwrap();
        assert!(below > 1.0 && below < above, "{below} {above}");
        assert!(f.position_index(DVec3::new(0.0, 1.0, -0.2)).unwrap() < below);
        assert_eq!(f.position_index(DVec3::new(3.1, 1.0, -0.2)), None);
        // A tilted line of sight: up stays in the vertical plane through it.
        let tilted = ViewFrame::new(DVec3::new(0.0, 1.0, -1.0)).unwrap();
        assert!((tilted.up - DVec3::new(0.0, 1.0, 1.0).normalize()).length() < 1e-12);
        assert_eq!(ViewFrame::new(DVec3::Z), None);
        assert_eq!(ViewFrame::new(DVec3::new(0.0, 1e-9, 1.0)), None);
        assert_eq!(ViewFrame::new(DVec3::new(0.0, 1.0, -1.01)), None);
        assert_eq!(ViewFrame::new(DVec3::ZERO), None);
    }
}
