//! Long sequences with a per-segment penalty: the DP on overlapping chunks of every frame.
//!
//! A penalised partition is additive, argmin Σ (C(segment) + β), so a boundary far from a
//! chunk's ends does not depend on the frames beyond them. The M frames are cut into chunks
//! of [`super::KernelParams::dp_frames`] frames, consecutive chunks overlapping by a quarter
//! of that; each chunk is segmented on every frame, exactly as a short sequence is, with the
//! bandwidth of the whole sequence (the median distance over at most 2,000 evenly spaced
//! frames) so that β means the same in every chunk; and each chunk keeps the boundaries of
//! its middle, from half the overlap after its start to half the overlap before its end (the
//! first chunk from frame 0, the last to frame M). A segment longer than a chunk is never cut
//! at a chunk's edge: each chunk sees one segment there and has no boundary to keep.
//!
//! Time O(M / L · L²) for chunks of L frames (each chunk's penalised optimum directly, as
//! [`super::penalised_partition::penalised_partition()`] finds it), memory O(L²) per
//! thread, whatever M: 10⁵ frames of short segments are segmented at full resolution, where
//! every r-th frame would lose every segment shorter than r.

use rayon::prelude::*;

use super::gram::{KernelKind, into_kernel, median_distance};
use super::rest_placement::{Part, pass_through_rest_in_parts};
use super::slope_heuristic::Selection;
use super::unpaid_boundaries::{Paid, drop_unpaid};
use super::{
    KernelParams, KernelSegmentation, penalised_starts, placed_at_rest, rows, strengths, transition,
};
use crate::descriptor::strain::StrainMatrix;
use crate::dissimilarity::frame::frame_dissimilarity;

/// Segments the normalised frames (M × N, M > `params.dp_frames`) chunk by chunk, with β.
pub fn segment(normalised: &StrainMatrix, params: &KernelParams, beta: f64) -> KernelSegmentation {
    let (embedded, sizes) = params
        .embedding
        .view_and_sizes(normalised, params.needs_sizes());
    let frames = embedded.frames();
    let (length, overlap) = chunk_length_and_overlap(params);
    let bandwidth = bandwidth(&embedded, params);
    let starts = chunk_starts(frames, params);
    let kept: Vec<(Vec<usize>, usize)> = starts
        .par_iter()
        .map(|&start| {
            let end = (start + length).min(frames);
            let keep_from = if start == 0 { 0 } else { start + overlap / 2 };
            let keep_to = if end == frames {
                frames
            } else {
                end - overlap / 2
            };
            chunk(
                &embedded,
                start..end,
                keep_from..keep_to,
                params,
                bandwidth,
                beta,
            )
        })
        .collect();
    let max_segments = kept.iter().map(|k| k.1).max().unwrap_or(1);
    let mut raw: Vec<usize> = std::iter::once(0)
        .chain(kept.into_iter().flat_map(|k| k.0))
        .collect();
    raw.sort_unstable();
    raw.dedup();
    // Transitions are folded on the whole sequence, against its own median segment.
    let folded = transition::collapse(&raw, frames, params.transition_ratio);
    let paid = paid(&embedded, folded, length, params, bandwidth, beta);
    let (boundaries, moved_to_rest, through_rest) = placed_at_rest(
        paid.boundaries.clone(),
        sizes.as_deref(),
        params.rest_placement,
    );
    // The strengths measured on the way hold unless a boundary moved to rest.
    let strengths = if boundaries == paid.boundaries {
        paid.strengths
    } else {
        (1..boundaries.len())
            .into_par_iter()
            .map(|i| local_strength(&embedded, &boundaries, i, length, params, bandwidth))
            .collect()
    };
    let dropped_unpaid = paid.dropped;
    KernelSegmentation {
        selection: Selection {
            segments: boundaries.len(),
            constants: (beta, 0.0),
        },
        boundaries,
        strengths,
        bandwidth,
        max_segments,
        decimation: 1,
        chunk_frames: length,
        moved_to_rest,
        clips_back_to_back: false,
        placed_at_cuts: 0,
        embedding: params.embedding,
        through_rest,
        moved_to_blend_middles: 0,
        split_at_oscillations: 0,
        moved_from_hold_edges: 0,
        dropped_unpaid,
    }
}

/// `folded` without the boundaries that do not pay β, each measured on its neighbouring
/// segments cut to `length / 2` frames ([`local_strength`]), when `params` ask for it
/// ([`super::unpaid_boundaries`]; otherwise a bar of 0 drops nothing), with the strengths
/// of those left.
fn paid(
    embedded: &StrainMatrix,
    folded: Vec<usize>,
    length: usize,
    params: &KernelParams,
    bandwidth: f64,
    beta: f64,
) -> Paid {
    let bar = if params.unpaid_boundaries { beta } else { 0.0 };
    drop_unpaid(folded, bar, |boundaries, i| {
        local_strength(embedded, boundaries, i, length, params, bandwidth)
    })
}

/// Chunks segmented by [`sampled_through_rest`] at most.
pub const SAMPLED_CHUNKS: usize = 4;

/// Whether a long sequence's boundaries with `params.embedding` pass through rest
/// ([`pass_through_rest_in_parts`]), judged on at most [`SAMPLED_CHUNKS`] of its chunks,
/// evenly spread, each segmented whole with β and its transitions folded, instead of on the
/// whole sequence: so that a long sequence that is no face pays for its second embedding's
/// pass and a few chunks, not for two whole passes.
pub fn sampled_through_rest(normalised: &StrainMatrix, params: &KernelParams, beta: f64) -> bool {
    let (embedded, sizes) = params.embedding.view_and_sizes(normalised, true);
    let sizes = sizes.expect("sizes were asked for");
    let frames = embedded.frames();
    let (length, _) = chunk_length_and_overlap(params);
    let bandwidth = bandwidth(&embedded, params);
    let starts = chunk_starts(frames, params);
    let sampled: Vec<usize> = if starts.len() <= SAMPLED_CHUNKS {
        starts
    } else {
        (0..SAMPLED_CHUNKS)
            .map(|k| starts[k * (starts.len() - 1) / (SAMPLED_CHUNKS - 1)])
            .collect()
    };
    let parts: Vec<(Vec<usize>, usize)> = sampled
        .par_iter()
        .map(|&start| {
            let end = (start + length).min(frames);
            let (found, _) = chunk(&embedded, start..end, start..end, params, bandwidth, beta);
            let local: Vec<usize> = std::iter::once(0)
                .chain(found.iter().map(|b| b - start))
                .collect();
            let folded = transition::collapse(&local, end - start, params.transition_ratio);
            // Only the boundaries are read here: without step 5's drop, no strength is
            // measured.
            let kept = if params.unpaid_boundaries {
                let chunk_frames = rows(&embedded, start..end);
                paid(&chunk_frames, folded, length, params, bandwidth, beta).boundaries
            } else {
                folded
            };
            let boundaries = kept.into_iter().map(|b| b + start).collect();
            (boundaries, end)
        })
        .collect();
    let parts: Vec<Part> = parts
        .iter()
        .map(|(boundaries, end)| Part {
            boundaries,
            end: *end,
        })
        .collect();
    pass_through_rest_in_parts(&parts, &sizes)
}

/// Frames per chunk, and by how many consecutive chunks overlap.
pub(crate) fn chunk_length_and_overlap(params: &KernelParams) -> (usize, usize) {
    let length = params.dp_frames.max(8);
    (length, length / 4)
}

/// The first frame of every chunk of a sequence of `frames`.
fn chunk_starts(frames: usize, params: &KernelParams) -> Vec<usize> {
    let (length, overlap) = chunk_length_and_overlap(params);
    (0..)
        .map(|c| c * (length - overlap))
        .take_while(|&start| start == 0 || start + overlap < frames)
        .collect()
}

/// The whole sequence's bandwidth: the median distance over at most a chunk's length of
/// evenly spaced frames (0 for the linear kernel).
fn bandwidth(embedded: &StrainMatrix, params: &KernelParams) -> f64 {
    let frames = embedded.frames();
    let (length, _) = chunk_length_and_overlap(params);
    match params.kernel {
        KernelKind::Gaussian => median_distance(&frame_dissimilarity(&rows(
            embedded,
            (0..frames).step_by(frames.div_ceil(length).max(1)),
        ))),
        KernelKind::Linear => 0.0,
    }
}

/// The strength of boundary `i` ([`super::strengths`]) on its neighbouring segments, each cut
/// to at most `length / 2` frames from it, so that a segment of 50,000 frames costs no
/// 50,000² kernel: exact when both are shorter.
pub(crate) fn local_strength(
    embedded: &StrainMatrix,
    boundaries: &[usize],
    i: usize,
    length: usize,
    params: &KernelParams,
    bandwidth: f64,
) -> f64 {
    let at = boundaries[i];
    let before = boundaries[i - 1].max(at.saturating_sub(length / 2));
    let after = boundaries
        .get(i + 1)
        .copied()
        .unwrap_or(embedded.frames())
        .min(at + length / 2);
    let local = rows(embedded, before..after);
    let kernel = into_kernel(frame_dissimilarity(&local), params.kernel, bandwidth);
    strengths(&kernel, &[0, at - before])[0]
}

/// One chunk's boundaries inside `keep` (sequence frame numbers), and its K_max.
fn chunk(
    embedded: &StrainMatrix,
    frames: std::ops::Range<usize>,
    keep: std::ops::Range<usize>,
    params: &KernelParams,
    bandwidth: f64,
    beta: f64,
) -> (Vec<usize>, usize) {
    let local = rows(embedded, frames.clone());
    let kernel = into_kernel(frame_dissimilarity(&local), params.kernel, bandwidth);
    let starts = penalised_starts(&kernel, params, beta);
    let kept = starts
        .into_iter()
        .skip(1)
        .map(|b| b + frames.start)
        .filter(|b| keep.contains(b))
        .collect();
    (kept, params.capped_max_segments(local.frames()))
}
