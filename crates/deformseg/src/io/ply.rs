//! Stanford PLY: one mesh per file, ascii or binary (little- or big-endian).
//!
//! Read: the `vertex` element's `x`, `y`, `z` (any numeric type), and the `face` element's
//! `vertex_indices` or `vertex_index` list (any integer count and item types), polygons
//! fan-triangulated. Every other element and property is walked over and ignored. Counts
//! from the header are checked against the bytes that remain before anything is allocated
//! for them. Errors name the line (ascii) or byte offset (binary) at fault.
//!
//! Hand-written: the PLY crates on crates.io either read everything into dynamically typed
//! property maps (slow for millions of vertices) or do not report where a file is wrong.

use std::io::Write;
use std::path::Path;

use crate::error::{Error, Result};
use crate::io::byte_source::collect;
use crate::io::location::Location;
use crate::io::mesh_file::MeshFile;
use crate::mesh::{Positions, Topology};

/// Reads a PLY mesh from any reader.
pub fn read(reader: impl std::io::Read) -> Result<MeshFile> {
    let path = Path::new("<ply>");
    parse(&collect(reader, path)?, path)
}

/// Reads the PLY file at `path`.
pub fn open(path: &Path) -> Result<MeshFile> {
    let bytes = crate::io::byte_source::read_file(path)?;
    parse(&bytes, path)
}

/// How the body is encoded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Encoding {
    /// Whitespace-separated text.
    Ascii,
    /// Little-endian binary.
    LittleEndian,
    /// Big-endian binary.
    BigEndian,
}

/// A scalar type of the PLY header.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScalarType {
    /// int8 / char
    I8,
    /// uint8 / uchar
    U8,
    /// int16 / short
    I16,
    /// uint16 / ushort
    U16,
    /// int32 / int
    I32,
    /// uint32 / uint
    U32,
    /// float32 / float
    F32,
    /// float64 / double
    F64,
}

impl ScalarType {
    fn from_name(name: &str) -> Option<Self> {
        Some(match name {
            "char" | "int8" => Self::I8,
            "uchar" | "uint8" => Self::U8,
            "short" | "int16" => Self::I16,
            "ushort" | "uint16" => Self::U16,
            "int" | "int32" => Self::I32,
            "uint" | "uint32" => Self::U32,
            "float" | "float32" => Self::F32,
            "double" | "float64" => Self::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Self::I8 | Self::U8 => 1,
            Self::I16 | Self::U16 => 2,
            Self::I32 | Self::U32 | Self::F32 => 4,
            Self::F64 => 8,
        }
    }

    fn is_integer(self) -> bool {
        !matches!(self, Self::F32 | Self::F64)
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Property {
    Scalar {
        name: String,
        kind: ScalarType,
    },
    List {
        name: String,
        count: ScalarType,
        item: ScalarType,
    },
}

impl Property {
    /// Fewest bytes (binary) an item of this property can take.
    fn min_bytes(&self) -> usize {
        match self {
            Property::Scalar { kind, .. } => kind.size(),
            Property::List { count, .. } => count.size(),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
struct Element {
    name: String,
    count: u64,
    properties: Vec<Property>,
    /// 1-based header line, for errors.
    line: usize,
}

/// The parsed header.
#[derive(Debug, Clone, PartialEq)]
struct Header {
    encoding: Encoding,
    elements: Vec<Element>,
    /// Byte offset of the body.
    body: usize,
    /// Lines in the header (the body's first line is `lines + 1`).
    lines: usize,
}

fn header_error(path: &Path, line: usize, message: impl Into<String>) -> Error {
    Error::Parse {
        path: path.to_path_buf(),
        line,
        message: message.into(),
    }
}

fn parse_header(bytes: &[u8], path: &Path) -> Result<Header> {
    if !bytes.starts_with(b"ply") {
        return Err(header_error(
            path,
            1,
            "not a PLY file: it does not start with \"ply\"",
        ));
    }
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    let mut position = 0;
    let mut line_number = 0;
    loop {
        let Some(length) = memchr::memchr(b'\n', &bytes[position..]) else {
            return Err(header_error(
                path,
                line_number + 1,
                "the header has no end_header line",
            ));
        };
        line_number += 1;
        let raw = &bytes[position..position + length];
        position += length + 1;
        let text = std::str::from_utf8(raw)
            .map_err(|_| header_error(path, line_number, "header line is not UTF-8"))?
            .trim_end_matches('\r');
        let words: Vec<&str> = text.split_ascii_whitespace().collect();
        match words.as_slice() {
            ["ply"] if line_number == 1 => {}
            [] | ["comment", ..] | ["obj_info", ..] => {}
            ["format", kind, _version] => {
                encoding = Some(match *kind {
                    "ascii" => Encoding::Ascii,
                    "binary_little_endian" => Encoding::LittleEndian,
                    "binary_big_endian" => Encoding::BigEndian,
                    other => {
                        return Err(header_error(
                            path,
                            line_number,
                            format!("unknown format {other:?}"),
                        ));
                    }
                });
            }
            ["element", name, count] => {
                let count = count.parse::<u64>().map_err(|_| {
                    header_error(
                        path,
                        line_number,
                        format!("element count {count:?} is not a number"),
                    )
                })?;
                elements.push(Element {
                    name: (*name).to_owned(),
                    count,
                    properties: Vec::new(),
                    line: line_number,
                });
            }
            ["property", rest @ ..] => {
                let property = parse_property(rest).ok_or_else(|| {
                    header_error(
                        path,
                        line_number,
                        format!("malformed property line {text:?}"),
                    )
                })?;
                elements
                    .last_mut()
                    .ok_or_else(|| {
                        header_error(path, line_number, "a property before any element")
                    })?
                    .properties
                    .push(property);
            }
            ["end_header"] => break,
            _ => {
                return Err(header_error(
                    path,
                    line_number,
                    format!("unexpected header line {text:?}"),
                ));
            }
        }
    }
    let encoding =
        encoding.ok_or_else(|| header_error(path, line_number, "the header has no format line"))?;
    Ok(Header {
        encoding,
        elements,
        body: position,
        lines: line_number,
    })
}

fn parse_property(words: &[&str]) -> Option<Property> {
    match words {
        ["list", count, item, name] => {
            let (count, item) = (ScalarType::from_name(count)?, ScalarType::from_name(item)?);
            count.is_integer().then(|| Property::List {
                name: (*name).to_owned(),
                count,
                item,
            })
        }
        [kind, name] => Some(Property::Scalar {
            name: (*name).to_owned(),
            kind: ScalarType::from_name(kind)?,
        }),
        _ => None,
    }
}

/// Parses the PLY file `bytes`, whose name `path` is used in errors.
pub fn parse(bytes: &[u8], path: &Path) -> Result<MeshFile> {
    parse_first(bytes, path).map(|(mesh, _)| mesh)
}

/// A first frame's header and the bytes of its faces, when its elements are a vertex element
/// and then a face element: a later frame that repeats both is read without parsing its
/// faces ([`parse_repeating`]), as an OBJ frame whose face lines repeat the first's is.
#[derive(Debug, Clone, PartialEq)]
pub struct FaceBytes {
    /// The header's bytes, `ply` to `end_header` and its line end.
    header_bytes: Vec<u8>,
    /// The header as parsed: a later frame that begins with the same bytes has it too.
    header: Header,
    /// Everything after the last vertex: the face element, to the end of the file.
    faces: Vec<u8>,
}

/// [`parse`], with the first frame's face bytes when its layout lets later frames repeat them.
pub fn parse_first(bytes: &[u8], path: &Path) -> Result<(MeshFile, Option<FaceBytes>)> {
    let header = parse_header(bytes, path)?;
    let (mesh, after_vertices) = parse_body(bytes, &header, path)?;
    let faces = vertices_then_faces(&header).then(|| FaceBytes {
        header_bytes: bytes[..header.body].to_vec(),
        faces: bytes[after_vertices..].to_vec(),
        header,
    });
    Ok((mesh, faces))
}

/// The vertex positions of a later frame whose header and face bytes are the first frame's
/// `first`, read without parsing its faces (they give the first frame's triangles); `None`
/// when either differs, for the caller to parse the frame whole. Errors in its vertices are
/// those of [`parse`].
pub fn parse_repeating(bytes: &[u8], path: &Path, first: &FaceBytes) -> Result<Option<Positions>> {
    if !bytes.starts_with(&first.header_bytes) {
        return Ok(None);
    }
    let mut body = Body::new(bytes, &first.header, path);
    let vertex = &first.header.elements[0];
    body.check_count(vertex)?;
    let mut mesh = MeshFile {
        positions: Vec::new(),
        triangles: Vec::new(),
        triangle_lines: Vec::new(),
    };
    read_vertices(&mut body, vertex, &mut mesh)?;
    Ok((bytes[body.position..] == first.faces[..]).then_some(mesh.positions))
}

/// Whether the header's elements are `vertex` and then `face`, nothing else.
fn vertices_then_faces(header: &Header) -> bool {
    let names: Vec<&str> = header.elements.iter().map(|e| e.name.as_str()).collect();
    names == ["vertex", "face"]
}

/// The mesh of the body after `header`, and the byte at which its vertices end.
fn parse_body(bytes: &[u8], header: &Header, path: &Path) -> Result<(MeshFile, usize)> {
    let mut body = Body::new(bytes, header, path);
    let mut mesh = MeshFile {
        positions: Vec::new(),
        triangles: Vec::new(),
        triangle_lines: Vec::new(),
    };
    let mut seen_vertices = false;
    let mut after_vertices = header.body;
    for element in &header.elements {
        body.check_count(element)?;
        match element.name.as_str() {
            "vertex" => {
                read_vertices(&mut body, element, &mut mesh)?;
                seen_vertices = true;
                after_vertices = body.position;
            }
            "face" => {
                if !seen_vertices {
                    return Err(header_error(
                        path,
                        element.line,
                        "the face element comes before the vertex element",
                    ));
                }
                read_faces(&mut body, element, &mut mesh)?;
            }
            // An element without properties holds no data, whatever its count (which could
            // otherwise make an endless loop of reading nothing).
            _ if element.properties.is_empty() => {}
            _ => {
                for _ in 0..element.count {
                    for property in &element.properties {
                        body.skip(property)?;
                    }
                }
            }
        }
    }
    if !seen_vertices {
        return Err(header_error(
            path,
            header.lines,
            "the header declares no vertex element",
        ));
    }
    Ok((mesh, after_vertices))
}

fn read_vertices(body: &mut Body, element: &Element, mesh: &mut MeshFile) -> Result<()> {
    let axis_of = |name: &str| ["x", "y", "z"].iter().position(|&a| a == name);
    for axis in ["x", "y", "z"] {
        let present = element
            .properties
            .iter()
            .any(|p| matches!(p, Property::Scalar { name, .. } if name == axis));
        if !present {
            return Err(header_error(
                body.path,
                element.line,
                format!("the vertex element has no scalar property {axis}"),
            ));
        }
    }
    // Which axis each property gives, worked out once rather than by name at every vertex.
    let plan: Vec<(&Property, Option<(usize, ScalarType)>)> = element
        .properties
        .iter()
        .map(|property| match property {
            Property::Scalar { kind, name } => (property, axis_of(name).map(|a| (a, *kind))),
            Property::List { .. } => (property, None),
        })
        .collect();
    mesh.positions.reserve(body.capacity_for(element));
    for vertex in 0..element.count as usize {
        let mut position = [0.0; 3];
        let start = body.location();
        for (property, axis) in &plan {
            match axis {
                Some((axis, kind)) => position[*axis] = body.number(*kind)?,
                None => body.skip(property)?,
            }
        }
        if position.iter().any(|c| !c.is_finite()) {
            return Err(body.non_finite(start, vertex));
        }
        mesh.positions.push(position);
    }
    Ok(())
}

fn read_faces(body: &mut Body, element: &Element, mesh: &mut MeshFile) -> Result<()> {
    let is_index_list = |p: &Property| {
        matches!(p, Property::List { name, item, .. }
            if (name == "vertex_indices" || name == "vertex_index") && item.is_integer())
    };
    if !element.properties.iter().any(is_index_list) {
        return Err(header_error(
            body.path,
            element.line,
            "the face element has no integer list vertex_indices or vertex_index",
        ));
    }
    let vertices = mesh.positions.len();
    mesh.triangles.reserve(body.capacity_for(element));
    let mut corners = Vec::new();
    // Which property is the index list, worked out once rather than by name at every face.
    let indices: Vec<bool> = element.properties.iter().map(is_index_list).collect();
    for face in 0..element.count as usize {
        let start = body.location();
        for (property, &is_indices) in element.properties.iter().zip(&indices) {
            match property {
                Property::List { count, item, .. } if is_indices => {
                    corners.clear();
                    let n = body.list_length(*count, *item)?;
                    for _ in 0..n {
                        let index = body.integer(*item)?;
                        if index < 0 || index as u64 >= vertices as u64 {
                            return Err(Error::IndexOutOfRange {
                                path: body.path.to_path_buf(),
                                location: start.describe(),
                                face,
                                index,
                                vertices,
                            });
                        }
                        corners.push(index as u32);
                    }
                }
                _ => body.skip(property)?,
            }
        }
        if corners.len() < 3 {
            return Err(body.error_at(
                start,
                format!(
                    "face {face} has {} vertices; a face needs at least 3",
                    corners.len()
                ),
            ));
        }
        for triangle in crate::mesh::fan_triangles(&corners) {
            mesh.triangles.push(triangle);
            if let Location::Line(line) = start {
                mesh.triangle_lines.push(line as u32);
            }
        }
    }
    Ok(())
}

/// A cursor over the body, ascii or binary.
struct Body<'a> {
    bytes: &'a [u8],
    position: usize,
    line: usize,
    encoding: Encoding,
    path: &'a Path,
}

impl<'a> Body<'a> {
    fn new(bytes: &'a [u8], header: &Header, path: &'a Path) -> Self {
        Self {
            bytes,
            position: header.body,
            line: header.lines + 1,
            encoding: header.encoding,
            path,
        }
    }

    fn location(&mut self) -> Location {
        match self.encoding {
            Encoding::Ascii => {
                self.skip_space();
                Location::Line(self.line)
            }
            _ => Location::Byte(self.position),
        }
    }

    fn error_at(&self, location: Location, message: String) -> Error {
        location.error(self.path, message)
    }

    fn non_finite(&self, location: Location, vertex: usize) -> Error {
        match location {
            Location::Line(line) => Error::NonFiniteCoordinate {
                path: self.path.to_path_buf(),
                line,
                frame: 0,
                vertex,
            },
            Location::Byte(offset) => Error::NonFiniteSample {
                path: self.path.to_path_buf(),
                offset: offset as u64,
                frame: 0,
                vertex,
            },
        }
    }

    fn remaining(&self) -> usize {
        self.bytes.len() - self.position
    }

    /// Rejects an element whose count could not fit in the bytes that remain: each item takes
    /// at least its properties' smallest sizes (binary), or two bytes per value (ascii).
    fn check_count(&mut self, element: &Element) -> Result<()> {
        let per_item: usize = match self.encoding {
            Encoding::Ascii => 2 * element.properties.len(),
            _ => element.properties.iter().map(Property::min_bytes).sum(),
        };
        let needed = element.count.saturating_mul(per_item as u64);
        if needed > self.remaining() as u64 + 1 {
            let location = self.location();
            return Err(self.error_at(
                location,
                format!(
                    "{} {} elements (declared on header line {}) need at least {needed} bytes, but {} remain",
                    element.count,
                    element.name,
                    element.line,
                    self.remaining()
                ),
            ));
        }
        Ok(())
    }

    /// How many items to reserve for: the count, already checked against the remaining bytes.
    fn capacity_for(&self, element: &Element) -> usize {
        element.count.min(self.remaining() as u64) as usize
    }

    fn skip_space(&mut self) {
        while let Some(&b) = self.bytes.get(self.position) {
            match b {
                b'\n' => self.line += 1,
                b' ' | b'\t' | b'\r' => {}
                _ => break,
            }
            self.position += 1;
        }
    }

    fn token(&mut self) -> Result<&'a [u8]> {
        self.skip_space();
        let start = self.position;
        while self
            .bytes
            .get(self.position)
            .is_some_and(|b| !b.is_ascii_whitespace())
        {
            self.position += 1;
        }
        if start == self.position {
            return Err(self.error_at(
                Location::Line(self.line),
                "the file ends before the data the header declares".into(),
            ));
        }
        Ok(&self.bytes[start..self.position])
    }

    fn binary<const N: usize>(&mut self) -> Result<[u8; N]> {
        let Some(chunk) = self.bytes.get(self.position..self.position + N) else {
            return Err(self.error_at(
                Location::Byte(self.position),
                "the file ends before the data the header declares".into(),
            ));
        };
        self.position += N;
        let mut array: [u8; N] = chunk.try_into().expect("N bytes");
        if self.encoding == Encoding::BigEndian {
            array.reverse();
        }
        Ok(array)
    }

    /// A value of type `kind` as f64 (integers exactly up to 2⁵³).
    fn number(&mut self, kind: ScalarType) -> Result<f64> {
        if self.encoding == Encoding::Ascii {
            let line = self.line;
            let token = self.token()?;
            return fast_float2::parse::<f64, _>(token).map_err(|_| {
                self.error_at(
                    Location::Line(line),
                    format!("{} is not a number", crate::io::excerpt::quoted(token)),
                )
            });
        }
        Ok(match kind {
            ScalarType::F32 => f64::from(f32::from_le_bytes(self.binary()?)),
            ScalarType::F64 => f64::from_le_bytes(self.binary()?),
            _ => self.integer(kind)? as f64,
        })
    }

    /// An integer of type `kind` (a float type is read and must hold an integer).
    fn integer(&mut self, kind: ScalarType) -> Result<i64> {
        if self.encoding == Encoding::Ascii {
            let line = self.line;
            let token = self.token()?;
            return std::str::from_utf8(token)
                .ok()
                .and_then(|t| t.parse::<i64>().ok())
                .ok_or_else(|| {
                    self.error_at(
                        Location::Line(line),
                        format!("{} is not an integer", crate::io::excerpt::quoted(token)),
                    )
                });
        }
        let start = self.position;
        Ok(match kind {
            ScalarType::I8 => i64::from(i8::from_le_bytes(self.binary()?)),
            ScalarType::U8 => i64::from(u8::from_le_bytes(self.binary()?)),
            ScalarType::I16 => i64::from(i16::from_le_bytes(self.binary()?)),
            ScalarType::U16 => i64::from(u16::from_le_bytes(self.binary()?)),
            ScalarType::I32 => i64::from(i32::from_le_bytes(self.binary()?)),
            ScalarType::U32 => i64::from(u32::from_le_bytes(self.binary()?)),
            ScalarType::F32 | ScalarType::F64 => {
                return Err(
                    self.error_at(Location::Byte(start), "an integer type was expected".into())
                );
            }
        })
    }

    /// A list's length, checked against the bytes that remain.
    fn list_length(&mut self, count: ScalarType, item: ScalarType) -> Result<usize> {
        let location = self.location();
        let n = self.integer(count)?;
        let item_bytes = match self.encoding {
            Encoding::Ascii => 2,
            _ => item.size() as i64,
        };
        if n < 0 || n.saturating_mul(item_bytes) > self.remaining() as i64 + 1 {
            return Err(self.error_at(
                location,
                format!(
                    "a list of {n} items cannot fit in the {} bytes that remain",
                    self.remaining()
                ),
            ));
        }
        Ok(n as usize)
    }

    fn skip(&mut self, property: &Property) -> Result<()> {
        match property {
            Property::Scalar { kind, .. } => {
                self.number(*kind)?;
            }
            Property::List { count, item, .. } => {
                let n = self.list_length(*count, *item)?;
                for _ in 0..n {
                    self.number(*item)?;
                }
            }
        }
        Ok(())
    }
}

/// Writes one mesh as binary little-endian PLY, coordinates as float32 (`double: false`) or
/// float64, faces as uchar-counted int lists.
pub fn write(
    mut writer: impl Write,
    positions: &[[f64; 3]],
    topology: &Topology,
    double: bool,
) -> std::io::Result<()> {
    let kind = if double { "double" } else { "float" };
    let header = format!(
        "ply\nformat binary_little_endian 1.0\ncomment written by deformseg\nelement vertex {}\nproperty {kind} x\nproperty {kind} y\nproperty {kind} z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
        positions.len(),
        topology.triangles.len()
    );
    let mut body =
        Vec::with_capacity(header.len() + positions.len() * 24 + topology.triangles.len() * 13);
    body.extend_from_slice(header.as_bytes());
    for &coordinate in positions.iter().flatten() {
        if double {
            body.extend_from_slice(&coordinate.to_le_bytes());
        } else {
            body.extend_from_slice(&(coordinate as f32).to_le_bytes());
        }
    }
    for triangle in &topology.triangles {
        body.push(3);
        for &index in triangle {
            body.extend_from_slice(&(index as i32).to_le_bytes());
        }
    }
    writer.write_all(&body)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An ascii triangle whose third vertex is at height `z`, with the faces `faces`.
    fn frame(z: f64, faces: &str) -> Vec<u8> {
        format!(
            "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 {z}\n0 1 0\n{faces}"
        )
        .into_bytes()
    }

    #[test]
    fn a_frame_is_read_by_its_vertices_only_under_the_first_frame_s_header_and_layout() {
        let path = Path::new("f.ply");
        let faces = "3 0 1 2\n3 0 2 3\n";
        let (first, repeat) = parse_first(&frame(0.0, faces), path).unwrap();
        let repeat = repeat.expect("a vertex element, then a face element");
        let later = frame(0.75, faces);
        // (`mesh_files`'s tests read a repeating frame both ways, in every format.)
        let positions = parse_repeating(&later, path, &repeat).unwrap().unwrap();
        assert_eq!((positions[2], first.triangles.len()), ([1.0, 1.0, 0.75], 2));
        // Another header is the caller's to parse whole and compare.
        let commented = String::from_utf8(later)
            .unwrap()
            .replacen("ply\n", "ply\ncomment x\n", 1);
        assert_eq!(
            parse_repeating(commented.as_bytes(), path, &repeat).unwrap(),
            None
        );
        // A layout with another element after the faces is always parsed whole.
        let edges = String::from_utf8(frame(0.0, faces)).unwrap().replacen(
            "end_header",
            "element edge 0\nproperty int a\nend_header",
            1,
        );
        assert_eq!(parse_first(edges.as_bytes(), path).unwrap().1, None);
    }

    #[test]
    fn element_without_properties_and_a_huge_count_reads_nothing_at_once() {
        // Found by fuzzing: 4·10¹² items of nothing made an endless loop.
        let text = b"ply\nformat ascii 1.0\nelement junk 4000000000000\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
        let mesh = read(text.as_slice()).unwrap();
        assert_eq!(mesh.triangles, vec![[0, 1, 2]]);
    }

    #[test]
    fn other_elements_and_properties_are_walked_over() {
        let text = b"ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 3\nproperty uchar red\nproperty float x\nproperty float y\nproperty float z\nproperty list uchar float extra\nelement face 1\nproperty uchar flags\nproperty list uchar uint vertex_index\nelement edge 1\nproperty int a\nend_header\n9 0 0 0 2 5 5\n9 1 0 0 0\n9 0 1 0 1 7\n4 3 0 1 2\n7\n";
        let mesh = read(text.as_slice()).unwrap();
        assert_eq!(
            mesh.positions,
            vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
        );
        assert_eq!(
            (mesh.triangles, mesh.triangle_lines),
            (vec![[0, 1, 2]], vec![19])
        );
    }

    #[test]
    fn binary_big_and_little_endian_read_the_same_mesh() {
        let header = |order: &str| {
            format!(
                "ply\nformat binary_{order}_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar ushort vertex_indices\nend_header\n"
            )
        };
        let coordinates = [0.0f32, 0.0, 0.0, 1.5, 0.0, 0.0, 0.0, 2.5, 0.0];
        let mut little = header("little").into_bytes();
        let mut big = header("big").into_bytes();
        for c in coordinates {
            little.extend_from_slice(&c.to_le_bytes());
            big.extend_from_slice(&c.to_be_bytes());
        }
        little.push(3);
        big.push(3);
        for i in [0u16, 1, 2] {
            little.extend_from_slice(&i.to_le_bytes());
            big.extend_from_slice(&i.to_be_bytes());
        }
        let (a, b) = (
            read(little.as_slice()).unwrap(),
            read(big.as_slice()).unwrap(),
        );
        assert_eq!(a, b);
        assert_eq!(a.positions[2], [0.0, 2.5, 0.0]);
    }
}
