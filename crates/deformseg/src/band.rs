//! The banded path: D_f and D_s only where Algorithm 1 can look, near the diagonal.
//!
//! A window [p, q] qualifies only if every pair inside it has D_f < ρ. For each frame n let
//! lo(n) be the last m < n with D_f(m, n) ≥ ρ (none if there is no such m). Then
//! D_s(p, q) < ρ exactly when lo(n) < p for every n in (p, q], so the reach
//! r(p) = (first n > p with lo(n) ≥ p) − 1, non-decreasing in p. Column n is scanned upwards
//! from n − 1, tile by tile, only until lo(n) is found; D_s is then kept for q ≤ r(p) only.
//! Memory grows with M × (longest reach), not M².
//!
//! Every D_f comes from [`FrameVectors::distance_tile`], the same tiles as the dense path,
//! so both paths see the same values and make the same choices.

use rayon::prelude::*;

use crate::dissimilarity::FrameVectors;
use crate::progress::{Progress, Silent, Stage};

/// D_s(p, q) for every start p and q in p..=r(p), and the reaches r.
#[derive(Debug, Clone)]
pub struct Band {
    reach: Vec<usize>,
    /// Row p of D_s (q from p to r(p)) is `within[offsets[p]..offsets[p + 1]]`.
    offsets: Vec<usize>,
    within: Vec<f64>,
}

/// One column of the D_f band: lo(n), and D_f(m, n) for m from lo(n) + 1 to n − 1.
struct Column {
    low: Option<usize>,
    values: Vec<f64>,
}

impl Column {
    fn first_row(&self) -> usize {
        self.low.map_or(0, |m| m + 1)
    }
}

impl Band {
    /// Computes the band of D_f below ρ (> 0), the reaches, and D_s inside the band.
    pub fn new(vectors: &FrameVectors, rho: f64) -> Self {
        Self::new_reporting(vectors, rho, &Silent)
    }

    /// [`Self::new`], advancing `progress` by one per column block of [`Stage::Band`].
    pub fn new_reporting(vectors: &FrameVectors, rho: f64, progress: &dyn Progress) -> Self {
        progress.start(Stage::Band, vectors.blocks() as u64);
        let columns: Vec<Column> = (0..vectors.blocks())
            .into_par_iter()
            .flat_map_iter(|block| {
                let scanned = scan_column_block(vectors, block, rho);
                progress.advance(1);
                scanned
            })
            .collect();
        let reach = reaches(&columns);
        let (offsets, within) = within_rows(&columns, &reach);
        Self {
            reach,
            offsets,
            within,
        }
    }

    /// r(p) for every start p.
    pub fn reach(&self) -> &[usize] {
        &self.reach
    }

    /// D_s(p, q), for q in p..=r(p).
    pub fn within(&self, p: usize, q: usize) -> f64 {
        debug_assert!(
            q >= p && q <= self.reach[p],
            "({p}, {q}) is outside the band"
        );
        self.within[self.offsets[p] + (q - p)]
    }

    /// Number of D_s values kept: Σ (r(p) − p + 1).
    pub fn stored_values(&self) -> usize {
        self.within.len()
    }
}

/// lo(n) and the band values of every column n in one block, scanning tiles upwards.
fn scan_column_block(vectors: &FrameVectors, block: usize, rho: f64) -> Vec<Column> {
    let columns = vectors.block(block);
    let mut out: Vec<Column> = columns
        .clone()
        .map(|_| Column {
            low: None,
            values: Vec::new(),
        })
        .collect();
    let mut open = columns.len();
    for row_block in (0..=block).rev() {
        if open == 0 {
            break;
        }
        let tile = vectors.distance_tile(row_block, block);
        for (column, n) in out.iter_mut().zip(columns.clone()) {
            if column.low.is_some() || n == 0 || tile.rows.start >= n {
                continue;
            }
            let top = tile.rows.end.min(n);
            for m in (tile.rows.start..top).rev() {
                let value = tile.get(m, n);
                if value >= rho {
                    column.low = Some(m);
                    open -= 1;
                    break;
                }
                column.values.push(value);
            }
        }
    }
    for column in &mut out {
        column.values.reverse();
    }
    out
}

/// r(p) = (first n > p with lo(n) ≥ p) − 1, by two pointers (r is non-decreasing).
fn reaches(columns: &[Column]) -> Vec<usize> {
    let frames = columns.len();
    let mut reach = Vec::with_capacity(frames);
    let mut q = 0;
    for p in 0..frames {
        q = q.max(p);
        while q + 1 < frames && columns[q + 1].low.is_none_or(|m| m < p) {
            q += 1;
        }
        reach.push(q);
    }
    reach
}

/// D_s inside the band, rows from the last to the first:
/// D_s(p, q) = max(D_s(p + 1, q), D_s(p, q − 1), D_f(p, q)).
fn within_rows(columns: &[Column], reach: &[usize]) -> (Vec<usize>, Vec<f64>) {
    let frames = reach.len();
    let mut offsets = Vec::with_capacity(frames + 1);
    offsets.push(0);
    for (p, &r) in reach.iter().enumerate() {
        offsets.push(offsets[p] + (r - p + 1));
    }
    let mut within = vec![0.0; offsets[frames]];
    for p in (0..frames).rev() {
        let (row, below) = within[offsets[p]..].split_at_mut(offsets[p + 1] - offsets[p]);
        for q in p + 1..=reach[p] {
            let column = &columns[q];
            let frame = column.values[p - column.first_row()];
            // Row p + 1 starts at q = p + 1, directly after row p in memory.
            let lower = below[q - (p + 1)];
            row[q - p] = frame.max(lower).max(row[q - p - 1]);
        }
    }
    (offsets, within)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::segment::reaches as dense_reaches;
    use crate::strain::StrainMatrix;
    use crate::within_segment::within_segment_dissimilarity;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn band_equals_the_dense_matrices_inside_it() {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        // A random walk, so that nearby frames are alike and the band is narrow; long enough
        // to span several tiles.
        let (frames, triangles) = (700, 6);
        let mut values = vec![0.0; frames * triangles];
        for p in 1..frames {
            for t in 0..triangles {
                values[p * triangles + t] =
                    values[(p - 1) * triangles + t] + rng.random_range(-0.1..0.1);
            }
        }
        let vectors = FrameVectors::new(StrainMatrix::from_frame_major(frames, triangles, values));
        let within = within_segment_dissimilarity(&vectors.dense());
        for theta in [0.05, 0.2, 0.6, 1.0] {
            let rho = theta * within.max();
            let band = Band::new(&vectors, rho);
            assert_eq!(
                band.reach(),
                dense_reaches(&within, rho).as_slice(),
                "θ = {theta}"
            );
            for p in 0..frames {
                for q in p..=band.reach()[p] {
                    assert_eq!(band.within(p, q), within.get(p, q), "({p}, {q})");
                }
            }
            assert!(band.stored_values() < frames * frames / 2 || theta == 1.0);
        }
    }
}
