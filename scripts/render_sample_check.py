"""Render the sample head with its reference landmarks, for a visual check.

Usage: blender -b --python scripts/render_sample_check.py -- OUT_DIR PNG_PREFIX [--wire] [VIEW ...]

VIEW is one of front, three_quarter, profile, back, eye, ear, mouth (default:
front three_quarter profile); --wire overlays the skin's edges.  Landmarks show as small spheres: red mouth /
lip corners, green eye corners, blue nose, yellow ears, magenta jaw hinges,
violet brows, cyan lip centres.  Blender's OBJ importer turns the file's +Y up
into +Z up: an OBJ point (x, y, z) lands at (x, -z, y).
"""
import json
import math
import os
import sys

import bpy
from mathutils import Vector

COLOURS = {
    "mouth_corner": (1.0, 0.05, 0.05), "lip_corner": (1.0, 0.05, 0.05),
    "eye": (0.05, 1.0, 0.1), "nose": (0.1, 0.3, 1.0), "ear_root": (1.0, 0.9, 0.0),
    "jaw_hinge": (1.0, 0.0, 1.0), "brow": (0.6, 0.15, 1.0), "lip_": (0.0, 1.0, 1.0),
}

# camera position (Blender coordinates) and look-at target, per view
VIEWS = {
    "front": ((0.0, -90.0, 0.0), (0.0, 0.0, -1.0), 85),
    "three_quarter": ((58.0, -68.0, 6.0), (0.0, 0.0, -1.0), 85),
    "profile": ((90.0, 0.0, 0.0), (0.0, -1.0, -1.0), 85),
    "back": ((-50.0, 72.0, 12.0), (0.0, 0.0, -1.0), 85),
    "below": ((25.0, -60.0, -45.0), (0.0, 0.0, -4.0), 85),
    "eye": ((9.0, -40.0, 2.0), (3.0, -6.0, 1.2), 85),
    "ear": ((45.0, -12.0, 0.0), (7.5, 1.5, -1.0), 85),
    "mouth": ((6.0, -42.0, -5.0), (0.0, -8.0, -5.5), 85),
    "nose": ((12.0, -40.0, -1.0), (0.0, -9.0, -2.0), 85),
    "ear_back": ((30.0, 35.0, 5.0), (7.0, 3.0, -1.0), 85),
    "ear_close": ((26.0, 2.0, -3.0), (8.0, 3.5, -2.0), 85),
}


def obj_to_blender(p):
    return Vector((p[0], -p[2], p[1]))


def colour_for(name):
    for key, colour in COLOURS.items():
        if name.startswith(key):
            return colour
    return (1.0, 1.0, 1.0)


def emission_material(name, colour):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes = mat.node_tree.nodes
    nodes.clear()
    out = nodes.new("ShaderNodeOutputMaterial")
    em = nodes.new("ShaderNodeEmission")
    em.inputs["Color"].default_value = colour + (1.0,)
    em.inputs["Strength"].default_value = 2.0
    mat.node_tree.links.new(em.outputs[0], out.inputs[0])
    return mat


def add_markers(landmarks, radius):
    for name, mark in landmarks.items():
        if mark is None:
            continue
        bpy.ops.mesh.primitive_uv_sphere_add(radius=radius, location=obj_to_blender(mark["xyz"]),
                                             segments=12, ring_count=8)
        sphere = bpy.context.active_object
        sphere.name = "lm_" + name
        sphere.data.materials.append(emission_material("m_" + name, colour_for(name)))


def add_light(name, kind, location, energy, size=10.0):
    data = bpy.data.lights.new(name, kind)
    data.energy = energy
    if kind == "AREA":
        data.size = size
    light = bpy.data.objects.new(name, data)
    light.location = location
    direction = Vector((0, 0, 0)) - light.location
    light.rotation_euler = direction.to_track_quat("-Z", "Y").to_euler()
    bpy.context.scene.collection.objects.link(light)


def setup_scene():
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.samples = 32
    scene.cycles.use_denoising = False
    scene.render.resolution_x = scene.render.resolution_y = 800
    scene.world = bpy.data.worlds.new("w")
    scene.world.use_nodes = True
    scene.world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.25, 0.27, 0.3, 1.0)
    scene.world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0.6
    add_light("key", "AREA", (35.0, -60.0, 35.0), 60000.0, 30.0)
    add_light("fill", "AREA", (-50.0, -40.0, 5.0), 20000.0, 30.0)
    add_light("rim", "AREA", (0.0, 60.0, 40.0), 20000.0, 30.0)


def add_wireframe(obj):
    """Dark edge overlay: a wireframe-modified copy of the skin."""
    wire = obj.copy()
    wire.data = obj.data.copy()
    bpy.context.scene.collection.objects.link(wire)
    mod = wire.modifiers.new("wire", "WIREFRAME")
    mod.thickness = 0.012
    mod.use_replace = True
    wire.data.materials.clear()
    wire.data.materials.append(emission_material("wire", (0.05, 0.05, 0.08)))


def render_view(name, prefix):
    location, target, lens = VIEWS[name]
    cam_data = bpy.data.cameras.new("cam_" + name)
    cam_data.lens = lens
    cam_data.clip_start = 1.0
    cam = bpy.data.objects.new("cam_" + name, cam_data)
    cam.location = location
    cam.rotation_euler = (Vector(target) - Vector(location)).to_track_quat("-Z", "Y").to_euler()
    bpy.context.scene.collection.objects.link(cam)
    bpy.context.scene.camera = cam
    bpy.context.scene.render.filepath = "%s_%s.png" % (prefix, name)
    bpy.ops.render.render(write_still=True)


def main():
    args = sys.argv[sys.argv.index("--") + 1:]
    out_dir, prefix = args[0], args[1]
    wire = "--wire" in args
    views = [a for a in args[2:] if a != "--wire"] or ["front", "three_quarter", "profile"]
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_scene.obj(filepath=os.path.join(out_dir, "sample_head.obj"), axis_forward="-Z", axis_up="Y")
    if wire:
        add_wireframe(bpy.data.objects["skin"])
    with open(os.path.join(out_dir, "sample_head.landmarks.json")) as f:
        landmarks = json.load(f)["landmarks"]
    add_markers(landmarks, 0.22)
    setup_scene()
    for name in views:
        render_view(name, prefix)


if __name__ == "__main__":
    main()
