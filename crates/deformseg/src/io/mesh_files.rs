//! A deforming mesh stored as one mesh file (OBJ, PLY, OFF or STL) per frame.
//!
//! The first file fixes the connectivity; every other frame is parsed when the pipeline asks
//! for it (from any thread) and must have the same vertex count and triangle list.

use std::borrow::Cow;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::io::input::is_sequence_file;
use crate::io::mesh_file::{self, FirstFrame, Frame, MeshFile, MeshFormat};
use crate::io::natural_order::natural_cmp;
use crate::mesh::{Positions, Topology};
use crate::sequence::FrameSource;

/// Frames read from mesh files, in the order given.
#[derive(Debug, Clone)]
pub struct MeshFiles {
    files: Vec<PathBuf>,
    topology: Topology,
    first_positions: Positions,
    /// What later frames are read by ([`FirstFrame`]): the first frame's faces when it is
    /// OBJ, OFF or PLY (later frames that repeat them are read without parsing them), its
    /// corners' joining when it is STL.
    first_frame: Option<FirstFrame>,
}

impl MeshFiles {
    /// A folder (its `*.obj`, `*.ply`, `*.off` or `*.stl` files, in natural order,
    /// subfolders ignored) or a single file.
    pub fn open(input: &Path) -> Result<Self> {
        if input.is_dir() {
            Self::from_files(list_folder(input)?)
        } else {
            Self::from_files(vec![input.to_path_buf()])
        }
    }

    /// An explicit list of frame files, in time order.
    pub fn from_files(files: Vec<PathBuf>) -> Result<Self> {
        let first = files.first().ok_or_else(|| Error::NoFrames {
            path: PathBuf::from("<empty list>"),
            hint: "no files given".to_owned(),
        })?;
        let (mesh, first_frame) = mesh_file::open_first(first)?;
        if mesh.triangles.is_empty() {
            return Err(Error::NoTriangles {
                name: first.display().to_string(),
            });
        }
        Ok(Self {
            topology: mesh.topology(),
            first_positions: mesh.positions,
            first_frame,
            files,
        })
    }

    /// The frame files, in time order.
    pub fn files(&self) -> &[PathBuf] {
        &self.files
    }

    /// Reads a separate rest mesh, which must have the sequence's connectivity.
    pub fn load_reference(&self, path: &Path) -> Result<Positions> {
        let mesh = mesh_file::open(path)?;
        self.check_connectivity(path, &mesh)?;
        Ok(mesh.positions)
    }

    fn check_connectivity(&self, path: &Path, mesh: &MeshFile) -> Result<()> {
        let first = &self.files[0];
        check_vertex_count(path, mesh.positions.len(), &self.topology, first)?;
        check_triangles(path, mesh, &self.topology, first)
    }
}

/// Fails unless a mesh read from `path` has `topology`'s vertex count (`first` names the file
/// that fixed it).
pub fn check_vertex_count(
    path: &Path,
    found: usize,
    topology: &Topology,
    first: &Path,
) -> Result<()> {
    if found != topology.vertex_count {
        return Err(Error::VertexCountMismatch {
            path: path.to_path_buf(),
            first: first.to_path_buf(),
            expected: topology.vertex_count,
            found,
        });
    }
    Ok(())
}

/// Fails unless `mesh` (read from `path`) has `topology`'s triangles, in order; the error
/// names the first differing triangle and its line.
pub fn check_triangles(
    path: &Path,
    mesh: &MeshFile,
    topology: &Topology,
    first: &Path,
) -> Result<()> {
    let expected = &topology.triangles;
    let differing = (0..expected.len().max(mesh.triangles.len()))
        .find(|&t| expected.get(t) != mesh.triangles.get(t));
    match differing {
        None => Ok(()),
        Some(triangle) => Err(Error::ConnectivityMismatch {
            path: path.to_path_buf(),
            line: mesh.triangle_lines.get(triangle).map(|&l| l as usize),
            first: first.to_path_buf(),
            triangle,
            expected: expected.get(triangle).map(one_based),
            found: mesh.triangles.get(triangle).map(one_based),
        }),
    }
}

fn one_based(triangle: &[u32; 3]) -> [u32; 3] {
    triangle.map(|i| i + 1)
}

/// The mesh files directly inside `folder`, in natural order: those of the one single-mesh
/// format (OBJ, PLY, OFF or STL, extension in any case) the folder holds. A folder mixing formats
/// is an error, since which files are frames would be a guess. Hidden files (names that
/// begin with `.`) are not frames, as a shell's `*.obj` does not match them: macOS leaves
/// `._f1.obj` beside `f1.obj` (its AppleDouble metadata) on drives and shares it copies to.
pub fn list_folder(folder: &Path) -> Result<Vec<PathBuf>> {
    let io_error = |source| Error::Io {
        path: folder.to_path_buf(),
        action: "cannot list folder",
        source,
    };
    let mut by_format: Vec<(MeshFormat, Vec<PathBuf>)> = Vec::new();
    // What else the folder holds that a user might have meant, for the error when it holds
    // no frames: files of whole sequences, and folders (of frames, perhaps).
    let mut elsewhere = Elsewhere::default();
    for entry in std::fs::read_dir(folder).map_err(io_error)? {
        let entry = entry.map_err(io_error)?;
        let path = entry.path();
        // The name borrowed from the path: `DirEntry::file_name` would allocate per entry.
        if path.file_name().is_some_and(is_hidden) {
            continue;
        }
        let Some(format) = MeshFormat::from_extension(&path) else {
            elsewhere.note(&entry, path);
            continue;
        };
        if !is_file(&entry, &path) {
            continue;
        }
        match by_format.iter_mut().find(|(f, _)| *f == format) {
            Some((_, files)) => files.push(path),
            None => by_format.push((format, vec![path])),
        }
    }
    let files = match by_format.len() {
        0 => {
            return Err(Error::NoFrames {
                path: folder.to_path_buf(),
                hint: format!(
                    "no *.obj, *.ply, *.off or *.stl files in the folder{}",
                    elsewhere.hint()
                ),
            });
        }
        1 => by_format.pop().expect("one format").1,
        _ => {
            let counts: Vec<String> = by_format
                .iter()
                .map(|(f, files)| format!("{} *.{}", files.len(), f.extension()))
                .collect();
            return Err(Error::Unsupported {
                path: folder.to_path_buf(),
                message: format!(
                    "the folder mixes mesh formats ({}); list the frame files explicitly",
                    counts.join(", ")
                ),
            });
        }
    };
    Ok(in_natural_order(files))
}

/// Entries of a folder without frames that a user may have meant instead: files that hold a
/// whole sequence ([`is_sequence_file`]) and folders.
#[derive(Debug, Default)]
struct Elsewhere {
    sequence_files: Vec<PathBuf>,
    folders: Vec<PathBuf>,
}

impl Elsewhere {
    /// Names shown of each kind, at most.
    const SHOWN: usize = 3;

    /// Keeps `path` (the path of `entry`) if it is a sequence file or a folder.
    fn note(&mut self, entry: &std::fs::DirEntry, path: PathBuf) {
        if is_sequence_file(&path) {
            self.sequence_files.push(path);
        } else if is_folder(entry, &path) {
            self.folders.push(path);
        }
    }

    /// "; it holds …: give one of them", or nothing when it holds neither.
    fn hint(self) -> String {
        let mut out = String::new();
        for (paths, what) in [
            (self.sequence_files, "sequence files"),
            (self.folders, "folders"),
        ] {
            if paths.is_empty() {
                continue;
            }
            let mut names: Vec<String> = paths
                .iter()
                .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
                .collect();
            names.sort_by(|a, b| natural_cmp(a, b));
            let more = names.len().saturating_sub(Self::SHOWN);
            names.truncate(Self::SHOWN);
            let tail = if more > 0 {
                format!(" and {more} more")
            } else {
                String::new()
            };
            out += &format!(
                "; it holds {} {what} ({}{tail}): give one of them",
                paths.len(),
                names.join(", ")
            );
        }
        out
    }
}

/// `files` sorted by [`natural_cmp`] of their paths as text, each converted once: converting
/// in every comparison (validating the UTF-8 of both paths) was a fifth of listing a
/// 1,472-file folder.
fn in_natural_order(files: Vec<PathBuf>) -> Vec<PathBuf> {
    let mut named: Vec<(String, PathBuf)> = files
        .into_iter()
        .map(|path| (path.to_string_lossy().into_owned(), path))
        .collect();
    named.sort_by(|(a, _), (b, _)| natural_cmp(a, b));
    named.into_iter().map(|(_, path)| path).collect()
}

/// Whether a folder's entry is a file, or a link to one. The entry's own type comes with
/// the listing on most file systems, so only links (and entries of unknown type) cost a
/// `stat`: one per file was a millisecond of a 1,472-file folder's listing.
fn is_file(entry: &std::fs::DirEntry, path: &Path) -> bool {
    match entry.file_type() {
        Ok(kind) if kind.is_file() => true,
        Ok(kind) if kind.is_dir() => false,
        _ => path.is_file(),
    }
}

/// Whether a folder's entry of this name is hidden: its name begins with `.` (`.DS_Store`,
/// macOS's `._f1.obj`, `.git`).
pub fn is_hidden(name: &std::ffi::OsStr) -> bool {
    name.as_encoded_bytes().first() == Some(&b'.')
}

/// Whether a folder's entry is a folder, or a link to one ([`is_file`]'s counterpart).
fn is_folder(entry: &std::fs::DirEntry, path: &Path) -> bool {
    match entry.file_type() {
        Ok(kind) if kind.is_dir() => true,
        Ok(kind) if kind.is_file() => false,
        _ => path.is_dir(),
    }
}

impl FrameSource for MeshFiles {
    fn frame_count(&self) -> usize {
        self.files.len()
    }

    fn topology(&self) -> &Topology {
        &self.topology
    }

    fn frame(&self, index: usize) -> Result<Cow<'_, [[f64; 3]]>> {
        if index == 0 {
            return Ok(Cow::Borrowed(&self.first_positions));
        }
        let path = &self.files[index];
        let frame = mesh_file::open_frame(path, self.first_frame.as_ref())
            .map_err(|e| e.in_frame(index))?;
        match frame {
            Frame::Repeating(positions) => {
                check_vertex_count(path, positions.len(), &self.topology, &self.files[0])?;
                Ok(Cow::Owned(positions))
            }
            Frame::Whole(mesh) => {
                self.check_connectivity(path, &mesh)?;
                Ok(Cow::Owned(mesh.positions))
            }
        }
    }

    fn frame_name(&self, index: usize) -> Option<String> {
        Some(self.files[index].display().to_string())
    }
}

/// Writes every frame of `source` into `folder` (which must exist) as `{stem}-0001.ext`, …
/// in `format`, and returns the files written. PLY coordinates are float64 when `double`,
/// else float32; OBJ and OFF write shortest round-trip decimals.
pub fn write_folder(
    source: &dyn FrameSource,
    folder: &Path,
    stem: &str,
    format: MeshFormat,
    double: bool,
) -> Result<Vec<PathBuf>> {
    let frames = source.frame_count();
    let width = frames.to_string().len().max(4);
    let topology = source.topology();
    (0..frames)
        .map(|index| {
            let positions = source.frame(index).map_err(|e| e.in_frame(index))?;
            let name = format!("{stem}-{:0width$}.{}", index + 1, format.extension());
            let path = folder.join(name);
            let io_error = |source| Error::Io {
                path: path.clone(),
                action: "cannot write",
                source,
            };
            let file = std::fs::File::create(&path).map_err(io_error)?;
            let mut writer = std::io::BufWriter::new(file);
            match format {
                MeshFormat::Obj => crate::io::obj::write(&mut writer, &positions, topology),
                MeshFormat::Ply => crate::io::ply::write(&mut writer, &positions, topology, double),
                MeshFormat::Off => crate::io::off::write(&mut writer, &positions, topology),
                MeshFormat::Stl => crate::io::stl::write(&mut writer, &positions, topology),
            }
            .and_then(|()| std::io::Write::flush(&mut writer))
            .map_err(io_error)?;
            Ok(path)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const TRIANGLE: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n";

    fn folder(files: &[(&str, &str)]) -> tempfile::TempDir {
        let dir = tempfile::tempdir().unwrap();
        for (name, text) in files {
            std::fs::write(dir.path().join(name), text).unwrap();
        }
        dir
    }

    /// Writes a square of two triangles (`triangles`), corner 2 at height `z`, as frame
    /// `name` in `format`; returns its path.
    fn square(
        dir: &Path,
        name: &str,
        format: MeshFormat,
        z: f64,
        triangles: Vec<[u32; 3]>,
    ) -> PathBuf {
        let positions = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, z],
            [0.0, 1.0, 0.0],
        ];
        let topology = Topology {
            vertex_count: 4,
            triangles,
        };
        let sequence = crate::sequence::Sequence::new(topology, vec![positions]).unwrap();
        let folder = dir.join(name);
        std::fs::create_dir(&folder).unwrap();
        write_folder(&sequence, &folder, "f", format, false)
            .unwrap()
            .remove(0)
    }

    #[test]
    fn a_later_frame_that_repeats_the_first_s_faces_is_read_by_its_vertices_in_every_format() {
        let dir = tempfile::tempdir().unwrap();
        let triangles = vec![[0, 1, 2], [0, 2, 3]];
        for format in [
            MeshFormat::Obj,
            MeshFormat::Off,
            MeshFormat::Ply,
            MeshFormat::Stl,
        ] {
            let name = format.extension();
            let first = square(
                dir.path(),
                &format!("{name}0"),
                format,
                0.0,
                triangles.clone(),
            );
            let later = square(
                dir.path(),
                &format!("{name}1"),
                format,
                0.75,
                triangles.clone(),
            );
            let (_, repeat) = mesh_file::open_first(&first).unwrap();
            let repeat = repeat.expect("every format writes a layout later frames can repeat");
            // Two routes to one frame: its vertices alone, and the whole parse.
            match mesh_file::open_frame(&later, Some(&repeat)).unwrap() {
                Frame::Repeating(positions) => {
                    assert_eq!(
                        positions,
                        mesh_file::open(&later).unwrap().positions,
                        "{name}"
                    )
                }
                Frame::Whole(_) => panic!("{name}: the repeated faces were parsed"),
            }
            if format == MeshFormat::Stl {
                continue; // STL has no faces of its own: its corners are read by the first's.
            }
            // Other faces are parsed whole, for the caller to compare with the first's; so is
            // an OFF frame whose face count differs, even where its face lines do not.
            if format == MeshFormat::Off {
                let text = std::fs::read_to_string(&later)
                    .unwrap()
                    .replacen("4 2 0", "4 1 0", 1);
                let fewer = dir.path().join("fewer.off");
                std::fs::write(&fewer, text).unwrap();
                let frame = mesh_file::open_frame(&fewer, Some(&repeat)).unwrap();
                assert!(matches!(frame, Frame::Whole(mesh) if mesh.triangles.len() == 1));
            }
            let other = square(
                dir.path(),
                &format!("{name}2"),
                format,
                0.75,
                vec![[0, 1, 2], [0, 3, 2]],
            );
            let frame = mesh_file::open_frame(&other, Some(&repeat)).unwrap();
            assert!(
                matches!(frame, Frame::Whole(mesh) if mesh.triangles[1] == [0, 3, 2]),
                "{name}"
            );
        }
    }

    /// The file names of the frames `MeshFiles` finds in `folder`, in their order.
    fn frame_names(folder: &Path) -> Vec<String> {
        MeshFiles::open(folder)
            .unwrap()
            .files()
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect()
    }

    #[test]
    fn folder_frames_come_in_natural_order_without_subfolders() {
        let dir = folder(&[
            ("f10.obj", TRIANGLE),
            ("f2.obj", TRIANGLE),
            ("f1.OBJ", TRIANGLE),
        ]);
        std::fs::create_dir(dir.path().join("sub.obj")).unwrap();
        std::fs::write(dir.path().join("notes.txt"), "x").unwrap();
        assert_eq!(frame_names(dir.path()), vec!["f1.OBJ", "f2.obj", "f10.obj"]);
    }

    /// Regression: a folder copied from a Mac holds `._f1.obj` (AppleDouble metadata, binary)
    /// beside `f1.obj`, and reading it as a frame failed the folder.
    #[test]
    fn hidden_files_are_not_frames() {
        let dir = folder(&[
            ("f1.obj", TRIANGLE),
            ("._f1.obj", "\0\u{5}\u{16}\u{7}\0\u{2}Mac OS X"),
            (".f0.obj", TRIANGLE),
            ("f2.obj", TRIANGLE),
        ]);
        assert_eq!(frame_names(dir.path()), vec!["f1.obj", "f2.obj"]);
        let only_hidden = folder(&[("._f1.obj", "x"), (".DS_Store", "x")]);
        assert!(matches!(
            MeshFiles::open(only_hidden.path()).unwrap_err(),
            Error::NoFrames { .. }
        ));
    }

    #[cfg(unix)]
    #[test]
    fn links_to_frames_are_frames_and_links_to_folders_are_not() {
        let elsewhere = folder(&[("kept.obj", TRIANGLE)]);
        let dir = folder(&[("f1.obj", TRIANGLE)]);
        std::os::unix::fs::symlink(elsewhere.path().join("kept.obj"), dir.path().join("f2.obj"))
            .unwrap();
        std::os::unix::fs::symlink(elsewhere.path(), dir.path().join("f3.obj")).unwrap();
        std::os::unix::fs::symlink(dir.path().join("gone.obj"), dir.path().join("f4.obj")).unwrap();
        assert_eq!(frame_names(dir.path()), vec!["f1.obj", "f2.obj"]);
    }

    #[test]
    fn differing_face_names_file_and_face() {
        let other = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 3 4\n";
        let dir = folder(&[("a1.obj", TRIANGLE), ("a2.obj", other)]);
        let sequence = MeshFiles::open(dir.path()).unwrap();
        match sequence.frame(1).unwrap_err() {
            Error::ConnectivityMismatch {
                path,
                line,
                triangle,
                expected,
                found,
                ..
            } => {
                assert!(path.ends_with("a2.obj"));
                assert_eq!((line, triangle), (Some(6), 1));
                assert_eq!((expected, found), (Some([2, 4, 3]), Some([2, 3, 4])));
            }
            other => panic!("expected a connectivity mismatch, got {other}"),
        }
    }

    #[test]
    fn faces_written_differently_with_the_same_triangles_are_accepted() {
        let same_triangles = "v 0 0 1\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1/1 2/2 3/3\nf -3 -1 -2\n";
        let dir = folder(&[
            ("a1.obj", TRIANGLE),
            ("a2.obj", TRIANGLE),
            ("a3.obj", same_triangles),
        ]);
        let sequence = MeshFiles::open(dir.path()).unwrap();
        assert_eq!(sequence.frame(1).unwrap()[0], [0.0, 0.0, 0.0]);
        assert_eq!(sequence.frame(2).unwrap()[0], [0.0, 0.0, 1.0]);
    }

    #[test]
    fn missing_face_and_vertex_count_are_reported() {
        let fewer_faces = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\n";
        let fewer_vertices = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        let dir = folder(&[
            ("a1.obj", TRIANGLE),
            ("a2.obj", fewer_faces),
            ("a3.obj", fewer_vertices),
        ]);
        let sequence = MeshFiles::open(dir.path()).unwrap();
        let message = sequence.frame(1).unwrap_err().to_string();
        assert!(
            message.contains("triangle 1") && message.contains("missing"),
            "{message}"
        );
        assert!(matches!(
            sequence.frame(2).unwrap_err(),
            Error::VertexCountMismatch {
                expected: 4,
                found: 3,
                ..
            }
        ));
    }

    #[test]
    fn non_finite_coordinate_names_frame_and_vertex() {
        let bad = "v 0 0 0\nv 1 0 0\nv 0 nan 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n";
        let dir = folder(&[("a1.obj", TRIANGLE), ("a2.obj", TRIANGLE), ("a3.obj", bad)]);
        let sequence = MeshFiles::open(dir.path()).unwrap();
        let error = sequence.frame(2).unwrap_err();
        assert!(matches!(
            error,
            Error::NonFiniteCoordinate {
                frame: 2,
                vertex: 2,
                line: 3,
                ..
            }
        ));
        let message = error.to_string();
        assert!(
            message.contains("a3.obj:3") && message.contains("frame 2, vertex 2"),
            "{message}"
        );
    }

    #[test]
    fn empty_folder_is_an_error() {
        let dir = folder(&[("readme.txt", "x")]);
        let error = MeshFiles::open(dir.path()).unwrap_err();
        assert!(matches!(error, Error::NoFrames { .. }));
        assert!(
            error
                .to_string()
                .ends_with("(no *.obj, *.ply, *.off or *.stl files in the folder)"),
            "{error}"
        );
    }

    /// Regression: a folder of glTF files, or of folders of frames (`../shared/data`), was
    /// refused as having no frames, with no word of what it did hold.
    #[test]
    fn a_folder_without_frames_names_the_sequences_it_holds() {
        let dir = folder(&[("robot.GLB", "x"), ("fox.glb", "x"), ("notes.txt", "x")]);
        for name in ["take1", "take2", "take3", "take10"] {
            std::fs::create_dir(dir.path().join(name)).unwrap();
        }
        let message = MeshFiles::open(dir.path()).unwrap_err().to_string();
        assert!(
            message.ends_with(
                "(no *.obj, *.ply, *.off or *.stl files in the folder; it holds 2 sequence files \
                 (fox.glb, robot.GLB): give one of them; it holds 4 folders (take1, take2, \
                 take3 and 1 more): give one of them)"
            ),
            "{message}"
        );
    }
}
