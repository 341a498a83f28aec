//! Generators: the parametric lamps (with the options of the `lampyr lamp` command, lengths in mm)
//! and the procedural primitives (lengths in m), as meshes in metres.

use super::raw::{GeneratorKind, RawFacing, RawGenerator, RawLayout, RawWinding};
use super::setup::{DEFAULT_SEGMENTS, DEFAULT_SUBDIVISIONS};
use lampyr::geometry::DVec3;
use lampyr::lamp::{
    t_number_diameter, Base, GlobeLamp, Lamp, LimbLayout, Resolution, SpiralCfl, StraightTube, UTubeCfl, Winding,
    GLOBE_OBJECT, TUBE_OBJECT,
};
use lampyr::primitives::{box_mesh, cylinder, disk, geodesic_sphere, rectangle, Facing};
use lampyr::{Error, Mesh, Result};

/// Millimetres to metres.
fn metres(mm: Option<f64>) -> Option<f64> {
    mm.map(|v| v * 1e-3)
}

/// Sets `target` to `value` when given.
fn set<T>(target: &mut T, value: Option<T>) {
    if let Some(v) = value {
        *target = v;
    }
}

/// The resolution with the generator's options applied.
fn resolution(g: &RawGenerator, resolution: Resolution) -> Resolution {
    resolution.with_options(g.segments_around, g.segments_along, metres(g.edge_length_mm))
}

/// The preset's base with the base options applied: `base = false` removes it, `base = true` (or a
/// base option) gives a preset without one (a two-pin lamp) the default base.
fn base(g: &RawGenerator, base: Option<Base>) -> Option<Base> {
    if g.base == Some(false) {
        return None;
    }
    let asked = g.base == Some(true) || g.base_diameter_mm.is_some() || g.base_gap_mm.is_some();
    let mut base = match base {
        Some(base) => base,
        None if asked => Base::default(),
        None => return None,
    };
    if let Some(d) = metres(g.base_diameter_mm) {
        base.top_diameter = Some(d);
    }
    set(&mut base.gap, metres(g.base_gap_mm));
    Some(base)
}

/// The lamp a lamp generator describes: the preset (or the kind's default) with each option given
/// replacing its parameter; `None` for a primitive.
pub(crate) fn lamp(g: &RawGenerator) -> Result<Option<Lamp>> {
    let preset = g.preset.as_deref();
    let tube_diameter = metres(g.tube_diameter_mm).or(g.t_number.map(t_number_diameter));
    Ok(Some(match g.kind {
        GeneratorKind::Spiral => {
            let mut l = preset.map(SpiralCfl::preset).transpose()?.unwrap_or_default();
            set(&mut l.tube_diameter, tube_diameter);
            set(&mut l.coil_diameter, metres(g.coil_diameter_mm));
            set(&mut l.pitch, metres(g.pitch_mm));
            set(&mut l.turns, g.turns);
            if let Some(winding) = g.winding {
                l.winding = match winding {
                    RawWinding::Single => Winding::Single,
                    RawWinding::Double => Winding::Double,
                };
            }
            set(&mut l.leg_length, metres(g.leg_length_mm));
            set(&mut l.bend_radius, metres(g.bend_radius_mm));
            l.base = base(g, l.base);
            l.resolution = resolution(g, l.resolution);
            Lamp::Spiral(l)
        }
        GeneratorKind::UTube => {
            let mut l = preset.map(UTubeCfl::preset).transpose()?.unwrap_or_default();
            set(&mut l.tube_diameter, tube_diameter);
            set(&mut l.limbs, g.limbs);
            set(&mut l.limb_length, metres(g.limb_length_mm));
            set(&mut l.limb_spacing, metres(g.limb_spacing_mm));
            if let Some(layout) = g.layout {
                l.layout = match layout {
                    RawLayout::Ring => LimbLayout::Ring,
                    RawLayout::Rows => LimbLayout::Rows,
                };
            }
            set(&mut l.bridge_height, metres(g.bridge_height_mm));
            set(&mut l.bridge_bend_radius, metres(g.bridge_bend_radius_mm));
            l.base = base(g, l.base);
            l.resolution = resolution(g, l.resolution);
            Lamp::UTube(l)
        }
        GeneratorKind::Straight => {
            let mut l = preset.map(StraightTube::preset).transpose()?.unwrap_or_default();
            set(&mut l.tube_diameter, tube_diameter);
            set(&mut l.length, metres(g.length_mm));
            l.resolution = resolution(g, l.resolution);
            Lamp::Straight(l)
        }
        GeneratorKind::Globe => {
            let mut l = GlobeLamp::default();
            set(&mut l.diameter, metres(g.diameter_mm));
            l.base = base(g, l.base);
            l.resolution = resolution(g, l.resolution);
            Lamp::Globe(l)
        }
        _ => return Ok(None),
    }))
}

/// The object of a lamp's mesh that emits: the globe's envelope or the tube's lateral surface.
pub(crate) fn emitting_object(lamp: &Lamp) -> &'static str {
    match lamp {
        Lamp::Globe(_) => GLOBE_OBJECT,
        _ => TUBE_OBJECT,
    }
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
