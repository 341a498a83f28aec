//! Closed forms and consistency checks of the radiosity solve.

use super::*;
use crate::formfactor::closed_form;
use crate::geometry::DVec3;
use crate::lamp::{Resolution, SpiralCfl};
use crate::lighting::interception::{interception, InterceptionParams};
use crate::lighting::{LightScene, SurfaceSource};
use crate::primitives::{self, Facing};
use crate::progress::Progress;
use crate::progress::Silent;
use glam::DMat4;

fn opaque(name: &str, mesh: Mesh, reflectance: f64, exitance: f64) -> RadiositySurface {
    RadiositySurface { name: name.into(), mesh, kind: SurfaceKind::Opaque, reflectance, transmittance: 0.0, exitance }
}

fn tight() -> SolveParams {
    SolveParams { tolerance: 1e-9, ..Default::default() }
}

fn balance(r: &Radiosity) -> f64 {
    (r.emitted_lm - r.absorbed_lm - r.escaped_lm - r.unshot_lm).abs() / r.emitted_lm
}

#[test]
fn a_furnace_glows_at_e_over_one_minus_rho() {
    // A closed sphere, every patch emitting E and reflecting ρ: B = E / (1 − ρ) everywhere. On a
    // sphere the form factor from any point of it to a piece of it is that piece's share of the
    // area, so the hemicubes at the patches' centres give it exactly (up to their pixels).
    let mut mesh = primitives::geodesic_sphere(1.0, 3).unwrap();
    mesh.flip();
    // The hemicubes' pixels are what is left: each patch's share of the others' views is off by
    // a little, amplified by ρ/(1 − ρ) in B (largest deviation measured: 0.08% at ρ = 0.5, N = 256,
    // 1,280 facets; 0.13% at ρ = 0.8, N = 512).
    let (e, rho) = (100.0, 0.5);
    let system =
        build_system(&[opaque("sphere", mesh, rho, e)], &SystemParams { resolution: 256, ..Default::default() })
            .unwrap();
    for solver in [Solver::GaussSeidel, Solver::Progressive] {
        let params = SolveParams { solver, tolerance: 1e-8, max_iterations: 1_000_000, ..Default::default() };
        let r = solve(&system, &params, &Silent).unwrap();
        assert!(r.converged && r.residual <= 1e-8, "{solver:?}: {}", r.residual);
        let expected = e / (1.0 - rho);
        for p in 0..system.patch_count() {
            let b = r.radiosity[2 * p];
            assert!((b - expected).abs() < 1e-3 * expected, "{solver:?} patch {p}: {b} against {expected}");
        }
        // Closed: nothing escapes; everything emitted is absorbed.
        assert!(r.escaped_lm.abs() < 1e-6 * r.emitted_lm, "{}", r.escaped_lm);
        assert!(balance(&r) < 1e-12, "{}", balance(&r));
        assert!((r.absorbed_lm - r.emitted_lm).abs() < 1e-6 * r.emitted_lm);
    }
}

#[test]
fn a_closed_box_balances_and_its_radiosity_is_near_the_furnace_value() {
    // In a box the hemicube at a patch's centre is not the mean over the patch (near edges and
    // corners it is off by a few per cent), so B strays from E / (1 − ρ) there; the energy balance
    // is exact whatever the form factors.
    let mesh = primitives::box_mesh(DVec3::new(2.0, 3.0, 1.5), [4, 6, 3], Facing::Inward).unwrap();
    let (e, rho) = (100.0, 0.8);
    let system =
        build_system(&[opaque("box", mesh, rho, e)], &SystemParams { resolution: 32, ..Default::default() }).unwrap();
    let r = solve(&system, &SolveParams { tolerance: 1e-8, ..Default::default() }, &Silent).unwrap();
    let expected = e / (1.0 - rho);
    let spread = r.radiosity.iter().step_by(2).map(|b| (b - expected).abs() / expected).fold(0.0, f64::max);
    assert!(spread < 0.05, "{spread}");
    let mean = r.radiosity.iter().step_by(2).sum::<f64>() / system.patch_count() as f64;
    assert!((mean - expected).abs() < 0.01 * expected, "{mean}");
    assert!(r.escaped_lm.abs() < 1e-6 * r.emitted_lm);
    assert!(balance(&r) < 1e-12);
    assert!((r.absorbed_lm - r.emitted_lm).abs() < 1e-6 * r.emitted_lm);
}

#[test]
fn parallel_plates_exchange_as_two_surfaces_do() {
    // Two 2 m × 2 m plates 0.1 m apart, facing each other; the lower emits E₁ and reflects ρ₁, the
    // upper emits E₂ and reflects ρ₂. With uniform radiosity on each (the two-surface closed form,
    // F₁₂ = F₂₁ = F from the exact view factor): B₁ = (E₁ + ρ₁ F E₂) / (1 − ρ₁ ρ₂ F²), and the
    // flux from 1 that reaches 2 is A B₁ F. The plates' radiosity is not quite uniform (it falls
    // towards the edges), so the closed form holds for the means to within the spread.
    let (side, gap, n) = (2.0, 0.1, 40);
    let lower = primitives::rectangle(side, side, n, n).unwrap();
    let mut upper = primitives::rectangle(side, side, n, n).unwrap();
    upper.flip();
    upper.transform(DMat4::from_translation(DVec3::new(0.0, 0.0, gap)));
    let (e1, rho1, e2, rho2) = (1000.0, 0.3, 200.0, 0.6);
    // Emission only: the flux received is E₁ A F exactly (here to the hemicube's accuracy).
    let f = 4.0 * closed_form::parallel_rectangle_corner(side / 2.0, side / 2.0, gap);
    // (The corner form is for a point; the plate-to-plate F comes from the hemicubes' own mean.)
    let black = build_system(
        &[opaque("lower", lower.clone(), 0.0, e1), opaque("upper", upper.clone(), 0.0, 0.0)],
        &SystemParams { resolution: 128, ..Default::default() },
    )
    .unwrap();
    let r = solve(&black, &tight(), &Silent).unwrap();
    let area = side * side;
    let f12 = r.surfaces[1].received_lm / (e1 * area);
    assert!(f12 < f && f12 > 0.8, "{f12} {f}");
    // The exact plate-to-plate factor of two 2 × 2 squares 0.1 apart (Howell's catalogue C-11).
    let (x, y) = (side / gap, side / gap);
    let (x1, y1) = ((1.0 + x * x).sqrt(), (1.0 + y * y).sqrt());
    let exact = 2.0 / (std::f64::consts::PI * x * y)
        * ((x1 * x1 * y1 * y1 / (x1 * x1 + y1 * y1 - 1.0)).sqrt().ln()
            + x * y1 * (x / y1).atan()
            + y * x1 * (y / x1).atan()
            - x * x.atan()
            - y * y.atan());
    assert!((f12 - exact).abs() < 5e-3 * exact, "hemicube F {f12} against {exact}");

    let grey = build_system(
        &[opaque("lower", lower, rho1, e1), opaque("upper", upper, rho2, e2)],
        &SystemParams { resolution: 128, ..Default::default() },
    )
    .unwrap();
    let r = solve(&grey, &tight(), &Silent).unwrap();
    let f = exact;
    let b1 = (e1 + rho1 * f * e2) / (1.0 - rho1 * rho2 * f * f);
    let b2 = (e2 + rho2 * f * e1) / (1.0 - rho1 * rho2 * f * f);
    let mean = |s: usize| {
        let range = grey.surfaces[s].patches.clone();
        range.clone().map(|p| r.radiosity[2 * p as usize]).sum::<f64>() / range.len() as f64
    };
    let (m1, m2) = (mean(0), mean(1));
    assert!((m1 - b1).abs() < 1e-2 * b1, "B1 {m1} against {b1}");
    assert!((m2 - b2).abs() < 1e-2 * b2, "B2 {m2} against {b2}");
    // What each plate absorbs is (1 − ρ) of what it receives; the rest of the light escapes
    // through the gap between them.
    for s in &r.surfaces {
        let rho = if s.name == "lower" { rho1 } else { rho2 };
        assert!((s.absorbed_lm - (1.0 - rho) * s.received_lm).abs() < 1e-9 * s.received_lm);
    }
    assert!(r.escaped_lm > 0.05 * r.emitted_lm);
    assert!(balance(&r) < 1e-12);
}

#[test]
fn a_translucent_panel_passes_light_to_its_other_side() {
    // An emitter above a translucent panel: the panel's underside glows with τ times the light on
    // its top (nothing lights it from below), and the energy balances.
    let mut emitter = primitives::rectangle(1.0, 1.0, 4, 4).unwrap();
    emitter.flip();
    emitter.transform(DMat4::from_translation(DVec3::new(0.0, 0.0, 0.5)));
    let panel = primitives::rectangle(1.0, 1.0, 4, 4).unwrap();
    let (rho, tau) = (0.2, 0.5);
    let system = build_system(
        &[
            opaque("emitter", emitter, 0.0, 500.0),
            RadiositySurface {
                name: "panel".into(),
                mesh: panel,
                kind: SurfaceKind::TwoSided,
                reflectance: rho,
                transmittance: tau,
                exitance: 0.0,
            },
        ],
        &SystemParams { resolution: 64, ..Default::default() },
    )
    .unwrap();
    let r = solve(&system, &tight(), &Silent).unwrap();
    for p in system.surfaces[1].patches.clone() {
        let p = p as usize;
        let (top, bottom) = (2 * p, 2 * p + 1);
        assert!(r.irradiance[top] > 100.0);
        assert!(r.irradiance[bottom].abs() < 1e-12);
        assert!((r.radiosity[bottom] - tau * r.irradiance[top]).abs() < 1e-9 * r.radiosity[bottom]);
        assert!((r.radiosity[top] - rho * r.irradiance[top]).abs() < 1e-9 * r.radiosity[top]);
    }
    let panel = &r.surfaces[1];
    assert!((panel.absorbed_lm - (1.0 - rho - tau) * panel.received_lm).abs() < 1e-9 * panel.received_lm);
    assert!(balance(&r) < 1e-12);
    assert!(r.escaped_lm > 0.5 * r.emitted_lm);
}

#[test]
fn a_lamps_escape_efficiency_matches_its_own_patch_solve() {
    let lamp = SpiralCfl { resolution: Resolution::around(8), base: None, ..SpiralCfl::default() };
    let mesh = lamp.mesh().unwrap();
    let (rho, tau) = (0.3, 0.4);
    let m = 1500.0 / mesh.area();
    let exitance = vec![m; mesh.len()];
    let light = LightScene::new(&[SurfaceSource { mesh: &mesh, exitance: &exitance }], &[], vec![]).unwrap();
    let len = light.source_len();
    let own = interception(
        &light,
        &vec![rho; len],
        &vec![tau; len],
        &InterceptionParams { rays_per_patch: 4096, ..Default::default() },
        &Silent,
    )
    .unwrap();
    let system = build_system(
        &[RadiositySurface {
            name: "lamp".into(),
            mesh,
            kind: SurfaceKind::Lamp,
            reflectance: rho,
            transmittance: tau,
            exitance: m,
        }],
        &SystemParams { lamp_resolution: 128, ..Default::default() },
    )
    .unwrap();
    let r = solve(&system, &tight(), &Silent).unwrap();
    let efficiency = r.escaped_lm / r.emitted_lm;
    assert!(
        (efficiency - own.escape_efficiency).abs() < 3e-3,
        "full solve {efficiency}, own-patch solve {}",
        own.escape_efficiency
    );
    assert!(own.escape_efficiency < 0.95 && own.escape_efficiency > 0.5);
    assert!(balance(&r) < 1e-12);
}

#[test]
fn storage_and_solvers_agree_and_the_memory_limit_is_kept() {
    let room = room::Room { patch_size: 1.0, ..room::Room::default() };
    let mut surfaces = room.surfaces().unwrap();
    let mut panel = primitives::rectangle(0.5, 0.5, 1, 1).unwrap();
    panel.flip();
    panel.transform(DMat4::from_translation(DVec3::new(2.0, 2.0, 2.9)));
    surfaces.push(opaque("panel", panel, 0.0, 2000.0));
    let system = build_system(&surfaces, &SystemParams { resolution: 32, ..Default::default() }).unwrap();
    let run = |solver, storage, memory_limit| {
        solve(&system, &SolveParams { solver, storage, memory_limit, tolerance: 1e-7, ..Default::default() }, &Silent)
    };
    let gs = run(Solver::GaussSeidel, Storage::Stored, 1 << 30).unwrap();
    let stored = run(Solver::Progressive, Storage::Stored, 1 << 30).unwrap();
    let on_demand = run(Solver::Progressive, Storage::OnDemand, 1 << 30).unwrap();
    assert!(gs.stored && stored.stored && !on_demand.stored);
    assert_eq!(stored.radiosity, on_demand.radiosity);
    for (a, b) in gs.radiosity.iter().zip(&stored.radiosity) {
        assert!((a - b).abs() <= 1e-5 * a.abs().max(1.0), "{a} {b}");
    }
    // Too little memory: Gauss–Seidel refuses and says what to change; progressive streams.
    let err = run(Solver::GaussSeidel, Storage::Auto, 1000).unwrap_err().to_string();
    assert!(err.contains("GiB") && err.contains("progressive"), "{err}");
    let streamed = run(Solver::Progressive, Storage::Auto, 1000).unwrap();
    assert!(!streamed.stored);
    assert_eq!(streamed.radiosity, on_demand.radiosity);
    // A maximum reached says so.
    let short =
        solve(&system, &SolveParams { max_iterations: 2, tolerance: 1e-12, ..Default::default() }, &Silent).unwrap();
    assert!(!short.converged && short.iterations == 2);
    assert!(short.warning(1e-12).unwrap().contains("2 sweeps"));
    let p = plan(&system);
    assert!(p.rows == system.patch_count() && p.bytes > 0);
}

#[test]
fn a_point_source_in_a_sphere_lights_it_as_an_integrating_sphere() {
    // An isotropic source of Φ at the centre of a closed sphere of radius R reflecting ρ: the
    // direct illuminance is Φ / (4π R²) everywhere, and with interreflection it is 1 / (1 − ρ)
    // times that (the integrating sphere).
    let mut mesh = primitives::geodesic_sphere(1.0, 3).unwrap();
    mesh.flip();
    let rho = 0.5;
    let system =
        build_system(&[opaque("sphere", mesh, rho, 0.0)], &SystemParams { resolution: 256, ..Default::default() })
            .unwrap();
    let intensity = 1000.0 / (4.0 * std::f64::consts::PI);
    let source = crate::lighting::PointSource {
        name: "bulb".into(),
        position: DVec3::ZERO,
        distribution: crate::photometry::IntensityDistribution::uniform(intensity).unwrap(),
        orientation: None,
    };
    let light = point_source_light(&system, &[source]);
    assert!((light.flux - 1000.0).abs() < 1e-6 * 1000.0, "{}", light.flux);
    let r = solve_with(&system, &tight(), Some(&light), &Silent).unwrap();
    // The facets' solid angles close the sphere: all of Φ lands.
    assert!(r.escaped_lm.abs() < 1e-9 * 1000.0, "{}", r.escaped_lm);
    // An octant's triangle fills an eighth of the sphere.
    let octant = super::external::solid_angle([DVec3::X, DVec3::Y, DVec3::Z]);
    assert!((octant - std::f64::consts::PI / 2.0).abs() < 1e-14, "{octant}");
    assert!(balance(&r) < 1e-12);
    assert_eq!(r.point_source_lm, light.flux);
    let direct_mean: f64 =
        (0..system.patch_count()).map(|p| r.direct_irradiance[2 * p] * system.patch_area[p]).sum::<f64>()
            / system.patch_area.iter().sum::<f64>();
    for p in 0..system.patch_count() {
        let (h, d) = (r.irradiance[2 * p], r.direct_irradiance[2 * p]);
        // Each facet: direct plus the sphere's reflected light, ρ/(1 − ρ) of the mean direct.
        let expected = d + rho / (1.0 - rho) * direct_mean;
        assert!((h - expected).abs() < 2e-3 * expected, "patch {p}: {h} against {expected}");
    }
}

#[test]
fn a_luminaire_on_a_black_rooms_ceiling_lands_all_its_flux() {
    // A downlight on the ceiling of a closed black box, its intensity tabulated as files give it
    // (15° C planes, 5° γ steps, kinked where the table's bilinear steps meet): every lumen lands
    // once. Its light was taken at each part's centroid; parts that filled more than 3e-4 sr are
    // halved again (2.3e-4 of the flux too much was measured before on such a room).
    let mut mesh = primitives::box_mesh(DVec3::new(4.8, 6.0, 2.8), [19, 24, 11], Facing::Inward).unwrap();
    mesh.transform(DMat4::from_translation(DVec3::new(2.4, 3.0, 1.4)));
    let system =
        build_system(&[opaque("room", mesh, 0.0, 0.0)], &SystemParams { resolution: 16, ..Default::default() })
            .unwrap();
    let d =
        crate::photometry::IntensityDistribution::from_fn(crate::photometry::Symmetry::Quadrant, 15.0, 5.0, |c, g| {
            if g < 90.0 {
                800.0 * g.to_radians().cos().powf(3.0) * (1.0 + 0.3 * (2.0 * c.to_radians()).cos()) + 40.0
            } else {
                0.0
            }
        })
        .unwrap();
    let sources: Vec<_> = [(0.8, 1.0), (2.4, 3.0), (4.0, 5.0)]
        .iter()
        .map(|&(x, y)| crate::lighting::PointSource {
            name: "panel".into(),
            position: DVec3::new(x, y, 2.8),
            distribution: d.clone(),
            orientation: None,
        })
        .collect();
    let light = point_source_light(&system, &sources);
    let landed: f64 = (0..system.element_count()).map(|e| light.irradiance[e] * system.patch_area[e / 2]).sum();
    assert!((landed / light.flux - 1.0).abs() < 2e-5, "{landed} of {}", light.flux);
}

/// Records the observer's notes.
#[derive(Default)]
struct Notes(std::sync::Mutex<Vec<String>>);
impl Progress for Notes {
    fn note(&self, message: &str) {
        self.0.lock().unwrap().push(message.to_string());
    }
}

#[test]
fn the_gpu_rows_match_the_cpu_rows_and_so_does_the_solution() {
    // A translucent spiral lamp (sided hemicubes at its triangles, mirrored for the inner side)
    // in a box of two resolutions' patches.
    let lamp = SpiralCfl { resolution: Resolution::around(8), base: None, ..SpiralCfl::default() };
    let lamp_mesh = lamp.mesh().unwrap();
    let m = 1500.0 / lamp_mesh.area();
    let room = primitives::box_mesh(DVec3::new(2.0, 2.0, 2.0), [4, 4, 4], Facing::Inward).unwrap();
    let surfaces = [
        RadiositySurface {
            name: "lamp".into(),
            mesh: lamp_mesh,
            kind: SurfaceKind::Lamp,
            reflectance: 0.3,
            transmittance: 0.4,
            exitance: m,
        },
        opaque("room", room, 0.6, 0.0),
    ];
    let system =
        build_system(&surfaces, &SystemParams { resolution: 64, lamp_resolution: 96, lamp_cell: None }).unwrap();
    let notes = Notes::default();
    let gpu = Rows::compute(&system, Device::Gpu, &notes).unwrap();
    let notes = notes.0.into_inner().unwrap();
    if !notes.iter().any(|n| n.contains("on the GPU")) {
        assert!(std::env::var_os("LAMPYR_REQUIRE_GPU").is_none(), "LAMPYR_REQUIRE_GPU is set: {notes:?}");
        eprintln!("skipping the GPU comparison: {notes:?}");
        assert!(notes.iter().any(|n| n.contains("computed on the CPU")), "{notes:?}");
        return;
    }
    let cpu = Rows::compute(&system, Device::Cpu, &Silent).unwrap();
    assert_eq!(cpu.hemicubes, gpu.hemicubes);
    // Each row: the factors that differ come from pixels at edges, among them the box's patch edges
    // that run exactly through lines of pixel centres (ties, which either side may take: up to 0.6%
    // of a row at resolution 64). The sum of a row, what the element sees at all, is the same.
    let mut worst = 0.0f64;
    for e in 0..system.element_count() {
        let (a, b) = (cpu.row(e), gpu.row(e));
        let mut diff = 0.0;
        let (mut i, mut j) = (0, 0);
        while i < a.len() || j < b.len() {
            match (a.get(i), b.get(j)) {
                (Some(x), Some(y)) if x.0 == y.0 => {
                    diff += (x.1 - y.1).abs() as f64;
                    i += 1;
                    j += 1;
                }
                (Some(x), y) if y.is_none_or(|y| x.0 < y.0) => {
                    diff += x.1 as f64;
                    i += 1;
                }
                (_, Some(y)) => {
                    diff += y.1 as f64;
                    j += 1;
                }
                _ => unreachable!(),
            }
        }
        let (sa, sb): (f64, f64) = (a.iter().map(|x| x.1 as f64).sum(), b.iter().map(|x| x.1 as f64).sum());
        assert!((sa - sb).abs() < 1e-5, "element {e}: the row sums {sa} (CPU) and {sb} (GPU)");
        worst = worst.max(diff);
    }
    assert!(worst < 1e-2, "largest total difference of a row: {worst}");
    let solve =
        |device| solve(&system, &SolveParams { device, tolerance: 1e-8, ..Default::default() }, &Silent).unwrap();
    let (c, g) = (solve(Device::Cpu), solve(Device::Gpu));
    assert!(balance(&g) < 1e-12);
    for r in [&c, &g] {
        assert!(r.escaped_lm.abs() < 1e-6 * r.emitted_lm, "closed box: nothing escapes, got {} lm", r.escaped_lm);
    }
    // The room's patches agree; a lamp patch, a few millimetres across, takes its light from the
    // room's hemicubes through the pixels whose centres fall on it, a lottery that the snapping of
    // corners redraws: only what the lamp receives in all is compared.
    let lamp_received = |r: &Radiosity| -> f64 {
        (0..system.patch_count())
            .filter(|&p| system.patch_surface[p] == 0)
            .map(|p| (r.irradiance[2 * p] + r.irradiance[2 * p + 1]) * system.element_area(2 * p))
            .sum()
    };
    let (lc, lg) = (lamp_received(&c), lamp_received(&g));
    assert!((lc - lg).abs() < 2e-3 * lc, "the lamp receives {lc} lm (CPU) and {lg} lm (GPU)");
    for p in (0..system.patch_count()).filter(|&p| system.patch_surface[p] == 1) {
        let (x, y) = (c.irradiance[2 * p], g.irradiance[2 * p]);
        assert!((x - y).abs() <= 2e-3 * x, "patch {p}: CPU {x} lx, GPU {y} lx");
    }
}
