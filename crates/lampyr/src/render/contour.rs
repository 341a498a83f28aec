//! Iso-lines of a field sampled on a regular grid, by marching squares (Lorensen & Cline 1987 in
//! two dimensions), and the choice of their levels.
//!
//! The field is known at nodes (i, j), i < nx, j < ny, stored row-major as `values[i + nx j]`. Each
//! square of four neighbouring nodes is classified by which corners are at or above the level; the
//! iso-line crosses each edge whose ends differ, at the point where the linear interpolation along
//! that edge equals the level. The two ambiguous (saddle) cases are decided by the mean of the four
//! corners, the value of the bilinear interpolant at the square's centre. Squares with a NaN corner
//! are skipped. Segments are in node coordinates: (i, j) is node (i, j).

use super::ticks::{nice_step, ticks_with_step};

/// A segment of an iso-line from one point to another, node coordinates.
pub type Segment = [(f64, f64); 2];

/// The segments of the iso-line `field = level` over the grid, in node coordinates, square by
/// square (i fastest). Fewer than 2 nodes along a side give none.
pub fn iso_segments(values: &[f64], nx: usize, ny: usize, level: f64) -> Vec<Segment> {
    let mut segments = Vec::new();
    if nx < 2 || ny < 2 || values.len() < nx * ny || !level.is_finite() {
        return segments;
    }
    let at = |i: usize, j: usize| values[i + nx * j];
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            // Corners counter-clockwise from (i, j): 0 (i, j), 1 (i+1, j), 2 (i+1, j+1), 3 (i, j+1).
            let corner = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
            if corner.iter().any(|v| v.is_nan()) {
                continue;
            }
            let case = corner.iter().enumerate().fold(0, |c, (k, &v)| c | (usize::from(v >= level) << k));
            if case == 0 || case == 15 {
                continue;
            }
            let position = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
            // The crossing on edge e, from corner e to corner e + 1.
            let crossing = |edge: usize| {
                let (a, b) = (edge, (edge + 1) % 4);
                let t = (level - corner[a]) / (corner[b] - corner[a]);
                let (pa, pb) = (position[a], position[b]);
                (i as f64 + pa.0 + t * (pb.0 - pa.0), j as f64 + pa.1 + t * (pb.1 - pa.1))
            };
            // The edges next to corner k are k − 1 (from corner k − 1 to k) and k (from k to k + 1).
            let cut_corner = |k: usize| [crossing((k + 3) % 4), crossing(k)];
            match case.count_ones() {
                // One corner differs from the other three: cut it off.
                1 => segments.push(cut_corner((0..4).find(|&k| (case >> k) & 1 == 1).unwrap_or(0))),
                3 => segments.push(cut_corner((0..4).find(|&k| (case >> k) & 1 == 0).unwrap_or(0))),
                // A saddle: the corners on the centre's side are joined through the middle.
                _ if case == 5 || case == 10 => {
                    let centre_above = corner.iter().sum::<f64>() / 4.0 >= level;
                    let corner_zero_above = case == 5;
                    let isolated = if centre_above == corner_zero_above { [1, 3] } else { [0, 2] };
                    segments.push(cut_corner(isolated[0]));
                    segments.push(cut_corner(isolated[1]));
                }
                // Corners k and k + 1 above: the line crosses the edges before k and after k + 1.
                _ => {
                    let k = (0..4).find(|&k| (case >> k) & 1 == 1 && (case >> ((k + 1) % 4)) & 1 == 1).unwrap_or(0);
                    segments.push([crossing((k + 3) % 4), crossing((k + 1) % 4)]);
                }
            }
        }
    }
    segments
}

/// Iso-line levels for a field from `min` to `max`: the multiples of a nice step strictly inside
/// (min, max), with the step chosen so that there are 5 to 8 of them where a nice step allows
/// (else as near to 6 as one can); none for an empty or non-finite range.
pub fn nice_levels(min: f64, max: f64) -> Vec<f64> {
    if !(min.is_finite() && max.is_finite() && max > min) {
        return Vec::new();
    }
    let inside = |step: f64| -> Vec<f64> {
        ticks_with_step(min, max, step).into_iter().filter(|&t| t > min && t < max).collect()
    };
    // Nice steps from about a twentieth of the range up to the range itself.
    let mut best: Vec<f64> = Vec::new();
    let mut step = nice_step((max - min) / 20.0);
    while let Some(s) = step {
        if s > max - min {
            break;
        }
        let levels = inside(s);
        let score = |n: usize| if (5..=8).contains(&n) { 0.0 } else { (n as f64 - 6.0).abs() };
        if best.is_empty() || score(levels.len()) < score(best.len()) {
            best = levels;
        }
        step = nice_step(s * 1.000001);
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The grid of `f(i, j)` at nodes.
    fn grid(nx: usize, ny: usize, f: impl Fn(f64, f64) -> f64) -> Vec<f64> {
        (0..ny).flat_map(|j| (0..nx).map(move |i| (i, j))).map(|(i, j)| f(i as f64, j as f64)).collect()
    }

    #[test]
    fn field_linear_in_i_gives_straight_lines_at_the_level() {
        // f = 10 i: the level 37 lies at i = 3.7 on every row.
        let values = grid(8, 5, |i, _| 10.0 * i);
        let segments = iso_segments(&values, 8, 5, 37.0);
        assert_eq!(segments.len(), 4);
        for [a, b] in &segments {
            assert!((a.0 - 3.7).abs() < 1e-12 && (b.0 - 3.7).abs() < 1e-12, "{a:?} {b:?}");
            assert!((a.1 - b.1).abs() == 1.0);
        }
        // A level on a column of nodes gives one line through them, not two.
        let on_nodes = iso_segments(&values, 8, 5, 40.0);
        assert_eq!(on_nodes.len(), 4);
        assert!(on_nodes.iter().flatten().all(|p| (p.0 - 4.0).abs() < 1e-12));
    }

    #[test]
    fn circle_field_gives_a_closed_ring_near_the_radius() {
        // f = distance from (10, 10); the level 6 is a circle of radius 6.
        let values = grid(21, 21, |i, j| ((i - 10.0).powi(2) + (j - 10.0).powi(2)).sqrt());
        let segments = iso_segments(&values, 21, 21, 6.0);
        assert!(segments.len() > 20);
        for p in segments.iter().flatten() {
            let r = ((p.0 - 10.0).powi(2) + (p.1 - 10.0).powi(2)).sqrt();
            assert!((r - 6.0).abs() < 0.1, "{p:?} at radius {r}");
        }
        // Closed: every end point is shared by exactly two segment ends.
        let key = |p: (f64, f64)| ((p.0 * 1e6).round() as i64, (p.1 * 1e6).round() as i64);
        let mut ends = std::collections::HashMap::new();
        for p in segments.iter().flatten() {
            *ends.entry(key(*p)).or_insert(0) += 1;
        }
        assert!(ends.values().all(|&n| n == 2), "{ends:?}");
    }

    #[test]
    fn saddles_follow_the_centre_value() {
        // Corners 0 and 2 high (1), 1 and 3 low (0).
        let values = [1.0, 0.0, 0.0, 1.0];
        // Grid order is row-major: (0,0)=1, (1,0)=0, (0,1)=0, (1,1)=1. Mean 0.5.
        // Level 0.4: centre above, the high corners are joined; the low ones are cut off.
        let low_cut = iso_segments(&values, 2, 2, 0.4);
        assert_eq!(low_cut.len(), 2);
        let near =
            |s: &Segment, corner: (f64, f64)| s.iter().all(|p| (p.0 - corner.0).abs() + (p.1 - corner.1).abs() < 1.0);
        assert!(low_cut.iter().any(|s| near(s, (1.0, 0.0))) && low_cut.iter().any(|s| near(s, (0.0, 1.0))));
        // Level 0.6: centre below, the high corners are cut off.
        let high_cut = iso_segments(&values, 2, 2, 0.6);
        assert!(high_cut.iter().any(|s| near(s, (0.0, 0.0))) && high_cut.iter().any(|s| near(s, (1.0, 1.0))));
    }

    #[test]
    fn nan_squares_single_rows_and_outside_levels_give_nothing() {
        let mut values = grid(3, 3, |i, _| i);
        assert_eq!(iso_segments(&values, 3, 3, 0.5).len(), 2);
        values[0] = f64::NAN;
        assert_eq!(iso_segments(&values, 3, 3, 0.5).len(), 1);
        assert!(iso_segments(&grid(5, 1, |i, _| i), 5, 1, 2.5).is_empty());
        assert!(iso_segments(&grid(1, 5, |_, j| j), 1, 5, 2.5).is_empty());
        assert!(iso_segments(&grid(4, 4, |i, _| i), 4, 4, 9.0).is_empty());
        assert!(iso_segments(&grid(4, 4, |i, _| i), 4, 4, f64::NAN).is_empty());
    }

    #[test]
    fn levels_are_five_to_eight_nice_values_inside_the_range() {
        for (min, max) in [(0.0, 90.0), (12.0, 613.0), (0.31, 0.97), (-5.0, 5.0), (100.0, 140.0), (0.0, 1.2e-3)] {
            let levels = nice_levels(min, max);
            assert!((5..=8).contains(&levels.len()), "{min}..{max}: {levels:?}");
            assert!(levels.iter().all(|&l| l > min && l < max));
            let step = levels[1] - levels[0];
            assert_eq!(nice_step(step * 0.999_999_9).map(|s| (s / step - 1.0).abs() < 1e-6), Some(true));
        }
        // 0 to 100 allows 9 (every 10) or 4 (every 20): the nearer to 6 is taken.
        assert_eq!(nice_levels(0.0, 100.0), vec![20.0, 40.0, 60.0, 80.0]);
        assert!(nice_levels(5.0, 5.0).is_empty());
        assert!(nice_levels(5.0, f64::NAN).is_empty());
    }
}
