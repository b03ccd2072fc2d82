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

    /// The triangles' vertex indices as little-endian int32, 12 bytes a triangle: how an
    /// `.npz`'s faces and a DeformingThings4D `.anime` store them.
    pub fn indices_as_i32_le(&self) -> Vec<u8> {
        (self.triangles.iter().flatten())
            .flat_map(|&i| (i as i32).to_le_bytes())
            .collect()
    }
}

/// The triangles of a polygon of `corners` (vertex indices, at least 3 for any triangle),
/// fanned from its first corner: (c₀, c_k, c_k+1) for k = 1 … n − 2. Every reader of
/// polygons (OBJ, PLY, OFF, the Python package's (F, k) faces) triangulates so, so that one
/// polygon gives the same triangles whichever way it comes in.
///
/// ```
/// use deformseg::mesh::fan_triangles;
/// let quad: Vec<[u32; 3]> = fan_triangles(&[4, 5, 6, 7]).collect();
/// assert_eq!(quad, vec![[4, 5, 6], [4, 6, 7]]);
/// assert_eq!(fan_triangles(&[1, 2]).count(), 0);
/// ```
pub fn fan_triangles(corners: &[u32]) -> impl Iterator<Item = [u32; 3]> + '_ {
    (1..corners.len().saturating_sub(1)).map(move |k| [corners[0], corners[k], corners[k + 1]])
}

/// A single mesh: one frame's positions and its connectivity.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// V vertex positions.
    pub positions: Positions,
    /// The triangles over those vertices.
    pub topology: Topology,
}

/// One of the meshes that an input joins into one (an Alembic archive's polygon meshes): its
/// name in the file and where its vertices and triangles lie among the joined ones, so that a
/// script can tell which object a vertex or a triangle (of `--strains`, say) belongs to.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct JoinedMesh {
    /// Its name in the file: an Alembic object's path (`/Sheet/Grid`).
    pub name: String,
    /// Its first vertex among the joined vertices (0-based).
    pub first_vertex: usize,
    /// How many vertices it has.
    pub vertices: usize,
    /// Its first triangle among the joined triangles (0-based).
    pub first_triangle: usize,
    /// How many triangles it has.
    pub triangles: usize,
}

impl JoinedMesh {
    /// The meshes `parts` describes (each its name, vertex count and triangle count), joined
    /// one after another in that order.
    ///
    /// ```
    /// use deformseg::mesh::JoinedMesh;
    /// let joined = JoinedMesh::one_after_another([("/A".to_owned(), 8, 12), ("/B".to_owned(), 4, 2)]);
    /// assert_eq!((joined[1].first_vertex, joined[1].first_triangle), (8, 12));
    /// ```
    pub fn one_after_another(parts: impl IntoIterator<Item = (String, usize, usize)>) -> Vec<Self> {
        let (mut first_vertex, mut first_triangle) = (0, 0);
        parts
            .into_iter()
            .map(|(name, vertices, triangles)| {
                let joined = JoinedMesh {
                    name,
                    first_vertex,
                    vertices,
                    first_triangle,
                    triangles,
                };
                first_vertex += vertices;
                first_triangle += triangles;
                joined
            })
            .collect()
    }
}
