//! Point sources: a uniform intensity, or the distribution of an IES or EULUMDAT file, optionally
//! rescaled to a flux and turned.

use super::locate::Context;
use super::raw::RawPointSource;
use super::setup::PointSourceSetup;
use super::surface::rotation;
use super::validate::photometry_format;
use crate::geometry::DVec3;
use crate::photometry::{IesFile, IntensityDistribution, LdtFile};
use crate::Result;

/// The luminous intensity (cd) a checked point source asks for: I uniform, or the file's luminaire
/// distribution (an IES file's candela values × multiplier × ballast factor; a EULUMDAT file's
/// cd/klm × its lamps' flux / 1000), scaled by Φ_asked / Φ_file when `flux_lm` is given.
fn distribution(source: &RawPointSource, key: &str, cx: &Context) -> Result<IntensityDistribution> {
    let at = |name: &str| format!("{key}.{name}");
    let Some(file) = &source.photometry else {
        let intensity = source.intensity_cd.unwrap_or(0.0);
        return IntensityDistribution::uniform(intensity).map_err(|e| cx.error(&at("intensity_cd"), e.to_string()));
    };
    let path = cx.resolve(file);
    let read = match photometry_format(file) {
        Some(false) => IesFile::read(&path).map(|f| f.luminaire_distribution()),
        Some(true) => LdtFile::read(&path).and_then(|f| f.luminous_intensity()),
        None => return Err(cx.error(&at("photometry"), format!("expected an .ies or .ldt file, got {file:?}"))),
    };
    let distribution = read.map_err(|e| cx.error(&at("photometry"), e.to_string()))?;
    let Some(flux) = source.flux_lm else {
        return Ok(distribution);
    };
    let file_flux = distribution.total_flux();
    if !(file_flux > 0.0 && file_flux.is_finite()) {
        return Err(cx.error(&at("flux_lm"), format!("cannot rescale {file:?}: its distribution gives {file_flux} lm")));
    }
    Ok(distribution.scaled(flux / file_flux))
}

/// Builds a checked point source.
pub(crate) fn build_point_source(source: &RawPointSource, key: &str, cx: &Context) -> Result<PointSourceSetup> {
    Ok(PointSourceSetup {
        name: source.name.clone(),
        position: DVec3::from_array(source.position_m),
        distribution: distribution(source, key, cx)?,
        rotation: rotation(source.rotate_deg),
    })
}
