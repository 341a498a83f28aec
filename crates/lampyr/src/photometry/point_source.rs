//! Illuminance from a point source with an intensity distribution: the inverse-square and cosine laws,
//! E = I(d̂) cos θ / d² (eq. 1 of the paper behind lampyr, for one source).

use crate::geometry::{DMat3, DVec3};

use super::distribution::IntensityDistribution;

/// Illuminance at `receiver` on a surface of normal `receiver_normal` from a point source at
/// `position` (metres), lx:
///
/// E = I(R⁻¹ d̂) cos θ / d², with d = |receiver − position|, d̂ the unit direction from the source to the
/// receiver, cos θ = −d̂ · n̂ the cosine of incidence on the receiver (n̂ the unit normal, facing the
/// source for light to land), and I in cd from `distribution` in its photometric frame.
///
/// `orientation` R is the rotation taking the distribution's photometric frame (γ = 0 along −z,
/// C = 0° along +x) into the world; `None` means they coincide (a downlight hanging straight down).
/// A receiver facing away from the source (cos θ ≤ 0), a zero normal, or a receiver at the source
/// (d = 0) receives 0 lx.
pub fn illuminance_from_point_source(
    position: DVec3,
    distribution: &IntensityDistribution,
    orientation: Option<DMat3>,
    receiver: DVec3,
    receiver_normal: DVec3,
) -> f64 {
    let normal = receiver_normal.normalize_or_zero();
    match intensity_towards(position, distribution, orientation, receiver) {
        Some((intensity, omega, d2)) if normal != DVec3::ZERO => intensity * omega.dot(normal).max(0.0) / d2,
        _ => 0.0,
    }
}

/// What a point source at `position` sends to `receiver`: the intensity I(R⁻¹ d̂) towards it (cd),
/// the unit direction ω from the receiver to the source and the distance squared d² (m²); `None`
/// at the source itself or at a distance that is not finite.
pub fn intensity_towards(
    position: DVec3,
    distribution: &IntensityDistribution,
    orientation: Option<DMat3>,
    receiver: DVec3,
) -> Option<(f64, DVec3, f64)> {
    let offset = receiver - position;
    let distance_squared = offset.length_squared();
    if distance_squared == 0.0 || !distance_squared.is_finite() {
        return None;
    }
    let towards = offset / distance_squared.sqrt();
    // The emission direction in the photometric frame: R is a rotation, so R⁻¹ = Rᵀ.
    let local = match orientation {
        Some(rotation) => rotation.transpose() * towards,
        None => towards,
    };
    Some((distribution.intensity(local), -towards, distance_squared))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::photometry::distribution::{direction, Symmetry};

    fn downlight() -> IntensityDistribution {
        // I = 1000 cd × (1 + cos γ) below the horizon, with a C dependence to catch rotations.
        IntensityDistribution::from_fn(Symmetry::None, 5.0, 1.0, |c, g| {
            if g <= 90.0 {
                1000.0 * (1.0 + g.to_radians().cos()) * (1.0 + 0.5 * c.to_radians().cos())
            } else {
                0.0
            }
        })
        .unwrap()
    }

    #[test]
    fn follows_the_inverse_square_law_below_the_source() {
        let d = downlight();
        let source = DVec3::new(1.0, 2.0, 3.0);
        for h in [0.5, 1.0, 2.0, 4.0] {
            let floor = source - DVec3::new(0.0, 0.0, h);
            let e = illuminance_from_point_source(source, &d, None, floor, DVec3::Z);
            let i0 = d.intensity_at(0.0, 0.0);
            assert!((i0 - 3000.0).abs() < 1e-9);
            assert!((e - i0 / (h * h)).abs() < 1e-9 * e, "h = {h}: {e}");
        }
    }

    #[test]
    fn follows_the_cosine_law_on_a_tilted_receiver_and_off_axis() {
        let d = downlight();
        let source = DVec3::new(0.0, 0.0, 2.5);
        // A point on the floor 2 m along +y: γ = atan(2 / 2.5), C = 90°.
        let p = DVec3::new(0.0, 2.0, 0.0);
        let dist = (p - source).length();
        let gamma = (2.0f64 / 2.5).atan().to_degrees();
        let i = d.intensity_at(90.0, gamma);
        let cos_floor = 2.5 / dist;
        let e = illuminance_from_point_source(source, &d, None, p, DVec3::Z);
        assert!((e - i * cos_floor / (dist * dist)).abs() < 1e-12 * e);
        // Turn the receiver about the x axis: E goes as the cosine between its normal and the ray.
        let to_source = (source - p) / dist;
        for tilt in [0.0f64, 20.0, 45.0, 80.0] {
            let t = tilt.to_radians();
            let n = DVec3::new(0.0, -t.sin(), t.cos());
            let e = illuminance_from_point_source(source, &d, None, p, n);
            assert!((e - i * to_source.dot(n) / (dist * dist)).abs() < 1e-9 * i, "tilt {tilt}");
        }
        // A receiver facing away, or at the source, gets nothing.
        assert_eq!(illuminance_from_point_source(source, &d, None, p, -DVec3::Z), 0.0);
        assert_eq!(illuminance_from_point_source(source, &d, None, source, DVec3::Z), 0.0);
        // Light from above the horizon of the distribution: none.
        let above = source + DVec3::new(1.0, 0.0, 1.0);
        assert_eq!(illuminance_from_point_source(source, &d, None, above, -DVec3::Z), 0.0);
    }

    #[test]
    fn a_rotated_distribution_sends_its_peak_where_it_is_turned() {
        let d = downlight();
        // Turn the luminaire so that its nadir (−z) points along +x: a rotation of −90° about +y
        // takes −z to +x. Its C = 0° half-plane (+x) goes to +z.
        let rotation = DMat3::from_rotation_y(-std::f64::consts::FRAC_PI_2);
        assert!((rotation * direction(0.0, 0.0) - DVec3::X).length() < 1e-12);
        let source = DVec3::ZERO;
        let wall = DVec3::new(3.0, 0.0, 0.0);
        let e = illuminance_from_point_source(source, &d, Some(rotation), wall, -DVec3::X);
        assert!((e - d.intensity_at(0.0, 0.0) / 9.0).abs() < 1e-9 * e);
        // 45° up the wall lies in the luminaire's C = 0° plane at γ = 45°.
        let up = DVec3::new(3.0, 0.0, 3.0);
        let e_up = illuminance_from_point_source(source, &d, Some(rotation), up, -DVec3::X);
        let expected = d.intensity_at(0.0, 45.0) * (0.5f64).sqrt() / 18.0;
        assert!((e_up - expected).abs() < 1e-9 * expected, "{e_up} vs {expected}");
        // Without the rotation the wall is at the horizon of the downlight, where I(C 0°, γ 90°) = 1500 cd.
        let e_flat = illuminance_from_point_source(source, &d, None, wall, -DVec3::X);
        assert!((e_flat - 1500.0 / 9.0).abs() < 1e-9);
    }
}
