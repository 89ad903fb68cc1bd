"""One Action per preset: the controller's slider eases in, holds, eases out.

Made with a fake user so they survive saving while unassigned: an animator
drops them on the controller's NLA track as strips.
"""
import bpy
import numpy as np

from . import record

# frame, value: in over 9 frames, hold 20, out over 10 (24 fps: about 1.6 s).
SHAPE = ((1, 0.0), (10, 1.0), (30, 1.0), (40, 0.0))


def make(head, properties, prefix):
    """Actions "<prefix><preset>" for the preset properties; returns their names."""
    names = []
    for prop in properties:
        action = bpy.data.actions.new(prefix + prop)
        action.id_root = 'OBJECT'
        action.use_fake_user = True
        record.tag(action, head, "action")
        curve = action.fcurves.new('["%s"]' % prop, index=0, action_group="FaceRig")
        curve.keyframe_points.add(len(SHAPE))
        curve.keyframe_points.foreach_set("co", np.asarray(SHAPE, dtype=np.float32).ravel())
        curve.update()
        names.append(action.name)
    return names
