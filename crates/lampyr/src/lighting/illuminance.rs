//! Illuminance at receiver points: E(x) = Σ_t M_t F_{x→t} + Σ_s I_s(ω) cos θ / d² V(x, s), lx.
//!
//! The surface term uses the point form factors F_{x→t} to the visible part of each emitting
//! triangle t of exitance M_t (Lambertian: the luminance L_t = M_t / π), by the focused view
//! ([`FocusedView`], the default), by exact beam clipping (`analytic`: slow, the reference), or by a
//! sampling method of [`crate::formfactor`] (hemicube, cubic tetrahedron, hemisphere). The point
//! sources' term is eq. 1 of the paper with a shadow ray.

use rayon::prelude::*;

use super::focused::FocusedView;
use super::sources::LightScene;
use crate::bvh::{offset_ray_origin, Ray};
use crate::formfactor::analytic::VisibleRegion;
use crate::formfactor::area::visible_factor;
use crate::formfactor::occlusion::Occluders;
use crate::formfactor::{point_method, Method, PointMethodParams};
use crate::geometry::DVec3;
use crate::photometry::illuminance_from_point_source;
use crate::progress::Progress;
use crate::{Error, Result};

/// How the surface emitters' form factors are computed: one enum for scene files
/// (`[analysis] illuminance_method`), the command line (`--method`) and Python (`method=`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "String", into = "String")]
pub enum IlluminanceMethod {
    /// The fastest exact method for the scene ([`IlluminanceMethod::resolve`]): the analytic
    /// method where nothing can shade the emitters (a flat emitter alone), else the focused view.
    #[default]
    Auto,
    /// One view aimed at the emitters; exact for triangles in full view ([`FocusedView`]).
    Focused,
    /// A method of [`crate::formfactor`]: `Analytic` (exact, slow) or a sampling method.
    FormFactor(Method),
}

impl IlluminanceMethod {
    /// Every method, the default first (the paper's biased pixel count is no illuminance method).
    pub const ALL: [IlluminanceMethod; 6] = [
        IlluminanceMethod::Auto,
        IlluminanceMethod::Focused,
        IlluminanceMethod::FormFactor(Method::Analytic),
        IlluminanceMethod::FormFactor(Method::Hemicube),
        IlluminanceMethod::FormFactor(Method::CubicTetrahedron),
        IlluminanceMethod::FormFactor(Method::Hemisphere),
    ];

    /// The names of [`IlluminanceMethod::ALL`], joined for messages.
    pub fn names() -> String {
        IlluminanceMethod::ALL.map(IlluminanceMethod::name).join(", ")
    }

    /// The name used in scene files, on the command line and in Python.
    pub fn name(self) -> &'static str {
        match self {
            IlluminanceMethod::Auto => "auto",
            IlluminanceMethod::Focused => "focused",
            IlluminanceMethod::FormFactor(m) => m.name(),
        }
    }

    /// The method that serves `scene`: `Auto` becomes the analytic method when every triangle of
    /// the scene emits and all lie in one plane (nothing can shade them) and they are at most
    /// [`AUTO_ANALYTIC_TRIANGLES`], else the focused view; the others are themselves. Both are
    /// exact there; the analytic method is the faster one for such emitters, the focused view for
    /// emitters that shade themselves (measured by `examples/method_crossover.rs`: 817× faster on
    /// a 2-triangle panel, 3.4× on 2,048 triangles; 8× slower on a 1,072-triangle spiral).
    pub fn resolve(self, scene: &LightScene) -> IlluminanceMethod {
        match self {
            IlluminanceMethod::Auto => {
                let emitting = scene.source.emitting.len();
                if emitting <= AUTO_ANALYTIC_TRIANGLES && emitting == scene.scene.len() && scene.source.is_flat() {
                    IlluminanceMethod::FormFactor(Method::Analytic)
                } else {
                    IlluminanceMethod::Focused
                }
            }
            method => method,
        }
    }
}

/// Emitting triangles up to which [`IlluminanceMethod::Auto`] takes the analytic method for a flat
/// emitter alone.
pub const AUTO_ANALYTIC_TRIANGLES: usize = 4096;

impl std::str::FromStr for IlluminanceMethod {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        IlluminanceMethod::ALL.into_iter().find(|m| m.name() == s).ok_or_else(|| {
            Error::InvalidParameter(format!(
                "unknown illuminance method {s:?} (expected {})",
                IlluminanceMethod::names()
            ))
        })
    }
}

impl TryFrom<String> for IlluminanceMethod {
    type Error = Error;
    fn try_from(s: String) -> Result<Self> {
        s.parse()
    }
}

impl From<IlluminanceMethod> for String {
    fn from(m: IlluminanceMethod) -> String {
        m.name().to_string()
    }
}

/// Parameters of an illuminance computation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IlluminanceParams {
    pub method: IlluminanceMethod,
    /// Pixels across the focused view, or the hemicube / cubic-tetrahedron resolution.
    pub resolution: usize,
    /// Rays per point of the hemisphere method.
    pub samples: usize,
    pub seed: u64,
    /// The relative error the focused view aims at for each point ([`FocusedView::factors`]), in
    /// (0, 0.5].
    pub tolerance: f64,
}

/// The default relative tolerance of the focused view.
pub const DEFAULT_TOLERANCE: f64 = 1e-3;

/// The default pixels across the focused view. With the tolerance, finer pixels leave fewer
/// triangles to clip: of 192, 256, 384, 512 and 768, 384 ran the default scene fastest
/// (`lampyr run`, 2 cores, one session; 0.56 of the time of 256²), measured with a first error
/// model whose estimates were smaller (0.27 % against today's 0.69 % for the pixels alone on the
/// benchmark spiral, `examples/lamp_illuminance.rs` at 384²).
pub const DEFAULT_RESOLUTION: usize = 384;

impl Default for IlluminanceParams {
    fn default() -> Self {
        IlluminanceParams {
            method: IlluminanceMethod::Auto,
            resolution: DEFAULT_RESOLUTION,
            samples: 16384,
            seed: 0,
            tolerance: DEFAULT_TOLERANCE,
        }
    }
}

/// Checks a relative tolerance: a number in (0, 0.5].
pub fn check_tolerance(tolerance: f64) -> Result<f64> {
    if tolerance > 0.0 && tolerance <= 0.5 {
        Ok(tolerance)
    } else {
        Err(Error::InvalidParameter(format!(
            "the tolerance must be a relative error in (0, 0.5] (1e-3 is 0.1 %), got {tolerance}"
        )))
    }
}

/// Illuminance at each point (as [`illuminance`]) and its estimated error.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Illuminance {
    /// lx, one per point.
    pub values: Vec<f64>,
    /// The estimated absolute error of each value, lx: 3 standard errors of the focused view's
    /// pixel shares ([`FocusedView::factors`]), 0 for exact methods; `None` for the sampling
    /// methods, whose error this does not estimate.
    pub errors: Option<Vec<f64>>,
}

impl Illuminance {
    /// The largest and the mean estimated relative error over the points with light (`None`
    /// without estimates).
    pub fn relative_errors(&self) -> Option<(f64, f64)> {
        let errors = self.errors.as_ref()?;
        let relative: Vec<f64> =
            self.values.iter().zip(errors).filter(|(v, _)| **v > 0.0).map(|(v, e)| e / v).collect();
        let largest = relative.iter().copied().fold(0.0, f64::max);
        let mean = if relative.is_empty() { 0.0 } else { relative.iter().sum::<f64>() / relative.len() as f64 };
        Some((largest, mean))
    }
}

/// Points per unit of progress (and between checks for cancellation).
const CHUNK: usize = 64;

/// Illuminance, lx, at each `(position, unit normal)` of `points` from every emitter of `scene`,
/// in parallel. The normal gives the side the light is measured on.
pub fn illuminance(
    scene: &LightScene,
    points: &[(DVec3, DVec3)],
    params: &IlluminanceParams,
    progress: &dyn Progress,
) -> Result<Vec<f64>> {
    Ok(illuminance_with_errors(scene, points, params, progress)?.values)
}

/// Illuminance, lx, at each `(position, unit normal)` of `points` (as [`illuminance`]) with the
/// estimated error of each value.
pub fn illuminance_with_errors(
    scene: &LightScene,
    points: &[(DVec3, DVec3)],
    params: &IlluminanceParams,
    progress: &dyn Progress,
) -> Result<Illuminance> {
    illuminance_of(scene, points, params, true, progress)
}

/// [`illuminance_with_errors`], the point sources' light included or left out.
pub(crate) fn illuminance_of(
    scene: &LightScene,
    points: &[(DVec3, DVec3)],
    params: &IlluminanceParams,
    with_point_sources: bool,
    progress: &dyn Progress,
) -> Result<Illuminance> {
    check_tolerance(params.tolerance)?;
    if params.resolution == 0 || params.resolution > 8192 {
        return Err(Error::InvalidParameter(format!(
            "illuminance resolution must be between 1 and 8192, got {}",
            params.resolution
        )));
    }
    if let Some((k, p)) = points.iter().enumerate().find(|(_, p)| !p.0.is_finite() || !p.1.is_finite()) {
        return Err(Error::InvalidParameter(format!("receiver point {k} is not finite: {:?} {:?}", p.0, p.1)));
    }
    // Per point: the illuminance and its estimated error.
    let mut out = vec![(0.0, 0.0); points.len()];
    let exitance = &scene.source.exitance;
    let emitting = !scene.source.emitting.is_empty();
    let run =
        |chunk: &mut [(f64, f64)], pts: &[(DVec3, DVec3)], surface: &mut dyn FnMut(DVec3, DVec3) -> (f64, f64)| {
            if progress.cancelled() {
                return Err(Error::Cancelled);
            }
            for (e, &(x, n)) in chunk.iter_mut().zip(pts) {
                let n = n.normalize_or_zero();
                let (value, error) = if emitting { surface(x, n) } else { (0.0, 0.0) };
                let points = if with_point_sources { point_sources(scene, x, n) } else { 0.0 };
                *e = (value + points, error);
            }
            progress.advance(pts.len() as u64);
            Ok(())
        };
    let chunks = out.par_chunks_mut(CHUNK).zip(points.par_chunks(CHUNK));
    let method = params.method.resolve(scene);
    match method {
        IlluminanceMethod::Auto | IlluminanceMethod::Focused => chunks.try_for_each_init(
            || FocusedView::with_tolerance(params.resolution, params.tolerance),
            |view, (chunk, pts)| run(chunk, pts, &mut |x, n| view.illuminance_and_error(scene, x, n)),
        ),
        IlluminanceMethod::FormFactor(Method::Analytic) => {
            let viewpoints = crate::geometry::Aabb::from_points(points.iter().map(|p| p.0));
            let occluders = Occluders::with_viewpoints(&scene.scene, Some(viewpoints));
            chunks.try_for_each_init(VisibleRegion::default, |region, (chunk, pts)| {
                run(chunk, pts, &mut |x, n| {
                    let mut e = 0.0;
                    for &t in &scene.source.emitting {
                        let t = t as usize;
                        let tri = &scene.scene.triangles[t];
                        let f = visible_factor(&occluders, region, x, n, tri, scene.scene.normals[t], t as u32);
                        e += exitance[t] * f;
                    }
                    (e, 0.0)
                })
            })
        }
        IlluminanceMethod::FormFactor(method) => {
            let point = PointMethodParams { resolution: params.resolution, samples: params.samples, seed: params.seed };
            let source_len = scene.source_len();
            chunks.try_for_each_init(
                || point_method(method, &point).expect("a sampling method"),
                |m, (chunk, pts)| {
                    run(chunk, pts, &mut |x, n| {
                        let mut e = 0.0;
                        m.point_factors(&scene.scene, x, n, &mut |t, f| {
                            if (t as usize) < source_len {
                                e += exitance[t as usize] * f;
                            }
                        });
                        (e, 0.0)
                    })
                },
            )
        }
    }?;
    let sampled = matches!(method, IlluminanceMethod::FormFactor(m) if m != Method::Analytic);
    let (values, errors): (Vec<f64>, Vec<f64>) = out.into_iter().unzip();
    Ok(Illuminance { values, errors: (!sampled).then_some(errors) })
}

/// Σ over point sources of E = I cos θ / d² where the segment to the source is clear, lx.
fn point_sources(scene: &LightScene, x: DVec3, n: DVec3) -> f64 {
    let mut e = 0.0;
    for s in &scene.point_sources {
        let value = illuminance_from_point_source(s.position, &s.distribution, s.orientation, x, n);
        if value <= 0.0 {
            continue;
        }
        let origin = offset_ray_origin(x, n);
        let ray = Ray { origin, dir: s.position - origin };
        // The segment up to (not including) the source.
        if !scene.scene.bvh.any_hit(&ray, 1.0 - 1e-9) {
            e += value;
        }
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lighting::SurfaceSource;
    use crate::photometry::IntensityDistribution;
    use crate::primitives;
    use crate::progress::Silent;
    use crate::Mesh;
    use glam::DMat4;

    /// A 1 m × 1 m emitter of 1,000 lm at z = 1 facing down.
    fn square_emitter(cells: usize) -> Mesh {
        let mut m = primitives::rectangle(1.0, 1.0, cells, cells).unwrap();
        m.flip();
        m.transform(DMat4::from_translation(DVec3::new(0.0, 0.0, 1.0)));
        m
    }

    fn lux(scene: &LightScene, method: IlluminanceMethod, points: &[(DVec3, DVec3)]) -> Vec<f64> {
        let params = IlluminanceParams { method, ..Default::default() };
        illuminance(scene, points, &params, &Silent).unwrap()
    }

    #[test]
    fn a_square_emitter_gives_the_closed_form_values() {
        // Issue values: 239.456 lx under the centre, 180.369 lx at (0.5, 0), 39.583 lx at (1, 1).
        for cells in [1, 4] {
            let mesh = square_emitter(cells);
            let exitance = vec![1000.0; mesh.len()];
            let scene = LightScene::new(&[SurfaceSource { mesh: &mesh, exitance: &exitance }], &[], vec![]).unwrap();
            assert!((scene.emitted_flux() - 1000.0).abs() < 1e-9);
            let up = DVec3::Z;
            let points = [(DVec3::ZERO, up), (DVec3::new(0.5, 0.0, 0.0), up), (DVec3::new(1.0, 1.0, 0.0), up)];
            let exact: Vec<f64> = points
                .iter()
                .map(|&(x, _)| {
                    let c = [(-0.5, -0.5), (-0.5, 0.5), (0.5, 0.5), (0.5, -0.5)].map(|(a, b)| DVec3::new(a, b, 1.0));
                    1000.0 * crate::formfactor::closed_form::polygon(x, up, &c)
                })
                .collect();
            for (e, want) in exact.iter().zip([239.456, 180.369, 39.583]) {
                assert!((e - want).abs() < 5e-4, "closed form {e} against the issue's {want}");
            }
            for method in [IlluminanceMethod::Focused, IlluminanceMethod::FormFactor(Method::Analytic)] {
                let got = lux(&scene, method, &points);
                for (g, e) in got.iter().zip(&exact) {
                    assert!((g / e - 1.0).abs() < 1e-9, "{method:?} {cells}: {g} against {e}");
                }
            }
        }
    }

    #[test]
    fn auto_takes_the_analytic_method_only_where_nothing_can_shade_the_emitter() {
        let analytic = IlluminanceMethod::FormFactor(Method::Analytic);
        let mesh = square_emitter(4);
        let exitance = vec![1000.0; mesh.len()];
        let alone = LightScene::new(&[SurfaceSource { mesh: &mesh, exitance: &exitance }], &[], vec![]).unwrap();
        assert_eq!(IlluminanceMethod::Auto.resolve(&alone), analytic);
        assert_eq!(IlluminanceMethod::Focused.resolve(&alone), IlluminanceMethod::Focused);
        let points = [(DVec3::new(0.2, 0.1, 0.0), DVec3::Z), (DVec3::new(1.0, -0.5, 0.3), DVec3::Z)];
        assert_eq!(lux(&alone, IlluminanceMethod::Auto, &points), lux(&alone, analytic, &points));
        // A blocker, a part of the emitter that does not emit, or a bent emitter: the focused view.
        let plate = primitives::rectangle(0.4, 0.4, 1, 1).unwrap();
        let blocked =
            LightScene::new(&[SurfaceSource { mesh: &mesh, exitance: &exitance }], &[&plate], vec![]).unwrap();
        assert_eq!(IlluminanceMethod::Auto.resolve(&blocked), IlluminanceMethod::Focused);
        let mut dark = exitance.clone();
        dark[0] = 0.0;
        let part = LightScene::new(&[SurfaceSource { mesh: &mesh, exitance: &dark }], &[], vec![]).unwrap();
        assert_eq!(IlluminanceMethod::Auto.resolve(&part), IlluminanceMethod::Focused);
        let mut bent = mesh.clone();
        bent.vertices[0].z += 0.01;
        let bent = LightScene::new(&[SurfaceSource { mesh: &bent, exitance: &exitance }], &[], vec![]).unwrap();
        assert_eq!(IlluminanceMethod::Auto.resolve(&bent), IlluminanceMethod::Focused);
        // A flat emitter of more triangles than the analytic method serves faster.
        let big = square_emitter(46);
        let lit = vec![1000.0; big.len()];
        assert!(big.len() > AUTO_ANALYTIC_TRIANGLES);
        let big = LightScene::new(&[SurfaceSource { mesh: &big, exitance: &lit }], &[], vec![]).unwrap();
        assert_eq!(IlluminanceMethod::Auto.resolve(&big), IlluminanceMethod::Focused);
        assert_eq!("auto".parse::<IlluminanceMethod>().unwrap(), IlluminanceMethod::Auto);
        assert_eq!(IlluminanceMethod::default(), IlluminanceMethod::Auto);
    }

    #[test]
    fn a_blocker_casts_the_shadow_the_analytic_method_finds() {
        // A plate half-way, covering part of the emitter's view from some points.
        let mesh = square_emitter(2);
        let mut plate = primitives::rectangle(0.4, 0.4, 1, 1).unwrap();
        plate.transform(DMat4::from_translation(DVec3::new(0.25, 0.1, 0.5)));
        let exitance = vec![1000.0; mesh.len()];
        let scene = LightScene::new(&[SurfaceSource { mesh: &mesh, exitance: &exitance }], &[&plate], vec![]).unwrap();
        let points: Vec<(DVec3, DVec3)> =
            (0..9).map(|k| (DVec3::new(-0.4 + 0.15 * k as f64, 0.05 * k as f64, 0.0), DVec3::Z)).collect();
        let exact = lux(&scene, IlluminanceMethod::FormFactor(Method::Analytic), &points);
        let tight = IlluminanceParams { method: IlluminanceMethod::Focused, tolerance: 1e-9, ..Default::default() };
        let clipped = illuminance_with_errors(&scene, &points, &tight, &Silent).unwrap();
        let focused = lux(&scene, IlluminanceMethod::Focused, &points);
        let unblocked = {
            let s = LightScene::new(&[SurfaceSource { mesh: &mesh, exitance: &exitance }], &[], vec![]).unwrap();
            lux(&s, IlluminanceMethod::Focused, &points)
        };
        assert!(exact.iter().zip(&unblocked).any(|(e, u)| e < &(0.9 * u)), "some point is shaded");
        let errors = clipped.errors.as_ref().expect("the focused view estimates its error");
        for (k, ((c, e), u)) in clipped.values.iter().zip(&exact).zip(&unblocked).enumerate() {
            // At a tight tolerance the triangles cut by the shadow are clipped exactly.
            assert!((c - e).abs() < 1e-9 * u, "clipped {c} against exact {e} (unblocked {u})");
            assert!(errors[k] <= 1e-9 * c, "estimated {} at {c}", errors[k]);
            // At the default tolerance, within it.
            let f = focused[k];
            assert!((f - e).abs() < DEFAULT_TOLERANCE * e, "focused {f} against exact {e}");
        }
    }

    #[test]
    fn a_point_source_follows_the_inverse_square_law_and_is_shadowed() {
        let source = crate::lighting::PointSource {
            name: "p".into(),
            position: DVec3::new(0.0, 0.0, 2.0),
            distribution: IntensityDistribution::uniform(100.0).unwrap(),
            orientation: None,
        };
        let mut plate = primitives::rectangle(0.2, 0.2, 1, 1).unwrap();
        plate.transform(DMat4::from_translation(DVec3::new(1.0, 0.0, 1.0)));
        let scene = LightScene::new(&[], &[&plate], vec![source]).unwrap();
        let points = [(DVec3::ZERO, DVec3::Z), (DVec3::new(2.0, 0.0, 0.0), DVec3::Z)];
        let e = lux(&scene, IlluminanceMethod::Focused, &points);
        assert!((e[0] - 100.0 / 4.0).abs() < 1e-12, "{}", e[0]);
        assert_eq!(e[1], 0.0, "behind the plate");
    }

    #[test]
    fn bad_points_and_methods_are_refused() {
        let scene = LightScene::new(&[], &[], vec![]).unwrap();
        let err = illuminance(&scene, &[(DVec3::NAN, DVec3::Z)], &IlluminanceParams::default(), &Silent);
        assert!(err.unwrap_err().to_string().contains("point 0"));
        assert!("pixel-count".parse::<IlluminanceMethod>().is_err());
        assert_eq!("focused".parse::<IlluminanceMethod>().unwrap(), IlluminanceMethod::Focused);
    }
}
