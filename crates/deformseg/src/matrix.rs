//! A dense square matrix of `f64`, row-major, the storage of D_f and D_s.

/// An M × M matrix of `f64`, stored row-major: entry (p, q) at `p * M + q`.
#[derive(Debug, Clone, PartialEq)]
pub struct SquareMatrix {
    size: usize,
    values: Vec<f64>,
}

impl SquareMatrix {
    /// An M × M matrix of zeros.
    pub fn zeros(size: usize) -> Self {
        Self {
            size,
            values: vec![0.0; size * size],
        }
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

    /// Copies the upper triangle onto the lower one, so that the matrix is exactly symmetric.
    pub fn mirror_upper(&mut self) {
        for row in 0..self.size {
            for column in 0..row {
                self.values[row * self.size + column] = self.values[column * self.size + row];
            }
        }
    }
}
