//! The far-field luminous intensity distribution of surface emitters, self-occlusion included.
//!
//! Seen from far away in direction ω, a Lambertian triangle t of luminance L_t = M_t / π sends
//! I_t(ω) = L_t A_t (n_t · ω) times the share of it that nothing hides, so
//!
//!   I(ω) = Σ_t (M_t / π) A_t max(n_t · ω, 0) v_t(ω),  cd,
//!
//! with v_t the visible share of the triangle seen from far away along ω: the focused view
//! ([`super::focused`]) from 10⁵ radii of the emitters' bounding sphere, where a triangle in full
//! view gets its exact projected area and one an occlusion boundary crosses its exact visible part.
//! ∮ I dω is the flux that escapes the lamp.

use super::positive;
use rayon::prelude::*;

use super::focused::FocusedView;
use super::sources::LightScene;
use crate::geometry::{DMat3, DVec3};
use crate::photometry::{direction, IntensityDistribution, Symmetry};
use crate::progress::Progress;
use crate::{Error, Result};

/// Distance of the far view, in radii of the emitters' bounding sphere: the view's rays then
/// differ in direction by at most 10⁻⁵ rad, and I = E D² holds to that order.
const FAR: f64 = 1e5;

/// Luminous intensity of the source meshes of `scene` towards unit world direction `omega`, cd:
/// E D² on a receiver facing the lamp from D = 10⁵ R along ω, by the focused view (exact shares
/// of the triangles occlusion boundaries cross).
pub fn intensity_towards(view: &mut FocusedView, scene: &LightScene, omega: DVec3) -> f64 {
    let omega = omega.normalize_or_zero();
    let (centre, radius) = scene.emitter_bounds();
    if omega == DVec3::ZERO || !positive(radius) {
        return 0.0;
    }
    let d = FAR * radius;
    let exitance = scene.exitance();
    let x = centre + omega * d;
    let mut e = 0.0;
    view.factors(scene, x, -omega, |t, f| e += exitance[t] * f);
    e * d * d
}

/// The intensity distribution I(C, γ), cd, of the source meshes of `scene` with no symmetry, C from
/// 0° to 360° − `c_step` and γ from 0° to 180°, steps in degrees. `orientation` takes the
/// photometric frame (γ = 0 along −z, C = 0 along +x) into the world (`None`: they coincide).
/// Each value is the focused view's, `resolution` pixels across, at the relative `tolerance`
/// ([`FocusedView::with_tolerance`]).
pub fn intensity_distribution(
    scene: &LightScene,
    c_step: f64,
    gamma_step: f64,
    orientation: Option<DMat3>,
    resolution: usize,
    tolerance: f64,
    progress: &dyn Progress,
) -> Result<IntensityDistribution> {
    crate::lighting::check_tolerance(tolerance)?;
    let count = |range: f64, step: f64, what: &str| -> Result<usize> {
        let k = range / step;
        if !positive(step) || !k.is_finite() || (k - k.round()).abs() > 1e-9 || k.round() > 3600.0 {
            return Err(Error::InvalidParameter(format!("the {what} step {step}° must divide {range}°")));
        }
        Ok(k.round() as usize)
    };
    let nc = count(360.0, c_step, "C")?;
    let ng = count(180.0, gamma_step, "γ")? + 1;
    let c_angles: Vec<f64> = (0..nc).map(|i| i as f64 * c_step).collect();
    let gamma_angles: Vec<f64> = (0..ng).map(|j| (j as f64 * gamma_step).min(180.0)).collect();
    let rotation = orientation.unwrap_or(DMat3::IDENTITY);
    let mut values = vec![0.0; nc * ng];
    values.par_chunks_mut(ng).enumerate().try_for_each_init(
        || FocusedView::with_tolerance(resolution, tolerance),
        |view, (i, plane)| {
            if progress.cancelled() {
                return Err(Error::Cancelled);
            }
            for (j, value) in plane.iter_mut().enumerate() {
                *value = intensity_towards(view, scene, rotation * direction(c_angles[i], gamma_angles[j]));
            }
            progress.advance(1);
            Ok(())
        },
    )?;
    IntensityDistribution::new(Symmetry::None, c_angles, gamma_angles, values)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lamp::{GlobeLamp, Resolution};
    use crate::lighting::SurfaceSource;
    use crate::primitives;
    use crate::progress::Silent;

    #[test]
    fn a_flat_emitter_has_a_cosine_distribution() {
        // A 1 m² square facing down, M = 1000 lm/m²: I(γ) = (1000 / π) cos γ below, 0 above.
        let mut m = primitives::rectangle(1.0, 1.0, 3, 3).unwrap();
        m.flip();
        let exitance = vec![1000.0; m.len()];
        let scene = LightScene::new(&[SurfaceSource { mesh: &m, exitance: &exitance }], &[], vec![]).unwrap();
        let d = intensity_distribution(&scene, 30.0, 10.0, None, 64, 1e-3, &Silent).unwrap();
        for &g in d.gamma_angles() {
            let want = if g < 90.0 { 1000.0 / std::f64::consts::PI * g.to_radians().cos() } else { 0.0 };
            let got = d.intensity_at(30.0, g);
            assert!((got - want).abs() < 1e-9 * 1000.0, "γ {g}: {got} against {want}");
        }
        // ∮ I dω is the emitted flux.
        assert!((d.total_flux() / 1000.0 - 1.0).abs() < 5e-3, "{}", d.total_flux());
    }

    #[test]
    fn a_globe_shines_evenly() {
        let globe = GlobeLamp { resolution: Resolution::around(48), base: None, ..Default::default() };
        let mesh = globe.mesh().unwrap();
        let area = mesh.area();
        let exitance = vec![1000.0 / area; mesh.len()];
        let scene = LightScene::new(&[SurfaceSource { mesh: &mesh, exitance: &exitance }], &[], vec![]).unwrap();
        let d = intensity_distribution(&scene, 15.0, 15.0, None, 128, 1e-3, &Silent).unwrap();
        let want = 1000.0 / (4.0 * std::f64::consts::PI);
        for v in d.values() {
            assert!((v / want - 1.0).abs() < 5e-3, "{v} against {want}");
        }
    }
}
