//! A per-segment penalty learned as a function of each sequence's features: max-margin
//! interval regression after Hocking, Rigaill, Vert and Bach, "Learning sparse penalties for
//! change-point detection using max margin interval regression" (ICML 2013; the R package
//! penaltyLearning).
//!
//! 1. On each development sequence, every β of the penalised path gives one segmentation
//!    ([`crate::segmenter::kernel::KernelTable::penalised_path`]); the stretch of ln β whose
//!    segmentation scores best against the truth is the sequence's **target interval**
//!    ([`target_interval`]), unbounded where the best stretch is the first or the last.
//! 2. A linear function f(x) = b + w·x̃ of the standardised features
//!    ([`crate::segmenter::kernel::penalty_features`]) is fitted so that f falls inside each
//!    target interval with a margin: the squared hinge loss
//!    Σ (lo + m − f)₊² + (f − hi + m)₊², plus λ‖w‖² ([`LearnedPenalty::fit`]).
//! 3. A new sequence gets β = e^{f(x)}: no value of its own is chosen by its truth.
//!
//! The fit is written here rather than taken from a crate: four parameters and a convex,
//! smooth loss, minimised by gradient descent with a fixed number of steps, so that it is
//! deterministic; no Rust crate does interval regression.

use crate::segmenter::kernel::penalty::{PathStep, PenalisedPath};
use crate::segmenter::kernel::penalty_features::PenaltyFeatures;

/// The margin m, in ln β: a factor of e^0.5 ≈ 1.65 either side when the interval allows.
const MARGIN: f64 = 0.5;

/// λ, the weight of ‖w‖² (features standardised).
const RIDGE: f64 = 0.01;

/// Gradient steps of the fit.
const STEPS: usize = 20_000;

/// Step size of the gradient descent.
const RATE: f64 = 0.05;

/// A stretch of ln β; either end may be infinite.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TargetInterval {
    /// Lower end of ln β (−∞: no lower limit).
    pub low: f64,
    /// Upper end of ln β (+∞: no upper limit).
    pub high: f64,
}

/// The stretch of ln β where `scored` (the penalised path's steps, β decreasing, each with
/// its F1) scores best: the longest run of consecutive steps at the best F1.
///
/// ```
/// use deformseg::evaluation::penalty_learning::target_interval;
/// use deformseg::segmenter::kernel::penalty::PathStep;
/// let step = |low: f64, high: f64, segments| PathStep { low, high, segments };
/// let scored = [
///     (step(8.0, f64::INFINITY, 1), 0.0),
///     (step(2.0, 8.0, 3), 1.0),
///     (step(0.0, 2.0, 9), 0.4),
/// ];
/// let target = target_interval(&scored);
/// assert_eq!((target.low, target.high), (2f64.ln(), 8f64.ln()));
/// ```
pub fn target_interval(scored: &[(PathStep, f64)]) -> TargetInterval {
    let best = scored.iter().map(|s| s.1).fold(f64::NEG_INFINITY, f64::max);
    let mut chosen = TargetInterval {
        low: f64::NEG_INFINITY,
        high: f64::INFINITY,
    };
    let mut widest = f64::NEG_INFINITY;
    let mut start = None;
    for (i, (step, f1)) in scored.iter().enumerate() {
        if *f1 >= best - 1e-12 {
            let first = *start.get_or_insert(i);
            let interval = TargetInterval {
                low: step.low.ln(),
                high: scored[first].0.high.ln(),
            };
            let width = interval.high - interval.low;
            if width > widest {
                (widest, chosen) = (width, interval);
            }
        } else {
            start = None;
        }
    }
    chosen
}

/// β = e^{b + w·x̃}, x̃ the features standardised by the development split's means and
/// standard deviations.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LearnedPenalty {
    /// w, per standardised feature (ln M, ln noise, ln spread).
    pub weights: [f64; 3],
    /// b.
    pub intercept: f64,
    /// The features' means on the sequences fitted.
    pub mean: [f64; 3],
    /// Their standard deviations (1 where a feature does not vary).
    pub scale: [f64; 3],
}

impl LearnedPenalty {
    /// Fits f to `samples` (features, target interval) by the squared hinge loss with
    /// margin and ridge of the module's description.
    ///
    /// ```
    /// use deformseg::evaluation::penalty_learning::{LearnedPenalty, TargetInterval};
    /// use deformseg::segmenter::kernel::penalty_features::PenaltyFeatures;
    /// // Longer sequences want larger penalties: ln β in [ln M − 5, ln M − 3].
    /// let samples: Vec<_> = [100.0f64, 300.0, 1000.0, 3000.0]
    ///     .iter()
    ///     .map(|&m| {
    ///         let features = PenaltyFeatures { log_frames: m.ln(), log_noise: 0.0, log_spread: 0.0 };
    ///         (features, TargetInterval { low: m.ln() - 5.0, high: m.ln() - 3.0 })
    ///     })
    ///     .collect();
    /// let learned = LearnedPenalty::fit(&samples);
    /// for (features, target) in &samples {
    ///     let log_beta = learned.beta(features).ln();
    ///     assert!(log_beta > target.low && log_beta < target.high);
    /// }
    /// ```
    pub fn fit(samples: &[(PenaltyFeatures, TargetInterval)]) -> Self {
        let count = samples.len().max(1) as f64;
        let mut mean = [0.0; 3];
        let mut scale = [0.0; 3];
        for (features, _) in samples {
            for (m, v) in mean.iter_mut().zip(features.values()) {
                *m += v / count;
            }
        }
        for (features, _) in samples {
            for ((s, v), m) in scale.iter_mut().zip(features.values()).zip(mean) {
                *s += (v - m).powi(2) / count;
            }
        }
        scale.iter_mut().for_each(|s| {
            *s = if *s > 1e-12 { s.sqrt() } else { 1.0 };
        });
        let mut model = Self {
            weights: [0.0; 3],
            intercept: initial_intercept(samples),
            mean,
            scale,
        };
        for _ in 0..STEPS {
            let (gradient, intercept) = model.gradient(samples, count);
            for (w, g) in model.weights.iter_mut().zip(gradient) {
                *w -= RATE * g;
            }
            model.intercept -= RATE * intercept;
        }
        model
    }

    /// f(x) = ln β for `features`.
    fn log_beta(&self, features: &PenaltyFeatures) -> f64 {
        let values = features.values();
        self.intercept
            + (0..3)
                .map(|i| self.weights[i] * (values[i] - self.mean[i]) / self.scale[i])
                .sum::<f64>()
    }

    /// β for a sequence with `features`.
    pub fn beta(&self, features: &PenaltyFeatures) -> f64 {
        self.log_beta(features).exp()
    }

    /// The loss's gradient in w and in b.
    fn gradient(
        &self,
        samples: &[(PenaltyFeatures, TargetInterval)],
        count: f64,
    ) -> ([f64; 3], f64) {
        let mut weights = self.weights.map(|w| 2.0 * RIDGE * w);
        let mut intercept = 0.0;
        for (features, target) in samples {
            let f = self.log_beta(features);
            // d/df of (lo + m − f)₊² + (f − hi + m)₊².
            let slope = -2.0 * (target.low + MARGIN - f).max(0.0)
                + 2.0 * (f - target.high + MARGIN).max(0.0);
            let values = features.values();
            for i in 0..3 {
                weights[i] += slope * (values[i] - self.mean[i]) / self.scale[i] / count;
            }
            intercept += slope / count;
        }
        (weights, intercept)
    }
}

/// A start for b: the mean of the finite ends' midpoints (or of the finite ends), 0 when no
/// interval has one.
fn initial_intercept(samples: &[(PenaltyFeatures, TargetInterval)]) -> f64 {
    let centres: Vec<f64> = samples
        .iter()
        .filter_map(|(_, t)| match (t.low.is_finite(), t.high.is_finite()) {
            (true, true) => Some(0.5 * (t.low + t.high)),
            (true, false) => Some(t.low + MARGIN),
            (false, true) => Some(t.high - MARGIN),
            (false, false) => None,
        })
        .collect();
    if centres.is_empty() {
        0.0
    } else {
        centres.iter().sum::<f64>() / centres.len() as f64
    }
}

/// The segmentation of the step of `path` that holds β.
pub fn at_beta(path: &PenalisedPath, beta: f64) -> Vec<usize> {
    path.iter()
        .find(|(step, _)| beta >= step.low && beta < step.high)
        .or(path.last())
        .map_or_else(|| vec![0], |(_, boundaries)| boundaries.clone())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn step(low: f64, high: f64, segments: usize) -> PathStep {
        PathStep {
            low,
            high,
            segments,
        }
    }

    #[test]
    fn a_best_first_or_last_step_leaves_its_end_of_the_interval_open() {
        let path = [step(8.0, f64::INFINITY, 1), step(0.0, 8.0, 4)];
        let top = target_interval(&[(path[0], 1.0), (path[1], 0.5)]);
        assert_eq!((top.low, top.high), (8f64.ln(), f64::INFINITY));
        let bottom = target_interval(&[(path[0], 0.5), (path[1], 1.0)]);
        assert_eq!((bottom.low, bottom.high), (f64::NEG_INFINITY, 8f64.ln()));
    }

    #[test]
    fn the_segmentation_at_a_beta_is_its_steps() {
        let path: PenalisedPath = vec![
            (step(8.0, f64::INFINITY, 1), vec![0]),
            (step(0.0, 8.0, 2), vec![0, 50]),
        ];
        assert_eq!(at_beta(&path, 100.0), vec![0]);
        assert_eq!(at_beta(&path, 8.0), vec![0]);
        assert_eq!(at_beta(&path, 7.9), vec![0, 50]);
    }
}
