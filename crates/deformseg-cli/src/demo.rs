//! `deformseg demo`: the synthetic creature, segmented and compared with its truth.

use std::io::Write;
use std::path::Path;

use anyhow::{Context, Result, bail};
use deformseg::evaluation::metrics::{nearest_within, unmatched};
use deformseg::io::mesh_file::MeshFormat;
use deformseg::io::mesh_files::write_folder;
use deformseg::io::{mdd, npz, obj, pc2};
use deformseg::params::{MatrixPath, Params};
use deformseg::pipeline::{Analysis, Reference, analyse_reporting};
use deformseg::sequence::FrameSource;
use deformseg::synth::{ActionSpan, Animation, SynthConfig};

use crate::args::{DemoArgs, OutFormat};
use crate::progress::Bars;
use crate::table::{describe_timings, format_table};
use crate::usage::usage;

/// How far (in frames) a found boundary may be from a true one.
pub const TOLERANCE: usize = 3;
/// Rows of the comparison table shown for long scripts.
const MAX_ROWS: usize = 40;

pub fn run(args: &DemoArgs) -> Result<()> {
    refuse_impossible_creature(args)?;
    let params = Params {
        theta1: args.theta1,
        theta2: args.theta2,
        keep_strains: false,
        ..args.compute.params()
    }
    .validate()?;
    let config = SynthConfig {
        seed: args.seed,
        frames: args.frames,
        triangles: args.triangles,
        body: args.body.into(),
        noise: args.noise,
        hold_frames: args.hold,
        ..SynthConfig::default()
    };
    // Posed on demand, for writing as for segmenting: no frame is held longer than needed.
    let animation = Animation::new(&config);
    if let Some(dir) = &args.out {
        write_creature(dir, &animation, args.out_format, config.frame_rate)?;
    }
    let bars = Bars::new(true);
    let analysis = analyse_reporting(&animation, &Reference::Frame(0), &params, &bars)?;
    bars.finish();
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
        let input = match args.out_format {
            OutFormat::Obj | OutFormat::Ply | OutFormat::Off | OutFormat::Stl => {
                dir.display().to_string()
            }
            OutFormat::Pc2 | OutFormat::Mdd => {
                let cache = dir.join(format!("creature.{}", args.out_format.extension()));
                let topology = dir.join("topology.obj");
                format!("{} --topology {}", cache.display(), topology.display())
            }
            OutFormat::Npz => dir.join("creature.npz").display().to_string(),
        };
        println!(
            "\nwrote {} frames and truth.json to {}; segment them with:\n  deformseg segment {input} --theta1 {theta1}\nor score every method against the truth with:\n  deformseg evaluate {input} --theta1 {theta1}",
            analysis.frames(),
            dir.display(),
            theta1 = params.theta1()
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

/// The frames (`creature-0001.obj`… for a folder format; `creature.pc2`, `.mdd` or `.npz`
/// with `topology.obj` for the caches), and `truth.json` with the boundaries and labelled
/// segments.
fn write_creature(
    dir: &Path,
    animation: &Animation,
    format: OutFormat,
    frame_rate: f64,
) -> Result<()> {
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
    let file = |name: &str| -> Result<std::io::BufWriter<std::fs::File>> {
        let path = dir.join(name);
        let file = std::fs::File::create(&path)
            .with_context(|| format!("{}: cannot create", path.display()))?;
        Ok(std::io::BufWriter::with_capacity(1 << 20, file))
    };
    let cache_topology = || -> Result<()> {
        let first = animation.frame(0)?;
        obj::write(file("topology.obj")?, &first, animation.topology())
            .context("topology.obj: cannot write")
    };
    match format {
        OutFormat::Obj | OutFormat::Ply | OutFormat::Off | OutFormat::Stl => {
            let mesh = match format {
                OutFormat::Ply => MeshFormat::Ply,
                OutFormat::Off => MeshFormat::Off,
                OutFormat::Stl => MeshFormat::Stl,
                _ => MeshFormat::Obj,
            };
            write_folder(animation, dir, "creature", mesh, true)?;
        }
        OutFormat::Pc2 => {
            let mut writer = file("creature.pc2")?;
            pc2::write(&mut writer, animation, 0.0)?;
            writer.flush().context("creature.pc2: cannot write")?;
            cache_topology()?;
        }
        OutFormat::Mdd => {
            let mut writer = file("creature.mdd")?;
            mdd::write(&mut writer, animation, frame_rate)?;
            writer.flush().context("creature.mdd: cannot write")?;
            cache_topology()?;
        }
        OutFormat::Npz => {
            let path = dir.join("creature.npz");
            let file = std::fs::File::create(&path)
                .with_context(|| format!("{}: cannot create", path.display()))?;
            npz::write(std::io::BufWriter::new(file), animation, true)?;
        }
    }
    let truth = serde_json::json!({
        "boundaries": animation.boundaries(),
        "segments": animation.actions(),
    });
    let path = dir.join("truth.json");
    std::fs::write(&path, serde_json::to_string_pretty(&truth)? + "\n")
        .with_context(|| format!("{}: cannot write", path.display()))?;
    Ok(())
}

/// Refuses, as usage errors, a creature the generator cannot make as asked: it made 2 frames
/// for `--frames 0`, 102 for `--frames 50 --hold 100`, a mesh of no triangles for
/// `--triangles 0` (which then failed as "<input>: the mesh has no triangles"), and took
/// `--noise nan`.
fn refuse_impossible_creature(args: &DemoArgs) -> Result<()> {
    let problem = if args.frames.is_some_and(|frames| frames < 2) {
        Some("--frames must be at least 2: a deforming mesh needs two frames to compare".to_owned())
    } else if let Some(frames) = args.frames.filter(|&frames| args.hold + 2 > frames) {
        Some(format!(
            "--hold {} leaves fewer than 2 of --frames {frames} for the actions: hold at most {}",
            args.hold,
            frames - 2
        ))
    } else if args.triangles == Some(0) {
        Some("--triangles must be at least 1".to_owned())
    } else if !(args.noise.is_finite() && args.noise >= 0.0) {
        Some(format!(
            "--noise must be a finite number of metres, 0 or more, not {}",
            args.noise
        ))
    } else {
        None
    };
    match problem {
        Some(message) => Err(usage(message)),
        None => Ok(()),
    }
}
