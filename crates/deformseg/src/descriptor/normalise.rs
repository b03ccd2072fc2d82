//! Gaussian normalisation of strains, the paper's eq. (1).

use rayon::prelude::*;

/// Values summed per parallel task. Fixed, so that sums (and every result after them) are
/// the same whatever the number of threads.
const CHUNK: usize = 1 << 16;

/// Σ f(v) over `values`, in fixed chunks summed in parallel, then the chunk sums in order.
fn chunked_sum(values: &[f32], f: impl Fn(f64) -> f64 + Sync) -> f64 {
    let partial: Vec<f64> = values
        .par_chunks(CHUNK)
        .map(|chunk| chunk.iter().map(|&v| f(f64::from(v))).sum())
        .collect();
    partial.iter().sum()
}

/// The population standard deviation δ of `values` (divisor N, not N − 1), by two passes in
/// `f64` so that large sequences of small strains do not lose precision. 0 for no values.
pub fn population_std(values: &[f32]) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    let count = values.len() as f64;
    let mean = chunked_sum(values, |v| v) / count;
    let variance = chunked_sum(values, |v| (v - mean) * (v - mean)) / count;
    variance.sqrt()
}

/// Eq. (1) for one strain: s̄ = exp(−0.5 · s² / δ²), a value in [0, 1], 1 for an undeformed
/// triangle and towards 0 for a heavily strained (or abnormal) one; 1 when δ = 0 (nothing
/// deforms).
///
/// ```
/// use deformseg::descriptor::normalise::normalised;
/// assert_eq!(normalised(0.0, 1.0), 1.0);
/// assert!((normalised(1.0, 1.0) - (-0.5f64).exp()).abs() < 1e-15);
/// assert_eq!(normalised(3.0, 0.0), 1.0);
/// ```
#[inline]
pub fn normalised(strain: f64, sigma: f64) -> f64 {
    if sigma == 0.0 {
        return 1.0;
    }
    (-0.5 * strain * strain / (sigma * sigma)).exp()
}

/// Eq. (1) in place on stored strains: each s becomes [`normalised`]`(s, δ)`, computed in
/// `f64` and rounded to `f32` for storage.
pub fn gaussian_normalise(strains: &mut [f32], sigma: f64) {
    strains.par_chunks_mut(CHUNK).for_each(|chunk| {
        for s in chunk {
            *s = normalised(f64::from(*s), sigma) as f32;
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn population_std_uses_divisor_n() {
        assert_eq!(population_std(&[1.0, 3.0]), 1.0);
        assert_eq!(population_std(&[]), 0.0);
    }

    #[test]
    fn zero_sigma_gives_all_ones() {
        let mut strains = vec![0.0; 5];
        let sigma = population_std(&strains);
        gaussian_normalise(&mut strains, sigma);
        assert_eq!(strains, vec![1.0; 5]);
    }
}
