//! Every stage of the method, separately and end to end, on synthetic sequences of exactly
//! the dimensions of the paper's Table 1, and on `../shared/data/horse-gallop` when present.
//!
//! `cargo bench -p deformseg --bench stages` (add a filter such as `Face2` to run one size).

use std::path::PathBuf;

use criterion::{BatchSize, BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use deformseg::descriptor::Descriptor;
use deformseg::descriptor::normalise::{gaussian_normalise, population_std};
use deformseg::dissimilarity::frame::FrameVectors;
use deformseg::dissimilarity::within_segment::{
    within_segment_dissimilarity, within_segment_in_place,
};
use deformseg::io::mesh_files::MeshFiles;
use deformseg::io::obj;
use deformseg::params::{MatrixPath, Params, ValidParams};
use deformseg::pipeline::{Reference, analyse, measure_strains};
use deformseg::segmenter::paper::algorithm1::temporal_segmentation;
use deformseg::segmenter::paper::merge::merge_short_segments;
use deformseg::sequence::{FrameSource, Sequence};
use deformseg::synth::{SynthConfig, creature};
use rayon::prelude::*;

/// (name, triangles, frames) of the paper's Table 1.
const TABLE_1: [(&str, usize, usize); 6] = [
    ("Michael", 29_999, 55),
    ("Gorilla", 29_999, 55),
    ("Camel", 43_778, 51),
    ("Horse", 16_843, 51),
    ("Face1", 286, 1_097),
    ("Face2", 269, 1_472),
];

fn synthetic(triangles: usize, frames: usize) -> Sequence {
    creature(&SynthConfig {
        seed: 11,
        frames: Some(frames),
        triangles: Some(triangles),
        ..SynthConfig::default()
    })
    .sequence
}

fn horse_gallop() -> Option<MeshFiles> {
    let folder =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/horse-gallop");
    MeshFiles::open(&folder).ok()
}

fn dense_params() -> ValidParams {
    Params {
        matrices: MatrixPath::Dense,
        ..Params::default()
    }
    .validate()
    .unwrap()
}

/// Each frame of `sequence` as OBJ text, to time parsing on the same dimensions.
fn as_obj_text(sequence: &dyn FrameSource) -> Vec<Vec<u8>> {
    (0..sequence.frame_count())
        .map(|i| {
            let mut bytes = Vec::new();
            obj::write(&mut bytes, &sequence.frame(i).unwrap(), sequence.topology()).unwrap();
            bytes
        })
        .collect()
}

fn stages_of(c: &mut Criterion, name: &str, sequence: &dyn FrameSource) {
    let params = dense_params();
    let reference = Reference::Frame(0);
    let label = format!(
        "{name} {}x{}",
        sequence.topology().triangle_count(),
        sequence.frame_count()
    );
    let mut group = c.benchmark_group("stages");
    group.sample_size(10);
    group.warm_up_time(std::time::Duration::from_secs(1));
    group.measurement_time(std::time::Duration::from_secs(3));

    let texts = as_obj_text(sequence);
    let bytes: usize = texts.iter().map(Vec::len).sum();
    group.throughput(Throughput::Bytes(bytes as u64));
    group.bench_function(BenchmarkId::new("1 OBJ parsing (parallel)", &label), |b| {
        b.iter(|| {
            texts
                .par_iter()
                .map(|t| obj::parse(t, "frame.obj".as_ref()).unwrap().positions.len())
                .sum::<usize>()
        })
    });
    group.throughput(Throughput::Elements(sequence.frame_count() as u64));
    group.bench_function(BenchmarkId::new("2 strain", &label), |b| {
        b.iter(|| measure_strains(sequence, &reference, &params).unwrap())
    });
    // The rotation descriptor of the same frames (beyond the paper; `--descriptor rotation`,
    // and half of strain+rotation, which the automatic method uses on deforming meshes).
    let rotation = params.with_descriptor(Descriptor::Rotation);
    group.bench_function(BenchmarkId::new("2 rotation descriptor", &label), |b| {
        b.iter(|| measure_strains(sequence, &reference, &rotation).unwrap())
    });
    let (strains, _) = measure_strains(sequence, &reference, &params).unwrap();
    group.bench_function(BenchmarkId::new("3 normalisation (eq. 1)", &label), |b| {
        b.iter(|| {
            let mut normalised = strains.clone();
            let sigma = population_std(normalised.as_slice());
            gaussian_normalise(normalised.as_mut_slice(), sigma);
            FrameVectors::new(normalised)
        })
    });
    let mut normalised = strains.clone();
    gaussian_normalise(
        normalised.as_mut_slice(),
        population_std(strains.as_slice()),
    );
    let vectors = FrameVectors::new(normalised);
    group.bench_function(BenchmarkId::new("4 D_f (eq. 2)", &label), |b| {
        b.iter(|| vectors.dense())
    });
    let frame = vectors.dense();
    group.bench_function(BenchmarkId::new("5 D_s (eq. 3)", &label), |b| {
        b.iter(|| within_segment_dissimilarity(&frame))
    });
    // What the pipeline runs when D_f is not kept: D_s over D_f's storage (a fresh copy of
    // D_f each run, made outside the timing).
    group.bench_function(BenchmarkId::new("5 D_s (eq. 3) in place", &label), |b| {
        b.iter_batched(
            || frame.clone(),
            within_segment_in_place,
            BatchSize::LargeInput,
        )
    });
    let within = within_segment_dissimilarity(&frame);
    let rho = params.theta1() * within.max();
    let frames = sequence.frame_count() as f64;
    group.bench_function(BenchmarkId::new("6 Algorithm 1 and merge", &label), |b| {
        b.iter(|| {
            let segments = temporal_segmentation(&within, rho);
            merge_short_segments(segments, &within, params.theta2() * frames)
        })
    });
    group.bench_function(BenchmarkId::new("7 end to end", &label), |b| {
        b.iter(|| analyse(sequence, &reference, &params).unwrap())
    });
    group.finish();
}

fn table_1(c: &mut Criterion) {
    for (name, triangles, frames) in TABLE_1 {
        let sequence = synthetic(triangles, frames);
        stages_of(c, name, &sequence);
    }
    match horse_gallop() {
        Some(sequence) => {
            stages_of(c, "horse-gallop", &sequence);
            let params = dense_params();
            let mut group = c.benchmark_group("stages");
            group.sample_size(10);
            group.bench_function("8 end to end from OBJ files/horse-gallop", |b| {
                b.iter(|| {
                    let folder = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
                        .join("../../../shared/data/horse-gallop");
                    let sequence = MeshFiles::open(&folder).unwrap();
                    analyse(&sequence, &Reference::Frame(0), &params).unwrap()
                })
            });
            group.finish();
        }
        None => println!("skipped horse-gallop: ../shared/data/horse-gallop is absent"),
    }
}

criterion_group!(benches, table_1);
criterion_main!(benches);
