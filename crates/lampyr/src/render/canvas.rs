//! What a plot draws on: the drawing operations of a picture, made once by each plot and carried
//! out either on a raster ([`Image`], for PNG) or as vector elements ([`Svg`](super::svg::Svg)),
//! so that the PNG and the SVG of a plot are the same drawing.
//!
//! Coordinates are the raster's: pixels from the top-left corner, y down. A value field (the
//! colours of a map, a colour bar's gradient) is a raster in both: drawn pixel for pixel into an
//! [`Image`], embedded as a PNG in an SVG.

use super::image::{HAlign, Image, LineStyle, Point, Rgb, VAlign};

/// The drawing operations of the plots.
pub trait Canvas {
    /// Fills the rectangle x in [x, x + w), y in [y, y + h).
    fn fill_rect(&mut self, x: i64, y: i64, w: i64, h: i64, colour: Rgb);
    /// Draws the one-pixel outline of the rectangle x in [x, x + w), y in [y, y + h).
    fn stroke_rect(&mut self, x: i64, y: i64, w: i64, h: i64, colour: Rgb);
    /// Draws a polyline through `points`; a dash pattern runs on across its joints.
    fn draw_polyline(&mut self, points: &[Point], style: &LineStyle);
    /// Draws independent segments as one stroke.
    fn draw_segments(&mut self, segments: &[[Point; 2]], style: &LineStyle);
    /// Draws the circle of `radius` pixels about `centre`.
    fn draw_circle(&mut self, centre: Point, radius: f64, style: &LineStyle);
    /// Draws `text` with the point of its cap box given by the alignments at (x, y), capitals
    /// [`CAP_HEIGHT`](super::font::CAP_HEIGHT) × `scale` pixels high; returns the box it took
    /// (x, y, w, h), descenders excluded.
    fn draw_text_aligned(
        &mut self,
        x: i64,
        y: i64,
        text: &str,
        colour: Rgb,
        scale: usize,
        align: (HAlign, VAlign),
    ) -> (i64, i64, i64, i64);
    /// Draws `image` pixel for pixel with its top-left corner at (x, y).
    fn draw_image(&mut self, x: i64, y: i64, image: &Image);

    /// Draws the segment from `a` to `b`.
    fn draw_line(&mut self, a: Point, b: Point, style: &LineStyle) {
        self.draw_polyline(&[a, b], style);
    }
}

impl Canvas for Image {
    fn fill_rect(&mut self, x: i64, y: i64, w: i64, h: i64, colour: Rgb) {
        Image::fill_rect(self, x, y, w, h, colour)
    }
    fn stroke_rect(&mut self, x: i64, y: i64, w: i64, h: i64, colour: Rgb) {
        Image::stroke_rect(self, x, y, w, h, colour)
    }
    fn draw_polyline(&mut self, points: &[Point], style: &LineStyle) {
        Image::draw_polyline(self, points, style)
    }
    fn draw_segments(&mut self, segments: &[[Point; 2]], style: &LineStyle) {
        Image::draw_segments(self, segments, style)
    }
    fn draw_circle(&mut self, centre: Point, radius: f64, style: &LineStyle) {
        Image::draw_circle(self, centre, radius, style)
    }
    fn draw_text_aligned(
        &mut self,
        x: i64,
        y: i64,
        text: &str,
        colour: Rgb,
        scale: usize,
        align: (HAlign, VAlign),
    ) -> (i64, i64, i64, i64) {
        Image::draw_text_aligned(self, x, y, text, colour, scale, align)
    }
    fn draw_image(&mut self, x: i64, y: i64, image: &Image) {
        for py in 0..image.height {
            for px in 0..image.width {
                self.set(x + px as i64, y + py as i64, image.pixels[px + image.width * py]);
            }
        }
    }
}
