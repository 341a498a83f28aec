//! `[[ray_source]]`: an IES TM-25 ray file as a light source, its rays placed in the scene and
//! followed to what they meet first (`lampyr::lighting::ray_source`): the receivers get the
//! source's near field as the file records it, the radiosity patches its light. A ray source
//! lights receivers of planar illuminance and has no luminance to rate for glare.

use super::locate::Context;
use super::raw::{RawRaySource, RawScene};
use super::setup::RaySourceSetup;
use super::surface::rotation;
use lampyr::geometry::DVec3;
use lampyr::lighting::ray_source::PlacedRays;
use lampyr::lighting::Quantity;
use lampyr::photometry::tm25::RaySet;
use lampyr::Result;

/// Checks a ray source's keys, and what it cannot go with.
pub(crate) fn check_ray_source(r: &RawRaySource, key: &str, scene: &RawScene, cx: &Context) -> Result<()> {
    let at = |name: &str| format!("{key}.{name}");
    if r.name.trim().is_empty() {
        return Err(cx.error(&at("name"), "must not be empty"));
    }
    let extension = std::path::Path::new(&r.file).extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    if extension.as_deref() != Some("tm25ray") {
        return Err(cx.error(&at("file"), format!("expected an IES TM-25 ray file (.TM25RAY), got {:?}", r.file)));
    }
    let mut numbers: Vec<(String, f64)> = Vec::new();
    numbers.extend(r.position_m.iter().enumerate().map(|(i, v)| (format!("position_m[{i}]"), *v)));
    numbers.extend(r.rotate_deg.iter().enumerate().map(|(i, v)| (format!("rotate_deg[{i}]"), *v)));
    if let Some((name, v)) = numbers.iter().find(|(_, v)| !v.is_finite()) {
        return Err(cx.error(&at(name), format!("must be a finite number, got {v}")));
    }
    if let Some(flux) = r.flux_lm {
        if !(flux.is_finite() && flux > 0.0) {
            return Err(cx.error(&at("flux_lm"), format!("must be positive, got {flux}")));
        }
    }
    if !scene.observer.is_empty() {
        return Err(cx.error(
            key,
            "a ray source gives no luminance to rate, and the scene has observers: give the luminaire as a \
             point_source with an .ies or .ldt file for glare",
        ));
    }
    Ok(())
}

/// Reads and places a checked ray source.
pub(crate) fn build_ray_source(r: &RawRaySource, key: &str, cx: &Context) -> Result<RaySourceSetup> {
    let path = cx.resolve(&r.file);
    let at_file = |e: lampyr::Error| cx.error(&format!("{key}.file"), e.to_string());
    let set = RaySet::read(&path).map_err(at_file)?;
    let rays = PlacedRays::place(
        &set,
        DVec3::from_array(r.position_m),
        rotation(r.rotate_deg),
        r.flux_lm,
        &path.display().to_string(),
    )
    .map_err(at_file)?;
    Ok(RaySourceSetup { name: r.name.clone(), file: path, rays })
}

/// With ray sources, every receiver must measure planar illuminance: rays land on cells.
pub(crate) fn check_receivers(scene: &RawScene, quantities: &[Quantity], cx: &Context) -> Result<()> {
    if scene.ray_source.is_empty() {
        return Ok(());
    }
    if let Some(i) = quantities.iter().position(|q| *q != Quantity::Planar) {
        return Err(cx.error(
            &format!("receiver[{i}].quantity"),
            "the ray sources' rays land on a receiver's cells, which measures planar illuminance only: \
             not with [[ray_source]]",
        ));
    }
    Ok(())
}
