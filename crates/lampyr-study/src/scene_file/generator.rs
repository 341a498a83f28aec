//! Generators: the parametric lamps (their one specification, [`LampSpec`], with the options of
//! the `lampyr lamp` command, lengths in mm) and the procedural primitives (lengths in m), as
//! meshes in metres.

use super::raw::{GeneratorKind, RawFacing, RawGenerator};
use super::setup::{DEFAULT_SEGMENTS, DEFAULT_SUBDIVISIONS};
use lampyr::geometry::DVec3;
use lampyr::lamp::{Lamp, LampSpec};
use lampyr::primitives::{box_mesh, cylinder, disk, geodesic_sphere, rectangle, Facing};
use lampyr::{Error, Mesh, Result};

/// The lamp a lamp generator describes ([`LampSpec::lamp`]); `None` for a primitive.
pub(crate) fn lamp(g: &RawGenerator) -> Result<Option<Lamp>> {
    g.kind.lamp().map(|kind| LampSpec { kind, options: g.lamp.clone() }.lamp()).transpose()
}

fn facing(facing: Option<RawFacing>, default: Facing) -> Facing {
    match facing {
        Some(RawFacing::Outward) => Facing::Outward,
        Some(RawFacing::Inward) => Facing::Inward,
        None => default,
    }
}

/// Fetches a key a checked generator must have.
fn needed<T>(value: Option<T>, kind: &str, name: &str) -> Result<T> {
    value.ok_or_else(|| Error::InvalidParameter(format!("a {kind} generator needs {name}")))
}

/// A primitive generator's mesh in metres, in its own frame (before the surface's transform).
pub(crate) fn primitive(g: &RawGenerator) -> Result<Mesh> {
    let kind = g.kind.name();
    let mesh = match g.kind {
        GeneratorKind::Rectangle => rectangle(
            needed(g.width_m, kind, "width_m")?,
            needed(g.height_m, kind, "height_m")?,
            g.nx.unwrap_or(1),
            g.ny.unwrap_or(1),
        )?,
        GeneratorKind::Disk => {
            disk(needed(g.radius_m, kind, "radius_m")?, g.rings.unwrap_or(1), g.segments.unwrap_or(DEFAULT_SEGMENTS))?
        }
        GeneratorKind::Sphere => {
            let mut mesh =
                geodesic_sphere(needed(g.radius_m, kind, "radius_m")?, g.subdivisions.unwrap_or(DEFAULT_SUBDIVISIONS))?;
            if facing(g.facing, Facing::Outward) == Facing::Inward {
                mesh.flip();
            }
            mesh
        }
        GeneratorKind::Box => box_mesh(
            DVec3::from_array(needed(g.size_m, kind, "size_m")?),
            g.cells.unwrap_or([1; 3]),
            facing(g.facing, Facing::Inward),
        )?,
        GeneratorKind::Cylinder => cylinder(
            needed(g.radius_m, kind, "radius_m")?,
            needed(g.length_m, kind, "length_m")?,
            g.segments.unwrap_or(DEFAULT_SEGMENTS),
            g.rings.unwrap_or(1),
            g.capped.unwrap_or(true),
        )?,
        GeneratorKind::Spiral | GeneratorKind::UTube | GeneratorKind::Straight | GeneratorKind::Globe => {
            return Err(Error::InvalidParameter(format!("a {kind} is a lamp, not a primitive")))
        }
    };
    Ok(mesh)
}
