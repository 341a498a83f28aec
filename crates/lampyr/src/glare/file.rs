//! A luminaire's photometry with its luminous area, from its file: for scene files, the command
//! line and Python alike.

use std::path::Path;

use super::luminous::LuminousShape;
use crate::photometry::{read_luminaire, IesFile, IntensityDistribution, LdtFile, PhotometryFormat};
use crate::{Error, Result};

/// What a glare computation needs of a luminaire's file.
#[derive(Clone, Debug, PartialEq)]
pub struct GlareFile {
    /// Luminous intensity, cd, as [`read_luminaire`] reads it.
    pub distribution: IntensityDistribution,
    /// The luminous area the file gives; `None` where it gives none (an IES opening of
    /// 0 × 0 × 0, a EULUMDAT area of 0 mm, a ray file).
    pub shape: Option<LuminousShape>,
    /// The luminaire's name as the file gives it (may be empty).
    pub name: String,
}

/// Reads a photometric file ([`read_luminaire`]'s formats) with the luminous area it gives.
pub fn read_luminaire_with_area(path: &Path) -> Result<GlareFile> {
    match PhotometryFormat::of(path) {
        Some(PhotometryFormat::Ies) => {
            let file = IesFile::read(path)?;
            let name = file.keyword("LUMINAIRE").or_else(|| file.keyword("LUMCAT")).unwrap_or_default().to_string();
            Ok(GlareFile {
                shape: LuminousShape::from_ies(&file.opening, path)?,
                distribution: file.luminaire_distribution(),
                name,
            })
        }
        Some(PhotometryFormat::Eulumdat) => {
            let file = LdtFile::read(path)?;
            Ok(GlareFile {
                shape: LuminousShape::from_eulumdat(&file.luminous_area),
                distribution: file.luminous_intensity()?,
                name: file.luminaire_name.clone(),
            })
        }
        _ => Ok(GlareFile { distribution: read_luminaire(path)?, shape: None, name: String::new() }),
    }
}

/// Why a luminaire without a luminous area cannot be rated, for messages.
pub const NO_LUMINOUS_AREA: &str =
    "gives no luminous area, and UGR needs the area its luminance I / A_p comes from (an .ies file's \
     luminous opening, a .ldt file's luminous area)";

/// Reads an IES or EULUMDAT file as a glare source, its luminous area required.
pub fn read_glare_luminaire(path: &Path) -> Result<(GlareFile, LuminousShape)> {
    let file = read_luminaire_with_area(path)?;
    match file.shape {
        Some(shape) => Ok((file, shape)),
        None => Err(Error::Photometry { path: path.to_path_buf(), location: None, message: NO_LUMINOUS_AREA.into() }),
    }
}
