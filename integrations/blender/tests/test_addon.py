"""The Blender add-on, headless with the `bpy` module (issue 10): a column bent by a keyframed
Simple Deform modifier through three motions gets `seg N` markers within ±3 frames of the
changes; a rerun replaces its own markers and keeps the user's; the automatic method's
penalty sets how finely it cuts; the redo panel shows the settings the chosen method reads;
the NLA option makes one strip per segment; the packaged zip installs and enables from
Blender's preferences."""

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
    assert bpy.ops.deformseg.segment_deformation(theta1=0.6) == {"FINISHED"}
    markers = own_markers(scene)
    assert [name for _, name in markers] == ["seg 1", "seg 2", "seg 3"], markers
    assert markers[0][0] == 1
    for (frame, _), change in zip(markers[1:], CHANGES):
        assert abs(frame - change) <= 3, markers
    scene.timeline_markers.new("mine", frame=10)
    scene.timeline_markers.new("seg 9", frame=100)  # the user's, though it looks like ours
    assert bpy.ops.deformseg.segment_deformation(theta1=0.6) == {"FINISHED"}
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
        ("paper", "theta1", "auto_penalty"),
        ("auto", "auto_penalty", "theta1"),
        ("pca", "descriptor", "theta1"),
    ]:
        layout = _Layout()
        operator.draw(type("Redo", (), {"layout": layout, "method": method})(), None)
        assert shown in layout.drawn and hidden not in layout.drawn, (method, layout.drawn)
        assert set(layout.drawn) <= properties, layout.drawn
    everything = _Layout()
    for method in ("paper", "auto"):
        operator.draw(type("Redo", (), {"layout": everything, "method": method})(), None)
    assert set(everything.drawn) == properties, everything.drawn


def test_the_nla_option_makes_one_strip_per_segment(addon) -> None:
    scene, obj = build_scene()
    assert bpy.ops.deformseg.segment_deformation(theta1=0.6, split_nla=True) == {"FINISHED"}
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
    # No active mesh: the operator cannot run.
    assert not bpy.ops.deformseg.segment_deformation.poll()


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
assert bpy.ops.deformseg.segment_deformation(theta1=0.6) == {{"FINISHED"}}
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
