//! NumPy's array files: `.npy` (format 1.0, little-endian, C order) and `.npz` (a zip of `.npy`
//! files, stored), as `numpy.load` and `scipy.sparse.load_npz` read them.

use std::io::{Seek, Write};

/// One array's values.
pub enum Values<'a> {
    F64(&'a [f64]),
    I32(&'a [i32]),
    I64(&'a [i64]),
    /// Unicode strings, written as fixed-width UTF-32 (`<U` + the longest length).
    Text(&'a [String]),
    /// One byte string, a 0-d array (`|S` + its length): scipy's `format` entry.
    Bytes(&'a str),
}

/// A named array of a given shape (empty: a 0-d array).
pub struct Array<'a> {
    pub name: &'a str,
    pub shape: Vec<usize>,
    pub values: Values<'a>,
}

impl Array<'_> {
    fn descr(&self) -> String {
        match &self.values {
            Values::F64(_) => "<f8".into(),
            Values::I32(_) => "<i4".into(),
            Values::I64(_) => "<i8".into(),
            Values::Text(t) => format!("<U{}", t.iter().map(|s| s.chars().count()).max().unwrap_or(0).max(1)),
            Values::Bytes(b) => format!("|S{}", b.len().max(1)),
        }
    }

    /// The .npy header: magic, version, length and the dictionary padded to a multiple of 64.
    fn header(&self) -> Vec<u8> {
        let shape = match self.shape.as_slice() {
            [] => "()".to_string(),
            [n] => format!("({n},)"),
            s => format!("({})", s.iter().map(|v| v.to_string()).collect::<Vec<_>>().join(", ")),
        };
        let mut dict = format!("{{'descr': '{}', 'fortran_order': False, 'shape': {shape}, }}", self.descr());
        while (10 + dict.len() + 1) % 64 != 0 {
            dict.push(' ');
        }
        dict.push('\n');
        let mut out = b"\x93NUMPY\x01\x00".to_vec();
        out.extend_from_slice(&(dict.len() as u16).to_le_bytes());
        out.extend_from_slice(dict.as_bytes());
        out
    }

    /// Writes the whole .npy file.
    pub fn write(&self, w: &mut impl Write) -> std::io::Result<()> {
        w.write_all(&self.header())?;
        match &self.values {
            Values::F64(v) => v.iter().try_for_each(|x| w.write_all(&x.to_le_bytes())),
            Values::I32(v) => v.iter().try_for_each(|x| w.write_all(&x.to_le_bytes())),
            Values::I64(v) => v.iter().try_for_each(|x| w.write_all(&x.to_le_bytes())),
            Values::Text(t) => {
                let width = t.iter().map(|s| s.chars().count()).max().unwrap_or(0).max(1);
                for s in t.iter() {
                    let mut n = 0;
                    for c in s.chars() {
                        w.write_all(&(c as u32).to_le_bytes())?;
                        n += 1;
                    }
                    for _ in n..width {
                        w.write_all(&0u32.to_le_bytes())?;
                    }
                }
                Ok(())
            }
            Values::Bytes(b) => w.write_all(if b.is_empty() { b"\0" } else { b.as_bytes() }),
        }
    }
}

/// The header of a 2-D f64 array of `rows` × `cols` whose rows the caller writes after it.
pub fn f64_matrix_header(rows: usize, cols: usize) -> Vec<u8> {
    Array { name: "", shape: vec![rows, cols], values: Values::F64(&[]) }.header()
}

/// Writes `arrays` into `w` as an .npz file (each `NAME.npy`, stored, zip64 where large).
pub fn write_npz(w: impl Write + Seek, arrays: &[Array<'_>]) -> std::io::Result<()> {
    let mut zip = zip::ZipWriter::new(w);
    let options =
        zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored).large_file(true);
    for a in arrays {
        zip.start_file(format!("{}.npy", a.name), options).map_err(std::io::Error::other)?;
        a.write(&mut zip)?;
    }
    zip.finish().map_err(std::io::Error::other)?.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn headers_are_padded_to_64_bytes_and_describe_the_array() {
        let a = Array { name: "x", shape: vec![2, 3], values: Values::F64(&[0.0; 6]) };
        let h = a.header();
        assert_eq!(h.len() % 64, 0);
        let text = String::from_utf8_lossy(&h[10..]);
        assert!(text.contains("'descr': '<f8'") && text.contains("'shape': (2, 3)"), "{text}");
        let s = Array { name: "format", shape: vec![], values: Values::Bytes("csr") };
        assert!(String::from_utf8_lossy(&s.header()).contains("'descr': '|S3', 'fortran_order': False, 'shape': ()"));
        let names = ["wall".to_string(), "µ".to_string()];
        let t = Array { name: "n", shape: vec![2], values: Values::Text(&names) };
        let mut out = Vec::new();
        t.write(&mut out).unwrap();
        assert_eq!(out.len(), t.header().len() + 2 * 4 * 4);
    }
}
