//! How a grid receiver is drawn: as a person facing its measured side sees it, with up up and the
//! axes in room coordinates.
//!
//! The viewer stands on the side the grid's normal points to and looks against it. Up in the
//! picture is world +z for a grid that faces more sideways than up or down (a wall), and world +y
//! for one that faces up (seen from above, a plan: x to the right) or down (seen from below: x to
//! the left). The picture's right is up × normal, so (right, up, normal) is right-handed, as the
//! grid's (u, v, normal) is: the picture is the grid turned by quarter turns in its plane, never
//! mirrored. Of the four quarter turns the one whose up lies nearest to the true up is taken, so
//! that the cells stay whole; a grid turned by some other angle in its plane is drawn with its
//! nearest axis up and its axes named by the directions they point along.
//!
//! Each picture axis is named by the world coordinate it follows when it lies along a world axis
//! ("y (m)", its ticks the cells' y, which may fall to the right: the wall facing −x is seen with
//! +y on the left), else by its direction ("along (0.87, 0.50, 0.00) (m)", its ticks the distance
//! from the origin's foot along it).

use lampyr::geometry::DVec3;

use crate::scene_file::GridShape;

/// A grid as a picture: its cells in picture order and how to label the axes.
#[derive(Clone, Debug, PartialEq)]
pub struct GridView {
    /// Cells across and up the picture.
    pub nx: usize,
    pub ny: usize,
    /// Grid point (`i + nx j` of the grid) of picture cell `i' + nx' j'` (i' to the right, j' up).
    pub order: Vec<usize>,
    /// Unit world directions of the picture's right and up.
    pub right: DVec3,
    pub up: DVec3,
    /// [x_min, x_max, y_min, y_max] in picture coordinates, m: x = p · right, y = p · up.
    pub extent_m: [f64; 4],
    /// Whether the tick labels are minus the picture coordinate (the named world coordinate
    /// falls to the right or upward).
    pub reversed: [bool; 2],
    /// Names of the axes, with the unit.
    pub labels: [String; 2],
    /// Where the picture is seen from: "seen from above", "seen from the front, looking along +x".
    pub seen_from: String,
}

/// The world direction up in a picture of a surface facing `normal` (unit), before projection.
fn world_up(normal: DVec3) -> DVec3 {
    if normal.z.abs() > std::f64::consts::FRAC_1_SQRT_2 {
        DVec3::Y
    } else {
        DVec3::Z
    }
}

/// "x", "−y", … when `d` lies along a world axis (to 1e-9), else `None`.
fn axis_name(d: DVec3) -> Option<(char, bool)> {
    let names = ['x', 'y', 'z'];
    (0..3).find(|&k| (d[k].abs() - 1.0).abs() < 1e-9).map(|k| (names[k], d[k] < 0.0))
}

/// "+x", "−z" or "(0.87, 0.50, 0.00)".
fn direction_text(d: DVec3) -> String {
    match axis_name(d) {
        Some((name, negative)) => format!("{}{name}", if negative { "−" } else { "+" }),
        None => {
            let c = |v: f64| if v.abs() < 5e-3 { 0.0 } else { v };
            format!("({:.2}, {:.2}, {:.2})", c(d.x), c(d.y), c(d.z)).replace('-', "−")
        }
    }
}

impl GridView {
    /// The picture of `grid`.
    pub fn of(grid: &GridShape) -> GridView {
        let normal = grid.normal();
        let up_true = world_up(normal);
        let (u, v) = (grid.u_axis, grid.v_axis);
        // The four quarter turns: (right, up) in world, and in grid axes (a, b) with right = a.0 u + a.1 v.
        let turns: [([i64; 2], [i64; 2]); 4] =
            [([1, 0], [0, 1]), ([0, -1], [1, 0]), ([-1, 0], [0, -1]), ([0, 1], [-1, 0])];
        let world = |c: [i64; 2]| c[0] as f64 * u + c[1] as f64 * v;
        let (right_g, up_g) = turns
            .iter()
            .copied()
            .max_by(|a, b| world(a.1).dot(up_true).total_cmp(&world(b.1).dot(up_true)))
            .expect("four turns");
        let (right, up) = (world(right_g), world(up_g));
        // Picture sizes: a turn by a quarter swaps the sides.
        let swapped = right_g[0] == 0;
        let (nx, ny) = if swapped { (grid.ny, grid.nx) } else { (grid.nx, grid.ny) };
        let (width, height) = if swapped { (grid.size_m[1], grid.size_m[0]) } else { (grid.size_m[0], grid.size_m[1]) };
        // Twice the centred indices: c' = 2 i' − (n' − 1); the grid's are (a, b) = c'_x right + c'_y up.
        let mut order = Vec::with_capacity(nx * ny);
        for jp in 0..ny {
            for ip in 0..nx {
                let (cx, cy) = (2 * ip as i64 - (nx as i64 - 1), 2 * jp as i64 - (ny as i64 - 1));
                let a = cx * right_g[0] + cy * up_g[0];
                let b = cx * right_g[1] + cy * up_g[1];
                let i = (a + grid.nx as i64 - 1) / 2;
                let j = (b + grid.ny as i64 - 1) / 2;
                order.push(i as usize + grid.nx * j as usize);
            }
        }
        let (x0, y0) = (grid.centre.dot(right), grid.centre.dot(up));
        let extent_m = [x0 - 0.5 * width, x0 + 0.5 * width, y0 - 0.5 * height, y0 + 0.5 * height];
        let label = |d: DVec3| match axis_name(d) {
            Some((name, negative)) => (format!("{name} (m)"), negative),
            None => (format!("along {} (m)", direction_text(d)), false),
        };
        let ((right_label, right_reversed), (up_label, up_reversed)) = (label(right), label(up));
        let seen_from = if normal.z > std::f64::consts::FRAC_1_SQRT_2 {
            "seen from above".to_string()
        } else if normal.z < -std::f64::consts::FRAC_1_SQRT_2 {
            "seen from below".to_string()
        } else {
            format!("seen from the front, looking along {}", direction_text(-normal))
        };
        GridView {
            nx,
            ny,
            order,
            right,
            up,
            extent_m,
            reversed: [right_reversed, up_reversed],
            labels: [right_label, up_label],
            seen_from,
        }
    }

    /// What the picture holds and where it is seen from, the line under its title: "direct light
    /// only, seen from above", or "direct and interreflected light, …" for a study with
    /// interreflection.
    pub fn caption(&self, interreflection: bool) -> String {
        let light = if interreflection { "direct and interreflected light" } else { "direct light only" };
        format!("{light}, {}", self.seen_from)
    }

    /// `values` (one per grid point, `i + nx j`) in picture order.
    pub fn reorder(&self, values: &[f64]) -> Vec<f64> {
        self.order.iter().map(|&k| values[k]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene_file::grid_frame as frame;

    fn grid(normal: [f64; 3], u_axis: Option<[f64; 3]>, nx: usize, ny: usize, centre: [f64; 3]) -> GridShape {
        let (_, u_axis, v_axis) = frame(Some(normal), u_axis).unwrap();
        GridShape { nx, ny, centre: DVec3::from_array(centre), u_axis, v_axis, size_m: [nx as f64, ny as f64] }
    }

    /// World position of grid point k.
    fn point(g: &GridShape, k: usize) -> DVec3 {
        let (i, j) = (k % g.nx, k / g.nx);
        let a = (i as f64 + 0.5) / g.nx as f64 - 0.5;
        let b = (j as f64 + 0.5) / g.ny as f64 - 0.5;
        g.centre + a * g.size_m[0] * g.u_axis + b * g.size_m[1] * g.v_axis
    }

    /// Every picture cell holds the grid point at its place: picture cell (i', j') lies at
    /// x_min + (i' + ½) Δ along right and y_min + (j' + ½) Δ along up.
    fn assert_in_place(g: &GridShape, view: &GridView) {
        let [x0, _, y0, _] = view.extent_m;
        for jp in 0..view.ny {
            for ip in 0..view.nx {
                let p = point(g, view.order[ip + view.nx * jp]);
                assert!((p.dot(view.right) - (x0 + ip as f64 + 0.5)).abs() < 1e-12, "cell ({ip}, {jp}) across");
                assert!((p.dot(view.up) - (y0 + jp as f64 + 0.5)).abs() < 1e-12, "cell ({ip}, {jp}) up");
            }
        }
        let mut sorted = view.order.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, (0..g.nx * g.ny).collect::<Vec<_>>());
    }

    #[test]
    fn a_wall_facing_minus_x_is_drawn_upright_with_y_falling_to_the_right() {
        // The default frame of this wall has v = normal × u pointing down.
        let g = grid([-1.0, 0.0, 0.0], None, 4, 3, [2.0, 1.0, 1.5]);
        assert!((g.v_axis + DVec3::Z).length() < 1e-15);
        let view = GridView::of(&g);
        assert!((view.up - DVec3::Z).length() < 1e-15 && (view.right + DVec3::Y).length() < 1e-15);
        assert_eq!((view.nx, view.ny), (4, 3));
        // The top row of the picture is the grid's j = 0 row (its top), its left end i = 3 (+y).
        assert_eq!(view.order[view.nx * (view.ny - 1)], 3);
        assert_eq!(view.labels, ["y (m)".to_string(), "z (m)".to_string()]);
        assert_eq!(view.reversed, [true, false]);
        // In room coordinates: z from 0 to 3 m, y from 3 (left) to −1 (right).
        assert_eq!(view.extent_m, [-3.0, 1.0, 0.0, 3.0]);
        assert_eq!(view.seen_from, "seen from the front, looking along +x");
        assert_in_place(&g, &view);
    }

    #[test]
    fn a_wall_facing_plus_x_and_a_floor_keep_their_grid_order() {
        let wall = grid([1.0, 0.0, 0.0], None, 4, 3, [0.0; 3]);
        let view = GridView::of(&wall);
        assert!((view.up - DVec3::Z).length() < 1e-15 && (view.right - DVec3::Y).length() < 1e-15);
        assert_eq!(view.order, (0..12).collect::<Vec<_>>());
        assert_eq!(view.reversed, [false, false]);
        assert_in_place(&wall, &view);

        let floor = grid([0.0, 0.0, 1.0], None, 5, 2, [1.5, 1.0, 0.8]);
        let view = GridView::of(&floor);
        assert_eq!(view.order, (0..10).collect::<Vec<_>>());
        assert_eq!(view.labels, ["x (m)".to_string(), "y (m)".to_string()]);
        assert_eq!(view.extent_m, [-1.0, 4.0, 0.0, 2.0]);
        assert_eq!(view.seen_from, "seen from above");
        assert_eq!(view.caption(true), "direct and interreflected light, seen from above");
        assert_eq!(view.caption(false), "direct light only, seen from above");
        assert_in_place(&floor, &view);
    }

    #[test]
    fn a_grid_given_sideways_is_turned_upright_and_a_ceiling_is_seen_from_below() {
        // u along −z: the picture turns it a quarter, swapping the sides.
        let wall = grid([0.0, 1.0, 0.0], Some([0.0, 0.0, -1.0]), 4, 3, [0.0; 3]);
        let view = GridView::of(&wall);
        assert!((view.up - DVec3::Z).length() < 1e-15);
        assert_eq!((view.nx, view.ny), (3, 4));
        assert_in_place(&wall, &view);

        let ceiling = grid([0.0, 0.0, -1.0], None, 3, 2, [0.0; 3]);
        let view = GridView::of(&ceiling);
        assert!((view.up - DVec3::Y).length() < 1e-15 && (view.right + DVec3::X).length() < 1e-15);
        assert_eq!(view.seen_from, "seen from below");
        assert_eq!(view.reversed, [true, false]);
        assert_in_place(&ceiling, &view);
    }

    #[test]
    fn an_oblique_grid_names_its_axes_by_direction() {
        let d = DVec3::new(1.0, 1.0, 0.0).normalize();
        let g = grid(d.to_array(), None, 2, 2, [0.0; 3]);
        let view = GridView::of(&g);
        assert_eq!(view.labels[0], "along (−0.71, 0.71, 0.00) (m)");
        assert_eq!(view.labels[1], "z (m)");
        assert_eq!(view.seen_from, "seen from the front, looking along (−0.71, −0.71, 0.00)");
        assert_in_place(&g, &view);
    }
}
