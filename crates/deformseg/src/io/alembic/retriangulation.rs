//! Whether two triangulations of one mesh's vertices cut the same polygons: what an exporter
//! that triangulates each frame anew writes (Blender's Triangulate option picks each quad's
//! diagonal, and each n-gon's triangles, by the frame's shape), as opposed to a connectivity
//! that really changes (a remeshing, a fluid).
//!
//! The triangles that differ between the two, position by position, are grouped in each
//! triangulation into regions: two of them are one region when they share an edge that the
//! other triangulation does not have (a diagonal). The two triangulate the same polygons when
//! every such edge is inside its region (two triangles share it; an edge on one side only is a
//! region's border that moved) and the regions match one for one, by their vertices and
//! triangle counts. Then any one of the triangulations describes the surface, and the frames'
//! strains are measured on it (every frame on the same triangles, as the method needs).
//! Written here: it is a test of this one case, a few lines over hash sets.

use std::collections::{HashMap, HashSet};

/// An edge, its vertices in increasing order.
type Edge = (u32, u32);

fn edges(triangle: &[u32; 3]) -> [Edge; 3] {
    let [a, b, c] = *triangle;
    [(a, b), (b, c), (c, a)].map(|(p, q)| (p.min(q), p.max(q)))
}

fn sorted(triangle: &[u32; 3]) -> [u32; 3] {
    let mut corners = *triangle;
    corners.sort_unstable();
    corners
}

/// Whether `first` and `other` (triangles over the same vertices) triangulate the same
/// polygons, as the module explains. Triangles are compared whatever their corners' order.
///
/// ```
/// use deformseg::io::alembic::retriangulation::same_polygons;
/// // The quad 0 1 2 3 cut along 0–2, then along 1–3.
/// assert!(same_polygons(&[[0, 1, 2], [0, 2, 3]], &[[0, 1, 3], [1, 2, 3]]));
/// // A triangle of other vertices: the connectivity changed.
/// assert!(!same_polygons(&[[0, 1, 2], [0, 2, 3]], &[[0, 1, 2], [0, 2, 4]]));
/// ```
pub fn same_polygons(first: &[[u32; 3]], other: &[[u32; 3]]) -> bool {
    if first.len() != other.len() {
        return false;
    }
    let (mut ours, mut theirs) = (Vec::new(), Vec::new());
    for (a, b) in first.iter().zip(other) {
        let (a, b) = (sorted(a), sorted(b));
        if a != b {
            ours.push(a);
            theirs.push(b);
        }
    }
    cancel_common(&mut ours, &mut theirs);
    if ours.is_empty() {
        return true;
    }
    let our_edges: HashSet<Edge> = ours.iter().flat_map(edges).collect();
    let their_edges: HashSet<Edge> = theirs.iter().flat_map(edges).collect();
    match (regions(&ours, &their_edges), regions(&theirs, &our_edges)) {
        (Some(mut a), Some(mut b)) => {
            a.sort_unstable();
            b.sort_unstable();
            a == b
        }
        _ => false,
    }
}

/// Takes out the triangles that both lists hold (a triangle moved to another position, not
/// changed), as many times as both hold them.
fn cancel_common(ours: &mut Vec<[u32; 3]>, theirs: &mut Vec<[u32; 3]>) {
    let mut count: HashMap<[u32; 3], i64> = HashMap::new();
    for triangle in ours.drain(..) {
        *count.entry(triangle).or_default() += 1;
    }
    for triangle in theirs.drain(..) {
        *count.entry(triangle).or_default() -= 1;
    }
    // What is left over: a positive count is ours alone, a negative one theirs alone.
    for (triangle, left) in count {
        let side = if left > 0 { &mut *ours } else { &mut *theirs };
        side.extend(std::iter::repeat_n(triangle, left.unsigned_abs() as usize));
    }
}

/// The regions of `triangles` (joined across the edges that `other_edges` lacks), each as its
/// sorted vertices and triangle count; `None` when such an edge is not shared by exactly two
/// triangles (a region's border that the other triangulation does not have).
fn regions(triangles: &[[u32; 3]], other_edges: &HashSet<Edge>) -> Option<Vec<(Vec<u32>, usize)>> {
    let mut sharing: HashMap<Edge, Vec<usize>> = HashMap::new();
    for (index, triangle) in triangles.iter().enumerate() {
        for edge in edges(triangle) {
            if !other_edges.contains(&edge) {
                sharing.entry(edge).or_default().push(index);
            }
        }
    }
    let mut parent: Vec<usize> = (0..triangles.len()).collect();
    fn root(parent: &mut [usize], mut at: usize) -> usize {
        while parent[at] != at {
            parent[at] = parent[parent[at]];
            at = parent[at];
        }
        at
    }
    for two in sharing.values() {
        let &[a, b] = two.as_slice() else {
            return None;
        };
        let (a, b) = (root(&mut parent, a), root(&mut parent, b));
        parent[a] = b;
    }
    let mut grouped: HashMap<usize, (Vec<u32>, usize)> = HashMap::new();
    for (index, triangle) in triangles.iter().enumerate() {
        let region = grouped.entry(root(&mut parent, index)).or_default();
        region.0.extend_from_slice(triangle);
        region.1 += 1;
    }
    Some(
        grouped
            .into_values()
            .map(|(mut vertices, count)| {
                vertices.sort_unstable();
                vertices.dedup();
                (vertices, count)
            })
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::same_polygons;

    #[test]
    fn a_quad_cut_along_its_other_diagonal_is_the_same_polygon() {
        let first = [[9, 8, 7], [0, 1, 2], [0, 2, 3], [4, 5, 6]];
        let other = [[9, 8, 7], [1, 2, 3], [3, 0, 1], [4, 5, 6]];
        assert!(same_polygons(&first, &other));
    }

    #[test]
    fn a_pentagon_triangulated_two_ways_is_the_same_polygon() {
        let fan = [[0, 1, 2], [0, 2, 3], [0, 3, 4]];
        let other = [[1, 2, 3], [1, 3, 4], [1, 4, 0]];
        assert!(same_polygons(&fan, &other));
    }

    #[test]
    fn two_neighbouring_quads_flipped_together_are_the_same_polygons() {
        // Quads 0 1 4 3 and 1 2 5 4 of a 3 × 2 grid, both diagonals flipped.
        let first = [[0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4]];
        let other = [[0, 1, 3], [1, 4, 3], [1, 2, 4], [2, 5, 4]];
        assert!(same_polygons(&first, &other));
    }

    #[test]
    fn triangles_that_only_change_places_are_the_same_polygons() {
        assert!(same_polygons(
            &[[0, 1, 2], [2, 3, 0]],
            &[[0, 2, 3], [1, 2, 0]]
        ));
    }

    #[test]
    fn a_real_change_of_connectivity_is_told_apart() {
        let quad = [[0, 1, 2], [0, 2, 3]];
        // Another vertex.
        assert!(!same_polygons(&quad, &[[0, 1, 2], [0, 2, 4]]));
        // The same four vertices, but the triangles overlap rather than tile the quad: the
        // edge 0–1 is on one side only, and 1–3 is shared by one triangle.
        assert!(!same_polygons(&quad, &[[0, 1, 3], [0, 2, 3]]));
        // One more triangle.
        assert!(!same_polygons(&quad, &[[0, 1, 2], [0, 2, 3], [0, 3, 4]]));
    }

    #[test]
    fn triangles_across_two_quads_tile_the_pentagon_they_make() {
        // Quad 0 1 4 3 and half of quad 1 2 5 4 make the pentagon 0 1 5 4 3, cut anew.
        let first = [[0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4]];
        let other = [[0, 1, 3], [1, 5, 3], [1, 2, 5], [3, 5, 4]];
        assert!(same_polygons(&first, &other));
    }
}
