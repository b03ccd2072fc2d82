//! USD (`.usd`, `.usda`, `.usdc`, `.usdz`), the scene format of Pixar's pipeline, Houdini's
//! Solaris, NVIDIA Omniverse and Apple's AR tools, which Blender, Maya and Cinema 4D export.
//!
//! The stage is opened and composed (sublayers, references, payloads, variants, instancing)
//! by [openusd](https://crates.io/crates/openusd), a Rust implementation of USD; the layers:
//! [`scene`], the polygon meshes read and their triangles; [`transform`], the prims'
//! transforms; [`skinning`], meshes posed by UsdSkel.
//!
//! Every Mesh prim of purpose `default` or `render` (guides and proxies are left out, with
//! a notice, as renderers leave them out) is read and joined with the others in the stage's
//! order, instances in place, in world space: each point times its prim's transforms up
//! the hierarchy, at the frame's time. A mesh bound to a skeleton (UsdSkel, what Blender
//! writes for an armature by default, its shape keys as blend shapes) is posed by its
//! skeleton's animation. [`UsdOptions::objects`] (`--object`) reads only the meshes at or
//! under the prims it names, whatever their purpose or visibility; without it, a mesh
//! `invisible` at every frame is left out, with a notice. Polygons are fanned from their
//! first corner (corners reversed in a `leftHanded` mesh); a subdivision surface is read by
//! its cage, and holes give no triangles. The faces must not change over time.
//!
//! A frame is a time code: every one from the stage's `startTimeCode` to its `endTimeCode`,
//! one apart, as a player steps through them; a stage without that range has a frame at
//! each time at which something read is sampled (one frame when nothing is). The frame rate
//! is `timeCodesPerSecond` (USD's fallback: 24).
//!
//! A USD stage is not read a frame at a time: openusd's stage cannot leave the thread that
//! opened it, so every frame is computed when the file is opened and kept, float32 (float64
//! for `point3d[]` points). What that would take is checked against the machine's memory
//! budget first, and a capture too long for it is refused with what to export instead.
//! A layer is read only from a regular file (a FIFO or a device named by a reference would
//! never end), and every layer read is listed among the input's files.
//!
//! There is no `read(impl Read)` here, as other readers have: a stage's layers name one
//! another by paths relative to the file, so a stage is opened from its path.

pub mod failure;
pub mod scene;
pub mod skinning;
pub mod transform;
pub mod writer;

use std::borrow::Cow;
use std::cell::RefCell;
use std::io;
use std::path::{Path, PathBuf};
use std::rc::Rc;

use openusd::ar::{self, Asset, ResolvedPath, Resolver};
use openusd::usd::{Stage, TimeCode};

use crate::error::{Error, Result};
use crate::io::object_path::first_ten;
use crate::mesh::{JoinedMesh, Topology};
use crate::sequence::FrameSource;
use failure::{Failure, Reading, fault};
use scene::{Found, StageMesh};

/// Which meshes of a stage to read.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct UsdOptions {
    /// Read only the meshes at or under these prims, whatever their purpose or visibility:
    /// each a path from the top (`/root/Ball`) or a prim's name (`Ball`), as
    /// [`crate::io::object_path::selects`] matches them. Empty: every mesh of purpose
    /// default or render that is visible at some frame.
    pub objects: Vec<String>,
}

/// A USD stage's meshes, every frame computed: a [`FrameSource`].
pub struct UsdSequence {
    path: PathBuf,
    topology: Topology,
    /// M frames × V vertices × 3, frame-major.
    coordinates: Coordinates,
    frame_rate: f64,
    times: Vec<f64>,
    meshes: Vec<JoinedMesh>,
    layers: Vec<PathBuf>,
    notices: Vec<String>,
}

/// Every frame's coordinates, in the points' own precision.
enum Coordinates {
    Single(Vec<f32>),
    Double(Vec<f64>),
}

impl std::fmt::Debug for UsdSequence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("UsdSequence")
            .field("path", &self.path)
            .field("frames", &self.times.len())
            .field("vertices", &self.topology.vertex_count)
            .finish_non_exhaustive()
    }
}

impl UsdSequence {
    /// Frames per second: the stage's `timeCodesPerSecond`.
    pub fn frame_rate(&self) -> f64 {
        self.frame_rate
    }

    /// The time code of each frame.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Which vertices and triangles came from which mesh, by prim path.
    pub fn meshes(&self) -> Vec<JoinedMesh> {
        self.meshes.clone()
    }

    /// Every layer file the stage was composed from, the opened one first.
    pub fn layers(&self) -> &[PathBuf] {
        &self.layers
    }

    /// Things the user should know about how the stage was read.
    pub fn notices(&self) -> &[String] {
        &self.notices
    }

    /// Whether the points were float64.
    pub fn is_double(&self) -> bool {
        matches!(self.coordinates, Coordinates::Double(_))
    }
}

impl FrameSource for UsdSequence {
    fn frame_count(&self) -> usize {
        self.times.len()
    }

    fn topology(&self) -> &Topology {
        &self.topology
    }

    fn frame(&self, index: usize) -> Result<Cow<'_, [[f64; 3]]>> {
        let width = self.topology.vertex_count * 3;
        let range = index * width..(index + 1) * width;
        let frame = match &self.coordinates {
            Coordinates::Single(values) => (values[range].chunks_exact(3))
                .map(|p| [p[0], p[1], p[2]].map(f64::from))
                .collect(),
            Coordinates::Double(values) => (values[range].chunks_exact(3))
                .map(|p| [p[0], p[1], p[2]])
                .collect(),
        };
        Ok(Cow::Owned(frame))
    }

    fn frame_name(&self, index: usize) -> Option<String> {
        Some(format!("time {}", self.times[index]))
    }
}

/// Opens the USD stage at `path` and computes every frame of its meshes.
pub fn open(path: &Path, options: &UsdOptions) -> Result<UsdSequence> {
    let usd_error = |location: &str, message: String| Error::Usd {
        path: path.to_path_buf(),
        location: location.to_owned(),
        message,
    };
    // openusd is young: a malformed file it does not foresee should be an error, not an abort.
    let read = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| read(path, options)));
    match read {
        Ok(Ok(sequence)) => Ok(sequence),
        Ok(Err(Failure::Error(error))) => Err(error),
        Ok(Err(Failure::Reader(error))) => Err(usd_error("the stage", format!("{error:#}"))),
        Ok(Err(Failure::Fault { location, message })) => Err(usd_error(&location, message)),
        Err(panic) => {
            let reason = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| (*s).to_owned()))
                .unwrap_or_default();
            Err(usd_error(
                "the stage",
                format!("the USD reader failed on it ({reason}); is the file whole?"),
            ))
        }
    }
}

/// The stage's frames.
fn read(path: &Path, options: &UsdOptions) -> Reading<UsdSequence> {
    let opened = Rc::new(RefCell::new(Vec::new()));
    let resolver = RegularFiles {
        inner: ar::DefaultResolver::new(),
        opened: Rc::clone(&opened),
    };
    let name = path.to_string_lossy();
    let stage = Stage::builder().resolver(resolver).open(&name)?;
    check_prim_names(&stage)?;
    // A reference or payload that could not be read leaves its prims empty, which is worth
    // saying whatever else goes wrong.
    let unread = || {
        let errors: Vec<String> = (stage.composition_errors().iter())
            .map(|e| e.to_string())
            .collect();
        (!errors.is_empty()).then(|| {
            format!(
                "{} composition error(s), prims left empty: {}",
                errors.len(),
                first_ten(errors.into_iter())
            )
        })
    };
    let noting_unread = |failure: Failure| match (failure, unread()) {
        (Failure::Fault { location, message }, Some(unread)) => {
            fault(location, format!("{message} ({unread})"))
        }
        (failure, _) => failure,
    };
    let Found {
        meshes,
        mut notices,
    } = scene::find_meshes(&stage, &options.objects).map_err(noting_unread)?;
    let times = frame_times(&stage, &meshes, path)?;
    let meshes = shown(&stage, meshes, &times, options, &mut notices)?;
    check_memory(&meshes, times.len(), path)?;
    let coordinates = coordinates(&stage, &meshes, &times)?;
    let joined = JoinedMesh::one_after_another(
        meshes
            .iter()
            .map(|m| (m.path.as_str().to_owned(), m.vertices, m.triangles.len())),
    );
    let topology = joined_topology(&meshes);
    notices.extend(unread());
    let mut layers = vec![path.to_path_buf()];
    for layer in opened.borrow().iter() {
        if !layers.iter().any(|known| same_file(known, layer)) {
            layers.push(layer.clone());
        }
    }
    Ok(UsdSequence {
        path: path.to_path_buf(),
        topology,
        coordinates,
        frame_rate: stage.time_codes_per_second(),
        times,
        meshes: joined,
        layers,
        notices,
    })
}

/// Refuses a layer that names a prim with what is no identifier (`def Xform "W[( (1, 0"`):
/// openusd 0.6 parses such a name, then recurses without end composing it, aborting the
/// process on a stack overflow (found by fuzzing). Every layer the stage has loaded is
/// checked, before anything is composed.
fn check_prim_names(stage: &Stage) -> Reading<()> {
    for identifier in stage.layer_identifiers() {
        let Some(layer) = stage.layer(&identifier) else {
            continue;
        };
        let data = layer.data();
        for spec in data.spec_paths() {
            let prim = spec.prim_path();
            let names = prim.as_str().trim_start_matches('/');
            // A variant's specs sit under `Name{set=choice}`: the name is before the brace.
            let mut named: Vec<String> = (names.split('/').filter(|n| !n.is_empty()))
                .map(|n| n.split('{').next().unwrap_or(n).to_owned())
                .filter(|n| !n.is_empty())
                .collect();
            // A child named "" has its parent's path, so only the list of children shows it
            // (and openusd's traversal then visits the parent again without end).
            if let Ok(Some(children)) = data.try_field(&spec, "primChildren") {
                if let openusd::sdf::Value::TokenVec(children) = children.as_ref() {
                    named.extend(children.iter().map(|c| c.as_str().to_owned()));
                }
            }
            let bad = named
                .iter()
                .find(|n| !openusd::sdf::Path::is_valid_identifier(n));
            if let Some(bad) = bad {
                return Err(fault(
                    "the stage",
                    format!(
                        "layer {identifier} names a prim {}, which is no identifier (letters, \
                         digits and _, not starting with a digit)",
                        crate::io::excerpt::quoted(bad.as_bytes())
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Whether `a` and `b` name one file.
fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => a == b,
    }
}

/// The frames' time codes: the stage's range, one apart, where it is authored; else every
/// time at which something read is sampled; one frame when nothing is.
fn frame_times(stage: &Stage, meshes: &[StageMesh], path: &Path) -> Reading<Vec<f64>> {
    let (start, end) = (stage.start_time_code(), stage.end_time_code());
    if stage.has_authored_time_code_range() && end >= start {
        let count = ((end - start).floor() as usize).saturating_add(1);
        // A range of a billion time codes is refused before its times are listed.
        check_memory(meshes, count, path)?;
        return Ok((0..count).map(|k| start + k as f64).collect());
    }
    let mut times = Vec::new();
    for mesh in meshes {
        times.extend(scene::sample_times(stage, mesh)?);
    }
    times.retain(|t| t.is_finite());
    times.sort_by(f64::total_cmp);
    times.dedup();
    if times.is_empty() {
        times.push(TimeCode::EARLIEST.value());
    }
    Ok(times)
}

/// The meshes to read once visibility is known: without `--object`, a mesh invisible at
/// every frame is left out; one invisible at some frames only is read at every frame.
fn shown(
    stage: &Stage,
    meshes: Vec<StageMesh>,
    times: &[f64],
    options: &UsdOptions,
    notices: &mut Vec<String>,
) -> Reading<Vec<StageMesh>> {
    let (mut kept, mut hidden, mut sometimes) = (Vec::new(), Vec::new(), Vec::new());
    for mesh in meshes {
        let hidden_frames = scene::hidden_frames(stage, &mesh.path, times)?;
        let name = mesh.path.as_str().to_owned();
        if hidden_frames == times.len() && options.objects.is_empty() {
            hidden.push(name);
            continue;
        }
        if hidden_frames > 0 && hidden_frames < times.len() {
            sometimes.push(name);
        }
        kept.push(mesh);
    }
    if kept.is_empty() {
        return Err(fault(
            "the stage",
            format!(
                "holds no mesh that is visible: every one is invisible at every frame ({}); \
                 --object NAME reads a mesh visible or not",
                first_ten(hidden.into_iter())
            ),
        ));
    }
    if !hidden.is_empty() {
        notices.push(format!(
            "{} mesh(es) invisible at every frame left out: {} (--object NAME reads one)",
            hidden.len(),
            first_ten(hidden.into_iter())
        ));
    }
    if !sometimes.is_empty() {
        notices.push(format!(
            "{} mesh(es) invisible at some frames only, read at every frame, since the \
             connectivity must stay the same: {}",
            sometimes.len(),
            first_ten(sometimes.into_iter())
        ));
    }
    Ok(kept)
}

/// Refuses, before any frame is computed, a stage whose frames would not fit the memory
/// budget.
fn check_memory(meshes: &[StageMesh], frames: usize, path: &Path) -> Result<()> {
    let vertices: usize = meshes.iter().map(|m| m.vertices).sum();
    let width = if meshes.iter().any(|m| m.double) {
        8
    } else {
        4
    };
    crate::params::check_within(
        crate::params::default_memory_budget(),
        format!(
            "{}: {frames} frames × {vertices} vertices of a USD stage, which is read whole",
            path.display()
        ),
        (frames as u128) * (vertices as u128) * 3 * width,
        "export the animation as Alembic (.abc) or a point cache (.pc2 with its rest \
         mesh as OBJ for --topology), which deformseg reads a frame at a time",
    )
}

/// Every frame's world-space points, mesh after mesh.
fn coordinates(stage: &Stage, meshes: &[StageMesh], times: &[f64]) -> Reading<Coordinates> {
    let vertices: usize = meshes.iter().map(|m| m.vertices).sum();
    let double = meshes.iter().any(|m| m.double);
    let total = times.len() * vertices * 3;
    let mut coordinates = if double {
        Coordinates::Double(Vec::with_capacity(total))
    } else {
        Coordinates::Single(Vec::with_capacity(total))
    };
    for &time in times {
        for mesh in meshes {
            let points = world_points(stage, mesh, time)?;
            let coordinates_of = points.iter().flatten();
            match &mut coordinates {
                Coordinates::Single(values) => values.extend(coordinates_of.map(|&c| c as f32)),
                Coordinates::Double(values) => values.extend(coordinates_of),
            }
        }
    }
    Ok(coordinates)
}

/// The mesh's points at `time` in world space, checked: as many as its first sample had,
/// every coordinate finite.
fn world_points(stage: &Stage, mesh: &StageMesh, time: f64) -> Reading<Vec<[f64; 3]>> {
    let location = || format!("{}.points, time {time}", mesh.path.as_str());
    let local = match &mesh.still_points {
        Some(points) => Cow::Borrowed(points),
        None => {
            let attribute = stage.attribute(mesh.path.append_property("points")?);
            let value = attribute.get_at::<openusd::sdf::Value>(TimeCode::new(time))?;
            match scene::points_value(&value) {
                Some((points, _)) => Cow::Owned(points),
                None => return Err(fault(location(), "has no points")),
            }
        }
    };
    if local.len() != mesh.vertices {
        return Err(fault(
            location(),
            format!(
                "has {} points, but its first sample {}: deformseg needs one connectivity for \
                 every frame",
                local.len(),
                mesh.vertices
            ),
        ));
    }
    let world = match &mesh.skinning {
        Some(skinning) => skinning.pose(stage, &local, time)?,
        None => {
            let matrix = match mesh.still_matrix {
                Some(matrix) => matrix,
                None => transform::local_to_world(stage, &mesh.path, time)?,
            };
            local
                .iter()
                .map(|&p| transform::apply(&matrix, p))
                .collect()
        }
    };
    if let Some(vertex) = world.iter().position(|p| p.iter().any(|c| !c.is_finite())) {
        return Err(fault(
            location(),
            format!("point {vertex} is not finite in world space"),
        ));
    }
    Ok(world)
}

/// The meshes' triangles joined, each mesh's numbered after the ones before it.
fn joined_topology(meshes: &[StageMesh]) -> Topology {
    let mut triangles = Vec::new();
    let mut first = 0u32;
    for mesh in meshes {
        triangles.extend(
            mesh.triangles
                .iter()
                .map(|t| [t[0] + first, t[1] + first, t[2] + first]),
        );
        first += mesh.vertices as u32;
    }
    Topology {
        vertex_count: first as usize,
        triangles,
    }
}

/// openusd's default resolver, opening only regular files and remembering each one.
struct RegularFiles {
    inner: ar::DefaultResolver,
    opened: Rc<RefCell<Vec<PathBuf>>>,
}

impl Resolver for RegularFiles {
    fn create_identifier(&self, asset_path: &str, anchor: Option<&ResolvedPath>) -> String {
        self.inner.create_identifier(asset_path, anchor)
    }

    fn resolve(&self, asset_path: &str) -> Option<ResolvedPath> {
        self.inner.resolve(asset_path)
    }

    fn resolve_for_new_asset(&self, asset_path: &str) -> Option<ResolvedPath> {
        self.inner.resolve_for_new_asset(asset_path)
    }

    fn identity(&self) -> String {
        self.inner.identity()
    }

    fn open_asset(&self, resolved_path: &ResolvedPath) -> io::Result<Box<dyn Asset>> {
        let text = resolved_path.to_str().unwrap_or_default();
        // A path inside a .usdz package (`scene.usdz[inner.usdc]`) names the package file.
        let file = text.split_once('[').map_or(text, |(package, _)| package);
        if !std::fs::metadata(file)?.is_file() {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!(
                    "{file} is not a regular file (a FIFO, socket or device), so it is not read"
                ),
            ));
        }
        self.opened.borrow_mut().push(PathBuf::from(file));
        self.inner.open_asset(resolved_path)
    }
}
