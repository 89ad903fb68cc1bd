"""Operators: thin over api.py."""
import bpy

from . import api, markers, native, preferences
from .errors import FaceRigError
from .registration import class_registrar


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


class _HeadOperator:
    """What the operators on the active head share: undoable, and a poll that says why not."""
    bl_options = {'REGISTER', 'UNDO'}
    needs_rig = False

    @classmethod
    def poll(cls, context):
        return _head_poll(cls, context, need_rig=cls.needs_rig)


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


class FACERIG_OT_detect_landmarks(_HeadOperator, bpy.types.Operator):
    """Find the facial landmarks on the active mesh and mark each with an empty"""
    bl_idname = "facerig.detect_landmarks"
    bl_label = "Detect landmarks"

    def execute(self, context):
        obj = context.active_object
        try:
            result = api.detect_landmarks(obj)
        except FaceRigError as e:
            self.report({'ERROR'}, str(e))
            return {'CANCELLED'}
        points = result["landmarks"]
        missing = sorted(n for n, p in points.items() if p is None)
        if len(missing) == len(points):
            self.report({'ERROR'}, "'%s': no landmark found" % obj.name)
            return {'CANCELLED'}
        markers.mark_landmarks(context.scene, obj, points)
        self.report({'INFO'}, "Found %d of %d landmarks on '%s'%s" % (
            len(points) - len(missing), len(points), obj.name,
            ("; not found: " + ", ".join(missing)) if missing else ""))
        return {'FINISHED'}


class FACERIG_OT_auto_rig(_HeadOperator, bpy.types.Operator):
    """Detect the landmarks of the active head mesh and build its muscle, jaw and eyelid rig"""
    bl_idname = "facerig.auto_rig"
    bl_label = "Auto-rig face"
    __annotations__ = preferences.annotations()

    def invoke(self, context, event):
        for name, value in preferences.defaults(context).items():
            if not self.properties.is_property_set(name):
                setattr(self, name, value)
        return self.execute(context)

    def execute(self, context):
        options = {name: getattr(self, name) for name, *_ in preferences.OPTIONS}
        return _run(self, context, lambda progress: api.auto_rig(
            context.active_object, scene=context.scene, progress=progress, **options))


class FACERIG_OT_rebuild_rig(_HeadOperator, bpy.types.Operator):
    """Rebuild the rig from the landmark markers as they are now (after dragging some), without detecting again"""
    bl_idname = "facerig.rebuild_rig"
    bl_label = "Rebuild rig"
    needs_rig = True

    def execute(self, context):
        return _run(self, context, lambda progress: api.rebuild(
            context.active_object, scene=context.scene, progress=progress))


class FACERIG_OT_remove_rig(_HeadOperator, bpy.types.Operator):
    """Remove the Face Rig and its markers from the active head: the mesh is as it was before"""
    bl_idname = "facerig.remove_rig"
    bl_label = "Remove rig"
    needs_rig = True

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
