//! OFF (Object File Format, Geomview's): one mesh per file, as text.
//!
//! `OFF` (or `COFF`, `NOFF`, `CNOFF`, `STOFF`...: any keyword ending in `OFF` but `4OFF` and
//! `nOFF`), optionally followed on the same line by the counts; then `V F E`; then V vertex
//! lines whose first three numbers are x y z (colours, normals or texture coordinates after
//! them are ignored); then F face lines `n i1 … in` (0-based indices, a colour after them
//! ignored), fan-triangulated. `#` starts a comment. Errors name the line.

use super::decimal::Decimal;
use std::io::Write;
use std::path::Path;

use crate::error::{Error, Result};
use crate::io::byte_source::collect;
use crate::io::mesh_file::MeshFile;
use crate::mesh::{Positions, Topology};

/// Reads an OFF mesh from any reader.
pub fn read(reader: impl std::io::Read) -> Result<MeshFile> {
    let path = Path::new("<off>");
    parse(&collect(reader, path)?, path)
}

/// Reads the OFF file at `path`.
pub fn open(path: &Path) -> Result<MeshFile> {
    let bytes = crate::io::byte_source::read_file(path)?;
    parse(&bytes, path)
}

/// Whether `bytes` start (after comments and blank lines) with an OFF keyword.
pub fn looks_like_off(bytes: &[u8]) -> bool {
    let mut lines = Lines::new(bytes);
    matches!(lines.next(), Some((_, words)) if words.first().is_some_and(|w| is_keyword(w)))
}

fn is_keyword(word: &[u8]) -> bool {
    word.ends_with(b"OFF") && !word.ends_with(b"4OFF") && !word.ends_with(b"nOFF")
}

/// Non-empty lines with comments removed, split into words, with their 1-based numbers.
struct Lines<'a> {
    rest: &'a [u8],
    line: usize,
}

impl<'a> Lines<'a> {
    fn new(bytes: &'a [u8]) -> Self {
        Self {
            rest: bytes,
            line: 0,
        }
    }
}

impl<'a> Lines<'a> {
    /// The next non-empty line's words into `words` (cleared first, so that one buffer
    /// serves every vertex and face line), and its number.
    fn next_into(&mut self, words: &mut Vec<&'a [u8]>) -> Option<usize> {
        words.clear();
        while !self.rest.is_empty() {
            let end = memchr::memchr(b'\n', self.rest).unwrap_or(self.rest.len());
            let raw = &self.rest[..end];
            self.rest = self.rest.get(end + 1..).unwrap_or(&[]);
            self.line += 1;
            let text = match memchr::memchr(b'#', raw) {
                Some(hash) => &raw[..hash],
                None => raw,
            };
            words.extend(
                text.split(|b| b.is_ascii_whitespace())
                    .filter(|w| !w.is_empty()),
            );
            if !words.is_empty() {
                return Some(self.line);
            }
        }
        None
    }
}

impl<'a> Iterator for Lines<'a> {
    type Item = (usize, Vec<&'a [u8]>);

    fn next(&mut self) -> Option<Self::Item> {
        let mut words = Vec::new();
        self.next_into(&mut words).map(|line| (line, words))
    }
}

/// Parses the OFF file `bytes`, whose name `path` is used in errors.
pub fn parse(bytes: &[u8], path: &Path) -> Result<MeshFile> {
    parse_first(bytes, path).map(|(mesh, _)| mesh)
}

/// The text of a first frame after its last vertex line (its faces, to the end of the
/// file): a later frame that repeats it is read without parsing its faces
/// ([`parse_repeating`]), as an OBJ frame whose face lines repeat the first's is.
#[derive(Debug, Clone, PartialEq)]
pub struct FaceText {
    /// The face count of the counts line.
    count: usize,
    /// The text after the last vertex line.
    faces: Vec<u8>,
}

/// [`parse`], with the text of the first frame's faces, by which later frames are read.
pub fn parse_first(bytes: &[u8], path: &Path) -> Result<(MeshFile, FaceText)> {
    let (mut lines, faces, mut mesh) = parse_vertices(bytes, path)?;
    let face_text = FaceText {
        count: faces,
        faces: lines.rest.to_vec(),
    };
    let vertices = mesh.positions.len();
    let mut words = Vec::new();
    for face in 0..faces {
        let line = lines.next_into(&mut words).ok_or_else(|| Error::Parse {
            path: path.to_path_buf(),
            line: lines.line + 1,
            message: format!("the file ends at face {face} of {faces}"),
        })?;
        read_face(&words, line, face, vertices, path, &mut mesh)?;
    }
    Ok((mesh, face_text))
}

/// The vertex positions of a later frame whose face count and text after its last vertex
/// line are the first frame's `first`, read without parsing its faces (they give the first
/// frame's triangles); `None` when either differs, for the caller to parse the frame whole.
/// Errors in its header and vertices are those of [`parse`].
pub fn parse_repeating(bytes: &[u8], path: &Path, first: &FaceText) -> Result<Option<Positions>> {
    let (lines, faces, mesh) = parse_vertices(bytes, path)?;
    let repeats = faces == first.count && lines.rest == first.faces.as_slice();
    Ok(repeats.then_some(mesh.positions))
}

/// The keyword, the counts and the vertices: the lines left (the faces), the face count, and
/// the mesh with its positions.
fn parse_vertices<'a>(bytes: &'a [u8], path: &Path) -> Result<(Lines<'a>, usize, MeshFile)> {
    let error = |line: usize, message: String| Error::Parse {
        path: path.to_path_buf(),
        line,
        message,
    };
    let mut lines = Lines::new(bytes);
    let (line, words) = lines
        .next()
        .ok_or_else(|| error(1, "empty file: no OFF keyword".into()))?;
    if !is_keyword(words[0]) {
        return Err(error(
            line,
            "not an OFF file: the first word is not OFF".into(),
        ));
    }
    let (count_line, counts) = if words.len() > 1 {
        (line, words[1..].to_vec())
    } else {
        lines
            .next()
            .ok_or_else(|| error(line + 1, "the file ends before the counts line".into()))?
    };
    let count = |k: usize, what: &str| -> Result<usize> {
        let word = counts
            .get(k)
            .ok_or_else(|| error(count_line, format!("the counts line has no {what}")))?;
        parse_integer(word)
            .and_then(|n| usize::try_from(n).ok())
            .ok_or_else(|| {
                error(
                    count_line,
                    format!("{what} {} is not a count", crate::io::excerpt::quoted(word)),
                )
            })
    };
    let (vertices, faces) = (count(0, "vertex count")?, count(1, "face count")?);
    // Each vertex or face takes at least one line of two bytes: reject counts the file cannot
    // hold before reserving memory for them.
    if vertices.saturating_add(faces).saturating_mul(2) > bytes.len() {
        return Err(error(
            count_line,
            format!(
                "{vertices} vertices and {faces} faces cannot fit in a file of {} bytes",
                bytes.len()
            ),
        ));
    }
    let mut mesh = MeshFile {
        positions: Vec::with_capacity(vertices),
        triangles: Vec::with_capacity(faces),
        triangle_lines: Vec::with_capacity(faces),
    };
    let mut words = Vec::new();
    for vertex in 0..vertices {
        let line = lines.next_into(&mut words).ok_or_else(|| {
            error(
                lines.line + 1,
                format!("the file ends at vertex {vertex} of {vertices}"),
            )
        })?;
        if words.len() < 3 {
            return Err(error(
                line,
                format!("vertex {vertex} has {} numbers, not 3", words.len()),
            ));
        }
        let mut position = [0.0; 3];
        for (axis, word) in position.iter_mut().zip(&words) {
            *axis = fast_float2::parse::<f64, _>(word).map_err(|_| {
                error(
                    line,
                    format!("{} is not a number", crate::io::excerpt::quoted(word)),
                )
            })?;
        }
        if position.iter().any(|c| !c.is_finite()) {
            return Err(Error::NonFiniteCoordinate {
                path: path.to_path_buf(),
                line,
                frame: 0,
                vertex,
            });
        }
        mesh.positions.push(position);
    }
    Ok((lines, faces, mesh))
}

fn parse_integer(word: &[u8]) -> Option<i64> {
    std::str::from_utf8(word).ok()?.parse().ok()
}

fn read_face(
    words: &[&[u8]],
    line: usize,
    face: usize,
    vertices: usize,
    path: &Path,
    mesh: &mut MeshFile,
) -> Result<()> {
    let error = |message: String| Error::Parse {
        path: path.to_path_buf(),
        line,
        message,
    };
    let n = parse_integer(words[0])
        .and_then(|n| usize::try_from(n).ok())
        .ok_or_else(|| {
            error(format!(
                "face {face}: {} is not a vertex count",
                crate::io::excerpt::quoted(words[0])
            ))
        })?;
    if n < 3 {
        return Err(error(format!(
            "face {face} has {n} vertices; a face needs at least 3"
        )));
    }
    if words.len() < n + 1 {
        return Err(error(format!(
            "face {face} declares {n} vertices but lists {}",
            words.len() - 1
        )));
    }
    let mut corners = Vec::with_capacity(n);
    for word in &words[1..=n] {
        let index = parse_integer(word).ok_or_else(|| {
            error(format!(
                "face {face}: {} is not an index",
                crate::io::excerpt::quoted(word)
            ))
        })?;
        if index < 0 || index as u64 >= vertices as u64 {
            return Err(Error::IndexOutOfRange {
                path: path.to_path_buf(),
                location: format!("line {line}"),
                face,
                index,
                vertices,
            });
        }
        corners.push(index as u32);
    }
    for triangle in crate::mesh::fan_triangles(&corners) {
        mesh.triangles.push(triangle);
        mesh.triangle_lines.push(line as u32);
    }
    Ok(())
}

/// Writes one mesh as OFF text, with shortest round-trip decimal coordinates ([`Decimal`]).
pub fn write(
    mut writer: impl Write,
    positions: &[[f64; 3]],
    topology: &Topology,
) -> std::io::Result<()> {
    use std::fmt::Write as _;
    let mut text = String::with_capacity(positions.len() * 40 + topology.triangles.len() * 20);
    let _ = writeln!(
        text,
        "OFF\n{} {} 0",
        positions.len(),
        topology.triangles.len()
    );
    for &[x, y, z] in positions {
        let _ = writeln!(text, "{} {} {}", Decimal(x), Decimal(y), Decimal(z));
    }
    for [a, b, c] in &topology.triangles {
        let _ = writeln!(text, "3 {a} {b} {c}");
    }
    writer.write_all(text.as_bytes())
}
