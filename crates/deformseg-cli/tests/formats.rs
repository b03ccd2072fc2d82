//! `info`, `convert` and `segment` on every format, as a user would run them.

mod common;

use std::path::Path;
use std::process::{Command, Output};

fn deformseg(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_deformseg"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn run_ok(args: &[&str]) -> String {
    let output = deformseg(args);
    assert!(
        output.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8_lossy(&output.stdout).into_owned()
}

fn json(args: &[&str]) -> serde_json::Value {
    serde_json::from_str(&run_ok(args)).unwrap()
}

fn text(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// A small creature as PC2 with its topology, in a fresh folder.
fn creature_cache() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("c");
    run_ok(&[
        "demo",
        "--seed",
        "3",
        "--frames",
        "120",
        "--triangles",
        "600",
        "--out",
        text(&out),
        "--out-format",
        "pc2",
    ]);
    dir
}

#[test]
fn every_convert_output_segments_to_the_same_boundaries() {
    let dir = creature_cache();
    let cache = dir.path().join("c/creature.pc2");
    let topology = dir.path().join("c/topology.obj");
    let segment = |inputs: &[&str]| -> serde_json::Value {
        let mut args = vec!["segment"];
        args.extend_from_slice(inputs);
        args.extend_from_slice(&["--theta1", "0.6", "--json"]);
        json(&args)["boundaries"].clone()
    };
    let expected = segment(&[text(&cache), "--topology", text(&topology)]);
    assert!(expected.as_array().unwrap().len() > 2, "{expected}");
    for output in [
        "frames",
        "frames.ply",
        "frames.off",
        "frames.stl",
        "again.pc2",
        "cache.mdd",
        "arrays.npz",
        "stage.usda",
    ] {
        let target = dir.path().join(output);
        let converted = deformseg(&[
            "convert",
            text(&cache),
            "--topology",
            text(&topology),
            text(&target),
        ]);
        assert!(
            converted.status.success(),
            "{output}: {}",
            String::from_utf8_lossy(&converted.stderr)
        );
        // A point cache keeps no triangles: the note says which mesh gives them back.
        let said = String::from_utf8_lossy(&converted.stderr);
        let cache_output = matches!(output, "again.pc2" | "cache.mdd");
        let named = format!(
            "holds vertex positions only, not the triangles: give --topology {}",
            text(&topology)
        );
        assert_eq!(said.contains(&named), cache_output, "{output}: {said}");
        let boundaries = match output {
            "again.pc2" | "cache.mdd" => segment(&[text(&target), "--topology", text(&topology)]),
            _ => segment(&[text(&target)]),
        };
        assert_eq!(boundaries, expected, "{output}");
    }
    // Binary USD is refused by name, before anything is read.
    let refused = deformseg(&[
        "convert",
        text(&cache),
        text(&dir.path().join("stage.usdc")),
    ]);
    let said = String::from_utf8_lossy(&refused.stderr);
    assert!(
        !refused.status.success() && said.contains("write .usda"),
        "{said}"
    );
    // PC2 → PC2 is bit-exact.
    assert_eq!(
        std::fs::read(&cache).unwrap(),
        std::fs::read(dir.path().join("again.pc2")).unwrap()
    );
}

#[test]
fn info_describes_a_point_cache_and_a_folder() {
    let dir = creature_cache();
    let cache = dir.path().join("c/creature.pc2");
    let topology = dir.path().join("c/topology.obj");
    let info = json(&[
        "info",
        text(&cache),
        "--topology",
        text(&topology),
        "--json",
    ]);
    assert_eq!(info["format"], "pc2");
    assert_eq!(info["frames"], 120);
    assert!(info["triangles"].as_u64().unwrap() > 500);
    assert_eq!(info["degenerate_triangles"], 0);
    let low = info["bounding_box"][0].as_array().unwrap();
    let high = info["bounding_box"][1].as_array().unwrap();
    assert!((0..3).all(|a| low[a].as_f64().unwrap() < high[a].as_f64().unwrap()));
    // Without a topology the cache is still described, with no triangles.
    let bare = run_ok(&["info", text(&cache)]);
    assert!(
        bare.contains("triangles: 0 (give --topology MESH"),
        "{bare}"
    );
    // An MDD records its frame rate.
    let mdd = dir.path().join("c.mdd");
    run_ok(&[
        "convert",
        text(&cache),
        "--topology",
        text(&topology),
        "--output-fps",
        "25",
        text(&mdd),
    ]);
    let info = json(&["info", text(&mdd), "--json"]);
    assert!(
        (info["frame_rate"].as_f64().unwrap() - 25.0).abs() < 1e-3,
        "{info}"
    );
    assert!(
        (info["duration"].as_f64().unwrap() - 119.0 / 25.0).abs() < 1e-3,
        "{info}"
    );
}

#[test]
fn convert_never_writes_over_its_input_nor_into_a_full_folder() {
    let dir = creature_cache();
    let cache = dir.path().join("c/creature.pc2");
    let topology = dir.path().join("c/topology.obj");
    let before = std::fs::read(&cache).unwrap();
    let output = deformseg(&[
        "convert",
        text(&cache),
        "--topology",
        text(&topology),
        text(&cache),
    ]);
    assert!(!output.status.success());
    assert!(String::from_utf8_lossy(&output.stderr).contains("refusing to overwrite an input"));
    assert_eq!(std::fs::read(&cache).unwrap(), before);
    // The folder holding the input is refused too.
    let folder = dir.path().join("c");
    let output = deformseg(&[
        "convert",
        text(&cache),
        "--topology",
        text(&topology),
        text(&folder),
    ]);
    assert!(!output.status.success());
    assert_eq!(std::fs::read(&cache).unwrap(), before);
    // No triangles, no mesh folder.
    let output = deformseg(&["convert", text(&cache), text(&dir.path().join("x.ply"))]);
    assert!(String::from_utf8_lossy(&output.stderr).contains("--topology"));
}

#[test]
fn segment_json_of_a_gltf_lists_its_clips() {
    let glb = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/seeds/gltf/seed.glb");
    let result = json(&["segment", text(&glb), "--fps", "10", "--json"]);
    let clips = result["clips"].as_array().unwrap();
    let names: Vec<&str> = clips.iter().map(|c| c["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["a", "b", "animation 2"]);
    assert_eq!(clips[0]["first"], 0);
    assert_eq!(clips[1]["first"], clips[0]["last"].as_u64().unwrap() + 1);
    assert_eq!(result["frames"], clips[2]["last"].as_u64().unwrap() + 1);
    // One animation by name.
    let one = json(&[
        "segment",
        text(&glb),
        "--fps",
        "10",
        "--animation",
        "b",
        "--json",
    ]);
    assert_eq!(one["clips"].as_array().unwrap().len(), 1);
    let missing = deformseg(&["segment", text(&glb), "--animation", "nope"]);
    assert!(String::from_utf8_lossy(&missing.stderr).contains("no animation named \"nope\""));
}

/// A glTF's frames have no files, so the table's last column was empty; it names the clip
/// each segment begins in, and how far into it.
#[test]
fn the_table_of_a_gltf_names_the_clip_each_segment_begins_in() {
    let glb = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/seeds/gltf/seed.glb");
    let table = run_ok(&["segment", text(&glb), "--fps", "10"]);
    let lines: Vec<&str> = table.lines().collect();
    let header = lines
        .iter()
        .position(|l| l.starts_with("segment "))
        .unwrap();
    assert!(lines[header].ends_with("clip at first"), "{table}");
    let rows: Vec<Vec<&str>> = lines[header + 1..]
        .iter()
        .take_while(|l| !l.is_empty())
        .map(|l| l.split_whitespace().collect())
        .collect();
    assert_eq!(rows[0][1..], ["0", "1", "2", "a"], "{table}");
    assert_eq!(rows[1][1..], ["2", "32", "31", "a", "+2"], "{table}");
}

#[test]
fn json_output_has_nothing_on_stderr() {
    let dir = creature_cache();
    let cache = dir.path().join("c/creature.pc2");
    let topology = dir.path().join("c/topology.obj");
    let output = deformseg(&[
        "segment",
        text(&cache),
        "--topology",
        text(&topology),
        "--json",
    ]);
    assert!(output.status.success());
    assert!(
        output.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    serde_json::from_slice::<serde_json::Value>(&output.stdout).unwrap();
}

#[test]
fn bad_inputs_fail_with_the_file_and_place() {
    let dir = tempfile::tempdir().unwrap();
    let truncated = dir.path().join("short.pc2");
    let mut bytes = b"POINTCACHE2\0".to_vec();
    for v in [1i32, 10] {
        bytes.extend_from_slice(&v.to_le_bytes());
    }
    bytes.extend_from_slice(&0f32.to_le_bytes());
    bytes.extend_from_slice(&1f32.to_le_bytes());
    bytes.extend_from_slice(&3i32.to_le_bytes());
    std::fs::write(&truncated, &bytes).unwrap();
    let output = deformseg(&["info", text(&truncated)]);
    let message = String::from_utf8_lossy(&output.stderr);
    assert!(
        message.contains("short.pc2: byte 32") && message.contains("360 bytes"),
        "{message}"
    );
    let unknown = dir.path().join("notes.txt");
    std::fs::write(&unknown, "hello").unwrap();
    let message =
        String::from_utf8_lossy(&deformseg(&["info", text(&unknown)]).stderr).into_owned();
    assert!(message.contains("notes.txt: unknown format"), "{message}");
}

/// A text STL of a unit square's two triangles, its corner (1, 1) raised by `z` (in the
/// second triangle by `z2`, which parts the mesh unless equal).
fn square_stl(z: f64, z2: f64) -> String {
    let facet = |corners: [[f64; 3]; 3]| {
        let vertices: String = corners
            .iter()
            .map(|[x, y, z]| format!("vertex {x} {y} {z}\n"))
            .collect();
        format!("facet normal 0 0 1\nouter loop\n{vertices}endloop\nendfacet\n")
    };
    let first = facet([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, z]]);
    let second = facet([[0.0, 0.0, 0.0], [1.0, 1.0, z2], [0.0, 1.0, 0.0]]);
    format!("solid square\n{first}{second}endsolid square\n")
}

#[test]
fn an_stl_folder_is_read_joined_as_its_first_frame_and_a_frame_that_parts_it_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let frames = dir.path().join("frames");
    std::fs::create_dir(&frames).unwrap();
    for (i, z) in [0.0, 0.2, 0.4].into_iter().enumerate() {
        std::fs::write(frames.join(format!("f{i}.stl")), square_stl(z, z)).unwrap();
    }
    let info = json(&["info", text(&frames), "--json"]);
    assert_eq!(
        (info["format"].as_str(), info["vertices"].as_u64()),
        (Some("stl"), Some(4))
    );
    let found = json(&["segment", text(&frames), "--json"]);
    assert_eq!(found["frames"], 3);
    // The third frame moves one corner of the vertex the first frame joined.
    std::fs::write(frames.join("f2.stl"), square_stl(0.4, 0.5)).unwrap();
    let output = deformseg(&["segment", text(&frames)]);
    let message = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success());
    assert!(
        message.contains("f2.stl:9: triangle 1, corner 1, is at (1, 1, 0.5), but the first frame joins it into one vertex with triangle 0, corner 2, here at (1, 1, 0.4)"),
        "{message}"
    );
    // An STL numbers its vertices as they first appear: it cannot give a cache's triangles.
    let cache = dir.path().join("cache.npy");
    let mut bytes = Vec::new();
    deformseg::io::npy::write_header(&mut bytes, "<f8", &[1, 4, 3]).unwrap();
    bytes.extend(std::iter::repeat_n(0.5f64.to_le_bytes(), 12).flatten());
    std::fs::write(&cache, bytes).unwrap();
    let output = deformseg(&[
        "info",
        text(&cache),
        "--topology",
        text(&frames.join("f0.stl")),
    ]);
    let message = String::from_utf8_lossy(&output.stderr);
    assert!(
        message.contains("f0.stl: an STL cannot give a point cache's triangles"),
        "{message}"
    );
}

/// Whether util-linux `script` can run; outside CI its absence skips the test with a notice,
/// in CI it fails it (`.ci/run` installs it).
fn script_is_installed(test: &str) -> bool {
    let found = Command::new("script").arg("--version").output().is_ok();
    if !found {
        assert!(
            std::env::var_os("CI").is_none(),
            "util-linux `script` is missing in CI"
        );
        common::skipped(
            test,
            "util-linux `script` is not installed (apt-get install bsdutils)",
        );
    }
    found
}

/// Runs `args` on a pseudo-terminal (util-linux `script`) of type `term`, returning what the
/// terminal saw. TERM is always set: CI runs with it unset, and an unset or `dumb` TERM
/// rightly gets no bar.
fn on_a_terminal(term: &str, args: &[&str]) -> std::io::Result<String> {
    let mut command = vec![env!("CARGO_BIN_EXE_deformseg").to_owned()];
    command.extend(args.iter().map(|a| format!("'{a}'")));
    let output = Command::new("script")
        .args(["-qec", &command.join(" "), "/dev/null"])
        .env("DEFORMSEG_PROGRESS_DELAY_MS", "0")
        .env("TERM", term)
        .output()?;
    Ok(String::from_utf8_lossy(&output.stdout).into_owned())
}

/// `-` is standard output for `segment`'s outputs; a picture, an archive or a page would
/// fill a terminal with bytes, so there it is refused (a pipe takes it).
#[test]
fn a_binary_output_to_standard_output_is_refused_on_a_terminal() {
    let dir = creature_cache();
    let cache = dir.path().join("c/creature.pc2");
    let topology = dir.path().join("c/topology.obj");
    if !script_is_installed("a_binary_output_to_standard_output_is_refused_on_a_terminal") {
        return;
    }
    let base = ["segment", text(&cache), "--topology", text(&topology)];
    let seen = on_a_terminal("xterm-256color", &[&base[..], &["--heatmap", "-"]].concat()).unwrap();
    assert!(
        seen.contains("--heatmap - would write a PNG picture to the terminal"),
        "{seen}"
    );
    assert!(!seen.contains("PNG\r\n"), "{seen}");
    let seen = on_a_terminal("xterm-256color", &[&base[..], &["--output", "-"]].concat()).unwrap();
    assert!(seen.contains("\"boundaries\""), "{seen}");
}

#[test]
fn a_terminal_shows_a_progress_bar_but_json_output_does_not() {
    let dir = creature_cache();
    let cache = dir.path().join("c/creature.pc2");
    let topology = dir.path().join("c/topology.obj");
    let args = ["info", text(&cache), "--topology", text(&topology)];
    if !script_is_installed("a_terminal_shows_a_progress_bar_but_json_output_does_not") {
        return;
    }
    let seen = on_a_terminal("xterm-256color", &args).unwrap();
    assert!(
        seen.contains("reading") && seen.contains("frames"),
        "{seen}"
    );
    let seen = on_a_terminal("xterm-256color", &[&args[..], &["--json"]].concat()).unwrap();
    assert!(!seen.contains("reading"), "{seen}");
    assert!(seen.contains("\"frames\": 120"), "{seen}");
    let seen = on_a_terminal("dumb", &args).unwrap();
    assert!(!seen.contains("reading"), "{seen}");
    assert!(seen.contains("frames: 120"), "{seen}");
}

#[test]
fn a_terminal_shows_a_bar_for_every_long_stage_of_segment() {
    let dir = creature_cache();
    let cache = dir.path().join("c/creature.pc2");
    let topology = dir.path().join("c/topology.obj");
    let segment = ["segment", text(&cache), "--topology", text(&topology)];
    if !script_is_installed("a_terminal_shows_a_bar_for_every_long_stage_of_segment") {
        return;
    }
    let banded = [&segment[..], &["--compute", "banded"]].concat();
    let seen = on_a_terminal("xterm-256color", &banded).unwrap();
    for stage in ["reading frames", "frame dissimilarities", "band below rho"] {
        assert!(seen.contains(stage), "no {stage:?} bar in {seen}");
    }
    let seen = on_a_terminal(
        "xterm-256color",
        &[&segment[..], &["--compute", "dense"]].concat(),
    )
    .unwrap();
    assert!(
        seen.contains("frame dissimilarities") && !seen.contains("band below rho"),
        "{seen}"
    );
    let seen = on_a_terminal("xterm-256color", &[&segment[..], &["--json"]].concat()).unwrap();
    assert!(
        !seen.contains("reading") && !seen.contains("tiles"),
        "{seen}"
    );
    assert!(seen.contains("\"segments\""), "{seen}");
}

#[test]
fn a_terminal_shows_bars_for_evaluate_and_fit_theta() {
    let dir = creature_cache();
    let cache = dir.path().join("c/creature.pc2");
    let topology = dir.path().join("c/topology.obj");
    let truth = dir.path().join("c/truth.json");
    if !script_is_installed("a_terminal_shows_bars_for_evaluate_and_fit_theta") {
        return;
    }
    let input = [
        text(&cache),
        "--topology",
        text(&topology),
        "--truth",
        text(&truth),
    ];
    let evaluate = [&["evaluate"], &input[..], &["--methods", "paper,pelt"]].concat();
    let seen = on_a_terminal("xterm-256color", &evaluate).unwrap();
    assert!(
        seen.contains("evaluating") && seen.contains("/2 methods"),
        "{seen}"
    );
    let seen = on_a_terminal("xterm-256color", &[&["fit-theta"], &input[..]].concat()).unwrap();
    assert!(
        seen.contains("reading frames") && seen.contains("frame dissimilarities"),
        "{seen}"
    );
    let quiet = [&evaluate[..], &["--json"]].concat();
    let seen = on_a_terminal("xterm-256color", &quiet).unwrap();
    assert!(!seen.contains("evaluating"), "{seen}");
}

#[test]
fn info_lists_an_alembic_archive_s_meshes_and_object_picks_them() {
    let archive = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../deformseg/tests/data/alembic/sheet-arm-ground.abc");
    let every = json(&["info", text(&archive), "--json"]);
    let names: Vec<&str> = every["meshes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|mesh| mesh["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        ["/C_Ground/Cube_001", "/A_Sheet/Grid", "/A_Sheet/B_Arm/Cube"]
    );
    assert_eq!(every["meshes"][2]["first_vertex"], 44);
    assert_eq!(every["meshes"][2]["first_triangle"], 62);
    // Two objects by name, repeated flags: the sheet and the arm, in the archive's order.
    let listed = run_ok(&[
        "info",
        text(&archive),
        "--object",
        "B_Arm",
        "--object",
        "Grid",
    ]);
    assert!(
        listed.contains(
            "meshes: 2\n  /A_Sheet/Grid: vertices 0..36, triangles 0..50\n  \
             /A_Sheet/B_Arm/Cube: vertices 36..44, triangles 50..62\n"
        ),
        "{listed}"
    );
    let segmented = json(&["segment", text(&archive), "--object", "/A_Sheet", "--json"]);
    assert_eq!(segmented["frames"], 32);
    assert_eq!(segmented["triangles"], 62);
    // A misspelt object is refused with the meshes there are; other formats list none.
    let output = deformseg(&["segment", text(&archive), "--object", "/A_Sheets"]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success());
    assert!(
        stderr.contains("`/A_Sheets`") && stderr.contains("/A_Sheet/Grid"),
        "{stderr}"
    );
    let dir = creature_cache();
    let cache = dir.path().join("c/creature.pc2");
    assert_eq!(
        json(&["info", text(&cache), "--json"])["meshes"],
        serde_json::json!([])
    );
    let topology = dir.path().join("c/topology.obj");
    let ignored = deformseg(&[
        "segment",
        text(&cache),
        "--topology",
        text(&topology),
        "--object",
        "Grid",
    ]);
    let stderr = String::from_utf8_lossy(&ignored.stderr);
    assert!(ignored.status.success(), "{stderr}");
    assert!(
        stderr.contains("--object is ignored: a pc2 input does not use it"),
        "{stderr}"
    );
}

#[test]
fn info_describes_a_usd_stage_blender_wrote_and_object_picks_its_meshes() {
    let stage =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../deformseg/tests/data/usd/arm-ball.usdc");
    let described = run_ok(&["info", text(&stage)]);
    for line in [
        "format: usd\n",
        "frames: 10\n",
        "vertices: 46\n",
        "frame rate: 24 fps\n",
        "  /root/Ball/Sphere: vertices 0..34, triangles 0..64\n",
        "  /root/Armature/Arm/Cylinder: vertices 34..46, triangles 64..84\n",
    ] {
        assert!(described.contains(line), "{line:?} in {described}");
    }
    let segmented = json(&["segment", text(&stage), "--object", "Arm", "--json"]);
    assert_eq!(segmented["frames"], 10);
    assert_eq!(segmented["triangles"], 20);
    // A USD stage is a whole sequence: given among frame files, it is refused as one.
    let output = deformseg(&["segment", text(&stage), text(&stage)]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("holds a whole sequence"), "{stderr}");
}
