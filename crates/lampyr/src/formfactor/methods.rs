//! The sampling point methods, made by name: hemicube, pixel count, cubic tetrahedron and
//! hemisphere, each behind [`PointFormFactor`].

use super::hemicube::{Hemicube, Weighting};
use super::hemisphere::Hemisphere;
use super::point::{PointFormFactor, PointMethodParams};
use super::tetrahedron::CubicTetrahedron;
use super::Method;

/// Makes the sampling method `method` with `params`, or `None` for [`Method::Analytic`] (which is
/// not a sampling method).
///
/// [`Method::Hemicube`] and [`Method::PixelCount`] use `params.resolution` as the top-face edge,
/// [`Method::CubicTetrahedron`] as each face's edge, [`Method::Hemisphere`] uses `params.samples`
/// and `params.seed`.
pub fn point_method(method: Method, params: &PointMethodParams) -> Option<Box<dyn PointFormFactor>> {
    match method {
        Method::Hemicube => Some(Box::new(Hemicube::new(params.resolution, Weighting::DeltaFormFactor))),
        Method::PixelCount => Some(Box::new(Hemicube::new(params.resolution, Weighting::PixelCount))),
        Method::CubicTetrahedron => Some(Box::new(CubicTetrahedron::new(params.resolution))),
        Method::Hemisphere => Some(Box::new(Hemisphere::new(params.samples, params.seed))),
        Method::Analytic => None,
    }
}

/// The methods this build implements, the analytic one first.
pub fn available_methods() -> Vec<Method> {
    Method::ALL.to_vec()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formfactor::test_scenes::{factors_per_mesh, inward_box, scene};
    use crate::geometry::DVec3;

    #[test]
    fn every_sampling_method_is_built_and_closes_a_box() {
        let b = inward_box(DVec3::new(-1.0, -1.0, 0.0), DVec3::new(1.0, 1.0, 2.0), 2);
        let s = scene(&[&b]);
        let params = PointMethodParams { resolution: 32, samples: 256, seed: 1 };
        for method in Method::ALL {
            match point_method(method, &params) {
                None => assert_eq!(method, Method::Analytic),
                Some(mut m) => {
                    let total: f64 = factors_per_mesh(m.as_mut(), &s, DVec3::new(0.1, 0.2, 0.0), DVec3::Z).iter().sum();
                    assert!((total - 1.0).abs() < 1e-12, "{method}: {total}");
                }
            }
        }
    }
}
