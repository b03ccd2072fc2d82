//! The rigid motion that best maps one set of points onto another (Kabsch): what the
//! baselines' aligned positions ([`crate::segmenter::baseline`]) and the frames' speeds
//! ([`super::frame_speed`]) take away so that a mesh moving as a whole does not count.

use faer::Mat;

use super::vector3::{centroid, sub};

/// `points` moved by the rotation and translation that minimise the sum of squared
/// distances to `target` (both V × 3, the same vertices in the same order). Reflections are
/// excluded; a degenerate set (all points on a line, say) may get any of its best rotations,
/// and one whose covariance has no SVD is only translated.
///
/// ```
/// use deformseg::descriptor::rigid_alignment::align;
/// let target = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 2.0, 0.0]];
/// let moved = [[5.0, 0.0, 1.0], [5.0, 1.0, 1.0], [3.0, 0.0, 1.0]]; // turned and shifted
/// for (a, b) in align(&moved, &target).iter().zip(&target) {
///     assert!((0..3).all(|k| (a[k] - b[k]).abs() < 1e-12));
/// }
/// ```
pub fn align(points: &[[f64; 3]], target: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let (from, to) = (centroid(points), centroid(target));
    let rotation = best_rotation(points, from, target, to);
    points
        .iter()
        .map(|p| {
            let d = sub(*p, from);
            std::array::from_fn(|a| to[a] + (0..3).map(|b| rotation[(a, b)] * d[b]).sum::<f64>())
        })
        .collect()
}

/// The proper rotation R minimising Σ ‖R (p − from) − (t − to)‖²: V Uᵀ from the SVD of the
/// 3 × 3 covariance Σ (p − from)(t − to)ᵀ = U Σ Vᵀ, its last axis flipped when V Uᵀ is a
/// reflection.
fn best_rotation(
    points: &[[f64; 3]],
    from: [f64; 3],
    target: &[[f64; 3]],
    to: [f64; 3],
) -> Mat<f64> {
    let mut covariance = Mat::<f64>::zeros(3, 3);
    for (p, t) in points.iter().zip(target) {
        for a in 0..3 {
            for b in 0..3 {
                covariance[(a, b)] += (p[a] - from[a]) * (t[b] - to[b]);
            }
        }
    }
    match covariance.svd() {
        Ok(svd) => {
            let (u, v) = (svd.U(), svd.V());
            let rotation = v * u.transpose();
            if rotation.determinant() < 0.0 {
                let mut flip = Mat::<f64>::identity(3, 3);
                flip[(2, 2)] = -1.0;
                v * &flip * u.transpose()
            } else {
                rotation
            }
        }
        Err(_) => Mat::<f64>::identity(3, 3),
    }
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

    #[test]
    fn a_mirror_image_is_not_reached_by_a_reflection() {
        // The target is the points mirrored in z: the best proper rotation cannot reach it,
        // and a determinant of +1 says no reflection was used.
        let points = vec![
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0],
            [0.0, 2.0, 0.0],
            [1.0, 1.0, 3.0],
        ];
        let mirrored: Vec<[f64; 3]> = points.iter().map(|p| [p[0], p[1], -p[2]]).collect();
        let (from, to) = (centroid(&points), centroid(&mirrored));
        let rotation = best_rotation(&points, from, &mirrored, to);
        assert!((rotation.determinant() - 1.0).abs() < 1e-12);
    }
}
