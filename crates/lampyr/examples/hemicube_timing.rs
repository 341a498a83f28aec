//! Thread CPU time per hemicube on three scenes, one thread:
//! `cargo run --release -p lampyr --example hemicube_timing`.
//!
//! - sphere: the 20,480-triangle geodesic sphere of 5 cm radius of the `formfactors` benchmark,
//!   64 points on a plane 1 m below it, facing up (most triangles smaller than a pixel);
//! - ceiling: a 4 m × 4 m ceiling grid of 20,000 triangles 1 m above 64 points facing up;
//! - room: a closed 4 m × 4 m × 3 m room cut into 0.125 m cells (10,240 triangles, facing inward),
//!   hemicubes at 64 cell centres on the floor and on a wall;
//! - sphere far: the sphere and its points in projected coordinates (450 km east, 5,200 km
//!   north, 120 m up).
//!
//! CPU time from /proc/thread-self/schedstat (steadier than wall time on a shared machine).

use lampyr::formfactor::{Hemicube, PointFormFactor, Weighting};
use lampyr::geometry::DVec3;
use lampyr::mesh::NO_MATERIAL;
use lampyr::primitives::{box_mesh, geodesic_sphere, Facing};
use lampyr::{Mesh, MeshBuilder, Scene};

fn thread_cpu_ns() -> Option<u64> {
    std::fs::read_to_string("/proc/thread-self/schedstat").ok()?.split_whitespace().next()?.parse().ok()
}

fn ceiling() -> Mesh {
    let n = 100;
    let at = |i: usize, j: usize| DVec3::new(-2.0 + 4.0 * i as f64 / n as f64, -2.0 + 4.0 * j as f64 / n as f64, 1.0);
    let mut b = MeshBuilder::new("ceiling");
    for j in 0..n {
        for i in 0..n {
            // Facing down, towards the points.
            for t in [[at(i, j), at(i, j + 1), at(i + 1, j + 1)], [at(i, j), at(i + 1, j + 1), at(i + 1, j)]] {
                let corners: Vec<u32> = t.iter().map(|&p| b.add_vertex(p)).collect();
                b.add_polygon(&corners, NO_MATERIAL).expect("valid triangle");
            }
        }
    }
    b.finish()
}

/// Receiving points: position and unit normal.
type Points = [(DVec3, DVec3)];

fn main() {
    let sphere = geodesic_sphere(0.05, 32).expect("valid sphere");
    let room = box_mesh(DVec3::new(4.0, 4.0, 3.0), [32, 32, 24], Facing::Inward).expect("valid room");
    let grid = ceiling();
    let below: Vec<(DVec3, DVec3)> = (0..64)
        .map(|k| (DVec3::new((k % 8) as f64 * 0.1 - 0.35, (k / 8) as f64 * 0.1 - 0.35, -1.0), DVec3::Z))
        .collect();
    let under: Vec<(DVec3, DVec3)> =
        (0..64).map(|k| (DVec3::new((k % 8) as f64 * 0.4 - 1.4, (k / 8) as f64 * 0.4 - 1.4, 0.0), DVec3::Z)).collect();
    let in_room: Vec<(DVec3, DVec3)> = (0..64)
        .map(|k| {
            let (a, b) = ((k % 8) as f64 * 0.375 - 1.3125, (k / 8) as f64 * 0.375 - 1.3125);
            if k % 2 == 0 {
                (DVec3::new(a, b, -1.5), DVec3::Z)
            } else {
                (DVec3::new(-2.0, a, b * 0.75), DVec3::X)
            }
        })
        .collect();
    let far = DVec3::new(4.5e5, 5.2e6, 120.0);
    let mut far_sphere = sphere.clone();
    far_sphere.vertices.iter_mut().for_each(|v| *v += far);
    let far_below: Vec<(DVec3, DVec3)> = below.iter().map(|&(p, n)| (p + far, n)).collect();
    let cases: [(&str, &Mesh, &Points); 4] = [
        ("sphere", &sphere, &below),
        ("ceiling", &grid, &under),
        ("room", &room, &in_room),
        ("sphere far", &far_sphere, &far_below),
    ];
    println!("| scene | triangles | N | CPU µs per hemicube | sum of factors |");
    println!("|---|---:|---:|---:|---:|");
    for (name, mesh, points) in cases {
        let scene = Scene::new(&[mesh]);
        for n in [128, 256] {
            let mut cube = Hemicube::new(n, Weighting::DeltaFormFactor);
            let mut sum = 0.0;
            cube.point_factors(&scene, points[0].0, points[0].1, &mut |_, f| sum += f); // warm-up
            let mut best = f64::INFINITY;
            for _ in 0..3 {
                let start = thread_cpu_ns();
                sum = 0.0;
                for &(p, normal) in points {
                    cube.point_factors(&scene, p, normal, &mut |_, f| sum += f);
                }
                if let (Some(a), Some(b)) = (start, thread_cpu_ns()) {
                    best = best.min((b - a) as f64 * 1e-3 / points.len() as f64);
                }
            }
            println!("| {name} | {} | {n} | {best:.0} | {sum:.6} |", scene.len());
        }
    }
}
