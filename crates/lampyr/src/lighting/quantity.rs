//! What a measuring point measures: the illuminance on a plane (its own, or a vertical one facing a
//! direction), or the cylindrical and semi-cylindrical illuminance of EN 12464-1 and EN 13201-2.
//! One specification for scene files (`quantity`, `facing`), the command line (`--quantity`,
//! `--facing`) and Python (`quantity=`, `facing=`).
//!
//! With ω the unit direction from the point towards the light, L(ω) the luminance seen along it,
//! ω_h its horizontal part (z is up) and f̂ a horizontal unit facing direction,
//!
//! - planar, on the point's normal n̂: E = ∫ L max(n̂·ω, 0) dω;
//! - vertical, facing f̂: E_v = ∫ L max(f̂·ω, 0) dω, the planar illuminance of a vertical plane;
//! - cylindrical: E_z = (1/π) ∫ L |ω_h| dω, the mean illuminance on the curved surface of a
//!   vanishingly small vertical cylinder (EN 12464-1:2021, 3.1.x; for a point source of intensity
//!   I at distance d, E_z = I sin γ / (π d²), γ the angle of the light from the vertical);
//! - semi-cylindrical, facing f̂: E_sz = (1/π) ∫ L (|ω_h| + f̂·ω_h) dω, the mean illuminance on the
//!   curved half of such a cylinder that faces f̂ (EN 13201-2; for a point source
//!   E_sz = I (1 + cos α) sin γ / (π d²), α the horizontal angle between f̂ and the light).
//!
//! Point sources get these kernels exactly (E = I(−ω) w(ω) / d², with a shadow ray). Surfaces that
//! shine (lamp meshes, and the room's surfaces in a radiosity study) are measured on vertical
//! planes and averaged: the mean illuminance on a cylinder is the mean of the vertical
//! illuminances round it, E_z = (1/2π) ∮ E_v(φ) dφ, and the semi-cylinder's is the mean over its
//! half, E_sz = (1/π) ∫ E_v(φ) dφ over φ within 90° of f̂ ([`Quantity::planes`]). The midpoint rule
//! on [`AZIMUTHS`] (odd) directions leaves a relative error of at most Σ_j 2/(4j²K² − 1) ≈
//! π²/(12K²) = 8.6e-4 for the full cylinder (the kernel's Fourier series, max(cos φ, 0) = 1/π +
//! ½ cos φ + Σ_m a_2m cos 2mφ with |a_2m| = 2/(π(4m² − 1)): an odd K aliases only the harmonics
//! 2K, 4K, ...), and
//! at most [`SEMI_CYLINDRICAL_QUADRATURE`] for the half (measured over every angle of incidence
//! by `semi_cylindrical_quadrature_error_is_bounded` below).

use std::f64::consts::PI;

use super::illuminance::{illuminance_of, Illuminance, IlluminanceParams};
use super::sources::LightScene;
use crate::bvh::{offset_ray_origin, Ray};
use crate::geometry::DVec3;
use crate::photometry::point_source::intensity_towards;
use crate::progress::Progress;
use crate::{Error, Result};

/// Vertical planes round a point for the cylindrical and semi-cylindrical illuminance of surfaces.
pub const AZIMUTHS: usize = 31;
/// The largest error of the semi-cylindrical quadrature on [`AZIMUTHS`] planes, relative to what
/// the half would receive facing the light (6.2e-4 measured over every angle of incidence).
pub const SEMI_CYLINDRICAL_QUADRATURE: f64 = 1e-3;

/// What a measuring point measures.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Quantity {
    /// The illuminance on the point's own plane (its normal).
    #[default]
    Planar,
    /// The illuminance on a vertical plane facing a horizontal unit direction.
    Vertical { facing: DVec3 },
    /// The mean illuminance on a small vertical cylinder.
    Cylindrical,
    /// The mean illuminance on the half of a small vertical cylinder facing a horizontal unit
    /// direction.
    SemiCylindrical { facing: DVec3 },
}

/// The names of the quantities, as scene files, the command line and Python spell them.
pub const QUANTITY_NAMES: [&str; 4] = ["planar", "vertical", "cylindrical", "semi-cylindrical"];

impl Quantity {
    /// The quantity named `name` ([`QUANTITY_NAMES`]), facing `facing` where it needs one (made
    /// horizontal and unit); the message says what is wrong.
    pub fn new(name: &str, facing: Option<DVec3>) -> std::result::Result<Quantity, String> {
        let horizontal = || -> std::result::Result<DVec3, String> {
            let f = facing.ok_or_else(|| format!("the {name} illuminance needs a facing direction"))?;
            let h = DVec3::new(f.x, f.y, 0.0);
            if !f.is_finite() || h.length() <= 1e-9 * f.length() {
                return Err(format!(
                    "the facing direction must be finite and not vertical (it is made horizontal), got {:?}",
                    f.to_array()
                ));
            }
            Ok(h.normalize())
        };
        let q = match name {
            "planar" => Quantity::Planar,
            "vertical" => Quantity::Vertical { facing: horizontal()? },
            "cylindrical" => Quantity::Cylindrical,
            "semi-cylindrical" => Quantity::SemiCylindrical { facing: horizontal()? },
            _ => return Err(format!("unknown quantity {name:?} (expected {})", QUANTITY_NAMES.join(", "))),
        };
        if facing.is_some() && matches!(q, Quantity::Planar | Quantity::Cylindrical) {
            return Err(format!("the {name} illuminance takes no facing direction"));
        }
        Ok(q)
    }

    /// The quantity's name ([`QUANTITY_NAMES`]).
    pub fn name(&self) -> &'static str {
        match self {
            Quantity::Planar => "planar",
            Quantity::Vertical { .. } => "vertical",
            Quantity::Cylindrical => "cylindrical",
            Quantity::SemiCylindrical { .. } => "semi-cylindrical",
        }
    }

    /// The horizontal unit direction it faces, where it has one.
    pub fn facing(&self) -> Option<DVec3> {
        match *self {
            Quantity::Vertical { facing } | Quantity::SemiCylindrical { facing } => Some(facing),
            _ => None,
        }
    }

    /// The weight w(ω) of light arriving from the unit direction `omega` (towards the light) at
    /// a point of unit normal `normal`: E = ∫ L w dω.
    pub fn kernel(&self, normal: DVec3, omega: DVec3) -> f64 {
        let horizontal = DVec3::new(omega.x, omega.y, 0.0);
        match *self {
            Quantity::Planar => normal.dot(omega).max(0.0),
            Quantity::Vertical { facing } => facing.dot(omega).max(0.0),
            Quantity::Cylindrical => horizontal.length() / PI,
            Quantity::SemiCylindrical { facing } => (horizontal.length() + facing.dot(horizontal)) / PI,
        }
    }

    /// The planes (unit normals) and weights whose weighted sum of planar illuminances gives this
    /// quantity from surfaces at a point of unit normal `normal`.
    pub fn planes(&self, normal: DVec3) -> Vec<(DVec3, f64)> {
        let round = |from: f64, span: f64| -> Vec<(DVec3, f64)> {
            (0..AZIMUTHS)
                .map(|k| {
                    let phi = from + span * (k as f64 + 0.5) / AZIMUTHS as f64;
                    (DVec3::new(phi.cos(), phi.sin(), 0.0), 1.0 / AZIMUTHS as f64)
                })
                .collect()
        };
        match *self {
            Quantity::Planar => vec![(normal, 1.0)],
            Quantity::Vertical { facing } => vec![(facing, 1.0)],
            Quantity::Cylindrical => round(0.0, 2.0 * PI),
            Quantity::SemiCylindrical { facing } => round(facing.y.atan2(facing.x) - 0.5 * PI, PI),
        }
    }

    /// How many planes [`Quantity::planes`] gives a point.
    pub fn planes_per_point(&self) -> usize {
        match self {
            Quantity::Planar | Quantity::Vertical { .. } => 1,
            Quantity::Cylindrical | Quantity::SemiCylindrical { .. } => AZIMUTHS,
        }
    }

    /// The relative error of the quadrature over [`Quantity::planes`] (0 where there is none).
    pub fn quadrature_error(&self) -> f64 {
        match self {
            Quantity::Planar | Quantity::Vertical { .. } => 0.0,
            Quantity::Cylindrical => cylindrical_quadrature_error(),
            Quantity::SemiCylindrical { .. } => SEMI_CYLINDRICAL_QUADRATURE,
        }
    }
}

/// The bound on the relative error of the cylinder's quadrature: Σ_j |a_2jK| / a_0 =
/// Σ_j 2/(4j²K² − 1) ≈ π²/(12K²), 8.6e-4 for K = 31.
fn cylindrical_quadrature_error() -> f64 {
    let k2 = (AZIMUTHS * AZIMUTHS) as f64;
    (1..=10_000).map(|j| 2.0 / (4.0 * (j * j) as f64 * k2 - 1.0)).sum()
}

/// The point sources' light at `x` (of unit normal `normal`) by the quantity's exact kernel, lx.
/// Shadow rays start just off the point's plane (a grid on a wall does not shade itself).
fn point_sources(scene: &LightScene, quantity: &Quantity, x: DVec3, normal: DVec3) -> f64 {
    let origin = offset_ray_origin(x, normal);
    let mut e = 0.0;
    for s in &scene.point_sources {
        let Some((intensity, omega, d2)) = intensity_towards(s.position, &s.distribution, s.orientation, x) else {
            continue;
        };
        let value = intensity * quantity.kernel(normal, omega) / d2;
        if value > 0.0 && !scene.scene.bvh.any_hit(&Ray { origin, dir: s.position - origin }, 1.0 - 1e-9) {
            e += value;
        }
    }
    e
}

/// `quantity` (lx) at each `(position, unit normal)` of `points` from every emitter of `scene`,
/// with the estimated error of each value (the planes' errors weighted, plus the quadrature's).
pub fn quantity_illuminance(
    scene: &LightScene,
    points: &[(DVec3, DVec3)],
    quantity: &Quantity,
    params: &IlluminanceParams,
    progress: &dyn Progress,
) -> Result<Illuminance> {
    if let Some(f) = quantity.facing() {
        if !(f.z == 0.0 && (f.length() - 1.0).abs() < 1e-9) {
            return Err(Error::InvalidParameter(format!("the facing direction must be horizontal and unit, got {f}")));
        }
    }
    if *quantity == Quantity::Planar {
        return illuminance_of(scene, points, params, true, progress);
    }
    let (planes, weights) = expand(quantity, points);
    let surfaces = illuminance_of(scene, &planes, params, false, progress)?;
    let values = combine(&surfaces.values, &weights);
    let errors = surfaces.errors.map(|errors| {
        // The quadrature's bound is relative to the value for the cylinder, and to what the half
        // would receive facing the light, 2/π of the largest vertical illuminance, for the half.
        let q = quantity.quadrature_error();
        let scale: Vec<f64> = match quantity {
            Quantity::SemiCylindrical { .. } => surfaces
                .values
                .chunks(weights.len())
                .map(|planes| 2.0 / PI * planes.iter().copied().fold(0.0, f64::max))
                .collect(),
            _ => values.clone(),
        };
        combine(&errors, &weights).iter().zip(&scale).map(|(e, s)| e + q * s).collect()
    });
    let values = values.iter().zip(points).map(|(v, &(x, n))| v + point_sources(scene, quantity, x, n)).collect();
    Ok(Illuminance { values, errors })
}

/// Every point's planes, point after point, and the weights of one point's planes (the same for
/// every point).
pub fn expand(quantity: &Quantity, points: &[(DVec3, DVec3)]) -> (Vec<(DVec3, DVec3)>, Vec<f64>) {
    let weights: Vec<f64> = quantity.planes(DVec3::Z).iter().map(|p| p.1).collect();
    let planes =
        points.iter().flat_map(|&(x, n)| quantity.planes(n).into_iter().map(move |(normal, _)| (x, normal))).collect();
    (planes, weights)
}

/// The weighted sums of [`expand`]'s planes' `values`, one a point.
pub fn combine(values: &[f64], weights: &[f64]) -> Vec<f64> {
    values.chunks(weights.len()).map(|c| c.iter().zip(weights).map(|(v, w)| v * w).sum()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lighting::{PointSource, SurfaceSource};
    use crate::photometry::IntensityDistribution;
    use crate::progress::Silent;

    fn point_source_scene(at: DVec3, candela: f64) -> LightScene {
        let source = PointSource {
            name: "p".into(),
            position: at,
            distribution: IntensityDistribution::uniform(candela).unwrap(),
            orientation: None,
        };
        LightScene::new(&[], &[], vec![source]).unwrap()
    }

    #[test]
    fn point_sources_give_the_closed_forms() {
        // 1000 cd at (1, 2, 3); points at the origin and at (2, 0, 0.5).
        let s = DVec3::new(1.0, 2.0, 3.0);
        let scene = point_source_scene(s, 1000.0);
        let params = IlluminanceParams::default();
        for x in [DVec3::ZERO, DVec3::new(2.0, 0.0, 0.5)] {
            let d = s - x;
            let (d2, sin_g) = (d.length_squared(), d.truncate().length() / d.length());
            let facing = DVec3::new(1.0, 0.0, 0.0);
            let cos_a = d.truncate().normalize().dot(facing.truncate());
            let cases = [
                (Quantity::Cylindrical, 1000.0 * sin_g / (PI * d2)),
                (Quantity::SemiCylindrical { facing }, 1000.0 * (1.0 + cos_a) * sin_g / (PI * d2)),
                (Quantity::Vertical { facing }, 1000.0 * (d.x / d.length()).max(0.0) / d2),
                (Quantity::Planar, 1000.0 * (d.z / d.length()) / d2),
            ];
            for (q, want) in cases {
                let got = quantity_illuminance(&scene, &[(x, DVec3::Z)], &q, &params, &Silent).unwrap().values[0];
                assert!((got - want).abs() <= 1e-12 * want, "{} at {x}: {got} against {want}", q.name());
            }
        }
    }

    #[test]
    fn a_grid_on_a_wall_does_not_shade_itself() {
        // A wall in the plane x = 0 facing +x, points on it facing +x, a 1000 cd source at (2, 0.3, 2).
        let mut wall = crate::primitives::rectangle(4.0, 4.0, 3, 3).unwrap();
        wall.transform(glam::DMat4::from_rotation_y(std::f64::consts::FRAC_PI_2));
        let source = PointSource {
            name: "p".into(),
            position: DVec3::new(2.0, 0.3, 2.0),
            distribution: IntensityDistribution::uniform(1000.0).unwrap(),
            orientation: None,
        };
        let scene = LightScene::new(&[], &[&wall], vec![source]).unwrap();
        let facing = DVec3::X;
        let params = IlluminanceParams::default();
        for p in [DVec3::new(0.0, 0.0, 1.0), DVec3::new(0.0, -0.7, 0.4), DVec3::new(0.0, 0.5, 1.5)] {
            let d = DVec3::new(2.0, 0.3, 2.0) - p;
            let want = 1000.0 * d.x / d.length() / d.length_squared();
            let q = Quantity::Vertical { facing };
            let got = quantity_illuminance(&scene, &[(p, facing)], &q, &params, &Silent).unwrap().values[0];
            assert!((got - want).abs() <= 1e-12 * want, "{p}: {got} against {want}");
        }
    }

    /// The relative error of the planes' quadrature for light from one direction, against the kernel.
    fn quadrature_error(q: &Quantity, omega: DVec3) -> f64 {
        let exact = q.kernel(DVec3::Z, omega);
        let sum: f64 = q.planes(DVec3::Z).iter().map(|(n, w)| w * n.dot(omega).max(0.0)).sum();
        if exact > 0.0 {
            (sum - exact).abs() / exact
        } else {
            sum.abs()
        }
    }

    #[test]
    fn semi_cylindrical_quadrature_error_is_bounded() {
        let facing = DVec3::new(0.6, 0.8, 0.0);
        let (mut worst_full, mut worst_half): (f64, f64) = (0.0, 0.0);
        for i in 0..720 {
            let phi = (i as f64 + 0.37) * PI / 360.0;
            for gamma in [10.0f64, 45.0, 90.0, 150.0] {
                let g = gamma.to_radians();
                let omega = DVec3::new(g.sin() * phi.cos(), g.sin() * phi.sin(), -g.cos());
                worst_full = worst_full.max(quadrature_error(&Quantity::Cylindrical, omega));
                // Light from behind the semi-cylinder's edge gives a kernel near 0: count the
                // error relative to the largest kernel at this γ, the semi-cylinder's scale.
                let semi = Quantity::SemiCylindrical { facing };
                let scale = 2.0 * g.sin() / PI;
                let sum: f64 = semi.planes(DVec3::Z).iter().map(|(n, w)| w * n.dot(omega).max(0.0)).sum();
                worst_half = worst_half.max((sum - semi.kernel(DVec3::Z, omega)).abs() / scale);
            }
        }
        eprintln!("worst relative error: cylinder {worst_full:e}, half {worst_half:e}");
        assert!(worst_full <= Quantity::Cylindrical.quadrature_error(), "{worst_full}");
        assert!(worst_full > 0.5 * Quantity::Cylindrical.quadrature_error(), "the bound is tight: {worst_full}");
        assert!(worst_half <= SEMI_CYLINDRICAL_QUADRATURE, "{worst_half}");
        assert!(worst_half > 0.1 * SEMI_CYLINDRICAL_QUADRATURE, "the bound is tight: {worst_half}");
    }

    #[test]
    fn a_flat_emitter_cylindrical_light_matches_a_fine_integration() {
        // A 1 m square at z = 2 facing down, 1000 lm (M = 1000 lm/m², L = M/π); the point at
        // (1.5, 0, 0). E_z = (1/π) ∫ L |ω_h| dω, integrated on a 400 × 400 grid of the square
        // (dω = cos θ_s dA / r², θ_s at the emitter).
        let mut mesh = crate::primitives::rectangle(1.0, 1.0, 1, 1).unwrap();
        mesh.flip();
        mesh.transform(glam::DMat4::from_translation(DVec3::new(0.0, 0.0, 2.0)));
        let m = vec![1000.0; mesh.len()];
        let scene = LightScene::new(&[SurfaceSource { mesh: &mesh, exitance: &m }], &[], vec![]).unwrap();
        let x = DVec3::new(1.5, 0.0, 0.0);
        let facing = DVec3::new(-1.0, 0.0, 0.0);
        let n = 400;
        let (mut ez, mut esz, mut ev) = (0.0, 0.0, 0.0);
        for i in 0..n {
            for j in 0..n {
                let p = DVec3::new((i as f64 + 0.5) / n as f64 - 0.5, (j as f64 + 0.5) / n as f64 - 0.5, 2.0);
                let r = p - x;
                let omega = r.normalize();
                let d_omega = (omega.z) / r.length_squared() / (n * n) as f64;
                let l = 1000.0 / PI;
                let h = DVec3::new(omega.x, omega.y, 0.0);
                ez += l * h.length() / PI * d_omega;
                esz += l * (h.length() + facing.dot(h)) / PI * d_omega;
                ev += l * facing.dot(omega).max(0.0) * d_omega;
            }
        }
        let params = IlluminanceParams::default();
        let value = |q: Quantity| quantity_illuminance(&scene, &[(x, DVec3::Z)], &q, &params, &Silent).unwrap();
        let cyl = value(Quantity::Cylindrical);
        assert!((cyl.values[0] - ez).abs() < 1e-3 * ez, "{} against {ez}", cyl.values[0]);
        let semi = value(Quantity::SemiCylindrical { facing });
        assert!((semi.values[0] - esz).abs() < 2e-3 * esz, "{} against {esz}", semi.values[0]);
        let vertical = value(Quantity::Vertical { facing });
        assert!((vertical.values[0] - ev).abs() < 1e-4 * ev, "{} against {ev}", vertical.values[0]);
        assert_eq!(vertical.errors.as_ref().unwrap()[0], 0.0);
        assert!(cyl.errors.unwrap()[0] >= Quantity::Cylindrical.quadrature_error() * cyl.values[0]);
    }

    #[test]
    fn names_and_facings_are_checked() {
        assert_eq!(Quantity::new("cylindrical", None), Ok(Quantity::Cylindrical));
        let q = Quantity::new("semi-cylindrical", Some(DVec3::new(0.0, 3.0, 1.0))).unwrap();
        assert_eq!(q.facing(), Some(DVec3::Y));
        assert!(Quantity::new("vertical", None).unwrap_err().contains("needs a facing direction"));
        assert!(Quantity::new("vertical", Some(DVec3::Z)).unwrap_err().contains("not vertical"));
        assert!(Quantity::new("cylindrical", Some(DVec3::X)).unwrap_err().contains("takes no facing"));
        assert!(Quantity::new("spherical", None).unwrap_err().contains("unknown quantity \"spherical\""));
    }
}
