//! Charts of a result against the parameters it depends on: [`line_chart`], one quantity against
//! one parameter with a line for each setting of the others, and [`heat_map`], a quantity over two
//! parameters, one cell a pair of values, written in the cell and coloured on the colour bar.
//!
//! Both keep their inputs' order and spacing: a line chart's x axis is linear in the parameter,
//! a heat map's columns and rows are the parameter values as given (equal cells, whatever the
//! spacing of the values).

use super::canvas::Canvas;
use super::colormap::{colour, lightness, normalise};
use super::colour_bar::{value_range, ColourBar, BAR_WIDTH};
use super::font::{text_width, ADVANCE, CAP_HEIGHT, LINE_HEIGHT};
use super::image::{HAlign, Image, LineStyle, Point, VAlign, BLACK, GRID_GREY, NAN_GREY, WHITE};
use super::map::check_size;
use super::svg::Svg;
use super::ticks::{format_tick, nice_ticks, tick_step};
use crate::{Error, Result};

/// Most lines a legend lists; past it the lines are drawn but not named.
const MAX_LEGEND: usize = 16;

/// Size and text of a chart.
#[derive(Clone, Debug, PartialEq)]
pub struct ChartOpts {
    /// Size of the picture, pixels.
    pub width: usize,
    pub height: usize,
    /// Written centred at the top; empty for none.
    pub title: String,
    /// Names of the axes with their units.
    pub x_label: String,
    pub y_label: String,
    /// Text size, font pixels per image pixel (1 to 8).
    pub font_scale: usize,
}

impl Default for ChartOpts {
    fn default() -> Self {
        ChartOpts {
            width: 900,
            height: 600,
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            font_scale: 2,
        }
    }
}

/// One line of a chart: points joined in the order of x, non-finite points left out.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Its name in the legend; empty for none.
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

/// The range of `values` widened to nice ticks: (low, high, ticks).
fn axis(values: impl Iterator<Item = f64>, intervals: usize) -> (f64, f64, Vec<f64>) {
    let (mut low, mut high) =
        values.filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
    if low > high {
        (low, high) = (0.0, 1.0);
    }
    if high <= low {
        let pad = if low == 0.0 { 1.0 } else { low.abs() / 10.0 };
        (low, high) = (low - pad, high + pad);
    }
    let pad = (high - low) * 0.04;
    let ticks = nice_ticks(low - pad, high + pad, intervals);
    (low - pad, high + pad, ticks)
}

/// Colour of line `k` of `n`: spread over the colour map, its lightest end left out (it would not
/// show on white).
fn line_colour(k: usize, n: usize) -> super::Rgb {
    if n <= 1 {
        return colour(0.25);
    }
    colour(0.85 * k as f64 / (n - 1) as f64)
}

/// The axes' names (x centred below the plot, y above its top-left corner) and the title.
fn draw_labels(image: &mut dyn Canvas, opts: &ChartOpts, plot_x: i64, plot_y: i64, plot_w: i64) {
    let line = LINE_HEIGHT as i64 * opts.font_scale as i64;
    let at = |image: &mut dyn Canvas, x: i64, y: i64, text: &str, align: (HAlign, VAlign)| {
        image.draw_text_aligned(x, y, text, BLACK, opts.font_scale, align);
    };
    at(image, plot_x + plot_w / 2, opts.height as i64 - line, &opts.x_label, (HAlign::Centre, VAlign::Middle));
    at(image, plot_x, plot_y - line / 2, &opts.y_label, (HAlign::Left, VAlign::Bottom));
    if !opts.title.is_empty() {
        at(image, opts.width as i64 / 2, line, &opts.title, (HAlign::Centre, VAlign::Middle));
    }
}

/// Draws `series` against a linear x and y axis with nice ticks, a grid, the axes' labels, the
/// title and, for more than one line, a legend on the right. Errors
/// ([`Error::InvalidParameter`]): no series with a finite point, or bad options.
pub fn line_chart(series: &[Series], opts: &ChartOpts) -> Result<Image> {
    check_size(opts.width, opts.height, opts.font_scale, "line chart")?;
    let mut image = Image::new(opts.width, opts.height, WHITE);
    draw_line_chart(&mut image, series, opts)?;
    Ok(image)
}

/// The same chart as [`line_chart`], as an SVG picture (text as text).
pub fn line_chart_svg(series: &[Series], opts: &ChartOpts) -> Result<Svg> {
    check_size(opts.width, opts.height, opts.font_scale, "line chart")?;
    let mut svg = Svg::new(opts.width, opts.height);
    draw_line_chart(&mut svg, series, opts)?;
    Ok(svg)
}

/// Draws the chart of [`line_chart`] on `canvas`, which is `opts.width` × `opts.height`.
pub fn draw_line_chart(image: &mut dyn Canvas, series: &[Series], opts: &ChartOpts) -> Result<()> {
    check_size(opts.width, opts.height, opts.font_scale, "line chart")?;
    let finite = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite();
    if !series.iter().any(|s| s.points.iter().any(|p| finite(&p))) {
        return Err(Error::InvalidParameter("line chart: no series has a finite point".into()));
    }
    let s = opts.font_scale as i64;
    let line = LINE_HEIGHT as i64 * s;
    let (x_low, x_high, x_ticks) = axis(series.iter().flat_map(|s| s.points.iter().filter(finite).map(|p| p.0)), 6);
    let (y_low, y_high, y_ticks) = axis(series.iter().flat_map(|s| s.points.iter().filter(finite).map(|p| p.1)), 6);
    let x_step = tick_step(&x_ticks).unwrap_or(x_high - x_low);
    let y_step = tick_step(&y_ticks).unwrap_or(y_high - y_low);
    let y_labels: Vec<String> = y_ticks.iter().map(|&t| format_tick(t, y_step)).collect();
    let widest_y = y_labels.iter().map(|l| text_width(l, opts.font_scale)).max().unwrap_or(0) as i64;

    let named: Vec<&Series> = series.iter().filter(|s| !s.label.is_empty()).take(MAX_LEGEND).collect();
    let legend_w = if series.len() > 1 && !named.is_empty() {
        named.iter().map(|s| text_width(&s.label, opts.font_scale)).max().unwrap_or(0) as i64 + 6 * ADVANCE as i64 * s
    } else {
        0
    };
    let plot_x = widest_y + 3 * ADVANCE as i64 * s;
    let plot_y = if opts.title.is_empty() { line } else { 3 * line };
    let plot_w = opts.width as i64 - plot_x - legend_w - 2 * ADVANCE as i64 * s;
    let plot_h = opts.height as i64 - plot_y - 3 * line;
    if plot_w < 40 || plot_h < 40 {
        return Err(Error::InvalidParameter(format!(
            "line chart: a picture of {} × {} pixels leaves no room for the plot at font scale {}",
            opts.width, opts.height, opts.font_scale
        )));
    }
    let to_pixel = |(x, y): (f64, f64)| -> Point {
        (
            plot_x as f64 + (x - x_low) / (x_high - x_low) * plot_w as f64,
            (plot_y + plot_h) as f64 - (y - y_low) / (y_high - y_low) * plot_h as f64,
        )
    };

    let grid = LineStyle::solid(GRID_GREY, 1.0);
    for (&t, label) in y_ticks.iter().zip(&y_labels) {
        let (_, y) = to_pixel((x_low, t));
        image.draw_line((plot_x as f64, y), ((plot_x + plot_w) as f64, y), &grid);
        image.draw_text_aligned(
            plot_x - 2 * s,
            y as i64,
            label,
            BLACK,
            opts.font_scale,
            (HAlign::Right, VAlign::Middle),
        );
    }
    for &t in &x_ticks {
        let (x, _) = to_pixel((t, y_low));
        image.draw_line((x, plot_y as f64), (x, (plot_y + plot_h) as f64), &grid);
        let label = format_tick(t, x_step);
        image.draw_text_aligned(
            x as i64,
            plot_y + plot_h + 3 * s,
            &label,
            BLACK,
            opts.font_scale,
            (HAlign::Centre, VAlign::Top),
        );
    }
    image.stroke_rect(plot_x, plot_y, plot_w + 1, plot_h + 1, BLACK);

    for (k, one) in series.iter().enumerate() {
        let style = LineStyle::solid(line_colour(k, series.len()), 2.0);
        let mut points: Vec<(f64, f64)> = one.points.iter().filter(finite).copied().collect();
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        let pixels: Vec<Point> = points.iter().map(|&p| to_pixel(p)).collect();
        image.draw_polyline(&pixels, &style);
        for &p in &pixels {
            image.draw_circle(p, 1.5 * s as f64, &style);
        }
    }

    if legend_w > 0 {
        let x = plot_x + plot_w + 2 * ADVANCE as i64 * s;
        for (k, one) in series.iter().enumerate().filter(|(_, s)| !s.label.is_empty()).take(MAX_LEGEND) {
            let y = plot_y + k as i64 * line + line / 2;
            let style = LineStyle::solid(line_colour(k, series.len()), 2.0);
            image.draw_line((x as f64, y as f64), ((x + 3 * ADVANCE as i64 * s) as f64, y as f64), &style);
            let text_x = x + 4 * ADVANCE as i64 * s;
            image.draw_text_aligned(text_x, y, &one.label, BLACK, opts.font_scale, (HAlign::Left, VAlign::Middle));
        }
    }
    draw_labels(image, opts, plot_x, plot_y, plot_w);
    Ok(())
}

/// Draws `values[i + nx j]` (nx = `x_labels.len()`, ny = `y_labels.len()`) as a grid of equal
/// cells, column i labelled `x_labels[i]` left to right and row j `y_labels[j]` bottom to top, each
/// cell coloured on a colour bar labelled `unit` and holding its value written with `decimals`
/// where it fits (NaN cells grey and empty). Errors ([`Error::InvalidParameter`]): no cells, a
/// number of values other than nx × ny, or bad options.
pub fn heat_map(
    values: &[f64],
    x_labels: &[String],
    y_labels: &[String],
    unit: &str,
    decimals: usize,
    opts: &ChartOpts,
) -> Result<Image> {
    check_size(opts.width, opts.height, opts.font_scale, "heat map")?;
    let mut image = Image::new(opts.width, opts.height, WHITE);
    draw_heat_map(&mut image, values, x_labels, y_labels, unit, decimals, opts)?;
    Ok(image)
}

/// The same heat map as [`heat_map`], as an SVG picture (text as text).
pub fn heat_map_svg(
    values: &[f64],
    x_labels: &[String],
    y_labels: &[String],
    unit: &str,
    decimals: usize,
    opts: &ChartOpts,
) -> Result<Svg> {
    check_size(opts.width, opts.height, opts.font_scale, "heat map")?;
    let mut svg = Svg::new(opts.width, opts.height);
    draw_heat_map(&mut svg, values, x_labels, y_labels, unit, decimals, opts)?;
    Ok(svg)
}

/// Draws the heat map of [`heat_map`] on `canvas`, which is `opts.width` × `opts.height`.
pub fn draw_heat_map(
    image: &mut dyn Canvas,
    values: &[f64],
    x_labels: &[String],
    y_labels: &[String],
    unit: &str,
    decimals: usize,
    opts: &ChartOpts,
) -> Result<()> {
    check_size(opts.width, opts.height, opts.font_scale, "heat map")?;
    let (nx, ny) = (x_labels.len(), y_labels.len());
    if nx == 0 || ny == 0 || nx.checked_mul(ny) != Some(values.len()) {
        return Err(Error::InvalidParameter(format!(
            "heat map: {} values for {nx} × {ny} cells (expected {}, and at least one)",
            values.len(),
            nx * ny
        )));
    }
    let (low, high) = value_range(values, None, "heat map")?;
    let s = opts.font_scale as i64;
    let line = LINE_HEIGHT as i64 * s;
    let widest_y = y_labels.iter().map(|l| text_width(l, opts.font_scale)).max().unwrap_or(0) as i64;
    let mut bar = ColourBar {
        x: 0,
        y: 0,
        width: BAR_WIDTH as i64 * s,
        height: 0,
        low,
        high,
        label: unit,
        marks: &[],
        font_scale: opts.font_scale,
    };
    let plot_x = widest_y + 3 * ADVANCE as i64 * s;
    let plot_y = if opts.title.is_empty() { 2 * line } else { 4 * line };
    let plot_h = opts.height as i64 - plot_y - 3 * line;
    bar.height = plot_h.max(1);
    let plot_w = opts.width as i64 - plot_x - bar.total_width() - 6 * ADVANCE as i64 * s;
    if plot_w < 4 * nx as i64 || plot_h < 4 * ny as i64 || plot_h < 40 {
        return Err(Error::InvalidParameter(format!(
            "heat map: a picture of {} × {} pixels leaves no room for {nx} × {ny} cells at font scale {}",
            opts.width, opts.height, opts.font_scale
        )));
    }
    bar.x = plot_x + plot_w + 3 * ADVANCE as i64 * s;
    bar.y = plot_y;

    let edge = |k: usize, n: usize, length: i64| k as i64 * length / n as i64;
    for j in 0..ny {
        // Row j from the bottom.
        let top = plot_y + plot_h - edge(j + 1, ny, plot_h);
        let bottom = plot_y + plot_h - edge(j, ny, plot_h);
        for i in 0..nx {
            let left = plot_x + edge(i, nx, plot_w);
            let right = plot_x + edge(i + 1, nx, plot_w);
            let v = values[i + nx * j];
            let fill = if v.is_finite() { colour(normalise(v, low, high)) } else { NAN_GREY };
            image.fill_rect(left, top, right - left, bottom - top, fill);
            if v.is_finite() {
                let text = format!("{v:.decimals$}");
                let fits = (text_width(&text, opts.font_scale) as i64) < right - left - 2 * s
                    && (CAP_HEIGHT as i64 * s) < bottom - top - 2 * s;
                if fits {
                    let ink = if lightness(fill) > 0.6 { BLACK } else { WHITE };
                    let at = ((left + right) / 2, (top + bottom) / 2);
                    image.draw_text_aligned(at.0, at.1, &text, ink, opts.font_scale, (HAlign::Centre, VAlign::Middle));
                }
            }
        }
        let label_y = (top + bottom) / 2;
        image.draw_text_aligned(
            plot_x - 2 * s,
            label_y,
            &y_labels[j],
            BLACK,
            opts.font_scale,
            (HAlign::Right, VAlign::Middle),
        );
    }
    for (i, label) in x_labels.iter().enumerate() {
        let x = plot_x + (edge(i, nx, plot_w) + edge(i + 1, nx, plot_w)) / 2;
        image.draw_text_aligned(
            x,
            plot_y + plot_h + 3 * s,
            label,
            BLACK,
            opts.font_scale,
            (HAlign::Centre, VAlign::Top),
        );
    }
    image.stroke_rect(plot_x - 1, plot_y - 1, plot_w + 2, plot_h + 2, BLACK);
    bar.draw(image);
    draw_labels(image, opts, plot_x, plot_y, plot_w);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn count(image: &Image, wanted: impl Fn(super::super::Rgb) -> bool) -> usize {
        (0..image.height)
            .flat_map(|y| (0..image.width).map(move |x| (x, y)))
            .filter(|&(x, y)| image.get(x, y).is_some_and(&wanted))
            .count()
    }

    #[test]
    fn a_line_chart_draws_each_line_in_its_colour() {
        let a = Series { label: "a".into(), points: vec![(1.0, 0.5), (2.0, 0.6), (3.0, f64::NAN), (4.0, 0.7)] };
        let b = Series { label: "b".into(), points: vec![(1.0, 0.4), (4.0, 0.45)] };
        let opts = ChartOpts { title: "escape efficiency".into(), ..Default::default() };
        let image = line_chart(&[a.clone(), b], &opts).unwrap();
        for k in 0..2 {
            let c = line_colour(k, 2);
            assert!(count(&image, |p| p == c) > 50, "line {k} not drawn");
        }
        // The same input gives the same pixels.
        let again =
            line_chart(&[a.clone(), Series { label: "b".into(), points: vec![(1.0, 0.4), (4.0, 0.45)] }], &opts);
        assert_eq!(image.to_png_bytes().unwrap(), again.unwrap().to_png_bytes().unwrap());
        // One point, one value: still a chart.
        let one = Series { label: String::new(), points: vec![(2.0, 2.0)] };
        assert!(line_chart(&[one], &opts).is_ok());
        let empty = Series { label: String::new(), points: vec![(f64::NAN, 1.0)] };
        assert!(line_chart(&[empty], &opts).unwrap_err().to_string().contains("no series"));
    }

    #[test]
    fn a_heat_map_colours_cells_from_low_to_high() {
        let labels = |n: usize| (0..n).map(|i| i.to_string()).collect::<Vec<_>>();
        let values = [0.0, 1.0, 2.0, 3.0, 4.0, f64::NAN];
        let opts = ChartOpts::default();
        let image = heat_map(&values, &labels(3), &labels(2), "%", 1, &opts).unwrap();
        assert!(count(&image, |p| p == colour(0.0)) > 1000, "the lowest cell");
        assert!(count(&image, |p| p == colour(1.0)) > 1000, "the highest cell");
        assert!(count(&image, |p| p == NAN_GREY) > 1000, "the NaN cell");
        let err = heat_map(&values[..5], &labels(3), &labels(2), "%", 1, &opts).unwrap_err();
        assert!(err.to_string().contains("5 values for 3 × 2 cells"), "{err}");
    }
}
