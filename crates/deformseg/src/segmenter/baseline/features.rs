//! The per-frame vectors the baselines work on: M frames × D values, frame-major.

use std::borrow::Cow;

use faer::Mat;

use crate::descriptor::normalise::normalised;
use crate::descriptor::strain::StrainMatrix;
use crate::error::Result;
use crate::sequence::FrameSource;

/// M frame vectors of D values each, frame-major.
#[derive(Debug, Clone, PartialEq)]
pub struct Features {
    frames: usize,
    dims: usize,
    values: Vec<f64>,
}

impl Features {
    /// Wraps M × D frame-major values.
    ///
    /// # Panics
    /// If `values.len()` is not `frames * dims`.
    pub fn new(frames: usize, dims: usize, values: Vec<f64>) -> Self {
        assert_eq!(
            values.len(),
            frames * dims,
            "values must hold M × D entries"
        );
        Self {
            frames,
            dims,
            values,
        }
    }

    /// The paper's vectors: normalised strains s̄^p = exp(−0.5 s² / δ²) (eq. 1).
    pub fn normalised_strains(strains: &StrainMatrix, sigma: f64) -> Self {
        let values = strains
            .as_slice()
            .iter()
            .map(|&s| normalised(f64::from(s), sigma))
            .collect();
        Self::new(strains.frames(), strains.triangles(), values)
    }

    /// Vertex positions (3V values a frame), each frame rigidly aligned to `reference`
    /// (Kabsch: the rotation and translation that minimise the squared distances).
    pub fn aligned_positions(source: &dyn FrameSource, reference: &[[f64; 3]]) -> Result<Self> {
        let vertices = source.topology().vertex_count;
        let mut values = Vec::with_capacity(source.frame_count() * vertices * 3);
        for index in 0..source.frame_count() {
            let frame: Cow<'_, [[f64; 3]]> = source.frame(index)?;
            for point in align(&frame, reference) {
                values.extend_from_slice(&point);
            }
        }
        Ok(Self::new(source.frame_count(), vertices * 3, values))
    }

    /// M.
    pub fn frames(&self) -> usize {
        self.frames
    }

    /// D.
    pub fn dims(&self) -> usize {
        self.dims
    }

    /// Frame `frame`'s D values.
    pub fn frame(&self, frame: usize) -> &[f64] {
        &self.values[frame * self.dims..(frame + 1) * self.dims]
    }

    /// Frames `range` as one frame-major slice.
    pub fn frames_slice(&self, range: std::ops::Range<usize>) -> &[f64] {
        &self.values[range.start * self.dims..range.end * self.dims]
    }

    /// The same vectors in reverse time order.
    pub fn reversed(&self) -> Self {
        let values = (0..self.frames)
            .rev()
            .flat_map(|f| self.frame(f).iter().copied())
            .collect();
        Self::new(self.frames, self.dims, values)
    }
}

/// `points` moved by the rigid motion that best maps them onto `target` (same length).
fn align(points: &[[f64; 3]], target: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let centroid = |p: &[[f64; 3]]| {
        let mut c = [0.0; 3];
        for q in p {
            (0..3).for_each(|k| c[k] += q[k]);
        }
        c.map(|v| v / p.len().max(1) as f64)
    };
    let (cp, ct) = (centroid(points), centroid(target));
    let mut covariance = Mat::<f64>::zeros(3, 3);
    for (p, t) in points.iter().zip(target) {
        for a in 0..3 {
            for b in 0..3 {
                covariance[(a, b)] += (p[a] - cp[a]) * (t[b] - ct[b]);
            }
        }
    }
    let rotation = match covariance.svd() {
        Ok(svd) => {
            let (u, v) = (svd.U(), svd.V());
            let mut r = v * u.transpose();
            if r.determinant() < 0.0 {
                let mut flip = Mat::<f64>::identity(3, 3);
                flip[(2, 2)] = -1.0;
                r = v * &flip * u.transpose();
            }
            r
        }
        Err(_) => Mat::<f64>::identity(3, 3),
    };
    points
        .iter()
        .map(|p| {
            let d = [p[0] - cp[0], p[1] - cp[1], p[2] - cp[2]];
            std::array::from_fn(|a| ct[a] + (0..3).map(|b| rotation[(a, b)] * d[b]).sum::<f64>())
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn alignment_undoes_a_rigid_motion() {
        let target = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 2.0, 0.0],
            [0.0, 0.0, 3.0],
        ];
        let (s, c) = 0.7f64.sin_cos();
        let moved: Vec<[f64; 3]> = target
            .iter()
            .map(|p| {
                [
                    c * p[0] - s * p[1] + 5.0,
                    s * p[0] + c * p[1] - 2.0,
                    p[2] + 1.0,
                ]
            })
            .collect();
        for (a, b) in align(&moved, &target).iter().zip(&target) {
            for k in 0..3 {
                assert!((a[k] - b[k]).abs() < 1e-12, "{a:?} vs {b:?}");
            }
        }
    }
}
