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
    /// The luminous area the file gives, or why it gives none lampyr can use (an IES opening of
    /// 0 × 0 × 0 or of a shape LM-63 does not list, a EULUMDAT area of 0 mm, a ray file).
    pub shape: std::result::Result<LuminousShape, String>,
    /// The luminaire's name as the file gives it (may be empty).
    pub name: String,
    /// The luminaire's flux the file declares, lm, where it declares one: a EULUMDAT file's lamp
    /// flux × LORL (the distribution's own integral may differ from it).
    pub declared_flux: Option<f64>,
}

/// Reads a photometric file ([`read_luminaire`]'s formats) with the luminous area it gives.
pub fn read_luminaire_with_area(path: &Path) -> Result<GlareFile> {
    match PhotometryFormat::of(path) {
        Some(PhotometryFormat::Ies) => {
            let file = IesFile::read(path)?;
            let name = file.keyword("LUMINAIRE").or_else(|| file.keyword("LUMCAT")).unwrap_or_default().to_string();
            Ok(GlareFile {
                shape: LuminousShape::from_ies(&file.opening),
                distribution: file.luminaire_distribution(),
                name,
                declared_flux: None,
            })
        }
        Some(PhotometryFormat::Eulumdat) => {
            let file = LdtFile::read(path)?;
            Ok(GlareFile {
                shape: LuminousShape::from_eulumdat(&file.luminous_area)
                    .ok_or_else(|| "its luminous area (line 16) is 0 mm long".to_string()),
                distribution: file.luminous_intensity()?,
                name: file.luminaire_name.clone(),
                declared_flux: file.lamp_sets.first().map(|s| s.total_flux * file.light_output_ratio / 100.0),
            })
        }
        _ => Ok(GlareFile {
            distribution: read_luminaire(path)?,
            shape: Err("a ray file gives no luminous area".to_string()),
            name: String::new(),
            declared_flux: None,
        }),
    }
}

/// What a luminaire without a luminous area lacks, after the reason, for messages.
pub const NO_LUMINOUS_AREA: &str =
    "UGR needs the luminous area its luminance I / A_p comes from (an .ies file's luminous opening, a \
     .ldt file's luminous area)";

/// Reads an IES or EULUMDAT file as a glare source, its luminous area required.
pub fn read_glare_luminaire(path: &Path) -> Result<(GlareFile, LuminousShape)> {
    let file = read_luminaire_with_area(path)?;
    match file.shape.clone() {
        Ok(shape) => Ok((file, shape)),
        Err(why) => Err(Error::Photometry {
            path: path.to_path_buf(),
            location: None,
            message: format!("{why}: {NO_LUMINOUS_AREA}"),
        }),
    }
}
