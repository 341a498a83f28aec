//! Point sources: a uniform intensity, or the distribution of an IES or EULUMDAT file or the far
//! field of a TM-25 ray file, optionally
//! rescaled to a flux and turned.

use super::locate::Context;
use super::raw::RawPointSource;
use super::setup::PointSourceSetup;
use super::surface::rotation;
use lampyr::geometry::DVec3;
use lampyr::glare::{read_luminaire_with_area, LuminousShape};
use lampyr::photometry::IntensityDistribution;
use lampyr::Result;

/// A point source's luminous area, or why it has none (for glare's messages).
pub(crate) type LuminousArea = std::result::Result<LuminousShape, String>;

/// The luminous intensity (cd) a checked point source asks for, I uniform or its file's, with the
/// luminous area its file gives.
fn distribution(source: &RawPointSource, key: &str, cx: &Context) -> Result<(IntensityDistribution, LuminousArea)> {
    match &source.photometry {
        Some(file) => read_distribution(file, source.flux_lm, key, cx),
        None => IntensityDistribution::uniform(source.intensity_cd.unwrap_or(0.0))
            .map(|d| (d, Err("a uniform intensity_cd gives no luminous area".to_string())))
            .map_err(|e| cx.error(&format!("{key}.intensity_cd"), e.to_string())),
    }
}

/// The luminaire distribution of the photometry file `file` ([`lampyr::photometry::read_luminaire`])
/// of the table at `key`, scaled by Φ_asked / Φ_file when `flux_lm` is given, with the luminous
/// area the file gives.
pub(crate) fn read_distribution(
    file: &str,
    flux_lm: Option<f64>,
    key: &str,
    cx: &Context,
) -> Result<(IntensityDistribution, LuminousArea)> {
    let at = |name: &str| format!("{key}.{name}");
    let read = read_luminaire_with_area(&cx.resolve(file)).map_err(|e| cx.error(&at("photometry"), e.to_string()))?;
    let (distribution, shape) = (read.distribution, read.shape);
    let Some(flux) = flux_lm else {
        return Ok((distribution, shape));
    };
    let file_flux = distribution.total_flux();
    if !(file_flux > 0.0 && file_flux.is_finite()) {
        return Err(cx.error(&at("flux_lm"), format!("cannot rescale {file:?}: its distribution gives {file_flux} lm")));
    }
    Ok((distribution.scaled(flux / file_flux), shape))
}

/// Builds a checked point source.
pub(crate) fn build_point_source(source: &RawPointSource, key: &str, cx: &Context) -> Result<PointSourceSetup> {
    let (distribution, luminous_area) = distribution(source, key, cx)?;
    Ok(PointSourceSetup {
        name: source.name.clone(),
        position: DVec3::from_array(source.position_m),
        distribution,
        rotation: rotation(source.rotate_deg),
        luminous_area,
    })
}

#[cfg(test)]
mod tests {
    use crate::scene_file::SceneFile;
    use lampyr::photometry::{ies::REQUIRED_KEYWORDS, IesFile, IntensityDistribution, Symmetry};

    #[test]
    fn photometry_files_are_read_beside_the_scene_and_rescaled() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("ies")).unwrap();
        // I = 100 (1 + cos γ) cd below the horizon and 0 above.
        let downlight = IntensityDistribution::from_fn(Symmetry::Rotational, 0.0, 5.0, |_, g| {
            if g <= 90.0 {
                100.0 * (1.0 + g.to_radians().cos())
            } else {
                0.0
            }
        })
        .unwrap();
        let mut ies = IesFile::new(downlight.clone());
        for keyword in REQUIRED_KEYWORDS {
            ies.set_keyword(keyword, "test");
        }
        ies.write(dir.path().join("ies/down.ies")).unwrap();
        let path = dir.path().join("scene.toml");
        let text = "[[point_source]]\nname = \"a\"\nposition_m = [0, 0, 3]\nphotometry = \"ies/down.ies\"\n\
                    [[point_source]]\nname = \"b\"\nposition_m = [1, 0, 3]\nphotometry = \"ies/down.ies\"\nflux_lm = 2000\nrotate_deg = [0, 90, 0]\n";
        std::fs::write(&path, text).unwrap();
        let scene = SceneFile::read(&path).unwrap().build().unwrap();
        let (a, b) = (&scene.point_sources[0], &scene.point_sources[1]);
        assert!((a.distribution.total_flux() - downlight.total_flux()).abs() < 1e-6 * downlight.total_flux());
        assert!((b.distribution.total_flux() - 2000.0).abs() < 1e-9);
        // 90° about y takes the nadir (−z) to −x.
        assert!((b.rotation * glam::DVec3::NEG_Z - glam::DVec3::NEG_X).length() < 1e-12);
        assert_eq!(b.position, glam::DVec3::new(1.0, 0.0, 3.0));

        // A missing file names the scene's line and key, then the file.
        let text = "[[point_source]]\nname = \"a\"\nposition_m = [0, 0, 3]\nphotometry = \"missing.ldt\"\n";
        std::fs::write(&path, text).unwrap();
        let err = SceneFile::read(&path).unwrap().build().unwrap_err().to_string();
        assert!(
            err.starts_with(&format!(
                "{}:4: point_source[0].photometry: {}",
                path.display(),
                dir.path().join("missing.ldt").display()
            )),
            "{err}"
        );
    }
}
