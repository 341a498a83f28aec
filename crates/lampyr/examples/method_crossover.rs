//! Where the analytic method overtakes the focused view: points per second of each on emitters of
//! growing numbers of triangles, 1 m above a 2 m × 2 m grid of 32 × 32 points, with their largest
//! relative difference. Flat panels (nothing shades) and spiral lamps (the lamp shades itself).
//!
//! `cargo run --release -p lampyr --example method_crossover`

use std::time::Instant;

use glam::{DMat4, DVec3};
use lampyr::formfactor::Method;
use lampyr::lamp::{Resolution, SpiralCfl, TUBE_OBJECT};
use lampyr::lighting::{illuminance, IlluminanceMethod, IlluminanceParams, LightScene, SurfaceSource};
use lampyr::progress::Silent;
use lampyr::Mesh;

/// Points per second of `method` and its values.
fn rate(scene: &LightScene, points: &[(DVec3, DVec3)], method: IlluminanceMethod) -> lampyr::Result<(f64, Vec<f64>)> {
    let params = IlluminanceParams { method, ..Default::default() };
    let start = Instant::now();
    let e = illuminance(scene, points, &params, &Silent)?;
    Ok((points.len() as f64 / start.elapsed().as_secs_f64(), e))
}

fn main() -> lampyr::Result<()> {
    let n = 32;
    let points: Vec<(DVec3, DVec3)> = (0..n * n)
        .map(|k| {
            let (i, j) = ((k % n) as f64, (k / n) as f64);
            (DVec3::new(-1.0 + (i + 0.5) * 2.0 / n as f64, -1.0 + (j + 0.5) * 2.0 / n as f64, 0.0), DVec3::Z)
        })
        .collect();
    let mut cases: Vec<(String, Mesh, Vec<bool>)> = Vec::new();
    for cells in [1, 4, 8, 16, 32] {
        let mut mesh = lampyr::primitives::rectangle(0.6, 0.6, cells, cells)?;
        // Facing down, 1 m up.
        mesh.transform(
            DMat4::from_translation(DVec3::new(0.0, 0.0, 1.0)) * DMat4::from_rotation_x(std::f64::consts::PI),
        );
        let emits = vec![true; mesh.len()];
        cases.push((format!("panel {cells}x{cells}"), mesh, emits));
    }
    for around in [4, 6, 8] {
        let mut lamp = SpiralCfl::preset("23W")?;
        lamp.resolution = Resolution::around(around);
        let mut mesh = lamp.mesh()?;
        mesh.transform(
            DMat4::from_translation(DVec3::new(0.0, 0.0, 1.0)) * DMat4::from_rotation_x(std::f64::consts::PI),
        );
        let tube = mesh.objects.iter().position(|o| o.name == TUBE_OBJECT).expect("a tube") as u32;
        let emits = (0..mesh.len()).map(|t| mesh.triangle_object[t] == tube).collect();
        cases.push((format!("spiral, {around} around"), mesh, emits));
    }
    println!(
        "{:<20} {:>10} {:>14} {:>14} {:>8} {:>12}",
        "emitter", "emitting", "focused pt/s", "analytic pt/s", "ratio", "max |rel d|"
    );
    for (name, mesh, emits) in &cases {
        let exitance: Vec<f64> = emits.iter().map(|&e| if e { 1000.0 } else { 0.0 }).collect();
        let scene = LightScene::new(&[SurfaceSource { mesh, exitance: &exitance }], &[], vec![])?;
        let (focused, a) = rate(&scene, &points, IlluminanceMethod::Focused)?;
        let (analytic, b) = rate(&scene, &points, IlluminanceMethod::FormFactor(Method::Analytic))?;
        let worst = a.iter().zip(&b).map(|(x, y)| ((x - y) / y).abs()).fold(0.0, f64::max);
        let count = emits.iter().filter(|&&e| e).count();
        println!("{name:<20} {count:>10} {focused:>14.0} {analytic:>14.0} {:>8.2} {worst:>12.1e}", analytic / focused);
    }
    Ok(())
}
