//! Mesh readers and writers: OBJ, STL (ASCII and binary), PLY (ASCII and binary), glTF 2.0
//! (.gltf, .glb) and 3DS.
//!
//! Every reader returns a [`Mesh`] in metres (the file's coordinates times [`Unit::metres`]) or an
//! [`Error`] naming the file and the element at fault: a line (`mesh.obj:44: face uses vertex 9 of 8`),
//! a chunk and byte offset (`lamp.3ds: chunk 0x4120 at byte 812 says 40000 faces but holds 12`),
//! a face or an accessor. No reader panics, loops without bound or allocates from a count it has
//! not checked against the bytes that remain.

use std::path::{Path, PathBuf};

use crate::{Error, Mesh, Result, Unit};

pub mod atomic;
mod bytes;
pub mod glb;
pub mod gltf;
pub mod obj;
pub mod ply;
pub mod stl;
pub mod tds;
mod text;
pub mod write;

pub use atomic::{write_atomically, write_atomically_with};
pub use write::{save_mesh, write_ply_with_values};

/// Options for reading a mesh file.
#[derive(Clone, Copy, Debug, Default)]
pub struct LoadOptions {
    /// Unit of the file's coordinates; the mesh is returned in metres.
    pub unit: Unit,
}

/// A mesh file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Wavefront OBJ (text), with its .mtl material library.
    Obj,
    /// STL, ASCII or binary (told apart by content).
    Stl,
    /// Stanford PLY, ASCII or binary of either byte order.
    Ply,
    /// glTF 2.0, JSON (.gltf) or binary (.glb); told apart by content.
    Gltf,
    /// Autodesk 3D Studio (.3ds).
    Tds,
}

impl Format {
    /// The format of a file by its extension (case-insensitive), if any reader handles it.
    pub fn from_path(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "obj" => Some(Format::Obj),
            "stl" => Some(Format::Stl),
            "ply" => Some(Format::Ply),
            "gltf" | "glb" => Some(Format::Gltf),
            "3ds" => Some(Format::Tds),
            _ => None,
        }
    }
}

/// Where a reader's bytes came from: the name used in messages, and the folder in which side files
/// (an OBJ's .mtl, a .gltf's external buffers) are looked for. `dir` is `None` for bytes from memory:
/// then no other file is ever opened.
#[derive(Clone, Debug)]
pub(crate) struct Source {
    pub name: PathBuf,
    pub dir: Option<PathBuf>,
}

impl Source {
    /// A malformed-mesh error on this source.
    pub fn error(&self, message: impl Into<String>) -> Error {
        Error::mesh(&self.name, message)
    }
    /// A malformed-mesh error at a line (1-based) of this source.
    pub fn error_at_line(&self, line: usize, message: impl Into<String>) -> Error {
        Error::mesh_at_line(&self.name, line, message)
    }
    /// The mesh name: the file stem.
    pub fn stem(&self) -> String {
        self.name.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default()
    }
}

/// Reads a mesh file, choosing the reader by extension (case-insensitive: .obj, .stl, .ply, .gltf,
/// .glb, .3ds). Side files (an OBJ's .mtl, a .gltf's .bin buffers) are read from the file's folder.
/// The mesh is in metres: coordinates are multiplied by `options.unit.metres()`.
pub fn load_mesh(path: &Path, options: LoadOptions) -> Result<Mesh> {
    let format = Format::from_path(path).ok_or_else(|| Error::UnsupportedFormat { path: path.to_path_buf() })?;
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let dir = path.parent().map(|p| if p.as_os_str().is_empty() { PathBuf::from(".") } else { p.to_path_buf() });
    read_source(&Source { name: path.to_path_buf(), dir }, &bytes, format, options)
}

/// Reads a mesh from bytes in memory (for tests and fuzzing). `name` is used in messages and as the
/// mesh name; no other file is opened, so an OBJ's material library is not read (a warning says so)
/// and a .gltf that refers to external buffers is an error. The mesh is in metres.
pub fn load_mesh_bytes(name: &Path, bytes: &[u8], format: Format, options: LoadOptions) -> Result<Mesh> {
    read_source(&Source { name: name.to_path_buf(), dir: None }, bytes, format, options)
}

fn read_source(source: &Source, bytes: &[u8], format: Format, options: LoadOptions) -> Result<Mesh> {
    if bytes.is_empty() {
        return Err(source.error("the file is empty"));
    }
    let mut mesh = match format {
        Format::Obj => obj::read(source, bytes)?,
        Format::Stl => stl::read(source, bytes)?,
        Format::Ply => ply::read(source, bytes)?,
        Format::Gltf => gltf::read(source, bytes)?,
        Format::Tds => tds::read(source, bytes)?,
    };
    if mesh.is_empty() {
        let why = if mesh.warnings.is_empty() { String::new() } else { format!(" ({})", mesh.warnings.join("; ")) };
        return Err(source.error(format!("holds no triangles{why}")));
    }
    let metres = options.unit.metres();
    if metres != 1.0 {
        mesh.scale(metres);
    }
    if let Some(i) = mesh.vertices.iter().position(|v| !v.is_finite()) {
        return Err(source.error(format!("vertex {i} is not finite once scaled to metres")));
    }
    debug_assert_eq!(mesh.check(), Ok(()));
    Ok(mesh)
}

/// The first coordinate of `p` that is not finite, as text (`NaN`, `inf`, `-inf`), if any.
pub(crate) fn non_finite(p: [f64; 3]) -> Option<String> {
    p.iter().find(|c| !c.is_finite()).map(|c| format!("{c}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extensions_are_case_insensitive() {
        assert_eq!(Format::from_path(Path::new("a/B.OBJ")), Some(Format::Obj));
        assert_eq!(Format::from_path(Path::new("lamp.3DS")), Some(Format::Tds));
        assert_eq!(Format::from_path(Path::new("x.Glb")), Some(Format::Gltf));
        assert_eq!(Format::from_path(Path::new("x.dae")), None);
        assert_eq!(Format::from_path(Path::new("noext")), None);
    }

    #[test]
    fn unknown_extension_is_unsupported() {
        let err = load_mesh(Path::new("scene.dae"), LoadOptions::default()).unwrap_err();
        assert!(matches!(err, Error::UnsupportedFormat { .. }), "{err}");
        assert!(err.to_string().starts_with("scene.dae: unsupported mesh format"), "{err}");
    }

    #[test]
    fn missing_file_is_an_io_error() {
        let err = load_mesh(Path::new("/nonexistent/dir/lamp.obj"), LoadOptions::default()).unwrap_err();
        assert!(matches!(err, Error::Io { .. }), "{err}");
        assert!(err.to_string().contains("lamp.obj"), "{err}");
    }

    #[test]
    fn empty_input_is_refused_by_every_reader() {
        for format in [Format::Obj, Format::Stl, Format::Ply, Format::Gltf, Format::Tds] {
            let err = load_mesh_bytes(Path::new("empty.x"), b"", format, LoadOptions::default()).unwrap_err();
            assert_eq!(err.to_string(), "empty.x: the file is empty");
        }
    }

    #[test]
    fn units_scale_to_metres() {
        let obj = b"v 0 0 0\nv 1000 0 0\nv 0 1000 0\nf 1 2 3\n";
        let options = LoadOptions { unit: Unit::Millimetre };
        let mesh = load_mesh_bytes(Path::new("mm.obj"), obj, Format::Obj, options).unwrap();
        assert_eq!(mesh.vertices[1].x, 1.0);
        assert!((mesh.area() - 0.5).abs() < 1e-15);
    }
}
