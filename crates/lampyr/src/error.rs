//! Errors of the engine. Every message names the input and the element at fault.

use std::path::PathBuf;

/// Result with the engine's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// What went wrong, and where.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be opened, read or written.
    #[error("{}: {error}", path.display())]
    Io {
        path: PathBuf,
        /// The operating system's error (part of the message, so not repeated as a cause).
        error: std::io::Error,
    },
    /// A mesh file is malformed. `message` names the element: a line (`mesh.obj:44: ...`
    /// is written as `path` = `mesh.obj`, `location` = `44`), a chunk and byte offset, a face.
    #[error("{}{}: {message}", path.display(), location.as_ref().map(|l| format!(":{l}")).unwrap_or_default())]
    Mesh { path: PathBuf, location: Option<String>, message: String },
    /// A photometric file (IES LM-63, EULUMDAT) is malformed. `location` is the 1-based line
    /// (`lamp.ies:14: expected 37 vertical angles, found 12`), or `None` when only the file is known.
    #[error("{}{}: {message}", path.display(), location.as_ref().map(|l| format!(":{l}")).unwrap_or_default())]
    Photometry { path: PathBuf, location: Option<String>, message: String },
    /// A file has an extension (or content) that no reader handles.
    #[error("{}: unsupported mesh format (expected .obj, .stl, .ply, .gltf, .glb or .3ds)", path.display())]
    UnsupportedFormat { path: PathBuf },
    /// A parameter given to the engine is out of its domain.
    #[error("{0}")]
    InvalidParameter(String),
    /// A solver cannot do what was asked: the memory it would need is above the limit, or the
    /// options contradict each other. The message says what to change.
    #[error("{0}")]
    Solver(String),
    /// The graphics device is missing, lacks what the GPU back end needs, or failed.
    #[error("{0}")]
    Device(String),
    /// The caller asked a long computation to stop.
    #[error("cancelled")]
    Cancelled,
    /// A scene file is malformed, or names something that cannot be built. `line` is the 1-based
    /// line of the element at fault (`None` when only the file is known); `key` its path in the
    /// file (`surface[1].emit.flux_lm`; empty for the whole file):
    /// `scene.toml:14: surface[1].emit.flux_lm: must be positive, got -3`.
    #[error("{}", scene_message(path, *line, key, message))]
    Scene { path: PathBuf, line: Option<usize>, key: String, message: String },
}

/// `path:line: key: message`, leaving out the line and key where they are unknown.
fn scene_message(path: &std::path::Path, line: Option<usize>, key: &str, message: &str) -> String {
    let line = line.map(|l| format!(":{l}")).unwrap_or_default();
    let key = if key.is_empty() { String::new() } else { format!(" {key}:") };
    format!("{}{line}:{key} {message}", path.display())
}

impl Error {
    /// A malformed-mesh error with no finer location than the file.
    pub fn mesh(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        Error::Mesh { path: path.into(), location: None, message: message.into() }
    }

    /// A malformed-mesh error at a line (1-based) of a text file.
    pub fn mesh_at_line(path: impl Into<PathBuf>, line: usize, message: impl Into<String>) -> Self {
        Error::Mesh { path: path.into(), location: Some(line.to_string()), message: message.into() }
    }

    /// A malformed-photometry error with no finer location than the file.
    pub fn photometry(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        Error::Photometry { path: path.into(), location: None, message: message.into() }
    }

    /// A malformed-photometry error at a line (1-based) of a text file.
    pub fn photometry_at_line(path: impl Into<PathBuf>, line: usize, message: impl Into<String>) -> Self {
        Error::Photometry { path: path.into(), location: Some(line.to_string()), message: message.into() }
    }

    /// An I/O error on a file.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io { path: path.into(), error: source }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scene_errors_name_the_file_line_and_key() {
        let at = |line, key: &str| {
            Error::Scene {
                path: "scene.toml".into(),
                line,
                key: key.into(),
                message: "must be positive, got -3".into(),
            }
            .to_string()
        };
        assert_eq!(
            at(Some(14), "surface[1].emit.flux_lm"),
            "scene.toml:14: surface[1].emit.flux_lm: must be positive, got -3"
        );
        assert_eq!(at(None, ""), "scene.toml: must be positive, got -3");
    }
}
