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

use std::io::{Read, Write};
use std::path::Path;

use crate::error::{Error, Result};
pub use crate::io::mesh_file::MeshFile;
use crate::mesh::Topology;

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
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let mut mesh = MeshFile {
        positions: Vec::with_capacity(bytes.len() / 40),
        triangles: Vec::with_capacity(bytes.len() / 20),
        triangle_lines: Vec::new(),
    };
    let mut polygon = Vec::with_capacity(8);
    let mut highest = (0u32, 0usize); // largest positive index seen, and its line
    for (index, raw) in lines(bytes).enumerate() {
        let line = index + 1;
        let error = |message: String| Error::Parse {
            path: path.to_path_buf(),
            line,
            message,
        };
        let text = strip_comment(raw);
        let (keyword, rest) = split_keyword(text);
        match keyword {
            b"" => {}
            b"v" => {
                let vertex = mesh.positions.len();
                let position = parse_vertex(rest).map_err(error)?;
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
            b"f" => {
                polygon.clear();
                parse_face(rest, mesh.positions.len(), &mut polygon, &mut highest, line)
                    .map_err(error)?;
                let line = u32::try_from(line).unwrap_or(u32::MAX);
                for k in 1..polygon.len() - 1 {
                    mesh.triangles
                        .push([polygon[0], polygon[k], polygon[k + 1]]);
                    mesh.triangle_lines.push(line);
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
    let (index, line) = highest;
    if index as usize > mesh.positions.len() {
        return Err(Error::Parse {
            path: path.to_path_buf(),
            line,
            message: format!(
                "vertex index {index} is out of range: the file has {} vertices",
                mesh.positions.len()
            ),
        });
    }
    Ok(mesh)
}

/// The lines of `bytes`, split at `\n` with SIMD search (memchr).
fn lines(bytes: &[u8]) -> impl Iterator<Item = &[u8]> {
    let mut start = 0;
    let mut ends = memchr::memchr_iter(b'\n', bytes);
    std::iter::from_fn(move || {
        if start > bytes.len() {
            return None;
        }
        let end = ends.next().unwrap_or(bytes.len());
        let line = &bytes[start..end];
        start = end + 1;
        Some(line)
    })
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

/// Writes one frame as OBJ: `v` lines (shortest round-trip decimal form, so reading back gives
/// the same `f64`s), then 1-based `f` lines.
pub fn write(
    mut writer: impl Write,
    positions: &[[f64; 3]],
    topology: &Topology,
) -> std::io::Result<()> {
    let mut text = String::with_capacity(positions.len() * 40 + topology.triangles.len() * 20);
    use std::fmt::Write as _;
    for [x, y, z] in positions {
        let _ = writeln!(text, "v {x} {y} {z}");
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
