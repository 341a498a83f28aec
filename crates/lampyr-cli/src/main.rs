//! The `lampyr` command: view factors, illuminance and lamp analyses from the terminal.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// `println!` that returns an error instead of panicking when stdout is closed (`| head`).
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout().lock(), $($arg)*)?
    }};
}
pub(crate) use outln;

mod arrays;
mod commands;
mod interrupt;
mod progress;

/// lampyr: how light leaves a lamp of any shape and lands on the surfaces around it.
#[derive(Parser)]
#[command(name = "lampyr", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

// Every subcommand with numbers takes negative ones as values (`--flux -5`), so that lampyr's own
// checks, which name the option and its range, see them instead of clap taking them for options.
#[derive(Subcommand)]
enum Command {
    /// The main job: a lamp's self-interception, escape efficiency, intensity distribution and the
    /// illuminance on every receiver of a scene (or of the built-in default), into a folder.
    #[command(allow_negative_numbers = true)]
    Run(commands::run::Args),
    /// A lamp in a box room with interreflection between all surfaces: the work plane with and
    /// without it, every surface's light and the energy balance.
    #[command(allow_negative_numbers = true)]
    Room(commands::room::Args),
    /// Illuminance at points from a lamp mesh of a given flux, its self-shadowing included.
    #[command(allow_negative_numbers = true)]
    Illuminance(commands::emitter::IlluminanceArgs),
    /// The intensity distribution of a lamp mesh of a given flux, as IES LM-63-2019 or EULUMDAT.
    #[command(allow_negative_numbers = true)]
    Photometry(commands::emitter::PhotometryArgs),
    /// Rays that leave a lamp mesh (its self-interception and the tube's reflectance and
    /// transmittance included), as an IES TM-25 ray file for optical design programs.
    #[command(allow_negative_numbers = true)]
    Rayfile(commands::rayfile::Args),
    /// A luminaire's UGR table (CIE 190: 19 standard rooms, five sets of reflectances, seen
    /// crosswise and endwise) from its IES or EULUMDAT file.
    #[command(allow_negative_numbers = true)]
    Ugr(commands::ugr::Args),
    /// report.html from a study's output folder (its report.json and files); with --pdf also
    /// report.pdf, printed by headless Chromium.
    Report(commands::report::Args),
    /// View factor F from one mesh to another, with blockers (front sides; every triangle occludes).
    #[command(allow_negative_numbers = true)]
    ViewFactor(commands::view_factor::Args),
    /// The view-factor matrix between all patches, or between surfaces, to CSV or NPY, or sparse
    /// to Matrix Market.
    #[command(allow_negative_numbers = true)]
    ViewFactorMatrix(commands::matrix::Args),
    /// Runs the closed-form catalogue with every method and prints value, reference and error.
    #[command(allow_negative_numbers = true)]
    Validate(commands::validate::Args),
    /// A design study: variants of a scene (lamp geometry, say) run on every core, or on a Dask
    /// cluster, into one folder each, and sweep.csv with plots of escape efficiency.
    #[command(allow_negative_numbers = true)]
    Sweep(commands::sweep::Args),
    /// Mesh files.
    #[command(subcommand)]
    Mesh(MeshCommand),
    /// Writes a parametric lamp (spiral, u-tube, straight, globe) as a mesh file in metres.
    #[command(allow_negative_numbers = true)]
    Lamp(commands::lamp::Args),
}

#[derive(Subcommand)]
enum MeshCommand {
    /// Triangles, area, bounds, objects, materials and warnings of a mesh file.
    Info(commands::mesh_info::Args),
}

fn main() -> ExitCode {
    interrupt::install();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(args) => commands::run::run(args),
        Command::Room(args) => commands::room::run(args),
        Command::Illuminance(args) => commands::emitter::run_illuminance(args),
        Command::Photometry(args) => commands::emitter::run_photometry(args),
        Command::Rayfile(args) => commands::rayfile::run(args),
        Command::Ugr(args) => commands::ugr::run(args),
        Command::Report(args) => commands::report::run(args),
        Command::ViewFactor(args) => commands::view_factor::run(args),
        Command::ViewFactorMatrix(args) => commands::matrix::run(args),
        Command::Validate(args) => commands::validate::run(args),
        Command::Sweep(args) => commands::sweep::run(args),
        Command::Mesh(MeshCommand::Info(args)) => commands::mesh_info::run(args),
        Command::Lamp(args) => commands::lamp::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        // A reader that stopped reading (`lampyr mesh info x | head`) is not a failure.
        Err(e)
            if e.chain().any(|c| {
                c.downcast_ref::<std::io::Error>().is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
            }) =>
        {
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("lampyr: {e:#}");
            ExitCode::FAILURE
        }
    }
}
