//! `deformseg segment-many`: many sequences, one JSON line each, in parallel, resumable.
//!
//! Each sequence goes through the same library call as `deformseg segment`
//! (`segmenter::run::segment`), so a line's `result` is the document `segment --json` prints
//! for that input with the same options. The output is a log appended to as sequences
//! finish, not a file replaced at the end: a long run that stops keeps every line written, and
//! `--resume` carries on from them.

use std::collections::HashSet;
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use anyhow::{Context, Result, bail};
use deformseg::descriptor::strain::StrainMeasure;
use deformseg::io::hdf5::needs_choice;
use deformseg::io::input::{hdf5_vertex_datasets, is_sequence_file};
use deformseg::io::mesh_file::MeshFormat;
use deformseg::io::mesh_files::is_hidden;
use deformseg::io::natural_order::natural_cmp;
use deformseg::pipeline::Reference;
use deformseg::progress::Silent;
use deformseg::segmenter::baseline::Method;
use deformseg::segmenter::run::{Request, segment};
use rayon::prelude::*;
use serde_json::json;

use crate::args::{ReadingArgs, SegmentManyArgs, Theta1Arg};
use crate::atomic_write::refuse_standard_output;
use crate::segment::open_segmentable;
use crate::usage::usage;

pub fn run(args: &SegmentManyArgs) -> Result<()> {
    args.segmenter.refuse_unused_theta1(&args.method)?;
    args.segmenter.refuse_unused_auto_penalty()?;
    args.segmenter.refuse_unused_baseline_options()?;
    args.segmenter.baselines.options().validate()?;
    let params = args.method.params().validate()?;
    refuse_standard_output(
        "--output",
        &args.output,
        "segment-many appends to its output as sequences finish, and --resume reads it back",
    )?;
    let paths = expand(&args.inputs)?;
    if paths.iter().any(|s| same_file(s, &args.output)) {
        bail!("--output {} is one of the inputs", args.output.display());
    }
    let sequences = each_dataset(paths, &args.reading);
    let request = args.segmenter.request(&args.method, &params);
    let settings = settings(args, &request);
    let done = if args.resume {
        let (done, earlier) = finished(&args.output)?;
        refuse_other_settings(&args.output, earlier.as_ref(), &settings)?;
        done
    } else if args.output.exists() {
        return Err(usage(format!(
            "--output {} exists: give --resume to continue it, or another file",
            args.output.display()
        )));
    } else {
        HashSet::new()
    };
    let to_do: Vec<&Job> = sequences
        .iter()
        .filter(|job| !done.contains(&job.key()))
        .collect();
    let output = Mutex::new(open_for_appending(&args.output)?);
    let outcomes: Vec<bool> = to_do
        .par_iter()
        .map(|job| {
            let mut line = json!({ "input": job.path.display().to_string() });
            if let Some(dataset) = &job.dataset {
                line["dataset"] = json!(dataset);
            }
            line["settings"] = settings.clone();
            match segment_one(job, args, &request) {
                Ok(result) => line["result"] = result,
                Err(error) => line["error"] = json!(format!("{error:#}")),
            }
            let ok = line.get("result").is_some();
            let mut file = output.lock().expect("no writer panicked");
            writeln!(file, "{line}")
                .and_then(|()| file.flush())
                .with_context(|| format!("cannot write {}", args.output.display()))
                .map(|()| ok)
        })
        .collect::<Result<_>>()?;
    let failed = outcomes.iter().filter(|ok| !**ok).count();
    eprintln!(
        "deformseg: {} segmented, {failed} failed, {} skipped (already in {})",
        outcomes.len() - failed,
        sequences.len() - to_do.len(),
        args.output.display()
    );
    if failed > 0 {
        bail!(
            "{failed} of {} sequences failed; their lines in {} say why",
            to_do.len(),
            args.output.display()
        );
    }
    Ok(())
}

/// One sequence to segment: a path, and for an HDF5 file of several sequences the dataset.
struct Job {
    path: PathBuf,
    dataset: Option<String>,
}

impl Job {
    /// What a line of the output records of it, for `--resume`.
    fn key(&self) -> (String, Option<String>) {
        (self.path.display().to_string(), self.dataset.clone())
    }
}

/// Each path as a job, and an HDF5 file that holds several sequences and no `--dataset`
/// chooses among (DFAUST's registrations: one dataset a sequence) as one job a dataset, in
/// the file's order. A file that cannot be listed stays one job, whose line says why.
fn each_dataset(paths: Vec<PathBuf>, reading: &ReadingArgs) -> Vec<Job> {
    let mut jobs = Vec::new();
    for path in paths {
        let datasets = match reading.dataset {
            None => hdf5_vertex_datasets(&path).ok().flatten(),
            Some(_) => None,
        };
        match datasets.filter(|d| needs_choice(d)) {
            Some(datasets) => jobs.extend(datasets.into_iter().map(|d| Job {
                path: path.clone(),
                dataset: Some(d.name),
            })),
            None => jobs.push(Job {
                path,
                dataset: None,
            }),
        }
    }
    jobs
}

/// One sequence's `segment --json` document.
fn segment_one(
    job: &Job,
    args: &SegmentManyArgs,
    request: &Request<'_>,
) -> Result<serde_json::Value> {
    let path = &job.path;
    let mut reading = args.reading.clone();
    if job.dataset.is_some() {
        reading.dataset = job.dataset.clone();
    }
    let input = open_segmentable(&[path.to_path_buf()], &reading)?;
    let params = request.params.for_precision(input.double_precision);
    let request = Request {
        params: &params,
        ..*request
    };
    let segmentation = segment(input.source(), &Reference::Frame(0), &request, &Silent)
        .with_context(|| format!("segmenting {}", path.display()))?;
    let summary = segmentation.summary.with_clips(input.clips.clone());
    Ok(serde_json::from_str(&summary.to_json())?)
}

/// The sequences that the arguments name, in order, each once.
fn expand(inputs: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut sequences = Vec::new();
    for input in inputs {
        if input.is_dir() {
            sequences.extend(sequences_in(input)?);
        } else if is_list(input) {
            sequences.extend(listed(input)?);
        } else if input.exists() {
            sequences.push(input.clone());
        } else {
            bail!("{}: no such file or folder", input.display());
        }
    }
    let mut seen = HashSet::new();
    sequences.retain(|s| seen.insert(s.clone()));
    if sequences.is_empty() {
        bail!("no sequences found in {}", describe(inputs));
    }
    Ok(sequences)
}

fn describe(inputs: &[PathBuf]) -> String {
    let names: Vec<String> = inputs.iter().map(|p| p.display().to_string()).collect();
    names.join(", ")
}

fn is_list(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("txt") || e.eq_ignore_ascii_case("list"))
}

/// A folder of frames is one sequence; any other folder holds sequences: its sequence files
/// and its subfolders, in natural order, a subfolder of frames as one sequence and any other
/// searched the same way (a folder of glTF files beside folders of frames, say). A subfolder
/// in which nothing is found stays in the list, so that its line says why; a folder reached
/// again through a link is searched once; hidden entries (`.git`, macOS's `._take.glb`) are
/// passed over, as [`deformseg::io::mesh_files::list_folder`] passes over hidden frames.
fn sequences_in(folder: &Path) -> Result<Vec<PathBuf>> {
    let mut searched = HashSet::new();
    Ok(sequences_below(folder, &mut searched)?.unwrap_or_default())
}

/// [`sequences_in`] of `folder`; `None` when it is in `searched` (canonical paths) already.
fn sequences_below(folder: &Path, searched: &mut HashSet<PathBuf>) -> Result<Option<Vec<PathBuf>>> {
    let canonical = folder
        .canonicalize()
        .with_context(|| format!("cannot list {}", folder.display()))?;
    if !searched.insert(canonical) {
        return Ok(None);
    }
    let mut entries: Vec<PathBuf> = std::fs::read_dir(folder)
        .with_context(|| format!("cannot list {}", folder.display()))?
        .filter(|entry| entry.as_ref().map_or(true, |e| !is_hidden(&e.file_name())))
        .map(|entry| entry.map(|e| e.path()))
        .collect::<std::io::Result<_>>()
        .with_context(|| format!("cannot list {}", folder.display()))?;
    if entries
        .iter()
        .any(|p| p.is_file() && MeshFormat::from_extension(p).is_some())
    {
        return Ok(Some(vec![folder.to_path_buf()]));
    }
    entries.sort_by(|a, b| natural_cmp(&a.to_string_lossy(), &b.to_string_lossy()));
    let mut sequences = Vec::new();
    for entry in entries {
        if entry.is_dir() {
            match sequences_below(&entry, searched)? {
                Some(inner) if inner.is_empty() => sequences.push(entry),
                Some(inner) => sequences.extend(inner),
                None => {}
            }
        } else if is_sequence_file(&entry) {
            sequences.push(entry);
        }
    }
    Ok(Some(sequences))
}

/// The paths of a list file, relative to its folder.
fn listed(list: &Path) -> Result<Vec<PathBuf>> {
    let text = std::fs::read_to_string(list)
        .with_context(|| format!("cannot read the list {}", list.display()))?;
    let base = list.parent().unwrap_or(Path::new("."));
    Ok(text
        .lines()
        .map(str::trim)
        .filter(|line| !line.is_empty() && !line.starts_with('#'))
        .map(|line| base.join(line))
        .collect())
}

/// The inputs, each with its dataset (an HDF5 file of several sequences), that an earlier
/// output has a result line for.
type Finished = HashSet<(String, Option<String>)>;

/// Inputs (and their datasets) with a result line in an earlier output (lines that do not
/// parse, as the last one of a run that was stopped mid-write, are ignored; failed inputs are
/// tried again), and the settings of the first line that records them.
fn finished(output: &Path) -> Result<(Finished, Option<serde_json::Value>)> {
    let file = match File::open(output) {
        Ok(file) => file,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok((HashSet::new(), None)),
        Err(e) => return Err(e).with_context(|| format!("cannot read {}", output.display())),
    };
    let mut done = HashSet::new();
    let mut settings = None;
    for line in BufReader::new(file).lines() {
        let line = line.with_context(|| format!("cannot read {}", output.display()))?;
        let Ok(mut value) = serde_json::from_str::<serde_json::Value>(&line) else {
            continue;
        };
        if settings.is_none() {
            settings = value.get_mut("settings").map(serde_json::Value::take);
        }
        if value.get("result").is_some() {
            if let Some(input) = value.get("input").and_then(|i| i.as_str()) {
                let dataset = value.get("dataset").and_then(|d| d.as_str());
                done.insert((input.to_owned(), dataset.map(str::to_owned)));
            }
        }
    }
    Ok((done, settings))
}

/// The options that shape each line's result, resolved where they do not depend on the
/// sequence (θ1, the descriptor, the automatic method's settings as [`KernelParams`], the
/// glTF frame rate), `null` where left to a default that does (σ, a baseline's counts):
/// written on every line as `settings`, so that `--resume` can tell a run continued with
/// other options, which would mix two kinds of result in one file, while the defaults given
/// by value (`--auto-smoothing 8`, `--theta1 0.8`) resume. How much memory or which path
/// computes them does not change a result, so `--compute` and `--memory-budget` are not
/// among them.
fn settings(args: &SegmentManyArgs, request: &Request) -> serde_json::Value {
    let (reading, method, segmenter) = (&args.reading, &args.method, &args.segmenter);
    let chosen = segmenter.method();
    json!({
        "method": chosen.name(),
        "theta1": match method.theta1 {
            Some(Theta1Arg::Auto) => "auto".to_owned(),
            _ => request.params.theta1().to_string(),
        },
        "theta2": request.params.theta2(),
        "descriptor": request.params.descriptor().name(),
        "strain": StrainMeasure::from(method.strain).name(),
        "sigma": method.sigma,
        "auto": (chosen == Method::Auto).then_some(request.kernel),
        "features": request.features.name(),
        "baselines": request.baselines,
        "topology": reading.topology.as_ref().map(|p| p.display().to_string()),
        "fps": reading.options().gltf.fps,
        "animation": reading.animation,
        "gltf_buffers_anywhere": reading.gltf_buffers_anywhere,
        "dataset": reading.dataset,
    })
}

/// Refuses to resume `output` with `settings` other than the `earlier` ones it records,
/// naming each setting that differs. A file written before lines had settings records none,
/// and one written when they were recorded otherwise (session 35's, as given) records other
/// names: both came from an earlier deformseg and are resumed as before.
fn refuse_other_settings(
    output: &Path,
    earlier: Option<&serde_json::Value>,
    settings: &serde_json::Value,
) -> Result<()> {
    let (Some(earlier), Some(now)) = (earlier.and_then(|e| e.as_object()), settings.as_object())
    else {
        return Ok(());
    };
    if !earlier.keys().eq(now.keys()) {
        return Ok(());
    }
    let mut differing = Vec::new();
    for (name, value) in now {
        differences(name, &earlier[name], value, &mut differing);
    }
    if differing.is_empty() {
        return Ok(());
    }
    Err(usage(format!(
        "--resume: {} was written with other settings ({}; null is an option left unset): \
         give the options of the run that wrote it, or another --output",
        output.display(),
        differing.join("; ")
    )))
}

/// Each value of `now` that differs from `was`, as `name: WAS there, NOW now`; the settings
/// of a group (`auto.smoothing_passes`) named one by one, so that one changed option is not
/// shown as the whole group.
fn differences(
    name: &str,
    was: &serde_json::Value,
    now: &serde_json::Value,
    differing: &mut Vec<String>,
) {
    match (was.as_object(), now.as_object()) {
        (Some(was), Some(now)) => {
            for (inner, value) in now {
                let missing = serde_json::Value::Null;
                let before = was.get(inner).unwrap_or(&missing);
                differences(&format!("{name}.{inner}"), before, value, differing);
            }
        }
        _ if was != now => {
            differing.push(format!("{name}: {} there, {} now", shown(was), shown(now)))
        }
        _ => {}
    }
}

/// A setting's value as the refusal names it; a group as `{…}`.
fn shown(value: &serde_json::Value) -> String {
    if value.is_object() {
        "{…}".to_owned()
    } else {
        value.to_string()
    }
}

/// The output opened for appending, after a line end if the last line was cut off.
fn open_for_appending(output: &Path) -> Result<File> {
    let mut file = OpenOptions::new()
        .create(true)
        .read(true)
        .append(true)
        .open(output)
        .with_context(|| format!("cannot open {} for writing", output.display()))?;
    let length = file.metadata()?.len();
    if length > 0 {
        let mut last = [0u8];
        file.seek(SeekFrom::Start(length - 1))?;
        file.read_exact(&mut last)?;
        if last[0] != b'\n' {
            file.write_all(b"\n")?;
        }
    }
    Ok(file)
}

fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}
