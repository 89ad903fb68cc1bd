"""Idempotent class registration, shared by the UI modules.

Blender refuses to register a class twice; enabling the add-on again after a
failed enable, or a test calling register() twice, must not raise.
"""
import bpy


def class_registrar(classes):
    """(register, unregister) functions for `classes`, each safe to call twice."""
    def register():
        for cls in classes:
            if not getattr(cls, "is_registered", False):
                bpy.utils.register_class(cls)

    def unregister():
        for cls in reversed(classes):
            if getattr(cls, "is_registered", False):
                bpy.utils.unregister_class(cls)

    return register, unregister
