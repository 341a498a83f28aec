//! View-factor matrices as results: dense (every F_ij) or sparse (compressed rows of the entries
//! above a threshold, with what was left out and the estimated error of each row), and how their
//! pairs were computed.

/// A dense view-factor matrix with the patch areas.
#[derive(Clone, Debug)]
pub struct ViewFactorMatrix {
    /// Number of patches.
    pub n: usize,
    /// F_ij in row-major order (row i is from patch i), dimensionless.
    pub values: Vec<f64>,
    /// Patch areas, m².
    pub areas: Vec<f64>,
    /// How the pairs were computed.
    pub stats: MatrixStats,
    /// Estimated error of each row's sum (see [`SparseViewFactors::row_errors`]).
    pub row_errors: Option<Vec<f64>>,
}

/// How the pairs of a matrix were computed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct MatrixStats {
    /// Unordered pairs that cannot see each other (coplanar, or behind each other's planes).
    pub pairs_facing_away: usize,
    /// Pairs in full view of each other.
    pub pairs_unshaded: usize,
    /// Contour integrals evaluated for those (pairs equal up to a translation share one).
    pub distinct_contours: usize,
    /// Gauss product rules evaluated for those, where the pair lies far enough apart for the
    /// tolerance (shared like the contour integrals).
    pub rules: usize,
    /// Pairs clipped by each other's planes or possibly shaded, integrated on their own.
    pub pairs_direct: usize,
}

/// What a matrix is computed to.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct MatrixOptions {
    /// The relative error allowed in each entry F_ij, in (0, 1): each pair in full view gets the
    /// cheapest treatment whose estimated error is below it. The default 1e-9 is as good as exact.
    pub tolerance: f64,
    /// Entries F_ij at or below this, in [0, 1), are left out of a sparse matrix (each row says
    /// how much it lost). 0 keeps every entry that is not 0.
    pub threshold: f64,
}

/// [`MatrixOptions::tolerance`] by default.
pub const DEFAULT_TOLERANCE: f64 = 1e-9;

impl Default for MatrixOptions {
    fn default() -> Self {
        MatrixOptions { tolerance: DEFAULT_TOLERANCE, threshold: 0.0 }
    }
}

impl MatrixOptions {
    /// Err naming the option that is out of range.
    pub fn check(&self) -> crate::Result<()> {
        if !(self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(crate::Error::InvalidParameter(format!(
                "the matrix tolerance is a relative error in (0, 1) (1e-6 is a millionth of each entry), got {}",
                self.tolerance
            )));
        }
        if !(0.0..1.0).contains(&self.threshold) {
            return Err(crate::Error::InvalidParameter(format!(
                "the matrix threshold must lie in [0, 1): a view factor is at most 1, got {}",
                self.threshold
            )));
        }
        Ok(())
    }
}

/// A sparse view-factor matrix in compressed rows (scipy's CSR layout): row i holds the F_ij above
/// the threshold, columns ascending.
#[derive(Clone, Debug)]
pub struct SparseViewFactors {
    /// Number of patches.
    pub n: usize,
    /// Patch areas, m².
    pub areas: Vec<f64>,
    /// Row i's entries are `indices[indptr[i]..indptr[i + 1]]` (columns) and the same range of
    /// `values` (F_ij).
    pub indptr: Vec<usize>,
    pub indices: Vec<u32>,
    pub values: Vec<f64>,
    /// Σ_j F_ij of each row, the entries left out included.
    pub row_sums: Vec<f64>,
    /// Σ of each row's entries left out (at or below the threshold).
    pub dropped: Vec<f64>,
    /// Estimated error of each row's sum, Σ_j |δF_ij|; `None` for the sampling methods, whose error
    /// is statistical or a pixel error and is not estimated pair by pair.
    pub row_errors: Option<Vec<f64>>,
    /// How the pairs were computed.
    pub stats: MatrixStats,
    pub options: MatrixOptions,
}

impl SparseViewFactors {
    /// Columns and values of row i.
    pub fn row(&self, i: usize) -> (&[u32], &[f64]) {
        let r = self.indptr[i]..self.indptr[i + 1];
        (&self.indices[r.clone()], &self.values[r])
    }

    /// F_ij (0 where left out).
    pub fn get(&self, i: usize, j: usize) -> f64 {
        let (cols, vals) = self.row(i);
        cols.binary_search(&(j as u32)).map_or(0.0, |k| vals[k])
    }

    /// Entries stored.
    pub fn nnz(&self) -> usize {
        self.values.len()
    }

    /// Bytes the matrix holds.
    pub fn bytes(&self) -> usize {
        self.values.len() * 12 + self.indptr.len() * 8 + self.n * 40
    }

    /// The dense matrix (entries left out are 0).
    pub fn to_dense(&self) -> ViewFactorMatrix {
        let n = self.n;
        let mut values = vec![0.0; n * n];
        for i in 0..n {
            let (cols, vals) = self.row(i);
            for (&j, &v) in cols.iter().zip(vals) {
                values[i * n + j as usize] = v;
            }
        }
        ViewFactorMatrix {
            n,
            values,
            areas: self.areas.clone(),
            stats: self.stats,
            row_errors: self.row_errors.clone(),
        }
    }

    /// The sparse form of `dense` under `options.threshold`, with its error estimates.
    pub fn from_dense(dense: &ViewFactorMatrix, options: MatrixOptions) -> SparseViewFactors {
        let n = dense.n;
        let mut out = SparseViewFactors {
            n,
            areas: dense.areas.clone(),
            indptr: Vec::with_capacity(n + 1),
            indices: Vec::new(),
            values: Vec::new(),
            row_sums: Vec::with_capacity(n),
            dropped: Vec::with_capacity(n),
            row_errors: dense.row_errors.clone(),
            stats: dense.stats,
            options,
        };
        out.indptr.push(0);
        for i in 0..n {
            let (mut sum, mut dropped) = (0.0, 0.0);
            for (j, &v) in dense.row(i).iter().enumerate() {
                sum += v;
                if v > options.threshold && v != 0.0 {
                    out.indices.push(j as u32);
                    out.values.push(v);
                } else {
                    dropped += v;
                }
            }
            out.row_sums.push(sum);
            out.dropped.push(dropped);
            out.indptr.push(out.values.len());
        }
        out
    }

    /// Groups patches: F_IJ = Σ_{i∈I, j∈J} A_i F_ij / A_I, with `group[i]` the group of patch i
    /// (dense: there are few groups). Entries left out stay out.
    pub fn grouped(&self, group: &[u32], groups: usize) -> ViewFactorMatrix {
        let entries = (0..self.n).flat_map(|i| {
            let (cols, vals) = self.row(i);
            cols.iter().zip(vals).map(move |(&j, &v)| (i, j as usize, v))
        });
        let (values, areas) = group_sums(&self.areas, group, groups, entries);
        ViewFactorMatrix { n: groups, values, areas, stats: self.stats, row_errors: None }
    }

    /// The largest |A_i F_ij − A_j F_ji| / max(A_i F_ij, A_j F_ji) over the stored pairs.
    pub fn reciprocity_error(&self) -> f64 {
        let mut worst: f64 = 0.0;
        for i in 0..self.n {
            let (cols, vals) = self.row(i);
            for (&j, &v) in cols.iter().zip(vals) {
                let j = j as usize;
                if j > i {
                    let (a, b) = (self.areas[i] * v, self.areas[j] * self.get(j, i));
                    if b != 0.0 {
                        worst = worst.max((a - b).abs() / a.max(b));
                    }
                }
            }
        }
        worst
    }
}

impl ViewFactorMatrix {
    /// F_ij.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.values[i * self.n + j]
    }
    /// Row i.
    pub fn row(&self, i: usize) -> &[f64] {
        &self.values[i * self.n..(i + 1) * self.n]
    }
    /// Σ_j F_ij for each row.
    pub fn row_sums(&self) -> Vec<f64> {
        (0..self.n).map(|i| self.row(i).iter().sum()).collect()
    }
    /// The largest |A_i F_ij − A_j F_ji| / max(A_i F_ij, A_j F_ji) over all pairs.
    pub fn reciprocity_error(&self) -> f64 {
        let mut worst: f64 = 0.0;
        for i in 0..self.n {
            for j in i + 1..self.n {
                let a = self.areas[i] * self.get(i, j);
                let b = self.areas[j] * self.get(j, i);
                let m = a.abs().max(b.abs());
                if m > 0.0 {
                    worst = worst.max((a - b).abs() / m);
                }
            }
        }
        worst
    }
    /// Groups patches: F_IJ = Σ_{i∈I, j∈J} A_i F_ij / A_I, with `group[i]` the group of patch i.
    pub fn grouped(&self, group: &[u32], groups: usize) -> ViewFactorMatrix {
        let entries = (0..self.n).flat_map(|i| self.row(i).iter().enumerate().map(move |(j, &v)| (i, j, v)));
        let (values, areas) = group_sums(&self.areas, group, groups, entries);
        ViewFactorMatrix { n: groups, values, areas, stats: self.stats, row_errors: None }
    }
}

/// F_IJ = Σ_{i∈I, j∈J} A_i F_ij / A_I over `entries` (i, j, F_ij), row-major, and the groups'
/// areas.
fn group_sums(
    areas: &[f64],
    group: &[u32],
    groups: usize,
    entries: impl Iterator<Item = (usize, usize, f64)>,
) -> (Vec<f64>, Vec<f64>) {
    let mut area = vec![0.0; groups];
    for (i, a) in areas.iter().enumerate() {
        area[group[i] as usize] += a;
    }
    let mut sum = vec![0.0; groups * groups];
    for (i, j, v) in entries {
        sum[group[i] as usize * groups + group[j] as usize] += areas[i] * v;
    }
    for gi in 0..groups {
        if area[gi] > 0.0 {
            for v in &mut sum[gi * groups..(gi + 1) * groups] {
                *v /= area[gi];
            }
        }
    }
    (sum, area)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dense(n: usize, values: Vec<f64>) -> ViewFactorMatrix {
        ViewFactorMatrix { n, values, areas: vec![1.0; n], stats: MatrixStats::default(), row_errors: None }
    }

    #[test]
    fn sparse_and_dense_agree_and_the_threshold_is_accounted_for() {
        let m = dense(3, vec![0.0, 0.5, 0.01, 0.5, 0.0, 0.3, 0.01, 0.3, 0.0]);
        let s = SparseViewFactors::from_dense(&m, MatrixOptions { threshold: 0.05, ..Default::default() });
        assert_eq!(s.nnz(), 4);
        assert_eq!(s.row(0), (&[1u32][..], &[0.5][..]));
        assert_eq!(s.get(0, 2), 0.0);
        assert_eq!(s.dropped, vec![0.01, 0.0, 0.01]);
        assert!((s.row_sums[2] - 0.31).abs() < 1e-15);
        let all = SparseViewFactors::from_dense(&m, MatrixOptions::default());
        assert_eq!(all.nnz(), 6);
        assert_eq!(all.to_dense().values, m.values);
        assert_eq!(all.grouped(&[0, 0, 1], 2).values, m.grouped(&[0, 0, 1], 2).values);
    }

    #[test]
    fn options_out_of_range_are_refused_by_name() {
        for tolerance in [0.0, 1.0, -1e-3, f64::NAN] {
            let e = MatrixOptions { tolerance, ..Default::default() }.check().unwrap_err().to_string();
            assert!(e.contains("tolerance"), "{e}");
        }
        for threshold in [1.0, 1.5, -0.1] {
            let e = MatrixOptions { threshold, ..Default::default() }.check().unwrap_err().to_string();
            assert!(e.contains("threshold"), "{e}");
        }
        MatrixOptions { tolerance: 0.5, threshold: 0.0 }.check().unwrap();
    }
}
