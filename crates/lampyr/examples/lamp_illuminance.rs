//! Illuminance from a spiral lamp of about 20,000 triangles on a 100 × 100 grid (2 m × 2 m, 1 m
//! below the lamp): points per second of the focused view at each tolerance, its error against the
//! exact beam-clipping method on a subset of the points (LAMPYR_REFERENCE_POINTS of them, default
//! 40; 0 skips), and how its estimated error compares with that true error.
//!
//! `cargo run --release --example lamp_illuminance -- [RESOLUTION] [SEGMENTS_AROUND]`
//!
//! Environment: GRID (points along a side, default 100), HEIGHT (m from the plane to the lamp's
//! centre, default 1), SIDE (m, the grid's side, default 2), TOLERANCES (comma-separated relative
//! tolerances, default "1e-9,0.001"; 1e-9 clips every triangle the pixels find an occlusion boundary across),
//! LAMPYR_REFERENCE_CACHE (a file to keep the exact values in between runs).

use std::time::Instant;

use glam::{DMat4, DVec3};
use lampyr::formfactor::Method;
use lampyr::lamp::{Resolution, SpiralCfl, TUBE_OBJECT};
use lampyr::lighting::{illuminance_with_errors, IlluminanceMethod, IlluminanceParams, LightScene, SurfaceSource};
use lampyr::progress::Silent;

fn env<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

fn main() -> lampyr::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let resolution: usize = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(IlluminanceParams::default().resolution);
    let around: usize = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(24);
    let height: f64 = env("HEIGHT", 1.0);
    let side: f64 = env("SIDE", 2.0);
    let mut lamp = SpiralCfl::preset("23W")?;
    lamp.resolution = Resolution::around(around);
    let mut mesh = lamp.mesh()?;
    // Base up, tube down, `height` above the plane z = 0.
    mesh.transform(
        DMat4::from_translation(DVec3::new(0.0, 0.0, height)) * DMat4::from_rotation_x(std::f64::consts::PI),
    );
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
    let n: usize = env("GRID", 100);
    let points: Vec<(DVec3, DVec3)> = (0..n * n)
        .map(|k| {
            let (i, j) = (k % n, k / n);
            let at = |i: usize| side * (-0.5 + (i as f64 + 0.5) / n as f64);
            (DVec3::new(at(i), at(j), 0.0), DVec3::Z)
        })
        .collect();
    println!(
        "lamp: {} triangles ({around} around) {height} m above a {side} m grid of {} points, focused view {resolution}², {} threads",
        mesh.len(),
        points.len(),
        rayon::current_num_threads(),
    );

    // Exact reference on a subset (LAMPYR_REFERENCE_POINTS, default 40).
    let references: usize = env("LAMPYR_REFERENCE_POINTS", 40);
    // Spread over the rows and the columns: a golden-ratio sequence of indices.
    let mut subset: Vec<usize> = (0..references.min(points.len()))
        .map(|k| (k as f64 * 0.618_033_988_75).fract())
        .map(|u| (u * points.len() as f64) as usize)
        .collect();
    subset.sort_unstable();
    subset.dedup();
    let sub_points: Vec<(DVec3, DVec3)> = subset.iter().map(|&k| points[k]).collect();
    let cache = std::env::var("LAMPYR_REFERENCE_CACHE").ok();
    let cached: Option<Vec<f64>> = cache
        .as_ref()
        .and_then(|c| std::fs::read_to_string(c).ok())
        .map(|text| text.split_whitespace().filter_map(|v| v.parse().ok()).collect())
        .filter(|v: &Vec<f64>| v.len() == subset.len());
    let exact = match cached {
        Some(values) => values,
        None if subset.is_empty() => Vec::new(),
        None => {
            let start = Instant::now();
            let analytic =
                IlluminanceParams { method: IlluminanceMethod::FormFactor(Method::Analytic), ..Default::default() };
            let values = illuminance_with_errors(&scene, &sub_points, &analytic, &Silent)?.values;
            println!("exact beam clipping: {:.2} points/s", subset.len() as f64 / start.elapsed().as_secs_f64());
            if let Some(c) = &cache {
                let text: Vec<String> = values.iter().map(|v| format!("{v:e}")).collect();
                std::fs::write(c, text.join("\n")).expect("the reference cache is written");
            }
            values
        }
    };

    let tolerances: Vec<f64> = std::env::var("TOLERANCES")
        .unwrap_or_else(|_| "1e-9,0.001".into())
        .split(',')
        .filter_map(|t| t.trim().parse().ok())
        .collect();
    for tolerance in tolerances {
        let params = IlluminanceParams { resolution, tolerance, ..Default::default() };
        let _ = illuminance_with_errors(&scene, &points[..points.len().min(200)], &params, &Silent)?; // warm up
        let start = Instant::now();
        let result = illuminance_with_errors(&scene, &points, &params, &Silent)?;
        let seconds = start.elapsed().as_secs_f64();
        let (largest_estimate, mean_estimate) = result.relative_errors().unwrap_or((0.0, 0.0));
        println!(
            "tolerance {tolerance:e}: {} points in {seconds:.3} s = {:.0} points/s; estimated error largest {:.4}%, mean {:.4}%",
            points.len(),
            points.len() as f64 / seconds,
            largest_estimate * 100.0,
            mean_estimate * 100.0
        );
        if exact.is_empty() {
            continue;
        }
        let errors = result.errors.as_deref().unwrap_or(&[]);
        let (mut worst, mut sum, mut under) = (0.0f64, 0.0, 0);
        for (k, &i) in subset.iter().enumerate() {
            let err = (result.values[i] / exact[k] - 1.0).abs();
            let estimate = errors.get(i).copied().unwrap_or(0.0) / exact[k];
            if estimate < err / 2.0 {
                under += 1;
                println!(
                    "  point {i} at {:?}: {:+.4}% against exact, estimated {:.4}%",
                    points[i].0,
                    (result.values[i] / exact[k] - 1.0) * 100.0,
                    estimate * 100.0
                );
            }
            worst = worst.max(err);
            sum += err;
        }
        println!(
            "  against exact beam clipping at {} points: largest error {:.4}%, mean {:.4}%; estimate below half the error at {under}",
            subset.len(),
            worst * 100.0,
            sum / subset.len() as f64 * 100.0,
        );
    }
    Ok(())
}
