//! The form factors of each shooting element to every element it sees, from hemicubes at the
//! shooter, stored sparse (a u32 element index and an f32 factor per entry).

use rayon::prelude::*;

use super::System;
use crate::formfactor::{Hemicube, Weighting};
use crate::study::Observer;
use crate::{Error, Result};

/// Renders the rows of single elements; keeps its hemicubes and buffers between calls (one per
/// thread).
#[derive(Default)]
pub(crate) struct Renderer {
    cubes: Vec<Hemicube>,
    sums: Vec<f64>,
    touched: Vec<u32>,
}

impl Renderer {
    fn cube(&mut self, resolution: usize) -> usize {
        match self.cubes.iter().position(|c| c.resolution() == resolution.max(2).next_multiple_of(2)) {
            Some(k) => k,
            None => {
                self.cubes.push(Hemicube::new(resolution, Weighting::DeltaFormFactor));
                self.cubes.len() - 1
            }
        }
    }

    /// The row of element `e`: (element, F_e→element) sorted by element, factors summed over the
    /// hemicubes of its patch, weighted by their share of its area.
    pub fn row(&mut self, system: &System, e: usize) -> Vec<(u32, f32)> {
        let p = e / 2;
        let back = e % 2 == 1;
        let n = system.element_count();
        if self.sums.len() < n {
            self.sums.resize(n, 0.0);
        }
        let k = self.cube(system.resolution_of(p));
        let samples = &system.samples[system.sample_start[p] as usize..system.sample_start[p + 1] as usize];
        let Renderer { cubes, sums, touched } = self;
        let cube = &mut cubes[k];
        for &(point, normal, weight) in samples {
            let normal = if back { -normal } else { normal };
            cube.sided_factors(&system.scene, point, normal, &mut |t, front, w| {
                let target = 2 * system.triangle_patch[t as usize] as usize + usize::from(!front);
                let s = &mut sums[target];
                if *s == 0.0 {
                    touched.push(target as u32);
                }
                *s += weight * w;
            });
        }
        touched.sort_unstable();
        let row = touched.iter().map(|&f| (f, std::mem::take(&mut sums[f as usize]) as f32)).collect();
        touched.clear();
        row
    }
}

/// The stored rows of every shooting element.
pub struct Rows {
    /// Start of each element's entries (one more than elements).
    offsets: Vec<u64>,
    entries: Vec<(u32, f32)>,
    /// Hemicubes rendered.
    pub hemicubes: usize,
}

impl Rows {
    /// Computes the rows of every active element of `system` in parallel; `observer` sees the stage
    /// "form factors" with one unit per row.
    pub fn compute(system: &System, observer: &dyn Observer) -> Result<Rows> {
        let n = system.element_count();
        let active: Vec<usize> = (0..n).filter(|&e| system.active[e]).collect();
        observer.stage("form factors", active.len() as u64);
        let mut offsets = vec![0u64; n + 1];
        let mut entries: Vec<(u32, f32)> = Vec::new();
        let mut hemicubes = 0;
        let mut filled = 0; // elements whose offsets are set
        for chunk in active.chunks(1024) {
            if observer.cancelled() {
                return Err(Error::Cancelled);
            }
            let rows: Vec<Vec<(u32, f32)>> = chunk
                .par_iter()
                .map_init(Renderer::default, |r, &e| {
                    let row = r.row(system, e);
                    observer.advance(1);
                    row
                })
                .collect();
            for (&e, row) in chunk.iter().zip(rows) {
                while filled <= e {
                    offsets[filled] = entries.len() as u64;
                    filled += 1;
                }
                entries.extend_from_slice(&row);
                let p = e / 2;
                hemicubes += (system.sample_start[p + 1] - system.sample_start[p]) as usize;
            }
        }
        while filled <= n {
            offsets[filled] = entries.len() as u64;
            filled += 1;
        }
        entries.shrink_to_fit();
        Ok(Rows { offsets, entries, hemicubes })
    }

    /// The entries of element `e`'s row.
    pub fn row(&self, e: usize) -> &[(u32, f32)] {
        &self.entries[self.offsets[e] as usize..self.offsets[e + 1] as usize]
    }

    /// Bytes taken.
    pub fn bytes(&self) -> u64 {
        (self.entries.len() * 8 + self.offsets.len() * 8) as u64
    }

    /// Entries in all.
    pub fn len(&self) -> usize {
        self.entries.len()
    }
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}
