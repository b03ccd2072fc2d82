//! PCA of a window of frames, by whichever of its two equal forms is smaller.
//!
//! For n frames of D values, centred, the non-zero eigenvalues of the scatter matrix
//! X_cᵀ X_c (D × D) are those of the centred Gram matrix X_c X_cᵀ (n × n). The n × n form
//! is taken when n ≤ D, so that a few frames of a large mesh cost little; a principal
//! direction is then v = X_cᵀ u / √λ.

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatRef, Par, Side};

use super::Features;

/// The PCA of a window: its mean, eigenvalues (descending, ≥ 0) and, when asked, the
/// leading principal directions.
#[derive(Debug, Clone)]
pub struct WindowPca {
    /// The mean frame, D values.
    pub mean: Vec<f64>,
    /// Eigenvalues of the scatter matrix, descending (min(n, D) of them).
    pub eigenvalues: Vec<f64>,
    /// D × r unit principal directions, for the first r eigenvalues (empty if not asked).
    pub directions: Mat<f64>,
}

impl WindowPca {
    /// Fits frames `range` of `features`; `directions` leading directions are kept.
    pub fn fit(features: &Features, range: std::ops::Range<usize>, directions: usize) -> Self {
        Self::fit_with(features, range, Directions::Count(directions))
    }

    /// Fits frames `range` and keeps the directions of the smallest rank holding more than
    /// `energy` of the total (one eigendecomposition for both).
    pub fn fit_for_energy(features: &Features, range: std::ops::Range<usize>, energy: f64) -> Self {
        Self::fit_with(features, range, Directions::ForEnergy(energy))
    }

    fn fit_with(features: &Features, range: std::ops::Range<usize>, wanted: Directions) -> Self {
        let (n, d) = (range.len(), features.dims());
        let mut mean = vec![0.0; d];
        for f in range.clone() {
            for (m, v) in mean.iter_mut().zip(features.frame(f)) {
                *m += v;
            }
        }
        mean.iter_mut().for_each(|m| *m /= n.max(1) as f64);
        let mut centred = features.frames_slice(range).to_vec();
        for frame in centred.chunks_exact_mut(d.max(1)) {
            for (v, m) in frame.iter_mut().zip(&mean) {
                *v -= m;
            }
        }
        // Column-major D × n: one column per frame.
        let x = MatRef::from_column_major_slice(&centred, d, n);
        let (eigenvalues, directions) = if n <= d {
            gram_form(x, wanted)
        } else {
            scatter_form(x, wanted)
        };
        Self {
            mean,
            eigenvalues,
            directions,
        }
    }

    /// The smallest r whose leading eigenvalues hold more than `energy` of the total
    /// (at least 1).
    pub fn rank_for_energy(&self, energy: f64) -> usize {
        rank_for_energy(&self.eigenvalues, energy)
    }

    /// Σ of the eigenvalues after the first r: the squared error of projecting the window
    /// onto its r leading directions.
    pub fn residual(&self, r: usize) -> f64 {
        self.eigenvalues.iter().skip(r).sum()
    }
}

/// How many principal directions to keep.
#[derive(Debug, Clone, Copy)]
enum Directions {
    Count(usize),
    ForEnergy(f64),
}

impl Directions {
    fn needed(self) -> bool {
        !matches!(self, Directions::Count(0))
    }

    fn count(self, eigenvalues: &[f64]) -> usize {
        match self {
            Directions::Count(r) => r,
            Directions::ForEnergy(energy) => rank_for_energy(eigenvalues, energy),
        }
    }
}

fn rank_for_energy(eigenvalues: &[f64], energy: f64) -> usize {
    let total: f64 = eigenvalues.iter().sum();
    if total <= 0.0 {
        return 1;
    }
    let mut held = 0.0;
    for (i, l) in eigenvalues.iter().enumerate() {
        held += l;
        if held > energy * total {
            return i + 1;
        }
    }
    eigenvalues.len().max(1)
}

/// Eigenvalues of the n × n centred Gram matrix, descending, and directions X_c u / √λ.
fn gram_form(x: MatRef<'_, f64>, wanted: Directions) -> (Vec<f64>, Mat<f64>) {
    let n = x.ncols();
    let mut gram = Mat::<f64>::zeros(n, n);
    matmul(
        gram.as_mut(),
        Accum::Replace,
        x.transpose(),
        x,
        1.0,
        Par::Seq,
    );
    crate::dissimilarity::avx_transition::clear_upper_state();
    let (values, vectors) = descending_eigen(&gram, wanted.needed());
    let r = if wanted.needed() {
        wanted.count(&values).min(n)
    } else {
        0
    };
    let mut directions = Mat::<f64>::zeros(x.nrows(), r);
    for j in 0..r {
        if values[j] > 0.0 {
            let u = vectors.col(j);
            let scale = 1.0 / values[j].sqrt();
            for i in 0..x.nrows() {
                directions[(i, j)] = scale * (0..n).map(|a| x[(i, a)] * u[a]).sum::<f64>();
            }
        }
    }
    (values, directions)
}

/// Eigenvalues of the D × D scatter matrix, descending, and its eigenvectors.
fn scatter_form(x: MatRef<'_, f64>, wanted: Directions) -> (Vec<f64>, Mat<f64>) {
    let d = x.nrows();
    let mut scatter = Mat::<f64>::zeros(d, d);
    matmul(
        scatter.as_mut(),
        Accum::Replace,
        x,
        x.transpose(),
        1.0,
        Par::Seq,
    );
    crate::dissimilarity::avx_transition::clear_upper_state();
    let (values, vectors) = descending_eigen(&scatter, wanted.needed());
    let r = if wanted.needed() {
        wanted.count(&values).min(d)
    } else {
        0
    };
    let directions = Mat::from_fn(d, r, |i, j| vectors[(i, j)]);
    (values, directions)
}

/// Eigenvalues (clamped at 0) in descending order, with eigenvectors as columns in the same
/// order when `vectors` is set (an empty matrix otherwise).
fn descending_eigen(matrix: &Mat<f64>, vectors: bool) -> (Vec<f64>, Mat<f64>) {
    let eigen = descending_eigen_of(matrix, vectors);
    crate::dissimilarity::avx_transition::clear_upper_state();
    eigen
}

/// [`descending_eigen`] before leaving faer's kernels.
fn descending_eigen_of(matrix: &Mat<f64>, vectors: bool) -> (Vec<f64>, Mat<f64>) {
    let n = matrix.nrows();
    if vectors {
        match matrix.self_adjoint_eigen(Side::Lower) {
            Ok(eigen) => {
                let s = eigen.S();
                let u = eigen.U();
                let values = (0..n).rev().map(|i| s[i].max(0.0)).collect();
                let ordered = Mat::from_fn(n, n, |i, j| u[(i, n - 1 - j)]);
                (values, ordered)
            }
            Err(_) => (vec![0.0; n], Mat::zeros(n, n)),
        }
    } else {
        let mut values = matrix
            .self_adjoint_eigenvalues(Side::Lower)
            .unwrap_or_else(|_| vec![0.0; n]);
        values.iter_mut().for_each(|v| *v = v.max(0.0));
        values.reverse();
        (values, Mat::zeros(0, 0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_forms_give_the_same_eigenvalues() {
        // 5 frames of 3 values (scatter form) and the same 5 frames padded to 8 values
        // (Gram form) have the same spectrum.
        let small: Vec<f64> = (0..15).map(|i| ((i * 7) % 11) as f64).collect();
        let padded: Vec<f64> = small
            .chunks(3)
            .flat_map(|f| f.iter().copied().chain([0.0; 5]))
            .collect();
        let a = WindowPca::fit(&Features::new(5, 3, small), 0..5, 2);
        let b = WindowPca::fit(&Features::new(5, 8, padded), 0..5, 2);
        for (x, y) in a.eigenvalues.iter().zip(&b.eigenvalues) {
            assert!(
                (x - y).abs() < 1e-9,
                "{:?} vs {:?}",
                a.eigenvalues,
                b.eigenvalues
            );
        }
        assert!(b.eigenvalues[3..].iter().all(|v| v.abs() < 1e-9));
        // Directions are unit vectors and agree up to sign.
        for j in 0..2 {
            let dot: f64 = (0..3)
                .map(|i| a.directions[(i, j)] * b.directions[(i, j)])
                .sum();
            assert!((dot.abs() - 1.0).abs() < 1e-9, "direction {j}: {dot}");
        }
    }
}
