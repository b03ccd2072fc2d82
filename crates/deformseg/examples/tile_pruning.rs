//! How many tiles the triangle-inequality bounds let the banded path skip, per family of
//! sequence: `cargo run --release -p deformseg --example tile_pruning [FRAMES]`.
//!
//! For each family it prints the tiles of the all-pairs maximum of D_f (for ρ) that were
//! computed, the principal patterns of its low-rank bounds (0: not used), and the band's tiles: computed, decided by their bounds, and zero (identical
//! frames). BENCHMARKS.md quotes its output.

use std::time::Instant;

use deformseg::descriptor::normalise::{gaussian_normalise, population_std};
use deformseg::dissimilarity::band::Band;
use deformseg::dissimilarity::frame::FrameVectors;
use deformseg::params::Params;
use deformseg::pipeline::{Reference, measure_strains};
use deformseg::progress::Silent;
use deformseg::sequence::FrameSource;
use deformseg::synth::face::{Face, FaceConfig};
use deformseg::synth::{Animation, SynthConfig};

fn main() -> deformseg::Result<()> {
    let frames: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(20_000);
    let base = SynthConfig {
        frames: Some(frames),
        triangles: Some(300),
        ..SynthConfig::default()
    };
    let families = [
        ("creature, actions of 24–40 frames", base),
        (
            "creature, actions of 600–1200 frames",
            SynthConfig {
                min_action_frames: 600,
                max_action_frames: 1200,
                transition_frames: 30,
                ..base
            },
        ),
        (
            "creature with a hold of half its frames",
            SynthConfig {
                hold_frames: frames / 2,
                ..base
            },
        ),
        (
            "creature with a hold of all but 100 frames",
            SynthConfig {
                hold_frames: frames - 100,
                ..base
            },
        ),
    ];
    println!(
        "| family ({frames} × 300, θ1 0.6) | max D_f: tiles computed / all | low-rank patterns | band: computed, decided, zero | time |"
    );
    println!("|---|---:|---:|---:|---:|");
    let params = Params::default().validate()?;
    let face = |noise: f64| FaceConfig {
        frames,
        resolution: 13,
        noise,
        ..FaceConfig::default()
    };
    let sources: Vec<(&str, Box<dyn FrameSource + Sync>)> = families
        .into_iter()
        .map(|(name, config)| {
            (
                name,
                Box::new(Animation::new(&config)) as Box<dyn FrameSource + Sync>,
            )
        })
        .chain([
            (
                "face-like ramps (288 triangles)",
                Box::new(Face::new(&face(0.0))) as Box<dyn FrameSource + Sync>,
            ),
            (
                "face-like ramps, 0.2 mm vertex noise (288 triangles)",
                Box::new(Face::new(&face(0.0002))),
            ),
        ])
        .collect();
    for (name, source) in sources {
        let (mut strains, _) = measure_strains(source.as_ref(), &Reference::Frame(0), &params)?;
        let sigma = population_std(strains.as_slice());
        gaussian_normalise(strains.as_mut_slice(), sigma);
        let vectors = FrameVectors::new(strains);
        let clock = Instant::now();
        let search = vectors.max_dissimilarity_search(&Silent);
        let band = Band::new(&vectors, 0.6 * search.value);
        println!(
            "| {name} | {} / {} | {} | {}, {}, {} | {:.2} s |",
            search.computed,
            search.tiles,
            search.patterns,
            band.tiles.computed,
            band.tiles.decided,
            band.tiles.zero,
            clock.elapsed().as_secs_f64()
        );
    }
    Ok(())
}
