//! OBJ parsing: deformseg's reader against `tobj` on the same bytes, and a plain copy of
//! those bytes as the floor. Uses a horse-gallop frame when `../shared` is present, else a
//! synthetic creature frame.

use std::path::PathBuf;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use deformseg::io::obj;
use deformseg::sequence::FrameSource;
use deformseg::synth::{SynthConfig, creature};

fn sample() -> (String, Vec<u8>) {
    let horse = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/horse-gallop/horse-gallop-0001.obj");
    if let Ok(bytes) = std::fs::read(&horse) {
        return ("horse-gallop frame".to_owned(), bytes);
    }
    let synthetic = creature(&SynthConfig {
        sides: 48,
        rings_per_bone: 24,
        ..SynthConfig::default()
    });
    let mut bytes = Vec::new();
    obj::write(
        &mut bytes,
        &synthetic.sequence.frames()[0],
        synthetic.sequence.topology(),
    )
    .unwrap();
    ("synthetic frame".to_owned(), bytes)
}

fn parsers(c: &mut Criterion) {
    let (name, bytes) = sample();
    let mut group = c.benchmark_group(format!("obj {name} ({} bytes)", bytes.len()));
    group.throughput(Throughput::Bytes(bytes.len() as u64));
    group.bench_function("copy of the bytes", |b| b.iter(|| bytes.clone()));
    group.bench_function("deformseg", |b| {
        b.iter(|| obj::parse(&bytes, "frame.obj".as_ref()).unwrap())
    });
    group.bench_function("tobj", |b| {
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

criterion_group!(benches, parsers);
criterion_main!(benches);
