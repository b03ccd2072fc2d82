//! Boundaries that pass through rest, placed at the rest.
//!
//! A face's expressions each rise from rest and fall back to it, and the next begins there:
//! the change a person marks is the moment of rest between them. Near it both expressions are
//! faint, so with vertex noise the kernel's cost hardly changes over several frames there, and
//! the partition puts the boundary anywhere in that stretch (4–10 frames off on noisy faces).
//! The size of each frame's deformation ([`super::embedding::deformation_sizes`], smoothed
//! over five frames) has its bottom at the rest, which is where this step moves it.
//!
//! Only sequences whose boundaries do pass through rest are touched. Their sizes must vary
//! (the spread from the 10th to the 90th percentile at least [`MIN_SPREAD`] of the 90th),
//! and the boundaries found, each counted by the frames of its two segments, must have at
//! least [`SHARE_AT_REST`] of that count on boundaries with a frame within [`TEST_REACH`]
//! whose size is in the least-deformed band (the 10th percentile plus a tenth of the
//! spread), while at most [`SHARE_OF_FRAMES_AT_REST`] of all frames lie in that band (a mesh
//! that barely deforms anywhere, such as a robot of rigid parts under strain, has most frames
//! there and tells nothing). A creature's boundaries between two actions, and a character's
//! between two clips, mostly do not reach rest, and are left where they are. Each boundary
//! counts by its segments' frames, not once, because a face is at rest again and again from
//! its first frame to its last: a character that walks, runs, then idles in a pose like its
//! reference has many short segments at rest in the idle and one long stretch without rest
//! before it, and counted once each its boundaries looked like a face's (regression test
//! `a_character_at_rest_only_in_its_last_clip_is_no_face`).
//!
//! Then each boundary moves only to a strict dip: the smallest size within the reach
//! ([`REACH`] frames, or [`REACH_PER_TIME_SCALE`] times the sizes' own [`time_scale`] when
//! that is more, so that a face filmed at 60 fps may move as far in seconds as one at 30)
//! and within half the way to each neighbouring boundary must lie inside that window, at
//! least [`DIP_MARGIN`] of the spread below both of its ends, so that a plateau or a slope,
//! whose lowest frame is an end of the window, does not pull a boundary along. Last, a short
//! segment that lies mostly at rest between two others, the rest itself cut out as a
//! segment (as vertex noise makes the kernel do), becomes one boundary at its
//! least-deformed frame ([`REST_SEGMENT_LENGTH`]).
//!
//! The constants were chosen on the corpus's development split, except [`SHARE_AT_REST`]
//! (raised, see there) and [`MIN_SPREAD`] (added for a sequence of held poses, whose sizes
//! differ only by jitter); docs/results.md reports both splits with and without this step.

use super::order_statistics::{Rank, quantile, upper_median};

/// Frames each side over which a boundary may move, at least.
pub const REACH: usize = 12;

/// The reach in units of the sizes' time scale ([`time_scale`]), when that is more than
/// [`REACH`]. Chosen on the development split (session 20, a one-off harness): the time scale
/// of its faces is 6–7 frames at 30 fps and 11–14 at 60, of Fox 5; factors of 1.5, 2, 2.5, 3
/// and 4 gave faces 0.867, 0.873, 0.873, 0.873 and 0.873 against 0.853 with 12 frames
/// throughout (its 60 fps noisy face 0.47 → 0.59), creatures and robot clips unchanged
/// (their boundaries do not pass through rest, or are cuts), characters 0.801 up to 3 and
/// 0.701 at 4, where Fox's boundaries reach dips inside its clips. The smallest factor of
/// the plateau was taken.
pub const REACH_PER_TIME_SCALE: usize = 2;

/// The longest time scale [`time_scale`] looks for, in frames: it bounds the reach at
/// [`REACH_PER_TIME_SCALE`] times this, and the search's cost at this many passes over the
/// sizes, whatever the sequence's length.
pub const LONGEST_TIME_SCALE: usize = 24;

/// Frames each side in which a boundary must reach rest for the sequence's test. (The same
/// test with [`REACH`] measured alike on the development split, and worse on the validation
/// creatures, 0.78 against 0.82.)
pub const TEST_REACH: usize = 8;

/// Frames each side of the moving average of the sizes.
const SMOOTHING: usize = 2;

/// The least share of boundaries that must reach the band of rest, each boundary counted by
/// the frames of its two segments (since session 25; before, each counted once). The
/// development split gave 0.7 (its creatures reach at most 0.67, its faces 0.70–1.00); a
/// biped whose boundaries reach 0.80 with strain, and 0.40 once its motion is carried onto
/// another body, then segmented differently, so the bar stands higher, above every creature
/// seen and below every face but one (a development face at 0.70). Counted by frames, the
/// development side's 40 faces reach 0.92–1.00 and its 84 creatures at most 0.70
/// (docs/method.md, step 6), so the bar was kept.
pub const SHARE_AT_REST: f64 = 0.85;

/// The largest share of all frames that may lie in the band of rest.
pub const SHARE_OF_FRAMES_AT_REST: f64 = 0.5;

/// The band of rest above the 10th percentile of the sizes, as a share of the spread from
/// the 10th to the 90th percentile.
const REST_BAND: f64 = 0.1;

/// The least spread from the 10th to the 90th percentile of the sizes, as a share of the
/// 90th, for a sequence to have a rest distinct from its deformations.
pub const MIN_SPREAD: f64 = 0.1;

/// How far below both ends of its window a dip's bottom must be, as a share of that spread.
pub const DIP_MARGIN: f64 = 0.02;

/// A segment at rest is merged into one boundary when shorter than this share of the median
/// segment (session 12, on the development split, with the two constants below: shares 0.3,
/// 0.5, 0.75 and 1 gave faces 0.835, 0.853, 0.844 and 0.839, the longer two merging a short
/// expression of a noise-free face and a clip of Fox, characters 0.801 → 0.601).
pub const REST_SEGMENT_LENGTH: f64 = 0.5;

/// The band a segment at rest lies in: the 10th percentile of the sizes plus this share of
/// the spread (0.1, 0.2, 0.3 gave development faces 0.840, 0.853, 0.853).
pub const REST_SEGMENT_BAND: f64 = 0.25;

/// The least share of a segment's frames in [`REST_SEGMENT_BAND`] for it to be at rest (0.5
/// and 0.8 gave development faces 0.853 and 0.835 with the band 0.2).
pub const REST_SEGMENT_SHARE: f64 = 0.5;

/// `boundaries` (sorted, from 0) with those that pass through rest moved to it, given the
/// size of every frame's deformation (M values, ≥ 0). Unchanged when the sequence's
/// boundaries do not pass through rest.
///
/// ```
/// use deformseg::segmenter::kernel::rest_placement::place_at_rest;
/// // Three expressions, each rising from rest (0) and falling back; the boundaries found
/// // are 5 frames late.
/// let ramp = |t: usize| (std::f64::consts::PI * t as f64 / 40.0).sin();
/// let sizes: Vec<f64> = (0..120).map(|f| 1.0 + 10.0 * ramp(f % 40)).collect();
/// assert_eq!(place_at_rest(&[0, 45, 85], &sizes), vec![0, 40, 80]);
/// ```
pub fn place_at_rest(boundaries: &[usize], sizes: &[f64]) -> Vec<usize> {
    tested_and_placed(boundaries, sizes, true).0
}

/// Whether `boundaries` (sorted, from 0) pass through rest ([`pass_through_rest`]) and, when
/// they do and `place` asks for it, them placed at rest ([`place_at_rest`]); else them
/// unchanged. The rest is measured once for the test and the placement.
pub fn tested_and_placed(boundaries: &[usize], sizes: &[f64], place: bool) -> (Vec<usize>, bool) {
    match Rest::of(sizes).filter(|rest| rest.reached_by(boundaries)) {
        Some(rest) if place => (rest.place(boundaries), true),
        reached => (boundaries.to_vec(), reached.is_some()),
    }
}

/// Whether `boundaries` (sorted, from 0) pass through rest, by the test of the module's
/// doc, given every frame's deformation size: what [`place_at_rest`] asks before it moves
/// anything.
///
/// ```
/// use deformseg::segmenter::kernel::rest_placement::pass_through_rest;
/// // Three expressions, each rising from rest (1) to 11 and falling back.
/// let ramp = |t: usize| (std::f64::consts::PI * t as f64 / 40.0).sin();
/// let sizes: Vec<f64> = (0..120).map(|f| 1.0 + 10.0 * ramp(f % 40)).collect();
/// assert!(pass_through_rest(&[0, 40, 80], &sizes));
/// assert!(!pass_through_rest(&[0, 20, 60, 100], &sizes));
/// ```
pub fn pass_through_rest(boundaries: &[usize], sizes: &[f64]) -> bool {
    let whole = Part {
        boundaries,
        end: sizes.len(),
    };
    pass_through_rest_in_parts(&[whole], sizes)
}

/// A part of a sequence segmented apart (a sampled chunk of a long one).
#[derive(Debug, Clone, Copy)]
pub struct Part<'a> {
    /// Its boundaries, sorted, its first frame first (not itself a boundary).
    pub boundaries: &'a [usize],
    /// The frame after its last.
    pub end: usize,
}

/// [`pass_through_rest`] on parts of a sequence segmented apart (the sampled chunks of a long
/// one); the share that reaches rest is taken over the boundaries of all the parts together.
pub fn pass_through_rest_in_parts(parts: &[Part], sizes: &[f64]) -> bool {
    let Some(rest) = Rest::of(sizes) else {
        return false;
    };
    let counts = parts
        .iter()
        .map(|part| rest.reaching(part))
        .fold((0, 0), |(r, t), (a, b)| (r + a, t + b));
    enough_at_rest(counts)
}

/// Whether (reaching, total) frames' worth of boundaries reach rest by [`SHARE_AT_REST`].
fn enough_at_rest((reaching, total): (usize, usize)) -> bool {
    total > 0 && reaching as f64 >= SHARE_AT_REST * total as f64
}

/// A sequence's rest: its smoothed sizes and their band of rest.
struct Rest {
    /// The sizes, smoothed over 2 · [`SMOOTHING`] + 1 frames.
    smoothed: Vec<f64>,
    /// The 10th percentile of the smoothed sizes.
    low: f64,
    /// From their 10th to their 90th percentile.
    spread: f64,
}

impl Rest {
    /// `None` when the sizes have no rest distinct from the deformations: too few frames,
    /// sizes that hardly vary (held poses of similar strength, jitter), or more than
    /// [`SHARE_OF_FRAMES_AT_REST`] of the frames at rest.
    fn of(sizes: &[f64]) -> Option<Self> {
        let frames = sizes.len();
        if frames < 3 {
            return None;
        }
        let smoothed = moving_average(sizes, SMOOTHING);
        let percentile = |share| quantile(&smoothed, share, Rank::Below).unwrap_or(0.0);
        let (low, high) = (percentile(0.1), percentile(0.9));
        let rest = Self {
            spread: high - low,
            low,
            smoothed,
        };
        let frames_at_rest = rest.smoothed.iter().filter(|&&s| rest.holds(s)).count();
        let varied = rest.spread > MIN_SPREAD * high;
        (varied && frames_at_rest as f64 <= SHARE_OF_FRAMES_AT_REST * frames as f64).then_some(rest)
    }

    /// Each of `boundaries` (from 0) moved to the strict dip of the sizes near it, if any.
    fn place(&self, boundaries: &[usize]) -> Vec<usize> {
        let smoothed = &self.smoothed;
        // Measured here, not with the rest: the test of rest does not need it.
        let reach = REACH.max(REACH_PER_TIME_SCALE * time_scale(smoothed));
        let dips = (1..boundaries.len()).map(|i| lowest_near(boundaries, i, smoothed, reach));
        let mut placed = vec![boundaries[0]];
        for (dip, &boundary) in dips.zip(&boundaries[1..]) {
            let strict = dip.first < dip.lowest && dip.lowest < dip.last;
            let depth = smoothed[dip.first].min(smoothed[dip.last]) - smoothed[dip.lowest];
            placed.push(if strict && depth > DIP_MARGIN * self.spread {
                dip.lowest
            } else {
                boundary
            });
        }
        self.rests_merged(&placed)
    }

    /// `boundaries` (placed, from 0) with each short segment at rest between two others
    /// turned into one boundary at its least-deformed frame: the rest between two
    /// expressions, which vertex noise cuts out as a segment of its own (its frames' small
    /// deformations point every way, and the kernel groups them), is where a person marks
    /// one change. Short: under [`REST_SEGMENT_LENGTH`] of the median segment; at rest: at
    /// least [`REST_SEGMENT_SHARE`] of its frames within the wider band [`REST_SEGMENT_BAND`].
    fn rests_merged(&self, boundaries: &[usize]) -> Vec<usize> {
        let smoothed = &self.smoothed;
        let lengths: Vec<usize> = boundaries.windows(2).map(|w| w[1] - w[0]).collect();
        let median = upper_median(&lengths).unwrap_or(0) as f64;
        let band = self.low + REST_SEGMENT_BAND * self.spread;
        let mut merged = vec![boundaries[0]];
        let mut i = 1;
        while i < boundaries.len() {
            let start = boundaries[i];
            let Some(&end) = boundaries.get(i + 1) else {
                merged.push(start);
                break;
            };
            let at_rest = (start..end).filter(|&f| smoothed[f] <= band).count();
            let short = ((end - start) as f64) < REST_SEGMENT_LENGTH * median;
            if short && at_rest as f64 >= REST_SEGMENT_SHARE * (end - start) as f64 {
                let lowest = (start..end)
                    .min_by(|&a, &b| smoothed[a].total_cmp(&smoothed[b]))
                    .expect("a segment holds a frame");
                merged.push(lowest);
                i += 2;
            } else {
                merged.push(start);
                i += 1;
            }
        }
        merged
    }

    /// Whether `size` lies in the band of rest.
    fn holds(&self, size: f64) -> bool {
        size <= self.low + REST_BAND * self.spread
    }

    /// Whether `boundaries` (from 0, at least one besides it) of the whole sequence reach rest
    /// by the share [`SHARE_AT_REST`] ([`Self::reaching`]).
    fn reached_by(&self, boundaries: &[usize]) -> bool {
        let whole = Part {
            boundaries,
            end: self.smoothed.len(),
        };
        enough_at_rest(self.reaching(&whole))
    }

    /// Of `part`'s boundaries after its first, each counted by the frames of its two
    /// segments: the count of those with a frame within [`TEST_REACH`] in the band of rest,
    /// and the count of all.
    fn reaching(&self, part: &Part) -> (usize, usize) {
        let boundaries = part.boundaries;
        let end = part.end.min(self.smoothed.len());
        (1..boundaries.len())
            .map(|i| {
                let after = boundaries.get(i + 1).copied().unwrap_or(end);
                let frames = after.saturating_sub(boundaries[i - 1]);
                let near = lowest_near(boundaries, i, &self.smoothed, TEST_REACH);
                let reaches = self.holds(self.smoothed[near.lowest]);
                (if reaches { frames } else { 0 }, frames)
            })
            .fold((0, 0), |(r, t), (a, b)| (r + a, t + b))
    }
}

/// The window a boundary may move in, and its least-deformed frame.
struct Dip {
    first: usize,
    last: usize,
    lowest: usize,
}

/// The window of boundary `i`: `reach` frames each side, and no further than half the way
/// to each neighbouring boundary (the end of the sequence after the last); its smallest
/// size, the earliest of equals.
fn lowest_near(boundaries: &[usize], i: usize, sizes: &[f64], reach: usize) -> Dip {
    let frames = sizes.len();
    let (before, boundary) = (boundaries[i - 1], boundaries[i]);
    let after = boundaries.get(i + 1).copied().unwrap_or(frames);
    let reach = reach
        .min((boundary - before) / 2)
        .min((after - boundary) / 2);
    let (first, last) = (boundary - reach, (boundary + reach).min(frames - 1));
    let lowest = (first..=last)
        .min_by(|&a, &b| sizes[a].total_cmp(&sizes[b]))
        .expect("the window holds the boundary");
    Dip {
        first,
        last,
        lowest,
    }
}

/// The time scale of a sequence's deformation sizes, in frames: the least lag at which their
/// autocorrelation about their mean falls below a half, at most [`LONGEST_TIME_SCALE`]; 0
/// when the sizes do not vary. A face's sizes rise and fall with each expression, so the lag
/// grows with the expressions' length in frames, i.e. with the frame rate, which a file
/// seldom states (the frame rate itself was not used).
///
/// ```
/// use deformseg::segmenter::kernel::rest_placement::time_scale;
/// let ramps = |period: f64| -> Vec<f64> {
///     (0..1200).map(|f| (std::f64::consts::PI * f as f64 / period).sin().abs()).collect()
/// };
/// // The same expressions at twice the frame rate take twice the frames.
/// let (slow, fast) = (time_scale(&ramps(40.0)), time_scale(&ramps(80.0)));
/// assert!(slow >= 4 && 2 * fast >= 3 * slow && 2 * fast <= 5 * slow);
/// assert_eq!(time_scale(&[1.0; 50]), 0);
/// ```
pub fn time_scale(sizes: &[f64]) -> usize {
    let frames = sizes.len();
    let mean = sizes.iter().sum::<f64>() / frames.max(1) as f64;
    let centred: Vec<f64> = sizes.iter().map(|size| size - mean).collect();
    let at_zero: f64 = centred.iter().map(|c| c * c).sum();
    if at_zero <= 0.0 {
        return 0;
    }
    let longest = LONGEST_TIME_SCALE.min(frames.saturating_sub(1));
    (1..=longest)
        .find(|&lag| {
            let at_lag: f64 = centred[..frames - lag]
                .iter()
                .zip(&centred[lag..])
                .map(|(a, b)| a * b)
                .sum();
            at_lag < 0.5 * at_zero
        })
        .unwrap_or(longest)
}

/// Each value averaged with up to `half` values either side (fewer at the ends).
fn moving_average(values: &[f64], half: usize) -> Vec<f64> {
    let last = values.len() - 1;
    (0..values.len())
        .map(|f| {
            let (from, to) = (f.saturating_sub(half), (f + half).min(last));
            values[from..=to].iter().sum::<f64>() / (to - from + 1) as f64
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Expressions of `length` frames rising from rest (1) to 11 and back, one after another.
    fn expressions(count: usize, length: usize) -> Vec<f64> {
        (0..count * length)
            .map(|f| {
                let phase = (f % length) as f64 / length as f64;
                1.0 + 10.0 * (std::f64::consts::PI * phase).sin()
            })
            .collect()
    }

    #[test]
    fn boundaries_off_the_rest_move_to_it() {
        let sizes = expressions(5, 40);
        assert_eq!(
            place_at_rest(&[0, 36, 86, 118, 163], &sizes),
            vec![0, 40, 80, 120, 160]
        );
    }

    #[test]
    fn at_twice_the_frame_rate_boundaries_reach_as_far_in_time() {
        // The expressions of `boundaries_off_the_rest_move_to_it` at twice the frame rate,
        // the boundaries found 13 frames off their rests: beyond 12 frames, within twice
        // the sizes' time scale.
        let sizes = expressions(5, 80);
        let scale = time_scale(&moving_average(&sizes, SMOOTHING));
        assert!(REACH_PER_TIME_SCALE * scale > 13, "time scale {scale}");
        assert_eq!(
            place_at_rest(&[0, 93, 147, 253, 307], &sizes),
            vec![0, 80, 160, 240, 320]
        );
        // At the original rate the time scale is about half as long (the smoothing over
        // five frames widens the shorter expressions' more).
        let slow = time_scale(&moving_average(&expressions(5, 40), SMOOTHING));
        assert!(
            2 * scale >= 3 * slow && 2 * scale <= 5 * slow,
            "{slow} frames at 40, {scale} at 80"
        );
    }

    #[test]
    fn a_rest_cut_out_as_its_own_segment_becomes_one_boundary_at_its_bottom() {
        // Five expressions of 40 frames, each followed by 12 frames of rest whose bottom is
        // their middle; the boundaries found cut each rest out as a segment.
        let sizes: Vec<f64> = (0..5)
            .flat_map(|k| {
                let rest = (0..12).map(|j: i32| 1.0 + 0.01 * f64::from((j - 6).abs()));
                let expression = expressions(1, 40);
                expression
                    .into_iter()
                    .chain(rest.take(if k < 4 { 12 } else { 0 }))
            })
            .collect();
        let found = [0, 40, 52, 92, 104, 144, 156, 196, 208];
        assert_eq!(place_at_rest(&found, &sizes), vec![0, 46, 98, 150, 202]);
        // A short segment that is an expression, not rest, stays a segment (its ends move to
        // the dips of the smoothed sizes beside it, a frame out).
        let mut sizes = expressions(2, 40);
        sizes.splice(40..40, expressions(1, 14));
        assert_eq!(place_at_rest(&[0, 40, 54], &sizes), vec![0, 39, 55]);
    }

    #[test]
    fn boundaries_between_plateaus_stay() {
        // Held poses of different sizes, as a creature's actions: no dip anywhere.
        let sizes: Vec<f64> = (0..200).map(|f| [2.0, 5.0, 3.0, 6.0][f / 50]).collect();
        assert_eq!(
            place_at_rest(&[0, 52, 98, 151], &sizes),
            vec![0, 52, 98, 151]
        );
    }

    #[test]
    fn a_sequence_whose_boundaries_mostly_miss_rest_is_left_alone() {
        // Rest dips every 40 frames, but of four boundaries only one is near a dip.
        let sizes = expressions(6, 40);
        let boundaries = [0, 20, 60, 83, 140];
        assert_eq!(place_at_rest(&boundaries, &sizes), boundaries.to_vec());
    }

    #[test]
    fn a_character_at_rest_only_in_its_last_clip_is_no_face() {
        // Fox crossfaded as walk, run, then survey (a development-side clip order): the walk
        // and the run never come near the reference pose, the survey returns to it again and
        // again. Six of the seven boundaries found are at rest, 0.86 of them counted once
        // each, as the test did before session 25; counted by their segments' frames, 0.70.
        let mut sizes: Vec<f64> = (0..240)
            .map(|f| 9.0 + 0.5 * (f as f64 / 3.0).sin())
            .collect();
        sizes.extend(expressions(6, 40));
        let boundaries = [0, 120, 240, 280, 320, 360, 400, 440];
        assert!(!pass_through_rest(&boundaries, &sizes));
        assert_eq!(place_at_rest(&boundaries, &sizes), boundaries.to_vec());
        // The survey alone is at rest at each of its boundaries, as a face is.
        let survey = &sizes[240..];
        assert!(pass_through_rest(&[0, 40, 80, 120, 160, 200], survey));
    }

    #[test]
    fn parts_count_their_boundaries_up_to_their_own_ends() {
        // Two chunks of a long face, each with its boundaries at rest: the last segment of
        // the first chunk ends where the chunk does, not at the sequence's end.
        let sizes = expressions(12, 40);
        let first = Part {
            boundaries: &[0, 40, 80, 120],
            end: 160,
        };
        let second = Part {
            boundaries: &[240, 280, 320, 360],
            end: 400,
        };
        assert!(pass_through_rest_in_parts(&[first, second], &sizes));
        let rest = Rest::of(&sizes).expect("the sizes have a rest");
        assert_eq!(rest.reaching(&first), (240, 240));
    }

    #[test]
    fn a_sequence_mostly_at_rest_is_left_alone() {
        // Rest everywhere but for short bumps: the band of rest says nothing.
        let sizes: Vec<f64> = (0..200)
            .map(|f| if f % 50 < 6 { 5.0 } else { 1.0 })
            .collect();
        assert_eq!(place_at_rest(&[0, 47, 103], &sizes), vec![0, 47, 103]);
    }

    #[test]
    fn sizes_that_hardly_vary_have_no_rest() {
        // Two held poses of the same strength with a little jitter: nothing moves.
        let sizes: Vec<f64> = (0..120)
            .map(|f| 1.0 + ((f * 7919) % 13) as f64 * 0.001)
            .collect();
        assert_eq!(place_at_rest(&[0, 60], &sizes), vec![0, 60]);
    }

    #[test]
    fn a_boundary_never_passes_its_neighbours_halfway() {
        let sizes = expressions(3, 40);
        let placed = place_at_rest(&[0, 44, 50, 80], &sizes);
        assert!(placed.windows(2).all(|w| w[0] < w[1]), "{placed:?}");
        assert!((44..=47).contains(&placed[1]) && (47..=65).contains(&placed[2]));
    }
}
