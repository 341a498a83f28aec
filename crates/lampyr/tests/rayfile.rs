//! IES TM-25 ray files of lamps: the rays' flux against the lamp's escaped flux, their far field
//! against the lamp's intensity distribution, and a file from another writer.
//!
//! The rays are a Monte Carlo sample with a fixed seed: every comparison allows [`QUANTILE`]
//! standard errors of the sample (computed from the counts, not tuned), plus the stated error of
//! the reference where it has one.

use std::path::Path;

use lampyr::lamp::{Lamp, Resolution, SpiralCfl};
use lampyr::lighting::intensity::intensity_distribution;
use lampyr::lighting::interception::{interception, InterceptionParams};
use lampyr::lighting::rays::escaping_rays;
use lampyr::lighting::{EmitterSpec, PerTriangle};
use lampyr::photometry::tm25::RaySet;
use lampyr::photometry::IntensityDistribution;
use lampyr::progress::Silent;

/// Standard errors within which a sampled value must agree.
const QUANTILE: f64 = 4.5;

fn spiral() -> lampyr::Mesh {
    Lamp::Spiral(SpiralCfl { resolution: Resolution::around(12), ..Default::default() }).mesh().unwrap()
}

/// ∫∫ I sin γ dγ dC of `d` over C in [c0, c1) and γ in [g0, g1), degrees, by the midpoint rule on
/// a 0.5° grid (the distribution is bilinear between its nodes, so this converges as h²).
fn flux_in(d: &IntensityDistribution, (c0, c1): (f64, f64), (g0, g1): (f64, f64)) -> f64 {
    let h = 0.5;
    let (nc, ng) = (((c1 - c0) / h).round() as usize, ((g1 - g0) / h).round() as usize);
    let mut sum = 0.0;
    for i in 0..nc {
        for j in 0..ng {
            let (c, g) = (c0 + (i as f64 + 0.5) * h, g0 + (j as f64 + 0.5) * h);
            sum += d.intensity_at(c, g) * g.to_radians().sin();
        }
    }
    sum * h.to_radians() * h.to_radians()
}

#[test]
fn a_black_lamps_rays_carry_its_far_field() {
    let emitter = EmitterSpec::flux(1000.0).emitter(spiral()).unwrap();
    let scene = emitter.light_scene(&[], vec![], &Silent).unwrap();
    let n = 400_000;
    let rays = escaping_rays(&scene, n, 11, &Silent).unwrap();
    // The reference: the focused view's far field, every 10° in C and 5° in γ, each value to a
    // relative 1e-3.
    let d = intensity_distribution(&scene, 10.0, 5.0, None, 256, 1e-3, &Silent).unwrap();
    let escaped = d.total_flux();
    let total = rays.total_flux();
    assert!(
        (total - escaped).abs() < QUANTILE * rays.standard_error() + 3e-3 * escaped,
        "rays {total} ± {} lm, far field {escaped} lm",
        rays.standard_error()
    );

    // Flux in cells of 90° of C × 30° of γ: the rays' count in a cell is binomial over the
    // attempts with p = its share, so its flux has σ = f √(attempts p (1 − p)).
    let f = rays.flux_per_ray;
    let attempts = rays.attempts as f64;
    for c in 0..4 {
        for g in 0..6 {
            let (cs, gs) = ((90.0 * c as f64, 90.0 * (c + 1) as f64), (30.0 * g as f64, 30.0 * (g + 1) as f64));
            let reference = flux_in(&d, cs, gs);
            let sampled: f64 = rays
                .directions
                .iter()
                .filter(|&&k| {
                    let (cc, gg) = lampyr::photometry::angles(k);
                    cc >= cs.0 && cc < cs.1 && gg >= gs.0 && gg < gs.1
                })
                .count() as f64
                * f;
            let p = sampled / f / attempts;
            let sigma = f * (attempts * p * (1.0 - p)).sqrt();
            let allowed = QUANTILE * sigma + 3e-3 * reference + 1e-6;
            assert!(
                (sampled - reference).abs() < allowed,
                "C {cs:?} γ {gs:?}: rays {sampled} lm, far field {reference} lm (σ {sigma})"
            );
        }
    }

    // The ray file's own far field (binned every 15°) against the lamp's at the nodes, where the
    // bins are narrow enough that the bin average is within 1 % of the node value for this lamp.
    let set = rays.ray_set(&Default::default()).unwrap();
    let (binned, errors) = set.far_field(15.0, 15.0).unwrap();
    for (i, &c) in binned.c_angles().iter().enumerate() {
        for (j, &g) in binned.gamma_angles().iter().enumerate().skip(1).take(11) {
            let (got, want) = (binned.intensity_at(c, g), d.intensity_at(c, g));
            let sigma = errors[i * binned.gamma_angles().len() + j];
            assert!(
                (got - want).abs() < QUANTILE * sigma + 0.01 * want + 1e-3,
                "I({c}°, {g}°): rays {got} ± {sigma} cd, lamp {want} cd"
            );
        }
    }
}

#[test]
fn a_reflecting_tubes_rays_carry_what_the_interception_lets_out() {
    let spec = EmitterSpec {
        reflectance: PerTriangle::Uniform(0.3),
        transmittance: PerTriangle::Uniform(0.2),
        interception: InterceptionParams { rays_per_patch: 1024, ..Default::default() },
        ..EmitterSpec::flux(1000.0)
    };
    let emitter = spec.emitter(spiral()).unwrap();
    let scene = emitter.light_scene(&[], vec![], &Silent).unwrap();
    let rays = escaping_rays(&scene, 200_000, 5, &Silent).unwrap();
    // The interception's own estimate with a fresh seed, and its standard error from the patches'
    // binomial shares: Σ_p A_p B_p √(S_p (1 − S_p) / k), the patches' errors taken as independent.
    let plain = EmitterSpec::flux(1000.0).emitter(emitter.mesh.clone()).unwrap();
    let black = plain.light_scene(&[], vec![], &Silent).unwrap();
    let params = InterceptionParams { rays_per_patch: 1024, seed: 99, ..Default::default() };
    let found = interception(&black, &emitter.reflectance, &emitter.transmittance, &params, &Silent).unwrap();
    let mut per_patch_b = vec![0.0; found.patch_area.len()];
    for (t, &p) in found.patch_of_triangle.iter().enumerate() {
        per_patch_b[p as usize] = found.exitance[t];
    }
    let variance: f64 = (0..found.patch_area.len())
        .map(|p| {
            let s = found.patch_self_interception[p];
            (found.patch_area[p] * per_patch_b[p]).powi(2) * s * (1.0 - s) / 1024.0
        })
        .sum();
    let sigma = (variance + rays.standard_error().powi(2)).sqrt();
    let total = rays.total_flux();
    assert!(
        (total - found.escaped_flux).abs() < QUANTILE * sigma + 2e-3 * found.escaped_flux,
        "rays {total} lm, interception {} lm (σ {sigma} lm)",
        found.escaped_flux
    );
    // More gets out than from the black lamp's emission, less than was emitted.
    assert!(found.escaped_flux > 1000.0 * found.geometric_escape_efficiency && total < 1000.0);
}

/// A ray file written by another program: JMO's TM25RaySetTools (public domain), see
/// `data/tm25/README.md`: 10,000 rays of 1 lm in all.
#[test]
fn a_file_from_another_writer_reads() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/tm25/Cyl10k.1.tm25ray");
    let set = RaySet::read(&path).unwrap();
    assert_eq!(set.len(), 10_000);
    assert_eq!(set.header.version, 2013);
    assert_eq!(set.header.items(), ["x", "y", "z", "kx", "ky", "kz", "luminous_flux"]);
    assert_eq!(set.flux_column(), (6, true));
    assert_eq!((set.header.luminous_flux, set.header.radiant_flux, set.header.spectral_data), (1.0, 0.0, 0));
    // Its rays weigh 1 each, and the header gives the source's flux.
    assert!((set.total_flux() - 10_000.0).abs() < 1e-6, "{}", set.total_flux());
    let total = set.source_flux();
    assert_eq!(total, 1.0);
    for i in 0..set.len() {
        assert!((set.direction(i).length() - 1.0).abs() < 1e-12);
        let r = set.ray(i);
        let k = (r[3] as f64).hypot(r[4] as f64).hypot(r[5] as f64);
        assert!((k - 1.0).abs() < 1e-5, "ray {i}: |k| = {k}");
    }
    // Written back, the same bytes.
    assert_eq!(set.to_bytes().unwrap(), std::fs::read(&path).unwrap());
    // Its far field holds the source's flux (∮ I dω, by the distribution's quadrature).
    let (d, _) = set.far_field(5.0, 5.0).unwrap();
    assert!((d.total_flux() - total).abs() < 0.02 * total, "{} vs {total}", d.total_flux());
}
