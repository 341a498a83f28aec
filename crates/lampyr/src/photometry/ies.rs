//! IES LM-63 photometric files (.ies): a writer of LM-63-2019 and a reader of LM-63-2019, -2002,
//! -1995, -1991 and the unmarked 1986 files.
//!
//! # Layout (IES LM-63-2019, "Standard File Format for the Electronic Transfer of Photometric Data")
//!
//! 1. The version line: `IES:LM-63-2019` (`IESNA:LM-63-2002`, `IESNA:LM-63-1995`, `IESNA91`; none in 1986).
//! 2. Keyword lines `[KEYWORD] text`. LM-63-2019 requires `[TEST]`, `[TESTLAB]`, `[ISSUEDATE]` and
//!    `[MANUFAC]`; it defines `[LUMCAT]`, `[LUMINAIRE]`, `[LAMPCAT]`, `[LAMP]`, `[BALLAST]`, `[BALLASTCAT]`,
//!    `[TESTDATE]`, `[MAINTCAT]`, `[DISTRIBUTION]`, `[FLASHAREA]`, `[COLORCONSTANT]`, `[LAMPPOSITION]`,
//!    `[NEARFIELD]`, `[FILEGENINFO]`, `[SEARCH]`, `[OTHER]` and `[LUMINOUSGEOMETRY]`; `[MORE]` continues
//!    the keyword before it, and names beginning with `_` are the user's own. A 1986 file has free text here.
//! 3. `TILT=NONE`, `TILT=INCLUDE` (the tilt data follow: lamp-to-luminaire geometry 1–3, the number of
//!    angle–factor pairs, the angles, the multiplying factors) or `TILT=<file name>`.
//! 4. Numbers, separated by blanks or line breaks anywhere: number of lamps, lumens per lamp (−1 for
//!    absolute photometry), candela multiplier, number of vertical angles, number of horizontal angles,
//!    photometric type (1 = C, 2 = B, 3 = A), units type (1 = feet, 2 = metres), width, length and height
//!    of the luminous opening; then ballast factor, file generation type (2019; "future use" in 2002,
//!    the ballast-lamp photometric factor before) and input watts; the vertical angles, the
//!    horizontal angles, and the candela values, all vertical angles of one horizontal angle after another.
//!
//! Type C horizontal angles say the symmetry: 0 alone (rotational), 0–90 (quadrant), 0–180 (about the
//! C0–C180 plane), 90–270 (about the C90–C270 plane; files before 2002), 0 to above 180 (none).
//! The writer keeps lines within the standard's 256 characters and ends them in CR LF.

use std::path::Path;

use super::distribution::{IntensityDistribution, Symmetry, ANGLE_TOLERANCE};
use super::text::{decode, format_number, lines, Numbers};
use crate::{Error, Result};

/// Longest line a writer emits, characters (LM-63 allows 256).
const LINE_WIDTH: usize = 80;
/// Feet in metres, for files in units type 1.
const FOOT: f64 = 0.3048;

/// The keywords LM-63-2019 requires.
pub const REQUIRED_KEYWORDS: [&str; 4] = ["TEST", "TESTLAB", "ISSUEDATE", "MANUFAC"];
/// Every keyword LM-63-2019 defines (besides `MORE` and the user's own, `_NAME`).
pub const KEYWORDS: [&str; 21] = [
    "TEST",
    "TESTLAB",
    "TESTDATE",
    "NEARFIELD",
    "MANUFAC",
    "LUMCAT",
    "LUMINAIRE",
    "LAMPCAT",
    "LAMP",
    "BALLAST",
    "BALLASTCAT",
    "MAINTCAT",
    "DISTRIBUTION",
    "FLASHAREA",
    "COLORCONSTANT",
    "LAMPPOSITION",
    "ISSUEDATE",
    "OTHER",
    "SEARCH",
    "FILEGENINFO",
    "LUMINOUSGEOMETRY",
];

/// File generation types of LM-63-2019 (the second value of the second numeric line).
pub mod file_generation_type {
    /// Undefined.
    pub const UNDEFINED: f64 = 1.00001;
    /// Computer simulation (raytracing).
    pub const COMPUTER_SIMULATION: f64 = 1.00010;
    /// Test at an unaccredited laboratory.
    pub const UNACCREDITED_LAB: f64 = 1.00000;
    /// Test at an unaccredited laboratory, lumen scaled.
    pub const UNACCREDITED_LAB_LUMEN_SCALED: f64 = 1.00100;
    /// Test at an unaccredited laboratory, interpolated angle set.
    pub const UNACCREDITED_LAB_INTERPOLATED: f64 = 1.01000;
    /// Test at an unaccredited laboratory, interpolated angle set, lumen scaled.
    pub const UNACCREDITED_LAB_INTERPOLATED_LUMEN_SCALED: f64 = 1.01100;
    /// Test at an accredited laboratory.
    pub const ACCREDITED_LAB: f64 = 1.10000;
    /// Test at an accredited laboratory, lumen scaled.
    pub const ACCREDITED_LAB_LUMEN_SCALED: f64 = 1.10100;
    /// Test at an accredited laboratory, interpolated angle set.
    pub const ACCREDITED_LAB_INTERPOLATED: f64 = 1.11000;
    /// Test at an accredited laboratory, interpolated angle set, lumen scaled.
    pub const ACCREDITED_LAB_INTERPOLATED_LUMEN_SCALED: f64 = 1.11100;
}

/// The edition of LM-63 a file follows, from its first line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum IesVersion {
    /// LM-63-1986: no version line, free text before `TILT=`.
    Lm63_1986,
    /// LM-63-1991: `IESNA91`.
    Lm63_1991,
    /// LM-63-1995: `IESNA:LM-63-1995`.
    Lm63_1995,
    /// LM-63-2002: `IESNA:LM-63-2002`.
    Lm63_2002,
    /// LM-63-2019: `IES:LM-63-2019`.
    Lm63_2019,
}

impl IesVersion {
    fn from_line(line: &str) -> Option<IesVersion> {
        match line.trim().to_ascii_uppercase().as_str() {
            "IESNA91" | "IESNA:LM-63-1991" => Some(IesVersion::Lm63_1991),
            "IESNA:LM-63-1995" => Some(IesVersion::Lm63_1995),
            "IESNA:LM-63-2002" => Some(IesVersion::Lm63_2002),
            "IES:LM-63-2019" | "IESNA:LM-63-2019" => Some(IesVersion::Lm63_2019),
            _ => None,
        }
    }
}

/// The luminous opening, metres, signed as LM-63-2019 encodes its shape: all zero for a point;
/// width and length positive for a rectangle (height positive where its sides emit too);
/// width = length negative for a circle of that diameter (with height positive: a vertical cylinder;
/// all three negative: a sphere); unequal negatives for ellipses and ellipsoids.
/// Width runs along the C90–C270 line, length along C0–C180, height along the vertical axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LuminousOpening {
    /// Width, m (negative: a round shape's diameter).
    pub width: f64,
    /// Length, m (negative: a round shape's diameter).
    pub length: f64,
    /// Height, m (negative: a sphere's or a horizontal cylinder's diameter).
    pub height: f64,
}

impl LuminousOpening {
    /// A point source: 0, 0, 0.
    pub const POINT: LuminousOpening = LuminousOpening { width: 0.0, length: 0.0, height: 0.0 };

    /// A flat rectangle, `width` × `length` m.
    pub fn rectangle(width: f64, length: f64) -> Self {
        LuminousOpening { width, length, height: 0.0 }
    }
    /// A flat disc of `diameter` m: width = length = −diameter.
    pub fn circle(diameter: f64) -> Self {
        LuminousOpening { width: -diameter, length: -diameter, height: 0.0 }
    }
    /// A sphere of `diameter` m: all three −diameter.
    pub fn sphere(diameter: f64) -> Self {
        LuminousOpening { width: -diameter, length: -diameter, height: -diameter }
    }
    /// A vertical cylinder of `diameter` and `height` m.
    pub fn vertical_cylinder(diameter: f64, height: f64) -> Self {
        LuminousOpening { width: -diameter, length: -diameter, height }
    }
}

/// Tilt data (`TILT=INCLUDE`): how the lamp's output changes as the luminaire is tilted.
#[derive(Clone, Debug, PartialEq)]
pub struct Tilt {
    /// Lamp-to-luminaire geometry: 1 (lamp vertical base up or down), 2 (horizontal, stays horizontal
    /// as the luminaire tilts along C0–C180), 3 (horizontal, tilts along C90–C270).
    pub lamp_to_luminaire_geometry: u8,
    /// Tilt angles, degrees.
    pub angles: Vec<f64>,
    /// Multiplying factors at those angles (dimensionless).
    pub factors: Vec<f64>,
}

/// An IES LM-63 file: the header fields and the intensity distribution (type C photometry).
#[derive(Clone, Debug, PartialEq)]
pub struct IesFile {
    /// The edition it was read from (files are always written as LM-63-2019).
    pub version: IesVersion,
    /// Keywords in file order, names without brackets (`("LUMCAT", "DL-100")`); `[MORE]` lines are
    /// joined to the value before them with a line break. Free text of 1986 files has an empty name.
    pub keywords: Vec<(String, String)>,
    /// `TILT=INCLUDE` data, or `None` for `TILT=NONE`.
    pub tilt: Option<Tilt>,
    /// Number of lamps.
    pub lamp_count: u32,
    /// Rated lumens per lamp, lm; −1 for absolute photometry (the candela values are the luminaire's own).
    pub lumens_per_lamp: f64,
    /// The luminous opening, m (converted from feet for units type 1).
    pub opening: LuminousOpening,
    /// Ballast factor (dimensionless).
    pub ballast_factor: f64,
    /// LM-63-2019's file generation type (see [`file_generation_type`]); the "future use" value (1) of
    /// 2002 files and the ballast-lamp photometric factor of earlier ones.
    pub file_generation_type: f64,
    /// Input power of the luminaire, W.
    pub input_watts: f64,
    /// Luminous intensity, cd: the file's candela values times its candela multiplier.
    pub distribution: IntensityDistribution,
}

impl IesFile {
    /// A file for `distribution` (cd) in absolute photometry (lumens per lamp −1, one lamp), a point
    /// opening, ballast factor 1, file generation type undefined, no keywords (the writer needs
    /// [`REQUIRED_KEYWORDS`]; add them with [`set_keyword`](Self::set_keyword)).
    pub fn new(distribution: IntensityDistribution) -> Self {
        IesFile {
            version: IesVersion::Lm63_2019,
            keywords: Vec::new(),
            tilt: None,
            lamp_count: 1,
            lumens_per_lamp: -1.0,
            opening: LuminousOpening::POINT,
            ballast_factor: 1.0,
            file_generation_type: file_generation_type::UNDEFINED,
            input_watts: 0.0,
            distribution,
        }
    }

    /// The value of the first keyword `name` (without brackets, case-insensitive).
    pub fn keyword(&self, name: &str) -> Option<&str> {
        self.keywords.iter().find(|(k, _)| k.eq_ignore_ascii_case(name)).map(|(_, v)| v.as_str())
    }

    /// Sets keyword `name` (upper case, without brackets) to `value`, replacing its first occurrence.
    pub fn set_keyword(&mut self, name: &str, value: impl Into<String>) -> &mut Self {
        let value = value.into();
        match self.keywords.iter_mut().find(|(k, _)| k.eq_ignore_ascii_case(name)) {
            Some(slot) => slot.1 = value,
            None => self.keywords.push((name.to_ascii_uppercase(), value)),
        }
        self
    }

    /// Whether the candela values are absolute (lumens per lamp −1), not relative to rated lamp lumens.
    pub fn is_absolute(&self) -> bool {
        self.lumens_per_lamp < 0.0
    }

    /// The luminaire's intensity in use, cd: the distribution times the ballast factor (and, for files
    /// before LM-63-2002, the ballast-lamp photometric factor).
    pub fn luminaire_distribution(&self) -> IntensityDistribution {
        let old_factor = match self.version {
            IesVersion::Lm63_1986 | IesVersion::Lm63_1991 | IesVersion::Lm63_1995 => self.file_generation_type,
            _ => 1.0,
        };
        self.distribution.scaled(self.ballast_factor * old_factor)
    }

    /// Reads an IES file.
    pub fn read(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        Self::parse(&bytes, path)
    }

    /// Parses the bytes of an IES file; `name` is used in error messages.
    pub fn parse(bytes: &[u8], name: impl AsRef<Path>) -> Result<Self> {
        let path = name.as_ref();
        let text = decode(bytes);
        let lines = lines(path, &text)?;
        if lines.iter().all(|l| l.trim().is_empty()) {
            return Err(Error::photometry(path, "empty file"));
        }

        // Version line, keywords, and the TILT line.
        let version = lines.first().and_then(|l| IesVersion::from_line(l));
        let mut index = usize::from(version.is_some());
        let mut keywords: Vec<(String, String)> = Vec::new();
        let tilt_value = loop {
            let Some(line) = lines.get(index) else {
                return Err(Error::photometry_at_line(path, lines.len(), "no TILT= line before the end of the file"));
            };
            index += 1;
            let trimmed = line.trim();
            if let Some(value) = tilt_line(trimmed) {
                break value;
            }
            match keyword_line(trimmed) {
                Some((name, value)) if name.eq_ignore_ascii_case("MORE") && !keywords.is_empty() => {
                    let last = keywords.len() - 1;
                    keywords[last].1.push('\n');
                    keywords[last].1.push_str(value);
                }
                Some((name, value)) => keywords.push((name.to_ascii_uppercase(), value.to_string())),
                None if trimmed.is_empty() => {}
                None => keywords.push((String::new(), trimmed.to_string())),
            }
        };
        let tilt_line_number = index;
        let mut numbers = Numbers::new(path, &lines[index..], index + 1, false);

        // Tilt data.
        let tilt = if tilt_value.eq_ignore_ascii_case("NONE") {
            None
        } else if tilt_value.eq_ignore_ascii_case("INCLUDE") {
            let geometry = numbers.integer("the lamp-to-luminaire geometry", 1, 3)? as u8;
            let pairs = numbers.integer("the number of tilt angles", 0, i64::from(u32::MAX))? as usize;
            let angles = numbers.array(pairs, "tilt angles")?;
            let factors = numbers.array(pairs, "tilt multiplying factors")?;
            Some(Tilt { lamp_to_luminaire_geometry: geometry, angles, factors })
        } else {
            return Err(Error::photometry_at_line(
                path,
                tilt_line_number,
                format!(
                    "TILT={tilt_value} names a separate tilt file, which is not read; \
                     put its data in this file with TILT=INCLUDE"
                ),
            ));
        };

        // The two lines of header numbers.
        let lamp_count = numbers.integer("the number of lamps", 0, i64::from(u32::MAX))? as u32;
        let lumens_line = numbers.line();
        let lumens_per_lamp = numbers.number("the lumens per lamp")?;
        if lumens_per_lamp < 0.0 && lumens_per_lamp != -1.0 {
            return Err(numbers.error_at(
                lumens_line,
                format!("lumens per lamp is {lumens_per_lamp}: positive, or -1 for absolute photometry"),
            ));
        }
        let multiplier_line = numbers.line();
        let multiplier = numbers.number("the candela multiplier")?;
        if multiplier < 0.0 {
            return Err(numbers.error_at(multiplier_line, format!("candela multiplier {multiplier} is negative")));
        }
        let n_vertical = numbers.integer("the number of vertical angles", 1, i64::from(u32::MAX))? as usize;
        let n_horizontal = numbers.integer("the number of horizontal angles", 1, i64::from(u32::MAX))? as usize;
        let type_line = numbers.line();
        let photometric_type = numbers.integer("the photometric type", 1, 3)?;
        if photometric_type != 1 {
            let name = if photometric_type == 2 { "B" } else { "A" };
            return Err(numbers.error_at(
                type_line,
                format!("photometric type {photometric_type} ({name}) is not read; only type 1 (C)"),
            ));
        }
        let units = numbers.integer("the units type", 1, 2)?;
        let scale = if units == 1 { FOOT } else { 1.0 };
        let width = numbers.number("the width of the luminous opening")? * scale;
        let length = numbers.number("the length of the luminous opening")? * scale;
        let height = numbers.number("the height of the luminous opening")? * scale;
        let ballast_factor = numbers.number("the ballast factor")?;
        let file_generation_type = numbers.number("the file generation type")?;
        let input_watts = numbers.number("the input watts")?;

        // Angles and candela values.
        let vertical_line = numbers.line();
        let vertical = numbers.array(n_vertical, "vertical angles")?;
        check_angles(&numbers, &vertical, n_vertical, "vertical", 0.0, 180.0)?;
        let horizontal_line = numbers.line();
        let horizontal = numbers.array(n_horizontal, "horizontal angles")?;
        check_angles(&numbers, &horizontal, n_horizontal, "horizontal", 0.0, 360.0)?;
        let symmetry = horizontal_symmetry(&horizontal)
            .ok_or_else(|| numbers.error_at(horizontal_line, format!(
                "horizontal angles from {}° to {}° fit no type C symmetry (0 alone, 0–90, 0–180, 90–270, or 0 to above 180)",
                horizontal[0], horizontal[n_horizontal - 1]
            )))?;
        let Some(count) = n_vertical.checked_mul(n_horizontal) else {
            return Err(numbers.error_at(vertical_line, "the numbers of angles are too large"));
        };
        let candela = numbers.array(count, "candela values")?;
        let lines_of_candela: Vec<usize> = numbers.lines_of_last(count).collect();
        if let Some(k) = candela.iter().position(|v| *v < 0.0) {
            return Err(numbers.error_at(
                lines_of_candela[k],
                format!(
                    "candela value {} (horizontal angle {}°, vertical angle {}°) is negative",
                    candela[k],
                    horizontal[k / n_vertical],
                    vertical[k % n_vertical]
                ),
            ));
        }
        if numbers.remaining() > 0 {
            let extra = numbers.remaining();
            return Err(numbers.error_at(numbers.line(), format!(
                "{extra} more values after the {count} candela values ({n_vertical} vertical × {n_horizontal} horizontal angles)"
            )));
        }

        let c_angles = if symmetry == Symmetry::Rotational { vec![0.0] } else { horizontal };
        let values = candela.into_iter().map(|v| v * multiplier).collect();
        let distribution = IntensityDistribution::new(symmetry, c_angles, vertical, values)
            .map_err(|e| Error::photometry_at_line(path, vertical_line, e.to_string()))?;
        Ok(IesFile {
            version: version.unwrap_or(IesVersion::Lm63_1986),
            keywords,
            tilt,
            lamp_count,
            lumens_per_lamp,
            opening: LuminousOpening { width, length, height },
            ballast_factor,
            file_generation_type,
            input_watts,
            distribution,
        })
    }

    /// The file's text in LM-63-2019, lines ending in CR LF. A distribution symmetric about the
    /// C90–C270 plane is written with all planes from 0° to 360° (2019 has no 90–270 form); one
    /// without symmetry gets its 360° plane (a copy of 0°) where it lacks one.
    pub fn to_lm63_2019(&self) -> Result<String> {
        let bad = |m: String| Err(Error::InvalidParameter(format!("IES LM-63-2019: {m}")));
        for required in REQUIRED_KEYWORDS {
            if self.keyword(required).map_or(true, |v| v.trim().is_empty()) {
                return bad(format!("the keyword [{required}] is required"));
            }
        }
        let d = &self.distribution;
        let gammas = d.gamma_angles();
        let (g0, gn) = (gammas[0], gammas[gammas.len() - 1]);
        let near = |a: f64, b: f64| (a - b).abs() <= ANGLE_TOLERANCE;
        if !(near(g0, 0.0) || near(g0, 90.0)) || !(near(gn, 90.0) || near(gn, 180.0)) || gammas.len() < 2 {
            return bad(format!("type C vertical angles run from 0° or 90° to 90° or 180°, not {g0}° to {gn}°"));
        }
        if !(self.lumens_per_lamp > 0.0 || self.lumens_per_lamp == -1.0) {
            return bad(format!(
                "lumens per lamp {} must be positive, or -1 for absolute photometry",
                self.lumens_per_lamp
            ));
        }

        // Horizontal angles and their planes.
        let unfolded;
        let d = match d.symmetry() {
            Symmetry::PlaneC90C270 => {
                unfolded = d.to_no_symmetry();
                &unfolded
            }
            _ => d,
        };
        let mut horizontal: Vec<f64> = d.c_angles().to_vec();
        let mut planes: Vec<&[f64]> = (0..horizontal.len()).map(|i| d.plane(i)).collect();
        if d.symmetry() == Symmetry::None && !near(horizontal[horizontal.len() - 1], 360.0) {
            horizontal.push(360.0);
            planes.push(d.plane(0));
        }

        let mut out = String::new();
        let mut line = |s: &str| {
            out.push_str(s);
            out.push_str("\r\n");
        };
        line("IES:LM-63-2019");
        for (name, value) in &self.keywords {
            for text in keyword_lines(name, value)? {
                line(&text);
            }
        }
        match &self.tilt {
            None => line("TILT=NONE"),
            Some(t) => {
                if t.angles.len() != t.factors.len() || !(1..=3).contains(&t.lamp_to_luminaire_geometry) {
                    return bad("tilt data need geometry 1–3 and as many factors as angles".into());
                }
                line("TILT=INCLUDE");
                line(&t.lamp_to_luminaire_geometry.to_string());
                line(&t.angles.len().to_string());
                wrap(&t.angles, &mut line);
                wrap(&t.factors, &mut line);
            }
        }
        let o = &self.opening;
        line(&format!(
            "{} {} 1 {} {} 1 2 {} {} {}",
            self.lamp_count,
            format_number(self.lumens_per_lamp),
            gammas.len(),
            horizontal.len(),
            format_number(o.width),
            format_number(o.length),
            format_number(o.height)
        ));
        line(&format!(
            "{} {:.5} {}",
            format_number(self.ballast_factor),
            self.file_generation_type,
            format_number(self.input_watts)
        ));
        wrap(gammas, &mut line);
        wrap(&horizontal, &mut line);
        for plane in planes {
            wrap(plane, &mut line);
        }
        Ok(out)
    }

    /// Writes the file in LM-63-2019 (see [`to_lm63_2019`](Self::to_lm63_2019)).
    pub fn write(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        let text = self.to_lm63_2019()?;
        crate::io::write_atomically(path, text.as_bytes())
    }
}

/// The value after `TILT=` (blanks allowed around `=`), if this is the tilt line.
fn tilt_line(line: &str) -> Option<&str> {
    let rest = line.get(..4).filter(|head| head.eq_ignore_ascii_case("TILT")).map(|_| &line[4..])?;
    rest.trim_start().strip_prefix('=').map(str::trim)
}

/// `[NAME] value` split in two.
fn keyword_line(line: &str) -> Option<(&str, &str)> {
    let rest = line.strip_prefix('[')?;
    let end = rest.find(']')?;
    Some((&rest[..end], rest[end + 1..].trim()))
}

/// The lines of one keyword: `[NAME] first line`, then `[MORE] ...` for each further line of the value
/// and wherever a line would pass 256 characters.
fn keyword_lines(name: &str, value: &str) -> Result<Vec<String>> {
    let bad = |m: String| Err(Error::InvalidParameter(format!("IES LM-63-2019: keyword [{name}]: {m}")));
    let known = KEYWORDS.contains(&name) || (name.starts_with('_') && name.len() > 1);
    if !known || !name.bytes().all(|b| b.is_ascii_uppercase() || b.is_ascii_digit() || b == b'_') {
        return bad("not an LM-63-2019 keyword (user keywords begin with '_')".into());
    }
    if value.chars().any(|c| (c as u32) < 0x20 && c != '\n' && c != '\t') {
        return bad("the value holds control characters".into());
    }
    let mut out = Vec::new();
    for (k, text) in value.split('\n').enumerate() {
        let tag = if k == 0 { format!("[{name}]") } else { "[MORE]".to_string() };
        let room = 256 - tag.len() - 1;
        let chars: Vec<char> = text.trim_end().chars().collect();
        if chars.is_empty() {
            out.push(tag);
            continue;
        }
        for (p, piece) in chars.chunks(room).enumerate() {
            let tag = if k == 0 && p == 0 { format!("[{name}]") } else { "[MORE]".to_string() };
            out.push(format!("{tag} {}", piece.iter().collect::<String>()));
        }
    }
    Ok(out)
}

/// `values` as lines of numbers separated by blanks, each at most [`LINE_WIDTH`] characters.
fn wrap(values: &[f64], line: &mut impl FnMut(&str)) {
    let mut current = String::new();
    for v in values {
        let s = format_number(*v);
        if !current.is_empty() && current.len() + 1 + s.len() > LINE_WIDTH {
            line(&current);
            current.clear();
        }
        if !current.is_empty() {
            current.push(' ');
        }
        current.push_str(&s);
    }
    if !current.is_empty() {
        line(&current);
    }
}

/// Angles (the last `count` numbers read) must increase strictly and lie in [min, max] degrees.
fn check_angles(numbers: &Numbers, angles: &[f64], count: usize, what: &str, min: f64, max: f64) -> Result<()> {
    let lines: Vec<usize> = numbers.lines_of_last(count).collect();
    for (k, a) in angles.iter().enumerate() {
        if *a < min || *a > max {
            return Err(numbers.error_at(lines[k], format!("{what} angle {a}° is outside [{min}°, {max}°]")));
        }
        if k > 0 && *a <= angles[k - 1] {
            return Err(numbers.error_at(
                lines[k],
                format!("{what} angles must increase: {}° (value {k}) is followed by {a}°", angles[k - 1]),
            ));
        }
    }
    Ok(())
}

/// The symmetry that type C horizontal angles stand for (LM-63-2002 § "horizontal angles", and the
/// 90–270 form of LM-63-1995).
fn horizontal_symmetry(h: &[f64]) -> Option<Symmetry> {
    let near = |a: f64, b: f64| (a - b).abs() <= ANGLE_TOLERANCE;
    let (first, last) = (h[0], h[h.len() - 1]);
    if h.len() == 1 {
        return Some(Symmetry::Rotational);
    }
    if near(first, 0.0) {
        if near(last, 90.0) {
            return Some(Symmetry::Quadrant);
        }
        if near(last, 180.0) {
            return Some(Symmetry::PlaneC0C180);
        }
        if last > 180.0 && last <= 360.0 + ANGLE_TOLERANCE {
            return Some(Symmetry::None);
        }
    }
    (near(first, 90.0) && near(last, 270.0)).then_some(Symmetry::PlaneC90C270)
}

#[cfg(test)]
mod tests;
