//! glTF 2.0 (`.gltf` with external or data-URI buffers, and `.glb`): a scene's animations
//! evaluated into a deforming mesh.
//!
//! The `gltf` crate parses and validates the document; its evaluation is ours: the node
//! hierarchy and world transforms, animation channels on translation, rotation, scale and
//! morph weights ([`sample`]), linear blend skinning (JOINTS_n/WEIGHTS_n, inverse bind
//! matrices) and morph targets. Every triangle primitive of every mesh instance in the scene
//! is joined into one vertex and triangle set, placed by its node (a skinned mesh by its
//! joints, as the specification requires).
//!
//! Frames are sampled at `fps` over one animation, or over every animation in file order, one
//! after another; each animation is a [`Clip`]. A frame is evaluated when asked for, so a long
//! animation is never held in memory. A document with no animation is one frame at rest.

mod accessor;
mod buffers;
mod extensions;
pub mod sample;
mod scene;

use std::borrow::Cow;
use std::path::Path;

use serde::Serialize;

use crate::error::{Error, Result};
use crate::io::byte_source::collect;
use crate::mesh::Topology;
use crate::sequence::FrameSource;

pub use scene::Scene;

/// The most frames a document may be sampled into (hostile key times could ask for more).
pub const MAX_FRAMES: usize = 10_000_000;

/// How to turn a document's animations into frames.
#[derive(Debug, Clone, PartialEq)]
pub struct GltfOptions {
    /// Frames per second at which animations are sampled.
    pub fps: f64,
    /// The one animation to sample, by name; `None` samples all of them in file order.
    pub animation: Option<String>,
    /// Whether an external buffer's URI may name a file outside the glTF's folder (an
    /// absolute path, or `..` out of it). Off by default: a downloaded model should not make
    /// deformseg read `/dev/zero` or `../../etc/…`.
    pub buffers_outside_folder: bool,
    /// Read only the mesh instances at or under these nodes: each a path of node names from
    /// the root (`/Armature/Body`) or a node's name, as
    /// [`selects`](crate::io::object_path::selects) matches them. Empty: every one.
    pub objects: Vec<String>,
}

impl Default for GltfOptions {
    fn default() -> Self {
        Self {
            fps: 30.0,
            animation: None,
            buffers_outside_folder: false,
            objects: Vec::new(),
        }
    }
}

/// One animation's place in the sampled sequence: known boundaries.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Clip {
    /// The animation's name (or "animation N" if it has none).
    pub name: String,
    /// Its first frame (0-based).
    pub first: usize,
    /// Its last frame (inclusive).
    pub last: usize,
}

/// A glTF scene sampled into frames: a [`FrameSource`].
pub struct GltfSequence {
    scene: Scene,
    /// For each frame: the animation playing (None at rest) and the time in seconds.
    plan: Vec<(Option<usize>, f64)>,
    clips: Vec<Clip>,
    fps: f64,
    notices: Vec<String>,
}

/// For a GLB, checks that the header's total length and each chunk's length fit the bytes
/// there are, so that a truncated file is reported with the byte where it falls short
/// rather than as the `gltf` crate's "could not completely read the object".
fn check_glb_layout(bytes: &[u8], path: &Path) -> Result<()> {
    if !bytes.starts_with(b"glTF") {
        return Ok(());
    }
    let truncated = |offset: usize, message: String| Error::Binary {
        path: path.to_path_buf(),
        offset: offset as u64,
        message,
    };
    let word = |at: usize| -> Option<usize> {
        let four = bytes.get(at..at + 4)?;
        Some(u32::from_le_bytes(four.try_into().ok()?) as usize)
    };
    let Some(declared) = word(8) else {
        return Err(truncated(
            bytes.len(),
            format!(
                "truncated: a GLB header takes 12 bytes, the file holds {}",
                bytes.len()
            ),
        ));
    };
    if declared > bytes.len() {
        return Err(truncated(
            bytes.len(),
            format!(
                "truncated: the GLB header (byte 8) declares {declared} bytes, the file holds {}",
                bytes.len()
            ),
        ));
    }
    let mut at = 12;
    while at < declared {
        let (Some(length), Some(_)) = (word(at), word(at + 4)) else {
            return Err(truncated(
                at,
                format!("truncated: a chunk header at byte {at} needs 8 bytes"),
            ));
        };
        let end = at + 8 + length;
        if end > declared {
            return Err(truncated(
                at,
                format!(
                    "the chunk at byte {at} declares {length} bytes, past the end of the GLB \
                     ({declared} bytes)"
                ),
            ));
        }
        at = end;
    }
    Ok(())
}

/// Reads a `.glb` or `.gltf` (with data-URI buffers only) from any reader.
pub fn read(reader: impl std::io::Read, options: &GltfOptions) -> Result<GltfSequence> {
    let path = Path::new("<gltf>");
    load(&collect(reader, path)?, None, path, options)
}

/// Opens a `.glb` or `.gltf`; external buffers are read from beside it.
pub fn open(path: &Path, options: &GltfOptions) -> Result<GltfSequence> {
    let bytes = crate::io::byte_source::read_file(path)?;
    load(&bytes, path.parent(), path, options)
}

fn load(
    bytes: &[u8],
    base: Option<&Path>,
    path: &Path,
    options: &GltfOptions,
) -> Result<GltfSequence> {
    if !(options.fps.is_finite() && options.fps > 0.0) {
        return Err(Error::InvalidParameter {
            name: "fps",
            value: options.fps.to_string(),
            reason: "must be a positive number",
        });
    }
    check_glb_layout(bytes, path)?;
    // Parsed without validation first: the crate's validation itself indexes a POSITION
    // accessor unchecked, and skips animation channel targets; those are checked here, then
    // the crate validates the rest.
    let gltf =
        gltf::Gltf::from_slice_without_validation(bytes).map_err(|e| document_error(path, e))?;
    check_unvalidated_indices(gltf.document.as_json(), path)?;
    let mut root = gltf.document.into_json();
    let geometry = extensions::take_required(&mut root, path)?;
    let document = gltf::Document::from_json(root).map_err(|e| document_error(path, e))?;
    let buffers = buffers::resolve(
        &document,
        gltf.blob,
        base,
        path,
        options.buffers_outside_folder,
    )?;
    let scene = Scene::new(&document, &buffers, path, geometry, &options.objects)?;
    GltfSequence::plan(scene, options, path)
}

/// What the `gltf` crate's validation does not check before using: every primitive
/// attribute's accessor (its validation reads POSITION's unchecked), and every animation
/// channel's target node and path (its `Channel` panics on a bad one).
fn check_unvalidated_indices(root: &gltf::json::Root, path: &Path) -> Result<()> {
    let out_of_range = |location: String, index: usize, count: usize, what: &str| Error::Gltf {
        path: path.to_path_buf(),
        location,
        message: format!("refers to {what} {index}, but the document has {count}"),
    };
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let targets = primitive.targets.iter().flatten();
            let target_accessors = targets.flat_map(|t| [&t.positions, &t.normals, &t.tangents]);
            let accessors = primitive
                .attributes
                .values()
                .chain(target_accessors.flatten())
                .chain(primitive.indices.iter());
            for accessor in accessors {
                if accessor.value() >= root.accessors.len() {
                    let location = format!("meshes[{m}].primitives[{p}]");
                    return Err(out_of_range(
                        location,
                        accessor.value(),
                        root.accessors.len(),
                        "accessor",
                    ));
                }
            }
        }
    }
    for (a, animation) in root.animations.iter().enumerate() {
        for (c, channel) in animation.channels.iter().enumerate() {
            let node = channel.target.node.value();
            if node >= root.nodes.len() {
                let location = format!("animations[{a}].channels[{c}].target.node");
                return Err(out_of_range(location, node, root.nodes.len(), "node"));
            }
            if !matches!(
                channel.target.path,
                gltf::json::validation::Checked::Valid(_)
            ) {
                return Err(Error::Gltf {
                    path: path.to_path_buf(),
                    location: format!("animations[{a}].channels[{c}].target.path"),
                    message: "is not translation, rotation, scale or weights".into(),
                });
            }
        }
    }
    Ok(())
}

/// The `gltf` crate's error, with the JSON path of a validation failure as the location.
fn document_error(path: &Path, error: gltf::Error) -> Error {
    let (location, message) = match &error {
        gltf::Error::Validation(failures) => {
            let (json_path, reason) = &failures[0];
            let more = match failures.len() {
                1 => String::new(),
                n => format!(" (and {} more problems)", n - 1),
            };
            (json_path.to_string(), format!("{reason}{more}"))
        }
        other => ("document".to_owned(), other.to_string()),
    };
    Error::Gltf {
        path: path.to_path_buf(),
        location,
        message,
    }
}

/// The notice of animations that last, yet at `fps` give one frame each (a frame rate
/// given in the wrong unit, 1e-9 for 1e9 or 0.03 for 30): each is then read at its start.
fn sampled_once_notice(animations: &[String], fps: f64) -> String {
    let (which, are, their) = match animations {
        [one] => (format!("animation {one}"), "is", "its"),
        many => (format!("animations {}", many.join(", ")), "are", "their"),
    };
    format!(
        "at {fps:?} frames per second, {which} {are} sampled once, at {their} start: a higher \
         frame rate samples {their} motion"
    )
}

impl GltfSequence {
    fn plan(scene: Scene, options: &GltfOptions, path: &Path) -> Result<Self> {
        let chosen: Vec<usize> = match &options.animation {
            Some(name) => {
                let index = scene
                    .animation_index(name)
                    .ok_or_else(|| Error::Unsupported {
                        path: path.to_path_buf(),
                        message: format!(
                            "no animation named {name:?}; the file has {:?}",
                            scene.animation_names()
                        ),
                    })?;
                vec![index]
            }
            None => (0..scene.animation_count()).collect(),
        };
        let mut plan = Vec::new();
        let mut clips = Vec::new();
        let mut notices = Vec::new();
        let mut sampled_once = Vec::new();
        for &animation in &chosen {
            let (start, end) = scene.animation_span(animation);
            let span = ((end - start) * options.fps + 1e-6).floor();
            if span + plan.len() as f64 >= MAX_FRAMES as f64 {
                return Err(Error::Gltf {
                    path: path.to_path_buf(),
                    location: format!("animation {animation}"),
                    message: format!(
                        "spans {:.3} s: at {} fps that makes more than {MAX_FRAMES} frames",
                        end - start,
                        options.fps
                    ),
                });
            }
            let frames = span as usize + 1;
            if frames == 1 && end > start {
                sampled_once.push(format!(
                    "{:?} ({:.3} s)",
                    scene.animation_name(animation),
                    end - start
                ));
            }
            let first = plan.len();
            plan.extend((0..frames).map(|k| (Some(animation), start + k as f64 / options.fps)));
            clips.push(Clip {
                name: scene.animation_name(animation),
                first,
                last: plan.len() - 1,
            });
        }
        if !sampled_once.is_empty() {
            notices.push(sampled_once_notice(&sampled_once, options.fps));
        }
        let renormalised = scene.renormalised_vertices();
        if renormalised > 0 {
            notices.push(format!(
                "{renormalised} skinned vertices have joint weights that do not sum to one; \
                 they were normalised, as players do"
            ));
        }
        if plan.is_empty() {
            notices.push("the file has no animation: it is read as one frame at rest".to_owned());
            plan.push((None, 0.0));
        }
        Ok(Self {
            scene,
            plan,
            clips,
            fps: options.fps,
            notices,
        })
    }

    /// The animations sampled, with their first and last frames.
    pub fn clips(&self) -> &[Clip] {
        &self.clips
    }

    /// Things the user should know (e.g. that there was no animation).
    pub fn notices(&self) -> &[String] {
        &self.notices
    }

    /// The sampling rate, frames per second.
    pub fn fps(&self) -> f64 {
        self.fps
    }

    /// The evaluated scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }
}

impl FrameSource for GltfSequence {
    fn frame_count(&self) -> usize {
        self.plan.len()
    }

    fn topology(&self) -> &Topology {
        self.scene.topology()
    }

    fn frame(&self, index: usize) -> Result<Cow<'_, [[f64; 3]]>> {
        let (animation, time) = self.plan[index];
        self.scene.pose(animation, time).map(Cow::Owned)
    }
}
