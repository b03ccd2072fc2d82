//! `deformseg demo`: the synthetic creature, segmented and compared with its truth.

use std::path::Path;

use anyhow::{Context, Result, bail};
use deformseg::io::obj;
use deformseg::metrics::{nearest_within, unmatched};
use deformseg::params::Params;
use deformseg::pipeline::{Reference, analyse};
use deformseg::synth::{self, SynthConfig, Synthetic};

use crate::args::DemoArgs;
use crate::table::format_table;

/// How far (in frames) a found boundary may be from a true one.
pub const TOLERANCE: usize = 3;

pub fn run(args: &DemoArgs) -> Result<()> {
    let params = Params {
        theta1: args.theta1,
        ..Params::default()
    }
    .validate()?;
    let creature = synth::creature(&SynthConfig {
        seed: args.seed,
        ..SynthConfig::default()
    });
    if let Some(dir) = &args.out {
        write_creature(dir, &creature)?;
    }
    let analysis = analyse(&creature.sequence, &Reference::Frame(0), &params)?;
    let found = analysis.boundaries();
    println!(
        "synthetic creature, seed {}: {} frames, {} triangles, {} actions",
        args.seed,
        analysis.frames(),
        analysis.triangles(),
        creature.actions.len()
    );
    println!(
        "θ1 = {}, θ2 = {}, max D_s = {:.4}, ρ = {:.4}\n",
        params.theta1(),
        params.theta2(),
        analysis.max_dissimilarity,
        analysis.rho
    );
    let matches = nearest_within(&creature.boundaries, &found, TOLERANCE);
    let rows: Vec<Vec<String>> = creature
        .actions
        .iter()
        .zip(&matches)
        .map(|(action, found)| {
            let (first, offset) = match found {
                Some(f) => (
                    f.to_string(),
                    format!("{:+}", *f as i64 - action.start as i64),
                ),
                None => ("-".to_owned(), "missed".to_owned()),
            };
            vec![
                action.label.clone(),
                format!("{}–{}", action.start, action.end),
                first,
                offset,
            ]
        })
        .collect();
    print!(
        "{}",
        format_table(
            &["true action", "true frames", "found start", "offset"],
            &rows
        )
    );
    let segments: Vec<String> = analysis
        .segments
        .iter()
        .map(|s| format!("{}–{}", s.start, s.end))
        .collect();
    println!("\nfound segments: {}", segments.join(", "));
    let missed = matches.iter().filter(|m| m.is_none()).count();
    let extra = unmatched(&found, &creature.boundaries, TOLERANCE);
    if missed == 0 {
        println!(
            "all {} true boundaries found within ±{TOLERANCE} frames",
            creature.boundaries.len()
        );
    } else {
        println!(
            "{missed} of {} true boundaries missed (not within ±{TOLERANCE} frames)",
            creature.boundaries.len()
        );
    }
    if extra.is_empty() {
        println!("no extra boundaries");
    } else {
        println!("extra boundaries: {extra:?}");
    }
    if let Some(dir) = &args.out {
        println!(
            "\nwrote {} frames and truth.json to {}; segment them with:\n  deformseg segment {} --theta1 {}",
            analysis.frames(),
            dir.display(),
            dir.display(),
            params.theta1()
        );
    }
    Ok(())
}

/// Frames as `creature-0001.obj`…, and `truth.json` with the boundaries and labelled segments.
fn write_creature(dir: &Path, creature: &Synthetic) -> Result<()> {
    if dir.exists() {
        let mut entries = std::fs::read_dir(dir).with_context(|| format!("{}", dir.display()))?;
        if entries.next().is_some() {
            bail!(
                "{}: the folder is not empty; give a new or empty one",
                dir.display()
            );
        }
    }
    std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create", dir.display()))?;
    let topology = deformseg::sequence::FrameSource::topology(&creature.sequence);
    for (index, frame) in creature.sequence.frames().iter().enumerate() {
        let path = dir.join(format!("creature-{:04}.obj", index + 1));
        let file = std::fs::File::create(&path)
            .with_context(|| format!("{}: cannot create", path.display()))?;
        obj::write(std::io::BufWriter::new(file), frame, topology)
            .with_context(|| format!("{}: cannot write", path.display()))?;
    }
    let truth = serde_json::json!({
        "boundaries": creature.boundaries,
        "segments": creature.actions,
    });
    let path = dir.join("truth.json");
    std::fs::write(&path, serde_json::to_string_pretty(&truth)? + "\n")
        .with_context(|| format!("{}: cannot write", path.display()))?;
    Ok(())
}
