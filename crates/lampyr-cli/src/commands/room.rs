//! `lampyr room`: a spiral lamp hung in a box room, with interreflection between all surfaces, the
//! work plane's illuminance with and without it, and the energy balance. It writes the scene file it
//! runs (`--print-scene` shows it), so that the same study can be edited and rerun with `lampyr run`.

use std::path::PathBuf;

use anyhow::Result;
use lampyr::lamp::{SpiralCfl, TUBE_OBJECT};
use lampyr_study::scene_file::SceneFile;

#[derive(clap::Args)]
pub struct Args {
    /// Length (x), width (y) and height (z) of the room, m.
    #[arg(long, num_args = 3, value_names = ["L", "W", "H"], default_values_t = [4.0, 4.0, 3.0])]
    pub size: Vec<f64>,
    /// Reflectance of the ceiling.
    #[arg(long, default_value_t = 0.7)]
    pub ceiling: f64,
    /// Reflectance of the walls.
    #[arg(long, default_value_t = 0.5)]
    pub walls: f64,
    /// Reflectance of the floor.
    #[arg(long, default_value_t = 0.2)]
    pub floor: f64,
    /// Largest patch edge of the room's surfaces, m.
    #[arg(long, default_value_t = 0.25)]
    pub patch_size: f64,
    /// Spiral lamp preset (15W, 20W, 23W).
    #[arg(long, default_value = "23W")]
    pub lamp: String,
    /// Quadrilaterals around the lamp's tube (its resolution).
    #[arg(long, default_value_t = 12)]
    pub segments_around: usize,
    /// Luminous flux of the lamp's tube, lm.
    #[arg(long, default_value_t = 1500.0)]
    pub flux: f64,
    /// Height of the middle of the lamp's tube above the floor, m (default: 0.6 m below the ceiling);
    /// in an array, of each luminaire's centre. A --luminaire may sit on the ceiling.
    #[arg(long)]
    pub mount_height: Option<f64>,
    /// A luminaire's photometric file (.ies, .ldt or .TM25RAY) to light the room with instead of
    /// the spiral lamp, as point sources.
    #[arg(long)]
    pub luminaire: Option<PathBuf>,
    /// Columns × rows of luminaires (`3x2`) spread evenly over the room, each in the middle of its
    /// share of the floor: the spiral lamp, or the --luminaire.
    #[arg(long, value_parser = parse_array)]
    pub array: Option<(usize, usize)>,
    /// An observer whose discomfort glare (UGR, docs/glare.md) is rated: the eye's x, y and z, m.
    #[arg(long, num_args = 3, value_names = ["X", "Y", "Z"])]
    pub observer: Option<Vec<f64>>,
    /// The observer's line of sight (not vertical).
    #[arg(long, num_args = 3, value_names = ["DX", "DY", "DZ"], default_values_t = [0.0, 1.0, 0.0])]
    pub sight: Vec<f64>,
    /// Height of the work plane, m.
    #[arg(long, default_value_t = 0.75)]
    pub work_plane: f64,
    /// What the work plane must reach: the least maintained mean illuminance, lx (EN 12464-1's Ē_m).
    #[arg(long)]
    pub maintained_lx: Option<f64>,
    /// What the work plane must reach: the least uniformity U0 = Emin / Ē (0 to 1).
    #[arg(long)]
    pub uniformity: Option<f64>,
    /// Maintenance factor (0 to 1): the report's maintained illuminance is this times the new one.
    #[arg(long, default_value_t = 1.0)]
    pub maintenance_factor: f64,
    /// gauss-seidel or progressive.
    #[arg(long, default_value = "gauss-seidel")]
    pub solver: String,
    /// Stop when the unshot flux is at most this share of the emitted flux.
    #[arg(long, default_value_t = 1e-4)]
    pub tolerance: f64,
    /// Hemicube resolution at the patches and the lamp's triangles.
    #[arg(long, default_value_t = 128)]
    pub resolution: usize,
    /// Where the hemicubes of the form factors are rendered: cpu, or gpu (a graphics card; the CPU,
    /// with a note, where there is none).
    #[arg(long, default_value = "cpu")]
    pub device: lampyr::device::Device,
    /// Folder for report.json and the other files (created if missing).
    #[arg(long, short = 'o', default_value = "lampyr-room")]
    pub out: PathBuf,
    /// Print the scene file and exit.
    #[arg(long)]
    pub print_scene: bool,
}

/// `CxR` (columns × rows), both at least 1.
fn parse_array(text: &str) -> std::result::Result<(usize, usize), String> {
    let (c, r) =
        text.split_once(['x', 'X', '×']).ok_or_else(|| format!("expected COLUMNSxROWS (3x2), got {text:?}"))?;
    let count = |s: &str| s.trim().parse::<usize>().ok().filter(|&n| n >= 1);
    match (count(c), count(r)) {
        (Some(c), Some(r)) => Ok((c, r)),
        _ => Err(format!("expected two whole numbers of at least 1, COLUMNSxROWS (3x2), got {text:?}")),
    }
}

/// The `[[luminaire_array]]` of `args` (none without --array or --luminaire): `surface` names the
/// repeated surface, `None` for the --luminaire file.
fn array_toml(args: &Args, l: f64, w: f64, mount: f64) -> Result<String> {
    let (columns, rows) = args.array.unwrap_or((1, 1));
    let what = match &args.luminaire {
        Some(file) => {
            let path =
                std::fs::canonicalize(file).map_err(|e| anyhow::anyhow!("--luminaire {}: {e}", file.display()))?;
            format!("photometry = {}", toml_string(&path.display().to_string()))
        }
        None => "surface = \"lamp\"".to_string(),
    };
    Ok(format!(
        "\n[[luminaire_array]]\nname = \"luminaires\"\n{what}\ncolumns = {columns}\nrows = {rows}\n\
         spacing_m = [{}, {}]\nmounting_height_m = {mount}\n",
        l / columns as f64,
        w / rows as f64
    ))
}

/// `text` as a TOML basic string.
fn toml_string(text: &str) -> String {
    let mut out = String::from("\"");
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => out.push_str(&format!("\\u{:04X}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// The scene file of `args`.
pub fn scene_toml(args: &Args) -> Result<String> {
    let [l, w, h] = [args.size[0], args.size[1], args.size[2]];
    let mount = args.mount_height.unwrap_or(h - 0.6);
    // A photometric luminaire may sit on the ceiling (recessed); a lamp hangs below it.
    let on_ceiling = args.luminaire.is_some() && mount == h;
    anyhow::ensure!(
        mount > 0.0 && (mount < h || on_ceiling),
        "--mount-height {mount} m must lie between the floor and the ceiling ({h} m)"
    );
    // Hang the lamp base-up with the middle of its tube at the mount height.
    let mut spiral = SpiralCfl::preset(&args.lamp)?;
    spiral.resolution.segments_around = args.segments_around;
    let mesh = spiral.mesh()?;
    let tube = mesh.objects.iter().position(|o| o.name == TUBE_OBJECT).map(|o| o as u32);
    let (low, high) = (0..mesh.len())
        .filter(|&t| Some(mesh.triangle_object[t]) == tube)
        .flat_map(|t| mesh.triangle(t))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.z), b.max(p.z)));
    // Turned about x by 180°, z becomes −z: the tube's middle goes to −(low + high)/2.
    let lift = mount + 0.5 * (low + high);
    // An array places each lamp by the centre of its bounding box: that of the whole lamp, base
    // included, lies (low + high)/2 − (zl + zh)/2 above the tube's middle once turned.
    let (zl, zh) = mesh.vertices.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.z), b.max(p.z)));
    let box_above_tube = 0.5 * (low + high) - 0.5 * (zl + zh);
    let lamp_block = format!(
        r#"
[[surface]]
name = "lamp"
generator = {{ kind = "spiral", preset = "{lamp}", segments_around = {seg} }}
transform = {{ rotate_deg = [180, 0, 0], translate_m = [{cx}, {cy}, {lift}] }}
emit = {{ flux_lm = {flux} }}

[[surface.part]]
object = "base"
reflectance = 0.2
"#,
        lamp = args.lamp,
        seg = args.segments_around,
        flux = args.flux,
        cx = l / 2.0,
        cy = w / 2.0,
    );
    let (title, light) = match (&args.luminaire, args.array) {
        (Some(file), array) => {
            let (c, r) = array.unwrap_or((1, 1));
            (format!("{c} x {r} luminaires of {}", file.display()), array_toml(args, l, w, mount)?)
        }
        (None, Some((c, r))) => {
            let array = array_toml(args, l, w, mount + box_above_tube)?;
            (format!("{c} x {r} {} spiral lamps of {} lm", args.lamp, args.flux), lamp_block + &array)
        }
        (None, None) => (format!("A {} spiral lamp of {} lm", args.lamp, args.flux), lamp_block),
    };
    let title = title.replace('\n', " ");
    let observer = match &args.observer {
        Some(eye) => format!(
            "\n[[observer]]\nname = \"observer\"\nposition_m = [{}, {}, {}]\nline_of_sight = [{}, {}, {}]\n",
            eye[0], eye[1], eye[2], args.sight[0], args.sight[1], args.sight[2]
        ),
        None => String::new(),
    };
    Ok(format!(
        r#"# {title} in a {l} m x {w} m x {h} m room, {mount} m above
# the floor, with interreflection between all surfaces.

[room]
size_m = [{l}, {w}, {h}]
ceiling_reflectance = {c}
wall_reflectance = {wr}
floor_reflectance = {f}
patch_size_m = {p}
{light}
[[receiver]]
name = "work-plane"
kind = "grid"
centre_m = [{cx}, {cy}, {wp}]
normal = [0, 0, 1]
size_m = [{l}, {w}]
{requirement}{observer}
[analysis]
intensity = false
maintenance_factor = {mf}

[radiosity]
solver = "{solver}"
tolerance = {tol:e}
resolution = {res}
lamp_resolution = {res}
device = "{device}"
"#,
        c = args.ceiling,
        wr = args.walls,
        f = args.floor,
        p = args.patch_size,
        cx = l / 2.0,
        cy = w / 2.0,
        wp = args.work_plane,
        solver = args.solver,
        tol = args.tolerance,
        res = args.resolution,
        mf = args.maintenance_factor,
        device = args.device,
        requirement = requirement_toml(args),
    ))
}

/// The work plane's `requirement = { ... }` line from --maintained-lx and --uniformity, or "".
fn requirement_toml(args: &Args) -> String {
    let mut parts = Vec::new();
    if let Some(v) = args.maintained_lx {
        parts.push(format!("maintained_lx = {v}"));
    }
    if let Some(v) = args.uniformity {
        parts.push(format!("uniformity = {v}"));
    }
    if parts.is_empty() {
        String::new()
    } else {
        format!("requirement = {{ {} }}\n", parts.join(", "))
    }
}

pub fn run(args: Args) -> Result<()> {
    // The options' own ranges, checked here to name the option rather than the scene file's key.
    for (option, value) in [("--ceiling", args.ceiling), ("--walls", args.walls), ("--floor", args.floor)] {
        anyhow::ensure!((0.0..=1.0).contains(&value), "{option} is a reflectance between 0 and 1, got {value}");
    }
    anyhow::ensure!(args.flux.is_finite() && args.flux > 0.0, "--flux must be positive, got {} lm", args.flux);
    if let Some(v) = args.maintained_lx {
        anyhow::ensure!(v.is_finite() && v > 0.0, "--maintained-lx must be a positive illuminance, got {v}");
    }
    if let Some(v) = args.uniformity {
        anyhow::ensure!(v > 0.0 && v <= 1.0, "--uniformity must lie in (0, 1] (U0 = Emin / Emean), got {v}");
    }
    match &args.observer {
        Some(eye) => {
            for (option, v) in [("--observer", eye), ("--sight", &args.sight)] {
                anyhow::ensure!(v.iter().all(|x| x.is_finite()), "{option} takes three finite numbers, got {v:?}");
            }
        }
        None => {
            anyhow::ensure!(args.sight == [0.0, 1.0, 0.0], "--sight is the line of sight of an --observer: give one")
        }
    }
    let text = scene_toml(&args)?;
    if args.print_scene {
        crate::outln!("{}", text.trim_end());
        return Ok(());
    }
    super::check_output_folder(&args.out)?;
    // The scene file is written with the results, once the study is done.
    let path = args.out.join("room.toml");
    let setup = SceneFile::parse(&text, &path)?.build()?;
    super::note_software_gpu(args.device);
    super::run::run_and_report(setup, &path.display().to_string(), &args.out, Some(("room.toml", &text)))
}
