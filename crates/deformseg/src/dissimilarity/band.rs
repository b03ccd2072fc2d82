//! The banded path: what Algorithm 1 needs of D_f and D_s, in memory that does not grow with
//! the length of a segment.
//!
//! A window [p, q] qualifies only if every pair inside it has D_f < ρ. For each frame n let
//! lo(n) be the last m < n with D_f(m, n) ≥ ρ (none if there is no such m). Then
//! D_s(p, q) < ρ exactly when lo(n) < p for every n in (p, q], so the reach
//! r(p) = (first n > p with lo(n) ≥ p) − 1, non-decreasing in p: O(M) memory.
//!
//! Algorithm 1 compares D_s only between windows of the longest qualifying length; every
//! such window but one per interval is a window at its reach, [p, r(p)] (see
//! [`crate::segmenter::paper::algorithm1`]). So the band keeps, per start p, only D_s(p, r(p)), found by the
//! recurrence D_s(p, q) = max(D_s(p + 1, q), D_s(p, q − 1), D_f(p, q)) swept from the last
//! row up with two rows in memory; any other D_s is computed from tiles on demand
//! ([`FrameVectors::max_over_window`]).
//!
//! **Tiles the triangle inequality decides.** With c_I a block's first frame and r_I the
//! largest distance of its frames from c_I, every D_f of tile (I, J) lies in
//! D(c_I, c_J) ± (r_I + r_J). While looking for lo(n), a tile whose upper bound is below ρ
//! holds no value ≥ ρ and is skipped; a tile whose lower bound is at least ρ holds only such
//! values, so lo(n) is its last row, without computing it. A tile of bit-identical frames
//! (r_I = r_J = 0 and D(c_I, c_J) = 0) is all zeros, exactly as its GEMM would give
//! ([`crate::dissimilarity::frame`]), and is filled without arithmetic. Bounds get a margin for the
//! rounding of both routes, so decisions are those of the dense path.
//!
//! Memory: the reaches, lo and D_s(p, r(p)) (O(M)), two rows of D_s, and the tiles of one row
//! block of the band at a time.

use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;

use crate::dissimilarity::frame::{FrameVectors, Tile, TileBounds};
use crate::progress::{Progress, Silent, Stage};

/// Per start p: the reach r(p) and D_s(p, r(p)).
#[derive(Debug, Clone)]
pub struct Band {
    reach: Vec<usize>,
    at_reach: Vec<f64>,
    /// How the band's tiles were decided.
    pub tiles: TileCounts,
}

/// How many tiles the band computed, and how many the bounds decided without a GEMM.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct TileCounts {
    /// Tiles computed by GEMM.
    pub computed: usize,
    /// Tiles the bounds decided (no value ≥ ρ, or every value ≥ ρ) while finding lo(n).
    pub decided: usize,
    /// Tiles of bit-identical frames, filled with zeros.
    pub zero: usize,
}

impl Band {
    /// Computes the reaches and D_s at each reach for ρ > 0.
    pub fn new(vectors: &FrameVectors, rho: f64) -> Self {
        Self::new_reporting(vectors, rho, &Silent)
    }

    /// [`Self::new`], advancing `progress` by one per column block (finding lo) and per row
    /// block (the D_s sweep) of [`Stage::Band`].
    pub fn new_reporting(vectors: &FrameVectors, rho: f64, progress: &dyn Progress) -> Self {
        progress.start(Stage::Band, 2 * vectors.blocks() as u64);
        let bounds = TileBounds::new(vectors);
        let counts = Counts::default();
        let lows: Vec<Option<usize>> = (0..vectors.blocks())
            .into_par_iter()
            .flat_map_iter(|block| {
                let scanned = scan_column_block(vectors, &bounds, block, rho, &counts);
                progress.advance(1);
                scanned
            })
            .collect();
        let reach = reaches(&lows);
        let at_reach = within_at_reach(vectors, &bounds, &reach, &counts, progress);
        Self {
            reach,
            at_reach,
            tiles: counts.finish(),
        }
    }

    /// r(p) for every start p.
    pub fn reach(&self) -> &[usize] {
        &self.reach
    }

    /// D_s(p, r(p)): the window from p to its reach.
    pub fn within_at_reach(&self, p: usize) -> f64 {
        self.at_reach[p]
    }

    /// Number of D_s values kept: one per frame.
    pub fn stored_values(&self) -> usize {
        self.at_reach.len()
    }
}

#[derive(Default)]
struct Counts {
    computed: AtomicUsize,
    decided: AtomicUsize,
    zero: AtomicUsize,
}

impl Counts {
    fn add(counter: &AtomicUsize) {
        counter.fetch_add(1, Ordering::Relaxed);
    }

    fn finish(&self) -> TileCounts {
        TileCounts {
            computed: self.computed.load(Ordering::Relaxed),
            decided: self.decided.load(Ordering::Relaxed),
            zero: self.zero.load(Ordering::Relaxed),
        }
    }
}

/// lo(n) of every column n in one block, scanning row blocks upwards until every column has
/// found its lo or the first frame is passed.
fn scan_column_block(
    vectors: &FrameVectors,
    bounds: &TileBounds,
    block: usize,
    rho: f64,
    counts: &Counts,
) -> Vec<Option<usize>> {
    let columns = vectors.block(block);
    let mut low: Vec<Option<usize>> = vec![None; columns.len()];
    // Frame 0 has no earlier frame: it never looks.
    let mut open = columns.clone().filter(|&n| n > 0).count();
    for row_block in (0..=block).rev() {
        if open == 0 {
            break;
        }
        let (lower, upper) = bounds.range(row_block, block);
        let rows = vectors.block(row_block);
        if upper < rho {
            Counts::add(&counts.decided);
            continue;
        }
        if row_block < block && lower >= rho {
            // Every pair of this tile is ≥ ρ: the last row is each open column's lo.
            Counts::add(&counts.decided);
            for found in low.iter_mut().filter(|l| l.is_none()) {
                *found = Some(rows.end - 1);
            }
            break;
        }
        Counts::add(&counts.computed);
        let tile = vectors.distance_tile(row_block, block);
        for (found, n) in low.iter_mut().zip(columns.clone()) {
            if found.is_some() || n == 0 || rows.start >= n {
                continue;
            }
            let top = rows.end.min(n);
            if let Some(m) = (rows.start..top).rev().find(|&m| tile.get(m, n) >= rho) {
                *found = Some(m);
                open -= 1;
            }
        }
    }
    low
}

/// r(p) = (first n > p with lo(n) ≥ p) − 1, by two pointers (r is non-decreasing).
fn reaches(lows: &[Option<usize>]) -> Vec<usize> {
    let frames = lows.len();
    let mut reach = Vec::with_capacity(frames);
    let mut q = 0;
    for p in 0..frames {
        q = q.max(p);
        while q + 1 < frames && lows[q + 1].is_none_or(|m| m < p) {
            q += 1;
        }
        reach.push(q);
    }
    reach
}

/// One row p of D_s over q in [p, r(p)]: 0 before `zeros_until`, then `values`. Rows of a
/// hold are 0 for most of their length; keeping only where they are not makes a row of a
/// 100,000-frame hold cost its few non-zero values instead of 100,000.
#[derive(Default)]
struct Row {
    zeros_until: usize,
    values: Vec<f64>,
}

impl Row {
    fn get(&self, q: usize) -> f64 {
        if q < self.zeros_until {
            0.0
        } else {
            self.values[q - self.zeros_until]
        }
    }
}

/// D_s(p, r(p)) for every p, by the recurrence swept from the last row to the first, one row
/// block at a time with that block's tiles of the band (computed in parallel; zero tiles
/// not at all), and two rows of D_s.
fn within_at_reach(
    vectors: &FrameVectors,
    bounds: &TileBounds,
    reach: &[usize],
    counts: &Counts,
    progress: &dyn Progress,
) -> Vec<f64> {
    let frames = reach.len();
    let mut at_reach = vec![0.0; frames];
    // Row p + 1 of D_s; for the last frame, nothing below (every q is past the reach).
    let mut below = Row {
        zeros_until: frames,
        values: Vec::new(),
    };
    let mut row = Row::default();
    for block in (0..vectors.blocks()).rev() {
        let rows = vectors.block(block);
        let last_block = FrameVectors::block_of(reach[rows.end - 1]);
        let tiles: Vec<Option<Tile>> = (block..=last_block)
            .into_par_iter()
            .map(|column_block| {
                if bounds.is_zero(block, column_block) {
                    Counts::add(&counts.zero);
                    None
                } else {
                    Counts::add(&counts.computed);
                    Some(vectors.distance_tile(block, column_block))
                }
            })
            .collect();
        for p in rows.rev() {
            let end = reach[p];
            row.zeros_until = zero_run(&tiles, block, p, below.zeros_until.min(end + 1));
            row.values.clear();
            let mut running = 0.0f64;
            for q in row.zeros_until..=end {
                let frame = tiles[FrameVectors::block_of(q) - block]
                    .as_ref()
                    .map_or(0.0, |tile| tile.get(p, q));
                // reach[p + 1] ≥ reach[p], so row p + 1 holds q.
                running = running.max(frame).max(below.get(q));
                row.values.push(running);
            }
            at_reach[p] = row.get(end);
            std::mem::swap(&mut row, &mut below);
        }
        progress.advance(1);
    }
    at_reach
}

/// The first q > p (below `limit`, at most `limit`) with D_f(p, q) ≠ 0, jumping over zero
/// tiles whole: up to there, row p of D_s is 0 where the row below is.
fn zero_run(tiles: &[Option<Tile>], block: usize, p: usize, limit: usize) -> usize {
    let mut q = p + 1;
    while q < limit {
        let column_block = FrameVectors::block_of(q);
        match &tiles[column_block - block] {
            None => q = ((column_block + 1) * crate::dissimilarity::frame::TILE).min(limit),
            Some(tile) if tile.get(p, q) == 0.0 => q += 1,
            Some(_) => break,
        }
    }
    q.min(limit)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::descriptor::strain::StrainMatrix;
    use crate::dissimilarity::frame::TILE;
    use crate::dissimilarity::within_segment::within_segment_dissimilarity;
    use crate::segmenter::paper::algorithm1::reaches as dense_reaches;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A random walk (nearby frames alike, so the band is narrow), with a hold of
    /// bit-identical frames across several tiles; long enough to span several tiles.
    fn walk_with_hold(frames: usize, hold: std::ops::Range<usize>) -> FrameVectors {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let triangles = 6;
        let mut values = vec![0.0f32; frames * triangles];
        for p in 1..frames {
            for t in 0..triangles {
                let step = if hold.contains(&p) {
                    0.0
                } else {
                    rng.random_range(-0.1..0.1)
                };
                values[p * triangles + t] = values[(p - 1) * triangles + t] + step;
            }
        }
        FrameVectors::new(StrainMatrix::from_frame_major(frames, triangles, values))
    }

    #[test]
    fn band_equals_the_dense_matrices_at_every_reach() {
        let vectors = walk_with_hold(1300, 300..1100);
        let within = within_segment_dissimilarity(&vectors.dense());
        for theta in [0.05, 0.2, 0.6, 1.0] {
            let rho = theta * within.max();
            let band = Band::new(&vectors, rho);
            assert_eq!(
                band.reach(),
                dense_reaches(&within, rho).as_slice(),
                "θ = {theta}"
            );
            for p in 0..vectors.frames() {
                let q = band.reach()[p];
                assert_eq!(band.within_at_reach(p), within.get(p, q), "({p}, {q})");
            }
            assert_eq!(band.stored_values(), vectors.frames());
            // The hold's tiles are zero tiles, never multiplied.
            assert!(band.tiles.zero > 0, "{:?}", band.tiles);
        }
    }

    #[test]
    fn bounds_decide_tiles_far_from_rho() {
        // Holds of one block each, every one far from the last: a column's own tile is all
        // zeros (below ρ, skipped), and the tile above it all ≥ ρ (lo is its last row), so
        // no tile of the scan is multiplied.
        let frames = 8 * TILE + 40;
        let triangles = 3;
        let values: Vec<f32> = (0..frames * triangles)
            .map(|i| (i / triangles / TILE) as f32)
            .collect();
        let vectors = FrameVectors::new(StrainMatrix::from_frame_major(frames, triangles, values));
        let within = within_segment_dissimilarity(&vectors.dense());
        let rho = 0.1 * within.max();
        let band = Band::new(&vectors, rho);
        assert_eq!(band.reach(), dense_reaches(&within, rho).as_slice());
        assert_eq!(band.tiles.decided, 2 * 9 - 1, "{:?}", band.tiles);
        assert_eq!(band.tiles.computed, 0, "{:?}", band.tiles);
        for p in 0..frames {
            assert_eq!(band.within_at_reach(p), within.get(p, band.reach()[p]));
        }
    }
}
