//! Rays per second on the benchmark mesh (a bumpy geodesic sphere of 100,820 triangles, see
//! `common::bumpy_sphere`) with incoherent rays (origins uniform in its bounds, directions uniform,
//! fixed seed), closest hit and any hit, batched over the rayon pool, and the build; and the same
//! mesh and rays in projected coordinates (moved 450 km east and 5,200 km north), one thread.

mod common;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use lampyr::bvh::{BuildOptions, Bvh};

const BATCH: usize = 200_000;

fn rays(c: &mut Criterion) {
    let mesh = common::bumpy_sphere();
    let triangles = mesh.triangle_corners();
    let bvh = Bvh::build(&triangles);
    let rays = common::incoherent_rays(&mesh.bounds(), BATCH, common::RAY_SEED);

    let mut group = c.benchmark_group("rays");
    group.sample_size(10);
    group.throughput(Throughput::Elements(BATCH as u64));
    let mut hits = vec![None; BATCH];
    group.bench_function("closest_hit_batch", |b| b.iter(|| bvh.closest_hit_batch(&rays, f64::INFINITY, &mut hits)));
    let mut any = vec![false; BATCH];
    group.bench_function("any_hit_batch", |b| b.iter(|| bvh.any_hit_batch(&rays, f64::INFINITY, &mut any)));
    group.bench_function("closest_hit_one_thread", |b| {
        b.iter(|| rays.iter().filter(|r| bvh.closest_hit(r, f64::INFINITY).is_some()).count())
    });
    group.finish();

    // Far from the origin the corners are no longer exact f32s, so both sides of this pair trace
    // from the f64 corners: compare them with each other, not with the group above.
    let offset = lampyr::geometry::DVec3::new(4.5e5, 5.2e6, 120.0);
    let moved = |origin| {
        let far: Vec<_> = triangles.iter().map(|t| t.map(|p| p + origin)).collect();
        let bvh = Bvh::build_with(&far, BuildOptions { compact_when_lossless: false, ..Default::default() });
        let rays: Vec<_> = rays.iter().map(|r| lampyr::bvh::Ray { origin: r.origin + origin, dir: r.dir }).collect();
        (bvh, rays)
    };
    let mut group = c.benchmark_group("rays_projected_coordinates");
    group.sample_size(10);
    group.throughput(Throughput::Elements(BATCH as u64));
    for (name, origin) in
        [("closest_hit_one_thread_origin", lampyr::geometry::DVec3::ZERO), ("closest_hit_one_thread_far", offset)]
    {
        let (bvh, rays) = moved(origin);
        group.bench_function(name, |b| {
            b.iter(|| rays.iter().filter(|r| bvh.closest_hit(r, f64::INFINITY).is_some()).count())
        });
    }
    group.finish();

    let mut group = c.benchmark_group("build");
    group.sample_size(10);
    group.throughput(Throughput::Elements(triangles.len() as u64));
    for parallel in [true, false] {
        let name = if parallel { "parallel" } else { "serial" };
        group.bench_function(name, |b| {
            b.iter_batched(
                || (),
                |_| Bvh::build_with(&triangles, BuildOptions { parallel, ..Default::default() }),
                BatchSize::PerIteration,
            )
        });
    }
    group.finish();
}

criterion_group!(benches, rays);
criterion_main!(benches);
