//! Binary glTF 2.0 (.glb) with vertex colours and values per vertex, for viewers: a result shown in
//! colour, its numbers kept beside it.

use std::path::Path;

use super::write_atomically;
use crate::{Error, Mesh, Result};

/// Writes `mesh` as binary glTF 2.0 with the vertex colours `colours` (linear RGB, 0 to 1, one per
/// vertex) as `COLOR_0`, and each `(name, values)` as a custom vertex attribute `_NAME` (f32, upper
/// case as glTF asks), so that viewers show the colours and scripts find the numbers.
pub fn write_glb(path: &Path, mesh: &Mesh, colours: &[[f32; 3]], values: &[(&str, &[f32])]) -> Result<()> {
    let n = mesh.vertices.len();
    if colours.len() != n || values.iter().any(|(_, v)| v.len() != n) {
        return Err(Error::InvalidParameter(format!("{}: one colour and one value per vertex needed", path.display())));
    }
    if n == 0 || mesh.triangles.is_empty() {
        return Err(Error::InvalidParameter(format!("{}: an empty mesh cannot be written as glTF", path.display())));
    }
    let mut bin: Vec<u8> = Vec::new();
    let mut views = Vec::new();
    let mut accessors = Vec::new();
    let mut push_view = |bin: &mut Vec<u8>, bytes: &[u8], target: u32| -> usize {
        while bin.len() % 4 != 0 {
            bin.push(0);
        }
        let offset = bin.len();
        bin.extend_from_slice(bytes);
        views.push(serde_json::json!({"buffer": 0, "byteOffset": offset, "byteLength": bytes.len(), "target": target}));
        views.len() - 1
    };
    // Positions.
    let mut lo = [f32::INFINITY; 3];
    let mut hi = [f32::NEG_INFINITY; 3];
    let mut bytes = Vec::with_capacity(12 * n);
    for v in &mesh.vertices {
        for (k, x) in v.to_array().iter().enumerate() {
            let x = *x as f32;
            lo[k] = lo[k].min(x);
            hi[k] = hi[k].max(x);
            bytes.extend_from_slice(&x.to_le_bytes());
        }
    }
    let view = push_view(&mut bin, &bytes, 34962);
    accessors.push(serde_json::json!({"bufferView": view, "componentType": 5126, "count": n, "type": "VEC3", "min": lo, "max": hi}));
    let mut attributes = serde_json::Map::new();
    attributes.insert("POSITION".into(), 0.into());
    // Colours.
    let bytes: Vec<u8> = colours.iter().flat_map(|c| c.iter().flat_map(|x| x.clamp(0.0, 1.0).to_le_bytes())).collect();
    let view = push_view(&mut bin, &bytes, 34962);
    accessors.push(serde_json::json!({"bufferView": view, "componentType": 5126, "count": n, "type": "VEC3"}));
    attributes.insert("COLOR_0".into(), (accessors.len() - 1).into());
    for (name, v) in values {
        let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
        let view = push_view(&mut bin, &bytes, 34962);
        accessors.push(serde_json::json!({"bufferView": view, "componentType": 5126, "count": n, "type": "SCALAR"}));
        let key: String =
            name.chars().map(|c| if c.is_ascii_alphanumeric() { c.to_ascii_uppercase() } else { '_' }).collect();
        attributes.insert(format!("_{key}"), (accessors.len() - 1).into());
    }
    // Indices.
    let bytes: Vec<u8> = mesh.triangles.iter().flatten().flat_map(|i| i.to_le_bytes()).collect();
    let view = push_view(&mut bin, &bytes, 34963);
    accessors.push(serde_json::json!({"bufferView": view, "componentType": 5125, "count": 3 * mesh.triangles.len(), "type": "SCALAR"}));
    let indices = accessors.len() - 1;
    while bin.len() % 4 != 0 {
        bin.push(0);
    }
    let json = serde_json::json!({
        "asset": {"version": "2.0", "generator": concat!("lampyr ", env!("CARGO_PKG_VERSION"))},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "name": mesh.name}],
        "meshes": [{"name": mesh.name, "primitives": [{"attributes": attributes, "indices": indices, "mode": 4}]}],
        "buffers": [{"byteLength": bin.len()}],
        "bufferViews": views,
        "accessors": accessors,
    });
    let mut text = serde_json::to_vec(&json).map_err(|e| Error::InvalidParameter(format!("glTF: {e}")))?;
    while text.len() % 4 != 0 {
        text.push(b' ');
    }
    let total = 12 + 8 + text.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(text.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&text);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    write_atomically(path, &out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitives::rectangle;

    #[test]
    fn a_glb_reads_back_with_its_colours() {
        let mesh = rectangle(2.0, 1.0, 2, 1).unwrap();
        let n = mesh.vertices.len();
        let colours: Vec<[f32; 3]> = (0..n).map(|v| [v as f32 / n as f32, 0.5, 1.0 - v as f32 / n as f32]).collect();
        let values: Vec<f32> = (0..n).map(|v| v as f32 * 10.0).collect();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.glb");
        write_glb(&path, &mesh, &colours, &[("illuminance_lx", &values)]).unwrap();
        let back = crate::io::load_mesh(&path, Default::default()).unwrap();
        assert_eq!(back.len(), mesh.len());
        assert!((back.area() - 2.0).abs() < 1e-6);
        let glb = gltf::Gltf::from_slice(&std::fs::read(&path).unwrap()).unwrap();
        let blob = glb.blob.clone().unwrap();
        let prim = glb.document.meshes().next().unwrap().primitives().next().unwrap();
        let reader = prim.reader(|_| Some(&blob[..]));
        let read: Vec<[f32; 3]> = reader.read_colors(0).unwrap().into_rgb_f32().collect();
        assert_eq!(read, colours);
        assert!(prim.attributes().any(|(s, _)| s.to_string() == "_ILLUMINANCE_LX"));
    }

    #[test]
    fn a_colour_or_value_short_of_the_vertices_is_refused() {
        let mesh = rectangle(1.0, 1.0, 1, 1).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let e = write_glb(&dir.path().join("r.glb"), &mesh, &[[0.0; 3]], &[]).unwrap_err().to_string();
        assert!(e.contains("one colour and one value per vertex needed"), "{e}");
    }
}
