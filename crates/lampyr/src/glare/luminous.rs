//! The luminous area of a luminaire and its projection towards an observer: the area a glare
//! source shows, from which its luminance L = I / A_p and solid angle ω = A_p / r² follow
//! (CIE 117:1995, section 3).
//!
//! Shapes are given in the photometric frame (γ = 0 along −z, C = 0 along +x): lengths along
//! C0–C180 (x), widths along C90–C270 (y), heights along z, in metres. An IES file's luminous
//! opening and a EULUMDAT file's luminous area convert to them ([`LuminousShape::from_ies`],
//! [`LuminousShape::from_eulumdat`]).

use std::f64::consts::PI;
use std::path::Path;

use crate::geometry::DVec3;
use crate::photometry::eulumdat::LuminousArea;
use crate::photometry::ies::LuminousOpening;
use crate::{Error, Result};

/// A luminaire's luminous area.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LuminousShape {
    /// A flat rectangle facing down, `length` × `width` m, with luminous sides of the heights
    /// (m) given for the sides facing C0, C90, C180 and C270 (zeros: a flat opening).
    Rectangle { length: f64, width: f64, sides: [f64; 4] },
    /// An ellipse facing down (a disc when `length` = `width`, its diameters), with a luminous
    /// side (a cylinder's wall) `height` m high.
    Ellipse { length: f64, width: f64, height: f64 },
    /// An ellipsoid (a sphere when its three diameters are equal), luminous all over.
    Ellipsoid { length: f64, width: f64, height: f64 },
    /// A cylinder lying along C0–C180 (`along_c0`) or C90–C270, of `diameter` and `length` m,
    /// luminous all over.
    HorizontalCylinder { diameter: f64, length: f64, along_c0: bool },
}

impl LuminousShape {
    /// The area the shape shows in the unit direction `towards` (photometric frame, from the
    /// luminaire towards the observer), m².
    pub fn projected_area(&self, towards: DVec3) -> f64 {
        let d = towards.normalize_or_zero();
        let down = (-d.z).max(0.0);
        match *self {
            LuminousShape::Rectangle { length, width, sides } => {
                length * width * down
                    + width * (sides[0] * d.x.max(0.0) + sides[2] * (-d.x).max(0.0))
                    + length * (sides[1] * d.y.max(0.0) + sides[3] * (-d.y).max(0.0))
            }
            LuminousShape::Ellipse { length, width, height } => {
                // The wall's silhouette is the ellipse's breadth across the horizontal view.
                PI / 4.0 * length * width * down + height * ((length * d.y).powi(2) + (width * d.x).powi(2)).sqrt()
            }
            LuminousShape::Ellipsoid { length, width, height } => {
                PI / 4.0
                    * ((width * height * d.x).powi(2)
                        + (length * height * d.y).powi(2)
                        + (length * width * d.z).powi(2))
                    .sqrt()
            }
            LuminousShape::HorizontalCylinder { diameter, length, along_c0 } => {
                let axial = if along_c0 { d.x } else { d.y }.abs();
                length * diameter * (1.0 - axial * axial).max(0.0).sqrt() + PI / 4.0 * diameter * diameter * axial
            }
        }
    }

    /// The radius of the smallest sphere about the photometric centre that holds the shape, m
    /// (the centre taken at the middle of the shape).
    pub fn radius(&self) -> f64 {
        match *self {
            LuminousShape::Rectangle { length, width, sides } => {
                let h = sides.iter().copied().fold(0.0, f64::max);
                0.5 * (length * length + width * width + h * h).sqrt()
            }
            LuminousShape::Ellipse { length, width, height } => {
                0.5 * (length.max(width).powi(2) + height * height).sqrt()
            }
            LuminousShape::Ellipsoid { length, width, height } => 0.5 * length.max(width).max(height),
            LuminousShape::HorizontalCylinder { diameter, length, .. } => {
                0.5 * (length * length + diameter * diameter).sqrt()
            }
        }
    }

    /// The shape of an IES file's luminous opening (LM-63-2019, Table 1), or `None` for a point
    /// (all zero). Shapes the table does not list are refused, naming `path`.
    pub fn from_ies(opening: &LuminousOpening, path: &Path) -> Result<Option<Self>> {
        let LuminousOpening { width: w, length: l, height: h } = *opening;
        let shape = match (w.partial_cmp(&0.0), l.partial_cmp(&0.0), h.partial_cmp(&0.0)) {
            (Some(std::cmp::Ordering::Equal), Some(std::cmp::Ordering::Equal), Some(std::cmp::Ordering::Equal)) => {
                return Ok(None)
            }
            _ if w > 0.0 && l > 0.0 && h >= 0.0 => LuminousShape::Rectangle { length: l, width: w, sides: [h; 4] },
            _ if w < 0.0 && l < 0.0 && h >= 0.0 => LuminousShape::Ellipse { length: -l, width: -w, height: h },
            _ if w < 0.0 && l < 0.0 && h < 0.0 => LuminousShape::Ellipsoid { length: -l, width: -w, height: -h },
            _ if w < 0.0 && l > 0.0 && h < 0.0 && w == h => {
                LuminousShape::HorizontalCylinder { diameter: -w, length: l, along_c0: true }
            }
            _ if w > 0.0 && l < 0.0 && h < 0.0 && l == h => {
                LuminousShape::HorizontalCylinder { diameter: -l, length: w, along_c0: false }
            }
            _ => {
                return Err(Error::Photometry {
                    path: path.to_path_buf(),
                    location: Some("the luminous opening (width, length, height)".into()),
                    message: format!(
                        "{w} m, {l} m, {h} m is none of the shapes LM-63-2019 Table 1 lists (a rectangle, \
                         a circle or ellipse, a vertical cylinder, a sphere or ellipsoid, a horizontal cylinder)"
                    ),
                })
            }
        };
        Ok(Some(shape))
    }

    /// The shape of a EULUMDAT file's luminous area (mm, converted to m): a rectangle with its
    /// luminous sides, or, with a width of 0, a disc whose side is the mean of the four heights;
    /// `None` where the area is 0 (the file gives none).
    pub fn from_eulumdat(area: &LuminousArea) -> Option<Self> {
        let mm = 1e-3;
        let sides = area.heights.map(|h| h.max(0.0) * mm);
        if area.length.is_nan() || area.length <= 0.0 {
            return None;
        }
        if area.width > 0.0 {
            return Some(LuminousShape::Rectangle { length: area.length * mm, width: area.width * mm, sides });
        }
        let d = area.length * mm;
        Some(LuminousShape::Ellipse { length: d, width: d, height: sides.iter().sum::<f64>() / 4.0 })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::photometry::distribution::direction;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * b.abs().max(1.0)
    }

    #[test]
    fn flat_openings_show_their_area_times_the_cosine() {
        let r = LuminousShape::Rectangle { length: 1.0, width: 0.316, sides: [0.0; 4] };
        // CIE 190's example luminaire seen at γ 57.688°: 0.1689 m².
        let a = r.projected_area(direction(71.565, 57.688));
        assert!((a - 0.1689).abs() < 5e-5, "{a}");
        assert!(close(r.projected_area(DVec3::NEG_Z), 0.316));
        assert_eq!(r.projected_area(DVec3::Z), 0.0);
        let disc = LuminousShape::Ellipse { length: 0.2, width: 0.2, height: 0.0 };
        assert!(close(disc.projected_area(direction(0.0, 60.0)), PI * 0.01 * 0.5));
    }

    #[test]
    fn luminous_sides_and_solids_show_their_silhouettes() {
        // A box 1 × 0.5 with 0.1 m luminous sides, seen from the C0 side at γ 90°: the C0 side
        // only (0.5 × 0.1); from C90: 1 × 0.1; from between C0 and C90, both in proportion.
        let b = LuminousShape::Rectangle { length: 1.0, width: 0.5, sides: [0.1; 4] };
        assert!(close(b.projected_area(direction(0.0, 90.0)), 0.05));
        assert!(close(b.projected_area(direction(90.0, 90.0)), 0.1));
        assert!(close(b.projected_area(direction(180.0, 90.0)), 0.05));
        let s = 0.5f64.sqrt();
        assert!(close(b.projected_area(direction(45.0, 90.0)), (0.05 + 0.1) * s));
        // A vertical cylinder from the side: diameter × height; from below: the disc.
        let c = LuminousShape::Ellipse { length: 0.2, width: 0.2, height: 0.3 };
        assert!(close(c.projected_area(direction(33.0, 90.0)), 0.06));
        assert!(close(c.projected_area(DVec3::NEG_Z), PI * 0.01));
        // A sphere shows its disc every way.
        let sphere = LuminousShape::Ellipsoid { length: 0.2, width: 0.2, height: 0.2 };
        for (c, g) in [(0.0, 0.0), (40.0, 70.0), (200.0, 150.0)] {
            assert!(close(sphere.projected_area(direction(c, g)), PI * 0.01));
        }
        // A cylinder lying along C0: end on, its disc; from across, length × diameter.
        let h = LuminousShape::HorizontalCylinder { diameter: 0.1, length: 1.2, along_c0: true };
        assert!(close(h.projected_area(direction(0.0, 90.0)), PI * 0.0025));
        assert!(close(h.projected_area(direction(90.0, 90.0)), 0.12));
        assert!(close(h.projected_area(DVec3::NEG_Z), 0.12));
        assert!(close(b.radius(), 0.5 * 1.26f64.sqrt()));
        assert!(close(sphere.radius(), 0.1));
    }

    #[test]
    fn files_give_their_shapes_and_odd_openings_are_refused() {
        let p = Path::new("x.ies");
        assert_eq!(LuminousShape::from_ies(&LuminousOpening::POINT, p).unwrap(), None);
        assert_eq!(
            LuminousShape::from_ies(&LuminousOpening::rectangle(0.3, 1.2), p).unwrap(),
            Some(LuminousShape::Rectangle { length: 1.2, width: 0.3, sides: [0.0; 4] })
        );
        assert_eq!(
            LuminousShape::from_ies(&LuminousOpening::vertical_cylinder(0.1, 0.2), p).unwrap(),
            Some(LuminousShape::Ellipse { length: 0.1, width: 0.1, height: 0.2 })
        );
        assert_eq!(
            LuminousShape::from_ies(&LuminousOpening::sphere(0.1), p).unwrap(),
            Some(LuminousShape::Ellipsoid { length: 0.1, width: 0.1, height: 0.1 })
        );
        let odd = LuminousOpening { width: 0.3, length: -0.2, height: 0.0 };
        let e = LuminousShape::from_ies(&odd, p).unwrap_err().to_string();
        assert!(e.contains("x.ies") && e.contains("luminous opening") && e.contains("LM-63-2019 Table 1"), "{e}");
        let ldt = LuminousArea { length: 1000.0, width: 316.0, heights: [0.0; 4] };
        assert_eq!(
            LuminousShape::from_eulumdat(&ldt),
            Some(LuminousShape::Rectangle { length: 1.0, width: 0.316, sides: [0.0; 4] })
        );
        let round = LuminousArea { length: 75.0, width: 0.0, heights: [83.0; 4] };
        assert_eq!(
            LuminousShape::from_eulumdat(&round),
            Some(LuminousShape::Ellipse { length: 0.075, width: 0.075, height: 0.083 })
        );
        assert_eq!(LuminousShape::from_eulumdat(&LuminousArea::default()), None);
    }
}
