//! One variant of a study, run into its own folder `VARIANTS_DIR/ID/` under the study's output:
//! its scene (`scene.toml`), every file `lampyr run` writes, and `summary.json`, the table's row.
//!
//! The folder is written under a temporary name beside it and renamed once complete, so that it
//! is there whole or not at all: a sweep stopped by Ctrl-C, a killed process or a lost worker leaves
//! no half-written variant, and a sweep started again takes every variant whose folder is there
//! as done. A variant whose scene does not build or whose study fails is done too: its row records
//! the error (running it again would fail again). A cancelled one leaves nothing.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::Job;
use crate::scene_file::SceneFile;
use crate::study::{output::write_outputs, run as run_study};
use lampyr::io::atomic::{remove_stale_temporary_folders, temporary_path};
use lampyr::io::write_atomically;
use lampyr::progress::Progress;
use lampyr::{Error, Result};

/// The folder of the variants under a study's output.
pub const VARIANTS_DIR: &str = "variants";
/// A variant's row, the mark that it is done.
pub const SUMMARY_JSON: &str = "summary.json";
/// A variant's scene file.
pub const SCENE_TOML: &str = "scene.toml";

/// One receiver's figures in a row.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReceiverRow {
    pub name: String,
    /// Area-weighted mean, lx (W/m² in a radiometric scene).
    pub mean: f64,
    pub min: f64,
    /// U0 = E_min / E_mean.
    pub uniformity: f64,
}

/// What one variant found: a row of `sweep.csv`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Row {
    pub id: String,
    /// Each varied key and its value.
    pub values: Vec<(String, String)>,
    /// Why the variant failed; `None` when it ran.
    pub error: Option<String>,
    /// Whether its quantities are radiometric (W, W/m², W/sr) rather than photometric.
    pub radiometric: bool,
    pub self_interception: Option<f64>,
    pub escape_efficiency: Option<f64>,
    /// Largest intensity of the distribution, cd (W/sr).
    pub max_intensity: Option<f64>,
    pub photometric_distance_m: Option<f64>,
    pub receivers: Vec<ReceiverRow>,
    /// Seconds the variant took (not in the table: it is not a result).
    pub seconds: f64,
}

/// The folder of variant `id` under the study's output `out`.
pub fn variant_folder(out: &Path, id: &str) -> PathBuf {
    out.join(VARIANTS_DIR).join(id)
}

/// The row of a variant that is done, read from its folder; `None` where it has not run.
pub fn read_row(out: &Path, id: &str) -> Result<Option<Row>> {
    let path = variant_folder(out, id).join(SUMMARY_JSON);
    match std::fs::read(&path) {
        Ok(bytes) => serde_json::from_slice(&bytes)
            .map(Some)
            .map_err(|e| Error::InvalidParameter(format!("{}: not a variant's summary: {e}", path.display()))),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(Error::io(&path, e)),
    }
}

/// Removes the temporary folders that variants of other processes left under `out` when they were
/// cut short. Call it before a sweep starts, never while one runs into the same folder.
pub fn remove_stale_variants(out: &Path) -> Result<usize> {
    Ok(remove_stale_temporary_folders(&out.join(VARIANTS_DIR))?.len())
}

/// Only the cancel flag of the caller's progress: a variant's own stages are not shown.
struct CancelOnly<'a>(&'a dyn Progress);

impl Progress for CancelOnly<'_> {
    fn cancelled(&self) -> bool {
        self.0.cancelled()
    }
}

/// Runs `job` (one of a plan with `keys`) into its folder under `out`, unless it is done; returns
/// its row and whether it ran. Errors are only those that stop the sweep: a folder that cannot be
/// written, or [`Error::Cancelled`].
pub fn run_job(job: &Job, keys: &[String], out: &Path, progress: &dyn Progress) -> Result<(Row, bool)> {
    if let Some(row) = read_row(out, &job.id)? {
        return Ok((row, false));
    }
    let started = std::time::Instant::now();
    let folder = variant_folder(out, &job.id);
    let parent = out.join(VARIANTS_DIR);
    std::fs::create_dir_all(&parent).map_err(|e| Error::io(&parent, e))?;
    let temporary = temporary_path(&folder)?;
    let result = (|| {
        std::fs::create_dir(&temporary).map_err(|e| Error::io(&temporary, e))?;
        write_atomically(&temporary.join(SCENE_TOML), job.scene_text.as_bytes())?;
        let values = keys.iter().cloned().zip(job.values.iter().cloned()).collect();
        let mut row = Row {
            id: job.id.clone(),
            values,
            error: None,
            radiometric: false,
            self_interception: None,
            escape_efficiency: None,
            max_intensity: None,
            photometric_distance_m: None,
            receivers: Vec::new(),
            seconds: 0.0,
        };
        // A panic is a bug of lampyr's; it fails this variant, and the others go on.
        let study = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            let setup = SceneFile::parse(&job.scene_text, &job.scene_path).and_then(|s| s.build());
            setup.and_then(|setup| run_study(setup, &CancelOnly(progress)))
        }))
        .unwrap_or_else(|payload| {
            let message = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            Err(Error::InvalidParameter(format!("internal error of lampyr (please report it): {message}")))
        });
        match study {
            Ok(study) => {
                write_outputs(&study, &temporary)?;
                row.radiometric = study.setup.radiometric;
                if let Some(lamp) = &study.lamp {
                    row.self_interception = lamp.interception.as_ref().map(|i| i.self_interception);
                    row.escape_efficiency = lamp.interception.as_ref().map(|i| i.escape_efficiency);
                }
                row.max_intensity = study.intensity.as_ref().map(|i| i.distribution.max_intensity());
                row.photometric_distance_m = study.distance.as_ref().and_then(|d| d.photometric_distance_m);
                row.receivers = study
                    .receivers
                    .iter()
                    .map(|r| ReceiverRow { name: r.name.clone(), mean: r.mean, min: r.min, uniformity: r.uniformity })
                    .collect();
            }
            Err(Error::Cancelled) => return Err(Error::Cancelled),
            Err(e) => row.error = Some(e.to_string()),
        }
        row.seconds = started.elapsed().as_secs_f64();
        let json = serde_json::to_vec_pretty(&row).map_err(|e| Error::InvalidParameter(e.to_string()))?;
        write_atomically(&temporary.join(SUMMARY_JSON), &json)?;
        Ok(row)
    })();
    let row = match result {
        Ok(row) => row,
        Err(e) => {
            let _ = std::fs::remove_dir_all(&temporary);
            return Err(e);
        }
    };
    match std::fs::rename(&temporary, &folder) {
        Ok(()) => Ok((row, true)),
        // Another worker finished the same variant first (a task run twice): keep its folder.
        Err(_) if folder.join(SUMMARY_JSON).is_file() => {
            let _ = std::fs::remove_dir_all(&temporary);
            Ok((read_row(out, &job.id)?.unwrap_or(row), true))
        }
        Err(e) => {
            let _ = std::fs::remove_dir_all(&temporary);
            Err(Error::io(&folder, e))
        }
    }
}
