//! An 8-bit sRGB raster with the drawing primitives the plots need, and its PNG writer.
//!
//! Coordinates are in pixels with the origin at the top-left corner and y pointing down: pixel
//! (x, y) covers the square [x, x + 1) × [y, y + 1), so its centre is (x + 0.5, y + 0.5). Lines are
//! anti-aliased by the coverage of a capsule of the line's width around the segment, estimated from
//! the distance d of the pixel centre to the segment: α = clamp(w/2 + 1/2 − d, 0, 1). A stroke takes
//! the largest coverage of its pieces at each pixel, so joints of a polyline are not drawn twice.
//! Text is the embedded TrueType [`font`], anti-aliased.

use std::path::Path;

use super::font;
use crate::{Error, Result};

/// An sRGB colour, 8 bits per channel.
pub type Rgb = [u8; 3];

/// White, the background of every plot.
pub const WHITE: Rgb = [255, 255, 255];
/// Black, for text and frames.
pub const BLACK: Rgb = [0, 0, 0];
/// Grey of missing values (NaN), outside every colour map's range of hues.
pub const NAN_GREY: Rgb = [150, 150, 150];
/// Light grey of grids.
pub const GRID_GREY: Rgb = [200, 200, 200];

/// Largest width or height of an image, pixels.
pub const MAX_SIDE: usize = 16384;

/// How a line is drawn: colour, width in pixels, and an optional dash pattern.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineStyle {
    pub colour: Rgb,
    /// Full width of the line, pixels.
    pub width: f64,
    /// Dash pattern (drawn length, gap), pixels along the line; `None` for a solid line.
    pub dash: Option<(f64, f64)>,
}

impl LineStyle {
    /// A solid line.
    pub fn solid(colour: Rgb, width: f64) -> Self {
        LineStyle { colour, width, dash: None }
    }
    /// A dashed line with dashes of `on` and gaps of `off` pixels.
    pub fn dashed(colour: Rgb, width: f64, on: f64, off: f64) -> Self {
        LineStyle { colour, width, dash: Some((on, off)) }
    }
}

/// Where a text's anchor point lies on its box, horizontally.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HAlign {
    Left,
    Centre,
    Right,
}

/// Where a text's anchor point lies on its box, vertically (the box is the cap height).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VAlign {
    Top,
    Middle,
    Bottom,
}

/// A point in pixel coordinates (x right, y down).
pub type Point = (f64, f64);

/// A raster of `width` × `height` sRGB pixels, row-major from the top-left: `pixels[x + width * y]`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    pub width: usize,
    pub height: usize,
    pub pixels: Vec<Rgb>,
}

impl Image {
    /// An image filled with `background`.
    pub fn new(width: usize, height: usize, background: Rgb) -> Image {
        Image { width, height, pixels: vec![background; width * height] }
    }

    /// The pixel at (x, y), or `None` outside the image.
    pub fn get(&self, x: usize, y: usize) -> Option<Rgb> {
        (x < self.width && y < self.height).then(|| self.pixels[x + self.width * y])
    }

    /// Sets pixel (x, y); outside the image, nothing.
    #[inline]
    pub fn set(&mut self, x: i64, y: i64, colour: Rgb) {
        if x >= 0 && y >= 0 && (x as usize) < self.width && (y as usize) < self.height {
            self.pixels[x as usize + self.width * y as usize] = colour;
        }
    }

    /// Mixes `colour` into pixel (x, y) with opacity `alpha` in [0, 1]: p ← p + α (c − p), per channel
    /// in sRGB values; outside the image, nothing.
    #[inline]
    pub fn blend(&mut self, x: i64, y: i64, colour: Rgb, alpha: f64) {
        if x < 0 || y < 0 || x as usize >= self.width || y as usize >= self.height || alpha.is_nan() || alpha <= 0.0 {
            return;
        }
        let p = &mut self.pixels[x as usize + self.width * y as usize];
        let alpha = alpha.min(1.0);
        for k in 0..3 {
            let (from, to) = (p[k] as f64, colour[k] as f64);
            p[k] = (from + alpha * (to - from)).round() as u8;
        }
    }

    /// Fills the rectangle of pixels x in [x, x + w), y in [y, y + h), clipped to the image.
    pub fn fill_rect(&mut self, x: i64, y: i64, w: i64, h: i64, colour: Rgb) {
        let (x0, y0) = (x.max(0), y.max(0));
        let (x1, y1) = ((x + w).min(self.width as i64), (y + h).min(self.height as i64));
        for yy in y0..y1 {
            let row = self.width * yy as usize;
            self.pixels[row + x0 as usize..row + x1.max(x0) as usize].fill(colour);
        }
    }

    /// Draws the one-pixel outline of the rectangle x in [x, x + w), y in [y, y + h).
    pub fn stroke_rect(&mut self, x: i64, y: i64, w: i64, h: i64, colour: Rgb) {
        self.fill_rect(x, y, w, 1, colour);
        self.fill_rect(x, y + h - 1, w, 1, colour);
        self.fill_rect(x, y, 1, h, colour);
        self.fill_rect(x + w - 1, y, 1, h, colour);
    }

    /// Draws the segment from `a` to `b`.
    pub fn draw_line(&mut self, a: Point, b: Point, style: &LineStyle) {
        self.draw_polyline(&[a, b], style);
    }

    /// Draws a polyline through `points`; a dash pattern runs on across its joints.
    pub fn draw_polyline(&mut self, points: &[Point], style: &LineStyle) {
        let mut pieces = Vec::new();
        let mut phase = 0.0;
        for pair in points.windows(2) {
            phase = dash_pieces(pair[0], pair[1], style.dash, phase, &mut pieces);
        }
        if points.len() == 1 {
            pieces.push((points[0], points[0]));
        }
        self.stroke(&pieces, style);
    }

    /// Draws independent segments as one stroke (dashes restart on each segment).
    pub fn draw_segments(&mut self, segments: &[[Point; 2]], style: &LineStyle) {
        let mut pieces = Vec::new();
        for [a, b] in segments {
            dash_pieces(*a, *b, style.dash, 0.0, &mut pieces);
        }
        self.stroke(&pieces, style);
    }

    /// Draws the circle of `radius` pixels about `centre` as a closed polyline of chords no longer
    /// than 2 pixels.
    pub fn draw_circle(&mut self, centre: Point, radius: f64, style: &LineStyle) {
        let n = ((std::f64::consts::TAU * radius / 2.0).ceil() as usize).clamp(16, 4096);
        let points: Vec<Point> = (0..=n)
            .map(|k| {
                let angle = std::f64::consts::TAU * k as f64 / n as f64;
                (centre.0 + radius * angle.cos(), centre.1 + radius * angle.sin())
            })
            .collect();
        self.draw_polyline(&points, style);
    }

    /// Blends capsules of the style's width around each piece, at each pixel the largest coverage.
    fn stroke(&mut self, pieces: &[(Point, Point)], style: &LineStyle) {
        let finite = |p: &Point| p.0.is_finite() && p.1.is_finite();
        let pieces: Vec<_> = pieces.iter().filter(|(a, b)| finite(a) && finite(b)).copied().collect();
        if pieces.is_empty() || style.width.is_nan() || style.width <= 0.0 {
            return;
        }
        // The stroke's pixel box, clipped to the image.
        let reach = style.width / 2.0 + 1.0;
        let (mut x0, mut y0, mut x1, mut y1) = (f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
        for (a, b) in &pieces {
            x0 = x0.min(a.0.min(b.0));
            y0 = y0.min(a.1.min(b.1));
            x1 = x1.max(a.0.max(b.0));
            y1 = y1.max(a.1.max(b.1));
        }
        let clip = |v: f64, size: usize| (v.floor().max(0.0) as usize).min(size);
        let (bx0, by0) = (clip(x0 - reach, self.width), clip(y0 - reach, self.height));
        let (bx1, by1) = (clip(x1 + reach + 1.0, self.width), clip(y1 + reach + 1.0, self.height));
        if bx0 >= bx1 || by0 >= by1 {
            return;
        }
        let bw = bx1 - bx0;
        let mut coverage = vec![0.0f32; bw * (by1 - by0)];
        // Coverage of each piece over its own box.
        for &(a, b) in &pieces {
            let px0 = clip(a.0.min(b.0) - reach, self.width).max(bx0);
            let py0 = clip(a.1.min(b.1) - reach, self.height).max(by0);
            let px1 = clip(a.0.max(b.0) + reach + 1.0, self.width).min(bx1);
            let py1 = clip(a.1.max(b.1) + reach + 1.0, self.height).min(by1);
            for y in py0..py1 {
                for x in px0..px1 {
                    let d = distance_to_segment((x as f64 + 0.5, y as f64 + 0.5), a, b);
                    let alpha = (style.width / 2.0 + 0.5 - d).clamp(0.0, 1.0) as f32;
                    let c = &mut coverage[(x - bx0) + bw * (y - by0)];
                    *c = c.max(alpha);
                }
            }
        }
        // One blend per pixel.
        for y in by0..by1 {
            for x in bx0..bx1 {
                let alpha = coverage[(x - bx0) + bw * (y - by0)];
                if alpha > 0.0 {
                    self.blend(x as i64, y as i64, style.colour, alpha as f64);
                }
            }
        }
    }

    /// Draws `text` on one line with the top-left of its cap box at (x, y), capitals
    /// [`font::CAP_HEIGHT`] × `scale` pixels high, anti-aliased.
    pub fn draw_text(&mut self, x: i64, y: i64, text: &str, colour: Rgb, scale: usize) {
        let cap = (font::CAP_HEIGHT * scale.max(1)) as f64;
        font::rasterise(text, x as f64, y as f64 + cap, cap, |px, py, coverage| {
            self.blend(px, py, colour, coverage as f64)
        });
    }

    /// Draws `text` with the point of its cap box given by the alignments (horizontal, vertical) at (x, y); returns the
    /// box it took (x, y, w, h), descenders excluded.
    pub fn draw_text_aligned(
        &mut self,
        x: i64,
        y: i64,
        text: &str,
        colour: Rgb,
        scale: usize,
        (h, v): (HAlign, VAlign),
    ) -> (i64, i64, i64, i64) {
        let (left, top, w, height) = text_box(x, y, text, scale, h, v);
        self.draw_text(left, top, text, colour, scale);
        (left, top, w, height)
    }

    /// The image as a PNG file's bytes (8-bit RGB, no interlacing).
    pub fn to_png_bytes(&self) -> Result<Vec<u8>> {
        if self.width == 0 || self.height == 0 || self.width > MAX_SIDE || self.height > MAX_SIDE {
            return Err(Error::InvalidParameter(format!(
                "image of {} × {} pixels: each side must be from 1 to {MAX_SIDE}",
                self.width, self.height
            )));
        }
        if self.pixels.len() != self.width * self.height {
            return Err(Error::InvalidParameter(format!(
                "image of {} × {} pixels holds {} pixels",
                self.width,
                self.height,
                self.pixels.len()
            )));
        }
        let mut bytes = Vec::new();
        let mut encoder = png::Encoder::new(&mut bytes, self.width as u32, self.height as u32);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let png_error = |e: png::EncodingError| Error::InvalidParameter(format!("PNG encoding: {e}"));
        let mut writer = encoder.write_header().map_err(png_error)?;
        writer.write_image_data(self.pixels.as_flattened()).map_err(png_error)?;
        writer.finish().map_err(png_error)?;
        Ok(bytes)
    }

    /// Writes the image as a PNG file at `path`: first to a temporary file in the same folder, then
    /// renamed over `path`, so that an interrupted run never leaves a half-written picture.
    pub fn save_png(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        crate::io::write_atomically(path, &self.to_png_bytes()?)
    }
}

/// The box (x, y, w, h) that `text` takes when its alignment point is at (x, y), descenders excluded.
pub fn text_box(x: i64, y: i64, text: &str, scale: usize, h: HAlign, v: VAlign) -> (i64, i64, i64, i64) {
    let w = font::text_width(text, scale.max(1)) as i64;
    let height = (font::CAP_HEIGHT * scale.max(1)) as i64;
    let left = match h {
        HAlign::Left => x,
        HAlign::Centre => x - w / 2,
        HAlign::Right => x - w,
    };
    let top = match v {
        VAlign::Top => y,
        VAlign::Middle => y - height / 2,
        VAlign::Bottom => y - height,
    };
    (left, top, w, height)
}

/// Appends the drawn pieces of segment a–b under `dash`, starting `phase` pixels into the pattern;
/// returns the phase at b.
fn dash_pieces(a: Point, b: Point, dash: Option<(f64, f64)>, phase: f64, out: &mut Vec<(Point, Point)>) -> f64 {
    let length = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
    let Some((on, off)) = dash.filter(|&(on, off)| on > 0.0 && off > 0.0 && length.is_finite()) else {
        out.push((a, b));
        return phase;
    };
    let period = on + off;
    let at = |s: f64| {
        let t = if length > 0.0 { s / length } else { 0.0 };
        (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
    };
    // Walk the segment from dash boundary to dash boundary.
    let mut s = 0.0;
    let mut p = phase.rem_euclid(period);
    while s < length {
        let (drawn, left_in_part) = if p < on { (true, on - p) } else { (false, period - p) };
        let step = left_in_part.min(length - s);
        if drawn {
            out.push((at(s), at(s + step)));
        }
        s += step;
        p = (p + step) % period;
    }
    p
}

/// Distance from `p` to the segment a–b, pixels.
fn distance_to_segment(p: Point, a: Point, b: Point) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let length2 = dx * dx + dy * dy;
    let t = if length2 > 0.0 { (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / length2).clamp(0.0, 1.0) } else { 0.0 };
    let (cx, cy) = (a.0 + t * dx, a.1 + t * dy);
    ((p.0 - cx).powi(2) + (p.1 - cy).powi(2)).sqrt()
}

/// Reads a PNG file written by [`Image::save_png`] back into an image (8-bit RGB only).
#[cfg(test)]
pub(crate) fn read_png(path: &Path) -> Image {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let mut reader = png::Decoder::new(file).read_info().unwrap();
    let mut buffer = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buffer).unwrap();
    assert_eq!((info.color_type, info.bit_depth), (png::ColorType::Rgb, png::BitDepth::Eight));
    let pixels = buffer[..info.buffer_size()].chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    Image { width: info.width as usize, height: info.height as usize, pixels }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn png_round_trip_keeps_size_and_every_pixel() {
        let mut image = Image::new(7, 5, WHITE);
        image.set(0, 0, [1, 2, 3]);
        image.set(6, 4, [250, 128, 0]);
        image.fill_rect(2, 1, 2, 3, [10, 200, 30]);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("round.png");
        image.save_png(&path).unwrap();
        let back = read_png(&path);
        assert_eq!(back, image);
        assert_eq!(back.get(2, 3), Some([10, 200, 30]));
        assert_eq!(back.get(4, 3), Some(WHITE));
        assert_eq!(back.get(7, 0), None);
    }

    #[test]
    fn save_leaves_no_temporary_file_and_replaces_an_old_picture() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("plot.png");
        Image::new(3, 3, BLACK).save_png(&path).unwrap();
        Image::new(4, 2, WHITE).save_png(&path).unwrap();
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names, vec![std::ffi::OsString::from("plot.png")]);
        let back = read_png(&path);
        assert_eq!((back.width, back.height, back.pixels[0]), (4, 2, WHITE));
    }

    #[test]
    fn unwritable_path_is_an_io_error_naming_the_path() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("no such folder").join("plot.png");
        let error = Image::new(2, 2, WHITE).save_png(&path).unwrap_err();
        assert!(matches!(&error, Error::Io { path: p, .. } if *p == path), "{error:?}");
        assert!(error.to_string().contains("no such folder"), "{error}");
        // A folder in the way of the file: the rename fails and the temporary file is removed.
        let blocked = dir.path().join("blocked.png");
        std::fs::create_dir(&blocked).unwrap();
        std::fs::write(blocked.join("inside"), b"x").unwrap();
        let error = Image::new(2, 2, WHITE).save_png(&blocked).unwrap_err();
        assert!(matches!(&error, Error::Io { path: p, .. } if *p == blocked), "{error:?}");
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names, vec![std::ffi::OsString::from("blocked.png")]);
    }

    #[test]
    fn empty_or_oversized_images_are_refused() {
        for (w, h) in [(0, 5), (5, 0), (MAX_SIDE + 1, 1)] {
            let image = Image { width: w, height: h, pixels: vec![] };
            assert!(matches!(image.to_png_bytes(), Err(Error::InvalidParameter(_))), "{w} × {h}");
        }
        let short = Image { width: 2, height: 2, pixels: vec![WHITE; 3] };
        assert!(matches!(short.to_png_bytes(), Err(Error::InvalidParameter(_))));
    }

    #[test]
    fn fill_rect_clips_to_the_image() {
        let mut image = Image::new(4, 4, WHITE);
        image.fill_rect(-2, 2, 4, 10, BLACK);
        let black: Vec<_> = (0..16).filter(|&k| image.pixels[k] == BLACK).map(|k| (k % 4, k / 4)).collect();
        assert_eq!(black, vec![(0, 2), (1, 2), (0, 3), (1, 3)]);
        image.fill_rect(10, 10, 5, 5, BLACK);
        image.fill_rect(1, 1, -3, 2, BLACK);
        assert_eq!(image.pixels.iter().filter(|&&p| p == BLACK).count(), 4);
    }

    #[test]
    fn horizontal_line_covers_its_width_and_fades_at_the_edges() {
        // A 3-pixel line along y = 10; the profile across it follows α = w/2 + 1/2 − d.
        let mut image = Image::new(40, 20, WHITE);
        image.draw_line((5.0, 10.0), (35.0, 10.0), &LineStyle::solid(BLACK, 3.0));
        let column: Vec<u8> = (0..20).map(|y| image.get(20, y).unwrap()[0]).collect();
        // d for row y is |y + 0.5 − 10|: rows 9 and 10 have d = 0.5 (α = 1.5), rows 8 and 11 have
        // d = 1.5 (α = 0.5), rows 7 and 12 have d = 2.5 (α = 0).
        assert_eq!(&column[7..13], &[255, 128, 0, 0, 128, 255]);
        // Round caps end half a width past the end points.
        assert_eq!(image.get(37, 10), Some(WHITE));
        assert_eq!(image.get(4, 9), Some(BLACK));
    }

    #[test]
    fn dashes_alternate_along_a_polyline_and_run_on_across_joints() {
        let mut image = Image::new(60, 10, WHITE);
        // Two pieces joined at x = 13; dashes of 6 drawn, 4 skipped, 1 pixel wide.
        let style = LineStyle::dashed(BLACK, 1.0, 6.0, 4.0);
        image.draw_polyline(&[(0.0, 5.5), (13.0, 5.5), (60.0, 5.5)], &style);
        let row: Vec<bool> = (0..60).map(|x| image.get(x, 5).unwrap()[0] < 128).collect();
        for (x, &ink) in row.iter().enumerate() {
            // Pixel centre x + 0.5 lies in a dash when (x + 0.5) mod 10 < 6 (with a pixel of fade).
            let phase = (x as f64 + 0.5) % 10.0;
            if (1.0..5.0).contains(&phase) {
                assert!(ink, "x = {x} should be ink");
            } else if (7.0..9.0).contains(&phase) {
                assert!(!ink, "x = {x} should be a gap");
            }
        }
    }

    #[test]
    fn joints_of_a_stroke_are_not_darkened_twice() {
        let mut once = Image::new(30, 30, WHITE);
        let mut split = Image::new(30, 30, WHITE);
        let style = LineStyle::solid([0, 0, 200], 2.0);
        once.draw_line((3.0, 3.3), (27.0, 20.1), &style);
        split.draw_polyline(&[(3.0, 3.3), (15.0, 11.7), (27.0, 20.1)], &style);
        let differ = once.pixels.iter().zip(&split.pixels).filter(|(a, b)| a != b).count();
        assert!(differ <= 2, "{differ} pixels differ");
    }

    #[test]
    fn circle_passes_at_its_radius() {
        let mut image = Image::new(101, 101, WHITE);
        image.draw_circle((50.5, 50.5), 30.0, &LineStyle::solid(BLACK, 2.0));
        for (x, y) in [(80, 50), (20, 50), (50, 80), (50, 20)] {
            assert_eq!(image.get(x, y), Some(BLACK), "({x}, {y})");
        }
        assert_eq!(image.get(50, 50), Some(WHITE));
        assert_eq!(image.get(84, 50), Some(WHITE));
    }

    #[test]
    fn text_is_anti_aliased_inside_its_box() {
        let mut image = Image::new(60, 30, WHITE);
        image.draw_text(2, 3, "L1", BLACK, 2);
        // Ink only within the cap box (14 rows from y = 3) and the text's width, to a pixel.
        let w = font::text_width("L1", 2);
        for (k, p) in image.pixels.iter().enumerate() {
            let (x, y) = (k % 60, k / 60);
            if *p != WHITE {
                assert!((2..=3 + w).contains(&x) && (2..=17).contains(&y), "ink at ({x}, {y})");
            }
        }
        // The stems are solid black; their edges take grey levels between.
        assert!(image.pixels.iter().filter(|&&p| p == BLACK).count() >= 14);
        let greys: std::collections::BTreeSet<u8> =
            image.pixels.iter().map(|p| p[0]).filter(|&v| v > 0 && v < 255).collect();
        assert!(greys.len() > 2, "{greys:?}");
    }

    #[test]
    fn aligned_text_box_puts_the_anchor_where_asked() {
        let w = font::text_width("ab", 1) as i64;
        assert_eq!(text_box(100, 50, "ab", 1, HAlign::Right, VAlign::Bottom), (100 - w, 43, w, 7));
        let w2 = font::text_width("ab", 2) as i64;
        assert_eq!(text_box(100, 50, "ab", 2, HAlign::Centre, VAlign::Middle), (100 - w2 / 2, 43, w2, 14));
        let mut image = Image::new(30, 20, WHITE);
        let (x, y, w, h) = image.draw_text_aligned(15, 10, "I", BLACK, 2, (HAlign::Centre, VAlign::Middle));
        assert_eq!((y, h), (3, 14));
        assert!(x <= 15 && x + w >= 15);
        assert!(image.get(15, 10).is_some_and(|p| p[0] < 128), "the stem of I at the anchor");
    }
}
