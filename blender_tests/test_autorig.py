"""Auto-rig face in Blender on the sample head: the operator, what it makes
(shape keys, drivers, controller, armature, vertex groups, Actions, ARKit
keys), that it moves the head as the native rig does, rebuild from moved
markers, remove, re-run, the user's data, bad input, glTF export."""
import json
import math
import os
import struct
import tempfile
import unittest
from unittest import mock

import bpy
import numpy as np

import helpers
from facerig import api, markers, mesh_io, native
from facerig import rig as rig_build


def evaluated_positions(obj):
    """(N, 3) world-independent (local) positions of the evaluated mesh."""
    for o in bpy.data.objects:
        o.update_tag()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    depsgraph.update()
    evaluated = obj.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    evaluated.to_mesh_clear()
    return co.reshape(-1, 3).astype(np.float64)


def set_controls(controller, **values):
    for name in controller.keys():
        if isinstance(controller[name], float):
            controller[name] = 0.0
    for name, value in values.items():
        controller[name] = value
    controller.update_tag()


class RiggedSampleHead(unittest.TestCase):
    """A fresh scene with the sample head imported (and, unless rig=False, rigged)."""
    rig = True

    def setUp(self):
        helpers.fresh_scene()
        self.head = helpers.import_obj(helpers.sample_head()[0])
        if self.rig:
            self.summary = api.auto_rig(self.head)
            self.controller = api.controller(self.head)
            self.rest, self.triangles, _ = mesh_io.mesh_arrays(self.head, with_uvs=False)
            self.native = helpers.native_rig(self.rest, self.triangles, api.rig_info(self.head)["detection"])
            lm = self.native.landmarks
            self.iod = float(np.linalg.norm(np.subtract(lm["eye_outer_L"]["xyz"], lm["eye_outer_R"]["xyz"])))

    def landmark(self, name):
        return np.asarray(self.native.landmarks[name]["xyz"])

    def frame(self):
        return {k: np.asarray(v) for k, v in json.loads(self.native.to_json())["frame"].items()
                if isinstance(v, list)}


class AutoRigTest(RiggedSampleHead):
    def test_a_clean_head_is_searched_as_it_is(self):
        self.assertFalse(any("the surface is noisy" in n for n in self.summary["notes"]), self.summary["notes"])

    def test_makes_every_part(self):
        info = api.rig_info(self.head)
        keys = self.head.data.shape_keys.key_blocks
        for muscle in self.native.muscle_names:
            self.assertIn("FaceRig_" + muscle, keys)
        self.assertGreaterEqual(len(self.native.muscle_names), 30)
        for side in "LR":
            for k in range(1, api.OPTIONS["blink_steps"] + 1):
                self.assertIn("FaceRig_blink_%s_%d" % (side, k), keys)
        with open(os.path.join(helpers.ROOT, "native", "data", "arkit.json")) as f:
            arkit = json.load(f)["presets"]
        self.assertEqual(len(arkit), 52)
        for name in arkit:
            self.assertIn(name, keys)
        self.assertEqual(self.head.modifiers[0].name, "FaceRig_jaw")
        self.assertTrue(self.head.modifiers[0].use_deform_preserve_volume)
        arm = self.head.modifiers[0].object
        self.assertEqual(arm.type, 'ARMATURE')
        self.assertIn("FaceRig_jaw", arm.data.bones)
        self.assertIn("FaceRig_jaw", self.head.vertex_groups)
        for preset in ("smile", "surprise", "anger", "fear", "sadness", "disgust", "confusion", "blink",
                       "mouth_open", "viseme_A", "viseme_O", "viseme_MBP"):
            self.assertIn(preset, self.controller.keys())
            self.assertIn("FaceRig_%s_%s" % (self.head.name, preset), bpy.data.actions)
        self.assertEqual(set(info["controls"]["preset"]), set(self.summary["presets"]))
        self.assertIn("FaceRig_curvature", self.head.data.color_attributes)
        self.assertEqual(sum(1 for o in bpy.data.objects if o.type == 'CURVE' and o.name.startswith("FaceRig_")), 1)

    def test_drivers_are_simple_expressions(self):
        drivers = list(self.head.data.shape_keys.animation_data.drivers)
        drivers += list(self.head.modifiers[0].object.animation_data.drivers)
        self.assertGreaterEqual(len(drivers), len(self.native.muscle_names) + 8 + 1)
        for curve in drivers:
            self.assertTrue(curve.driver.is_valid, curve.data_path)
            self.assertTrue(curve.driver.is_simple_expression, "%s: %s" % (curve.data_path, curve.driver.expression))

    def test_presets_move_the_head_as_the_native_rig_does(self):
        for preset, controls in (("smile", None), ("surprise", None), ("mouth_open", None), ("blink", None),
                                 ("viseme_O", None)):
            with self.subTest(preset=preset):
                set_controls(self.controller, **{preset: 1.0})
                got = evaluated_positions(self.head)
                expected = self.native.evaluate(self.rest, controls=self.preset_controls(preset))
                self.assertGreater(np.abs(expected - self.rest).max(), 0.01 * self.iod)
                self.assertLess(np.linalg.norm(got - expected, axis=1).max(), 0.002 * self.iod)

    def preset_controls(self, name):
        with open(os.path.join(helpers.ROOT, "native", "data", "presets.json")) as f:
            return {k: v for k, v in json.load(f)["presets"][name].items() if k != "about"}

    def test_smile_lifts_the_mouth_corners(self):
        set_controls(self.controller, smile=1.0)
        moved = evaluated_positions(self.head) - self.rest
        f = self.frame()
        for side, outwards in (("L", 1), ("R", -1)):
            corner = int(np.argmin(np.linalg.norm(self.rest - self.landmark("mouth_corner_" + side), axis=1)))
            self.assertGreater(moved[corner] @ f["up"], 0.03 * self.iod)
            self.assertGreater(outwards * (moved[corner] @ f["left"]), 0.0)

    def test_rotating_the_jaw_bone_moves_the_chin_not_the_forehead(self):
        arm = self.head.modifiers[0].object
        arm.pose.bones["FaceRig_jaw"].rotation_euler[1] = math.radians(15)
        moved = np.linalg.norm(evaluated_positions(self.head) - self.rest, axis=1)
        f = self.frame()
        up = f["up"]
        chin = self.rest @ up < (self.landmark("mouth_corner_L") @ up) - 0.3 * self.iod
        forehead = self.rest @ up > (self.landmark("eye_outer_L") @ up) + 0.3 * self.iod
        front = self.rest @ f["front"] > self.landmark("mouth_corner_L") @ f["front"] - 0.2 * self.iod
        self.assertGreater(moved[chin & front].max(), 0.1 * self.iod)
        self.assertLess(moved[forehead].max(), 1e-6 * self.iod)
        expected = self.native.evaluate(self.rest, jaw=math.radians(15))
        lowered = (evaluated_positions(self.head) - self.rest)[chin & front] @ up
        self.assertLess(lowered.mean(), 0.0)
        self.assertLess(np.linalg.norm(evaluated_positions(self.head) - expected, axis=1).max(), 0.002 * self.iod)

    def test_blink_closes_each_eye(self):
        for side in "LR":
            set_controls(self.controller, **{"blink_" + side: 1.0})
            gap = self.native.eyelid_gap(evaluated_positions(self.head), side)
            self.assertLessEqual(gap, 0.01 * self.iod, side)
            set_controls(self.controller, **{"blink_" + side: 0.5})
            half = self.native.evaluate(self.rest, **{"blink_" + side: 0.5})
            self.assertLess(np.linalg.norm(evaluated_positions(self.head) - half, axis=1).max(), 0.002 * self.iod)

    def test_a_blink_during_an_expression_closes_as_the_native_rig_does(self):
        # Shape keys add up, but a blink holds back the brow raisers' pull
        # on the lids (the eyes stayed open 2-8 % IOD in surprise): the
        # corrective keys, muscle times blink, must give the native pose.
        for preset in ("surprise", "smile"):
            with self.subTest(preset=preset):
                set_controls(self.controller, **{preset: 1.0, "blink_L": 1.0, "blink_R": 1.0})
                got = evaluated_positions(self.head)
                expected = self.native.evaluate(self.rest, controls=dict(self.preset_controls(preset), blink=1.0))
                self.assertLess(np.linalg.norm(got - expected, axis=1).max(), 0.002 * self.iod)
                for side in "LR":
                    self.assertLessEqual(self.native.eyelid_gap(got, side), 0.01 * self.iod, side)
        keys = [k.name for k in self.head.data.shape_keys.key_blocks]
        self.assertTrue(any("_hold_frontalis" in k for k in keys), keys)

    def test_rerun_replaces_only_its_own(self):
        before = (helpers.data_names(), [k.name for k in self.head.data.shape_keys.key_blocks],
                  [g.name for g in self.head.vertex_groups], [m.name for m in self.head.modifiers])
        again = api.auto_rig(self.head)
        after = (helpers.data_names(), [k.name for k in self.head.data.shape_keys.key_blocks],
                 [g.name for g in self.head.vertex_groups], [m.name for m in self.head.modifiers])
        self.assertEqual(before, after)
        self.assertEqual(again["shape_keys"], self.summary["shape_keys"])

    def test_rebuild_follows_a_moved_marker(self):
        marker = markers.markers(head=self.head)["mouth_corner_L"]
        lift = self.frame()["up"] * 0.05 * self.iod
        world = np.array(self.head.matrix_world)
        marker.location = marker.location + __import__("mathutils").Vector(world[:3, :3] @ lift)
        bpy.context.view_layer.update()
        names_before = helpers.data_names()
        api.rebuild(self.head)
        moved = np.asarray(api.rig_info(self.head)["detection"]["landmarks"]["mouth_corner_L"]["xyz"])
        self.assertLess(np.linalg.norm(moved - (self.landmark("mouth_corner_L") + lift)), 1e-4 * self.iod)
        self.assertEqual(helpers.data_names(), names_before)
        self.assertIs(markers.markers(head=self.head)["mouth_corner_L"], marker)

    def test_panels_show_the_sliders(self):
        from facerig import panels
        drawn = {}
        for cls in (panels.FACERIG_PT_main, panels.FACERIG_PT_expressions, panels.FACERIG_PT_muscles):
            self.assertTrue(cls.poll(bpy.context) if hasattr(cls, "poll") else True, cls.__name__)
            stand_in = type("PanelStandIn", (), {})()
            stand_in.layout = helpers.RecordingLayout()
            cls.draw(stand_in, bpy.context)
            drawn[cls.__name__] = stand_in.layout
        self.assertIn('["smile"]', drawn["FACERIG_PT_expressions"].props)
        self.assertIn('["jaw"]', drawn["FACERIG_PT_expressions"].props)
        self.assertIn('["viseme_O"]', drawn["FACERIG_PT_expressions"].props)
        self.assertIn('["zygomatic_major_L"]', drawn["FACERIG_PT_muscles"].props)

    def test_actions_animate_their_preset(self):
        action = bpy.data.actions["FaceRig_%s_smile" % self.head.name]
        self.assertTrue(action.use_fake_user)
        curve = action.fcurves[0]
        self.assertEqual(curve.data_path, '["smile"]')
        self.assertAlmostEqual(curve.evaluate(20), 1.0)
        self.assertAlmostEqual(curve.evaluate(1), 0.0)

    def test_gltf_export_keeps_named_morph_targets(self):
        path = os.path.join(tempfile.mkdtemp(prefix="facerig_gltf_"), "head.glb")
        bpy.ops.object.select_all(action='DESELECT')
        self.head.select_set(True)
        bpy.ops.export_scene.gltf(filepath=path, export_format='GLB', use_selection=True,
                                  export_morph=True, export_skins=True, export_animations=False)
        with open(path, "rb") as f:
            data = f.read()
        length, = struct.unpack_from("<I", data, 12)
        doc = json.loads(data[20:20 + length])
        names = [n for m in doc["meshes"] for n in m.get("extras", {}).get("targetNames", [])]
        self.assertIn("FaceRig_zygomatic_major_L", names)
        self.assertIn("jawOpen", names)
        self.assertIn("eyeBlinkLeft", names)


class SharedHeadTest(unittest.TestCase):
    """The ICT head (eyeballs, teeth, gums, tongue and lashes as parts of one
    mesh): the Blender rig moves it as the native rig does, teeth and all,
    and its blink closes the eyes."""

    def test_ict_neutral(self):
        helpers.fresh_scene()
        head = helpers.import_obj(helpers.shared_path("data", "ict_facekit", "neutral.obj"))
        api.auto_rig(head)
        rest, triangles, _ = mesh_io.mesh_arrays(head, with_uvs=False)
        rig = helpers.native_rig(rest, triangles, api.rig_info(head)["detection"])
        lm = rig.landmarks
        iod = float(np.linalg.norm(np.subtract(lm["eye_outer_L"]["xyz"], lm["eye_outer_R"]["xyz"])))
        controller = api.controller(head)
        for preset, controls in (("mouth_open", {"jaw": 15}), ("blink", {"blink": 1.0}),
                                 ("smile", {"zygomatic_major": 1.0, "zygomatic_minor": 0.3, "risorius": 0.3,
                                            "orbicularis_oculi": 0.3})):
            with self.subTest(preset=preset):
                set_controls(controller, **{preset: 1.0})
                got = evaluated_positions(head)
                expected = rig.evaluate(rest, controls=controls)
                self.assertLess(np.linalg.norm(got - expected, axis=1).max(), 0.002 * iod)
                if preset == "blink":
                    for side in "LR":
                        self.assertLessEqual(rig.eyelid_gap(got, side), 0.01 * iod, side)


class TransformedHeadTest(RiggedSampleHead):
    """The rig lives in the head's own space, whatever its object transform."""
    rig = False

    def rig_and_compare(self):
        summary = api.auto_rig(self.head)
        self.rest, triangles, _ = mesh_io.mesh_arrays(self.head, with_uvs=False)
        detection = api.rig_info(self.head)["detection"]
        rig = helpers.native_rig(self.rest, triangles, detection)
        lm = rig.landmarks
        iod = float(np.linalg.norm(np.subtract(lm["eye_outer_L"]["xyz"], lm["eye_outer_R"]["xyz"])))
        world = mesh_io.world_matrix(self.head)
        for name, placed in markers.read_markers(head=self.head).items():
            expected = mesh_io.transform_points(world, lm[name]["xyz"])[0]
            self.assertLess(np.linalg.norm(np.array(placed) - expected),
                            1e-4 * iod * np.abs(world[:3, :3]).max(), name)
        set_controls(api.controller(self.head), smile=1.0, jaw=10.0)
        expected = rig.evaluate(self.rest, controls={"zygomatic_major": 1.0, "zygomatic_minor": 0.3, "risorius": 0.3,
                                                     "orbicularis_oculi": 0.3, "jaw": 10.0})
        self.assertLess(np.linalg.norm(evaluated_positions(self.head) - expected, axis=1).max(), 0.002 * iod)
        return detection["frame"]["up"], summary["axes_from"]

    def test_a_lying_scaled_head_finds_its_own_axes(self):
        # The importer keeps the OBJ's +Y up in the mesh and stands it up with
        # the object's rotation; without it the head lies face up in the world.
        self.head.location = (5.0, 2.0, -1.0)
        self.head.rotation_euler = (0.0, 0.0, math.radians(30))
        self.head.scale = (0.01, 0.01, 0.01)
        up, axes_from = self.rig_and_compare()
        self.assertEqual(axes_from, "detected")   # Blender's up is no hint for a head lying down
        self.assertLess(api._angle(up, (0, 1, 0)), 15)

    def test_an_upright_head_uses_blenders_axes(self):
        self.head.location = (0.0, 3.0, 0.0)
        up, axes_from = self.rig_and_compare()
        self.assertEqual(axes_from, "hint")
        self.assertLess(api._angle(up, (0, 1, 0)), 1e-3)   # local +Y is world +Z


class UserDataTest(RiggedSampleHead):
    rig = False

    def add_user_data(self):
        head = self.head
        head.shape_key_add(name="Basis", from_mix=False)
        mine = head.shape_key_add(name="MyKey", from_mix=False)
        co = np.empty(len(mine.data) * 3, dtype=np.float32)
        mine.data.foreach_get("co", co)
        mine.data.foreach_set("co", co + 0.01)
        mine.value = 0.25
        mine.driver_add("value").driver.expression = "0.25"
        group = head.vertex_groups.new(name="MyGroup")
        group.add(list(range(0, len(head.data.vertices), 7)), 0.4, 'REPLACE')
        head.modifiers.new("MySubsurf", 'SUBSURF')
        head["my_prop"] = 3.5
        head.data["my_mesh_prop"] = "keep"
        head.data.color_attributes.new("MyColours", 'BYTE_COLOR', 'CORNER')
        head.active_shape_key_index = 1

    def test_rig_rebuild_remove_keep_the_users_data(self):
        self.add_user_data()
        before, names = helpers.head_snapshot(self.head), helpers.data_names()
        api.auto_rig(self.head)
        self.assertEqual(self.head.data.shape_keys.key_blocks["MyKey"].value, 0.25)
        self.assertIn("MyGroup", self.head.vertex_groups)
        self.assertEqual(self.head.modifiers[-1].name, "MySubsurf")
        self.assertEqual(self.head["my_prop"], 3.5)
        api.rebuild(self.head)
        api.auto_rig(self.head)
        api.remove(self.head)
        self.assertEqual(helpers.head_snapshot(self.head), before)
        self.assertEqual(helpers.data_names(), names)

    def test_remove_on_a_head_without_shape_keys_leaves_none(self):
        before, names = helpers.head_snapshot(self.head), helpers.data_names()
        self.assertIsNone(self.head.data.shape_keys)
        bpy.ops.facerig.auto_rig()
        self.assertIsNotNone(self.head.data.shape_keys)
        self.assertEqual(bpy.ops.facerig.remove_rig(), {'FINISHED'})
        self.assertIsNone(self.head.data.shape_keys)
        self.assertEqual(helpers.head_snapshot(self.head), before)
        self.assertEqual(helpers.data_names(), names)

    def test_two_heads_keep_their_own_rigs(self):
        other = helpers.import_obj(helpers.sample_head()[0])
        other.location.x += 30.0
        api.auto_rig(self.head)
        names = helpers.data_names()
        api.auto_rig(other)
        self.assertEqual(len(markers.markers(head=self.head)), len(markers.markers(head=other)))
        api.remove(other)
        self.assertEqual(helpers.data_names(), names)
        self.assertTrue(api.is_rigged(self.head))
        self.assertGreater(len(markers.markers(head=self.head)), 10)
        api.rebuild(self.head)

    def test_a_failure_half_way_leaves_the_scene_as_it_was(self):
        self.add_user_data()
        before, names = helpers.head_snapshot(self.head), helpers.data_names()
        with mock.patch.object(rig_build.armature, "make", side_effect=RuntimeError("injected")):
            with self.assertRaises(RuntimeError):
                api.auto_rig(self.head)
        self.assertEqual(helpers.head_snapshot(self.head), before)
        self.assertEqual(helpers.data_names(), names)


class BatchTest(unittest.TestCase):
    """scripts/autorig.py, the TD's batch: one bad head in ten does not stop the others."""

    def run_batch(self, heads, out, *options):
        import subprocess
        proc = subprocess.run([bpy.app.binary_path, "-b", "--factory-startup", "--python",
                               os.path.join(helpers.ROOT, "scripts", "autorig.py"), "--"] + heads +
                              ["-o", out] + list(options),
                              stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              text=True, timeout=600)
        return proc, [line for line in proc.stdout.splitlines() if line.startswith("autorig: ")]

    def test_one_bad_head_in_ten(self):
        work = tempfile.mkdtemp(prefix="facerig_batch_")
        sample = helpers.sample_head()[0]
        for f in os.listdir(os.path.dirname(sample)):   # the OBJ's MTL and images, found beside each copy
            os.symlink(os.path.join(os.path.dirname(sample), f), os.path.join(work, f))
        heads = []
        for k in range(10):
            heads.append(os.path.join(work, "head_%d.obj" % k))
            if k == 4:
                with open(heads[-1], "w") as f:
                    f.write("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
            else:
                os.symlink(sample, heads[-1])
        out = os.path.join(work, "rigged")
        proc, lines = self.run_batch(heads, out, "--no-arkit", "--no-pictures", "--blink-steps", "1")
        self.assertEqual(proc.returncode, 1, proc.stdout[-3000:])
        self.assertEqual(len(lines), 11, lines)
        for k, line in enumerate(lines[:10]):
            self.assertTrue(line.startswith("autorig: FAILED" if k == 4 else "autorig: ok"), line)
        self.assertIn("too small to be a head", lines[4])
        self.assertEqual(lines[10], "autorig: 9 rigged, 1 failed")
        for k in range(10):
            self.assertEqual(os.path.isfile(os.path.join(out, "head_%d.blend" % k)), k != 4)
        with bpy.data.libraries.load(os.path.join(out, "head_9.blend")) as (data_from, _):
            self.assertIn("FaceRig_head_9_controls", data_from.objects)
            self.assertIn("FaceRig_head_9_smile", data_from.actions)

    def test_glb_and_files_it_cannot_read(self):
        work = tempfile.mkdtemp(prefix="facerig_batch_")
        stl = os.path.join(work, "head.stl")
        open(stl, "w").close()
        heads = [os.path.join(work, "missing.obj"), stl, helpers.sample_head()[0]]
        proc, lines = self.run_batch(heads, os.path.join(work, "out"), "--glb", "--no-pictures")
        self.assertEqual(proc.returncode, 1, proc.stdout[-3000:])
        self.assertIn("no such file", lines[0])
        self.assertIn("cannot read '.stl' files", lines[1])
        self.assertTrue(lines[2].startswith("autorig: ok"), lines[2])
        self.assertEqual(lines[3], "autorig: 1 rigged, 2 failed")
        self.assertTrue(os.path.isfile(os.path.join(work, "out", "sample_head.glb")))


if __name__ == "__main__":
    unittest.main()
