//! Where the sampled form factors are computed: on the CPU (the default) or on a graphics card,
//! chosen here, above both back ends ([`crate::formfactor`] and `crate::gpu`).
//!
//! The GPU back end (cargo feature `gpu`) renders the same item buffers as the CPU rasteriser, with
//! the same pixel weights, for the hemicube and the cubic tetrahedron. Code that takes a [`Device`]
//! falls back to the CPU, with a note to its progress reporter, where the build has no GPU support
//! or the machine no adapter.

use crate::formfactor::area::AreaParams;
#[cfg(feature = "gpu")]
use crate::formfactor::matrix::{patch_of_triangles, MatrixStats};
use crate::formfactor::matrix::{
    view_factor_matrix_dense, view_factor_matrix_sparse, MatrixOptions, SparseViewFactors, ViewFactorMatrix,
};
use crate::formfactor::Method;
use crate::patch::Patch;
use crate::progress::Progress;
use crate::{Error, Result, Scene};

/// The device that renders hemicubes and cubic tetrahedra.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Device {
    /// The CPU rasteriser, on every core.
    #[default]
    Cpu,
    /// A graphics card through wgpu (Vulkan, or OpenGL through EGL), when the build has the `gpu`
    /// feature and the machine an adapter; the first found, `WGPU_BACKEND` (`vulkan`, `gl`)
    /// choosing among back ends.
    Gpu,
}

impl Device {
    pub const ALL: [Device; 2] = [Device::Cpu, Device::Gpu];

    /// The name used on the command line, in scene files and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Device::Cpu => "cpu",
            Device::Gpu => "gpu",
        }
    }
}

impl std::fmt::Display for Device {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Device {
    type Err = Error;
    fn from_str(s: &str) -> Result<Device> {
        Device::ALL
            .into_iter()
            .find(|d| d.name() == s)
            .ok_or_else(|| Error::InvalidParameter(format!("unknown device {s:?} (expected one of: cpu, gpu)")))
    }
}

/// The error of a build without the `gpu` feature.
#[cfg(not(feature = "gpu"))]
pub(crate) fn no_gpu_support() -> Error {
    Error::Device("this build of lampyr has no GPU back end (build it with the cargo feature `gpu`)".into())
}

/// [`view_factor_matrix_on`] as [`SparseViewFactors`] under `options`: the analytic method
/// computes it sparse ([`view_factor_matrix_sparse`]), the others dense first.
pub fn view_factor_matrix_sparse_on(
    scene: &Scene,
    patches: &[Patch],
    params: &AreaParams,
    options: &MatrixOptions,
    device: Device,
    progress: &dyn Progress,
) -> crate::Result<(SparseViewFactors, Device, Option<String>)> {
    options.check()?;
    if params.method == Method::Analytic {
        let why = (device == Device::Gpu)
            .then(|| format!("the {} method does not render, so --device gpu changes nothing for it", params.method));
        return Ok((view_factor_matrix_sparse(scene, patches, params, options, progress)?, Device::Cpu, why));
    }
    let (dense, used, why) = view_factor_matrix_on(scene, patches, params, options, device, progress)?;
    Ok((SparseViewFactors::from_dense(&dense, *options), used, why))
}

/// [`view_factor_matrix`](crate::formfactor::matrix::view_factor_matrix), its hemicubes or cubic
/// tetrahedra rendered on `device` where the method is one of those; returns the matrix and the
/// device that did the work. Asked for the GPU where there is none (no adapter, a build without the
/// `gpu` feature, a device that cannot take the scene or fails), it computes on the CPU and gives
/// the reason as the third value; asked for it with a method that does not render, it computes on
/// the CPU and says so there. Progress goes to `progress` ([`view_factor_matrix_dense`]; on the
/// GPU a unit a row, in batches). `options.tolerance` is the analytic method's.
pub fn view_factor_matrix_on(
    scene: &Scene,
    patches: &[Patch],
    params: &AreaParams,
    options: &MatrixOptions,
    device: Device,
    progress: &dyn Progress,
) -> crate::Result<(ViewFactorMatrix, Device, Option<String>)> {
    let cpu = || view_factor_matrix_dense(scene, patches, params, options, progress);
    let rendered = matches!(params.method, Method::Hemicube | Method::PixelCount | Method::CubicTetrahedron);
    if device == Device::Gpu && rendered {
        #[cfg(feature = "gpu")]
        match crate::gpu::Gpu::shared() {
            Ok(gpu) => {
                let n = patches.len();
                let mut values = vec![0.0; n * n];
                // A device that cannot take the scene, or fails on the way, hands the work to the CPU.
                return match gpu_matrix(gpu, scene, patches, params, &mut values, progress) {
                    Ok(()) => {
                        let areas = patches.iter().map(|p| p.area).collect();
                        let stats = MatrixStats::default();
                        Ok((ViewFactorMatrix { n, values, areas, stats, row_errors: None }, Device::Gpu, None))
                    }
                    Err(crate::Error::Device(e)) => Ok((cpu()?, Device::Cpu, Some(e))),
                    Err(e) => Err(e),
                };
            }
            Err(e) => return Ok((cpu()?, Device::Cpu, Some(e.to_string()))),
        }
        #[cfg(not(feature = "gpu"))]
        return Ok((cpu()?, Device::Cpu, Some(no_gpu_support().to_string())));
    }
    let why = (device == Device::Gpu)
        .then(|| format!("the {} method does not render, so --device gpu changes nothing for it", params.method));
    Ok((cpu()?, Device::Cpu, why))
}

/// The rows of the sampled matrix on the graphics card: every quadrature point of every patch in
/// one stream of batches, each point's factors added to its patch's row.
#[cfg(feature = "gpu")]
fn gpu_matrix(
    gpu: &crate::gpu::Gpu,
    scene: &Scene,
    patches: &[Patch],
    params: &AreaParams,
    values: &mut [f64],
    progress: &dyn Progress,
) -> crate::Result<()> {
    use crate::formfactor::quadrature::for_each_triangle_point;
    use crate::gpu::{Projector, Solid};
    let n = patches.len();
    let target_of = patch_of_triangles(scene, patches);
    let resolution = params.point.resolution;
    let solid = match params.method {
        Method::Hemicube => Solid::Hemicube { resolution, weighting: crate::formfactor::Weighting::DeltaFormFactor },
        Method::PixelCount => Solid::Hemicube { resolution, weighting: crate::formfactor::Weighting::PixelCount },
        _ => Solid::CubicTetrahedron { resolution },
    };
    let mut projector = Projector::new(gpu, scene, solid, false)?;
    let m = params.source_subdivision.unwrap_or(1);
    // A few thousand patches' points at a time keeps the list of points small.
    progress.stage("view-factor rows", n as u64);
    for first in (0..n).step_by(4096) {
        if progress.cancelled() {
            return Err(Error::Cancelled);
        }
        let mut points = Vec::new();
        let mut owner: Vec<(usize, f64)> = Vec::new();
        for (i, patch) in patches.iter().enumerate().skip(first).take(4096) {
            for tri in &patch.triangles {
                for_each_triangle_point(tri[0], tri[1], tri[2], m, |x, w| {
                    points.push((x, patch.normal));
                    owner.push((i, w));
                });
            }
        }
        projector.factors(&points, &mut |k, t, _, f| {
            let (i, w) = owner[k];
            let j = target_of[t as usize];
            if j != u32::MAX {
                values[i * n + j as usize] += w * f;
            }
        })?;
        progress.advance((n - first).min(4096) as u64);
    }
    for (i, patch) in patches.iter().enumerate() {
        if patch.area > 0.0 {
            values[i * n..(i + 1) * n].iter_mut().for_each(|v| *v /= patch.area);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_gpu_matrix_is_the_cpu_matrix_up_to_the_pixels_at_edges() {
        let mesh = crate::formfactor::test_scenes::inward_cube();
        let patch_list = crate::patch::patches(&mesh);
        let scene = Scene::new(&[&mesh]);
        for method in [Method::Hemicube, Method::CubicTetrahedron] {
            let params = AreaParams {
                method,
                point: crate::formfactor::PointMethodParams { resolution: 64, ..Default::default() },
                source_subdivision: Some(2),
            };
            let (gpu, device, why) = view_factor_matrix_on(
                &scene,
                &patch_list,
                &params,
                &Default::default(),
                Device::Gpu,
                &crate::progress::Silent,
            )
            .unwrap();
            if device != Device::Gpu {
                assert!(std::env::var_os("LAMPYR_REQUIRE_GPU").is_none(), "LAMPYR_REQUIRE_GPU is set: {why:?}");
                eprintln!("skipping the GPU matrix: {why:?}");
                return;
            }
            let cpu = crate::formfactor::matrix::view_factor_matrix(&scene, &patch_list, &params);
            // Rows sum alike (a closed cube: 1 less the pixels' rounding), and entries agree to the
            // share of a row that pixels at edges can move.
            for (a, b) in cpu.row_sums().iter().zip(gpu.row_sums()) {
                assert!((a - b).abs() < 1e-6, "{method}: row sums {a} and {b}");
            }
            let worst = cpu.values.iter().zip(&gpu.values).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            assert!(worst < 2e-3, "{method}: largest difference {worst}");
        }
    }

    #[test]
    fn names_round_trip_and_unknown_ones_are_refused() {
        for d in Device::ALL {
            assert_eq!(d.name().parse::<Device>().unwrap(), d);
        }
        let e = "tpu".parse::<Device>().unwrap_err().to_string();
        assert!(e.contains("\"tpu\"") && e.contains("cpu, gpu"), "{e}");
    }
}
