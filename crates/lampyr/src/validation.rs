//! The closed-form catalogue (`validation/catalogue.toml`): geometry for each case, the closed
//! form it names, and a runner that computes it with any method.

use std::f64::consts::PI;
use std::time::Instant;

use crate::formfactor::area::{view_factor, AreaParams};
use crate::formfactor::point_view_factor;
use crate::formfactor::Method;
use crate::geometry::DVec3;
use crate::mesh::{Mesh, MeshBuilder, NO_MATERIAL};
use crate::{Error, Result, Scene};

const CATALOGUE: &str = include_str!("../../../validation/catalogue.toml");

/// One configuration with a known view factor.
#[derive(Clone, Debug, serde::Deserialize, serde::Serialize)]
pub struct Case {
    pub name: String,
    #[serde(flatten)]
    pub geometry: Geometry,
    /// The catalogue's value (dimensionless).
    pub reference: f64,
    /// Where the value comes from.
    pub source: String,
}

/// The configurations of the catalogue (lengths in metres).
#[derive(Clone, Copy, Debug, serde::Deserialize, serde::Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Geometry {
    /// Identical directly opposed a × b rectangles at gap c.
    ParallelRectangles { a: f64, b: f64, c: f64 },
    /// Plates w × l and h × l with a common edge of length l at 90°; from the w plate to the h plate.
    PerpendicularRectangles { l: f64, w: f64, h: f64 },
    /// Disk of radius r1 to a coaxial parallel disk of radius r2 at distance h.
    CoaxialDisks { r1: f64, r2: f64, h: f64 },
    /// Differential area to a parallel coaxial disk of radius r at height h.
    PointToDisk { r: f64, h: f64 },
    /// Differential area to a parallel a × b rectangle at height c, under one of its corners.
    PointToRectangleCorner { a: f64, b: f64, c: f64 },
}

#[derive(serde::Deserialize)]
struct Catalogue {
    case: Vec<Case>,
}

/// The built-in catalogue.
pub fn catalogue() -> Vec<Case> {
    let c: Catalogue = toml::from_str(CATALOGUE).expect("the built-in catalogue parses");
    c.case
}

/// Segments of the polygons that stand for disks. Each is a regular polygon of the disk's area,
/// which makes the discretisation error of coaxial cases fourth order (below 1e-8 here).
pub const DISK_SEGMENTS: usize = 256;

impl Geometry {
    /// The closed form (Howell's catalogue formulas), dimensionless.
    pub fn closed_form(&self) -> f64 {
        match *self {
            Geometry::ParallelRectangles { a, b, c } => {
                let (x, y) = (a / c, b / c);
                let (x1, y1) = ((1.0 + x * x).sqrt(), (1.0 + y * y).sqrt());
                2.0 / (PI * x * y)
                    * ((x1 * x1 * y1 * y1 / (1.0 + x * x + y * y)).sqrt().ln()
                        + x * y1 * (x / y1).atan()
                        + y * x1 * (y / x1).atan()
                        - x * x.atan()
                        - y * y.atan())
            }
            Geometry::PerpendicularRectangles { l, w, h } => {
                let (hh, ww) = (h / l, w / l);
                let (h2, w2) = (hh * hh, ww * ww);
                let s = h2 + w2;
                let log_term = ((1.0 + w2) * (1.0 + h2) / (1.0 + s)).ln()
                    + w2 * (w2 * (1.0 + s) / ((1.0 + w2) * s)).ln()
                    + h2 * (h2 * (1.0 + s) / ((1.0 + h2) * s)).ln();
                (ww * (1.0 / ww).atan() + hh * (1.0 / hh).atan() - s.sqrt() * (1.0 / s.sqrt()).atan() + 0.25 * log_term)
                    / (PI * ww)
            }
            Geometry::CoaxialDisks { r1, r2, h } => {
                let (a, b) = (r1 / h, r2 / h);
                let x = 1.0 + (1.0 + b * b) / (a * a);
                0.5 * (x - (x * x - 4.0 * (b / a).powi(2)).sqrt())
            }
            Geometry::PointToDisk { r, h } => crate::formfactor::closed_form::coaxial_disk(h, r),
            Geometry::PointToRectangleCorner { a, b, c } => {
                crate::formfactor::closed_form::parallel_rectangle_corner(a, b, c)
            }
        }
    }

    /// Whether the case is from a differential area (a point) rather than a finite area.
    pub fn is_point_case(&self) -> bool {
        matches!(self, Geometry::PointToDisk { .. } | Geometry::PointToRectangleCorner { .. })
    }

    /// The meshes: (from, to). `from` is empty for point cases (the point is the origin, normal +z).
    pub fn meshes(&self) -> (Mesh, Mesh) {
        match *self {
            Geometry::ParallelRectangles { a, b, c } => (
                rectangle([-a / 2.0, -b / 2.0, 0.0], [a, 0.0, 0.0], [0.0, b, 0.0]),
                rectangle([-a / 2.0, -b / 2.0, c], [0.0, b, 0.0], [a, 0.0, 0.0]),
            ),
            Geometry::PerpendicularRectangles { l, w, h } => {
                // Common edge along y at the origin; the w plate in z = 0 (x ≥ 0) facing +z, the
                // h plate in x = 0 (z ≥ 0) facing +x.
                (
                    rectangle([0.0, 0.0, 0.0], [w, 0.0, 0.0], [0.0, l, 0.0]),
                    rectangle([0.0, 0.0, 0.0], [0.0, l, 0.0], [0.0, 0.0, h]),
                )
            }
            Geometry::CoaxialDisks { r1, r2, h } => (disk(r1, 0.0, true), disk(r2, h, false)),
            Geometry::PointToDisk { r, h } => (Mesh::default(), disk(r, h, false)),
            Geometry::PointToRectangleCorner { a, b, c } => {
                (Mesh::default(), rectangle([0.0, 0.0, c], [0.0, b, 0.0], [a, 0.0, 0.0]))
            }
        }
    }
}

/// A parallelogram with a corner at `origin` and sides `u`, `v`; it faces u × v.
pub fn rectangle(origin: [f64; 3], u: [f64; 3], v: [f64; 3]) -> Mesh {
    let (o, u, v) = (DVec3::from(origin), DVec3::from(u), DVec3::from(v));
    let mut b = MeshBuilder::new("rectangle");
    for p in [o, o + u, o + u + v, o + v] {
        b.add_vertex(p);
    }
    b.add_polygon(&[0, 1, 2, 3], NO_MATERIAL).expect("four corners");
    b.finish()
}

/// A regular polygon of [`DISK_SEGMENTS`] corners with the area of the disk of radius r, centred
/// on the z axis at height z, facing +z (`up`) or −z; one face.
pub fn disk(r: f64, z: f64, up: bool) -> Mesh {
    let n = DISK_SEGMENTS;
    let step = 2.0 * PI / n as f64;
    let rc = r * (step / step.sin()).sqrt();
    let mut b = MeshBuilder::new("disk");
    for k in 0..n {
        let a = k as f64 * step * if up { 1.0 } else { -1.0 };
        b.add_vertex(DVec3::new(rc * a.cos(), rc * a.sin(), z));
    }
    b.add_polygon(&(0..n as u32).collect::<Vec<_>>(), NO_MATERIAL).expect("corners");
    b.finish()
}

/// The outcome of one case with one method.
#[derive(Clone, Debug, serde::Serialize)]
pub struct CaseResult {
    pub name: String,
    pub method: Method,
    pub value: f64,
    /// The closed form, full precision.
    pub reference: f64,
    /// The catalogue's six-digit value.
    pub catalogue: f64,
    /// (value − closed form) / closed form.
    pub relative_error: f64,
    /// The largest |relative error| the method is held to ([`tolerance`]); `None` where it is not
    /// judged (pixel-count).
    pub tolerance: Option<f64>,
    /// |relative error| ≤ tolerance; `None` where the method is not judged.
    pub within_tolerance: Option<bool>,
    pub seconds: f64,
}

/// The largest |relative error| a method is held to on the catalogue: 1e-6 for the analytic method
/// (exact up to the disks' polygons and rounding), 0.5 % for the sampling methods (what they meet at
/// their default resolution and sample count; coarser settings may miss it). `None` for
/// pixel-count, the paper's biased variant, which is shown but not judged.
pub fn tolerance(method: Method) -> Option<f64> {
    match method {
        Method::Analytic => Some(1e-6),
        Method::Hemicube | Method::CubicTetrahedron | Method::Hemisphere => Some(5e-3),
        Method::PixelCount => None,
    }
}

/// Computes `case` with `params`.
pub fn run_case(case: &Case, params: &AreaParams) -> Result<CaseResult> {
    let start = Instant::now();
    let (from, to) = case.geometry.meshes();
    let value = if case.geometry.is_point_case() {
        let scene = Scene::new(&[&to]);
        point_view_factor(&scene, DVec3::ZERO, DVec3::Z, 0..scene.len(), params)
    } else {
        let scene = Scene::new(&[&from, &to]);
        view_factor(&scene, scene.mesh_triangles(0), scene.mesh_triangles(1), params)
    };
    if !value.is_finite() {
        return Err(Error::InvalidParameter(format!("case {}: the {} method gave {value}", case.name, params.method)));
    }
    let relative_error = (value - case.geometry.closed_form()) / case.geometry.closed_form();
    let tolerance = tolerance(params.method);
    Ok(CaseResult {
        name: case.name.clone(),
        method: params.method,
        value,
        reference: case.geometry.closed_form(),
        catalogue: case.reference,
        relative_error,
        tolerance,
        within_tolerance: tolerance.map(|t| relative_error.abs() <= t),
        seconds: start.elapsed().as_secs_f64(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_forms_reproduce_the_catalogue() {
        for case in catalogue() {
            let f = case.geometry.closed_form();
            assert!(
                (f - case.reference).abs() < 6e-7,
                "{}: closed form {f} vs catalogue {}",
                case.name,
                case.reference
            );
        }
    }

    /// Sampling methods at their defaults within 0.5 % of the closed form; `disks` adds the
    /// slow coaxial-disk cases.
    fn sampling_methods_within_half_a_percent(disks: bool) {
        for case in catalogue() {
            if !disks && matches!(case.geometry, Geometry::CoaxialDisks { .. }) {
                continue;
            }
            for method in [Method::Hemicube, Method::CubicTetrahedron, Method::Hemisphere] {
                let r = run_case(&case, &AreaParams { method, ..Default::default() }).unwrap();
                assert!(r.relative_error.abs() < 5e-3, "{} by {method}: {:e}", case.name, r.relative_error);
            }
        }
    }

    #[test]
    fn sampling_methods_meet_half_a_percent_at_their_defaults() {
        sampling_methods_within_half_a_percent(false);
    }

    #[test]
    #[ignore = "slow (about a minute): run with cargo test --release -- --ignored"]
    fn sampling_methods_meet_half_a_percent_on_the_disks_too() {
        sampling_methods_within_half_a_percent(true);
    }

    #[test]
    fn results_are_judged_against_their_method_s_tolerance() {
        let case = &catalogue()[0];
        let exact = run_case(case, &AreaParams::default()).unwrap();
        assert_eq!((exact.tolerance, exact.within_tolerance), (Some(1e-6), Some(true)));
        // A hemicube of 4 pixels a face edge misses 0.5 %.
        let point = crate::formfactor::PointMethodParams { resolution: 4, ..Default::default() };
        let coarse = run_case(case, &AreaParams { method: Method::Hemicube, point, ..Default::default() }).unwrap();
        assert!(coarse.relative_error.abs() > 5e-3, "{}", coarse.relative_error);
        assert_eq!((coarse.tolerance, coarse.within_tolerance), (Some(5e-3), Some(false)));
        let biased = run_case(case, &AreaParams { method: Method::PixelCount, ..Default::default() }).unwrap();
        assert_eq!((biased.tolerance, biased.within_tolerance), (None, None));
    }

    #[test]
    fn analytic_meets_1e6_on_every_unoccluded_case() {
        let params = AreaParams::default();
        for case in catalogue() {
            let r = run_case(&case, &params).unwrap();
            let exact = case.geometry.closed_form();
            let err = (r.value - exact).abs() / exact;
            assert!(err < 1e-6, "{}: {} vs {exact} ({err:e})", case.name, r.value);
        }
    }
}
