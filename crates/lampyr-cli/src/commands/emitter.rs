//! `lampyr illuminance` and `lampyr photometry`: a lamp mesh given a flux, its illuminance at points
//! and its intensity distribution.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use lampyr::lighting::intensity::intensity_distribution;
use lampyr::lighting::interception::InterceptionParams;
use lampyr::lighting::{
    quantity_illuminance, Emission, EmitterSpec, IlluminanceMethod, IlluminanceParams, LightScene, PerTriangle,
    Quantity,
};
use lampyr::photometry::computed::{luminous_size, today, ComputedLamp};
use lampyr::Mesh;

use super::read_mesh;

/// The lamp and its light, shared by `illuminance`, `photometry` and `rayfile`.
#[derive(clap::Args)]
pub struct LampArgs {
    /// The lamp mesh (OBJ, STL, PLY, glTF, 3DS). Its tube or globe object emits where it has one
    /// (meshes from `lampyr lamp`), else every triangle; every triangle blocks.
    pub emitter: PathBuf,
    /// Luminous flux leaving the emitting surface, lm.
    #[arg(long)]
    pub flux: f64,
    /// Emit from these objects of the mesh only (repeat for several).
    #[arg(long = "emit-object")]
    pub emit_objects: Vec<String>,
    /// Diffuse reflectance of the emitting surface: light the lamp intercepts partly leaves again.
    #[arg(long, default_value_t = 0.0)]
    pub reflectance: f64,
    /// Diffuse transmittance of the emitting surface (a translucent tube).
    #[arg(long, default_value_t = 0.0)]
    pub transmittance: f64,
    /// Unit of the mesh files' coordinates: mm, cm, m or in.
    #[arg(long, default_value = "m")]
    pub unit: String,
}

/// The lamp and the view of it, shared by `illuminance` and `photometry`.
#[derive(clap::Args)]
pub struct EmitterArgs {
    #[command(flatten)]
    pub lamp: LampArgs,
    /// Pixels across the view of the lamp.
    #[arg(long, default_value_t = IlluminanceParams::default().resolution)]
    pub resolution: usize,
    /// Relative error the focused view aims at for each value, in (0, 0.5]: the triangles an
    /// occlusion boundary crosses are clipped exactly until the estimated error is below it.
    #[arg(long, default_value_t = lampyr::lighting::DEFAULT_TOLERANCE)]
    pub tolerance: f64,
}

impl EmitterArgs {
    /// [`LampArgs::scene`], the view's options checked first.
    fn scene(&self, blockers: &[Mesh]) -> Result<(Mesh, LightScene)> {
        anyhow::ensure!(
            (8..=lampyr_study::scene_file::MAX_RESOLUTION).contains(&self.resolution),
            "--resolution must be between 8 and {}, got {}",
            lampyr_study::scene_file::MAX_RESOLUTION,
            self.resolution
        );
        super::check_tolerance_flag(self.tolerance)?;
        self.lamp.scene(blockers)
    }
}

impl LampArgs {
    /// The lamp mesh, its exitance (after interreflection within it when it reflects or transmits)
    /// and the scene with `blockers`.
    pub fn scene(&self, blockers: &[Mesh]) -> Result<(Mesh, LightScene)> {
        self.scene_with_seed(blockers, 0)
    }

    /// [`LampArgs::scene`], the interreflection's rays from the random streams of `seed`.
    pub fn scene_with_seed(&self, blockers: &[Mesh], seed: u64) -> Result<(Mesh, LightScene)> {
        let mesh = read_mesh(&self.emitter, &self.unit)?;
        let spec = EmitterSpec {
            emission: Emission::Flux(self.flux),
            emit_objects: self.emit_objects.clone(),
            reflectance: PerTriangle::Uniform(self.reflectance),
            transmittance: PerTriangle::Uniform(self.transmittance),
            interception: InterceptionParams { seed, ..Default::default() },
        };
        let emitter = spec.emitter(mesh).map_err(|e| {
            // The option of this command that sets the flux is --flux.
            let message = e.to_string().replace("flux_lm:", "--flux:");
            anyhow::anyhow!("the emitter {}: {message}", self.emitter.display())
        })?;
        let blockers: Vec<&Mesh> = blockers.iter().collect();
        let bars = crate::progress::StageBars::default();
        let scene = emitter.light_scene(&blockers, vec![], &bars);
        bars.finish();
        let scene = scene?;
        let mesh = emitter.mesh;
        Ok((mesh, scene))
    }
}

#[derive(clap::Args)]
pub struct IlluminanceArgs {
    #[command(flatten)]
    pub emitter: EmitterArgs,
    /// Receiver points, one a line: `x y z nx ny nz` (spaces or commas, as rtrace reads them), m.
    #[arg(long)]
    pub points: PathBuf,
    /// Further meshes that block the light (both sides).
    #[arg(long = "blocker", short = 'b')]
    pub blockers: Vec<PathBuf>,
    /// Method: auto (default: analytic for a flat emitter alone, else focused), focused, analytic
    /// (exact, slow where the lamp shades itself), hemicube, cubic-tetrahedron, hemisphere.
    #[arg(long, short = 'm', default_value = "auto")]
    pub method: String,
    /// What each point measures: planar (on its normal), vertical (a vertical plane facing
    /// --facing), cylindrical or semi-cylindrical (facing --facing), as EN 12464-1 and EN 13201
    /// define them; z is up.
    #[arg(long, default_value = "planar")]
    pub quantity: String,
    /// The horizontal direction a vertical or semi-cylindrical quantity faces: `x,y,z`.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub facing: Option<Vec<f64>>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Reads `x y z nx ny nz` lines; blank lines and lines starting with '#' are skipped.
pub fn read_points(path: &Path) -> Result<Vec<(lampyr::Vec3, lampyr::Vec3)>> {
    let text = std::fs::read_to_string(path).with_context(|| format!("{}", path.display()))?;
    let mut points = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(|c: char| c == ',' || c.is_whitespace()).filter(|f| !f.is_empty()).collect();
        if fields.len() != 6 {
            bail!("{}:{}: expected 6 numbers (x y z nx ny nz), found {}", path.display(), k + 1, fields.len());
        }
        let mut v = [0.0; 6];
        for (slot, f) in v.iter_mut().zip(&fields) {
            *slot = f
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .with_context(|| format!("{}:{}: {f:?} is not a finite number", path.display(), k + 1))?;
        }
        let normal = lampyr::Vec3::new(v[3], v[4], v[5]);
        if normal.length() == 0.0 {
            bail!("{}:{}: the normal is zero", path.display(), k + 1);
        }
        points.push((lampyr::Vec3::new(v[0], v[1], v[2]), normal.normalize()));
    }
    if points.is_empty() {
        bail!("{}: no points", path.display());
    }
    Ok(points)
}

pub fn run_illuminance(args: IlluminanceArgs) -> Result<()> {
    let method: IlluminanceMethod = args.method.parse()?;
    let facing = match args.facing.as_deref() {
        None => None,
        Some(&[x, y, z]) => Some(lampyr::Vec3::new(x, y, z)),
        Some(f) => bail!("--facing takes three numbers x,y,z, got {}", f.len()),
    };
    let quantity =
        Quantity::new(&args.quantity, facing).map_err(|m| anyhow::anyhow!("--quantity {}: {m}", args.quantity))?;
    let points = read_points(&args.points)?;
    let blockers = args.blockers.iter().map(|b| read_mesh(b, &args.emitter.lamp.unit)).collect::<Result<Vec<_>>>()?;
    let (_, scene) = args.emitter.scene(&blockers)?;
    let params = IlluminanceParams {
        method,
        resolution: args.emitter.resolution,
        tolerance: args.emitter.tolerance,
        ..Default::default()
    };
    let bar = crate::progress::bar("illuminance", (points.len() * quantity.planes_per_point()) as u64);
    let progress = crate::progress::BarProgress(&bar);
    let result = quantity_illuminance(&scene, &points, &quantity, &params, &progress)?;
    bar.finish_and_clear();
    let estimated = result.relative_errors();
    let e = result.values;
    if args.json {
        let out = serde_json::json!({
            "emitter": args.emitter.lamp.emitter,
            "flux_lm": args.emitter.lamp.flux,
            "method": method.name(),
            "method_used": method.resolve(&scene).name(),
            "quantity": quantity.name(),
            "facing": quantity.facing().map(|f| f.to_array()),
            "resolution": params.resolution,
            "tolerance": params.tolerance,
            "points": args.points,
            "illuminance_lx": e,
            "estimated_error_lx": result.errors,
            "estimated_relative_error": estimated.map(|(largest, mean)| serde_json::json!({"largest": largest, "mean": mean})),
        });
        crate::outln!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        // One value a line, written in blocks (stdout flushes at each line by itself).
        use std::io::Write as _;
        let mut out = std::io::BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
        for v in e {
            writeln!(out, "{v}")?;
        }
        out.flush()?;
    }
    Ok(())
}

#[derive(clap::Args)]
pub struct PhotometryArgs {
    #[command(flatten)]
    pub emitter: EmitterArgs,
    /// The file to write: .ies (IES LM-63-2019) or .ldt (EULUMDAT).
    #[arg(long, short = 'o')]
    pub output: PathBuf,
    /// Step between C planes, degrees (divides 360).
    #[arg(long, default_value_t = 5.0)]
    pub c_step: f64,
    /// Step between γ angles, degrees (divides 180).
    #[arg(long, default_value_t = 5.0)]
    pub gamma_step: f64,
}

pub fn run_photometry(args: PhotometryArgs) -> Result<()> {
    let extension = args.output.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    if !matches!(extension.as_deref(), Some("ies") | Some("ldt")) {
        bail!("{}: the output must end in .ies or .ldt", args.output.display());
    }
    super::check_output_file(&args.output)?;
    let (mesh, scene) = args.emitter.scene(&[])?;
    let planes = (360.0 / args.c_step).round().max(1.0) as u64;
    let bar = crate::progress::bar("intensity distribution", planes);
    let progress = crate::progress::BarProgress(&bar);
    let d = intensity_distribution(
        &scene,
        args.c_step,
        args.gamma_step,
        None,
        args.emitter.resolution,
        args.emitter.tolerance,
        &progress,
    )?;
    bar.finish_and_clear();
    // The emitting triangles' extent: a lamp's base gives no light.
    let corners = mesh.triangle_corners();
    let (size_m, round) =
        luminous_size(corners.iter().zip(scene.exitance()).filter(|(_, &m)| m > 0.0).flat_map(|(c, _)| *c));
    let computed = ComputedLamp {
        name: mesh.name.clone(),
        flux: args.emitter.lamp.flux,
        flux_unit: "lm".into(),
        input_watts: None,
        size_m,
        round,
        issue_date: today(),
    };
    if extension.as_deref() == Some("ies") {
        computed.ies(&d).write(&args.output)?;
    } else {
        computed.ldt(&d, "")?.write(&args.output)?;
    }
    crate::outln!(
        "{}: I max {:.2} cd, nadir {:.2} cd; ∮ I dω = {:.2} lm of {:.2} lm emitted ({:.2} %)",
        args.output.display(),
        d.max_intensity(),
        d.intensity_at(0.0, 0.0),
        d.total_flux(),
        args.emitter.lamp.flux,
        100.0 * d.total_flux() / args.emitter.lamp.flux
    );
    Ok(())
}
