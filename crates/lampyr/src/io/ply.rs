//! Stanford PLY reader: ASCII, binary little endian and binary big endian.
//!
//! Read: the `vertex` element's `x`, `y`, `z` (any numeric type) and the `face` element's
//! `vertex_indices` (or `vertex_index`) list, with any count and index types; each polygon stays one
//! face. Every other element and property, list properties included, is skipped. Faces may come
//! before vertices. The optional face properties `object` and `material` with `comment object <i>
//! <name>` and `comment material <i> <r> <g> <b>|- <name>` header lines (written by
//! [`crate::io::save_mesh`]) give objects and materials back.

use super::bytes::Cursor;
use super::{non_finite, Source};
use crate::geometry::DVec3;
use crate::mesh::NO_MATERIAL;
use crate::{Mesh, MeshBuilder, Result};

/// A PLY numeric type.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(name: &str) -> Option<Scalar> {
        Some(match name {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }
    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }
}

#[derive(Debug)]
struct Property {
    name: String,
    /// `Some(count type)` for a list property.
    list: Option<Scalar>,
    value: Scalar,
}

#[derive(Debug)]
struct Element {
    name: String,
    count: u64,
    properties: Vec<Property>,
}

impl Element {
    /// Fewest bytes one binary item of this element takes (lists empty).
    fn min_binary_size(&self) -> u64 {
        self.properties.iter().map(|p| p.list.unwrap_or(p.value).size() as u64).sum()
    }
    fn scalar(&self, name: &str) -> Option<usize> {
        self.properties.iter().position(|p| p.name == name && p.list.is_none())
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Encoding {
    Ascii,
    Binary { big_endian: bool },
}

struct Header {
    encoding: Encoding,
    elements: Vec<Element>,
    /// `comment object <i> <name>` names.
    objects: Vec<String>,
    /// `comment material <i> <r> <g> <b>|- <name>` entries.
    materials: Vec<(String, Option<[f32; 3]>)>,
    /// Byte offset of the body, and the line it starts on.
    body: usize,
    body_line: usize,
    warnings: Vec<String>,
}

fn parse_header(source: &Source, bytes: &[u8]) -> Result<Header> {
    if !(bytes.starts_with(b"ply\n") || bytes.starts_with(b"ply\r\n")) {
        return Err(source.error("not a PLY file (it does not start with a 'ply' line)"));
    }
    let mut header = Header {
        encoding: Encoding::Ascii,
        elements: Vec::new(),
        objects: Vec::new(),
        materials: Vec::new(),
        body: 0,
        body_line: 0,
        warnings: Vec::new(),
    };
    let mut format_seen = false;
    let mut pos = 0;
    let mut line_no = 0;
    loop {
        let Some(len) = bytes[pos..].iter().position(|&b| b == b'\n') else {
            return Err(source.error("the header has no 'end_header' line"));
        };
        line_no += 1;
        let raw = &bytes[pos..pos + len];
        pos += len + 1;
        if raw.iter().any(|&b| b < 0x20 && b != b'\t' && b != b'\r') {
            return Err(source.error_at_line(line_no, "binary data in the header"));
        }
        let text = String::from_utf8_lossy(raw);
        let line = text.trim();
        let mut words = line.split_whitespace();
        let keyword = words.next().unwrap_or("");
        let bad = |what: &str| source.error_at_line(line_no, format!("malformed {what} line '{line}'"));
        match keyword {
            "ply" if line_no == 1 => {}
            "format" => {
                header.encoding = match words.next() {
                    Some("ascii") => Encoding::Ascii,
                    Some("binary_little_endian") => Encoding::Binary { big_endian: false },
                    Some("binary_big_endian") => Encoding::Binary { big_endian: true },
                    _ => return Err(bad("format")),
                };
                format_seen = true;
            }
            "element" => {
                let (Some(name), Some(count), None) = (words.next(), words.next(), words.next()) else {
                    return Err(bad("element"));
                };
                let count = count.parse::<u64>().map_err(|_| bad("element"))?;
                header.elements.push(Element { name: name.to_string(), count, properties: Vec::new() });
            }
            "property" => {
                let element = header
                    .elements
                    .last_mut()
                    .ok_or_else(|| source.error_at_line(line_no, "property before any element"))?;
                let words: Vec<&str> = words.collect();
                let property = match words.as_slice() {
                    ["list", count, value, name] => Property {
                        name: name.to_string(),
                        list: Some(Scalar::parse(count).ok_or_else(|| bad("property"))?),
                        value: Scalar::parse(value).ok_or_else(|| bad("property"))?,
                    },
                    [value, name] => Property {
                        name: name.to_string(),
                        list: None,
                        value: Scalar::parse(value).ok_or_else(|| bad("property"))?,
                    },
                    _ => return Err(bad("property")),
                };
                element.properties.push(property);
            }
            "comment" => parse_comment(line, &mut header),
            "obj_info" | "" => {}
            "end_header" => break,
            _ => header.warnings.push(format!("line {line_no}: ignored the unknown header line '{line}'")),
        }
    }
    if !format_seen {
        return Err(source.error("the header has no 'format' line"));
    }
    header.body = pos;
    header.body_line = line_no + 1;
    Ok(header)
}

/// Reads the `comment object` and `comment material` lines of the writer; other comments are ignored.
fn parse_comment(line: &str, header: &mut Header) {
    // The header line is trimmed: an empty name leaves no trailing space.
    let words: Vec<&str> = line.splitn(3, ' ').collect();
    let Some(rest) = words.get(2) else { return };
    let (index, rest) = rest.split_once(' ').unwrap_or((rest, ""));
    match words[1] {
        "object" if index.parse() == Ok(header.objects.len()) => header.objects.push(rest.to_string()),
        "material" if index.parse() == Ok(header.materials.len()) => {
            let entry = if rest == "-" || rest.starts_with("- ") {
                (rest.get(2..).unwrap_or("").to_string(), None)
            } else {
                let p: Vec<&str> = rest.splitn(4, ' ').collect();
                let rgb: Vec<f32> =
                    p.iter().take(3).filter_map(|t| t.parse().ok()).filter(|c: &f32| c.is_finite()).collect();
                let &[r, g, b] = rgb.as_slice() else { return };
                (p.get(3).unwrap_or(&"").to_string(), Some([r, g, b]))
            };
            header.materials.push(entry);
        }
        _ => {}
    }
}

/// Reads numbers from the body, in either encoding, and says where it is for messages.
enum Values<'a> {
    Ascii { bytes: &'a [u8], pos: usize, line: usize },
    Binary(Cursor<'a>),
}

impl Values<'_> {
    fn at(&self, source: &Source, what: String) -> crate::Error {
        self.at_byte(source, what, self.offset())
    }

    /// An error at the current line (ASCII) or at byte `offset` (binary: where the element or value
    /// at fault starts, as [`Values::offset`] gave it before reading).
    fn at_byte(&self, source: &Source, what: String, offset: usize) -> crate::Error {
        match self {
            Values::Ascii { line, .. } => source.error_at_line(*line, what),
            Values::Binary(_) => source.error(format!("{what} (byte {offset})")),
        }
    }

    /// Byte offset of the next read.
    fn offset(&self) -> usize {
        match self {
            Values::Ascii { pos, .. } => *pos,
            Values::Binary(c) => c.pos(),
        }
    }

    fn remaining(&self) -> usize {
        match self {
            Values::Ascii { bytes, pos, .. } => bytes.len().saturating_sub(*pos),
            Values::Binary(c) => c.remaining(),
        }
    }

    /// Fewest bytes a value of type `t` takes.
    fn min_size(&self, t: Scalar) -> u64 {
        match self {
            Values::Ascii { .. } => 1,
            Values::Binary(_) => t.size() as u64,
        }
    }

    fn read(&mut self, source: &Source, t: Scalar) -> Result<f64> {
        match self {
            Values::Binary(c) => {
                let at = c.pos();
                let v = match t {
                    Scalar::I8 => c.i8().map(f64::from),
                    Scalar::U8 => c.u8().map(f64::from),
                    Scalar::I16 => c.i16().map(f64::from),
                    Scalar::U16 => c.u16().map(f64::from),
                    Scalar::I32 => c.i32().map(f64::from),
                    Scalar::U32 => c.u32().map(f64::from),
                    Scalar::F32 => c.f32().map(f64::from),
                    Scalar::F64 => c.f64(),
                };
                v.ok_or_else(|| source.error(format!("the body ends at byte {at}, in the middle of an element")))
            }
            Values::Ascii { bytes, pos, line } => {
                while let Some(&b) = bytes.get(*pos) {
                    if !b.is_ascii_whitespace() {
                        break;
                    }
                    if b == b'\n' {
                        *line += 1;
                    }
                    *pos += 1;
                }
                let start = *pos;
                while bytes.get(*pos).is_some_and(|b| !b.is_ascii_whitespace()) {
                    *pos += 1;
                }
                if start == *pos {
                    return Err(source.error_at_line(*line, "the body ends in the middle of an element"));
                }
                let token = std::str::from_utf8(&bytes[start..*pos]).unwrap_or("?");
                let value: f64 =
                    token.parse().map_err(|_| source.error_at_line(*line, format!("'{token}' is not a number")))?;
                let integer = !matches!(t, Scalar::F32 | Scalar::F64);
                if integer && value.fract() != 0.0 {
                    return Err(source.error_at_line(*line, format!("'{token}' is not an integer")));
                }
                Ok(value)
            }
        }
    }
}

/// Reads a PLY file.
pub(crate) fn read(source: &Source, bytes: &[u8]) -> Result<Mesh> {
    let header = parse_header(source, bytes)?;
    let mut values = match header.encoding {
        Encoding::Ascii => Values::Ascii { bytes, pos: header.body, line: header.body_line },
        Encoding::Binary { big_endian } => Values::Binary(Cursor::with_order(bytes, header.body, big_endian)),
    };
    let vertex_count = header.elements.iter().find(|e| e.name == "vertex").map_or(0, |e| e.count);
    if vertex_count > u32::MAX as u64 {
        return Err(source.error(format!("element 'vertex' says {vertex_count} vertices (at most 2^32 - 1)")));
    }
    let mut vertices: Vec<DVec3> = Vec::new();
    let mut corners: Vec<u32> = Vec::new();
    // Per face: end of its corners, object and material (indices into the header's lists).
    let mut faces: Vec<(usize, u32, u32)> = Vec::new();
    let mut row: Vec<f64> = Vec::new();
    for element in &header.elements {
        if element.properties.is_empty() || element.count == 0 {
            continue;
        }
        // Each item takes at least one byte per value (ASCII) or its fixed-size values (binary).
        let min = match header.encoding {
            Encoding::Ascii => element.properties.len() as u64,
            Encoding::Binary { .. } => element.min_binary_size(),
        };
        let remaining = values.remaining() as u64;
        if element.count.saturating_mul(min) > remaining {
            return Err(values.at(
                source,
                format!(
                    "element '{}' says {} items but only {remaining} bytes remain (at least {} needed)",
                    element.name,
                    element.count,
                    element.count.saturating_mul(min)
                ),
            ));
        }
        let count = element.count as usize;
        match element.name.as_str() {
            "vertex" => {
                let axes = ["x", "y", "z"].map(|a| element.scalar(a));
                let [Some(x), Some(y), Some(z)] = axes else {
                    return Err(source.error("element 'vertex' lacks one of the scalar properties x, y, z"));
                };
                vertices.reserve(count);
                for v in 0..count {
                    let start = values.offset();
                    read_row(source, &mut values, element, &mut row, |_, _| Ok(()))?;
                    let p = [row[x], row[y], row[z]];
                    if let Some(bad) = non_finite(p) {
                        return Err(values.at_byte(source, format!("vertex {v} has coordinate {bad}"), start));
                    }
                    vertices.push(DVec3::from_array(p));
                }
            }
            "face" => {
                let list = element
                    .properties
                    .iter()
                    .position(|p| p.list.is_some() && (p.name == "vertex_indices" || p.name == "vertex_index"))
                    .ok_or_else(|| source.error("element 'face' has no vertex_indices list"))?;
                let object = element.scalar("object");
                let material = element.scalar("material");
                faces.reserve(count);
                for f in 0..count {
                    let start = values.offset();
                    read_row(source, &mut values, element, &mut row, |p, index| {
                        if p != list {
                            return Ok(());
                        }
                        // A float index that is NaN or not whole is as wrong as one out of range.
                        if index.is_nan() || index < 0.0 || index >= vertex_count as f64 || index.fract() != 0.0 {
                            return Err(format!("face {f} uses vertex {index} of {vertex_count}"));
                        }
                        corners.push(index as u32);
                        Ok(())
                    })?;
                    let first = faces.last().map_or(0, |l| l.0);
                    if corners.len() - first < 3 {
                        return Err(values.at_byte(
                            source,
                            format!("face {f} has {} corners (at least 3 needed)", corners.len() - first),
                            start,
                        ));
                    }
                    let object = match object.map(|o| row[o]) {
                        None => 0,
                        Some(o) if o >= 0.0 && (o as usize) < header.objects.len() => o as u32,
                        Some(o) => {
                            return Err(values.at_byte(
                                source,
                                format!("face {f} names object {o} of {}", header.objects.len()),
                                start,
                            ))
                        }
                    };
                    let material = match material.map(|m| row[m]) {
                        None => NO_MATERIAL,
                        Some(m) if m < 0.0 => NO_MATERIAL,
                        Some(m) if (m as usize) < header.materials.len() => m as u32,
                        Some(m) => {
                            return Err(values.at_byte(
                                source,
                                format!("face {f} names material {m} of {}", header.materials.len()),
                                start,
                            ))
                        }
                    };
                    faces.push((corners.len(), object, material));
                }
            }
            _ => {
                for _ in 0..count {
                    read_row(source, &mut values, element, &mut row, |_, _| Ok(()))?;
                }
            }
        }
    }
    if (vertices.len() as u64) < vertex_count {
        return Err(source.error(format!("only {} of {vertex_count} vertices were read", vertices.len())));
    }

    // Build the mesh.
    let mut builder = MeshBuilder::new(source.stem());
    for w in &header.warnings {
        builder.warn(w.clone());
    }
    builder.reserve_vertices(vertices.len());
    for &v in &vertices {
        builder.add_vertex(v);
    }
    let objects: Vec<u32> = header.objects.iter().map(|name| builder.begin_object(name.clone())).collect();
    let materials: Vec<u32> = header.materials.iter().map(|(n, d)| builder.add_material(n.clone(), *d)).collect();
    let mut current_object = u32::MAX;
    let mut start = 0;
    for (f, &(end, object, material)) in faces.iter().enumerate() {
        if !objects.is_empty() && object != current_object {
            current_object = object;
            builder.set_object(objects[object as usize]);
        }
        let material = if material == NO_MATERIAL { NO_MATERIAL } else { materials[material as usize] };
        builder.add_polygon(&corners[start..end], material).map_err(|e| source.error(format!("face {f}: {e}")))?;
        start = end;
    }
    Ok(builder.finish())
}

/// Reads one item of `element` into `row` (one value per property: the scalar, or a list's count),
/// handing every list entry to `list_entry(property, value)`.
fn read_row(
    source: &Source,
    values: &mut Values,
    element: &Element,
    row: &mut Vec<f64>,
    mut list_entry: impl FnMut(usize, f64) -> std::result::Result<(), String>,
) -> Result<()> {
    row.clear();
    for (p, property) in element.properties.iter().enumerate() {
        let Some(count_type) = property.list else {
            row.push(values.read(source, property.value)?);
            continue;
        };
        let at = values.offset();
        let n = values.read(source, count_type)?;
        if n.is_nan() || n.fract() != 0.0 {
            let what = format!("list '{}' says {n} entries, not a whole number", property.name);
            return Err(values.at_byte(source, what, at));
        }
        if n < 0.0 || (n as u64).saturating_mul(values.min_size(property.value)) > values.remaining() as u64 {
            let what = format!("list '{}' says {n} entries, more than the bytes that remain", property.name);
            return Err(values.at_byte(source, what, at));
        }
        for _ in 0..n as u64 {
            let at = values.offset();
            let v = values.read(source, property.value)?;
            list_entry(p, v).map_err(|m| values.at_byte(source, m, at))?;
        }
        row.push(n);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::{load_mesh_bytes, Format, LoadOptions};
    use super::*;
    use std::path::Path;

    fn load(bytes: &[u8]) -> Result<Mesh> {
        load_mesh_bytes(Path::new("scan.ply"), bytes, Format::Ply, LoadOptions::default())
    }

    const ASCII_SQUARE: &str = "ply\nformat ascii 1.0\ncomment a square\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty list uchar float extra\nelement edge 1\nproperty int a\nproperty int b\nelement face 1\nproperty uchar flags\nproperty list uchar int vertex_indices\nend_header\n0 0 0 2 7 7\n1 0 0 0\n1 1 0 1 3\n0 1 0 0\n0 1\n9 4 0 1 2 3\n";

    #[test]
    fn ascii_skips_other_elements_and_list_properties() {
        let m = load(ASCII_SQUARE.as_bytes()).unwrap();
        assert_eq!(m.vertices.len(), 4);
        assert_eq!(m.vertices[2], DVec3::new(1.0, 1.0, 0.0));
        assert_eq!(m.triangle_face, vec![0, 0]);
        assert!((m.area() - 1.0).abs() < 1e-15);
    }

    /// The square in binary: vertices as doubles after a u16 list, faces with u16 counts and u8
    /// indices, in the given byte order, with `faces` in the header. Also gives the header's length.
    fn binary_square(big_endian: bool, faces: u64) -> (Vec<u8>, usize) {
        let order = if big_endian { "binary_big_endian" } else { "binary_little_endian" };
        let mut out = format!("ply\r\nformat {order} 1.0\r\nelement vertex 4\r\nproperty list ushort short junk\r\nproperty double x\r\nproperty double y\r\nproperty double z\r\nelement face {faces}\r\nproperty list ushort uchar vertex_index\r\nend_header\r\n").into_bytes();
        let header = out.len();
        let put16 = |out: &mut Vec<u8>, v: u16| out.extend(if big_endian { v.to_be_bytes() } else { v.to_le_bytes() });
        for (x, y) in [(0.0f64, 0.0f64), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
            put16(&mut out, 1);
            put16(&mut out, 0xBEEF);
            for c in [x, y, 0.0] {
                out.extend(if big_endian { c.to_be_bytes() } else { c.to_le_bytes() });
            }
        }
        put16(&mut out, 4);
        out.extend([0u8, 1, 2, 3]);
        (out, header)
    }

    #[test]
    fn binary_both_byte_orders() {
        for big_endian in [false, true] {
            let m = load(&binary_square(big_endian, 1).0).unwrap();
            assert_eq!(m.vertices[1], DVec3::X, "big endian: {big_endian}");
            assert_eq!(m.face_count(), 1);
            assert!((m.area() - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn broken_files_name_the_element() {
        let ascii = |body: &str| {
            format!("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n{body}").into_bytes()
        };
        let (square, header) = binary_square(false, 1);
        let faces_at = header + 4 * 28;
        let mut long_list = square.clone();
        long_list[faces_at..faces_at + 2].copy_from_slice(&60000u16.to_le_bytes());
        let mut bad_index = square.clone();
        bad_index[faces_at + 4] = 4;
        let truncated = format!("scan.ply: the body ends at byte {}, in the middle of an element", header + 104);
        let short = format!(
            "scan.ply: element 'vertex' says 4 items but only 48 bytes remain (at least 104 needed) (byte {header})"
        );
        let cases: Vec<(Vec<u8>, String)> = vec![
            (ascii("0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"), "scan.ply:13: face 0 uses vertex 3 of 3".into()),
            (ascii("0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n"), "scan.ply:11: vertex 1 has coordinate NaN".into()),
            (ascii("0 0 0\n1 0 0\n0 1 0\n3 0 1\n"), "scan.ply:14: the body ends in the middle of an element".into()),
            (ascii("0 0 0\n1 0 0\n0 1 0\n2 0 1\n"), "scan.ply:13: face 0 has 2 corners".into()),
            (ascii("0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n"), "scan.ply:13: '1.5' is not an integer".into()),
            (ascii("0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"), "scan.ply:13: face 0 uses vertex -1 of 3".into()),
            (binary_square(false, 4_000_000_000).0, "scan.ply: element 'face' says 4000000000 items but only 6 bytes remain (at least 8000000000 needed) (byte".into()),
            (long_list, format!("scan.ply: list 'vertex_index' says 60000 entries, more than the bytes that remain (byte {faces_at})")),
            (bad_index, format!("scan.ply: face 0 uses vertex 4 of 4 (byte {})", faces_at + 4)),
            (square[..header + 106].to_vec(), truncated),
            (square[..header + 48].to_vec(), short),
            (b"ply\nformat ascii 1.0\nelement vertex 3\n".to_vec(), "scan.ply: the header has no 'end_header' line".into()),
            (b"ply\nformat ascii 1.0\nelement vertex x\nend_header\n".to_vec(), "scan.ply:3: malformed element line".into()),
            (b"ply\nformat ascii 1.0\nproperty float x\nend_header\n".to_vec(), "scan.ply:3: property before any element".into()),
            (b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n".to_vec(), "scan.ply:4: malformed property".into()),
            (b"ply\nelement vertex 0\nend_header\n".to_vec(), "scan.ply: the header has no 'format' line".into()),
            (b"ply\nformat ascii 1.0\nelement vertex 0\nend_header\n".to_vec(), "scan.ply: holds no triangles".into()),
            (b"\x89PNG\r\n\x1a\n garbage".to_vec(), "scan.ply: not a PLY file".into()),
            (b"ply\n\x00\x01\x02\n".to_vec(), "scan.ply:2: binary data in the header".into()),
        ];
        for (bytes, expected) in cases {
            let err = load(&bytes).unwrap_err().to_string();
            assert!(err.starts_with(&expected), "{err:?} should start with {expected:?}");
        }
    }

    #[test]
    fn unknown_header_lines_are_warnings() {
        let text = ASCII_SQUARE.replace("comment a square", "Created by an old exporter");
        let m = load(text.as_bytes()).unwrap();
        assert_eq!(m.warnings, ["line 3: ignored the unknown header line 'Created by an old exporter'"]);
    }

    #[test]
    fn objects_and_materials_from_comments() {
        let text = "ply\nformat ascii 1.0\ncomment object 0 lamp shade\ncomment object 1 base\ncomment material 0 0.5 0.25 1 white paint\ncomment material 1 - bare\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 3\nproperty list uchar int vertex_indices\nproperty uint object\nproperty int material\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2 0 0\n3 0 2 3 1 -1\n3 0 1 3 0 1\n";
        let m = load(text.as_bytes()).unwrap();
        assert_eq!(m.objects.iter().map(|o| o.name.as_str()).collect::<Vec<_>>(), ["lamp shade", "base"]);
        assert_eq!(m.triangle_object, vec![0, 1, 0]);
        assert_eq!(m.materials[0].name, "white paint");
        assert_eq!(m.materials[0].diffuse, Some([0.5, 0.25, 1.0]));
        assert_eq!(m.materials[1].diffuse, None);
        assert_eq!(m.triangle_material, vec![0, NO_MATERIAL, 1]);
    }
}
