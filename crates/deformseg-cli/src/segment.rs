//! `deformseg segment`.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use deformseg::io::gltf::Clip;
use deformseg::io::input::{Format, Input};
use deformseg::io::summary::Summary;
use deformseg::pipeline::{Analysis, Reference, check_dense_memory};
use deformseg::segmenter::baseline::Method;
use deformseg::segmenter::run::{matrices_for_auto, segment};

use deformseg::sequence::FrameSource;

use crate::args::{ComputeArg, ReadingArgs, SegmentArgs, Theta1Arg};
use crate::atomic_write::{check_output, is_standard_output, write_atomically};
use crate::progress::{Bars, Observed};
use crate::table::{describe_timings, format_table};
use crate::usage::usage;
use crate::{heatmap, npz, report};

pub fn run(args: &SegmentArgs) -> Result<()> {
    let method = args.segmenter.method();
    check_options(args, method)?;
    let params = deformseg::params::Params {
        // The raw strains are held only for the outputs that show them.
        keep_strains: args.strains || args.report.is_some(),
        ..args.method.params()
    }
    .validate()?;
    let bars = Bars::new(!args.json);
    let mut input = open_segmentable(&args.input.inputs, &args.input.reading)?;
    let params = params.for_precision(input.double_precision);
    let reference = parse_reference(args.reference.as_deref(), &input)?;
    // Every output, and the memory the options need, are checked before any frame is read.
    let inputs: Vec<PathBuf> = input_paths(&input, &reference)
        .into_iter()
        .map(Path::to_path_buf)
        .collect();
    let input_refs: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
    for path in outputs(args) {
        check_output(path, &input_refs)?;
    }
    check_standard_output(args)?;
    // The pictures and the auto θ1 need the dense matrices; the library checks that they fit
    // the budget before it reads a frame.
    let needs_dense = pictures_asked(args) || matches!(args.method.theta1, Some(Theta1Arg::Auto));
    let params = if pictures_asked(args) && method == Method::Paper {
        params.dense_with_frame_dissimilarity()
    } else if needs_dense && method == Method::Paper {
        params.dense()
    } else {
        params
    };
    if !matches!(method, Method::Paper | Method::Auto) {
        // The baselines read frames without reporting; the pipeline reports itself.
        input = Observed::wrap_input(input, "reading frames", &bars);
    }
    let sequence = input.source();
    if pictures_asked(args) && method == Method::Auto {
        // The automatic method's pictures are the paper's matrices of its descriptors,
        // computed after it: refused now, not after it has run, when they would not fit.
        check_dense_memory(
            sequence.frame_count(),
            &params,
            "--heatmap, --matrices and --report with --method auto draw them: leave those \
             out, or give a larger --memory-budget",
        )?;
    }
    let request = args.segmenter.request(&args.method, &params);
    // Every error of the analysis names the input (a strain that overflows, say, names only
    // its frame and triangle).
    let segmenting = || format!("segmenting {}", input_name(&args.input.inputs));
    let started = std::time::Instant::now();
    let segmentation = segment(sequence, &reference, &request, &bars).with_context(segmenting)?;
    // The whole method, for those that report no stages of their own (auto, the baselines).
    let method_time = started.elapsed();
    bars.finish();
    let (summary, analysis) = (segmentation.summary, segmentation.analysis);
    let timings = analysis.as_ref().map(|analysis| analysis.timings);
    let summary = summary.with_clips(input.clips.clone());
    let inputs = input_refs;
    if pictures_asked(args) {
        let analysis = match analysis {
            Some(analysis) => analysis,
            None => matrices_for_auto(sequence, &reference, &params, &summary, &bars)
                .with_context(segmenting)?,
        };
        let whole = timings.is_none().then_some(method_time);
        write_pictures(args, sequence, &analysis, &summary, &inputs, whole)?;
    }
    let json = summary.to_json();
    if let Some(path) = &args.output {
        write_atomically(path, format!("{json}\n").as_bytes(), &inputs)?;
    }
    if args.json {
        println!("{json}");
        return Ok(());
    }
    for notice in input.notices.iter().chain(&summary.notices) {
        eprintln!("deformseg: note: {notice}");
    }
    // An output sent to standard output (`-`) holds it alone, for a pipe: no table beside it.
    if !outputs(args).any(|path| is_standard_output(path)) {
        print!("{}", describe(&summary, &args.input.inputs));
        match timings {
            Some(timings) => println!("{}", describe_timings(&timings)),
            None => println!(
                "time: {:.1} ms, the whole method (reading and measuring the frames included)",
                method_time.as_secs_f64() * 1e3
            ),
        }
    }
    Ok(())
}

/// Options that cannot work together, or values out of range, refused before anything is
/// read (usage errors, exit status 2).
fn check_options(args: &SegmentArgs, method: Method) -> Result<()> {
    args.segmenter.baselines.options().validate()?;
    if pictures_asked(args) && !matches!(method, Method::Paper | Method::Auto) {
        return Err(usage(format!(
            "--heatmap, --matrices and --report draw the paper's matrices; --method {} has none: use --method paper or auto",
            method.name()
        )));
    }
    if pictures_asked(args) && args.method.compute.compute == ComputeArg::Banded {
        return Err(usage(
            "--heatmap, --matrices and --report draw the dense matrices: leave out --compute banded",
        ));
    }
    args.segmenter.refuse_unused_theta1(&args.method)?;
    args.segmenter.refuse_unused_auto_penalty()?;
    args.segmenter.refuse_unused_baseline_options()?;
    if !(args.report_max_mb.is_finite() && args.report_max_mb > 0.0) {
        return Err(usage(format!(
            "--report-max-mb {} must be a positive number of megabytes",
            args.report_max_mb
        )));
    }
    if args.strains && args.matrices.is_none() {
        return Err(usage(
            "--strains adds the strains to --matrices OUT.npz: give --matrices too",
        ));
    }
    Ok(())
}

/// Refuses, as usage errors, outputs to standard output (`-`) that cannot share it (two of
/// them, or one with --json's document) or that would write a picture, an archive or a page
/// of megabytes to a terminal.
fn check_standard_output(args: &SegmentArgs) -> Result<()> {
    let to_standard_output: Vec<&str> = named_outputs(args)
        .into_iter()
        .filter(|(_, path)| path.is_some_and(|path| is_standard_output(path)))
        .map(|(option, _)| option)
        .collect();
    match to_standard_output.as_slice() {
        [] => Ok(()),
        [one] if args.json => Err(usage(format!(
            "{one} - and --json both write to standard output: give {one} a file"
        ))),
        [one] if *one != "--output" && std::io::stdout().is_terminal() => Err(usage(format!(
            "{one} - would write {} to the terminal: redirect it (> FILE) or name a file",
            match *one {
                "--heatmap" => "a PNG picture",
                "--matrices" => "an NPZ archive",
                _ => "an HTML page",
            }
        ))),
        [_] => Ok(()),
        many => Err(usage(format!(
            "{} all write to standard output (-): give all but one of them a file",
            many.join(", ")
        ))),
    }
}

/// Whether any option draws or saves the dense matrices.
fn pictures_asked(args: &SegmentArgs) -> bool {
    args.heatmap.is_some() || args.matrices.is_some() || args.report.is_some()
}

/// Every file the command writes.
fn outputs(args: &SegmentArgs) -> impl Iterator<Item = &PathBuf> {
    named_outputs(args).into_iter().filter_map(|(_, path)| path)
}

/// Each output option by its flag, with its path when given.
fn named_outputs(args: &SegmentArgs) -> [(&'static str, Option<&PathBuf>); 4] {
    [
        ("--output", args.output.as_ref()),
        ("--heatmap", args.heatmap.as_ref()),
        ("--matrices", args.matrices.as_ref()),
        ("--report", args.report.as_ref()),
    ]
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
    method_time: Option<std::time::Duration>,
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
            rho: summary.parameters.as_ref().map(|p| p.rho),
        });
        write_atomically(path, &picture.png()?, inputs)?;
    }
    if let Some(path) = &args.matrices {
        let m = analysis.frames();
        // The analysis keeps upper triangles; the file holds the full symmetric matrices.
        let (frame, within) = (frame.to_square(), within.to_square());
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
            let strains = analysis
                .strains
                .as_ref()
                .context("the analysis keeps strains when --strains is given")?;
            arrays.push(npz::Array {
                name: "strains",
                // N values per triangle of each kind: strain, then the rotation vector's three.
                shape: vec![m, strains.triangles()],
                values: npz::Values::F32(strains.as_slice()),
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
            method_time,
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
    let segments = counted(analysis.segments.len(), "segment", "segments");
    match (&summary.parameters, &summary.auto) {
        (Some(p), _) => format!("{name}: θ₁ = {}, ρ = {:.3}, {segments}", p.theta1, p.rho),
        (None, Some(auto)) => format!(
            "{name}: automatic method on {}, {segments}",
            auto.descriptor.name()
        ),
        (None, None) => format!("{name}: {segments}"),
    }
}

/// Opens an input to segment: like [`open_input`], and a point cache or vertex array without
/// `--topology` (which has no triangles to measure) is refused naming the file and the flag.
pub fn open_segmentable(inputs: &[PathBuf], reading: &ReadingArgs) -> Result<Input> {
    let input = open_input(inputs, reading)?;
    if input.format.takes_topology() && input.source().topology().triangles.is_empty() {
        let file = input
            .files
            .first()
            .map_or_else(String::new, |f| f.display().to_string());
        bail!(
            "{file}: this {} file holds positions only: give --topology MESH (an OBJ, PLY or OFF \
             with its {} vertices) for the triangles",
            input.format.name(),
            input.source().topology().vertex_count
        );
    }
    Ok(input)
}

/// Opens any input the library reads, with a notice for each reading option that its
/// format ignores.
pub fn open_input(inputs: &[PathBuf], reading: &ReadingArgs) -> Result<Input> {
    let mut input = deformseg::io::input::open(inputs, &reading.options())?;
    let format = input.format;
    let gltf = matches!(format, Format::Gltf);
    let cache = format.takes_topology();
    let ignored = [
        (reading.fps.is_some() && !gltf, "--fps"),
        (reading.animation.is_some() && !gltf, "--animation"),
        (
            reading.gltf_buffers_anywhere && !gltf,
            "--gltf-buffers-anywhere",
        ),
        (reading.topology.is_some() && !cache, "--topology"),
        (
            reading.dataset.is_some() && format != Format::Hdf5,
            "--dataset",
        ),
        (
            !reading.object.is_empty()
                && !matches!(format, Format::Alembic | Format::Usd | Format::Gltf),
            "--object",
        ),
    ];
    for (_, flag) in ignored.iter().filter(|(given, _)| *given) {
        input.notices.push(format!(
            "{flag} is ignored: a {} input does not use it",
            format.name()
        ));
    }
    Ok(input)
}

/// `N` is a frame index; anything else is the path of a rest mesh.
pub fn parse_reference(text: Option<&str>, sequence: &Input) -> Result<Reference> {
    let Some(text) = text else {
        return Ok(Reference::Frame(0));
    };
    if let Ok(index) = text.parse::<usize>() {
        return Ok(Reference::Frame(index));
    }
    if text.parse::<i64>().is_ok() {
        return Err(usage(format!(
            "--reference {text}: a frame index is 0 or more (or give a rest mesh's file)"
        )));
    }
    let positions = sequence
        .load_reference(Path::new(text))
        .with_context(|| format!("--reference {text}"))?;
    Ok(Reference::Mesh {
        name: text.to_owned(),
        positions,
    })
}

/// `count` and the noun for it: "1 boundary", "3 boundaries".
fn counted(count: usize, one: &str, many: &str) -> String {
    format!("{count} {}", if count == 1 { one } else { many })
}

/// The clip that `frame` lies in, by name, with how far into it when that is not its first
/// frame (`Dance`, `Walking +12`); `None` for an input without clips.
fn clip_at(clips: &[Clip], frame: usize) -> Option<String> {
    let clip = clips.iter().find(|c| (c.first..=c.last).contains(&frame))?;
    Some(match frame - clip.first {
        0 => clip.name.clone(),
        into => format!("{} +{into}", clip.name),
    })
}

fn describe(summary: &Summary, inputs: &[PathBuf]) -> String {
    let name = match inputs {
        [single] => single.display().to_string(),
        many => format!("{} files", many.len()),
    };
    let mut out = format!(
        "{name}: {}, {} ({} degenerate), method {}\n",
        counted(summary.frames, "frame", "frames"),
        counted(summary.triangles, "triangle", "triangles"),
        summary.degenerate_triangles,
        summary.method.name()
    );
    if let Some(p) = &summary.parameters {
        out += &format!(
            "θ1 = {}, θ2 = {}, δ = {:.6}, max D_s = {:.6}, ρ = {:.6}\n",
            p.theta1, p.theta2, p.sigma, p.max_dissimilarity, p.rho
        );
    }
    if let Some(a) = &summary.auto {
        out += &format!(
            "{} in the kernel's optimum, of at most {} ({} kernel on {}, bandwidth {:.4}, \
             penalty {})\n",
            counted(a.chosen_segments, "segment", "segments"),
            a.max_segments,
            a.kernel.name(),
            a.embedding.name(),
            a.bandwidth,
            a.penalty
        );
        if !a.through_rest && a.embedding_off_rest == Some(a.embedding) {
            out += &format!(
                "segmented on {} of {}: its boundaries on directions do not pass through rest \
                 (not a face's expressions)\n",
                a.embedding.name(),
                a.descriptor.name()
            );
        }
        if a.smoothing_passes > 0 {
            out += &format!(
                "found on frames smoothed over the mesh ({} passes, which take vertex noise \
                 away from the rest between deformations)\n",
                a.smoothing_passes
            );
        }
        if a.dropped_unpaid > 0 {
            out += &format!(
                "{} dropped after the transitions were folded, for not paying the penalty per \
                 segment\n",
                counted(a.dropped_unpaid, "boundary", "boundaries")
            );
        }
        if a.moved_to_rest > 0 {
            out += &format!(
                "{} moved to the rest between two deformations (the sequence's boundaries \
                 pass through rest)\n",
                counted(a.moved_to_rest, "boundary", "boundaries")
            );
        }
        if a.moved_to_blend_middles > 0 {
            out += &format!(
                "{} moved to the middle of the blend between two holds they lay in (found on \
                 the frames' speeds)\n",
                counted(a.moved_to_blend_middles, "boundary", "boundaries")
            );
        }
        if a.split_at_oscillations > 0 {
            out += &format!(
                "{} split where an oscillation begins or ends beside a hold (found on the \
                 frames' speeds)\n",
                counted(a.split_at_oscillations, "segment", "segments")
            );
        }
        if a.moved_from_hold_edges > 0 {
            out += &format!(
                "{} placed from the edge of the hold beside them, as far as the sequence's \
                 blends between two holds place their middles (found on the frames' speeds)\n",
                counted(a.moved_from_hold_edges, "boundary", "boundaries")
            );
        }
        if a.clips_back_to_back {
            out += &format!(
                "clips back to back: the boundaries are the frames where the animation jumps \
                 ({} of them not found by the kernel's optimum)\n",
                a.placed_at_cuts
            );
        }
    }
    out += "\n";
    // The automatic method's boundaries carry a strength; the others' have none to show.
    let with_strengths = !summary.strengths.is_empty();
    let rows: Vec<Vec<String>> = summary
        .segments
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let mut row = vec![
                (i + 1).to_string(),
                s.start.to_string(),
                s.end.to_string(),
                s.frames.to_string(),
            ];
            if with_strengths {
                let strength = summary.strengths.get(i).copied().flatten();
                row.push(strength.map_or_else(String::new, |s| format!("{s:.2}")));
            }
            row.push(match clip_at(&summary.clips, s.start) {
                Some(clip) => clip,
                None => s.first_file.clone().unwrap_or_default(),
            });
            row
        })
        .collect();
    // A glTF's frames have no files; its animations say where each segment begins.
    let last = if summary.clips.is_empty() {
        "first file"
    } else {
        "clip at first"
    };
    let mut header = vec!["segment", "first", "last", "frames"];
    if with_strengths {
        header.push("strength");
    }
    header.push(last);
    out += &format_table(&header, &rows);
    out += &format!(
        "\n{} (frames are 0-based, last inclusive)\n",
        counted(rows.len(), "segment", "segments")
    );
    out
}
