"""Undo and redo of the add-on's operators, in a Blender with a window.

Blender keeps no undo steps in background mode, so test_undo.py runs this
script in a windowed Blender on a virtual display (xvfb-run). Every step is
an operator called as a user's click is (with an undo push); after each undo
the head and the file's datablocks must be exactly as before that step.
Prints "undo session: OK" and exits 0, or the first difference and exits 1.
"""
import os
import sys
import traceback

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import helpers  # noqa: E402

HEAD = "sample_head"


def state():
    head = bpy.data.objects[HEAD]
    return helpers.head_snapshot(head), helpers.data_names()


def click(operator):
    """Runs an operator as the UI does: with an undo step of its own."""
    bpy.context.view_layer.objects.active = bpy.data.objects[HEAD]
    result = operator('EXEC_DEFAULT', True)
    assert result == {'FINISHED'}, "%s returned %s" % (operator.idname(), result)


def expect(what, got, wanted):
    if got != wanted:
        differ = [k for k in wanted[0] if got[0].get(k) != wanted[0][k]]
        differ += [k for k in wanted[1] if got[1].get(k) != wanted[1][k]]
        raise AssertionError("%s: differs from what it was in %s" % (what, ", ".join(differ)))


def session():
    from facerig import api
    import facerig
    facerig.register()
    for obj in list(bpy.data.objects):   # not read_factory_settings: it would drop the window's context
        bpy.data.objects.remove(obj)
    head = helpers.import_obj(helpers.sample_head()[0])
    head.shape_key_add(name="Basis", from_mix=False)
    head.shape_key_add(name="MyKey", from_mix=False).value = 0.3
    head.vertex_groups.new(name="MyGroup").add([0, 1, 2], 0.5, 'REPLACE')
    head.modifiers.new("MySubsurf", 'SUBSURF')
    head["my_prop"] = 1.5
    bpy.ops.ed.undo_push(message="the user's head")
    plain = state()

    click(bpy.ops.facerig.auto_rig)
    rigged = state()
    assert api.is_rigged(bpy.data.objects[HEAD]), "auto_rig made no rig"
    assert rigged != plain
    bpy.ops.ed.undo()
    expect("undo of Auto-rig face", state(), plain)
    assert not api.is_rigged(bpy.data.objects[HEAD])
    bpy.ops.ed.redo()
    expect("redo of Auto-rig face", state(), rigged)

    click(bpy.ops.facerig.remove_rig)
    expect("Remove rig", state(), plain)
    bpy.ops.ed.undo()
    expect("undo of Remove rig", state(), rigged)

    click(bpy.ops.facerig.rebuild_rig)
    rebuilt = state()
    bpy.ops.ed.undo()
    expect("undo of Rebuild rig", state(), rigged)
    bpy.ops.ed.redo()
    expect("redo of Rebuild rig", state(), rebuilt)

    click(bpy.ops.facerig.auto_rig)
    click(bpy.ops.facerig.auto_rig)
    click(bpy.ops.facerig.remove_rig)
    expect("rig, rig again, remove", state(), plain)
    for _ in range(3):
        bpy.ops.ed.undo()
    expect("three undos back to the first rebuild", state(), rebuilt)


def run():
    code = 0
    try:
        session()
        print("undo session: OK")
    except BaseException:
        traceback.print_exc()
        print("undo session: FAILED")
        code = 1
    sys.stdout.flush()
    os._exit(code)   # quit_blender would wait for the window; the verdict is out


bpy.app.timers.register(run, first_interval=0.5)   # after the window exists: undo needs it
