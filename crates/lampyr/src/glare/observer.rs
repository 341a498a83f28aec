//! What an observer in a scene sees of its luminaires: each one's term of the UGR sum, from the
//! light scene the illuminance is computed in (its occluders shade the luminaires too).
//!
//! - A point source with a luminous area: L = I / A_p and ω = A_p / r² ([`GlareLuminaire`]), if
//!   the segment from the eye to its photometric centre is clear.
//! - A lamp mesh (a group of the scene's source triangles): its luminance is that of its
//!   surface, L = M / π for the exitance M leaving it (the flux-weighted mean where M varies), and
//!   L ω is the illuminance E⊥ it gives at the eye on the plane facing it, computed as every
//!   illuminance is (the lamp's self-shadowing and every occluder included); so
//!   L² ω = L E⊥, exact for a surface of uniform luminance seen within a small solid angle. Its
//!   position index is that of the centroid of its emitting triangles.

use std::ops::Range;

use super::luminous::LuminousShape;
use super::position::ViewFrame;
use super::ugr::{GlareLuminaire, GlareTerm};
use crate::bvh::{offset_ray_origin, Ray};
use crate::geometry::DVec3;
use crate::lighting::{illuminance, IlluminanceParams, LightScene};
use crate::progress::Silent;
use crate::Result;

/// An observer: the eye and its line of sight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Observer {
    /// The eye, m.
    pub eye: DVec3,
    /// Its line of sight and vertical.
    pub view: ViewFrame,
}

/// The term of each of `scene`'s point sources (`shapes[k]` the luminous area of source k), or
/// `None` where it does not count (out of the field, hidden, dark towards the eye).
pub fn point_source_terms(scene: &LightScene, shapes: &[LuminousShape], observer: &Observer) -> Vec<Option<GlareTerm>> {
    scene
        .point_sources
        .iter()
        .zip(shapes)
        .map(|(s, &shape)| {
            let term = GlareLuminaire {
                position: s.position,
                distribution: &s.distribution,
                orientation: s.orientation,
                shape,
            }
            .term(observer.eye, &observer.view)?;
            let to = s.position - observer.eye;
            let origin = offset_ray_origin(observer.eye, to.normalize_or_zero());
            let ray = Ray { origin, dir: s.position - origin };
            (!scene.scene.bvh.any_hit(&ray, 1.0 - 1e-9)).then_some(term)
        })
        .collect()
}

/// The term of each lamp mesh, `lamps[k]` the range of its source triangles in `scene`. The
/// scene is lent back as it was (its exitance and point sources restored).
pub fn lamp_terms(
    scene: &mut LightScene,
    lamps: &[Range<usize>],
    observer: &Observer,
    params: &IlluminanceParams,
) -> Result<Vec<Option<GlareTerm>>> {
    let exitance = scene.exitance().to_vec();
    let point_sources = std::mem::take(&mut scene.point_sources);
    let result = (|| {
        let mut terms = Vec::with_capacity(lamps.len());
        for range in lamps {
            terms.push(lamp_term(scene, &exitance, range.clone(), observer, params)?);
        }
        Ok(terms)
    })();
    scene.point_sources = point_sources;
    scene.set_exitance(&exitance)?;
    result
}

fn lamp_term(
    scene: &mut LightScene,
    exitance: &[f64],
    range: Range<usize>,
    observer: &Observer,
    params: &IlluminanceParams,
) -> Result<Option<GlareTerm>> {
    let (mut flux, mut flux_m, mut centroid) = (0.0, 0.0, DVec3::ZERO);
    for t in range.clone() {
        let m = exitance[t];
        if m > 0.0 {
            let a = scene.source.areas[t];
            flux += m * a;
            flux_m += m * m * a;
            centroid += m * a * scene.source.centroids[t];
        }
    }
    if flux.is_nan() || flux <= 0.0 {
        return Ok(None);
    }
    let centroid = centroid / flux;
    let to = centroid - observer.eye;
    let Some(position_index) = observer.view.position_index(to) else {
        return Ok(None);
    };
    let luminance = flux_m / flux / std::f64::consts::PI;
    let only: Vec<f64> = (0..exitance.len()).map(|t| if range.contains(&t) { exitance[t] } else { 0.0 }).collect();
    scene.set_exitance(&only)?;
    let e = illuminance(scene, &[(observer.eye, to.normalize())], params, &Silent)?[0];
    Ok((e > 0.0).then(|| GlareTerm { luminance, solid_angle: e / luminance, position_index }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formfactor::test_scenes::rectangle;
    use crate::glare::unified_glare_rating;
    use crate::lighting::{PointSource, SurfaceSource};
    use crate::photometry::IntensityDistribution;

    #[test]
    fn a_flat_lamp_mesh_rates_as_the_same_luminaire_given_by_its_photometry() {
        // A 0.5 m square of 1000 lm facing down at z = 2, 3 m ahead of an eye at z = 0: as a mesh,
        // and as a point source with the square's Lambertian intensity I = L A cos γ and area.
        let mesh = rectangle(-0.25, 2.75, 0.25, 3.25, 2.0, 4, true);
        let m = 1000.0 / 0.25;
        let exitance = vec![m; mesh.len()];
        let mut scene = LightScene::new(&[SurfaceSource { mesh: &mesh, exitance: &exitance }], &[], vec![]).unwrap();
        let observer = Observer { eye: DVec3::ZERO, view: ViewFrame::new(DVec3::Y).unwrap() };
        let params = IlluminanceParams::default();
        let whole: Vec<Range<usize>> = std::iter::once(0..mesh.len()).collect();
        let lamp = lamp_terms(&mut scene, &whole, &observer, &params).unwrap()[0].unwrap();
        assert_eq!(scene.exitance(), &exitance[..]);
        let l = m / std::f64::consts::PI;
        let cosine = IntensityDistribution::from_fn(crate::photometry::Symmetry::Rotational, 0.0, 1.0, |_, g| {
            if g < 90.0 {
                l * 0.25 * g.to_radians().cos()
            } else {
                0.0
            }
        })
        .unwrap();
        let shape = LuminousShape::Rectangle { length: 0.5, width: 0.5, sides: [0.0; 4] };
        let point = PointSource {
            name: "p".into(),
            position: DVec3::new(0.0, 3.0, 2.0),
            distribution: cosine,
            orientation: None,
        };
        let points = LightScene::new(&[], &[], vec![point]).unwrap();
        let p = point_source_terms(&points, &[shape], &observer)[0].unwrap();
        assert!((lamp.luminance / l - 1.0).abs() < 1e-12);
        // The cosine on a 1° grid, interpolated: 3e-5 off.
        assert!((p.luminance / l - 1.0).abs() < 1e-4, "{} {l}", p.luminance);
        // The mesh's solid angle is exact; the point source's, A_p / r² from its centre, is the
        // small-source approximation CIE 117 makes: 0.24 % apart here (0.009 UGR).
        assert!((lamp.solid_angle / p.solid_angle - 1.0).abs() < 0.01, "{} {}", lamp.solid_angle, p.solid_angle);
        assert_eq!(lamp.position_index, p.position_index);
        let (a, b) = (unified_glare_rating(10.0, [lamp]).unwrap(), unified_glare_rating(10.0, [p]).unwrap());
        assert!((a - b).abs() < 0.05, "{a} {b}");
    }

    #[test]
    fn a_hidden_luminaire_does_not_count() {
        let d = IntensityDistribution::uniform(500.0).unwrap();
        let shape = LuminousShape::Rectangle { length: 0.3, width: 0.3, sides: [0.0; 4] };
        let point =
            PointSource { name: "p".into(), position: DVec3::new(0.0, 3.0, 2.0), distribution: d, orientation: None };
        // A screen across the segment from the eye to the luminaire.
        let screen = rectangle(-1.0, 1.0, 1.0, 2.0, 1.0, 1, true);
        let observer = Observer { eye: DVec3::ZERO, view: ViewFrame::new(DVec3::Y).unwrap() };
        let open = LightScene::new(&[], &[], vec![point.clone()]).unwrap();
        assert!(point_source_terms(&open, &[shape], &observer)[0].is_some());
        let shaded = LightScene::new(&[], &[&screen], vec![point]).unwrap();
        assert_eq!(point_source_terms(&shaded, &[shape], &observer)[0], None);
    }
}
