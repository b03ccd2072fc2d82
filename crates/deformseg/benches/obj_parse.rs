//! OBJ parsing against the speed of reading the same bytes: deformseg's reader, `tobj` on
//! the same text, and `std::fs::read` of the same file (from the page cache) as the floor;
//! then a whole folder of frames, read in parallel versus read and parsed in parallel.
//! Uses horse-gallop when `../shared` is present, else frames of the synthetic creature.

use std::path::{Path, PathBuf};

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use deformseg::io::mesh_files::list_folder;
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

fn parsers(c: &mut Criterion) {
    let (name, folder, _guard) = frames_folder();
    let files = list_folder(&folder).unwrap();
    one_file(c, &name, &files[0]);
    whole_folder(c, &name, &files);
}

criterion_group!(benches, parsers);
criterion_main!(benches);
