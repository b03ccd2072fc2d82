//! A USD stage's polygon meshes: which are read (purpose, visibility, `--object`), their
//! triangles, and how each one's points come at a time (time-sampled `points`, or skinned
//! by UsdSkel).

use openusd::gf::{Matrix4d, Vec3d, Vec3f};
use openusd::schemas::geom::{Imageable, Mesh, PointBased, Purpose};
use openusd::sdf::{self, Value};
use openusd::usd::{Attribute, PrimPredicate, SchemaBase, Stage, TimeCode};

use super::failure::{Reading, fault};
use super::skinning::Skinning;
use super::transform;
use crate::io::object_path::{any_selects, first_ten, first_unmatched};

/// A mesh of the stage, to be read at every frame.
pub struct StageMesh {
    /// Its prim's path (`/root/Ball/Sphere`).
    pub path: sdf::Path,
    /// V, its points.
    pub vertices: usize,
    /// Its triangles, over its own points (0-based).
    pub triangles: Vec<[u32; 3]>,
    /// Whether its points are stored as float64 (`point3d[]`).
    pub double: bool,
    /// Its skinning, when UsdSkel poses it.
    pub skinning: Option<Skinning>,
    /// Its points when they hold one value: a skinned mesh's rest points, or a mesh that only
    /// its transforms move.
    pub still_points: Option<Vec<[f64; 3]>>,
    /// Its local-to-world matrix when no transform above it is sampled over time (computed
    /// once: walking the hierarchy at every frame was most of the reading time).
    pub still_matrix: Option<Matrix4d>,
}

/// The meshes found, and what the user should know of those left out.
pub struct Found {
    /// The meshes to read, in the stage's order.
    pub meshes: Vec<StageMesh>,
    /// Things to tell the user.
    pub notices: Vec<String>,
}

/// Every Mesh prim of `stage` that `objects` selects (every one of purpose `default` or
/// `render` when `objects` is empty), with its triangles and skinning; hidden meshes are
/// judged later, once the frame times are known.
pub fn find_meshes(stage: &Stage, objects: &[String]) -> Reading<Found> {
    let mut paths = Vec::new();
    stage.traverse(PrimPredicate::DEFAULT_PROXIES, |path| {
        paths.push(path.clone())
    })?;
    let mut all = Vec::new();
    let mut found = Vec::new();
    let mut others = Vec::new();
    let mut left_out = Vec::new();
    for path in paths {
        let prim = stage.prim(path.clone());
        let type_name = prim.type_name()?.map(|t| t.as_str().to_owned());
        if type_name.as_deref() != Some("Mesh") {
            if let Some(name) = type_name.filter(|n| GEOMETRY.contains(&n.as_str())) {
                others.push(format!("{} ({name})", path.as_str()));
            }
            continue;
        }
        all.push(path.as_str().to_owned());
        let Some(mesh) = Mesh::get(stage, path.clone())? else {
            continue;
        };
        if objects.is_empty() {
            if matches!(mesh.compute_purpose()?, Purpose::Guide | Purpose::Proxy) {
                left_out.push(path.as_str().to_owned());
                continue;
            }
        } else if !any_selects(objects, path.as_str()) {
            continue;
        }
        found.push(read_mesh(stage, &mesh)?);
    }
    if let Some(unmatched) = first_unmatched(objects, &all) {
        return Err(fault(
            "the stage",
            format!(
                "has no mesh at or under a prim `{unmatched}` (given as --object NAME); its \
                 meshes: {}",
                first_ten(all.into_iter())
            ),
        ));
    }
    if found.is_empty() {
        return Err(fault("the stage", no_mesh_message(&all, &others)));
    }
    let mut notices = Vec::new();
    let dual: Vec<String> = (found.iter())
        .filter(|mesh| {
            mesh.skinning
                .as_ref()
                .is_some_and(Skinning::asks_dual_quaternion)
        })
        .map(|mesh| mesh.path.as_str().to_owned())
        .collect();
    if !dual.is_empty() {
        notices.push(format!(
            "{} mesh(es) ask for dual-quaternion skinning, which deformseg does not apply: \
             skinned linearly, their joints' twists may pinch: {}",
            dual.len(),
            first_ten(dual.into_iter())
        ));
    }
    if !left_out.is_empty() {
        notices.push(format!(
            "{} mesh(es) of purpose guide or proxy left out, as renderers leave them out: {} \
             (--object NAME reads one)",
            left_out.len(),
            first_ten(left_out.into_iter())
        ));
    }
    Ok(Found {
        meshes: found,
        notices,
    })
}

/// The geometry prims that are not polygon meshes, named when a stage holds no mesh.
const GEOMETRY: [&str; 11] = [
    "BasisCurves",
    "NurbsCurves",
    "NurbsPatch",
    "Points",
    "PointInstancer",
    "Sphere",
    "Cube",
    "Cylinder",
    "Cone",
    "Capsule",
    "Plane",
];

/// What to say of a stage with no mesh to read.
fn no_mesh_message(all: &[String], others: &[String]) -> String {
    if !all.is_empty() {
        return format!(
            "holds no mesh of purpose default or render; its meshes, all guides or proxies: {} \
             (--object NAME reads one)",
            first_ten(all.iter().cloned())
        );
    }
    format!(
        "holds no polygon mesh (a Mesh prim); its other geometry: {}",
        first_ten(others.iter().cloned())
    )
}

/// The mesh's triangles, points and skinning, or what is wrong with them.
fn read_mesh(stage: &Stage, mesh: &Mesh) -> Reading<StageMesh> {
    let at = mesh.path().as_str();
    let points = mesh.points_attr();
    let sampled = !points.time_sample_times()?.is_empty();
    let first = points_value(&points.get_at::<Value>(TimeCode::EARLIEST)?);
    let Some((first, double)) = first else {
        return Err(fault(
            at,
            "has no points (point3f[] points), or they are of another type",
        ));
    };
    let vertices = first.len();
    let triangles = triangles(mesh, vertices)?;
    let skinning = Skinning::of(stage, mesh.path(), vertices)?;
    // A skinned mesh's points are its rest pose (animated points under a skeleton are not
    // what UsdSkel poses; the rest is sample one's, as a player takes it).
    let still_points = (skinning.is_some() || !sampled).then_some(first);
    let still_matrix = if transform::sample_times(stage, mesh.path())?.is_empty() {
        Some(transform::local_to_world(stage, mesh.path(), 0.0)?)
    } else {
        None
    };
    Ok(StageMesh {
        path: mesh.path().clone(),
        vertices,
        triangles,
        double,
        skinning,
        still_points,
        still_matrix,
    })
}

/// Points of a `point3f[]` (or `point3d[]`, `point3h[]` widened) value, and whether they
/// were float64.
pub fn points_value(value: &Option<Value>) -> Option<(Vec<[f64; 3]>, bool)> {
    let widen = |p: &Vec3f| [f64::from(p.x), f64::from(p.y), f64::from(p.z)];
    let double = |p: &Vec3d| [p.x, p.y, p.z];
    match value.as_ref()? {
        Value::Vec3fVec(points) => Some((points.iter().map(widen).collect(), false)),
        Value::Vec3dVec(points) => Some((points.iter().map(double).collect(), true)),
        Value::Vec3hVec(points) => Some((
            points
                .iter()
                .map(|p| [f64::from(p.x), f64::from(p.y), f64::from(p.z)])
                .collect(),
            false,
        )),
        _ => None,
    }
}

/// An `int[]` attribute's value (empty when unauthored).
fn int_array(value: Option<Value>) -> Vec<i32> {
    match value {
        Some(Value::IntVec(values)) => values,
        _ => Vec::new(),
    }
}

/// The mesh's polygons fanned into triangles (corners reversed for a `leftHanded` mesh, so
/// every triangle winds counter-clockwise as USD's default does), holes left out; its face
/// lists must not change over time.
fn triangles(mesh: &Mesh, vertices: usize) -> Reading<Vec<[u32; 3]>> {
    let at = mesh.path().as_str();
    for attribute in [
        mesh.face_vertex_counts_attr(),
        mesh.face_vertex_indices_attr(),
    ] {
        let times = attribute.time_sample_times()?;
        let Some(&first) = times.first() else {
            continue;
        };
        let start = attribute.get_at::<Value>(TimeCode::new(first))?;
        for &time in &times[1..] {
            if attribute.get_at::<Value>(TimeCode::new(time))? != start {
                return Err(fault(
                    at,
                    format!(
                        "{} changes at time {time}: deformseg needs one connectivity for \
                         every frame (a remeshing or fluid simulation changes it)",
                        attribute.path().as_str()
                    ),
                ));
            }
        }
    }
    let counts = int_array(
        mesh.face_vertex_counts_attr()
            .get_at::<Value>(TimeCode::EARLIEST)?,
    );
    let corners = int_array(
        mesh.face_vertex_indices_attr()
            .get_at::<Value>(TimeCode::EARLIEST)?,
    );
    let holes = int_array(mesh.hole_indices_attr().get::<Value>()?);
    let left_handed = mesh
        .prim()
        .attribute("orientation")
        .get::<Value>()?
        .is_some_and(|v| is_token(Some(&v), "leftHanded"));
    fan(&counts, &corners, &holes, left_handed, vertices).map_err(|message| fault(at, message))
}

/// The triangles of polygons of `counts` corners each, listed one after another in
/// `corners`; the polygons numbered in `holes` give none.
fn fan(
    counts: &[i32],
    corners: &[i32],
    holes: &[i32],
    left_handed: bool,
    vertices: usize,
) -> Result<Vec<[u32; 3]>, String> {
    let mut triangles = Vec::new();
    let mut start = 0usize;
    for (face, &count) in counts.iter().enumerate() {
        let count = usize::try_from(count)
            .map_err(|_| format!("faceVertexCounts: face {face} has {count} corners"))?;
        let Some(polygon) = corners.get(start..start + count) else {
            return Err(format!(
                "faceVertexIndices holds {} corners, but faceVertexCounts needs more at face \
                 {face}",
                corners.len()
            ));
        };
        let mut numbers = Vec::with_capacity(count);
        for (offset, &corner) in polygon.iter().enumerate() {
            match u32::try_from(corner) {
                Ok(vertex) if (vertex as usize) < vertices => numbers.push(vertex),
                _ => {
                    return Err(format!(
                        "faceVertexIndices entry {}: face {face} refers to point {corner}, but \
                         the mesh has {vertices} points",
                        start + offset
                    ));
                }
            }
        }
        start += count;
        if holes.contains(&(face as i32)) {
            continue;
        }
        if left_handed {
            numbers.reverse();
        }
        triangles.extend(crate::mesh::fan_triangles(&numbers));
    }
    if start != corners.len() {
        return Err(format!(
            "faceVertexIndices holds {} corners, but faceVertexCounts adds up to {start}",
            corners.len()
        ));
    }
    Ok(triangles)
}

/// Whether `value` is the token `token` (time samples of a token come back as a string).
fn is_token(value: Option<&Value>, token: &str) -> bool {
    match value {
        Some(Value::Token(t)) => t.as_str() == token,
        Some(Value::String(s)) => s == token,
        _ => false,
    }
}

/// At how many of `times` the prim at `path` is hidden (by its own `visibility` or an
/// ancestor's): read once when no `visibility` along the way is sampled over time.
pub fn hidden_frames(stage: &Stage, path: &sdf::Path, times: &[f64]) -> Reading<usize> {
    let Some(&first) = times.first() else {
        return Ok(0);
    };
    if visibility_times(stage, path)?.is_empty() {
        return Ok(if hidden_at(stage, path, first)? {
            times.len()
        } else {
            0
        });
    }
    let mut hidden = 0;
    for &time in times {
        hidden += usize::from(hidden_at(stage, path, time)?);
    }
    Ok(hidden)
}

/// Whether the prim at `path` or any of its ancestors is `invisible` at `time`.
fn hidden_at(stage: &Stage, path: &sdf::Path, time: f64) -> anyhow::Result<bool> {
    for visibility in visibilities(stage, path)? {
        let value = visibility.get_at::<Value>(TimeCode::new(time))?;
        if is_token(value.as_ref(), "invisible") {
            return Ok(true);
        }
    }
    Ok(false)
}

/// The `visibility` attributes of the prim at `path` and of every prim above it.
fn visibilities(stage: &Stage, path: &sdf::Path) -> anyhow::Result<Vec<Attribute>> {
    (path.ancestors_below_root())
        .map(|at| Ok(stage.attribute(at.append_property("visibility")?)))
        .collect()
}

/// The times at which the visibility of the prim at `path`, or of a prim above it, is
/// sampled.
fn visibility_times(stage: &Stage, path: &sdf::Path) -> anyhow::Result<Vec<f64>> {
    let mut times = Vec::new();
    for visibility in visibilities(stage, path)? {
        times.extend(visibility.time_sample_times()?);
    }
    Ok(times)
}

/// The times at which the mesh's points or anything that moves it is sampled.
pub fn sample_times(stage: &Stage, mesh: &StageMesh) -> anyhow::Result<Vec<f64>> {
    let mut times = match &mesh.skinning {
        Some(skinning) => skinning.sample_times(stage)?,
        None => {
            let points = stage.attribute(mesh.path.append_property("points")?);
            let mut times = points.time_sample_times()?;
            times.extend(super::transform::sample_times(stage, &mesh.path)?);
            times
        }
    };
    times.extend(visibility_times(stage, &mesh.path)?);
    Ok(times)
}

#[cfg(test)]
mod tests {
    use super::fan;

    #[test]
    fn a_quad_and_a_triangle_fan_in_order_and_a_hole_gives_none() {
        let triangles = fan(&[4, 3], &[0, 1, 2, 3, 3, 2, 4], &[], false, 5).unwrap();
        assert_eq!(triangles, vec![[0, 1, 2], [0, 2, 3], [3, 2, 4]]);
        let holed = fan(&[4, 3], &[0, 1, 2, 3, 3, 2, 4], &[0], false, 5).unwrap();
        assert_eq!(holed, vec![[3, 2, 4]]);
    }

    #[test]
    fn a_left_handed_mesh_winds_its_triangles_the_other_way() {
        assert_eq!(
            fan(&[3], &[0, 1, 2], &[], true, 3).unwrap(),
            vec![[2, 1, 0]]
        );
    }

    #[test]
    fn a_corner_past_the_points_or_counts_that_disagree_are_refused() {
        let error = fan(&[3], &[0, 1, 7], &[], false, 3).unwrap_err();
        assert!(
            error.contains("entry 2") && error.contains("point 7"),
            "{error}"
        );
        let error = fan(&[4], &[0, 1, 2], &[], false, 3).unwrap_err();
        assert!(error.contains("needs more at face 0"), "{error}");
        let error = fan(&[3], &[0, 1, 2, 0], &[], false, 3).unwrap_err();
        assert!(error.contains("adds up to 3"), "{error}");
        assert!(
            fan(&[-1], &[], &[], false, 3)
                .unwrap_err()
                .contains("-1 corners")
        );
    }
}
