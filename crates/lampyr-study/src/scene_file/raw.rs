//! The scene file as written: one struct a table, every key optional where the file may leave it
//! out, unknown keys refused. `docs/scene.md` documents each key, its unit and its default.

use serde::Deserialize;

use super::setup::{AnalysisOptions, OutputOptions, RadiosityOptions, ReceiverKind};

/// The whole file.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawScene {
    #[serde(default)]
    pub settings: RawSettings,
    #[serde(default)]
    pub surface: Vec<RawSurface>,
    #[serde(default)]
    pub point_source: Vec<RawPointSource>,
    #[serde(default)]
    pub receiver: Vec<RawReceiver>,
    #[serde(default)]
    pub analysis: AnalysisOptions,
    #[serde(default)]
    pub output: OutputOptions,
    pub room: Option<RawRoom>,
    pub radiosity: Option<RadiosityOptions>,
}

/// `[room]`: a box room seen from inside.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawRoom {
    pub size_m: [f64; 3],
    pub origin_m: Option<[f64; 3]>,
    pub ceiling_reflectance: Option<f64>,
    pub wall_reflectance: Option<f64>,
    pub floor_reflectance: Option<f64>,
    pub patch_size_m: Option<f64>,
    #[serde(default)]
    pub opening: Vec<RawOpening>,
}

/// `[[room.opening]]`: a rectangular hole in a side of the room.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawOpening {
    pub side: String,
    pub at_m: [f64; 2],
    pub size_m: [f64; 2],
}

/// `[settings]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSettings {
    #[serde(default)]
    pub seed: u64,
}

/// Length unit of a mesh file.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
pub(crate) enum RawUnit {
    #[serde(rename = "mm")]
    Millimetre,
    #[serde(rename = "cm")]
    Centimetre,
    #[serde(rename = "m")]
    Metre,
    #[serde(rename = "in")]
    Inch,
}

impl From<RawUnit> for lampyr::Unit {
    fn from(unit: RawUnit) -> lampyr::Unit {
        match unit {
            RawUnit::Millimetre => lampyr::Unit::Millimetre,
            RawUnit::Centimetre => lampyr::Unit::Centimetre,
            RawUnit::Metre => lampyr::Unit::Metre,
            RawUnit::Inch => lampyr::Unit::Inch,
        }
    }
}

/// Scale, then rotations about x, y and z (extrinsic, degrees), then a translation (m).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub(crate) struct RawTransform {
    pub scale: f64,
    pub rotate_deg: [f64; 3],
    pub translate_m: [f64; 3],
}

impl Default for RawTransform {
    fn default() -> Self {
        RawTransform { scale: 1.0, rotate_deg: [0.0; 3], translate_m: [0.0; 3] }
    }
}

/// Where a mesh comes from and how it is placed: the keys that surfaces and mesh receivers share.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Shape<'a> {
    /// A mesh file, relative to the scene's folder.
    pub mesh: Option<&'a str>,
    /// The mesh file's unit (default m).
    pub unit: Option<RawUnit>,
    pub generator: Option<&'a RawGenerator>,
    pub transform: Option<&'a RawTransform>,
    pub flip: bool,
}

/// `[[surface]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSurface {
    pub name: String,
    pub mesh: Option<String>,
    pub unit: Option<RawUnit>,
    pub generator: Option<RawGenerator>,
    pub transform: Option<RawTransform>,
    #[serde(default)]
    pub flip: bool,
    #[serde(default)]
    pub reflectance: f64,
    #[serde(default)]
    pub transmittance: f64,
    pub patch_size_m: Option<f64>,
    pub emit: Option<RawEmit>,
    pub emit_objects: Option<Vec<String>>,
    #[serde(default)]
    pub part: Vec<RawPart>,
}

/// `emit = { ... }`: exactly one key.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawEmit {
    pub flux_lm: Option<f64>,
    pub exitance_lm_m2: Option<f64>,
    pub luminance_cd_m2: Option<f64>,
    pub flux_w: Option<f64>,
    pub exitance_w_m2: Option<f64>,
    pub radiance_w_m2_sr: Option<f64>,
}

impl RawEmit {
    /// The keys given, with their values and whether they are radiometric.
    pub fn given(&self) -> Vec<(&'static str, f64, bool)> {
        [
            ("flux_lm", self.flux_lm, false),
            ("exitance_lm_m2", self.exitance_lm_m2, false),
            ("luminance_cd_m2", self.luminance_cd_m2, false),
            ("flux_w", self.flux_w, true),
            ("exitance_w_m2", self.exitance_w_m2, true),
            ("radiance_w_m2_sr", self.radiance_w_m2_sr, true),
        ]
        .into_iter()
        .filter_map(|(key, value, radiometric)| value.map(|v| (key, v, radiometric)))
        .collect()
    }
}

/// `[[surface.part]]`: material of one object of the mesh.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawPart {
    pub object: String,
    pub reflectance: Option<f64>,
    pub transmittance: Option<f64>,
}

/// What a generator makes.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub(crate) enum GeneratorKind {
    Spiral,
    UTube,
    Straight,
    Globe,
    Rectangle,
    Disk,
    Sphere,
    Box,
    Cylinder,
}

impl GeneratorKind {
    pub fn name(self) -> &'static str {
        match self {
            GeneratorKind::Spiral => "spiral",
            GeneratorKind::UTube => "u-tube",
            GeneratorKind::Straight => "straight",
            GeneratorKind::Globe => "globe",
            GeneratorKind::Rectangle => "rectangle",
            GeneratorKind::Disk => "disk",
            GeneratorKind::Sphere => "sphere",
            GeneratorKind::Box => "box",
            GeneratorKind::Cylinder => "cylinder",
        }
    }
}

/// Winding of a spiral lamp.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub(crate) enum RawWinding {
    Single,
    Double,
}

/// Where a U-tube lamp's limbs stand.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub(crate) enum RawLayout {
    Ring,
    Rows,
}

/// Which way a closed primitive faces.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub(crate) enum RawFacing {
    Outward,
    Inward,
}

/// `generator = { kind = ..., ... }`: the lamp options of the `lampyr lamp` command (lengths in mm)
/// and the primitives' (lengths in m). Which keys apply to which kind: [`RawGenerator::given`].
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawGenerator {
    pub kind: GeneratorKind,
    // Lamps.
    pub preset: Option<String>,
    pub tube_diameter_mm: Option<f64>,
    pub t_number: Option<f64>,
    pub coil_diameter_mm: Option<f64>,
    pub pitch_mm: Option<f64>,
    pub turns: Option<f64>,
    pub winding: Option<RawWinding>,
    pub leg_length_mm: Option<f64>,
    pub bend_radius_mm: Option<f64>,
    pub limbs: Option<usize>,
    pub limb_length_mm: Option<f64>,
    pub limb_spacing_mm: Option<f64>,
    pub layout: Option<RawLayout>,
    pub bridge_height_mm: Option<f64>,
    pub bridge_bend_radius_mm: Option<f64>,
    pub length_mm: Option<f64>,
    pub diameter_mm: Option<f64>,
    pub base: Option<bool>,
    pub base_diameter_mm: Option<f64>,
    pub base_gap_mm: Option<f64>,
    pub segments_around: Option<usize>,
    pub segments_along: Option<usize>,
    pub edge_length_mm: Option<f64>,
    // Primitives.
    pub width_m: Option<f64>,
    pub height_m: Option<f64>,
    pub nx: Option<usize>,
    pub ny: Option<usize>,
    pub radius_m: Option<f64>,
    pub rings: Option<usize>,
    pub segments: Option<usize>,
    pub subdivisions: Option<usize>,
    pub facing: Option<RawFacing>,
    pub size_m: Option<[f64; 3]>,
    pub cells: Option<[usize; 3]>,
    pub length_m: Option<f64>,
    pub capped: Option<bool>,
}

impl RawGenerator {
    /// Each key with whether it is given and the kinds it applies to.
    pub fn given(&self) -> Vec<(&'static str, bool, &'static [GeneratorKind])> {
        use GeneratorKind::*;
        const TUBES: &[GeneratorKind] = &[Spiral, UTube, Straight];
        const LAMPS: &[GeneratorKind] = &[Spiral, UTube, Straight, Globe];
        const BASED: &[GeneratorKind] = &[Spiral, UTube, Globe];
        vec![
            ("preset", self.preset.is_some(), &[Spiral, UTube, Straight]),
            ("tube_diameter_mm", self.tube_diameter_mm.is_some(), TUBES),
            ("t_number", self.t_number.is_some(), TUBES),
            ("coil_diameter_mm", self.coil_diameter_mm.is_some(), &[Spiral]),
            ("pitch_mm", self.pitch_mm.is_some(), &[Spiral]),
            ("turns", self.turns.is_some(), &[Spiral]),
            ("winding", self.winding.is_some(), &[Spiral]),
            ("leg_length_mm", self.leg_length_mm.is_some(), &[Spiral]),
            ("bend_radius_mm", self.bend_radius_mm.is_some(), &[Spiral]),
            ("limbs", self.limbs.is_some(), &[UTube]),
            ("limb_length_mm", self.limb_length_mm.is_some(), &[UTube]),
            ("limb_spacing_mm", self.limb_spacing_mm.is_some(), &[UTube]),
            ("layout", self.layout.is_some(), &[UTube]),
            ("bridge_height_mm", self.bridge_height_mm.is_some(), &[UTube]),
            ("bridge_bend_radius_mm", self.bridge_bend_radius_mm.is_some(), &[UTube]),
            ("length_mm", self.length_mm.is_some(), &[Straight]),
            ("diameter_mm", self.diameter_mm.is_some(), &[Globe]),
            ("base", self.base.is_some(), BASED),
            ("base_diameter_mm", self.base_diameter_mm.is_some(), BASED),
            ("base_gap_mm", self.base_gap_mm.is_some(), BASED),
            ("segments_around", self.segments_around.is_some(), LAMPS),
            ("segments_along", self.segments_along.is_some(), LAMPS),
            ("edge_length_mm", self.edge_length_mm.is_some(), LAMPS),
            ("width_m", self.width_m.is_some(), &[Rectangle]),
            ("height_m", self.height_m.is_some(), &[Rectangle]),
            ("nx", self.nx.is_some(), &[Rectangle]),
            ("ny", self.ny.is_some(), &[Rectangle]),
            ("radius_m", self.radius_m.is_some(), &[Disk, Sphere, Cylinder]),
            ("rings", self.rings.is_some(), &[Disk, Cylinder]),
            ("segments", self.segments.is_some(), &[Disk, Cylinder]),
            ("subdivisions", self.subdivisions.is_some(), &[Sphere]),
            ("facing", self.facing.is_some(), &[Sphere, Box]),
            ("size_m", self.size_m.is_some(), &[Box]),
            ("cells", self.cells.is_some(), &[Box]),
            ("length_m", self.length_m.is_some(), &[Cylinder]),
            ("capped", self.capped.is_some(), &[Cylinder]),
        ]
    }

    /// The lengths given in millimetres, by key.
    pub fn lengths_mm(&self) -> [(&'static str, Option<f64>); 13] {
        [
            ("tube_diameter_mm", self.tube_diameter_mm),
            ("coil_diameter_mm", self.coil_diameter_mm),
            ("pitch_mm", self.pitch_mm),
            ("leg_length_mm", self.leg_length_mm),
            ("bend_radius_mm", self.bend_radius_mm),
            ("limb_length_mm", self.limb_length_mm),
            ("limb_spacing_mm", self.limb_spacing_mm),
            ("bridge_height_mm", self.bridge_height_mm),
            ("bridge_bend_radius_mm", self.bridge_bend_radius_mm),
            ("length_mm", self.length_mm),
            ("diameter_mm", self.diameter_mm),
            ("base_diameter_mm", self.base_diameter_mm),
            ("edge_length_mm", self.edge_length_mm),
        ]
    }
}

/// `[[point_source]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawPointSource {
    pub name: String,
    pub position_m: [f64; 3],
    pub intensity_cd: Option<f64>,
    pub photometry: Option<String>,
    pub flux_lm: Option<f64>,
    #[serde(default)]
    pub rotate_deg: [f64; 3],
}

/// `[[receiver]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawReceiver {
    pub name: String,
    pub kind: ReceiverKind,
    pub centre_m: Option<[f64; 3]>,
    pub normal: Option<[f64; 3]>,
    pub u_axis: Option<[f64; 3]>,
    pub size_m: Option<[f64; 2]>,
    pub cells: Option<[usize; 2]>,
    pub spacing_m: Option<f64>,
    pub mesh: Option<String>,
    pub unit: Option<RawUnit>,
    pub generator: Option<RawGenerator>,
    pub transform: Option<RawTransform>,
    pub flip: Option<bool>,
    pub radius_m: Option<f64>,
    pub subdivisions: Option<usize>,
    pub occludes: Option<bool>,
}

impl RawSurface {
    pub fn shape(&self) -> Shape<'_> {
        Shape {
            mesh: self.mesh.as_deref(),
            unit: self.unit,
            generator: self.generator.as_ref(),
            transform: self.transform.as_ref(),
            flip: self.flip,
        }
    }
}

impl RawReceiver {
    pub fn shape(&self) -> Shape<'_> {
        Shape {
            mesh: self.mesh.as_deref(),
            unit: self.unit,
            generator: self.generator.as_ref(),
            transform: self.transform.as_ref(),
            flip: self.flip.unwrap_or(false),
        }
    }
}
