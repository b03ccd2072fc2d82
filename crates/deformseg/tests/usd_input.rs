//! USD stages (`deformseg::io::usd`), written here as `.usda` text with known answers: the
//! frames a stage's time range gives, world space through animated transforms, which meshes
//! are read (purpose, visibility, `--object`), a mesh posed by UsdSkel, and two routes to one
//! answer (a synthetic creature's frames written as a stage segment as the frames do).
//! A stage Blender wrote with its defaults (`tests/data/usd/arm-ball.usdc`, from
//! `scripts/usd_fixture.py`: an armature as UsdSkel, a shape key as a blend shape) reads as
//! Blender evaluates the scene; `python/tests/test_usd.py` checks more of Blender's exports.

use std::path::{Path, PathBuf};

use deformseg::Error;
use deformseg::io::input::{self, Format, InputOptions};
use deformseg::io::usd::{self, UsdOptions};
use deformseg::sequence::FrameSource;

mod common;

fn fixture(extension: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/data/usd/arm-ball.{extension}"))
}

#[test]
fn a_skinned_stage_blender_wrote_reads_as_blender_evaluates_the_scene() {
    let stage = usd::open(&fixture("usdc"), &UsdOptions::default()).unwrap();
    let blender = deformseg::io::npz::open(&fixture("npz")).unwrap();
    assert_eq!(stage.frame_count(), 10);
    assert_eq!(stage.frame_rate(), 24.0);
    assert_eq!(stage.topology(), blender.topology());
    let (ours, theirs) = (frames_of(&stage), frames_of(&blender));
    let largest = (ours.iter().flatten().flatten())
        .zip(theirs.iter().flatten().flatten())
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    // Float32 points, skinned in float64 here and in float32 by Blender.
    assert!(largest < 1e-5, "largest difference {largest}");
    // The arm turns and the ball squashes: the last frame is not the first.
    assert!(ours[9][0] != ours[0][0] && ours[9][40] != ours[0][40]);
}

#[test]
fn a_truncated_binary_stage_is_an_error_at_every_length() {
    let bytes = std::fs::read(fixture("usdc")).unwrap();
    let directory = tempfile::tempdir().unwrap();
    let path = directory.path().join("cut.usdc");
    for length in (0..bytes.len()).step_by(61) {
        std::fs::write(&path, &bytes[..length]).unwrap();
        let error = usd::open(&path, &UsdOptions::default()).expect_err("truncated");
        assert!(error.to_string().contains("cut.usdc"), "{length}: {error}");
    }
}
use common::{boundaries_at_theta_0_6, float32_creature, frames_of};

/// Writes `text` as `name` in `directory`.
fn write(directory: &Path, name: &str, text: &str) -> PathBuf {
    let path = directory.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn selecting(objects: &[&str]) -> UsdOptions {
    UsdOptions {
        objects: objects.iter().map(|s| s.to_string()).collect(),
    }
}

/// The location and message of the USD error that opening `path` with `options` gives.
fn usd_fault(path: &Path, options: &UsdOptions) -> (String, String) {
    match usd::open(path, options) {
        Err(Error::Usd {
            location, message, ..
        }) => (location, message),
        other => panic!("{}: expected a USD error, got {other:?}", path.display()),
    }
}

fn names(sequence: &usd::UsdSequence) -> Vec<String> {
    sequence
        .meshes()
        .into_iter()
        .map(|mesh| mesh.name)
        .collect()
}

/// A triangle mesh prim named `name` with `extra` lines inside it.
fn triangle(name: &str, extra: &str) -> String {
    format!(
        r#"    def Mesh "{name}"
    {{
        int[] faceVertexCounts = [3]
        int[] faceVertexIndices = [0, 1, 2]
        point3f[] points = [(0, 0, 0), (1, 0, 0), (0, 1, 0)]
        {extra}
    }}
"#
    )
}

/// Times 0–2 at 24 fps: a quad whose third corner rises by 2 under a parent that moves 2
/// along x; a guide, a mesh invisible throughout, one invisible at time 1 only, and a
/// left-handed triangle.
fn scene() -> String {
    format!(
        r#"#usda 1.0
(
    startTimeCode = 0
    endTimeCode = 2
    timeCodesPerSecond = 24
)

def Xform "World"
{{
    double3 xformOp:translate.timeSamples = {{
        0: (0, 0, 0),
        2: (2, 0, 0),
    }}
    uniform token[] xformOpOrder = ["xformOp:translate"]

    def Mesh "Quad"
    {{
        int[] faceVertexCounts = [4]
        int[] faceVertexIndices = [0, 1, 2, 3]
        point3f[] points.timeSamples = {{
            0: [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)],
            2: [(0, 0, 0), (1, 0, 0), (1, 1, 2), (0, 1, 0)],
        }}
    }}
{}{}{}{}}}
"#,
        triangle("Guide", r#"uniform token purpose = "guide""#),
        triangle("Hidden", r#"token visibility = "invisible""#),
        triangle(
            "Blink",
            r#"token visibility.timeSamples = { 0: "inherited", 1: "invisible", 2: "inherited" }"#
        ),
        triangle("Left", r#"uniform token orientation = "leftHanded""#),
    )
}

#[test]
fn a_stage_gives_a_frame_per_time_code_in_world_space() {
    let directory = tempfile::tempdir().unwrap();
    let path = write(directory.path(), "scene.usda", &scene());
    let sequence = usd::open(&path, &UsdOptions::default()).unwrap();
    assert_eq!(sequence.times(), &[0.0, 1.0, 2.0]);
    assert_eq!(sequence.frame_rate(), 24.0);
    // Time 1 lies half way: the corner at (1, 1, 1), moved 1 along x.
    let frame = sequence.frame(1).unwrap();
    assert_eq!(frame[2], [2.0, 1.0, 1.0]);
    assert_eq!(sequence.frame(2).unwrap()[2], [3.0, 1.0, 2.0]);
    let triangles = &sequence.topology().triangles;
    assert_eq!(&triangles[..2], &[[0, 1, 2], [0, 2, 3]]);
    // The left-handed triangle (vertices 7..10) winds the other way.
    assert_eq!(triangles[3], [9, 8, 7]);
}

#[test]
fn guides_and_meshes_invisible_throughout_are_left_out_with_a_notice_each() {
    let directory = tempfile::tempdir().unwrap();
    let path = write(directory.path(), "scene.usda", &scene());
    let sequence = usd::open(&path, &UsdOptions::default()).unwrap();
    assert_eq!(
        names(&sequence),
        ["/World/Quad", "/World/Blink", "/World/Left"]
    );
    let notices = sequence.notices().join("\n");
    for (what, mesh) in [
        ("guide or proxy", "/World/Guide"),
        ("invisible at every frame", "/World/Hidden"),
        ("invisible at some frames only", "/World/Blink"),
    ] {
        assert!(
            notices
                .lines()
                .any(|l| l.contains(what) && l.contains(mesh)),
            "{notices}"
        );
    }
}

#[test]
fn object_reads_a_guide_or_a_hidden_mesh_and_a_misspelt_one_is_refused() {
    let directory = tempfile::tempdir().unwrap();
    let path = write(directory.path(), "scene.usda", &scene());
    let sequence = usd::open(&path, &selecting(&["Guide", "/World/Hidden"])).unwrap();
    assert_eq!(names(&sequence), ["/World/Guide", "/World/Hidden"]);
    assert_eq!(sequence.topology().vertex_count, 6);
    let (_, message) = usd_fault(&path, &selecting(&["Quad", "Qaud"]));
    assert!(
        message.contains("`Qaud`") && message.contains("/World/Quad"),
        "{message}"
    );
}

#[test]
fn faces_that_change_over_time_are_refused_naming_the_attribute() {
    let text = r#"#usda 1.0
(
    startTimeCode = 0
    endTimeCode = 1
)
def Mesh "Remeshed"
{
    int[] faceVertexCounts = [3]
    int[] faceVertexIndices.timeSamples = { 0: [0, 1, 2], 1: [0, 2, 1] }
    point3f[] points = [(0, 0, 0), (1, 0, 0), (0, 1, 0)]
}
"#;
    let directory = tempfile::tempdir().unwrap();
    let path = write(directory.path(), "remeshed.usda", text);
    let (location, message) = usd_fault(&path, &UsdOptions::default());
    assert_eq!(location, "/Remeshed");
    assert!(
        message.contains("faceVertexIndices changes at time 1"),
        "{message}"
    );
}

/// A triangle skinned to a two-joint skeleton: points 0 and 1 follow the root, point 2 the
/// tip, which sits 1 along x and turns 90° about z at time 2; a blend shape lifts point 1 by
/// 1, at weight 0.5 at time 2. The mesh's own transform (9, 9, 9) is not applied: UsdSkel
/// poses a skinned mesh in the skeleton's space.
const SKINNED: &str = r#"#usda 1.0
(
    startTimeCode = 1
    endTimeCode = 2
    timeCodesPerSecond = 30
)
def SkelRoot "Rig"
{
    def Skeleton "Skel" (
        prepend apiSchemas = ["SkelBindingAPI"]
    )
    {
        uniform token[] joints = ["Root", "Root/Tip"]
        uniform matrix4d[] bindTransforms = [( (1, 0, 0, 0), (0, 1, 0, 0), (0, 0, 1, 0), (0, 0, 0, 1) ), ( (1, 0, 0, 0), (0, 1, 0, 0), (0, 0, 1, 0), (1, 0, 0, 1) )]
        uniform matrix4d[] restTransforms = [( (1, 0, 0, 0), (0, 1, 0, 0), (0, 0, 1, 0), (0, 0, 0, 1) ), ( (1, 0, 0, 0), (0, 1, 0, 0), (0, 0, 1, 0), (1, 0, 0, 1) )]
        rel skel:animationSource = </Rig/Skel/Anim>

        def SkelAnimation "Anim"
        {
            uniform token[] joints = ["Root/Tip"]
            quatf[] rotations.timeSamples = {
                1: [(1, 0, 0, 0)],
                2: [(0.70710677, 0, 0, 0.70710677)],
            }
            float3[] translations = [(1, 0, 0)]
            half3[] scales = [(1, 1, 1)]
            uniform token[] blendShapes = ["Lift"]
            float[] blendShapeWeights.timeSamples = {
                1: [0],
                2: [0.5],
            }
        }
    }

    def Mesh "Triangle" (
        prepend apiSchemas = ["SkelBindingAPI"]
    )
    {
        int[] faceVertexCounts = [3]
        int[] faceVertexIndices = [0, 1, 2]
        point3f[] points = [(0, 0, 0), (0, 1, 0), (2, 0, 0)]
        double3 xformOp:translate = (9, 9, 9)
        uniform token[] xformOpOrder = ["xformOp:translate"]
        int[] primvars:skel:jointIndices = [0, 0, 1] (
            elementSize = 1
            interpolation = "vertex"
        )
        float[] primvars:skel:jointWeights = [1, 1, 1] (
            elementSize = 1
            interpolation = "vertex"
        )
        rel skel:skeleton = </Rig/Skel>
        uniform token[] skel:blendShapes = ["Lift"]
        rel skel:blendShapeTargets = </Rig/Triangle/Lift>

        def BlendShape "Lift"
        {
            uniform vector3f[] offsets = [(0, 0, 1)]
            uniform int[] pointIndices = [1]
        }
    }
}
"#;

fn close(found: [f64; 3], expected: [f64; 3]) -> bool {
    found
        .iter()
        .zip(expected)
        .all(|(f, e)| (f - e).abs() < 1e-6)
}

#[test]
fn a_skinned_mesh_is_posed_by_its_skeleton_and_its_blend_shapes() {
    let directory = tempfile::tempdir().unwrap();
    let path = write(directory.path(), "rig.usda", SKINNED);
    let sequence = usd::open(&path, &UsdOptions::default()).unwrap();
    assert_eq!(sequence.times(), &[1.0, 2.0]);
    let rest = sequence.frame(0).unwrap();
    assert_eq!(
        rest[..],
        [[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [2.0, 0.0, 0.0]]
    );
    let posed = sequence.frame(1).unwrap();
    assert!(close(posed[1], [0.0, 1.0, 0.5]), "{posed:?}");
    assert!(close(posed[2], [1.0, 1.0, 0.0]), "{posed:?}");
}

#[test]
fn a_joint_index_past_the_skeleton_is_an_error_naming_the_point() {
    let broken = SKINNED.replace(
        "int[] primvars:skel:jointIndices = [0, 0, 1]",
        "int[] primvars:skel:jointIndices = [0, 0, 7]",
    );
    let directory = tempfile::tempdir().unwrap();
    let path = write(directory.path(), "rig.usda", &broken);
    let (location, message) = usd_fault(&path, &UsdOptions::default());
    assert_eq!(location, "/Rig/Triangle");
    assert!(
        message.contains("point 2") && message.contains("joint index 7"),
        "{message}"
    );
}

/// `sequence`'s frames as a stage: one mesh whose points are sampled at each frame.
fn stage_of(sequence: &dyn FrameSource) -> String {
    let topology = sequence.topology();
    let list = |items: Vec<String>| items.join(", ");
    let counts = list(vec!["3".to_owned(); topology.triangle_count()]);
    let corners = list(
        (topology.triangles.iter().flatten())
            .map(|i| i.to_string())
            .collect(),
    );
    let mut samples = String::new();
    for frame in frames_of(sequence).iter().enumerate() {
        let points = list(
            (frame.1.iter())
                .map(|p| format!("({}, {}, {})", p[0] as f32, p[1] as f32, p[2] as f32))
                .collect(),
        );
        samples.push_str(&format!("            {}: [{points}],\n", frame.0));
    }
    format!(
        r#"#usda 1.0
(
    startTimeCode = 0
    endTimeCode = {}
)
def Xform "Creature"
{{
    def Mesh "Body"
    {{
        int[] faceVertexCounts = [{counts}]
        int[] faceVertexIndices = [{corners}]
        point3f[] points.timeSamples = {{
{samples}        }}
    }}
}}
"#,
        sequence.frame_count() - 1
    )
}

#[test]
fn a_creature_written_as_a_stage_reads_and_segments_as_its_frames_do() {
    let (creature, _) = float32_creature();
    let directory = tempfile::tempdir().unwrap();
    let stage = write(directory.path(), "creature.usda", &stage_of(&creature));
    let opened = input::open(std::slice::from_ref(&stage), &InputOptions::default()).unwrap();
    assert_eq!(opened.format, Format::Usd);
    assert_eq!(opened.source.topology(), creature.topology());
    assert_eq!(frames_of(opened.source.as_ref()), frames_of(&creature));
    let npz = directory.path().join("creature.npz");
    deformseg::io::npz::write(std::fs::File::create(&npz).unwrap(), &creature, false).unwrap();
    assert_eq!(
        boundaries_at_theta_0_6(&stage),
        boundaries_at_theta_0_6(&npz)
    );
}

#[test]
fn a_stage_without_a_time_range_has_a_frame_at_each_sampled_time() {
    let text = r#"#usda 1.0
def Mesh "Sheet"
{
    int[] faceVertexCounts = [3]
    int[] faceVertexIndices = [0, 1, 2]
    point3f[] points.timeSamples = {
        5: [(0, 0, 0), (1, 0, 0), (0, 1, 0)],
        7.5: [(0, 0, 0), (2, 0, 0), (0, 1, 0)],
    }
}
"#;
    let directory = tempfile::tempdir().unwrap();
    let path = write(directory.path(), "sheet.usd", text);
    assert_eq!(input::detect(&path).unwrap(), Format::Usd);
    let sequence = usd::open(&path, &UsdOptions::default()).unwrap();
    assert_eq!(sequence.times(), &[5.0, 7.5]);
    assert_eq!(sequence.frame(1).unwrap()[1], [2.0, 0.0, 0.0]);
}

#[test]
fn every_layer_read_is_an_input_file_and_a_fifo_is_refused_not_waited_on() {
    let directory = tempfile::tempdir().unwrap();
    let part = triangle("Part", "").replace("    def Mesh \"Part\"", "def Mesh \"Part\"");
    write(directory.path(), "part.usda", &format!("#usda 1.0\n{part}"));
    let main = r#"#usda 1.0
def Xform "Shot"
{
    def "Prop" (
        prepend references = @./part.usda@</Part>
    )
    {
    }
}
"#;
    let path = write(directory.path(), "shot.usda", main);
    let opened = input::open(std::slice::from_ref(&path), &InputOptions::default()).unwrap();
    assert_eq!(opened.meshes[0].name, "/Shot/Prop");
    assert!(
        opened.files.iter().any(|f| f.ends_with("part.usda")),
        "{:?}",
        opened.files
    );
    let fifo = directory.path().join("fifo.usda");
    let fifo_name = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: mkfifo reads a NUL-terminated path and writes nothing of ours.
    assert_eq!(unsafe { libc::mkfifo(fifo_name.as_ptr(), 0o600) }, 0);
    std::fs::write(&path, main.replace("./part.usda", "./fifo.usda")).unwrap();
    // The reference cannot be opened, so the prop composes to nothing: no mesh to read.
    let error = input::open(&[path], &InputOptions::default()).expect_err("no mesh");
    let error = error.to_string();
    assert!(
        error.contains("shot.usda") && error.contains("fifo.usda"),
        "{error}"
    );
}

#[test]
fn a_truncated_stage_is_an_error_naming_the_file() {
    let directory = tempfile::tempdir().unwrap();
    let whole = scene();
    let path = write(directory.path(), "cut.usda", &whole[..whole.len() / 2]);
    let error = usd::open(&path, &UsdOptions::default()).expect_err("truncated");
    assert!(error.to_string().contains("cut.usda"), "{error}");
}

#[test]
fn a_corrupt_binary_stage_that_panics_the_reader_is_an_error_not_an_abort() {
    // Byte 98 of the fixture set to 0xff makes openusd 0.6 index past a table (found by
    // corrupting the fixture byte by byte); the panic is caught and told as an error.
    let mut bytes = std::fs::read(fixture("usdc")).unwrap();
    bytes[98] = 0xff;
    let directory = tempfile::tempdir().unwrap();
    let path = directory.path().join("corrupt.usdc");
    std::fs::write(&path, &bytes).unwrap();
    let error = usd::open(&path, &UsdOptions::default()).expect_err("corrupt");
    let error = error.to_string();
    assert!(
        error.contains("corrupt.usdc") && error.contains("the USD reader failed"),
        "{error}"
    );
}

#[test]
fn a_mesh_asking_for_dual_quaternion_skinning_is_skinned_linearly_with_a_notice() {
    let dual = SKINNED.replace(
        "rel skel:skeleton = </Rig/Skel>",
        "rel skel:skeleton = </Rig/Skel>\n        uniform token primvars:skel:skinningMethod = \"dualQuaternion\"",
    );
    let directory = tempfile::tempdir().unwrap();
    let path = write(directory.path(), "rig.usda", &dual);
    let sequence = usd::open(&path, &UsdOptions::default()).unwrap();
    let notices = sequence.notices().join("\n");
    assert!(
        notices.contains("dual-quaternion") && notices.contains("/Rig/Triangle"),
        "{notices}"
    );
    assert!(close(sequence.frame(1).unwrap()[2], [1.0, 1.0, 0.0]));
}

#[test]
fn a_time_range_too_long_for_memory_is_refused_before_its_frames_are_listed() {
    let text = scene().replace("endTimeCode = 2", "endTimeCode = 1e15");
    let directory = tempfile::tempdir().unwrap();
    let path = write(directory.path(), "long.usda", &text);
    match usd::open(&path, &UsdOptions::default()) {
        Err(Error::OverMemoryBudget { what, hint, .. }) => {
            assert!(
                what.contains("long.usda") && what.contains("frames"),
                "{what}"
            );
            assert!(hint.contains("Alembic"), "{hint}");
        }
        other => panic!("expected a refusal, got {other:?}"),
    }
}

#[test]
fn a_sequence_written_as_a_stage_reads_back_as_it_was() {
    let (creature, _) = float32_creature();
    let directory = tempfile::tempdir().unwrap();
    let path = directory.path().join("creature.usda");
    usd::writer::write(std::fs::File::create(&path).unwrap(), &creature, 60.0).unwrap();
    let stage = usd::open(&path, &UsdOptions::default()).unwrap();
    assert_eq!(stage.frame_rate(), 60.0);
    assert_eq!(stage.topology(), creature.topology());
    assert_eq!(frames_of(&stage), frames_of(&creature));
    assert_eq!(names(&stage), ["/Sequence/Mesh"]);
}

/// Regression (found by fuzzing, session 42): a skeleton's path cut by a stray `}` reached
/// openusd as `/R } …` and looking a Skeleton up at it recursed without end, aborting on a
/// stack overflow. A target that is no prim path is now refused first.
#[test]
fn a_skeleton_target_that_is_no_prim_path_is_refused_not_looked_up() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/usd/skeleton-path-with-braces.usda");
    let (location, message) = usd_fault(&path, &UsdOptions::default());
    assert_eq!(location, "/Rig/Triangle");
    assert!(
        message.starts_with("skel:skeleton names \"/R }") && message.contains("not a prim's path"),
        "{message}"
    );
}

/// Regression (found by fuzzing, session 42): a skeleton whose `bindTransforms` did not
/// number its joints reached an assertion in openusd's skinning (a panic, caught and told
/// as "the USD reader failed"); it is now refused naming the skeleton.
#[test]
fn a_skeleton_without_a_bind_transform_for_each_joint_is_refused_naming_it() {
    let start = SKINNED
        .find("        uniform matrix4d[] bindTransforms")
        .unwrap();
    let end = start + SKINNED[start..].find('\n').unwrap() + 1;
    let unbound = format!("{}{}", &SKINNED[..start], &SKINNED[end..]);
    let directory = tempfile::tempdir().unwrap();
    let path = write(directory.path(), "rig.usda", &unbound);
    let (location, message) = usd_fault(&path, &UsdOptions::default());
    assert_eq!(location, "/Rig/Skel");
    assert!(
        message.contains("2 joints but 0 bindTransforms"),
        "{message}"
    );
}

#[test]
fn a_skeleton_listing_a_joint_before_its_parent_is_refused() {
    let reordered = SKINNED.replace(
        r#"uniform token[] joints = ["Root", "Root/Tip"]"#,
        r#"uniform token[] joints = ["Root/Tip", "Root"]"#,
    );
    let directory = tempfile::tempdir().unwrap();
    let path = write(directory.path(), "rig.usda", &reordered);
    let (location, message) = usd_fault(&path, &UsdOptions::default());
    assert_eq!(location, "/Rig/Skel");
    assert!(message.contains("joint 0: parent index 1"), "{message}");
}

/// Regression (found by fuzzing, session 42): a prim named `W[( (1, 0, …` parsed, then
/// openusd 0.6's traversal recursed on it without end, a stack overflow. Such a name is now
/// refused before the stage is traversed.
#[test]
fn a_prim_name_that_is_no_identifier_is_refused_before_traversal() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/usd/prim-name-not-an-identifier.usda");
    let (location, message) = usd_fault(&path, &UsdOptions::default());
    assert_eq!(location, "the stage");
    assert!(
        message.contains("names a prim \"W[(") && message.contains("no identifier"),
        "{message}"
    );
}

/// Regression (found by fuzzing, session 42): a prim named "" has its parent's path, and
/// openusd 0.6's traversal visited that parent again without end (a hang). The layer's
/// lists of children are checked too.
#[test]
fn a_prim_with_an_empty_name_is_refused_not_traversed_without_end() {
    let text = format!(
        "#usda 1.0\ndef Xform \"\"\n{{\n{}}}\n",
        triangle("Sheet", "")
    );
    let directory = tempfile::tempdir().unwrap();
    let path = write(directory.path(), "empty.usda", &text);
    let error = usd::open(&path, &UsdOptions::default()).expect_err("an empty name");
    assert!(error.to_string().contains("names a prim \"\""), "{error}");
}

/// Regression (found by fuzzing, session 42): an `xformOpOrder` entry cut by a stray `}`
/// made openusd 0.6 look an attribute up at it and loop without end (a hang). Each entry is
/// now checked to name a transform operation first.
#[test]
fn a_transform_order_naming_no_operation_is_refused_not_looked_up() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/usd/transform-order-cut.usda");
    let error = usd::open(&path, &UsdOptions::default()).expect_err("a cut order");
    let error = error.to_string();
    assert!(
        error.contains("/Rig/Triangle: xformOpOrder holds \"xformOp}")
            && error.contains("names no transform operation"),
        "{error}"
    );
}
