//! A scene of a million triangles, end to end, with the time and the peak memory of each step.
//!
//! `million_triangles write DIR` makes a luminous ceiling, a 2 m × 2 m rectangle 1 m above the
//! floor facing down, of 708 × 708 quadrilaterals (1,002,528 triangles), and writes it with the
//! engine's writers as `DIR/ceiling.ply` (binary PLY) and `DIR/ceiling.stl` (binary STL).
//!
//! `million_triangles read FILE [POINTS]` reads one of them, builds the BVH, traces a million rays
//! from the floor up to the ceiling (each must hit it, at height 1 m), and computes the illuminance
//! at POINTS (default 16) points of the floor from the ceiling emitting 1,000 lm/m², checked against
//! the closed form (Howell's rectangle from under its corner, four of them about each point).
//!
//! Each step prints its time and the process's resident memory now and at its peak so far (VmRSS
//! and VmHWM of /proc/self/status, Linux). Run `read` as a process of its own (scripts/million-triangles
//! does) so that its peak is that of reading and running, not of making the mesh.

use std::path::{Path, PathBuf};
use std::time::Instant;

use lampyr::bvh::Ray;
use lampyr::formfactor::closed_form::parallel_rectangle_corner;
use lampyr::geometry::{DMat4, DVec3};
use lampyr::io::{load_mesh, save_mesh, LoadOptions};
use lampyr::lighting::{illuminance, IlluminanceParams, LightScene, SurfaceSource};
use lampyr::progress::Silent;
use lampyr::rng::Pcg32;
use lampyr::{Error, Result, Scene};

/// Quadrilaterals along each side of the ceiling.
const CELLS: usize = 708;
/// Exitance of the ceiling, lm/m².
const EXITANCE: f64 = 1000.0;

/// A field of /proc/self/status in MiB (VmRSS, VmHWM), where the system tells it.
fn memory_mib(field: &str) -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with(field))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}

fn step(name: &str, start: Instant) {
    let mib = |f| memory_mib(f).map_or("?".to_string(), |m| format!("{m:.0}"));
    println!(
        "{name:44} {:7.2} s   RSS {:>5} MiB   peak {:>5} MiB",
        start.elapsed().as_secs_f64(),
        mib("VmRSS:"),
        mib("VmHWM:")
    );
}

fn write(dir: &Path) -> Result<()> {
    let start = Instant::now();
    let mut ceiling = lampyr::primitives::rectangle(2.0, 2.0, CELLS, CELLS)?;
    ceiling.flip();
    ceiling.transform(DMat4::from_translation(DVec3::new(0.0, 0.0, 1.0)));
    step(&format!("make the ceiling ({} triangles)", ceiling.len()), start);
    for name in ["ceiling.ply", "ceiling.stl"] {
        let start = Instant::now();
        save_mesh(&dir.join(name), &ceiling)?;
        step(&format!("write {name}"), start);
    }
    Ok(())
}

fn read(file: &Path, points: usize) -> Result<()> {
    let size = std::fs::metadata(file).map_err(|e| Error::io(file, e))?.len();
    println!("{} ({:.1} MiB)", file.display(), size as f64 / (1 << 20) as f64);
    let start = Instant::now();
    let mesh = load_mesh(file, LoadOptions::default())?;
    step(&format!("read {} triangles, {} vertices", mesh.len(), mesh.vertices.len()), start);

    let start = Instant::now();
    let scene = Scene::new(&[&mesh]);
    step(&format!("build the BVH ({} nodes)", scene.bvh.node_count()), start);

    // A million rays from the floor, steep enough to meet the ceiling.
    let start = Instant::now();
    let mut rng = Pcg32::from_key(1);
    let rays: Vec<Ray> = (0..1_000_000)
        .map(|_| {
            let origin = DVec3::new(1.6 * rng.next_f64() - 0.8, 1.6 * rng.next_f64() - 0.8, 0.0);
            let dir = DVec3::new(0.3 * rng.next_f64() - 0.15, 0.3 * rng.next_f64() - 0.15, 1.0);
            Ray { origin, dir }
        })
        .collect();
    let mut hits = vec![None; rays.len()];
    scene.bvh.closest_hit_batch(&rays, f64::INFINITY, &mut hits);
    let on_ceiling = hits.iter().filter(|h| h.is_some_and(|h| (h.t - 1.0).abs() < 1e-9 && h.front)).count();
    step(&format!("trace 1,000,000 rays ({on_ceiling} hit the ceiling)"), start);
    drop((rays, hits));
    if on_ceiling != 1_000_000 {
        return Err(Error::InvalidParameter(format!("{} rays missed the ceiling", 1_000_000 - on_ceiling)));
    }

    // Illuminance on the floor against E = M Σ F over the four rectangles about the point.
    let start = Instant::now();
    let exitance = vec![EXITANCE; mesh.len()];
    let lights = LightScene::new(&[SurfaceSource { mesh: &mesh, exitance: &exitance }], &[], vec![])?;
    step("prepare the ceiling as a light source", start);
    let start = Instant::now();
    let floor: Vec<(DVec3, DVec3)> =
        (0..points).map(|k| (DVec3::new(-0.75 + 1.5 * k as f64 / points.max(2) as f64, 0.3, 0.0), DVec3::Z)).collect();
    let lux = illuminance(&lights, &floor, &IlluminanceParams::default(), &Silent)?;
    let mut worst: f64 = 0.0;
    for (&(p, _), &e) in floor.iter().zip(&lux) {
        let f: f64 = [(1.0 - p.x, 1.0 - p.y), (1.0 + p.x, 1.0 - p.y), (1.0 - p.x, 1.0 + p.y), (1.0 + p.x, 1.0 + p.y)]
            .iter()
            .map(|&(a, b)| parallel_rectangle_corner(a, b, 1.0))
            .sum();
        worst = worst.max((e / (EXITANCE * f) - 1.0).abs());
    }
    step(&format!("illuminance at {points} points (worst error {worst:.1e})"), start);
    Ok(())
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.iter().map(String::as_str).collect::<Vec<_>>().as_slice() {
        ["write", dir] => write(&PathBuf::from(dir)),
        ["read", file] => read(Path::new(file), 16),
        ["read", file, points] => read(Path::new(file), points.parse().unwrap_or(16)),
        _ => {
            eprintln!("usage: million_triangles write DIR | million_triangles read FILE [POINTS]");
            std::process::exit(2)
        }
    }
}
