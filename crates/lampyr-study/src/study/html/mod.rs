//! `report.html`: one self-contained page per study, built from its output folder alone (its
//! `report.json` and the files it lists), for a client or a colleague: the summary, the luminaire
//! data sheet, every receiver's table and plan, the requirements met or not, the energy balance,
//! glare, and a 3D view of the room or the lamp that turns and zooms with the mouse.
//!
//! Everything is inline: the style, the SVG plots, the pictures as data URIs, the glTF model as
//! base64 and the viewer's script ([`viewer.js`](../../../src/study/html/viewer.js), written for
//! lampyr, no framework). A content security policy forbids the page any request, so it opens the
//! same from a disk, a mail or a USB stick, with no network. Each section is a printed page
//! (`lampyr report DIR --pdf`).
//!
//! Every number of the tables comes from `report.json`, with its JSON pointer and exact value in
//! `data-key` and `data-value` ([`cells`]).

mod cells;
mod sections;

use std::path::{Path, PathBuf};

use serde_json::Value;

use super::names;
use super::report::REPORT_FORMAT;
use lampyr::io::write_atomically;
use lampyr::{Error, Result};

/// The viewer's script, inlined into the page.
const VIEWER_JS: &str = include_str!("viewer.js");
/// The page's style.
const STYLE_CSS: &str = include_str!("style.css");

/// Largest file the page inlines (a picture, a plot or the model), bytes; a larger one is left
/// out of the page (its part is not shown; the file stays beside it), so the page stays one that a
/// browser opens.
pub const MAX_INLINE_BYTES: u64 = 64 << 20;

/// Reads and checks `folder`'s `report.json`: it must exist, parse, and be of [`REPORT_FORMAT`].
pub fn read_report(folder: &Path) -> Result<Value> {
    let path = folder.join(names::REPORT);
    if !folder.is_dir() {
        return Err(Error::InvalidParameter(format!("{}: no such folder", folder.display())));
    }
    if !path.is_file() {
        return Err(Error::InvalidParameter(format!(
            "{}: no {} here: give the output folder of a study (lampyr run or lampyr room write one)",
            folder.display(),
            names::REPORT
        )));
    }
    let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
    let report: Value = serde_json::from_str(&text)
        .map_err(|e| Error::InvalidParameter(format!("{}: not JSON ({e})", path.display())))?;
    if !report.is_object() {
        return Err(Error::InvalidParameter(format!("{}: not a study's report (not a JSON object)", path.display())));
    }
    match report.get("report_format") {
        None => Err(Error::InvalidParameter(format!(
            "{}: key report_format: missing, so the report is from an older lampyr ({}) whose layout this one \
             does not read: run the study again",
            path.display(),
            report.get("lampyr_version").and_then(Value::as_str).unwrap_or("version unknown")
        ))),
        Some(v) if v.as_u64() == Some(REPORT_FORMAT) => Ok(report),
        Some(v) if v.as_u64().is_some_and(|n| n > REPORT_FORMAT) => Err(Error::InvalidParameter(format!(
            "{}: key report_format: {v}, written by a newer lampyr than this one ({}, which reads {REPORT_FORMAT}): \
             upgrade lampyr",
            path.display(),
            env!("CARGO_PKG_VERSION")
        ))),
        Some(v) => Err(Error::InvalidParameter(format!(
            "{}: key report_format: {v}, while this lampyr ({}) reads {REPORT_FORMAT}: run the study again",
            path.display(),
            env!("CARGO_PKG_VERSION")
        ))),
    }
}

/// A file of the folder that the report lists, or `None` where it is not listed, missing or
/// too large to inline.
fn listed(report: &Value, folder: &Path, name: &str) -> Option<PathBuf> {
    let files = report.get("files")?.as_array()?;
    if !files.iter().any(|f| f.as_str() == Some(name)) {
        return None;
    }
    let path = folder.join(name);
    let size = std::fs::metadata(&path).ok()?.len();
    (path.is_file() && size <= MAX_INLINE_BYTES).then_some(path)
}

/// The files `report` lists that are not in `folder` (the report and the page aside, which are
/// written last).
pub fn missing_files(report: &Value, folder: &Path) -> Vec<String> {
    let files = report.get("files").and_then(Value::as_array).map_or(&[][..], Vec::as_slice);
    files
        .iter()
        .filter_map(Value::as_str)
        .filter(|&f| f != names::REPORT && f != names::REPORT_HTML && !folder.join(f).is_file())
        .map(String::from)
        .collect()
}

/// The page of the study whose report is `report` and whose files are in `folder` (see the
/// module's notes). The `missing` files ([`missing_files`]) are left out of it and named in it.
pub fn report_page(report: &Value, folder: &Path, missing: &[String]) -> Result<String> {
    let page = sections::Page { report, listed: &|name| listed(report, folder, name), missing };
    page.html(STYLE_CSS, VIEWER_JS)
}

/// The page written, and the files the report lists that were not there to show.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct WrittenPage {
    pub path: PathBuf,
    pub missing: Vec<String>,
}

/// Writes `report.html` into `folder` from the study's `report` (what `report.json` holds or will
/// hold) and the files it lists, atomically.
pub fn write_report_html_from(report: &Value, folder: &Path) -> Result<WrittenPage> {
    let missing = missing_files(report, folder);
    let html = report_page(report, folder, &missing)?;
    let path = folder.join(names::REPORT_HTML);
    write_atomically(&path, html.as_bytes())?;
    Ok(WrittenPage { path, missing })
}

/// Writes `report.html` into `folder` from its `report.json` ([`read_report`]) and files.
pub fn write_report_html(folder: &Path) -> Result<WrittenPage> {
    write_report_html_from(&read_report(folder)?, folder)
}
