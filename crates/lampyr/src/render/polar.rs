//! The luminaire polar diagram: luminous intensity in cd/klm against the angle γ from nadir, in a
//! vertical C-plane pair, as lighting catalogues draw it.
//!
//! γ = 0° points down (nadir) and γ = 180° up (zenith). The right half of the diagram is one C plane
//! and the left half the opposite one (C0 right and C180 left; C90 right and C270 left), so a point
//! of intensity I at angle γ lies at
//!
//! x = x_c ± r sin γ, y = y_c + r cos γ (pixels, y down), r = R · I / I_scale,
//!
//! with + on the right, R the outer ring's radius in pixels and I_scale the outer ring's value.
//! Concentric rings are drawn at nice intensities, radial lines every 30°.

use super::canvas::Canvas;
use super::font::{text_width, CAP_HEIGHT, LINE_HEIGHT};
use super::image::{HAlign, Image, LineStyle, Point, Rgb, VAlign, BLACK, GRID_GREY, WHITE};
use super::map::check_size;
use super::svg::Svg;
use super::ticks::{format_tick, nice_step, ticks_with_step};
use crate::photometry::IntensityDistribution;
use crate::{Error, Result};

/// One curve of a polar diagram: the intensities of a C-plane pair against γ.
#[derive(Clone, Debug, PartialEq)]
pub struct PolarCurve {
    /// Shown in the legend (for example "C0 – C180").
    pub label: String,
    /// Points (γ in degrees from nadir, 0 to 180; intensity, cd/klm ≥ 0) of the plane drawn on the
    /// right, in the order they are joined. A NaN intensity leaves a gap.
    pub right: Vec<(f64, f64)>,
    /// Points of the opposite plane, drawn on the left, in the same form.
    pub left: Vec<(f64, f64)>,
    /// Dashed (as the second plane pair is, by custom) or solid.
    pub dashed: bool,
}

/// What a polar diagram shows and how.
#[derive(Clone, Debug, PartialEq)]
pub struct PolarOpts {
    /// Size of the picture, pixels.
    pub width: usize,
    pub height: usize,
    /// Written centred at the top; empty for none.
    pub title: String,
    /// The intensities' unit, written at the top left of the diagram.
    pub unit: String,
    /// Value of the outer ring; `None` for the first nice ring at or above the largest intensity.
    pub scale_max: Option<f64>,
    /// Text size, font pixels per image pixel (1 to 8).
    pub font_scale: usize,
}

impl Default for PolarOpts {
    fn default() -> Self {
        PolarOpts {
            width: 800,
            height: 800,
            title: "Luminous intensity distribution".into(),
            unit: "cd/klm".into(),
            scale_max: None,
            font_scale: 2,
        }
    }
}

/// Colours of the curves, in order, repeating.
pub const CURVE_COLOURS: [Rgb; 5] = [[24, 78, 190], [200, 30, 40], [20, 140, 60], [230, 120, 0], [120, 50, 160]];

/// Distance from the outer ring to the centres of the angle labels, pixels at font scale 1.
const LABEL_GAP: f64 = 8.0;

/// Where the diagram lies in the picture.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Layout {
    centre: Point,
    /// Radius of the outer ring, pixels.
    radius: f64,
    /// Value at the outer ring (cd/klm).
    scale_max: f64,
    /// Step between rings (cd/klm).
    ring_step: f64,
    /// Top of the legend, pixels.
    legend_y: i64,
}

impl Layout {
    /// Pixel position of intensity `value` at angle `gamma` (degrees) on the right (`side` = 1) or
    /// left (`side` = −1) half.
    fn point(&self, gamma: f64, value: f64, side: f64) -> Point {
        let r = self.radius * value / self.scale_max;
        let g = gamma.to_radians();
        (self.centre.0 + side * r * g.sin(), self.centre.1 + r * g.cos())
    }
}

/// Draws the polar diagram of `planes`: rings, radial lines every 30° with their angles, ring
/// values, the curves (solid or dashed, each in its own colour from [`CURVE_COLOURS`]) and a legend.
///
/// Errors ([`Error::InvalidParameter`]): a γ outside [0°, 180°], an intensity that is negative or
/// infinite, a scale that is not positive and finite, or bad options.
pub fn polar_intensity_plot(planes: &[PolarCurve], opts: &PolarOpts) -> Result<Image> {
    check_size(opts.width, opts.height, opts.font_scale, "polar plot")?;
    let mut image = Image::new(opts.width, opts.height, WHITE);
    draw_polar_intensity(&mut image, planes, opts)?;
    Ok(image)
}

/// The same diagram as [`polar_intensity_plot`], as an SVG picture (text as text).
pub fn polar_intensity_svg(planes: &[PolarCurve], opts: &PolarOpts) -> Result<Svg> {
    check_size(opts.width, opts.height, opts.font_scale, "polar plot")?;
    let mut svg = Svg::new(opts.width, opts.height);
    draw_polar_intensity(&mut svg, planes, opts)?;
    Ok(svg)
}

/// Draws the diagram of [`polar_intensity_plot`] on `canvas`, which is `opts.width` × `opts.height`.
pub fn draw_polar_intensity(canvas: &mut dyn Canvas, planes: &[PolarCurve], opts: &PolarOpts) -> Result<()> {
    check_size(opts.width, opts.height, opts.font_scale, "polar plot")?;
    for curve in planes {
        for (side, points) in [("right", &curve.right), ("left", &curve.left)] {
            if let Some((k, &(g, v))) =
                points.iter().enumerate().find(|(_, &(g, v))| !(0.0..=180.0).contains(&g) || v < 0.0 || v.is_infinite())
            {
                return Err(Error::InvalidParameter(format!(
                    "polar plot: curve {:?}, {side} point {k}: γ = {g}° must lie in [0°, 180°] and the intensity {v} \
                     must be finite and not negative",
                    curve.label
                )));
            }
        }
    }
    let largest = planes.iter().flat_map(|c| c.right.iter().chain(&c.left)).map(|p| p.1).filter(|v| v.is_finite());
    let largest = largest.fold(0.0, f64::max);
    let layout = layout(opts, planes.len(), largest)?;
    let image = canvas;
    let s = opts.font_scale as i64;
    let (cx, cy) = layout.centre;

    // Rings, and their values just inside them along the upward axis.
    let mut rings = ticks_with_step(layout.ring_step, layout.scale_max, layout.ring_step);
    if rings.last().map_or(true, |&r| r < layout.scale_max * (1.0 - 1e-9)) {
        rings.push(layout.scale_max);
    }
    for &ring in &rings {
        let r = layout.radius * ring / layout.scale_max;
        let outer = (ring - layout.scale_max).abs() < 1e-9 * layout.scale_max;
        image.draw_circle((cx, cy), r, &LineStyle::solid(if outer { [120, 120, 120] } else { GRID_GREY }, 1.0));
    }
    // Radial lines every 30°, through the centre.
    for k in 0..6 {
        let g = (30.0 * k as f64).to_radians();
        let (dx, dy) = (layout.radius * g.sin(), layout.radius * g.cos());
        image.draw_line((cx - dx, cy - dy), (cx + dx, cy + dy), &LineStyle::solid(GRID_GREY, 1.0));
    }
    for &ring in &rings {
        let r = layout.radius * ring / layout.scale_max;
        let label = format_tick(ring, layout.ring_step);
        let (x, y) = ((cx + 3.0 * s as f64) as i64, (cy - r + 3.0) as i64);
        let (bx, by, bw, bh) = super::image::text_box(x, y, &label, opts.font_scale, HAlign::Left, VAlign::Top);
        image.fill_rect(bx - 1, by - 1, bw + 2, bh + 2, WHITE);
        image.draw_text_aligned(bx, by, &label, [90, 90, 90], opts.font_scale, (HAlign::Left, VAlign::Top));
    }
    // Angle labels outside the outer ring.
    let label_radius = layout.radius + LABEL_GAP * s as f64;
    for k in 0..=6 {
        let gamma = 30.0 * k as f64;
        for side in [1.0, -1.0] {
            if side < 0.0 && (k == 0 || k == 6) {
                continue;
            }
            let g = gamma.to_radians();
            let (x, y) = (cx + side * label_radius * g.sin(), cy + label_radius * g.cos());
            let text = format!("{gamma}°");
            let h = if k == 0 || k == 6 {
                HAlign::Centre
            } else if side > 0.0 {
                HAlign::Left
            } else {
                HAlign::Right
            };
            let x = x as i64
                - if h == HAlign::Left {
                    2 * s
                } else if h == HAlign::Right {
                    -2 * s
                } else {
                    0
                };
            image.draw_text_aligned(x, y as i64, &text, BLACK, opts.font_scale, (h, VAlign::Middle));
        }
    }

    // The curves.
    for (k, curve) in planes.iter().enumerate() {
        let style = curve_style(k, curve.dashed);
        for run in curve_runs(curve, &layout) {
            image.draw_polyline(&run, &style);
        }
    }

    // Title, unit and legend.
    if !opts.title.is_empty() {
        let x = opts.width as i64 / 2;
        image.draw_text_aligned(x, 8 * s, &opts.title, BLACK, opts.font_scale + 1, (HAlign::Centre, VAlign::Top));
    }
    let unit_y = (cy - label_radius) as i64 - (CAP_HEIGHT as i64) * s;
    image.draw_text_aligned(8 * s, unit_y.max(0), &opts.unit, BLACK, opts.font_scale, (HAlign::Left, VAlign::Top));
    for (k, curve) in planes.iter().enumerate() {
        let y = (layout.legend_y + (k * LINE_HEIGHT) as i64 * s + (CAP_HEIGHT as i64 * s) / 2) as f64 + 0.5;
        let x0 = cx - 0.5 * legend_width(planes, opts.font_scale) as f64;
        let sample = 24.0 * s as f64;
        image.draw_line((x0, y), (x0 + sample, y), &curve_style(k, curve.dashed));
        let text_x = (x0 + sample) as i64 + 4 * s;
        image.draw_text_aligned(text_x, y as i64, &curve.label, BLACK, opts.font_scale, (HAlign::Left, VAlign::Middle));
    }
    Ok(())
}

/// The line style of curve `k`.
fn curve_style(k: usize, dashed: bool) -> LineStyle {
    let colour = CURVE_COLOURS[k % CURVE_COLOURS.len()];
    if dashed {
        LineStyle::dashed(colour, 2.0, 9.0, 6.0)
    } else {
        LineStyle::solid(colour, 2.0)
    }
}

/// Width of the legend's widest entry, pixels.
fn legend_width(planes: &[PolarCurve], font_scale: usize) -> usize {
    let widest = planes.iter().map(|c| text_width(&c.label, font_scale)).max().unwrap_or(0);
    (24 + 4) * font_scale + widest
}

/// The curve as polylines in pixels: the right half in its order, then the left half back in
/// reverse, closed where both halves are given; split at NaN intensities.
fn curve_runs(curve: &PolarCurve, layout: &Layout) -> Vec<Vec<Point>> {
    let mut points: Vec<Option<Point>> = Vec::new();
    let at = |side: f64| move |&(g, v): &(f64, f64)| (!v.is_nan()).then(|| layout.point(g, v, side));
    points.extend(curve.right.iter().map(at(1.0)));
    points.extend(curve.left.iter().rev().map(at(-1.0)));
    if !curve.right.is_empty() && !curve.left.is_empty() {
        points.push(points[0]);
    }
    let mut runs = vec![Vec::new()];
    for p in points {
        match p {
            Some(p) => runs.last_mut().expect("runs is never empty").push(p),
            None => runs.push(Vec::new()),
        }
    }
    runs.retain(|r| !r.is_empty());
    runs
}

/// Places the diagram: the outer ring as large as the picture allows below the title and above
/// the legend, with room for the angle labels.
fn layout(opts: &PolarOpts, curves: usize, largest: f64) -> Result<Layout> {
    let s = opts.font_scale as f64;
    let (scale_max, ring_step) = match opts.scale_max {
        Some(m) if m > 0.0 && m.is_finite() => (m, nice_step(m / 5.0).unwrap_or(m)),
        Some(m) => {
            return Err(Error::InvalidParameter(format!("polar plot: scale {m} must be positive and finite")));
        }
        None => {
            let largest = if largest > 0.0 { largest } else { 100.0 };
            let step = nice_step(largest / 5.0).unwrap_or(largest);
            ((largest / step * (1.0 - 1e-12)).ceil().max(1.0) * step, step)
        }
    };
    if !scale_max.is_finite() {
        return Err(Error::InvalidParameter(format!("polar plot: intensity {largest} is too large to draw")));
    }
    let title = if opts.title.is_empty() { 0.0 } else { (CAP_HEIGHT as f64) * (s + 1.0) + 16.0 * s };
    let legend = (curves * LINE_HEIGHT) as f64 * s + 8.0 * s;
    let label_room = (LABEL_GAP + CAP_HEIGHT as f64) * s;
    let side_room = text_width("150°", opts.font_scale) as f64 + 8.0 * s;
    let radius_w = opts.width as f64 / 2.0 - side_room - 4.0 * s;
    let radius_h = (opts.height as f64 - title - legend - 8.0 * s) / 2.0 - label_room;
    let radius = radius_w.min(radius_h).floor();
    if radius < 20.0 {
        return Err(Error::InvalidParameter(format!(
            "polar plot: a picture of {} × {} pixels leaves no room for the diagram",
            opts.width, opts.height
        )));
    }
    let centre = ((opts.width / 2) as f64, (title + label_room + radius + 4.0 * s).round());
    let legend_y = (centre.1 + radius + label_room + 6.0 * s) as i64;
    Ok(Layout { centre, radius, scale_max, ring_step, legend_y })
}

/// The C0–C180 and C90–C270 curves of `distribution` in cd/klm for a lamp flux of `lamp_flux_lm`:
/// I(C, γ) × 1000 / Φ_lamp sampled every 1° of γ from 0° to 180°. C0 is drawn on the right and C180 on
/// the left (solid); C90 on the right and C270 on the left (dashed).
pub fn polar_curves_from(distribution: &IntensityDistribution, lamp_flux_lm: f64) -> Result<Vec<PolarCurve>> {
    if !(lamp_flux_lm > 0.0 && lamp_flux_lm.is_finite()) {
        return Err(Error::InvalidParameter(format!(
            "polar curves: lamp flux {lamp_flux_lm} lm must be positive and finite"
        )));
    }
    let per_klm = 1000.0 / lamp_flux_lm;
    let plane = |c: f64| -> Vec<(f64, f64)> {
        (0..=180).map(|g| (g as f64, distribution.intensity_at(c, g as f64) * per_klm)).collect()
    };
    Ok(vec![
        PolarCurve { label: "C0 – C180".into(), right: plane(0.0), left: plane(180.0), dashed: false },
        PolarCurve { label: "C90 – C270".into(), right: plane(90.0), left: plane(270.0), dashed: true },
    ])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::photometry::Symmetry;
    use crate::render::image::read_png;

    /// Whether `p` is drawn in (or blended towards) curve colour `k` rather than white or grey.
    fn is_curve(p: Rgb, k: usize) -> bool {
        let c = CURVE_COLOURS[k];
        p.iter().zip(&c).map(|(a, b)| (*a as i32 - *b as i32).abs()).sum::<i32>() < 60
    }

    /// Whether `p` is colourful (a curve, or curves blended), not white or a grey of the grid.
    fn is_colourful(p: Rgb) -> bool {
        p.iter().max().unwrap() - p.iter().min().unwrap() > 60
    }

    /// Distances from the centre, along the ray at γ on `side`, of the pixels in curve colour `k`
    /// (`None`: of any colourful pixel).
    fn radii_along(image: &Image, layout: &Layout, gamma: f64, side: f64, k: Option<usize>) -> Vec<f64> {
        let g = gamma.to_radians();
        let mut radii = Vec::new();
        let mut r = 0.0;
        while r < layout.radius + 5.0 {
            let (x, y) = (layout.centre.0 + side * r * g.sin(), layout.centre.1 + r * g.cos());
            if image.get(x as usize, y as usize).is_some_and(|p| k.map_or(is_colourful(p), |k| is_curve(p, k))) {
                radii.push(r);
            }
            r += 0.25;
        }
        radii
    }

    #[test]
    fn uniform_source_draws_a_circle_of_the_right_radius() {
        // 1000 lm spread evenly: I = 1000 / (4π) cd = 79.58 cd/klm everywhere; the outer ring is 80.
        let flux = 1000.0;
        let distribution = IntensityDistribution::uniform(flux / (4.0 * std::f64::consts::PI)).unwrap();
        let curves = polar_curves_from(&distribution, flux).unwrap();
        let opts = PolarOpts::default();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("polar.png");
        polar_intensity_plot(&curves, &opts).unwrap().save_png(&path).unwrap();
        let image = read_png(&path);
        assert_eq!((image.width, image.height), (800, 800));
        let layout = layout(&opts, 2, 1000.0 / (4.0 * std::f64::consts::PI)).unwrap();
        assert_eq!((layout.scale_max, layout.ring_step), (80.0, 20.0));
        let expected = layout.radius * 1000.0 / (4.0 * std::f64::consts::PI) / 80.0;
        // The dashed C90 curve lies over the solid one, and both near the outer ring: look for any
        // colourful pixel (the grid is grey).
        for gamma in [15.0, 45.0, 75.0, 105.0, 135.0, 165.0] {
            for side in [1.0, -1.0] {
                let radii = radii_along(&image, &layout, gamma, side, None);
                assert!(!radii.is_empty(), "γ = {gamma}, side {side}: no curve");
                for r in radii {
                    assert!((r - expected).abs() <= 2.0, "γ = {gamma}, side {side}: curve at {r}, expected {expected}");
                }
            }
        }
    }

    #[test]
    fn right_half_is_c0_and_left_half_is_c180() {
        // Light only into the C0 half-space (x > 0): I = 100 sin γ cos C there, 0 elsewhere.
        let distribution = IntensityDistribution::from_fn(Symmetry::None, 15.0, 5.0, |c: f64, g: f64| {
            100.0 * g.to_radians().sin() * c.to_radians().cos().max(0.0)
        })
        .unwrap();
        let curves = polar_curves_from(&distribution, 1000.0).unwrap();
        assert_eq!(curves.len(), 2);
        assert_eq!((curves[0].label.as_str(), curves[0].dashed), ("C0 – C180", false));
        assert_eq!((curves[1].label.as_str(), curves[1].dashed), ("C90 – C270", true));
        assert_eq!(curves[0].right.len(), 181);
        assert!((curves[0].right[90].1 - 100.0).abs() < 1e-9);
        assert!(curves[0].left.iter().all(|p| p.1 == 0.0));
        let opts = PolarOpts { scale_max: Some(100.0), ..PolarOpts::default() };
        let image = polar_intensity_plot(&curves[..1], &opts).unwrap();
        let layout = layout(&opts, 1, 100.0).unwrap();
        // At γ = 90° the C0 curve reaches the outer ring on the right.
        let (x, y) = layout.point(90.0, 100.0, 1.0);
        assert!(is_curve(image.get(x as usize, y as usize).unwrap(), 0));
        let (x, y) = layout.point(90.0, 100.0, -1.0);
        assert!(!is_curve(image.get(x as usize, y as usize).unwrap(), 0));
        // At γ = 60° the right curve lies at r = R sin 60°; the left one is at the centre, where
        // the right one starts and ends too.
        let radii: Vec<f64> =
            radii_along(&image, &layout, 60.0, 1.0, Some(0)).into_iter().filter(|&r| r > 3.0).collect();
        let expected = layout.radius * 60f64.to_radians().sin();
        assert!(!radii.is_empty() && radii.iter().all(|r| (r - expected).abs() <= 2.0), "{radii:?} vs {expected}");
        assert!(radii_along(&image, &layout, 60.0, -1.0, Some(0)).iter().all(|&r| r < 3.0));
    }

    #[test]
    fn gamma_zero_is_at_the_bottom() {
        let curve =
            PolarCurve { label: "down".into(), right: vec![(0.0, 50.0), (10.0, 50.0)], left: vec![], dashed: false };
        let opts = PolarOpts { scale_max: Some(50.0), ..PolarOpts::default() };
        let image = polar_intensity_plot(&[curve], &opts).unwrap();
        let layout = layout(&opts, 1, 50.0).unwrap();
        let (x, y) = (layout.centre.0 + 1.0, layout.centre.1 + layout.radius);
        assert!(is_curve(image.get(x as usize, y as usize).unwrap(), 0), "{:?}", image.get(x as usize, y as usize));
        let (x, y) = (layout.centre.0 + 1.0, layout.centre.1 - layout.radius);
        assert!(!is_curve(image.get(x as usize, y as usize).unwrap(), 0));
    }

    #[test]
    fn rings_are_nice_and_the_outer_ring_holds_the_largest_value() {
        let opts = PolarOpts::default();
        for (largest, scale, step) in
            [(79.6, 80.0, 20.0), (230.0, 250.0, 50.0), (0.0, 100.0, 20.0), (1000.0, 1000.0, 200.0), (0.9, 1.0, 0.2)]
        {
            let l = layout(&opts, 2, largest).unwrap();
            assert_eq!((l.scale_max, l.ring_step), (scale, step), "largest {largest}");
        }
    }

    #[test]
    fn empty_curves_and_gaps_still_give_a_picture() {
        assert!(polar_intensity_plot(&[], &PolarOpts::default()).is_ok());
        let curve = PolarCurve {
            label: "gap".into(),
            right: vec![(0.0, 10.0), (30.0, f64::NAN), (60.0, 10.0), (90.0, 10.0)],
            left: vec![],
            dashed: true,
        };
        let runs = curve_runs(&curve, &layout(&PolarOpts::default(), 1, 10.0).unwrap());
        assert_eq!(runs.iter().map(Vec::len).collect::<Vec<_>>(), vec![1, 2]);
        assert!(polar_intensity_plot(&[curve], &PolarOpts::default()).is_ok());
    }

    #[test]
    fn bad_input_is_an_invalid_parameter() {
        let curve = |g: f64, v: f64| PolarCurve { label: "c".into(), right: vec![(g, v)], left: vec![], dashed: false };
        for bad in [curve(-1.0, 1.0), curve(181.0, 1.0), curve(10.0, -1.0), curve(10.0, f64::INFINITY)] {
            let error = polar_intensity_plot(&[bad], &PolarOpts::default()).unwrap_err();
            assert!(matches!(&error, Error::InvalidParameter(m) if m.starts_with("polar plot: curve")), "{error}");
        }
        let huge = curve(10.0, f64::MAX);
        assert!(matches!(polar_intensity_plot(&[huge], &PolarOpts::default()), Err(Error::InvalidParameter(_))));
        let tiny = PolarOpts { width: 50, height: 50, ..PolarOpts::default() };
        assert!(matches!(polar_intensity_plot(&[], &tiny), Err(Error::InvalidParameter(_))));
        let bad_scale = PolarOpts { scale_max: Some(0.0), ..PolarOpts::default() };
        assert!(matches!(polar_intensity_plot(&[], &bad_scale), Err(Error::InvalidParameter(_))));
        let distribution = IntensityDistribution::uniform(1.0).unwrap();
        assert!(matches!(polar_curves_from(&distribution, 0.0), Err(Error::InvalidParameter(_))));
        assert!(matches!(polar_curves_from(&distribution, f64::NAN), Err(Error::InvalidParameter(_))));
    }
}
