"""Face Rig: finds facial landmarks on a head mesh (and, later, rigs it)."""

bl_info = {
    "name": "Face Rig",
    "author": "facerig",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "3D Viewport > Sidebar > Face Rig",
    "description": "Detects facial landmarks on a head mesh for automatic face rigging",
    "category": "Rigging",
}


def register():
    from . import operators, panels, preferences
    preferences.register()
    operators.register()
    panels.register()


def unregister():
    from . import operators, panels, preferences
    panels.unregister()
    operators.unregister()
    preferences.unregister()
