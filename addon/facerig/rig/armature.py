"""The jaw as an armature: bones on the hinge axis, the Armature modifier and
the jaw's vertex groups with the native weights.

Three bones: "FaceRig_head" (deforms, never moves) holds 1 - w of every
partly-moving vertex, because Blender normalises a vertex's bone weights and a
lone jaw weight of 0.3 would move fully. "FaceRig_jaw_driver" (hidden) turns
with the controller; its child "FaceRig_jaw" (deforms) is free for an
animator to rotate on top. Both turn about their Y axis, which runs from the
right hinge to the left one. The modifier blends with dual quaternions
("Preserve Volume"): blending the still head with a turned jaw by w then
turns a vertex by about w times the angle about the hinge axis, as the native
jaw does, instead of cutting the arc's chord towards the axis.
"""
import bpy
import numpy as np

from . import drivers, record

HEAD_BONE, DRIVER_BONE, JAW_BONE = "FaceRig_head", "FaceRig_jaw_driver", "FaceRig_jaw"
MODIFIER = "FaceRig_jaw"


def jaw_weights(vertex_count, jaw, followers):
    """(N,) weights: the native jaw's, and each follower its anchor's."""
    w = np.zeros(vertex_count)
    w[np.asarray(jaw["vertices"], dtype=np.int64)] = jaw["weights"]
    f, a = np.asarray(followers["vertices"], dtype=np.int64), np.asarray(followers["anchors"], dtype=np.int64)
    if len(f):
        w[f] = np.maximum(w[f], w[a])
    return w


def _edit(arm, build):
    """Runs build(edit_bones) in the armature's Edit Mode, leaving the user's selection as it was."""
    view_layer = bpy.context.view_layer
    previous = view_layer.objects.active
    view_layer.objects.active = arm
    try:
        with bpy.context.temp_override(active_object=arm, object=arm, selected_objects=[arm],
                                       selected_editable_objects=[arm]):
            bpy.ops.object.mode_set(mode='EDIT')
            try:
                build(arm.data.edit_bones)
            finally:
                bpy.ops.object.mode_set(mode='OBJECT')
    finally:
        view_layer.objects.active = previous


def _bones(jaw, up, size):
    hinge_r, hinge_l = np.asarray(jaw["hinge_R"]), np.asarray(jaw["hinge_L"])
    axis = np.asarray(jaw["axis"])
    tail = hinge_r + axis * max(float(np.linalg.norm(hinge_l - hinge_r)), size * 0.1)
    middle = (hinge_r + hinge_l) / 2

    def build(edit_bones):
        root = edit_bones.new(HEAD_BONE)
        root.head, root.tail = middle, middle + np.asarray(up) * size * 0.25
        previous = root
        for name in (DRIVER_BONE, JAW_BONE):
            bone = edit_bones.new(name)
            bone.head, bone.tail = hinge_r, tail
            bone.parent = previous
            bone.use_connect = False
            previous = bone
    return build


def _add_group(head, name, indices, weights):
    group = head.vertex_groups.new(name=name)
    for i, w in zip(indices.tolist(), weights.tolist()):
        group.add([i], w, 'REPLACE')
    return group.name


def _put_first(head, modifier):
    """Deform before the user's own modifiers (a Subdivision Surface must see the moved jaw)."""
    if head.modifiers[0] != modifier:
        with bpy.context.temp_override(object=head, active_object=head):
            bpy.ops.object.modifier_move_to_index(modifier=modifier.name, index=0)


def make(head, collection, jaw, followers, up, size, name, jaw_terms, controller, made):
    """The armature object, the vertex groups and the modifier; the names of
    the groups and the modifier go into made["vertex_groups"] and
    made["modifiers"] as each is added. Returns the armature."""
    data = bpy.data.armatures.new(name)
    arm = bpy.data.objects.new(name, data)
    collection.objects.link(arm)
    arm.parent = head
    arm.show_in_front = True
    record.tag(arm, head, "armature")
    _edit(arm, _bones(jaw, up, size))
    data.bones[HEAD_BONE].use_deform = True
    data.bones[DRIVER_BONE].use_deform = False
    data.bones[DRIVER_BONE].hide = True
    for bone in (DRIVER_BONE, JAW_BONE):
        arm.pose.bones[bone].rotation_mode = 'XYZ'

    w = jaw_weights(len(head.data.vertices), jaw, followers)
    moving = np.flatnonzero(w > 0)
    partial = moving[w[moving] < 1.0]
    made["vertex_groups"].append(_add_group(head, JAW_BONE, moving, w[moving]))
    made["vertex_groups"].append(_add_group(head, HEAD_BONE, partial, 1.0 - w[partial]))

    modifier = head.modifiers.new(MODIFIER, 'ARMATURE')
    made["modifiers"].append(modifier.name)
    modifier.object = arm
    modifier.use_vertex_groups = True
    modifier.use_bone_envelopes = False
    modifier.use_deform_preserve_volume = True
    _put_first(head, modifier)

    coefficients = [c for c, _ in jaw_terms]
    drivers.add(arm.pose.bones[DRIVER_BONE], "rotation_euler", 1,
                "radians(%s)" % drivers.linear_sum(coefficients), [p for _, p in jaw_terms], controller)
    return arm
