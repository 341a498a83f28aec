//! Rendering a mesh view (`lampyr::render::mesh_view`) at 800 × 800 pixels on one thread: geodesic
//! spheres of 20,480 and 1,003,520 triangles (icosahedron edges cut in 32 and 224), one value per
//! triangle (its centroid's height), from the default three-quarter view, with 1 and 2 samples per
//! pixel along each axis. The time includes projecting the vertices, rasterising, resolving the
//! samples and drawing the colour bar, not writing the PNG.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use lampyr::primitives::geodesic_sphere;
use lampyr::render::{mesh_view, MeshViewOpts};

fn mesh_views(c: &mut Criterion) {
    let mut group = c.benchmark_group("mesh_view");
    group.sample_size(10);
    for subdivisions in [32, 224] {
        let mesh = geodesic_sphere(1.0, subdivisions).expect("valid sphere parameters");
        let values: Vec<f64> = (0..mesh.len())
            .map(|t| {
                let [a, b, c] = mesh.triangle(t);
                (a.z + b.z + c.z) / 3.0
            })
            .collect();
        group.throughput(Throughput::Elements(mesh.len() as u64));
        for supersample in [1, 2] {
            let opts = MeshViewOpts { supersample, ..MeshViewOpts::default() };
            let name = format!("{}_triangles_x{supersample}", mesh.len());
            group.bench_function(name, |b| b.iter(|| mesh_view(&mesh, &values, &opts).expect("valid view")));
        }
    }
    group.finish();
}

criterion_group!(benches, mesh_views);
criterion_main!(benches);
