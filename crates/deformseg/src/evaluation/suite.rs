//! The evaluation suite: every method on labelled synthetic sequences and on the shared real
//! data, with the numbers that `docs/results.md` shows (`deformseg evaluate --suite`).

use std::path::Path;
use std::time::Instant;

use rayon::prelude::*;

use crate::error::Result;
use crate::evaluation::evaluate::{FeatureKind, RunOptions, run_method};
use crate::evaluation::fit_theta::{ThetaInterval, auto_theta1, fit, sweep};
use crate::evaluation::metrics::{Scores, score};
use crate::io::gltf::{self, GltfOptions};
use crate::io::mesh_files::MeshFiles;
use crate::params::ValidParams;
use crate::pipeline::{Reference, analyse};
use crate::progress::{Progress, Stage};
use crate::segmenter::baseline::BaselineOptions;
use crate::segmenter::baseline::Method;
use crate::sequence::FrameSource;
use crate::synth::{Animation, BodyPlan, SynthConfig};

/// One labelled synthetic sequence of the suite.
#[derive(Debug, Clone)]
pub struct Case {
    /// A short description (body, seed, transition, noise, frame rate).
    pub name: String,
    /// How to generate it.
    pub config: SynthConfig,
}

/// 21 sequences: three body plans × seven seeds, with transitions of 2, 4 or 8 frames, vertex
/// noise of 0 or 0.5 mm, and 30 or 60 fps.
pub fn cases() -> Vec<Case> {
    let bodies = [BodyPlan::Quadruped, BodyPlan::Biped, BodyPlan::Serpent];
    let mut out = Vec::new();
    for (b, body) in bodies.into_iter().enumerate() {
        for seed in 1..=7u64 {
            let transition = [2, 4, 8][(seed as usize + b) % 3];
            let noise = if seed % 2 == 0 { 0.0005 } else { 0.0 };
            let frame_rate = if seed % 3 == 0 { 60.0 } else { 30.0 };
            let config = SynthConfig {
                seed,
                body,
                transition_frames: transition,
                noise,
                frame_rate,
                sides: 10,
                rings_per_bone: 4,
                ..SynthConfig::default()
            };
            out.push(Case {
                name: format!(
                    "{body:?} seed {seed}, transition {transition}, noise {} mm, {frame_rate} fps",
                    noise * 1e3
                ),
                config,
            });
        }
    }
    out
}

/// One method's scores on one sequence.
#[derive(Debug, Clone)]
pub struct Row {
    /// The method.
    pub method: Method,
    /// Its scores.
    pub scores: Scores,
    /// Seconds.
    pub seconds: f64,
    /// The boundaries it found.
    pub boundaries: Vec<usize>,
}

/// horse-gallop's consistency for one method: its boundaries and the F1 (±1 frame) of the
/// second cycle's boundaries, shifted back by 24, against the first cycle's.
#[derive(Debug, Clone)]
pub struct Consistency {
    /// The method.
    pub method: Method,
    /// Its boundaries on the 48 frames.
    pub boundaries: Vec<usize>,
    /// 1 when the two cycles segment alike.
    pub f1: f64,
}

/// What one synthetic case gave.
struct CaseResult {
    name: String,
    frames: usize,
    rows: Vec<Row>,
    intervals: Vec<ThetaInterval>,
    truth: Vec<usize>,
}

/// Everything the suite measured.
#[derive(Debug, Clone)]
pub struct Report {
    /// Matching tolerance, frames.
    pub tolerance: usize,
    /// Per synthetic case: its name, frames, and every method's row.
    pub synthetic: Vec<(String, usize, Vec<Row>)>,
    /// θ1 learned over the synthetic cases: interval and mean F1.
    pub learned: ((f64, f64), f64),
    /// Mean F1 of the paper's method with θ1 = auto, 0.6, 0.8, and at the learned θ1 (the
    /// fit's one value to use, inside its best interval).
    pub theta_choices: Vec<(String, f64)>,
    /// horse-gallop: per method, how alike its two cycles segment.
    pub consistency: Option<Vec<Consistency>>,
    /// fox-baked against its motion-speed changes (frames 214 and 324, 0-based).
    pub fox: Option<Vec<Row>>,
    /// RobotExpressive's 14 animations back to back, against their first frames.
    pub robot: Option<(Vec<usize>, Vec<Row>)>,
    /// Seconds the whole suite took.
    pub seconds: f64,
}

/// Runs the suite. `shared` is `../shared/data` (its sequences are skipped when absent);
/// `progress` hears of each sequence done ([`Stage::Sequences`]).
pub fn run(
    params: &ValidParams,
    tolerance: usize,
    shared: &Path,
    progress: &dyn Progress,
) -> Result<Report> {
    let clock = Instant::now();
    let cases = cases();
    // The synthetic cases, then horse-gallop, fox-baked and RobotExpressive.
    progress.start(Stage::Sequences, cases.len() as u64 + 3);
    let dense = params.dense();
    let per_case: Vec<Result<CaseResult>> = cases
        .par_iter()
        .map(|case| {
            let animation = Animation::new(&case.config);
            let truth = animation.boundaries();
            let frames = animation.frame_count();
            let rows = score_methods(&animation, &dense, &truth, tolerance)?;
            let analysis = analyse(&animation, &Reference::Frame(0), &dense)?;
            let within = analysis.within_segment.expect("dense keeps D_s");
            let intervals = sweep(&within, dense.theta2() * frames as f64);
            progress.advance(1);
            Ok(CaseResult {
                name: case.name.clone(),
                frames,
                rows,
                intervals,
                truth,
            })
        })
        .collect();
    let per_case = per_case.into_iter().collect::<Result<Vec<_>>>()?;
    let labelled: Vec<(Vec<ThetaInterval>, Vec<usize>, usize)> = per_case
        .iter()
        .map(|c| (c.intervals.clone(), c.truth.clone(), c.frames))
        .collect();
    let learned = fit(&labelled, tolerance);
    let middle = learned.theta1;
    let mean_f1_at = |choose: &dyn Fn(&[ThetaInterval], usize) -> f64| {
        labelled
            .iter()
            .map(|(intervals, truth, frames)| {
                let theta = choose(intervals, *frames);
                let step = intervals.iter().find(|i| theta > i.low && theta <= i.high);
                step.map_or(0.0, |i| score(&i.boundaries, truth, *frames, tolerance).f1)
            })
            .sum::<f64>()
            / labelled.len() as f64
    };
    let theta_choices = vec![
        ("auto".to_owned(), mean_f1_at(&|i, f| auto_theta1(i, f))),
        ("0.6".to_owned(), mean_f1_at(&|_, _| 0.6)),
        ("0.8 (default)".to_owned(), mean_f1_at(&|_, _| 0.8)),
        (format!("learned, {middle:.4}"), mean_f1_at(&|_, _| middle)),
    ];
    let consistency = horse_consistency(shared, params, tolerance)?;
    progress.advance(1);
    let fox = fox_scores(shared, params, tolerance)?;
    progress.advance(1);
    let robot = robot_scores(shared, params, tolerance)?;
    progress.advance(1);
    Ok(Report {
        tolerance,
        synthetic: per_case
            .into_iter()
            .map(|c| (c.name, c.frames, c.rows))
            .collect(),
        learned: (learned.best, learned.f1),
        theta_choices,
        consistency,
        fox,
        robot,
        seconds: clock.elapsed().as_secs_f64(),
    })
}

/// Every method on one sequence, scored against `truth`.
fn score_methods(
    source: &dyn FrameSource,
    params: &ValidParams,
    truth: &[usize],
    tolerance: usize,
) -> Result<Vec<Row>> {
    Method::ALL
        .iter()
        .map(|&method| {
            let run = run_method(
                method,
                source,
                &Reference::Frame(0),
                &options(params, tolerance),
            )?;
            Ok(Row {
                method,
                scores: score(&run.boundaries, truth, source.frame_count(), tolerance),
                seconds: run.seconds,
                boundaries: run.boundaries,
            })
        })
        .collect()
}

fn horse_consistency(
    shared: &Path,
    params: &ValidParams,
    tolerance: usize,
) -> Result<Option<Vec<Consistency>>> {
    let folder = shared.join("horse-gallop");
    if !folder.is_dir() {
        return Ok(None);
    }
    let sequence = MeshFiles::open(&folder)?;
    let period = 24;
    let mut out = Vec::new();
    for method in Method::ALL {
        let run = run_method(
            method,
            &sequence,
            &Reference::Frame(0),
            &options(params, tolerance),
        )?;
        let first: Vec<usize> = run
            .boundaries
            .iter()
            .copied()
            .filter(|&b| b < period)
            .collect();
        let second: Vec<usize> = run
            .boundaries
            .iter()
            .filter(|&&b| b >= period)
            .map(|&b| b - period)
            .collect();
        let f1 = score(&with_zero(second), &with_zero(first), period, 1).f1;
        out.push(Consistency {
            method,
            boundaries: run.boundaries,
            f1,
        });
    }
    Ok(Some(out))
}

/// The suite runs every baseline with its defaults, on the normalised strains.
fn options(params: &ValidParams, tolerance: usize) -> RunOptions<'_> {
    RunOptions {
        params,
        features: FeatureKind::Strains,
        baselines: BaselineOptions::default(),
        kernel: crate::segmenter::kernel::KernelParams::for_descriptor(params.descriptor()),
        tolerance,
    }
}

fn with_zero(mut boundaries: Vec<usize>) -> Vec<usize> {
    if boundaries.first() != Some(&0) {
        boundaries.insert(0, 0);
    }
    boundaries
}

fn fox_scores(shared: &Path, params: &ValidParams, tolerance: usize) -> Result<Option<Vec<Row>>> {
    let folder = shared.join("fox-baked");
    if !folder.is_dir() {
        return Ok(None);
    }
    let sequence = MeshFiles::open(&folder)?;
    score_methods(&sequence, params, &[0, 214, 324], tolerance).map(Some)
}

/// RobotExpressive sampled at 30 fps, every animation in file order; the clips' first frames
/// are the truth.
fn robot_scores(
    shared: &Path,
    params: &ValidParams,
    tolerance: usize,
) -> Result<Option<(Vec<usize>, Vec<Row>)>> {
    let path = shared.join("gltf/RobotExpressive.glb");
    if !path.is_file() {
        return Ok(None);
    }
    let sequence = gltf::open(&path, &GltfOptions::default())?;
    let truth: Vec<usize> = sequence.clips().iter().map(|c| c.first).collect();
    let rows = score_methods(&sequence, params, &truth, tolerance)?;
    Ok(Some((truth, rows)))
}

impl Report {
    /// The Markdown of `docs/results.md`.
    pub fn to_markdown(&self) -> String {
        let mut out = String::from(
            "# Results\n\nWritten by `cargo run --release -p deformseg-cli -- evaluate --suite`; every number \
             below comes from that run. Boundaries match within ±",
        );
        out += &format!(
            "{} frames (one-to-one, frame 0 never counted); metrics are defined in \
             `crates/deformseg/src/evaluation/metrics.rs`. The paper's method runs at the command's θ1 and θ2; \
             the baselines with their defaults scaled to each sequence, on the same normalised strains.\n\n",
            self.tolerance
        );
        out += &self.method_table();
        out += &self.theta_section();
        out += &self.shared_section();
        out += &self.case_table();
        out += &format!("\nThe suite took {:.1} s.\n", self.seconds);
        out
    }

    fn method_table(&self) -> String {
        let mut out = format!(
            "## Synthetic suite: {} sequences\n\n| method | mean F1 | worst F1 | mean precision | mean recall | mean Hausdorff (frames) | mean Rand index | mean time |\n|---|---:|---:|---:|---:|---:|---:|---:|\n",
            self.synthetic.len()
        );
        for (m, method) in Method::ALL.iter().enumerate() {
            let rows: Vec<&Row> = self.synthetic.iter().map(|(_, _, r)| &r[m]).collect();
            let mean = |f: &dyn Fn(&Row) -> f64| {
                rows.iter().map(|r| f(r)).sum::<f64>() / rows.len() as f64
            };
            let worst = rows
                .iter()
                .map(|r| r.scores.f1)
                .fold(f64::INFINITY, f64::min);
            out += &format!(
                "| {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.1} | {:.3} | {:.3} s |\n",
                method.name(),
                mean(&|r| r.scores.f1),
                worst,
                mean(&|r| r.scores.precision),
                mean(&|r| r.scores.recall),
                mean(&|r| r.scores.hausdorff as f64),
                mean(&|r| r.scores.rand_index),
                mean(&|r| r.seconds)
            );
        }
        out
    }

    fn theta_section(&self) -> String {
        let ((low, high), f1) = self.learned;
        let mut out = format!(
            "\n## Choosing θ1\n\nLearned over all {} synthetic sequences (exact search over the values of D_s): \
             θ1 in ({low:.4}, {high:.4}], mean F1 {f1:.3}. Mean F1 of the paper's method by choice of θ1:\n\n\
             | θ1 | mean F1 |\n|---|---:|\n",
            self.synthetic.len()
        );
        for (name, value) in &self.theta_choices {
            out += &format!("| {name} | {value:.3} |\n");
        }
        out
    }

    fn shared_section(&self) -> String {
        let mut out = String::from("\n## Shared data\n\n");
        match &self.consistency {
            Some(rows) => {
                out += "horse-gallop (two identical 24-frame cycles): F1 (±1 frame) of the second cycle's \
                        boundaries, shifted back by 24, against the first cycle's; 1 means the two cycles \
                        segment alike.\n\n| method | boundaries | consistency F1 |\n|---|---|---:|\n";
                for row in rows {
                    out += &format!(
                        "| {} | {:?} | {:.3} |\n",
                        row.method.name(),
                        row.boundaries,
                        row.f1
                    );
                }
            }
            None => out += "horse-gallop: skipped (../shared/data/horse-gallop is absent).\n",
        }
        match &self.fox {
            Some(rows) => {
                out += "\nfox-baked (idle/survey, walk, run; the changes near frames 214 and 324 come from \
                        motion speed, not hand labels):\n\n| method | F1 | Hausdorff | Rand index | time |\n|---|---:|---:|---:|---:|\n";
                for r in rows {
                    out += &format!(
                        "| {} | {:.3} | {} | {:.3} | {:.3} s |\n",
                        r.method.name(),
                        r.scores.f1,
                        r.scores.hausdorff,
                        r.scores.rand_index,
                        r.seconds
                    );
                }
            }
            None => out += "\nfox-baked: skipped (../shared/data/fox-baked is absent).\n",
        }
        match &self.robot {
            Some((truth, rows)) => {
                out += &format!(
                    "\nRobotExpressive.glb, its 14 animations sampled at 30 fps one after another; the truth is \
                     each animation's first frame {truth:?} (glTF clips, not hand labels; many of the robot's \
                     parts are rigid, so strain sees little of their motion):\n\n\
                     | method | boundaries | F1 | Hausdorff | Rand index | time |\n|---|---|---:|---:|---:|---:|\n"
                );
                for r in rows {
                    out += &format!(
                        "| {} | {:?} | {:.3} | {} | {:.3} | {:.3} s |\n",
                        r.method.name(),
                        r.boundaries,
                        r.scores.f1,
                        r.scores.hausdorff,
                        r.scores.rand_index,
                        r.seconds
                    );
                }
            }
            None => out += "\nRobotExpressive: skipped (../shared/data/gltf is absent).\n",
        }
        out
    }

    fn case_table(&self) -> String {
        let mut out = String::from("\n## F1 per sequence\n\n| sequence | frames |");
        for method in Method::ALL {
            out += &format!(" {} |", method.name());
        }
        out += "\n|---|---:|";
        out += &"---:|".repeat(Method::ALL.len());
        out += "\n";
        for (name, frames, rows) in &self.synthetic {
            out += &format!("| {name} | {frames} |");
            for r in rows {
                out += &format!(" {:.3} |", r.scores.f1);
            }
            out += "\n";
        }
        out
    }
}
