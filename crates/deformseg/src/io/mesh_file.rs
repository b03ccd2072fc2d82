//! One mesh file (a frame of a folder sequence, a topology or a rest mesh), in any of the
//! single-mesh formats: OBJ, PLY or OFF, chosen by extension and, failing that, by content.

use std::path::Path;

use crate::error::Result;
use crate::io::{obj, off, ply};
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
}

impl MeshFormat {
    /// The format named by a file's extension (any case), if it is one of these.
    pub fn from_extension(path: &Path) -> Option<Self> {
        let extension = path.extension()?.to_str()?.to_ascii_lowercase();
        match extension.as_str() {
            "obj" => Some(Self::Obj),
            "ply" => Some(Self::Ply),
            "off" => Some(Self::Off),
            _ => None,
        }
    }

    /// The format's usual extension, lower case.
    pub fn extension(self) -> &'static str {
        match self {
            Self::Obj => "obj",
            Self::Ply => "ply",
            Self::Off => "off",
        }
    }

    /// Parses `bytes` (the contents of `path`) in this format.
    pub fn parse(self, bytes: &[u8], path: &Path) -> Result<MeshFile> {
        match self {
            Self::Obj => obj::parse(bytes, path),
            Self::Ply => ply::parse(bytes, path),
            Self::Off => off::parse(bytes, path),
        }
    }
}

/// Reads a mesh file in the format its extension names, or, for an unknown extension, the
/// one its first bytes show (`ply`, `OFF`), else OBJ.
pub fn open(path: &Path) -> Result<MeshFile> {
    let bytes = crate::io::byte_source::read_file(path)?;
    let format = MeshFormat::from_extension(path).unwrap_or_else(|| sniff(&bytes));
    format.parse(&bytes, path)
}

/// The single-mesh format that `bytes` look like.
pub fn sniff(bytes: &[u8]) -> MeshFormat {
    if bytes.starts_with(b"ply") {
        MeshFormat::Ply
    } else if off::looks_like_off(bytes) {
        MeshFormat::Off
    } else {
        MeshFormat::Obj
    }
}
