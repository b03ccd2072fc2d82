//! `deformseg evaluate`: every method on one labelled sequence, or the whole suite.

use anyhow::{Result, bail};
use deformseg::evaluation::evaluate::{Evaluation, RunOptions, evaluate};
use deformseg::evaluation::{study, suite, truth};
use deformseg::segmenter::baseline::Method;

use crate::args::EvaluateArgs;
use crate::atomic_write::{check_output, refuse_standard_output, write_atomically};
use crate::progress::Bars;
use crate::segment::{open_segmentable, parse_reference};
use crate::usage::usage;

pub fn run(args: &EvaluateArgs) -> Result<()> {
    if matches!(args.method.theta1, Some(crate::args::Theta1Arg::Auto)) {
        return Err(usage(
            "evaluate runs the paper's method at one θ1: give a value (`segment --theta1 auto` \
             chooses one per sequence)",
        ));
    }
    let params = args.method.params().validate()?;
    args.baselines.options().validate()?;
    if args.suite && !args.inputs.is_empty() {
        return Err(usage(format!(
            "--suite runs the built-in suite and reads no input: leave out {}",
            args.inputs[0].display()
        )));
    }
    if args.suite {
        refuse_standard_output(
            "--results",
            &args.results,
            "the results are printed on standard output too",
        )?;
        check_output(&args.results, &[])?;
        let shared = std::path::Path::new("../shared/data");
        let bars = Bars::new(!args.json);
        let report = suite::run(&params, args.tolerance, shared, &bars)?;
        let study = study::run(shared, args.tolerance, &bars)?;
        bars.finish();
        let markdown = format!("{}\n{}", report.to_markdown(), study.to_markdown());
        write_atomically(&args.results, markdown.as_bytes(), &[])?;
        print!("{markdown}");
        eprintln!("wrote {}", args.results.display());
        return Ok(());
    }
    let input = open_segmentable(&args.inputs, &args.reading)?;
    let beside = args
        .truth
        .is_none()
        .then(|| truth::beside(&args.inputs))
        .flatten();
    if let Some(path) = &beside {
        eprintln!(
            "deformseg: note: the truth is {}, found beside the input (--truth names another)",
            path.display()
        );
    }
    let truth = match args.truth.as_ref().or(beside.as_ref()) {
        Some(path) => {
            let truth = truth::open(path)?;
            truth.check_frames(input.source().frame_count(), path)?;
            truth.boundaries
        }
        None if input.clips.len() > 1 => input.clips.iter().map(|c| c.first).collect(),
        None => bail!(
            "--truth is needed (or --suite, a truth.json beside the input, or a glTF input with \
             several animations)"
        ),
    };
    let reference = parse_reference(None, &input)?;
    let sequence = input.source();
    let methods: Vec<Method> = args.methods.iter().map(|&m| m.into()).collect();
    let options = RunOptions {
        params: &params,
        features: args.features.into(),
        baselines: args.baselines.options(),
        kernel: args.method.kernel(&params),
        tolerance: args.tolerance,
    };
    let bars = Bars::new(!args.json);
    let results = evaluate(&methods, sequence, &reference, &options, &truth, &bars)?;
    bars.finish();
    for notice in input.notices.iter().chain(&method_notices(&results)) {
        eprintln!("deformseg: note: {notice}");
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&results)?);
    } else {
        if methods.contains(&Method::Paper) {
            println!(
                "the paper's method at θ1 = {}, θ2 = {}",
                params.theta1(),
                params.theta2()
            );
        }
        print!("{}", markdown_table(&results, &truth, args.tolerance));
    }
    Ok(())
}

/// Each notice of the methods' runs once, after the methods that gave it, in the order of
/// the first that did (`paper, pca: no deformation: …`): the methods that read the same
/// descriptors say the same.
fn method_notices(results: &[Evaluation]) -> Vec<String> {
    let mut grouped: Vec<(Vec<&str>, &str)> = Vec::new();
    for evaluation in results {
        let method = evaluation.run.method.name();
        for notice in &evaluation.run.notices {
            match grouped.iter_mut().find(|(_, text)| text == notice) {
                Some((methods, _)) => methods.push(method),
                None => grouped.push((vec![method], notice)),
            }
        }
    }
    grouped
        .into_iter()
        .map(|(methods, notice)| format!("{}: {notice}", methods.join(", ")))
        .collect()
}

/// One row per method: its boundaries, every metric and its time.
pub fn markdown_table(results: &[Evaluation], truth: &[usize], tolerance: usize) -> String {
    let mut out = format!("truth: {truth:?}; matches within ±{tolerance} frames\n\n");
    out += "| method | boundaries | precision | recall | F1 | missed | extra | Hausdorff | Rand index | time |\n";
    out += "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for e in results {
        let s = &e.scores;
        out += &format!(
            "| {} | {:?} | {:.3} | {:.3} | {:.3} | {} | {} | {} | {:.3} | {:.3} s |\n",
            e.run.method.name(),
            e.run.boundaries,
            s.precision,
            s.recall,
            s.f1,
            s.missed,
            s.extra,
            s.hausdorff,
            s.rand_index,
            e.run.seconds
        );
    }
    out
}
