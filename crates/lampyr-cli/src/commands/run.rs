//! `lampyr run [SCENE.toml] [--out DIR]`: the main job. Without a scene, the built-in default: a
//! spiral lamp of 1,500 lm 1 m above a 2 m × 2 m work plane.

use std::path::PathBuf;

use anyhow::{Context, Result};
use lampyr_study::scene_file::{SceneFile, SceneSetup, DEFAULT_SCENE_TOML};
use lampyr_study::study::report::percent;
use lampyr_study::study::{memory_need, output::write_outputs, run as run_study};

#[derive(clap::Args)]
pub struct Args {
    /// The scene file (TOML, see docs/scene.md); without it, the built-in default scene.
    pub scene: Option<PathBuf>,
    /// Folder for report.json and the other files (created if missing).
    #[arg(long, short = 'o', default_value = "lampyr-out")]
    pub out: PathBuf,
    /// Where the radiosity's hemicubes are rendered, cpu or gpu, in place of the scene's
    /// `[radiosity] device` (the CPU, with a note, where there is no graphics card).
    #[arg(long)]
    pub device: Option<lampyr::device::Device>,
    /// Relative error the lamp's light aims at for each value, in (0, 0.5], in place of the
    /// scene's `[analysis] tolerance` (default 1e-3).
    #[arg(long)]
    pub tolerance: Option<f64>,
    /// Print the built-in default scene as TOML (a start for your own) and exit.
    #[arg(long)]
    pub print_default_scene: bool,
}

pub fn run(args: Args) -> Result<()> {
    if args.print_default_scene {
        crate::outln!("{}", DEFAULT_SCENE_TOML.trim_end());
        return Ok(());
    }
    let mut setup = match &args.scene {
        Some(path) => SceneFile::read(path)?.build()?,
        None => SceneSetup::default_scene(),
    };
    if let Some(tolerance) = args.tolerance {
        setup.analysis.tolerance = super::check_tolerance_flag(tolerance)?;
    }
    if let Some(device) = args.device {
        match setup.radiosity.as_mut() {
            Some(r) => r.device = device,
            None => eprintln!(
                "lampyr: --device {device} changes nothing: the scene has no [radiosity], and only its form factors use a device"
            ),
        }
    }
    super::check_output_folder(&args.out)?;
    if let Some(r) = &setup.radiosity {
        super::note_software_gpu(r.device);
    }
    let need = memory_need(&setup);
    eprintln!(
        "lampyr: {} triangles, {} receiver points; the run needs about {:.0} MiB",
        need.triangles,
        need.points,
        need.bytes as f64 / (1 << 20) as f64
    );
    let title = args.scene.as_ref().map_or("built-in default scene".to_string(), |p| p.display().to_string());
    run_and_report(setup, &title, &args.out, None)
}

/// Runs the study of `setup`, writes its files into `out` (first `scene_file`, a name and its text,
/// where given) and prints the summary.
pub fn run_and_report(
    setup: SceneSetup,
    title: &str,
    out: &std::path::Path,
    scene_file: Option<(&str, &str)>,
) -> Result<()> {
    let bars = crate::progress::StageBars::default();
    let study = run_study(setup, &bars);
    bars.finish();
    let study = study?;
    if let Some(inter) = &study.interreflection {
        let r = &inter.solution;
        eprintln!(
            "lampyr: radiosity: {} patches, {} hemicubes on the {}, form factors {} {} ({:.1} s), {} {} {} to a residual of {:.2e} ({:.1} s)",
            inter.system.patch_count(),
            r.hemicubes,
            r.form_factor_device.name().to_uppercase(),
            lampyr::radiosity::byte_size(r.form_factor_bytes),
            if r.stored { "stored" } else { "on demand" },
            r.form_factor_seconds,
            r.solver.name(),
            r.iterations,
            if r.solver == lampyr::radiosity::Solver::GaussSeidel { "sweeps" } else { "shots" },
            r.residual,
            r.solve_seconds
        );
        if let Some(w) = r.warning(inter.options.tolerance) {
            eprintln!("lampyr: warning: {w}");
        }
    }
    crate::interrupt::writing_into(out);
    if let Some((name, text)) = scene_file {
        lampyr::io::write_atomically(&out.join(name), text.as_bytes())?;
    }
    let files = write_outputs(&study, out).with_context(|| format!("writing into {}", out.display()))?;

    // The summary.
    let flux_unit = if study.setup.radiometric { "W" } else { "lm" };
    let e_unit = if study.setup.radiometric { "W/m²" } else { "lx" };
    let i_unit = if study.setup.radiometric { "W/sr" } else { "cd" };
    crate::outln!("lampyr run: {title}");
    if let Some(lamp) = &study.lamp {
        crate::outln!(
            "{}: {:.1} {flux_unit} from {:.2} cm² ({} triangles)",
            lamp.surfaces.join(" + "),
            lamp.flux,
            lamp.emitting_area * 1e4,
            lamp.mesh.len()
        );
        if let Some(i) = &lamp.interception {
            crate::outln!("  self-interception        {:>10}", percent(i.self_interception, 3));
            crate::outln!(
                "  escape efficiency        {:>10}   (if it were black: {})",
                percent(i.escape_efficiency, 3),
                percent(i.geometric_escape_efficiency, 3)
            );
            crate::outln!("  escaped flux             {:8.1} {flux_unit}", i.escaped_flux);
        }
        if let Some(i) = &study.intensity {
            crate::outln!(
                "  intensity                max {:.1} {i_unit}, nadir {:.1} {i_unit}; ∮ I dω = {:.1} {flux_unit}",
                i.distribution.max_intensity(),
                i.distribution.intensity_at(0.0, 0.0),
                i.flux
            );
        }
        if let Some(d) = &study.distance {
            // The largest of the directions' distances, the direction it comes from, and the range.
            match (d.photometric_distance_m, d.worst_direction(), d.range_m()) {
                (Some(m), Some(worst), Some((low, high))) => {
                    crate::outln!(
                        "  photometric distance     {m:8.3} m    in the worst direction, C = {}°, γ = {}° \
                         (point-source law within {:.0} %)",
                        worst.c_deg,
                        worst.gamma_deg,
                        100.0 * d.tolerance
                    );
                    let lit = d.curves.iter().filter(|c| !c.dark).count();
                    let over = if lit == d.curves.len() {
                        format!("the {lit} directions sampled")
                    } else {
                        format!("the {lit} lit directions of the {} sampled", d.curves.len())
                    };
                    crate::outln!("                           {low:.3} to {high:.3} m over {over}");
                }
                _ => crate::outln!("  photometric distance     not reached within the distances sampled"),
            }
        }
    }
    if let Some(inter) = &study.interreflection {
        let r = &inter.solution;
        crate::outln!(
            "energy: emitted {:.1} {flux_unit}, absorbed {:.1}, escaped {:.1}, unshot {:.3} (balance {:.1e})",
            r.emitted_lm,
            r.absorbed_lm,
            r.escaped_lm,
            r.unshot_lm,
            (r.emitted_lm - r.absorbed_lm - r.escaped_lm - r.unshot_lm) / r.emitted_lm
        );
        crate::outln!(
            "{:<20} {:>12} {:>12} {:>12} {:>12}",
            "surface",
            format!("recv. {flux_unit}"),
            format!("absorbed {flux_unit}"),
            format!("mean {e_unit}"),
            format!("direct {e_unit}")
        );
        for s in &r.surfaces {
            crate::outln!(
                "{:<20} {:>12.2} {:>12.2} {:>12.2} {:>12.2}",
                s.name,
                s.received_lm,
                s.absorbed_lm,
                s.mean_illuminance_lx,
                s.mean_direct_illuminance_lx
            );
        }
    }
    if !study.receivers.is_empty() {
        crate::outln!(
            "{:<20} {:>8} {:>10} {:>10} {:>10} {:>7} {:>10} {:>8}",
            "receiver",
            "points",
            format!("min {e_unit}"),
            format!("mean {e_unit}"),
            format!("max {e_unit}"),
            "U0",
            format!("flux {flux_unit}"),
            "util."
        );
        for (r, setup) in study.receivers.iter().zip(&study.setup.receivers) {
            // What the points measure, where it is not the plane's own illuminance.
            let name = match setup.quantity {
                lampyr::lighting::Quantity::Planar => r.name.clone(),
                q => format!("{} ({})", r.name, q.name()),
            };
            let rows = std::iter::once((name, r)).chain(r.direct.as_deref().map(|d| ("  direct only".to_string(), d)));
            // Σ E A is a flux only for a plane's own illuminance.
            let planar = setup.quantity == lampyr::lighting::Quantity::Planar;
            for (name, r) in rows {
                let (flux, util) = if planar {
                    (format!("{:.2}", r.flux), format!("{:.4}", r.utilisation))
                } else {
                    ("-".to_string(), "-".to_string())
                };
                crate::outln!(
                    "{:<20} {:>8} {:>10.2} {:>10.2} {:>10.2} {:>7.3} {:>10} {:>8}",
                    name,
                    r.illuminance.len(),
                    r.min,
                    r.mean,
                    r.max,
                    r.uniformity,
                    flux,
                    util
                );
            }
        }
    }
    // What the receivers must reach, and whether they do.
    let mf = study.setup.analysis.maintenance_factor;
    for (r, setup) in study.receivers.iter().zip(&study.setup.receivers) {
        let Some(req) = &setup.requirement else { continue };
        let parts: Vec<String> = lampyr_study::study::requirement::checks(req, r, mf, study.setup.radiometric)
            .iter()
            .map(|c| {
                let verdict = if c.pass() { "pass" } else { "FAIL" };
                if c.key == "uniformity" {
                    format!("U0 {:.2} against {:.2}: {verdict} ({:+.2})", c.achieved, c.required, c.margin())
                } else {
                    format!(
                        "Em {:.1} {e_unit} against {:.1}: {verdict} ({:+.1} {e_unit})",
                        c.achieved,
                        c.required,
                        c.margin()
                    )
                }
            })
            .collect();
        crate::outln!("requirement {:<8} {} (MF {mf})", r.name, parts.join("; "));
    }
    for o in &study.observers {
        // CIE 117's scale runs from 10 (no discomfort) to 30 (intolerable).
        let ugr = match o.ugr {
            None => "no luminaire in view".to_string(),
            Some(u) if u < 10.0 => format!("UGR below 10 ({u:.1}; CIE 117's scale is 10 to 30)"),
            Some(u) if u > 30.0 => format!("UGR above 30 ({u:.1}; CIE 117's scale is 10 to 30)"),
            Some(u) => format!("UGR {u:.1}"),
        };
        let most = o.seen.first().map_or(String::new(), |s| format!(", most from {}", s.name));
        let n = o.seen.len();
        crate::outln!(
            "observer {:<11} {ugr} (background {:.1} cd/m², {}; {n} luminaire{} seen{most})",
            o.setup.name,
            o.background_luminance,
            o.background_source.name(),
            if n == 1 { "" } else { "s" }
        );
    }
    let seconds: f64 = study.timings.iter().map(|t| t.1).sum();
    crate::outln!("{} files in {} ({seconds:.1} s): {}", files.len(), out.display(), files.join(", "));
    Ok(())
}
