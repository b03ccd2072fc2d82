"""Writes the Alembic test fixture and, beside it, what Blender itself evaluates.

Run with Blender as a Python module (`pip install bpy==5.0.1`), from the repository's root:

    python scripts/alembic_fixture.py crates/deformseg/tests/data/alembic/sheet-arm-ground

It writes `sheet-arm-ground.abc` (Blender's Alembic export, Ogawa, 32 frames at 24 fps) and
`sheet-arm-ground.npz`: `vertices` (32 × 52 × 3 float64, every mesh's vertices in world space,
converted to Alembic's Y-up as Blender's exporter converts them, joined in the archive's
depth-first order: the ground, the sheet, the arm) and `faces` (each polygon fanned from its first corner, counter-clockwise as Blender
stores it), the answer `tests/alembic_input.rs` reads the Alembic file against.

The scene: a 6 × 6 sheet of quads that bends over frames 1–16 and twists over frames 17–32
(two shape keys with linear keys, so the truth is one boundary at frame 16, 0-based), moving
up as it goes; a cube parented to the sheet, turning about its own axis (rigid, with no
strain); and a cube that never moves.
"""

import sys

import bpy
import numpy as np

FRAMES = range(1, 33)


def linear_keys():
    bpy.context.preferences.edit.keyframe_new_interpolation_type = "LINEAR"


def sheet():
    bpy.ops.mesh.primitive_grid_add(x_subdivisions=5, y_subdivisions=5, size=2)
    grid = bpy.context.active_object
    grid.name = "A_Sheet"
    grid.shape_key_add(name="Basis")
    bend = grid.shape_key_add(name="Bend")
    for point in bend.data:
        point.co.z += 0.4 * point.co.x * point.co.x
    twist = grid.shape_key_add(name="Twist")
    for point in twist.data:
        point.co.z += 0.4 * point.co.x * point.co.y
    for key, (start, end) in ((bend, (1, 16)), (twist, (17, 32))):
        key.value = 0.0
        key.keyframe_insert("value", frame=start)
        key.value = 1.0
        key.keyframe_insert("value", frame=end)
    grid.location = (1.0, 2.0, 0.0)
    grid.keyframe_insert("location", frame=1)
    grid.location = (1.0, 2.0, 1.5)
    grid.keyframe_insert("location", frame=32)
    return grid


def arm(parent):
    bpy.ops.mesh.primitive_cube_add(size=0.4, location=(0.5, 0.0, 0.6))
    cube = bpy.context.active_object
    cube.name = "B_Arm"
    cube.parent = parent
    cube.rotation_euler = (0.0, 0.0, 0.0)
    cube.keyframe_insert("rotation_euler", frame=1)
    cube.rotation_euler = (0.3, 0.0, 1.2)
    cube.keyframe_insert("rotation_euler", frame=32)
    return cube


def ground():
    bpy.ops.mesh.primitive_cube_add(size=0.5, location=(-2.0, 0.0, -1.0))
    cube = bpy.context.active_object
    cube.name = "C_Ground"
    cube.scale = (2.0, 1.0, 0.5)
    return cube


def evaluated(objects):
    """Every frame's world positions (Y-up) and the fanned faces, joined in `objects` order."""
    frames, faces, base = [], [], 0
    for frame in FRAMES:
        bpy.context.scene.frame_set(frame)
        graph = bpy.context.evaluated_depsgraph_get()
        positions = []
        for obj in objects:
            evaluated_object = obj.evaluated_get(graph)
            mesh = evaluated_object.to_mesh()
            world = evaluated_object.matrix_world
            for vertex in mesh.vertices:
                x, y, z = world @ vertex.co
                positions.append((x, z, -y))
            if frame == FRAMES[0]:
                for polygon in mesh.polygons:
                    corners = [base + v for v in polygon.vertices]
                    for i in range(1, len(corners) - 1):
                        faces.append((corners[0], corners[i], corners[i + 1]))
                base += len(mesh.vertices)
            evaluated_object.to_mesh_clear()
        frames.append(positions)
    return np.array(frames, dtype=np.float64), np.array(faces, dtype=np.int32)


def main(stem):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps = 24
    scene.frame_start, scene.frame_end = FRAMES[0], FRAMES[-1]
    linear_keys()
    sheet_object = sheet()
    arm_object = arm(sheet_object)
    # The archive's depth-first order, as Blender 5.0.1 writes this scene (the test that
    # reads the two files would fail if it wrote another).
    objects = [ground(), sheet_object, arm_object]
    bpy.ops.wm.alembic_export(
        filepath=stem + ".abc",
        start=FRAMES[0],
        end=FRAMES[-1],
        uvs=False,
        normals=False,
        triangulate=False,
    )
    vertices, faces = evaluated(objects)
    np.savez(stem + ".npz", vertices=vertices, faces=faces)


if __name__ == "__main__":
    main(sys.argv[-1])
