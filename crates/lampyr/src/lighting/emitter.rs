//! The one specification of a lamp mesh's light, as the command line (`lampyr illuminance`,
//! `lampyr photometry`) and every lighting call of the Python package give it: how much it emits
//! and from which triangles, and how its tube reflects and transmits what it intercepts. The
//! fronts convert their options to an [`EmitterSpec`]; [`EmitterSpec::emitter`] checks it against
//! the mesh, and [`Emitter::light_scene`] solves the interreflection within the lamp.

use std::f64::consts::PI;

use super::interception::{interception, InterceptionParams};
use super::sources::{emitting_triangles, uniform_exitance, LightScene, PointSource, SurfaceSource};
use crate::progress::Progress;
use crate::{Error, Mesh, Result};

/// The stage that solves the interreflection within a lamp.
pub const INTERREFLECTION_STAGE: &str = "interreflection within the lamp";

/// A value of each triangle: one for every emitting triangle (the others get 0), or one a
/// triangle of the mesh.
#[derive(Clone, Debug, PartialEq)]
pub enum PerTriangle {
    Uniform(f64),
    Each(Vec<f64>),
}

impl Default for PerTriangle {
    fn default() -> Self {
        PerTriangle::Uniform(0.0)
    }
}

impl PerTriangle {
    /// The value of each triangle of a mesh whose emitting triangles are `emitting`; `name` names
    /// the value in messages.
    fn values(&self, name: &str, emitting: &[bool]) -> Result<Vec<f64>> {
        match self {
            PerTriangle::Uniform(v) if !v.is_finite() => {
                Err(Error::InvalidParameter(format!("{name} must be finite, got {v}")))
            }
            PerTriangle::Uniform(v) => Ok(emitting.iter().map(|&e| if e { *v } else { 0.0 }).collect()),
            PerTriangle::Each(values) if values.len() != emitting.len() => Err(Error::InvalidParameter(format!(
                "{name} has {} values for {} triangles",
                values.len(),
                emitting.len()
            ))),
            PerTriangle::Each(values) => match values.iter().position(|v| !v.is_finite()) {
                Some(t) => Err(Error::InvalidParameter(format!("{name} of triangle {t} is not finite: {}", values[t]))),
                None => Ok(values.clone()),
            },
        }
    }
}

/// How much a lamp mesh emits, before the interreflection within it.
#[derive(Clone, Debug, PartialEq)]
pub enum Emission {
    /// Luminous flux leaving the emitting triangles, lm, shared out evenly by area.
    Flux(f64),
    /// Exitance, lm/m².
    Exitance(PerTriangle),
    /// Luminance of the emitting triangles, cd/m² (a Lambertian emitter: M = π L).
    Luminance(f64),
}

/// A lamp mesh's light as asked for.
#[derive(Clone, Debug, PartialEq)]
pub struct EmitterSpec {
    pub emission: Emission,
    /// The objects that emit; empty: the tube or globe of a lamp mesh, else every triangle.
    pub emit_objects: Vec<String>,
    /// Diffuse reflectance of the tube: light the lamp intercepts partly leaves again.
    pub reflectance: PerTriangle,
    /// Diffuse transmittance of the tube (a translucent one).
    pub transmittance: PerTriangle,
    /// How the interreflection within the lamp is sampled.
    pub interception: InterceptionParams,
}

impl EmitterSpec {
    /// A lamp of `flux` lm from its tube or globe, black, with the default sampling.
    pub fn flux(flux: f64) -> EmitterSpec {
        EmitterSpec {
            emission: Emission::Flux(flux),
            emit_objects: Vec::new(),
            reflectance: PerTriangle::default(),
            transmittance: PerTriangle::default(),
            interception: InterceptionParams::default(),
        }
    }

    /// The emitter of `mesh`, every value checked against it: the emitting objects exist, the flux
    /// and luminance are positive, exitances are not negative and some triangle emits.
    pub fn emitter(&self, mesh: Mesh) -> Result<Emitter> {
        if mesh.is_empty() {
            return Err(Error::InvalidParameter(format!("emitter {}: the mesh has no triangles", mesh.name)));
        }
        let emitting = emitting_triangles(&mesh, &self.emit_objects)?;
        let exitance = match &self.emission {
            Emission::Flux(flux) => uniform_exitance(&mesh, &emitting, *flux)
                .map_err(|e| Error::InvalidParameter(format!("flux_lm: {}", bare(e))))?,
            Emission::Luminance(l) => {
                if !(l.is_finite() && *l > 0.0) {
                    return Err(Error::InvalidParameter(format!(
                        "luminance must be positive and finite, got {l} cd/m²"
                    )));
                }
                emitting.iter().map(|&e| if e { PI * l } else { 0.0 }).collect()
            }
            Emission::Exitance(m) => {
                if matches!(m, PerTriangle::Each(_)) && !self.emit_objects.is_empty() {
                    return Err(Error::InvalidParameter(
                        "give emit_objects or an exitance per triangle, not both".into(),
                    ));
                }
                let values = m.values("exitance", &emitting)?;
                if let Some((t, v)) = values.iter().enumerate().find(|(_, v)| **v < 0.0) {
                    return Err(Error::InvalidParameter(format!("exitance of triangle {t} is negative: {v} lm/m²")));
                }
                if !values.iter().any(|&v| v > 0.0) {
                    return Err(Error::InvalidParameter("exitance: no triangle emits".into()));
                }
                values
            }
        };
        let reflectance = self.reflectance.values("reflectance", &emitting)?;
        let transmittance = self.transmittance.values("transmittance", &emitting)?;
        Ok(Emitter { mesh, exitance, reflectance, transmittance, interception: self.interception })
    }
}

/// An error's message without the kind's prefix.
fn bare(e: Error) -> String {
    match e {
        Error::InvalidParameter(m) => m,
        e => e.to_string(),
    }
}

/// A lamp mesh and what it gives off, checked.
#[derive(Clone, Debug)]
pub struct Emitter {
    pub mesh: Mesh,
    /// Exitance leaving the front of each triangle before interreflection, lm/m².
    pub exitance: Vec<f64>,
    pub reflectance: Vec<f64>,
    pub transmittance: Vec<f64>,
    pub interception: InterceptionParams,
}

impl Emitter {
    /// Whether light the lamp intercepts leaves it again (a tube that reflects or transmits).
    pub fn interreflects(&self) -> bool {
        self.reflectance.iter().chain(&self.transmittance).any(|&v| v != 0.0)
    }

    /// The light scene of this emitter with `blockers` and `point_sources`, its exitance solved for
    /// the interreflection within the lamp (stage [`INTERREFLECTION_STAGE`]) when it reflects or
    /// transmits.
    pub fn light_scene(
        &self,
        blockers: &[&Mesh],
        point_sources: Vec<PointSource>,
        progress: &dyn Progress,
    ) -> Result<LightScene> {
        let source = SurfaceSource { mesh: &self.mesh, exitance: &self.exitance };
        let mut scene = LightScene::new(&[source], blockers, point_sources)?;
        if self.interreflects() {
            progress.stage(INTERREFLECTION_STAGE, 0);
            let found = interception(&scene, &self.reflectance, &self.transmittance, &self.interception, progress)?;
            scene.set_exitance(&found.exitance)?;
        }
        Ok(scene)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitives::rectangle;
    use crate::progress::Silent;

    #[test]
    fn a_flux_is_shared_by_area_and_a_luminance_is_pi_l() {
        let mesh = rectangle(2.0, 1.0, 2, 1).unwrap();
        let e = EmitterSpec::flux(100.0).emitter(mesh.clone()).unwrap();
        assert!(e.exitance.iter().all(|&m| (m - 50.0).abs() < 1e-12), "{:?}", e.exitance);
        assert!(!e.interreflects());
        let spec = EmitterSpec { emission: Emission::Luminance(2.0), ..EmitterSpec::flux(1.0) };
        let e = spec.emitter(mesh).unwrap();
        assert!(e.exitance.iter().all(|&m| (m - 2.0 * PI).abs() < 1e-12));
    }

    #[test]
    fn bad_values_are_named() {
        let mesh = rectangle(1.0, 1.0, 1, 1).unwrap();
        let e = EmitterSpec::flux(-5.0).emitter(mesh.clone()).unwrap_err().to_string();
        assert!(e.contains("flux_lm: the flux must be positive and finite, got -5"), "{e}");
        let spec =
            EmitterSpec { emission: Emission::Exitance(PerTriangle::Each(vec![1.0, -1.0])), ..EmitterSpec::flux(1.0) };
        let e = spec.emitter(mesh.clone()).unwrap_err().to_string();
        assert!(e.contains("exitance of triangle 1 is negative"), "{e}");
        let spec = EmitterSpec { reflectance: PerTriangle::Each(vec![0.5]), ..EmitterSpec::flux(1.0) };
        let e = spec.emitter(mesh.clone()).unwrap_err().to_string();
        assert!(e.contains("reflectance has 1 values for 2 triangles"), "{e}");
        let spec = EmitterSpec { emit_objects: vec!["tube".into()], ..EmitterSpec::flux(1.0) };
        assert!(spec.emitter(mesh).is_err());
    }

    #[test]
    fn a_reflecting_tube_interreflects_and_returns_no_more_than_it_emits() {
        let lamp = crate::lamp::SpiralCfl { resolution: crate::lamp::Resolution::around(8), ..Default::default() };
        let mesh = crate::lamp::Lamp::Spiral(lamp).mesh().unwrap();
        let spec = EmitterSpec {
            reflectance: PerTriangle::Uniform(0.3),
            interception: InterceptionParams { rays_per_patch: 64, ..Default::default() },
            ..EmitterSpec::flux(1000.0)
        };
        let e = spec.emitter(mesh).unwrap();
        assert!(e.interreflects());
        let scene = e.light_scene(&[], vec![], &Silent).unwrap();
        let black = EmitterSpec::flux(1000.0).emitter(e.mesh.clone()).unwrap();
        let leaving: f64 = scene.source.exitance.iter().zip(&black.exitance).map(|(a, b)| a - b).sum();
        assert!(leaving > 0.0, "the reflected light leaves the tube again");
    }
}
