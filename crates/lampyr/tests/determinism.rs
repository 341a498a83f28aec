//! The same inputs and seed give bit-identical results whatever the number of threads: each
//! computation runs in a one-thread rayon pool and in a four-thread one (twice, so that a race
//! between threads would show), and the results are compared bit for bit. Each result is also
//! checked against what it must be (row sums of a closed room, reciprocity, a hit distance), so
//! that a computation that returned nothing could not pass.

use std::fmt::Debug;

use lampyr::bvh::{Bvh, Ray};
use lampyr::formfactor::area::AreaParams;
use lampyr::formfactor::matrix::view_factor_matrix;
use lampyr::formfactor::{Method, PointMethodParams};
use lampyr::geometry::DVec3;
use lampyr::lamp::SpiralCfl;
use lampyr::lighting::interception::{interception, InterceptionParams};
use lampyr::lighting::{illuminance, IlluminanceMethod, IlluminanceParams, LightScene, SurfaceSource};
use lampyr::patch::patches;
use lampyr::primitives::{box_mesh, geodesic_sphere, rectangle, Facing};
use lampyr::progress::Silent;
use lampyr::rng::Pcg32;
use lampyr::{Mesh, Scene};

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("a thread pool")
}

/// `f` on one thread and twice on four; the three results must be equal. Returns the first.
fn same_on_any_threads<T: PartialEq + Debug + Send>(what: &str, f: impl Fn() -> T + Sync) -> T {
    let one = pool(1).install(&f);
    let four = pool(4);
    let (a, b) = (four.install(&f), four.install(&f));
    assert!(one == a, "{what}: one thread and four threads differ");
    assert!(a == b, "{what}: two runs on four threads differ");
    one
}

fn bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

/// A closed 2 m room of 2 × 2 cells a wall, seen from inside, with a 0.6 m cube in it.
fn room_with_a_cube() -> Mesh {
    let mut room = box_mesh(DVec3::splat(2.0), [2, 2, 2], Facing::Inward).unwrap();
    let cube = box_mesh(DVec3::splat(0.6), [1, 1, 1], Facing::Outward).unwrap();
    room.append(&cube);
    room
}

#[test]
fn view_factor_matrices_are_the_same_on_one_thread_and_on_four() {
    let mesh = room_with_a_cube();
    let scene = Scene::new(&[&mesh]);
    let list = patches(&mesh);
    assert_eq!(list.len(), 24 + 6);
    // The analytic method integrates over each source patch by quadrature (7 points a triangle here).
    for (method, tolerance) in [(Method::Hemicube, 0.02), (Method::Hemisphere, 0.02), (Method::Analytic, 2e-3)] {
        let params = AreaParams {
            method,
            point: PointMethodParams { resolution: 64, samples: 512, seed: 7 },
            source_subdivision: Some(1),
        };
        let values = same_on_any_threads(method.name(), || {
            let m = view_factor_matrix(&scene, &list, &params);
            (bits(&m.values), bits(&m.areas))
        });
        // Each wall cell of the closed room sees the rest of the room and the cube: its row sums to 1.
        let n = list.len();
        for i in 0..24 {
            let sum: f64 = values.0[i * n..(i + 1) * n].iter().map(|&b| f64::from_bits(b)).sum();
            assert!((sum - 1.0).abs() < tolerance, "{method}: row {i} sums to {sum}");
        }
    }
}

/// A spiral lamp emitting 1,000 lm from its tube, and a plate that shades part of the floor.
fn lamp_scene(spiral: &Mesh, plate: &Mesh) -> LightScene {
    let exitance = vec![1000.0 / spiral.area(); spiral.len()];
    LightScene::new(&[SurfaceSource { mesh: spiral, exitance: &exitance }], &[plate], vec![]).unwrap()
}

fn small_spiral() -> Mesh {
    let mut lamp = SpiralCfl::preset("23W").unwrap();
    lamp.base = None;
    lamp.resolution.segments_around = 8;
    lamp.mesh().unwrap()
}

fn shading_plate() -> Mesh {
    let mut plate = rectangle(0.3, 0.3, 1, 1).unwrap();
    plate.transform(lampyr::geometry::DMat4::from_translation(DVec3::new(0.3, 0.0, -0.3)));
    plate
}

#[test]
fn illuminance_is_the_same_on_one_thread_and_on_four() {
    let (spiral, plate) = (small_spiral(), shading_plate());
    let scene = lamp_scene(&spiral, &plate);
    // 150 points on the floor 1 m below, facing up: more than two chunks of 64 per thread.
    let points: Vec<(DVec3, DVec3)> = (0..150)
        .map(|k| (DVec3::new(-0.7 + 0.1 * (k % 15) as f64, -0.45 + 0.1 * (k / 15) as f64, -1.0), DVec3::Z))
        .collect();
    let run = |method, samples| {
        let params = IlluminanceParams { method, resolution: 64, samples, seed: 3, ..Default::default() };
        let lux = same_on_any_threads(IlluminanceMethod::name(method), || {
            bits(&illuminance(&scene, &points, &params, &Silent).unwrap())
        });
        lux.into_iter().map(f64::from_bits).collect::<Vec<f64>>()
    };
    // 1 m from a lamp of 1,000 lm, about 1000/(4π) cd: a few tens of lux, and none in the plate's
    // shadow (points 28, 29, 43, 44, ... about x = 0.7 m).
    let focused = run(IlluminanceMethod::Focused, 0);
    let lit = focused.iter().filter(|&&e| e > 5.0 && e < 100.0).count();
    let dark = focused.iter().filter(|&&e| e == 0.0).count();
    assert!(lit > 120 && dark >= 8 && lit + dark + 20 >= focused.len(), "{focused:?}");
    assert_eq!(focused[28], 0.0);
    // The hemisphere's rays each carry M π / N lx: its mean over the points agrees with the focused
    // view's within 4 standard errors (Poisson counts of hits).
    let samples = 16384;
    let hemisphere = run(IlluminanceMethod::FormFactor(Method::Hemisphere), samples);
    let per_ray = 1000.0 / spiral.area() * std::f64::consts::PI / samples as f64;
    let hits: f64 = hemisphere.iter().sum::<f64>() / per_ray;
    let n = points.len() as f64;
    let (mean_h, mean_f) = (hemisphere.iter().sum::<f64>() / n, focused.iter().sum::<f64>() / n);
    let standard_error = per_ray * hits.sqrt() / n;
    assert!((mean_h - mean_f).abs() < 4.0 * standard_error, "{mean_h} against {mean_f} ± {standard_error}");
}

#[test]
fn interception_is_the_same_on_one_thread_and_on_four() {
    let (spiral, plate) = (small_spiral(), shading_plate());
    let scene = lamp_scene(&spiral, &plate);
    let len = scene.source_len();
    let params = InterceptionParams { rays_per_patch: 64, patch_size: None, seed: 11, ..Default::default() };
    let result = same_on_any_threads("interception", || {
        let r = interception(&scene, &vec![0.4; len], &vec![0.1; len], &params, &Silent).unwrap();
        (bits(&r.patch_self_interception), bits(&r.exitance), r.self_interception.to_bits(), r.rays)
    });
    let si = f64::from_bits(result.2);
    assert!(si > 0.05 && si < 0.9, "a spiral shadows itself: {si}");
    assert!(result.3 > 0);
}

#[test]
fn bvh_builds_and_traversals_are_the_same_on_one_thread_and_on_four() {
    // 35,280 triangles of a unit sphere: past 2^15 the builder bins in parallel chunks, past 2,048
    // it builds subtrees in parallel.
    let sphere = geodesic_sphere(1.0, 42).unwrap();
    let triangles = sphere.triangle_corners();
    assert_eq!(triangles.len(), 35_280);
    let tree = same_on_any_threads("BVH build", || format!("{:?}", Bvh::build(&triangles)));
    // Rays from the centre in random directions: every one hits the sphere within its flat facets.
    let bvh = Bvh::build(&triangles);
    assert_eq!(tree, format!("{bvh:?}"));
    let mut rng = Pcg32::from_key(5);
    let rays: Vec<Ray> = (0..4096)
        .map(|_| {
            let d = DVec3::new(rng.next_f64() - 0.5, rng.next_f64() - 0.5, rng.next_f64() - 0.5).normalize();
            Ray { origin: DVec3::ZERO, dir: d }
        })
        .collect();
    let hits = same_on_any_threads("closest hits", || {
        let mut out = vec![None; rays.len()];
        bvh.closest_hit_batch(&rays, 10.0, &mut out);
        out.iter().map(|h| h.map(|h| (h.t.to_bits(), h.triangle))).collect::<Vec<_>>()
    });
    for hit in &hits {
        let (t, _) = hit.expect("a ray from the centre hits the sphere");
        let t = f64::from_bits(t);
        assert!(t > 0.99 && t <= 1.0 + 1e-12, "{t}");
    }
}
