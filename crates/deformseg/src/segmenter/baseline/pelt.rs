//! PELT (Killick, Fearnhead & Eckley 2012): exact optimal partitioning with pruning, for a
//! piecewise-constant mean.
//!
//! The cost of a segment [s, t) is its squared error about its mean,
//! C(s, t) = Σ ‖x_j‖² − ‖Σ x_j‖² / (t − s), from prefix sums in O(D). The objective is
//! Σ C + β per segment. The default penalty is BIC for a change of mean in D dimensions with
//! noise variance σ²: β = σ² · D · ln M, with σ² estimated from the first differences of the
//! frames (σ² = Σ ‖x_{j+1} − x_j‖² / (2 (M − 1) D), robust to the changes themselves when
//! segments are long).

use super::Features;

/// Boundaries (sorted, starting with 0) minimising Σ C + β (β: BIC when `penalty` is None).
pub fn segment(features: &Features, penalty: Option<f64>) -> Vec<usize> {
    let frames = features.frames();
    if frames < 2 {
        return vec![0];
    }
    let dims = features.dims();
    let beta = penalty.unwrap_or_else(|| bic_penalty(features));
    // Prefix sums: sums[t] = Σ_{j<t} x_j (D values), squares[t] = Σ_{j<t} ‖x_j‖².
    let mut sums = vec![0.0; (frames + 1) * dims];
    let mut squares = vec![0.0; frames + 1];
    for t in 0..frames {
        let x = features.frame(t);
        for d in 0..dims {
            sums[(t + 1) * dims + d] = sums[t * dims + d] + x[d];
        }
        squares[t + 1] = squares[t] + x.iter().map(|v| v * v).sum::<f64>();
    }
    let cost = |s: usize, t: usize| {
        let n = (t - s) as f64;
        let mut norm = 0.0;
        for d in 0..dims {
            let v = sums[t * dims + d] - sums[s * dims + d];
            norm += v * v;
        }
        (squares[t] - squares[s] - norm / n).max(0.0)
    };
    let mut best = vec![0.0; frames + 1];
    let mut previous = vec![0usize; frames + 1];
    best[0] = -beta;
    let mut candidates = vec![0usize];
    for t in 1..=frames {
        let (value, from) = candidates
            .iter()
            .map(|&s| (best[s] + cost(s, t) + beta, s))
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
            .expect("the candidate list is never empty");
        best[t] = value;
        previous[t] = from;
        candidates.retain(|&s| best[s] + cost(s, t) <= best[t]);
        candidates.push(t);
    }
    let mut boundaries = Vec::new();
    let mut t = frames;
    while t > 0 {
        t = previous[t];
        boundaries.push(t);
    }
    boundaries.reverse();
    boundaries
}

/// β = σ² · D · ln M, σ² from first differences.
pub fn bic_penalty(features: &Features) -> f64 {
    let (frames, dims) = (features.frames(), features.dims());
    let mut total = 0.0;
    for t in 1..frames {
        total += features
            .frame(t)
            .iter()
            .zip(features.frame(t - 1))
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>();
    }
    let sigma2 = total / (2.0 * (frames - 1).max(1) as f64 * dims.max(1) as f64);
    sigma2.max(1e-12) * dims as f64 * (frames as f64).ln()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn piecewise_constant_means_are_recovered() {
        let levels = [(0.0, 30), (5.0, 20), (-2.0, 40)];
        let mut values = Vec::new();
        let mut i = 0u64;
        for (level, length) in levels {
            for _ in 0..length {
                i += 1;
                let noise = ((i * 2654435761) % 1000) as f64 / 1000.0 - 0.5;
                values.extend_from_slice(&[level + 0.1 * noise, -level]);
            }
        }
        let features = Features::new(90, 2, values);
        assert_eq!(segment(&features, None), vec![0, 30, 50]);
        // A huge penalty allows no change.
        assert_eq!(segment(&features, Some(1e12)), vec![0]);
    }
}
