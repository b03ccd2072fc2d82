//! The library's one error type.
//!
//! Every variant names what is at fault (file, line, frame, vertex, face, parameter) so that a
//! message printed to a user says where to look. I/O errors keep the `std::io::Error` as their
//! [`source`](std::error::Error::source).

use std::path::PathBuf;

/// Everything that can go wrong in deformseg.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file could not be read or written.
    #[error("{path}: {action}")]
    Io {
        /// The file or folder concerned.
        path: PathBuf,
        /// What was being done, e.g. "cannot read".
        action: &'static str,
        /// The operating system's reason.
        #[source]
        source: std::io::Error,
    },
    /// A line of a text file is malformed.
    #[error("{path}:{line}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What is wrong with the line.
        message: String,
    },
    /// A vertex coordinate is NaN or infinite.
    #[error("{path}:{line}: frame {frame}, vertex {vertex}: coordinate is not finite")]
    NonFiniteCoordinate {
        /// The file.
        path: PathBuf,
        /// 1-based line number of the vertex.
        line: usize,
        /// 0-based frame index in the sequence (0 when the file is read on its own).
        frame: usize,
        /// 0-based vertex index.
        vertex: usize,
    },
    /// A frame has another vertex count than the first frame.
    #[error("{path}: has {found} vertices, but the first frame {first} has {expected}")]
    VertexCountMismatch {
        /// The frame's file.
        path: PathBuf,
        /// The first frame's file.
        first: PathBuf,
        /// Vertex count of the first frame.
        expected: usize,
        /// Vertex count of this frame.
        found: usize,
    },
    /// A frame's triangle list differs from the first frame's.
    #[error(
        "{path}{}: triangle {triangle} is {}, but in the first frame {first} it is {}",
        line.map(|l| format!(":{l}")).unwrap_or_default(),
        describe_triangle(*found),
        describe_triangle(*expected)
    )]
    ConnectivityMismatch {
        /// The frame's file.
        path: PathBuf,
        /// 1-based line of the face that produced the differing triangle, when known.
        line: Option<usize>,
        /// The first frame's file.
        first: PathBuf,
        /// 0-based index of the first differing triangle (after fan triangulation).
        triangle: usize,
        /// The triangle in the first frame (1-based vertex indices), `None` if it has fewer.
        expected: Option<[u32; 3]>,
        /// The triangle in this frame (1-based vertex indices), `None` if it has fewer.
        found: Option<[u32; 3]>,
    },
    /// The input holds no frame.
    #[error("{path}: no frames found ({hint})")]
    NoFrames {
        /// The folder or list that was given.
        path: PathBuf,
        /// What was looked for, and what is there instead when that helps.
        hint: String,
    },
    /// A sequence built in memory is inconsistent.
    #[error("invalid sequence: {message}")]
    InvalidSequence {
        /// What is wrong, naming the frame, vertex or triangle.
        message: String,
    },
    /// A mesh has no triangles, so no strain can be measured.
    #[error("{name}: the mesh has no triangles")]
    NoTriangles {
        /// The file or input concerned.
        name: String,
    },
    /// A truth file that does not describe a segmentation of the sequence.
    #[error("{path}: {message}")]
    InvalidTruth {
        /// The truth file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// Work that would need more memory than the budget allows, refused before allocating.
    #[error(
        "{what} would need {} ({needed} bytes), over the memory budget of {}: {hint}",
        crate::params::byte_size::format(*needed),
        crate::params::byte_size::format(*budget)
    )]
    OverMemoryBudget {
        /// What would be allocated, e.g. "the dense matrices of 100000 frames".
        what: String,
        /// Its size in bytes (saturated at `u64::MAX`).
        needed: u64,
        /// The budget in bytes.
        budget: u64,
        /// What would fit instead.
        hint: &'static str,
    },
    /// A parameter is outside its valid range.
    #[error("invalid {name} = {value}: {reason}")]
    InvalidParameter {
        /// The parameter's name as the user sees it (e.g. "theta1").
        name: &'static str,
        /// The rejected value, as text.
        value: String,
        /// The valid range.
        reason: &'static str,
    },
    /// The reference frame index is not a frame of the sequence.
    #[error("reference frame {index} does not exist: the sequence has {frames} frames (0-based)")]
    ReferenceOutOfRange {
        /// The requested 0-based frame.
        index: usize,
        /// The number of frames.
        frames: usize,
    },
    /// A binary file is malformed at a byte offset: truncated, a count that disagrees with
    /// the file's size or would need absurd memory, a bad magic number or an unknown type.
    #[error("{path}: byte {offset}: {message}")]
    Binary {
        /// The file.
        path: PathBuf,
        /// 0-based byte offset of the value at fault.
        offset: u64,
        /// What is wrong.
        message: String,
    },
    /// A coordinate of a binary frame is NaN or infinite.
    #[error("{path}: byte {offset}: frame {frame}, vertex {vertex}: coordinate is not finite")]
    NonFiniteSample {
        /// The file.
        path: PathBuf,
        /// 0-based byte offset of the coordinate.
        offset: u64,
        /// 0-based frame.
        frame: usize,
        /// 0-based vertex.
        vertex: usize,
    },
    /// A face refers to a vertex that does not exist.
    #[error(
        "{path}: {location}: face {face} refers to vertex {index}, but there are {vertices} vertices"
    )]
    IndexOutOfRange {
        /// The file.
        path: PathBuf,
        /// Where the face is: "line 12" or "byte 4096".
        location: String,
        /// 0-based face (polygon) index.
        face: usize,
        /// The offending vertex index (0-based, as stored).
        index: i64,
        /// The vertex count.
        vertices: usize,
    },
    /// A point cache or vertex array has another point count than its topology mesh.
    #[error(
        "{path} has {points} points per frame, but the topology {topology} has {vertices} vertices"
    )]
    PointCountMismatch {
        /// The cache.
        path: PathBuf,
        /// The topology mesh.
        topology: PathBuf,
        /// Points per frame in the cache.
        points: usize,
        /// Vertices of the topology mesh.
        vertices: usize,
    },
    /// A glTF document is inconsistent: the location names the accessor, node, mesh,
    /// skin or animation channel at fault.
    #[error("{path}: {location}: {message}")]
    Gltf {
        /// The file.
        path: PathBuf,
        /// E.g. "accessor 3", "animation 0 (Walk), channel 5".
        location: String,
        /// What is wrong.
        message: String,
    },
    /// An HDF5 file is unreadable or holds no vertices deformseg can read: the location
    /// names the dataset or group at fault.
    #[error("{path}: {location}: {message}")]
    Hdf5 {
        /// The file.
        path: PathBuf,
        /// E.g. "dataset 50002_chicken_wings", "the root group".
        location: String,
        /// What is wrong.
        message: String,
        /// The HDF5 decoder's reason, where it found the fault.
        #[source]
        source: Option<Box<dyn std::error::Error + Send + Sync>>,
    },
    /// An Alembic archive is malformed or holds nothing deformseg can read: the location
    /// names the object or property at fault.
    #[error("{path}: {location}: {message}")]
    Alembic {
        /// The file.
        path: PathBuf,
        /// E.g. "/Sheet/Grid .geom/P, sample 3", "the root group".
        location: String,
        /// What is wrong.
        message: String,
    },
    /// A USD stage is malformed or holds nothing deformseg can read: the location names the
    /// prim or attribute at fault.
    #[error("{path}: {location}: {message}")]
    Usd {
        /// The file.
        path: PathBuf,
        /// E.g. "/root/Ball/Sphere.points, time 12", "the stage".
        location: String,
        /// What is wrong.
        message: String,
    },
    /// The input's format could not be recognised, or lacks something its format needs.
    #[error("{path}: {message}")]
    Unsupported {
        /// The file or folder.
        path: PathBuf,
        /// What is wrong and what would work.
        message: String,
    },
    /// A strain value overflowed (coordinates of absurd magnitude).
    #[error("frame {frame}, triangle {triangle}: strain is not finite (coordinates too large?)")]
    NonFiniteStrain {
        /// 0-based frame.
        frame: usize,
        /// 0-based triangle.
        triangle: usize,
    },
}

fn describe_triangle(triangle: Option<[u32; 3]>) -> String {
    match triangle {
        Some([a, b, c]) => format!("({a} {b} {c})"),
        None => "missing".to_owned(),
    }
}

/// The library's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// Sets the frame index of a [`Error::NonFiniteCoordinate`] or [`Error::NonFiniteSample`]
    /// (a reader of one file of a folder, a binary PLY say, cannot know it);
    /// other variants are returned unchanged.
    pub fn in_frame(mut self, index: usize) -> Self {
        match &mut self {
            Error::NonFiniteCoordinate { frame, .. } | Error::NonFiniteSample { frame, .. } => {
                *frame = index;
            }
            _ => {}
        }
        self
    }
}
