//! A dense square matrix of `f64`, row-major, the storage of D_f and D_s.

/// An M × M matrix of `f64`, stored row-major: entry (p, q) at `p * M + q`.
#[derive(Debug, Clone, PartialEq)]
pub struct SquareMatrix {
    size: usize,
    values: Vec<f64>,
}

impl SquareMatrix {
    /// An M × M matrix of zeros. The allocation is zeroed by the allocator (a fresh mapping of
    /// zero pages for a large one), not written here: the callers then write every entry in
    /// parallel, so the pages are first touched by all threads at once, and a second pass of
    /// zeros (10 % of perf's samples of the Face2 D_f benchmark) is saved.
    ///
    /// A large one is backed by huge pages where the system allows it
    /// ([`super::huge_pages`]), before anything touches it.
    pub fn zeros(size: usize) -> Self {
        let mut values = vec![0.0; size * size];
        super::huge_pages::advise_huge_pages(&mut values);
        Self { size, values }
    }

    /// Builds a matrix from M² row-major values.
    ///
    /// # Panics
    /// If `values.len()` is not `size * size`.
    pub fn from_row_major(size: usize, values: Vec<f64>) -> Self {
        assert_eq!(values.len(), size * size, "values must hold size² entries");
        Self { size, values }
    }

    /// M, the number of rows (and columns).
    pub fn size(&self) -> usize {
        self.size
    }

    /// Entry (row, column).
    #[inline]
    pub fn get(&self, row: usize, column: usize) -> f64 {
        self.values[row * self.size + column]
    }

    /// Sets entry (row, column).
    #[inline]
    pub fn set(&mut self, row: usize, column: usize, value: f64) {
        self.values[row * self.size + column] = value;
    }

    /// One row as a slice of M values.
    pub fn row(&self, row: usize) -> &[f64] {
        &self.values[row * self.size..(row + 1) * self.size]
    }

    /// All M² values, row-major.
    pub fn as_slice(&self) -> &[f64] {
        &self.values
    }

    /// The largest entry (0 for an empty matrix).
    pub fn max(&self) -> f64 {
        self.values.iter().copied().fold(0.0, f64::max)
    }

    /// All M² values, row-major, taken out of the matrix.
    pub fn into_row_major(self) -> Vec<f64> {
        self.values
    }

    /// All M² values, row-major, mutable.
    pub fn as_mut_slice(&mut self) -> &mut [f64] {
        &mut self.values
    }

    /// Copies the upper triangle onto the lower one, so that the matrix is exactly symmetric.
    /// (The dense D_f and D_s are [`super::symmetric::SymmetricMatrix`], which builds its
    /// full square itself; this is for matrices written whole, such as tests'.)
    pub fn mirror_upper(&mut self) {
        let n = self.size;
        for row in 1..n {
            for column in 0..row {
                self.values[row * n + column] = self.values[column * n + row];
            }
        }
    }
}
