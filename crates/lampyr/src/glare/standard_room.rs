//! CIE 190:2010's standard room, in which a luminaire's UGR table is computed: a room X × Y
//! (multiples of H) with a regular array of the luminaire on its ceiling, H = 2 m above the
//! observer's eye, the observer at the middle of one wall looking horizontally along the room.
//!
//! The background luminance is the indirect illuminance of the walls, L_b = E_WID / π
//! (CIE 190, eq. 7), the walls being what the eye sees around the luminaires. It is computed as
//! CIE 190 defines it, the flux the luminaires send first to the floor cavity (the reference plane
//! at eye level), to the walls and to the ceiling cavity carried on by diffuse interreflection
//! among the three, E_WID = (Φ_F T_FW + Φ_W (T_WW − 1) + Φ_C T_CW) / A_W, but from exact parts:
//! - the direct flux on the floor, Φ_F, integrated from the luminaire's photometry over the
//!   floor for every luminaire of the array (CIE 190 takes it from zonal multipliers);
//! - the transfer factors T, from the exact form factors of the room's three surfaces
//!   (Howell's C-11 for floor to ceiling, the rest by reciprocity and closure) and the solution of
//!   their interreflection. They reproduce all 285 values of CIE 190's Table 5 within 0.0013,
//!   281 of them to the three decimals printed (the tests check seven).

use std::f64::consts::PI;

use crate::formfactor::quadrature::gauss_legendre_8;
use crate::geometry::{DMat3, DVec3};
use crate::photometry::IntensityDistribution;
use crate::validation::Geometry;

/// Height of the luminaires above the observer's eye in the standard rooms, m (CIE 190).
pub const EYE_TO_LUMINAIRES: f64 = 2.0;

/// A room's size in multiples of H: `across` the line of sight (X) and `along` it (Y).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoomSize {
    /// X / H.
    pub across: f64,
    /// Y / H.
    pub along: f64,
}

/// The 19 rooms of a UGR table, in its order (CIE 190).
pub const STANDARD_ROOMS: [RoomSize; 19] = {
    const fn r(across: f64, along: f64) -> RoomSize {
        RoomSize { across, along }
    }
    [
        r(2.0, 2.0),
        r(2.0, 3.0),
        r(2.0, 4.0),
        r(2.0, 6.0),
        r(2.0, 8.0),
        r(2.0, 12.0),
        r(4.0, 2.0),
        r(4.0, 3.0),
        r(4.0, 4.0),
        r(4.0, 6.0),
        r(4.0, 8.0),
        r(4.0, 12.0),
        r(8.0, 4.0),
        r(8.0, 6.0),
        r(8.0, 8.0),
        r(8.0, 12.0),
        r(12.0, 4.0),
        r(12.0, 6.0),
        r(12.0, 8.0),
    ]
};

/// Reflectances of a room's ceiling cavity, walls and floor cavity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reflectances {
    /// Ceiling (the cavity above the luminaires).
    pub ceiling: f64,
    /// Walls.
    pub walls: f64,
    /// Floor (the cavity below the reference plane at eye level).
    pub floor: f64,
}

/// The five reflectance sets of a UGR table, in its order: 0.7/0.5/0.2, 0.7/0.3/0.2,
/// 0.5/0.5/0.2, 0.5/0.3/0.2, 0.3/0.3/0.2 (ceiling/walls/floor; CIE 190).
pub const STANDARD_REFLECTANCES: [Reflectances; 5] = {
    const fn r(ceiling: f64, walls: f64) -> Reflectances {
        Reflectances { ceiling, walls, floor: 0.2 }
    }
    [r(0.7, 0.5), r(0.7, 0.3), r(0.5, 0.5), r(0.5, 0.3), r(0.3, 0.3)]
};

/// How the luminaires stand to the line of sight.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Viewing {
    /// Their C0 direction points back at the observer: a linear luminaire whose axis lies along
    /// C90–C270 is seen crosswise, its axis across the line of sight.
    Crosswise,
    /// Their C90 direction points back at the observer: the same luminaire seen endwise.
    Endwise,
}

impl Viewing {
    /// The rotation from the luminaires' photometric frame to the room's (x across the line of
    /// sight, y along it, z up).
    pub fn orientation(self) -> DMat3 {
        match self {
            // C0 (+x) → −y, C90 (+y) → +x.
            Viewing::Crosswise => DMat3::from_cols(DVec3::NEG_Y, DVec3::X, DVec3::Z),
            // C0 (+x) → −x, C90 (+y) → −y.
            Viewing::Endwise => DMat3::from_cols(DVec3::NEG_X, DVec3::NEG_Y, DVec3::Z),
        }
    }
}

/// A standard room at a spacing-to-height ratio: its size in metres and its array of luminaires.
#[derive(Clone, Debug, PartialEq)]
pub struct StandardRoom {
    /// Width across the line of sight, m.
    pub width: f64,
    /// Length along the line of sight, m.
    pub length: f64,
    /// Luminaires across and along.
    pub count: (usize, usize),
    /// Spacing of the luminaires, m.
    pub spacing: f64,
}

impl StandardRoom {
    /// The room `size` with luminaires every `spacing_to_height` × H; `None` where the spacing
    /// does not divide the room into whole cells.
    pub fn new(size: RoomSize, spacing_to_height: f64) -> Option<Self> {
        let cells = |n: f64| {
            let c = n / spacing_to_height;
            (spacing_to_height > 0.0 && (c - c.round()).abs() < 1e-9 && c.round() >= 1.0).then(|| c.round() as usize)
        };
        let h = EYE_TO_LUMINAIRES;
        Some(StandardRoom {
            width: size.across * h,
            length: size.along * h,
            count: (cells(size.across)?, cells(size.along)?),
            spacing: spacing_to_height * h,
        })
    }

    /// The eye: at the middle of the wall y = 0, at the height of the reference plane z = 0.
    pub fn eye(&self) -> DVec3 {
        DVec3::new(self.width / 2.0, 0.0, 0.0)
    }

    /// The luminaires' photometric centres, at the middle of their cells, H above the eye.
    pub fn luminaires(&self) -> impl Iterator<Item = DVec3> + '_ {
        let s = self.spacing;
        (0..self.count.1).flat_map(move |j| {
            (0..self.count.0).map(move |i| DVec3::new((i as f64 + 0.5) * s, (j as f64 + 0.5) * s, EYE_TO_LUMINAIRES))
        })
    }

    /// Number of luminaires.
    pub fn luminaire_count(&self) -> usize {
        self.count.0 * self.count.1
    }

    /// Area of the walls between the reference plane and the luminaires, A_W = 2 H (X + Y), m².
    pub fn wall_area(&self) -> f64 {
        2.0 * EYE_TO_LUMINAIRES * (self.width + self.length)
    }

    /// The flux the array sends straight onto the reference plane (the room's floor at eye level),
    /// lm: Σ over the luminaires of ∫ I cos γ / d² dA over the floor.
    ///
    /// Summed over the array, a luminaire at the offset (u, v) from a floor point counts as often
    /// as there are luminaires for which that point lies in the room, (n_x − |j|)(n_y − |k|) for
    /// the offsets in the cell (j, k) of the spacing's grid; so the sum is one integral over the
    /// offsets, cell by cell, by 8 × 8-point Gauss–Legendre.
    pub fn direct_floor_flux(&self, distribution: &IntensityDistribution, orientation: DMat3) -> f64 {
        let (s, h) = (self.spacing, EYE_TO_LUMINAIRES);
        let (nx, ny) = (self.count.0 as i64, self.count.1 as i64);
        let to_photometric = orientation.transpose();
        let mut total = 0.0;
        for j in -(nx - 1)..nx {
            for k in -(ny - 1)..ny {
                let weight = ((nx - j.abs()) * (ny - k.abs())) as f64;
                let (u0, v0) = ((j as f64 - 0.5) * s, (k as f64 - 0.5) * s);
                total += weight * flux_onto_cell(distribution, to_photometric, h, [u0, u0 + s], [v0, v0 + s]);
            }
        }
        total
    }

    /// The transfer factors of the room ([`transfer_factors`]).
    pub fn transfer_factors(&self, rho: Reflectances) -> [f64; 3] {
        transfer_factors(self.width, self.length, EYE_TO_LUMINAIRES, rho)
    }

    /// Where the array's light lands first, lm: the floor, the walls and the ceiling.
    pub fn first_landing(&self, distribution: &IntensityDistribution, orientation: DMat3) -> FirstLanding {
        let n = self.luminaire_count() as f64;
        let floor = self.direct_floor_flux(distribution, orientation);
        let down = n * distribution.zonal_flux(0.0, 90.0);
        FirstLanding { floor, walls: (down - floor).max(0.0), ceiling: n * distribution.zonal_flux(90.0, 180.0) }
    }

    /// The background luminance L_b = E_WID / π, cd/m², of the array whose light lands first
    /// as `first` says, in a room of reflectances `rho`.
    pub fn background_luminance(&self, first: &FirstLanding, rho: Reflectances) -> f64 {
        wall_background_luminance(first, self.width, self.length, EYE_TO_LUMINAIRES, rho)
    }
}

/// L_b = E_WID / π, cd/m², with E_WID = (Φ_F T_FW + Φ_W (T_WW − 1) + Φ_C T_CW) / A_W: the walls'
/// indirect luminance of a room `width` × `length` whose walls rise `height` from the floor cavity
/// to the ceiling cavity, of reflectances `rho`, where the light lands first as `first` says.
pub fn wall_background_luminance(first: &FirstLanding, width: f64, length: f64, height: f64, rho: Reflectances) -> f64 {
    let [t_fw, t_ww, t_cw] = transfer_factors(width, length, height, rho);
    let e_wid = (first.floor * t_fw + first.walls * t_ww + first.ceiling * t_cw) / (2.0 * height * (width + length));
    e_wid / PI
}

/// The flux a luminaire sends straight onto the horizontal cell [u0, u1] × [v0, v1] of offsets
/// from the point `h` below it, lm: ∫ I cos θ / d² dA by 8 × 8-point Gauss–Legendre, the intensity
/// read in the photometric frame (`to_photometric` turns a room direction into it).
pub(crate) fn flux_onto_cell(
    distribution: &IntensityDistribution,
    to_photometric: DMat3,
    h: f64,
    u: [f64; 2],
    v: [f64; 2],
) -> f64 {
    gauss_legendre_8(u[0], u[1], |x| {
        gauss_legendre_8(v[0], v[1], |y| {
            let d = DVec3::new(x, y, -h);
            let d2 = d.length_squared();
            distribution.intensity(to_photometric * d) * h / (d2 * d2.sqrt())
        })
    })
}

/// The transfer factors (T_FW, T_WW − 1, T_CW) of a room `width` × `length` whose walls rise
/// `height` from the floor cavity (the reference plane) to the ceiling cavity (the luminaires'
/// plane): the flux that reaches the walls after one reflection or more, per lumen first landing
/// on the floor, the walls or the ceiling. Each surface is one, of uniform radiosity, as CIE 190
/// takes them.
pub fn transfer_factors(width: f64, length: f64, height: f64, rho: Reflectances) -> [f64; 3] {
    let (floor_area, wall_area) = (width * length, 2.0 * height * (width + length));
    let f_fc = Geometry::ParallelRectangles { a: width, b: length, c: height }.closed_form();
    let f_fw = 1.0 - f_fc;
    let f_wf = floor_area * f_fw / wall_area;
    let f_ww = 1.0 - 2.0 * f_wf;
    // Surfaces floor, walls, ceiling; F[i][j] the form factor from i to j.
    let f = [[0.0, f_fw, f_fc], [f_wf, f_ww, f_wf], [f_fc, f_fw, 0.0]];
    let r = [rho.floor, rho.walls, rho.ceiling];
    // The flux arriving on each surface, Φ_j = Φ0_j + Σ_i ρ_i F_ij Φ_i: (I − Mᵀ) Φ = Φ0 with
    // M_ij = ρ_i F_ij. Each array below is a column of I − Mᵀ, that is a row of I − M.
    let a = DMat3::from_cols_array_2d(&[
        [1.0 - r[0] * f[0][0], -r[0] * f[0][1], -r[0] * f[0][2]],
        [-r[1] * f[1][0], 1.0 - r[1] * f[1][1], -r[1] * f[1][2]],
        [-r[2] * f[2][0], -r[2] * f[2][1], 1.0 - r[2] * f[2][2]],
    ]);
    let inverse = a.inverse();
    let on_walls = |first: DVec3| (inverse * first).y;
    [on_walls(DVec3::X), on_walls(DVec3::Y) - 1.0, on_walls(DVec3::Z)]
}

/// The flux an array of luminaires sends straight to a room's floor, walls and ceiling, lm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FirstLanding {
    /// Onto the floor (the reference plane).
    pub floor: f64,
    /// Onto the walls: the rest of the downward flux.
    pub walls: f64,
    /// Onto the ceiling: the upward flux.
    pub ceiling: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_transfer_factors_reproduce_cie_190s_table() {
        // CIE 190:2010 Table 5, (T_FW, T_WW − 1, T_CW) for three rooms and two reflectance sets.
        let cases = [
            (0, 0, [0.220, 0.422, 0.646]),
            (0, 4, [0.157, 0.181, 0.227]),
            (10, 0, [0.115, 0.211, 0.307]),
            (10, 3, [0.093, 0.104, 0.196]),
            (18, 0, [0.071, 0.133, 0.183]),
            (18, 4, [0.049, 0.059, 0.069]),
            (13, 1, [0.088, 0.098, 0.231]),
        ];
        for (room, rho, table) in cases {
            let r = StandardRoom::new(STANDARD_ROOMS[room], 0.25).unwrap();
            let t = r.transfer_factors(STANDARD_REFLECTANCES[rho]);
            for (a, b) in t.iter().zip(table) {
                assert!((a - b).abs() <= 0.0005 + 1e-12, "room {room}, reflectances {rho}: {t:?} against {table:?}");
            }
        }
    }

    #[test]
    fn rooms_hold_whole_cells_and_their_arrays() {
        let r = StandardRoom::new(STANDARD_ROOMS[10], 0.25).unwrap();
        assert_eq!((r.width, r.length, r.count, r.spacing), (8.0, 16.0, (16, 32), 0.5));
        assert_eq!(r.luminaires().count(), 512);
        assert_eq!(r.luminaires().next(), Some(DVec3::new(0.25, 0.25, 2.0)));
        assert_eq!(r.wall_area(), 96.0);
        assert_eq!(StandardRoom::new(STANDARD_ROOMS[10], 1.0).unwrap().luminaire_count(), 32);
        assert_eq!(StandardRoom::new(STANDARD_ROOMS[1], 0.4), None);
        assert_eq!(StandardRoom::new(STANDARD_ROOMS[0], 0.0), None);
    }

    #[test]
    fn the_floor_flux_of_an_array_is_the_sum_of_its_luminaires_solid_angles() {
        // A uniform 100 cd: each luminaire sends 100 × Ω of the floor, Ω of a rectangle seen from
        // a point H above it the sum of four corner pieces atan(ab / (H √(a² + b² + H²))).
        let d = IntensityDistribution::uniform(100.0).unwrap();
        for (size, shr) in [(STANDARD_ROOMS[0], 1.0), (STANDARD_ROOMS[7], 0.5), (STANDARD_ROOMS[17], 1.0)] {
            let room = StandardRoom::new(size, shr).unwrap();
            let h = EYE_TO_LUMINAIRES;
            let corner = |a: f64, b: f64| (a * b / (h * (a * a + b * b + h * h).sqrt())).atan();
            let exact: f64 = room
                .luminaires()
                .map(|p| {
                    let (x0, x1, y0, y1) = (p.x, room.width - p.x, p.y, room.length - p.y);
                    100.0 * (corner(x0, y0) + corner(x0, y1) + corner(x1, y0) + corner(x1, y1))
                })
                .sum();
            for v in [Viewing::Crosswise, Viewing::Endwise] {
                let got = room.direct_floor_flux(&d, v.orientation());
                assert!((got / exact - 1.0).abs() < 1e-9, "{size:?}: {got} against {exact}");
            }
        }
    }

    #[test]
    fn the_viewings_turn_c0_and_c90_back_at_the_observer() {
        assert!((Viewing::Crosswise.orientation() * DVec3::X - DVec3::NEG_Y).length() < 1e-15);
        assert!((Viewing::Endwise.orientation() * DVec3::Y - DVec3::NEG_Y).length() < 1e-15);
        for v in [Viewing::Crosswise, Viewing::Endwise] {
            assert!((v.orientation().determinant() - 1.0).abs() < 1e-15);
        }
    }
}
