//! The study's table and plots, made from the variants' folders: `sweep.csv`, one row per variant
//! in the study's order; `sweep_escape_efficiency_KEY.png` (and `.svg`) for each varied key with
//! numbers; and, where exactly two keys vary over every combination,
//! `sweep_escape_efficiency_map.png` (and `.svg`).
//!
//! Numbers are written in the shortest form that reads back to the same bits, so the table is the
//! same, byte for byte, however and wherever the variants ran.

use std::fmt::Write as _;
use std::path::Path;

use super::variant::{read_row, Row};
use super::{Combine, Plan};
use lampyr::render::{heat_map, heat_map_svg, line_chart, line_chart_svg, ChartOpts, Series};
use lampyr::{Error, Result};

/// The study's table.
pub const SWEEP_CSV: &str = "sweep.csv";
/// The heat map over two keys.
pub const MAP_PNG: &str = "sweep_escape_efficiency_map.png";
/// The same as SVG.
pub const MAP_SVG: &str = "sweep_escape_efficiency_map.svg";
/// The table as Parquet (written by the Python package where pyarrow is installed).
pub const SWEEP_PARQUET: &str = "sweep.parquet";

/// A CSV field: quoted (its quotes doubled) where it holds a comma, a quote or a line break.
fn field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// A number in the shortest form that reads back to the same bits, with an exponent where it is
/// very small or large (`9.52e-15`); empty where there is none.
fn number(value: Option<f64>) -> String {
    value.map(|v| format!("{v:?}")).unwrap_or_default()
}

/// The rows of `plan`'s variants that are done, in the plan's order (`None` for the others).
pub fn read_rows(plan: &Plan, out: &Path) -> Result<Vec<Option<Row>>> {
    plan.jobs.iter().map(|job| read_row(out, &job.id)).collect()
}

/// The text of `sweep.csv` for `plan` with its `rows`: `variant`, the varied keys, `status` (ok,
/// failed or missing), `error`, `self_interception`, `escape_efficiency`, `max_intensity_cd`,
/// `photometric_distance_m`, then `NAME mean_lx`, `NAME min_lx` and `NAME U0` for every receiver
/// (W/sr and W/m² in place of cd and lx where the scenes are radiometric).
pub fn csv_text(plan: &Plan, rows: &[Option<Row>]) -> String {
    let radiometric = rows.iter().flatten().any(|r| r.radiometric && r.error.is_none());
    let (i_unit, e_unit) = if radiometric { ("w_sr", "w_m2") } else { ("cd", "lx") };
    // Every receiver name, in the order the variants first give them.
    let mut receivers: Vec<&str> = Vec::new();
    for row in rows.iter().flatten() {
        for r in &row.receivers {
            if !receivers.contains(&r.name.as_str()) {
                receivers.push(&r.name);
            }
        }
    }
    let mut header: Vec<String> = vec!["variant".into()];
    header.extend(plan.keys.iter().cloned());
    header.extend(["status", "error", "self_interception", "escape_efficiency"].map(String::from));
    header.push(format!("max_intensity_{i_unit}"));
    header.push("photometric_distance_m".into());
    for name in &receivers {
        header.extend([format!("{name} mean_{e_unit}"), format!("{name} min_{e_unit}"), format!("{name} U0")]);
    }
    let mut text = header.iter().map(|h| field(h)).collect::<Vec<_>>().join(",");
    text.push('\n');
    for (job, row) in plan.jobs.iter().zip(rows) {
        let mut cells: Vec<String> = vec![job.id.clone()];
        cells.extend(job.values.iter().cloned());
        match row {
            None => cells.extend(["missing".to_string(), String::new()]),
            Some(r) => match &r.error {
                Some(e) => cells.extend(["failed".to_string(), e.clone()]),
                None => cells.extend(["ok".to_string(), String::new()]),
            },
        }
        let r = row.as_ref();
        cells.push(number(r.and_then(|r| r.self_interception)));
        cells.push(number(r.and_then(|r| r.escape_efficiency)));
        cells.push(number(r.and_then(|r| r.max_intensity)));
        cells.push(number(r.and_then(|r| r.photometric_distance_m)));
        for name in &receivers {
            let found = r.and_then(|r| r.receivers.iter().find(|x| x.name == *name));
            cells.push(number(found.map(|x| x.mean)));
            cells.push(number(found.map(|x| x.min)));
            cells.push(number(found.map(|x| x.uniformity)));
        }
        let _ = writeln!(text, "{}", cells.iter().map(|c| field(c)).collect::<Vec<_>>().join(","));
    }
    text
}

/// A key's values as numbers, where every value is one.
fn numeric(plan: &Plan, k: usize) -> Option<Vec<f64>> {
    plan.jobs.iter().map(|j| j.values[k].parse::<f64>().ok().filter(|v| v.is_finite())).collect()
}

/// The distinct values of a list, in the order they come.
fn distinct(values: &[String]) -> Vec<String> {
    let mut seen: Vec<String> = Vec::new();
    for v in values {
        if !seen.contains(v) {
            seen.push(v.clone());
        }
    }
    seen
}

/// A file name's part for a key: its letters and digits, each run of others one `_`
/// (`surface[0].generator.pitch_mm` → `surface_0_generator_pitch_mm`).
fn stem(key: &str) -> String {
    let mut s = String::new();
    for c in key.chars() {
        if c.is_ascii_alphanumeric() {
            s.push(c);
        } else if !s.is_empty() && !s.ends_with('_') {
            s.push('_');
        }
    }
    s.trim_end_matches('_').to_string()
}

/// The plots of escape efficiency (in %) against the varied keys; returns the files written.
fn write_plots(plan: &Plan, rows: &[Option<Row>], out: &Path) -> Result<Vec<String>> {
    let escape: Vec<f64> =
        rows.iter().map(|r| r.as_ref().and_then(|r| r.escape_efficiency).map_or(f64::NAN, |e| 100.0 * e)).collect();
    if escape.iter().all(|e| e.is_nan()) {
        return Ok(Vec::new());
    }
    let mut files = Vec::new();
    let zipped = plan.combine == Combine::Zip;
    for (k, key) in plan.keys.iter().enumerate() {
        let Some(x) = numeric(plan, k) else { continue };
        // A line for each setting of the other keys; one line where the keys change together.
        let mut series: Vec<Series> = Vec::new();
        for (j, job) in plan.jobs.iter().enumerate() {
            let others: Vec<String> = (plan.keys.iter().zip(&job.values).enumerate())
                .filter(|(i, _)| *i != k && !zipped)
                .map(|(_, (key, v))| format!("{} = {v}", key.rsplit('.').next().unwrap_or(key)))
                .collect();
            let label = others.join(", ");
            match series.iter_mut().find(|s| s.label == label) {
                Some(s) => s.points.push((x[j], escape[j])),
                None => series.push(Series { label, points: vec![(x[j], escape[j])] }),
            }
        }
        let opts = ChartOpts {
            title: format!("escape efficiency against {key}"),
            x_label: key.clone(),
            y_label: "escape efficiency (%)".into(),
            width: if series.len() > 1 { 1100 } else { 900 },
            ..Default::default()
        };
        let name = format!("sweep_escape_efficiency_{}.png", stem(key));
        match line_chart(&series, &opts) {
            Ok(image) => {
                image.save_png(out.join(&name))?;
                let svg = name.replace(".png", ".svg");
                line_chart_svg(&series, &opts)?.save(out.join(&svg))?;
                files.push(name);
                files.push(svg);
            }
            Err(Error::InvalidParameter(_)) => {}
            Err(e) => return Err(e),
        }
    }
    // The heat map over two keys that vary over every combination.
    if plan.keys.len() == 2 && !zipped {
        let columns: Vec<String> = distinct(&plan.jobs.iter().map(|j| j.values[0].clone()).collect::<Vec<_>>());
        let lines: Vec<String> = distinct(&plan.jobs.iter().map(|j| j.values[1].clone()).collect::<Vec<_>>());
        if columns.len() * lines.len() == plan.jobs.len() && columns.len() > 1 && lines.len() > 1 {
            let mut values = vec![f64::NAN; plan.jobs.len()];
            for (j, job) in plan.jobs.iter().enumerate() {
                let i = columns.iter().position(|c| *c == job.values[0]).unwrap_or(0);
                let l = lines.iter().position(|c| *c == job.values[1]).unwrap_or(0);
                values[i + columns.len() * l] = escape[j];
            }
            let opts = ChartOpts {
                title: "escape efficiency (%)".into(),
                x_label: plan.keys[0].clone(),
                y_label: plan.keys[1].clone(),
                ..Default::default()
            };
            match heat_map(&values, &columns, &lines, "%", 2, &opts) {
                Ok(image) => {
                    image.save_png(out.join(MAP_PNG))?;
                    heat_map_svg(&values, &columns, &lines, "%", 2, &opts)?.save(out.join(MAP_SVG))?;
                    files.push(MAP_PNG.into());
                    files.push(MAP_SVG.into());
                }
                // Too many cells for the picture: the line charts and the table say it all.
                Err(Error::InvalidParameter(_)) => {}
                Err(e) => return Err(e),
            }
        }
    }
    Ok(files)
}

/// Removes the plots and the Parquet table an earlier study left in `out`, so that what is there
/// belongs to this one (the Parquet table is written anew after the CSV where pyarrow is).
fn remove_old_pictures(out: &Path) -> Result<()> {
    let entries = match std::fs::read_dir(out) {
        Ok(entries) => entries,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(Error::io(out, e)),
    };
    for entry in entries {
        let entry = entry.map_err(|e| Error::io(out, e))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let picture = name.ends_with(".png") || name.ends_with(".svg");
        let ours = (name.starts_with("sweep_escape_efficiency_") && picture) || name == SWEEP_PARQUET;
        if ours && entry.file_type().is_ok_and(|t| t.is_file()) {
            std::fs::remove_file(entry.path()).map_err(|e| Error::io(entry.path(), e))?;
        }
    }
    Ok(())
}

/// Writes `sweep.csv` and the plots of `plan` into `out` from the variants' folders there; returns
/// the files written, and the rows.
pub fn write_table(plan: &Plan, out: &Path) -> Result<(Vec<String>, Vec<Option<Row>>)> {
    let rows = read_rows(plan, out)?;
    remove_old_pictures(out)?;
    lampyr::io::write_atomically(&out.join(SWEEP_CSV), csv_text(plan, &rows).as_bytes())?;
    let mut files = vec![SWEEP_CSV.to_string()];
    files.extend(write_plots(plan, &rows, out)?);
    Ok((files, rows))
}
