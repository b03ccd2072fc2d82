//! `deformseg demo`: the synthetic creature, segmented and compared with its truth.

use std::path::Path;

use anyhow::{Context, Result, bail};
use deformseg::io::obj;
use deformseg::metrics::{nearest_within, unmatched};
use deformseg::params::{MatrixPath, Params};
use deformseg::pipeline::{Analysis, Reference, analyse};
use deformseg::synth::{self, ActionSpan, Animation, SynthConfig, Synthetic};

use crate::args::DemoArgs;
use crate::table::{describe_timings, format_table};

/// How far (in frames) a found boundary may be from a true one.
pub const TOLERANCE: usize = 3;
/// Rows of the comparison table shown for long scripts.
const MAX_ROWS: usize = 40;

pub fn run(args: &DemoArgs) -> Result<()> {
    let params = Params {
        theta1: args.theta1,
        theta2: args.theta2,
        ..args.compute.params()
    }
    .validate()?;
    let config = SynthConfig {
        seed: args.seed,
        frames: args.frames,
        triangles: args.triangles,
        body: args.body.into(),
        noise: args.noise,
        ..SynthConfig::default()
    };
    // Posed on demand, unless the frames are wanted on disk anyway.
    let animation = Animation::new(&config);
    let analysis = match &args.out {
        Some(dir) => {
            let creature = synth::creature(&config);
            write_creature(dir, &creature)?;
            analyse(&creature.sequence, &Reference::Frame(0), &params)?
        }
        None => analyse(&animation, &Reference::Frame(0), &params)?,
    };
    let actions = animation.actions();
    println!(
        "synthetic creature, seed {}: {} frames, {} triangles, {} actions ({} matrices)",
        args.seed,
        analysis.frames(),
        analysis.triangles(),
        actions.len(),
        if analysis.path == MatrixPath::Banded {
            "banded"
        } else {
            "dense"
        }
    );
    println!(
        "θ1 = {}, θ2 = {}, max D_s = {:.4}, ρ = {:.4}\n",
        params.theta1(),
        params.theta2(),
        analysis.max_dissimilarity,
        analysis.rho
    );
    print_comparison(&actions, &animation.boundaries(), &analysis);
    println!("{}", describe_timings(&analysis.timings));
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

/// Each true action beside the boundary found for it, the found segments, and the verdict.
fn print_comparison(actions: &[ActionSpan], truth: &[usize], analysis: &Analysis) {
    let found = analysis.boundaries();
    let matches = nearest_within(truth, &found, TOLERANCE);
    let rows: Vec<Vec<String>> = actions
        .iter()
        .zip(&matches)
        .take(MAX_ROWS)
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
    let header = ["true action", "true frames", "found start", "offset"];
    print!("{}", format_table(&header, &rows));
    if actions.len() > MAX_ROWS {
        println!("… {} more actions", actions.len() - MAX_ROWS);
    }
    let shown: Vec<String> = analysis
        .segments
        .iter()
        .take(MAX_ROWS)
        .map(|s| format!("{}–{}", s.start, s.end))
        .collect();
    let more = analysis.segments.len().saturating_sub(MAX_ROWS);
    let ellipsis = if more > 0 {
        format!(", … {more} more")
    } else {
        String::new()
    };
    println!("\nfound segments: {}{ellipsis}", shown.join(", "));
    let missed = matches.iter().filter(|m| m.is_none()).count();
    if missed == 0 {
        println!(
            "all {} true boundaries found within ±{TOLERANCE} frames",
            truth.len()
        );
    } else {
        println!(
            "{missed} of {} true boundaries missed (not within ±{TOLERANCE} frames)",
            truth.len()
        );
    }
    let extra = unmatched(&found, truth, TOLERANCE);
    if extra.is_empty() {
        println!("no extra boundaries");
    } else {
        let listed = &extra[..extra.len().min(MAX_ROWS)];
        println!("{} extra boundaries: {listed:?}", extra.len());
    }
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
