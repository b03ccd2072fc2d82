//! Opening any input: a folder or list of mesh files (OBJ, PLY, OFF, STL), a point cache (PC2,
//! MDD), a NumPy array (NPY, NPZ), an HDF5 file, a DeformingThings4D `.anime`, an Alembic
//! archive, a USD stage or a glTF document (glTF, GLB), recognised by its first bytes and,
//! where a format has no signature (MDD, `.gltf` JSON, OBJ), by its extension.

use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::error::{Error, Result};
use crate::io::alembic::{self, AlembicOptions};
use crate::io::gltf::{self, Clip, GltfOptions};
use crate::io::hdf5::{self, Hdf5Options};
use crate::io::mesh_file::{self, MeshFormat};
use crate::io::mesh_files::{MeshFiles, check_triangles, check_vertex_count};
use crate::io::usd::{self, UsdOptions};
use crate::io::{anime, mdd, npy, npz, pc2};
use crate::mesh::{JoinedMesh, Positions, Topology};
use crate::sequence::FrameSource;

/// The formats an input can be in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Format {
    /// One OBJ file per frame.
    Obj,
    /// One PLY file per frame.
    Ply,
    /// One OFF file per frame.
    Off,
    /// One STL file per frame.
    Stl,
    /// A PC2 point cache.
    Pc2,
    /// An MDD point cache.
    Mdd,
    /// A `.npy` vertex array.
    Npy,
    /// A `.npz` of vertices and (or a `--topology`) faces.
    Npz,
    /// glTF 2.0, JSON or binary.
    Gltf,
    /// An HDF5 file of vertex datasets (DFAUST's registrations, h5py's arrays).
    Hdf5,
    /// A DeformingThings4D `.anime` animation.
    Anime,
    /// An Alembic archive (Ogawa) of polygon meshes.
    Alembic,
    /// A USD stage (`.usd`, `.usda`, `.usdc`, `.usdz`) of polygon meshes.
    Usd,
}

impl Format {
    /// Whether the format's triangles can come from `--topology` (a topology mesh given as
    /// [`InputOptions::topology`]): the point caches and arrays, which may hold positions
    /// only. A given mesh replaces the faces an `.npz` or HDF5 file holds.
    pub fn takes_topology(self) -> bool {
        matches!(
            self,
            Self::Pc2 | Self::Mdd | Self::Npy | Self::Npz | Self::Hdf5
        )
    }

    /// The lower-case name used in output.
    pub fn name(self) -> &'static str {
        match self {
            Self::Obj => "obj",
            Self::Ply => "ply",
            Self::Off => "off",
            Self::Stl => "stl",
            Self::Pc2 => "pc2",
            Self::Mdd => "mdd",
            Self::Npy => "npy",
            Self::Npz => "npz",
            Self::Gltf => "gltf",
            Self::Hdf5 => "hdf5",
            Self::Anime => "anime",
            Self::Alembic => "alembic",
            Self::Usd => "usd",
        }
    }
}

/// What a reader needs besides the input itself.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct InputOptions {
    /// A mesh (OBJ, PLY or OFF; an STL is refused) giving the triangles of a point cache or
    /// `.npy`.
    pub topology: Option<PathBuf>,
    /// How to sample a glTF document's animations.
    pub gltf: GltfOptions,
    /// Which dataset of an HDF5 file to read.
    pub hdf5: Hdf5Options,
    /// Which meshes of an Alembic archive to read.
    pub alembic: AlembicOptions,
    /// Which meshes of a USD stage to read.
    pub usd: UsdOptions,
}

/// An opened input: its frames and what its format says about them.
pub struct Input {
    /// The frames.
    pub source: Box<dyn FrameSource + Send>,
    /// The format they were read from.
    pub format: Format,
    /// Every file that was read (never to be written over).
    pub files: Vec<PathBuf>,
    /// Frames per second, where the format records it.
    pub frame_rate: Option<f64>,
    /// Known boundaries: a glTF document's animations.
    pub clips: Vec<Clip>,
    /// The meshes joined into the frames, for a format that holds several (an Alembic
    /// archive's meshes, a glTF scene's primitives; even when one is read): which vertices
    /// and triangles each gave. Empty for the formats of one mesh.
    pub meshes: Vec<JoinedMesh>,
    /// Things the user should know about how the input was read.
    pub notices: Vec<String>,
    /// Whether coordinates carry float64 precision (writers then keep it).
    pub double_precision: bool,
}

impl std::fmt::Debug for Input {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Input")
            .field("format", &self.format)
            .field("frames", &self.source.frame_count())
            .field("files", &self.files)
            .finish_non_exhaustive()
    }
}

impl Input {
    /// The frames.
    pub fn source(&self) -> &dyn FrameSource {
        self.source.as_ref()
    }

    /// Reads a rest mesh (any single-mesh format) for use as the reference; it must have the
    /// input's vertex count, and its triangles, if it has any, must be the input's.
    pub fn load_reference(&self, path: &Path) -> Result<Positions> {
        let mesh = mesh_file::open(path)?;
        let (topology, first) = (self.source.topology(), &self.files[0]);
        check_vertex_count(path, mesh.positions.len(), topology, first)?;
        if !mesh.triangles.is_empty() {
            check_triangles(path, &mesh, topology, first)?;
        }
        Ok(mesh.positions)
    }
}

/// Extensions (lower case) of the files that hold a whole sequence, as [`detect`] reads them;
/// OBJ, PLY, OFF and STL files hold one frame each.
const SEQUENCE_FILE_EXTENSIONS: [&str; 15] = [
    "pc2", "mdd", "npy", "npz", "gltf", "glb", "h5", "hdf5", "hdf", "anime", "abc", "usd", "usda",
    "usdc", "usdz",
];

/// Whether `path`'s extension (in any case) is that of a file holding a whole sequence
/// (PC2, MDD, NPY, NPZ, glTF, HDF5, `.anime`, Alembic, USD), not one frame.
///
/// ```
/// use deformseg::io::input::is_sequence_file;
/// use std::path::Path;
/// assert!(is_sequence_file(Path::new("robot.GLB")));
/// assert!(!is_sequence_file(Path::new("frame-0001.obj")));
/// ```
pub fn is_sequence_file(path: &Path) -> bool {
    has_extension_among(path, &SEQUENCE_FILE_EXTENSIONS)
}

/// Whether `path`'s extension is one of `extensions` (lower case), in any case.
fn has_extension_among(path: &Path, extensions: &[&str]) -> bool {
    path.extension().is_some_and(|extension| {
        extensions
            .iter()
            .any(|known| extension.eq_ignore_ascii_case(known))
    })
}

/// The format of the single file `path`, from its first bytes, else its extension.
pub fn detect(path: &Path) -> Result<Format> {
    let mut head = Vec::with_capacity(16);
    let file = std::fs::File::open(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        action: "cannot open",
        source,
    })?;
    std::io::Read::read_to_end(&mut std::io::Read::take(file, 16), &mut head).map_err(
        |source| Error::Io {
            path: path.to_path_buf(),
            action: "cannot read",
            source,
        },
    )?;
    let head = head.as_slice();
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    Ok(if head.starts_with(pc2::MAGIC) {
        Format::Pc2
    } else if head.starts_with(b"glTF") {
        Format::Gltf
    } else if head.starts_with(npy::MAGIC) {
        Format::Npy
    } else if head.starts_with(b"PXR-USDC")
        || head.starts_with(b"#usda")
        || (is_zip(head) && extension == "usdz")
    {
        // A .usdz is a zip, as an .npz is: its extension tells them apart.
        Format::Usd
    } else if is_zip(head) {
        Format::Npz
    } else if head.starts_with(b"ply") {
        Format::Ply
    } else if head.starts_with(alembic::MAGIC) {
        Format::Alembic
    } else if head.starts_with(hdf5::MAGIC) && extension == "abc" {
        return Err(Error::Unsupported {
            path: path.to_path_buf(),
            message: "an Alembic archive in its HDF5 layout, which Alembic wrote before 1.5 \
                      (2013) and deformseg does not read: export it again as Ogawa, the \
                      default of every tool since"
                .to_owned(),
        });
    } else if head.starts_with(hdf5::MAGIC) {
        Format::Hdf5
    } else {
        match extension.as_str() {
            "mdd" => Format::Mdd,
            "gltf" | "glb" => Format::Gltf,
            "npy" => Format::Npy,
            "npz" => Format::Npz,
            "pc2" => Format::Pc2,
            "off" => Format::Off,
            "ply" => Format::Ply,
            "obj" => Format::Obj,
            "stl" => Format::Stl,
            "h5" | "hdf5" | "hdf" => Format::Hdf5,
            "anime" => Format::Anime,
            "abc" => Format::Alembic,
            "usd" | "usda" | "usdc" | "usdz" => Format::Usd,
            _ if crate::io::off::looks_like_off(head) => Format::Off,
            _ if crate::io::stl::looks_like_stl(head) => Format::Stl,
            _ => {
                let known = unread_format(&extension, head)
                    .map_or(String::new(), |advice| format!("; {advice}"));
                return Err(Error::Unsupported {
                    path: path.to_path_buf(),
                    message: format!(
                        "unknown format: expected a folder of .obj/.ply/.off/.stl frames, or a .pc2, .mdd, .npy, .npz, .h5, .anime, .abc, .usd, .gltf or .glb file{known}"
                    ),
                });
            }
        }
    })
}

/// Whether `head` begins a zip archive (an `.npz`, a `.usdz`), or an empty one.
pub(crate) fn is_zip(head: &[u8]) -> bool {
    head.starts_with(b"PK\x03\x04") || head.starts_with(b"PK\x05\x06")
}

/// What to say of a format that animation tools or simulators write and deformseg does not
/// read (told by `extension`, lower case, or the file's first bytes `head`): what it is, and
/// the export that gives a format it reads. Blender, which imports the animation formats,
/// writes glTF with its animation baked; a simulation's frames are best written one file
/// each in a format that keeps the points in order.
fn unread_format(extension: &str, head: &[u8]) -> Option<String> {
    if let Some(advice) = unread_simulation_format(extension, head) {
        return Some(advice.to_owned());
    }
    let name = match extension {
        _ if head.starts_with(b"Kaydara FBX") => "an FBX file",
        "fbx" => "an FBX file",
        "bvh" => {
            return Some(
                "it looks like BVH, a skeleton's motion without a mesh: skin a mesh to it \
                 (in Blender, import it and parent the mesh to its armature with automatic \
                 weights) and export glTF 2.0 (.glb) with its animation"
                    .to_owned(),
            );
        }
        _ => return None,
    };
    Some(format!(
        "it looks like {name}, which deformseg does not read: export the animated mesh as \
         glTF 2.0 (.glb, with its animation; Blender: File › Export › glTF 2.0), as a point \
         cache (.pc2 or .mdd) with its rest mesh as OBJ for --topology, or as a folder of \
         OBJ frames"
    ))
}

/// Opens `inputs`: one folder, one file, or a list of mesh files in time order.
pub fn open(inputs: &[PathBuf], options: &InputOptions) -> Result<Input> {
    match inputs {
        [] => Err(Error::NoFrames {
            path: PathBuf::from("<no input>"),
            hint: "no input given".to_owned(),
        }),
        [single] if single.is_dir() => mesh_input(MeshFiles::open(single)?),
        [single] => open_file(single, options),
        many => {
            check_list_entries(many)?;
            mesh_input(MeshFiles::from_files(many.to_vec())?)
        }
    }
}

/// Files that sit beside mesh frames and are never frames themselves, by extension: OBJ's
/// material libraries (Blender writes one per frame), textures, and JSON such as a truth
/// file. A shell's `*` matches them with the frames.
const COMPANION_EXTENSIONS: [&str; 11] = [
    "mtl", "png", "jpg", "jpeg", "tga", "bmp", "tif", "tiff", "exr", "json", "md",
];

/// Refuses, before any frame is read, a list of frame files that holds a folder, a file of
/// a whole sequence (several sequences given to `segment`, most likely) or a file that sits
/// beside frames but is none (`frames/*` matching the `.mtl` files); each would otherwise
/// fail when its turn to be read as a frame came ("Is a directory", "unknown statement
/// newmtl").
fn check_list_entries(entries: &[PathBuf]) -> Result<()> {
    for entry in entries.iter().filter(|entry| !entry.is_dir()) {
        refuse_special_file(entry)?;
    }
    let count = entries.len();
    match entries
        .iter()
        .find_map(|entry| Some((entry, list_entry_problem(entry, count)?)))
    {
        Some((entry, message)) => Err(Error::Unsupported {
            path: entry.clone(),
            message,
        }),
        None => Ok(()),
    }
}

/// What is wrong with `entry` as one of `count` frame files, if anything.
fn list_entry_problem(entry: &Path, count: usize) -> Option<String> {
    let what = if entry.is_dir() {
        "is a folder"
    } else if is_sequence_file(entry) {
        "holds a whole sequence"
    } else if has_extension_among(entry, &COMPANION_EXTENSIONS) {
        return Some(companion_message(entry, count));
    } else {
        return None;
    };
    Some(format!(
        "{what}, but it is one of {count} inputs, which are read as the frames of one \
         sequence (OBJ, PLY, OFF or STL files in time order): give it alone, or segment several \
         sequences with `deformseg segment-many INPUT... --output FILE.jsonl`"
    ))
}

/// What to say of a simulator's format (VTK, Houdini geometry), which holds one frame a file:
/// what it is, and how to write the frames as PLY or OBJ with their points in order (which
/// `meshio convert` and ParaView's PLY writer keep), for a folder deformseg reads.
fn unread_simulation_format(extension: &str, head: &[u8]) -> Option<&'static str> {
    let vtk = head.starts_with(b"# vtk DataFile")
        || head.starts_with(b"<VTKFile")
        || matches!(extension, "vtk" | "vtu" | "vtp" | "vtm" | "pvd");
    let houdini = head.starts_with(b"Bgeo") || extension == "bgeo";
    if vtk {
        Some(
            "it looks like VTK, which deformseg does not read: write each frame as PLY (ParaView: \
             File › Save Data, PLY; Python: `meshio convert frame.vtu frame.ply`, which keeps \
             the points in order) and segment the folder of frames",
        )
    } else if houdini {
        Some(
            "it looks like Houdini geometry, which deformseg does not read: write each frame \
             as OBJ or PLY (a ROP Geometry Output to `$HIP/frames/frame$F4.obj`) and segment \
             the folder of frames",
        )
    } else {
        None
    }
}

/// What to say of a companion file among `count` inputs: what it is, and how to give the
/// frames alone.
fn companion_message(path: &Path, count: usize) -> String {
    let extension = path
        .extension()
        .map_or(String::new(), |e| e.to_string_lossy().to_lowercase());
    let folder = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    format!(
        "a .{extension} file is not a frame, but it is one of {count} inputs, which are read as \
         the frames of one sequence (a shell's `*` matches every file): give the folder \
         (`deformseg segment {}`), whose OBJ, PLY, OFF or STL files alone are read, or the frames \
         alone (`*.obj`)",
        folder.display()
    )
}

fn mesh_input(files: MeshFiles) -> Result<Input> {
    let format = match MeshFormat::from_extension(&files.files()[0]) {
        Some(MeshFormat::Ply) => Format::Ply,
        Some(MeshFormat::Off) => Format::Off,
        Some(MeshFormat::Stl) => Format::Stl,
        _ => Format::Obj,
    };
    Ok(Input {
        files: files.files().to_vec(),
        source: Box::new(files),
        format,
        frame_rate: None,
        clips: Vec::new(),
        meshes: Vec::new(),
        notices: Vec::new(),
        double_precision: format != Format::Ply,
    })
}

/// Reads the topology mesh of a point cache or vertex array, if one was given.
/// An STL is refused: its vertices are its corners joined in order of first appearance
/// ([`crate::io::stl`]), an order of its own, so its triangles cannot name the cache's points.
fn topology_of(options: &InputOptions) -> Result<Option<(Topology, PathBuf)>> {
    let Some(path) = &options.topology else {
        return Ok(None);
    };
    let (mesh, format) = mesh_file::open_with_format(path)?;
    if format == MeshFormat::Stl {
        return Err(Error::Unsupported {
            path: path.clone(),
            message: "an STL cannot give a point cache's triangles: it stores each triangle's \
                      corners, not vertex numbers, so its vertices are numbered in the order \
                      they first appear, not in the cache's; give the rest mesh as OBJ, PLY or \
                      OFF, written with the cache"
                .to_owned(),
        });
    }
    Ok(Some((mesh.topology(), path.clone())))
}

/// The vertex datasets of `path` when it is a regular file in HDF5 (by its first bytes or
/// extension, as [`detect`] tells), `None` for any other input: what `deformseg info` lists
/// and `segment-many` segments one by one when a file holds several sequences.
pub fn hdf5_vertex_datasets(path: &Path) -> Result<Option<Vec<hdf5::VertexDataset>>> {
    // Only a regular file is looked into: a FIFO's first bytes would wait for a writer.
    if !path.is_file() || detect(path)? != Format::Hdf5 {
        return Ok(None);
    }
    hdf5::vertex_datasets(path).map(Some)
}

/// Refuses an input that is not a regular file (a FIFO, a socket, a device, `/dev/stdin`):
/// every reader takes its bytes by position, and reading a FIFO's first bytes to tell its
/// format waited for a writer without end (session 38).
fn refuse_special_file(path: &Path) -> Result<()> {
    let metadata = std::fs::metadata(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        action: "cannot open",
        source,
    })?;
    if metadata.is_file() {
        return Ok(());
    }
    Err(Error::Unsupported {
        path: path.to_path_buf(),
        message: "is not a regular file (a FIFO, socket or device): deformseg reads an input \
                  by position, so write it to a file first"
            .to_owned(),
    })
}

fn open_file(path: &Path, options: &InputOptions) -> Result<Input> {
    refuse_special_file(path)?;
    let format = detect(path)?;
    let mut files = vec![path.to_path_buf()];
    let topology = topology_of(options)?;
    if let Some((_, topology_path)) = &topology {
        files.push(topology_path.clone());
    }
    let input =
        |source: Box<dyn FrameSource + Send>, frame_rate, double_precision, notices| Input {
            source,
            format,
            files: files.clone(),
            frame_rate,
            clips: Vec::new(),
            meshes: Vec::new(),
            notices,
            double_precision,
        };
    Ok(match format {
        Format::Obj | Format::Ply | Format::Off | Format::Stl => {
            let mut opened = mesh_input(MeshFiles::from_files(vec![path.to_path_buf()])?)?;
            opened.format = format;
            opened
        }
        Format::Pc2 | Format::Mdd => {
            let mut cache = if format == Format::Pc2 {
                pc2::open(path)?
            } else {
                mdd::open(path)?
            };
            if let Some((topology, topology_path)) = topology {
                cache = cache.with_topology(topology, &topology_path)?;
            }
            let rate = cache.frame_rate();
            input(Box::new(cache), rate, false, Vec::new())
        }
        Format::Npy => {
            let mut array = npy::open(path)?;
            if let Some((topology, topology_path)) = topology {
                array = array.with_topology(topology, &topology_path)?;
            }
            let (double, notices) = (array.is_double(), array.notices());
            input(Box::new(array), None, double, notices)
        }
        Format::Npz => {
            let mut array = npz::open(path)?;
            if let Some((topology, topology_path)) = topology {
                array = array.with_topology(topology, &topology_path)?;
            }
            let (double, notices) = (array.is_double(), array.notices());
            input(Box::new(array), None, double, notices)
        }
        Format::Hdf5 => {
            let mut sequence = hdf5::open(path, &options.hdf5)?;
            if let Some((topology, topology_path)) = topology {
                sequence = sequence.with_topology(topology, &topology_path)?;
            }
            let (double, notices) = (
                sequence.is_double(),
                sequence.notice().into_iter().collect(),
            );
            input(Box::new(sequence), None, double, notices)
        }
        Format::Anime => input(Box::new(anime::open(path)?), None, false, Vec::new()),
        Format::Alembic => {
            let cache = alembic::open(path, &options.alembic)?;
            let (rate, notices) = (cache.frame_rate(), cache.notices().to_vec());
            let (meshes, double) = (cache.meshes(), cache.is_double());
            let mut opened = input(Box::new(cache), rate, double, notices);
            opened.meshes = meshes;
            opened
        }
        Format::Usd => {
            let sequence = usd::open(path, &options.usd)?;
            let (rate, notices) = (sequence.frame_rate(), sequence.notices().to_vec());
            let (meshes, double) = (sequence.meshes(), sequence.is_double());
            let layers = sequence.layers().to_vec();
            let mut opened = input(Box::new(sequence), Some(rate), double, notices);
            opened.meshes = meshes;
            // The stage's own file is already the first.
            opened.files.extend(layers.into_iter().skip(1));
            opened
        }
        Format::Gltf => {
            let sequence = gltf::open(path, &options.gltf)?;
            let (clips, notices) = (sequence.clips().to_vec(), sequence.notices().to_vec());
            let meshes = sequence.scene().meshes();
            let mut opened = input(Box::new(sequence), Some(options.gltf.fps), false, notices);
            opened.clips = clips;
            opened.meshes = meshes;
            opened
        }
    })
}
