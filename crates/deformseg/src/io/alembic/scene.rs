//! The objects of an archive that deformseg reads: polygon meshes (`AbcGeom_PolyMesh_v1`,
//! and subdivision surfaces, `AbcGeom_SubD_v1`, by their cage) and the transforms
//! (`AbcGeom_Xform_v3`) above them. Cameras, curves, points and the rest are passed over.
//!
//! Objects are visited depth-first in the order the archive stores them, and the meshes are
//! joined in that order. Which meshes are read: those `--object` selects
//! ([`selects`](crate::io::object_path::selects)), hidden or not, when it is given; otherwise
//! every mesh but those hidden at every sample (an object's `visible` property, int8: 0
//! hidden, 1 visible, −1 as its parent; a mesh is hidden where it or an object above it is,
//! as renderers take it). Maya and Houdini write hidden objects so; Blender leaves them out
//! of the archive and writes `visible` on the transforms. An instance (`.instanceSource`)
//! is read as its source, in its place. A mesh's faces are read once: Alembic stores each
//! polygon's corners
//! clockwise (Blender, Maya and Houdini reverse them as they write and read), so they are
//! reversed back to counter-clockwise, then fanned into triangles from the first corner.

use std::collections::HashSet;

use crate::error::{Error, Result};
use crate::io::alembic::archive::{Archive, Compound, Kind, Object, Property};
use crate::io::alembic::ogawa::Child;
use crate::io::alembic::retriangulation;
use crate::io::alembic::transform::{self, Matrix, Operation};
use crate::io::byte_source::ByteSource;
use crate::io::object_path::{any_selects, first_ten, first_unmatched};

/// Float32 and float64, the value types a mesh's points may have.
const FLOAT32: u8 = 10;
const FLOAT64: u8 = 11;

/// A polygon mesh of the archive.
#[derive(Debug)]
pub struct Mesh {
    /// Its object's path.
    pub path: String,
    /// Its points (`P`): V × 3 float32 or float64 a sample, in its object's space.
    pub points: Property,
    /// V.
    pub vertices: usize,
    /// Its triangles (its polygons fanned).
    pub triangles: usize,
    /// The nearest transform above it, an index into [`Scene::transforms`].
    pub transform: Option<usize>,
}

/// A transform of the archive.
#[derive(Debug)]
pub struct Transform {
    /// Its operations, constant over time.
    pub operations: Vec<Operation>,
    /// Their numbers (`.vals`, float64), a sample each; none is the identity.
    pub values: Option<Property>,
    /// Whether it composes with its parent (`.inherits`); none is always.
    pub inherits: Option<Property>,
    /// `.inherits` read once, when it holds one value for every sample (as it nearly always
    /// does): a frame then reads only the transform's numbers.
    pub constant_inherits: Option<bool>,
    /// The nearest transform above it.
    pub parent: Option<usize>,
}

impl Transform {
    /// The numbers its operations take a sample (the length of a `.vals` sample).
    pub fn value_count(&self) -> usize {
        self.operations.iter().map(|op| op.value_count()).sum()
    }
}

/// The meshes and transforms of an archive, and the joined meshes' triangles.
#[derive(Debug, Default)]
pub struct Scene {
    /// The meshes, in the archive's order.
    pub meshes: Vec<Mesh>,
    /// The transforms above them.
    pub transforms: Vec<Transform>,
    /// Every mesh's triangles, numbered in the joined vertices.
    pub triangles: Vec<[u32; 3]>,
    /// Polygons of fewer than three corners, which have no triangle.
    pub degenerate_polygons: usize,
    /// Every object's path and schema, for a message when no mesh is found.
    pub objects: Vec<(String, String)>,
    /// The meshes left out because they are hidden at every sample (no `--object` given).
    pub hidden: Vec<String>,
    /// The meshes read that are hidden at some samples only: read at every frame, since the
    /// connectivity must not change.
    pub sometimes_hidden: Vec<String>,
    /// The meshes `--object` selected that are hidden at every sample, read all the same.
    pub hidden_selected: Vec<String>,
    /// The meshes whose triangles an exporter cut anew at later samples, over the same
    /// polygons ([`retriangulation`]): read with sample 0's.
    pub retriangulated: Vec<String>,
    /// How many instances were read in place of their sources.
    pub instances: usize,
    /// Instances met inside an instance's source, not followed.
    pub nested_instances: Vec<String>,
}

/// Whether an object is shown: by its own `visible` property, or by that and the objects'
/// above it, the more hidden of them (a mesh under a hidden group is hidden).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Default)]
enum Shown {
    /// At every sample (or not said).
    #[default]
    Always,
    /// At some samples only.
    Sometimes,
    /// At no sample.
    Never,
}

/// One object to visit: where it is, its path and schema, the transform above it, whether
/// the objects above it are shown, and which instance's source it is read for (0: none).
struct Visit {
    child: Child,
    path: String,
    schema: String,
    transform: Option<usize>,
    shown: Shown,
    instance: usize,
}

/// The most objects an archive may make, instances' sources counted each time: a bound on
/// what a hostile file of instances of large subtrees can make deformseg visit.
const MOST_OBJECTS: usize = 10_000_000;

/// Reads the meshes that `selectors` select (every mesh not hidden throughout, when there
/// are none) and the transforms of `archive`.
pub fn read_scene<B: ByteSource>(archive: &Archive<B>, selectors: &[String]) -> Result<Scene> {
    let mut scene = Scene::default();
    let top = archive.top()?;
    let mut pending: Vec<Visit> = children_to_visit(&top.children, None, Shown::Always, 0);
    // An object group met twice, but for an instance's source, is a cycle or a shared
    // subtree, which writers never make: refusing it keeps a hostile file from looping or
    // multiplying its objects. Each instance's source is its own round.
    let mut seen = HashSet::new();
    let mut visited = 0;
    while let Some(visit) = pending.pop() {
        visited += 1;
        if visited > MOST_OBJECTS {
            return Err(archive.container.error(
                "the archive",
                format!("makes more than {MOST_OBJECTS} objects, its instances counted"),
            ));
        }
        let offset = match visit.child {
            Child::Group(offset) | Child::Data(offset) => offset,
        };
        if offset != 0 && !seen.insert((visit.instance, offset)) {
            return Err(archive.container.error(
                &visit.path,
                "is stored where another object is (a cycle in the hierarchy): the archive \
                 is corrupt"
                    .into(),
            ));
        }
        let object = archive.object(visit.child, visit.path, visit.schema)?;
        if let Some(source) = instance_source(archive, &object)? {
            if visit.instance != 0 {
                // Alembic forbids instancing an instance; its source's own instances (a
                // source that holds its instance) are not followed again.
                scene.nested_instances.push(object.path);
                continue;
            }
            let (child, schema) = find_object(archive, &top, &source, &object.path)?;
            // Each instance's source is a round of its own, numbered from 1.
            scene.instances += 1;
            pending.push(Visit {
                child,
                path: object.path,
                schema,
                instance: scene.instances,
                ..visit
            });
            continue;
        }
        scene
            .objects
            .push((object.path.clone(), object.schema.clone()));
        let mut transform = visit.transform;
        let mut shown = visit.shown;
        match object.schema.as_str() {
            "AbcGeom_Xform_v3" => {
                let properties = archive.compound(object.properties, &object.path)?;
                shown = shown.max(own_visibility(archive, &properties, &object.path)?);
                scene.transforms.push(read_transform(
                    archive,
                    &properties,
                    &object.path,
                    transform,
                )?);
                transform = Some(scene.transforms.len() - 1);
            }
            schema if is_mesh_schema(schema) => {
                let properties = archive.compound(object.properties, &object.path)?;
                shown = shown.max(own_visibility(archive, &properties, &object.path)?);
                let selected = match selectors {
                    [] => shown != Shown::Never,
                    _ => any_selects(selectors, &object.path),
                };
                if selected {
                    add_mesh(archive, &mut scene, &properties, &object.path, transform)?;
                    match shown {
                        Shown::Always => {}
                        Shown::Sometimes => scene.sometimes_hidden.push(object.path.clone()),
                        Shown::Never => scene.hidden_selected.push(object.path.clone()),
                    }
                } else if selectors.is_empty() {
                    scene.hidden.push(object.path.clone());
                }
            }
            _ => {}
        }
        pending.extend(children_to_visit(
            &object.children,
            transform,
            shown,
            visit.instance,
        ));
    }
    check_selectors(archive, &scene, selectors)?;
    Ok(scene)
}

/// `children` as visits, last first, so that popping visits them in stored order.
fn children_to_visit(
    children: &[(String, String, Child)],
    transform: Option<usize>,
    shown: Shown,
    instance: usize,
) -> Vec<Visit> {
    children
        .iter()
        .rev()
        .map(|(path, schema, child)| Visit {
            child: *child,
            path: path.clone(),
            schema: schema.clone(),
            transform,
            shown,
            instance,
        })
        .collect()
}

/// The source path of `object` when it is an instance (Alembic's instancing: an object
/// with no schema whose `.instanceSource` string names the object it stands for, which is
/// read in its place, under the instance's parents and with the instance's path).
fn instance_source<B: ByteSource>(archive: &Archive<B>, object: &Object) -> Result<Option<String>> {
    const STRING: u8 = 12;
    if !object.schema.is_empty() {
        return Ok(None);
    }
    let properties = archive.compound(object.properties, &object.path)?;
    let Some((header, child)) = properties.get(".instanceSource") else {
        return Ok(None);
    };
    if header.kind != Kind::Scalar || header.pod != STRING {
        return Ok(None);
    }
    let property = archive.property(header, child, format!("{}/.instanceSource", object.path))?;
    let bytes = archive.sample(&property, 0)?;
    let text = String::from_utf8_lossy(&bytes);
    Ok(Some(text.trim_end_matches('\0').to_owned()))
}

/// The object at `path` (from the top, `/Rock/RockMesh`), where it is stored and its schema;
/// an error at `instance` when the archive has none there.
fn find_object<B: ByteSource>(
    archive: &Archive<B>,
    top: &Object,
    path: &str,
    instance: &str,
) -> Result<(Child, String)> {
    let missing = || {
        archive.container.error(
            instance,
            format!("is an instance of `{path}`, which the archive does not hold"),
        )
    };
    let mut names = path.split('/').filter(|name| !name.is_empty()).peekable();
    let mut object = top.clone();
    while let Some(name) = names.next() {
        let wanted = format!("{}/{name}", object.path);
        let (child_path, schema, child) = object
            .children
            .iter()
            .find(|(child_path, ..)| *child_path == wanted)
            .cloned()
            .ok_or_else(missing)?;
        if names.peek().is_none() {
            return Ok((child, schema));
        }
        object = archive.object(child, child_path, schema)?;
    }
    Err(missing())
}

/// Whether the object of `properties` is shown by its own `visible` property (a scalar
/// int8 a sample; −1 defers to its parent). Its distinct samples are read in turn, until it
/// is seen both hidden and not. A `visible` of another type is no visibility Alembic
/// writes, and is passed over.
fn own_visibility<B: ByteSource>(
    archive: &Archive<B>,
    properties: &Compound,
    path: &str,
) -> Result<Shown> {
    const INT8: u8 = 2;
    let Some((header, child)) = properties.get("visible") else {
        return Ok(Shown::Always);
    };
    if header.kind != Kind::Scalar || header.pod != INT8 || header.extent != 1 {
        return Ok(Shown::Always);
    }
    let property = archive.property(header, child, format!("{path}/visible"))?;
    let (mut hidden, mut not_hidden) = (false, false);
    for sample in 0..property.header.stored() as usize {
        match archive.stored_sample(&property, sample)?.first() {
            Some(&0) => hidden = true,
            _ => not_hidden = true,
        }
        // Both seen: shown at some samples only, whatever the rest say (a keyed visibility
        // of a long capture is not read to its end).
        if hidden && not_hidden {
            return Ok(Shown::Sometimes);
        }
    }
    Ok(if hidden { Shown::Never } else { Shown::Always })
}

/// The paths of every mesh in the archive, read or not.
fn mesh_paths(scene: &Scene) -> Vec<String> {
    scene
        .objects
        .iter()
        .filter(|(_, schema)| is_mesh_schema(schema))
        .map(|(path, _)| path.clone())
        .collect()
}

fn is_mesh_schema(schema: &str) -> bool {
    matches!(schema, "AbcGeom_PolyMesh_v1" | "AbcGeom_SubD_v1")
}

/// Refuses a selector that selects no mesh ([`first_unmatched`]), naming the archive's
/// meshes.
fn check_selectors<B: ByteSource>(
    archive: &Archive<B>,
    scene: &Scene,
    selectors: &[String],
) -> Result<()> {
    let meshes = mesh_paths(scene);
    let Some(unmatched) = first_unmatched(selectors, &meshes) else {
        return Ok(());
    };
    Err(archive.container.error(
        "the archive",
        format!(
            "has no mesh at or under an object `{unmatched}` (given as --object NAME); its \
             meshes: {}",
            first_ten(meshes.into_iter())
        ),
    ))
}

/// The compound `name` inside `properties` (the object's schema's own, `.geom` or `.xform`).
fn schema_compound<B: ByteSource>(
    archive: &Archive<B>,
    properties: &Compound,
    name: &str,
    path: &str,
) -> Result<Compound> {
    match properties.get(name) {
        Some((header, child)) if header.kind == Kind::Compound => {
            archive.compound(child, &format!("{path} {name}"))
        }
        _ => Err(archive.container.error(
            path,
            format!("has no `{name}` compound, which its schema needs"),
        )),
    }
}

/// The property `name` of `compound`, with its samples listed, if it is there.
fn optional_property<B: ByteSource>(
    archive: &Archive<B>,
    compound: &Compound,
    name: &str,
    location: &str,
) -> Result<Option<Property>> {
    match compound.get(name) {
        Some((header, child)) if header.kind != Kind::Compound => archive
            .property(header, child, format!("{location}/{name}"))
            .map(Some),
        _ => Ok(None),
    }
}

fn read_transform<B: ByteSource>(
    archive: &Archive<B>,
    properties: &Compound,
    path: &str,
    parent: Option<usize>,
) -> Result<Transform> {
    let compound = schema_compound(archive, properties, ".xform", path)?;
    let location = format!("{path} .xform");
    let operations = match optional_property(archive, &compound, ".ops", &location)? {
        None => Vec::new(),
        Some(ops) => {
            if ops.header.is_animated() {
                return Err(archive.container.error(
                    &ops.location,
                    "its operations change over time; deformseg reads transforms whose \
                     operations stay the same"
                        .into(),
                ));
            }
            let codes = archive.sample(&ops, 0)?;
            codes
                .iter()
                .map(|&code| {
                    Operation::from_code(code).ok_or_else(|| {
                        archive
                            .container
                            .error(&ops.location, format!("unknown operation code {code:#04x}"))
                    })
                })
                .collect::<Result<Vec<_>>>()?
        }
    };
    let values = optional_property(archive, &compound, ".vals", &location)?;
    let inherits = optional_property(archive, &compound, ".inherits", &location)?;
    let constant_inherits = match &inherits {
        Some(flag) if !flag.header.is_animated() => Some(inherits_at(archive, flag, 0)?),
        _ => None,
    };
    let transform = Transform {
        operations,
        values,
        inherits,
        constant_inherits,
        parent,
    };
    if let Some(values) = &transform.values {
        check_values(archive, values, &transform)?;
    }
    Ok(transform)
}

/// Refuses a transform's `.vals` that are not float64 or not as many as its operations take.
fn check_values<B: ByteSource>(
    archive: &Archive<B>,
    values: &Property,
    transform: &Transform,
) -> Result<()> {
    if values.header.pod != FLOAT64 {
        return Err(archive.container.error(
            &values.location,
            format!(
                "holds numbers of type {}; transforms are float64",
                values.header.pod
            ),
        ));
    }
    let expected = transform.value_count();
    let (_, length) = archive.sample_span(values, 0)?;
    if length != expected as u64 * 8 {
        return Err(archive.container.error(
            &values.location,
            format!(
                "holds {} numbers, but its {} operations take {expected}",
                length / 8,
                transform.operations.len()
            ),
        ));
    }
    Ok(())
}

/// Reads the mesh of `properties` and appends it, with its triangles, to `scene`.
fn add_mesh<B: ByteSource>(
    archive: &Archive<B>,
    scene: &mut Scene,
    properties: &Compound,
    path: &str,
    transform: Option<usize>,
) -> Result<()> {
    let geometry = schema_compound(archive, properties, ".geom", path)?;
    let location = format!("{path} .geom");
    let required = |name: &str| -> Result<Property> {
        optional_property(archive, &geometry, name, &location)?.ok_or_else(|| {
            archive
                .container
                .error(path, format!("its mesh has no `{name}` property"))
        })
    };
    let points = required("P")?;
    let vertices = point_count(archive, &points)?;
    let counts = constant_integers(archive, &required(".faceCounts")?)?;
    let indices = required(".faceIndices")?;
    let (corners, retriangulated) = face_corners(archive, &indices, &counts, vertices)?;
    if retriangulated {
        scene.retriangulated.push(path.to_owned());
    }
    let first = scene.meshes.iter().map(|mesh| mesh.vertices).sum::<usize>();
    let fan = Fan {
        counts: &counts,
        corners: &corners,
        vertices,
        first,
    };
    let before = scene.triangles.len();
    scene.degenerate_polygons += fan
        .triangulate(&mut scene.triangles)
        .map_err(|message| archive.container.error(&indices.location, message))?;
    scene.meshes.push(Mesh {
        path: path.to_owned(),
        points,
        vertices,
        triangles: scene.triangles.len() - before,
        transform,
    });
    Ok(())
}

/// The number of points of `points`' first sample, checked to be float32 or float64 × 3.
fn point_count<B: ByteSource>(archive: &Archive<B>, points: &Property) -> Result<usize> {
    let header = &points.header;
    if !matches!(header.pod, FLOAT32 | FLOAT64) || header.extent != 3 || header.kind != Kind::Array
    {
        return Err(archive.container.error(
            &points.location,
            format!(
                "holds {} values of type {} and extent {}; points are arrays of 3 float32 or \
                 float64",
                if header.kind == Kind::Array {
                    "array"
                } else {
                    "scalar"
                },
                header.pod,
                header.extent
            ),
        ));
    }
    let (_, length) = archive.sample_span(points, 0)?;
    let point_bytes = 3 * header.pod_bytes().expect("a float type");
    if length % point_bytes != 0 {
        return Err(archive.container.error(
            &format!("{}, sample 0", points.location),
            format!("holds {length} bytes, not a whole number of points"),
        ));
    }
    Ok((length / point_bytes) as usize)
}

/// The int32 values of `property`, which must be the same in every sample: the face counts
/// of a mesh whose connectivity does not change.
fn constant_integers<B: ByteSource>(archive: &Archive<B>, property: &Property) -> Result<Vec<i32>> {
    let first = first_integers(archive, property)?;
    for_each_change(archive, property, &first, |sample, _| {
        Err(change_error(archive, property, sample))
    })?;
    Ok(integers(&first))
}

/// The polygons' corners of a mesh with face counts `counts` and `vertices` vertices: sample
/// 0's, and whether a later sample cuts the same polygons into other triangles (an exporter
/// that triangulates each frame anew, as Blender's Triangulate option does: each quad's
/// diagonal picked by the frame's shape). Any other change is refused.
fn face_corners<B: ByteSource>(
    archive: &Archive<B>,
    indices: &Property,
    counts: &[i32],
    vertices: usize,
) -> Result<(Vec<i32>, bool)> {
    let first = first_integers(archive, indices)?;
    let corners = integers(&first);
    let fanned = |corners: &[i32]| {
        let mut triangles = Vec::new();
        let fan = Fan {
            counts,
            corners,
            vertices,
            first: 0,
        };
        fan.triangulate(&mut triangles).ok().map(|_| triangles)
    };
    let mut first_triangles = None;
    let mut retriangulated = false;
    for_each_change(archive, indices, &first, |sample, values| {
        let reference = first_triangles.get_or_insert_with(|| fanned(&corners));
        let same = match (reference, fanned(&integers(values))) {
            (Some(reference), Some(other)) => retriangulation::same_polygons(reference, &other),
            _ => false,
        };
        if !same {
            return Err(change_error(archive, indices, sample));
        }
        retriangulated = true;
        Ok(())
    })?;
    Ok((corners, retriangulated))
}

/// Sample 0 of `property`, checked to be int32 values.
fn first_integers<B: ByteSource>(archive: &Archive<B>, property: &Property) -> Result<Vec<u8>> {
    if !matches!(property.header.pod, 5 | 6) || property.header.kind != Kind::Array {
        return Err(archive.container.error(
            &property.location,
            format!(
                "holds values of type {}; faces are arrays of int32",
                property.header.pod
            ),
        ));
    }
    archive.sample(property, 0)
}

fn integers(bytes: &[u8]) -> Vec<i32> {
    bytes
        .chunks_exact(4)
        .map(|b| i32::from_le_bytes(b.try_into().expect("4 bytes")))
        .collect()
}

/// Calls `changed` with each sample of `property` whose values differ from `first`, read one
/// at a time (each stored sample once).
fn for_each_change<B: ByteSource>(
    archive: &Archive<B>,
    property: &Property,
    first: &[u8],
    mut changed: impl FnMut(u32, &[u8]) -> Result<()>,
) -> Result<()> {
    for sample in 1..property.header.samples {
        let stored = property.header.stored_index(sample);
        if stored == property.header.stored_index(sample - 1) {
            continue;
        }
        let values = archive.sample(property, sample)?;
        if values != first {
            changed(sample, &values)?;
        }
    }
    Ok(())
}

/// The error for a mesh's faces that change at `sample`.
fn change_error<B: ByteSource>(archive: &Archive<B>, property: &Property, sample: u32) -> Error {
    archive.container.error(
        &property.location,
        format!(
            "changes at sample {sample}: deformseg needs one connectivity for every frame (a \
             remeshing or fluid simulation changes it)"
        ),
    )
}

/// A mesh's polygons, to be fanned into triangles.
struct Fan<'a> {
    /// Corners a polygon.
    counts: &'a [i32],
    /// Every polygon's corners, clockwise, one after another.
    corners: &'a [i32],
    /// The mesh's vertex count.
    vertices: usize,
    /// Its first vertex's number among the joined meshes.
    first: usize,
}

impl Fan<'_> {
    /// Appends the triangles to `triangles`; the number of polygons with fewer than three
    /// corners, or what is wrong.
    fn triangulate(&self, triangles: &mut Vec<[u32; 3]>) -> std::result::Result<usize, String> {
        let mut start = 0usize;
        let mut degenerate = 0;
        for (polygon, &count) in self.counts.iter().enumerate() {
            let count = usize::try_from(count)
                .map_err(|_| format!("polygon {polygon} has {count} corners"))?;
            let Some(corners) = self.corners.get(start..start + count) else {
                return Err(format!(
                    "holds {} corners, but the face counts need more at polygon {polygon}",
                    self.corners.len()
                ));
            };
            let mut numbers = Vec::with_capacity(count);
            for (offset, &corner) in corners.iter().enumerate().rev() {
                match usize::try_from(corner) {
                    Ok(vertex) if vertex < self.vertices => {
                        numbers.push((self.first + vertex) as u32);
                    }
                    _ => {
                        return Err(format!(
                            "entry {}: polygon {polygon} refers to vertex {corner}, but the mesh \
                             has {} vertices",
                            start + offset,
                            self.vertices
                        ));
                    }
                }
            }
            if count < 3 {
                degenerate += 1;
            }
            for i in 1..count.saturating_sub(1) {
                triangles.push([numbers[0], numbers[i], numbers[i + 1]]);
            }
            start += count;
        }
        if start != self.corners.len() {
            return Err(format!(
                "holds {} corners, but the face counts add up to {start}",
                self.corners.len()
            ));
        }
        Ok(degenerate)
    }
}

impl Scene {
    /// The transforms above at least one mesh, each once, in index order.
    pub fn transforms_above_meshes(&self) -> Vec<usize> {
        let mut above = vec![false; self.transforms.len()];
        for mesh in &self.meshes {
            let mut next = mesh.transform;
            // A transform already marked has its own ancestors marked too.
            while let Some(at) = next.filter(|&at| !above[at]) {
                above[at] = true;
                next = self.transforms[at].parent;
            }
        }
        (0..above.len()).filter(|&at| above[at]).collect()
    }

    /// Whether any transform above mesh `mesh` changes over time.
    pub fn moves(&self, mesh: usize) -> bool {
        let mut next = self.meshes[mesh].transform;
        while let Some(at) = next {
            let node = &self.transforms[at];
            let animated =
                |p: &Option<Property>| p.as_ref().is_some_and(|p| p.header.is_animated());
            if animated(&node.values) || animated(&node.inherits) {
                return true;
            }
            next = node.parent;
        }
        false
    }

    /// The matrix that takes mesh `mesh`'s points to world space at sample `index`.
    pub fn world_matrix<B: ByteSource>(
        &self,
        archive: &Archive<B>,
        mesh: usize,
        index: u32,
    ) -> Result<Matrix> {
        let mut matrix = transform::IDENTITY;
        let mut next = self.meshes[mesh].transform;
        while let Some(at) = next {
            let node = &self.transforms[at];
            if let Some(values) = &node.values {
                let expected = node.value_count();
                let numbers: Vec<f64> = archive
                    .sample_of_length(values, index, expected as u64 * 8)?
                    .chunks_exact(8)
                    .map(|b| f64::from_le_bytes(b.try_into().expect("8 bytes")))
                    .collect();
                if numbers.len() != expected {
                    return Err(archive.container.error(
                        &format!("{}, sample {index}", values.location),
                        format!("holds {} numbers; sample 0 holds {expected}", numbers.len()),
                    ));
                }
                let local = transform::local_matrix(&node.operations, &numbers);
                matrix = transform::multiply(&matrix, &local);
            }
            let inherits = match (node.constant_inherits, &node.inherits) {
                (Some(constant), _) => constant,
                (None, Some(flag)) => inherits_at(archive, flag, index)?,
                (None, None) => true,
            };
            next = if inherits { node.parent } else { None };
        }
        Ok(matrix)
    }
}

/// Whether a transform composes with its parent at sample `index` of its `.inherits`
/// (a bool a sample; an empty sample is the default, true).
fn inherits_at<B: ByteSource>(archive: &Archive<B>, flag: &Property, index: u32) -> Result<bool> {
    Ok(archive
        .sample(flag, index)?
        .first()
        .is_none_or(|&byte| byte != 0))
}

/// An error for a scene with no mesh: what its objects are, or that its meshes are all
/// hidden.
pub fn no_mesh_error(path: &std::path::Path, scene: &Scene) -> Error {
    if !scene.hidden.is_empty() {
        return Error::Alembic {
            path: path.to_path_buf(),
            location: "the archive".to_owned(),
            message: format!(
                "holds no mesh that is shown: every one is hidden at every sample ({}); \
                 --object NAME reads a mesh hidden or not",
                first_ten(scene.hidden.iter().cloned())
            ),
        };
    }
    let objects = scene.objects.iter().map(|(path, schema)| {
        let schema = if schema.is_empty() {
            "no schema"
        } else {
            schema
        };
        format!("{path} ({schema})")
    });
    Error::Alembic {
        path: path.to_path_buf(),
        location: "the archive".to_owned(),
        message: format!(
            "holds no polygon mesh (AbcGeom_PolyMesh_v1 or AbcGeom_SubD_v1); its objects: {}",
            first_ten(objects)
        ),
    }
}
