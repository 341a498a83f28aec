//! The scene file as written: one struct a table, every key optional where the file may leave it
//! out, unknown keys refused. `docs/scene.md` documents each key, its unit and its default.

use std::collections::BTreeMap;

use lampyr::lamp::{LampKind, LampOptions};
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
    #[serde(default)]
    pub luminaire_array: Vec<RawLuminaireArray>,
    #[serde(default)]
    pub observer: Vec<RawObserver>,
    #[serde(default)]
    pub ray_source: Vec<RawRaySource>,
}

/// `[[ray_source]]`: an IES TM-25 ray file as a light source.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawRaySource {
    pub name: String,
    pub file: String,
    #[serde(default)]
    pub position_m: [f64; 3],
    #[serde(default)]
    pub rotate_deg: [f64; 3],
    pub flux_lm: Option<f64>,
}

/// `[[observer]]`: an eye whose discomfort glare (UGR) is rated.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawObserver {
    pub name: String,
    pub position_m: [f64; 3],
    pub line_of_sight: [f64; 3],
    pub background_luminance_cd_m2: Option<f64>,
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
    /// The generator of a lamp kind.
    pub fn of_lamp(kind: LampKind) -> GeneratorKind {
        match kind {
            LampKind::Spiral => GeneratorKind::Spiral,
            LampKind::UTube => GeneratorKind::UTube,
            LampKind::Straight => GeneratorKind::Straight,
            LampKind::Globe => GeneratorKind::Globe,
        }
    }

    /// The lamp kind of a lamp generator, `None` for a primitive.
    pub fn lamp(self) -> Option<LampKind> {
        LampKind::ALL.into_iter().find(|&k| GeneratorKind::of_lamp(k) == self)
    }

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

/// Which way a closed primitive faces.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub(crate) enum RawFacing {
    Outward,
    Inward,
}

/// `generator = { kind = ..., ... }`: a lamp's options ([`LampOptions`], those of the `lampyr lamp`
/// command, lengths in mm) or a primitive's (lengths in m). Which keys apply to which kind:
/// [`RawGenerator::given`]; keys that are neither land in `unknown` and are refused by the checks.
#[derive(Debug, Deserialize)]
pub(crate) struct RawGenerator {
    pub kind: GeneratorKind,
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
    /// Lamps.
    #[serde(flatten)]
    pub lamp: LampOptions,
    /// Every other key.
    #[serde(flatten)]
    pub unknown: BTreeMap<String, toml::Value>,
}

impl RawGenerator {
    /// Each key with whether it is given and the kinds it applies to.
    pub fn given(&self) -> Vec<(&'static str, bool, Vec<GeneratorKind>)> {
        use GeneratorKind::*;
        let mut keys: Vec<(&'static str, bool, Vec<GeneratorKind>)> = self
            .lamp
            .given()
            .into_iter()
            .map(|(key, given, kinds)| (key, given, kinds.iter().map(|&k| GeneratorKind::of_lamp(k)).collect()))
            .collect();
        let primitives: [(&'static str, bool, &[GeneratorKind]); 13] = [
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
        ];
        keys.extend(primitives.into_iter().map(|(key, given, kinds)| (key, given, kinds.to_vec())));
        keys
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
    pub quantity: Option<String>,
    pub facing: Option<[f64; 3]>,
    pub requirement: Option<RawRequirement>,
}

/// A receiver's `requirement = { ... }`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawRequirement {
    pub maintained_lx: Option<f64>,
    pub maintained_w_m2: Option<f64>,
    pub uniformity: Option<f64>,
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

/// `[[luminaire_array]]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawLuminaireArray {
    pub name: String,
    /// A photometric file (.ies, .ldt, .TM25RAY), each copy a point source.
    pub photometry: Option<String>,
    /// Rescales each copy's distribution to this flux, lm (with `photometry`).
    pub flux_lm: Option<f64>,
    /// The name of a `[[surface]]` that emits, each copy a lamp mesh.
    pub surface: Option<String>,
    pub rows: usize,
    pub columns: usize,
    /// Between columns (along x) and between rows (along y), m.
    pub spacing_m: [f64; 2],
    pub centre_m: Option<[f64; 2]>,
    pub mounting_height_m: f64,
    #[serde(default)]
    pub rotate_deg: [f64; 3],
}
