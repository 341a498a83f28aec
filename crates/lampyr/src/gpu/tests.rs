//! The GPU back end against the CPU rasteriser, pixel by pixel and factor by factor.
//!
//! They run on whatever adapter wgpu finds: on machines without a graphics card, Mesa's software
//! rasteriser (llvmpipe) through EGL (`WGPU_BACKEND=gl`). Where there is no adapter at all they say
//! so and pass, unless `LAMPYR_REQUIRE_GPU` is set (as CI does), where that is a failure.
//!
//! The tolerance, stated. A graphics card snaps the projected corners to a grid of sub-pixel
//! positions (commonly 1/256 of a pixel); the CPU tests each pixel centre exactly. So a pixel may
//! see another triangle on the GPU, but only where its centre lies within 1/64 of a pixel of an
//! edge between the two (checked by rays through points that close around the centre), or where
//! both cover it at depths within 1e-5 of each other (the line where two surfaces cross: the
//! GPU's depth is the single-precision distance along the face's axis); and in at most one
//! covered pixel in two hundred (on these random, crossing triangles at most 4 of 25,000 differ
//! on llvmpipe). Each triangle's form factor then differs from the CPU's by no more than the weights of
//! the pixels it gained or lost, plus 1e-13 (the fixed-point sums are exact to 2⁻⁶⁰ a pixel).

use super::{Gpu, Projector, Solid};
use crate::bvh::Ray;
use crate::formfactor::hemicube::{hemicube_axes, hemicube_faces};
use crate::formfactor::raster::{Face, ItemBuffer, Partition};
use crate::formfactor::test_scenes::*;
use crate::formfactor::tetrahedron::{cube_axes, tetrahedron_faces};
use crate::formfactor::{CubicTetrahedron, Hemicube, Weighting};
use crate::geometry::{orthonormal_basis, DVec3};
use crate::Scene;

/// The shared device, or `None` (with a message) where the machine has no adapter.
fn gpu() -> Option<&'static Gpu> {
    match Gpu::shared() {
        Ok(gpu) => Some(gpu),
        Err(e) if std::env::var_os("LAMPYR_REQUIRE_GPU").is_none() => {
            eprintln!("skipping the GPU test: {e}");
            None
        }
        Err(e) => panic!("LAMPYR_REQUIRE_GPU is set and there is no GPU: {e}"),
    }
}

/// Random triangles around the origin, many crossing the faces, the tangent plane and the eye's planes.
fn clutter(seed: u64, count: usize) -> Scene {
    let mut rng = crate::rng::Pcg32::from_key(seed);
    let mut r = || 4.0 * rng.next_f64() - 2.0;
    let polygons: Vec<Vec<DVec3>> = (0..count)
        .map(|_| {
            let c = DVec3::new(r(), r(), r());
            (0..3).map(|_| c + 0.4 * DVec3::new(r(), r(), r())).collect()
        })
        .collect();
    scene(&[&mesh_of(&polygons)])
}

fn views() -> Vec<(DVec3, DVec3)> {
    vec![
        (DVec3::ZERO, DVec3::Z),
        (DVec3::new(0.1, -0.2, 0.05), DVec3::new(1.0, -2.0, 3.0).normalize()),
        (DVec3::new(-0.3, 0.2, 0.1), DVec3::new(0.0, 1.0, 0.0)),
        (DVec3::new(0.2, 0.1, -0.1), DVec3::new(-0.3, 0.1, -1.0).normalize()),
    ]
}

struct Case {
    solid: Solid,
    faces: Vec<Face>,
    partition: Partition,
    weights: Vec<f64>,
}

fn cases() -> Vec<Case> {
    let mut cases = Vec::new();
    for n in [32, 96] {
        let cube = Hemicube::new(n, Weighting::DeltaFormFactor);
        cases.push(Case {
            solid: Solid::Hemicube { resolution: n, weighting: Weighting::DeltaFormFactor },
            faces: hemicube_faces(n),
            partition: Partition::Hemicube(hemicube_axes()),
            weights: cube.weights().to_vec(),
        });
    }
    let t = CubicTetrahedron::new(48);
    cases.push(Case {
        solid: Solid::CubicTetrahedron { resolution: 48 },
        faces: tetrahedron_faces(48),
        partition: Partition::CubeCorner(cube_axes()),
        weights: t.weights().to_vec(),
    });
    cases
}

/// The direction of the ray through (u, v) of face `face` in the world for the frame.
fn face_ray(face: &Face, frame: [DVec3; 3], u: f64, v: f64) -> DVec3 {
    let local = u * face.to_face[0] + v * face.to_face[1] + face.to_face[2];
    local.x * frame[0] + local.y * frame[1] + local.z * frame[2]
}

/// Whether the ray from `eye` along `d` meets both triangles `a` and `b`, at distances within
/// `relative` of each other.
fn depths_agree(scene: &Scene, eye: DVec3, d: DVec3, a: u32, b: u32, relative: f64) -> bool {
    let ray = crate::bvh::ray_triangle::ShearedRay::new(&Ray { origin: eye, dir: d });
    let distance =
        |t: u32| crate::bvh::ray_triangle::intersect(&ray, &scene.triangles[t as usize], f64::INFINITY).map(|h| h.t);
    match (distance(a), distance(b)) {
        (Some(x), Some(y)) => (x - y).abs() <= relative * x.min(y),
        _ => false,
    }
}

/// Whether rays through points within `reach` (face units) of (u, v) see both `a` and `b`.
fn on_a_boundary(
    scene: &Scene,
    eye: DVec3,
    dir: &dyn Fn(f64, f64) -> DVec3,
    uv: (f64, f64),
    reach: f64,
    a: Option<u32>,
    b: Option<u32>,
) -> bool {
    let mut seen = Vec::new();
    for k in 0..32 {
        let angle = k as f64 * std::f64::consts::PI / 16.0;
        for r in [0.25 * reach, 0.5 * reach, reach] {
            let d = dir(uv.0 + r * angle.cos(), uv.1 + r * angle.sin());
            seen.push(scene.bvh.closest_hit(&Ray { origin: eye, dir: d }, f64::INFINITY).map(|h| h.triangle));
        }
    }
    seen.contains(&a) && seen.contains(&b)
}

#[test]
fn item_buffers_match_the_cpu_pixel_for_pixel_but_at_edges() {
    let Some(gpu) = gpu() else { return };
    let scene = clutter(7, 400);
    for case in cases() {
        let mut projector = Projector::new(gpu, &scene, case.solid, true).unwrap();
        let mut cpu = ItemBuffer::new(case.faces.clone(), case.partition);
        for (point, normal) in views() {
            let (t, b) = orthonormal_basis(normal);
            let frame = [t, b, normal];
            cpu.render(&scene, point, frame);
            let gpu_items = projector.item_buffer(point, normal).unwrap();
            assert_eq!(gpu_items.len(), cpu.pixel_count());
            let (mut covered, mut differ) = (0, 0);
            let mut offset = 0;
            for face in &case.faces {
                for j in 0..face.rows {
                    for i in 0..face.columns {
                        let p = offset + j * face.columns + i;
                        if case.weights[p] == 0.0 {
                            continue; // beyond the solid (the cubic tetrahedron's squares below the tangent plane)
                        }
                        let (c, g) = (cpu.item(p), gpu_items[p]);
                        covered += usize::from(c.is_some());
                        if c == g {
                            continue;
                        }
                        differ += 1;
                        if c.map(|x| x.0) == g.map(|x| x.0) {
                            panic!("{:?} pixel {p}: same triangle, other side: {c:?} {g:?}", case.solid);
                        }
                        let uv = (face.u_centre(i), face.v_centre(j));
                        let dir = |u, v| face_ray(face, frame, u, v);
                        let near_edge =
                            on_a_boundary(&scene, point, &dir, uv, face.pixel / 64.0, c.map(|x| x.0), g.map(|x| x.0));
                        let close_in_depth = match (c, g) {
                            (Some(a), Some(b)) => depths_agree(&scene, point, dir(uv.0, uv.1), a.0, b.0, 1e-5),
                            _ => false,
                        };
                        assert!(
                            near_edge || close_in_depth,
                            "{:?} at {point} {normal}: pixel {p} is {c:?} on the CPU and {g:?} on the GPU, far from their boundary",
                            case.solid
                        );
                    }
                }
                offset += face.rows * face.columns;
            }
            assert!(covered > cpu.pixel_count() / 5, "{covered}");
            assert!(differ * 200 <= covered, "{:?}: {differ} of {covered} pixels differ", case.solid);
        }
    }
}

/// Sided factors per (triangle, front) on the CPU.
fn cpu_factors(
    case: &Case,
    scene: &Scene,
    point: DVec3,
    normal: DVec3,
) -> std::collections::BTreeMap<(u32, bool), f64> {
    let mut out = std::collections::BTreeMap::new();
    let mut sink = |t, front, w| *out.entry((t, front)).or_insert(0.0) += w;
    match case.solid {
        Solid::Hemicube { resolution, weighting } => {
            Hemicube::new(resolution, weighting).sided_factors(scene, point, normal, &mut sink)
        }
        Solid::CubicTetrahedron { .. } => {
            // The tetrahedron's point method reports fronts only.
            crate::formfactor::PointFormFactor::point_factors(
                &mut CubicTetrahedron::new(case.faces[0].columns),
                scene,
                point,
                normal,
                &mut |t, w| sink(t, true, w),
            )
        }
    }
    out
}

#[test]
fn form_factors_match_the_cpu_within_the_weights_of_the_pixels_that_differ() {
    let Some(gpu) = gpu() else { return };
    let scene = clutter(11, 300);
    for case in cases() {
        let sided = matches!(case.solid, Solid::Hemicube { .. });
        let mut projector = Projector::new(gpu, &scene, case.solid, sided).unwrap();
        let mut cpu = ItemBuffer::new(case.faces.clone(), case.partition);
        let points = views();
        let mut gpu_factors = vec![std::collections::BTreeMap::new(); points.len()];
        projector
            .factors(&points, &mut |k, t, front, f| {
                assert!(gpu_factors[k].insert((t, front), f).is_none(), "reported twice");
            })
            .unwrap();
        for (k, &(point, normal)) in points.iter().enumerate() {
            let exact = cpu_factors(&case, &scene, point, normal);
            // The weights of the pixels that differ, per (triangle, side) they went to or came from.
            let (t, b) = orthonormal_basis(normal);
            cpu.render(&scene, point, [t, b, normal]);
            let gpu_items = projector.item_buffer(point, normal).unwrap();
            let mut slack = std::collections::BTreeMap::new();
            for (p, &g) in gpu_items.iter().enumerate() {
                let c = cpu.item(p);
                if c != g && case.weights[p] > 0.0 {
                    for side in [c, g].into_iter().flatten() {
                        *slack.entry(side).or_insert(0.0) += case.weights[p];
                    }
                }
            }
            let keys: std::collections::BTreeSet<_> = exact.keys().chain(gpu_factors[k].keys()).copied().collect();
            let total: f64 = gpu_factors[k].values().sum();
            assert!(total > 0.2 && total <= 1.0 + 1e-12, "{total}");
            for key in keys {
                let (e, g) =
                    (exact.get(&key).copied().unwrap_or(0.0), gpu_factors[k].get(&key).copied().unwrap_or(0.0));
                let allowed = slack.get(&key).copied().unwrap_or(0.0) + 1e-13;
                assert!(
                    (e - g).abs() <= allowed,
                    "{:?} point {k} {key:?}: CPU {e}, GPU {g}, allowed {allowed}",
                    case.solid
                );
            }
        }
    }
}

#[test]
fn a_closed_box_sums_to_one_and_front_only_leaves_out_the_backs() {
    let Some(gpu) = gpu() else { return };
    let b = inward_box(DVec3::new(-1.0, -1.5, 0.0), DVec3::new(2.0, 1.0, 1.7), 3);
    let s = scene(&[&b]);
    let points = [
        (DVec3::new(0.3, -0.2, 0.0), DVec3::Z),
        (DVec3::new(0.2, 0.1, 0.8), DVec3::new(1.0, -2.0, 3.0).normalize()),
        (DVec3::new(0.0, 0.0, 0.85), DVec3::new(0.0, 1.0, 0.0)),
    ];
    for solid in [
        Solid::Hemicube { resolution: 64, weighting: Weighting::DeltaFormFactor },
        Solid::Hemicube { resolution: 64, weighting: Weighting::PixelCount },
        Solid::CubicTetrahedron { resolution: 64 },
    ] {
        let mut projector = Projector::new(gpu, &s, solid, false).unwrap();
        let mut totals = [0.0; 3];
        projector.factors(&points, &mut |k, _, _, f| totals[k] += f).unwrap();
        for t in totals {
            assert!((t - 1.0).abs() < 1e-12, "{solid:?}: {t}");
        }
    }
    // A disk seen from behind hides the target behind it. A sided projector reports it; a front-only
    // one leaves it out, and gives the target the same factor (the same pixels, the same sums).
    let target = disk(1.0, 1.0, 64, true);
    let blocker = disk(0.5, 0.25, 64, false);
    let s = scene(&[&target, &blocker]);
    let solid = Solid::Hemicube { resolution: 128, weighting: Weighting::DeltaFormFactor };
    let run = |sided| {
        let (mut target_factor, mut backs, mut reported) = (0.0, 0.0, 0);
        Projector::new(gpu, &s, solid, sided)
            .unwrap()
            .factors(&[(DVec3::ZERO, DVec3::Z)], &mut |_, t, front, f| {
                reported += 1;
                if front {
                    assert!(t < 64, "only the target's fronts face the point");
                    target_factor += f;
                } else {
                    assert!(t >= 64, "only the blocker's backs face away");
                    backs += f;
                }
            })
            .unwrap();
        (target_factor, backs, reported)
    };
    let (front_only, _, front_count) = run(false);
    let (target_factor, backs, sided_count) = run(true);
    assert_eq!(front_only, target_factor);
    assert!(sided_count > front_count, "{sided_count} {front_count}");
    let visible = disk_exact(1.0, 1.0, 64) - disk_exact(1.0, 0.5, 64);
    assert!((target_factor - visible).abs() / visible < 0.01, "{target_factor} vs {visible}");
    let exact = disk_exact(0.5, 0.25, 64);
    assert!((backs - exact).abs() / exact < 0.02, "{backs} vs {exact}");
}

#[test]
fn batches_give_each_point_what_it_gets_alone_and_runs_repeat_bit_for_bit() {
    let Some(gpu) = gpu() else { return };
    let scene = clutter(3, 200);
    // At 128 a tile is 128 × 384 pixels: a batch takes more than one row of tiles in the atlas.
    let solid = Solid::Hemicube { resolution: 128, weighting: Weighting::DeltaFormFactor };
    let mut projector = Projector::new(gpu, &scene, solid, true).unwrap();
    assert!(projector.batch_size() > projector.tiles_across(), "one row of tiles only");
    let mut rng = crate::rng::Pcg32::from_key(9);
    let mut r = || 2.0 * rng.next_f64() - 1.0;
    // More points than one batch holds, one of them with no normal.
    let count = projector.batch_size() + 7;
    let mut points: Vec<(DVec3, DVec3)> =
        (0..count).map(|_| (DVec3::new(r(), r(), r()), DVec3::new(r(), r(), r()).normalize())).collect();
    points[5].1 = DVec3::ZERO;
    let run = |projector: &mut Projector| {
        let mut out = Vec::new();
        projector.factors(&points, &mut |k, t, front, f| out.push((k, t, front, f.to_bits()))).unwrap();
        out
    };
    let all = run(&mut projector);
    assert_eq!(all, run(&mut projector));
    assert!(
        all.windows(2).all(|w| (w[0].0, !w[0].2, w[0].1) < (w[1].0, !w[1].2, w[1].1)),
        "sorted by point, side, triangle"
    );
    assert!(all.iter().all(|e| e.0 != 5));
    for k in [0, count / 2, count - 1] {
        let mut alone = Vec::new();
        projector.factors(&points[k..k + 1], &mut |_, t, front, f| alone.push((k, t, front, f.to_bits()))).unwrap();
        let batched: Vec<_> = all.iter().filter(|e| e.0 == k).copied().collect();
        assert_eq!(alone, batched, "point {k}");
        assert!(!alone.is_empty());
    }
}

#[test]
fn a_batch_that_overflows_the_list_is_split_and_gives_the_same_factors() {
    let Some(gpu) = gpu() else { return };
    let scene = clutter(5, 300);
    let solid = Solid::Hemicube { resolution: 32, weighting: Weighting::DeltaFormFactor };
    let points: Vec<(DVec3, DVec3)> = views().into_iter().cycle().take(24).collect();
    let run = |projector: &mut Projector| {
        let mut out = Vec::new();
        projector.factors(&points, &mut |k, t, front, f| out.push((k, t, front, f.to_bits()))).unwrap();
        out
    };
    let mut roomy = Projector::new(gpu, &scene, solid, true).unwrap();
    let expected = run(&mut roomy);
    // Room in the list for about two solids' accumulators: the 24 are split until each part fits.
    let most = (0..points.len()).map(|k| expected.iter().filter(|e| e.0 == k).count()).max().unwrap();
    let mut tight = Projector::new(gpu, &scene, solid, true).unwrap();
    tight.limit_list(2 * most as u32);
    assert_eq!(run(&mut tight), expected);
    assert_eq!(run(&mut tight), expected, "the sums are clear after the splits");
    // A list smaller than one solid's accumulators is an error, not a wrong answer.
    tight.limit_list(most as u32 - 1);
    let e = tight.factors(&points[..1], &mut |_, _, _, _| {}).unwrap_err().to_string();
    assert!(e.contains("accumulators"), "{e}");
}

#[test]
fn software_adapters_are_told_by_type_or_by_name() {
    use wgpu::{AdapterInfo, Backend, DeviceType};
    let named =
        |name: &str, device_type| AdapterInfo { name: name.into(), ..AdapterInfo::new(device_type, Backend::Gl) };
    assert!(super::is_software_adapter(&named("anything", DeviceType::Cpu)));
    // Mesa's OpenGL driver reports llvmpipe as another type.
    assert!(super::is_software_adapter(&named("llvmpipe (LLVM 15.0.6, 256 bits)", DeviceType::Other)));
    assert!(super::is_software_adapter(&named("lavapipe", DeviceType::VirtualGpu)));
    assert!(!super::is_software_adapter(&named("NVIDIA H100", DeviceType::DiscreteGpu)));
}
