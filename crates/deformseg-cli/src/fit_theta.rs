//! `deformseg fit-theta`: the θ1 that maximises the mean F1 over labelled sequences.

use std::path::PathBuf;

use anyhow::{Result, bail};
use deformseg::evaluation::fit_theta::{Labelled, fit_sequences};
use deformseg::evaluation::truth;

use crate::args::FitThetaArgs;
use crate::atomic_write::{check_output, refuse_standard_output, write_atomically};
use crate::progress::Bars;
use crate::segment::open_segmentable;
use crate::theta_plot;
use crate::usage::usage;

/// The truth file of each input: `--truth`'s, one per input in order, or when none is given
/// the truth.json beside each input ([`truth::beside`]), with a note naming them.
fn truth_files(args: &FitThetaArgs) -> Result<Vec<PathBuf>> {
    if !args.truth.is_empty() {
        if args.inputs.len() != args.truth.len() {
            bail!(
                "{} inputs but {} truth files: give one truth file per input, in the same order",
                args.inputs.len(),
                args.truth.len()
            );
        }
        return Ok(args.truth.clone());
    }
    let found: Vec<PathBuf> = args
        .inputs
        .iter()
        .map(|input| {
            truth::beside(std::slice::from_ref(input)).ok_or_else(|| {
                usage(format!(
                    "{}: no truth.json beside it: give --truth FILE for each input, in order",
                    input.display()
                ))
            })
        })
        .collect::<Result<_>>()?;
    let names: Vec<String> = found.iter().map(|p| p.display().to_string()).collect();
    eprintln!(
        "deformseg: note: the truths are {}, found beside the inputs (--truth names others)",
        names.join(", ")
    );
    Ok(found)
}

pub fn run(args: &FitThetaArgs) -> Result<()> {
    let truth_files = truth_files(args)?;
    let params = args.method.params().validate()?.dense();
    if let Some(path) = &args.plot {
        let truths: Vec<&std::path::Path> = truth_files.iter().map(|p| p.as_path()).collect();
        refuse_standard_output("--plot", path, "the fit's table is printed there")?;
        check_output(path, &truths)?;
    }
    let bars = Bars::new(!args.json);
    let mut inputs = Vec::new();
    let mut truths = Vec::new();
    for (input, truth_path) in args.inputs.iter().zip(&truth_files) {
        let truth = truth::open(truth_path)?;
        let input = open_segmentable(std::slice::from_ref(input), &args.reading)?;
        truth.check_frames(input.source().frame_count(), truth_path)?;
        inputs.push(input);
        truths.push(truth.boundaries);
    }
    let labelled: Vec<Labelled<'_>> = inputs
        .iter()
        .zip(&truths)
        .map(|(input, truth)| {
            let params = params.for_precision(input.double_precision);
            (input.source(), truth.as_slice(), params)
        })
        .collect();
    let result = fit_sequences(&labelled, args.tolerance, &bars)?;
    bars.finish();
    if let Some(path) = &args.plot {
        let title = format!(
            "best F1 {:.3} on ({:.3}, {:.3}]",
            result.f1, result.best.0, result.best.1
        );
        let picture = theta_plot::render(&result.curve, result.best, &title);
        let inputs: Vec<&std::path::Path> = args.truth.iter().map(|p| p.as_path()).collect();
        write_atomically(path, &picture.png()?, &inputs)?;
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&result)?);
        return Ok(());
    }
    println!(
        "best θ1: {} (use this value; the interval of best F1 is ({:.6}, {:.6}]), mean F1 {:.4} over {} sequence(s), ±{} frames",
        result.theta1,
        result.best.0,
        result.best.1,
        result.f1,
        labelled.len(),
        args.tolerance
    );
    println!(
        "\nmean F1 as a function of θ1:\n\n| θ1 from (excl.) | to (incl.) | mean F1 |\n|---:|---:|---:|"
    );
    for (low, high, f1) in &result.curve {
        println!("| {low:.6} | {high:.6} | {f1:.4} |");
    }
    Ok(())
}
