//! The per-frame vectors the baselines work on: M frames × D values, frame-major.

use std::borrow::Cow;

use crate::descriptor::rigid_alignment::align;
use crate::descriptor::strain::StrainMatrix;
use crate::descriptor::vector3::{norm, sub};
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

    /// The paper's frame vectors s̄^p (eq. 1, M × N values a kind, as
    /// [`crate::pipeline::normalise_descriptors`] gives them), widened to `f64`: the values
    /// the paper's D_f compares, and the study's baselines segment.
    pub fn from_normalised(normalised: &StrainMatrix) -> Self {
        let values = normalised
            .as_slice()
            .iter()
            .map(|&v| f64::from(v))
            .collect();
        Self::new(normalised.frames(), normalised.triangles(), values)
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

    /// These aligned positions ([`Self::aligned_positions`]), or `reference` in every frame
    /// with a notice when each frame's vertices lie within `floor` of it, relative to its
    /// size (the diagonal of its bounding box): what a mesh that only moves rigidly leaves
    /// after alignment is rounding, which the baselines would otherwise cut into pieces.
    pub fn or_still(self, reference: &[[f64; 3]], floor: f64) -> (Self, Vec<String>) {
        let size = bounding_diagonal(reference);
        let largest = (0..self.frames)
            .flat_map(|f| self.frame(f).chunks_exact(3).zip(reference))
            .map(|(point, &target)| norm(sub([point[0], point[1], point[2]], target)))
            .fold(0.0, f64::max);
        if self.frames < 2 || largest >= floor * size {
            return (self, Vec::new());
        }
        let values = reference.iter().flatten().copied().cycle();
        let values = values.take(self.values.len()).collect();
        let notice = format!(
            "no deformation: aligned rigidly onto the reference, every vertex lies within \
             {floor:e} of the mesh's size of it (the farthest {:.1e}), which is rounding of a \
             rigid motion; the sequence is one segment",
            largest / size
        );
        (Self::new(self.frames, self.dims, values), vec![notice])
    }

    /// Whether every frame holds the same values as the first (true for at most one).
    pub fn frames_are_equal(&self) -> bool {
        let Some(first) = self.values.get(..self.dims) else {
            return true;
        };
        self.values
            .chunks_exact(self.dims.max(1))
            .all(|frame| frame == first)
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

/// The diagonal of `points`' bounding box (0 for none).
fn bounding_diagonal(points: &[[f64; 3]]) -> f64 {
    let Some(&first) = points.first() else {
        return 0.0;
    };
    let (low, high) = points.iter().fold((first, first), |(low, high), p| {
        (
            std::array::from_fn(|axis| low[axis].min(p[axis])),
            std::array::from_fn(|axis| high[axis].max(p[axis])),
        )
    });
    norm(sub(high, low))
}
