//! A symmetric M × M matrix kept as its upper triangle, in row blocks: D_f and D_s as the
//! paper's path computes them.
//!
//! Everything the method asks of D_f and D_s is a pair p ≤ q: Algorithm 1's windows, the
//! merge's unions, ρ from D_s(0, M − 1), eq. (3)'s recurrence. Writing the lower triangle
//! too (a strided copy of every entry) took 45 % of D_s's time and 30 % of D_f's at Face2's
//! size, so it is written only when someone asks for the full matrix
//! ([`SymmetricMatrix::into_square`], [`SymmetricMatrix::to_square`]): the npz file, the
//! Python arrays, the kernel's Gram matrix.
//!
//! Nor is the lower triangle stored. The rows are cut into blocks of [`BLOCK`] (D_f's tile
//! side, [`crate::dissimilarity::frame::TILE`]); block b, rows [bT, (b + 1)T), keeps the
//! columns [bT, M) of each of its rows, row-major with rows M − bT apart. So every tile of
//! D_f on or above the diagonal is a set of runs of its rows that a writer fills on its own
//! (`TileRows`, `SymmetricMatrix::from_tiles`), D_s can be written over D_f in place
//! ([`crate::dissimilarity::within_segment::within_segment_in_place`]), and each row from
//! its diagonal on is one slice ([`SymmetricMatrix::upper_row`]). That is M(M + T)/2
//! entries instead of M²: 58 % of them at Face2's 1,472 frames, 51 % at 10,000, so the
//! dense path fits about 1.4 times the frames in the same memory, and the kernel faults in
//! that much less before D_f is written. What lies left of the diagonal inside a block (a
//! diagonal tile's lower half) is not part of the matrix: D_f writes zeros there (so does
//! [`SymmetricMatrix::zeros`]); nothing reads it.

use std::mem::MaybeUninit;

use rayon::prelude::*;

use crate::dissimilarity::matrix::SquareMatrix;

/// Rows per block of the storage: D_f's tile side, so that each tile lies in one block.
pub const BLOCK: usize = crate::dissimilarity::frame::TILE;

/// An M × M symmetric matrix of `f64` of which only the entries (p, q) with q ≥ p are kept,
/// in row blocks of [`BLOCK`] (the module's doc).
///
/// ```
/// use deformseg::dissimilarity::{matrix::SquareMatrix, symmetric::SymmetricMatrix};
/// let full = SquareMatrix::from_row_major(2, vec![0.0, 3.0, -1.0, 0.0]);
/// let symmetric = SymmetricMatrix::from_upper(full);
/// assert_eq!((symmetric.get(0, 1), symmetric.get(1, 0)), (3.0, 3.0));
/// assert_eq!(symmetric.into_square().as_slice(), &[0.0, 3.0, 3.0, 0.0]);
/// ```
#[derive(Debug, Clone)]
pub struct SymmetricMatrix {
    /// M.
    size: usize,
    /// The row blocks one after another ([`stored_entries`] values); block b's row p holds
    /// columns [bT, M), entry (p, q) at [`SymmetricMatrix::offset`].
    values: Vec<f64>,
}

/// Entries stored for an M × M matrix: M(M + T)/2 for M a multiple of T = [`BLOCK`], at
/// most M² (what [`crate::params::ValidParams::dense_bytes`] counts).
///
/// ```
/// use deformseg::dissimilarity::symmetric::stored_entries;
/// assert_eq!(stored_entries(3), 9); // one block: the whole square
/// assert_eq!(stored_entries(512), 256 * 512 + 256 * 256);
/// ```
pub fn stored_entries(size: usize) -> usize {
    match size.div_ceil(BLOCK) {
        0 => 0,
        blocks => {
            let first = (blocks - 1) * BLOCK;
            block_offset(size, blocks - 1) + (size - first) * (size - first)
        }
    }
}

/// Where block `block` (not past the last) of an M × M matrix begins: the entries of the
/// full blocks before it, Σ_{c < block} T (M − cT) = T·block·M − T²·block(block − 1)/2.
#[inline]
fn block_offset(size: usize, block: usize) -> usize {
    BLOCK * block * size - BLOCK * BLOCK * block * block.saturating_sub(1) / 2
}

impl SymmetricMatrix {
    /// An M × M matrix of zeros. The allocation is zeroed by the allocator (a fresh mapping of
    /// zero pages for a large one), not written here: the callers then write every entry in
    /// parallel, so the pages are first touched by all threads at once. A large one is backed
    /// by huge pages where the system allows it ([`super::huge_pages`]), before anything
    /// touches it.
    pub fn zeros(size: usize) -> Self {
        let mut values = vec![0.0; stored_entries(size)];
        super::huge_pages::advise_huge_pages(&mut values);
        Self { size, values }
    }

    /// The symmetric matrix whose upper triangle (diagonal included) is that of `square`;
    /// the lower triangle of `square` is ignored.
    pub fn from_upper(square: SquareMatrix) -> Self {
        let mut matrix = Self::zeros(square.size());
        for (p, origin, row) in matrix.rows_mut() {
            row.copy_from_slice(&square.row(p)[origin..]);
        }
        matrix
    }

    /// M, the number of rows (and columns).
    pub fn size(&self) -> usize {
        self.size
    }

    /// Where entry (p, q), q ≥ p, is stored.
    #[inline]
    fn offset(&self, p: usize, q: usize) -> usize {
        let block = p / BLOCK;
        let first = block * BLOCK;
        block_offset(self.size, block) + (p - first) * (self.size - first) + (q - first)
    }

    /// Entry (p, q), which is entry (q, p).
    #[inline]
    pub fn get(&self, p: usize, q: usize) -> f64 {
        let (p, q) = if p <= q { (p, q) } else { (q, p) };
        self.values[self.offset(p, q)]
    }

    /// Row p from the diagonal on: entries (p, p), (p, p + 1), …, (p, M − 1).
    pub fn upper_row(&self, p: usize) -> &[f64] {
        let start = self.offset(p, p);
        &self.values[start..start + self.size - p]
    }

    /// The largest entry (0 for an empty matrix).
    pub fn max(&self) -> f64 {
        (0..self.size())
            .flat_map(|p| self.upper_row(p).iter().copied())
            .fold(0.0, f64::max)
    }

    /// The full matrix, each entry (p, q) and (q, p) from the stored (p, q), q ≥ p; rows in
    /// parallel. The square is allocated beside the stored triangle, which is then freed.
    pub fn into_square(self) -> SquareMatrix {
        let size = self.size;
        let mut square = SquareMatrix::zeros(size);
        if size == 0 {
            return square;
        }
        square
            .as_mut_slice()
            .par_chunks_mut(size)
            .enumerate()
            .for_each(|(p, row)| {
                for (q, value) in row[..p].iter_mut().enumerate() {
                    *value = self.values[self.offset(q, p)];
                }
                row[p..].copy_from_slice(self.upper_row(p));
            });
        square
    }

    /// A full copy of the matrix ([`Self::into_square`] without consuming it).
    pub fn to_square(&self) -> SquareMatrix {
        self.clone().into_square()
    }

    /// The M × M matrix whose stored entries `fill` writes, tile by tile ([`TileRows`] of
    /// uninitialised values), without zeroing them first: where glibc hands back memory it
    /// had (a benchmark's loop, a program that segments one sequence after another), zeroing
    /// was one `memset` of the whole matrix on one thread before any tile was computed; where
    /// it maps fresh memory (a one-off run) the kernel zeroes each page at its first write,
    /// as before. Backed by huge pages where the system allows ([`super::huge_pages`]).
    ///
    /// # Safety
    /// `fill` must write every entry of every tile it is given before it returns. (If it
    /// panics, nothing is read: the storage is freed unread.)
    pub(crate) unsafe fn from_tiles(
        size: usize,
        fill: impl FnOnce(Vec<TileRows<'_, MaybeUninit<f64>>>),
    ) -> Self {
        let entries = stored_entries(size);
        let mut values: Vec<f64> = Vec::with_capacity(entries);
        let storage = &mut values.spare_capacity_mut()[..entries];
        super::huge_pages::advise_huge_pages(storage);
        fill(tiles(size, storage));
        // SAFETY: the capacity is at least `entries`; the tiles cover each of the first
        // `entries` values exactly once (`tiles_cover_every_stored_entry_once`), and the
        // caller's contract is that `fill` wrote every entry of every tile.
        unsafe { values.set_len(entries) };
        Self { size, values }
    }

    /// Every row for writers: (p, the first column stored, the row's values from that column
    /// to M − 1). The first column is that of p's block, at most p.
    pub(crate) fn rows_mut(&mut self) -> Vec<(usize, usize, &mut [f64])> {
        let mut rows = Vec::with_capacity(self.size);
        let size = self.size;
        for (block, (values, stride)) in row_blocks(size, &mut self.values).into_iter().enumerate()
        {
            let first = block * BLOCK;
            for (r, row) in values.chunks_mut(stride).enumerate() {
                rows.push((first + r, first, row));
            }
        }
        rows
    }
}

/// One tile on or above the diagonal, for a writer: `(i, j, rows)` for blocks j ≥ i, where
/// `rows[a]` is row iT + a's columns [jT, min((j + 1)T, M)).
pub(crate) type TileRows<'a, T> = (usize, usize, Vec<&'a mut [T]>);

/// The row blocks of an M × M matrix's storage `values` ([`stored_entries`] of them), for
/// writers: block b's values (its rows, each holding columns [bT, M)) and its row stride
/// M − bT.
fn row_blocks<T>(size: usize, values: &mut [T]) -> Vec<(&mut [T], usize)> {
    let mut blocks = Vec::with_capacity(size.div_ceil(BLOCK));
    let mut rest = values;
    for first in (0..size).step_by(BLOCK) {
        let stride = size - first;
        let (block, after) = rest.split_at_mut((size - first).min(BLOCK) * stride);
        blocks.push((block, stride));
        rest = after;
    }
    blocks
}

/// The tiles on and above the diagonal of an M × M matrix's storage `values`, row block by
/// row block, each block's rows cut at the columns' block boundaries.
fn tiles<T>(size: usize, values: &mut [T]) -> Vec<TileRows<'_, T>> {
    let blocks = size.div_ceil(BLOCK);
    let mut tiles: Vec<TileRows<'_, T>> = Vec::with_capacity(blocks * (blocks + 1) / 2);
    for (i, (values, stride)) in row_blocks(size, values).into_iter().enumerate() {
        let first = tiles.len();
        tiles.extend((i..blocks).map(|j| (i, j, Vec::with_capacity(BLOCK))));
        for row in values.chunks_mut(stride) {
            let mut rest = row;
            for (_, j, rows) in &mut tiles[first..] {
                let width = (size - *j * BLOCK).min(BLOCK);
                let (piece, after) = std::mem::take(&mut rest).split_at_mut(width);
                rows.push(piece);
                rest = after;
            }
        }
    }
    tiles
}

/// Equal when the upper triangles are equal (what lies below the diagonal in the storage is
/// not part of the matrix).
impl PartialEq for SymmetricMatrix {
    fn eq(&self, other: &Self) -> bool {
        self.size() == other.size()
            && (0..self.size()).all(|p| self.upper_row(p) == other.upper_row(p))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entries_below_the_diagonal_are_read_from_above_it() {
        let square = SquareMatrix::from_row_major(3, vec![0., 1., 2., 9., 0., 4., 9., 9., 0.]);
        let symmetric = SymmetricMatrix::from_upper(square);
        for p in 0..3 {
            for q in 0..3 {
                assert_eq!(symmetric.get(p, q), symmetric.get(q, p));
            }
        }
        assert_eq!(symmetric.max(), 4.0);
        assert_eq!(
            symmetric.to_square().as_slice(),
            &[0., 1., 2., 1., 0., 4., 2., 4., 0.]
        );
    }

    #[test]
    fn every_entry_reads_back_across_blocks() {
        for size in [0, 1, 255, 256, 257, 600] {
            let mut square = SquareMatrix::zeros(size);
            for p in 0..size {
                for q in 0..size {
                    square.set(p, q, (p.min(q) * 1000 + p.max(q)) as f64);
                }
            }
            let symmetric = SymmetricMatrix::from_upper(square.clone());
            for p in 0..size {
                assert_eq!(
                    symmetric.upper_row(p),
                    &square.row(p)[p..],
                    "row {p} of {size}"
                );
            }
            assert_eq!(symmetric.into_square(), square, "{size}");
        }
        assert!(stored_entries(1472) * 100 < 59 * 1472 * 1472);
    }

    #[test]
    fn tiles_cover_every_stored_entry_once() {
        for size in [0, 1, 255, 256, 257, 600] {
            let mut written = 0;
            let fill = |tiles: Vec<TileRows<'_, MaybeUninit<f64>>>| {
                for (i, j, rows) in tiles {
                    assert!(j >= i && rows.len() == BLOCK.min(size - i * BLOCK));
                    for (a, row) in rows.into_iter().enumerate() {
                        assert_eq!(row.len(), BLOCK.min(size - j * BLOCK));
                        for (b, value) in row.iter_mut().enumerate() {
                            let (p, q) = (i * BLOCK + a, j * BLOCK + b);
                            value.write((p * 1000 + q) as f64 + 1.0);
                            written += 1;
                        }
                    }
                }
            };
            // SAFETY: `fill` writes every entry of every tile.
            let matrix = unsafe { SymmetricMatrix::from_tiles(size, fill) };
            assert_eq!(written, stored_entries(size), "{size}");
            for p in 0..size {
                for (offset, &value) in matrix.upper_row(p).iter().enumerate() {
                    assert_eq!(value, (p * 1000 + p + offset) as f64 + 1.0, "({p}, {size})");
                }
            }
        }
    }

    #[test]
    fn matrices_that_differ_only_below_the_diagonal_are_equal() {
        let a = SquareMatrix::from_row_major(2, vec![0., 1., 5., 0.]);
        let b = SquareMatrix::from_row_major(2, vec![0., 1., 7., 0.]);
        assert_eq!(
            SymmetricMatrix::from_upper(a),
            SymmetricMatrix::from_upper(b)
        );
        let c = SquareMatrix::from_row_major(2, vec![0., 2., 5., 0.]);
        assert_ne!(SymmetricMatrix::from_upper(c), SymmetricMatrix::zeros(2));
    }
}
