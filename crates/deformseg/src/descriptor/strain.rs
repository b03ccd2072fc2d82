//! Per-triangle strain of a frame against a reference frame (the descriptor of the paper's
//! §3.1, after Luo et al. 2014).
//!
//! For a triangle (a, b, c) the reference edges e1 = b − a, e2 = c − a are written in an
//! orthonormal basis of the reference triangle's plane, giving the 2 × 2 matrix X. With the
//! deformed edges E' = [e1', e2'] (3 × 2), the deformation gradient is F = E' X⁻¹ (3 × 2) and
//! the right Cauchy–Green tensor C = FᵀF (2 × 2). Its eigenvalues are the squared principal
//! stretches σ1² ≥ σ2². Both are invariant under translation and rotation of either frame.

use serde::Serialize;

use crate::descriptor::vector3::{add, cross, dot, edges, norm, scale};
use crate::error::{Error, Result};
use crate::mesh::Topology;

/// Which scalar summarises a triangle's deformation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum StrainMeasure {
    /// max(|σ1 − 1|, |σ2 − 1|): the largest absolute principal strain (default).
    #[default]
    Principal,
    /// ‖½(C − I)‖_F: the Frobenius norm of the Green–Lagrange strain tensor.
    Green,
}

impl StrainMeasure {
    /// The name used on the command line and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            StrainMeasure::Principal => "principal",
            StrainMeasure::Green => "green",
        }
    }

    /// The measure named `name` ([`Self::name`]).
    pub fn parse(name: &str) -> Option<Self> {
        [StrainMeasure::Principal, StrainMeasure::Green]
            .into_iter()
            .find(|m| m.name() == name)
    }
}

/// A triangle whose reference area is at most this fraction of the mean reference area is
/// degenerate.
pub const DEGENERATE_AREA_FRACTION: f64 = 1e-12;

/// What the reference frame contributes to every strain: X⁻¹ for each triangle.
#[derive(Debug, Clone)]
pub struct ReferenceShape {
    /// X⁻¹ = [[i00, i01], [0, i11]] of each triangle (X is upper triangular in the basis
    /// used), entry by entry: three arrays of N, i00, i01 and i11, so that a chunk of
    /// triangles reads each as one contiguous run. 0 for a degenerate triangle.
    inverse: [Vec<f64>; 3],
    /// Whether each triangle is degenerate (N).
    degenerate: Vec<bool>,
}

impl ReferenceShape {
    /// Precomputes X⁻¹ for every triangle of the reference positions (V × 3).
    ///
    /// A triangle whose area is not finite, or at most [`DEGENERATE_AREA_FRACTION`] × the mean
    /// area of the finite ones, is degenerate: its strain is 0 in every frame.
    pub fn new(positions: &[[f64; 3]], topology: &Topology) -> Self {
        let areas: Vec<f64> = topology
            .triangles
            .iter()
            .map(|&t| {
                let (e1, e2) = edges(positions, t);
                0.5 * norm(cross(e1, e2))
            })
            .collect();
        let finite: Vec<f64> = areas.iter().copied().filter(|a| a.is_finite()).collect();
        let mean_area = finite.iter().sum::<f64>() / finite.len().max(1) as f64;
        let threshold = DEGENERATE_AREA_FRACTION * mean_area;
        let inverse_edges: Vec<Option<[f64; 3]>> = topology
            .triangles
            .iter()
            .zip(&areas)
            .map(|(&t, &area)| {
                if !area.is_finite() || area <= threshold {
                    None
                } else {
                    inverse_reference_edges(positions, t)
                }
            })
            .collect();
        let entry = |e: usize| -> Vec<f64> {
            inverse_edges
                .iter()
                .map(|inverse| inverse.map_or(0.0, |inverse| inverse[e]))
                .collect()
        };
        Self {
            inverse: [entry(0), entry(1), entry(2)],
            degenerate: inverse_edges.iter().map(Option::is_none).collect(),
        }
    }

    /// Number of degenerate triangles.
    pub fn degenerate_count(&self) -> usize {
        self.degenerate
            .iter()
            .filter(|&&degenerate| degenerate)
            .count()
    }

    /// Number of triangles N.
    pub fn triangle_count(&self) -> usize {
        self.degenerate.len()
    }

    /// X⁻¹ of triangle `triangle` as (i00, i01, i11); `None` for a degenerate one.
    #[cfg(test)]
    fn inverse_of(&self, triangle: usize) -> Option<[f64; 3]> {
        let inverse = self.inverse.each_ref().map(|entry| entry[triangle]);
        (!self.degenerate[triangle]).then_some(inverse)
    }

    /// Writes the N strains of one frame (positions: V × 3, same connectivity) into `out`,
    /// each computed in `f64` and stored as `T` (`f32` in a [`StrainMatrix`]).
    ///
    /// Returns the index of the first triangle whose strain is not finite, which can only
    /// happen when coordinates are so large that their squares overflow.
    pub fn frame_strains<T: StoredStrain>(
        &self,
        positions: &[[f64; 3]],
        topology: &Topology,
        measure: StrainMeasure,
        out: &mut [T],
    ) -> std::result::Result<(), usize> {
        strains_of_frame(self, positions, &topology.triangles, measure, out)
    }
}

/// [`ReferenceShape::frame_strains`]: the strains of one frame, chunk by chunk.
///
/// Compiled twice, for baseline x86-64 (SSE2) and for AVX2, and the second is chosen at run
/// time where the processor has it (`multiversion`): the square roots of a chunk's strains
/// then run four `f64` at a time, where SSE2 ran two. The values are the same bits
/// either way: no instruction set changes an IEEE addition, product or square root, and
/// Rust never fuses a product and a sum into one FMA unless asked (a test checks the bits
/// against each triangle alone, on the generic route). Measured in BENCHMARKS.md, session 18.
#[multiversion::multiversion(targets("x86_64+avx2+fma"))]
fn strains_of_frame<T: StoredStrain>(
    shape: &ReferenceShape,
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    measure: StrainMeasure,
    out: &mut [T],
) -> std::result::Result<(), usize> {
    TENSORS.with_borrow_mut(|tensors| {
        let chunks = triangles
            .chunks(STRAIN_CHUNK)
            .zip(out.chunks_mut(STRAIN_CHUNK));
        for (chunk, (triangles, slots)) in chunks.enumerate() {
            tensors.measure(positions, triangles, shape, chunk * STRAIN_CHUNK);
            tensors.strains_into(measure, slots);
            // One pass without an early exit (it vectorises), and the search only on failure.
            let finite = slots
                .iter()
                .fold(true, |finite, slot| finite & slot.finite());
            if !finite {
                let first = slots.iter().position(|slot| !slot.finite()).unwrap_or(0);
                return Err(chunk * STRAIN_CHUNK + first);
            }
        }
        Ok(())
    })
}

thread_local! {
    /// Each thread's [`CauchyGreen`] buffers (18 KB), kept from frame to frame: a first
    /// version that allocated and zeroed them for every frame spent a tenth of the strain's
    /// `perf` samples in `memset` (session 19).
    static TENSORS: std::cell::RefCell<Box<CauchyGreen>> = std::cell::RefCell::new(Box::default());
}

/// Triangles whose tensors are gathered before their strains are computed together.
const STRAIN_CHUNK: usize = 256;

/// The right Cauchy–Green tensors C = Fᵀ F of up to [`STRAIN_CHUNK`] triangles, in the plane
/// of each reference triangle, one array per entry: the edges gathered from the vertices
/// first, so that C and then the strains' square roots run over contiguous arrays, which the
/// compiler vectorises.
/// Each value is computed exactly as one triangle alone computes it (the same operations in
/// the same order; a test checks the bits), so the strains do not depend on the chunking.
struct CauchyGreen {
    count: usize,
    /// The deformed edges e1' and e2' of each triangle, coordinate by coordinate: x, y, z of
    /// e1', then of e2'.
    edges: [[f64; STRAIN_CHUNK]; 6],
    c00: [f64; STRAIN_CHUNK],
    c01: [f64; STRAIN_CHUNK],
    c11: [f64; STRAIN_CHUNK],
}

impl Default for CauchyGreen {
    fn default() -> Self {
        Self {
            count: 0,
            edges: [[0.0; STRAIN_CHUNK]; 6],
            c00: [0.0; STRAIN_CHUNK],
            c01: [0.0; STRAIN_CHUNK],
            c11: [0.0; STRAIN_CHUNK],
        }
    }
}

impl CauchyGreen {
    /// C of each triangle of `triangles` (at most [`STRAIN_CHUNK`], triangles `first..` of
    /// `shape`); the identity, which has strain 0 by either measure, for a degenerate one.
    ///
    /// In two passes: the edges gathered from the vertices, coordinate by coordinate, then C
    /// from contiguous arrays, a loop the compiler vectorises. One triangle at a time, the
    /// compiler paired coordinates two by two with shuffles and spent the loop's issue slots
    /// moving registers (BENCHMARKS.md, session 19). The operations and their order are
    /// those of one triangle alone ([`tensor_from_edges`] of its edges), so the values are
    /// the same bits.
    #[inline(always)]
    fn measure(
        &mut self,
        positions: &[[f64; 3]],
        triangles: &[[u32; 3]],
        shape: &ReferenceShape,
        first: usize,
    ) {
        let n = triangles.len();
        self.count = n;
        for (i, &triangle) in triangles.iter().enumerate() {
            let (d1, d2) = edges(positions, triangle);
            for (axis, value) in d1.into_iter().chain(d2).enumerate() {
                self.edges[axis][i] = value;
            }
        }
        let [x1, y1, z1, x2, y2, z2] = self.edges.each_ref().map(|axis| &axis[..n]);
        let [i00, i01, i11] = shape
            .inverse
            .each_ref()
            .map(|entry| &entry[first..first + n]);
        let degenerate = &shape.degenerate[first..first + n];
        let (c00, c01, c11) = (&mut self.c00[..n], &mut self.c01[..n], &mut self.c11[..n]);
        for i in 0..n {
            let (d1, d2) = ([x1[i], y1[i], z1[i]], [x2[i], y2[i], z2[i]]);
            let c = tensor_from_edges(d1, d2, &[i00[i], i01[i], i11[i]]);
            // Without a branch on the triangle's kind: every triangle is measured (a
            // degenerate one with X⁻¹ = 0), then the identity is chosen for degenerate ones.
            c00[i] = if degenerate[i] { 1.0 } else { c.0 };
            c01[i] = if degenerate[i] { 0.0 } else { c.1 };
            c11[i] = if degenerate[i] { 1.0 } else { c.2 };
        }
    }

    /// The strain of each measured triangle, stored as `T` in `out`.
    #[inline(always)]
    fn strains_into<T: StoredStrain>(&self, measure: StrainMeasure, out: &mut [T]) {
        let n = self.count;
        let entries = self.c00[..n].iter().zip(&self.c01[..n]).zip(&self.c11[..n]);
        match measure {
            StrainMeasure::Principal => {
                for (slot, ((&c00, &c01), &c11)) in out.iter_mut().zip(entries) {
                    *slot = T::store(principal_strain(c00, c01, c11));
                }
            }
            StrainMeasure::Green => {
                for (slot, ((&c00, &c01), &c11)) in out.iter_mut().zip(entries) {
                    *slot = T::store(green_strain(c00, c01, c11));
                }
            }
        }
    }
}

/// X⁻¹ of one triangle, as (i00, i01, i11); `None` when the triangle has no plane.
///
/// With u = e1/|e1| and w the unit vector in the plane orthogonal to u,
/// X = [[|e1|, e2·u], [0, e2·w]], an upper-triangular matrix with a closed-form inverse.
fn inverse_reference_edges(positions: &[[f64; 3]], triangle: [u32; 3]) -> Option<[f64; 3]> {
    let (e1, e2) = edges(positions, triangle);
    let length = norm(e1);
    let along = dot(e2, e1) / length;
    let height = norm(cross(e1, e2)) / length;
    let inverse = [1.0 / length, -along / (length * height), 1.0 / height];
    inverse.iter().all(|v| v.is_finite()).then_some(inverse)
}

/// The strain of one triangle against its reference (X⁻¹ given), by itself: what the chunked
/// route of [`ReferenceShape::frame_strains`] is checked against.
#[cfg(test)]
fn triangle_strain(
    positions: &[[f64; 3]],
    triangle: [u32; 3],
    inverse: &[f64; 3],
    measure: StrainMeasure,
) -> f64 {
    let (c00, c01, c11) = cauchy_green(positions, triangle, inverse);
    match measure {
        StrainMeasure::Principal => principal_strain(c00, c01, c11),
        StrainMeasure::Green => green_strain(c00, c01, c11),
    }
}

/// C = Fᵀ F of one triangle against its reference (X⁻¹ given), as (c00, c01, c11): the
/// route of one triangle alone.
#[cfg(test)]
fn cauchy_green(positions: &[[f64; 3]], triangle: [u32; 3], inverse: &[f64; 3]) -> (f64, f64, f64) {
    let (d1, d2) = edges(positions, triangle);
    tensor_from_edges(d1, d2, inverse)
}

/// C = Fᵀ F from the deformed edges e1' and e2' and X⁻¹, as (c00, c01, c11).
#[inline(always)]
fn tensor_from_edges(d1: [f64; 3], d2: [f64; 3], inverse: &[f64; 3]) -> (f64, f64, f64) {
    let [i00, i01, i11] = *inverse;
    // F = E' X⁻¹: column 0 is i00·e1', column 1 is i01·e1' + i11·e2'.
    let f0 = scale(d1, i00);
    let f1 = add(scale(d1, i01), scale(d2, i11));
    (dot(f0, f0), dot(f0, f1), dot(f1, f1))
}

/// The principal strain from C: the larger of |λ_i − 1| over the principal stretches λ_i,
/// the square roots of C's eigenvalues.
#[inline]
fn principal_strain(c00: f64, c01: f64, c11: f64) -> f64 {
    let mean = 0.5 * (c00 + c11);
    let radius = (0.25 * (c00 - c11) * (c00 - c11) + c01 * c01).sqrt();
    let stretch_major = (mean + radius).max(0.0).sqrt();
    let stretch_minor = (mean - radius).max(0.0).sqrt();
    (stretch_major - 1.0).abs().max((stretch_minor - 1.0).abs())
}

/// The Green strain from C: the Frobenius norm of E = (C − I) / 2.
#[inline]
fn green_strain(c00: f64, c01: f64, c11: f64) -> f64 {
    0.5 * ((c00 - 1.0).powi(2) + 2.0 * c01 * c01 + (c11 - 1.0).powi(2)).sqrt()
}

/// A floating-point type strains are stored in.
pub trait StoredStrain: Copy {
    /// `value` rounded to this type.
    fn store(value: f64) -> Self;
    /// Whether the stored value is finite.
    fn finite(self) -> bool;
}

impl StoredStrain for f32 {
    #[inline(always)]
    fn store(value: f64) -> Self {
        value as f32
    }
    #[inline(always)]
    fn finite(self) -> bool {
        self.is_finite()
    }
}

impl StoredStrain for f64 {
    #[inline(always)]
    fn store(value: f64) -> Self {
        value
    }
    #[inline(always)]
    fn finite(self) -> bool {
        self.is_finite()
    }
}

/// The strains of a whole sequence: M frames × N triangles, frame-major, dimensionless.
///
/// Stored as `f32`: each strain is computed in `f64` and rounded once, which halves the
/// memory of long sequences (5,000 frames × 200,000 triangles is 4 GB) and keeps about seven
/// significant digits, far more than the method's decisions depend on.
#[derive(Debug, Clone, PartialEq)]
pub struct StrainMatrix {
    frames: usize,
    triangles: usize,
    values: Vec<f32>,
}

impl StrainMatrix {
    /// Wraps M × N frame-major values.
    ///
    /// # Panics
    /// If `values.len()` is not `frames * triangles`.
    pub fn from_frame_major(frames: usize, triangles: usize, values: Vec<f32>) -> Self {
        assert_eq!(
            values.len(),
            frames * triangles,
            "values must hold M × N entries"
        );
        Self {
            frames,
            triangles,
            values,
        }
    }

    /// M, the number of frames.
    pub fn frames(&self) -> usize {
        self.frames
    }

    /// N, the number of triangles.
    pub fn triangles(&self) -> usize {
        self.triangles
    }

    /// The N values of frame `frame`.
    pub fn frame(&self, frame: usize) -> &[f32] {
        &self.values[frame * self.triangles..(frame + 1) * self.triangles]
    }

    /// All M × N values, frame-major.
    pub fn as_slice(&self) -> &[f32] {
        &self.values
    }

    /// The M × N values, frame-major, by value.
    pub fn into_values(self) -> Vec<f32> {
        self.values
    }

    /// All M × N values, frame-major, mutable.
    pub fn as_mut_slice(&mut self) -> &mut [f32] {
        &mut self.values
    }
}

/// The strains of one frame (V × 3 positions) against `reference`, as an [`Error`] on overflow.
pub fn frame_strains(
    reference: &ReferenceShape,
    positions: &[[f64; 3]],
    topology: &Topology,
    measure: StrainMeasure,
    frame: usize,
    out: &mut [f32],
) -> Result<()> {
    reference
        .frame_strains(positions, topology, measure, out)
        .map_err(|triangle| Error::NonFiniteStrain { frame, triangle })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn single_triangle() -> (Vec<[f64; 3]>, Topology) {
        let positions = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.3, 0.8, 0.0]];
        let topology = Topology {
            vertex_count: 3,
            triangles: vec![[0, 1, 2]],
        };
        (positions, topology)
    }

    fn strain_of(
        reference: &[[f64; 3]],
        deformed: &[[f64; 3]],
        topology: &Topology,
        measure: StrainMeasure,
    ) -> Vec<f64> {
        let shape = ReferenceShape::new(reference, topology);
        let mut out = vec![f64::NAN; topology.triangle_count()];
        shape
            .frame_strains(deformed, topology, measure, &mut out)
            .unwrap();
        out
    }

    /// A random rotation (unit quaternion) applied to a point, plus a translation.
    fn rigid(point: [f64; 3], q: [f64; 4], t: [f64; 3]) -> [f64; 3] {
        let r = crate::descriptor::vector3::quaternion_rotation(q);
        let mut out = t;
        for (row, value) in r.iter().zip(out.iter_mut()) {
            *value += dot(*row, point);
        }
        out
    }

    #[test]
    fn rigid_motion_gives_zero_strain() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let positions: Vec<[f64; 3]> = (0..60)
            .map(|_| std::array::from_fn(|_| rng.random_range(-1.0..1.0)))
            .collect();
        let topology = Topology {
            vertex_count: 60,
            triangles: (0..20).map(|i| [3 * i, 3 * i + 1, 3 * i + 2]).collect(),
        };
        for _ in 0..50 {
            let q: [f64; 4] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
            let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
            let q = q.map(|v| v / n);
            let t: [f64; 3] = std::array::from_fn(|_| rng.random_range(-10.0..10.0));
            let moved: Vec<[f64; 3]> = positions.iter().map(|&p| rigid(p, q, t)).collect();
            for measure in [StrainMeasure::Principal, StrainMeasure::Green] {
                for s in strain_of(&positions, &moved, &topology, measure) {
                    assert!(s.abs() < 1e-12, "rigid motion gave strain {s}");
                }
            }
        }
    }

    #[test]
    fn uniform_stretch_by_k_gives_k_minus_one() {
        let (positions, topology) = single_triangle();
        for k in [1.5, 2.0, 3.25] {
            let stretched: Vec<[f64; 3]> = positions.iter().map(|&p| scale(p, k)).collect();
            let s = strain_of(&positions, &stretched, &topology, StrainMeasure::Principal)[0];
            assert!((s - (k - 1.0)).abs() < 1e-12, "k = {k}: strain {s}");
            let g = strain_of(&positions, &stretched, &topology, StrainMeasure::Green)[0];
            let expected = 0.5 * (k * k - 1.0) * 2f64.sqrt();
            assert!((g - expected).abs() < 1e-12, "k = {k}: green {g}");
        }
    }

    #[test]
    fn compression_gives_positive_strain() {
        let (positions, topology) = single_triangle();
        let compressed: Vec<[f64; 3]> = positions.iter().map(|&p| scale(p, 0.6)).collect();
        let s = strain_of(&positions, &compressed, &topology, StrainMeasure::Principal)[0];
        assert!((s - 0.4).abs() < 1e-12, "strain {s}");
        // A stretch along x alone: σ1 = 2 along x, σ2 = 1.
        let one_way: Vec<[f64; 3]> = positions.iter().map(|p| [2.0 * p[0], p[1], p[2]]).collect();
        let s = strain_of(&positions, &one_way, &topology, StrainMeasure::Principal)[0];
        assert!((s - 1.0).abs() < 1e-12, "strain {s}");
    }

    #[test]
    fn degenerate_reference_triangle_gives_no_nan() {
        let positions = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [2.0, 0.0, 0.0], // collinear with 0 and 1
            [f64::MAX, 0.0, 0.0],
        ];
        let topology = Topology {
            vertex_count: 5,
            triangles: vec![[0, 1, 2], [0, 1, 3], [1, 1, 2], [0, 4, 2]],
        };
        let shape = ReferenceShape::new(&positions, &topology);
        assert_eq!(shape.degenerate_count(), 3);
        let deformed: Vec<[f64; 3]> = positions
            .iter()
            .map(|p| [p[0].min(10.0) * 1.3, p[1], p[2] + p[0].min(10.0)])
            .collect();
        let mut out = vec![f64::NAN; 4];
        shape
            .frame_strains(&deformed, &topology, StrainMeasure::Principal, &mut out)
            .unwrap();
        assert!(out.iter().all(|s| s.is_finite()), "{out:?}");
        assert_eq!(&out[1..], &[0.0, 0.0, 0.0]);
    }

    #[test]
    fn chunked_strains_equal_each_triangle_alone_bit_for_bit() {
        // More triangles than one chunk, some degenerate (repeated vertices).
        let mut rng = ChaCha8Rng::seed_from_u64(19);
        let positions: Vec<[f64; 3]> = (0..400)
            .map(|_| [rng.random(), rng.random(), rng.random()])
            .collect();
        let triangles: Vec<[u32; 3]> = (0..700)
            .map(|i| {
                let a = rng.random_range(0..400);
                let b = if i % 50 == 0 {
                    a
                } else {
                    rng.random_range(0..400)
                };
                [a, b, rng.random_range(0..400)]
            })
            .collect();
        let topology = Topology {
            vertex_count: 400,
            triangles,
        };
        let deformed: Vec<[f64; 3]> = positions
            .iter()
            .map(|p| {
                [
                    p[0] * 1.2 + 0.1 * p[1],
                    p[1] * 0.9,
                    p[2] + 0.3 * p[0] * p[0],
                ]
            })
            .collect();
        let shape = ReferenceShape::new(&positions, &topology);
        assert!(shape.degenerate_count() > 0);
        for measure in [StrainMeasure::Principal, StrainMeasure::Green] {
            let mut out = vec![f64::NAN; topology.triangle_count()];
            shape
                .frame_strains(&deformed, &topology, measure, &mut out)
                .unwrap();
            for (i, &triangle) in topology.triangles.iter().enumerate() {
                let alone = shape.inverse_of(i).map_or(0.0, |inv| {
                    triangle_strain(&deformed, triangle, &inv, measure)
                });
                assert_eq!(
                    out[i].to_bits(),
                    alone.to_bits(),
                    "triangle {i}, {measure:?}"
                );
            }
        }
    }

    #[test]
    fn collapsed_deformed_triangle_has_finite_strain() {
        let (positions, topology) = single_triangle();
        let collapsed = vec![[0.0; 3]; 3];
        let s = strain_of(&positions, &collapsed, &topology, StrainMeasure::Principal)[0];
        assert_eq!(s, 1.0);
    }
}
