//! The leading principal patterns of a set of frame vectors: the right singular vectors of
//! an n frames × N values matrix with the largest singular values (uncentred: the caller
//! centres the rows, or not).
//!
//! Used where a few patterns stand for every frame: the automatic method's directions
//! ([`crate::segmenter::kernel::embedding`]) and the low-rank bounds on D_f of the all-pairs
//! maximum ([`crate::dissimilarity::low_rank_bound`]). The patterns come from an
//! eigendecomposition (faer) of the smaller of the two equal eigenproblems: the N × N
//! scatter AᵀA, whose eigenvectors are the patterns, or the n × n Gram A Aᵀ, whose
//! eigenvectors u give them as Aᵀu / √λ.

use faer::{Mat, MatRef};

/// Up to `count` leading patterns of `rows` (n × N), pattern-major: runs of N values, unit
/// length, largest singular value first. Fewer when the rank is lower (eigenvalues below
/// 1e-12 of the largest are dropped); none when the decomposition fails.
///
/// ```
/// use faer::Mat;
/// use deformseg::principal_patterns::principal_patterns;
/// // Three frames along (1, 1, 0) at different sizes: one pattern.
/// let rows = Mat::<f64>::from_fn(3, 3, |i, j| if j < 2 { (i + 1) as f64 } else { 0.0 });
/// let patterns = principal_patterns(rows.as_ref(), 2);
/// assert_eq!(patterns.len(), 3);
/// assert!((patterns[0].abs() - 0.5f64.sqrt()).abs() < 1e-12);
/// ```
pub fn principal_patterns(rows: MatRef<'_, f64>, count: usize) -> Vec<f64> {
    let (n, width) = (rows.nrows(), rows.ncols());
    let scatter = width <= n;
    let square: Mat<f64> = if scatter {
        rows.transpose() * rows
    } else {
        rows * rows.transpose()
    };
    let eigen = square.self_adjoint_eigen(faer::Side::Lower);
    crate::dissimilarity::avx_transition::clear_upper_state();
    let Ok(eigen) = eigen else {
        return Vec::new();
    };
    let (values, vectors) = (eigen.S(), eigen.U());
    let size = square.nrows();
    let largest = if size > 0 {
        values[size - 1].max(0.0)
    } else {
        0.0
    };
    let kept = (0..count.min(size))
        .take_while(|&k| {
            let value = values[size - 1 - k];
            value > 1e-12 * largest && value > 0.0
        })
        .count();
    // The eigenvectors of the largest eigenvalues, first first, as rows (kept × size).
    let leading = Mat::<f64>::from_fn(kept, size, |k, i| vectors[(i, size - 1 - k)]);
    if scatter {
        let leading = &leading;
        return (0..kept)
            .flat_map(|k| (0..width).map(move |j| leading[(k, j)]))
            .collect();
    }
    // Of the Gram's, the patterns are uᵀA / √λ: one product (kept × n by n × N) for all,
    // which reads A in place, panel by panel.
    let carried = &leading * rows;
    crate::dissimilarity::avx_transition::clear_upper_state();
    (0..kept)
        .flat_map(|k| {
            let scale = 1.0 / values[size - 1 - k].sqrt();
            let carried = &carried;
            (0..width).map(move |j| carried[(k, j)] * scale)
        })
        .collect()
}
