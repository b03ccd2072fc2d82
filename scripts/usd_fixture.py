"""Writes the USD test fixture and, beside it, what Blender itself evaluates.

Run with Blender as a Python module (`pip install bpy==5.0.1`), from the repository's root:

    python scripts/usd_fixture.py crates/deformseg/tests/data/usd/arm-ball

It writes `arm-ball.usdc` (Blender's USD export with its defaults: the armature as a UsdSkel
skeleton and its animation, the shape key as a blend shape; 10 frames at 24 fps) and
`arm-ball.npz`: `vertices` (10 × 46 × 3 float64, every mesh's evaluated vertices in world
space, Z-up as Blender and its USD export keep them, joined in the stage's order: the ball,
then the arm) and `faces` (each polygon fanned from its first corner), the answer
`tests/usd_input.rs` reads the stage against.

The scene: a ball (8 segments, 5 rings) that squashes by a shape key as it moves 3 along x,
and a six-sided cylinder skinned to one bone that turns 0.8 rad about x, both keyed at
frames 1 and 10.
"""

import sys

import bpy
import numpy as np

FRAMES = range(1, 11)


def scene():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.mesh.primitive_uv_sphere_add(segments=8, ring_count=5)
    ball = bpy.context.object
    ball.name = "Ball"
    ball.shape_key_add(name="Basis")
    squash = ball.shape_key_add(name="Squash")
    for point in squash.data:
        point.co.z *= 0.5
    for frame, value, x in [(1, 0.0, 1.0), (10, 1.0, 4.0)]:
        squash.value = value
        squash.keyframe_insert("value", frame=frame)
        ball.location = (x, 2, 3)
        ball.keyframe_insert("location", frame=frame)
    bpy.ops.mesh.primitive_cylinder_add(vertices=6, depth=2, location=(0, 0, 1))
    arm = bpy.context.object
    arm.name = "Arm"
    bpy.ops.object.armature_add(location=(0, 0, 0))
    armature = bpy.context.object
    arm.select_set(True)
    armature.select_set(True)
    bpy.context.view_layer.objects.active = armature
    bpy.ops.object.parent_set(type="ARMATURE_AUTO")
    bone = armature.pose.bones[0]
    bone.rotation_mode = "XYZ"
    for frame, angle in [(1, 0.0), (10, 0.8)]:
        bone.rotation_euler = (angle, 0, 0)
        bone.keyframe_insert("rotation_euler", frame=frame)
    bpy.context.scene.frame_start = FRAMES[0]
    bpy.context.scene.frame_end = FRAMES[-1]
    return [ball, arm]


def evaluated(objects):
    """Every frame's world-space vertices of `objects`, joined, and their fanned faces."""
    frames, faces = [], []
    for frame in FRAMES:
        bpy.context.scene.frame_set(frame)
        graph = bpy.context.evaluated_depsgraph_get()
        rows = []
        for ob in objects:
            ev = ob.evaluated_get(graph)
            mesh = ev.to_mesh()
            rows.extend(ev.matrix_world @ v.co for v in mesh.vertices)
            ev.to_mesh_clear()
        frames.append([[c for c in row] for row in rows])
    offset = 0
    for ob in objects:
        for polygon in ob.data.polygons:
            corners = [offset + i for i in polygon.vertices]
            faces.extend([corners[0], corners[k], corners[k + 1]] for k in range(1, len(corners) - 1))
        offset += len(ob.data.vertices)
    return np.array(frames, dtype=np.float64), np.array(faces, dtype=np.int64)


def main(stem):
    objects = scene()
    bpy.ops.wm.usd_export(filepath=stem + ".usdc", export_animation=True)
    vertices, faces = evaluated(objects)
    np.savez(stem + ".npz", vertices=vertices, faces=faces)


if __name__ == "__main__":
    main(sys.argv[1])
