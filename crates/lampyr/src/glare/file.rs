//! A luminaire as a glare source from its photometric file: its intensity (cd) and its luminous
//! area, both from the file, for scene files, the command line and Python alike.

use std::path::Path;

use super::luminous::LuminousShape;
use crate::photometry::{IesFile, IntensityDistribution, LdtFile, PhotometryFormat};
use crate::{Error, Result};

/// What a glare computation needs of a luminaire's file.
#[derive(Clone, Debug, PartialEq)]
pub struct GlareFile {
    /// Luminous intensity, cd, as [`crate::photometry::read_luminaire`] reads it.
    pub distribution: IntensityDistribution,
    /// The luminous area the file gives.
    pub shape: LuminousShape,
    /// The luminaire's name as the file gives it (may be empty).
    pub name: String,
}

/// Reads an IES or EULUMDAT file as a glare source. A file that gives no luminous area (an IES
/// opening of 0 × 0 × 0, a EULUMDAT area of 0 mm) is refused: its luminance, I / A_p, is unknown.
/// Ray files give none either.
pub fn read_glare_luminaire(path: &Path) -> Result<GlareFile> {
    let refuse = |location: &str, message: &str| Error::Photometry {
        path: path.to_path_buf(),
        location: Some(location.into()),
        message: message.into(),
    };
    let (distribution, shape, name) = match PhotometryFormat::of(path) {
        Some(PhotometryFormat::Ies) => {
            let file = IesFile::read(path)?;
            let shape = LuminousShape::from_ies(&file.opening, path)?;
            let name = file.keyword("LUMINAIRE").or_else(|| file.keyword("LUMCAT")).unwrap_or_default().to_string();
            let shape = shape.ok_or_else(|| {
                refuse(
                    "the luminous opening (width, length, height)",
                    "0 × 0 × 0 m is a point: UGR needs the luminous area the luminance I / A_p comes from",
                )
            })?;
            (file.luminaire_distribution(), shape, name)
        }
        Some(PhotometryFormat::Eulumdat) => {
            let file = LdtFile::read(path)?;
            let shape = LuminousShape::from_eulumdat(&file.luminous_area).ok_or_else(|| {
                refuse(
                    "the length of the luminous area (line 16)",
                    "0 mm gives no luminous area: UGR needs the area the luminance I / A_p comes from",
                )
            })?;
            (file.luminous_intensity()?, shape, file.luminaire_name.clone())
        }
        _ => {
            return Err(Error::Photometry {
                path: path.to_path_buf(),
                location: None,
                message: "UGR needs an .ies (IES LM-63) or .ldt (EULUMDAT) file, which give the luminous area".into(),
            })
        }
    };
    Ok(GlareFile { distribution, shape, name })
}
