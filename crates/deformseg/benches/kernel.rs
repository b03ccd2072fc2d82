//! The automatic method's stages: the kernel of the embedded frames, the DP over every K and
//! the penalised optimum directly, and the whole method on a sequence segmented whole (2,000
//! frames) and chunk by chunk (20,000 frames), with the paper's method on the same 2,000
//! frames beside it.
//!
//! `cargo bench -p deformseg --bench kernel`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use deformseg::descriptor::strain::StrainMatrix;
use deformseg::dissimilarity::frame::frame_dissimilarity;
use deformseg::params::Params;
use deformseg::pipeline::{Reference, analyse, normalised_descriptors};
use deformseg::progress::Silent;
use deformseg::segmenter::kernel::embedding::Embedding;
use deformseg::segmenter::kernel::gram::{KernelKind, into_kernel, median_distance};
use deformseg::segmenter::kernel::partition::Partitions;
use deformseg::segmenter::kernel::penalised_partition::penalised_partition;
use deformseg::segmenter::kernel::{KernelParams, segment};
use deformseg::synth::{Animation, SynthConfig};

fn creature(frames: usize) -> Animation {
    Animation::new(&SynthConfig {
        seed: 5,
        frames: Some(frames),
        triangles: Some(300),
        ..SynthConfig::default()
    })
}

fn normalised(frames: usize) -> StrainMatrix {
    let params = Params::default().validate().unwrap();
    normalised_descriptors(&creature(frames), &Reference::Frame(0), &params, &Silent)
        .unwrap()
        .values
}

fn stages(c: &mut Criterion) {
    let values = normalised(2000);
    let mut group = c.benchmark_group("kernel 2000 frames");
    group.sample_size(10);
    group.throughput(Throughput::Elements(2000));
    group.bench_function("embedding (directions)", |b| {
        b.iter(|| Embedding::Directions.view(&values).frames())
    });
    let embedded = Embedding::Directions.view(&values).into_owned();
    group.bench_function("kernel matrix", |b| {
        b.iter(|| {
            let distances = frame_dissimilarity(&embedded);
            let h = median_distance(&distances);
            into_kernel(distances, KernelKind::Gaussian, h).size()
        })
    });
    let distances = frame_dissimilarity(&embedded);
    let h = median_distance(&distances);
    let kernel = into_kernel(distances, KernelKind::Gaussian, h);
    group.bench_function("partitions, K_max 200", |b| {
        b.iter(|| Partitions::compute(&kernel, 200, 2).max_segments())
    });
    // The same optimum for the shipped β, directly (what `segment` runs).
    group.bench_function("penalised partition, β 3", |b| {
        b.iter(|| penalised_partition(&kernel, 3.0, 2).len())
    });
    group.bench_function("auto method (from normalised)", |b| {
        b.iter(|| segment(&values, &KernelParams::default()).boundaries.len())
    });
    let sequence = creature(2000);
    let params = Params::default().validate().unwrap();
    group.bench_function("paper method (from frames)", |b| {
        b.iter(|| {
            analyse(&sequence, &Reference::Frame(0), &params)
                .unwrap()
                .boundaries()
                .len()
        })
    });
    group.finish();

    let long = normalised(20_000);
    let mut group = c.benchmark_group("kernel 20000 frames");
    group.sample_size(10);
    group.throughput(Throughput::Elements(20_000));
    group.bench_function("auto method, chunked", |b| {
        b.iter(|| segment(&long, &KernelParams::default()).boundaries.len())
    });
    group.finish();
}

criterion_group!(benches, stages);
criterion_main!(benches);
