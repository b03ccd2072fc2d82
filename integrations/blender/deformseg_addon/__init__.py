"""deformseg for Blender: "Segment Deformation" marks where the active mesh's deformation
changes, as timeline markers `seg N`, and can split its action into one NLA strip per segment.

Thin: it evaluates the mesh (modifiers, armature, shape keys) frame by frame and hands the
vertex positions to the deformseg Python package, which does all the work.
"""

from __future__ import annotations

import time
import warnings

import bpy
import numpy as np

bl_info = {
    "name": "deformseg: Segment Deformation",
    "author": "deformseg",
    "version": (0, 1, 0),
    "blender": (4, 2, 0),
    "location": "Timeline > View, Dope Sheet > Marker, 3D View > Object",
    "description": "Temporal segmentation of the active mesh's deformation (Luo, Seo, Cordier)",
    "category": "Animation",
}

# The package's notices name its keywords where they say what to change; an animator has
# the operator's Descriptor instead. Whole phrases, as the library writes them.
BLENDER_TERMS = (
    ('descriptor="strain" keeps strain', "Descriptor set to Strain keeps strain"),
    (
        'descriptor="rotation" or "strain+rotation"',
        "Descriptor set to Rotation or to Strain and rotation",
    ),
)


def in_blender_terms(notice):
    """A notice of the package with the keywords it names as the operator's settings."""
    for python, blender in BLENDER_TERMS:
        notice = notice.replace(python, blender)
    return notice


# The markers this add-on made, by name, kept on the scene so that a rerun replaces only them.
OWN_MARKERS = "deformseg_markers"
NLA_TRACK = "deformseg segments"

METHODS = [(m, m, "") for m in ("paper", "auto", "pca", "ppca", "pca-both", "pelt")]
DESCRIPTORS = [
    (
        "default",
        "Default",
        "Strain; with the automatic method, rotation for a mesh of rigid parts (a robot) "
        "and strain with rotation where a sequence is no face's expressions",
    ),
    ("strain", "Strain", "The paper's per-triangle strain"),
    ("rotation", "Rotation", "Each triangle's turn relative to the whole mesh (rigid parts)"),
    ("strain+rotation", "Strain and rotation", "Both, each normalised with its own δ"),
]


def _deformseg():
    try:
        import deformseg
    except ImportError as error:  # pragma: no cover - said to the user in the report
        raise RuntimeError(
            "the deformseg Python package is not importable from Blender's Python: install it "
            "there with `<blender python> -m pip install ./python` from a deformseg clone"
        ) from error
    return deformseg


def evaluated_frames(context, obj, report_progress=True):
    """(vertices (M, V, 3) float64, faces (F, 3)) of `obj` evaluated at every frame of the
    scene's range, modifiers, armature and shape keys included."""
    scene = context.scene
    frames = range(scene.frame_start, scene.frame_end + 1)
    window_manager = context.window_manager
    if report_progress:
        window_manager.progress_begin(0, len(frames))
    current = scene.frame_current
    positions, faces = [], None
    try:
        for index, frame in enumerate(frames):
            scene.frame_set(frame)
            depsgraph = context.evaluated_depsgraph_get()
            evaluated = obj.evaluated_get(depsgraph)
            mesh = evaluated.to_mesh()
            try:
                coordinates = np.empty(len(mesh.vertices) * 3)
                mesh.vertices.foreach_get("co", coordinates)
                if faces is None:
                    mesh.calc_loop_triangles()
                    faces = np.empty(len(mesh.loop_triangles) * 3, dtype=np.int64)
                    mesh.loop_triangles.foreach_get("vertices", faces)
                    faces = faces.reshape(-1, 3)
                elif coordinates.size != positions[0].size:
                    raise RuntimeError(
                        f"frame {frame} has {coordinates.size // 3} vertices, frame "
                        f"{scene.frame_start} {positions[0].size // 3}: the mesh's "
                        "connectivity must not change over the range"
                    )
            finally:
                evaluated.to_mesh_clear()
            positions.append(coordinates.reshape(-1, 3))
            if report_progress:
                window_manager.progress_update(index)
    finally:
        scene.frame_set(current)
        if report_progress:
            window_manager.progress_end()
    return np.stack(positions), faces


def replace_markers(scene, starts):
    """Removes the markers this add-on added before (never the user's) and adds `seg N` at
    each segment's first frame."""
    own = set(scene.get(OWN_MARKERS, []))
    for marker in list(scene.timeline_markers):
        if marker.name in own:
            scene.timeline_markers.remove(marker)
    names = []
    for number, frame in enumerate(starts, start=1):
        name = f"seg {number}"
        scene.timeline_markers.new(name, frame=frame)
        names.append(name)
    scene[OWN_MARKERS] = names


def animated_action(obj):
    """The action that moves `obj`: its own, else its armature's."""
    for candidate in [obj] + [m.object for m in obj.modifiers if m.type == "ARMATURE" and m.object]:
        data = candidate.animation_data
        if data and data.action:
            return candidate, data.action
    if obj.parent and obj.parent.animation_data and obj.parent.animation_data.action:
        return obj.parent, obj.parent.animation_data.action
    return None, None


def split_into_strips(obj, segments):
    """One NLA strip per segment, of the action that moves `obj`, on a track of its own (made
    anew each run). Returns the number of strips, or None when nothing is animated."""
    owner, action = animated_action(obj)
    if action is None:
        return None
    data = owner.animation_data
    for track in list(data.nla_tracks):
        if track.name == NLA_TRACK:
            data.nla_tracks.remove(track)
    track = data.nla_tracks.new()
    track.name = NLA_TRACK
    slot = getattr(data, "action_slot", None)
    for number, (start, end) in enumerate(segments, start=1):
        strip = track.strips.new(f"seg {number}", int(start), action)
        if slot is not None and hasattr(strip, "action_slot"):
            strip.action_slot = slot
        strip.action_frame_start = start
        strip.action_frame_end = end + 1
        strip.frame_start = start
        strip.frame_end = end + 1
    return len(track.strips)


class DEFORMSEG_OT_segment_deformation(bpy.types.Operator):
    """Split the active mesh's animation into segments of similar deformation"""

    bl_idname = "deformseg.segment_deformation"
    bl_label = "Segment Deformation"
    bl_options = {"REGISTER", "UNDO"}

    # θ1 and θ2 have no default of their own: while the user has not set one, it is the
    # library's (deformseg.defaults(), take_library_defaults), so that its value lives once,
    # in the library.
    theta1: bpy.props.FloatProperty(
        name="θ1", description="ρ = θ1 · max D_s (the paper's method)", min=0.001, max=1.0
    )
    theta2: bpy.props.FloatProperty(
        name="θ2", description="Merge segments shorter than θ2 · frames", min=0.0, max=1.0
    )
    # The automatic method needs no per-sequence value: an animator does not know a θ1.
    method: bpy.props.EnumProperty(name="Method", items=METHODS, default="auto")
    # 0 stands for the learned penalty, so that its value lives once, in the library.
    auto_penalty: bpy.props.FloatProperty(
        name="Penalty β",
        description=(
            "The automatic method's penalty per segment, in frames: larger gives fewer "
            "segments. 0: the penalty learned on the labelled corpus"
        ),
        default=0.0,
        min=0.0,
        soft_max=50.0,
    )
    # Like θ1 and θ2, the library's until the user sets it.
    auto_smoothing: bpy.props.IntProperty(
        name="Smoothing passes",
        description=(
            "The automatic method's first pass smooths each frame over the mesh this many "
            "times before measuring it, so that vertex noise does not hide a face's rest "
            "between expressions (0: none)"
        ),
        min=0,
        soft_max=32,
    )
    descriptor: bpy.props.EnumProperty(name="Descriptor", items=DESCRIPTORS, default="default")
    split_nla: bpy.props.BoolProperty(
        name="Split into NLA strips", description="One NLA strip per segment", default=False
    )

    def draw(self, context):
        # Only the settings the chosen method reads: θ1 is the paper's, β the automatic one's.
        layout = self.layout
        layout.prop(self, "method")
        if self.method == "paper":
            layout.prop(self, "theta1")
        if self.method == "auto":
            layout.prop(self, "auto_penalty")
            layout.prop(self, "auto_smoothing")
        for name in ("theta2", "descriptor", "split_nla"):
            layout.prop(self, name)

    def take_library_defaults(self, deformseg):
        """θ1, θ2 and the smoothing passes that the user has not set become the library's,
        written into the operator so that the redo panel shows the values used (and a redo
        keeps them)."""
        for name, value in deformseg.defaults().items():
            if not self.properties.is_property_set(name):
                setattr(self, name, value)

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        if obj is None:
            cls.poll_message_set("No active object: select the mesh whose deformation to segment")
            return False
        if obj.type != "MESH":
            # Most often the rig of a character: its mesh is what deforms.
            cls.poll_message_set(
                f"The active object, {obj.name}, is {obj.type.lower()}, not a mesh: select "
                "the mesh it moves"
            )
            return False
        return True

    def execute(self, context):
        start = time.perf_counter()
        try:
            deformseg = _deformseg()
            self.take_library_defaults(deformseg)
            vertices, faces = evaluated_frames(context, context.active_object)
            options = dict(theta2=self.theta2, method=self.method)
            if self.descriptor != "default":
                options["descriptor"] = self.descriptor
            if self.method == "paper":
                options["theta1"] = self.theta1
            if self.method == "auto":
                options["auto_smoothing"] = self.auto_smoothing
                if self.auto_penalty > 0.0:
                    options["auto_penalty"] = self.auto_penalty
            with warnings.catch_warnings():
                # The notices are reported below, where an animator sees them.
                warnings.simplefilter("ignore", deformseg.Notice)
                result = deformseg.segment(vertices, faces, **options)
        except Exception as error:  # every failure is reported, none crashes Blender
            self.report({"ERROR"}, f"deformseg: {error}")
            return {"CANCELLED"}
        scene = context.scene
        segments = [(scene.frame_start + s.start, scene.frame_start + s.end) for s in result.segments]
        replace_markers(scene, [first for first, _ in segments])
        note = ""
        if self.split_nla:
            strips = split_into_strips(context.active_object, segments)
            note = "; nothing is animated to split" if strips is None else f"; {counted(strips, 'NLA strip')}"
        seconds = time.perf_counter() - start
        self.report({"INFO"}, f"deformseg: {counted(len(segments), 'segment')} in {seconds:.2f} s{note}")
        # After the summary, so that the status bar shows the last of them: what the library
        # says of the result (no deformation, a mesh of rigid parts), as the CLI's notes.
        for notice in result.notices:
            self.report({"WARNING"}, f"deformseg: {in_blender_terms(notice)}")
        return {"FINISHED"}


def counted(count, noun):
    """`1 segment`, `3 segments`."""
    return f"{count} {noun}" if count == 1 else f"{count} {noun}s"


def menu_entry(self, context):
    self.layout.operator(DEFORMSEG_OT_segment_deformation.bl_idname)


MENUS = ("TIME_MT_view", "DOPESHEET_MT_marker", "VIEW3D_MT_object")


def register():
    bpy.utils.register_class(DEFORMSEG_OT_segment_deformation)
    for name in MENUS:
        menu = getattr(bpy.types, name, None)
        if menu is not None:
            menu.append(menu_entry)


def unregister():
    for name in MENUS:
        menu = getattr(bpy.types, name, None)
        if menu is not None:
            menu.remove(menu_entry)
    bpy.utils.unregister_class(DEFORMSEG_OT_segment_deformation)
