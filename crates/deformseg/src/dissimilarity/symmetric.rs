//! A symmetric M × M matrix kept as its upper triangle: D_f and D_s as the paper's path
//! computes them.
//!
//! Everything the method asks of D_f and D_s is a pair p ≤ q: Algorithm 1's windows, the
//! merge's unions, ρ from D_s(0, M − 1), eq. (3)'s recurrence. Writing the lower triangle
//! too (a strided copy of every entry) took 45 % of D_s's time and 30 % of D_f's at Face2's
//! size, so it is written only when someone asks for the full matrix
//! ([`SymmetricMatrix::into_square`], [`SymmetricMatrix::to_square`]): the npz file, the
//! Python arrays, the kernel's Gram matrix.
//!
//! The storage is still M × M, row-major, so that tiles of D_f are written by the GEMM
//! straight into their rows, and so that D_s can be written over D_f in place
//! ([`crate::dissimilarity::within_segment::within_segment_in_place`]). What lies below
//! the diagonal is not part of the matrix: zeros as allocated, or what a diagonal tile left
//! there; nothing reads it.

use crate::dissimilarity::matrix::SquareMatrix;

/// An M × M symmetric matrix of `f64` of which only the entries (p, q) with q ≥ p are kept.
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
    /// Row-major M × M storage; entries below the diagonal are not part of the matrix.
    storage: SquareMatrix,
}

impl SymmetricMatrix {
    /// An M × M matrix of zeros ([`SquareMatrix::zeros`]: nothing is written).
    pub fn zeros(size: usize) -> Self {
        Self {
            storage: SquareMatrix::zeros(size),
        }
    }

    /// The symmetric matrix whose upper triangle (diagonal included) is that of `square`;
    /// the lower triangle of `square` is ignored.
    pub fn from_upper(square: SquareMatrix) -> Self {
        Self { storage: square }
    }

    /// M, the number of rows (and columns).
    pub fn size(&self) -> usize {
        self.storage.size()
    }

    /// Entry (p, q), which is entry (q, p).
    #[inline]
    pub fn get(&self, p: usize, q: usize) -> f64 {
        if p <= q {
            self.storage.get(p, q)
        } else {
            self.storage.get(q, p)
        }
    }

    /// Row p from the diagonal on: entries (p, p), (p, p + 1), …, (p, M − 1).
    pub fn upper_row(&self, p: usize) -> &[f64] {
        &self.storage.row(p)[p..]
    }

    /// The largest entry (0 for an empty matrix).
    pub fn max(&self) -> f64 {
        (0..self.size())
            .flat_map(|p| self.upper_row(p).iter().copied())
            .fold(0.0, f64::max)
    }

    /// The full matrix, its lower triangle mirrored from the upper one in place.
    pub fn into_square(self) -> SquareMatrix {
        let mut square = self.storage;
        square.mirror_upper();
        square
    }

    /// A full copy of the matrix ([`Self::into_square`] of a clone).
    pub fn to_square(&self) -> SquareMatrix {
        self.clone().into_square()
    }

    /// The row-major storage for writers, who write every entry (p, q) with q ≥ p.
    pub(crate) fn storage_mut(&mut self) -> &mut [f64] {
        self.storage.as_mut_slice()
    }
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
