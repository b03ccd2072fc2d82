//! `deformseg convert`: any input to an OBJ, PLY, OFF or STL folder, PC2, MDD, NPZ,
//! DeformingThings4D's `.anime` or a USD stage (`.usda`).

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use deformseg::io::mesh_file::MeshFormat;
use deformseg::io::mesh_files::write_folder;
use deformseg::io::usd::writer as usd_writer;
use deformseg::io::{anime, mdd, npz, pc2};

use crate::args::ConvertArgs;
use crate::atomic_write::{refuse_standard_output, write_file_atomically, write_folder_atomically};
use crate::progress::{Bars, Observed};
use crate::segment::open_input;

/// What an output path asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Output {
    Folder(MeshFormat),
    Pc2,
    Mdd,
    Npz,
    Anime,
    Usda,
}

impl Output {
    fn from_path(path: &Path) -> Result<Self> {
        let extension = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        Ok(match extension.as_deref() {
            None | Some("obj") => Output::Folder(MeshFormat::Obj),
            Some("ply") => Output::Folder(MeshFormat::Ply),
            Some("off") => Output::Folder(MeshFormat::Off),
            Some("stl") => Output::Folder(MeshFormat::Stl),
            Some("pc2") => Output::Pc2,
            Some("mdd") => Output::Mdd,
            Some("npz") => Output::Npz,
            Some("anime") => Output::Anime,
            Some("usda") => Output::Usda,
            Some("usd" | "usdc" | "usdz") => bail!(
                "{}: cannot write binary USD (the writer at hand emits a crate version Blender 5.0 \
                 reads as an empty stage); write .usda, USD's text, which every USD tool reads",
                path.display()
            ),
            Some(other) => bail!(
                "{}: cannot write .{other}; write a folder (no extension, .obj, .ply, .off or .stl), .pc2, .mdd, .npz, .anime or .usda",
                path.display()
            ),
        })
    }
}

pub fn run(args: &ConvertArgs) -> Result<()> {
    let (output, inputs): (&PathBuf, &[PathBuf]) =
        args.paths.split_last().expect("clap requires 2");
    refuse_standard_output(
        "convert's output",
        output,
        "the output's format is chosen by its extension",
    )?;
    let kind = Output::from_path(output)?;
    let input = open_input(inputs, &args.reading)?;
    let double = input.double_precision;
    let frame_rate = input.frame_rate.unwrap_or(args.output_fps);
    let files = input.files.clone();
    let read: Vec<&Path> = files.iter().map(PathBuf::as_path).collect();
    let notices = input.notices.clone();
    let input = Observed::wrap_input(input, "converting", &Bars::new(true));
    let source = input.source();
    if source.topology().triangles.is_empty() && !matches!(kind, Output::Pc2 | Output::Mdd) {
        bail!("the input has no triangles: give --topology MESH, or convert to .pc2 or .mdd");
    }
    match kind {
        Output::Folder(format) => write_folder_atomically(output, &read, |folder| {
            write_folder(source, folder, "frame", format, double)?;
            Ok(())
        })?,
        Output::Pc2 => write_file_atomically(output, &read, |file| {
            write_streamed(file, |w| pc2::write(w, source, 0.0), output)
        })?,
        Output::Mdd => write_file_atomically(output, &read, |file| {
            write_streamed(file, |w| mdd::write(w, source, frame_rate), output)
        })?,
        Output::Npz => write_file_atomically(output, &read, |file| {
            npz::write(BufWriter::new(file), source, double).map_err(|e| blame(e, output))
        })?,
        Output::Anime => write_file_atomically(output, &read, |file| {
            write_streamed(file, |w| anime::write(w, source), output)
        })?,
        Output::Usda => write_file_atomically(output, &read, |file| {
            let mut buffered = BufWriter::new(file);
            usd_writer::write(&mut buffered, source, frame_rate).map_err(|e| blame(e, output))?;
            buffered
                .flush()
                .with_context(|| format!("cannot write {}", output.display()))
        })?,
    }
    for notice in notices {
        eprintln!("deformseg: note: {notice}");
    }
    eprintln!(
        "wrote {} frames of {} vertices to {}",
        source.frame_count(),
        source.topology().vertex_count,
        output.display()
    );
    let has_triangles = !source.topology().triangles.is_empty();
    if has_triangles && matches!(kind, Output::Pc2 | Output::Mdd) {
        let mesh = topology_mesh(args.reading.topology.as_deref(), &read);
        eprintln!("deformseg: note: {}", positions_only_notice(output, mesh));
    }
    Ok(())
}

/// A mesh file that holds the converted frames' triangles, to name for `--topology`: the one
/// the input was read with, or the input's first frame when that is a mesh file.
fn topology_mesh<'a>(given: Option<&'a Path>, read: &[&'a Path]) -> Option<&'a Path> {
    given.or_else(|| {
        read.first()
            .copied()
            .filter(|first| MeshFormat::from_extension(first).is_some())
    })
}

/// What to say after writing a point cache, which keeps no triangles: how to segment it
/// (a user who converted a folder of OBJ to PC2 otherwise meets "give --topology MESH" only
/// when they segment it).
fn positions_only_notice(output: &Path, mesh: Option<&Path>) -> String {
    let how = match mesh {
        Some(mesh) => format!("give --topology {} to segment it", mesh.display()),
        None => "segment it with --topology MESH, a mesh of the same vertices and triangles \
                 (`deformseg convert INPUT DIR` writes the frames as OBJ; the first is one)"
            .to_owned(),
    };
    format!(
        "{} holds vertex positions only, not the triangles: {how}",
        output.display()
    )
}

fn write_streamed(
    file: &mut std::fs::File,
    write: impl FnOnce(&mut BufWriter<&mut std::fs::File>) -> deformseg::Result<()>,
    output: &Path,
) -> Result<()> {
    let mut writer = BufWriter::with_capacity(1 << 20, file);
    write(&mut writer).map_err(|e| blame(e, output))?;
    writer
        .flush()
        .with_context(|| format!("{}: cannot write", output.display()))
}

/// A writer's error in the words of what failed: writing the output, or reading the input
/// (a frame that cannot be read is no failure to write).
fn blame(error: deformseg::Error, output: &Path) -> anyhow::Error {
    let writing = matches!(
        &error,
        deformseg::Error::Io {
            action: "cannot write",
            ..
        }
    );
    if writing {
        anyhow::Error::new(error).context(format!("{}: cannot write", output.display()))
    } else {
        anyhow::Error::new(error).context(format!(
            "converting to {}: the input could not be read",
            output.display()
        ))
    }
}
