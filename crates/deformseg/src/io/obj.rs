//! Wavefront OBJ: one mesh per file.
//!
//! Hand-written rather than taken from `tobj` because the pipeline needs what that crate does
//! not give: an error naming the file and line of every malformed statement, the source line
//! of every triangle (so a connectivity mismatch can point at it), and no per-line
//! allocation (numbers are parsed in place with `fast-float2`).
//!
//! Accepted: `v x y z [w | r g b]`; `f` with any number (≥ 3) of `i`, `i/j`, `i//k` or
//! `i/j/k` entries, 1-based or negative (relative to the vertices read so far), fan-triangulated
//! as (v0, v_k, v_k+1); comments after `#`; CRLF line ends. The statements that carry no
//! geometry for this method (`vt`, `vn`, `vp`, `o`, `g`, `s`, `usemtl`, `mtllib`, `l`, `p`,
//! and the free-form curve and surface statements) are ignored. Anything else is an error.
//!
//! Two fast lanes, for a folder of frames: a plain vertex line (`v x y z`, single spaces) is
//! read without looking for comments or keywords; and a later frame's face lines, when they
//! repeat the first frame's byte for byte ([`parse_repeating`]), are compared, not parsed.
//! Whatever a lane does not accept goes through the general route, so the results and the
//! errors are the same either way (tests compare the two). What is left is converting the
//! coordinates' decimal text to correctly rounded `f64`s, most of the time (BENCHMARKS.md).

use super::decimal::Decimal;
use std::io::{Read, Write};
use std::ops::ControlFlow;
use std::path::Path;

use crate::error::{Error, Result};
pub use crate::io::mesh_file::MeshFile;
use crate::mesh::{Positions, Topology};

/// Statements ignored because they carry nothing the method uses.
const IGNORED: &[&[u8]] = &[
    b"vt",
    b"vn",
    b"vp",
    b"o",
    b"g",
    b"s",
    b"usemtl",
    b"mtllib",
    b"l",
    b"p",
    b"mg",
    b"cstype",
    b"deg",
    b"bmat",
    b"step",
    b"curv",
    b"curv2",
    b"surf",
    b"parm",
    b"trim",
    b"hole",
    b"scrv",
    b"sp",
    b"end",
    b"con",
    b"lod",
    b"usemap",
    b"maplib",
    b"shadow_obj",
    b"trace_obj",
    b"ctech",
    b"stech",
    b"bevel",
    b"c_interp",
    b"d_interp",
];

/// Parses OBJ text from `reader`; errors name the file as `<reader>`.
pub fn read(reader: impl Read) -> Result<MeshFile> {
    let name = Path::new("<reader>");
    parse(&crate::io::byte_source::collect(reader, name)?, name)
}

/// Reads and parses the OBJ file at `path`.
pub fn open(path: &Path) -> Result<MeshFile> {
    let bytes = crate::io::byte_source::read_file(path)?;
    parse(&bytes, path)
}

/// Parses OBJ text held in memory; `path` names the file in errors. A UTF-8 byte-order mark
/// at the start (which some Windows tools write) is skipped.
pub fn parse(bytes: &[u8], path: &Path) -> Result<MeshFile> {
    parse_recording(bytes, path, None)
}

/// The face lines of a sequence's first OBJ frame, byte for byte, each with the number of
/// vertices read before it (which gives relative indices their meaning). A later frame whose
/// face lines repeat these has the first frame's triangles, so they need not be parsed again:
/// exporters write the same face text into every frame, and on small meshes those lines are a
/// quarter of the bytes and more of the parsing time.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FaceLines {
    /// Every face line's bytes, each followed by `\n`.
    text: Vec<u8>,
    /// Where each face line ends in `text`, its `\n` included.
    ends: Vec<usize>,
    /// The vertices read before each face line.
    vertices_before: Vec<usize>,
    /// Each face line's 1-based line number in the first frame.
    lines: Vec<usize>,
    /// For each face line, the rank after the last of the run of face lines it starts or
    /// continues: lines next to each other in the file, after as many vertices (filled by
    /// [`Self::close_runs`]).
    run_ends: Vec<usize>,
}

impl FaceLines {
    /// The face line of rank `index` followed by `\n`, and the vertices read before it.
    fn get(&self, index: usize) -> Option<(&[u8], usize)> {
        let end = *self.ends.get(index)?;
        Some((
            &self.text[self.start(index)..end],
            self.vertices_before[index],
        ))
    }

    /// Where the face line of rank `index` starts in `text`.
    fn start(&self, index: usize) -> usize {
        index
            .checked_sub(1)
            .map_or(0, |previous| self.ends[previous])
    }

    /// The rest of the run of face lines from rank `index`, each followed by `\n`, and how
    /// many lines that is.
    fn run_from(&self, index: usize) -> Option<(&[u8], usize)> {
        let last = self.run_ends.get(index)?.checked_sub(1)?;
        Some((
            &self.text[self.start(index)..self.ends[last]],
            last + 1 - index,
        ))
    }

    fn push(&mut self, raw: &[u8], vertices_before: usize, line: usize) {
        self.text.extend_from_slice(raw);
        self.text.push(b'\n');
        self.ends.push(self.text.len());
        self.vertices_before.push(vertices_before);
        self.lines.push(line);
    }

    /// Fills [`Self::run_ends`] once every face line is in.
    fn close_runs(&mut self) {
        let count = self.len();
        self.run_ends = vec![count; count];
        for index in (0..count.saturating_sub(1)).rev() {
            let next_to_it = self.lines[index] + 1 == self.lines[index + 1]
                && self.vertices_before[index] == self.vertices_before[index + 1];
            self.run_ends[index] = if next_to_it {
                self.run_ends[index + 1]
            } else {
                index + 1
            };
        }
    }

    fn len(&self) -> usize {
        self.ends.len()
    }
}

/// Parses a sequence's first frame like [`parse`], and also returns its face lines for
/// [`parse_repeating`].
pub fn parse_first(bytes: &[u8], path: &Path) -> Result<(MeshFile, FaceLines)> {
    let mut face_lines = FaceLines::default();
    let mesh = parse_recording(bytes, path, Some(&mut face_lines))?;
    face_lines.close_runs();
    Ok((mesh, face_lines))
}

/// Parses a later frame of the sequence whose first frame gave `first`: its positions, when
/// every face line repeats `first`'s line of the same rank (after as many vertices) and there
/// are as many; `None` when some face line differs, for the caller to [`parse`] the file in
/// full and name the differing triangle. Every other line is checked as [`parse`] checks it,
/// with the same errors.
pub fn parse_repeating(bytes: &[u8], path: &Path, first: &FaceLines) -> Result<Option<Positions>> {
    let mut positions = Vec::with_capacity(bytes.len() / 40);
    let mut repeating = Repeating { first, next: 0 };
    let flow = scan(bytes, path, &mut positions, &mut repeating)?;
    Ok((flow.is_continue() && repeating.next == first.len()).then_some(positions))
}

/// [`parse`], recording the face lines when asked.
fn parse_recording(bytes: &[u8], path: &Path, record: Option<&mut FaceLines>) -> Result<MeshFile> {
    let mut positions = Vec::with_capacity(bytes.len() / 40);
    let mut parsing = Parsing {
        path,
        triangles: Vec::with_capacity(bytes.len() / 20),
        triangle_lines: Vec::new(),
        polygon: Vec::with_capacity(8),
        highest: (0, 0),
        record,
    };
    // Parsing never stops the scan, so its flow says nothing.
    let _ = scan(bytes, path, &mut positions, &mut parsing)?;
    let (index, line) = parsing.highest;
    if index as usize > positions.len() {
        return Err(Error::Parse {
            path: path.to_path_buf(),
            line,
            message: format!(
                "vertex index {index} is out of range: the file has {} vertices",
                positions.len()
            ),
        });
    }
    Ok(MeshFile {
        positions,
        triangles: parsing.triangles,
        triangle_lines: parsing.triangle_lines,
    })
}

/// A face statement met by [`scan`]'s general route.
struct FaceLine<'a> {
    /// The whole line, comment included, without its line end.
    raw: &'a [u8],
    /// The text after `f`, comment removed.
    rest: &'a [u8],
    /// Vertices read before this line.
    vertices_before: usize,
    /// 1-based line number.
    line: usize,
}

/// What [`scan`] does with face lines.
trait Faces {
    /// How many bytes at the start of `remaining` (a line's start, line ends included), and
    /// how many lines, are face lines taken without the general route, if any.
    fn take_repeated(
        &mut self,
        _remaining: &[u8],
        _vertices_before: usize,
    ) -> Option<(usize, usize)> {
        None
    }

    /// A face line read by the general route; `Break` stops the scan.
    fn face(&mut self, face: FaceLine<'_>) -> Result<ControlFlow<()>>;
}

/// Faces parsed into triangles, and recorded when asked.
struct Parsing<'a> {
    path: &'a Path,
    /// Triangles so far (0-based vertex indices).
    triangles: Vec<[u32; 3]>,
    /// The 1-based line of each triangle's face.
    triangle_lines: Vec<u32>,
    /// The current face's resolved indices.
    polygon: Vec<u32>,
    /// The largest 1-based positive index seen, and its line.
    highest: (u32, usize),
    record: Option<&'a mut FaceLines>,
}

impl Faces for Parsing<'_> {
    fn face(&mut self, face: FaceLine<'_>) -> Result<ControlFlow<()>> {
        self.polygon.clear();
        parse_face(
            face.rest,
            face.vertices_before,
            &mut self.polygon,
            &mut self.highest,
            face.line,
        )
        .map_err(|message| Error::Parse {
            path: self.path.to_path_buf(),
            line: face.line,
            message,
        })?;
        let line = u32::try_from(face.line).unwrap_or(u32::MAX);
        for triangle in crate::mesh::fan_triangles(&self.polygon) {
            self.triangles.push(triangle);
            self.triangle_lines.push(line);
        }
        if let Some(record) = self.record.as_deref_mut() {
            record.push(face.raw, face.vertices_before, face.line);
        }
        Ok(ControlFlow::Continue(()))
    }
}

/// Faces compared with a first frame's, byte for byte.
struct Repeating<'a> {
    first: &'a FaceLines,
    /// The rank of the next face line.
    next: usize,
}

impl Faces for Repeating<'_> {
    fn take_repeated(
        &mut self,
        remaining: &[u8],
        vertices_before: usize,
    ) -> Option<(usize, usize)> {
        let (expected, before) = self.first.get(self.next)?;
        if before != vertices_before {
            return None;
        }
        // The whole run of face lines at once (one comparison of a few kB, where line by
        // line would pay a call per line), else this line alone.
        let (run, lines) = self.first.run_from(self.next)?;
        if lines > 1 && remaining.starts_with(run) {
            self.next += lines;
            return Some((run.len(), lines));
        }
        let without_end = &expected[..expected.len() - 1];
        let repeated = remaining.starts_with(expected) || remaining == without_end;
        self.next += usize::from(repeated);
        repeated.then_some((expected.len().min(remaining.len()), 1))
    }

    fn face(&mut self, _: FaceLine<'_>) -> Result<ControlFlow<()>> {
        // Every face line that repeats the first frame's was taken by `take_repeated`.
        Ok(ControlFlow::Break(()))
    }
}

/// Reads every statement of `bytes`: vertices into `positions`, faces handed to `faces`,
/// which may take them before the general route or stop the scan. A plain vertex line
/// (`v x y z` with single spaces) takes a fast lane that never looks for comments or
/// keywords; any other line, including a vertex line that fast lane does not accept, goes
/// through the general route, which gives the errors.
fn scan(
    bytes: &[u8],
    path: &Path,
    positions: &mut Positions,
    faces: &mut impl Faces,
) -> Result<ControlFlow<()>> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let mut at = 0;
    let mut line = 0;
    while at <= bytes.len() {
        line += 1;
        let remaining = &bytes[at..];
        if let Some((position, used)) = plain_vertex(remaining) {
            positions.push(position);
            at += used;
            continue;
        }
        if let Some((used, lines)) = faces.take_repeated(remaining, positions.len()) {
            at += used;
            line += lines - 1;
            continue;
        }
        let end = memchr::memchr(b'\n', remaining).unwrap_or(remaining.len());
        let raw = &remaining[..end];
        at += end + 1;
        let error = |message: String| Error::Parse {
            path: path.to_path_buf(),
            line,
            message,
        };
        let (keyword, rest) = split_keyword(strip_comment(raw));
        match keyword {
            b"" => {}
            b"v" => {
                let vertex = positions.len();
                let position = parse_vertex(rest).map_err(error)?;
                if position.iter().any(|c| !c.is_finite()) {
                    return Err(Error::NonFiniteCoordinate {
                        path: path.to_path_buf(),
                        line,
                        frame: 0,
                        vertex,
                    });
                }
                positions.push(position);
            }
            b"f" => {
                let face = FaceLine {
                    raw,
                    rest,
                    vertices_before: positions.len(),
                    line,
                };
                if faces.face(face)?.is_break() {
                    return Ok(ControlFlow::Break(()));
                }
            }
            other if IGNORED.contains(&other) => {}
            other => {
                return Err(error(format!(
                    "unknown statement {}",
                    crate::io::excerpt::quoted(other)
                )));
            }
        }
    }
    Ok(ControlFlow::Continue(()))
}

/// A vertex line of the plainest form, `v x y z` with single spaces and finite numbers,
/// ended by `\n`, `\r\n` or the end of the text: the position and the bytes used, line end
/// included. `None` for anything else, which the general route then reads (or rejects with
/// the error that names what is wrong), so this lane accepts only what that route accepts
/// alike.
fn plain_vertex(text: &[u8]) -> Option<([f64; 3], usize)> {
    if !text.starts_with(b"v ") {
        return None;
    }
    let mut at = 2;
    let mut position = [0.0; 3];
    for (axis, slot) in position.iter_mut().enumerate() {
        if axis > 0 {
            (text.get(at) == Some(&b' ')).then_some(())?;
            at += 1;
        }
        let (value, used) = fast_float2::parse_partial::<f64, _>(&text[at..]).ok()?;
        (used > 0 && value.is_finite()).then_some(())?;
        *slot = value;
        at += used;
    }
    let end = match text.get(at..at + 2) {
        None if at == text.len() => at,
        _ if text.get(at) == Some(&b'\n') => at + 1,
        Some(b"\r\n") => at + 2,
        _ => return None,
    };
    Some((position, end))
}

/// The line without its comment and without a trailing carriage return.
fn strip_comment(raw: &[u8]) -> &[u8] {
    let end = memchr::memchr(b'#', raw).unwrap_or(raw.len());
    let text = &raw[..end];
    text.strip_suffix(b"\r").unwrap_or(text)
}

fn is_space(b: u8) -> bool {
    b == b' ' || b == b'\t' || b == b'\r' || b == b'\x0c'
}

fn trim_start(s: &[u8]) -> &[u8] {
    let start = s.iter().position(|&b| !is_space(b)).unwrap_or(s.len());
    &s[start..]
}

/// Splits off the first word: (keyword, remainder).
fn split_keyword(text: &[u8]) -> (&[u8], &[u8]) {
    let text = trim_start(text);
    let end = text.iter().position(|&b| is_space(b)).unwrap_or(text.len());
    text.split_at(end)
}

/// `x y z`, optionally followed by more numbers (w, or a vertex colour).
fn parse_vertex(mut rest: &[u8]) -> std::result::Result<[f64; 3], String> {
    let mut position = [0.0; 3];
    for (axis, slot) in position.iter_mut().enumerate() {
        rest = trim_start(rest);
        let (value, used) = parse_number(rest).ok_or_else(|| {
            format!(
                "vertex needs 3 coordinates, coordinate {} is missing or not a number",
                axis + 1
            )
        })?;
        *slot = value;
        rest = &rest[used..];
    }
    loop {
        rest = trim_start(rest);
        if rest.is_empty() {
            return Ok(position);
        }
        let (_, used) =
            parse_number(rest).ok_or_else(|| "unexpected text after the coordinates".to_owned())?;
        rest = &rest[used..];
    }
}

/// A number that ends at white space or the end of the line.
fn parse_number(s: &[u8]) -> Option<(f64, usize)> {
    let (value, used) = fast_float2::parse_partial::<f64, _>(s).ok()?;
    (used > 0 && s.get(used).is_none_or(|&b| is_space(b))).then_some((value, used))
}

/// A face's vertex indices, resolved to 0-based, into `polygon`.
fn parse_face(
    mut rest: &[u8],
    vertices_so_far: usize,
    polygon: &mut Vec<u32>,
    highest: &mut (u32, usize),
    line: usize,
) -> std::result::Result<(), String> {
    loop {
        rest = trim_start(rest);
        if rest.is_empty() {
            break;
        }
        let end = rest.iter().position(|&b| is_space(b)).unwrap_or(rest.len());
        let (entry, tail) = rest.split_at(end);
        rest = tail;
        let index = parse_entry(entry).ok_or_else(|| {
            format!(
                "{} is not a face entry (i, i/j, i//k or i/j/k)",
                crate::io::excerpt::quoted(entry)
            )
        })?;
        let resolved = resolve_index(index, vertices_so_far)?;
        if resolved + 1 > highest.0 {
            *highest = (resolved + 1, line);
        }
        polygon.push(resolved);
    }
    if polygon.len() < 3 {
        return Err(format!(
            "a face needs at least 3 vertices, this one has {}",
            polygon.len()
        ));
    }
    Ok(())
}

/// The vertex index of a face entry `i`, `i/j`, `i//k` or `i/j/k` (each part an optionally
/// negative integer; only the forms are checked for j and k).
fn parse_entry(entry: &[u8]) -> Option<i64> {
    let mut parts = entry.splitn(3, |&b| b == b'/');
    let vertex = parse_index(parts.next()?)?;
    match (parts.next(), parts.next()) {
        (None, _) => Some(vertex),
        (Some(texture), None) => parse_index(texture).map(|_| vertex),
        (Some(texture), Some(normal)) => {
            let texture_ok = texture.is_empty() || parse_index(texture).is_some();
            (texture_ok && parse_index(normal).is_some()).then_some(vertex)
        }
    }
}

fn parse_index(s: &[u8]) -> Option<i64> {
    let (negative, digits) = match s.split_first() {
        Some((b'-', digits)) => (true, digits),
        _ => (false, s),
    };
    if digits.is_empty() || digits.len() > 12 || !digits.iter().all(u8::is_ascii_digit) {
        return None;
    }
    let value = digits
        .iter()
        .fold(0i64, |acc, &d| acc * 10 + i64::from(d - b'0'));
    Some(if negative { -value } else { value })
}

/// 1-based positive or negative (relative) index → 0-based. Positive indices may refer to
/// vertices defined later in the file; their range is checked once the file is read.
fn resolve_index(index: i64, vertices_so_far: usize) -> std::result::Result<u32, String> {
    let resolved = match index {
        0 => return Err("vertex index 0 is invalid (OBJ indices start at 1)".to_owned()),
        i if i > 0 => i - 1,
        i => {
            let r = vertices_so_far as i64 + i;
            if r < 0 {
                return Err(format!(
                    "relative vertex index {i} reaches before the first vertex ({vertices_so_far} read so far)"
                ));
            }
            r
        }
    };
    u32::try_from(resolved).map_err(|_| format!("vertex index {index} is too large"))
}

/// Writes one frame as OBJ: `v` lines (shortest round-trip decimals, [`Decimal`], so reading
/// back gives the same `f64`s), then 1-based `f` lines.
pub fn write(
    mut writer: impl Write,
    positions: &[[f64; 3]],
    topology: &Topology,
) -> std::io::Result<()> {
    let mut text = String::with_capacity(positions.len() * 40 + topology.triangles.len() * 20);
    use std::fmt::Write as _;
    for &[x, y, z] in positions {
        let _ = writeln!(text, "v {} {} {}", Decimal(x), Decimal(y), Decimal(z));
    }
    for [a, b, c] in &topology.triangles {
        let _ = writeln!(text, "f {} {} {}", a + 1, b + 1, c + 1);
    }
    writer.write_all(text.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_text(text: &str) -> Result<MeshFile> {
        read(text.as_bytes())
    }

    fn parse_error(text: &str) -> (usize, String) {
        match parse_text(text).unwrap_err() {
            Error::Parse { line, message, .. } => (line, message),
            other => panic!("expected a parse error, got {other}"),
        }
    }

    #[test]
    fn quads_are_fan_triangulated() {
        let mesh =
            parse_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 2 0\nf 1 2 3 4 5\n").unwrap();
        assert_eq!(mesh.triangles, vec![[0, 1, 2], [0, 2, 3], [0, 3, 4]]);
        assert_eq!(mesh.triangle_lines, vec![6, 6, 6]);
    }

    #[test]
    fn negative_indices_are_relative() {
        let mesh =
            parse_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nf -3 -2 -1\nv 2 2 2\nf -1 -2 -3\n").unwrap();
        assert_eq!(mesh.triangles, vec![[0, 1, 2], [3, 2, 1]]);
    }

    #[test]
    fn all_entry_forms_and_ignored_statements_are_accepted() {
        let text = "# a comment\r\nmtllib a.mtl\no thing\ng group\ns 1\nusemtl red\n\
                    v 0 0 0 # trailing comment\nv 1 0 0 1.0\nv 1 1 0 0.5 0.5 0.5\nv 0 1 0\n\
                    vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n\
                    f 1/1/1 2/2/1 3/3/1\r\nf 1//1 3//1 4//1\nf 1/1 3/3 4/1\n\t f  1 2  4 \n";
        let mesh = parse_text(text).unwrap();
        assert_eq!(mesh.positions.len(), 4);
        assert_eq!(mesh.positions[2], [1.0, 1.0, 0.0]);
        assert_eq!(mesh.triangles.len(), 4);
        assert_eq!(mesh.triangles[3], [0, 1, 3]);
    }

    #[test]
    fn forward_references_are_allowed() {
        let mesh = parse_text("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n").unwrap();
        assert_eq!(mesh.triangles, vec![[0, 1, 2]]);
    }

    #[test]
    fn malformed_lines_name_their_line() {
        assert_eq!(parse_error("v 0 0 0\nv 1 x 0\n").0, 2);
        assert_eq!(parse_error("v 0 0\n").0, 1);
        assert_eq!(parse_error("v 0 0 0 zz\n").0, 1);
        assert_eq!(parse_error("v 0 0 0\nv 1 0 0\nf 1 2\n").0, 3);
        assert_eq!(parse_error("v 0 0 0\nv 1 0 0\nv 1 1 1\nf 1 2 0\n").0, 4);
        assert_eq!(parse_error("v 0 0 0\nf 1 a 2\n").0, 2);
        assert_eq!(parse_error("v 0 0 0\nf 1/2/3/4 1 1\n").0, 2);
        assert_eq!(parse_error("v 0 0 0\nf -2 -1 -1\n").0, 2);
        let (line, message) = parse_error("v 0 0 0\nbogus 1 2\n");
        assert_eq!(line, 2);
        assert!(message.contains("bogus"), "{message}");
    }

    #[test]
    fn out_of_range_index_names_its_line() {
        let (line, message) = parse_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n");
        assert_eq!(line, 5);
        assert!(message.contains("out of range"), "{message}");
    }

    #[test]
    fn non_finite_coordinate_names_its_vertex() {
        for bad in ["nan", "inf", "-inf", "1e999"] {
            let error = parse_text(&format!("v 0 0 0\nv 1 {bad} 0\n")).unwrap_err();
            match error {
                Error::NonFiniteCoordinate { line, vertex, .. } => {
                    assert_eq!((line, vertex), (2, 1));
                }
                other => panic!("{bad}: expected a non-finite error, got {other}"),
            }
        }
    }

    /// The general route's reading of a vertex line.
    fn general_vertex(line: &[u8]) -> std::result::Result<[f64; 3], String> {
        let (keyword, rest) = split_keyword(strip_comment(line));
        assert_eq!(keyword, b"v");
        parse_vertex(rest)
    }

    #[test]
    fn plain_vertex_lane_agrees_with_the_general_route() {
        let lines: &[&[u8]] = &[
            b"v 1 2 3",
            b"v 1 2 3\n",
            b"v 1 2 3\r\n",
            b"v -0.25 1e5 -2.5E-3",
            b"v .5 5. -0",
            b"v +1 2 3",
            b"v 0.000000000000000011758499862494746 1.553152170744897 -1\n",
            b"v 1  2 3",
            b"v\t1 2 3",
            b"v 1 2 3 # a comment",
            b"v 1 2 3#c",
            b"v 1 2 3 4",
            b"v 1 2 3 0.5 0.5 0.5",
            b"v 1 2 3 \n",
            b"v 1 2 3\r",
            b"v 1.5-2 3 4",
            b"v 1 2 3x",
            b"v 1,5 2 3",
            b"v 0x10 0 0",
            b"v 1 2",
            b"v nan 0 0",
            b"v 1e999 0 0",
            b"v inf 0 0",
        ];
        for &line in lines {
            let shown = String::from_utf8_lossy(line);
            let Some((position, used)) = plain_vertex(line) else {
                continue;
            };
            let end = memchr::memchr(b'\n', line).map_or(line.len(), |n| n + 1);
            assert_eq!(used, end, "{shown:?}");
            let general =
                general_vertex(&line[..memchr::memchr(b'\n', line).unwrap_or(line.len())]);
            assert_eq!(Ok(position), general, "{shown:?}");
        }
        // Each of these is taken by the fast lane, which must not be left to the general route.
        for line in [&b"v 1 2 3"[..], b"v 1 2 3\r\n", b"v -0.25 1e5 -2.5E-3\n"] {
            assert!(
                plain_vertex(line).is_some(),
                "{:?}",
                String::from_utf8_lossy(line)
            );
        }
    }

    #[test]
    fn plain_vertex_lane_leaves_every_doubtful_line_to_the_general_route() {
        for line in [
            &b"v 1.5-2 3 4"[..],
            b"v 1 2 3x",
            b"v nan 0 0",
            b"v 1e999 0 0",
            b"v 1 2",
            b"v 1 2 3 # comment",
            b"v\t1 2 3",
            b" v 1 2 3",
        ] {
            assert!(
                plain_vertex(line).is_none(),
                "{:?}",
                String::from_utf8_lossy(line)
            );
        }
    }

    /// A frame of a small sequence: four vertices moved by `shift`, then `faces`.
    fn frame_text(shift: f64, faces: &str) -> String {
        format!("v 0 0 {shift}\nv 1 0 0\nv 0 1 0\r\nv 1 1 {shift}\n{faces}")
    }

    #[test]
    fn repeating_frames_read_the_positions_parse_reads() {
        let faces = "# faces\nf 1 2 3\nf 2/2 4/4 3/3\r\nf -4 -3 -1";
        let (first, face_lines) =
            parse_first(frame_text(0.0, faces).as_bytes(), Path::new("a")).unwrap();
        assert_eq!(
            first,
            parse(frame_text(0.0, faces).as_bytes(), Path::new("a")).unwrap()
        );
        for shift in [0.5, -2.0e-7, 1.0 / 3.0] {
            let text = frame_text(shift, faces);
            let repeated = parse_repeating(text.as_bytes(), Path::new("b"), &face_lines).unwrap();
            let parsed = parse(text.as_bytes(), Path::new("b")).unwrap();
            assert_eq!(repeated, Some(parsed.positions));
            assert_eq!(parsed.triangles, first.triangles);
        }
    }

    #[test]
    fn repeating_frames_with_other_faces_are_left_to_the_full_parse() {
        let faces = "f 1 2 3\nf 2 4 3\n";
        let (_, face_lines) =
            parse_first(frame_text(0.0, faces).as_bytes(), Path::new("a")).unwrap();
        let differing = [
            frame_text(1.0, "f 1 2 3\nf 2 3 4\n"),
            frame_text(1.0, "f 1 2 3\n"),
            frame_text(1.0, "f 1 2 3\nf 2 4 3\nf 1 2 4\n"),
            frame_text(1.0, "f 1 2 3\nf  2 4 3\n"),
            // The same text after another vertex count: relative indices would change meaning.
            format!("{}v 2 2 2\nf 2 4 3\n", frame_text(1.0, "f 1 2 3\n")),
        ];
        for text in &differing {
            assert_eq!(
                parse_repeating(text.as_bytes(), Path::new("b"), &face_lines).unwrap(),
                None,
                "{text:?}"
            );
        }
    }

    #[test]
    fn repeating_frames_report_the_errors_parse_reports() {
        let faces = "f 1 2 3\nf 2 4 3\n";
        let (_, face_lines) =
            parse_first(frame_text(0.0, faces).as_bytes(), Path::new("a")).unwrap();
        for bad in [
            "v 0 0 0\nv 1 x 0\nv 0 1 0\nv 1 1 1\nf 1 2 3\nf 2 4 3\n",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 inf\nf 1 2 3\nf 2 4 3\n",
            "v 0 0 0\nv 1 0 0\nbogus\nv 0 1 0\nv 1 1 1\nf 1 2 3\nf 2 4 3\n",
            // After a run of repeated face lines taken at once: the line number still counts them.
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 1\nf 1 2 3\nf 2 4 3\nv 1 x 2\n",
        ] {
            let repeated =
                parse_repeating(bad.as_bytes(), Path::new("b"), &face_lines).unwrap_err();
            let parsed = parse(bad.as_bytes(), Path::new("b")).unwrap_err();
            assert_eq!(repeated.to_string(), parsed.to_string());
        }
    }

    #[test]
    fn written_mesh_reads_back_identical() {
        let positions = vec![
            [0.1, -2.5e-7, 3.0],
            [1.0 / 3.0, 2.0, -0.0],
            [5.5, 6.25, 1e10],
        ];
        let topology = Topology {
            vertex_count: 3,
            triangles: vec![[0, 1, 2], [2, 1, 0]],
        };
        let mut bytes = Vec::new();
        write(&mut bytes, &positions, &topology).unwrap();
        let mesh = read(bytes.as_slice()).unwrap();
        assert_eq!(mesh.positions, positions);
        assert_eq!(mesh.topology(), topology);
    }
}
