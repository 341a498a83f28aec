//! Form factors between a point and triangles, and between patches.
//!
//! The point form factor from a differential area dA at x with unit normal n to a surface A_j is
//! F_{dA→j} = ∫_{A_j} cosθ cosθ_j V(x, y) / (π r²) dA_j (dimensionless), with V the visibility
//! (every triangle of the scene occludes, from both sides) and only the front side of A_j counted.

pub mod analytic;
pub mod area;
pub mod closed_form;
pub mod contour;
pub mod coplanar;
pub mod hemicube;
pub mod hemisphere;
pub mod matrix;
pub mod methods;
pub mod occlusion;
pub mod pair_rule;
pub mod point;
pub mod quadrature;
pub(crate) mod raster;
#[cfg(test)]
pub(crate) mod test_scenes;
pub mod tetrahedron;
pub mod view_factors;

pub use hemicube::{Hemicube, Weighting};
pub use hemisphere::Hemisphere;
pub use methods::{available_methods, point_method};
pub use point::{PointFormFactor, PointMethodParams};
pub use tetrahedron::CubicTetrahedron;

use crate::geometry::DVec3;
use crate::Scene;

/// Point form factor F_{dA→S} from a differential area at `x` with unit normal `n` to the
/// triangles `to` of `scene` (front sides), every triangle of the scene occluding. Dimensionless.
pub fn point_view_factor(
    scene: &Scene,
    x: DVec3,
    n: DVec3,
    to: std::ops::Range<usize>,
    params: &area::AreaParams,
) -> f64 {
    point_view_factors(scene, &[(x, n)], to, params)[0]
}

/// [`point_view_factor`] at many points `(position, unit normal)`, in parallel; the occluder set
/// and the method's buffers are made once.
pub fn point_view_factors(
    scene: &Scene,
    points: &[(DVec3, DVec3)],
    to: std::ops::Range<usize>,
    params: &area::AreaParams,
) -> Vec<f64> {
    use rayon::prelude::*;
    match params.method {
        Method::Analytic => {
            let viewpoints = crate::geometry::Aabb::from_points(points.iter().map(|p| p.0));
            let occluders = occlusion::Occluders::with_viewpoints(scene, Some(viewpoints));
            points
                .par_iter()
                .map_init(analytic::VisibleRegion::default, |region, &(x, n)| {
                    to.clone()
                        .map(|t| {
                            area::visible_factor(
                                &occluders,
                                region,
                                x,
                                n,
                                &scene.triangles[t],
                                scene.normals[t],
                                t as u32,
                            )
                        })
                        .sum()
                })
                .collect()
        }
        method => points
            .par_iter()
            .map_init(
                || methods::point_method(method, &params.point).expect("a sampling method"),
                |m, &(x, n)| {
                    let mut f = 0.0;
                    m.point_factors(scene, x, n, &mut |t, v| {
                        if to.contains(&(t as usize)) {
                            f += v;
                        }
                    });
                    f
                },
            )
            .collect(),
    }
}

/// How a form factor is computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Hemicube with delta form factors and a z-buffer (Cohen & Greenberg 1985).
    Hemicube,
    /// The paper's hemicube variant: covered pixels over all pixels (biased; kept to reproduce it).
    PixelCount,
    /// Cubic tetrahedron (Beran-Koh & Spencer 1993).
    CubicTetrahedron,
    /// Nusselt analog by stratified cosine-weighted ray casting (seeded).
    Hemisphere,
    /// Lambert's contour formula on the visible parts of each polygon (exact).
    Analytic,
}

impl Method {
    pub const ALL: [Method; 5] =
        [Method::Analytic, Method::Hemicube, Method::CubicTetrahedron, Method::Hemisphere, Method::PixelCount];

    /// The name used on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Method::Hemicube => "hemicube",
            Method::PixelCount => "pixel-count",
            Method::CubicTetrahedron => "cubic-tetrahedron",
            Method::Hemisphere => "hemisphere",
            Method::Analytic => "analytic",
        }
    }

    /// What every use of a biased method must be told, pointing to the exact one; `None` for the
    /// methods that converge to the exact value.
    pub fn warning(self) -> Option<&'static str> {
        match self {
            Method::PixelCount => Some(
                "pixel-count is the paper's hemicube variant (covered pixels over all pixels, without the \
                 delta form factors), kept to reproduce the paper: it is biased and does not converge to \
                 the view factor; the analytic method is exact (--method analytic, the default)",
            ),
            _ => None,
        }
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Method {
    type Err = crate::Error;
    fn from_str(s: &str) -> crate::Result<Method> {
        Method::ALL.into_iter().find(|m| m.name() == s).ok_or_else(|| {
            crate::Error::InvalidParameter(format!(
                "unknown form-factor method {s:?} (expected one of: {})",
                Method::ALL.map(Method::name).join(", ")
            ))
        })
    }
}
