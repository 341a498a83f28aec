//! False-colour maps of a field over a plane (illuminance on a floor, a wall, a work plane): the
//! field in colour, iso-lines at nice levels with their values, axes in metres, a title and a
//! colour bar in the field's unit.
//!
//! The field is given on a uniform grid of nx × ny cells covering the extent [u_min, u_max] ×
//! [v_min, v_max] (m); `values[i + nx j]` belongs to the centre of cell (i, j):
//!
//! u_i = u_min + (i + ½) Δu, v_j = v_min + (j + ½) Δv, Δu = (u_max − u_min)/nx, Δv = (v_max − v_min)/ny.
//!
//! The picture keeps the plane's proportions (a metre is as long across as up), with u to the right
//! and v up. Between cell centres the colour is either the nearest cell's or the bilinear
//! interpolant of the four surrounding centres (held constant over the outer half cells); iso-lines
//! join the points where that interpolant equals a level, by marching squares over the centres.

use super::canvas::Canvas;
use super::colormap::{colour, normalise};
use super::colour_bar::{value_range, ColourBar, BAR_WIDTH};
use super::contour::{iso_segments, nice_levels};
use super::font::{text_width, CAP_HEIGHT};
use super::image::{text_box, HAlign, Image, LineStyle, Point, VAlign, BLACK, MAX_SIDE, NAN_GREY, WHITE};
use super::svg::Svg;
use super::ticks::nice_step;
use super::ticks::{format_tick, nice_ticks, tick_step};
use crate::{Error, Result};

/// How the colour between cell centres is found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Interpolation {
    /// Each cell in its own colour.
    Nearest,
    /// Bilinear between the four nearest centres; where one of them is NaN, the nearest cell.
    #[default]
    Bilinear,
}

/// What an illuminance map shows and how.
#[derive(Clone, Debug, PartialEq)]
pub struct MapOpts {
    /// Size of the picture, pixels.
    pub width: usize,
    pub height: usize,
    /// Written centred at the top; empty for none.
    pub title: String,
    /// Written centred under the title, smaller (where the plane is seen from, what light it
    /// holds); empty for none.
    pub subtitle: String,
    /// The field's unit, written above the colour bar.
    pub unit: String,
    /// Names of the axes, written below the u axis and above the v axis.
    pub u_label: String,
    pub v_label: String,
    /// Whether the ticks along u and along v are labelled with minus the plot coordinate: the
    /// named coordinate falls to the right or upward (a wall seen from the front, its room's y
    /// decreasing to the right). The extent stays increasing.
    pub reversed: [bool; 2],
    /// Values at the ends of the colour bar; `None` for the smallest and largest finite value.
    pub range: Option<(f64, f64)>,
    /// Iso-line levels; `None` for 5 to 8 nice levels inside the field's range, empty for none.
    pub levels: Option<Vec<f64>>,
    pub interpolation: Interpolation,
    /// Whether iso-lines carry their value where there is room for it.
    pub label_levels: bool,
    /// Text size: capitals are 7 × `font_scale` pixels high (1 to 8).
    pub font_scale: usize,
    /// Points to mark on the plane (u, v), m: the luminaires' positions, drawn as a ring with a
    /// cross; those outside the extent are left out.
    pub markers: Vec<[f64; 2]>,
    /// Whether a scale bar of a nice length (1, 2, 2.5 or 5 × 10^k m, about a fifth of the plot's
    /// width) is drawn under the plot's right end.
    pub scale_bar: bool,
}

impl Default for MapOpts {
    fn default() -> Self {
        MapOpts {
            width: 900,
            height: 700,
            title: "Illuminance".into(),
            subtitle: String::new(),
            unit: "lx".into(),
            u_label: "x (m)".into(),
            v_label: "y (m)".into(),
            reversed: [false, false],
            range: None,
            levels: None,
            interpolation: Interpolation::Bilinear,
            label_levels: true,
            font_scale: 2,
            markers: Vec::new(),
            scale_bar: true,
        }
    }
}

/// Where the parts of a map lie in the picture, pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Layout {
    plot_x: i64,
    plot_y: i64,
    plot_w: i64,
    plot_h: i64,
    /// Pixels per metre along u and along v (equal but for rounding of the plot's size).
    scale_u: f64,
    scale_v: f64,
    bar_x: i64,
}

impl Layout {
    /// Pixel position of the plane point (u, v), m, for an extent `[u_min, _, _, v_max]`.
    fn pixel_of(&self, extent: &[f64; 4], u: f64, v: f64) -> Point {
        (self.plot_x as f64 + (u - extent[0]) * self.scale_u, self.plot_y as f64 + (extent[3] - v) * self.scale_v)
    }
}

/// Draws the false-colour map of `values` (row-major, `values[i + nx j]` at the centre of cell
/// (i, j)) over `extent_m` = [u_min, u_max, v_min, v_max] (m, the outer edges of the cells).
///
/// NaN cells are grey. A constant field takes the colour map's middle colour over a bar from
/// v − |v|/10 to v + |v|/10. Errors ([`Error::InvalidParameter`]): a grid with no cells, a number of
/// values other than nx × ny, an extent that is not finite and increasing, bad options, or a
/// picture too small for its plot.
pub fn illuminance_map(values: &[f64], nx: usize, ny: usize, extent_m: [f64; 4], opts: &MapOpts) -> Result<Image> {
    check_size(opts.width, opts.height, opts.font_scale, "illuminance map")?;
    let mut image = Image::new(opts.width, opts.height, WHITE);
    draw_illuminance_map(&mut image, values, nx, ny, extent_m, opts)?;
    Ok(image)
}

/// The same map as [`illuminance_map`], as an SVG picture: text as text, lines as paths, the field
/// as an embedded PNG of the plot's pixels.
pub fn illuminance_map_svg(values: &[f64], nx: usize, ny: usize, extent_m: [f64; 4], opts: &MapOpts) -> Result<Svg> {
    check_size(opts.width, opts.height, opts.font_scale, "illuminance map")?;
    let mut svg = Svg::new(opts.width, opts.height);
    draw_illuminance_map(&mut svg, values, nx, ny, extent_m, opts)?;
    Ok(svg)
}

/// Draws the map of [`illuminance_map`] on `canvas`, which is `opts.width` × `opts.height`.
pub fn draw_illuminance_map(
    canvas: &mut dyn Canvas,
    values: &[f64],
    nx: usize,
    ny: usize,
    extent_m: [f64; 4],
    opts: &MapOpts,
) -> Result<()> {
    let fail = |message: String| Err(Error::InvalidParameter(format!("illuminance map: {message}")));
    if nx == 0 || ny == 0 {
        return fail(format!("grid of {nx} × {ny} cells has none"));
    }
    if nx.checked_mul(ny) != Some(values.len()) {
        return fail(format!("{} values for a grid of {nx} × {ny} cells (expected {})", values.len(), nx * ny));
    }
    let [u_min, u_max, v_min, v_max] = extent_m;
    if !(extent_m.iter().all(|e| e.is_finite()) && u_max > u_min && v_max > v_min) {
        return fail(format!("extent u {u_min} to {u_max} m, v {v_min} to {v_max} m must be finite and increasing"));
    }
    check_size(opts.width, opts.height, opts.font_scale, "illuminance map")?;
    if let Some(bad) = opts.levels.iter().flatten().find(|l| !l.is_finite()) {
        return fail(format!("iso-line level {bad} is not finite"));
    }
    let (low, high) = value_range(values, opts.range, "illuminance map")?;

    // Iso-line levels: given, or nice ones strictly inside the finite values' range.
    let (data_min, data_max) = finite_range(values);
    let levels = match &opts.levels {
        Some(levels) => levels.clone(),
        None => nice_levels(data_min, data_max),
    };

    if let Some(bad) = opts.markers.iter().find(|m| !(m[0].is_finite() && m[1].is_finite())) {
        return fail(format!("marker at ({}, {}) m is not finite", bad[0], bad[1]));
    }
    let layout = layout(opts, &extent_m, low, high)?;
    let image = canvas;
    let field = Field { values, nx, ny, extent: extent_m };

    // The field, pixel by pixel.
    let mut pixels = Image::new(layout.plot_w as usize, layout.plot_h as usize, WHITE);
    for py in 0..layout.plot_h {
        let v = v_max - (py as f64 + 0.5) / layout.scale_v;
        for px in 0..layout.plot_w {
            let u = u_min + (px as f64 + 0.5) / layout.scale_u;
            let value = field.sample(u, v, opts.interpolation);
            let c = if value.is_nan() { NAN_GREY } else { colour(normalise(value, low, high)) };
            pixels.set(px, py, c);
        }
    }
    image.draw_image(layout.plot_x, layout.plot_y, &pixels);

    // Iso-lines: a light halo under a dark core reads on every colour of the map.
    let s = opts.font_scale as i64;
    let node_to_pixel = |(a, b): (f64, f64)| field.node_to_pixel(&layout, a, b);
    let mut lines: Vec<Vec<[Point; 2]>> = Vec::new();
    for &level in &levels {
        let segments = iso_segments(values, nx, ny, level);
        lines.push(segments.iter().map(|&[a, b]| [node_to_pixel(a), node_to_pixel(b)]).collect());
    }
    for segments in &lines {
        image.draw_segments(segments, &LineStyle::solid(WHITE, 3.5));
    }
    for segments in &lines {
        image.draw_segments(segments, &LineStyle::solid(BLACK, 1.5));
    }
    if opts.label_levels {
        label_levels(image, &layout, &levels, &lines, opts.font_scale);
    }
    draw_markers(image, &layout, &extent_m, &opts.markers, opts.font_scale);

    // Frame and axes.
    image.stroke_rect(layout.plot_x - 1, layout.plot_y - 1, layout.plot_w + 2, layout.plot_h + 2, BLACK);
    let tick = 3 * s;
    let u_ticks = nice_ticks(u_min, u_max, (layout.plot_w / (50 * s)).max(2) as usize);
    let u_step = tick_step(&u_ticks).unwrap_or(u_max - u_min);
    let axis_y = layout.plot_y + layout.plot_h;
    for &u in &u_ticks {
        let x = layout.pixel_of(&extent_m, u, v_min).0.floor() as i64;
        let x = x.min(layout.plot_x + layout.plot_w - 1);
        image.fill_rect(x, axis_y + 1, 1, tick, BLACK);
        let label = format_tick(if opts.reversed[0] { -u } else { u }, u_step);
        image.draw_text_aligned(x, axis_y + 2 * tick, &label, BLACK, opts.font_scale, (HAlign::Centre, VAlign::Top));
    }
    for (v, label) in v_tick_labels(v_min, v_max, layout.plot_h, opts.font_scale, opts.reversed[1]) {
        let y = layout.pixel_of(&extent_m, u_min, v).1.floor() as i64;
        let y = y.min(layout.plot_y + layout.plot_h - 1);
        image.fill_rect(layout.plot_x - 1 - tick, y, tick, 1, BLACK);
        let x = layout.plot_x - 2 * tick;
        image.draw_text_aligned(x, y, &label, BLACK, opts.font_scale, (HAlign::Right, VAlign::Middle));
    }
    let u_label_y = axis_y + 2 * tick + (CAP_HEIGHT as i64 + 6) * s;
    let centre_x = layout.plot_x + layout.plot_w / 2;
    image.draw_text_aligned(centre_x, u_label_y, &opts.u_label, BLACK, opts.font_scale, (HAlign::Centre, VAlign::Top));
    let above_plot = layout.plot_y - 1 - 4 * s;
    image.draw_text_aligned(
        layout.plot_x,
        above_plot,
        &opts.v_label,
        BLACK,
        opts.font_scale,
        (HAlign::Left, VAlign::Bottom),
    );
    if !opts.title.is_empty() {
        let x = opts.width as i64 / 2;
        image.draw_text_aligned(x, 8 * s, &opts.title, BLACK, opts.font_scale + 1, (HAlign::Centre, VAlign::Top));
    }
    if !opts.subtitle.is_empty() {
        let (x, y) = (opts.width as i64 / 2, 8 * s + subtitle_top(opts));
        image.draw_text_aligned(x, y, &opts.subtitle, BLACK, opts.font_scale, (HAlign::Centre, VAlign::Top));
    }

    if opts.scale_bar {
        let clear_of = centre_x + text_width(&opts.u_label, opts.font_scale) as i64 / 2 + 4 * s;
        draw_scale_bar(image, &layout, u_max - u_min, u_label_y, clear_of, opts.font_scale);
    }

    // The colour bar, with the levels marked.
    colour_bar(&layout, low, high, &opts.unit, &levels, opts.font_scale).draw(image);
    Ok(())
}

/// The luminaires' positions: a white ring under a black ring with a cross, readable on every
/// colour of the map.
fn draw_markers(image: &mut dyn Canvas, layout: &Layout, extent: &[f64; 4], markers: &[[f64; 2]], font_scale: usize) {
    let r = 3.0 * font_scale as f64;
    for m in markers {
        if !(m[0] >= extent[0] && m[0] <= extent[1] && m[1] >= extent[2] && m[1] <= extent[3]) {
            continue;
        }
        let (x, y) = layout.pixel_of(extent, m[0], m[1]);
        image.draw_circle((x, y), r, &LineStyle::solid(WHITE, 3.5));
        image.draw_circle((x, y), r, &LineStyle::solid(BLACK, 1.5));
        let arm = r * std::f64::consts::FRAC_1_SQRT_2;
        let cross = [[(x - arm, y - arm), (x + arm, y + arm)], [(x - arm, y + arm), (x + arm, y - arm)]];
        image.draw_segments(&cross, &LineStyle::solid(BLACK, 1.5));
    }
}

/// A scale bar under the plot's right end, on the line of the u axis's name: a nice length of
/// about a fifth of the plot's width, with its length written beside it; none where it would reach
/// left of `clear_of` (the axis's name).
fn draw_scale_bar(image: &mut dyn Canvas, layout: &Layout, width_m: f64, y: i64, clear_of: i64, font_scale: usize) {
    let Some(length) = nice_step(width_m / 5.0) else { return };
    let pixels = length * layout.scale_u;
    if !(pixels.is_finite() && pixels >= 8.0) {
        return;
    }
    let s = font_scale as i64;
    let right = (layout.plot_x + layout.plot_w) as f64;
    let left = right - pixels;
    let mid = y as f64 + (CAP_HEIGHT as i64 * s) as f64 / 2.0;
    let style = LineStyle::solid(BLACK, 1.5);
    image.draw_line((left, mid), (right, mid), &style);
    for x in [left, right] {
        image.draw_line((x, mid - 2.0 * s as f64), (x, mid + 2.0 * s as f64), &style);
    }
    let label = format!("{} m", format_tick(length, length));
    if (left as i64) - 3 * s - (text_width(&label, font_scale) as i64) < clear_of {
        return;
    }
    image.draw_text_aligned(
        left.floor() as i64 - 3 * s,
        mid.round() as i64,
        &label,
        BLACK,
        font_scale,
        (HAlign::Right, VAlign::Middle),
    );
}

/// A grid of cell values over an extent.
struct Field<'a> {
    values: &'a [f64],
    nx: usize,
    ny: usize,
    extent: [f64; 4],
}

impl Field<'_> {
    /// The field at plane point (u, v), m.
    fn sample(&self, u: f64, v: f64, interpolation: Interpolation) -> f64 {
        let [u_min, u_max, v_min, v_max] = self.extent;
        // Continuous node coordinates: node i at the centre of cell i.
        let a = (u - u_min) / (u_max - u_min) * self.nx as f64 - 0.5;
        let b = (v - v_min) / (v_max - v_min) * self.ny as f64 - 0.5;
        let nearest_index = |c: f64, n: usize| ((c + 0.5).floor().max(0.0) as usize).min(n - 1);
        let nearest = self.values[nearest_index(a, self.nx) + self.nx * nearest_index(b, self.ny)];
        if interpolation == Interpolation::Nearest {
            return nearest;
        }
        // The lower node and the weight of the upper one, held at the outer half cells.
        let lower = |c: f64, n: usize| -> (usize, usize, f64) {
            if n == 1 {
                return (0, 0, 0.0);
            }
            let i = (c.floor().max(0.0) as usize).min(n - 2);
            (i, i + 1, (c - i as f64).clamp(0.0, 1.0))
        };
        let (i0, i1, s) = lower(a, self.nx);
        let (j0, j1, t) = lower(b, self.ny);
        let at = |i: usize, j: usize| self.values[i + self.nx * j];
        let corners = [at(i0, j0), at(i1, j0), at(i0, j1), at(i1, j1)];
        if corners.iter().any(|c| c.is_nan()) {
            return nearest;
        }
        let bottom = corners[0] + s * (corners[1] - corners[0]);
        let top = corners[2] + s * (corners[3] - corners[2]);
        bottom + t * (top - bottom)
    }

    /// Pixel position of node coordinate (a, b) (node i at the centre of cell i).
    fn node_to_pixel(&self, layout: &Layout, a: f64, b: f64) -> Point {
        let [u_min, u_max, v_min, v_max] = self.extent;
        let u = u_min + (a + 0.5) * (u_max - u_min) / self.nx as f64;
        let v = v_min + (b + 0.5) * (v_max - v_min) / self.ny as f64;
        layout.pixel_of(&self.extent, u, v)
    }
}

/// Writes each level's value once on its iso-line, on a white box, where the box fits inside the
/// plot without covering another label and the line is long enough (3 box widths) to carry it.
/// Level k of n is placed at the point of its line nearest to the plot's diagonal point at
/// (k + 1)/(n + 1), so that labels of neighbouring levels are staggered.
fn label_levels(image: &mut dyn Canvas, layout: &Layout, levels: &[f64], lines: &[Vec<[Point; 2]>], font_scale: usize) {
    let mut sorted: Vec<f64> = levels.to_vec();
    sorted.sort_by(f64::total_cmp);
    let step = sorted.windows(2).map(|w| w[1] - w[0]).filter(|d| *d > 0.0).fold(f64::INFINITY, f64::min);
    let step = if step.is_finite() { step } else { sorted.first().map_or(1.0, |l| l.abs().max(1e-12)) };
    let pad = 2 * font_scale as i64;
    let mut placed: Vec<(i64, i64, i64, i64)> = Vec::new();
    for (k, (&level, segments)) in levels.iter().zip(lines).enumerate() {
        let text = format_tick(level, step);
        let (_, _, w, h) = text_box(0, 0, &text, font_scale, HAlign::Centre, VAlign::Middle);
        let length: f64 = segments.iter().map(|[a, b]| (b.0 - a.0).hypot(b.1 - a.1)).sum();
        if length < 3.0 * (w + 2 * pad) as f64 {
            continue;
        }
        let f = (k + 1) as f64 / (levels.len() + 1) as f64;
        let target =
            (layout.plot_x as f64 + f * layout.plot_w as f64, layout.plot_y as f64 + (1.0 - f) * layout.plot_h as f64);
        let mut candidates: Vec<(f64, Point)> = segments
            .iter()
            .map(|[a, b]| {
                let m = ((a.0 + b.0) / 2.0, (a.1 + b.1) / 2.0);
                ((m.0 - target.0).powi(2) + (m.1 - target.1).powi(2), m)
            })
            .collect();
        candidates.sort_by(|x, y| x.0.total_cmp(&y.0));
        let fits = |bx: (i64, i64, i64, i64)| {
            let inside = bx.0 >= layout.plot_x + 2
                && bx.1 >= layout.plot_y + 2
                && bx.0 + bx.2 <= layout.plot_x + layout.plot_w - 2
                && bx.1 + bx.3 <= layout.plot_y + layout.plot_h - 2;
            let apart = |o: &(i64, i64, i64, i64)| {
                bx.0 + bx.2 + pad < o.0 || o.0 + o.2 + pad < bx.0 || bx.1 + bx.3 + pad < o.1 || o.1 + o.3 + pad < bx.1
            };
            inside && placed.iter().all(apart)
        };
        let chosen = candidates.iter().take(4096).map(|&(_, m)| m).find_map(|m| {
            let (x, y) = (m.0.round() as i64, m.1.round() as i64);
            let bx = (x - w / 2 - pad, y - h / 2 - pad, w + 2 * pad, h + 2 * pad);
            fits(bx).then_some((x, y, bx))
        });
        if let Some((x, y, bx)) = chosen {
            image.fill_rect(bx.0, bx.1, bx.2, bx.3, WHITE);
            image.draw_text_aligned(x, y, &text, BLACK, font_scale, (HAlign::Centre, VAlign::Middle));
            placed.push(bx);
        }
    }
}

/// Pixels from the title's top to the subtitle's (the title's height and gap).
fn subtitle_top(opts: &MapOpts) -> i64 {
    let s = opts.font_scale as i64;
    if opts.title.is_empty() {
        0
    } else {
        CAP_HEIGHT as i64 * (s + 1) + 8 * s
    }
}

/// The smallest and largest finite value (NaN, NaN where there is none).
fn finite_range(values: &[f64]) -> (f64, f64) {
    let finite = values.iter().copied().filter(|v| v.is_finite());
    let (low, high) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if low > high {
        (f64::NAN, f64::NAN)
    } else {
        (low, high)
    }
}

/// The v axis's ticks and labels for a plot `plot_h` pixels high (labels of −v when `reversed`).
fn v_tick_labels(v_min: f64, v_max: f64, plot_h: i64, font_scale: usize, reversed: bool) -> Vec<(f64, String)> {
    let ticks = nice_ticks(v_min, v_max, (plot_h / (40 * font_scale as i64)).max(2) as usize);
    let step = tick_step(&ticks).unwrap_or(v_max - v_min);
    ticks.iter().map(|&v| (v, format_tick(if reversed { -v } else { v }, step))).collect()
}

/// The colour bar of a layout.
fn colour_bar<'a>(layout: &Layout, low: f64, high: f64, unit: &'a str, marks: &'a [f64], s: usize) -> ColourBar<'a> {
    let (y, height) = (layout.plot_y, layout.plot_h);
    ColourBar {
        x: layout.bar_x,
        y,
        width: (BAR_WIDTH * s) as i64,
        height,
        low,
        high,
        label: unit,
        marks,
        font_scale: s,
    }
}

/// Checks a picture's size and font scale.
pub(crate) fn check_size(width: usize, height: usize, font_scale: usize, what: &str) -> Result<()> {
    if !(1..=MAX_SIDE).contains(&width) || !(1..=MAX_SIDE).contains(&height) {
        return Err(Error::InvalidParameter(format!(
            "{what}: picture of {width} × {height} pixels (each side must be from 1 to {MAX_SIDE})"
        )));
    }
    if !(1..=8).contains(&font_scale) {
        return Err(Error::InvalidParameter(format!("{what}: font scale {font_scale} (must be from 1 to 8)")));
    }
    Ok(())
}

/// Places the plot (keeping the plane's proportions), its axes and the colour bar in the picture.
fn layout(opts: &MapOpts, extent: &[f64; 4], low: f64, high: f64) -> Result<Layout> {
    let s = opts.font_scale as i64;
    let cap = CAP_HEIGHT as i64 * s;
    let [u_min, u_max, v_min, v_max] = *extent;
    // Room above: title, then the v axis's name and the bar's unit; below: ticks, labels, u's name.
    let title = subtitle_top(opts);
    let subtitle = if opts.subtitle.is_empty() { 0 } else { cap + 6 * s };
    let top = 8 * s + title + subtitle + cap + 6 * s;
    let bottom = 2 * 3 * s + cap + 6 * s + cap + 8 * s;
    let guess_h = opts.height as i64 - top - bottom;
    let v_labels = v_tick_labels(v_min, v_max, guess_h.max(1), opts.font_scale, opts.reversed[1]);
    let widest_v = v_labels.iter().map(|(_, l)| text_width(l, opts.font_scale)).max().unwrap_or(0) as i64;
    let left = 6 * s + widest_v + 2 * 3 * s + 1;
    let bar = ColourBar {
        height: guess_h.max(1),
        ..colour_bar(&Layout::default(), low, high, &opts.unit, &[], opts.font_scale)
    };
    let unit_overhang = (text_width(&opts.unit, opts.font_scale) as i64 - bar.width).max(0) / 2;
    let right = 12 * s + bar.total_width().max(bar.width + unit_overhang) + 8 * s;
    let avail_w = opts.width as i64 - left - right;
    let avail_h = guess_h;
    if avail_w < 16 || avail_h < 16 {
        return Err(Error::InvalidParameter(format!(
            "illuminance map: a picture of {} × {} pixels leaves no room for the plot (at least {} × {} needed)",
            opts.width,
            opts.height,
            left + right + 16,
            top + bottom + 16
        )));
    }
    let scale = (avail_w as f64 / (u_max - u_min)).min(avail_h as f64 / (v_max - v_min));
    let plot_w = ((scale * (u_max - u_min)).round() as i64).clamp(1, avail_w);
    let plot_h = ((scale * (v_max - v_min)).round() as i64).clamp(1, avail_h);
    let plot_x = left + (avail_w - plot_w) / 2;
    let plot_y = top + (avail_h - plot_h) / 2;
    Ok(Layout {
        plot_x,
        plot_y,
        plot_w,
        plot_h,
        scale_u: plot_w as f64 / (u_max - u_min),
        scale_v: plot_h as f64 / (v_max - v_min),
        bar_x: plot_x + plot_w + 12 * s,
    })
}

impl Default for Layout {
    fn default() -> Self {
        Layout { plot_x: 0, plot_y: 0, plot_w: 1, plot_h: 1, scale_u: 1.0, scale_v: 1.0, bar_x: 0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::image::read_png;

    /// Values of `f(u, v)` at the cell centres of an nx × ny grid over `extent`.
    fn sampled(nx: usize, ny: usize, extent: [f64; 4], f: impl Fn(f64, f64) -> f64) -> Vec<f64> {
        let du = (extent[1] - extent[0]) / nx as f64;
        let dv = (extent[3] - extent[2]) / ny as f64;
        let mut values = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                values.push(f(extent[0] + (i as f64 + 0.5) * du, extent[2] + (j as f64 + 0.5) * dv));
            }
        }
        values
    }

    fn layout_of(values: &[f64], extent: [f64; 4], opts: &MapOpts) -> Layout {
        let (low, high) = value_range(values, opts.range, "test").unwrap();
        layout(opts, &extent, low, high).unwrap()
    }

    #[test]
    fn written_map_has_its_size_and_a_colour_bar_from_end_to_end_of_the_map() {
        let extent = [0.0, 8.0, 0.0, 5.0];
        let values = sampled(32, 20, extent, |u, v| 100.0 + 40.0 * u + 10.0 * v);
        let opts = MapOpts::default();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("map.png");
        illuminance_map(&values, 32, 20, extent, &opts).unwrap().save_png(&path).unwrap();
        let image = read_png(&path);
        assert_eq!((image.width, image.height), (900, 700));
        let layout = layout_of(&values, extent, &opts);
        // Plane proportions kept: 8 m by 5 m.
        assert!((layout.plot_w as f64 / layout.plot_h as f64 - 1.6).abs() < 0.01, "{layout:?}");
        assert!((layout.scale_u - layout.scale_v).abs() < 0.01 * layout.scale_u);
        let bar_middle = (layout.bar_x + BAR_WIDTH as i64) as usize;
        assert_eq!(image.get(bar_middle, layout.plot_y as usize), Some(colour(1.0)));
        assert_eq!(image.get(bar_middle, (layout.plot_y + layout.plot_h - 1) as usize), Some(colour(0.0)));
        // Corners of the field: the lowest value bottom-left, the highest top-right, near the ends.
        let near = |a: [u8; 3], b: [u8; 3]| a.iter().zip(&b).all(|(x, y)| (*x as i32 - *y as i32).abs() <= 12);
        let (x0, y0) = (layout.plot_x as usize, layout.plot_y as usize);
        let (x1, y1) = (x0 + layout.plot_w as usize - 1, y0 + layout.plot_h as usize - 1);
        assert!(near(image.get(x0 + 1, y1 - 1).unwrap(), colour(0.0)));
        assert!(near(image.get(x1 - 1, y0 + 1).unwrap(), colour(1.0)));
        // The frame is black, one pixel outside the field.
        assert_eq!(image.get(x0 - 1, (y0 + y1) / 2), Some(BLACK));
    }

    #[test]
    fn reversed_axes_label_minus_the_coordinate_and_a_subtitle_lowers_the_plot() {
        let plain = v_tick_labels(1.0, 3.0, 400, 2, false);
        let reversed = v_tick_labels(1.0, 3.0, 400, 2, true);
        assert_eq!(plain.iter().map(|t| t.0).collect::<Vec<_>>(), reversed.iter().map(|t| t.0).collect::<Vec<_>>());
        for ((v, a), (_, b)) in plain.iter().zip(&reversed) {
            assert_eq!(*a, format_tick(*v, 0.5));
            assert_eq!(*b, format_tick(-*v, 0.5), "the tick at {v}");
        }
        assert!(reversed.iter().any(|(_, l)| l.starts_with('−')));
        let extent = [0.0, 4.0, 0.0, 4.0];
        let values = vec![1.0; 16];
        let opts = MapOpts::default();
        let with = MapOpts { subtitle: "seen from above".into(), ..opts.clone() };
        let (a, b) = (layout_of(&values, extent, &opts), layout_of(&values, extent, &with));
        assert!(b.plot_y + b.plot_h / 2 > a.plot_y + a.plot_h / 2, "{a:?} {b:?}");
        // The subtitle is drawn: the middle of the rows under the title holds ink only with it.
        let ink = |o: &MapOpts, l: &Layout| {
            let image = illuminance_map(&values, 4, 4, extent, o).unwrap();
            let top = (8 * 2 + subtitle_top(o)) as usize;
            let rows = top..(top + 2 * CAP_HEIGHT).min(l.plot_y as usize);
            let columns = o.width / 2 - 50..o.width / 2 + 50;
            rows.flat_map(|y| columns.clone().map(move |x| (x, y)))
                .filter(|&(x, y)| image.get(x, y) == Some(BLACK))
                .count()
        };
        assert!(ink(&with, &b) > 50);
        assert_eq!(ink(&opts, &a), 0);
    }

    #[test]
    fn field_linear_in_u_has_iso_lines_at_the_columns_of_their_levels() {
        // E = 100 u over 0 to 10 m: the levels 250, 500 and 750 lx lie at u = 2.5, 5 and 7.5 m.
        let extent = [0.0, 10.0, 0.0, 4.0];
        let values = sampled(40, 16, extent, |u, _| 100.0 * u);
        let opts = MapOpts { levels: Some(vec![250.0, 500.0, 750.0]), ..MapOpts::default() };
        let image = illuminance_map(&values, 40, 16, extent, &opts).unwrap();
        let layout = layout_of(&values, extent, &opts);
        for u_level in [2.5, 5.0, 7.5] {
            let expected = layout.pixel_of(&extent, u_level, 0.0).0;
            let mut on_line = 0;
            let rows = (layout.plot_y + 5)..(layout.plot_y + layout.plot_h - 5);
            for y in rows.clone() {
                // The darkest pixel within 10 pixels of the expected column is the line's core.
                let window = (expected as i64 - 10)..(expected as i64 + 10);
                let darkest = window
                    .min_by_key(|&x| image.get(x as usize, y as usize).unwrap().iter().map(|&c| c as u32).sum::<u32>())
                    .unwrap();
                let lit = image.get(darkest as usize, y as usize).unwrap();
                if lit == BLACK && (darkest as f64 + 0.5 - expected).abs() <= 1.0 {
                    on_line += 1;
                }
            }
            // Every row but those under the level's label box.
            let rows = rows.count();
            assert!(on_line >= rows - 30, "u = {u_level}: {on_line} of {rows} rows");
        }
        // The levels are marked across the colour bar at their rows, light on dark colours and dark
        // on light ones.
        let (low, high) = value_range(&values, None, "test").unwrap();
        let bar = colour_bar(&layout, low, high, "lx", &[], 2);
        for level in [250.0, 500.0, 750.0] {
            let x = (bar.x + bar.width / 2) as usize;
            let mark = image.get(x, bar.row_of(level).floor() as usize).unwrap();
            assert!(mark == BLACK || mark == WHITE, "{level}: {mark:?}");
        }
    }

    #[test]
    fn automatic_levels_are_drawn_and_labelled() {
        let extent = [0.0, 6.0, 0.0, 6.0];
        // A lamp over the middle of the floor: E = 1000 / (1 + r²).
        let values = sampled(60, 60, extent, |u, v| 1000.0 / (1.0 + (u - 3.0).powi(2) + (v - 3.0).powi(2)));
        let image = illuminance_map(&values, 60, 60, extent, &MapOpts::default()).unwrap();
        let layout = layout_of(&values, extent, &MapOpts::default());
        let in_plot = |x: usize, y: usize| {
            (layout.plot_x as usize..(layout.plot_x + layout.plot_w) as usize).contains(&x)
                && (layout.plot_y as usize..(layout.plot_y + layout.plot_h) as usize).contains(&y)
        };
        let mut black = 0;
        let mut white = 0;
        for (k, p) in image.pixels.iter().enumerate() {
            if in_plot(k % image.width, k / image.width) {
                black += usize::from(*p == BLACK);
                white += usize::from(*p == WHITE);
            }
        }
        // Lines (black cores) and label boxes (white) inside the field.
        assert!(black > 1000, "{black} black pixels");
        assert!(white > 500, "{white} white pixels");
        // Deterministic.
        assert_eq!(illuminance_map(&values, 60, 60, extent, &MapOpts::default()).unwrap(), image);
    }

    #[test]
    fn constant_field_is_the_middle_colour_without_iso_lines() {
        let extent = [-2.0, 2.0, -1.0, 1.0];
        let values = vec![300.0; 8 * 4];
        let opts = MapOpts::default();
        let image = illuminance_map(&values, 8, 4, extent, &opts).unwrap();
        let layout = layout_of(&values, extent, &opts);
        for y in layout.plot_y..layout.plot_y + layout.plot_h {
            for x in layout.plot_x..layout.plot_x + layout.plot_w {
                assert_eq!(image.get(x as usize, y as usize), Some(colour(0.5)), "({x}, {y})");
            }
        }
        // All zero: a range of −1 to 1.
        assert!(illuminance_map(&vec![0.0; 32], 8, 4, extent, &opts).is_ok());
    }

    #[test]
    fn nan_cells_are_grey_and_nearest_cells_take_their_own_colour() {
        let extent = [0.0, 4.0, 0.0, 2.0];
        let mut values: Vec<f64> = (0..8).map(|k| k as f64).collect();
        values[5] = f64::NAN; // cell (1, 1): u in [1, 2], v in [1, 2]
        for interpolation in [Interpolation::Nearest, Interpolation::Bilinear] {
            let opts = MapOpts { interpolation, levels: Some(vec![]), ..MapOpts::default() };
            let image = illuminance_map(&values, 4, 2, extent, &opts).unwrap();
            let layout = layout_of(&values, extent, &opts);
            let (x, y) = layout.pixel_of(&extent, 1.5, 1.5);
            assert_eq!(image.get(x as usize, y as usize), Some(NAN_GREY), "{interpolation:?}");
            if interpolation == Interpolation::Nearest {
                // Cell (2, 0) holds 2 of 0 to 7 (NaN left out of the range).
                let (x, y) = layout.pixel_of(&extent, 2.3, 0.2);
                assert_eq!(image.get(x as usize, y as usize), Some(colour(2.0 / 7.0)));
            }
        }
        // A field of NaN alone is grey, coloured over 0 to 1.
        assert!(illuminance_map(&[f64::NAN; 4], 2, 2, extent, &MapOpts::default()).is_ok());
    }

    #[test]
    fn single_rows_and_columns_give_a_picture() {
        let extent = [0.0, 3.0, 0.0, 1.0];
        let row = illuminance_map(&[1.0, 2.0, 3.0], 3, 1, extent, &MapOpts::default()).unwrap();
        let column = illuminance_map(&[1.0, 2.0, 3.0], 1, 3, extent, &MapOpts::default()).unwrap();
        let single = illuminance_map(&[5.0], 1, 1, extent, &MapOpts::default()).unwrap();
        assert_eq!((row.width, column.height, single.width), (900, 700, 900));
        // One row: the colour along v is constant.
        let layout = layout_of(&[1.0, 2.0, 3.0], extent, &MapOpts::default());
        let x = (layout.plot_x + layout.plot_w / 3) as usize;
        let top = row.get(x, layout.plot_y as usize + 1);
        assert_eq!(row.get(x, (layout.plot_y + layout.plot_h - 2) as usize), top);
    }

    #[test]
    fn extreme_extents_and_values_give_a_picture() {
        let values = [1.0, f64::INFINITY, -f64::INFINITY, 2.0, f64::MAX, 0.0];
        for extent in [[-1e308, 1e308, 0.0, 1.0], [0.0, 1e-300, 0.0, 1e-300], [1e12, 1e12 + 1.0, -5.0, 5.0]] {
            let image = illuminance_map(&values, 3, 2, extent, &MapOpts::default()).unwrap();
            assert_eq!((image.width, image.height), (900, 700), "{extent:?}");
        }
    }

    #[test]
    fn random_odd_input_gives_a_picture_or_an_invalid_parameter() {
        // Grids of 1 to 6 cells a side holding ordinary, huge, tiny, infinite and NaN values, over
        // extents that are sometimes empty or reversed, at small sizes (fixed seed).
        let mut rng = crate::rng::Pcg32::new(0x5EED, 7);
        let odd = [0.0, -0.0, 1.0, -3.5, 1e300, -1e300, 1e-300, f64::MAX, f64::INFINITY, -f64::INFINITY, f64::NAN];
        for _ in 0..300 {
            let mut pick = |n: usize| (rng.next_u32() as usize) % n;
            let (nx, ny) = (1 + pick(6), 1 + pick(6));
            let values: Vec<f64> =
                (0..nx * ny).map(|_| if pick(3) == 0 { odd[pick(odd.len())] } else { pick(1000) as f64 }).collect();
            let mut extent = [0.0, 1.0 + pick(20) as f64, -(pick(5) as f64), 1.0 + pick(5) as f64];
            if pick(10) == 0 {
                extent[pick(4)] = odd[pick(odd.len())];
            }
            let opts = MapOpts {
                width: 100 + 100 * pick(6),
                height: 80 + 100 * pick(5),
                levels: if pick(4) == 0 { Some(vec![odd[pick(4)], 500.0]) } else { None },
                interpolation: if pick(2) == 0 { Interpolation::Nearest } else { Interpolation::Bilinear },
                font_scale: 1 + pick(3),
                ..MapOpts::default()
            };
            match illuminance_map(&values, nx, ny, extent, &opts) {
                Ok(image) => assert_eq!(image.pixels.len(), opts.width * opts.height),
                Err(Error::InvalidParameter(m)) => assert!(m.starts_with("illuminance map: "), "{m}"),
                Err(e) => panic!("{e}"),
            }
        }
    }

    #[test]
    fn bad_input_is_an_invalid_parameter_naming_the_map() {
        let extent = [0.0, 1.0, 0.0, 1.0];
        let opts = MapOpts::default();
        type Case = (Vec<f64>, usize, usize, [f64; 4], MapOpts);
        let cases: Vec<Case> = vec![
            (vec![1.0; 3], 2, 2, extent, opts.clone()),
            (vec![], 0, 2, extent, opts.clone()),
            (vec![1.0; 4], 2, 2, [0.0, 0.0, 0.0, 1.0], opts.clone()),
            (vec![1.0; 4], 2, 2, [0.0, f64::NAN, 0.0, 1.0], opts.clone()),
            (vec![1.0; 4], 2, 2, [1.0, 0.0, 0.0, 1.0], opts.clone()),
            (vec![1.0; 4], 2, 2, extent, MapOpts { width: 60, height: 40, ..opts.clone() }),
            (vec![1.0; 4], 2, 2, extent, MapOpts { width: 0, ..opts.clone() }),
            (vec![1.0; 4], 2, 2, extent, MapOpts { font_scale: 0, ..opts.clone() }),
            (vec![1.0; 4], 2, 2, extent, MapOpts { range: Some((2.0, 1.0)), ..opts.clone() }),
            (vec![1.0; 4], 2, 2, extent, MapOpts { levels: Some(vec![f64::INFINITY]), ..opts.clone() }),
        ];
        for (values, nx, ny, extent, opts) in cases {
            let error = illuminance_map(&values, nx, ny, extent, &opts).unwrap_err();
            assert!(
                matches!(&error, Error::InvalidParameter(m) if m.starts_with("illuminance map: ")),
                "{nx} × {ny}, {extent:?}: {error}"
            );
        }
    }
}
