//! Frame dissimilarities D_f, the paper's eq. (2), from Gram-matrix tiles.
//!
//! D_f(p, q) = ‖s̄^p − s̄^q‖₂ over the N normalised triangle strains. Expanding the square,
//! D_f(p, q)² = ‖y_p‖² + ‖y_q‖² − 2 y_p·y_q, where the dot products of a block of frames with
//! another are one GEMM (faer) instead of a loop over N triangles per pair. Before that every
//! triangle's mean over the frames is subtracted (y = s̄ − mean): distances do not change, but
//! the dot products shrink, and with them the cancellation error for near-identical frames.
//!
//! The normalised strains stay in their `f32` storage (one copy of M × N, the strains' own
//! buffer); each GEMM reads them in fixed chunks of [`DEPTH`] triangles (all N in one chunk
//! up to 384, so that Face2's 269 are not 256 and a pass of 13), widened to `f64` and
//! centred there, accumulating in `f64`. So no `f64` copy of the whole matrix is ever made,
//! and the Gram route agrees with the definition on the stored values to `f64` rounding.
//! That buffer is rearranged in place, block of [`TILE`] frames by block, so that each
//! chunk of a block (its frames × [`DEPTH`] triangles) is contiguous: widening a panel then
//! reads one run of memory instead of 256 runs a frame apart, which was a sixth of the time of
//! D_f (`perf`, 4000 × 20,000). The values and the order of every sum are unchanged.
//!
//! **One value per pair, whichever path asks.** The frames are cut into blocks of [`TILE`]
//! on a fixed grid, and D_f(p, q) (p < q) is always the entry of the tile (p / TILE,
//! q / TILE), computed by [`FrameVectors::distance_tile`] with a single-threaded GEMM of that
//! tile's fixed shape. The dense matrix, the banded path and the all-pairs maximum therefore
//! see bit-identical values, on any number of threads, and reach identical decisions.

use std::mem::MaybeUninit;
use std::ops::Range;
use std::sync::Mutex;

use faer::linalg::matmul::matmul;
use faer::linalg::matmul::triangular::{self, BlockStructure};
use faer::{Accum, MatMut, MatRef, Par};
use rayon::prelude::*;

use crate::descriptor::strain::StrainMatrix;
use crate::dissimilarity::low_rank_bound::LowRankBounds;
use crate::dissimilarity::matrix::SquareMatrix;
use crate::dissimilarity::symmetric::{SymmetricMatrix, TileRows};
use crate::progress::{Progress, Silent, Stage};

/// Frames per tile side: 256 × 256 dot products of N values per GEMM call.
pub const TILE: usize = 256;

/// Triangles per chunk of a tile's GEMM: two 256 × 256 `f64` panels (1 MB) per thread, which stay
/// in cache (measured: 4096 was 25% slower at 10,000 × 20,000, one chunk of N over 2× slower).
pub const DEPTH: usize = 256;

/// Up to this many triangles, a tile's GEMM runs in one chunk of all N (no remainder chunk of
/// a few triangles, whose pass over the tile costs nearly as much as a full one).
const SINGLE_CHUNK: usize = 384;

/// Triangles per chunk for N triangles: all of them up to [`SINGLE_CHUNK`], else [`DEPTH`].
fn chunk_depth(triangles: usize) -> usize {
    if triangles <= SINGLE_CHUNK {
        triangles.max(1)
    } else {
        DEPTH
    }
}

/// Frames summed per task when taking the triangle means.
const MEAN_GROUP: usize = 64;

/// The frame vectors s̄^p (M frames × N triangles, `f32`, in the chunked layout of
/// `FrameVectors::chunk_offset`), each triangle's mean over the frames (N, `f64`), and the
/// squared norms of the centred vectors y_p = s̄^p − mean (M, `f64`), from which every D_f
/// is computed.
#[derive(Debug, Clone)]
pub struct FrameVectors {
    frames: usize,
    triangles: usize,
    values: Vec<f32>,
    mean: Vec<f64>,
    squared_norms: Vec<f64>,
    /// The dot products of each diagonal tile, row-major, kept from [`Self::diagonal_dots`]
    /// for up to [`KEPT_DIAGONAL_BLOCKS`] blocks (none beyond), so that a diagonal tile's
    /// GEMM runs once, not again for D_f.
    diagonal_tiles: Vec<Vec<f64>>,
}

/// Blocks whose diagonal tiles' dot products are kept: 128 blocks of 256 × 256 `f64`, at most
/// 64 MB, for inputs of up to 32,768 frames; longer inputs compute them again when asked.
const KEPT_DIAGONAL_BLOCKS: usize = 128;

/// What the search for the all-pairs maximum of D_f did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaximumSearch {
    /// max D_f over all pairs.
    pub value: f64,
    /// Upper tiles of the grid: ⌈M/256⌉ (⌈M/256⌉ + 1) / 2.
    pub tiles: usize,
    /// Tiles computed; the others the bounds ruled out.
    pub computed: usize,
    /// The principal patterns of the low-rank bounds (0: not used).
    pub patterns: usize,
}

/// Blocks from which the all-pairs maximum also tries the low-rank bounds: below, the
/// tiles are few enough to compute.
const LOW_RANK_BLOCKS: usize = 8;

/// Tiles kept for on-demand maxima: 64 tiles of 256 × 256 `f64`, 32 MB.
const CACHED_TILES: usize = 64;

/// A tile's upper bound on D_f from the triangle inequality.
#[derive(Debug, Clone, Copy)]
struct TileBound {
    bound: f64,
    /// D_f of the two blocks' first frames: a real pair, so a lower bound of the maximum.
    centres: f64,
    tile: (usize, usize),
}

/// One tile of D_f: `rows` × `columns` values, row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct Tile {
    /// Frames of the tile's rows.
    pub rows: Range<usize>,
    /// Frames of the tile's columns.
    pub columns: Range<usize>,
    /// D_f(p, q) at `(p − rows.start) * columns.len() + (q − columns.start)`.
    pub values: Vec<f64>,
}

impl Tile {
    /// D_f(p, q) for p in `rows`, q in `columns`.
    #[inline]
    pub fn get(&self, p: usize, q: usize) -> f64 {
        self.values[(p - self.rows.start) * self.columns.len() + (q - self.columns.start)]
    }
}

impl FrameVectors {
    /// Takes normalised strains (M × N) and their triangle means. Every sum runs in a fixed
    /// order, so the result does not depend on the number of threads.
    pub fn new(normalised: StrainMatrix) -> Self {
        let (frames, triangles) = (normalised.frames(), normalised.triangles());
        let mut values = normalised.into_values();
        let width = triangles.max(1);
        // Triangle means: sums over fixed groups of frames in parallel, then the groups' sums
        // in order.
        let group_sums: Vec<Vec<f64>> = values
            .par_chunks(width * MEAN_GROUP)
            .map(|group| {
                let mut sums = vec![0.0; triangles];
                for frame in group.chunks_exact(width) {
                    for (sum, &v) in sums.iter_mut().zip(frame) {
                        *sum += f64::from(v);
                    }
                }
                sums
            })
            .collect();
        let mut mean = vec![0.0; triangles];
        for sums in &group_sums {
            for (m, s) in mean.iter_mut().zip(sums) {
                *m += s;
            }
        }
        mean.iter_mut().for_each(|m| *m /= frames.max(1) as f64);
        into_chunks(&mut values, triangles);
        let mut vectors = Self {
            frames,
            triangles,
            values,
            mean,
            squared_norms: Vec::new(),
            diagonal_tiles: Vec::new(),
        };
        vectors.diagonal_dots();
        vectors
    }

    /// ‖y_p‖² for every frame, taken from the diagonal of the diagonal tiles' dot products,
    /// so that they come from the very arithmetic of every other dot product: for two
    /// bit-identical frames p and q, y_p·y_q = ‖y_p‖² = ‖y_q‖² exactly, and D_f(p, q) is
    /// exactly 0, as D_f(p, p) is. (A separate sum of squares rounds differently, and
    /// identical frames then got D_f ≈ 1e-8 instead of 0.) Costs one diagonal tile per block,
    /// about TILE / M of the work of all tiles; the tiles are kept for D_f when there are few.
    fn diagonal_dots(&mut self) {
        let keep = self.blocks() <= KEPT_DIAGONAL_BLOCKS;
        let diagonal_of = |dots: &[f64]| {
            let width = dots.len().isqrt();
            (0..width)
                .map(|i| dots[i * width + i])
                .collect::<Vec<f64>>()
        };
        let tile = |block: usize| {
            let frames = self.block(block);
            self.dot_tile(&frames, &frames)
        };
        if keep {
            let tiles: Vec<Vec<f64>> = (0..self.blocks()).into_par_iter().map(tile).collect();
            self.squared_norms = tiles.iter().flat_map(|dots| diagonal_of(dots)).collect();
            self.diagonal_tiles = tiles;
        } else {
            // Only each tile's diagonal is kept: 8 bytes per frame, not TILE × 8.
            self.squared_norms = (0..self.blocks())
                .into_par_iter()
                .flat_map_iter(|block| diagonal_of(&tile(block)))
                .collect();
        }
    }

    /// The dot products of tile (row_block, column_block): kept for a diagonal tile when
    /// [`Self::diagonal_dots`] kept them, else from [`Self::dot_tile`].
    fn tile_dots(&self, row_block: usize, column_block: usize) -> Vec<f64> {
        match self.diagonal_tiles.get(row_block) {
            Some(dots) if row_block == column_block => dots.clone(),
            _ => self.dot_tile(&self.block(row_block), &self.block(column_block)),
        }
    }

    /// Where frame `frame`'s triangles `start..start + DEPTH` (fewer in the last chunk) are:
    /// the block of frame `frame` is the same stretch of memory as in frame-major order, and
    /// inside it chunk after chunk, each its frames × depth values, frame-major.
    fn chunk_offset(&self, frame: usize, start: usize) -> usize {
        let n = self.triangles;
        let block_start = frame / TILE * TILE;
        let block_frames = TILE.min(self.frames - block_start);
        let depth = chunk_depth(n).min(n - start);
        block_start * n + block_frames * start + (frame - block_start) * depth
    }

    /// M, the number of frames.
    pub fn frames(&self) -> usize {
        self.frames
    }

    /// N, the number of triangles.
    pub fn triangles(&self) -> usize {
        self.triangles
    }

    /// Number of tile blocks along each side: ⌈M / TILE⌉.
    pub fn blocks(&self) -> usize {
        self.frames.div_ceil(TILE)
    }

    /// The frames of block `block`.
    pub fn block(&self, block: usize) -> Range<usize> {
        block * TILE..((block + 1) * TILE).min(self.frames)
    }

    /// The block holding frame `frame`.
    pub fn block_of(frame: usize) -> usize {
        frame / TILE
    }

    /// D_f on tile (row_block, column_block), with row_block ≤ column_block. Entries below the
    /// diagonal of a diagonal tile are not meaningful; the diagonal is exactly 0.
    pub fn distance_tile(&self, row_block: usize, column_block: usize) -> Tile {
        let (rows, columns) = (self.block(row_block), self.block(column_block));
        let mut values = self.squared_distance_tile(row_block, column_block);
        values.iter_mut().for_each(|v| *v = v.sqrt());
        Tile {
            rows,
            columns,
            values,
        }
    }

    /// D_f on tile (row_block, column_block), row_block ≤ column_block, written into its
    /// rows (`rows[a]`: the tile's columns of the row block's a-th frame), every entry of
    /// them: the values of [`Self::distance_tile`] for p < q, and 0 for q ≤ p. The dot
    /// products go through `dots`, a buffer the caller keeps from tile to tile (a diagonal
    /// tile's kept ones are read where they are), and the square roots read them from there,
    /// so writing the tile is that pass.
    fn distances_into(
        &self,
        (row_block, column_block): (usize, usize),
        rows: Vec<&mut [MaybeUninit<f64>]>,
        dots: &mut Vec<f64>,
        widened: Option<&[Vec<f64>]>,
    ) {
        let (frames, columns) = (self.block(row_block), self.block(column_block));
        let c = columns.len();
        let dots: &[f64] = match self.diagonal_tiles.get(row_block) {
            Some(kept) if row_block == column_block => kept,
            _ => {
                // Every entry read below is written first (a GEMM replaces them; a diagonal
                // tile's, those with q ≥ p), so what an earlier tile left is never seen, and
                // the buffer is only ever lengthened (zeroed once, not once per tile).
                let length = frames.len() * c;
                if dots.len() < length {
                    dots.resize(length, 0.0);
                }
                let dots = &mut dots[..length];
                match widened {
                    Some(panels) => self.dots_of_widened(panels, (row_block, column_block), dots),
                    None => self.dots_into(&frames, &columns, dots, c),
                }
                dots
            }
        };
        debug_assert!(rows.len() == frames.len() && dots.len() == frames.len() * c);
        for ((p, row), products) in frames.zip(rows).zip(dots.chunks_exact(c.max(1))) {
            debug_assert_eq!(row.len(), c);
            let first = (p + 1).saturating_sub(columns.start).min(c);
            row[..first].fill(MaybeUninit::new(0.0));
            let own = self.squared_norms[p];
            let norms = &self.squared_norms[columns.start + first..columns.end];
            distances_from_dots(&mut row[first..], &products[first..], own, norms);
        }
    }

    /// What tile (row_block, column_block)'s GEMM costs, in products per triangle: 0 for a
    /// diagonal tile whose dot products are kept, half its square for another diagonal one.
    fn tile_work(&self, row_block: usize, column_block: usize) -> usize {
        let area = self.block(row_block).len() * self.block(column_block).len();
        if row_block != column_block {
            area
        } else if row_block < self.diagonal_tiles.len() {
            0
        } else {
            area / 2
        }
    }

    /// D_f² on a tile: (‖y_p‖² + ‖y_q‖²) − 2 y_p·y_q, clamped at 0, and 0 where p = q;
    /// row-major. Every term is symmetric in p and q (the sum of the norms commutes, and each
    /// dot product is accumulated in the same order whichever frame is the row), so the value
    /// depends on the two frames alone, not on where the pair sits in the tiling.
    fn squared_distance_tile(&self, row_block: usize, column_block: usize) -> Vec<f64> {
        let (rows, columns) = (self.block(row_block), self.block(column_block));
        let mut dots = self.tile_dots(row_block, column_block);
        let c = columns.len();
        for (i, p) in rows.clone().enumerate() {
            let row = &mut dots[i * c..(i + 1) * c];
            for (value, q) in row.iter_mut().zip(columns.clone()) {
                *value = if p == q {
                    0.0
                } else {
                    squared_distance(self.squared_norms[p], self.squared_norms[q], *value)
                };
            }
        }
        dots
    }

    /// The dot products y_p·y_q of a tile, row-major: [`Self::dots_into`] a buffer of its own.
    fn dot_tile(&self, rows: &Range<usize>, columns: &Range<usize>) -> Vec<f64> {
        let mut dots = vec![0.0; rows.len() * columns.len()];
        self.dots_into(rows, columns, &mut dots, columns.len());
        dots
    }

    /// The dot products y_p·y_q of a tile into `out`, at `(p − rows.start) * stride + (q −
    /// columns.start)`: single-threaded GEMMs over fixed chunks of [`DEPTH`] triangles,
    /// widened and centred, accumulated in chunk order. A diagonal tile gets only its
    /// entries q ≥ p. The values do not depend on `stride` (the kernel sums in registers
    /// and stores or adds each chunk's sum the same way), so a tile written straight into
    /// the dense matrix equals the tile computed alone.
    fn dots_into(
        &self,
        rows: &Range<usize>,
        columns: &Range<usize>,
        out: &mut [f64],
        stride: usize,
    ) {
        let n = self.triangles;
        let (r, c) = (rows.len(), columns.len());
        let (mut left, mut right) = (Vec::new(), Vec::new());
        // A diagonal tile multiplies a panel by itself: widened once, used as both operands.
        let diagonal = rows == columns;
        for start in (0..n).step_by(chunk_depth(n)) {
            let depth = chunk_depth(n).min(n - start);
            self.widen(rows, start, depth, &mut left);
            if !diagonal {
                self.widen(columns, start, depth, &mut right);
            }
            let right = if diagonal { &left } else { &right };
            let accumulate = if start == 0 {
                Accum::Replace
            } else {
                Accum::Add
            };
            panel_product(
                &left,
                right,
                depth,
                (r, c),
                (out, stride),
                accumulate,
                diagonal,
            );
        }
    }

    /// [`Self::dots_into`] of an off-diagonal tile when N fits one chunk, row-major with rows
    /// as long as the tile's, from each block's frames widened and centred once (`panels`,
    /// [`Self::widened_frames`]) instead of panels widened for this tile: the same operands,
    /// so the same values.
    fn dots_of_widened(
        &self,
        panels: &[Vec<f64>],
        (row_block, column_block): (usize, usize),
        out: &mut [f64],
    ) {
        let shape = (self.block(row_block).len(), self.block(column_block).len());
        let (left, right) = (&panels[row_block], &panels[column_block]);
        let n = self.triangles;
        panel_product(left, right, n, shape, (out, shape.1), Accum::Replace, false);
    }

    /// Each block's frames widened to `f64` and centred, frame after frame (its frames × N),
    /// when N fits one chunk of a tile's GEMM ([`chunk_depth`]): each block's panel is then
    /// widened once for the dense matrix instead of once per tile it takes part in (30 panels
    /// for Face2's 15 off-diagonal tiles before). `None` for more triangles, whose M × N `f64`
    /// values would take twice the strains' memory.
    fn widened_frames(&self) -> Option<Vec<Vec<f64>>> {
        let n = self.triangles;
        if n > SINGLE_CHUNK {
            return None;
        }
        let panel = |block: usize| {
            let frames = self.block(block);
            let mut panel = Vec::with_capacity(frames.len() * n);
            self.widen(&frames, 0, n, &mut panel);
            panel
        };
        Some((0..self.blocks()).into_par_iter().map(panel).collect())
    }

    /// Triangles `start..start + depth` of each frame in `frames`, widened to `f64` and
    /// centred (y = s̄ − mean), frame after frame.
    fn widen(&self, frames: &Range<usize>, start: usize, depth: usize, out: &mut Vec<f64>) {
        out.clear();
        for frame in frames.clone() {
            out.extend(self.centred(frame, start, depth));
        }
    }

    /// Triangles `start..start + depth` of `frame`, widened to `f64` and centred.
    fn centred(&self, frame: usize, start: usize, depth: usize) -> impl Iterator<Item = f64> + '_ {
        debug_assert!(start + depth <= self.triangles);
        let mean = &self.mean[start..start + depth];
        let row = &self.values[self.chunk_offset(frame, start)..][..depth];
        row.iter().zip(mean).map(|(&v, m)| f64::from(v) - m)
    }

    /// The largest D_f² of an off-diagonal tile, equal to the largest entry of
    /// [`Self::squared_distance_tile`], without storing the squares.
    fn largest_square_off_diagonal(&self, rows: &Range<usize>, columns: &Range<usize>) -> f64 {
        let dots = self.dot_tile(rows, columns);
        let c = columns.len();
        let norms = &self.squared_norms[columns.clone()];
        let mut best = 0.0f64;
        for (i, p) in rows.clone().enumerate() {
            let own = self.squared_norms[p];
            for (&dot, &norm) in dots[i * c..(i + 1) * c].iter().zip(norms) {
                best = best.max(squared_distance(own, norm, dot));
            }
        }
        best
    }

    /// The upper tiles (row_block ≤ column_block) of the grid.
    fn upper_tiles(&self) -> Vec<(usize, usize)> {
        let blocks = self.blocks();
        (0..blocks)
            .flat_map(|i| (i..blocks).map(move |j| (i, j)))
            .collect()
    }

    /// max D_f over all pairs, storing no tile: by [`Self::max_dissimilarity_pruned`] when
    /// its bounds rule out at least half of the tiles, else by
    /// [`Self::max_dissimilarity_all_tiles`] (which then wastes no time on ordering). Both
    /// give the same value.
    pub fn max_dissimilarity(&self) -> f64 {
        self.max_dissimilarity_reporting(&Silent)
    }

    /// [`Self::max_dissimilarity`], reporting [`Stage::FrameDissimilarity`] tile by tile to
    /// `progress` (tiles ruled out count as done).
    pub fn max_dissimilarity_reporting(&self, progress: &dyn Progress) -> f64 {
        self.max_dissimilarity_search(progress).value
    }

    /// max D_f over all pairs, and how many tiles the bounds let it skip. Each tile's bound
    /// is the smaller of the triangle inequality's from the block centres and, where the
    /// frames have more than 4k values, the low-rank bound of [`LowRankBounds`]. Tiles whose
    /// bound is below a real pair's distance (the block centres', and the far pair that two
    /// sweeps on the coordinates find) cannot hold the maximum and are never computed; when
    /// they are at least half, or the low-rank bounds are in use, the rest are computed in
    /// decreasing order of their bound until the bound falls below the best found, else all
    /// in parallel. Exact either way: the same value as the dense matrix.
    pub fn max_dissimilarity_search(&self, progress: &dyn Progress) -> MaximumSearch {
        let bounds = self.tile_bounds();
        let tiles = bounds.len();
        progress.start(Stage::FrameDissimilarity, tiles as u64);
        let low_rank = (self.blocks() >= LOW_RANK_BLOCKS)
            .then(|| LowRankBounds::new(self))
            .flatten();
        // Pairs of block starts, and the far pair of the sweeps on the coordinates, are real
        // pairs: the largest of their distances is a lower bound of the maximum.
        let centres = bounds.iter().map(|b| b.centres).fold(0.0, f64::max);
        let far = low_rank.as_ref().map_or(0.0, |low_rank| {
            let (p, q) = low_rank.far_pair();
            self.direct_distance(p, q)
        });
        let floor = centres.max(far) * (1.0 - 1e-9);
        let mut open: Vec<TileBound> = bounds.into_iter().filter(|b| b.bound >= floor).collect();
        if let Some(low_rank) = &low_rank {
            // Only the tiles that the triangle bounds leave open need the low-rank bound.
            open.par_iter_mut().for_each(|b| {
                b.bound = b.bound.min(low_rank.tile_bound(b.tile.0, b.tile.1));
            });
            open.retain(|b| b.bound >= floor);
        }
        progress.advance((tiles - open.len()) as u64);
        let (value, computed) = if 2 * open.len() <= tiles || low_rank.is_some() {
            self.max_over_bounded_tiles(open, progress)
        } else {
            let tiles: Vec<(usize, usize)> = open.iter().map(|b| b.tile).collect();
            self.max_over_listed_tiles(&tiles, progress)
        };
        MaximumSearch {
            value,
            tiles,
            computed,
            patterns: low_rank.map_or(0, |l| l.patterns()),
        }
    }

    /// The largest D_f over these tiles (i ≤ j), all computed in parallel storing none, and
    /// their number; `progress` advances by one per tile.
    fn max_over_listed_tiles(
        &self,
        tiles: &[(usize, usize)],
        progress: &dyn Progress,
    ) -> (f64, usize) {
        let largest_square = tiles
            .par_iter()
            .map(|&(i, j)| {
                let square = self.tile_largest_square(i, j);
                progress.advance(1);
                square
            })
            .reduce(|| 0.0, f64::max);
        // sqrt is monotone and correctly rounded: the root of the largest square is the
        // largest of the roots that the tiles would give.
        (largest_square.sqrt(), tiles.len())
    }

    /// max D_f over all pairs, every tile in parallel, storing no tile.
    pub fn max_dissimilarity_all_tiles(&self) -> f64 {
        self.max_over_all_tiles(&Silent)
    }

    /// [`Self::max_dissimilarity_all_tiles`], advancing `progress` by one per tile.
    fn max_over_all_tiles(&self, progress: &dyn Progress) -> f64 {
        self.max_over_listed_tiles(&self.upper_tiles(), progress).0
    }

    /// The largest canonical D_f² of tile (i, j), i ≤ j, over its pairs p < q.
    fn tile_largest_square(&self, i: usize, j: usize) -> f64 {
        let (rows, columns) = (self.block(i), self.block(j));
        if i != j {
            return self.largest_square_off_diagonal(&rows, &columns);
        }
        // Only the pairs p < q: the entries below the diagonal swap the roles of p and q,
        // and so round differently from the canonical value.
        let squares = self.squared_distance_tile(i, j);
        let width = columns.len();
        (0..rows.len())
            .flat_map(|a| (a + 1..width).map(move |b| (a, b)))
            .map(|(a, b)| squares[a * width + b])
            .fold(0.0, f64::max)
    }

    /// max D_f as [`Self::max_dissimilarity`], skipping tiles that the triangle inequality
    /// rules out: with r_I the largest distance of block I's frames from its first frame c_I,
    /// every pair of tile (I, J) has D_f ≤ D(c_I, c_J) + r_I + r_J. Tiles are computed in
    /// order of that bound until the bound falls below the best value found. Exact (the
    /// bounds get a margin for rounding), and faster only where blocks are tight compared
    /// with the spread of the whole sequence; see BENCHMARKS.md.
    pub fn max_dissimilarity_pruned(&self) -> f64 {
        self.max_over_bounded_tiles(self.tile_bounds(), &Silent).0
    }

    /// For every upper tile, D(c_I, c_J) and the bound D(c_I, c_J) + r_I + r_J (with a margin
    /// for rounding).
    fn tile_bounds(&self) -> Vec<TileBound> {
        let bounds = TileBounds::new(self);
        self.upper_tiles()
            .into_par_iter()
            .map(|(i, j)| {
                let centres = bounds.centres(i, j);
                TileBound {
                    bound: bounds.range_from(centres, i, j).1,
                    centres,
                    tile: (i, j),
                }
            })
            .collect()
    }

    /// The largest D_f of these tiles, in decreasing order of their bound until the bound
    /// falls below the best found, and how many were computed. Tiles ruled out are
    /// reported to `progress` as done.
    fn max_over_bounded_tiles(
        &self,
        bounds: Vec<TileBound>,
        progress: &dyn Progress,
    ) -> (f64, usize) {
        let tiles = bounds.into_iter().map(|b| (b.tile, b.bound)).collect();
        // The root of each tile's largest square: sqrt is monotone and correctly rounded, so
        // the largest root is the root of the largest square.
        largest_in_bound_order(
            tiles,
            |i, j| self.tile_largest_square(i, j).sqrt(),
            progress,
        )
    }

    /// For every block, the largest distance of its frames from its first frame (its
    /// centre), by [`Self::direct_distance`]: with it, every D_f of tile (I, J) lies within
    /// D(c_I, c_J) ± (r_I + r_J) by the triangle inequality.
    pub(crate) fn block_radii(&self) -> Vec<f64> {
        (0..self.blocks())
            .into_par_iter()
            .map(|b| {
                let centre = b * TILE;
                self.block(b)
                    .map(|p| self.direct_distance(p, centre))
                    .fold(0.0, f64::max)
            })
            .collect()
    }

    /// y_p = s̄^p − mean, N values (for bounds, not for decisions).
    pub(crate) fn centred_frame(&self, p: usize) -> Vec<f64> {
        let n = self.triangles;
        let mut out = Vec::with_capacity(n);
        for start in (0..n).step_by(chunk_depth(n)) {
            let depth = chunk_depth(n).min(n - start);
            let values = &self.values[self.chunk_offset(p, start)..][..depth];
            out.extend(
                values
                    .iter()
                    .zip(&self.mean[start..start + depth])
                    .map(|(&v, m)| f64::from(v) - m),
            );
        }
        out
    }

    /// ‖y_p − y_q‖ by its definition (for bounds, not for decisions).
    pub(crate) fn direct_distance(&self, p: usize, q: usize) -> f64 {
        let n = self.triangles;
        (0..n)
            .step_by(chunk_depth(n))
            .fold(0.0, |sum, start| {
                let depth = chunk_depth(n).min(n - start);
                let a = &self.values[self.chunk_offset(p, start)..][..depth];
                let b = &self.values[self.chunk_offset(q, start)..][..depth];
                a.iter().zip(b).fold(sum, |sum, (&x, &y)| {
                    sum + (f64::from(x) - f64::from(y)).powi(2)
                })
            })
            .sqrt()
    }

    /// max D_f(m, n) over m in `rows`, n in `columns` (rows entirely before columns).
    pub fn max_over_rectangle(&self, rows: Range<usize>, columns: Range<usize>) -> f64 {
        let bounds = TileBounds::new(self);
        self.max_over_rectangle_bounded(rows, columns, &bounds)
    }

    /// [`Self::max_over_rectangle`] with precomputed bounds.
    pub fn max_over_rectangle_bounded(
        &self,
        rows: Range<usize>,
        columns: Range<usize>,
        bounds: &TileBounds,
    ) -> f64 {
        let row_blocks = Self::block_of(rows.start)..=Self::block_of(rows.end - 1);
        let column_blocks = Self::block_of(columns.start)..=Self::block_of(columns.end - 1);
        let tiles: Vec<(usize, usize)> = row_blocks
            .flat_map(|i| column_blocks.clone().map(move |j| (i, j)))
            .collect();
        self.max_over_tiles(tiles, bounds, |p, q| {
            rows.contains(&p) && columns.contains(&q)
        })
    }

    /// D_s(p, q) from tiles on demand: max D_f over every pair of frames in [p, q] (eq. 3).
    pub fn max_over_window(&self, p: usize, q: usize, bounds: &TileBounds) -> f64 {
        if q <= p {
            return 0.0;
        }
        let blocks = Self::block_of(p)..=Self::block_of(q);
        let tiles: Vec<(usize, usize)> = blocks
            .clone()
            .flat_map(|i| blocks.clone().filter(move |&j| j >= i).map(move |j| (i, j)))
            .collect();
        self.max_over_tiles(tiles, bounds, |m, n| m >= p && n <= q && m < n)
    }

    /// The largest D_f(m, n) with `inside(m, n)` over these tiles (i ≤ j; m in block i, n in
    /// block j), in decreasing order of their upper bound until the bound falls below the
    /// best found; tiles of identical frames count 0 without arithmetic.
    fn max_over_tiles(
        &self,
        tiles: Vec<(usize, usize)>,
        bounds: &TileBounds,
        inside: impl Fn(usize, usize) -> bool + Sync,
    ) -> f64 {
        let bounded = tiles
            .into_iter()
            .map(|(i, j)| ((i, j), bounds.range(i, j).1))
            .collect();
        let largest_inside = |i: usize, j: usize| {
            if bounds.is_zero(i, j) {
                return 0.0;
            }
            let tile = bounds.tile(i, j);
            let mut largest = 0.0f64;
            for m in tile.rows.clone() {
                for n in tile.columns.clone() {
                    if inside(m, n) {
                        largest = largest.max(tile.get(m, n));
                    }
                }
            }
            largest
        };
        largest_in_bound_order(bounded, largest_inside, &Silent).0
    }

    /// The dense M × M matrix of D_f, from every upper tile (the tiles in parallel, each
    /// writing its own part of its rows); its lower triangle is not stored
    /// ([`SymmetricMatrix::into_square`] writes it).
    pub fn dense(&self) -> SymmetricMatrix {
        self.dense_reporting(&Silent)
    }

    /// [`Self::dense`], advancing `progress` by one per tile of [`Stage::FrameDissimilarity`].
    pub fn dense_reporting(&self, progress: &dyn Progress) -> SymmetricMatrix {
        let frames = self.frames;
        let blocks = self.blocks();
        progress.start(
            Stage::FrameDissimilarity,
            (blocks * (blocks + 1) / 2) as u64,
        );
        let widened = self.widened_frames();
        let fill = |mut tiles: Vec<TileRows<'_, MaybeUninit<f64>>>| {
            // Each thread takes the next tile when it is free, the largest GEMMs first (popped
            // from the end) and the kept diagonal tiles last, so the threads finish within
            // about one tile of each other. With the row blocks as the tasks, one thread had
            // at least 7.25 of Face2's 13.75 tiles of work (BENCHMARKS.md, session 19).
            tiles.sort_by_key(|&(i, j, _)| self.tile_work(i, j));
            let queue = Mutex::new(tiles);
            (0..rayon::current_num_threads())
                .into_par_iter()
                .for_each(|_| {
                    let mut dots = Vec::new();
                    while let Some((i, j, rows)) = next_tile(&queue) {
                        self.distances_into((i, j), rows, &mut dots, widened.as_deref());
                        progress.advance(1);
                    }
                });
        };
        // SAFETY: every tile is taken from the queue by a thread that runs until the queue
        // is empty, and `distances_into` writes every entry of the tile's rows.
        unsafe { SymmetricMatrix::from_tiles(frames, fill) }
    }
}

/// The next tile of a queue that several threads take from (the lock held only for the pop).
fn next_tile<T>(queue: &Mutex<Vec<T>>) -> Option<T> {
    queue.lock().expect("no panic holds the queue").pop()
}

/// The dot products of two widened panels (`depth` values a frame, frame after frame: r
/// frames on the left, c on the right) into `out`, row-major r × c with rows `stride` apart,
/// replacing or adding to what is there; only the entries q ≥ p when `diagonal` (the two
/// panels are one).
fn panel_product(
    left: &[f64],
    right: &[f64],
    depth: usize,
    (r, c): (usize, usize),
    (out, stride): (&mut [f64], usize),
    accumulate: Accum,
    diagonal: bool,
) {
    // Each frame's chunk is one column of a depth × frames column-major matrix; the
    // product is stored column-major c × r (column stride `stride`), i.e. row-major
    // r × c.
    let product = MatMut::from_column_major_slice_with_stride_mut(out, c, r, stride);
    let (lhs, rhs) = (
        MatRef::from_column_major_slice(right, depth, c).transpose(),
        MatRef::from_column_major_slice(left, depth, r),
    );
    if diagonal {
        // A symmetric rank-k update: only the entries q ≥ p (the lower triangle of
        // this column-major product), half the work.
        triangular::matmul(
            product,
            BlockStructure::TriangularLower,
            accumulate,
            lhs,
            BlockStructure::Rectangular,
            rhs,
            BlockStructure::Rectangular,
            1.0,
            Par::Seq,
        );
    } else {
        matmul(product, accumulate, lhs, rhs, 1.0, Par::Seq);
    }
    crate::dissimilarity::avx_transition::clear_upper_state();
}

/// The largest `evaluate(i, j)` over tiles given with an upper bound of their values: in
/// decreasing order of the bound, a few tiles at a time in parallel, until the next bound is
/// below the best found. Returns it and the number of tiles evaluated; `progress` advances
/// by every tile, evaluated or ruled out.
fn largest_in_bound_order(
    mut tiles: Vec<((usize, usize), f64)>,
    evaluate: impl Fn(usize, usize) -> f64 + Sync,
    progress: &dyn Progress,
) -> (f64, usize) {
    tiles.sort_by(|a, b| b.1.total_cmp(&a.1));
    let batch = 4 * rayon::current_num_threads();
    let (mut best, mut done, mut computed) = (0.0f64, 0, 0);
    for chunk in tiles.chunks(batch) {
        if chunk[0].1 < best {
            break;
        }
        let open: Vec<(usize, usize)> = chunk
            .iter()
            .filter(|&&(_, bound)| bound >= best)
            .map(|&(tile, _)| tile)
            .collect();
        computed += open.len();
        let found = open
            .par_iter()
            .map(|&(i, j)| evaluate(i, j))
            .reduce(|| 0.0, f64::max);
        best = best.max(found);
        progress.advance(chunk.len() as u64);
        done += chunk.len();
    }
    progress.advance((tiles.len() - done) as u64);
    (best, computed)
}

/// Each dot product y_p·y_q of a row (`dots`) gives D_f(p, q) = √[`squared_distance`] in
/// `out`, from ‖y_p‖² (`own`) and each ‖y_q‖² (`norms`, one per value).
///
/// Compiled for baseline x86-64 and for AVX2, chosen at run time (`multiversion`): four
/// square roots per instruction instead of two (this loop had 5.6 % of `perf`'s samples of
/// the whole method on Face2-size in session 18, against 48 % for the GEMMs). Square roots,
/// sums and products are correctly rounded IEEE operations, never fused here, so the values
/// are the same.
#[multiversion::multiversion(targets("x86_64+avx2+fma"))]
fn distances_from_dots(out: &mut [MaybeUninit<f64>], dots: &[f64], own: f64, norms: &[f64]) {
    debug_assert!(out.len() == dots.len() && out.len() == norms.len());
    for ((value, &dot), &norm) in out.iter_mut().zip(dots).zip(norms) {
        *value = MaybeUninit::new(squared_distance(own, norm, dot).sqrt());
    }
}

/// D_f² from the two squared norms and the dot product: (a + b) − 2·dot, clamped at 0.
/// Symmetric in a and b bit for bit, because floating-point addition commutes.
#[inline]
fn squared_distance(a: f64, b: f64, dot: f64) -> f64 {
    ((a + b) - 2.0 * dot).max(0.0)
}

/// Bounds on the D_f of every tile from the block centres and radii: with c_I a block's first
/// frame and r_I the largest distance of its frames from c_I, every D_f of tile (I, J) lies
/// in D(c_I, c_J) ± (r_I + r_J), widened by a margin for the rounding of both routes.
pub struct TileBounds<'a> {
    vectors: &'a FrameVectors,
    radius: Vec<f64>,
    /// Tiles computed for on-demand maxima, kept for the next query (the merge asks about
    /// neighbouring segments, which share tiles); emptied when it holds [`CACHED_TILES`].
    cache: std::sync::Mutex<std::collections::HashMap<(usize, usize), std::sync::Arc<Tile>>>,
    /// Absolute rounding margin: the Gram route's error near 0 grows with √N.
    slack: f64,
}

impl<'a> TileBounds<'a> {
    /// The radii of every block of `vectors`.
    pub fn new(vectors: &'a FrameVectors) -> Self {
        Self {
            vectors,
            radius: vectors.block_radii(),
            slack: 1e-7 * (vectors.triangles().max(1) as f64).sqrt(),
            cache: Default::default(),
        }
    }

    /// Tile (i, j), from the cache or computed (and then kept).
    pub fn tile(&self, i: usize, j: usize) -> std::sync::Arc<Tile> {
        if let Some(tile) = self
            .cache
            .lock()
            .expect("no panic holds the cache")
            .get(&(i, j))
        {
            return tile.clone();
        }
        let tile = std::sync::Arc::new(self.vectors.distance_tile(i, j));
        let mut cache = self.cache.lock().expect("no panic holds the cache");
        if cache.len() >= CACHED_TILES {
            cache.clear();
        }
        cache.insert((i, j), tile.clone());
        tile
    }

    /// (lower, upper) bounds, with margins, on every D_f of tile (i, j).
    pub fn range(&self, i: usize, j: usize) -> (f64, f64) {
        self.range_from(self.centres(i, j), i, j)
    }

    /// The distance of blocks i and j's first frames: a real pair of frames.
    pub fn centres(&self, i: usize, j: usize) -> f64 {
        self.vectors.direct_distance(i * TILE, j * TILE)
    }

    /// [`Self::range`] from the centres' distance, already known.
    pub fn range_from(&self, centres: f64, i: usize, j: usize) -> (f64, f64) {
        let spread = self.radius[i] + self.radius[j];
        let lower = (centres - spread) * (1.0 - 1e-6) - self.slack;
        let upper = (centres + spread) * (1.0 + 1e-6) + self.slack;
        (lower, upper)
    }

    /// Whether every frame of blocks i and j is bit-identical to one frame: the tile is 0.
    pub fn is_zero(&self, i: usize, j: usize) -> bool {
        self.radius[i] == 0.0 && self.radius[j] == 0.0 && self.centres(i, j) == 0.0
    }
}

/// Rearranges frame-major values (frames × `triangles`) in place into the chunked layout of
/// `FrameVectors::chunk_offset`, one block of [`TILE`] frames at a time through one
/// block-sized scratch buffer (TILE × N values; freed before the matrices are made).
fn into_chunks(values: &mut [f32], triangles: usize) {
    let n = triangles;
    if n <= chunk_depth(n) {
        return; // One chunk: the layouts coincide.
    }
    let mut scratch = Vec::with_capacity(TILE * n);
    for block in values.chunks_mut(TILE * n) {
        let block_frames = block.len() / n;
        scratch.clear();
        scratch.extend_from_slice(block);
        let mut at = 0;
        for start in (0..n).step_by(chunk_depth(n)) {
            let depth = chunk_depth(n).min(n - start);
            for frame in 0..block_frames {
                block[at..at + depth].copy_from_slice(&scratch[frame * n + start..][..depth]);
                at += depth;
            }
        }
    }
}

/// Eq. (2): the dense M × M frame dissimilarities of normalised strains (M frames × N
/// triangles), kept as their upper triangle ([`SymmetricMatrix::into_square`] gives the
/// full matrix). Zero diagonal, squared distances that rounding makes negative clamped to 0.
///
/// ```
/// use deformseg::descriptor::strain::StrainMatrix;
/// let normalised = StrainMatrix::from_frame_major(2, 2, vec![1.0, 1.0, 1.0, 0.0]);
/// let df = deformseg::dissimilarity::frame::frame_dissimilarity(&normalised);
/// assert!((df.get(0, 1) - 1.0).abs() < 1e-12);
/// assert_eq!(df.get(1, 1), 0.0);
/// ```
pub fn frame_dissimilarity(normalised: &StrainMatrix) -> SymmetricMatrix {
    FrameVectors::new(normalised.clone()).dense()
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
                .map(|(&a, &b)| (f64::from(a) - f64::from(b)).powi(2))
                .sum();
            distances.set(p, q, squared.sqrt());
        }
    }
    distances
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::progress::record::Recorded;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random_strains(rng: &mut ChaCha8Rng, frames: usize, triangles: usize) -> StrainMatrix {
        let values = (0..frames * triangles)
            .map(|_| rng.random_range(0.0..1.0))
            .collect();
        StrainMatrix::from_frame_major(frames, triangles, values)
    }

    #[test]
    fn tiles_written_into_the_dense_matrix_equal_tiles_computed_alone() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        // One chunk of triangles (the dense matrix from panels widened once) and several
        // (panels widened per tile).
        for (frames, triangles) in [(300, 7), (600, DEPTH + 13), (520, SINGLE_CHUNK + 40)] {
            let vectors = FrameVectors::new(random_strains(&mut rng, frames, triangles));
            assert_eq!(
                vectors.widened_frames().is_some(),
                triangles <= SINGLE_CHUNK
            );
            let dense = vectors.dense();
            for i in 0..vectors.blocks() {
                for j in i..vectors.blocks() {
                    let tile = vectors.distance_tile(i, j);
                    for p in tile.rows.clone() {
                        for q in tile.columns.clone().filter(|&q| q > p) {
                            assert_eq!(dense.get(p, q).to_bits(), tile.get(p, q).to_bits());
                        }
                    }
                }
            }
            assert!((0..frames).all(|p| dense.get(p, p) == 0.0));
            // Diagonal tiles computed again, as for inputs of more than 128 blocks, whose
            // diagonal dot products are not kept.
            let mut unkept = vectors.clone();
            unkept.diagonal_tiles.clear();
            assert_eq!(unkept.tile_work(0, 0), TILE * TILE / 2);
            assert_eq!(unkept.dense(), dense);
        }
    }

    #[test]
    fn gram_route_equals_direct_route() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for (frames, triangles) in [(1, 5), (2, 1), (17, 40), (90, 333), (300, 7)] {
            let strains = random_strains(&mut rng, frames, triangles);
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
    fn chunked_layout_gives_every_block_and_chunk_its_own_values() {
        // Several blocks (the last partial) and several chunks (the last partial).
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let (frames, triangles) = (2 * TILE + 37, 2 * DEPTH + 13);
        let strains = random_strains(&mut rng, frames, triangles);
        let vectors = FrameVectors::new(strains.clone());
        let dense = vectors.dense();
        for p in (0..frames).step_by(23) {
            for q in (0..frames).step_by(5) {
                let direct: f64 = strains
                    .frame(p)
                    .iter()
                    .zip(strains.frame(q))
                    .map(|(&a, &b)| (f64::from(a) - f64::from(b)).powi(2))
                    .sum::<f64>()
                    .sqrt();
                // Same values, same order of the sum: identical, not merely close.
                assert_eq!(vectors.direct_distance(p, q), direct, "({p}, {q})");
                assert!((dense.get(p, q) - direct).abs() < 1e-10, "({p}, {q})");
            }
        }
    }

    #[test]
    fn tile_maximum_and_rectangles_equal_the_dense_matrix() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let vectors = FrameVectors::new(random_strains(&mut rng, 2 * TILE + 37, 9));
        let dense = vectors.dense();
        assert_eq!(vectors.max_dissimilarity(), dense.max());
        assert_eq!(vectors.max_dissimilarity_all_tiles(), dense.max());
        assert_eq!(vectors.max_dissimilarity_pruned(), dense.max());
        for (rows, columns) in [(0..3, 3..9), (250..260, 260..600), (10..511, 511..549)] {
            let mut expected = 0.0f64;
            for p in rows.clone() {
                for q in columns.clone() {
                    expected = expected.max(dense.get(p, q));
                }
            }
            assert_eq!(vectors.max_over_rectangle(rows, columns), expected);
        }
    }

    #[test]
    fn pruned_maximum_equals_all_tiles_on_a_drifting_sequence() {
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        let (frames, triangles) = (5 * TILE + 11, 4);
        let mut values = vec![0.0; frames * triangles];
        for p in 1..frames {
            for t in 0..triangles {
                values[p * triangles + t] =
                    values[(p - 1) * triangles + t] + rng.random_range(-0.01..0.011);
            }
        }
        let vectors = FrameVectors::new(StrainMatrix::from_frame_major(frames, triangles, values));
        assert_eq!(
            vectors.max_dissimilarity_pruned(),
            vectors.max_dissimilarity_all_tiles()
        );
        assert_eq!(vectors.max_dissimilarity(), vectors.dense().max());
        // Tiles the bounds rule out are reported as done: the count still reaches 21.
        let recorded = Recorded::default();
        let maximum = vectors.max_dissimilarity_reporting(&recorded);
        assert_eq!(maximum, vectors.max_dissimilarity_all_tiles());
        let stages = recorded.stages.into_inner().unwrap();
        assert_eq!(stages, vec![(Stage::FrameDissimilarity, 21, 21)]);
    }

    /// Frames that repeat with a period that does not divide the tile, so copies of one pair
    /// fall in diagonal and off-diagonal tiles, at every position inside a tile, in either
    /// order (p < q and q < p).
    #[test]
    fn the_same_two_frames_give_bit_identical_dissimilarity_in_every_tile() {
        let mut rng = ChaCha8Rng::seed_from_u64(21);
        let (period, copies) = (37, 20);
        for triangles in [7, DEPTH + 45] {
            let pattern = random_strains(&mut rng, period, triangles);
            let values: Vec<f32> = (0..copies)
                .flat_map(|_| pattern.as_slice().to_vec())
                .collect();
            let frames = period * copies;
            let vectors =
                FrameVectors::new(StrainMatrix::from_frame_major(frames, triangles, values));
            let dense = vectors.dense();
            for p in 0..frames {
                for q in 0..frames {
                    let (a, b) = (p % period, q % period);
                    assert_eq!(
                        dense.get(p, q).to_bits(),
                        dense.get(a, b).to_bits(),
                        "N = {triangles}: ({p}, {q}) against ({a}, {b})"
                    );
                    assert_eq!(dense.get(p, q).to_bits(), dense.get(b, a).to_bits());
                }
            }
            // The maximum over tiles sees the same values too.
            assert_eq!(vectors.max_dissimilarity_all_tiles(), dense.max());
        }
    }

    #[test]
    fn identical_frames_have_zero_dissimilarity() {
        let frame: Vec<f32> = (0..1000).map(|i| (i as f32 * 0.37).sin().abs()).collect();
        let values = [frame.clone(), frame].concat();
        let strains = StrainMatrix::from_frame_major(2, 1000, values);
        assert_eq!(frame_dissimilarity(&strains).get(0, 1), 0.0);
    }
}
