//! `lampyr lamp KIND -o FILE`: writes a parametric lamp (spiral, u-tube, straight, globe) as a
//! mesh in metres. Lengths on the command line are in millimetres.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use lampyr::lamp::{check, Lamp, LampKind, LampOptions, LampSpec, LimbLayout, Winding};

#[derive(clap::Args)]
pub struct Args {
    /// The kind of lamp: spiral, u-tube, straight or globe.
    #[arg(value_parser = kind_parser())]
    pub kind: LampKind,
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
    #[arg(long, value_parser = layout_parser())]
    pub layout: Option<LimbLayout>,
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

/// The lamp kinds by their names.
fn kind_parser() -> impl clap::builder::TypedValueParser<Value = LampKind> {
    use clap::builder::TypedValueParser;
    clap::builder::PossibleValuesParser::new(LampKind::ALL.map(LampKind::name)).try_map(|s| s.parse::<LampKind>())
}

/// The limb layouts by their names.
fn layout_parser() -> impl clap::builder::TypedValueParser<Value = LimbLayout> {
    use clap::builder::TypedValueParser;
    clap::builder::PossibleValuesParser::new([LimbLayout::Ring.name(), LimbLayout::Rows.name()])
        .try_map(LimbLayout::try_from)
}

/// The option of the command line that sets a key of [`LampOptions`].
fn flag(key: &str) -> String {
    match key {
        "winding" => "--single or --double".into(),
        "base" => "--no-base".into(),
        key => format!("--{}", key.replace('_', "-")),
    }
}

impl Args {
    /// The lamp's specification: the options given, as the engine names them.
    fn spec(&self) -> LampSpec {
        let winding = match (self.single, self.double) {
            (true, _) => Some(Winding::Single),
            (_, true) => Some(Winding::Double),
            _ => None,
        };
        let options = LampOptions {
            preset: self.preset.clone(),
            tube_diameter_mm: self.tube_diameter_mm,
            t_number: self.t_number,
            coil_diameter_mm: self.coil_diameter_mm,
            pitch_mm: self.pitch_mm,
            turns: self.turns,
            winding,
            leg_length_mm: self.leg_length_mm,
            bend_radius_mm: self.bend_radius_mm,
            limbs: self.limbs,
            limb_length_mm: self.limb_length_mm,
            limb_spacing_mm: self.limb_spacing_mm,
            layout: self.layout,
            bridge_height_mm: self.bridge_height_mm,
            bridge_bend_radius_mm: self.bridge_bend_radius_mm,
            length_mm: self.length_mm,
            diameter_mm: self.diameter_mm,
            base: self.no_base.then_some(false),
            base_diameter_mm: self.base_diameter_mm,
            base_gap_mm: self.base_gap_mm,
            segments_around: self.segments_around,
            segments_along: self.segments_along,
            edge_length_mm: self.edge_length_mm,
        };
        LampSpec { kind: self.kind, options }
    }

    /// The lamp the options describe; an option that does not apply is named as it is written here.
    fn lamp(&self) -> Result<Lamp> {
        let spec = self.spec();
        if let Some((key, kinds)) = spec.options.misapplied(spec.kind) {
            let names: Vec<&str> = kinds.iter().map(|k| k.name()).collect();
            bail!("{} does not apply to a {} lamp (only to {})", flag(key), spec.kind, names.join(", "));
        }
        Ok(spec.lamp()?)
    }
}

pub fn run(args: Args) -> Result<()> {
    let lamp = args.lamp()?;
    super::check_output_file(&args.output)?;
    let mesh = lamp.mesh()?;
    lampyr::io::save_mesh(&args.output, &mesh).with_context(|| format!("cannot write {}", args.output.display()))?;
    let emitter = lamp.emitting_object();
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
