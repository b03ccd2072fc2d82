//! A hold beside an oscillation: where one segment holds a pose and then oscillates about
//! it (or oscillates, then holds), it is split where the oscillation begins (or ends).
//!
//! A biped that raises its arm and holds it, then waves it, puts the same triangles at
//! nearly the same pose in both actions: the wave swings about the held pose. The kernel
//! compares poses, so the two actions' frames lie close together, and joining them costs
//! less than the penalty (the gain of the true boundary is 0.3–4 frames against β = 4;
//! docs/method.md, step 12). The frames' speeds ([`crate::descriptor::frame_speed`]) tell
//! them apart plainly: a hold is still, at the noise's speed, for many frames; an
//! oscillation is a train of bursts, never still for long.
//!
//! For each segment [a, c) of a second pass's boundaries:
//! 1. still frames: those at or below [`STILL_OVER_FLOOR`] times the sequence's floor, the
//!    [`FLOOR_QUANTILE`] of all its speeds (a hold's speed is the noise's, or 0); at least
//!    [`STILL_OF_FASTEST`] of the fastest frame's speed, so that rounding is still too;
//! 2. the segment's hold: its longest run of still frames, if at least [`SHORTEST_HOLD`]
//!    frames long;
//! 3. an oscillation after the hold (or, failing that, before it): at least
//!    [`FEWEST_PEAKS`] peaks between the hold and the segment's end (or start), a peak
//!    being a rise above [`PEAK_SHARE`] of that stretch's fastest speed after a fall below
//!    [`TROUGH_SHARE`] of it, and a hold at least [`HOLD_OVER_PERIOD`] times as long as the
//!    median distance between the peaks' starts, so that the slow start of a long blend,
//!    still for a few of the oscillation's periods only, is no hold;
//! 4. the split at the oscillation's onset: the first frame after the hold whose speed
//!    reaches [`ONSET_SHARE`] of the peaks' median height (the oscillation's half amplitude,
//!    reached half way through a blend that eases in and out); before the hold, the frame
//!    after the last such frame. A split within [`NEAREST`] frames of the segment's ends is
//!    not made.
//!
//! A segment whose stretch beside its hold is one blend (a single burst) is a hold between
//! two blends, and is left whole. The constants were chosen on the development side only
//! (docs/method.md, step 12).
//!
//! Written here rather than taken from a crate: it is a reading of a speed profile (runs
//! and peaks), no general algorithm a crate offers.

use super::order_statistics::{Rank, quantile, upper_median};

/// The floor of the speeds: this quantile of all the sequence's frames' speeds.
pub const FLOOR_QUANTILE: f64 = 0.1;

/// A frame at or below this many times the floor is still.
pub const STILL_OVER_FLOOR: f64 = 1.5;

/// And a frame at or below this share of the fastest frame's speed is still too (a
/// sequence without noise has a floor of 0).
pub const STILL_OF_FASTEST: f64 = 1e-6;

/// A hold is at least this many frames still.
pub const SHORTEST_HOLD: usize = 8;

/// An oscillation has at least this many peaks.
pub const FEWEST_PEAKS: usize = 3;

/// A peak rises above this share of its stretch's fastest speed...
pub const PEAK_SHARE: f64 = 0.5;

/// ...after the speed fell below this share of it.
pub const TROUGH_SHARE: f64 = 0.25;

/// A hold lasts at least this many times the median distance between the oscillation's
/// peaks.
pub const HOLD_OVER_PERIOD: f64 = 3.0;

/// The oscillation begins at the first frame at this share of its peaks' median height.
pub const ONSET_SHARE: f64 = 0.5;

/// A split is made only more than this many frames inside its segment.
pub const NEAREST: usize = 3;

/// `boundaries` (increasing, from 0) of a sequence whose frames move at `speeds` (M values,
/// the mesh's units per two frames), with each segment that holds and oscillates split at
/// the oscillation's onset or end, and how many splits were made.
///
/// ```
/// use deformseg::segmenter::kernel::hold_oscillation::split_holds_from_oscillations;
/// // A blend (frames 0–9), a hold of 30 frames, then a wave: bursts every 5 frames.
/// let speed = |t: usize| match t {
///     0..10 => (t as f64 * 0.3).sin(),
///     10..40 => 0.0,
///     _ => (((t - 40) as f64) * std::f64::consts::PI / 5.0).sin().abs(),
/// };
/// let speeds: Vec<f64> = (0..80).map(speed).collect();
/// let (split, made) = split_holds_from_oscillations(&[0], &speeds);
/// assert_eq!((split, made), (vec![0, 41], 1));
/// ```
pub fn split_holds_from_oscillations(boundaries: &[usize], speeds: &[f64]) -> (Vec<usize>, usize) {
    let frames = speeds.len();
    let still = still_speed(speeds);
    let mut split = Vec::with_capacity(boundaries.len());
    let mut made = 0;
    for (k, &start) in boundaries.iter().enumerate() {
        split.push(start);
        let end = boundaries.get(k + 1).copied().unwrap_or(frames).min(frames);
        if start >= end {
            continue;
        }
        if let Some(at) = onset(&speeds[start..end], still) {
            if at > NEAREST && at + NEAREST < end - start {
                split.push(start + at);
                made += 1;
            }
        }
    }
    (split, made)
}

/// The speed at or below which a frame of a sequence whose frames move at `speeds` is still:
/// [`STILL_OVER_FLOOR`] times the [`FLOOR_QUANTILE`] quantile of the speeds, or
/// [`STILL_OF_FASTEST`] of the fastest, whichever is larger (steps 12 and 13).
///
/// ```
/// use deformseg::segmenter::kernel::hold_oscillation::still_speed;
/// // Nine frames at the noise's 0.02, then a burst.
/// let speeds = [0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 1.0, 2.0, 1.0];
/// assert!((still_speed(&speeds) - 0.03).abs() < 1e-12);
/// // Without noise, a millionth of the fastest.
/// assert_eq!(still_speed(&[0.0, 0.0, 0.0, 0.0, 4.0]), 4e-6);
/// ```
pub fn still_speed(speeds: &[f64]) -> f64 {
    let fastest = speeds.iter().copied().fold(0.0, f64::max);
    let floor = quantile(speeds, FLOOR_QUANTILE, Rank::Nearest).unwrap_or(0.0);
    (STILL_OVER_FLOOR * floor).max(STILL_OF_FASTEST * fastest)
}

/// Where the one segment whose frames move at `speeds` turns from its hold to an
/// oscillation, or from an oscillation to its hold (an offset into `speeds`), if it does.
fn onset(speeds: &[f64], still: f64) -> Option<usize> {
    let (from, to) = longest_still_run(speeds, still)?;
    if to - from < SHORTEST_HOLD {
        return None;
    }
    let oscillates = |stretch: &[f64]| {
        let peaks = peaks(stretch);
        // No hold is long enough beside fewer than two peaks.
        let period = upper_median(&peak_distances(&peaks)).unwrap_or(f64::INFINITY);
        let enough = peaks.len() >= FEWEST_PEAKS && (to - from) as f64 >= HOLD_OVER_PERIOD * period;
        let heights: Vec<f64> = peaks.iter().map(|p| p.1).collect();
        enough.then(|| ONSET_SHARE * upper_median(&heights).unwrap_or(f64::INFINITY))
    };
    if let Some(level) = oscillates(&speeds[to..]) {
        return (to..speeds.len()).find(|&t| speeds[t] >= level);
    }
    let level = oscillates(&speeds[..from])?;
    (0..from).rev().find(|&t| speeds[t] >= level).map(|t| t + 1)
}

/// The first longest run [from, to) of frames at or below `still`.
fn longest_still_run(speeds: &[f64], still: f64) -> Option<(usize, usize)> {
    let mut best: Option<(usize, usize)> = None;
    let mut from = None;
    for t in 0..=speeds.len() {
        match (from, t < speeds.len() && speeds[t] <= still) {
            (None, true) => from = Some(t),
            (Some(f), false) => {
                if best.is_none_or(|(b, e)| t - f > e - b) {
                    best = Some((f, t));
                }
                from = None;
            }
            _ => {}
        }
    }
    best
}

/// The peaks of `stretch`: (where each starts, its height), a peak being a rise above
/// [`PEAK_SHARE`] of the stretch's fastest speed, the first or after a fall below
/// [`TROUGH_SHARE`] of it.
fn peaks(stretch: &[f64]) -> Vec<(usize, f64)> {
    let fastest = stretch.iter().copied().fold(0.0, f64::max);
    let (high, low) = (PEAK_SHARE * fastest, TROUGH_SHARE * fastest);
    let mut peaks: Vec<(usize, f64)> = Vec::new();
    let mut armed = true;
    for (t, &speed) in stretch.iter().enumerate() {
        if speed >= high && fastest > 0.0 {
            match peaks.last_mut() {
                Some(last) if !armed => last.1 = last.1.max(speed),
                _ => peaks.push((t, speed)),
            }
            armed = false;
        } else if speed < low {
            armed = true;
        }
    }
    peaks
}

/// The distances between consecutive peaks' starts.
fn peak_distances(peaks: &[(usize, f64)]) -> Vec<f64> {
    peaks.windows(2).map(|w| (w[1].0 - w[0].0) as f64).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Speeds of a wave: a burst every `period` frames, of height `height`.
    fn wave(frames: usize, period: f64, height: f64) -> Vec<f64> {
        (0..frames)
            .map(|t| height * (t as f64 * PI / period).sin().abs())
            .collect()
    }

    /// Speeds of a blend that eases in and out over `frames` frames, of peak 1.
    fn blend(frames: usize) -> Vec<f64> {
        (0..frames)
            .map(|t| (PI * (t as f64 + 0.5) / frames as f64).sin())
            .collect()
    }

    #[test]
    fn an_oscillation_then_a_hold_is_split_where_the_oscillation_ends() {
        let speeds = [wave(40, 5.0, 1.0), vec![0.0; 30], blend(10)].concat();
        let (split, made) = split_holds_from_oscillations(&[0], &speeds);
        assert_eq!(made, 1);
        // The last frame at half the peaks' height is the wave's last burst's fall.
        assert!((38..=40).contains(&split[1]), "{split:?}");
    }

    #[test]
    fn a_hold_between_two_blends_is_left_whole() {
        let speeds = [blend(12), vec![0.0; 40], blend(12)].concat();
        assert_eq!(split_holds_from_oscillations(&[0], &speeds), (vec![0], 0));
    }

    #[test]
    fn an_oscillation_alone_is_left_whole() {
        let speeds = wave(120, 6.0, 1.0);
        assert_eq!(split_holds_from_oscillations(&[0], &speeds), (vec![0], 0));
    }

    #[test]
    fn the_slow_start_of_a_long_blend_beside_an_oscillation_is_no_hold() {
        // Still for 12 frames, under three of the oscillation's periods of 10 frames.
        let speeds = [wave(60, 10.0, 1.0), vec![0.0; 12], blend(60)].concat();
        assert_eq!(split_holds_from_oscillations(&[0], &speeds), (vec![0], 0));
    }

    #[test]
    fn a_hold_at_the_noise_s_speed_is_still() {
        // Noise gives every frame a speed near 0.05; the wave's bursts reach 1.
        let noise = |t: usize| 0.05 + 0.002 * ((t * 7919) % 13) as f64;
        let hold: Vec<f64> = (0..30).map(noise).collect();
        let speeds = [
            blend(10),
            hold,
            wave(40, 5.0, 1.0).iter().map(|s| s + 0.05).collect(),
        ]
        .concat();
        let (split, made) = split_holds_from_oscillations(&[0], &speeds);
        assert_eq!(made, 1);
        assert!((40..=42).contains(&split[1]), "{split:?}");
    }

    #[test]
    fn each_segment_is_read_on_its_own() {
        // Two segments: a hold then a wave, and a wave alone.
        let first = [blend(10), vec![0.0; 30], wave(40, 5.0, 1.0)].concat();
        let speeds = [first, wave(60, 5.0, 1.0)].concat();
        let (split, made) = split_holds_from_oscillations(&[0, 80], &speeds);
        assert_eq!(made, 1);
        assert_eq!((split[0], split[2]), (0, 80));
        assert!((40..=42).contains(&split[1]), "{split:?}");
    }
}
