//! Barbič et al. (2004), "Segmenting motion capture data into distinct behaviors", PCA
//! method, with the per-frame vectors of the mesh as its data.
//!
//! From the current start s: fit PCA to the first k frames and keep the smallest r whose
//! explained energy exceeds τ. Then for i = k, k + 1, …: fit an r-dimensional PCA to the
//! i frames so far and take the total squared projection error e_i (the sum of the
//! eigenvalues after the r-th); d_i = e_i − e_{i−ℓ}. A cut is placed at frame s + i for the
//! first i ≥ k + ℓ whose d_i exceeds the mean of the earlier d by more than k_σ of their
//! standard deviations (at least two earlier values are needed); the search restarts there.
//! The eigenvalues come from the window's Gram matrix of dot products (or its scatter
//! matrix when that is smaller), see [`super::window`].

use super::Features;
use super::window::WindowPca;

/// Barbič's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PcaParams {
    /// Frames of the initial fit (Barbič: 240 at 120 fps).
    pub initial: usize,
    /// Lag ℓ of the error's derivative (Barbič: 60 at 120 fps).
    pub lag: usize,
    /// Energy τ the r leading components must hold (Barbič: 0.9).
    pub energy: f64,
    /// Cut threshold k_σ in standard deviations (Barbič: 3).
    pub deviations: f64,
}

impl PcaParams {
    /// Defaults scaled to a sequence of M frames: k = M/7 (the paper used k = 7 for its
    /// 51-frame Camel), clamped to [4, 240]; ℓ = k/4, at least 2; τ = 0.9; k_σ = 3.
    pub fn scaled(frames: usize) -> Self {
        Self::with_initial(super::scaled_initial(frames))
    }

    /// The defaults for a first fit of k frames: ℓ = k/4 (at least 2), τ = 0.9, k_σ = 3.
    pub fn with_initial(initial: usize) -> Self {
        Self {
            initial,
            lag: (initial / 4).max(2),
            energy: 0.9,
            deviations: 3.0,
        }
    }
}

/// Boundaries (sorted, starting with 0) found by Barbič et al.'s PCA method.
pub fn segment(features: &Features, params: &PcaParams) -> Vec<usize> {
    let frames = features.frames();
    let mut boundaries = vec![0];
    let mut start = 0;
    while let Some(cut) = next_cut(features, start, params) {
        boundaries.push(cut);
        start = cut;
    }
    debug_assert!(boundaries.iter().all(|&b| b < frames.max(1)));
    boundaries
}

/// The first cut after `start`, if the frames that remain hold one.
fn next_cut(features: &Features, start: usize, params: &PcaParams) -> Option<usize> {
    let frames = features.frames();
    let (k, lag) = (params.initial, params.lag);
    if start + k + lag + 2 > frames {
        return None;
    }
    let rank = WindowPca::fit(features, start..start + k, 0).rank_for_energy(params.energy);
    let mut errors: Vec<f64> = Vec::new(); // e_i for i = k, k + 1, …
    let mut derivatives: Vec<f64> = Vec::new();
    for i in k..=frames - start {
        let error = WindowPca::fit(features, start..start + i, 0).residual(rank);
        errors.push(error);
        if errors.len() <= lag {
            continue;
        }
        let derivative = error - errors[errors.len() - 1 - lag];
        if derivatives.len() >= lag.max(2) && exceeds(&derivatives, derivative, params.deviations) {
            return Some(start + i - 1);
        }
        derivatives.push(derivative);
    }
    None
}

/// Whether `value` exceeds the mean of `earlier` by more than `deviations` of their
/// standard deviation.
fn exceeds(earlier: &[f64], value: f64, deviations: f64) -> bool {
    let n = earlier.len() as f64;
    let mean = earlier.iter().sum::<f64>() / n;
    let std = (earlier.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / n).sqrt();
    value > mean + deviations * std
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Frames moving along one direction, then along another: a change of dimension.
    fn two_behaviours(first: usize, second: usize) -> Features {
        let mut values = Vec::new();
        for f in 0..first + second {
            let t = f as f64 * 0.1;
            let frame = if f < first {
                [t.sin(), 0.3 * t.cos(), 0.0, 0.0]
            } else {
                [0.0, 0.0, 2.0 * t.cos(), 1.5 * (2.0 * t).sin()]
            };
            values.extend_from_slice(&frame);
        }
        Features::new(first + second, 4, values)
    }

    #[test]
    fn a_change_of_behaviour_is_cut_near_its_frame() {
        let features = two_behaviours(60, 60);
        let params = PcaParams {
            initial: 20,
            lag: 5,
            energy: 0.9,
            deviations: 3.0,
        };
        let boundaries = segment(&features, &params);
        assert_eq!(boundaries[0], 0);
        assert!(
            boundaries.iter().any(|&b| b.abs_diff(60) <= 3),
            "{boundaries:?}"
        );
    }
}
