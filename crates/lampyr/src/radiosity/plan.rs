//! The memory plan: what storing the form factors of a system takes, estimated from a sample of
//! rows before anything is computed, and the sizes as the user reads them.

use rayon::prelude::*;

use super::{rows, System};

/// What storing the form factors takes, estimated before they are computed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plan {
    /// Rows (shooting elements).
    pub rows: usize,
    /// Mean entries per row, measured on a sample of rows.
    pub mean_entries: f64,
    /// Bytes of the stored form factors (8 per entry: a u32 index and an f32 factor).
    pub bytes: u64,
    /// Hemicubes to render (one per patch side, one per lamp triangle).
    pub hemicubes: usize,
}

/// Estimates the memory the stored form factors of `system` take, from up to 64 rows spread over
/// the elements (computed and thrown away).
pub fn plan(system: &System) -> Plan {
    let rows: Vec<usize> = (0..system.element_count()).filter(|&e| system.active[e]).collect();
    let step = (rows.len() / 64).max(1);
    let sample: Vec<usize> = rows.iter().copied().step_by(step).take(64).collect();
    let entries: usize = sample.par_iter().map_init(rows::Renderer::default, |r, &e| r.row(system, e).len()).sum();
    let mean = if sample.is_empty() { 0.0 } else { entries as f64 / sample.len() as f64 };
    let hemicubes = rows.iter().map(|&e| (system.sample_start[e / 2 + 1] - system.sample_start[e / 2]) as usize).sum();
    Plan {
        rows: rows.len(),
        mean_entries: mean,
        bytes: (mean * rows.len() as f64 * 8.0) as u64 + 24 * rows.len() as u64,
        hemicubes,
    }
}

pub(super) fn gib(bytes: u64) -> f64 {
    bytes as f64 / (1u64 << 30) as f64
}

/// "12.3 MiB", "2.34 GiB".
pub fn byte_size(bytes: u64) -> String {
    if bytes >= 1 << 30 {
        format!("{:.2} GiB", gib(bytes))
    } else {
        format!("{:.1} MiB", bytes as f64 / (1u64 << 20) as f64)
    }
}
