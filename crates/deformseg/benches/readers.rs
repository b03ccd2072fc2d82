//! Every reader on the same animation: the time to read all of its frames through
//! `FrameSource::frame`, one thread, from the page cache. A synthetic creature of 96 frames
//! and 16,843 triangles (the horse's count) is written in each format (HDF5 in both of its
//! layouts, and DFAUST's once more with its opening, which reads it whole); glTF is timed on
//! `Fox.glb` (478 frames of evaluation: skinning, sampling) when `../shared` is present.
//! Alembic, which deformseg does not write, is timed on the archive Blender exported for the
//! tests (32 frames of three meshes under moving transforms), beside the same frames as `.npz`.

use std::path::{Path, PathBuf};

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use deformseg::io::gltf::{self, GltfOptions};
use deformseg::io::hdf5::Hdf5Options;
use deformseg::io::input::{self, InputOptions};
use deformseg::io::mesh_file::MeshFormat;
use deformseg::io::mesh_files::write_folder;
use deformseg::io::{anime, mdd, npz, pc2};
use deformseg::sequence::FrameSource;
use deformseg::synth::{Animation, SynthConfig};

const FRAMES: usize = 96;

/// Writes the creature in every format under `dir`: (name, inputs, options).
fn write_formats(dir: &Path) -> Vec<(&'static str, Vec<PathBuf>, InputOptions)> {
    let animation = Animation::new(&SynthConfig {
        triangles: Some(16_843),
        frames: Some(FRAMES),
        ..SynthConfig::default()
    });
    let mut out = Vec::new();
    for (name, format, double) in [
        ("obj folder", MeshFormat::Obj, true),
        ("ply folder (binary f32)", MeshFormat::Ply, false),
        ("off folder", MeshFormat::Off, true),
        ("stl folder (binary f32)", MeshFormat::Stl, false),
    ] {
        let folder = dir.join(format.extension());
        std::fs::create_dir(&folder).unwrap();
        write_folder(&animation, &folder, "f", format, double).unwrap();
        out.push((name, vec![folder], InputOptions::default()));
    }
    let topology = InputOptions {
        topology: Some(dir.join("obj/f-0001.obj")),
        ..InputOptions::default()
    };
    let cache = dir.join("c.pc2");
    pc2::write(std::fs::File::create(&cache).unwrap(), &animation, 0.0).unwrap();
    out.push(("pc2", vec![cache], topology.clone()));
    let cache = dir.join("c.mdd");
    mdd::write(std::fs::File::create(&cache).unwrap(), &animation, 30.0).unwrap();
    out.push(("mdd", vec![cache], topology));
    let archive = dir.join("c.npz");
    npz::write(std::fs::File::create(&archive).unwrap(), &animation, false).unwrap();
    out.push(("npz (stored f32)", vec![archive], InputOptions::default()));
    let offsets = dir.join("c.anime");
    anime::write(std::fs::File::create(&offsets).unwrap(), &animation).unwrap();
    out.push((
        "anime (offsets from frame 0, f32)",
        vec![offsets],
        InputOptions::default(),
    ));
    for (name, file, dfaust) in [
        ("hdf5 (frames × vertices × 3, f32)", "numpy.h5", false),
        (
            "hdf5 (DFAUST's vertices × 3 × frames, f32)",
            "dfaust.h5",
            true,
        ),
    ] {
        let path = dir.join(file);
        write_hdf5(&animation, &path, dfaust);
        out.push((name, vec![path], InputOptions::default()));
    }
    out
}

/// Writes `source` as an HDF5 file of float32 vertices, in DFAUST's layout or NumPy's, with
/// its `faces`.
fn write_hdf5(source: &dyn FrameSource, path: &Path, dfaust: bool) {
    use hdf5_writer::{DatasetBuilder, Hdf5Builder, WriteOptions};
    let frames: Vec<Vec<[f64; 3]>> = (0..source.frame_count())
        .map(|i| source.frame(i).unwrap().into_owned())
        .collect();
    let (count, vertices) = (frames.len(), source.topology().vertex_count);
    let (shape, values): (Vec<u64>, Vec<f32>) = if dfaust {
        let values = (0..vertices * 3)
            .flat_map(|element| {
                frames
                    .iter()
                    .map(move |f| f[element / 3][element % 3] as f32)
            })
            .collect();
        (vec![vertices as u64, 3, count as u64], values)
    } else {
        let values = frames
            .iter()
            .flatten()
            .flatten()
            .map(|&c| c as f32)
            .collect();
        (vec![count as u64, vertices as u64, 3], values)
    };
    let triangles = &source.topology().triangles;
    let faces: Vec<i32> = triangles.iter().flatten().map(|&i| i as i32).collect();
    let plan = Hdf5Builder::new()
        .dataset(DatasetBuilder::typed_data::<f32>("sequence", shape, &values).unwrap())
        .dataset(
            DatasetBuilder::typed_data::<i32>("faces", [triangles.len() as u64, 3], &faces)
                .unwrap(),
        )
        .into_plan()
        .unwrap();
    std::fs::write(path, plan.encode(WriteOptions::default()).unwrap()).unwrap();
}

fn read_all(source: &dyn FrameSource) -> usize {
    (0..source.frame_count())
        .map(|i| source.frame(i).unwrap().len())
        .sum()
}

fn readers(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let mut group = c.benchmark_group("read every frame");
    group.sample_size(10);
    group.throughput(Throughput::Elements(FRAMES as u64));
    for (name, inputs, options) in write_formats(dir.path()) {
        let input = input::open(&inputs, &options).unwrap();
        group.bench_function(name, |b| b.iter(|| read_all(input.source())));
    }
    // DFAUST's layout is read whole when opened: that is timed too.
    let dfaust = dir.path().join("dfaust.h5");
    group.bench_function("hdf5 (DFAUST's layout), opened and every frame", |b| {
        b.iter(|| read_all(&deformseg::io::hdf5::open(&dfaust, &Hdf5Options::default()).unwrap()))
    });
    let fox = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/gltf/Fox.glb");
    if fox.is_file() {
        let sequence = gltf::open(&fox, &GltfOptions::default()).unwrap();
        group.throughput(Throughput::Elements(sequence.frame_count() as u64));
        group.bench_function("gltf Fox.glb (evaluated)", |b| {
            b.iter(|| read_all(&sequence))
        });
    }
    group.finish();
    alembic_fixture(c);
}

/// Blender's Alembic export of `tests/alembic_input.rs` and its evaluation as `.npz`: the
/// archive's cost a frame beyond reading the points (its transforms, three reads a mesh).
fn alembic_fixture(c: &mut Criterion) {
    let stem =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/alembic/sheet-arm-ground");
    let mut group = c.benchmark_group("read every frame of Blender's Alembic fixture");
    group.throughput(Throughput::Elements(32));
    for extension in ["abc", "npz"] {
        let inputs = [stem.with_extension(extension)];
        let input = input::open(&inputs, &InputOptions::default()).unwrap();
        group.bench_function(extension, |b| b.iter(|| read_all(input.source())));
    }
    group.bench_function("abc, opened and every frame", |b| {
        b.iter(|| {
            read_all(
                &deformseg::io::alembic::open(&stem.with_extension("abc"), &Default::default())
                    .unwrap(),
            )
        })
    });
    group.finish();
}

criterion_group!(benches, readers);
criterion_main!(benches);
