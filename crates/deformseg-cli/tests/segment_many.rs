//! `deformseg segment-many`: one JSON line per sequence, each equal to `segment --json`;
//! failures in their own lines; `--resume` skips finished sequences and retries failed ones.

use std::path::Path;
use std::process::{Command, Output};

fn deformseg(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_deformseg"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// A folder of sequences: two demo creatures (an OBJ folder and a PC2 with its topology
/// beside it would need --topology for all, so two OBJ folders and one NPZ) and one broken
/// folder of frames.
fn sequences(dir: &Path) -> Vec<String> {
    let root = dir.join("captures");
    std::fs::create_dir(&root).unwrap();
    for (seed, name, format) in [("1", "a", "obj"), ("2", "b", "obj"), ("3", "c", "npz")] {
        let out = root.join(format!("{name}-out"));
        let output = deformseg(&[
            "demo",
            "--seed",
            seed,
            "--frames",
            "150",
            "--triangles",
            "150",
            "--out",
            out.to_str().unwrap(),
            "--out-format",
            format,
        ]);
        assert!(output.status.success(), "{}", stderr(&output));
        if format == "npz" {
            std::fs::rename(out.join("creature.npz"), root.join("c.npz")).unwrap();
            std::fs::remove_dir_all(&out).unwrap();
        } else {
            std::fs::remove_file(out.join("truth.json")).unwrap();
            std::fs::rename(&out, root.join(name)).unwrap();
        }
    }
    let broken = root.join("d");
    std::fs::create_dir(&broken).unwrap();
    std::fs::write(
        broken.join("f1.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    )
    .unwrap();
    std::fs::write(broken.join("f2.obj"), "v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    ["a", "b", "c.npz", "d"]
        .iter()
        .map(|n| root.join(n).display().to_string())
        .collect()
}

fn lines(path: &Path) -> Vec<serde_json::Value> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

#[test]
fn each_sequence_gets_the_line_segment_would_print_and_resume_retries_only_failures() {
    let dir = tempfile::tempdir().unwrap();
    let expected = sequences(dir.path());
    let captures = dir.path().join("captures");
    let output_file = dir.path().join("results.jsonl");
    let out = output_file.to_str().unwrap();
    let run = deformseg(&[
        "segment-many",
        captures.to_str().unwrap(),
        "--output",
        out,
        "--theta1",
        "0.6",
    ]);
    assert_eq!(
        run.status.code(),
        Some(1),
        "one input is broken: {}",
        stderr(&run)
    );
    assert!(
        stderr(&run).contains("3 segmented, 1 failed"),
        "{}",
        stderr(&run)
    );
    let written = lines(&output_file);
    assert_eq!(written.len(), 4);
    let mut inputs: Vec<String> = written
        .iter()
        .map(|l| l["input"].as_str().unwrap().to_owned())
        .collect();
    inputs.sort();
    assert_eq!(inputs, expected);
    for line in &written {
        let input = line["input"].as_str().unwrap();
        if input.ends_with("/d") {
            let error = line["error"].as_str().unwrap();
            assert!(error.contains("f2.obj:2"), "{error}");
            continue;
        }
        let single = deformseg(&["segment", input, "--json", "--theta1", "0.6"]);
        assert!(single.status.success(), "{}", stderr(&single));
        let document: serde_json::Value = serde_json::from_slice(&single.stdout).unwrap();
        assert_eq!(line["result"], document, "{input}");
    }

    // Without --resume an existing output is refused (a usage error), and left alone.
    let again = deformseg(&["segment-many", captures.to_str().unwrap(), "--output", out]);
    assert_eq!(again.status.code(), Some(2), "{}", stderr(&again));
    assert_eq!(lines(&output_file).len(), 4);

    // --resume: the three results are kept, the broken one is tried again.
    std::fs::write(
        captures.join("d/f2.obj"),
        "v 0 0 0\nv 1 0 0.5\nv 0 1 0\nf 1 2 3\n",
    )
    .unwrap();
    let resumed = deformseg(&[
        "segment-many",
        captures.to_str().unwrap(),
        "--output",
        out,
        "--theta1",
        "0.6",
        "--resume",
    ]);
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    assert!(
        stderr(&resumed).contains("1 segmented, 0 failed, 3 skipped"),
        "{}",
        stderr(&resumed)
    );
    let written = lines(&output_file);
    assert_eq!(written.len(), 5);
    assert!(written[4]["result"]["boundaries"].is_array());
}

/// Regression: `--resume` with other options (the method forgotten, another θ1) carried on
/// silently, so one file mixed two kinds of result. Every line records the settings that
/// shape its result, and resuming with others is refused (a usage error), naming each,
/// before anything is appended; the same settings, or the defaults given by value, resume.
/// The settings are resolved where they do not depend on the sequence: `--auto-smoothing 8`,
/// the shipped number of passes, resumed a run that left it unset only since session 36.
#[test]
fn resuming_with_other_settings_is_refused_and_names_them() {
    let dir = tempfile::tempdir().unwrap();
    sequences(dir.path());
    let captures = dir.path().join("captures");
    std::fs::remove_dir_all(captures.join("d")).unwrap();
    let output_file = dir.path().join("results.jsonl");
    let (folder, out) = (captures.to_str().unwrap(), output_file.to_str().unwrap());
    let first = deformseg(&["segment-many", folder, "--output", out, "--method", "auto"]);
    assert!(first.status.success(), "{}", stderr(&first));
    let written = lines(&output_file);
    for line in &written {
        assert_eq!(line["settings"]["method"], "auto", "{line}");
        assert_eq!(line["settings"]["theta1"], "0.8", "{line}");
    }
    std::fs::remove_file(captures.join("c.npz")).unwrap();
    let resume = |settings: &[&str]| {
        let mut args = vec!["segment-many", folder, "--output", out, "--resume"];
        args.extend_from_slice(settings);
        deformseg(&args)
    };
    let other = resume(&["--descriptor", "rotation"]);
    assert_eq!(other.status.code(), Some(2), "{}", stderr(&other));
    let said = stderr(&other);
    assert!(
        said.contains("method: \"auto\" there, \"paper\" now"),
        "{said}"
    );
    assert!(
        said.contains("descriptor: \"strain\" there, \"rotation\" now"),
        "{said}"
    );
    assert!(said.contains("auto: {…} there, null now"), "{said}");
    let smoother = resume(&["--method", "auto", "--auto-smoothing", "0"]);
    assert_eq!(smoother.status.code(), Some(2), "{}", stderr(&smoother));
    let said = stderr(&smoother);
    assert!(
        said.contains("auto.smoothing_passes: 8 there, 0 now") && !said.contains("method:"),
        "{said}"
    );
    assert_eq!(lines(&output_file), written);
    let same = resume(&["--method", "auto", "--auto-smoothing", "8", "--fps", "30"]);
    assert!(same.status.success(), "{}", stderr(&same));
    assert!(
        stderr(&same).contains("0 segmented, 0 failed, 2 skipped"),
        "{}",
        stderr(&same)
    );
}

/// A file whose lines record their settings as session 35 did (as given, under other names,
/// `auto_penalty` rather than `auto`) came from an earlier deformseg: it is resumed as before,
/// not refused for names it could not have written.
#[test]
fn a_file_that_records_settings_under_earlier_names_is_resumed() {
    let dir = tempfile::tempdir().unwrap();
    sequences(dir.path());
    let captures = dir.path().join("captures");
    let output_file = dir.path().join("results.jsonl");
    let earlier = serde_json::json!({
        "input": captures.join("a").display().to_string(),
        "settings": {"method": "paper", "descriptor": null, "auto_penalty": null},
        "result": {"boundaries": [0]},
    });
    std::fs::write(&output_file, format!("{earlier}\n")).unwrap();
    let (folder, out) = (captures.to_str().unwrap(), output_file.to_str().unwrap());
    let resumed = deformseg(&["segment-many", folder, "--output", out, "--resume"]);
    assert!(
        stderr(&resumed).contains("1 skipped"),
        "{}",
        stderr(&resumed)
    );
    assert!(lines(&output_file).len() > 1);
}

#[test]
fn a_list_file_names_sequences_relative_to_itself() {
    let dir = tempfile::tempdir().unwrap();
    sequences(dir.path());
    let list = dir.path().join("inputs.txt");
    std::fs::write(&list, "# two of them\ncaptures/a\n\ncaptures/c.npz\n").unwrap();
    let output_file = dir.path().join("out.jsonl");
    let run = deformseg(&[
        "segment-many",
        list.to_str().unwrap(),
        "--output",
        output_file.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    assert_eq!(lines(&output_file).len(), 2);
}

/// Regression: `segment-many` on a folder whose subfolder held glTF files (as `../shared/data`
/// holds `gltf/`) took that subfolder for frames and failed it ("no frames found"). Now a
/// subfolder that holds no frames is searched like the folder itself; one in which nothing is
/// found still gets its line saying why; a link back up is searched once; hidden entries are
/// passed over.
#[test]
fn subfolders_without_frames_are_searched_for_sequences() {
    let dir = tempfile::tempdir().unwrap();
    sequences(dir.path());
    let captures = dir.path().join("captures");
    let clips = captures.join("e-clips");
    std::fs::create_dir(&clips).unwrap();
    std::fs::rename(captures.join("c.npz"), clips.join("c.npz")).unwrap();
    std::fs::rename(captures.join("b"), clips.join("b")).unwrap();
    std::fs::remove_dir_all(captures.join("d")).unwrap();
    std::fs::create_dir(captures.join("f-empty")).unwrap();
    std::os::unix::fs::symlink(&captures, clips.join("up")).unwrap();
    // Hidden entries are passed over: a repository's .git, macOS's AppleDouble files.
    std::fs::create_dir_all(captures.join(".git/objects")).unwrap();
    std::fs::write(captures.join(".git/objects/x.obj"), "not a frame").unwrap();
    std::fs::write(clips.join("._c.npz"), "\0\u{5}\u{16}\u{7}").unwrap();
    let output_file = dir.path().join("out.jsonl");
    let run = deformseg(&[
        "segment-many",
        captures.to_str().unwrap(),
        "--output",
        output_file.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(1), "{}", stderr(&run));
    let mut inputs: Vec<(String, bool)> = lines(&output_file)
        .iter()
        .map(|l| {
            let input = l["input"].as_str().unwrap();
            let relative = Path::new(input).strip_prefix(&captures).unwrap();
            (relative.display().to_string(), l.get("error").is_some())
        })
        .collect();
    inputs.sort();
    let expected = [
        ("a", false),
        ("e-clips/b", false),
        ("e-clips/c.npz", false),
        ("f-empty", true),
    ];
    let expected: Vec<(String, bool)> = expected
        .iter()
        .map(|&(name, failed)| (name.to_owned(), failed))
        .collect();
    assert_eq!(inputs, expected);
}
