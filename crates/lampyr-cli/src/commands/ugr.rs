//! `lampyr ugr FILE`: a luminaire's UGR table (CIE 190) from its IES or EULUMDAT file.

use std::path::PathBuf;

use anyhow::{bail, Result};
use lampyr::glare::{read_glare_luminaire, ugr_table, UgrTable, STANDARD_REFLECTANCES, STANDARD_ROOMS};
use lampyr::io::atomic::write_atomically;

#[derive(clap::Args)]
pub struct Args {
    /// The luminaire's photometric file (.ies or .ldt), which gives its luminous area.
    pub file: PathBuf,
    /// Spacing of the luminaires over their height above the eye (CIE 190: 0.25 for catalogues).
    #[arg(long, default_value_t = lampyr::glare::STANDARD_SPACING_TO_HEIGHT)]
    pub spacing_to_height: f64,
    /// Also write the table as CSV to this file.
    #[arg(long, short = 'o')]
    pub output: Option<PathBuf>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: Args) -> Result<()> {
    if !(args.spacing_to_height.is_finite() && args.spacing_to_height > 0.0) {
        bail!("--spacing-to-height must be a positive number, got {:?}", args.spacing_to_height);
    }
    if let Some(out) = &args.output {
        super::check_output_file(out)?;
    }
    let (luminaire, shape) = read_glare_luminaire(&args.file)?;
    let table = ugr_table(&luminaire.distribution, shape, args.spacing_to_height)?;
    if let Some(out) = &args.output {
        write_atomically(out, table.to_csv().as_bytes())?;
    }
    let flux = luminaire.distribution.total_flux();
    if args.json {
        let rows: Vec<_> = STANDARD_ROOMS
            .iter()
            .zip(&table.rows)
            .map(|(size, row)| serde_json::json!({"x_over_h": size.across, "y_over_h": size.along, "ugr": row}))
            .collect();
        let json = serde_json::json!({
            "file": args.file.display().to_string(),
            "luminaire": luminaire.name,
            "flux_lm": flux,
            "spacing_to_height": table.spacing_to_height,
            "columns": UgrTable::column_names(),
            "rooms": rows,
        });
        crate::outln!("{}", serde_json::to_string_pretty(&json)?);
        return Ok(());
    }
    let name = if luminaire.name.trim().is_empty() { args.file.display().to_string() } else { luminaire.name.clone() };
    crate::outln!(
        "UGR table of {name} (CIE 190; {flux:.0} lm from each luminaire; luminaires every {} H, H = 2 m above the eye)",
        table.spacing_to_height
    );
    if let Some(declared) = luminaire.declared_flux.filter(|d| (d - flux).abs() > 0.005 * flux) {
        crate::outln!(
            "(the flux is the file's intensities integrated; the file declares {declared:.0} lm, lamps × LORL)"
        );
    }
    let reflectance = |pick: fn(&lampyr::glare::Reflectances) -> f64| {
        let cells: Vec<String> = STANDARD_REFLECTANCES.iter().map(|r| format!("{:>5.1}", pick(r))).collect();
        cells.join(" ")
    };
    crate::outln!("{:<12}{:^29}   {:^29}", "", "seen crosswise", "seen endwise");
    for (label, pick) in [
        ("ceiling", (|r| r.ceiling) as fn(&lampyr::glare::Reflectances) -> f64),
        ("walls", |r| r.walls),
        ("floor", |r| r.floor),
    ] {
        let cells = reflectance(pick);
        crate::outln!("{:<12}{cells}   {cells}", format!("ρ {label}"));
    }
    crate::outln!("room X × Y");
    for (size, row) in STANDARD_ROOMS.iter().zip(&table.rows) {
        let cell = |v: &Option<f64>| match v {
            Some(v) if *v < 10.0 => "  <10".to_string(),
            Some(v) => format!("{v:>5.1}"),
            None => "    –".to_string(),
        };
        let cross: Vec<String> = row[..5].iter().map(cell).collect();
        let end: Vec<String> = row[5..].iter().map(cell).collect();
        crate::outln!("{:<12}{}   {}", format!("{}H × {}H", size.across, size.along), cross.join(" "), end.join(" "));
    }
    crate::outln!(
        "X across the line of sight, Y along it; crosswise: the luminaires' C0 plane along the line of sight"
    );
    if let Some(out) = &args.output {
        crate::outln!("{}: the table as CSV", out.display());
    }
    Ok(())
}
