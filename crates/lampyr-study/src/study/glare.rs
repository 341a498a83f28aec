//! The glare stage of a study: the UGR of each observer (CIE 117) from every luminaire of the
//! scene, and the background luminance it is rated against: the one the scene states, else the
//! indirect light at the eye on the plane facing the line of sight (the radiosity solve's, the
//! lamps' own surfaces left out, L_b = E_ind / π), else the room's by CIE 190's flux transfer.

use std::ops::Range;

use super::interreflection::{self, InterreflectionResult};
use crate::scene_file::{ObserverSetup, SceneSetup};
use lampyr::geometry::DVec3;
use lampyr::glare::{
    lamp_terms, point_source_terms, room_background_luminance, unified_glare_rating, GlareTerm, LuminousShape,
    Observer, Reflectances, RoomLuminaire,
};
use lampyr::lighting::{IlluminanceParams, LightScene};
use lampyr::progress::{Progress, Silent};
use lampyr::{Error, Result};

/// Where an observer's background luminance came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BackgroundSource {
    /// The scene states it.
    Given,
    /// The indirect light at the eye from the radiosity solve.
    Radiosity,
    /// The room's walls by CIE 190's flux transfer.
    RoomFluxTransfer,
}

impl BackgroundSource {
    /// Its name in reports.
    pub fn name(self) -> &'static str {
        match self {
            BackgroundSource::Given => "given",
            BackgroundSource::Radiosity => "radiosity",
            BackgroundSource::RoomFluxTransfer => "room flux transfer (CIE 190)",
        }
    }
}

/// A luminaire an observer sees, with its term of the UGR sum.
#[derive(Clone, Debug, PartialEq)]
pub struct SeenLuminaire {
    pub name: String,
    pub term: GlareTerm,
}

/// An observer's rating.
#[derive(Clone, Debug, PartialEq)]
pub struct ObserverResult {
    pub setup: ObserverSetup,
    /// UGR; `None` where no luminaire is seen.
    pub ugr: Option<f64>,
    /// L_b, cd/m².
    pub background_luminance: f64,
    pub background_source: BackgroundSource,
    /// The luminaires that count, the largest term first.
    pub seen: Vec<SeenLuminaire>,
}

/// Rates every observer of `setup`. `lamps` names each lamp mesh and the range of its triangles
/// among `scene`'s source triangles.
pub fn rate_observers(
    setup: &SceneSetup,
    scene: &mut LightScene,
    lamps: &[(String, Range<usize>)],
    interreflection: Option<&InterreflectionResult>,
    params: &IlluminanceParams,
    progress: &dyn Progress,
) -> Result<Vec<ObserverResult>> {
    if setup.observers.is_empty() {
        return Ok(Vec::new());
    }
    progress.stage("glare", setup.observers.len() as u64);
    let shapes: Vec<LuminousShape> = setup
        .point_sources
        .iter()
        .map(|p| p.luminous_area.clone().map_err(|why| Error::InvalidParameter(format!("{:?}: {why}", p.name))))
        .collect::<Result<_>>()?;
    let ranges: Vec<Range<usize>> = lamps.iter().map(|(_, r)| r.clone()).collect();
    let mut out = Vec::with_capacity(setup.observers.len());
    let mut background_cache: Vec<(f64, f64)> = Vec::new();
    for o in &setup.observers {
        if progress.cancelled() {
            return Err(Error::Cancelled);
        }
        let observer = Observer { eye: o.eye, view: o.view };
        let points = point_source_terms(scene, &shapes, &observer);
        let meshes = lamp_terms(scene, &ranges, &observer, params)?;
        let names = setup.point_sources.iter().map(|p| p.name.clone()).chain(lamps.iter().map(|(n, _)| n.clone()));
        let mut seen: Vec<SeenLuminaire> = names
            .zip(points.into_iter().chain(meshes))
            .filter_map(|(name, term)| term.map(|term| SeenLuminaire { name, term }))
            .collect();
        seen.sort_by(|a, b| b.term.weight().total_cmp(&a.term.weight()));
        let (background_luminance, background_source) = match background_cache.iter().find(|(z, _)| *z == o.eye.z) {
            // The room's flux transfer depends on the eye's height only.
            Some((_, b)) if o.background_luminance.is_none() && interreflection.is_none() => {
                (*b, BackgroundSource::RoomFluxTransfer)
            }
            _ => {
                let found = background(setup, o, interreflection)?;
                if found.1 == BackgroundSource::RoomFluxTransfer {
                    background_cache.push((o.eye.z, found.0));
                }
                found
            }
        };
        if !(background_luminance.is_finite() && background_luminance > 0.0) {
            let why = if background_luminance.is_finite() {
                "UGR needs a lit background: walls and ceiling that reflect"
            } else {
                "the interreflection has no end where every surface reflects all it receives"
            };
            return Err(Error::InvalidParameter(format!(
                "observer {:?}: the background luminance is {background_luminance} cd/m² (by the {}): {why}",
                o.name,
                background_source.name()
            )));
        }
        let ugr = unified_glare_rating(background_luminance, seen.iter().map(|s| s.term));
        out.push(ObserverResult { setup: o.clone(), ugr, background_luminance, background_source, seen });
        progress.advance(1);
    }
    Ok(out)
}

fn background(
    setup: &SceneSetup,
    o: &ObserverSetup,
    interreflection: Option<&InterreflectionResult>,
) -> Result<(f64, BackgroundSource)> {
    if let Some(b) = o.background_luminance {
        return Ok((b, BackgroundSource::Given));
    }
    if let Some(inter) = interreflection {
        // One point: the stage's progress counts observers.
        let e = interreflection::gather_planar(inter, &[(o.eye, o.view.sight)], &Silent)?[0];
        return Ok((e / std::f64::consts::PI, BackgroundSource::Radiosity));
    }
    let Some(room) = &setup.room else {
        return Err(Error::InvalidParameter(format!("observer {:?} has no background luminance", o.name)));
    };
    let high = room.origin + DVec3::new(room.room.length, room.room.width, room.room.height);
    let rho = Reflectances {
        ceiling: room.room.ceiling_reflectance,
        walls: room.room.wall_reflectance,
        floor: room.room.floor_reflectance,
    };
    let luminaires: Vec<RoomLuminaire> = setup
        .point_sources
        .iter()
        .map(|p| RoomLuminaire { position: p.position, distribution: &p.distribution, rotation: p.rotation })
        .collect();
    let b = room_background_luminance(room.origin, high, rho, o.eye.z, &luminaires)
        .map_err(|e| Error::InvalidParameter(format!("observer {:?}: {e}", o.name)))?;
    Ok((b, BackgroundSource::RoomFluxTransfer))
}
