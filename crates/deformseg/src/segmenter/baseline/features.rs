//! The per-frame vectors the baselines work on: M frames × D values, frame-major.

use std::borrow::Cow;

use crate::descriptor::normalise::normalised;
use crate::descriptor::rigid_alignment::align;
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
