//! How the cost grows: frames 10³ → 10⁵ at 300 triangles, and triangles 10³ → 10⁵ at 100
//! frames, end to end on the synthetic creature (posed on demand, so memory holds strains
//! and matrices only). Each point is the median of several runs; one Markdown table is
//! printed. `cargo bench -p deformseg --bench scaling` (`-- --quick` for one run each).
//!
//! A custom harness, because a point at 10⁵ frames takes seconds and criterion's minimum of
//! ten samples per point would take minutes.

use std::time::{Duration, Instant};

use deformseg::descriptor::normalise::{gaussian_normalise, population_std};
use deformseg::descriptor::strain::StrainMatrix;
use deformseg::dissimilarity::frame::FrameVectors;
use deformseg::params::Params;
use deformseg::pipeline::{Analysis, Reference, analyse, measure_strains};
use deformseg::synth::{Animation, SynthConfig};

fn median(mut values: Vec<Duration>) -> Duration {
    values.sort();
    values[values.len() / 2]
}

fn point(frames: usize, triangles: usize, runs: usize) -> (Analysis, Duration, Duration) {
    held_point(frames, triangles, 0, runs)
}

/// [`point`] with the first action's last pose held for `hold` frames: a long segment.
fn held_point(
    frames: usize,
    triangles: usize,
    hold: usize,
    runs: usize,
) -> (Analysis, Duration, Duration) {
    let animation = Animation::new(&SynthConfig {
        seed: 5,
        frames: Some(frames),
        triangles: Some(triangles),
        hold_frames: hold,
        ..SynthConfig::default()
    });
    // θ2 · M below the shortest action, as a user of such long sequences would set it.
    let params = Params {
        theta1: 0.6,
        theta2: 4.0 / frames as f64,
        ..Params::default()
    }
    .validate()
    .unwrap();
    let mut totals = Vec::new();
    let mut frame_stage = Vec::new();
    let mut last = None;
    for _ in 0..runs {
        let clock = Instant::now();
        let analysis = analyse(&animation, &Reference::Frame(0), &params).unwrap();
        totals.push(clock.elapsed());
        frame_stage.push(analysis.timings.frame_dissimilarity);
        last = Some(analysis);
    }
    (last.unwrap(), median(totals), median(frame_stage))
}

/// Normalised, centred frame vectors of the creature.
fn creature_vectors(frames: usize, triangles: usize) -> FrameVectors {
    let animation = Animation::new(&SynthConfig {
        seed: 5,
        frames: Some(frames),
        triangles: Some(triangles),
        ..SynthConfig::default()
    });
    let params = Params::default().validate().unwrap();
    let (mut strains, _) = measure_strains(&animation, &Reference::Frame(0), &params).unwrap();
    let sigma = population_std(strains.as_slice());
    gaussian_normalise(strains.as_mut_slice(), sigma);
    FrameVectors::new(strains)
}

/// A slow random drift (a deterministic walk), where consecutive frames are close and the
/// sequence spreads far: the case triangle-inequality pruning is made for.
fn drift_vectors(frames: usize, triangles: usize) -> FrameVectors {
    let mut values = vec![0.0f32; frames * triangles];
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    for p in 1..frames {
        for t in 0..triangles {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let step = (state >> 11) as f64 / (1u64 << 53) as f64 - 0.49;
            values[p * triangles + t] = values[(p - 1) * triangles + t] + (0.01 * step) as f32;
        }
    }
    FrameVectors::new(StrainMatrix::from_frame_major(frames, triangles, values))
}

/// 10⁵ frames whose longest segment is long: a hold of half the frames, and of all but 100.
/// The banded path keeps one D_s per frame whatever the segment lengths.
fn long_segments(runs: usize) {
    println!(
        "\n| 100000 × 300 with a hold of | segments | longest | end to end (median) | D_f stage | band stage | band values |"
    );
    println!("|---:|---:|---:|---:|---:|---:|---:|");
    for hold in [0, 50_000, 99_900] {
        let (analysis, total, frame_stage) = held_point(100_000, 300, hold, runs);
        let longest = analysis.segments.iter().map(|s| s.len()).max().unwrap_or(0);
        println!(
            "| {hold} | {} | {longest} | {:.3} s | {:.3} s | {:.3} s | {} |",
            analysis.segments.len(),
            total.as_secs_f64(),
            frame_stage.as_secs_f64(),
            analysis.timings.within_segment.as_secs_f64(),
            analysis
                .band_values
                .map_or("-".to_owned(), |v| v.to_string())
        );
    }
}

fn time_median(runs: usize, mut f: impl FnMut() -> f64) -> (f64, Duration) {
    let mut times = Vec::new();
    let mut value = 0.0;
    for _ in 0..runs {
        let clock = Instant::now();
        value = f();
        times.push(clock.elapsed());
    }
    (value, median(times))
}

fn max_by_tiles_or_pruning(runs: usize) {
    println!(
        "\n| max D_f over all pairs, 30000 × 300 | all tiles | pruned by the triangle inequality | chosen by the pipeline |"
    );
    println!("|---|---:|---:|---:|");
    for (name, vectors) in [
        ("synthetic creature", creature_vectors(30_000, 300)),
        ("slow random drift", drift_vectors(30_000, 300)),
    ] {
        let (all, all_time) = time_median(runs, || vectors.max_dissimilarity_all_tiles());
        let (pruned, pruned_time) = time_median(runs, || vectors.max_dissimilarity_pruned());
        let (chosen, chosen_time) = time_median(runs, || vectors.max_dissimilarity());
        assert_eq!(all, pruned, "{name}: the two maxima differ");
        assert_eq!(all, chosen, "{name}: the two maxima differ");
        println!(
            "| {name} | {:.3} s | {:.3} s | {:.3} s |",
            all_time.as_secs_f64(),
            pruned_time.as_secs_f64(),
            chosen_time.as_secs_f64()
        );
    }
}

/// One 256 × 256 × 300 tile GEMM in f64 on one thread, as the pipeline runs it: the
/// practical peak of one core, against which the D_f stage's GFLOP/s compare.
fn single_core_gemm(runs: usize) {
    use faer::linalg::matmul::matmul;
    use faer::{Accum, MatMut, MatRef, Par};
    let (tile, depth) = (256, 300);
    let a: Vec<f64> = (0..tile * depth).map(|i| (i % 97) as f64 / 97.0).collect();
    let b: Vec<f64> = (0..tile * depth).map(|i| (i % 89) as f64 / 89.0).collect();
    let mut c = vec![0.0; tile * tile];
    let repeats = 200;
    let (_, time) = time_median(runs, || {
        for _ in 0..repeats {
            matmul(
                MatMut::from_column_major_slice_mut(&mut c, tile, tile),
                Accum::Replace,
                MatRef::from_column_major_slice(&a, depth, tile).transpose(),
                MatRef::from_column_major_slice(&b, depth, tile),
                1.0,
                Par::Seq,
            );
        }
        c[0]
    });
    let flops = 2.0 * (tile * tile * depth) as f64 * repeats as f64;
    println!(
        "\none {tile} × {tile} × {depth} f64 tile GEMM on one thread: {:.0} GFLOP/s",
        flops / time.as_secs_f64() / 1e9
    );
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    println!(
        "| frames | triangles | path | segments | end to end (median) | D_f stage | D_f GFLOP/s | band values |"
    );
    println!("|---:|---:|---|---:|---:|---:|---:|---:|");
    let series = [
        (1_000, 300),
        (3_000, 300),
        (10_000, 300),
        (30_000, 300),
        (100_000, 300),
        (100, 1_000),
        (100, 10_000),
        (100, 100_000),
    ];
    for (frames, triangles) in series {
        let runs = if quick || frames >= 30_000 { 1 } else { 5 };
        let (analysis, total, frame_stage) = point(frames, triangles, runs);
        // All pairs: M² / 2 dot products of N values, 2 flops each (the dense path's GEMM
        // does the M/256 diagonal tiles in full, ignored here).
        let flops = (frames as f64).powi(2) / 2.0 * triangles as f64 * 2.0;
        println!(
            "| {frames} | {triangles} | {:?} | {} | {:.3} s | {:.3} s | {:.0} | {} |",
            analysis.path,
            analysis.segments.len(),
            total.as_secs_f64(),
            frame_stage.as_secs_f64(),
            flops / frame_stage.as_secs_f64() / 1e9,
            analysis
                .band_values
                .map_or("-".to_owned(), |v| v.to_string())
        );
    }
    long_segments(if quick { 1 } else { 3 });
    max_by_tiles_or_pruning(if quick { 1 } else { 3 });
    single_core_gemm(if quick { 1 } else { 5 });
}
