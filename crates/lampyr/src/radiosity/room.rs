//! Box rooms and work-plane grids.
//!
//! A room is the box [0, L] × [0, W] × [0, H] (m, x along the length, z up) seen from inside: a
//! floor, a ceiling and four walls, each a grid of square-ish quadrilateral patches no larger than
//! the patch size, with rectangular openings (windows, doors) cut out on the patch grid. Light that
//! leaves through an opening is lost (escaped).
//! Work planes are grid receivers of scene files, whose default spacing is EN 12464-1's.

use super::{RadiositySurface, SurfaceKind};
use crate::geometry::{DMat4, DVec3};
use crate::primitives::{self, Facing};
use crate::{Error, Result};

/// A side of the room.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Floor,
    Ceiling,
    /// The wall at y = 0.
    South,
    /// The wall at y = W.
    North,
    /// The wall at x = 0.
    West,
    /// The wall at x = L.
    East,
}

impl Side {
    pub const ALL: [Side; 6] = [Side::Floor, Side::Ceiling, Side::South, Side::North, Side::West, Side::East];

    pub fn name(self) -> &'static str {
        match self {
            Side::Floor => "floor",
            Side::Ceiling => "ceiling",
            Side::South => "south",
            Side::North => "north",
            Side::West => "west",
            Side::East => "east",
        }
    }
}

impl std::str::FromStr for Side {
    type Err = Error;
    fn from_str(s: &str) -> Result<Side> {
        Side::ALL.into_iter().find(|side| side.name() == s).ok_or_else(|| {
            Error::InvalidParameter(format!(
                "unknown room side {s:?} (expected floor, ceiling, south, north, west or east)"
            ))
        })
    }
}

/// A rectangular hole in a side: `(u, v)` its lower-left corner and `(width, height)` its size, m,
/// in the side's own coordinates (u along x for floor, ceiling and the south and north walls, along
/// y for the west and east walls; v along y for floor and ceiling, else up).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Opening {
    pub side: Side,
    pub u: f64,
    pub v: f64,
    pub width: f64,
    pub height: f64,
}

/// A box room.
#[derive(Clone, Debug, PartialEq)]
pub struct Room {
    /// Along x, y and z, m.
    pub length: f64,
    pub width: f64,
    pub height: f64,
    pub ceiling_reflectance: f64,
    pub wall_reflectance: f64,
    pub floor_reflectance: f64,
    /// Largest patch edge, m.
    pub patch_size: f64,
    pub openings: Vec<Opening>,
}

impl Default for Room {
    /// 4 m × 4 m × 3 m with the reflectances EN 12464-1 names as typical (ceiling 0.7, walls 0.5,
    /// floor 0.2), patches of 0.25 m.
    fn default() -> Self {
        Room {
            length: 4.0,
            width: 4.0,
            height: 3.0,
            ceiling_reflectance: 0.7,
            wall_reflectance: 0.5,
            floor_reflectance: 0.2,
            patch_size: 0.25,
            openings: Vec::new(),
        }
    }
}

impl Room {
    /// Size of a side: (extent along u, extent along v), m.
    fn extent(&self, side: Side) -> (f64, f64) {
        match side {
            Side::Floor | Side::Ceiling => (self.length, self.width),
            Side::South | Side::North => (self.length, self.height),
            Side::West | Side::East => (self.width, self.height),
        }
    }

    /// The side's coordinates (u, v) of the room point `p`, m.
    fn uv(side: Side, p: DVec3) -> (f64, f64) {
        match side {
            Side::Floor | Side::Ceiling => (p.x, p.y),
            Side::South | Side::North => (p.x, p.z),
            Side::West | Side::East => (p.y, p.z),
        }
    }

    /// The side that a face of [`primitives::box_mesh`] named `object` lies on.
    fn side_of(object: &str) -> Option<Side> {
        Some(match object {
            "z-" => Side::Floor,
            "z+" => Side::Ceiling,
            "y-" => Side::South,
            "y+" => Side::North,
            "x-" => Side::West,
            "x+" => Side::East,
            _ => return None,
        })
    }

    /// Number of patches along u and v of `side`.
    fn cells(&self, side: Side) -> (usize, usize) {
        let (a, b) = self.extent(side);
        ((a / self.patch_size).ceil().max(1.0) as usize, (b / self.patch_size).ceil().max(1.0) as usize)
    }

    /// Number of patches of the room (before openings are cut).
    pub fn patch_count(&self) -> usize {
        Side::ALL
            .iter()
            .map(|&s| {
                let (nu, nv) = self.cells(s);
                nu * nv
            })
            .sum()
    }

    fn check(&self) -> Result<()> {
        let fail = |m: String| Err(Error::InvalidParameter(format!("room: {m}")));
        for (what, v) in
            [("length", self.length), ("width", self.width), ("height", self.height), ("patch size", self.patch_size)]
        {
            if !(v.is_finite() && v > 0.0) {
                return fail(format!("{what} must be positive, got {v} m"));
            }
        }
        for (what, r) in [
            ("ceiling reflectance", self.ceiling_reflectance),
            ("wall reflectance", self.wall_reflectance),
            ("floor reflectance", self.floor_reflectance),
        ] {
            if !(0.0..=1.0).contains(&r) {
                return fail(format!("{what} must lie in [0, 1], got {r}"));
            }
        }
        let patches = self.patch_count();
        if patches > 4_000_000 {
            return fail(format!("{patches} patches of {} m is too many; make the patches larger", self.patch_size));
        }
        for (k, o) in self.openings.iter().enumerate() {
            let (a, b) = self.extent(o.side);
            let inside = o.u >= 0.0
                && o.v >= 0.0
                && o.width > 0.0
                && o.height > 0.0
                && o.u + o.width <= a + 1e-9
                && o.v + o.height <= b + 1e-9;
            if !inside || ![o.u, o.v, o.width, o.height].iter().all(|x| x.is_finite()) {
                return fail(format!(
                    "opening {k} on the {} ({} m at {} m, {} m × {} m) does not lie within the side ({a} m × {b} m)",
                    o.side.name(),
                    o.u,
                    o.v,
                    o.width,
                    o.height
                ));
            }
        }
        Ok(())
    }

    /// The room's surfaces, "ceiling", "walls" and "floor", opaque, facing in, each face one patch:
    /// an inward [`primitives::box_mesh`] with a corner at the origin, its patches whose centre lies
    /// in an opening left out.
    pub fn surfaces(&self) -> Result<Vec<RadiositySurface>> {
        self.check()?;
        let size = DVec3::new(self.length, self.width, self.height);
        let cells = [self.cells(Side::Floor).0, self.cells(Side::Floor).1, self.cells(Side::South).1];
        let mut mesh = primitives::box_mesh(size, cells, Facing::Inward)?;
        mesh.transform(DMat4::from_translation(size / 2.0));
        // The side and centre of each face.
        let faces = mesh.face_count();
        let mut centre = vec![DVec3::ZERO; faces];
        let mut corners = vec![0usize; faces];
        for t in 0..mesh.len() {
            let f = mesh.triangle_face[t] as usize;
            centre[f] += mesh.triangle(t).iter().sum::<DVec3>();
            corners[f] += 3;
        }
        let side = |t: usize| Self::side_of(&mesh.objects[mesh.triangle_object[t] as usize].name);
        let open = |t: usize| {
            let f = mesh.triangle_face[t] as usize;
            let c = centre[f] / corners[f] as f64;
            side(t).is_some_and(|s| {
                let (u, v) = Self::uv(s, c);
                self.openings
                    .iter()
                    .any(|o| o.side == s && u > o.u && u < o.u + o.width && v > o.v && v < o.v + o.height)
            })
        };
        let groups: [(&str, &[Side], f64); 3] = [
            ("ceiling", &[Side::Ceiling], self.ceiling_reflectance),
            ("walls", &[Side::South, Side::North, Side::West, Side::East], self.wall_reflectance),
            ("floor", &[Side::Floor], self.floor_reflectance),
        ];
        Ok(groups
            .into_iter()
            .map(|(name, sides, reflectance)| {
                let mut part = mesh.select(|t| side(t).is_some_and(|s| sides.contains(&s)) && !open(t));
                part.name = name.into();
                RadiositySurface {
                    name: name.into(),
                    mesh: part,
                    kind: SurfaceKind::Opaque,
                    reflectance,
                    transmittance: 0.0,
                    exitance: 0.0,
                }
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_room_faces_in_and_openings_are_cut() {
        let mut room = Room { patch_size: 0.5, ..Room::default() };
        let full = room.surfaces().unwrap();
        let area: f64 = full.iter().map(|s| s.mesh.area()).sum();
        assert!((area - 2.0 * (16.0 + 12.0 + 12.0)).abs() < 1e-9, "{area}");
        // Every face's normal points to the room's centre.
        let centre = DVec3::new(2.0, 2.0, 1.5);
        for s in &full {
            for t in 0..s.mesh.len() {
                let [a, b, c] = s.mesh.triangle(t);
                let n = (b - a).cross(c - a);
                assert!(n.dot(centre - a) > 0.0, "{} triangle {t} faces out", s.name);
            }
        }
        room.openings.push(Opening { side: Side::South, u: 1.0, v: 1.0, width: 1.0, height: 1.0 });
        let cut: f64 = room.surfaces().unwrap().iter().map(|s| s.mesh.area()).sum();
        assert!((area - cut - 1.0).abs() < 1e-9, "{cut}");
        room.openings[0].width = 4.0;
        let err = room.surfaces().unwrap_err().to_string();
        assert!(err.contains("opening 0 on the south"), "{err}");
    }
}
