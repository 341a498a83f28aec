//! Vector pictures: the [`Canvas`] operations as SVG 1.1 elements, text as `<text>` in
//! [`font::FAMILY`] (any sans-serif where a viewer lacks it) so that labels
//! stay searchable and sharp, value fields as embedded PNG images. The picture is one
//! self-contained file: nothing is linked.

use std::fmt::Write as _;
use std::path::Path;

use base64::Engine as _;

use super::canvas::Canvas;
use super::font;
use super::image::{text_box, HAlign, Image, LineStyle, Point, Rgb, VAlign, WHITE};
use crate::Result;

/// An SVG picture being drawn, `width` × `height` user units (one unit a raster pixel).
#[derive(Clone, Debug, PartialEq)]
pub struct Svg {
    pub width: usize,
    pub height: usize,
    body: String,
}

/// `#rrggbb`.
fn hex(c: Rgb) -> String {
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

/// A coordinate with at most two decimals and no trailing zeros.
fn n(v: f64) -> String {
    let text = format!("{:.2}", v + 0.0);
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" {
        "0".into()
    } else {
        text.into()
    }
}

/// `text` with XML's special characters escaped.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            // XML 1.0 allows no other control characters.
            c if (c as u32) < 0x20 && !matches!(c, '\t' | '\n' | '\r') => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

impl Svg {
    /// A picture of `width` × `height` on a white background.
    pub fn new(width: usize, height: usize) -> Svg {
        let mut svg = Svg { width, height, body: String::new() };
        Canvas::fill_rect(&mut svg, 0, 0, width as i64, height as i64, WHITE);
        svg
    }

    /// The whole document.
    pub fn to_text(&self) -> String {
        format!(
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" \
             xmlns:xlink=\"http://www.w3.org/1999/xlink\" version=\"1.1\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" \
             font-family=\"{family}, sans-serif\">\n{body}</svg>\n",
            w = self.width,
            h = self.height,
            family = font::FAMILY,
            body = self.body
        )
    }

    /// Writes the picture at `path`, atomically ([`crate::io::write_atomically`]).
    pub fn save(&self, path: impl AsRef<Path>) -> Result<()> {
        crate::io::write_atomically(path.as_ref(), self.to_text().as_bytes())
    }

    fn stroke_attributes(style: &LineStyle) -> String {
        let mut a = format!(
            "fill=\"none\" stroke=\"{}\" stroke-width=\"{}\" stroke-linecap=\"round\" stroke-linejoin=\"round\"",
            hex(style.colour),
            n(style.width)
        );
        if let Some((on, off)) = style.dash {
            let _ = write!(a, " stroke-dasharray=\"{} {}\"", n(on), n(off));
        }
        a
    }
}

fn finite(p: &Point) -> bool {
    p.0.is_finite() && p.1.is_finite()
}

impl Canvas for Svg {
    fn fill_rect(&mut self, x: i64, y: i64, w: i64, h: i64, colour: Rgb) {
        if w > 0 && h > 0 {
            let _ = writeln!(
                self.body,
                "<rect x=\"{x}\" y=\"{y}\" width=\"{w}\" height=\"{h}\" fill=\"{}\"/>",
                hex(colour)
            );
        }
    }
    fn stroke_rect(&mut self, x: i64, y: i64, w: i64, h: i64, colour: Rgb) {
        // The raster's one-pixel outline runs along the rectangle's outer pixels: its centre line
        // is half a pixel inside.
        if w > 0 && h > 0 {
            let _ = writeln!(
                self.body,
                "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1\"/>",
                n(x as f64 + 0.5),
                n(y as f64 + 0.5),
                (w - 1).max(0),
                (h - 1).max(0),
                hex(colour)
            );
        }
    }
    fn draw_polyline(&mut self, points: &[Point], style: &LineStyle) {
        let points: Vec<String> =
            points.iter().filter(|p| finite(p)).map(|p| format!("{},{}", n(p.0), n(p.1))).collect();
        if points.len() >= 2 && style.width > 0.0 {
            let _ =
                writeln!(self.body, "<polyline points=\"{}\" {}/>", points.join(" "), Svg::stroke_attributes(style));
        }
    }
    fn draw_segments(&mut self, segments: &[[Point; 2]], style: &LineStyle) {
        let mut d = String::new();
        for [a, b] in segments.iter().filter(|[a, b]| finite(a) && finite(b)) {
            let _ = write!(d, "M{} {}L{} {}", n(a.0), n(a.1), n(b.0), n(b.1));
        }
        if !d.is_empty() && style.width > 0.0 {
            let _ = writeln!(self.body, "<path d=\"{d}\" {}/>", Svg::stroke_attributes(style));
        }
    }
    fn draw_circle(&mut self, centre: Point, radius: f64, style: &LineStyle) {
        if finite(&centre) && radius > 0.0 {
            let _ = writeln!(
                self.body,
                "<circle cx=\"{}\" cy=\"{}\" r=\"{}\" {}/>",
                n(centre.0),
                n(centre.1),
                n(radius),
                Svg::stroke_attributes(style)
            );
        }
    }
    fn draw_text_aligned(
        &mut self,
        x: i64,
        y: i64,
        text: &str,
        colour: Rgb,
        scale: usize,
        (h, v): (HAlign, VAlign),
    ) -> (i64, i64, i64, i64) {
        let (left, top, w, height) = text_box(x, y, text, scale, h, v);
        if !text.is_empty() {
            // The baseline is the cap box's bottom; the anchor is the box's left edge, so the text
            // sits where the raster puts it whatever the viewer's font.
            let em = font::em_px(height as f64);
            let (anchor, ax) = match h {
                HAlign::Left => ("start", left),
                HAlign::Centre => ("middle", left + w / 2),
                HAlign::Right => ("end", left + w),
            };
            let _ = writeln!(
                self.body,
                "<text x=\"{ax}\" y=\"{}\" font-size=\"{}\" fill=\"{}\" text-anchor=\"{anchor}\">{}</text>",
                top + height,
                n(em),
                hex(colour),
                escape(text)
            );
        }
        (left, top, w, height)
    }
    fn draw_image(&mut self, x: i64, y: i64, image: &Image) {
        let Ok(png) = image.to_png_bytes() else { return };
        let data = base64::engine::general_purpose::STANDARD.encode(png);
        let _ = writeln!(
            self.body,
            "<image x=\"{x}\" y=\"{y}\" width=\"{}\" height=\"{}\" preserveAspectRatio=\"none\" \
             style=\"image-rendering:optimizeSpeed;image-rendering:pixelated\" \
             xlink:href=\"data:image/png;base64,{data}\"/>",
            image.width, image.height
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::image::BLACK;

    #[test]
    fn text_is_text_escaped_and_every_element_is_closed() {
        let mut svg = Svg::new(100, 50);
        svg.draw_text_aligned(50, 25, "C0 – C180 <γ> & µ", BLACK, 2, (HAlign::Centre, VAlign::Middle));
        svg.draw_polyline(&[(0.0, 0.0), (10.0, 5.5), (f64::NAN, 1.0)], &LineStyle::dashed(BLACK, 1.5, 4.0, 2.0));
        svg.draw_image(1, 2, &Image::new(2, 2, BLACK));
        let text = svg.to_text();
        assert!(text.contains(">C0 – C180 &lt;γ&gt; &amp; µ</text>"), "{text}");
        assert!(text.contains("points=\"0,0 10,5.5\"") && text.contains("stroke-dasharray=\"4 2\""));
        assert!(text.contains("data:image/png;base64,iVBORw0KGgo"));
        assert_eq!(text.matches('<').count(), text.matches('>').count());
        assert!(text.trim_end().ends_with("</svg>"));
    }

    #[test]
    fn numbers_are_short_and_never_negative_zero() {
        assert_eq!(n(1.0), "1");
        assert_eq!(n(-0.001), "0");
        assert_eq!(n(2.456), "2.46");
        assert_eq!(escape("a\u{1}b"), "a b");
    }
}
