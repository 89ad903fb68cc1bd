"""The functions TDs call (and the operators call too).

    import facerig.api as fr
    result = fr.detect_landmarks(bpy.context.active_object)
    result["landmarks"]["nose_tip"]["xyz"]     # in the object's local space

    summary = fr.auto_rig(head)                # the whole rig; see auto_rig's options
    fr.rebuild(head)                           # after dragging landmark markers
    fr.remove(head)                            # the mesh exactly as before

Every function raises FaceRigError (a ValueError) with a message for users
on bad input, and changes nothing then.
"""
import json
import math
import time

import bpy
import numpy as np

from . import data_files, markers, mesh_io, native
from . import rig as rig_build
from .errors import FaceRigError
from .rig import record

__all__ = ["FaceRigError", "detect_landmarks", "landmark_names", "auto_rig", "rebuild", "remove",
           "is_rigged", "controller", "rig_info", "OPTIONS"]

# auto_rig's options and their defaults (the operator and the preferences offer the same).
OPTIONS = {
    "use_colour": True,        # lips and brows from the skin's colour (texture or colour attribute)
    "use_axis_hint": True,     # Blender's +Z up / -Y front as a hint, when the head is roughly so
    "up": None, "front": None,  # explicit axis hints in the object's local space (override the above)
    "texture_models": None,    # a `facerig train-texture` file; None: the built-in models
    "arkit_shapes": True,      # the 52 ARKit-named shape keys
    "blink_steps": 8,          # in-between keys per blink, so the lid follows the eyeball's curve
                               # (8: each on a knot of the lid's mended way, eyelids.hpp)
    "preset_actions": True,    # an Action per preset
    "pictures": True,          # curvature colour attributes and the muscle curve object
    "presets": None,           # a presets JSON file; None: the add-on's presets.json
}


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
    return _detector(obj, use_world_space, use_colour, texture_models)(up, front)


def _detector(obj, use_world_space, use_colour, texture_models):
    """detect(up, front) over the object's mesh and colour, read once (images are large)."""
    module = native.get()
    vertices, triangles, uvs = mesh_io.mesh_arrays(obj, use_world_space=use_world_space)
    materials, images, vertex_colours, notes = (mesh_io.surface_colour(obj) if use_colour
                                                else (None, None, None, []))
    models = _texture_models(texture_models)

    def detect(up=None, front=None):
        try:
            result = module.detect_landmarks(vertices, triangles, uvs=uvs, triangle_materials=materials,
                                             images=images, vertex_colors=vertex_colours, texture_models=models,
                                             up=_vector(up, "up"), front=_vector(front, "front"))
        except module.InputError as e:
            raise FaceRigError("'%s': %s" % (obj.name, e)) from None
        result["colour_notes"] = notes
        result["object"] = obj.name
        result["space"] = "world" if use_world_space else "local"
        return result
    return detect


def landmark_names():
    """The 21 landmark names, in the detector's order."""
    return list(native.get().landmark_names())


# -- the rig ------------------------------------------------------------------

# Blender's convention, in world space. Used as a hint only when the detected
# axes agree with it: a head imported lying down, nodding, leaning or facing
# +Y keeps its own detected axes. The detected left (the mirror plane's
# normal) is the axis the detector finds best: upright heads (ICT, the Lee
# Perry-Smith scan, MediaPipe, the sample head) agree with Blender's to 0.2
# degrees, and a hint leaning 1 degree off moved the sample head's ears 14 %
# IOD (15 degrees: 27 %). Up and front agree to 0.6-4.8 degrees only (the
# nose points a little off the head's front); a hint nodding 15 degrees off
# put the Lee scan's landmarks up to 50 % IOD off.
_BLENDER_UP, _BLENDER_FRONT, _BLENDER_LEFT = (0.0, 0.0, 1.0), (0.0, -1.0, 0.0), (1.0, 0.0, 0.0)
_HINT_AGREEMENT_DEGREES = 10.0
_HINT_LEFT_AGREEMENT_DEGREES = 0.5


def _check_head(obj):
    mesh_io.mesh_arrays(obj, with_uvs=False)      # raises for non-mesh, empty, Edit Mode
    if obj.data.users > 1:
        raise FaceRigError("'%s' shares its mesh with %d other objects: make it single-user first "
                           "(Object > Relations > Make Single User)" % (obj.name, obj.data.users - 1))
    if obj.library is not None or obj.data.library is not None:
        raise FaceRigError("'%s' is linked from another file: make it local first" % obj.name)


def _local_direction(obj, world_direction):
    m = np.array(obj.matrix_world, dtype=np.float64).reshape(4, 4)[:3, :3]
    d = np.linalg.solve(m, np.asarray(world_direction, dtype=np.float64))
    return (d / np.linalg.norm(d)).tolist()


def _angle(a, b):
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    c = np.dot(a, b) / (np.linalg.norm(a) * np.linalg.norm(b))
    return math.degrees(math.acos(max(-1.0, min(1.0, c))))


def _blender_axes_hint(obj, frame):
    """(up, front): Blender's axes in the object's local space when the
    detected axes agree with them, else None."""
    up, front, left = (_local_direction(obj, d) for d in (_BLENDER_UP, _BLENDER_FRONT, _BLENDER_LEFT))
    if (_angle(frame["left"], left) < _HINT_LEFT_AGREEMENT_DEGREES
            and _angle(frame["up"], up) < _HINT_AGREEMENT_DEGREES
            and _angle(frame["front"], front) < _HINT_AGREEMENT_DEGREES):
        return up, front
    return None


def _detect(obj, o):
    """Detection in the object's local space, with Blender's axes as a hint when they fit."""
    detect = _detector(obj, False, o["use_colour"], o["texture_models"])
    if o["up"] is not None or o["front"] is not None:
        return detect(o["up"], o["front"])
    found = detect()
    hint = _blender_axes_hint(obj, found["frame"]) if o["use_axis_hint"] else None
    return detect(*hint) if hint is not None else found


def _options(options):
    unknown = sorted(set(options) - set(OPTIONS))
    if unknown:
        raise FaceRigError("unknown option(s) %s; the options are %s" % (", ".join(unknown), ", ".join(OPTIONS)))
    o = dict(OPTIONS, **options)
    o["up"], o["front"] = _vector(o["up"], "up"), _vector(o["front"], "front")
    if not isinstance(o["blink_steps"], int) or not 1 <= o["blink_steps"] <= 16:
        raise FaceRigError("blink_steps must be a whole number from 1 to 16, got %r" % (o["blink_steps"],))
    return o


def _presets_text(path):
    return data_files.read_text("presets.json") if path is None else _read(path, "presets")


def _presets(module, text):
    try:
        return module.parse_presets(text)
    except module.InputError as e:
        raise FaceRigError("the presets file: %s" % e) from None


def _read(path, what):
    try:
        with open(path) as f:
            return f.read()
    except OSError as e:
        raise FaceRigError("cannot read the %s file '%s': %s" % (what, path, e.strerror)) from None


def _arkit():
    return json.loads(data_files.read_text("arkit.json"))["presets"]


def _stored_detection(detection):
    """What a rebuild needs of a detection: the landmark positions and the
    head frame; and what the user must still be told after it: why
    landmarks are missing, why a material gave no colour."""
    return {"landmarks": {n: (None if lm is None else {"xyz": list(lm["xyz"])})
                          for n, lm in detection["landmarks"].items()},
            "frame": {k: detection["frame"][k] for k in ("left", "up", "front", "nose_tip", "width", "up_from")
                      if k in detection["frame"]},
            "reasons": dict(detection.get("reasons", {})), "colour_notes": list(detection.get("colour_notes", [])),
            "notes": _noise_notes(detection)}


def _noise_notes(detection):
    """Whether the detector searched a smoothed copy of a noisy surface: a
    TD running many heads should know which ones."""
    noise = detection.get("noise") or {}
    if not noise.get("smoothing_rounds"):
        return []
    return ["the surface is noisy (neighbouring vertices bend alike by %.2f; clean heads 0.7 or more): "
            "the landmarks were searched on a copy smoothed %d rounds, then put on the mesh's own vertices"
            % (noise["bending_correlation"], noise["smoothing_rounds"])]


def _build(obj, o, detection, scene, progress, timings):
    module = native.get()
    rest, triangles, _ = mesh_io.mesh_arrays(obj, with_uvs=False)
    t0 = time.perf_counter()
    presets_text = _presets_text(o["presets"])
    presets = _presets(module, presets_text)
    try:
        # (the muscles are made to pose these presets, and the ARKit shapes it keys, without folds)
        native_rig = module.build_rig(rest, triangles, detection,
                                      presets=data_files.rig_tables(presets_text, o["arkit_shapes"]))
    except module.InputError as e:
        raise FaceRigError("'%s': %s" % (obj.name, e)) from None
    fields = module.surface_fields(rest, triangles) if o["pictures"] else None
    timings["rig"] = (time.perf_counter() - t0) * 1000
    t0 = time.perf_counter()
    made = rig_build.write(obj, native_rig, rest, presets, _arkit() if o["arkit_shapes"] else None,
                           dict(o, fields=fields), scene, _stored_detection(detection),
                           progress=lambda f: progress(0.3 + 0.7 * f))
    made["options"] = {k: v for k, v in o.items() if k != "fields"}
    record.write(obj, made)
    timings["blender"] = (time.perf_counter() - t0) * 1000
    return native_rig, made


def _summary(obj, native_rig, made, timings):
    return {"object": obj.name, "muscles": len(made["muscles"]), "shape_keys": len(made["shape_keys"]),
            "arkit_keys": len(made["arkit_keys"]), "presets": made["controls"].get("preset", []),
            "controller": controller(obj).name, "notes": made["notes"],
            "axes_from": made["detection"]["frame"].get("up_from"), "reasons": _missing(made["detection"]),
            "landmarks": {n: lm for n, lm in native_rig.landmarks.items()}, "timings_ms": timings}


def _missing(detection):
    """{name: why} of the landmarks the detection has no position for (a
    rebuild's markers may have given some)."""
    reasons = detection.get("reasons", {})
    return {n: reasons.get(n, "not found") for n, lm in detection["landmarks"].items() if lm is None}


def _undoable(obj, work):
    """Runs work(); if it fails half-way, takes off whatever it had made."""
    try:
        return work()
    except BaseException:
        rig_build.remove(obj)
        raise


def auto_rig(obj, scene=None, progress=None, **options):
    """Detects the landmarks of a head mesh object and rigs it (see OPTIONS for options).

    Replaces a rig the add-on made before, and only that: the user's shape
    keys, vertex groups, modifiers, materials and custom properties stay.
    Adds to the head: a shape key per muscle (FaceRig_<muscle>), blink
    in-between keys (FaceRig_blink_<L|R>_<k>), the ARKit keys (Apple's
    names), vertex groups FaceRig_jaw and FaceRig_head, an Armature modifier
    FaceRig_jaw, colour attributes FaceRig_curvature and FaceRig_normal_change;
    and in the collection FaceRig_<head>: the controller FaceRig_<head>_controls
    (a slider per muscle, preset, jaw and blink, driving all of it), the
    armature FaceRig_<head>_rig and the muscle curves; Actions
    FaceRig_<head>_<preset>; landmark markers in "FaceRig Landmarks".
    progress: optional callable(fraction 0..1). Returns a summary dict
    {"object", "muscles", "shape_keys", "arkit_keys", "presets", "controller",
    "notes" (also why a material gave no colour), "axes_from" ("hint":
    Blender's or the given axes, "detected"), "landmarks" (those the rig was
    placed from, detected or estimated), "reasons" ({name: why} of the
    landmarks the detector did not find), "timings_ms"}.
    """
    o = _options(options)
    _check_head(obj)
    bpy.context.view_layer.update()   # a transform just set by a script is not in matrix_world yet
    scene = scene or bpy.context.scene
    progress = progress or (lambda f: None)
    timings = {}
    t0 = time.perf_counter()
    rig_build.remove(obj)
    detection = _detect(obj, o)
    timings["detect"] = (time.perf_counter() - t0) * 1000
    progress(0.3)

    def work():
        native_rig, made = _build(obj, o, detection, scene, progress, timings)
        markers.mark_landmarks(scene, obj, native_rig.landmarks)
        return native_rig, made
    native_rig, made = _undoable(obj, work)
    timings["total"] = (time.perf_counter() - t0) * 1000
    progress(1.0)
    return _summary(obj, native_rig, made, timings)


def _from_markers(obj, stored):
    """The stored detection with the landmarks where the head's markers now are."""
    placed = markers.read_markers(head=obj)
    if not placed:
        raise FaceRigError("'%s' has no landmark markers to rebuild from (were they deleted?): "
                           "run Auto-rig face again" % obj.name)
    inverse = np.linalg.inv(mesh_io.world_matrix(obj))
    landmarks = {n: None for n in stored["landmarks"]}
    for name, xyz in placed.items():
        landmarks[name] = {"xyz": mesh_io.transform_points(inverse, xyz)[0].tolist()}
    return dict(stored, landmarks=landmarks)


def rebuild(obj, scene=None, progress=None):
    """Rigs the head again from its landmark markers as they are now (an
    artist moved some), without detecting again. Same options as the rig
    it replaces. Returns auto_rig's summary."""
    made = record.read(obj)
    if made is None:
        raise FaceRigError("'%s' has no Face Rig to rebuild: run Auto-rig face first" % obj.name)
    _check_head(obj)
    detection = _from_markers(obj, made["detection"])
    o = _options(made.get("options", {}))
    timings = {}
    t0 = time.perf_counter()
    rig_build.remove(obj)
    native_rig, made = _undoable(obj, lambda: _build(obj, o, detection, scene or bpy.context.scene,
                                                      progress or (lambda f: None), timings))
    timings["total"] = (time.perf_counter() - t0) * 1000
    return _summary(obj, native_rig, made, timings)


def remove(obj):
    """Takes the rig and the head's landmark markers off; the mesh is as before
    auto_rig. Returns True when there was a rig."""
    if obj is None or obj.type != 'MESH':
        raise FaceRigError("remove needs a mesh object")
    had = rig_build.remove(obj)
    markers.remove_markers(head=obj)
    return had


def is_rigged(obj):
    return obj is not None and obj.type == 'MESH' and record.read(obj) is not None


def controller(obj):
    """The head's controller empty (its custom properties are the sliders), or None."""
    found = record.tagged(obj).get("controller", [])
    return found[0] if found else None


def rig_info(obj):
    """The head's record: what the rig made ({"shape_keys", "arkit_keys",
    "vertex_groups", "modifiers", "controls": {group: [property]}, "notes", ...}), or None."""
    return record.read(obj)
