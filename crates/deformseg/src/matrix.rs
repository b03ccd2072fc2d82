//! A dense square matrix of `f64`, row-major, the storage of D_f and D_s.

use rayon::prelude::*;

/// An M × M matrix of `f64`, stored row-major: entry (p, q) at `p * M + q`.
#[derive(Debug, Clone, PartialEq)]
pub struct SquareMatrix {
    size: usize,
    values: Vec<f64>,
}

impl SquareMatrix {
    /// An M × M matrix of zeros, its memory touched by all threads at once (the operating
    /// system maps a large zeroed allocation page by page on first write, which is slow when
    /// done from one thread).
    pub fn zeros(size: usize) -> Self {
        let mut values = vec![0.0; size * size];
        values
            .par_chunks_mut(1 << 18)
            .for_each(|chunk| chunk.fill(0.0));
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

    /// All M² values, row-major, mutable.
    pub fn as_mut_slice(&mut self) -> &mut [f64] {
        &mut self.values
    }

    /// Copies the upper triangle onto the lower one, so that the matrix is exactly symmetric.
    /// Done in square blocks, so that the strided reads stay in cache.
    pub fn mirror_upper(&mut self) {
        const BLOCK: usize = 64;
        let n = self.size;
        for row_block in (0..n).step_by(BLOCK) {
            for column_block in (0..=row_block).step_by(BLOCK) {
                for row in row_block..(row_block + BLOCK).min(n) {
                    for column in column_block..(column_block + BLOCK).min(row) {
                        self.values[row * n + column] = self.values[column * n + row];
                    }
                }
            }
        }
    }
}
