//! What of each frame the kernel compares: its normalised descriptors as they are, or only
//! their direction.
//!
//! Eq. (1) maps an undeformed triangle to 1, so z = 1 − s̄ is 0 at rest and grows with the
//! deformation. [`Embedding::Descriptors`] compares the frame vectors s̄ themselves (D_f of
//! eq. 2). [`Embedding::Directions`] compares which pattern of triangles deforms, whatever
//! how much: a face whose expression ramps up and back down keeps one direction throughout,
//! and changes direction where the next expression takes over, while its distance to rest
//! rises and falls. The direction is taken of the frame's coordinates c on the
//! [`COMPONENTS`] leading principal patterns of z (uncentred, so rest stays at the origin;
//! noise spread over every triangle falls mostly outside them), as c / (‖c‖ + ε) with ε a
//! tenth of the size of the frames nearest rest, so that frames of
//! rounding size stay near the origin.
//!
//! The patterns are fitted on at most 2,000 frames ([`crate::principal_patterns`]); every
//! frame is then projected on them.

use std::borrow::Cow;

use rayon::prelude::*;

use crate::descriptor::strain::StrainMatrix;

/// The frame vectors the kernel sees.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Embedding {
    /// The normalised descriptors s̄ (the paper's frame vectors).
    Descriptors,
    /// The unit direction of 1 − s̄.
    Directions,
}

impl Embedding {
    /// The name in the JSON and tables.
    pub fn name(self) -> &'static str {
        match self {
            Embedding::Descriptors => "descriptors",
            Embedding::Directions => "directions",
        }
    }

    /// The frames of `normalised` (M × N) as this embedding sees them.
    ///
    /// ```
    /// use deformseg::descriptor::strain::StrainMatrix;
    /// use deformseg::segmenter::kernel::embedding::Embedding;
    /// // Rest, then one pattern at two strengths, then another pattern.
    /// let frames = StrainMatrix::from_frame_major(
    ///     4, 2, vec![1.0, 1.0, 0.8, 1.0, 0.4, 1.0, 1.0, 0.5]);
    /// let seen = Embedding::Directions.view(&frames);
    /// let distance = |a: usize, b: usize| -> f32 {
    ///     seen.frame(a).iter().zip(seen.frame(b)).map(|(x, y)| (x - y).powi(2)).sum::<f32>().sqrt()
    /// };
    /// assert!(seen.frame(0).iter().all(|&v| v == 0.0));
    /// assert!(distance(1, 2) < 0.2 && distance(1, 3) > 1.0);
    /// ```
    pub fn view(self, normalised: &StrainMatrix) -> Cow<'_, StrainMatrix> {
        self.view_and_sizes(normalised, false).0
    }

    /// [`Self::view`] and, when `with_sizes`, each frame's [`deformation_sizes`]: from one
    /// fit of the principal patterns when the embedding (directions) needs them anyway.
    pub fn view_and_sizes(
        self,
        normalised: &StrainMatrix,
        with_sizes: bool,
    ) -> (Cow<'_, StrainMatrix>, Option<Vec<f64>>) {
        match self {
            Embedding::Descriptors => (
                Cow::Borrowed(normalised),
                with_sizes.then(|| deformation_sizes(normalised)),
            ),
            Embedding::Directions => {
                let coordinates = principal_coordinates(normalised);
                let sizes = sizes_of(&coordinates);
                let view = directions(&coordinates, &sizes);
                (Cow::Owned(view), with_sizes.then_some(sizes))
            }
        }
    }
}

/// Principal coordinates kept: the deformation's leading patterns, below which vertex
/// noise spread over every triangle would swamp a small deformation's direction.
pub const COMPONENTS: usize = 16;

/// Frames fitted for the principal patterns at most (every r-th frame of longer inputs).
const FITTED_FRAMES: usize = 2000;

/// Per frame, the unit direction of its `coordinates` on the [`COMPONENTS`] leading
/// principal patterns of z = 1 − s̄ (uncentred, so that rest stays at the origin), given
/// their lengths `norms`; 0 for frames at rest.
fn directions(coordinates: &[Vec<f64>], norms: &[f64]) -> StrainMatrix {
    let frames = coordinates.len();
    let components = coordinates.first().map_or(0, Vec::len);
    if components == 0 {
        return StrainMatrix::from_frame_major(frames, 0, Vec::new());
    }
    let floor = noise_floor(norms);
    let mut values = vec![0.0f32; frames * components];
    values
        .par_chunks_mut(components)
        .zip(coordinates)
        .zip(norms)
        .for_each(|((row, coordinates), &norm)| {
            if norm > 0.0 {
                for (out, c) in row.iter_mut().zip(coordinates) {
                    *out = (c / (norm + floor)) as f32;
                }
            }
        });
    StrainMatrix::from_frame_major(frames, components, values)
}

/// Per frame, the size of its deformation: ‖c‖, the length of its coordinates on the
/// [`COMPONENTS`] leading principal patterns of z = 1 − s̄ (0 at rest; vertex noise spread
/// over every triangle falls mostly outside the patterns, so it adds little).
pub fn deformation_sizes(normalised: &StrainMatrix) -> Vec<f64> {
    sizes_of(&principal_coordinates(normalised))
}

/// ‖c‖ of each frame's coordinates.
fn sizes_of(coordinates: &[Vec<f64>]) -> Vec<f64> {
    coordinates
        .iter()
        .map(|c| c.iter().map(|v| v * v).sum::<f64>().sqrt())
        .collect()
}

/// Per frame, its coordinates c on the leading principal patterns of z = 1 − s̄ (M rows of
/// up to [`COMPONENTS`] values; empty rows when z has no pattern).
fn principal_coordinates(normalised: &StrainMatrix) -> Vec<Vec<f64>> {
    let (frames, width) = (normalised.frames(), normalised.triangles());
    let basis = principal_patterns(normalised);
    let components = basis.len() / width.max(1);
    (0..frames)
        .into_par_iter()
        .map(|f| {
            let z: Vec<f64> = normalised
                .frame(f)
                .iter()
                .map(|&v| 1.0 - f64::from(v))
                .collect();
            (0..components)
                .map(|c| {
                    let pattern = &basis[c * width..(c + 1) * width];
                    z.iter().zip(pattern).map(|(a, b)| a * b).sum()
                })
                .collect()
        })
        .collect()
}

/// The floor ε added to each frame's size before dividing by it, as a share of the 10th
/// percentile of the frames' sizes (the frames nearest rest). A tenth, chosen on the
/// development split (session 11; shares 0 to 4 tried, docs/method.md step 1): the whole
/// percentile (sessions 6–10) drew the frames near rest together near the origin, and the
/// faces' boundaries away from the rest between expressions (development faces 0.747
/// against 0.830 with a tenth, the same as with no floor at all).
const NOISE_FLOOR_SHARE: f64 = 0.1;

/// ε: [`NOISE_FLOOR_SHARE`] of the 10th percentile of the frames' sizes. Dividing by
/// size + ε instead of size keeps frames of rounding size near the origin rather than
/// scattering them in random directions.
fn noise_floor(norms: &[f64]) -> f64 {
    let mut sorted = norms.to_vec();
    sorted.sort_by(f64::total_cmp);
    NOISE_FLOOR_SHARE * sorted.get(sorted.len() / 10).copied().unwrap_or(0.0)
}

/// The leading principal patterns of z (fitted on at most [`FITTED_FRAMES`] frames),
/// pattern-major: `COMPONENTS` (or the rank, if less) runs of N values, unit length.
fn principal_patterns(normalised: &StrainMatrix) -> Vec<f64> {
    let (frames, width) = (normalised.frames(), normalised.triangles());
    let step = frames.div_ceil(FITTED_FRAMES).max(1);
    let rows: Vec<usize> = (0..frames).step_by(step).collect();
    let z = faer::Mat::<f64>::from_fn(rows.len(), width, |i, j| {
        1.0 - f64::from(normalised.frame(rows[i])[j])
    });
    crate::principal_patterns::principal_patterns(z.as_ref(), COMPONENTS)
}
