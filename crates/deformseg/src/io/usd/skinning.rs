//! UsdSkel: a mesh skinned to a skeleton, posed at a time. Blender's USD export writes an
//! armature's meshes this way by default (and shape keys as blend shapes), as do Maya and
//! Houdini for characters.
//!
//! The skeleton's joint transforms at a time come from openusd's UsdSkel toolkit (its
//! `SkelAnimation` query and the skeleton's topology and bind pose). The blend shapes and
//! linear blend skinning are applied here, in float64, with every joint index and point
//! index checked: the toolkit's own skinning accumulates in float32 and panics on an index
//! out of range, where a malformed file should be an error that names the mesh.
//!
//! Per vertex v at time t (UsdSkel's linear blend skinning, row vectors):
//! p(v) = Σ_k w_k · (b(v) · G) · S_{j_k}(t), with b(v) the rest point plus the blend
//! shapes' offsets times their weights at t, G the `geomBindTransform`, and S_j(t) =
//! B_j⁻¹ · J_j(t) · W(t) joint j's skinning matrix (its world bind transform inverted, its
//! pose in the skeleton's space, the skeleton's local-to-world). The result is in world
//! space: a skinned mesh's own transform is not applied, as UsdSkel specifies.

use openusd::gf::Matrix4d;
use openusd::schemas::skel::{
    AnimMapper, BlendShape, SkelAnimQuery, SkelBindingAPI, Skeleton, SkeletonResolver,
    SkinningMethod, SkinningResolver,
};
use openusd::sdf;
use openusd::usd::{SchemaBase, Stage, TimeCode};

use super::failure::{Reading, fault};
use super::transform::{apply, local_to_world};

/// One mesh's skinning: what is fixed over time, read once.
pub struct Skinning {
    skeleton: sdf::Path,
    /// The skeleton's local-to-world matrix, when nothing above it moves.
    still_world: Option<Matrix4d>,
    resolver: SkeletonResolver,
    binding: SkinningResolver,
    animation: Option<SkelAnimQuery>,
    /// For each of the skeleton's joints, its index in the animation's joint order.
    animation_joints: Vec<Option<usize>>,
    /// Per vertex, its (joint, weight) influences, joints in the skeleton's order.
    influences: Vec<Vec<(usize, f64)>>,
    /// The blend shapes bound to the mesh, each with its index among the animation's.
    shapes: Vec<Shape>,
}

/// A blend shape: the offsets it adds to the points it names, scaled by its weight.
struct Shape {
    /// Its weight's index among the animation's blend shapes.
    weight: Option<usize>,
    /// (vertex, offset) pairs.
    offsets: Vec<(usize, [f64; 3])>,
}

impl Skinning {
    /// The skinning of the mesh at `mesh` with `vertices` points, if it is bound to a
    /// skeleton (SkelBindingAPI with a `skel:skeleton`, its own or inherited).
    pub fn of(stage: &Stage, mesh: &sdf::Path, vertices: usize) -> Reading<Option<Self>> {
        let Some(binding) = SkelBindingAPI::get(stage, mesh.clone())? else {
            return Ok(None);
        };
        let Some(skeleton_path) = binding.inherited_skeleton()? else {
            return Ok(None);
        };
        check_target(&skeleton_path, "skel:skeleton", mesh)?;
        let Some(skeleton) = Skeleton::get(stage, skeleton_path.clone())? else {
            return Err(fault(
                mesh.as_str(),
                format!(
                    "is bound to the skeleton {}, which is no Skeleton prim",
                    skeleton_path.as_str()
                ),
            ));
        };
        let resolver = SkeletonResolver::from_skeleton(&skeleton)?;
        let joints = resolver.joint_order().to_vec();
        if let Err(error) = resolver.topology().validate() {
            // Posing a child before its parent would compose it with the identity.
            return Err(fault(skeleton_path.as_str(), format!("joints: {error}")));
        }
        let binds = resolver.joint_world_bind_transforms().len();
        if binds != joints.len() {
            // openusd's skinning asserts the two agree (found by fuzzing).
            return Err(fault(
                skeleton_path.as_str(),
                format!(
                    "has {} joints but {binds} bindTransforms: UsdSkel needs one a joint",
                    joints.len()
                ),
            ));
        }
        let skinning = SkinningResolver::from_binding(&binding, &joints)?;
        let animation = match animation_source(stage, &skeleton_path, &binding)? {
            Some(path) => {
                check_target(&path, "skel:animationSource", mesh)?;
                SkelAnimQuery::new(stage, path)?
            }
            None => None,
        };
        let animation_joints = match &animation {
            Some(animation) => {
                let mapper = AnimMapper::new(animation.joint_order(), &joints);
                (0..joints.len()).map(|j| mapper.source_index(j)).collect()
            }
            None => vec![None; joints.len()],
        };
        let influences = influences(&binding, &skinning, &joints, vertices)?;
        let shapes = shapes(stage, &binding, animation.as_ref(), vertices)?;
        let still_world = if super::transform::sample_times(stage, &skeleton_path)?.is_empty() {
            Some(local_to_world(stage, &skeleton_path, 0.0)?)
        } else {
            None
        };
        Ok(Some(Self {
            still_world,
            skeleton: skeleton_path,
            resolver,
            binding: skinning,
            animation,
            animation_joints,
            influences,
            shapes,
        }))
    }

    /// Whether the mesh asks for dual-quaternion skinning, which is skinned linearly here.
    pub fn asks_dual_quaternion(&self) -> bool {
        self.binding.skinning_method() == SkinningMethod::DualQuaternion
    }

    /// The times at which the skeleton's animation or its place in the world is sampled.
    pub fn sample_times(&self, stage: &Stage) -> anyhow::Result<Vec<f64>> {
        let mut times = super::transform::sample_times(stage, &self.skeleton)?;
        if let Some(animation) = &self.animation {
            let prim = sdf::Path::new(animation.prim_path())?;
            for name in ["translations", "rotations", "scales", "blendShapeWeights"] {
                let attribute = stage.attribute(prim.append_property(name)?);
                times.extend(attribute.time_sample_times()?);
            }
        }
        Ok(times)
    }

    /// The mesh's world-space points at `time`, from its rest points `rest`.
    pub fn pose(
        &self,
        stage: &Stage,
        rest: &[[f64; 3]],
        time: f64,
    ) -> anyhow::Result<Vec<[f64; 3]>> {
        let skinning = self.skinning_matrices(stage, time)?;
        let mut points = rest.to_vec();
        self.add_blend_shapes(stage, time, &mut points)?;
        let bind = self.binding.geom_bind_transform();
        Ok(points
            .iter()
            .zip(&self.influences)
            .map(|(&point, influences)| {
                let bound = apply(&bind, point);
                let mut posed = [0.0; 3];
                for &(joint, weight) in influences {
                    let moved = apply(&skinning[joint], bound);
                    for axis in 0..3 {
                        posed[axis] += weight * moved[axis];
                    }
                }
                posed
            })
            .collect())
    }

    /// Each joint's skinning matrix at `time`, in the skeleton's joint order: joints the
    /// animation does not drive (or all, without one) keep their rest transforms.
    fn skinning_matrices(&self, stage: &Stage, time: f64) -> anyhow::Result<Vec<Matrix4d>> {
        let rest = self.resolver.rest_pose_local();
        let animated = match &self.animation {
            Some(animation) => {
                animation.compute_joint_local_transforms(stage, TimeCode::new(time))?
            }
            None => Vec::new(),
        };
        let local: Vec<Matrix4d> = (self.animation_joints.iter().enumerate())
            .map(|(joint, source)| {
                source
                    .and_then(|index| animated.get(index).copied())
                    .or_else(|| rest.get(joint).copied())
                    .unwrap_or(Matrix4d::IDENTITY)
            })
            .collect();
        let world = match self.still_world {
            Some(world) => world,
            None => local_to_world(stage, &self.skeleton, time)?,
        };
        Ok(self
            .resolver
            .compute_skinning_transforms_from_local(&local, world))
    }

    /// Adds the blend shapes' offsets at `time` to `points`.
    fn add_blend_shapes(
        &self,
        stage: &Stage,
        time: f64,
        points: &mut [[f64; 3]],
    ) -> anyhow::Result<()> {
        let (Some(animation), false) = (&self.animation, self.shapes.is_empty()) else {
            return Ok(());
        };
        let weights = animation.compute_blend_shape_weights(stage, TimeCode::new(time))?;
        for shape in &self.shapes {
            let Some(&weight) = shape.weight.and_then(|index| weights.get(index)) else {
                continue;
            };
            for &(vertex, offset) in &shape.offsets {
                for axis in 0..3 {
                    points[vertex][axis] += f64::from(weight) * offset[axis];
                }
            }
        }
        Ok(())
    }
}

/// Refuses a relationship target that is no prim path (found by fuzzing: openusd 0.6 takes
/// `</R } …>`, spaces and braces and all, and looking a prim up at it recursed without end,
/// aborting the process on a stack overflow).
fn check_target(target: &sdf::Path, relationship: &str, mesh: &sdf::Path) -> Reading<()> {
    match not_a_prim_path(target, relationship) {
        None => Ok(()),
        Some(message) => Err(fault(mesh.as_str(), message)),
    }
}

/// What to say of `target` (of `relationship`) when it is not an absolute path of prim
/// names.
fn not_a_prim_path(target: &sdf::Path, relationship: &str) -> Option<String> {
    let names = target.as_str().strip_prefix('/').unwrap_or("");
    if !names.is_empty() && names.split('/').all(sdf::Path::is_valid_identifier) {
        return None;
    }
    Some(format!(
        "{relationship} names {}, which is not a prim's path",
        crate::io::excerpt::quoted(target.as_str().as_bytes())
    ))
}

/// The animation that poses the skeleton at `skeleton`: its own `skel:animationSource`
/// (inherited from above it), where UsdSkel binds one and Blender writes it, else the mesh's.
fn animation_source(
    stage: &Stage,
    skeleton: &sdf::Path,
    mesh: &SkelBindingAPI,
) -> anyhow::Result<Option<sdf::Path>> {
    if let Some(on_skeleton) = SkelBindingAPI::get(stage, skeleton.clone())? {
        if let Some(path) = on_skeleton.inherited_animation_source()? {
            return Ok(Some(path));
        }
    }
    mesh.inherited_animation_source()
}

/// One vertex's (joint, weight) influences, joints in the skeleton's order.
type Influences = Vec<(usize, f64)>;

/// Each vertex's (joint, weight) influences in the skeleton's joint order, checked: as
/// many as the vertices need, every joint index within the mesh's joints.
fn influences(
    binding: &SkelBindingAPI,
    skinning: &SkinningResolver,
    joints: &[String],
    vertices: usize,
) -> Reading<Vec<Influences>> {
    let at = binding.path().as_str();
    let indices = binding.joint_indices()?;
    let weights = binding.joint_weights()?;
    let per_vertex = skinning.num_influences_per_component().max(1);
    let constant = skinning.is_rigidly_deformed();
    let needed = if constant {
        per_vertex
    } else {
        vertices * per_vertex
    };
    if indices.len() != needed || weights.len() != needed {
        return Err(fault(
            at,
            format!(
                "has {} joint indices and {} joint weights, but its {vertices} points with {per_vertex} \
             influences each need {needed} of both",
                indices.len(),
                weights.len()
            ),
        ));
    }
    // The mesh's joint numbers name `skel:joints` when it is authored, else the skeleton's.
    let subset = binding.joint_subset()?;
    let mesh_joints: Vec<Option<usize>> = if subset.is_empty() {
        (0..joints.len()).map(Some).collect()
    } else {
        let mapper = AnimMapper::new(joints, &subset);
        (0..subset.len()).map(|j| mapper.source_index(j)).collect()
    };
    let mut out = Vec::with_capacity(vertices);
    for vertex in 0..vertices {
        let first = if constant { 0 } else { vertex * per_vertex };
        let mut influences = Vec::with_capacity(per_vertex);
        for slot in first..first + per_vertex {
            let weight = f64::from(weights[slot]);
            if weight == 0.0 {
                continue;
            }
            let index = indices[slot];
            let Some(&Some(joint)) = usize::try_from(index).ok().and_then(|i| mesh_joints.get(i))
            else {
                return Err(fault(
                    at,
                    format!(
                        "point {vertex}: joint index {index} (entry {slot} of \
                     primvars:skel:jointIndices) names no joint of its skeleton's {}",
                        mesh_joints.len()
                    ),
                ));
            };
            influences.push((joint, weight));
        }
        out.push(influences);
    }
    Ok(out)
}

/// The blend shapes bound to the mesh (`skel:blendShapes`, each a target of
/// `skel:blendShapeTargets`), with their offsets checked against the mesh's points.
fn shapes(
    stage: &Stage,
    binding: &SkelBindingAPI,
    animation: Option<&SkelAnimQuery>,
    vertices: usize,
) -> Reading<Vec<Shape>> {
    let at = binding.path().as_str();
    let names = binding.blend_shapes()?;
    if names.is_empty() {
        return Ok(Vec::new());
    }
    let targets = binding.blend_shape_targets()?;
    let order = animation.map_or(&[][..], SkelAnimQuery::blend_shape_order);
    let mut out = Vec::with_capacity(names.len());
    for (name, target) in names.iter().zip(&targets) {
        if let Some(message) = not_a_prim_path(target, "skel:blendShapeTargets") {
            return Err(fault(at, message));
        }
        let Some(shape) = BlendShape::get(stage, target.clone())? else {
            return Err(fault(
                at,
                format!(
                    "names the blend shape {}, which is no BlendShape prim",
                    target.as_str()
                ),
            ));
        };
        let offsets = shape.offsets()?;
        let indices = shape.point_indices()?;
        let points: Vec<Option<usize>> = if indices.is_empty() {
            (0..offsets.len()).map(Some).collect()
        } else {
            indices.iter().map(|&i| usize::try_from(i).ok()).collect()
        };
        if points.len() != offsets.len() {
            return Err(fault(
                at,
                format!(
                    "blend shape {}: {} offsets for {} point indices",
                    target.as_str(),
                    offsets.len(),
                    points.len()
                ),
            ));
        }
        let mut pairs = Vec::with_capacity(offsets.len());
        for (slot, (point, offset)) in points.iter().zip(&offsets).enumerate() {
            match point {
                Some(vertex) if *vertex < vertices => pairs.push((
                    *vertex,
                    [
                        f64::from(offset.x),
                        f64::from(offset.y),
                        f64::from(offset.z),
                    ],
                )),
                _ => {
                    return Err(fault(
                        at,
                        format!(
                            "blend shape {}: offset {slot} is for a point the mesh's {vertices} \
                         points do not have",
                            target.as_str()
                        ),
                    ));
                }
            }
        }
        out.push(Shape {
            weight: order.iter().position(|n| n == name),
            offsets: pairs,
        });
    }
    Ok(out)
}
