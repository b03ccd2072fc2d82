//! How the cost grows: frames 10³ → 10⁵ at 300 triangles, and triangles 10³ → 10⁵ at 100
//! frames, end to end on the synthetic creature (posed on demand, so memory holds strains
//! and matrices only). Each point is the median of several runs; one Markdown table is
//! printed. `cargo bench -p deformseg --bench scaling` (`-- --quick` for one run each).
//!
//! A custom harness, because a point at 10⁵ frames takes seconds and criterion's minimum of
//! ten samples per point would take minutes.

use std::time::{Duration, Instant};

use deformseg::params::Params;
use deformseg::pipeline::{Analysis, Reference, analyse};
use deformseg::synth::{Animation, SynthConfig};

fn median(mut values: Vec<Duration>) -> Duration {
    values.sort();
    values[values.len() / 2]
}

fn point(frames: usize, triangles: usize, runs: usize) -> (Analysis, Duration, Duration) {
    let animation = Animation::new(&SynthConfig {
        seed: 5,
        frames: Some(frames),
        triangles: Some(triangles),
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
}
