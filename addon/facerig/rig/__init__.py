"""Writing a native FaceRig onto a Blender head, and taking it off again.

`write` turns the rig into Blender data: one shape key per muscle at full
contraction, in-between blink keys, per eye and muscle a corrective key for
what a blink holds back of the muscle's pull, ARKit-named keys, the jaw armature, a
controller with a slider per control and preset, drivers from the sliders,
preset Actions and pictures. `remove` deletes exactly that and puts back
what it changed. Everything made is named with "FaceRig_" (the ARKit keys
keep Apple's names, which capture tools look for) and listed in the head's
record (record.py).
"""
import json

import bpy
import numpy as np

from . import actions, armature, controller, controls, drivers, pictures, record, shape_keys

PREFIX = "FaceRig_"


def _collection(head, scene):
    """The head's rig collection "FaceRig_<head>", made and linked to the scene when needed."""
    name = PREFIX + head.name
    collection = bpy.data.collections.get(name)
    if collection is None or not record.belongs(collection, head):
        collection = bpy.data.collections.new(name)
        record.tag(collection, head, "collection")
    if collection.name not in scene.collection.children:
        scene.collection.children.link(collection)
    return collection


def _blink_expression(total, k, steps):
    """Weight of in-between key k of `steps` (key k is the blink at k/steps):
    hat functions, so the keys together follow the lid's arc piecewise."""
    if k == steps:
        return "clamp(%d*(%s) - %d, 0, 1)" % (steps, total, steps - 1)
    return "clamp(1 - abs(%d*(%s) - %d), 0, 1)" % (steps, total, k)


def _drive_key(head, key_name, expression, terms, controller_obj):
    block = head.data.shape_keys.key_blocks[key_name]
    drivers.add(block, "value", -1, expression, [p for _, p in terms], controller_obj)


class _Keys:
    """Adds shape keys from native poses, remembering their names."""

    def __init__(self, head, native_rig, rest, names):
        self.head, self.rig, self.rest, self.names = head, native_rig, rest, names

    def add(self, name, slider=(0.0, 1.0), **pose):
        positions = self.rig.evaluate(self.rest, **pose)
        self.names.append(shape_keys.add(self.head, name, positions, slider))
        return self.names[-1]


def _hold_keys(head, native_rig, rest, sides, terms, control, names):
    """A full blink holds back the muscles' pull on and round the lids
    (blink_over in the native rig), which shape keys, added to each other,
    cannot do: per eye and muscle that pulls there, a key of what the blink
    takes off its pull (the native pose of both, less each alone), driven by
    the muscle's contraction times the blink (clamped as the blink keys are)."""
    closed = {side: native_rig.evaluate(rest, **{"blink_" + side: 1.0}) for side in sides}
    tiny = 1e-9 * (float(np.abs(rest).max()) or 1.0)
    for i, muscle in enumerate(native_rig.muscle_names):
        one = np.zeros(len(native_rig.muscle_names))
        one[i] = 1.0
        pulled = native_rig.evaluate(rest, contractions=one)
        pull = terms.get(("muscle", i), [])
        for side in sides:
            held = native_rig.evaluate(rest, contractions=one, **{"blink_" + side: 1.0}) - closed[side] - (pulled - rest)
            if np.abs(held).max() <= tiny:
                continue
            name = shape_keys.add(head, "%sblink_%s_hold_%s" % (PREFIX, side, muscle), rest + held, (-1.0, 2.0))
            names.append(name)
            blink = terms.get("blink_" + side, [])
            expression = "(%s)*clamp(%s, 0, 1)" % (drivers.linear_sum([c for c, _ in pull]),
                                                  drivers.linear_sum([c for c, _ in blink], len(pull)))
            _drive_key(head, name, expression, pull + blink, control)


def write(head, native_rig, rest, presets, arkit, options, scene, detection, progress=lambda f: None):
    """Builds the rig on `head` from native_rig (built on `rest`, the reference
    positions). presets: parse_presets output; arkit: {name: controls} or None.
    options: {"blink_steps", "preset_actions", "pictures", "fields" (surface_fields, for pictures)}.
    detection: what the rig was placed from, kept in the record (its
    colour notes and notes lead the record's notes). Returns the record written on the head. Should anything fail half-way,
    what was made so far is taken off again before the error goes on."""
    state = shape_keys.remember_state(head)
    state["active_vertex_group_index"] = head.vertex_groups.active_index
    made = {"shape_keys": [], "arkit_keys": [], "vertex_groups": [], "modifiers": [], "colour_attributes": [],
            "actions": [], "state": state, "detection": detection,
            "notes": detection.get("colour_notes", []) + detection.get("notes", []) + list(native_rig.notes)}
    try:
        _write(head, native_rig, rest, presets, arkit, options, scene, made, progress)
    except BaseException:
        record.write(head, made)
        remove(head)
        raise
    record.write(head, made)
    head.active_shape_key_index = state["active_shape_key_index"]
    return made


def _write(head, native_rig, rest, presets, arkit, options, scene, made, progress):
    rig_json = json.loads(native_rig.to_json())
    frame, size = rig_json["frame"], float(rig_json["frame"]["width"])
    collection = _collection(head, scene)
    properties, terms = controls.layout(native_rig, presets)
    made["controls"] = controller.property_groups(properties)
    control = controller.make(head, collection, properties, PREFIX + head.name + "_controls", size * 0.15)
    control.location = np.asarray(frame["nose_tip"]) + np.asarray(frame["left"]) * size * 0.9
    # The armature first: making bones takes Edit Mode, and every bpy.ops call
    # re-evaluates the scene, which is cheap while the head has no keys yet.
    armature.make(head, collection, native_rig.jaw, native_rig.followers, frame["up"], size,
                  PREFIX + head.name + "_rig", terms.get("jaw", []), control, made)
    keys = _Keys(head, native_rig, rest, made["shape_keys"])
    notes = made["notes"]
    progress(0.1)

    muscles = native_rig.muscle_names
    made["muscles"] = list(muscles)
    for i, muscle in enumerate(muscles):
        one = np.zeros(len(muscles))
        one[i] = 1.0
        name = keys.add(PREFIX + muscle, slider=(-1.0, 2.0), contractions=one)
        t = terms.get(("muscle", i), [])
        _drive_key(head, name, drivers.linear_sum([c for c, _ in t]), t, control)
    progress(0.4)

    steps = made["blink_steps"] = int(options.get("blink_steps", 4))
    # (an eye modelled closed has no lid: the native notes say so)
    sides = [side for side in ("L", "R") if len(native_rig.eyelid(side)["vertices"])]
    for side in sides:
        t = terms.get("blink_" + side, [])
        total = drivers.linear_sum([c for c, _ in t])
        for k in range(1, steps + 1):
            name = keys.add("%sblink_%s_%d" % (PREFIX, side, k), **{"blink_" + side: k / steps})
            _drive_key(head, name, _blink_expression(total, k, steps), t, control)
    _hold_keys(head, native_rig, rest, sides, terms, control, made["shape_keys"])
    progress(0.55)

    for name in (arkit or {}):
        made["arkit_keys"].append(keys.add(name, controls=arkit[name]))
        if made["arkit_keys"][-1] != name:
            notes.append("ARKit key '%s' is named '%s': the mesh already has a key of that name"
                         % (name, made["arkit_keys"][-1]))
    progress(0.7)

    if options.get("preset_actions", True):
        made["actions"] = actions.make(head, [p.name for p in properties if p.group == "preset"],
                                       PREFIX + head.name + "_")
    if options.get("pictures", True):
        made["colour_attributes"] = pictures.colour_attributes(head, options["fields"])
        pictures.muscle_curves(head, collection, rig_json["muscles"], PREFIX + head.name + "_muscles", size * 0.003)
    progress(0.95)


def _remove_object(obj):
    data = obj.data
    bpy.data.objects.remove(obj, do_unlink=True)
    if data is not None and data.users == 0:
        (bpy.data.armatures if isinstance(data, bpy.types.Armature) else bpy.data.curves).remove(data)


def remove(head):
    """Takes the rig off `head` (only what it made); returns True when there was one."""
    made = record.read(head)
    if made is None and not record.tagged(head):
        return False
    made = made or {}
    state = made.get("state", {})
    shape_keys.remove(head, made.get("shape_keys", []) + made.get("arkit_keys", []), state)
    for name in made.get("vertex_groups", []):
        group = head.vertex_groups.get(name)
        if group is not None:
            head.vertex_groups.remove(group)
    if head.vertex_groups:
        head.vertex_groups.active_index = min(max(state.get("active_vertex_group_index", 0), 0),
                                              len(head.vertex_groups) - 1)
    for name in made.get("modifiers", []):
        modifier = head.modifiers.get(name)
        if modifier is not None:
            head.modifiers.remove(modifier)
    pictures.remove_colour_attributes(head, made.get("colour_attributes", []))
    parts = record.tagged(head)
    for obj in parts.get("controller", []) + parts.get("armature", []) + parts.get("muscles", []):
        _remove_object(obj)
    for action in parts.get("action", []):
        bpy.data.actions.remove(action)
    for collection in bpy.data.collections:
        if record.belongs(collection, head) and not collection.objects and not collection.children:
            bpy.data.collections.remove(collection)
            break
    record.clear(head)
    return True
