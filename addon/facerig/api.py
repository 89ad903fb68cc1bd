"""The functions TDs call (and the operators call too).

    import facerig.api as fr
    result = fr.detect_landmarks(bpy.context.active_object)
    result["landmarks"]["nose_tip"]["xyz"]     # in the object's local space

More (auto_rig, rebuild, remove) comes with the rig.
"""
from . import mesh_io, native
from .errors import FaceRigError

__all__ = ["FaceRigError", "detect_landmarks", "landmark_names"]


def _vector(v, what):
    if v is None:
        return None
    try:
        values = [float(c) for c in v]
    except (TypeError, ValueError):
        raise FaceRigError("%s must be three numbers, got %r" % (what, v)) from None
    if len(values) != 3:
        raise FaceRigError("%s must be three numbers, got %r" % (what, v))
    return values


def _texture_models(path):
    if path is None:
        return None
    try:
        with open(path) as f:
            return f.read()
    except OSError as e:
        raise FaceRigError("cannot read the texture models '%s': %s" % (path, e.strerror)) from None


def detect_landmarks(obj, use_world_space=False, up=None, front=None, use_colour=True, texture_models=None):
    """Finds the facial landmarks on a head mesh object.

    obj: a mesh object (its base mesh is read; modifiers are not applied; the
    object is not changed). use_world_space: detect on the mesh moved by the
    object's world matrix, so the result is in world coordinates; otherwise
    everything is in the object's local space. up, front: optional axis hints
    (3 numbers each, in that same space), e.g. up=(0, 0, 1), front=(0, -1, 0)
    for a head standing in Blender's usual orientation; None lets the
    detector find them. use_colour: find lips and brows from the colour of
    the skin (the image feeding each material's Base Color, or the active
    colour attribute); without colour, or when the mesh has none, the 8
    texture landmarks are None with the reason. texture_models: the path of
    a lip and brow model file written by `facerig train-texture` (default:
    the built-in models).

    Returns the landmark dict (see ../shared/data/landmarks.md):
    {"landmarks": {name: {"xyz": [x, y, z], "vertex": i, "confidence": c}
    or None}, "reasons": {name: why missing}, "frame": {...},
    "timings_ms": {...}, "colour": "texture" | "vertex colours" | None,
    "colour_notes": [why a material gave no colour], "object": obj.name,
    "space": "world" | "local"}.
    Vertex indices are the mesh's own.
    Raises FaceRigError (a ValueError) for bad input: not a mesh, an empty
    mesh, a mesh that is not a head, or the native module missing.
    """
    module = native.get()
    vertices, triangles, uvs = mesh_io.mesh_arrays(obj, use_world_space=use_world_space)
    materials, images, vertex_colours, notes = (mesh_io.surface_colour(obj) if use_colour
                                                else (None, None, None, []))
    try:
        result = module.detect_landmarks(vertices, triangles, uvs=uvs, triangle_materials=materials,
                                         images=images, vertex_colors=vertex_colours,
                                         texture_models=_texture_models(texture_models),
                                         up=_vector(up, "up"), front=_vector(front, "front"))
    except module.InputError as e:
        raise FaceRigError("'%s': %s" % (obj.name, e)) from None
    result["colour_notes"] = notes
    result["object"] = obj.name
    result["space"] = "world" if use_world_space else "local"
    return result


def landmark_names():
    """The 21 landmark names, in the detector's order."""
    return list(native.get().landmark_names())
