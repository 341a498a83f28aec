//! The form factors of each shooting element to every element it sees, from hemicubes at the
//! shooter, stored sparse (a u32 element index and an f32 factor per entry).

use rayon::prelude::*;

use super::System;
use crate::device::Device;
use crate::formfactor::{Hemicube, Weighting};
use crate::progress::Progress;
use crate::{Error, Result};

/// The factors of one row being summed per element: the sums, and the elements touched.
#[derive(Default)]
struct RowSums {
    sums: Vec<f64>,
    touched: Vec<u32>,
}

impl RowSums {
    /// Adds `weight × factor` to the element of `system` that is the `front` (or back) side of
    /// triangle `t`'s patch.
    #[inline]
    fn add(&mut self, system: &System, t: u32, front: bool, weighted: f64) {
        if self.sums.len() < system.element_count() {
            self.sums.resize(system.element_count(), 0.0);
        }
        let target = 2 * system.triangle_patch[t as usize] as usize + usize::from(!front);
        let s = &mut self.sums[target];
        if *s == 0.0 {
            self.touched.push(target as u32);
        }
        *s += weighted;
    }

    /// The row summed so far, (element, factor) sorted by element; the sums are left at zero.
    fn take(&mut self) -> Vec<(u32, f32)> {
        self.touched.sort_unstable();
        let row = self.touched.iter().map(|&f| (f, std::mem::take(&mut self.sums[f as usize]) as f32)).collect();
        self.touched.clear();
        row
    }
}

/// Renders the rows of single elements; keeps its hemicubes and buffers between calls (one per
/// thread).
#[derive(Default)]
pub(crate) struct Renderer {
    cubes: Vec<Hemicube>,
    sums: RowSums,
}

impl Renderer {
    fn cube(&mut self, resolution: usize) -> usize {
        match self.cubes.iter().position(|c| c.resolution() == resolution) {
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
        let k = self.cube(system.resolution_of(p));
        let Renderer { cubes, sums } = self;
        let cube = &mut cubes[k];
        for &(point, normal, weight) in system.samples_of(p) {
            let normal = if back { -normal } else { normal };
            cube.sided_factors(&system.scene, point, normal, &mut |t, front, w| sums.add(system, t, front, weight * w));
        }
        sums.take()
    }
}

/// The rows as they are computed, in element order.
struct RowsBuilder {
    offsets: Vec<u64>,
    entries: Vec<(u32, f32)>,
    /// Elements whose offsets are set.
    filled: usize,
    hemicubes: usize,
}

impl RowsBuilder {
    fn new(elements: usize) -> RowsBuilder {
        RowsBuilder { offsets: vec![0; elements + 1], entries: Vec::new(), filled: 0, hemicubes: 0 }
    }

    /// The row of element `e`, after those of every element before it.
    fn push(&mut self, e: usize, row: &[(u32, f32)]) {
        while self.filled <= e {
            self.offsets[self.filled] = self.entries.len() as u64;
            self.filled += 1;
        }
        self.entries.extend_from_slice(row);
    }

    /// Sets the offsets of the elements left (which have no rows) and trims.
    fn finish(mut self, device: Device) -> Rows {
        while self.filled < self.offsets.len() {
            self.offsets[self.filled] = self.entries.len() as u64;
            self.filled += 1;
        }
        self.entries.shrink_to_fit();
        Rows { offsets: self.offsets, entries: self.entries, hemicubes: self.hemicubes, device }
    }
}

/// The stored rows of every shooting element.
pub struct Rows {
    /// Start of each element's entries (one more than elements).
    offsets: Vec<u64>,
    entries: Vec<(u32, f32)>,
    /// Hemicubes rendered.
    pub hemicubes: usize,
    /// Where they were rendered.
    pub device: Device,
}

impl Rows {
    /// Computes the rows of every active element of `system` in parallel, on `device`; `progress`
    /// sees the stage "form factors" with one unit per row, and a note where the GPU was asked for
    /// and the CPU does the work instead (no GPU support in the build, or no adapter).
    pub fn compute(system: &System, device: Device, progress: &dyn Progress) -> Result<Rows> {
        let n = system.element_count();
        let active: Vec<usize> = (0..n).filter(|&e| system.active[e]).collect();
        if device == Device::Gpu {
            match gpu_rows::open() {
                Ok(gpu) => {
                    progress.note(&format!("radiosity: form factors on the GPU, {}", gpu_rows::describe(gpu)));
                    progress.stage("form factors", active.len() as u64);
                    // A device that cannot take the scene, or fails on the way, hands the work to the CPU.
                    match gpu_rows::compute(gpu, system, &active, progress) {
                        Err(Error::Device(e)) => {
                            progress.note(&format!("radiosity: {e}; the form factors are computed on the CPU"))
                        }
                        done => return done,
                    }
                }
                Err(e) => progress.note(&format!("radiosity: {e}; the form factors are computed on the CPU")),
            }
        }
        progress.stage("form factors", active.len() as u64);
        let mut rows = RowsBuilder::new(n);
        for chunk in active.chunks(1024) {
            if progress.cancelled() {
                return Err(Error::Cancelled);
            }
            let computed: Vec<Vec<(u32, f32)>> = chunk
                .par_iter()
                .map_init(Renderer::default, |r, &e| {
                    let row = r.row(system, e);
                    progress.advance(1);
                    row
                })
                .collect();
            for (&e, row) in chunk.iter().zip(computed) {
                rows.push(e, &row);
                rows.hemicubes += system.samples_of(e / 2).len();
            }
        }
        Ok(rows.finish(Device::Cpu))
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

/// The rows on the graphics card: the hemicubes of a chunk of elements in batches, the element's
/// row summed on the host from the factors each of its hemicubes reports.
#[cfg(feature = "gpu")]
mod gpu_rows {
    use super::{RowSums, Rows, RowsBuilder, System};
    use crate::formfactor::Weighting;
    use crate::geometry::DVec3;
    use crate::gpu::{Gpu, Projector, Solid};
    use crate::progress::Progress;
    use crate::{Error, Result};

    pub fn open() -> Result<&'static Gpu> {
        Gpu::shared()
    }

    pub fn describe(gpu: &Gpu) -> String {
        gpu.description()
    }

    pub fn compute(gpu: &Gpu, system: &System, active: &[usize], progress: &dyn Progress) -> Result<Rows> {
        let mut resolutions: Vec<usize> = active.iter().map(|&e| system.resolution_of(e / 2)).collect();
        resolutions.sort_unstable();
        resolutions.dedup();
        let mut projectors = resolutions
            .iter()
            .map(|&resolution| {
                let solid = Solid::Hemicube { resolution, weighting: Weighting::DeltaFormFactor };
                Projector::new(gpu, &system.scene, solid, true).map(|p| (resolution, p))
            })
            .collect::<Result<Vec<_>>>()?;
        let mut rows = RowsBuilder::new(system.element_count());
        let mut sums = RowSums::default();
        // Chunks small enough for the progress bar and Ctrl-C to answer between them (seconds on a
        // graphics card, tens of seconds on a software rasteriser), large enough to fill the batches.
        for chunk in active.chunks(512) {
            if progress.cancelled() {
                return Err(Error::Cancelled);
            }
            let mut computed: Vec<Vec<(u32, f32)>> = vec![Vec::new(); chunk.len()];
            for (resolution, projector) in &mut projectors {
                // The hemicubes of this chunk's elements at this resolution, an element's together.
                let mut points: Vec<(DVec3, DVec3)> = Vec::new();
                let mut owner: Vec<(usize, f64)> = Vec::new(); // (slot in the chunk, weight)
                for (slot, &e) in chunk.iter().enumerate() {
                    let p = e / 2;
                    if system.resolution_of(p) != *resolution {
                        continue;
                    }
                    let back = e % 2 == 1;
                    for &(point, normal, weight) in system.samples_of(p) {
                        points.push((point, if back { -normal } else { normal }));
                        owner.push((slot, weight));
                    }
                }
                rows.hemicubes += points.len();
                // The factors come point by point, so an element's row is done when the next begins.
                let mut current: Option<usize> = None;
                projector.factors(&points, &mut |k, t, front, w| {
                    let (slot, weight) = owner[k];
                    if current != Some(slot) {
                        if let Some(done) = current.replace(slot) {
                            computed[done] = sums.take();
                        }
                    }
                    sums.add(system, t, front, weight * w);
                })?;
                if let Some(done) = current {
                    computed[done] = sums.take();
                }
            }
            for (&e, row) in chunk.iter().zip(computed) {
                rows.push(e, &row);
                progress.advance(1);
            }
        }
        Ok(rows.finish(crate::device::Device::Gpu))
    }
}

/// Without the `gpu` feature: the reason there is no GPU.
#[cfg(not(feature = "gpu"))]
mod gpu_rows {
    use super::{Rows, System};
    use crate::progress::Progress;
    use crate::Result;

    pub enum Never {}

    pub fn open() -> Result<&'static Never> {
        Err(crate::device::no_gpu_support())
    }

    pub fn describe(gpu: &Never) -> String {
        match *gpu {}
    }

    pub fn compute(gpu: &Never, _: &System, _: &[usize], _: &dyn Progress) -> Result<Rows> {
        match *gpu {}
    }
}
