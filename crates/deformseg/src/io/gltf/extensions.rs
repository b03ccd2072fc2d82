//! The document's `extensionsRequired`, decided before the `gltf` crate validates it (the
//! crate, built without extension features, refuses every required extension).
//!
//! - `KHR_mesh_quantization` is implemented: POSITION may be stored as 8- or 16-bit integers,
//!   normalised or not, and morph target displacements as signed ones (the extension's
//!   tables); the dequantisation is the node or inverse-bind transform already applied.
//! - Extensions that change only how a surface looks (materials, textures, lights) cannot
//!   move a vertex, so they are accepted and ignored, as the rest of the look is.
//! - Anything else required (Draco or meshopt compression, GPU instancing, animation
//!   pointers, an extension unknown here) would change the geometry in a way this reader
//!   does not implement, so the file is refused with the extension's name, rather than read
//!   into wrong positions.

use std::path::Path;

use crate::error::{Error, Result};

/// The one geometry extension implemented.
const QUANTIZATION: &str = "KHR_mesh_quantization";

/// Required extensions that never affect vertex positions.
const APPEARANCE_ONLY: &[&str] = &[
    "KHR_lights_punctual",
    "KHR_texture_transform",
    "KHR_texture_basisu",
    "EXT_texture_webp",
    "EXT_texture_avif",
    "MSFT_texture_dds",
    "KHR_materials_variants",
    "EXT_lights_image_based",
];

/// What the required extensions change in reading the geometry.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Geometry {
    /// `KHR_mesh_quantization` is in use: integer positions and displacements are allowed.
    pub quantized: bool,
}

/// Decides `root`'s required extensions (see the module doc), removing those handled here
/// so that the crate's validation accepts the rest of the document.
pub fn take_required(root: &mut gltf::json::Root, path: &Path) -> Result<Geometry> {
    let quantized = root
        .extensions_used
        .iter()
        .chain(&root.extensions_required)
        .any(|name| name == QUANTIZATION);
    if let Some((index, name)) = root
        .extensions_required
        .iter()
        .enumerate()
        .find(|(_, name)| !handled(name))
    {
        return Err(Error::Unsupported {
            path: path.to_path_buf(),
            message: format!(
                "extensionsRequired[{index}] is {name:?}, which changes the geometry in a way \
                 deformseg does not read{}",
                advice(name)
            ),
        });
    }
    root.extensions_required.clear();
    Ok(Geometry { quantized })
}

fn handled(name: &str) -> bool {
    name == QUANTIZATION || name.starts_with("KHR_materials_") || APPEARANCE_ONLY.contains(&name)
}

fn advice(name: &str) -> &'static str {
    match name {
        "KHR_draco_mesh_compression" | "EXT_meshopt_compression" | "KHR_meshopt_compression" => {
            "; export or save it again without mesh compression"
        }
        _ => "",
    }
}
