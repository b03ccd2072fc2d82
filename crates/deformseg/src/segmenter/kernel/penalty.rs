//! How the number of segments K is chosen from the optimal costs V_K of every K.
//!
//! - [`Penalty::PerSegment`]: a penalised optimal partition, argmin_K V_K + β · K, with β in
//!   the kernel's units. With the Gaussian kernel and the median-heuristic bandwidth, V_K is
//!   a count of frames (each frame's distance to its segment's mean embedding, at most 1),
//!   whatever the mesh, its size or its units, so one β can serve every sequence: it is
//!   learned once on the development split of the corpus
//!   ([`crate::evaluation::study`]) and shipped as the default.
//! - [`Penalty::SlopeHeuristic`]: the penalty's constants estimated from the sequence itself
//!   ([`super::slope_heuristic`]), no value learned anywhere.
//!
//! Since V_K is the exact optimum for each K ≤ K_max, argmin_K V_K + β K is the exact
//! optimum of the penalised problem whenever its optimum has at most K_max segments — what
//! PELT would find, without its pruning.

use super::slope_heuristic::{PenaltyShape, Selection, select};

/// β learned on the development split (docs/results.md, `deformseg evaluate --suite`).
pub const LEARNED_PER_SEGMENT: f64 = 3.0;

/// β on the descriptors themselves (the automatic method's second pass) with the rotation
/// descriptor or strain and rotation, learned on the development split.
pub const LEARNED_OFF_REST_WITH_ROTATION: f64 = 4.0;

/// How K is chosen.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(rename_all = "kebab-case", tag = "kind", content = "value")]
pub enum Penalty {
    /// β per segment, in the kernel's units (frames for the Gaussian kernel).
    PerSegment(f64),
    /// The slope heuristic with this penalty shape.
    SlopeHeuristic(PenaltyShape),
}

impl Default for Penalty {
    fn default() -> Self {
        Penalty::PerSegment(LEARNED_PER_SEGMENT)
    }
}

impl Penalty {
    /// The penalty a user writes: a positive finite β (frames), or `slope` for the slope
    /// heuristic in the shape of Arlot, Celisse & Harchaoui.
    ///
    /// ```
    /// use deformseg::segmenter::kernel::penalty::Penalty;
    /// assert_eq!(Penalty::parse("2.5"), Some(Penalty::PerSegment(2.5)));
    /// assert!(matches!(Penalty::parse("slope"), Some(Penalty::SlopeHeuristic(_))));
    /// assert_eq!(Penalty::parse("-1"), None);
    /// ```
    pub fn parse(text: &str) -> Option<Penalty> {
        if text == "slope" {
            return Some(Penalty::SlopeHeuristic(PenaltyShape::ArlotCelisseHarchaoui));
        }
        let beta: f64 = text.parse().ok()?;
        (beta.is_finite() && beta > 0.0).then_some(Penalty::PerSegment(beta))
    }

    /// A short name for tables and the JSON: `per-segment` or `slope-ach` / `slope-lebarbier`.
    pub fn name(self) -> String {
        match self {
            Penalty::PerSegment(_) => "per-segment".to_owned(),
            Penalty::SlopeHeuristic(shape) => format!("slope-{}", shape.name()),
        }
    }
}

/// K̂ for the costs `costs[K − 1]` = V_K of M = `frames` frames, seen every `decimation`-th
/// frame (the costs are scaled by it to the full sequence's units before β applies).
///
/// ```
/// use deformseg::segmenter::kernel::penalty::{choose, Penalty};
/// let costs = [50.0, 20.0, 4.0, 3.0, 2.5];
/// assert_eq!(choose(&costs, 100, 1, Penalty::PerSegment(2.0)).segments, 3);
/// assert_eq!(choose(&costs, 100, 1, Penalty::PerSegment(20.0)).segments, 2);
/// ```
pub fn choose(costs: &[f64], frames: usize, decimation: usize, penalty: Penalty) -> Selection {
    match penalty {
        Penalty::SlopeHeuristic(shape) => select(costs, frames, shape),
        Penalty::PerSegment(beta) => {
            let scale = decimation as f64;
            let segments = (1..=costs.len())
                .filter(|&k| costs[k - 1].is_finite())
                .min_by(|&a, &b| {
                    let total = |k: usize| costs[k - 1] * scale + beta * k as f64;
                    total(a).total_cmp(&total(b)).then(a.cmp(&b))
                })
                .unwrap_or(1);
            Selection {
                segments,
                constants: (beta, 0.0),
            }
        }
    }
}

/// Every segmentation a per-segment penalty gives, each with its stretch of β, β decreasing
/// ([`super::KernelTable::penalised_path`]).
pub type PenalisedPath = Vec<(PathStep, Vec<usize>)>;

/// One stretch of the penalised path: every β in [`low`, `high`) chooses `segments` (at a
/// breakpoint the totals tie, and [`choose`] takes the smaller K).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathStep {
    /// Inclusive lower end of β (0 for the last step).
    pub low: f64,
    /// Exclusive upper end of β (∞ for the first step).
    pub high: f64,
    /// K chosen there.
    pub segments: usize,
}

/// What [`choose`] with [`Penalty::PerSegment`] gives for every β > 0, as the steps of the
/// lower convex hull of (K, V_K), β decreasing from ∞: each breakpoint is the β at which
/// the next K's total falls to the current one's, (V_K − V_K') / (K' − K). This is how a
/// penalty is learned (Hocking et al. 2013): a sequence's errors are constant on each step.
///
/// ```
/// use deformseg::segmenter::kernel::penalty::{choose, penalty_path, Penalty};
/// let costs = [50.0, 20.0, 4.0, 3.0, 2.5];
/// let path = penalty_path(&costs);
/// assert_eq!(path.iter().map(|s| s.segments).collect::<Vec<_>>(), vec![1, 2, 3, 4, 5]);
/// for step in &path {
///     let beta = match (step.low > 0.0, step.high.is_finite()) {
///         (true, true) => 0.5 * (step.low + step.high),
///         (true, false) => 2.0 * step.low,
///         (false, _) => 0.5 * step.high,
///     };
///     assert_eq!(choose(&costs, 100, 1, Penalty::PerSegment(beta)).segments, step.segments);
/// }
/// ```
pub fn penalty_path(costs: &[f64]) -> Vec<PathStep> {
    let Some(mut current) = (1..=costs.len()).find(|&k| costs[k - 1].is_finite()) else {
        return vec![PathStep {
            low: 0.0,
            high: f64::INFINITY,
            segments: 1,
        }];
    };
    let mut high = f64::INFINITY;
    let mut path = Vec::new();
    loop {
        // The next K: the largest breakpoint below the current step's top; on a tie the
        // larger K, which every smaller β then prefers.
        let next = (current + 1..=costs.len())
            .filter(|&k| costs[k - 1].is_finite())
            .map(|k| {
                (
                    (costs[current - 1] - costs[k - 1]) / (k - current) as f64,
                    k,
                )
            })
            .filter(|&(beta, _)| beta > 0.0)
            .max_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        match next {
            Some((beta, k)) => {
                // Rounding may put a collinear point's breakpoint a hair above the last.
                let beta = beta.min(high);
                path.push(PathStep {
                    low: beta,
                    high,
                    segments: current,
                });
                (high, current) = (beta, k);
            }
            _ => {
                path.push(PathStep {
                    low: 0.0,
                    high,
                    segments: current,
                });
                return path;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn every_step_of_the_path_is_what_choose_gives_for_its_betas() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for _ in 0..50 {
            // Decreasing costs, not convex: some K are never chosen.
            let mut cost = 1000.0;
            let costs: Vec<f64> = (0..30)
                .map(|_| {
                    cost -= rng.random_range(0.0..60.0);
                    cost
                })
                .collect();
            let path = penalty_path(&costs);
            assert_eq!(path[0].high, f64::INFINITY);
            assert_eq!(path.last().unwrap().low, 0.0);
            for pair in path.windows(2) {
                assert_eq!(pair[0].low, pair[1].high);
            }
            for _ in 0..200 {
                let beta = rng.random_range(0.01..200.0);
                let step = path
                    .iter()
                    .find(|s| beta >= s.low && beta < s.high)
                    .expect("the steps cover every β > 0");
                let chosen = choose(&costs, 100, 1, Penalty::PerSegment(beta)).segments;
                assert_eq!(step.segments, chosen, "β = {beta}");
            }
        }
    }
}
