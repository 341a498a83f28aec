//! `lampyr lamp KIND -o FILE`: writes a parametric lamp (spiral, u-tube, straight, globe) as a
//! mesh in metres. Lengths on the command line are in millimetres.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use lampyr::lamp::{
    check, t_number_diameter, Base, GlobeLamp, Lamp, LimbLayout, Resolution, SpiralCfl, StraightTube, UTubeCfl, Winding,
};

/// The kind of lamp.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A spiral compact fluorescent lamp (single or double helix).
    Spiral,
    /// A U-tube compact fluorescent lamp, 1U to 4U.
    UTube,
    /// A straight tube (T5, T8).
    Straight,
    /// A globe (a sphere, the convex control case).
    Globe,
}

impl Kind {
    fn name(self) -> &'static str {
        match self {
            Kind::Spiral => "spiral",
            Kind::UTube => "u-tube",
            Kind::Straight => "straight",
            Kind::Globe => "globe",
        }
    }
}

/// How the limbs of a U-tube lamp stand.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// Evenly on a circle.
    Ring,
    /// In two rows.
    Rows,
}

#[derive(clap::Args)]
pub struct Args {
    /// The kind of lamp: spiral, u-tube, straight or globe.
    #[arg(value_enum)]
    pub kind: Kind,
    /// The mesh file to write: .obj, .ply, .stl or .3ds (coordinates in metres).
    #[arg(long, short = 'o')]
    pub output: PathBuf,
    /// Start from a preset: spiral 15W, 20W, 23W (default 23W); u-tube 1U-11W, 2U-11W, 3U-15W
    /// (default), 3U-20W; straight T5-14W, T5-28W, T8-18W, T8-36W (default), T8-58W.
    #[arg(long)]
    pub preset: Option<String>,

    /// Outer diameter of the tube, mm (spiral, u-tube, straight).
    #[arg(long)]
    pub tube_diameter_mm: Option<f64>,
    /// Tube diameter as a T-number, in eighths of an inch (T5 = 15.875 mm, T8 = 25.4 mm).
    #[arg(long, conflicts_with = "tube_diameter_mm")]
    pub t_number: Option<f64>,

    /// Diameter of the helix of the tube's centre-line, mm (spiral).
    #[arg(long)]
    pub coil_diameter_mm: Option<f64>,
    /// Rise of a strand over one turn, mm (spiral).
    #[arg(long)]
    pub pitch_mm: Option<f64>,
    /// Turns of the rising strand (spiral).
    #[arg(long)]
    pub turns: Option<f64>,
    /// Two interleaved strands joined at the top, both ends at the base (spiral; the default).
    #[arg(long, conflicts_with = "single")]
    pub double: bool,
    /// One strand, its upper end capped (spiral).
    #[arg(long)]
    pub single: bool,
    /// Length of the straight legs above the base, mm (spiral).
    #[arg(long)]
    pub leg_length_mm: Option<f64>,
    /// Centre-line radius of the bends from the legs into the helix, mm (spiral).
    #[arg(long)]
    pub bend_radius_mm: Option<f64>,

    /// Number of straight limbs: 2, 4, 6 or 8 (u-tube: 1U to 4U).
    #[arg(long)]
    pub limbs: Option<usize>,
    /// Height of the limbs' straight part above the base, mm (u-tube).
    #[arg(long)]
    pub limb_length_mm: Option<f64>,
    /// Distance between neighbouring limbs' centre-lines, mm (u-tube).
    #[arg(long)]
    pub limb_spacing_mm: Option<f64>,
    /// Where the limbs stand: ring or rows (u-tube).
    #[arg(long, value_enum)]
    pub layout: Option<Layout>,
    /// Height of the bridges' centre-line above the base, mm (u-tube).
    #[arg(long)]
    pub bridge_height_mm: Option<f64>,
    /// Centre-line radius of the bends into the bridges, mm (u-tube).
    #[arg(long)]
    pub bridge_bend_radius_mm: Option<f64>,

    /// Length of the tube from cap to cap, mm (straight).
    #[arg(long)]
    pub length_mm: Option<f64>,
    /// Diameter of the globe, mm (globe).
    #[arg(long)]
    pub diameter_mm: Option<f64>,

    /// Leave out the housing and screw cap (spiral, u-tube, globe).
    #[arg(long)]
    pub no_base: bool,
    /// Diameter of the housing's top face, mm (fitted to the lamp when not given). A preset
    /// without a base (the two-pin 1U-11W) gets one when this or --base-gap-mm is given.
    #[arg(long)]
    pub base_diameter_mm: Option<f64>,
    /// Gap between the tube's ends and the housing, mm (default 1).
    #[arg(long)]
    pub base_gap_mm: Option<f64>,

    /// Quadrilaterals around the tube (for a globe, about the edges around its equator).
    #[arg(long)]
    pub segments_around: Option<usize>,
    /// About this many steps along the whole tube (for a globe, the icosahedron's subdivisions);
    /// by default the cells are as long as they are wide.
    #[arg(long, conflicts_with = "edge_length_mm")]
    pub segments_along: Option<usize>,
    /// Steps of about this length along the tube, mm.
    #[arg(long)]
    pub edge_length_mm: Option<f64>,

    /// Print the summary as one JSON object.
    #[arg(long)]
    pub json: bool,
}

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

impl Args {
    /// Refuses options that do not apply to the kind asked for.
    fn check_options_apply(&self) -> Result<()> {
        use Kind::*;
        let options: [(&str, bool, &[Kind]); 18] = [
            ("--tube-diameter-mm", self.tube_diameter_mm.is_some(), &[Spiral, UTube, Straight]),
            ("--t-number", self.t_number.is_some(), &[Spiral, UTube, Straight]),
            ("--coil-diameter-mm", self.coil_diameter_mm.is_some(), &[Spiral]),
            ("--pitch-mm", self.pitch_mm.is_some(), &[Spiral]),
            ("--turns", self.turns.is_some(), &[Spiral]),
            ("--double", self.double, &[Spiral]),
            ("--single", self.single, &[Spiral]),
            ("--leg-length-mm", self.leg_length_mm.is_some(), &[Spiral]),
            ("--bend-radius-mm", self.bend_radius_mm.is_some(), &[Spiral]),
            ("--limbs", self.limbs.is_some(), &[UTube]),
            ("--limb-length-mm", self.limb_length_mm.is_some(), &[UTube]),
            ("--limb-spacing-mm", self.limb_spacing_mm.is_some(), &[UTube]),
            ("--layout", self.layout.is_some(), &[UTube]),
            ("--bridge-height-mm", self.bridge_height_mm.is_some(), &[UTube]),
            ("--bridge-bend-radius-mm", self.bridge_bend_radius_mm.is_some(), &[UTube]),
            ("--length-mm", self.length_mm.is_some(), &[Straight]),
            ("--diameter-mm", self.diameter_mm.is_some(), &[Globe]),
            (
                "--no-base, --base-diameter-mm or --base-gap-mm",
                self.no_base || self.base_diameter_mm.is_some() || self.base_gap_mm.is_some(),
                &[Spiral, UTube, Globe],
            ),
        ];
        for (name, given, kinds) in options {
            if given && !kinds.contains(&self.kind) {
                let names: Vec<&str> = kinds.iter().map(|k| k.name()).collect();
                bail!("{name} does not apply to a {} lamp (only to {})", self.kind.name(), names.join(", "));
            }
        }
        Ok(())
    }

    fn resolution(&self, resolution: Resolution) -> Resolution {
        resolution.with_options(self.segments_around, self.segments_along, metres(self.edge_length_mm))
    }

    /// The preset's base with the base options applied; a preset without one (a two-pin lamp)
    /// gets the default base only when a base option asks for it.
    fn base(&self, base: Option<Base>) -> Option<Base> {
        if self.no_base {
            return None;
        }
        let asked = self.base_diameter_mm.is_some() || self.base_gap_mm.is_some();
        let mut base = match base {
            Some(base) => base,
            None if asked => Base::default(),
            None => return None,
        };
        if let Some(d) = metres(self.base_diameter_mm) {
            base.top_diameter = Some(d);
        }
        set(&mut base.gap, metres(self.base_gap_mm));
        Some(base)
    }

    fn tube_diameter(&self) -> Option<f64> {
        metres(self.tube_diameter_mm).or(self.t_number.map(t_number_diameter))
    }

    /// The lamp the options describe: the preset (or the kind's default), with each option given
    /// replacing its parameter.
    fn lamp(&self) -> Result<Lamp> {
        self.check_options_apply()?;
        let preset = self.preset.as_deref();
        Ok(match self.kind {
            Kind::Spiral => {
                let mut l = preset.map(SpiralCfl::preset).transpose()?.unwrap_or_default();
                set(&mut l.tube_diameter, self.tube_diameter());
                set(&mut l.coil_diameter, metres(self.coil_diameter_mm));
                set(&mut l.pitch, metres(self.pitch_mm));
                set(&mut l.turns, self.turns);
                if self.single {
                    l.winding = Winding::Single;
                }
                if self.double {
                    l.winding = Winding::Double;
                }
                set(&mut l.leg_length, metres(self.leg_length_mm));
                set(&mut l.bend_radius, metres(self.bend_radius_mm));
                l.base = self.base(l.base);
                l.resolution = self.resolution(l.resolution);
                Lamp::Spiral(l)
            }
            Kind::UTube => {
                let mut l = preset.map(UTubeCfl::preset).transpose()?.unwrap_or_default();
                set(&mut l.tube_diameter, self.tube_diameter());
                set(&mut l.limbs, self.limbs);
                set(&mut l.limb_length, metres(self.limb_length_mm));
                set(&mut l.limb_spacing, metres(self.limb_spacing_mm));
                if let Some(layout) = self.layout {
                    l.layout = match layout {
                        Layout::Ring => LimbLayout::Ring,
                        Layout::Rows => LimbLayout::Rows,
                    };
                }
                set(&mut l.bridge_height, metres(self.bridge_height_mm));
                set(&mut l.bridge_bend_radius, metres(self.bridge_bend_radius_mm));
                l.base = self.base(l.base);
                l.resolution = self.resolution(l.resolution);
                Lamp::UTube(l)
            }
            Kind::Straight => {
                let mut l = preset.map(StraightTube::preset).transpose()?.unwrap_or_default();
                set(&mut l.tube_diameter, self.tube_diameter());
                set(&mut l.length, metres(self.length_mm));
                l.resolution = self.resolution(l.resolution);
                Lamp::Straight(l)
            }
            Kind::Globe => {
                if let Some(p) = preset {
                    bail!("the globe has no presets (got --preset {p}); give --diameter-mm");
                }
                let mut l = GlobeLamp::default();
                set(&mut l.diameter, metres(self.diameter_mm));
                l.base = self.base(l.base);
                l.resolution = self.resolution(l.resolution);
                Lamp::Globe(l)
            }
        })
    }
}

pub fn run(args: Args) -> Result<()> {
    let lamp = args.lamp()?;
    super::check_output_file(&args.output)?;
    let mesh = lamp.mesh()?;
    lampyr::io::save_mesh(&args.output, &mesh).with_context(|| format!("cannot write {}", args.output.display()))?;
    let emitter = if matches!(lamp, Lamp::Globe(_)) { lampyr::lamp::GLOBE_OBJECT } else { lampyr::lamp::TUBE_OBJECT };
    let emitter_area = check::object_area(&mesh, emitter).unwrap_or(0.0);
    let size = mesh.bounds().extent();
    if args.json {
        let objects: Vec<&str> = mesh.objects.iter().map(|o| o.name.as_str()).collect();
        let materials: Vec<&str> = mesh.materials.iter().map(|m| m.name.as_str()).collect();
        let out = serde_json::json!({
            "file": args.output,
            "kind": lamp.kind(),
            "preset": args.preset,
            "triangles": mesh.len(),
            "vertices": mesh.vertices.len(),
            "emitter_object": emitter,
            "emitter_area_m2": emitter_area,
            "emitter_area_exact_m2": lamp.emitter_area_m2(),
            "nominal_flux_lm": lamp.nominal_flux_lm(),
            "size_m": size.to_array(),
            "objects": objects,
            "materials": materials,
        });
        crate::outln!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    let preset = args.preset.as_deref().map(|p| format!(" {p}")).unwrap_or_default();
    crate::outln!(
        "{}: {}{preset}, {} triangles, {emitter} area {:.6} m² (exact shape {:.6} m²), size {:.4} × {:.4} × {:.4} m",
        args.output.display(),
        lamp.kind(),
        mesh.len(),
        emitter_area,
        lamp.emitter_area_m2(),
        size.x,
        size.y,
        size.z
    );
    Ok(())
}
