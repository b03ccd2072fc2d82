//! STL (stereolithography): one mesh per file, binary or text, as a list of triangles that
//! each store their own three corners.
//!
//! **Corners joined into vertices.** STL has no shared vertices. Strain needs only the
//! triangles, but the smoothing of `--method auto`'s first pass, its test of rigid parts and
//! the report's viewer need to know which corners are one vertex, and `convert` should
//! write a mesh with shared vertices. So the corners of the *first* frame whose coordinates
//! are bit for bit equal (−0 taken for 0) are joined into one vertex, numbered in order of
//! first appearance ([`Welding`]), and every later frame of a folder is read through that
//! same joining ([`parse_repeating`]): its vertex list and triangle list are the first
//! frame's, whatever its corners happen to meet or not. Equality, not a distance: a tolerance
//! would join corners that only come close. A simulator or exporter that writes one mesh
//! every frame writes a shared vertex with the same value in each triangle that holds it,
//! so the joining holds; a later frame whose corners of one joined vertex differ (the mesh
//! tears there, or the file was written from a mesh whose seams are split) is an error
//! naming the triangle and corner, since no fixed vertex list describes it.
//!
//! **Binary or text.** Binary: an 80-byte header, a little-endian u32 triangle count, then
//! 50 bytes a triangle (a normal and three corners as 12 float32, and a u16 attribute). Many
//! exporters begin the binary header with `solid`, as text files begin, so the size decides:
//! a file of exactly 84 + 50 × count bytes is binary; otherwise one that begins with `solid`
//! and holds no NUL byte is text (one with NUL bytes is a binary file cut short): `solid name`, then per triangle `facet normal nx ny nz`, `outer loop`, three
//! `vertex x y z`, `endloop`, `endfacet`, and `endsolid name`; several solids in one file are
//! read one after another; keywords in any case. Normals are ignored (a triangle's corners
//! give its orientation). Errors name the line (text) or the byte (binary).
//!
//! Hand-written: the format is small, and a reader of one file (`stl_io`) joins each file's
//! corners on its own, while a sequence needs the first frame's joining applied to every
//! later frame, and errors that name the triangle and corner.

use std::collections::HashMap;
use std::io::Write;
use std::path::Path;

use crate::error::{Error, Result};
use crate::io::byte_source::collect;
use crate::io::location::Location;
use crate::io::mesh_file::MeshFile;
use crate::mesh::{Positions, Topology};

/// Bytes of a binary STL's header, before its triangle count.
const HEADER: usize = 80;
/// Bytes of one triangle of a binary STL: normal and corners (12 float32) and an attribute.
const RECORD: usize = 50;

/// How a first frame's corners were joined into vertices, for reading later frames alike.
#[derive(Debug, Clone, PartialEq)]
pub struct Welding {
    /// For each corner (3 per triangle, in file order), its vertex.
    vertex_of_corner: Vec<u32>,
    /// For each vertex, the first corner joined into it.
    first_corner: Vec<u32>,
}

impl Welding {
    /// Each vertex's position: that of the first corner joined into it.
    fn positions(&self, corners: &Corners) -> Positions {
        let at = |&corner: &u32| corners.positions[corner as usize];
        self.first_corner.iter().map(at).collect()
    }
}

/// One file's corners: 3 per triangle, in file order (T triangles × 3 corners × 3
/// coordinates, in the file's units), with each triangle's place.
struct Corners {
    positions: Vec<[f64; 3]>,
    places: Vec<Location>,
}

/// Reads an STL mesh from any reader, joining its corners into vertices.
pub fn read(reader: impl std::io::Read) -> Result<MeshFile> {
    let path = Path::new("<stl>");
    parse(&collect(reader, path)?, path)
}

/// Reads the STL file at `path`, joining its corners into vertices.
pub fn open(path: &Path) -> Result<MeshFile> {
    let bytes = crate::io::byte_source::read_file(path)?;
    parse(&bytes, path)
}

/// Parses the STL file `bytes`, whose name `path` is used in errors, joining corners of equal
/// coordinates into one vertex each.
///
/// ```
/// use deformseg::io::stl;
/// // Two triangles of a square, as text: four distinct corners among six.
/// let text = "solid square\n\
///   facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 1 1 0\n endloop\n endfacet\n\
///   facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 1 0\n  vertex 0 1 0\n endloop\n endfacet\n\
///   endsolid square\n";
/// let mesh = stl::parse(text.as_bytes(), std::path::Path::new("square.stl"))?;
/// assert_eq!(mesh.positions.len(), 4);
/// assert_eq!(mesh.triangles, vec![[0, 1, 2], [0, 2, 3]]);
/// assert_eq!(mesh.triangle_lines, vec![2, 9]);
/// # Ok::<(), deformseg::Error>(())
/// ```
pub fn parse(bytes: &[u8], path: &Path) -> Result<MeshFile> {
    parse_first(bytes, path).map(|(mesh, _)| mesh)
}

/// [`parse`], with the joining of its corners, by which later frames are read
/// ([`parse_repeating`]).
pub fn parse_first(bytes: &[u8], path: &Path) -> Result<(MeshFile, Welding)> {
    let corners = corners(bytes, path)?;
    let welding = weld(&corners.positions);
    let positions = welding.positions(&corners);
    let triangles = welding
        .vertex_of_corner
        .chunks_exact(3)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    let triangle_lines = corners
        .places
        .iter()
        .filter_map(|place| match place {
            Location::Line(line) => Some(*line as u32),
            Location::Byte(_) => None,
        })
        .collect();
    let mesh = MeshFile {
        positions,
        triangles,
        triangle_lines,
    };
    Ok((mesh, welding))
}

/// The vertex positions of a later frame of a sequence whose first frame was joined by
/// `first`, its corners joined the same way; `None` when it has another number of triangles
/// (for the caller to report by comparing its triangles with the first frame's). A vertex
/// whose corners are not all equal in this frame is an error naming the corner.
pub fn parse_repeating(bytes: &[u8], path: &Path, first: &Welding) -> Result<Option<Positions>> {
    let corners = corners(bytes, path)?;
    if corners.positions.len() != first.vertex_of_corner.len() {
        return Ok(None);
    }
    let positions = first.positions(&corners);
    let parted = first
        .vertex_of_corner
        .iter()
        .zip(&corners.positions)
        .position(|(&vertex, corner)| key(*corner) != key(positions[vertex as usize]));
    match parted {
        None => Ok(Some(positions)),
        Some(corner) => Err(parted_error(&corners, first, corner, path)),
    }
}

/// The error for `corner`, which the first frame joined to an earlier corner that this
/// frame puts elsewhere.
fn parted_error(corners: &Corners, first: &Welding, corner: usize, path: &Path) -> Error {
    let vertex = first.vertex_of_corner[corner] as usize;
    let joined = first.first_corner[vertex] as usize;
    let at = |c: usize| {
        let [x, y, z] = corners.positions[c];
        format!("({x}, {y}, {z})")
    };
    let message = format!(
        "triangle {}, corner {}, is at {}, but the first frame joins it into one vertex with \
         triangle {}, corner {}, here at {}: this frame parts the mesh where the first frame's \
         corners meet; write the frames as OBJ or PLY, which keep their vertices",
        corner / 3,
        corner % 3,
        at(corner),
        joined / 3,
        joined % 3,
        at(joined)
    );
    corners.places[corner / 3].error(path, message)
}

/// The error for a corner with a NaN or infinite coordinate.
fn not_finite(place: Location, triangle: usize, corner: usize, path: &Path) -> Error {
    let message = format!("triangle {triangle}, corner {corner}: a coordinate is not finite");
    place.error(path, message)
}

/// A corner's coordinates as bits, −0 taken for 0, so that equal coordinates are one key.
fn key(position: [f64; 3]) -> [u64; 3] {
    position.map(|c| if c == 0.0 { 0u64 } else { c.to_bits() })
}

/// Joins equal corners into vertices, numbered in order of first appearance.
fn weld(corners: &[[f64; 3]]) -> Welding {
    let mut vertex_of_key: HashMap<[u64; 3], u32> = HashMap::with_capacity(corners.len() / 2);
    let mut first_corner = Vec::new();
    let vertex_of_corner = corners
        .iter()
        .enumerate()
        .map(|(corner, &position)| {
            *vertex_of_key.entry(key(position)).or_insert_with(|| {
                first_corner.push(corner as u32);
                (first_corner.len() - 1) as u32
            })
        })
        .collect();
    Welding {
        vertex_of_corner,
        first_corner,
    }
}

/// Whether `bytes` (a file's first bytes, or all of them) look like STL: they begin with
/// `solid` (after blank space, in any case), or are exactly the size of the binary STL their
/// count gives.
///
/// ```
/// use deformseg::io::stl;
/// assert!(stl::looks_like_stl(b"solid cube\nfacet normal 0 0 1"));
/// assert!(stl::looks_like_stl(&[[0u8; 80].as_slice(), &[0; 4]].concat()));
/// assert!(!stl::looks_like_stl(b"v 0 0 0\nv 1 0 0\n"));
/// ```
pub fn looks_like_stl(bytes: &[u8]) -> bool {
    begins_with_solid(bytes) || binary_count(bytes).is_some()
}

fn begins_with_solid(bytes: &[u8]) -> bool {
    let start = bytes
        .iter()
        .position(|b| !b.is_ascii_whitespace())
        .unwrap_or(bytes.len());
    bytes[start..]
        .get(..5)
        .is_some_and(|word| word.eq_ignore_ascii_case(b"solid"))
}

/// The triangle count of a binary STL, when `bytes` are exactly the size it gives.
fn binary_count(bytes: &[u8]) -> Option<usize> {
    let count = u32::from_le_bytes(bytes.get(HEADER..HEADER + 4)?.try_into().ok()?) as usize;
    (count.checked_mul(RECORD)?.checked_add(HEADER + 4)? == bytes.len()).then_some(count)
}

/// Every corner of the file, binary or text.
fn corners(bytes: &[u8], path: &Path) -> Result<Corners> {
    if let Some(count) = binary_count(bytes) {
        return binary_corners(bytes, count, path);
    }
    // A binary header may begin with `solid` too: a NUL byte, which text never holds and
    // binary floats and counts nearly always do, tells a binary file of the wrong size.
    let binary = memchr::memchr(0, bytes).is_some();
    if begins_with_solid(bytes) && !binary {
        return text_corners(bytes, path);
    }
    Err(wrong_size(bytes, path))
}

/// The error for a file that is neither text STL nor binary STL of the size its count gives.
fn wrong_size(bytes: &[u8], path: &Path) -> Error {
    let message = match bytes.get(HEADER..HEADER + 4) {
        None => format!(
            "not an STL file: {} bytes, too short for a binary STL's 84-byte header and \
             count, and it does not begin with `solid`",
            bytes.len()
        ),
        Some(count) => {
            let count = u64::from(u32::from_le_bytes(count.try_into().expect("4 bytes")));
            format!(
                "not a whole STL file: as binary STL it counts {count} triangles, which take \
                 84 + 50 × {count} = {} bytes, but the file has {} (cut short, or not STL); \
                 and it is not text, as a text STL (`solid …`) is",
                84 + 50 * count,
                bytes.len()
            )
        }
    };
    let offset = if bytes.len() < HEADER + 4 { 0 } else { HEADER };
    Location::Byte(offset).error(path, message)
}

fn binary_corners(bytes: &[u8], count: usize, path: &Path) -> Result<Corners> {
    let mut corners = Corners {
        positions: Vec::with_capacity(3 * count),
        places: Vec::with_capacity(count),
    };
    for triangle in 0..count {
        let record = HEADER + 4 + RECORD * triangle;
        corners.places.push(Location::Byte(record));
        for corner in 0..3 {
            let start = record + 12 + 12 * corner;
            let mut position = [0.0; 3];
            for (axis, value) in position.iter_mut().enumerate() {
                let at = start + 4 * axis;
                let word = bytes[at..at + 4].try_into().expect("4 bytes");
                *value = f64::from(f32::from_le_bytes(word));
            }
            if position.iter().any(|c| !c.is_finite()) {
                return Err(not_finite(Location::Byte(start), triangle, corner, path));
            }
            corners.positions.push(position);
        }
    }
    Ok(corners)
}

/// The words of a text STL, with their 1-based lines.
struct Words<'a> {
    rest: &'a [u8],
    line: usize,
}

impl<'a> Words<'a> {
    fn next(&mut self) -> Option<(usize, &'a [u8])> {
        loop {
            let (&first, after) = self.rest.split_first()?;
            if first == b'\n' {
                self.line += 1;
            }
            if !first.is_ascii_whitespace() {
                break;
            }
            self.rest = after;
        }
        let end = self
            .rest
            .iter()
            .position(|b| b.is_ascii_whitespace())
            .unwrap_or(self.rest.len());
        let (word, rest) = self.rest.split_at(end);
        self.rest = rest;
        Some((self.line, word))
    }

    /// Skips the rest of the line (a solid's name).
    fn skip_line(&mut self) {
        let end = memchr::memchr(b'\n', self.rest).unwrap_or(self.rest.len());
        self.rest = &self.rest[end..];
    }
}

fn text_corners(bytes: &[u8], path: &Path) -> Result<Corners> {
    let mut words = Words {
        rest: bytes,
        line: 1,
    };
    let mut corners = Corners {
        positions: Vec::with_capacity(bytes.len() / 80),
        places: Vec::with_capacity(bytes.len() / 250),
    };
    let mut inside_solid = false;
    while let Some((line, word)) = words.next() {
        if !inside_solid {
            expect_word(line, word, "solid", path)?;
            words.skip_line();
            inside_solid = true;
        } else if word.eq_ignore_ascii_case(b"endsolid") {
            words.skip_line();
            inside_solid = false;
        } else {
            expect_word(line, word, "facet", path)?;
            corners.places.push(Location::Line(line));
            facet(&mut words, &mut corners.positions, path)?;
        }
    }
    Ok(corners)
}

/// The rest of a facet, after its `facet` keyword: its normal (skipped) and three corners.
fn facet(words: &mut Words, positions: &mut Vec<[f64; 3]>, path: &Path) -> Result<()> {
    expect_next(words, "normal", path)?;
    for _ in 0..3 {
        number(words, path)?;
    }
    expect_next(words, "outer", path)?;
    expect_next(words, "loop", path)?;
    for corner in 0..3 {
        let (line, word) = next_word(words, "vertex", path)?;
        if word.eq_ignore_ascii_case(b"endloop") {
            let message = format!("a facet of {corner} corners: an STL facet has 3");
            return Err(Location::Line(line).error(path, message));
        }
        expect_word(line, word, "vertex", path)?;
        let mut position = [0.0; 3];
        for value in &mut position {
            *value = number(words, path)?;
        }
        if position.iter().any(|c| !c.is_finite()) {
            return Err(not_finite(
                Location::Line(line),
                positions.len() / 3,
                corner,
                path,
            ));
        }
        positions.push(position);
    }
    let (line, word) = next_word(words, "endloop", path)?;
    if word.eq_ignore_ascii_case(b"vertex") {
        let message = "a facet of more than 3 corners: an STL facet has 3 (split it into \
                       triangles)"
            .to_owned();
        return Err(Location::Line(line).error(path, message));
    }
    expect_word(line, word, "endloop", path)?;
    expect_next(words, "endfacet", path)
}

fn next_word<'a>(words: &mut Words<'a>, wanted: &str, path: &Path) -> Result<(usize, &'a [u8])> {
    words.next().ok_or_else(|| {
        let message = format!("the file ends where `{wanted}` was expected");
        Location::Line(words.line).error(path, message)
    })
}

fn expect_next(words: &mut Words, wanted: &str, path: &Path) -> Result<()> {
    let (line, word) = next_word(words, wanted, path)?;
    expect_word(line, word, wanted, path)
}

fn expect_word(line: usize, word: &[u8], wanted: &str, path: &Path) -> Result<()> {
    if word.eq_ignore_ascii_case(wanted.as_bytes()) {
        return Ok(());
    }
    let message = format!(
        "{} where `{wanted}` was expected",
        crate::io::excerpt::quoted(word)
    );
    Err(Location::Line(line).error(path, message))
}

fn number(words: &mut Words, path: &Path) -> Result<f64> {
    let (line, word) = next_word(words, "a number", path)?;
    fast_float2::parse::<f64, _>(word).map_err(|_| {
        let message = format!("{} is not a number", crate::io::excerpt::quoted(word));
        Location::Line(line).error(path, message)
    })
}

/// Writes one mesh as binary STL: each triangle's unit normal (zero for a degenerate one) and
/// its three corners as float32, so that reading it back joins the corners that are one vertex
/// here (and any others at the same float32 position).
pub fn write(
    mut writer: impl Write,
    positions: &[[f64; 3]],
    topology: &Topology,
) -> std::io::Result<()> {
    let count = u32::try_from(topology.triangles.len()).map_err(|_| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "more than 2³² − 1 triangles do not fit a binary STL",
        )
    })?;
    let mut bytes = Vec::with_capacity(HEADER + 4 + RECORD * topology.triangles.len());
    // Not `solid…`: a header that begins so is what makes readers take a binary file for text.
    bytes.extend_from_slice(b"binary STL written by deformseg");
    bytes.resize(HEADER, b' ');
    bytes.extend_from_slice(&count.to_le_bytes());
    for triangle in &topology.triangles {
        let [a, b, c] = triangle.map(|v| positions[v as usize]);
        for value in unit_normal(a, b, c).into_iter().chain(a).chain(b).chain(c) {
            bytes.extend_from_slice(&(value as f32).to_le_bytes());
        }
        bytes.extend_from_slice(&[0, 0]);
    }
    writer.write_all(&bytes)
}

fn unit_normal(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> [f64; 3] {
    use crate::descriptor::vector3::{cross, norm, scale, sub};
    let normal = cross(sub(b, a), sub(c, a));
    let length = norm(normal);
    if length > 0.0 {
        scale(normal, 1.0 / length)
    } else {
        [0.0; 3]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    type Triangle = [[f64; 3]; 3];

    /// Two triangles of a unit square whose corner (1, 1) is raised by `z`.
    fn square(z: f64) -> Vec<Triangle> {
        vec![
            [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, z]],
            [[0.0, 0.0, 0.0], [1.0, 1.0, z], [0.0, 1.0, 0.0]],
        ]
    }

    fn text(triangles: &[Triangle]) -> Vec<u8> {
        let mut out = String::from("solid square\n");
        for triangle in triangles {
            out += "  facet normal 0 0 1\n    outer loop\n";
            for [x, y, z] in triangle {
                out += &format!("      vertex {x:e} {y:e} {z:e}\n");
            }
            out += "    endloop\n  endfacet\n";
        }
        (out + "endsolid square\n").into_bytes()
    }

    fn binary(triangles: &[Triangle], header: &[u8]) -> Vec<u8> {
        let mut bytes = header.to_vec();
        bytes.resize(HEADER, b' ');
        bytes.extend_from_slice(&(triangles.len() as u32).to_le_bytes());
        for triangle in triangles {
            let values = [0.0, 0.0, 1.0]
                .into_iter()
                .chain(triangle.iter().flatten().copied());
            for value in values {
                bytes.extend_from_slice(&(value as f32).to_le_bytes());
            }
            bytes.extend_from_slice(&[0, 0]);
        }
        bytes
    }

    fn parsed(bytes: &[u8]) -> Result<MeshFile> {
        parse(bytes, Path::new("square.stl"))
    }

    fn message(error: Error) -> String {
        error.to_string()
    }

    #[test]
    fn text_and_binary_of_one_mesh_read_alike_with_their_corners_joined() {
        let from_text = parsed(&text(&square(0.5))).unwrap();
        // Many exporters begin a binary header with `solid`: the size says binary.
        let from_binary = parsed(&binary(&square(0.5), b"solid by an exporter")).unwrap();
        assert_eq!(from_text.positions, from_binary.positions);
        assert_eq!(from_text.triangles, from_binary.triangles);
        assert_eq!(from_text.triangles, vec![[0, 1, 2], [0, 2, 3]]);
        assert_eq!(from_text.triangle_lines, vec![2, 9]);
        assert!(from_binary.triangle_lines.is_empty());
    }

    #[test]
    fn what_write_writes_reads_back_as_the_same_triangles() {
        let positions = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.25],
            [0.0, 1.0, 0.0],
        ];
        let topology = Topology {
            vertex_count: 4,
            triangles: vec![[0, 1, 2], [0, 2, 3]],
        };
        let mut bytes = Vec::new();
        write(&mut bytes, &positions, &topology).unwrap();
        assert_eq!(bytes.len(), 84 + 50 * 2);
        assert!(!begins_with_solid(&bytes));
        let mesh = parsed(&bytes).unwrap();
        assert_eq!((mesh.topology(), mesh.positions), (topology, positions));
    }

    #[test]
    fn minus_zero_and_zero_are_one_vertex() {
        let mut triangles = square(0.5);
        triangles[1][0] = [-0.0, 0.0, -0.0];
        assert_eq!(parsed(&text(&triangles)).unwrap().positions.len(), 4);
    }

    #[test]
    fn several_solids_and_keywords_in_capitals_are_read() {
        let one = String::from_utf8(text(&square(0.0))).unwrap();
        let two = format!("{one}{}", one.to_uppercase().replace("E+0", "e+0"));
        let mesh = parsed(two.as_bytes()).unwrap();
        assert_eq!(mesh.triangles.len(), 4);
        // The second solid's corners are the first's: joined into the same four vertices.
        assert_eq!(mesh.positions.len(), 4);
        assert_eq!(mesh.triangle_lines, vec![2, 9, 18, 25]);
    }

    #[test]
    fn later_frames_are_joined_as_the_first_was_even_where_their_corners_meet() {
        let (first, welding) = parse_first(&text(&square(0.5)), Path::new("f0.stl")).unwrap();
        assert_eq!(first.positions.len(), 4);
        // A later frame moves the corner at (1, 1): read through the first frame's joining,
        // its one vertex moves.
        let later = text(&square(-0.25));
        let positions = parse_repeating(&later, Path::new("f1.stl"), &welding)
            .unwrap()
            .unwrap();
        assert_eq!(positions[2], [1.0, 1.0, -0.25]);
        // Two corners that are apart in the first frame and meet in a later one stay two
        // vertices.
        let mut apart = square(0.5);
        apart[1][2] = [0.0, 1.0, 0.75];
        let (mesh, welding) = parse_first(&text(&apart), Path::new("f0.stl")).unwrap();
        let mut meeting = apart.clone();
        meeting[1][2] = [1.0, 1.0, 0.5];
        let positions = parse_repeating(&text(&meeting), Path::new("f1.stl"), &welding)
            .unwrap()
            .unwrap();
        assert_eq!(positions.len(), mesh.positions.len());
        assert_eq!(positions[3], positions[2]);
    }

    #[test]
    fn a_frame_that_parts_joined_corners_is_refused_naming_the_corner() {
        let (_, welding) = parse_first(&text(&square(0.5)), Path::new("f0.stl")).unwrap();
        let mut parted = square(0.5);
        parted[1][1] = [1.0, 1.0, 0.5001];
        let error = parse_repeating(&text(&parted), Path::new("f1.stl"), &welding).unwrap_err();
        let said = message(error);
        assert!(
            said.starts_with("f1.stl:9: triangle 1, corner 1, is at (1, 1, 0.5001)"),
            "{said}"
        );
        assert!(
            said.contains("triangle 0, corner 2, here at (1, 1, 0.5)"),
            "{said}"
        );
        // Another number of triangles is the caller's to report, by the triangles.
        let fewer = text(&square(0.5)[..1]);
        assert_eq!(
            parse_repeating(&fewer, Path::new("f1.stl"), &welding).unwrap(),
            None
        );
    }

    #[test]
    fn a_binary_file_cut_short_is_refused_by_its_size_even_when_it_begins_with_solid() {
        let whole = binary(&square(0.5), b"solid by an exporter");
        let said = message(parsed(&whole[..whole.len() - 7]).unwrap_err());
        assert!(
            said.starts_with("square.stl: byte 80: not a whole STL file: as binary STL it counts 2 triangles, which take 84 + 50 × 2 = 184 bytes, but the file has 177"),
            "{said}"
        );
        let said = message(parsed(b"v 0 0 0\n").unwrap_err());
        assert!(said.contains("byte 0: not an STL file: 8 bytes"), "{said}");
    }

    #[test]
    fn malformed_text_is_refused_at_its_line() {
        let good = String::from_utf8(text(&square(0.5))).unwrap();
        let cases = [
            (
                good.replacen("vertex 1e0 0e0 0e0", "vertex 1e0 x 0e0", 1),
                "square.stl:5: \"x\" is not a number",
            ),
            (
                good.replacen("      vertex 1e0 0e0 0e0\n", "", 1),
                "square.stl:6: a facet of 2 corners: an STL facet has 3",
            ),
            (
                good.replacen("    endloop", "      vertex 0 0 1\n    endloop", 1),
                "square.stl:7: a facet of more than 3 corners",
            ),
            (
                good.replacen("outer loop", "outer lop", 1),
                "square.stl:3: \"lop\" where `loop` was expected",
            ),
            (
                good.replacen("vertex 1e0 0e0 0e0", "vertex 1e0 0e0 inf", 1),
                "square.stl:5: triangle 0, corner 1: a coordinate is not finite",
            ),
            (
                good[..good.len() - 40].to_owned(),
                "where `endloop` was expected",
            ),
        ];
        for (bytes, expected) in cases {
            let said = message(parsed(bytes.as_bytes()).unwrap_err());
            assert!(said.contains(expected), "{said}\n  expected {expected}");
        }
    }

    #[test]
    fn a_non_finite_binary_corner_is_refused_at_its_byte() {
        let mut triangles = square(0.5);
        triangles[0][1][2] = f64::NAN;
        let said = message(parsed(&binary(&triangles, b"")).unwrap_err());
        // Header 80 + count 4 + normal 12 + first corner 12: the second corner at byte 108.
        assert_eq!(
            said,
            "square.stl: byte 108: triangle 0, corner 1: a coordinate is not finite"
        );
    }
}
