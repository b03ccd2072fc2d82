//! Choosing θ1: learned from labelled sequences (the paper's future work), or unsupervised.
//!
//! The segmentation depends on θ1 only through which windows satisfy D_s < ρ = θ1 · max D_s,
//! so it can change only where ρ crosses a value of D_s. With v_0 = 0 < v_1 < … < v_L the
//! distinct values of D_s, every θ1 in (v_k / max, v_{k+1} / max] gives the segmentation of
//! the windows with D_s ≤ v_k. [`sweep`] computes the segmentation of each such interval
//! once, in parallel, so any function of it (F1 against truth, the number of segments) is
//! known exactly for every θ1 in (0, 1], without a grid.

use rayon::prelude::*;
use serde::Serialize;

use crate::dissimilarity::symmetric::SymmetricMatrix;
use crate::error::Result;
use crate::evaluation::metrics::score;
use crate::params::ValidParams;
use crate::pipeline::{Analysis, Reference, analyse_reporting};
use crate::progress::Progress;
use crate::segmenter::paper::algorithm1::{boundaries, reaches, segment_by_reach};
use crate::segmenter::paper::merge::merge_short_segments;
use crate::segmenter::paper::tie::ties;
use crate::sequence::FrameSource;

/// The θ1 interval (low, high] over which the segmentation is `boundaries`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ThetaInterval {
    /// Exclusive lower end.
    pub low: f64,
    /// Inclusive upper end.
    pub high: f64,
    /// The boundaries (merge of short segments included).
    pub boundaries: Vec<usize>,
}

/// Every distinct segmentation over θ1 in (0, 1], with its interval, in increasing θ1.
/// `min_frames` is θ2 · M.
pub fn sweep(within: &SymmetricMatrix, min_frames: f64) -> Vec<ThetaInterval> {
    let max = within.max();
    let frames = within.size();
    if frames == 0 || max <= 0.0 {
        return vec![ThetaInterval {
            low: 0.0,
            high: 1.0,
            boundaries: if frames == 0 { Vec::new() } else { vec![0] },
        }];
    }
    let clusters = value_clusters(&distinct_values(within));
    clusters
        .par_windows(2)
        .map(|pair| {
            // D_s ≤ (largest of cluster k)  ⟺  D_s < next_up(that value).
            let rho = pair[0].1.next_up();
            let reach = reaches(within, rho);
            let segments = segment_by_reach(&reach, |p, q| within.get(p, q));
            let merged = merge_short_segments(segments, within, min_frames);
            ThetaInterval {
                low: pair[0].1 / max,
                high: pair[1].0 / max,
                boundaries: boundaries(&merged),
            }
        })
        .collect()
}

/// Sorted distinct values grouped into clusters of ties ([`crate::segmenter::paper::tie`]): each value within
/// a tie of the cluster's smallest joins it. Returns (smallest, largest) per cluster. A θ1
/// whose ρ falls inside a cluster would be decided by rounding, so the sweep's intervals lie
/// between clusters only.
fn value_clusters(values: &[f64]) -> Vec<(f64, f64)> {
    let mut clusters: Vec<(f64, f64)> = Vec::new();
    for &value in values {
        match clusters.last_mut() {
            Some(last) if ties(last.0, value) => last.1 = value,
            _ => clusters.push((value, value)),
        }
    }
    clusters
}

/// The distinct values of D_s above the diagonal, with 0, sorted.
fn distinct_values(within: &SymmetricMatrix) -> Vec<f64> {
    let frames = within.size();
    let mut values: Vec<f64> = (0..frames)
        .into_par_iter()
        .flat_map_iter(|p| {
            let row = within.upper_row(p);
            let mut distinct: Vec<f64> = row.to_vec();
            distinct.dedup();
            distinct
        })
        .collect();
    values.par_sort_unstable_by(f64::total_cmp);
    values.dedup();
    values
}

/// The best θ1 interval for labelled sequences and the mean F1 over all intervals.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ThetaFit {
    /// The one value to use: inside `best`, away from both ends, with the fewest decimal
    /// digits that keep it there ([`theta_inside`]); `segment --theta1` at this value gives
    /// the fitted segmentations.
    pub theta1: f64,
    /// The widest of the intervals with the highest mean F1: (low, high].
    pub best: (f64, f64),
    /// The mean F1 there.
    pub f1: f64,
    /// The mean F1 as a step function of θ1: (low, high, F1), increasing θ1, adjacent steps
    /// with equal F1 joined.
    pub curve: Vec<(f64, f64, f64)>,
}

/// One labelled sequence for [`fit_sequences`]: its frames, its true boundaries (first frames
/// of segments, starting with 0) and the parameters to analyse it with (θ2, the descriptor,
/// and the rounding floor of its precision).
pub type Labelled<'a> = (&'a dyn FrameSource, &'a [usize], ValidParams);

/// Learns θ1 from labelled sequences: each is analysed once on the dense path, its θ1
/// intervals found by [`sweep`], and [`fit`] takes the θ1 of the best mean F1 at
/// `tolerance` frames. What `deformseg fit-theta` and the Python package's `fit_theta` run.
pub fn fit_sequences(
    labelled: &[Labelled<'_>],
    tolerance: usize,
    progress: &dyn Progress,
) -> Result<ThetaFit> {
    let mut sequences = Vec::with_capacity(labelled.len());
    for (source, truth, params) in labelled {
        let params = params.dense();
        let analysis = analyse_reporting(*source, &Reference::Frame(0), &params, progress)?;
        let within = analysis
            .within_segment
            .as_ref()
            .expect("the dense path keeps D_s");
        let intervals = sweep(within, params.theta2() * analysis.frames() as f64);
        sequences.push((intervals, truth.to_vec(), analysis.frames()));
    }
    Ok(fit(&sequences, tolerance))
}

/// The θ1 that maximises the mean F1 (±`tolerance` frames) over labelled sequences: for
/// each, its sweep and its true boundaries.
pub fn fit(sequences: &[(Vec<ThetaInterval>, Vec<usize>, usize)], tolerance: usize) -> ThetaFit {
    // Per sequence, F1 on each of its intervals.
    let steps: Vec<Vec<(f64, f64, f64)>> = sequences
        .iter()
        .map(|(intervals, truth, frames)| {
            intervals
                .iter()
                .map(|i| {
                    (
                        i.low,
                        i.high,
                        score(&i.boundaries, truth, *frames, tolerance).f1,
                    )
                })
                .collect()
        })
        .collect();
    // Breakpoints of every sequence together; the mean F1 is constant between them.
    let mut cuts: Vec<f64> = steps.iter().flatten().map(|s| s.1).collect();
    cuts.push(0.0);
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    let mut curve: Vec<(f64, f64, f64)> = Vec::new();
    for pair in cuts.windows(2) {
        let (low, high) = (pair[0], pair[1]);
        let mean = steps.iter().map(|s| f1_at(s, high)).sum::<f64>() / steps.len().max(1) as f64;
        match curve.last_mut() {
            Some(last) if last.2 == mean => last.1 = high,
            _ => curve.push((low, high, mean)),
        }
    }
    let top = curve.iter().map(|c| c.2).fold(f64::NEG_INFINITY, f64::max);
    let best = curve
        .iter()
        .filter(|c| c.2 == top)
        .max_by(|a, b| (a.1 - a.0).total_cmp(&(b.1 - b.0)))
        .copied()
        .unwrap_or((0.0, 1.0, 0.0));
    ThetaFit {
        theta1: theta_inside(best.0, best.1),
        best: (best.0, best.1),
        f1: best.2,
        curve,
    }
}

/// A θ1 to print and use for the interval (low, high]: the value with the fewest significant
/// digits in its middle half. The interval's ends are ratios D_s / max D_s; at an end itself,
/// ρ = θ1 · max D_s can round across the D_s value that ends the interval and give another
/// segmentation, but the middle half is at least a quarter of the interval from either end,
/// and the sweep's intervals are wider than a tie (1e-9 relative), far wider than rounding.
///
/// ```
/// use deformseg::evaluation::fit_theta::theta_inside;
/// assert_eq!(theta_inside(0.680642, 0.683322), 0.682);
/// assert_eq!(theta_inside(0.5, 1.0), 0.8);
/// ```
pub fn theta_inside(low: f64, high: f64) -> f64 {
    let quarter = 0.25 * (high - low);
    let (from, to) = (low + quarter, high - quarter);
    let middle = 0.5 * (low + high);
    for digits in 1..=17 {
        let scale = 10f64.powi(digits);
        // Nearest to the middle first, then its neighbours at this precision.
        let centre = (middle * scale).round();
        for step in [0.0, -1.0, 1.0] {
            let candidate = (centre + step) / scale;
            if candidate >= from && candidate <= to && candidate > 0.0 && candidate <= 1.0 {
                return candidate;
            }
        }
    }
    middle
}

/// F1 of a step function at θ (in (low, high] of one step).
fn f1_at(steps: &[(f64, f64, f64)], theta: f64) -> f64 {
    steps
        .iter()
        .find(|s| theta > s.0 && theta <= s.1)
        .map_or(0.0, |s| s.2)
}

/// The unsupervised choice: the middle of the widest θ1 interval over which the number of
/// segments stays the same, among those with at least 2 segments and at most M/2 (one
/// segment, or nearly one per frame, says nothing about the motion), as [`theta_inside`]
/// gives it. Falls back to 0.8.
pub fn auto_theta1(intervals: &[ThetaInterval], frames: usize) -> f64 {
    let mut runs: Vec<(f64, f64, usize)> = Vec::new();
    for i in intervals {
        let count = i.boundaries.len();
        match runs.last_mut() {
            Some(last) if last.2 == count => last.1 = i.high,
            _ => runs.push((i.low, i.high, count)),
        }
    }
    runs.into_iter()
        .filter(|r| r.2 >= 2 && r.2 <= (frames / 2).max(2))
        .max_by(|a, b| (a.1 - a.0).total_cmp(&(b.1 - b.0)))
        .map_or(crate::params::DEFAULT_THETA1, |r| theta_inside(r.0, r.1))
}

/// Runs the method with θ1 chosen by [`auto_theta1`] (on the dense matrices): the analysis
/// and the θ1 it used. `progress` hears of the long stages (see [`crate::progress`]).
pub fn analyse_with_auto_theta1(
    source: &dyn FrameSource,
    reference: &Reference,
    params: &ValidParams,
    progress: &dyn Progress,
) -> Result<(Analysis, f64)> {
    let dense = params.dense();
    let first = analyse_reporting(source, reference, &dense, progress)?;
    let within = first
        .within_segment
        .as_ref()
        .expect("the dense path keeps D_s");
    let intervals = sweep(within, dense.theta2() * first.frames() as f64);
    let theta1 = auto_theta1(&intervals, first.frames());
    let chosen = dense.with_theta1(theta1)?;
    let analysis = first
        .resegmented(&chosen)
        .expect("the dense path keeps D_s");
    Ok((analysis, theta1))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dissimilarity::matrix::SquareMatrix;
    use crate::dissimilarity::within_segment::within_segment_dissimilarity;
    use crate::segmenter::paper::algorithm1::temporal_segmentation;

    fn within_of_blocks() -> SymmetricMatrix {
        // Three blocks; the first two closer (0.5) than the third (1.0).
        let labels = [0, 0, 0, 0, 1, 1, 1, 2, 2, 2, 2, 2];
        let mut df = SquareMatrix::zeros(12);
        for p in 0..12 {
            for q in 0..12 {
                let value = match (labels[p], labels[q]) {
                    (a, b) if a == b => 0.1 * (p.abs_diff(q) as f64 / 12.0),
                    (0, 1) | (1, 0) => 0.5,
                    _ => 1.0,
                };
                if p != q {
                    df.set(p, q, value);
                }
            }
        }
        within_segment_dissimilarity(&SymmetricMatrix::from_upper(df))
    }

    #[test]
    fn sweep_matches_algorithm_1_at_every_theta() {
        let within = within_of_blocks();
        let intervals = sweep(&within, 0.0);
        assert_eq!(intervals.first().unwrap().low, 0.0);
        assert_eq!(intervals.last().unwrap().high, 1.0);
        for i in &intervals {
            for theta in [i.high, 0.5 * (i.low + i.high)] {
                let direct = boundaries(&temporal_segmentation(&within, theta * within.max()));
                assert_eq!(direct, i.boundaries, "θ1 = {theta}");
            }
        }
    }

    #[test]
    fn fit_finds_the_interval_that_gives_the_truth() {
        let within = within_of_blocks();
        let intervals = sweep(&within, 0.0);
        let fit = fit(&[(intervals.clone(), vec![0, 4, 7], 12)], 0);
        assert_eq!(fit.f1, 1.0);
        // Between 0.5 and 1.0 the first two blocks merge; at or below 0.5 they are apart.
        assert!(
            fit.best.1 <= 0.5 && fit.best.0 < fit.best.1,
            "{:?}",
            fit.best
        );
        let theta = 0.5 * (fit.best.0 + fit.best.1);
        let direct = boundaries(&temporal_segmentation(&within, theta * within.max()));
        assert_eq!(direct, vec![0, 4, 7]);
        assert!(auto_theta1(&intervals, 12) > 0.0);
    }
}
