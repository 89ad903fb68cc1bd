"""Shared helpers for the Blender tests (not a test module itself)."""
import atexit
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import bpy
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SHARED = os.path.normpath(os.path.join(ROOT, "..", "shared"))
SYSTEM_PYTHON = "/usr/bin/python3"   # the Python with numpy, for the project's scripts
MAKE_SAMPLE_HEAD = os.path.join(ROOT, "scripts", "make_sample_head.py")

GEOMETRIC_NAMES = (
    "mouth_corner_L", "mouth_corner_R", "eye_outer_L", "eye_outer_R",
    "eye_inner_L", "eye_inner_R", "nose_tip", "nose_wing_L", "nose_wing_R",
    "ear_root_L", "ear_root_R", "jaw_hinge_L", "jaw_hinge_R")
TEXTURE_NAMES = (
    "brow_inner_L", "brow_inner_R", "brow_outer_L", "brow_outer_R",
    "lip_upper_center", "lip_lower_center", "lip_corner_L", "lip_corner_R")
FACERIG_CLI = os.path.join(ROOT, "build", "bin", "facerig")

# OBJ file (x, y, z) -> Blender (x, -z, y): what import_scene.obj does with
# axis_forward='-Z', axis_up='Y'.
OBJ_TO_BLENDER = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])

if os.path.join(ROOT, "addon") not in sys.path:
    sys.path.insert(0, os.path.join(ROOT, "addon"))
import facerig  # noqa: E402


def fresh_scene():
    """An empty scene, with the add-on's classes registered."""
    bpy.ops.wm.read_factory_settings(use_empty=True)
    facerig.register()


_sample_dir = None
_sample_error = None


def sample_head():
    """(obj path, reference landmark path) of the sample head, generated once per run.

    Skips the calling test when scripts/make_sample_head.py is missing or fails.
    """
    global _sample_dir, _sample_error
    given = os.environ.get("FACERIG_SAMPLE_DIR")   # a parent test process made it already
    if _sample_dir is None and given and os.path.isfile(os.path.join(given, "sample_head.obj")):
        _sample_dir = given
    if _sample_dir is None and _sample_error is None:
        if not os.path.isfile(MAKE_SAMPLE_HEAD):
            _sample_error = "scripts/make_sample_head.py does not exist yet: sample head tests skipped"
        elif not os.access(SYSTEM_PYTHON, os.X_OK):
            _sample_error = "%s (the Python with numpy) not found: sample head tests skipped" % SYSTEM_PYTHON
        else:
            out = tempfile.mkdtemp(prefix="facerig_sample_")
            atexit.register(shutil.rmtree, out, True)
            proc = subprocess.run([SYSTEM_PYTHON, MAKE_SAMPLE_HEAD, out], stdin=subprocess.DEVNULL,
                                  stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            if proc.returncode != 0:
                raise AssertionError("make_sample_head.py failed (%d):\n%s" % (proc.returncode, proc.stdout))
            _sample_dir = out
    if _sample_error:
        raise unittest.SkipTest(_sample_error)
    return (os.path.join(_sample_dir, "sample_head.obj"),
            os.path.join(_sample_dir, "sample_head.landmarks.json"))


def sample_labels():
    """The sample head's label image (red = lips, green = brows)."""
    return os.path.join(os.path.dirname(sample_head()[0]), "sample_head_labels.png")


_ict_dir = None


def ict_heads(seeds, texture=True):
    """[(obj, reference)] of ICT heads, with painted textures unless texture
    is False (shape alone), written by ../shared/tools/ict_sample.py once per
    run; skips the calling test when ../shared is absent."""
    global _ict_dir
    tool = shared_path("tools", "ict_sample.py")
    if _ict_dir is None:
        _ict_dir = tempfile.mkdtemp(prefix="facerig_ict_")
        atexit.register(shutil.rmtree, _ict_dir, True)
    out = os.path.join(_ict_dir, "textured" if texture else "plain")
    heads = []
    for seed in seeds:
        obj = os.path.join(out, "ict_%d_0.obj" % seed)
        if not os.path.isfile(obj):
            subprocess.run([SYSTEM_PYTHON, tool, out, "--seed", str(seed)] + (["--texture"] if texture else []),
                           check=True, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL)
        heads.append((obj, obj[:-4] + ".landmarks.json"))
    return heads


def shared_path(*parts):
    """A path inside ../shared; skips the calling test when ../shared is absent."""
    if not os.path.isdir(SHARED):
        raise unittest.SkipTest("../shared not found (%s): shared-data test skipped" % SHARED)
    path = os.path.join(SHARED, *parts)
    if not os.path.exists(path):
        raise unittest.SkipTest("%s not found in ../shared: test skipped" % os.path.join(*parts))
    return path


def decimate(obj, ratio):
    """Blender's Decimate (collapse, keeping `ratio` of the faces) applied to
    obj: another, irregular triangulation (large triangles where the surface
    is flat), UVs kept."""
    modifier = obj.modifiers.new("decimate", 'DECIMATE')
    modifier.ratio = ratio
    modifier.use_collapse_triangulate = True
    bpy.ops.object.modifier_apply(modifier=modifier.name)


def decimated(path, ratio):
    """The OBJ head at `path`, decimated (decimate) and written next to it,
    materials and textures kept. Leaves an empty scene."""
    out = "%s_decimated_%d.obj" % (path[:-4], round(100 * ratio))
    if not os.path.isfile(out):
        fresh_scene()
        decimate(import_obj(path), ratio)
        bpy.ops.export_scene.obj(filepath=out, axis_forward='-Z', axis_up='Y', use_selection=True,
                                 use_materials=True, use_triangles=False, path_mode='ABSOLUTE')
    fresh_scene()
    return out


def native_rig(rest, triangles, detection):
    """The native rig built as the add-on builds it by default (made to
    pose the add-on's presets and ARKit shapes without folds), to compare
    the Blender rig with."""
    from facerig import data_files, native
    tables = data_files.rig_tables(data_files.read_text("presets.json"), True)
    return native.get().build_rig(rest, triangles, detection, presets=tables)


def import_obj(path):
    """Imports an OBJ as one mesh object (Blender's importer, +Y up / -Z forward)."""
    before = set(bpy.data.objects)
    bpy.ops.import_scene.obj(filepath=path, axis_forward='-Z', axis_up='Y',
                             use_split_objects=False, use_split_groups=False,
                             use_image_search=False)
    new = [o for o in bpy.data.objects if o not in before and o.type == 'MESH']
    assert len(new) == 1, "expected one mesh from %s, got %s" % (path, [o.name for o in new])
    obj = new[0]
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    bpy.context.view_layer.update()
    return obj


def reference_points(path, matrix=None):
    """{name: (3,) numpy in Blender world coordinates (times matrix)} for the non-null reference points."""
    import json
    with open(path) as f:
        doc = json.load(f)
    out = {}
    for name, lm in doc["landmarks"].items():
        if lm is None:
            continue
        p = OBJ_TO_BLENDER @ np.asarray(lm["xyz"], dtype=float)
        if matrix is not None:
            p = matrix[:3, :3] @ p + matrix[:3, 3]
        out[name] = p
    return out


def inter_ocular(points):
    return float(np.linalg.norm(points["eye_outer_L"] - points["eye_outer_R"]))


def landmark_errors(found, ref, names=GEOMETRIC_NAMES):
    """{name: error / reference inter-ocular distance} for the names in ref; None when missing."""
    iod = inter_ocular(ref)
    errors = {}
    for name in names:
        if name not in ref:
            continue
        p = found.get(name)
        errors[name] = None if p is None else float(np.linalg.norm(np.asarray(p) - ref[name])) / iod
    return errors


def print_errors(title, errors):
    print("\n  %s (error / inter-ocular distance):" % title)
    for name, e in errors.items():
        print("    %-16s %s" % (name, "missing" if e is None else "%6.2f %%" % (100 * e)))


def world_landmarks(result, obj=None):
    """{name: (3,) numpy world position} from an api result (local space -> world when obj is given)."""
    m = np.array(obj.matrix_world).reshape(4, 4) if obj is not None else None
    out = {}
    for name, lm in result["landmarks"].items():
        if lm is None:
            out[name] = None
            continue
        p = np.asarray(lm["xyz"], dtype=float)
        out[name] = p if m is None else m[:3, :3] @ p + m[:3, 3]
    return out


def scene_state():
    """A snapshot of every object: name -> (type, world matrix, custom properties)."""
    state = {}
    for o in bpy.data.objects:
        props = {k: (o[k] if isinstance(o[k], (int, float, str)) else repr(o[k])) for k in o.keys()}
        state[o.name] = (o.type, tuple(tuple(r) for r in o.matrix_world), props)
    return state


def _digest(values):
    import hashlib
    return hashlib.sha1(np.ascontiguousarray(values).tobytes()).hexdigest()


def collection_values(collection, attribute, width, dtype=np.float32):
    """A bpy collection's attribute as one flat array (foreach_get)."""
    values = np.empty(len(collection) * width, dtype=dtype)
    collection.foreach_get(attribute, values)
    return values


def _props(idblock):
    return {k: (idblock[k] if isinstance(idblock[k], (int, float, str)) else repr(idblock[k])) for k in idblock.keys()}


def head_snapshot(obj):
    """Everything of a head a rig must leave as it found it: geometry, shape
    keys (data, values, relations, drivers), vertex groups and weights,
    modifiers, materials, UVs, attributes, custom properties, transform."""
    mesh = obj.data
    snap = {"vertices": _digest(collection_values(mesh.vertices, "co", 3)),
            "matrix": tuple(tuple(r) for r in obj.matrix_world), "parent": obj.parent and obj.parent.name,
            "object_props": _props(obj), "mesh_props": _props(mesh),
            "materials": [s.material and s.material.name for s in obj.material_slots],
            "modifiers": [(m.name, m.type, m.show_viewport, m.show_render) for m in obj.modifiers],
            "uv_layers": [(u.name, _digest(collection_values(u.data, "uv", 2))) for u in mesh.uv_layers],
            "attributes": sorted((a.name, a.domain, a.data_type) for a in mesh.attributes),
            "active_colour": (mesh.color_attributes.active_color_index, mesh.color_attributes.render_color_index),
            "active_shape_key_index": obj.active_shape_key_index,
            "vertex_groups": [(g.name, g.lock_weight) for g in obj.vertex_groups],
            "active_vertex_group": obj.vertex_groups.active_index}
    weights = []
    for v in mesh.vertices:
        for g in v.groups:
            weights.append((v.index, g.group, round(g.weight, 6)))
    snap["weights"] = _digest(np.array(weights, dtype=np.float64))
    key = mesh.shape_keys
    snap["shape_keys"] = None if key is None else [
        (b.name, b.value, b.relative_key.name, b.slider_min, b.slider_max, b.mute, b.vertex_group,
         _digest(collection_values(b.data, "co", 3))) for b in key.key_blocks]
    anim = key.animation_data if key is not None else None
    snap["key_drivers"] = None if anim is None else sorted(
        (d.data_path, d.driver.expression) for d in anim.drivers)
    return snap


def data_names():
    """The names of every datablock a rig could add, by kind."""
    return {kind: sorted(b.name for b in getattr(bpy.data, kind))
            for kind in ("objects", "meshes", "armatures", "curves", "actions", "collections", "materials")}


class RecordingLayout:
    """Stands in for a panel's layout: records what draw() puts in it (boxes,
    columns and rows are the same recorder)."""
    def __init__(self):
        self.labels, self.props, self.operators = [], [], []

    def label(self, text="", icon='NONE'):
        self.labels.append(text)

    def prop(self, data, name, **kwargs):
        # A typo in a property name must fail the test.
        data.path_resolve(name) if name.startswith("[") else getattr(data, name)
        self.props.append(name)

    def operator(self, idname, **kwargs):
        self.operators.append(idname)

    def box(self, **kwargs):
        return self

    column = row = box
