//! Small geometric helpers on `f64` vectors (metres).

pub use glam::{DMat3, DMat4, DVec3};

/// A point or direction in metres.
pub type Vec3 = DVec3;

/// Axis-aligned bounding box, metres.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Aabb {
    pub min: DVec3,
    pub max: DVec3,
}

impl Aabb {
    /// The empty box (min = +inf, max = -inf); growing it by any point gives that point.
    pub const EMPTY: Aabb = Aabb { min: DVec3::splat(f64::INFINITY), max: DVec3::splat(f64::NEG_INFINITY) };

    pub fn from_points(points: impl IntoIterator<Item = DVec3>) -> Aabb {
        points.into_iter().fold(Aabb::EMPTY, |b, p| b.grow(p))
    }
    pub fn grow(self, p: DVec3) -> Aabb {
        Aabb { min: self.min.min(p), max: self.max.max(p) }
    }
    pub fn union(self, o: Aabb) -> Aabb {
        Aabb { min: self.min.min(o.min), max: self.max.max(o.max) }
    }
    pub fn is_empty(&self) -> bool {
        !(self.min.x <= self.max.x && self.min.y <= self.max.y && self.min.z <= self.max.z)
    }
    pub fn extent(&self) -> DVec3 {
        if self.is_empty() {
            DVec3::ZERO
        } else {
            self.max - self.min
        }
    }
    pub fn center(&self) -> DVec3 {
        0.5 * (self.min + self.max)
    }
    /// Half the surface area of the box, m² (the SAH cost measure).
    pub fn half_area(&self) -> f64 {
        let e = self.extent();
        e.x * e.y + e.y * e.z + e.z * e.x
    }
    pub fn overlaps(&self, o: &Aabb) -> bool {
        self.min.cmple(o.max).all() && o.min.cmple(self.max).all()
    }
}

/// A length tolerance for geometry in `bounds`: `relative` times its extent, plus the rounding
/// of its coordinates (64 ulps of the largest), so that it neither grows with the distance from the
/// origin (a georeferenced scene) nor falls below what the coordinates can resolve. m.
pub fn length_tolerance(bounds: &Aabb, relative: f64) -> f64 {
    let extent = bounds.extent().max_element();
    let magnitude = bounds.min.abs().max_element().max(bounds.max.abs().max_element());
    (relative * extent + 64.0 * f64::EPSILON * magnitude).max(f64::MIN_POSITIVE)
}

/// Twice the vector area of triangle (a, b, c): (b − a) × (c − a); its length is 2 × area, m².
#[inline]
pub fn triangle_cross(a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    (b - a).cross(c - a)
}

/// Area of triangle (a, b, c), m².
#[inline]
pub fn triangle_area(a: DVec3, b: DVec3, c: DVec3) -> f64 {
    0.5 * triangle_cross(a, b, c).length()
}

/// Unit normal of triangle (a, b, c) by counter-clockwise winding (the front side), or zero when degenerate.
#[inline]
pub fn triangle_normal(a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    triangle_cross(a, b, c).normalize_or_zero()
}

/// Newell's normal of a polygon: a vector of length 2 × (projected area), pointing to the CCW front side.
/// The corners are taken relative to the first (the sum does not change under a translation), so
/// that a small polygon far from the origin (projected coordinates) keeps its digits: its corners'
/// differences are exact there, where products of the coordinates themselves would cancel.
pub fn newell_normal(points: &[DVec3]) -> DVec3 {
    let Some(&origin) = points.first() else { return DVec3::ZERO };
    let mut n = DVec3::ZERO;
    for (i, &p) in points.iter().enumerate() {
        let q = points[(i + 1) % points.len()];
        n += (p - origin).cross(q - origin);
    }
    n
}

/// An orthonormal basis (t, b) perpendicular to unit `n`, so that (t, b, n) is right-handed
/// (Duff et al. 2017, "Building an orthonormal basis, revisited").
#[inline]
pub fn orthonormal_basis(n: DVec3) -> (DVec3, DVec3) {
    let sign = 1.0f64.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    (DVec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x), DVec3::new(b, sign + n.y * n.y * a, -n.y))
}

/// Rotation R = R_z R_y R_x by the angles (degrees) about x, then y, then z (extrinsic), as scene
/// files, the command line and Python turn things.
pub fn rotation_deg(degrees: [f64; 3]) -> DMat3 {
    let [x, y, z] = degrees.map(f64::to_radians);
    DMat3::from_rotation_z(z) * DMat3::from_rotation_y(y) * DMat3::from_rotation_x(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn basis_is_orthonormal_and_right_handed() {
        for n in [DVec3::Z, -DVec3::Z, DVec3::X, DVec3::new(1.0, -2.0, 0.3).normalize(), DVec3::new(0.0, 0.0, -1.0)] {
            let (t, b) = orthonormal_basis(n);
            assert!((t.length() - 1.0).abs() < 1e-12 && (b.length() - 1.0).abs() < 1e-12);
            assert!(t.dot(b).abs() < 1e-12 && t.dot(n).abs() < 1e-12 && b.dot(n).abs() < 1e-12);
            assert!((t.cross(b) - n).length() < 1e-12);
        }
    }

    #[test]
    fn newell_normal_of_unit_square_is_twice_its_area() {
        let sq = [DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y];
        assert_eq!(newell_normal(&sq), DVec3::new(0.0, 0.0, 2.0));
        // A 16 mm sloped square 5,200 km north (dyadic corners: the far copy is exactly the near
        // one moved): the same normal, where products of the coordinates would cancel to noise.
        let (a, b, c) = (0.015_625, 0.011_718_75, 0.007_812_5);
        let tilted = [DVec3::ZERO, DVec3::new(a, 0.0, 0.0), DVec3::new(a, b, c), DVec3::new(0.0, b, c)];
        let far: Vec<DVec3> = tilted.iter().map(|&p| p + DVec3::new(4.5e5, 5.2e6, 120.0)).collect();
        assert_eq!(newell_normal(&tilted), newell_normal(&far));
        assert_eq!(triangle_area(sq[0], sq[1], sq[2]), 0.5);
    }
}
