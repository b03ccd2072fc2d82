//! Every reader on the same animation: the time to read all of its frames through
//! `FrameSource::frame`, one thread, from the page cache. A synthetic creature of 96 frames
//! and 16,843 triangles (the horse's count) is written in each format; glTF is timed on
//! `Fox.glb` (478 frames of evaluation: skinning, sampling) when `../shared` is present.

use std::path::{Path, PathBuf};

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use deformseg::io::gltf::{self, GltfOptions};
use deformseg::io::input::{self, InputOptions};
use deformseg::io::mesh_file::MeshFormat;
use deformseg::io::mesh_files::write_folder;
use deformseg::io::{mdd, npz, pc2};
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
    out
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
    let fox = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/gltf/Fox.glb");
    if fox.is_file() {
        let sequence = gltf::open(&fox, &GltfOptions::default()).unwrap();
        group.throughput(Throughput::Elements(sequence.frame_count() as u64));
        group.bench_function("gltf Fox.glb (evaluated)", |b| {
            b.iter(|| read_all(&sequence))
        });
    }
    group.finish();
}

criterion_group!(benches, readers);
criterion_main!(benches);
