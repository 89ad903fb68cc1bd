"""The "Face Rig" sidebar panels of the 3D Viewport: the buttons, and the
rig's sliders (the controller's properties) once the head is rigged."""
import bpy

from . import api, markers, native, preferences
from .registration import class_registrar

# How the controller's property groups are shown, in order.
_SLIDER_GROUPS = (("Expressions", lambda p: not p.startswith("viseme_")),
                  ("Mouth shapes", lambda p: p.startswith("viseme_")))


def _rigged_head(context):
    obj = context.active_object
    return obj if api.is_rigged(obj) else None


class FACERIG_PT_main(bpy.types.Panel):
    bl_label = "Face Rig"
    bl_idname = "FACERIG_PT_main"
    bl_space_type = 'VIEW_3D'
    bl_region_type = 'UI'
    bl_category = "Face Rig"

    def draw(self, context):
        layout = self.layout
        if not native.available():
            preferences.draw_native_status(layout)
            return
        obj = context.active_object
        layout.label(text="Head: %s" % (obj.name if obj else "none selected"), icon='MESH_DATA')
        column = layout.column(align=True)
        column.operator("facerig.auto_rig", icon='ARMATURE_DATA')
        column.operator("facerig.rebuild_rig", icon='FILE_REFRESH')
        column.operator("facerig.remove_rig", icon='X')
        layout.operator("facerig.detect_landmarks", icon='EMPTY_AXIS')
        count = len(markers.markers(head=obj)) if obj is not None else 0
        if count:
            layout.label(text="%d landmark markers in '%s'" % (count, markers.COLLECTION_NAME))
        head = _rigged_head(context)
        if head is not None:
            for note in api.rig_info(head).get("notes", []):
                layout.label(text=note, icon='INFO')


def _draw_sliders(layout, controller, names):
    column = layout.column(align=True)
    for name in names:
        if name in controller.keys():
            column.prop(controller, '["%s"]' % name, text=name.replace("_", " "), slider=True)


class _SlidersPanel:
    bl_space_type = 'VIEW_3D'
    bl_region_type = 'UI'
    bl_category = "Face Rig"
    bl_parent_id = "FACERIG_PT_main"

    @classmethod
    def poll(cls, context):
        return _rigged_head(context) is not None and api.controller(context.active_object) is not None


class FACERIG_PT_expressions(_SlidersPanel, bpy.types.Panel):
    bl_label = "Expressions"
    bl_idname = "FACERIG_PT_expressions"

    def draw(self, context):
        head = context.active_object
        controls = api.rig_info(head)["controls"]
        controller = api.controller(head)
        _draw_sliders(self.layout, controller, controls.get("jaw", []) + controls.get("blink", []))
        for title, wanted in _SLIDER_GROUPS:
            self.layout.label(text=title)
            _draw_sliders(self.layout, controller, [p for p in controls.get("preset", []) if wanted(p)])


class FACERIG_PT_muscles(_SlidersPanel, bpy.types.Panel):
    bl_label = "Muscles"
    bl_idname = "FACERIG_PT_muscles"
    bl_options = {'DEFAULT_CLOSED'}

    def draw(self, context):
        head = context.active_object
        _draw_sliders(self.layout, api.controller(head), api.rig_info(head)["controls"].get("muscle", []))


classes = (FACERIG_PT_main, FACERIG_PT_expressions, FACERIG_PT_muscles)
register, unregister = class_registrar(classes)
