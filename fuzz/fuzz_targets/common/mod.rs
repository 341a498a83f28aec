//! What every mesh target checks: the reader returns; an error names the file; a mesh it returns is
//! well formed (indices in range, per-triangle lists as long as the triangles, finite vertices).

use std::path::Path;

use lampyr::io::{load_mesh_bytes, Format, LoadOptions};

/// Reads `data` as `format` under the name `name` and checks the outcome.
pub fn check_mesh(name: &str, format: Format, data: &[u8]) {
    match load_mesh_bytes(Path::new(name), data, format, LoadOptions::default()) {
        Ok(mesh) => {
            assert!(!mesh.is_empty(), "{name}: an empty mesh was returned as Ok");
            if let Err(e) = mesh.check() {
                panic!("{name}: the reader returned a malformed mesh: {e}");
            }
            assert!(mesh.vertices.iter().all(|v| v.is_finite()), "{name}: a vertex is not finite");
            assert!(mesh.area().is_finite(), "{name}: the area is not finite");
        }
        Err(e) => {
            let message = e.to_string();
            assert!(
                message.starts_with(&format!("{name}: ")) || message.starts_with(&format!("{name}:")),
                "the error does not name the file: {message}"
            );
        }
    }
}
