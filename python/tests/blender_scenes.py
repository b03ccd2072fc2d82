"""The Blender scenes that the Alembic and USD tests export: built with Blender as a Python
module (`bpy`), each function starting from an empty scene or adding to the current one."""

from __future__ import annotations

import bpy

FRAMES = range(1, 61)


def skinned_column():
    """A column of quads on a two-bone armature: still, then bending at its middle joint
    (frames 20–40), then swelling by a shape key (40–60), while its parent empty rises."""
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.context.preferences.edit.keyframe_new_interpolation_type = "LINEAR"
    scene = bpy.context.scene
    scene.render.fps = 30
    scene.frame_start, scene.frame_end = FRAMES[0], FRAMES[-1]
    bpy.ops.mesh.primitive_cylinder_add(vertices=8, depth=2.0, location=(0, 0, 1))
    column = bpy.context.active_object
    bpy.ops.object.transform_apply(location=True)
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.loopcut_slide(MESH_OT_loopcut={"number_cuts": 5, "edge_index": 2})
    bpy.ops.object.mode_set(mode="OBJECT")
    armature_data = bpy.data.armatures.new("Rig")
    rig = bpy.data.objects.new("Rig", armature_data)
    scene.collection.objects.link(rig)
    bpy.context.view_layer.objects.active = rig
    bpy.ops.object.mode_set(mode="EDIT")
    lower = armature_data.edit_bones.new("lower")
    lower.head, lower.tail = (0, 0, 0), (0, 0, 1)
    upper = armature_data.edit_bones.new("upper")
    upper.head, upper.tail, upper.parent = (0, 0, 1), (0, 0, 2), lower
    bpy.ops.object.mode_set(mode="OBJECT")
    for name in ("lower", "upper"):
        group = column.vertex_groups.new(name=name)
        for vertex in column.data.vertices:
            weight = min(max(vertex.co.z - 0.5, 0.0), 1.0)
            group.add([vertex.index], weight if name == "upper" else 1.0 - weight, "REPLACE")
    modifier = column.modifiers.new("Armature", "ARMATURE")
    modifier.object = rig
    bone = rig.pose.bones["upper"]
    bone.rotation_mode = "XYZ"
    for frame, angle in ((20, 0.0), (40, 1.0)):
        bone.rotation_euler = (angle, 0.0, 0.0)
        bone.keyframe_insert("rotation_euler", frame=frame)
    column.shape_key_add(name="Basis")
    swell = column.shape_key_add(name="Swell")
    for point in swell.data:
        point.co.x *= 1.5
        point.co.y *= 1.5
    for frame, value in ((40, 0.0), (60, 1.0)):
        swell.value = value
        swell.keyframe_insert("value", frame=frame)
    carrier = bpy.data.objects.new("Carrier", None)
    scene.collection.objects.link(carrier)
    column.parent = carrier
    rig.parent = carrier
    for frame, height in ((1, 0.0), (60, 3.0)):
        carrier.location = (0.5, -1.0, height)
        carrier.keyframe_insert("location", frame=frame)
    return column


def blinking_prop():
    """A cube beside the column that stretches over the frames and is hidden at render time
    from frame 30 (keyed visibility, which Blender writes as the object's `visible`)."""
    bpy.ops.mesh.primitive_cube_add(size=0.5, location=(3.0, 0.0, 0.5))
    prop = bpy.context.active_object
    prop.name = "Prop"
    for frame, scale, hidden in ((1, 1.0, False), (29, 1.5, False), (30, 1.5, True), (60, 2.0, True)):
        prop.scale = (scale, 1.0, 1.0)
        prop.keyframe_insert("scale", frame=frame)
        prop.hide_render = hidden
        prop.keyframe_insert("hide_render", frame=frame)
    return prop


def rock_copies() -> None:
    """A new scene of frames 1–10: a cube ("Rock") in a collection, and three empties
    instancing that collection, each rising and turning in its own way."""
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, 10
    rocks = bpy.data.collections.new("Rocks")
    scene.collection.children.link(rocks)
    bpy.ops.mesh.primitive_cube_add(size=1.0)
    rock = bpy.context.active_object
    rock.name = "Rock"
    for collection in rock.users_collection:
        collection.objects.unlink(rock)
    rocks.objects.link(rock)
    for i in range(3):
        copy = bpy.data.objects.new(f"Copy{i}", None)
        copy.instance_type = "COLLECTION"
        copy.instance_collection = rocks
        scene.collection.objects.link(copy)
        for frame, height in ((1, 0.0), (10, 1.0 + i)):
            copy.location = (3.0 * (i + 1), 0.0, height)
            copy.rotation_euler = (0.0, 0.0, 0.3 * i * height)
            copy.keyframe_insert("location", frame=frame)
            copy.keyframe_insert("rotation_euler", frame=frame)
