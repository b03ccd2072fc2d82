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
                gltf::buffer::Source::Uri(uri) => load_uri(uri, base).map_err(error)?,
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

fn load_uri(uri: &str, base: Option<&Path>) -> std::result::Result<Vec<u8>, String> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let (_, payload) = rest
            .split_once(";base64,")
            .ok_or_else(|| "a data URI that is not base64".to_owned())?;
        return base64::engine::general_purpose::STANDARD
            .decode(payload)
            .map_err(|e| format!("its base64 data URI is malformed: {e}"));
    }
    let base = base.ok_or_else(|| {
        format!(
            "refers to the external file {uri:?}, which cannot be found without the document's path"
        )
    })?;
    let file = base.join(percent_decode(uri));
    std::fs::read(&file).map_err(|e| format!("cannot read {}: {e}", file.display()))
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
