//! Barbič et al. (2004), probabilistic PCA method, on the mesh's per-frame vectors.
//!
//! From the current start s, for K = K0, K0 + Δ, …: fit a probabilistic PCA to frames
//! [s, s + K): the r leading components holding τ of the energy, σ² the mean of the other
//! D − r eigenvalues (those beyond the window's rank are 0). H(K) is the mean Mahalanobis
//! distance of the next T frames under it:
//! (x − μ)ᵀ C⁻¹ (x − μ) = Σ_j ((x − μ)·v_j)² / λ_j + (‖x − μ‖² − Σ_j ((x − μ)·v_j)²) / σ².
//! A cut is placed at the first peak of H that follows a valley and rises above it by more
//! than R = (H_max − H_min) / 10 (over the values of H from this start); the search restarts
//! at the cut. To bound the cost, H is computed for K up to K0 + horizon (default 10 K0)
//! from each start: each value needs an eigendecomposition of the window.

use super::Features;
use super::window::WindowPca;

/// Barbič's PPCA parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PpcaParams {
    /// K0, the first window length.
    pub initial: usize,
    /// T, the frames after the window that H averages.
    pub ahead: usize,
    /// Δ, the step of K.
    pub step: usize,
    /// τ (Barbič: 0.95).
    pub energy: f64,
    /// How far past K0 the window may grow from one start before the search gives up.
    pub horizon: usize,
}

impl PpcaParams {
    /// Defaults scaled to M frames like [`super::pca::PcaParams::scaled`]: K0 = M/7 in
    /// [4, 240], T = K0/2 (at least 2), Δ = 1, τ = 0.95.
    pub fn scaled(frames: usize) -> Self {
        Self::with_initial(super::scaled_initial(frames))
    }

    /// The defaults for a first window of K0 frames: T = K0/2 (at least 2), Δ = 1,
    /// τ = 0.95, horizon 10 K0.
    pub fn with_initial(initial: usize) -> Self {
        Self {
            initial,
            ahead: (initial / 2).max(2),
            step: 1,
            energy: 0.95,
            horizon: 10 * initial,
        }
    }
}

/// Boundaries (sorted, starting with 0) found by Barbič et al.'s PPCA method.
pub fn segment(features: &Features, params: &PpcaParams) -> Vec<usize> {
    let mut boundaries = vec![0];
    let mut start = 0;
    while let Some(cut) = next_cut(features, start, params) {
        boundaries.push(cut);
        start = cut;
    }
    boundaries
}

fn next_cut(features: &Features, start: usize, params: &PpcaParams) -> Option<usize> {
    let frames = features.frames();
    let mut curve: Vec<(usize, f64)> = Vec::new();
    let mut k = params.initial.max(2);
    while start + k + params.ahead <= frames && k <= params.initial + params.horizon {
        curve.push((k, mean_mahalanobis(features, start, k, params)));
        k += params.step.max(1);
    }
    first_peak_after_valley(&curve).map(|k| start + k)
}

/// H(K): the mean Mahalanobis distance of frames [s + K, s + K + T) under the PPCA of
/// frames [s, s + K).
fn mean_mahalanobis(features: &Features, start: usize, k: usize, params: &PpcaParams) -> f64 {
    let fit = WindowPca::fit_for_energy(features, start..start + k, params.energy);
    let rank = fit.directions.ncols().min(k - 1).max(1);
    let dims = features.dims();
    let discarded: f64 = fit.eigenvalues.iter().skip(rank).sum();
    let sigma2 = (discarded / (dims - rank).max(1) as f64).max(1e-12);
    let mut total = 0.0;
    for f in start + k..start + k + params.ahead {
        let y: Vec<f64> = features
            .frame(f)
            .iter()
            .zip(&fit.mean)
            .map(|(x, m)| x - m)
            .collect();
        let norm2: f64 = y.iter().map(|v| v * v).sum();
        let mut along = 0.0;
        let mut distance = 0.0;
        for j in 0..rank {
            let lambda = fit.eigenvalues[j].max(1e-12);
            let p: f64 = (0..dims).map(|i| y[i] * fit.directions[(i, j)]).sum();
            along += p * p;
            distance += p * p / lambda;
        }
        total += distance + (norm2 - along).max(0.0) / sigma2;
    }
    total / params.ahead as f64
}

/// The K of the first local maximum of H that rises above the lowest value before it by
/// more than R = (H_max − H_min) / 10.
fn first_peak_after_valley(curve: &[(usize, f64)]) -> Option<usize> {
    let (low, high) = curve
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &(_, h)| {
            (lo.min(h), hi.max(h))
        });
    let rise = (high - low) / 10.0;
    if rise.is_nan() || rise <= 0.0 {
        return None;
    }
    let mut valley = f64::INFINITY;
    for (i, &(k, h)) in curve.iter().enumerate() {
        valley = valley.min(h);
        let is_peak = curve.get(i + 1).is_none_or(|&(_, next)| next < h);
        if h > valley + rise && is_peak && i > 0 {
            return Some(k);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_new_behaviour_raises_the_mahalanobis_distance() {
        let mut values = Vec::new();
        for f in 0..120 {
            let t = f as f64 * 0.2;
            let frame = if f < 60 {
                [t.sin(), 0.5 * t.cos(), 0.01 * t.sin(), 0.0]
            } else {
                [0.2 * t.sin(), 0.0, 3.0 + t.cos(), 2.0 * t.sin()]
            };
            values.extend_from_slice(&frame);
        }
        let features = Features::new(120, 4, values);
        let params = PpcaParams {
            initial: 20,
            ahead: 10,
            step: 1,
            energy: 0.95,
            horizon: 100,
        };
        let boundaries = segment(&features, &params);
        assert!(
            boundaries.iter().any(|&b| b.abs_diff(60) <= 3),
            "{boundaries:?}"
        );
    }

    #[test]
    fn peak_detection_needs_a_rise_over_the_valley() {
        let curve: Vec<(usize, f64)> = [5.0, 4.0, 3.0, 3.5, 9.0, 8.0]
            .iter()
            .enumerate()
            .map(|(i, &h)| (i, h))
            .collect();
        assert_eq!(first_peak_after_valley(&curve), Some(4));
        let flat: Vec<(usize, f64)> = (0..5).map(|i| (i, 1.0)).collect();
        assert_eq!(first_peak_after_valley(&flat), None);
    }
}
