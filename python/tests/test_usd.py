"""USD as Blender writes it: the skinned, shape-keyed column of the Alembic tests under a
moving parent, exported by Blender (the `bpy` module, headless) as .usdc, .usda and .usdz,
with its armature as UsdSkel (Blender's default) or baked into its points, reads through
`deformseg.read` as Blender evaluates every frame; the CLI segments the file as the package
segments the arrays read from it; and a real character (RobotExpressive, from `../shared`)
reads alike through both of Blender's routes."""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest

import deformseg

bpy = pytest.importorskip("bpy", reason="bpy (Blender as a Python module, PyPI) is not installed")

from blender_scenes import FRAMES, blinking_prop, rock_copies, skinned_column  # noqa: E402 (needs bpy)
from command_line import cli, cli_boundaries, cli_info  # noqa: E402
from joined_meshes import read_alone  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore::deformseg.Notice")

ROOT = Path(__file__).resolve().parents[2]
SHARED = ROOT.parent / "shared" / "data"


def export(path: Path, **options: object) -> None:
    """Blender's USD export of the scene's frames, its animation included."""
    bpy.ops.wm.usd_export(filepath=str(path), export_animation=True, **options)


def evaluated(objects) -> tuple[np.ndarray, np.ndarray]:  # type: ignore[no-untyped-def]
    """Every frame's world positions of `objects`, joined in their order, Z-up as Blender and
    its USD export keep them, and their polygons fanned from their first corner."""
    frames = []
    for frame in FRAMES:
        bpy.context.scene.frame_set(frame)
        graph = bpy.context.evaluated_depsgraph_get()
        rows = []
        for ob in objects:
            evaluated_ob = ob.evaluated_get(graph)
            mesh = evaluated_ob.to_mesh()
            rows.extend(tuple(evaluated_ob.matrix_world @ v.co) for v in mesh.vertices)
            evaluated_ob.to_mesh_clear()
        frames.append(rows)
    faces, offset = [], 0
    for ob in objects:
        faces.extend(
            (offset + p.vertices[0], offset + p.vertices[k], offset + p.vertices[k + 1])
            for p in ob.data.polygons
            for k in range(1, len(p.vertices) - 1)
        )
        offset += len(ob.data.vertices)
    return np.array(frames), np.array(faces)


@pytest.mark.parametrize("extension", ["usdc", "usda", "usdz"])
@pytest.mark.parametrize("armatures", [True, False], ids=["skeleton", "baked"])
def test_a_skinned_column_blender_exports_as_usd_reads_as_blender_evaluates_it(
    tmp_path: Path, extension: str, armatures: bool
) -> None:
    column = skinned_column()
    bpy.context.scene.render.fps = 30
    path = tmp_path / f"column.{extension}"
    export(path, export_armatures=armatures, export_shapekeys=armatures)
    expected_vertices, expected_faces = evaluated([column])
    vertices, faces, info = deformseg.read(path)
    assert info["format"] == "usd"
    assert info["frames"] == len(FRAMES)
    assert info["frame_rate"] == pytest.approx(30.0)
    np.testing.assert_array_equal(faces, expected_faces)
    np.testing.assert_allclose(vertices, expected_vertices, atol=1e-5)
    # The column bends and swells: its frames are not one rigid motion of the first.
    assert np.abs(vertices[59] - vertices[0] - (vertices[59] - vertices[0]).mean(axis=0)).max() > 0.5


def test_the_cli_segments_a_stage_as_the_package_segments_its_arrays(tmp_path: Path) -> None:
    skinned_column()
    path = tmp_path / "column.usdc"
    export(path)
    vertices, faces, _ = deformseg.read(path)
    assert cli_boundaries(path) == deformseg.segment(vertices, faces, method="auto").boundaries


def test_objects_reads_the_column_alone_as_its_rows_of_the_joined_stage(tmp_path: Path) -> None:
    column = skinned_column()
    blinking_prop()
    path = tmp_path / "scene.usdc"
    export(path)
    expected_vertices, expected_faces = evaluated([column])
    joined, _, info = deformseg.read(path)
    names = [mesh["name"] for mesh in info["meshes"]]
    assert len(names) == 2 and any("/Prop" in name for name in names), names
    read_alone(path, "Cylinder", joined, info, expected_vertices, expected_faces)
    assert cli_info(path)["meshes"] == info["meshes"]
    with pytest.raises(deformseg.FormatError, match=r"no mesh at or under a prim `Cylindre`"):
        deformseg.read(path, objects=["Cylindre"])


def test_instances_read_as_their_prototypes_under_their_own_transforms(tmp_path: Path) -> None:
    # Blender writes a collection instance as an instanceable reference to its collection's
    # meshes (USD's scene-graph instancing); each must be read where Blender's export without
    # instancing, which writes every copy, puts it.
    rock_copies()
    instanced, flattened = tmp_path / "instanced.usda", tmp_path / "flattened.usda"
    export(instanced, use_instancing=True)
    export(flattened, use_instancing=False)
    assert b"instanceable = true" in instanced.read_bytes()
    vertices, _, info = deformseg.read(instanced)
    expected, _, expected_info = deformseg.read(flattened)
    assert vertices.shape == expected.shape, (info["meshes"], expected_info["meshes"])
    # Matched by position: each copy's vertices are somewhere among the flattened copies'.
    ours = {round(float(c), 4) for c in vertices[-1].ravel()}
    theirs = {round(float(c), 4) for c in expected[-1].ravel()}
    assert ours == theirs
    assert np.abs(vertices[-1] - vertices[0]).max() > 0.5


def robot_stage(tmp_path: Path, armatures: bool) -> Path:
    path = tmp_path / f"robot-{'skeleton' if armatures else 'baked'}.usdc"
    export(path, export_armatures=armatures, export_shapekeys=armatures)
    return path


def test_robotexpressive_through_blender_reads_alike_skinned_or_baked(tmp_path: Path) -> None:
    glb = SHARED / "gltf" / "RobotExpressive.glb"
    if not glb.exists():
        print(f"SKIPPED: {glb} not found (../shared is absent)")
        pytest.skip(f"{glb} not found (../shared is absent)")
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_scene.gltf(filepath=str(glb))
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, 40
    skinned, _, skinned_info = deformseg.read(robot_stage(tmp_path, True))
    baked, _, baked_info = deformseg.read(robot_stage(tmp_path, False))
    assert skinned.shape == baked.shape and skinned.shape[0] == 40

    def by_name(info: dict) -> dict:  # type: ignore[type-arg]
        # Blender writes the meshes in another order, and under other parents, each export.
        return {tuple(m["name"].split("/")[-2:]): m for m in info["meshes"]}

    skinned_meshes, baked_meshes = by_name(skinned_info), by_name(baked_info)
    assert skinned_meshes.keys() == baked_meshes.keys() and len(skinned_meshes) == 19
    size = np.ptp(baked.reshape(-1, 3), axis=0).max()
    for name, ours in skinned_meshes.items():
        theirs = baked_meshes[name]
        assert ours["vertices"] == theirs["vertices"], name
        rows = skinned[:, ours["first_vertex"] : ours["first_vertex"] + ours["vertices"]]
        expected = baked[:, theirs["first_vertex"] : theirs["first_vertex"] + theirs["vertices"]]
        # Blender's armature deformation (float32) against UsdSkel's skinning here (float64).
        assert np.abs(rows - expected).max() < 1e-4 * size, name
    assert np.abs(baked[-1] - baked[0]).max() > 0.01 * size


def test_a_stage_convert_writes_opens_in_blender_as_the_same_animation(tmp_path: Path) -> None:
    # `deformseg convert` to .usda gives a stage Blender imports as an animated mesh (a Mesh
    # Sequence Cache on its time-sampled points): frame k at time code k, in metres, Y up
    # (which Blender turns to its Z up: (x, y, z) to (x, −z, y)).
    skinned_column()
    source = tmp_path / "column.usdc"
    export(source)
    vertices, faces, _ = deformseg.read(source)
    converted = tmp_path / "converted.usda"
    subprocess.run([cli(), "convert", str(source), str(converted)], check=True, capture_output=True)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.wm.usd_import(filepath=str(converted))
    (imported,) = [ob for ob in bpy.context.scene.objects if ob.type == "MESH"]
    for frame in (0, 30, 59):
        bpy.context.scene.frame_set(frame)
        graph = bpy.context.evaluated_depsgraph_get()
        evaluated_ob = imported.evaluated_get(graph)
        mesh = evaluated_ob.to_mesh()
        points = np.array([tuple(evaluated_ob.matrix_world @ v.co) for v in mesh.vertices])
        evaluated_ob.to_mesh_clear()
        x, y, z = vertices[frame].T
        np.testing.assert_allclose(points, np.stack([x, -z, y], axis=1), atol=1e-5, err_msg=f"frame {frame}")
    assert len(imported.data.polygons) == len(faces)
