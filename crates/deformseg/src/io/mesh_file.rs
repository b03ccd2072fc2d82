//! One mesh file (a frame of a folder sequence, a topology or a rest mesh), in any of the
//! single-mesh formats: OBJ, PLY, OFF or STL, chosen by extension and, failing that, by
//! content.

use std::path::Path;

use crate::error::Result;
use crate::io::{obj, off, ply, stl};
use crate::mesh::{Positions, Topology};

/// One mesh file's geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshFile {
    /// V vertex positions, in file order.
    pub positions: Positions,
    /// N triangles (0-based vertex indices), polygons fan-triangulated as (v0, v_k, v_k+1).
    pub triangles: Vec<[u32; 3]>,
    /// For each triangle, the 1-based line of the face it came from; empty for binary files.
    pub triangle_lines: Vec<u32>,
}

impl MeshFile {
    /// The connectivity of this mesh.
    pub fn topology(&self) -> Topology {
        Topology {
            vertex_count: self.positions.len(),
            triangles: self.triangles.clone(),
        }
    }
}

/// The single-mesh formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MeshFormat {
    /// Wavefront OBJ.
    Obj,
    /// Stanford PLY (ascii or binary).
    Ply,
    /// Object File Format.
    Off,
    /// STL, binary or text (read with its equal corners joined into vertices, [`stl`]).
    Stl,
}

impl MeshFormat {
    /// The format named by a file's extension (any case), if it is one of these.
    pub fn from_extension(path: &Path) -> Option<Self> {
        let extension = path.extension()?.to_str()?.to_ascii_lowercase();
        match extension.as_str() {
            "obj" => Some(Self::Obj),
            "ply" => Some(Self::Ply),
            "off" => Some(Self::Off),
            "stl" => Some(Self::Stl),
            _ => None,
        }
    }

    /// The format's usual extension, lower case.
    pub fn extension(self) -> &'static str {
        match self {
            Self::Obj => "obj",
            Self::Ply => "ply",
            Self::Off => "off",
            Self::Stl => "stl",
        }
    }

    /// Parses `bytes` (the contents of `path`) in this format.
    pub fn parse(self, bytes: &[u8], path: &Path) -> Result<MeshFile> {
        match self {
            Self::Obj => obj::parse(bytes, path),
            Self::Ply => ply::parse(bytes, path),
            Self::Off => off::parse(bytes, path),
            Self::Stl => stl::parse(bytes, path),
        }
    }
}

/// Reads a mesh file (a frame, a `--topology` or a `--reference`): PLY when its first
/// bytes say `ply`; else the format its extension names; for an unknown extension, the one
/// its bytes show (`OFF`; STL's `solid`, or the size a binary STL's count gives), else OBJ.
/// A file whose first bytes are those of another
/// kind (a PC2 or MDD cache's header, glTF, NumPy, a zip) is refused by that name, instead
/// of being parsed as OBJ text.
pub fn open(path: &Path) -> Result<MeshFile> {
    open_with_format(path).map(|(mesh, _)| mesh)
}

/// [`open`], with the format the file was read in.
pub fn open_with_format(path: &Path) -> Result<(MeshFile, MeshFormat)> {
    let (bytes, format) = read_with_format(path)?;
    Ok((format.parse(&bytes, path)?, format))
}

/// What of a sequence's first frame its later frames are read by ([`open_frame`]).
#[derive(Debug, Clone, PartialEq)]
pub enum FirstFrame {
    /// An OBJ frame's face lines: a later frame that repeats them needs only its positions
    /// read.
    Obj(obj::FaceLines),
    /// An OFF frame's text after its vertices: a later frame that repeats it needs only its
    /// vertices read.
    Off(off::FaceText),
    /// A PLY frame's header and face bytes, when it has a vertex and then a face element: a
    /// later frame that repeats them needs only its vertices read.
    Ply(ply::FaceBytes),
    /// How an STL frame's corners were joined into vertices: every later frame is joined
    /// the same way.
    Stl(stl::Welding),
}

/// The first frame of a sequence, read as [`open`] reads it, with what its later frames are
/// read by when it is OBJ, OFF, PLY (of a vertex and then a face element) or STL (for
/// [`open_frame`]).
pub fn open_first(path: &Path) -> Result<(MeshFile, Option<FirstFrame>)> {
    let (bytes, format) = read_with_format(path)?;
    match format {
        MeshFormat::Obj => {
            let (mesh, face_lines) = obj::parse_first(&bytes, path)?;
            Ok((mesh, Some(FirstFrame::Obj(face_lines))))
        }
        MeshFormat::Off => {
            let (mesh, faces) = off::parse_first(&bytes, path)?;
            Ok((mesh, Some(FirstFrame::Off(faces))))
        }
        MeshFormat::Ply => {
            let (mesh, faces) = ply::parse_first(&bytes, path)?;
            Ok((mesh, faces.map(FirstFrame::Ply)))
        }
        MeshFormat::Stl => {
            let (mesh, welding) = stl::parse_first(&bytes, path)?;
            Ok((mesh, Some(FirstFrame::Stl(welding))))
        }
    }
}

/// A later frame of a sequence, read by [`open_frame`].
#[derive(Debug, Clone, PartialEq)]
pub enum Frame {
    /// A frame whose triangles are the first frame's, so only its positions were read: an
    /// OBJ frame whose face lines repeat the first frame's, an OFF frame whose face text or a
    /// PLY frame whose header and face bytes do, or an STL frame of as many triangles, its corners joined as the first
    /// frame's were.
    Repeating(Positions),
    /// Any other frame, read whole, for the caller to compare with the first.
    Whole(MeshFile),
}

/// Reads a later frame of a sequence whose first frame, if not `None`, gave `first`. Errors
/// are those of [`open`], and for STL a corner that this frame parts from the vertex the
/// first frame joined it into. The file is read into a buffer the thread reuses
/// ([`crate::io::byte_source::with_file_bytes`]), since a folder holds many such files.
pub fn open_frame(path: &Path, first: Option<&FirstFrame>) -> Result<Frame> {
    crate::io::byte_source::with_file_bytes(path, |bytes| {
        let format = format_of(bytes, path)?;
        let repeating = match (format, first) {
            (MeshFormat::Obj, Some(FirstFrame::Obj(faces))) => {
                obj::parse_repeating(bytes, path, faces)?
            }
            (MeshFormat::Off, Some(FirstFrame::Off(faces))) => {
                off::parse_repeating(bytes, path, faces)?
            }
            (MeshFormat::Ply, Some(FirstFrame::Ply(faces))) => {
                ply::parse_repeating(bytes, path, faces)?
            }
            (MeshFormat::Stl, Some(FirstFrame::Stl(welding))) => {
                stl::parse_repeating(bytes, path, welding)?
            }
            _ => None,
        };
        match repeating {
            Some(positions) => Ok(Frame::Repeating(positions)),
            None => format.parse(bytes, path).map(Frame::Whole),
        }
    })
}

/// The bytes of a mesh file and the format [`open`] reads them in.
fn read_with_format(path: &Path) -> Result<(Vec<u8>, MeshFormat)> {
    let bytes = crate::io::byte_source::read_file(path)?;
    let format = format_of(&bytes, path)?;
    Ok((bytes, format))
}

/// The format [`open`] reads `bytes` (the contents of `path`) in.
fn format_of(bytes: &[u8], path: &Path) -> Result<MeshFormat> {
    if let Some(kind) = not_a_mesh(bytes, path) {
        return Err(crate::error::Error::Unsupported {
            path: path.to_path_buf(),
            message: format!("is {kind}, not a mesh (OBJ, PLY, OFF or STL)"),
        });
    }
    Ok(if bytes.starts_with(b"ply") {
        MeshFormat::Ply
    } else {
        MeshFormat::from_extension(path).unwrap_or_else(|| sniff(bytes))
    })
}

/// The kind of a file that is not a mesh, from its first bytes (or an MDD's extension).
fn not_a_mesh(bytes: &[u8], path: &Path) -> Option<&'static str> {
    let mdd = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("mdd"));
    if bytes.starts_with(crate::io::pc2::MAGIC) {
        Some("a PC2 point cache")
    } else if bytes.starts_with(b"glTF") {
        Some("a binary glTF (GLB)")
    } else if bytes.starts_with(crate::io::npy::MAGIC) {
        Some("a NumPy array")
    } else if crate::io::input::is_zip(bytes) {
        Some("a zip archive (an .npz?)")
    } else if mdd {
        Some("an MDD point cache")
    } else {
        None
    }
}

/// The single-mesh format that `bytes` look like.
pub fn sniff(bytes: &[u8]) -> MeshFormat {
    if bytes.starts_with(b"ply") {
        MeshFormat::Ply
    } else if off::looks_like_off(bytes) {
        MeshFormat::Off
    } else if stl::looks_like_stl(bytes) {
        MeshFormat::Stl
    } else {
        MeshFormat::Obj
    }
}
