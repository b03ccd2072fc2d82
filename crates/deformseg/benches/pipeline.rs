//! Every stage of the method on a synthetic sequence of the paper's Face2 size (1,500 frames
//! × ~300 triangles; the authors' Matlab took 1128.9 s for 1,472 × 269), and end to end.

use criterion::{Criterion, criterion_group, criterion_main};
use deformseg::dissimilarity::frame_dissimilarity;
use deformseg::normalise::{gaussian_normalise, population_std};
use deformseg::params::Params;
use deformseg::pipeline::{Reference, analyse};
use deformseg::segment::temporal_segmentation;
use deformseg::sequence::{FrameSource, Sequence};
use deformseg::synth::{SynthConfig, creature};
use deformseg::within_segment::within_segment_dissimilarity;

/// A creature of 312 triangles performing enough actions for `frames` frames, cut to length.
fn face_sized(frames: usize) -> Sequence {
    let synthetic = creature(&SynthConfig {
        seed: 7,
        actions: frames / 24 + 1,
        sides: 4,
        rings_per_bone: 2,
        ..SynthConfig::default()
    });
    let sequence = synthetic.sequence;
    Sequence::new(
        sequence.topology().clone(),
        sequence.frames()[..frames].to_vec(),
    )
    .unwrap()
}

fn stages(c: &mut Criterion) {
    let sequence = face_sized(1500);
    let params = Params::default().validate().unwrap();
    let reference = Reference::Frame(0);
    let analysis = analyse(&sequence, &reference, &params).unwrap();
    let label = format!("{}x{}", analysis.frames(), analysis.triangles());

    let mut group = c.benchmark_group(format!("face2-sized {label}"));
    group.sample_size(20);
    group.bench_function("end to end (after loading)", |b| {
        b.iter(|| analyse(&sequence, &reference, &params).unwrap())
    });
    group.bench_function("normalise (eq. 1)", |b| {
        b.iter(|| {
            let mut strains = analysis.strains.clone();
            let sigma = population_std(strains.as_slice());
            gaussian_normalise(strains.as_mut_slice(), sigma);
            strains
        })
    });
    let mut normalised = analysis.strains.clone();
    gaussian_normalise(normalised.as_mut_slice(), analysis.sigma);
    group.bench_function("frame dissimilarity (eq. 2, Gram)", |b| {
        b.iter(|| frame_dissimilarity(&normalised))
    });
    group.bench_function("within-segment dissimilarity (eq. 3)", |b| {
        b.iter(|| within_segment_dissimilarity(&analysis.frame_dissimilarity))
    });
    group.bench_function("algorithm 1", |b| {
        b.iter(|| temporal_segmentation(&analysis.within_segment, analysis.rho))
    });
    group.finish();
}

criterion_group!(benches, stages);
criterion_main!(benches);
