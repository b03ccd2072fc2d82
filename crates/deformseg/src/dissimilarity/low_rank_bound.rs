//! Upper bounds on D_f from a few principal patterns, which let the all-pairs maximum of
//! D_f (for ρ = θ1 · max D_s) skip almost every tile where the frames lie near a
//! low-dimensional subspace, as an animation's poses do.
//!
//! With P the N × k matrix of the k leading principal patterns of the centred frame vectors
//! y (orthonormal columns), a_p = Pᵀ y_p its coordinates and r_p = y_p − P a_p the rest,
//! r_p ⟂ P and so, for every pair,
//!
//! ‖y_p − y_q‖² = ‖a_p − a_q‖² + ‖r_p − r_q‖² ≤ ‖a_p − a_q‖² + (‖r_p‖ + ‖r_q‖)².
//!
//! The bound of a tile is the largest of these over its pairs: a GEMM of depth k instead of
//! N. On the demo creature (300 triangles), 16 patterns leave residuals of a hundredth of
//! the diameter, and the bounds rule out all but a handful of 76,636 tiles at 100,000 frames
//! (BENCHMARKS.md). Where the frames fill many dimensions (noise), the bounds rule out
//! little and the search computes the tiles it would have anyway, having spent k / N more.
//!
//! The bounds are rigorous, not estimates: the patterns are orthonormalised again after the
//! eigendecomposition, the part of each r_p that rounding leaves inside P is measured and
//! added, and every bound gets the margins of the triangle-inequality bounds
//! ([`super::frame::TileBounds`]) for the rounding of both routes.

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatMut, MatRef, Par};
use rayon::prelude::*;

use crate::dissimilarity::frame::{FrameVectors, TILE};
use crate::principal_patterns::principal_patterns;

/// Patterns kept: k. The bound's GEMM is k / N of D_f's.
pub const PATTERNS: usize = 16;

/// Frames the patterns are fitted on at most (every r-th frame of longer inputs).
const FITTED_FRAMES: usize = 2000;

/// Per frame, its coordinates on the leading principal patterns of the centred frame
/// vectors and the size of what they leave out, arranged so that one GEMM gives a tile's
/// bounds: with n_p = ‖a_p‖² + ‖r_p‖², the left vector (a_p, ‖r_p‖, n_p, 1) times the right
/// vector (−2 a_q, 2 ‖r_q‖, 1, n_q) is ‖a_p − a_q‖² + (‖r_p‖ + ‖r_q‖)².
#[derive(Debug, Clone)]
pub struct LowRankBounds {
    /// k, the patterns kept (fewer than [`PATTERNS`] when the rank is lower).
    patterns: usize,
    /// The left vectors, M × (k + 3), frame-major.
    left: Vec<f64>,
    /// The right vectors, M × (k + 3), frame-major.
    right: Vec<f64>,
    /// The largest n_p of each block: the GEMM's rounding is below (k + 3) ulp of
    /// n_p + n_q.
    block_sizes: Vec<f64>,
    /// The largest ‖Pᵀ r_p‖ (rounding's part of r_p inside P): the cross term
    /// 2 (a_p − a_q)·Pᵀ(r_p − r_q) that the bound adds back is at most 4 ‖a_p − a_q‖ × this.
    leak: f64,
    /// Absolute rounding margin, as [`super::frame::TileBounds`]'s.
    slack: f64,
}

impl LowRankBounds {
    /// The coordinates and residuals of every frame of `vectors`; `None` when N ≤ 4k, where
    /// the bound would cost as much as D_f itself.
    pub fn new(vectors: &FrameVectors) -> Option<Self> {
        let (frames, width) = (vectors.frames(), vectors.triangles());
        if width <= 4 * PATTERNS || frames < 2 {
            return None;
        }
        let basis = orthonormal_patterns(vectors);
        let patterns = basis.nrows();
        if patterns == 0 {
            return None;
        }
        let blocks: Vec<Projected> = (0..vectors.blocks())
            .into_par_iter()
            .map(|block| project(vectors, block, basis.as_ref()))
            .collect();
        let depth = patterns + 3;
        let (mut left, mut right) = (Vec::with_capacity(frames * depth), Vec::new());
        right.reserve(frames * depth);
        let mut block_sizes = Vec::with_capacity(blocks.len());
        for block in &blocks {
            let mut largest = 0.0f64;
            for (a, &rest) in block
                .coordinates
                .chunks_exact(patterns)
                .zip(&block.residuals)
            {
                let size = a.iter().map(|v| v * v).sum::<f64>() + rest * rest;
                largest = largest.max(size);
                left.extend(a.iter().copied().chain([rest, size, 1.0]));
                right.extend(a.iter().map(|v| -2.0 * v).chain([2.0 * rest, 1.0, size]));
            }
            block_sizes.push(largest);
        }
        Some(Self {
            patterns,
            left,
            right,
            block_sizes,
            leak: blocks.iter().map(|b| b.leak).fold(0.0, f64::max),
            slack: 1e-7 * (width as f64).sqrt(),
        })
    }

    /// k, the patterns the bounds use.
    pub fn patterns(&self) -> usize {
        self.patterns
    }

    /// Two frames far apart, by two sweeps on the coordinates: the frame farthest from frame
    /// 0, then the frame farthest from it. Their distance is a lower bound of the maximum.
    pub fn far_pair(&self) -> (usize, usize) {
        let first = self.farthest_from(0);
        (first, self.farthest_from(first))
    }

    /// The frame whose coordinates are farthest from frame `from`'s.
    fn farthest_from(&self, from: usize) -> usize {
        let (k, depth) = (self.patterns, self.patterns + 3);
        let origin = &self.left[from * depth..from * depth + k];
        self.left
            .par_chunks_exact(depth)
            .enumerate()
            .map(|(p, a)| {
                let apart: f64 = a[..k]
                    .iter()
                    .zip(origin)
                    .map(|(x, y)| (x - y).powi(2))
                    .sum();
                (apart, p)
            })
            .reduce(
                || (f64::NEG_INFINITY, 0),
                |a, b| {
                    if b.0 > a.0 || (b.0 == a.0 && b.1 < a.1) {
                        b
                    } else {
                        a
                    }
                },
            )
            .1
    }

    /// An upper bound on D_f(p, q) over p in block `row_block`, q in block `column_block`
    /// (blocks of [`TILE`] frames), with margins for rounding.
    pub fn tile_bound(&self, row_block: usize, column_block: usize) -> f64 {
        let depth = self.patterns + 3;
        let frames = self.left.len() / depth;
        let range = |block: usize| block * TILE..((block + 1) * TILE).min(frames);
        let (rows, columns) = (range(row_block), range(column_block));
        let (r, c) = (rows.len(), columns.len());
        let mut squares = vec![0.0; r * c];
        // Column-major c × r product: each frame's vector is one column of a depth × frames
        // matrix.
        matmul(
            MatMut::from_column_major_slice_mut(&mut squares, c, r),
            Accum::Replace,
            MatRef::from_column_major_slice(
                &self.right[columns.start * depth..columns.end * depth],
                depth,
                c,
            )
            .transpose(),
            MatRef::from_column_major_slice(
                &self.left[rows.start * depth..rows.end * depth],
                depth,
                r,
            ),
            1.0,
            Par::Seq,
        );
        crate::dissimilarity::avx_transition::clear_upper_state();
        let largest = largest(&squares).max(0.0)
            + 1e-13 * (self.block_sizes[row_block] + self.block_sizes[column_block]);
        let bound = (largest + 4.0 * largest.sqrt() * self.leak).sqrt();
        bound * (1.0 + 1e-6) + self.slack
    }
}

/// The largest of `values`, eight lanes at a time.
fn largest(values: &[f64]) -> f64 {
    let mut lanes = [f64::NEG_INFINITY; 8];
    let mut chunks = values.chunks_exact(8);
    for chunk in &mut chunks {
        for (lane, &v) in lanes.iter_mut().zip(chunk) {
            *lane = lane.max(v);
        }
    }
    chunks
        .remainder()
        .iter()
        .chain(&lanes)
        .copied()
        .fold(f64::NEG_INFINITY, f64::max)
}

/// One block's frames on the patterns.
struct Projected {
    /// a_p, frames × k.
    coordinates: Vec<f64>,
    /// ‖r_p‖ per frame.
    residuals: Vec<f64>,
    /// The largest ‖P r_p‖.
    leak: f64,
}

/// Block `block`'s centred frames Y (frames × N) on the patterns P (k × N): A = Y Pᵀ,
/// R = Y − A P, and the rows' ‖R‖ and ‖R Pᵀ‖, by GEMMs.
fn project(vectors: &FrameVectors, block: usize, basis: MatRef<'_, f64>) -> Projected {
    let frames: Vec<Vec<f64>> = vectors
        .block(block)
        .map(|p| vectors.centred_frame(p))
        .collect();
    let y = Mat::<f64>::from_fn(frames.len(), basis.ncols(), |i, j| frames[i][j]);
    let a = &y * basis.transpose();
    let rest = &y - &a * basis;
    let leak = &rest * basis.transpose();
    crate::dissimilarity::avx_transition::clear_upper_state();
    let row_norm = |m: &Mat<f64>, i: usize| {
        (0..m.ncols())
            .map(|j| m[(i, j)].powi(2))
            .sum::<f64>()
            .sqrt()
    };
    Projected {
        coordinates: (0..a.nrows())
            .flat_map(|i| (0..a.ncols()).map(move |j| (i, j)))
            .map(|(i, j)| a[(i, j)])
            .collect(),
        residuals: (0..rest.nrows()).map(|i| row_norm(&rest, i)).collect(),
        leak: (0..leak.nrows())
            .map(|i| row_norm(&leak, i))
            .fold(0.0, f64::max),
    }
}

/// The leading principal patterns of the centred frame vectors (fitted on at most
/// [`FITTED_FRAMES`] frames), k × N, orthonormalised by two passes of Gram–Schmidt so that
/// PᵀP = I to rounding.
fn orthonormal_patterns(vectors: &FrameVectors) -> Mat<f64> {
    let (frames, width) = (vectors.frames(), vectors.triangles());
    let step = frames.div_ceil(FITTED_FRAMES).max(1);
    let fitted: Vec<Vec<f64>> = (0..frames)
        .step_by(step)
        .collect::<Vec<_>>()
        .into_par_iter()
        .map(|p| vectors.centred_frame(p))
        .collect();
    let rows = Mat::<f64>::from_fn(fitted.len(), width, |i, j| fitted[i][j]);
    let basis = principal_patterns(rows.as_ref(), PATTERNS);
    let mut kept: Vec<Vec<f64>> = Vec::new();
    for pattern in basis.chunks_exact(width) {
        let mut v = pattern.to_vec();
        for _ in 0..2 {
            for u in &kept {
                let along: f64 = v.iter().zip(u).map(|(a, b)| a * b).sum();
                v.iter_mut().zip(u).for_each(|(a, b)| *a -= along * b);
            }
        }
        let size = v.iter().map(|a| a * a).sum::<f64>().sqrt();
        if size > 0.5 {
            v.iter_mut().for_each(|a| *a /= size);
            kept.push(v);
        }
    }
    Mat::from_fn(kept.len(), width, |i, j| kept[i][j])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::descriptor::strain::StrainMatrix;
    use crate::progress::Silent;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// `frames` × `triangles` values: `factors` smooth latent signals mixed into every
    /// triangle, plus noise of `noise` (0 for exactly low-rank frames; with `factors` = 0,
    /// uniform noise alone fills every dimension).
    fn frames(
        seed: u64,
        frames: usize,
        triangles: usize,
        factors: usize,
        noise: f32,
    ) -> FrameVectors {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mixing: Vec<f32> = (0..factors * triangles)
            .map(|_| rng.random_range(-1.0..1.0))
            .collect();
        let mut values = Vec::with_capacity(frames * triangles);
        for p in 0..frames {
            let latent: Vec<f32> = (0..factors)
                .map(|f| ((p as f32) * 0.01 * (f + 1) as f32).sin())
                .collect();
            for t in 0..triangles {
                let signal: f32 = (0..factors)
                    .map(|f| latent[f] * mixing[f * triangles + t])
                    .sum();
                values.push(0.5 + 0.1 * signal + noise * rng.random_range(-1.0f32..1.0));
            }
        }
        FrameVectors::new(StrainMatrix::from_frame_major(frames, triangles, values))
    }

    #[test]
    fn every_tile_bound_holds_for_low_rank_and_for_full_rank_frames() {
        for vectors in [
            frames(1, 3 * TILE + 7, 80, 5, 1e-4),
            frames(2, 3 * TILE + 7, 80, 0, 0.5),
        ] {
            let bounds = LowRankBounds::new(&vectors).expect("80 values are more than 4k");
            for i in 0..vectors.blocks() {
                for j in i..vectors.blocks() {
                    // Entries below a diagonal tile's diagonal are not D_f values.
                    let tile = vectors.distance_tile(i, j);
                    let largest = tile
                        .rows
                        .clone()
                        .flat_map(|p| tile.columns.clone().map(move |q| (p, q)))
                        .filter(|&(p, q)| i != j || p < q)
                        .map(|(p, q)| tile.get(p, q))
                        .fold(0.0, f64::max);
                    let bound = bounds.tile_bound(i, j);
                    assert!(bound >= largest, "tile ({i}, {j}): {bound} < {largest}");
                }
            }
        }
    }

    #[test]
    fn the_search_with_low_rank_bounds_finds_the_maximum_of_every_tile() {
        let low_rank = frames(3, 9 * TILE + 5, 100, 4, 1e-5);
        let search = low_rank.max_dissimilarity_search(&Silent);
        assert_eq!(search.value, low_rank.max_dissimilarity_all_tiles());
        assert!(search.patterns > 0);
        assert!(
            search.computed * 4 < search.tiles,
            "{} of {} tiles computed",
            search.computed,
            search.tiles
        );
        let noise = frames(4, 9 * TILE + 5, 100, 0, 0.5);
        let search = noise.max_dissimilarity_search(&Silent);
        assert_eq!(search.value, noise.max_dissimilarity_all_tiles());
    }

    #[test]
    fn few_values_per_frame_use_no_low_rank_bound() {
        assert!(LowRankBounds::new(&frames(5, 300, 4 * PATTERNS, 3, 0.0)).is_none());
    }
}
