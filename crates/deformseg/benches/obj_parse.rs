//! OBJ parsing against the speed of reading the same bytes: deformseg's reader, `tobj` on
//! the same text, and `std::fs::read` of the same file (from the page cache) as the floor;
//! then a whole folder of frames, read in parallel versus read and parsed in parallel.
//! Uses horse-gallop when `../shared` is present, else frames of the synthetic creature; and
//! a Face2-size folder (1,472 small files of 269 triangles, the synthetic creature written by
//! `write_folder`), where per-file costs (open, close, allocation) weigh most: there also the
//! pipeline's own reading alone (each thread's reused buffer, no parse).

use std::path::{Path, PathBuf};

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use deformseg::io::byte_source::with_file_bytes;
use deformseg::io::mesh_file::MeshFormat;
use deformseg::io::mesh_files::{MeshFiles, list_folder, write_folder};
use deformseg::io::obj;
use deformseg::sequence::FrameSource;
use deformseg::synth::{SynthConfig, creature};
use rayon::prelude::*;

/// A folder of OBJ frames: horse-gallop, or 48 synthetic frames written to a temporary
/// folder (kept alive by the returned guard).
fn frames_folder() -> (String, PathBuf, Option<tempfile::TempDir>) {
    let horse = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/horse-gallop");
    if horse.is_dir() {
        return ("horse-gallop".to_owned(), horse, None);
    }
    let dir = tempfile::tempdir().unwrap();
    let synthetic = creature(&SynthConfig {
        triangles: Some(16_843),
        frames: Some(48),
        ..SynthConfig::default()
    });
    for (i, frame) in synthetic.sequence.frames().iter().enumerate() {
        let file = std::fs::File::create(dir.path().join(format!("f{i:04}.obj"))).unwrap();
        obj::write(
            std::io::BufWriter::new(file),
            frame,
            synthetic.sequence.topology(),
        )
        .unwrap();
    }
    ("synthetic".to_owned(), dir.path().to_path_buf(), Some(dir))
}

fn one_file(c: &mut Criterion, name: &str, path: &Path) {
    let bytes = std::fs::read(path).unwrap();
    let mut group = c.benchmark_group(format!("obj one {name} frame"));
    group.throughput(Throughput::Bytes(bytes.len() as u64));
    group.bench_function("std::fs::read", |b| b.iter(|| std::fs::read(path).unwrap()));
    group.bench_function("deformseg (read + parse)", |b| {
        b.iter(|| obj::open(path).unwrap())
    });
    group.bench_function("deformseg (parse only)", |b| {
        b.iter(|| obj::parse(&bytes, path).unwrap())
    });
    group.bench_function("tobj (parse only)", |b| {
        b.iter(|| {
            let options = tobj::LoadOptions {
                triangulate: true,
                ..Default::default()
            };
            tobj::load_obj_buf(&mut bytes.as_slice(), &options, |_| {
                Err(tobj::LoadError::OpenFileFailed)
            })
            .unwrap()
        })
    });
    group.finish();
}

fn whole_folder(c: &mut Criterion, name: &str, files: &[PathBuf]) {
    let total: u64 = files.iter().map(|f| f.metadata().unwrap().len()).sum();
    let mut group = c.benchmark_group(format!("obj folder {name} ({} files)", files.len()));
    group.throughput(Throughput::Bytes(total));
    group.sample_size(20);
    group.bench_function("std::fs::read, parallel", |b| {
        b.iter(|| {
            files
                .par_iter()
                .map(|f| std::fs::read(f).unwrap().len())
                .sum::<usize>()
        })
    });
    group.bench_function("deformseg read + parse, parallel", |b| {
        b.iter(|| {
            files
                .par_iter()
                .map(|f| obj::open(f).unwrap().positions.len())
                .sum::<usize>()
        })
    });
    group.finish();
}

/// Face2's size of the paper's Table 1 as a folder of OBJ files (kept alive by the guard).
fn face2_folder() -> (PathBuf, tempfile::TempDir) {
    let dir = tempfile::tempdir().unwrap();
    let synthetic = creature(&SynthConfig {
        seed: 11,
        triangles: Some(269),
        frames: Some(1_472),
        ..SynthConfig::default()
    });
    write_folder(&synthetic.sequence, dir.path(), "f", MeshFormat::Obj, true).unwrap();
    (dir.path().to_path_buf(), dir)
}

fn parsers(c: &mut Criterion) {
    let (name, folder, _guard) = frames_folder();
    let files = list_folder(&folder).unwrap();
    one_file(c, &name, &files[0]);
    whole_folder(c, &name, &files);
    let (face2, _face2_guard) = face2_folder();
    let files = list_folder(&face2).unwrap();
    whole_folder(c, "Face2-size", &files);
    let mut group = c.benchmark_group("obj folder Face2-size (1472 files)");
    group.sample_size(20);
    // The floor of any correctly rounded reader: converting the coordinates' decimal text
    // alone, already split into numbers and in memory.
    let (text, numbers) = coordinate_texts(&files);
    group.bench_function("fast-float2 on the coordinates alone, parallel", |b| {
        b.iter(|| {
            numbers
                .par_chunks(4096)
                .map(|chunk| {
                    chunk
                        .iter()
                        .map(|range| fast_float2::parse::<f64, _>(&text[range.clone()]).unwrap())
                        .sum::<f64>()
                })
                .sum::<f64>()
        })
    });
    // The pipeline's own reading, without the parse: each thread's reused buffer.
    group.bench_function("with_file_bytes (reused buffers), parallel", |b| {
        b.iter(|| {
            files
                .par_iter()
                .map(|f| with_file_bytes(f, |bytes| Ok(bytes.len())).unwrap())
                .sum::<usize>()
        })
    });
    group.bench_function("MeshFiles::open + every frame, parallel", |b| {
        b.iter(|| {
            let frames = MeshFiles::open(&face2).unwrap();
            (0..frames.frame_count())
                .into_par_iter()
                .map(|i| frames.frame(i).unwrap().len())
                .sum::<usize>()
        })
    });
    group.finish();
}

/// Every coordinate's text in the `v` lines of `files`, end to end, and where each is.
fn coordinate_texts(files: &[PathBuf]) -> (Vec<u8>, Vec<std::ops::Range<usize>>) {
    let mut text = Vec::new();
    let mut numbers = Vec::new();
    for file in files {
        let bytes = std::fs::read(file).unwrap();
        for line in bytes.split(|&b| b == b'\n') {
            if let Some(rest) = line.strip_prefix(b"v ") {
                for number in rest.split(|&b| b == b' ') {
                    let start = text.len();
                    text.extend_from_slice(number);
                    numbers.push(start..text.len());
                }
            }
        }
    }
    (text, numbers)
}

criterion_group!(benches, parsers);
criterion_main!(benches);
