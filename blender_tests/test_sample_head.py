"""Detection on the project's own sample head, through the API and the operator."""
import unittest

import bpy
import numpy as np

import helpers
from facerig import api, markers

NOSE_TOLERANCE = 0.03    # of the reference inter-ocular distance
POINT_TOLERANCE = 0.15   # a regression tripwire, not the accuracy target


class SampleHeadTest(unittest.TestCase):
    def setUp(self):
        helpers.fresh_scene()
        self.obj_path, self.ref_path = helpers.sample_head()
        self.head = helpers.import_obj(self.obj_path)
        self.ref = helpers.reference_points(self.ref_path)

    def check_points(self, found, title):
        errors = helpers.landmark_errors(found, self.ref)
        helpers.print_errors(title, errors)
        missing = [n for n in helpers.GEOMETRIC_NAMES if found.get(n) is None]
        self.assertEqual(missing, [], "geometric landmarks not found")
        self.assertLess(errors["nose_tip"], NOSE_TOLERANCE, "nose tip too far from the reference")
        too_far = {n: "%.1f %%" % (100 * e) for n, e in errors.items() if e > POINT_TOLERANCE}
        self.assertEqual(too_far, {}, "landmarks farther than %d %% of the inter-ocular distance"
                         % (100 * POINT_TOLERANCE))

    def test_api_finds_geometric_landmarks(self):
        result = api.detect_landmarks(self.head)
        self.assertEqual(result["space"], "local")
        for name in helpers.GEOMETRIC_NAMES:
            lm = result["landmarks"].get(name)
            self.assertIsNotNone(lm, "%s not found: %s" % (name, result.get("reasons", {}).get(name)))
            self.assertTrue(0 <= lm["vertex"] < len(self.head.data.vertices))
        self.check_points(helpers.world_landmarks(result, self.head), "sample head, API")

    def test_api_does_not_change_the_object(self):
        before = helpers.scene_state()
        co = np.empty(len(self.head.data.vertices) * 3, dtype=np.float32)
        self.head.data.vertices.foreach_get("co", co)
        api.detect_landmarks(self.head)
        api.detect_landmarks(self.head, use_world_space=True)
        after = np.empty_like(co)
        self.head.data.vertices.foreach_get("co", after)
        self.assertTrue(np.array_equal(co, after))
        self.assertEqual(helpers.scene_state(), before)

    def test_operator_creates_markers_and_replaces_them(self):
        user = bpy.data.objects.new("MyPropHolder", None)
        user["my_setting"] = 42
        user.location = (1.0, 2.0, 3.0)
        bpy.context.scene.collection.objects.link(user)
        bpy.context.view_layer.objects.active = self.head

        self.assertEqual(bpy.ops.facerig.detect_landmarks(), {'FINISHED'})
        collection = bpy.data.collections.get(markers.COLLECTION_NAME)
        self.assertIsNotNone(collection)
        made = markers.markers(collection)
        for name in helpers.GEOMETRIC_NAMES:
            self.assertIn(name, made)
            self.assertEqual(made[name].name, "FaceRig_" + name)
            self.assertIsNone(made[name].parent)
            self.assertEqual(made[name].type, 'EMPTY')
        bpy.context.view_layer.update()
        self.check_points({n: np.array(o.matrix_world.translation) for n, o in made.items()},
                          "sample head, operator markers")

        # The user's object, even when put into our collection, survives re-runs.
        collection.objects.link(user)
        count = len(collection.objects)
        bpy.context.view_layer.objects.active = self.head
        self.assertEqual(bpy.ops.facerig.detect_landmarks(), {'FINISHED'})
        self.assertEqual(len(collection.objects), count)
        again = markers.markers(collection)
        self.assertEqual(sorted(again), sorted(made))
        for name in helpers.GEOMETRIC_NAMES:
            self.assertEqual(again[name].name, "FaceRig_" + name)
        self.assertEqual(len([o for o in bpy.data.objects if o.name.startswith("FaceRig_")]), len(made))
        self.assertIn("MyPropHolder", bpy.data.objects)
        self.assertEqual(bpy.data.objects["MyPropHolder"]["my_setting"], 42)
        self.assertEqual(tuple(bpy.data.objects["MyPropHolder"].location), (1.0, 2.0, 3.0))
        self.assertIn("MyPropHolder", bpy.context.scene.collection.objects)
        self.assertIn(self.head.name, bpy.data.objects)
        self.assertEqual(len(self.head.children), 0)


if __name__ == "__main__":
    unittest.main()
