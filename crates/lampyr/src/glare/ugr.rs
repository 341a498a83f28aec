//! The unified glare rating of CIE 117:1995 (eq. 4.1):
//! UGR = 8 log₁₀[(0.25 / L_b) Σ L² ω / p²],
//! L_b the background luminance (cd/m²), and for each luminaire L its luminance towards the eye
//! (cd/m²), ω the solid angle of its luminous area at the eye (sr) and p its Guth position index.
//!
//! For a luminaire given by its photometry (a point source with a luminous area), L = I / A_p and
//! ω = A_p / r², so that L² ω = I² / (A_p r²), with I its intensity towards the eye and A_p the
//! area it shows that way.

use crate::geometry::{DMat3, DVec3};
use crate::photometry::IntensityDistribution;

use super::luminous::LuminousShape;
use super::position::ViewFrame;

/// One luminaire's part of the sum.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GlareTerm {
    /// Luminance towards the eye, cd/m².
    pub luminance: f64,
    /// Solid angle of the luminous area at the eye, sr.
    pub solid_angle: f64,
    /// Guth position index.
    pub position_index: f64,
}

impl GlareTerm {
    /// L² ω / p², cd²/m⁴·sr.
    pub fn weight(&self) -> f64 {
        self.luminance * self.luminance * self.solid_angle / (self.position_index * self.position_index)
    }
}

/// UGR from the background luminance `background` (cd/m²) and the luminaires' terms; `None` when
/// no luminaire is seen (the sum is 0: no glare to rate) or the background is not above 0.
pub fn unified_glare_rating(background: f64, terms: impl IntoIterator<Item = GlareTerm>) -> Option<f64> {
    let sum: f64 = terms.into_iter().map(|t| t.weight()).sum();
    (background > 0.0 && sum > 0.0 && sum.is_finite()).then(|| 8.0 * (0.25 / background * sum).log10())
}

/// A luminaire as a glare source: its place, its photometry and its luminous area.
#[derive(Clone, Copy, Debug)]
pub struct GlareLuminaire<'a> {
    /// Photometric centre, m.
    pub position: DVec3,
    /// Intensity, cd, in the photometric frame.
    pub distribution: &'a IntensityDistribution,
    /// Rotation from the photometric frame to the world (`None`: they coincide).
    pub orientation: Option<DMat3>,
    /// Luminous area.
    pub shape: LuminousShape,
}

impl GlareLuminaire<'_> {
    /// Its term for an eye at `eye` looking along `view`, or `None` where it does not count: outside
    /// the field of the position index, at the eye, or showing no lit area towards it.
    pub fn term(&self, eye: DVec3, view: &ViewFrame) -> Option<GlareTerm> {
        let to_luminaire = self.position - eye;
        let r2 = to_luminaire.length_squared();
        if !(r2 > 0.0 && r2.is_finite()) {
            return None;
        }
        let position_index = view.position_index(to_luminaire)?;
        let towards_eye = -to_luminaire / r2.sqrt();
        let local = match self.orientation {
            Some(m) => m.transpose() * towards_eye,
            None => towards_eye,
        };
        let area = self.shape.projected_area(local);
        let intensity = self.distribution.intensity(local);
        (area > 0.0 && intensity > 0.0).then(|| GlareTerm {
            luminance: intensity / area,
            solid_angle: area / r2,
            position_index,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rating_follows_the_formula_and_grows_with_glare() {
        let t = GlareTerm { luminance: 10_000.0, solid_angle: 0.001, position_index: 2.0 };
        // (0.25 / 20) × 1e8 × 1e-3 / 4 = 312.5.
        let ugr = unified_glare_rating(20.0, [t]).unwrap();
        assert!((ugr - 8.0 * 312.5f64.log10()).abs() < 1e-12, "{ugr}");
        // Twice the luminance: + 8 log₁₀ 4; twice the luminaires: + 8 log₁₀ 2; twice the
        // background: − 8 log₁₀ 2.
        let brighter = GlareTerm { luminance: 20_000.0, ..t };
        assert!((unified_glare_rating(20.0, [brighter]).unwrap() - ugr - 8.0 * 4f64.log10()).abs() < 1e-12);
        assert!((unified_glare_rating(20.0, [t, t]).unwrap() - ugr - 8.0 * 2f64.log10()).abs() < 1e-12);
        assert!((unified_glare_rating(40.0, [t]).unwrap() - ugr + 8.0 * 2f64.log10()).abs() < 1e-12);
        assert_eq!(unified_glare_rating(20.0, []), None);
        assert_eq!(unified_glare_rating(0.0, [t]), None);
    }

    #[test]
    fn a_luminaire_ahead_and_above_gives_its_intensity_over_its_area() {
        let d = IntensityDistribution::uniform(1000.0).unwrap();
        let shape = LuminousShape::Rectangle { length: 0.5, width: 0.5, sides: [0.0; 4] };
        let lum = GlareLuminaire { position: DVec3::new(0.0, 2.0, 2.0), distribution: &d, orientation: None, shape };
        let view = ViewFrame::new(DVec3::Y).unwrap();
        let t = lum.term(DVec3::ZERO, &view).unwrap();
        let cos = 0.5f64.sqrt();
        assert!((t.luminance - 1000.0 / (0.25 * cos)).abs() < 1e-9);
        assert!((t.solid_angle - 0.25 * cos / 8.0).abs() < 1e-15);
        assert_eq!(t.position_index, 7.0);
        // Behind the observer: nothing.
        assert_eq!(lum.term(DVec3::new(0.0, 4.0, 0.0), &view), None);
        // A downlight dark above its horizon is dark seen from above, and turned upside down (an
        // uplight) it is dark towards the eye below.
        let down = IntensityDistribution::from_fn(crate::photometry::Symmetry::Rotational, 0.0, 5.0, |_, g| {
            if g <= 90.0 {
                1000.0
            } else {
                0.0
            }
        })
        .unwrap();
        let lum = GlareLuminaire { distribution: &down, ..lum };
        assert!(lum.term(DVec3::ZERO, &view).is_some());
        assert_eq!(lum.term(DVec3::new(0.0, 0.0, 3.0), &ViewFrame::new(DVec3::new(0.0, 1.0, -0.1)).unwrap()), None);
        let up = GlareLuminaire { orientation: Some(DMat3::from_rotation_x(std::f64::consts::PI)), ..lum };
        assert_eq!(up.term(DVec3::ZERO, &view), None);
    }
}
