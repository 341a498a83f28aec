//! Atomic file writes: every file the engine writes goes first to a temporary name beside it and is
//! renamed over its name once complete, so that a run stopped part-way (an error, Ctrl-C, a kill)
//! never leaves a half-written file under a real name. The files are not synced to disk
//! ([`write_atomically_with`]): what a power cut or a crash of the system leaves, and write errors
//! that a file system reports only when the data reaches its disk (some network file systems do),
//! are the file system's.
//!
//! A temporary name is `.NAME.PID-N.partial` (hidden, the writer's process id and a count of its
//! writes): a failed write removes its temporary file; one cut short by a signal leaves it, and
//! [`remove_stale_temporaries`] clears such leftovers from a folder before a run writes into it.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::{Error, Result};

/// Suffix of every temporary name.
const SUFFIX: &str = ".partial";

/// The temporary name beside `path` for one write: `.NAME.PID-N.partial`, unique within the process.
pub fn temporary_path(path: &Path) -> Result<PathBuf> {
    static WRITES: AtomicU64 = AtomicU64::new(0);
    let name = path.file_name().ok_or_else(|| Error::InvalidParameter(format!("{}: no file name", path.display())))?;
    let n = WRITES.fetch_add(1, Ordering::Relaxed);
    Ok(path.with_file_name(format!(".{}.{}-{n}{SUFFIX}", name.to_string_lossy(), std::process::id())))
}

/// Whether `name` is a temporary name made by [`temporary_path`], and of which file and process.
pub fn parse_temporary_name(name: &str) -> Option<(&str, u32)> {
    let inner = name.strip_prefix('.')?.strip_suffix(SUFFIX)?;
    let (file, tag) = inner.rsplit_once('.')?;
    let (pid, count) = tag.split_once('-')?;
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    (!file.is_empty() && digits(pid) && digits(count)).then_some((file, pid.parse().ok()?))
}

/// Writes `bytes` to a temporary file beside `path` and renames it over `path`, so that an interrupted
/// write never leaves a half-written file.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomically_with(path, |w| w.write_all(bytes))
}

/// [`write_atomically`] for output made piece by piece: `write` writes to a buffered temporary file,
/// which is flushed and renamed over `path` once `write` returns `Ok`. On any error the temporary
/// file is removed and the error names `path`.
///
/// The file is not synced to disk before the rename: the rename alone keeps a process stopped at
/// any moment (an error, Ctrl-C, a kill) from leaving a half-written file, and a sync would make
/// every run wait for the disk (0.2 s for a 95 MB matrix on the development machine, twice the
/// write itself). What a power cut leaves is the file system's to keep, as for any program's output.
pub fn write_atomically_with(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> std::io::Result<()>,
) -> Result<()> {
    let temporary = temporary_path(path)?;
    let result = (|| {
        let mut writer = BufWriter::new(File::create(&temporary)?);
        write(&mut writer)?;
        writer.flush()?;
        drop(writer);
        std::fs::rename(&temporary, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&temporary);
        Error::io(path, e)
    })
}

/// Removes the temporary files that writes of other processes left in `folder` when they were cut
/// short (by a kill, say); returns their names. Files of this process and every other name are kept.
/// Two runs writing into one folder at the same time are not supported: the later one removes the
/// earlier one's unfinished temporaries (its finished files stay).
pub fn remove_stale_temporaries(folder: &Path) -> Result<Vec<String>> {
    remove_stale(folder, false)
}

/// [`remove_stale_temporaries`] for temporary folders: a folder written under a
/// [`temporary_path`] and renamed once complete (a design study's variant).
pub fn remove_stale_temporary_folders(folder: &Path) -> Result<Vec<String>> {
    remove_stale(folder, true)
}

/// The stale temporaries in `folder`, folders or files, removed; their names, sorted.
fn remove_stale(folder: &Path, folders: bool) -> Result<Vec<String>> {
    let mut removed = Vec::new();
    let entries = match std::fs::read_dir(folder) {
        Ok(entries) => entries,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(removed),
        Err(e) => return Err(Error::io(folder, e)),
    };
    for entry in entries {
        let entry = entry.map_err(|e| Error::io(folder, e))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let stale = parse_temporary_name(&name).is_some_and(|(_, pid)| pid != std::process::id());
        let kind = entry.file_type().ok();
        if stale && kind.is_some_and(|t| if folders { t.is_dir() } else { t.is_file() }) {
            let gone = if folders { std::fs::remove_dir_all(entry.path()) } else { std::fs::remove_file(entry.path()) };
            gone.map_err(|e| Error::io(entry.path(), e))?;
            removed.push(name);
        }
    }
    removed.sort();
    Ok(removed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temporary_names_are_hidden_unique_and_recognised() {
        let a = temporary_path(Path::new("out/lamp.ies")).unwrap();
        let b = temporary_path(Path::new("out/lamp.ies")).unwrap();
        assert_ne!(a, b);
        assert_eq!(a.parent(), Some(Path::new("out")));
        let name = a.file_name().unwrap().to_str().unwrap();
        assert!(name.starts_with(".lamp.ies.") && name.ends_with(".partial"), "{name}");
        assert_eq!(parse_temporary_name(name), Some(("lamp.ies", std::process::id())));
        assert_eq!(parse_temporary_name(".report.json.12-0.partial"), Some(("report.json", 12)));
        for other in
            ["lamp.ies", ".lamp.ies.partial", ".x.12.partial", ".x.a-1.partial", "..1-2.partial", ".x.1-2.part"]
        {
            assert_eq!(parse_temporary_name(other), None, "{other}");
        }
        assert!(temporary_path(Path::new("/")).is_err());
    }

    #[test]
    fn writes_are_renamed_into_place_and_failures_leave_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("data.bin");
        write_atomically(&path, b"first").unwrap();
        write_atomically_with(&path, |w| w.write_all(b"second")).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"second");
        let err = write_atomically_with(&path, |w| {
            w.write_all(b"half")?;
            Err(std::io::Error::other("stopped"))
        })
        .unwrap_err();
        assert!(err.to_string().contains("data.bin") && err.to_string().contains("stopped"), "{err}");
        assert_eq!(std::fs::read(&path).unwrap(), b"second", "a failed write keeps the old file");
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names, ["data.bin"]);
    }

    #[test]
    fn only_other_processes_leftovers_are_removed() {
        let dir = tempfile::tempdir().unwrap();
        let own = format!(".b.csv.{}-3.partial", std::process::id());
        let other_pid = if std::process::id() == 1 { 2 } else { 1 };
        let stale = format!(".a.ply.{other_pid}-0.partial");
        for name in ["keep.txt", ".hidden", ".c.partial", own.as_str(), stale.as_str()] {
            std::fs::write(dir.path().join(name), b"x").unwrap();
        }
        assert_eq!(remove_stale_temporaries(dir.path()).unwrap(), [stale]);
        let mut left: Vec<String> =
            std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
        left.sort();
        let mut want = [".c.partial", own.as_str(), ".hidden", "keep.txt"].map(String::from);
        want.sort();
        assert_eq!(left, want);
        assert_eq!(remove_stale_temporaries(&dir.path().join("missing")).unwrap(), Vec::<String>::new());
    }
}
