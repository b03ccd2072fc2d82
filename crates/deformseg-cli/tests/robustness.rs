//! What a new user tripped over: outputs that replaced devices, problems found only after
//! the whole computation, allocations that crashed, usage errors with the wrong status.

use std::ffi::CString;
use std::os::unix::fs::FileTypeExt;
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

/// The `deformseg: note: …` lines the command printed on stderr.
fn notes(output: &Output) -> Vec<String> {
    stderr(output)
        .lines()
        .filter(|line| line.contains("note:"))
        .map(str::to_owned)
        .collect()
}

/// The command failed with `status`, and its message says `text`.
fn assert_fails(output: &Output, status: i32, text: &str) {
    assert_eq!(output.status.code(), Some(status), "{}", stderr(output));
    assert!(stderr(output).contains(text), "{}", stderr(output));
}

/// A small demo creature's frames in a fresh folder.
fn frames() -> (tempfile::TempDir, String) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("creature");
    let output = deformseg(&[
        "demo",
        "--frames",
        "120",
        "--triangles",
        "200",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = out.to_str().unwrap().to_owned();
    (dir, text)
}

/// `demo --out DIR --out-format FORMAT` of a small creature into `dir`/`name`.
fn demo_out(
    dir: &Path,
    name: &str,
    format: &str,
    frames: usize,
    triangles: usize,
) -> std::path::PathBuf {
    let out = dir.join(name);
    let output = deformseg(&[
        "demo",
        "--frames",
        &frames.to_string(),
        "--triangles",
        &triangles.to_string(),
        "--out",
        out.to_str().unwrap(),
        "--out-format",
        format,
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    out
}

fn segment_to(folder: &str, output: &Path) -> Output {
    deformseg(&[
        "segment",
        folder,
        "--output",
        output.to_str().unwrap(),
        "--json",
    ])
}

fn is_json(bytes: &[u8]) -> bool {
    serde_json::from_slice::<serde_json::Value>(bytes).is_ok_and(|v| v["boundaries"][0] == 0)
}

/// Regression: `--output /dev/null` run as root replaced the device node with a JSON file
/// (the temporary-file-and-rename write). Each kind of file stays its kind.
#[test]
fn an_output_keeps_the_kind_of_file_it_names() {
    let (dir, folder) = frames();
    // A regular file is replaced whole.
    let file = dir.path().join("result.json");
    std::fs::write(&file, "old").unwrap();
    assert!(segment_to(&folder, &file).status.success());
    assert!(is_json(&std::fs::read(&file).unwrap()));

    // A symlink is followed: the link stays, its target gets the JSON; a dangling link
    // creates its target.
    let target = dir.path().join("target.json");
    std::fs::write(&target, "old").unwrap();
    let link = dir.path().join("link.json");
    std::os::unix::fs::symlink("target.json", &link).unwrap();
    assert!(segment_to(&folder, &link).status.success());
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert!(is_json(&std::fs::read(&target).unwrap()));
    let dangling = dir.path().join("dangling.json");
    std::os::unix::fs::symlink("made.json", &dangling).unwrap();
    assert!(segment_to(&folder, &dangling).status.success());
    assert!(
        std::fs::symlink_metadata(&dangling)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert!(is_json(
        &std::fs::read(dir.path().join("made.json")).unwrap()
    ));

    // A FIFO is written into, and stays a FIFO.
    let fifo = dir.path().join("pipe");
    let name = CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: a valid NUL-terminated path and mode.
    assert_eq!(unsafe { libc::mkfifo(name.as_ptr(), 0o600) }, 0);
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read(fifo).unwrap())
    };
    assert!(segment_to(&folder, &fifo).status.success());
    assert!(is_json(&reader.join().unwrap()));
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());

    // A character device (a private copy of /dev/null where we may make one, else the real
    // one, which the old code replaced) stays a device.
    let device = dir.path().join("null");
    let device_name = CString::new(device.to_str().unwrap()).unwrap();
    // SAFETY: a valid path; makedev(1, 3) is /dev/null's number.
    let made = unsafe {
        libc::mknod(
            device_name.as_ptr(),
            libc::S_IFCHR | 0o666,
            libc::makedev(1, 3),
        )
    } == 0;
    let device = if made { device } else { "/dev/null".into() };
    let output = segment_to(&folder, &device);
    assert!(output.status.success(), "{}", stderr(&output));
    let kind = std::fs::metadata(&device).unwrap().file_type();
    assert!(
        kind.is_char_device(),
        "{} is no longer a device",
        device.display()
    );

    // A folder is refused, by name.
    let empty = dir.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let output = segment_to(&folder, &empty);
    assert_fails(&output, 1, "is a folder");
}

/// Regression: an output in a folder that does not exist, or pictures that need the dense
/// matrices, failed only after the whole computation. Now before any frame is read.
#[test]
fn outputs_and_option_combinations_are_checked_before_any_work() {
    let (dir, folder) = frames();
    let missing = dir.path().join("no/such/folder/result.json");
    let output = segment_to(&folder, &missing);
    assert_fails(&output, 1, "does not exist");
    assert!(!stderr(&output).contains("frames"), "{}", stderr(&output));
    let heatmap = dir.path().join("no/heat.png");
    let output = deformseg(&["segment", &folder, "--heatmap", heatmap.to_str().unwrap()]);
    assert_fails(&output, 1, "does not exist");
    let picture = dir.path().join("heat.png");
    let picture = picture.to_str().unwrap();
    let output = deformseg(&["segment", &folder, "--heatmap", picture, "--method", "pca"]);
    assert_fails(&output, 2, "--method paper");
    let output = deformseg(&[
        "segment",
        &folder,
        "--heatmap",
        picture,
        "--compute",
        "banded",
    ]);
    assert_fails(&output, 2, "--compute banded");
    // With auto, pictures take the dense path by themselves.
    let output = deformseg(&["segment", &folder, "--heatmap", picture]);
    assert!(output.status.success(), "{}", stderr(&output));
    let output = deformseg(&["evaluate", "--suite", &folder]);
    assert_fails(&output, 2, "reads no input");
    let results = dir.path().join("none/results.md");
    let output = deformseg(&[
        "evaluate",
        "--suite",
        "--results",
        results.to_str().unwrap(),
    ]);
    assert_fails(&output, 1, "does not exist");
}

/// Values that parse but are out of range, or options a method ignores, are usage errors:
/// status 2, as clap's own; a bad input stays status 1.
#[test]
fn nonsense_is_a_usage_error_with_status_2() {
    let (_dir, folder) = frames();
    for (args, text) in [
        (vec!["--theta1", "1.5"], "theta1"),
        (vec!["--theta2=-1"], "theta2"),
        (vec!["--sigma=-3"], "sigma"),
        (vec!["--reference=-1"], "frame index"),
        (vec!["--report-max-mb", "0"], "--report-max-mb"),
        (
            vec!["--method", "pca", "--theta1", "0.5"],
            "does not use it",
        ),
        (vec!["--strains"], "--matrices"),
    ] {
        let mut all = vec!["segment", folder.as_str()];
        all.extend(args.iter().copied());
        assert_fails(&deformseg(&all), 2, text);
    }
    let output = deformseg(&["segment", &format!("{folder}/missing")]);
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
}

/// Regression: `--output -` wrote a file named `-` (and `--heatmap -` then replaced it with
/// a PNG). `-` is standard output for `segment`'s outputs, alone there (no table); every
/// other command refuses it, naming why, rather than write a file called `-`.
#[test]
fn a_dash_is_standard_output_for_segment_and_refused_elsewhere() {
    let (dir, folder) = frames();
    let json = deformseg(&["segment", &folder, "--output", "-"]);
    assert!(json.status.success(), "{}", stderr(&json));
    let document: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert!(document["boundaries"].is_array());
    let picture = deformseg(&["segment", &folder, "--heatmap", "-"]);
    assert!(picture.status.success(), "{}", stderr(&picture));
    assert!(picture.stdout.starts_with(b"\x89PNG\r\n"));
    let truth = format!("{folder}/truth.json");
    for (args, text) in [
        (
            vec!["segment", &folder, "--output", "-", "--heatmap", "-"],
            "--output, --heatmap all write to standard output",
        ),
        (
            vec!["segment", &folder, "--output", "-", "--json"],
            "--output - and --json both write to standard output",
        ),
        (vec!["convert", &folder, "-"], "convert's output -:"),
        (
            vec!["segment-many", &folder, "--output", "-"],
            "--output -: segment-many appends",
        ),
        (
            vec!["fit-theta", &folder, "--truth", &truth, "--plot", "-"],
            "--plot -: the fit's table is printed there",
        ),
        (
            vec!["evaluate", "--suite", "--results", "-"],
            "--results -: the results are printed",
        ),
    ] {
        assert_fails(&deformseg(&args), 2, text);
    }
    // Nothing was written as a file named `-`, here or in the frames' folder.
    assert!(!Path::new("-").exists() && !dir.path().join("-").exists());
}

/// Regression: `demo` made 2 frames for `--frames 0`, 102 for `--frames 50 --hold 100`, a
/// mesh of no triangles for `--triangles 0` (failing as "<input>: the mesh has no
/// triangles") and took `--noise nan`; each is a usage error now, before anything is made.
#[test]
fn a_demo_creature_that_cannot_be_made_as_asked_is_a_usage_error() {
    for (args, text) in [
        (vec!["--frames", "0"], "--frames must be at least 2"),
        (vec!["--frames", "1"], "--frames must be at least 2"),
        (
            vec!["--frames", "50", "--hold", "100"],
            "--hold 100 leaves fewer than 2 of --frames 50 for the actions: hold at most 48",
        ),
        (vec!["--triangles", "0"], "--triangles must be at least 1"),
        (vec!["--noise", "nan"], "--noise must be a finite number"),
        (vec!["--noise=-0.001"], "--noise must be a finite number"),
    ] {
        let mut all = vec!["demo"];
        all.extend(args.iter().copied());
        assert_fails(&deformseg(&all), 2, text);
    }
    let edge = deformseg(&[
        "demo",
        "--frames",
        "50",
        "--hold",
        "48",
        "--triangles",
        "50",
    ]);
    assert!(edge.status.success(), "{}", stderr(&edge));
    assert!(
        String::from_utf8_lossy(&edge.stdout).contains(": 50 frames, 50 triangles"),
        "{}",
        String::from_utf8_lossy(&edge.stdout)
    );
}

/// Regression: `--memory-budget 1MB` was refused; sizes take the units people write.
#[test]
fn memory_budget_takes_decimal_and_binary_units() {
    let (_dir, folder) = frames();
    for size in ["1MB", "1 GB", "512MiB", "6g", "6G", "300KB"] {
        let output = deformseg(&["segment", &folder, "--json", "--memory-budget", size]);
        assert!(output.status.success(), "{size}: {}", stderr(&output));
    }
    let output = deformseg(&["segment", &folder, "--memory-budget", "6 parsecs"]);
    assert_fails(&output, 2, "unknown unit");
}

/// Regression: `--compute dense` past the memory, and `demo --frames 100000000`, aborted
/// with "memory allocation of … bytes failed" and a backtrace. Now they are refused before
/// allocating, with what would fit.
#[test]
fn work_over_the_memory_budget_is_refused_before_allocating() {
    let (_dir, folder) = frames();
    let output = deformseg(&[
        "segment",
        &folder,
        "--compute",
        "dense",
        "--memory-budget",
        "100KB",
    ]);
    assert_fails(&output, 1, "--compute banded");
    assert!(stderr(&output).contains("over the memory budget"));
    let output = deformseg(&[
        "segment",
        &folder,
        "--theta1",
        "auto",
        "--memory-budget",
        "100KB",
    ]);
    assert_fails(&output, 1, "--theta1 auto");
    // Banded needs no M² matrices: the same input runs within that budget.
    let output = deformseg(&["segment", &folder, "--json", "--memory-budget", "100KB"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let output = deformseg(&["demo", "--frames", "100000000", "--triangles", "300"]);
    assert_fails(&output, 1, "over the memory budget");
    assert!(
        !stderr(&output).contains("memory allocation"),
        "{}",
        stderr(&output)
    );
}

/// D_s is written over D_f unless the pictures need D_f: the dense path of M frames then
/// takes 8·M² bytes, not 16·M², and the budget is checked against what is kept.
#[test]
fn the_dense_path_without_pictures_needs_one_matrix_of_the_budget() {
    let (dir, folder) = frames();
    // 120 frames: 8·M² = 115,200 bytes fit 150 kB; 16·M² = 230,400 do not.
    let budget = ["--compute", "dense", "--memory-budget", "150kB"];
    let output = deformseg(&[&["segment", folder.as_str(), "--json"][..], &budget].concat());
    assert!(output.status.success(), "{}", stderr(&output));
    let picture = dir.path().join("heat.png");
    let picture = picture.to_str().unwrap();
    let with_picture = [
        &["segment", folder.as_str(), "--heatmap", picture][..],
        &budget,
    ]
    .concat();
    let output = deformseg(&with_picture);
    assert_fails(&output, 1, "the dense matrices D_f and D_s of 120 frames");
    assert!(!dir.path().join("heat.png").exists());
}

/// Regression: `--topology`, `--reference` and list entries parsed any file as OBJ, so a
/// PC2 given as `--topology` dumped binary to the terminal. Now the first bytes decide, and
/// an error quotes at most 40 escaped characters.
#[test]
fn a_cache_given_as_a_mesh_is_named_and_no_raw_bytes_are_echoed() {
    let dir = tempfile::tempdir().unwrap();
    let out = demo_out(dir.path(), "cache", "pc2", 60, 100);
    let cache = out.join("creature.pc2");
    let cache = cache.to_str().unwrap();
    let output = deformseg(&["segment", cache, "--topology", cache]);
    assert_fails(&output, 1, "is a PC2 point cache, not a mesh");
    let topology = out.join("topology.obj");
    let topology = topology.to_str().unwrap();
    let output = deformseg(&[
        "segment",
        cache,
        "--topology",
        topology,
        "--reference",
        cache,
    ]);
    assert_fails(&output, 1, "is a PC2 point cache, not a mesh");
    // A binary file with a mesh's extension: the excerpt is short and escaped.
    let fake = dir.path().join("fake.obj");
    let mut bytes = b"\x1b[2J\x07garbage".to_vec();
    bytes.extend(std::iter::repeat_n(b'\x01', 500));
    std::fs::write(&fake, &bytes).unwrap();
    let output = deformseg(&["segment", fake.to_str().unwrap(), fake.to_str().unwrap()]);
    let message = stderr(&output);
    assert!(!output.status.success());
    assert!(
        !message.contains('\x1b') && !message.contains('\x07'),
        "{message:?}"
    );
    assert!(message.contains("\\u{1b}"), "{message}");
    assert!(message.len() < 400, "{message}");
    // A UTF-8 byte-order mark before an OBJ is accepted.
    let with_mark = dir.path().join("frames");
    std::fs::create_dir(&with_mark).unwrap();
    let text = std::fs::read(topology).unwrap();
    for name in ["a1.obj", "a2.obj"] {
        let mut marked = b"\xEF\xBB\xBF".to_vec();
        marked.extend_from_slice(&text);
        std::fs::write(with_mark.join(name), marked).unwrap();
    }
    let output = deformseg(&["segment", with_mark.to_str().unwrap(), "--json"]);
    assert!(output.status.success(), "{}", stderr(&output));
}

/// Reading options that the input's format ignores are said, not silently dropped.
#[test]
fn reading_options_an_input_ignores_give_a_notice() {
    let (_dir, folder) = frames();
    let output = deformseg(&["segment", &folder, "--fps", "60", "--animation", "Run"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let message = stderr(&output);
    assert!(message.contains("--fps is ignored"), "{message}");
    assert!(message.contains("--animation is ignored"), "{message}");
}

/// Regression: a PC2 without --topology failed as "<input>: no triangles"; the error names
/// the file and the flag it needs.
#[test]
fn a_point_cache_without_topology_names_its_file_and_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let out = demo_out(dir.path(), "cache", "pc2", 30, 50);
    let cache = out.join("creature.pc2");
    let output = deformseg(&["segment", cache.to_str().unwrap()]);
    assert_fails(
        &output,
        1,
        "creature.pc2: this pc2 file holds positions only: give --topology",
    );
    assert!(!stderr(&output).contains("<input>"), "{}", stderr(&output));
}

/// Regression: `convert` called a frame it could not read "cannot write".
#[test]
fn convert_blames_the_input_for_a_read_error() {
    let (dir, folder) = frames();
    let broken = std::path::Path::new(&folder).join("creature-0007.obj");
    let text = std::fs::read_to_string(&broken).unwrap();
    std::fs::write(&broken, text.replacen("v ", "v oops ", 1)).unwrap();
    let output = dir.path().join("out.pc2");
    let result = deformseg(&["convert", &folder, output.to_str().unwrap()]);
    assert_fails(&result, 1, "the input could not be read");
    assert!(
        stderr(&result).contains("creature-0007.obj"),
        "{}",
        stderr(&result)
    );
    assert!(
        !stderr(&result).contains("cannot write"),
        "{}",
        stderr(&result)
    );
}

/// Regression: NaN or negative baseline parameters, truth past the last frame, and
/// `evaluate` not saying which θ1 it used.
#[test]
fn baseline_parameters_and_truth_are_checked_and_evaluate_names_its_theta1() {
    let (dir, folder) = frames();
    for (flag, value) in [
        ("--pelt-penalty", "NaN"),
        ("--pca-energy", "1.5"),
        ("--pca-deviations", "-2"),
        // Regression: counts below what a method needs were raised in silence.
        ("--pca-initial", "1"),
        ("--pca-lag", "0"),
        ("--ppca-initial", "1"),
        ("--ppca-ahead", "0"),
        ("--ppca-step", "0"),
    ] {
        let output = deformseg(&[
            "segment",
            &folder,
            "--method",
            "pelt",
            &format!("{flag}={value}"),
        ]);
        assert_fails(&output, 2, &flag[2..]);
    }
    // Regression: a baseline's option given to a method that does not read it was ignored.
    let output = deformseg(&[
        "segment",
        &folder,
        "--method",
        "pelt",
        "--pca-initial",
        "10",
    ]);
    assert_fails(
        &output,
        2,
        "--pca-initial is read by --method pca and pca-both",
    );
    let truth = dir.path().join("truth.json");
    std::fs::write(&truth, r#"{"boundaries": [0, 50, 500]}"#).unwrap();
    let output = deformseg(&["evaluate", &folder, "--truth", truth.to_str().unwrap()]);
    assert_fails(&output, 1, "boundary 500 is past the last frame");
    let good = std::path::Path::new(&folder).join("truth.json");
    let output = deformseg(&[
        "evaluate",
        &folder,
        "--truth",
        good.to_str().unwrap(),
        "--methods",
        "paper",
        "--theta1",
        "0.7",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = String::from_utf8_lossy(&output.stdout).into_owned();
    assert!(text.contains("θ1 = 0.7"), "{text}");
    let output = deformseg(&[
        "evaluate",
        &folder,
        "--truth",
        good.to_str().unwrap(),
        "--theta1",
        "auto",
    ]);
    assert_fails(&output, 2, "give a value");
}

/// Regression: a binary PLY frame's bad coordinate was reported as "frame 0" whatever the
/// frame, and a strain that overflowed (coordinates of 1e300) named no file.
#[test]
fn binary_ply_errors_name_their_frame_and_an_overflowing_strain_names_the_input() {
    let dir = tempfile::tempdir().unwrap();
    let out = demo_out(dir.path(), "ply", "ply", 40, 60);
    let frame = out.join("creature-0007.ply");
    let mut bytes = std::fs::read(&frame).unwrap();
    let header_end = bytes
        .windows(11)
        .position(|w| w == b"end_header\n")
        .unwrap()
        + 11;
    let header = String::from_utf8_lossy(&bytes[..header_end]).into_owned();
    let nan: Vec<u8> = if header.contains("property double x") {
        f64::NAN.to_le_bytes().to_vec()
    } else {
        f32::NAN.to_le_bytes().to_vec()
    };
    let big_endian = header.contains("binary_big_endian");
    let nan: Vec<u8> = if big_endian {
        nan.into_iter().rev().collect()
    } else {
        nan
    };
    bytes[header_end..header_end + nan.len()].copy_from_slice(&nan);
    std::fs::write(&frame, bytes).unwrap();
    let output = deformseg(&["segment", out.to_str().unwrap()]);
    assert_fails(&output, 1, "frame 6, vertex 0");

    let (_dir, folder) = frames();
    let frame = std::path::Path::new(&folder).join("creature-0005.obj");
    let text = std::fs::read_to_string(&frame).unwrap();
    let huge: String = text
        .lines()
        .map(|line| match line.strip_prefix("v ") {
            Some(rest) => {
                let scaled: Vec<String> = rest
                    .split_whitespace()
                    .map(|c| format!("{:e}", c.parse::<f64>().unwrap() * 1e300))
                    .collect();
                format!("v {}\n", scaled.join(" "))
            }
            None => format!("{line}\n"),
        })
        .collect();
    std::fs::write(&frame, huge).unwrap();
    // Green's strain squares the stretches: 1e300 overflows there.
    let output = deformseg(&["segment", &folder, "--strain", "green"]);
    assert_fails(&output, 1, "segmenting creature");
    assert!(
        stderr(&output).contains("strain is not finite"),
        "{}",
        stderr(&output)
    );
}

/// Regression: a folder that held one frame was one segment with a note that it was
/// "rounding of a rigid motion", and with `--method auto` notes of rigid parts too. Now one
/// note says the input has one frame, with either method.
#[test]
fn a_folder_of_one_frame_is_said_to_be_one_frame() {
    let (dir, folder) = frames();
    let single = dir.path().join("single");
    std::fs::create_dir(&single).unwrap();
    std::fs::copy(
        Path::new(&folder).join("creature-0007.obj"),
        single.join("creature-0007.obj"),
    )
    .unwrap();
    for method in ["paper", "auto"] {
        let output = deformseg(&["segment", single.to_str().unwrap(), "--method", method]);
        assert!(output.status.success(), "{}", stderr(&output));
        let notes = notes(&output);
        assert_eq!(
            notes,
            vec![
                "deformseg: note: the input has one frame: there is nothing to compare it \
                 with, so it is one segment"
                    .to_owned()
            ],
            "{method}"
        );
        assert!(
            String::from_utf8_lossy(&output.stdout).contains("\n1 segment (frames"),
            "{}",
            String::from_utf8_lossy(&output.stdout)
        );
    }
}

/// Regression: `evaluate` printed no notices at all, and its baselines cut a folder of one
/// frame copied ten times into pieces of rounding. Now each method's notice is printed once,
/// after the methods that gave it, every method gives one segment, and the JSON carries
/// the notices per method.
#[test]
fn evaluate_says_what_each_method_noticed() {
    let (dir, folder) = frames();
    let copies = dir.path().join("copies");
    std::fs::create_dir(&copies).unwrap();
    for index in 0..10 {
        let name = format!("frame-{index:02}.obj");
        std::fs::copy(
            Path::new(&folder).join("creature-0007.obj"),
            copies.join(name),
        )
        .unwrap();
    }
    let truth = dir.path().join("truth.json");
    std::fs::write(&truth, r#"{"boundaries": [0]}"#).unwrap();
    let (copies, truth) = (copies.to_str().unwrap(), truth.to_str().unwrap());
    let output = deformseg(&["evaluate", copies, "--truth", truth]);
    assert!(output.status.success(), "{}", stderr(&output));
    let notes = notes(&output);
    assert_eq!(notes.len(), 2, "{notes:?}");
    assert!(notes[0].starts_with(
        "deformseg: note: paper, pca, ppca, pca-both, pelt: no deformation: every strain"
    ));
    assert!(notes[1].starts_with("deformseg: note: auto: no deformation and no turning parts"));
    let table = String::from_utf8_lossy(&output.stdout);
    assert_eq!(table.matches("| [0] | 1.000").count(), 6, "{table}");
    let json = deformseg(&["evaluate", copies, "--truth", truth, "--json"]);
    let runs: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    for run in runs.as_array().unwrap() {
        assert_eq!(run["notices"].as_array().map(Vec::len), Some(1), "{run}");
    }
}
