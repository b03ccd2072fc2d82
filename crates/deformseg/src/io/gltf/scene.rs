//! A glTF scene ready to be posed: nodes and their rest transforms, the triangle primitives
//! of its mesh instances, skins and animation channels, all read and checked once.

use std::path::{Path, PathBuf};

use glam::{DMat4, DQuat, DVec3};
use gltf::accessor::{DataType, Dimensions};
use gltf::animation::Property;
use gltf::mesh::{Mode, Semantic};

use super::accessor::{Accessors, Components};
use super::extensions::Geometry;
use super::sample::{Interpolation, Keys};
use crate::error::{Error, Result};
use crate::io::object_path::{any_selects, first_ten, first_unmatched};
use crate::mesh::{JoinedMesh, Topology};

/// A node's local transform.
#[derive(Debug, Clone, Copy)]
struct Local {
    translation: DVec3,
    rotation: DQuat,
    scale: DVec3,
}

impl Local {
    fn matrix(&self) -> DMat4 {
        DMat4::from_scale_rotation_translation(self.scale, self.rotation, self.translation)
    }
}

/// One triangle primitive of a mesh instance, with what deforms it.
#[derive(Debug, Clone)]
struct Part {
    /// The node instancing the mesh (its world transform places an unskinned part).
    node: usize,
    skin: Option<usize>,
    /// V_part rest positions.
    positions: Vec<DVec3>,
    /// Per morph target, V_part position displacements.
    targets: Vec<Vec<DVec3>>,
    /// Per vertex, its joint influences (joint slot in the skin, weight); empty unless skinned.
    influences: Vec<Vec<(u32, f64)>>,
    /// How many of its vertices had joint weights not summing to one, and were normalised.
    renormalised: usize,
    /// Its node's path, with the primitive's number when the mesh has several.
    name: String,
    /// How many triangles it gave.
    triangles: usize,
}

#[derive(Debug, Clone)]
struct Skin {
    joints: Vec<usize>,
    inverse_bind: Vec<DMat4>,
}

#[derive(Debug, Clone)]
struct Channel {
    node: usize,
    property: Property,
    keys: Keys,
}

#[derive(Debug, Clone)]
struct Animation {
    name: Option<String>,
    channels: Vec<Channel>,
}

/// A scene to pose at any animation time.
#[derive(Debug, Clone)]
pub struct Scene {
    rest: Vec<Local>,
    /// Nodes ordered so that every parent comes before its children, with their parents.
    order: Vec<(usize, Option<usize>)>,
    /// Per node, its rest morph weights (node weights, else its mesh's weights).
    rest_weights: Vec<Vec<f64>>,
    parts: Vec<Part>,
    skins: Vec<Skin>,
    animations: Vec<Animation>,
    topology: Topology,
    /// The file, for errors.
    path: PathBuf,
}

impl Scene {
    /// How many skinned vertices had joint weights not summing to one, and were normalised.
    pub fn renormalised_vertices(&self) -> usize {
        self.parts.iter().map(|p| p.renormalised).sum()
    }
}

fn located(path: &Path, location: String, message: impl Into<String>) -> Error {
    Error::Gltf {
        path: path.to_path_buf(),
        location,
        message: message.into(),
    }
}

impl Scene {
    /// Reads every node, primitive, skin and animation of `document`'s default scene; of its
    /// mesh instances, only those at or under the nodes `objects` selects, when it names any.
    /// `geometry` says what the required extensions change.
    pub fn new(
        document: &gltf::Document,
        buffers: &[Vec<u8>],
        path: &Path,
        geometry: Geometry,
        objects: &[String],
    ) -> Result<Self> {
        let accessors = Accessors {
            buffers,
            path,
            quantized: geometry.quantized,
        };
        let rest = document.nodes().map(|node| rest_transform(&node)).collect();
        let order = hierarchy(document, path)?;
        let rest_weights = document
            .nodes()
            .map(|node| {
                node.weights()
                    .or_else(|| node.mesh().and_then(|m| m.weights()))
                    .map(|w| w.iter().map(|&x| f64::from(x)).collect())
                    .unwrap_or_default()
            })
            .collect();
        let skins = document
            .skins()
            .map(|skin| read_skin(&skin, &accessors))
            .collect::<Result<Vec<_>>>()?;
        let in_scene = scene_nodes(document);
        let paths = node_paths(document, &order);
        check_selectors(document, &in_scene, &paths, objects, path)?;
        let selected = |node: usize| objects.is_empty() || any_selects(objects, &paths[node]);
        let mut parts = Vec::new();
        let mut triangles = Vec::new();
        for node in document
            .nodes()
            .filter(|n| in_scene[n.index()] && selected(n.index()))
        {
            let Some(mesh) = node.mesh() else { continue };
            let several = mesh.primitives().len() > 1;
            for primitive in mesh.primitives() {
                let location = format!("mesh {} primitive {}", mesh.index(), primitive.index());
                let offset = parts
                    .iter()
                    .map(|p: &Part| p.positions.len())
                    .sum::<usize>();
                let before = triangles.len();
                let Some(mut part) = read_part(
                    &node,
                    &primitive,
                    &accessors,
                    &location,
                    offset,
                    &mut triangles,
                )?
                else {
                    continue;
                };
                part.triangles = triangles.len() - before;
                part.name = match several {
                    true => format!("{} primitive {}", paths[node.index()], primitive.index()),
                    false => paths[node.index()].clone(),
                };
                if let Some(skin) = part.skin {
                    check_influences(&part, &skins[skin], path, &location)?;
                }
                parts.push(part);
            }
        }
        let vertex_count = parts.iter().map(|p| p.positions.len()).sum();
        let animations = document
            .animations()
            .map(|a| read_animation(&a, &accessors, path))
            .collect::<Result<Vec<_>>>()?;
        Ok(Self {
            rest,
            order,
            rest_weights,
            parts,
            skins,
            animations,
            topology: Topology {
                vertex_count,
                triangles,
            },
            path: path.to_path_buf(),
        })
    }

    /// The joined triangles of every primitive.
    pub fn topology(&self) -> &Topology {
        &self.topology
    }

    /// The primitives read, in the order they are joined, each named by its node's path
    /// (with the primitive's number when its mesh has several), with its vertices' and
    /// triangles' places among the joined ones.
    pub fn meshes(&self) -> Vec<JoinedMesh> {
        JoinedMesh::one_after_another(
            (self.parts.iter())
                .map(|part| (part.name.clone(), part.positions.len(), part.triangles)),
        )
    }

    /// Number of animations.
    pub fn animation_count(&self) -> usize {
        self.animations.len()
    }

    /// Animation `index`'s name, or "animation N".
    pub fn animation_name(&self, index: usize) -> String {
        self.animations[index]
            .name
            .clone()
            .unwrap_or_else(|| format!("animation {index}"))
    }

    /// Every animation's name, in file order.
    pub fn animation_names(&self) -> Vec<String> {
        (0..self.animations.len())
            .map(|i| self.animation_name(i))
            .collect()
    }

    /// The animation called `name`.
    pub fn animation_index(&self, name: &str) -> Option<usize> {
        (0..self.animations.len()).find(|&i| self.animation_name(i) == name)
    }

    /// The time span sampled for animation `index`, in seconds: from 0 (where an animation's
    /// timeline starts; before its first key the first value holds) to its last key time
    /// over all channels.
    pub fn animation_span(&self, index: usize) -> (f64, f64) {
        let end = self.animations[index]
            .channels
            .iter()
            .map(|c| *c.keys.times.last().expect("keys"))
            .fold(0.0, f64::max);
        (0.0, end)
    }

    /// Every vertex's position at `time` seconds into `animation` (None: at rest).
    pub fn pose(&self, animation: Option<usize>, time: f64) -> Result<Vec<[f64; 3]>> {
        let (local, weights) = self.locals(animation, time);
        let location = || match animation {
            Some(a) => format!("animation {a} at {time} s"),
            None => "the rest pose".to_owned(),
        };
        self.pose_locals(&local, &weights, location)
    }

    /// Every vertex's position while `from` = (animation, time) crossfades into `to`: each
    /// node's translation and scale interpolated linearly, its rotation by slerp, and the
    /// morph weights linearly, with `weight` of `to` (0: `from` alone, 1: `to` alone), as
    /// game engines blend two clips.
    pub fn pose_crossfade(
        &self,
        from: (usize, f64),
        to: (usize, f64),
        weight: f64,
    ) -> Result<Vec<[f64; 3]>> {
        let (mut local, mut weights) = self.locals(Some(from.0), from.1);
        let (other, other_weights) = self.locals(Some(to.0), to.1);
        for (a, b) in local.iter_mut().zip(&other) {
            a.translation = a.translation.lerp(b.translation, weight);
            a.scale = a.scale.lerp(b.scale, weight);
            a.rotation = a.rotation.slerp(b.rotation, weight);
        }
        for (a, b) in weights.iter_mut().zip(&other_weights) {
            for (x, y) in a.iter_mut().zip(b) {
                *x += weight * (y - *x);
            }
        }
        let location = || format!("animations {} and {} crossfading", from.0, to.0);
        self.pose_locals(&local, &weights, location)
    }

    /// Every node's local transform and morph weights at `time` into `animation`.
    fn locals(&self, animation: Option<usize>, time: f64) -> (Vec<Local>, Vec<Vec<f64>>) {
        let mut local = self.rest.clone();
        let mut weights = self.rest_weights.clone();
        if let Some(animation) = animation {
            apply_channels(&self.animations[animation], time, &mut local, &mut weights);
        }
        (local, weights)
    }

    /// The vertices under the nodes' local transforms `local` and morph weights `weights`;
    /// `location` names the pose in an error.
    fn pose_locals(
        &self,
        local: &[Local],
        weights: &[Vec<f64>],
        location: impl Fn() -> String,
    ) -> Result<Vec<[f64; 3]>> {
        let mut world = vec![DMat4::IDENTITY; local.len()];
        for &(node, parent) in &self.order {
            let matrix = local[node].matrix();
            world[node] = match parent {
                Some(parent) => world[parent] * matrix,
                None => matrix,
            };
        }
        let mut positions = Vec::with_capacity(self.topology.vertex_count);
        for part in &self.parts {
            self.pose_part(part, &world, &weights[part.node], &mut positions);
        }
        // Finite inputs can still overflow (a scale of 1e30 on a scale of 1e30).
        if let Some(vertex) = positions
            .iter()
            .position(|p| p.iter().any(|c| !c.is_finite()))
        {
            return Err(Error::Gltf {
                path: self.path.clone(),
                location: location(),
                message: format!(
                    "vertex {vertex} is not finite once transformed (values too large)"
                ),
            });
        }
        Ok(positions)
    }

    fn pose_part(&self, part: &Part, world: &[DMat4], weights: &[f64], out: &mut Vec<[f64; 3]>) {
        let joints: Option<Vec<DMat4>> = part.skin.map(|skin| {
            let skin = &self.skins[skin];
            skin.joints
                .iter()
                .zip(&skin.inverse_bind)
                .map(|(&joint, inverse)| world[joint] * *inverse)
                .collect()
        });
        for (vertex, rest) in part.positions.iter().enumerate() {
            let mut position = *rest;
            for (target, &w) in part.targets.iter().zip(weights) {
                if w != 0.0 {
                    position += w * target[vertex];
                }
            }
            let placed = match &joints {
                Some(joints) => part.influences[vertex]
                    .iter()
                    .map(|&(slot, w)| w * joints[slot as usize].transform_point3(position))
                    .sum(),
                None => world[part.node].transform_point3(position),
            };
            out.push(placed.to_array());
        }
    }
}

fn apply_channels(animation: &Animation, time: f64, local: &mut [Local], weights: &mut [Vec<f64>]) {
    let mut value = Vec::new();
    for channel in &animation.channels {
        value.resize(channel.keys.width, 0.0);
        channel.keys.sample(time, &mut value);
        let node = &mut local[channel.node];
        match channel.property {
            Property::Translation => node.translation = DVec3::from_slice(&value),
            Property::Scale => node.scale = DVec3::from_slice(&value),
            Property::Rotation => node.rotation = DQuat::from_slice(&value),
            Property::MorphTargetWeights => weights[channel.node] = value.clone(),
        }
    }
}

fn rest_transform(node: &gltf::Node) -> Local {
    let (translation, rotation, scale) = node.transform().decomposed();
    Local {
        translation: DVec3::from_array(translation.map(f64::from)),
        rotation: DQuat::from_array(rotation.map(f64::from)).normalize(),
        scale: DVec3::from_array(scale.map(f64::from)),
    }
}

/// Nodes in parent-before-child order with their parents; a node with two parents or on a
/// cycle is an error (the specification requires a forest).
fn hierarchy(document: &gltf::Document, path: &Path) -> Result<Vec<(usize, Option<usize>)>> {
    let count = document.nodes().len();
    let mut parent: Vec<Option<usize>> = vec![None; count];
    for node in document.nodes() {
        for child in node.children() {
            if child.index() == node.index() || parent[child.index()].is_some() {
                return Err(located(
                    path,
                    format!("node {}", child.index()),
                    format!(
                        "is a child of node {} and also of node {}: the node hierarchy must be a forest",
                        parent[child.index()].unwrap_or(node.index()),
                        node.index()
                    ),
                ));
            }
            parent[child.index()] = Some(node.index());
        }
    }
    let mut order: Vec<(usize, Option<usize>)> = (0..count)
        .filter(|&n| parent[n].is_none())
        .map(|n| (n, None))
        .collect();
    let mut next = 0;
    while next < order.len() {
        let (node, _) = order[next];
        next += 1;
        for child in document.nodes().nth(node).expect("node").children() {
            order.push((child.index(), Some(node)));
        }
    }
    if order.len() < count {
        let placed: Vec<bool> = (0..count)
            .map(|n| order.iter().any(|&(m, _)| m == n))
            .collect();
        let on_cycle = placed.iter().position(|p| !p).expect("a missing node");
        return Err(located(
            path,
            format!("node {on_cycle}"),
            "is its own ancestor: the node hierarchy has a cycle",
        ));
    }
    Ok(order)
}

/// Every node's path: its ancestors' names and its own from the root, each after a `/`
/// (`/Armature/Body`); a node without a name is `node N`, its index. `order` is the
/// hierarchy, parents first.
fn node_paths(document: &gltf::Document, order: &[(usize, Option<usize>)]) -> Vec<String> {
    let names: Vec<String> = document
        .nodes()
        .map(|node| {
            node.name()
                .map_or_else(|| format!("node {}", node.index()), str::to_owned)
        })
        .collect();
    let mut paths = vec![String::new(); names.len()];
    for &(node, parent) in order {
        let above = parent.map_or("", |p| paths[p].as_str()).to_owned();
        paths[node] = format!("{above}/{}", names[node]);
    }
    paths
}

/// Refuses an `--object` that selects no node with a mesh in the scene
/// ([`first_unmatched`]), naming those there are.
fn check_selectors(
    document: &gltf::Document,
    in_scene: &[bool],
    paths: &[String],
    objects: &[String],
    path: &Path,
) -> Result<()> {
    let meshes: Vec<String> = document
        .nodes()
        .filter(|node| in_scene[node.index()] && node.mesh().is_some())
        .map(|node| paths[node.index()].clone())
        .collect();
    let Some(unmatched) = first_unmatched(objects, &meshes) else {
        return Ok(());
    };
    Err(located(
        path,
        "the scene".to_owned(),
        format!(
            "has no mesh at or under a node `{unmatched}` (given as --object NAME); its \
             meshes: {}",
            first_ten(meshes.into_iter())
        ),
    ))
}

/// Which nodes the default scene (or the first, or else every root) reaches.
fn scene_nodes(document: &gltf::Document) -> Vec<bool> {
    let mut reached = vec![false; document.nodes().len()];
    let scene = document
        .default_scene()
        .or_else(|| document.scenes().next());
    let mut stack: Vec<gltf::Node> = match scene {
        Some(scene) => scene.nodes().collect(),
        None => document.nodes().collect(),
    };
    while let Some(node) = stack.pop() {
        if !std::mem::replace(&mut reached[node.index()], true) {
            stack.extend(node.children());
        }
    }
    reached
}

fn read_skin(skin: &gltf::Skin, accessors: &Accessors) -> Result<Skin> {
    let joints: Vec<usize> = skin.joints().map(|j| j.index()).collect();
    let inverse_bind = match skin.inverse_bind_matrices() {
        None => vec![DMat4::IDENTITY; joints.len()],
        Some(accessor) => {
            let (values, _) = accessors.floats(
                &accessor,
                "inverse bind matrices",
                &[Dimensions::Mat4],
                Components::Float,
            )?;
            if values.len() != 16 * joints.len() {
                return Err(located(
                    accessors.path,
                    format!("skin {}", skin.index()),
                    format!(
                        "has {} joints but {} inverse bind matrices",
                        joints.len(),
                        values.len() / 16
                    ),
                ));
            }
            values
                .chunks_exact(16)
                .map(|m| DMat4::from_cols_array(&std::array::from_fn(|i| f64::from(m[i]))))
                .collect()
        }
    };
    Ok(Skin {
        joints,
        inverse_bind,
    })
}

/// Reads one primitive into a part, appending its triangles (offset by `offset`) to
/// `triangles`; `None` for a primitive that is not made of triangles.
fn read_part(
    node: &gltf::Node,
    primitive: &gltf::Primitive,
    accessors: &Accessors,
    location: &str,
    offset: usize,
    triangles: &mut Vec<[u32; 3]>,
) -> Result<Option<Part>> {
    if !matches!(
        primitive.mode(),
        Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan
    ) {
        return Ok(None);
    }
    let path = accessors.path;
    let position_accessor = primitive
        .get(&Semantic::Positions)
        .ok_or_else(|| located(path, location.to_owned(), "has no POSITION attribute"))?;
    let components = accessors.position_components();
    let positions = vectors(accessors, &position_accessor, "POSITION", components)?;
    let vertices = positions.len();
    let corners: Vec<u32> = match primitive.indices() {
        Some(indices) => accessors.integers(
            &indices,
            "indices",
            Dimensions::Scalar,
            &[DataType::U8, DataType::U16, DataType::U32],
        )?,
        None => (0..vertices as u32).collect(),
    };
    if let Some(&bad) = corners.iter().find(|&&i| i as usize >= vertices) {
        return Err(located(
            path,
            location.to_owned(),
            format!("an index is {bad}, but the primitive has {vertices} vertices"),
        ));
    }
    let first = u32::try_from(offset)
        .map_err(|_| located(path, location.to_owned(), "too many vertices"))?;
    triangles.extend(assemble(primitive.mode(), &corners).map(|t| t.map(|i| i + first)));
    let targets = primitive
        .morph_targets()
        .enumerate()
        .map(|(k, target)| match target.positions() {
            Some(accessor) => {
                let components = accessors.displacement_components();
                let deltas = vectors(accessors, &accessor, "morph target POSITION", components)?;
                if deltas.len() != vertices {
                    return Err(located(
                        path,
                        location.to_owned(),
                        format!(
                            "morph target {k} has {} positions for {vertices} vertices",
                            deltas.len()
                        ),
                    ));
                }
                Ok(deltas)
            }
            None => Ok(vec![DVec3::ZERO; vertices]),
        })
        .collect::<Result<Vec<_>>>()?;
    let skin = node.skin().map(|s| s.index());
    let (influences, renormalised) = match skin {
        Some(_) => read_influences(primitive, accessors, location, vertices)?,
        None => (Vec::new(), 0),
    };
    Ok(Some(Part {
        node: node.index(),
        skin,
        positions,
        targets,
        influences,
        renormalised,
        name: String::new(),
        triangles: 0,
    }))
}

fn vectors(
    accessors: &Accessors,
    accessor: &gltf::Accessor,
    role: &str,
    components: Components,
) -> Result<Vec<DVec3>> {
    let (values, _) = accessors.floats(accessor, role, &[Dimensions::Vec3], components)?;
    let points: Vec<DVec3> = values
        .chunks_exact(3)
        .map(|c| DVec3::new(f64::from(c[0]), f64::from(c[1]), f64::from(c[2])))
        .collect();
    if let Some(bad) = points.iter().position(|p| !p.is_finite()) {
        return Err(located(
            accessors.path,
            format!("accessor {}", accessor.index()),
            format!("{role} element {bad} is not finite"),
        ));
    }
    Ok(points)
}

/// Triangles from a primitive's corner list in its mode (list, strip or fan).
fn assemble(mode: Mode, corners: &[u32]) -> Box<dyn Iterator<Item = [u32; 3]> + '_> {
    match mode {
        Mode::TriangleStrip => Box::new((0..corners.len().saturating_sub(2)).map(move |k| {
            if k % 2 == 0 {
                [corners[k], corners[k + 1], corners[k + 2]]
            } else {
                [corners[k + 1], corners[k], corners[k + 2]]
            }
        })),
        Mode::TriangleFan => Box::new(
            (1..corners.len().saturating_sub(1))
                .map(move |k| [corners[0], corners[k], corners[k + 1]]),
        ),
        _ => Box::new(corners.chunks_exact(3).map(|c| [c[0], c[1], c[2]])),
    }
}

/// One vertex's joint influences: (joint slot in the skin, weight).
type Influences = Vec<(u32, f64)>;

fn read_influences(
    primitive: &gltf::Primitive,
    accessors: &Accessors,
    location: &str,
    vertices: usize,
) -> Result<(Vec<Influences>, usize)> {
    let mut influences = vec![Vec::new(); vertices];
    let mut first_weights = None;
    for set in 0.. {
        let (Some(joints), Some(weights)) = (
            primitive.get(&Semantic::Joints(set)),
            primitive.get(&Semantic::Weights(set)),
        ) else {
            break;
        };
        let joints = accessors.integers(
            &joints,
            "JOINTS",
            Dimensions::Vec4,
            &[DataType::U8, DataType::U16],
        )?;
        first_weights.get_or_insert(weights.index());
        let (weights, _) = accessors.floats(
            &weights,
            "WEIGHTS",
            &[Dimensions::Vec4],
            Components::FloatOrNormalised,
        )?;
        if joints.len() != 4 * vertices || weights.len() != 4 * vertices {
            return Err(located(
                accessors.path,
                location.to_owned(),
                format!(
                    "JOINTS_{set} or WEIGHTS_{set} does not have one element per vertex ({vertices})"
                ),
            ));
        }
        for (vertex, list) in influences.iter_mut().enumerate() {
            for k in 4 * vertex..4 * vertex + 4 {
                if weights[k] != 0.0 {
                    list.push((joints[k], f64::from(weights[k])));
                }
            }
        }
    }
    if influences.iter().all(Vec::is_empty) {
        return Err(located(
            accessors.path,
            location.to_owned(),
            "is skinned but has no JOINTS_0/WEIGHTS_0",
        ));
    }
    let accessor = first_weights.unwrap_or(0);
    let renormalised = normalise_weights(&mut influences, accessors.path, location, accessor)?;
    Ok((influences, renormalised))
}

/// Scales every vertex's joint weights to sum to one, as players do (three.js, Blender's
/// importer): a file whose weights sum to 0.98 would otherwise place those vertices short of
/// where every viewer draws them. Returns how many vertices needed it (off by more than
/// 1e-6, above the rounding of normalised 8- and 16-bit weights); a vertex whose weights are
/// all zero or sum to no more than zero cannot be placed, and is an error naming it and the
/// WEIGHTS_0 accessor.
fn normalise_weights(
    influences: &mut [Influences],
    path: &Path,
    location: &str,
    accessor: usize,
) -> Result<usize> {
    let mut renormalised = 0;
    for (vertex, list) in influences.iter_mut().enumerate() {
        let sum: f64 = list.iter().map(|&(_, w)| w).sum();
        if sum.is_nan() || sum <= 0.0 || list.iter().any(|&(_, w)| w < 0.0) {
            return Err(located(
                path,
                location.to_owned(),
                format!(
                    "vertex {vertex} has joint weights summing to {sum} or a negative weight \
                     (WEIGHTS accessor {accessor}): a skinned vertex needs positive weights"
                ),
            ));
        }
        if (sum - 1.0).abs() > 1e-6 {
            renormalised += 1;
            list.iter_mut().for_each(|(_, w)| *w /= sum);
        }
    }
    Ok(renormalised)
}

fn check_influences(part: &Part, skin: &Skin, path: &Path, location: &str) -> Result<()> {
    let joints = skin.joints.len() as u32;
    for (vertex, list) in part.influences.iter().enumerate() {
        if let Some(&(slot, _)) = list.iter().find(|&&(slot, _)| slot >= joints) {
            return Err(located(
                path,
                location.to_owned(),
                format!("vertex {vertex} uses joint {slot}, but the skin has {joints} joints"),
            ));
        }
    }
    Ok(())
}

fn read_animation(
    animation: &gltf::Animation,
    accessors: &Accessors,
    path: &Path,
) -> Result<Animation> {
    let name = animation.name().map(str::to_owned);
    let label = match &name {
        Some(n) => format!("animation {} ({n})", animation.index()),
        None => format!("animation {}", animation.index()),
    };
    let channels = animation
        .channels()
        .enumerate()
        .map(|(k, channel)| {
            read_channel(&channel, accessors, path, &format!("{label}, channel {k}"))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(Animation { name, channels })
}

fn read_channel(
    channel: &gltf::animation::Channel,
    accessors: &Accessors,
    path: &Path,
    location: &str,
) -> Result<Channel> {
    let error = |message: String| located(path, location.to_owned(), message);
    let sampler = channel.sampler();
    let target = channel.target();
    let property = target.property();
    let (times, _) = accessors.floats(
        &sampler.input(),
        "animation input",
        &[Dimensions::Scalar],
        Components::Float,
    )?;
    let times: Vec<f64> = times.into_iter().map(f64::from).collect();
    if times.is_empty() {
        return Err(error("has no keys".into()));
    }
    if times.iter().any(|t| !t.is_finite()) {
        return Err(error("a key time is not finite".into()));
    }
    if let Some(k) = times.windows(2).position(|w| w[1] <= w[0]) {
        return Err(error(format!(
            "key times must increase, but key {} is {} after {}",
            k + 1,
            times[k + 1],
            times[k]
        )));
    }
    let dimensions = match property {
        Property::Translation | Property::Scale => Dimensions::Vec3,
        Property::Rotation => Dimensions::Vec4,
        Property::MorphTargetWeights => Dimensions::Scalar,
    };
    let (values, _) = accessors.floats(
        &sampler.output(),
        "animation output",
        &[dimensions],
        if property == Property::Translation || property == Property::Scale {
            Components::Float
        } else {
            Components::FloatOrNormalised
        },
    )?;
    if values.iter().any(|v| !v.is_finite()) {
        return Err(error("an output value is not finite".into()));
    }
    let interpolation = match sampler.interpolation() {
        gltf::animation::Interpolation::Step => Interpolation::Step,
        gltf::animation::Interpolation::Linear => Interpolation::Linear,
        gltf::animation::Interpolation::CubicSpline => Interpolation::CubicSpline,
    };
    let per_key = if interpolation == Interpolation::CubicSpline {
        3
    } else {
        1
    };
    let elements = values.len() / dimensions.multiplicity();
    let width = match property {
        Property::MorphTargetWeights => {
            if elements % (per_key * times.len()) != 0 || elements == 0 {
                return Err(error(format!(
                    "{elements} weights for {} keys is not a whole number per key",
                    times.len()
                )));
            }
            elements / (per_key * times.len())
        }
        _ => {
            if elements != per_key * times.len() {
                return Err(error(format!(
                    "{elements} output values for {} keys; {} were expected",
                    times.len(),
                    per_key * times.len()
                )));
            }
            dimensions.multiplicity()
        }
    };
    Ok(Channel {
        node: target.node().index(),
        property,
        keys: Keys {
            times,
            values: values.into_iter().map(f64::from).collect(),
            width,
            interpolation,
            rotation: property == Property::Rotation,
        },
    })
}
