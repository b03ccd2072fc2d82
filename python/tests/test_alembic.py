"""Alembic as Blender writes it (issue 10's "at home where its users work"): a skinned,
shape-keyed column under a moving parent, exported by Blender (the `bpy` module, headless),
reads through `deformseg.read` as Blender evaluates every frame, and the CLI segments the
file as the package segments the arrays read from it."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import deformseg

bpy = pytest.importorskip("bpy", reason="bpy (Blender as a Python module, PyPI) is not installed")

from blender_scenes import FRAMES, blinking_prop, rock_copies, skinned_column  # noqa: E402 (needs bpy)
from command_line import cli_boundaries, cli_info  # noqa: E402
from joined_meshes import read_alone  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore::deformseg.Notice")

def evaluated(column) -> tuple[np.ndarray, np.ndarray]:
    """Every frame's world positions, in Alembic's Y-up, and the polygons fanned from their
    first corner (counter-clockwise, as Blender stores them)."""
    frames = []
    for frame in FRAMES:
        bpy.context.scene.frame_set(frame)
        graph = bpy.context.evaluated_depsgraph_get()
        evaluated_column = column.evaluated_get(graph)
        mesh = evaluated_column.to_mesh()
        world = evaluated_column.matrix_world
        frames.append([(p.x, p.z, -p.y) for p in (world @ v.co for v in mesh.vertices)])
        evaluated_column.to_mesh_clear()
    faces = [
        (polygon.vertices[0], polygon.vertices[k], polygon.vertices[k + 1])
        for polygon in column.data.polygons
        for k in range(1, len(polygon.vertices) - 1)
    ]
    return np.array(frames), np.array(faces)


def test_a_skinned_column_blender_exports_as_alembic_reads_as_blender_evaluates_it(tmp_path: Path) -> None:
    column = skinned_column()
    path = tmp_path / "column.abc"
    bpy.ops.wm.alembic_export(
        filepath=str(path), start=FRAMES[0], end=FRAMES[-1], uvs=False, normals=False
    )
    expected_vertices, expected_faces = evaluated(column)
    vertices, faces, info = deformseg.read(path)
    assert info["format"] == "alembic"
    assert info["frame_rate"] == pytest.approx(30.0)
    np.testing.assert_array_equal(faces, expected_faces)
    np.testing.assert_allclose(vertices, expected_vertices, atol=1e-5)
    # The column bends and swells: its frames are not one rigid motion of the first.
    assert np.abs(vertices[59] - vertices[0] - (vertices[59] - vertices[0]).mean(axis=0)).max() > 0.5
    assert cli_boundaries(path) == deformseg.segment(vertices, faces, method="auto").boundaries


@pytest.mark.parametrize("options", [{}, {"flatten": True}], ids=["defaults", "flattened"])
def test_blender_s_export_options_and_other_objects_read_as_the_same_mesh(tmp_path: Path, options) -> None:  # type: ignore[no-untyped-def]
    # Blender's defaults write UVs and normals; a camera, a light, a curve and an empty are
    # other schemas, left out; flatten drops the hierarchy (each object's own transform
    # carries its world placement).
    column = skinned_column()
    bpy.ops.object.camera_add(location=(0, -5, 2))
    bpy.ops.object.light_add(type="POINT", location=(1, 1, 3))
    bpy.ops.curve.primitive_bezier_curve_add(location=(0, 3, 0))
    bpy.ops.object.empty_add(location=(2, 2, 2))
    path = tmp_path / "column.abc"
    bpy.ops.wm.alembic_export(filepath=str(path), start=FRAMES[0], end=FRAMES[-1], **options)
    expected_vertices, expected_faces = evaluated(column)
    vertices, faces, info = deformseg.read(path)
    np.testing.assert_allclose(vertices, expected_vertices, atol=1e-5)
    np.testing.assert_array_equal(faces, expected_faces)
    assert info["format"] == "alembic"


def test_blender_s_triangulate_option_reads_with_the_first_frame_s_triangles(tmp_path: Path) -> None:
    # Blender triangulates each frame's shape anew (its "beauty" diagonals), so the bending
    # column's triangles change at the frame its quads bend; they cut the same polygons, so
    # the first frame's triangles serve every frame, with a notice (before session 41 the
    # archive was refused).
    column = skinned_column()
    path = tmp_path / "column.abc"
    bpy.ops.wm.alembic_export(filepath=str(path), start=FRAMES[0], end=FRAMES[-1], triangulate=True)
    expected_vertices, _ = evaluated(column)
    with pytest.warns(deformseg.Notice, match="triangulated anew at later samples, over the same polygons"):
        vertices, faces, _ = deformseg.read(path)
    np.testing.assert_allclose(vertices, expected_vertices, atol=1e-5)
    # Every triangle lies in one of the column's polygons, and each polygon of k corners
    # gives k − 2 of them: the polygons tiled, by other diagonals than the fan's.
    polygons = [frozenset(polygon.vertices) for polygon in column.data.polygons]
    assert len(faces) == sum(len(polygon) - 2 for polygon in polygons)
    assert all(any(set(triangle) <= polygon for polygon in polygons) for triangle in faces.tolist())
    assert cli_boundaries(path) == deformseg.segment(vertices, faces, method="auto").boundaries


def test_sub_frame_samples_for_motion_blur_read_one_sample_a_frame(tmp_path: Path) -> None:
    # Blender's Transform and Geometry Samples write several samples a frame; a shutter
    # opening a quarter frame early puts the frame's own sample second in each cycle.
    column = skinned_column()
    path = tmp_path / "blurred.abc"
    bpy.ops.wm.alembic_export(
        filepath=str(path), start=FRAMES[0], end=FRAMES[-1], uvs=False, normals=False,
        xsamples=2, gsamples=2, sh_open=-0.25, sh_close=0.25,
    )
    expected_vertices, _ = evaluated(column)
    with pytest.warns(deformseg.Notice, match="holds 2 samples a frame"):
        vertices, _, info = deformseg.read(path)
    assert info["frames"] == len(FRAMES)
    assert info["frame_rate"] == pytest.approx(30.0)
    np.testing.assert_allclose(vertices, expected_vertices, atol=1e-5)


def test_objects_reads_the_column_alone_as_its_rows_of_the_joined_scene(tmp_path: Path) -> None:
    column = skinned_column()
    blinking_prop()
    path = tmp_path / "scene.abc"
    bpy.ops.wm.alembic_export(
        filepath=str(path), start=FRAMES[0], end=FRAMES[-1], uvs=False, normals=False
    )
    expected_vertices, expected_faces = evaluated(column)
    # The prop is hidden from frame 30 on: read at every frame all the same, with a notice in
    # the package's terms.
    with pytest.warns(deformseg.Notice, match="hidden at some samples only") as notices:
        joined, joined_faces, info = deformseg.read(path)
    hidden = [str(n.message) for n in notices if "hidden at some samples" in str(n.message)]
    assert "objects=[...]" in hidden[0] and "--object" not in hidden[0], hidden[0]
    names = [mesh["name"] for mesh in info["meshes"]]
    assert len(names) == 2 and any(name.endswith("/Prop") or "/Prop/" in name for name in names)
    # Read alone, by its object's name: the same rows, its own faces, and no notice of the prop.
    vertices, faces, alone = read_alone(path, "Cylinder", joined, info, expected_vertices, expected_faces)
    assert not any("hidden" in notice for notice in alone["notices"])
    assert cli_boundaries(path, "--object", "Cylinder") == deformseg.segment(vertices, faces, method="auto").boundaries
    assert cli_info(path)["meshes"] == info["meshes"]


def test_an_object_that_selects_no_mesh_is_refused_in_the_package_s_terms(tmp_path: Path) -> None:
    skinned_column()
    path = tmp_path / "column.abc"
    bpy.ops.wm.alembic_export(filepath=str(path), start=FRAMES[0], end=FRAMES[-1])
    with pytest.raises(deformseg.FormatError, match=r"no mesh at or under an object `Cylindre`") as raised:
        deformseg.read(path, objects=["Cylindre"])
    assert "(given in objects=)" in str(raised.value) and "Cylinder" in str(raised.value)


def test_instances_read_as_their_sources_under_their_own_transforms(tmp_path: Path) -> None:
    # Blender's default export writes a collection instance's mesh once and each instance
    # as a reference to it (Alembic's instancing); before session 41 the instances were
    # passed over without a word. Each mesh read must be where Blender's flattened export,
    # which writes every copy, puts the mesh of the same name.
    rock_copies()
    instanced, flattened = tmp_path / "instanced.abc", tmp_path / "flattened.abc"
    # Which copies Blender 5.0.1 manages to write as instances varies from one export to the
    # next ("unable to export /Copy0/… as instance", when it meets a copy before its source),
    # sometimes none: exported again until the archive's bytes hold an instance.
    for _ in range(20):
        bpy.ops.wm.alembic_export(filepath=str(instanced), start=1, end=10)
        if b".instanceSource" in instanced.read_bytes():
            break
    else:
        pytest.fail("Blender wrote no instance in 20 exports")
    bpy.ops.wm.alembic_export(filepath=str(flattened), start=1, end=10, use_instancing=False)
    vertices, _, info = deformseg.read(instanced)
    expected, _, expected_info = deformseg.read(flattened)
    places = {mesh["name"]: mesh for mesh in expected_info["meshes"]}
    # The copies Blender did not write as instances are not in the archive at all: the
    # source and the instances it did write are read, and the notice counts those.
    names = [mesh["name"] for mesh in info["meshes"]]
    copies = [name for name in names if name.startswith("/Copy")]
    assert "/Rock/Cube" in names and copies, names
    counted = f"{len(copies)} instanced object{'s' if len(copies) > 1 else ''} (Alembic instancing) read as"
    assert any(counted in notice for notice in info["notices"]), info["notices"]
    for mesh in info["meshes"]:
        theirs = places[mesh["name"]]
        ours = vertices[:, mesh["first_vertex"] : mesh["first_vertex"] + mesh["vertices"]]
        rows = expected[:, theirs["first_vertex"] : theirs["first_vertex"] + theirs["vertices"]]
        np.testing.assert_allclose(ours, rows, atol=1e-6, err_msg=mesh["name"])
    # The copies move: their meshes are not all at rest.
    assert np.abs(vertices[-1] - vertices[0]).max() > 0.5
