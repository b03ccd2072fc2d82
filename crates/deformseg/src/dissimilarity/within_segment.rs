//! Within-segment dissimilarities D_s, the paper's eq. (3).

use rayon::prelude::*;

use crate::dissimilarity::matrix::SquareMatrix;

/// Columns per parallel task of the second step: 2 KB of a row, so that a strip of rows
/// walked upwards stays in the cache.
const STRIP: usize = 256;

/// Eq. (3): D_s(p, q) = max over p ≤ m, n ≤ q of D_f(m, n), symmetric, 0 on the diagonal.
///
/// The square [p, q]² is the square [p + 1, q]² and row p's pairs (p, n), n in (p, q], so
/// D_s(p, q) = max(D_s(p + 1, q), P_p(q)) with P_p(q) = max over n in (p, q] of D_f(p, n),
/// a running maximum along row p. Both steps are computed in O(M²) in the order that suits
/// the machine: the running maxima of all rows in parallel (each row is independent), then,
/// from the last row up, an element-wise maximum with the row below, which vectorises and
/// runs in column strips in parallel. The
/// maximum is exact, so the values are those of any other order (a test checks them against
/// the definition).
///
/// ```
/// use deformseg::dissimilarity::matrix::SquareMatrix;
/// let df = SquareMatrix::from_row_major(3, vec![0., 1., 5., 1., 0., 2., 5., 2., 0.]);
/// let ds = deformseg::dissimilarity::within_segment::within_segment_dissimilarity(&df);
/// assert_eq!((ds.get(0, 1), ds.get(1, 2), ds.get(0, 2)), (1.0, 2.0, 5.0));
/// ```
pub fn within_segment_dissimilarity(frame_dissimilarity: &SquareMatrix) -> SquareMatrix {
    let frames = frame_dissimilarity.size();
    let mut within = SquareMatrix::zeros(frames);
    if frames == 0 {
        return within;
    }
    let values = within.as_mut_slice();
    // Step 1: every row's running maximum of D_f to the right of the diagonal.
    values
        .par_chunks_mut(frames)
        .enumerate()
        .for_each(|(p, row)| {
            let frame_row = frame_dissimilarity.row(p);
            let mut running = 0.0f64;
            for q in p + 1..frames {
                running = running.max(frame_row[q]);
                row[q] = running;
            }
        });
    // Step 2: from the last row up, the maximum with the row below, in column strips in
    // parallel (a column's values depend only on that column's values below them). Entries
    // on and below the diagonal are still 0 here, so taking the maximum over a whole strip
    // changes only entries above the diagonal, until the mirror overwrites the rest.
    let mut strips: Vec<Vec<&mut [f64]>> =
        (0..frames.div_ceil(STRIP)).map(|_| Vec::new()).collect();
    for row in values.chunks_mut(frames) {
        for (strip, part) in strips.iter_mut().zip(row.chunks_mut(STRIP)) {
            strip.push(part);
        }
    }
    strips
        .into_par_iter()
        .enumerate()
        .for_each(|(index, mut rows)| {
            // Rows at or below the strip's last column hold no entry above the diagonal in it.
            let last_row = ((index + 1) * STRIP).min(frames) - 1;
            for p in (0..last_row.min(frames - 1)).rev() {
                let (upper, lower) = rows.split_at_mut(p + 1);
                for (value, &under) in upper[p].iter_mut().zip(lower[0].iter()) {
                    *value = value.max(under);
                }
            }
        });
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
