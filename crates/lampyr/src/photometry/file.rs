//! A luminaire's intensity distribution from a file of any photometric format lampyr reads, told
//! by its extension: one function for scene files, the command line and Python.

use std::path::Path;

use super::tm25::RaySet;
use super::{IesFile, IntensityDistribution, LdtFile};
use crate::{Error, Result};

/// C and γ step (degrees) of the far field binned from a ray file's rays.
pub const RAY_FILE_STEP_DEG: f64 = 5.0;

/// The photometric formats, by extension (case-insensitive).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PhotometryFormat {
    /// IES LM-63 (.ies).
    Ies,
    /// EULUMDAT (.ldt).
    Eulumdat,
    /// IES TM-25 ray file (.tm25ray).
    RayFile,
}

impl PhotometryFormat {
    /// The format of `path` by its extension, or `None`.
    pub fn of(path: &Path) -> Option<Self> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "ies" => Some(PhotometryFormat::Ies),
            "ldt" => Some(PhotometryFormat::Eulumdat),
            "tm25ray" => Some(PhotometryFormat::RayFile),
            _ => None,
        }
    }
}

/// What the formats are, for messages.
pub const FORMATS: &str = "an .ies (IES LM-63), .ldt (EULUMDAT) or .TM25RAY (IES TM-25) file";

/// The luminous intensity (cd) of a luminaire's photometric file: an IES file's candela ×
/// multiplier × ballast factor; a EULUMDAT file's cd/klm × its lamps' flux / 1000; a ray file's
/// far field, its rays binned every [`RAY_FILE_STEP_DEG`] in C and γ ([`RaySet::far_field`]). A
/// ray file whose rays carry radiant flux only is scaled to the luminous flux its header gives,
/// and refused without one.
pub fn read_luminaire(path: &Path) -> Result<IntensityDistribution> {
    match PhotometryFormat::of(path) {
        Some(PhotometryFormat::Ies) => IesFile::read(path).map(|f| f.luminaire_distribution()),
        Some(PhotometryFormat::Eulumdat) => LdtFile::read(path)?.luminous_intensity(),
        Some(PhotometryFormat::RayFile) => {
            let set = RaySet::read(path)?;
            let (d, _) = set.far_field(RAY_FILE_STEP_DEG, RAY_FILE_STEP_DEG)?;
            if set.flux_column().1 {
                return Ok(d);
            }
            let (lm, watts) = (set.header.luminous_flux as f64, set.source_flux());
            if !(lm > 0.0 && lm.is_finite() && watts > 0.0) {
                return Err(Error::Photometry {
                    path: path.to_path_buf(),
                    location: None,
                    message: "its rays carry radiant flux (W) only and its header gives no luminous flux \
                              (4.7.1.4): it cannot be a luminaire's photometry in cd"
                        .into(),
                });
            }
            // The radiant distribution, scaled to the luminous flux: one spectrum in every direction.
            Ok(d.scaled(lm / watts))
        }
        None => {
            Err(Error::Photometry { path: path.to_path_buf(), location: None, message: format!("expected {FORMATS}") })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::DVec3;
    use crate::photometry::tm25::LuminousRays;

    #[test]
    fn a_radiometric_ray_file_takes_its_headers_luminous_flux_or_is_refused() {
        // Rays straight down and sideways; as written, photometric.
        let origins = vec![DVec3::ZERO; 4];
        let directions = vec![DVec3::NEG_Z, DVec3::NEG_Z, DVec3::X, DVec3::Y];
        let flux = vec![0.25; 4];
        let rays = LuminousRays { origins: &origins, directions: &directions, flux: &flux };
        let mut set = RaySet::luminous(rays, Default::default(), String::new()).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("lamp.TM25RAY");
        set.write(&path).unwrap();
        let d = read_luminaire(&path).unwrap();
        // Four rays in 5° bins: the bilinear distribution through them holds about their 1 lm.
        assert!(d.total_flux() > 0.5 && d.total_flux() < 1.5, "{}", d.total_flux());
        // The same rays as radiant flux (1 W in all), the header giving 500 lm: the distribution
        // keeps its shape and carries 500 lm.
        set.header.known.luminous_flux = false;
        set.header.known.radiant_flux = true;
        set.header.radiant_flux = 1.0;
        set.header.luminous_flux = 500.0;
        set.write(&path).unwrap();
        let radiant = read_luminaire(&path).unwrap();
        assert!((radiant.total_flux() - 500.0 * d.total_flux()).abs() < 1e-9 * 500.0, "{}", radiant.total_flux());
        assert!((radiant.intensity_at(0.0, 0.0) - 500.0 * d.intensity_at(0.0, 0.0)).abs() < 1e-6);
        // Without a luminous flux in the header it is no luminaire in cd.
        set.header.luminous_flux = f32::NAN;
        set.write(&path).unwrap();
        let e = read_luminaire(&path).unwrap_err().to_string();
        assert!(e.contains("lamp.TM25RAY: its rays carry radiant flux (W) only"), "{e}");
        let e = read_luminaire(&dir.path().join("lamp.txt")).unwrap_err().to_string();
        assert!(
            e.ends_with("lamp.txt: expected an .ies (IES LM-63), .ldt (EULUMDAT) or .TM25RAY (IES TM-25) file"),
            "{e}"
        );
    }
}
