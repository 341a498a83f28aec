//! The IES and EULUMDAT files of a lamp that lampyr computed (no measurement), made in one place
//! so that every command writes the same keywords, lamp data and luminous dimensions: the issue
//! date, the lamps' input power where it is known, and the emitting surface's size: a vertical
//! cylinder for a lamp round in plan (a spiral, a globe; IES LM-63-2019 §5.10: negative width and
//! length give a round opening's diameter; EULUMDAT: a round luminous area has width 0), else a
//! box (a panel, a straight tube, a mesh from a file): its length along C0–C180 (x), its width
//! along C90–C270 (y), its height (z).

use std::time::{SystemTime, UNIX_EPOCH};

use super::eulumdat::{LampSet, LdtFile, LuminaireDimensions, LuminousArea};
use super::ies::{file_generation_type, IesFile, LuminousOpening};
use super::IntensityDistribution;
use crate::geometry::DVec3;
use crate::Result;

/// What the files say of a computed lamp.
#[derive(Clone, Debug, PartialEq)]
pub struct ComputedLamp {
    /// The lamp's name (its surfaces' names).
    pub name: String,
    /// Flux leaving the emitter, lm (W for radiometric work).
    pub flux: f64,
    /// The unit of `flux` as the IES `LAMP` keyword writes it ("lm").
    pub flux_unit: String,
    /// Input power of the lamps, W, where it is known (a preset's); `None` writes 0.
    pub input_watts: Option<f64>,
    /// Size of the bounding box of the emitting triangles, m (x, y across, z along the lamp's axis).
    pub size_m: DVec3,
    /// Whether the emitter is round in plan (written as a vertical cylinder, else as a box).
    pub round: bool,
    /// The issue date, `YYYY-MM-DD` ([`today`] by default).
    pub issue_date: String,
}

impl ComputedLamp {
    /// The diameter (across, m) and height (m) of the vertical cylinder that holds the emitter.
    fn cylinder(&self) -> (f64, f64) {
        (self.size_m.x.max(self.size_m.y), self.size_m.z)
    }

    /// The IES LM-63-2019 file of distribution `d`.
    pub fn ies(&self, d: &IntensityDistribution) -> IesFile {
        let mut ies = IesFile::new(d.clone());
        ies.set_keyword("TEST", "computed by lampyr (no measurement)");
        ies.set_keyword("TESTLAB", "lampyr");
        ies.set_keyword("ISSUEDATE", self.issue_date.clone());
        ies.set_keyword("MANUFAC", "lampyr lamp model");
        ies.set_keyword("LUMINAIRE", self.name.clone());
        ies.set_keyword("LAMP", format!("{}, {:.1} {}", self.name, self.flux, self.flux_unit));
        ies.file_generation_type = file_generation_type::COMPUTER_SIMULATION;
        let (diameter, height) = self.cylinder();
        ies.opening = if diameter <= 0.0 {
            LuminousOpening::POINT
        } else if self.round {
            LuminousOpening::vertical_cylinder(diameter, height)
        } else {
            LuminousOpening { width: self.size_m.y, length: self.size_m.x, height: self.size_m.z }
        };
        ies.input_watts = self.input_watts.unwrap_or(0.0);
        ies
    }

    /// The EULUMDAT file of distribution `d`, named `file_name` inside it.
    pub fn ldt(&self, d: &IntensityDistribution, file_name: &str) -> Result<LdtFile> {
        let set = LampSet {
            count: 1,
            lamp_type: self.name.clone(),
            total_flux: self.flux,
            colour: String::new(),
            colour_rendering: String::new(),
            wattage: self.input_watts.unwrap_or(0.0),
        };
        let mut ldt = LdtFile::new(d, set)?;
        ldt.company = "lampyr".into();
        ldt.luminaire_name = self.name.clone();
        ldt.file_name = file_name.into();
        ldt.date_user = format!("{} lampyr {}", self.issue_date, env!("CARGO_PKG_VERSION"));
        let (diameter, height) = self.cylinder();
        // Round: the diameter as the length and width 0.
        let (length, width) = if self.round { (diameter, 0.0) } else { (self.size_m.x, self.size_m.y) };
        let (length, width, h_mm) = (length * 1e3, width * 1e3, height * 1e3);
        ldt.luminaire = LuminaireDimensions { length, width, height: h_mm };
        ldt.luminous_area = LuminousArea { length, width, heights: [h_mm; 4] };
        Ok(ldt)
    }
}

/// The size (m) of the box around the emitting surface's `points` and whether it is round in plan:
/// every point within 2 % more than half the larger side of the footprint's centre (a square's
/// corners lie √2 times that far).
pub fn luminous_size(points: impl IntoIterator<Item = DVec3>) -> (DVec3, bool) {
    let points: Vec<DVec3> = points.into_iter().collect();
    if points.is_empty() {
        return (DVec3::ZERO, false);
    }
    let bounds = crate::geometry::Aabb::from_points(points.iter().copied());
    let size = bounds.max - bounds.min;
    let centre = 0.5 * (bounds.min + bounds.max);
    let radius = 0.5 * size.x.max(size.y);
    let farthest = points.iter().map(|p| (p.x - centre.x).hypot(p.y - centre.y)).fold(0.0, f64::max);
    (size, radius > 0.0 && farthest <= 1.02 * radius)
}

/// Today's date (UTC) as `YYYY-MM-DD`.
pub fn today() -> String {
    date_of_days(SystemTime::now().duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs() / 86_400) as i64)
}

/// The date (`YYYY-MM-DD`) `days` after 1970-01-01.
pub(crate) fn date_of_days(days: i64) -> String {
    let (y, m, d) = civil_from_days(days);
    format!("{y:04}-{m:02}-{d:02}")
}

/// The proleptic Gregorian date of `days` since 1970-01-01 (Hinnant's `civil_from_days`).
fn civil_from_days(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    (yoe + era * 400 + i64::from(m <= 2), m, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn days_give_their_dates() {
        assert_eq!(civil_from_days(0), (1970, 1, 1));
        assert_eq!(civil_from_days(11_016), (2000, 2, 29));
        assert_eq!(civil_from_days(20_808), (2026, 12, 21));
        assert_eq!(civil_from_days(-1), (1969, 12, 31));
        let t = today();
        assert!(t.len() == 10 && t.as_bytes()[4] == b'-' && t.as_bytes()[7] == b'-', "{t}");
    }

    #[test]
    fn both_files_give_the_same_power_date_and_dimensions() {
        let d = IntensityDistribution::uniform(100.0).unwrap();
        let lamp = ComputedLamp {
            name: "tube".into(),
            flux: 1256.6,
            flux_unit: "lm".into(),
            input_watts: Some(23.0),
            size_m: DVec3::new(0.06, 0.05, 0.12),
            round: true,
            issue_date: "2026-12-21".into(),
        };
        let ies = lamp.ies(&d);
        assert_eq!(ies.input_watts, 23.0);
        assert_eq!((ies.opening.width, ies.opening.length, ies.opening.height), (-0.06, -0.06, 0.12));
        assert!(ies.keywords.iter().any(|(k, v)| k == "ISSUEDATE" && v == "2026-12-21"));
        let ldt = lamp.ldt(&d, "lamp.ldt").unwrap();
        assert_eq!(ldt.lamp_sets[0].wattage, 23.0);
        assert!((ldt.luminous_area.length - 60.0).abs() < 1e-9 && ldt.luminous_area.width == 0.0);
        assert!(ldt.luminous_area.heights.iter().all(|h| (h - 120.0).abs() < 1e-9));
        assert!((ldt.luminaire.length - 60.0).abs() < 1e-9 && (ldt.luminaire.height - 120.0).abs() < 1e-9);
        assert!(ldt.date_user.starts_with("2026-12-21"));
        // A panel of 0.6 m along x by 0.3 m along y is a rectangle in both files, not a disc.
        let panel = ComputedLamp { size_m: DVec3::new(0.6, 0.3, 0.0), round: false, ..lamp };
        let o = panel.ies(&d).opening;
        assert_eq!((o.width, o.length, o.height), (0.3, 0.6, 0.0));
        let ldt = panel.ldt(&d, "panel.ldt").unwrap();
        assert!((ldt.luminous_area.length - 600.0).abs() < 1e-9 && (ldt.luminous_area.width - 300.0).abs() < 1e-9);
        assert!((ldt.luminaire.width - 300.0).abs() < 1e-9);
    }

    #[test]
    fn a_disc_is_round_and_a_square_is_not() {
        let ring = (0..64).map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 64.0;
            DVec3::new(0.03 * a.cos(), 0.03 * a.sin(), 0.1 * (k % 2) as f64)
        });
        let (size, round) = luminous_size(ring);
        assert!(round && (size.x - 0.06).abs() < 1e-12 && (size.z - 0.1).abs() < 1e-12, "{size}");
        let square = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)].map(|(x, y)| DVec3::new(x, y, 2.0));
        assert_eq!(luminous_size(square), (DVec3::new(1.0, 1.0, 0.0), false));
        assert_eq!(luminous_size([]), (DVec3::ZERO, false));
    }
}
