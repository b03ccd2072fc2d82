//! Each frame's vertex positions averaged over the mesh before its descriptors are measured:
//! the umbrella operator x_v ← x_v + λ (mean of v's neighbours − x_v), λ = ½, a few passes.
//!
//! Vertex noise (a capture's jitter, a scanner's grain) is independent from vertex to
//! vertex, so every triangle strains by it, and near the rest between two of a face's
//! expressions, where both are faint, the frames then differ by noise alone (docs/method.md,
//! "Noisy faces"). An expression moves a soft region of many vertices together, which an
//! average over a vertex's neighbours keeps; the noise it averages away. The first pass
//! multiplies independent noise's standard deviation by √(¼ + ¼/6) ≈ 0.54 on a regular
//! mesh (valence 6), later passes by less (the noise is no longer independent), whatever
//! the mesh's size or units, which is why the amount is given in passes, not in a distance. The reference is smoothed the same way ([`smoothed_reference`]), so a frame
//! equal to it still has zero strain, and the average of rigidly moved points is the moved
//! average, so a rigid motion of a frame moves its smoothed frame rigidly too (the
//! descriptors stay invariant to it).
//!
//! The automatic method measures its first pass, the one that finds a face's expressions,
//! on frames smoothed so ([`crate::segmenter::kernel::KernelParams::smoothing_passes`]);
//! the paper's method never sees them.
//!
//! Written by hand: it is a dozen lines over the mesh's adjacency, which no mesh crate here
//! offers without its own mesh type.

use std::borrow::Cow;

use crate::error::Result;
use crate::mesh::{Positions, Topology};
use crate::pipeline::Reference;
use crate::sequence::FrameSource;

/// How far each pass moves a vertex towards the mean of its neighbours.
const STEP: f64 = 0.5;

/// Every vertex's neighbours (those it shares an edge with), in compressed rows: vertex v's
/// are `vertices[offsets[v]..offsets[v + 1]]`, sorted, without repeats.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Neighbours {
    offsets: Vec<usize>,
    vertices: Vec<u32>,
}

impl Neighbours {
    /// The neighbours of every vertex of `topology`.
    ///
    /// ```
    /// use deformseg::descriptor::smoothed_frames::Neighbours;
    /// use deformseg::mesh::Topology;
    /// let square = Topology { vertex_count: 5, triangles: vec![[0, 1, 2], [0, 2, 3]] };
    /// let neighbours = Neighbours::of(&square);
    /// assert_eq!(neighbours.of_vertex(0), &[1, 2, 3]);
    /// assert_eq!(neighbours.of_vertex(1), &[0, 2]);
    /// assert!(neighbours.of_vertex(4).is_empty()); // in no triangle
    /// ```
    pub fn of(topology: &Topology) -> Self {
        let mut lists = vec![Vec::new(); topology.vertex_count];
        for triangle in &topology.triangles {
            for corner in 0..3 {
                let (a, b) = (triangle[corner], triangle[(corner + 1) % 3]);
                lists[a as usize].push(b);
                lists[b as usize].push(a);
            }
        }
        let mut offsets = Vec::with_capacity(lists.len() + 1);
        let mut vertices = Vec::new();
        offsets.push(0);
        for mut list in lists {
            list.sort_unstable();
            list.dedup();
            vertices.extend(list);
            offsets.push(vertices.len());
        }
        Self { offsets, vertices }
    }

    /// The neighbours of vertex `vertex`.
    pub fn of_vertex(&self, vertex: usize) -> &[u32] {
        &self.vertices[self.offsets[vertex]..self.offsets[vertex + 1]]
    }
}

/// `positions` (V × 3) after `passes` passes of the umbrella operator over `neighbours`. A
/// vertex in no triangle stays where it is.
///
/// ```
/// use deformseg::descriptor::smoothed_frames::{Neighbours, smooth};
/// use deformseg::mesh::Topology;
/// let strip = Topology { vertex_count: 3, triangles: vec![[0, 1, 2]] };
/// let neighbours = Neighbours::of(&strip);
/// let bumped = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.3]];
/// let once = smooth(&bumped, &neighbours, 1);
/// // Vertex 2 moves half way to the mean of the other two.
/// assert_eq!(once[2], [0.25, 0.5, 0.15]);
/// assert_eq!(smooth(&bumped, &neighbours, 0), bumped);
/// ```
pub fn smooth(positions: &[[f64; 3]], neighbours: &Neighbours, passes: usize) -> Positions {
    let mut current = positions.to_vec();
    let mut next = current.clone();
    for _ in 0..passes {
        for (vertex, moved) in next.iter_mut().enumerate() {
            *moved = towards_neighbours(&current, neighbours.of_vertex(vertex), vertex);
        }
        std::mem::swap(&mut current, &mut next);
    }
    current
}

/// Vertex `vertex` of `positions` moved [`STEP`] of the way to the mean of `around`.
fn towards_neighbours(positions: &[[f64; 3]], around: &[u32], vertex: usize) -> [f64; 3] {
    let own = positions[vertex];
    if around.is_empty() {
        return own;
    }
    let mut sum = [0.0; 3];
    for &other in around {
        let p = positions[other as usize];
        sum = [sum[0] + p[0], sum[1] + p[1], sum[2] + p[2]];
    }
    let count = around.len() as f64;
    std::array::from_fn(|axis| own[axis] + STEP * (sum[axis] / count - own[axis]))
}

/// A [`FrameSource`] whose every frame is `source`'s, smoothed by [`smooth`].
pub struct SmoothedFrames<'a> {
    source: &'a dyn FrameSource,
    neighbours: Neighbours,
    passes: usize,
}

impl<'a> SmoothedFrames<'a> {
    /// `source`'s frames, each smoothed by `passes` passes.
    pub fn new(source: &'a dyn FrameSource, passes: usize) -> Self {
        Self {
            neighbours: Neighbours::of(source.topology()),
            source,
            passes,
        }
    }

    /// The reference the smoothed frames are measured against: a frame of the sequence
    /// (smoothed with it, as every frame is), or a separate rest mesh smoothed the same way.
    pub fn reference(&self, reference: &Reference) -> Reference {
        smoothed_reference(reference, &self.neighbours, self.passes)
    }
}

/// `reference` for frames smoothed by `passes` passes over `neighbours`: a frame stays a
/// frame (the smoothed source gives it smoothed), a rest mesh is smoothed.
pub fn smoothed_reference(
    reference: &Reference,
    neighbours: &Neighbours,
    passes: usize,
) -> Reference {
    match reference {
        Reference::Frame(index) => Reference::Frame(*index),
        Reference::Mesh { name, positions } => Reference::Mesh {
            name: name.clone(),
            positions: smooth(positions, neighbours, passes),
        },
    }
}

impl FrameSource for SmoothedFrames<'_> {
    fn frame_count(&self) -> usize {
        self.source.frame_count()
    }

    fn topology(&self) -> &Topology {
        self.source.topology()
    }

    fn frame(&self, index: usize) -> Result<Cow<'_, [[f64; 3]]>> {
        let frame = self.source.frame(index)?;
        if self.passes == 0 {
            return Ok(frame);
        }
        Ok(Cow::Owned(smooth(&frame, &self.neighbours, self.passes)))
    }

    fn frame_name(&self, index: usize) -> Option<String> {
        self.source.frame_name(index)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synth::face::{Face, FaceConfig};
    use crate::synth::noise::add_noise;

    /// A face's rest mesh and its neighbours.
    fn face() -> (Positions, Neighbours) {
        let face = Face::new(&FaceConfig::default());
        let rest = face.frame(0).unwrap().into_owned();
        (rest, Neighbours::of(face.topology()))
    }

    #[test]
    fn a_rigid_motion_of_a_frame_moves_its_smoothed_frame_rigidly() {
        let (rest, neighbours) = face();
        let (cos, sin) = (0.6_f64, 0.8_f64);
        let moved: Positions = rest
            .iter()
            .map(|p| {
                [
                    cos * p[0] - sin * p[1] + 2.0,
                    sin * p[0] + cos * p[1] - 1.0,
                    p[2] + 0.5,
                ]
            })
            .collect();
        let (smoothed, smoothed_moved) = (
            smooth(&rest, &neighbours, 8),
            smooth(&moved, &neighbours, 8),
        );
        for (p, q) in smoothed.iter().zip(&smoothed_moved) {
            let expected = [
                cos * p[0] - sin * p[1] + 2.0,
                sin * p[0] + cos * p[1] - 1.0,
                p[2] + 0.5,
            ];
            for axis in 0..3 {
                assert!((q[axis] - expected[axis]).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn smoothing_takes_most_of_the_vertex_noise_away() {
        let (rest, neighbours) = face();
        let mut noisy = rest.clone();
        add_noise(&mut noisy, 0.001, 7, 0);
        let error = |passes: usize| {
            let (a, b) = (
                smooth(&rest, &neighbours, passes),
                smooth(&noisy, &neighbours, passes),
            );
            let squares: f64 = a
                .iter()
                .zip(&b)
                .map(|(p, q)| (0..3).map(|axis| (p[axis] - q[axis]).powi(2)).sum::<f64>())
                .sum();
            (squares / (3 * a.len()) as f64).sqrt()
        };
        // The noise's own size, then well under half of it after 8 passes.
        assert!((error(0) - 0.001).abs() < 2e-4, "{}", error(0));
        assert!(
            error(8) < 0.4 * error(0),
            "{} against {}",
            error(8),
            error(0)
        );
    }

    #[test]
    fn a_rest_mesh_is_smoothed_as_the_frames_are() {
        let (rest, neighbours) = face();
        let mesh = Reference::Mesh {
            name: "rest.obj".to_owned(),
            positions: rest.clone(),
        };
        match smoothed_reference(&mesh, &neighbours, 3) {
            Reference::Mesh { name, positions } => {
                assert_eq!(name, "rest.obj");
                assert_eq!(positions, smooth(&rest, &neighbours, 3));
            }
            other => panic!("{other:?}"),
        }
        assert!(matches!(
            smoothed_reference(&Reference::Frame(4), &neighbours, 3),
            Reference::Frame(4)
        ));
    }
}
