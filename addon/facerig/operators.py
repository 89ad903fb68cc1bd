"""Operators: thin over api.py."""
import bpy
import numpy as np

from . import api, markers, mesh_io, native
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


class FACERIG_OT_detect_landmarks(bpy.types.Operator):
    """Find the facial landmarks on the active mesh and mark each with an empty"""
    bl_idname = "facerig.detect_landmarks"
    bl_label = "Detect landmarks"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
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
        return True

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
                              size=_marker_size(points), confidences=confidences)
        missing = sorted(n for n, p in points.items() if p is None)
        self.report({'INFO'}, "Found %d of %d landmarks on '%s'%s" % (
            len(found), len(points), obj.name,
            ("; not found: " + ", ".join(missing)) if missing else ""))
        return {'FINISHED'}


classes = (FACERIG_OT_detect_landmarks,)
register, unregister = class_registrar(classes)
