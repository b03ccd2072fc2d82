//! Gaussian normalisation of strains, the paper's eq. (1).

/// The population standard deviation δ of `values` (divisor N, not N − 1), by two passes in
/// `f64` so that large sequences of small strains do not lose precision. 0 for no values.
pub fn population_std(values: &[f64]) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    let count = values.len() as f64;
    let mean = values.iter().sum::<f64>() / count;
    let variance = values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / count;
    variance.sqrt()
}

/// Eq. (1): replaces every strain s by s̄ = exp(−0.5 · s² / δ²), a value in [0, 1], 1 for an
/// undeformed triangle and towards 0 for a heavily strained (or abnormal) one.
///
/// δ = 0 (nothing deforms) makes every s̄ equal to 1.
///
/// ```
/// let mut strains = vec![0.0, 1.0, 2.0];
/// deformseg::normalise::gaussian_normalise(&mut strains, 1.0);
/// assert_eq!(strains[0], 1.0);
/// assert!((strains[1] - (-0.5f64).exp()).abs() < 1e-15);
/// ```
pub fn gaussian_normalise(strains: &mut [f64], sigma: f64) {
    if sigma == 0.0 {
        strains.fill(1.0);
        return;
    }
    let factor = -0.5 / (sigma * sigma);
    for s in strains {
        *s = (factor * *s * *s).exp();
    }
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
