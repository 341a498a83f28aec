//! The background luminance of an observer in a box room without a radiosity solve: the walls'
//! indirect luminance by CIE 190's flux transfer (the method of its standard rooms, here in the
//! room as it is), L_b = E_WID / π with
//!
//!   E_WID = (Φ_F T_FW + Φ_W (T_WW − 1) + Φ_C T_CW) / A_W.
//!
//! The floor cavity is the plane of the eye across the room, the ceiling cavity the plane of the
//! luminaires (their mean height), the walls the band between, A_W its area; the reflectances
//! are the room's floor, walls and ceiling. Φ_F is the flux the luminaires send straight onto the
//! plane of the eye inside the room, Φ_W the rest of what they send below their own horizontal
//! plane, Φ_C what they send above it; every flux is integrated from each luminaire's photometry
//! as it is turned in the room.

use super::standard_room::{flux_onto_cell, wall_background_luminance, FirstLanding, Reflectances};
use crate::formfactor::quadrature::gauss_legendre_8;
use crate::geometry::{DMat3, DVec3};
use crate::photometry::IntensityDistribution;
use crate::{Error, Result};

/// A luminaire of the room: its photometric centre, intensity (cd) and rotation into the room.
#[derive(Clone, Copy, Debug)]
pub struct RoomLuminaire<'a> {
    pub position: DVec3,
    pub distribution: &'a IntensityDistribution,
    pub rotation: DMat3,
}

/// ∫ I over the directions below the luminaire's horizontal plane (the room's −z half), lm,
/// by 8-point Gauss–Legendre on 5° bands of the angle from the nadir and 10° sectors about it.
pub fn flux_below(l: &RoomLuminaire<'_>) -> f64 {
    let to_photometric = l.rotation.transpose();
    let mut total = 0.0;
    for band in 0..18 {
        let (t0, t1) = ((band as f64 * 5.0).to_radians(), ((band + 1) as f64 * 5.0).to_radians());
        total += gauss_legendre_8(t0, t1, |t| {
            let (s, c) = t.sin_cos();
            let ring: f64 = (0..36)
                .map(|sector| {
                    let (p0, p1) = ((sector as f64 * 10.0).to_radians(), ((sector + 1) as f64 * 10.0).to_radians());
                    gauss_legendre_8(p0, p1, |p| {
                        let d = DVec3::new(s * p.cos(), s * p.sin(), -c);
                        l.distribution.intensity(to_photometric * d)
                    })
                })
                .sum();
            ring * s
        });
    }
    total
}

/// The flux a luminaire sends straight onto the horizontal rectangle [`low`, `high`] (x and y)
/// at height `z` below it, lm: ∫ I cos θ / d² dA over the rectangle, by 8 × 8-point
/// Gauss–Legendre on cells no larger than a quarter of the height above it, and at most 128
/// along each side (a luminaire just above the plane: cells wider than that, where its light
/// falls off within a cell and the integral is rougher).
pub fn flux_onto_floor(l: &RoomLuminaire<'_>, low: [f64; 2], high: [f64; 2], z: f64) -> f64 {
    let h = l.position.z - z;
    if h.is_nan() || h <= 0.0 {
        return 0.0;
    }
    let to_photometric = l.rotation.transpose();
    let cells = |a: f64, b: f64| (((b - a) / (0.25 * h)).ceil() as usize).clamp(1, 128);
    let (nx, ny) = (cells(low[0], high[0]), cells(low[1], high[1]));
    let (dx, dy) = ((high[0] - low[0]) / nx as f64, (high[1] - low[1]) / ny as f64);
    let mut total = 0.0;
    for i in 0..nx {
        // Offsets from the point below the luminaire.
        let x0 = low[0] + i as f64 * dx - l.position.x;
        for j in 0..ny {
            let y0 = low[1] + j as f64 * dy - l.position.y;
            total += flux_onto_cell(l.distribution, to_photometric, h, [x0, x0 + dx], [y0, y0 + dy]);
        }
    }
    total
}

/// The background luminance (cd/m²) for an eye at height `eye_z` in the box room from `low` to
/// `high` (m) of reflectances `rho`, lit by `luminaires`. Refused where no luminaire stands above
/// the eye or the eye is outside the room's height.
pub fn room_background_luminance(
    low: DVec3,
    high: DVec3,
    rho: Reflectances,
    eye_z: f64,
    luminaires: &[RoomLuminaire<'_>],
) -> Result<f64> {
    if !(eye_z > low.z && eye_z < high.z) {
        return Err(Error::InvalidParameter(format!(
            "the eye at {eye_z} m is not inside the room's height ({} m to {} m)",
            low.z, high.z
        )));
    }
    if luminaires.is_empty() || luminaires.iter().any(|l| l.position.z <= eye_z) {
        return Err(Error::InvalidParameter(format!(
            "the room's flux transfer (CIE 190) needs every luminaire above the eye at {eye_z} m"
        )));
    }
    let plane = luminaires.iter().map(|l| l.position.z).sum::<f64>() / luminaires.len() as f64;
    let height = plane.min(high.z) - eye_z;
    let (mut floor, mut below, mut total) = (0.0, 0.0, 0.0);
    for l in luminaires {
        floor += flux_onto_floor(l, [low.x, low.y], [high.x, high.y], eye_z);
        below += flux_below(l);
        total += l.distribution.total_flux();
    }
    let first = FirstLanding { floor, walls: (below - floor).max(0.0), ceiling: (total - below).max(0.0) };
    Ok(wall_background_luminance(&first, high.x - low.x, high.y - low.y, height, rho))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::glare::standard_room::{StandardRoom, Viewing, STANDARD_REFLECTANCES, STANDARD_ROOMS};
    use crate::photometry::Symmetry;
    use std::f64::consts::PI;

    fn downlight() -> IntensityDistribution {
        IntensityDistribution::from_fn(Symmetry::Rotational, 0.0, 5.0, |_, g| {
            if g <= 90.0 {
                800.0 * g.to_radians().cos().powf(1.5) + 50.0
            } else {
                30.0
            }
        })
        .unwrap()
    }

    #[test]
    fn the_flux_below_is_the_lower_zones_flux_and_turns_with_the_luminaire() {
        let d = downlight();
        let l = RoomLuminaire { position: DVec3::ZERO, distribution: &d, rotation: DMat3::IDENTITY };
        let exact = d.zonal_flux(0.0, 90.0);
        assert!((flux_below(&l) / exact - 1.0).abs() < 1e-6, "{} {exact}", flux_below(&l));
        // Upside down, its upper zones face down.
        let up = RoomLuminaire { rotation: DMat3::from_rotation_x(PI), ..l };
        assert!((flux_below(&up) / d.zonal_flux(90.0, 180.0) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn in_a_standard_room_it_is_the_standard_rooms_background() {
        // The standard room 4H × 8H at spacing 1 H, built as a real room: the same background, by
        // quadratures on other cells (5e-6 apart measured: the photometry's kinks).
        let d = downlight();
        let room = StandardRoom::new(STANDARD_ROOMS[10], 1.0).unwrap();
        let o = Viewing::Crosswise.orientation();
        let first = room.first_landing(&d, o);
        let luminaires: Vec<_> =
            room.luminaires().map(|position| RoomLuminaire { position, distribution: &d, rotation: o }).collect();
        let high = DVec3::new(room.width, room.length, 2.0);
        for rho in STANDARD_REFLECTANCES {
            let expected = room.background_luminance(&first, rho);
            let got = room_background_luminance(DVec3::new(0.0, 0.0, -1.2), high, rho, 0.0, &luminaires).unwrap();
            assert!((got / expected - 1.0).abs() < 1e-4, "{got} {expected}");
        }
        let e = room_background_luminance(DVec3::ZERO, high, STANDARD_REFLECTANCES[0], 2.5, &luminaires).unwrap_err();
        assert!(e.to_string().contains("not inside the room's height"), "{e}");
        let e = room_background_luminance(
            DVec3::new(0.0, 0.0, -1.0),
            high,
            STANDARD_REFLECTANCES[0],
            1.9,
            &luminaires[..0],
        )
        .unwrap_err();
        assert!(e.to_string().contains("needs every luminaire above the eye"), "{e}");
    }
}
