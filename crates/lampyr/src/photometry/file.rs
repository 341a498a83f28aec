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
/// far field, its rays binned every [`RAY_FILE_STEP_DEG`] in C and γ ([`RaySet::far_field`]).
pub fn read_luminaire(path: &Path) -> Result<IntensityDistribution> {
    match PhotometryFormat::of(path) {
        Some(PhotometryFormat::Ies) => IesFile::read(path).map(|f| f.luminaire_distribution()),
        Some(PhotometryFormat::Eulumdat) => LdtFile::read(path)?.luminous_intensity(),
        Some(PhotometryFormat::RayFile) => {
            RaySet::read(path)?.far_field(RAY_FILE_STEP_DEG, RAY_FILE_STEP_DEG).map(|(d, _)| d)
        }
        None => {
            Err(Error::Photometry { path: path.to_path_buf(), location: None, message: format!("expected {FORMATS}") })
        }
    }
}
