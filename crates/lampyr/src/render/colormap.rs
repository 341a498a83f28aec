//! The false-colour map: dark violet through blue, teal and green to yellow, with lightness rising
//! linearly, so that a brighter colour always means a larger value and the map reads in grey too.
//!
//! The map follows the shape of matplotlib's viridis (Smith & van der Walt 2015, "A better default
//! colormap for matplotlib", SciPy 2015), but is defined here on its own, as a path in the OKLCh form
//! of the OKLab space (B. Ottosson 2020, "A perceptual color space for image processing"):
//!
//! - lightness L(t) = 0.28 + 0.64 t (OKLab L, dimensionless, 0 black to 1 white),
//! - hue h(t) = 318° − 280° t + 64° t² (violet at 0, 194° teal at ½, 102° yellow at 1),
//! - chroma C(t) = min(0.14 − 0.2 t + 0.25 t², 0.9 C_max(L, h)), where C_max is the largest chroma
//!   at that lightness and hue inside the sRGB gamut (found by bisection), so no channel is clipped,
//!
//! then a = C cos h, b = C sin h, OKLab → linear sRGB by Ottosson's matrices, and the sRGB transfer
//! function (IEC 61966-2-1). The map is tabulated at 256 evenly spaced t once, then looked up.

use std::sync::OnceLock;

use super::image::{Rgb, NAN_GREY};

/// Number of entries of the colour table.
pub const TABLE_SIZE: usize = 256;

/// The map's colour at `t` in [0, 1] (clamped), the nearest of 256 entries; NaN gives [`NAN_GREY`].
pub fn colour(t: f64) -> Rgb {
    if t.is_nan() {
        return NAN_GREY;
    }
    table()[(t.clamp(0.0, 1.0) * (TABLE_SIZE - 1) as f64).round() as usize]
}

/// The 256 colours of the map, t = k / 255.
pub fn table() -> &'static [Rgb; TABLE_SIZE] {
    static TABLE: OnceLock<[Rgb; TABLE_SIZE]> = OnceLock::new();
    TABLE.get_or_init(|| std::array::from_fn(|k| encode_srgb(path_linear_srgb(k as f64 / (TABLE_SIZE - 1) as f64))))
}

/// Maps `value` in [`low`, `high`] to t in [0, 1]: t = (v − low) / (high − low), clamped; ½ where
/// the range is empty (`high` ≤ `low`); NaN for NaN.
pub fn normalise(value: f64, low: f64, high: f64) -> f64 {
    if value.is_nan() {
        f64::NAN
    } else if high > low {
        ((value - low) / (high - low)).clamp(0.0, 1.0)
    } else {
        0.5
    }
}

/// The map's point at t as OKLab (L, a, b), before gamut limiting of the chroma.
fn path_oklch(t: f64) -> (f64, f64, f64) {
    let lightness = 0.28 + 0.64 * t;
    let hue = (318.0 - 280.0 * t + 64.0 * t * t).to_radians();
    let chroma = 0.14 - 0.2 * t + 0.25 * t * t;
    (lightness, chroma, hue)
}

/// The map's colour at t in linear sRGB, each channel in [0, 1].
fn path_linear_srgb(t: f64) -> [f64; 3] {
    let (lightness, chroma, hue) = path_oklch(t);
    let at = |c: f64| oklab_to_linear_srgb([lightness, c * hue.cos(), c * hue.sin()]);
    let inside = |c: f64| at(c).iter().all(|&v| (0.0..=1.0).contains(&v));
    // Largest in-gamut chroma at this lightness and hue, by bisection.
    let (mut inner, mut outer) = (0.0, 0.5);
    for _ in 0..60 {
        let middle = 0.5 * (inner + outer);
        if inside(middle) {
            inner = middle;
        } else {
            outer = middle;
        }
    }
    at(chroma.min(0.9 * inner)).map(|v| v.clamp(0.0, 1.0))
}

/// OKLab (L, a, b) to linear sRGB (Ottosson 2020).
pub(crate) fn oklab_to_linear_srgb([l, a, b]: [f64; 3]) -> [f64; 3] {
    let l_ = l + 0.3963377774 * a + 0.2158037573 * b;
    let m_ = l - 0.1055613458 * a - 0.0638541728 * b;
    let s_ = l - 0.0894841775 * a - 1.2914855480 * b;
    let (l3, m3, s3) = (l_ * l_ * l_, m_ * m_ * m_, s_ * s_ * s_);
    [
        4.0767416621 * l3 - 3.3077115913 * m3 + 0.2309699292 * s3,
        -1.2684380046 * l3 + 2.6097574011 * m3 - 0.3413193965 * s3,
        -0.0041960863 * l3 - 0.7034186147 * m3 + 1.7076147010 * s3,
    ]
}

/// Linear sRGB to OKLab (L, a, b) (Ottosson 2020).
pub(crate) fn linear_srgb_to_oklab([r, g, b]: [f64; 3]) -> [f64; 3] {
    let l = 0.4122214708 * r + 0.5363325363 * g + 0.0514459929 * b;
    let m = 0.2119034982 * r + 0.6806995451 * g + 0.1073969566 * b;
    let s = 0.0883024619 * r + 0.2817188376 * g + 0.6299787005 * b;
    let (l_, m_, s_) = (l.cbrt(), m.cbrt(), s.cbrt());
    [
        0.2104542553 * l_ + 0.7936177850 * m_ - 0.0040720468 * s_,
        1.9779984951 * l_ - 2.4285922050 * m_ + 0.4505937099 * s_,
        0.0259040371 * l_ + 0.7827717662 * m_ - 0.8086757660 * s_,
    ]
}

/// The sRGB transfer function: 12.92 c for c ≤ 0.0031308, else 1.055 c^(1/2.4) − 0.055; scaled to
/// 0–255 and rounded.
pub(crate) fn encode_srgb(linear: [f64; 3]) -> Rgb {
    linear.map(|c| {
        let c = c.clamp(0.0, 1.0);
        let v = if c <= 0.0031308 { 12.92 * c } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 };
        (255.0 * v).round() as u8
    })
}

/// The inverse of [`encode_srgb`] for one 8-bit sRGB colour: linear channels in [0, 1].
pub(crate) fn decode_srgb(colour: Rgb) -> [f64; 3] {
    colour.map(|v| {
        let c = v as f64 / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    })
}

/// OKLab lightness of an 8-bit sRGB colour (0 black, 1 white).
pub(crate) fn lightness(colour: Rgb) -> f64 {
    linear_srgb_to_oklab(decode_srgb(colour))[0]
}

/// The colours of `values` between `low` and `high` on the map of the pictures, in linear RGB (as
/// glTF's `COLOR_0` takes them).
pub fn linear_colours(values: &[f64], low: f64, high: f64) -> Vec<[f32; 3]> {
    values
        .iter()
        .map(|&v| {
            let c = colour(normalise(v, low, high));
            // glTF's COLOR_0 is linear.
            decode_srgb(c).map(|x| x as f32)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_colours_are_the_maps_colours_decoded() {
        let c = linear_colours(&[0.0, 5.0, 10.0, 20.0], 0.0, 10.0);
        assert_eq!(c.len(), 4);
        assert_eq!(c[0], decode_srgb(colour(0.0)).map(|x| x as f32));
        assert_eq!(c[2], decode_srgb(colour(1.0)).map(|x| x as f32));
        assert_eq!(c[3], c[2], "values above the top take its colour");
        assert!(c[1].iter().all(|x| (0.0..=1.0).contains(x)));
    }

    #[test]
    fn oklab_and_linear_srgb_invert_each_other() {
        // The published matrices have 10 decimals: their product is the identity to about 3e-7.
        for rgb in [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [0.2, 0.7, 0.1], [0.9, 0.05, 0.4]] {
            let back = oklab_to_linear_srgb(linear_srgb_to_oklab(rgb));
            for k in 0..3 {
                assert!((back[k] - rgb[k]).abs() < 1e-6, "{rgb:?} → {back:?}");
            }
        }
        // White has L = 1 and no chroma; black L = 0.
        let white = linear_srgb_to_oklab([1.0; 3]);
        assert!((white[0] - 1.0).abs() < 1e-6 && white[1].abs() < 1e-6 && white[2].abs() < 1e-6);
        assert!(linear_srgb_to_oklab([0.0; 3])[0].abs() < 1e-12);
    }

    #[test]
    fn srgb_transfer_round_trips_every_byte() {
        for v in 0..=255u8 {
            assert_eq!(encode_srgb(decode_srgb([v, v, v])), [v, v, v]);
        }
        assert_eq!(encode_srgb([0.5, 0.0, 1.0]), [188, 0, 255]);
    }

    #[test]
    fn lightness_rises_linearly_from_end_to_end() {
        let table = table();
        let lightnesses: Vec<f64> = table.iter().map(|&c| lightness(c)).collect();
        // Never darker than the entry before, and strictly brighter over any 4 steps.
        for k in 1..TABLE_SIZE {
            assert!(lightnesses[k] >= lightnesses[k - 1] - 1e-12, "entry {k}");
        }
        for k in 4..TABLE_SIZE {
            assert!(lightnesses[k] > lightnesses[k - 4], "entries {} to {k}", k - 4);
        }
        // Linear: L(t) = 0.28 + 0.64 t to within the rounding of 8 bits.
        for (k, l) in lightnesses.iter().enumerate() {
            let expected = 0.28 + 0.64 * k as f64 / 255.0;
            assert!((l - expected).abs() < 0.004, "entry {k}: L = {l}, expected {expected}");
        }
    }

    #[test]
    fn ends_are_dark_violet_and_light_yellow() {
        let [r0, g0, b0] = colour(0.0);
        assert!(b0 > g0 && r0 > g0 && r0 < 100, "{:?}", colour(0.0));
        let [r1, g1, b1] = colour(1.0);
        assert!(r1 > 230 && g1 > 210 && b1 < 100, "{:?}", colour(1.0));
        assert_eq!(colour(-3.0), colour(0.0));
        assert_eq!(colour(7.0), colour(1.0));
        assert_eq!(colour(f64::NAN), NAN_GREY);
        // The middle is a teal: more green and blue than red.
        let [r, g, b] = colour(0.5);
        assert!(g > r && b > r, "{:?}", colour(0.5));
    }

    #[test]
    fn no_colour_of_the_map_is_the_grey_of_missing_values() {
        let grey = lightness(NAN_GREY);
        for &c in table().iter() {
            let chroma = {
                let [_, a, b] = linear_srgb_to_oklab(decode_srgb(c));
                a.hypot(b)
            };
            assert!(chroma > 0.03 || (lightness(c) - grey).abs() > 0.1, "{c:?}");
        }
    }

    #[test]
    fn normalise_maps_the_range_and_survives_an_empty_one() {
        assert_eq!(normalise(5.0, 0.0, 10.0), 0.5);
        assert_eq!(normalise(-1.0, 0.0, 10.0), 0.0);
        assert_eq!(normalise(11.0, 0.0, 10.0), 1.0);
        assert_eq!(normalise(3.0, 3.0, 3.0), 0.5);
        assert!(normalise(f64::NAN, 0.0, 1.0).is_nan());
    }
}
