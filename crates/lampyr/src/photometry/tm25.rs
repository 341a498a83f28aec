//! IES TM-25 ray files: a light source's near field as rays, each with a start point, a direction
//! and a flux, in the binary format of IES TM-25-13, which ANSI/IES TM-25-20 keeps (a 2020 file
//! reads as a 2013 one; the version field is written as 2013, the only one the public readers take).
//!
//! # Layout (little-endian; the section numbers are the standard's)
//!
//! | bytes | section | content |
//! |---|---|---|
//! | 0–255 | 4.7.1 file header | `TM25`; i32 version; i32 creation method (0 simulation, 1 measurement); f32 luminous flux Φv (lm) and radiant flux Φ (W), NaN where unknown; u64 number of rays; 28 ASCII bytes of creation date and time (ISO 8601); i32 ray start position; i32 spectral data identifier (0 none … 4 per-ray table index); f32 single, minimum and maximum wavelength (nm); i32 number of spectral tables, of additional ray data items and the size of the additional text block (bytes); 168 reserved bytes |
//! | 256–287 | 4.7.2 known data flags | eight i32 flags, 0 or 1: position and direction (always 1), radiant flux, wavelength, luminous flux, Stokes parameters, tristimulus X and Z, spectrum index |
//! | 288–36,287 | 4.7.3 description | nine UTF-32 strings of 1,000 code points each, NUL padded ([`DESCRIPTION_FIELDS`]) |
//! | | 4.7.4 spectral tables | each: i32 count n, then n pairs (f32 λ nm, f32 weight); the block padded with zeros to a multiple of 32 bytes |
//! | | 4.7.5 additional item names | 512 bytes (128 UTF-32 code points) each |
//! | | 4.7.6 additional text | UTF-32, of the size the header gives |
//! | | 4.8 ray data | per ray, 4 bytes an item: x y z (mm), kx ky kz, then the items the flags announce, in the order of [`STANDARD_ITEMS`], then the additional items |
//!
//! The reader checks the fields the standard constrains (the file type, the version, the flags and
//! their rules, the counts, the spectral tables, the text's encoding, every ray's start,
//! direction and fluxes) and the file's length against the rays the header announces before it
//! allocates anything for them, so a bad or truncated file costs about twice its size in memory
//! at most (its bytes and its rays); every error names the file, the byte offset and the field.
//! A file read and written back gives the same bytes, but for text after the first NUL of a
//! description field or an item name (which the standard pads with NULs).

use std::f64::consts::PI;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::geometry::{Aabb, DVec3};
use crate::photometry::{angles, IntensityDistribution, Symmetry};
use crate::{Error, Result};

/// The file type, 4.7.1.1.
pub const MAGIC: &[u8; 4] = b"TM25";
/// The version lampyr writes, 4.7.1.2.
pub const VERSION: i32 = 2013;
/// The versions the reader takes.
pub const READ_VERSIONS: [i32; 2] = [2013, 2020];
/// Code points of each description string, 4.7.3.
pub const DESCRIPTION_CHARS: usize = 1000;
/// Code points of each additional item's name, 4.7.5.
pub const ITEM_NAME_CHARS: usize = 128;
/// Bytes of the creation date and time, 4.7.1.7.
pub const DATE_BYTES: usize = 28;
/// Bytes before the spectral tables: the file header, the flags and the description.
pub const FIXED_HEADER_BYTES: usize = 256 + 32 + 9 * 4 * DESCRIPTION_CHARS;
/// Creation method 4.7.1.3: a simulation.
pub const CREATED_BY_SIMULATION: i32 = 0;

/// The nine description fields of 4.7.3, in file order.
pub const DESCRIPTION_FIELDS: [&str; 9] = [
    "name of the light source",
    "manufacturer of the light source",
    "creator of the optical light source model",
    "creator of the ray file",
    "measurement equipment or simulation software",
    "camera",
    "light source operation",
    "additional information",
    "data reference to the light source geometry",
];

/// The standard ray data items of 4.8, in file order, with the flag (index into
/// [`KnownData::flags`], `None` for the six always present) that announces each.
pub const STANDARD_ITEMS: [(&str, Option<usize>); 18] = [
    ("x", None),
    ("y", None),
    ("z", None),
    ("kx", None),
    ("ky", None),
    ("kz", None),
    ("radiant_flux", Some(0)),
    ("wavelength", Some(1)),
    ("luminous_flux", Some(2)),
    ("stokes_s1", Some(3)),
    ("stokes_s2", Some(3)),
    ("stokes_s3", Some(3)),
    ("ellipse_x", Some(3)),
    ("ellipse_y", Some(3)),
    ("ellipse_z", Some(3)),
    ("tristimulus_x", Some(4)),
    ("tristimulus_z", Some(4)),
    ("spectrum_index", Some(5)),
];

/// The known data flags of 4.7.2 beyond position and direction, which are always present.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct KnownData {
    /// 4.7.2.3: each ray carries its radiant flux, W.
    pub radiant_flux: bool,
    /// 4.7.2.4: each ray carries its wavelength, nm.
    pub wavelength: bool,
    /// 4.7.2.5: each ray carries its luminous flux (tristimulus Y), lm.
    pub luminous_flux: bool,
    /// 4.7.2.6: Stokes parameters S1, S2, S3 and the polarisation ellipse's axis.
    pub stokes: bool,
    /// 4.7.2.7: tristimulus X and Z.
    pub tristimulus: bool,
    /// 4.7.2.8: an index (1-based) into the spectral tables.
    pub spectrum_index: bool,
}

impl KnownData {
    /// The six flags in file order.
    pub fn flags(&self) -> [bool; 6] {
        [self.radiant_flux, self.wavelength, self.luminous_flux, self.stokes, self.tristimulus, self.spectrum_index]
    }

    fn from_flags(f: [bool; 6]) -> Self {
        KnownData {
            radiant_flux: f[0],
            wavelength: f[1],
            luminous_flux: f[2],
            stokes: f[3],
            tristimulus: f[4],
            spectrum_index: f[5],
        }
    }
}

/// Everything of a ray file but its rays.
#[derive(Clone, Debug)]
pub struct RayFileHeader {
    /// 4.7.1.2.
    pub version: i32,
    /// 4.7.1.3: 0 simulation, 1 measurement.
    pub creation_method: i32,
    /// 4.7.1.4: total luminous flux, lm (NaN: unknown).
    pub luminous_flux: f32,
    /// 4.7.1.5: total radiant flux, W (NaN: unknown).
    pub radiant_flux: f32,
    /// 4.7.1.7: creation date and time, ISO 8601, at most 28 ISO 8859-1 characters.
    pub created: String,
    /// 4.7.1.8: ray start position.
    pub start_position: i32,
    /// 4.7.1.9: 0 no spectrum, 1 one wavelength, 2 a wavelength per ray, 3 one spectral table,
    /// 4 a table per ray.
    pub spectral_data: i32,
    /// 4.7.1.10–12: the single, minimum and maximum wavelength, nm (NaN: unused).
    pub single_wavelength: f32,
    pub min_wavelength: f32,
    pub max_wavelength: f32,
    /// 4.7.2.
    pub known: KnownData,
    /// 4.7.3, in the order of [`DESCRIPTION_FIELDS`].
    pub description: [String; 9],
    /// 4.7.4: each table's (λ nm, weight) pairs.
    pub spectral_tables: Vec<Vec<[f32; 2]>>,
    /// 4.7.5: the additional items' names.
    pub additional_items: Vec<String>,
    /// 4.7.6, whole: the NULs that pad it included.
    pub additional_text: String,
}

impl RayFileHeader {
    /// The names of the ray data items, in file order.
    pub fn items(&self) -> Vec<String> {
        let flags = self.known.flags();
        STANDARD_ITEMS
            .iter()
            .filter(|(_, flag)| flag.map_or(true, |f| flags[f]))
            .map(|(name, _)| name.to_string())
            .chain(self.additional_items.iter().cloned())
            .collect()
    }

    /// Bytes of the blocks after the description (spectral tables with their padding, item names,
    /// text), and so the offset of the first ray is [`FIXED_HEADER_BYTES`] plus this.
    fn variable_bytes(&self) -> usize {
        let tables: usize = self.spectral_tables.iter().map(|t| 4 + 8 * t.len()).sum();
        tables.next_multiple_of(32) + 512 * self.additional_items.len() + 4 * self.additional_text.chars().count()
    }
}

/// A ray file: its header and its rays, each [`RaySet::items`] 4-byte words as the file holds
/// them (positions in mm), so that what is read is written back bit for bit.
#[derive(Clone, Debug)]
pub struct RaySet {
    pub header: RayFileHeader,
    items: usize,
    data: Vec<f32>,
}

/// Rays with a luminous flux each, for [`RaySet::luminous`]: start points in m, directions (made
/// unit when written), fluxes in lm.
pub struct LuminousRays<'a> {
    pub origins: &'a [DVec3],
    pub directions: &'a [DVec3],
    pub flux: &'a [f64],
}

/// Refuses start points that single precision (as TM-25 stores them, in mm) cannot tell apart: a
/// lamp far from the origin compared with its size, such as one placed in projected coordinates,
/// whose rays would all start from a few grid points. Ray files describe a source in its own
/// frame; the lamp belongs near the origin.
fn single_precision_keeps(origins: &[DVec3]) -> Result<()> {
    let bounds = Aabb::from_points(origins.iter().copied().filter(|p| p.is_finite()));
    if bounds.is_empty() {
        return Ok(());
    }
    let reach = bounds.min.abs().max(bounds.max.abs()).max_element();
    let size = (bounds.max - bounds.min).max_element();
    // One f32 step at the farthest start point, against a thousandth of the source's size (of
    // 1 cm at least: a point source 80 m off still passes).
    let step = reach * f64::from(f32::EPSILON);
    if step > 1e-3 * size.max(0.01) {
        return Err(Error::InvalidParameter(format!(
            "ray file: the rays start up to {reach:.6} m from the origin, where the file's single-precision \
             millimetres are {:.3} mm apart, against a source {:.3} mm across; write the lamp about the origin",
            step * 1000.0,
            size * 1000.0
        )));
    }
    Ok(())
}

impl RaySet {
    /// A simulated, photometric ray file (luminous flux per ray, no spectrum) of `rays`, with the
    /// description `description` (see [`DESCRIPTION_FIELDS`]) and the creation time `created`.
    pub fn luminous(rays: LuminousRays<'_>, description: [String; 9], created: String) -> Result<Self> {
        let n = rays.origins.len();
        if rays.directions.len() != n || rays.flux.len() != n {
            return Err(Error::InvalidParameter(format!(
                "ray file: {n} start points, {} directions and {} fluxes",
                rays.directions.len(),
                rays.flux.len()
            )));
        }
        single_precision_keeps(rays.origins)?;
        let mut data = Vec::with_capacity(7 * n);
        let mut total = 0.0;
        for i in 0..n {
            let (p, k, flux) = (rays.origins[i], rays.directions[i].normalize_or_zero(), rays.flux[i]);
            if !(p.is_finite() && k != DVec3::ZERO && k.is_finite() && flux.is_finite() && flux >= 0.0) {
                return Err(Error::InvalidParameter(format!(
                    "ray file: ray {i} has start {p}, direction {} and flux {flux}: positions must be finite, \
                     directions non-zero and fluxes finite and not negative",
                    rays.directions[i]
                )));
            }
            let p = p * 1000.0;
            data.extend([p.x, p.y, p.z, k.x, k.y, k.z, flux].map(|v| v as f32));
            total += flux;
        }
        let header = RayFileHeader {
            version: VERSION,
            creation_method: CREATED_BY_SIMULATION,
            luminous_flux: total as f32,
            radiant_flux: f32::NAN,
            created,
            start_position: 0,
            spectral_data: 0,
            single_wavelength: f32::NAN,
            min_wavelength: f32::NAN,
            max_wavelength: f32::NAN,
            known: KnownData { luminous_flux: true, ..Default::default() },
            description,
            spectral_tables: Vec::new(),
            additional_items: Vec::new(),
            additional_text: String::new(),
        };
        Ok(RaySet { header, items: 7, data })
    }

    /// Number of rays.
    pub fn len(&self) -> usize {
        self.data.len() / self.items
    }

    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// Items (4-byte words) per ray.
    pub fn items(&self) -> usize {
        self.items
    }

    /// Every ray's items, row after row, as the file holds them (a spectrum index is an integer
    /// read through its bits).
    pub fn data(&self) -> &[f32] {
        &self.data
    }

    /// Ray `i`'s items.
    pub fn ray(&self, i: usize) -> &[f32] {
        &self.data[i * self.items..(i + 1) * self.items]
    }

    /// The column of the flux the rays carry: the luminous flux where they carry one, else the
    /// radiant flux; and whether it is luminous.
    pub fn flux_column(&self) -> (usize, bool) {
        // x y z kx ky kz, then the radiant flux when flagged, then the wavelength when flagged.
        let k = &self.header.known;
        if k.luminous_flux {
            (6 + usize::from(k.radiant_flux) + usize::from(k.wavelength), true)
        } else {
            (6, false)
        }
    }

    /// Ray `i`'s start point in m.
    pub fn origin(&self, i: usize) -> DVec3 {
        let r = self.ray(i);
        DVec3::new(r[0] as f64, r[1] as f64, r[2] as f64) / 1000.0
    }

    /// Ray `i`'s unit direction.
    pub fn direction(&self, i: usize) -> DVec3 {
        let r = self.ray(i);
        DVec3::new(r[3] as f64, r[4] as f64, r[5] as f64).normalize_or_zero()
    }

    /// Ray `i`'s flux (lm, or W for a radiometric file: see [`RaySet::flux_column`]).
    pub fn flux(&self, i: usize) -> f64 {
        self.ray(i)[self.flux_column().0] as f64
    }

    /// The sum of the rays' fluxes.
    pub fn total_flux(&self) -> f64 {
        let (column, _) = self.flux_column();
        self.data.chunks_exact(self.items).map(|r| r[column] as f64).sum()
    }

    /// The source's total flux: the header's (4.7.1.4 luminous or 4.7.1.5 radiant, as
    /// [`RaySet::flux_column`]) where it gives one above zero, else the rays' sum. Writers differ:
    /// some make the rays sum to the total, others give each ray a relative weight (1) and the
    /// total in the header.
    pub fn source_flux(&self) -> f64 {
        let h = &self.header;
        let header = if self.flux_column().1 { h.luminous_flux } else { h.radiant_flux } as f64;
        if header > 0.0 && header.is_finite() {
            header
        } else {
            self.total_flux()
        }
    }

    /// The file's bytes.
    pub fn to_bytes(&self) -> Result<Vec<u8>> {
        let mut bytes = Vec::with_capacity(FIXED_HEADER_BYTES + self.header.variable_bytes() + 4 * self.data.len());
        self.write_to(&mut bytes).map_err(|e| Error::InvalidParameter(format!("ray file: {e}")))?;
        Ok(bytes)
    }

    /// Writes the file to `path` atomically (never half-written).
    pub fn write(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        self.check_for_writing().map_err(|m| Error::InvalidParameter(format!("{}: {m}", path.display())))?;
        crate::io::atomic::write_atomically_with(path, |w| self.write_to(w))
    }

    /// What the writer cannot write, said.
    fn check_for_writing(&self) -> std::result::Result<(), String> {
        let h = &self.header;
        if h.created.chars().count() > DATE_BYTES || h.created.chars().any(|c| c as u32 > 0xFF || c == '\0') {
            return Err(format!("4.7.1.7: the creation date {:?} must be at most 28 ISO 8859-1 characters", h.created));
        }
        for (field, text) in DESCRIPTION_FIELDS.iter().zip(&h.description) {
            if text.chars().count() > DESCRIPTION_CHARS || text.contains('\0') {
                return Err(format!("4.7.3: the {field} must be at most {DESCRIPTION_CHARS} characters, without NUL"));
            }
        }
        if let Some(name) = h.additional_items.iter().find(|n| n.chars().count() > ITEM_NAME_CHARS || n.is_empty()) {
            return Err(format!(
                "4.7.5: the additional item name {name:?} must have 1 to {ITEM_NAME_CHARS} characters"
            ));
        }
        let items = h.items().len();
        if items != self.items || self.data.len() % items != 0 {
            return Err(format!("the header announces {items} items a ray, the rays have {}", self.items));
        }
        Ok(())
    }

    fn write_to(&self, w: &mut impl Write) -> std::io::Result<()> {
        self.check_for_writing().map_err(std::io::Error::other)?;
        let h = &self.header;
        let i32s = |w: &mut dyn Write, v: &[i32]| v.iter().try_for_each(|v| w.write_all(&v.to_le_bytes()));
        let f32s = |w: &mut dyn Write, v: &[f32]| v.iter().try_for_each(|v| w.write_all(&v.to_le_bytes()));
        let utf32 = |w: &mut dyn Write, text: &str, chars: usize| -> std::io::Result<()> {
            let mut n = 0;
            for c in text.chars() {
                w.write_all(&(c as u32).to_le_bytes())?;
                n += 1;
            }
            w.write_all(&vec![0; 4 * (chars - n)])
        };
        // 4.7.1
        w.write_all(MAGIC)?;
        i32s(w, &[h.version, h.creation_method])?;
        f32s(w, &[h.luminous_flux, h.radiant_flux])?;
        w.write_all(&(self.len() as u64).to_le_bytes())?;
        let date: Vec<u8> = h.created.chars().map(|c| c as u8).collect();
        w.write_all(&date)?;
        w.write_all(&[0; DATE_BYTES][date.len()..])?;
        i32s(w, &[h.start_position, h.spectral_data])?;
        f32s(w, &[h.single_wavelength, h.min_wavelength, h.max_wavelength])?;
        let text_bytes = 4 * h.additional_text.chars().count();
        i32s(w, &[h.spectral_tables.len() as i32, h.additional_items.len() as i32, text_bytes as i32])?;
        w.write_all(&[0; 168])?;
        // 4.7.2
        let flags = h.known.flags().map(i32::from);
        i32s(w, &[1, 1])?;
        i32s(w, &flags)?;
        // 4.7.3
        for text in &h.description {
            utf32(w, text, DESCRIPTION_CHARS)?;
        }
        // 4.7.4, padded to 32 bytes
        let mut table_bytes = 0;
        for table in &h.spectral_tables {
            i32s(w, &[table.len() as i32])?;
            for pair in table {
                f32s(w, pair)?;
            }
            table_bytes += 4 + 8 * table.len();
        }
        w.write_all(&vec![0; table_bytes.next_multiple_of(32) - table_bytes])?;
        // 4.7.5, 4.7.6
        for name in &h.additional_items {
            utf32(w, name, ITEM_NAME_CHARS)?;
        }
        utf32(w, &h.additional_text, h.additional_text.chars().count())?;
        // 4.8, in blocks
        for block in self.data.chunks(1 << 16) {
            let bytes: Vec<u8> = block.iter().flat_map(|v| v.to_le_bytes()).collect();
            w.write_all(&bytes)?;
        }
        Ok(())
    }

    /// Reads a ray file.
    pub fn read(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        Self::parse(&bytes, path)
    }

    /// Parses the bytes of a ray file; `path` names it in errors.
    pub fn parse(bytes: &[u8], path: &Path) -> Result<Self> {
        Reader { bytes, at: 0, path }.ray_set()
    }

    /// The far field of the rays, each ray's flux (scaled so that they sum to
    /// [`RaySet::source_flux`]) binned by its direction: I = Σ flux / Ω over the bin around each node of a grid with C planes every `c_step` and γ every `gamma_step`
    /// degrees (the caps γ < Δγ/2 and γ > 180° − Δγ/2 are single bins, shared by every C plane),
    /// in cd for a photometric file (W/sr for a radiometric one), in the photometric frame of
    /// the rays' own coordinates (γ = 0 along −z). Also the standard error of each value,
    /// √(Σ flux²) / Ω.
    pub fn far_field(&self, c_step: f64, gamma_step: f64) -> Result<(IntensityDistribution, Vec<f64>)> {
        let count = |range: f64, step: f64, what: &str| -> Result<usize> {
            let k = range / step;
            if step <= 0.0 || !step.is_finite() || !k.is_finite() || (k - k.round()).abs() > 1e-9 || k.round() > 3600.0
            {
                return Err(Error::InvalidParameter(format!("the {what} step {step}° must divide {range}°")));
            }
            Ok(k.round() as usize)
        };
        let nc = count(360.0, c_step, "C")?;
        let ng = count(180.0, gamma_step, "γ")? + 1;
        let (column, _) = self.flux_column();
        let rays_flux = self.total_flux();
        let scale = if rays_flux > 0.0 { self.source_flux() / rays_flux } else { 1.0 };
        let mut sum = vec![0.0; nc * ng];
        let mut squares = vec![0.0; nc * ng];
        for r in self.data.chunks_exact(self.items) {
            let (c, g) = angles(DVec3::new(r[3] as f64, r[4] as f64, r[5] as f64));
            let j = ((g / gamma_step).round() as usize).min(ng - 1);
            // The caps belong to plane 0 here and are shared out below.
            let i = if j == 0 || j == ng - 1 { 0 } else { ((c / c_step).round() as usize) % nc };
            let flux = scale * r[column] as f64;
            sum[i * ng + j] += flux;
            squares[i * ng + j] += flux * flux;
        }
        let half = 0.5 * gamma_step.to_radians();
        let cap = 2.0 * PI * (1.0 - half.cos());
        let mut values = vec![0.0; nc * ng];
        let mut errors = vec![0.0; nc * ng];
        for i in 0..nc {
            for j in 0..ng {
                let (s, q, omega) = if j == 0 || j == ng - 1 {
                    (sum[j], squares[j], cap)
                } else {
                    let g = (j as f64 * gamma_step).to_radians();
                    (sum[i * ng + j], squares[i * ng + j], c_step.to_radians() * ((g - half).cos() - (g + half).cos()))
                };
                values[i * ng + j] = s / omega;
                errors[i * ng + j] = q.sqrt() / omega;
            }
        }
        let c_angles = (0..nc).map(|i| i as f64 * c_step).collect();
        let gamma_angles = (0..ng).map(|j| (j as f64 * gamma_step).min(180.0)).collect();
        Ok((IntensityDistribution::new(Symmetry::None, c_angles, gamma_angles, values)?, errors))
    }
}

/// A cursor over a ray file's bytes that names the file, the offset and the field in its errors.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
    path: &'a Path,
}

impl<'a> Reader<'a> {
    fn error_at(&self, at: usize, field: &str, message: impl std::fmt::Display) -> Error {
        Error::Photometry {
            path: PathBuf::from(self.path),
            location: Some(format!("byte {at}")),
            message: format!("{field}: {message}"),
        }
    }

    fn take(&mut self, n: usize, field: &str) -> Result<&'a [u8]> {
        let end = self.at.checked_add(n).filter(|&end| end <= self.bytes.len()).ok_or_else(|| {
            self.error_at(
                self.at,
                field,
                format!("the file ends after {} bytes, {n} more were expected here", self.bytes.len()),
            )
        })?;
        let bytes: &'a [u8] = self.bytes;
        let slice = &bytes[self.at..end];
        self.at = end;
        Ok(slice)
    }

    fn word(&mut self, field: &str) -> Result<[u8; 4]> {
        Ok(self.take(4, field)?.try_into().expect("4 bytes"))
    }

    fn i32(&mut self, field: &str) -> Result<i32> {
        self.word(field).map(i32::from_le_bytes)
    }

    fn f32(&mut self, field: &str) -> Result<f32> {
        self.word(field).map(f32::from_le_bytes)
    }

    /// An i32 that must not be negative, as a count.
    fn count(&mut self, field: &str) -> Result<usize> {
        let at = self.at;
        let v = self.i32(field)?;
        usize::try_from(v).map_err(|_| self.error_at(at, field, format!("must not be negative, got {v}")))
    }

    fn flag(&mut self, field: &str) -> Result<bool> {
        let at = self.at;
        match self.i32(field)? {
            0 => Ok(false),
            1 => Ok(true),
            v => Err(self.error_at(at, field, format!("must be 0 or 1, got {v}"))),
        }
    }

    /// A total flux: zero, positive or NaN (unknown).
    fn total_flux(&mut self, field: &str) -> Result<f32> {
        let at = self.at;
        let v = self.f32(field)?;
        if v.is_nan() || (v.is_finite() && v >= 0.0) {
            Ok(v)
        } else {
            Err(self.error_at(at, field, format!("must be zero, positive or NaN (unknown), got {v}")))
        }
    }

    /// `chars` UTF-32 code points, up to the first NUL (`whole`: all of them, NULs included).
    fn utf32(&mut self, chars: usize, field: &str, whole: bool) -> Result<String> {
        let at = self.at;
        let bytes = self.take(4 * chars, field)?;
        let mut text = String::new();
        for (k, word) in bytes.chunks_exact(4).enumerate() {
            let code = u32::from_le_bytes(word.try_into().expect("4 bytes"));
            if code == 0 && !whole {
                break;
            }
            let c = char::from_u32(code).ok_or_else(|| {
                self.error_at(at + 4 * k, field, format!("{code:#x} is not a Unicode code point (UTF-32 expected)"))
            })?;
            text.push(c);
        }
        Ok(text)
    }

    fn ray_set(mut self) -> Result<RaySet> {
        if self.bytes.len() < FIXED_HEADER_BYTES {
            return Err(self.error_at(
                0,
                "4.7 header",
                format!(
                    "the file has {} bytes, fewer than the {FIXED_HEADER_BYTES} of a TM-25 header: not a ray file, or cut short",
                    self.bytes.len()
                ),
            ));
        }
        let magic = self.take(4, "4.7.1.1 file type")?;
        if magic != MAGIC {
            return Err(self.error_at(
                0,
                "4.7.1.1 file type",
                format!("expected \"TM25\", found {:?}: not a TM-25 ray file", String::from_utf8_lossy(magic)),
            ));
        }
        let at = self.at;
        let version = self.i32("4.7.1.2 version")?;
        if !READ_VERSIONS.contains(&version) {
            return Err(self.error_at(
                at,
                "4.7.1.2 version",
                format!("{version} is not a TM-25 version lampyr reads (2013, 2020)"),
            ));
        }
        let creation_method = self.i32("4.7.1.3 creation method")?;
        let luminous_flux = self.total_flux("4.7.1.4 total luminous flux")?;
        let radiant_flux = self.total_flux("4.7.1.5 total radiant flux")?;
        let rays_at = self.at;
        let rays = u64::from_le_bytes(self.take(8, "4.7.1.6 number of rays")?.try_into().expect("8 bytes"));
        let date = self.take(DATE_BYTES, "4.7.1.7 creation date")?;
        let created =
            String::from_utf8_lossy(&date[..date.iter().position(|&b| b == 0).unwrap_or(DATE_BYTES)]).into_owned();
        let start_position = self.i32("4.7.1.8 ray start position")?;
        let at = self.at;
        let spectral_data = self.i32("4.7.1.9 spectral data identifier")?;
        if !(0..=4).contains(&spectral_data) {
            return Err(self.error_at(
                at,
                "4.7.1.9 spectral data identifier",
                format!("must be 0 to 4, got {spectral_data}"),
            ));
        }
        let single_wavelength = self.f32("4.7.1.10 single wavelength")?;
        let min_wavelength = self.f32("4.7.1.11 minimum wavelength")?;
        let max_wavelength = self.f32("4.7.1.12 maximum wavelength")?;
        let at = self.at;
        let tables = self.count("4.7.1.13 number of spectral tables")?;
        if (spectral_data == 3 || spectral_data == 4) && tables == 0 {
            return Err(self.error_at(
                at,
                "4.7.1.13 number of spectral tables",
                format!("spectral data identifier {spectral_data} needs at least one table, got 0"),
            ));
        }
        let items_at = self.at;
        let additional = self.count("4.7.1.14 number of additional ray data items")?;
        let at = self.at;
        let text_bytes = self.count("4.7.1.15 size of the additional text block")?;
        if text_bytes % 4 != 0 {
            return Err(self.error_at(
                at,
                "4.7.1.15 size of the additional text block",
                format!("must be a whole number of UTF-32 characters (a multiple of 4 bytes), got {text_bytes}"),
            ));
        }
        self.take(168, "4.7.1.16 reserved")?;
        let flags_at = self.at;
        for field in ["4.7.2.1 position flag", "4.7.2.2 direction flag"] {
            let at = self.at;
            if !self.flag(field)? {
                return Err(self.error_at(at, field, "must be 1: every ray has a start point and a direction"));
            }
        }
        let mut flags = [false; 6];
        for (flag, field) in flags.iter_mut().zip([
            "4.7.2.3 radiant flux flag",
            "4.7.2.4 wavelength flag",
            "4.7.2.5 luminous flux flag",
            "4.7.2.6 Stokes flag",
            "4.7.2.7 tristimulus flag",
            "4.7.2.8 spectrum index flag",
        ]) {
            *flag = self.flag(field)?;
        }
        let known = KnownData::from_flags(flags);
        let rule = |ok: bool, message: &str| {
            if ok {
                Ok(())
            } else {
                Err(self.error_at(flags_at, "4.7.2 known data flags", message))
            }
        };
        rule(known.radiant_flux || known.luminous_flux, "the rays carry neither a radiant nor a luminous flux")?;
        rule(
            spectral_data != 2 || known.wavelength,
            "spectral data identifier 2 (a wavelength per ray) needs the wavelength flag",
        )?;
        rule(
            known.spectrum_index == (spectral_data == 4),
            "the spectrum index flag is set exactly when the spectral data identifier is 4",
        )?;
        rule(!known.stokes || known.radiant_flux, "the Stokes flag needs the radiant flux flag")?;
        rule(!known.tristimulus || known.luminous_flux, "the tristimulus flag needs the luminous flux flag")?;
        let mut description: [String; 9] = Default::default();
        for (text, field) in description.iter_mut().zip(DESCRIPTION_FIELDS) {
            *text = self.utf32(DESCRIPTION_CHARS, &format!("4.7.3 {field}"), false)?;
        }
        // Counts are checked against the bytes left before anything is allocated for them.
        let left = |r: &Self| r.bytes.len() - r.at;
        if tables > left(&self) / 4 {
            return Err(self.error_at(
                self.at,
                "4.7.4 spectral tables",
                format!("{tables} tables announced, more than the file can hold"),
            ));
        }
        let tables_at = self.at;
        let mut spectral_tables = Vec::with_capacity(tables);
        for t in 0..tables {
            let field = format!("4.7.4 spectral table {}", t + 1);
            let at = self.at;
            let n = self.count(&field)?;
            if n == 0 || n > left(&self) / 8 {
                return Err(self.error_at(
                    at,
                    &field,
                    format!(
                        "{n} wavelengths announced; there must be at least one, and the file holds at most {}",
                        left(&self) / 8
                    ),
                ));
            }
            let mut table = Vec::with_capacity(n);
            for _ in 0..n {
                let at = self.at;
                let pair = [self.f32(&field)?, self.f32(&field)?];
                if !(pair[0] > 0.0 && pair[0].is_finite() && pair[1] >= 0.0 && pair[1].is_finite()) {
                    return Err(self.error_at(
                        at,
                        &field,
                        format!(
                            "wavelength {} nm and weight {}: wavelengths must be positive and weights not negative",
                            pair[0], pair[1]
                        ),
                    ));
                }
                table.push(pair);
            }
            spectral_tables.push(table);
        }
        let table_bytes = self.at - tables_at;
        self.take(table_bytes.next_multiple_of(32) - table_bytes, "4.7.4 padding of the spectral tables")?;
        if additional > left(&self) / 512 {
            return Err(self.error_at(
                items_at,
                "4.7.1.14 number of additional ray data items",
                format!("{additional} items announced, more names than the file can hold"),
            ));
        }
        let additional_items = (0..additional)
            .map(|k| self.utf32(ITEM_NAME_CHARS, &format!("4.7.5 name of additional item {}", k + 1), false))
            .collect::<Result<Vec<_>>>()?;
        // The text block is kept whole: writers pad it with NULs to 32 bytes, and it is written back so.
        let additional_text = self.utf32(text_bytes / 4, "4.7.6 additional text", true)?;

        let header = RayFileHeader {
            version,
            creation_method,
            luminous_flux,
            radiant_flux,
            created,
            start_position,
            spectral_data,
            single_wavelength,
            min_wavelength,
            max_wavelength,
            known,
            description,
            spectral_tables,
            additional_items,
            additional_text,
        };
        let names = header.items();
        let items = names.len();
        let record = 4 * items;
        let body = self.bytes.len() - self.at;
        let expected = (rays as u128) * record as u128;
        if expected != body as u128 {
            return Err(self.error_at(
                rays_at,
                "4.7.1.6 number of rays",
                format!(
                    "{rays} rays of {record} bytes ({}) from byte {} make {} bytes, but the file has {} bytes: {}",
                    names.join(" "),
                    self.at,
                    self.at as u128 + expected,
                    self.bytes.len(),
                    if expected > body as u128 {
                        "the ray data is cut short"
                    } else {
                        "there are bytes after the last ray"
                    }
                ),
            ));
        }
        let start = self.at;
        let data: Vec<f32> =
            self.bytes[start..].chunks_exact(4).map(|w| f32::from_le_bytes(w.try_into().expect("4 bytes"))).collect();
        let set = RaySet { header, items, data };
        let (flux_column, _) = set.flux_column();
        let radiant_column = set.header.known.radiant_flux.then_some(6);
        for (i, r) in set.data.chunks_exact(items).enumerate() {
            let at = start + i * record;
            let bad = |what: String| Err(self.error_at(at, &format!("4.8 ray {i}"), what));
            if r[..6].iter().any(|v| !v.is_finite()) {
                return bad(format!(
                    "start point ({}, {}, {}) mm and direction ({}, {}, {}) must be finite",
                    r[0], r[1], r[2], r[3], r[4], r[5]
                ));
            }
            if r[3] == 0.0 && r[4] == 0.0 && r[5] == 0.0 {
                return bad("the direction is the zero vector".into());
            }
            for column in [Some(flux_column), radiant_column].into_iter().flatten() {
                if !(r[column].is_finite() && r[column] >= 0.0) {
                    return bad(format!(
                        "the {} {} must be finite and not negative",
                        names[column].replace('_', " "),
                        r[column]
                    ));
                }
            }
        }
        Ok(set)
    }
}

/// The creation time of a file written now, ISO 8601 in UTC (`2026-12-22T06:30:00Z`).
pub fn now_iso8601() -> String {
    let seconds = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs());
    let date = super::computed::date_of_days((seconds / 86_400) as i64);
    let s = seconds % 86_400;
    format!("{date}T{:02}:{:02}:{:02}Z", s / 3600, s / 60 % 60, s % 60)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(n: usize) -> RaySet {
        let origins: Vec<DVec3> = (0..n).map(|i| DVec3::new(0.001 * i as f64, -0.002, 0.0005 * i as f64)).collect();
        let directions: Vec<DVec3> =
            (0..n).map(|i| DVec3::new((i as f64).sin(), (i as f64).cos(), -1.0 - i as f64 * 0.1)).collect();
        let flux: Vec<f64> = (0..n).map(|i| 0.5 + i as f64 * 0.25).collect();
        let description = std::array::from_fn(|k| format!("field {k}: γ ≥ 0, µm, ×"));
        let rays = LuminousRays { origins: &origins, directions: &directions, flux: &flux };
        RaySet::luminous(rays, description, "2026-12-22T06:30:00Z".into()).unwrap()
    }

    #[test]
    fn written_and_read_back_bit_for_bit() {
        let set = sample(5);
        let bytes = set.to_bytes().unwrap();
        assert_eq!(bytes.len(), FIXED_HEADER_BYTES + 5 * 7 * 4);
        let back = RaySet::parse(&bytes, Path::new("a.TM25RAY")).unwrap();
        assert_eq!(back.len(), 5);
        assert_eq!(back.header.items(), ["x", "y", "z", "kx", "ky", "kz", "luminous_flux"]);
        assert_eq!(back.header.description, set.header.description);
        assert_eq!(back.header.created, "2026-12-22T06:30:00Z");
        assert!(back.header.radiant_flux.is_nan());
        assert_eq!(back.header.luminous_flux, (0..5).map(|i| 0.5 + i as f64 * 0.25).sum::<f64>() as f32);
        let bits = |s: &RaySet| s.data().iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&back), bits(&set));
        assert_eq!(back.to_bytes().unwrap(), bytes);
        // Start points in mm, unit directions.
        assert_eq!(back.ray(2)[0], 2.0);
        assert!((back.direction(3).length() - 1.0).abs() < 1e-12);
        assert!((back.origin(4) - DVec3::new(0.004, -0.002, 0.002)).length() < 1e-9);
        assert_eq!(back.flux_column(), (6, true));
    }

    #[test]
    fn a_lamp_far_from_the_origin_is_refused_with_the_reason() {
        // The sample rays moved 5,200 km north: single precision would keep half a metre.
        let n = 5;
        let origins: Vec<DVec3> = (0..n).map(|i| DVec3::new(i as f64 * 1e-3, 5.2e6 - i as f64 * 5e-4, 0.002)).collect();
        let directions = vec![DVec3::Z; n];
        let flux = vec![1.0; n];
        let rays = LuminousRays { origins: &origins, directions: &directions, flux: &flux };
        let message = RaySet::luminous(rays, Default::default(), String::new()).err().unwrap().to_string();
        assert!(message.contains("5200000") && message.contains("about the origin"), "{message}");
        // A lamp 3 m up in a room is kept.
        let origins: Vec<DVec3> = origins.iter().map(|p| DVec3::new(p.x + 2.0, p.y - 5.2e6 + 1.5, 3.0)).collect();
        let rays = LuminousRays { origins: &origins, directions: &directions, flux: &flux };
        assert!(RaySet::luminous(rays, Default::default(), String::new()).is_ok());
    }

    /// A header with the fields set by hand, as an independent writer would lay them out.
    fn hand_made(
        rays: u64,
        flags: [i32; 8],
        tables: &[&[[f32; 2]]],
        items: &[&str],
        text: &str,
        body: &[f32],
    ) -> Vec<u8> {
        let mut b = Vec::new();
        b.extend(b"TM25");
        b.extend(2013i32.to_le_bytes());
        b.extend(1i32.to_le_bytes());
        b.extend(f32::NAN.to_le_bytes());
        b.extend(0.051f32.to_le_bytes());
        b.extend(rays.to_le_bytes());
        let mut date = b"2019-01-19 12:00:00".to_vec();
        date.resize(28, 0);
        b.extend(date);
        b.extend(0i32.to_le_bytes());
        b.extend((if tables.is_empty() { 0i32 } else { 3 }).to_le_bytes());
        for v in [f32::NAN, 380.0, 780.0] {
            b.extend(v.to_le_bytes());
        }
        for v in [tables.len() as i32, items.len() as i32, 4 * text.chars().count() as i32] {
            b.extend(v.to_le_bytes());
        }
        b.resize(256, 0);
        for f in flags {
            b.extend(f.to_le_bytes());
        }
        for k in 0..9 {
            let start = b.len();
            b.extend(format!("text {k}").chars().flat_map(|c| (c as u32).to_le_bytes()));
            b.resize(start + 4000, 0);
        }
        let start = b.len();
        for t in tables {
            b.extend((t.len() as i32).to_le_bytes());
            t.iter().for_each(|p| p.iter().for_each(|v| b.extend(v.to_le_bytes())));
        }
        b.resize(start + (b.len() - start).next_multiple_of(32), 0);
        for name in items {
            let start = b.len();
            b.extend(name.chars().flat_map(|c| (c as u32).to_le_bytes()));
            b.resize(start + 512, 0);
        }
        b.extend(text.chars().flat_map(|c| (c as u32).to_le_bytes()));
        body.iter().for_each(|v| b.extend(v.to_le_bytes()));
        b
    }

    #[test]
    fn tables_item_names_and_text_move_the_rays() {
        // Radiant flux and one additional item; one spectral table of three pairs (28 bytes, padded to 32).
        let table: &[[f32; 2]] = &[[400.0, 10.0], [500.0, 100.0], [600.0, 50.0]];
        let body = [1.0, 2.0, 3.0, 0.0, 0.0, 1.0, 0.25, 7.0, -1.0, 0.5, 0.0, 0.0, -1.0, 0.0, 0.125, 8.0];
        let bytes = hand_made(2, [1, 1, 1, 0, 0, 0, 0, 0], &[table], &["phase"], "abc", &body);
        assert_eq!(bytes.len(), FIXED_HEADER_BYTES + 32 + 512 + 12 + 2 * 32);
        let set = RaySet::parse(&bytes, Path::new("x.TM25RAY")).unwrap();
        assert_eq!(set.header.items(), ["x", "y", "z", "kx", "ky", "kz", "radiant_flux", "phase"]);
        assert_eq!(set.header.spectral_tables, vec![table.to_vec()]);
        assert_eq!((set.header.additional_text.as_str(), set.header.spectral_data), ("abc", 3));
        assert_eq!(set.header.description[8], "text 8");
        assert_eq!(set.header.creation_method, 1);
        assert_eq!(set.flux_column(), (6, false));
        assert_eq!(set.total_flux(), 0.375);
        assert_eq!(set.ray(1), &body[8..]);
        assert_eq!(set.to_bytes().unwrap(), bytes);
    }

    fn error_of(bytes: &[u8]) -> String {
        RaySet::parse(bytes, Path::new("bad.TM25RAY")).unwrap_err().to_string()
    }

    #[test]
    fn bad_files_are_told_by_byte_and_field() {
        let ray = [0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 1.0];
        let good = hand_made(1, [1, 1, 0, 0, 1, 0, 0, 0], &[], &[], "", &ray);
        assert!(RaySet::parse(&good, Path::new("good")).is_ok());

        assert!(
            error_of(&good[..1000]).starts_with("bad.TM25RAY:byte 0: 4.7 header: the file has 1000 bytes"),
            "{}",
            error_of(&good[..1000])
        );
        let mut b = good.clone();
        b[..4].copy_from_slice(b"TM26");
        assert!(error_of(&b).contains("4.7.1.1 file type: expected \"TM25\", found \"TM26\""));
        let mut b = good.clone();
        b[4..8].copy_from_slice(&2011i32.to_le_bytes());
        assert!(error_of(&b).starts_with("bad.TM25RAY:byte 4: 4.7.1.2 version: 2011"));
        // A truncated ray block and a count that does not match.
        let e = error_of(&good[..good.len() - 3]);
        assert!(e.starts_with("bad.TM25RAY:byte 20: 4.7.1.6 number of rays: 1 rays of 28 bytes"), "{e}");
        assert!(e.contains("cut short"), "{e}");
        let mut b = good.clone();
        b.extend([0; 28]);
        assert!(error_of(&b).contains("there are bytes after the last ray"));
        let mut b = good.clone();
        b[20..28].copy_from_slice(&u64::MAX.to_le_bytes());
        assert!(error_of(&b).contains("18446744073709551615 rays"), "{}", error_of(&b));
        // Flags.
        let flags = |f: [i32; 8]| hand_made(1, f, &[], &[], "", &ray);
        assert!(error_of(&flags([1, 1, 2, 0, 1, 0, 0, 0]))
            .contains("byte 264: 4.7.2.3 radiant flux flag: must be 0 or 1, got 2"));
        assert!(error_of(&flags([0, 1, 0, 0, 1, 0, 0, 0])).contains("byte 256: 4.7.2.1 position flag: must be 1"));
        assert!(error_of(&flags([1, 1, 0, 0, 0, 0, 0, 0])).contains("neither a radiant nor a luminous flux"));
        // Counts that the file cannot hold are refused before anything is allocated.
        let mut b = good.clone();
        b[80..84].copy_from_slice(&i32::MAX.to_le_bytes());
        assert!(error_of(&b).contains("4.7.1.14 number of additional ray data items: 2147483647 items announced"));
        let mut b = good.clone();
        b[84..88].copy_from_slice(&(-4i32).to_le_bytes());
        assert!(error_of(&b).contains("4.7.1.15 size of the additional text block: must not be negative, got -4"));
        // Text that is not UTF-32.
        let mut b = good.clone();
        b[288..292].copy_from_slice(&0xD800u32.to_le_bytes());
        assert!(error_of(&b).contains("byte 288: 4.7.3 name of the light source: 0xd800 is not a Unicode code point"));
        // Rays.
        let e = error_of(&hand_made(1, [1, 1, 0, 0, 1, 0, 0, 0], &[], &[], "", &[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]));
        assert!(e.contains(&format!("byte {FIXED_HEADER_BYTES}: 4.8 ray 0: the direction is the zero vector")), "{e}");
        let e = error_of(&hand_made(1, [1, 1, 0, 0, 1, 0, 0, 0], &[], &[], "", &[0.0, 0.0, 0.0, 0.0, 0.0, 1.0, -1.0]));
        assert!(e.contains("the luminous flux -1 must be finite and not negative"), "{e}");
        let e =
            error_of(&hand_made(1, [1, 1, 0, 0, 1, 0, 0, 0], &[], &[], "", &[f32::NAN, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0]));
        assert!(e.contains("must be finite"), "{e}");
    }

    #[test]
    fn the_writer_refuses_what_the_format_cannot_hold() {
        let mut set = sample(1);
        set.header.description[0] = "x".repeat(1001);
        assert!(set
            .to_bytes()
            .unwrap_err()
            .to_string()
            .contains("4.7.3: the name of the light source must be at most 1000"));
        let mut set = sample(1);
        set.header.created = "a".repeat(29);
        let dir = tempfile::tempdir().unwrap();
        let e = set.write(dir.path().join("a.TM25RAY")).unwrap_err().to_string();
        assert!(e.contains("4.7.1.7: the creation date"), "{e}");
        assert!(!dir.path().join("a.TM25RAY").exists());
    }

    #[test]
    fn the_far_field_of_rays_is_their_flux_per_solid_angle() {
        // Rays straight down with 1 lm each and rays along +x: the nadir cap and the bin at
        // (C 0°, γ 90°) hold them.
        let n = 10;
        let origins = vec![DVec3::ZERO; 2 * n];
        let directions: Vec<DVec3> = (0..2 * n).map(|i| if i < n { DVec3::NEG_Z } else { DVec3::X }).collect();
        let flux = vec![1.0; 2 * n];
        let set = RaySet::luminous(
            LuminousRays { origins: &origins, directions: &directions, flux: &flux },
            Default::default(),
            String::new(),
        )
        .unwrap();
        let (d, errors) = set.far_field(10.0, 10.0).unwrap();
        let cap = 2.0 * PI * (1.0 - 5f64.to_radians().cos());
        assert!((d.intensity_at(0.0, 0.0) - n as f64 / cap).abs() < 1e-9 * n as f64 / cap);
        assert!((d.intensity_at(123.0, 0.0) - n as f64 / cap).abs() < 1e-9 * n as f64 / cap);
        let band = 10f64.to_radians() * (85f64.to_radians().cos() - 95f64.to_radians().cos());
        assert!((d.intensity_at(0.0, 90.0) - n as f64 / band).abs() < 1e-9 * n as f64 / band);
        assert_eq!(d.intensity_at(180.0, 90.0), 0.0);
        // Equal rays: the standard error is I / √n.
        assert!((errors[9] - n as f64 / band / (n as f64).sqrt()).abs() < 1e-9 * n as f64 / band);
        assert!(set.far_field(7.0, 10.0).is_err());
    }
}
