//! Illuminance from a spiral lamp of about 20,000 triangles on a 100 × 100 grid (2 m × 2 m, 1 m
//! below the lamp): points per second of the focused view, and its error against the exact beam-
//! clipping method on a subset of the points (LAMPYR_REFERENCE_POINTS of them, default 40; 0 skips).
//!
//! `cargo run --release -p lampyr --example lamp_illuminance -- [RESOLUTION] [SEGMENTS_AROUND]`

use std::time::Instant;

use glam::{DMat4, DVec3};
use lampyr::formfactor::Method;
use lampyr::lamp::{Resolution, SpiralCfl, TUBE_OBJECT};
use lampyr::lighting::{illuminance, IlluminanceMethod, IlluminanceParams, LightScene, SurfaceSource};
use lampyr::progress::Silent;
fn main() -> lampyr::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let resolution: usize = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(IlluminanceParams::default().resolution);
    let around: usize = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(24);
    let mut lamp = SpiralCfl::preset("23W")?;
    lamp.resolution = Resolution::around(around);
    let mut mesh = lamp.mesh()?;
    // Base up, tube down, 1 m above the plane z = 0.
    mesh.transform(DMat4::from_translation(DVec3::new(0.0, 0.0, 1.0)) * DMat4::from_rotation_x(std::f64::consts::PI));
    let tube = mesh.objects.iter().position(|o| o.name == TUBE_OBJECT).expect("a tube") as u32;
    let tube_area: f64 = (0..mesh.len())
        .filter(|&t| mesh.triangle_object[t] == tube)
        .map(|t| {
            let [a, b, c] = mesh.triangle(t);
            lampyr::geometry::triangle_area(a, b, c)
        })
        .sum();
    let exitance: Vec<f64> =
        (0..mesh.len()).map(|t| if mesh.triangle_object[t] == tube { 1500.0 / tube_area } else { 0.0 }).collect();
    let scene = LightScene::new(&[SurfaceSource { mesh: &mesh, exitance: &exitance }], &[], vec![])?;
    let n: usize = std::env::var("GRID").ok().and_then(|v| v.parse().ok()).unwrap_or(100);
    let points: Vec<(DVec3, DVec3)> = (0..n * n)
        .map(|k| {
            let (i, j) = (k % n, k / n);
            (
                DVec3::new(-1.0 + (i as f64 + 0.5) * 2.0 / n as f64, -1.0 + (j as f64 + 0.5) * 2.0 / n as f64, 0.0),
                DVec3::Z,
            )
        })
        .collect();
    let params = IlluminanceParams { resolution, ..Default::default() };
    let _ = illuminance(&scene, &points[..points.len().min(500)], &params, &Silent)?; // warm up
    let start = Instant::now();
    let e = illuminance(&scene, &points, &params, &Silent)?;
    let seconds = start.elapsed().as_secs_f64();
    println!(
        "lamp: {} triangles ({} around), focused view {resolution}², {} threads: {} points in {seconds:.3} s = {:.0} points/s",
        mesh.len(),
        around,
        rayon::current_num_threads(),
        points.len(),
        points.len() as f64 / seconds
    );
    // Exact reference on a subset (LAMPYR_REFERENCE_POINTS, default 40).
    let references: usize = std::env::var("LAMPYR_REFERENCE_POINTS").ok().and_then(|v| v.parse().ok()).unwrap_or(40);
    if references == 0 {
        return Ok(());
    }
    let subset: Vec<usize> = (0..points.len()).step_by(points.len().div_ceil(references)).collect();
    let sub_points: Vec<(DVec3, DVec3)> = subset.iter().map(|&k| points[k]).collect();
    let start = Instant::now();
    let exact = illuminance(
        &scene,
        &sub_points,
        &IlluminanceParams { method: IlluminanceMethod::FormFactor(Method::Analytic), ..params },
        &Silent,
    )?;
    let exact_seconds = start.elapsed().as_secs_f64();
    let mut worst: f64 = 0.0;
    let mut sum = 0.0;
    for (k, &i) in subset.iter().enumerate() {
        let err = (e[i] / exact[k] - 1.0).abs();
        if err > 5e-4 {
            println!(
                "  point {i} at {:?}: {} lx against {} lx ({:+.4}%)",
                points[i].0,
                e[i],
                exact[k],
                (e[i] / exact[k] - 1.0) * 100.0
            );
        }
        worst = worst.max(err);
        sum += err;
    }
    println!(
        "against exact beam clipping at {} points ({:.1} points/s): largest error {:.4}%, mean {:.4}%; E {:.2}..{:.2} lx",
        subset.len(),
        subset.len() as f64 / exact_seconds,
        worst * 100.0,
        sum / subset.len() as f64 * 100.0,
        exact.iter().cloned().fold(f64::INFINITY, f64::min),
        exact.iter().cloned().fold(0.0, f64::max),
    );
    Ok(())
}
