//! Within-segment dissimilarities D_s, the paper's eq. (3).

use crate::matrix::SquareMatrix;

/// Eq. (3): D_s(p, q) = max over p ≤ m, n ≤ q of D_f(m, n), symmetric, 0 on the diagonal.
///
/// Computed in O(M²) by the recurrence D_s(p, q) = max(D_s(p + 1, q), D_s(p, q − 1), D_f(p, q)):
/// row p needs only row p + 1 and its own left neighbour, so the rows are swept from the last
/// to the first.
///
/// ```
/// use deformseg::matrix::SquareMatrix;
/// let df = SquareMatrix::from_row_major(3, vec![0., 1., 5., 1., 0., 2., 5., 2., 0.]);
/// let ds = deformseg::within_segment::within_segment_dissimilarity(&df);
/// assert_eq!((ds.get(0, 1), ds.get(1, 2), ds.get(0, 2)), (1.0, 2.0, 5.0));
/// ```
pub fn within_segment_dissimilarity(frame_dissimilarity: &SquareMatrix) -> SquareMatrix {
    let frames = frame_dissimilarity.size();
    let mut within = SquareMatrix::zeros(frames);
    let values = within.as_mut_slice();
    for p in (0..frames.saturating_sub(1)).rev() {
        let (upper, lower) = values.split_at_mut((p + 1) * frames);
        let row = &mut upper[p * frames..];
        let below = &lower[..frames];
        let frame_row = frame_dissimilarity.row(p);
        for q in p + 1..frames {
            row[q] = below[q].max(row[q - 1]).max(frame_row[q]);
        }
    }
    within.mirror_upper();
    within
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn brute_force(df: &SquareMatrix, p: usize, q: usize) -> f64 {
        let (low, high) = (p.min(q), p.max(q));
        let mut best = 0.0f64;
        for m in low..=high {
            for n in low..=high {
                best = best.max(df.get(m, n));
            }
        }
        best
    }

    #[test]
    fn recurrence_equals_brute_force_maximum() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for frames in [1, 2, 3, 10, 41] {
            let mut df = SquareMatrix::zeros(frames);
            for p in 0..frames {
                for q in p + 1..frames {
                    df.set(p, q, rng.random_range(0.0..10.0));
                }
            }
            df.mirror_upper();
            let ds = within_segment_dissimilarity(&df);
            for p in 0..frames {
                for q in 0..frames {
                    assert_eq!(ds.get(p, q), brute_force(&df, p, q), "({p}, {q})");
                }
            }
        }
    }
}
