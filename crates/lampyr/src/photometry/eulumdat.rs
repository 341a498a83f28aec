//! EULUMDAT photometric files (.ldt): writer and reader.
//!
//! # Format
//!
//! EULUMDAT was specified by Axel Stockmar (LCI Light Consult International) in 1990 as a luminaire
//! data format for European lighting design programs; the line-by-line description below is the one in
//! common use (as reproduced, for instance, in the format descriptions of Helios32, AGi32 and DIAL).
//! One field per line, lines ending in CR LF:
//!
//! | line | field |
//! | --- | --- |
//! | 1 | company identification / databank / version (≤ 78 characters) |
//! | 2 | Ityp: 0 point source without symmetry, 1 symmetric about the vertical axis, 2 linear luminaire, 3 point source with other symmetry |
//! | 3 | Isym: 0 none, 1 about the vertical axis, 2 about the C0–C180 plane, 3 about the C90–C270 plane, 4 about both |
//! | 4 | Mc: number of C planes in [0°, 360°) |
//! | 5 | Dc: distance between C planes, degrees (0 when not equidistant) |
//! | 6 | Ng: number of γ angles per C plane |
//! | 7 | Dg: distance between γ angles, degrees (0 when not equidistant) |
//! | 8–12 | measurement report number; luminaire name; luminaire number; file name; date / user |
//! | 13–15 | length (or diameter), width (0 for round), height of the luminaire, mm |
//! | 16–21 | length (or diameter), width (0 for round) of the luminous area; its height in the C0, C90, C180 and C270 planes, mm |
//! | 22–25 | downward flux fraction DFF, %; light output ratio of the luminaire LORL, %; conversion factor for the intensities; tilt of the luminaire during measurement, degrees |
//! | 26 | n: number of standard sets of lamps; then, per set, six lines: number of lamps, type, total luminous flux (lm), colour appearance, colour rendering, wattage including ballast (W) |
//! | 27 | direct ratios for room indices k = 0.6, 0.8, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0 (10 lines) |
//! | 28 | the Mc C angles, degrees |
//! | 29 | the Ng γ angles, degrees |
//! | 30 | luminous intensities, cd/klm, Ng per stored plane, for the planes Mc1 to Mc2 that Isym requires: 0: 1 to Mc; 1: 1 to 1; 2: 1 to Mc/2 + 1 (C0 to C180); 3: 3Mc/4 + 1 to 3Mc/4 + 1 + Mc/2, counted modulo Mc (C270 through C0 to C90); 4: 1 to Mc/4 + 1 (C0 to C90) |
//!
//! The intensities are in cd per 1000 lm of lamp flux: this module converts them with the total flux of
//! the first lamp set (the others are alternatives) and the conversion factor. Where the description
//! is read in two ways (the lamp-set fields grouped per set, or per field over all sets) this follows
//! the per-set grouping, which agrees with the other for the usual single set. The reader also takes
//! several numbers on one line and decimal commas in the numeric tables, which some writers produce;
//! the writer emits one field per line and does not enforce the 1990 field widths.

use std::path::Path;

use super::distribution::{IntensityDistribution, Symmetry, ANGLE_TOLERANCE};
use super::text::{clip, decode, format_number, lines, parse_number, Numbers};
use crate::{Error, Result};

/// One standard set of lamps.
#[derive(Clone, Debug, PartialEq)]
pub struct LampSet {
    /// Number of lamps (negative in files of absolute photometry, whose flux is then the luminaire's).
    pub count: i64,
    /// Type of the lamps.
    pub lamp_type: String,
    /// Total luminous flux of the lamps of the set, lm.
    pub total_flux: f64,
    /// Colour appearance or correlated colour temperature, as written ("3000 K", "830").
    pub colour: String,
    /// Colour rendering group or index, as written ("1B", "80").
    pub colour_rendering: String,
    /// Wattage including the ballast, W.
    pub wattage: f64,
}

/// Outer dimensions of the luminaire, mm.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LuminaireDimensions {
    /// Length, or diameter of a round luminaire, mm.
    pub length: f64,
    /// Width, mm (0 for a round luminaire).
    pub width: f64,
    /// Height, mm.
    pub height: f64,
}

/// Dimensions of the luminous area, mm.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LuminousArea {
    /// Length, or diameter of a round area, mm.
    pub length: f64,
    /// Width, mm (0 for a round area).
    pub width: f64,
    /// Heights of the luminous area in the C0, C90, C180 and C270 planes, mm.
    pub heights: [f64; 4],
}

/// A EULUMDAT file: its header fields and the intensity distribution in cd/klm.
#[derive(Clone, Debug, PartialEq)]
pub struct LdtFile {
    /// Company identification, databank, version (line 1).
    pub company: String,
    /// Ityp, 0–3 (see the module table).
    pub type_indicator: u8,
    /// Measurement report number.
    pub report_number: String,
    /// Luminaire name.
    pub luminaire_name: String,
    /// Luminaire number.
    pub luminaire_number: String,
    /// File name.
    pub file_name: String,
    /// Date and user.
    pub date_user: String,
    /// Dimensions of the luminaire, mm.
    pub luminaire: LuminaireDimensions,
    /// Dimensions of the luminous area, mm.
    pub luminous_area: LuminousArea,
    /// Downward flux fraction DFF, % of the luminaire's flux.
    pub downward_flux_fraction: f64,
    /// Light output ratio of the luminaire LORL, % of the lamps' flux.
    pub light_output_ratio: f64,
    /// Conversion factor for the luminous intensities (dimensionless, usually 1).
    pub conversion_factor: f64,
    /// Tilt of the luminaire during measurement, degrees.
    pub tilt: f64,
    /// The standard sets of lamps (at least one); the first is the one measured.
    pub lamp_sets: Vec<LampSet>,
    /// Direct ratios for room indices k = 0.6 … 5 (dimensionless; zeros where not computed).
    pub direct_ratios: [f64; 10],
    /// Luminous intensity, cd/klm, as the file stores it (before the conversion factor).
    pub intensities: IntensityDistribution,
}

impl LdtFile {
    /// A file for `distribution` (cd) from lamps `lamp` (whose total flux, lm, sets the cd/klm scale):
    /// DFF and LORL computed from the distribution's flux, Ityp 1 for a rotational distribution and 3
    /// otherwise, conversion factor 1, no tilt, direct ratios left at 0 (not computed).
    pub fn new(distribution: &IntensityDistribution, lamp: LampSet) -> Result<Self> {
        let intensities = distribution.to_cd_per_klm(lamp.total_flux)?;
        let rotational = distribution.symmetry() == Symmetry::Rotational;
        Ok(LdtFile {
            company: String::new(),
            type_indicator: if rotational { 1 } else { 3 },
            report_number: String::new(),
            luminaire_name: String::new(),
            luminaire_number: String::new(),
            file_name: String::new(),
            date_user: String::new(),
            luminaire: LuminaireDimensions::default(),
            luminous_area: LuminousArea::default(),
            downward_flux_fraction: 100.0 * distribution.downward_fraction(),
            light_output_ratio: 100.0 * distribution.total_flux() / lamp.total_flux,
            conversion_factor: 1.0,
            tilt: 0.0,
            lamp_sets: vec![lamp],
            direct_ratios: [0.0; 10],
            intensities,
        })
    }

    /// Luminous intensity, cd: the stored cd/klm × conversion factor × Φ / 1000, with Φ the total
    /// flux (lm) of the first lamp set.
    pub fn luminous_intensity(&self) -> Result<IntensityDistribution> {
        let flux = self.lamp_sets.first().map_or(0.0, |s| s.total_flux.abs());
        let candela = self.intensities.from_cd_per_klm(flux)?;
        Ok(candela.scaled(self.conversion_factor))
    }

    /// Reads a EULUMDAT file.
    pub fn read(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        Self::parse(&bytes, path)
    }

    /// Parses the bytes of a EULUMDAT file; `name` is used in error messages.
    pub fn parse(bytes: &[u8], name: impl AsRef<Path>) -> Result<Self> {
        let path = name.as_ref();
        let text = decode(bytes);
        let lines = lines(path, &text)?;
        let mut header = Header { path, lines: &lines, next: 0 };

        // Lines 1–26: identification, the grid's counts, dimensions and factors.
        let company = header.text("the company identification")?;
        let type_indicator = header.integer("the type indicator Ityp", 0, 3)? as u8;
        let isym = header.integer("the symmetry indicator Isym", 0, 4)? as u8;
        let mc_line = header.next + 1;
        let mc = header.integer("the number of C planes Mc", 1, i64::from(u32::MAX))? as usize;
        header.number("the distance between C planes Dc")?;
        let ng = header.integer("the number of γ angles Ng", 1, i64::from(u32::MAX))? as usize;
        header.number("the distance between γ angles Dg")?;
        let report_number = header.text("the measurement report number")?;
        let luminaire_name = header.text("the luminaire name")?;
        let luminaire_number = header.text("the luminaire number")?;
        let file_name = header.text("the file name")?;
        let date_user = header.text("the date and user")?;
        let luminaire = LuminaireDimensions {
            length: header.number("the length of the luminaire")?,
            width: header.number("the width of the luminaire")?,
            height: header.number("the height of the luminaire")?,
        };
        let area_length = header.number("the length of the luminous area")?;
        let area_width = header.number("the width of the luminous area")?;
        let mut heights = [0.0; 4];
        for (h, plane) in heights.iter_mut().zip(["C0", "C90", "C180", "C270"]) {
            *h = header.number(&format!("the height of the luminous area in the {plane} plane"))?;
        }
        let luminous_area = LuminousArea { length: area_length, width: area_width, heights };
        let downward_flux_fraction = header.number("the downward flux fraction DFF")?;
        let light_output_ratio = header.number("the light output ratio LORL")?;
        let conversion_factor = header.number("the conversion factor")?;
        let tilt = header.number("the tilt of the luminaire")?;
        let sets_line = header.next + 1;
        let sets = header.integer("the number of lamp sets", 1, i64::from(u32::MAX))? as usize;

        // Lamp sets: six lines each, counted against the lines left before anything is allocated.
        let left = lines.len() - header.next;
        if sets.saturating_mul(6) > left {
            return Err(Error::photometry_at_line(
                path,
                sets_line,
                format!("{sets} lamp sets need {} lines, found {left}", sets.saturating_mul(6)),
            ));
        }
        let mut lamp_sets = Vec::with_capacity(sets);
        for k in 1..=sets {
            lamp_sets.push(LampSet {
                count: header.integer(
                    &format!("the number of lamps of set {k}"),
                    -i64::from(u32::MAX),
                    i64::from(u32::MAX),
                )?,
                lamp_type: header.text(&format!("the lamp type of set {k}"))?,
                total_flux: header.number(&format!("the total luminous flux of set {k}"))?,
                colour: header.text(&format!("the colour appearance of set {k}"))?,
                colour_rendering: header.text(&format!("the colour rendering of set {k}"))?,
                wattage: header.number(&format!("the wattage of set {k}"))?,
            });
        }

        // Direct ratios, angles and intensities.
        let mut numbers = Numbers::new(path, &lines[header.next..], header.next + 1, true);
        let ratios = numbers.array(10, "direct ratios")?;
        let mut direct_ratios = [0.0; 10];
        direct_ratios.copy_from_slice(&ratios);
        let c_line = numbers.line();
        let c_list = numbers.array(mc, "C angles")?;
        check_angles(&numbers, &c_list, "C", 360.0)?;
        let g_line = numbers.line();
        let gammas = numbers.array(ng, "γ angles")?;
        check_angles(&numbers, &gammas, "γ", 180.0)?;
        let stored = stored_planes(isym, &c_list)
            .map_err(|m| Error::photometry_at_line(path, if m.starts_with("Mc") { mc_line } else { c_line }, m))?;
        let Some(count) = stored.len().checked_mul(ng) else {
            return Err(Error::photometry_at_line(path, g_line, "the numbers of angles are too large"));
        };
        let values = numbers.array(count, "luminous intensities")?;
        let value_lines: Vec<usize> = numbers.lines_of_last(count).collect();
        if let Some(k) = values.iter().position(|v| *v < 0.0) {
            return Err(numbers.error_at(
                value_lines[k],
                format!(
                    "luminous intensity {} (C {}°, γ {}°) is negative",
                    values[k],
                    c_list[stored[k / ng]],
                    gammas[k % ng]
                ),
            ));
        }
        if numbers.remaining() > 0 {
            return Err(numbers.error_at(
                numbers.line(),
                format!(
                    "{} more values after the {count} luminous intensities ({} planes × {ng} γ angles)",
                    numbers.remaining(),
                    stored.len()
                ),
            ));
        }

        // The stored planes as a distribution: Isym 3's run C270 → C0 → C90 is the mirror image of
        // C270 → C180 → C90, so it is stored reversed at 180° − C.
        let (symmetry, mut planes): (Symmetry, Vec<(f64, &[f64])>) = match isym {
            0 => (Symmetry::None, Vec::new()),
            1 => (Symmetry::Rotational, Vec::new()),
            2 => (Symmetry::PlaneC0C180, Vec::new()),
            3 => (Symmetry::PlaneC90C270, Vec::new()),
            _ => (Symmetry::Quadrant, Vec::new()),
        };
        for (k, &index) in stored.iter().enumerate() {
            let c = if isym == 1 { 0.0 } else { symmetry.fold(c_list[index]) };
            planes.push((c, &values[k * ng..(k + 1) * ng]));
        }
        if isym == 3 {
            planes.reverse();
        }
        let c_angles = planes.iter().map(|p| p.0).collect();
        let flat = planes.iter().flat_map(|p| p.1.iter().copied()).collect();
        let intensities = IntensityDistribution::new(symmetry, c_angles, gammas, flat)
            .map_err(|e| Error::photometry_at_line(path, c_line, e.to_string()))?;
        Ok(LdtFile {
            company,
            type_indicator,
            report_number,
            luminaire_name,
            luminaire_number,
            file_name,
            date_user,
            luminaire,
            luminous_area,
            downward_flux_fraction,
            light_output_ratio,
            conversion_factor,
            tilt,
            lamp_sets,
            direct_ratios,
            intensities,
        })
    }

    /// The file's text, lines ending in CR LF. The symmetry of the distribution gives Isym; a grid whose
    /// planes do not fit Isym's layout (Mc a multiple of 4, C90 and C270 at their places) is written with
    /// every plane, Isym 0.
    pub fn to_ldt_string(&self) -> Result<String> {
        let mut out = String::new();
        let mut line = |s: &str| -> Result<()> {
            if s.contains(['\r', '\n']) {
                return Err(Error::InvalidParameter(format!(
                    "EULUMDAT: the text field '{}' holds a line break",
                    clip(s)
                )));
            }
            out.push_str(s);
            out.push_str("\r\n");
            Ok(())
        };
        if self.lamp_sets.is_empty() {
            return Err(Error::InvalidParameter("EULUMDAT: at least one lamp set is needed".into()));
        }
        let (isym, c_list, planes) = layout(&self.intensities);
        let gammas = self.intensities.gamma_angles();

        line(&self.company)?;
        line(&self.type_indicator.to_string())?;
        line(&isym.to_string())?;
        line(&c_list.len().to_string())?;
        line(&format_number(step(&c_list)))?;
        line(&gammas.len().to_string())?;
        line(&format_number(step(gammas)))?;
        for text in
            [&self.report_number, &self.luminaire_name, &self.luminaire_number, &self.file_name, &self.date_user]
        {
            line(text)?;
        }
        let l = &self.luminaire;
        let a = &self.luminous_area;
        for x in [l.length, l.width, l.height, a.length, a.width] {
            line(&format_number(x))?;
        }
        for x in a.heights {
            line(&format_number(x))?;
        }
        for x in [self.downward_flux_fraction, self.light_output_ratio, self.conversion_factor, self.tilt] {
            line(&format_number(x))?;
        }
        line(&self.lamp_sets.len().to_string())?;
        for set in &self.lamp_sets {
            line(&set.count.to_string())?;
            line(&set.lamp_type)?;
            line(&format_number(set.total_flux))?;
            line(&set.colour)?;
            line(&set.colour_rendering)?;
            line(&format_number(set.wattage))?;
        }
        for x in self.direct_ratios.iter().chain(&c_list).chain(gammas) {
            line(&format_number(*x))?;
        }
        for plane in planes {
            for x in plane {
                line(&format_number(x))?;
            }
        }
        Ok(out)
    }

    /// Writes the file (see [`to_ldt_string`](Self::to_ldt_string)).
    pub fn write(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        let text = self.to_ldt_string()?;
        crate::io::write_atomically(path, text.as_bytes())
    }
}

/// The fixed header lines, read one field per line.
struct Header<'a> {
    path: &'a Path,
    lines: &'a [&'a str],
    next: usize,
}

impl<'a> Header<'a> {
    fn take(&mut self, what: &str) -> Result<(usize, &'a str)> {
        let Some(text) = self.lines.get(self.next) else {
            return Err(Error::photometry_at_line(
                self.path,
                self.lines.len().max(1),
                format!("expected {what} on line {}, found the end of the file", self.next + 1),
            ));
        };
        self.next += 1;
        Ok((self.next, text))
    }

    fn text(&mut self, what: &str) -> Result<String> {
        Ok(self.take(what)?.1.trim().to_string())
    }

    fn number(&mut self, what: &str) -> Result<f64> {
        let (line, text) = self.take(what)?;
        parse_number(text.trim(), true).ok_or_else(|| {
            let found =
                if text.trim().is_empty() { "an empty line".to_string() } else { format!("'{}'", clip(text.trim())) };
            Error::photometry_at_line(self.path, line, format!("expected {what}, found {found}"))
        })
    }

    fn integer(&mut self, what: &str, min: i64, max: i64) -> Result<i64> {
        let line = self.next + 1;
        let x = self.number(what)?;
        if x.fract() != 0.0 || x < min as f64 || x > max as f64 {
            return Err(Error::photometry_at_line(
                self.path,
                line,
                format!("{what} is {x}, expected a whole number from {min} to {max}"),
            ));
        }
        Ok(x as i64)
    }
}

/// Angles (the last numbers read) must increase strictly within [0°, `max`] (C: below 360°).
fn check_angles(numbers: &Numbers, angles: &[f64], what: &str, max: f64) -> Result<()> {
    let lines: Vec<usize> = numbers.lines_of_last(angles.len()).collect();
    for (k, a) in angles.iter().enumerate() {
        let outside = *a < 0.0 || *a > max || (max == 360.0 && *a >= 360.0);
        if outside {
            return Err(numbers.error_at(
                lines[k],
                format!("{what} angle {a}° is outside [0°, {max}°{}", if max == 360.0 { ")" } else { "]" }),
            ));
        }
        if k > 0 && *a <= angles[k - 1] {
            return Err(numbers
                .error_at(lines[k], format!("{what} angles must increase: {}° is followed by {a}°", angles[k - 1])));
        }
    }
    Ok(())
}

/// Indices into the C-angle list of the planes Isym stores, in file order, or why the list does not fit.
fn stored_planes(isym: u8, c: &[f64]) -> std::result::Result<Vec<usize>, String> {
    let mc = c.len();
    let near = |i: usize, angle: f64| (c[i] - angle).abs() <= ANGLE_TOLERANCE;
    if isym != 1 && !near(0, 0.0) {
        return Err(format!("the C angles begin at {}°, not 0°", c[0]));
    }
    let at = |i: usize, angle: f64| {
        if near(i, angle) {
            Ok(())
        } else {
            Err(format!("Isym {isym} needs C angle {} of {mc} at {angle}°, found {}°", i + 1, c[i]))
        }
    };
    match isym {
        0 => Ok((0..mc).collect()),
        1 => Ok(vec![0]),
        2 if mc % 2 == 0 => at(mc / 2, 180.0).map(|_| (0..=mc / 2).collect()),
        3 | 4 if mc % 4 == 0 => {
            at(mc / 4, 90.0)?;
            if isym == 4 {
                return Ok((0..=mc / 4).collect());
            }
            at(3 * mc / 4, 270.0)?;
            Ok((0..=mc / 2).map(|j| (3 * mc / 4 + j) % mc).collect())
        }
        _ => Err(format!("Mc = {mc} is not a multiple of {}, which Isym {isym} needs", if isym == 2 { 2 } else { 4 })),
    }
}

/// Isym, the Mc C angles and the stored planes' intensities (file order) for a distribution; a grid
/// that does not fit its symmetry's layout falls back to every plane (Isym 0).
fn layout(d: &IntensityDistribution) -> (u8, Vec<f64>, Vec<Vec<f64>>) {
    let isym = match d.symmetry() {
        Symmetry::None => 0,
        Symmetry::Rotational => return (1, vec![0.0], vec![d.plane(0).to_vec()]),
        Symmetry::PlaneC0C180 => 2,
        Symmetry::PlaneC90C270 => 3,
        Symmetry::Quadrant => 4,
    };
    let c_list = d.full_c_angles();
    let planes = stored_planes(isym, &c_list).ok().and_then(|indices| {
        indices
            .iter()
            .map(|&i| {
                let c = d.symmetry().fold(c_list[i]);
                let k = d.c_angles().iter().position(|a| (a - c).abs() <= ANGLE_TOLERANCE)?;
                Some(d.plane(k).to_vec())
            })
            .collect::<Option<Vec<_>>>()
    });
    match planes {
        Some(planes) => (isym, c_list, planes),
        None => {
            let full = d.to_no_symmetry();
            let planes = (0..c_list.len()).map(|i| full.plane(i).to_vec()).collect();
            (0, c_list, planes)
        }
    }
}

/// The common step of equidistant angles, degrees, or 0 when they are not (or there is one).
fn step(angles: &[f64]) -> f64 {
    if angles.len() < 2 {
        return 0.0;
    }
    let first = angles[1] - angles[0];
    let equal = angles.windows(2).all(|w| ((w[1] - w[0]) - first).abs() <= 1e-9 * first.abs().max(1.0));
    if equal {
        first
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests;
