//! A dense square matrix of `f64`, row-major, the storage of D_f and D_s.

use rayon::prelude::*;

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
    /// Row blocks of the lower triangle in parallel, each in square blocks so that the strided
    /// reads stay in cache.
    pub fn mirror_upper(&mut self) {
        const BLOCK: usize = 64;
        let n = self.size;
        let shared = LowerWrites(self.values.as_mut_ptr());
        (0..n.div_ceil(BLOCK)).into_par_iter().for_each(|block| {
            let row_block = block * BLOCK;
            for column_block in (0..=row_block).step_by(BLOCK) {
                for row in row_block..(row_block + BLOCK).min(n) {
                    for column in column_block..(column_block + BLOCK).min(row) {
                        // SAFETY: `column < row < n`, so both offsets lie inside the n × n
                        // values. Every task reads only entries above the diagonal
                        // (column, row) and writes only entries below it (row, column) in
                        // its own rows, so no entry is written by two tasks or read while
                        // written; `self` is borrowed mutably for the whole call.
                        unsafe {
                            let value = shared.read(column * n + row);
                            shared.write(row * n + column, value);
                        }
                    }
                }
            }
        });
    }
}

/// The values of a matrix being mirrored, shared by the tasks of
/// [`SquareMatrix::mirror_upper`], which read above the diagonal and write below it.
#[derive(Clone, Copy)]
struct LowerWrites(*mut f64);

// SAFETY: the pointer is only used by `mirror_upper`, whose tasks touch disjoint entries
// (see there) while the matrix is mutably borrowed.
unsafe impl Send for LowerWrites {}
unsafe impl Sync for LowerWrites {}

impl LowerWrites {
    /// # Safety
    /// `offset` is inside the matrix and no task writes it concurrently.
    unsafe fn read(self, offset: usize) -> f64 {
        unsafe { *self.0.add(offset) }
    }

    /// # Safety
    /// `offset` is inside the matrix and no other task reads or writes it concurrently.
    unsafe fn write(self, offset: usize, value: f64) {
        unsafe { *self.0.add(offset) = value }
    }
}
