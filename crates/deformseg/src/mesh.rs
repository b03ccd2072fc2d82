//! The fixed connectivity of a deforming mesh, and one frame's vertex positions.

/// One frame's vertex positions: V vertices × 3 coordinates (x, y, z), in the input's units.
pub type Positions = Vec<[f64; 3]>;

/// The connectivity that every frame of a deforming mesh shares.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Topology {
    /// Number of vertices V of every frame.
    pub vertex_count: usize,
    /// N triangles, each three 0-based vertex indices below `vertex_count`.
    pub triangles: Vec<[u32; 3]>,
}

impl Topology {
    /// Number of triangles N.
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }
}

/// A single mesh: one frame's positions and its connectivity.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// V vertex positions.
    pub positions: Positions,
    /// The triangles over those vertices.
    pub topology: Topology,
}
