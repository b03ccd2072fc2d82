//! Alembic (`.abc`), the cache format of film and game pipelines: Blender, Maya, Houdini,
//! Cinema 4D and Marvelous Designer write their baked animation and simulations as Alembic.
//!
//! Only Ogawa archives are read (what Alembic has written since 1.5, in 2013); the older
//! HDF5 layout is refused by name. The layers, one module each: [`ogawa`], the container;
//! [`archive`], Alembic's objects, properties and samples on it; [`scene`], the polygon
//! meshes and the transforms above them; [`transform`], the transforms' matrices.
//!
//! Every polygon mesh (and subdivision surface, by its cage) is read and joined with the
//! others in the archive's order (an instance as its source, in its place), in world space:
//! each point times its object's transforms up the hierarchy, at the same sample. [`AlembicOptions::objects`] (`--object`) reads only
//! the meshes at or under the objects it names, and without it a mesh hidden at every sample
//! is left out ([`scene`] says how visibility is read); [`Cache::meshes`] says which vertices
//! and triangles came from which mesh. A frame is a time sample. Every animated property
//! (points or transforms) must have the same samples at the same times; a mesh or transform
//! with one sample holds still. Frame k is one positioned read per animated mesh and per
//! animated transform above one (points and flags that never change are read once, when
//! the archive is opened), so an archive of any length is never held in memory.
//! Coordinates are as stored (Alembic is Y-up; Blender's exporter turns its Z-up scene so),
//! float32 widened or float64.
//!
//! Hand-written: the crate of that name is a placeholder and the Alembic library is C++
//! with Imath and HDF5 behind it; Ogawa is a small format, documented by its authors, and
//! the layer above it is read here as Alembic 1.8 writes it.

pub mod archive;
pub mod ogawa;
pub mod retriangulation;
pub mod scene;
pub mod transform;

use std::borrow::Cow;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::io::byte_source::{ByteSource, FileBytes, collect};
use crate::io::object_path::first_ten;
use crate::mesh::{JoinedMesh, Topology};
use crate::sequence::FrameSource;
use archive::{Archive, Property, TimeSampling};
use ogawa::Container;
use scene::Scene;
use transform::Matrix;

pub use ogawa::MAGIC;

/// An Alembic archive's meshes: a [`FrameSource`] reading each frame's points when asked.
pub struct Cache<B> {
    archive: Archive<B>,
    scene: Scene,
    path: PathBuf,
    frames: usize,
    frame_rate: Option<f64>,
    topology: Topology,
    notices: Vec<String>,
    /// Each mesh's world matrix, where no transform above it moves (read once, not a frame).
    fixed_matrices: Vec<Option<Matrix>>,
    /// Each mesh's points in its own space, where they hold one value for every sample (a
    /// rigid piece that only its transform moves): read once, at most a frame's points.
    constant_points: Vec<Option<Vec<[f64; 3]>>>,
    /// Which samples are frames.
    frame_samples: FrameSamples,
}

/// Which samples are frames: frame k is sample `k · stride + phase`. Every sample (1 and
/// 0), unless the archive holds sub-frames for motion blur: then `stride` samples a frame,
/// the one on the frame `phase` of them in.
#[derive(Debug, Clone, Copy)]
struct FrameSamples {
    stride: usize,
    phase: usize,
}

impl FrameSamples {
    const EVERY: Self = Self {
        stride: 1,
        phase: 0,
    };

    fn of(sampling: &TimeSampling) -> Self {
        match sampling.frame_phase() {
            Some(phase) => Self {
                stride: sampling.times.len(),
                phase,
            },
            None => Self::EVERY,
        }
    }

    /// The frames among `samples` samples.
    fn frames(self, samples: usize) -> usize {
        samples.saturating_sub(self.phase).div_ceil(self.stride)
    }

    /// The sample that is frame `frame`.
    fn sample(self, frame: usize) -> usize {
        frame * self.stride + self.phase
    }
}

impl<B> std::fmt::Debug for Cache<B> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Cache")
            .field("path", &self.path)
            .field("frames", &self.frames)
            .field("vertices", &self.topology.vertex_count)
            .finish_non_exhaustive()
    }
}

/// Which of an archive's meshes to read.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct AlembicOptions {
    /// Read only the meshes at or under these objects, hidden or not: each a path from the
    /// top (`/Sheet`) or an object's name (`Grid`), as [`crate::io::object_path::selects`]
    /// matches them. Empty: every mesh that is shown at some sample.
    pub objects: Vec<String>,
}

/// Reads an Alembic archive from any reader (collected into memory).
pub fn read(reader: impl std::io::Read, options: &AlembicOptions) -> Result<Cache<Vec<u8>>> {
    let path = Path::new("<alembic>");
    parse(collect(reader, path)?, path, options)
}

/// Opens an Alembic archive; frames are read from the file when asked for.
pub fn open(path: &Path, options: &AlembicOptions) -> Result<Cache<FileBytes>> {
    parse(FileBytes::open(path)?, path, options)
}

/// Reads the objects, faces and sampling of the archive in `bytes` (the file `path`).
pub fn parse<B: ByteSource>(bytes: B, path: &Path, options: &AlembicOptions) -> Result<Cache<B>> {
    let archive = Archive::new(Container::open(bytes, path)?)?;
    let mut scene = scene::read_scene(&archive, &options.objects)?;
    if scene.meshes.is_empty() {
        return Err(scene::no_mesh_error(path, &scene));
    }
    let (samples, sampling) = sampling(&archive, &scene)?;
    let frame_samples = sampling
        .as_ref()
        .map_or(FrameSamples::EVERY, FrameSamples::of);
    let frames = frame_samples.frames(samples);
    if frames == 0 {
        return Err(archive.container.error(
            "the time samplings",
            format!("hold {samples} samples, none of them on a frame"),
        ));
    }
    let topology = Topology {
        vertex_count: scene.meshes.iter().map(|mesh| mesh.vertices).sum(),
        // The scene needs its triangles no more: they are moved, not copied.
        triangles: std::mem::take(&mut scene.triangles),
    };
    let mut notices = Vec::new();
    if scene.meshes.len() > 1 {
        notices.push(joined_notice(&scene));
    }
    notices.extend(visibility_notices(&scene));
    notices.extend(retriangulated_notice(&scene));
    notices.extend(instances_notice(&scene));
    if frame_samples.stride > 1
        && let Some(sampling) = &sampling
    {
        notices.push(sub_frames_notice(sampling));
    }
    if scene.degenerate_polygons > 0 {
        notices.push(format!(
            "{} polygons of fewer than three corners have no triangle and were left out",
            scene.degenerate_polygons
        ));
    }
    let fixed_matrices = (0..scene.meshes.len())
        .map(|mesh| {
            let still = !scene.moves(mesh);
            still
                .then(|| scene.world_matrix(&archive, mesh, 0))
                .transpose()
        })
        .collect::<Result<_>>()?;
    let constant_points = (0..scene.meshes.len())
        .map(|mesh| {
            let still = !scene.meshes[mesh].points.header.is_animated();
            still
                .then(|| local_points(&archive, &scene, mesh, 0))
                .transpose()
        })
        .collect::<Result<_>>()?;
    Ok(Cache {
        fixed_matrices,
        constant_points,
        frame_rate: sampling.and_then(|s| s.frame_rate()),
        frame_samples,
        archive,
        scene,
        path: path.to_path_buf(),
        frames,
        topology,
        notices,
    })
}

/// "3 meshes joined, in the archive's order: /A, /B, /C", naming at most ten (a fractured
/// simulation joins hundreds).
fn joined_notice(scene: &Scene) -> String {
    let paths = scene.meshes.iter().map(|mesh| mesh.path.clone());
    format!(
        "{} meshes joined, in the archive's order: {}",
        scene.meshes.len(),
        first_ten(paths)
    )
}

/// What the user should know of the meshes left out as hidden, and of those read though
/// hidden at some or every sample.
fn visibility_notices(scene: &Scene) -> Vec<String> {
    let listed = |paths: &[String]| first_ten(paths.iter().cloned());
    let count = |paths: &[String]| meshes_counted(paths.len());
    let mut notices = Vec::new();
    if !scene.hidden.is_empty() {
        notices.push(format!(
            "{} hidden at every sample left out: {}; --object NAME reads a mesh hidden or \
             not",
            count(&scene.hidden),
            listed(&scene.hidden)
        ));
    }
    if !scene.sometimes_hidden.is_empty() {
        notices.push(format!(
            "{} hidden at some samples only (animated visibility) read at every frame, since \
             the connectivity must not change: {}; to leave such a mesh out, name the others \
             with --object NAME",
            count(&scene.sometimes_hidden),
            listed(&scene.sometimes_hidden)
        ));
    }
    if !scene.hidden_selected.is_empty() {
        notices.push(format!(
            "{} hidden at every sample read, as --object NAME names them: {}",
            count(&scene.hidden_selected),
            listed(&scene.hidden_selected)
        ));
    }
    notices
}

/// What the user should know of the instances read, if the archive has any: how many
/// were read as their sources, and which were not followed.
fn instances_notice(scene: &Scene) -> Option<String> {
    if scene.instances == 0 {
        return None;
    }
    let (objects, sources) = match scene.instances {
        1 => ("object", "its source"),
        _ => ("objects", "their sources"),
    };
    let mut notice = format!(
        "{} instanced {objects} (Alembic instancing) read as {sources}, each under its own \
         transforms",
        scene.instances
    );
    if !scene.nested_instances.is_empty() {
        notice += &format!(
            "; {} inside an instance's source not followed again: {}",
            scene.nested_instances.len(),
            first_ten(scene.nested_instances.iter().cloned())
        );
    }
    Some(notice)
}

/// "1 mesh", "3 meshes".
fn meshes_counted(count: usize) -> String {
    match count {
        1 => "1 mesh".to_owned(),
        n => format!("{n} meshes"),
    }
}

/// The notice of the meshes an exporter triangulated anew at later samples, if any.
fn retriangulated_notice(scene: &Scene) -> Option<String> {
    let meshes = &scene.retriangulated;
    if meshes.is_empty() {
        return None;
    }
    Some(format!(
        "{} triangulated anew at later samples, over the same polygons (an exporter that \
         picks each quad's diagonal by the frame's shape, as Blender's Triangulate option \
         does): read with sample 0's triangles at every frame: {}",
        meshes_counted(meshes.len()),
        first_ten(meshes.iter().cloned())
    ))
}

/// Mesh `mesh`'s points at sample `index`, in its own space (float32 widened).
fn local_points<B: ByteSource>(
    archive: &Archive<B>,
    scene: &Scene,
    mesh: usize,
    index: u32,
) -> Result<Vec<[f64; 3]>> {
    let entry = &scene.meshes[mesh];
    let points = &entry.points;
    let width = points.header.pod_bytes().expect("a float type") as usize;
    let expected = (entry.vertices * 3 * width) as u64;
    let bytes = archive.sample_of_length(points, index, expected)?;
    if bytes.len() as u64 != expected {
        return Err(archive.container.error(
            &format!("{}, sample {index}", points.location),
            format!(
                "holds {} points; sample 0 holds {}: deformseg needs one vertex count for \
                 every frame",
                bytes.len() / (3 * width),
                entry.vertices
            ),
        ));
    }
    let coordinate = |b: &[u8]| {
        if width == 4 {
            f64::from(f32::from_le_bytes(b.try_into().expect("4 bytes")))
        } else {
            f64::from_le_bytes(b.try_into().expect("8 bytes"))
        }
    };
    Ok(bytes
        .chunks_exact(3 * width)
        .map(|point| {
            let mut axes = point.chunks_exact(width).map(coordinate);
            [0; 3].map(|_| axes.next().expect("three coordinates"))
        })
        .collect())
}

/// Every property a frame reads: the meshes' points and the numbers and flags of the
/// transforms above them (not those of a camera or of meshes left out, whose sampling may
/// differ without harm).
fn frame_properties(scene: &Scene) -> impl Iterator<Item = &Property> {
    let points = scene.meshes.iter().map(|mesh| &mesh.points);
    let transforms = scene
        .transforms_above_meshes()
        .into_iter()
        .map(|index| &scene.transforms[index])
        .flat_map(|t| t.values.iter().chain(t.inherits.iter()));
    points.chain(transforms)
}

/// The frame count and the animated properties' time sampling: every animated property must
/// have the same number of samples at the same times.
fn sampling<B: ByteSource>(
    archive: &Archive<B>,
    scene: &Scene,
) -> Result<(usize, Option<TimeSampling>)> {
    let mut animated = frame_properties(scene).filter(|p| p.header.is_animated());
    let Some(first) = animated.next() else {
        return Ok(still_sampling(archive, scene));
    };
    let times = |p: &Property| archive.time_samplings[p.header.time_sampling as usize].clone();
    let reference = times(first);
    for other in animated {
        if other.header.samples != first.header.samples || times(other) != reference {
            return Err(Error::Alembic {
                path: archive.container.path().to_path_buf(),
                location: other.location.clone(),
                message: format!(
                    "has {} samples{}, but {} has {}{}: deformseg reads archives whose \
                     animated meshes and transforms are sampled at the same times (export \
                     them together, at one frame rate)",
                    other.header.samples,
                    describe_rate(&times(other)),
                    first.location,
                    first.header.samples,
                    describe_rate(&reference)
                ),
            });
        }
    }
    Ok((first.header.samples.max(1) as usize, Some(reference)))
}

/// The frames of meshes that hold still (a prop, or every mesh of an archive where nothing
/// moves): as many as the archive is long, by the time sampling of the most samples the
/// writer recorded (what the meshes that move, read or not, are sampled by), or as its
/// longest property, when no sampling holds more; the frames are alike.
fn still_sampling<B: ByteSource>(
    archive: &Archive<B>,
    scene: &Scene,
) -> (usize, Option<TimeSampling>) {
    let longest = frame_properties(scene).map(|p| p.header.samples).max();
    let longest = longest.unwrap_or(1).max(1);
    // Index 0 is the implicit sampling, which no writer records a count for.
    let recorded = (1..archive.time_samplings.len())
        .filter_map(|index| Some((index, *archive.most_samples.get(index)?)))
        .max_by_key(|&(index, samples)| (samples, std::cmp::Reverse(index)));
    match recorded {
        Some((index, samples)) if samples > longest => (
            samples as usize,
            Some(archive.time_samplings[index].clone()),
        ),
        _ => (longest as usize, None),
    }
}

/// "the archive holds 2 samples a frame (…, at 0.000, 0.250 of a frame): …".
fn sub_frames_notice(sampling: &TimeSampling) -> String {
    let offsets: Vec<String> = sampling
        .offsets_in_frame()
        // Printed as 0, not -0.000, when it falls on the frame.
        .map(|offset| format!("{:.3}", if offset.abs() < 1e-6 { 0.0 } else { offset }))
        .collect();
    let per_frame = sampling.times.len();
    format!(
        "the archive holds {per_frame} samples a frame (sub-frames, as an exporter writes for \
         motion blur, at {} of a frame): each frame is read at its own time, one sample in \
         {per_frame}",
        offsets.join(", ")
    )
}

fn describe_rate(sampling: &TimeSampling) -> String {
    sampling
        .rate()
        .map_or_else(String::new, |rate| format!(" at {rate} per second"))
}

impl<B: ByteSource> Cache<B> {
    /// Samples per second, where the archive samples uniformly.
    pub fn frame_rate(&self) -> Option<f64> {
        self.frame_rate
    }

    /// Things the user should know about how the archive was read.
    pub fn notices(&self) -> &[String] {
        &self.notices
    }

    /// Whether every mesh read stores its points as float64 (then strains are exact to
    /// float64 rounding; Blender writes float32).
    pub fn is_double(&self) -> bool {
        self.scene
            .meshes
            .iter()
            .all(|mesh| mesh.points.header.pod_bytes() == Some(8))
    }

    /// The meshes read, in the order they are joined, with their vertices' and triangles'
    /// places among the joined ones.
    pub fn meshes(&self) -> Vec<JoinedMesh> {
        JoinedMesh::one_after_another(
            (self.scene.meshes.iter())
                .map(|mesh| (mesh.path.clone(), mesh.vertices, mesh.triangles)),
        )
    }

    /// Mesh `mesh`'s points at sample `index`, in world space, appended to `positions`.
    fn append_points(&self, mesh: usize, index: u32, positions: &mut Vec<[f64; 3]>) -> Result<()> {
        let read;
        let local = match &self.constant_points[mesh] {
            Some(points) => points,
            None => {
                read = local_points(&self.archive, &self.scene, mesh, index)?;
                &read
            }
        };
        let matrix = match self.fixed_matrices[mesh] {
            Some(matrix) => matrix,
            None => self.scene.world_matrix(&self.archive, mesh, index)?,
        };
        let first = positions.len();
        if matrix == transform::IDENTITY {
            positions.extend_from_slice(local);
        } else {
            positions.extend(local.iter().map(|&point| transform::apply(point, &matrix)));
        }
        let Some(bad) = positions[first..]
            .iter()
            .position(|p| p.iter().any(|c| !c.is_finite()))
        else {
            return Ok(());
        };
        Err(self.non_finite(mesh, index, bad, first + bad))
    }

    /// The error for a point of `mesh` that is not finite in world space: its byte in the
    /// file (of the sample's values), frame and vertex.
    fn non_finite(&self, mesh: usize, index: u32, point: usize, vertex: usize) -> Error {
        let points = &self.scene.meshes[mesh].points;
        let width = points.header.pod_bytes().expect("a float type");
        let start = self
            .archive
            .sample_span(points, index)
            .map_or(0, |(offset, _)| offset);
        Error::NonFiniteSample {
            path: self.path.clone(),
            offset: start + point as u64 * 3 * width,
            frame: index as usize,
            vertex,
        }
    }
}

impl<B: ByteSource> FrameSource for Cache<B> {
    fn frame_count(&self) -> usize {
        self.frames
    }

    fn topology(&self) -> &Topology {
        &self.topology
    }

    fn frame(&self, index: usize) -> Result<Cow<'_, [[f64; 3]]>> {
        let mut positions = Vec::with_capacity(self.topology.vertex_count);
        let sample =
            u32::try_from(self.frame_samples.sample(index)).expect("fewer than 2³² samples");
        for mesh in 0..self.scene.meshes.len() {
            self.append_points(mesh, sample, &mut positions)?;
        }
        Ok(Cow::Owned(positions))
    }
}
