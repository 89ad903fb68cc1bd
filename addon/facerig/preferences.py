"""The add-on's preferences: the native module's status, and the default
options for Auto-rig face.

`defaults()` also works when the add-on is imported without being enabled
(the tests do that), by falling back to the options' declared defaults.
"""
import bpy

from .registration import class_registrar

from . import native
from .api import OPTIONS as API_OPTIONS

ADDON_NAME = __package__

# (name, property type, description, extra keywords): the options a person
# sets in the UI, one table for the preferences and the operator's redo panel;
# the defaults are api.OPTIONS', so the UI and the Python API cannot drift apart.
OPTIONS = tuple((name, prop, API_OPTIONS[name], description, extra) for name, prop, description, extra in (
    ("use_colour", bpy.props.BoolProperty, "Find lips and brows from the skin colour", {}),
    ("use_axis_hint", bpy.props.BoolProperty,
     "Use Blender's -Y front / +Z up as a hint when the head is roughly so", {}),
    ("arkit_shapes", bpy.props.BoolProperty, "Add the 52 ARKit-named shape keys", {}),
    ("blink_steps", bpy.props.IntProperty, "In-between shape keys per blink, so the lid follows the eyeball",
     {"min": 1, "max": 8}),
    ("preset_actions", bpy.props.BoolProperty, "Make an Action per expression preset", {}),
    ("pictures", bpy.props.BoolProperty,
     "Curvature maps as colour attributes and the muscles as a curve object", {}),
))


def _label(name):
    return name.replace("_", " ").capitalize()


def annotations():
    return {name: prop(name=_label(name), default=default, description=description, **extra)
            for name, prop, default, description, extra in OPTIONS}


def draw_native_status(layout):
    """The module's file and version, or the diagnosis (never raises)."""
    if native.available():
        module = native.get()
        layout.label(text="Native module %s: %s" % (getattr(module, "__version__", "?"),
                                                     getattr(module, "__file__", "?")), icon='CHECKMARK')
        return
    box = layout.box()
    box.label(text="Native module missing", icon='ERROR')
    for line in (native.diagnosis() or "").splitlines():
        box.label(text=line.strip())


class FACERIG_AddonPreferences(bpy.types.AddonPreferences):
    bl_idname = ADDON_NAME
    __annotations__ = annotations()

    def draw(self, context):
        layout = self.layout
        draw_native_status(layout)
        column = layout.column()
        column.label(text="Defaults for Auto-rig face")
        for name, *_ in OPTIONS:
            column.prop(self, name)


def _enabled_preferences(context):
    """The enabled add-on's preferences, or None (imported but not enabled)."""
    addon = (context or bpy.context).preferences.addons.get(ADDON_NAME)
    return getattr(addon, "preferences", None) if addon else None


def defaults(context=None):
    """{option: value} for Auto-rig face: the user's preferences, else the declared defaults."""
    prefs = _enabled_preferences(context)
    if prefs is None:
        return {name: default for name, _, default, *_ in OPTIONS}
    return {name: getattr(prefs, name) for name, *_ in OPTIONS}


classes = (FACERIG_AddonPreferences,)
register, unregister = class_registrar(classes)
