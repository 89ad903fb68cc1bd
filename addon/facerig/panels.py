"""The "Face Rig" sidebar panel of the 3D Viewport."""
import bpy

from .registration import class_registrar

from . import markers, native


class FACERIG_PT_main(bpy.types.Panel):
    bl_label = "Face Rig"
    bl_idname = "FACERIG_PT_main"
    bl_space_type = 'VIEW_3D'
    bl_region_type = 'UI'
    bl_category = "Face Rig"

    def draw(self, context):
        layout = self.layout
        if not native.available():
            box = layout.box()
            box.label(text="Native module missing", icon='ERROR')
            for line in (native.diagnosis() or "").splitlines():
                box.label(text=line.strip())
            return
        obj = context.active_object
        layout.label(text="Head: %s" % (obj.name if obj else "none selected"), icon='MESH_DATA')
        layout.operator("facerig.detect_landmarks", icon='EMPTY_AXIS')
        count = len(markers.markers())
        if count:
            layout.label(text="%d landmark markers in '%s'" % (count, markers.COLLECTION_NAME))


classes = (FACERIG_PT_main,)
register, unregister = class_registrar(classes)
