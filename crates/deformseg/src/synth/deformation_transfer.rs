//! The motion of one deforming mesh carried onto another shape of the same connectivity, by
//! deformation transfer (Sumner & Popović, "Deformation Transfer for Triangle Meshes",
//! SIGGRAPH 2004), with the identity correspondence between the two meshes' triangles.
//!
//! Each triangle (v1, v2, v3) gets a fourth vertex v4 = v1 + n / √‖n‖, n = (v2 − v1) ×
//! (v3 − v1), so that its frame V = [v2 − v1, v3 − v1, v4 − v1] is invertible. The source's
//! deformation gradient of triangle j at a frame is S_j = Ṽ_j V_j⁻¹ (deformed frame over rest
//! frame). The target's frame x (its V vertices and one fourth vertex per triangle) minimises
//! Σ_j ‖X̃_j W_j⁻¹ − S_j‖²_F, W_j the target rest's frame of triangle j, plus a pull a millionth
//! as strong towards each target rest vertex moved as its source vertex moves: the sum alone
//! leaves a translation free per connected part (a creature's tubes are several parts, and
//! Sumner & Popović pin one vertex of each), and the pull fixes them without a search for
//! the parts. The three coordinates decouple into one sparse symmetric system,
//! the same at every frame: factored once (faer's Cholesky, dense: the meshes this serves
//! are the test creatures of a few hundred vertices), solved for every frame at once.
//!
//! Strain (the paper's descriptor) is a function of each triangle's deformation gradient, so
//! a segmentation should not change when the motion is carried onto another body: a test
//! checks that the automatic method finds the same boundaries on both within one frame.

use faer::linalg::solvers::Solve;
use faer::{Mat, Side};

use crate::error::{Error, Result};
use crate::mesh::Positions;
use crate::sequence::{FrameSource, Sequence};

/// The pull's weight relative to the mean diagonal of the triangles' normal matrix.
const PULL: f64 = 1e-6;

/// A 3 × 3 matrix, row-major: `m[r][c]`.
type Matrix3 = [[f64; 3]; 3];

/// `source` (M frames of V vertices) carried onto `target_rest` (V vertices, the same
/// connectivity), taking `source_rest` as the source's undeformed shape: M frames of the
/// target. Triangles degenerate in either rest shape are left out of the fit.
///
/// ```
/// use deformseg::synth::deformation_transfer::transfer;
/// use deformseg::sequence::FrameSource;
/// let creature = deformseg::synth::creature(&deformseg::synth::SynthConfig {
///     frames: Some(40),
///     ..Default::default()
/// });
/// let rest = creature.sequence.frame(0)?.into_owned();
/// // Onto the same shape, the motion comes back as it was.
/// let again = transfer(&creature.sequence, &rest, &rest)?;
/// let (a, b) = (creature.sequence.frame(30)?, again.frame(30)?);
/// let apart = a.iter().zip(b.iter()).flat_map(|(p, q)| (0..3).map(move |i| (p[i] - q[i]).abs()));
/// assert!(apart.fold(0.0, f64::max) < 1e-6);
/// # Ok::<(), deformseg::Error>(())
/// ```
pub fn transfer(
    source: &dyn FrameSource,
    source_rest: &[[f64; 3]],
    target_rest: &[[f64; 3]],
) -> Result<Sequence> {
    let topology = source.topology().clone();
    let vertices = topology.vertex_count;
    if source_rest.len() != vertices || target_rest.len() != vertices {
        return Err(Error::InvalidSequence {
            message: format!(
                "deformation transfer needs rest shapes of {vertices} vertices, got {} and {}",
                source_rest.len(),
                target_rest.len()
            ),
        });
    }
    // Per triangle kept: its vertices, the source rest's inverse frame and the target rest's
    // coefficients (row k: the weights of v1, v2, v3, v4 in entry k of X̃ W⁻¹).
    let kept: Vec<([usize; 3], Matrix3, [[f64; 4]; 3])> = topology
        .triangles
        .iter()
        .filter_map(|t| {
            let corners = t.map(|v| v as usize);
            let source_inverse = inverse(&frame_of(source_rest, corners))?;
            let target_inverse = inverse(&frame_of(target_rest, corners))?;
            let coefficients = std::array::from_fn(|k| {
                let g = |i: usize| target_inverse[i][k];
                [-(g(0) + g(1) + g(2)), g(0), g(1), g(2)]
            });
            Some((corners, source_inverse, coefficients))
        })
        .collect();
    let unknowns = vertices + kept.len();
    let index = |j: usize, corner: usize, corners: &[usize; 3]| {
        if corner < 3 {
            corners[corner]
        } else {
            vertices + j
        }
    };
    let mut normal = Mat::<f64>::zeros(unknowns, unknowns);
    for (j, (corners, _, coefficients)) in kept.iter().enumerate() {
        for row in coefficients {
            for a in 0..4 {
                for b in 0..4 {
                    normal[(index(j, a, corners), index(j, b, corners))] += row[a] * row[b];
                }
            }
        }
    }
    let pull = PULL * (0..unknowns).map(|i| normal[(i, i)]).sum::<f64>() / unknowns as f64;
    for v in 0..vertices {
        normal[(v, v)] += pull;
    }
    let factor = normal
        .llt(Side::Lower)
        .map_err(|_| Error::InvalidSequence {
            message: "deformation transfer: the target's system is not positive definite \
                  (a part of the mesh with no triangle left?)"
                .to_owned(),
        })?;
    crate::dissimilarity::avx_transition::clear_upper_state();
    let frames = source.frame_count();
    let mut right = Mat::<f64>::zeros(unknowns, 3 * frames);
    for f in 0..frames {
        let positions = source.frame(f)?;
        for (j, (corners, source_inverse, coefficients)) in kept.iter().enumerate() {
            let gradient = product(&frame_of(&positions, *corners), source_inverse);
            for (k, row) in coefficients.iter().enumerate() {
                for (corner, &weight) in row.iter().enumerate() {
                    for axis in 0..3 {
                        right[(index(j, corner, corners), 3 * f + axis)] +=
                            weight * gradient[axis][k];
                    }
                }
            }
        }
        for v in 0..vertices {
            for axis in 0..3 {
                let moved = target_rest[v][axis] + positions[v][axis] - source_rest[v][axis];
                right[(v, 3 * f + axis)] += pull * moved;
            }
        }
    }
    let solved = factor.solve(&right);
    crate::dissimilarity::avx_transition::clear_upper_state();
    let frames: Vec<Positions> = (0..frames)
        .map(|f| {
            (0..vertices)
                .map(|v| std::array::from_fn(|axis| solved[(v, 3 * f + axis)]))
                .collect()
        })
        .collect();
    Sequence::new(topology, frames)
}

/// The triangle's frame [v2 − v1, v3 − v1, v4 − v1] as columns, v4 = v1 + n / √‖n‖.
fn frame_of(positions: &[[f64; 3]], corners: [usize; 3]) -> Matrix3 {
    let [p1, p2, p3] = corners.map(|c| positions[c]);
    let e1: [f64; 3] = std::array::from_fn(|i| p2[i] - p1[i]);
    let e2: [f64; 3] = std::array::from_fn(|i| p3[i] - p1[i]);
    let n = [
        e1[1] * e2[2] - e1[2] * e2[1],
        e1[2] * e2[0] - e1[0] * e2[2],
        e1[0] * e2[1] - e1[1] * e2[0],
    ];
    let scale = 1.0 / n.iter().map(|v| v * v).sum::<f64>().sqrt().sqrt();
    std::array::from_fn(|r| [e1[r], e2[r], n[r] * scale])
}

/// The inverse of `m`, or `None` when it is (near) singular.
fn inverse(m: &Matrix3) -> Option<Matrix3> {
    let cofactor = |r: usize, c: usize| {
        let (r1, r2) = ((r + 1) % 3, (r + 2) % 3);
        let (c1, c2) = ((c + 1) % 3, (c + 2) % 3);
        m[r1][c1] * m[r2][c2] - m[r1][c2] * m[r2][c1]
    };
    let determinant: f64 = (0..3).map(|c| m[0][c] * cofactor(0, c)).sum();
    let size: f64 = m.iter().flatten().map(|v| v.abs()).fold(0.0, f64::max);
    // Written so that a NaN determinant is singular too.
    let regular = determinant.abs() > 1e-12 * size.powi(3);
    if !regular {
        return None;
    }
    Some(std::array::from_fn(|r| {
        std::array::from_fn(|c| cofactor(c, r) / determinant)
    }))
}

/// a · b.
fn product(a: &Matrix3, b: &Matrix3) -> Matrix3 {
    std::array::from_fn(|r| std::array::from_fn(|c| (0..3).map(|i| a[r][i] * b[i][c]).sum()))
}
