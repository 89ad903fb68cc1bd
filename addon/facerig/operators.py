"""Operators: thin over api.py."""
import bpy
import numpy as np

from . import api, markers, mesh_io, native, preferences
from .errors import FaceRigError
from .registration import class_registrar


def _marker_size(world_points):
    """A display size for the markers: 4 % of the eye-corner distance (or of the spread)."""
    a, b = world_points.get("eye_outer_L"), world_points.get("eye_outer_R")
    if a is not None and b is not None:
        d = float(np.linalg.norm(np.subtract(a, b)))
    else:
        pts = np.array([p for p in world_points.values() if p is not None])
        d = float(np.linalg.norm(pts.max(0) - pts.min(0))) / 3.0 if len(pts) > 1 else 1.0
    return max(d * 0.04, 1e-6)


def _head_poll(cls, context, need_rig=False):
    """Whether a head operator can run; says why not (shown on the greyed-out button)."""
    obj = context.active_object
    if obj is None:
        cls.poll_message_set("Select the head mesh (no active object)")
        return False
    if obj.type != 'MESH':
        cls.poll_message_set("The active object '%s' is not a mesh" % obj.name)
        return False
    if context.mode != 'OBJECT':
        cls.poll_message_set("Switch to Object Mode")
        return False
    if not native.available():
        cls.poll_message_set("The native module is missing: see the Face Rig panel")
        return False
    if need_rig and not api.is_rigged(obj):
        cls.poll_message_set("'%s' has no Face Rig yet: run Auto-rig face" % obj.name)
        return False
    return True


class _Progress:
    """The window manager's progress indicator (the cursor's counter) over 0..1."""

    def __init__(self, context):
        self.wm = context.window_manager
        self.wm.progress_begin(0, 100)

    def __call__(self, fraction):
        self.wm.progress_update(int(fraction * 100))

    def end(self):
        self.wm.progress_end()


def _run(op, context, work):
    """work(progress) -> summary; reports the outcome or the failure's reason."""
    progress = _Progress(context)
    try:
        summary = work(progress)
    except FaceRigError as e:
        op.report({'ERROR'}, str(e))
        return {'CANCELLED'}
    finally:
        progress.end()
    notes = summary["notes"]
    op.report({'INFO'}, "Rigged '%s': %d muscles, %d shape keys in %.0f ms%s" % (
        summary["object"], summary["muscles"], summary["shape_keys"],
        summary["timings_ms"]["total"], ("; " + "; ".join(notes)) if notes else ""))
    return {'FINISHED'}


class FACERIG_OT_detect_landmarks(bpy.types.Operator):
    """Find the facial landmarks on the active mesh and mark each with an empty"""
    bl_idname = "facerig.detect_landmarks"
    bl_label = "Detect landmarks"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return _head_poll(cls, context)

    def execute(self, context):
        obj = context.active_object
        try:
            result = api.detect_landmarks(obj)
        except FaceRigError as e:
            self.report({'ERROR'}, str(e))
            return {'CANCELLED'}
        m = mesh_io.world_matrix(obj)
        points, confidences = {}, {}
        for name, lm in result["landmarks"].items():
            if lm is None:
                points[name] = None
                continue
            points[name] = tuple(mesh_io.transform_points(m, lm["xyz"])[0])
            confidences[name] = lm.get("confidence")
        found = [n for n, p in points.items() if p is not None]
        if not found:
            self.report({'ERROR'}, "'%s': no landmark found" % obj.name)
            return {'CANCELLED'}
        markers.write_markers(context.scene, points, source_name=obj.name,
                              size=_marker_size(points), confidences=confidences, head=obj)
        missing = sorted(n for n, p in points.items() if p is None)
        self.report({'INFO'}, "Found %d of %d landmarks on '%s'%s" % (
            len(found), len(points), obj.name,
            ("; not found: " + ", ".join(missing)) if missing else ""))
        return {'FINISHED'}


class FACERIG_OT_auto_rig(bpy.types.Operator):
    """Detect the landmarks of the active head mesh and build its muscle, jaw and eyelid rig"""
    bl_idname = "facerig.auto_rig"
    bl_label = "Auto-rig face"
    bl_options = {'REGISTER', 'UNDO'}
    __annotations__ = preferences.annotations()

    @classmethod
    def poll(cls, context):
        return _head_poll(cls, context)

    def invoke(self, context, event):
        for name, value in preferences.defaults(context).items():
            if not self.properties.is_property_set(name):
                setattr(self, name, value)
        return self.execute(context)

    def execute(self, context):
        options = {name: getattr(self, name) for name, *_ in preferences.OPTIONS}
        return _run(self, context, lambda progress: api.auto_rig(
            context.active_object, scene=context.scene, progress=progress, **options))


class FACERIG_OT_rebuild_rig(bpy.types.Operator):
    """Rebuild the rig from the landmark markers as they are now (after dragging some), without detecting again"""
    bl_idname = "facerig.rebuild_rig"
    bl_label = "Rebuild rig"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return _head_poll(cls, context, need_rig=True)

    def execute(self, context):
        return _run(self, context, lambda progress: api.rebuild(
            context.active_object, scene=context.scene, progress=progress))


class FACERIG_OT_remove_rig(bpy.types.Operator):
    """Remove the Face Rig and its markers from the active head: the mesh is as it was before"""
    bl_idname = "facerig.remove_rig"
    bl_label = "Remove rig"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return _head_poll(cls, context, need_rig=True)

    def execute(self, context):
        try:
            api.remove(context.active_object)
        except FaceRigError as e:
            self.report({'ERROR'}, str(e))
            return {'CANCELLED'}
        self.report({'INFO'}, "Removed the Face Rig from '%s'" % context.active_object.name)
        return {'FINISHED'}


classes = (FACERIG_OT_detect_landmarks, FACERIG_OT_auto_rig, FACERIG_OT_rebuild_rig, FACERIG_OT_remove_rig)
register, unregister = class_registrar(classes)
