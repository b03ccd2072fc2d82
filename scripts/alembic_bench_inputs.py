"""Writes the Alembic archives BENCHMARKS.md times `deformseg segment` on, with Blender as
a Python module (`pip install bpy==5.0.1`):

    python scripts/alembic_bench_inputs.py OUT_DIR

- `OUT_DIR/sphere.abc`: one icosphere of 10,242 vertices (20,480 triangles) whose two shape
  keys ramp over 96 frames at 24 fps (a stretch, then a bulge): one large animated mesh.
- `OUT_DIR/sheet.abc` and `OUT_DIR/sheet-triangulated.abc`: a grid of 100 × 100 quads
  (10,201 vertices) that two shape keys bend over 96 frames, exported as quads and with
  Blender's Triangulate option, which cuts each quad anew as it bends: what checking each
  frame's new triangles (`io/alembic/retriangulation.rs`) costs when the archive is opened.
- `OUT_DIR/pieces.abc`: 400 cubes of 8 vertices, each keyed to rise and turn over 96 frames,
  as a fractured rigid-body simulation exports: many small meshes, their points constant,
  their transforms animated.

`deformseg convert OUT_DIR/X.abc OUT_DIR/X.npz` then gives the same frames as a plain array,
to time beside each.
"""

import sys
from pathlib import Path

import bpy


def empty_scene():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps = 24
    scene.frame_start, scene.frame_end = 1, 96
    bpy.context.preferences.edit.keyframe_new_interpolation_type = "LINEAR"


def export(path, triangulate=False):
    bpy.ops.wm.alembic_export(
        filepath=str(path), start=1, end=96, uvs=False, normals=False, triangulate=triangulate
    )


def ramp(first, second):
    """Keys shape key `first` from 0 to 1 over frames 1–48, then `second` over 49–96."""
    for key, (start, end) in ((first, (1, 48)), (second, (49, 96))):
        key.value = 0.0
        key.keyframe_insert("value", frame=start)
        key.value = 1.0
        key.keyframe_insert("value", frame=end)


def sphere(path):
    empty_scene()
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=6, radius=1.0)
    ball = bpy.context.active_object
    ball.shape_key_add(name="Basis")
    stretch = ball.shape_key_add(name="Stretch")
    for point in stretch.data:
        point.co.z *= 1.6
    bulge = ball.shape_key_add(name="Bulge")
    for point in bulge.data:
        point.co.x *= 1.0 + 0.5 * max(point.co.z, 0.0)
    ramp(stretch, bulge)
    export(path)


def sheet(path, triangulated_path):
    empty_scene()
    bpy.ops.mesh.primitive_grid_add(x_subdivisions=100, y_subdivisions=100, size=2)
    grid = bpy.context.active_object
    grid.shape_key_add(name="Basis")
    bend = grid.shape_key_add(name="Bend")
    for point in bend.data:
        point.co.z += 0.5 * point.co.x * point.co.x
    twist = grid.shape_key_add(name="Twist")
    for point in twist.data:
        point.co.z += 0.5 * point.co.x * point.co.y
    ramp(bend, twist)
    export(path)
    export(triangulated_path, triangulate=True)


def pieces(path):
    empty_scene()
    for i in range(400):
        bpy.ops.mesh.primitive_cube_add(size=0.1, location=(i % 20 * 0.2, i // 20 * 0.2, 0))
        cube = bpy.context.active_object
        cube.keyframe_insert("location", frame=1)
        cube.keyframe_insert("rotation_euler", frame=1)
        cube.location.z += 1.0 + 0.01 * i
        cube.rotation_euler = (0.01 * i, 0.5, 0.0)
        cube.keyframe_insert("location", frame=96)
        cube.keyframe_insert("rotation_euler", frame=96)
    export(path)


if __name__ == "__main__":
    out = Path(sys.argv[-1])
    out.mkdir(parents=True, exist_ok=True)
    sphere(out / "sphere.abc")
    sheet(out / "sheet.abc", out / "sheet-triangulated.abc")
    pieces(out / "pieces.abc")
