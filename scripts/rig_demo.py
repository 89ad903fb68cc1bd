"""Rig a head in Blender with the add-on and show what the rig does.

Usage (headless):
  blender -b --factory-startup --python scripts/rig_demo.py -- HEAD.obj OUT_DIR
      [--expressions LIST] [--columns 4] [--width 336] [--height 400] [--samples 32]
      [--work-dir DIR]

Imports HEAD.obj as one mesh object (Blender's OBJ importer, +Y up / -Z
forward, as blender_tests/helpers.py does), rigs it with facerig.api.auto_rig
and prints the rig's summary (timings, counts, notes). Then, in OUT_DIR:

  HEAD_rig.blend    the rigged head (controller at rest, textures packed)
                    with a camera and lights framing the face, ready to render
  HEAD_rig.glb      the head and its jaw armature (glTF binary: the shape keys
                    as morph targets, the jaw as a skin; no animations, no
                    vertex colours); its JSON chunk is checked for the morph
                    target names
  expressions.png   a labelled grid of the head posed through the Blender rig
                    itself: per cell one controller slider at 1 (all others
                    0), rendered with Cycles

(HEAD: the OBJ's name without .obj, e.g. sample_head_rig.blend.)

The framing is render_expressions.py's (brows to chin, room for the widest
jaw opening among the chosen expressions), computed from the landmarks and
head frame the rig recorded on the head (the object's local space, moved by
its world matrix); the lights are render_landmarks.py's. The grid is
render_expressions.py's, with each preset's "about" text under its name.

--expressions: comma-separated preset names (default: neutral, the seven
emotions, blink, mouth_open, viseme_O, viseme_MBP). 'neutral' is the
controller at rest; any other name must be a slider of the controller (a
preset, a muscle, "jaw", "blink_L", "blink_R"), optionally NAME=VALUE.
--work-dir keeps the cell renders there (default: a temporary directory).

Exit status: 0 on success, 1 when rigging, exporting or rendering fails, 2 on
bad arguments or unreadable input.
"""
import argparse
import json
import os
import shutil
import struct
import sys
import tempfile
import time

import bpy
import numpy as np

SCRIPTS = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(SCRIPTS)
for _p in (SCRIPTS, os.path.join(REPO, 'addon'), os.path.join(REPO, 'blender_tests')):
    if _p not in sys.path:
        sys.path.insert(0, _p)
import render_expressions as rx   # noqa: E402  (their mains only run as scripts)
import render_landmarks as rl     # noqa: E402
from helpers import import_obj    # noqa: E402  (blender_tests/helpers.py: one mesh object)
import facerig                    # noqa: E402
from facerig import api, data_files   # noqa: E402

NEUTRAL = 'neutral'
DEFAULT_EXPRESSIONS = ('neutral', 'smile', 'surprise', 'anger', 'fear', 'sadness', 'disgust', 'confusion',
                       'blink', 'mouth_open', 'viseme_O', 'viseme_MBP')
GRID_NAME = 'expressions.png'


def parse_args(argv):
    """Arguments after Blender's '--' -> argparse namespace."""
    ap = argparse.ArgumentParser(prog='rig_demo.py', description=__doc__.split('\n')[0])
    ap.add_argument('head', help='the head mesh (OBJ)')
    ap.add_argument('out_dir')
    ap.add_argument('--expressions', default=','.join(DEFAULT_EXPRESSIONS),
                    help='comma-separated NAME[=VALUE] (default: %(default)s)')
    ap.add_argument('--columns', type=int, default=4)
    ap.add_argument('--width', type=int, default=336, help='pixels per cell, across')
    ap.add_argument('--height', type=int, default=400, help='pixels per cell, down')
    ap.add_argument('--samples', type=int, default=32)
    ap.add_argument('--work-dir', help='keep the cell renders here (default: a temporary directory)')
    a = ap.parse_args(argv)
    spec = a.expressions
    if a.columns < 1 or a.width < 16 or a.height < 16 or a.samples < 1:
        ap.error('--columns, --width, --height and --samples must be positive (sizes at least 16)')
    a.expressions = []
    for item in spec.split(','):
        name, _, value = item.strip().partition('=')
        if not name:
            continue
        try:
            a.expressions.append((name, float(value) if value else None))
        except ValueError:
            ap.error('--expressions: bad value in %r' % item)
    if not a.expressions:
        ap.error('--expressions: nothing chosen')
    return a


# ---------------------------------------------------------------- rigging

def print_summary(summary):
    """auto_rig's summary, readably."""
    t = summary['timings_ms']
    print('rig_demo: rigged %s in %.1f s (detect %.1f s, native rig %.1f s, Blender data %.1f s)'
          % (summary['object'], t.get('total', 0) / 1000, t.get('detect', 0) / 1000, t.get('rig', 0) / 1000,
             t.get('blender', 0) / 1000))
    found = sum(1 for lm in summary['landmarks'].values() if lm is not None)
    print('rig_demo:   %d muscles, %d shape keys (%d ARKit), %d presets, %d of %d landmarks, controller %s'
          % (summary['muscles'], summary['shape_keys'], summary['arkit_keys'], len(summary['presets']),
             found, len(summary['landmarks']), summary['controller']))
    for note in summary['notes']:
        print('rig_demo:   note: %s' % note)
    if not summary['notes']:
        print('rig_demo:   no notes')


def world_rig(head):
    """The rig's recorded landmarks and frame moved into world space, in the
    shape render_expressions.face_frame reads ({"landmarks": {name: xyz},
    "frame": {"up", "front"}}), and the head's rest vertices in world space."""
    detection = api.rig_info(head)['detection']
    m = np.array(head.matrix_world, dtype=float).reshape(4, 4)
    points = {n: (m[:3, :3] @ np.asarray(lm['xyz'], dtype=float) + m[:3, 3]).tolist()
              for n, lm in detection['landmarks'].items() if lm is not None}
    axes = {k: (m[:3, :3] @ np.asarray(detection['frame'][k], dtype=float)).tolist() for k in ('up', 'front')}
    co = np.empty(len(head.data.vertices) * 3)
    head.data.vertices.foreach_get('co', co)
    verts = co.reshape(-1, 3) @ m[:3, :3].T + m[:3, 3]
    return {'landmarks': points, 'frame': axes}, verts


# ---------------------------------------------------------------- controller

def slider_names(head):
    """{expression name: controller property} for every slider of the rig."""
    controls = api.rig_info(head)['controls']
    names = {}
    for group, props in controls.items():
        for prop in props:
            names.setdefault(prop, prop)
            if group == 'preset' and prop.startswith('preset_'):   # a preset named like a muscle
                names.setdefault(prop[len('preset_'):], prop)
    return names


def pose(head, controller, values):
    """Every slider at 0 but `values` ({property: value}); the drivers re-evaluate."""
    for props in api.rig_info(head)['controls'].values():
        for p in props:
            controller[p] = float(values.get(p, 0.0))
    controller.update_tag()
    bpy.context.view_layer.update()


# ---------------------------------------------------------------- the glTF file

def export_glb(head, path):
    """Head and its jaw armature as a GLB (morph targets and skin). Returns the
    morph target names found in the file's JSON chunk."""
    armatures = [m.object for m in head.modifiers if m.type == 'ARMATURE' and m.object is not None]
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    for o in [head] + armatures:
        o.select_set(True)
    bpy.context.view_layer.objects.active = head
    # no animations (the preset Actions drive the controller's custom properties,
    # which glTF cannot carry) and no vertex colours (the rig's curvature
    # pictures would tint the head in viewers, glTF multiplies them in)
    bpy.ops.export_scene.gltf(filepath=path, export_format='GLB', use_selection=True, export_morph=True,
                              export_skins=True, export_animations=False, export_colors=False,
                              export_apply=False)
    return glb_target_names(path)


def glb_target_names(path):
    """Morph target names of every mesh in a GLB (its JSON chunk's meshes[].extras.targetNames)."""
    with open(path, 'rb') as f:
        magic, _, _ = struct.unpack('<4sII', f.read(12))
        length, kind = struct.unpack('<I4s', f.read(8))
        if magic != b'glTF' or kind != b'JSON':
            raise RuntimeError('%s: not a GLB with a JSON chunk' % path)
        doc = json.loads(f.read(length))
    names = []
    for mesh in doc.get('meshes', []):
        names += (mesh.get('extras') or {}).get('targetNames', [])
    return names, doc


# ---------------------------------------------------------------- main

def main(argv):
    """Rig, save, export and render. Returns the exit status."""
    start = time.monotonic()
    args = parse_args(argv)
    head_path, out_dir = os.path.abspath(args.head), os.path.abspath(args.out_dir)
    if not os.path.isfile(head_path):
        print('rig_demo: %s: no such file' % head_path, file=sys.stderr)
        return 2
    os.makedirs(out_dir, exist_ok=True)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    facerig.register()

    head = import_obj(head_path)
    try:
        summary = api.auto_rig(head)
    except api.FaceRigError as e:
        print('rig_demo: %s' % e, file=sys.stderr)
        return 1
    print_summary(summary)
    controller = api.controller(head)
    sliders = slider_names(head)
    unknown = [n for n, _ in args.expressions if n != NEUTRAL and n not in sliders]
    if unknown:
        print('rig_demo: --expressions: the controller has no slider %s (it has: %s)'
              % (', '.join(unknown), ', '.join(sorted(sliders))), file=sys.stderr)
        return 2

    # camera and lights: render_expressions' framing on the rig's own landmarks
    presets = rx.load_presets(data_files.path('presets.json'))
    rig_doc, verts = world_rig(head)
    jaw = max([rx.max_jaw_degrees([(n, v) for n, v in args.expressions if n in presets], presets)]
              + [1.0 if v is None else v for n, v in args.expressions if sliders.get(n) == 'jaw'])
    frame = rx.face_frame(rig_doc, verts, jaw)
    rl.setup_render(args.height, args.samples)
    scene = bpy.context.scene
    scene.render.resolution_x = args.width   # the camera fits the height (sensor_fit VERTICAL)
    camera, lights = rl.add_camera(frame), rl.light_rig(frame)
    rl.place_view(camera, lights, frame, rl.VIEWS['front'])
    for o in head.children:   # the muscle curves: a picture for the viewport, not for renders
        if o.type == 'CURVE':
            o.hide_render = True

    t0 = time.monotonic()
    pose(head, controller, {})
    stem = os.path.splitext(os.path.basename(head_path))[0] + '_rig'
    blend = os.path.join(out_dir, stem + '.blend')
    bpy.ops.file.pack_all()   # the texture goes with the file
    bpy.context.preferences.filepaths.save_version = 0   # no .blend1 beside it on a rerun
    bpy.ops.wm.save_as_mainfile(filepath=blend, check_existing=False)
    print('rig_demo: wrote %s (controller at rest) in %.1f s' % (blend, time.monotonic() - t0))

    t0 = time.monotonic()
    glb = os.path.join(out_dir, stem + '.glb')
    targets, doc = export_glb(head, glb)
    keys = [k.name for k in head.data.shape_keys.key_blocks[1:]]
    missing = sorted(set(keys) - set(targets))
    print('rig_demo: wrote %s in %.1f s: %d morph targets (of %d shape keys%s), %d skin(s) with %d joints, %.1f MB'
          % (glb, time.monotonic() - t0, len(targets), len(keys),
             '; missing: ' + ', '.join(missing[:8]) + ('..' if len(missing) > 8 else '') if missing else '',
             len(doc.get('skins', [])), sum(len(s.get('joints', [])) for s in doc.get('skins', [])),
             os.path.getsize(glb) / 1e6))
    if not targets:
        print('rig_demo: %s has no morph target names' % glb, file=sys.stderr)
        return 1

    # the grid, rendered through the rig's drivers (after saving: the overlay
    # shells some heads carry are deleted for the render only)
    hidden = rx.hide_faces([head], [p.strip().lower() for p in rx.DEFAULT_HIDE.split(',')])
    if hidden:
        print('rig_demo: not drawn: %s' % ', '.join(sorted(hidden)))
    work_dir = os.path.abspath(args.work_dir) if args.work_dir else tempfile.mkdtemp(prefix='rig_demo_')
    os.makedirs(work_dir, exist_ok=True)
    tiles, t_render = [], time.monotonic()
    try:
        for i, (name, value) in enumerate(args.expressions):
            t0 = time.monotonic()
            pose(head, controller, {} if name == NEUTRAL else {sliders[name]: 1.0 if value is None else value})
            png = os.path.join(work_dir, 'cell_%02d.png' % i)
            scene.render.filepath = png
            bpy.ops.render.render(write_still=True)
            tiles.append(rl.image_pixels(png)[::-1, :, :3])
            print('rig_demo: %s rendered in %.1f s' % (rx.expression_label(name, value), time.monotonic() - t0))
    finally:
        if not args.work_dir:
            shutil.rmtree(work_dir, ignore_errors=True)
    pose(head, controller, {})
    t_render = time.monotonic() - t_render

    def about(name):
        if name in presets:
            return str(presets[name].get('about', ''))
        ui = controller.id_properties_ui(sliders[name]).as_dict()
        return ui.get('description', '')
    titles = [rx.expression_label(n, v) for n, v in args.expressions]
    heading = '%s  rigged in Blender (facerig.api.auto_rig)  %d samples' % (os.path.basename(head_path),
                                                                            args.samples)
    grid = os.path.join(out_dir, GRID_NAME)
    rx.save_png(rx.compose_grid(tiles, titles, [about(n) for n, _ in args.expressions], args.columns, heading),
                grid)
    print('rig_demo: wrote %s: %d expressions (%s) in %.1f s' % (grid, len(tiles), ', '.join(titles), t_render))
    print('rig_demo: done in %.1f s' % (time.monotonic() - start))
    return 0


if __name__ == '__main__':
    sys.exit(main(rl.script_argv()))
