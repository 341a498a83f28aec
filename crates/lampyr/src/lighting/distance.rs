//! Near field against far field: where a lamp starts to act as a point source.
//!
//! Along a ray from the centre c of the emitters' bounding sphere in direction ω, a receiver at
//! distance d facing the lamp gets E_near(d) from the full lamp (self-occlusion included) and, by the
//! inverse-square law with the lamp's own far-field intensity, E_far(d) = I(ω) / d². The photometric
//! distance is the distance beyond which |E_far / E_near − 1| stays within a tolerance (1%), taken
//! over the sampled distances and the worst of the directions.

use super::focused::FocusedView;
use super::illuminance::{illuminance, IlluminanceParams};
use super::intensity::intensity_towards;
use super::sources::LightScene;
use crate::geometry::{DMat3, DVec3};
use crate::photometry::direction;
use crate::progress::Silent;
use crate::Result;

/// Near and far field along one direction.
#[derive(Clone, Debug, serde::Serialize)]
pub struct DistanceCurve {
    /// Direction in the photometric frame, degrees.
    pub c_deg: f64,
    pub gamma_deg: f64,
    /// Far-field intensity towards the direction, cd.
    pub intensity_cd: f64,
    /// Distances from the centre of the emitters, m.
    pub distance_m: Vec<f64>,
    /// Illuminance from the full lamp on a receiver facing it, lx.
    pub near_field_lx: Vec<f64>,
    /// I / d², lx.
    pub far_field_lx: Vec<f64>,
    /// Smallest sampled distance beyond which |far / near − 1| ≤ tolerance, m (`None`: not reached).
    pub photometric_distance_m: Option<f64>,
    /// Whether the lamp sends (next to) no light this way: a far-field intensity of at most 10⁻⁶
    /// of its mean, Φ/(4π) (towards a base that hides the tube, behind a panel). Such a direction
    /// does not count towards the lamp's photometric distance, its range or its worst direction.
    pub dark: bool,
}

/// The photometric distance study.
#[derive(Clone, Debug, serde::Serialize)]
pub struct PhotometricDistance {
    pub tolerance: f64,
    pub curves: Vec<DistanceCurve>,
    /// The largest of the lit directions' distances, m (`None` if one was not reached, or none is
    /// lit).
    pub photometric_distance_m: Option<f64>,
}

impl PhotometricDistance {
    /// The direction that sets the photometric distance: the lit one whose own distance is the
    /// largest (`None` if a direction did not reach it).
    pub fn worst_direction(&self) -> Option<&DistanceCurve> {
        let reached = self.photometric_distance_m?;
        self.curves.iter().find(|c| !c.dark && c.photometric_distance_m == Some(reached))
    }

    /// The smallest and the largest of the lit directions' distances, m (`None` if a direction did
    /// not reach it, or none is lit).
    pub fn range_m(&self) -> Option<(f64, f64)> {
        let lit = self.curves.iter().filter(|c| !c.dark);
        let (low, high) = lit.clone().try_fold((f64::INFINITY, 0.0f64), |(low, high), c| {
            c.photometric_distance_m.map(|d| (low.min(d), high.max(d)))
        })?;
        (lit.count() > 0).then_some((low, high))
    }
}

/// Samples near and far field at `samples` distances spaced geometrically from 1.5 R to 200 R
/// (R the radius of the emitters' bounding sphere) along each direction `(C, γ)` of the
/// photometric frame (taken into the world by `orientation`).
pub fn photometric_distance(
    scene: &LightScene,
    directions: &[(f64, f64)],
    orientation: Option<DMat3>,
    samples: usize,
    tolerance: f64,
    params: &IlluminanceParams,
) -> Result<PhotometricDistance> {
    let (centre, radius) = scene.emitter_bounds();
    let samples = samples.max(2);
    let (first, last) = (1.5 * radius, 200.0 * radius);
    let distances: Vec<f64> =
        (0..samples).map(|k| first * (last / first).powf(k as f64 / (samples - 1) as f64)).collect();
    let rotation = orientation.unwrap_or(DMat3::IDENTITY);
    let flux = scene.emitted_flux();
    crate::lighting::check_tolerance(params.tolerance)?;
    let mut view = FocusedView::with_tolerance(params.resolution, params.tolerance);
    let mut curves = Vec::new();
    for &(c, gamma) in directions {
        let omega: DVec3 = rotation * direction(c, gamma);
        let intensity = intensity_towards(&mut view, scene, omega);
        let points: Vec<(DVec3, DVec3)> = distances.iter().map(|&d| (centre + omega * d, -omega)).collect();
        let near = illuminance(scene, &points, params, &Silent)?;
        let far: Vec<f64> = distances.iter().map(|d| intensity / (d * d)).collect();
        // The first distance from which every farther sample agrees.
        let mut reached = None;
        for k in (0..samples).rev() {
            // Agreement within the tolerance, or darkness in both (towards a base that hides the
            // tube): below 10⁻⁶ of the illuminance of the whole flux spread evenly at that distance.
            let dark = 1e-6 * flux / (4.0 * std::f64::consts::PI * distances[k] * distances[k]);
            let ok = (far[k] - near[k]).abs() <= tolerance * near[k].max(far[k]) || near[k].max(far[k]) <= dark;
            if !ok {
                break;
            }
            reached = Some(distances[k]);
        }
        curves.push(DistanceCurve {
            c_deg: c,
            gamma_deg: gamma,
            intensity_cd: intensity,
            distance_m: distances.clone(),
            near_field_lx: near,
            far_field_lx: far,
            photometric_distance_m: reached,
            dark: intensity <= 1e-6 * flux / (4.0 * std::f64::consts::PI),
        });
    }
    let mut study = PhotometricDistance { tolerance, curves, photometric_distance_m: None };
    // The largest of the lit directions' distances: the top of their range.
    study.photometric_distance_m = study.range_m().map(|(_, high)| high);
    Ok(study)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curve(c_deg: f64, gamma_deg: f64, photometric_distance_m: Option<f64>) -> DistanceCurve {
        DistanceCurve {
            c_deg,
            gamma_deg,
            intensity_cd: 1.0,
            distance_m: vec![],
            near_field_lx: vec![],
            far_field_lx: vec![],
            photometric_distance_m,
            dark: false,
        }
    }

    #[test]
    fn the_worst_direction_and_the_range_over_directions() {
        let curves = vec![curve(0.0, 0.0, Some(0.5)), curve(0.0, 90.0, Some(2.5)), curve(90.0, 90.0, Some(1.0))];
        let study = PhotometricDistance { tolerance: 0.01, curves, photometric_distance_m: Some(2.5) };
        let worst = study.worst_direction().unwrap();
        assert_eq!((worst.c_deg, worst.gamma_deg), (0.0, 90.0));
        assert_eq!(study.range_m(), Some((0.5, 2.5)));
        // One direction not reached: no worst direction, no range.
        let mut open = study.clone();
        open.curves.push(curve(0.0, 180.0, None));
        open.photometric_distance_m = None;
        assert!(open.worst_direction().is_none());
        assert_eq!(open.range_m(), None);
        // A dark direction (behind the lamp's base) does not count, whatever its distance.
        let mut dark = study.clone();
        dark.curves.push(DistanceCurve { dark: true, ..curve(0.0, 180.0, Some(0.1)) });
        assert_eq!(dark.range_m(), Some((0.5, 2.5)));
        assert_eq!(dark.worst_direction().map(|c| c.gamma_deg), Some(90.0));
        dark.curves.retain(|c| c.dark);
        assert_eq!(dark.range_m(), None);
    }
    use crate::lamp::{Resolution, SpiralCfl, TUBE_OBJECT};
    use crate::lighting::intensity::intensity_distribution;
    use crate::lighting::interception::{interception, InterceptionParams};
    use crate::lighting::{illuminance, LightScene, SurfaceSource};
    use crate::primitives;
    use crate::progress::Silent;

    fn spiral_scene() -> (crate::Mesh, LightScene) {
        let mut lamp = SpiralCfl::preset("15W").unwrap();
        lamp.resolution = Resolution::around(8);
        let mesh = lamp.mesh().unwrap();
        let tube = mesh.objects.iter().position(|o| o.name == TUBE_OBJECT).unwrap() as u32;
        let emitting: Vec<bool> = mesh.triangle_object.iter().map(|&o| o == tube).collect();
        let exitance = crate::lighting::uniform_exitance(&mesh, &emitting, 1000.0).unwrap();
        let scene = LightScene::new(&[SurfaceSource { mesh: &mesh, exitance: &exitance }], &[], vec![]).unwrap();
        (mesh, scene)
    }

    #[test]
    fn a_closed_sphere_around_a_lamp_receives_what_escapes_it() {
        let (mesh, scene) = spiral_scene();
        let (centre, _) = scene.emitter_bounds();
        // An inward geodesic sphere around the whole lamp, base included (light that reaches the
        // base has not escaped), with the illuminance at its triangles' centroids.
        let reach = mesh.vertices.iter().map(|v| (*v - centre).length()).fold(0.0, f64::max);
        let mut sphere = primitives::geodesic_sphere(1.5 * reach, 20).unwrap();
        sphere.flip();
        sphere.transform(glam::DMat4::from_translation(centre));
        let points: Vec<(DVec3, DVec3)> = (0..sphere.len())
            .map(|t| {
                let [a, b, c] = sphere.triangle(t);
                ((a + b + c) / 3.0, (b - a).cross(c - a).normalize())
            })
            .collect();
        let areas: Vec<f64> = (0..sphere.len())
            .map(|t| {
                let [a, b, c] = sphere.triangle(t);
                crate::geometry::triangle_area(a, b, c)
            })
            .collect();
        let e = illuminance(&scene, &points, &IlluminanceParams::default(), &Silent).unwrap();
        let received: f64 = e.iter().zip(&areas).map(|(e, a)| e * a).sum();
        let len = scene.source_len();
        let params = InterceptionParams { rays_per_patch: 16384, ..Default::default() };
        let black = interception(&scene, &vec![0.0; len], &vec![0.0; len], &params, &Silent).unwrap();
        let far = intensity_distribution(&scene, 10.0, 5.0, None, 192, 1e-3, &Silent).unwrap().total_flux();
        assert!((received / black.escaped_flux - 1.0).abs() < 1e-3, "{received} lm against {} lm", black.escaped_flux);
        assert!((far / black.escaped_flux - 1.0).abs() < 2e-3, "∮ I dω {far} lm against {} lm", black.escaped_flux);
    }

    #[test]
    fn far_away_the_lamp_is_a_point_source() {
        let (_, scene) = spiral_scene();
        let d = photometric_distance(
            &scene,
            &[(0.0, 45.0), (0.0, 90.0), (90.0, 120.0)],
            None,
            16,
            0.01,
            &IlluminanceParams::default(),
        )
        .unwrap();
        let (_, radius) = scene.emitter_bounds();
        for c in &d.curves {
            let reached = c.photometric_distance_m.expect("the point-source law holds far away");
            assert!(reached > 1.5 * radius && reached < 200.0 * radius);
            let (near, far) = (c.near_field_lx.last().unwrap(), c.far_field_lx.last().unwrap());
            assert!((far / near - 1.0).abs() < 2e-3, "at 200 R: {far} against {near}");
        }
        assert!(d.photometric_distance_m.is_some());
    }
}
