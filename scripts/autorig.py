"""Rigs heads in batch, headless: one .blend (and optionally one .glb) per head.

    blender -b --python scripts/autorig.py -- HEAD.obj [HEAD.glb HEAD.fbx HEAD.blend ...] -o OUT_DIR
        [--glb] [--object NAME] [--no-colour] [--no-arkit] [--no-actions] [--no-pictures]
        [--blink-steps N] [--presets P.json]

Each head is rigged in a scene of its own (an OBJ, glTF or FBX is imported
into an empty scene; a .blend is opened) and saved as OUT_DIR/<name>.blend.
The head is the mesh object named by --object, else the mesh with the most
vertices (an import can bring eyes, teeth or a body as other objects).
Prints one line per head ("ok" or "FAILED" with the reason and the time) and
a last line with the counts; exits 1 when any head failed, after finishing
the others, 2 on bad arguments.

The add-on is used as installed in Blender when it is; otherwise from this
repository's addon/ folder.
"""
import argparse
import os
import sys
import time
import traceback

import bpy

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _import_gltf(path):
    # Blender 3.4's glTF importer still uses numpy.bool, which numpy 1.24
    # removed (Debian ships both): without this alias skinned files fail to load.
    import numpy
    if "bool" not in numpy.__dict__:
        numpy.bool = bool
    bpy.ops.import_scene.gltf(filepath=path)


IMPORTERS = {
    # One mesh per file: teeth, eyes and lashes kept with the skin, so the jaw carries them.
    ".obj": lambda path: bpy.ops.import_scene.obj(filepath=path, use_split_objects=False, use_split_groups=False),
    ".glb": _import_gltf,
    ".gltf": _import_gltf,
    ".fbx": lambda path: bpy.ops.import_scene.fbx(filepath=path),
}


def load_addon():
    """The facerig package: the installed add-on, else the repository's."""
    import addon_utils
    installed = any(m.__name__ == "facerig" for m in addon_utils.modules())
    if not installed or addon_utils.enable("facerig", default_set=False) is None:
        sys.path.insert(0, os.path.join(ROOT, "addon"))
    import facerig
    facerig.register()
    return facerig


def parse_args(argv):
    ap = argparse.ArgumentParser(prog="blender -b --python scripts/autorig.py --",
                                 description="Rig head meshes into .blend files.")
    ap.add_argument("heads", nargs="+", help="head files: .obj, .glb, .gltf, .fbx or .blend")
    ap.add_argument("-o", "--out", required=True, help="output folder (made when missing)")
    ap.add_argument("--glb", action="store_true", help="also export OUT/<name>.glb (shape keys as morph targets)")
    ap.add_argument("--object", help="the head object's name (default: the mesh with the most vertices)")
    ap.add_argument("--no-colour", dest="use_colour", action="store_false", help="geometric landmarks only")
    ap.add_argument("--no-arkit", dest="arkit_shapes", action="store_false", help="no ARKit shape keys")
    ap.add_argument("--no-actions", dest="preset_actions", action="store_false", help="no preset Actions")
    ap.add_argument("--no-pictures", dest="pictures", action="store_false",
                    help="no curvature colour attributes or muscle curves")
    ap.add_argument("--blink-steps", type=int, default=4, help="in-between keys per blink (default 4)")
    ap.add_argument("--presets", help="a presets JSON file (default: the add-on's)")
    argv = argv[argv.index("--") + 1:] if "--" in argv else []
    return ap.parse_args(argv)


def rig_options(args):
    return {"use_colour": args.use_colour, "arkit_shapes": args.arkit_shapes,
            "preset_actions": args.preset_actions, "pictures": args.pictures,
            "blink_steps": args.blink_steps, "presets": args.presets}


def open_scene(path, facerig):
    """A scene holding only this head file's content."""
    ext = os.path.splitext(path)[1].lower()
    if not os.path.isfile(path):
        raise facerig.api.FaceRigError("no such file")
    if ext == ".blend":
        bpy.ops.wm.open_mainfile(filepath=path)
        facerig.register()   # opening a file keeps registered classes, but be sure after a factory reset
        return
    if ext not in IMPORTERS:
        raise facerig.api.FaceRigError("cannot read '%s' files (use %s or .blend)" % (ext, ", ".join(IMPORTERS)))
    bpy.ops.wm.read_factory_settings(use_empty=True)
    facerig.register()
    IMPORTERS[ext](path)


def pick_head(name, facerig):
    meshes = [o for o in bpy.context.scene.objects if o.type == 'MESH']
    if name is not None:
        found = [o for o in meshes if o.name == name]
        if not found:
            raise facerig.api.FaceRigError("no mesh object named '%s' (meshes: %s)"
                                           % (name, ", ".join(o.name for o in meshes) or "none"))
        return found[0]
    if not meshes:
        raise facerig.api.FaceRigError("the file has no mesh object")
    return max(meshes, key=lambda o: len(o.data.vertices))


def export_glb(head, path):
    bpy.ops.object.select_all(action='DESELECT')
    head.select_set(True)
    for child in head.children:
        if child.type == 'ARMATURE':
            child.select_set(True)
    bpy.context.view_layer.objects.active = head
    bpy.ops.export_scene.gltf(filepath=path, export_format='GLB', use_selection=True,
                              export_morph=True, export_skins=True, export_animations=False)


def rig_one(path, args, facerig):
    """Rigs one head file; returns the line to print. Raises on failure."""
    open_scene(os.path.abspath(path), facerig)
    head = pick_head(args.object, facerig)
    bpy.context.view_layer.objects.active = head
    summary = facerig.api.auto_rig(head, **rig_options(args))
    stem = os.path.splitext(os.path.basename(path))[0]
    blend = os.path.join(args.out, stem + ".blend")
    bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(blend), copy=True)
    outputs = [blend]
    if args.glb:
        outputs.append(os.path.join(args.out, stem + ".glb"))
        export_glb(head, os.path.abspath(outputs[-1]))
    return "'%s' (%d vertices): %d muscles, %d shape keys, rig %.2f s -> %s" % (
        head.name, len(head.data.vertices), summary["muscles"], summary["shape_keys"],
        summary["timings_ms"]["total"] / 1000, ", ".join(outputs))


def main(argv):
    try:
        args = parse_args(argv)
    except SystemExit as e:
        return 2 if e.code else 0
    facerig = load_addon()
    os.makedirs(args.out, exist_ok=True)
    failed = 0
    for path in args.heads:
        t0 = time.perf_counter()
        try:
            line = rig_one(path, args, facerig)
            print("autorig: ok      %s  %.2f s  %s" % (path, time.perf_counter() - t0, line), flush=True)
        except facerig.api.FaceRigError as e:
            failed += 1
            print("autorig: FAILED  %s  %.2f s  %s" % (path, time.perf_counter() - t0, e), flush=True)
        except Exception as e:  # a bug or a broken file must not stop the batch; say what it was
            failed += 1
            print("autorig: FAILED  %s  %.2f s  %s: %s" % (path, time.perf_counter() - t0, type(e).__name__, e),
                  flush=True)
            traceback.print_exc()
    print("autorig: %d rigged, %d failed" % (len(args.heads) - failed, failed), flush=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
