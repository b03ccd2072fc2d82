//! Each stage of the paper's method on a Face2-size sequence (1,472 frames × 269 triangles,
//! the dense path), timed in one process the way the CLI runs it: every run allocates its
//! matrices afresh, so the kernel's page faults are counted, which criterion's loop (which
//! reuses freed memory) hides.
//!
//! `cargo run --release -p deformseg --example stage_times [STAGE] [RUNS]`, STAGE one of
//! `strain`, `normalise`, `frame`, `within`, `all` (default: every stage in turn), RUNS
//! 100 by default. Prints the median and the fastest run per stage, in milliseconds, and for
//! `all` the median of each stage time that `analyse` records.
//! BENCHMARKS.md quotes its output; run it under `perf record` to see where the time goes.

use std::hint::black_box;
use std::time::Instant;

use deformseg::descriptor::normalise::{gaussian_normalise, population_std};
use deformseg::dissimilarity::frame::FrameVectors;
use deformseg::dissimilarity::within_segment::within_segment_dissimilarity;
use deformseg::params::{MatrixPath, Params};
use deformseg::pipeline::{Reference, analyse, measure_strains};
use deformseg::synth::{SynthConfig, creature};

const STAGES: [&str; 5] = ["strain", "normalise", "frame", "within", "all"];

fn main() -> deformseg::Result<()> {
    let mut args = std::env::args().skip(1);
    let chosen = args.next().filter(|s| s != "every");
    let runs: usize = args
        .next()
        .and_then(|r| r.parse().ok())
        .unwrap_or(100)
        .max(1);
    let sequence = creature(&SynthConfig {
        seed: 11,
        frames: Some(1_472),
        triangles: Some(269),
        ..SynthConfig::default()
    })
    .sequence;
    let params = Params {
        matrices: MatrixPath::Dense,
        ..Params::default()
    }
    .validate()?;
    let reference = Reference::Frame(0);
    let (strains, _) = measure_strains(&sequence, &reference, &params)?;
    let normalise = || {
        let mut normalised = strains.clone();
        let sigma = population_std(strains.as_slice());
        gaussian_normalise(normalised.as_mut_slice(), sigma);
        FrameVectors::new(normalised)
    };
    let vectors = normalise();
    let frame = vectors.dense();
    for stage in STAGES {
        if chosen.as_deref().is_some_and(|c| c != stage) {
            continue;
        }
        let mut times = Vec::with_capacity(runs);
        let mut inside: Vec<[f64; 5]> = Vec::new();
        for _ in 0..runs {
            let clock = Instant::now();
            match stage {
                "strain" => drop(black_box(measure_strains(&sequence, &reference, &params)?)),
                "normalise" => drop(black_box(normalise())),
                "frame" => drop(black_box(vectors.dense())),
                "within" => drop(black_box(within_segment_dissimilarity(&frame))),
                _ => {
                    let timings = black_box(analyse(&sequence, &reference, &params)?).timings;
                    inside.push(
                        [
                            timings.strain,
                            timings.normalise,
                            timings.frame_dissimilarity,
                            timings.within_segment,
                            timings.segmentation,
                        ]
                        .map(|time| time.as_secs_f64() * 1e3),
                    );
                }
            }
            times.push(clock.elapsed().as_secs_f64() * 1e3);
        }
        times.sort_by(f64::total_cmp);
        println!(
            "{stage:>9}: median {:.2} ms, fastest {:.2} ms ({runs} runs)",
            times[runs / 2],
            times[0]
        );
        print_inside(&inside);
    }
    Ok(())
}

/// The medians of the stage times `analyse` itself records ([`deformseg::pipeline::Timings`]),
/// for the end-to-end runs: what each stage costs inside the pipeline, allocations included.
fn print_inside(inside: &[[f64; 5]]) {
    if inside.is_empty() {
        return;
    }
    let names = ["strain", "eq. (1)", "D_f", "D_s", "Algorithm 1 and merge"];
    let medians: Vec<String> = (0..names.len())
        .map(|stage| {
            let mut times: Vec<f64> = inside.iter().map(|run| run[stage]).collect();
            times.sort_by(f64::total_cmp);
            format!("{} {:.2}", names[stage], times[times.len() / 2])
        })
        .collect();
    println!(
        "           inside analyse, medians (ms): {}",
        medians.join(", ")
    );
}
