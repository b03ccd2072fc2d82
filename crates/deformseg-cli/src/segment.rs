//! `deformseg segment`.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use deformseg::baseline::Method;
use deformseg::evaluate::{RunOptions, run_method};
use deformseg::fit_theta::analyse_with_auto_theta1;
use deformseg::io::input::Input;
use deformseg::pipeline::{Analysis, Reference, analyse_reporting};
use deformseg::summary::Summary;

use deformseg::sequence::FrameSource;

use crate::args::{ReadingArgs, SegmentArgs, Theta1Arg};
use crate::atomic_write::write_atomically;
use crate::progress::{Bars, Observed};
use crate::table::{describe_timings, format_table};
use crate::{heatmap, npz, report};

pub fn run(args: &SegmentArgs) -> Result<()> {
    let params = deformseg::params::Params {
        // The raw strains are held only for the outputs that show them.
        keep_strains: args.strains || args.report.is_some(),
        ..args.method.params()
    }
    .validate()?;
    let bars = Bars::new(!args.json);
    let mut input = open_input(&args.input.inputs, &args.input.reading)?;
    let method = Method::from(args.method_choice);
    if method != Method::Paper {
        // The baselines read frames without reporting; the paper's pipeline reports itself.
        input = Observed::wrap_input(input, "reading frames", &bars);
    }
    let params = params.for_precision(input.double_precision);
    let sequence = input.source();
    let reference = parse_reference(args.reference.as_deref(), &input)?;
    let (summary, timings, analysis) = if method == Method::Paper {
        let (analysis, params) = match args.method.theta1 {
            Theta1Arg::Auto => {
                let (analysis, theta1) =
                    analyse_with_auto_theta1(sequence, &reference, &params, &bars)?;
                (analysis, params.dense().with_theta1(theta1)?)
            }
            Theta1Arg::Value(_) => (
                analyse_reporting(sequence, &reference, &params, &bars)?,
                params,
            ),
        };
        bars.finish();
        let summary = Summary::new(&analysis, sequence, &reference, &params);
        (summary, Some(analysis.timings), Some(analysis))
    } else {
        let options = RunOptions {
            params: &params,
            features: args.features.into(),
            baselines: args.baselines.options(),
            tolerance: crate::demo::TOLERANCE,
        };
        let run = run_method(method, sequence, &reference, &options)?;
        let summary = Summary::from_boundaries(method, &run.boundaries, sequence, 0);
        (summary, None, None)
    };
    let summary = summary.with_clips(input.clips.clone());
    let inputs: Vec<&Path> = input_paths(&input, &reference);
    if args.heatmap.is_some() || args.matrices.is_some() || args.report.is_some() {
        let Some(analysis) = &analysis else {
            bail!(
                "--heatmap, --matrices and --report draw the paper's matrices: use --method paper"
            );
        };
        write_pictures(args, sequence, analysis, &summary, &inputs)?;
    }
    let json = summary.to_json();
    if let Some(path) = &args.output {
        write_atomically(path, format!("{json}\n").as_bytes(), &inputs)?;
    }
    if args.json {
        println!("{json}");
    } else {
        for notice in input.notices.iter().chain(&summary.notices) {
            eprintln!("deformseg: note: {notice}");
        }
        print!("{}", describe(&summary, &args.input.inputs));
        if let Some(timings) = timings {
            println!("{}", describe_timings(&timings));
        }
    }
    Ok(())
}

/// Every file the run reads, which no output may overwrite.
pub fn input_paths<'a>(input: &'a Input, reference: &'a Reference) -> Vec<&'a Path> {
    let mut inputs: Vec<&Path> = input.files.iter().map(PathBuf::as_path).collect();
    if let Reference::Mesh { name, .. } = reference {
        inputs.push(Path::new(name));
    }
    inputs
}

/// The heatmap PNG, the matrices' .npz and the HTML report, as asked.
fn write_pictures(
    args: &SegmentArgs,
    sequence: &dyn FrameSource,
    analysis: &Analysis,
    summary: &Summary,
    inputs: &[&Path],
) -> Result<()> {
    let (Some(frame), Some(within)) = (&analysis.frame_dissimilarity, &analysis.within_segment)
    else {
        bail!("the heatmaps, matrices and report need the dense matrices: add --compute dense");
    };
    let name = input_name(&args.input.inputs);
    if let Some(path) = &args.heatmap {
        let picture = heatmap::render(&heatmap::Heatmap {
            title: heatmap_title(&name, summary, analysis),
            frame_dissimilarity: frame,
            within_segment: within,
            segments: &analysis.segments,
            rho: analysis.rho,
        });
        write_atomically(path, &picture.png()?, inputs)?;
    }
    if let Some(path) = &args.matrices {
        let m = analysis.frames();
        let mut arrays = vec![
            npz::Array {
                name: "frame_dissimilarity",
                shape: vec![m, m],
                values: npz::Values::F64(frame.as_slice()),
            },
            npz::Array {
                name: "within_segment",
                shape: vec![m, m],
                values: npz::Values::F64(within.as_slice()),
            },
        ];
        if args.strains {
            arrays.push(npz::Array {
                name: "strains",
                shape: vec![m, analysis.triangles()],
                values: npz::Values::F32(
                    analysis
                        .strains
                        .as_ref()
                        .context("the analysis keeps strains when --strains is given")?
                        .as_slice(),
                ),
            });
        }
        write_atomically(path, &npz::npz(&arrays)?, inputs)?;
    }
    if let Some(path) = &args.report {
        let html = report::render(&report::ReportInput {
            name: &name,
            sequence,
            analysis,
            summary,
            heatmap_title: heatmap_title(&name, summary, analysis),
            max_bytes: (args.report_max_mb * 1e6) as usize,
        })?;
        write_atomically(path, html.as_bytes(), inputs)?;
    }
    Ok(())
}

fn input_name(inputs: &[PathBuf]) -> String {
    match inputs {
        [single] => single.file_name().map_or_else(
            || single.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        ),
        many => format!("{} files", many.len()),
    }
}

fn heatmap_title(name: &str, summary: &Summary, analysis: &Analysis) -> String {
    let theta1 = summary.parameters.as_ref().map_or(0.0, |p| p.theta1);
    format!(
        "{name}: theta1 = {theta1}, rho = {:.3}, {} segments",
        analysis.rho,
        analysis.segments.len()
    )
}

/// Opens any input the library reads.
pub fn open_input(inputs: &[PathBuf], reading: &ReadingArgs) -> Result<Input> {
    Ok(deformseg::io::input::open(inputs, &reading.options())?)
}

/// `N` is a frame index; anything else is the path of a rest mesh.
pub fn parse_reference(text: Option<&str>, sequence: &Input) -> Result<Reference> {
    let Some(text) = text else {
        return Ok(Reference::Frame(0));
    };
    if let Ok(index) = text.parse::<usize>() {
        return Ok(Reference::Frame(index));
    }
    let positions = sequence
        .load_reference(Path::new(text))
        .with_context(|| format!("--reference {text}"))?;
    Ok(Reference::Mesh {
        name: text.to_owned(),
        positions,
    })
}

fn describe(summary: &Summary, inputs: &[PathBuf]) -> String {
    let name = match inputs {
        [single] => single.display().to_string(),
        many => format!("{} files", many.len()),
    };
    let mut out = format!(
        "{name}: {} frames, {} triangles ({} degenerate), method {}\n",
        summary.frames,
        summary.triangles,
        summary.degenerate_triangles,
        summary.method.name()
    );
    if let Some(p) = &summary.parameters {
        out += &format!(
            "θ1 = {}, θ2 = {}, δ = {:.6}, max D_s = {:.6}, ρ = {:.6}\n",
            p.theta1, p.theta2, p.sigma, p.max_dissimilarity, p.rho
        );
    }
    out += "\n";
    let rows: Vec<Vec<String>> = summary
        .segments
        .iter()
        .enumerate()
        .map(|(i, s)| {
            vec![
                (i + 1).to_string(),
                s.start.to_string(),
                s.end.to_string(),
                s.frames.to_string(),
                s.first_file.clone().unwrap_or_default(),
            ]
        })
        .collect();
    out += &format_table(&["segment", "first", "last", "frames", "first file"], &rows);
    out += &format!(
        "\n{} segments (frames are 0-based, last inclusive)\n",
        rows.len()
    );
    out
}
