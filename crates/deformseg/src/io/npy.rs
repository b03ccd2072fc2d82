//! NumPy's `.npy` arrays: a vertex array (M × V × 3, float32 or float64) read one frame at a
//! time, and a face array (F × 3, any integer type).
//!
//! Layout: `\x93NUMPY`, major and minor version, header length (u16 in version 1, u32 in 2
//! and 3), then a Python dict literal `{'descr': '<f4', 'fortran_order': False, 'shape': (M,
//! V, 3), }` padded with spaces, then the data. The dict is parsed by hand (it is a fixed,
//! tiny grammar); no crate reads it lazily from a positioned source.
//!
//! A Fortran-ordered vertex array (what `np.save` writes for a transposed or
//! `np.asfortranarray` array) scatters each frame over the whole file, so it is read into memory once
//! and reordered there, with a notice ([`VertexArray::notices`]); a C-ordered one is read
//! frame by frame. Fortran-ordered face arrays are read as they are.

use std::borrow::Cow;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::io::byte_source::{ByteSource, FileBytes, check_available, collect, read_bytes};
use crate::mesh::Topology;
use crate::sequence::FrameSource;

/// The signature every `.npy` file starts with.
pub const MAGIC: &[u8; 6] = b"\x93NUMPY";

/// An element type: kind (`f`, `i`, `u`, `b`), size in bytes and byte order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dtype {
    /// `b'f'` float, `b'i'` signed or `b'u'` unsigned integer.
    pub kind: u8,
    /// Bytes per element.
    pub size: usize,
    /// Whether the bytes are big-endian.
    pub big_endian: bool,
}

impl std::fmt::Display for Dtype {
    /// NumPy's name and its descr: `float32 ('<f4')`, `int64 ('>i8')`, `bool ('|b1')`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let kind = match self.kind {
            b'f' => "float",
            b'i' => "int",
            b'u' => "uint",
            b'b' => "bool",
            _ => "unknown",
        };
        let order = if self.size == 1 {
            '|'
        } else if self.big_endian {
            '>'
        } else {
            '<'
        };
        let bits = if self.kind == b'b' {
            String::new()
        } else {
            (8 * self.size).to_string()
        };
        write!(
            f,
            "{kind}{bits} ('{order}{}{}')",
            char::from(self.kind),
            self.size
        )
    }
}

/// A parsed `.npy` header.
#[derive(Debug, Clone, PartialEq)]
pub struct NpyHeader {
    /// The element type.
    pub dtype: Dtype,
    /// Whether the data is column-major.
    pub fortran_order: bool,
    /// The array's shape.
    pub shape: Vec<usize>,
    /// Byte offset of the data.
    pub data_offset: u64,
    /// Byte offset of the header's dict, where errors about the dtype or shape point.
    pub header_offset: u64,
}

fn binary_error(path: &Path, offset: u64, message: impl Into<String>) -> Error {
    Error::Binary {
        path: path.to_path_buf(),
        offset,
        message: message.into(),
    }
}

/// Parses the header of a `.npy` held by `bytes`, and checks that the data it declares is
/// all there.
pub fn parse_header(bytes: &dyn ByteSource, path: &Path) -> Result<NpyHeader> {
    let prefix = read_bytes(bytes, path, 0, 10)?;
    if &prefix[..6] != MAGIC {
        return Err(binary_error(
            path,
            0,
            "not a .npy file: it does not start with \\x93NUMPY",
        ));
    }
    let (length, start) = match prefix[6] {
        1 => (u16::from_le_bytes([prefix[8], prefix[9]]) as usize, 10),
        2 | 3 => {
            let wide = read_bytes(bytes, path, 8, 4)?;
            (
                u32::from_le_bytes(wide.try_into().expect("4 bytes")) as usize,
                12,
            )
        }
        version => {
            return Err(binary_error(
                path,
                6,
                format!("unknown .npy version {version}"),
            ));
        }
    };
    check_available(bytes, path, start, length as u64, ".npy header")?;
    let text = read_bytes(bytes, path, start, length)?;
    let text = std::str::from_utf8(&text)
        .map_err(|_| binary_error(path, start, "the .npy header is not text"))?;
    let at = |message: String| binary_error(path, start, message);
    let descr =
        dict_value(text, "descr").ok_or_else(|| at(format!("no 'descr' in header {text:?}")))?;
    let dtype = parse_dtype(descr).ok_or_else(|| {
        at(format!(
            "unsupported dtype {descr}: vertices are read as float32 or float64, faces as \
             integers{}",
            if descr.ends_with("f2") { FLOAT16 } else { "" }
        ))
    })?;
    let fortran_order = match dict_value(text, "fortran_order") {
        Some("True") => true,
        Some("False") => false,
        _ => return Err(at(format!("no 'fortran_order' in header {text:?}"))),
    };
    let shape = dict_value(text, "shape")
        .and_then(parse_shape)
        .ok_or_else(|| at(format!("no readable 'shape' in header {text:?}")))?;
    let data_offset = start + length as u64;
    let elements = shape
        .iter()
        .try_fold(1u64, |n, &d| n.checked_mul(d as u64))
        .and_then(|n| n.checked_mul(dtype.size as u64))
        .ok_or_else(|| at(format!("shape {shape:?} overflows")))?;
    check_available(bytes, path, data_offset, elements, "array data")?;
    Ok(NpyHeader {
        dtype,
        fortran_order,
        shape,
        data_offset,
        header_offset: start,
    })
}

/// The text of `key`'s value in a Python dict literal: a quoted string without its quotes, a
/// parenthesised tuple with its parentheses, or a bare word.
fn dict_value<'a>(text: &'a str, key: &str) -> Option<&'a str> {
    let quoted = [format!("'{key}'"), format!("\"{key}\"")];
    let after = quoted
        .iter()
        .find_map(|k| text.find(k.as_str()).map(|i| &text[i + k.len()..]))?;
    let after = after.trim_start().strip_prefix(':')?.trim_start();
    match after.chars().next()? {
        quote @ ('\'' | '"') => {
            let rest = &after[1..];
            Some(&rest[..rest.find(quote)?])
        }
        '(' => Some(&after[..=after.find(')')?]),
        _ => {
            let end = after.find([',', '}']).unwrap_or(after.len());
            Some(after[..end].trim())
        }
    }
}

/// Why float16 vertices are refused (the Python package refuses float16 arrays alike): the
/// strain cannot tell their rounding from deformation.
const FLOAT16: &str = "; float16 positions keep about 3 significant digits, and their \
     rounding alone strains a triangle by up to about 1e-2, which cannot be told from \
     deformation: give positions of float32 or float64 precision";

fn parse_dtype(descr: &str) -> Option<Dtype> {
    let bytes = descr.as_bytes();
    let (order, rest) = match bytes.first()? {
        b'<' | b'=' => (false, &bytes[1..]),
        b'>' => (true, &bytes[1..]),
        b'|' => (false, &bytes[1..]),
        _ => (false, bytes),
    };
    let kind = *rest.first()?;
    let size: usize = std::str::from_utf8(&rest[1..]).ok()?.parse().ok()?;
    let valid = match kind {
        b'f' => size == 4 || size == 8,
        b'i' | b'u' => matches!(size, 1 | 2 | 4 | 8),
        _ => false,
    };
    valid.then_some(Dtype {
        kind,
        size,
        big_endian: order,
    })
}

fn parse_shape(tuple: &str) -> Option<Vec<usize>> {
    tuple
        .strip_prefix('(')?
        .strip_suffix(')')?
        .split(',')
        .map(str::trim)
        .filter(|d| !d.is_empty())
        .map(|d| d.trim_end_matches('L').parse().ok())
        .collect()
}

/// Decodes `count` elements of `dtype` from `bytes` as f64 (integers above 2⁵³ round).
fn decode_f64(bytes: &[u8], dtype: Dtype) -> impl Iterator<Item = f64> + '_ {
    bytes.chunks_exact(dtype.size).map(move |chunk| {
        let mut array = [0u8; 8];
        array[..dtype.size].copy_from_slice(chunk);
        if dtype.big_endian {
            array[..dtype.size].reverse();
        }
        match (dtype.kind, dtype.size) {
            (b'f', 4) => f64::from(f32::from_le_bytes(array[..4].try_into().expect("4"))),
            (b'f', _) => f64::from_le_bytes(array),
            _ => decode_integer(array, dtype) as f64,
        }
    })
}

fn decode_integer(array: [u8; 8], dtype: Dtype) -> i128 {
    let unsigned = u64::from_le_bytes(array);
    if dtype.kind == b'u' {
        return i128::from(unsigned);
    }
    let shift = 64 - 8 * dtype.size as u32;
    i128::from(((unsigned << shift) as i64) >> shift)
}

/// A vertex array M × V × 3 read one frame at a time: a [`FrameSource`] once it has
/// triangles (from a face array or a topology mesh).
pub struct VertexArray<B> {
    bytes: B,
    path: PathBuf,
    header: NpyHeader,
    topology: Topology,
    /// A Fortran-ordered array's data, reordered to C order (M × V × 3 elements, in the
    /// file's dtype); `None` for a C-ordered array, read from `bytes` frame by frame.
    reordered: Option<Vec<u8>>,
    /// What the reader that made this array said of it (an `.npz`'s member names).
    notes: Vec<String>,
}

impl<B: ByteSource> VertexArray<B> {
    /// Checks that `bytes` hold a float array of shape M × V × 3 (reordering a
    /// Fortran-ordered one in memory).
    pub fn new(bytes: B, path: &Path) -> Result<Self> {
        let header = parse_header(&bytes, path)?;
        let fits = matches!(header.shape.as_slice(), [_, _, 3]) && header.dtype.kind == b'f';
        if !fits {
            return Err(binary_error(
                path,
                header.header_offset,
                format!(
                    "vertices must be float32 or float64 of shape (frames, vertices, 3); this array is {} of shape {:?}",
                    header.dtype, header.shape
                ),
            ));
        }
        if header.shape[1] == 0 {
            return Err(binary_error(
                path,
                header.header_offset,
                format!("the vertex array has shape {:?}: no vertices", header.shape),
            ));
        }
        let reordered = if header.fortran_order {
            Some(to_c_order(&bytes, path, &header)?)
        } else {
            None
        };
        let topology = Topology {
            vertex_count: header.shape[1],
            triangles: Vec::new(),
        };
        Ok(Self {
            bytes,
            path: path.to_path_buf(),
            header,
            topology,
            reordered,
            notes: Vec::new(),
        })
    }

    /// The array with `note` among its [`notices`](Self::notices).
    pub fn with_note(mut self, note: String) -> Self {
        self.notes.push(note);
        self
    }

    /// What the reader did that a user should know: a Fortran-ordered array held in memory,
    /// and the notes of the reader that made the array.
    pub fn notices(&self) -> Vec<String> {
        self.notes
            .iter()
            .cloned()
            .chain(self.fortran_notice())
            .collect()
    }

    fn fortran_notice(&self) -> Option<String> {
        self.reordered.as_ref().map(|data| {
            let size = match data.len() {
                bytes if bytes < 1_000_000 => format!("{bytes} bytes"),
                bytes => format!("{:.1} MB", bytes as f64 / 1e6),
            };
            format!(
                "{}: the vertex array is Fortran-ordered, so all of it ({size}) was read into memory; save it with np.ascontiguousarray to have it read frame by frame",
                self.path.display(),
            )
        })
    }

    /// Where element (frame, vertex, axis) is in the file.
    fn element_offset(&self, frame: usize, vertex: usize, axis: usize) -> u64 {
        let [frames, vertices] = [self.header.shape[0], self.header.shape[1]];
        let element = if self.header.fortran_order {
            frame + frames * (vertex + vertices * axis)
        } else {
            (frame * vertices + vertex) * 3 + axis
        };
        self.header.data_offset + (element * self.header.dtype.size) as u64
    }

    /// Whether the coordinates are float64.
    pub fn is_double(&self) -> bool {
        self.header.dtype.size == 8
    }

    /// Takes the triangles of `topology` (read from `topology_path`), whose vertex count must
    /// equal the array's.
    pub fn with_topology(mut self, topology: Topology, topology_path: &Path) -> Result<Self> {
        if topology.vertex_count != self.header.shape[1] {
            return Err(Error::PointCountMismatch {
                path: self.path,
                topology: topology_path.to_path_buf(),
                points: self.header.shape[1],
                vertices: topology.vertex_count,
            });
        }
        self.topology = topology;
        Ok(self)
    }
}

impl<B: ByteSource> FrameSource for VertexArray<B> {
    fn frame_count(&self) -> usize {
        self.header.shape[0]
    }

    fn topology(&self) -> &Topology {
        &self.topology
    }

    fn frame(&self, index: usize) -> Result<Cow<'_, [[f64; 3]]>> {
        let dtype = self.header.dtype;
        let frame_bytes = self.header.shape[1] * 3 * dtype.size;
        let block = match &self.reordered {
            Some(data) => Cow::Borrowed(&data[index * frame_bytes..(index + 1) * frame_bytes]),
            None => {
                let offset = self.element_offset(index, 0, 0);
                Cow::Owned(read_bytes(&self.bytes, &self.path, offset, frame_bytes)?)
            }
        };
        let values: Vec<f64> = decode_f64(&block, dtype).collect();
        let mut positions = Vec::with_capacity(values.len() / 3);
        for (vertex, xyz) in values.chunks_exact(3).enumerate() {
            if let Some(axis) = xyz.iter().position(|c| !c.is_finite()) {
                return Err(Error::NonFiniteSample {
                    path: self.path.clone(),
                    offset: self.element_offset(index, vertex, axis),
                    frame: index,
                    vertex,
                });
            }
            positions.push([xyz[0], xyz[1], xyz[2]]);
        }
        Ok(Cow::Owned(positions))
    }
}

/// The data of a Fortran-ordered M × V × 3 array, reordered to C order: element (m, v, a)
/// is stored at m + M·(v + V·a), and is moved to (m·V + v)·3 + a. Dtype and bytes unchanged.
fn to_c_order(bytes: &dyn ByteSource, path: &Path, header: &NpyHeader) -> Result<Vec<u8>> {
    let [frames, vertices] = [header.shape[0], header.shape[1]];
    let size = header.dtype.size;
    let elements = frames * vertices * 3;
    if elements == 0 {
        return Ok(Vec::new());
    }
    let data = read_bytes(bytes, path, header.data_offset, elements * size)?;
    let mut reordered = vec![0u8; data.len()];
    // Column by column: each (vertex, axis) column of M values is contiguous in the file.
    for (column, values) in data.chunks_exact(frames * size).enumerate() {
        let (vertex, axis) = (column % vertices, column / vertices);
        for (frame, value) in values.chunks_exact(size).enumerate() {
            let at = ((frame * vertices + vertex) * 3 + axis) * size;
            reordered[at..at + size].copy_from_slice(value);
        }
    }
    Ok(reordered)
}

/// Reads a vertex array from any reader (collected into memory).
pub fn read(reader: impl std::io::Read) -> Result<VertexArray<Vec<u8>>> {
    let path = Path::new("<npy>");
    VertexArray::new(collect(reader, path)?, path)
}

/// Opens a vertex array `.npy`; frames are read from the file when asked for.
pub fn open(path: &Path) -> Result<VertexArray<FileBytes>> {
    VertexArray::new(FileBytes::open(path)?, path)
}

/// Reads a face array F × 3 of any integer type, every index checked against `vertices`.
pub fn read_faces(bytes: &dyn ByteSource, path: &Path, vertices: usize) -> Result<Vec<[u32; 3]>> {
    let header = parse_header(bytes, path)?;
    let faces = match (header.shape.as_slice(), header.dtype.kind) {
        ([faces, 3], b'i' | b'u') => *faces,
        _ => {
            return Err(binary_error(
                path,
                header.header_offset,
                format!(
                    "faces must be integers of shape (faces, 3); this array is {} of shape {:?}",
                    header.dtype, header.shape
                ),
            ));
        }
    };
    let size = header.dtype.size;
    let data = read_bytes(bytes, path, header.data_offset, faces * 3 * size)?;
    let values: Vec<i128> = data
        .chunks_exact(size)
        .map(|chunk| {
            let mut array = [0u8; 8];
            array[..size].copy_from_slice(chunk);
            if header.dtype.big_endian {
                array[..size].reverse();
            }
            decode_integer(array, header.dtype)
        })
        .collect();
    // Where element (face, corner) is stored, in either order.
    let position = |face: usize, corner: usize| {
        if header.fortran_order {
            corner * faces + face
        } else {
            face * 3 + corner
        }
    };
    (0..faces)
        .map(|face| {
            let mut triangle = [0u32; 3];
            for (corner, slot) in triangle.iter_mut().enumerate() {
                let at = position(face, corner);
                let index = values[at];
                if index < 0 || index >= vertices as i128 {
                    return Err(Error::IndexOutOfRange {
                        path: path.to_path_buf(),
                        location: format!("byte {}", header.data_offset + (at * size) as u64),
                        face,
                        index: index.clamp(i64::MIN as i128, i64::MAX as i128) as i64,
                        vertices,
                    });
                }
                *slot = index as u32;
            }
            Ok(triangle)
        })
        .collect()
}

/// Writes an `.npy` (version 1) header for a C-ordered array of `descr` and `shape`, padded
/// so that the data starts on a 64-byte boundary.
pub fn write_header(mut writer: impl Write, descr: &str, shape: &[usize]) -> std::io::Result<()> {
    let dims: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
    let tuple = if dims.len() == 1 {
        format!("({},)", dims[0])
    } else {
        format!("({})", dims.join(", "))
    };
    let mut dict = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {tuple}, }}");
    let unpadded = 10 + dict.len() + 1;
    dict.push_str(&" ".repeat(unpadded.next_multiple_of(64) - unpadded));
    dict.push('\n');
    writer.write_all(MAGIC)?;
    writer.write_all(&[1, 0])?;
    writer.write_all(&(dict.len() as u16).to_le_bytes())?;
    writer.write_all(dict.as_bytes())
}
