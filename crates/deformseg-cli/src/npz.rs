//! NumPy `.npz` archives of result matrices: a zip of `.npy` arrays (format 1.0,
//! little-endian f64 or f32, C order), stored uncompressed so numpy can memory-map them.

use std::io::{Cursor, Write};

use anyhow::{Context, Result};
use zip::write::SimpleFileOptions;

/// One array: its name in the archive, its shape, its values in C order.
pub struct Array<'a> {
    pub name: &'a str,
    pub shape: Vec<usize>,
    pub values: Values<'a>,
}

/// An array's values, in the precision they are held.
pub enum Values<'a> {
    F64(&'a [f64]),
    F32(&'a [f32]),
}

/// The bytes of an `.npy` file holding `values` with `shape`.
pub fn npy(shape: &[usize], values: &Values<'_>) -> Vec<u8> {
    let (descr, count, size) = match values {
        Values::F64(v) => ("<f8", v.len(), 8),
        Values::F32(v) => ("<f4", v.len(), 4),
    };
    let mut bytes = Vec::with_capacity(128 + count * size);
    deformseg::io::npy::write_header(&mut bytes, descr, shape).expect("writing to memory");
    match values {
        Values::F64(v) => v
            .iter()
            .for_each(|x| bytes.extend_from_slice(&x.to_le_bytes())),
        Values::F32(v) => v
            .iter()
            .for_each(|x| bytes.extend_from_slice(&x.to_le_bytes())),
    }
    bytes
}

/// The bytes of an `.npz` archive of `arrays` (each stored as `name.npy`).
pub fn npz(arrays: &[Array<'_>]) -> Result<Vec<u8>> {
    let mut writer = zip::ZipWriter::new(Cursor::new(Vec::new()));
    let options = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Stored)
        .large_file(true);
    for array in arrays {
        writer
            .start_file(format!("{}.npy", array.name), options)
            .context("cannot write the archive")?;
        writer
            .write_all(&npy(&array.shape, &array.values))
            .context("cannot write the archive")?;
    }
    Ok(writer
        .finish()
        .context("cannot write the archive")?
        .into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn npy_header_is_aligned_and_readable() {
        let bytes = npy(&[2, 3], &Values::F64(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]));
        assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00");
        let header_len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        assert_eq!((10 + header_len) % 64, 0);
        let header = std::str::from_utf8(&bytes[10..10 + header_len]).unwrap();
        assert!(
            header.contains("'shape': (2, 3)") && header.ends_with('\n'),
            "{header}"
        );
        assert_eq!(bytes.len(), 10 + header_len + 48);
        assert_eq!(
            &bytes[10 + header_len..10 + header_len + 8],
            &1.0f64.to_le_bytes()
        );
    }
}
