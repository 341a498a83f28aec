//! The luminous area of a luminaire and its projection towards an observer: the area a glare
//! source shows, from which its luminance L = I / A_p and solid angle ω = A_p / r² follow
//! (CIE 117:1995, section 3).
//!
//! Shapes are given in the photometric frame (γ = 0 along −z, C = 0 along +x): lengths along
//! C0–C180 (x), widths along C90–C270 (y), heights along z, in metres. An IES file's luminous
//! opening and a EULUMDAT file's luminous area convert to them ([`LuminousShape::from_ies`],
//! [`LuminousShape::from_eulumdat`]).

use std::f64::consts::PI;

use crate::geometry::DVec3;
use crate::photometry::eulumdat::LuminousArea;
use crate::photometry::ies::LuminousOpening;

/// cos 85°: the least share of its area a flat opening shows (see [`LuminousShape::projected_area`]).
pub const EDGE_ON: f64 = 0.087_155_742_747_658_17;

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
    /// A cylinder lying along C0–C180 (`along_c0`) or C90–C270, `length` m long, its (elliptic)
    /// section `breadth` m across horizontally and `height` m vertically, luminous all over.
    HorizontalCylinder { length: f64, breadth: f64, height: f64, along_c0: bool },
    /// A flat vertical ellipse facing C0 and C180 (a circle when `width` = `height`), luminous on
    /// both faces.
    VerticalEllipse { width: f64, height: f64 },
}

impl LuminousShape {
    /// The area the shape shows in the unit direction `towards` (photometric frame, from the
    /// luminaire towards the observer), m².
    ///
    /// A flat shape (an opening with no luminous sides) is taken to show, from either side, at
    /// least what it shows 5° from edge on, A cos 85°: a file that gives intensity at γ = 90° from
    /// a flat opening would otherwise have an infinite luminance there.
    pub fn projected_area(&self, towards: DVec3) -> f64 {
        let d = towards.normalize_or_zero();
        let flat = match *self {
            LuminousShape::Rectangle { sides, .. } => sides.iter().all(|&h| h <= 0.0),
            LuminousShape::Ellipse { height, .. } => height <= 0.0,
            _ => false,
        };
        let down = if flat { d.z.abs().max(EDGE_ON) } else { (-d.z).max(0.0) };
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
            LuminousShape::HorizontalCylinder { length, breadth, height, along_c0 } => {
                let (axial, across) = if along_c0 { (d.x, d.y) } else { (d.y, d.x) };
                // The side shows its length times the section's breadth across the view; the ends
                // their ellipse.
                length * ((breadth * d.z).powi(2) + (height * across).powi(2)).sqrt()
                    + PI / 4.0 * breadth * height * axial.abs()
            }
            LuminousShape::VerticalEllipse { width, height } => PI / 4.0 * width * height * d.x.abs(),
        }
    }

    /// Whether `local` (m, in the photometric frame about the photometric centre) lies inside or
    /// on the shape: the opening at z = 0 with its luminous sides rising above it, or the solid
    /// about the centre; within 1e-9 m.
    pub fn contains(&self, local: DVec3) -> bool {
        let e = 1e-9;
        let within = |v: f64, half: f64| v.abs() <= 0.5 * half + e;
        let inside_ellipse = |u: f64, a: f64, v: f64, b: f64| {
            let (a, b) = (0.5 * a + e, 0.5 * b + e);
            (u / a).powi(2) + (v / b).powi(2) <= 1.0
        };
        match *self {
            LuminousShape::Rectangle { length, width, sides } => {
                let h = sides.iter().copied().fold(0.0, f64::max);
                within(local.x, length) && within(local.y, width) && local.z >= -e && local.z <= h + e
            }
            LuminousShape::Ellipse { length, width, height } => {
                inside_ellipse(local.x, length, local.y, width) && local.z >= -e && local.z <= height + e
            }
            LuminousShape::Ellipsoid { length, width, height } => {
                let (a, b, c) = (0.5 * length + e, 0.5 * width + e, 0.5 * height + e);
                (local.x / a).powi(2) + (local.y / b).powi(2) + (local.z / c).powi(2) <= 1.0
            }
            LuminousShape::HorizontalCylinder { length, breadth, height, along_c0 } => {
                let (axial, across) = if along_c0 { (local.x, local.y) } else { (local.y, local.x) };
                within(axial, length) && inside_ellipse(across, breadth, local.z, height)
            }
            LuminousShape::VerticalEllipse { width, height } => {
                local.x.abs() <= e && inside_ellipse(local.y, width, local.z, height)
            }
        }
    }

    /// The shape of an IES file's luminous opening (LM-63-2019, Table 1, with rectangles of one
    /// side 0 taken as vertical rectangles), or why there is none: a point (all zero), or signs the
    /// table does not give a shape for. Only a glare computation needs a shape; the reason is for
    /// its message.
    pub fn from_ies(opening: &LuminousOpening) -> std::result::Result<Self, String> {
        let LuminousOpening { width: w, length: l, height: h } = *opening;
        if !(w.is_finite() && l.is_finite() && h.is_finite()) {
            return Err(format!("its luminous opening {w} × {l} × {h} m is not a size"));
        }
        let shape = if w == 0.0 && l == 0.0 && h == 0.0 {
            return Err("its luminous opening is 0 × 0 × 0 m, a point".to_string());
        } else if w >= 0.0 && l >= 0.0 && h >= 0.0 {
            LuminousShape::Rectangle { length: l, width: w, sides: [h; 4] }
        } else if w < 0.0 && l < 0.0 && h >= 0.0 {
            LuminousShape::Ellipse { length: -l, width: -w, height: h }
        } else if w < 0.0 && l < 0.0 && h < 0.0 {
            LuminousShape::Ellipsoid { length: -l, width: -w, height: -h }
        } else if w < 0.0 && l > 0.0 && h < 0.0 {
            LuminousShape::HorizontalCylinder { length: l, breadth: -w, height: -h, along_c0: true }
        } else if w > 0.0 && l < 0.0 && h < 0.0 {
            LuminousShape::HorizontalCylinder { length: w, breadth: -l, height: -h, along_c0: false }
        } else if w < 0.0 && l == 0.0 && h < 0.0 {
            LuminousShape::VerticalEllipse { width: -w, height: -h }
        } else {
            return Err(format!(
                "its luminous opening (width {w} m, length {l} m, height {h} m) is none of the shapes of \
                 LM-63-2019 Table 1"
            ));
        };
        Ok(shape)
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
        // Edge on, what it shows 5° from edge on; from above (where a file sends light up through
        // it), the same as from below.
        assert!(close(r.projected_area(DVec3::X), 0.316 * EDGE_ON));
        assert!(close(r.projected_area(DVec3::new(0.0, 1.0, -0.01)), 0.316 * EDGE_ON));
        assert!(close(r.projected_area(DVec3::Z), 0.316));
        assert!((EDGE_ON - 85f64.to_radians().cos()).abs() < 1e-16);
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
        let h = LuminousShape::HorizontalCylinder { length: 1.2, breadth: 0.1, height: 0.1, along_c0: true };
        assert!(close(h.projected_area(direction(0.0, 90.0)), PI * 0.0025));
        assert!(close(h.projected_area(direction(90.0, 90.0)), 0.12));
        assert!(close(h.projected_area(DVec3::NEG_Z), 0.12));
        for (c, g) in [(90.0, 30.0), (270.0, 120.0), (45.0, 60.0)] {
            // From any side of its axis the same band: length × diameter, plus its ends' share.
            let d = direction(c, g);
            let expected = 0.12 * (1.0 - d.x * d.x).sqrt() + PI * 0.0025 * d.x.abs();
            assert!(close(h.projected_area(d), expected), "{c} {g}");
        }
        // A vertical disc facing C0 shows nothing edge on.
        let v = LuminousShape::VerticalEllipse { width: 0.2, height: 0.2 };
        assert!(close(v.projected_area(direction(0.0, 90.0)), PI * 0.01));
        assert!(close(v.projected_area(direction(180.0, 90.0)), PI * 0.01));
        assert!(v.projected_area(direction(90.0, 90.0)).abs() < 1e-15);
        // Inside: the box over the opening, the solids about the centre.
        assert!(b.contains(DVec3::new(0.49, -0.2, 0.05)) && !b.contains(DVec3::new(0.49, -0.2, -0.05)));
        assert!(!b.contains(DVec3::new(0.6, 0.0, 0.05)));
        assert!(sphere.contains(DVec3::new(0.0, 0.07, -0.07)) && !sphere.contains(DVec3::new(0.08, 0.07, 0.0)));
        assert!(h.contains(DVec3::new(0.59, 0.0, 0.04)) && !h.contains(DVec3::new(0.0, 0.04, 0.04)));
    }

    #[test]
    fn files_give_their_shapes_and_odd_openings_are_refused() {
        assert!(LuminousShape::from_ies(&LuminousOpening::POINT).unwrap_err().contains("a point"));
        assert_eq!(
            LuminousShape::from_ies(&LuminousOpening::rectangle(0.3, 1.2)),
            Ok(LuminousShape::Rectangle { length: 1.2, width: 0.3, sides: [0.0; 4] })
        );
        assert_eq!(
            LuminousShape::from_ies(&LuminousOpening::vertical_cylinder(0.1, 0.2)),
            Ok(LuminousShape::Ellipse { length: 0.1, width: 0.1, height: 0.2 })
        );
        assert_eq!(
            LuminousShape::from_ies(&LuminousOpening::sphere(0.1)),
            Ok(LuminousShape::Ellipsoid { length: 0.1, width: 0.1, height: 0.1 })
        );
        // A flat emitter standing up (as lampyr writes one: no width) is a vertical rectangle.
        let upright = LuminousOpening { width: 0.0, length: 0.6, height: 0.4 };
        assert_eq!(
            LuminousShape::from_ies(&upright),
            Ok(LuminousShape::Rectangle { length: 0.6, width: 0.0, sides: [0.4; 4] })
        );
        let disc = LuminousOpening { width: -0.2, length: 0.0, height: -0.2 };
        assert_eq!(LuminousShape::from_ies(&disc), Ok(LuminousShape::VerticalEllipse { width: 0.2, height: 0.2 }));
        let odd = LuminousOpening { width: 0.3, length: -0.2, height: 0.0 };
        let e = LuminousShape::from_ies(&odd).unwrap_err();
        assert!(e.contains("luminous opening") && e.contains("LM-63-2019 Table 1"), "{e}");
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
