//! `deformseg info`.

use anyhow::Result;
use deformseg::io::hdf5::{self, VertexDataset};
use deformseg::io::input::{Format, hdf5_vertex_datasets};
use deformseg::io::input_info::{InputInfo, describe};
use deformseg::mesh::JoinedMesh;

use crate::args::InfoArgs;
use crate::progress::{Bars, Observed};
use crate::segment::open_input;

pub fn run(args: &InfoArgs) -> Result<()> {
    let datasets = hdf5_datasets(args)?;
    if let Some(datasets) = datasets.as_ref().filter(|d| needs_choice(d, args)) {
        print_choices(datasets, args.json)?;
        return Ok(());
    }
    let mut input = open_input(&args.input.inputs, &args.input.reading)?;
    input = Observed::wrap_input(input, "reading", &Bars::new(!args.json));
    let info = describe(&input)?;
    // Several vertex datasets are listed beside the one read, so that `--dataset` can pick
    // another (the notice of a default choice points here).
    let others = datasets.filter(|d| d.len() > 1);
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&InfoJson {
                info: &info,
                datasets: others.as_deref()
            })?
        );
    } else {
        print!("{}", text(&info));
        if let Some(others) = &others {
            print!("{}", listing(others));
        }
    }
    Ok(())
}

/// `info --json`: the input's description, and an HDF5 file's vertex datasets when it has
/// several.
#[derive(serde::Serialize)]
struct InfoJson<'a> {
    #[serde(flatten)]
    info: &'a InputInfo,
    #[serde(skip_serializing_if = "Option::is_none")]
    datasets: Option<&'a [VertexDataset]>,
}

/// The vertex datasets of a single HDF5 input, or `None` for any other input.
fn hdf5_datasets(args: &InfoArgs) -> Result<Option<Vec<VertexDataset>>> {
    match args.input.inputs.as_slice() {
        [path] => Ok(hdf5_vertex_datasets(path)?),
        _ => Ok(None),
    }
}

/// Whether reading would fail for want of `--dataset` (DFAUST's registrations hold one
/// dataset a sequence): `info` then lists them, for `--dataset`, rather than fail.
fn needs_choice(datasets: &[VertexDataset], args: &InfoArgs) -> bool {
    args.input.reading.dataset.is_none() && hdf5::needs_choice(datasets)
}

fn print_choices(datasets: &[VertexDataset], json: bool) -> Result<()> {
    if json {
        let listing = serde_json::json!({ "format": Format::Hdf5, "datasets": datasets });
        println!("{}", serde_json::to_string_pretty(&listing)?);
    } else {
        print!("format: hdf5\n{}", listing(datasets));
    }
    Ok(())
}

fn listing(datasets: &[VertexDataset]) -> String {
    let mut out = format!(
        "vertex datasets: {} (read one with --dataset NAME)\n",
        datasets.len()
    );
    for dataset in datasets {
        out += &format!("  {}: {}\n", dataset.name, dataset.describe());
    }
    out
}

fn text(info: &InputInfo) -> String {
    let mut out = format!("format: {}\n", info.format.name());
    out += &format!("frames: {}\n", info.frames);
    out += &format!("vertices: {}\n", info.vertices);
    out += &format!(
        "triangles: {}{}\n",
        info.triangles,
        if info.triangles == 0 {
            " (give --topology MESH for the triangles)"
        } else {
            ""
        }
    );
    out += &format!("degenerate triangles: {}\n", info.degenerate_triangles);
    if let (Some(rate), Some(duration)) = (info.frame_rate, info.duration) {
        out += &format!("frame rate: {rate} fps\nduration: {duration:.4} s\n");
    }
    let [low, high] = info.bounding_box;
    out += &format!(
        "bounding box: ({:.6}, {:.6}, {:.6}) to ({:.6}, {:.6}, {:.6})\n",
        low[0], low[1], low[2], high[0], high[1], high[2]
    );
    if !info.clips.is_empty() {
        out += &format!("clips: {}\n", info.clips.len());
        for clip in &info.clips {
            out += &format!("  {}: frames {}..={}\n", clip.name, clip.first, clip.last);
        }
    }
    out += &meshes_text(&info.meshes);
    for notice in &info.notices {
        out += &format!("note: {notice}\n");
    }
    out
}

/// The joined meshes, one a line: the first 20 (a fractured simulation joins hundreds; the
/// JSON lists every one).
fn meshes_text(meshes: &[JoinedMesh]) -> String {
    const SHOWN: usize = 20;
    if meshes.is_empty() {
        return String::new();
    }
    let mut out = format!("meshes: {}\n", meshes.len());
    for mesh in meshes.iter().take(SHOWN) {
        out += &format!(
            "  {}: vertices {}..{}, triangles {}..{}\n",
            mesh.name,
            mesh.first_vertex,
            mesh.first_vertex + mesh.vertices,
            mesh.first_triangle,
            mesh.first_triangle + mesh.triangles
        );
    }
    if meshes.len() > SHOWN {
        out += &format!(
            "  and {} more (--json lists every one)\n",
            meshes.len() - SHOWN
        );
    }
    out
}
