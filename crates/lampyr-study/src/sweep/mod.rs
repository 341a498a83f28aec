//! Design studies: many variants of a scene, each run as `lampyr run` would run it, and one table of
//! their results (`docs/design-study.md`).
//!
//! - [`study_file`]: the study file, a base scene and the keys to vary, expanded into a [`Plan`].
//! - [`variant`]: one variant run into its own folder, named by a hash of its inputs and written
//!   atomically, so that a sweep started again runs only what is missing.
//! - [`table`]: `sweep.csv` and the plots, made from the variants' folders alone, so that the same
//!   table comes out however the variants were run.
//! - [`local`]: every variant on this machine, on every core.
//!
//! A variant is carried as text (its scene and its values), never as engine objects, so that the
//! Python package can hand each one to a worker of a distributed cluster.

mod key_path;
pub mod local;
pub mod study_file;
pub mod table;
pub mod variant;

use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};

pub use local::{run_local, Outcome};
pub use study_file::{Combine, MAX_VARIANTS};
pub use table::{write_table, SWEEP_CSV};
pub use variant::{run_job, Row, VARIANTS_DIR};

/// One variant: the scene it runs and the values that made it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Job {
    /// Its place in the study (the table's row).
    pub index: usize,
    /// Names its folder ([`variant_id`]).
    pub id: String,
    /// The value of each key of the [`Plan`], as the table shows it.
    pub values: Vec<String>,
    /// The variant's whole scene file.
    pub scene_text: String,
    /// The path its scene is read as, from the root: it names the scene in messages, and relative
    /// paths inside the scene are taken from its folder (the base scene's).
    pub scene_path: PathBuf,
}

impl Job {
    /// A variant of `scene_text` read as `scene_path` (made canonical: one name however the path is
    /// written, and every worker of a cluster finds what the scene names where the caller does).
    pub fn new(index: usize, values: Vec<String>, scene_text: String, scene_path: PathBuf) -> Job {
        let scene_path = absolute(scene_path);
        let id = variant_id(&scene_text, &scene_path);
        Job { index, id, values, scene_text, scene_path }
    }
}

/// `path` from the root, canonical where the file is there (not for the default scene's name).
fn absolute(path: PathBuf) -> PathBuf {
    if path.as_os_str() == DEFAULT_SCENE_PATH {
        return path;
    }
    // Canonical (no `..`, no links), so that one scene has one name however it is reached.
    std::fs::canonicalize(&path).or_else(|_| std::path::absolute(&path)).unwrap_or(path)
}

/// The name the built-in default scene is read as (it names it in messages).
pub const DEFAULT_SCENE_PATH: &str = "default scene";

/// The name of a variant's folder: the first 16 hexadecimal digits of SHA-256 over lampyr's
/// version, the path the scene is read as (relative paths inside it are taken from its folder) and
/// the variant's scene text. The same scene under another version of lampyr, or from another
/// folder, runs again; the files the scene names are not hashed.
pub fn variant_id(scene_text: &str, scene_path: &Path) -> String {
    let mut hash = Sha256::new();
    hash.update(format!("lampyr {}\n", env!("CARGO_PKG_VERSION")));
    hash.update(scene_path.to_string_lossy().as_bytes());
    hash.update(b"\n");
    hash.update(scene_text);
    hash.finalize().iter().take(8).map(|b| format!("{b:02x}")).collect()
}

/// The variants of a study, with the keys that tell them apart.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Plan {
    /// The varied keys (for a batch of scene files, `scene`), the table's first columns.
    pub keys: Vec<String>,
    /// How the keys' values were combined (a batch is zipped: one value a scene).
    pub combine: Combine,
    pub jobs: Vec<Job>,
}

impl Plan {
    /// The plan of the study file at `path` ([`study_file::read`]).
    pub fn read(path: impl AsRef<Path>) -> lampyr::Result<Plan> {
        study_file::read(path.as_ref())
    }

    /// A batch of scene files, each one a variant named by its path. Every file is read and checked
    /// before any runs; a scene that fails to build or run is recorded as that variant's failure.
    pub fn batch(paths: &[PathBuf]) -> lampyr::Result<Plan> {
        if paths.is_empty() {
            return Err(lampyr::Error::InvalidParameter("a batch needs at least one scene file".into()));
        }
        let mut jobs = Vec::with_capacity(paths.len());
        for (index, path) in paths.iter().enumerate() {
            let text = crate::scene_file::read_text(path)?;
            crate::scene_file::SceneFile::parse(&text, path)?;
            jobs.push(Job::new(index, vec![path.display().to_string()], text, path.clone()));
        }
        // Two entries of one file would be one variant written twice.
        for (i, job) in jobs.iter().enumerate() {
            if let Some(earlier) = jobs[..i].iter().find(|j| j.id == job.id) {
                return Err(lampyr::Error::InvalidParameter(format!(
                    "{} is given twice in the batch (as {} and {})",
                    job.scene_path.display(),
                    earlier.values[0],
                    job.values[0]
                )));
            }
        }
        Ok(Plan { keys: vec!["scene".into()], combine: Combine::Zip, jobs })
    }
}
