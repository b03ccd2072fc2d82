//! Within-segment dissimilarities D_s, the paper's eq. (3).
//!
//! The recurrence is written here by hand: it is a running maximum and an element-wise
//! maximum over the upper triangle, laid out for the cache and for two cores, which no
//! matrix crate offers.

use rayon::prelude::*;

use crate::dissimilarity::symmetric::SymmetricMatrix;

/// Rows whose running maxima are computed together, so that their chains of maxima overlap
/// (one row alone waits on each maximum's latency).
const ROWS: usize = 8;

/// The larger of two dissimilarities, which are never NaN (one instruction, where
/// `f64::max` also handles NaN).
#[inline(always)]
fn larger(a: f64, b: f64) -> f64 {
    if b > a { b } else { a }
}

/// Eq. (3): D_s(p, q) = max over p ≤ m, n ≤ q of D_f(m, n), symmetric, 0 on the diagonal.
/// Reads D_f's upper triangle and writes D_s's into a copy of it
/// ([`within_segment_in_place`] without the copy).
///
/// The square [p, q]² is the square [p + 1, q]² and row p's pairs (p, n), n in (p, q], so
/// D_s(p, q) = max(D_s(p + 1, q), P_p(q)) with P_p(q) = max over n in (p, q] of D_f(p, n),
/// a running maximum along row p. Rows are computed from the last up, eight at a time:
/// their running maxima together, then each row's maximum with the row below, which
/// vectorises, while the rows are still in the cache: one pass over the matrix.
///
/// The rows depend on each other, so the two cores split the columns instead, into strips
/// of equal area of the upper triangle. Strip k, columns [c_k, c_(k+1)), first computes
/// E_k(p, q), the same recurrence over the pairs whose later frame is in the strip; the
/// pairs it leaves out all lie in the window [p, c_k − 1], so D_s(p, q) =
/// max(E_k(p, q), D_s(p, c_k − 1)), whose last factor is taken strip by strip from the
/// strips' last columns. The maximum is exact, so the values are those of any other order
/// and any number of strips (a test checks them against the definition).
///
/// ```
/// use deformseg::dissimilarity::{matrix::SquareMatrix, symmetric::SymmetricMatrix};
/// let df = SquareMatrix::from_row_major(3, vec![0., 1., 5., 1., 0., 2., 5., 2., 0.]);
/// let df = SymmetricMatrix::from_upper(df);
/// let ds = deformseg::dissimilarity::within_segment::within_segment_dissimilarity(&df);
/// assert_eq!((ds.get(0, 1), ds.get(1, 2), ds.get(0, 2)), (1.0, 2.0, 5.0));
/// ```
pub fn within_segment_dissimilarity(frame_dissimilarity: &SymmetricMatrix) -> SymmetricMatrix {
    within_segment_in_place(frame_dissimilarity.clone())
}

/// [`within_segment_dissimilarity`] written over D_f's own storage, which it consumes: every
/// entry (p, q), q > p, is read as D_f once, then overwritten by D_s (the diagonal is 0 in
/// both). The paper's path uses it when D_f is not kept, so that the dense path holds one
/// M × M matrix instead of two.
pub fn within_segment_in_place(frame_dissimilarity: SymmetricMatrix) -> SymmetricMatrix {
    within_segment_in_strips(frame_dissimilarity, rayon::current_num_threads())
}

/// [`within_segment_in_place`] with the columns split into `strips` strips.
fn within_segment_in_strips(mut within: SymmetricMatrix, strips: usize) -> SymmetricMatrix {
    let frames = within.size();
    if frames < 2 {
        return within;
    }
    let starts = strip_starts(frames, strips);
    let mut pieces: Vec<Vec<Piece<'_>>> = (1..starts.len()).map(|_| Vec::new()).collect();
    for (_, stored_from, row) in within.rows_mut() {
        let (mut rest, mut column) = (row, stored_from);
        for (strip, bounds) in pieces.iter_mut().zip(starts.windows(2)) {
            let origin = bounds[0].max(column);
            let (values, after) = rest.split_at_mut(bounds[1].saturating_sub(origin));
            column = origin + values.len();
            strip.push(Piece { origin, values });
            rest = after;
        }
    }
    pieces
        .par_iter_mut()
        .zip(starts.par_windows(2))
        .for_each(|(rows, bounds)| strip_recurrence(bounds[0]..bounds[1], rows));
    let earlier = earlier_windows(&pieces, &starts);
    pieces
        .par_iter_mut()
        .zip(starts.par_windows(2))
        .zip(earlier.par_iter())
        .for_each(|((rows, bounds), earlier)| {
            for (row, &before) in rows.iter_mut().zip(earlier).take(bounds[0]) {
                row.values
                    .iter_mut()
                    .for_each(|value| *value = larger(*value, before));
            }
        });
    drop(pieces);
    within
}

/// One row's piece of a strip: its entries from column `origin` on (the strip's first
/// column, or the first that the row's block stores, if later) to the strip's end.
struct Piece<'a> {
    origin: usize,
    values: &'a mut [f64],
}

impl Piece<'_> {
    /// The entries from column `column` (at least [`Self::origin`]) to the strip's end.
    fn columns_from(&self, column: usize) -> &[f64] {
        &self.values[column - self.origin..]
    }

    /// [`Self::columns_from`], mutable.
    fn columns_from_mut(&mut self, column: usize) -> &mut [f64] {
        &mut self.values[column - self.origin..]
    }

    /// Entry (p, `column`).
    fn at(&mut self, column: usize) -> &mut f64 {
        &mut self.values[column - self.origin]
    }
}

/// The first column of each strip, then M: strips of about equal area of the upper
/// triangle (the columns before c hold c²/2 entries), none empty.
fn strip_starts(frames: usize, strips: usize) -> Vec<usize> {
    let strips = strips.clamp(1, frames);
    let mut starts: Vec<usize> = (0..strips)
        .map(|k| (frames as f64 * (k as f64 / strips as f64).sqrt()) as usize)
        .collect();
    starts.push(frames);
    starts.dedup();
    starts
}

/// E_k on one strip, columns `strip` = [first, end), in place: `rows` holds every row's
/// piece of the strip, entry (p, q) with q > p holding D_f(p, q) on entry; it becomes the
/// largest D_f(m, n) over p ≤ m < n ≤ q with n ≥ `first`.
fn strip_recurrence(strip: std::ops::Range<usize>, rows: &mut [Piece<'_>]) {
    // Rows at or below the strip's last column hold no pair in it.
    let mut next = strip.end - 1;
    while next > 0 {
        let group = next.saturating_sub(ROWS)..next;
        running_maxima(strip.clone(), group.clone(), rows);
        for p in group.rev() {
            let (upper, lower) = rows.split_at_mut(p + 1);
            let column = (p + 1).max(strip.start);
            for (value, &under) in upper[p]
                .columns_from_mut(column)
                .iter_mut()
                .zip(lower[0].columns_from(column))
            {
                *value = larger(*value, under);
            }
        }
        next = next.saturating_sub(ROWS);
    }
}

/// For the rows `group` (at most [`ROWS`]), entry (p, q) of the strip for q > p, which holds
/// D_f(p, q), becomes the running maximum of D_f(p, n) over n in [max(p + 1, `first`), q]:
/// each entry is read before it is written, in increasing q.
fn running_maxima(
    strip: std::ops::Range<usize>,
    group: std::ops::Range<usize>,
    rows: &mut [Piece<'_>],
) {
    let (first, end) = (strip.start, strip.end);
    let mut running = [0.0f64; ROWS];
    // Columns where some rows of the group have not yet passed their diagonal.
    let shared = group.end.max(first).min(end);
    for q in (group.start + 1).max(first)..shared {
        for (t, p) in group.clone().enumerate().filter(|&(_, p)| p < q) {
            let value = rows[p].at(q);
            running[t] = larger(running[t], *value);
            *value = running[t];
        }
    }
    if group.len() < ROWS {
        for q in shared..end {
            for (t, p) in group.clone().enumerate() {
                let value = rows[p].at(q);
                running[t] = larger(running[t], *value);
                *value = running[t];
            }
        }
        return;
    }
    let (_, tail) = rows.split_at_mut(group.start);
    let mut tail = tail.iter_mut();
    let values: [&mut [f64]; ROWS] =
        std::array::from_fn(|_| tail.next().expect("a full group").columns_from_mut(shared));
    // Column by column across the group's rows, so that their chains of maxima overlap;
    // an iterator over one row at a time would serialise them.
    #[allow(clippy::needless_range_loop)]
    for q in 0..end - shared {
        for t in 0..ROWS {
            running[t] = larger(running[t], values[t][q]);
            values[t][q] = running[t];
        }
    }
}

/// For each strip k, D_s(p, c_k − 1) for p < c_k (0 for the first strip, which leaves no
/// pair out): strip k − 1's last column, raised by what strip k − 1 itself left out.
fn earlier_windows(pieces: &[Vec<Piece<'_>>], starts: &[usize]) -> Vec<Vec<f64>> {
    let mut earlier = vec![Vec::new()];
    for k in 1..pieces.len() {
        let previous = &earlier[k - 1];
        let column: Vec<f64> = (0..starts[k])
            .map(|p| {
                let own = *pieces[k - 1][p]
                    .values
                    .last()
                    .expect("strips are not empty");
                larger(own, previous.get(p).copied().unwrap_or(0.0))
            })
            .collect();
        earlier.push(column);
    }
    earlier
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dissimilarity::matrix::SquareMatrix;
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
        for frames in [1, 2, 3, 9, 10, 17, 41, 100] {
            let mut df = SquareMatrix::zeros(frames);
            for p in 0..frames {
                for q in p + 1..frames {
                    df.set(p, q, rng.random_range(0.0..10.0));
                }
            }
            df.mirror_upper();
            // Below the diagonal, values that would change every answer if they were read.
            let mut stored = df.clone();
            for p in 0..frames {
                for q in 0..p {
                    stored.set(p, q, 1e9);
                }
            }
            let upper = SymmetricMatrix::from_upper(stored);
            for strips in [1, 2, 3, 5, 64] {
                let ds = within_segment_in_strips(upper.clone(), strips);
                for p in 0..frames {
                    for q in 0..frames {
                        let expected = brute_force(&df, p, q);
                        assert_eq!(ds.get(p, q), expected, "({p}, {q}), {strips} strips");
                    }
                }
            }
            assert_eq!(
                within_segment_dissimilarity(&upper),
                within_segment_in_strips(upper.clone(), 1)
            );
            assert_eq!(
                within_segment_in_place(upper.clone()),
                within_segment_dissimilarity(&upper)
            );
        }
    }

    /// D_s by the other route: max(D_s(p + 1, q), D_s(p, q − 1), D_f(p, q)), on a full square.
    fn by_squares(df: &SquareMatrix) -> SquareMatrix {
        let frames = df.size();
        let mut ds = SquareMatrix::zeros(frames);
        for p in (0..frames).rev() {
            for q in p + 1..frames {
                let value = df.get(p, q).max(ds.get(p + 1, q)).max(ds.get(p, q - 1));
                ds.set(p, q, value);
                ds.set(q, p, value);
            }
        }
        ds
    }

    #[test]
    fn strips_across_row_blocks_equal_the_recurrence_on_squares() {
        let mut rng = ChaCha8Rng::seed_from_u64(12);
        for frames in [257, 520, 700] {
            let mut df = SquareMatrix::zeros(frames);
            for p in 0..frames {
                for q in p + 1..frames {
                    let value = rng.random_range(0.0..10.0);
                    df.set(p, q, value);
                    df.set(q, p, value);
                }
            }
            let expected = by_squares(&df);
            let upper = SymmetricMatrix::from_upper(df);
            for strips in [1, 2, 3, 5] {
                let ds = within_segment_in_strips(upper.clone(), strips).into_square();
                assert_eq!(ds, expected, "{frames} frames, {strips} strips");
            }
        }
    }

    #[test]
    fn strips_cover_the_columns_in_order() {
        for (frames, strips) in [(2, 2), (3, 8), (1472, 2), (1472, 7)] {
            let starts = strip_starts(frames, strips);
            assert_eq!((starts[0], *starts.last().unwrap()), (0, frames));
            assert!(starts.windows(2).all(|w| w[0] < w[1]), "{starts:?}");
        }
    }
}
