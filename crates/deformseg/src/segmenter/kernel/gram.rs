//! The kernel matrix of a sequence's frames, from its frame dissimilarities D_f.
//!
//! With y_p the normalised frame vectors, D_f(p, q) = ‖y_p − y_q‖ (eq. 2), so both kernels
//! are functions of D_f alone:
//!
//! - Gaussian: k(p, q) = exp(−D_f(p, q)² / (2 h²)), with the bandwidth h the median of D_f
//!   over the pairs p < q (the median heuristic), so that its scale follows the sequence's;
//! - linear: k(p, q) = −D_f(p, q)² / 2. This is y_p·y_q up to terms in p alone and q alone,
//!   which cancel in every segment cost, so it gives the least-squares (change-in-mean) cost.

use rayon::prelude::*;

use super::order_statistics::upper_median_in_place;
use crate::dissimilarity::matrix::SquareMatrix;
use crate::dissimilarity::symmetric::SymmetricMatrix;

/// Which kernel turns D_f into similarities.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum KernelKind {
    /// exp(−D_f² / 2h²), h by the median heuristic.
    Gaussian,
    /// −D_f² / 2: the change-in-mean cost.
    Linear,
}

impl KernelKind {
    /// The name in the JSON and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            KernelKind::Gaussian => "gaussian",
            KernelKind::Linear => "linear",
        }
    }

    /// The kernel named `name`.
    pub fn parse(name: &str) -> Option<Self> {
        [KernelKind::Gaussian, KernelKind::Linear]
            .into_iter()
            .find(|kind| kind.name() == name)
    }

    /// k as a function of one dissimilarity d, with bandwidth `bandwidth` (unused by the
    /// linear kernel).
    #[inline]
    pub fn of_distance(self, distance: f64, bandwidth: f64) -> f64 {
        match self {
            KernelKind::Gaussian => (-distance * distance / (2.0 * bandwidth * bandwidth)).exp(),
            KernelKind::Linear => -0.5 * distance * distance,
        }
    }
}

/// The median of the entries above the diagonal of `distances` (M × M, M ≥ 2); a positive
/// floor keeps a sequence of identical frames from dividing by zero (its kernel is then 1
/// everywhere, and every segmentation costs the same).
pub fn median_distance(distances: &SymmetricMatrix) -> f64 {
    let size = distances.size();
    let mut upper: Vec<f64> = (0..size)
        .flat_map(|p| distances.upper_row(p)[1..].iter().copied())
        .collect();
    match upper_median_in_place(&mut upper) {
        Some(median) if median > 0.0 => median,
        _ => 1.0,
    }
}

/// Turns D_f (M × M) into the full kernel matrix: the kernel of each entry on and above the
/// diagonal, in place, then mirrored (half the kernel evaluations of a full matrix; the
/// segment costs read whole rows).
pub fn into_kernel(
    mut distances: SymmetricMatrix,
    kind: KernelKind,
    bandwidth: f64,
) -> SquareMatrix {
    distances
        .rows_mut()
        .into_par_iter()
        .for_each(|(p, first, row)| {
            for value in &mut row[p - first..] {
                *value = kind.of_distance(*value, bandwidth);
            }
        });
    distances.into_square()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_of_the_upper_triangle() {
        let d = SquareMatrix::from_row_major(3, vec![0.0, 1.0, 5.0, 9.0, 0.0, 2.0, 9.0, 9.0, 0.0]);
        assert_eq!(median_distance(&SymmetricMatrix::from_upper(d)), 2.0);
    }

    #[test]
    fn identical_frames_have_a_unit_bandwidth() {
        assert_eq!(median_distance(&SymmetricMatrix::zeros(4)), 1.0);
    }

    #[test]
    fn gaussian_kernel_is_one_on_the_diagonal() {
        // Below the diagonal, a value that would show if it were read.
        let d = SquareMatrix::from_row_major(2, vec![0.0, 2.0, 7.0, 0.0]);
        let k = into_kernel(SymmetricMatrix::from_upper(d), KernelKind::Gaussian, 2.0);
        assert_eq!(k.get(0, 0), 1.0);
        assert!((k.get(0, 1) - (-0.5f64).exp()).abs() < 1e-15);
        assert_eq!(k.get(1, 0), k.get(0, 1));
    }
}
