//! The bytes behind a glTF document's buffers: the GLB binary chunk, `data:` URIs (base64) or
//! files beside the `.gltf`. Images are never read or decoded.

use std::path::Path;

use base64::Engine as _;

use crate::error::{Error, Result};

/// The data of every buffer, in document order, each at least as long as it declares.
pub fn resolve(
    document: &gltf::Document,
    blob: Option<Vec<u8>>,
    base: Option<&Path>,
    path: &Path,
    outside_folder: bool,
) -> Result<Vec<Vec<u8>>> {
    let mut blob = blob;
    document
        .buffers()
        .map(|buffer| {
            let location = format!("buffer {}", buffer.index());
            let error = |message: String| Error::Gltf {
                path: path.to_path_buf(),
                location: location.clone(),
                message,
            };
            let data = match buffer.source() {
                gltf::buffer::Source::Bin => blob.take().ok_or_else(|| {
                    error("refers to the GLB binary chunk, which is missing".into())
                })?,
                gltf::buffer::Source::Uri(uri) => {
                    load_uri(uri, base, buffer.length(), outside_folder).map_err(error)?
                }
            };
            if data.len() < buffer.length() {
                return Err(error(format!(
                    "declares {} bytes but holds {}",
                    buffer.length(),
                    data.len()
                )));
            }
            Ok(data)
        })
        .collect()
}

/// A buffer's bytes from its URI: a base64 `data:` URI, or a relative file beside the
/// document. Of a file, only the `length` bytes the document declares are read, and only
/// from a regular file inside the document's folder (unless `outside_folder`): a URI naming
/// `/dev/zero`, a FIFO or `../../dev/urandom` used to hang the reader.
fn load_uri(
    uri: &str,
    base: Option<&Path>,
    length: usize,
    outside_folder: bool,
) -> std::result::Result<Vec<u8>, String> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let (_, payload) = rest
            .split_once(";base64,")
            .ok_or_else(|| "a data URI that is not base64".to_owned())?;
        return base64::engine::general_purpose::STANDARD
            .decode(payload)
            .map_err(|e| format!("its base64 data URI is malformed: {e}"));
    }
    if uri.contains("://") {
        return Err(format!(
            "refers to {uri:?}: only data: URIs and files beside the document are read"
        ));
    }
    let base = base.ok_or_else(|| {
        format!(
            "refers to the external file {uri:?}, which cannot be found without the document's path"
        )
    })?;
    let file = base.join(percent_decode(uri));
    let real = file
        .canonicalize()
        .map_err(|e| format!("cannot read {}: {e}", file.display()))?;
    let folder = base
        .canonicalize()
        .map_err(|e| format!("cannot read the folder {}: {e}", base.display()))?;
    if !outside_folder && !real.starts_with(&folder) {
        return Err(format!(
            "refers to {uri:?}, which is outside the document's folder ({}); pass \
             --gltf-buffers-anywhere if you trust the file",
            real.display()
        ));
    }
    let metadata = std::fs::metadata(&real).map_err(|e| format!("cannot read {uri:?}: {e}"))?;
    if !metadata.is_file() {
        return Err(format!(
            "refers to {uri:?} ({}), which is not a regular file",
            real.display()
        ));
    }
    let opened =
        std::fs::File::open(&real).map_err(|e| format!("cannot read {}: {e}", real.display()))?;
    let mut data = Vec::with_capacity(length.min(metadata.len() as usize));
    use std::io::Read as _;
    opened
        .take(length as u64)
        .read_to_end(&mut data)
        .map_err(|e| format!("cannot read {}: {e}", real.display()))?;
    Ok(data)
}

/// Decodes `%XX` escapes of a relative URI.
fn percent_decode(uri: &str) -> String {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = bytes
            .get(i + 1..i + 3)
            .and_then(|h| std::str::from_utf8(h).ok())
            .and_then(|h| u8::from_str_radix(h, 16).ok());
        match (bytes[i], hex) {
            (b'%', Some(value)) => {
                out.push(value);
                i += 3;
            }
            (byte, _) => {
                out.push(byte);
                i += 1;
            }
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}
