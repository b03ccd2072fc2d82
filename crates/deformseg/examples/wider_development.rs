//! The automatic method, as shipped, on the development side's wider set
//! ([`deformseg::evaluation::corpus::wider_development`]): 60 creatures over every
//! transition length and frame rate, 32 faces over four grids, four vertex noises and two
//! frame rates, RobotExpressive in 20 more clip orders, crossfaded and back to back (at
//! 30 fps, ten of them at 60 too), and Fox crossfaded in 20 more orders. Mean F1 at ±3
//! frames per family and frame rate, for the characters per character, for the faces per
//! vertex noise and for the creatures per transition length: what a choice made on the
//! development split can be checked on before the validation split is run.
//!
//! `cargo run --release -p deformseg --example wider_development [SHARED_DATA]`
//! (`../shared/data` by default; without it, the robot's and Fox's sequences are left out,
//! and the output says so).

use std::path::{Path, PathBuf};

use deformseg::evaluation::corpus::{Entry, Family, Generator, wider_development};
use deformseg::evaluation::metrics::score;
use deformseg::io::gltf::GltfOptions;
use deformseg::params::{Params, ValidParams};
use deformseg::pipeline::Reference;
use deformseg::progress::Silent;
use deformseg::segmenter::{auto, kernel::KernelParams};
use deformseg::synth::SynthConfig;
use deformseg::synth::face::FaceConfig;
use rayon::prelude::*;

/// One sequence's score, its frame rate, the shared file of a crossfaded character, and the
/// creature's or the face's settings when it is one.
struct Scored {
    family: Family,
    fps: f64,
    character: Option<&'static str>,
    creature: Option<SynthConfig>,
    face: Option<FaceConfig>,
    f1: f64,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let shared = std::env::args()
        .nth(1)
        .map_or_else(|| PathBuf::from("../shared/data"), PathBuf::from);
    let params = Params::default().validate()?;
    let entries = wider_development();
    let scored: Vec<Option<Scored>> = entries
        .par_iter()
        .map(|entry| scored(entry, &shared, &params))
        .collect::<deformseg::Result<_>>()?;
    let skipped = scored.iter().filter(|s| s.is_none()).count();
    if skipped > 0 {
        println!(
            "{skipped} sequences skipped: {} not found",
            shared.display()
        );
    }
    let scored: Vec<Scored> = scored.into_iter().flatten().collect();
    for family in Family::ALL {
        report(family.name(), scored.iter().filter(|s| s.family == family));
        for rate in [24.0, 30.0, 60.0, 120.0] {
            let at = |s: &&Scored| s.family == family && s.fps == rate;
            report(
                &format!("  {} at {rate} fps", family.name()),
                scored.iter().filter(at),
            );
        }
    }
    for (file, name) in [
        ("gltf/RobotExpressive.glb", "RobotExpressive"),
        ("gltf/Fox.glb", "Fox"),
    ] {
        let of = |s: &&Scored| s.family == Family::Characters && s.character == Some(file);
        report(&format!("characters, {name}"), scored.iter().filter(of));
    }
    for noise in [0.0, 0.0001, 0.0002, 0.0004] {
        let of = |s: &&Scored| s.face.is_some_and(|c| c.noise == noise);
        report(
            &format!("faces, vertex noise {} mm", noise * 1e3),
            scored.iter().filter(of),
        );
    }
    for frames in [1, 4, 8, 15, 30] {
        let of = |s: &&Scored| s.creature.is_some_and(|c| c.transition_frames == frames);
        report(
            &format!("creatures, transition {frames}"),
            scored.iter().filter(of),
        );
    }
    Ok(())
}

/// F1 at ±3 frames of the shipped automatic method on `entry`; `None` when it needs the
/// shared data and that is absent.
fn scored(entry: &Entry, shared: &Path, params: &ValidParams) -> deformseg::Result<Option<Scored>> {
    let Some(opened) = entry.open(shared)? else {
        return Ok(None);
    };
    let source = opened.source.as_ref();
    let run = auto::segment(
        source,
        &Reference::Frame(0),
        params,
        &KernelParams::default(),
        &Silent,
    )?;
    let f1 = score(
        &run.found.boundaries,
        &opened.truth,
        source.frame_count(),
        3,
    )
    .f1;
    let (fps, character, creature, face) = match &entry.generator {
        Generator::Creature(config) => (config.frame_rate, None, Some(*config), None),
        Generator::Crossfade(file, config, _) => (config.fps, Some(*file), None, None),
        Generator::Face(config) => (config.frame_rate, None, None, Some(*config)),
        Generator::Clips(_) => (GltfOptions::default().fps, None, None, None),
    };
    Ok(Some(Scored {
        family: entry.family,
        fps,
        character,
        creature,
        face,
        f1,
    }))
}

/// A line: the mean F1 of `scores` and how many there are (nothing when there are none).
fn report<'a>(label: &str, scores: impl Iterator<Item = &'a Scored>) {
    let f1: Vec<f64> = scores.map(|s| s.f1).collect();
    if !f1.is_empty() {
        let mean = f1.iter().sum::<f64>() / f1.len() as f64;
        println!("{label}: {mean:.3} ({} sequences)", f1.len());
    }
}
