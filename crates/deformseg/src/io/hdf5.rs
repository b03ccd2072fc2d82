//! HDF5 files holding deforming meshes, the way research captures ship them: DFAUST's
//! registrations (`registrations_m.hdf5`) hold one dataset a sequence, named
//! `<subject>_<motion>` and shaped V vertices × 3 × M frames (float32), beside one `faces`
//! dataset (F × 3 integers) that every sequence shares; an array saved with h5py from NumPy
//! is shaped M × V × 3 as an `.npy` is.
//!
//! **Which dataset.** `--dataset NAME` (a path inside the file, with or without its leading
//! `/`) names the vertices. Without it, the file's one floating-point dataset of three
//! dimensions that is shaped like vertices is taken, or the one named `vertices` among
//! several; otherwise the error lists them (names and shapes) so a user can pick one.
//! **Which layout.** M × V × 3 when only the last dimension is 3, V × 3 × M when only the
//! middle one is; a dataset a × 3 × 3 is V × 3 × M when the triangles name a vertex past 2
//! (a frames of 3 vertices could hold no such triangle), M × V × 3 otherwise. **Triangles.**
//! The `faces` dataset in the vertices' group, else at the file's root, any integer type,
//! F × 3, 0-based; a topology mesh given to [`Hdf5Sequence::with_topology`] (`--topology`)
//! replaces them, and without either the sequence has positions only.
//!
//! An M × V × 3 dataset is read one frame at a time, so a long capture is never held in
//! memory; a V × 3 × M one keeps each frame spread over the whole dataset, so it is read once
//! into memory (in its own precision, float32 or float64) and reordered frame by frame there.
//! External raw-data files and external links are never followed, only a regular file is
//! opened (a FIFO or device would be read without end), a dataset that declares more bytes
//! than 1,032 times its file could hold even deflated is refused before any of it is read
//! (unwritten chunks read as a fill value: a fuzzer's 8 kB file declared 519 MB), and a read
//! larger than the machine's memory budget ([`crate::params::default_memory_budget`]) is
//! refused before it is made.
//!
//! The format is decoded by the `hdf5-reader` crate (pure Rust, no libhdf5, hardened
//! against malformed files); this module only chooses the datasets and checks their shapes.

use std::borrow::Cow;
use std::collections::HashSet;
use std::io::Read;
use std::path::{Path, PathBuf};

use hdf5_reader::group::Group;
use hdf5_reader::{Dataset, Datatype, Hdf5File, OpenOptions, SliceInfo, SliceInfoElem};

use crate::error::{Error, Result};
use crate::io::byte_source::collect;
use crate::mesh::Topology;
use crate::sequence::FrameSource;

/// HDF5's signature, the first 8 bytes of a file without a user block.
pub const MAGIC: &[u8] = b"\x89HDF\r\n\x1a\n";

/// The most a dataset's bytes can exceed the file's: deflate's largest expansion. A dataset
/// may declare chunks it never wrote (they read as its fill value), so a file of kilobytes
/// can declare gigabytes of vertices; such a dataset holds no frames worth reading.
const MAXIMUM_EXPANSION: u64 = 1032;

/// Groups deeper than this are not searched for vertex datasets (a file's layout, not its
/// data, and a hostile file's chain of groups cannot recurse without end).
const MAXIMUM_GROUP_DEPTH: usize = 16;

/// What to read from an HDF5 file besides its name.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Hdf5Options {
    /// The vertex dataset's path inside the file (`50002_chicken_wings`, `/group/verts`);
    /// `None` takes the file's only vertex dataset, or the one named `vertices`.
    pub dataset: Option<String>,
}

/// How a vertex dataset's three dimensions are laid out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// M frames × V vertices × 3 (NumPy's, saved with h5py).
    FramesVerticesAxes,
    /// V vertices × 3 × M frames (DFAUST's registrations).
    VerticesAxesFrames,
}

/// A floating-point dataset of three dimensions shaped like vertices.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct VertexDataset {
    /// Its path inside the file, without the leading `/`.
    pub name: String,
    /// Its shape, as the file stores it.
    pub shape: [usize; 3],
    /// Its coordinates' type: `float32` or `float64`.
    pub dtype: &'static str,
}

impl VertexDataset {
    /// The layouts its shape allows: both for a × 3 × 3, which the triangles decide.
    fn layouts(&self) -> Vec<Layout> {
        let [_, middle, last] = self.shape;
        let mut layouts = Vec::new();
        if last == 3 {
            layouts.push(Layout::FramesVerticesAxes);
        }
        if middle == 3 {
            layouts.push(Layout::VerticesAxesFrames);
        }
        layouts
    }

    /// (frames, vertices) under `layout`.
    fn counts(&self, layout: Layout) -> (usize, usize) {
        match layout {
            Layout::FramesVerticesAxes => (self.shape[0], self.shape[1]),
            Layout::VerticesAxesFrames => (self.shape[2], self.shape[0]),
        }
    }

    /// `6890 × 3 × 312 float32`.
    pub fn describe(&self) -> String {
        let [a, b, c] = self.shape;
        format!("{a} × {b} × {c} {}", self.dtype)
    }

    fn is_double(&self) -> bool {
        self.dtype == "float64"
    }
}

/// Where the coordinates of frame after frame come from.
enum Coordinates {
    /// M × V × 3 in the file: one frame a read.
    PerFrame(Box<Dataset>),
    /// V × 3 × M, read whole and reordered to M × V × 3.
    Single(Vec<f32>),
    /// As `Single`, float64.
    Double(Vec<f64>),
}

/// A deforming mesh read from an HDF5 file: a [`FrameSource`] once it has triangles (from
/// the file's `faces` or a topology mesh).
pub struct Hdf5Sequence {
    path: PathBuf,
    dataset: VertexDataset,
    layout: Layout,
    frames: usize,
    topology: Topology,
    coordinates: Coordinates,
    /// Set when the dataset was chosen by its name `vertices` among several.
    notice: Option<String>,
}

impl std::fmt::Debug for Hdf5Sequence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Hdf5Sequence")
            .field("path", &self.path)
            .field("dataset", &self.dataset)
            .field("layout", &self.layout)
            .finish_non_exhaustive()
    }
}

/// An error about `path`, at `location` (a dataset, or the file), with the crate's reason.
fn hdf5_error(path: &Path, location: &str, error: hdf5_reader::error::Error) -> Error {
    Error::Hdf5 {
        path: path.to_path_buf(),
        location: location.to_owned(),
        message: "cannot be read".to_owned(),
        source: Some(Box::new(error)),
    }
}

/// An error about `path`, at `location`, that the reader found itself.
fn shape_error(path: &Path, location: &str, message: String) -> Error {
    Error::Hdf5 {
        path: path.to_path_buf(),
        location: location.to_owned(),
        message,
        source: None,
    }
}

/// Reads an HDF5 file from any reader (collected into memory).
pub fn read(reader: impl Read, options: &Hdf5Options) -> Result<Hdf5Sequence> {
    let path = Path::new("<hdf5>");
    let bytes = collect(reader, path)?;
    let size = bytes.len() as u64;
    let file = Hdf5File::from_vec_with_options(bytes, open_options())
        .map_err(|e| hdf5_error(path, "the file", e))?;
    from_file(&file, size, path, options)
}

/// Opens an HDF5 file; its data is read from the file as it is needed.
pub fn open(path: &Path, options: &Hdf5Options) -> Result<Hdf5Sequence> {
    let (file, size) = open_file(path)?;
    from_file(&file, size, path, options)
}

/// The vertex datasets of the HDF5 file at `path`, in the file's order, groups after their
/// parent's datasets: what `deformseg info` lists.
pub fn vertex_datasets(path: &Path) -> Result<Vec<VertexDataset>> {
    let (file, _) = open_file(path)?;
    let root = file
        .root_group()
        .map_err(|e| hdf5_error(path, "the root group", e))?;
    let mut found = Vec::new();
    collect_vertex_datasets(&root, "", 0, &mut HashSet::new(), path, &mut found)?;
    Ok(found)
}

fn open_options() -> OpenOptions {
    let budget = usize::try_from(crate::params::default_memory_budget()).unwrap_or(usize::MAX);
    OpenOptions::default().with_max_read_bytes(budget)
}

/// The file at `path`, opened for positioned reads, and its size in bytes.
fn open_file(path: &Path) -> Result<(Hdf5File, u64)> {
    // Only a regular file: a FIFO or device would be read without end.
    let metadata = std::fs::metadata(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        action: "cannot open",
        source,
    })?;
    if !metadata.is_file() {
        return Err(shape_error(
            path,
            "the file",
            "is not a regular file".to_owned(),
        ));
    }
    let file = Hdf5File::open_with_options(path, open_options())
        .map_err(|e| hdf5_error(path, "the file", e))?;
    Ok((file, metadata.len()))
}

/// Refuses the dataset `name` of `elements` values of `size` bytes when the file's `file_size`
/// bytes could not hold them even deflated ([`MAXIMUM_EXPANSION`]).
fn check_declared_size(
    path: &Path,
    name: &str,
    elements: u64,
    size: u64,
    file_size: u64,
) -> Result<()> {
    let declared = elements.saturating_mul(size);
    let most = file_size.saturating_mul(MAXIMUM_EXPANSION);
    if declared <= most {
        return Ok(());
    }
    Err(shape_error(
        path,
        &format!("dataset {name}"),
        format!(
            "declares {declared} bytes of data, more than its {file_size}-byte file could hold \
             even compressed (at most {MAXIMUM_EXPANSION} times its size): most of it was \
             never written"
        ),
    ))
}

fn from_file(
    file: &Hdf5File,
    file_size: u64,
    path: &Path,
    options: &Hdf5Options,
) -> Result<Hdf5Sequence> {
    let root = file
        .root_group()
        .map_err(|e| hdf5_error(path, "the root group", e))?;
    let mut candidates = Vec::new();
    collect_vertex_datasets(&root, "", 0, &mut HashSet::new(), path, &mut candidates)?;
    let chosen = choose(&candidates, options, path, file)?;
    let elements = chosen.shape.iter().map(|&d| d as u64).product();
    let size = if chosen.is_double() { 8 } else { 4 };
    check_declared_size(path, &chosen.name, elements, size, file_size)?;
    let notice = (options.dataset.is_none() && candidates.len() > 1)
        .then(|| default_choice_notice(path, &chosen, candidates.len()));
    let dataset = file
        .dataset(&chosen.name)
        .map_err(|e| hdf5_error(path, &format!("dataset {}", chosen.name), e))?;
    let faces = faces_beside(file, &chosen.name, path, file_size)?;
    let layout = layout_of(&chosen, faces.as_ref(), path)?;
    let (frames, vertices) = chosen.counts(layout);
    if vertices == 0 {
        let location = format!("dataset {}", chosen.name);
        let message = format!("is {}: no vertices", chosen.describe());
        return Err(shape_error(path, &location, message));
    }
    let triangles = match faces {
        Some((faces_name, faces)) => checked_triangles(&faces, vertices, path, &faces_name)?,
        None => Vec::new(),
    };
    let coordinates = match layout {
        Layout::FramesVerticesAxes => Coordinates::PerFrame(Box::new(dataset)),
        Layout::VerticesAxesFrames => read_whole(&dataset, &chosen, path)?,
    };
    Ok(Hdf5Sequence {
        path: path.to_path_buf(),
        layout,
        frames,
        topology: Topology {
            vertex_count: vertices,
            triangles,
        },
        coordinates,
        dataset: chosen,
        notice,
    })
}

/// What to say of `chosen`, read by default (its name `vertices`) among `count` vertex
/// datasets.
fn default_choice_notice(path: &Path, chosen: &VertexDataset, count: usize) -> String {
    format!(
        "{}: read the dataset {}, one of {count} vertex datasets (`deformseg info` lists them; \
         --dataset NAME reads another)",
        path.display(),
        chosen.name,
    )
}

/// Walks `group` (at `prefix`), appending every vertex dataset; a group already seen (a
/// hard link back up the tree) is not walked again.
fn collect_vertex_datasets(
    group: &Group,
    prefix: &str,
    depth: usize,
    seen: &mut HashSet<u64>,
    path: &Path,
    found: &mut Vec<VertexDataset>,
) -> Result<()> {
    if depth > MAXIMUM_GROUP_DEPTH || !seen.insert(group.address()) {
        return Ok(());
    }
    let location = if prefix.is_empty() {
        "the root group".to_owned()
    } else {
        format!("group {prefix}")
    };
    let (groups, datasets) = group
        .members()
        .map_err(|e| hdf5_error(path, &location, e))?;
    for dataset in &datasets {
        let name = format!("{prefix}{}", dataset.name());
        if let Some(vertices) = as_vertex_dataset(dataset, name) {
            found.push(vertices);
        }
    }
    for child in &groups {
        let child_prefix = format!("{prefix}{}/", child.name());
        collect_vertex_datasets(child, &child_prefix, depth + 1, seen, path, found)?;
    }
    Ok(())
}

/// `dataset` as a vertex dataset, if it is float32 or float64 of three dimensions with a 3
/// in the middle or last.
fn as_vertex_dataset(dataset: &Dataset, name: String) -> Option<VertexDataset> {
    let dtype = match dataset.dtype() {
        Datatype::FloatingPoint { size: 4, .. } => "float32",
        Datatype::FloatingPoint { size: 8, .. } => "float64",
        _ => return None,
    };
    let shape = match dataset.shape() {
        &[a, b, c] => [a, b, c].map(|d| usize::try_from(d).unwrap_or(usize::MAX)),
        _ => return None,
    };
    let candidate = VertexDataset { name, shape, dtype };
    (!candidate.layouts().is_empty()).then_some(candidate)
}

/// The dataset `options` name, else the only one, else the one named `vertices`.
fn choose(
    candidates: &[VertexDataset],
    options: &Hdf5Options,
    path: &Path,
    file: &Hdf5File,
) -> Result<VertexDataset> {
    if let Some(wanted) = &options.dataset {
        let wanted = wanted.trim_start_matches('/');
        if let Some(found) = candidates.iter().find(|c| c.name == wanted) {
            return Ok(found.clone());
        }
        let why = match file.dataset(wanted) {
            Ok(dataset) => format!(
                "is {} of shape {:?}, not float32 or float64 vertices shaped frames × \
                 vertices × 3 or vertices × 3 × frames",
                type_name(dataset.dtype()),
                dataset.shape()
            ),
            Err(_) => "does not exist".to_owned(),
        };
        return Err(shape_error(
            path,
            &format!("dataset {wanted}"),
            format!("{why}; the file {}", listing(candidates)),
        ));
    }
    if let Some(chosen) = default_choice(candidates) {
        return Ok(chosen.clone());
    }
    let message = match candidates {
        [] => listing(candidates),
        several => format!("{}; choose one with --dataset NAME", listing(several)),
    };
    Err(shape_error(path, "the file", message))
}

/// The vertex dataset read when none is named: the only one, else the one named `vertices`
/// (in any group); `None` when there are none, or several and none so named.
pub fn default_choice(candidates: &[VertexDataset]) -> Option<&VertexDataset> {
    match candidates {
        [only] => Some(only),
        several => several
            .iter()
            .find(|c| c.name.rsplit('/').next() == Some("vertices")),
    }
}

/// Whether a file of these vertex datasets needs `--dataset`: it holds several and none is
/// the default (DFAUST's registrations, one dataset a sequence). `deformseg info` lists them
/// then, and `segment-many` segments each.
///
/// ```
/// use deformseg::io::hdf5::{VertexDataset, default_choice, needs_choice};
/// let sequence = |name: &str| VertexDataset {
///     name: name.to_owned(),
///     shape: [6890, 3, 300],
///     dtype: "float32",
/// };
/// let dfaust = [sequence("50002_chicken_wings"), sequence("50002_knees")];
/// assert!(needs_choice(&dfaust) && default_choice(&dfaust).is_none());
/// let simulation = [sequence("rest"), sequence("take1/vertices")];
/// assert_eq!(default_choice(&simulation).unwrap().name, "take1/vertices");
/// assert!(!needs_choice(&simulation));
/// ```
pub fn needs_choice(candidates: &[VertexDataset]) -> bool {
    candidates.len() > 1 && default_choice(candidates).is_none()
}

/// `holds 3 vertex datasets: a (6890 × 3 × 312 float32), …` — at most 10 named.
fn listing(candidates: &[VertexDataset]) -> String {
    const SHOWN: usize = 10;
    if candidates.is_empty() {
        return "holds no vertex dataset (float32 or float64, shaped frames × vertices × 3 or \
                vertices × 3 × frames)"
            .to_owned();
    }
    let mut names: Vec<String> = candidates
        .iter()
        .take(SHOWN)
        .map(|c| format!("{} ({})", c.name, c.describe()))
        .collect();
    if candidates.len() > SHOWN {
        names.push(format!(
            "and {} more (`deformseg info` lists them all)",
            candidates.len() - SHOWN
        ));
    }
    let count = candidates.len();
    let noun = if count == 1 { "dataset" } else { "datasets" };
    format!("holds {count} vertex {noun}: {}", names.join(", "))
}

/// A datatype as NumPy would name it (`int32`, `float16`), or its HDF5 class.
fn type_name(datatype: &Datatype) -> String {
    match datatype {
        Datatype::FixedPoint { size, signed, .. } => {
            format!(
                "{}int{}",
                if *signed { "" } else { "u" },
                u32::from(*size) * 8
            )
        }
        Datatype::FloatingPoint { size, .. } => format!("float{}", u32::from(*size) * 8),
        Datatype::String { .. } | Datatype::VarLen { .. } => "strings".to_owned(),
        Datatype::Compound { .. } => "a compound type".to_owned(),
        Datatype::Array { .. } => "an array type".to_owned(),
        Datatype::Enum { .. } => "an enumeration".to_owned(),
        Datatype::Opaque { .. } => "opaque bytes".to_owned(),
        Datatype::Reference { .. } => "references".to_owned(),
        _ => "another type".to_owned(),
    }
}

/// The `faces` dataset in the group of `vertices` (a path), else at the root: its name and
/// its values, F × 3 as i128 so that every integer type and sign is checked alike.
fn faces_beside(
    file: &Hdf5File,
    vertices: &str,
    path: &Path,
    file_size: u64,
) -> Result<Option<(String, Vec<[i128; 3]>)>> {
    let names = match vertices.rsplit_once('/') {
        Some((group, _)) => vec![format!("{group}/faces"), "faces".to_owned()],
        None => vec!["faces".to_owned()],
    };
    for name in names {
        if let Ok(dataset) = file.dataset(&name) {
            let faces = read_faces(&dataset, &name, path, file_size)?;
            return Ok(Some((name, faces)));
        }
    }
    Ok(None)
}

fn read_faces(
    dataset: &Dataset,
    name: &str,
    path: &Path,
    file_size: u64,
) -> Result<Vec<[i128; 3]>> {
    let location = format!("dataset {name}");
    let shape = dataset.shape();
    let size = match dataset.dtype() {
        Datatype::FixedPoint { size, .. } if shape.len() == 2 && shape[1] == 3 => u64::from(*size),
        other => {
            return Err(shape_error(
                path,
                &location,
                format!(
                    "faces must be integers of shape (faces, 3); this dataset is {} of shape {shape:?}",
                    type_name(other)
                ),
            ));
        }
    };
    check_declared_size(path, name, shape[0].saturating_mul(3), size, file_size)?;
    let values = read_integers(dataset).map_err(|e| hdf5_error(path, &location, e))?;
    Ok(values
        .chunks_exact(3)
        .map(|corners| [corners[0], corners[1], corners[2]])
        .collect())
}

/// Every value of an integer dataset, whatever its size and sign.
fn read_integers(dataset: &Dataset) -> hdf5_reader::error::Result<Vec<i128>> {
    fn all<T: hdf5_reader::H5Type + Into<i128>>(
        dataset: &Dataset,
    ) -> hdf5_reader::error::Result<Vec<i128>> {
        let values = values_of(dataset.read_array::<T>()?);
        Ok(values.into_iter().map(Into::into).collect())
    }
    let (size, signed) = match dataset.dtype() {
        Datatype::FixedPoint { size, signed, .. } => (*size, *signed),
        _ => (8, false),
    };
    match (size, signed) {
        (1, true) => all::<i8>(dataset),
        (1, false) => all::<u8>(dataset),
        (2, true) => all::<i16>(dataset),
        (2, false) => all::<u16>(dataset),
        (4, true) => all::<i32>(dataset),
        (4, false) => all::<u32>(dataset),
        (8, true) => all::<i64>(dataset),
        _ => all::<u64>(dataset),
    }
}

/// Each face's corners as vertex indices below `vertices`; an index out of range is named
/// with its face and corner.
fn checked_triangles(
    faces: &[[i128; 3]],
    vertices: usize,
    path: &Path,
    name: &str,
) -> Result<Vec<[u32; 3]>> {
    faces
        .iter()
        .enumerate()
        .map(|(face, corners)| {
            let mut triangle = [0u32; 3];
            for (corner, (&index, slot)) in corners.iter().zip(&mut triangle).enumerate() {
                if index < 0 || index >= vertices as i128 {
                    return Err(Error::IndexOutOfRange {
                        path: path.to_path_buf(),
                        location: format!("dataset {name}, row {face}, column {corner}"),
                        face,
                        index: index.clamp(i128::from(i64::MIN), i128::from(i64::MAX)) as i64,
                        vertices,
                    });
                }
                *slot = index as u32;
            }
            Ok(triangle)
        })
        .collect()
}

/// The layout of `dataset`: the one its shape allows, or for a × 3 × 3 the one the faces
/// allow (a vertex index past 2 needs a vertices; none past 2 reads as frames of 3).
fn layout_of(
    dataset: &VertexDataset,
    faces: Option<&(String, Vec<[i128; 3]>)>,
    path: &Path,
) -> Result<Layout> {
    let layouts = dataset.layouts();
    if let [only] = layouts.as_slice() {
        return Ok(*only);
    }
    let largest = faces
        .map(|(_, faces)| faces.iter().flatten().copied().max().unwrap_or(0))
        .unwrap_or(0);
    if largest > 2 {
        Ok(Layout::VerticesAxesFrames)
    } else if faces.is_some() {
        Ok(Layout::FramesVerticesAxes)
    } else {
        Err(shape_error(
            path,
            &format!("dataset {}", dataset.name),
            format!(
                "is {}, which may be {} frames of 3 vertices or {} vertices over 3 frames, and \
                 the file has no faces to tell: store it as frames × vertices × 3 with a faces \
                 dataset",
                dataset.describe(),
                dataset.shape[0],
                dataset.shape[0]
            ),
        ))
    }
}

/// A V × 3 × M dataset read whole, in its own precision, and reordered frame-major so that
/// each frame is one run of values.
fn read_whole(dataset: &Dataset, chosen: &VertexDataset, path: &Path) -> Result<Coordinates> {
    let location = format!("dataset {}", chosen.name);
    let error = |e| hdf5_error(path, &location, e);
    let (frames, vertices) = chosen.counts(Layout::VerticesAxesFrames);
    Ok(if chosen.is_double() {
        let values = values_of(dataset.read_array::<f64>().map_err(error)?);
        Coordinates::Double(frame_major(&values, vertices, frames))
    } else {
        let values = values_of(dataset.read_array::<f32>().map_err(error)?);
        Coordinates::Single(frame_major(&values, vertices, frames))
    })
}

/// An array's values in C order, without copying when it is already laid out so (the
/// decoder's arrays are; iterating a dynamic-dimension array value by value is slow).
fn values_of<T: Clone>(array: ndarray::ArrayD<T>) -> Vec<T> {
    if array.is_standard_layout() {
        if let (values, None | Some(0)) = array.into_raw_vec_and_offset() {
            return values;
        }
        unreachable!("an owned array in standard layout starts at its first value");
    }
    array.iter().cloned().collect()
}

/// V × 3 × M values reordered to M × V × 3: element (v, a, m) moves from (v·3 + a)·M + m to
/// (m·V + v)·3 + a. Each (v, a) column of M values is read in one run.
fn frame_major<T: Copy + Default>(values: &[T], vertices: usize, frames: usize) -> Vec<T> {
    let mut reordered = vec![T::default(); values.len()];
    if frames == 0 {
        return reordered;
    }
    for (element, column) in values.chunks_exact(frames).enumerate() {
        for (frame, &value) in column.iter().enumerate() {
            reordered[frame * vertices * 3 + element] = value;
        }
    }
    reordered
}

impl Hdf5Sequence {
    /// The vertex dataset read, and its layout.
    pub fn dataset(&self) -> (&VertexDataset, Layout) {
        (&self.dataset, self.layout)
    }

    /// What the reader chose that a user should know: the dataset `vertices` taken among
    /// several.
    pub fn notice(&self) -> Option<String> {
        self.notice.clone()
    }

    /// Whether the coordinates are float64.
    pub fn is_double(&self) -> bool {
        self.dataset.is_double()
    }

    /// Takes the triangles of `topology` (read from `topology_path`) in place of the file's
    /// faces; its vertex count must equal the dataset's.
    pub fn with_topology(mut self, topology: Topology, topology_path: &Path) -> Result<Self> {
        if topology.vertex_count != self.topology.vertex_count {
            return Err(Error::PointCountMismatch {
                path: self.path,
                topology: topology_path.to_path_buf(),
                points: self.topology.vertex_count,
                vertices: topology.vertex_count,
            });
        }
        self.topology = topology;
        Ok(self)
    }

    /// Frame `index`'s coordinates in file order (V × 3), widened to float64.
    fn coordinates(&self, index: usize) -> Result<Vec<f64>> {
        let run =
            index * self.topology.vertex_count * 3..(index + 1) * self.topology.vertex_count * 3;
        Ok(match &self.coordinates {
            Coordinates::PerFrame(dataset) => {
                // Frame `index`, all of its vertices and axes.
                let mut selection = SliceInfo::all(3);
                selection.selections[0] = SliceInfoElem::Index(index as u64);
                let location = format!("dataset {}, frame {index}", self.dataset.name);
                let error = |e| hdf5_error(&self.path, &location, e);
                if self.is_double() {
                    values_of(dataset.read_slice::<f64>(&selection).map_err(error)?)
                } else {
                    let values = values_of(dataset.read_slice::<f32>(&selection).map_err(error)?);
                    values.into_iter().map(f64::from).collect()
                }
            }
            Coordinates::Single(values) => values[run].iter().map(|&c| f64::from(c)).collect(),
            Coordinates::Double(values) => values[run].to_vec(),
        })
    }
}

impl FrameSource for Hdf5Sequence {
    fn frame_count(&self) -> usize {
        self.frames
    }

    fn topology(&self) -> &Topology {
        &self.topology
    }

    fn frame(&self, index: usize) -> Result<Cow<'_, [[f64; 3]]>> {
        let values = self.coordinates(index)?;
        let mut positions = Vec::with_capacity(values.len() / 3);
        for (vertex, xyz) in values.chunks_exact(3).enumerate() {
            if xyz.iter().any(|c| !c.is_finite()) {
                return Err(shape_error(
                    &self.path,
                    &format!("dataset {}", self.dataset.name),
                    format!("frame {index}, vertex {vertex}: coordinate is not finite"),
                ));
            }
            positions.push([xyz[0], xyz[1], xyz[2]]);
        }
        Ok(Cow::Owned(positions))
    }
}
