//! The `deformseg` binary, run as a user would.

mod common;

use std::path::Path;
use std::process::{Command, Output};

fn deformseg(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_deformseg"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// The command failed, and its message says `text`.
fn assert_fails_with(output: &Output, text: &str) {
    assert!(!output.status.success(), "expected a failure");
    assert!(stderr(output).contains(text), "{}", stderr(output));
}

/// Runs `demo --out` into a fresh folder and returns it.
fn demo_folder(seed: u64) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("creature");
    let output = deformseg(&[
        "demo",
        "--seed",
        &seed.to_string(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    dir
}

#[test]
fn demo_reports_every_true_boundary_found_for_five_seeds() {
    for seed in 1..=5 {
        let output = deformseg(&["demo", "--seed", &seed.to_string()]);
        assert!(output.status.success(), "{}", stderr(&output));
        let text = stdout(&output);
        assert!(
            text.contains("all 7 true boundaries found within ±3 frames"),
            "seed {seed}:\n{text}"
        );
        assert!(text.contains("no extra boundaries"), "seed {seed}:\n{text}");
    }
}

/// The `truth.json` that `demo` wrote into `folder`.
fn truth_of(folder: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(folder.join("truth.json")).unwrap()).unwrap()
}

#[test]
fn segment_json_of_demo_output_matches_its_truth() {
    let dir = demo_folder(2);
    let folder = dir.path().join("creature");
    let truth = truth_of(&folder);
    let output = deformseg(&[
        "segment",
        folder.to_str().unwrap(),
        "--theta1",
        "0.6",
        "--json",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let json: serde_json::Value = serde_json::from_str(&stdout(&output)).unwrap();
    for key in [
        "frames",
        "triangles",
        "degenerate_triangles",
        "parameters",
        "segments",
        "boundaries",
    ] {
        assert!(json.get(key).is_some(), "missing {key}");
    }
    let parameters = &json["parameters"];
    for key in [
        "theta1",
        "theta2",
        "reference",
        "strain",
        "sigma",
        "rho",
        "max_dissimilarity",
    ] {
        assert!(parameters.get(key).is_some(), "missing parameters.{key}");
    }
    assert_eq!(parameters["reference"], 0);
    assert_eq!(parameters["strain"], "principal");
    let found: Vec<i64> = json["boundaries"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b.as_i64().unwrap())
        .collect();
    let expected: Vec<i64> = truth["boundaries"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b.as_i64().unwrap())
        .collect();
    assert_eq!(found.len(), expected.len(), "{found:?} vs {expected:?}");
    for (f, t) in found.iter().zip(&expected) {
        assert!((f - t).abs() <= 3, "{found:?} vs {expected:?}");
    }
    let first = &json["segments"][0];
    assert_eq!(first["start"], 0);
    assert!(
        first["first_file"]
            .as_str()
            .unwrap()
            .ends_with("creature-0001.obj")
    );
    let frames = json["frames"].as_i64().unwrap();
    let last = json["segments"].as_array().unwrap().last().unwrap();
    assert_eq!(last["end"].as_i64().unwrap(), frames - 1);
}

#[test]
fn table_lists_segments_with_their_first_file() {
    let dir = demo_folder(1);
    let folder = dir.path().join("creature");
    let output = deformseg(&["segment", folder.to_str().unwrap()]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert!(
        text.contains("segment  first  last  frames  first file"),
        "{text}"
    );
    assert!(text.contains("creature-0001.obj"), "{text}");
}

#[test]
fn output_file_is_written_and_never_over_an_input() {
    let dir = demo_folder(3);
    let folder = dir.path().join("creature");
    let result = dir.path().join("result.json");
    let output = deformseg(&[
        "segment",
        folder.to_str().unwrap(),
        "--output",
        result.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let written: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&result).unwrap()).unwrap();
    assert_eq!(written["boundaries"][0], 0);

    let frame = folder.join("creature-0002.obj");
    let before = std::fs::read(&frame).unwrap();
    let output = deformseg(&[
        "segment",
        folder.to_str().unwrap(),
        "--output",
        frame.to_str().unwrap(),
    ]);
    assert_fails_with(&output, "refusing to overwrite an input");
    assert_eq!(std::fs::read(&frame).unwrap(), before);
}

#[test]
fn explicit_file_list_and_reference_choices_work() {
    let dir = demo_folder(4);
    let folder = dir.path().join("creature");
    let files: Vec<String> = (1..=30)
        .map(|i| {
            folder
                .join(format!("creature-{i:04}.obj"))
                .display()
                .to_string()
        })
        .collect();
    let mut args: Vec<&str> = vec!["segment", "--json", "--reference", "5"];
    args.extend(files.iter().map(String::as_str));
    let output = deformseg(&args);
    assert!(output.status.success(), "{}", stderr(&output));
    let json: serde_json::Value = serde_json::from_str(&stdout(&output)).unwrap();
    assert_eq!(json["frames"], 30);
    assert_eq!(json["parameters"]["reference"], 5);

    let rest = folder.join("creature-0001.obj");
    let output = deformseg(&[
        "segment",
        folder.to_str().unwrap(),
        "--json",
        "--reference",
        rest.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let json: serde_json::Value = serde_json::from_str(&stdout(&output)).unwrap();
    assert_eq!(json["parameters"]["reference"], rest.to_str().unwrap());
}

#[test]
fn bad_input_and_parameters_fail_with_a_message_naming_them() {
    let dir = demo_folder(5);
    let folder = dir.path().join("creature");
    let folder_text = folder.to_str().unwrap();

    let output = deformseg(&["segment", folder_text, "--theta1", "1.5"]);
    assert_fails_with(&output, "theta1");

    let output = deformseg(&["segment", folder_text, "--reference", "100000"]);
    assert_fails_with(&output, "reference frame 100000");

    let broken = folder.join("creature-0007.obj");
    let mut text = std::fs::read_to_string(&broken).unwrap();
    text = text.replacen("v ", "v oops ", 1);
    std::fs::write(&broken, text).unwrap();
    let output = deformseg(&["segment", folder_text]);
    assert!(!output.status.success());
    let message = stderr(&output);
    assert!(message.contains("creature-0007.obj:1:"), "{message}");

    let output = deformseg(&[
        "segment",
        Path::new(folder_text).join("missing").to_str().unwrap(),
    ]);
    assert_fails_with(&output, "missing");
}

#[test]
fn help_explains_every_flag_with_its_default() {
    let output = deformseg(&["segment", "--help"]);
    let text = stdout(&output);
    for flag in [
        "--theta1",
        "--theta2",
        "--reference",
        "--strain",
        "--sigma",
        "--json",
        "--output",
    ] {
        assert!(text.contains(flag), "{flag} missing from:\n{text}");
    }
    assert!(
        text.contains("[default: 0.8]") && text.contains("[default: 0.02]"),
        "{text}"
    );
    assert!(
        text.contains("[default: principal]") && text.contains("[default: 0]"),
        "{text}"
    );
    let output = deformseg(&["demo", "--help"]);
    let text = stdout(&output);
    assert!(
        text.contains("--seed") && text.contains("[default: 1]") && text.contains("--out"),
        "{text}"
    );
}

#[test]
fn json_is_byte_identical_whatever_the_threads_and_the_path() {
    let dir = demo_folder(6);
    let folder = dir.path().join("creature");
    let run = |threads: &str, matrices: &str| {
        let output = Command::new(env!("CARGO_BIN_EXE_deformseg"))
            .env("RAYON_NUM_THREADS", threads)
            .args([
                "segment",
                folder.to_str().unwrap(),
                "--json",
                "--theta1",
                "0.6",
            ])
            .args(["--compute", matrices])
            .output()
            .unwrap();
        assert!(output.status.success(), "{}", stderr(&output));
        output.stdout
    };
    let reference = run("1", "dense");
    assert!(!reference.is_empty());
    for (threads, matrices) in [("2", "dense"), ("1", "banded"), ("2", "banded")] {
        assert!(
            run(threads, matrices) == reference,
            "{threads} threads, {matrices}: the JSON differs"
        );
    }
}

#[test]
fn memory_budget_accepts_units_and_rejects_nonsense() {
    let dir = demo_folder(7);
    let folder = dir.path().join("creature");
    let folder = folder.to_str().unwrap();
    // 3 MiB holds this creature's strains (2.3 MiB) but would not hold large matrices.
    let output = deformseg(&["segment", folder, "--json", "--memory-budget", "3M"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let output = deformseg(&["segment", folder, "--memory-budget", "lots"]);
    assert_fails_with(&output, "--memory-budget");
}

/// `demo --out DIR` leaves truth.json beside its frames and says to segment DIR; `evaluate
/// DIR` then asked for --truth. It now reads that file, with a note naming it; a --truth
/// given wins, and without either a folder of frames is still refused.
#[test]
fn evaluate_reads_the_truth_json_beside_the_input() {
    let dir = demo_folder(8);
    let folder = dir.path().join("creature");
    let (folder_text, truth) = (folder.to_str().unwrap(), folder.join("truth.json"));
    let found = deformseg(&["evaluate", folder_text, "--methods", "paper", "--json"]);
    assert!(found.status.success(), "{}", stderr(&found));
    let named = format!("the truth is {}, found beside the input", truth.display());
    assert!(stderr(&found).contains(&named), "{}", stderr(&found));
    let given = deformseg(&[
        "evaluate",
        folder_text,
        "--truth",
        truth.to_str().unwrap(),
        "--methods",
        "paper",
        "--json",
    ]);
    let scores = |output: &std::process::Output| {
        let rows: serde_json::Value = serde_json::from_str(&stdout(output)).unwrap();
        (rows[0]["boundaries"].clone(), rows[0]["scores"].clone())
    };
    assert_eq!(scores(&found), scores(&given));
    assert!(!stderr(&given).contains("found beside the input"));
    std::fs::remove_file(&truth).unwrap();
    let missing = deformseg(&["evaluate", folder_text, "--methods", "paper"]);
    assert_fails_with(&missing, "--truth is needed");
}

#[test]
fn evaluate_scores_every_method_against_the_demo_truth() {
    let dir = demo_folder(8);
    let folder = dir.path().join("creature");
    let truth = folder.join("truth.json");
    let output = deformseg(&[
        "evaluate",
        folder.to_str().unwrap(),
        "--truth",
        truth.to_str().unwrap(),
        "--theta1",
        "0.6",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    for method in [
        "| paper |",
        "| pca |",
        "| ppca |",
        "| pca-both |",
        "| pelt |",
    ] {
        assert!(text.contains(method), "{method} missing:\n{text}");
    }
    let output = deformseg(&[
        "evaluate",
        folder.to_str().unwrap(),
        "--truth",
        truth.to_str().unwrap(),
        "--theta1",
        "0.6",
        "--methods",
        "paper,pelt",
        "--json",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let json: serde_json::Value = serde_json::from_str(&stdout(&output)).unwrap();
    let rows = json.as_array().unwrap();
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[0]["method"], "paper");
    assert_eq!(rows[0]["scores"]["f1"], 1.0);
    assert_eq!(rows[1]["method"], "pelt");
}

/// As `evaluate`, `fit-theta` without --truth reads each input's truth.json beside it, and
/// refuses (a usage error) an input that has none, naming it.
#[test]
fn fit_theta_reads_the_truth_json_beside_each_input() {
    let dir = demo_folder(9);
    let folder = dir.path().join("creature");
    let folder_text = folder.to_str().unwrap();
    let truth = folder.join("truth.json");
    let found = deformseg(&["fit-theta", folder_text, "--json"]);
    assert!(found.status.success(), "{}", stderr(&found));
    assert!(stderr(&found).contains(&format!("the truths are {}", truth.display())));
    let given = deformseg(&[
        "fit-theta",
        folder_text,
        "--truth",
        truth.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(stdout(&found), stdout(&given));
    std::fs::remove_file(&truth).unwrap();
    let missing = deformseg(&["fit-theta", folder_text]);
    assert_eq!(missing.status.code(), Some(2), "{}", stderr(&missing));
    assert!(
        stderr(&missing).contains("no truth.json beside it"),
        "{}",
        stderr(&missing)
    );
}

#[test]
fn fit_theta_finds_an_interval_that_recovers_the_truth() {
    let dir = demo_folder(9);
    let folder = dir.path().join("creature");
    let truth = folder.join("truth.json");
    let plot = dir.path().join("f1.png");
    let output = deformseg(&[
        "fit-theta",
        folder.to_str().unwrap(),
        "--truth",
        truth.to_str().unwrap(),
        "--json",
        "--plot",
        plot.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let (width, height, _) = read_png(&plot);
    assert_eq!((width, height), (720, 360));
    let json: serde_json::Value = serde_json::from_str(&stdout(&output)).unwrap();
    assert_eq!(json["f1"], 1.0, "{json}");
    let (low, high) = (
        json["best"][0].as_f64().unwrap(),
        json["best"][1].as_f64().unwrap(),
    );
    assert!(low < high && high <= 1.0);
    // The middle of the interval, given back to `segment`, reproduces the truth.
    let theta = format!("{}", 0.5 * (low + high));
    let output = deformseg(&[
        "evaluate",
        folder.to_str().unwrap(),
        "--truth",
        truth.to_str().unwrap(),
        "--methods",
        "paper",
        "--json",
        "--theta1",
        &theta,
    ]);
    let rows: serde_json::Value = serde_json::from_str(&stdout(&output)).unwrap();
    assert_eq!(rows[0]["scores"]["f1"], 1.0);

    let output = deformseg(&[
        "fit-theta",
        folder.to_str().unwrap(),
        "--truth",
        truth.to_str().unwrap(),
        truth.to_str().unwrap(),
    ]);
    assert_fails_with(&output, "one truth file per input");
}

#[test]
fn segment_runs_baselines_and_auto_theta1() {
    let dir = demo_folder(10);
    let folder = dir.path().join("creature");
    let folder = folder.to_str().unwrap();
    for method in ["pca", "ppca", "pca-both", "pelt"] {
        let output = deformseg(&["segment", folder, "--method", method, "--json"]);
        assert!(output.status.success(), "{method}: {}", stderr(&output));
        let json: serde_json::Value = serde_json::from_str(&stdout(&output)).unwrap();
        assert_eq!(json["method"], method);
        assert_eq!(json["boundaries"][0], 0);
        assert!(json.get("parameters").is_none());
    }
    let output = deformseg(&[
        "segment",
        folder,
        "--method",
        "pca",
        "--features",
        "positions",
        "--json",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let output = deformseg(&["segment", folder, "--theta1", "auto", "--json"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let json: serde_json::Value = serde_json::from_str(&stdout(&output)).unwrap();
    let theta1 = json["parameters"]["theta1"].as_f64().unwrap();
    assert!(theta1 > 0.0 && theta1 <= 1.0, "{theta1}");
    assert_eq!(json["method"], "paper");
}

/// Decodes an RGB PNG: (width, height, pixels).
fn read_png(path: &Path) -> (usize, usize, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut pixels = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut pixels).unwrap();
    (info.width as usize, info.height as usize, pixels)
}

#[test]
fn heatmap_outlines_segments_and_matrices_load_as_npz() {
    let dir = demo_folder(11);
    let folder = dir.path().join("creature");
    let picture = dir.path().join("heat.png");
    let archive = dir.path().join("matrices.npz");
    let output = deformseg(&[
        "segment",
        folder.to_str().unwrap(),
        "--theta1",
        "0.6",
        "--json",
        "--heatmap",
        picture.to_str().unwrap(),
        "--matrices",
        archive.to_str().unwrap(),
        "--strains",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let json: serde_json::Value = serde_json::from_str(&stdout(&output)).unwrap();
    let frames = json["frames"].as_u64().unwrap() as usize;
    let (width, height, pixels) = read_png(&picture);
    // Two square panels of 600 / M pixels a frame (2 here), a colour bar, margins.
    let cell = 600 / frames;
    assert!(
        width > 2 * cell * frames + 100 && height > cell * frames + 100,
        "{width} × {height}"
    );
    let pixel = |x: usize, y: usize| &pixels[(y * width + x) * 3..(y * width + x) * 3 + 3];
    // The second segment's square on the D_f panel (which starts at x = 90, y = 70): its
    // top edge is white, its interior is not.
    let segment = &json["segments"][1];
    let (start, end) = (
        segment["start"].as_u64().unwrap() as usize,
        segment["end"].as_u64().unwrap() as usize,
    );
    let (x0, y0) = (90 + start * cell, 70 + start * cell);
    let middle = 90 + (start + end) / 2 * cell;
    assert_eq!(pixel(middle, y0), &[255, 255, 255], "boundary pixel");
    let inside = pixel(middle, 70 + (start + end) / 2 * cell);
    assert_ne!(inside, &[255, 255, 255], "interior pixel");
    assert_ne!(pixel(x0 + 3, y0 + 3), pixel(x0, y0));

    let bytes = std::fs::read(&archive).unwrap();
    assert_eq!(&bytes[..2], b"PK");
    for name in [
        "frame_dissimilarity.npy",
        "within_segment.npy",
        "strains.npy",
    ] {
        let needle = name.as_bytes();
        assert!(
            bytes.windows(needle.len()).any(|w| w == needle),
            "{name} missing"
        );
    }
    // Uncompressed arrays: 2 M² f64 matrices and M N f32 strains at least.
    let triangles = json["triangles"].as_u64().unwrap() as usize;
    assert!(bytes.len() > 2 * frames * frames * 8 + frames * triangles * 4);
    // The library keeps upper triangles; the file holds the full symmetric matrices.
    for name in ["frame_dissimilarity.npy", "within_segment.npy"] {
        let matrix = stored_matrix(&bytes, name, frames);
        assert!(matrix[(frames - 1) * frames] > 0.0, "{name}: lower corner");
        for p in 0..frames {
            for q in 0..frames {
                assert_eq!(
                    matrix[p * frames + q],
                    matrix[q * frames + p],
                    "{name} ({p}, {q})"
                );
            }
        }
    }
}

/// The M × M float64 values of the array `name` in an uncompressed .npz archive: the data
/// after the first `.npy` header that follows the entry's name.
fn stored_matrix(archive: &[u8], name: &str, frames: usize) -> Vec<f64> {
    let find = |needle: &[u8], from: usize| {
        from + archive[from..]
            .windows(needle.len())
            .position(|w| w == needle)
            .unwrap_or_else(|| panic!("{name}: {needle:?} not found"))
    };
    let magic = find(b"\x93NUMPY", find(name.as_bytes(), 0));
    let header = u16::from_le_bytes([archive[magic + 8], archive[magic + 9]]) as usize;
    let data = &archive[magic + 10 + header..][..frames * frames * 8];
    data.chunks_exact(8)
        .map(|b| f64::from_le_bytes(b.try_into().unwrap()))
        .collect()
}

#[test]
fn report_works_in_a_real_browser() {
    let browser = std::env::var("CHROMIUM").unwrap_or_else(|_| "/usr/bin/chromium".to_owned());
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/browser/report.mjs");
    let modules =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/browser/node_modules/playwright-core");
    let node = Command::new("node").arg("--version").output();
    let missing: Vec<&str> = [
        (!Path::new(&browser).exists()).then_some("chromium (apt-get install chromium)"),
        node.is_err().then_some("node"),
        (!modules.exists())
            .then_some("playwright-core (npm ci --prefix crates/deformseg-cli/tests/browser)"),
    ]
    .into_iter()
    .flatten()
    .collect();
    if !missing.is_empty() {
        let message = format!("NO BROWSER TEST: missing {}", missing.join(", "));
        assert!(
            std::env::var("CI").is_err(),
            "{message}; .ci/run installs them"
        );
        common::skipped("report_works_in_a_real_browser", &message);
        return;
    }
    let dir = demo_folder(12);
    let folder = dir.path().join("creature");
    let folder = folder.to_str().unwrap().to_owned();
    // The paper's method and the automatic one write the same report; a glTF's has its clips.
    let mut cases = vec![
        ("paper", folder.clone(), ["--theta1", "0.6"]),
        ("auto", folder, ["--method", "auto"]),
    ];
    if let Some(robot) = shared_robot("report_works_in_a_real_browser (its glTF case)") {
        cases.push(("gltf", robot, ["--method", "auto"]));
    }
    for (name, input, method) in cases {
        let report = dir.path().join(format!("report-{name}.html"));
        let mut args = vec!["segment", input.as_str()];
        args.extend(method);
        args.extend(["--report", report.to_str().unwrap()]);
        let output = deformseg(&args);
        assert!(output.status.success(), "{}", stderr(&output));
        let html = std::fs::read_to_string(&report).unwrap();
        assert!(
            !html.contains("http://") && !html.contains("https://"),
            "the report must not reach the network"
        );
        // The automatic method's stages are not the pictures': its whole time is given.
        assert_eq!(
            html.contains("the method, whole"),
            name != "paper",
            "{name}"
        );
        let artefacts =
            Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("report-screenshots-{name}"));
        std::fs::create_dir_all(&artefacts).unwrap();
        let run = Command::new("node")
            .arg(&script)
            .arg(&report)
            .arg(&artefacts)
            .env("CHROMIUM", &browser)
            .output()
            .unwrap();
        let result = stdout(&run);
        assert!(
            run.status.success(),
            "{name}: browser checks failed: {result}\n{}",
            stderr(&run)
        );
        let checks: serde_json::Value =
            serde_json::from_str(result.lines().last().unwrap()).unwrap();
        for (check, passed) in checks["checks"].as_object().unwrap() {
            assert_eq!(passed, true, "{name}: {check} failed: {result}");
        }
        assert!(artefacts.join("report-start.png").exists());
        println!("screenshots in {}", artefacts.display());
    }
}

#[test]
fn automatic_method_draws_its_segments_on_the_paper_matrices() {
    let dir = demo_folder(14);
    let folder = dir.path().join("creature");
    let path = |name: &str| dir.path().join(name).to_str().unwrap().to_owned();
    let (report, heatmap, matrices) = (path("auto.html"), path("auto.png"), path("auto.npz"));
    let output = deformseg(&[
        "segment",
        folder.to_str().unwrap(),
        "--method",
        "auto",
        "--json",
        "--report",
        &report,
        "--heatmap",
        &heatmap,
        "--matrices",
        &matrices,
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let json: serde_json::Value = serde_json::from_str(&stdout(&output)).unwrap();
    let frames = json["frames"].as_u64().unwrap() as usize;
    // The report embeds the automatic method's segments, strengths and choices.
    let html = std::fs::read_to_string(&report).unwrap();
    let data = embedded_data(&html);
    assert_eq!(data["segments"], json["segments"]);
    assert_eq!(data["strengths"], json["strengths"]);
    assert_eq!(data["auto"], json["auto"]);
    assert!(
        data["parameters"].is_null(),
        "no θ1 or ρ for the automatic method"
    );
    // The heatmap is the paper's picture of that size.
    let png = std::fs::read(&heatmap).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    // The matrices are D_f and D_s of M frames.
    let archive = std::fs::read(&matrices).unwrap();
    let shape = format!("'shape': ({frames}, {frames})");
    assert!(
        archive.windows(shape.len()).any(|w| w == shape.as_bytes()),
        "no {shape} in the archive"
    );
    // Baselines have no matrices to draw.
    let output = deformseg(&[
        "segment",
        folder.to_str().unwrap(),
        "--method",
        "pelt",
        "--heatmap",
        &heatmap,
    ]);
    assert_fails_with(&output, "use --method paper or auto");
    assert_eq!(output.status.code(), Some(2), "a usage error");
    // Matrices over the budget are refused before the automatic method runs.
    let long = dir.path().join("long");
    let made = deformseg(&[
        "demo",
        "--frames",
        "2000",
        "--triangles",
        "20",
        "--out",
        long.to_str().unwrap(),
    ]);
    assert!(made.status.success(), "{}", stderr(&made));
    let output = deformseg(&[
        "segment",
        long.to_str().unwrap(),
        "--method",
        "auto",
        "--heatmap",
        &heatmap,
        "--memory-budget",
        "10MB",
    ]);
    assert_fails_with(&output, "the dense matrices D_f and D_s of 2000 frames");
    assert_fails_with(&output, "with --method auto draw them");
    assert!(
        !stderr(&output).contains("segmenting"),
        "refused before segmenting"
    );
}

/// The JSON data a report embeds (its `<script id="data">`).
fn embedded_data(html: &str) -> serde_json::Value {
    let opening = r#"<script id="data" type="application/json">"#;
    let start = html.find(opening).expect("the report embeds its data") + opening.len();
    let end = start
        + html[start..]
            .find("</script>")
            .expect("the data's script ends");
    serde_json::from_str(&html[start..end].replace("<\\/", "</")).unwrap()
}

#[test]
fn report_fits_its_size_limit_by_subsampling_frames() {
    let dir = demo_folder(13);
    let folder = dir.path().join("creature");
    let report = dir.path().join("small.html");
    let output = deformseg(&[
        "segment",
        folder.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
        "--report-max-mb",
        "1",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let html = std::fs::read_to_string(&report).unwrap();
    assert!(html.len() <= 1_000_000, "{} bytes", html.len());
    assert!(
        html.contains("frames are embedded (every"),
        "no notice of the subsampling"
    );
    assert!(html.contains("quantised to 16 bits"));

    let output = deformseg(&[
        "segment",
        folder.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
        "--compute",
        "banded",
    ]);
    assert_fails_with(&output, "leave out --compute banded");
    assert_eq!(output.status.code(), Some(2), "a usage error");
}

/// The JSON of `segment INPUT --method auto --json` with `extra` options, which must succeed.
fn auto_json(input: &str, extra: &[&str]) -> serde_json::Value {
    let mut args = vec!["segment", input, "--method", "auto", "--json"];
    args.extend_from_slice(extra);
    let output = deformseg(&args);
    assert!(output.status.success(), "{}", stderr(&output));
    serde_json::from_str(&stdout(&output)).unwrap()
}

/// The shared RobotExpressive.glb's path, or `None` with `test`'s skip recorded when
/// `../shared` is absent.
fn shared_robot(test: &str) -> Option<String> {
    let robot = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/gltf/RobotExpressive.glb");
    if robot.is_file() {
        return Some(robot.to_str().unwrap().to_owned());
    }
    let why = format!(
        "{} is absent (a fresh clone has no ../shared)",
        robot.display()
    );
    common::skipped(test, &why);
    None
}

#[test]
fn a_robot_of_rigid_parts_is_segmented_on_the_rotation_unless_strain_is_named() {
    let test = "a_robot_of_rigid_parts_is_segmented_on_the_rotation_unless_strain_is_named";
    let Some(robot) = shared_robot(test) else {
        return;
    };
    let robot = robot.as_str();
    let descriptor_of = |extra: &[&str]| {
        let json = auto_json(robot, extra);
        // `notices` is left out when there is none.
        let rigid = json
            .get("notices")
            .and_then(|n| n.as_array())
            .is_some_and(|n| {
                n.iter()
                    .any(|n| n.as_str().unwrap().contains("rigid parts"))
            });
        (
            json["auto"]["descriptor"].as_str().unwrap().to_owned(),
            rigid,
        )
    };
    assert_eq!(descriptor_of(&[]), ("rotation".to_owned(), true));
    assert_eq!(
        descriptor_of(&["--descriptor", "strain"]),
        ("strain".to_owned(), false)
    );
}

#[test]
fn boundaries_that_do_not_pay_the_penalty_are_said_to_be_dropped() {
    let test = "boundaries_that_do_not_pay_the_penalty_are_said_to_be_dropped";
    let Some(robot) = shared_robot(test) else {
        return;
    };
    // RobotExpressive's 14 clips back to back: folding their short segments leaves
    // boundaries between stretches alike, which step 5 drops.
    let robot = robot.as_str();
    let json = auto_json(robot, &[]);
    assert_eq!(json["auto"]["unpaid_boundaries"], true);
    let dropped = json["auto"]["dropped_unpaid"].as_u64().unwrap();
    assert!(dropped > 0, "{}", json["auto"]);
    let output = deformseg(&["segment", robot, "--method", "auto"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let noun = if dropped == 1 {
        "boundary"
    } else {
        "boundaries"
    };
    let said = format!("{dropped} {noun} dropped after the transitions were folded");
    assert!(stdout(&output).contains(&said), "{}", stdout(&output));
    let json = auto_json(robot, &["--auto-without", "unpaid"]);
    assert_eq!(json["auto"]["unpaid_boundaries"], false);
    assert_eq!(json["auto"]["dropped_unpaid"], 0);
    assert_eq!(json["auto"]["without"], serde_json::json!(["unpaid"]));
}

#[test]
fn automatic_method_json_carries_strengths_and_its_choices() {
    let dir = demo_folder(3);
    let folder = dir.path().join("creature");
    let truth = truth_of(&folder);
    let output = deformseg(&[
        "segment",
        folder.to_str().unwrap(),
        "--method",
        "auto",
        "--json",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let json: serde_json::Value = serde_json::from_str(&stdout(&output)).unwrap();
    assert_eq!(json["method"], "auto");
    assert!(json.get("parameters").is_none(), "θ1 and ρ are the paper's");
    let boundaries = json["boundaries"].as_array().unwrap();
    let strengths = json["strengths"].as_array().unwrap();
    assert_eq!(strengths.len(), boundaries.len());
    assert!(strengths[0].is_null(), "frame 0 is no change");
    assert!(strengths[1..].iter().all(|s| s.as_f64().unwrap() >= 0.0));
    let auto = &json["auto"];
    for key in [
        "descriptor",
        "embedding",
        "kernel",
        "bandwidth",
        "penalty",
        "max_segments",
        "chosen_segments",
        "decimation",
    ] {
        assert!(auto.get(key).is_some(), "missing auto.{key}");
    }
    let found: Vec<i64> = boundaries.iter().map(|b| b.as_i64().unwrap()).collect();
    let expected: Vec<i64> = truth["boundaries"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b.as_i64().unwrap())
        .collect();
    let matched = expected
        .iter()
        .filter(|t| found.iter().any(|f| (f - *t).abs() <= 3))
        .count();
    assert!(matched + 1 >= expected.len(), "{found:?} vs {expected:?}");
    // The table shows the strengths, and (since session 36; the paper's method alone had a
    // time line) how long the method took.
    let output = deformseg(&["segment", folder.to_str().unwrap(), "--method", "auto"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let table = stdout(&output);
    assert!(
        table.contains("segment  first  last  frames  strength  first file"),
        "{table}"
    );
    let time = table.lines().last().unwrap();
    assert!(
        time.starts_with("time: ")
            && time.ends_with("the whole method (reading and measuring the frames included)"),
        "{table}"
    );
}

#[test]
fn auto_penalty_is_refused_with_other_methods_and_bad_values() {
    let dir = demo_folder(1);
    let folder = dir.path().join("creature");
    let folder = folder.to_str().unwrap();
    let output = deformseg(&["segment", folder, "--auto-penalty", "2"]);
    assert_eq!(output.status.code(), Some(2));
    assert_fails_with(&output, "--method paper does not use it");
    let output = deformseg(&["segment", folder, "--method", "auto", "--auto-penalty=-1"]);
    assert_eq!(output.status.code(), Some(2));
    assert_fails_with(&output, "positive number of frames or `slope`");
    let output = deformseg(&[
        "segment",
        folder,
        "--method",
        "auto",
        "--auto-penalty",
        "slope",
        "--json",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let json: serde_json::Value = serde_json::from_str(&stdout(&output)).unwrap();
    assert_eq!(json["auto"]["penalty"], "slope-ach");
}

#[test]
fn auto_smoothing_is_refused_with_other_methods_and_says_in_the_json_what_was_smoothed() {
    // A face: its boundaries come from the first pass, whose frames are smoothed.
    let dir = tempfile::tempdir().unwrap();
    let face = deformseg::synth::face::Face::new(&deformseg::synth::face::FaceConfig {
        seed: 3005,
        frames: 300,
        ..Default::default()
    });
    let format = deformseg::io::mesh_file::MeshFormat::Obj;
    deformseg::io::mesh_files::write_folder(&face, dir.path(), "f", format, true).unwrap();
    let folder = dir.path().to_str().unwrap();
    let output = deformseg(&["segment", folder, "--auto-smoothing", "2"]);
    assert_eq!(output.status.code(), Some(2));
    assert_fails_with(&output, "--auto-smoothing is --method auto's");
    let passes = |extra: &[&str]| {
        let json = auto_json(folder, extra);
        assert_eq!(json["auto"]["through_rest"], true, "{extra:?}");
        // A face's boundaries are the first pass's: none moved to a blend's middle.
        assert_eq!(json["auto"]["moved_to_blend_middles"], 0, "{extra:?}");
        json["auto"]["smoothing_passes"].as_u64().unwrap()
    };
    assert_eq!(passes(&[]), 8);
    assert_eq!(passes(&["--auto-smoothing", "3"]), 3);
    assert_eq!(passes(&["--auto-smoothing", "0"]), 0);
}

#[test]
fn a_creature_s_boundaries_in_long_blends_are_said_to_be_moved_to_their_middles() {
    // 120 fps, transitions of 60 frames: the second pass's boundaries move to the blends'
    // middles, and both the JSON and the text say how many.
    let dir = tempfile::tempdir().unwrap();
    let creature = deformseg::synth::Animation::new(&deformseg::synth::SynthConfig {
        seed: 602,
        frame_rate: 120.0,
        transition_frames: 15,
        sides: 8,
        rings_per_bone: 3,
        ..Default::default()
    });
    let format = deformseg::io::mesh_file::MeshFormat::Obj;
    deformseg::io::mesh_files::write_folder(&creature, dir.path(), "f", format, true).unwrap();
    let folder = dir.path().to_str().unwrap();
    let json = auto_json(folder, &[]);
    assert_eq!(json["auto"]["blend_placement"], true);
    let moved = json["auto"]["moved_to_blend_middles"].as_u64().unwrap();
    assert!(moved > 0, "{}", json["auto"]);
    let output = deformseg(&["segment", folder, "--method", "auto"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let noun = if moved == 1 { "boundary" } else { "boundaries" };
    let said = format!("{moved} {noun} moved to the middle of the blend");
    assert!(stdout(&output).contains(&said), "{}", stdout(&output));
    // Without step 11 none moves, and the JSON says which steps were left out.
    let json = auto_json(folder, &["--auto-without", "blends"]);
    assert_eq!(json["auto"]["blend_placement"], false);
    assert_eq!(json["auto"]["moved_to_blend_middles"], 0);
    assert_eq!(json["auto"]["without"], serde_json::json!(["blends"]));
}

/// An OBJ folder of the development side's creature (the corpus's development split or the
/// wider development side) whose name starts with `name`.
fn development_creature_folder(name: &str) -> tempfile::TempDir {
    use deformseg::evaluation::corpus::{Generator, corpus, wider_development};
    let entry = corpus()
        .into_iter()
        .chain(wider_development())
        .find(|e| e.name.starts_with(name))
        .unwrap_or_else(|| panic!("the development side has {name}"));
    let Generator::Creature(config) = entry.generator else {
        panic!("{name} is a creature");
    };
    let creature = deformseg::synth::Animation::new(&config);
    let dir = tempfile::tempdir().unwrap();
    let format = deformseg::io::mesh_file::MeshFormat::Obj;
    deformseg::io::mesh_files::write_folder(&creature, dir.path(), "f", format, true).unwrap();
    dir
}

#[test]
fn a_creature_s_held_arm_and_its_wave_are_said_to_be_split() {
    // The development split's biped seed 10: its arm raises and holds, then waves. Step 12
    // splits the segment the kernel joins them in, and the JSON and the text say so.
    let dir = development_creature_folder("Biped seed 10,");
    let folder = dir.path().to_str().unwrap();
    let json = auto_json(folder, &[]);
    assert_eq!(json["auto"]["hold_oscillation"], true);
    assert_eq!(json["auto"]["split_at_oscillations"], 1, "{}", json["auto"]);
    let output = deformseg(&["segment", folder, "--method", "auto"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let said = "1 segment split where an oscillation begins or ends beside a hold";
    assert!(stdout(&output).contains(said), "{}", stdout(&output));
    let json = auto_json(folder, &["--auto-without", "hold-oscillation"]);
    assert_eq!(json["auto"]["hold_oscillation"], false);
    assert_eq!(json["auto"]["split_at_oscillations"], 0);
    assert_eq!(
        json["auto"]["without"],
        serde_json::json!(["hold-oscillation"])
    );
}

#[test]
fn a_creature_s_nod_after_a_hold_is_said_to_be_placed_from_the_hold_s_edge() {
    // The wider development side's biped seed 233: a held bow, then a nod. Step 13 moves
    // the boundary on the first nod back to the blend's middle, and the JSON and the text
    // say so.
    let dir = development_creature_folder("Biped seed 233,");
    let folder = dir.path().to_str().unwrap();
    let json = auto_json(folder, &[]);
    assert_eq!(json["auto"]["hold_edge_placement"], true);
    let moved = json["auto"]["moved_from_hold_edges"].as_u64().unwrap();
    assert!(moved > 0, "{}", json["auto"]);
    let output = deformseg(&["segment", folder, "--method", "auto"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let noun = if moved == 1 { "boundary" } else { "boundaries" };
    let said = format!("{moved} {noun} placed from the edge of the hold beside them");
    assert!(stdout(&output).contains(&said), "{}", stdout(&output));
    let json = auto_json(folder, &["--auto-without", "hold-edges"]);
    assert_eq!(json["auto"]["hold_edge_placement"], false);
    assert_eq!(json["auto"]["moved_from_hold_edges"], 0);
    assert_eq!(json["auto"]["without"], serde_json::json!(["hold-edges"]));
}

#[test]
fn auto_without_leaves_out_the_steps_it_names_and_refuses_others() {
    let dir = demo_folder(14);
    let folder = dir.path().join("creature");
    let folder = folder.to_str().unwrap();
    let shipped = auto_json(folder, &[]);
    assert_eq!(shipped["auto"]["without"], serde_json::json!([]));
    assert_eq!(shipped["auto"]["descriptor"], "strain+rotation");
    // Without step 7's rotation, the second pass reads strain alone; the order given does
    // not matter, and the JSON lists the steps in the method's order.
    let json = auto_json(folder, &["--auto-without", "blends,second-pass-rotation"]);
    assert_eq!(json["auto"]["descriptor"], "strain");
    let both = serde_json::json!(["second-pass-rotation", "blends"]);
    assert_eq!(json["auto"]["without"], both);
    let repeated = [
        "--auto-without",
        "second-pass-rotation",
        "--auto-without",
        "blends",
    ];
    assert_eq!(auto_json(folder, &repeated)["auto"]["without"], both);
    // Without step 7's choice, the second pass stays on strain and the rotation.
    let json = auto_json(folder, &["--auto-without", "strain-when-stronger"]);
    assert_eq!(json["auto"]["descriptor"], "strain+rotation");
    assert_eq!(
        json["auto"]["without"],
        serde_json::json!(["strain-when-stronger"])
    );
    let output = deformseg(&[
        "segment",
        folder,
        "--method",
        "auto",
        "--auto-without",
        "fold",
    ]);
    assert_eq!(output.status.code(), Some(2));
    assert_fails_with(
        &output,
        "expected one of rigid-parts, unpaid, rest, second-pass-rotation",
    );
    let output = deformseg(&["segment", folder, "--auto-without", "rest"]);
    assert_eq!(output.status.code(), Some(2));
    assert_fails_with(&output, "--auto-without is --method auto's");
}

/// Regression: `--strains` stored every kind's values under a shape of M × N, so with
/// strain+rotation (N strains and 3N rotation components a frame) the array did not hold
/// its data; and the report coloured by whole frame vectors indexed as if of N values.
#[test]
fn strains_of_every_kind_keep_their_width_and_the_report_one_size_per_triangle() {
    let dir = demo_folder(14);
    let folder = dir.path().join("creature");
    let archive = dir.path().join("matrices.npz");
    let report = dir.path().join("report.html");
    let output = deformseg(&[
        "segment",
        folder.to_str().unwrap(),
        "--theta1",
        "0.6",
        "--descriptor",
        "strain+rotation",
        "--json",
        "--matrices",
        archive.to_str().unwrap(),
        "--strains",
        "--report",
        report.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let json: serde_json::Value = serde_json::from_str(&stdout(&output)).unwrap();
    let frames = json["frames"].as_u64().unwrap() as usize;
    let triangles = json["triangles"].as_u64().unwrap() as usize;
    let bytes = std::fs::read(&archive).unwrap();
    let shape = format!("'shape': ({frames}, {}),", 4 * triangles);
    assert!(
        bytes.windows(shape.len()).any(|w| w == shape.as_bytes()),
        "no {shape} in the archive"
    );
    // One byte per triangle and embedded frame, base64: 4 characters per 3 bytes.
    let html = std::fs::read_to_string(&report).unwrap();
    let start = html.find("\"strains\":\"").unwrap() + "\"strains\":\"".len();
    let length = html[start..].find('"').unwrap();
    assert_eq!(length, 4 * (frames * triangles).div_ceil(3));
}
