//! The vertical colour bar beside a false-colour picture: the colour map from the low end (bottom)
//! to the high end (top), nice ticks labelled in the quantity's unit, and optional marks (the
//! iso-line levels), and the value range a picture is coloured over.

use super::canvas::Canvas;
use super::colormap::{colour, lightness};
use super::image::{HAlign, Image, VAlign, BLACK, WHITE};
use super::ticks::{format_tick, nice_ticks, tick_step};
use crate::{Error, Result};

/// Width of the bar's gradient, pixels at font scale 1 (scaled with the text).
pub(crate) const BAR_WIDTH: usize = 11;
/// Length of a tick mark outside the bar, pixels at font scale 1.
pub(crate) const TICK_LENGTH: usize = 3;

/// Where a colour bar goes and what it shows.
pub(crate) struct ColourBar<'a> {
    /// Left edge of the gradient, pixels.
    pub x: i64,
    /// Top edge of the gradient, pixels.
    pub y: i64,
    /// Size of the gradient, pixels.
    pub width: i64,
    pub height: i64,
    /// Values at the bottom and top ends.
    pub low: f64,
    pub high: f64,
    /// Written above the bar (the unit, or the quantity and its unit).
    pub label: &'a str,
    /// Values marked by a line across the bar (iso-line levels).
    pub marks: &'a [f64],
    pub font_scale: usize,
}

impl ColourBar<'_> {
    /// Row of the image (pixel centre, y) where `value` lies: the top row's centre for `high`, the
    /// bottom row's for `low`, linear between.
    pub fn row_of(&self, value: f64) -> f64 {
        let t = if self.high > self.low { (value - self.low) / (self.high - self.low) } else { 0.5 };
        self.y as f64 + 0.5 + (1.0 - t) * (self.height - 1).max(0) as f64
    }

    /// Width the bar takes with its ticks and their labels, pixels.
    pub fn total_width(&self) -> i64 {
        let labels = self.tick_labels();
        let widest = labels.iter().map(|(_, l)| super::font::text_width(l, self.font_scale)).max().unwrap_or(0);
        self.width + (2 * TICK_LENGTH * self.font_scale + widest) as i64
    }

    /// The ticks and their labels.
    fn tick_labels(&self) -> Vec<(f64, String)> {
        let ticks = nice_ticks(self.low, self.high, ((self.height / 60).max(2) as usize).min(8));
        let step = tick_step(&ticks).unwrap_or_else(|| (self.high - self.low).abs().max(self.high.abs()));
        ticks.iter().map(|&t| (t, format_tick(t, step))).collect()
    }

    /// Draws the bar, its frame, ticks, labels, marks and title into `image`.
    pub fn draw(&self, image: &mut dyn Canvas) {
        let s = self.font_scale as i64;
        // The gradient, one colour per row: t = 1 at the top row, 0 at the bottom row.
        let mut gradient = Image::new(self.width.max(1) as usize, self.height.max(1) as usize, WHITE);
        for row in 0..self.height {
            let t = if self.height > 1 { 1.0 - row as f64 / (self.height - 1) as f64 } else { 0.5 };
            gradient.fill_rect(0, row, self.width, 1, colour(t));
        }
        if self.width > 0 && self.height > 0 {
            image.draw_image(self.x, self.y, &gradient);
        }
        image.stroke_rect(self.x - 1, self.y - 1, self.width + 2, self.height + 2, BLACK);
        // Marks across the bar, dark on light colours and light on dark ones.
        for &mark in self.marks {
            if !(mark >= self.low && mark <= self.high) {
                continue;
            }
            let y = self.row_of(mark);
            let t = if self.high > self.low { (mark - self.low) / (self.high - self.low) } else { 0.5 };
            let ink = if lightness(colour(t)) > 0.6 { BLACK } else { WHITE };
            image.fill_rect(self.x, y.floor() as i64, self.width, 1, ink);
        }
        // Ticks and their labels on the right.
        let right = self.x + self.width + 1;
        for (value, label) in self.tick_labels() {
            let y = self.row_of(value).floor() as i64;
            image.fill_rect(right, y, TICK_LENGTH as i64 * s, 1, BLACK);
            let text_x = right + 2 * TICK_LENGTH as i64 * s;
            image.draw_text_aligned(text_x, y, &label, BLACK, self.font_scale, (HAlign::Left, VAlign::Middle));
        }
        // The label above.
        let label_y = self.y - 1 - 4 * s;
        let centre = self.x + self.width / 2;
        image.draw_text_aligned(centre, label_y, self.label, BLACK, self.font_scale, (HAlign::Centre, VAlign::Bottom));
    }
}

/// The range [low, high] a picture is coloured over: `given` where there is one (it must be finite
/// and increasing), else the smallest and largest finite value. A range of one value v is widened to
/// v ± max(|v|/10, 1e-12) (v ± 1 for v = 0), so that a constant field takes the middle colour; no
/// finite value gives [0, 1].
pub(crate) fn value_range(values: &[f64], given: Option<(f64, f64)>, what: &str) -> Result<(f64, f64)> {
    if let Some((low, high)) = given {
        if !(low.is_finite() && high.is_finite() && low < high) {
            return Err(Error::InvalidParameter(format!(
                "{what}: value range [{low}, {high}] must be finite with its low end below its high end"
            )));
        }
        return Ok((low, high));
    }
    let finite = values.iter().copied().filter(|v| v.is_finite());
    let (low, high) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if low > high {
        return Ok((0.0, 1.0));
    }
    if high > low {
        return Ok((low, high));
    }
    let pad = if low == 0.0 { 1.0 } else { (low.abs() / 10.0).max(1e-12) };
    Ok((low - pad, high + pad))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bar(marks: &[f64]) -> ColourBar<'_> {
        ColourBar { x: 20, y: 30, width: 22, height: 201, low: 0.0, high: 500.0, label: "lx", marks, font_scale: 2 }
    }

    #[test]
    fn ends_of_the_bar_are_the_ends_of_the_colour_map() {
        let mut image = Image::new(120, 260, WHITE);
        let bar = bar(&[]);
        bar.draw(&mut image);
        for x in 20..42 {
            assert_eq!(image.get(x, 30), Some(colour(1.0)), "top, x = {x}");
            assert_eq!(image.get(x, 230), Some(colour(0.0)), "bottom, x = {x}");
            assert_eq!(image.get(x, 130), Some(colour(0.5)), "middle, x = {x}");
        }
        // Framed in black one pixel outside the gradient.
        assert_eq!(image.get(19, 100), Some(BLACK));
        assert_eq!(image.get(42, 100), Some(BLACK));
        assert_eq!(image.get(30, 29), Some(BLACK));
        assert_eq!(image.get(30, 231), Some(BLACK));
        // Ticks every 200 lx (about one per 60 pixels): the 200 tick is a mark right of row 150.
        assert_eq!(bar.row_of(200.0), 150.5);
        assert_eq!(image.get(43, 150), Some(BLACK));
        assert_eq!(image.get(43, 151), Some(WHITE));
    }

    #[test]
    fn marks_cross_the_bar_at_their_values() {
        let mut image = Image::new(120, 260, WHITE);
        bar(&[100.0, 400.0, 900.0]).draw(&mut image);
        // 100 lies at row 30 + 0.8 × 200 = 190 (dark colours: a white mark), 400 at row 70 (light: black).
        assert_eq!(image.get(30, 190), Some(WHITE));
        assert_eq!(image.get(30, 70), Some(BLACK));
        assert_eq!(image.get(30, 191), Some(colour(1.0 - 161.0 / 200.0)));
    }

    #[test]
    fn value_range_widens_a_constant_field_and_checks_a_given_one() {
        assert_eq!(value_range(&[3.0, f64::NAN, 7.0], None, "t").unwrap(), (3.0, 7.0));
        assert_eq!(value_range(&[200.0, 200.0], None, "t").unwrap(), (180.0, 220.0));
        assert_eq!(value_range(&[0.0], None, "t").unwrap(), (-1.0, 1.0));
        assert_eq!(value_range(&[f64::NAN], None, "t").unwrap(), (0.0, 1.0));
        assert_eq!(value_range(&[], None, "t").unwrap(), (0.0, 1.0));
        assert_eq!(value_range(&[1.0], Some((0.0, 5.0)), "t").unwrap(), (0.0, 5.0));
        for bad in [(1.0, 1.0), (2.0, 1.0), (f64::NAN, 1.0), (0.0, f64::INFINITY)] {
            let error = value_range(&[1.0], Some(bad), "map").unwrap_err();
            assert!(matches!(&error, Error::InvalidParameter(m) if m.starts_with("map: value range")), "{error}");
        }
    }
}
