"""Render the sample head with its reference landmarks, for a visual check.

Usage:
  blender -b --python scripts/render_sample_check.py -- OUT_DIR PNG_PREFIX [--wire] [--check] [VIEW ...]

OUT_DIR holds what scripts/make_sample_head.py wrote.  Each VIEW (see VIEWS;
default front three_quarter profile, or none with --check) is rendered with
Cycles to PNG_PREFIX_<view>.png.  --wire overlays the skin's edges; --check
prints the skin's topology (connected parts, boundary loops, non-manifold
and inconsistently wound edges) and counts triangle intersections within the
skin and between the skin and the eyeballs.

Landmarks show as small spheres: red mouth / lip corners, green eye corners,
blue nose, yellow ear roots, magenta jaw hinges, violet brows, cyan lip
centres.  Blender's OBJ importer turns the file's +Y up into +Z up: an OBJ
point (x, y, z) lands at (x, -z, y).
"""
import collections
import json
import os
import sys

import bmesh
import bpy
from mathutils import Vector
from mathutils.bvhtree import BVHTree

COLOURS = {
    "mouth_corner": (1.0, 0.05, 0.05), "lip_corner": (1.0, 0.05, 0.05),
    "eye": (0.05, 1.0, 0.1), "nose": (0.1, 0.3, 1.0), "ear_root": (1.0, 0.9, 0.0),
    "jaw_hinge": (1.0, 0.0, 1.0), "brow": (0.6, 0.15, 1.0), "lip_": (0.0, 1.0, 1.0),
}

# camera location, look-at target (Blender coordinates) and lens (mm)
VIEWS = {
    "front": ((0.0, -90.0, 0.0), (0.0, 0.0, -1.0), 85),
    "three_quarter": ((58.0, -68.0, 6.0), (0.0, 0.0, -1.0), 85),
    "profile": ((90.0, 0.0, 0.0), (0.0, -1.0, -1.0), 85),
    "back": ((-50.0, 72.0, 12.0), (0.0, 0.0, -1.0), 85),
    "below": ((25.0, -60.0, -45.0), (0.0, 0.0, -4.0), 85),
    "eye": ((9.0, -40.0, 2.0), (3.0, -6.0, 1.2), 85),
    "eye_close": ((5.0, -22.0, 1.5), (3.0, -6.5, 1.2), 85),
    "nose": ((12.0, -40.0, -1.0), (0.0, -9.0, -2.0), 85),
    "mouth": ((6.0, -42.0, -5.0), (0.0, -8.0, -5.5), 85),
    "ear": ((45.0, -12.0, 0.0), (7.5, 1.5, -1.0), 85),
    "ear_back": ((30.0, 35.0, 5.0), (7.0, 3.0, -1.0), 85),
}


def obj_to_blender(p):
    return Vector((p[0], -p[2], p[1]))


def colour_for(name):
    for key, colour in COLOURS.items():
        if name.startswith(key):
            return colour
    return (1.0, 1.0, 1.0)


def emission_material(name, colour, strength=2.0):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes = mat.node_tree.nodes
    nodes.clear()
    emission = nodes.new("ShaderNodeEmission")
    emission.inputs["Color"].default_value = colour + (1.0,)
    emission.inputs["Strength"].default_value = strength
    mat.node_tree.links.new(emission.outputs[0], nodes.new("ShaderNodeOutputMaterial").inputs[0])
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


def add_wireframe(obj):
    """Dark edge overlay: a wireframe-modified copy of the object."""
    wire = obj.copy()
    wire.data = obj.data.copy()
    bpy.context.scene.collection.objects.link(wire)
    modifier = wire.modifiers.new("wire", "WIREFRAME")
    modifier.thickness = 0.012
    modifier.use_replace = True
    wire.data.materials.clear()
    wire.data.materials.append(emission_material("wire", (0.05, 0.05, 0.08)))


def add_light(name, location, energy, size=30.0):
    data = bpy.data.lights.new(name, "AREA")
    data.energy = energy
    data.size = size
    light = bpy.data.objects.new(name, data)
    light.location = location
    light.rotation_euler = (-light.location).to_track_quat("-Z", "Y").to_euler()
    bpy.context.scene.collection.objects.link(light)


def setup_scene():
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.samples = 32
    scene.cycles.use_denoising = False       # Debian's Blender has no denoiser
    scene.render.resolution_x = scene.render.resolution_y = 800
    scene.world = bpy.data.worlds.new("world")
    scene.world.use_nodes = True
    background = scene.world.node_tree.nodes["Background"]
    background.inputs["Color"].default_value = (0.25, 0.27, 0.3, 1.0)
    background.inputs["Strength"].default_value = 0.6
    add_light("key", (35.0, -60.0, 35.0), 60000.0)
    add_light("fill", (-50.0, -40.0, 5.0), 20000.0)
    add_light("rim", (0.0, 60.0, 40.0), 20000.0)


def render_view(name, prefix):
    location, target, lens = VIEWS[name]
    camera_data = bpy.data.cameras.new("cam_" + name)
    camera_data.lens = lens
    camera_data.clip_start = 1.0
    camera = bpy.data.objects.new("cam_" + name, camera_data)
    camera.location = location
    camera.rotation_euler = (Vector(target) - Vector(location)).to_track_quat("-Z", "Y").to_euler()
    bpy.context.scene.collection.objects.link(camera)
    bpy.context.scene.camera = camera
    bpy.context.scene.render.filepath = "%s_%s.png" % (prefix, name)
    bpy.ops.render.render(write_still=True)


def triangulated(obj):
    bm = bmesh.new()
    bm.from_mesh(obj.data)
    bm.transform(obj.matrix_world)
    bmesh.ops.triangulate(bm, faces=bm.faces[:])
    bm.faces.ensure_lookup_table()
    return bm


def boundary_loops(bm):
    neighbours = collections.defaultdict(list)
    for edge in bm.edges:
        if edge.is_boundary:
            a, b = (v.index for v in edge.verts)
            neighbours[a].append(b)
            neighbours[b].append(a)
    return component_sizes(neighbours)


def component_sizes(neighbours):
    seen, sizes = set(), []
    for start in neighbours:
        if start in seen:
            continue
        stack, size = [start], 0
        while stack:
            v = stack.pop()
            if v not in seen:
                seen.add(v)
                size += 1
                stack.extend(neighbours[v])
        sizes.append(size)
    return sizes


def badly_wound_edges(bm):
    """Interior edges that both of their triangles run in the same direction."""
    count = 0
    for edge in bm.edges:
        if len(edge.link_faces) == 2:
            a, b = edge.verts
            forward = [f.verts[(list(f.verts).index(a) + 1) % 3] == b for f in edge.link_faces]
            count += forward[0] == forward[1]
    return count


def intersecting_pairs(tree_a, bm_a, tree_b=None):
    """Intersecting triangle pairs; within one mesh, neighbours are ignored."""
    if tree_b is not None:
        return len(tree_a.overlap(tree_b))
    pairs = 0
    for i, j in tree_a.overlap(tree_a):
        if i < j and not {v.index for v in bm_a.faces[i].verts} & {v.index for v in bm_a.faces[j].verts}:
            pairs += 1
    return pairs


def check_meshes():
    skin = triangulated(bpy.data.objects["skin"])
    neighbours = {v.index: [e.other_vert(v).index for e in v.link_edges] for v in skin.verts}
    print("skin: %d vertices, %d triangles, %d connected part(s)" % (
        len(skin.verts), len(skin.faces), len(component_sizes(neighbours))))
    print("boundary loops (vertices each):", boundary_loops(skin))
    print("non-manifold edges:", sum(not e.is_manifold and not e.is_boundary for e in skin.edges))
    print("inconsistently wound edges:", badly_wound_edges(skin))
    tree = BVHTree.FromBMesh(skin)
    print("skin self-intersections:", intersecting_pairs(tree, skin))
    for name in ("eyeball_L", "eyeball_R"):
        eye = triangulated(bpy.data.objects[name])
        print("%s: %d vertices, intersections with skin: %d" % (
            name, len(eye.verts), intersecting_pairs(tree, skin, BVHTree.FromBMesh(eye))))


def main():
    args = sys.argv[sys.argv.index("--") + 1:]
    out_dir, prefix = args[0], args[1]
    flags = {a for a in args[2:] if a.startswith("--")}
    views = [a for a in args[2:] if not a.startswith("--")]
    if not views and "--check" not in flags:
        views = ["front", "three_quarter", "profile"]
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_scene.obj(filepath=os.path.join(out_dir, "sample_head.obj"), axis_forward="-Z", axis_up="Y")
    if "--check" in flags:
        check_meshes()
    if "--wire" in flags:
        add_wireframe(bpy.data.objects["skin"])
    with open(os.path.join(out_dir, "sample_head.landmarks.json")) as f:
        add_markers(json.load(f)["landmarks"], 0.22)
    setup_scene()
    for name in views:
        render_view(name, prefix)


if __name__ == "__main__":
    main()
