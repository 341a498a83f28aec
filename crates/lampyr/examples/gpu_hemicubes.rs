//! Hemicubes per second on the CPU and on the graphics card, on the scene of the room benchmark
//! (`benches/room.sh`): a 4 m × 4 m × 3 m box of 0.0625 m patches with the 23 W spiral lamp of 12
//! quadrilaterals around hung in it, 51,316 triangles. The hemicubes stand at the centroids of
//! evenly spaced triangles, room and lamp alike, and report both sides of what they see (as the
//! radiosity's rows do). Each device renders the same points; the GPU's factors are checked
//! against the CPU's.
//!
//! `cargo run --release -p lampyr --features gpu --example gpu_hemicubes -- [POINTS] [RESOLUTION...]`
//! (defaults: 512 points at 128, 256 and 512). `WGPU_BACKEND=gl` picks OpenGL (Mesa's llvmpipe on
//! a machine without a graphics card).

use std::time::Instant;

use glam::DMat4;
use lampyr::formfactor::{Hemicube, Weighting};
use lampyr::geometry::DVec3;
use lampyr::gpu::{Gpu, Projector, Solid};
use lampyr::lamp::SpiralCfl;
use lampyr::primitives::{box_mesh, Facing};
use lampyr::Scene;
use rayon::prelude::*;

/// The room benchmark's scene.
fn room_scene() -> Scene {
    let mut room = box_mesh(DVec3::new(4.0, 4.0, 3.0), [64, 64, 48], Facing::Inward).expect("a box");
    room.transform(DMat4::from_translation(DVec3::new(2.0, 2.0, 1.5)));
    let mut spiral = SpiralCfl::preset("23W").expect("a preset");
    spiral.resolution.segments_around = 12;
    let mut lamp = spiral.mesh().expect("the lamp");
    lamp.transform(DMat4::from_translation(DVec3::new(2.0, 2.0, 2.3)) * DMat4::from_rotation_x(std::f64::consts::PI));
    Scene::new(&[&room, &lamp])
}

/// The sided factors of every point on the CPU (both cores), summed per point and side.
fn cpu_run(scene: &Scene, points: &[(DVec3, DVec3)], resolution: usize) -> Vec<[f64; 2]> {
    points
        .par_iter()
        .map_init(
            || Hemicube::new(resolution, Weighting::DeltaFormFactor),
            |cube, &(p, n)| {
                let mut sums = [0.0; 2];
                cube.sided_factors(scene, p, n, &mut |_, front, f| sums[usize::from(!front)] += f);
                sums
            },
        )
        .collect()
}

fn gpu_run(projector: &mut Projector, points: &[(DVec3, DVec3)]) -> Vec<[f64; 2]> {
    let mut sums = vec![[0.0; 2]; points.len()];
    projector.factors(points, &mut |k, _, front, f| sums[k][usize::from(!front)] += f).expect("the GPU renders");
    sums
}

fn main() {
    let args: Vec<usize> = std::env::args().skip(1).filter_map(|s| s.parse().ok()).collect();
    let count = args.first().copied().unwrap_or(512);
    let resolutions = if args.len() > 1 { args[1..].to_vec() } else { vec![128, 256, 512] };
    let scene = room_scene();
    let step = (scene.len() / count).max(1);
    let points: Vec<(DVec3, DVec3)> = (0..scene.len())
        .step_by(step)
        .take(count)
        .map(|t| {
            let [a, b, c] = scene.triangles[t];
            ((a + b + c) / 3.0, scene.normals[t])
        })
        .collect();
    let gpu = match Gpu::shared() {
        Ok(gpu) => gpu,
        Err(e) => {
            eprintln!("no GPU: {e}");
            std::process::exit(1);
        }
    };
    println!(
        "scene: {} triangles; {} hemicubes a run; CPU threads: {}",
        scene.len(),
        points.len(),
        rayon::current_num_threads()
    );
    println!("GPU: {}", gpu.description());
    println!("| resolution | CPU hemicubes/s | GPU hemicubes/s | GPU / CPU | batch | largest difference of a sum |");
    println!("|---:|---:|---:|---:|---:|---:|");
    for n in resolutions {
        let solid = Solid::Hemicube { resolution: n, weighting: Weighting::DeltaFormFactor };
        let mut projector = Projector::new(gpu, &scene, solid, true).expect("the GPU takes the scene");
        // Warm up both (shader compilation, the CPU's buffers), then time the median of three.
        let warm = &points[..points.len().min(2 * projector.batch_size())];
        gpu_run(&mut projector, warm);
        cpu_run(&scene, &points[..points.len().min(16)], n);
        let mut cpu_times = Vec::new();
        let mut gpu_times = Vec::new();
        let (mut cpu_sums, mut gpu_sums) = (Vec::new(), Vec::new());
        for _ in 0..3 {
            let t = Instant::now();
            cpu_sums = cpu_run(&scene, &points, n);
            cpu_times.push(t.elapsed().as_secs_f64());
            let t = Instant::now();
            gpu_sums = gpu_run(&mut projector, &points);
            gpu_times.push(t.elapsed().as_secs_f64());
        }
        cpu_times.sort_by(f64::total_cmp);
        gpu_times.sort_by(f64::total_cmp);
        let worst = cpu_sums
            .iter()
            .zip(&gpu_sums)
            .flat_map(|(a, b)| [(a[0] - b[0]).abs(), (a[1] - b[1]).abs()])
            .fold(0.0, f64::max);
        let (c, g) = (points.len() as f64 / cpu_times[1], points.len() as f64 / gpu_times[1]);
        println!("| {n} | {c:.0} | {g:.0} | {:.2} | {} | {worst:.1e} |", g / c, projector.batch_size());
    }
}
