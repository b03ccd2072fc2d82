"""The Blender add-on, headless with the `bpy` module (issue 10): a column bent by a keyframed
Simple Deform modifier through three motions gets `seg N` markers within ±3 frames of the
changes; a rerun replaces its own markers and keeps the user's; the automatic method's
penalty sets how finely it cuts; the redo panel shows the settings the chosen method reads;
the automatic method is the default, unset settings are the library's and each reaches it as
the chosen method reads it; the NLA option makes one strip per segment; the operator says why
it cannot run (no mesh active, a rig active) and reports the library's notices; the packaged
zip installs and enables from Blender's preferences."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

bpy = pytest.importorskip("bpy", reason="bpy (Blender as a Python module, PyPI) is not installed")

ROOT = Path(__file__).resolve().parents[3]
sys.path.insert(0, str(ROOT / "integrations" / "blender"))
sys.path.insert(0, str(Path(__file__).parent))
import deformseg_addon  # noqa: E402

from bent_column import CHANGES, build_scene, own_markers  # noqa: E402


@pytest.fixture()
def addon():
    deformseg_addon.register()
    yield
    deformseg_addon.unregister()


def test_markers_sit_at_the_motion_changes_and_a_rerun_replaces_only_its_own(addon) -> None:
    scene, _ = build_scene()
    assert bpy.ops.deformseg.segment_deformation(method="paper", theta1=0.6) == {"FINISHED"}
    markers = own_markers(scene)
    assert [name for _, name in markers] == ["seg 1", "seg 2", "seg 3"], markers
    assert markers[0][0] == 1
    for (frame, _), change in zip(markers[1:], CHANGES):
        assert abs(frame - change) <= 3, markers
    scene.timeline_markers.new("mine", frame=10)
    scene.timeline_markers.new("seg 9", frame=100)  # the user's, though it looks like ours
    assert bpy.ops.deformseg.segment_deformation(method="paper", theta1=0.6) == {"FINISHED"}
    assert own_markers(scene) == sorted(markers + [(100, "seg 9")])
    assert any(m.name == "mine" and m.frame == 10 for m in scene.timeline_markers)
    assert len(scene.timeline_markers) == len(markers) + 2


def test_the_automatic_method_needs_no_threshold(addon) -> None:
    scene, _ = build_scene()
    assert bpy.ops.deformseg.segment_deformation(method="auto") == {"FINISHED"}
    markers = own_markers(scene)
    assert markers[0][0] == 1
    for change in CHANGES:
        assert any(abs(frame - change) <= 3 for frame, _ in markers), (markers, CHANGES)


def test_the_automatic_method_s_penalty_sets_how_finely_it_cuts(addon) -> None:
    scene, _ = build_scene()
    assert bpy.ops.deformseg.segment_deformation(method="auto") == {"FINISHED"}
    learned = own_markers(scene)
    assert len(learned) >= 1 + len(CHANGES), learned
    # A penalty per segment above what any boundary saves leaves the range one segment.
    assert bpy.ops.deformseg.segment_deformation(method="auto", auto_penalty=1e6) == {"FINISHED"}
    assert own_markers(scene) == [(1, "seg 1")]
    # 0 stands for the learned penalty.
    assert bpy.ops.deformseg.segment_deformation(method="auto", auto_penalty=0.0) == {"FINISHED"}
    assert own_markers(scene) == learned


class _Layout:
    """Records the properties a panel draws."""

    def __init__(self) -> None:
        self.drawn: list[str] = []

    def prop(self, _owner: object, name: str) -> None:
        self.drawn.append(name)


def test_the_redo_panel_shows_the_settings_the_chosen_method_reads() -> None:
    operator = deformseg_addon.DEFORMSEG_OT_segment_deformation
    properties = set(operator.__annotations__)
    for method, shown, hidden in [
        ("paper", {"theta1"}, {"auto_penalty", "auto_smoothing"}),
        ("auto", {"auto_penalty", "auto_smoothing"}, {"theta1"}),
        ("pca", {"descriptor"}, {"theta1", "auto_smoothing"}),
    ]:
        layout = _Layout()
        operator.draw(type("Redo", (), {"layout": layout, "method": method})(), None)
        drawn = set(layout.drawn)
        assert shown <= drawn and not hidden & drawn, (method, layout.drawn)
        assert set(layout.drawn) <= properties, layout.drawn
    everything = _Layout()
    for method in ("paper", "auto"):
        operator.draw(type("Redo", (), {"layout": everything, "method": method})(), None)
    assert set(everything.drawn) == properties, everything.drawn


def test_the_automatic_method_is_the_default_and_unset_settings_are_the_library_s(addon) -> None:
    import deformseg

    properties = bpy.ops.deformseg.segment_deformation.get_rna_type().properties
    assert properties["method"].default == "auto"
    scene, _ = build_scene()
    assert bpy.ops.deformseg.segment_deformation() == {"FINISHED"}
    unasked = own_markers(scene)
    assert bpy.ops.deformseg.segment_deformation(method="auto") == {"FINISHED"}
    assert own_markers(scene) == unasked
    # The paper's method with no θ1 or θ2 runs on the library's (the add-on has none of its
    # own: its properties' own default, 0, is no θ1 the library takes).
    assert bpy.ops.deformseg.segment_deformation(method="paper") == {"FINISHED"}
    assert own_markers(scene)[0] == (1, "seg 1")
    # Unset ones are written into the operator, for the redo panel; set ones are kept.
    written = {}

    class Unset:
        properties = type("Properties", (), {"is_property_set": lambda self, name: name == "theta2"})()

        def __setattr__(self, name, value):
            written[name] = value

    deformseg_addon.DEFORMSEG_OT_segment_deformation.take_library_defaults(Unset(), deformseg)
    library = deformseg.defaults()
    assert written == {name: library[name] for name in ("theta1", "auto_smoothing")}


def test_the_settings_reach_the_library_as_the_chosen_method_reads_them(addon, monkeypatch) -> None:
    import deformseg

    asked = []
    segment = deformseg.segment

    def recorded(vertices, faces, **options):
        asked.append(options)
        return segment(vertices, faces, **options)

    monkeypatch.setattr(deformseg, "segment", recorded)
    build_scene()
    library = deformseg.defaults()
    for settings, expected in [
        ({}, {"method": "auto", "auto_smoothing": library["auto_smoothing"]}),
        ({"auto_smoothing": 3, "auto_penalty": 5.0}, {"method": "auto", "auto_smoothing": 3, "auto_penalty": 5.0}),
        ({"method": "paper"}, {"method": "paper", "theta1": library["theta1"]}),
        ({"method": "paper", "theta1": 0.6, "descriptor": "rotation"}, {"method": "paper", "theta1": 0.6, "descriptor": "rotation"}),
        ({"method": "pelt", "theta1": 0.6, "auto_smoothing": 3}, {"method": "pelt"}),
    ]:
        assert bpy.ops.deformseg.segment_deformation(**settings) == {"FINISHED"}
        options = asked.pop()
        assert options.pop("theta2") == pytest.approx(library["theta2"])
        assert options == pytest.approx(expected), settings


def test_the_nla_option_makes_one_strip_per_segment(addon) -> None:
    scene, obj = build_scene()
    assert bpy.ops.deformseg.segment_deformation(method="paper", theta1=0.6, split_nla=True) == {"FINISHED"}
    tracks = [t for t in obj.animation_data.nla_tracks if t.name == deformseg_addon.NLA_TRACK]
    assert len(tracks) == 1
    strips = sorted(tracks[0].strips, key=lambda s: s.frame_start)
    assert len(strips) == len(own_markers(scene)) == 3
    assert [round(s.frame_start) for s in strips] == [f for f, _ in own_markers(scene)]


def test_the_operator_is_in_the_menus_and_reports_failures(addon) -> None:
    assert hasattr(bpy.types, "DEFORMSEG_OT_segment_deformation")
    for menu in ("TIME_MT_view", "VIEW3D_MT_object"):
        assert deformseg_addon.menu_entry in getattr(bpy.types, menu).draw._draw_funcs, menu
    bpy.ops.wm.read_factory_settings(use_empty=True)
    # No active mesh: the operator cannot run, and says why.
    assert not bpy.ops.deformseg.segment_deformation.poll()
    with pytest.raises(RuntimeError, match="No active object"):
        bpy.ops.deformseg.segment_deformation()


def test_a_rig_selected_instead_of_its_mesh_is_told_to_select_the_mesh(addon) -> None:
    """Regression: with a character's armature active (as it is while animating), the menu
    entry was greyed out with no reason given."""
    build_scene()
    rig = bpy.data.objects.new("Rig", bpy.data.armatures.new("Rig"))
    bpy.context.scene.collection.objects.link(rig)
    bpy.context.view_layer.objects.active = rig
    assert not bpy.ops.deformseg.segment_deformation.poll()
    with pytest.raises(RuntimeError, match="The active object, Rig, is armature, not a mesh"):
        bpy.ops.deformseg.segment_deformation()


def test_the_library_s_notices_are_reported_after_the_count(addon, capfd) -> None:
    """Regression: the notices were dropped, so an object moved only by its transform (its
    mesh never deforms) got one marker and "1 segments", with no word why."""
    scene, obj = build_scene()
    obj.modifiers.clear()
    obj.animation_data_clear()
    for frame in (1, 120):
        obj.location = (0.0, 0.0, 0.05 * frame)
        obj.keyframe_insert("location", frame=frame)
    capfd.readouterr()
    assert bpy.ops.deformseg.segment_deformation() == {"FINISHED"}
    printed = capfd.readouterr().out
    assert own_markers(scene) == [(1, "seg 1")]
    assert "Info: deformseg: 1 segment in" in printed, printed
    warning = printed.index("Warning: deformseg: ")
    assert "no deformation" in printed[warning:] and warning > printed.index("Info: deformseg: ")


def test_a_mesh_of_rigid_parts_is_told_of_the_operator_s_descriptor(addon, capfd) -> None:
    """Regression: the notice of a mesh of rigid parts told an animator to pass
    `--descriptor strain` (a flag of the command line; `descriptor="strain"` in Python), where
    the operator has its Descriptor setting. Two tetrahedra, each wholly on one bone of a
    rig, one of them turning: a robot's kind of motion."""
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, 60
    corners = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)]
    points = corners + [(x + 3.0, y, z) for x, y, z in corners]
    sides = [(0, 1, 2), (0, 1, 3), (0, 2, 3), (1, 2, 3)]
    faces = [(4 * k + a, 4 * k + b, 4 * k + c) for k in range(2) for a, b, c in sides]
    mesh = bpy.data.meshes.new("parts")
    mesh.from_pydata(points, [], faces)
    obj = bpy.data.objects.new("Parts", mesh)
    armature = bpy.data.armatures.new("rig")
    rig = bpy.data.objects.new("Rig", armature)
    for each in (obj, rig):
        scene.collection.objects.link(each)
    bpy.context.view_layer.objects.active = rig
    bpy.ops.object.mode_set(mode="EDIT")
    for name, x in (("fixed", 0.3), ("turning", 3.3)):
        bone = armature.edit_bones.new(name)
        bone.head, bone.tail = (x, 0.3, 0.0), (x, 0.3, 1.0)
    bpy.ops.object.mode_set(mode="OBJECT")
    for name, indices in (("fixed", range(4)), ("turning", range(4, 8))):
        obj.vertex_groups.new(name=name).add(list(indices), 1.0, "REPLACE")
    obj.modifiers.new("Rig", "ARMATURE").object = rig
    turning = rig.pose.bones["turning"]
    turning.rotation_mode = "XYZ"
    for frame, angle in ((1, 0.0), (30, 0.0), (60, 1.5)):
        turning.rotation_euler = (0.0, angle, 0.0)
        turning.keyframe_insert("rotation_euler", frame=frame)
    bpy.context.view_layer.objects.active = obj
    capfd.readouterr()
    assert bpy.ops.deformseg.segment_deformation() == {"FINISHED"}
    printed = capfd.readouterr().out
    assert "a mesh of rigid parts" in printed, printed
    assert "(Descriptor set to Strain keeps strain)" in printed, printed
    assert "descriptor=" not in printed and "--descriptor" not in printed, printed


def test_the_packaged_zip_installs_and_enables_from_preferences(tmp_path: Path) -> None:
    subprocess.run(["sh", str(ROOT / "scripts" / "package_blender_addon.sh"), str(tmp_path)], check=True)
    archive = tmp_path / "deformseg-blender-addon.zip"
    assert archive.exists()
    # In a Blender of its own whose user folders are in tmp_path, so that installing touches
    # nothing of the user's.
    script = f"""
import sys
sys.path.insert(0, {str(Path(__file__).parent)!r})
import bpy
from bent_column import build_scene, own_markers
scene, _ = build_scene()
assert bpy.ops.preferences.addon_install(filepath={str(archive)!r}, overwrite=True) == {{"FINISHED"}}
assert bpy.ops.preferences.addon_enable(module="deformseg_addon") == {{"FINISHED"}}
import deformseg_addon
assert deformseg_addon.__file__.startswith({str(tmp_path)!r}), deformseg_addon.__file__
assert bpy.ops.deformseg.segment_deformation() == {{"FINISHED"}}
print(len(own_markers(scene)))
"""
    environment = {
        **__import__("os").environ,
        "HOME": str(tmp_path),
        "BLENDER_USER_RESOURCES": str(tmp_path / "blender"),
        "BLENDER_USER_SCRIPTS": str(tmp_path / "blender" / "scripts"),
        "BLENDER_USER_CONFIG": str(tmp_path / "blender" / "config"),
    }
    ran = subprocess.run([sys.executable, "-c", script], env=environment, capture_output=True, text=True)
    assert ran.returncode == 0, ran.stderr
    assert ran.stdout.strip().splitlines()[-1] == "3", ran.stdout


def test_the_readme_s_blender_example_runs_as_written() -> None:
    import re

    readme = (ROOT / "README.md").read_text()
    section = readme[readme.index("## Blender\n") : readme.index("## The library\n")]
    (block,) = re.findall(r"```python\n(.*?)```", section, re.S)
    ran = subprocess.run([sys.executable, "-c", block], cwd=ROOT, capture_output=True, text=True)
    assert ran.returncode == 0, ran.stderr
    assert ran.stdout.strip().splitlines()[-1] == "[(1, 'seg 1'), (41, 'seg 2'), (81, 'seg 3')]"
