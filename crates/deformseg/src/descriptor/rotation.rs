//! Per-triangle rotation relative to the whole mesh's best-fit motion: a descriptor that
//! sees parts turning rigidly about joints, which strain cannot (a rigid part has no strain).
//!
//! **A triangle's orientation.** With the reference edges written in the orthonormal basis
//! (u, w) of the reference triangle's plane (u along e1, n̂ its unit normal, w = n̂ × u), the
//! deformation gradient of the triangle is F = E' X⁻¹ (3 × 2, as in [`super::strain`]). Its
//! polar decomposition F = Q U, with U = √(FᵀF) (2 × 2, closed form:
//! √C = (C + √det C · I) / √(tr C + 2 √det C)), gives Q = [q1 q2] with orthonormal columns:
//! where the triangle's plane went, with its stretch removed; q3 = q1 × q2 completes the frame.
//!
//! **What the whole mesh would do to it.** A is the linear map that best takes the
//! reference vertices a onto the frame's b (both centred on their centroids, least squares
//! over all vertices equally): A = (Σ b aᵀ)(Σ a aᵀ)⁻¹. The triangle carried by A alone has
//! the deformation gradient A [u w], whose polar factor is Q_A = [p1 p2], p3 = p1 × p2.
//!
//! **The descriptor** of a triangle is the rotation R = Σ_i q_i p_iᵀ between the two frames
//! as its rotation vector θ â (axis-angle), three values in radians. The angle θ ∈ [0, π]
//! comes from cos θ = (tr R − 1)/2 with tr R = Σ q_i · p_i and sin θ = ‖v‖ / 2, v = Σ p_i × q_i
//! (twice R's axial vector, sin θ · 2â), as atan2, which stays accurate for small angles (acos
//! of the trace alone turns rounding of 1e-16 into angles of 1e-8); then θ â = θ v / ‖v‖
//! (v / 2 as θ → 0). Its three components are taken in the carried frame's basis
//! (p1, p2, p3), so that a rigid motion G of the whole frame, which turns both frames and the
//! axis by G, leaves them unchanged.
//!
//! **Why the vector, not the angle alone** (the issue allowed either, "if that measures
//! better"). A head that nods and one that shakes turn the same triangles by the same angles
//! about different axes; so do an arm raised forwards and sideways. On the development split
//! of the corpus, the automatic method with the rotation descriptor measured, creatures /
//! faces / characters / robot clips, 0.848 / 0.757 / 0.783 / 0.797 on the angle and
//! 0.906 / 0.726 / 0.801 / 0.841 on the vector, with the same β and transition ratio (a
//! one-off harness, session 11; docs/method.md). Eq. (1) turns each component c into
//! exp(−c²/2δ²), so a turn and its opposite look alike; the axis is what is kept.
//!
//! So a rigid motion of the whole frame (A = that rotation) gives vectors of rounding size,
//! and so does any uniform linear motion of the mesh, a pure stretch however uneven among
//! them (A = the stretch, and every triangle is carried exactly as A carries it); a part
//! that turns about a joint is carried otherwise than the whole, by the angle of its turn
//! relative to the rest. Where the whole mesh turns, A is its rotation, the "best-fit
//! rotation of the whole mesh"; A also absorbs a global stretch, which a rotation fitted to
//! the vertices alone (Kabsch's) would report as turning on an asymmetric mesh. For a flat
//! reference (Σ a aᵀ singular) a multiple 1e-9 · tr of the identity is added before
//! inverting; only A's action in the triangles' plane is used, which that leaves exact to
//! about 1e-9.

use crate::descriptor::vector3::{add, centroid, cross, dot, edges, norm, scale, sub};
use crate::mesh::Topology;

/// Values per triangle: the rotation vector's three components.
pub const VALUES_PER_TRIANGLE: usize = 3;

/// A deformed triangle whose √det(FᵀF) is at most this fraction of tr(FᵀF) has collapsed
/// to a line: its plane, and so its rotation, is undefined, and its rotation vector is 0.
const COLLAPSED: f64 = 1e-12;

/// One reference triangle: its orthonormal basis (u, w, n̂) and X⁻¹ = [[i00, i01], [0, i11]].
#[derive(Debug, Clone, Copy)]
struct TriangleBasis {
    u: [f64; 3],
    w: [f64; 3],
    normal: [f64; 3],
    inverse: [f64; 3],
}

/// What the reference frame contributes to every rotation: the centred reference vertices
/// (V × 3, for R_g) and each triangle's basis (N; `None` for a triangle with no plane).
#[derive(Debug, Clone)]
pub struct ReferenceRotations {
    centred: Vec<[f64; 3]>,
    bases: Vec<Option<TriangleBasis>>,
}

impl ReferenceRotations {
    /// Precomputes the reference's centred vertices and triangle bases (positions: V × 3).
    pub fn new(positions: &[[f64; 3]], topology: &Topology) -> Self {
        let centre = centroid(positions);
        let bases = topology
            .triangles
            .iter()
            .map(|&triangle| triangle_basis(positions, triangle))
            .collect();
        Self {
            centred: positions.iter().map(|&p| sub(p, centre)).collect(),
            bases,
        }
    }

    /// Writes the rotation vectors of one frame (positions: V × 3, same connectivity) into
    /// `out` (3N values: triangle t's three components at 3t, 3t + 1, 3t + 2), in radians,
    /// each computed in `f64` and stored as `f32`. Returns the index of the first triangle
    /// whose vector is not finite (coordinates whose squares overflow).
    pub fn frame_rotations(
        &self,
        positions: &[[f64; 3]],
        topology: &Topology,
        out: &mut [f32],
    ) -> std::result::Result<(), usize> {
        let global = best_linear_map(&self.centred, positions);
        let mut batch = Batch::default();
        let chunks = topology
            .triangles
            .chunks(BATCH)
            .zip(self.bases.chunks(BATCH))
            .zip(out.chunks_mut(BATCH * VALUES_PER_TRIANGLE));
        for (chunk, ((triangles, bases), slots)) in chunks.enumerate() {
            batch.rotations(positions, triangles, bases, &global);
            for (value, slot) in batch.vectors[..triangles.len()]
                .iter()
                .flatten()
                .zip(&mut *slots)
            {
                *slot = *value as f32;
            }
            if let Some(first) = slots.iter().position(|slot| !slot.is_finite()) {
                return Err(chunk * BATCH + first / VALUES_PER_TRIANGLE);
            }
        }
        Ok(())
    }

    /// [`Self::frame_rotations`] one triangle at a time, by `relative_rotation`: the
    /// definition the batches are checked against.
    #[cfg(test)]
    fn frame_rotations_one_by_one(
        &self,
        positions: &[[f64; 3]],
        topology: &Topology,
    ) -> Vec<[f64; 3]> {
        let global = best_linear_map(&self.centred, positions);
        topology
            .triangles
            .iter()
            .zip(&self.bases)
            .map(|(&triangle, basis)| match basis {
                None => [0.0; 3],
                Some(basis) => relative_rotation(positions, triangle, basis, &global),
            })
            .collect()
    }
}

/// Triangles whose rotations are computed together.
const BATCH: usize = 64;

/// The rotation vectors of up to [`BATCH`] triangles, computed in steps that each run over
/// the whole batch: gathering the vertices, the two frames and their relative rotation up to
/// its angle (no branch, so the compiler vectorises the square roots and divisions), the
/// angles (`atan2`, a library call), then the vectors. Each value is computed with exactly the
/// operations, in the order, of `relative_rotation`, one triangle alone; a test compares the
/// bits. One triangle at a time, `atan2` took 29 % of the rotation's samples and the frames'
/// arithmetic the rest (perf of the 20,000-frame demo creature's strain+rotation); batched,
/// that arithmetic runs two lanes at a time and the triangles' chains overlap.
struct Batch {
    own: [[[f64; 3]; 2]; BATCH],
    carried: [[[f64; 3]; 2]; BATCH],
    /// The carried frame p (rows p1, p2, p3).
    frames: [[[f64; 3]; 3]; BATCH],
    twice_axial: [[f64; 3]; BATCH],
    sines: [f64; BATCH],
    cosines: [f64; BATCH],
    angles: [f64; BATCH],
    /// Whether the triangle has a plane in the reference, and neither frame has collapsed.
    defined: [bool; BATCH],
    vectors: [[f64; 3]; BATCH],
}

impl Default for Batch {
    fn default() -> Self {
        Self {
            own: [[[0.0; 3]; 2]; BATCH],
            carried: [[[0.0; 3]; 2]; BATCH],
            frames: [[[0.0; 3]; 3]; BATCH],
            twice_axial: [[0.0; 3]; BATCH],
            sines: [0.0; BATCH],
            cosines: [0.0; BATCH],
            angles: [0.0; BATCH],
            defined: [false; BATCH],
            vectors: [[0.0; 3]; BATCH],
        }
    }
}

impl Batch {
    /// The rotation vectors of `triangles` (at most [`BATCH`]) into `self.vectors`.
    fn rotations(
        &mut self,
        positions: &[[f64; 3]],
        triangles: &[[u32; 3]],
        bases: &[Option<TriangleBasis>],
        global: &[[f64; 3]; 3],
    ) {
        let n = triangles.len();
        self.gather(positions, triangles, bases, global);
        for i in 0..n {
            let (q, own_defined) = plane_frame_anyway(self.own[i][0], self.own[i][1]);
            let (p, carried_defined) = plane_frame_anyway(self.carried[i][0], self.carried[i][1]);
            let trace: f64 = (0..3).map(|k| dot(q[k], p[k])).sum();
            let twice_axial = (0..3).fold([0.0; 3], |sum, k| add(sum, cross(p[k], q[k])));
            self.sines[i] = 0.5 * norm(twice_axial);
            self.cosines[i] = 0.5 * (trace - 1.0);
            self.twice_axial[i] = twice_axial;
            self.frames[i] = p;
            self.defined[i] &= own_defined && carried_defined;
        }
        for i in 0..n {
            self.angles[i] = self.sines[i].atan2(self.cosines[i]);
        }
        for i in 0..n {
            let (sine, angle, p) = (self.sines[i], self.angles[i], self.frames[i]);
            let factor = if sine > 0.0 {
                angle / (2.0 * sine)
            } else {
                0.5
            };
            let vector = scale(self.twice_axial[i], factor);
            let rotation: [f64; 3] = std::array::from_fn(|k| dot(vector, p[k]));
            self.vectors[i] = if self.defined[i] { rotation } else { [0.0; 3] };
        }
    }

    /// The 3 × 2 maps of the two frames of each triangle, as `relative_rotation` forms
    /// them; a triangle with no plane in the reference gets zero maps and is not defined.
    fn gather(
        &mut self,
        positions: &[[f64; 3]],
        triangles: &[[u32; 3]],
        bases: &[Option<TriangleBasis>],
        global: &[[f64; 3]; 3],
    ) {
        for (i, (&triangle, basis)) in triangles.iter().zip(bases).enumerate() {
            let Some(basis) = basis else {
                (self.own[i], self.carried[i]) = ([[0.0; 3]; 2], [[0.0; 3]; 2]);
                self.defined[i] = false;
                continue;
            };
            let (d1, d2) = edges(positions, triangle);
            let [i00, i01, i11] = basis.inverse;
            self.own[i] = [scale(d1, i00), add(scale(d1, i01), scale(d2, i11))];
            self.carried[i] = [apply(global, basis.u), apply(global, basis.w)];
            self.defined[i] = true;
        }
    }
}

fn triangle_basis(positions: &[[f64; 3]], triangle: [u32; 3]) -> Option<TriangleBasis> {
    let (e1, e2) = edges(positions, triangle);
    let length = norm(e1);
    let area_vector = cross(e1, e2);
    let height = norm(area_vector) / length;
    let u = scale(e1, 1.0 / length);
    let normal = scale(area_vector, 1.0 / norm(area_vector));
    let basis = TriangleBasis {
        u,
        w: cross(normal, u),
        normal,
        inverse: [
            1.0 / length,
            -(dot(e2, e1) / length) / (length * height),
            1.0 / height,
        ],
    };
    let finite = [basis.u, basis.w, basis.normal]
        .iter()
        .flatten()
        .chain(&basis.inverse)
        .all(|v| v.is_finite());
    finite.then_some(basis)
}

/// The rotation vector θ â from the frame A would carry the triangle to, to the triangle's
/// own frame, in the carried frame's basis; 0 when either has collapsed to a line. One
/// triangle alone: the definition of what [`Batch`] computes for many.
#[cfg(test)]
fn relative_rotation(
    positions: &[[f64; 3]],
    triangle: [u32; 3],
    basis: &TriangleBasis,
    global: &[[f64; 3]; 3],
) -> [f64; 3] {
    let (d1, d2) = edges(positions, triangle);
    let [i00, i01, i11] = basis.inverse;
    let own = plane_frame(scale(d1, i00), add(scale(d1, i01), scale(d2, i11)));
    let carried = plane_frame(apply(global, basis.u), apply(global, basis.w));
    let (Some(q), Some(p)) = (own, carried) else {
        return [0.0; 3];
    };
    let trace: f64 = (0..3).map(|i| dot(q[i], p[i])).sum();
    let twice_axial = (0..3).fold([0.0; 3], |sum, i| add(sum, cross(p[i], q[i])));
    let sine = 0.5 * norm(twice_axial);
    let angle = sine.atan2(0.5 * (trace - 1.0));
    // θ â = θ · v / (2 sin θ), and v / 2 in the limit θ → 0 (also at θ = π exactly, where
    // v vanishes and names no axis: 0 then).
    let factor = if sine > 0.0 {
        angle / (2.0 * sine)
    } else {
        0.5
    };
    let vector = scale(twice_axial, factor);
    std::array::from_fn(|i| dot(vector, p[i]))
}

/// The orthonormal frame [q1, q2, q1 × q2] of the polar factor of the 3 × 2 map with
/// columns `f0`, `f1`, and whether it is defined: false when the map has collapsed to a line
/// (the frame is then rounding noise, or not finite). No early return, so that a batch of
/// them vectorises.
#[inline(always)]
fn plane_frame_anyway(f0: [f64; 3], f1: [f64; 3]) -> ([[f64; 3]; 3], bool) {
    let (c00, c01, c11) = (dot(f0, f0), dot(f0, f1), dot(f1, f1));
    let root_det = (c00 * c11 - c01 * c01).max(0.0).sqrt();
    let limit = COLLAPSED * (c00 + c11);
    let defined = !(root_det.is_nan() || limit.is_nan() || root_det <= limit);
    // U = √C = [[a, b], [b, d]], det U = √det C; Q = F U⁻¹, U⁻¹ = [[d, −b], [−b, a]] / det U.
    let t = (c00 + c11 + 2.0 * root_det).sqrt();
    let (a, b, d) = ((c00 + root_det) / t, c01 / t, (c11 + root_det) / t);
    let q1 = scale(sub(scale(f0, d), scale(f1, b)), 1.0 / root_det);
    let q2 = scale(sub(scale(f1, a), scale(f0, b)), 1.0 / root_det);
    ([q1, q2, cross(q1, q2)], defined)
}

/// [`plane_frame_anyway`]'s frame, `None` when the map has collapsed to a line: one
/// triangle's view, for `relative_rotation`.
#[cfg(test)]
fn plane_frame(f0: [f64; 3], f1: [f64; 3]) -> Option<[[f64; 3]; 3]> {
    let (frame, defined) = plane_frame_anyway(f0, f1);
    defined.then_some(frame)
}

/// The 3 × 3 matrix (rows) applied to a vector.
fn apply(matrix: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| dot(matrix[i], v))
}

/// A = (Σ b aᵀ)(Σ a aᵀ)⁻¹ (rows of a 3 × 3 matrix): the least-squares linear map taking the
/// centred reference vertices onto `positions` centred on their own centroid.
fn best_linear_map(reference: &[[f64; 3]], positions: &[[f64; 3]]) -> [[f64; 3]; 3] {
    let centre = centroid(positions);
    let (mut m, mut k) = ([[0.0; 3]; 3], [[0.0; 3]; 3]);
    for (a, &p) in reference.iter().zip(positions) {
        let b = sub(p, centre);
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += b[i] * a[j];
                k[i][j] += a[i] * a[j];
            }
        }
    }
    let k_inverse = inverse(&k).or_else(|| {
        let lift = 1e-9 * (k[0][0] + k[1][1] + k[2][2]);
        let lifted: [[f64; 3]; 3] = std::array::from_fn(|i| {
            std::array::from_fn(|j| k[i][j] + if i == j { lift } else { 0.0 })
        });
        inverse(&lifted)
    });
    match k_inverse {
        Some(k_inverse) => product(&m, &k_inverse),
        None => [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
    }
}

/// The inverse of a symmetric positive semi-definite 3 × 3 matrix, `None` when it is
/// singular to rounding (a flat or empty reference).
fn inverse(k: &[[f64; 3]; 3]) -> Option<[[f64; 3]; 3]> {
    let cofactor = |i: usize, j: usize| {
        let (r0, r1) = ((i + 1) % 3, (i + 2) % 3);
        let (c0, c1) = ((j + 1) % 3, (j + 2) % 3);
        k[r0][c0] * k[r1][c1] - k[r0][c1] * k[r1][c0]
    };
    let determinant: f64 = (0..3).map(|j| k[0][j] * cofactor(0, j)).sum();
    let scale = k[0][0] + k[1][1] + k[2][2];
    // Relative to tr³: about the smallest eigenvalue over 4 tr, so a reference flat to
    // rounding (1e-16) counts as flat, and one of real thickness does not.
    let limit = 1e-12 * scale * scale * scale;
    if determinant.is_nan() || limit.is_nan() || determinant <= limit {
        return None;
    }
    Some(std::array::from_fn(|i| {
        std::array::from_fn(|j| cofactor(j, i) / determinant)
    }))
}

/// The 3 × 3 matrix product a · b.
fn product(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|l| a[i][l] * b[l][j]).sum()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rotate(rotation: &[[f64; 3]; 3], p: [f64; 3]) -> [f64; 3] {
        apply(rotation, p)
    }

    use crate::descriptor::vector3::quaternion_rotation as rotation_of;

    /// Rotation by `angle` about the axis (1, 2, 2)/3.
    fn some_rotation(angle: f64) -> [[f64; 3]; 3] {
        about([1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0], angle)
    }

    /// Rotation by `angle` about the unit `axis`.
    fn about(axis: [f64; 3], angle: f64) -> [[f64; 3]; 3] {
        let half = 0.5 * angle;
        rotation_of([
            half.cos(),
            axis[0] * half.sin(),
            axis[1] * half.sin(),
            axis[2] * half.sin(),
        ])
    }

    #[test]
    fn batches_give_the_bits_of_one_triangle_at_a_time() {
        use rand::{Rng, SeedableRng};
        let mut random = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let vertices = 160;
        let mut reference: Vec<[f64; 3]> = (0..vertices)
            .map(|_| std::array::from_fn(|_| random.random_range(-1.0..1.0)))
            .collect();
        // A reference triangle with no plane (0, 1, 2 on a line), one whose frame collapses
        // (3, 4, 5 at one point in the frame), and 300 random ones: several batches and a
        // part.
        reference[2] = [
            2.0 * reference[1][0],
            2.0 * reference[1][1],
            2.0 * reference[1][2],
        ];
        reference[0] = [0.0; 3];
        let mut triangles = vec![[0, 1, 2], [3, 4, 5]];
        triangles.extend((0..300).map(|_| {
            let a = random.random_range(6..vertices as u32);
            let b = (a + 1 + random.random_range(0..20)) % vertices as u32;
            let c = (b + 1 + random.random_range(0..20)) % vertices as u32;
            [a, b, c]
        }));
        let topology = Topology {
            vertex_count: vertices,
            triangles,
        };
        let turn = about([0.3, -0.5, 0.8], 0.7);
        let mut frame: Vec<[f64; 3]> = reference
            .iter()
            .map(|&p| {
                let jitter: [f64; 3] = std::array::from_fn(|_| random.random_range(-0.2..0.2));
                add(rotate(&turn, p), jitter)
            })
            .collect();
        (frame[4], frame[5]) = (frame[3], frame[3]);
        let rotations = ReferenceRotations::new(&reference, &topology);
        let one_by_one = rotations.frame_rotations_one_by_one(&frame, &topology);
        assert_eq!(one_by_one[0], [0.0; 3]);
        assert_eq!(one_by_one[1], [0.0; 3]);
        assert!(one_by_one[2..].iter().any(|v| norm(*v) > 0.1));

        let global = best_linear_map(&rotations.centred, &frame);
        let mut batch = Batch::default();
        let mut batched = Vec::new();
        let chunks = topology
            .triangles
            .chunks(BATCH)
            .zip(rotations.bases.chunks(BATCH));
        for (triangles, bases) in chunks {
            batch.rotations(&frame, triangles, bases, &global);
            batched.extend_from_slice(&batch.vectors[..triangles.len()]);
        }
        let bits = |vectors: &[[f64; 3]]| -> Vec<u64> {
            vectors.iter().flatten().map(|v| v.to_bits()).collect()
        };
        assert_eq!(bits(&batched), bits(&one_by_one));

        let stored: Vec<f32> = one_by_one.iter().flatten().map(|&v| v as f32).collect();
        let mut out = vec![0.0; stored.len()];
        rotations
            .frame_rotations(&frame, &topology, &mut out)
            .unwrap();
        assert_eq!(out, stored);
    }

    fn two_triangles() -> (Vec<[f64; 3]>, Topology) {
        let positions = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 1.0, 0.3],
        ];
        let topology = Topology {
            vertex_count: 4,
            triangles: vec![[0, 1, 2], [1, 3, 2]],
        };
        (positions, topology)
    }

    fn vectors(reference: &[[f64; 3]], frame: &[[f64; 3]], topology: &Topology) -> Vec<[f64; 3]> {
        let rotations = ReferenceRotations::new(reference, topology);
        let mut out = vec![0.0; VALUES_PER_TRIANGLE * topology.triangles.len()];
        rotations
            .frame_rotations(frame, topology, &mut out)
            .unwrap();
        out.chunks(3)
            .map(|v| std::array::from_fn(|i| f64::from(v[i])))
            .collect()
    }

    /// Each triangle's rotation angle, the norm of its vector.
    fn angles(reference: &[[f64; 3]], frame: &[[f64; 3]], topology: &Topology) -> Vec<f64> {
        vectors(reference, frame, topology)
            .iter()
            .map(|&v| norm(v))
            .collect()
    }

    #[test]
    fn the_best_linear_map_of_a_rigid_motion_is_its_rotation_flat_or_not() {
        let (positions, _) = two_triangles();
        let rotation = some_rotation(0.7);
        let centred: Vec<_> = {
            let c = centroid(&positions);
            positions.iter().map(|&p| sub(p, c)).collect()
        };
        let moved: Vec<_> = positions
            .iter()
            .map(|&p| add(rotate(&rotation, p), [3.0, -1.0, 2.0]))
            .collect();
        let found = best_linear_map(&centred, &moved);
        let flat: Vec<_> = centred.iter().map(|&[x, y, _]| [x, y, 0.0]).collect();
        let flat_moved: Vec<_> = flat.iter().map(|&p| rotate(&rotation, p)).collect();
        let flat_fit = best_linear_map(&flat, &flat_moved);
        for i in 0..3 {
            for j in 0..3 {
                assert!((found[i][j] - rotation[i][j]).abs() < 1e-12, "{found:?}");
                // Flat: only the action in the plane is determined (and used).
                let in_plane = apply(&flat_fit, [1.0, 0.0, 0.0])[i] - rotation[i][0];
                assert!(in_plane.abs() < 1e-6, "{flat_fit:?}");
            }
        }
    }

    #[test]
    fn a_rigid_motion_of_the_whole_mesh_gives_vectors_of_rounding_size() {
        let (positions, topology) = two_triangles();
        let rotation = some_rotation(2.1);
        let moved: Vec<_> = positions
            .iter()
            .map(|&p| add(rotate(&rotation, p), [0.5, 7.0, -3.0]))
            .collect();
        for angle in angles(&positions, &moved, &topology) {
            assert!(angle.abs() < 1e-7, "{angle}");
        }
    }

    #[test]
    fn a_pure_stretch_gives_zero_rotation() {
        let (positions, topology) = two_triangles();
        let stretched: Vec<_> = positions
            .iter()
            .map(|&[x, y, z]| [1.7 * x, 0.6 * y, z])
            .collect();
        // A is the stretch itself, so R_g = I, and each triangle's polar factor is I too.
        let found = angles(&positions, &stretched, &topology);
        assert!(found.iter().all(|a| a.abs() < 1e-7), "{found:?}");
    }

    #[test]
    fn a_turned_part_has_its_angle() {
        // Two far-apart pieces: one stays, one turns by 0.5 rad about its first corner. The
        // best fit moves part of the way, so both pieces turn relative to it, the turned one
        // more.
        let (positions, moved, topology) = two_pieces(&some_rotation(0.5));
        let found = angles(&positions, &moved, &topology);
        assert!(found.iter().all(|&a| a > 0.05 && a < 0.5), "{found:?}");
        assert!(
            found[1] > found[0],
            "the turned piece turns more: {found:?}"
        );
    }

    /// Two far-apart unit pieces, the second turned by `turn` about its first corner.
    fn two_pieces(turn: &[[f64; 3]; 3]) -> (Vec<[f64; 3]>, Vec<[f64; 3]>, Topology) {
        let piece = |offset: f64| {
            vec![
                [offset, 0.0, 0.0],
                [offset + 1.0, 0.0, 0.0],
                [offset, 1.0, 0.0],
            ]
        };
        let mut positions = piece(0.0);
        positions.extend(piece(10.0));
        let topology = Topology {
            vertex_count: 6,
            triangles: vec![[0, 1, 2], [3, 4, 5]],
        };
        let mut moved = positions.clone();
        for p in &mut moved[3..] {
            *p = add(rotate(turn, sub(*p, [10.0, 0.0, 0.0])), [10.0, 0.0, 0.0]);
        }
        (positions, moved, topology)
    }

    #[test]
    fn a_nod_and_a_shake_turn_about_different_axes() {
        // The same piece turned by 0.4 rad about x, then about y: the angle alone sees two
        // turns of similar size, the vectors point along different axes.
        let (reference, nod, topology) = two_pieces(&about([1.0, 0.0, 0.0], 0.4));
        let (_, shake, _) = two_pieces(&about([0.0, 1.0, 0.0], 0.4));
        let (nod, shake) = (
            vectors(&reference, &nod, &topology)[1],
            vectors(&reference, &shake, &topology)[1],
        );
        assert!(norm(nod) > 0.1 && norm(shake) > 0.1, "{nod:?} {shake:?}");
        let cosine = dot(nod, shake) / (norm(nod) * norm(shake));
        assert!(cosine.abs() < 0.5, "{nod:?} {shake:?}");
    }

    #[test]
    fn the_vectors_are_unchanged_by_a_rigid_motion_of_the_frame() {
        let (reference, moved, topology) = two_pieces(&some_rotation(0.6));
        let motion = some_rotation(2.3);
        let carried: Vec<_> = moved
            .iter()
            .map(|&p| add(rotate(&motion, p), [4.0, -2.0, 1.0]))
            .collect();
        let (before, after) = (
            vectors(&reference, &moved, &topology),
            vectors(&reference, &carried, &topology),
        );
        assert!(norm(before[1]) > 0.05, "{before:?}");
        for (b, a) in before.iter().zip(&after) {
            assert!(norm(sub(*b, *a)) < 1e-6, "{before:?} {after:?}");
        }
    }

    #[test]
    fn a_collapsed_triangle_has_angle_zero() {
        let (positions, topology) = two_triangles();
        let mut flat = positions.clone();
        flat[2] = [0.5, 0.0, 0.0];
        let found = angles(&positions, &flat, &topology);
        assert_eq!(found[0], 0.0);
    }
}
