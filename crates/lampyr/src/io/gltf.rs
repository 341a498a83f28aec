//! glTF 2.0 reader: .gltf (JSON, with external or embedded base64 buffers) and .glb (binary).
//!
//! Longer than most files (about 800 lines, 300 of them tests): one reader of one format, whose
//! node walk, accessors and buffer bounds are checked together against hostile files.
//!
//! The node graph is walked from the default scene's roots (or every scene's roots, or every node
//! that is nobody's child when there is no scene) with an explicit stack; a node reached twice
//! (a cycle, or a node with two parents) or nesting deeper than [`MAX_NODE_DEPTH`] is an error.
//! Each node's world transform (matrix or TRS, composed down the hierarchy) is applied, with the
//! winding flipped under a mirroring transform so that front sides stay front sides. Each node with
//! a mesh becomes an object, named by the node (or else its mesh). Primitives of mode TRIANGLES,
//! TRIANGLE_STRIP and TRIANGLE_FAN are read, indexed or not, each triangle one face; POINTS and
//! LINES primitives are skipped with a warning. Materials: name and `baseColorFactor` (RGB) as the
//! diffuse colour. Skins and morph targets are not applied (the bind pose is read); cameras and
//! lights are ignored. Coordinates are in the file's unit (glTF specifies metres).
//!
//! Memory: a node graph can instance one mesh many times, so a small file could otherwise ask for
//! any amount of memory. A scene may instance at most [`MAX_INSTANCED_VERTICES`] vertices plus one
//! per 12 bytes of the file, and [`MAX_INSTANCED_TRIANGLES`] triangles plus one per byte: the counts
//! are added up from the accessors over the node graph before anything is read, and a scene past
//! them is refused with the memory it would take.
//!
//! The JSON is parsed and validated by the `gltf` crate; the GLB container, buffers and accessors
//! are read here, with every offset, stride and count checked against the bytes that hold them.

use super::{non_finite, Source};
use crate::geometry::{DMat4, DVec3};
use crate::mesh::NO_MATERIAL;
use crate::{Error, Mesh, MeshBuilder, Result};
use gltf::accessor::{DataType, Dimensions};
use gltf::mesh::Mode;

/// Deepest node nesting read.
pub const MAX_NODE_DEPTH: usize = 256;
/// Vertices any scene may instance beyond one per 12 bytes of its file (what the file could hold
/// itself): a small file whose nodes all reuse one big mesh would otherwise grow without bound.
/// 2^24 vertices take 384 MiB.
pub const MAX_INSTANCED_VERTICES: usize = 1 << 24;
/// Triangles any scene may instance beyond one per byte of its file. 2^24 triangles take 384 MiB.
pub const MAX_INSTANCED_TRIANGLES: usize = 1 << 24;
/// Bytes a vertex (its position) and a triangle (corners, face, object, material) take in a mesh.
const VERTEX_BYTES: usize = 24;
const TRIANGLE_BYTES: usize = 24;
/// Most elements of an accessor that has no buffer view (its values are zeros, or sparse).
const MAX_VIEWLESS_COUNT: usize = 1 << 20;

const GLB_MAGIC: &[u8; 4] = b"glTF";
const GLB_JSON: u32 = 0x4E4F_534A;
const GLB_BIN: u32 = 0x004E_4942;

/// Reads a glTF 2.0 asset, JSON or binary (told apart by the `glTF` magic).
pub(crate) fn read(source: &Source, bytes: &[u8]) -> Result<Mesh> {
    let (json, blob) = if bytes.starts_with(GLB_MAGIC) { split_glb(source, bytes)? } else { (bytes, None) };
    let root: gltf::json::Root =
        gltf::json::deserialize::from_slice(json).map_err(|e| source.error(format!("not valid glTF JSON: {e}")))?;
    if let Some(ext) = root.extensions_required.first() {
        return Err(source.error(format!("requires the extension {ext}, which is not supported")));
    }
    validate(source, &root)?;
    let document = gltf::Document::from_json_without_validation(root);
    let buffers = load_buffers(source, &document, blob)?;
    let mut reader = Reader {
        source,
        buffers,
        builder: MeshBuilder::new(source.stem()),
        materials: Vec::new(),
        max_vertices: MAX_INSTANCED_VERTICES.saturating_add(bytes.len() / 12),
        max_triangles: MAX_INSTANCED_TRIANGLES.saturating_add(bytes.len()),
    };
    reader.materials = vec![None; document.materials().len()];
    reader.walk(&document)?;
    Ok(reader.builder.finish())
}

/// Validates the document (every index in range, required fields present, ...), tolerating the
/// missing POSITION `min`/`max` that some exporters leave out.
fn validate(source: &Source, root: &gltf::json::Root) -> Result<()> {
    use gltf::json::validation::{Checked, Error as Invalid, Validate};
    // The `gltf` crate's check of a POSITION accessor's bounds indexes the accessors before their
    // indices are checked: check those first.
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            if let Some(index) = primitive.attributes.get(&Checked::Valid(gltf::json::mesh::Semantic::Positions)) {
                if index.value() >= root.accessors.len() {
                    return Err(source.error(format!(
                        "invalid glTF: meshes[{m}].primitives[{p}].attributes.POSITION: accessor {} of {}",
                        index.value(),
                        root.accessors.len()
                    )));
                }
            }
        }
    }
    let mut errors = Vec::new();
    root.validate(root, gltf::json::Path::new, &mut |path, error| {
        let path = path().to_string();
        let bounds = path.ends_with(".min") || path.ends_with(".max");
        if !(error == Invalid::Missing && bounds) {
            errors.push(format!("{path}: {error}"));
        }
    });
    if errors.is_empty() {
        return Ok(());
    }
    let more = if errors.len() > 3 { format!(" (and {} more)", errors.len() - 3) } else { String::new() };
    errors.truncate(3);
    Err(source.error(format!("invalid glTF: {}{more}", errors.join("; "))))
}

/// The JSON chunk and the optional BIN chunk of a GLB container.
fn split_glb<'a>(source: &Source, bytes: &'a [u8]) -> Result<(&'a [u8], Option<&'a [u8]>)> {
    let word = |at: usize| bytes.get(at..at + 4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]));
    let (Some(version), Some(length)) = (word(4), word(8)) else {
        return Err(source.error("GLB header is cut off (12 bytes needed)"));
    };
    if version != 2 {
        return Err(source.error(format!("GLB version {version} (only glTF 2.0 is read)")));
    }
    let length = length as usize;
    if length > bytes.len() || length < 12 {
        return Err(source.error(format!("GLB header says {length} bytes but the file has {}", bytes.len())));
    }
    let mut chunks = Vec::new();
    let mut at = 12;
    while at < length {
        let (Some(chunk_length), Some(kind)) = (word(at), word(at + 4)) else {
            return Err(source.error(format!("GLB chunk header at byte {at} is cut off")));
        };
        let start = at + 8;
        let end = start.checked_add(chunk_length as usize).filter(|&e| e <= length).ok_or_else(|| {
            source.error(format!("GLB chunk at byte {at} has length {chunk_length} but the file ends at byte {length}"))
        })?;
        chunks.push((kind, &bytes[start..end]));
        at = end;
    }
    match chunks.first() {
        Some(&(GLB_JSON, json)) => {
            let bin = chunks.get(1).filter(|c| c.0 == GLB_BIN).map(|c| c.1);
            Ok((json, bin))
        }
        _ => Err(source.error("GLB holds no JSON chunk first")),
    }
}

/// The bytes of every buffer: the GLB BIN chunk, base64 data URIs, or files beside the .gltf.
fn load_buffers(source: &Source, document: &gltf::Document, blob: Option<&[u8]>) -> Result<Vec<Vec<u8>>> {
    let mut out = Vec::new();
    for buffer in document.buffers() {
        let i = buffer.index();
        let data = match buffer.source() {
            gltf::buffer::Source::Bin => blob
                .ok_or_else(|| source.error(format!("buffer {i} refers to a GLB BIN chunk, which is absent")))?
                .to_vec(),
            gltf::buffer::Source::Uri(uri) if uri.starts_with("data:") => {
                let (_, data) = uri
                    .split_once(";base64,")
                    .ok_or_else(|| source.error(format!("buffer {i}: data URI is not base64")))?;
                decode_base64(data).ok_or_else(|| source.error(format!("buffer {i}: invalid base64 data")))?
            }
            gltf::buffer::Source::Uri(uri) => {
                let Some(dir) = &source.dir else {
                    return Err(source.error(format!("buffer {i} is the external file '{uri}', not read from memory")));
                };
                let name = percent_decode(uri)
                    .ok_or_else(|| source.error(format!("buffer {i}: URI '{uri}' is not a valid file name")))?;
                let path = dir.join(name);
                std::fs::read(&path).map_err(|e| Error::io(path, e))?
            }
        };
        if data.len() < buffer.length() {
            return Err(source.error(format!("buffer {i} holds {} bytes but says {}", data.len(), buffer.length())));
        }
        out.push(data);
    }
    Ok(out)
}

/// Decodes standard base64 (padding optional); `None` on any other character.
fn decode_base64(text: &str) -> Option<Vec<u8>> {
    let text = text.trim_end_matches('=');
    let mut out = Vec::with_capacity(text.len() / 4 * 3 + 3);
    let (mut acc, mut bits) = (0u32, 0);
    for b in text.bytes() {
        let v = match b {
            b'A'..=b'Z' => b - b'A',
            b'a'..=b'z' => b - b'a' + 26,
            b'0'..=b'9' => b - b'0' + 52,
            b'+' => 62,
            b'/' => 63,
            _ => return None,
        };
        acc = (acc << 6) | v as u32;
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    Some(out)
}

/// Decodes `%XX` escapes of a relative URI into a file name.
fn percent_decode(uri: &str) -> Option<String> {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

struct Reader<'a> {
    source: &'a Source,
    buffers: Vec<Vec<u8>>,
    builder: MeshBuilder,
    /// Builder index of each glTF material, once used.
    materials: Vec<Option<u32>>,
    /// Most vertices and triangles the scene may instance (see the module's notes on memory).
    max_vertices: usize,
    max_triangles: usize,
}

impl Reader<'_> {
    /// Walks the node graph with an explicit stack, reading every node's meshes.
    fn walk(&mut self, document: &gltf::Document) -> Result<()> {
        let nodes: Vec<gltf::Node> = document.nodes().collect();
        let mut roots: Vec<usize> = match document.default_scene() {
            Some(scene) => scene.nodes().map(|n| n.index()).collect(),
            None => document.scenes().flat_map(|s| s.nodes().map(|n| n.index()).collect::<Vec<_>>()).collect(),
        };
        if document.scenes().len() == 0 {
            let mut is_child = vec![false; nodes.len()];
            nodes.iter().flat_map(|n| n.children()).for_each(|c| is_child[c.index()] = true);
            roots = (0..nodes.len()).filter(|&i| !is_child[i]).collect();
        }
        let mut visited = vec![false; nodes.len()];
        let mut skipped: Vec<(Mode, usize)> = Vec::new();
        let mut stack: Vec<(usize, DMat4, usize)> = Vec::new();
        // The nodes with a mesh and their world transforms, in the order they are read.
        let mut placed: Vec<(usize, DMat4)> = Vec::new();
        for &root in &roots {
            if visited[root] {
                continue; // a root listed twice, or shared by two scenes
            }
            visited[root] = true;
            stack.push((root, DMat4::IDENTITY, 1));
            while let Some((index, parent, depth)) = stack.pop() {
                let node = &nodes[index];
                let world = parent * DMat4::from_cols_array_2d(&node.transform().matrix().map(|c| c.map(f64::from)));
                if node.mesh().is_some() {
                    placed.push((index, world));
                }
                let children: Vec<usize> = node.children().map(|c| c.index()).collect();
                for &child in children.iter().rev() {
                    if visited[child] {
                        return Err(self.source.error(format!(
                            "node {child} is reached twice (from node {index}): the node graph has a cycle or a shared child"
                        )));
                    }
                    if depth + 1 > MAX_NODE_DEPTH {
                        return Err(self
                            .source
                            .error(format!("nodes nest deeper than {MAX_NODE_DEPTH} levels (at node {child})")));
                    }
                    visited[child] = true;
                    stack.push((child, world, depth + 1));
                }
            }
        }
        self.check_allowance(&nodes, &placed)?;
        for &(index, world) in &placed {
            let node = &nodes[index];
            if let Some(mesh) = node.mesh() {
                self.read_mesh(node, &mesh, world, &mut skipped)?;
            }
        }
        for (mode, count) in skipped {
            self.builder.warn(format!("skipped {count} primitive(s) of mode {mode:?} (not triangles)"));
        }
        Ok(())
    }

    /// Adds up the vertices and triangles the placed meshes instance (from the accessors' counts,
    /// each checked against the bytes that hold it) and refuses, stating the memory it would take,
    /// a scene past [`Reader::max_vertices`] or [`Reader::max_triangles`]; before anything is read.
    fn check_allowance(&self, nodes: &[gltf::Node], placed: &[(usize, DMat4)]) -> Result<()> {
        let (mut vertices, mut triangles) = (0usize, 0usize);
        for &(index, _) in placed {
            let Some(mesh) = nodes[index].mesh() else { continue };
            for primitive in mesh.primitives().filter(|p| is_triangles(p.mode())) {
                let here = format!("mesh {} primitive {}", mesh.index(), primitive.index());
                let Some(positions) = primitive.get(&gltf::Semantic::Positions) else { continue };
                self.check_accessor(&positions, &here)?;
                let mut count = positions.count();
                vertices = vertices.saturating_add(count);
                if let Some(accessor) = primitive.indices() {
                    self.check_accessor(&accessor, &here)?;
                    count = accessor.count();
                }
                let added = if primitive.mode() == Mode::Triangles { count / 3 } else { count.saturating_sub(2) };
                triangles = triangles.saturating_add(added);
            }
        }
        if vertices > self.max_vertices || triangles > self.max_triangles {
            let bytes = vertices.saturating_mul(VERTEX_BYTES).saturating_add(triangles.saturating_mul(TRIANGLE_BYTES));
            return Err(self.source.error(format!(
                "the scene instances {vertices} vertices and {triangles} triangles ({} MiB), more than this \
                 file may ({} vertices, {} triangles)",
                bytes >> 20,
                self.max_vertices,
                self.max_triangles
            )));
        }
        Ok(())
    }

    /// Checks that an accessor's elements lie within its buffer view (or, without a view, that it
    /// has at most [`MAX_VIEWLESS_COUNT`] elements).
    fn check_accessor(&self, accessor: &gltf::Accessor, here: &str) -> Result<()> {
        let count = accessor.count();
        let err = |what: String| self.source.error(format!("{here}: accessor {} {what}", accessor.index()));
        match accessor.view() {
            Some(view) => self.view_data(&view, accessor.offset(), count, accessor.size()).map(drop).map_err(err),
            None if count <= MAX_VIEWLESS_COUNT => Ok(()),
            None => Err(err(format!("has {count} elements and no buffer view (at most {MAX_VIEWLESS_COUNT})"))),
        }
    }

    fn read_mesh(
        &mut self,
        node: &gltf::Node,
        mesh: &gltf::Mesh,
        world: DMat4,
        skipped: &mut Vec<(Mode, usize)>,
    ) -> Result<()> {
        let name = node.name().or(mesh.name()).map_or_else(|| format!("node {}", node.index()), str::to_string);
        self.builder.begin_object(name);
        let mirrored = world.determinant() < 0.0;
        for primitive in mesh.primitives() {
            let mode = primitive.mode();
            if !is_triangles(mode) {
                match skipped.iter_mut().find(|(m, _)| *m == mode) {
                    Some(entry) => entry.1 += 1,
                    None => skipped.push((mode, 1)),
                }
                continue;
            }
            let here = format!("mesh {} primitive {}", mesh.index(), primitive.index());
            let positions = primitive
                .get(&gltf::Semantic::Positions)
                .ok_or_else(|| self.source.error(format!("{here} has no POSITION")))?;
            let points = self.read_positions(&positions, &here)?;
            let n = points.len();
            let indices = match primitive.indices() {
                Some(accessor) => self.read_indices(&accessor, &here)?,
                None => (0..n as u32).collect(),
            };
            let triangles = match mode {
                Mode::Triangles => indices.len() / 3,
                _ => indices.len().saturating_sub(2),
            };
            let first = self.builder.vertex_count() as u32;
            for (v, p) in points.iter().enumerate() {
                let q = world.transform_point3(DVec3::from_array(*p));
                if !q.is_finite() {
                    return Err(self
                        .source
                        .error(format!("{here}: vertex {v} is not finite once transformed by node {}", node.index())));
                }
                self.builder.add_vertex(q);
            }
            let material = match primitive.material().index() {
                None => NO_MATERIAL,
                Some(m) => self.material(&primitive.material(), m),
            };
            if mode == Mode::Triangles && indices.len() % 3 != 0 {
                self.builder.warn(format!("{here}: ignored {} index(es) after the last triangle", indices.len() % 3));
            }
            for t in 0..triangles {
                let mut corners = match mode {
                    Mode::Triangles => [indices[3 * t], indices[3 * t + 1], indices[3 * t + 2]],
                    // glTF 2.0 §3.7.2.1: strips alternate their winding, fans turn about the first vertex.
                    Mode::TriangleStrip if t % 2 == 0 => [indices[t], indices[t + 1], indices[t + 2]],
                    Mode::TriangleStrip => [indices[t], indices[t + 2], indices[t + 1]],
                    _ => [indices[t + 1], indices[t + 2], indices[0]],
                };
                if let Some(&bad) = corners.iter().find(|&&i| i as usize >= n) {
                    return Err(self.source.error(format!("{here}: triangle {t} uses vertex {bad} of {n}")));
                }
                if mirrored {
                    corners.swap(1, 2);
                }
                let corners = corners.map(|i| first + i);
                self.builder.add_polygon(&corners, material).map_err(|e| self.source.error(format!("{here}: {e}")))?;
            }
        }
        Ok(())
    }

    fn material(&mut self, material: &gltf::Material, index: usize) -> u32 {
        if let Some(m) = self.materials[index] {
            return m;
        }
        let name = material.name().map_or_else(|| format!("material {index}"), str::to_string);
        let [r, g, b, _] = material.pbr_metallic_roughness().base_color_factor();
        let diffuse = [r, g, b].iter().all(|c| c.is_finite()).then_some([r, g, b]);
        let m = self.builder.add_material(name, diffuse);
        self.materials[index] = Some(m);
        m
    }

    fn read_positions(&self, accessor: &gltf::Accessor, here: &str) -> Result<Vec<[f64; 3]>> {
        let a = accessor.index();
        if accessor.data_type() != DataType::F32 || accessor.dimensions() != Dimensions::Vec3 {
            return Err(self.source.error(format!(
                "{here}: POSITION accessor {a} is {:?} {:?} (only float VEC3 is read)",
                accessor.data_type(),
                accessor.dimensions()
            )));
        }
        let points = self.read_accessor(accessor, here, 12, |b| {
            [0, 4, 8].map(|o| f32::from_le_bytes([b[o], b[o + 1], b[o + 2], b[o + 3]]) as f64)
        })?;
        if let Some((v, bad)) = points.iter().enumerate().find_map(|(v, &p)| non_finite(p).map(|bad| (v, bad))) {
            return Err(self.source.error(format!("{here}: POSITION accessor {a} vertex {v} has coordinate {bad}")));
        }
        Ok(points)
    }

    fn read_indices(&self, accessor: &gltf::Accessor, here: &str) -> Result<Vec<u32>> {
        let size = match (accessor.data_type(), accessor.dimensions()) {
            (DataType::U8, Dimensions::Scalar) => 1,
            (DataType::U16, Dimensions::Scalar) => 2,
            (DataType::U32, Dimensions::Scalar) => 4,
            (t, d) => {
                return Err(self.source.error(format!(
                    "{here}: index accessor {} is {t:?} {d:?} (unsigned scalars needed)",
                    accessor.index()
                )))
            }
        };
        self.read_accessor(accessor, here, size, le_uint)
    }

    /// The elements of an accessor (each `size` little-endian bytes, turned into a `T` by `decode`),
    /// sparse substitutions applied.
    fn read_accessor<T: Clone + Default>(
        &self,
        accessor: &gltf::Accessor,
        here: &str,
        size: usize,
        decode: impl Fn(&[u8]) -> T,
    ) -> Result<Vec<T>> {
        let a = accessor.index();
        let count = accessor.count();
        let err = |what: String| self.source.error(format!("{here}: accessor {a} {what}"));
        let mut out: Vec<T> = match accessor.view() {
            Some(view) => {
                self.view_elements(&view, accessor.offset(), count, size).map_err(err)?.map(&decode).collect()
            }
            None if count <= MAX_VIEWLESS_COUNT => vec![T::default(); count],
            None => return Err(err(format!("has {count} elements and no buffer view (at most {MAX_VIEWLESS_COUNT})"))),
        };
        if let Some(sparse) = accessor.sparse() {
            let n = sparse.count();
            let indices = sparse.indices();
            let index_size = indices.index_type().size();
            let positions: Vec<u32> = self
                .view_elements(&indices.view(), indices.offset(), n, index_size)
                .map_err(|m| err(format!("sparse indices: {m}")))?
                .map(le_uint)
                .collect();
            let values = sparse.values();
            let values = self
                .view_elements(&values.view(), values.offset(), n, size)
                .map_err(|m| err(format!("sparse values: {m}")))?;
            for (&i, value) in positions.iter().zip(values) {
                let slot = out
                    .get_mut(i as usize)
                    .ok_or_else(|| err(format!("sparse index {i} is past its {count} elements")))?;
                *slot = decode(value);
            }
        }
        Ok(out)
    }

    /// `count` elements of `size` bytes from byte `offset` of a buffer view, all bounds checked.
    fn view_elements<'b>(
        &'b self,
        view: &gltf::buffer::View,
        offset: usize,
        count: usize,
        size: usize,
    ) -> std::result::Result<impl Iterator<Item = &'b [u8]> + 'b, String> {
        let (data, stride) = self.view_data(view, offset, count, size)?;
        Ok((0..count).map(move |k| &data[offset + k * stride..offset + k * stride + size]))
    }

    /// The bytes of a buffer view and its stride, checked to hold `count` elements of `size` bytes
    /// from byte `offset`.
    fn view_data(
        &self,
        view: &gltf::buffer::View,
        offset: usize,
        count: usize,
        size: usize,
    ) -> std::result::Result<(&[u8], usize), String> {
        let buffer = &self.buffers[view.buffer().index()];
        let data = view.offset().checked_add(view.length()).and_then(|end| buffer.get(view.offset()..end)).ok_or_else(
            || format!("uses buffer view {}, which runs past its buffer of {} bytes", view.index(), buffer.len()),
        )?;
        let stride = view.stride().unwrap_or(size);
        if stride < size {
            return Err(format!("has stride {stride}, less than its {size}-byte elements"));
        }
        let needed = count
            .checked_sub(1)
            .map_or(Some(0), |last| last.checked_mul(stride).and_then(|b| b.checked_add(size)))
            .and_then(|b| b.checked_add(offset));
        match needed {
            Some(n) if n <= data.len() => {}
            _ => {
                return Err(format!(
                    "has {count} elements of {size} bytes (stride {stride}) from byte {offset}, more than buffer view {} holds ({} bytes)",
                    view.index(),
                    data.len()
                ))
            }
        }
        Ok((data, stride))
    }
}

/// Whether primitives of `mode` are read (triangles, strips and fans; not points or lines).
fn is_triangles(mode: Mode) -> bool {
    matches!(mode, Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan)
}

fn le_uint(bytes: &[u8]) -> u32 {
    bytes.iter().take(4).rev().fold(0, |acc, &b| (acc << 8) | b as u32)
}

#[cfg(test)]
mod tests {
    use super::super::{load_mesh_bytes, Format, LoadOptions};
    use super::*;
    use serde_json::{json, Value};
    use std::path::Path;

    fn base64(data: &[u8]) -> String {
        const ALPHABET: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        let mut out = String::new();
        for chunk in data.chunks(3) {
            let n = chunk.iter().enumerate().fold(0u32, |acc, (i, &b)| acc | (b as u32) << (16 - 8 * i));
            for k in 0..=chunk.len() {
                out.push(ALPHABET[(n >> (18 - 6 * k) & 63) as usize] as char);
            }
        }
        while out.len() % 4 != 0 {
            out.push('=');
        }
        out
    }

    fn floats(values: &[f32]) -> Vec<u8> {
        values.iter().flat_map(|v| v.to_le_bytes()).collect()
    }

    /// A glTF document with one buffer (`data`, embedded as base64) and the given parts.
    fn document(data: &[u8], parts: Value) -> Vec<u8> {
        let mut doc = json!({
            "asset": {"version": "2.0"},
            "buffers": [{"byteLength": data.len(), "uri": format!("data:application/octet-stream;base64,{}", base64(data))}],
        });
        doc.as_object_mut().unwrap().extend(parts.as_object().unwrap().clone());
        serde_json::to_vec(&doc).unwrap()
    }

    fn load(bytes: &[u8]) -> Result<Mesh> {
        load_mesh_bytes(Path::new("scene.gltf"), bytes, Format::Gltf, LoadOptions::default())
    }

    /// A triangle at z = 1 (three float VEC3 at byte 0) and u16 indices 0 1 2 at byte 36.
    fn triangle_buffer() -> Vec<u8> {
        let mut data = floats(&[0., 0., 1., 1., 0., 1., 0., 1., 1.]);
        data.extend([0u8, 0, 1, 0, 2, 0, 0, 0]);
        data
    }

    fn triangle_parts(nodes: Value, scenes: Value) -> Value {
        json!({
            "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
            "accessors": [
                {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
                {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}
            ],
            "materials": [{"name": "red", "pbrMetallicRoughness": {"baseColorFactor": [1.0, 0.0, 0.0, 1.0]}}],
            "meshes": [{"name": "tri", "primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]}],
            "nodes": nodes,
            "scenes": scenes,
            "scene": 0
        })
    }

    #[test]
    fn hierarchy_transforms_compose_and_mirrors_keep_front_sides() {
        let s = std::f32::consts::FRAC_1_SQRT_2;
        let nodes = json!([
            {"name": "root", "translation": [1.0, 2.0, 3.0], "rotation": [0.0, 0.0, s, s], "scale": [2.0, 2.0, 2.0], "children": [1]},
            {"name": "child", "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 5, 1], "mesh": 0, "children": [2]},
            {"name": "mirror", "scale": [1.0, 1.0, -1.0], "mesh": 0}
        ]);
        let m = load(&document(&triangle_buffer(), triangle_parts(nodes, json!([{"nodes": [0]}])))).unwrap();
        assert_eq!(m.objects.iter().map(|o| o.name.as_str()).collect::<Vec<_>>(), ["child", "mirror"]);
        // child: p -> T(1,2,3) Rz(90°) S(2) T(0,0,5) p, with Rz(90°)(x, y, z) = (-y, x, z).
        let child = [DVec3::new(1., 2., 15.), DVec3::new(1., 4., 15.), DVec3::new(-1., 2., 15.)];
        // mirror: the same, after z -> -z.
        let mirror = [DVec3::new(1., 2., 11.), DVec3::new(1., 4., 11.), DVec3::new(-1., 2., 11.)];
        for (t, expected) in [(0, child), (1, mirror)] {
            let corners = m.triangle(t);
            let mut sorted: Vec<DVec3> = corners.to_vec();
            sorted.sort_by(|a, b| a.to_array().partial_cmp(&b.to_array()).unwrap());
            let mut want = expected.to_vec();
            want.sort_by(|a, b| a.to_array().partial_cmp(&b.to_array()).unwrap());
            for (got, want) in sorted.iter().zip(&want) {
                assert!((*got - *want).length() < 1e-5, "triangle {t}: {got} vs {want}");
            }
        }
        // The front (+z in the mesh) stays +z under the child's transform and turns to -z under the mirror.
        let normal = |t: usize| {
            let [a, b, c] = m.triangle(t);
            (b - a).cross(c - a)
        };
        assert!(normal(0).z > 0.0 && normal(1).z < 0.0, "{} {}", normal(0), normal(1));
        assert_eq!(m.materials.len(), 1);
        assert_eq!(m.materials[0].name, "red");
        assert_eq!(m.materials[0].diffuse, Some([1.0, 0.0, 0.0]));
        assert_eq!(m.triangle_material, vec![0, 0]);
    }

    #[test]
    fn cycles_and_deep_nesting_are_errors() {
        let cycle = json!([{"children": [1]}, {"children": [2], "mesh": 0}, {"children": [1]}]);
        let err = load(&document(&triangle_buffer(), triangle_parts(cycle, json!([{"nodes": [0]}])))).unwrap_err();
        assert!(err.to_string().contains("node 1 is reached twice (from node 2)"), "{err}");

        let chain: Vec<Value> =
            (0..300).map(|i| if i < 299 { json!({"children": [i + 1]}) } else { json!({"mesh": 0}) }).collect();
        let err = load(&document(&triangle_buffer(), triangle_parts(Value::Array(chain), json!([{"nodes": [0]}]))))
            .unwrap_err();
        assert!(err.to_string().contains("nodes nest deeper than 256 levels (at node 256)"), "{err}");
    }

    #[test]
    fn without_scenes_every_root_node_is_read() {
        let nodes = json!([{"mesh": 0, "translation": [10.0, 0.0, 0.0]}, {"children": [0]}, {"mesh": 0}]);
        let mut parts = triangle_parts(nodes, json!([]));
        parts.as_object_mut().unwrap().remove("scene");
        parts.as_object_mut().unwrap().remove("scenes");
        let m = load(&document(&triangle_buffer(), parts)).unwrap();
        // Roots: node 1 (with child 0, moved by 10 in x) and node 2.
        assert_eq!(m.objects.iter().map(|o| o.name.as_str()).collect::<Vec<_>>(), ["tri", "tri"]);
        assert_eq!(m.bounds().max.x, 11.0);
    }

    #[test]
    fn strips_fans_and_skipped_modes() {
        let square = floats(&[0., 0., 0., 1., 0., 0., 0., 1., 0., 1., 1., 0.]);
        let parts = |mode: u32| {
            json!({
                "bufferViews": [{"buffer": 0, "byteLength": 48}],
                "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"}],
                "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "mode": mode}, {"attributes": {"POSITION": 0}, "mode": 0}]}],
                "nodes": [{"mesh": 0}],
                "scenes": [{"nodes": [0]}]
            })
        };
        // Strip 0 1 2 3 over (0,0) (1,0) (0,1) (1,1): triangles (0 1 2) and (1 3 2), both facing +z.
        let strip = load(&document(&square, parts(5))).unwrap();
        assert_eq!(strip.triangles, vec![[0, 1, 2], [1, 3, 2]]);
        assert!(
            strip.warnings.iter().any(|w| w == "skipped 1 primitive(s) of mode Points (not triangles)"),
            "{:?}",
            strip.warnings
        );
        // Fan 0 1 3 2 would need reordering; the fan 0 1 2 3 gives (1 2 0) and (2 3 0): the second faces -z.
        let fan = load(&document(&square, parts(6))).unwrap();
        assert_eq!(fan.triangles, vec![[1, 2, 0], [2, 3, 0]]);
        assert_eq!(fan.face_count(), 2);
        let err = load(&document(&square, parts(1))).unwrap_err();
        assert!(err.to_string().contains("holds no triangles (skipped 1 primitive(s) of mode Lines"), "{err}");
    }

    #[test]
    fn sparse_accessor_replaces_values() {
        let mut data = floats(&[0., 0., 0., 1., 0., 0., 0., 1., 0.]);
        data.extend([1u8, 0, 0, 0]); // sparse index 1 (u8, padded)
        data.extend(floats(&[3., 0., 0.])); // its new value
        let parts = json!({
            "bufferViews": [{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 1}, {"buffer": 0, "byteOffset": 40, "byteLength": 12}],
            "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                "sparse": {"count": 1, "indices": {"bufferView": 1, "componentType": 5121}, "values": {"bufferView": 2}}}],
            "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
            "nodes": [{"mesh": 0}],
            "scenes": [{"nodes": [0]}]
        });
        let m = load(&document(&data, parts)).unwrap();
        assert_eq!(m.vertices[1], DVec3::new(3.0, 0.0, 0.0));
        assert!((m.area() - 1.5).abs() < 1e-12);
    }

    fn glb(json: &[u8], bin: &[u8]) -> Vec<u8> {
        let pad = |v: &[u8], fill: u8| {
            let mut v = v.to_vec();
            while v.len() % 4 != 0 {
                v.push(fill);
            }
            v
        };
        let (json, bin) = (pad(json, b' '), pad(bin, 0));
        let mut out = b"glTF".to_vec();
        out.extend(2u32.to_le_bytes());
        out.extend(((28 + json.len() + bin.len()) as u32).to_le_bytes());
        out.extend((json.len() as u32).to_le_bytes());
        out.extend(GLB_JSON.to_le_bytes());
        out.extend(json);
        out.extend((bin.len() as u32).to_le_bytes());
        out.extend(GLB_BIN.to_le_bytes());
        out.extend(bin);
        out
    }

    fn glb_triangle() -> Vec<u8> {
        let mut doc: Value =
            serde_json::from_slice(&document(&[], triangle_parts(json!([{"mesh": 0}]), json!([{"nodes": [0]}]))))
                .unwrap();
        doc["buffers"] = json!([{"byteLength": 42}]);
        glb(&serde_json::to_vec(&doc).unwrap(), &triangle_buffer())
    }

    #[test]
    fn glb_reads_its_bin_chunk() {
        let m = load_mesh_bytes(Path::new("scene.glb"), &glb_triangle(), Format::Gltf, LoadOptions::default()).unwrap();
        assert_eq!(m.len(), 1);
        assert_eq!(m.vertices[2], DVec3::new(0.0, 1.0, 1.0));
    }

    #[test]
    fn broken_assets_name_the_element() {
        let with_indices = |indices: [u8; 6]| {
            let mut data = triangle_buffer();
            data[36..42].copy_from_slice(&indices);
            document(&data, triangle_parts(json!([{"mesh": 0}]), json!([{"nodes": [0]}])))
        };
        let with_coordinate = |value: f32| {
            let mut data = triangle_buffer();
            data[16..20].copy_from_slice(&value.to_le_bytes());
            document(&data, triangle_parts(json!([{"mesh": 0}]), json!([{"nodes": [0]}])))
        };
        let overrun = {
            let mut parts = triangle_parts(json!([{"mesh": 0}]), json!([{"nodes": [0]}]));
            parts["accessors"][0]["count"] = json!(4_000_000_000u64);
            document(&triangle_buffer(), parts)
        };
        let external = {
            let mut doc: Value = serde_json::from_slice(&with_indices([0, 0, 1, 0, 2, 0])).unwrap();
            doc["buffers"][0]["uri"] = json!("scene.bin");
            serde_json::to_vec(&doc).unwrap()
        };
        let required = {
            let mut doc: Value = serde_json::from_slice(&with_indices([0, 0, 1, 0, 2, 0])).unwrap();
            doc["extensionsRequired"] = json!(["KHR_draco_mesh_compression"]);
            serde_json::to_vec(&doc).unwrap()
        };
        let mut truncated_glb = glb_triangle();
        truncated_glb.truncate(truncated_glb.len() - 20);
        let mut bad_chunk = glb_triangle();
        bad_chunk[12..16].copy_from_slice(&u32::MAX.to_le_bytes());
        let cases: Vec<(Vec<u8>, &str)> = vec![
            (with_indices([0, 0, 7, 0, 2, 0]), "scene.gltf: mesh 0 primitive 0: triangle 0 uses vertex 7 of 3"),
            (with_coordinate(f32::NAN), "scene.gltf: mesh 0 primitive 0: POSITION accessor 0 vertex 1 has coordinate NaN"),
            (with_coordinate(f32::INFINITY), "scene.gltf: mesh 0 primitive 0: POSITION accessor 0 vertex 1 has coordinate inf"),
            (overrun, "scene.gltf: mesh 0 primitive 0: accessor 0 has 4000000000 elements of 12 bytes (stride 12) from byte 0, more than buffer view 0 holds (36 bytes)"),
            (external, "scene.gltf: buffer 0 is the external file 'scene.bin', not read from memory"),
            (required, "scene.gltf: requires the extension KHR_draco_mesh_compression, which is not supported"),
            (truncated_glb, "scene.gltf: GLB header says"),
            (bad_chunk, "scene.gltf: GLB chunk at byte 12 has length 4294967295"),
            (b"glTF\x02\x00\x00\x00".to_vec(), "scene.gltf: GLB header is cut off"),
            (b"\x00\x01garbage{".to_vec(), "scene.gltf: not valid glTF JSON"),
            (br#"{"asset": {"version": "2.0"}, "nodes": [{"mesh": 3}]}"#.to_vec(), "scene.gltf: invalid glTF"),
            (br#"{"asset": {"version": "2.0"}}"#.to_vec(), "scene.gltf: holds no triangles"),
        ];
        for (bytes, expected) in cases {
            let err = load(&bytes).unwrap_err().to_string();
            assert!(err.starts_with(expected), "{err:?} should start with {expected:?}");
        }
    }

    #[test]
    fn base64_and_percent_decoding() {
        assert_eq!(decode_base64("aGVsbG8=").unwrap(), b"hello");
        assert_eq!(decode_base64("aGVsbG8").unwrap(), b"hello");
        assert_eq!(decode_base64(&base64(&[0, 255, 7, 8])).unwrap(), [0, 255, 7, 8]);
        assert!(decode_base64("a*b").is_none());
        assert_eq!(percent_decode("my%20mesh.bin").unwrap(), "my mesh.bin");
        assert!(percent_decode("%FF.bin").is_none());
        assert!(percent_decode("%4").is_none());
    }
}
