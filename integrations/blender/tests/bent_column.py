"""A column bent by a keyframed Simple Deform modifier through three motions, in a blank
scene: the add-on tests' input, importable without the add-on."""

from __future__ import annotations

import math

import bpy
import numpy as np

CHANGES = [41, 81]  # the second and third motions' first frames (the scene starts at 1)


def column_mesh(rings: int = 12, around: int = 12) -> tuple[np.ndarray, list[tuple[int, int, int]]]:
    points, faces = [], []
    for ring in range(rings):
        for k in range(around):
            angle = 2 * math.pi * k / around
            points.append((0.3 * math.cos(angle), 0.3 * math.sin(angle), 0.25 * ring))
    for ring in range(rings - 1):
        for k in range(around):
            a, b = ring * around + k, ring * around + (k + 1) % around
            faces += [(a, b, b + around), (a, b + around, a + around)]
    return np.array(points), faces


def build_scene():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, 120
    points, faces = column_mesh()
    mesh = bpy.data.meshes.new("column")
    mesh.from_pydata(points.tolist(), [], faces)
    obj = bpy.data.objects.new("Column", mesh)
    scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    bend = obj.modifiers.new("Bend", "SIMPLE_DEFORM")
    bend.deform_method = "BEND"
    bend.deform_axis = "X"
    poses = [0.3, 1.8, 0.5]  # three motions: bent a little, much, a little again
    for frame in range(1, 121):
        bend.angle = poses[(frame - 1) // 40] + 0.05 * math.sin(frame)
        obj.keyframe_insert(data_path='modifiers["Bend"].angle', frame=frame)
    return scene, obj


def own_markers(scene):
    return sorted((m.frame, m.name) for m in scene.timeline_markers if m.name.startswith("seg "))
