//! Point form factors by sampling methods: the common interface ([`PointFormFactor`]); the
//! methods are made by [`super::methods::point_method`].

use crate::geometry::DVec3;
use crate::Scene;

/// Parameters of the sampling point methods.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointMethodParams {
    /// Hemicube / cubic-tetrahedron resolution: pixels along the full top-face edge (hemicube)
    /// or along each face edge (cubic tetrahedron).
    pub resolution: usize,
    /// Rays per point for the hemisphere method.
    pub samples: usize,
    /// Seed of the hemisphere method's sample sequence.
    pub seed: u64,
}

impl Default for PointMethodParams {
    fn default() -> Self {
        PointMethodParams { resolution: 256, samples: 16384, seed: 0 }
    }
}

/// A method that gives the form factors from a differential area to every triangle of a scene.
///
/// Implementations keep their buffers between calls; make one per thread.
pub trait PointFormFactor: Send {
    /// Calls `sink(triangle, factor)` with the point form factor from the differential area at
    /// `point` with unit `normal` to each triangle of `scene` that is seen from its front side
    /// (F_{dA→j}, dimensionless), every triangle of the scene occluding. A triangle may be
    /// reported more than once; the factors add up. Triangles seen from the back are not reported.
    fn point_factors(&mut self, scene: &Scene, point: DVec3, normal: DVec3, sink: &mut dyn FnMut(u32, f64));
}

/// Sums factors per triangle and hands each total on once, in the order first met.
#[derive(Clone, Debug, Default)]
pub(crate) struct FactorAccumulator {
    factors: Vec<f64>,
    touched: Vec<u32>,
}

impl FactorAccumulator {
    /// Makes room for `triangles` triangles (all totals zero).
    pub fn prepare(&mut self, triangles: usize) {
        if self.factors.len() < triangles {
            self.factors.resize(triangles, 0.0);
        }
    }
    /// Adds `factor` (> 0) to triangle `id`.
    #[inline]
    pub fn add(&mut self, id: u32, factor: f64) {
        let f = &mut self.factors[id as usize];
        if *f == 0.0 {
            self.touched.push(id);
        }
        *f += factor;
    }
    /// Calls `sink(triangle, total)` for every triangle with a total, then zeroes them all.
    pub fn drain(&mut self, sink: &mut dyn FnMut(u32, f64)) {
        for &id in &self.touched {
            let f = std::mem::take(&mut self.factors[id as usize]);
            sink(id, f);
        }
        self.touched.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accumulator_reports_each_triangle_once_and_resets() {
        let mut acc = FactorAccumulator::default();
        acc.prepare(4);
        acc.add(2, 0.25);
        acc.add(0, 0.5);
        acc.add(2, 0.125);
        let mut out = Vec::new();
        acc.drain(&mut |t, f| out.push((t, f)));
        assert_eq!(out, vec![(2, 0.375), (0, 0.5)]);
        out.clear();
        acc.drain(&mut |t, f| out.push((t, f)));
        assert!(out.is_empty());
    }
}
