//! Frame dissimilarities D_f, the paper's eq. (2), from one Gram matrix.
//!
//! D_f(p, q) = ‖s̄^p − s̄^q‖₂ over the N normalised triangle strains. Expanding the square,
//! D_f(p, q)² = G(p, p) + G(q, q) − 2 G(p, q) with G = S̄ S̄ᵀ (M × M), which a GEMM computes at
//! the machine's speed instead of M² loops over N triangles. Before the product every
//! triangle's mean over the frames is subtracted: distances do not change, but the entries of
//! G shrink, and with them the cancellation error of the expansion for near-identical frames.

use faer::linalg::matmul::triangular::{BlockStructure, matmul};
use faer::{Accum, MatMut, MatRef, Par};

use crate::matrix::SquareMatrix;
use crate::strain::StrainMatrix;

/// Eq. (2): the M × M frame dissimilarities of normalised strains (M frames × N triangles).
///
/// The result is exactly symmetric with a zero diagonal; squared distances that rounding makes
/// negative are clamped to 0.
///
/// ```
/// use deformseg::strain::StrainMatrix;
/// let normalised = StrainMatrix::from_frame_major(2, 2, vec![1.0, 1.0, 1.0, 0.0]);
/// let df = deformseg::dissimilarity::frame_dissimilarity(&normalised);
/// assert!((df.get(0, 1) - 1.0).abs() < 1e-12);
/// assert_eq!(df.get(1, 1), 0.0);
/// ```
pub fn frame_dissimilarity(normalised: &StrainMatrix) -> SquareMatrix {
    let frames = normalised.frames();
    let gram = centred_gram(normalised);
    let mut distances = SquareMatrix::zeros(frames);
    for p in 0..frames {
        for q in p + 1..frames {
            let squared = gram[p * frames + p] + gram[q * frames + q] - 2.0 * gram[p * frames + q];
            distances.set(p, q, squared.max(0.0).sqrt());
        }
    }
    distances.mirror_upper();
    distances
}

/// The upper triangle (q ≥ p) of G = Y Yᵀ (M × M, row-major), Y the frame vectors minus their
/// mean; the entries below the diagonal are left at 0.
fn centred_gram(normalised: &StrainMatrix) -> Vec<f64> {
    let (frames, triangles) = (normalised.frames(), normalised.triangles());
    let mut centred = normalised.as_slice().to_vec();
    let mut mean = vec![0.0; triangles];
    for frame in centred.chunks_exact(triangles.max(1)) {
        for (m, v) in mean.iter_mut().zip(frame) {
            *m += v;
        }
    }
    mean.iter_mut().for_each(|m| *m /= frames.max(1) as f64);
    for frame in centred.chunks_exact_mut(triangles.max(1)) {
        for (v, m) in frame.iter_mut().zip(&mean) {
            *v -= m;
        }
    }
    let mut gram = vec![0.0; frames * frames];
    if triangles == 0 {
        return gram;
    }
    // Row-major M × N is column-major N × M: `vectors` has one column per frame.
    let vectors = MatRef::from_column_major_slice(&centred, triangles, frames);
    let product = MatMut::from_column_major_slice_mut(&mut gram, frames, frames);
    // Only half of the symmetric product is computed: the column-major lower triangle, which
    // is the row-major upper triangle of the same buffer.
    matmul(
        product,
        BlockStructure::TriangularLower,
        Accum::Replace,
        vectors.transpose(),
        BlockStructure::Rectangular,
        vectors,
        BlockStructure::Rectangular,
        1.0,
        Par::rayon(0),
    );
    gram
}

/// D_f by the definition: one loop over the N triangles per pair. O(M² N); for tests.
pub fn frame_dissimilarity_direct(normalised: &StrainMatrix) -> SquareMatrix {
    let frames = normalised.frames();
    let mut distances = SquareMatrix::zeros(frames);
    for p in 0..frames {
        for q in 0..frames {
            let squared: f64 = normalised
                .frame(p)
                .iter()
                .zip(normalised.frame(q))
                .map(|(a, b)| (a - b) * (a - b))
                .sum();
            distances.set(p, q, squared.sqrt());
        }
    }
    distances
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn gram_route_equals_direct_route() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for (frames, triangles) in [(1, 5), (2, 1), (17, 40), (90, 333)] {
            let values = (0..frames * triangles)
                .map(|_| rng.random_range(0.0..1.0))
                .collect();
            let strains = StrainMatrix::from_frame_major(frames, triangles, values);
            let fast = frame_dissimilarity(&strains);
            let slow = frame_dissimilarity_direct(&strains);
            for p in 0..frames {
                assert_eq!(fast.get(p, p), 0.0);
                for q in 0..frames {
                    assert_eq!(fast.get(p, q), fast.get(q, p), "not symmetric");
                    let error = (fast.get(p, q) - slow.get(p, q)).abs();
                    assert!(error < 1e-10, "({p}, {q}): {error}");
                }
            }
        }
    }

    #[test]
    fn identical_frames_have_zero_dissimilarity() {
        let frame: Vec<f64> = (0..1000).map(|i| (i as f64 * 0.37).sin().abs()).collect();
        let values = [frame.clone(), frame].concat();
        let strains = StrainMatrix::from_frame_major(2, 1000, values);
        assert_eq!(frame_dissimilarity(&strains).get(0, 1), 0.0);
    }
}
