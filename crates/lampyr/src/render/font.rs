//! Text in pictures: DejaVu Sans, embedded in the library (its licence, the Bitstream Vera licence,
//! allows that: `assets/fonts/LICENSE-DejaVu.txt`), laid out with its advances and kerning and
//! rasterised with anti-aliasing by `ab_glyph`. Nothing is read from the system or downloaded.
//!
//! Text sizes are given as a whole `scale`: the cap height (the height of "H") is
//! [`CAP_HEIGHT`] × `scale` pixels, 7 pixels at scale 1, so the em square is about 9.6 pixels. The
//! font covers Latin, Greek and the symbols of light and its units (− U+2212, – U+2013, °, ², ³, γ,
//! µ, ×, ·, Ω); a character it lacks is drawn as its empty box.

use std::sync::OnceLock;

use ab_glyph::{point, Font, FontRef, GlyphId, PxScale, ScaleFont};

/// The font's family name, for vector pictures that name it (SVG falls back to any sans-serif).
pub const FAMILY: &str = "DejaVu Sans";
/// The font file, DejaVu Sans 2.37 as released.
pub const TTF: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Height of capitals and digits above the baseline, pixels at scale 1.
pub const CAP_HEIGHT: usize = 7;
/// A character's typical advance, pixels at scale 1 (the advance of "0": digits are all as wide),
/// for layouts that leave room in units of characters.
pub const ADVANCE: usize = 6;
/// Distance between baselines of successive lines, pixels at scale 1.
pub const LINE_HEIGHT: usize = 11;

/// The parsed font and the unscaled cap height, parsed once.
struct Face {
    font: FontRef<'static>,
    /// Height of "H" in font units.
    cap_units: f32,
}

fn face() -> &'static Face {
    static FACE: OnceLock<Face> = OnceLock::new();
    FACE.get_or_init(|| {
        // The embedded file is checked by the tests below; it cannot fail to parse at run time.
        let font = FontRef::try_from_slice(TTF).expect("the embedded DejaVu Sans parses");
        let cap_units = font.outline(font.glyph_id('H')).map_or(1493.0, |o| (o.bounds.max.y - o.bounds.min.y).abs());
        Face { font, cap_units }
    })
}

/// The font size (the em square) at which capitals are `cap_px` pixels high, pixels.
pub fn em_px(cap_px: f64) -> f64 {
    let f = face();
    cap_px * f.font.units_per_em().unwrap_or(2048.0) as f64 / f.cap_units as f64
}

/// The `ab_glyph` scale at which capitals are `cap_px` pixels high.
fn px_scale(cap_px: f64) -> PxScale {
    let f = face();
    PxScale::from((cap_px * f.font.height_unscaled() as f64 / f.cap_units as f64) as f32)
}

/// Each character's glyph and the x of its origin on the baseline, from 0, pixels; and the advance
/// of the whole text.
fn layout(text: &str, cap_px: f64) -> (Vec<(GlyphId, f32)>, f32) {
    let f = face();
    let scaled = f.font.as_scaled(px_scale(cap_px));
    let mut x = 0.0f32;
    let mut previous: Option<GlyphId> = None;
    let mut glyphs = Vec::with_capacity(text.len());
    for c in text.chars() {
        let id = f.font.glyph_id(c);
        if let Some(p) = previous {
            x += scaled.kern(p, id);
        }
        glyphs.push((id, x));
        x += scaled.h_advance(id);
        previous = Some(id);
    }
    (glyphs, x)
}

/// Width of `text` on one line, pixels, for capitals `cap_px` high: the sum of advances and kerning.
pub fn text_width_px(text: &str, cap_px: f64) -> f64 {
    layout(text, cap_px).1 as f64
}

/// Width of `text` on one line at `scale`, whole pixels (rounded up; 0 for the empty string).
pub fn text_width(text: &str, scale: usize) -> usize {
    text_width_px(text, (CAP_HEIGHT * scale.max(1)) as f64).ceil() as usize
}

/// Whether the font has a glyph of its own for `c`.
pub fn has_glyph(c: char) -> bool {
    face().font.glyph_id(c).0 != 0
}

/// Rasterises `text` with the left end of its baseline at (`x`, `baseline`) in pixel coordinates
/// (y down), capitals `cap_px` high; calls `plot(px, py, coverage)` for every pixel a glyph covers,
/// coverage in (0, 1].
pub fn rasterise(text: &str, x: f64, baseline: f64, cap_px: f64, mut plot: impl FnMut(i64, i64, f32)) {
    let f = face();
    let scale = px_scale(cap_px);
    let (glyphs, _) = layout(text, cap_px);
    for (id, gx) in glyphs {
        let glyph = id.with_scale_and_position(scale, point(x as f32 + gx, baseline as f32));
        if let Some(outlined) = f.font.outline_glyph(glyph) {
            let bounds = outlined.px_bounds();
            outlined.draw(|px, py, coverage| {
                if coverage > 0.0 {
                    plot(bounds.min.x as i64 + px as i64, bounds.min.y as i64 + py as i64, coverage.min(1.0));
                }
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_embedded_font_parses_and_has_the_symbols_of_light() {
        assert!(FontRef::try_from_slice(TTF).is_ok());
        for c in (32u8..=126).map(char::from) {
            assert!(has_glyph(c), "{c:?}");
        }
        for c in "−–°²³γµ×·ΩΦ".chars() {
            assert!(has_glyph(c), "{c:?}");
        }
        assert!(!has_glyph('\u{E000}'));
    }

    #[test]
    fn capitals_are_as_high_as_asked() {
        // The ink of "H" spans CAP_HEIGHT × scale rows (to a pixel of anti-aliasing).
        for scale in [1usize, 2, 3] {
            let cap = (CAP_HEIGHT * scale) as f64;
            let (mut top, mut bottom) = (i64::MAX, i64::MIN);
            rasterise("H", 0.0, 100.0, cap, |_, y, c| {
                if c > 0.5 {
                    top = top.min(y);
                    bottom = bottom.max(y);
                }
            });
            let rows = (bottom - top + 1) as f64;
            assert!((rows - cap).abs() <= 1.0, "scale {scale}: {rows} rows for {cap}");
            assert!((98..=100).contains(&bottom), "ink ends at the baseline: {bottom}");
        }
    }

    #[test]
    fn widths_grow_with_text_and_scale_and_count_characters_not_bytes() {
        assert_eq!(text_width("", 3), 0);
        let one = text_width_px("0", 7.0);
        assert!((one - ADVANCE as f64).abs() < 0.6, "the advance of a digit: {one}");
        assert!((text_width_px("00", 14.0) - 4.0 * one).abs() < 1e-3);
        // "−5°" is three characters of seven bytes.
        assert!(text_width("−5°", 1) < text_width("00000", 1));
        assert!(text_width("WWW", 1) > text_width("iii", 1));
    }

    #[test]
    fn text_is_anti_aliased() {
        let mut levels = std::collections::BTreeSet::new();
        rasterise("C0 – C180 γ", 0.0, 20.0, 14.0, |_, _, c| {
            levels.insert((c * 255.0).round() as u8);
        });
        assert!(levels.len() > 20, "{} coverage levels", levels.len());
    }
}
